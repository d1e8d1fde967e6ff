"""Compiled kinematics shared by every element: body pass, track frames, attachment geometry, forces.

Body pass
---------
Once per right-hand-side evaluation each body's rotation matrix R(q)
(generated kernel ``quaternion_matrix``, exactly orthogonal for any nonzero
q), CoM position and velocity and its angular velocity in GLOBAL axes
(``omega_g = R omega_body``) are stored in the :class:`~.layout.Work` slots.
The ground is the extra slot ``n_bodies``: at rest, identity rotation.

Track frames
------------
Bodies flagged in ``body_track`` are projected onto the alignment at every
evaluation (``track_project``, warm-started from the previous arc length,
window ``TRACK_WINDOW``). The track frame at s is
``T = Rz(psi) Ry(-atan(grade)) Rx(-phi)`` (columns: forward along the
centreline including grade, left in the cant plane, normal to the track
plane), with ``phi`` the cant angle of :mod:`workbench.track.alignment`
(h > 0 raises the right rail, so the left axis dips by phi). Its rate follows
exactly from ``ds/dt (1 - kappa d) = t . v`` (plan projection of the body
CoM, d the lateral offset):
``w = ds/dt [kappa e_z - grade' / (1 + grade^2) Rz(psi) e_y - phi' T e_x]``.

Attachment geometry
-------------------
For element e, the points P_i (on body i, or on the ground: fixed, or
following the track at body j's projected s: ``P_i = c(s) + T p_i``) and P_j
in global axes, their velocities, and the element axes ``E = F A`` with F
the reference frame (``FRAME_I``: body i; ``FRAME_J``: body j;
``FRAME_GLOBAL``; ``FRAME_TRACK``: the track frame at body j) and A the
element's constant axes matrix. The deflection ``d = E^T (P_j - P_i) - L0``
and its exact rate ``E^T (v_j - v_i - w_E x (P_j - P_i))`` follow.

Where forces act (Newton's third law exactly)
---------------------------------------------
The element force on body j is ``-E f`` and on body i ``+E f``. In the
body-i (or track) frame both act at the same point P_j; in the body-j frame
both at P_i. Equal, opposite and collinear, so forces and moments balance
exactly, and this is also what makes the elastic force the exact gradient of
the element potential ``V(d)`` (the rotating frame's extra moment is
``(P_j - P_i) x E f``, exactly the moment of moving the body-i force from
P_i to P_j). In ``FRAME_GLOBAL`` each force acts at its own point: energy
consistent, but such a spring has fixed global directions, so it does not
conserve angular momentum (nor should it).
"""

from __future__ import annotations

import math

from ..kernels import get as _kernel
from ..track.alignment import (CANT_ANGLE, CANT_ANGLE_RATE, CURVATURE, GRADE, HEADING, VERTICAL_CURVATURE, X,
                               Y, Z, track_project, track_rotation, track_state)
from ._jit import hot, inline
from .layout import (AXES, B_TRACK, BODY_I, BODY_J, BODY_STATES, EPS_LENGTH, FRAME, FRAME_GLOBAL, FRAME_J,
                     FRAME_TRACK, GROUND, GROUND_TRACK, K_F, K_M, K_OMG, K_POS, K_TC, K_TD, K_TS, K_TSD, K_TT,
                     K_TW, K_VEL, L0, POINT_I, POINT_J, Q_OFF, TRACK_WINDOW, V_OFF, W_OFF)

_quaternion_matrix = _kernel("quaternion_matrix").function


