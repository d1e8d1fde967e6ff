"""Draft-gear curves, series pairs, the train make-up from data/, and clear errors for bad input."""

import importlib.util
import re

import numpy as np
import pytest

from workbench.ltd import DraftGearCurve, load_scenario, load_train, series
from workbench.ltd.model import pack_couplings
from workbench.params import ParameterError, Source, data_path

DATA = data_path("freight_3pack_braking")


def _gear(load=((0, 0), (0.04, 4e5), (0.083, 2e6)), unload=((0, 0), (0.04, 6e4), (0.083, 3e5)), name="G"):
    (xl, fl), (xu, fu) = zip(*load), zip(*unload)
    return DraftGearCurve(name, xl, fl, xu, fu, 0.01, 1e9, Source("assumed: test gear"))


def test_curve_that_is_not_monotonic_is_a_clear_error_naming_the_point():
    with pytest.raises(ParameterError, match=r"'MT-2\.loading\[2\]\.force' = 300000\.0 N.*strictly increasing"):
        _gear(load=((0, 0), (0.04, 4e5), (0.06, 3e5), (0.083, 2e6)), name="MT-2")


def test_negative_stroke_is_a_clear_error_naming_the_point():
    with pytest.raises(ParameterError, match=r"'MT-2\.unloading\[1\]\.stroke' = -0\.01 m.*>= 0"):
        _gear(unload=((0, 0), (-0.01, 6e4), (0.083, 3e5)), name="MT-2")


def test_unloading_above_loading_and_missing_origin_are_errors():
    with pytest.raises(ParameterError, match=r"G\.unloading.*<= the loading curve"):
        _gear(unload=((0, 0), (0.04, 5e5), (0.083, 1.9e6)))
    with pytest.raises(ParameterError, match=r"G\.loading\[0\].*\(0 m, 0 N\)"):
        _gear(load=((0, 1e4), (0.04, 4e5), (0.083, 2e6)))


def test_two_equal_gears_in_series_have_the_curve_at_half_the_stroke():
    g = _gear()
    pair = series(g, g)
    x = np.linspace(0, 2 * g.travel, 57)
    assert pair.travel == pytest.approx(2 * g.travel, rel=1e-15)
    # equal force, equal strokes: f_pair(x) = f(x / 2) exactly for the piecewise-linear tables (rounding only)
    assert pair.loading(x) == pytest.approx(g.loading(x / 2), rel=1e-12, abs=1e-6)
    assert pair.unloading(x) == pytest.approx(g.unloading(x / 2), rel=1e-12, abs=1e-6)
    assert pair.switch_velocity == pytest.approx(2 * g.switch_velocity)
    assert pair.loop_area() == pytest.approx(2 * g.loop_area(), rel=1e-12)


def test_series_pair_of_different_gears_adds_strokes_at_equal_force():
    a = _gear()
    b = _gear(load=((0, 0), (0.02, 5e5), (0.083, 2.3e6)), unload=((0, 0), (0.02, 1e5), (0.083, 4.6e5)), name="B")
    pair = series(a, b)
    for F in (1e5, 4e5, 9e5, 1.9e6):  # below both gears' top force
        s_a = np.interp(F, a.force_load, a.stroke_load)
        s_b = np.interp(F, b.force_load, b.stroke_load)
        assert pair.loading(s_a + s_b) == pytest.approx(F, rel=1e-12)
    assert pair.travel == pytest.approx(a.travel + b.travel, rel=1e-15)


def test_freight_train_make_up_from_data():
    train = load_train("freight_3pack_braking")
    assert train.n == 107 and len(train.couplings) == 106
    names = [v.name for v in train.vehicles]
    assert names[:2] == ["SS4", "SS4"] and names[2:] == ["C80"] * 105
    kinds = [c.kind.name for c in train.couplings]
    assert kinds.count("drawbar") == 70 and kinds.count("interlock") == 34 and kinds[:2] == ["locomotive_coupler"] * 2
    assert all(c.kind.slack == 0.0 for c in train.couplings if c.kind.name == "drawbar")  # paper sec. 3.1.1
    assert train.couplings[1].gear.name == "QKX100+MT-2" and train.couplings[2].gear.name == "MT-2+MT-2"
    # the second 3-pack is wagons 4-6 = vehicles 6-8: couplings 5 (in front) and 8 (behind)
    assert pack_couplings(train, 2) == (5, 8)
    assert train.masses.sum() == pytest.approx(2 * 184e3 + 105 * 20e3)


def test_assumed_mt2_curve_meets_the_papers_table_1():
    mt2 = load_train("freight_3pack_braking").vehicles[2].draft_gear
    assert mt2.travel == pytest.approx(0.083)  # Table 1: stroke 83 mm
    assert 2.0e6 <= mt2.force_load[-1] <= 2.3e6  # Table 1: maximum impedance 2000~2300 kN
    assert 54e3 <= mt2.capacity() <= 65e3  # Table 1: capacity 54~65 kJ
    assert 46e3 <= mt2.loop_area() <= 55e3  # Table 1: absorbed energy 46~55 kJ
    assert mt2.loop_area() / mt2.capacity() >= 0.80  # Table 1: absorption ratio >= 80 %


def test_curves_in_the_data_file_equal_what_make_curves_produces():
    spec = importlib.util.spec_from_file_location("make_curves", DATA / "make_curves.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    text = (DATA / "train.toml").read_text()
    sections = {"MT-2": r"\[draft_gears\.MT-2\]", "QKX100": r"\[draft_gears\.QKX100\]",
                "SS4_dynamic_brake": r"\[speed_curves\.SS4_dynamic_brake\]", "SS4_traction": r"\[speed_curves\.SS4_traction\]"}
    for key, points in mod.curves().items():
        section, field = key.rsplit(".", 1)
        block = re.split(sections[section], text)[1].split("\n[", 1)[0]
        assert f"{field} = {points}" in block, f"{key} in train.toml differs from make_curves.py: rerun it"


def _edited_train(tmp_path, old, new):
    text = (DATA / "train.toml").read_text()
    assert old in text, "the edit target is not in train.toml: fix the test"
    p = tmp_path / "train.toml"
    p.write_text(text.replace(old, new, 1))
    return p


def test_unknown_vehicle_type_in_the_make_up_is_a_clear_error(tmp_path):
    p = _edited_train(tmp_path, 'vehicles = ["C80", "C80", "C80"]', 'vehicles = ["C80", "C81", "C80"]')
    with pytest.raises(ParameterError, match=r"'make_up\.units\[1\]\.vehicles\[1\]' = 'C81'.*\['C80', 'SS4'\]"):
        load_train(p)


def test_non_monotonic_curve_in_the_data_file_is_a_clear_error(tmp_path):
    p = _edited_train(tmp_path, "[10, 39.3], [15, 75]", "[10, 39.3], [15, 30]")
    with pytest.raises(ParameterError, match=r"'MT-2\.loading\[4\]\.force'"):
        load_train(p)


def test_scenario_reads_the_papers_conditions():
    sc = load_scenario("freight_3pack_braking")
    assert sc.initial_speed == pytest.approx(73 / 3.6)  # paper sec. 2.1
    assert sc.controls.dynamic_brake[1][-1] == pytest.approx(0.6)  # 60 % dynamic braking
    assert np.all((sc.route.grade >= -0.0028) & (sc.route.grade <= -0.0014))  # -0.28 .. -0.14 %
    assert sc.route.curvature.max() == pytest.approx(1 / 400)  # R = 400 m
