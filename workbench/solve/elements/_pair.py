"""Shared pieces of the inter-vehicle element types: car-end frames, wrench application, tabulated laws.

The inter-vehicle kernels (``workbench.coupling``'s "Kernel interface")
take the global positions and velocities of the two attachment points, the
bodies' global angular velocities and their car-end frames (body -> global,
row-major, x forward along the train, y left, z up) and return the force F1
on car 1 at its point and the couples M1 (about P1) and M2 (about P2); car 2
gets -F1 at P2. In the engine car 1 is body i, car 2 body j, and the points
come from :func:`..kinematics.attach_local` (reference frame body i, identity
axes: the element axes are unused).

Car-end frame: a vehicle that runs reversed in the train (body x pointing
backwards along the train) is passed as ``R diag(-1, -1, 1)``; the int
columns ``*_FLIP_I``, ``*_FLIP_J`` say which body is reversed.

Newton's third law holds by construction: :func:`apply_wrench` adds F1 at
P1 and M1 to body i, -F1 at P2 and M2 to body j, and the kernels satisfy
``M1 + M2 + (P1 - P2) x F1 = 0``. The power the wrench delivers to the two
bodies is ``F1 . (v1 - v2) + M1 . w1 + M2 . w2`` (returned, for the energy
books of the element types).

Tabulated laws: a :class:`workbench.coupling.Characteristic` (first slope
below 0, the table, the end-stop slope beyond the last point) is exactly an
engine curve with linear extrapolation and one extra node beyond the table
(:func:`characteristic_curve`), so its lookup and its energy ``V(x) =
int_0^x f`` come from :mod:`..curves` (exact for the piecewise-linear law).
"""

from __future__ import annotations

import numpy as np

from ... import params as _p
from ...coupling.characteristic import Characteristic, RestraintCurve
from ...kernels import get as _kernel
from ...ltd.curves import DraftGearCurve
from .._jit import hot, inline
from ..curves import curve_energy, curve_value
from ..kinematics import add_force, add_moment, attach_local
from ..layout import BODY_I, BODY_J, K_OMG

#: distance beyond the last table point of the extra curve node that carries the end-stop slope [m]
#: (any positive value gives the same law: the curve is linear beyond its last node)
STOP_NODE_SPAN = 1.0
N_PAIR_SCRATCH = 6   # columns of Work.pair (the longest kernel array output: 6 deflections)
N_PAIR_ROWS = 6      # rows of Work.pair (most array outputs of one kernel pair: q, qdot, F1, M1, M2)
#: the run scratch every inter-vehicle type shares (evaluate argument "W.pair")
WORK_ARRAYS = (("pair", "np.ndarray", "(N_PAIR_ROWS, N_PAIR_SCRATCH) array outputs of the inter-vehicle kernels"),)


def work_arrays(S) -> dict:
    return {"pair": np.zeros((N_PAIR_ROWS, N_PAIR_SCRATCH))}

_gap_deflection = _kernel("coupler_gap_deflection").function
_pair_force = _kernel("coupler_pair_force").function


@inline
def car_end_frame(R, b, flip):
    """The 9 entries (row-major) of body b's car-end frame: R, or R diag(-1, -1, 1) when flip != 0."""
    s = -1.0 if flip != 0 else 1.0
    return (R[b, 0, 0] * s, R[b, 0, 1] * s, R[b, 0, 2], R[b, 1, 0] * s, R[b, 1, 1] * s, R[b, 1, 2],
            R[b, 2, 0] * s, R[b, 2, 1] * s, R[b, 2, 2])


@inline
def pair_kinematics(it, ft, e, kin, R, TT, flip):
    """The 36 leading inputs of the inter-vehicle kernels for element e (in registers, no scratch).

    P1, P2 and their velocities v1, v2 (global, :func:`..kinematics.attach_local`), the global angular
    velocities w1, w2 of body i and body j, and their car-end frames (row-major; ``flip`` is the first of
    the element's two int columns of reversal flags).
    """
    (p1x, p1y, p1z, v1x, v1y, v1z, p2x, p2y, p2z, v2x, v2y, v2z, _wx, _wy, _wz,
     _e00, _e01, _e02, _e10, _e11, _e12, _e20, _e21, _e22) = attach_local(it, ft, e, kin, R, TT)
    bi = it[e, BODY_I]
    bj = it[e, BODY_J]
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = car_end_frame(R, bi, it[e, flip])
    b00, b01, b02, b10, b11, b12, b20, b21, b22 = car_end_frame(R, bj, it[e, flip + 1])
    return (p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z,
            kin[bi, K_OMG], kin[bi, K_OMG + 1], kin[bi, K_OMG + 2], kin[bj, K_OMG], kin[bj, K_OMG + 1],
            kin[bj, K_OMG + 2], a00, a01, a02, a10, a11, a12, a20, a21, a22, b00, b01, b02, b10, b11, b12, b20,
            b21, b22)


