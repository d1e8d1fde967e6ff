"""RFC drawbar (no slack) or interlock coupler pair (with slack) between two wagons, yoke stops of eq. (7).

    car 1 (ahead, body i)  [gear]( P1 o========== bar, L0 ==========o P2 )[gear]  car 2 (behind, body j)
    q = (d_ax, gamma_y1, gamma_p1, gamma_y2, gamma_p2): extension |P2 - P1| - L0 [m], yaw and pitch of the bar
        at each tail in that car's axes [rad]

The law and the kernels are those of ``derivations/drawbar.py`` (freight
paper sec. 3.2.2 and eq. 7) and ``derivations/draft_gear.py`` (eq. 5):
``drawbar_deflections`` -> the draft-gear pair law with the coupling slack
(:func:`._pair.draft_gear_law`: ``coupler_gap_deflection`` and
``coupler_pair_force``) -> ``drawbar_force``, which adds the yoke stops
``T = l K_tr dz(gamma, gamma_free)`` (virtual work: forces and moments
balance exactly; the stops are the gradient of ``V = sum l K_tr dz^2 / 2``).

Energy: draft gears as :func:`._pair.draft_gear_law`; the stops' V from the
angles of ``drawbar_deflections``.

Outputs: ``force_N`` (axial, > 0 tension), ``d_ax_m``, ``yaw_1_rad``,
``pitch_1_rad``, ``yaw_2_rad``, ``pitch_2_rad``, ``stop_yaw_1_N_m`` ...
``stop_pitch_2_N_m`` (the four yoke-stop moments).
"""

from __future__ import annotations

from ... import params as _p
from ...coupling.records import Drawbar
from ...kernels import get as _kernel
from .._jit import hot
from ..element_type import ElementType, float_columns, int_columns
from ..layout import ACTIVE, BODY_I, BODY_J, EPS_LENGTH, L0, OUT
from . import _pair
from ._pair import apply_wrench, draft_gear_law, pair_kinematics

_deflections = _kernel("drawbar_deflections").function
_force = _kernel("drawbar_force").function
_FORCE_PARAMS = tuple(p for p in _kernel("drawbar_force").params if p not in ("L0", "eps"))
_GEAR_PARAMS = _kernel("coupler_pair_force").params

INTS = int_columns(flip=2, gear=3)   # reversal flags of car 1, car 2; draft-gear curves loading, unloading, mean
# the kernels' parameters by their symbol names (L0 = tail-to-tail length in the common column L0[0]):
# lever l_bar [m], yoke-stop stiffness K_tr [N/rad], free yaw and pitch gamma_yaw, gamma_pitch [rad];
# slack g [m], draft-gear travel x_max [m], switch velocity ev [m/s], end stop k_stop [N/m]
FLOATS = float_columns(**{name: 1 for name in _FORCE_PARAMS + _GEAR_PARAMS})
DB_FLIP, DB_GEAR = INTS["flip"], INTS["gear"]
DB_LBAR, DB_KTR, DB_FREE = FLOATS["l_bar"], FLOATS["K_tr"], FLOATS["gamma_yaw"]
DB_SLACK, DB_TRAVEL, DB_EV, DB_KSTOP = FLOATS["g"], FLOATS["x_max"], FLOATS["ev"], FLOATS["k_stop"]
assert FLOATS["gamma_pitch"] == DB_FREE + 1   # the loop reads the free pitch next to the free yaw
OUTPUTS = ("force_N", "d_ax_m", "yaw_1_rad", "pitch_1_rad", "yaw_2_rad", "pitch_2_rad", "stop_yaw_1_N_m",
           "stop_pitch_1_N_m", "stop_yaw_2_N_m", "stop_pitch_2_N_m")
TYPE = ElementType("drawbar", "db", __name__, INTS, FLOATS, OUTPUTS, parameters={"K_tr": DB_KTR, "slack": DB_SLACK},
                   evaluate_args=("W.pair",), work_arrays=_pair.WORK_ARRAYS, make_work_arrays=_pair.work_arrays)


