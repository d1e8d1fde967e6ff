"""Trainsets in the engine: data files, static placement, two ETR500 vehicles on tangent and curve, bad input.

References: the paper's statement that on the tangent the 50 kN screw
preload is balanced by two equal buffer forces (Santelia et al. 2025, Fig. 8
text); the rigid-head geometry of a yawed gap (overlap difference = buffer
spacing x relative yaw); the engine's energy balance.
"""

import math
import textwrap

import numpy as np
import pytest

from workbench import coupling
from workbench.config import quick_mode
from workbench.params import ParameterError, data_path
from workbench.solve import run
from workbench.solve import evaluate
from workbench.track import Alignment, Curve, Tangent
from workbench.vehicle import load_vehicle
from workbench.vehicle.trainset import available_trainsets, build_trainset, load_trainset, placement

PRELOAD = 50e3        # N, the paper's screw preload
TANGENT = Alignment([Tangent(3000.0)])
CS = coupling.load("etr500_screw_coupling")


def test_every_trainset_file_loads_with_one_gap_between_each_pair_of_vehicles():
    names = available_trainsets()
    assert {"etr500", "etr500_pair", "overturning_five_car", "x2000_pair", "x2000_triple", "kth_articulated",
            "c80_3pack"} <= set(names)
    for n in names:
        ts = load_trainset(n)
        assert len(ts.gaps) == len(ts.vehicles) - 1
    etr = load_trainset("etr500")
    assert [v.template for v in etr.vehicles] == ["etr500_locomotive"] + ["etr500_trailer"] * 11 + [
        "etr500_locomotive"]
    assert etr.vehicles[-1].orientation == "reversed"
    assert len(load_trainset("overturning_five_car").vehicles) == 5


def test_vehicles_are_placed_so_that_each_gap_starts_at_its_static_state():
    s = placement("etr500_pair", 100.0)
    semi = [load_vehicle(t).geometry.semi_length for t in ("etr500_locomotive", "etr500_trailer")]
    st = coupling.static_equilibrium(CS)
    assert s[0] == 100.0
    assert s[0] - s[1] == pytest.approx(semi[0] + semi[1] - st.pair_compression, abs=1e-12)
    # and that state is the preload balanced by two equal buffer forces, in the engine's own force evaluation
    system, names = build_trainset("etr500_pair", TANGENT, s0=100.0, speed=20.0)
    out = evaluate(system).outputs
    g = names.gaps[0]
    assert out[f"{g['coupler']}_force_N"] == pytest.approx(PRELOAD, rel=1e-6)
    for side in ("buffer_left", "buffer_right"):
        assert out[f"{g[side]}_force_N"] == pytest.approx(PRELOAD / 2, rel=1e-6)
        assert out[f"{g[side]}_contact"] == 1.0


def _settled(ch, t_from):
    return ch[ch.time_s >= t_from]


def test_two_etr500_vehicles_on_a_tangent_keep_the_preload_balanced_by_equal_buffer_forces():
    system, names = build_trainset("etr500_pair", TANGENT, s0=100.0, speed=20.0)
    t_end = 1.0 if quick_mode() else 4.0
    res = run(system, t_end, output_rate_hz=100.0)
    last = _settled(res.channels, 0.5 * t_end)
    g = names.gaps[0]
    left = last[f"{g['buffer_left']}_force_N"].to_numpy()
    right = last[f"{g['buffer_right']}_force_N"].to_numpy()
    coupler = last[f"{g['coupler']}_force_N"].to_numpy()
    # 0.1 % (25 N): nothing drives the gap on a tangent; the vehicles only settle on their contacts (um)
    assert np.max(np.abs(left - right)) < 25.0
    assert np.max(np.abs(left / (PRELOAD / 2) - 1.0)) < 1e-3
    assert np.max(np.abs(coupler / PRELOAD - 1.0)) < 1e-3


