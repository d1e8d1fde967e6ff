"""Buffer pair: two side buffers in series between two car ends, compression only, one internal state x2.

    car 1 (ahead, body i)  A1 o==[ buffer 1 ]=|flat| (convex)=[ buffer 2 ]==o A2  car 2 (behind, body j)
                           delta = x1 + x2 (overlap of the undeformed heads along the flat head's normal)
                           N = f1(x1) + c1 dx1/dt = f2(x2) + c2 dx2/dt >= 0;   state: x2 [m]

The law and the kernels are those of ``derivations/buffer_pair.py``
(rebuilt after Cheli & Melzi / Santelia et al. 2025; read its docstring for
the head geometry, the contact point Q that follows the cars' yaw and shift,
the friction between the heads and the moment M_b): overlap kernel
``buffer_pair_<arrangement>_overlap`` -> f1(delta - x2), f2(x2) (tabulated
:class:`workbench.coupling.Characteristic` laws stored as engine curves)
-> ``buffer_pair_<arrangement>_force``, which returns the force F1 on car 1
at A1, the couples M1 (about A1), M2 (about A2) and dx2/dt, the paper's
first-order equation from Newton's third law between the two buffers:

    in contact:  dx2/dt = (f1 - f2 + c1 ddelta) / (c1 + c2)
    apart:       dx2/dt = -f2 / c2      (buffer 2 relaxes through its damper: the "reset", continuous)

``flat_convex`` (flat head on car 1) is the left pair of a UIC gap,
``convex_flat`` the right pair. A1, A2 are the buffer mounting points on
the headstocks (body frames), L1, L2 the buffers' free lengths.

Energy
------
Elastic energy ``V = V1(max(x1, 0)) + V2(x2)``, ``V_k(x) = int_0^x f_k``,
x1 = delta - x2 (continuous in every state: at first contact x1 = 0; when
the heads part with x1 > 0 the formula keeps V continuous). The dissipated
power is the balance ``-P - dV/dt`` with P the power of the wrench on the
two bodies (``F1 . (v1 - v2) + M1 . w1 + M2 . w2``) and ``dV/dt = f1(x1)
dx1/dt [x1 > 0] + f2(x2) dx2/dt``. In contact it equals ``c1 (dx1/dt)^2 +
c2 (dx2/dt)^2`` plus the friction power between the heads (>= 0); apart
with x1 <= 0 it is ``f2^2 / c2`` (>= 0); apart with x1 > 0 because the
heads separate faster than the buffers relax it is >= ``f1^2 / c1 + f2^2 /
c2`` (dx1/dt < -f1 / c1 there). Only a convex head that has slid off the
flat plate (buffer override, |u| > b_h or |w| > h_h) while the heads still
overlap can make it negative: the model does not describe that state (the
kernel's force is zero there, and V1 of the implied x1 has no force).

Outputs: ``force_N`` (normal force N >= 0, never tensile), ``friction_force_N``
(|T|), ``overlap_m`` (delta), ``x1_m`` (buffer on car 1), ``x2_m`` (buffer on
car 2, the state), ``contact`` (1 in contact, else 0).
"""

from __future__ import annotations

from ... import params as _p
from ...coupling.records import BufferPair
from ...kernels import get as _kernel
from .._jit import hot
from ..curves import curve_energy
from ..element_type import ElementType, float_columns, int_columns
from ..layout import ACTIVE, BODY_I, BODY_J, OUT, STATE
from . import _pair
from ._pair import apply_wrench, pair_kinematics

_overlap_fc = _kernel("buffer_pair_flat_convex_overlap").function
_force_fc = _kernel("buffer_pair_flat_convex_force").function
_overlap_cf = _kernel("buffer_pair_convex_flat_overlap").function
_force_cf = _kernel("buffer_pair_convex_flat_force").function

