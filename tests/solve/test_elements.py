"""Force elements: Newton's third law, characteristics, closed-form responses (layers 2-3)."""

import math

import numpy as np
import pytest

from workbench import kernels
from workbench.solve import SystemBuilder, evaluate, quaternion_from_euler, run, two_stage_characteristic
from workbench.solve.curves import evaluate as curve_reference
from workbench.track import Alignment, Curve, Tangent, Transition

from ._helpers import column, random_quaternion, state_with

RNG = np.random.default_rng(20261213)
P_I = (0.3, -0.4, 0.5)
P_J = (-0.2, 0.6, -0.3)


def _rotation(yaw, pitch, roll):
    return kernels.get("quaternion_matrix")(*quaternion_from_euler(yaw, pitch, roll))


def _two_bodies(gravity=(0.0, 0.0, 0.0)):
    b = SystemBuilder(gravity=gravity)
    b.add_body("a", 500.0, (40.0, 60.0, 80.0), r0=(0.0, 0.0, 0.0))
    b.add_body("b", 300.0, (30.0, 20.0, 40.0), r0=(0.5, 0.2, 1.0))
    return b


def _add_each_type(b, frame):
    curve = b.add_curve([-0.5, 0.0, 0.2, 1.0], [-3e4, 0.0, 1e4, 9e4])
    damper = b.add_curve([-1.0, 0.0, 1.0], [-2e3, 0.0, 2e3])
    axes = _rotation(0.3, -0.7, 1.2)
    b.add_spring_damper("sd", "a", P_I, "b", P_J, stiffness=(1e4, 2e4, 3e4), damping=(100.0, 200.0, 300.0),
                        stiffness_curves=(curve, None, curve), damping_curves=(None, damper, None), frame=frame,
                        axes=axes)
    b.add_bumpstop("bs", "a", P_I, "b", P_J, clearance=(0.01, 0.02), stiffness=1e5, curve=curve, damping=500.0,
                   axis="y", frame=frame, axes=axes)
    b.add_series_spring_damper("ss_line", "a", P_I, "b", P_J, stiffness=5e4, damping=2e3, stroke=(0.05, 0.05),
                               stop_stiffness=1e6)
    b.add_series_spring_damper("ss_axis", "a", P_I, "b", P_J, stiffness=5e4, damping=2e3, along="x", frame=frame,
                               axes=axes)
    b.add_anti_roll_bar("arb", "a", "b", stiffness=2e4, damping=50.0, axis=(0.2, 1.0, 0.1))
    b.add_traction_rod("rod", "a", P_I, "b", P_J, stiffness=1e5, damping=300.0, stiffness_curve=curve)
    b.add_friction("fr", "a", "b", P_J, mu=0.3, slip_velocity=1e-2, normal_from=("sd", "force_z_N"),
                   normal_gain=-1.0, normal_force=5e4, frame=frame, axes=axes)


def _random_state(system):
    y = np.array(system.initial_state)
    for body in system.body_names:
        y = state_with(system, body, base=y, r=RNG.uniform(-1.0, 1.0, 3), q=random_quaternion(RNG),
                       v=RNG.normal(scale=2.0, size=3), omega=RNG.normal(scale=3.0, size=3))
    n_body = 13 * system.n_bodies
    y[n_body:-2] = RNG.normal(scale=0.05, size=y.size - n_body - 2)  # internal damper extensions
    return y


# ------------------------------------------------------------------------------------------- third law
@pytest.mark.parametrize("frame", ["i", "j"])
def test_forces_and_moments_on_the_two_bodies_balance_for_large_random_motions(frame):
    b = _two_bodies()
    _add_each_type(b, frame)
    system = b.build()
    for _ in range(30):
        y = _random_state(system)
        ev = evaluate(system, y)
        F, M = ev.body_forces_N, ev.body_moments_N_m
        r = np.array([y[0:3], y[13:16]])
        total_f = F[0] + F[1]
        total_m = M[0] + M[1] + np.cross(r[0], F[0]) + np.cross(r[1], F[1])
        scale = np.abs(F[:2]).max() * (1.0 + np.abs(r).max())
        assert scale > 1e3, "the random state must load the elements"
        # exact cancellation in exact arithmetic: what is left is round-off of sums of ~10 terms
        np.testing.assert_allclose(total_f, 0.0, atol=1e-12 * scale)
        np.testing.assert_allclose(total_m, 0.0, atol=1e-12 * scale)
        assert np.all(F[2] == 0.0) and np.all(M[2] == 0.0), "no element touches the ground"


