"""Inter-vehicle element types in the engine: screw coupler, buffer pair, overturning coupler; output events.

References: the Python-level evaluation ``workbench.coupling.evaluate`` (same
generated kernels, called with numpy from the Python kinematics of
``evaluate.attach``) for forces and moments; Newton's third law; the
buffers' dissipation ``c1 x1dot^2 + c2 x2dot^2`` without friction; a
scripted pull for the limit-load event; the engine's energy balance.
"""

import math

import numpy as np
import pytest

from workbench import coupling
from workbench.coupling import evaluate as cev
from workbench.params import ParameterError
from workbench.solve import SystemBuilder, run
from workbench.solve import evaluate

CS = coupling.load("etr500_screw_coupling")
OC = coupling.load("overturning_coupler")
SEMI, CG = 13.05, 1.8
FLIP = np.diag([-1.0, -1.0, 1.0])


def _rot(yaw, pitch, roll):
    cy, sy, cp, sp, cr, sr = (math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch), math.cos(roll),
                              math.sin(roll))
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1.0]])
    Ry = np.array([[cp, 0, sp], [0, 1.0, 0], [-sp, 0, cp]])
    Rx = np.array([[1.0, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx


# (car 2 offset from its nominal place [m], car 2 yaw/pitch/roll [rad], car 2 velocity [m/s], car 2 omega body
#  [rad/s], car 1 omega body [rad/s], car 2 reversed)
CONFIGS = [
    ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0, 0, 0), (0, 0, 0), False),
    ((0.004, 0.02, -0.01), (0.01, 0.002, -0.003), (0.3, -0.05, 0.02), (0.01, -0.02, 0.05), (0.0, 0.01, -0.03), False),
    ((-0.004, -0.05, 0.003), (-0.005, -0.004, 0.01), (-0.02, 0.1, 0.0), (0.0, 0.03, -0.02), (0.02, 0.0, 0.01),
     True),
]


def _poses(cfg, gap):
    """Car 1 at the origin region, car 2 behind it at centre distance 2 SEMI - gap plus the offset."""
    off, ang, v2, om2, om1, rev = cfg
    R1 = _rot(0.003, -0.001, 0.002)
    r1 = np.array([0.2, 0.1, CG])
    R2 = _rot(*ang)
    if rev:
        R2 = R2 @ FLIP  # body x points backwards along the train
    r2 = r1 + R1 @ np.array([-(2 * SEMI - gap), 0.0, 0.0]) + np.array(off)
    v1 = np.array([10.0, 0.0, 0.0])
    return (r1, R1, v1, np.array(om1, float)), (r2, R2, v1 + np.array(v2), np.array(om2, float)), rev


def _quat(R):
    from scipy.spatial.transform import Rotation
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return (w, x, y, z)


def _two_cars(pose1, pose2):
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    for name, (r, R, v, om) in (("car1", pose1), ("car2", pose2)):
        b.add_body(name, 40e3, (8e4, 2e6, 2e6), r0=r, q0=_quat(R), v0=v, omega0=om)
    return b


def _body_frame(p, rev):
    """A car-end frame point as a body-frame point (reversed body: x, y flipped)."""
    return FLIP @ np.asarray(p) if rev else np.asarray(p)


def _reference(pose, local_car_end, rev):
    r, R, v, om = pose
    Rc = R @ FLIP if rev else R
    w = R @ om  # global angular velocity
    p, pv = cev.attach(r, Rc, v, w, local_car_end)
    return p, pv, w, Rc


def _check_loads(ev, wrenches, c1, c2):
    F = np.zeros((2, 3))
    M = np.zeros((2, 3))
    for w in wrenches:
        (fa, ma), (fb, mb) = w.body_loads(c1, c2)
        F += [fa, fb]
        M += [ma, mb]
    scale = max(1.0, np.abs(F).max())
    # same kernels and double arithmetic; only the attachment kinematics are computed twice (round-off)
    np.testing.assert_allclose(ev.body_forces_N[:2], F, rtol=0.0, atol=1e-9 * scale)
    np.testing.assert_allclose(ev.body_moments_N_m[:2], M, rtol=0.0, atol=1e-9 * scale * 2 * SEMI)
    # Newton's third law: forces and moments (about the origin) of the two bodies sum to zero
    tot_f = ev.body_forces_N[:2].sum(axis=0)
    tot_m = (ev.body_moments_N_m[:2] + np.cross([c1, c2], ev.body_forces_N[:2])).sum(axis=0)
    assert np.abs(tot_f).max() <= 1e-9 * scale
    assert np.abs(tot_m).max() <= 1e-9 * scale * 2 * SEMI


@pytest.mark.parametrize("cfg", CONFIGS)
def test_screw_coupling_gap_loads_equal_the_python_reference(cfg):
    delta = 0.025
    pose1, pose2, rev = _poses(cfg, delta)
    pts = CS.points(SEMI, SEMI, CG, CG)
    b = _two_cars(pose1, pose2)
    b.add_screw_coupler("sc", "car1", pts.hook1, "car2", _body_frame(pts.hook2, rev),
                        characteristic=CS.coupler.characteristic, screw_length=CS.screw_length,
                        damping=CS.coupler.damping, limit_load=CS.coupler.limit_load)
    x2 = {"left": 0.011, "right": 0.009}
    for side in ("left", "right"):
        b.add_buffer_pair(f"b_{side}", "car1", getattr(pts, f"buffer1_{side}"), "car2",
                          _body_frame(getattr(pts, f"buffer2_{side}"), rev), pair=CS.pair(side), reversed_2=rev,
                          x2_initial=x2[side])
    ev = evaluate(b.build())
    h1 = _reference(pose1, pts.hook1, False)
    h2 = _reference(pose2, pts.hook2, rev)
    ws = [cev.screw_coupler(CS.coupler, CS.screw_length, h1[0], h2[0], h1[1], h2[1])]
    assert ev.outputs["sc_force_N"] == pytest.approx(ws[0].info["coupler_force_N"], rel=1e-9, abs=1e-6)
    assert ev.outputs["sc_force_N"] > 0.0
    for side in ("left", "right"):
        a1 = _reference(pose1, getattr(pts, f"buffer1_{side}"), False)
        a2 = _reference(pose2, getattr(pts, f"buffer2_{side}"), rev)
        w = cev.buffer_pair(CS.pair(side), a1[0], a2[0], a1[1], a2[1], a1[2], a2[2], a1[3], a2[3], x2[side])
        ws.append(w)
        assert ev.outputs[f"b_{side}_force_N"] == pytest.approx(w.info["buffer_force_N"], rel=1e-9, abs=1e-6)
        assert ev.outputs[f"b_{side}_force_N"] > 0.0  # in contact in every configuration
        assert ev.outputs[f"b_{side}_x1_m"] == pytest.approx(w.info["x1_m"], rel=0.0, abs=1e-12)
    _check_loads(ev, ws, pose1[0], pose2[0])


@pytest.mark.parametrize("cfg", CONFIGS)
def test_overturning_coupler_loads_equal_the_python_reference(cfg):
    oc = coupling.OverturningCoupler(**{**{k: getattr(OC, k) for k in ("name", "k_x", "k_y", "k_z", "k_roll",
                                                                        "k_pitch", "k_yaw", "yaw_free",
                                                                        "swing_arm")},
                                        "c_x": 5e4, "c_y": 2e4, "c_z": 1e4})  # damping exercised too
    pose1, pose2, rev = _poses(cfg, -0.003)  # coupling points 3 mm apart along x: tension
    p1_local, p2_local = np.array([-SEMI, 0.0, -0.9]), np.array([SEMI, 0.0, -0.9])
    b = _two_cars(pose1, pose2)
    b.add_overturning_coupler("oc", "car1", p1_local, "car2", _body_frame(p2_local, rev), coupler=oc,
                              reversed_2=rev)
    ev = evaluate(b.build())
    a1 = _reference(pose1, p1_local, False)
    a2 = _reference(pose2, p2_local, rev)
    w = cev.overturning_coupler(oc, a1[0], a2[0], a1[1], a2[1], a1[2], a2[2], a1[3], a2[3])
    assert ev.outputs["oc_force_N"] == pytest.approx(w.info["coupler_force_N"], rel=1e-9, abs=1e-6)
    np.testing.assert_allclose([ev.outputs[f"oc_{k}"] for k in ("d_x_m", "d_y_m", "d_z_m", "roll_rad",
                                                                "pitch_rad", "yaw_rad")],
                               w.info["deflections"], rtol=0.0, atol=1e-12)
    assert ev.elastic_energy_J == pytest.approx(w.info["elastic_energy_J"], rel=1e-9)
    _check_loads(ev, [w], pose1[0], pose2[0])


def _pair_system(gap_m, closing_m_per_s, x2, friction=None):
    """Two parallel cars, car 2 behind car 1 with the buffer heads overlapping by gap_m (negative: apart)."""
    pts = CS.points(SEMI, SEMI, CG, CG)
    pose1 = (np.array([0.0, 0.0, CG]), np.eye(3), np.zeros(3), np.zeros(3))
    pose2 = (np.array([-(2 * SEMI - gap_m), 0.0, CG]), np.eye(3), np.array([closing_m_per_s, 0.0, 0.0]),
             np.zeros(3))
    pair = CS.pair("left")
    if friction is not None:
        from dataclasses import replace
        pair = replace(pair, heads=replace(pair.heads, friction=friction))
    b = _two_cars(pose1, pose2)
    b.add_buffer_pair("bp", "car1", pts.buffer1_left, "car2", pts.buffer2_left, pair=pair, x2_initial=x2)
    b.add_screw_coupler("sc", "car1", pts.hook1, "car2", pts.hook2, characteristic=CS.coupler.characteristic,
                        screw_length=CS.screw_length, damping=CS.coupler.damping, limit_load=CS.coupler.limit_load)
    return b.build(), pair


@pytest.mark.parametrize("gap", [-0.05, -0.001, 0.0, 0.002, 0.02, 0.08])
@pytest.mark.parametrize("closing", [-3.0, -0.1, 0.0, 0.1, 3.0])
def test_buffer_never_pulls_and_screw_coupler_never_pushes(gap, closing):
    sysm, _pair = _pair_system(gap, closing, 0.5 * max(gap, 0.0))
    ev = evaluate(sysm)
    out = ev.outputs
    assert out["bp_force_N"] >= 0.0
    assert out["sc_force_N"] >= 0.0
    # the buffer pushes car 1 forward (+x) or nothing; the chain pulls it back or nothing. Split the two by
    # evaluating each element alone through its own output: the force on car 1 along x is N - F_coupler
    assert ev.body_forces_N[0, 0] == pytest.approx(out["bp_force_N"] - out["sc_force_N"], rel=1e-9, abs=1e-6)
    if gap < 0.0:
        assert out["bp_force_N"] == 0.0 and out["bp_contact"] == 0.0


def test_buffer_pair_dissipation_is_the_two_dampers_without_friction():
    """In contact and mu = 0: -P - dV/dt = c1 x1dot^2 + c2 x2dot^2 (the kernel's force is consistent with V)."""
    closing = 0.4
    sysm, pair = _pair_system(0.02, closing, 0.012, friction=0.0)
    # the screw coupler in the same system dissipates c_h edot^2 (its chain is taut here); added below
    b_ev = evaluate(sysm)
    x2dot = b_ev.derivative[sysm.elements["bp"].state]
    x1dot = closing - x2dot  # ddelta = closing speed for parallel cars along x
    sc = b_ev.outputs["sc_elongation_rate_m_per_s"]
    sc_diss = CS.coupler.damping * sc * sc if b_ev.outputs["sc_force_N"] > 0.0 else 0.0
    expected = pair.ahead.damping * x1dot ** 2 + pair.behind.damping * x2dot ** 2 + sc_diss
    assert b_ev.derivative[sysm.arrays.i_diss] == pytest.approx(expected, rel=1e-9)
    assert b_ev.outputs["bp_contact"] == 1.0 and b_ev.outputs["sc_force_N"] > 0.0


def test_bad_buffer_pair_input_is_refused():
    pts = CS.points(SEMI, SEMI, CG, CG)
    b = _two_cars((np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3)),
                  (np.array([-26.0, 0, 0]), np.eye(3), np.zeros(3), np.zeros(3)))
    with pytest.raises(ParameterError, match="bp.pair"):
        b.add_buffer_pair("bp", "car1", pts.buffer1_left, "car2", pts.buffer2_left, pair=CS.buffer)
    with pytest.raises(ParameterError, match="reversed_2"):
        b.add_buffer_pair("bp", "car1", pts.buffer1_left, "car2", pts.buffer2_left, pair=CS.pair("left"),
                          reversed_2="yes")
    with pytest.raises(ParameterError, match="limit_load"):
        b.add_screw_coupler("sc", "car1", pts.hook1, "car2", pts.hook2, characteristic=CS.coupler.characteristic,
                            screw_length=0.76, damping=0.0, limit_load=-1.0)


