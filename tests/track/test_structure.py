"""Sleepers and fasteners: grid and shifts, nearest-sleeper lookup, fastener failure, bad input."""

import numpy as np
import pytest

from workbench.params import ParameterError
from workbench.track import (
    FastenerProperties,
    SleeperGeometry,
    TrackStructure,
    load_track_parameters,
    nearest_sleeper,
    sleeper_window,
    subcase_shift,
)
from workbench.track.structure import K_LAT, K_VERT, LEFT, RIGHT

FASTENER = FastenerProperties(lateral_stiffness=12e6, vertical_stiffness=65e6, lateral_damping=7.5e4,
                              vertical_damping=7.5e4)


def _grid(shift=0.0):
    return TrackStructure.uniform(0.0, 100.0, SleeperGeometry(spacing=0.65), FASTENER, shift=shift)


def test_kth_subcases_shift_the_grid_by_quarter_spacings():
    # KTH paper sec. 3.3.1: subcases II-IV shift by 0.1625 m, a quarter of 0.65 m (i x 0.65 / 4: round-off)
    shifts = [subcase_shift(c) for c in ("I", "II", "III", "IV")]
    assert np.allclose(shifts, [0.0, 0.1625, 0.325, 0.4875], rtol=0, atol=1e-15)


@pytest.mark.parametrize("subcase", ["I", "II", "III", "IV"])
def test_shifted_grid_puts_the_sleeper_at_the_wheelset_start_offset(subcase):
    shift = subcase_shift(subcase)
    st = _grid(shift)
    # a wheelset starting at s = 13.0 (on a sleeper in subcase I) sees its next sleeper `shift` ahead
    i = int(np.searchsorted(st.positions, 13.0 - 1e-12))
    assert st.positions[i] - 13.0 == pytest.approx(shift, abs=1e-12)  # sums of 0.65 m steps, round-off
    assert np.allclose(np.diff(st.positions), 0.65, rtol=0, atol=1e-12)  # i x 0.65 up to 100 m: round-off
    assert st.positions[0] >= 0.0 and st.positions[-1] <= 100.0


def test_nearest_sleeper_and_window_agree_with_brute_force():
    st = _grid(0.1625)
    pos = st.positions
    rng = np.random.default_rng(0)
    s = rng.uniform(-5.0, 105.0, 2000)
    brute = np.argmin(np.abs(pos[None, :] - s[:, None]), axis=1)
    assert np.array_equal(st.nearest(s), brute)
    for sj in s[:200]:
        lo, hi = sleeper_window(pos, sj, 1.3)
        assert np.array_equal(np.arange(lo, hi), np.flatnonzero(np.abs(pos - sj) <= 1.3))
    assert nearest_sleeper(pos, pos[17]) == 17  # a sleeper centre maps to itself


def test_failing_consecutive_fasteners_changes_only_those_on_that_rail():
    st = _grid()
    failed = st.fail_consecutive(40, 7, rail="right")
    assert failed.intact[:, RIGHT].sum() == st.n_sleepers - 7
    assert np.all(failed.intact[:, LEFT])
    assert not np.any(failed.intact[40:47, RIGHT])
    # failed: lateral stiffness 0 (factor 0), vertical kept (factor 1); exact products
    assert np.all(failed.support[40:47, RIGHT, K_LAT] == 0.0)
    assert np.all(failed.support[:, :, K_VERT] == 65e6)
    assert np.all(st.intact)  # the original structure is unchanged
    with pytest.raises(ValueError):
        failed.intact[0, 0] = False  # read-only


def test_failing_over_a_length_and_by_index_list():
    st = _grid()
    over = st.fail_over(10.0, 3.25, rail="both")  # [10, 13.25): sleepers at 10.4, 11.05, ..., 13.0
    idx = np.flatnonzero(~over.intact[:, LEFT])
    assert np.array_equal(idx, np.flatnonzero((st.positions >= 10.0) & (st.positions < 13.25)))
    assert np.array_equal(~over.intact[:, LEFT], ~over.intact[:, RIGHT])
    listed = st.fail_indices([3, 9, 27], rail="left")
    assert np.array_equal(np.flatnonzero(~listed.intact[:, LEFT]), [3, 9, 27])
    centred = st.fail_centred(50.05, 5, rail="left")
    i = st.nearest(50.05)
    assert np.array_equal(np.flatnonzero(~centred.intact[:, LEFT]), np.arange(i - 2, i + 3))


def test_partial_failure_factors_scale_the_support():
    f = FastenerProperties(10e6, 50e6, 1e4, 2e4, failed_lateral_factor=0.25, failed_vertical_factor=0.5)
    st = TrackStructure.uniform(0.0, 5.0, SleeperGeometry(spacing=0.6), f).fail_indices([2], "left")
    assert np.allclose(st.support[2, LEFT], [2.5e6, 2.5e3, 25e6, 1e4], rtol=1e-15)  # products, round-off
    assert np.allclose(st.support[2, RIGHT], [10e6, 1e4, 50e6, 2e4], rtol=1e-15)  # intact: the inputs


def test_kth_parameter_set_carries_the_paper_sleeper_values():
    p = load_track_parameters("x2000_guidance")
    # KTH paper: spacing 0.65 m (sec. 3.3.1), top 182 mm below top of rail (sec. 3.1), length 2.53 m (sec. 3.4.3)
    assert (p.sleeper.spacing, p.sleeper.top_below_rail_top, p.sleeper.length) == (0.65, 0.182, 2.53)
    assert "KTH paper" in p.source("sleeper.spacing").text
    st = p.structure(0.0, 20.0, shift=subcase_shift("III"))
    assert st.positions[0] == pytest.approx(0.325, abs=1e-15)  # 2 x 0.65 / 4, round-off


def test_to_frame_lists_every_sleeper_with_both_rails():
    df = _grid().fail_consecutive(0, 2, "left").to_frame()
    assert len(df) == _grid().n_sleepers
    assert list(df.loc[:2, "left_intact"]) == [False, False, True]
    assert df.loc[0, "left_lateral_stiffness_N_per_m"] == 0.0 and df.loc[0, "right_lateral_stiffness_N_per_m"] == 12e6


@pytest.mark.parametrize("make,name", [
    (lambda: SleeperGeometry(spacing=-0.6), "'spacing' = -0.6"),
    (lambda: SleeperGeometry(top_below_rail_top=0.0), "'top_below_rail_top' = 0.0"),
    (lambda: SleeperGeometry(width=0.7, spacing=0.6), "'width' = 0.7"),
    (lambda: FastenerProperties(-1.0, 1.0), "'lateral_stiffness' = -1.0"),
    (lambda: FastenerProperties(1.0, 1.0, failed_lateral_factor=1.5), "'failed_lateral_factor' = 1.5"),
    (lambda: TrackStructure(np.array([0.0, 0.6, 0.6]), SleeperGeometry(), FASTENER), "'positions'"),
    (lambda: TrackStructure.uniform(5.0, 1.0, SleeperGeometry(), FASTENER), "'s_end' = 1.0"),
    (lambda: _grid().fail_consecutive(0, 0), "'count' = 0"),
    (lambda: _grid().fail_consecutive(152, 3), "'first' = 152"),  # 154 sleepers
    (lambda: _grid().fail_indices([1], rail="middle"), "'rail' = 'middle'"),
    (lambda: _grid().fail_indices([1000]), "'indices'"),
    (lambda: subcase_shift("V"), "'subcase' = 'V'"),
])
def test_bad_input_names_the_parameter(make, name):
    with pytest.raises(ParameterError, match=name):
        make()