@pytest.mark.parametrize("name", ["sd", "bs", "ss_line", "ss_axis", "arb", "rod", "fr"])
def test_each_element_type_alone_balances(name):
    # the combined test could hide a pair of errors that cancel: one type at a time, the others switched
    # off through their tables' active flags (the way events do it); friction keeps its normal-force source
    b = _two_bodies()
    _add_each_type(b, "i")
    system = b.build()
    arrays = system.mutable_copy()
    for el, info in system.elements.items():
        if el != name and not (name == "fr" and el == "sd"):
            getattr(arrays, f"{_key(info.type)}_f")[info.row, 0] = 0.0
    loaded = 0
    for _ in range(20):
        y = _random_state(system)
        F, M = _forces(system, arrays, y)
        if name == "fr":
            F, M = F - _forces(system, _only(system, "sd"), y)[0], M - _forces(system, _only(system, "sd"), y)[1]
        r = np.array([y[0:3], y[13:16]])
        scale = max(np.abs(F[:2]).max() * (1.0 + np.abs(r).max()), np.abs(M[:2]).max())  # arb: moments only
        loaded += scale > 1.0
        np.testing.assert_allclose(F[0] + F[1], 0.0, atol=1e-12 * max(scale, 1.0))
        np.testing.assert_allclose(M[0] + M[1] + np.cross(r[0], F[0]) + np.cross(r[1], F[1]), 0.0,
                                   atol=1e-12 * max(scale, 1.0))
    assert loaded >= 5, f"{name}: the random states must load the element"


def _only(system, name):
    arrays = system.mutable_copy()
    for el, info in system.elements.items():
        if el != name:
            getattr(arrays, f"{_key(info.type)}_f")[info.row, 0] = 0.0
    return arrays


def _key(type_name):
    from workbench.solve.elements import ELEMENT_TYPES

    return next(t.key for t in ELEMENT_TYPES if t.name == type_name)


def _forces(system, arrays, y):
    from workbench.solve.evaluation import make_work
    from workbench.solve.layout import K_F, K_M
    from workbench.solve.rhs import rhs

    W = make_work(arrays, len(system.output_names))
    rhs(0.0, np.array(y), np.zeros_like(y), arrays, W)
    return W.kin[:, K_F:K_F + 3].copy(), W.kin[:, K_M:K_M + 3].copy()


# ------------------------------------------------------------------------------------------- bumpstop
def _stop_system(**kw):
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("b", 100.0, (1.0, 1.0, 1.0))
    b.add_bumpstop("stop", "ground", (0, 0, 0), "b", (0, 0, 0), axis="z", **kw)
    return b.build()


def test_bumpstop_has_no_force_inside_the_clearance_and_its_stiffness_beyond():
    system = _stop_system(clearance=(0.02, 0.01), stiffness=1e6)
    for dz, want in ((0.0, 0.0), (0.0099, 0.0), (-0.0199, 0.0), (0.015, 1e6 * 0.005), (-0.03, -1e6 * 0.01)):
        ev = evaluate(system, state_with(system, "b", r=(0.3, -0.2, dz)))
        # linear law: exact up to the rounding of the clearance subtraction
        assert ev.outputs["stop_force_N"] == pytest.approx(want, abs=1e-6)
        assert ev.body_forces_N[0, 2] == pytest.approx(-want, abs=1e-6)  # pushes body j back
        assert ev.outputs["stop_deflection_m"] == pytest.approx(dz, abs=1e-15)
    assert ev.elastic_energy_J == pytest.approx(0.5 * 1e6 * 0.01**2, rel=1e-9)


