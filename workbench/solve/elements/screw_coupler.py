"""Screw coupler (traction gear) between two car ends: tension only, screw preload, limit load.

    car 1 (ahead, body i)  hook P1 o~~~~~~~~ chain + screw ~~~~~~~~o P2 hook  car 2 (behind, body j)
                           e = |P2 - P1| - L0                       L0: unstretched (tightened) length [m]
                           F = max(0, f_h(e) + c_h de/dt)  for e > 0, else 0 (slack: the chain never pushes)

The law and the kernels are those of ``derivations/screw_coupler.py``
(rebuilt after Cheli et al. / Santelia et al. 2025): elongation kernel
``screw_coupler_elongation`` -> tabulated f_h(e) (the draw gears and the
screw in series, a :class:`workbench.coupling.Characteristic` stored as an
engine curve) -> ``screw_coupler_force``. The force acts along the line
P1 -> P2, on car 1 towards car 2 (+F n at P1, -F n at P2): equal, opposite,
collinear, so forces and moments balance exactly.

The preload is in L0: tightened so that the coupler carries its preload
against the buffers at the static equilibrium on tangent track
(:func:`workbench.coupling.tighten_screw`); the builder takes L0.

Limit load: the output ``margin_N`` = F_lim - F; an output event on
``force_N`` rising through F_lim (``SystemBuilder.add_event(output=...)``)
records the time or switches the coupler off (a broken coupling).

Energy: ``V = int_0^e f_h`` for e > 0 (0 when slack); the bodies deliver
``F de/dt``; dissipated ``(F - f_h) de/dt`` (>= 0: the damper part
``c_h de/dt`` when F > 0, and ``-f_h de/dt`` with de/dt < -f_h / c_h when
the law's force would be negative and F is clamped to zero).

Outputs: ``force_N`` (F >= 0, tension), ``elongation_m`` (e),
``elongation_rate_m_per_s``, ``margin_N`` (F_lim - F).
"""

from __future__ import annotations

from ... import params as _p
from ...kernels import get as _kernel
from .._jit import hot
from ..curves import curve_energy
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import apply_line_force_local, attach_local
from ..layout import ACTIVE, EPS_LENGTH, L0, OUT
from . import _pair

_elongation = _kernel("screw_coupler_elongation").function
_force = _kernel("screw_coupler_force").function

INTS = int_columns(curve=1)   # curve id of f_h(e) [N vs m]
# the force kernel's parameters by their symbol names (L0 = screw length in the common column L0[0]):
# damping c_h [N s/m], limit load F_lim [N]
FLOATS = float_columns(**{name: 1 for name in _kernel("screw_coupler_force").params if name not in ("L0", "eps")})
SC_CURVE = INTS["curve"]
SC_C, SC_LIMIT = FLOATS["c_h"], FLOATS["F_lim"]
OUTPUTS = ("force_N", "elongation_m", "elongation_rate_m_per_s", "margin_N")
TYPE = ElementType("screw_coupler", "sc", __name__, INTS, FLOATS, OUTPUTS,
                   parameters={"screw_length": L0, "damping": SC_C, "limit_load": SC_LIMIT},
                   evaluate_args=("W.pair",), work_arrays=_pair.WORK_ARRAYS, make_work_arrays=_pair.work_arrays)


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, sc):
    """Forces of every screw coupler; returns (elastic energy [J], dissipated power [W], support power [W])."""
    energy = 0.0
    diss = 0.0
    work = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            eout[o] = 0.0
            eout[o + 1] = 0.0
            eout[o + 2] = 0.0
            eout[o + 3] = ft[e, SC_LIMIT]
            continue
        (p1x, p1y, p1z, v1x, v1y, v1z, p2x, p2y, p2z, v2x, v2y, v2z, _wx, _wy, _wz,
         _e00, _e01, _e02, _e10, _e11, _e12, _e20, _e21, _e22) = attach_local(it, ft, e, kin, R, TT)
        screw = ft[e, L0]
        el, _rate = _elongation(p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z, screw, EPS_LENGTH)
        f_h = 0.0
        if el > 0.0:
            f_h, v = curve_energy(nodes, index, g0, it[e, SC_CURVE], el)
            energy += v
        f1 = sc[0]
        force, el, rate, _exceeded, margin = _force(p1x, p1y, p1z, p2x, p2y, p2z, v1x, v1y, v1z, v2x, v2y, v2z,
                                                    f_h, screw, ft[e, SC_C], ft[e, SC_LIMIT], EPS_LENGTH, f1)
        if el > 0.0:
            diss += (force - f_h) * rate
        eout[o] = force
        eout[o + 1] = el
        eout[o + 2] = rate
        eout[o + 3] = margin
        if force != 0.0:
            # F1 = F n on car 1 at P1 (towards car 2): the line-force helper's tension f along n = (P2 - P1) / L
            work += apply_line_force_local(it, e, kin, force, f1[0] / force, f1[1] / force, f1[2] / force, p1x, p1y,
                                           p1z, v1x, v1y, v1z, p2x, p2y, p2z)
    return energy, diss, work


def add(builder, name: str, body_1, point_1, body_2, point_2, *, characteristic, screw_length: float,
        damping: float, limit_load: float) -> str:
    """Add a screw coupler between the hook ``point_1`` of car 1 (ahead) and ``point_2`` of car 2 (behind).

    Parameters
    ----------
    name : str
        Unique element name; channels ``<name>_force_N``, ``<name>_elongation_m``,
        ``<name>_elongation_rate_m_per_s``, ``<name>_margin_N``.
    body_1, body_2 : str
        Car 1 (ahead) and car 2 (behind) bodies.
    point_1, point_2 : sequence of 3 float
        The hooks' pulling points in the body frames [m].
    characteristic : workbench.coupling.Characteristic
        Tension f_h [N] against elongation e [m] (draw gears and screw in series).
    screw_length : float
        Unstretched hook-to-hook length L0 [m] (``ScrewCouplingSet.screw_length``).
    damping : float
        c_h [N s/m], >= 0.
    limit_load : float
        F_lim [N], > 0 (output ``margin_N``).

    A whole gap (coupler and both buffer pairs) from a ``ScrewCouplingSet`` is assembled by
    :func:`workbench.vehicle.trainset.build_trainset`.
    """
    row = builder.new_row(TYPE, name, body_1, point_1, body_2, point_2)
    row["curve"] = _pair.characteristic_curve(builder, characteristic, f"{name}.characteristic")
    row["L0"] = (_p.positive(f"{name}.screw_length", screw_length, "m"), 0.0, 0.0)
    row["c_h"] = _p.non_negative(f"{name}.damping", damping, "N s/m")
    row["F_lim"] = _p.positive(f"{name}.limit_load", limit_load, "N")
    return builder.append_row(row)
