"""Run a System: the Python entry points around the compiled integrators.

``run(system, t_end, ...)`` integrates from t = 0 and returns a
:class:`RunResult` whose ``channels`` DataFrame has one row per output time
(``output_rate_hz``, plus t_end) and one column per channel, units in the
names (``time_s``, ``<body>_x_m``, ``<body>_yaw_rad``, ``<element>_force_N``,
``kinetic_energy_J``, ...). Body channels: CoM position and velocity in
global axes; yaw, pitch, roll of R = Rz Ry Rx (z-y'-x''; output only);
angular velocity in body axes.

``evaluate(system, state)`` (:mod:`.evaluation`) is one right-hand-side
evaluation from Python (body forces and moments, element outputs, energies),
for static checks and tests.
"""

from __future__ import annotations

import math
import time
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import params as _p
from .builder import System
from .evaluation import make_work, prepare, sampling_work
from .integrate import (IN_BALANCE_ERR, IN_EVENT_ENERGY, IN_E_REF, IN_H, IN_TIME, N_INFO, N_SCRATCH, STATUS_OK,
                        STATUS_TEXT, ST_REJECTED, ST_RHS, ST_ROWS, ST_STATUS, ST_STEPS, gravity_energy,
                        integrate_dopri5, integrate_rk4, kinetic_energy)
from .layout import A_ELASTIC, B_MASS, BODY_STATES, EV_TIME, V_OFF
from .notice import compiling, first_call
from .rhs import rhs

METHODS = ("dopri5", "rk4")
SAMPLING = ("dense", "landing")
#: state kinds of the absolute tolerance, with their units (the error norm divides each state's error by
#: atol[kind] + rtol |y|)
STATE_KINDS = {"position": "m", "orientation": "- (quaternion)", "velocity": "m/s",
               "angular_velocity": "rad/s", "internal": "m (element states)"}
#: height [m] of the potential-energy allowance in the runaway reference energy
REFERENCE_LIFT = 1.0


class DivergenceError(RuntimeError):
    """A run stopped because it diverged; carries what was computed before.

    Attributes
    ----------
    reason : str
        "non-finite state (NaN or inf)", "runaway energy" or "step-size collapse below h_min".
    time_s : float
        Time of the stop [s].
    body : str
        Body with the largest acceleration (a non-finite one first).
    element : str
        Element with the largest force or moment output (a non-finite one first).
    channels : pandas.DataFrame
        The channels sampled up to the stop.
    summary : dict
        Counters of the run as in :attr:`RunResult.summary`.
    """

    def __init__(self, reason, time_s, body, element, channels, summary):
        self.reason, self.time_s, self.body, self.element = reason, time_s, body, element
        self.channels, self.summary = channels, summary
        super().__init__(f"run diverged at t = {time_s:.6g} s: {reason}; largest acceleration: body {body!r}; "
                         f"largest force: element {element!r} ({len(channels)} output rows kept in .channels)")


@dataclass(frozen=True)
class RunResult:
    """Channels and counters of one run.

    Attributes
    ----------
    channels : pandas.DataFrame
        One row per output time, columns ``System.channel_names`` (units in the names).
    summary : dict
        method, t_end_s, n_steps, n_rejected, n_rhs, wall_time_s, real_time_factor
        (wall / simulated), last_step_s, events_s (firing time of each event, None if
        it did not fire), event_energy_J, energy_balance_error_J (largest drift of the energy
        balance from t = 0 over the accepted steps' end states: the integration's error, whatever the
        output sampling; the ``energy_balance_J`` channel of dense samples adds the interpolation's),
        reference_energy_J (of the runaway check).
    wall_time_s : float
        Wall time of the compiled integration [s].
    n_steps, n_rhs : int
        Accepted steps and right-hand-side evaluations.
    final_state : ndarray
        State at t_end (read-only), e.g. to continue with ``run(..., initial_state=...)``.
    """

    channels: pd.DataFrame
    summary: dict
    wall_time_s: float
    n_steps: int
    n_rhs: int
    final_state: np.ndarray


