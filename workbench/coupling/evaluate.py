"""Python-level evaluation of the inter-vehicle elements: curve lookups, then the generated kernels.

Each function takes a parameter record and the global kinematics of the two
attachment points (positions p1, p2 [m], velocities v1, v2 [m/s]) and of the
two bodies (angular velocities w1, w2 [rad/s], rotation matrices R1, R2
body -> global), and returns a :class:`Wrench`: the force F1 on car 1 at p1,
the couple M1 on car 1 about p1 and the couple M2 on car 2 about p2, car 2
getting -F1 at p2. That is everything a caller needs to load both bodies
exactly (Newton's third law: ``M1 + M2 + (p1 - p2) x F1 = 0``).

The call sequence here is the one an engine's compiled element loop repeats:
deflection kernel -> tabulated laws (:mod:`.characteristic`,
``workbench.ltd.curves``) -> force kernel. These helpers allocate and are
meant for set-up, checks, notebooks and tests, not for the hot loop.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import kernels
from ..kernels.regularisation import EPS_LENGTH
from .characteristic import characteristic_value
from .records import (Articulation, ArticulationJoint, BufferPair, CentreCoupler, Drawbar, InterCarbodyDamper,
                      OverturningCoupler, ScrewCoupler, ScrewCouplingSet)


@dataclass(frozen=True)
class Wrench:
    """Loads of a two-body element: F1 on car 1 at p1, couples M1 (car 1, about p1) and M2 (car 2, about p2).

    Attributes
    ----------
    p1, p2 : ndarray
        Application points [m] (global).
    F1 : ndarray
        Force on car 1 [N] (global); car 2 gets -F1 at p2.
    M1, M2 : ndarray
        Couples [N m] (global).
    info : dict
        Element outputs (forces, deflections, flags, state rates), units in the keys.
    """

    p1: np.ndarray
    p2: np.ndarray
    F1: np.ndarray
    M1: np.ndarray
    M2: np.ndarray
    info: dict = field(default_factory=dict)

    def body_loads(self, c1, c2):
        """((F, M) on car 1 about c1, (F, M) on car 2 about c2): force [N] and moment [N m], global."""
        c1, c2 = np.asarray(c1, float), np.asarray(c2, float)
        return ((self.F1, self.M1 + np.cross(self.p1 - c1, self.F1)),
                (-self.F1, self.M2 + np.cross(self.p2 - c2, -self.F1)))

    def residual(self, o=(0.0, 0.0, 0.0)):
        """(sum of forces, sum of moments about o) over both bodies: zero by Newton's third law."""
        (fa, ma), (fb, mb) = self.body_loads(o, o)
        return fa + fb, ma + mb


def attach(r, R, v, w, local):
    """Global position [m] and velocity [m/s] of the body-frame point ``local`` of a body at (r, R, v, w)."""
    R = np.asarray(R, float)
    arm = R @ np.asarray(local, float)
    return np.asarray(r, float) + arm, np.asarray(v, float) + np.cross(np.asarray(w, float), arm)


def _kin(p1, p2, v1, v2, w1, w2, R1, R2):
    parts = [np.asarray(a, float).ravel() for a in (p1, p2, v1, v2, w1, w2, R1, R2)]
    return tuple(float(x) for x in np.concatenate(parts))


def _pos(p1, p2, R1, R2):
    parts = [np.asarray(a, float).ravel() for a in (p1, p2, R1, R2)]
    return tuple(float(x) for x in np.concatenate(parts))


def _zero3():
    return np.zeros(3)


def screw_coupler(coupler: ScrewCoupler, screw_length: float, p1, p2, v1, v2) -> Wrench:
    """Screw-coupler loads at the hooks p1 (car 1) and p2 (car 2).

    ``info``: ``coupler_force_N`` (>= 0, tension), ``elongation_m`` (from the
    unstretched length), ``elongation_rate_m_s``, ``exceeded`` (bool: above the
    limit load) and ``margin_N`` (limit - force, the event function).

    References
    ----------
    derivations/screw_coupler.py (rebuilt after Cheli et al. / Santelia et al. 2025).
    """
    pv = tuple(float(x) for x in np.concatenate([np.ravel(a) for a in (p1, p2, v1, v2)]))
    e, _ = kernels.get("screw_coupler_elongation").function(*pv, screw_length, EPS_LENGTH)
    f_h = characteristic_value(*coupler.characteristic.arrays(), e) if e > 0.0 else 0.0
    F1 = np.zeros(3)
    F, e, edot, exceeded, margin = kernels.get("screw_coupler_force").function(
        *pv, f_h, screw_length, coupler.damping, coupler.limit_load, EPS_LENGTH, F1)
    return Wrench(np.asarray(p1, float), np.asarray(p2, float), F1, _zero3(), _zero3(),
                  {"coupler_force_N": F, "elongation_m": e, "elongation_rate_m_s": edot,
                   "exceeded": bool(exceeded), "margin_N": margin})


