"""The overturning paper's inter-car coupler: a six-component bushing with a free yaw swing.

    car 1 (ahead, body i)  P1 o=[bushing]=o P2  car 2 (behind, body j)   P1 = P2 in the coupled state
    d = R1^T (P2 - P1) (car 1's car-end axes), R1^T R2 = Rz(psi) Ry(theta) Rx(phi)
    Q = (k_x d_x + c_x dd_x, k_y dz(d_y, y_free) + c_y dd_y, k_z d_z + c_z dd_z,
         k_roll phi, k_pitch theta, k_yaw dz(psi, psi_free))          dz: dead band of the free swing

The law and the kernel (``overturning_coupler_force``) are those of
``derivations/centre_coupler.py`` (Sun 2018, sec. 2: longitudinal 3e6 N/m,
vertical 40e6 N/m, roll and pitch 20e6 N m/rad, free yaw +-10 deg, then
lateral 40e6 N/m and yaw 20e6 N m/rad; the swing arm that turns the free
angle into a lateral free play is assumed in the data). The kernel's
wrench comes from virtual work on relative coordinates, so forces and
moments balance exactly and its elastic part is the exact gradient of V.

Energy: the kernel's ``V``; dissipated ``c_x dd_x^2 + c_y dd_y^2 + c_z
dd_z^2`` with ``dd = R1^T (v2 - v1 - w1 x (P2 - P1))``, the rate of d.

Outputs: ``force_N`` (longitudinal, > 0 tension: then the force on car 1
points along its -x1 axis, towards car 2), ``d_x_m``, ``d_y_m``, ``d_z_m``,
``roll_rad``, ``pitch_rad``, ``yaw_rad`` (car 2 relative to car 1).
"""

from __future__ import annotations

from ... import params as _p
from ...coupling.records import OverturningCoupler
from ...kernels import get as _kernel
from .._jit import hot
from ..element_type import ElementType, float_columns, int_columns
from ..layout import ACTIVE, BODY_I, BODY_J, OUT
from . import _pair
from ._pair import apply_wrench, pair_kinematics

_force = _kernel("overturning_coupler_force").function

INTS = int_columns(flip=2)   # reversal flags of car 1, car 2
# the kernel's parameters by their symbol names: k_x, k_y, k_z [N/m], k_roll, k_pitch, k_yaw [N m/rad],
# lateral free play y_free [m], free yaw psi_free [rad], c_x, c_y, c_z [N s/m]
FLOATS = float_columns(**{name: 1 for name in _kernel("overturning_coupler_force").params})
OC_FLIP = INTS["flip"]
OC_K, OC_YFREE, OC_PSIFREE, OC_C = FLOATS["k_x"], FLOATS["y_free"], FLOATS["psi_free"], FLOATS["c_x"]
assert FLOATS["k_yaw"] == OC_K + 5 and FLOATS["c_z"] == OC_C + 2   # the loop reads them in this order
OUTPUTS = ("force_N", "d_x_m", "d_y_m", "d_z_m", "roll_rad", "pitch_rad", "yaw_rad")
TYPE = ElementType("overturning_coupler", "oc", __name__, INTS, FLOATS, OUTPUTS,
                   parameters={n: FLOATS[n] for n in ("k_x", "k_y", "k_z", "k_roll", "k_pitch", "k_yaw", "c_x",
                                                       "c_y", "c_z")},
                   evaluate_args=("W.pair",), work_arrays=_pair.WORK_ARRAYS, make_work_arrays=_pair.work_arrays)


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, sc):
    """Forces of every overturning coupler; returns (elastic energy [J], dissipated power [W], support power [W])."""
    energy = 0.0
    diss = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            for k in range(7):
                eout[o + k] = 0.0
            continue
        bi = it[e, BODY_I]
        bj = it[e, BODY_J]
        (p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
         a00, a01, a02, a10, a11, a12, a20, a21, a22,
         b00, b01, b02, b10, b11, b12, b20, b21, b22) = pair_kinematics(it, ft, e, kin, R, TT, OC_FLIP)
        f1v = sc[0]
        m1v = sc[1]
        m2v = sc[2]
        d = sc[3]
        energy += _force(p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
                         a00, a01, a02, a10, a11, a12, a20, a21, a22, b00, b01, b02, b10, b11, b12, b20, b21, b22,
                         ft[e, OC_K], ft[e, OC_K + 1], ft[e, OC_K + 2], ft[e, OC_K + 3], ft[e, OC_K + 4],
                         ft[e, OC_K + 5], ft[e, OC_YFREE], ft[e, OC_PSIFREE], ft[e, OC_C], ft[e, OC_C + 1],
                         ft[e, OC_C + 2], f1v, m1v, m2v, d)
        # rate of d = R1^T (P2 - P1) in car 1's car-end axes
        rx, ry, rz = p2x - p1x, p2y - p1y, p2z - p1z
        ux = v2x - v1x - (w1y * rz - w1z * ry)
        uy = v2y - v1y - (w1z * rx - w1x * rz)
        uz = v2z - v1z - (w1x * ry - w1y * rx)
        ddx = a00 * ux + a10 * uy + a20 * uz
        ddy = a01 * ux + a11 * uy + a21 * uz
        ddz = a02 * ux + a12 * uy + a22 * uz
        diss += ft[e, OC_C] * ddx * ddx + ft[e, OC_C + 1] * ddy * ddy + ft[e, OC_C + 2] * ddz * ddz
        apply_wrench(kin, bi, bj, f1v, m1v, m2v, p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x,
                     v2y, v2z)
        eout[o] = -(a00 * f1v[0] + a10 * f1v[1] + a20 * f1v[2])
        for k in range(6):
            eout[o + 1 + k] = d[k]
    return energy, diss, 0.0


def add(builder, name: str, body_1, point_1, body_2, point_2, *, coupler, reversed_1: bool = False,
        reversed_2: bool = False) -> str:
    """Add the overturning paper's coupler between the coupling points of car 1 (ahead) and car 2 (behind).

    Parameters
    ----------
    name : str
        Unique element name; channels ``<name>_force_N``, ``_d_x_m`` ... ``_yaw_rad``.
    body_1, body_2 : str
    point_1, point_2 : sequence of 3 float
        Coupling points in the body frames [m] (coincident in the coupled state).
    coupler : workbench.coupling.OverturningCoupler
        It carries the kernel's parameters by name.
    reversed_1, reversed_2 : bool
        The body's x axis points backwards along the train.
    """
    if not isinstance(coupler, OverturningCoupler):
        raise _p.ParameterError(f"{name}.coupler", type(coupler).__name__, "a workbench.coupling.OverturningCoupler")
    row = builder.new_row(TYPE, name, body_1, point_1, body_2, point_2)
    row["flip"] = (_pair.flip_code(f"{name}.reversed_1", reversed_1),
                   _pair.flip_code(f"{name}.reversed_2", reversed_2))
    row.fill(_kernel("overturning_coupler_force").params, coupler)
    return builder.append_row(row)
