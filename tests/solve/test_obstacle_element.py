"""The obstacle element (post-derailment contact inside the engine) against the standalone obstacle layer.

Independent references: :func:`workbench.contact.obstacles.obstacle_forces` (the standalone compiled
model, evaluated here on the engine's own states), Newton's third law and the energy balance.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from workbench.config import quick_mode
from workbench.contact import obstacles as ob
from workbench.params import ParameterError
from workbench.solve import SystemBuilder, evaluate, quaternion_from_euler, run
from workbench.track import Alignment, Tangent, load_track_parameters

from ..contact import _wheelset_oracle as od
from ._helpers import omega_body, rotations, state_with

R0 = 0.55          # [m] wheel tape-circle radius (X2000 power car: 1100 mm wheels)
Y_TAPE = 0.75      # [m] tape circles at +-(1.360 / 2 + 0.070)
WS_MASS = 1600.0   # [kg]
WS_INERTIA = (900.0, 120.0, 900.0)   # [kg m^2] roll, spin, yaw (a solid axle with two wheels)


@pytest.fixture(scope="module")
def track():
    params = ob.load_obstacle_parameters("x2000_guidance")
    tp = load_track_parameters(params.track)
    structure = tp.structure(0.0, 30.0)
    obstacles = ob.track_obstacles(structure, tp.rails.gauge, params, s_start=-5.0, s_end=35.0)
    align = Alignment([Tangent(50.0)], rails=tp.rails)
    return params, structure, obstacles, align


def _wheel_pairs(params, body="ws"):
    pairs = []
    for side, yt in (("left", Y_TAPE), ("right", -Y_TAPE)):
        for c in ob.wheel_candidates(0, side, yt, R0, params.wheel):
            pairs.append((body, c))
    return pairs


def _wheelset_system(track, *, x0, y0, dz, v0=(0.0, 0.0, 0.0), spin=None, obstacles=None):
    """A free wheelset with its 4 wheel candidates, flange tips dz above the sleeper top."""
    params, _structure, obs, align = track
    obs = obs if obstacles is None else obstacles
    outer = R0 + params.wheel.flange_height
    z0 = obs.sleeper_top_z + outer + dz
    b = SystemBuilder(align)
    w = v0[0] / outer if spin is None else spin
    b.add_body("ws", WS_MASS, WS_INERTIA, r0=(x0, y0, z0), v0=v0, omega0=(0.0, w, 0.0))
    names = b.add_obstacle_contact("ob", obs, _wheel_pairs(params))
    return b.build(), names


def _standalone(system, obs, pos, rot, vel, om, state, update, out, s_guess):
    cand = system.arrays.ob_cand
    work = np.zeros(ob.N_WORK)
    ob.obstacle_forces(system.alignment.tables, obs.tables, cand, pos, rot, vel, om, s_guess, state, update, out,
                       np.zeros((0, 6)), np.zeros((0, 3)), work)


def test_no_obstacles_costs_one_empty_table():
    b = SystemBuilder()
    b.add_body("m", 10.0, (1.0, 1.0, 1.0), r0=(0.0, 0.0, 1.0))
    b.add_spring_damper("s", "ground", (0.0, 0.0, 1.0), "m", (0.0, 0.0, 0.0), stiffness=1e3)
    s = b.build()
    assert s.arrays.ob_i.shape[0] == 0 and s.arrays.ob_cand.shape == (0, ob.N_CCOL)
    assert s.arrays.body[0, 7] == 0.0   # not projected on the track because of the obstacle type
    ev = evaluate(s)
    assert ev.body_forces_N[0, 2] == pytest.approx(-10.0 * 9.80665)


def test_forces_moments_and_third_law_equal_standalone(track):
    """At arbitrary penetrating states (fresh slots): engine body forces = gravity + obstacle_forces, ground = -sum."""
    params, _s, obs, _a = track
    system, names = _wheelset_system(track, x0=1.3, y0=0.25, dz=0.0)
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(6):
        yaw, pitch, roll = rng.normal(0.0, [0.05, 1.0, 0.02])
        q = quaternion_from_euler(yaw, pitch, roll)
        r = np.array([1.3 + rng.uniform(-0.2, 0.2), 0.25 + rng.uniform(-0.05, 0.05),
                      obs.sleeper_top_z + R0 + params.wheel.flange_height - rng.uniform(0.0, 0.004)])
        v = rng.normal(0.0, [5.0, 0.5, 0.5])
        w_body = rng.normal(0.0, [0.5, 10.0, 0.5])
        y = state_with(system, "ws", r=r, q=q, v=v, omega=w_body)
        ev = evaluate(system, y)
        R = Rotation.from_quat([q[1], q[2], q[3], q[0]]).as_matrix()   # (w, x, y, z) -> scipy (x, y, z, w)
        out = np.zeros((4, ob.N_OUT))
        _standalone(system, obs, r[None, :], R[None], v[None, :], (R @ w_body)[None, :], ob.new_contact_state(4),
                    False, out, np.full(4, r[0]))
        F = out[:, ob.OUT_FXG:ob.OUT_FZG + 1].sum(axis=0)
        M = out[:, ob.OUT_MXG:ob.OUT_MZG + 1].sum(axis=0)
        scale = max(np.abs(F).max(), 1.0)
        # round-off of the two evaluation orders only: 1e-9 of the force
        assert np.allclose(ev.body_forces_N[0], F + WS_MASS * np.array([0.0, 0.0, -9.80665]), rtol=0, atol=1e-9 * scale)
        assert np.allclose(ev.body_moments_N_m[0], M, rtol=0, atol=1e-9 * scale)
        # third law: the ground takes -F, and the moment about the origin balances
        assert np.allclose(ev.body_forces_N[1], -F, rtol=0, atol=1e-9 * scale)
        assert np.allclose(ev.body_moments_N_m[1], -(M + np.cross(r, F)), rtol=0, atol=1e-8 * scale)
        # outputs are the per-candidate standalone rows
        for k, n in enumerate(names):
            assert ev.outputs[f"{n}_force_z_global_N"] == pytest.approx(out[k, ob.OUT_FZG], abs=1e-9 * scale)
            assert ev.outputs[f"{n}_max_penetration_m"] == pytest.approx(out[k, ob.OUT_MAX_PEN], abs=1e-12)
        checked += np.abs(F).max() > 1e3
    assert checked >= 3   # the random states do penetrate


def test_force_history_rolling_over_sleepers_equals_standalone(track):
    """RK4 run sampled every step; the standalone model replayed on the sampled states with the same slot updates."""
    params, _s, obs, _a = track
    dt = 2e-5
    t_end = 0.03 if quick_mode() else 0.08
    system, names = _wheelset_system(track, x0=0.9, y0=0.25, dz=0.002, v0=(15.0, 0.3, -0.5))
    res = run(system, t_end, method="rk4", dt=dt, output_rate_hz=1.0 / dt)
    ch = res.channels
    Rs = rotations(ch, "ws")
    pos = ch[["ws_x_m", "ws_y_m", "ws_z_m"]].to_numpy()
    vel = ch[["ws_vx_m_per_s", "ws_vy_m_per_s", "ws_vz_m_per_s"]].to_numpy()
    om = np.einsum("nij,nj->ni", Rs, omega_body(ch, "ws"))
    state = ob.new_contact_state(4)
    s_guess = np.full(4, pos[0, 0])
    out = np.zeros((4, ob.N_OUT))
    ref = np.zeros((len(ch), 4))
    for k in range(len(ch)):
        args = (pos[k:k + 1], Rs[k:k + 1], vel[k:k + 1], om[k:k + 1])
        _standalone(system, obs, *args, state, False, out, s_guess)
        ref[k] = out[:, ob.OUT_FZG]
        _standalone(system, obs, *args, state, True, out, s_guess)
    eng = np.column_stack([ch[f"{n}_force_z_global_N"].to_numpy() for n in names])
    peak = np.abs(ref).max()
    assert peak > 5e4   # it does hit sleepers
    # tolerance: the states pass through the Euler-angle channels (round-off ~1e-15 rad, x stiffness
    # ~1e8 N/m x 0.6 m lever -> ~1e-5 N); 1e-7 of the peak is far above that, far below any physics
    assert np.max(np.abs(eng - ref)) <= 1e-7 * peak
    # several sleepers touched while rolling
    assert ch[f"{names[0]}_n_active"].max() >= 1.0


def test_energy_balance_and_monotone_dissipation_on_sleepers(track):
    """Sleeper and fastener contacts only: kinetic + gravity + elastic + dissipated stays constant."""
    params, _structure, obs, _a = track
    no_ballast = ob.ObstacleSet(obs.features, None, obs.sleeper_positions, obs.sleeper_length, obs.sleeper_width,
                                obs.sleeper_top_z)
    system, _names = _wheelset_system(track, x0=1.0, y0=0.25, dz=0.01, v0=(8.0, 0.2, 0.0), obstacles=no_ballast)
    # steps landing on the 5 kHz samples (0.2 ms), as this check was set: the impact laws take v0 from the
    # accepted steps, so the balance of the hysteresis closes to the step length (accuracy-set steps at this
    # rtol leave 7.5e-3 of the dissipated energy, benchmarks/bench_integrator_settings.py)
    res = run(system, 0.06 if quick_mode() else 0.2, rtol=1e-9, atol=1e-11, output_rate_hz=5000.0,
              sampling="landing")
    ch = res.channels
    diss = ch["dissipated_energy_J"].to_numpy()
    drop = WS_MASS * 9.80665 * 0.01
    assert diss[-1] > 0.5 * drop          # impacts and friction did dissipate (more than half the 10 mm drop)
    assert np.all(np.diff(diss) >= -1e-9)  # never created
    drift = res.summary["energy_balance_error_J"]
    # the balance closes to the integrator error and the box-gap kinematics (yaw neglected in the side view)
    assert drift <= 1e-3 * diss[-1]


def test_energy_balance_on_flat_ballast_shoulder(track):
    """A block sinking and sliding on the flat shoulder (no sleeper under it): ballast law closes the balance."""
    params, _s, obs, align = track
    b = SystemBuilder(align)
    y_shoulder = 0.5 * obs.sleeper_length + 0.2
    cyl = ob.ContactCandidate(0, (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), radius=0.45, half_width=0.04, rounding=0.005,
                              name="shoe")
    z_surface = obs.tables[6][ob.B_ZS]
    b.add_body("blk", 800.0, (50.0, 50.0, 50.0), r0=(5.0, y_shoulder, z_surface + 0.455 + 0.005), v0=(2.0, 0.0, -1.0))
    b.add_obstacle_contact("bal", obs, [("blk", cyl)])
    system = b.build()
    res = run(system, 0.2 if quick_mode() else 0.5, rtol=1e-9, atol=1e-11, output_rate_hz=2000.0)
    ch = res.channels
    diss = ch["dissipated_energy_J"].to_numpy()
    assert ch["bal_shoe_ballast_sinkage_m"].max() > 1e-3
    assert np.all(np.diff(diss) >= -1e-9)
    assert res.summary["energy_balance_error_J"] <= 1e-4 * diss[-1]
    # it slows down on the ballast (ploughing + friction + drag, no spin)
    assert ch["blk_vx_m_per_s"].iloc[-1] < 0.9 * 2.0


def test_demo_bounce_at_200_kmh(track):
    """The engine against the wheelset oracle (its own fixed-step RK4) for the derailed X2000 wheelset at 200 km/h.

    Same wheelset (no sprung share), same start: flange tips 5 mm above the sleeper tops, 0.25 m to the
    left, rolling at 200 km/h. The demo's wheelset has its yaw held at zero; the engine's is free but both
    flanges strike the same sleepers symmetrically, so it stays at zero. Remaining differences: DOPRI5
    against RK4 at dt = 1 us, and the impact velocity stored at the end of an accepted step (engine) or the
    start of the next (demo). Measured (8 m): z within 0.23 mm of a 6.4 mm bounce range, peak force 0.5 %,
    speed 8.5 mm/s; the tolerances below are about twice that.
    """
    sh = od.load_wheelset_share("x2000_power_car")
    sh0 = dataclasses.replace(sh, sprung_mass=0.0, suspension_stiffness=0.0, suspension_damping=0.0)
    distance = 4.0 if quick_mode() else 8.0
    # the oracle's track (_wheelset_oracle.bounce_over_sleepers): sleepers from s = 0, rails beyond both ends
    params = ob.load_obstacle_parameters(sh.obstacles)
    tp = load_track_parameters(params.track)
    length = distance + 10.0
    obstacles = ob.track_obstacles(tp.structure(0.0, length), tp.rails.gauge, params, s_start=-5.0,
                                   s_end=length + 5.0)
    align = Alignment([Tangent(length + 20.0)], rails=tp.rails)
    v = 200.0 / 3.6
    outer = sh.r0 + params.wheel.flange_height
    height = obstacles.sleeper_top_z + 0.005 + outer
    dur = distance / v
    demo = od.run_wheelset(sh0, obstacles, params.wheel, align=align, speed=v, lateral_shift=0.25, height=height,
                           duration=dur, dt=1e-6, record_every=10)
    b = SystemBuilder(align)
    b.add_body("ws", sh.wheelset_mass, (sh.roll_inertia, sh.spin_inertia, sh.roll_inertia), r0=(0.0, 0.25, height),
               v0=(v, 0.0, 0.0), omega0=(0.0, v / outer, 0.0))
    pairs = []
    for side in ("left", "right"):
        yt = sh.tape_circle_y if side == "left" else -sh.tape_circle_y
        pairs += [("ws", c) for c in ob.wheel_candidates(0, side, yt, sh.r0, params.wheel)]
    b.add_obstacle_contact("ob", obstacles, pairs)
    res = run(b.build(), dur, rtol=1e-7, atol=1e-9, output_rate_hz=1e5, h_max=1e-4)
    ch = res.channels
    t = ch["time_s"].to_numpy()
    tr = demo.trajectory
    axle = rotations(ch, "ws")[:, :, 1]
    assert np.abs(np.arctan2(-axle[:, 0], axle[:, 1])).max() < 1e-6     # yaw
    z = ch["ws_z_m"].to_numpy()
    assert np.ptp(z) > 5e-3    # it bounces
    assert np.max(np.abs(z - np.interp(t, tr["t_s"], tr["z_m"]))) < 5e-4
    assert np.max(np.abs(ch["ws_vx_m_per_s"].to_numpy() - np.interp(t, tr["t_s"], tr["vx_m_per_s"]))) < 0.02
    fz = sum(ch[f"ob_{n}_force_z_global_N"] for n in ("left_flange", "left_tread", "right_flange", "right_tread"))
    peak_demo = (tr["left_force_z_N"] + tr["right_force_z_N"]).max()
    assert peak_demo > 1e5
    assert fz.max() == pytest.approx(peak_demo, rel=0.01)


def test_bad_input(track):
    params, _s, obs, align = track
    b = SystemBuilder(align)
    b.add_body("ws", WS_MASS, WS_INERTIA, r0=(0.0, 0.0, 1.0))
    c = ob.wheel_candidates(0, "left", Y_TAPE, R0, params.wheel)[0]
    with pytest.raises(ParameterError, match="body"):
        b.add_obstacle_contact("x", obs, [("nobody", c)])
    with pytest.raises(ParameterError, match="ground"):
        b.add_obstacle_contact("x", obs, [("ground", c)])
    with pytest.raises(ParameterError, match="ObstacleSet"):
        b.add_obstacle_contact("x", "sleepers", [("ws", c)])
    with pytest.raises(ParameterError, match="ContactCandidate"):
        b.add_obstacle_contact("x", obs, [("ws", "flange")])
    with pytest.raises(ParameterError, match="at least one"):
        b.add_obstacle_contact("x", obs, [])
    with pytest.raises(ParameterError, match="one body per candidate"):
        b.add_obstacle_contact("x", obs, ob.CandidateSet((c,)), bodies=["ws", "ws"])
    b.add_obstacle_contact("x", obs, ob.CandidateSet((c,)), bodies="ws")
    other = ob.ObstacleSet(obs.features[:3])
    with pytest.raises(ParameterError, match="one obstacle set per System"):
        b.add_obstacle_contact("y", other, [("ws", c)])
    with pytest.raises(ParameterError, match="unique"):
        b.add_obstacle_contact("x", obs, [("ws", c)])   # x_left_flange exists


def test_event_switches_a_candidate_off(track):
    """An event deactivates the candidate: no force afterwards, the block falls freely through the ballast."""
    _params, _s, obs, align = track
    b = SystemBuilder(align)
    cyl = ob.ContactCandidate(0, (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), radius=0.45, half_width=0.04, rounding=0.005,
                              name="shoe")
    z_surface = obs.tables[6][ob.B_ZS]
    b.add_body("blk", 800.0, (50.0, 50.0, 50.0), r0=(5.0, 0.5 * obs.sleeper_length + 0.2, z_surface + 0.455))
    (el,) = b.add_obstacle_contact("bal", obs, [("blk", cyl)])
    b.add_event("gone", element=el, action="deactivate", time=0.1)
    res = run(b.build(), 0.2, output_rate_hz=1000.0)
    ch = res.channels
    before = ch[ch["time_s"] < 0.1]
    after = ch[ch["time_s"] > 0.1]
    assert before["bal_shoe_ballast_force_z_N"].iloc[-1] > 0.5 * 800.0 * 9.80665   # resting on the bed
    assert np.all(after["bal_shoe_force_z_N"] == 0.0)
    # free fall after the event: vz(t) = vz(0.1) - g (t - 0.1)
    t = after["time_s"].to_numpy()
    vz0 = ch.loc[ch["time_s"] == 0.1, "blk_vz_m_per_s"].iloc[0]
    assert np.allclose(after["blk_vz_m_per_s"], vz0 - 9.80665 * (t - 0.1), atol=1e-9)
