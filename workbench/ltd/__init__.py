"""Longitudinal train dynamics: one longitudinal DOF per vehicle (freight paper, eqs. 2-5).

    load_train / load_scenario      data/<study>/train.toml, scenario.toml -> Train, BrakingCase
    Train.from_vehicles             make-up from VehicleType records and the coupling behind each
    pack_couplings                  the couplings in front of and behind a drawbar-coupled pack
    DraftGearCurve, series          hysteresis curves of eq. (5); two gears in series as one pair
    simulate                        compiled ROS2 (or RK4) -> LtdResult (frame: time_s, speed_m_s, coupler_<i>_force_N)
    stable_time_step                the step for the gear stiffness and the blend damping of eq. (5)

The freight 3-pack braking study built on it (sec. 4.1, Fig. 12) is
:mod:`workbench.studies.freight_3pack_braking`.

Coupling i joins vehicles i and i + 1 (from the front, 1-based); its force is
> 0 in tension and < 0 in compression.
"""

from .curves import DraftGearCurve, SpeedCurve, series
from .data import BrakingCase, LtdDataError, load_scenario, load_train
from .integrate import LtdResult, simulate, stable_time_step
from .model import Controls, Coupling, CouplingType, DavisResistance, Route, Train, VehicleType, pack_couplings

__all__ = [
    "DraftGearCurve", "SpeedCurve", "series", "LtdDataError", "BrakingCase", "load_scenario", "load_train",
    "LtdResult", "simulate", "stable_time_step", "Controls", "Coupling", "CouplingType", "DavisResistance",
    "Route", "Train", "VehicleType", "pack_couplings",
]