def test_in_a_left_curve_the_inner_left_buffer_pair_compresses_more():
    radius = 5450.0  # the paper's curve before the axle failure
    system, names = build_trainset("etr500_pair", Alignment([Curve(3000.0, radius)]), s0=100.0, speed=20.0)
    res = run(system, 1.0, output_rate_hz=100.0)
    last = _settled(res.channels, 0.5)
    g = names.gaps[0]
    left, right = (last[f"{g[k]}_force_N"].mean() for k in ("buffer_left", "buffer_right"))
    assert left > PRELOAD / 2 > right > 0.0  # the outer pair is unloaded but still in contact
    d_left, d_right = (last[f"{g[k]}_overlap_m"].mean() for k in ("buffer_left", "buffer_right"))
    # rigid heads, small angles: the overlaps differ by the buffer spacing times the carbodies' relative yaw
    # (measured in the run: the buffers' yaw moment turns the carbodies ~0.3 mrad in their suspensions, so the
    # chord angle d / R is not used); 1 % for the convex heads' contact-point shift (measured 0.06 %)
    psi = (last[f"{names.vehicles[0].carbody}_yaw_rad"] - last[f"{names.vehicles[1].carbody}_yaw_rad"]).mean()
    assert 0.8 * (names.positions_m[0] - names.positions_m[1]) / radius < psi
    assert d_left - d_right == pytest.approx(CS.geometry.buffer_spacing * psi, rel=0.01)
    # the static two-car-end model of workbench.coupling gives about 30 / 20 kN here (data/couplers/README.md)
    assert left == pytest.approx(30e3, rel=0.05) and right == pytest.approx(20e3, rel=0.05)


def test_energy_balance_of_a_two_car_run_with_a_buffer_impact():
    system, names = build_trainset("etr500_pair", TANGENT, s0=100.0, speed=20.0)
    y0 = np.array(system.initial_state)
    dv = 0.5  # m/s: the trailer runs into the locomotive
    for body in (names.vehicles[1].carbody,) + names.vehicles[1].bogies + names.vehicles[1].wheelsets:
        o = 13 * system.body_index(body)
        y0[o + 7] += dv
    res = run(system, 0.6, output_rate_hz=200.0, initial_state=y0)
    ch = res.channels
    g = names.gaps[0]
    peak = ch[f"{g['buffer_left']}_force_N"].max()
    assert peak > 2 * PRELOAD / 2  # the impact loads the buffers well above the preload share (70 kN measured)
    assert ch[f"{g['coupler']}_force_N"].min() == 0.0  # the chain goes slack, it never pushes
    # energy exchanged in the gap: of the order of the relative kinetic energy, 1/2 m_red dv^2
    m1, m2 = (load_vehicle(t).total_mass for t in ("etr500_locomotive", "etr500_trailer"))
    exchanged = 0.5 * m1 * m2 / (m1 + m2) * dv * dv
    # balance of kinetic + gravity + elastic + dissipated - support work: 1e-4 of that energy (DOPRI5 rtol 1e-6)
    assert res.summary["energy_balance_error_J"] < 1e-4 * exchanged
    assert np.all(np.diff(ch["dissipated_energy_J"].to_numpy()) >= -1e-6)


def test_single_vehicle_flag_builds_that_vehicle_of_the_same_scenario():
    full = placement("etr500_pair", 100.0)
    system, names = build_trainset("etr500_pair", TANGENT, s0=100.0, speed=20.0, single_vehicle=1)
    assert system.n_bodies == 7 and names.gaps == ()
    assert names.vehicle_names == ("trailer",) and names.positions_m == (full[1],)
    assert not any(e.startswith("gap_") for e in system.element_names)
    assert system.body_names[0] == "trailer_carbody"
    with pytest.raises(ParameterError, match="single_vehicle"):
        build_trainset("etr500_pair", TANGENT, s0=100.0, speed=20.0, single_vehicle=2)


def test_the_five_car_overturning_train_builds_and_starts_unloaded():
    system, names = build_trainset("overturning_five_car", TANGENT, s0=200.0, speed=20.0)
    assert system.n_bodies == 35 and len(names.gaps) == 4
    ev = evaluate(system)
    for g in names.gaps:
        # coupling points coincide at the start: no coupler force (chord = arc on a tangent)
        assert abs(ev.outputs[f"{g['coupler']}_force_N"]) < 1e-6


@pytest.mark.parametrize("name, n_bodies", [("x2000_pair", 14), ("c80_3pack", 33)])
def test_centre_coupled_and_drawbar_trainsets_build_with_their_bars_unloaded(name, n_bodies):
    system, names = build_trainset(name, TANGENT, s0=200.0, speed=10.0)
    assert system.n_bodies == n_bodies
    out = evaluate(system).outputs
    for g in names.gaps:
        # the bar ends sit at the coupled length on a tangent: no axial force, no offsets (1 N against gears
        # of 100s of kN: the vehicles' static Hertz sinks differ by um, which tilts the bar a little)
        assert abs(out[f"{g['coupler']}_force_N"]) < 1.0
        assert abs(out[f"{g['coupler']}_d_ax_m"]) < 1e-9


