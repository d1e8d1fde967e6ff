"""Sweeps: a scenario plus a parameter space, run on an executor into a results store.

::

    from workbench.studies import Grid, run_sweep
    res = run_sweep("impact_drop", Grid({"e": [0.3, 0.5, 0.7], "damping": ["flores", "lankarani_nikravesh"]}),
                    "results/impact", workers=2)
    res.summary()          # cases, done, skipped, failed (listed), wall time
    res.results()          # the records of this sweep as a DataFrame

Order of work: resolve the scenario, build and validate every case (names,
bounds, types, distributions) -- any bad input raises here, before any case
runs -- open the store, skip cases whose record exists, start the executor
(a Dask address that does not answer raises after ``cluster_timeout_s``),
then run the rest, writing each record as its case finishes. A case that
raises or returns a non-finite metric is recorded as ``failed`` and the sweep
goes on. Killing a sweep loses at most the cases running at that moment;
running the same sweep again into the same folder computes only what is missing.

A :class:`~workbench.studies.spaces.Bisection` is run as one search per outer
case, all searches in parallel; its evaluations are ordinary cases, so a
resumed search replays its finished steps from the store and the thresholds
come back without recomputation.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Mapping

from .. import __version__
from ..params import ParameterError
from . import executors as _ex
from .scenarios import PARAM_PREFIX, RESERVED_COLUMNS, Scenario, resolve
from .spaces import Bisection, Case, Space
from .store import ResultStore, git_revision

__all__ = ["Sweep", "SweepResult", "run_sweep", "EXECUTORS"]

EXECUTORS = ("serial", "pool", "dask")


@dataclass(frozen=True)
class _Outcome:
    status: str
    summary: Mapping[str, Any]
    error_type: str = ""
    error: str = ""


# ---------------------------------------------------------------- plans

class _StaticPlan:
    """All cases known up front."""

    def __init__(self, cases: list[Case]):
        self.cases = cases

    def start(self) -> list[Case]:
        return list(self.cases)

    def tell(self, case: Case, outcome: _Outcome) -> list[Case]:
        return []

    def expected(self) -> int:
        return len(self.cases)

    def thresholds(self):
        return None


class _Search:
    """One bisection along ``spec.parameter`` from one outer case."""

    def __init__(self, scenario: Scenario, spec: Bisection, outer: Mapping[str, Any]):
        self.scenario, self.spec, self.outer = scenario, spec, dict(outer)
        self.is_int = scenario.parameters[spec.parameter].kind == "int"
        self.roles: dict[str, str] = {}
        self.crit: dict[str, bool] = {}
        self.a = self.b = None
        self.a_id = self.b_id = ""
        self.status: str | None = None
        self.error = ""
        self.evaluations = 0

    def _case(self, value, role: str) -> Case:
        value = int(value) if self.is_int else float(value)
        case = Case.of(self.scenario, {**self.outer, self.spec.parameter: value})
        self.roles[case.case_id] = role
        return case

    def first(self) -> list[Case]:
        return [self._case(self.spec.low, "low"), self._case(self.spec.high, "high")]

    def _fail(self, status: str, message: str) -> list[Case]:
        self.status, self.error = status, message
        return []

    def tell(self, case: Case, outcome: _Outcome) -> list[Case]:
        role = self.roles.pop(case.case_id, None)
        if role is None or self.status is not None:
            return []
        self.evaluations += 1
        value = case.params[self.spec.parameter]
        if outcome.status != "ok":
            return self._fail("failed", f"case {case.case_id} ({self.spec.parameter}={value!r}) failed: "
                                        f"{outcome.error_type}: {outcome.error}")
        try:
            c = self.spec.criterion(outcome.summary)
        except ValueError as exc:
            return self._fail("failed", f"case {case.case_id} ({self.spec.parameter}={value!r}): {exc}")
        if role in ("low", "high"):
            self.crit[role] = c
            if role == "low":
                self.a, self.a_id = value, case.case_id
            else:
                self.b, self.b_id = value, case.case_id
            if len(self.crit) < 2:
                return []
            if self.crit["low"] == self.crit["high"]:
                return self._fail("no_flip", f"the criterion is {self.crit['low']} at both ends of the range")
        elif c == self.crit["low"]:
            self.a, self.a_id = value, case.case_id
        else:
            self.b, self.b_id = value, case.case_id
        return self._next()

    def _next(self) -> list[Case]:
        a, b = self.a, self.b
        mid = a + (b - a) // 2 if self.is_int else 0.5 * (a + b)
        if b - a <= self.spec.tol or mid in (a, b):  # bracket small enough, or no number between the ends
            self.status = "found"
            return []
        return [self._case(mid, "mid")]

    def row(self) -> dict:
        p = self.spec.parameter
        row = {PARAM_PREFIX + k: v for k, v in self.outer.items()}
        row.update({"parameter": p, "status": self.status or "incomplete",
                    f"{p}_low": self.a, f"{p}_high": self.b,
                    "criterion_at_low": self.crit.get("low"), "criterion_at_high": self.crit.get("high"),
                    "low_case_id": self.a_id, "high_case_id": self.b_id,
                    "evaluations": self.evaluations, "error": self.error})
        return row


class _BisectionPlan:
    """Independent searches, one per outer case; a case asked for by several searches runs once."""

    def __init__(self, scenario: Scenario, spec: Bisection, outers: list[dict]):
        self.spec = spec
        self.searches = [_Search(scenario, spec, o) for o in outers]
        self.waiting: dict[str, list[_Search]] = {}

    def _route(self, search: _Search, cases: list[Case]) -> list[Case]:
        for c in cases:
            self.waiting.setdefault(c.case_id, []).append(search)
        return cases

    def start(self) -> list[Case]:
        return [c for s in self.searches for c in self._route(s, s.first())]

    def tell(self, case: Case, outcome: _Outcome) -> list[Case]:
        new = []
        for s in self.waiting.pop(case.case_id, []):
            new += self._route(s, s.tell(case, outcome))
        return new

    def expected(self) -> int:
        return len(self.searches) * self.spec.max_evaluations()

    def thresholds(self):
        import pandas as pd

        return pd.DataFrame([s.row() for s in self.searches])


# ---------------------------------------------------------------- sweep

@dataclass(frozen=True)
class Sweep:
    """A scenario, a parameter space and parameters fixed for every case.

    Parameters
    ----------
    scenario : Scenario or str
        The scenario, its registered name, or ``"package.module:attribute"``.
    space : Grid, Cases, LatinHypercube, MonteCarlo, Product or Bisection
        What varies from case to case.
    fixed : mapping, optional
        Parameters set for every case (others take their defaults); may not
        overlap the parameters the space sets.
    """

    scenario: Any
    space: Space
    fixed: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "scenario", resolve(self.scenario))
        if not isinstance(self.space, Space):
            raise ParameterError("space", self.space, "a Grid, Cases, LatinHypercube, MonteCarlo, Product or Bisection")
        fixed = dict(self.fixed or {})
        self.scenario.check_names(fixed, "fixed")
        for k, v in fixed.items():
            self.scenario.parameters[k].validate(k, v)
        overlap = sorted(set(fixed) & self.space.names())
        if overlap:
            raise ParameterError("fixed", overlap, "parameters the space does not also set")
        object.__setattr__(self, "fixed", MappingProxyType(fixed))

    def __reduce__(self):
        return (Sweep, (self.scenario, self.space, dict(self.fixed)))

    @property
    def sweep_id(self) -> str:
        """Stable id of this sweep (scenario, space, fixed values)."""
        text = json.dumps([self.scenario.name, self.space.describe(), sorted(self.fixed.items())],
                          sort_keys=True, default=repr)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]

    def _plan(self):
        points = self.space.points(self.scenario)
        if isinstance(self.space, Bisection):
            outers = [self.scenario.resolve({**self.fixed, **p}) for p in points]
            for o in outers:
                o.pop(self.space.parameter)
            return _BisectionPlan(self.scenario, self.space, outers)
        cases, seen = [], set()
        for p in points:
            c = Case.of(self.scenario, {**self.fixed, **p})
            if c.case_id not in seen:  # duplicate points are one case
                seen.add(c.case_id)
                cases.append(c)
        return _StaticPlan(cases)

    def cases(self) -> list[Case]:
        """The cases of a static space, validated (for a Bisection: its first evaluations)."""
        return self._plan().start()

    def run(self, out, **options) -> "SweepResult":
        """Run into the results folder ``out``; options as :func:`run_sweep`."""
        return _run(self, out, **options)


@dataclass(frozen=True)
class SweepResult:
    """What a sweep run did.

    ``done`` cases were computed in this run, ``skipped`` were found in the store;
    ``failed`` lists every case of the sweep whose record says ``failed`` (this run
    or an earlier one) with its parameters, error type and message.
    ``startup_s`` is the time to start the executor (pool spawn, cluster connect).
    """

    out: Path
    scenario: str
    sweep_id: str
    executor: str
    workers: int
    case_ids: tuple
    done: int
    skipped: int
    failed: tuple
    wall_time_s: float
    startup_s: float
    thresholds: Any = None

    def summary(self) -> dict:
        """JSON-ready summary."""
        out = {"scenario": self.scenario, "sweep_id": self.sweep_id, "out": str(self.out), "executor": self.executor,
               "workers": self.workers, "cases": len(self.case_ids), "done": self.done, "skipped": self.skipped,
               "failed": len(self.failed), "failed_cases": [dict(f) for f in self.failed],
               "wall_time_s": round(self.wall_time_s, 6), "startup_s": round(self.startup_s, 6)}
        if self.thresholds is not None:
            out["thresholds"] = json.loads(self.thresholds.to_json(orient="records"))
        return out

    def results(self):
        """The records of this sweep's cases, in case order."""
        from .store import load_results

        df = load_results(self.out)
        order = {cid: i for i, cid in enumerate(self.case_ids)}
        df = df[df["case_id"].isin(order)]
        return df.iloc[df["case_id"].map(order).argsort(kind="stable")].reset_index(drop=True)


