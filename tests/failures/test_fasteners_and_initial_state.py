"""Failed fasteners on the flexible track (the stiffness schedule and its events) and the WFOR initial state."""

from __future__ import annotations

import math

import numpy as np
import pytest

from workbench import kernels
from workbench.failures import FastenerFailure, InitialOffsets, WheelFlangeOnRail
from workbench.failures.initial_state import track_frame
from workbench.solve import layout as L
from workbench.solve.elements import SPRING_DAMPER
from workbench.track import Alignment, Curve, RailSetup, Tangent, Transition
from workbench.track.flexible import load_track_parameters
from workbench.vehicle import load_vehicle
from workbench.vehicle.assemble import build_vehicle

TP = load_track_parameters("standard_ballasted")
PIECE = TP.track_piece


def _series(k1, k2):
    return k1 * k2 / (k1 + k2)


K_INTACT = _series(PIECE.rail_lateral_stiffness, PIECE.ground_lateral_stiffness)


def test_schedule_is_intact_outside_and_loses_the_rail_spring_inside_a_long_failed_stretch():
    # 20 m of failed fasteners (failed_lateral_factor 0): more than twice the weighting window, so in the
    # middle every weighted fastener is failed and the rail's lateral spring is gone: k_y = k_yrt * 0 in
    # series = 0 exactly; outside the window the intact series value
    s, k, c = FastenerFailure(s_start=100.0, length=20.0, rail="left").schedule()
    assert PIECE.window_half_width < 10.0
    mid = (s > 100.0 + PIECE.window_half_width + 1.0) & (s < 120.0 - PIECE.window_half_width - 1.0)
    assert mid.any() and np.all(k[mid] == 0.0)
    assert k[-1] == pytest.approx(K_INTACT, rel=1e-12)
    assert k[0] == pytest.approx(K_INTACT, rel=0.01)      # the window edge: weights below exp(-5)
    assert np.all(np.diff(s) > 0.0) and np.all(k <= K_INTACT * (1 + 1e-12))


def test_a_few_failed_fasteners_lower_the_local_stiffness_by_their_weighted_share():
    ff = FastenerFailure(s_start=100.0, count=3, rail="right")
    failed, _tp = ff.structure()
    assert (~failed.intact[:, 1]).sum() == 3 and failed.intact[:, 0].all()
    s, k, _c = ff.schedule()
    i = int(np.argmin(k))
    s_mid = s[i] + 0.5 * (s[i + 1] - s[i])
    # hand computation of the exp-weighted share over the window (flexible.local_rail_support's rule)
    pos = failed.positions
    inside = np.abs(pos - s_mid) <= PIECE.window_half_width
    w = np.exp(-np.abs(pos[inside] - s_mid) / PIECE.influence_length)
    share = np.sum(w * failed.intact[inside, 1]) / np.sum(w)
    assert k[i] == pytest.approx(_series(PIECE.rail_lateral_stiffness * share, PIECE.ground_lateral_stiffness),
                                 rel=1e-12)
    assert 0.0 < k[i] < 0.9 * K_INTACT


def test_fastener_events_write_the_schedule_into_every_track_pieces_lateral_spring():
    tpl = load_vehicle("x2000_power_car")
    track = Alignment([Tangent(500.0)], rails=RailSetup(gauge=tpl.geometry.track_gauge))
    builder, names = build_vehicle(tpl, track, s0=20.0, speed=30.0, track="flexible", build=False)
    info = FastenerFailure(s_start=60.0, count=5).apply(builder, names)
    system = builder.build()
    s, k, c = info["schedule"]
    assert len(system.event_names) == 2 * s.size * len(names.track_pieces)
    ev_f, ev_i = system.arrays.ev_f, system.arrays.ev_i
    for piece in names.track_pieces:
        el = system.elements[f"{piece}_lateral"]
        start = system.float_blocks["sd"][0]
        sd = SPRING_DAMPER.floats
        target = start + el.row * sd.n + sd["k"] + 1   # k_y of that spring in the flat buffer
        rows = np.flatnonzero(ev_i[:, L.EV_TARGET] == target)
        np.testing.assert_allclose(ev_f[rows, L.EV_TRIGGER], s, atol=0.0)
        np.testing.assert_array_equal(ev_f[rows, L.EV_VALUE], k)


@pytest.fixture(scope="module")
def curve_vehicle():
    tpl = load_vehicle("x2000_power_car")
    track = Alignment([Tangent(30.0), Transition.between_radii(40.0, math.inf, 600.0, 0.0, 0.1),
                       Curve(500.0, 600.0, 0.1)])
    system, names = build_vehicle(tpl, track, s0=100.0, speed=20.0)
    return tpl, system, names


def _pose_in_track(system, y, body):
    b = system.body_index(body)
    o = L.BODY_STATES * b
    r = y[o:o + 3]
    s, d = system.alignment.project(float(r[0]), float(r[1]))
    T = track_frame(system.alignment, float(s))
    R = kernels.get("quaternion_matrix")(*y[o + 3:o + 7])
    x_t = T.T @ R[:, 0]
    return float(d), math.atan2(x_t[1], x_t[0]), R


