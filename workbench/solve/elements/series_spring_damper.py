"""Series spring-damper (Maxwell element) with optional parallel end stops: the yaw damper.

                  series spring        damper
    P_i o----+---/\\/\\/\\/\\----[=====|   ]----+----o P_j       u = L - L0 (line) or d_axis (axis)   [m]
             |    e = u - x_d        x_d: internal state      |     F_s = k e + K(e) = C(dx_d/dt)       [N]
             +-----------||##  end stops  ##||---------------+     F_stop beyond the stroke (bumpstop law)
                                                                    F = F_s + F_stop, > 0 in extension

One internal state per element, the damper extension x_d [m]. The series
spring of stiffness k (plus an optional curve K) carries the same force as
the damper, ``F_s = k (u - x_d) + K(u - x_d)``, and the damper extends at the
rate its law gives for that force: ``dx_d/dt = F_s / c`` for a linear damper,
or the inverse of a strictly increasing force-velocity curve (inverted at
build time, exact for the piecewise-linear law). The end stops act in
parallel on the total extension u with the bumpstop law (clearances
``stroke_neg``, ``stroke_pos``; stiffness and curve; no damping), which is
the yaw damper of GENSYS/SIMPACK-type models: series (rubber bush) stiffness,
a nonlinear damper and stops at the end of its stroke.

Geometry: along the line between the points (``line``, large-motion exact:
u = |P_j - P_i| - L0, force along the line, the yaw damper) or along one
element axis (``axis``). Sign: F > 0 in extension (the element pulls the
points together); the force on body j is ``-F n``, on body i ``+F n``.

Energy: ``k e^2 / 2 + int_0^e K`` plus the stop energy; dissipated power
``F_s dx_d/dt`` (>= 0 for a passive damper law).

Step response: with u held at u0 from t = 0 and a linear law, the force
relaxes as ``F = k u0 exp(-k t / c)`` (time constant c / k).

Outputs: ``force_N`` (F), ``series_force_N`` (F_s), ``extension_m`` (u),
``damper_extension_m`` (x_d).
"""

from __future__ import annotations

import math

from ... import params as _p
from .. import checks
from .. import curves as _curves
from .._jit import hot
from ..curves import curve_energy, curve_value
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import (apply_frame_force_local, apply_line_force_local, attach_local, axis_column,
                          axis_deflection, line_local)
from ..layout import ACTIVE, L0, OUT, STATE
from .bumpstop import stop_force

# line: 1 along the line between the points, 0 along element axis `axis`; curve ids, -1 none: series spring
# force vs extension, the INVERSE damper law (velocity vs force), stop force vs penetration beyond the stroke
INTS = int_columns(line=1, axis=1, k_curve=1, c_inverse=1, stop_curve=1)
# series stiffness [N/m], damping [N s/m] (when no damper curve), strokes [m], linear stop stiffness [N/m]
FLOATS = float_columns(k=1, c=1, stroke_neg=1, stroke_pos=1, k_stop=1)
SS_LINE, SS_AXIS, SS_KCURVE, SS_CINV, SS_STOPCURVE = (INTS[n] for n in ("line", "axis", "k_curve", "c_inverse",
                                                                          "stop_curve"))
SS_K, SS_C, SS_STROKE_NEG, SS_STROKE_POS, SS_KSTOP = (FLOATS[n] for n in ("k", "c", "stroke_neg", "stroke_pos",
                                                                          "k_stop"))
OUTPUTS = ("force_N", "series_force_N", "extension_m", "damper_extension_m")
TYPE = ElementType("series_spring_damper", "ss", __name__, INTS, FLOATS, OUTPUTS, n_states=1,
                   parameters={"k": SS_K, "c": SS_C, "stroke_neg": SS_STROKE_NEG, "stroke_pos": SS_STROKE_POS,
                               "k_stop": SS_KSTOP})


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout):
    """Forces of every series spring-damper, damper rates into dy; returns (elastic energy [J], dissipated
    power [W], support power [W])."""
    energy = 0.0
    diss = 0.0
    work = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        js = it[e, STATE]
        xd = y[js]
        if ft[e, ACTIVE] == 0.0:
            eout[o] = 0.0
            eout[o + 1] = 0.0
            eout[o + 2] = 0.0
            eout[o + 3] = xd
            dy[js] = 0.0
            continue
        (pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz, wx, wy, wz,
         e00, e01, e02, e10, e11, e12, e20, e21, e22) = attach_local(it, ft, e, kin, R, TT)
        line = it[e, SS_LINE] != 0
        a = it[e, SS_AXIS]
        if line:
            length, du, nx, ny, nz = line_local(pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz)
            u = length - ft[e, L0]
        else:
            nx, ny, nz = axis_column(a, e00, e01, e02, e10, e11, e12, e20, e21, e22)
            u, du = axis_deflection(ft, e, a, nx, ny, nz, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy,
                                    vjz, wx, wy, wz)
        es = u - xd
        kk = ft[e, SS_K]
        fs = kk * es
        energy += 0.5 * kk * es * es
        c = it[e, SS_KCURVE]
        if c >= 0:
            yc, vc = curve_energy(nodes, index, g0, c, es)
            fs += yc
            energy += vc
        ci = it[e, SS_CINV]
        if ci >= 0:
            rate, _seg = curve_value(nodes, index, ci, fs)
        else:
            rate = fs / ft[e, SS_C]
        dy[js] = rate
        diss += fs * rate
        fstop, vstop, pstop = stop_force(nodes, index, g0, it[e, SS_STOPCURVE], ft[e, SS_KSTOP], 0.0,
                                         ft[e, SS_STROKE_NEG], ft[e, SS_STROKE_POS], u, du)
        energy += vstop
        diss += pstop
        f = fs + fstop
        eout[o] = f
        eout[o + 1] = fs
        eout[o + 2] = u
        eout[o + 3] = xd
        if line:
            work += apply_line_force_local(it, e, kin, f, nx, ny, nz, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz)
        else:
            work += apply_frame_force_local(it, e, kin, nx * f, ny * f, nz * f, pix, piy, piz, vix, viy, viz, pjx,
                                            pjy, pjz, wx, wy, wz)
    return energy, diss, work