# ------------------------------------------------------------------------------------------- limit-load event
PULL_SPEED = 0.05       # m/s
HEAVY = 1e12            # kg: the pulling body follows its initial velocity (a scripted pull; see below)
LIMIT = 300e3           # N, inside the table (the characteristic reaches 319.9 kN at 50 mm)


def _scripted_pull(action):
    """A screw coupler from a ground hook to a very heavy body moving away at PULL_SPEED.

    With m = 1e12 kg the coupler force (< 1 MN) changes the body's speed by < 1e-6 m/s^2 x t: over the 0.6 s
    run its path deviates from the scripted line by < 2e-7 m, i.e. < 4e-6 s in the crossing time.
    """
    ch = CS.coupler.characteristic
    L0 = 0.7
    e0 = 0.02
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("puller", HEAVY, (1e12, 1e12, 1e12), r0=(L0 + e0, 0.0, 0.0), v0=(PULL_SPEED, 0.0, 0.0))
    b.add_screw_coupler("coupler", "puller", (0.0, 0.0, 0.0), "ground", (0.0, 0.0, 0.0), characteristic=ch,
                        screw_length=L0, damping=0.0, limit_load=LIMIT)
    b.add_event("limit", element="coupler" if action != "record" else None, action=action,
                output=("coupler", "force_N"), threshold=LIMIT)
    e_lim = ch.inverse(LIMIT)
    return b.build(), (e_lim - e0) / PULL_SPEED