@hot
def track_frame(tables, kin, TT, st, b):
    """Project body b's CoM onto the alignment; store s, offset, ds/dt, centreline, frame and its rate."""
    s, d, _status = track_project(tables, kin[b, K_POS], kin[b, K_POS + 1], kin[b, K_TS], TRACK_WINDOW)
    track_state(tables, s, st)
    kappa = st[CURVATURE]
    grade = st[GRADE]
    t00, t01, t02, t10, t11, t12, t20, t21, t22 = track_rotation(st[HEADING], grade, st[CANT_ANGLE])
    TT[b, 0, 0] = t00
    TT[b, 0, 1] = t01
    TT[b, 0, 2] = t02
    TT[b, 1, 0] = t10
    TT[b, 1, 1] = t11
    TT[b, 1, 2] = t12
    TT[b, 2, 0] = t20
    TT[b, 2, 1] = t21
    TT[b, 2, 2] = t22
    cp = math.cos(st[HEADING])
    sp = math.sin(st[HEADING])
    kin[b, K_TS] = s
    kin[b, K_TD] = d
    kin[b, K_TC] = st[X]
    kin[b, K_TC + 1] = st[Y]
    kin[b, K_TC + 2] = st[Z]
    kin[b, K_TT] = cp
    kin[b, K_TT + 1] = sp
    kin[b, K_TT + 2] = grade
    # exact rate of the plan projection: ds/dt (1 - kappa d) = t . v
    sdot = (cp * kin[b, K_VEL] + sp * kin[b, K_VEL + 1]) / (1.0 - kappa * d)
    kin[b, K_TSD] = sdot
    gfac = st[VERTICAL_CURVATURE] / (1.0 + grade * grade)
    dphi = st[CANT_ANGLE_RATE]
    kin[b, K_TW] = sdot * (gfac * sp - dphi * TT[b, 0, 0])
    kin[b, K_TW + 1] = sdot * (-gfac * cp - dphi * TT[b, 1, 0])
    kin[b, K_TW + 2] = sdot * (kappa - dphi * TT[b, 2, 0])


@hot
def body_pass(n_bodies, body, tables, y, kin, R, TT, st):
    """Rotation, position, velocity and global angular velocity of every body (+ track frames)."""
    for b in range(n_bodies):
        o = BODY_STATES * b
        _quaternion_matrix(y[o + Q_OFF], y[o + Q_OFF + 1], y[o + Q_OFF + 2], y[o + Q_OFF + 3], R[b])
        for i in range(3):
            kin[b, K_POS + i] = y[o + i]
            kin[b, K_VEL + i] = y[o + V_OFF + i]
        wx = y[o + W_OFF]
        wy = y[o + W_OFF + 1]
        wz = y[o + W_OFF + 2]
        for i in range(3):
            kin[b, K_OMG + i] = R[b, i, 0] * wx + R[b, i, 1] * wy + R[b, i, 2] * wz
        if body[b, B_TRACK] != 0.0:
            track_frame(tables, kin, TT, st, b)


@inline
def _local_point(F, b, kin, px, py, pz, origin, w, vx, vy, vz):
    """Global position and velocity of a point p fixed in frame F[b] (as :func:`_point`, returned, not stored)."""
    rx = F[b, 0, 0] * px + F[b, 0, 1] * py + F[b, 0, 2] * pz
    ry = F[b, 1, 0] * px + F[b, 1, 1] * py + F[b, 1, 2] * pz
    rz = F[b, 2, 0] * px + F[b, 2, 1] * py + F[b, 2, 2] * pz
    wx = kin[b, w]
    wy = kin[b, w + 1]
    wz = kin[b, w + 2]
    return (kin[b, origin] + rx, kin[b, origin + 1] + ry, kin[b, origin + 2] + rz,
            vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx)