def buffer_pair(pair: BufferPair, p1, p2, v1, v2, w1, w2, R1, R2, x2: float) -> Wrench:
    """Buffer-pair loads at the buffer mounting points p1 (car 1) and p2 (car 2), and dx2/dt.

    ``info``: ``buffer_force_N`` (normal force N >= 0), ``friction_force_N``,
    ``overlap_m`` (delta), ``x1_m``, ``x2_m``, ``x2_rate_m_s`` (the state
    derivative), ``contact`` (bool), ``contact_point_m`` (Q, global) and
    ``head_offset_m`` (u, w on the flat head).

    References
    ----------
    derivations/buffer_pair.py (rebuilt after Cheli & Melzi / Santelia et al. 2025).
    """
    kin = _kin(p1, p2, v1, v2, w1, w2, R1, R2)
    overlap_name, force_name = pair.kernel_names
    overlap = kernels.get(overlap_name)
    delta, ddelta, u, w = overlap.function(*kin, *overlap.parameter_values(pair))
    x1 = delta - x2
    f1 = characteristic_value(*pair.ahead.characteristic.arrays(), x1)
    f2 = characteristic_value(*pair.behind.characteristic.arrays(), x2)
    F1, M1, M2, Q = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    force = kernels.get(force_name)
    x2dot, N, T, delta, contact = force.function(
        *kin, x2, f1, f2, pair.ahead.damping, pair.behind.damping, *force.parameter_values(pair), F1, M1, M2, Q)
    return Wrench(np.asarray(p1, float), np.asarray(p2, float), F1, M1, M2,
                  {"buffer_force_N": N, "friction_force_N": T, "overlap_m": delta, "overlap_rate_m_s": ddelta,
                   "x1_m": x1, "x2_m": x2, "x2_rate_m_s": x2dot, "contact": bool(contact),
                   "contact_point_m": Q, "head_offset_m": (u, w)})


def centre_coupler(c: CentreCoupler, p1, p2, v1, v2, w1, w2, R1, R2) -> Wrench:
    """Semi-permanent centre coupler loads at the pivots p1 (car 1) and p2 (car 2).

    The axial force is the draft-gear law of both draw gears in series
    (``coupler_pair_force`` with zero slack); the restraints and lateral
    dampers act on the bar's offsets at the buffer beams. ``info``:
    ``coupler_force_N`` (> 0 tension), ``deflections`` (d_ax, u_y1, u_z1, u_y2,
    u_z2) [m], their rates, and the generalized forces [N].

    References
    ----------
    derivations/centre_coupler.py; Brabie & Andersson (2009), sec. 3.4.1, Fig. 17.
    """
    kin = _kin(p1, p2, v1, v2, w1, w2, R1, R2)
    q, qd = np.zeros(5), np.zeros(5)
    deflections = kernels.get("centre_coupler_deflections")
    deflections.function(*kin, *deflections.parameter_values(c, eps=EPS_LENGTH), q, qd)
    gear = c.draw_gear
    s = min(abs(q[0]), gear.travel)
    pair_force = kernels.get("coupler_pair_force")
    S = pair_force.function(q[0], qd[0], float(gear.loading(s)), float(gear.unloading(s)),
                            *pair_force.parameter_values(gear, g=0.0))
    Q = np.array([S,
                  c.lateral(q[1]) + c.lateral_damping * qd[1], c.vertical(q[2]),
                  c.lateral(q[3]) + c.lateral_damping * qd[3], c.vertical(q[4])])
    F1, M1, M2 = np.zeros(3), np.zeros(3), np.zeros(3)
    force = kernels.get("centre_coupler_force")
    force.function(*_pos(p1, p2, R1, R2), *Q, *force.parameter_values(c, eps=EPS_LENGTH), F1, M1, M2)
    return Wrench(np.asarray(p1, float), np.asarray(p2, float), F1, M1, M2,
                  {"coupler_force_N": S, "deflections": q, "deflection_rates": qd, "generalized_forces": Q})