@pytest.mark.parametrize("action", ["record", "deactivate"])
def test_limit_load_event_fires_when_the_pull_reaches_the_limit(action):
    sysm, t_expected = _scripted_pull(action)
    res = run(sysm, 0.7, rtol=1e-8, atol=1e-10, h_max=5e-3, output_rate_hz=200.0)
    t_fired = res.summary["events_s"]["limit"]
    # linear location of a piecewise-linear f_h(e(t)) with e linear in t: exact up to the scripted-pull error
    assert t_fired == pytest.approx(t_expected, abs=1e-5)
    f = res.channels["coupler_force_N"].to_numpy()
    t = res.channels["time_s"].to_numpy()
    after = t > t_fired + 1e-9
    if action == "record":
        assert f[after].min() > LIMIT  # still pulling, the event only recorded the time
    else:
        assert np.all(f[after] == 0.0)  # coupler broken: no force
        # its elastic energy at the limit left with it, booked as event energy: the balance still closes
        assert res.summary["event_energy_J"] > 0.0
    assert res.summary["energy_balance_error_J"] <= 1e-6 * max(res.summary["event_energy_J"], 1.0) + 1e-3


def test_output_event_needs_a_known_output():
    b = SystemBuilder()
    b.add_body("m", 1.0, (1.0, 1.0, 1.0))
    b.add_spring_damper("s", "ground", (0, 0, 0), "m", (0, 0, 0), stiffness=1.0)
    with pytest.raises(ParameterError, match="e.output"):
        b.add_event("e", element="s", output=("s", "no_such_output"), threshold=1.0)
    with pytest.raises(ParameterError, match="e.trigger"):
        b.add_event("e", element="s", output=("s", "force_x_N"), threshold=1.0, time=1.0)
    with pytest.raises(ParameterError, match="e.element"):
        b.add_event("e", element=None, action="deactivate", time=1.0)
    with pytest.raises(ParameterError, match="e.threshold"):
        b.add_event("e", element="s", time=1.0, threshold=2.0)


