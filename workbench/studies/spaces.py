"""Parameter spaces of a sweep: grids, case lists, sampled designs, threshold searches.

Every space turns into cases (:class:`Case`: a stable id and the full
parameter record) against a scenario, and every case is validated against the
scenario's parameter specs before any case runs.

Static spaces (all cases known up front):

- :class:`Grid` -- full factorial of axis values, first axis slowest;
- :class:`Cases` -- an explicit list of parameter records;
- :class:`LatinHypercube`, :class:`MonteCarlo` -- ``n`` samples from stated
  distributions (:class:`Uniform`, :class:`Normal`, :class:`LogNormal`,
  :class:`TruncatedNormal`, :class:`Choice`), seeded, so the same space gives
  the same cases;
- :class:`Product` -- the cross product of static spaces.

Adaptive: :class:`Bisection` -- per outer case, the value of one parameter
at which a boolean or thresholded metric flips, to a stated tolerance; each
evaluation is an ordinary case (recorded, resumable).

Case id: the first 16 hex digits of SHA-256 over the scenario name and the
sorted, canonical parameter values (floats by their exact ``repr``). The same
case always gets the same id, in any process, which is what makes resume exact.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import numbers
from dataclasses import dataclass, fields
from types import MappingProxyType
from typing import Any, Mapping, Sequence

import numpy as np

from ..params import ParameterError
from .scenarios import ParameterSpec, Scenario, plain_scalar

__all__ = [
    "Space", "Case", "case_id", "Grid", "Cases", "Product", "LatinHypercube", "MonteCarlo", "Bisection",
    "Uniform", "Normal", "LogNormal", "TruncatedNormal", "Choice",
]


def case_id(scenario_name: str, params: Mapping[str, Any]) -> str:
    """Stable id of a case: hash of the scenario name and the sorted parameter values.

    ``params`` should be the full, validated record (:meth:`Scenario.resolve`), so
    that a default written out and a default left implicit are the same case.
    """
    payload = json.dumps([scenario_name, sorted(params.items())], separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(payload.encode("utf-8")).hexdigest()[:16]


@dataclass(frozen=True)
class Case:
    """One run: its id and its full, validated parameter record."""

    case_id: str
    params: Mapping[str, Any]

    @classmethod
    def of(cls, scenario: Scenario, overrides: Mapping[str, Any]) -> "Case":
        full = scenario.resolve(overrides)
        return cls(case_id(scenario.name, full), MappingProxyType(full))

    def __reduce__(self):
        return (Case, (self.case_id, dict(self.params)))


def _frozen(mapping) -> MappingProxyType:
    return MappingProxyType(dict(mapping))


# ---------------------------------------------------------------- distributions

def _real(owner: str, name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(float(value)):
        raise ParameterError(f"{owner}.{name}", value, "a finite real number")
    return float(value)


def _clip_unit(u: np.ndarray) -> np.ndarray:
    # u = 0 is possible (probability ~2^-53) and maps to -inf for unbounded laws:
    # move it to the smallest positive double, stated here rather than hidden.
    return np.where(u <= 0.0, np.nextafter(0.0, 1.0), u)


class _Distribution:
    """A 1-D law sampled by inverse transform: ``ppf(u)`` for u in (0, 1)."""

    def support(self) -> tuple[float, float]:
        raise NotImplementedError

    def ppf(self, u: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def check_for(self, name: str, spec: ParameterSpec) -> None:
        """ParameterError when samples could fall outside the parameter's allowed values."""
        if spec.kind not in ("float", "int"):
            raise ParameterError(name, self, f"a Choice for a {spec.kind!r} parameter "
                                 f"(continuous distributions need a float or int parameter)")
        lo, hi = self.support()
        if not (spec.contains(lo) and spec.contains(hi)) or (spec.low is not None and lo == -math.inf) \
                or (spec.high is not None and hi == math.inf):
            hint = " (use TruncatedNormal or Uniform inside the bounds)" if (math.isinf(lo) or math.isinf(hi)) else ""
            raise ParameterError(name, self, f"a distribution whose support [{lo:g}, {hi:g}] lies within the "
                                 f"parameter's {spec.allowed()}{hint}", spec.unit if spec.unit not in ("", "-") else "")