def output_times(t_end: float, rate_hz: float) -> np.ndarray:
    """Sample times k / rate for k = 0, 1, ... up to t_end, and t_end itself [s]."""
    n = int(math.floor(t_end * rate_hz + 1e-9)) + 1
    t = np.arange(n) / rate_hz
    if t_end - t[-1] > 1e-9 / rate_hz:
        t = np.append(t, t_end)
    else:
        t[-1] = t_end  # k / rate within round-off of t_end: land on t_end itself
    return t


def _worst(system: System, y_fail, arrays, W):
    """Body with the largest acceleration and element with the largest force output (non-finite first)."""
    dy = np.zeros_like(y_fail)
    with np.errstate(all="ignore"):
        if np.all(np.isfinite(y_fail)):
            rhs(0.0, y_fail.copy(), dy, arrays, W)
        nb = arrays.n_bodies
        acc = np.linalg.norm(dy[:BODY_STATES * nb].reshape(nb, BODY_STATES)[:, V_OFF:V_OFF + 3], axis=1)
        bad = ~np.isfinite(y_fail[:BODY_STATES * nb].reshape(nb, BODY_STATES)).all(axis=1) | ~np.isfinite(acc)
        body = system.body_names[int(np.argmax(bad))] if bad.any() else system.body_names[int(np.argmax(acc))]
        out = W.eout[:len(system.output_names)]
        force_like = np.array([n.endswith("_N") or n.endswith("_N_m") for n in system.output_names], dtype=bool)
        element = ""
        if force_like.any():
            idx = np.flatnonzero(force_like)
            vals = np.abs(out[idx])
            pick = idx[int(np.argmax(~np.isfinite(vals)))] if (~np.isfinite(vals)).any() else idx[int(np.argmax(vals))]
            element = next(n for n, i in system.elements.items() if i.out <= pick < i.out + len(i.outputs))
    return body, element


def tolerance_vector(system: System, tol, name: str = "atol", defaults: dict | None = None,
                     allow_zero: bool = False) -> np.ndarray:
    """One tolerance per error-controlled state: a number for all, or a dict by state kind.

    Kinds (:data:`STATE_KINDS`): ``position`` [m] and ``orientation`` [-] (the quaternion) of each body,
    ``velocity`` [m/s] and ``angular_velocity`` [rad/s] (body axes), ``internal`` (element states, e.g. a
    damper's extension [m]); kinds missing from the dict take ``defaults``. Absolute tolerances are in
    the units of each kind, relative ones dimensionless.
    """
    check = _p.non_negative if allow_zero else _p.positive
    if isinstance(tol, dict):
        unknown = sorted(set(tol) - set(STATE_KINDS))
        if unknown:
            raise _p.ParameterError(name, unknown, f"state kinds among {list(STATE_KINDS)}")
        kinds = {**defaults, **{k: check(f"{name}[{k!r}]", v, STATE_KINDS[k] if name == "atol" else "")
                                for k, v in tol.items()}}
    else:
        value = check(name, tol)
        kinds = {k: value for k in STATE_KINDS}
    a = system.arrays
    vec = np.full(a.n_err, kinds["internal"])
    per_body = np.concatenate([np.full(3, kinds["position"]), np.full(4, kinds["orientation"]),
                               np.full(3, kinds["velocity"]), np.full(3, kinds["angular_velocity"])])
    vec[:BODY_STATES * a.n_bodies] = np.tile(per_body, a.n_bodies)
    return vec


#: default DOPRI5 tolerances, chosen by benchmarks/bench_integrator_settings.py (environment.md, "Integrator
#: tolerances"): relative 1e-4; absolute 1e-9 m on positions (alone: a relative one would scale with the
#: distance from the global origin, 5 cm at x = 500 m), 1e-5 rad/s on angular velocities (1e-6 held a
#: flexible-track run to 0.54 ms steps through the track blocks' roll rate), 1e-6 otherwise (m/s: 1e-5 on
#: velocities moved the overturning study's largest Y/Q near the critical speed by 8 %)
DEFAULT_RTOL = {"position": 0.0, "orientation": 1e-4, "velocity": 1e-4, "angular_velocity": 1e-4, "internal": 1e-4}
DEFAULT_SAMPLING = "dense"
DEFAULT_ATOL = {"position": 1e-9, "orientation": 1e-6, "velocity": 1e-6, "angular_velocity": 1e-5,
                "internal": 1e-6}


