"""Post-derailment obstacles: primitives, laws, reactions, energy, sleeper bounces, stopping, handover, bad input."""

import math

import numpy as np
import pytest

from workbench.contact import obstacles as ob
from workbench.contact.impact import ImpactLaw, drop_test
from workbench.params import ParameterError
from workbench.track import Alignment, Curve, Grade, Tangent, Transition, load_track_parameters
from workbench.track.alignment import N_STATE

from . import _wheelset_oracle as demo

P = ob.load_obstacle_parameters("x2000_guidance")
TRACK = load_track_parameters(P.track)
SL = TRACK.sleeper
TOP = -SL.top_below_rail_top            # sleeper top in track coordinates [m]
STRUCT = TRACK.structure(0.0, 6.0)       # 10 sleepers at 0.65 m
OBS = ob.track_obstacles(STRUCT, TRACK.rails.gauge, P)
S_I = float(STRUCT.positions[4])         # a sleeper in the middle
RF = P.sleeper_body.edge_radius
FLANGE, TREAD = ob.wheel_candidates(0, "left", 0.75, 0.55, P.wheel)
POINT = ob.ContactCandidate(0, (0.0, 0.0, 0.0), name="point")
CANDS = ob.CandidateSet((POINT, FLANGE, TREAD))
RIGID = ob.ContactLaw("lankarani_nikravesh", K=1e9, n=1.5, e=1.0)  # elastic: force = K delta^1.5 exactly


def _eval(obstacles, index, pos, vel=(0.0, 0.0, 0.0), axis=None, omega=(0.0, 0.0, 0.0), cands=CANDS, **kw):
    return ob.evaluate_candidate(obstacles, cands, index, pos, vel, axis, omega, **kw)


def _single(feature, ballast=None):
    return ob.ObstacleSet((feature,), ballast, np.array([S_I]), SL.length, SL.width, TOP)


# ---------------------------------------------------------------------------------------------
# geometry of each primitive against hand values
# ---------------------------------------------------------------------------------------------

def test_point_below_the_sleeper_top_penetrates_by_its_depth():
    r = _eval(OBS, 0, (S_I, 0.3, TOP - 0.003))
    assert r["max_penetration_m"] == pytest.approx(0.003, abs=1e-12)  # round-off of 0.182 - 0.003
    assert r["force_z_N"] > 0.0 and r["force_s_N"] == 0.0 and r["force_y_N"] == 0.0
    assert OBS.features[int(r["deepest_feature"])].index == 4


def test_point_near_the_sleeper_end_leaves_through_the_lateral_face():
    # 2 mm inside the end face, 30 mm below the top: the nearest way out is sideways (rounded box: core
    # 10 mm in, the point 8 mm outside the core laterally, so the gap is 8 - 10 = -2 mm)
    r = _eval(OBS, 0, (S_I, 0.5 * SL.length - 0.002, TOP - 0.03))
    assert r["max_penetration_m"] == pytest.approx(0.002, abs=1e-12)  # round-off
    assert r["force_y_N"] > 0.0 and r["force_z_N"] == 0.0


def test_wheel_torus_over_a_sleeper_edge_matches_the_disc_to_corner_distance():
    # flange-tip torus (core radius R, tube rho) beyond the far edge of the sleeper, slightly low:
    # gap = |centre - rounded-corner centre| - R - rho - r_f, normal along that line
    R, rho = FLANGE.radius, FLANGE.rounding
    corner = np.array([S_I + 0.5 * SL.width - RF, TOP - RF])
    centre = corner + np.array([0.05, R + rho + RF - 0.004])
    dist = float(np.hypot(*(centre - corner)))
    expected = R + rho + RF - dist
    r = _eval(OBS, 1, (centre[0], 0.0, centre[1]))
    assert r["max_penetration_m"] == pytest.approx(expected, abs=1e-12)  # closed form, round-off
    n = (centre - corner) / dist
    f = np.array([r["force_s_N"], r["force_z_N"]])
    assert np.allclose(f / np.linalg.norm(f), n, atol=1e-12)  # frictionless (no velocity): force along n