# arrangement 0 flat head on car 1 (flat_convex), 1 convex_flat; reversal flags of car 1, car 2; curve ids of
# f1(x1), f2(x2) [N vs m]
INTS = int_columns(arrangement=1, flip=2, curve=2)
# buffer dampings c1, c2 [N s/m], then the force kernel's parameters by their symbol names: free lengths
# L1, L2 [m], convex head radius R_h [m], flat head half width b_h and half height h_h [m], head friction mu [-],
# friction regularisation velocity v_eps [m/s]
FLOATS = float_columns(c=2, **{name: 1 for name in _kernel("buffer_pair_flat_convex_force").params})
BP_ARR, BP_FLIP, BP_CURVE = INTS["arrangement"], INTS["flip"], INTS["curve"]
BP_C, BP_L, BP_RH, BP_BH, BP_HH, BP_MU, BP_VEPS = (FLOATS[n] for n in ("c", "L1", "R_h", "b_h", "h_h", "mu",
                                                                       "v_eps"))
OUTPUTS = ("force_N", "friction_force_N", "overlap_m", "x1_m", "x2_m", "contact")
ARRANGEMENT_CODES = {"flat_convex": 0, "convex_flat": 1}
TYPE = ElementType("buffer_pair", "bp", __name__, INTS, FLOATS, OUTPUTS, n_states=1,
                   parameters={"damping_1": BP_C, "damping_2": BP_C + 1, "friction": BP_MU},
                   evaluate_args=("W.pair",), work_arrays=_pair.WORK_ARRAYS, make_work_arrays=_pair.work_arrays)
assert FLOATS["L2"] == BP_L + 1 and _kernel("buffer_pair_convex_flat_force").params == \
    _kernel("buffer_pair_flat_convex_force").params   # the loop reads L2 next to L1; one column set for both


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, sc):
    """Forces of every buffer pair, dx2/dt into dy; returns (elastic energy [J], dissipated power [W],
    support power [W])."""
    energy = 0.0
    diss = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        js = it[e, STATE]
        x2 = y[js]
        c2c = it[e, BP_CURVE + 1]
        c1 = ft[e, BP_C]
        c2 = ft[e, BP_C + 1]
        if ft[e, ACTIVE] == 0.0:
            # switched off: no contact, buffer 2 still relaxes through its damper
            f2, v2 = curve_energy(nodes, index, g0, c2c, x2)
            energy += v2
            dy[js] = -f2 / c2
            diss += f2 * f2 / c2
            eout[o] = 0.0
            eout[o + 1] = 0.0
            eout[o + 2] = 0.0
            eout[o + 3] = 0.0
            eout[o + 4] = x2
            eout[o + 5] = 0.0
            continue
        bi = it[e, BODY_I]
        bj = it[e, BODY_J]
        (p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
         a00, a01, a02, a10, a11, a12, a20, a21, a22,
         b00, b01, b02, b10, b11, b12, b20, b21, b22) = pair_kinematics(it, ft, e, kin, R, TT, BP_FLIP)
        l1 = ft[e, BP_L]
        l2 = ft[e, BP_L + 1]
        rh = ft[e, BP_RH]
        flat_on_1 = it[e, BP_ARR] == 0
        if flat_on_1:
            delta, ddelta, _u, _w = _overlap_fc(p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z,
                                                w1x, w1y, w1z, w2x, w2y, w2z, a00, a01, a02, a10, a11, a12, a20,
                                                a21, a22, b00, b01, b02, b10, b11, b12, b20, b21, b22, l1, l2, rh)
        else:
            delta, ddelta, _u, _w = _overlap_cf(p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z,
                                                w1x, w1y, w1z, w2x, w2y, w2z, a00, a01, a02, a10, a11, a12, a20,
                                                a21, a22, b00, b01, b02, b10, b11, b12, b20, b21, b22, l1, l2, rh)
        x1 = delta - x2
        f1, v1 = curve_energy(nodes, index, g0, it[e, BP_CURVE], x1)
        f2, v2 = curve_energy(nodes, index, g0, c2c, x2)
        f1v = sc[0]
        m1v = sc[1]
        m2v = sc[2]
        qv = sc[3]
        if flat_on_1:
            x2dot, normal, fric, delta, contact = _force_fc(
                p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
                a00, a01, a02, a10, a11, a12, a20, a21, a22, b00, b01, b02, b10, b11, b12, b20, b21, b22,
                x2, f1, f2, c1, c2, l1, l2, rh, ft[e, BP_BH], ft[e, BP_HH], ft[e, BP_MU], ft[e, BP_VEPS],
                f1v, m1v, m2v, qv)
        else:
            x2dot, normal, fric, delta, contact = _force_cf(
                p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
                a00, a01, a02, a10, a11, a12, a20, a21, a22, b00, b01, b02, b10, b11, b12, b20, b21, b22,
                x2, f1, f2, c1, c2, l1, l2, rh, ft[e, BP_BH], ft[e, BP_HH], ft[e, BP_MU], ft[e, BP_VEPS],
                f1v, m1v, m2v, qv)
        dy[js] = x2dot
        power = apply_wrench(kin, bi, bj, f1v, m1v, m2v, p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x,
                     v2y, v2z)
        dvdt = f2 * x2dot
        energy += v2
        if x1 > 0.0:
            energy += v1
            dvdt += f1 * (ddelta - x2dot)
        diss += -power - dvdt
        eout[o] = normal
        eout[o + 1] = fric
        eout[o + 2] = delta
        eout[o + 3] = x1
        eout[o + 4] = x2
        eout[o + 5] = contact
    return energy, diss, 0.0