@dataclass(frozen=True)
class Uniform(_Distribution):
    """Uniform on [low, high]."""

    low: float
    high: float

    def __post_init__(self):
        lo, hi = _real("Uniform", "low", self.low), _real("Uniform", "high", self.high)
        if not lo < hi:
            raise ParameterError("Uniform.high", self.high, f"> low = {self.low!r}")

    def support(self):
        return float(self.low), float(self.high)

    def ppf(self, u):
        return self.low + (self.high - self.low) * np.asarray(u)


@dataclass(frozen=True)
class Normal(_Distribution):
    """Normal with mean and standard deviation (unbounded: only for unbounded parameters)."""

    mean: float
    std: float

    def __post_init__(self):
        _real("Normal", "mean", self.mean)
        if not _real("Normal", "std", self.std) > 0.0:
            raise ParameterError("Normal.std", self.std, "> 0")

    def support(self):
        return -math.inf, math.inf

    def ppf(self, u):
        from scipy import stats

        return stats.norm.ppf(_clip_unit(np.asarray(u)), loc=self.mean, scale=self.std)


@dataclass(frozen=True)
class LogNormal(_Distribution):
    """Log-normal: ln X ~ Normal(mu, sigma); median exp(mu), support (0, inf)."""

    mu: float
    sigma: float

    def __post_init__(self):
        _real("LogNormal", "mu", self.mu)
        if not _real("LogNormal", "sigma", self.sigma) > 0.0:
            raise ParameterError("LogNormal.sigma", self.sigma, "> 0")

    def support(self):
        return 0.0, math.inf

    def check_for(self, name, spec):
        # the support is open at 0: a parameter bounded by 0 (open or closed) is fine
        if spec.kind in ("float", "int") and spec.low == 0.0 and spec.high is None:
            return
        super().check_for(name, spec)

    def ppf(self, u):
        from scipy import stats

        return stats.lognorm.ppf(_clip_unit(np.asarray(u)), s=self.sigma, scale=math.exp(self.mu))


@dataclass(frozen=True)
class TruncatedNormal(_Distribution):
    """Normal(mean, std) restricted to [low, high]."""

    mean: float
    std: float
    low: float
    high: float

    def __post_init__(self):
        _real("TruncatedNormal", "mean", self.mean)
        if not _real("TruncatedNormal", "std", self.std) > 0.0:
            raise ParameterError("TruncatedNormal.std", self.std, "> 0")
        lo, hi = _real("TruncatedNormal", "low", self.low), _real("TruncatedNormal", "high", self.high)
        if not lo < hi:
            raise ParameterError("TruncatedNormal.high", self.high, f"> low = {self.low!r}")

    def support(self):
        return float(self.low), float(self.high)

    def ppf(self, u):
        from scipy import stats

        a, b = (self.low - self.mean) / self.std, (self.high - self.mean) / self.std
        x = stats.truncnorm.ppf(np.asarray(u), a, b, loc=self.mean, scale=self.std)
        return np.clip(x, self.low, self.high)  # ppf rounding can step an ulp past a bound


@dataclass(frozen=True)
class Choice(_Distribution):
    """One of ``values`` with optional ``weights`` (any parameter kind)."""

    values: tuple
    weights: tuple | None = None

    def __post_init__(self):
        object.__setattr__(self, "values", tuple(self.values))
        if not self.values:
            raise ParameterError("Choice.values", self.values, "a non-empty sequence")
        if self.weights is not None:
            w = tuple(float(x) for x in self.weights)
            if len(w) != len(self.values) or not all(math.isfinite(x) and x >= 0 for x in w) or sum(w) <= 0:
                raise ParameterError("Choice.weights", self.weights,
                                     f"{len(self.values)} finite weights >= 0 with a positive sum")
            object.__setattr__(self, "weights", w)

    def check_for(self, name, spec):
        for v in self.values:
            spec.validate(name, v)

    def ppf(self, u):
        w = np.ones(len(self.values)) if self.weights is None else np.asarray(self.weights)
        edges = np.cumsum(w) / w.sum()
        idx = np.minimum(np.searchsorted(edges, np.asarray(u), side="right"), len(self.values) - 1)
        return [self.values[i] for i in idx]