def test_bumpstop_curve_adds_to_the_linear_stiffness_and_damping_never_pulls():
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("b", 100.0, (1.0, 1.0, 1.0))
    stop = b.add_curve([0.0, 0.01, 0.02], [0.0, 1e4, 5e4])  # semi-flexible: stiffening with penetration
    b.add_bumpstop("stop", "ground", (0, 0, 0), "b", (0, 0, 0), clearance=0.01, stiffness=1e5, curve=stop,
                   damping=1e4, axis="z")
    system = b.build()
    ev = evaluate(system, state_with(system, "b", r=(0, 0, 0.025)))
    # p = 0.015: 1e5 p + curve(0.015) = 1500 + 3e4
    assert ev.outputs["stop_force_N"] == pytest.approx(1500.0 + 3e4, rel=1e-12)
    # moving out fast: the damping term (1e4 * -10) would pull; the stop force is clipped at zero
    ev = evaluate(system, state_with(system, "b", r=(0, 0, 0.025), v=(0, 0, -10.0)))
    assert ev.outputs["stop_force_N"] == 0.0
    ev = evaluate(system, state_with(system, "b", r=(0, 0, 0.025), v=(0, 0, -1.0)))
    assert ev.outputs["stop_force_N"] == pytest.approx(1500.0 + 3e4 - 1e4, rel=1e-12)


def test_one_sided_bumpstop_with_infinite_clearance_never_acts_on_that_side():
    system = _stop_system(clearance=(math.inf, 0.0), stiffness=1e6)
    assert evaluate(system, state_with(system, "b", r=(0, 0, -5.0))).outputs["stop_force_N"] == 0.0
    assert evaluate(system, state_with(system, "b", r=(0, 0, 0.001))).outputs["stop_force_N"] == pytest.approx(1e3)


# --------------------------------------------------------------------------- series spring-damper
def _maxwell(v0=0.0, u0=0.0, **kw):
    """Ground -- series k, c -- a very heavy body (its motion is prescribed by its inertia)."""
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("heavy", 1e12, (1e12, 1e12, 1e12), r0=(1.0 + u0, 0.0, 0.0), v0=(v0, 0.0, 0.0))
    b.add_series_spring_damper("maxwell", "ground", (0, 0, 0), "heavy", (0, 0, 0), free_length=1.0, **kw)
    return b.build()


def test_series_spring_damper_relaxes_exponentially_after_a_step():
    k, c, u0 = 2e5, 1e4, 0.01  # time constant c / k = 50 ms
    res = run(_maxwell(u0=u0, stiffness=k, damping=c), 0.3, rtol=1e-10, atol=1e-14)
    t = column(res.channels, "time_s")
    want = k * u0 * np.exp(-k * t / c)
    # the body moves by F t / 1e12 ~ 1e-12 m: the extension is held at u0 to 1e-10 relative
    np.testing.assert_allclose(column(res.channels, "maxwell_force_N"), want, rtol=1e-7, atol=1e-9 * k * u0)
    np.testing.assert_allclose(column(res.channels, "maxwell_damper_extension_m"), u0 * (1 - np.exp(-k * t / c)),
                               atol=1e-11)


def test_series_spring_damper_under_constant_rate_tends_to_the_damper_force():
    k, c, v0 = 2e5, 1e4, 0.1
    res = run(_maxwell(v0=v0, stiffness=k, damping=c), 0.3, rtol=1e-10, atol=1e-14)
    t = column(res.channels, "time_s")
    np.testing.assert_allclose(column(res.channels, "maxwell_force_N"), c * v0 * (1.0 - np.exp(-k * t / c)),
                               rtol=1e-7, atol=1e-9 * c * v0)


