"""Vehicle templates: every shipped file loads with sources, masses as the papers state, units, bad input,
quick reference numbers (static loads, rigid overturning speed, uncompensated acceleration)."""

import importlib.util
import math
from dataclasses import fields

import numpy as np
import pytest

from workbench.params import ParameterError, data_path
from workbench.track import alignment
from workbench.vehicle import (
    MULTIPLICITY,
    UNITS,
    TabulatedLaw,
    ThreePieceTemplate,
    VehicleFileError,
    VehicleParameterError,
    VehicleTemplate,
    available_vehicles,
    load_vehicle,
)
from workbench.vehicle import templates

G = 9.80665  # [m/s^2] the loader's default gravity (workbench.track STANDARD_GRAVITY)
SHIPPED = available_vehicles()
ALL_CASES = [(n, c) for n in SHIPPED for c in load_vehicle(n).load_cases]
STRUCTURE = {"name", "bodies", "direction", "per", "sides"}  # fields that are not values with a source


def _variant(tmp_path, name, old, new, *, stem=None):
    """A copy of a shipped template with one unique piece of text replaced."""
    text = data_path("vehicles", name).read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{old!r} must occur once in {name}.toml"
    p = tmp_path / f"{stem or name}.toml"
    p.write_text(text.replace(old, new), encoding="utf-8")
    return p


# --------------------------------------------------------------------------- loading and provenance

def test_the_five_studies_vehicles_are_shipped():
    assert set(SHIPPED) >= {"australian_passenger_car", "x2000_power_car", "x2000_trailer", "etr500_locomotive",
                            "etr500_trailer", "renfe_s120_motor_car", "renfe_s120_trailer",
                            "renfe_s253_locomotive", "renfe_freight_wagon", "c80_gondola_k6"}


@pytest.mark.parametrize("name,case", ALL_CASES)
def test_every_shipped_template_loads_in_every_load_case(name, case):
    t = load_vehicle(name, case)
    assert isinstance(t, ThreePieceTemplate if t.kind == "three_piece" else VehicleTemplate)
    assert t.load_case == case and t.total_mass > 0 and 0 < t.cg_height < 3


@pytest.mark.parametrize("name", SHIPPED)
def test_every_value_has_a_non_empty_source(name):
    t = load_vehicle(name)
    assert all(isinstance(s, str) and s.strip() for s in t.sources.values())
    records = {k: getattr(t, k) for k in ("geometry", "primary", "secondary", "spring_group", "wedge",
                                           "side_bearing", "centre_plate", "cross_bracing")
               if getattr(t, k, None) is not None}
    records.update({"carbody": t.carbody_tare, "wheelset": t.wheelset})
    for body in ("bogie_frame", "bolster", "side_frame"):
        if getattr(t, body, None) is not None:
            records[body] = getattr(t, body)
    records.update({f"dampers.{d.name}": d for d in t.dampers})
    records.update({f"stops.{s.name}": s for s in t.stops})
    for section, record in records.items():
        for f in fields(record):
            if f.name not in STRUCTURE and getattr(record, f.name) is not None:
                key = f"{section}.{f.name}"
                assert t.source(key).strip(), key


@pytest.mark.parametrize("name", SHIPPED)
def test_assumed_lists_exactly_the_values_marked_assumed(name):
    t = load_vehicle(name)
    marked = {k for k, v in t.sources.items() if v.lower().startswith("assumed")}
    assert set(t.assumed()) == marked
    assert all(not v.lower().startswith("assumed") for k, v in t.sources.items() if k not in marked)


def test_source_of_an_unknown_key_lists_the_section():
    t = load_vehicle("australian_passenger_car")
    assert "Table A1" in t.source("secondary.kz")
    with pytest.raises(KeyError, match="secondary.kz"):
        t.source("secondary.kzz")


def test_derived_values_agree_with_their_derivation_script():
    spec = importlib.util.spec_from_file_location("vehicle_derive", data_path("vehicles") / "derive.py")
    derive = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(derive)
    assert derive.check() == []


# --------------------------------------------------------------------------- masses as the papers state them

