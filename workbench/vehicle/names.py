"""Names of a built vehicle's bodies and elements, and its wheel-rail channels under the criteria names.

The wheel-rail element ``<prefix>wr<k>`` of wheelset k has outputs
``<prefix>wr<k>_<left|right>_<quantity>``; :func:`vehicle_channels` adds them
under the names of the criteria layer (``<prefix>wheel_<k><1|2>_<quantity>``:
wheel of axle k, 1 left, 2 right; ``<prefix>wheelset_<k>_lateral_m``; see
:mod:`workbench.criteria.channels`) and ``position_m`` (vehicle centre arc length).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import pandas as pd

__all__ = ["VehicleNames", "WHEEL_QUANTITIES", "wheel_channel", "wheel_rail_channel_map", "vehicle_channels"]

#: per-wheel outputs of the wheel-rail element that get a criteria name
WHEEL_QUANTITIES = ("Y_N", "Q_N", "X_N", "contact_angle_rad", "creepage_x", "creepage_y", "spin_1_per_m", "rise_m",
                    "derailed")


@dataclass(frozen=True)
class VehicleNames:
    """Names of the bodies and elements of one built vehicle, and the channel map."""

    carbody: str
    bogies: tuple
    wheelsets: tuple
    wheel_rail: tuple
    channel_map: dict = field(repr=False)
    static_wheel_load_N: float = 0.0
    wheel_radius_m: float = 0.0
    reference_offset_m: float = 0.0     # s of the vehicle centre minus s of wheelset 1 [m]
    contact_table: object = field(default=None, repr=False, compare=False)
    track_pieces: tuple = ()            # block bodies of the flexible track, one per wheelset (rigid: empty)

    def wheel_channel(self, wheel: str, quantity: str) -> str:
        """The criteria channel of ``quantity`` (``WHEEL_QUANTITIES``) of wheel ``wheel`` (``"11"``: axle 1, left).

        KeyError, listing this vehicle's wheels and quantities, for a wheel or quantity it does not have.
        """
        prefix = self.carbody[:-len("carbody")]          # build_vehicle names every body <prefix><part>
        name = wheel_channel(wheel, quantity, prefix)
        if name not in self.channel_map.values():
            head = f"{prefix}wheel_"
            wheels = sorted({v[len(head):].split("_")[0] for v in self.channel_map.values() if v.startswith(head)})
            raise KeyError(f"no channel for wheel {wheel!r}, quantity {quantity!r} of {self.carbody!r}; wheels: "
                           f"{', '.join(wheels)}; quantities: {', '.join(WHEEL_QUANTITIES)}")
        return name


def wheel_channel(wheel: str, quantity: str, prefix: str = "") -> str:
    """Criteria channel name of a wheel's quantity: ``<prefix>wheel_<wheel>_<quantity>`` (wheel ``"11"``: axle 1, left)."""
    return f"{prefix}wheel_{wheel}_{quantity}"


def wheel_rail_channel_map(element: str, axle: int, prefix: str = "") -> dict:
    """Element output name -> criteria channel name for the wheel-rail element ``element`` of axle ``axle`` (1..)."""
    out = {}
    for side, sid in (("left", "1"), ("right", "2")):
        for q in WHEEL_QUANTITIES:
            out[f"{element}_{side}_{q}"] = wheel_channel(f"{axle}{sid}", q, prefix)
    out[f"{element}_lateral_m"] = f"{prefix}wheelset_{axle}_lateral_m"
    return out


def vehicle_channels(channels: pd.DataFrame, names: VehicleNames) -> pd.DataFrame:
    """The run's channels with the wheel-rail outputs also under the criteria names, plus ``position_m``."""
    extra = {new: channels[old] for old, new in names.channel_map.items() if old in channels}
    s_key = f"{names.wheel_rail[0]}_s_m"
    if s_key in channels:
        extra["position_m"] = channels[s_key] + names.reference_offset_m
    return pd.concat([channels, pd.DataFrame(extra, index=channels.index)], axis=1)
