"""Quasi-static flange climb of one S1002 wheel on 60E1 1:40: L/V at climb against Nadal's limit."""

import math

import pytest

from workbench.contact.creep import kalker_coefficients
from workbench.contact.flange_climb import flange_climb_lv, flange_climb_table, nadal_limit
from workbench.contact.hertz import STEEL
from workbench.params import ParameterError

FRICTIONS = (0.2, 0.3, 0.4, 0.5)
AOA_MRAD = (1.0, 2.0, 5.0, 10.0, 20.0)


@pytest.fixture(scope="module")
def table():
    df = flange_climb_table(FRICTIONS, AOA_MRAD)  # FASTSIM, 80 kN, S1002 / 60E1 1:40 at 1435 / 1360 mm
    print("\nflange climb, S1002 on 60E1 1:40, 80 kN, FASTSIM: L/V at climb vs Nadal")
    print(df.to_string(index=False, float_format=lambda v: f"{v:.4f}"))
    return df


def test_flange_climb_uses_the_s1002_flange_angle(table):
    # S1002 section E is a straight 70.00 deg line (wheel_S1002_definition.csv); the upright wheel
    # touches the rail's gauge corner on it, so the largest contact angle is that line's angle.
    # 0.01 deg: the geometry's Hermite curves through 0.05 mm nodes hold a line to far better
    assert table.contact_angle_deg.max() == pytest.approx(70.0, abs=0.01)
    assert table.contact_angle_deg.min() == table.contact_angle_deg.max()  # one geometry for all rows


def test_climb_lv_never_falls_below_nadal(table):
    # F <= mu N for FASTSIM (every element traction is bounded), so L/V >= Nadal up to round-off
    assert (table.lv_climb >= table.nadal_lv * (1.0 - 1e-12)).all()


def test_climb_lv_falls_toward_nadal_as_the_angle_of_attack_grows(table):
    for mu, rows in table.groupby("friction"):
        lv = rows.sort_values("angle_of_attack_mrad").lv_climb.to_numpy()
        assert (lv[1:] < lv[:-1]).all(), f"mu = {mu}: L/V does not fall with the angle of attack"


def test_climb_lv_is_nadal_at_large_angle_of_attack(table):
    big = table[table.angle_of_attack_mrad == 20.0]
    for _, row in big.iterrows():
        r = flange_climb_lv(0.020, row.friction)
        C11, C22, C23, _ = kalker_coefficients(r.semi_axis_a_m / r.semi_axis_b_m, STEEL.nu)
        # saturated: the linear lateral force at this creepage is > 10 times mu N ...
        beta = (STEEL.G * r.semi_axis_a_m * r.semi_axis_b_m * C22 * abs(r.creepage_lateral)
                / (r.friction * r.normal_force_N))
        assert beta > 10.0
        # ... so only the thin adhesion strip at the leading edge is left: F within 0.1 % of mu N
        # (observed 0.01 %), and L/V within 0.1 % of Nadal's value for the geometry's angle
        assert r.creep_force_ratio > 0.999
        assert row.lv_climb / row.nadal_lv - 1.0 < 1e-3


def test_climb_lv_lies_clearly_above_nadal_at_small_angle_of_attack(table):
    small = table[table.angle_of_attack_mrad == 1.0]
    # at 1 mrad the creep force is far from saturated (F / mu N about 0.5-0.7): L/V at least 20 %
    # above Nadal (observed 28-32 %)
    assert (small.creep_force_ratio < 0.8).all()
    assert (small.lv_over_nadal > 1.2).all()


def test_no_friction_gives_tan_of_the_flange_angle():
    r = flange_climb_lv(0.005, 0.0)
    # no tangential force: L/V = tan(delta) exactly, up to the round-off of sin/cos
    assert r.lv_climb == pytest.approx(math.tan(r.contact_angle_rad), rel=1e-13)
    assert r.nadal_lv == pytest.approx(math.tan(r.contact_angle_rad), rel=1e-13)