def add(builder, name, body_i, point_i, body_j, point_j, *, stiffness, damping=None, stiffness_curve=None,
        damping_curve=None, along="line", stroke=(math.inf, math.inf), stop_stiffness=0.0, stop_curve=None,
        free_length=None, frame="i", axes=None, ground="fixed") -> str:
    """Add a spring in series with a damper, with optional end stops.

    Parameters
    ----------
    stiffness : float
        Series stiffness [N/m], > 0 unless ``stiffness_curve`` is given.
    damping : float or None
        Linear damping [N s/m], > 0; or None with a ``damping_curve``.
    stiffness_curve : curve id or None
        Series spring force [N] vs spring extension [m] (added to the linear part).
    damping_curve : curve id or None
        Damper force [N] vs damper velocity [m/s], strictly increasing
        through (0, 0) with linear extrapolation (it is inverted).
    along : {"line", "x", "y", "z"}
        Along the line between the points (large-motion exact) or one element axis.
    stroke : (float, float)
        Free stroke [m] in compression and extension before the end stops;
        ``math.inf``: no stop.
    stop_stiffness : float
        End-stop stiffness [N/m]; ``stop_curve``: stop force vs penetration.
    free_length : float or None
        Length (line) or axis offset at which the element is relaxed [m];
        None: the initial configuration.
    Other parameters as :func:`.spring_damper.add`.
    """
    row = builder.new_row(TYPE, name, body_i, point_i, body_j, point_j, frame=frame, axes=axes, ground=ground)
    line = along == "line"
    a = 0 if line else checks.axis_index(f"{name}.along", along)
    row["line"] = 1 if line else 0
    row["axis"] = a
    row["k_curve"] = builder.curve_ref(f"{name}.stiffness_curve", stiffness_curve)
    row["k"] = _p.non_negative(f"{name}.stiffness", stiffness, "N/m")
    if row["k"] == 0.0 and row["k_curve"] < 0:
        raise _p.ParameterError(f"{name}.stiffness", stiffness, "> 0 or a stiffness_curve", "N/m")
    c = builder.curve_ref(f"{name}.damping_curve", damping_curve)
    if c >= 0:
        xa, ya, mode = builder.curve_data(c)
        if mode != _curves.EXTRAPOLATION["linear"] or not _curves.is_non_decreasing_through_origin(xa, ya, mode):
            raise _p.ParameterError(f"{name}.damping_curve", damping_curve, "strictly increasing through (0, 0) "
                                    "with linear extrapolation (the series damper law is inverted)")
        ix, iy = _curves.invert(xa, ya, f"{name}.damping_curve")
        row["c_inverse"] = builder.add_curve(ix, iy)
        row["c"] = 0.0 if damping is None else _p.non_negative(f"{name}.damping", damping, "N s/m")
    else:
        row["c_inverse"] = -1
        row["c"] = _p.positive(f"{name}.damping", damping, "N s/m")
    strokes = tuple(stroke)
    if len(strokes) != 2:
        raise _p.ParameterError(f"{name}.stroke", stroke, "(compression, extension)", "m")
    row["stroke_neg"] = checks.clearance(f"{name}.stroke[0]", strokes[0])
    row["stroke_pos"] = checks.clearance(f"{name}.stroke[1]", strokes[1])
    row["k_stop"] = _p.non_negative(f"{name}.stop_stiffness", stop_stiffness, "N/m")
    row["stop_curve"] = builder.curve_ref(f"{name}.stop_curve", stop_curve)
    column = L0 if line else L0 + a
    relax = ()
    if free_length is None:
        relax = ((column, 2),)
    else:
        row.floats[column] = _p.finite(f"{name}.free_length", free_length, "m")
    return builder.append_row(row, relax=relax)


def add_yaw_damper(builder, name, body_i, point_i, body_j, point_j, *, series_stiffness, damping=None,
                   damping_curve=None, stroke, stop_stiffness, stop_curve=None, free_length=None,
                   ground="fixed") -> str:
    """Add a yaw damper: series stiffness + (nonlinear) damper along the line + end stops.

    A series spring-damper (:func:`add`) along the line between the points;
    ``stroke`` = (compression, extension) [m] before the end stops of
    stiffness ``stop_stiffness`` [N/m] (and/or ``stop_curve``).
    """
    return add(builder, name, body_i, point_i, body_j, point_j, stiffness=series_stiffness, damping=damping,
               damping_curve=damping_curve, along="line", stroke=stroke, stop_stiffness=stop_stiffness,
               stop_curve=stop_curve, free_length=free_length, ground=ground)
