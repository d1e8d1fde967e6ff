"""What the vehicle assemblies share: static placement on the track, the contact table, run-input checks.

Every body of a vehicle sits at its static position at arc length s0 of
the alignment (:func:`pose_on_track`): on the chord of what it spans (a
wheelset at a point, a bogie over its wheelsets, the carbody over its
bogies), with the heading of that chord, the cant angle and grade at its
centre, at its height above the track plane (along the track normal),
lowered by the static Hertz approach of the wheels
(:func:`static_rolling`). :class:`InitialPoses` keeps those poses so that
element free lengths can be taken from the placed points. Used by
:mod:`workbench.vehicle.conventional` and :mod:`workbench.vehicle.three_piece`.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .. import params as _p
from ..contact.geometry import WheelsetOnTrack, build_contact_table_2d, rail_contact_end_shift
from ..contact.steady import evaluate_wheelset
from ..solve import quaternion_from_euler
from ..track.alignment import CANT_ANGLE, CURVATURE, GRADE, HEADING, X, Y, Z, Alignment, track_rotation
from .setup import CONTACT_RANGES

__all__ = [
    "CONTACT_DAMPING", "MIN_CREEP_SPEED", "TABLE_SHIFT", "TABLE_ROLL", "contact_table_for", "static_rolling",
    "pose_on_track", "InitialPoses", "check_run_inputs", "kelvin_in_series",
]

#: Hertz normal damping c_n [N s/m^1.5]. assumed: about 5 % of critical for a 1.6 t wheelset on its
#: linearised Hertz spring at a 70 kN wheel load (k = 1.5 C_H delta^0.5 ~ 1e9 N/m, c = c_n delta^0.5 with
#: delta ~ 0.1 mm); small enough not to change the quasi-static loads, large enough to damp contact chatter.
CONTACT_DAMPING = 1.0e7
#: floor of the rolling speed in the creepages [m/s]. assumed: far below any running speed studied.
MIN_CREEP_SPEED = 0.1
#: contact-table grids: shift [m] and roll [rad] ranges and steps. The range covers flange contact and
#: the start of flange climb; beyond it the look-up is clamped (stated in the wheel_rail docstring).
TABLE_SHIFT = (-0.03, 0.03, 5e-4)
TABLE_ROLL = (-0.03, 0.03, 1e-3)
# ``contact_range`` (CONTACT_RANGES): "running" (TABLE_SHIFT) or "full": the shift range runs on, at the
# same steps, to the first node past geometry.rail_contact_end_shift over TABLE_ROLL (both wheels off their
# rails at every roll: about +-0.11 m, 449 x 61 nodes, 22 MB, ~2 s to build once per set-up against 0.5 s
# and 6 MB), so the wheel-rail element hands a derailing wheelset over to the post-derailment contact by
# itself. The running cost per evaluation is the same (one bilinear look-up either way).


@functools.lru_cache(maxsize=8)
def contact_table_for(wheel: str, rail: str, gauge: float, back_to_back: float, wheel_radius: float,
                      inclination: float, contact_range: str = "running"):
    """The 2-D contact table (shift, roll) of one wheel/rail pair, cached per set-up and range (CONTACT_RANGES)."""
    _p.choice("contact_range", contact_range, CONTACT_RANGES)
    setup = WheelsetOnTrack(wheel=wheel, rail=rail, gauge=gauge, back_to_back=back_to_back,
                            wheel_radius=wheel_radius, inclination=inclination)
    if contact_range == "full":
        step = TABLE_SHIFT[2]
        end = step * (math.floor(rail_contact_end_shift(setup, TABLE_ROLL[0], TABLE_ROLL[1]) / step) + 1)
        return build_contact_table_2d(setup, shift_min=-end, shift_max=end, shift_step=step, roll_min=TABLE_ROLL[0],
                                      roll_max=TABLE_ROLL[1], roll_step=TABLE_ROLL[2])
    return build_contact_table_2d(setup, shift_min=TABLE_SHIFT[0], shift_max=TABLE_SHIFT[1],
                                  shift_step=TABLE_SHIFT[2], roll_min=TABLE_ROLL[0], roll_max=TABLE_ROLL[1],
                                  roll_step=TABLE_ROLL[2])


@functools.lru_cache(maxsize=32)
def static_rolling(wheel, rail, gauge, b2b, r0, inc, load, mu):
    """Axle-centre height above r0 [m] and free-rolling radius [m] of a centred wheelset under the static load.

    From :func:`workbench.contact.steady.evaluate_wheelset` at 10 m/s with friction ``mu`` on both wheels.
    """
    res = evaluate_wheelset(wheel, rail, gauge, b2b, r0, inc, 0.0, 0.0, load, 10.0, mu, spin="free")
    return float(res.height_m), 10.0 / float(res.wheelset_spin_rad_s)


def pose_on_track(alignment: Alignment, s_lo: float, s_hi: float, height: float):
    """Position, quaternion, rotation and curvature of a body spanning [s_lo, s_hi] at ``height`` above the track.

    The body lies on the chord from s_lo to s_hi (a point for s_lo = s_hi), with the chord's heading and
    grade and the cant angle at the middle; ``height`` [m] is along the track normal there.
    """
    st = alignment.state(np.array([s_lo, s_hi, 0.5 * (s_lo + s_hi)]))
    if s_hi > s_lo:
        c = 0.5 * (st[0, [X, Y, Z]] + st[1, [X, Y, Z]])
        d = st[1, [X, Y, Z]] - st[0, [X, Y, Z]]
        psi = math.atan2(d[1], d[0])
        grade = d[2] / math.hypot(d[0], d[1])
    else:
        c = st[2, [X, Y, Z]]
        psi = float(st[2, HEADING])
        grade = float(st[2, GRADE])
    phi = float(st[2, CANT_ANGLE])
    q = quaternion_from_euler(psi, -math.atan(grade), -phi)
    R = np.array(track_rotation(psi, grade, phi)).reshape(3, 3)
    return c + R @ np.array([0.0, 0.0, height]), q, R, float(st[2, CURVATURE])


class InitialPoses:
    """Initial poses of the placed bodies, for element points and free lengths at the static position."""

    def __init__(self):
        self.poses = {}

    def place(self, body: str, r, R) -> None:
        """Record body ``body`` at position r [m] with rotation matrix R (body axes in the global frame)."""
        self.poses[body] = (r, R)

    def point(self, body, p):
        """Global position [m] of the point p [m] (body axes) of ``body``."""
        r, R = self.poses[body]
        return r + R @ np.asarray(p, dtype=float)

    def rel(self, bi, pi, bj, pj):
        """E^T (P_j - P_i) in body i's axes at the initial configuration [m]."""
        return self.poses[bi][1].T @ (self.point(bj, pj) - self.point(bi, pi))


