"""Scenario protocol and registry: what a sweep can run.

A scenario is a named function of a flat parameter record::

    Scenario(name, parameters={name: ParameterSpec(...)}, run=f)
    f(params: dict) -> ScenarioResult(summary={metric: value}, channels=DataFrame | None)

The parameter specs state default, unit, bounds and kind, so a sweep can check
every case before any runs and a map can label its axes. Summary metric names
carry their unit (``max_force_N``, ``contact_time_s``; dimensionless metrics
are declared with unit ``-`` in ``Scenario.metrics``). Channels are time
histories, one column per channel, names with units as well.

Each study is a module ``workbench.studies.<key>`` (``vehicle_curve``,
``x2000_guidance``, ``overturning_guard_rail``, ...) that registers its
scenario under its key, the same key as its ``notebooks/`` and ``data/``
folders; ``workbench run <key>`` runs one case. The registry finds them by
importing every public module of the ``workbench.studies`` package when it
is first asked (:func:`names`, :func:`get`); it knows no module of another
layer.

Scenarios are found by registered name (:func:`get`) or, for one defined
outside the registry (a test module, a user package), by a
``"package.module:attribute"`` reference (:func:`resolve`); the module must
be importable wherever the cases run (worker processes, Dask workers).
"""

from __future__ import annotations

import importlib
import math
import numbers
import pkgutil
import re
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Callable, Mapping

from ..params import ParameterError

if TYPE_CHECKING:  # pandas is only needed by scenarios that return channels
    import pandas as pd

KINDS = ("float", "int", "bool", "str")

# Record columns the sweep writes itself; a summary metric may not take these names.
RESERVED_COLUMNS = frozenset({
    "case_id", "scenario", "status", "error_type", "error", "traceback", "wall_time_s",
    "started_utc", "finished_utc", "worker", "workbench_version", "git_revision", "channels",
})
PARAM_PREFIX = "param."

# Scenario keys that were renamed: an old key gets an error that names the new one (never an alias).
RENAMED = MappingProxyType({"overturning": "overturning_guard_rail", "x2000_tierp_ajf": "x2000_guidance"})
_REGISTRY: dict[str, "Scenario"] = {}
_builtins_loaded = False

_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")


class UnknownScenario(KeyError):
    """A scenario name or reference that cannot be found; the message lists the known ones."""

    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0])


class UnknownParameter(ParameterError):
    """A parameter name the scenario does not have; the message lists the known ones."""

    def __init__(self, unknown: list[str], scenario: str, known, where: str = ""):
        self.name, self.value = ", ".join(unknown), None
        self.allowed = "one of " + ", ".join(sorted(known))
        place = f" (in {where})" if where else ""
        ValueError.__init__(self, f"unknown parameter{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))}"
                                  f"{place} for scenario {scenario!r}; known: {', '.join(sorted(known))}")


class Divergence(RuntimeError):
    """Raised by a scenario whose solution blew up; the sweep records the case as failed."""