# ---------------------------------------------------------------- static spaces

def _thaw(v):
    if isinstance(v, MappingProxyType):
        return {k: _thaw(x) for k, x in v.items()}
    if isinstance(v, tuple):
        return tuple(_thaw(x) for x in v)
    return v


class Space:
    """Base of every parameter space: a set of parameter overrides; ``points(scenario)`` lists them, validated."""

    def __reduce__(self):  # read-only mappings do not pickle: rebuild from plain values
        return (type(self), tuple(_thaw(getattr(self, f.name)) for f in fields(self)))

    def names(self) -> set[str]:
        raise NotImplementedError

    def points(self, scenario: Scenario) -> list[dict]:
        raise NotImplementedError

    def describe(self) -> dict:
        raise NotImplementedError


@dataclass(frozen=True)
class Grid(Space):
    """Full factorial over ``axes`` (name -> values); the first axis varies slowest."""

    axes: Mapping[str, Sequence]

    def __post_init__(self):
        axes = {}
        for k, vals in dict(self.axes).items():
            if isinstance(vals, (str, bytes)) or not hasattr(vals, "__iter__"):
                raise ParameterError(f"Grid.axes[{k!r}]", vals, "a sequence of values (a one-value axis is [value])")
            axes[k] = tuple(plain_scalar(v) for v in vals)
        if not axes:
            raise ParameterError("Grid.axes", {}, "at least one axis name -> values")
        empty = [k for k, v in axes.items() if len(v) == 0]
        if empty:
            raise ParameterError(f"Grid.axes[{empty[0]!r}]", [], "a non-empty sequence of values")
        object.__setattr__(self, "axes", _frozen(axes))

    def names(self):
        return set(self.axes)

    def points(self, scenario):
        scenario.check_names(self.axes, "Grid")
        keys = list(self.axes)
        for k in keys:  # check each axis value once, naming the axis
            for v in self.axes[k]:
                scenario.parameters[k].validate(k, v)
        return [dict(zip(keys, combo)) for combo in itertools.product(*(self.axes[k] for k in keys))]

    def describe(self):
        return {"grid": {k: list(v) for k, v in self.axes.items()}}


@dataclass(frozen=True)
class Cases(Space):
    """An explicit list of parameter records (each a mapping of overrides)."""

    cases: Sequence[Mapping]

    def __post_init__(self):
        cases = tuple(_frozen(c) for c in self.cases)
        if not cases:
            raise ParameterError("Cases.cases", [], "a non-empty list of parameter mappings")
        object.__setattr__(self, "cases", cases)

    def names(self):
        return set().union(*(c.keys() for c in self.cases))

    def points(self, scenario):
        for i, c in enumerate(self.cases):
            scenario.check_names(c, f"Cases.cases[{i}]")
        return [dict(c) for c in self.cases]

    def describe(self):
        return {"cases": [dict(c) for c in self.cases]}