def test_australian_car_masses_match_table_a1():
    # overturning paper Table A1: tare 61.7 t, loaded (96 seats x 62.5 kg) 67.7 t, crush 71 t,
    # bogie 10.18 t including 2 wheelsets (1.895 t) and the bolster (0.8 t)
    for case, total in (("tare", 61700.0), ("seated", 67700.0), ("crush", 71000.0)):
        assert load_vehicle("australian_passenger_car", case).total_mass == pytest.approx(total, rel=1e-12)
    t = load_vehicle("australian_passenger_car")
    assert t.bogie_frame.mass + 2 * t.wheelset.mass + t.bolster.mass == pytest.approx(10180.0, rel=1e-12)


def test_x2000_masses_match_the_kth_axle_loads():
    # KTH sec. 3.2: axle loads 180 kN (power car) and 131 kN (intermediate car), converted with 9.81 m/s^2
    power = load_vehicle("x2000_power_car")
    # 73 t of the SJ X2 infobox (vehicle_data.csv) against 4 x 180 kN / g = 73.4 t: within 1 %
    assert power.total_mass == pytest.approx(4 * 180e3 / 9.81, rel=0.01)
    assert power.total_mass == pytest.approx(73000.0, abs=1.0)  # the carbody is rounded to 1 kg
    trailer = load_vehicle("x2000_trailer")  # default load case kth_131kN
    assert trailer.total_mass == pytest.approx(4 * 131e3 / 9.81, rel=1e-4)  # payload rounded to 1 kg
    assert load_vehicle("x2000_trailer", "tare").total_mass == pytest.approx(47000.0, rel=1e-12)


@pytest.mark.parametrize("name,carbody,bogie,wheelset", [
    # failed-fasteners paper Table 3 [kg]
    ("renfe_s120_motor_car", 48000, 4000, 1600), ("renfe_s120_trailer", 44500, 4000, 1600),
    ("renfe_s253_locomotive", 40000, 5000, 1800), ("renfe_freight_wagon", 32000, 2100, 1800)])
def test_renfe_masses_are_those_of_table_3(name, carbody, bogie, wheelset):
    t = load_vehicle(name)
    assert (t.carbody.mass, t.bogie_frame.mass, t.wheelset.mass) == (carbody, bogie, wheelset)
    assert t.total_mass == carbody + 2 * bogie + 4 * wheelset


def test_c80_masses_match_table_2():
    # freight paper Table 2: (empty) wagon body 10297 kg, axle load 25 t
    assert load_vehicle("c80_gondola_k6").carbody.mass == 10297.0
    laden = load_vehicle("c80_gondola_k6", "laden")
    assert laden.total_mass == pytest.approx(4 * 25000.0, rel=1e-9)
    assert laden.static_wheel_load() == pytest.approx(25000.0 * G / 2, rel=1e-9)


def test_etr500_locomotive_mass_is_the_public_service_mass():
    # reference pack etr500_and_couplers.md sec. 1.3: E.404.100 service mass 68 t
    assert load_vehicle("etr500_locomotive").total_mass == pytest.approx(68000.0, abs=1.0)


# --------------------------------------------------------------------------- derived helpers

def test_cg_height_and_static_loads_by_hand_for_the_australian_car():
    t = load_vehicle("australian_passenger_car")
    # file values: carbody 41.34 t at 1.75 m, bolsters 2 x 0.8 t at 0.80 m, frames 2 x 5.59 t at 0.61 m,
    # wheelsets 4 x 1.895 t at r0 = 0.46 m
    moment = 41340 * 1.75 + 2 * 800 * 0.80 + 2 * 5590 * 0.61 + 4 * 1895 * 0.46
    assert t.cg_height == pytest.approx(moment / 61700.0, rel=1e-12)
    s = t.static_loads()
    assert s.wheel == pytest.approx(61700.0 * G / 8, rel=1e-12)
    assert s.primary == pytest.approx((41340 + 1600 + 2 * 5590) * G / 8, rel=1e-12)
    assert s.secondary == pytest.approx((41340 + 1600) * G / 4, rel=1e-12)
    assert t.static_deflections()["primary"] == pytest.approx(s.primary / 1067.6e3, rel=1e-12)


