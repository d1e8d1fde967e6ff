r"""Steady-state wheelset evaluation on straight track.

One wheelset rolls at speed V along straight track, held at a prescribed
lateral shift y and yaw angle psi, each wheel loaded by a prescribed vertical
force Q. Roll and height come from the elastic equilibrium on the rails; the
contact points, their Hertz ellipses, creepages and creep forces follow::

          left wheel (s = +1)                      right wheel (s = -1)
      N_L n_L + Fx x + Fy_L y_L                N_R n_R + Fx x + Fy_R y_R
         n_L = (0, -sin d, cos d)                 n_R = (0, +sin d, cos d)
         y_L = (0,  cos d, sin d)                 y_R = (0,  cos d, -sin d)
      y <---- (+ left)              z up,  x forward (out of the page)

Track frame as everywhere: x forward, y left, z up. ``d`` is the contact angle
of ``geometry`` (positive when the rail pushes the wheel toward the track
centre), n the contact normal from the rail into the wheel, y_L / y_R the
lateral axis of the contact patch (``creep`` convention: patch y = n x x, so
both point to the left, tilted with the contact plane). Forces are those ON
THE WHEEL FROM THE RAIL.

What is prescribed, what is solved
----------------------------------
Prescribed: lateral shift y, yaw psi (positive: nose to the left, rotation
about +z), vertical load Q per wheel, speed V, friction mu per wheel, creep
model. No lateral or yaw velocity (steady state), no track curvature.

Solved (elastic equilibrium), unknowns height z and roll phi of the wheelset:

    Q_L(z, phi) = Q,   Q_R(z, phi) = Q,
    Q_w = sum over the contact points k of wheel w of F_z,k = N_k cos d_k + s Fy_k sin d_k,

i.e. the vertical components of all contact forces of each wheel, normal AND
tangential, balance the prescribed load of that wheel (the suspension supplies
whatever roll moment that takes). N_k is Hertz's force from the penetration,
so a wheel in two-point contact shares its load between the points as the
geometry dictates. With ``spin="free"`` (default) the wheelset's angular
velocity Omega about its axle is a third unknown, solved from

    sum over both wheels and all points of Fx,k = 0      (a freely rolling, unbraked wheelset);

with ``spin="prescribed"`` Omega = V / r0 is imposed and the longitudinal
force sum is an output. Outputs of the equilibrium: the net lateral force of
the rails on the wheelset, sum_w sum_k F_y,k (the force needed to hold the
prescribed shift is its negative), the longitudinal force sum and the yaw
moment of the contact forces about the wheelset centre (what holds the yaw).

Contact model
-------------
Per candidate point of ``ContactGeometry.contacts(y, phi, z)`` (all candidates,
up to three per wheel: tread, flange root, flange) the vertical gap g gives the
normal penetration delta = -g cos d (the gap is vertical, the surfaces there
are inclined by d), and Hertz's law N = C_H delta^1.5 with the relative
curvatures A = (rho_wx + rho_rx)/2, B = (rho_wy + rho_ry)/2 of the point
(``hertz.hertz_normal_contact``, no damping in steady state). Where the
lateral curvatures nearly conform (S1002's R13 flange root on the rail's R13
gauge corner) B is raised to ``min_relative_curvature`` and the point is
flagged ``curvature_clamped``: a regularisation, Hertz theory does not hold
there.

Creepages (steady state, relative velocity of the wheel material over the
rail's at the contact point, divided by V; derivation below):

    xi_x = 1 - Omega r cos(psi) / V
    xi_y = -(Omega r / V) sin(psi) / cos(d)
    phi_s = -s (Omega cos(psi) / V) sin(theta)

r rolling radius, theta the wheel profile angle (contact angle in the wheel's
own frame: the spin is the component of the wheel's angular velocity along the
contact normal). The yawed wheel's material at the point below the axle moves
laterally by -Omega r sin(psi); for the relative velocity to lie in the
inclined contact plane the contact point leads the axle by
x_c = s r sin(psi) tan(d), where the material also moves vertically, and the
in-plane lateral slip becomes -(Omega r) sin(psi)/cos(d) (the familiar
1/cos(d) of flange contact). x_c is reported as the point's x position; the
geometry itself is computed at zero yaw, so the model holds for small yaw
(first order in psi; |psi| <= 0.1 rad accepted). Creep forces Fx, Fy (patch
frame) and the spin moment Mz come from ``creep.creep_forces_kernel`` with the
chosen model (``creep.MODELS``; Polach by default) and the wheel's friction.

Per wheel: Y = force of the wheel ON THE RAIL, positive toward that rail's
field side (outward, the flange-climbing sense: Y_L = -F_y,L, Y_R = +F_y,R),
Q = vertical force, Y/Q. The vehicle engine's channels (``wheel_<id>_Y_N``)
use the other convention, force of the rail on the wheel, + left: the result
carries that too (``WheelResult.engine_Y_N`` = F_y = -Y_L on the left wheel,
+Y_R on the right; ``engine_Q_N`` = Q).
A wheel that has left the rail (geometry status
``derailed_field_side`` or ``dropped_inside``) carries nothing: its forces
are zero, it is reported as derailed, and the other wheel's load is solved
with the roll held at 0.

The single-wheel quasi-static flange-climb limit, built on this module's
contact physics, is :mod:`workbench.contact.flange_climb`.

Contact transitions
-------------------
The geometry's contact candidates are separate local minima of the gap. Where
one of them fades into another while loaded (S1002/60E1 1:40: the tread's
minimum merging with the flange root's at about 5.5 mm shift, its prominence
falling below ``min_prominence`` with ~9 kN on it) or where the minimum hops
along a nearly conformal stretch (S1002's R13 flange root on the rail's R13
gauge corner, 44 -> 70 deg over 6.26-6.39 mm; the centre contact jump of S1002
near 0.23 mm), a loaded point appears or vanishes at some roll phi* and the
wheel's vertical force jumps there. If the prescribed load lies inside the
jump the smooth equations have no root (evidence: the gap curves at these
rolls; it is a discontinuity of the point model, not a fold). The tool then
returns the transition state (``_solve_transition``): roll at phi* (to
1e-13 rad), the points present on both sides of phi* with their full Hertz
force, the outgoing ones with the fraction 1 - lam, the incoming ones with lam
(``PointResult.load_fraction``; ellipse and pressure for that share of the
force), z and lam in [0, 1] from the two wheel loads. It is the limit of a
load hand-over regularised over a roll interval shrinking to zero (the 2-D
tables of the vehicle element do it across one cell with ``fade_gap``), and it
makes the steady state continuous in the shift: a sweep of 0..10 mm on
S1002/60E1 1:40 has an equilibrium at every shift, two-point (tread + flange
root) contact over 4.48-5.50 mm and the root-to-flange hand-over over
6.26-6.39 mm, with the summed normal force of the flanging wheel changing by at
most 1.6 kN per um of shift (0.01 mm sweep) (tests/contact/test_steady_sweep.py). The result's
``equilibrium`` text starts with "contact transition" there.

Limits
------
A wheelset that leaves its rail before both loads are carried (shifts from
about 80 to 92 mm on S1002/60E1 1:40) has no equilibrium: ``EquilibriumError``
says where the contact is lost; beyond that a wheel has left its rail and is
reported as derailed. Conformal contact is represented by the Hertz points of
the gap minima (with B clamped), not by a non-elliptic patch.

References
----------
J.J. Kalker, Three-dimensional elastic bodies in rolling contact, Kluwer 1990 (creepages).
A.H. Wickens, Fundamentals of rail vehicle dynamics, Swets & Zeitlinger 2003 (wheelset
kinematics, creepages, equilibrium).
S. Iwnicki (ed.), Handbook of railway vehicle dynamics, CRC 2006 (contact forces, creepages
at a flange contact).
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, root

from workbench import params as _p
from workbench.contact import creep as _creep
from workbench.contact.creep import MODELS, FastsimParameters, PolachParameters
from workbench.contact.geometry import (MAX_ROLL, ContactGeometry, WheelsetOnTrack, parse_inclination)
from workbench.contact.hertz import STEEL, ContactMaterial, ellipse_coefficients, hertz_normal_contact
from workbench.contact.profiles import Profile, get_profile
from workbench.params import ParameterError

__all__ = [
    "SPIN_MODES", "MAX_YAW", "SteadyStateCase", "PointResult", "WheelResult", "SteadyStateResult",
    "EquilibriumError", "evaluate_wheelset", "ContactPhysics", "prepared_geometry", "tangential_forces",
]

SPIN_MODES = ("free", "prescribed")
MAX_YAW = 0.1
"""Largest |yaw| [rad] accepted: the creepages are first order in yaw and the geometry is at zero yaw."""

_DERAILED = ("derailed_field_side", "dropped_inside")


class EquilibriumError(ValueError):
    """No elastic equilibrium of the wheelset found at the prescribed shift and yaw."""


# --------------------------------------------------------------------------------------- inputs

def _friction_pair(friction) -> tuple[float, float]:
    allowed = "finite and >= 0: a scalar or a (left, right) pair"
    if isinstance(friction, (str, bytes)):
        raise ParameterError("friction", friction, allowed, "-")
    if np.ndim(friction) == 0:
        pair = (friction, friction)
    else:
        pair = tuple(np.asarray(friction, dtype=object).ravel())
        if len(pair) != 2:
            raise ParameterError("friction", friction, allowed, "-")
    out = []
    for v in pair:
        try:
            x = _p.real("friction", v, "-")
        except ParameterError:
            raise ParameterError("friction", friction, allowed, "-") from None
        if not (math.isfinite(x) and x >= 0.0):
            raise ParameterError("friction", friction, allowed, "-")
        out.append(x)
    return out[0], out[1]


@dataclass(frozen=True)
class SteadyStateCase:
    """The validated inputs of one steady-state evaluation (SI units).

    Parameters
    ----------
    wheel, rail : str
        Profile names or files (``get_profile``), or the names of the Profiles given.
    gauge_m, back_to_back_m, wheel_radius_m : float
        Track gauge, back-to-back distance, nominal rolling radius r0 [m].
    inclination : float
        Rail inclination, tan of the cant [-] (0.025 for 1:40).
    shift_m : float
        Lateral shift of the wheelset [m], + to the left, in [-0.1, 0.1].
    yaw_rad : float
        Yaw angle [rad], + nose to the left, |yaw| <= ``MAX_YAW``.
    load_per_wheel_N : float
        Vertical load Q on each wheel [N], > 0.
    speed_m_s : float
        Rolling speed V [m/s], > 0.
    friction : tuple
        (left, right) friction coefficients [-], >= 0.
    creep_model : str
        One of ``creep.MODELS``.
    spin : str
        ``"free"`` (longitudinal force sum zero, solved) or ``"prescribed"`` (Omega = V / r0).
    min_relative_curvature : float
        Lower bound of the relative lateral curvature B [1/m] (regularisation of conformal points).
    """

    wheel: str
    rail: str
    gauge_m: float
    back_to_back_m: float
    wheel_radius_m: float
    inclination: float
    shift_m: float
    yaw_rad: float
    load_per_wheel_N: float
    speed_m_s: float
    friction: tuple
    creep_model: str = "polach"
    spin: str = "free"
    min_relative_curvature: float = 1.0

    def __post_init__(self):
        _p.in_range("gauge_m", self.gauge_m, 0.5, 2.0, unit="m")
        _p.in_range("back_to_back_m", self.back_to_back_m, 0.4, 2.0, unit="m")
        _p.in_range("wheel_radius_m", self.wheel_radius_m, 0.1, 1.0, unit="m")
        _p.in_range("shift_m", self.shift_m, -0.1, 0.1, unit="m")
        _p.in_range("yaw_rad", self.yaw_rad, -MAX_YAW, MAX_YAW, unit="rad")
        _p.positive("load_per_wheel_N", self.load_per_wheel_N, "N")
        _p.positive("speed_m_s", self.speed_m_s, "m/s")
        object.__setattr__(self, "friction", _friction_pair(self.friction))
        _p.choice("creep_model", self.creep_model, MODELS)
        _p.choice("spin", self.spin, SPIN_MODES)
        _p.positive("min_relative_curvature", self.min_relative_curvature, "1/m")


# --------------------------------------------------------------------------------------- results

@dataclass(frozen=True)
class PointResult:
    """One contact point (candidate) of one wheel; forces on the wheel from the rail.

    Positions in the track frame [m]: ``wheel_point_m`` on the (undeformed) wheel,
    ``rail_point_m`` on the rail, x = the lead x_c of the yawed wheelset; the
    profile-frame lateral coordinates ``y_wheel_profile_m`` (0 at the tape
    circle) and ``y_rail_profile_m``, both + toward the field side. Angles
    [rad]; creepages xi_x, xi_y [-], spin [1/m]; patch-frame forces Fx, Fy [N]
    and spin moment Mz [N m]; track-frame forces [N] (longitudinal + forward,
    lateral + left, vertical + up). ``load_fraction`` is 1 except in a contact
    transition (module docstring): the share of its Hertz force ``normal_force_N``
    the point carries there (``penetration_m`` stays the geometric approach).
    """

    slot: str
    loaded: bool
    gap_m: float
    penetration_m: float
    wheel_point_m: tuple
    rail_point_m: tuple
    y_wheel_profile_m: float
    y_rail_profile_m: float
    contact_angle_rad: float
    wheel_profile_angle_rad: float
    rolling_radius_m: float
    relative_curvatures_1_m: tuple
    curvature_clamped: bool
    semi_axis_a_m: float
    semi_axis_b_m: float
    max_pressure_Pa: float
    creepage_longitudinal: float
    creepage_lateral: float
    spin_1_m: float
    normal_force_N: float
    tangential_Fx_N: float
    tangential_Fy_N: float
    spin_moment_Nm: float
    force_longitudinal_N: float
    force_lateral_N: float
    force_vertical_N: float
    edge: bool
    load_fraction: float = 1.0


@dataclass(frozen=True)
class WheelResult:
    """One wheel: status, points, and its Y, Q, Y/Q.

    ``Y_N`` is the lateral force of the wheel on the rail, + toward that rail's
    field side (the flange-climbing sense); ``Q_N`` the vertical force [N];
    ``lateral_force_N`` / ``vertical_force_N`` / ``longitudinal_force_N`` the
    summed track-frame forces on the wheel (+ left / up / forward).

    ``engine_Y_N`` / ``engine_Q_N`` are the same forces in the convention of the
    vehicle engine's wheel-rail channels (``<element>_left_Y_N``, criteria
    ``wheel_<id>_Y_N`` / ``_Q_N``): force of the rail ON THE WHEEL, track frame,
    Y + left, Q + up. So ``engine_Y_N = lateral_force_N = -Y_N`` on the left
    wheel and ``+Y_N`` on the right one, ``engine_Q_N = Q_N``.
    """

    side: str
    status: str
    derailed: bool
    friction: float
    points: tuple
    Y_N: float
    Q_N: float
    Y_over_Q: float
    lateral_force_N: float
    vertical_force_N: float
    longitudinal_force_N: float
    flange_tip_y_m: float
    flange_tip_z_m: float
    back_face_clearance_m: float
    engine_Y_N: float = math.nan
    engine_Q_N: float = math.nan


@dataclass(frozen=True)
class SteadyStateResult:
    """Solved steady state of one wheelset; ``to_dict()`` gives a JSON-serialisable record.

    Attributes
    ----------
    case : SteadyStateCase
    status : str
        ``"on_rail"``, ``"flange_over_crown"`` (a flange tip past its rail's top, still
        in contact) or ``"derailed"`` (a wheel without rail contact).
    roll_rad, height_m : float
        Equilibrium roll (+ lifts the left wheel) and height of the axle centre above r0 [rad, m].
    wheelset_spin_rad_s : float
        Angular velocity Omega of the wheelset about its axle [rad/s] (+ rolling forward).
    lateral_force_sum_N : float
        Net lateral force of the rails on the wheelset [N], + left; the force holding the shift is minus this.
    longitudinal_force_sum_N : float
        Net longitudinal force [N] (0 to solver precision for free spin).
    yaw_moment_Nm : float
        Yaw moment of the contact forces about the wheelset centre [N m], + about +z.
    left, right : WheelResult
    residual : float
        Largest relative vertical-equilibrium residual |Q_w - Q| / Q reached.
    """

    case: SteadyStateCase
    status: str
    roll_rad: float
    height_m: float
    wheelset_spin_rad_s: float
    lateral_force_sum_N: float
    longitudinal_force_sum_N: float
    yaw_moment_Nm: float
    left: WheelResult
    right: WheelResult
    residual: float
    equilibrium: str = field(default="")

    @property
    def wheels(self) -> tuple:
        return (self.left, self.right)

    @property
    def holding_lateral_force_N(self) -> float:
        """Lateral force the axle boxes apply to hold the shift [N], + left."""
        return -self.lateral_force_sum_N

    def to_dict(self) -> dict:
        """Nested dict of plain floats, strings, bools and lists (non-finite numbers as None)."""
        d = asdict(self)
        d["holding_lateral_force_N"] = self.holding_lateral_force_N
        return _jsonable(d)


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    return x


# --------------------------------------------------------------------------------------- geometry cache

def _profile_key(which: str, p):
    if isinstance(p, Profile):
        return p
    if isinstance(p, (str, os.PathLike)):
        path = Path(p)
        if path.is_file():
            st = path.stat()
            return (str(path.resolve()), st.st_mtime_ns, st.st_size)
        return str(p).lower()
    raise ParameterError(which, p, "a profile name, a file path or a Profile")


_GEOMETRY_CACHE: dict = {}
_GEOMETRY_CACHE_SIZE = 16


def _load_profile(which: str, p) -> Profile:
    """get_profile, with an unknown name reported under the parameter's own name (wheel / rail)."""
    if isinstance(p, Profile):
        return p
    try:
        return get_profile(p)
    except ParameterError as exc:
        raise ParameterError(which, str(p), exc.allowed) from None


