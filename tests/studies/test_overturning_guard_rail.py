"""The ``overturning_guard_rail`` scenario (workbench/studies/overturning_guard_rail.py): parameters, summary, CLI.

Short runs only (one car, rigid track, a fraction of a second on the tangent before the transition); the
study itself runs in notebooks/overturning_guard_rail/.
"""

import json
import math
import re

import pytest

from workbench import studies
from workbench.params import ParameterError
from workbench.studies import overturning_guard_rail as ov

SHORT = dict(n_cars=1, track="rigid", duration_s=0.3, speed_kmh=100.0)


def test_registered_with_declared_metrics():
    sc = studies.get("overturning_guard_rail")
    assert sc is ov.OVERTURNING_GUARD_RAIL
    # every metric states its unit in brackets, or is a text / id
    for name, doc in sc.metrics.items():
        assert doc.startswith("[") or name == "derailed_wheel", name


@pytest.mark.parametrize("key, value", [("speed_kmh", 5.0), ("speed_kmh", math.nan), ("L_gb_mm", -1.0),
                                        ("n_cars", 0), ("track", "floating"), ("guard_rail", 1)])
def test_bad_values_name_the_parameter(key, value):
    with pytest.raises(ParameterError, match=re.escape(key)):
        ov.OVERTURNING_GUARD_RAIL.resolve({key: value})


def test_unknown_parameter_lists_the_known_ones():
    with pytest.raises(studies.UnknownParameter, match="speed_kmh"):
        ov.OVERTURNING_GUARD_RAIL.resolve({"speed": 119.0})


def test_three_cars_and_a_roll_stiffness_below_the_springs_are_refused():
    with pytest.raises(ParameterError, match="n_cars"):
        ov.OVERTURNING_GUARD_RAIL(n_cars=3, duration_s=0.1)
    # the springs alone give 2 k_z b_s^2 = 2 x 350 kN/m x (1 m)^2 = 0.7 MN m/rad per bogie (template)
    with pytest.raises(ParameterError, match="secondary_roll_stiffness"):
        ov.vehicle_template(secondary_roll_stiffness_N_m_per_rad=0.5e6)


def test_overrides_change_only_what_they_name():
    base = ov.vehicle_template()
    t = ov.vehicle_template(1.9, 3.0e6)
    assert t.carbody.cg_height == 1.9 and t.secondary.roll_stiffness == pytest.approx(3.0e6, rel=1e-12)
    assert t.bogie_frame == base.bogie_frame and t.secondary.kz == base.secondary.kz


def test_short_run_summary_and_static_loads():
    res = ov.OVERTURNING_GUARD_RAIL(**SHORT)
    s = res.summary
    assert set(s) == set(ov.METRICS)
    assert s["derailed"] is False and s["derailed_time_s"] is None and s["derailed_wheel"] == ""
    assert s["n_cars"] == 1
    # no guard rail: its forces do not apply (None), not zero
    assert all(s[f"max_guard_rail_force_y_{w}_N"] is None for w in ov.LOW_WHEELS)
    # 0.3 s at 100 km/h is 8.3 m: the car is still on the level tangent, where it starts at its static
    # position; every wheel carries the static load m g / 8 of the template (the tare car, 61.7 t,
    # 75.6 kN). 1 %: the start is the level-track equilibrium, only the contact approach settles
    q0 = ov.vehicle_template().static_loads().wheel
    assert s["min_Q_low_rail_N"] == pytest.approx(q0, rel=0.01)
    assert abs(s["max_rise_11_m"]) < 1e-3 and s["first_lift_time_s"] is None
    ch = res.channels
    assert {"time_s", "wheel_11_Q_N", "wheel_12_rise_m"} <= set(ch.columns)
    assert ch["time_s"].iloc[-1] == pytest.approx(SHORT["duration_s"])


def test_guard_rail_run_reports_forces_and_channels():
    res = ov.OVERTURNING_GUARD_RAIL(**SHORT, guard_rail=True)
    s = res.summary
    # on the tangent a centred wheelset is L_gb = 10 mm from the head: no contact, a force of zero
    assert all(s[f"max_guard_rail_force_y_{w}_N"] == 0.0 for w in ov.LOW_WHEELS)
    assert any(c.startswith("guard_rail_car_1_ws_1") and c.endswith("_force_y_N") for c in res.channels.columns)
    force = ov.guard_rail_channel(res.channels, 1, "force_y_N")
    assert force.startswith("guard_rail_car_1_ws_1_") and force.endswith("_force_y_N")
    assert ov.guard_rail_channel(ov.OVERTURNING_GUARD_RAIL(**SHORT).channels, 1, "force_y_N") is None
    assert ov.guard_rail_hertz_constant() > 1e9   # steel on steel, radii of tens of mm: order 1e10 N/m^1.5