def run_sweep(scenario, space, out, *, fixed: Mapping | None = None, executor: str = "pool",
              workers: int | None = None, cluster=None, progress: bool = True, retry_failed: bool = False,
              save_channels: bool = True, cluster_timeout_s: float = 5.0,
              start_method: str = "spawn") -> SweepResult:
    """Run a sweep into the results folder ``out`` and return what it did.

    Parameters
    ----------
    scenario : Scenario or str
        The scenario, its registered name, or ``"package.module:attribute"``.
    space : Grid, Cases, LatinHypercube, MonteCarlo, Product or Bisection
    out : str or Path
        Results folder; created if missing. Cases with a record there are skipped.
    fixed : mapping, optional
        Parameters set for every case.
    executor : {"pool", "serial", "dask"}
        Local process pool (default), this process, or a Dask cluster (implied by ``cluster``).
    workers : int, optional
        Pool size; default: the CPUs this process may use (never more than the cases to run).
    cluster : str, distributed.Client or a Dask Cluster, optional
        Scheduler address (``"tcp://host:8786"``), a client, or e.g. a ``LocalCluster``.
    progress : bool
        Show a progress bar (tqdm, notebook-aware): done, failed, rate, time left.
    retry_failed : bool
        Run again the cases whose stored record is ``failed``.
    save_channels : bool
        Store the channels a case returns (``DIR/channels/<case_id>.parquet``).
    cluster_timeout_s : float
        How long to wait for a Dask scheduler (and a worker) to answer [s].
    start_method : str
        Multiprocessing start method of the pool (``spawn``, ``forkserver``, ``fork``).
    """
    return _run(Sweep(scenario, space, fixed or {}), out, executor=executor, workers=workers, cluster=cluster,
                progress=progress, retry_failed=retry_failed, save_channels=save_channels,
                cluster_timeout_s=cluster_timeout_s, start_method=start_method)