def test_wfor_places_the_bodies_at_the_table_3_offsets_and_yaws(curve_vehicle):
    tpl, system, names = curve_vehicle
    wfor = WheelFlangeOnRail(toward="left")
    y = wfor.initial_state(system, names, tpl)
    y0 = system.initial_state
    for body, (off, yaw_deg) in ((names.wheelsets[0], (0.080, 1.58)), (names.bogies[0], (0.040, 1.58)),
                                 (names.carbody, (0.020, 0.13))):
        d0, psi0, R0 = _pose_in_track(system, y0, body)
        d1, psi1, R1 = _pose_in_track(system, y, body)
        o = L.BODY_STATES * system.body_index(body)
        s, _d = system.alignment.project(float(y0[o]), float(y0[o + 1]))
        T = track_frame(system.alignment, float(s))
        # KTH Table 3 offsets along the track-frame lateral axis (in the cant plane; the plan offset is
        # off cos(cant angle)), none along the other axes: to round-off
        np.testing.assert_allclose(T.T @ (y[o:o + 3] - y0[o:o + 3]), [0.0, off, 0.0], rtol=0, atol=1e-12)
        # the yaw about the track normal, seen in the track frame at the body's s (unchanged by a lateral
        # shift): exact to round-off
        assert psi1 - psi0 == pytest.approx(math.radians(yaw_deg), abs=1e-12), body
        # global angular velocity kept (the wheelset's spin turns with it, in global axes unchanged)
        np.testing.assert_allclose(R1 @ y[o + 10:o + 13], R0 @ y0[o + 10:o + 13], rtol=0, atol=1e-12)
        np.testing.assert_array_equal(y[o + 7:o + 10], y0[o + 7:o + 10])
    # the bogie's other wheelset follows the bogie's rotation: 40 mm - w tan(1.58 deg)
    o = L.BODY_STATES * system.body_index(names.wheelsets[1])
    s, _d = system.alignment.project(float(y0[o]), float(y0[o + 1]))
    T = track_frame(system.alignment, float(s))
    w = tpl.geometry.semi_wheelbase
    assert (T.T @ (y[o:o + 3] - y0[o:o + 3]))[1] == pytest.approx(0.040 - w * math.tan(math.radians(1.58)),
                                                                  abs=1e-12)
    # untouched bodies keep their state exactly
    for body in (names.bogies[1],) + names.wheelsets[2:]:
        o = L.BODY_STATES * system.body_index(body)
        np.testing.assert_array_equal(y[o:o + 13], y0[o:o + 13])


def test_wfor_toward_the_right_mirrors_the_offsets(curve_vehicle):
    tpl, system, names = curve_vehicle
    left = WheelFlangeOnRail(toward="left").offsets(names, tpl).offsets
    right = WheelFlangeOnRail(toward="right").offsets(names, tpl).offsets
    for body, v in left.items():
        np.testing.assert_allclose(right[body][:2], -np.asarray(v[:2]), rtol=0, atol=0)
    assert isinstance(InitialOffsets({names.carbody: (0.0, 0.0)}), InitialOffsets)


def test_vehicle_passing_failed_fasteners_sees_the_lowered_lateral_track_stiffness():
    tpl = load_vehicle("x2000_power_car")
    radius, cant, speed = 600.0, 0.10, 25.0      # a left curve: the flange force is on the right (outer) rail
    track = Alignment([Tangent(30.0), Transition.between_radii(40.0, math.inf, radius, 0.0, cant),
                       Curve(2000.0, radius, cant)])
    builder, names = build_vehicle(tpl, track, s0=110.0, speed=speed, track="flexible", build=False)
    s, k, _c = FastenerFailure(s_start=130.0, count=5, rail="right").apply(builder, names)["schedule"]
    from workbench.solve import run
    from workbench.vehicle.assemble import vehicle_channels
    ch = vehicle_channels(run(builder.build(), 1.6, output_rate_hz=200.0).channels, names)
    s1 = ch["wr1_s_m"].to_numpy()
    d = ch["track_piece_1_lateral_deflection_y_m"].to_numpy()
    f = ch["track_piece_1_lateral_force_y_N"].to_numpy()
    k_here = np.where((s1 >= s[0]) & (s1 < s[-1]), k[np.clip(np.searchsorted(s, s1, side="right") - 1, 0, None)],
                      k[-1])
    soft = k_here < 0.5 * k[-1]
    assert soft.sum() >= 3
    # the block's lateral spring force over its deflection is the scheduled stiffness where it is low (the
    # damper adds c dd/dt: measured within 1 %, 10 % allowed for the block's lateral motion in the stretch)
    np.testing.assert_allclose(f[soft] / d[soft], k_here[soft], rtol=0.10)
    # and the track gives way there: the lateral deflection at least doubles (measured 1.55 vs 0.35 mm)
    assert np.abs(d[soft]).max() > 2.0 * np.abs(d[(s1 < s[0]) & (ch["time_s"] > 0.2)]).max()
