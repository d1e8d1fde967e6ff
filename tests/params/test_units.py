"""The one unit table: factors, quantities and the errors of a wrong unit."""

import math

import pytest

from workbench.params.units import SI_UNIT, UNITS, UnitError, factor, to_si, units_of


def test_every_quantity_has_one_si_spelling_of_factor_one():
    for unit, (f, quantity) in UNITS.items():
        assert f > 0 and quantity in SI_UNIT, unit
    for quantity, si in SI_UNIT.items():
        assert UNITS[si] == (1.0, quantity)


def test_to_si_multiplies_by_the_table_factor_and_nothing_else():
    # bit-identical with float(value) * factor: the loaders relied on exactly this product
    assert to_si(1435, "mm", "length") == 1435 * 1e-3
    assert to_si(73, "km/h", "velocity") == 73.0 * (1.0 / 3.6)
    assert to_si(45, "deg", "angle") == 45.0 * (math.pi / 180.0)
    assert to_si(0.05, "N/mm^3", "bedding modulus") == 0.05 * 1e9


def test_a_quantity_may_accept_the_units_of_several():
    assert factor("N/m^1.5", ("stiffness", "Hertz constant")) == 1.0
    assert factor("MN/m", ("stiffness", "Hertz constant")) == 1e6
    assert units_of(("mass", "time")) == ["kg", "t", "s"]


def test_unknown_unit_lists_the_units_of_the_quantity():
    with pytest.raises(UnitError, match=r"unit 'kNs/m' is not known; units for a damping: \['N s/m', 'kN s/m'"):
        to_si(1.0, "kNs/m", "damping")


def test_unit_of_another_quantity_is_refused():
    with pytest.raises(UnitError, match=r"unit 'm' is a length, but this key is a mass \(units: \['kg', 't'\]\)"):
        to_si(1.0, "m", "mass")


def test_unknown_quantity_is_a_key_error_naming_the_known_ones():
    with pytest.raises(KeyError, match="'lenght' is not a quantity.*'length'"):
        units_of("lenght")
