"""Spring and damper in 1-3 directions between two body points, linear and tabulated.

    body i  P_i o--/\\/\\/\\--[===|  ]--o P_j  body j       d = E^T (P_j - P_i) - L0   [m], per element axis
                   k, K(d)      c, C(dd)                 f_k = k_k d_k + K_k(d_k) + c_k dd_k + C_k(dd_k)   [N]

Along each element axis k (columns of E, see :mod:`..kinematics`) the force
is a linear part plus an optional piecewise-linear curve, for the spring
(force vs deflection) and the damper (force vs deflection rate). A two-stage
spring group is a spring curve (:func:`..curves.two_stage_characteristic`).

Sign: f_k > 0 when the element is extended along axis k (d_k > 0 for a
rising curve); the force on body j is ``-E f``, on body i ``+E f``.
Energy: V = sum(k d^2 / 2 + int_0^d K); dissipated power ``(c dd + C(dd)) dd``
(>= 0 for the passive damper curves the builder accepts).

Outputs: ``force_{x,y,z}_N`` (f, element axes) and ``deflection_{x,y,z}_m`` (d).
"""

from __future__ import annotations

from ... import params as _p
from .. import checks
from .. import curves as _curves
from .._jit import hot, inline
from ..curves import curve_energy, curve_value
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import apply_frame_force_local, attach_local
from ..layout import ACTIVE, L0, OUT

INTS = int_columns(k_curve=3, c_curve=3)     # curve ids (force vs deflection, force vs rate) per axis, -1 none
FLOATS = float_columns(k=3, c=3)             # linear stiffness [N/m] and damping [N s/m] per axis
SD_KCURVE, SD_CCURVE = INTS["k_curve"], INTS["c_curve"]
SD_K, SD_C = FLOATS["k"], FLOATS["c"]
OUTPUTS = ("force_x_N", "force_y_N", "force_z_N", "deflection_x_m", "deflection_y_m", "deflection_z_m")
TYPE = ElementType(
    "spring_damper", "sd", __name__, INTS, FLOATS, OUTPUTS,
    parameters={"k_x": SD_K, "k_y": SD_K + 1, "k_z": SD_K + 2, "c_x": SD_C, "c_y": SD_C + 1, "c_z": SD_C + 2})


@inline
def _axis(nodes, index, g0, k, c, k_curve, c_curve, u, du):
    """Force [N], elastic energy [J] and damper power [W] along one axis: k u + K(u) + c du + C(du)."""
    fel = k * u
    energy = 0.5 * k * u * u
    if k_curve >= 0:
        yc, vc = curve_energy(nodes, index, g0, k_curve, u)
        fel += yc
        energy += vc
    fd = c * du
    if c_curve >= 0:
        yd, _seg = curve_value(nodes, index, c_curve, du)
        fd += yd
    return fel + fd, energy, fd * du


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout):
    """Forces of every spring-damper into kin and eout; returns (elastic energy [J], dissipated power [W],
    support power [W])."""
    energy = 0.0
    diss = 0.0
    work = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            for k in range(6):
                eout[o + k] = 0.0
            continue
        (pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz, wx, wy, wz,
         e00, e01, e02, e10, e11, e12, e20, e21, e22) = attach_local(it, ft, e, kin, R, TT)
        # d = E^T (P_j - P_i) - L0 and its rate E^T (v_j - v_i - w_E x (P_j - P_i))
        dx = pjx - pix
        dyy = pjy - piy
        dz = pjz - piz
        ux = vjx - vix - (wy * dz - wz * dyy)
        uy = vjy - viy - (wz * dx - wx * dz)
        uz = vjz - viz - (wx * dyy - wy * dx)
        u0 = e00 * dx + e10 * dyy + e20 * dz - ft[e, L0]
        u1 = e01 * dx + e11 * dyy + e21 * dz - ft[e, L0 + 1]
        u2 = e02 * dx + e12 * dyy + e22 * dz - ft[e, L0 + 2]
        du0 = e00 * ux + e10 * uy + e20 * uz
        du1 = e01 * ux + e11 * uy + e21 * uz
        du2 = e02 * ux + e12 * uy + e22 * uz
        f0, v0, p0 = _axis(nodes, index, g0, ft[e, SD_K], ft[e, SD_C], it[e, SD_KCURVE], it[e, SD_CCURVE], u0, du0)
        f1, v1, p1 = _axis(nodes, index, g0, ft[e, SD_K + 1], ft[e, SD_C + 1], it[e, SD_KCURVE + 1],
                           it[e, SD_CCURVE + 1], u1, du1)
        f2, v2, p2 = _axis(nodes, index, g0, ft[e, SD_K + 2], ft[e, SD_C + 2], it[e, SD_KCURVE + 2],
                           it[e, SD_CCURVE + 2], u2, du2)
        energy += v0
        energy += v1
        energy += v2
        diss += p0
        diss += p1
        diss += p2
        eout[o] = f0
        eout[o + 1] = f1
        eout[o + 2] = f2
        eout[o + 3] = u0
        eout[o + 4] = u1
        eout[o + 5] = u2
        # global force: the element axes (columns of E) times f
        fx = e00 * f0 + e01 * f1 + e02 * f2
        fy = e10 * f0 + e11 * f1 + e12 * f2
        fz = e20 * f0 + e21 * f1 + e22 * f2
        work += apply_frame_force_local(it, e, kin, fx, fy, fz, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz,
                                        wx, wy, wz)
    return energy, diss, work


