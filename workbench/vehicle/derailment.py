"""Post-derailment contact of a built vehicle: every wheel against sleepers, fastenings and ballast.

Two steps (or ``build_vehicle(..., post_derailment=True)`` for the defaults)::

    builder, names = build_vehicle(template, alignment, s0=..., speed=..., build=False)
    post = add_post_derailment_contact(builder, names, template)      # obstacles from the track structure
    system = builder.build()

What is added
    For every wheel of every wheelset the two candidates of
    :func:`workbench.contact.obstacles.wheel_candidates` (flange-tip torus
    and tread cylinder, tape circle at ``+-(back_to_back / 2 + 0.070)`` in the
    wheelset frame: the tape circle of S1002 / LM profiles lies 70 mm from the
    wheel's back face), carried by the wheelset body, as one
    :mod:`workbench.solve.elements.obstacle` element each (8 wheels x 2 =
    16 elements for a four-axle vehicle), all against one obstacle set.
Obstacles
    By default :func:`workbench.contact.obstacles.track_obstacles` of the
    obstacle parameter set ``obstacle_parameters`` (``data/obstacles``, with
    the source of every value) over the alignment's length: its sleepers
    (geometry from the set's ``data/track`` structure), the fastening
    envelopes and the ballast bed.
The running rails are NOT obstacles by default (``rails=False``)
    The wheel on its own rail is the wheel-rail element's
    (:mod:`workbench.solve.elements.wheel_rail`), which hands over by itself:
    a wheel whose flange has passed the rail head (or that has dropped inside
    it) gets no rail force. The rail-head boxes of the obstacle layer would
    carry the same wheel a second time: the tread cylinder's lowest point
    lies on the crown at the nominal position, so under the static Hertz
    approach (about 0.1 mm) the linear rail law adds a force of that order
    times 80 MN/m to every running wheel
    (tests/vehicle/test_post_derailment.py measures it). ``rails=True``
    includes them, for a wheelset whose wheel-rail element is switched off by
    an event (a wheel that lands on or beside the rail head after it has left
    the rails).
Wheel geometry
    The obstacle set's ``[wheel]`` section (S1002 flange height 28 mm, tip
    radius 12 mm): the vehicle templates give the profile name and r0 but
    not these dimensions. For a non-S1002 profile (LM) this is an assumption,
    stated here and in the returned record.

The wheel-rail contact table of :func:`workbench.vehicle.assemble.build_vehicle`
covers lateral shifts of +-30 mm by default (``contact_range="running"``),
beyond which its look-up is clamped; with ``post_derailment=True`` the
default is ``contact_range="full"``: the table runs on to where both wheels
have left their rails (:func:`workbench.contact.geometry.rail_contact_end_shift`),
so a flange climb carries on to the drop and the landing without an event
(``tests/vehicle/test_post_derailment.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

from .. import params as _p
from ..contact import obstacles as _ob
from ..solve import SystemBuilder
from ..track.flexible import load_track_parameters

#: default obstacle parameter set (data/obstacles): the KTH X2000 track (A9P concrete sleepers at 0.65 m, UIC60)
DEFAULT_OBSTACLE_PARAMETERS = "x2000_guidance"
#: tape circle from the wheel's back face [m] (S1002 and LM profiles: 70 mm, EN 13715)
TAPE_CIRCLE_FROM_BACK_FACE = 0.070


@dataclass(frozen=True)
class PostDerailmentContact:
    """What :func:`add_post_derailment_contact` added.

    Attributes
    ----------
    obstacles : ObstacleSet
    elements : tuple of tuple of str
        Per wheelset, the obstacle element names (left flange, left tread, right flange, right tread);
        channels ``<element>_force_z_N`` etc.
    wheel : WheelGeometry
    assumptions : tuple of str
    """

    obstacles: _ob.ObstacleSet
    elements: tuple
    wheel: _ob.WheelGeometry
    assumptions: tuple = ()

    @property
    def element_names(self) -> tuple:
        return tuple(e for ws in self.elements for e in ws)


def track_obstacles_for(alignment, obstacle_parameters=DEFAULT_OBSTACLE_PARAMETERS, *, s_start: float = 0.0,
                        s_end: float | None = None, rails: bool = False, fasteners: bool = True,
                        ballast: bool = True):
    """Obstacle set of a ballasted track along ``alignment`` from an obstacle parameter set.

    Parameters
    ----------
    alignment : Alignment
        Its rails' gauge must be the parameter set's track gauge.
    obstacle_parameters : str or ObstacleParameters
        ``data/obstacles`` set name (or a loaded set).
    s_start, s_end : float
        Sleepered extent [m]; default the whole alignment.
    rails, fasteners, ballast : bool
        Parts to include (see the module docstring for ``rails``).

    Returns
    -------
    (ObstacleSet, ObstacleParameters)
    """
    params = (obstacle_parameters if isinstance(obstacle_parameters, _ob.ObstacleParameters)
              else _ob.load_obstacle_parameters(obstacle_parameters))
    track = load_track_parameters(params.track)
    gauge = alignment.rails.gauge
    if abs(track.rails.gauge - gauge) > 1e-9:
        raise _p.ParameterError("obstacle_parameters", params.name,
                                f"a set whose track gauge is the alignment's {gauge} m (it has {track.rails.gauge} m)")
    a = _p.finite("s_start", s_start, "m")
    b = float(alignment.length) if s_end is None else _p.finite("s_end", s_end, "m")
    if not b > a:
        raise _p.ParameterError("s_end", s_end, f"> s_start = {a:g}", "m")
    structure = track.structure(a, b)
    obstacles = _ob.track_obstacles(structure, gauge, params, s_start=a - 5.0, s_end=b + 5.0, fasteners=fasteners,
                                    rails=rails, ballast=ballast)
    return obstacles, params


def add_post_derailment_contact(builder, names, template, obstacles=None, *,
                                obstacle_parameters=DEFAULT_OBSTACLE_PARAMETERS, rails: bool = False,
                                fasteners: bool = True, ballast: bool = True, wheel=None,
                                name: str = "ob") -> PostDerailmentContact:
    """Wheel candidates of every wheelset of a built vehicle against the track's obstacles.

    Parameters
    ----------
    builder : SystemBuilder
        From ``build_vehicle(..., build=False)``.
    names : VehicleNames
        Its names (the wheelsets).
    template : VehicleTemplate
        The vehicle template (wheel radius, back-to-back).
    obstacles : ObstacleSet, optional
        The obstacles; default the builder's obstacle set if it has one (a second vehicle), else
        :func:`track_obstacles_for` the builder's alignment.
    obstacle_parameters : str
        Obstacle parameter set for the default obstacles and the wheel geometry.
    rails, fasteners, ballast : bool
        Parts of the default obstacles (``rails=False``: see the module docstring).
    wheel : WheelGeometry, optional
        Default the parameter set's ``[wheel]``.
    name : str
        Element prefix: elements ``<prefix><name><k>_<left|right>_<flange|tread>`` (prefix of the wheelset
        names, so several vehicles do not clash).

    Returns
    -------
    PostDerailmentContact
    """
    if not isinstance(builder, SystemBuilder):
        raise _p.ParameterError("builder", type(builder).__name__, "a SystemBuilder (build_vehicle(..., build=False))")
    wheelsets = getattr(names, "wheelsets", None)
    if not wheelsets:
        raise _p.ParameterError("names", type(names).__name__, "the VehicleNames of build_vehicle")
    geo = getattr(template, "geometry", None)
    if geo is None:
        raise _p.ParameterError("template", type(template).__name__, "a vehicle template (load_vehicle(name))")
    params = (obstacle_parameters if isinstance(obstacle_parameters, _ob.ObstacleParameters)
              else _ob.load_obstacle_parameters(obstacle_parameters))
    if obstacles is None and builder.obstacles is not None:
        obstacles = builder.obstacles   # a second vehicle on the same builder: the System's one obstacle set
    if obstacles is None:
        obstacles, _ = track_obstacles_for(builder.alignment, params, rails=rails, fasteners=fasteners,
                                           ballast=ballast)
    elif not isinstance(obstacles, _ob.ObstacleSet):
        raise _p.ParameterError("obstacles", type(obstacles).__name__, "None or an ObstacleSet")
    wheel = params.wheel if wheel is None else wheel
    if not isinstance(wheel, _ob.WheelGeometry):
        raise _p.ParameterError("wheel", type(wheel).__name__, "None or a WheelGeometry")
    r0 = _p.positive("template.geometry.wheel_radius", geo.wheel_radius, "m")
    y_tape = 0.5 * geo.back_to_back + TAPE_CIRCLE_FROM_BACK_FACE
    car = getattr(names, "carbody", "")
    prefix = car[:-len("carbody")] if car.endswith("carbody") else ""   # build_vehicle's name prefix
    elements = []
    for k, ws in enumerate(wheelsets):
        cands = []
        for side, yt in (("left", y_tape), ("right", -y_tape)):
            for c in _ob.wheel_candidates(0, side, yt, r0, wheel):
                cands.append((ws, c))
        elements.append(builder.add_obstacle_contact(f"{prefix}{name}{k + 1}", obstacles, cands))
    assumptions = ()
    if geo.wheel_profile != "S1002":
        assumptions = (f"wheel candidates use the S1002-like flange dimensions of {params.name!r} [wheel] for the "
                       f"{geo.wheel_profile} profile of {getattr(template, 'name', '?')!r}",)
    return PostDerailmentContact(obstacles, tuple(elements), wheel, assumptions)