def test_rigid_overturning_speed_matches_a_hand_calculation():
    # Hand case: the overturning study's curve R = 200 m, cant h = 140 mm, 2 b0 = 1.500 m (1435 mm gauge).
    # Moment about the high rail with the low-rail wheel load zero: a_y h_cg = a_n b0, with
    # a_y = v^2/R cos(phi) - g sin(phi), a_n = g cos(phi) + v^2/R sin(phi), sin(phi) = h / 2 b0.
    t = load_vehicle("australian_passenger_car")
    R, h, b0, hcg = 200.0, 0.14, 0.75, t.cg_height
    sin_phi = 0.14 / 1.5
    tan_phi = sin_phi / math.sqrt(1 - sin_phi ** 2)  # 0.093743
    v_hand = math.sqrt(R * G * (b0 / hcg + tan_phi) / (1 - tan_phi * b0 / hcg))
    v = t.overturning_speed(R, h)
    assert v == pytest.approx(v_hand, rel=1e-12)
    assert v * 3.6 == pytest.approx(131.5, abs=0.05)  # 36.53 m/s with h_cg = 1.3603 m, by hand
    # the moment balance itself, independently of the closed form
    cos_phi = math.sqrt(1 - sin_phi ** 2)
    a_y = v * v / R * cos_phi - G * sin_phi
    a_n = G * cos_phi + v * v / R * sin_phi
    assert a_y * hcg == pytest.approx(a_n * b0, rel=1e-12)
    # no cant: v^2 = g R b0 / h_cg
    assert t.overturning_speed(R, 0.0) == pytest.approx(math.sqrt(G * R * b0 / hcg), rel=1e-12)
    # small-angle form: tan(phi) ~ h / 2 b0
    s = h / (2 * b0)
    assert t.overturning_speed(R, h, small_angle=True) == pytest.approx(
        math.sqrt(R * G * (b0 / hcg + s) / (1 - s * b0 / hcg)), rel=1e-12)


def test_overturning_speed_is_infinite_when_the_resultant_cannot_pass_the_high_rail():
    t = load_vehicle("australian_passenger_car")
    # tan(phi) >= h_cg / b0 needs sin(phi) ~ 0.88, a cant of ~1.3 m on 1.5 m: the vehicle would fall inwards
    assert t.overturning_speed(200.0, 1.35) == math.inf


def test_uncompensated_acceleration_is_the_track_formula_and_reproduces_table_6():
    # the template reuses workbench.track's function (the one the runs use), it does not duplicate it
    assert templates.uncompensated_lateral_acceleration is alignment.uncompensated_lateral_acceleration
    t = load_vehicle("renfe_s120_motor_car")
    # failed-fasteners paper Eq. (3) with d = 1668 mm and g = 9.81; Table 6 (rounded to 3 digits there)
    for v_kmh, R, h, table_6 in ((200, 2500, 0.160, 0.294), (125, 1000, 0.100, 0.618),
                                 (80, 2500, 0.160, -0.743), (80, 1000, 0.100, -0.09)):
        a = t.uncompensated_acceleration(v_kmh / 3.6, R, h, rail_centre_distance=1.668, gravity=9.81)
        assert a == pytest.approx(table_6, abs=0.0051 if table_6 == -0.09 else 0.00051)  # Table 6 rounding
    # default rail-centre distance: the track layer's value for the template's gauge
    a = t.uncompensated_acceleration(30.0, 1000.0, 0.1)
    assert a == pytest.approx(900.0 / 1000.0 - G * 0.1 / alignment.DEFAULT_RAIL_CENTRE_DISTANCE[1.668], rel=1e-12)


