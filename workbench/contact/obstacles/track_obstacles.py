"""The obstacles of a ballasted track: sleepers, fastenings, rail heads and ballast, from a parameter set.

:func:`load_obstacle_parameters` reads ``data/obstacles/<name>.toml`` (every value with its source)
into :class:`ObstacleParameters`; :func:`track_obstacles` builds the :class:`ObstacleSet` of a
:class:`workbench.track.TrackStructure` from it, and :func:`guidance_rail_features` adds the KTH
guidance-element rail rectangles for guidance-mechanism candidates.

References
----------
Brabie, D., Andersson, E. (2009). On minimizing derailment risks and consequences for passenger
trains at higher speeds. Proc. IMechE F 223, 543-566 (secs. 3.1, 3.3.2: sleepers, the ``derailm_1``
element, the 72 x 158 mm rail rectangle).
Esveld, C. (2001). Modern Railway Track, 2nd ed., MRT-Productions, sec. 7 (ballast bed modulus).
"""

from __future__ import annotations

from typing import ClassVar

from dataclasses import dataclass, field

from ... import params as _p
from ...track.structure import TrackStructure
from .candidates import WheelGeometry
from .features import BoxFeature, checked_extent
from .laws import BallastLaw, ContactLaw
from .obstacle_set import ObstacleSet
from .parameter_files import KIND, ObstacleParameterFileError, parameter_file, read_parameter_sections


@dataclass(frozen=True)
class SleeperBody:
    """What the obstacle layer needs beyond :class:`workbench.track.SleeperGeometry`.

    Parameters
    ----------
    height : float
        Depth of the sleeper box below its top [m], > 0.
    edge_radius : float
        Rounding of the sleeper's edges [m], >= 0.
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"height": "length", "edge_radius": "length"}

    height: float = 0.20
    edge_radius: float = 0.01

    def __post_init__(self):
        _p.positive("height", self.height, "m")
        _p.non_negative("edge_radius", self.edge_radius, "m")


@dataclass(frozen=True)
class FastenerEnvelope:
    """Box enclosing one fastening (clip and shoulder) on one side of a rail seat.

    Parameters
    ----------
    length : float
        Extent along the track, centred on the sleeper [m], > 0.
    inner_offset, outer_offset : float
        Lateral distances of the box from the rail centre line [m],
        ``0 < inner_offset < outer_offset``.
    height : float
        Top of the box above the sleeper top [m], > 0.
    edge_radius : float
        Rounding [m], >= 0.
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"length": "length", "inner_offset": "length", "outer_offset": "length",
                                       "height": "length", "edge_radius": "length"}

    length: float = 0.08
    inner_offset: float = 0.05
    outer_offset: float = 0.12
    height: float = 0.06
    edge_radius: float = 0.005

    def __post_init__(self):
        _p.positive("length", self.length, "m")
        _p.positive("inner_offset", self.inner_offset, "m")
        checked_extent("inner_offset", self.inner_offset, "outer_offset", self.outer_offset)
        _p.positive("height", self.height, "m")
        _p.non_negative("edge_radius", self.edge_radius, "m")