@dataclass(frozen=True)
class _Sampled(Space):
    distributions: Mapping[str, _Distribution]
    n: int
    seed: int

    def __post_init__(self):
        kind = type(self).__name__
        dists = dict(self.distributions)
        if not dists:
            raise ParameterError(f"{kind}.distributions", {}, "at least one parameter name -> distribution")
        for k, d in dists.items():
            if not isinstance(d, _Distribution):
                raise ParameterError(f"{kind}.distributions[{k!r}]", d,
                                     "a Uniform, Normal, LogNormal, TruncatedNormal or Choice")
        if isinstance(self.n, bool) or not isinstance(self.n, numbers.Integral) or self.n < 1:
            raise ParameterError(f"{kind}.n", self.n, "an integer >= 1")
        if isinstance(self.seed, bool) or not isinstance(self.seed, numbers.Integral) or self.seed < 0:
            raise ParameterError(f"{kind}.seed", self.seed, "an integer >= 0 (sampling is always seeded)")
        object.__setattr__(self, "distributions", _frozen(dists))

    def names(self):
        return set(self.distributions)

    def _unit_samples(self, d: int) -> np.ndarray:
        raise NotImplementedError

    def points(self, scenario):
        scenario.check_names(self.distributions, type(self).__name__)
        keys = sorted(self.distributions)  # fixed dimension order: same space, same samples
        for k in keys:
            self.distributions[k].check_for(k, scenario.parameters[k])
        u = self._unit_samples(len(keys))
        cols = {}
        for j, k in enumerate(keys):
            x = self.distributions[k].ppf(u[:, j])
            if scenario.parameters[k].kind == "int" and not isinstance(self.distributions[k], Choice):
                x = np.rint(x).astype(np.int64)  # integer parameters take the nearest integer
            cols[k] = [plain_scalar(v) for v in x]
        return [{k: cols[k][i] for k in keys} for i in range(self.n)]

    def describe(self):
        return {type(self).__name__: {"n": int(self.n), "seed": int(self.seed),
                                      "distributions": {k: repr(d) for k, d in sorted(self.distributions.items())}}}


@dataclass(frozen=True)
class LatinHypercube(_Sampled):
    """``n`` Latin-hypercube samples (one per stratum in each dimension), seeded.

    Dimensions are taken in sorted parameter-name order; each marginal is the
    stated distribution, reached by inverse transform of the stratified uniforms.
    """

    def _unit_samples(self, d):
        from scipy.stats import qmc

        return qmc.LatinHypercube(d, rng=np.random.default_rng(int(self.seed))).random(int(self.n))


@dataclass(frozen=True)
class MonteCarlo(_Sampled):
    """``n`` independent samples from the stated distributions, seeded."""

    def _unit_samples(self, d):
        return np.random.default_rng(int(self.seed)).random((int(self.n), d))


@dataclass(frozen=True)
class Product(Space):
    """Cross product of static spaces over disjoint parameters (the last varies fastest)."""

    spaces: tuple

    def __init__(self, *spaces):
        object.__setattr__(self, "spaces", tuple(spaces))
        self.__post_init__()

    def __post_init__(self):
        if len(self.spaces) < 1:
            raise ParameterError("Product.spaces", (), "at least one space")
        seen: set[str] = set()
        for s in self.spaces:
            if not isinstance(s, Space) or isinstance(s, Bisection):
                raise ParameterError("Product.spaces", s, "static spaces (Grid, Cases, LatinHypercube, MonteCarlo, Product)")
            overlap = seen & s.names()
            if overlap:
                raise ParameterError("Product.spaces", sorted(overlap), "spaces over disjoint parameters")
            seen |= s.names()

    def __reduce__(self):
        return (Product, self.spaces)

    def names(self):
        return set().union(*(s.names() for s in self.spaces))

    def points(self, scenario):
        parts = [s.points(scenario) for s in self.spaces]
        return [{k: v for p in combo for k, v in p.items()} for combo in itertools.product(*parts)]

    def describe(self):
        return {"product": [s.describe() for s in self.spaces]}


# ---------------------------------------------------------------- adaptive: bisection

