r"""Post-derailment contact inside the engine: candidate shapes on bodies against track-mounted obstacles.

::

        body j (wheelset, bogie frame, ...)       candidate: rounded point / torus / cylinder fixed on body j
           \  C = r_j + R_j p,  axis R_j a         (contact.obstacles.ContactCandidate, wheel_candidates)
            o----                                  features: sleepers, fasteners, rail heads, walls, ballast
      ___[sleeper]___ballast___[sleeper]___       (contact.obstacles.ObstacleSet, track_obstacles), body i = ground

Model
    The whole contact model is :func:`workbench.contact.obstacles.candidate_forces`
    (``docs/physics/obstacle_contact.md`` states the geometry, the
    Lankarani-Nikravesh / Flores / linear laws, Coulomb friction and the
    ballast bed with their sources); this element only wires it into the
    engine. One element row per
    candidate (body i = the ground, body j = the candidate's body); the row's
    candidate is row r of ``SystemArrays.ob_cand`` (a
    :attr:`~workbench.contact.obstacles.CandidateSet.table` whose ``C_BODY``
    column holds the engine's body slot), the features are
    ``SystemArrays.ob_tables`` (:attr:`~workbench.contact.obstacles.ObstacleSet.tables`;
    one obstacle set per System).
Kinematics (as :func:`~workbench.contact.obstacles.obstacle_forces`)
    Core centre ``C = r_j + R_j p`` and axis ``R_j a`` (global), velocity of
    the centre ``v_j + omega_j x (C - r_j)``; projected onto the alignment
    (:func:`~workbench.contact.obstacles.global_to_track`, search started at
    body j's own projected arc length, so body j is projected at every
    evaluation) and resolved in the track frame Q at the foot point.
Height broad phase
    Before projecting, the candidate's lowest point is located in body j's
    own track frame (``TT``, origin ``K_TC``; exact on straight track, off
    by ~``y^2 / 2R`` on a curve, 3 mm for 1 m at R 150 m): if it lies above
    ``OB_ZCLEAR`` (the highest feature top of the set plus a margin of
    ``CLEAR_MARGIN`` = 0.05 m, set by the builder) nothing can touch it, the
    forces are zero and the outputs ``s_m``, ``y_m``, ``z_m``,
    ``lowest_point_z_m`` are those of that frame; its slots are freed. A
    wheel running on its rail (lowest point at ToR, fastenings 0.12 m
    lower) costs a few tens of multiplications.
Forces (Newton's third law exactly)
    ``candidate_forces`` returns the force on the candidate and its moment
    about C in the track frame; turned to global (``F = Q f``, ``M = Q m``),
    the force is applied to body j at C together with the moment M, and
    exactly ``-F`` at C and ``-M`` to body i (the ground slot: the reaction
    of the track, which the ground takes).
Impact-velocity slots
    The hysteresis laws need the approach speed v0 at first touch. The slots
    (``Work.ob_slots``, one set per candidate, :func:`~workbench.contact.obstacles.new_contact_state`)
    are read only in every right-hand-side evaluation (intermediate
    Runge-Kutta stages and rejected steps included: a pair not yet stored
    uses its current approach rate as a provisional v0) and written only by
    :func:`update_slots`, which the integrators call once per accepted step
    at the accepted state (and at t = 0). Since the provisional v0 of a new
    pair equals the value the update then stores, the update does not change
    the forces at that state, so the derivative of the accepted state
    (first-same-as-last) stays valid. Every run starts with empty slots
    (a run continued from a previous final state re-takes the v0 of a
    contact in progress as its current approach rate).
Energy
    Elastic: the candidate's ``elastic_energy_J`` (``K delta^(n+1)/(n+1)``
    per feature contact, ``C_b f int V dp`` for the ballast). Dissipated
    power: ``dissipated_power_W`` of the candidate, i.e. the hysteresis
    ``(F_n - K delta^n) d(delta)/dt`` (>= 0, also when the law clips at zero),
    the friction power ``-F_t . v_t`` (>= 0), and for the ballast
    ``(F_z - f_e) dp/dt - F_h . v_h`` with ``v_h`` the horizontal material
    velocity of the body at the lowest point. The sum elastic + dissipated is
    exactly the work the forces take from the bodies: the penetration rate
    is the time derivative of the computed gap and the normal force is the
    generalized force of that gap (``docs/physics/obstacle_contact.md``,
    "Conservative box contact"), so rolled, yawed and spinning wheels neither
    gain nor lose energy in the feature contacts (a wheelset rolled 0.1 rad at
    8 m/s over sleepers: +0.036 J against 3.3 kJ dissipated). Friction acts against the
    material slip at the same point (power <= 0), and the ballast's
    ploughing and drag carry no moment about the wheel axis, so their power
    is <= 0 too. The ballast law is still not conservative where the
    footprint fraction f off the sleepers or the surface height changes (a
    footprint running onto or off a sleeper in the cribs, a wheel on the
    shoulder slope, or crossing a sleeper end): ``energy_balance_J`` drifts
    by that amount, reported, not hidden (tests/contact/test_obstacle_energy.py
    and tests/solve/test_obstacle_element.py measure it).

Outputs (per candidate, channel ``<element>_<output>``)
    ``force_s_N``, ``force_y_N``, ``force_z_N``: force ON the body, track
    frame at the candidate's foot point (s forward, y left in the track
    plane, z normal to it, up); ``force_x_global_N`` .. ``force_z_global_N``;
    ``normal_force_sum_N`` of the feature contacts; ``max_penetration_m``;
    ``n_active`` contacts (ballast included); ``ballast_sinkage_m`` and
    ``ballast_force_z_N``; the core centre ``s_m``, ``y_m``, ``z_m`` (track
    coordinates) and the height of its lowest point ``lowest_point_z_m``
    (z = 0: top-of-rail plane); ``elastic_energy_J``, ``dissipated_power_W``;
    ``slot_overflow`` (contacts that found no free slot, should stay 0).

Cost: an empty table is one loop test; per candidate one track projection
and the broad phase over the s-sorted features (benchmarks/bench_obstacle_engine.py).

References
----------
Santelia, Bruni, Corradi et al. (ETR500 paper, ref. 17): candidate contact points fixed a priori on the
bodies against track-mounted obstacles. Lankarani & Nikravesh (1990), Flores et al. (2011): see
:mod:`workbench.contact.obstacles`.
"""

