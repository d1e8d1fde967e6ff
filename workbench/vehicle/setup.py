"""The run set-up: what every vehicle of one run shares (speed, wheel-rail contact, track model).

::

    setup = RunSetup(speed=30.0, friction=(0.3, 0.4), track="flexible")
    system, names = build_vehicle(template, alignment, setup, s0=50.0)
    system, names = build_trainset("etr500_pair", alignment, setup, s0=100.0)     # every vehicle: this setup
    system, names = build_vehicle(template, alignment, s0=50.0, speed=30.0)        # the same record, from keywords

One frozen record, checked once when it is made (a bad field raises
:class:`workbench.params.ParameterError` naming it), handed unchanged from
:func:`~workbench.vehicle.trainset.build_trainset` to every
:func:`~workbench.vehicle.assemble.build_vehicle` and on to the assemblies.
What belongs to one vehicle (its template, position ``s0``, name prefix,
articulated ends) stays a keyword of ``build_vehicle``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, fields

import numpy as np

from .. import params as _p
from ..contact.creep import MODELS as CREEP_MODELS

__all__ = ["RunSetup", "TRACKS", "CONTACT_RANGES"]

#: track models: rails along the alignment, or a moving track piece per wheelset (GENSYS-like)
TRACKS = ("rigid", "flexible")
#: wheel-rail table ranges: "running" (+-30 mm shift) or "full" (on to where both wheels have left their
#: rails; :func:`workbench.vehicle.placement.contact_table_for`)
CONTACT_RANGES = ("running", "full")


@dataclass(frozen=True)
class RunSetup:
    """Run-level inputs of a vehicle or trainset build, validated.

    Parameters
    ----------
    speed : float
        Initial running speed V [m/s], >= 0, of every vehicle.
    friction : float or (float, float)
        Wheel-rail friction [-], both wheels or (left, right), each >= 0; stored as (left, right).
    creep_model : str
        One of ``workbench.contact.creep.MODELS``.
    rail : str, optional
        Rail profile name; None: the assembly's default (60E1 for conventional vehicles, CHN60 for
        three-piece ones).
    track : {"rigid", "flexible"}
        Rigid rails along the alignment, or a moving track piece per wheelset
        (:mod:`workbench.vehicle.conventional`, "Flexible track").
    track_parameters : str or path
        Track parameter set of the flexible track (:func:`workbench.track.flexible.load_track_parameters`,
        read when a flexible track is built); unused on rigid track.
    contact_range : {"running", "full"}, optional
        Shift range of the wheel-rail table; None: ``"full"`` with ``post_derailment``, else ``"running"``
        (:attr:`table_range`). All vehicles of one System use the same range (one table grid shape).
    post_derailment : bool
        Add :func:`workbench.vehicle.derailment.add_post_derailment_contact` with its defaults to every
        vehicle (every wheel against the sleepers, fastenings and ballast).
    """

    speed: float
    friction: object = 0.3
    creep_model: str = "polach"
    rail: str | None = None
    track: str = "rigid"
    track_parameters: object = "standard_ballasted"
    contact_range: str | None = None
    post_derailment: bool = False

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "speed", _p.non_negative("speed", self.speed, "m/s"))
        mu = (self.friction, self.friction) if np.ndim(self.friction) == 0 else tuple(self.friction)
        if len(mu) != 2:
            raise _p.ParameterError("friction", self.friction, "one value or (left, right)")
        set_(self, "friction", tuple(_p.non_negative(f"friction[{k}]", m) for k, m in enumerate(mu)))
        _p.choice("creep_model", self.creep_model, CREEP_MODELS)
        if self.rail is not None and not (isinstance(self.rail, str) and self.rail):
            raise _p.ParameterError("rail", self.rail, "None or a rail profile name")
        _p.choice("track", self.track, TRACKS)
        if not isinstance(self.track_parameters, (str, os.PathLike)):
            raise _p.ParameterError("track_parameters", self.track_parameters, "a track parameter set name or path")
        if self.contact_range is not None:
            _p.choice("contact_range", self.contact_range, CONTACT_RANGES)
        if not isinstance(self.post_derailment, (bool, np.bool_)):
            raise _p.ParameterError("post_derailment", self.post_derailment, "True or False")
        set_(self, "post_derailment", bool(self.post_derailment))

    @property
    def table_range(self) -> str:
        """The wheel-rail table range in use: ``contact_range``, or its default (see the parameters)."""
        if self.contact_range is not None:
            return self.contact_range
        return "full" if self.post_derailment else "running"

    @classmethod
    def of(cls, setup: "RunSetup | None" = None, **fields_) -> "RunSetup":
        """``setup`` itself, or the record made from its fields given as keywords (the keyword call form).

        Raises TypeError for both at once, for neither (``speed`` is required) and for a keyword that is
        not a field.
        """
        names = [f.name for f in fields(cls)]
        unknown = sorted(set(fields_) - set(names))
        if unknown:
            raise TypeError(f"unexpected keyword argument{'s' if len(unknown) > 1 else ''} "
                            f"{', '.join(map(repr, unknown))}; the run set-up fields are {', '.join(names)}")
        if setup is None:
            return cls(**fields_)
        if not isinstance(setup, cls):
            raise _p.ParameterError("setup", type(setup).__name__, "a RunSetup (or its fields as keywords)")
        if fields_:
            raise TypeError(f"give a RunSetup or its fields as keywords, not both (got setup and "
                            f"{', '.join(sorted(fields_))})")
        return setup