# ---------------------------------------------------------------------------------------------- energy balance
def test_energy_balance_of_two_free_cars_bumping_and_yawing():
    """Car 2 runs into car 1 at 0.5 m/s with a yaw rate: buffers (friction on), coupler, overturning coupler on
    a second gap. The engine's balance closes to the integration error (rtol 1e-9)."""
    pts = CS.points(SEMI, SEMI, CG, CG)
    R2 = _rot(0.004, 0.0, 0.0)
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("car1", 40e3, (8e4, 2e6, 2e6), r0=(0.0, 0.0, CG), v0=(5.0, 0.0, 0.0))
    b.add_body("car2", 40e3, (8e4, 2e6, 2e6), r0=(-(2 * SEMI - 0.01), 0.02, CG), q0=_quat(R2),
               v0=(5.5, 0.0, 0.0), omega0=(0.0, 0.0, 0.02))
    b.add_body("car3", 40e3, (8e4, 2e6, 2e6), r0=(-(4 * SEMI - 0.01), 0.0, CG), v0=(5.0, 0.0, 0.0))
    b.add_screw_coupler("sc", "car1", pts.hook1, "car2", pts.hook2, characteristic=CS.coupler.characteristic,
                        screw_length=CS.screw_length, damping=CS.coupler.damping, limit_load=CS.coupler.limit_load)
    for side in ("left", "right"):
        b.add_buffer_pair(f"b_{side}", "car1", getattr(pts, f"buffer1_{side}"), "car2",
                          getattr(pts, f"buffer2_{side}"), pair=CS.pair(side), x2_initial=0.004)
    oc = coupling.OverturningCoupler(**{**{k: getattr(OC, k) for k in ("name", "k_x", "k_y", "k_z", "k_roll",
                                                                        "k_pitch", "k_yaw", "yaw_free",
                                                                        "swing_arm")},
                                        "c_x": 5e4, "c_y": 2e4, "c_z": 1e4})
    b.add_overturning_coupler("oc", "car2", (-SEMI, 0.0, -0.9), "car3", (SEMI, 0.0, -0.9), coupler=oc)
    res = run(b.build(), 0.4, rtol=1e-9, atol=1e-11, output_rate_hz=500.0)
    ch = res.channels
    assert ch["b_left_force_N"].max() > 50e3  # the bump loads the buffers
    diss = ch["dissipated_energy_J"].to_numpy()
    assert np.all(np.diff(diss) >= -1e-9)  # dampers and head friction only take energy out
    scale = ch["kinetic_energy_J"].iloc[0]
    assert res.summary["energy_balance_error_J"] <= 1e-7 * scale