from __future__ import annotations

import math

import numpy as np

from ... import params as _p
from ...contact import obstacles as _ob
from ...contact.obstacles import (C_AX, C_AY, C_AZ, C_H, C_PX, C_PY, C_PZ, C_R, C_RHO, OUT_BFZ, OUT_DISS,
                                  OUT_ENERGY, OUT_FS, OUT_FXG, OUT_FY, OUT_FYG, OUT_FZ, OUT_FZG, OUT_LOWEST_Z,
                                  OUT_MAX_PEN, OUT_MS, OUT_MXG, OUT_MY, OUT_MYG, OUT_MZ, OUT_MZG, OUT_N_ACTIVE,
                                  OUT_NORMAL_SUM, OUT_OVERFLOW, OUT_S, OUT_SINKAGE, OUT_Y, OUT_Z, SLOT_EVENT,
                                  SLOT_FEATURE, SLOT_FORCE, SLOT_V0, candidate_forces, global_to_track)
from ...track.alignment import N_STATE as _N_TRACK_STATE
from .. import checks
from .._jit import hot, inline
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import add_force, add_moment
from ..layout import ACTIVE, BODY_I, BODY_J, K_OMG, K_POS, K_TC, K_TS, K_VEL, OUT

INTS = int_columns()
FLOATS = float_columns(z_clear=1)   # track height [m] above which a candidate's lowest point touches nothing
OB_ZCLEAR = FLOATS["z_clear"]
OUTPUTS = ("force_s_N", "force_y_N", "force_z_N", "force_x_global_N", "force_y_global_N", "force_z_global_N",
           "normal_force_sum_N", "max_penetration_m", "n_active", "ballast_sinkage_m", "ballast_force_z_N",
           "s_m", "y_m", "z_m", "lowest_point_z_m", "elastic_energy_J", "dissipated_power_W", "slot_overflow")