def prepared_geometry(wheel, rail, gauge, b2b, r0, inc) -> ContactGeometry:
    """Prepared contact geometry, reused for the same profiles (name, file and its mtime, or object) and setting."""
    key = (_profile_key("wheel", wheel), _profile_key("rail", rail), float(gauge), float(b2b), float(r0), float(inc))
    g = _GEOMETRY_CACHE.get(key)
    if g is None:
        # profiles are loaded here, so that a bad name or file is reported as such
        w, r = _load_profile("wheel", wheel), _load_profile("rail", rail)
        g = ContactGeometry(WheelsetOnTrack(wheel=w, rail=r, gauge=float(gauge), back_to_back=float(b2b),
                                            wheel_radius=float(r0), inclination=float(inc)))
        if len(_GEOMETRY_CACHE) >= _GEOMETRY_CACHE_SIZE:
            _GEOMETRY_CACHE.pop(next(iter(_GEOMETRY_CACHE)))
        _GEOMETRY_CACHE[key] = g
    return g


# --------------------------------------------------------------------------------------- contact physics

@dataclass(frozen=True)
class ContactPhysics:
    """Material and creep-law settings of the contact evaluations: E*, G, nu, creep model code
    (``creep.MODEL_CODES``), Polach k_A, k_S, FASTSIM grid nx, ny, and the floor b_min [1/m] of the
    lateral relative curvature B (regularisation of conformal points)."""

    E_star: float
    G: float
    nu: float
    model: int
    k_A: float
    k_S: float
    nx: int
    ny: int
    b_min: float


