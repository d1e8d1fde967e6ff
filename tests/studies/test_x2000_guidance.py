"""Study ``x2000_guidance`` (workbench/studies/x2000_guidance.py): the Tierp check as a scenario, and on the
flexible track. The axle journal failure runs on the rigid track are tests/failures/test_axle_journal.py."""

from __future__ import annotations

from workbench import studies
from workbench.studies import x2000_guidance as tierp
from workbench.studies.scenarios import check_result

T_FAIL = 0.1     # [s] the static start on the curve settles in about 0.1 s
T_END = 1.5      # [s] the loose case climbs about 0.6 s after the failure (measured 0.65 s)
LOOSE = 0.06     # [m] dz_t, top of the KTH plausible range 40-60 mm
TIGHT = 0.01     # [m] the tightest play of the KTH maps
MU_AT = 0.3      # the KTH's higher axle-tube friction (0.1 and 0.3 tested)


def test_loose_restriction_derails_on_the_flexible_track_too():
    # the KTH model's moving track piece (build_vehicle track="flexible"): the same mechanism
    summary, _ch = tierp.run_tierp(LOOSE, 0.05, mu_at=MU_AT, location="curve", t_fail_s=T_FAIL, t_end_s=T_END,
                                   track="flexible")
    assert summary["leading_toward_low_rail"] and summary["wheel"] == "12", summary


def test_the_study_scenario_is_the_tierp_check_and_returns_its_declared_metrics_at_tfp1():
    scenario = studies.get("x2000_guidance")
    assert scenario is tierp.X2000_GUIDANCE
    params = {name: spec.default for name, spec in scenario.parameters.items()}
    params["play_vertical_m"] = TIGHT
    summary, nonfinite = check_result(scenario, scenario.run(params))
    # KTH Tfp1, 25 m before the transition, run into the circle: the tight restriction keeps the wheels on
    assert summary["derailed"] is False and summary["time_s"] is None and nonfinite == []