def run(system: System, t_end: float, *, method: str = "dopri5", dt: float | None = None,
        rtol=None, atol=None, h_min: float = 1e-10, h_max: float = 1e-2,
        output_rate_hz: float = 1000.0, sampling: str | None = None, energy_factor: float = 100.0,
        initial_state=None) -> RunResult:
    """Integrate the System from t = 0 to t_end.

    Parameters
    ----------
    system : System
        From :meth:`SystemBuilder.build`; not modified (events act on a copy).
    t_end : float
        End time [s], > 0.
    method : {"dopri5", "rk4"}
        Adaptive Dormand-Prince 5(4) or classical RK4 with fixed step ``dt``.
    dt : float
        RK4: the step [s] (required). DOPRI5: the first step [s] (default: automatic).
    rtol : float or dict, optional
        DOPRI5 relative tolerances [-]: one number for every state, or a dict by state kind (as ``atol``;
        0 allowed: that kind is controlled by its absolute tolerance alone); default :data:`DEFAULT_RTOL`.
    atol : float or dict, optional
        DOPRI5 absolute tolerances: one number for every state (its units), or a dict by state kind
        (``position`` [m], ``orientation`` [-], ``velocity`` [m/s], ``angular_velocity`` [rad/s],
        ``internal``); default :data:`DEFAULT_ATOL` (:func:`tolerance_vector`).
    h_min, h_max : float
        DOPRI5 step bounds [s]; a step below h_min stops the run (DivergenceError).
    output_rate_hz : float
        Output sampling rate [Hz].
    sampling : {"dense", "landing"}, optional
        DOPRI5: channels at the output times from the continuous extension of each step, every sample
        evaluated once for its element outputs (steps set by accuracy alone); or every step shortened to
        land on the next output time. RK4 always lands. Default :data:`DEFAULT_SAMPLING`.
    energy_factor : float
        Runaway limit: kinetic energy above energy_factor x (initial kinetic +
        |initial elastic| energy + every body lifted by REFERENCE_LIFT = 1 m) stops the run;
        ``math.inf`` switches the check off.
    initial_state : array, optional
        State vector at t = 0 (default ``system.initial_state``), e.g. a previous run's final state.

    Returns
    -------
    RunResult
        ``channels`` (DataFrame, columns ``system.channel_names``), ``summary`` (counters,
        event times, energy balance error), ``wall_time_s``, ``n_steps``, ``n_rhs``,
        ``final_state``.

    Raises
    ------
    DivergenceError
        NaN, runaway energy or step-size collapse; carries the channels computed so far.
    """
    if not isinstance(system, System):
        raise _p.ParameterError("system", type(system).__name__, "a System from SystemBuilder.build()")
    t_end = _p.positive("t_end", t_end, "s")
    _p.choice("method", method, METHODS)
    rate = _p.positive("output_rate_hz", output_rate_hz, "Hz")
    energy_factor = _p.real("energy_factor", energy_factor, "")
    if not energy_factor > 0.0:
        raise _p.ParameterError("energy_factor", energy_factor, "> 0 (math.inf: no runaway check)")
    if method == "rk4":
        if dt is None:
            raise _p.ParameterError("dt", dt, "a step [s] > 0 (required for rk4)", "s")
        dt = _p.positive("dt", dt, "s")
    else:
        rtol_vec = tolerance_vector(system, DEFAULT_RTOL if rtol is None else rtol, "rtol", DEFAULT_RTOL, True)
        atol_vec = tolerance_vector(system, DEFAULT_ATOL if atol is None else atol, "atol", DEFAULT_ATOL)
        sampling = DEFAULT_SAMPLING if sampling is None else _p.choice("sampling", sampling, SAMPLING)
        h_min = _p.positive("h_min", h_min, "s")
        h_max = _p.positive("h_max", h_max, "s")
        if h_min >= h_max:
            raise _p.ParameterError("h_min", h_min, f"< h_max = {h_max:g}", "s")
        h0 = -1.0 if dt is None else _p.positive("dt", dt, "s")

    arrays, W, y = prepare(system, initial_state)
    out_t = output_times(t_end, rate)
    chan = np.full((out_t.size, len(system.channel_names)), np.nan)
    stats = np.zeros(5, dtype=np.int64)
    info = np.zeros(N_INFO)
    y_fail = np.zeros_like(y)
    # reference energy of the runaway check, from the initial state
    first = np.zeros_like(y)
    with compiling("the engine's right-hand side") if first_call(rhs) else nullcontext():
        rhs(0.0, y, first, arrays, W)
    lift = REFERENCE_LIFT * float(np.linalg.norm(arrays.gravity)) * float(np.sum(arrays.body[:, B_MASS]))
    info[IN_E_REF] = float(kinetic_energy(arrays, y)) + abs(float(W.acc[A_ELASTIC])) + lift

    scratch = np.zeros((N_SCRATCH, y.size))
    integrator = integrate_rk4 if method == "rk4" else integrate_dopri5
    if first_call(integrator):
        # compile (or load) the integrator on a copy of the tables with t_end = 0, so that a notice says
        # compiling only while it compiles
        warm = system.mutable_copy()
        Wc, yc = make_work(warm, len(system.output_names)), y.copy()
        args = (warm, Wc, yc, 0.0)
        with compiling(f"the {method.upper()} integrator"):
            if method == "rk4":
                integrate_rk4(*args, dt, out_t[:0], chan[:0], energy_factor, stats.copy(), info.copy(),
                              y_fail.copy(), scratch.copy())
            else:
                integrate_dopri5(*args, 1e-3, tolerance_vector(system, 1e-6), tolerance_vector(system, 1e-6),
                                 1e-9, 1e-2, out_t[:0], chan[:0], energy_factor, stats.copy(), info.copy(),
                                 y_fail.copy(), scratch.copy(), sampling_work(warm, Wc, len(system.output_names)),
                                 True)
    start = time.perf_counter()
    if method == "rk4":
        integrate_rk4(arrays, W, y, t_end, dt, out_t, chan, energy_factor, stats, info, y_fail, scratch)
    else:
        Ws = sampling_work(arrays, W, len(system.output_names))
        integrate_dopri5(arrays, W, y, t_end, h0, rtol_vec, atol_vec, h_min, h_max, out_t, chan, energy_factor, stats,
                         info, y_fail, scratch, Ws, sampling == "dense")
    wall = time.perf_counter() - start

    rows = int(stats[ST_ROWS])
    # a view of the compiled output (no copy: a 13-car, 10 s, 1 kHz run holds ~370 MiB of channels)
    channels = pd.DataFrame(chan[:rows], columns=list(system.channel_names), copy=False)
    events = {name: (None if not math.isfinite(arrays.ev_f[k, EV_TIME]) else float(arrays.ev_f[k, EV_TIME]))
              for k, name in enumerate(system.event_names)}
    summary = {
        "method": method, "t_end_s": float(info[IN_TIME]), "n_steps": int(stats[ST_STEPS]),
        "n_rejected": int(stats[ST_REJECTED]), "n_rhs": int(stats[ST_RHS]), "wall_time_s": wall,
        "real_time_factor": wall / max(float(info[IN_TIME]), 1e-300), "last_step_s": float(info[IN_H]),
        "events_s": events, "event_energy_J": float(info[IN_EVENT_ENERGY]),
        "energy_balance_error_J": float(info[IN_BALANCE_ERR]),
        "reference_energy_J": float(info[IN_E_REF]),
    }
    status = int(stats[ST_STATUS])
    if status != STATUS_OK:
        body, element = _worst(system, y_fail, arrays, W)
        summary["divergence"] = STATUS_TEXT[status]
        raise DivergenceError(STATUS_TEXT[status], float(info[IN_TIME]), body, element, channels, summary)
    y.setflags(write=False)
    return RunResult(channels=channels, summary=summary, wall_time_s=wall, n_steps=int(stats[ST_STEPS]),
                     n_rhs=int(stats[ST_RHS]), final_state=y)