def test_series_damper_curve_is_inverted_exactly():
    # piecewise-linear damper law: the damper rate is the inverse curve of the spring force
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("heavy", 1e12, (1e12, 1e12, 1e12), r0=(1.01, 0, 0))
    law = b.add_curve([-1.0, -0.05, 0.0, 0.05, 1.0], [-8e3, -5e3, 0.0, 5e3, 8e3])  # blow-off knee at 5 cm/s
    b.add_series_spring_damper("yd", "ground", (0, 0, 0), "heavy", (0, 0, 0), stiffness=6e5, damping_curve=law,
                               free_length=1.0)
    system = b.build()
    y = np.array(system.initial_state)
    for xd in (0.0, 0.009, 0.0099):
        y[13] = xd
        ev = evaluate(system, y)
        fs = 6e5 * (0.01 - xd)
        want = float(np.interp(fs, [-8e3, -5e3, 0.0, 5e3, 8e3], [-1.0, -0.05, 0.0, 0.05, 1.0]))
        assert ev.derivative[13] == pytest.approx(want, rel=1e-12)


def test_yaw_damper_end_stops_act_beyond_the_stroke():
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("carbody", 1e4, (1e3, 1e3, 1e3), r0=(2.0, 0.0, 0.0))
    b.add_yaw_damper("yd", "ground", (0, 0, 0), "carbody", (0, 0, 0), series_stiffness=6e6, damping=2.5e5,
                     stroke=(0.05, 0.04), stop_stiffness=2e7)
    system = b.build()
    for u, stop in ((0.03, 0.0), (0.045, 2e7 * 0.005), (-0.07, -2e7 * 0.02)):
        ev = evaluate(system, state_with(system, "carbody", r=(2.0 + u, 0.0, 0.0)))
        assert ev.outputs["yd_extension_m"] == pytest.approx(u, abs=1e-12)
        assert ev.outputs["yd_force_N"] - ev.outputs["yd_series_force_N"] == pytest.approx(stop, abs=1e-5)
        assert ev.outputs["yd_series_force_N"] == pytest.approx(6e6 * u, abs=1e-5)


# ------------------------------------------------------------------------------------------- anti-roll bar
@pytest.mark.parametrize("roll", [0.3, 1.5, 2.8, -2.5])
def test_anti_roll_bar_moment_is_exact_for_large_relative_roll(roll):
    k = 3e6
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    qi = quaternion_from_euler(0.7, 0.2, -0.4)  # body i in an arbitrary orientation
    b.add_body("bogie", 2e3, (1e3, 1e3, 1e3), q0=qi)
    b.add_body("carbody", 3e4, (5e4, 1e6, 1e6), r0=(0, 0, 2.0), q0=qi)
    b.add_anti_roll_bar("arb", "bogie", "carbody", stiffness=k)
    system = b.build()
    Ri = kernels.get("quaternion_matrix")(*qi)
    qj = np.array(_product(qi, (math.cos(roll / 2), math.sin(roll / 2), 0.0, 0.0)))  # roll about body-i x
    ev = evaluate(system, state_with(system, "carbody", q=qj))
    assert ev.outputs["arb_twist_rad"] == pytest.approx(roll, abs=1e-12)
    assert ev.outputs["arb_moment_N_m"] == pytest.approx(k * roll, rel=1e-12)
    axis = Ri[:, 0]
    np.testing.assert_allclose(ev.body_moments_N_m[1], -k * roll * axis, atol=1e-9 * k)
    np.testing.assert_allclose(ev.body_moments_N_m[0], k * roll * axis, atol=1e-9 * k)
    assert ev.elastic_energy_J == pytest.approx(0.5 * k * roll**2, rel=1e-12)


def _product(p, r):
    from derivations.rigid_body import quaternion_product

    return quaternion_product(tuple(p), tuple(r))


