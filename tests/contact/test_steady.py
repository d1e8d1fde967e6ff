"""Steady-state wheelset: symmetry, equilibrium, creep directions, flange contact, derailment, CLI, bad input."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from workbench.contact.flange_climb import nadal_limit
from workbench.contact.hertz import HertzContact
from workbench.contact.profiles import ProfileError
from workbench.contact.steady import EquilibriumError, evaluate_wheelset
from workbench.params import ParameterError

REPO = Path(__file__).resolve().parents[2]
BASE = dict(wheel="S1002", rail="60E1", gauge_m=1.435, back_to_back_m=1.360, wheel_radius_m=0.46,
            inclination="1:40", load_per_wheel_N=80e3, speed_m_s=30.0, friction=0.4)
Q = BASE["load_per_wheel_N"]


def run(**kw):
    return evaluate_wheelset(**{**BASE, **kw})


def loaded(wheel):
    return [p for p in wheel.points if p.loaded]


# -- symmetry and equilibrium ---------------------------------------------------------------------------

def test_centred_wheelset_without_yaw_is_symmetric():
    r = run(shift_m=0.0, yaw_rad=0.0)
    L, R = loaded(r.left), loaded(r.right)
    assert len(L) == len(R) == 1 and r.status == "on_rail"
    # mirror-symmetric geometry and solver: equal to round-off (the root finder stops at 1e-13)
    assert abs(r.roll_rad) < 1e-12
    assert L[0].normal_force_N == pytest.approx(R[0].normal_force_N, rel=1e-9)
    assert r.left.Q_N == pytest.approx(r.right.Q_N, rel=1e-9)
    assert abs(r.lateral_force_sum_N) < 1e-6 * Q
    assert abs(r.yaw_moment_Nm) < 1e-6 * Q * 1.0  # lever ~0.75 m
    # each wheel: only the tread's contact angle (1.4 deg, tan = 0.024) and a small spin creep force
    # push it sideways, so |Y/Q| stays below tan(delta) (observed 0.005)
    for w, p in ((r.left, L[0]), (r.right, R[0])):
        assert abs(w.Y_over_Q) < math.tan(p.contact_angle_rad)
        assert w.Y_over_Q == pytest.approx(r.left.Y_over_Q, rel=1e-9)
    # equal radii: the free wheelset rolls at V / r without longitudinal creep
    assert r.wheelset_spin_rad_s == pytest.approx(30.0 / L[0].rolling_radius_m, rel=1e-12)
    assert abs(L[0].creepage_longitudinal) < 1e-12


CASES = [  # shift [m], yaw [rad], creep model
    (0.0, 0.0, "polach"), (0.002, 0.005, "polach"), (0.005, 0.005, "polach"), (0.0065, 0.0, "polach"),
    (0.02, -0.005, "polach"), (-0.007, 0.003, "polach"), (0.004, 0.004, "shen_hedrick_elkins"),
    (0.004, 0.004, "fastsim"), (0.004, 0.004, "kalker_linear"), (0.0065, 0.002, "fastsim"),
]


@pytest.mark.parametrize("shift,yaw,model", CASES)
def test_vertical_equilibrium_holds_on_each_wheel(shift, yaw, model):
    r = run(shift_m=shift, yaw_rad=yaw, creep_model=model)
    for w in r.wheels:
        sign = 1.0 if w.side == "left" else -1.0
        q = 0.0
        for p in w.points:
            d = p.contact_angle_rad
            # recomputed from the patch-frame forces: N cos d + s Fy sin d (forces on the wheel)
            q += p.normal_force_N * math.cos(d) + sign * p.tangential_Fy_N * math.sin(d)
        # the solver converges to 1e-13; 1e-6 is the acceptance the issue sets
        assert q == pytest.approx(Q, rel=1e-6)
        assert w.Q_N == pytest.approx(Q, rel=1e-6)
    assert r.residual < 1e-6
    # free spin: the longitudinal creep forces balance (brentq to 1e-13 of Omega)
    assert abs(r.longitudinal_force_sum_N) < 1e-6 * Q


def test_normal_force_is_hertz_of_the_normal_approach():
    r = run(shift_m=0.005, yaw_rad=0.0)
    pts = loaded(r.left) + loaded(r.right)
    assert len(pts) == 3  # left wheel in two-point contact (tread and flange root)
    for p in pts:
        # the vertical gap becomes the normal approach by cos(contact angle)
        assert p.penetration_m == pytest.approx(-p.gap_m * math.cos(p.contact_angle_rad), rel=1e-12)
        A, B = p.relative_curvatures_1_m
        h = HertzContact.from_penetration(A, B, p.penetration_m)
        # the exact solver against the spline table of the hot path: 1e-9 relative (hertz module)
        assert p.normal_force_N == pytest.approx(h.normal_force, rel=1e-8)
        assert p.semi_axis_a_m == pytest.approx(h.a, rel=1e-8)
        assert p.semi_axis_b_m == pytest.approx(h.b, rel=1e-8)


def test_two_point_contact_shares_the_wheel_load():
    r = run(shift_m=0.005, yaw_rad=0.0)
    tread, root = (p for p in r.left.points if p.loaded)
    assert (tread.slot, root.slot) == ("tread", "flange_root")
    assert tread.normal_force_N > 0.2 * Q and root.normal_force_N > 0.2 * Q  # both carry a real share
    assert tread.force_vertical_N + root.force_vertical_N == pytest.approx(Q, rel=1e-6)  # as above


def test_mirrored_shift_and_yaw_mirror_the_result():
    a = run(shift_m=0.004, yaw_rad=0.003)
    b = run(shift_m=-0.004, yaw_rad=-0.003)
    # the geometry mirrors the right wheel exactly; both solves stop at 1e-13: 1e-7 relative
    assert b.roll_rad == pytest.approx(-a.roll_rad, rel=1e-7)
    assert b.lateral_force_sum_N == pytest.approx(-a.lateral_force_sum_N, rel=1e-7)
    assert b.yaw_moment_Nm == pytest.approx(-a.yaw_moment_Nm, rel=1e-7)
    assert b.right.Y_over_Q == pytest.approx(a.left.Y_over_Q, rel=1e-7)
    assert b.left.Y_over_Q == pytest.approx(a.right.Y_over_Q, rel=1e-7)


def test_prescribed_spin_rolls_at_v_over_r0_and_leaves_a_longitudinal_force():
    r = run(shift_m=0.003, yaw_rad=0.0, spin="prescribed")
    assert r.wheelset_spin_rad_s == 30.0 / 0.46
    # rolling at V / r0 on other radii makes the wheels slip: longitudinal creep force of the sign of
    # (mean radius - r0) (larger radii: the wheel surface runs backward over the rail, friction drives it)
    radii = [p.rolling_radius_m for w in r.wheels for p in loaded(w)]
    excess = sum(radii) / len(radii) - 0.46
    assert abs(excess) > 1e-4
    assert math.copysign(1.0, r.longitudinal_force_sum_N) == math.copysign(1.0, excess)
    assert abs(r.longitudinal_force_sum_N) > 1e-3 * Q
    free = run(shift_m=0.003, yaw_rad=0.0)
    assert abs(free.longitudinal_force_sum_N) < 1e-6 * Q


# -- creep directions ------------------------------------------------------------------------------------

@pytest.mark.parametrize("model", ["polach", "fastsim", "shen_hedrick_elkins"])
@pytest.mark.parametrize("yaw", [0.005, -0.005])
def test_lateral_creep_force_opposes_the_yaw_creepage_within_mu_n(model, yaw):
    r = run(shift_m=0.0, yaw_rad=yaw, creep_model=model)
    for w in r.wheels:
        for p in loaded(w):
            # lateral creepage of the yawed wheelset: -(Omega r / V) sin(psi) / cos(d) (module docstring)
            xi = -r.wheelset_spin_rad_s * p.rolling_radius_m / 30.0 * math.sin(yaw) / math.cos(p.contact_angle_rad)
            assert p.creepage_lateral == pytest.approx(xi, rel=1e-12)  # same formula, round-off only
            assert p.tangential_Fy_N * p.creepage_lateral < 0.0
            # saturated models: never above mu N (1e-12: round-off of the norm)
            assert math.hypot(p.tangential_Fx_N, p.tangential_Fy_N) <= w.friction * p.normal_force_N * (1 + 1e-12)
    # the wheelset is pulled the way it points; holding it takes the opposite force
    assert math.copysign(1.0, r.lateral_force_sum_N) == math.copysign(1.0, yaw)
    assert abs(r.lateral_force_sum_N) > 0.1 * Q


def test_friction_per_wheel_is_used():
    r = run(shift_m=0.0, yaw_rad=0.005, friction=(0.4, 0.1))
    assert (r.left.friction, r.right.friction) == (0.4, 0.1)
    pR = loaded(r.right)[0]
    # 5 mrad saturates the low-friction wheel: its force is bounded by 0.1 N (1e-12 round-off)
    assert math.hypot(pR.tangential_Fx_N, pR.tangential_Fy_N) <= 0.1 * pR.normal_force_N * (1 + 1e-12)
    assert abs(loaded(r.left)[0].tangential_Fy_N) > 2.0 * abs(pR.tangential_Fy_N)


# -- flange contact and derailment --------------------------------------------------------------------

def test_flange_contact_has_the_flange_angle_and_a_large_y_over_q():
    r = run(shift_m=0.0065, yaw_rad=0.0)
    pts = loaded(r.left)
    assert [p.slot for p in pts] == ["flange"]  # tread lifted off: single-point flange contact
    d = pts[0].contact_angle_rad
    # S1002 flank at 70.0 deg plus the wheelset roll (2 mrad = 0.12 deg): within 0.5 deg
    assert math.degrees(d) == pytest.approx(70.0, abs=0.5)
    # one flange point with |F| <= mu N: Y/Q = (tan d - f)/(1 + f tan d), f <= mu, so Y/Q >= Nadal
    assert r.left.Y_over_Q >= nadal_limit(d, 0.4) > 1.0
    assert r.left.Y_over_Q < math.tan(d)  # spin pushes the flange up: below the frictionless value
    assert r.left.Y_N > 1.5 * Q  # observed 185 kN on the rail, outward
    assert r.holding_lateral_force_N > 1.5 * Q  # the axle boxes push the wheelset toward the left rail


def test_wheelset_beyond_the_flange_is_derailed_with_zero_forces():
    r = run(shift_m=0.1, yaw_rad=0.0)
    assert r.status == "derailed"
    for w in r.wheels:
        assert w.derailed and w.status in ("derailed_field_side", "dropped_inside")
        assert w.points == () and w.Y_N == 0.0 and w.Q_N == 0.0 and math.isnan(w.Y_over_Q)
    assert r.lateral_force_sum_N == 0.0 and r.yaw_moment_Nm == 0.0
    d = r.to_dict()
    assert d["status"] == "derailed" and d["left"]["Y_over_Q"] is None
    json.dumps(d, allow_nan=False)


def test_wheel_dropped_inside_carries_nothing_and_the_other_wheel_carries_its_load():
    r = run(shift_m=0.093, yaw_rad=0.0)
    assert r.status == "derailed" and r.roll_rad == 0.0  # roll held at 0 (module docstring)
    assert r.right.derailed and r.right.status == "dropped_inside" and r.right.points == ()
    assert not r.left.derailed and r.left.status == "flange_over_crown"
    assert r.left.Q_N == pytest.approx(Q, rel=1e-6)  # height solved to 1e-13 for the wheel on its rail


def test_contact_jump_gives_a_transition_state_and_derailing_gives_an_explained_error():
    # at 6.3 mm the S1002 gap minimum hops from the flange root to the flank as the wheelset rolls: the
    # equilibrium is the hand-over between them (test_steady_sweep covers the whole band)
    r = run(shift_m=0.0063, yaw_rad=0.0)
    assert r.equilibrium.startswith("contact transition")
    fr = {p.slot: p.load_fraction for p in r.left.points if p.normal_force_N > 0.0}
    assert set(fr) == {"flange_root", "flange"} and 0.0 < fr["flange_root"] < 1.0
    assert fr["flange_root"] + fr["flange"] == pytest.approx(1.0, abs=1e-12)  # one outgoing, one incoming
    # the wheelset leaving its rail before both loads are carried still has no equilibrium, and says why
    with pytest.raises(EquilibriumError, match=r"shift_m = 0\.085 m.*leaves its rail"):
        run(shift_m=0.085, yaw_rad=0.0)


def test_result_is_json_serialisable_with_units_in_the_names():
    d = run(shift_m=0.005, yaw_rad=0.005).to_dict()
    text = json.dumps(d, allow_nan=False)
    back = json.loads(text)
    assert back["case"]["friction"] == [0.4, 0.4] and back["case"]["creep_model"] == "polach"
    p = back["left"]["points"][0]
    for key in ("wheel_point_m", "rail_point_m", "contact_angle_rad", "semi_axis_a_m", "semi_axis_b_m",
                "creepage_longitudinal", "creepage_lateral", "spin_1_m", "normal_force_N", "tangential_Fx_N",
                "tangential_Fy_N", "force_lateral_N", "force_vertical_N", "force_longitudinal_N"):
        assert key in p
    assert {"Y_N", "Q_N", "Y_over_Q"} <= set(back["right"])


# -- command line -------------------------------------------------------------------------------------------

CLI = ["--wheel", "S1002", "--rail", "60E1", "--gauge", "1435", "--back-to-back", "1360", "--wheel-radius", "460",
       "--inclination", "1:40", "--shift-mm", "5", "--yaw-mrad", "5", "--load-kN", "80", "--speed-m-s", "30",
       "--friction", "0.4"]


def _cli(args):
    env = {**os.environ, "NUMBA_CACHE_DIR": os.environ.get("NUMBA_CACHE_DIR", str(REPO / ".cache" / "numba"))}
    return subprocess.run([sys.executable, "-m", "workbench", "contact", *args], capture_output=True, text=True,
                          cwd=REPO, env=env, timeout=120)


def _flat(x, prefix=""):
    if isinstance(x, dict):
        out = {}
        for k, v in x.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    if isinstance(x, list):
        out = {}
        for i, v in enumerate(x):
            out.update(_flat(v, f"{prefix}{i}."))
        return out
    return {prefix: x}


def test_cli_json_matches_the_python_function():
    proc = _cli(CLI + ["--json"])
    assert proc.returncode == 0, proc.stderr
    got = _flat(json.loads(proc.stdout))
    want = _flat(run(shift_m=0.005, yaw_rad=0.005).to_dict())
    assert got.keys() == want.keys()
    for k, v in want.items():
        if isinstance(v, float):
            # same computation in another process, floats round-trip through JSON exactly;
            # 1e-12 only covers a different but equivalent instruction choice of the compiled code
            assert got[k] == pytest.approx(v, rel=1e-12, abs=1e-18), k
        else:
            assert got[k] == v, k


def test_cli_offers_every_creep_model():
    from workbench.contact import cli, creep

    assert sorted(cli.CREEP_MODELS) == sorted(creep.MODELS) and cli.CREEP_MODELS[0] == "polach"


def test_cli_prints_a_table_by_default():
    proc = _cli(CLI)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert "flange_root" in out and "Y/Q" in out and "equilibrium: on_rail" in out
    assert "shift 5.000 mm, yaw 5.000 mrad, load 80.000 kN" in out  # flags converted and echoed


# -- bad input -------------------------------------------------------------------------------------------------

def _bad_profile_files(tmp_path):
    rows = [(-70.0 + 10.0 * i, -0.5 * i) for i in range(12)]
    nonmono = rows[:5] + [(rows[3][0], 1.0)] + rows[6:]
    files = {}
    for name, pts in (("nonmonotonic.csv", nonmono), ("few.csv", rows[:4])):
        text = "# kind: wheel\n# flange_back_y_mm: -70\ny_mm,z_mm\n" + "".join(f"{y},{z}\n" for y, z in pts)
        (tmp_path / name).write_text(text)
        files[name] = tmp_path / name
    return files


def test_bad_input_gives_clear_errors(tmp_path):
    with pytest.raises(ParameterError, match=r"'wheel' = 'S1003'.*S1002, 60E1"):
        run(wheel="S1003", shift_m=0.0, yaw_rad=0.0)
    files = _bad_profile_files(tmp_path)
    with pytest.raises(ProfileError, match=r"nonmonotonic\.csv:.*not strictly increasing"):
        run(wheel=files["nonmonotonic.csv"], shift_m=0.0, yaw_rad=0.0)
    with pytest.raises(ProfileError, match=r"few\.csv: 4 points, a profile needs at least 10"):
        run(wheel=files["few.csv"], shift_m=0.0, yaw_rad=0.0)
    with pytest.raises(ParameterError, match=r"'back_to_back' = 1\.36 m.*gauge = 1\.668 m"):
        run(gauge_m=1.668, shift_m=0.0, yaw_rad=0.0)
    with pytest.raises(ParameterError, match=r"'friction' = -0\.1 .*>= 0"):
        run(friction=-0.1, shift_m=0.0, yaw_rad=0.0)
    with pytest.raises(ParameterError, match=r"'friction' = \(0\.3, 0\.3, 0\.3\)"):
        run(friction=(0.3, 0.3, 0.3), shift_m=0.0, yaw_rad=0.0)
    with pytest.raises(ParameterError, match=r"'yaw_rad' = 0\.2 rad"):
        run(shift_m=0.0, yaw_rad=0.2)
    with pytest.raises(ParameterError, match=r"'creep_model' = 'coulomb'.*'polach'"):
        run(shift_m=0.0, yaw_rad=0.0, creep_model="coulomb")


def test_cli_bad_input_exits_with_the_message_and_no_traceback(tmp_path):
    files = _bad_profile_files(tmp_path)

    def swap(flag, value):
        args = list(CLI)
        args[args.index(flag) + 1] = value
        return args

    cases = [
        # unknown profile: names the parameter and lists the known names
        (swap("--wheel", "S1003"), "'wheel' = 'S1003' is not allowed: must be a built-in profile name (S1002, 60E1"),
        (swap("--wheel", str(files["nonmonotonic.csv"])), "nonmonotonic.csv"),
        (swap("--wheel", str(files["few.csv"])), "few.csv: 4 points"),
        (swap("--gauge", "1668"), "gauge = 1.668 m"),
        (swap("--friction", "-0.1"), "'friction' = -0.1"),
    ]
    procs = []
    env = {**os.environ, "NUMBA_CACHE_DIR": os.environ.get("NUMBA_CACHE_DIR", str(REPO / ".cache" / "numba"))}
    for args, _ in cases:  # started together: each pays the interpreter start-up once, in parallel
        procs.append(subprocess.Popen([sys.executable, "-m", "workbench", "contact", *args], cwd=REPO, env=env,
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
    for proc, (_args, text) in zip(procs, cases):
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 2, err
        assert err.startswith("workbench contact: error:") and text in err
        assert "Traceback" not in err and out == ""