def test_payload_and_bolsters_combine_by_the_parallel_axis_theorem():
    t = load_vehicle("australian_passenger_car", "seated")
    tare, p = t.carbody_tare, t.payload
    assert t.carbody.mass == tare.mass + p.mass
    zc = (tare.mass * tare.cg_height + p.mass * p.cg_height) / t.carbody.mass
    assert t.carbody.cg_height == pytest.approx(zc, rel=1e-12)
    ixx = tare.Ixx + p.Ixx + tare.mass * (tare.cg_height - zc) ** 2 + p.mass * (p.cg_height - zc) ** 2
    assert t.carbody.Ixx == pytest.approx(ixx, rel=1e-12)
    lumped = t.carbody_with_bolsters()
    a, bol = t.geometry.semi_bogie_centre_distance, t.bolster
    assert lumped.mass == pytest.approx(t.carbody.mass + 2 * bol.mass, rel=1e-12)
    zl = (t.carbody.mass * t.carbody.cg_height + 2 * bol.mass * bol.cg_height) / lumped.mass
    izz = t.carbody.Izz + 2 * (bol.Izz + bol.mass * a * a)
    assert lumped.Izz == pytest.approx(izz, rel=1e-12)
    assert lumped.cg_height == pytest.approx(zl, rel=1e-12)


def test_x2000_restriction_counts_match_table_2():
    # KTH Table 2 "Total No. in one vehicle model": elements 1-6 eight each, element 7 four
    power = load_vehicle("x2000_power_car")
    counts = {s.name: s.count for s in power.stops}
    assert [counts[k] for k in ("axle_tube_vertical", "axle_tube_longitudinal", "axlebox_frame_vertical",
                                "axlebox_frame_longitudinal", "brake_shoe_longitudinal",
                                "frame_carbody_vertical", "yaw_damper_end_stop")] == [8, 8, 8, 8, 8, 8, 4]
    trailer = load_vehicle("x2000_trailer")
    assert "brake_shoe_longitudinal" not in {s.name for s in trailer.stops}  # "without element 5", sec. 2.2.1
    assert power.stop("axle_tube_vertical").clearance == pytest.approx(0.050)  # sec. 2.1.1, gear side


def test_stop_force_has_free_play_and_acts_on_its_sides_only():
    t = load_vehicle("australian_passenger_car")
    bump = t.stop("primary_vertical")  # 30 mm, 80 MN/m, closing when the frame comes down (d < 0)
    assert bump.force(np.array([-0.02, -0.035, 0.035])) == pytest.approx([0.0, -80e6 * 0.005, 0.0])
    lateral = t.stop("secondary_lateral")  # curve: 0 to 40 mm, 10 kN at 50 mm, both sides
    assert lateral.force(np.array([0.03, 0.045, -0.045])) == pytest.approx([0.0, 5e3, -5e3])
    assert MULTIPLICITY[lateral.per] == lateral.count == 2


def test_damper_curve_is_odd_and_keeps_its_last_slope():
    d = load_vehicle("australian_passenger_car").damper("secondary_vertical")
    # Table A1: 533 kN s/m below 0.025 m/s, 26.7 kN s/m above
    assert d.force(0.01) == pytest.approx(5330.0)
    assert d.force(-0.01) == pytest.approx(-5330.0)
    assert d.force(2.0) == pytest.approx(13325.0 + 26.7e3 * 1.975)
    yaw = load_vehicle("x2000_trailer").damper("yaw")
    assert yaw.force(1.0) == pytest.approx(10e3)  # blow-off limit
    assert yaw.count == 4


def test_three_piece_spring_nest_is_two_stage_and_does_not_pull():
    t = load_vehicle("c80_gondola_k6", "laden")
    k1 = t.spring_nest_force(0.01) / 0.01
    k2 = (t.spring_nest_force(0.06) - t.spring_nest_force(0.04)) / 0.02
    assert k1 == pytest.approx(2.233e6, rel=1e-3)  # Table 2 vertical per side (reconstructed), empty stage
    assert k2 > 3 * k1
    assert t.spring_nest_force(-0.01) == 0.0
    assert t.static_deflections()["secondary"] == pytest.approx(0.045, abs=5e-4)  # design choice, README


# --------------------------------------------------------------------------- units

def test_unit_table_maps_each_dimension_to_si():
    for unit, (factor, dim) in UNITS.items():
        assert factor > 0 and dim in templates.SI_UNIT
    for dim, si in templates.SI_UNIT.items():
        assert UNITS[si] == (1.0, dim)


