"""Build one conventional vehicle on a track as a System: bodies, suspension, wheel-rail contact.

::

        carbody (+ bolsters lumped)                      x forward, wheelset 1 leads
     ===========================================
        | secondary (2 per bogie)  | secondary           bogie 1 at +a, bogie 2 at -a
     [bogie 1]                  [bogie 2]                wheelsets at +-a +-w
      | primary |  (per box)      |       |
     (ws 1)    (ws 2)           (ws 3)  (ws 4)
     ======== rails (rigid: the alignment; flexible: a track piece per wheelset) ========

Placement
    Every body sits at its static position at arc length s0 (vehicle centre)
    of the alignment: a wheelset on the centreline at its own s, a bogie and
    the carbody at the chord midpoint of what carries them (inside the curve
    by the versine), all with the heading of their chord, the cant angle and
    grade at their centre, and their template height above the track plane
    (heights are above ToR, measured along the track normal). Bodies move at
    the speed V along their x axes, turn at V kappa about the vertical, and
    the wheelsets spin at V / r_c, r_c the free-rolling radius of the centred
    wheelset (the contact point is not exactly on the tape circle). Every body is lowered by the static Hertz
    approach of the wheels (from :func:`workbench.contact.steady.evaluate_wheelset`
    at the static wheel load), so the contact starts loaded.
Preload
    The primary and secondary springs carry ``template.static_loads()`` at
    that position (free offsets given explicitly); every other element
    (dampers, stops, anti-roll bar, traction rod) is relaxed there: stop and
    damper deflections are measured from the static position, as the
    template files say. On a canted or curved track the static loads are
    those of level tangent track; the run settles to the actual equilibrium.
Elements
    Wheelset points lie on the axle (the wheelset spins about its y axis, so
    only points on it stay put): a primary element acts between the bogie
    point at the axle box (x of the wheelset, y = +-b_p, axle height) and
    the axle point (0, +-b_p, 0). All suspension axes are those of the first
    body of the pair (bogie for primary and secondary), except when that body
    is a wheelset: it spins about its y axis, so a damper or stop from a
    wheelset measures along the axes of the second body (frame ``"j"``). Dampers and stops
    follow the template's ``bodies``, ``direction``, ``per``,
    ``lateral_semi_spacing``, ``height``, ``longitudinal_offset``; an element
    ``per = wheelset`` or ``per = bogie`` is one, on the centre line. A damper
    with ``series_stiffness`` is a series spring-damper (one internal state);
    a ``force_limit`` becomes a blow-off curve whose slope beyond the limit is
    ``BLOW_OFF_SLOPE`` of the damping (the series element needs a strictly
    increasing law).
Wheel-rail contact
    One :mod:`workbench.solve.elements.wheel_rail` element per wheelset, all
    on one 2-D contact table (shift, roll) of the template's wheel profile on
    the chosen rail and the alignment's gauge and rail inclination.
Flexible track (``track="flexible"``, GENSYS-like, as the overturning and KTH papers)
    One moving track piece per wheelset from
    :class:`workbench.track.flexible.MovingTrackPiece` (``track_parameters``,
    a ``data/track`` set): a block body ``track_piece_<k>`` (mass m_t, roll
    inertia J_t; yaw and pitch inertia assumed J_t too, they only set the
    holders' frequency) whose frame carries both rails; the wheel-rail
    element reacts on it. Its origin is the centreline point at top-of-rail
    level, so the rail frame is the block frame. Springs and dampers go to
    ground points that follow the track at the block's own projected s
    (track-frame axes)::

              wheelset (rails in the block frame, contact reacts here)
        ======[ block m_t, J_t ]======  --tie (x)-- wheelset centre
          |k_z,c_z   |k_y,c_y    |k_z,c_z          +-d: vertical (and yaw holder x)
        ground(s)  ground(s)   ground(s)           0: lateral; (0, 0, +-d): pitch holder x

    The rails are massless (rail_mass 0), so each rail's spring is folded
    in series with the block-to-ground spring under it:
    vertical, per side at +-d, ``k_zrt`` in series with ``k_ztt``; lateral,
    one spring at the origin, ``k_yrt`` of ONE rail in series with
    ``k_ytt`` (the flange force is carried by one rail; this is
    :meth:`MovingTrackPiece.static_rail_stiffness`, K_h of the data). A
    damper folded with its spring keeps the low-frequency loss of two
    Kelvin elements in series, ``c = (c1 k2^2 + c2 k1^2) / (k1 + k2)^2``.
    Roll comes from the two vertical springs (``2 k_z d^2``). Yaw and pitch
    of the block are held by stiff x-springs at (0, +-d, 0) and (0, 0, +-d)
    (``TRACK_HOLD_FREQUENCY``, critically damped); the block's position
    along s follows its wheelset through a stiff longitudinal tie to the
    wheelset centre (block x axis), because a ground point following the
    block's own s cannot hold it. The tie also returns the longitudinal
    creep reaction to the wheelset: on flexible track the vehicle gets no
    net longitudinal force from the rails (coasting only; no braking or
    traction through the track). Placement: the block sits at its static
    deflection ``(2 Q0 + m_t g) / (2 k_z)`` below the unloaded rail level
    and every vehicle body is lowered by the same amount; the ground
    springs are relaxed at the unloaded level, so their deflection outputs
    are the track deflections.
Channels
    :func:`vehicle_channels` renames the wheel-rail outputs to the criteria
    layer's names (``wheel_11_Y_N``: wheel of axle 1, left; see
    :mod:`workbench.criteria.channels`) and adds ``position_m`` (vehicle
    centre arc length).

Articulated ends (``ends``, ``end_loads``; used by :mod:`.articulated`)
    A ``"supported"`` end has no bogie: its bogie, wheelsets (and track
    pieces), primary and secondary suspension and every element of that
    bogie are left out (the names keep the numbering: a car supported at
    the front has ``bogie_2``, ``wheelset_3``, ``wheelset_4``). A carrying
    end's ``end_load`` [N] (the neighbour's share through the joint) is added
    to that bogie's static loads, and its wheelsets, bogie and track pieces
    sit at that bogie's own static Hertz approach and track sink (the carbody
    at the mean of its bogies'), so the preloads still balance exactly.

Three-piece bogies (C80 on K6) are built by :mod:`.assemble_three_piece`
(rigid track; its default rail is CHN60). Not here yet: rail bodies with mass and failed fasteners on the flexible track,
irregularities, couplers.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .. import params as _p
from ..contact.geometry import WheelsetOnTrack, build_contact_table_2d, rail_contact_end_shift
from ..contact.hertz import STEEL
from ..contact.steady import evaluate_wheelset
from ..solve import SystemBuilder, quaternion_from_euler
from ..track.alignment import Alignment
from ..track.flexible import load_track_parameters
from .templates import ThreePieceTemplate, VehicleTemplate

#: Hertz normal damping c_n [N s/m^1.5]. assumed: about 5 % of critical for a 1.6 t wheelset on its
#: linearised Hertz spring at a 70 kN wheel load (k = 1.5 C_H delta^0.5 ~ 1e9 N/m, c = c_n delta^0.5 with
#: delta ~ 0.1 mm); small enough not to change the quasi-static loads, large enough to damp contact chatter.
CONTACT_DAMPING = 1.0e7
#: floor of the rolling speed in the creepages [m/s]. assumed: far below any running speed studied.
MIN_CREEP_SPEED = 0.1
#: slope of a damper law beyond its force limit, as a fraction of its damping [-]. assumed: a blow-off
#: valve that keeps a small rate (the series damper law must be strictly increasing to be inverted).
BLOW_OFF_SLOPE = 0.01
#: length of the traction rod between bogie and carbody [m]. assumed: typical 0.5 m rod; only its
#: direction (longitudinal) matters for a linear rod.
TRACTION_ROD_LENGTH = 0.5
#: contact-table grids: shift [m] and roll [rad] ranges and steps. The range covers flange contact and
#: the start of flange climb; beyond it the look-up is clamped (stated in the wheel_rail docstring).
TABLE_SHIFT = (-0.03, 0.03, 5e-4)
TABLE_ROLL = (-0.03, 0.03, 1e-3)
#: ``contact_range`` of build_vehicle: "running" (TABLE_SHIFT) or "full": the shift range runs on, at the
#: same steps, to the first node past geometry.rail_contact_end_shift over TABLE_ROLL (both wheels off their
#: rails at every roll: about +-0.11 m, 449 x 61 nodes, 22 MB, ~2 s to build once per set-up against 0.5 s
#: and 6 MB), so the wheel-rail element hands a derailing wheelset over to the post-derailment contact by
#: itself. The running cost per evaluation is the same (one bilinear look-up either way).
CONTACT_RANGES = ("running", "full")

TRACKS = ("rigid", "flexible")
#: natural frequency of the stiff holders of the track pieces (yaw, pitch, longitudinal tie) [Hz]. assumed:
#: well above the vehicle modes (< 20 Hz) and below the block's bounce on the contact (~ 280 Hz), so the
#: holders neither move the block nor set the step size.
TRACK_HOLD_FREQUENCY = 50.0
#: damping ratio of those holders [-]. assumed: critical, so they do not ring.
TRACK_HOLD_DAMPING_RATIO = 1.0


@dataclass(frozen=True)
class VehicleNames:
    """Names of the bodies and elements of one built vehicle, and the channel map."""

    carbody: str
    bogies: tuple
    wheelsets: tuple
    wheel_rail: tuple
    channel_map: dict = field(repr=False)
    static_wheel_load_N: float = 0.0
    wheel_radius_m: float = 0.0
    reference_offset_m: float = 0.0     # s of the vehicle centre minus s of wheelset 1 [m]
    contact_table: object = field(default=None, repr=False, compare=False)
    track_pieces: tuple = ()            # block bodies of the flexible track, one per wheelset (rigid: empty)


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
def _static_rolling(wheel, rail, gauge, b2b, r0, inc, load, mu):
    """Axle-centre height above r0 [m] and free-rolling radius [m] of a centred wheelset under the static load."""
    res = evaluate_wheelset(wheel, rail, gauge, b2b, r0, inc, 0.0, 0.0, load, 10.0, mu, spin="free")
    return float(res.height_m), 10.0 / float(res.wheelset_spin_rad_s)


def _pose(alignment: Alignment, s_lo: float, s_hi: float, height: float):
    """Position, rotation and curvature of a body spanning [s_lo, s_hi] at ``height`` above the track plane."""
    st = alignment.state(np.array([s_lo, s_hi, 0.5 * (s_lo + s_hi)]))
    from ..track.alignment import CANT_ANGLE, CURVATURE, GRADE, HEADING, X, Y, Z, track_rotation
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


class _Placed:
    """Initial poses of the bodies (for relative offsets of element points)."""

    def __init__(self):
        self.poses = {}

    def point(self, body, p):
        r, R = self.poses[body]
        return r + R @ np.asarray(p, dtype=float)

    def rel(self, bi, pi, bj, pj):
        """E^T (P_j - P_i) in body i's axes at the initial configuration [m]."""
        return self.poses[bi][1].T @ (self.point(bj, pj) - self.point(bi, pi))