def test_wheel_is_in_equilibrium_under_its_load():
    r = flange_climb_lv(0.005, 0.4, load_N=60e3)
    d, N, F = r.contact_angle_rad, r.normal_force_N, r.creep_force_lateral_N
    # the fixed point of V = N cos d + F sin d is converged to 1e-13 relative
    assert N * math.cos(d) + F * math.sin(d) == pytest.approx(60e3, rel=1e-10)
    assert r.lv_climb == pytest.approx((N * math.sin(d) - F * math.cos(d)) / 60e3, rel=1e-10)
    assert r.creep_force_longitudinal_N == pytest.approx(0.0, abs=1e-6 * N)  # wheel free to rotate
    # lateral creepage from the yaw: -(Omega r / V) sin(psi) / cos(d), Omega r / V = 1 - xi_x
    expected = -(1.0 - r.creepage_longitudinal) * math.tan(0.005) / math.cos(d)
    assert r.creepage_lateral == pytest.approx(expected, rel=1e-12)  # same formula, round-off only


def test_angle_of_attack_sign_decides_whether_friction_helps_the_climb():
    t = math.tan(flange_climb_lv(0.005, 0.3).contact_angle_rad)
    up = flange_climb_lv(0.010, 0.3)
    down = flange_climb_lv(-0.010, 0.3)
    # toward the rail the wheel slips down the flange, friction pushes it up: L/V below tan(d);
    # away from the rail the creep force points down the flange: L/V above tan(d)
    assert up.creep_force_lateral_N > 0.0 and up.lv_climb < t
    assert down.creep_force_lateral_N < 0.0 and down.lv_climb > t


def test_polach_approaches_nadal_only_as_its_combined_creepage_allows():
    # Polach's lateral force at full sliding is the share xi_y / (xi_y + phi a) of mu N (his s_yC);
    # at the long, spinning flange contact that share is 0.63 at 20 mrad and 0.90 at 100 mrad
    prev = math.inf
    for aoa in (0.002, 0.02, 0.05, 0.1):
        r = flange_climb_lv(aoa, 0.4, creep_model="polach")
        share = abs(r.creepage_lateral) / (abs(r.creepage_lateral) + abs(r.spin_1_m) * r.semi_axis_a_m)
        assert r.lv_climb >= r.nadal_lv and r.lv_climb < prev
        prev = r.lv_climb
        if aoa >= 0.02:
            # Polach's F -> mu N (1 - 4/(3 pi eps^3)) and his spin term decays as eps_M^-3: both < 1 %
            assert r.creep_force_ratio == pytest.approx(share, abs=0.01)
    # Shen-Hedrick-Elkins saturates on the spin alone: Nadal's value already at 1 mrad
    she = flange_climb_lv(0.001, 0.4, creep_model="shen_hedrick_elkins")
    assert she.lv_climb == pytest.approx(she.nadal_lv, rel=1e-12)  # F = mu N exactly, round-off only


def test_nadal_value_uses_the_geometry_angle():
    r = flange_climb_lv(0.02, 0.36)
    # the contact layer writes Nadal's formula out (criteria is a higher layer): the same value,
    # up to numpy's and math's tan differing in the last bit
    assert r.nadal_lv == pytest.approx(nadal_limit(r.contact_angle_rad, 0.36), rel=1e-15)
    assert r.nadal_lv == pytest.approx(1.20, abs=0.005)  # the EN 14363 twist-test value, 70 deg and mu 0.36


@pytest.mark.parametrize("kwargs,name", [
    (dict(angle_of_attack_rad=0.005, friction=-0.1), "friction"),
    (dict(angle_of_attack_rad=0.5, friction=0.3), "angle_of_attack_rad"),
    (dict(angle_of_attack_rad=0.005, friction=0.3, creep_model="kalker_linear"), "creep_model"),
    (dict(angle_of_attack_rad=0.005, friction=0.3, load_N=0.0), "load_N"),
])
def test_bad_input_names_the_parameter(kwargs, name):
    with pytest.raises(ParameterError, match=f"'{name}'"):
        flange_climb_lv(**kwargs)
