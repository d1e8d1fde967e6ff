"""The obstacle contact seen from bodies in global coordinates.

:func:`global_to_track` takes a global point to the track coordinates (s, y, z) of the obstacle
features and gives the track frame there; :func:`obstacle_forces` evaluates every candidate of a
:class:`~workbench.contact.obstacles.CandidateSet` from its body's global pose and velocity
(:func:`~workbench.contact.obstacles.candidate_forces` in the track frame) and returns force and
moment in global coordinates. The track frame is the one of :func:`workbench.track.alignment.track_rotation`;
the track coordinates are defined in ``docs/physics/obstacle_contact.md`` ("Track coordinates").

References
----------
Santelia, Bruni, Corradi et al.: candidate contact points fixed a priori on the bodies, their
trajectory and interpenetration evaluated at every step (ETR500 paper, ref. 17, ``../shared/papers``).
"""

from __future__ import annotations

import math

import numba

from ...track.alignment import CANT_ANGLE, GRADE, HEADING, N_STATE, Z, track_project, track_rotation, track_state
from .forces import candidate_forces
from .layout import (C_AX, C_AY, C_AZ, C_BODY, C_PX, C_PY, C_PZ, OUT_FS, OUT_FXG, OUT_FY, OUT_FYG, OUT_FZ,
                     OUT_FZG, OUT_MS, OUT_MXG, OUT_MY, OUT_MYG, OUT_MZ, OUT_MZG)

# workspace of obstacle_forces
W_STATE = 0                     # N_STATE track-state entries
W_Q = W_STATE + N_STATE         # 9: frame matrix, row-major
W_POS = W_Q + 9                 # 3: candidate centre, track coordinates
W_AXIS = W_POS + 3              # 3: axis, track frame
W_VEL = W_AXIS + 3              # 3: velocity of the centre, track frame
W_OMEGA = W_VEL + 3             # 3: angular velocity, track frame
N_WORK = W_OMEGA + 3
_PROJECT_WINDOW = 5.0  # [m] half-width of the track_project search around the last foot point


@numba.njit(cache=True)
def global_to_track(align_tables, x, y, z, s_guess, state, Q, pos):
    """Track coordinates (s, y, z) of a global point; also the alignment state and the track frame there.

    The foot point on the centreline comes from the plan projection, the height from the centreline
    height there, and (y, z) are the plan offset and that height rolled by the cant angle about the
    centreline. ``Q`` is :func:`workbench.track.alignment.track_rotation` at the foot point (columns
    e_s, e_y, e_z).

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
        Receives the rotation track -> global.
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
    dz = z - state[Z]
    ph = state[CANT_ANGLE]
    c, sn = math.cos(ph), math.sin(ph)
    pos[0] = s
    pos[1] = d * c - dz * sn
    pos[2] = d * sn + dz * c
    return status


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
