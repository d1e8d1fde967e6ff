"""The one reader of sourced data files: values in SI, sources by dotted key, errors that say where and what."""

import re
import textwrap
from dataclasses import dataclass

import numpy as np
import pytest

from workbench.params import (DATA_ROOT, ArrayOf, DataFileError, DataParameterError, Either, ParameterError, Plain,
                              Points, Table, TableOf, Tabulated, Text, Value, available, data_path, positive,
                              read_sourced_toml, record_table)


class _ToyFileError(DataFileError):
    what = "toy file"
    noun = "toy set"


SCHEMA = Table({
    "title": Plain(str, required=False, default="untitled"),
    "kind": Plain(str, choices=("a", "b")),
    "body": Table({"mass": Value("mass", check=positive), "height": Value("length", required=False),
                   "profile": Text(required=False), "inclination": Value("dimensionless", text=True,
                                                                         required=False)}, record="Body"),
    "gears": TableOf(Table({"units": Plain(list), "loading": Points("length", "force"),
                            "source": Plain(str)}), required=False),
    "curves": ArrayOf(Table({"radius": Value("length")}), required=False),
    "damper": Table({"law": Tabulated({"velocity": "velocity"}, {"force": "force"})}, required=False),
    "slack": Either(Value("length"), Table({"from": Plain(str)}), required=False),
})

GOOD = """
    title = "toy"
    kind = "a"
    [body]
    mass = { value = 1.5, unit = "t", source = "paper Table 1" }
    height = { value = 610, unit = "mm", source = "assumed: typical" }
    profile = { value = "S1002", source = "paper sec. 2" }
    inclination = { value = "1:40", source = "standard" }
    [gears.MT-2]
    units = ["mm", "kN"]
    loading = [[0, 0], [10, 27.5]]
    source = "paper Fig. 6"
    [[curves]]
    radius = { value = 0.4, unit = "km", source = "paper sec. 2.1" }
    [damper]
    law = { velocity = [0, 0.1], velocity_unit = "m/s", force = [0, 2], force_unit = "kN", symmetry = "odd", source = "data sheet" }
"""


def _file(tmp_path, text, old=None, new=None):
    text = textwrap.dedent(text)
    if old is not None:
        assert old in text, "the edit does not apply: fix the test"
        text = text.replace(old, new, 1)
    p = tmp_path / "toy.toml"
    p.write_text(text)
    return p


def test_values_are_in_si_and_every_value_has_its_source_by_dotted_key(tmp_path):
    values, sources = read_sourced_toml(_file(tmp_path, GOOD), SCHEMA, error=_ToyFileError)
    assert values["title"] == "toy" and values["body"]["mass"] == 1.5 * 1e3
    assert values["body"]["height"] == 610 * 1e-3 and values["body"]["inclination"] == "1:40"
    gear = values["gears"]["MT-2"]["loading"]
    assert np.array_equal(gear.x, [0.0, 0.01]) and np.array_equal(gear.y, [0.0, 27.5e3])
    assert gear.source == "paper Fig. 6"
    assert values["curves"][0]["radius"] == 400.0
    law = values["damper"]["law"]
    assert (law["x_name"], law["x"], law["y_name"], law["y"]) == ("velocity", (0.0, 0.1), "force", (0.0, 2e3))
    assert "slack" not in values  # absent, optional, no default: left out
    assert list(sources) == ["body.mass", "body.height", "body.profile", "body.inclination", "gears.MT-2.loading",
                             "curves[0].radius", "damper.law"]
    assert sources["body.height"] == "assumed: typical"


def test_defaults_apply_to_absent_optional_keys(tmp_path):
    values, _ = read_sourced_toml(_file(tmp_path, GOOD, 'title = "toy"\n', ""), SCHEMA, error=_ToyFileError)
    assert values["title"] == "untitled"


def _message(tmp_path, old, new, error=_ToyFileError):
    with pytest.raises(error) as info:
        read_sourced_toml(_file(tmp_path, GOOD, old, new), SCHEMA, error=_ToyFileError)
    return info.value


