"""Compiled narrow phase of the obstacle contact: signed gap, normal, contact point and gap gradients.

One function per feature shape, all with the same arguments (the feature row ``f``, the candidate's
core centre C and unit axis A in track coordinates, its core radius R, half-width h and rounding
rho) and the same result ``(gap, n_s, n_y, n_z, x_s, x_y, x_z, a_s, a_y, a_z, g_s, g_y, g_z)``: the
signed gap [m] (negative in contact, nan where the feature does not apply), the unit normal from
the feature to the candidate, the contact point [m] and the gradients of the gap with respect to a
translation (``a``) and a rotation about C (``g``), so that ``d gap / dt = a . v_C + g . omega``.

* :func:`box_gap`: the candidate's side-view disc times its lateral extent against a rounded box;
* :func:`line_gap`: circle to line, exact in any roll and yaw;
* :func:`plane_gap`: the exact support point of the circle against a plane.

The geometry, the choice of the side-view disc and the derivation of the gradients (which make the
box contact conservative): ``docs/physics/obstacle_contact.md``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .layout import F_DEPTH, F_NS, F_NY, F_NZ, F_PS, F_PY, F_PZ, F_RADIUS, F_S0, F_S1, F_Y0, F_Y1, F_Z0, F_Z1

_EPS_AXIS = 1e-12   # [-] |n_perp|^2 below which a circle's plane is taken as parallel to the face
_EPS_DIST = 1e-15   # [m] distance below which a direction is undefined (exact touching of cores)
# [-] |A_y| from which a box's lateral gap uses the plane of the rolled disc (below: the bottom point; an axis
# this far across the track is no wheel, so the switch is never crossed by one)
_AY_PLANE = 0.5
_LINE_SAMPLES = 32  # angles sampled on a circle against a line feature (11.25 deg: both minima resolved)
# [m] penetration difference over which the two chord-end contacts of a disc on a line are blended (a
# regularization: without it the contact of a wheel on a guard-rail head would jump 0.3 m along the track
# when the yaw changes sign; 20 um is 0.2 % of a 10 mm clearance, a band of 0.13 mrad of yaw for the
# 0.15 m half-chord, and costs at most 20 um of penetration once one end dominates)
LINE_BLEND = 2e-5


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
def lowest_point(Cs, Cy, Cz, As, Ay, Az, R, h, rho):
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
def box_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho):
    """Signed gap candidate-box [m], unit normal (box to candidate), contact point, and the gap's gradients.

    Returns ``(gap, n_s, n_y, n_z, x_s, x_y, x_z, a_s, a_y, a_z, g_s, g_y, g_z)``: ``a`` the derivative of
    the gap with respect to a translation of the candidate, ``g`` with respect to a rotation about its
    centre (``d gap / dt = a . v_C + g . omega``; ``docs/physics/obstacle_contact.md``, "Conservative box
    contact").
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
        # where the line crosses a side of the rectangle (outside it; docs/physics/obstacle_contact.md)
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
def line_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho):
    """Signed gap candidate-bar [m], unit normal (bar to candidate), contact point on the bar, gradients (a, g).

    nan off the bar's ends; ``a``, ``g`` as in :func:`box_gap`.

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
        # smooth maximum of the two penetrations over LINE_BLEND, so that the contact does not jump from
        # one end to the other when the yaw changes sign; the force and moment come from the blended gradient
        # (below), the weighted mean point and normal only place the friction and the feature load
        Ps2, ny2, nz2, gap2 = _line_point(th2, R, Cs, dy, dz, e1s, e1y, e1z, e2s, e2y, e2z, rho, rf)
        half = 0.5 * (gap2 - gap)          # half the difference of the penetrations -gap, -gap2
        root = math.sqrt(half * half + LINE_BLEND * LINE_BLEND)
        w1 = 0.5 + 0.5 * half / root
        w2 = 1.0 - w1
        gap = 0.5 * (gap + gap2) - root + LINE_BLEND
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
def plane_gap(f, Cs, Cy, Cz, As, Ay, Az, R, h, rho):
    """Signed gap candidate-plane [m] (exact for any orientation), normal, point, gradients (a, g); nan outside.

    nan when outside the extent or too deep; ``a = n`` and ``g = (q - C) x n`` (q the foot of the exact
    support point on the plane), as in :func:`box_gap`.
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
