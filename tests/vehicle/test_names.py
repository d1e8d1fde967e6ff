"""Names of a built vehicle and of a trainset: the wheel channels under the criteria names."""

import pytest

from workbench.track import Alignment, RailSetup, Tangent
from workbench.vehicle import load_vehicle
from workbench.vehicle.assemble import build_vehicle
from workbench.vehicle.names import WHEEL_QUANTITIES, wheel_channel
from workbench.vehicle.trainset import build_trainset


def test_a_vehicles_wheel_channel_is_in_its_channel_map_and_others_are_refused():
    tpl = load_vehicle("x2000_power_car")
    track = Alignment([Tangent(100.0)], rails=RailSetup(gauge=tpl.geometry.track_gauge))
    _b, names = build_vehicle(tpl, track, s0=50.0, speed=10.0, prefix="lead_", build=False)
    assert names.wheel_channel("21", "Q_N") == "lead_wheel_21_Q_N" == wheel_channel("21", "Q_N", "lead_")
    assert {names.wheel_channel(f"{k}{s}", q) for k in range(1, 5) for s in (1, 2) for q in WHEEL_QUANTITIES} <= \
        set(names.channel_map.values())
    with pytest.raises(KeyError, match="wheels: 11, 12, 21"):
        names.wheel_channel("51", "Q_N")
    with pytest.raises(KeyError, match="quantities: Y_N"):
        names.wheel_channel("11", "force_N")


def test_a_trainsets_wheel_channel_by_vehicle_index_or_name():
    _b, names = build_trainset("etr500_pair", Alignment([Tangent(400.0)]), s0=100.0, speed=20.0, build=False)
    rear = names.vehicle_names[1]
    assert names.wheel_channel(1, "11", "rise_m") == names.wheel_channel(rear, "11", "rise_m") == \
        f"{rear}_wheel_11_rise_m"
    assert names.wheel_channel(1, "11", "rise_m") in names.channel_map.values()
    with pytest.raises(KeyError, match="no vehicle"):
        names.wheel_channel(2, "11", "rise_m")
    with pytest.raises(KeyError, match="no vehicle"):
        names.wheel_channel("tender", "11", "rise_m")