def _check_options(executor, workers, cluster, cluster_timeout_s, start_method):
    if cluster is not None:
        if executor not in ("pool", "dask"):
            raise ParameterError("executor", executor, "'dask' (or left at its default) when a cluster is given")
        executor = "dask"
    if executor not in EXECUTORS:
        raise ParameterError("executor", executor, "one of " + ", ".join(map(repr, EXECUTORS)))
    if executor == "dask" and cluster is None:
        raise ParameterError("cluster", None, "a scheduler address, a distributed.Client or a Cluster for executor 'dask'")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ParameterError("workers", workers, "an integer >= 1 or None (all CPUs)")
    if workers is not None and executor != "pool":
        raise ParameterError("workers", workers, f"None for executor {executor!r} (the pool size is for 'pool')")
    if not (isinstance(cluster_timeout_s, (int, float)) and math.isfinite(cluster_timeout_s) and cluster_timeout_s > 0):
        raise ParameterError("cluster_timeout_s", cluster_timeout_s, "a finite number > 0", "s")
    import multiprocessing

    methods = multiprocessing.get_all_start_methods()
    if start_method not in methods:
        raise ParameterError("start_method", start_method, "one of " + ", ".join(map(repr, methods)))
    return executor


def _stored_outcomes(store: ResultStore, wanted: set[str] | None) -> dict[str, _Outcome]:
    """Outcomes of stored records (all, or those in ``wanted``)."""
    existing = store.ids()
    if not existing or (wanted is not None and not existing & wanted):
        return {}
    df = store.load()
    if wanted is not None:
        df = df[df["case_id"].isin(wanted)]
    metrics = [c for c in df.columns if c not in RESERVED_COLUMNS and not c.startswith(PARAM_PREFIX)]
    out = {}
    import pandas as pd

    for row in df.to_dict("records"):
        summary = {k: row[k] for k in metrics if not pd.isna(row[k])}  # a metric this case does not have
        out[row["case_id"]] = _Outcome(str(row["status"]), summary, str(row.get("error_type") or ""),
                                       str(row.get("error") or ""))
    return out