def _hertz(pt, z, ph: ContactPhysics):
    """Normal contact of one candidate at wheelset height z: (delta, N, a, b, p0, A, B, clamped)."""
    gap = pt.gap + z
    d = pt.contact_angle
    delta = -gap * math.cos(d) if gap < 0.0 else 0.0  # vertical gap -> normal approach
    A = 0.5 * (pt.curv_wheel_long + pt.curv_rail_long)
    B = 0.5 * (pt.curv_wheel_lat + pt.curv_rail_lat)
    clamped = B < ph.b_min
    if clamped:
        B = ph.b_min  # regularisation of a (nearly) conformal point, flagged in the output
    if not A > 0.0:
        raise EquilibriumError(f"contact point at y = {pt.y:.6f} m has rolling-direction curvature A = {A:.4g} 1/m "
                               "<= 0 (wheel profile steeper than 90 deg); not a Hertz contact")
    if delta > 0.0:
        N, a, b, p0, _C = hertz_normal_contact(A, B, ph.E_star, delta, 0.0, 0.0)
    else:
        N, a, b, p0 = 0.0, 0.0, 0.0, 0.0
    return delta, float(N), float(a), float(b), float(p0), A, B, clamped


def _scaled(h, f):
    """Hertz tuple of ``_hertz`` for the fraction f of the force: N f, semi-axes and pressure f^(1/3)."""
    if f == 1.0:
        return h
    delta, N, a, b, p0, A, B, clamped = h
    c = f ** (1.0 / 3.0)
    return delta, N * f, a * c, b * c, p0 * c, A, B, clamped