@pytest.mark.parametrize("old,new,key,expected", [
    ('kz = { value = 1067.6, unit = "N/mm"', 'kz = { value = 1.0676, unit = "MN/m"', "kz", 1.0676e6),
    ('kz = { value = 1067.6, unit = "N/mm"', 'kz = { value = 1067.6, unit = "kN/m"', "kz", 1.0676e6),
    ('kz = { value = 1067.6, unit = "N/mm"', 'kz = { value = 1.0676, unit = "kN/mm"', "kz", 1.0676e6),
    ('kz = { value = 1067.6, unit = "N/mm"', 'kz = { value = 1067600, unit = "N/m"', "kz", 1.0676e6),
    ('height = { value = 460, unit = "mm", source = "assumed: at axle-centre height (wheel radius)" }',
     'height = { value = 0.46, unit = "m", source = "assumed: at axle-centre height (wheel radius)" }',
     "height", 0.46),
])
def test_units_are_converted_to_si(tmp_path, old, new, key, expected):
    t = load_vehicle(_variant(tmp_path, "australian_passenger_car", old, new))
    assert getattr(t.primary, key) == pytest.approx(expected, rel=1e-12)


def test_mass_inertia_damping_angle_force_and_velocity_units(tmp_path):
    t = load_vehicle("australian_passenger_car")
    assert t.carbody_tare.mass == pytest.approx(41340.0)  # "t"
    assert t.bogie_frame.Ixx == 3370.0  # "kg m^2"
    assert t.damper("yaw").damping == pytest.approx(250e3)  # "kN s/m"
    assert t.damper("yaw").force_limit == pytest.approx(10e3)  # "kN"
    assert t.secondary.anti_roll_stiffness == pytest.approx(1.5e6)  # "MN m/rad"
    c80 = load_vehicle("c80_gondola_k6")
    assert c80.wedge.angle == pytest.approx(math.pi / 4)  # "deg"
    assert c80.side_bearing.preload == pytest.approx(19.8e3)  # "kN"
    p = _variant(tmp_path, "c80_gondola_k6", 'regularisation_velocity = { value = 0.01, unit = "m/s"',
                 'regularisation_velocity = { value = 36, unit = "km/h"')
    assert load_vehicle(p).wedge.regularisation_velocity == pytest.approx(10.0)
    p = _variant(tmp_path, "c80_gondola_k6", 'angle = { value = 45, unit = "deg"',
                 'angle = { value = 0.7853981633974483, unit = "rad"', stem="c80_rad")
    assert load_vehicle(p).wedge.angle == pytest.approx(math.pi / 4, rel=1e-15)


# --------------------------------------------------------------------------- bad input

def test_unknown_vehicle_lists_the_known_ones():
    with pytest.raises(VehicleFileError, match="unknown vehicle 'x3000'.*x2000_power_car"):
        load_vehicle("x3000")
    with pytest.raises(VehicleFileError, match="does not exist"):
        load_vehicle("/no/such/vehicle.toml")


def test_missing_key_names_file_and_key(tmp_path):
    p = _variant(tmp_path, "australian_passenger_car",
                 'kz = { value = 350, unit = "N/mm", source = "overturning paper Table A1: est. secondary '
                 'suspension stiffness (2 per bogie) 350 N/mm" }\n', "")
    with pytest.raises(VehicleFileError, match=r"australian_passenger_car\.toml', \[secondary\] kz: missing"):
        load_vehicle(p)


def test_unknown_unit_names_file_key_and_unit(tmp_path):
    p = _variant(tmp_path, "australian_passenger_car", 'kz = { value = 1067.6, unit = "N/mm"',
                 'kz = { value = 1067.6, unit = "N/mmm"')
    with pytest.raises(VehicleFileError, match=r"australian_passenger_car\.toml', \[primary\] kz: unit 'N/mmm' is not known"):
        load_vehicle(p)