N_OUTPUTS = len(OUTPUTS)
#: margin [m] above the highest feature top beyond which a candidate is not projected (module docstring)
CLEAR_MARGIN = 0.05
_EMPTY = []   # ObstacleSet(()) for Systems without obstacle contact, built once on first use


def _system_arrays(store, rows, slot) -> dict:
    """The obstacle set's tables and the candidate table (C_BODY = body slot) in row order; an empty set if none."""
    obstacles = store.get("obstacles")
    if obstacles is None:
        if not _EMPTY:
            _EMPTY.append(_ob.ObstacleSet(()))
        obstacles = _EMPTY[0]
    candidates = store.get("candidates", {})
    cand = np.zeros((len(rows), _ob.N_CCOL))
    for k, (_ints, _floats, el) in enumerate(rows):
        cand[k] = candidates[el.name].row()
        cand[k, _ob.C_BODY] = slot[el.body_j]
    return {"ob_tables": obstacles.tables, "ob_cand": np.ascontiguousarray(cand)}


def _work_arrays(S) -> dict:
    """Impact-velocity slots (empty: feature -1, event -1, as contact.obstacles.new_contact_state) and scratch."""
    n = S.ob_cand.shape[0]
    slots = np.zeros((n, _ob.MAX_ACTIVE, _ob.N_SLOT))
    slots[:, :, SLOT_FEATURE] = -1.0
    slots[:, :, SLOT_EVENT] = -1.0
    return dict(ob_slots=slots, ob_out=np.zeros((n, _ob.N_OUT)), ob_st=np.zeros(_N_TRACK_STATE), ob_Q=np.eye(3),
                ob_vec=np.zeros((4, 3)), ob_fl=np.zeros((0, 6)), ob_gl=np.zeros((0, 3)))


TYPE = ElementType(
    "obstacle", "ob", __name__, INTS, FLOATS, OUTPUTS,
    evaluate_args=("S.track", "S.ob_tables", "S.ob_cand", "W.ob_slots", "W.ob_out", "W.ob_st", "W.ob_Q", "W.ob_vec",
                   "W.ob_fl", "W.ob_gl"),
    system_arrays=(("ob_tables", "tuple", "ObstacleSet.tables of the System's one set (an empty set if none)"),
                   ("ob_cand", "np.ndarray", "(n_obstacle_rows, N_CCOL) CandidateSet.table, C_BODY = body slot")),
    work_arrays=(("ob_slots", "np.ndarray", "(n_cand, MAX_ACTIVE, N_SLOT) impact-velocity slots (accepted steps)"),
                 ("ob_out", "np.ndarray", "(n_cand, N_OUT) candidate_forces output rows of the last evaluation"),
                 ("ob_st", "np.ndarray", "(N_STATE,) alignment state at a candidate's foot point"),
                 ("ob_Q", "np.ndarray", "(3, 3) track frame there (track -> global)"),
                 ("ob_vec", "np.ndarray", "(4, 3) candidate centre (s, y, z), axis, velocity, omega (track frame)"),
                 ("ob_fl", "np.ndarray", "(0, 6) feature loads (not accumulated by the engine)"),
                 ("ob_gl", "np.ndarray", "(0, 3) group loads (not accumulated by the engine)")),
    make_system_arrays=_system_arrays, make_work_arrays=_work_arrays, shared_work=("ob_slots",),
    accepted_step="update_slots",
    projects_body_j=True)   # the projection of body j starts the candidates' search


@hot
def _free_slots(slots, e):
    for k in range(slots.shape[1]):
        slots[e, k, SLOT_FEATURE] = -1.0
        slots[e, k, SLOT_V0] = 0.0
        slots[e, k, SLOT_EVENT] = -1.0
        slots[e, k, SLOT_FORCE] = 0.0


