"""Anti-roll bar: torsion spring on the relative roll (twist) of two bodies, exact for large angles.

      body j (carbody)   ____________
                        |            |            phi = twist of R_i^T R_j about the bar axis a (body-i axes) [rad]
           link  |      |            |      | link     M = k (phi - phi0) + K(phi - phi0) + c dphi/dt   [N m]
        =========O===== torsion bar a ======O=========
      body i (bogie frame)

The bar is modelled by its torsional characteristic on the relative twist:
phi is the twist part of the swing-twist decomposition of the relative
rotation (generated kernel ``relative_twist``, see derivations/rigid_body.py),
so it equals the relative roll angle for any size of pure relative roll, and
the moment is its exact gradient: a couple ``-M g`` on body j and ``+M g``
on body i (g = R_j g_j, the global twist gradient), equal and opposite,
energy-conserving for the elastic part. The bar axis is element axis 0,
fixed in body i (the ground: global axes). The links' geometry is not
modelled (the bar is a pure couple); their lateral stiffness, if wanted, is
a separate spring-damper.

Range: the twist of a relative rotation is undefined at a relative half-turn
about an axis normal to the bar (body j upside down or reversed relative to
body i); near it the gradient is bounded only by ``EPS_TWIST`` and a run
stops with a step-size collapse. A bar between a bogie and its carbody
never sees that (relative roll past 90 degrees is fine: a pure relative
roll of any angle is exact); the bar's own range is [-pi, pi].

Sign: M > 0 resists a positive twist (body j rotated positively about a
relative to body i). Energy ``k phi^2 / 2 + int K``; dissipated power
``c (dphi/dt)^2``.

Outputs: ``moment_N_m`` (M), ``twist_rad`` (phi - phi0).
"""

from __future__ import annotations

import numpy as np

from ... import params as _p
from ...kernels import get as _kernel
from .. import checks
from .._jit import hot
from ..curves import curve_energy
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import add_moment
from ..layout import ACTIVE, AXES, BODY_I, BODY_J, BODY_STATES, EPS_TWIST, G_A, K_OMG, L0, OUT, Q_OFF

INTS = int_columns(k_curve=1)        # moment vs twist, -1 none
FLOATS = float_columns(k=1, c=1)     # torsional stiffness [N m/rad], damping [N m s/rad]
AR_KCURVE = INTS["k_curve"]
AR_K, AR_C = FLOATS["k"], FLOATS["c"]
OUTPUTS = ("moment_N_m", "twist_rad")
TYPE = ElementType("anti_roll_bar", "ar", __name__, INTS, FLOATS, OUTPUTS,
                   parameters={"k": AR_K, "c": AR_C, "twist0": L0})

_relative_twist = _kernel("relative_twist").function


@hot
def _quaternion(y, ground, b, k):
    """Component k of body b's quaternion (the ground: identity)."""
    if b == ground:
        return 1.0 if k == 0 else 0.0
    return y[BODY_STATES * b + Q_OFF + k]


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout):
    """Moments of every anti-roll bar; returns (elastic energy [J], dissipated power [W], 0)."""
    ground = kin.shape[0] - 1
    g = geo[G_A]
    energy = 0.0
    diss = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            eout[o] = 0.0
            eout[o + 1] = 0.0
            continue
        bi = it[e, BODY_I]
        bj = it[e, BODY_J]
        phi = _relative_twist(_quaternion(y, ground, bi, 0), _quaternion(y, ground, bi, 1),
                              _quaternion(y, ground, bi, 2), _quaternion(y, ground, bi, 3),
                              _quaternion(y, ground, bj, 0), _quaternion(y, ground, bj, 1),
                              _quaternion(y, ground, bj, 2), _quaternion(y, ground, bj, 3),
                              ft[e, AXES], ft[e, AXES + 3], ft[e, AXES + 6], EPS_TWIST, g)
        phi -= ft[e, L0]
        gx = R[bj, 0, 0] * g[0] + R[bj, 0, 1] * g[1] + R[bj, 0, 2] * g[2]
        gy = R[bj, 1, 0] * g[0] + R[bj, 1, 1] * g[1] + R[bj, 1, 2] * g[2]
        gz = R[bj, 2, 0] * g[0] + R[bj, 2, 1] * g[1] + R[bj, 2, 2] * g[2]
        rate = (gx * (kin[bj, K_OMG] - kin[bi, K_OMG]) + gy * (kin[bj, K_OMG + 1] - kin[bi, K_OMG + 1])
                + gz * (kin[bj, K_OMG + 2] - kin[bi, K_OMG + 2]))
        kk = ft[e, AR_K]
        m = kk * phi
        energy += 0.5 * kk * phi * phi
        c = it[e, AR_KCURVE]
        if c >= 0:
            yc, vc = curve_energy(nodes, index, g0, c, phi)
            m += yc
            energy += vc
        md = ft[e, AR_C] * rate
        diss += md * rate
        m += md
        eout[o] = m
        eout[o + 1] = phi
        add_moment(kin, bj, -m * gx, -m * gy, -m * gz)
        add_moment(kin, bi, m * gx, m * gy, m * gz)
    return energy, diss, 0.0


def add(builder, name, body_i, body_j, *, stiffness=0.0, curve=None, damping=0.0, axis=(1.0, 0.0, 0.0),
        twist0=None) -> str:
    """Add a torsion spring on the relative twist about an axis fixed in body i.

    Parameters
    ----------
    stiffness : float
        Torsional stiffness [N m/rad], >= 0.
    curve : curve id or None
        Moment [N m] vs twist [rad] (added).
    damping : float
        Torsional damping [N m s/rad], >= 0.
    axis : 3 floats
        Bar axis in body-i axes (normalised here); default the body's x (roll) axis.
    twist0 : float or None
        Twist at which the bar is relaxed [rad]; None: the initial configuration.
    """
    a = checks.vector(f"{name}.axis", axis, 3)
    norm = float(np.linalg.norm(a))
    if norm == 0.0:
        raise _p.ParameterError(f"{name}.axis", axis, "a nonzero vector")
    a = a / norm
    # element axes: column 0 = the bar axis, completed to a right-handed frame
    helper = np.array([0.0, 0.0, 1.0]) if abs(a[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(helper, a)
    e1 /= np.linalg.norm(e1)
    axes = np.column_stack([a, e1, np.cross(a, e1)])
    row = builder.new_row(TYPE, name, body_i, (0, 0, 0), body_j, (0, 0, 0), axes=axes)
    row["k"] = _p.non_negative(f"{name}.stiffness", stiffness, "N m/rad")
    row["c"] = _p.non_negative(f"{name}.damping", damping, "N m s/rad")
    row["k_curve"] = builder.curve_ref(f"{name}.curve", curve)
    relax = ()
    if twist0 is None:
        relax = ((L0, 1),)
    else:
        row["L0"] = (_p.finite(f"{name}.twist0", twist0, "rad"), 0.0, 0.0)
    return builder.append_row(row, relax=relax)
