"""Articulated trainsets: carbody ends on shared median bogies (KTH 3-point principle, workbench.vehicle.articulated).

References: statics of the 3-point support (the joint above the median bogie centre carries half of the
supported carbody, the median bogie both ends' shares: a hand computation from the template masses);
the derived ball-and-socket kernel ``workbench.coupling.evaluate.articulation_joint`` (an independent
implementation of the joint law, generated from derivations/articulation.py); the bilinear damper law of
``InterCarbodyDamper.force``; Newton's third law; the kinematics of a relative yaw (a left curve entry
closes the left gap and opens the right one).
"""

import textwrap

import numpy as np
import pytest

from workbench import coupling
from workbench.config import quick_mode
from workbench.coupling.evaluate import articulation_joint
from workbench.params import ParameterError
from workbench.solve import SystemBuilder, run
from workbench.solve import evaluate
from workbench.track import Alignment, Curve, Tangent, Transition
from workbench.vehicle import load_vehicle
from workbench.vehicle.articulated import add_articulation
from workbench.vehicle.templates import STANDARD_GRAVITY as G
from workbench.vehicle.trainset import Gap, Trainset, TrainsetVehicle, build_trainset, load_trainset, placement

TANGENT = Alignment([Tangent(3000.0)])
ART = coupling.load("kth_articulation")
TRAILER = load_vehicle("x2000_trailer")
W_CAR = G * TRAILER.carbody_with_bolsters().mass            # carbody weight [N]
W_BOGIE = G * (TRAILER.bogie_frame.mass + 2 * TRAILER.wheelset.mass)   # bogie frame + 2 wheelsets [N]
THREE = Trainset("three_articulated", "3 articulated X2000-trailer carbodies",
                 tuple(TrainsetVehicle(f"car{k}", "x2000_trailer") for k in range(3)),
                 (Gap("kth_articulation"), Gap("kth_articulation")))


def _bogie_loads(out, names):
    """Sum of the wheel loads Q [N] per built bogie: {bogie name: N}."""
    loads = {}
    for v in names.vehicles:
        for b in v.bogies:
            e = int(b[-1]) - 1                                  # bogie_1 (front) / bogie_2 (rear)
            wrs = [w for w in v.wheel_rail if int(w[-1]) in (2 * e + 1, 2 * e + 2)]
            loads[b] = sum(out[f"{w}_{side}_Q_N"] for w in wrs for side in ("left", "right"))
    return loads


def test_static_state_carries_the_train_weight_with_both_ends_on_each_median_bogie():
    system, names = build_trainset(THREE, TANGENT, s0=100.0, speed=20.0)
    # N carbodies on N + 1 bogies
    assert system.n_bodies == 3 + 4 * 3
    assert [len(v.bogies) for v in names.vehicles] == [2, 1, 1]
    ev = evaluate(system)
    loads = _bogie_loads(ev.outputs, names)
    weight = 3 * W_CAR + 4 * W_BOGIE
    assert sum(loads.values()) == pytest.approx(weight, rel=1e-6)
    # end bogies: half a carbody; median bogies (the rear of car0 and car1): half of each of the two carbodies
    expect = {"car0_bogie_1": W_BOGIE + W_CAR / 2, "car0_bogie_2": W_BOGIE + W_CAR,
              "car1_bogie_2": W_BOGIE + W_CAR, "car2_bogie_2": W_BOGIE + W_CAR / 2}
    assert loads == pytest.approx(expect, rel=1e-6)
    for k in (1, 2):
        # the joint holds the supported end: half the carbody behind, vertical only
        assert ev.outputs[f"gap_{k}_joint_force_z_N"] == pytest.approx(-W_CAR / 2, rel=1e-9)
        assert abs(ev.outputs[f"gap_{k}_joint_force_x_N"]) < 1e-6
        for d in ("damper_1", "damper_2", "damper_3", "damper_4", "anti_roll"):
            assert ev.outputs[f"gap_{k}_{d}_force_N"] == 0.0
    # every body in equilibrium: net force below 1e-6 of its weight (the Hertz approach is solved to ~1e-9)
    nb = system.n_bodies
    assert np.max(np.abs(ev.body_forces_N[:nb])) < 1e-6 * weight
    assert np.max(np.abs(ev.body_moments_N_m[:nb])) < 1e-6 * weight * 1.0      # N m, lever 1 m
    # on the flexible track too (each bogie's track pieces at their own static sink)
    system, names = build_trainset(THREE, TANGENT, s0=100.0, speed=20.0, track="flexible")
    ev = evaluate(system)
    assert sum(_bogie_loads(ev.outputs, names).values()) == pytest.approx(weight, rel=1e-6)
    assert np.max(np.abs(ev.body_forces_N[:system.n_bodies])) < 1e-6 * weight
    # placement: the joint above the median bogie, centre distance a_1 + a_2
    a = TRAILER.geometry.semi_bogie_centre_distance
    s = placement(THREE, 100.0)
    assert np.diff(s) == pytest.approx([-2 * a, -2 * a], abs=1e-12)