def _same_point(p, q) -> bool:
    """Two candidates at rolls 1e-13 rad apart are the same contact point (same slot and angle to 1e-6 rad).

    A smooth point moves by ~1e-13 rad over that roll step; a jump moves it by far more than 1e-6 rad."""
    return p.slot == q.slot and abs(p.contact_angle - q.contact_angle) < 1e-6


def _creepages(pt, sign, Omega, V, psi):
    w = Omega / V
    d = pt.contact_angle
    xi_x = 1.0 - w * pt.rolling_radius * math.cos(psi)
    xi_y = -w * pt.rolling_radius * math.sin(psi) / math.cos(d)
    spin = -sign * w * math.cos(psi) * math.sin(pt.wheel_profile_angle)
    return xi_x, xi_y, spin


def tangential_forces(xi_x, xi_y, spin, N, a, b, mu, ph: ContactPhysics):
    """Creep forces (Fx, Fy [N]) and spin moment Mz [N m] of one patch (semi-axes a, b [m], normal force N [N])."""
    if N <= 0.0:
        return 0.0, 0.0, 0.0
    C11, C22, C23, C33 = _creep.kalker_coefficients(a / b, ph.nu)
    Fx, Fy, Mz = _creep.creep_forces_kernel(ph.model, xi_x, xi_y, spin, N, mu, a, b, ph.G, C11, C22, C23, C33,
                                            ph.k_A, ph.k_S, ph.nx, ph.ny)
    return float(Fx), float(Fy), float(Mz)


def _track_forces(pt, sign, N, Fx, Fy):
    """(longitudinal, lateral, vertical) force on the wheel in the track frame [N]."""
    sd, cd = math.sin(pt.contact_angle), math.cos(pt.contact_angle)
    return Fx, -sign * N * sd + Fy * cd, N * cd + sign * Fy * sd


