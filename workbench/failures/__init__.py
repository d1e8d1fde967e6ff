"""Failures and initial states as events on vehicles being built (issue 5, "Failures and initial states").

``AxleJournalFailure``  one axle box loses its journal (KTH X2000 study sec. 2.1.1): primary x/z removed,
                        lateral kept one-sided, failed-interface dampers, axle-tube restrictions with plays,
                        axle-tube friction scaled by mu_a-t
``HighRailFailure``     one rail's contact removed from a position on, for every wheelset passing it
``FastenerFailure``     consecutive failed fasteners: the flexible track's local lateral stiffness drops
``InitialOffsets``      lateral offsets and yaw of bodies in the track frame, applied to a System's state;
``WheelFlangeOnRail``   the KTH WFOR preset (Table 3)

The X2000 Tierp axle-journal-failure check built on them is the study :mod:`workbench.studies.x2000_guidance`.

Usage::

    builder, names = build_vehicle(tpl, track, s0=..., speed=..., build=False)
    AxleJournalFailure(axle=2, side="left", at_time=0.2, play_vertical_m=0.06,
                       play_longitudinal_m=0.05, mu_at=0.1).apply(builder, names, tpl)
    system = builder.build()

Every failure is compiled events (:meth:`workbench.solve.SystemBuilder.add_event`) and elements added
before the build; nothing is special-cased in the engine except the per-rail contact factor of the
wheel-rail element (``rail_removed_left`` / ``rail_removed_right``).
"""

from .axle_journal import AxleJournalFailure
from .fasteners import FastenerFailure
from .initial_state import InitialOffsets, WheelFlangeOnRail
from .rail import HighRailFailure

__all__ = ["AxleJournalFailure", "FastenerFailure", "HighRailFailure", "InitialOffsets", "WheelFlangeOnRail"]
