"""The one table of unit spellings a data file may use, with their factor to SI and their quantity.

A value is converted as ``float(value) * factor``, nothing else, so that a
number reads the same wherever it is loaded. A spelling not listed here is an
error; so is a spelling of the wrong quantity (a mass given in ``"m"``).

The specific running resistances of the Davis formula stay in their customary
units (N/kN, with the speed in km/h): their factor is 1 and their "SI unit" is
that customary one, because the LTD model is written in them.
"""

from __future__ import annotations

import math

#: Unit spelling -> (factor to SI, quantity).
UNITS = {
    "m": (1.0, "length"), "mm": (1e-3, "length"), "km": (1e3, "length"),
    "kg": (1.0, "mass"), "t": (1e3, "mass"),
    "kg m^2": (1.0, "inertia"), "t m^2": (1e3, "inertia"),
    "s": (1.0, "time"),
    "N/m": (1.0, "stiffness"), "N/mm": (1e3, "stiffness"), "kN/m": (1e3, "stiffness"),
    "kN/mm": (1e6, "stiffness"), "MN/m": (1e6, "stiffness"),
    "N s/m": (1.0, "damping"), "kN s/m": (1e3, "damping"), "MN s/m": (1e6, "damping"),
    "N m/rad": (1.0, "rotational stiffness"), "kN m/rad": (1e3, "rotational stiffness"),
    "MN m/rad": (1e6, "rotational stiffness"),
    "N/rad": (1.0, "force per angle"),
    "N": (1.0, "force"), "kN": (1e3, "force"), "MN": (1e6, "force"),
    "N m": (1.0, "moment"), "kN m": (1e3, "moment"),
    "m/s": (1.0, "velocity"), "mm/s": (1e-3, "velocity"), "km/h": (1.0 / 3.6, "velocity"),
    "rad": (1.0, "angle"), "deg": (math.pi / 180.0, "angle"),
    "-": (1.0, "dimensionless"), "%": (1e-2, "dimensionless"), "permille": (1e-3, "dimensionless"),
    "Pa": (1.0, "pressure"), "MPa": (1e6, "pressure"),
    "kg/m^3": (1.0, "density"),
    "kg/m": (1.0, "mass per length"),
    "m^2": (1.0, "area"),
    "m^4": (1.0, "second moment of area"),
    "N/m^1.5": (1.0, "Hertz constant"),
    "N/m^3": (1.0, "bedding modulus"), "N/mm^3": (1e9, "bedding modulus"),
    "N/kN": (1.0, "specific resistance"),
    "N/kN/(km/h)": (1.0, "specific resistance per speed"),
    "N/kN/(km/h)^2": (1.0, "specific resistance per speed squared"),
    "N/kN m": (1.0, "curve resistance coefficient"),
}

#: Quantity -> the unit the workbench holds it in (SI but for the Davis resistances).
SI_UNIT = {q: u for u, (f, q) in UNITS.items() if f == 1.0}


class UnitError(ValueError):
    """A unit spelling that is unknown, or of another quantity than the one expected."""

    def __init__(self, unit, quantity, problem: str):
        self.unit, self.quantity, self.allowed = unit, quantity, units_of(quantity)
        super().__init__(problem)


def _quantities(quantity) -> tuple:
    quantities = (quantity,) if isinstance(quantity, str) else tuple(quantity)
    for q in quantities:
        if q not in SI_UNIT:
            raise KeyError(f"{q!r} is not a quantity of workbench.params.units; known: {sorted(SI_UNIT)}")
    return quantities


def units_of(quantity) -> list:
    """The spellings of a quantity (or of any of a tuple of quantities), in table order."""
    quantities = _quantities(quantity)
    return [u for u, (_, q) in UNITS.items() if q in quantities]


def describe(quantity) -> str:
    """``'a length'`` or ``'a stiffness or a Hertz constant'``, for messages."""
    return " or ".join(f"a {q}" for q in _quantities(quantity))


def factor(unit, quantity) -> float:
    """Factor from ``unit`` to SI for a value of ``quantity`` (a name or a tuple of acceptable names).

    Raises
    ------
    UnitError
        The unit is not in :data:`UNITS`, or it is a unit of another quantity.
    """
    quantities = _quantities(quantity)
    if not isinstance(unit, str) or unit not in UNITS:
        raise UnitError(unit, quantity, f"unit {unit!r} is not known; units for {describe(quantity)}: "
                                        f"{units_of(quantity)}")
    f, q = UNITS[unit]
    if q not in quantities:
        raise UnitError(unit, quantity, f"unit {unit!r} is a {q}, but this key is {describe(quantity)} "
                                        f"(units: {units_of(quantity)})")
    return f


def to_si(value, unit, quantity) -> float:
    """``float(value) * factor(unit, quantity)``: a value of ``quantity`` given in ``unit``, in SI."""
    return float(value) * factor(unit, quantity)