class _Wheelset:
    """Residuals of the equilibrium for one case; geometry evaluations cached per roll."""

    def __init__(self, g: ContactGeometry, case: SteadyStateCase, ph: ContactPhysics):
        self.g, self.case, self.ph = g, case, ph
        self._cache = {}

    def contacts(self, roll):
        key = float(roll)
        c = self._cache.get(key)
        if c is None:
            if len(self._cache) > 4096:
                self._cache.clear()
            c = self.g.contacts(self.case.shift_m, key, 0.0)
            self._cache[key] = c
        return c

    blend = None
    """None, or (roll_plus, lam): a contact transition (see ``_solve_transition``); the points of
    ``contacts(roll)`` missing at ``roll_plus`` carry the fraction 1 - lam of their Hertz force, those
    of ``contacts(roll_plus)`` missing at ``roll`` the fraction lam, the common ones all of it."""

    def loaded_points(self, roll, z):
        """Per wheel: list of (point, sign, hertz tuple, load fraction) and whether the wheel is off its rail."""
        c = self.contacts(roll)
        cb = self.contacts(self.blend[0]) if self.blend is not None else None
        out = []
        for w, (sign, wc) in enumerate(((1.0, c.left), (-1.0, c.right))):
            off = wc.status in _DERAILED
            if off:
                out.append(([], off))
                continue
            if cb is None:
                pts = [(p, sign, _hertz(p, z, self.ph), 1.0) for p in wc.points]
            else:
                lam = self.blend[1]
                other = (cb.left, cb.right)[w].points
                pts = []
                for p in wc.points:
                    f = 1.0 if any(_same_point(p, q) for q in other) else 1.0 - lam
                    pts.append((p, sign, _scaled(_hertz(p, z, self.ph), f), f))
                for q in other:
                    if not any(_same_point(p, q) for p in wc.points):
                        pts.append((q, sign, _scaled(_hertz(q, z, self.ph), lam), lam))
            out.append((pts, off))
        return out

    def fx_sum(self, wheels, Omega):
        V, psi = self.case.speed_m_s, self.case.yaw_rad
        s = 0.0
        for (pts, _off), mu in zip(wheels, self.case.friction):
            for p, sign, h, _f in pts:
                if h[1] > 0.0:
                    s += tangential_forces(*_creepages(p, sign, Omega, V, psi), h[1], h[2], h[3], mu, self.ph)[0]
        return s

    def spin(self, wheels):
        """Wheelset angular velocity: V / r0, or the root of the longitudinal force sum."""
        V, psi, r0 = self.case.speed_m_s, self.case.yaw_rad, self.case.wheel_radius_m
        if self.case.spin == "prescribed":
            return V / r0
        radii = [p.rolling_radius for pts, _ in wheels for p, _s, h, _f in pts if h[1] > 0.0]
        if not radii:
            return V / r0
        lo = V / (max(radii) * math.cos(psi))
        hi = V / (min(radii) * math.cos(psi))
        f = functools.partial(self.fx_sum, wheels)
        flo, fhi = f(lo), f(hi)
        if flo == 0.0:
            return lo
        if fhi == 0.0:
            return hi
        # all xi_x >= 0 at lo (forces backward), <= 0 at hi; widen for models where spin alone gives Fx
        widen = 1e-4
        while flo > 0.0 and widen < 0.5:
            lo *= 1.0 - widen
            flo = f(lo)
            widen *= 2.0
        widen = 1e-4
        while fhi < 0.0 and widen < 0.5:
            hi *= 1.0 + widen
            fhi = f(hi)
            widen *= 2.0
        if flo > 0.0 or fhi < 0.0:
            raise EquilibriumError(f"free wheelset spin: no angular velocity in [{lo:.6g}, {hi:.6g}] rad/s balances "
                                   f"the longitudinal creep forces (shift_m = {self.case.shift_m})")
        return brentq(f, lo, hi, xtol=1e-13 * hi, rtol=4 * np.finfo(float).eps, maxiter=200)

    def state(self, roll, z):
        """Everything at (roll, z): per-wheel point records, sums, spin."""
        wheels = self.loaded_points(roll, z)
        Omega = self.spin(wheels)
        V, psi = self.case.speed_m_s, self.case.yaw_rad
        rows = []
        for (pts, off), mu in zip(wheels, self.case.friction):
            wrows = []
            for p, sign, h, frac in pts:
                delta, N, a, b, p0, A, B, clamped = h
                xi_x, xi_y, spin = _creepages(p, sign, Omega, V, psi)
                Fx, Fy, Mz = tangential_forces(xi_x, xi_y, spin, N, a, b, mu, self.ph)
                fl, fy, fz = _track_forces(p, sign, N, Fx, Fy)
                wrows.append(dict(p=p, sign=sign, delta=delta, N=N, a=a, b=b, p0=p0, A=A, B=B, clamped=clamped,
                                  frac=frac, xi=(xi_x, xi_y, spin), F=(Fx, Fy, Mz), track=(fl, fy, fz)))
            rows.append((wrows, off))
        return rows, Omega

    def residual_wheel(self, wrows, off, z):
        """Smooth measure of a wheel's vertical balance: sign(Q_w)|Q_w/Q|^(2/3) - 1, extended into separation.

        For one Hertz point Q_w^(2/3) is linear in the approach, so this is nearly linear in z
        (Newton-friendly); in separation the smallest normal gap continues it with the same slope.
        """
        Q = self.case.load_per_wheel_N
        if off or not wrows:
            return math.nan
        Qw = sum(r["track"][2] for r in wrows)
        if any(r["N"] > 0.0 for r in wrows):
            q = Qw / Q
            return math.copysign(abs(q) ** (2.0 / 3.0), q) - 1.0
        gmin = min((r["p"].gap + z) * math.cos(r["p"].contact_angle) for r in wrows)
        return -1.0 - gmin / self.delta_ref

    delta_ref = 1e-4


def _point_record(r, x_c, z_ws) -> PointResult:
    p = r["p"]
    gap = p.gap + z_ws
    fl, fy, fz = r["track"]
    return PointResult(
        slot=p.slot, loaded=r["N"] > 0.0, gap_m=gap, penetration_m=r["delta"],
        wheel_point_m=(x_c, p.y, p.z + gap), rail_point_m=(x_c, p.y, p.z),
        y_wheel_profile_m=p.y_wheel, y_rail_profile_m=p.y_rail,
        contact_angle_rad=p.contact_angle, wheel_profile_angle_rad=p.wheel_profile_angle,
        rolling_radius_m=p.rolling_radius, relative_curvatures_1_m=(r["A"], r["B"]), curvature_clamped=r["clamped"],
        semi_axis_a_m=r["a"], semi_axis_b_m=r["b"], max_pressure_Pa=r["p0"],
        creepage_longitudinal=r["xi"][0], creepage_lateral=r["xi"][1], spin_1_m=r["xi"][2],
        normal_force_N=r["N"], tangential_Fx_N=r["F"][0], tangential_Fy_N=r["F"][1], spin_moment_Nm=r["F"][2],
        force_longitudinal_N=fl, force_lateral_N=fy, force_vertical_N=fz, edge=p.edge, load_fraction=r["frac"],
    )


_EQUILIBRIUM_TEXT = {
    "free": "solved: height z and roll so that on each wheel the vertical components of all contact forces "
            "(normal and tangential) equal the prescribed load; wheelset spin so that the longitudinal "
            "creep forces sum to zero (free rolling). Outputs: net lateral force (minus the holding force), "
            "yaw moment.",
    "prescribed": "solved: height z and roll so that on each wheel the vertical components of all contact "
                  "forces (normal and tangential) equal the prescribed load; wheelset spin prescribed at V/r0. "
                  "Outputs: net lateral and longitudinal force, yaw moment.",
}