def _blow_off_curve(builder, damping, limit):
    v = limit / damping
    slope = BLOW_OFF_SLOPE * damping
    x = [-2.0 * v, -v, 0.0, v, 2.0 * v]
    y = [-limit - slope * v, -limit, 0.0, limit, limit + slope * v]
    return builder.add_curve(x, y)


def _checked_run_inputs(template, alignment, speed, friction, s0, rail, contact_range="running"):
    """Speed, (left, right) friction, start position and contact table of a vehicle run, checked.

    Shared by the conventional and the three-piece assemblies.
    """
    V = _p.non_negative("speed", speed, "m/s")
    mu = (friction, friction) if np.ndim(friction) == 0 else tuple(friction)
    if len(mu) != 2:
        raise _p.ParameterError("friction", friction, "one value or (left, right)")
    mu = tuple(_p.non_negative(f"friction[{k}]", m) for k, m in enumerate(mu))
    geo = template.geometry
    gauge = alignment.rails.gauge
    if abs(gauge - geo.track_gauge) > 1e-9:
        raise _p.ParameterError("alignment.rails.gauge", gauge, f"the template's gauge {geo.track_gauge} m", "m")
    a, w = geo.semi_bogie_centre_distance, geo.semi_wheelbase
    s0 = _p.finite("s0", s0, "m")
    if s0 - a - w < 0.0:
        raise _p.ParameterError("s0", s0, f">= {a + w:g} (the rear wheelset must be on the track, s >= 0)", "m")
    table = contact_table_for(geo.wheel_profile, rail, gauge, geo.back_to_back, geo.wheel_radius,
                              alignment.rails.inclination_slope, contact_range)
    return V, mu, s0, table


