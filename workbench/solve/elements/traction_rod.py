"""Traction rod: axial spring-damper along the line between two points, exact for large motion.

    P_i o==========[ rod, free length L0 ]==========o P_j       u = |P_j - P_i| - L0   [m]
      body i                                        body j      F = k u + K(u) + c du/dt + C(du/dt)   [N]

The line of action is the current line between the points, whatever the
bodies' rotations and displacements, so the rod is exact for any large
motion (a bogie yawing tens of degrees, a carbody rolling over). The length
is regularized as ``sqrt(|P_j - P_i|^2 + eps^2)`` with ``EPS_LENGTH`` so a
rod of zero length has a defined (zero-force-direction) state; the
direction is the exact gradient of that length, so the force stays
conservative.

Sign: F > 0 in tension (extension); the force on body j is ``-F n``, on body
i ``+F n``, n the unit vector from P_i to P_j: both on the line, so forces and
moments balance exactly. Energy ``k u^2 / 2 + int_0^u K``; dissipated power
``(c du + C(du)) du``.

Outputs: ``force_N`` (F, > 0 tension), ``extension_m`` (u).
"""

from __future__ import annotations

from ... import params as _p
from .._jit import hot
from ..curves import curve_energy, curve_value
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import apply_line_force_local, attach_local, line_local
from ..layout import ACTIVE, L0, OUT

INTS = int_columns(k_curve=1, c_curve=1)    # force vs extension, force vs extension rate; -1 none
FLOATS = float_columns(k=1, c=1)            # axial stiffness [N/m], damping [N s/m]
TR_KCURVE, TR_CCURVE = INTS["k_curve"], INTS["c_curve"]
TR_K, TR_C = FLOATS["k"], FLOATS["c"]
OUTPUTS = ("force_N", "extension_m")
TYPE = ElementType("traction_rod", "tr", __name__, INTS, FLOATS, OUTPUTS,
                   parameters={"k": TR_K, "c": TR_C, "free_length": L0})


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout):
    """Forces of every traction rod; returns (elastic energy [J], dissipated power [W], support power [W])."""
    energy = 0.0
    diss = 0.0
    work = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            eout[o] = 0.0
            eout[o + 1] = 0.0
            continue
        (pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz, _wx, _wy, _wz,
         _e00, _e01, _e02, _e10, _e11, _e12, _e20, _e21, _e22) = attach_local(it, ft, e, kin, R, TT)
        length, du, nx, ny, nz = line_local(pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz)
        u = length - ft[e, L0]
        kk = ft[e, TR_K]
        fel = kk * u
        energy += 0.5 * kk * u * u
        c = it[e, TR_KCURVE]
        if c >= 0:
            yc, vc = curve_energy(nodes, index, g0, c, u)
            fel += yc
            energy += vc
        fd = ft[e, TR_C] * du
        cd = it[e, TR_CCURVE]
        if cd >= 0:
            yd, _seg = curve_value(nodes, index, cd, du)
            fd += yd
        diss += fd * du
        f = fel + fd
        eout[o] = f
        eout[o + 1] = u
        work += apply_line_force_local(it, e, kin, f, nx, ny, nz, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz)
    return energy, diss, work


def add(builder, name, body_i, point_i, body_j, point_j, *, stiffness=0.0, damping=0.0, stiffness_curve=None,
        damping_curve=None, free_length=None, ground="fixed") -> str:
    """Add an axial spring-damper on the line between two points.

    Parameters
    ----------
    stiffness : float
        Axial stiffness [N/m], >= 0.
    damping : float
        Axial damping [N s/m], >= 0.
    stiffness_curve, damping_curve : curve id or None
        Force vs extension [N vs m] and force vs extension rate [N vs m/s] (added).
    free_length : float or None
        Unstretched length [m], >= 0; None: the initial distance.
    """
    row = builder.new_row(TYPE, name, body_i, point_i, body_j, point_j, ground=ground)
    row["k"] = _p.non_negative(f"{name}.stiffness", stiffness, "N/m")
    row["c"] = _p.non_negative(f"{name}.damping", damping, "N s/m")
    row["k_curve"] = builder.curve_ref(f"{name}.stiffness_curve", stiffness_curve)
    row["c_curve"] = builder.damper_curve(f"{name}.damping_curve", damping_curve)
    relax = ()
    if free_length is None:
        relax = ((L0, 1),)
    else:
        row["L0"] = (_p.non_negative(f"{name}.free_length", free_length, "m"), 0.0, 0.0)
    return builder.append_row(row, relax=relax)