def evaluate_wheelset(wheel, rail, gauge_m: float, back_to_back_m: float, wheel_radius_m: float, inclination,
                      shift_m: float, yaw_rad: float, load_per_wheel_N: float, speed_m_s: float, friction,
                      *, creep_model: str = "polach", spin: str = "free", material: ContactMaterial = STEEL,
                      polach_params: PolachParameters = PolachParameters(),
                      fastsim_params: FastsimParameters = FastsimParameters(),
                      min_relative_curvature: float = 1.0) -> SteadyStateResult:
    """Steady state of one wheelset on straight track at prescribed shift, yaw, wheel load, speed and friction.

    Parameters
    ----------
    wheel, rail : str, Path or Profile
        Wheel and rail profiles: built-in names (``profiles.builtin_names()``) or files.
    gauge_m : float
        Track gauge [m] (1.435 standard, 1.668 Iberian).
    back_to_back_m : float
        Back-to-back distance of the wheels [m] (1.360).
    wheel_radius_m : float
        Nominal rolling radius r0 [m].
    inclination : float or str
        Rail inclination: "1:40", 1/40, ..., 0 when the rail profile already carries it.
    shift_m : float
        Lateral shift of the wheelset [m], + to the left, in [-0.1, 0.1].
    yaw_rad : float
        Yaw angle [rad], + nose to the left; |yaw| <= 0.1 (small-yaw creepages).
    load_per_wheel_N : float
        Vertical load Q per wheel [N], > 0 (each wheel's contact forces carry Q).
    speed_m_s : float
        Rolling speed V [m/s], > 0.
    friction : float or (float, float)
        Friction coefficient [-], >= 0; one value for both wheels or (left, right).
    creep_model : str
        ``"polach"`` (default), ``"shen_hedrick_elkins"``, ``"fastsim"`` or ``"kalker_linear"``.
    spin : str
        ``"free"`` (default): the wheelset's angular velocity is solved so that the
        longitudinal forces sum to zero; ``"prescribed"``: Omega = V / r0.
    material : ContactMaterial
        Elastic constants (E*, Kalker's G and nu).
    polach_params, fastsim_params
        Creep model parameters.
    min_relative_curvature : float
        Lower bound of the lateral relative curvature B [1/m] for (nearly) conformal points.

    Returns
    -------
    SteadyStateResult
        Equilibrium roll and height, wheelset spin, net forces, and per wheel every
        contact point with its position, angles, ellipse, creepages and forces.

    Raises
    ------
    ParameterError
        Bad input (names the parameter, its value and what is allowed), including
        unknown profile names and wheelsets that do not fit the gauge.
    ProfileError
        A profile file that cannot be used (names the file).
    EquilibriumError
        No equilibrium found (the message names the shift and yaw).

    Notes
    -----
    The equilibrium conditions and the creepage model are stated in the module
    docstring. Yaw enters the creepages (first order) and the contact lead only;
    the contact geometry is that of the unyawed wheelset (its error is quantified by
    ``workbench.contact.yaw``: small below 5 mrad, see the ``geometry`` module docstring).

    References
    ----------
    Kalker, J.J. (1990). Three-dimensional elastic bodies in rolling contact. Kluwer.
    Wickens, A.H. (2003). Fundamentals of rail vehicle dynamics. Swets & Zeitlinger.
    Iwnicki, S. (ed.) (2006). Handbook of railway vehicle dynamics. CRC Press.
    """
    inc = parse_inclination(inclination)
    case = SteadyStateCase(
        wheel=_name(wheel), rail=_name(rail), gauge_m=gauge_m, back_to_back_m=back_to_back_m,
        wheel_radius_m=wheel_radius_m, inclination=inc, shift_m=shift_m, yaw_rad=yaw_rad,
        load_per_wheel_N=load_per_wheel_N, speed_m_s=speed_m_s, friction=friction, creep_model=creep_model,
        spin=spin, min_relative_curvature=min_relative_curvature)
    if not isinstance(material, ContactMaterial):
        raise ParameterError("material", material, "a ContactMaterial")
    if not isinstance(polach_params, PolachParameters):
        raise ParameterError("polach_params", polach_params, "a PolachParameters")
    if not isinstance(fastsim_params, FastsimParameters):
        raise ParameterError("fastsim_params", fastsim_params, "a FastsimParameters")
    g = prepared_geometry(wheel, rail, case.gauge_m, case.back_to_back_m, case.wheel_radius_m, inc)
    ph = ContactPhysics(E_star=material.E_star, G=material.G, nu=material.nu, model=_creep.MODEL_CODES[creep_model],
                  k_A=polach_params.k_A, k_S=polach_params.k_S, nx=fastsim_params.nx, ny=fastsim_params.ny,
                  b_min=case.min_relative_curvature)
    ws = _Wheelset(g, case, ph)
    roll, z, ws.blend = _solve(ws)
    rows, Omega = ws.state(roll, z)
    return _assemble(ws, rows, Omega, roll, z)


def _name(p) -> str:
    return p.name if isinstance(p, Profile) else str(p)


def _initial_guess(ws: _Wheelset):
    """Kinematic roll and height (both wheels touching), lowered by the static Hertz approach."""
    g, case = ws.g, ws.case
    try:
        k = g.kinematic(case.shift_m)
        roll, z = k.roll, k.z
        pts = [p for p in (k.left.main, k.right.main) if p is not None]
    except ParameterError:
        # no bracket over the whole roll range (a wheel leaves its rail at large roll): look for the
        # roll where both smallest gaps are equal among the rolls that keep both wheels on their rails
        roll = _touching_roll(ws)
        c = ws.contacts(roll)
        gaps = [p.gap for w in (c.left, c.right) if w.status not in _DERAILED for p in w.points]
        z = -min(gaps) if gaps else 0.0
        pts = [w.main for w in (c.left, c.right) if w.status not in _DERAILED and w.main is not None]
    approach = []
    for p in pts:
        A = 0.5 * (p.curv_wheel_long + p.curv_rail_long)
        B = max(0.5 * (p.curv_wheel_lat + p.curv_rail_lat), ws.ph.b_min)
        if A > 0.0:
            kappa = ellipse_coefficients(A, B)[2]
            C_H = kappa * ws.ph.E_star / math.sqrt(A + B)
            N = case.load_per_wheel_N / max(math.cos(p.contact_angle), 0.2)
            approach.append((N / C_H) ** (2.0 / 3.0) / max(math.cos(p.contact_angle), 0.2))
    dref = max(approach) if approach else 1e-4
    return roll, z - dref, dref