@inline
def attach_local(it, ft, e, kin, R, TT):
    """The attachment geometry of element e as 24 values (no scratch): the same quantities as :func:`attach`.

    Returns P_i, v_i, P_j, v_j (global), the reference frame's angular velocity w_E and the element axes
    E = F A row-major (E[r, c]: component r of axis c), so a loop keeps them in registers (issue 14:
    half the cost of the scratch-row version for the spring loops, bit-identical).
    """
    bi = it[e, BODY_I]
    bj = it[e, BODY_J]
    pjx, pjy, pjz, vjx, vjy, vjz = _local_point(R, bj, kin, ft[e, POINT_J], ft[e, POINT_J + 1], ft[e, POINT_J + 2],
                                                K_POS, K_OMG, kin[bj, K_VEL], kin[bj, K_VEL + 1], kin[bj, K_VEL + 2])
    if it[e, GROUND] == GROUND_TRACK:
        sdot = kin[bj, K_TSD]
        pix, piy, piz, vix, viy, viz = _local_point(TT, bj, kin, ft[e, POINT_I], ft[e, POINT_I + 1],
                                                    ft[e, POINT_I + 2], K_TC, K_TW, sdot * kin[bj, K_TT],
                                                    sdot * kin[bj, K_TT + 1], sdot * kin[bj, K_TT + 2])
    else:
        pix, piy, piz, vix, viy, viz = _local_point(R, bi, kin, ft[e, POINT_I], ft[e, POINT_I + 1],
                                                    ft[e, POINT_I + 2], K_POS, K_OMG, kin[bi, K_VEL],
                                                    kin[bi, K_VEL + 1], kin[bi, K_VEL + 2])
    frame = it[e, FRAME]
    a = AXES
    if frame == FRAME_GLOBAL:
        # E = A: the same numbers as identity times A (exactly), without the products; the frame is at rest
        return (pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz, 0.0, 0.0, 0.0,
                ft[e, a], ft[e, a + 1], ft[e, a + 2], ft[e, a + 3], ft[e, a + 4], ft[e, a + 5], ft[e, a + 6],
                ft[e, a + 7], ft[e, a + 8])
    if frame == FRAME_TRACK:
        F = TT
        fb = bj
        fw = K_TW
    elif frame == FRAME_J:
        F = R
        fb = bj
        fw = K_OMG
    else:
        F = R
        fb = bi
        fw = K_OMG
    e00 = F[fb, 0, 0] * ft[e, a] + F[fb, 0, 1] * ft[e, a + 3] + F[fb, 0, 2] * ft[e, a + 6]
    e01 = F[fb, 0, 0] * ft[e, a + 1] + F[fb, 0, 1] * ft[e, a + 4] + F[fb, 0, 2] * ft[e, a + 7]
    e02 = F[fb, 0, 0] * ft[e, a + 2] + F[fb, 0, 1] * ft[e, a + 5] + F[fb, 0, 2] * ft[e, a + 8]
    e10 = F[fb, 1, 0] * ft[e, a] + F[fb, 1, 1] * ft[e, a + 3] + F[fb, 1, 2] * ft[e, a + 6]
    e11 = F[fb, 1, 0] * ft[e, a + 1] + F[fb, 1, 1] * ft[e, a + 4] + F[fb, 1, 2] * ft[e, a + 7]
    e12 = F[fb, 1, 0] * ft[e, a + 2] + F[fb, 1, 1] * ft[e, a + 5] + F[fb, 1, 2] * ft[e, a + 8]
    e20 = F[fb, 2, 0] * ft[e, a] + F[fb, 2, 1] * ft[e, a + 3] + F[fb, 2, 2] * ft[e, a + 6]
    e21 = F[fb, 2, 0] * ft[e, a + 1] + F[fb, 2, 1] * ft[e, a + 4] + F[fb, 2, 2] * ft[e, a + 7]
    e22 = F[fb, 2, 0] * ft[e, a + 2] + F[fb, 2, 1] * ft[e, a + 5] + F[fb, 2, 2] * ft[e, a + 8]
    return (pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz, kin[fb, fw], kin[fb, fw + 1],
            kin[fb, fw + 2], e00, e01, e02, e10, e11, e12, e20, e21, e22)


@inline
def frame_force_points(it, e, pix, piy, piz, pjx, pjy, pjz):
    """Where :func:`apply_frame_force_local` applies the force on body i and on body j: (qi, qj) as 6 values."""
    frame = it[e, FRAME]
    if frame == FRAME_J:
        return pix, piy, piz, pix, piy, piz
    if frame == FRAME_GLOBAL:
        return pix, piy, piz, pjx, pjy, pjz
    return pjx, pjy, pjz, pjx, pjy, pjz