def test_cli_prints_the_summary_as_json(capsys):
    from workbench.cli import main

    args = ["run", "overturning_guard_rail", "--json"] + [f"--param={k}={v}" for k, v in SHORT.items()]
    assert main(args) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["derailed"] is False and set(summary) == set(ov.METRICS)
    assert main(["run", "overturning_guard_rail", "--param", "speed_kmh=fast"]) == 2
    assert "speed_kmh" in capsys.readouterr().err


def test_the_old_key_is_an_error_that_names_the_new_and_the_known_keys(capsys):
    from workbench.cli import main

    assert main(["run", "overturning"] + [f"--param={k}={v}" for k, v in SHORT.items()]) == 2
    err = capsys.readouterr().err
    assert "no scenario 'overturning'" in err and "now 'overturning_guard_rail'" in err
    assert "registered: " in err and "vehicle_curve" in err
    with pytest.raises(studies.UnknownScenario, match="overturning_guard_rail"):
        studies.get("overturning")


def test_containment_cells_are_two_planes_through_the_paper_rail_once_each():
    cells = ov.containment_cells((5.0, 10.0), (5.0, 15.0), (25.0, 250.0), heads=("line", "box"))
    keys = [tuple(c[k] for k in ov.MAP_AXES) for c in cells]
    assert len(keys) == len(set(keys))
    # per head: L_gb x H_gt at 250 MN/m (4 cells) + L_gb x K_gr at 15 mm (4 cells) - the shared (L_gb, 15, 250) (2)
    assert len(cells) == 2 * (4 + 4 - 2)
    assert ("box", 10.0, 15.0, 250.0) in keys and ("line", 5.0, 5.0, 250.0) in keys
    assert ("line", 5.0, 15.0, 25.0) in keys and ("line", 5.0, 5.0, 25.0) not in keys   # not the full box
    with pytest.raises(ParameterError, match="heads"):
        ov.containment_cells((5.0,), (15.0,), (250.0,), heads=("round",))
    with pytest.raises(ParameterError, match="H_gt_mm"):
        ov.containment_cells((5.0,), (), (250.0,))


def test_held_speeds_reads_each_kind_of_search_outcome():
    import pandas as pd

    rows = pd.DataFrame([
        # found, survives at the low end: the highest speed that survived
        dict(status="found", criterion_at_low=False, criterion_at_high=True, speed_kmh_low=117.8, speed_kmh_high=118.6),
        # derailed at both ends: holds nothing in the range
        dict(status="no_flip", criterion_at_low=True, criterion_at_high=True, speed_kmh_low=110.0, speed_kmh_high=160.0),
        # survived at both ends: holds the whole range
        dict(status="no_flip", criterion_at_low=False, criterion_at_high=False, speed_kmh_low=110.0,
             speed_kmh_high=160.0),
        # a flip the other way (derails slow, survives fast) still holds nothing at the low end
        dict(status="found", criterion_at_low=True, criterion_at_high=False, speed_kmh_low=130.0, speed_kmh_high=131.0),
        dict(status="failed", criterion_at_low=None, criterion_at_high=None, speed_kmh_low=110.0, speed_kmh_high=160.0),
    ])
    h = ov.held_speeds(rows, 110.0, 160.0)
    assert h["held"].tolist() == ["117.8", "< 110", ">= 160", "< 110", "failed"]
    assert h["held_kmh"].iloc[0] == 117.8 and h["held_kmh"].iloc[2] == 160.0
    assert h["held_kmh"].iloc[[1, 3, 4]].isna().all()
    assert h["derails_kmh"].iloc[0] == 118.6 and h["derails_kmh"].iloc[1] == 110.0 and h["derails_kmh"].iloc[3] == 110.0
    assert h["derails_kmh"].iloc[[2, 4]].isna().all()


