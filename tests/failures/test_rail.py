"""High rail failure: the per-rail contact factor of the wheel-rail element, and the s-events per wheelset."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.failures import HighRailFailure
from workbench.solve import evaluate, run
from workbench.solve.elements.wheel_rail import WR_RAIL_OFF as RAIL_OFF
from workbench.track import Alignment, RailSetup, Tangent
from workbench.vehicle import load_vehicle
from workbench.vehicle.assemble import build_vehicle, vehicle_channels

VEHICLE = "x2000_power_car"
SPEED = 20.0   # [m/s]
S0 = 20.0      # [m] vehicle centre


@pytest.fixture(scope="module")
def tangent():
    tpl = load_vehicle(VEHICLE)
    return tpl, Alignment([Tangent(500.0)], rails=RailSetup(gauge=tpl.geometry.track_gauge))


def test_removed_rail_factor_scales_that_rails_contact_force_only(tangent):
    tpl, track = tangent
    system, names = build_vehicle(tpl, track, s0=S0, speed=SPEED)
    base = evaluate(system)
    row = system.elements[names.wheel_rail[0]].row
    system.arrays.wr_f[row, RAIL_OFF] = 0.25   # three quarters of the left rail's contact remain
    scaled = evaluate(system)
    system.arrays.wr_f[row, RAIL_OFF] = 1.0    # no left rail
    gone = evaluate(system)
    system.arrays.wr_f[row, RAIL_OFF] = 0.0
    wr = names.wheel_rail[0]
    for q in ("Q_N", "Y_N", "X_N"):
        # the whole contact force of that rail is multiplied by (1 - value), to round-off; the other rail
        # and the other wheelsets are untouched (same state, same evaluation otherwise)
        assert scaled.outputs[f"{wr}_left_{q}"] == pytest.approx(0.75 * base.outputs[f"{wr}_left_{q}"], rel=1e-12,
                                                               abs=1e-9)
        assert gone.outputs[f"{wr}_left_{q}"] == 0.0
        assert scaled.outputs[f"{wr}_right_{q}"] == base.outputs[f"{wr}_right_{q}"]
        assert gone.outputs[f"{names.wheel_rail[1]}_left_{q}"] == base.outputs[f"{names.wheel_rail[1]}_left_{q}"]
    assert base.outputs[f"{wr}_left_Q_N"] > 0.0
    # the elastic energy of the removed contact goes with it: less stored energy without the rail
    assert gone.elastic_energy_J < base.elastic_energy_J


def test_each_wheelset_loses_the_rail_when_it_passes_the_failure(tangent):
    tpl, track = tangent
    builder, names = build_vehicle(tpl, track, s0=S0, speed=SPEED, build=False)
    s_fail = S0 + 5.9375 + 0.5     # 0.5 m ahead of wheelset 1 (a + w = 5.9375 m ahead of the centre)
    info = HighRailFailure(s_start=s_fail, rail="left").apply(builder, names)
    system = builder.build()
    t_end = 0.05                    # wheelset 1 passes at 25 ms; the others are metres behind
    res = run(system, t_end, output_rate_hz=2000.0)
    ch = vehicle_channels(res.channels, names)
    fired = res.summary["events_s"]
    assert fired[info["events"][0]] == pytest.approx(0.5 / SPEED, rel=1e-3)   # coasting: speed ~ constant
    assert all(fired[e] is None for e in info["events"][1:])                 # not reached yet
    t = ch["time_s"].to_numpy()
    # samples after the firing time show the rail gone, those at or before it the rail (a sample at an event
    # time shows the state just before the event)
    after = t > fired[info["events"][0]]
    assert np.all(ch["wheel_11_Q_N"][after] == 0.0) and np.all(ch["wheel_11_Q_N"][~after] > 0.0)
    assert np.all(ch["wheel_12_Q_N"] > 0.0) and np.all(ch["wheel_21_Q_N"] > 0.0)