@inline
def apply_frame_force_local(it, e, kin, fx, fy, fz, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, wx, wy, wz):
    """Apply the global force F = (fx, fy, fz): -F on body j, +F on body i, at :func:`frame_force_points`.

    The attachment geometry comes from :func:`attach_local`. Returns the power delivered TO the bodies by a
    track-following ground point (0 for fixed ground and body-body elements) [W].
    """
    qix, qiy, qiz, qjx, qjy, qjz = frame_force_points(it, e, pix, piy, piz, pjx, pjy, pjz)
    add_force(kin, it[e, BODY_J], -fx, -fy, -fz, qjx, qjy, qjz)
    add_force(kin, it[e, BODY_I], fx, fy, fz, qix, qiy, qiz)
    if it[e, GROUND] != GROUND_TRACK:
        return 0.0
    # the support point qi moves with the track frame: v = v_i + w x (qi - P_i)
    rx = qix - pix
    ry = qiy - piy
    rz = qiz - piz
    vx = vix + wy * rz - wz * ry
    vy = viy + wz * rx - wx * rz
    vz = viz + wx * ry - wy * rx
    return -(fx * vx + fy * vy + fz * vz)


@inline
def axis_column(a, e00, e01, e02, e10, e11, e12, e20, e21, e22):
    """Column ``a`` of the element axes E (the global direction of element axis a)."""
    if a == 0:
        return e00, e10, e20
    if a == 1:
        return e01, e11, e21
    return e02, e12, e22


@inline
def axis_deflection(ft, e, a, ex, ey, ez, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz, wx, wy, wz):
    """Deflection d_a = e_a . (P_j - P_i) - L0[a] [m] along the element axis e_a, and its rate [m/s]."""
    dx = pjx - pix
    dyy = pjy - piy
    dz = pjz - piz
    ux = vjx - vix - (wy * dz - wz * dyy)
    uy = vjy - viy - (wz * dx - wx * dz)
    uz = vjz - viz - (wx * dyy - wy * dx)
    return ex * dx + ey * dyy + ez * dz - ft[e, L0 + a], ex * ux + ey * uy + ez * uz


@inline
def line_local(pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz):
    """Length L = sqrt(|P_j - P_i|^2 + eps^2) [m], its rate [m/s] and the unit direction i -> j."""
    dx = pjx - pix
    dy = pjy - piy
    dz = pjz - piz
    length = math.sqrt(dx * dx + dy * dy + dz * dz + EPS_LENGTH * EPS_LENGTH)
    nx = dx / length
    ny = dy / length
    nz = dz / length
    return length, nx * (vjx - vix) + ny * (vjy - viy) + nz * (vjz - viz), nx, ny, nz


@inline
def apply_line_force_local(it, e, kin, f, nx, ny, nz, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz):
    """Axial force f (> 0 tension): -f n on body j at P_j, +f n on body i at P_i; returns the support power [W]."""
    fx = f * nx
    fy = f * ny
    fz = f * nz
    add_force(kin, it[e, BODY_J], -fx, -fy, -fz, pjx, pjy, pjz)
    add_force(kin, it[e, BODY_I], fx, fy, fz, pix, piy, piz)
    if it[e, GROUND] != GROUND_TRACK:
        return 0.0
    return -(fx * vix + fy * viy + fz * viz)


@inline
def add_force(kin, b, fx, fy, fz, px, py, pz):
    """Accumulate force f (global) acting at the global point p on body slot b (moment about its CoM)."""
    kin[b, K_F] += fx
    kin[b, K_F + 1] += fy
    kin[b, K_F + 2] += fz
    rx = px - kin[b, K_POS]
    ry = py - kin[b, K_POS + 1]
    rz = pz - kin[b, K_POS + 2]
    kin[b, K_M] += ry * fz - rz * fy
    kin[b, K_M + 1] += rz * fx - rx * fz
    kin[b, K_M + 2] += rx * fy - ry * fx


@inline
def add_moment(kin, b, mx, my, mz):
    """Accumulate a pure couple (global axes) on body slot b."""
    kin[b, K_M] += mx
    kin[b, K_M + 1] += my
    kin[b, K_M + 2] += mz