def overturning_coupler(c: OverturningCoupler, p1, p2, v1, v2, w1, w2, R1, R2) -> Wrench:
    """The overturning paper's coupler loads at the coupling points p1, p2 (coincident when coupled).

    ``info``: ``deflections`` (d_x, d_y, d_z [m] in car 1's axes, roll, pitch,
    yaw of car 2 relative to car 1 [rad]), ``elastic_energy_J`` and
    ``coupler_force_N`` (longitudinal, > 0 tension: the force on car 1 along -x1).

    References
    ----------
    derivations/centre_coupler.py; Sun (2018), Front. Mech. Eng. 4:8, sec. 2.
    """
    kin = _kin(p1, p2, v1, v2, w1, w2, R1, R2)
    F1, M1, M2, d = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(6)
    force = kernels.get("overturning_coupler_force")
    V = force.function(*kin, *force.parameter_values(c), F1, M1, M2, d)
    R1 = np.asarray(R1, float)
    return Wrench(np.asarray(p1, float), np.asarray(p2, float), F1, M1, M2,
                  {"deflections": d, "elastic_energy_J": V, "coupler_force_N": -float(R1[:, 0] @ F1)})


def drawbar(b: Drawbar, p1, p2, v1, v2, w1, w2, R1, R2) -> Wrench:
    """RFC drawbar / interlock coupler loads at the tail centres p1 (car 1) and p2 (car 2).

    The axial force is ``coupler_pair_force`` (draft gears in series behind
    the slack g); the yoke stops are eq. (7). ``info``: ``coupler_force_N``
    (> 0 tension), ``deflections`` (d_ax [m], yaw / pitch at each end [rad]),
    their rates and ``stop_moments_N_m`` (T_y1, T_p1, T_y2, T_p2).

    References
    ----------
    derivations/drawbar.py, derivations/draft_gear.py; freight paper eqs. (5), (7).
    """
    kin = _kin(p1, p2, v1, v2, w1, w2, R1, R2)
    q, qd = np.zeros(5), np.zeros(5)
    deflections = kernels.get("drawbar_deflections")
    deflections.function(*kin, *deflections.parameter_values(b, eps=EPS_LENGTH), q, qd)
    gear = b.draft_gears
    gap = kernels.get("coupler_gap_deflection")
    dx, _ = gap.function(q[0], qd[0], *gap.parameter_values(b))
    s = min(abs(dx), gear.travel)
    pair_force = kernels.get("coupler_pair_force")
    S = pair_force.function(q[0], qd[0], float(gear.loading(s)), float(gear.unloading(s)),
                            *pair_force.parameter_values(b, gear))
    F1, M1, M2 = np.zeros(3), np.zeros(3), np.zeros(3)
    force = kernels.get("drawbar_force")
    stops = force.function(*_pos(p1, p2, R1, R2), S, *force.parameter_values(b, eps=EPS_LENGTH), F1, M1, M2)
    return Wrench(np.asarray(p1, float), np.asarray(p2, float), F1, M1, M2,
                  {"coupler_force_N": S, "deflections": q, "deflection_rates": qd, "stop_moments_N_m": stops})


def articulation_joint(j: ArticulationJoint, p1, p2, v1, v2, w1, R1) -> Wrench:
    """Ball-and-socket joint loads at the ball p1 (car 1) and socket p2 (car 2).

    ``info``: ``deflection_m`` (car 1 axes), ``elastic_energy_J``.

    References
    ----------
    derivations/articulation.py; Brabie & Andersson (2009), sec. 3.5.1.
    """
    args = tuple(float(x) for x in np.concatenate([np.ravel(a) for a in (p1, p2, v1, v2, w1, R1)]))
    F1, M1, M2, d = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    force = kernels.get("articulation_joint_force")
    V = force.function(*args, *force.parameter_values(j), F1, M1, M2, d)
    return Wrench(np.asarray(p1, float), np.asarray(p2, float), F1, M1, M2,
                  {"deflection_m": d, "elastic_energy_J": V})