# ------------------------------------------------------------------------------- centre coupler and drawbar
CC = coupling.load("x2000_centre_coupler", configuration="Std")
DB = coupling.load("c80_drawbar", configuration="drawbar")
IC = coupling.load("c80_drawbar", configuration="interlock")


def _bar_case(cfg, length, add):
    """Two cars whose bar ends (pivots / tails) are ~``length`` apart plus the configuration's offsets."""
    pose1, pose2, rev = _poses(cfg, 0.02)  # bar ends 20 mm closer than the bar length: draw gears compressed
    p1_local = np.array([-(SEMI - 0.5 * length), 0.0, -0.8])
    p2_local = np.array([SEMI - 0.5 * length, 0.0, -0.8])
    b = _two_cars(pose1, pose2)
    add(b, p1_local, _body_frame(p2_local, rev), rev)
    ev = evaluate(b.build())
    a1 = _reference(pose1, p1_local, False)
    a2 = _reference(pose2, p2_local, rev)
    return ev, a1, a2, pose1, pose2


@pytest.mark.parametrize("cfg", CONFIGS)
def test_centre_coupler_loads_equal_the_python_reference(cfg):
    def add(b, p1, p2, rev):
        b.add_centre_coupler("cc", "car1", p1, "car2", p2, coupler=CC, reversed_2=rev)

    ev, a1, a2, pose1, pose2 = _bar_case(cfg, CC.length, add)
    w = cev.centre_coupler(CC, a1[0], a2[0], a1[1], a2[1], a1[2], a2[2], a1[3], a2[3])
    assert ev.outputs["cc_force_N"] == pytest.approx(w.info["coupler_force_N"], rel=1e-9, abs=1e-6)
    assert ev.outputs["cc_force_N"] < 0.0  # compressed draw gears
    np.testing.assert_allclose([ev.outputs[f"cc_{k}"] for k in ("d_ax_m", "u_y1_m", "u_z1_m", "u_y2_m", "u_z2_m")],
                               w.info["deflections"], rtol=0.0, atol=1e-12)
    _check_loads(ev, [w], pose1[0], pose2[0])