def test_compare_brackets_claims_an_effect_only_where_the_brackets_do_not_overlap():
    ref = (118.125, 118.75)
    # overlapping brackets: no effect can be claimed, whatever the middles say
    c = ov.compare_brackets(116.875, 118.75, ref)
    assert c["effect"] == "none within the brackets"
    assert c["change_kmh"] == pytest.approx(0.5 * (116.875 + 118.75) - 0.5 * sum(ref))
    assert c["resolution_kmh"] == pytest.approx(0.5 * (1.875 + 0.625))
    assert ov.compare_brackets(120.625, 122.5, ref)["effect"] == "raises"
    assert ov.compare_brackets(103.75, 105.625, ref)["effect"] == "lowers"
    below = ov.compare_brackets(math.nan, 100.0, ref)           # derails at the low end of the range
    assert below["effect"] == "lowers" and math.isnan(below["change_kmh"])
    above = ov.compare_brackets(160.0, math.nan, ref)           # survives the whole range
    assert above["effect"] == "raises" and math.isnan(above["resolution_kmh"])
    assert ov.compare_brackets(math.nan, math.nan, ref)["effect"] == "unknown"
    # an open reference end: the reference derails already at the low end of its range
    assert ov.compare_brackets(116.875, 118.75, (math.nan, 100.0))["effect"] == "raises"
    assert ov.compare_brackets(math.nan, 100.0, (math.nan, 100.0))["effect"] == "unknown"
    with pytest.raises(ParameterError, match="reference"):
        ov.compare_brackets(110.0, 112.0, (119.0, 118.0))


def test_containment_map_runs_a_search_per_cell_with_the_guard_rail_on(tmp_path):
    # 0.3 s on the tangent: nothing derails at either end, so each search ends "no_flip" after its two ends
    fixed = {k: v for k, v in SHORT.items() if k != "speed_kmh"}
    cells = ov.containment_cells((5.0,), (15.0,), (250.0,), heads=("line", "box"))
    table, res = ov.containment_map(tmp_path, cells, low=100.0, high=120.0, tol=10.0, reference_kmh=118.0, **fixed)
    assert len(table) == 2 and set(table["param.guard_rail_head"]) == {"line", "box"}
    assert (table["status"] == "no_flip").all() and (table["held"] == ">= 120").all()
    # survives 120 km/h, the reference derails at 118: raised, by an amount the range does not resolve
    assert (table["effect"] == "raises").all() and table["change_vs_no_guard_rail_kmh"].isna().all()
    runs = res.results()
    assert len(runs) == 4 and runs["param.guard_rail"].all()
    with pytest.raises(ParameterError, match="guard_rail"):
        ov.containment_map(tmp_path / "off", cells, guard_rail=False, **fixed)


def test_paper_table_sets_the_workbench_beside_the_papers_values_from_the_data_file():
    targets = ov.paper_targets()
    assert targets["critical_speed_derails"]["value"] == 119.0 and all("source" in t for t in targets.values())
    guard = {"derailed": False, **{f"max_guard_rail_force_y_{w}_N": 1e3 * k for k, w in enumerate(ov.LOW_WHEELS, 1)}}
    table = ov.paper_table({"critical_kmh": (117.5, 120.0), "derailment_time_s": 7.0, "guard_rail": guard},
                           set_up="5 cars", one_car_set_up="1 car")
    assert list(table.columns) == ["quantity", "paper", "paper source", "workbench", "difference", "difference [%]",
                                   "workbench set-up"]
    rows = table.set_index("quantity")
    assert rows.loc["critical speed, survives [km/h]", "difference"] == pytest.approx(117.5 - 118.0)
    assert rows.loc["critical speed, derails [km/h]", "difference [%]"] == pytest.approx(100 * 1.0 / 119.0)
    # leading low wheel 11 is 1 kN here, the others up to 4 kN
    assert rows.loc["guard rail at the overspeed: max lateral force, leading low wheel [kN]", "workbench"] == 1.0
    assert rows.loc["guard rail at the overspeed: max lateral force, other low wheels [kN]", "workbench"] == 4.0
    # a paper value of 0 has no relative difference; a result not given leaves its rows empty
    assert math.isnan(rows.loc["guard rail at the overspeed: derailed [0/1]", "difference [%]"])
    one_car = table[table["workbench set-up"] == "1 car"]
    assert len(one_car) == 2 and one_car["workbench"].isna().all()


def test_channel_names_of_one_car_and_of_the_train():
    assert ov.wheel_channel("11", "rise_m", n_cars=1) == "wheel_11_rise_m"
    assert ov.wheel_channel("42", "Q_N", n_cars=5, car=3) == "car_3_wheel_42_Q_N"
    with pytest.raises(ParameterError, match="car"):
        ov.wheel_channel("11", "rise_m", n_cars=5, car=6)
    with pytest.raises(ParameterError, match="car"):
        ov.wheel_channel("11", "rise_m", n_cars=1, car=2)