def _record(scenario: Scenario, case: Case, payload: dict, provenance: dict, has_channels: bool) -> dict:
    rec = {"case_id": case.case_id, "scenario": scenario.name, "status": payload["status"],
           "error_type": payload["error_type"], "error": payload["error"]}
    rec.update({PARAM_PREFIX + k: v for k, v in case.params.items()})
    rec.update(payload["summary"])
    rec.update({"wall_time_s": float(payload["wall_time_s"]), "started_utc": payload["started_utc"],
                "finished_utc": payload["finished_utc"], "worker": payload["worker"], **provenance,
                "channels": has_channels, "traceback": payload["traceback"]})
    return rec


def _run(sweep: Sweep, out, *, executor="pool", workers=None, cluster=None, progress=True, retry_failed=False,
         save_channels=True, cluster_timeout_s=5.0, start_method="spawn") -> SweepResult:
    t_start = time.perf_counter()
    kind = _check_options(executor, workers, cluster, cluster_timeout_s, start_method)
    scenario = sweep.scenario
    plan = sweep._plan()  # every case validated: bad input raises before anything runs
    store = ResultStore(out)
    static = isinstance(plan, _StaticPlan)
    stored = _stored_outcomes(store, {c.case_id for c in plan.cases} if static else None)
    if retry_failed:
        stored = {k: o for k, o in stored.items() if o.status != "failed"}
    store.write_scenario(scenario)
    provenance = {"workbench_version": __version__, "git_revision": git_revision()}

    from tqdm.auto import tqdm

    n_skip0 = sum(c.case_id in stored for c in plan.cases) if static else 0
    n_hint = plan.expected() - n_skip0 if static else len(plan.searches)  # cases to run, to size the pool
    bar = tqdm(total=plan.expected(), initial=n_skip0, desc=scenario.name, unit="case", disable=not progress,
               dynamic_ncols=True)
    counts = {"done": 0, "failed": 0, "skipped": 0}
    order: list[str] = []
    outcomes: dict[str, _Outcome] = {}
    params_of: dict[str, Mapping] = {}
    ex = None
    startup = 0.0

    def start_executor(n_to_run: int):
        nonlocal startup
        t0 = time.perf_counter()
        if kind == "serial":
            e = _ex.SerialExecutor(scenario)
        elif kind == "pool":
            e = _ex.PoolExecutor(scenario, min(workers or _ex.default_workers(), max(1, n_to_run)), start_method)
        else:
            e = _ex.DaskExecutor(scenario, cluster, cluster_timeout_s)
        startup = time.perf_counter() - t0
        return e

    def finish(case: Case, outcome: _Outcome, skipped: bool) -> list[Case]:
        outcomes[case.case_id] = outcome
        if skipped:
            counts["skipped"] += 1
            if not static:
                bar.update(1)
        else:
            counts["done"] += 1
            bar.update(1)
        if outcome.status == "failed":
            counts["failed"] += 1
        bar.set_postfix(done=counts["done"], failed=counts["failed"], skipped=counts["skipped"], refresh=False)
        return plan.tell(case, outcome)

    queue = list(reversed(plan.start()))  # a stack: follow-up cases of a search go first
    inflight: dict = {}
    inflight_ids: set[str] = set()
    try:
        while queue or inflight:
            while queue and (ex is None or len(inflight) < ex.capacity):
                case = queue.pop()
                cid = case.case_id
                if cid in outcomes or cid in inflight_ids:
                    if cid in outcomes:  # already finished in this run: tell the plan at once
                        queue.extend(reversed(plan.tell(case, outcomes[cid])))
                    continue  # in flight: the plan is told when it finishes
                order.append(cid)
                params_of[cid] = case.params
                if cid in stored:
                    queue.extend(reversed(finish(case, stored[cid], skipped=True)))
                    continue
                if ex is None:
                    ex = start_executor(n_hint)
                inflight[ex.submit(case)] = case
                inflight_ids.add(cid)
            if not inflight:
                continue
            for fut in ex.wait(list(inflight)):
                case = inflight.pop(fut)
                inflight_ids.discard(case.case_id)
                try:
                    payload = ex.result(fut)
                except BrokenProcessPool:  # a worker died: find out whether this case killed it
                    payload = ex.run_alone(case)
                except Exception as exc:  # infrastructure failure of this case (lost worker, pickling)
                    payload = _ex.failure(case.case_id, exc)
                channels = payload.get("channels") if save_channels and payload["status"] == "ok" else None
                store.write(_record(scenario, case, payload, provenance, channels is not None), channels)
                outcome = _Outcome(payload["status"], payload["summary"], payload["error_type"], payload["error"])
                queue.extend(reversed(finish(case, outcome, skipped=False)))
        bar.total = bar.n  # a search may stop before its most evaluations
    finally:
        if ex is not None:
            ex.close(cancel=bool(inflight))
        bar.close()
    failed = tuple({"case_id": cid, "params": dict(params_of[cid]), "error_type": o.error_type, "error": o.error}
                   for cid, o in ((c, outcomes[c]) for c in order) if o.status == "failed")
    result = SweepResult(out=Path(out), scenario=scenario.name, sweep_id=sweep.sweep_id, executor=kind,
                         workers=ex.workers if ex is not None else 0, case_ids=tuple(order), done=counts["done"],
                         skipped=counts["skipped"], failed=failed, wall_time_s=time.perf_counter() - t_start,
                         startup_s=startup, thresholds=plan.thresholds())
    store.write_json(f"sweeps/{sweep.sweep_id}.json", result.summary())
    return result
