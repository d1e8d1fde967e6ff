"""One right-hand-side evaluation from Python, and the per-run copies of a System's mutable tables and scratch.

``evaluate(system, state)`` returns the body forces and moments, the element
outputs and the energies at one state, for static checks and tests;
:func:`prepare` is what every run starts from (the builder relaxes free
lengths through :func:`evaluate`, :mod:`.run` integrates from :func:`prepare`).
"""

from __future__ import annotations

from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

from .. import params as _p
from .elements import ELEMENT_TYPES
from .generated.dispatch import Work
from .integrate import gravity_energy, kinetic_energy
from .layout import A_ELASTIC, B_TRACK, BODY_STATES, K_F, K_M, K_TS, common_work
from .notice import compiling, first_call
from .rhs import rhs


@dataclass(frozen=True)
class Evaluation:
    """One right-hand-side evaluation (see :func:`evaluate`)."""

    derivative: np.ndarray       # dy/dt
    body_forces_N: np.ndarray    # (n_bodies + 1, 3) global, gravity included; last row: ground reaction
    body_moments_N_m: np.ndarray  # (n_bodies + 1, 3) global, about each CoM (ground: about the origin)
    element_outputs: np.ndarray  # flat, names in System.output_names
    outputs: dict                # the same by name
    elastic_energy_J: float
    kinetic_energy_J: float
    gravity_energy_J: float


def make_work(S, n_eout: int) -> Work:
    """The scratch of one run for the System arrays S: the common part and every element type's."""
    fields = common_work(S.n_bodies, n_eout)
    for t in ELEMENT_TYPES:
        if t.make_work_arrays is not None:
            for name, value in t.make_work_arrays(S).items():
                fields.setdefault(name, value)
    return Work(**fields)


def sampling_work(S, W: Work, n_eout: int) -> Work:
    """A second scratch for evaluations beside the integration (output samples): its own arrays, except the
    element types' ``shared_work`` (state carried between evaluations), which are W's; projections warm-started
    from W's."""
    shared = {name: getattr(W, name) for t in ELEMENT_TYPES for name in t.shared_work}
    Ws = make_work(S, n_eout)._replace(**shared)
    Ws.kin[:, K_TS] = W.kin[:, K_TS]
    return Ws


def prepare(system, state=None):
    """(mutable System arrays, run scratch, state vector) for one run or evaluation of a built System.

    The tracked bodies' projections are started from the alignment (the compiled search is warm-started
    from them).
    """
    arrays = system.mutable_copy()
    y = np.array(system.initial_state if state is None else state, dtype=float)
    if y.shape != (arrays.n_state,):
        raise _p.ParameterError("state", y.shape, f"a state vector of length {arrays.n_state}")
    W = make_work(arrays, len(system.output_names))
    tracked = np.flatnonzero(arrays.body[:, B_TRACK])
    if tracked.size:
        pos = y[:BODY_STATES * arrays.n_bodies].reshape(-1, BODY_STATES)[tracked]
        s, _d = system.alignment.project(pos[:, 0], pos[:, 1])
        W.kin[tracked, K_TS] = s
    return arrays, W, y


def evaluate(system, state=None, t: float = 0.0) -> Evaluation:
    """Evaluate the right-hand side once at (t [s], state); the state defaults to the initial state."""
    arrays, W, y = prepare(system, state)
    dy = np.zeros_like(y)
    with compiling("the engine's right-hand side") if first_call(rhs) else nullcontext():
        rhs(float(t), y, dy, arrays, W)
    out = W.eout[:len(system.output_names)].copy()
    return Evaluation(derivative=dy, body_forces_N=W.kin[:, K_F:K_F + 3].copy(),
                      body_moments_N_m=W.kin[:, K_M:K_M + 3].copy(), element_outputs=out,
                      outputs=dict(zip(system.output_names, out)), elastic_energy_J=float(W.acc[A_ELASTIC]),
                      kinetic_energy_J=float(kinetic_energy(arrays, y)),
                      gravity_energy_J=float(gravity_energy(arrays, y)))