@pytest.mark.parametrize("record", [DB, IC], ids=["drawbar", "interlock"])
@pytest.mark.parametrize("cfg", CONFIGS)
def test_drawbar_loads_equal_the_python_reference(cfg, record):
    def add(b, p1, p2, rev):
        b.add_drawbar("db", "car1", p1, "car2", p2, drawbar=record, reversed_2=rev)

    ev, a1, a2, pose1, pose2 = _bar_case(cfg, record.length, add)
    w = cev.drawbar(record, a1[0], a2[0], a1[1], a2[1], a1[2], a2[2], a1[3], a2[3])
    assert ev.outputs["db_force_N"] == pytest.approx(w.info["coupler_force_N"], rel=1e-9, abs=1e-6)
    np.testing.assert_allclose([ev.outputs[f"db_stop_{k}_N_m"] for k in ("yaw_1", "pitch_1", "yaw_2", "pitch_2")],
                               w.info["stop_moments_N_m"], rtol=1e-9, atol=1e-6)
    _check_loads(ev, [w], pose1[0], pose2[0])


def test_draft_gear_cycle_dissipates_the_area_of_its_hysteresis_loop():
    """A drawbar between a ground point and a heavy body driven out and back in through almost its full stroke.

    Quasi-static (stroke rate >> ev: the force is on f_l loading and f_u unloading), the gear's dissipated
    energy over the cycle is the loop area int f_l - int f_u (DraftGearCurve.loop_area), and it stores
    nothing at the end (back at zero stroke).
    """
    g = DB.draft_gears
    amplitude = 0.98 * g.travel
    # a body of 1e12 kg oscillating x = -A sin(w t): the gear force (< 3 MN) cannot change its motion
    period = 2.0
    omega = 2 * math.pi / period
    vmax = amplitude * omega
    assert vmax * 0.1 > g.switch_velocity  # past the switch ramp for all but the turning points
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("ram", HEAVY, (1e12, 1e12, 1e12), r0=(-DB.length, 0.0, 0.0), v0=(-vmax, 0.0, 0.0))
    # the ram oscillates only if something pulls it back: a linear spring to ground with the ram's frequency
    b.add_spring_damper("spring", "ground", (0.0, 0.0, 0.0), "ram", (0.0, 0.0, 0.0),
                        stiffness=(HEAVY * omega ** 2, 0.0, 0.0), free_offset=(-DB.length, 0.0, 0.0))
    b.add_drawbar("db", "ground", (0.0, 0.0, 0.0), "ram", (0.0, 0.0, 0.0), drawbar=DB)
    # steps landing on the 2 kHz samples (0.5 ms) as this check was set: the 1e12 kg ram carries 3e10 J, and a
    # balance within 1e-6 of the loop asks 3e-12 of it, more than rtol 1e-10 gives with accuracy-set steps
    res = run(b.build(), 0.5 * period, rtol=1e-10, atol=1e-12, output_rate_hz=2000.0, sampling="landing")
    ch = res.channels
    # draft half cycle: out from 0 to A and back to 0; the dissipated energy is the gear's loop area up to A
    d = ch["db_d_ax_m"].to_numpy()
    assert d.max() == pytest.approx(amplitude, rel=1e-3) and d.min() > -1e-6
    xs = np.linspace(0.0, amplitude, 2001)
    loop = np.trapezoid(g.loading(xs) - g.unloading(xs), xs)
    dissipated = ch["dissipated_energy_J"].iloc[-1]
    # the switch ramp near the turning points (|ds/dt| < ev over a fraction ev / vmax of the stroke) and the
    # start at full speed (loading from the first instant) leave the loop within 0.5 % (measured 0.08 %)
    assert dissipated == pytest.approx(loop, rel=0.005)
    assert res.summary["energy_balance_error_J"] < 1e-6 * loop