def test_unit_of_the_wrong_kind_is_refused(tmp_path):
    p = _variant(tmp_path, "australian_passenger_car", 'mass = { value = 1.895, unit = "t"',
                 'mass = { value = 1.895, unit = "m"')
    with pytest.raises(VehicleFileError, match=r"\[wheelset\] mass: unit 'm' is a length, but this key is a mass"):
        load_vehicle(p)


def test_negative_mass_names_the_parameter_and_the_file(tmp_path):
    p = _variant(tmp_path, "australian_passenger_car", 'mass = { value = 41.34, unit = "t"',
                 'mass = { value = -41.34, unit = "t"')
    with pytest.raises(ParameterError, match=r"australian_passenger_car\.toml.*'carbody\.mass' = -41340.0 kg.*> 0"):
        load_vehicle(p)


def test_zero_inertia_is_refused(tmp_path):
    p = _variant(tmp_path, "x2000_power_car", 'Ixx = { value = 1140, unit = "kg m^2", source = "assumed: '
                 'Manchester', 'Ixx = { value = 0, unit = "kg m^2", source = "assumed: Manchester')
    with pytest.raises(VehicleParameterError, match=r"'wheelset\.Ixx' = 0.0 kg m\^2"):
        load_vehicle(p)


def test_non_monotonic_curve_names_the_curve(tmp_path):
    p = _variant(tmp_path, "australian_passenger_car", "velocity = [0.0, 0.025, 1.0]",
                 "velocity = [0.0, 0.025, 0.02]")
    with pytest.raises(ParameterError, match=r"dampers\.secondary_vertical\.force_velocity\.velocity.*strictly "
                                             r"increasing"):
        load_vehicle(p)


def test_curve_with_unequal_lengths_is_refused(tmp_path):
    p = _variant(tmp_path, "australian_passenger_car", "force = [0.0, 13.325, 39.3575]", "force = [0.0, 13.325]")
    with pytest.raises(ParameterError, match="as many points"):
        load_vehicle(p)


def test_missing_source_and_unknown_key_are_refused(tmp_path):
    p = _variant(tmp_path, "australian_passenger_car",
                 'cg_height = { value = 0.61, unit = "m", source = "assumed: wheel radius + 0.15 m (frame above '
                 'axle level)" }', 'cg_height = { value = 0.61, unit = "m" }')
    with pytest.raises(VehicleFileError, match=r"\[bogie_frame\] cg_height: missing 'source'"):
        load_vehicle(p)
    p = _variant(tmp_path, "australian_passenger_car", "[secondary]\nkx", "[secondary]\nkxx = { value = 1, "
                 'unit = "N/m", source = "typo" }\nkx', stem="typo")
    with pytest.raises(VehicleFileError, match=r"\[secondary\] kxx: not a key of \[secondary\]"):
        load_vehicle(p)


def test_unknown_load_case_lists_the_known_ones():
    with pytest.raises(VehicleFileError, match="'full'.*'tare', 'seated', 'crush'"):
        load_vehicle("australian_passenger_car", "full")


def test_stop_needs_clearance_and_stiffness_or_a_curve(tmp_path):
    p = _variant(tmp_path, "australian_passenger_car",
                 'clearance = { value = 10, unit = "mm", source = "assumed: typical axle-box lateral play" }\n', "")
    with pytest.raises(VehicleFileError, match=r"stops\.primary_lateral.*either 'clearance' and 'stiffness'"):
        load_vehicle(p)


def test_curve_record_validates_its_points():
    with pytest.raises(ParameterError, match="finite"):
        TabulatedLaw((0.0, math.inf), (0.0, 1.0), "velocity", "force", "odd", "test")
    with pytest.raises(ParameterError, match="starting at"):
        TabulatedLaw((0.01, 0.02), (0.0, 1.0), "velocity", "force", "odd", "test")
    with pytest.raises(ParameterError, match="source"):
        TabulatedLaw((0.0, 1.0), (0.0, 1.0), "velocity", "force", "odd", "  ")
    c = TabulatedLaw((-1.0, 0.0, 2.0), (-2.0, 0.0, 1.0), "deflection", "force", "none", "test")
    assert c(np.array([-2.0, 1.0, 4.0])) == pytest.approx([-4.0, 0.5, 2.0])