@dataclass(frozen=True)
class ParameterSpec:
    """One scenario parameter: default, unit, allowed values.

    Parameters
    ----------
    default : float, int, bool or str
        Value used when a case does not set the parameter; must itself be allowed.
    unit : str
        SI unit, ``"-"`` for dimensionless quantities, ``""`` for switches and choices.
    low, high : float or None
        Bounds for ``float`` and ``int`` parameters; None leaves that side open-ended.
    doc : str
        What the parameter is, with its source where it has one.
    kind : str
        ``"float"``, ``"int"``, ``"bool"`` or ``"str"``.
    choices : tuple of str or None
        Allowed values of a ``"str"`` parameter (None: any string).
    low_open, high_open : bool
        Exclude the bound itself, e.g. a restitution in (0, 1].
    """

    default: Any
    unit: str = "-"
    low: float | None = None
    high: float | None = None
    doc: str = ""
    kind: str = "float"
    choices: tuple | None = None
    low_open: bool = False
    high_open: bool = False

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ParameterError("kind", self.kind, "one of " + ", ".join(map(repr, KINDS)))
        if self.choices is not None:
            if self.kind != "str":
                raise ParameterError("choices", self.choices, f"None for a {self.kind!r} parameter (choices are for kind 'str')")
            object.__setattr__(self, "choices", tuple(self.choices))
            if not self.choices:
                raise ParameterError("choices", self.choices, "a non-empty tuple of strings")
        if self.kind in ("bool", "str") and (self.low is not None or self.high is not None):
            raise ParameterError("low/high", (self.low, self.high), f"None for a {self.kind!r} parameter")
        for side in ("low", "high"):
            bound = getattr(self, side)
            if bound is not None and (isinstance(bound, bool) or not isinstance(bound, numbers.Real)
                                      or math.isnan(bound)):
                raise ParameterError(side, bound, "a real number or None")
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise ParameterError("high", self.high, f"> low = {self.low!r}")
        self.validate("default", self.default)

    def allowed(self) -> str:
        """Human-readable description of the allowed values."""
        if self.kind == "bool":
            return "True or False"
        if self.kind == "str":
            return "a string" if self.choices is None else "one of " + ", ".join(map(repr, self.choices))
        lo = "-inf" if self.low is None else f"{self.low:g}"
        hi = "inf" if self.high is None else f"{self.high:g}"
        left = "(" if (self.low_open or self.low is None) else "["
        right = ")" if (self.high_open or self.high is None) else "]"
        what = "a finite real number" if self.kind == "float" else "an integer"
        return f"{what} in {left}{lo}, {hi}{right}"

    def contains(self, x: float) -> bool:
        """True when the number ``x`` lies within the bounds (type not checked)."""
        if self.low is not None and (x < self.low or (self.low_open and x == self.low)):
            return False
        if self.high is not None and (x > self.high or (self.high_open and x == self.high)):
            return False
        return True

    def validate(self, name: str, value):
        """The value in its canonical Python type, or ParameterError naming ``name``.

        Floats become ``float``, integers ``int``, booleans ``bool`` (NumPy scalars
        included), so that equal values give equal case ids.
        """
        unit = self.unit if self.unit not in ("", "-") else ""
        if self.kind == "float":
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ParameterError(name, value, self.allowed(), unit)
            x = float(value)
            if not math.isfinite(x) or not self.contains(x):
                raise ParameterError(name, value, self.allowed(), unit)
            return 0.0 if x == 0.0 else x  # -0.0 and 0.0 are one case
        if self.kind == "int":
            if isinstance(value, bool) or not isinstance(value, numbers.Integral):
                raise ParameterError(name, value, self.allowed(), unit)
            i = int(value)
            if not self.contains(i):
                raise ParameterError(name, value, self.allowed(), unit)
            return i
        if self.kind == "bool":
            if type(value).__name__ not in ("bool", "bool_"):  # bool or numpy.bool_, never 0/1
                raise ParameterError(name, value, self.allowed())
            return bool(value)
        if not isinstance(value, str) or (self.choices is not None and value not in self.choices):
            raise ParameterError(name, value, self.allowed())
        return str(value)

    def parse(self, name: str, text: str):
        """Value from its text form (command line): ``1e9``, ``3``, ``true``, ``flores``."""
        text = text.strip()
        try:
            if self.kind == "float":
                value = float(text)
            elif self.kind == "int":
                value = int(text)
            elif self.kind == "bool":
                low = text.lower()
                if low not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(text)
                value = low in ("true", "1", "yes")
            else:
                value = text
        except ValueError:
            raise ParameterError(name, text, self.allowed(), self.unit if self.unit not in ("", "-") else "") from None
        return self.validate(name, value)


@dataclass(frozen=True)
class ScenarioResult:
    """What one case returns.

    Parameters
    ----------
    summary : mapping of str to float, int, bool or str
        Scalar metrics; names carry units (``max_force_N``).
    channels : pandas.DataFrame or None
        Time histories, one column per channel (``time_s``, ``contact_force_N``, ...).
    """

    summary: Mapping[str, Any]
    channels: "pd.DataFrame | None" = None