@hot
def _forces(it, ft, kin, R, TT, eout, align, tables, cand, slots, res, st, Q, vec, fl, gl, update):
    """Obstacle forces of every candidate; returns (elastic energy [J], dissipated power [W], 0).

    ``align``: the alignment tables; ``tables``, ``cand``: obstacle set and candidate table; ``slots``: the
    impact-velocity slots (written only with ``update``); ``res`` (n, N_OUT) the candidates' output rows;
    ``st``, ``Q``, ``vec``, ``fl``, ``gl``: scratch (see :class:`..layout.Work`).
    """
    energy = 0.0
    diss = 0.0
    pos = vec[0]
    ax = vec[1]
    vel = vec[2]
    om = vec[3]
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            for k in range(N_OUTPUTS):
                eout[o + k] = 0.0
            if update:
                _free_slots(slots, e)   # a switched-off candidate remembers no impact
            continue
        bi = it[e, BODY_I]
        bj = it[e, BODY_J]
        px = cand[e, C_PX]
        py = cand[e, C_PY]
        pz = cand[e, C_PZ]
        # centre offset and axis, global
        rx = R[bj, 0, 0] * px + R[bj, 0, 1] * py + R[bj, 0, 2] * pz
        ry = R[bj, 1, 0] * px + R[bj, 1, 1] * py + R[bj, 1, 2] * pz
        rz = R[bj, 2, 0] * px + R[bj, 2, 1] * py + R[bj, 2, 2] * pz
        gx = R[bj, 0, 0] * cand[e, C_AX] + R[bj, 0, 1] * cand[e, C_AY] + R[bj, 0, 2] * cand[e, C_AZ]
        gy = R[bj, 1, 0] * cand[e, C_AX] + R[bj, 1, 1] * cand[e, C_AY] + R[bj, 1, 2] * cand[e, C_AZ]
        gz = R[bj, 2, 0] * cand[e, C_AX] + R[bj, 2, 1] * cand[e, C_AY] + R[bj, 2, 2] * cand[e, C_AZ]
        wx = kin[bj, K_OMG]
        wy = kin[bj, K_OMG + 1]
        wz = kin[bj, K_OMG + 2]
        vx = kin[bj, K_VEL] + wy * rz - wz * ry
        vy = kin[bj, K_VEL + 1] + wz * rx - wx * rz
        vz = kin[bj, K_VEL + 2] + wx * ry - wy * rx
        cx = kin[bj, K_POS] + rx
        cy = kin[bj, K_POS + 1] + ry
        cz = kin[bj, K_POS + 2] + rz
        # height broad phase in body j's own track frame (no projection): clear of every feature top
        dx = cx - kin[bj, K_TC]
        dyy = cy - kin[bj, K_TC + 1]
        dz = cz - kin[bj, K_TC + 2]
        hz = TT[bj, 0, 2] * dx + TT[bj, 1, 2] * dyy + TT[bj, 2, 2] * dz
        az = TT[bj, 0, 2] * gx + TT[bj, 1, 2] * gy + TT[bj, 2, 2] * gz
        reach = cand[e, C_R] * math.sqrt(max(0.0, 1.0 - az * az)) + cand[e, C_H] * abs(az) + cand[e, C_RHO]
        if hz - reach > ft[e, OB_ZCLEAR]:
            for k in range(N_OUTPUTS):
                eout[o + k] = 0.0
            eout[o + 11] = kin[bj, K_TS] + TT[bj, 0, 0] * dx + TT[bj, 1, 0] * dyy + TT[bj, 2, 0] * dz
            eout[o + 12] = TT[bj, 0, 1] * dx + TT[bj, 1, 1] * dyy + TT[bj, 2, 1] * dz
            eout[o + 13] = hz
            eout[o + 14] = hz - reach
            if update:
                _free_slots(slots, e)
            continue
        global_to_track(align, cx, cy, cz, kin[bj, K_TS], st, Q, pos)
        for j in range(3):
            ax[j] = Q[0, j] * gx + Q[1, j] * gy + Q[2, j] * gz
            vel[j] = Q[0, j] * vx + Q[1, j] * vy + Q[2, j] * vz
            om[j] = Q[0, j] * wx + Q[1, j] * wy + Q[2, j] * wz
        row = res[e]
        candidate_forces(tables, cand, e, pos, ax, vel, om, slots, update, row, fl, gl)
        fs = row[OUT_FS]
        fy = row[OUT_FY]
        fz = row[OUT_FZ]
        ms = row[OUT_MS]
        my = row[OUT_MY]
        mz = row[OUT_MZ]
        Fx = Q[0, 0] * fs + Q[0, 1] * fy + Q[0, 2] * fz
        Fy = Q[1, 0] * fs + Q[1, 1] * fy + Q[1, 2] * fz
        Fz = Q[2, 0] * fs + Q[2, 1] * fy + Q[2, 2] * fz
        Mx = Q[0, 0] * ms + Q[0, 1] * my + Q[0, 2] * mz
        My = Q[1, 0] * ms + Q[1, 1] * my + Q[1, 2] * mz
        Mz = Q[2, 0] * ms + Q[2, 1] * my + Q[2, 2] * mz
        # the obstacle_forces fields: global force, moment about the body origin
        row[OUT_FXG] = Fx
        row[OUT_FYG] = Fy
        row[OUT_FZG] = Fz
        row[OUT_MXG] = Mx + ry * Fz - rz * Fy
        row[OUT_MYG] = My + rz * Fx - rx * Fz
        row[OUT_MZG] = Mz + rx * Fy - ry * Fx
        if Fx != 0.0 or Fy != 0.0 or Fz != 0.0 or Mx != 0.0 or My != 0.0 or Mz != 0.0:
            add_force(kin, bj, Fx, Fy, Fz, cx, cy, cz)
            add_moment(kin, bj, Mx, My, Mz)
            add_force(kin, bi, -Fx, -Fy, -Fz, cx, cy, cz)
            add_moment(kin, bi, -Mx, -My, -Mz)
        energy += row[OUT_ENERGY]
        diss += row[OUT_DISS]
        eout[o] = fs
        eout[o + 1] = fy
        eout[o + 2] = fz
        eout[o + 3] = Fx
        eout[o + 4] = Fy
        eout[o + 5] = Fz
        eout[o + 6] = row[OUT_NORMAL_SUM]
        eout[o + 7] = row[OUT_MAX_PEN]
        eout[o + 8] = row[OUT_N_ACTIVE]
        eout[o + 9] = row[OUT_SINKAGE]
        eout[o + 10] = row[OUT_BFZ]
        eout[o + 11] = row[OUT_S]
        eout[o + 12] = row[OUT_Y]
        eout[o + 13] = row[OUT_Z]
        eout[o + 14] = row[OUT_LOWEST_Z]
        eout[o + 15] = row[OUT_ENERGY]
        eout[o + 16] = row[OUT_DISS]
        eout[o + 17] = row[OUT_OVERFLOW]
    return energy, diss, 0.0


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, align, tables, cand, slots, res, st, Q, vec,
             fl, gl):
    """Obstacle forces of every candidate; returns (elastic energy [J], dissipated power [W], 0).

    ``align``: the alignment tables; ``tables``, ``cand``: obstacle set and candidate table; ``slots``: the
    impact-velocity slots (read only here); ``res`` (n, N_OUT) the candidates' output rows; ``st``, ``Q``,
    ``vec``, ``fl``, ``gl``: scratch (see the type's work arrays).
    """
    return _forces(it, ft, kin, R, TT, eout, align, tables, cand, slots, res, st, Q, vec, fl, gl, False)


