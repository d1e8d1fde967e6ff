"""Synthetic scenarios for the sweep tests, with known answers.

Imported as ``_scenarios_for_tests`` (tests/studies on sys.path, see conftest.py);
worker processes are spawned with the parent's sys.path, so they import it too.
"""

import math
import os
import time

import numpy as np
import pandas as pd

from workbench.studies import ParameterSpec, Scenario, ScenarioResult


def _step(params):
    x = params["x"]
    return ScenarioResult({"y_m": 2.0 * x, "above": bool(x >= params["threshold_m"])})


# A boolean that flips exactly at x = threshold_m: the bisection must bracket it.
STEP = Scenario("test_step", {
    "x": ParameterSpec(0.0, "m", low=0.0, high=10.0, doc="position"),
    "threshold_m": ParameterSpec(3.7, "m", low=0.0, high=10.0, doc="where 'above' turns true"),
    "k": ParameterSpec(0, "-", low=0, high=100, kind="int", doc="an integer parameter"),
}, _step, metrics={"y_m": "[m] 2 x", "above": "[-] x >= threshold_m"})


def _flaky(params):
    x = params["x"]
    if x > 5.0:
        raise ValueError(f"x = {x} > 5 is not supported by this test scenario")
    if x == 4.0:
        return ScenarioResult({"y_m2": math.nan})  # diverged
    return ScenarioResult({"y_m2": x * x})


# Raises above x = 5 and returns a NaN metric at x = 4.
FLAKY = Scenario("test_flaky", {"x": ParameterSpec(0.0, "m", low=0.0, high=10.0)}, _flaky)


def _slow(params):
    if params["sleep_s"] > 0.0:
        time.sleep(params["sleep_s"])
    if params["crash"]:
        os._exit(13)  # the worker process dies without a word
    i = params["i"]
    channels = None
    if params["channel_points"]:
        t = np.linspace(0.0, 1.0, params["channel_points"])
        channels = pd.DataFrame({"time_s": t, "position_m": i * t})
    return ScenarioResult({"i_squared": i * i}, channels=channels)


# Sleeps, optionally returns channels, optionally kills its own process.
SLOW = Scenario("test_slow", {
    "i": ParameterSpec(0, "-", low=0, high=10_000, kind="int"),
    "sleep_s": ParameterSpec(0.0, "s", low=0.0, high=10.0),
    "channel_points": ParameterSpec(0, "-", low=0, high=100_000, kind="int"),
    "crash": ParameterSpec(False, "", kind="bool"),
}, _slow)


def _no_warmup():
    raise ImportError("the solver library of this test scenario is missing")


# Cannot start: its warm-up fails in every worker.
UNSTARTABLE = Scenario("test_unstartable", {"x": ParameterSpec(0.0, "m")}, _flaky, warmup=_no_warmup)


def _diverging(params):
    from workbench.solve.run import DivergenceError

    t = np.arange(5) * 1e-3
    channels = pd.DataFrame({"time_s": t, "x_m": 2.0 * t})
    raise DivergenceError("runaway energy", 4e-3, "wheelset_1", "wheel_rail_1", channels, {})


# Diverges at t = 4 ms after 5 output rows, as the engine's run() does.
DIVERGING = Scenario("test_diverging", {"x": ParameterSpec(0.0, "m")}, _diverging)


def _buggy(params):
    raise IndexError("index 7 is out of bounds for axis 0 with size 3")


# A defect in the scenario code (not the user's input).
BUGGY = Scenario("test_buggy", {"x": ParameterSpec(0.0, "m")}, _buggy)
