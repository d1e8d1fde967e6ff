"""Validation of physical parameters.

Every constructor of an element or law checks its input here, so that a bad
value fails at once with an error naming the parameter, the value received and
what is allowed, instead of surfacing later as a NaN in a run.
"""

from __future__ import annotations

import math
from numbers import Real


class ParameterError(ValueError):
    """A parameter value outside its physical range."""

    def __init__(self, name: str, value, allowed: str, unit: str = ""):
        self.name, self.value, self.allowed = name, value, allowed
        unit_txt = f" {unit}" if unit else ""
        super().__init__(f"parameter {name!r} = {value!r}{unit_txt} is not allowed: must be {allowed}")


def real(name: str, value, unit: str = "") -> float:
    """Any real number as a float, infinities included (NaN and non-numbers are refused)."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ParameterError(name, value, "a real number", unit)
    x = float(value)
    if math.isnan(x):
        raise ParameterError(name, value, "a number (got NaN)", unit)
    return x



def finite(name: str, value, unit: str = "") -> float:
    """Any finite real number."""
    x = real(name, value, unit)
    if not math.isfinite(x):
        raise ParameterError(name, value, "finite", unit)
    return x


def positive(name: str, value, unit: str = "") -> float:
    """A finite number > 0 (lengths, stiffnesses, masses)."""
    x = real(name, value, unit)
    if not (math.isfinite(x) and x > 0.0):
        raise ParameterError(name, value, "finite and > 0", unit)
    return x


def non_negative(name: str, value, unit: str = "") -> float:
    """A finite number >= 0 (damping, clearances, friction coefficients)."""
    x = real(name, value, unit)
    if not (math.isfinite(x) and x >= 0.0):
        raise ParameterError(name, value, "finite and >= 0", unit)
    return x


def in_range(name: str, value, low: float, high: float, *, low_open: bool = False,
             high_open: bool = False, unit: str = "") -> float:
    """A number in an interval, e.g. restitution in (0, 1]."""
    x = real(name, value, unit)
    ok_low = x > low if low_open else x >= low
    ok_high = x < high if high_open else x <= high
    if not (math.isfinite(x) and ok_low and ok_high):
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        raise ParameterError(name, value, f"in {interval}", unit)
    return x


def choice(name: str, value, allowed) -> object:
    """One of a fixed set of options."""
    if value not in allowed:
        raise ParameterError(name, value, "one of " + ", ".join(repr(a) for a in allowed))
    return value