def test_anti_roll_bar_torsional_oscillation_is_harmonic_at_two_radians():
    # a body rolling on a torsion bar to the ground: phi(t) = 2 cos(sqrt(k / I) t), exact at any amplitude
    k, inertia, amp = 400.0, 4.0, 2.0
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("body", 10.0, (inertia, 9.0, 11.0), q0=quaternion_from_euler(0.0, 0.0, amp))
    b.add_anti_roll_bar("bar", "ground", "body", stiffness=k, twist0=0.0)
    res = run(b.build(), 2.0, rtol=1e-11, atol=1e-13)
    t = column(res.channels, "time_s")
    # rtol 1e-11 over 3 periods; the roll channel (Euler) equals the twist for a pure roll
    np.testing.assert_allclose(column(res.channels, "bar_twist_rad"), amp * np.cos(np.sqrt(k / inertia) * t),
                               atol=1e-8)
    np.testing.assert_allclose(column(res.channels, "body_roll_rad"), column(res.channels, "bar_twist_rad"),
                               atol=1e-12)


# ------------------------------------------------------------------------------------------- traction rod
def test_traction_rod_force_is_along_the_current_line_for_large_motion():
    k, c = 2e6, 1e4
    b = _two_bodies()
    b.add_traction_rod("rod", "a", P_I, "b", P_J, stiffness=k, damping=c, free_length=1.2)
    system = b.build()
    qm = kernels.get("quaternion_matrix")
    for _ in range(20):
        y = _random_state(system)
        ev = evaluate(system, y)
        Ra, Rb = qm(*y[3:7]), qm(*y[16:20])
        pa, pb = y[0:3] + Ra @ P_I, y[13:16] + Rb @ P_J
        va = y[7:10] + np.cross(Ra @ y[10:13], Ra @ P_I)
        vb = y[20:23] + np.cross(Rb @ y[23:26], Rb @ P_J)
        d = pb - pa
        L = np.linalg.norm(d)
        n = d / L
        f = k * (L - 1.2) + c * n @ (vb - va)
        assert ev.outputs["rod_force_N"] == pytest.approx(f, rel=1e-10)
        np.testing.assert_allclose(ev.body_forces_N[1], -f * n, rtol=1e-10, atol=1e-9 * abs(f))
        # the moment on body b is that of the force at its attachment point
        np.testing.assert_allclose(ev.body_moments_N_m[1], np.cross(pb - y[13:16], -f * n), rtol=1e-9,
                                   atol=1e-9 * abs(f))


# ------------------------------------------------------------------------------------------- spring groups
def test_two_stage_spring_follows_its_piecewise_characteristic_and_energy():
    k1, k2, us = 1e6, 3e6, 0.04
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("bolster", 500.0, (1.0, 1.0, 1.0), r0=(0, 0, 0.5))
    b.add_two_stage_spring("group", "ground", (0, 0, 0.5), "bolster", (0, 0, 0), k1=k1, k2=k2,
                           switch_deflection=us)
    system = b.build()
    for u in (0.02, -0.02, -0.04, -0.06, -1.5, 2.0):
        ev = evaluate(system, state_with(system, "bolster", r=(0, 0, 0.5 + u)))
        want = k1 * u if u >= -us else -k1 * us + k2 * (u + us)
        energy = 0.5 * k1 * u * u if u >= -us else 0.5 * k1 * us * us - k1 * us * (u + us) + 0.5 * k2 * (u + us) ** 2
        assert ev.outputs["group_force_z_N"] == pytest.approx(want, rel=1e-12)
        # the energy is the exact integral of the piecewise-linear law, extrapolation included
        assert ev.elastic_energy_J == pytest.approx(energy, rel=1e-12)
    x, y = two_stage_characteristic(k1, k2, us)
    assert np.all(np.diff(x) > 0)