def build_vehicle(template, alignment: Alignment, *, s0: float, speed: float, track: str = "rigid",
                  track_parameters: str = "standard_ballasted", friction=0.3, creep_model: str = "polach", rail: str | None = None, builder: SystemBuilder | None = None,
                  prefix: str = "", build: bool = True, post_derailment: bool = False,
                  ends=("bogie", "bogie"), end_loads=(0.0, 0.0), contact_range: str | None = None):
    """One conventional vehicle at its static position on the track, running at ``speed``.

    ``ends`` / ``end_loads`` build one carbody of an articulated section
    (:mod:`workbench.vehicle.articulated`): an end ``"supported"`` gets no bogie, wheelsets, secondary
    suspension or bogie-carbody elements (the caller holds it by an articulation joint on the neighbour);
    ``end_loads[e]`` [N] is the vertical load a carrying end passes on to its bogie from the neighbour's
    supported end, added to that bogie's secondary (/2 per side), primary (/4 per box) and wheel (/4)
    static loads (the Hertz approach of its wheelsets follows). Defaults: the conventional vehicle.

    ``post_derailment=True`` adds :func:`workbench.vehicle.derailment.add_post_derailment_contact` with its
    defaults (every wheel against the sleepers, fastenings and ballast; elements ``<prefix>ob<k>_<side>_<part>``).
    ``contact_range`` (``CONTACT_RANGES``) chooses the wheel-rail table: ``"running"`` (+-30 mm, the default)
    or ``"full"`` (on to where both wheels have left their rails, so the wheel-rail element hands over by
    itself; the default with ``post_derailment=True``). All vehicles of
    one System must use the same range (one table grid shape per System).

    Parameters
    ----------
    template : VehicleTemplate
        From :func:`workbench.vehicle.load_vehicle` (kind ``conventional``).
    alignment : Alignment
        The track; its ``rails`` give gauge and rail inclination (the gauge
        must be the template's).
    s0 : float
        Arc length of the vehicle centre [m]; the whole vehicle must lie on s >= 0.
    speed : float
        Initial running speed V [m/s], >= 0.
    track : {"rigid", "flexible"}
        Rigid rails along the alignment, or a moving track piece per wheelset
        (see "Flexible track" in the module docstring).
    track_parameters : str or path
        Track parameter set of the flexible track
        (:func:`workbench.track.flexible.load_track_parameters`); its gauge
        must be the alignment's. Unused on rigid track.
    friction : float or (float, float)
        Wheel-rail friction [-], both wheels or (left, right).
    creep_model : str
        ``workbench.contact.creep.MODELS``.
    rail : str, optional
        Rail profile name; default 60E1 for conventional vehicles, CHN60 for three-piece ones.
    builder : SystemBuilder, optional
        Add to this builder (several vehicles); default a new one on ``alignment``.
    prefix : str
        Prefix of every body and element name (several vehicles).
    build : bool
        Return the built System (default) or the builder.

    Returns
    -------
    (System or SystemBuilder, VehicleNames)
    """
    if post_derailment:
        from .derailment import add_post_derailment_contact  # builds on this module

        b, names = build_vehicle(template, alignment, s0=s0, speed=speed, track=track,
                                 track_parameters=track_parameters, friction=friction, creep_model=creep_model,
                                 rail=rail, builder=builder, prefix=prefix, build=False, ends=ends,
                                 end_loads=end_loads, contact_range="full" if contact_range is None else contact_range)
        add_post_derailment_contact(b, names, template)
        return (b.build() if build else b), names
    ends, end_loads = _checked_ends(ends, end_loads)
    if isinstance(template, ThreePieceTemplate) and ends != ("bogie", "bogie"):
        raise _p.ParameterError("ends", ends, f"('bogie', 'bogie') for vehicle {template.name!r} (three-piece "
                                "bogies: no articulated ends)")
    if isinstance(template, ThreePieceTemplate):
        if track != "rigid":
            raise NotImplementedError(f"vehicle {template.name!r} (three-piece bogies) runs on rigid track only so far; "
                                      f"track = {track!r}")
        from .assemble_three_piece import build_three_piece  # the three-piece module builds on this one

        return build_three_piece(template, alignment, s0=s0, speed=speed, friction=friction, creep_model=creep_model,
                                 rail=rail or "CHN60", builder=builder, prefix=prefix, build=build,
                                 contact_range="running" if contact_range is None else contact_range)
    if not isinstance(template, VehicleTemplate):
        raise _p.ParameterError("template", type(template).__name__, "a VehicleTemplate (load_vehicle(name))")
    if not isinstance(alignment, Alignment):
        raise _p.ParameterError("alignment", type(alignment).__name__, "a workbench.track.Alignment")
    _p.choice("track", track, TRACKS)
    rail = rail or "60E1"
    V, mu, s0, table = _checked_run_inputs(template, alignment, speed, friction, s0, rail,
                                           "running" if contact_range is None else contact_range)
    geo = template.geometry
    gauge, inc = alignment.rails.gauge, alignment.rails.inclination_slope
    a, w, r0 = geo.semi_bogie_centre_distance, geo.semi_wheelbase, geo.wheel_radius
    loads = template.static_loads()
    built = tuple(e for e in range(2) if ends[e] == "bogie")        # bogies built (0 front, 1 rear)
    wheel_load = tuple(loads.wheel + 0.25 * end_loads[e] for e in range(2))
    rolling = tuple(_static_rolling(geo.wheel_profile, rail, gauge, geo.back_to_back, r0, inc, wheel_load[e], mu[0])
                    for e in range(2))
    dz = tuple(rolling[e][0] for e in range(2))

    b = SystemBuilder(alignment) if builder is None else builder
    piece = None
    sink = (0.0, 0.0)
    if track == "flexible":
        tp = load_track_parameters(track_parameters)
        if abs(tp.rails.gauge - gauge) > 1e-9:
            raise _p.ParameterError("track_parameters", track_parameters,
                                    f"a set with the alignment's gauge {gauge} m (it has {tp.rails.gauge} m)")
        piece = tp.track_piece
        k_z, c_z = _series(piece.rail_vertical_stiffness, piece.rail_vertical_damping,
                           piece.ground_vertical_stiffness, piece.ground_vertical_damping)
        k_y, c_y = _series(piece.rail_lateral_stiffness, piece.rail_lateral_damping,
                           piece.ground_lateral_stiffness, piece.ground_lateral_damping)
        # static deflection under the two wheel loads and the block's weight, shared by the two side springs
        sink = tuple((2.0 * wheel_load[e] + piece.block_mass * float(np.linalg.norm(b.gravity))) / (2.0 * k_z)
                     for e in range(2))
    n = lambda s: f"{prefix}{s}"  # noqa: E731 - name helper
    place = _Placed()
    car = template.carbody_with_bolsters()
    bogie, ws = template.bogie_frame, template.wheelset
    x_bogie = (a, -a)
    x_ws = (a + w, a - w, -a + w, -a - w)
    built_ws = tuple(k for k in range(4) if k // 2 in built)

    def add(name, body, s_lo, s_hi, height, e, spin=0.0):
        # e: the bogie whose static wheel approach and track sink lower this body (the carbody: their mean)
        drop = float(np.mean([dz[i] - sink[i] for i in built])) if e is None else dz[e] - sink[e]
        r, q, R, kappa = _pose(alignment, s_lo, s_hi, height + drop)
        omega = R.T @ np.array([0.0, 0.0, V * kappa])
        omega[1] += spin
        b.add_body(name, body.mass, (body.Ixx, body.Iyy, body.Izz), r0=r, q0=q, v0=V * R[:, 0], omega0=omega)
        place.poses[name] = (r, R)

    carbody = n("carbody")
    add(carbody, car, s0 - a, s0 + a, car.cg_height, None)
    bogies = tuple(n(f"bogie_{k + 1}") for k in range(2))
    for k in built:
        xb = x_bogie[k]
        add(bogies[k], bogie, s0 + xb - w, s0 + xb + w, bogie.cg_height, k)
    wheelsets = tuple(n(f"wheelset_{k + 1}") for k in range(4))
    for k in built_ws:
        add(wheelsets[k], ws, s0 + x_ws[k], s0 + x_ws[k], r0, k // 2, spin=V / rolling[k // 2][1])
    bogie_of = lambda k: bogies[0 if k < 2 else 1]  # noqa: E731
    pieces = ()
    if piece is not None:
        pieces = tuple(n(f"track_piece_{k + 1}") for k in range(4))
        for e in built:
            _add_track_pieces(b, alignment, piece, pieces[2 * e:2 * e + 2], wheelsets[2 * e:2 * e + 2],
                              [s0 + xw for xw in x_ws[2 * e:2 * e + 2]], V, sink[e], (k_y, c_y, k_z, c_z))

    hb, hc = bogie.cg_height, car.cg_height
    # primary springs: bogie (i) above wheelset (j); preload pushes the wheelset down: L0 = rel - F/k
    pr = template.primary
    for k in built_ws:
        xb = x_bogie[0 if k < 2 else 1]
        f_primary = loads.primary + 0.25 * end_loads[k // 2]
        for side, sy in (("1", 1.0), ("2", -1.0)):
            pi = (x_ws[k] - xb, sy * pr.lateral_semi_spacing, r0 - hb)
            pj = (0.0, sy * pr.lateral_semi_spacing, 0.0)
            rel = place.rel(bogie_of(k), pi, wheelsets[k], pj)
            b.add_spring_damper(n(f"primary_{k + 1}{side}"), bogie_of(k), pi, wheelsets[k], pj,
                                stiffness=(pr.kx, pr.ky, pr.kz), damping=(pr.cx, pr.cy, pr.cz),
                                free_offset=rel - np.array([0.0, 0.0, f_primary / pr.kz]))
    # secondary springs: carbody (j) above bogie (i); preload pushes the carbody up: L0 = rel + F/k
    sec = template.secondary
    for k in built:
        xb = x_bogie[k]
        f_secondary = loads.secondary + 0.5 * end_loads[k]
        for side, sy in (("1", 1.0), ("2", -1.0)):
            pi = (0.0, sy * sec.lateral_semi_spacing, sec.height - hb)
            pj = (xb, sy * sec.lateral_semi_spacing, sec.height - hc)
            rel = place.rel(bogies[k], pi, carbody, pj)
            b.add_spring_damper(n(f"secondary_{k + 1}{side}"), bogies[k], pi, carbody, pj,
                                stiffness=(sec.kx, sec.ky, sec.kz), damping=(sec.cx, sec.cy, sec.cz),
                                free_offset=rel + np.array([0.0, 0.0, f_secondary / sec.kz]))
        if sec.anti_roll_stiffness > 0.0:
            b.add_anti_roll_bar(n(f"anti_roll_bar_{k + 1}"), bogies[k], carbody, stiffness=sec.anti_roll_stiffness)
        if sec.traction_rod_stiffness > 0.0:
            b.add_traction_rod(n(f"traction_rod_{k + 1}"), bogies[k], (0.0, 0.0, sec.traction_rod_height - hb),
                               carbody, (xb - TRACTION_ROD_LENGTH, 0.0, sec.traction_rod_height - hc),
                               stiffness=sec.traction_rod_stiffness, damping=sec.traction_rod_damping)

    # dampers and stops at their template positions
    def positions(el):
        """(suffix, first body, point, second body, point) of every copy of a damper or stop."""
        out = []
        if el.per in ("axle_box", "wheelset"):
            units = [(f"{k + 1}", x_ws[k], k) for k in built_ws]
        else:
            units = [(f"{k + 1}", x_bogie[k], k) for k in built]
        sides = [("1", 1.0), ("2", -1.0)] if el.per in ("axle_box", "bogie_side") else [("", 0.0)]
        offsets = [("f", 1.0), ("r", -1.0)] if el.longitudinal_offset > 0.0 else [("", 0.0)]
        for label, x0, k in units:
            for sl, sy in sides:
                for ol, sx in offsets:
                    x = x0 + sx * el.longitudinal_offset
                    y = sy * el.lateral_semi_spacing
                    pts = []
                    for body in el.bodies:
                        if body == "wheelset":
                            if el.per not in ("axle_box", "wheelset"):
                                raise NotImplementedError(f"element {el.name!r}: a wheelset element per {el.per}")
                            pts.append((wheelsets[k], (0.0, y, 0.0)))   # on the axle (see the docstring)
                        elif body == "bogie_frame":
                            kb = (0 if k < 2 else 1) if el.per in ("axle_box", "wheelset") else k
                            pts.append((bogies[kb], (x - x_bogie[kb], y, el.height - hb)))
                        elif body == "carbody":
                            pts.append((carbody, (x, y, el.height - hc)))
                        else:
                            raise _p.ParameterError(f"{el.name}.bodies", el.bodies,
                                                    "wheelset, bogie_frame or carbody (conventional vehicle)")
                    out.append((f"{label}{sl}{ol}", pts[0][0], pts[0][1], pts[1][0], pts[1][1]))
        return out

    for d in template.dampers:
        for suffix, bi, pi, bj, pj in positions(d):
            name = n(f"damper_{d.name}_{suffix}")
            curve = None
            if d.force_velocity is not None:
                x, y = d.force_velocity.full()
                if d.force_limit is not None:
                    y = np.clip(y, -d.force_limit, d.force_limit) + BLOW_OFF_SLOPE * (
                        y - np.clip(y, -d.force_limit, d.force_limit))
                curve = b.add_curve(x, y)
            elif d.force_limit is not None:
                curve = _blow_off_curve(b, d.damping, d.force_limit)
            if d.series_stiffness is not None:
                lin = d.damping if curve is None else None
                b.add_series_spring_damper(name, bi, pi, bj, pj, stiffness=d.series_stiffness, damping=lin,
                                           damping_curve=curve, along=d.direction,
                                           frame="j" if bi in wheelsets else "i")
            else:
                damp = [0.0, 0.0, 0.0]
                curves = [None, None, None]
                ax = "xyz".index(d.direction)
                if curve is None:
                    damp[ax] = d.damping
                else:
                    curves[ax] = curve
                b.add_spring_damper(name, bi, pi, bj, pj, damping=damp, damping_curves=tuple(curves),
                                    frame="j" if bi in wheelsets else "i")  # not the spinning wheelset's axes
    for st in template.stops:
        for suffix, bi, pi, bj, pj in positions(st):
            name = n(f"stop_{st.name}_{suffix}")
            if st.force_deflection is not None:
                x, y = (np.asarray(v, dtype=float) for v in (st.force_deflection.x, st.force_deflection.y))
                free = x[y == 0.0]
                gap = float(free.max()) if free.size else 0.0
                keep = x >= gap
                curve = b.add_curve(x[keep] - gap, y[keep])
                k_lin = 0.0
            else:
                gap, curve, k_lin = st.clearance, None, st.stiffness
            gaps = {"both": (gap, gap), "positive": (math.inf, gap), "negative": (gap, math.inf)}[st.sides]
            # a wheelset spins about its y axis: a stop from it measures along the other body's axes (frame j)
            b.add_bumpstop(name, bi, pi, bj, pj, clearance=gaps, stiffness=k_lin, curve=curve, axis=st.direction,
                           frame="j" if bi in wheelsets else "i")

    # wheel-rail contact, and the channel map to the criteria names
    wr = tuple(n(f"wr{k + 1}") for k in range(4))
    cmap = {}
    for k in built_ws:
        b.add_wheel_rail(wr[k], wheelsets[k], "ground" if piece is None else pieces[k], table, r0, STEEL, mu[0], mu[1], creep_model=creep_model,
                         normal_damping=CONTACT_DAMPING, min_speed=MIN_CREEP_SPEED)
        for side, sid in (("left", "1"), ("right", "2")):
            for q in ("Y_N", "Q_N", "X_N", "contact_angle_rad", "creepage_x", "creepage_y", "spin_1_per_m",
                      "rise_m", "derailed"):
                cmap[f"{wr[k]}_{side}_{q}"] = f"{prefix}wheel_{k + 1}{sid}_{q}"
        cmap[f"{wr[k]}_lateral_m"] = f"{prefix}wheelset_{k + 1}_lateral_m"
    pick = lambda seq, idx: tuple(seq[i] for i in idx) if seq else ()  # noqa: E731 - the built ones
    names = VehicleNames(carbody=carbody, bogies=pick(bogies, built), wheelsets=pick(wheelsets, built_ws),
                         wheel_rail=pick(wr, built_ws), channel_map=cmap,
                         static_wheel_load_N=wheel_load[built[0]], wheel_radius_m=r0,
                         reference_offset_m=-x_ws[built_ws[0]], contact_table=table,
                         track_pieces=pick(pieces, built_ws))
    return (b.build() if build else b), names


def _checked_ends(ends, end_loads):
    """``ends`` (two of "bogie" / "supported", not both supported) and ``end_loads`` (two forces >= 0 [N])."""
    ends = tuple(ends)
    if len(ends) != 2 or any(e not in ("bogie", "supported") for e in ends) or ends == ("supported", "supported"):
        raise _p.ParameterError("ends", ends, "(front, rear), each 'bogie' or 'supported', at least one 'bogie'")
    end_loads = tuple(end_loads)
    if len(end_loads) != 2:
        raise _p.ParameterError("end_loads", end_loads, "(front, rear) vertical loads [N]")
    end_loads = tuple(_p.non_negative(f"end_loads[{e}]", float(f), "N") for e, f in enumerate(end_loads))
    for e in range(2):
        if ends[e] == "supported" and end_loads[e] != 0.0:
            raise _p.ParameterError(f"end_loads[{e}]", end_loads[e], "0 at a supported end (it has no bogie)", "N")
    return ends, end_loads


def _series(k1, c1, k2, c2):
    """Two Kelvin elements in series as one: (k, c), k exact, c the low-frequency loss [N/m, N s/m]."""
    k = k1 * k2 / (k1 + k2)
    # first order in frequency of (k1 + i w c1)(k2 + i w c2) / (k1 + k2 + i w (c1 + c2))
    c = (c1 * k2 * k2 + c2 * k1 * k1) / (k1 + k2) ** 2
    return k, c


def _add_track_pieces(b, alignment, piece, pieces, wheelsets, s_ws, V, sink, springs):
    """One block per wheelset at its static deflection, its ground springs, holders and tie (module docstring)."""
    k_y, c_y, k_z, c_z = springs
    J, m, d = piece.block_roll_inertia, piece.block_mass, piece.ground_spring_half_distance
    om = 2.0 * math.pi * TRACK_HOLD_FREQUENCY
    zeta = TRACK_HOLD_DAMPING_RATIO
    # rotational holder k_rot = J om^2 by two x-springs at lever d: 2 k d^2 = k_rot
    k_rot = J * om * om
    k_hold = k_rot / (2.0 * d * d)
    c_hold = 2.0 * zeta * math.sqrt(k_rot * J) / (2.0 * d * d)
    k_tie = m * om * om
    c_tie = 2.0 * zeta * math.sqrt(k_tie * m)
    zero = np.zeros(3)
    for k, name in enumerate(pieces):
        r, q, R, kappa = _pose(alignment, s_ws[k], s_ws[k], -sink)
        b.add_body(name, m, (J, J, J), r0=r, q0=q, v0=V * R[:, 0], omega0=R.T @ np.array([0.0, 0.0, V * kappa]))
        # ground springs relaxed at the unloaded rail level: deflection outputs are track deflections
        b.add_spring_damper(f"{name}_lateral", "ground", zero, name, zero, stiffness=(0.0, k_y, 0.0),
                            damping=(0.0, c_y, 0.0), free_offset=zero, ground="track")
        for side, sy in (("1", 1.0), ("2", -1.0)):
            p = (0.0, sy * d, 0.0)
            b.add_spring_damper(f"{name}_vertical_{side}", "ground", p, name, p, stiffness=(k_hold, 0.0, k_z),
                                damping=(c_hold, 0.0, c_z), free_offset=zero, ground="track")
        for side, sz in (("1", 1.0), ("2", -1.0)):
            p = (0.0, 0.0, sz * d)
            b.add_spring_damper(f"{name}_pitch_{side}", "ground", p, name, p, stiffness=(k_hold, 0.0, 0.0),
                                damping=(c_hold, 0.0, 0.0), free_offset=zero, ground="track")
        b.add_spring_damper(f"{name}_tie", name, zero, wheelsets[k], zero, stiffness=(k_tie, 0.0, 0.0),
                            damping=(c_tie, 0.0, 0.0))


def vehicle_channels(channels: pd.DataFrame, names: VehicleNames) -> pd.DataFrame:
    """The run's channels with the wheel-rail outputs also under the criteria names, plus ``position_m``."""
    extra = {new: channels[old] for old, new in names.channel_map.items() if old in channels}
    s_key = f"{names.wheel_rail[0]}_s_m"
    if s_key in channels:
        extra["position_m"] = channels[s_key] + names.reference_offset_m
    return pd.concat([channels, pd.DataFrame(extra, index=channels.index)], axis=1)