def add(builder, name: str, body_1, point_1, body_2, point_2, *, pair, reversed_1: bool = False,
        reversed_2: bool = False, x2_initial: float = 0.0) -> str:
    """Add a buffer pair between the buffer mountings ``point_1`` (car 1, ahead) and ``point_2`` (car 2, behind).

    Parameters
    ----------
    name : str
        Unique element name; channels ``<name>_force_N``, ``_friction_force_N``, ``_overlap_m``,
        ``_x1_m``, ``_x2_m``, ``_contact``.
    body_1, body_2 : str
        Car 1 (ahead) and car 2 (behind) bodies.
    point_1, point_2 : sequence of 3 float
        Buffer mounting points on the headstocks, body frames [m]
        (:meth:`workbench.coupling.ScrewCouplingSet.points`).
    pair : workbench.coupling.BufferPair
        The two buffers, the heads and the arrangement; it carries the force kernel's parameters by name.
    reversed_1, reversed_2 : bool
        The body's x axis points backwards along the train (car-end frame R diag(-1, -1, 1)).
    x2_initial : float
        Initial deformation of buffer 2, the internal state [m] (the static value for a preloaded start).
    """
    if not isinstance(pair, BufferPair):
        raise _p.ParameterError(f"{name}.pair", type(pair).__name__, "a workbench.coupling.BufferPair")
    row = builder.new_row(TYPE, name, body_1, point_1, body_2, point_2)
    row["arrangement"] = ARRANGEMENT_CODES[pair.arrangement]
    row["flip"] = (_pair.flip_code(f"{name}.reversed_1", reversed_1),
                   _pair.flip_code(f"{name}.reversed_2", reversed_2))
    row["curve"] = (_pair.characteristic_curve(builder, pair.ahead.characteristic, f"{name}.ahead.characteristic"),
                    _pair.characteristic_curve(builder, pair.behind.characteristic, f"{name}.behind.characteristic"))
    row["c"] = (pair.ahead.damping, pair.behind.damping)
    row.fill(_kernel(pair.kernel_names[1]).params, pair)
    x2 = _p.finite(f"{name}.x2_initial", x2_initial, "m")
    return builder.append_row(row, state0=(x2,))