@pytest.mark.parametrize("mode", ["linear", "clamp"])
def test_curve_energy_is_the_integral_of_the_curve_outside_and_inside_the_table(mode):
    xs, ys = np.array([0.1, 0.3, 0.4, 0.8]), np.array([1e3, 4e3, 3e3, 9e3])  # 0 lies BELOW the table
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("b", 1.0, (1.0, 1.0, 1.0))
    c = b.add_curve(xs, ys, extrapolation=mode)
    b.add_spring_damper("s", "ground", (0, 0, 0), "b", (0, 0, 0), stiffness_curves=(c, None, None),
                        free_offset=(0, 0, 0))
    system = b.build()
    mode_code = 0 if mode == "linear" else 1
    for u in (-0.3, 0.0, 0.05, 0.2, 0.35, 0.6, 1.2):
        ev = evaluate(system, state_with(system, "b", r=(u, 0, 0)))
        assert ev.outputs["s_force_x_N"] == pytest.approx(float(curve_reference(xs, ys, mode_code, u)), rel=1e-12)
        grid = np.linspace(0.0, u, 200001)
        quad = np.trapezoid(curve_reference(xs, ys, mode_code, grid), grid)
        # trapezoid on a fine grid of a piecewise-linear function: error only at the 3 kinks, ~h^2 * jump
        assert ev.elastic_energy_J == pytest.approx(quad, rel=1e-8, abs=1e-9)


# ------------------------------------------------------------------------------------------- friction
@pytest.mark.parametrize("alpha_deg, mu", [(20.0, 0.45), (20.0, 0.25), (30.0, 0.2)])
def test_block_on_an_inclined_plane_sticks_below_tan_alpha_and_slides_with_the_coulomb_acceleration(alpha_deg, mu):
    g = 9.80665
    alpha = math.radians(alpha_deg)
    m, v_f = 2.0, 1e-3
    # the plane is the ground rotated by alpha about y: its normal is element axis z
    axes = np.array([[math.cos(alpha), 0.0, math.sin(alpha)], [0.0, 1.0, 0.0],
                     [-math.sin(alpha), 0.0, math.cos(alpha)]])
    normal = axes[:, 2]
    b = SystemBuilder(gravity=(0.0, 0.0, -g))
    b.add_body("block", m, (0.1, 0.1, 0.1))
    # stiff, damped normal support; friction takes the support's normal force (force_z_N < 0 in compression)
    b.add_spring_damper("support", "ground", (0, 0, 0), "block", (0, 0, 0), stiffness=(0, 0, 1e6),
                        damping=(0, 0, 2e3), axes=axes, free_offset=(0, 0, m * g * math.cos(alpha) / 1e6))
    b.add_friction("friction", "ground", "block", (0, 0, 0), mu=mu, slip_velocity=v_f,
                   normal_from=("support", "force_z_N"), normal_gain=-1.0, axes=axes)
    res = run(b.build(), 1.0, rtol=1e-8, atol=1e-10, output_rate_hz=100.0)
    ch = res.channels
    v = np.stack([column(ch, f"block_v{c}_m_per_s") for c in "xyz"], axis=1)
    down = axes[:, 0]  # element axis x: down the slope, in the plane
    v_down = v @ down
    assert np.max(np.abs(v @ normal)) < 1e-6  # stays on the plane (the support is stiff and damped)
    if math.tan(alpha) < mu:
        # sticks: the regularized law creeps at v_f tan(alpha) / mu < v_f
        creep = v_f * math.tan(alpha) / mu
        assert v_down[-1] == pytest.approx(creep, rel=1e-3)
        assert np.max(np.abs(v_down)) < v_f
    else:
        a = g * (math.sin(alpha) - mu * math.cos(alpha))
        t = column(ch, "time_s")
        sliding = v_down > 2 * v_f
        fit = np.polyfit(t[sliding], v_down[sliding], 1)[0]
        # exact Coulomb above v_f; the start below v_f shifts the line, not its slope
        assert fit == pytest.approx(a, rel=1e-6)


def test_friction_force_follows_equation_6_of_the_freight_paper():
    # F_T = mu0 F_N |v_r| / v_f sign(v_r) below v_f, mu0 F_N above: on a line
    b = SystemBuilder(gravity=(0.0, 0.0, 0.0))
    b.add_body("wedge", 10.0, (1.0, 1.0, 1.0))
    b.add_friction("f", "ground", "wedge", (0, 0, 0), mu=0.4, slip_velocity=0.01, normal_force=1e4)
    system = b.build()
    for vr in (-0.5, -0.01, -0.004, 0.0, 0.002, 0.01, 0.3):
        ev = evaluate(system, state_with(system, "wedge", v=(vr, 0.0, 0.7)))  # normal velocity is ignored
        want = -0.4 * 1e4 * (np.clip(vr / 0.01, -1.0, 1.0))
        assert ev.outputs["f_force_x_N"] == pytest.approx(want, rel=1e-12, abs=1e-9)
        assert ev.outputs["f_force_y_N"] == 0.0


