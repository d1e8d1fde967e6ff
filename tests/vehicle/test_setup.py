"""The run set-up record: checked once when made, the same record from keywords, handed unchanged to every vehicle."""

import numpy as np
import pytest

from workbench.params import ParameterError
from workbench.track import Alignment, RailSetup, Tangent
from workbench.vehicle import load_vehicle
from workbench.vehicle import trainset as ts
from workbench.vehicle.assemble import build_vehicle
from workbench.vehicle.setup import RunSetup


def test_friction_is_stored_as_left_and_right():
    assert RunSetup(speed=10.0).friction == (0.3, 0.3)
    assert RunSetup(speed=10.0, friction=0.25).friction == (0.25, 0.25)
    assert RunSetup(speed=10.0, friction=(0.2, 0.4)).friction == (0.2, 0.4)


@pytest.mark.parametrize("field, value, name", [
    ("speed", -1.0, "'speed'"), ("speed", float("nan"), "'speed'"), ("friction", (0.1, 0.2, 0.3), "'friction'"),
    ("friction", (0.3, -0.1), r"'friction\[1\]'"), ("creep_model", "coulomb", "'creep_model'"),
    ("track", "soft", "'track'"), ("contact_range", "wide", "'contact_range'"), ("rail", 60, "'rail'"),
    ("track_parameters", None, "'track_parameters'"), ("post_derailment", "yes", "'post_derailment'"),
])
def test_a_bad_field_is_refused_when_the_record_is_made_naming_it(field, value, name):
    kwargs = {"speed": 10.0, field: value}
    with pytest.raises(ParameterError, match=name):
        RunSetup(**kwargs)


def test_the_table_range_defaults_to_full_with_post_derailment_contact():
    assert RunSetup(speed=1.0).table_range == "running"
    assert RunSetup(speed=1.0, post_derailment=True).table_range == "full"
    assert RunSetup(speed=1.0, post_derailment=True, contact_range="running").table_range == "running"


def test_of_takes_a_record_or_its_fields_but_not_both():
    setup = RunSetup(speed=5.0, track="flexible")
    assert RunSetup.of(setup) is setup
    assert RunSetup.of(speed=5.0, track="flexible") == setup
    with pytest.raises(TypeError, match="not both"):
        RunSetup.of(setup, speed=6.0)
    with pytest.raises(TypeError, match="run set-up fields are speed, friction"):
        RunSetup.of(speed=5.0, sped=6.0)
    with pytest.raises(ParameterError, match="'setup'"):
        RunSetup.of({"speed": 5.0})


def test_keywords_and_the_record_build_the_same_vehicle():
    tpl = load_vehicle("x2000_power_car")
    track = Alignment([Tangent(100.0)], rails=RailSetup(gauge=tpl.geometry.track_gauge))
    by_keywords, _ = build_vehicle(tpl, track, s0=50.0, speed=30.0, friction=(0.3, 0.35), track="flexible")
    by_record, _ = build_vehicle(tpl, track, RunSetup(speed=30.0, friction=(0.3, 0.35), track="flexible"), s0=50.0)
    assert by_keywords.element_names == by_record.element_names
    assert np.array_equal(by_keywords.initial_state, by_record.initial_state)
    assert np.array_equal(by_keywords.arrays.fbuf, by_record.arrays.fbuf)


def test_a_trainset_hands_its_setup_unchanged_to_every_vehicle(monkeypatch):
    seen = []
    real = ts.build_vehicle

    def spy(template, alignment, setup=None, **kwargs):
        seen.append(setup)
        return real(template, alignment, setup, **kwargs)

    monkeypatch.setattr(ts, "build_vehicle", spy)
    setup = RunSetup(speed=20.0, friction=0.35)
    ts.build_trainset("etr500_pair", Alignment([Tangent(400.0)]), setup, s0=100.0, build=False)
    assert len(seen) == 2 and all(s is setup for s in seen)
