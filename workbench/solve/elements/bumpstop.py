"""Bumpstop: a stiff stop beyond a clearance along one element axis (KTH 'semi-flexible restriction').

             |<- gap_neg ->|<- gap_pos ->|
    stop ||##|      free play (F = 0)    |##|| stop          u = d_axis [m] (deflection, see spring_damper)
          p = -gap_neg - u                p = u - gap_pos    penetration beyond the clearance [m]
    |F| = max(0, k p + K(p) + c dp/dt)    only while p > 0; never pulls

Inside the clearance there is no force. Beyond it the stop pushes back with
a linear stiffness k plus an optional piecewise-linear force-penetration
curve K(p) (the piecewise-linear 'semi-flexible restriction' of the KTH
X2000 study: a stiffness that rises with penetration), and a contact damping
c that acts only during contact and is clipped so that the stop never pulls.
A one-sided stop has the other clearance infinite.

Sign: F > 0 when the stop resists positive deflection (u > gap_pos); the
force on body j is ``-F e_axis``, on body i ``+F e_axis``.
Energy: ``k p^2 / 2 + int_0^p K``; dissipated power ``(|F| - k p - K(p)) dp/dt``
(>= 0, also when the damping is clipped).

Outputs: ``force_N`` (F), ``deflection_m`` (u).
"""

from __future__ import annotations

import numpy as np

from ... import params as _p
from .. import checks
from .._jit import hot, inline
from ..curves import curve_energy
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import apply_frame_force_local, attach_local, axis_column, axis_deflection
from ..layout import ACTIVE, L0, OUT

INTS = int_columns(axis=1, k_curve=1)          # element axis of the stop; force vs penetration curve, -1 none
FLOATS = float_columns(gap_neg=1, gap_pos=1, k=1, c=1)   # clearances [m] (inf: none), stiffness [N/m], damping
BS_AXIS, BS_KCURVE = INTS["axis"], INTS["k_curve"]
BS_GAP_NEG, BS_GAP_POS, BS_K, BS_C = FLOATS["gap_neg"], FLOATS["gap_pos"], FLOATS["k"], FLOATS["c"]
OUTPUTS = ("force_N", "deflection_m")
TYPE = ElementType("bumpstop", "bs", __name__, INTS, FLOATS, OUTPUTS,
                   parameters={"gap_neg": BS_GAP_NEG, "gap_pos": BS_GAP_POS, "k": BS_K, "c": BS_C})


@inline
def stop_force(nodes, index, g0, curve, k, c, gap_neg, gap_pos, u, du):
    """Stop force F [N] (signed along the axis), its elastic energy [J] and dissipated power [W]."""
    if u > gap_pos:
        p = u - gap_pos
        dp = du
        sign = 1.0
    elif u < -gap_neg:
        p = -gap_neg - u
        dp = -du
        sign = -1.0
    else:
        return 0.0, 0.0, 0.0
    g_el = k * p
    energy = 0.5 * k * p * p
    if curve >= 0:
        yc, vc = curve_energy(nodes, index, g0, curve, p)
        g_el += yc
        energy += vc
    g = g_el + c * dp
    if g < 0.0:
        g = 0.0  # a stop pushes, never pulls (end of restitution)
    return sign * g, energy, (g - g_el) * dp


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout):
    """Forces of every bumpstop; returns (elastic energy [J], dissipated power [W], support power [W])."""
    energy = 0.0
    diss = 0.0
    work = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            eout[o] = 0.0
            eout[o + 1] = 0.0
            continue
        (pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz, wx, wy, wz,
         e00, e01, e02, e10, e11, e12, e20, e21, e22) = attach_local(it, ft, e, kin, R, TT)
        a = it[e, BS_AXIS]
        ex, ey, ez = axis_column(a, e00, e01, e02, e10, e11, e12, e20, e21, e22)
        u, du = axis_deflection(ft, e, a, ex, ey, ez, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz,
                                wx, wy, wz)
        f, v, p = stop_force(nodes, index, g0, it[e, BS_KCURVE], ft[e, BS_K], ft[e, BS_C], ft[e, BS_GAP_NEG],
                             ft[e, BS_GAP_POS], u, du)
        energy += v
        diss += p
        eout[o] = f
        eout[o + 1] = u
        if f != 0.0:
            work += apply_frame_force_local(it, e, kin, ex * f, ey * f, ez * f, pix, piy, piz, vix, viy, viz,
                                            pjx, pjy, pjz, wx, wy, wz)
    return energy, diss, work


def add(builder, name, body_i, point_i, body_j, point_j, *, clearance, stiffness=0.0, curve=None, damping=0.0,
        axis="z", free_offset=None, frame="i", axes=None, ground="fixed") -> str:
    """Add a stop beyond a clearance along one element axis.

    Parameters
    ----------
    clearance : float or (float, float)
        Free play [m] before the stop engages: one value for both sides,
        or (negative side, positive side); ``math.inf`` for no stop.
    stiffness : float
        Linear stop stiffness [N/m], >= 0.
    curve : curve id or None
        Stop force [N] vs penetration beyond the clearance [m] (added).
    damping : float
        Damping while in contact [N s/m], >= 0 (clipped: never pulls).
    axis : {"x", "y", "z"}
        Element axis of the stop.
    free_offset : 3 floats or None
        Deflection origin [m]; None: the initial configuration.
    Other parameters as :func:`.spring_damper.add`.
    """
    row = builder.new_row(TYPE, name, body_i, point_i, body_j, point_j, frame=frame, axes=axes, ground=ground)
    a = checks.axis_index(f"{name}.axis", axis)
    gaps = (clearance, clearance) if np.ndim(clearance) == 0 else tuple(clearance)
    if len(gaps) != 2:
        raise _p.ParameterError(f"{name}.clearance", clearance, "one value or (negative side, positive side)", "m")
    row["axis"] = a
    row["k_curve"] = builder.curve_ref(f"{name}.curve", curve)
    row["gap_neg"] = checks.clearance(f"{name}.clearance[0]", gaps[0])
    row["gap_pos"] = checks.clearance(f"{name}.clearance[1]", gaps[1])
    row["k"] = _p.non_negative(f"{name}.stiffness", stiffness, "N/m")
    row["c"] = _p.non_negative(f"{name}.damping", damping, "N s/m")
    if row["k"] == 0.0 and row["k_curve"] < 0:
        raise _p.ParameterError(f"{name}.stiffness", stiffness, "> 0 or a curve (a stop needs a stiffness)", "N/m")
    relax = ()
    if free_offset is None:
        relax = ((L0 + a, 1),)
    else:
        row["L0"] = checks.vector(f"{name}.free_offset", free_offset, 3, "m")
    return builder.append_row(row, relax=relax)