@dataclass(frozen=True)
class Scenario:
    """A named, parametrised computation a sweep can run.

    Parameters
    ----------
    name : str
        Registry key; part of every case id.
    parameters : mapping of str to ParameterSpec
        Every parameter the run function reads.
    run : callable
        ``run(params: dict) -> ScenarioResult``; ``params`` holds every parameter,
        defaults filled in and validated. Must be a module-level function (or
        otherwise picklable) to run in worker processes.
    doc : str
        What the scenario computes.
    metrics : mapping of str to str, optional
        Declared summary metrics, name -> unit and meaning (``"[-] rebound / impact
        speed"``). When given, every run must return exactly these.
    warmup : callable, optional
        ``warmup()``, called once in each worker before its first case (compile or
        load kernels), so that start-up cost is not booked to the first case.
    """

    name: str
    parameters: Mapping[str, ParameterSpec]
    run: Callable[[dict], ScenarioResult]
    doc: str = ""
    metrics: Mapping[str, str] | None = None
    warmup: Callable[[], None] | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not _NAME_RE.match(self.name):
            raise ParameterError("name", self.name, "a name of letters, digits, '_', '.', '-', not starting with a digit")
        if not callable(self.run):
            raise ParameterError("run", self.run, "a callable run(params) -> ScenarioResult")
        if self.warmup is not None and not callable(self.warmup):
            raise ParameterError("warmup", self.warmup, "None or a callable warmup()")
        specs = dict(self.parameters)
        for key, spec in specs.items():
            if not isinstance(key, str) or not key.isidentifier():
                raise ParameterError("parameters", key, "parameter names that are Python identifiers")
            if not isinstance(spec, ParameterSpec):
                raise ParameterError(f"parameters[{key!r}]", spec, "a ParameterSpec")
        object.__setattr__(self, "parameters", MappingProxyType(specs))
        if self.metrics is not None:
            metrics = dict(self.metrics)
            clash = sorted(set(metrics) & RESERVED_COLUMNS)
            if clash:
                raise ParameterError("metrics", clash, "names other than the record's own columns " + ", ".join(sorted(RESERVED_COLUMNS)))
            object.__setattr__(self, "metrics", MappingProxyType(metrics))

    def __reduce__(self):  # MappingProxyType does not pickle; rebuild from plain dicts
        metrics = None if self.metrics is None else dict(self.metrics)
        return (Scenario, (self.name, dict(self.parameters), self.run, self.doc, metrics, self.warmup))

    def defaults(self) -> dict:
        """Every parameter at its default."""
        return {k: s.default for k, s in self.parameters.items()}

    def check_names(self, names, where: str = "") -> None:
        """UnknownParameter (a ParameterError) for any name that is not a parameter of this scenario."""
        unknown = [n for n in names if n not in self.parameters]
        if unknown:
            raise UnknownParameter(unknown, self.name, self.parameters, where)

    def resolve(self, params: Mapping | None = None) -> dict:
        """Full parameter record: defaults overlaid with ``params``, validated, sorted by name."""
        params = dict(params or {})
        self.check_names(params)
        full = self.defaults()
        full.update(params)
        return {k: self.parameters[k].validate(k, full[k]) for k in sorted(full)}

    def __call__(self, **params) -> ScenarioResult:
        """Run one case directly (validated), e.g. from a notebook slider."""
        result = self.run(self.resolve(params))
        check_result(self, result)
        return result


def plain_scalar(value):
    """NumPy scalars to Python scalars; anything else unchanged."""
    item = getattr(value, "item", None)
    if item is not None and getattr(value, "shape", None) == ():
        return item()
    return value


