"""Moving track piece: local parameters from fastener states, Table 4 trend, parameter files, bad input."""

import math

import numba
import numpy as np
import pytest

from workbench.params import ParameterError, data_path
from workbench.track import (
    MovingTrackPiece,
    TrackParameterFileError,
    available_track_parameters,
    load_track_parameters,
    local_rail_support,
    rail_influence_length,
)
from workbench.track.flexible import C_Y, K_Y, K_Z
from workbench.track.structure import LEFT, RIGHT

# failed-fasteners paper, Table 4: minimum lateral track stiffness [kN/mm] vs consecutive failed fasteners
TABLE_4 = {0: 27.7, 1: 17.5, 3: 5.8, 5: 2.1, 7: 1.1}
EI_Z_60E1 = 210e9 * 512.3e-8  # [N m^2], reference pack materials_steel.csv and rail_section_properties.csv


@pytest.fixture(scope="module")
def ff():
    return load_track_parameters("failed_fasteners")


def test_intact_track_returns_the_nominal_rail_to_block_values(ff):
    st = ff.structure(0.0, 60.0)
    piece = ff.track_piece
    loc = piece.local_support(st, np.linspace(-10.0, 70.0, 161))
    nominal = [piece.rail_lateral_stiffness, piece.rail_lateral_damping, piece.rail_vertical_stiffness,
               piece.rail_vertical_damping]
    # weighted mean of equal values divided by the same value: round-off only
    assert np.allclose(loc, np.broadcast_to(nominal, loc.shape), rtol=1e-14, atol=0)


def test_fastener_failure_lowers_local_lateral_stiffness_and_leaves_vertical_unchanged(ff):
    st = ff.structure(0.0, 60.0)
    s0 = float(st.positions[st.nearest(30.0)])
    failed = st.fail_centred(s0, 3, rail="left")
    piece = ff.track_piece
    loc = piece.local_support(failed, s0)
    assert loc[LEFT, K_Y] < 0.3 * piece.rail_lateral_stiffness  # 3 failed under the wheel: 0.24 (below)
    assert loc[LEFT, C_Y] < 0.3 * piece.rail_lateral_damping  # damping follows the same rule
    # failed_vertical_factor = 1 (Table 4: k_v unchanged): vertical exactly nominal, other rail untouched
    assert loc[LEFT, K_Z] == pytest.approx(piece.rail_vertical_stiffness, rel=1e-14)
    assert np.allclose(loc[RIGHT], piece.local_support(st, s0)[RIGHT], rtol=1e-14, atol=0)
    # beyond the weighting window (5 l = 3.4 m) the track is nominal again: exactly, no sleeper weighs in
    far = piece.local_support(failed, s0 + 1.0 + piece.window_half_width + 0.6)
    assert far[LEFT, K_Y] == pytest.approx(piece.rail_lateral_stiffness, rel=1e-14)


def test_lateral_stiffness_follows_fasteners_paper_table_4(ff):
    st = ff.structure(0.0, 60.0)
    s0 = float(st.positions[st.nearest(30.0)])
    piece = ff.track_piece
    ratios = {}
    for n in TABLE_4:
        s_n = st.fail_centred(s0, n, "left") if n else st
        ratios[n] = piece.local_support(s_n, s0)[LEFT, K_Y] / piece.rail_lateral_stiffness
    # the only length of the rule, l = 0.677 m, comes from the intact stiffness (27.7 kN/mm) and the rail's EI,
    # not from the failed cases; observed ratios 0.581, 0.235, 0.093, 0.034 against the paper's
    # 0.632, 0.209, 0.076, 0.040 (largest difference 0.051 at one failed fastener)
    for n, k in TABLE_4.items():
        assert abs(ratios[n] - k / TABLE_4[0]) < 0.06, (n, ratios[n])
    assert all(ratios[a] > ratios[b] for a, b in ((0, 1), (1, 3), (3, 5), (5, 7)))  # monotone in n


def test_influence_length_in_the_parameter_files_is_the_beam_on_foundation_value():
    ell = rail_influence_length(EI_Z_60E1, TABLE_4[0] * 1e6)
    # the 1/beta formula itself: K = 8 EI beta^3 (Hetenyi) inverted, exact to round-off
    assert 8 * EI_Z_60E1 / ell ** 3 == pytest.approx(27.7e6, rel=1e-12)
    for name in available_track_parameters():
        # files give 3 significant digits
        assert load_track_parameters(name).track_piece.influence_length == pytest.approx(ell, abs=5e-4)


def test_track_piece_static_stiffness_equals_the_track_stiffness_it_was_split_from():
    for name in available_track_parameters():
        k_lat, k_vert = load_track_parameters(name).track_piece.static_rail_stiffness()
        # README: two equal series springs of 2 K: K_h = 27.7 kN/mm, K_v = 90 kN/mm (files give 3 digits)
        assert k_lat == pytest.approx(27.7e6, rel=1e-3)
        assert k_vert == pytest.approx(90e6, rel=1e-3)


