"""Shared checks of the failure events: triggers, positions on the track, the vehicle's element names."""

from __future__ import annotations

from .. import params as _p
from ..solve import SystemBuilder
from ..vehicle.names import VehicleNames
from ..vehicle.templates import VehicleTemplate

SIDES = {"left": ("1", 1.0), "right": ("2", -1.0)}   # side -> (name suffix of build_vehicle, sign of y)


def check_target(builder, names, template=None) -> None:
    """The failure is applied to a vehicle being built: a SystemBuilder and its VehicleNames (and template)."""
    if not isinstance(builder, SystemBuilder):
        raise _p.ParameterError("builder", type(builder).__name__,
                                "a SystemBuilder (build_vehicle(..., build=False) returns it)")
    if not isinstance(names, VehicleNames):
        raise _p.ParameterError("names", type(names).__name__, "the VehicleNames of build_vehicle")
    if template is not None and not isinstance(template, VehicleTemplate):
        raise _p.ParameterError("template", type(template).__name__,
                                "the VehicleTemplate the vehicle was built from (conventional vehicle)")


def check_s(what: str, s, alignment) -> float:
    """An arc length [m] on the alignment, 0 <= s <= its length (beyond the end the track is not defined)."""
    s = _p.finite(what, s, "m")
    if not 0.0 <= s <= alignment.length:
        raise _p.ParameterError(what, s, f"on the track: 0 <= s <= {alignment.length:g} (the track end)", "m")
    return s


def check_trigger(at_time, at_s):
    """Exactly one of a time [s] (>= 0) or a track position [m]; returns (time, s) with the other None."""
    given = [k for k, v in (("at_time", at_time), ("at_s", at_s)) if v is not None]
    if len(given) != 1:
        raise _p.ParameterError("trigger", given, "exactly one of at_time [s] or at_s [m]")
    if at_time is not None:
        return _p.non_negative("at_time", at_time, "s"), None
    return None, _p.finite("at_s", at_s, "m")


def side(value: str):
    """(build_vehicle suffix, sign of y) of a side name."""
    _p.choice("side", value, tuple(SIDES))
    return SIDES[value]


def axle_index(axle, names) -> int:
    """Zero-based wheelset index of ``axle`` (1 = leading wheelset), checked against the vehicle."""
    n = len(names.wheelsets)
    if isinstance(axle, bool) or not isinstance(axle, int) or not 1 <= axle <= n:
        raise _p.ParameterError("axle", axle, f"an integer 1 .. {n} (1 = leading wheelset of {names.carbody!r})")
    return axle - 1


def prefix_of(names) -> str:
    """Name prefix the vehicle was built with (its carbody is ``<prefix>carbody``)."""
    return names.carbody[:-len("carbody")]


def initial_s(builder, body: str) -> float:
    """Arc length [m] of a body's initial CoM projected on the builder's alignment."""
    r0, _q0 = builder.initial_pose(body)
    s, _offset = builder.alignment.project(float(r0[0]), float(r0[1]))
    return float(s)

