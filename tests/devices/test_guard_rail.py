"""Guard rail as a track-mounted device: series Hertz-support law, C_H from the radii, placement, candidates, input.

Model: ``workbench.devices.guard_rail`` (GuardRail, guard_rail_features) on ``workbench.contact.obstacles``
(flange_back_candidate, series_hertz_split); parameters ``data/obstacles/overturning_guard_rail.toml`` (Sun 2018,
eqs. 1-2).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from workbench import devices
from workbench.contact import obstacles as ob
from workbench.contact.obstacles import narrow_phase
from workbench.contact.hertz import STEEL
from workbench.contact.profiles import lm_approximate, s1002
from workbench.params import ParameterError
from workbench.track import Alignment, Curve, Tangent, Transition

GP = devices.load_guard_rail_parameters("overturning_guard_rail")
GR = GP.guard_rail
HZ = GP.hertz()
C_H = HZ.C_H
K_GR = GR.support_stiffness
R0 = GP.wheelset.wheel_radius
B2B = GP.wheelset.back_to_back
GAUGE = 1.435
S_MID = 50.0

# right-hand guard rail on a straight track (the straight track makes the track frame the global one)
FEATS = devices.guard_rail_features(GAUGE, "right", 0.0, 100.0, GR.clearance, GR.height, K_GR, HZ, GR.friction,
                               back_to_back=B2B, flange_thickness=GP.flange_back.flange_thickness,
                               head_radius=GR.head_radius, head_width=GR.head_width)
OBS = ob.ObstacleSet(FEATS)
# the same head as a rounded box (yaw neglected there): the geometry tests run on both shapes
OBS_BOX = ob.ObstacleSet(devices.guard_rail_features(GAUGE, "right", 0.0, 100.0, GR.clearance, GR.height, K_GR, HZ,
                                                GR.friction, back_to_back=B2B, shape="box",
                                                flange_thickness=GP.flange_back.flange_thickness,
                                                head_radius=GR.head_radius, head_width=GR.head_width))
SHAPES = {"line": OBS, "box": OBS_BOX}
Y_TAPE = 0.5 * B2B + GP.flange_back.face_offset
_FL_L, _TR_L = ob.wheel_candidates(0, "left", Y_TAPE, R0)
_FL_R, _TR_R = ob.wheel_candidates(0, "right", -Y_TAPE, R0)
CANDS = ob.CandidateSet((GP.candidate(0, "left"), GP.candidate(0, "right"), _FL_L, _TR_L, _FL_R, _TR_R))
I_BACK_L, I_BACK_R, I_FLANGE_L, I_TREAD_L, I_FLANGE_R, I_TREAD_R = range(6)


def _at(index, shift=0.0, lift=0.0, vel=(0.0, 0.0, 0.0), obs=OBS, yaw=0.0):
    """Evaluate candidate ``index`` of a wheelset shifted by ``shift`` (+y), lifted by ``lift`` [m], yawed [rad]."""
    c = CANDS.candidates[index]
    pos = (S_MID - math.sin(yaw) * c.point[1], math.cos(yaw) * c.point[1] + shift, R0 + lift)
    axis = (-math.sin(yaw), math.cos(yaw), 0.0)
    return ob.evaluate_candidate(obs, CANDS, index, pos, vel, axis)


# ---------------------------------------------------------------------------------------------
# the series law against closed forms
# ---------------------------------------------------------------------------------------------

def test_series_split_reproduces_the_closed_form_inverse():
    # pick the Hertz share, build the total approach in closed form, and solve back: F to round-off
    for dh in (1e-8, 1e-6, 1e-5, 1e-4, 1e-3):
        F = C_H * dh ** 1.5
        d = dh + F / K_GR
        # Newton to round-off; 1e-12 leaves room for the rounding of d itself and the 1.5 power
        assert ob.series_hertz_split(d, C_H, K_GR) == pytest.approx(dh, rel=1e-12)
        assert ob.guard_rail_force(d, 0.0, C_H, K_GR, 0.0) == pytest.approx(F, rel=1e-12)


def test_series_split_solves_the_relation_over_many_decades():
    # from Hertz-dominated to spring-dominated: residual of d = d_H + C d_H^1.5 / K at round-off, 0 <= d_H <= d
    for C in (1e8, 5e10, 1e12):
        for K in (1e3, 2.5e8, 1e15):
            for d in np.geomspace(1e-15, 1.0, 31):
                dh = ob.series_hertz_split(d, C, K)
                assert 0.0 <= dh <= d
                assert abs(dh + C * dh ** 1.5 / K - d) <= 4e-15 * d    # a few ulps of d


def test_rigid_support_gives_pure_hertz():
    for d in (1e-7, 1e-5, 1e-3):   # no iteration at K = inf: only the power's round-off
        assert ob.guard_rail_force(d, 0.0, C_H, math.inf, 0.0) == pytest.approx(C_H * d ** 1.5, rel=1e-14)
        assert ob.guard_rail_energy(d, C_H, math.inf) == pytest.approx(0.4 * C_H * d ** 2.5, rel=1e-14)


def test_small_penetration_asymptote_is_hertz_with_its_first_correction():
    # d = x + a x^1.5 (a = C_H / K) => F / (C_H d^1.5) = 1 - 1.5 eps + 2.625 eps^2 + O(eps^3), eps = a sqrt(d)
    a = C_H / K_GR
    for eps in (1e-3, 3e-3):
        d = (eps / a) ** 2
        ratio = ob.guard_rail_force(d, 0.0, C_H, K_GR, 0.0) / (C_H * d ** 1.5)
        # the neglected O(eps^3) term is ~1.9 eps relative to the eps^2 one: 0.6 % at eps = 3e-3
        assert (ratio - 1.0 + 1.5 * eps) / eps ** 2 == pytest.approx(2.625, rel=0.01)


def test_large_penetration_asymptote_is_the_support_spring():
    # F / (K d) = 1 - eta + (2/3) eta^2 + O(eta^3), eta = (K / C_H)^(2/3) d^(-1/3)
    for eta in (1e-3, 3e-3):
        d = ((K_GR / C_H) ** (2.0 / 3.0) / eta) ** 3
        ratio = ob.guard_rail_force(d, 0.0, C_H, K_GR, 0.0) / (K_GR * d)
        # the neglected O(eta^3) term is ~0.5 eta relative: 0.15 % at eta = 3e-3
        assert (ratio - 1.0 + eta) / eta ** 2 == pytest.approx(2.0 / 3.0, rel=0.005)


def test_energy_is_the_integral_of_the_force():
    for d in (2e-5, 3e-4, 2e-3):
        work, _err = quad(lambda x: ob.guard_rail_force(x, 0.0, C_H, K_GR, 0.0), 0.0, d, epsabs=0.0, epsrel=1e-12)
        assert ob.guard_rail_energy(d, C_H, K_GR) == pytest.approx(work, rel=1e-9)   # quad asked for 1e-12


def test_never_tensile_and_zero_when_separated():
    assert ob.guard_rail_force(-1e-4, 0.0, C_H, K_GR, 0.0) == 0.0
    assert ob.guard_rail_force(0.0, 5.0, C_H, K_GR, 1e6) == 0.0
    # fast separation with damping: clipped at zero, not pulling
    assert ob.guard_rail_force(1e-5, -10.0, C_H, K_GR, 1e6) == 0.0
    assert ob.guard_rail_force(1e-5, 0.01, C_H, K_GR, 1e6) == pytest.approx(
        ob.guard_rail_force(1e-5, 0.0, C_H, K_GR, 0.0) + 1e4, rel=1e-12)


# ---------------------------------------------------------------------------------------------
# C_H from the radii, against a hand computation from Hertz's relations
# ---------------------------------------------------------------------------------------------

def _hertz_constant_by_hand(R_along, R_across_wheel, R_across_head, E_star):
    # Johnson (1985) sec. 4.2 for an ellipse a >= b, e^2 = 1 - b^2/a^2, gap A x^2 + B y^2 (x along a):
    # A = q (K - E) / e^2, B = q (E / (1 - e^2) - K) / e^2 with q = p0 b / (E* a^2); delta = q a^2 K,
    # F = (2/3) pi a b p0 = (2/3) pi q E* a^3  =>  C_H = F / delta^1.5 = (2/3) pi E* / (sqrt(q) K^1.5)
    A = 0.5 / R_along
    B = 0.5 * (1.0 / R_across_wheel + 1.0 / R_across_head)
    lo, hi = min(A, B), max(A, B)

    def ratio(m):
        K, E = ellipk(m), ellipe(m)
        return (E / (1.0 - m) - K) / (K - E) - hi / lo

    m = brentq(ratio, 1e-12, 1.0 - 1e-15, xtol=1e-16, rtol=1e-15)
    K, E = ellipk(m), ellipe(m)
    q = lo * m / (K - E)
    return 2.0 * math.pi / 3.0 * E_star / (math.sqrt(q) * K ** 1.5)


def test_hertz_constant_matches_a_hand_computation_for_the_stated_radii():
    # radii of the parameter set: wheel 460 mm + 9.519 mm edge height, S1002 arc H 20.5 mm, head R13
    assert HZ.wheel_rolling_radius == pytest.approx(0.46 + 0.009519259302, abs=1e-12)
    assert HZ.flange_back_radius == pytest.approx(0.0205, abs=1e-12)
    assert HZ.head_radius == pytest.approx(0.013, abs=1e-12)
    E_star = 1.0 / (2.0 * (1.0 - 0.3 ** 2) / 210e9)  # steel on steel, E = 210 GPa, nu = 0.3
    assert HZ.E_star == pytest.approx(E_star, rel=1e-12)
    hand = _hertz_constant_by_hand(0.469519259302, 0.0205, 0.013, E_star)
    # the workbench uses a spline of the exact coefficients (~1e-9 relative, tests/contact/test_hertz.py)
    assert HZ.C_H == pytest.approx(hand, rel=1e-7)
    # (the spline's 5e-9 and brentq's 1e-15 in e^2, amplified by dC_H/d(e^2) near e^2 = 0.996: well below 1e-7)
    # and a circular case (A = B = 2.5 1/m): a sphere on a plane, C_H = (4/3) E* sqrt(R), R = 1/(A + B)
    circ = devices.guard_rail_hertz_coefficient(0.2, 0.4, 0.4)
    R_eff = 0.2
    assert circ.C_H == pytest.approx(4.0 / 3.0 * E_star * math.sqrt(R_eff), rel=1e-9)   # kappa = 4/3 at a spline node


def test_flange_back_geometry_from_the_profiles():
    g = ob.flange_back_geometry(s1002())
    d = ob.FlangeBackGeometry()   # the defaults are the S1002 values
    assert g.face_offset == pytest.approx(0.070, abs=1e-12)
    assert g.edge_height == pytest.approx(d.edge_height, abs=1e-9)
    # arc H from a 3-point fit over 2 mm of the profile, whose points are 0.1 mm apart (chords): 10 um
    assert g.profile_radius == pytest.approx(0.0205, abs=1e-5)
    assert g.rounding == pytest.approx(d.rounding, abs=1e-8)       # bisection to 1e-9 m, default to 1e-9 m
    # EN 13715 S1002: 32.5 mm; linear interpolation between flank points 0.1 mm apart: 10 um
    assert g.flange_thickness == pytest.approx(0.0325, abs=1e-5)
    # the candidate's tube lies inside the profile: every profile point at least rho from its centre
    p = s1002()
    dist = np.hypot(p.y - (p.flange_back_y + g.rounding), p.z + g.edge_height)
    assert dist.min() >= g.rounding - 1e-8      # the bisection's acceptance margin is 1e-9 m
    # the parameter file holds these values (arc H as defined, 20.5 mm; the fit gives 20.5014 mm)
    fb = GP.flange_back
    for name in ("face_offset", "edge_height", "rounding", "profile_radius", "flange_thickness"):
        assert getattr(fb, name) == pytest.approx(getattr(g, name), abs=2e-6), name
    lm = ob.flange_back_geometry(lm_approximate())
    assert lm.profile_radius == pytest.approx(0.018, abs=1e-5)  # LM back rounding R18 (LMDimensions), as S1002


# ---------------------------------------------------------------------------------------------
# placement and candidates
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("shape", SHAPES)
def test_centred_wheelset_back_face_is_at_exactly_the_clearance(shape):
    # shifted toward the guard rail (+y for the right rail) by L_gb + d the back penetrates by d, the
    # force pushes the wheelset back (-y), and at L_gb - 1 um there is no contact
    L, obs = GR.clearance, SHAPES[shape]
    assert _at(I_BACK_R, L - 1e-6, obs=obs)["n_active"] == 0.0
    for d in (1e-6, 1e-4, 1e-3):
        r = _at(I_BACK_R, L + d, obs=obs)
        assert r["max_penetration_m"] == pytest.approx(d, abs=1e-12)   # round-off of 0.69 m coordinates
        pen = r["max_penetration_m"]
        assert r["force_y_N"] == pytest.approx(-ob.guard_rail_force(pen, 0.0, C_H, K_GR, 0.0), rel=1e-12)
        assert r["force_s_N"] == 0.0 and r["force_z_N"] == 0.0
        assert r["elastic_energy_J"] == pytest.approx(ob.guard_rail_energy(pen, C_H, K_GR), rel=1e-12)
        # the contact point is on the head's centre line, H_gt above the rail top
        assert r["feature_load"][0, 5] == pytest.approx(GR.height, abs=1e-12)


def test_head_face_is_placed_from_gauge_face_flange_thickness_and_clearance():
    f = FEATS[0]
    flangeway = f.y_min - (-0.5 * GAUGE)   # from the gauge face of the right rail to the head face
    t_f = GP.flange_back.flange_thickness
    clear_flange = 0.5 * (GAUGE - B2B) - t_f
    assert flangeway == pytest.approx(clear_flange + t_f + GR.clearance, abs=1e-12)
    assert flangeway == pytest.approx(0.0475, abs=1e-12)   # (1435 - 1360) / 2 + 10 mm
    assert (f.z_min + f.z_max) / 2 == pytest.approx(GR.height, abs=1e-12)
    assert f.law.kind == "guard_rail" and f.law.mu == 0.3 and f.law.support_stiffness == 250e6
    assert OBS.feature_frame()["support_stiffness_N_per_m"].iloc[0] == 250e6


@pytest.mark.parametrize("shape", SHAPES)
def test_lifted_wheel_keeps_the_flat_face_contact_until_the_edge_passes_the_head_line(shape):
    L, obs = GR.clearance, SHAPES[shape]
    edge_lift = GR.height + GP.flange_back.edge_height   # lower edge of the back face reaches the head line
    r = _at(I_BACK_R, L + 2e-4, lift=edge_lift - 1e-4, obs=obs)
    assert r["max_penetration_m"] == pytest.approx(2e-4, abs=1e-12)
    # beyond it the tube (flange-back rounding rho) on the head's nose r_h recedes: centre distance
    # hypot(dz, rho + r_h - d) against rho + r_h, and the normal tilts (the head lifts the wheel back)
    dz = 2e-3
    r2 = _at(I_BACK_R, L + 2e-4, lift=edge_lift + dz, obs=obs)
    rr = GP.flange_back.rounding + GR.head_radius
    assert r2["max_penetration_m"] == pytest.approx(rr - math.hypot(dz, rr - 2e-4), abs=1e-12)
    assert 0.0 < r2["max_penetration_m"] < 2e-4
    assert r2["force_z_N"] > 0.0 and r2["force_y_N"] < 0.0
    assert r2["force_z_N"] / -r2["force_y_N"] == pytest.approx(dz / (rr - 2e-4), rel=1e-9)


@pytest.mark.parametrize("shape", SHAPES)
def test_guard_rail_touches_only_the_flange_back_in_normal_running(shape):
    L, obs = GR.clearance, SHAPES[shape]
    for shift in (-L, 0.0, 0.5 * L, L - 1e-6):
        for i in range(len(CANDS)):
            assert _at(i, shift, obs=obs)["n_active"] == 0.0, (CANDS.names[i], shift)
    # in contact (2 mm in) still only the back: the flange-tip torus stands 3 mm inside the back face
    wg = ob.WheelGeometry()
    tip_inside = GP.flange_back.face_offset - wg.flange_tip_offset - wg.flange_tip_radius
    assert tip_inside == pytest.approx(0.003, abs=1e-12)   # 70 - 55 - 12 mm, round-off only
    for i in range(len(CANDS)):
        assert (_at(i, L + 0.002, obs=obs)["n_active"] > 0.0) == (i == I_BACK_R), CANDS.names[i]
    assert _at(I_FLANGE_R, L + tip_inside + 1e-4, obs=obs)["n_active"] == 1.0


def test_line_head_sees_the_yaw_of_the_wheel():
    # a yawed wheel's flat back face meets the head line at the end of the chord cut at the head height:
    # against a brute-force minimization over the circle (independent of the compiled Newton search)
    L, d = GR.clearance, 2e-4
    cand = CANDS.candidates[I_BACK_R]
    R, rho, r_h = cand.radius, cand.rounding, GR.head_radius
    y_line, z_line = FEATS[0].y, FEATS[0].z
    chord = math.sqrt(R ** 2 - (R0 - GR.height) ** 2)      # half-chord of the core circle at the head height
    th = np.linspace(-math.pi, math.pi, 2_000_001)
    for yaw in (-0.008, 0.003, 0.006):
        r = _at(I_BACK_R, L + d, yaw=yaw)
        c = np.array([S_MID - math.sin(yaw) * cand.point[1], math.cos(yaw) * cand.point[1] + L + d, R0])
        e1, e2 = np.array([math.cos(yaw), math.sin(yaw), 0.0]), np.array([0.0, 0.0, 1.0])
        p = c[:, None] + R * (np.cos(th) * e1[:, None] + np.sin(th) * e2[:, None])
        dist = np.hypot(p[1] - y_line, p[2] - z_line)
        # the two local minima (chord ends), blended by the smooth maximum of narrow_phase (LINE_BLEND)
        loc = np.flatnonzero((dist[1:-1] <= dist[:-2]) & (dist[1:-1] <= dist[2:])) + 1
        k1, k2 = sorted(loc, key=lambda i: dist[i])[:2]
        p1, p2 = rho + r_h - dist[k1], rho + r_h - dist[k2]
        eps, half = narrow_phase.LINE_BLEND, 0.5 * (p1 - p2)
        root = math.hypot(half, eps)
        w1 = 0.5 + 0.5 * half / root
        # sampling step 3e-6 rad: each minimum is found to ~R dth^2 = 4e-12 m
        assert r["max_penetration_m"] == pytest.approx(0.5 * (p1 + p2) + root - eps, abs=1e-10)
        assert p1 - r["max_penetration_m"] == pytest.approx(eps, rel=0.05)    # one end dominates: max - eps
        # contact s, ahead of / behind the axle (the sampled point is within R dth = 1.5 um)
        assert r["feature_load"][0, 3] == pytest.approx(w1 * p[0, k1] + (1.0 - w1) * p[0, k2], abs=1e-5)
        # just beyond the chord end: further out the face is laterally closer by s * yaw, the tube bends away
        assert chord <= abs(r["feature_load"][0, 3] - c[0]) <= 1.05 * chord
        # first order in yaw the chord end is chord * |yaw| closer; the contact moving past the chord end onto
        # the edge adds 2.5 % at 8 mrad
        assert r["max_penetration_m"] + eps - d == pytest.approx(chord * abs(yaw), rel=0.04)
        # the box neglects the yaw (documented): it sees the face at the wheel centre, which the yaw about
        # the wheelset centre moves by |y_c| (1 - cos yaw) toward the head
        box = _at(I_BACK_R, L + d, yaw=yaw, obs=OBS_BOX)["max_penetration_m"]
        assert box == pytest.approx(d + abs(cand.point[1]) * (1.0 - math.cos(yaw)), rel=1e-9)


def test_line_contact_is_continuous_and_conservative_through_zero_yaw():
    # yaw about the candidate's own centre: the contact runs from one chord end to the other within the
    # blend band, the penetration and the moment are continuous, and M_z = -F dpen/dyaw (a potential force)
    L, d = GR.clearance, 2e-4
    cand = CANDS.candidates[I_BACK_R]
    pos = (S_MID, cand.point[1] + L + d, R0)

    def ev(yaw):
        return ob.evaluate_candidate(OBS, CANDS, I_BACK_R, pos, axis=(-math.sin(yaw), math.cos(yaw), 0.0))

    s_c = [ev(y)["feature_load"][0, 3] - S_MID for y in (-1e-3, -1e-5, 0.0, 1e-5, 1e-3)]
    assert s_c[0] < -0.14 and s_c[-1] > 0.14 and abs(s_c[2]) < 1e-9    # ends, and the middle at zero yaw
    assert s_c[0] < s_c[1] < s_c[2] < s_c[3] < s_c[4]
    h = 1e-8
    for yaw in (-2e-4, -3e-5, 0.0, 4e-5, 1e-3):
        r = ev(yaw)
        dpen = (ev(yaw + h)["max_penetration_m"] - ev(yaw - h)["max_penetration_m"]) / (2.0 * h)
        F = r["normal_force_sum_N"]
        # first-order exact: the two ends' normals differ by O(yaw); finite-difference error ~1e-7 relative
        assert r["moment_z_N_m"] == pytest.approx(-F * dpen, rel=1e-4, abs=1e-6 * F)


def test_friction_opposes_the_slip_and_is_bounded():
    L, d = GR.clearance, 3e-4
    Fn = ob.guard_rail_force(d, 0.0, C_H, K_GR, 0.0)
    for vel in ((0.0, 0.0, 0.5), (0.0, 0.0, -0.5), (2.0, 0.0, 0.0), (-1.0, 0.0, 1.0), (0.001, 0.0, 0.0)):
        r = _at(I_BACK_R, L + d, vel=vel)
        ft = np.array([r["force_s_N"], r["force_z_N"]])
        v = np.array([vel[0], vel[2]])
        assert np.dot(ft, v) < 0.0                                 # opposes the slip
        assert abs(ft[0] * v[1] - ft[1] * v[0]) <= 1e-9 * Fn       # along it (round-off of the components)
        assert np.linalg.norm(ft) <= GR.friction * Fn * (1.0 + 1e-12)   # mu F_n v / sqrt(v^2 + v_f^2) < mu F_n
        assert r["force_y_N"] == pytest.approx(-Fn, rel=1e-12)     # normal unchanged (no damping)
    fast = _at(I_BACK_R, L + d, vel=(0.0, 0.0, 2.0))
    # saturated: mu F_n / sqrt(1 + (v_f / v)^2) is 1.25e-5 below mu F_n at v = 2 m/s, v_f = 0.01 m/s
    assert abs(fast["force_z_N"]) == pytest.approx(GR.friction * Fn, rel=1e-4)


def test_low_side_follows_the_cant_of_the_alignment():
    # a left curve with cant > 0 raises the right rail: the low rail is the left one
    al = Alignment((Tangent(50.0), Transition.between_radii(80.0, math.inf, 200.0, 0.0, 0.14),
                    Curve(100.0, 200.0, 0.14)))
    (f,) = GP.features(al, "low", 50.0, 230.0)
    assert f.index == 0 and f.y_max == pytest.approx(0.5 * B2B - GR.clearance, abs=1e-12)
    (g,) = GP.features(al, "right", 50.0, 230.0, clearance=0.02)
    assert g.index == 1 and g.y_min == pytest.approx(-0.5 * B2B + 0.02, abs=1e-12)


# ---------------------------------------------------------------------------------------------
# parameters and bad input
# ---------------------------------------------------------------------------------------------

def test_parameter_file_values_and_sources():
    assert (GR.clearance, GR.height, GR.support_stiffness, GR.friction) == pytest.approx((0.010, 0.015, 250e6, 0.3))
    keys = dict(GP.sources)
    assert len(keys) == 15 and all(v.strip() for v in keys.values())
    assert "assumed" in GP.source("guard_rail.head_radius").text
    assert GP.source("guard_rail.support_stiffness").text.startswith("overturning paper")
    assert "overturning_guard_rail" not in ob.available_obstacle_parameters()   # not a full obstacle set


def test_bad_input_names_the_parameter():
    def name_of(fn):
        with pytest.raises(ParameterError) as exc:
            fn()
        return exc.value.name

    def feats(**kw):
        args = dict(track=GAUGE, side="right", s_start=0.0, s_end=100.0, clearance_m=0.01, height_m=0.015,
                    support_stiffness=K_GR, hertz_coefficient=C_H)
        args.update(kw)
        return devices.guard_rail_features(**args)

    assert name_of(lambda: feats(clearance_m=-0.001)) == "clearance"
    assert name_of(lambda: feats(height_m=0.08)) == "height"
    assert name_of(lambda: feats(height_m=-0.005)) == "height"
    assert name_of(lambda: feats(side="middle")) == "side"
    assert name_of(lambda: feats(side="low")) == "side"                   # a gauge has no cant
    assert name_of(lambda: feats(track=Alignment((Tangent(200.0),)), side="low")) == "side"
    assert name_of(lambda: feats(support_stiffness=0.0)) == "support_stiffness"
    assert name_of(lambda: feats(flange_thickness=0.04)) == "flange_thickness"
    assert name_of(lambda: feats(s_end=-1.0)) == "s_end"
    assert name_of(lambda: ob.ContactLaw("guard_rail", K=C_H, n=1.0)) == "n"
    assert name_of(lambda: ob.ContactLaw("linear", K=1e8, support_stiffness=1e8)) == "support_stiffness"
    assert name_of(lambda: devices.guard_rail_hertz_coefficient(0.47, -0.02, 0.013)) == "flange_back_radius"
    assert name_of(lambda: ob.flange_back_candidate(0, "up", 0.75, 0.46)) == "side"
    assert name_of(lambda: ob.flange_back_geometry(GP)) == "profile"


def test_parameter_file_errors(tmp_path):
    bad = tmp_path / "gr.toml"
    text = ob.parameter_file("overturning_guard_rail").read_text()
    bad.write_text(text.replace('clearance = { value = 10, unit = "mm", source', 'clearance = { value = 10, '
                                'unit = "mm", sauce'))
    with pytest.raises(ob.ObstacleParameterFileError):
        devices.load_guard_rail_parameters(bad)
    bad.write_text(text.replace('value = 10, unit = "mm"', 'value = -10, unit = "mm"', 1))
    with pytest.raises(ParameterError):
        devices.load_guard_rail_parameters(bad)


def test_dissipated_power_is_damping_and_friction_only():
    # elastic + dissipated = work taken from the body: damping c ddelta^2 and friction mu F_n |v_t| (saturated)
    c = 2e5
    (f,) = devices.guard_rail_features(GAUGE, "right", 0.0, 100.0, GR.clearance, GR.height, K_GR, C_H, GR.friction,
                                  damping=c)
    obs = ob.ObstacleSet((f,))
    cand = CANDS.candidates[I_BACK_R]
    d, v_in = 4e-4, 0.05
    r = ob.evaluate_candidate(obs, CANDS, I_BACK_R, (S_MID, cand.point[1] + GR.clearance + d, R0), (0.0, v_in, 0.0))
    pen = r["max_penetration_m"]
    assert -r["force_y_N"] == pytest.approx(ob.guard_rail_force(pen, 0.0, C_H, K_GR, 0.0) + c * v_in, rel=1e-12)
    assert r["dissipated_power_W"] == pytest.approx(c * v_in ** 2, rel=1e-12)
    r = _at(I_BACK_R, GR.clearance + d, vel=(0.0, 0.0, 3.0))    # sliding up the head, no approach rate
    Fn = -r["force_y_N"]
    assert r["dissipated_power_W"] == pytest.approx(-r["force_z_N"] * 3.0, rel=1e-12)
    assert r["dissipated_power_W"] == pytest.approx(GR.friction * Fn * 3.0, rel=1e-4)


def test_push_demo_follows_the_closed_form_law_on_the_flat_face():
    df = devices.guard_rail_push(shifts_m=[0.0, GR.clearance - 1e-5, GR.clearance + 1e-4, GR.clearance + 5e-4])
    assert (df["force_y_N"].iloc[:2] == 0.0).all()
    on = df.iloc[2:]
    # the penetration carries the round-off of 0.69 m coordinates (~1e-16 m of 1e-4 m)
    assert np.allclose(on["force_y_N"], on["series_law_N"], rtol=1e-9, atol=0.0)
    assert np.allclose(on["hertz_part_m"] + on["support_part_m"], on["penetration_m"], rtol=0.0, atol=1e-15)
    assert (on["contacts"] == "right_flange_back").all()
    assert np.allclose(on["contact_height_m"], GR.height, atol=1e-12)
    # the mirror image on the left rail gives the same magnitudes
    left = devices.guard_rail_push(shifts_m=[GR.clearance + 5e-4], side="left")
    assert left["force_y_N"].iloc[0] == pytest.approx(on["force_y_N"].iloc[-1], rel=1e-12)
    # a guarded wheel lifted beyond flange height plus H_gt is not held any more
    high = devices.guard_rail_push(shifts_m=[GR.clearance + 5e-4], roll_rad=0.04)
    assert high["guarded_wheel_lift_m"].iloc[0] > 0.028 + GR.height + GR.head_radius
    assert high["force_y_N"].iloc[0] == 0.0