@hot
def _dead_band(s, a):
    if s > a:
        return s - a
    if s < -a:
        return s + a
    return 0.0


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, sc):
    """Forces of every drawbar; returns (elastic energy [J], dissipated power [W], support power [W])."""
    energy = 0.0
    diss = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            for k in range(10):
                eout[o + k] = 0.0
            continue
        bi = it[e, BODY_I]
        bj = it[e, BODY_J]
        (p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
         a00, a01, a02, a10, a11, a12, a20, a21, a22,
         b00, b01, b02, b10, b11, b12, b20, b21, b22) = pair_kinematics(it, ft, e, kin, R, TT, DB_FLIP)
        length = ft[e, L0]
        lever = ft[e, DB_LBAR]
        q = sc[0]
        qd = sc[1]
        _deflections(p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, w1x, w1y, w1z, w2x, w2y, w2z,
                     a00, a01, a02, a10, a11, a12, a20, a21, a22, b00, b01, b02, b10, b11, b12, b20, b21, b22,
                     length, EPS_LENGTH, q, qd)
        s_ax, v_ax, p_ax = draft_gear_law(nodes, index, g0, it[e, DB_GEAR], it[e, DB_GEAR + 1], it[e, DB_GEAR + 2],
                                          q[0], qd[0], ft[e, DB_SLACK], ft[e, DB_TRAVEL], ft[e, DB_EV],
                                          ft[e, DB_KSTOP])
        energy += v_ax
        diss += p_ax
        ktr = ft[e, DB_KTR]
        g_yaw = ft[e, DB_FREE]
        g_pitch = ft[e, DB_FREE + 1]
        for k in range(4):
            dz = _dead_band(q[1 + k], g_yaw if k % 2 == 0 else g_pitch)
            energy += 0.5 * lever * ktr * dz * dz
        f1v = sc[2]
        m1v = sc[3]
        m2v = sc[4]
        t_y1, t_p1, t_y2, t_p2 = _force(p1x, p1y, p1z, p2x, p2y, p2z, a00, a01, a02, a10, a11, a12, a20, a21, a22,
                                        b00, b01, b02, b10, b11, b12, b20, b21, b22, s_ax, length, lever, ktr,
                                        g_yaw, g_pitch, EPS_LENGTH, f1v, m1v, m2v)
        apply_wrench(kin, bi, bj, f1v, m1v, m2v, p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x,
                     v2y, v2z)
        eout[o] = s_ax
        for k in range(5):
            eout[o + 1 + k] = q[k]
        eout[o + 6] = t_y1
        eout[o + 7] = t_p1
        eout[o + 8] = t_y2
        eout[o + 9] = t_p2
    return energy, diss, 0.0


def add(builder, name: str, body_1, point_1, body_2, point_2, *, drawbar, reversed_1: bool = False,
        reversed_2: bool = False) -> str:
    """Add a drawbar / interlock coupler between the tail centres ``point_1`` (car 1, ahead) and ``point_2``.

    Parameters
    ----------
    name : str
        Unique element name; channels ``<name>_force_N``, ``_d_ax_m``, ``_yaw_1_rad`` ... ``_stop_pitch_2_N_m``.
    body_1, body_2 : str
    point_1, point_2 : sequence of 3 float
        Centres of the spherical tails (pin holes) in the body frames [m], ``drawbar.length`` apart coupled.
    drawbar : workbench.coupling.Drawbar
        It and its draft gears carry the kernels' parameters by name.
    reversed_1, reversed_2 : bool
        The body's x axis points backwards along the train.
    """
    if not isinstance(drawbar, Drawbar):
        raise _p.ParameterError(f"{name}.drawbar", type(drawbar).__name__, "a workbench.coupling.Drawbar")
    row = builder.new_row(TYPE, name, body_1, point_1, body_2, point_2)
    row["flip"] = (_pair.flip_code(f"{name}.reversed_1", reversed_1),
                   _pair.flip_code(f"{name}.reversed_2", reversed_2))
    row["gear"] = _pair.draft_gear_curves(builder, drawbar.draft_gears, f"{name}.draft_gears")
    row["L0"] = (drawbar.L0, 0.0, 0.0)
    row.fill(_FORCE_PARAMS, drawbar)
    row["g"] = drawbar.g
    row.fill(_GEAR_PARAMS, drawbar.draft_gears, skip=("g",))
    return builder.append_row(row)
