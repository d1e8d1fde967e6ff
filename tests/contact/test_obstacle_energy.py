"""Obstacle contact creates no energy: work of the contact wrench on prescribed rolled, yawed, spinning paths.

A wheel candidate (flange-tip torus or tread cylinder) is driven along a smooth prescribed trajectory
(centre moving along the track and dipping a few millimetres into a sleeper edge and top, a fastener, the
field side of a rail head, or the ballast shoulder; roll and yaw wobbling; spinning with slip) through
:func:`workbench.contact.obstacles.candidate_forces`. Independent reference: the energy balance of a
prescribed motion. The work the contact force and moment do on the body, ``W = int (F . v + M . omega)
dt``, must equal minus the change of the stored elastic energy minus the dissipated energy, ``-dE - int D
dt`` (``elastic_energy_J``, ``dissipated_power_W``), and D is never negative. Integrals by the trapezoidal
rule on the sampled path; its error is measured by halving the step (see the tolerance comments). Also:
the box gap's gradients against central differences (Taylor test) and its continuity in the roll of a
yawed cylinder.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from workbench.config import quick_mode
from workbench.contact import obstacles as ob
from workbench.contact.obstacles import narrow_phase
from workbench.track import load_track_parameters

P = ob.load_obstacle_parameters("x2000_guidance")
TRACK = load_track_parameters(P.track)
SL = TRACK.sleeper
TOP = -SL.top_below_rail_top            # sleeper top in track coordinates [m]
STRUCT = TRACK.structure(0.0, 6.0)
OBS = ob.track_obstacles(STRUCT, TRACK.rails.gauge, P)
I_SL = 4
S_I = float(STRUCT.positions[I_SL])
SLEEPER = next(f for f in OBS.features if f.group == "sleeper" and f.index == I_SL)
# the fastening on the gauge side of the left rail at that sleeper (the one a wheel inside the gauge meets)
FASTENER = min((f for f in OBS.features if f.group == "fastener" and f.s_start < S_I < f.s_end and f.y_min > 0.0),
               key=lambda f: f.y_min)
FLANGE, TREAD = ob.wheel_candidates(0, "left", 0.75, 0.55, P.wheel)
CANDS = ob.CandidateSet((FLANGE, TREAD))
T = 0.02                                 # [s] duration of a pass
N = 4000 if quick_mode() else 16000      # samples of a pass (5 us and 1.25 us steps)


def _single(feature):
    return ob.ObstacleSet((feature,), None, np.array([S_I]), SL.length, SL.width, TOP)


def _rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _pass(obstacles, ci, s_a, s_b, y, z_top, roll, yaw, spin, depth=0.004, n=N, lateral=None,
          wobble=(0.02, 0.01)):
    """Drive candidate ``ci`` from s_a to s_b in T, dipping ``depth`` below touching the height ``z_top``.

    ``y`` is the lateral position of the rolled circle's lowest point (the centre is R sin(roll) beside it).

    Roll wobbles by +-``wobble[0]`` rad about ``roll`` (one period), yaw by +-``wobble[1]`` rad about
    ``yaw`` (half a period), the spin about the axis is ``spin`` [rad/s]; the lowest point starts and ends
    0.3 depth above z_top (out of contact). With ``lateral = (y_touch, z_centre)`` the centre stays at
    z_centre and the dip is toward -y from y_touch (where the candidate touches at mid-time) instead.
    Returns work W, elastic energy change dE, dissipated energy Dint [J], the smallest dissipated power [W]
    and the deepest penetration [m].
    """
    c = CANDS.table[ci]
    R, h, rho = c[ob.C_R], c[ob.C_H], c[ob.C_RHO]
    state = ob.new_contact_state(len(CANDS))
    out = np.zeros(ob.N_OUT)
    fl = np.zeros((0, 6))
    gl = np.zeros((0, 3))
    t = np.linspace(0.0, T, n + 1)
    power = np.zeros(n + 1)
    energy = np.zeros(n + 1)
    diss = np.zeros(n + 1)
    pen = 0.0
    w = 2.0 * math.pi / T
    for k, tk in enumerate(t):
        phi = roll + wobble[0] * math.sin(w * tk)
        dphi = wobble[0] * w * math.cos(w * tk)
        psi = yaw + wobble[1] * math.sin(0.5 * w * tk)
        dpsi = 0.5 * wobble[1] * w * math.cos(0.5 * w * tk)
        axis = _rot_z(psi) @ _rot_x(phi) @ np.array([0.0, 1.0, 0.0])
        omega = np.array([0.0, 0.0, dpsi]) + dphi * (_rot_z(psi) @ np.array([1.0, 0.0, 0.0])) + spin * axis
        # the core's lowest point is R sqrt(1 - A_z^2) + h |A_z| + rho below its centre; its rate from dA/dt
        az = axis[2]
        daz = np.cross(omega, axis)[2]
        reach = R * math.sqrt(1.0 - az * az) + h * abs(az) + rho
        dreach = (-R * az / math.sqrt(1.0 - az * az) + h * math.copysign(1.0, az)) * daz
        dip = math.sin(math.pi * tk / T)
        z = z_top + reach + depth * (0.3 - dip * dip)
        vz = dreach - depth * 2.0 * dip * math.cos(math.pi * tk / T) * math.pi / T
        pos = np.array([s_a + (s_b - s_a) * tk / T, y - R * math.sin(roll), z])
        vel = np.array([(s_b - s_a) / T, 0.0, vz])
        if lateral is not None:
            pos[1:] = lateral[0] + depth * (0.3 - dip * dip), lateral[1]
            vel[1:] = -depth * 2.0 * dip * math.cos(math.pi * tk / T) * math.pi / T, 0.0
        ob.candidate_forces(obstacles.tables, CANDS.table, ci, pos, axis, vel, omega, state, True, out, fl, gl)
        power[k] = out[ob.OUT_FS:ob.OUT_FZ + 1] @ vel + out[ob.OUT_MS:ob.OUT_MZ + 1] @ omega
        energy[k] = out[ob.OUT_ENERGY]
        diss[k] = out[ob.OUT_DISS]
        pen = max(pen, out[ob.OUT_MAX_PEN])
    dt = T / n
    work = dt * (power.sum() - 0.5 * (power[0] + power[-1]))
    dint = dt * (diss.sum() - 0.5 * (diss[0] + diss[-1]))
    return work, energy[-1] - energy[0], dint, diss.min(), pen


# (feature, s_a, s_b, y, z_top): across the far sleeper edge onto its top, along a fastening's top and edges
PATHS = {
    "sleeper_edge_top": (SLEEPER, S_I + 0.5 * SL.width + 0.08, S_I - 0.02, 0.3, TOP),
    "fastener": (FASTENER, S_I + 0.09, S_I - 0.03, 0.5 * (FASTENER.y_min + FASTENER.y_max), FASTENER.z_max),
}


def _tolerance(dissipated):
    # trapezoidal error of the sampled power: O(dt^2) on smooth stretches, O(dt x jump) where the gap's
    # gradient has a kink (the box's minimum translation switching between the side view and the lateral
    # exit, the tread cylinder on the fastening); measured at most 1.6e-5 of the dissipated energy at
    # N = 4000 and 1.9e-6 at N = 16000, so 5e-5 (4000 / N) leaves a factor >= 3. The old kinematics (the
    # penetration rate from the true circle's material point) missed by 2e-5 to 2.4e-2 of it on these paths.
    return 5e-5 * (4000.0 / N) * dissipated


RAIL = next(f for f in OBS.features if f.group == "rail" and f.index == 0)   # left rail head (+y)


def _touching_y(obstacles, ci, s, z, roll, yaw):
    # lateral centre position [m] where the candidate (axis rolled and yawed) just touches the rail's field face
    axis = _rot_z(yaw) @ _rot_x(roll) @ np.array([0.0, 1.0, 0.0])
    lo, hi = RAIL.y_max - 0.1, RAIL.y_max + 0.3
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        hit = ob.evaluate_candidate(obstacles, CANDS, ci, (s, mid, z), axis=axis)["n_active"] > 0
        lo, hi = (mid, hi) if hit else (lo, mid)
    return hi


@pytest.mark.parametrize("roll", [0.05, 0.1, 0.15])
@pytest.mark.parametrize("ci", [0, 1], ids=["flange", "tread"])
def test_rolled_wheel_pressed_on_the_rail_side_conserves_energy(ci, roll):
    # the wheel beside the left rail head, its lowest point 10 mm below the rail top, pushed toward -y into
    # the field face while moving along and spinning (with the roll wobble, up to ~9 mm deep): the lateral
    # gap of the rolled disc at the head's height (y_L) and its roll lever arm. The old kinematics missed
    # by 5 % of the dissipated energy here (3.5 to 4.3 kJ of 70 kJ)
    obs = _single(RAIL)
    c = CANDS.table[ci]
    z = -0.010 + c[ob.C_R] * math.cos(roll) + c[ob.C_H] * math.sin(roll) + c[ob.C_RHO]
    s_a, s_b = S_I + 0.06, S_I - 0.06
    y_touch = _touching_y(obs, ci, 0.5 * (s_a + s_b), z, roll, 0.05 + 0.01)   # the pose at mid-time
    work, de, dint, dmin, pen = _pass(obs, ci, s_a, s_b, 0.0, 0.0, roll, 0.05, 40.0, lateral=(y_touch, z))
    assert pen > 1e-3 and de == 0.0 and dmin >= 0.0
    assert dint > 100.0
    assert work + de + dint == pytest.approx(0.0, abs=_tolerance(dint))


@pytest.mark.parametrize("roll", [0.05, 0.1, 0.15])
@pytest.mark.parametrize("ci", [0, 1], ids=["flange", "tread"])
@pytest.mark.parametrize("path", sorted(PATHS))
@pytest.mark.parametrize("spin", [40.0, -40.0])
def test_contact_work_equals_minus_stored_minus_dissipated(path, ci, roll, spin):
    feature, s_a, s_b, y, z_top = PATHS[path]
    work, de, dint, dmin, pen = _pass(_single(feature), ci, s_a, s_b, y, z_top, roll, 0.05, spin)
    assert pen > 1e-3                   # the path does press into the feature (mm)
    assert de == 0.0                    # out of contact at both ends
    assert dint > 100.0                 # impact hysteresis and friction dissipate (kJ)
    assert dmin >= 0.0                  # dissipated power never negative
    assert work + de + dint == pytest.approx(0.0, abs=_tolerance(dint))


@pytest.mark.parametrize("ci", [0, 1], ids=["flange", "tread"])
@pytest.mark.parametrize("path", sorted(PATHS))
def test_frictionless_contact_dissipates_only_its_hysteresis(path, ci):
    # without friction the dissipation is the hysteresis alone (hundreds of J instead of kJ), a sharper test
    # of the normal force's kinematics: its work is exactly -dE - int (f - K delta^n) d(delta)/dt dt, so the
    # residual is the trapezoidal error alone and falls when the step is halved (first order where the
    # gap's gradient has a kink, e.g. the tread on the fastening: 0.13 J of 890 J at N = 4000, 0.05 J at
    # 8000); a kinematic error would stay (the old one: 1.2 to 1.7 J, and 219 J of 790 J for the tread on the
    # fastening, at any step)
    feature, s_a, s_b, y, z_top = PATHS[path]
    smooth = dataclasses.replace(feature, law=dataclasses.replace(feature.law, mu=0.0))
    res = []
    for n in (N, 2 * N):
        work, de, dint, dmin, pen = _pass(_single(smooth), ci, s_a, s_b, y, z_top, 0.1, 0.05, 40.0, n=n)
        assert pen > 1e-3 and de == 0.0 and dmin >= 0.0
        assert dint > 10.0
        res.append(work + de + dint)
    # 1e-7 of the dissipation: the floor of the second-order cases (~1e-5 J of 600 J) and round-off
    assert abs(res[1]) <= 0.6 * abs(res[0]) + 1e-7 * dint
    assert abs(res[0]) <= 10.0 * _tolerance(dint)


def test_yawed_tread_over_a_sleeper_edge_has_no_gap_jump_when_its_roll_changes_sign():
    # a level, yawed tread cylinder over the far sleeper edge: the point of its bottom line nearest the edge
    # in the side view does not depend on the sign of a vanishing roll (the lower-end rule moved it by
    # 2 h sin(yaw) = 3.8 mm along the track there: the penetration jumped from 1.64 to 1.49 mm)
    yaw = 0.05
    R, h, rho = TREAD.radius, TREAD.half_width, TREAD.rounding
    pos = (S_I + 0.5 * SL.width + 0.012, 0.3, TOP + R + rho - 0.002)
    pens = []
    for roll in (-1e-9, 1e-9):
        axis = _rot_z(yaw) @ _rot_x(roll) @ np.array([0.0, 1.0, 0.0])
        r = ob.evaluate_candidate(_single(SLEEPER), CANDS, 1, pos, axis=axis)
        pens.append(r["max_penetration_m"])
    assert pens[0] > 1e-3                # it does press on the edge
    assert pens[1] == pytest.approx(pens[0], abs=1e-8)   # continuous: 1e-9 rad of roll moves it by ~1e-9 m


@pytest.mark.parametrize("mu", [0.0, P.ballast.mu])
@pytest.mark.parametrize("spin", [0.0, 10.0, 20.0, -20.0])
def test_ballast_ploughing_never_feeds_energy_into_a_spinning_wheel(spin, mu):
    # the tread sinking 7 mm into the flat ballast shoulder (beyond the sleeper ends: no sleeper under the
    # footprint, flat surface) while moving at 5 m/s, rolled 0.1 rad and yawed 0.05 rad (held: the bed's
    # displaced volume depends on the axis, whose moment the law does not carry), spinning not at all, about
    # at its rolling speed (5 m/s / 0.55 m = 9 rad/s), twice it, or backward; with and without the bed's
    # Coulomb friction (without it the ploughing's own sign shows). Ploughing and drag act against the shape
    # velocity at the lowest point with their resultant through the axis, so the dissipated power stays >= 0
    # (before, acting at the lowest point, their power with the spin at twice the rolling speed was positive:
    # -2.6 kW without friction) and the balance closes (the elastic bed force is conservative there)
    obs = ob.ObstacleSet(OBS.features, dataclasses.replace(P.ballast, mu=mu), OBS.sleeper_positions,
                         OBS.sleeper_length, OBS.sleeper_width, OBS.sleeper_top_z)
    y = 0.5 * SL.length + 0.2
    work, de, dint, dmin, pen = _pass(obs, 1, S_I - 0.05, S_I + 0.05, y, obs.tables[6][ob.B_ZS], 0.1, 0.05, spin,
                                      depth=0.01, wobble=(0.0, 0.0))
    assert dmin >= 0.0
    assert dint > 1.0          # ploughing, friction, drag, hysteresis of the bed (J)
    # trapezoidal error as above (measured 1e-15 of the dissipation: the bed's elastic force depends on the
    # sinkage alone and the dip is symmetric in time, so the error of its work cancels)
    assert work + de + dint == pytest.approx(0.0, abs=_tolerance(dint))


def _rotate(v, w):
    # v rotated by the rotation vector w (Rodrigues)
    th = float(np.linalg.norm(w))
    if th == 0.0:
        return v.copy()
    k = w / th
    return v * math.cos(th) + np.cross(k, v) * math.sin(th) + k * (k @ v) * (1.0 - math.cos(th))


@pytest.mark.parametrize("name", ["sleeper", "fastener", "rail"])
def test_box_gap_gradients_match_central_differences(name):
    # Taylor test of the gradients the contact force is built from: d gap = a . dC + g . dtheta (rotation
    # dtheta about the centre), against central differences at random poses around the box (the three
    # branches: side view, lateral exit, both separated; rolled, yawed, both candidates and a point)
    feature = {"sleeper": SLEEPER, "fastener": FASTENER, "rail": RAIL}[name]
    row = _single(feature).tables[0][0]
    cands = [tuple(CANDS.table[i, [ob.C_R, ob.C_H, ob.C_RHO]]) for i in range(2)] + [(0.0, 0.0, 0.005)]
    rng = np.random.default_rng(11)
    # around the box's top edge on its +y face (the sleeper end, the fastening's and the rail's field side)
    centre = np.array([0.5 * (feature.s_start + feature.s_end), feature.y_max, feature.z_max])
    eps = 1e-6
    branches = [0, 0, 0]
    for k in range(150):
        R, h, rho = cands[k % 3]
        roll = rng.uniform(-0.2, 0.2)
        axis = _rot_z(rng.uniform(-0.1, 0.1)) @ _rot_x(roll) @ np.array([0.0, 1.0, 0.0])
        low = R * math.sqrt(1.0 - axis[2] ** 2) + h * abs(axis[2]) + rho
        C = centre + np.array([rng.uniform(-0.15, 0.15), rng.uniform(-0.08, 0.08) - R * math.sin(roll),
                               low + rng.uniform(-0.04, 0.01)])
        dC = rng.normal(size=3)
        dth = rng.normal(size=3)
        res = narrow_phase.box_gap(row, *C, *axis, R, h, rho)
        plus = narrow_phase.box_gap(row, *(C + eps * dC), *_rotate(axis, eps * dth), R, h, rho)[0]
        minus = narrow_phase.box_gap(row, *(C - eps * dC), *_rotate(axis, -eps * dth), R, h, rho)[0]
        fd = (plus - minus) / (2.0 * eps)
        an = np.array(res[7:10]) @ dC + np.array(res[10:13]) @ dth
        # central difference: truncation ~eps^2 x curvature (1/rho ~ 100 /m) ~ 1e-10, round-off of 1 m
        # coordinates 1e-16 / eps = 1e-10; 1e-7 leaves room, while a missing term is >= ~1e-3 (|dC|, |dth| ~ 1)
        assert fd == pytest.approx(an, abs=1e-7), (k, C, axis, R, h, rho)
        n = np.array(res[1:4])
        branches[0 if n[1] == 0.0 else (1 if n[0] == 0.0 and n[2] == 0.0 else 2)] += 1
    assert min(branches) >= 10   # every branch sampled: side view, lateral exit, separated in both
