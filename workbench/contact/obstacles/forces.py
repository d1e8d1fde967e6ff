"""Compiled contact and ballast forces on one candidate in the track frame.

:func:`candidate_forces` is the contact model the engine calls
(``workbench.solve.elements.obstacle``): broad phase over the s-sorted features, the narrow phase of
each feature shape (:mod:`.narrow_phase`), the feature's normal law (:mod:`.laws`) applied as the
generalized force of the gap, Coulomb friction on the tangential material slip at the contact
point, and the ballast bed last. It reads and (with ``update``) writes the impact-velocity slots,
and accumulates the reactions per feature and per group. :func:`evaluate_candidate` calls it from
Python. The mechanics (conservative box contact, friction, the ballast's point of application and
what it does not conserve): ``docs/physics/obstacle_contact.md``.

References
----------
Santelia, Bruni, Corradi et al.: candidate contact points on bodies (ETR500 paper, ref. 17).
Lankarani & Nikravesh (1990); Flores et al. (2011); Brabie & Andersson (2009), sec. 3.3.2.
Katsuragi, H., Durian, D.J. (2007). Nature Physics 3, 420-423 (inertial drag in the ballast).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ... import params as _p
from ...track.structure import sleeper_window as _window  # [lo, hi) of sorted values within s +- half
from .candidates import CandidateSet
from .laws import coulomb_friction_force, elastic_energy, elastic_force, flores_force, normal_force
from .layout import (B_C, B_CD, B_E, B_HALF_LEN, B_MU, B_ON, B_RHO, B_RMIN, B_SHOULDER, B_SLOPE, B_VFRIC, B_VMIN,
                     B_WIDTH, B_ZS, C_BALLAST, C_H, C_R, C_RHO, F_GROUP, F_KIND, F_MU, F_S0, F_S1, F_VFRIC, F_Z1,
                     KIND_BOX, KIND_LINE, M_MAX_SHORT, M_N_FEATURES, M_N_GROUPS, N_OUT, OUT_BFS, OUT_BFY, OUT_BFZ,
                     OUT_DEEPEST, OUT_DISS, OUT_ENERGY, OUT_FS, OUT_FY, OUT_FZ, OUT_LOWEST_Z, OUT_MAX_PEN, OUT_MS,
                     OUT_MY, OUT_MZ, OUT_N_ACTIVE, OUT_NAMES, OUT_NORMAL_SUM, OUT_OVERFLOW, OUT_S, OUT_SINKAGE,
                     OUT_Y, OUT_Z, SLOT_EVENT, SLOT_FEATURE, SLOT_FORCE, SLOT_TOUCHED, SLOT_V0)
from .narrow_phase import box_gap, line_gap, lowest_point, plane_gap
from .obstacle_set import ObstacleSet, new_contact_state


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
        gap, ns, ny, nz, xs, xy, xz, a_s, a_y, a_z, g_s, g_y, g_z = box_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho)
    elif kind == KIND_LINE:
        gap, ns, ny, nz, xs, xy, xz, a_s, a_y, a_z, g_s, g_y, g_z = line_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho)
    else:
        gap, ns, ny, nz, xs, xy, xz, a_s, a_y, a_z, g_s, g_y, g_z = plane_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h,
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
    # of that line nearest the narrow-phase contact point, plus the pure moment along a
    # (docs/physics/obstacle_contact.md, "Conservative box contact")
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
    fl = normal_force(f, delta, ddelta, v0)   # the law's force; the applied normal force is fl |a|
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
    out[OUT_DISS] += (fl - elastic_force(f, delta)) * ddelta
    _apply(out, feature_load, group_load, fi, int(f[F_GROUP]), Fs, Fy, Fz, xs, xy, xz, Cs, Cy, Cz,
           fl * m_par * a_s, fl * m_par * a_y, fl * m_par * a_z)
    out[OUT_NORMAL_SUM] += fn
    out[OUT_N_ACTIVE] += 1.0
    if delta > out[OUT_MAX_PEN]:
        out[OUT_MAX_PEN] = delta
        out[OUT_DEEPEST] = fi
    out[OUT_ENERGY] += elastic_energy(f, delta)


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
    Ps, Py, Pz = lowest_point(Cs, Cy, Cz, As, Ay, Az, R, h, rho)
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
    long feature (rails, walls). Narrow phase: :func:`.narrow_phase.box_gap`,
    :func:`.narrow_phase.line_gap`, :func:`.narrow_phase.plane_gap`; law per
    feature; friction on the slip; ballast last.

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
        moment about that line, ``docs/physics/obstacle_contact.md``, is not recorded);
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
    z_low = lowest_point(pos[0], pos[1], pos[2], axis[0], axis[1], axis[2], cand[ci, C_R], cand[ci, C_H],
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