def test_rolled_wheel_lowest_point_on_a_plane_and_a_box_agree_with_r_cos_roll():
    # a rolled circle's lowest point is R cos(roll) below its centre (exact support point); plus the tube
    roll = 0.12
    axis = (0.0, math.cos(roll), math.sin(roll))
    R, rho = FLANGE.radius, FLANGE.rounding
    cz = TOP + R * math.cos(roll) + rho - 0.002
    plane = ob.PlaneFeature((S_I, 0.0, TOP), (0.0, 0.0, 1.0), S_I - 1.0, S_I + 1.0, -2.0, 2.0, TOP - 1e-3,
                            TOP + 1e-3, RIGID, depth=0.1)
    box = ob.BoxFeature(S_I - 1.0, S_I + 1.0, -2.0, 2.0, TOP - 0.2, TOP, RIGID)
    for feat in (plane, box):
        r = _eval(_single(feat), 1, (S_I, 0.0, cz), axis=axis)
        assert r["max_penetration_m"] == pytest.approx(0.002, abs=1e-12)  # round-off
        assert r["force_z_N"] == pytest.approx(1e9 * 0.002 ** 1.5, rel=1e-9)  # elastic law, delta from above


def test_plane_feature_acts_only_inside_its_extent_and_down_to_its_depth():
    # a wall face at y = 1.0 facing the track (normal -y), 0.5 m high, 2 m long, 50 mm deep
    wall = ob.PlaneFeature((0.0, 1.0, 0.0), (0.0, -1.0, 0.0), 0.0, 2.0, 0.999, 1.001, -0.3, 0.2, RIGID, depth=0.05)
    obs = _single(wall)
    r = _eval(obs, 0, (1.0, 1.003, 0.0))
    assert r["max_penetration_m"] == pytest.approx(0.003, abs=1e-12)  # round-off
    assert r["force_y_N"] < 0.0
    assert _eval(obs, 0, (2.5, 1.003, 0.0))["n_active"] == 0   # beyond the s extent
    assert _eval(obs, 0, (1.0, 1.003, 0.25))["n_active"] == 0  # above the face
    assert _eval(obs, 0, (1.0, 1.06, 0.0))["n_active"] == 0    # 60 mm deep: behind the wall


def test_rail_head_is_72_mm_wide_with_its_gauge_face_at_the_gauge_and_r13_corners():
    rails = [f for f in OBS.features if f.group == "rail"]
    left = next(f for f in rails if f.index == 0)
    assert left.y_min == pytest.approx(0.5 * TRACK.rails.gauge, abs=1e-12)  # gauge face at the gauge
    assert left.y_max - left.y_min == pytest.approx(0.072, abs=1e-12)  # round-off of the sums
    assert left.z_max == 0.0 and left.z_min == pytest.approx(-0.172, abs=1e-12)  # round-off
    # a point 10 mm from the field-side corner centre at 45 deg: inside the R13 rounding by 3 mm
    c = np.array([left.y_max - 0.013, -0.013])
    p = c + 0.010 * np.array([1.0, 1.0]) / math.sqrt(2.0)
    r = _eval(OBS, 0, (S_I + 0.3, p[0], p[1]))
    assert r["max_penetration_m"] == pytest.approx(0.003, abs=1e-12)  # round-off
    assert r["force_y_N"] == pytest.approx(r["force_z_N"], rel=1e-9)  # normal at 45 deg


def test_kth_guidance_rectangles_are_72_by_158_mm_from_14_mm_below_top_of_rail():
    feats = ob.guidance_rail_features(TRACK.rails.gauge, P, 0.0, 10.0)
    for f in feats:
        assert f.y_max - f.y_min == pytest.approx(0.072, abs=1e-12)  # KTH sec. 3.3.2 b_r; round-off
        assert f.z_max == pytest.approx(-0.014, abs=1e-12)  # KTH: 14 mm below ToR; round-off
        assert f.z_max - f.z_min == pytest.approx(0.158, abs=1e-12)  # KTH h_r; round-off
        assert f.law.kind == "linear" and f.law.K == 80e6 and f.law.c == 100e3 and f.law.mu == 0.4


