"""Axle journal failure: the elements it switches and adds behave as KTH sec. 2.1.1 states, and the Tierp check
(issue 5; the runs of workbench.studies.x2000_guidance): a loose restriction lets the leading wheelset derail
toward the low rail, a tight one does not. The study's own tests are tests/studies/test_x2000_guidance.py."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.failures import AxleJournalFailure
from workbench.solve import run
from workbench.studies import x2000_guidance as tierp
from workbench.vehicle import load_vehicle
from workbench.vehicle.assemble import build_vehicle, vehicle_channels

T_FAIL = 0.1     # [s] the static start on the curve settles in about 0.1 s
T_END = 1.5      # [s] the loose case climbs about 0.6 s after the failure (measured 0.65 s)
LOOSE = 0.06     # [m] dz_t, top of the KTH plausible range 40-60 mm
TIGHT = 0.01     # [m] the tightest play of the KTH maps
MU_AT = 0.3      # the KTH's higher axle-tube friction (0.1 and 0.3 tested)


@pytest.fixture(scope="module")
def loose():
    return tierp.run_tierp(LOOSE, 0.05, mu_at=MU_AT, location="curve", t_fail_s=T_FAIL, t_end_s=T_END)


@pytest.fixture(scope="module")
def tight():
    return tierp.run_tierp(TIGHT, 0.05, mu_at=MU_AT, location="curve", t_fail_s=T_FAIL, t_end_s=T_END)


def test_loose_restriction_lets_the_leading_wheelset_derail_toward_the_low_rail(loose):
    summary, ch = loose
    assert summary["leading_toward_low_rail"], summary
    assert not summary["diverged"]
    # the low (right) wheel of wheelset 1 climbs, its wheelset moving right (toward the low rail of the
    # right-hand curve), after the failure: KTH Table 1 and sec. 2.1.2
    after = ch["time_s"].to_numpy() > T_FAIL
    assert ch["wheel_12_rise_m"][after].max() >= tierp.FLANGE_HEIGHT
    assert ch["wheelset_1_lateral_m"].min() < -tierp.OFF_RAIL
    # the diagonal wheel is unloaded first (the paper's explanation): wheel 12 carries less than wheel 11
    q11, q12 = ch["wheel_11_Q_N"][after].mean(), ch["wheel_12_Q_N"][after].mean()
    assert q12 < q11


def test_tight_restriction_keeps_every_wheel_on_the_rails(tight):
    summary, ch = tight
    assert not summary["derailed"], summary
    # far from the flange height: the tight play keeps the bogie corner up (measured max rise 1.0 mm)
    rises = [summary[f"max_rise_{k}{s}_m"] for k in range(1, 5) for s in (1, 2)]
    assert max(rises) < 0.25 * tierp.FLANGE_HEIGHT
    assert abs(ch["wheelset_1_lateral_m"]).max() < tierp.OFF_RAIL / 2


def test_failed_box_loses_its_primary_and_the_restriction_takes_the_load(loose, tight):
    for summary, ch in (loose, tight):
        after = ch["time_s"].to_numpy() > T_FAIL + 1e-9
        before = ~after
        for ax in "xyz":
            assert np.all(ch[f"primary_21_force_{ax}_N"][after] == 0.0)
            assert np.any(ch[f"primary_21_force_{ax}_N"][before] != 0.0)
        f = ch["ajf_21_restriction_z_force_N"].to_numpy()
        u = ch["ajf_21_restriction_z_deflection_m"].to_numpy()
        assert np.all(f[before] == 0.0)           # infinite clearance before the failure
        assert f[after].max() > 0.0               # the bogie corner comes down on the axle
    # the stop acts only beyond the play (tight case: it does touch)
    f, u = tight[1]["ajf_21_restriction_z_force_N"].to_numpy(), tight[1]["ajf_21_restriction_z_deflection_m"].to_numpy()
    assert np.all(f[np.abs(u) < TIGHT] == 0.0)
    assert np.any(u > TIGHT)


def test_axle_tube_friction_is_mu_at_times_the_restriction_force(loose):
    _s, ch = loose
    for where, axis, sign in (("top", "z", 1.0), ("bottom", "z", -1.0), ("front", "x", 1.0), ("rear", "x", -1.0)):
        n = ch[f"ajf_21_tube_friction_{where}_normal_force_N"].to_numpy()
        restr = ch[f"ajf_21_restriction_{axis}_force_N"].to_numpy()
        # the normal force is the restriction force on that side (exactly: the same output)
        np.testing.assert_array_equal(n, np.maximum(sign * restr, 0.0))
        fx = ch[f"ajf_21_tube_friction_{where}_force_x_N"].to_numpy()
        fy = ch[f"ajf_21_tube_friction_{where}_force_y_N"].to_numpy()
        slip = ch[f"ajf_21_tube_friction_{where}_slip_speed_m_per_s"].to_numpy()
        sliding = (n > 0.0) & (slip > 10.0 * 0.01)
        # saturated Coulomb above the regularization velocity: |F| = mu_a-t N to round-off
        np.testing.assert_allclose(np.hypot(fx, fy)[sliding], MU_AT * n[sliding], rtol=1e-9)
    # the vertical restriction is in contact in the loose run, so the test above saw sliding samples
    assert (ch["ajf_21_tube_friction_top_normal_force_N"] > 0.0).any()
    # the axle surface slides at about omega r_a = V / r0 * 0.1 m ~ 10 m/s
    slip = ch["ajf_21_tube_friction_top_slip_speed_m_per_s"].to_numpy()
    assert np.median(slip[ch["time_s"] > T_FAIL]) == pytest.approx(tierp.SPEED / 0.55 * 0.1, rel=0.05)


def test_lateral_primary_acts_only_while_the_wheelset_pushes_toward_the_failed_side(loose):
    _s, ch = loose
    tpl = load_vehicle(tierp.VEHICLE)
    assert tpl.primary.cy == 0.0   # the stop's force is then its spring alone
    f = ch["ajf_21_lateral_force_N"].to_numpy()
    u = ch["ajf_21_lateral_deflection_m"].to_numpy()
    after = ch["time_s"].to_numpy() > T_FAIL + 1e-9
    assert np.all(f[~after] == 0.0)
    # left failure: the primary's lateral stiffness for u > 0 (wheelset left of its place), nothing for u < 0
    np.testing.assert_allclose(f[after], tpl.primary.ky * np.maximum(u[after], 0.0), rtol=1e-12, atol=1e-9)
    assert (u[after] > 0.0).any() and (u[after] < 0.0).any()


def test_every_event_of_a_position_triggered_failure_fires_at_the_same_place():
    tpl = load_vehicle(tierp.VEHICLE)
    al = tierp.tierp_alignment()
    s0 = tierp.LEAD_IN + 50.0
    builder, names = build_vehicle(tpl, al, s0=s0, speed=tierp.SPEED, build=False)
    s_fail = s0 + 3.0375 + 2.0     # wheelset 2 (a - w = 3.0375 m ahead of the centre) 2 m on
    info = AxleJournalFailure(axle=2, side="left", at_s=s_fail, play_vertical_m=0.05,
                              play_longitudinal_m=0.05).apply(builder, names, tpl)
    system = builder.build()
    res = run(system, 0.1, output_rate_hz=100.0)
    times = [res.summary["events_s"][e] for e in info["events"]]
    assert None not in times, res.summary["events_s"]
    t_pass = 2.0 / tierp.SPEED
    # all at one landing (events with the same trigger fire together), 2 m on at 55.6 m/s (a few us of
    # deviation from the straight-ahead passage time: the wheelset's speed changes little in 36 ms)
    assert max(times) == min(times)
    assert times[0] == pytest.approx(t_pass, abs=1e-4)
    ch = vehicle_channels(res.channels, names)
    assert set(info["removed"]) >= {"primary_21", "stop_axle_tube_vertical_21", "stop_axle_tube_longitudinal_21"}
    assert "ajf_21_restriction_z_force_N" in ch


def test_failure_run_closes_its_energy_balance(loose, tight):
    for _s, ch in (loose, tight):
        bal = ch["energy_balance_J"].to_numpy()
        ke = ch["kinetic_energy_J"].iloc[0]
        # removing the preloaded primary is booked as event energy; what remains is the contact table's
        # geometric error (wheel_rail docstring): measured 1.3 kJ (loose) and 6 J (tight) of 116 MJ
        assert np.max(np.abs(bal - bal[0])) < 1e-4 * ke
