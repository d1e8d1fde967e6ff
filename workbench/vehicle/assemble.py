"""One vehicle on a track as a System: the entry point that picks the assembly for the template.

::

    system, names = build_vehicle(template, alignment, RunSetup(speed=30.0), s0=50.0)
    system, names = build_vehicle(template, alignment, s0=50.0, speed=30.0)        # the same, from keywords
    ch = vehicle_channels(run(system, 2.0).channels, names)                          # criteria channel names

:func:`build_vehicle` dispatches on the template type:
:class:`~workbench.vehicle.templates.VehicleTemplate` to
:func:`workbench.vehicle.conventional.build_conventional` (two bogies, four
wheelsets, rigid or flexible track, articulated ends) and
:class:`~workbench.vehicle.templates.ThreePieceTemplate` to
:func:`workbench.vehicle.three_piece.build_three_piece` (rigid track), both
placed by :mod:`workbench.vehicle.placement`; with
``RunSetup.post_derailment`` it adds
:func:`workbench.vehicle.derailment.add_post_derailment_contact`. The run
set-up (:class:`~workbench.vehicle.setup.RunSetup`) is one record for the
whole run; a trainset hands the same record to every vehicle.

The names other modules have imported from here stay importable: the
contact-table settings (``TABLE_SHIFT``, ``TABLE_ROLL``, ``CONTACT_RANGES``,
``contact_table_for``, ``CONTACT_DAMPING``, ``MIN_CREEP_SPEED``) and the names
record (``VehicleNames``, ``vehicle_channels``).
"""

from __future__ import annotations

from .. import params as _p
from ..solve import SystemBuilder
from .conventional import build_conventional
from .derailment import add_post_derailment_contact
from .names import VehicleNames, vehicle_channels
from .placement import CONTACT_DAMPING, MIN_CREEP_SPEED, TABLE_ROLL, TABLE_SHIFT, contact_table_for
from .setup import CONTACT_RANGES, TRACKS, RunSetup
from .templates import ThreePieceTemplate, VehicleTemplate
from .three_piece import build_three_piece

__all__ = [
    "build_vehicle", "RunSetup", "VehicleNames", "vehicle_channels", "contact_table_for", "CONTACT_RANGES",
    "TRACKS", "TABLE_SHIFT", "TABLE_ROLL", "CONTACT_DAMPING", "MIN_CREEP_SPEED",
]


def build_vehicle(template, alignment, setup: RunSetup | None = None, *, s0: float,
                  builder: SystemBuilder | None = None, prefix: str = "", build: bool = True,
                  ends=("bogie", "bogie"), end_loads=(0.0, 0.0), **run):
    """One vehicle at its static position on the track, running at the set-up's speed.

    Parameters
    ----------
    template : VehicleTemplate or ThreePieceTemplate
        From :func:`workbench.vehicle.load_vehicle`.
    alignment : Alignment
        The track; its ``rails`` give gauge (the template's) and rail inclination.
    setup : RunSetup, optional
        The run set-up; or give its fields as keywords (``speed=...``, ``friction=...``, ``track=...``,
        ...: ``**run``), which make the same record. Not both.
    s0 : float
        Arc length of the vehicle centre [m]; the whole vehicle must lie on s >= 0.
    builder : SystemBuilder, optional
        Add to this builder (several vehicles); default a new one on ``alignment``.
    prefix : str
        Prefix of every body and element name (several vehicles).
    build : bool
        Return the built System (default) or the builder.
    ends, end_loads
        One carbody of an articulated section (:mod:`workbench.vehicle.articulated`): an end
        ``"supported"`` gets no bogie, wheelsets, secondary suspension or bogie-carbody elements (the
        caller holds it by an articulation joint on the neighbour); ``end_loads[e]`` [N] is the vertical
        load a carrying end passes on to its bogie from the neighbour's supported end
        (:mod:`workbench.vehicle.conventional`). Defaults: the conventional vehicle. Three-piece
        wagons have no articulated ends.
    **run
        Fields of :class:`RunSetup`, when ``setup`` is not given.

    Returns
    -------
    (System or SystemBuilder, VehicleNames)
    """
    setup = RunSetup.of(setup, **run)
    if isinstance(template, ThreePieceTemplate):
        if tuple(ends) != ("bogie", "bogie") or tuple(end_loads) != (0.0, 0.0):
            raise _p.ParameterError("ends", tuple(ends), f"('bogie', 'bogie') for vehicle {template.name!r} "
                                    "(three-piece bogies: no articulated ends)")
        b, names = build_three_piece(template, alignment, setup, s0=s0, builder=builder, prefix=prefix)
    elif isinstance(template, VehicleTemplate):
        b, names = build_conventional(template, alignment, setup, s0=s0, builder=builder, prefix=prefix, ends=ends,
                                      end_loads=end_loads)
    else:
        raise _p.ParameterError("template", type(template).__name__, "a VehicleTemplate (load_vehicle(name))")
    if setup.post_derailment:
        add_post_derailment_contact(b, names, template)
    return (b.build() if build else b), names