def test_single_vehicle_of_a_centre_coupled_trainset():
    # the placement (coupling faces meet) and one vehicle of the same scenario
    s = placement("x2000_pair", 100.0)
    semi = [load_vehicle(v.template).geometry.semi_length for v in load_trainset("x2000_pair").vehicles]
    assert s[0] - s[1] == pytest.approx(semi[0] + semi[1], abs=1e-12)
    system, names = build_trainset("x2000_pair", TANGENT, s0=100.0, speed=10.0, single_vehicle=1)
    assert system.n_bodies == 7 and names.positions_m == (s[1],)


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def test_unknown_template_and_coupling_names_are_refused(tmp_path):
    p = _write(tmp_path, "bad.toml", """
        [[vehicles]]
        template = "etr500_locomotive"
        [[vehicles]]
        template = "no_such_car"
        [gap]
        coupling = "etr500_screw_coupling"
        """)
    with pytest.raises(ParameterError, match=r"vehicles\[1\]\.template"):
        load_trainset(p)
    p = _write(tmp_path, "bad2.toml", """
        [[vehicles]]
        template = "etr500_locomotive"
        count = 2
        [gap]
        coupling = "no_such_coupling"
        """)
    with pytest.raises(ParameterError, match=r"gaps\[1\]\.coupling"):
        load_trainset(p)


def test_a_screw_length_that_makes_the_cars_overlap_is_refused(tmp_path):
    # 0.5 m instead of the tightened 0.76 m: the preload equilibrium would need more than the buffer stroke
    p = _write(tmp_path, "short.toml", """
        [[vehicles]]
        template = "etr500_locomotive"
        [[vehicles]]
        template = "etr500_trailer"
        [gap]
        coupling = "etr500_screw_coupling"
        screw_length = { value = 500, unit = "mm", source = "test: too short" }
        """)
    with pytest.raises(ParameterError, match=r"gaps\[1\]\.screw_length"):
        build_trainset(load_trainset(p), TANGENT, s0=100.0, speed=0.0)


def _coupling_file(tmp_path, replace_from, replace_to):
    src = data_path("couplers", "etr500_screw_coupling").read_text()
    assert replace_from in src
    p = tmp_path / "coupling.toml"
    p.write_text(src.replace(replace_from, replace_to))
    return p


@pytest.mark.parametrize("replace_from, replace_to, match", [
    # a buffer stroke beyond the buffer's free length: fully compressed buffers would let the headstocks overlap
    ('stroke = { value = 110, unit = "mm"', 'stroke = { value = 700, unit = "mm"', "stroke"),
    # a draft-gear (draw gear + screw) curve that is not monotonic: its 4th point below the 3rd
    ("[10, 21.76], [15, 35.94]", "[10, 21.76], [15, 20.0]", r"\[3\]\.force"),
])
def test_bad_coupling_data_in_a_trainset_is_refused_naming_the_item(tmp_path, replace_from, replace_to, match):
    c = _coupling_file(tmp_path, replace_from, replace_to)
    p = _write(tmp_path, "ts.toml", f"""
        [[vehicles]]
        template = "etr500_locomotive"
        [[vehicles]]
        template = "etr500_trailer"
        [gap]
        coupling = "{c}"
        """)
    with pytest.raises(ParameterError, match=match):
        build_trainset(load_trainset(p), TANGENT, s0=100.0, speed=0.0)