def test_every_parameter_set_loads_with_a_source_for_every_value():
    names = available_track_parameters()
    assert {"standard_ballasted", "x2000_guidance", "failed_fasteners"} <= set(names)
    for name in names:
        p = load_track_parameters(name)
        keys = [k for k, _ in p.sources]
        assert len(keys) == len(set(keys)) and len(keys) >= 25  # 3 + 4 + 6 + 13 entries, none twice
        assert all(src.strip() for _, src in p.sources)


@numba.njit(cache=True)
def _compiled_local(piece, tables, s):
    out = np.empty((2, 4))
    local_rail_support(piece, tables, s, out)
    return out


def test_local_support_is_callable_from_compiled_code(ff):
    st = ff.structure(0.0, 30.0).fail_centred(15.0, 1, "right")
    out = _compiled_local(ff.track_piece.as_array(), st.tables, 15.0)
    assert np.allclose(out, ff.track_piece.local_support(st, 15.0), rtol=1e-15, atol=0)  # same code path


def test_ground_roll_stiffness_is_two_springs_at_their_lever_arm():
    p = load_track_parameters("standard_ballasted").track_piece
    assert p.ground_roll_stiffness == pytest.approx(2 * 180e6 * 0.75 ** 2, rel=1e-12)  # 2 k d^2, file values


def _write(tmp_path, text):
    base = data_path("track", "standard_ballasted").read_text()
    p = tmp_path / "broken.toml"
    p.write_text(text(base))
    return p


@pytest.mark.parametrize("edit,message", [
    (lambda t: t.replace('spacing = { value = 0.60, unit = "m", source', 'spacing = { value = 0.60, unit = "m", sauce'),
     r"broken\.toml.*\[sleeper\] spacing: missing 'source'"),
    (lambda t: t.replace('unit = "kN s/m", source = "Zhai', 'unit = "kNs/m", source = "Zhai'),
     r"broken\.toml.*\[fastener\] vertical_damping: unit 'kNs/m' is not known"),
    (lambda t: t.replace("[track_piece]", "[track_piece]\nbogie_mass = { value = 1, unit = \"kg\", source = \"x\" }"),
     r"broken\.toml.*\[track_piece\] bogie_mass: not a key of \[track_piece\] \(a MovingTrackPiece\); allowed: "
     r"block_mass"),
    (lambda t: t.replace("[rails]", "[rail]"), r"broken\.toml.*missing section \[rails\]"),
    (lambda t: t.replace('value = 1435, unit = "mm"', 'value = 1435'), r"broken\.toml.*gauge: numeric value 1435"),
])
def test_broken_parameter_file_names_the_file_and_entry(tmp_path, edit, message):
    with pytest.raises(TrackParameterFileError, match=message):
        load_track_parameters(_write(tmp_path, edit))


def test_out_of_range_value_in_a_file_names_the_parameter(tmp_path):
    p = _write(tmp_path, lambda t: t.replace('value = 1435, unit = "mm"', 'value = 1520, unit = "mm"'))
    with pytest.raises(ParameterError, match="'gauge' = 1.52"):
        load_track_parameters(p)
    with pytest.raises(TrackParameterFileError, match="does not exist"):
        load_track_parameters("no_such_track")


@pytest.mark.parametrize("field,value", [("block_mass", -648.0), ("rail_lateral_stiffness", 0.0),
                                         ("rail_vertical_damping", -1.0), ("influence_length", 0.0)])
def test_bad_track_piece_value_names_the_parameter(field, value):
    base = load_track_parameters("standard_ballasted").track_piece
    kwargs = {f: getattr(base, f) for f in base.__dataclass_fields__ if not f.startswith("_")}
    kwargs[field] = value
    kwargs["window_half_width"] = None
    with pytest.raises(ParameterError, match=f"'{field}' = {value}"):
        MovingTrackPiece(**kwargs)


def test_window_must_cover_the_influence_length():
    base = load_track_parameters("standard_ballasted").track_piece
    assert base.window_half_width == pytest.approx(5 * base.influence_length, rel=1e-15)  # default 5 l
    kwargs = {f: getattr(base, f) for f in base.__dataclass_fields__ if not f.startswith("_")}
    kwargs["window_half_width"] = 0.5
    with pytest.raises(ParameterError, match="'window_half_width' = 0.5"):
        MovingTrackPiece(**kwargs)
    assert math.isfinite(base.ground_roll_damping)


def test_flat_parameter_array_follows_the_index_constants():
    from workbench.track import flexible as fx

    p = load_track_parameters("x2000_guidance").track_piece
    arr = p.as_array()
    names = {"P_K_YRT": "rail_lateral_stiffness", "P_C_YRT": "rail_lateral_damping",
             "P_K_ZRT": "rail_vertical_stiffness", "P_C_ZRT": "rail_vertical_damping", "P_M_T": "block_mass",
             "P_J_T": "block_roll_inertia", "P_K_YTT": "ground_lateral_stiffness",
             "P_C_YTT": "ground_lateral_damping", "P_K_ZTT": "ground_vertical_stiffness",
             "P_C_ZTT": "ground_vertical_damping", "P_D_ZTT": "ground_spring_half_distance", "P_M_R": "rail_mass",
             "P_ELL": "influence_length", "P_WIN": "window_half_width"}
    assert arr.size == len(names)
    for const, name in names.items():
        assert arr[getattr(fx, const)] == getattr(p, name), const  # copied values, exact