def test_fastener_envelopes_flank_both_rails_on_every_sleeper():
    fas = [f for f in OBS.features if f.group == "fastener"]
    assert len(fas) == 4 * STRUCT.n_sleepers
    y_rail = 0.5 * TRACK.rails.gauge + 0.036
    on_sleeper = [f for f in fas if f.index // 2 == 4]
    offsets = sorted(round(abs(0.5 * (f.y_min + f.y_max)) - y_rail, 6) for f in on_sleeper)
    mid = 0.5 * (P.fastener.inner_offset + P.fastener.outer_offset)
    assert offsets == pytest.approx([-mid, -mid, mid, mid], abs=1e-6)  # rounded to 1e-6 above
    assert all(f.z_min == TOP and f.z_max == pytest.approx(TOP + P.fastener.height, abs=1e-12)  # round-off
               for f in fas)


def test_ballast_carries_a_torus_with_its_displaced_volume_times_the_bed_modulus():
    # torus sunk p = 5 mm (< tube radius) in the middle of a crib, at rest: F = C pi sqrt(R1 R2) p^2
    p = 0.005
    bal = P.ballast
    R1, R2 = FLANGE.radius + FLANGE.rounding, FLANGE.rounding
    z_surface = TOP - bal.surface_below_sleeper_top
    cz = z_surface - p + FLANGE.rounding + FLANGE.radius
    s_crib = S_I + 0.5 * SL.spacing
    r = _eval(OBS, 1, (s_crib, 0.0, cz))
    assert r["ballast_sinkage_m"] == pytest.approx(p, abs=1e-12)  # round-off
    expected = bal.bedding_modulus * math.pi * math.sqrt(R1 * R2) * p ** 2
    assert r["ballast_force_z_N"] == pytest.approx(expected, rel=1e-12)  # at rest: no hysteresis, no drag
    assert r["ballast_force_s_N"] == 0.0
    # rolling forward at 10 m/s (no slip): ploughing F_z sqrt(p / (2 R1 - p)) plus the inertial drag
    v = 10.0
    r = _eval(OBS, 1, (s_crib, 0.0, cz), vel=(v, 0.0, 0.0), omega=(0.0, v / R1, 0.0), state=ob.new_contact_state(3))
    fz = r["ballast_force_z_N"]
    a_s = 2.0 / 3.0 * 2.0 * math.sqrt(2.0 * R2 * p) * p
    plough = fz * math.sqrt(p / (2.0 * R1 - p)) * v / math.hypot(v, bal.v_friction)
    drag = bal.density * bal.drag_coefficient * a_s * v * v
    assert -r["ballast_force_s_N"] == pytest.approx(plough + drag, rel=1e-9)  # slip exactly zero: no friction


def test_ballast_support_fades_as_the_footprint_moves_over_a_sleeper():
    # a point-like candidate sunk in ballast: full support in the crib, none over the sleeper top footprint
    cand = ob.CandidateSet((ob.ContactCandidate(0, (0.0, 0.0, 0.0), radius=0.3, rounding=0.01),))
    z = TOP - P.ballast.surface_below_sleeper_top - 0.004 + 0.31
    f = [_eval(OBS, 0, (s, 0.0, z), cands=cand)["ballast_force_z_N"]
         for s in np.linspace(S_I - 0.33, S_I - 0.05, 15)]
    assert f[0] > 0.0 and f[-1] == 0.0
    assert np.all(np.diff(f) <= 1e-9 * f[0])  # monotone fade (round-off)


# ---------------------------------------------------------------------------------------------
# laws: separation, tension, reactions, state
# ---------------------------------------------------------------------------------------------

def test_force_is_zero_in_separation_and_never_pulls():
    # one horizontal plane (normal +z known): random states of the torus, random velocities and spins
    law = P.sleeper_law
    plane = ob.PlaneFeature((0.0, 0.0, TOP), (0.0, 0.0, 1.0), -5.0, 5.0, -2.0, 2.0, TOP - 1e-3, TOP + 1e-3, law,
                            depth=0.05)
    obs = _single(plane)
    rng = np.random.default_rng(3)
    base = TOP + FLANGE.radius + FLANGE.rounding
    n_contact = 0
    for _ in range(400):
        gap = rng.uniform(-0.01, 0.01)
        vel = rng.normal(0.0, 3.0, 3)
        om = rng.normal(0.0, 50.0, 3)
        st = ob.new_contact_state(3)
        st[1, 0, ob.SLOT_FEATURE] = 0.0     # an impact in progress with a random stored v0
        st[1, 0, ob.SLOT_V0] = rng.uniform(0.0, 3.0)
        r = _eval(obs, 1, (0.0, 0.0, base + gap), vel=vel, omega=om, state=st)
        if gap > 0.0:
            assert r["n_active"] == 0 and r["force_z_N"] == 0.0 and r["force_s_N"] == 0.0
        else:
            n_contact += 1
            assert r["force_z_N"] >= 0.0 and r["normal_force_sum_N"] >= 0.0
            # Coulomb cone (the regularized law stays inside it); 1e-12: round-off
            assert math.hypot(r["force_s_N"], r["force_y_N"]) <= law.mu * r["force_z_N"] * (1 + 1e-12)
    assert n_contact > 100  # the sample reached contact often enough to mean something


def test_reactions_on_the_features_balance_the_force_and_moment_on_the_candidate():
    # torus pressed into a sleeper edge and the rail's field face at once (the fastening beside them may be
    # touched too), moving down and sideways while rolling forward with some slip
    cz = TOP + FLANGE.radius + FLANGE.rounding - 0.004
    pos = np.array([S_I + 0.5 * SL.width + 0.03, 0.5 * TRACK.rails.gauge + 0.072 + FLANGE.rounding - 0.003, cz])
    r = _eval(OBS, 1, pos, vel=(20.0, -1.0, -2.0), omega=(0.0, 30.0, 0.0))
    fl = r["feature_load"]
    hit = np.flatnonzero(np.any(fl[:, :3] != 0.0, axis=1))
    assert {OBS.features[i].group for i in hit if i < OBS.n_features} >= {"sleeper", "rail"}
    F = np.array([r["force_s_N"], r["force_y_N"], r["force_z_N"]])
    M = np.array([r["moment_s_N_m"], r["moment_y_N_m"], r["moment_z_N_m"]])
    assert np.allclose(fl[:, :3].sum(axis=0), -F, rtol=0, atol=1e-9 * np.abs(F).max())  # round-off
    m_react = sum(np.cross(fl[i, 3:6] - pos, -fl[i, :3]) for i in hit)
    assert np.allclose(m_react, M, rtol=0, atol=1e-9 * np.abs(M).max())  # round-off
    gl = r["group_load"]
    assert np.allclose(gl.sum(axis=0), -F, rtol=0, atol=1e-9 * np.abs(F).max())  # round-off


def test_impact_velocity_is_stored_at_first_touch_and_cleared_on_separation():
    st = ob.new_contact_state(3)
    pos = (S_I, 0.0, TOP - 0.001)
    _eval(OBS, 0, pos, vel=(0.0, 0.0, -2.0), state=st)
    k = int(np.flatnonzero(st[0, :, ob.SLOT_FEATURE] >= 0)[0])
    assert st[0, k, ob.SLOT_V0] == 2.0
    _eval(OBS, 0, pos, vel=(0.0, 0.0, -0.5), state=st)
    assert st[0, k, ob.SLOT_V0] == 2.0            # kept while in contact
    _eval(OBS, 0, pos, vel=(0.0, 0.0, -0.5), state=st, update=False)
    assert st[0, k, ob.SLOT_V0] == 2.0
    _eval(OBS, 0, (S_I, 0.0, TOP + 0.01), vel=(0.0, 0.0, 1.0), state=st)
    assert np.all(st[0, :, ob.SLOT_FEATURE] == -1.0)  # separated: slot freed


def test_broad_phase_finds_the_same_contacts_as_checking_every_feature():
    singles = [_single(f) for f in OBS.features]
    rng = np.random.default_rng(5)
    for _ in range(25):
        pos = np.array([rng.uniform(1.0, 5.0), rng.uniform(-1.4, 1.4),
                        TOP + FLANGE.radius + FLANGE.rounding + rng.uniform(-0.01, 0.005)])
        vel = rng.normal(0.0, 2.0, 3)
        r = _eval(ob.ObstacleSet(OBS.features), 1, pos, vel)
        brute = sum(np.array([q["force_s_N"], q["force_y_N"], q["force_z_N"]])
                    for q in (_eval(s, 1, pos, vel) for s in singles))
        # same contacts, summed in another order: round-off of forces up to ~1e6 N
        assert np.allclose([r["force_s_N"], r["force_y_N"], r["force_z_N"]], brute, rtol=1e-12, atol=1e-9)


# ---------------------------------------------------------------------------------------------
# transforms and the engine-facing evaluation
# ---------------------------------------------------------------------------------------------

ALIGN = Alignment([Tangent(30.0), Transition.between_radii(60.0, math.inf, 400.0, 0.0, 0.1), Curve(80.0, 400.0, 0.1)],
                  vertical=[Grade(200.0, 0.02)])


def test_global_track_round_trip_on_a_canted_graded_curve():
    st = np.zeros(N_STATE)
    Q = np.zeros((3, 3))
    pos = np.zeros(3)
    g = np.zeros(3)
    rng = np.random.default_rng(7)
    for _ in range(50):
        s, y, z = rng.uniform(5.0, 160.0), rng.uniform(-1.5, 1.5), rng.uniform(-0.3, 0.8)
        demo.track_to_global(ALIGN.tables, s, y, z, st, g)
        status = ob.global_to_track(ALIGN.tables, g[0], g[1], g[2], s + rng.uniform(-1.0, 1.0), st, Q, pos)
        assert status >= 0
        # track_project stops at 1e-10 m steps; cant and 1/(1 - kappa y) amplify it well below 1e-8 m
        assert np.allclose(pos, [s, y, z], rtol=0, atol=1e-8)
        assert np.allclose(Q.T @ Q, np.eye(3), atol=1e-14)  # a rotation, to round-off
        assert np.linalg.det(Q) == pytest.approx(1.0, abs=1e-14)  # proper (right-handed), to round-off


def test_obstacle_forces_rotates_the_track_force_into_global_and_takes_moments_about_the_body():
    # a point candidate on a body, 0.2 m from the body origin, pressed into the top of a sleeper on the curve
    s0 = 120.0
    struct = TRACK.structure(s0 - 2.0, s0 + 2.0)
    obs = ob.track_obstacles(struct, TRACK.rails.gauge, P, rails=False, fasteners=False, ballast=False)
    si = float(struct.positions[np.argmin(np.abs(struct.positions - s0))])
    cands = ob.CandidateSet((ob.ContactCandidate(0, (0.2, 0.0, 0.0), name="p"),))
    st = np.zeros(N_STATE)
    gp = np.zeros(3)
    demo.track_to_global(ALIGN.tables, si, 0.3, TOP - 0.002, st, gp)
    body_pos = (gp - np.array([0.2, 0.0, 0.0]))[None, :]
    out = np.zeros((1, ob.N_OUT))
    args = (np.eye(3)[None], np.zeros((1, 3)), np.zeros((1, 3)), np.array([si]), ob.new_contact_state(1), True, out,
            np.zeros((0, 6)), np.zeros((0, 3)), np.zeros(ob.N_WORK))
    ob.obstacle_forces(ALIGN.tables, obs.tables, cands.table, body_pos, *args)
    Q = np.zeros((3, 3))
    demo.track_frame(ALIGN.tables, out[0, ob.OUT_S], st, Q)
    f_track = out[0, ob.OUT_FS:ob.OUT_FZ + 1]
    f_glob = out[0, ob.OUT_FXG:ob.OUT_FZG + 1]
    assert out[0, ob.OUT_MAX_PEN] == pytest.approx(0.002, abs=1e-8)  # projection round trip (see above)
    assert np.allclose(f_glob, Q @ f_track, rtol=1e-12, atol=0)  # same rotation, round-off
    # no velocity, so no friction: the force is normal to the sleeper top (round-off)
    assert np.allclose(Q.T @ f_glob / np.linalg.norm(f_glob), [0, 0, 1], atol=1e-12)
    m = out[0, ob.OUT_MXG:ob.OUT_MZG + 1]
    assert np.allclose(m, np.cross([0.2, 0.0, 0.0], f_glob), rtol=1e-12, atol=1e-9)  # point force: r x F


# ---------------------------------------------------------------------------------------------
# energy and restitution
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("law", [ob.ContactLaw("lankarani_nikravesh", K=1e9, n=1.5, e=0.9),
                                 ob.ContactLaw("lankarani_nikravesh", K=77.1e6, n=1.0, e=0.5),
                                 P.sleeper_law])
def test_point_dropped_on_a_sleeper_rebounds_with_the_drop_test_restitution(law):
    # same law, same mass and speed, no gravity: the obstacle layer must reproduce drop_test
    run = demo.drop_on_sleeper(law, mass=500.0, impact_speed=2.0, gravity=0.0, dt=2e-6, duration=0.02)
    ref = drop_test(ImpactLaw(K=law.K, n=law.n, e=law.e, damping=law.kind), 500.0, 2.0)
    # RK4 at 2 us against solve_ivp at rtol 1e-10; v0 is taken at the first step inside (error ~ F dt / m)
    assert run.summary["restitution"] == pytest.approx(ref.restitution, rel=1e-5)
    assert run.summary["max_force_N"] == pytest.approx(ref.max_force_N, rel=1e-4)  # sampled every 2 us


@pytest.fixture(scope="module")
def bounce():
    # 200 km/h, 30 m; dt 2e-5 s changes the peak force by 0.2 % and the impact spacing by 0.3 mm against 1e-5 s
    return demo.bounce_over_sleepers(speed_kmh=200.0, distance=30.0, dt=2e-5, record_every=1)


def test_bounce_sequence_only_dissipates_energy(bounce):
    e = bounce.trajectory["energy_J"].to_numpy()
    rise = np.max(e - np.minimum.accumulate(e))
    # no driving force: the total energy (kinetic, gravity, springs, stored contact energy) never rises
    # above its running minimum; RK4 error and round-off of ~3e7 J sums stay far below 1e-10 of it,
    # while a single sleeper impact dissipates kJ
    assert rise <= 1e-10 * e[0]
    assert e[0] - e[-1] > 1e4  # and the impacts do dissipate (tens of kJ over 30 m)


def test_impacts_come_once_per_sleeper_at_the_kth_spacing(bounce):
    imp = bounce.impacts
    steady = imp[(imp["candidate_name"] == "left_flange") & (imp["group_name"] == "sleeper")
                 & (imp["s_contact_m"] > 12.0)].sort_values("s_contact_m")
    assert len(steady) >= 20
    idx = np.round(steady["s_feature_centre_m"].to_numpy() / SL.spacing).astype(int)  # grid from s = 0
    # consecutive sleepers: the flange dips into every crib once it has stopped bouncing; 80 % leaves room
    # for the last small bounces that carry over one crib
    assert np.mean(np.diff(idx) == 1) >= 0.8
    spacing = np.diff(steady["s_contact_m"].to_numpy())
    # first touch lies on the leading edge, shifted by the dip depth from sleeper to sleeper: within 5 cm
    assert np.median(spacing) == pytest.approx(SL.spacing, abs=0.05)
    # the wheel moving forward touches each sleeper first on its near half (edge or top), never behind it
    # (1e-9 m: round-off of the positions)
    assert np.all(steady["s_contact_m"] <= steady["s_feature_centre_m"] + 1e-9)


def test_bounce_trajectory_shows_the_first_impact_the_rebound_and_the_flange_in_the_cribs(bounce):
    tr = bounce.trajectory
    hz = tr["left_flange_above_sleeper_top_m"].to_numpy()
    first = np.argmax(hz <= 0.0)
    assert first > 0  # it starts from the rail-top height and lands
    assert hz[first:].max() > 0.02  # rebounds clear of the sleepers afterwards
    assert hz[first:].min() < -0.002  # and the flange goes below the sleeper-top level
    # impacts are many times the static wheel load (90 kN): a factor 5 is a loose floor (1.6 MN observed)
    assert bounce.summary["peak_sleeper_force_N"] > 5 * 9.81 * 18350 / 2


# ---------------------------------------------------------------------------------------------
# derailed wagon share stops; handover from the rail
# ---------------------------------------------------------------------------------------------

def test_derailed_wagon_share_stops_and_at_low_speed_the_laden_one_runs_no_shorter():
    # dt 5e-5 s: stopping distances agree with dt 1e-5 s to 1 mm at this speed
    df = demo.wagon_stopping(speed_kmh=20.0, dt=5e-5, max_distance=60.0).set_index("case")
    assert df["stopped"].all()
    d_t, d_l = df.loc["c80_tare", "stopping_distance_m"], df.loc["c80_laden", "stopping_distance_m"]
    m_ratio = df.loc["c80_laden", "total_mass_kg"] / df.loc["c80_tare", "total_mass_kg"]
    # At 20 km/h the wheels follow the sleeper profile: a rebound of speed e v alpha (alpha ~ 0.1, the edge
    # normal's tilt) under the tare share's downward acceleration a ~ 26 m/s^2 flies 2 e v^2 alpha / a ~ 0.1 m,
    # less than a crib. d = M v^2 / (2 F). Resistances proportional to the load (friction, ploughing) give
    # d_l = d_t; the sleeper-edge impact losses are limited by the unsprung mass, the same for both, and give
    # d_l / d_t = M_l / M_t. Physics puts the laden distance between the two.
    assert 1.0 <= d_l / d_t <= m_ratio
    for case in df.index:
        a = df.loc[case, "mean_deceleration_m_per_s2"]
        assert 0.0 < a < 9.81  # slower than free fall: the wheels roll, they do not dig in


def test_wheel_sliding_off_the_rail_hands_over_to_the_sleepers_without_a_force_jump():
    run = demo.wheel_off_rail(speed_kmh=200.0, lateral_speed=1.0, duration=0.25, dt=1e-5)
    s = run.summary
    assert s["first_obstacle_group"] == "sleeper"
    # while the rail gives way over its R13 corner the force stays near the static load and below the impact
    assert s["peak_force_handover_N"] < s["first_impact_peak_force_N"]
    assert s["peak_force_handover_N"] < 1.2 * s["static_wheel_load_N"]  # damping and friction add < 20 %
    # release spread over ~(13 + 12) mm / 1 m/s = 25 ms = 2500 steps: a smooth release changes the force by
    # ~ load / 2500 per step; 1 % of the load still catches a jump (which would be the whole load)
    assert s["largest_force_step_handover_N"] < 0.01 * s["static_wheel_load_N"]


# ---------------------------------------------------------------------------------------------
# data and bad input
# ---------------------------------------------------------------------------------------------

def test_parameter_sets_load_with_a_source_for_every_value_and_derived_stiffness_matches():
    for name in ob.available_obstacle_parameters():
        p = ob.load_obstacle_parameters(name)
        assert p.sources and all(src.strip() for _k, src in p.sources)
    # derived: crushing 3 f_c x 2 pi sqrt(R1 R2), f'c = 80 MPa, R1 = 0.578 m, R2 = 12 mm, in series with 200 MN/m
    kc = 2 * math.pi * 3 * 80e6 * math.sqrt(0.578 * 0.012)
    assert P.sleeper_law.K == pytest.approx(1 / (1 / kc + 1 / 200e6), rel=1e-3)  # file rounds to 0.1 MN/m
    for name in demo.available_wheelset_shares():
        assert demo.load_wheelset_share(name).total_mass > 0


def test_feature_with_negative_extent_is_refused_naming_the_bound():
    with pytest.raises(ParameterError, match="'s_end'"):
        ob.BoxFeature(2.0, 1.0, -1.0, 1.0, -0.2, 0.0, RIGID)
    with pytest.raises(ParameterError, match="'z_max'"):
        ob.BoxFeature(0.0, 1.0, -1.0, 1.0, 0.0, -0.2, RIGID)
    with pytest.raises(ParameterError, match="'y_max'"):
        ob.PlaneFeature((0, 0, 0), (0, 1, 0), 0.0, 1.0, 0.5, 0.5, -1.0, 1.0, RIGID)


def test_unknown_feature_kind_is_refused_naming_kind():
    with pytest.raises(ParameterError, match="'kind'"):
        ob.feature("sphere", s_start=0.0)
    with pytest.raises(ParameterError, match="'kind'"):
        ob.ContactLaw("hertz", K=1e9)


@pytest.mark.parametrize("e", [0.0, -0.2, 1.2])
def test_restitution_outside_zero_one_is_refused_naming_e(e):
    with pytest.raises(ParameterError, match="'e'"):
        ob.ContactLaw("flores", K=1e8, e=e)
    with pytest.raises(ParameterError, match="'e'"):
        ob.BallastLaw(e=e)


def test_other_bad_inputs_name_their_parameter():
    with pytest.raises(ParameterError, match="'normal'"):
        ob.PlaneFeature((0, 0, 0), (0, 0, 0), 0.0, 1.0, -1.0, 1.0, -1.0, 1.0, RIGID)
    with pytest.raises(ParameterError, match="'radius'"):
        ob.ContactCandidate(0, (0, 0, 0), radius=-0.1)
    with pytest.raises(ParameterError, match="'n'"):
        ob.ContactLaw("linear", K=8e7, n=1.5)
    with pytest.raises(ParameterError, match="'edge_radius'"):
        ob.BoxFeature(0.0, 0.1, -1.0, 1.0, -0.2, 0.0, RIGID, edge_radius=0.06)