def _touching_roll(ws: _Wheelset) -> float:
    """Roll at which both wheels' smallest gaps are equal, searched on a 1 mrad grid then refined; 0 if none."""

    def diff(roll):
        c = ws.contacts(roll)
        if c.left.status in _DERAILED or c.right.status in _DERAILED or not c.left.points or not c.right.points:
            return math.nan
        return c.left.main.gap - c.right.main.gap

    grid = np.linspace(-MAX_ROLL, MAX_ROLL, 161)
    vals = np.array([diff(r) for r in grid])
    for i in np.argsort(np.abs(grid)):  # the bracket nearest to zero roll first
        for j in (i - 1, i):
            if 0 <= j < grid.size - 1 and np.isfinite(vals[j]) and np.isfinite(vals[j + 1]) \
                    and vals[j] * vals[j + 1] <= 0.0:
                return brentq(diff, grid[j], grid[j + 1], xtol=1e-12) if vals[j] != vals[j + 1] else grid[j]
    return 0.0


def _solve(ws: _Wheelset):
    """Roll and height of the elastic equilibrium (2-D root), or height alone when a wheel is off its rail."""
    case = ws.case
    roll0, z0, dref = _initial_guess(ws)
    ws.delta_ref = dref
    c0 = ws.contacts(roll0)
    off = [c0.left.status in _DERAILED, c0.right.status in _DERAILED]
    what = f"shift_m = {case.shift_m} m, yaw_rad = {case.yaw_rad} rad"
    if all(off):
        return 0.0, 0.0, None
    if any(off):
        # the derailed wheel carries nothing: its load cannot be balanced; hold the roll at 0
        w = 1 if off[0] else 0
        c = ws.contacts(0.0)
        if (c.left.status in _DERAILED) != off[0] or (c.right.status in _DERAILED) != off[1]:
            raise EquilibriumError(f"no equilibrium: a wheel changes between on and off its rail with the roll "
                                   f"({what})")

        def f1(z):
            rows, _ = ws.state(0.0, z)
            return ws.residual_wheel(*rows[w], z)

        gaps = [p.gap for p in (c.left, c.right)[w].points]
        if not gaps:
            raise EquilibriumError(f"no equilibrium: the wheel on its rail has no contact point ({what})")
        zhi = -min(gaps) + 5 * dref
        zlo = -min(gaps) - 50 * dref
        if not (f1(zhi) < 0.0 < f1(zlo)):
            raise EquilibriumError(f"no height balances the load of the wheel still on its rail ({what})")
        z = brentq(f1, zlo, zhi, xtol=1e-16, rtol=4 * np.finfo(float).eps, maxiter=200)
        return 0.0, z, None
    b0 = 0.75  # [m] lever of roll on the wheel heights, only for scaling the unknowns

    def F(u):
        z, roll = u[0] * dref, u[1] * dref / b0
        if abs(roll) > MAX_ROLL:
            return [1e3 * (abs(roll) - MAX_ROLL) + 1.0] * 2
        rows, _ = ws.state(roll, z)
        r = [ws.residual_wheel(*rows[i], z) for i in range(2)]
        if not all(math.isfinite(x) for x in r):  # a wheel lost its rail at this roll
            return [1e3, 1e3]
        return r

    u0 = np.array([z0 / dref, roll0 * b0 / dref])
    best = None
    for method, opts in (("hybr", dict(xtol=1e-13)), ("lm", dict(xtol=1e-15, ftol=1e-15))):
        sol = root(F, u0, method=method, options=opts)
        r = np.max(np.abs(F(sol.x)))
        if best is None or r < best[0]:
            best = (r, sol.x)
        if r < 1e-11:
            break
    r, x = best
    if not r < 1e-9:
        roll_near, z_near = x[1] * dref / b0, x[0] * dref
        found = _solve_transition(ws, roll_near, z_near)
        if found is not None:
            return found
        raise EquilibriumError(f"no elastic equilibrium found ({what}): vertical residual {r:.3g} "
                               f"(relative, in Q^(2/3)) after hybr and lm, and no contact transition "
                               f"balances the loads. {_diagnose(ws, roll_near)}")
    return x[1] * dref / b0, x[0] * dref, None


def _solve_transition(ws: _Wheelset, roll_near: float, z_near: float):
    """Equilibrium where the smooth solve failed, with a contact transition if needed: (roll, z, blend) or None.

    Where a wheel's candidate set changes discontinuously with the roll (a loaded point vanishes or
    appears, or the gap minimum hops along a conformal stretch), the wheel's vertical force jumps at
    that roll phi*; when the prescribed load lies inside the jump there is no smooth equilibrium.
    Here the roll is searched in one dimension: for each roll the height z balances the wheel w'
    without the jump (brentq), and the residual of wheel w is scanned over roll_near +- 2 mrad and
    bisected where it changes sign, to 1e-13 rad. A continuous root is a plain equilibrium. At a jump
    between rolls a and b = a + 1e-13 rad the transition state holds the roll at a: the points present
    on both sides carry their full Hertz force, those of side a only the fraction 1 - lam, those of
    side b only lam, and z and lam in [0, 1] balance both wheel loads (nested brentq). This is the
    limit of a regularisation that hands the load over across a roll interval shrinking to zero (the
    vehicle's 2-D tables do it across one cell with ``fade_gap``); it is continuous in the shift,
    lam running from 0 to 1 across the band of shifts the transition holds.
    """
    dref = ws.delta_ref
    eps = 4 * np.finfo(float).eps

    def resid(roll, z, wheel, blend=None):
        ws.blend = blend
        try:
            rows, _ = ws.state(roll, z)
        finally:
            ws.blend = None
        return ws.residual_wheel(*rows[wheel], z)

    def z_of(roll, o, blend=None):
        f = lambda z: resid(roll, z, o, blend)  # noqa: E731  decreasing in z (a higher wheelset carries less)
        lo, hi = z_near - dref, z_near + dref
        for _ in range(40):
            flo, fhi = f(lo), f(hi)
            if flo > 0.0 > fhi:
                return brentq(f, lo, hi, xtol=1e-16, rtol=eps, maxiter=200)
            width = hi - lo
            if not flo > 0.0:
                lo -= 2.0 * width
            if not fhi < 0.0:
                hi += 2.0 * width
        return math.nan

    for w in (0, 1):
        o = 1 - w

        def R(roll):
            z = z_of(roll, o)
            return resid(roll, z, w) if math.isfinite(z) else math.nan

        rolls = np.clip(roll_near + np.linspace(-2e-3, 2e-3, 41), -MAX_ROLL, MAX_ROLL)
        vals = [R(r) for r in rolls]
        brackets = [i for i in range(rolls.size - 1)
                    if math.isfinite(vals[i]) and math.isfinite(vals[i + 1]) and vals[i] * vals[i + 1] <= 0.0]
        brackets.sort(key=lambda i: abs(0.5 * (rolls[i] + rolls[i + 1]) - roll_near))
        for i in brackets[:4]:
            a, b, fa = float(rolls[i]), float(rolls[i + 1]), vals[i]
            while b - a > 1e-13:
                m = 0.5 * (a + b)
                fm = R(m)
                if not math.isfinite(fm):
                    break
                if fm * fa > 0.0:
                    a, fa = m, fm
                else:
                    b = m
            if b - a > 1e-13:
                continue
            za = z_of(a, o)
            if abs(fa) < 1e-9:
                return a, za, None

            def g(lam):
                z = z_of(a, o, (b, lam))
                return resid(a, z, w, (b, lam)) if math.isfinite(z) else math.nan

            g0, g1 = g(0.0), g(1.0)
            if not (math.isfinite(g0) and math.isfinite(g1)) or g0 * g1 > 0.0:
                continue
            lam = brentq(g, 0.0, 1.0, xtol=1e-15, rtol=eps, maxiter=200)
            z = z_of(a, o, (b, lam))
            if math.isfinite(z) and max(abs(resid(a, z, k, (b, lam))) for k in (0, 1)) < 1e-9:
                return a, z, (b, lam)
    return None


