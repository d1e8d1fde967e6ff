"""Track-mounted and vehicle-mounted devices that keep a derailed or overturning vehicle on its path.

A device adds obstacle features (and, where it needs them, candidates) to the post-derailment
contact of :mod:`workbench.contact.obstacles`, with its own parameter set and checks. This layer
may import ``track``, ``contact``, ``fem`` and ``params``; the contact layer never imports it.

Modules: ``guard_rail`` (a guard rail inside the low rail engaging the back of the wheel flange,
after Sun 2018). The DCW containment wall and a guard rail as a beam on fastenings will follow.
"""

from .guard_rail import (GuardRail, GuardRailHertz, GuardRailParameters, GuardRailWheelset, guard_rail_features,
                         guard_rail_hertz_coefficient, guard_rail_push, load_guard_rail_parameters)

__all__ = [
    "GuardRail", "GuardRailHertz", "guard_rail_hertz_coefficient", "guard_rail_features", "GuardRailWheelset",
    "GuardRailParameters", "load_guard_rail_parameters", "guard_rail_push",
]