@inline
def apply_wrench(kin, bi, bj, f, m1, m2, p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z):
    """F1 = f at P1 and the couple m1 on body i, -f at P2 and m2 on body j; power into the bodies [W]."""
    add_force(kin, bi, f[0], f[1], f[2], p1x, p1y, p1z)
    add_moment(kin, bi, m1[0], m1[1], m1[2])
    add_force(kin, bj, -f[0], -f[1], -f[2], p2x, p2y, p2z)
    add_moment(kin, bj, m2[0], m2[1], m2[2])
    return (f[0] * (v1x - v2x) + m1[0] * kin[bi, K_OMG] + m2[0] * kin[bj, K_OMG]
            + (f[1] * (v1y - v2y) + m1[1] * kin[bi, K_OMG + 1] + m2[1] * kin[bj, K_OMG + 1])
            + (f[2] * (v1z - v2z) + m1[2] * kin[bi, K_OMG + 2] + m2[2] * kin[bj, K_OMG + 2]))


def characteristic_curve(builder, characteristic, what: str) -> int:
    """Engine curve id of a coupling Characteristic (same law below 0, on the table and on the end stop)."""
    if not isinstance(characteristic, Characteristic):
        raise _p.ParameterError(what, type(characteristic).__name__, "a workbench.coupling.Characteristic")
    xs, fs, k_stop = characteristic.arrays()
    x = np.append(xs, xs[-1] + STOP_NODE_SPAN)
    y = np.append(fs, fs[-1] + k_stop * STOP_NODE_SPAN)
    return builder.add_curve(x, y, "linear")


def flip_code(what: str, value) -> int:
    """0 (body x along the train) or 1 (reversed) from a bool."""
    if not isinstance(value, (bool, np.bool_)):
        raise _p.ParameterError(what, value, "True (the body's x axis points backwards along the train) or False")
    return int(bool(value))


def draft_gear_curves(builder, gear, what: str) -> tuple:
    """Engine curve ids (loading f_l, unloading f_u, mean f_m = (f_l + f_u) / 2) of a DraftGearCurve.

    All three over the stroke magnitude s in [0, travel], held beyond it (the
    end stop is added by :func:`draft_gear_law`); f_m on the union of the two
    tables' points, where it is exactly piecewise linear (its integral is the
    gear's elastic energy, see :func:`draft_gear_law`).
    """
    if not isinstance(gear, DraftGearCurve):
        raise _p.ParameterError(what, type(gear).__name__, "a workbench.ltd.curves.DraftGearCurve")
    xs = np.union1d(gear.stroke_load, gear.stroke_unload)
    fm = 0.5 * (np.interp(xs, gear.stroke_load, gear.force_load) + np.interp(xs, gear.stroke_unload,
                                                                               gear.force_unload))
    return (builder.add_curve(gear.stroke_load, gear.force_load, "clamp"),
            builder.add_curve(gear.stroke_unload, gear.force_unload, "clamp"),
            builder.add_curve(xs, fm, "clamp"))


def restraint_curve(builder, restraint, what: str) -> int:
    """Engine curve id of a coupling RestraintCurve: odd, zero within the free play, end-stop slope beyond."""
    if not isinstance(restraint, RestraintCurve):
        raise _p.ParameterError(what, type(restraint).__name__, "a workbench.coupling.RestraintCurve")
    xs, fs, k_stop, free = restraint.arrays()
    x = np.append(xs, xs[-1] + STOP_NODE_SPAN) + free
    y = np.append(fs, fs[-1] + k_stop * STOP_NODE_SPAN)
    if free > 0.0:
        xx = np.concatenate([-x[::-1], x])
        yy = np.concatenate([-y[::-1], y])
    else:  # x[0] = 0: one node at the origin
        xx = np.concatenate([-x[:0:-1], x])
        yy = np.concatenate([-y[:0:-1], y])
    return builder.add_curve(xx, yy, "linear")


@hot
def draft_gear_law(nodes, index, g0, c_load, c_unload, c_mean, d, dd, slack, travel, ev, k_stop):
    """Draft-gear (pair) force with slack: (F [N], > 0 tension; elastic energy [J]; dissipated power [W]).

    ``c_load, c_unload, c_mean``: the curve ids of :func:`draft_gear_curves`. The
    force is the generated ``coupler_pair_force`` (freight paper eq. 5, the
    continuous ramp of derivations/draft_gear.py) with f_l, f_u looked up at
    min(s, travel). Energy books: the gear stores ``V = int_0^s f_m`` (plus
    the end stop ``f_m(x_max) (s - x_max) + k_stop (s - x_max)^2 / 2``
    beyond the travel), f_m = (f_l + f_u) / 2, and dissipates ``(F_g - f_m)
    ds/dt = (f_l - f_u) / 2 lam ds/dt >= 0`` (lam has the sign of ds/dt):
    loading above the mean curve puts energy into the hysteresis, unloading
    below it takes it out, so the loop's area is what a cycle dissipates.
    """
    dx, dv = _gap_deflection(d, dd, slack)
    s = abs(dx)
    sc = min(s, travel)
    f_l, _k = curve_value(nodes, index, c_load, sc)
    f_u, _k = curve_value(nodes, index, c_unload, sc)
    force = _pair_force(d, dd, f_l, f_u, slack, travel, ev, k_stop)
    f_m, energy = curve_energy(nodes, index, g0, c_mean, sc)
    f_el = f_m
    if s > travel:
        over = s - travel
        energy += f_m * over + 0.5 * k_stop * over * over
        f_el += k_stop * over
    sdot = dv if dx >= 0.0 else -dv
    # F dd is the power into the gear (dd = dv outside the slack, F = 0 inside it)
    diss = force * dd - f_el * sdot
    return force, energy, diss
