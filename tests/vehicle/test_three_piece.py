"""The C80 wagon on K6 three-piece bogies built on the engine: statics, wedge friction law, a curve run."""

from __future__ import annotations

import math

import numpy as np
import pytest

from workbench.solve import run
from workbench.track import Alignment, Curve, RailSetup, Tangent, Transition
from workbench.vehicle import load_vehicle
from workbench.vehicle.assemble import vehicle_channels
from workbench.vehicle.setup import RunSetup
from workbench.vehicle.three_piece import build_three_piece

WHEELS = [f"{k}{s}" for k in range(1, 5) for s in (1, 2)]


def _tangent_run(case):
    tpl = load_vehicle("c80_gondola_k6", case)
    track = Alignment([Tangent(2000.0)], rails=RailSetup(gauge=tpl.geometry.track_gauge))
    builder, names = build_three_piece(tpl, track, RunSetup(speed=20.0), s0=50.0, load_case=case)
    system = builder.build()
    return tpl, system, names, vehicle_channels(run(system, 2.0, output_rate_hz=50.0).channels, names)


@pytest.mark.parametrize("case", ["tare", "laden"])
def test_three_piece_wagon_rests_on_tangent_track_with_its_static_wheel_loads(case):
    tpl, system, names, ch = _tangent_run(case)
    bodies = (names.carbody,) + names.bolsters + names.side_frames + names.wheelsets
    assert len(bodies) == 11 and system.n_bodies == 11   # carbody, 2 bolsters, 4 side frames, 4 wheelsets
    Q0 = tpl.static_wheel_load()
    for w in WHEELS:
        q = ch[f"wheel_{w}_Q_N"].to_numpy()
        # issue 4: within 1 % of the template's static load, at every sample
        assert np.max(np.abs(q / Q0 - 1.0)) < 0.01, w
    for body in bodies:
        # no drift over 2 s: within 10 um of the start (a tenth of the Hertz approach)
        for c in ("y_m", "z_m"):
            x = ch[f"{body}_{c}"].to_numpy()
            assert np.max(np.abs(x - x[0])) < 1e-5, (body, c)


def test_laden_spring_nest_compression_is_the_templates_45_mm():
    tpl, _, names, ch = _tangent_run("laden")
    for group in names.spring_groups:
        c = -ch[f"{group}_deflection_z_m"].to_numpy()
        # the template's curve is built for 45 mm laden (data/vehicles/README.md, derivation with g = 9.81;
        # the engine uses 9.80665: 0.004 mm); 0.1 mm allows that and the 2 s of settling (measured < 1 um)
        assert np.max(np.abs(c - 0.045)) < 1e-4, group


def _curve_run():
    tpl = load_vehicle("c80_gondola_k6", "laden")
    radius, cant = 800.0, 0.06
    track = Alignment([Tangent(30.0), Transition.between_radii(40.0, math.inf, radius, 0.0, cant),
                       Curve(500.0, radius, cant)], rails=RailSetup(gauge=tpl.geometry.track_gauge))
    builder, names = build_three_piece(tpl, track, RunSetup(speed=20.0), s0=20.0)
    system = builder.build()
    return tpl, names, vehicle_channels(run(system, 3.0, output_rate_hz=200.0).channels, names)


@pytest.fixture(scope="module")
def curve_run():
    return _curve_run()


def test_mild_curve_run_completes_without_divergence(curve_run):
    tpl, names, ch = curve_run
    # the run reaches 3 s (a divergence raises) with every wheel loaded and the wheelsets near the centre
    assert ch.time_s.iloc[-1] == pytest.approx(3.0)
    Q0 = tpl.static_wheel_load()
    for w in WHEELS:
        q = ch[f"wheel_{w}_Q_N"].to_numpy()
        # 20 m/s on R 800 m, 60 mm cant is near balance (a_nc ~ 0.11 m/s^2): loads stay within +-30 %
        assert np.all(np.isfinite(q)) and np.min(q) > 0.7 * Q0 and np.max(q) < 1.3 * Q0, w
    for k in range(1, 5):
        # no flange climb: the leading wheelsets run in flange contact (measured 10.5 mm, the flangeway is
        # ~10 mm) but stay far from the LM tread's 54 mm derailment limit (freight paper sec. 4.2.2)
        assert np.max(np.abs(ch[f"wheelset_{k}_lateral_m"])) < 0.02


def test_wedge_friction_never_exceeds_mu_times_its_normal_force(curve_run):
    tpl, names, ch = curve_run
    mu = tpl.wedge.friction_column
    worked = 0.0
    for wedge in names.wedges:
        f = np.hypot(ch[f"{wedge}_force_x_N"], ch[f"{wedge}_force_y_N"]).to_numpy()
        n = ch[f"{wedge}_normal_force_N"].to_numpy()
        # normal force follows the wedge spring: N = F_s cot(theta) > 0 laden (about 11 kN per wedge)
        assert np.all(n > 0.0), wedge
        # the Coulomb bound of eq. 6, to round-off
        assert np.all(f <= mu * n * (1.0 + 1e-12) + 1e-9), wedge
        worked = max(worked, float(np.max(f / n)))
    # the curve entry makes the wedges work (the bound is not met trivially by a zero force)
    assert worked > 0.01 * mu