def check_run_inputs(template, alignment, setup, s0: float, rail: str):
    """Start position s0 [m] and the contact table of one vehicle of a run, checked against its template.

    The alignment must be an :class:`~workbench.track.alignment.Alignment` with the template's gauge, and
    the whole vehicle must stand on s >= 0. The table is the template's wheel on ``rail`` at the alignment's
    gauge and rail inclination, over ``setup.table_range``. Shared by the conventional and the three-piece
    assemblies; the run set-up itself is checked by :class:`~workbench.vehicle.setup.RunSetup`.
    """
    if not isinstance(alignment, Alignment):
        raise _p.ParameterError("alignment", type(alignment).__name__, "a workbench.track.Alignment")
    geo = template.geometry
    gauge = alignment.rails.gauge
    if abs(gauge - geo.track_gauge) > 1e-9:
        raise _p.ParameterError("alignment.rails.gauge", gauge, f"the template's gauge {geo.track_gauge} m", "m")
    a, w = geo.semi_bogie_centre_distance, geo.semi_wheelbase
    s0 = _p.finite("s0", s0, "m")
    if s0 - a - w < 0.0:
        raise _p.ParameterError("s0", s0, f">= {a + w:g} (the rear wheelset must be on the track, s >= 0)", "m")
    table = contact_table_for(geo.wheel_profile, rail, gauge, geo.back_to_back, geo.wheel_radius,
                              alignment.rails.inclination_slope, setup.table_range)
    return s0, table


def kelvin_in_series(k1, c1, k2, c2):
    """Two Kelvin elements in series as one: (k, c), k exact, c the low-frequency loss [N/m, N s/m]."""
    k = k1 * k2 / (k1 + k2)
    # first order in frequency of (k1 + i w c1)(k2 + i w c2) / (k1 + k2 + i w (c1 + c2))
    c = (c1 * k2 * k2 + c2 * k1 * k1) / (k1 + k2) ** 2
    return k, c