@pytest.mark.parametrize("old, new, section, key, pattern", [
    # missing unit: names the value and the units of its quantity
    ('value = 1.5, unit = "t"', 'value = 1.5', "[body]", "mass",
     r"\[body\] mass: numeric value 1.5 needs a 'unit'; allowed: units for a mass: \['kg', 't'\]"),
    # unknown unit
    ('unit = "mm", source = "assumed', 'unit = "mmm", source = "assumed', "[body]", "height",
     r"\[body\] height: unit 'mmm' is not known; units for a length: \['m', 'mm', 'km'\]"),
    # a unit of another quantity
    ('unit = "mm", source = "assumed', 'unit = "kg", source = "assumed', "[body]", "height",
     r"\[body\] height: unit 'kg' is a mass, but this key is a length"),
    # missing source: shows the entry found and what a source is
    ('unit = "t", source = "paper Table 1"', 'unit = "t", sauce = "paper Table 1"', "[body]", "mass",
     r"\[body\] mass: missing 'source' \(a paper and table, .*'assumed: <reason>'\); got \{'value': 1.5, "
     r"'unit': 't', 'sauce': 'paper Table 1'\}"),
    # wrong type: a text where a number belongs
    ('value = 1.5, unit = "t"', 'value = "heavy", unit = "t"', "[body]", "mass",
     r"\[body\] mass: value 'heavy' is not a number; allowed: a mass with its unit"),
    # wrong type of a plain key
    ('kind = "a"', 'kind = 3', None, "kind", r"top-level key 'kind': wrong type; got 3; allowed: a string"),
    # a plain key outside its choices
    ('kind = "a"', 'kind = "c"', None, "kind", r"top-level key 'kind': 'c' is not one of \['a', 'b'\]"),
    # unknown key of a table: names the record it fills and lists the allowed keys
    ("[body]\n", "[body]\nmas = { value = 1, unit = \"kg\", source = \"x\" }\n", "[body]", "mas",
     r"\[body\] mas: not a key of \[body\] \(a Body\); allowed: height, inclination, mass, profile"),
    # unknown field of an entry
    ('unit = "t", source = "paper Table 1"', 'unit = "t", source = "paper Table 1", note = "x"', "[body]", "mass",
     r"\[body\] mass: unknown fields \['note'\]; allowed: value, unit, source"),
    # a missing required key
    ('mass = { value = 1.5, unit = "t", source = "paper Table 1" }\n', "", "[body]", "mass",
     r"\[body\] mass: missing \(required in \[body\]: mass\)"),
    # a text value with a unit
    ('value = "1:40", source', 'value = "1:40", unit = "-", source', "[body]", "inclination",
     r"\[body\] inclination: a text value takes no unit"),
    # inside an array of tables and a table of named tables
    ('unit = "km"', 'unit = "kms"', "[[curves]][0]", "radius", r"\[\[curves\]\]\[0\] radius: unit 'kms'"),
    ('units = ["mm", "kN"]', 'units = ["mm", "kNm"]', "[gears.MT-2]", "units",
     r"\[gears.MT-2\] units: unit 'kNm' is not known; units for a force"),
    ('source = "paper Fig. 6"', 'source = " "', "[gears.MT-2]", "loading",
     r"\[gears.MT-2\] loading: has no 'source' beside it"),
    ("velocity = [0, 0.1]", "speed = [0, 0.1]", "[damper]", "law",
     r"\[damper\] law: a curve needs exactly one abscissa of \['velocity'\], got \[\]"),
])
def test_errors_name_file_section_key_value_and_what_is_allowed(tmp_path, old, new, section, key, pattern):
    err = _message(tmp_path, old, new)
    text = str(err)
    assert text.startswith(f"toy file {str(tmp_path / 'toy.toml')!r}, "), text
    assert re.search(pattern, text), text
    assert (err.path, err.section, err.key) == (str(tmp_path / "toy.toml"), section, key)


def test_a_missing_section_and_invalid_toml_name_the_file(tmp_path):
    with pytest.raises(_ToyFileError, match=r"toy file '.*toy\.toml': missing section \[body\] \(required in the "
                                            r"file: kind, body\)"):
        read_sourced_toml(_file(tmp_path, 'kind = "a"\n'), SCHEMA, error=_ToyFileError)
    err = _message(tmp_path, 'kind = "a"', 'kind = ')
    assert "is not valid TOML" in str(err)
    with pytest.raises(_ToyFileError, match="does not exist"):
        read_sourced_toml(tmp_path / "none.toml", SCHEMA, error=_ToyFileError)


