"""Vehicle layer: vehicle templates (parameter records with provenance) for the multibody engine.

``templates``   records read from ``data/vehicles/*.toml``: bodies, geometry, primary and
                secondary suspension, dampers with force-velocity curves, bumpstops and
                clearances, three-piece bogie elements (wedges, spring groups, side bearings,
                centre plate); ``load_vehicle``, ``available_vehicles``; provenance
                (``template.source(key)``, ``template.assumed()``); quick reference numbers
                that need no engine (total mass, static wheel load Q0, static deflections,
                rigid-vehicle overturning speed, uncompensated acceleration)
``setup``       ``RunSetup``: the run-level inputs (speed, friction, creep model, rail, track model,
                contact-table range, post-derailment contact), one frozen record for every vehicle of a run
``assemble``    ``build_vehicle(template, alignment, setup, s0=...)``: dispatches on the template type to
                ``conventional`` (two bogies, rigid or flexible track, articulated ends) or ``three_piece``
                (freight wagon on K6 bogies); both place their bodies with ``placement`` (static poses,
                contact table, shared constants) and name them with ``names`` (``VehicleNames``,
                ``vehicle_channels``: the criteria channel names)
``derailment``  post-derailment contact of a built vehicle: wheel candidates of every wheel against the
                sleepers, fastenings and ballast (``add_post_derailment_contact``; two steps with
                ``build_vehicle(..., build=False)``)
``trainset``    trainsets from ``data/trainsets/*.toml`` (vehicle templates + the coupling of
                each gap) built into one System: ``load_trainset``, ``build_trainset``
                (``single_vehicle=k``: one vehicle of the same scenario); import
                ``workbench.vehicle.trainset`` (it compiles the engine, so it is not imported here)
``articulated`` articulated sections of a trainset (KTH 3-point principle: two carbody ends on one
                median bogie, ball-and-socket joint, corner and anti-roll dampers), used by
                ``build_trainset`` for ``kind = "articulation"`` gaps; import
                ``workbench.vehicle.articulated``

Conventions: SI units; x forward, y left, z up; heights above top of rail; primary values per
axle box, secondary spring values per bogie side, anti-roll bar and traction rod per bogie
(``MULTIPLICITY``, ``data/vehicles/README.md``).
"""

from .setup import RunSetup
from .templates import (
    MULTIPLICITY,
    UNITS,
    BodyData,
    CentrePlate,
    CrossBracing,
    Damper,
    Geometry,
    PrimarySuspension,
    SecondarySuspension,
    SideBearing,
    SpringGroup,
    StaticLoads,
    Stop,
    TabulatedLaw,
    ThreePieceTemplate,
    VehicleFileError,
    VehicleParameterError,
    VehicleTemplate,
    Wedge,
    available_vehicles,
    combine_bodies,
    load_vehicle,
)

__all__ = [
    "MULTIPLICITY", "UNITS", "BodyData", "CentrePlate", "CrossBracing", "Damper",
    "Geometry", "PrimarySuspension", "RunSetup", "SecondarySuspension", "SideBearing", "SpringGroup", "StaticLoads",
    "Stop", "TabulatedLaw", "ThreePieceTemplate", "VehicleFileError", "VehicleParameterError", "VehicleTemplate",
    "Wedge",
    "available_vehicles", "combine_bodies", "load_vehicle",
]