def _rot(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_joint_matches_the_derived_kernel_and_the_gap_obeys_the_third_law():
    # two free carbodies, no gravity, joined by the articulation only; a perturbed, moving state
    a = TRAILER.geometry.semi_bogie_centre_distance
    c = TRAILER.carbody_with_bolsters()
    b = SystemBuilder(TANGENT, gravity=(0.0, 0.0, 0.0))
    for name, x in (("car1", 100.0), ("car2", 100.0 - 2 * a)):
        b.add_body(name, c.mass, (c.Ixx, c.Iyy, c.Izz), r0=(x, 0.0, c.cg_height))
    roles = add_articulation(b, "gap", ART, TRAILER, "car1", TRAILER, "car2")
    system = b.build()
    y = system.initial_state.copy()
    rng = np.random.default_rng(6)
    for k in range(2):
        o = 13 * k
        y[o:o + 3] += rng.uniform(-0.02, 0.02, 3)
        q = y[o + 3:o + 7] + np.r_[0.0, rng.uniform(-0.02, 0.02, 3)]
        y[o + 3:o + 7] = q / np.linalg.norm(q)
        y[o + 7:o + 10] = rng.uniform(-0.3, 0.3, 3)             # m/s
        y[o + 10:o + 13] = rng.uniform(-0.05, 0.05, 3)          # rad/s, body axes
    ev = evaluate(system, y)
    # third law: forces sum to zero, and moments about the origin (joint + 5 dampers together)
    F, M = ev.body_forces_N[:2], ev.body_moments_N_m[:2]
    r = np.array([y[0:3], y[13:16]])
    scale = np.max(np.abs(F))
    assert scale > 1e3                                          # the perturbation loads the gap
    assert np.max(np.abs(F.sum(axis=0))) < 1e-9 * scale
    assert np.max(np.abs((np.cross(r, F) + M).sum(axis=0))) < 1e-9 * scale * 100.0
    # the engine's joint (spring_damper in car 1's axes) against the derived kernel, free offset shifted out
    R1, R2 = _rot(y[3:7]), _rot(y[16:20])
    pts = ART.body_points(a - ART.gap / 2, a - ART.gap / 2, c.cg_height, c.cg_height)["joint"]
    w1, w2 = R1 @ y[10:13], R2 @ y[23:26]
    P1, P2 = y[0:3] + R1 @ pts[0], y[13:16] + R2 @ pts[1]
    V1, V2 = y[7:10] + np.cross(w1, R1 @ pts[0]), y[20:23] + np.cross(w2, R2 @ pts[1])
    fo = np.array([0.0, 0.0, W_CAR / 2 / ART.joint.k_z])         # the static preload offset (car 1 axes)
    kern = articulation_joint(ART.joint, P1, P2 - R1 @ fo, V1, V2 - np.cross(w1, R1 @ fo), w1, R1.reshape(-1))
    engine = np.array([ev.outputs[f"{roles['joint']}_force_{ax}_N"] for ax in "xyz"])
    assert engine == pytest.approx(R1.T @ kern.F1, rel=1e-9, abs=1e-6)


def _curve_run():
    # tangent, 20 m clothoid into a left 300 m curve; the leading wheelset 1 m before the transition
    al = Alignment([Tangent(120.0), Transition(20.0, 0.0, 1.0 / 300.0), Curve(300.0, 300.0)])
    a, w = TRAILER.geometry.semi_bogie_centre_distance, TRAILER.geometry.semi_wheelbase
    system, names = build_trainset(THREE, al, s0=119.0 - (a + w), speed=20.0)
    t_end = 0.8 if quick_mode() else 1.5
    return run(system, t_end, output_rate_hz=100.0).channels, names


def test_on_a_curve_entry_the_joint_transmits_forces_and_the_corner_dampers_resist_the_relative_yaw():
    ch, names = _curve_run()
    last = ch.iloc[-1]
    g = "gap_1"
    # a left curve entry yaws the car ahead first: its rear end swings right, the left gap closes (damper
    # compressed, force < 0) and the right gap opens (force > 0); corners 1, 3 left, 2, 4 right
    left = [last[f"{g}_damper_{i}_force_N"] for i in (1, 3)]
    right = [last[f"{g}_damper_{i}_force_N"] for i in (2, 4)]
    assert max(left) < -500.0 and min(right) > 500.0
    # mainly yaw: the antisymmetric part dominates
    assert abs(left[0] + right[0]) < 0.2 * abs(left[0] - right[0])
    # the damper force is the bilinear law of the record at the extension rate (central differences of the
    # extension at 100 Hz; the rate varies over ~0.5 s, so the difference error is far below 1 %)
    ext = ch[f"{g}_damper_1_extension_m"].to_numpy()
    t = ch.time_s.to_numpy()
    rate = (ext[2:] - ext[:-2]) / (t[2:] - t[:-2])
    law = ART.longitudinal[0].force(rate)
    force = ch[f"{g}_damper_1_force_N"].to_numpy()[1:-1]
    assert np.max(np.abs(force - law)) < 0.01 * np.max(np.abs(force))
    # the joint carries lateral and longitudinal forces between the carbodies, on top of the vertical load
    assert abs(last[f"{g}_joint_force_y_N"]) > 100.0
    assert abs(last[f"{g}_joint_force_z_N"]) == pytest.approx(W_CAR / 2, rel=0.05)


def test_no_drift_on_a_tangent():
    system, names = build_trainset(THREE, TANGENT, s0=100.0, speed=20.0)
    ch = run(system, 0.4 if quick_mode() else 1.5, output_rate_hz=50.0).channels
    # nothing excites the train: it stays in its static state to integrator noise (1e-7 of the joint load;
    # the dampers and the lateral motion start from exactly zero)
    for k in (1, 2):
        g = f"gap_{k}"
        assert np.max(np.abs(ch[f"{g}_joint_force_z_N"] / (-W_CAR / 2) - 1.0)) < 1e-7
        for ax in "xy":
            assert np.max(np.abs(ch[f"{g}_joint_force_{ax}_N"])) < 0.05
        for d in ("damper_1", "damper_2", "damper_3", "damper_4", "anti_roll"):
            assert np.max(np.abs(ch[f"{g}_{d}_force_N"])) < 0.05
    for v in names.vehicles:
        assert np.max(np.abs(ch[f"{v.carbody}_y_m"])) < 1e-8
        assert np.max(np.abs(ch[f"{v.carbody}_yaw_rad"])) < 1e-9


def test_single_vehicle_is_the_carbody_on_its_two_bogies_with_the_neighbours_shares_as_loads():
    full_sys, full = build_trainset(THREE, TANGENT, s0=100.0, speed=20.0)
    full_loads = _bogie_loads(evaluate(full_sys).outputs, full)
    system, names = build_trainset(THREE, TANGENT, s0=100.0, speed=20.0, single_vehicle=1)
    assert system.n_bodies == 7 and names.gaps == ()
    assert not any(e.startswith("gap_") for e in system.element_names)
    assert {"car1_single_front_load", "car1_single_rear_load"} <= set(system.element_names)
    ev = evaluate(system)
    loads = _bogie_loads(ev.outputs, names)
    # its front bogie is the median bogie under car0's rear, its rear the one under car1 / car2: same loads
    assert loads == pytest.approx({"car1_bogie_1": full_loads["car0_bogie_2"],
                                   "car1_bogie_2": full_loads["car1_bogie_2"]}, rel=1e-6)
    assert np.max(np.abs(ev.body_forces_N[:7])) < 1e-6 * sum(loads.values())
    # the leading car alone: its own front bogie, the rear one with car1's share
    system, names = build_trainset(THREE, TANGENT, s0=100.0, speed=20.0, single_vehicle=0)
    assert "car0_single_front_load" not in system.element_names
    loads = _bogie_loads(evaluate(system).outputs, names)
    assert loads == pytest.approx({"car0_bogie_1": full_loads["car0_bogie_1"],
                                   "car0_bogie_2": full_loads["car0_bogie_2"]}, rel=1e-6)


def test_the_kth_articulated_train_builds_in_its_static_state():
    ts = load_trainset("kth_articulated")
    assert [v.template for v in ts.vehicles] == ["x2000_power_car"] + ["x2000_trailer"] * 4
    system, names = build_trainset(ts, TANGENT, s0=200.0, speed=20.0)
    # power car (7 bodies) + 4 passenger carbodies on 5 bogies
    assert system.n_bodies == 7 + 4 + 5 * 3
    assert names.gaps[0] == {"coupler": "gap_1_coupler"} and all("joint" in g for g in names.gaps[1:])
    ev = evaluate(system)
    loads = _bogie_loads(ev.outputs, names)
    # the fifth bogie of the train (under Car 3 and Car 4 of the paper): car_2's carrying end
    assert loads["car_2_bogie_2"] == pytest.approx(W_BOGIE + W_CAR, rel=1e-6)
    assert np.max(np.abs(ev.body_forces_N[:system.n_bodies])) < 1e-6 * sum(loads.values())


def test_bad_input(tmp_path):
    # an articulation before the first or after the last vehicle (gap 0, gap 3 of three vehicles)
    for k in (0, 3):
        p = tmp_path / f"bad_{k}.toml"
        p.write_text(textwrap.dedent(f"""
            [[vehicles]]
            template = "x2000_trailer"
            count = 3
            [gap]
            coupling = "kth_articulation"
            [gaps.{k}]
            coupling = "kth_articulation"
            """))
        with pytest.raises(ParameterError, match="gap numbers 1 .. 2"):
            load_trainset(p)
    with pytest.raises(ParameterError, match="template"):
        Trainset("t", "t", (TrainsetVehicle("a", "x2000_trailer"), TrainsetVehicle("b", "no_such_car")),
                 (Gap("kth_articulation"),))
    # a three-piece wagon has no articulated ends
    ts = Trainset("t", "t", (TrainsetVehicle("a", "x2000_trailer"), TrainsetVehicle("b", "c80_gondola_k6")),
                  (Gap("kth_articulation"),))
    with pytest.raises(ParameterError, match="c80_gondola_k6"):
        build_trainset(ts, TANGENT, s0=100.0, speed=10.0)
    # ends of build_vehicle: both supported is no vehicle
    from workbench.vehicle.assemble import build_vehicle
    with pytest.raises(ParameterError, match="ends"):
        build_vehicle(TRAILER, TANGENT, s0=100.0, speed=10.0, ends=("supported", "supported"))