def test_a_value_a_check_refuses_is_a_parameter_error_naming_the_file(tmp_path):
    with pytest.raises(DataParameterError) as info:
        read_sourced_toml(_file(tmp_path, GOOD, "value = 1.5", "value = -1.5"), SCHEMA, error=_ToyFileError)
    assert isinstance(info.value, ParameterError) and info.value.name == "body.mass"
    assert re.search(r"toy file '.*toy\.toml': parameter 'body.mass' = -1500.0 kg is not allowed: must be "
                     r"finite and > 0", str(info.value))


def test_either_takes_the_first_form_that_reads(tmp_path):
    def read(slack):
        return read_sourced_toml(_file(tmp_path, GOOD, 'kind = "a"\n', f'kind = "a"\nslack = {slack}\n'), SCHEMA,
                                 error=_ToyFileError)

    values, sources = read('{ value = 9.5, unit = "mm", source = "s" }')
    assert values["slack"] == 9.5 * 1e-3 and sources["slack"] == "s"
    values, sources = read('{ from = "train.toml" }')
    assert values["slack"] == {"from": "train.toml"} and "slack" not in sources
    with pytest.raises(_ToyFileError, match=r"top-level key 'slack': expected a table \{ value"):
        read("3")


def test_extra_keys_may_be_ignored_for_a_file_read_in_part(tmp_path):
    partial = Table({"body": Table({"mass": Value("mass")}, extra="ignore")}, extra="ignore")
    values, _ = read_sourced_toml(_file(tmp_path, GOOD), partial)
    assert values == {"body": {"mass": 1500.0}}


def test_record_table_needs_a_quantity_for_every_field():
    from workbench.track.structure import SleeperGeometry

    table = record_table(SleeperGeometry, {"spacing": "length", "length": "length", "width": "length",
                                           "top_below_rail_top": "length"})
    assert table.record == "SleeperGeometry" and not any(n.required for n in table.fields.values())
    with pytest.raises(KeyError, match=r"missing \['width'\]"):
        record_table(SleeperGeometry, {"spacing": "length", "length": "length", "top_below_rail_top": "length"})


def test_data_path_finds_shipped_sets_by_name_and_lists_them_otherwise(tmp_path):
    assert data_path("vehicles", "x2000_power_car") == DATA_ROOT / "vehicles" / "x2000_power_car.toml"
    assert data_path("freight_3pack_braking", "train").name == "train.toml"
    assert data_path("rails") == DATA_ROOT / "rails"
    assert "60E1" in available("rails")
    with pytest.raises(_ToyFileError, match=r"unknown toy set 'x3000': '.*x3000\.toml' does not exist; available "
                                            r"in data/vehicles: \[.*'x2000_power_car'"):
        data_path("vehicles", "x3000", error=_ToyFileError)
    p = tmp_path / "mine.toml"
    with pytest.raises(_ToyFileError, match=r"toy file '.*mine\.toml' does not exist"):
        data_path("vehicles", str(p), error=_ToyFileError)
    p.write_text("")
    assert data_path("vehicles", p) == p


def test_a_misspelt_key_is_reported_as_missing_with_the_unknown_keys_named(tmp_path):
    # mass given as mas: the missing key is what breaks the record, the unknown one says why
    err = _message(tmp_path, "mass = {", "mas = {")
    assert re.search(r"\[body\] mass: missing \(required in \[body\]: mass\); not keys of \[body\]: \['mas'\]",
                     str(err)), str(err)


@dataclass(frozen=True)
class _Law:
    kind: str
    K: float
    n: float = 1.0
    c: float = 0.0


def test_record_table_reads_a_text_only_field_as_text_and_leaves_defaults_to_the_record(tmp_path):
    # a contact law's K is a stiffness (n = 1) or a Hertz constant (n = 1.5): either quantity's units are taken
    table = record_table(_Law, {"kind": None, "K": ("stiffness", "Hertz constant"), "n": "dimensionless",
                                "c": "damping"})
    p = tmp_path / "law.toml"
    p.write_text('[law]\nkind = { value = "hertz", source = "s" }\nK = { value = 1e10, unit = "N/m^1.5", '
                 'source = "s" }\nn = { value = 1.5, unit = "-", source = "s" }\n')
    values, _ = read_sourced_toml(p, Table({"law": table}))
    assert values["law"] == {"kind": "hertz", "K": 1e10, "n": 1.5}
    assert _Law(**values["law"]).c == 0.0