@inline
def update_slots(S, W):
    """Store impact velocities and free separated pairs at an accepted state (the last evaluation's ``kin``).

    Called by the integrators once per accepted step, before sampling; a System without obstacle
    candidates returns at the first test.
    """
    if S.ob_i.shape[0] == 0:
        return
    _forces(S.ob_i, S.ob_f, W.kin, W.R, W.TT, W.eout, S.track, S.ob_tables, S.ob_cand, W.ob_slots, W.ob_out,
            W.ob_st, W.ob_Q, W.ob_vec, W.ob_fl, W.ob_gl, True)


def add(builder, name, obstacles, candidates, *, bodies=None) -> tuple:
    """Add candidate contact shapes on bodies against track-mounted obstacles.

    One element per candidate, named ``<name>_<candidate name>`` (``<name>_<k>`` for an unnamed
    one), body i the ground; channels ``<element>_force_s_N`` ... (the type's ``OUTPUTS``).

    Parameters
    ----------
    name : str
        Prefix of the element names.
    obstacles : workbench.contact.obstacles.ObstacleSet
        Sleepers, fasteners, rails, walls, ballast (:func:`workbench.contact.obstacles.track_obstacles`).
        One obstacle set per System: every call must pass the same object.
    candidates : sequence of (body, ContactCandidate), or a CandidateSet
        Each candidate with the body that carries it (a body name); for a
        :class:`~workbench.contact.obstacles.CandidateSet` the bodies are
        ``bodies`` (one name, or one per candidate) or, without it, each
        candidate's ``body`` index taken as a builder body index. Points
        and axes are in the body frame [m].
    bodies : str or sequence of str, optional
        Bodies of a CandidateSet's candidates.

    Returns
    -------
    tuple of str
        The element names, in candidate order.
    """
    if not isinstance(name, str) or not name:
        raise _p.ParameterError("name", name, "a non-empty string")
    if not isinstance(obstacles, _ob.ObstacleSet):
        raise _p.ParameterError(f"{name}.obstacles", type(obstacles).__name__,
                                "a workbench.contact.obstacles.ObstacleSet (track_obstacles)")
    store = builder.type_store(TYPE)
    if store.get("obstacles") is not None and obstacles is not store["obstacles"]:
        raise _p.ParameterError(f"{name}.obstacles", obstacles.description or "another ObstacleSet",
                                "the ObstacleSet already used by this System (one obstacle set per System; "
                                "merge features with ObstacleSet.with_features)")
    if isinstance(candidates, _ob.CandidateSet):
        cands = candidates.candidates
        if bodies is None:
            refs = [c.body for c in cands]
        elif isinstance(bodies, str):
            refs = [bodies] * len(cands)
        else:
            refs = list(bodies)
            if len(refs) != len(cands):
                raise _p.ParameterError(f"{name}.bodies", bodies, f"one body per candidate ({len(cands)})")
        pairs = list(zip(refs, cands))
    elif bodies is not None:
        raise _p.ParameterError(f"{name}.bodies", bodies, "None unless candidates is a CandidateSet")
    else:
        try:
            pairs = [tuple(p) for p in candidates]
        except TypeError:
            raise _p.ParameterError(f"{name}.candidates", type(candidates).__name__,
                                    "a sequence of (body name, ContactCandidate) or a CandidateSet") from None
    if not pairs:
        raise _p.ParameterError(f"{name}.candidates", candidates, "at least one candidate")
    rows = []
    for k, pair in enumerate(pairs):
        if len(pair) != 2 or not isinstance(pair[1], _ob.ContactCandidate):
            raise _p.ParameterError(f"{name}.candidates[{k}]", pair, "a (body name, ContactCandidate) pair")
        ref, cand = pair
        el = f"{name}_{cand.name or k}"
        bj = builder.body_ref(f"{el}.body", ref)
        if bj == checks.GROUND:
            raise _p.ParameterError(f"{el}.body", ref, "a body (not the ground)")
        rows.append((el, bj, cand))
    names = [r[0] for r in rows]
    if len(set(names)) != len(names):
        raise _p.ParameterError(f"{name}.candidates", names, "candidates with unique names")
    # height broad phase: highest feature top (ballast surface included) plus the element's margin
    feats, bal = obstacles.tables[0], obstacles.tables[6]
    tops = list(feats[:, _ob.F_Z1]) + ([bal[_ob.B_ZS]] if bal[_ob.B_ON] != 0.0 else [])
    z_clear = (max(tops) + CLEAR_MARGIN) if tops else -math.inf
    out = []
    candidates = store.setdefault("candidates", {})   # element name -> ContactCandidate
    for el, bj, cand in rows:
        row = builder.new_row(TYPE, el, checks.GROUND, (0.0, 0.0, 0.0), bj, cand.point)
        row["z_clear"] = float(z_clear)
        candidates[el] = cand
        out.append(builder.append_row(row))
    store["obstacles"] = obstacles
    return tuple(out)


def obstacle_set(builder):
    """The builder's one :class:`~workbench.contact.obstacles.ObstacleSet` (None until obstacle contact is added)."""
    return builder.type_store(TYPE).get("obstacles")