@dataclass(frozen=True)
class RailHeadBox:
    """Rail as an obstacle box: a rectangle of the head width over the rail height, corners rounded.

    Not the head contour of :class:`workbench.contact.profiles.RailHead` (the wheel-rail contact's
    profile): a box feature that a derailed wheel or a guidance mechanism can strike.

    Parameters
    ----------
    width : float
        Head width [m] (60E1 / UIC60: 0.072).
    height : float
        From the rectangle's top down to the rail foot [m] (KTH: 0.158 below a top 14 mm under ToR).
    top_below_rail_top : float
        Rectangle top below the top of rail [m], >= 0 (KTH: 0.014; 0 with R13 corners for a wheel on the crown).
    edge_radius : float
        Corner rounding [m], >= 0 (60E1 gauge corner: 0.013).
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"width": "length", "height": "length", "top_below_rail_top": "length",
                                       "edge_radius": "length"}

    width: float = 0.072
    height: float = 0.172
    top_below_rail_top: float = 0.0
    edge_radius: float = 0.013

    def __post_init__(self):
        _p.positive("width", self.width, "m")
        _p.positive("height", self.height, "m")
        _p.non_negative("top_below_rail_top", self.top_below_rail_top, "m")
        _p.in_range("edge_radius", self.edge_radius, 0.0, 0.5 * self.width, unit="m")


_OBSTACLE_SECTIONS = {"sleeper_law": ContactLaw, "sleeper_body": SleeperBody, "fastener_law": ContactLaw,
                      "fastener": FastenerEnvelope, "rail_law": ContactLaw, "rail_head": RailHeadBox,
                      "ballast": BallastLaw, "guidance_law": ContactLaw, "guidance_rail": RailHeadBox,
                      "wheel": WheelGeometry}


@dataclass(frozen=True)
class ObstacleParameters(_p.SourcedRecord):
    """An obstacle parameter set (``data/obstacles/<name>.toml``) with the source of every value.

    Attributes
    ----------
    name, title : str
    track : str
        Name of the ``data/track`` set giving rails and sleeper geometry.
    sleeper_law, fastener_law, rail_law, guidance_law : ContactLaw
    sleeper_body : SleeperBody
    fastener : FastenerEnvelope
    rail_head, guidance_rail : RailHeadBox
        Rail as an obstacle for wheels; the KTH rectangle for guidance mechanisms.
    ballast : BallastLaw
    wheel : WheelGeometry
    sources : tuple of (str, str)
    """

    name: str
    title: str
    track: str
    sleeper_law: ContactLaw
    sleeper_body: SleeperBody
    fastener_law: ContactLaw
    fastener: FastenerEnvelope
    rail_law: ContactLaw
    rail_head: RailHeadBox
    ballast: BallastLaw
    guidance_law: ContactLaw
    guidance_rail: RailHeadBox
    wheel: WheelGeometry
    sources: tuple = field(repr=False)
    path: str = field(repr=False)


def available_obstacle_parameters() -> list:
    """Names of the obstacle parameter sets in ``data/obstacles/`` (those naming a ``track``)."""
    return [n for n in _p.available(KIND) if "track" in _p.load_toml(parameter_file(n))]


def load_obstacle_parameters(name_or_path) -> ObstacleParameters:
    """Read an obstacle parameter set from ``data/obstacles/<name>.toml`` or a path.

    Raises
    ------
    ObstacleParameterFileError
        For a missing file, section, unit or source, or an unknown key.
    ParameterError
        For a value outside its range (names the parameter).
    """
    p = parameter_file(name_or_path)
    doc, built, sources = read_parameter_sections(p, _OBSTACLE_SECTIONS, top=("title", "track"))
    if not isinstance(doc.get("track"), str):
        raise ObstacleParameterFileError.at(p, ("track",), "missing: the name of a data/track set")
    return ObstacleParameters(name=p.stem, title=str(doc.get("title", p.stem)), track=doc["track"],
                              sources=sources, path=str(p), **built)


def track_obstacles(structure: TrackStructure, gauge: float, params: ObstacleParameters, *, s_start=None,
                    s_end=None, fasteners: bool = True, rails: bool = True, ballast: bool = True) -> ObstacleSet:
    """Sleepers, fasteners, rail heads and ballast of a ballasted track as one obstacle set.

    Sleeper i is the box ``s_i +- w/2``, ``|y| <= L/2``, its top at
    ``-top_below_rail_top``; each rail's head box is centred at
    ``+-(gauge/2 + width/2)`` so that its gauge face lies at the gauge
    (the rail inclination is not represented); the fastener envelopes sit on
    the sleeper top on both sides of both rails.

    Parameters
    ----------
    structure : TrackStructure
        Sleeper positions and geometry.
    gauge : float
        Track gauge [m].
    params : ObstacleParameters
    s_start, s_end : float, optional
        Extent of the rails [m]; default one spacing beyond the first and last sleeper.
    fasteners, rails, ballast : bool
        Which parts to include.
    """
    g = _p.in_range("gauge", gauge, 1.0, 2.0, unit="m")
    sl = structure.sleeper
    top = -sl.top_below_rail_top
    pos = structure.positions
    a = float(pos[0] - sl.spacing) if s_start is None else _p.finite("s_start", s_start, "m")
    b = float(pos[-1] + sl.spacing) if s_end is None else _p.finite("s_end", s_end, "m")
    body = params.sleeper_body
    feats = []
    r_edge = min(body.edge_radius, 0.5 * sl.width, 0.5 * body.height)
    for i, si in enumerate(pos):
        feats.append(BoxFeature(si - 0.5 * sl.width, si + 0.5 * sl.width, -0.5 * sl.length, 0.5 * sl.length,
                                top - body.height, top, params.sleeper_law, r_edge, "sleeper", i))
    y_rail = 0.5 * g + 0.5 * params.rail_head.width
    if fasteners:
        fe = params.fastener
        for i, si in enumerate(pos):
            for side, yr in ((0, y_rail), (1, -y_rail)):
                for sgn in (1.0, -1.0):
                    lo, hi = sorted((yr + sgn * fe.inner_offset, yr + sgn * fe.outer_offset))
                    feats.append(BoxFeature(si - 0.5 * fe.length, si + 0.5 * fe.length, lo, hi, top, top + fe.height,
                                            params.fastener_law, fe.edge_radius, "fastener", 2 * i + side))
    if rails:
        rh = params.rail_head
        for side, yr in ((0, y_rail), (1, -y_rail)):
            z_top = -rh.top_below_rail_top
            feats.append(BoxFeature(a, b, yr - 0.5 * rh.width, yr + 0.5 * rh.width, z_top - rh.height, z_top,
                                    params.rail_law, rh.edge_radius, "rail", side))
    return ObstacleSet(tuple(feats), params.ballast if ballast else None, pos, sl.length, sl.width, top,
                       description=f"{params.name}: {len(pos)} sleepers, gauge {g:g} m")


def guidance_rail_features(gauge: float, params: ObstacleParameters, s_start: float, s_end: float) -> tuple:
    """The KTH ``derailm_1`` rail rectangles (72 x 158 mm, top 14 mm below ToR) with the guidance law.

    For guidance-mechanism candidates (bogie-frame beam, axle box, brake disc)
    added to an obstacle set through :meth:`ObstacleSet.with_features`.

    References
    ----------
    Brabie & Andersson (2009), sec. 3.3.2, Fig. 11.
    """
    g = _p.in_range("gauge", gauge, 1.0, 2.0, unit="m")
    a, b = checked_extent("s_start", s_start, "s_end", s_end)
    rh = params.guidance_rail
    y_rail = 0.5 * g + 0.5 * rh.width
    z_top = -rh.top_below_rail_top
    return tuple(BoxFeature(a, b, yr - 0.5 * rh.width, yr + 0.5 * rh.width, z_top - rh.height, z_top,
                            params.guidance_law, rh.edge_radius, "guidance_rail", side)
                 for side, yr in ((0, y_rail), (1, -y_rail)))
