"""The right-hand side: one compiled function over the flat System.

``rhs(t, y, dy, S, W)`` computes dy/dt for the state y (layout in
:mod:`.layout`) in four passes, with no allocation and no Python object:

1. body pass: R(q), positions, velocities, global angular velocities, track
   frames of the bodies that need them (:func:`.kinematics.body_pass`);
2. gravity ``m g`` on every body, other forces cleared;
3. the generated element pass (``generated/dispatch.element_pass``): one
   loop per element type, in the fixed order of
   :data:`.elements.ELEMENT_TYPES`; a type with an empty table costs one
   loop test. Each loop adds forces (global) and moments (global, about the
   CoM) to both bodies of each element, exactly equal and opposite, and
   returns its elastic energy, dissipated power and support power;
4. Newton-Euler for every body with the generated kernel
   ``rigid_body_derivatives`` (moment turned into body axes, R^T M).

Adding an element type
----------------------
One module under :mod:`.elements` with its ``TYPE``, compiled ``evaluate``
and public ``add``, one entry in :data:`.elements.ELEMENT_TYPES`, then
``python -m derivations dispatch`` regenerates the element pass (and the
System and scratch records) in ``generated/dispatch.py``. Nothing here, in
the integrator, the events or the output code changes: outputs, internal
states, energies and events are addressed through the common columns
(``OUT``, ``STATE``, ``ACTIVE``) and flat indices.

Speed: 4 us per evaluation for a vehicle-sized System (7 bodies, 62
elements, 4 track projections) on the development machine; see
benchmarks/bench_engine_core.py.
"""

from __future__ import annotations

from ..kernels import get as _kernel
from ._jit import hot
from .generated.dispatch import element_pass
from .kinematics import body_pass
from .layout import A_ELASTIC, B_INERTIA, B_MASS, BODY_STATES, K_F, K_M, Q_OFF, V_OFF, W_OFF

_rigid_body_derivatives = _kernel("rigid_body_derivatives").function


@hot
def rhs(t, y, dy, S, W):
    """dy/dt at (t, y) for the System S, using the scratch W (t [s] is for time-dependent elements).

    The element pass unpacks the records once; the element loops receive
    the plain arrays they need.
    """
    nb = S.n_bodies
    body = S.body
    kin = W.kin
    R = W.R
    body_pass(nb, body, S.track, y, kin, R, W.TT, W.trk)
    for b in range(nb + 1):
        for k in range(K_F, K_M + 3):
            kin[b, k] = 0.0
    gravity = S.gravity
    for b in range(nb):
        m = body[b, B_MASS]
        for k in range(3):
            kin[b, K_F + k] = m * gravity[k]
    energy, diss, work = element_pass(t, y, dy, S, W)
    W.acc[A_ELASTIC] = energy
    dy[S.i_diss] = diss
    dy[S.i_work] = work

    dq = W.dq
    dv = W.dv
    dw = W.dw
    for b in range(nb):
        o = BODY_STATES * b
        mx = kin[b, K_M]
        my = kin[b, K_M + 1]
        mz = kin[b, K_M + 2]
        i = B_INERTIA
        _rigid_body_derivatives(
            y[o + Q_OFF], y[o + Q_OFF + 1], y[o + Q_OFF + 2], y[o + Q_OFF + 3],
            y[o + W_OFF], y[o + W_OFF + 1], y[o + W_OFF + 2],
            kin[b, K_F], kin[b, K_F + 1], kin[b, K_F + 2],
            R[b, 0, 0] * mx + R[b, 1, 0] * my + R[b, 2, 0] * mz,
            R[b, 0, 1] * mx + R[b, 1, 1] * my + R[b, 2, 1] * mz,
            R[b, 0, 2] * mx + R[b, 1, 2] * my + R[b, 2, 2] * mz,
            body[b, B_MASS], body[b, i], body[b, i + 1], body[b, i + 2], body[b, i + 3], body[b, i + 4],
            body[b, i + 5], dq, dv, dw)
        for k in range(3):
            dy[o + k] = y[o + V_OFF + k]
            dy[o + V_OFF + k] = dv[k]
            dy[o + W_OFF + k] = dw[k]
        for k in range(4):
            dy[o + Q_OFF + k] = dq[k]