def test_relative_yaw_helper_agrees_with_the_placement_on_a_curve():
    # the carbodies of a curved placement differ in yaw by the centre distance over the radius (chord headings)
    radius = 1000.0
    system, names = build_trainset("etr500_pair", Alignment([Curve(3000.0, radius)]), s0=100.0, speed=0.0)
    yaw = []
    for v in names.vehicles:
        o = 13 * system.body_index(v.carbody)
        w, x, y, z = system.initial_state[o + 3:o + 7]
        yaw.append(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    d = names.positions_m[0] - names.positions_m[1]
    assert yaw[0] - yaw[1] == pytest.approx(coupling.relative_yaw_on_curve(d, radius), rel=1e-9)


def test_the_full_etr500_trainset_starts_with_every_gap_at_the_preload():
    system, names = build_trainset("etr500", TANGENT, s0=400.0, speed=20.0)
    assert system.n_bodies == 13 * 7 and len(names.gaps) == 12
    out = evaluate(system).outputs
    for g in names.gaps:
        assert out[f"{g['coupler']}_force_N"] == pytest.approx(PRELOAD, rel=1e-6)
        assert out[f"{g['buffer_left']}_force_N"] == pytest.approx(PRELOAD / 2, rel=1e-6)
        assert out[f"{g['buffer_right']}_force_N"] == pytest.approx(PRELOAD / 2, rel=1e-6)
    # every screw coupler carries its limit-load check (an output event; the default records the time only)
    assert system.event_names == tuple(g["limit_event"] for g in names.gaps)


def test_a_pull_beyond_the_limit_load_breaks_the_coupler_when_asked():
    """The locomotive pulled away from the trailer at 2 m/s: the coupler tension rises through the 1 MN limit
    load (on the draw gear's end stop), the event fires once and, with limit_load="break", the force is zero
    afterwards."""
    system, names = build_trainset("etr500_pair", TANGENT, s0=100.0, speed=20.0, limit_load="break")
    y0 = np.array(system.initial_state)
    v = names.vehicles[0]
    for body in (v.carbody,) + v.bogies + v.wheelsets:
        y0[13 * system.body_index(body) + 7] += 2.0
    res = run(system, 0.1, output_rate_hz=2000.0, initial_state=y0)
    g = names.gaps[0]
    t_fired = res.summary["events_s"][g["limit_event"]]
    assert t_fired is not None and 0.0 < t_fired < 0.1
    ch = res.channels
    f = ch[f"{g['coupler']}_force_N"].to_numpy()
    t = ch["time_s"].to_numpy()
    limit = CS.coupler.limit_load
    assert f[t < t_fired].max() <= limit * (1 + 1e-3)  # below the limit before (a sample at t_fired is "before")
    assert f[t < t_fired].max() > 0.9 * limit
    assert np.all(f[t > t_fired] == 0.0)
    # the buffers open (heads apart, buffer 2 relaxing through its damper), and the books still close: the
    # broken coupler's elastic energy is event energy; 1e-4 of the relative kinetic energy 1/2 m_red dv^2
    assert ch[f"{g['buffer_left']}_contact"].min() == 0.0
    assert np.all(np.diff(ch["dissipated_energy_J"].to_numpy()) >= -1e-6)
    m1, m2 = (load_vehicle(t).total_mass for t in ("etr500_locomotive", "etr500_trailer"))
    assert res.summary["event_energy_J"] > 0.0
    assert res.summary["energy_balance_error_J"] < 1e-4 * 0.5 * m1 * m2 / (m1 + m2) * 2.0 ** 2
    with pytest.raises(ParameterError, match="limit_load"):
        build_trainset("etr500_pair", TANGENT, s0=100.0, speed=20.0, limit_load="explode")


def test_a_linearised_gap_keeps_the_preload_on_the_secant_buffers():
    system, names = build_trainset("etr500_pair_lin2", TANGENT, s0=100.0, speed=20.0)
    out = evaluate(system).outputs
    g = names.gaps[0]
    lin = CS.linearised(0.025)
    k_sec = CS.buffer.characteristic.secant(0.025)
    assert out[f"{g['coupler']}_force_N"] == pytest.approx(PRELOAD, rel=1e-6)
    # each buffer carries half the preload on its secant: x = F / k_sec, both buffers of a pair alike
    assert out[f"{g['buffer_left']}_x2_m"] == pytest.approx(PRELOAD / 2 / k_sec, rel=1e-9)
    assert out[f"{g['buffer_left']}_overlap_m"] == pytest.approx(PRELOAD / k_sec, rel=1e-6)
    assert lin.buffer.characteristic.secant(0.025) == pytest.approx(k_sec, rel=1e-12)


def test_a_template_override_replaces_every_vehicle_of_that_template_and_unknown_names_are_refused():
    from workbench.studies.overturning_guard_rail import vehicle_template
    from workbench.vehicle.templates import load_vehicle

    base = load_vehicle("australian_passenger_car")
    higher = vehicle_template(base.carbody.cg_height + 0.2, base.secondary.roll_stiffness)
    system, names = build_trainset("overturning_five_car", TANGENT, s0=200.0, speed=10.0,
                                   templates={"australian_passenger_car": higher})
    system0, names0 = build_trainset("overturning_five_car", TANGENT, s0=200.0, speed=10.0)
    # every car's carbody body (carbody + bolsters) starts higher by its combined cg's rise (same suspension)
    rise = higher.carbody_with_bolsters().cg_height - base.carbody_with_bolsters().cg_height
    assert 0.1 < rise <= 0.2
    for v, v0 in zip(names.vehicles, names0.vehicles):
        z = system.initial_state[system.state_names.index(f"{v.carbody}_z")]
        z0 = system0.initial_state[system0.state_names.index(f"{v0.carbody}_z")]
        assert z - z0 == pytest.approx(rise, abs=1e-9)
    with pytest.raises(ParameterError, match="templates"):
        build_trainset("overturning_five_car", TANGENT, s0=200.0, speed=10.0, templates={"no_such_car": base})
