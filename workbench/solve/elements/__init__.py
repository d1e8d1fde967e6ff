"""Force element types of the engine: one module per type, each owning its whole contract.

A module ``elements/<type>.py`` holds

* ``TYPE``: its :class:`~workbench.solve.element_type.ElementType` (named int and
  float columns, outputs with units, internal states, event parameters, the
  extra arguments of ``evaluate``, the System arrays and run scratch it adds);
* ``evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, ...)``: the
  compiled loop over its rows (contract in :mod:`..element_type`);
* ``add(builder, name, ...)``: the public adder, which fills a row through the
  builder's public API (``new_row`` / ``append_row``); ``SystemBuilder`` mounts
  it as ``add_<type>``.

:data:`ELEMENT_TYPES` lists the types in evaluation order; the engine's
dispatch (``SystemArrays``, ``Work``, the element loop of the right-hand side,
the energy sums, the accepted-step hooks) is generated from it into
``solve/generated/dispatch.py`` (``python -m derivations dispatch``, drift
checked by ``python -m derivations --check``). Adding an element type is its
module plus one entry here, then regenerating. Friction comes last because it
may read another element's force from ``eout``.
"""

from __future__ import annotations

from . import (anti_roll_bar, buffer_pair, bumpstop, centre_coupler, drawbar, friction, obstacle,
               overturning_coupler, screw_coupler, series_spring_damper, spring_damper, traction_rod, wheel_rail)

SPRING_DAMPER = spring_damper.TYPE
BUMPSTOP = bumpstop.TYPE
SERIES_SPRING_DAMPER = series_spring_damper.TYPE
ANTI_ROLL_BAR = anti_roll_bar.TYPE
TRACTION_ROD = traction_rod.TYPE
WHEEL_RAIL = wheel_rail.TYPE
SCREW_COUPLER = screw_coupler.TYPE
BUFFER_PAIR = buffer_pair.TYPE
OVERTURNING_COUPLER = overturning_coupler.TYPE
CENTRE_COUPLER = centre_coupler.TYPE
DRAWBAR = drawbar.TYPE
OBSTACLE = obstacle.TYPE
FRICTION = friction.TYPE

#: element types in evaluation order (the order of the generated element loop)
ELEMENT_TYPES = (SPRING_DAMPER, BUMPSTOP, SERIES_SPRING_DAMPER, ANTI_ROLL_BAR, TRACTION_ROD, WHEEL_RAIL,
                 SCREW_COUPLER, BUFFER_PAIR, OVERTURNING_COUPLER, CENTRE_COUPLER, DRAWBAR, OBSTACLE, FRICTION)
