"""Studies at scale: scenarios, parameter sweeps, results store, maps.

::

    from workbench import studies
    studies.names()                                   # registered scenarios
    res = studies.run_sweep("impact_drop", studies.Grid({"e": [0.3, 0.6, 0.9]}), "results/e", workers=2)
    df = studies.load_results("results/e")            # one row per case
    studies.plot_map(df, x="e", y="mass_kg", value="restitution")

Studies, one module each, named by the study key (the same key as in
``notebooks/`` and ``data/``; each registers its scenario under it):
:mod:`.vehicle_curve`, :mod:`.x2000_guidance` (the Tierp check),
:mod:`.overturning_guard_rail`, :mod:`.freight_3pack_braking` (longitudinal
dynamics, no scenario yet), and the drop test :mod:`.impact_drop`.

Machinery: :mod:`.scenarios` (the scenario protocol and registry), :mod:`.spaces`
(grids, sampled designs, bisection), :mod:`.sweep` (running a sweep),
:mod:`.executors` (serial, process pool, Dask), :mod:`.store` (Parquet results
folder), :mod:`.maps` (pivot and plot), :mod:`.cli` (``workbench run`` and ``workbench sweep``).
"""

from .executors import ClusterUnreachable, WorkerDied
from .maps import pivot_map, plot_map, plot_thresholds
from .scenarios import (Divergence, ParameterSpec, Scenario, ScenarioResult, UnknownParameter, UnknownScenario, get,
                        names, register, resolve)
from .spaces import (Bisection, Case, Cases, Choice, Grid, LatinHypercube, LogNormal, MonteCarlo, Normal, Product,
                     Space, TruncatedNormal, Uniform, case_id)
from .store import ResultStore, compact, load_channels, load_results
from .sweep import Sweep, SweepResult, run_sweep

__all__ = [
    "Bisection", "Case", "Cases", "Choice", "ClusterUnreachable", "Divergence", "Grid", "LatinHypercube", "LogNormal",
    "MonteCarlo", "Normal", "ParameterSpec", "Product", "ResultStore", "Scenario", "ScenarioResult", "Space", "Sweep",
    "SweepResult", "TruncatedNormal", "Uniform", "UnknownParameter", "UnknownScenario", "case_id", "compact", "get",
    "load_channels", "load_results", "names", "pivot_map", "plot_map", "plot_thresholds", "register", "resolve",
    "run_sweep", "WorkerDied",
]
