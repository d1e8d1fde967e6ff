"""The freight study scenario (paper sec. 4.1, Fig. 12): output channels, physics bounds and the comparison table."""

import numpy as np
import pytest

from workbench.studies import freight_3pack_braking as freight


@pytest.fixture(scope="module")
def result():
    return freight.run()


def test_output_has_speed_and_every_coupler_force(result):
    fr = result.frame
    assert list(fr.columns[:3]) == ["time_s", "speed_m_s", "position_m"]
    assert [c for c in fr.columns if c.startswith("coupler_")] == [f"coupler_{i}_force_N" for i in range(1, 107)]
    assert fr["time_s"].iloc[-1] == pytest.approx(80.0)
    assert result.max_abs_coupler_force_N <= result.force_bound_N  # the step was sized for the forces reached


def test_locomotive_braking_compresses_the_train_and_slows_it(result):
    fr = result.frame
    late = fr[fr["time_s"] > 30]
    forces = late[[f"coupler_{i}_force_N" for i in range(1, 107)]].to_numpy()
    # brakes only on the locomotives: the wagons push, every coupling is in compression after the run-in
    assert np.all(forces < 0)
    # the compression is largest behind the locomotives and falls towards the rear (roughly linearly)
    mean = forces.mean(axis=0)
    assert np.argmin(mean) in (1, 2) and abs(mean[-1]) < 0.05 * abs(mean[2])
    v = fr["speed_m_s"].to_numpy()
    assert v[0] == pytest.approx(73 / 3.6) and v[-1] < v[0]
    # the whole braking force available: 2 x 60 % x 382 kN at most, so no coupling carries more
    assert np.abs(forces).max() < 2 * 0.6 * 382e3


def test_comparison_table_reads_the_paper_and_reports_differences(result):
    table = freight.compare_with_paper(result)
    assert list(table.columns) == ["quantity", "unit", "paper", "workbench", "difference", "relative", "why"]
    # the paper's numbers come from data/freight_3pack_braking/paper_targets.toml (sec. 4.1, Fig. 12)
    assert table["paper"].tolist() == [68, 350.1, 346, 13]
    assert np.all(np.isfinite(table["workbench"]))
    assert table["difference"].to_numpy() == pytest.approx((table["workbench"] - table["paper"]).to_numpy())
    assert table["why"].str.len().min() > 40  # every row says why it differs
    # the front coupler of the pack carries more than the rear one (3 wagons more behind it)
    assert table["workbench"][1] > table["workbench"][2] > 0


def test_fluctuation_measure_finds_the_trough_after_the_first_peak():
    t = np.linspace(0, 40, 4001)
    c = np.where(t < 10, 30 * t, 300 - 10 * (t - 10))  # up to a peak at 10 s, down to a trough at 15 s, then up
    c = np.where(t > 15, 250 + 20 * (t - 15), c)
    assert freight.fluctuation_end(t, c) == pytest.approx(15.0, abs=0.3)  # the 0.5 s smoothing blunts the corner
    assert freight.fluctuation_end(t, t) == 0.0  # growth without a peak: no fluctuation