def _diagnose(ws: _Wheelset, roll_near: float) -> str:
    """Why no equilibrium: the nearest roll where a wheel's contact points jump (appear, vanish, move)."""

    def signature(roll):
        c = ws.contacts(roll)
        out = []
        for w in (c.left, c.right):
            if w.status in _DERAILED:
                out.append((w.status, ()))
            else:
                out.append((w.status, tuple((p.slot, math.degrees(p.contact_angle)) for p in w.points)))
        return out

    def text(sig):
        status, pts = sig
        if not pts:
            return f"none ({status})"
        return ", ".join(f"{slot} at {ang:.1f} deg" for slot, ang in pts)

    rolls = np.clip(roll_near + np.linspace(-2e-3, 2e-3, 401), -MAX_ROLL, MAX_ROLL)
    sigs = [signature(r) for r in rolls]
    jumps = []
    for i in range(rolls.size - 1):
        for w, side in enumerate(("left", "right")):
            a, b = sigs[i][w], sigs[i + 1][w]
            same = (a[0] == b[0] and len(a[1]) == len(b[1])
                    and all(p[0] == q[0] and abs(p[1] - q[1]) < 3.0 for p, q in zip(a[1], b[1])))
            if not same:
                jumps.append((abs(0.5 * (rolls[i] + rolls[i + 1]) - roll_near), rolls[i], rolls[i + 1], side, a, b))
    if not jumps:
        return ("The contact points vary continuously near that roll; the prescribed loads cannot be carried "
                "at this shift.")
    _, r0, r1, side, a, b = min(jumps, key=lambda j: j[0])
    if a[0] in _DERAILED or b[0] in _DERAILED:
        return (f"Between roll {r0 * 1e3:.3f} and {r1 * 1e3:.3f} mrad the {side} wheel's contact changes from "
                f"[{text(a)}] to [{text(b)}]: it leaves its rail before both wheel loads can be carried, so the "
                "wheelset has no equilibrium at this shift (it is derailing).")
    return (f"Between roll {r0 * 1e3:.3f} and {r1 * 1e3:.3f} mrad the {side} wheel's contact points change from "
            f"[{text(a)}] to [{text(b)}], so its vertical force jumps: the separate Hertz points of the geometry "
            "do not vary continuously there (profile regions merging or conforming, e.g. a flange root on the "
            "rail gauge corner).")


def _assemble(ws: _Wheelset, rows, Omega, roll, z) -> SteadyStateResult:
    case = ws.case
    c = ws.contacts(roll)
    wheels = []
    tot_lat = tot_long = yaw = 0.0
    resid = 0.0
    psi = case.yaw_rad
    for (wrows, off), wc, mu in zip(rows, (c.left, c.right), case.friction):
        sign = 1.0 if wc.side == "left" else -1.0
        pts = []
        lat = vert = lon = 0.0
        for r in wrows:
            p = r["p"]
            x_c = sign * p.rolling_radius * math.sin(psi) * math.tan(p.contact_angle)
            rec = _point_record(r, x_c, z)
            pts.append(rec)
            lat += rec.force_lateral_N
            vert += rec.force_vertical_N
            lon += rec.force_longitudinal_N
            yaw += (x_c * rec.force_lateral_N - (p.y - case.shift_m) * rec.force_longitudinal_N
                    + rec.spin_moment_Nm * math.cos(p.contact_angle))
        if not off:
            resid = max(resid, abs(vert - case.load_per_wheel_N) / case.load_per_wheel_N)
        Y = -sign * lat
        wheels.append(WheelResult(
            side=wc.side, status=wc.status, derailed=off, friction=mu, points=tuple(pts), Y_N=Y, Q_N=vert,
            Y_over_Q=Y / vert if (not off and vert != 0.0) else math.nan,
            lateral_force_N=lat, vertical_force_N=vert, longitudinal_force_N=lon,
            flange_tip_y_m=wc.flange_tip_y, flange_tip_z_m=wc.flange_tip_z,
            back_face_clearance_m=wc.back_face_clearance, engine_Y_N=lat, engine_Q_N=vert))
        tot_lat += lat
        tot_long += lon
    if any(w.derailed for w in wheels):
        status = "derailed"
    elif any(w.status == "flange_over_crown" for w in wheels):
        status = "flange_over_crown"
    else:
        status = "on_rail"
    text = _EQUILIBRIUM_TEXT[case.spin]
    if status == "derailed":
        text = "a wheel has no rail contact: its forces are zero; roll held at 0, height from the other wheel. " + text
    if ws.blend is not None:
        text = (f"contact transition: the roll sits where a wheel's contact points change (to 1e-13 rad); the load "
                f"passes from the outgoing to the incoming points, fraction {ws.blend[1]:.6f} transferred "
                "(points' load_fraction). " + text)
    return SteadyStateResult(case=case, status=status, roll_rad=roll, height_m=z, wheelset_spin_rad_s=Omega,
                             lateral_force_sum_N=tot_lat, longitudinal_force_sum_N=tot_long, yaw_moment_Nm=yaw,
                             left=wheels[0], right=wheels[1], residual=resid, equilibrium=text)
