"""Semi-permanent centre coupler: a massless bar between two pivots, draw gears, restraints at the buffer beams.

    car 1 (ahead, body i)  pivot P1 o==========  bar, length L0  ==========o P2 pivot  car 2 (behind, body j)
                                  |<- l_bb ->| buffer beam 1   buffer beam 2 |<- l_bb ->|
    q = (d_ax, u_y1, u_z1, u_y2, u_z2): draw-gear extension |P2 - P1| - L0 [m] and the bar's offsets at the
        two buffer beams (l_bb n . y_k, l_bb n . z_k) [m]

The law and the kernels are those of ``derivations/centre_coupler.py``
(Brabie & Andersson 2009, sec. 3.4.1, Figs 16-17): deflection kernel
``centre_coupler_deflections`` -> laws -> ``centre_coupler_force`` (virtual
work: forces and moments balance exactly). Laws, as
``workbench.coupling.evaluate.centre_coupler``:

* axial: both draw gears in series, the draft-gear law with hysteresis and
  end stop (``coupler_pair_force``, zero slack; :func:`._pair.draft_gear_law`);
* lateral at each buffer beam: the restraint curve (free play, then the
  deformation stages and the metallic contact; Std / R1 / R2) plus the
  lateral damper ``c_lat du_y/dt``;
* vertical at each buffer beam: the vertical restraint curve.

Energy: draw gears as :func:`._pair.draft_gear_law` (mean curve stored,
the hysteresis dissipated); restraints ``int_0^u R``; dissipated also
``c_lat (du_y1/dt^2 + du_y2/dt^2)``.

Outputs: ``force_N`` (axial, > 0 tension), ``d_ax_m``, ``u_y1_m``, ``u_z1_m``,
``u_y2_m``, ``u_z2_m``, ``lateral_1_N``, ``lateral_2_N`` (restraint + damper at each beam).
"""

from __future__ import annotations

from ... import params as _p
from ...coupling.records import CentreCoupler
from ...kernels import get as _kernel
from .._jit import hot
from ..curves import curve_energy
from ..element_type import ElementType, float_columns, int_columns
from ..layout import ACTIVE, BODY_I, BODY_J, EPS_LENGTH, L0, OUT
from . import _pair
from ._pair import apply_wrench, draft_gear_law, pair_kinematics

_deflections = _kernel("centre_coupler_deflections").function
_force = _kernel("centre_coupler_force").function
_FORCE_PARAMS = tuple(p for p in _kernel("centre_coupler_force").params if p not in ("L0", "eps"))
_GEAR_PARAMS = ("x_max", "ev", "k_stop")   # coupler_pair_force without the slack (zero here)
assert set(_GEAR_PARAMS) < set(_kernel("coupler_pair_force").params)