def check_result(scenario: Scenario, result) -> tuple[dict, list[str]]:
    """Validated summary (plain Python scalars) and the names of its non-finite metrics.

    Raises TypeError or ValueError when the run returned something a record cannot hold.
    """
    if not isinstance(result, ScenarioResult):
        raise TypeError(f"scenario {scenario.name!r} returned {type(result).__name__}, expected ScenarioResult")
    summary = {}
    for key, value in dict(result.summary).items():
        if not isinstance(key, str) or not key or key in RESERVED_COLUMNS or key.startswith(PARAM_PREFIX):
            raise ValueError(f"scenario {scenario.name!r} returned metric name {key!r}: names must be non-empty "
                             f"strings, not starting with {PARAM_PREFIX!r}, other than " + ", ".join(sorted(RESERVED_COLUMNS)))
        value = plain_scalar(value)
        # None: the metric does not apply to this case (e.g. the time of a derailment that did not
        # happen); stored as null, unlike NaN, which is a computed non-finite value (divergence)
        if value is not None and not isinstance(value, (bool, int, float, str)):
            raise TypeError(f"scenario {scenario.name!r} metric {key!r} = {value!r} is a {type(value).__name__}; "
                            "metrics must be float, int, bool, str or None (not applicable)")
        summary[key] = value
    if scenario.metrics is not None and set(summary) != set(scenario.metrics):
        missing = sorted(set(scenario.metrics) - set(summary))
        extra = sorted(set(summary) - set(scenario.metrics))
        raise ValueError(f"scenario {scenario.name!r} returned metrics that differ from the declared ones: "
                         f"missing {missing}, undeclared {extra}")
    if result.channels is not None:
        import pandas as pd

        if not isinstance(result.channels, pd.DataFrame):
            raise TypeError(f"scenario {scenario.name!r} channels are a {type(result.channels).__name__}, "
                            "expected a pandas DataFrame or None")
    nonfinite = [k for k, v in summary.items() if isinstance(v, float) and not math.isfinite(v)]
    return summary, nonfinite


def study_modules() -> list[str]:
    """Names of the modules of the ``workbench.studies`` package (public ones: not starting with ``_``)."""
    package = importlib.import_module(__package__)
    return sorted(f"{__package__}.{m.name}" for m in pkgutil.iter_modules(package.__path__)
                  if not m.name.startswith("_"))


def _load_builtins() -> None:
    """Import every study module once, so that each registers its scenario."""
    global _builtins_loaded
    if not _builtins_loaded:
        _builtins_loaded = True
        for module in study_modules():
            importlib.import_module(module)


def register(scenario: Scenario, *, replace: bool = False) -> Scenario:
    """Add a scenario to the registry under its name and return it.

    A second, different scenario under a taken name is refused unless ``replace``.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"register() takes a Scenario, got {type(scenario).__name__}")
    old = _REGISTRY.get(scenario.name)
    if old is not None and old is not scenario and not replace:
        raise ValueError(f"a different scenario is already registered as {scenario.name!r}; pass replace=True to replace it")
    _REGISTRY[scenario.name] = scenario
    return scenario


def names() -> list[str]:
    """Names of the registered scenarios, sorted."""
    _load_builtins()
    return sorted(_REGISTRY)


def get(name: str) -> Scenario:
    """The registered scenario called ``name``; UnknownScenario (a KeyError) listing the known ones.

    A study key is looked up by importing that study's module alone (``workbench run vehicle_curve`` does
    not import the other studies: a second less of a warm start); anything else loads every study.
    """
    if name not in _REGISTRY and f"{__package__}.{name}" in study_modules():
        importlib.import_module(f"{__package__}.{name}")
    if name not in _REGISTRY:
        _load_builtins()
    try:
        return _REGISTRY[name]
    except KeyError:
        renamed = f" (renamed: the key is now {RENAMED[name]!r})" if name in RENAMED else ""
        raise UnknownScenario(f"no scenario {name!r}{renamed}; registered: {', '.join(names()) or '(none)'}; "
                              "or give a 'package.module:attribute' reference") from None


def resolve(ref: "str | Scenario") -> Scenario:
    """A Scenario from itself, a registered name, or a ``"package.module:attribute"`` reference."""
    if isinstance(ref, Scenario):
        return ref
    if not isinstance(ref, str):
        raise TypeError(f"a scenario is a Scenario, a registered name or 'module:attribute', got {type(ref).__name__}")
    if ":" not in ref:
        return get(ref)
    module_name, _, attr = ref.partition(":")
    try:
        obj = importlib.import_module(module_name)
    except ImportError as exc:
        raise UnknownScenario(f"scenario reference {ref!r}: cannot import module {module_name!r} ({exc})") from exc
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise UnknownScenario(f"scenario reference {ref!r}: module {module_name!r} has no attribute {attr!r}") from None
    if not isinstance(obj, Scenario):
        raise UnknownScenario(f"scenario reference {ref!r} is a {type(obj).__name__}, not a Scenario")
    return obj
