"""Regularized Coulomb friction in a plane: wedges, side bearings, centre plates.

        body j  [ block ]--> v_s (sliding velocity of P_j over body i, in the plane)
    ~~~~~~~~~~~~~o~~~~~~~~~~~~~~ plane normal n = element axis 2 (reference frame)
        body i          F = -mu N v_s / max(|v_s|, v_f)   on body j,  -F on body i, both at P_j

The friction force opposes the sliding velocity v_s of the contact point P_j
(body j) relative to the material point of body i under it,
``v_s = v_Pj - (v_i + omega_i x (P_j - r_i))``, with its component along the
plane normal removed. Its magnitude follows the SIMPACK No. 100 law of the
freight 3-pack paper ("Investigation on Derailment of Empty Wagons of Long
Freight Train during Dynamic Braking", ``../shared/papers/freight-3pack-dynamic-braking.txt``, eq. 6):
``F_T = mu0 F_N sat(v_r / v_f)``, linear below the critical velocity v_f and
mu0 F_N above it. In the plane the same law reads
``F = -mu N v_s / max(|v_s|, v_f)`` and reduces to eq. 6 on a line.

Regularization error: below v_f the law is viscous (slope mu N / v_f), so a
'sticking' contact creeps at ``|v_s| = v_f |F_t| / (mu N) < v_f`` (F_t the
tangential load it holds); above v_f it is exact Coulomb. The smaller v_f,
the smaller the creep and the stiffer the equations (explicit steps ~ m v_f
/ (mu N)).

Normal force: constant ``N0`` or from another element's output in the same
evaluation, ``N = max(0, N0 + gain eout[source])`` (e.g. gain = -1 on the
``force_z_N`` of a vertical spring, which is negative in compression).
Friction is evaluated after every other element type for that reason and
cannot take its normal force from another friction element.

Sign: the outputs are the friction force ON body j in element axes 0 and 1.
Dissipated power ``mu N |v_s|^2 / max(|v_s|, v_f)`` >= 0.

Outputs: ``force_x_N``, ``force_y_N``, ``normal_force_N``, ``slip_speed_m_per_s``.
"""

from __future__ import annotations

import math

from ... import params as _p
from .._jit import hot
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import add_force, attach_local
from ..layout import ACTIVE, BODY_I, BODY_J, K_OMG, K_POS, K_VEL, OUT

INTS = int_columns(source=1)   # flat eout index of the normal-force source, -1 none (the builder resolves it)
# friction coefficient [-], regularization velocity v_f [m/s], constant normal force [N], N = max(0, N0 + gain src)
FLOATS = float_columns(mu=1, v_f=1, N0=1, gain=1)
FR_SOURCE = INTS["source"]
FR_MU, FR_VF, FR_N0, FR_GAIN = FLOATS["mu"], FLOATS["v_f"], FLOATS["N0"], FLOATS["gain"]
OUTPUTS = ("force_x_N", "force_y_N", "normal_force_N", "slip_speed_m_per_s")
TYPE = ElementType("friction", "fr", __name__, INTS, FLOATS, OUTPUTS,
                   parameters={"mu": FR_MU, "v_f": FR_VF, "N0": FR_N0, "gain": FR_GAIN})


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout):
    """Friction forces (after every other element type); returns (0, dissipated power [W], 0)."""
    diss = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            for k in range(4):
                eout[o + k] = 0.0
            continue
        (_pix, _piy, _piz, _vix, _viy, _viz, px, py, pz, vjx, vjy, vjz, _wx, _wy, _wz,
         e00, e01, e02, e10, e11, e12, e20, e21, e22) = attach_local(it, ft, e, kin, R, TT)
        bi = it[e, BODY_I]
        bj = it[e, BODY_J]
        # velocity of the material point of body i under P_j
        rx = px - kin[bi, K_POS]
        ry = py - kin[bi, K_POS + 1]
        rz = pz - kin[bi, K_POS + 2]
        wx = kin[bi, K_OMG]
        wy = kin[bi, K_OMG + 1]
        wz = kin[bi, K_OMG + 2]
        vx = vjx - (kin[bi, K_VEL] + wy * rz - wz * ry)
        vy = vjy - (kin[bi, K_VEL + 1] + wz * rx - wx * rz)
        vz = vjz - (kin[bi, K_VEL + 2] + wx * ry - wy * rx)
        nx = e02
        ny = e12
        nz = e22
        vn = vx * nx + vy * ny + vz * nz
        vx -= vn * nx
        vy -= vn * ny
        vz -= vn * nz
        normal = ft[e, FR_N0]
        src = it[e, FR_SOURCE]
        if src >= 0:
            normal += ft[e, FR_GAIN] * eout[src]
        if normal < 0.0:
            normal = 0.0
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        scale = -ft[e, FR_MU] * normal / max(speed, ft[e, FR_VF])
        fx = scale * vx
        fy = scale * vy
        fz = scale * vz
        diss -= scale * speed * speed
        add_force(kin, bj, fx, fy, fz, px, py, pz)
        add_force(kin, bi, -fx, -fy, -fz, px, py, pz)
        eout[o] = e00 * fx + e10 * fy + e20 * fz
        eout[o + 1] = e01 * fx + e11 * fy + e21 * fz
        eout[o + 2] = normal
        eout[o + 3] = speed
    return 0.0, diss, 0.0


def add(builder, name, body_i, body_j, point_j, *, mu, slip_velocity, normal_force=0.0, normal_from=None,
        normal_gain=1.0, frame="i", axes=None) -> str:
    """Add regularized Coulomb friction at a point of body j sliding on body i.

    Parameters
    ----------
    body_i : str
        Body (or ground) carrying the sliding plane.
    body_j, point_j : str, 3 floats
        Body and contact point in its frame [m].
    mu : float
        Friction coefficient mu0 [-], >= 0.
    slip_velocity : float
        Critical velocity v_f of the regularization [m/s], > 0.
    normal_force : float
        Constant part N0 of the normal force [N].
    normal_from : (element name, output name) or None
        Output of another (non-friction) element added to the normal force
        as ``normal_gain * output``; N is clipped at >= 0.
    normal_gain : float
        Factor on that output [-] (e.g. -1 for a spring's ``force_z_N``,
        negative in compression).
    frame, axes :
        The plane normal is element axis z (column 2 of ``axes``) in the
        reference frame ``"i"`` (body i), ``"j"`` or ``"global"``.
    """
    row = builder.new_row(TYPE, name, body_i, (0, 0, 0), body_j, point_j, frame=frame, axes=axes)
    row["mu"] = _p.non_negative(f"{name}.mu", mu)
    row["v_f"] = _p.positive(f"{name}.slip_velocity", slip_velocity, "m/s")
    row["N0"] = _p.finite(f"{name}.normal_force", normal_force, "N")
    row["gain"] = _p.finite(f"{name}.normal_gain", normal_gain)
    row["source"] = -1
    if normal_from is None:
        return builder.append_row(row)
    if not (isinstance(normal_from, tuple) and len(normal_from) == 2):
        raise _p.ParameterError(f"{name}.normal_from", normal_from, "(element name, output name)")
    return builder.append_row(row, output_ref=("source", "normal_from", normal_from))