@dataclass(frozen=True)
class Bisection(Space):
    """Per outer case, where along ``parameter`` a criterion flips, to ``tol``.

    The criterion is ``summary[metric]`` itself (a boolean metric), or
    ``summary[metric] > above``, or ``summary[metric] < below``. It is evaluated
    at both ends of [low, high]; if it differs there, the bracket is halved until
    it is at most ``tol`` wide (for an integer parameter, until the ends are
    adjacent integers). The criterion is assumed to flip once in the range.

    Parameters
    ----------
    parameter : str
        Parameter searched (float or int).
    low, high : float
        Search range, in the parameter's unit.
    tol : float
        Width of the final bracket [parameter unit], > 0.
    metric : str
        Summary metric the criterion reads.
    above, below : float, optional
        Threshold of a numeric metric; give at most one.
    outer : static space, optional
        Outer cases (e.g. a Grid); one search per outer case. None: one search.

    Each search reports the final bracket ``<parameter>_low``/``<parameter>_high``
    (criterion as at ``low`` / as at ``high``), the criterion at the two ends,
    its status (``found``, ``no_flip``, ``failed``) and the evaluations used.
    For a criterion that rises (false at low, true at high) ``<parameter>_high``
    is the lowest evaluated value at which it holds.
    """

    parameter: str
    low: float
    high: float
    tol: float
    metric: str
    above: float | None = None
    below: float | None = None
    outer: Space | None = None

    def __post_init__(self):
        lo, hi = _real("Bisection", "low", self.low), _real("Bisection", "high", self.high)
        if not lo < hi:
            raise ParameterError("Bisection.high", self.high, f"> low = {self.low!r}")
        if not _real("Bisection", "tol", self.tol) > 0.0:
            raise ParameterError("Bisection.tol", self.tol, "> 0")
        if self.above is not None and self.below is not None:
            raise ParameterError("Bisection.below", self.below, "None when 'above' is given (one threshold)")
        for side in ("above", "below"):
            if getattr(self, side) is not None:
                _real("Bisection", side, getattr(self, side))
        if not isinstance(self.metric, str) or not self.metric:
            raise ParameterError("Bisection.metric", self.metric, "the name of a summary metric")
        if self.outer is not None:
            if not isinstance(self.outer, Space) or isinstance(self.outer, Bisection):
                raise ParameterError("Bisection.outer", self.outer, "None or a static space (Grid, Cases, ...)")
            if self.parameter in self.outer.names():
                raise ParameterError("Bisection.outer", self.parameter, "a space that does not set the searched parameter")

    def names(self):
        return {self.parameter} | (self.outer.names() if self.outer is not None else set())

    def check(self, scenario: Scenario) -> None:
        """ParameterError for a parameter the search cannot move along, or ends outside its bounds."""
        scenario.check_names([self.parameter], "Bisection.parameter")
        spec = scenario.parameters[self.parameter]
        if spec.kind not in ("float", "int"):
            raise ParameterError("Bisection.parameter", self.parameter, f"a float or int parameter (it is {spec.kind!r})")
        for side in ("low", "high"):
            v = getattr(self, side)
            spec.validate(self.parameter, int(v) if spec.kind == "int" and float(v).is_integer() else v)
        if scenario.metrics is not None and self.metric not in scenario.metrics:
            raise ParameterError("Bisection.metric", self.metric,
                                 f"a metric of scenario {scenario.name!r}: " + ", ".join(sorted(scenario.metrics)))

    def points(self, scenario):
        """The outer cases (without the searched parameter)."""
        self.check(scenario)
        return self.outer.points(scenario) if self.outer is not None else [{}]

    def max_evaluations(self) -> int:
        """Evaluations one search needs at most: both ends plus the halvings."""
        width = (self.high - self.low) / self.tol
        return 2 + max(0, math.ceil(math.log2(width))) if width > 1 else 2

    def criterion(self, summary: Mapping) -> bool:
        """The criterion on one case's summary; ValueError if the metric is missing or of the wrong type."""
        if self.metric not in summary or summary[self.metric] is None:
            raise ValueError(f"metric {self.metric!r} is not in the case summary")
        v = summary[self.metric]
        if self.above is None and self.below is None:
            if type(v).__name__ not in ("bool", "bool_"):
                raise ValueError(f"metric {self.metric!r} = {v!r} is not boolean; give above= or below=")
            return bool(v)
        if isinstance(v, (bool, str)) or not isinstance(v, numbers.Real) or math.isnan(float(v)):
            raise ValueError(f"metric {self.metric!r} = {v!r} is not a number")
        return float(v) > self.above if self.above is not None else float(v) < self.below

    def describe(self):
        return {"bisection": {"parameter": self.parameter, "low": self.low, "high": self.high, "tol": self.tol,
                              "metric": self.metric, "above": self.above, "below": self.below,
                              "outer": None if self.outer is None else self.outer.describe()}}


SPACES = (Grid, Cases, LatinHypercube, MonteCarlo, Product, Bisection)
