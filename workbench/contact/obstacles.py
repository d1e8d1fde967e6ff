r"""Post-derailment contact: track-mounted obstacle features, candidate contact points on bodies, ballast.

One mechanism for everything a derailed wheel (or a low-reaching part of a
bogie) can strike: a table of **features** defined in track coordinates and a
table of **candidates** defined on bodies (the ETR500 approach of Santelia et
al.: potential contact points fixed a priori on the bodies, their penetration
into the obstacles evaluated at every step). Sleepers, fasteners and rails are
features built from the track structure; walls, guard rails and the KTH
guidance-element rail rectangles are added through the same table.

Track coordinates (s, y, z)
---------------------------
s is the plan arc length of the point's foot on the centreline
(:func:`workbench.track.track_project`), (d, dz) its plan offset and its height
above the centreline at s, and (y, z) the same offset rolled by the cant angle
phi about the centreline (``y = d cos phi - dz sin phi``, ``z = d sin phi +
dz cos phi``): z = 0 is the top-of-rail plane, y is in that plane, positive to
the left. Vectors (velocities, forces) are resolved in the frame
``Q = Rz(psi) Ry(-atan(grade)) Rx(-phi)`` (columns e_s, e_y, e_z); the
coordinate rates equal these components to first order in the grade and in
``kappa y`` (< 0.5 % for R > 200 m, |y| < 1 m), which the narrow phase below
neglects (features are treated as locally Cartesian boxes and planes).

Features (rows of :attr:`ObstacleSet.tables` ``[0]``)
-----------------------------------------------------
``box``   an axis-aligned box ``[s0, s1] x [y0, y1] x [z0, z1]`` whose edges are
          rounded with radius r_f (the core box shrunk by r_f, plus a ball):
          sleeper (top face, side faces, lateral ends, edges), fastener
          envelope, rail head (72 mm wide, rounded with the 60E1 gauge-corner
          radius 13 mm, or the KTH 72 x 158 mm rectangle with r_f = 0).
``plane`` a planar face (point, outward unit normal) active where the foot
          point of the contact lies inside an extent box; contact is lost
          deeper than ``depth`` (behind the wall): DCW or guard-rail faces,
          the KTH ``derailm_1`` planar boundaries.
``line``  a straight bar along the track, the line (y, z) for s in
          [s0, s1] inflated by a radius: a guard-rail head. Circle to line
          is solved exactly in any roll and yaw (the squared distance is a
          trigonometric polynomial of degree 2 in the circle angle: sampled,
          then Newton); the two chord-end minima of a disc are blended over
          20 um of penetration so the contact point passes continuously from
          one end to the other when the yaw changes sign. Open ends.

Each feature carries its law: ``lankarani_nikravesh`` or ``flores``
(F = K delta^n [1 + D(e) ddelta / v0], the generated kernels of
``derivations/impact_law.py``), or ``linear`` (F = k delta + c ddelta, the KTH
guidance element), all clipped at zero (never tensile); Coulomb friction
(generated ``coulomb_friction_force``) on the tangential slip of the material
point at the contact.

Candidates (rows of :attr:`CandidateSet.table`)
-----------------------------------------------
A candidate is a **core** -- a point (R = 0), a circle of radius R in the plane
normal to the axis a, or a cylinder (circle swept by +-h along a) -- inflated
by a rounding radius rho. A wheel is two candidates: the flange-tip torus
(core radius r0 + flange height - rho_f, rho_f = flange-tip radius 12 mm for
S1002) and the tread cylinder (radius r0 - rho_t, half-width h, edge radius
rho_t).

*Choice for the wheel* -- closed forms, no point sets. A ring of points on
the rim would need millimetre spacing: against a sleeper edge (a corner in the
side view) the gap seen by discrete points is wrong by up to half the point
spacing, which is larger than the penetrations (mm) themselves. Instead:

* against a plane the circle's support point ``C - R u/|u|``,
  ``u = n - (n.a) a``, is exact for any roll and yaw;
* against a box the candidate is represented as its side-view disc (radius R
  in the (s, z) plane) times its lateral extent; for such product sets the
  signed distance is exact: ``sqrt(g_sz^2 + g_y^2)`` when separated in both,
  else ``max(g_sz, g_y)`` (the minimum translation). g_sz is the exact
  disc-to-rectangle distance, so top face, edge and side face of a sleeper
  hand over continuously. The disc passes through the point B of the core's
  bottom line (``P + t A``, P the lowest point of the rolled circle, t in
  [-h, h] restricted to the part over the box laterally) whose disc is
  nearest the rectangle: the side-view distance is convex along that line,
  so its minimum is at an end of the part, at the projection of a rectangle
  corner or where the line crosses a side (all evaluated; the side-view disc
  centre inside the rectangle, a penetration > R, is outside this
  argument). For a level cylinder over the box top this is the old choice
  (the lower end; t = 0 when level), but it is continuous in the roll when
  the cylinder is also yawed (choosing the lower end by the sign of A_z
  made B jump by 2 h A_s at zero roll, a jump of the gap at an edge). The
  yaw of the wheel relative to the track is otherwise neglected in this
  projection (the side-view curvature radius is R cos^2(yaw): 1.5 % at 7
  deg); roll is kept through the lowest point. The lateral extent is taken
  where the plane of the rolled disc is at the box height nearest the
  centre (``y_L = C_y - A_z (z_r - C_z) / A_y``, z_r the box's core height
  clamped to ``[C_z - R cos(roll), C_z]``), plus ``+-h |A_y|``: a rolled
  wheel beside a rail head or a guard-rail head meets it at the head's
  height, not at its own lowest point (the lowest point was used before:
  2.5 mm off at 0.1 rad roll for a head 25 mm above it, and the roll moment
  of the lateral force had the lever arm R instead of ``C_z - z_r``). For
  ``|A_y| < 0.5`` (no wheel) and for a point the lowest point's y is kept.

Conservative box contact (penetration rate and point of application)
--------------------------------------------------------------------
The side-view disc is not the candidate's true shape: it does not move with
the body as a rigid set (its centre is ``B + R e_z``, not the circle centre
C; a spin about the axis leaves it unchanged). Taking the penetration rate
as ``-v_p . n`` with the material velocity of the true circle at the contact
(the earlier choice) made rate and gap disagree by about ``omega R roll^2``
and the contact created energy: a wheelset rolled 0.1 rad gained 24 J
against 3.5 kJ dissipated, one landing rolled ~0.12 rad on a fastening
4.6 kJ against 54 kJ. Now the gap ``g(C, A)`` -- a function of the centre
and the axis only, hence of the pose, spin-invariant -- is differentiated
exactly (:func:`_box_gap` returns its gradients; chain rule through the
lowest point ``P = C - R u/|u|``, ``u = e_z - A_z A``, through ``B = P + t
A`` with t fixed, on a lateral face (``t = (y_face - y_L) / A_y``) or at an
interior minimum (where d g / dt = 0), and through the lateral gap ``g_y =
+-y_L - h |A_y| + const``): ``dg/dt = a . v_C + g_rot . omega`` with ``a =
dg/dC`` and ``g_rot = A x dg/dA`` (``dA = omega x A dt``). The penetration
rate is ``-dg/dt`` and the normal force is the generalized force of the
potential ``E(delta(q))``: force ``f a`` and moment ``f g_rot`` about C (f
the law's force). Its power is then exactly ``-f d(delta)/dt``, so the
elastic part ``K delta^n`` is conservative (its work is ``-dE``) and the
hysteresis part ``(f - K delta^n) d(delta)/dt`` is what it dissipates, for
any roll, yaw and spin. The wrench is applied as the force ``f a`` on its
line of action, at the point of it nearest the narrow-phase contact point,
plus the pure moment along a (zero except at a three-dimensional box corner,
where the representation has no yaw moment; ``feature_load`` records the
force and that point, not the pure moment). Friction acts at the same point,
against the tangential material slip there (normal ``a/|a|``), so its power
``-F_t |v_t|`` is never positive. ``|a| = 1`` except when t sits on a
lateral face of the box (a tilted cylinder's end over a box side), where
``|a| > 1``: the force is then ``f |a|`` (normal_force_sum_N). For the
plane (exact support point) and the line (exact nearest circle point) the
rate of the gap equals ``-v_p . n`` at the contact (envelope theorem), so
``a = n`` and ``g_rot = (x - C) x n``; the line's blend of its two chord-end
contacts uses the blended gradient ``w1 grad_1 + w2 grad_2`` (the forces at
the two ends; a cylinder core against a line uses the cross-section at the
line's projection on the axis, not the nearest one, which is not exact --
the guard-rail candidate is a torus). Tests: tests/contact/test_obstacle_energy.py (work of the
contact force on prescribed rolled, yawed, spinning trajectories against
elastic energy and dissipation).

Guard rail (Sun 2018, eqs. 1-2; :class:`GuardRail`, :func:`guard_rail_features`)
-------------------------------------------------------------------------------
A guard rail inside a running rail is one long ``line`` feature (the head: a
round bar of radius r_h centred H_gt above the rail top, its face L_gb from the
back of a centred wheelset; a rounded box is the alternative) with the law ``guard_rail``: Hertz ``F = C_H d_H^1.5`` in
series with the lateral support K_gr (``d = d_H + F / K_gr``, solved by
:func:`series_hertz_split`; stored energy ``(2/5) C_H d_H^2.5 + F^2 /
(2 K_gr)``), optional damping, Coulomb friction, never tensile. C_H comes
from the contacting radii (:func:`guard_rail_hertz_coefficient`). The wheel
side is :func:`flange_back_candidate`: a torus inside the profile whose
outer side is the flange back face, so that against the head the gap is
the lateral distance of the flat face while the face reaches the head line.
Parameters: ``data/obstacles/overturning_guard_rail.toml``
(:func:`load_guard_rail_parameters`); a quasi-static push without the engine:
:func:`guard_rail_push`.

Impact-velocity state
---------------------
The hysteresis laws need the normal approach speed v0 of each impact. The
caller owns ``contact_state[n_candidates, MAX_ACTIVE, N_SLOT]`` (see
:func:`new_contact_state`): slot columns ``SLOT_FEATURE`` (-1 free),
``SLOT_V0``, ``SLOT_TOUCHED``, ``SLOT_EVENT`` (-1 at allocation, free for the
caller's event bookkeeping), ``SLOT_FORCE`` (last normal force). With
``update=True`` an evaluation stores v0 = the penetration rate at first touch
and frees the slots of pairs no longer in contact; with ``update=False`` (the
intermediate stages of a Runge-Kutta step) it only reads, using the current
rate as a provisional v0 for a pair not yet stored. The ballast is the pseudo
feature ``n_features``.

Ballast (law stated in :class:`BallastLaw`)
-------------------------------------------
Below the ballast surface -- in the cribs between sleepers and on the shoulder
beyond the sleeper ends -- a candidate feels a Winkler bed: vertical pressure
``C_b x depth`` over its footprint, i.e. ``F_z = C_b V(p) f`` with V the
displaced volume at sinkage p and f the part of the footprint not over a
sleeper, Flores hysteresis with restitution e_b, and granular inertial drag
``rho_b C_d A |v| v`` (Katsuragi & Durian 2007); horizontally a rate-
independent ploughing resistance ``F_z sqrt(p / (2 R - p))`` (the bearing
pressure on the loaded front half of a rigid wheel is inclined by half the
contact angle; R the candidate's radius in the direction of motion) and the
inertial drag, both against the shape velocity u of the lowest point (the
spin about the axis removed), plus Coulomb friction mu_b F_z on the material
slip there. The bed's pressure on a rim is radial, so the resultant of
ploughing and drag passes through the axis: it is applied at the lowest
point without its moment about the axis, and its power ``F_h . u`` is never
positive (applied at the lowest point with that moment, as before, a wheel
spinning faster than it rolls was pushed by it: -2.6 kW of "dissipation" at
twice the rolling speed without friction, tests/contact/test_obstacle_energy.py).
Not conservative, documented: the footprint fraction off the sleepers, the
shoulder slope and the axis-dependence of the displaced volume (its moment
is not applied) change the bed's stored energy without work where they vary.

Compiled entry points: :func:`candidate_forces` (one candidate, track frame),
:func:`obstacle_forces` (all candidates from body states in global
coordinates, forces and moments about each body origin in global), and the
transforms :func:`track_frame`, :func:`global_to_track`,
:func:`track_to_global`.

References
----------
Santelia, Bruni, Corradi et al., post-derailment multibody model with a-priori
candidate contact points (ETR500 trainset, DCW and guard rails), ref. 17 of the
ETR500 paper in ``../shared/papers``.
Brabie, D., Andersson, E. (2009). On minimizing derailment risks and
consequences for passenger trains at higher speeds. Proc. IMechE F 223,
543-566 (secs. 3.1, 3.3.2: sleepers, the derailm_1 element, the 72 x 158 mm
rail rectangle).
Lankarani, H.M., Nikravesh, P.E. (1990). J. Mech. Des. 112, 369-376; Flores,
P. et al. (2011). Multibody Syst. Dyn. 25, 357-375.
Katsuragi, H., Durian, D.J. (2007). Unified force law for granular impact
cratering. Nature Physics 3, 420-423 (depth force plus inertial v^2 drag).
Wong, J.Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, ch. 2 (rigid
wheel on deformable ground: pressure-sinkage, motion resistance).
Esveld, C. (2001). Modern Railway Track, 2nd ed., MRT-Productions, sec. 7
(ballast bed modulus).
Sun, Y.Q. (2018). Mitigating train derailments due to sharp curve and
overspeed. Front. Mech. Eng. 4:8 (``../shared/papers/overturning-guard-rail-sharp-curve.txt``:
guard rail K_gr, L_gb, H_gt, eqs. 1-2).
Johnson, K.L. (1985). Contact Mechanics, ch. 4 (Hertz constant of the guard-rail contact).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, fields
from pathlib import Path

import numba
import numpy as np
import pandas as pd

from .. import kernels
from .. import params as _p
from ..track.alignment import (CANT_ANGLE, GRADE, HEADING, N_STATE, X, Y, Z, Alignment, track_project,
                               track_rotation, track_state)
from .hertz import STEEL, ContactMaterial, curvatures_from_radii, ellipse_coefficients, hertz_stiffness
from ..track.structure import TrackStructure
from ..track.structure import sleeper_window as _window  # [lo, hi) of sorted values within s +- half

__all__ = [
    "FEATURE_KINDS", "LAW_KINDS", "MAX_ACTIVE", "N_SLOT", "OUT_NAMES", "N_OUT", "N_WORK",
    "ContactLaw", "BoxFeature", "PlaneFeature", "feature", "BallastLaw", "ObstacleSet",
    "ContactCandidate", "CandidateSet", "WheelGeometry", "wheel_candidates",
    "FastenerEnvelope", "RailHead", "SleeperBody", "ObstacleParameters", "load_obstacle_parameters",
    "available_obstacle_parameters", "read_parameter_sections", "track_obstacles", "guidance_rail_features",
    "new_contact_state",
    "track_frame", "global_to_track", "track_to_global", "candidate_forces", "obstacle_forces",
    "evaluate_candidate",
    "LineFeature", "FlangeBackGeometry", "flange_back_geometry", "flange_back_candidate", "GuardRail",
    "GuardRailHertz",
    "guard_rail_hertz_coefficient", "guard_rail_features", "GuardRailWheelset", "GuardRailParameters",
    "load_guard_rail_parameters", "series_hertz_split", "guard_rail_force", "guard_rail_energy",
    "guard_rail_push",
]

DATA_DIR = Path(__file__).resolve().parents[2] / "data" / "obstacles"

# generated kernels (derivations/impact_law.py, derivations/hertz_contact.py), called from compiled code
lankarani_nikravesh_force = kernels.get("lankarani_nikravesh_force").function
flores_force = kernels.get("flores_force").function
coulomb_friction_force = kernels.get("coulomb_friction_force").function

# -- feature table ------------------------------------------------------------------------------
FEATURE_KINDS = ("box", "plane", "line")
KIND_BOX, KIND_PLANE, KIND_LINE = 0, 1, 2
LAW_KINDS = ("lankarani_nikravesh", "flores", "linear", "guard_rail")
LAW_LN, LAW_FLORES, LAW_LINEAR, LAW_GUARD = 0, 1, 2, 3

(F_KIND, F_S0, F_S1, F_Y0, F_Y1, F_Z0, F_Z1, F_RADIUS, F_PS, F_PY, F_PZ, F_NS, F_NY, F_NZ, F_DEPTH,
 F_LAW, F_K, F_N, F_E, F_C, F_MU, F_VMIN, F_VFRIC, F_GROUP, F_INDEX, F_KSUP) = range(26)
N_FCOL = 26
"""Feature-table columns; ``F_KSUP`` (support stiffness of a ``guard_rail`` law [N/m], else 0) is appended last."""

# -- candidate table ----------------------------------------------------------------------------
(C_BODY, C_PX, C_PY, C_PZ, C_AX, C_AY, C_AZ, C_R, C_H, C_RHO, C_BALLAST) = range(11)
N_CCOL = 11

# -- ballast parameter vector -------------------------------------------------------------------
(B_ON, B_ZS, B_HALF_LEN, B_SHOULDER, B_SLOPE, B_WIDTH, B_C, B_E, B_VMIN, B_MU, B_VFRIC, B_RHO, B_CD,
 B_RMIN) = range(14)
N_BCOL = 14

# -- meta vector --------------------------------------------------------------------------------
M_MAX_SHORT, M_N_FEATURES, M_N_GROUPS = range(3)

# -- contact state slots ------------------------------------------------------------------------
MAX_ACTIVE = 8
"""Simultaneous contacts one candidate can hold (a wheel touches at most ~3: sleeper, fastener, rail)."""
SLOT_FEATURE, SLOT_V0, SLOT_TOUCHED, SLOT_EVENT, SLOT_FORCE = range(5)
N_SLOT = 5

# -- output row of one candidate ----------------------------------------------------------------
OUT_NAMES = ("force_s_N", "force_y_N", "force_z_N", "moment_s_N_m", "moment_y_N_m", "moment_z_N_m",
             "force_x_global_N", "force_y_global_N", "force_z_global_N",
             "moment_x_global_N_m", "moment_y_global_N_m", "moment_z_global_N_m",
             "s_m", "y_m", "z_m", "max_penetration_m", "n_active", "normal_force_sum_N",
             "elastic_energy_J", "ballast_sinkage_m", "ballast_force_s_N", "ballast_force_y_N",
             "ballast_force_z_N", "slot_overflow", "deepest_feature", "lowest_point_z_m", "dissipated_power_W")
(OUT_FS, OUT_FY, OUT_FZ, OUT_MS, OUT_MY, OUT_MZ, OUT_FXG, OUT_FYG, OUT_FZG, OUT_MXG, OUT_MYG, OUT_MZG,
 OUT_S, OUT_Y, OUT_Z, OUT_MAX_PEN, OUT_N_ACTIVE, OUT_NORMAL_SUM, OUT_ENERGY, OUT_SINKAGE, OUT_BFS, OUT_BFY,
 OUT_BFZ, OUT_OVERFLOW, OUT_DEEPEST, OUT_LOWEST_Z, OUT_DISS) = range(len(OUT_NAMES))
# OUT_DISS: power the candidate's forces take out of the bodies beyond the rate of OUT_ENERGY [W]:
# hysteresis (F_n - K delta^n) ddelta, friction, and the ballast's non-elastic terms at the body's material
# velocity (added for the engine's energy bookkeeping, workbench.solve.elements.obstacle)
N_OUT = len(OUT_NAMES)

# -- workspace layout of obstacle_forces --------------------------------------------------------
W_STATE = 0                     # N_STATE track-state entries
W_Q = W_STATE + N_STATE         # 9: frame matrix, row-major
W_POS = W_Q + 9                 # 3: candidate centre, track coordinates
W_AXIS = W_POS + 3              # 3: axis, track frame
W_VEL = W_AXIS + 3              # 3: velocity of the centre, track frame
W_OMEGA = W_VEL + 3             # 3: angular velocity, track frame
N_WORK = W_OMEGA + 3

_EPS_AXIS = 1e-12   # [-] |n_perp|^2 below which a circle's plane is taken as parallel to the face
_EPS_DIST = 1e-15   # [m] distance below which a direction is undefined (exact touching of cores)
# [-] |A_y| from which a box's lateral gap uses the plane of the rolled disc (below: the bottom point; an axis
# this far across the track is no wheel, so the switch is never crossed by one)
_AY_PLANE = 0.5
_PROJECT_WINDOW = 5.0  # [m] half-width of the track_project search around the last foot point
_LINE_SAMPLES = 32  # angles sampled on a circle against a line feature (11.25 deg: both minima resolved)
# [m] penetration difference over which the two chord-end contacts of a disc on a line are blended (a
# regularization: without it the contact of a wheel on a guard-rail head would jump 0.3 m along the track
# when the yaw changes sign; 20 um is 0.2 % of a 10 mm clearance, a band of 0.13 mrad of yaw for the
# 0.15 m half-chord, and costs at most 20 um of penetration once one end dominates)
_LINE_BLEND = 2e-5


# ============================================================================================
# parameter records
# ============================================================================================

@dataclass(frozen=True)
class ContactLaw:
    """Normal law and friction of one feature.

    Parameters
    ----------
    kind : str
        ``"lankarani_nikravesh"`` (D = 3(1 - e^2)/4, valid for e >= ~0.9),
        ``"flores"`` (D = 8(1 - e)/(5e), any e), ``"linear"``
        (F = K delta + c ddelta, the KTH guidance element) or
        ``"guard_rail"`` (Hertz contact ``F = K d_H^1.5`` in series with the
        linear support ``support_stiffness``, plus ``c ddelta``; see
        :func:`series_hertz_split`).
    K : float
        Stiffness [N/m^n] (``linear``: [N/m]; ``guard_rail``: the Hertz
        constant C_H [N/m^1.5]), > 0.
    n : float
        Force exponent [-], in [1, 3] (``linear``: must be 1; ``guard_rail``:
        must be 1.5).
    e : float
        Coefficient of restitution the law is built for, in (0, 1]
        (not used by ``linear`` and ``guard_rail``).
    c : float
        Linear damping [N s/m], >= 0 (``linear`` and ``guard_rail`` only).
    mu : float
        Coulomb friction coefficient [-], >= 0.
    v_min : float
        Lower bound of the impact velocity v0 in the damping term [m/s], > 0:
        bounds the hysteresis damping of contacts that start grazing (a wheel
        rolling from the rail onto a sleeper).
    v_friction : float
        Regularization velocity of the friction law [m/s], > 0.
    support_stiffness : float
        ``guard_rail`` only: lateral stiffness of the device's support in
        series with the Hertz contact [N/m], > 0 (``math.inf``: a rigid
        support, pure Hertz). Must stay ``math.inf`` for the other laws.

    References
    ----------
    Lankarani & Nikravesh (1990); Flores et al. (2011); Brabie & Andersson
    (2009), sec. 3.3.2 (linear guidance element); Sun (2018), eqs. (1)-(2)
    (guard rail: Hertz normal force, Coulomb friction, 250 MN/m support).
    """

    kind: str
    K: float
    n: float = 1.0
    e: float = 0.4
    c: float = 0.0
    mu: float = 0.0
    v_min: float = 0.05
    v_friction: float = 0.01
    support_stiffness: float = math.inf

    def __post_init__(self):
        _p.choice("kind", self.kind, LAW_KINDS)
        _p.positive("K", self.K, "N/m^n")
        _p.in_range("n", self.n, 1.0, 3.0, unit="-")
        if self.kind == "linear" and self.n != 1.0:
            raise _p.ParameterError("n", self.n, "1 for a 'linear' law", "-")
        if self.kind == "guard_rail" and self.n != 1.5:
            raise _p.ParameterError("n", self.n, "1.5 for a 'guard_rail' law (Hertz point contact)", "-")
        _p.in_range("e", self.e, 0.0, 1.0, low_open=True, unit="-")
        _p.non_negative("c", self.c, "N s/m")
        if self.kind not in ("linear", "guard_rail") and self.c != 0.0:
            raise _p.ParameterError("c", self.c, "0 unless kind = 'linear' or 'guard_rail' (the hysteresis laws "
                                    "damp through e)", "N s/m")
        ks = _p._as_float("support_stiffness", self.support_stiffness, "N/m")
        if self.kind == "guard_rail":
            if not ks > 0.0:
                raise _p.ParameterError("support_stiffness", self.support_stiffness,
                                        "> 0 (math.inf for a rigid support)", "N/m")
        elif ks != math.inf:
            raise _p.ParameterError("support_stiffness", self.support_stiffness,
                                    "math.inf unless kind = 'guard_rail' (only that law has a support in series)",
                                    "N/m")
        _p.non_negative("mu", self.mu, "-")
        _p.positive("v_min", self.v_min, "m/s")
        _p.positive("v_friction", self.v_friction, "m/s")

    def row_values(self) -> dict:
        return {F_LAW: LAW_KINDS.index(self.kind), F_K: self.K, F_N: self.n, F_E: self.e, F_C: self.c,
                F_MU: self.mu, F_VMIN: self.v_min, F_VFRIC: self.v_friction,
                F_KSUP: self.support_stiffness if self.kind == "guard_rail" else 0.0}


def _extent(lo_name, lo, hi_name, hi, unit="m"):
    a = _p.finite(lo_name, lo, unit)
    b = _p.finite(hi_name, hi, unit)
    if not b > a:
        raise _p.ParameterError(hi_name, hi, f"> {lo_name} = {a:g} (a feature needs a positive extent)", unit)
    return a, b


@dataclass(frozen=True)
class BoxFeature:
    """Axis-aligned box in track coordinates with edges rounded by ``edge_radius``.

    Parameters
    ----------
    s_start, s_end : float
        Extent along the track [m], ``s_end > s_start``.
    y_min, y_max : float
        Lateral extent [m], ``y_max > y_min``.
    z_min, z_max : float
        Vertical extent [m] (z = 0 at top of rail), ``z_max > z_min``.
    law : ContactLaw
    edge_radius : float
        Rounding of all edges [m], >= 0 and at most half the smallest extent.
    group : str
        Label for output grouping (``"sleeper"``, ``"fastener"``, ``"rail"``, ...).
    index : int
        Caller's index (sleeper number, rail side, ...), -1 if none.
    """

    s_start: float
    s_end: float
    y_min: float
    y_max: float
    z_min: float
    z_max: float
    law: ContactLaw
    edge_radius: float = 0.0
    group: str = "other"
    index: int = -1

    def __post_init__(self):
        _extent("s_start", self.s_start, "s_end", self.s_end)
        _extent("y_min", self.y_min, "y_max", self.y_max)
        _extent("z_min", self.z_min, "z_max", self.z_max)
        smallest = min(self.s_end - self.s_start, self.y_max - self.y_min, self.z_max - self.z_min)
        _p.in_range("edge_radius", self.edge_radius, 0.0, 0.5 * smallest, unit="m")
        if not isinstance(self.law, ContactLaw):
            raise _p.ParameterError("law", self.law, "a ContactLaw")

    kind = "box"

    def row(self, group_code: int) -> np.ndarray:
        r = np.zeros(N_FCOL)
        r[F_KIND] = KIND_BOX
        r[F_S0], r[F_S1], r[F_Y0], r[F_Y1], r[F_Z0], r[F_Z1] = (self.s_start, self.s_end, self.y_min, self.y_max,
                                                                self.z_min, self.z_max)
        r[F_RADIUS] = self.edge_radius
        for k, v in self.law.row_values().items():
            r[k] = v
        r[F_GROUP] = group_code
        r[F_INDEX] = self.index
        return r


@dataclass(frozen=True)
class PlaneFeature:
    """Planar face: contact where the foot point lies in the extent box, down to ``depth`` behind the face.

    Parameters
    ----------
    point : (3,) sequence
        A point of the face, track coordinates (s, y, z) [m].
    normal : (3,) sequence
        Outward normal (into free space), track frame; normalized here.
    s_start, s_end, y_min, y_max, z_min, z_max : float
        Extent box of the face [m]; each upper bound > its lower bound (use a
        thin range, e.g. +-1 mm, across the face).
    depth : float
        Penetration beyond which the point counts as behind the feature [m], > 0.
    law : ContactLaw
    group, index
        As for :class:`BoxFeature`.
    """

    point: tuple
    normal: tuple
    s_start: float
    s_end: float
    y_min: float
    y_max: float
    z_min: float
    z_max: float
    law: ContactLaw
    depth: float = 0.1
    group: str = "wall"
    index: int = -1

    def __post_init__(self):
        pt = np.asarray(self.point, dtype=float)
        nv = np.asarray(self.normal, dtype=float)
        if pt.shape != (3,) or not np.all(np.isfinite(pt)):
            raise _p.ParameterError("point", self.point, "three finite track coordinates (s, y, z)", "m")
        norm = float(np.linalg.norm(nv)) if nv.shape == (3,) else 0.0
        if nv.shape != (3,) or not np.isfinite(norm) or norm < 1e-9:
            raise _p.ParameterError("normal", self.normal, "a non-zero finite 3-vector (s, y, z)")
        object.__setattr__(self, "point", tuple(float(v) for v in pt))
        object.__setattr__(self, "normal", tuple(float(v) for v in nv / norm))
        _extent("s_start", self.s_start, "s_end", self.s_end)
        _extent("y_min", self.y_min, "y_max", self.y_max)
        _extent("z_min", self.z_min, "z_max", self.z_max)
        _p.positive("depth", self.depth, "m")
        if not isinstance(self.law, ContactLaw):
            raise _p.ParameterError("law", self.law, "a ContactLaw")

    kind = "plane"

    def row(self, group_code: int) -> np.ndarray:
        r = np.zeros(N_FCOL)
        r[F_KIND] = KIND_PLANE
        r[F_S0], r[F_S1], r[F_Y0], r[F_Y1], r[F_Z0], r[F_Z1] = (self.s_start, self.s_end, self.y_min, self.y_max,
                                                                self.z_min, self.z_max)
        r[F_PS], r[F_PY], r[F_PZ] = self.point
        r[F_NS], r[F_NY], r[F_NZ] = self.normal
        r[F_DEPTH] = self.depth
        for k, v in self.law.row_values().items():
            r[k] = v
        r[F_GROUP] = group_code
        r[F_INDEX] = self.index
        return r


@dataclass(frozen=True)
class LineFeature:
    """Straight bar along the track: the line at (y, z) for s in [s_start, s_end], inflated by ``radius``.

    A guard-rail or check-rail head seen as a round bar. Its narrow phase
    (circle to line) is exact for points, circles and tori in any roll and
    yaw -- a yawed wheel's back face touches it at the end of the chord the
    head line cuts from the face, ahead of or behind the axle -- where the box
    neglects yaw. The ends are open: there is no contact beyond them.

    Parameters
    ----------
    s_start, s_end : float
        Extent along the track [m], ``s_end > s_start``.
    y, z : float
        Position of the line in track coordinates [m].
    radius : float
        Bar radius [m], >= 0.
    law : ContactLaw
    group, index
        As for :class:`BoxFeature`.
    """

    s_start: float
    s_end: float
    y: float
    z: float
    radius: float
    law: ContactLaw
    group: str = "guard_rail"
    index: int = -1

    def __post_init__(self):
        _extent("s_start", self.s_start, "s_end", self.s_end)
        _p.finite("y", self.y, "m")
        _p.finite("z", self.z, "m")
        _p.non_negative("radius", self.radius, "m")
        if not isinstance(self.law, ContactLaw):
            raise _p.ParameterError("law", self.law, "a ContactLaw")

    kind = "line"

    @property
    def y_min(self) -> float:
        return self.y - self.radius

    @property
    def y_max(self) -> float:
        return self.y + self.radius

    @property
    def z_min(self) -> float:
        return self.z - self.radius

    @property
    def z_max(self) -> float:
        return self.z + self.radius

    def row(self, group_code: int) -> np.ndarray:
        r = np.zeros(N_FCOL)
        r[F_KIND] = KIND_LINE
        r[F_S0], r[F_S1] = self.s_start, self.s_end
        r[F_Y0], r[F_Y1], r[F_Z0], r[F_Z1] = self.y_min, self.y_max, self.z_min, self.z_max   # bounding box
        r[F_RADIUS] = self.radius
        r[F_PS], r[F_PY], r[F_PZ] = self.s_start, self.y, self.z
        for k, v in self.law.row_values().items():
            r[k] = v
        r[F_GROUP] = group_code
        r[F_INDEX] = self.index
        return r


def feature(kind: str, **kwargs):
    """Build a feature by kind name: ``feature("box", s_start=..., ...)``, ``"plane"`` or ``"line"``."""
    _p.choice("kind", kind, FEATURE_KINDS)
    return {"box": BoxFeature, "plane": PlaneFeature, "line": LineFeature}[kind](**kwargs)


@dataclass(frozen=True)
class BallastLaw:
    r"""Ballast resistance to a candidate sunk below the ballast surface (cribs and shoulders).

    The surface lies ``surface_below_sleeper_top`` below the sleeper top for
    ``|y| <= L/2 + shoulder_width`` (L the sleeper length) and falls away at
    ``1 : shoulder_slope`` (vertical : horizontal) beyond. For a sinkage p of
    the candidate's lowest point below the surface, with footprint semi-axes
    ``a = sqrt(2 R_a p)`` (along the motion, R_a the candidate's outer radius)
    and ``b = sqrt(2 R_b min(p, R_b))`` (across, R_b its rounding radius) and
    cylinder half-width h:

    * vertical: ``F_z = C_b V f [1 + D(e_b) p'/v0] + rho_b C_d A_z p'^2``
      (second term while sinking), ``V = a p (pi b / 2 + 8 h / 3)`` the
      displaced volume of the paraboloid cap, f the part of the footprint
      not over a sleeper, D the Flores factor;
    * horizontal, per direction i = s, y: ``-F_z mu_p,i w_i / |w| - mu_b F_z
      v_i / |v| - rho_b C_d A_i |w_i| w_i`` with w the velocity of the shape
      (spin excluded), v the material slip velocity, ploughing coefficients
      ``mu_p = sqrt(p / (2 R - p))`` (<= 1) with R = R_a along s and R_b
      across, and projected areas A_s (frontal), A_y (side), A_z (footprint).

    Every term opposes the motion or vanishes: the law only dissipates, apart
    from the elastic ``C_b V f`` which it stores (energy ``C_b f int V dp``).

    Parameters
    ----------
    surface_below_sleeper_top : float
        Depth of the ballast surface below the sleeper top [m], >= 0.
    shoulder_width : float
        Flat shoulder beyond the sleeper ends [m], >= 0.
    shoulder_slope : float
        Horizontal run per unit drop of the shoulder slope [-], > 0.
    bedding_modulus : float
        Winkler modulus C_b [N/m^3], > 0.
    e : float
        Restitution of the Flores hysteresis, in (0, 1].
    v_min : float
        Lower bound of v0 [m/s], > 0.
    mu : float
        Steel-on-ballast friction mu_b [-], >= 0.
    v_friction : float
        Regularization velocity of friction and ploughing [m/s], > 0.
    density : float
        Bulk density rho_b [kg/m^3], >= 0.
    drag_coefficient : float
        C_d of the inertial drag [-], >= 0.
    min_radius : float
        Radius given to a bare point (R = rho = 0) [m], > 0.

    References
    ----------
    Winkler bed and ballast bed modulus: Esveld (2001), sec. 7. Rigid wheel
    on deformable ground: Wong (2008), ch. 2. Inertial drag in granular
    media: Katsuragi & Durian (2007). Flores et al. (2011) for the hysteresis.
    """

    surface_below_sleeper_top: float = 0.02
    shoulder_width: float = 0.40
    shoulder_slope: float = 1.5
    bedding_modulus: float = 5e7
    e: float = 0.2
    v_min: float = 0.05
    mu: float = 0.5
    v_friction: float = 0.01
    density: float = 1700.0
    drag_coefficient: float = 1.0
    min_radius: float = 0.005

    def __post_init__(self):
        _p.non_negative("surface_below_sleeper_top", self.surface_below_sleeper_top, "m")
        _p.non_negative("shoulder_width", self.shoulder_width, "m")
        _p.positive("shoulder_slope", self.shoulder_slope, "-")
        _p.positive("bedding_modulus", self.bedding_modulus, "N/m^3")
        _p.in_range("e", self.e, 0.0, 1.0, low_open=True, unit="-")
        _p.positive("v_min", self.v_min, "m/s")
        _p.non_negative("mu", self.mu, "-")
        _p.positive("v_friction", self.v_friction, "m/s")
        _p.non_negative("density", self.density, "kg/m^3")
        _p.non_negative("drag_coefficient", self.drag_coefficient, "-")
        _p.positive("min_radius", self.min_radius, "m")


@dataclass(frozen=True)
class SleeperBody:
    """What the obstacle layer needs beyond :class:`workbench.track.SleeperGeometry`.

    Parameters
    ----------
    height : float
        Depth of the sleeper box below its top [m], > 0.
    edge_radius : float
        Rounding of the sleeper's edges [m], >= 0.
    """

    height: float = 0.20
    edge_radius: float = 0.01

    def __post_init__(self):
        _p.positive("height", self.height, "m")
        _p.non_negative("edge_radius", self.edge_radius, "m")


@dataclass(frozen=True)
class FastenerEnvelope:
    """Box enclosing one fastening (clip and shoulder) on one side of a rail seat.

    Parameters
    ----------
    length : float
        Extent along the track, centred on the sleeper [m], > 0.
    inner_offset, outer_offset : float
        Lateral distances of the box from the rail centre line [m],
        ``0 < inner_offset < outer_offset``.
    height : float
        Top of the box above the sleeper top [m], > 0.
    edge_radius : float
        Rounding [m], >= 0.
    """

    length: float = 0.08
    inner_offset: float = 0.05
    outer_offset: float = 0.12
    height: float = 0.06
    edge_radius: float = 0.005

    def __post_init__(self):
        _p.positive("length", self.length, "m")
        _p.positive("inner_offset", self.inner_offset, "m")
        _extent("inner_offset", self.inner_offset, "outer_offset", self.outer_offset)
        _p.positive("height", self.height, "m")
        _p.non_negative("edge_radius", self.edge_radius, "m")


@dataclass(frozen=True)
class RailHead:
    """Rail as an obstacle: a rectangle of the head width over the rail height, top corners rounded.

    Parameters
    ----------
    width : float
        Head width [m] (60E1 / UIC60: 0.072).
    height : float
        From the rectangle's top down to the rail foot [m] (KTH: 0.158 below a top 14 mm under ToR).
    top_below_rail_top : float
        Rectangle top below the top of rail [m], >= 0 (KTH: 0.014; 0 with R13 corners for a wheel on the crown).
    edge_radius : float
        Corner rounding [m], >= 0 (60E1 gauge corner: 0.013).
    """

    width: float = 0.072
    height: float = 0.172
    top_below_rail_top: float = 0.0
    edge_radius: float = 0.013

    def __post_init__(self):
        _p.positive("width", self.width, "m")
        _p.positive("height", self.height, "m")
        _p.non_negative("top_below_rail_top", self.top_below_rail_top, "m")
        _p.in_range("edge_radius", self.edge_radius, 0.0, 0.5 * self.width, unit="m")


# ============================================================================================
# candidates
# ============================================================================================

@dataclass(frozen=True)
class ContactCandidate:
    """A potential contact on a body: a rounded point, torus or cylinder.

    Parameters
    ----------
    body : int
        Index of the body carrying it, >= 0.
    point : (3,) sequence
        Centre of the core in the body frame [m].
    axis : (3,) sequence
        Axis of the circle / cylinder in the body frame (normalized here);
        ignored for a point.
    radius : float
        Core circle radius R [m], >= 0 (0: a point).
    half_width : float
        Half-length h of the cylinder along the axis [m], >= 0.
    rounding : float
        Rounding radius rho added all round [m], >= 0.
    ballast : bool
        Whether the ballast acts on this candidate.
    name : str
        Label.
    """

    body: int
    point: tuple
    axis: tuple = (0.0, 1.0, 0.0)
    radius: float = 0.0
    half_width: float = 0.0
    rounding: float = 0.0
    ballast: bool = True
    name: str = ""

    def __post_init__(self):
        if isinstance(self.body, bool) or not isinstance(self.body, (int, np.integer)) or self.body < 0:
            raise _p.ParameterError("body", self.body, "an integer >= 0")
        pt = np.asarray(self.point, dtype=float)
        if pt.shape != (3,) or not np.all(np.isfinite(pt)):
            raise _p.ParameterError("point", self.point, "three finite body-frame coordinates", "m")
        ax = np.asarray(self.axis, dtype=float)
        norm = float(np.linalg.norm(ax)) if ax.shape == (3,) else 0.0
        if ax.shape != (3,) or not np.isfinite(norm) or norm < 1e-9:
            raise _p.ParameterError("axis", self.axis, "a non-zero finite 3-vector")
        object.__setattr__(self, "point", tuple(float(v) for v in pt))
        object.__setattr__(self, "axis", tuple(float(v) for v in ax / norm))
        _p.non_negative("radius", self.radius, "m")
        _p.non_negative("half_width", self.half_width, "m")
        _p.non_negative("rounding", self.rounding, "m")

    def row(self) -> np.ndarray:
        r = np.zeros(N_CCOL)
        r[C_BODY] = self.body
        r[C_PX:C_PZ + 1] = self.point
        r[C_AX:C_AZ + 1] = self.axis
        r[C_R], r[C_H], r[C_RHO] = self.radius, self.half_width, self.rounding
        r[C_BALLAST] = 1.0 if self.ballast else 0.0
        return r


@dataclass(frozen=True, eq=False)
class CandidateSet:
    """Candidate table for compiled code: one row per candidate (columns ``C_*``)."""

    candidates: tuple
    table: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        cands = tuple(self.candidates)
        if not cands or not all(isinstance(c, ContactCandidate) for c in cands):
            raise _p.ParameterError("candidates", self.candidates, "a non-empty sequence of ContactCandidate")
        object.__setattr__(self, "candidates", cands)
        t = np.ascontiguousarray(np.vstack([c.row() for c in cands]))
        object.__setattr__(self, "table", t)

    @property
    def names(self) -> tuple:
        return tuple(c.name for c in self.candidates)

    def __len__(self) -> int:
        return len(self.candidates)


@dataclass(frozen=True)
class WheelGeometry:
    """Wheel shape as the obstacle layer sees it: flange-tip torus and tread cylinder.

    Lateral offsets are measured from the tape circle, positive toward the
    flange (the track centre for a wheel on its rail).

    Parameters
    ----------
    flange_height : float
        Flange tip above the tape circle radius [m] (S1002: 0.028).
    flange_tip_radius : float
        Profile radius of the flange tip [m] (S1002 arc G: 0.012).
    flange_tip_offset : float
        Flange tip from the tape circle toward the flange [m] (S1002: 0.055).
    tread_half_width : float
        Half-width of the tread cylinder [m].
    tread_centre_offset : float
        Tread cylinder centre from the tape circle toward the flange [m]
        (negative: toward the outer face).
    tread_edge_radius : float
        Rounding of the tread cylinder [m].
    """

    flange_height: float = 0.028
    flange_tip_radius: float = 0.012
    flange_tip_offset: float = 0.055
    tread_half_width: float = 0.043
    tread_centre_offset: float = -0.017
    tread_edge_radius: float = 0.005

    def __post_init__(self):
        _p.positive("flange_height", self.flange_height, "m")
        _p.positive("flange_tip_radius", self.flange_tip_radius, "m")
        _p.finite("flange_tip_offset", self.flange_tip_offset, "m")
        _p.positive("tread_half_width", self.tread_half_width, "m")
        _p.finite("tread_centre_offset", self.tread_centre_offset, "m")
        _p.in_range("tread_edge_radius", self.tread_edge_radius, 0.0, self.tread_half_width, unit="m")


def wheel_candidates(body: int, side: str, tape_circle_y: float, r0: float,
                     wheel: WheelGeometry = WheelGeometry()) -> tuple:
    """The two candidates of one wheel of a wheelset: flange-tip torus and tread cylinder.

    Parameters
    ----------
    body : int
        Wheelset body index.
    side : str
        ``"left"`` (flange toward -y) or ``"right"`` (flange toward +y).
    tape_circle_y : float
        Lateral position of the tape circle in the wheelset frame [m], e.g.
        +-(back-to-back / 2 + 0.070).
    r0 : float
        Tape-circle (nominal rolling) radius [m].
    wheel : WheelGeometry

    Returns
    -------
    (flange, tread) : ContactCandidate
        Outer radii: r0 + flange_height and r0 (core radius plus rounding).
    """
    _p.choice("side", side, ("left", "right"))
    r0 = _p.positive("r0", r0, "m")
    toward_flange = -1.0 if side == "left" else 1.0
    y_f = tape_circle_y + toward_flange * wheel.flange_tip_offset
    y_t = tape_circle_y + toward_flange * wheel.tread_centre_offset
    flange = ContactCandidate(body, (0.0, y_f, 0.0), (0.0, 1.0, 0.0),
                              radius=r0 + wheel.flange_height - wheel.flange_tip_radius,
                              rounding=wheel.flange_tip_radius, name=f"{side}_flange")
    tread = ContactCandidate(body, (0.0, y_t, 0.0), (0.0, 1.0, 0.0), radius=r0 - wheel.tread_edge_radius,
                             half_width=wheel.tread_half_width - wheel.tread_edge_radius,
                             rounding=wheel.tread_edge_radius, name=f"{side}_tread")
    return flange, tread


@dataclass(frozen=True)
class FlangeBackGeometry:
    """Back of the wheel flange as the obstacle layer sees it (guard-rail contact).

    Lateral offsets from the tape circle, positive toward the flange, as in
    :class:`WheelGeometry`. The flange back face is the plane of the wheel's
    inner side; in the profile frame it is ``y = flange_back_y`` for radii
    below ``r0 + edge_height``, where the profile leaves it (S1002: arc H,
    R 20.5 mm, tangent to the face at F = 9.519 mm)::

             axle side (smaller radius)
              |
        back  |  rim                                 z (profile frame, up = toward the axle)
        face  |                                      ^
              |____ r0 + edge_height  <- edge         |
              |    '.  flange-back rounding           +--> y (field side)
              |  (.)  '.  (profile_radius)
              |rho       \\___ flange tip
           face_offset from the tape circle

    Parameters
    ----------
    face_offset : float
        Tape circle to the back face [m] (S1002, LM: 0.070).
    edge_height : float
        Radius increase over r0 where the profile leaves the back face [m]
        (S1002: 0.009519).
    rounding : float
        Tube radius rho of the candidate torus [m]: the largest circle tangent
        to the back face at the edge that lies inside the profile (S1002:
        0.015733; limited by the flange flank), so the candidate never stands
        out of the real wheel.
    profile_radius : float
        Radius of the profile at the edge, the flange-back rounding [m] (S1002
        arc H: 0.0205); used for the Hertz constant.
    flange_thickness : float
        Back face to the flank at 10 mm below the tape-circle radius [m]
        (S1002: 0.0325, EN 13715).

    :func:`flange_back_geometry` computes all five from a wheel profile; the
    defaults are its S1002 values.
    """

    face_offset: float = 0.070
    edge_height: float = 0.009519259302
    rounding: float = 0.015733214
    profile_radius: float = 0.0205
    flange_thickness: float = 0.0325

    def __post_init__(self):
        _p.positive("face_offset", self.face_offset, "m")
        _p.in_range("edge_height", self.edge_height, 0.0, 0.05, unit="m")
        _p.in_range("rounding", self.rounding, 0.0, self.face_offset, low_open=True, unit="m")
        _p.positive("profile_radius", self.profile_radius, "m")
        _p.in_range("flange_thickness", self.flange_thickness, 0.0, self.face_offset, low_open=True, unit="m")


def flange_back_geometry(profile, flange_depth: float = 0.010, fit_length: float = 0.002) -> FlangeBackGeometry:
    """The :class:`FlangeBackGeometry` of a wheel profile (:class:`workbench.contact.profiles.Profile`).

    * ``edge_height``: minus the profile's z at the back face (its first point);
    * ``profile_radius``: the circle through the edge point and the profile
      points at arc lengths ``fit_length / 2`` and ``fit_length`` from it;
    * ``rounding``: the largest rho for which the circle of centre
      ``(flange_back_y + rho, z_edge)`` is at least rho from every profile
      point (bisection to 1e-9 m);
    * ``flange_thickness``: back face to the flank where the profile is
      ``flange_depth`` below the tape circle (``z = -flange_depth``, after the tip).

    Raises
    ------
    ParameterError
        Not a wheel profile, or its first point is not on the back face.
    """
    kind = getattr(profile, "kind", None)
    if kind != "wheel":
        raise _p.ParameterError("profile", getattr(profile, "name", profile), "a wheel Profile")
    y = np.asarray(profile.y, dtype=float)
    z = np.asarray(profile.z, dtype=float)
    yb = float(profile.flange_back_y)
    if abs(y[0] - yb) > 1e-6:
        raise _p.ParameterError("profile", profile.name, "a wheel profile whose first point lies on the back face "
                                f"(first y = {y[0]:g} m, flange_back_y = {yb:g} m)")
    zt = float(z[0])
    sig = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))))
    p1 = np.array([np.interp(0.5 * fit_length, sig, y), np.interp(0.5 * fit_length, sig, z)])
    p2 = np.array([np.interp(fit_length, sig, y), np.interp(fit_length, sig, z)])
    p0 = np.array([y[0], zt])
    a, b, c = np.linalg.norm(p1 - p2), np.linalg.norm(p0 - p2), np.linalg.norm(p0 - p1)
    cross = abs((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]))
    r_profile = a * b * c / (2.0 * cross) if cross > 0.0 else math.inf

    def clear(rho):
        return float(np.min(np.hypot(y - (yb + rho), z - zt))) - rho >= -1e-9

    lo, hi = 0.0, 0.05
    while hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if clear(mid) else (lo, mid)
    tip = int(np.argmin(z))
    zz, yy = z[tip:], y[tip:]
    k = np.flatnonzero((zz[:-1] <= -flange_depth) & (zz[1:] > -flange_depth))
    if k.size == 0:
        raise _p.ParameterError("flange_depth", flange_depth, "a depth the flank of the profile reaches", "m")
    i = int(k[0])
    y_f = yy[i] + (yy[i + 1] - yy[i]) * (-flange_depth - zz[i]) / (zz[i + 1] - zz[i])
    return FlangeBackGeometry(face_offset=-yb, edge_height=-zt, rounding=float(lo), profile_radius=float(r_profile),
                              flange_thickness=float(y_f - yb))


def flange_back_candidate(body: int, side: str, tape_circle_y: float, r0: float,
                          back: FlangeBackGeometry = FlangeBackGeometry()) -> ContactCandidate:
    """The candidate of the back of one wheel's flange: a torus whose outer side is the back face.

    Core circle radius ``r0 + edge_height`` (the edge of the back face) in the
    wheel plane, tube radius ``rounding``, centred ``face_offset - rounding``
    from the tape circle toward the flange: its extreme point toward the
    track centre lies on the back face at the edge radius, and the whole tube
    lies inside the wheel profile.

    Against a guard-rail head (a round bar on the head line, or a box whose
    side-view rectangle the core disc overlaps) the distance is, while the
    head line is higher than the lower edge of the back face (``H_gt >
    z_wheel - edge_height`` for a wheel lifted by z_wheel), exactly the gap
    between the flat back face and the head: for the bar at the end of the
    chord the head line cuts from the face, so a yawed wheel (angle of attack)
    touches ahead of or behind its axle; the box neglects the yaw and puts the
    contact below the axle. When the wheel has lifted further, the tube
    (the flange-back rounding) takes over; the flange tip is the
    :func:`wheel_candidates` torus. The ballast is off for this candidate (the
    flange-tip torus reaches lower and carries it; no double counting).

    The flange-tip torus of the same wheel stands ``face_offset -
    flange_tip_offset - flange_tip_radius`` (S1002: 3 mm) inside the back face,
    so a guard rail at clearance L_gb touches it only after a penetration of
    3 mm (about 700 kN against 250 MN/m). Meant for sets of guard-rail features:
    against the running-rail boxes of :func:`track_obstacles` the tube of a
    centred S1002 wheelset is 6.2 mm from the rail (the real flank touches
    at ~5 mm of shift).

    Parameters
    ----------
    body : int
        Wheelset body index.
    side : str
        ``"left"`` (flange toward -y) or ``"right"`` (flange toward +y).
    tape_circle_y : float
        Lateral position of the tape circle in the wheelset frame [m]
        (``+-(back_to_back / 2 + face_offset)``).
    r0 : float
        Tape-circle radius [m].
    back : FlangeBackGeometry
    """
    _p.choice("side", side, ("left", "right"))
    r0 = _p.positive("r0", r0, "m")
    _p.finite("tape_circle_y", tape_circle_y, "m")
    toward_flange = -1.0 if side == "left" else 1.0
    y_c = tape_circle_y + toward_flange * (back.face_offset - back.rounding)
    return ContactCandidate(body, (0.0, y_c, 0.0), (0.0, 1.0, 0.0), radius=r0 + back.edge_height, half_width=0.0,
                            rounding=back.rounding, ballast=False, name=f"{side}_flange_back")


# ============================================================================================
# the obstacle set
# ============================================================================================

_LONG_FEATURE = 5.0  # [m] features longer than this are checked on every call instead of through the s-index


@dataclass(frozen=True, eq=False)
class ObstacleSet:
    """Features and ballast compiled into flat tables.

    Parameters
    ----------
    features : sequence of BoxFeature / PlaneFeature / LineFeature
    ballast : BallastLaw or None
    sleeper_positions : (n,) array
        Sleeper centres [m] for the ballast footprint (may be empty).
    sleeper_length, sleeper_width, sleeper_top_z : float
        Sleeper length and width [m] and top height in track coordinates [m]
        (negative: below top of rail); needed with a ballast law.
    description : str

    Attributes
    ----------
    tables : tuple
        ``(features, order, s0_sorted, long_idx, meta, sleeper_positions,
        ballast)`` for the compiled functions.
    group_names : tuple of str
        Group labels; their index is the feature's ``F_GROUP`` and
        ``len(group_names)`` is the ballast's group.
    """

    features: tuple
    ballast: BallastLaw | None = None
    sleeper_positions: np.ndarray | None = None
    sleeper_length: float = 2.6
    sleeper_width: float = 0.25
    sleeper_top_z: float = -0.182
    description: str = ""
    tables: tuple = field(init=False, repr=False)
    group_names: tuple = field(init=False)

    def __post_init__(self):
        feats = tuple(self.features)
        for i, f in enumerate(feats):
            if not isinstance(f, (BoxFeature, PlaneFeature, LineFeature)):
                raise _p.ParameterError(f"features[{i}]", f, "a BoxFeature, PlaneFeature or LineFeature")
        object.__setattr__(self, "features", feats)
        groups = tuple(dict.fromkeys(f.group for f in feats))
        object.__setattr__(self, "group_names", groups)
        code = {g: i for i, g in enumerate(groups)}
        table = np.zeros((max(len(feats), 0), N_FCOL))
        for i, f in enumerate(feats):
            table[i] = f.row(code[f.group])
        lengths = table[:, F_S1] - table[:, F_S0]
        is_long = lengths > _LONG_FEATURE
        short = np.flatnonzero(~is_long)
        order = short[np.argsort(table[short, F_S0], kind="stable")].astype(np.int64)
        s0_sorted = np.ascontiguousarray(table[order, F_S0])
        long_idx = np.flatnonzero(is_long).astype(np.int64)
        meta = np.array([float(lengths[short].max()) if short.size else 0.0, float(len(feats)), float(len(groups))])
        pos = np.zeros(0) if self.sleeper_positions is None else np.array(self.sleeper_positions, dtype=float)
        if pos.ndim != 1 or (pos.size > 1 and np.any(np.diff(pos) <= 0)):
            raise _p.ParameterError("sleeper_positions", f"shape {pos.shape}", "a strictly increasing 1-D array", "m")
        _p.positive("sleeper_length", self.sleeper_length, "m")
        _p.positive("sleeper_width", self.sleeper_width, "m")
        _p.finite("sleeper_top_z", self.sleeper_top_z, "m")
        b = np.zeros(N_BCOL)
        if self.ballast is not None:
            if not isinstance(self.ballast, BallastLaw):
                raise _p.ParameterError("ballast", self.ballast, "a BallastLaw or None")
            bl = self.ballast
            b[B_ON] = 1.0
            b[B_ZS] = self.sleeper_top_z - bl.surface_below_sleeper_top
            b[B_HALF_LEN] = 0.5 * self.sleeper_length
            b[B_SHOULDER] = bl.shoulder_width
            b[B_SLOPE] = bl.shoulder_slope
            b[B_WIDTH] = self.sleeper_width
            b[B_C] = bl.bedding_modulus
            b[B_E] = bl.e
            b[B_VMIN] = bl.v_min
            b[B_MU] = bl.mu
            b[B_VFRIC] = bl.v_friction
            b[B_RHO] = bl.density
            b[B_CD] = bl.drag_coefficient
            b[B_RMIN] = bl.min_radius
        for a in (table, order, s0_sorted, long_idx, meta, pos, b):
            a.setflags(write=False)
        object.__setattr__(self, "sleeper_positions", pos)
        object.__setattr__(self, "tables", (np.ascontiguousarray(table), order, s0_sorted, long_idx, meta, pos, b))

    @property
    def n_features(self) -> int:
        return len(self.features)

    @property
    def n_groups(self) -> int:
        """Number of feature groups; the ballast adds one more row in group loads."""
        return len(self.group_names)

    def group_index(self, name: str) -> int:
        """Index of group ``name`` (``"ballast"`` is ``n_groups``)."""
        if name == "ballast":
            return self.n_groups
        if name not in self.group_names:
            raise KeyError(f"no feature group {name!r}; groups: {list(self.group_names) + ['ballast']}")
        return self.group_names.index(name)

    def with_features(self, extra) -> "ObstacleSet":
        """A new set with ``extra`` features appended (walls, guard rails, guidance rectangles)."""
        return ObstacleSet(self.features + tuple(extra), self.ballast, self.sleeper_positions, self.sleeper_length,
                           self.sleeper_width, self.sleeper_top_z, self.description)

    def feature_frame(self) -> pd.DataFrame:
        """One row per feature: kind, extents [m], law, group (support stiffness: ``guard_rail`` laws, else 0)."""
        t = self.tables[0]
        return pd.DataFrame({
            "kind": [f.kind for f in self.features], "group": [f.group for f in self.features],
            "index": t[:, F_INDEX].astype(int), "s_start_m": t[:, F_S0], "s_end_m": t[:, F_S1],
            "y_min_m": t[:, F_Y0], "y_max_m": t[:, F_Y1], "z_min_m": t[:, F_Z0], "z_max_m": t[:, F_Z1],
            "edge_radius_m": t[:, F_RADIUS], "law": [f.law.kind for f in self.features],
            "K": t[:, F_K], "n": t[:, F_N], "e": t[:, F_E], "c_N_s_per_m": t[:, F_C], "mu": t[:, F_MU],
            "support_stiffness_N_per_m": t[:, F_KSUP]})


def new_contact_state(n_candidates: int) -> np.ndarray:
    """Empty per-candidate contact slots, shape (n_candidates, MAX_ACTIVE, N_SLOT)."""
    st = np.zeros((int(n_candidates), MAX_ACTIVE, N_SLOT))
    st[:, :, SLOT_FEATURE] = -1.0
    st[:, :, SLOT_EVENT] = -1.0
    return st


# ============================================================================================
# parameter files
# ============================================================================================

#: units an obstacle parameter file may use, with their factor to SI
UNIT_FACTORS = {
    "m": 1.0, "mm": 1e-3, "m/s": 1.0, "N/m": 1.0, "MN/m": 1e6, "kN/mm": 1e6, "N s/m": 1.0, "kN s/m": 1e3,
    "N/m^1.5": 1.0, "N/m^3": 1.0, "N/mm^3": 1e9, "kg/m^3": 1.0, "kg": 1.0, "t": 1e3, "kg m^2": 1.0,
    "MPa": 1e6, "-": 1.0,
}


class ObstacleParameterFileError(ValueError):
    """An obstacle parameter file that cannot be used: names the file and the entry."""


_OBSTACLE_SECTIONS = {"sleeper_law": ContactLaw, "sleeper_body": SleeperBody, "fastener_law": ContactLaw,
                      "fastener": FastenerEnvelope, "rail_law": ContactLaw, "rail_head": RailHead,
                      "ballast": BallastLaw, "guidance_law": ContactLaw, "guidance_rail": RailHead,
                      "wheel": WheelGeometry}


@dataclass(frozen=True)
class ObstacleParameters(_p.SourcedRecord):
    """An obstacle parameter set (``data/obstacles/<name>.toml``) with the source of every value.

    Attributes
    ----------
    name, title : str
    track : str
        Name of the ``data/track`` set giving rails and sleeper geometry.
    sleeper_law, fastener_law, rail_law, guidance_law : ContactLaw
    sleeper_body : SleeperBody
    fastener : FastenerEnvelope
    rail_head, guidance_rail : RailHead
        Rail as an obstacle for wheels; the KTH rectangle for guidance mechanisms.
    ballast : BallastLaw
    wheel : WheelGeometry
    sources : tuple of (str, str)
    """

    name: str
    title: str
    track: str
    sleeper_law: ContactLaw
    sleeper_body: SleeperBody
    fastener_law: ContactLaw
    fastener: FastenerEnvelope
    rail_law: ContactLaw
    rail_head: RailHead
    ballast: BallastLaw
    guidance_law: ContactLaw
    guidance_rail: RailHead
    wheel: WheelGeometry
    sources: tuple = field(repr=False)
    path: str = field(repr=False)



def available_obstacle_parameters() -> list:
    """Names of the obstacle parameter sets in ``data/obstacles/``."""
    return sorted(p.stem for p in DATA_DIR.glob("*.toml") if "track" in tomllib.loads(p.read_text("utf-8")))


def _file_entry(where: str, entry):
    if not isinstance(entry, dict) or "value" not in entry:
        raise ObstacleParameterFileError(f"{where}: expected a table {{ value = ..., unit = ..., source = ... }}, "
                                         f"got {entry!r}")
    src = entry.get("source", "")
    if not isinstance(src, str) or not src.strip():
        raise ObstacleParameterFileError(f"{where}: missing 'source' (a paper and section, a standard, a data "
                                         f"sheet, 'derived: <how>' or 'assumed: <reason>')")
    unknown = set(entry) - {"value", "unit", "source"}
    if unknown:
        raise ObstacleParameterFileError(f"{where}: unknown fields {sorted(unknown)}; allowed: value, unit, source")
    value, unit = entry["value"], entry.get("unit")
    if isinstance(value, str):
        if unit is not None:
            raise ObstacleParameterFileError(f"{where}: a text value takes no unit (got {unit!r})")
        return value, src
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ObstacleParameterFileError(f"{where}: value {value!r} is not a number or text")
    if unit not in UNIT_FACTORS:
        raise ObstacleParameterFileError(f"{where}: unit {unit!r} is not known; use one of {list(UNIT_FACTORS)}")
    return float(value) * UNIT_FACTORS[unit], src


def read_parameter_sections(path: Path, sections: dict) -> tuple:
    """Read ``{section: record class}`` from a TOML file of ``{value, unit, source}`` entries.

    Returns ``(doc, built, sources)``: the raw document, ``{section: record}``
    and the ``('section.key', source)`` pairs. Raises
    :class:`ObstacleParameterFileError` naming the file and entry.
    """
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ObstacleParameterFileError(f"parameter file {str(path)!r} is not valid TOML: {exc}") from None
    built, sources = {}, []
    for section, cls in sections.items():
        if section not in doc or not isinstance(doc[section], dict):
            raise ObstacleParameterFileError(f"parameter file {str(path)!r}: missing section [{section}]")
        allowed = {f.name for f in fields(cls) if f.init}
        kwargs = {}
        for key, entry in doc[section].items():
            if key not in allowed:
                raise ObstacleParameterFileError(f"parameter file {str(path)!r}: [{section}] {key} is not a "
                                                 f"parameter of {cls.__name__}; allowed: {sorted(allowed)}")
            kwargs[key], src = _file_entry(f"parameter file {str(path)!r}, [{section}] {key}", entry)
            sources.append((f"{section}.{key}", src))
        try:
            built[section] = cls(**kwargs)
        except TypeError as exc:
            raise ObstacleParameterFileError(f"parameter file {str(path)!r}: [{section}] {exc}") from None
    return doc, built, tuple(sources)


def load_obstacle_parameters(name_or_path) -> ObstacleParameters:
    """Read an obstacle parameter set from ``data/obstacles/<name>.toml`` or a path.

    Raises
    ------
    ObstacleParameterFileError
        For a missing file, section, unit or source, or an unknown key.
    ParameterError
        For a value outside its range (names the parameter).
    """
    p = Path(name_or_path)
    if p.suffix != ".toml" and not p.exists():
        p = DATA_DIR / f"{name_or_path}.toml"
    if not p.exists():
        raise ObstacleParameterFileError(f"obstacle parameter file {str(p)!r} does not exist; built-in sets: "
                                         f"{available_obstacle_parameters()}")
    doc, built, sources = read_parameter_sections(p, _OBSTACLE_SECTIONS)
    extra = set(doc) - set(_OBSTACLE_SECTIONS) - {"title", "track"}
    if extra:
        raise ObstacleParameterFileError(f"obstacle parameter file {str(p)!r}: unknown sections {sorted(extra)}")
    if not isinstance(doc.get("track"), str):
        raise ObstacleParameterFileError(f"obstacle parameter file {str(p)!r}: top-level 'track' (name of a "
                                         f"data/track set) is missing")
    return ObstacleParameters(name=p.stem, title=str(doc.get("title", p.stem)), track=doc["track"],
                              sources=sources, path=str(p), **built)


# ============================================================================================
# builders from the track structure
# ============================================================================================

def track_obstacles(structure: TrackStructure, gauge: float, params: ObstacleParameters, *, s_start=None,
                    s_end=None, fasteners: bool = True, rails: bool = True, ballast: bool = True) -> ObstacleSet:
    """Sleepers, fasteners, rail heads and ballast of a ballasted track as one obstacle set.

    Sleeper i is the box ``s_i +- w/2``, ``|y| <= L/2``, its top at
    ``-top_below_rail_top``; each rail's head box is centred at
    ``+-(gauge/2 + width/2)`` so that its gauge face lies at the gauge
    (the rail inclination is not represented); the fastener envelopes sit on
    the sleeper top on both sides of both rails.

    Parameters
    ----------
    structure : TrackStructure
        Sleeper positions and geometry.
    gauge : float
        Track gauge [m].
    params : ObstacleParameters
    s_start, s_end : float, optional
        Extent of the rails [m]; default one spacing beyond the first and last sleeper.
    fasteners, rails, ballast : bool
        Which parts to include.
    """
    g = _p.in_range("gauge", gauge, 1.0, 2.0, unit="m")
    sl = structure.sleeper
    top = -sl.top_below_rail_top
    pos = structure.positions
    a = float(pos[0] - sl.spacing) if s_start is None else _p.finite("s_start", s_start, "m")
    b = float(pos[-1] + sl.spacing) if s_end is None else _p.finite("s_end", s_end, "m")
    body = params.sleeper_body
    feats = []
    r_edge = min(body.edge_radius, 0.5 * sl.width, 0.5 * body.height)
    for i, si in enumerate(pos):
        feats.append(BoxFeature(si - 0.5 * sl.width, si + 0.5 * sl.width, -0.5 * sl.length, 0.5 * sl.length,
                                top - body.height, top, params.sleeper_law, r_edge, "sleeper", i))
    y_rail = 0.5 * g + 0.5 * params.rail_head.width
    if fasteners:
        fe = params.fastener
        for i, si in enumerate(pos):
            for side, yr in ((0, y_rail), (1, -y_rail)):
                for sgn in (1.0, -1.0):
                    lo, hi = sorted((yr + sgn * fe.inner_offset, yr + sgn * fe.outer_offset))
                    feats.append(BoxFeature(si - 0.5 * fe.length, si + 0.5 * fe.length, lo, hi, top, top + fe.height,
                                            params.fastener_law, fe.edge_radius, "fastener", 2 * i + side))
    if rails:
        rh = params.rail_head
        for side, yr in ((0, y_rail), (1, -y_rail)):
            z_top = -rh.top_below_rail_top
            feats.append(BoxFeature(a, b, yr - 0.5 * rh.width, yr + 0.5 * rh.width, z_top - rh.height, z_top,
                                    params.rail_law, rh.edge_radius, "rail", side))
    return ObstacleSet(tuple(feats), params.ballast if ballast else None, pos, sl.length, sl.width, top,
                       description=f"{params.name}: {len(pos)} sleepers, gauge {g:g} m")


def guidance_rail_features(gauge: float, params: ObstacleParameters, s_start: float, s_end: float) -> tuple:
    """The KTH ``derailm_1`` rail rectangles (72 x 158 mm, top 14 mm below ToR) with the guidance law.

    For guidance-mechanism candidates (bogie-frame beam, axle box, brake disc)
    added to an obstacle set through :meth:`ObstacleSet.with_features`.

    References
    ----------
    Brabie & Andersson (2009), sec. 3.3.2, Fig. 11.
    """
    g = _p.in_range("gauge", gauge, 1.0, 2.0, unit="m")
    a, b = _extent("s_start", s_start, "s_end", s_end)
    rh = params.guidance_rail
    y_rail = 0.5 * g + 0.5 * rh.width
    z_top = -rh.top_below_rail_top
    return tuple(BoxFeature(a, b, yr - 0.5 * rh.width, yr + 0.5 * rh.width, z_top - rh.height, z_top,
                            params.guidance_law, rh.edge_radius, "guidance_rail", side)
                 for side, yr in ((0, y_rail), (1, -y_rail)))


# ============================================================================================
# guard rail (Sun 2018): a track-mounted device beside the low rail, engaging the wheel back
# ============================================================================================

@dataclass(frozen=True)
class GuardRail:
    r"""A guard rail inside a running rail, touching the back of the wheel flange.

    Cross-section for the right rail (track centre to the left; the left
    rail's guard rail is the mirror image)::

      <- +y (track centre)                       back face   wheel (centred wheelset)
            guard-rail head                          |______________________________
           .---------------------.     L_gb          |  rim                         |
          (  +  r_h    head_width )<---------------->|                       tread  |
           '---------------------'  centre line H_gt |___                  _________|
                                    above ToR            \  flange    ____/
          ToR - - - - - - - - - - - - - - - - - - - - - - \     /|:=========== low rail
                                                           \___/ |:
                                  |< flangeway (gauge - b2b) / 2 + L_gb >| gauge face

    The head is a round bar of radius r_h (:class:`LineFeature`, the
    default) -- or a box ``head_width`` wide and ``2 r_h`` high with all edges
    rounded with r_h, which presents the same nose -- centred on the height
    ``H_gt`` above the running-rail top (the paper's "symmetric line" of the
    head). Its face toward the wheel is at ``L_gb`` from the
    back face of a centred wheelset, i.e. ``back_to_back / 2 - L_gb`` from the
    track centre line: a flangeway of ``(gauge - back_to_back) / 2 + L_gb`` from
    the rail's gauge face, which is the flange thickness plus the
    flange-to-gauge-face clearance ``(gauge - back_to_back) / 2 - t_f`` plus L_gb.

    Law (``ContactLaw("guard_rail")``): Hertz force ``F = C_H d_H^1.5`` (eq. 1)
    with the guard rail moving back on its lateral support ``K_gr`` in series
    (``d = d_H + F / K_gr``), Coulomb friction ``mu`` against the slip of the
    wheel back on the head (eq. 2, regularized over ``v_friction``), never
    tensile; optional damping ``c`` in parallel (the paper has none).

    Parameters
    ----------
    clearance : float
        L_gb, head to the back of the wheel rim for a centred wheelset [m], in [0, 0.1].
    height : float
        H_gt, head centre line above the running-rail top [m], in [0, 0.06]:
        at or above the rail top, as the paper (15 mm) and Ling et al. (2016,
        15 mm) place it, and below ~60 mm, where the rim's back face of a
        460 mm wheel ends (the rim is about 65 mm deep; assumed).
    support_stiffness : float
        K_gr, lateral stiffness of the guard rail on its support [N/m], > 0.
    head_radius : float
        r_h, transverse radius of the head nose [m], > 0.
    head_width : float
        Width of the head box across the track [m], >= 2 r_h.
    friction : float
        Coulomb coefficient wheel back on head [-], >= 0.
    damping : float
        Linear damping in parallel with the elastic pair [N s/m], >= 0.
    v_friction : float
        Regularization velocity of the friction [m/s], > 0.

    References
    ----------
    Sun, Y.Q. (2018). Mitigating train derailments due to sharp curve and
    overspeed. Front. Mech. Eng. 4:8, section "Track condition and guard rail
    parameters" and eqs. (1)-(2).
    """

    clearance: float = 0.010
    height: float = 0.015
    support_stiffness: float = 250e6
    head_radius: float = 0.013
    head_width: float = 0.072
    friction: float = 0.3
    damping: float = 0.0
    v_friction: float = 0.01

    def __post_init__(self):
        _p.in_range("clearance", self.clearance, 0.0, 0.1, unit="m")
        _p.in_range("height", self.height, 0.0, 0.06, unit="m")
        ks = _p._as_float("support_stiffness", self.support_stiffness, "N/m")
        if not ks > 0.0:
            raise _p.ParameterError("support_stiffness", self.support_stiffness, "> 0 (math.inf: rigid)", "N/m")
        _p.positive("head_radius", self.head_radius, "m")
        _p.in_range("head_width", self.head_width, 2.0 * self.head_radius, 1.0, unit="m")
        _p.non_negative("friction", self.friction, "-")
        _p.non_negative("damping", self.damping, "N s/m")
        _p.positive("v_friction", self.v_friction, "m/s")


@dataclass(frozen=True)
class GuardRailHertz:
    """Hertz constant of the wheel back on the guard-rail head, with the radii it was computed from.

    Contact plane: the vertical plane along the track (the normal is
    lateral). Principal directions: along the track ("rolling") and vertical
    ("lateral" in the terms of :func:`workbench.contact.hertz.curvatures_from_radii`).

    Attributes
    ----------
    C_H : float
        Hertz constant [N/m^1.5] of ``F = C_H d^1.5``.
    wheel_rolling_radius : float
        Wheel radius at the flange-back edge [m] (along the track).
    flange_back_radius : float
        Flange-back rounding of the profile at the edge [m] (vertical).
    head_radius : float
        Guard-rail head transverse radius [m] (vertical); straight along the track.
    A, B : float
        Relative curvatures along the track and vertically [1/m].
    kappa : float
        Hertz coefficient [-] of ``C_H = kappa E* / sqrt(A + B)``.
    E_star : float
        Contact modulus [Pa].
    material_source : str
    """

    C_H: float
    wheel_rolling_radius: float
    flange_back_radius: float
    head_radius: float
    A: float
    B: float
    kappa: float
    E_star: float
    material_source: str

    def as_dict(self) -> dict:
        return {"C_H_N_per_m1.5": self.C_H, "wheel_rolling_radius_m": self.wheel_rolling_radius,
                "flange_back_radius_m": self.flange_back_radius, "head_radius_m": self.head_radius,
                "A_1_per_m": self.A, "B_1_per_m": self.B, "kappa": self.kappa, "E_star_Pa": self.E_star,
                "material_source": self.material_source}


def guard_rail_hertz_coefficient(wheel_rolling_radius: float, flange_back_radius: float, head_radius: float,
                                 material: ContactMaterial = STEEL) -> GuardRailHertz:
    """Hertz constant C_H [N/m^1.5] of the wheel's flange back on the guard-rail head, from the contacting radii.

    The point the head touches first on a wheelset with an angle of attack is
    on the edge of the back face, where the wheel is a surface of revolution
    of radius ``wheel_rolling_radius`` (``r0 + edge_height``) rounded with the
    profile's flange-back radius; the head is straight along the track and
    rounded with ``head_radius`` across it. With both principal directions
    along the track and vertical (hertz.py's assumption of coincident axes):
    ``A = 1 / (2 R_w)``, ``B = (1 / R_b + 1 / r_h) / 2`` and ``C_H = kappa E*
    / sqrt(A + B)`` (:func:`workbench.contact.hertz.hertz_stiffness`).

    Idealization, stated: the curvature of the edge along the track is taken
    as 1 / R_w. For an unyawed wheelset the flat back face meets the head in
    a line (stiffer than any point contact); the support K_gr in series then
    dominates even more.

    Parameters
    ----------
    wheel_rolling_radius : float
        R_w [m], > 0.
    flange_back_radius : float
        R_b [m], > 0 (``math.inf`` for a flat back face).
    head_radius : float
        r_h [m], > 0.
    material : ContactMaterial
        Elastic constants (default steel on steel, E* = 115.4 GPa).
    """
    if not isinstance(material, ContactMaterial):
        raise _p.ParameterError("material", material, "a ContactMaterial")
    _p.positive("wheel_rolling_radius", wheel_rolling_radius, "m")
    _p.positive("head_radius", head_radius, "m")
    rb = _p._as_float("flange_back_radius", flange_back_radius, "m")
    if not rb > 0.0:
        raise _p.ParameterError("flange_back_radius", flange_back_radius, "> 0 (math.inf: flat)", "m")
    A, B = curvatures_from_radii(float(wheel_rolling_radius), rb, float(head_radius))
    E_star = material.E_star
    kappa = float(ellipse_coefficients(A, B)[2])
    return GuardRailHertz(C_H=float(hertz_stiffness(A, B, E_star)), wheel_rolling_radius=float(wheel_rolling_radius),
                          flange_back_radius=rb, head_radius=float(head_radius), A=A, B=B, kappa=kappa,
                          E_star=E_star, material_source=material.source.text)


def _resolve_guard_side(track, side, a, b):
    if isinstance(track, Alignment):
        gauge = track.rails.gauge
    else:
        gauge = _p.in_range("gauge", track, 1.0, 2.0, unit="m")
    _p.choice("side", side, ("low", "left", "right"))
    if side == "low":
        if not isinstance(track, Alignment):
            raise _p.ParameterError("side", side, "'left' or 'right' when a gauge is given instead of an Alignment "
                                    "(the low rail needs the cant)")
        h = np.asarray(track.cant(np.linspace(a, b, 401)), dtype=float)
        if np.all(h >= 0.0) and np.any(h > 0.0):
            side = "left"     # h > 0 raises the right rail
        elif np.all(h <= 0.0) and np.any(h < 0.0):
            side = "right"
        else:
            raise _p.ParameterError("side", "low", f"'left' or 'right': the cant over [{a:g}, {b:g}] m is zero or "
                                    "changes sign, so there is no single low rail")
    return float(gauge), side


def guard_rail_features(track, side: str, s_start: float, s_end: float, clearance_m: float, height_m: float,
                        support_stiffness: float, hertz_coefficient, friction: float = 0.3, *,
                        back_to_back: float = 1.360, flange_thickness: float = 0.0325, head_radius: float = 0.013,
                        head_width: float = 0.072, damping: float = 0.0, v_friction: float = 0.01,
                        shape: str = "line") -> tuple:
    """The guard-rail head inside one running rail along ``[s_start, s_end]`` (geometry: :class:`GuardRail`).

    Parameters
    ----------
    track : Alignment or float
        The alignment (gauge from its rails; needed for ``side="low"``) or the gauge [m].
    side : str
        ``"low"`` (the lower rail by the cant over the extent; a left curve,
        cant > 0, has its low rail on the left), ``"left"`` or ``"right"``.
    s_start, s_end : float
        Extent along the track [m] (transition and curve); the ends are blunt
        (no flare), so start it where the wheels run within the clearance.
    clearance_m, height_m : float
        L_gb and H_gt [m].
    support_stiffness : float
        K_gr [N/m].
    hertz_coefficient : float or GuardRailHertz
        C_H [N/m^1.5].
    friction : float
        Coulomb coefficient [-] (paper: 0.3).
    back_to_back, flange_thickness : float
        Wheelset back-to-back distance and flange thickness [m]; the wheelset
        must fit: ``back_to_back + 2 flange_thickness <= gauge``.
    head_radius, head_width, damping, v_friction
        As :class:`GuardRail`.
    shape : str
        ``"line"`` (default): the head as a round bar of radius r_h on its
        centre line (:class:`LineFeature`, exact in yaw and roll, open ends);
        ``"box"``: a box ``head_width`` x ``2 r_h`` rounded with r_h
        (:class:`BoxFeature`, yaw of the wheel neglected, blunt ends). Both
        present the same nose to the wheel.

    Returns
    -------
    tuple of LineFeature or BoxFeature
        One feature, group ``"guard_rail"``, index 0 (left) or 1 (right), law
        ``guard_rail``.
    """
    a, b = _extent("s_start", s_start, "s_end", s_end)
    _p.choice("shape", shape, ("line", "box"))
    gauge, side = _resolve_guard_side(track, side, a, b)
    gr = GuardRail(clearance_m, height_m, support_stiffness, head_radius, head_width, friction, damping, v_friction)
    b2b = _p.in_range("back_to_back", back_to_back, 0.5 * gauge, gauge, unit="m")
    tf = _p.positive("flange_thickness", flange_thickness, "m")
    if b2b + 2.0 * tf > gauge:
        raise _p.ParameterError("flange_thickness", flange_thickness, f"<= (gauge - back_to_back) / 2 = "
                                f"{0.5 * (gauge - b2b):g} (the wheelset must fit the track)", "m")
    C_H = hertz_coefficient.C_H if isinstance(hertz_coefficient, GuardRailHertz) else hertz_coefficient
    law = ContactLaw("guard_rail", K=C_H, n=1.5, c=gr.damping, mu=gr.friction, v_friction=gr.v_friction,
                     support_stiffness=gr.support_stiffness)
    # head face: gauge face + flange-to-gauge clearance + flange thickness + L_gb = back_to_back / 2 - L_gb
    clear_flange = 0.5 * (gauge - b2b) - tf
    face = 0.5 * gauge - clear_flange - tf - gr.clearance     # distance of the head face from the centre line
    r = gr.head_radius
    z0, z1 = gr.height - r, gr.height + r
    r = min(r, 0.5 * (z1 - z0))     # round-off: the box must admit its own nose radius
    if side == "right":
        y0, y1, index, y_nose = -face, -face + gr.head_width, 1, -face + gr.head_radius
    else:
        y0, y1, index, y_nose = face - gr.head_width, face, 0, face - gr.head_radius
    if shape == "line":
        return (LineFeature(a, b, y_nose, gr.height, gr.head_radius, law, "guard_rail", index),)
    return (BoxFeature(a, b, y0, y1, z0, z1, law, r, "guard_rail", index),)


@dataclass(frozen=True)
class GuardRailWheelset:
    """What the guard-rail set needs of the wheelset.

    Parameters
    ----------
    wheel_radius : float
        Tape-circle radius r0 [m], > 0.
    back_to_back : float
        Back-to-back distance of the wheels [m], in [0.9, 1.7].
    """

    wheel_radius: float = 0.46
    back_to_back: float = 1.360

    def __post_init__(self):
        _p.positive("wheel_radius", self.wheel_radius, "m")
        _p.in_range("back_to_back", self.back_to_back, 0.9, 1.7, unit="m")


_GUARD_SECTIONS = {"guard_rail": GuardRail, "flange_back": FlangeBackGeometry, "wheelset": GuardRailWheelset}


@dataclass(frozen=True)
class GuardRailParameters(_p.SourcedRecord):
    """A guard-rail parameter set (``data/obstacles/<name>.toml`` with ``[guard_rail]``, ``[flange_back]``,
    ``[wheelset]``) with the source of every value.

    Attributes
    ----------
    name, title : str
    guard_rail : GuardRail
    flange_back : FlangeBackGeometry
    wheelset : GuardRailWheelset
    sources : tuple of (str, str)
    """

    name: str
    title: str
    guard_rail: GuardRail
    flange_back: FlangeBackGeometry
    wheelset: GuardRailWheelset
    sources: tuple = field(repr=False)
    path: str = field(repr=False)

    def hertz(self, material: ContactMaterial = STEEL) -> GuardRailHertz:
        """C_H from the wheel radius at the back-face edge, the flange-back rounding and the head radius."""
        return guard_rail_hertz_coefficient(self.wheelset.wheel_radius + self.flange_back.edge_height,
                                            self.flange_back.profile_radius, self.guard_rail.head_radius, material)

    def features(self, track, side: str, s_start: float, s_end: float, material: ContactMaterial = STEEL,
                 shape: str = "line", **overrides) -> tuple:
        """:func:`guard_rail_features` with this set's values; ``overrides`` replace GuardRail fields
        (``clearance``, ``height``, ``support_stiffness``, ...), e.g. for a containment map."""
        gr = GuardRail(**{**{f.name: getattr(self.guard_rail, f.name) for f in fields(GuardRail)}, **overrides})
        hz = guard_rail_hertz_coefficient(self.wheelset.wheel_radius + self.flange_back.edge_height,
                                          self.flange_back.profile_radius, gr.head_radius, material)
        return guard_rail_features(track, side, s_start, s_end, gr.clearance, gr.height, gr.support_stiffness, hz,
                                   gr.friction, back_to_back=self.wheelset.back_to_back,
                                   flange_thickness=self.flange_back.flange_thickness, head_radius=gr.head_radius,
                                   head_width=gr.head_width, damping=gr.damping, v_friction=gr.v_friction,
                                   shape=shape)

    def candidate(self, body: int, side: str) -> ContactCandidate:
        """The flange-back candidate of one wheel of a wheelset whose frame is centred between the wheels."""
        _p.choice("side", side, ("left", "right"))
        y_tape = 0.5 * self.wheelset.back_to_back + self.flange_back.face_offset
        return flange_back_candidate(body, side, y_tape if side == "left" else -y_tape,
                                     self.wheelset.wheel_radius, self.flange_back)


def load_guard_rail_parameters(name_or_path="overturning_guard_rail") -> GuardRailParameters:
    """Read a guard-rail parameter set from ``data/obstacles/<name>.toml`` or a path.

    Raises
    ------
    ObstacleParameterFileError
        For a missing file, section, unit or source, or an unknown key or section.
    ParameterError
        For a value outside its range (names the parameter).
    """
    p = Path(name_or_path)
    if p.suffix != ".toml" and not p.exists():
        p = DATA_DIR / f"{name_or_path}.toml"
    if not p.exists():
        raise ObstacleParameterFileError(f"guard-rail parameter file {str(p)!r} does not exist")
    doc, built, sources = read_parameter_sections(p, _GUARD_SECTIONS)
    extra = set(doc) - set(_GUARD_SECTIONS) - {"title"}
    if extra:
        raise ObstacleParameterFileError(f"guard-rail parameter file {str(p)!r}: unknown sections {sorted(extra)}")
    return GuardRailParameters(name=p.stem, title=str(doc.get("title", p.stem)), sources=sources, path=str(p),
                               **built)


def guard_rail_push(params: GuardRailParameters | None = None, shifts_m=None, lift_m: float = 0.0,
                    roll_rad: float = 0.0, side: str = "right", yaw_rad: float = 0.0, **overrides) -> pd.DataFrame:
    """Quasi-static demo (no engine): a rigid wheelset pushed sideways against a guard rail; force vs shift.

    A straight track 200 m long with one guard rail (``params.features``,
    ``overrides`` as there) beside the ``side`` rail; a wheelset with the six
    candidates of its two wheels (flange back, flange tip, tread) centred at
    s = 100 m, its wheels' tape circles on the rail-top plane, is rolled by
    ``roll_rad`` about the tape-circle point of the other wheel on its rail
    (positive lifts the guarded wheel: the overturning motion), lifted by
    ``lift_m`` and shifted toward the guard rail (toward the other rail) by
    each shift, and yawed by ``yaw_rad`` about its centre (an angle of
    attack), at rest. The contact forces come from
    :func:`obstacle_forces` (the compiled path the engine calls). Only the
    guard rail is an obstacle: the wheel-rail contact itself is not part of it.

    Parameters
    ----------
    params : GuardRailParameters, optional
        Default :func:`load_guard_rail_parameters` ().
    shifts_m : array_like, optional
        Lateral shifts toward the guard rail [m] (default 0 to L_gb + 2 mm, 0.1 mm steps).
    lift_m, roll_rad : float
        Lift of the wheelset [m] and its roll about the other wheel's tape point [rad], in [-0.2, 0.2].
    side : str
        ``"left"`` or ``"right"``: the rail the guard rail is beside.
    yaw_rad : float
        Yaw of the wheelset about its vertical axis [rad], in [-0.1, 0.1].

    Returns
    -------
    DataFrame
        ``shift_m``, ``force_y_N`` (on the wheelset, toward the guard rail
        positive), ``force_z_N``, ``moment_x_N_m`` and ``moment_z_N_m`` (about
        the wheelset centre, global), ``contact_s_m`` (of the guard-rail
        contact, from the wheelset centre, forward), ``penetration_m``, ``hertz_part_m`` and ``support_part_m``
        (the split of the penetration), ``elastic_energy_J``,
        ``contact_height_m`` (of the guard-rail contact point, above the
        rail-top plane), ``contacts`` (names of the candidates in contact),
        ``deepest_candidate``, ``guarded_wheel_lift_m`` (of its tape point), and
        ``series_law_N``: the closed-form series force at the shift minus L_gb
        (equal to the lateral force while the flat back face is in contact).
    """
    from ..track.alignment import Tangent

    gp = load_guard_rail_parameters() if params is None else params
    if not isinstance(gp, GuardRailParameters):
        raise _p.ParameterError("params", gp, "a GuardRailParameters or None")
    _p.choice("side", side, ("left", "right"))
    lift = _p.finite("lift_m", lift_m, "m")
    roll = _p.in_range("roll_rad", roll_rad, -0.2, 0.2, unit="rad")
    yaw = _p.in_range("yaw_rad", yaw_rad, -0.1, 0.1, unit="rad")
    align = Alignment((Tangent(200.0),))
    feats = gp.features(align, side, 1.0, 199.0, **overrides)
    obs = ObstacleSet(feats)
    gr = GuardRail(**{**{f.name: getattr(gp.guard_rail, f.name) for f in fields(GuardRail)}, **overrides})
    C_H = feats[0].law.K
    y_tape = 0.5 * gp.wheelset.back_to_back + gp.flange_back.face_offset
    r0 = gp.wheelset.wheel_radius
    cands = []
    for sd, yt in (("left", y_tape), ("right", -y_tape)):
        cands += [gp.candidate(0, sd), *wheel_candidates(0, sd, yt, r0)]
    cset = CandidateSet(tuple(cands))
    shifts = (np.arange(0.0, gr.clearance + 0.002 + 1e-12, 1e-4) if shifts_m is None
              else np.atleast_1d(np.asarray(shifts_m, dtype=float)))
    toward = 1.0 if side == "right" else -1.0     # the right rail's guard rail lies toward +y of its wheel
    n = len(cset)
    rot = np.zeros((1, 3, 3))
    phi = -toward * roll        # rotation about +x; the guarded wheel lies at -toward * y_tape
    c, s = math.cos(phi), math.sin(phi)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rot[0] = np.array(((cy, -sy, 0.0), (sy, cy, 0.0), (0.0, 0.0, 1.0))) @ np.array(
        ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c)))
    y_pivot = toward * y_tape   # tape point of the other wheel, on the rail-top plane
    y_c = y_pivot + c * (0.0 - y_pivot) - s * r0
    z_c = s * (0.0 - y_pivot) + c * r0
    zero = np.zeros((1, 3))
    rows = []
    for sh in shifts:
        pos = np.array([[100.0, y_c + toward * sh, z_c + lift]])
        out = np.zeros((n, N_OUT))
        fl = np.zeros((obs.n_features + 1, 6))
        gl = np.zeros((obs.n_groups + 1, 3))
        obstacle_forces(align.tables, obs.tables, cset.table, pos, rot, zero, zero, np.full(n, 100.0),
                        new_contact_state(n), True, out, fl, gl, np.zeros(N_WORK))
        pen = float(out[:, OUT_MAX_PEN].max())
        dh = series_hertz_split(pen, C_H, gr.support_stiffness)
        deepest = int(np.argmax(out[:, OUT_MAX_PEN]))
        rows.append({
            "shift_m": float(sh), "force_y_N": float(toward * out[:, OUT_FYG].sum()),
            "force_z_N": float(out[:, OUT_FZG].sum()), "moment_x_N_m": float(out[:, OUT_MXG].sum()),
            "moment_z_N_m": float(out[:, OUT_MZG].sum()),
            "contact_s_m": float(fl[0, 3]) - 100.0 if pen > 0.0 else np.nan,
            "penetration_m": pen, "hertz_part_m": dh, "support_part_m": pen - dh,
            "elastic_energy_J": float(out[:, OUT_ENERGY].sum()),
            "contact_height_m": float(fl[0, 5]) if pen > 0.0 else np.nan,
            "contacts": ",".join(cset.names[i] for i in range(n) if out[i, OUT_N_ACTIVE] > 0.0),
            "series_law_N": -guard_rail_force(sh - gr.clearance, 0.0, C_H, gr.support_stiffness, 0.0),
            "deepest_candidate": cset.names[deepest] if pen > 0.0 else "",
            "guarded_wheel_lift_m": z_c + lift + s * (-toward * y_tape) - c * r0})
    return pd.DataFrame(rows)


# ============================================================================================
# compiled geometry
# ============================================================================================

@numba.njit(cache=True)
def track_frame(align_tables, s, state, Q):
    """Track frame at arc length s: fills ``state`` (track_state) and ``Q`` (3x3, columns e_s, e_y, e_z).

    ``Q = Rz(psi) Ry(-atan(grade)) Rx(-phi)``, psi the heading, phi the cant
    angle (positive raises the right rail: e_y tilts down to the left).

    Parameters
    ----------
    align_tables : tuple
        :attr:`workbench.track.Alignment.tables`.
    s : float
        Arc length [m].
    state : (N_STATE,) float array
        Receives the alignment state at s.
    Q : (3, 3) float array
        Receives the rotation track -> global.

    References
    ----------
    EN 13803 (2017) cant definitions; rotation sequence as in
    ``workbench.track.alignment`` (track plane rolled by -phi).
    """
    track_state(align_tables, s, state)
    t00, t01, t02, t10, t11, t12, t20, t21, t22 = track_rotation(state[HEADING], state[GRADE], state[CANT_ANGLE])
    Q[0, 0] = t00
    Q[0, 1] = t01
    Q[0, 2] = t02
    Q[1, 0] = t10
    Q[1, 1] = t11
    Q[1, 2] = t12
    Q[2, 0] = t20
    Q[2, 1] = t21
    Q[2, 2] = t22


@numba.njit(cache=True)
def global_to_track(align_tables, x, y, z, s_guess, state, Q, pos):
    """Track coordinates (s, y, z) of a global point; also the frame there.

    Parameters
    ----------
    align_tables : tuple
        :attr:`workbench.track.Alignment.tables`.
    x, y, z : float
        Global position [m].
    s_guess : float
        Previous arc length [m] (search start).
    state : (N_STATE,) float array
        Receives the alignment state at the foot point.
    Q : (3, 3) float array
        Receives the frame (track -> global).
    pos : (3,) float array
        Receives (s, y, z) [m].

    Returns
    -------
    int
        Projection status of :func:`workbench.track.track_project` (0, 1 ok; -1 no foot point).

    References
    ----------
    Hu & Wallner (2005) point projection, via ``track_project``.
    """
    s, d, status = track_project(align_tables, x, y, s_guess, _PROJECT_WINDOW)
    track_frame(align_tables, s, state, Q)
    dz = z - state[Z]
    ph = state[CANT_ANGLE]
    c, sn = math.cos(ph), math.sin(ph)
    pos[0] = s
    pos[1] = d * c - dz * sn
    pos[2] = d * sn + dz * c
    return status


@numba.njit(cache=True)
def track_to_global(align_tables, s, y, z, state, out):
    """Global position of the track point (s, y, z); inverse of :func:`global_to_track`.

    Parameters
    ----------
    align_tables : tuple
    s, y, z : float
        Track coordinates [m].
    state : (N_STATE,) float array
        Work array (receives the alignment state at s).
    out : (3,) float array
        Receives x, y, z [m].

    References
    ----------
    Cant rotation about the centreline at top-of-rail level, ``workbench.track.alignment``.
    """
    track_state(align_tables, s, state)
    ph = state[CANT_ANGLE]
    c, sn = math.cos(ph), math.sin(ph)
    d = y * c + z * sn
    dz = -y * sn + z * c
    psi = state[HEADING]
    out[0] = state[X] - d * math.sin(psi)
    out[1] = state[Y] + d * math.cos(psi)
    out[2] = state[Z] + dz


@numba.njit(cache=True)
def _bottom_point(Cs, Cy, Cz, As, Ay, Az, R):
    # lowest point of the circle (centre C, unit axis A, radius R): C - R u/|u|, u = e_z - (A.e_z) A
    us = -Az * As
    uy = -Az * Ay
    uz = 1.0 - Az * Az
    lu2 = us * us + uy * uy + uz * uz
    if R == 0.0 or lu2 < _EPS_AXIS:
        return Cs, Cy, Cz
    inv = R / math.sqrt(lu2)
    return Cs - us * inv, Cy - uy * inv, Cz - uz * inv


@numba.njit(cache=True)
def _lowest_point(Cs, Cy, Cz, As, Ay, Az, R, h, rho):
    # lowest point of the rounded core: bottom of the circle, lower end of the cylinder, minus the rounding
    Ps, Py, Pz = _bottom_point(Cs, Cy, Cz, As, Ay, Az, R)
    t = 0.0
    if Az > 0.0:
        t = -h
    elif Az < 0.0:
        t = h
    return Ps + t * As, Py + t * Ay, Pz + t * Az - rho


@numba.njit(cache=True)
def _sz_gap(sc, zc, s0, s1, z0, z1, R):
    # signed distance, minus R, of the side-view disc centred at (sc, zc) from the rectangle [s0,s1] x [z0,z1]
    ds = sc - min(max(sc, s0), s1)
    dz = zc - min(max(zc, z0), z1)
    dist = math.sqrt(ds * ds + dz * dz)
    if dist > _EPS_DIST:
        return dist - R
    return -min(min(sc - s0, s1 - sc), min(zc - z0, z1 - zc)) - R


@numba.njit(cache=True)
def _box_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho):
    """Signed gap candidate-box [m], unit normal (box to candidate), contact point, and the gap's gradients.

    Returns ``(gap, n_s, n_y, n_z, x_s, x_y, x_z, a_s, a_y, a_z, g_s, g_y, g_z)``: ``a`` the derivative of
    the gap with respect to a translation of the candidate, ``g`` with respect to a rotation about its
    centre (``d gap / dt = a . v_C + g . omega``; module docstring, "Conservative box contact").
    """
    rf = f[F_RADIUS]
    s0 = f[F_S0] + rf
    s1 = f[F_S1] - rf
    y0 = f[F_Y0] + rf
    y1 = f[F_Y1] - rf
    z0 = f[F_Z0] + rf
    z1 = f[F_Z1] - rf
    Ps, Py, Pz = _bottom_point(Cs, Cy, Cz, As, Ay, Az, R)
    # lateral reference y_L: where the plane of the (rolled) disc is at the height z_r of the box closest to
    # the centre (within the box's core height and between the disc's bottom and its centre), at s = C_s;
    # y_L = C_y - A_z (z_r - C_z) / A_y. Its gradient (d y_L / dC, d y_L / dA), for the chain rule below.
    lyc_z = 0.0          # d y_L / d C_z (d y_L / d C_y = 1, d y_L / d C_s = 0)
    lya_s = 0.0          # d y_L / d A_s
    lya_y = 0.0          # d y_L / d A_y
    lya_z = 0.0          # d y_L / d A_z
    lu2 = (Az * As) ** 2 + (Az * Ay) ** 2 + (1.0 - Az * Az) ** 2
    if R > 0.0 and lu2 >= _EPS_AXIS and abs(Ay) >= _AY_PLANE:
        z_r = min(min(max(Cz, z0), z1), Cz)
        w = math.sqrt(max(0.0, 1.0 - Az * Az))
        case = 0                     # z_r = C_z: y_L = C_y
        if z_r < Cz:
            case = 1                 # a face height of the box
            if z_r <= Cz - R * w:
                z_r = Cz - R * w     # the disc's bottom (y_L = P_y unyawed)
                case = 2
        D = z_r - Cz
        YL = Cy - Az * D / Ay
        if case > 0:
            lya_y = Az * D / (Ay * Ay)
            lya_z = -D / Ay
            if case == 1:
                lyc_z = Az / Ay
            elif w > 0.0:
                lya_z -= Az / Ay * R * Az / w
    else:
        # a point, a disc lying flat, or an axis across the track: the bottom point's lateral position
        YL = Py
        us = -Az * As
        uy = -Az * Ay
        uz = 1.0 - Az * Az
        if R > 0.0 and lu2 >= _EPS_AXIS:
            lu = math.sqrt(lu2)
            # P_y = C_y - R u_y / |u|: d P_y / dA = -R/|u| M^T (e_y - uhat uhat_y), M^T x = -(e_z A.x + A_z x)
            hy = uy / lu
            xs_ = -us / lu * hy
            xy_ = 1.0 - uy / lu * hy
            xz_ = -uz / lu * hy
            c = R / lu
            lya_y = c * Az * xy_
            lya_z = c * (As * xs_ + Ay * xy_ + Az * xz_ + Az * xz_)
            lya_s = c * Az * xs_
    # the core's bottom line P + t A, t in [-h, h]: its part over the box's lateral range
    ya = YL - h * Ay
    yb = YL + h * Ay
    yc_lo = min(ya, yb)
    yc_hi = max(ya, yb)
    edge = False   # t is set by the box's lateral face (moves with y_L and A_y)
    if yc_hi >= y0 and yc_lo <= y1:
        lo_edge = False
        hi_edge = False
        if abs(Ay) > 1e-12:
            ta = (y0 - YL) / Ay
            tb = (y1 - YL) / Ay
            t_lo = max(-h, min(ta, tb))
            t_hi = min(h, max(ta, tb))
            lo_edge = min(ta, tb) > -h
            hi_edge = max(ta, tb) < h
        else:
            t_lo = -h
            t_hi = h
        # the point of the overlapping part whose side-view disc is nearest the rectangle: the side-view
        # distance is convex along the line, so its minimum is at an end, at the projection of a corner, or
        # where the line crosses a side of the rectangle (outside it; see the module docstring)
        t = min(max(0.0, t_lo), t_hi)
        if t_hi > t_lo:
            zr = Pz + R
            best = _sz_gap(Ps + t * As, zr + t * Az, s0, s1, z0, z1, R)
            d2 = As * As + Az * Az
            for k in range(10):
                if k == 0:
                    tc = t_lo
                elif k == 1:
                    tc = t_hi
                elif k < 6:
                    if d2 < _EPS_AXIS:
                        continue
                    sk = s0 if k < 4 else s1
                    zk = z0 if k % 2 == 0 else z1
                    tc = ((sk - Ps) * As + (zk - zr) * Az) / d2
                elif k < 8:
                    if As == 0.0:
                        continue
                    tc = ((s0 if k == 6 else s1) - Ps) / As
                else:
                    if Az == 0.0:
                        continue
                    tc = ((z0 if k == 8 else z1) - zr) / Az
                tc = min(max(tc, t_lo), t_hi)
                g = _sz_gap(Ps + tc * As, zr + tc * Az, s0, s1, z0, z1, R)
                if g < best:
                    best = g
                    t = tc
        edge = (t == t_lo and lo_edge) or (t == t_hi and hi_edge)
        down = y1 - yc_lo   # translation +y that separates
        up = yc_hi - y0     # translation -y that separates
        if down <= up:
            gy = -down
            ny = 1.0
        else:
            gy = -up
            ny = -1.0
        qy = min(max(YL + t * Ay, y0), y1)
    else:
        if yc_lo > y1:
            gy = yc_lo - y1
            ny = 1.0
            qy = y1
            t = -h if ya <= yb else h
        else:
            gy = y0 - yc_hi
            ny = -1.0
            qy = y0
            t = h if ya <= yb else -h
    Bs = Ps + t * As
    Bz = Pz + t * Az
    # side view: disc of radius R through the bottom point vs rectangle [s0,s1] x [z0,z1]
    sc = Bs
    zc = Bz + R
    qs = min(max(sc, s0), s1)
    qz = min(max(zc, z0), z1)
    ds = sc - qs
    dz = zc - qz
    dist = math.sqrt(ds * ds + dz * dz)
    if dist > _EPS_DIST:
        g_sz = dist - R
        ns = ds / dist
        nz = dz / dist
    else:
        # centre inside the rectangle: leave through the nearest side
        e0 = sc - s0
        e1 = s1 - sc
        e2 = zc - z0
        e3 = z1 - zc
        m = min(min(e0, e1), min(e2, e3))
        g_sz = -m - R
        ns = 0.0
        nz = 0.0
        if m == e3:
            nz = 1.0
            qz = z1
        elif m == e0:
            ns = -1.0
            qs = s0
        elif m == e1:
            ns = 1.0
            qs = s1
        else:
            nz = -1.0
            qz = z0
    if g_sz > 0.0 and gy > 0.0:
        d = math.sqrt(g_sz * g_sz + gy * gy)
        n0 = ns * g_sz / d
        n1 = ny * gy / d
        n2 = nz * g_sz / d
    elif g_sz >= gy:
        d = g_sz
        n0 = ns
        n1 = 0.0
        n2 = nz
    else:
        d = gy
        n0 = 0.0
        n1 = ny
        n2 = 0.0
    # gradients: d(d) = n0 dB_s + n2 dB_z + (n1 ny) d(gy), B = P + t A, gy = ny y_L - h |A_y| + const
    sgn_ay = 1.0 if Ay > 0.0 else (-1.0 if Ay < 0.0 else 0.0)
    k_t = n0 * As + n2 * Az          # d(d)/dt
    # side view through P (dP = dC + J dA)
    a_s = n0
    a_y = 0.0
    a_z = n2
    b_s = t * n0
    b_y = 0.0
    b_z = t * n2
    us = -Az * As
    uy = -Az * Ay
    uz = 1.0 - Az * Az
    if R > 0.0 and lu2 >= _EPS_AXIS:
        lu = math.sqrt(lu2)
        us /= lu
        uy /= lu
        uz /= lu
        ua = us * n0 + uz * n2
        ps_ = n0 - us * ua
        py_ = -uy * ua
        pz_ = n2 - uz * ua
        c = R / lu
        b_s += c * Az * ps_
        b_y += c * Az * py_
        b_z += c * (As * ps_ + Ay * py_ + Az * pz_ + Az * pz_)
    # lateral through y_L, and t on a lateral face (t = (y_face - y_L) / A_y: dt = -(dy_L + t dA_y) / A_y)
    cl = n1                          # d(d)/d y_L (n1 = (n1 ny) ny)
    if edge:
        cl -= k_t / Ay
        b_y -= k_t * t / Ay
    a_y += cl
    a_z += cl * lyc_z
    b_s += cl * lya_s
    b_y += cl * lya_y - n1 * ny * h * sgn_ay
    b_z += cl * lya_z
    # rotation about the centre: dA = dtheta x A, so g = A x (d gap / dA)
    g_s = Ay * b_z - Az * b_y
    g_y = Az * b_s - As * b_z
    g_z = As * b_y - Ay * b_s
    return (d - rho - rf, n0, n1, n2, qs + rf * n0, qy + rf * n1, qz + rf * n2, a_s, a_y, a_z, g_s, g_y, g_z)


@numba.njit(cache=True)
def _circle_line_f(th, dy, dz, uy, uz, vy, vz):
    # squared distance (y, z) of the circle point at angle th from the line, and its first two derivatives
    c = math.cos(th)
    s = math.sin(th)
    qy = dy + c * uy + s * vy
    qz = dz + c * uz + s * vz
    q1y = -s * uy + c * vy
    q1z = -s * uz + c * vz
    return (qy * qy + qz * qz, 2.0 * (qy * q1y + qz * q1z),
            2.0 * (q1y * q1y + q1z * q1z - qy * (qy - dy) - qz * (qz - dz)))


@numba.njit(cache=True)
def _line_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho):
    """Signed gap candidate-bar [m], unit normal (bar to candidate), contact point on the bar, gradients (a, g).

    nan off the bar's ends; ``a``, ``g`` as in :func:`_box_gap`.

    The bar is the line ``(s, F_PY, F_PZ)``, s in [F_S0, F_S1], inflated by
    F_RADIUS. The circle-to-line distance is exact for any orientation: the
    squared distance of the circle point at angle th from the line is a
    trigonometric polynomial of degree 2 in th (at most two minima), sampled
    at ``_LINE_SAMPLES`` angles, each sampled local minimum refined by
    safeguarded Newton steps within its sampling interval. A cylinder core
    uses its cross-section nearest the line. The contact lies at the s of the
    nearest circle point; beyond the bar's ends there is none (open ends).
    """
    gy = f[F_PY]
    gz = f[F_PZ]
    rf = f[F_RADIUS]
    # lateral reject: the core reaches |A_y| h + R sqrt(1 - A_y^2) from its centre across the track
    reach_y = h * abs(Ay) + R * math.sqrt(max(0.0, 1.0 - Ay * Ay))
    far = abs(Cy - gy) - reach_y - rho - rf
    if far > 0.0:
        return far, 0.0, 0.0, 0.0, Cs, gy, gz, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    C0s = Cs   # the candidate's centre: moments about it (the cross-section below may be off-centre)
    C0y = Cy
    C0z = Cz
    if h > 0.0:
        a2 = Ay * Ay + Az * Az
        if a2 > _EPS_AXIS:
            t = min(max(((gy - Cy) * Ay + (gz - Cz) * Az) / a2, -h), h)
            Cs += t * As
            Cy += t * Ay
            Cz += t * Az
    dy = Cy - gy
    dz = Cz - gz
    # orthonormal pair in the circle's plane: e1 from the track direction (or e_z for an axis along s)
    if abs(As) < 0.9:
        e1s, e1y, e1z = 1.0 - As * As, -As * Ay, -As * Az
    else:
        e1s, e1y, e1z = -Az * As, -Az * Ay, 1.0 - Az * Az
    n1 = math.sqrt(e1s * e1s + e1y * e1y + e1z * e1z)
    e1s /= n1
    e1y /= n1
    e1z /= n1
    e2s = Ay * e1z - Az * e1y
    e2y = Az * e1s - As * e1z
    e2z = As * e1y - Ay * e1s
    uy, uz, vy, vz = R * e1y, R * e1z, R * e2y, R * e2z
    # the (at most two) local minima of the squared distance: best th1 (f_1), second th2 (f_2)
    th1 = 0.0
    th2 = 0.0
    f_1 = np.inf
    f_2 = np.inf
    if R > 0.0:
        dth = 2.0 * math.pi / _LINE_SAMPLES
        f_prev = _circle_line_f(-dth, dy, dz, uy, uz, vy, vz)[0]
        f_here = _circle_line_f(0.0, dy, dz, uy, uz, vy, vz)[0]
        for k in range(_LINE_SAMPLES):
            th = k * dth
            f_next = _circle_line_f(th + dth, dy, dz, uy, uz, vy, vz)[0]
            if f_here <= f_prev and f_here <= f_next:
                x = th
                for _ in range(30):
                    _f0, f1, f2 = _circle_line_f(x, dy, dz, uy, uz, vy, vz)
                    step = -f1 / f2 if f2 > 0.0 else -0.25 * dth * math.copysign(1.0, f1)
                    x_new = min(max(x + step, th - dth), th + dth)
                    done = abs(x_new - x) <= 1e-13
                    x = x_new
                    if done:
                        break
                fx = _circle_line_f(x, dy, dz, uy, uz, vy, vz)[0]
                if fx < f_1:
                    f_2, th2 = f_1, th1
                    f_1, th1 = fx, x
                elif fx < f_2:
                    f_2, th2 = fx, x
            f_prev = f_here
            f_here = f_next
    Ps, ny, nz, gap = _line_point(th1, R, Cs, dy, dz, e1s, e1y, e1z, e2s, e2y, e2z, rho, rf)
    # gradients of the gap: translation a = n, rotation about the centre (x - C) x n with x on the bar surface
    # (on the normal through the circle point, so its material velocity has the circle point's normal rate)
    rs = Ps - C0s
    ry = gy + rf * ny - C0y
    rz = gz + rf * nz - C0z
    a_y = ny
    a_z = nz
    g_s = ry * nz - rz * ny
    g_y = -rs * nz
    g_z = rs * ny
    if f_2 < np.inf:
        # two minima (the ends of the chord the line cuts from a disc): blend them into one contact with a
        # smooth maximum of the two penetrations over _LINE_BLEND, so that the contact does not jump from
        # one end to the other when the yaw changes sign; the force and moment come from the blended gradient
        # (below), the weighted mean point and normal only place the friction and the feature load
        Ps2, ny2, nz2, gap2 = _line_point(th2, R, Cs, dy, dz, e1s, e1y, e1z, e2s, e2y, e2z, rho, rf)
        half = 0.5 * (gap2 - gap)          # half the difference of the penetrations -gap, -gap2
        root = math.sqrt(half * half + _LINE_BLEND * _LINE_BLEND)
        w1 = 0.5 + 0.5 * half / root
        w2 = 1.0 - w1
        gap = 0.5 * (gap + gap2) - root + _LINE_BLEND
        # the blend's gradient is w1 (gradient of end 1) + w2 (gradient of end 2)
        rs2 = Ps2 - C0s
        ry2 = gy + rf * ny2 - C0y
        rz2 = gz + rf * nz2 - C0z
        a_y = w1 * ny + w2 * ny2
        a_z = w1 * nz + w2 * nz2
        g_s = w1 * g_s + w2 * (ry2 * nz2 - rz2 * ny2)
        g_y = w1 * g_y - w2 * rs2 * nz2
        g_z = w1 * g_z + w2 * rs2 * ny2
        Ps = w1 * Ps + w2 * Ps2
        ny = w1 * ny + w2 * ny2
        nz = w1 * nz + w2 * nz2
        nn = math.sqrt(ny * ny + nz * nz)
        ny /= nn
        nz /= nn
    if Ps < f[F_S0] or Ps > f[F_S1]:
        return np.nan, 0.0, 0.0, 0.0, Ps, gy, gz, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    return gap, 0.0, ny, nz, Ps, gy + rf * ny, gz + rf * nz, 0.0, a_y, a_z, g_s, g_y, g_z


@numba.njit(cache=True)
def _line_point(th, R, Cs, dy, dz, e1s, e1y, e1z, e2s, e2y, e2z, rho, rf):
    # s of the circle point at angle th, unit normal (y, z) from the line to it, and the gap
    c = math.cos(th) * R
    s = math.sin(th) * R
    qy = dy + c * e1y + s * e2y
    qz = dz + c * e1z + s * e2z
    dist = math.sqrt(qy * qy + qz * qz)
    if dist > _EPS_DIST:
        ny = qy / dist
        nz = qz / dist
    else:
        ny = 1.0 if dy >= 0.0 else -1.0
        nz = 0.0
    return Cs + c * e1s + s * e2s, ny, nz, dist - rho - rf


@numba.njit(cache=True)
def _plane_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho):
    """Signed gap candidate-plane [m] (exact for any orientation), normal, point, gradients (a, g); nan outside.

    nan when outside the extent or too deep; ``a = n`` and ``g = (q - C) x n`` (q the foot of the exact
    support point on the plane), as in :func:`_box_gap`.
    """
    ns = f[F_NS]
    ny = f[F_NY]
    nz = f[F_NZ]
    an = As * ns + Ay * ny + Az * nz
    us = ns - an * As
    uy = ny - an * Ay
    uz = nz - an * Az
    lu2 = us * us + uy * uy + uz * uz
    Ps, Py, Pz = Cs, Cy, Cz
    if R > 0.0 and lu2 > _EPS_AXIS:
        inv = R / math.sqrt(lu2)
        Ps -= us * inv
        Py -= uy * inv
        Pz -= uz * inv
    if h > 0.0 and an != 0.0:
        sg = h if an > 0.0 else -h
        Ps -= sg * As
        Py -= sg * Ay
        Pz -= sg * Az
    d = (Ps - f[F_PS]) * ns + (Py - f[F_PY]) * ny + (Pz - f[F_PZ]) * nz
    gap = d - rho
    qs = Ps - d * ns
    qy = Py - d * ny
    qz = Pz - d * nz
    if (gap < -f[F_DEPTH] or qs < f[F_S0] or qs > f[F_S1] or qy < f[F_Y0] or qy > f[F_Y1] or qz < f[F_Z0]
            or qz > f[F_Z1]):
        return np.nan, ns, ny, nz, qs, qy, qz, ns, ny, nz, 0.0, 0.0, 0.0
    rs = qs - Cs
    ry = qy - Cy
    rz = qz - Cz
    return gap, ns, ny, nz, qs, qy, qz, ns, ny, nz, ry * nz - rz * ny, rz * ns - rs * nz, rs * ny - ry * ns


@numba.njit(cache=True)
def series_hertz_split(delta, C_H, K_s):
    r"""Hertz share d_H [m] of a total approach ``delta`` taken by a Hertz contact and a spring in series.

    The contact force ``F = C_H d_H^1.5`` also compresses the support spring
    by ``F / K_s``, so ``delta = d_H + C_H d_H^1.5 / K_s``. With ``u =
    sqrt(d_H)`` and ``a = C_H / K_s`` the residual ``g(u) = u^2 + a u^3 -
    delta`` is increasing and convex on u >= 0, so Newton's method started
    above the root decreases monotonically onto it without overshoot. The
    start ``u0 = min(sqrt(delta), (delta / a)^(1/3))`` is above the root
    (each term alone would take the whole delta) and within a factor sqrt(2)
    of it (one term carries at least delta / 2), so a few steps reach machine
    precision; at most 40 are taken. Scalar, allocation-free.

    Parameters
    ----------
    delta : float
        Total approach [m]; <= 0 gives 0.
    C_H : float
        Hertz constant [N/m^1.5], > 0.
    K_s : float
        Support stiffness [N/m], > 0; ``inf`` gives ``d_H = delta``.

    Returns
    -------
    float
        d_H [m], in [0, delta]; the force is ``C_H d_H^1.5`` and the spring
        takes ``delta - d_H``.

    References
    ----------
    Sun (2018), eq. (1) (Hertz force of the wheel back on the guard rail, the
    guard rail on a 250 MN/m lateral support); Johnson (1985), ch. 4.
    """
    if not delta > 0.0:
        return 0.0
    a = C_H / K_s
    if a == 0.0:
        return delta
    u = min(math.sqrt(delta), (delta / a) ** (1.0 / 3.0))
    for _ in range(40):
        g = u * u * (1.0 + a * u) - delta
        if g <= 0.0:
            break
        step = g / (u * (2.0 + 3.0 * a * u))
        u -= step
        if step <= 1e-15 * u:
            break
    return u * u


@numba.njit(cache=True)
def guard_rail_force(delta, ddelta, C_H, K_s, c):
    """Normal force [N] of the ``guard_rail`` law: Hertz in series with the support, plus damping, never tensile.

    ``F = max(0, C_H d_H^1.5 + c ddelta)`` for ``delta > 0`` (d_H from
    :func:`series_hertz_split`), else 0.

    Parameters
    ----------
    delta : float
        Total approach of wheel back and guard-rail head [m].
    ddelta : float
        Approach rate [m/s], > 0 closing.
    C_H : float
        Hertz constant [N/m^1.5].
    K_s : float
        Support stiffness [N/m] (``inf``: rigid).
    c : float
        Damping in parallel with the elastic pair [N s/m], >= 0.

    References
    ----------
    Sun (2018), eq. (1); damping: the paper has none (c = 0 reproduces it).
    """
    if not delta > 0.0:
        return 0.0
    dh = series_hertz_split(delta, C_H, K_s)
    return max(0.0, C_H * dh * math.sqrt(dh) + c * ddelta)


@numba.njit(cache=True)
def guard_rail_energy(delta, C_H, K_s):
    """Elastic energy [J] stored at total approach ``delta``: ``(2/5) C_H d_H^2.5 + F^2 / (2 K_s)``.

    The integral of the elastic force over delta (Hertz energy plus the
    spring's; for springs in series the energies add at the common force).

    References
    ----------
    Johnson (1985), ch. 4 (Hertz energy 2/5 F delta).
    """
    if not delta > 0.0:
        return 0.0
    dh = series_hertz_split(delta, C_H, K_s)
    F = C_H * dh * math.sqrt(dh)
    e = 0.4 * F * dh
    if K_s < math.inf:
        e += 0.5 * F * F / K_s
    return e


@numba.njit(cache=True)
def _normal_force(f, delta, ddelta, v0):
    law = int(f[F_LAW])
    if law == LAW_LN:
        return lankarani_nikravesh_force(delta, ddelta, v0, f[F_K], f[F_N], f[F_E], f[F_VMIN])
    if law == LAW_FLORES:
        return flores_force(delta, ddelta, v0, f[F_K], f[F_N], f[F_E], f[F_VMIN])
    if law == LAW_GUARD:
        return guard_rail_force(delta, ddelta, f[F_K], f[F_KSUP], f[F_C])
    if delta <= 0.0:
        return 0.0
    return max(0.0, f[F_K] * delta + f[F_C] * ddelta)


@numba.njit(cache=True)
def _elastic_force(f, delta):
    # elastic part of the normal force (d/d delta of _elastic_energy): K delta^n, or the guard rail's series pair
    if not delta > 0.0:
        return 0.0
    if int(f[F_LAW]) == LAW_GUARD:
        return guard_rail_force(delta, 0.0, f[F_K], f[F_KSUP], 0.0)
    return f[F_K] * delta ** f[F_N]


@numba.njit(cache=True)
def _elastic_energy(f, delta):
    # stored energy of the elastic part of the law (the hysteresis and damping terms dissipate)
    if int(f[F_LAW]) == LAW_GUARD:
        return guard_rail_energy(delta, f[F_K], f[F_KSUP])
    nn = f[F_N]
    return f[F_K] * delta ** (nn + 1.0) / (nn + 1.0)


@numba.njit(cache=True)
def _find_slot(state, ci, fi):
    for k in range(state.shape[1]):
        if state[ci, k, SLOT_FEATURE] == fi:
            return k
    return -1


@numba.njit(cache=True)
def _claim_slot(state, ci, fi, v0):
    for k in range(state.shape[1]):
        if state[ci, k, SLOT_FEATURE] < 0.0:
            state[ci, k, SLOT_FEATURE] = fi
            state[ci, k, SLOT_V0] = v0
            state[ci, k, SLOT_TOUCHED] = 1.0
            state[ci, k, SLOT_EVENT] = -1.0
            state[ci, k, SLOT_FORCE] = 0.0
            return k
    return -1


@numba.njit(cache=True)
def _apply(out, feature_load, group_load, row, group, Fs, Fy, Fz, xs, xy, xz, Cs, Cy, Cz, Ms, My, Mz):
    # force on the candidate at x plus a pure moment M; moment about C; the reaction goes to the feature and
    # its group (feature_load keeps the force and x, not the pure moment)
    out[OUT_FS] += Fs
    out[OUT_FY] += Fy
    out[OUT_FZ] += Fz
    rs = xs - Cs
    ry = xy - Cy
    rz = xz - Cz
    out[OUT_MS] += ry * Fz - rz * Fy + Ms
    out[OUT_MY] += rz * Fs - rs * Fz + My
    out[OUT_MZ] += rs * Fy - ry * Fs + Mz
    if feature_load.shape[0] > row:
        feature_load[row, 0] -= Fs
        feature_load[row, 1] -= Fy
        feature_load[row, 2] -= Fz
        feature_load[row, 3] = xs
        feature_load[row, 4] = xy
        feature_load[row, 5] = xz
    if group_load.shape[0] > group:
        group_load[group, 0] -= Fs
        group_load[group, 1] -= Fy
        group_load[group, 2] -= Fz


@numba.njit(cache=True)
def _contact_one(feats, fi, cand, ci, Cs, Cy, Cz, As, Ay, Az, vs, vy, vz, ws, wy, wz, z_low, state, update, out,
                 feature_load, group_load):
    f = feats[fi]
    R = cand[ci, C_R]
    h = cand[ci, C_H]
    rho = cand[ci, C_RHO]
    kind = int(f[F_KIND])
    if kind == KIND_BOX:
        if z_low > f[F_Z1]:
            return  # the whole candidate is above the box
        gap, ns, ny, nz, xs, xy, xz, a_s, a_y, a_z, g_s, g_y, g_z = _box_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho)
    elif kind == KIND_LINE:
        gap, ns, ny, nz, xs, xy, xz, a_s, a_y, a_z, g_s, g_y, g_z = _line_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho)
    else:
        gap, ns, ny, nz, xs, xy, xz, a_s, a_y, a_z, g_s, g_y, g_z = _plane_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h,
                                                                               rho)
    if not gap < 0.0:   # separated, or nan (outside a plane's extent)
        return
    a2 = a_s * a_s + a_y * a_y + a_z * a_z
    if not a2 > 0.0:
        return
    delta = -gap
    # penetration rate: the time derivative of the gap function itself, d gap/dt = a . v + g . omega
    ddelta = -(a_s * vs + a_y * vy + a_z * vz + g_s * ws + g_y * wy + g_z * wz)
    # the normal force fn (a, g) (force fn a, moment fn g about C) as fn a on its line of action, at the point
    # of that line nearest the narrow-phase contact point, plus the pure moment along a (module docstring)
    ls = Cs + (a_y * g_z - a_z * g_y) / a2
    ly = Cy + (a_z * g_s - a_s * g_z) / a2
    lz = Cz + (a_s * g_y - a_y * g_s) / a2
    lam = ((xs - ls) * a_s + (xy - ly) * a_y + (xz - lz) * a_z) / a2
    xs = ls + lam * a_s
    xy = ly + lam * a_y
    xz = lz + lam * a_z
    m_par = (a_s * g_s + a_y * g_y + a_z * g_z) / a2
    an = math.sqrt(a2)
    ns = a_s / an
    ny = a_y / an
    nz = a_z / an
    # material velocity of the candidate at that point (friction acts there, on its slip)
    rs = xs - Cs
    ry = xy - Cy
    rz = xz - Cz
    ps = vs + wy * rz - wz * ry
    py = vy + wz * rs - ws * rz
    pz = vz + ws * ry - wy * rs
    vn = ps * ns + py * ny + pz * nz
    k = _find_slot(state, ci, fi)
    if k >= 0:
        v0 = state[ci, k, SLOT_V0]
        if update:
            state[ci, k, SLOT_TOUCHED] = 1.0
    else:
        v0 = max(ddelta, 0.0)
        if update:
            k = _claim_slot(state, ci, fi, v0)
            if k < 0:
                out[OUT_OVERFLOW] += 1.0
    fl = _normal_force(f, delta, ddelta, v0)   # the law's force; the applied normal force is fl |a|
    fn = fl * an
    if k >= 0 and update:
        state[ci, k, SLOT_FORCE] = fn
    # friction on the tangential slip
    ts = ps - vn * ns
    ty = py - vn * ny
    tz = pz - vn * nz
    vt = math.sqrt(ts * ts + ty * ty + tz * tz)
    Fs = fl * a_s
    Fy = fl * a_y
    Fz = fl * a_z
    if vt > 0.0 and f[F_MU] > 0.0 and fn > 0.0:
        ft, _unused = coulomb_friction_force(vt, 0.0, fn, f[F_MU], f[F_VFRIC])
        Fs += ft * ts / vt
        Fy += ft * ty / vt
        Fz += ft * tz / vt
        out[OUT_DISS] -= ft * vt
    out[OUT_DISS] += (fl - _elastic_force(f, delta)) * ddelta
    _apply(out, feature_load, group_load, fi, int(f[F_GROUP]), Fs, Fy, Fz, xs, xy, xz, Cs, Cy, Cz,
           fl * m_par * a_s, fl * m_par * a_y, fl * m_par * a_z)
    out[OUT_NORMAL_SUM] += fn
    out[OUT_N_ACTIVE] += 1.0
    if delta > out[OUT_MAX_PEN]:
        out[OUT_MAX_PEN] = delta
        out[OUT_DEEPEST] = fi
    out[OUT_ENERGY] += _elastic_energy(f, delta)


@numba.njit(cache=True)
def _para_int(p, a, xi1, xi2):
    # integral of p (1 - xi^2) dx over x = s + a xi, xi in [xi1, xi2]
    return p * a * ((xi2 - xi1) - (xi2 ** 3 - xi1 ** 3) / 3.0)


@numba.njit(cache=True)
def _ballast(tables, cand, ci, Cs, Cy, Cz, As, Ay, Az, vs, vy, vz, ws, wy, wz, state, update, out,
             feature_load, group_load):
    bal = tables[6]
    if bal[B_ON] == 0.0 or cand[ci, C_BALLAST] == 0.0:
        return
    R = cand[ci, C_R]
    h = cand[ci, C_H]
    rho = cand[ci, C_RHO]
    Ps, Py, Pz = _lowest_point(Cs, Cy, Cz, As, Ay, Az, R, h, rho)
    edge = bal[B_HALF_LEN] + bal[B_SHOULDER]
    ay_abs = abs(Py)
    zb = bal[B_ZS]
    if ay_abs > edge:
        zb -= (ay_abs - edge) / bal[B_SLOPE]
    p = zb - Pz
    if p <= 0.0:
        return
    Ra = max(R + rho, bal[B_RMIN])
    Rb = max(rho, bal[B_RMIN])
    hy = h * abs(Ay)
    a = math.sqrt(2.0 * Ra * p)
    pb = min(p, Rb)
    bh = math.sqrt(2.0 * Rb * pb)
    V = a * p * (0.5 * math.pi * bh + 8.0 / 3.0 * hy)
    # potential: integral of V dp (paraboloid cap, width saturating at p = Rb)
    c1 = math.sqrt(2.0 * Ra)
    if p <= Rb:
        W = math.pi / 3.0 * math.sqrt(Ra * Rb) * p ** 3 + 16.0 / 15.0 * hy * c1 * p ** 2.5
    else:
        W = math.pi / 3.0 * math.sqrt(Ra * Rb) * Rb ** 3 + 16.0 / 15.0 * hy * c1 * p ** 2.5 \
            + 0.5 * math.pi * c1 * math.sqrt(2.0 * Rb * Rb) * (p ** 2.5 - Rb ** 2.5) / 2.5
    # part of the footprint over sleepers (inside the sleeper length only)
    frac = 1.0
    pos = tables[5]
    if ay_abs <= bal[B_HALF_LEN] and pos.shape[0] > 0:
        full = 4.0 / 3.0 * a * p
        covered = 0.0
        hw = 0.5 * bal[B_WIDTH]
        i_lo, i_hi = _window(pos, Ps, a + hw)
        for i in range(i_lo, i_hi):
            x1 = max((pos[i] - hw - Ps) / a, -1.0)
            x2 = min((pos[i] + hw - Ps) / a, 1.0)
            if x2 > x1:
                covered += _para_int(p, a, x1, x2)
        frac = max(0.0, 1.0 - covered / full)
    if frac <= 0.0:
        return
    fe = bal[B_C] * V * frac
    # material velocity at the lowest point (slip) and shape velocity (spin about the axis removed)
    rs = Ps - Cs
    ry = Py - Cy
    rz = Pz - Cz
    ps = vs + wy * rz - wz * ry
    py = vy + wz * rs - ws * rz
    pz = vz + ws * ry - wy * rs
    wa = ws * As + wy * Ay + wz * Az
    os_ = ws - wa * As
    oy = wy - wa * Ay
    oz = wz - wa * Az
    us_ = vs + oy * rz - oz * ry
    uy_ = vy + oz * rs - os_ * rz
    uz_ = vz + os_ * ry - oy * rs
    pdot = -uz_
    fi = tables[4][M_N_FEATURES]
    k = _find_slot(state, ci, fi)
    if k >= 0:
        v0 = state[ci, k, SLOT_V0]
        if update:
            state[ci, k, SLOT_TOUCHED] = 1.0
    else:
        v0 = max(pdot, 0.0)
        if update:
            k = _claim_slot(state, ci, fi, v0)
            if k < 0:
                out[OUT_OVERFLOW] += 1.0
    # Flores hysteresis on the elastic bed force: flores_force(1, p', v0, K = fe, n = 1) = fe (1 + D p'/v0)
    Fz = flores_force(1.0, pdot, v0, fe, 1.0, bal[B_E], bal[B_VMIN])
    cd = bal[B_RHO] * bal[B_CD]
    Az_ = math.pi * a * bh + 4.0 * a * hy
    if pdot > 0.0:
        Fz += cd * Az_ * pdot * pdot
    if k >= 0 and update:
        state[ci, k, SLOT_FORCE] = Fz
    # horizontal: ploughing (shape velocity), friction (slip), inertial drag
    mps = math.sqrt(p / (2.0 * Ra - p)) if p < Ra else 1.0
    mpy = math.sqrt(p / (2.0 * Rb - p)) if p < Rb else 1.0
    mps = min(mps, 1.0)
    mpy = min(mpy, 1.0)
    wn = math.sqrt(us_ * us_ + uy_ * uy_ + bal[B_VFRIC] * bal[B_VFRIC])
    As_ = 2.0 / 3.0 * (2.0 * bh) * p + 2.0 * hy * p
    Ay_ = 4.0 / 3.0 * a * p
    # ploughing and drag: against the shape velocity u at the lowest point; the bed's pressure on the rim is
    # radial, so their resultant passes through the axis: at P, without its moment about the axis. Their power
    # is then F_h . u (a spin about the axis does no work on them), never positive
    hs = -Fz * mps * us_ / wn - cd * As_ * abs(us_) * us_
    hy_ = -Fz * mpy * uy_ / wn - cd * Ay_ * abs(uy_) * uy_
    ma = (ry * 0.0 - rz * hy_) * As + (rz * hs - rs * 0.0) * Ay + (rs * hy_ - ry * hs) * Az   # (r x F_h) . A
    fs, fy = coulomb_friction_force(ps, py, Fz, bal[B_MU], bal[B_VFRIC])
    Fs = hs + fs
    Fy = hy_ + fy
    out[OUT_DISS] += (Fz - fe) * pdot - (fs * ps + fy * py) - (hs * us_ + hy_ * uy_)
    ngroups = int(tables[4][M_N_GROUPS])
    _apply(out, feature_load, group_load, int(fi), ngroups, Fs, Fy, Fz, Ps, Py, Pz, Cs, Cy, Cz, -ma * As, -ma * Ay,
           -ma * Az)
    out[OUT_SINKAGE] = p
    out[OUT_BFS] = Fs
    out[OUT_BFY] = Fy
    out[OUT_BFZ] = Fz
    out[OUT_ENERGY] += bal[B_C] * frac * W
    out[OUT_N_ACTIVE] += 1.0


@numba.njit(cache=True)
def candidate_forces(tables, cand, ci, pos, axis, vel, omega, state, update, out, feature_load, group_load):
    """Contact and ballast forces on one candidate from all features near it, in the track frame.

    Broad phase: the short features whose start lies in
    ``[s - reach - L_max, s + reach]`` (binary search on the s-sorted
    starts; L_max the longest short feature, reach = R + h + rho) and every
    long feature (rails, walls). Narrow phase: :func:`_box_gap` /
    :func:`_plane_gap`; law per feature; friction on the slip; ballast last.

    Parameters
    ----------
    tables : tuple
        :attr:`ObstacleSet.tables`.
    cand : (n_cand, N_CCOL) float array
        :attr:`CandidateSet.table`.
    ci : int
        Candidate row.
    pos : (3,) float array
        Centre of the candidate core, track coordinates (s, y, z) [m].
    axis : (3,) float array
        Unit axis of the core, track frame.
    vel : (3,) float array
        Velocity of the centre, track frame [m/s].
    omega : (3,) float array
        Angular velocity of the body, track frame [rad/s].
    state : (n_cand, MAX_ACTIVE, N_SLOT) float array
        Contact slots (:func:`new_contact_state`), read and (``update``) written.
    update : bool
        Store v0 at first touch and free separated slots.
    out : (N_OUT,) float array
        Overwritten: force on the candidate and moment about the centre
        (track frame, fields ``OUT_FS``..``OUT_MZ``), diagnostics; the global
        fields are left to :func:`obstacle_forces`.
    feature_load : (n_features + 1, 6) float array
        Accumulates the reaction on each feature (track frame) and records the
        contact point (on the force's line of action; a box contact's pure
        moment about that line, see the module docstring, is not recorded);
        the last row is the ballast. A (0, 6) array skips it.
    group_load : (n_groups + 1, 3) float array
        Accumulates the reactions per group (last row: ballast); (0, 3) skips.

    References
    ----------
    Santelia et al. (candidate contact points); Lankarani & Nikravesh
    (1990); Flores et al. (2011); Brabie & Andersson (2009), sec. 3.3.2.
    """
    for j in range(N_OUT):
        out[j] = 0.0
    out[OUT_DEEPEST] = -1.0
    out[OUT_S] = pos[0]
    out[OUT_Y] = pos[1]
    out[OUT_Z] = pos[2]
    z_low = _lowest_point(pos[0], pos[1], pos[2], axis[0], axis[1], axis[2], cand[ci, C_R], cand[ci, C_H],
                          cand[ci, C_RHO])[2]
    out[OUT_LOWEST_Z] = z_low
    if update:
        for k in range(state.shape[1]):
            state[ci, k, SLOT_TOUCHED] = 0.0
    feats = tables[0]
    order = tables[1]
    s0s = tables[2]
    longs = tables[3]
    meta = tables[4]
    Cs = pos[0]
    Cy = pos[1]
    Cz = pos[2]
    As = axis[0]
    Ay = axis[1]
    Az = axis[2]
    vs = vel[0]
    vy = vel[1]
    vz = vel[2]
    ws = omega[0]
    wy = omega[1]
    wz = omega[2]
    reach = cand[ci, C_R] + cand[ci, C_H] + cand[ci, C_RHO]
    n_short = order.shape[0]
    if n_short > 0:
        lo_s = Cs - reach - meta[M_MAX_SHORT]
        hi_s = Cs + reach
        i_lo, i_hi = _window(s0s, 0.5 * (lo_s + hi_s), 0.5 * (hi_s - lo_s))
        for i in range(i_lo, i_hi):
            fi = order[i]
            if feats[fi, F_S1] < Cs - reach:
                continue
            _contact_one(feats, fi, cand, ci, Cs, Cy, Cz, As, Ay, Az, vs, vy, vz, ws, wy, wz, z_low, state, update, out,
                         feature_load, group_load)
    for i in range(longs.shape[0]):
        fi = longs[i]
        if feats[fi, F_S1] < Cs - reach or feats[fi, F_S0] > Cs + reach:
            continue
        _contact_one(feats, fi, cand, ci, Cs, Cy, Cz, As, Ay, Az, vs, vy, vz, ws, wy, wz, z_low, state, update, out,
                     feature_load, group_load)
    _ballast(tables, cand, ci, Cs, Cy, Cz, As, Ay, Az, vs, vy, vz, ws, wy, wz, state, update, out, feature_load,
             group_load)
    if update:
        for k in range(state.shape[1]):
            if state[ci, k, SLOT_FEATURE] >= 0.0 and state[ci, k, SLOT_TOUCHED] == 0.0:
                state[ci, k, SLOT_FEATURE] = -1.0
                state[ci, k, SLOT_V0] = 0.0
                state[ci, k, SLOT_EVENT] = -1.0
                state[ci, k, SLOT_FORCE] = 0.0


@numba.njit(cache=True)
def obstacle_forces(align_tables, tables, cand, body_pos, body_rot, body_vel, body_omega, s_guess, state, update,
                    out, feature_load, group_load, work):
    """Obstacle forces on every candidate from the bodies' global states.

    For candidate i on body b: the core centre ``x = r_b + R_b p_i`` and
    axis ``R_b a_i``, the velocity ``v_b + omega_b x (R_b p_i)``; projected
    on the track (:func:`global_to_track`, starting from ``s_guess[i]``,
    which is updated), evaluated by :func:`candidate_forces`, and the force
    and the moment about the body origin ``r_b`` written in global
    coordinates to ``out[i, OUT_FXG:OUT_MZG + 1]``.

    Parameters
    ----------
    align_tables : tuple
        :attr:`workbench.track.Alignment.tables`.
    tables : tuple
        :attr:`ObstacleSet.tables`.
    cand : (n_cand, N_CCOL) float array
        :attr:`CandidateSet.table`.
    body_pos : (n_bodies, 3) float array
        Body origins, global [m].
    body_rot : (n_bodies, 3, 3) float array
        Rotation body -> global.
    body_vel, body_omega : (n_bodies, 3) float arrays
        Velocity of the origin [m/s] and angular velocity [rad/s], global.
    s_guess : (n_cand,) float array
        Last arc length of each candidate [m]; overwritten with the new one.
    state : (n_cand, MAX_ACTIVE, N_SLOT) float array
        Contact slots.
    update : bool
        See :func:`candidate_forces`.
    out : (n_cand, N_OUT) float array
        One output row per candidate.
    feature_load, group_load : float arrays
        Reaction accumulators, see :func:`candidate_forces`.
    work : (N_WORK,) float array
        Workspace.

    References
    ----------
    Santelia et al. (candidate points on bodies, trajectory and interpenetration per step).
    """
    st = work[W_STATE:W_STATE + N_STATE]
    Q = work[W_Q:W_Q + 9].reshape((3, 3))
    pos = work[W_POS:W_POS + 3]
    ax = work[W_AXIS:W_AXIS + 3]
    vel = work[W_VEL:W_VEL + 3]
    om = work[W_OMEGA:W_OMEGA + 3]
    for ci in range(cand.shape[0]):
        b = int(cand[ci, C_BODY])
        px = cand[ci, C_PX]
        py = cand[ci, C_PY]
        pz = cand[ci, C_PZ]
        R = body_rot[b]
        rx = R[0, 0] * px + R[0, 1] * py + R[0, 2] * pz
        ry = R[1, 0] * px + R[1, 1] * py + R[1, 2] * pz
        rz = R[2, 0] * px + R[2, 1] * py + R[2, 2] * pz
        gx = R[0, 0] * cand[ci, C_AX] + R[0, 1] * cand[ci, C_AY] + R[0, 2] * cand[ci, C_AZ]
        gy = R[1, 0] * cand[ci, C_AX] + R[1, 1] * cand[ci, C_AY] + R[1, 2] * cand[ci, C_AZ]
        gz = R[2, 0] * cand[ci, C_AX] + R[2, 1] * cand[ci, C_AY] + R[2, 2] * cand[ci, C_AZ]
        wx = body_omega[b, 0]
        wy = body_omega[b, 1]
        wz = body_omega[b, 2]
        vx = body_vel[b, 0] + wy * rz - wz * ry
        vy = body_vel[b, 1] + wz * rx - wx * rz
        vz = body_vel[b, 2] + wx * ry - wy * rx
        xg = body_pos[b, 0] + rx
        yg = body_pos[b, 1] + ry
        zg = body_pos[b, 2] + rz
        global_to_track(align_tables, xg, yg, zg, s_guess[ci], st, Q, pos)
        s_guess[ci] = pos[0]
        # global -> track frame: Q^T
        for j in range(3):
            ax[j] = Q[0, j] * gx + Q[1, j] * gy + Q[2, j] * gz
            vel[j] = Q[0, j] * vx + Q[1, j] * vy + Q[2, j] * vz
            om[j] = Q[0, j] * wx + Q[1, j] * wy + Q[2, j] * wz
        row = out[ci]
        candidate_forces(tables, cand, ci, pos, ax, vel, om, state, update, row, feature_load, group_load)
        fs = row[OUT_FS]
        fy = row[OUT_FY]
        fz = row[OUT_FZ]
        Fx = Q[0, 0] * fs + Q[0, 1] * fy + Q[0, 2] * fz
        Fy = Q[1, 0] * fs + Q[1, 1] * fy + Q[1, 2] * fz
        Fz = Q[2, 0] * fs + Q[2, 1] * fy + Q[2, 2] * fz
        ms = row[OUT_MS]
        my = row[OUT_MY]
        mz = row[OUT_MZ]
        row[OUT_FXG] = Fx
        row[OUT_FYG] = Fy
        row[OUT_FZG] = Fz
        # moment about the body origin: about the centre, plus (centre - origin) x F
        row[OUT_MXG] = Q[0, 0] * ms + Q[0, 1] * my + Q[0, 2] * mz + ry * Fz - rz * Fy
        row[OUT_MYG] = Q[1, 0] * ms + Q[1, 1] * my + Q[1, 2] * mz + rz * Fx - rx * Fz
        row[OUT_MZG] = Q[2, 0] * ms + Q[2, 1] * my + Q[2, 2] * mz + rx * Fy - ry * Fx


def evaluate_candidate(obstacles: ObstacleSet, candidates: CandidateSet, index: int, position, velocity=(0, 0, 0),
                       axis=None, omega=(0, 0, 0), state=None, update: bool = True) -> dict:
    """Evaluate one candidate at a track-frame state from Python (allocates; for tests and exploration).

    Parameters
    ----------
    obstacles : ObstacleSet
    candidates : CandidateSet
    index : int
        Candidate row.
    position : (3,) sequence
        Core centre in track coordinates (s, y, z) [m].
    velocity, omega : (3,) sequence
        Centre velocity [m/s] and angular velocity [rad/s], track frame.
    axis : (3,) sequence, optional
        Core axis, track frame (default: the candidate's body-frame axis).
    state : array, optional
        Contact slots (default: a fresh :func:`new_contact_state`).
    update : bool

    Returns
    -------
    dict
        ``OUT_NAMES`` entries, plus ``"feature_load"`` (n_features + 1, 6),
        ``"group_load"`` (n_groups + 1, 3) and ``"state"``.
    """
    n = len(candidates)
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < n:
        raise _p.ParameterError("index", index, f"an integer in [0, {n - 1}]")
    ax = np.array(candidates.candidates[index].axis if axis is None else axis, dtype=float)
    ax /= np.linalg.norm(ax)
    st = new_contact_state(n) if state is None else state
    out = np.zeros(N_OUT)
    fl = np.zeros((obstacles.n_features + 1, 6))
    gl = np.zeros((obstacles.n_groups + 1, 3))
    candidate_forces(obstacles.tables, candidates.table, int(index), np.asarray(position, dtype=float), ax,
                     np.asarray(velocity, dtype=float), np.asarray(omega, dtype=float), st, bool(update), out, fl, gl)
    res = {name: float(out[i]) for i, name in enumerate(OUT_NAMES)}
    res.update(feature_load=fl, group_load=gl, state=st)
    return res