def add(builder, name, body_i, point_i, body_j, point_j, *, stiffness=0.0, damping=0.0,
        stiffness_curves=(None, None, None), damping_curves=(None, None, None), free_offset=None, frame="i",
        axes=None, ground="fixed") -> str:
    """Add a spring and damper along up to three element axes.

    Parameters
    ----------
    builder : SystemBuilder
    name : str
        Unique element name; channels ``<name>_force_x_N`` ... ``<name>_deflection_z_m``.
    body_i, body_j : str
        Body names (``"ground"`` for the fixed ground).
    point_i, point_j : sequence of 3 float
        Attachment points in the bodies' frames [m].
    stiffness : float or 3 floats
        Linear stiffness per element axis [N/m], >= 0 (0: none).
    damping : float or 3 floats
        Linear damping per element axis [N s/m], >= 0.
    stiffness_curves, damping_curves : 3 curve ids or None
        Tabulated force vs deflection [N vs m] and force vs deflection
        rate [N vs m/s] per axis, added to the linear parts. Damper curves
        must be passive (non-decreasing through the origin).
    free_offset : 3 floats or None
        Deflection origin L0 per axis [m]; None: the initial configuration.
    frame : {"i", "j", "global"}
        Reference frame of the element axes.
    axes : 3x3 rotation or None
        Element axes (columns) in the reference frame; None: identity.
    ground : {"fixed", "track"}
        With body_i = "ground": a fixed point, or one that follows the
        track at body j's projected s (point_i in the track frame; the
        element axes then refer to the track frame).
    """
    row = builder.new_row(TYPE, name, body_i, point_i, body_j, point_j, frame=frame, axes=axes, ground=ground)
    row["k"] = checks.three(f"{name}.stiffness", stiffness, "N/m")
    row["c"] = checks.three(f"{name}.damping", damping, "N s/m")
    row["k_curve"] = [builder.curve_ref(f"{name}.stiffness_curves[{k}]", tuple(stiffness_curves)[k])
                      for k in range(3)]
    row["c_curve"] = [builder.damper_curve(f"{name}.damping_curves[{k}]", tuple(damping_curves)[k])
                      for k in range(3)]
    relax = ()
    if free_offset is None:
        relax = tuple((L0 + k, 3 + k) for k in range(3))
    else:
        row["L0"] = checks.vector(f"{name}.free_offset", free_offset, 3, "m")
    return builder.append_row(row, relax=relax)


def add_two_stage(builder, name, body_i, point_i, body_j, point_j, *, k1, k2, switch_deflection, axis="z",
                  damping=0.0, free_offset=None, frame="i", axes=None, ground="fixed") -> str:
    """Add a two-stage spring group along one axis (e.g. the K6 bogie's coil groups): a spring_damper row.

    The characteristic is :func:`..curves.two_stage_characteristic` (k1 [N/m],
    then k2 [N/m] beyond the compression ``switch_deflection`` [m]); the other
    two axes carry nothing. ``damping`` [N s/m] acts along the same axis.
    Other parameters as :func:`add`.
    """
    a = checks.axis_index(f"{name}.axis", axis)
    c = builder.add_curve(*_curves.two_stage_characteristic(k1, k2, switch_deflection))
    curves = [None, None, None]
    curves[a] = c
    damp = [0.0, 0.0, 0.0]
    damp[a] = _p.non_negative(f"{name}.damping", damping, "N s/m")
    return add(builder, name, body_i, point_i, body_j, point_j, stiffness_curves=tuple(curves), damping=damp,
               free_offset=free_offset, frame=frame, axes=axes, ground=ground)