def intercarbody_damper(d: InterCarbodyDamper, p1, p2, v1, v2) -> Wrench:
    """Inter-carbody damper loads at its attachment points p1 (car 1), p2 (car 2); collinear, no couples.

    ``info``: ``damper_force_N`` (> 0 in extension), ``length_m``, ``extension_rate_m_s``.
    """
    args = tuple(float(x) for x in np.concatenate([np.ravel(a) for a in (p1, p2, v1, v2)]))
    F1 = np.zeros(3)
    force = kernels.get("articulation_damper_force")
    F, L, Ld = force.function(*args, *force.parameter_values(d, eps=EPS_LENGTH), F1)
    return Wrench(np.asarray(p1, float), np.asarray(p2, float), F1, _zero3(), _zero3(),
                  {"damper_force_N": F, "length_m": L, "extension_rate_m_s": Ld})


@dataclass(frozen=True)
class GapLoads:
    """All loads of a screw-coupled gap: the coupler and the two buffer pairs."""

    coupler: Wrench
    left: Wrench
    right: Wrench

    def total(self, c1, c2):
        """((F, M) on car 1 about c1, (F, M) on car 2 about c2) summed over the three elements."""
        out = [[np.zeros(3), np.zeros(3)], [np.zeros(3), np.zeros(3)]]
        for w in (self.coupler, self.left, self.right):
            for k, (f, m) in enumerate(w.body_loads(c1, c2)):
                out[k][0] = out[k][0] + f
                out[k][1] = out[k][1] + m
        return tuple(tuple(x) for x in out)


def screw_coupling_gap(cs: ScrewCouplingSet, semi_lengths, cg_heights, body1, body2, x2_left: float,
                       x2_right: float) -> GapLoads:
    """Loads of the coupler and both buffer pairs of a gap, from the two bodies' states.

    Parameters
    ----------
    cs : ScrewCouplingSet
    semi_lengths, cg_heights : (float, float)
        Half length over buffers [m] and carbody CoM height above rail [m] of car 1 and car 2.
    body1, body2 : tuple
        ``(r, R, v, w)`` of each carbody: CoM [m], rotation body -> global, CoM velocity [m/s] and
        angular velocity [rad/s], global.
    x2_left, x2_right : float
        States of the two buffer pairs (deformation of car 2's buffer) [m].
    """
    pts = cs.points(semi_lengths[0], semi_lengths[1], cg_heights[0], cg_heights[1])
    (r1, R1, v1, w1), (r2, R2, v2, w2) = body1, body2
    h1, hv1 = attach(r1, R1, v1, w1, pts.hook1)
    h2, hv2 = attach(r2, R2, v2, w2, pts.hook2)
    coupler = screw_coupler(cs.coupler, cs.screw_length, h1, h2, hv1, hv2)
    pairs = []
    for side, l1, l2, x2 in (("left", pts.buffer1_left, pts.buffer2_left, x2_left),
                             ("right", pts.buffer1_right, pts.buffer2_right, x2_right)):
        a1, av1 = attach(r1, R1, v1, w1, l1)
        a2, av2 = attach(r2, R2, v2, w2, l2)
        pairs.append(buffer_pair(cs.pair(side), a1, a2, av1, av2, w1, w2, R1, R2, x2))
    return GapLoads(coupler, pairs[0], pairs[1])


def articulation(a: Articulation, semi_lengths, cg_heights, body1, body2):
    """Loads of the joint, the four corner dampers and the anti-roll damper: a list of :class:`Wrench`.

    ``semi_lengths``, ``cg_heights``: of car 1 and car 2 (end walls at x = -semi_length_1 and
    +semi_length_2) [m]; ``body1``, ``body2``: ``(r, R, v, w)`` as in :func:`screw_coupling_gap`.
    """
    pts = a.body_points(semi_lengths[0], semi_lengths[1], cg_heights[0], cg_heights[1])
    (r1, R1, v1, w1), (r2, R2, v2, w2) = body1, body2
    p1, pv1 = attach(r1, R1, v1, w1, pts["joint"][0])
    p2, pv2 = attach(r2, R2, v2, w2, pts["joint"][1])
    out = [articulation_joint(a.joint, p1, p2, pv1, pv2, w1, R1)]
    for d, (l1, l2) in zip((*a.longitudinal, a.anti_roll), (*pts["longitudinal"], pts["anti_roll"])):
        q1, qv1 = attach(r1, R1, v1, w1, l1)
        q2, qv2 = attach(r2, R2, v2, w2, l2)
        out.append(intercarbody_damper(d, q1, q2, qv1, qv2))
    return out