# ------------------------------------------------------------------------------------------- track frame
def test_track_following_ground_point_acts_in_the_track_frame_with_cant_on_a_curve():
    b_rail = 1.5
    cant = 0.15
    alignment = Alignment([Tangent(50.0), Transition.between_radii(40.0, radius_end=300.0, cant_end=cant),
                           Curve(200.0, 300.0, cant=cant)])
    s0, d_lat, d_up = 150.0, 0.2, 0.05  # on the circular curve
    st = alignment.state(s0)
    psi, phi = st[3], math.asin(cant / b_rail)
    # track frame: forward, left (dipping by phi: the right rail is raised), normal (tilted to the low side)
    left = np.array([-math.sin(psi) * math.cos(phi), math.cos(psi) * math.cos(phi), -math.sin(phi)])
    up = np.array([-math.sin(psi) * math.sin(phi), math.cos(psi) * math.sin(phi), math.cos(phi)])
    pos = st[:3] + d_lat * left + d_up * up
    b = SystemBuilder(alignment, gravity=(0.0, 0.0, 0.0))
    b.add_body("ws", 1500.0, (800.0, 100.0, 800.0), r0=pos)
    b.add_spring_damper("track", "ground", (0, 0, 0), "ws", (0, 0, 0), stiffness=(0.0, 2e7, 1e8),
                        ground="track", free_offset=(0, 0, 0))
    system = b.build()
    ev = evaluate(system)
    # the projection is in plan: the plan offset of the point is d_lat cos(phi) - d_up sin(phi)
    assert ev.outputs["track_deflection_y_m"] == pytest.approx(d_lat, abs=1e-9)
    assert ev.outputs["track_deflection_z_m"] == pytest.approx(d_up, abs=1e-9)
    assert abs(ev.outputs["track_deflection_x_m"]) < 1e-9
    np.testing.assert_allclose(ev.body_forces_N[0], -(2e7 * d_lat * left + 1e8 * d_up * up), rtol=1e-8)


def test_body_held_by_track_springs_follows_a_curve_and_the_energy_balance_closes():
    alignment = Alignment([Tangent(20.0), Transition.between_radii(30.0, radius_end=150.0, cant_end=0.1),
                           Curve(100.0, 150.0, cant=0.1)])
    v0, m, ky = 20.0, 1500.0, 2e7
    b = SystemBuilder(alignment)
    b.add_body("ws", m, (800.0, 100.0, 800.0), r0=(0.0, 0.0, 0.0), v0=(v0, 0.0, 0.0))
    b.add_spring_damper("track", "ground", (0, 0, 0), "ws", (0, 0, 0), stiffness=(0.0, ky, 5e7), ground="track",
                        free_offset=(0, 0, m * 9.80665 / 5e7))  # preloaded: carries the weight
    res = run(b.build(), 4.0, rtol=1e-9, atol=1e-11, output_rate_hz=200.0)
    ch = res.channels
    x, y = column(ch, "ws_x_m"), column(ch, "ws_y_m")
    s, d = alignment.project(x, y)
    assert s[-1] > 70.0  # well into the curve
    # lateral offset on the curve: m v^2 / R / k_y (cant compensates a bit) -> small; the body follows
    assert np.max(np.abs(d)) < 5 * m * v0**2 / 150.0 / ky
    balance = column(ch, "energy_balance_J")
    ke0 = 0.5 * m * v0**2
    # moving supports do (almost) no work; the balance with their work included closes to the tolerance
    assert np.max(np.abs(balance - balance[0])) < 1e-6 * ke0