# reversal flags of car 1, car 2; draw-gear curves loading, unloading, mean; lateral and vertical restraint curves
INTS = int_columns(flip=2, gear=3, lateral=1, vertical=1)
# pivot to buffer beam l_bb [m] (kernel symbol; L0 = pivot-to-pivot length in the common column L0[0]),
# draw-gear travel x_max [m], switch velocity ev [m/s], end stop k_stop [N/m], lateral damper at each beam [N s/m]
FLOATS = float_columns(**{name: 1 for name in _FORCE_PARAMS + _GEAR_PARAMS}, c_lat=1)
CC_FLIP, CC_GEAR, CC_LAT, CC_VERT = INTS["flip"], INTS["gear"], INTS["lateral"], INTS["vertical"]
CC_LBB, CC_TRAVEL, CC_EV, CC_KSTOP, CC_CLAT = (FLOATS[n] for n in ("l_bb", "x_max", "ev", "k_stop", "c_lat"))
OUTPUTS = ("force_N", "d_ax_m", "u_y1_m", "u_z1_m", "u_y2_m", "u_z2_m", "lateral_1_N", "lateral_2_N")
TYPE = ElementType("centre_coupler", "cc", __name__, INTS, FLOATS, OUTPUTS, parameters={"lateral_damping": CC_CLAT},
                   evaluate_args=("W.pair",), work_arrays=_pair.WORK_ARRAYS, make_work_arrays=_pair.work_arrays)


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, sc):
    """Forces of every centre coupler; returns (elastic energy [J], dissipated power [W], support power [W])."""
    energy = 0.0
    diss = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            for k in range(8):
                eout[o + k] = 0.0
            continue
        bi = it[e, BODY_I]
        bj = it[e, BODY_J]
        (p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
         a00, a01, a02, a10, a11, a12, a20, a21, a22,
         b00, b01, b02, b10, b11, b12, b20, b21, b22) = pair_kinematics(it, ft, e, kin, R, TT, CC_FLIP)
        length = ft[e, L0]
        lbb = ft[e, CC_LBB]
        q = sc[0]
        qd = sc[1]
        _deflections(p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
                     a00, a01, a02, a10, a11, a12, a20, a21, a22, b00, b01, b02, b10, b11, b12, b20, b21, b22,
                     length, lbb, EPS_LENGTH, q, qd)
        s_ax, v_ax, p_ax = draft_gear_law(nodes, index, g0, it[e, CC_GEAR], it[e, CC_GEAR + 1], it[e, CC_GEAR + 2],
                                          q[0], qd[0], 0.0, ft[e, CC_TRAVEL], ft[e, CC_EV], ft[e, CC_KSTOP])
        energy += v_ax
        diss += p_ax
        c_lat = ft[e, CC_CLAT]
        r_y1, v1 = curve_energy(nodes, index, g0, it[e, CC_LAT], q[1])
        r_z1, v2 = curve_energy(nodes, index, g0, it[e, CC_VERT], q[2])
        r_y2, v3 = curve_energy(nodes, index, g0, it[e, CC_LAT], q[3])
        r_z2, v4 = curve_energy(nodes, index, g0, it[e, CC_VERT], q[4])
        energy += v1 + v2 + v3 + v4
        q_y1 = r_y1 + c_lat * qd[1]
        q_y2 = r_y2 + c_lat * qd[3]
        diss += c_lat * (qd[1] * qd[1] + qd[3] * qd[3])
        f1v = sc[2]
        m1v = sc[3]
        m2v = sc[4]
        _force(p1x, p1y, p1z, p2x, p2y, p2z, a00, a01, a02, a10, a11, a12, a20, a21, a22, b00, b01, b02, b10, b11,
               b12, b20, b21, b22, s_ax, q_y1, r_z1, q_y2, r_z2, length, lbb, EPS_LENGTH, f1v, m1v, m2v)
        apply_wrench(kin, bi, bj, f1v, m1v, m2v, p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x,
                     v2y, v2z)
        eout[o] = s_ax
        for k in range(5):
            eout[o + 1 + k] = q[k]
        eout[o + 6] = q_y1
        eout[o + 7] = q_y2
    return energy, diss, 0.0


def add(builder, name: str, body_1, point_1, body_2, point_2, *, coupler, reversed_1: bool = False,
        reversed_2: bool = False) -> str:
    """Add a semi-permanent centre coupler between the pivots ``point_1`` (car 1, ahead) and ``point_2`` (car 2).

    Parameters
    ----------
    name : str
        Unique element name; channels ``<name>_force_N``, ``_d_ax_m``, ``_u_y1_m`` ... ``_lateral_2_N``.
    body_1, body_2 : str
    point_1, point_2 : sequence of 3 float
        Pivots in the body frames [m], ``coupler.length`` apart in the coupled state.
    coupler : workbench.coupling.CentreCoupler
        It and its draw gear carry the kernels' parameters by name.
    reversed_1, reversed_2 : bool
        The body's x axis points backwards along the train.
    """
    if not isinstance(coupler, CentreCoupler):
        raise _p.ParameterError(f"{name}.coupler", type(coupler).__name__, "a workbench.coupling.CentreCoupler")
    row = builder.new_row(TYPE, name, body_1, point_1, body_2, point_2)
    row["flip"] = (_pair.flip_code(f"{name}.reversed_1", reversed_1),
                   _pair.flip_code(f"{name}.reversed_2", reversed_2))
    row["gear"] = _pair.draft_gear_curves(builder, coupler.draw_gear, f"{name}.draw_gear")
    row["lateral"] = _pair.restraint_curve(builder, coupler.lateral, f"{name}.lateral")
    row["vertical"] = _pair.restraint_curve(builder, coupler.vertical, f"{name}.vertical")
    row["L0"] = (coupler.L0, 0.0, 0.0)
    row.fill(_FORCE_PARAMS, coupler)
    row.fill(_GEAR_PARAMS, coupler.draw_gear)
    row["c_lat"] = coupler.lateral_damping
    return builder.append_row(row)
