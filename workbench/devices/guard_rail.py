"""Guard rail: a track-mounted device inside the low rail that engages the back of the wheel flange.

The head is one :class:`~workbench.contact.obstacles.LineFeature` (a round bar of radius r_h on
its centre line H_gt above the rail top, its face L_gb from the back of a centred wheelset) or a
rounded :class:`~workbench.contact.obstacles.BoxFeature`, with the contact law ``guard_rail``:
Hertz ``F = C_H d_H^1.5`` in series with the lateral support K_gr (``d = d_H + F / K_gr``,
:func:`~workbench.contact.obstacles.series_hertz_split`), optional damping, Coulomb friction,
never tensile. C_H comes from the contacting radii (:func:`guard_rail_hertz_coefficient`). The
wheel side is :func:`~workbench.contact.obstacles.flange_back_candidate`, a torus whose outer side
is the flange back face.

* :class:`GuardRail`, :func:`guard_rail_features`: the device's geometry and law, placed along a track;
* :class:`GuardRailParameters`, :func:`load_guard_rail_parameters`: a parameter set
  (``data/obstacles/overturning_guard_rail.toml``, every value with its source);
* :func:`guard_rail_push`: a quasi-static push of a rigid wheelset against the guard rail, without
  the engine.

Units: SI (m, N, N/m, N/m^1.5). The law and its energy: ``docs/physics/obstacle_contact.md``
("Guard-rail law").

References
----------
Sun, Y.Q. (2018). Mitigating train derailments due to sharp curve and overspeed. Front. Mech. Eng.
4:8 (``../shared/papers/overturning-guard-rail-sharp-curve.txt``: guard rail K_gr, L_gb, H_gt,
eqs. 1-2).
Johnson, K.L. (1985). Contact Mechanics, ch. 4 (Hertz constant of the guard-rail contact).
"""

from __future__ import annotations

from typing import ClassVar

import math
from dataclasses import dataclass, field, fields

import numpy as np
import pandas as pd

from .. import params as _p
from ..contact.hertz import STEEL, ContactMaterial, curvatures_from_radii, ellipse_coefficients, hertz_stiffness
from ..contact.obstacles import (N_OUT, N_WORK, OUT_ENERGY, OUT_FYG, OUT_FZG, OUT_MAX_PEN, OUT_MXG,
                                 OUT_MZG, OUT_N_ACTIVE, BoxFeature, CandidateSet, ContactCandidate, ContactLaw,
                                 FlangeBackGeometry, LineFeature, ObstacleParameterFileError, ObstacleSet,
                                 flange_back_candidate, guard_rail_force, new_contact_state, obstacle_forces,
                                 parameter_file, read_parameter_sections, series_hertz_split, wheel_candidates)
from ..contact.obstacles.features import checked_extent
from ..track.alignment import Alignment, Tangent


@dataclass(frozen=True)
class GuardRail:
    r"""A guard rail inside a running rail, touching the back of the wheel flange.

    Cross-section for the right rail (track centre to the left; the left
    rail's guard rail is the mirror image)::

      <- +y (track centre)                       back face   wheel (centred wheelset)
            guard-rail head                          |______________________________
           .---------------------.     L_gb          |  rim                         |
          (  +  r_h    head_width )<---------------->|                       tread  |
           '---------------------'  centre line H_gt |___                  _________|
                                    above ToR            \  flange    ____/
          ToR - - - - - - - - - - - - - - - - - - - - - - \     /|:=========== low rail
                                                           \___/ |:
                                  |< flangeway (gauge - b2b) / 2 + L_gb >| gauge face

    The head is a round bar of radius r_h (:class:`LineFeature`, the
    default) -- or a box ``head_width`` wide and ``2 r_h`` high with all edges
    rounded with r_h, which presents the same nose -- centred on the height
    ``H_gt`` above the running-rail top (the paper's "symmetric line" of the
    head). Its face toward the wheel is at ``L_gb`` from the
    back face of a centred wheelset, i.e. ``back_to_back / 2 - L_gb`` from the
    track centre line: a flangeway of ``(gauge - back_to_back) / 2 + L_gb`` from
    the rail's gauge face, which is the flange thickness plus the
    flange-to-gauge-face clearance ``(gauge - back_to_back) / 2 - t_f`` plus L_gb.

    Law (``ContactLaw("guard_rail")``): Hertz force ``F = C_H d_H^1.5`` (eq. 1)
    with the guard rail moving back on its lateral support ``K_gr`` in series
    (``d = d_H + F / K_gr``), Coulomb friction ``mu`` against the slip of the
    wheel back on the head (eq. 2, regularized over ``v_friction``), never
    tensile; optional damping ``c`` in parallel (the paper has none).

    Parameters
    ----------
    clearance : float
        L_gb, head to the back of the wheel rim for a centred wheelset [m], in [0, 0.1].
    height : float
        H_gt, head centre line above the running-rail top [m], in [0, 0.06]:
        at or above the rail top, as the paper (15 mm) and Ling et al. (2016,
        15 mm) place it, and below ~60 mm, where the rim's back face of a
        460 mm wheel ends (the rim is about 65 mm deep; assumed).
    support_stiffness : float
        K_gr, lateral stiffness of the guard rail on its support [N/m], > 0.
    head_radius : float
        r_h, transverse radius of the head nose [m], > 0.
    head_width : float
        Width of the head box across the track [m], >= 2 r_h.
    friction : float
        Coulomb coefficient wheel back on head [-], >= 0.
    damping : float
        Linear damping in parallel with the elastic pair [N s/m], >= 0.
    v_friction : float
        Regularization velocity of the friction [m/s], > 0.

    References
    ----------
    Sun, Y.Q. (2018). Mitigating train derailments due to sharp curve and
    overspeed. Front. Mech. Eng. 4:8, section "Track condition and guard rail
    parameters" and eqs. (1)-(2).
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"clearance": "length", "height": "length", "support_stiffness": "stiffness",
                                       "head_radius": "length", "head_width": "length", "friction": "dimensionless",
                                       "damping": "damping", "v_friction": "velocity"}

    clearance: float = 0.010
    height: float = 0.015
    support_stiffness: float = 250e6
    head_radius: float = 0.013
    head_width: float = 0.072
    friction: float = 0.3
    damping: float = 0.0
    v_friction: float = 0.01

    def __post_init__(self):
        _p.in_range("clearance", self.clearance, 0.0, 0.1, unit="m")
        _p.in_range("height", self.height, 0.0, 0.06, unit="m")
        ks = _p.real("support_stiffness", self.support_stiffness, "N/m")
        if not ks > 0.0:
            raise _p.ParameterError("support_stiffness", self.support_stiffness, "> 0 (math.inf: rigid)", "N/m")
        _p.positive("head_radius", self.head_radius, "m")
        _p.in_range("head_width", self.head_width, 2.0 * self.head_radius, 1.0, unit="m")
        _p.non_negative("friction", self.friction, "-")
        _p.non_negative("damping", self.damping, "N s/m")
        _p.positive("v_friction", self.v_friction, "m/s")


@dataclass(frozen=True)
class GuardRailHertz:
    """Hertz constant of the wheel back on the guard-rail head, with the radii it was computed from.

    Contact plane: the vertical plane along the track (the normal is
    lateral). Principal directions: along the track ("rolling") and vertical
    ("lateral" in the terms of :func:`workbench.contact.hertz.curvatures_from_radii`).

    Attributes
    ----------
    C_H : float
        Hertz constant [N/m^1.5] of ``F = C_H d^1.5``.
    wheel_rolling_radius : float
        Wheel radius at the flange-back edge [m] (along the track).
    flange_back_radius : float
        Flange-back rounding of the profile at the edge [m] (vertical).
    head_radius : float
        Guard-rail head transverse radius [m] (vertical); straight along the track.
    A, B : float
        Relative curvatures along the track and vertically [1/m].
    kappa : float
        Hertz coefficient [-] of ``C_H = kappa E* / sqrt(A + B)``.
    E_star : float
        Contact modulus [Pa].
    material_source : str
    """

    C_H: float
    wheel_rolling_radius: float
    flange_back_radius: float
    head_radius: float
    A: float
    B: float
    kappa: float
    E_star: float
    material_source: str

    def as_dict(self) -> dict:
        return {"C_H_N_per_m1.5": self.C_H, "wheel_rolling_radius_m": self.wheel_rolling_radius,
                "flange_back_radius_m": self.flange_back_radius, "head_radius_m": self.head_radius,
                "A_1_per_m": self.A, "B_1_per_m": self.B, "kappa": self.kappa, "E_star_Pa": self.E_star,
                "material_source": self.material_source}


def guard_rail_hertz_coefficient(wheel_rolling_radius: float, flange_back_radius: float, head_radius: float,
                                 material: ContactMaterial = STEEL) -> GuardRailHertz:
    """Hertz constant C_H [N/m^1.5] of the wheel's flange back on the guard-rail head, from the contacting radii.

    The point the head touches first on a wheelset with an angle of attack is
    on the edge of the back face, where the wheel is a surface of revolution
    of radius ``wheel_rolling_radius`` (``r0 + edge_height``) rounded with the
    profile's flange-back radius; the head is straight along the track and
    rounded with ``head_radius`` across it. With both principal directions
    along the track and vertical (hertz.py's assumption of coincident axes):
    ``A = 1 / (2 R_w)``, ``B = (1 / R_b + 1 / r_h) / 2`` and ``C_H = kappa E*
    / sqrt(A + B)`` (:func:`workbench.contact.hertz.hertz_stiffness`).

    Idealization, stated: the curvature of the edge along the track is taken
    as 1 / R_w. For an unyawed wheelset the flat back face meets the head in
    a line (stiffer than any point contact); the support K_gr in series then
    dominates even more.

    Parameters
    ----------
    wheel_rolling_radius : float
        R_w [m], > 0.
    flange_back_radius : float
        R_b [m], > 0 (``math.inf`` for a flat back face).
    head_radius : float
        r_h [m], > 0.
    material : ContactMaterial
        Elastic constants (default steel on steel, E* = 115.4 GPa).
    """
    if not isinstance(material, ContactMaterial):
        raise _p.ParameterError("material", material, "a ContactMaterial")
    _p.positive("wheel_rolling_radius", wheel_rolling_radius, "m")
    _p.positive("head_radius", head_radius, "m")
    rb = _p.real("flange_back_radius", flange_back_radius, "m")
    if not rb > 0.0:
        raise _p.ParameterError("flange_back_radius", flange_back_radius, "> 0 (math.inf: flat)", "m")
    A, B = curvatures_from_radii(float(wheel_rolling_radius), rb, float(head_radius))
    E_star = material.E_star
    kappa = float(ellipse_coefficients(A, B)[2])
    return GuardRailHertz(C_H=float(hertz_stiffness(A, B, E_star)), wheel_rolling_radius=float(wheel_rolling_radius),
                          flange_back_radius=rb, head_radius=float(head_radius), A=A, B=B, kappa=kappa,
                          E_star=E_star, material_source=material.source.text)


def _resolve_guard_side(track, side, a, b):
    if isinstance(track, Alignment):
        gauge = track.rails.gauge
    else:
        gauge = _p.in_range("gauge", track, 1.0, 2.0, unit="m")
    _p.choice("side", side, ("low", "left", "right"))
    if side == "low":
        if not isinstance(track, Alignment):
            raise _p.ParameterError("side", side, "'left' or 'right' when a gauge is given instead of an Alignment "
                                    "(the low rail needs the cant)")
        h = np.asarray(track.cant(np.linspace(a, b, 401)), dtype=float)
        if np.all(h >= 0.0) and np.any(h > 0.0):
            side = "left"     # h > 0 raises the right rail
        elif np.all(h <= 0.0) and np.any(h < 0.0):
            side = "right"
        else:
            raise _p.ParameterError("side", "low", f"'left' or 'right': the cant over [{a:g}, {b:g}] m is zero or "
                                    "changes sign, so there is no single low rail")
    return float(gauge), side


def guard_rail_features(track, side: str, s_start: float, s_end: float, clearance_m: float, height_m: float,
                        support_stiffness: float, hertz_coefficient, friction: float = 0.3, *,
                        back_to_back: float = 1.360, flange_thickness: float = 0.0325, head_radius: float = 0.013,
                        head_width: float = 0.072, damping: float = 0.0, v_friction: float = 0.01,
                        shape: str = "line") -> tuple:
    """The guard-rail head inside one running rail along ``[s_start, s_end]`` (geometry: :class:`GuardRail`).

    Parameters
    ----------
    track : Alignment or float
        The alignment (gauge from its rails; needed for ``side="low"``) or the gauge [m].
    side : str
        ``"low"`` (the lower rail by the cant over the extent; a left curve,
        cant > 0, has its low rail on the left), ``"left"`` or ``"right"``.
    s_start, s_end : float
        Extent along the track [m] (transition and curve); the ends are blunt
        (no flare), so start it where the wheels run within the clearance.
    clearance_m, height_m : float
        L_gb and H_gt [m].
    support_stiffness : float
        K_gr [N/m].
    hertz_coefficient : float or GuardRailHertz
        C_H [N/m^1.5].
    friction : float
        Coulomb coefficient [-] (paper: 0.3).
    back_to_back, flange_thickness : float
        Wheelset back-to-back distance and flange thickness [m]; the wheelset
        must fit: ``back_to_back + 2 flange_thickness <= gauge``.
    head_radius, head_width, damping, v_friction
        As :class:`GuardRail`.
    shape : str
        ``"line"`` (default): the head as a round bar of radius r_h on its
        centre line (:class:`LineFeature`, exact in yaw and roll, open ends);
        ``"box"``: a box ``head_width`` x ``2 r_h`` rounded with r_h
        (:class:`BoxFeature`, yaw of the wheel neglected, blunt ends). Both
        present the same nose to the wheel.

    Returns
    -------
    tuple of LineFeature or BoxFeature
        One feature, group ``"guard_rail"``, index 0 (left) or 1 (right), law
        ``guard_rail``.
    """
    a, b = checked_extent("s_start", s_start, "s_end", s_end)
    _p.choice("shape", shape, ("line", "box"))
    gauge, side = _resolve_guard_side(track, side, a, b)
    gr = GuardRail(clearance_m, height_m, support_stiffness, head_radius, head_width, friction, damping, v_friction)
    b2b = _p.in_range("back_to_back", back_to_back, 0.5 * gauge, gauge, unit="m")
    tf = _p.positive("flange_thickness", flange_thickness, "m")
    if b2b + 2.0 * tf > gauge:
        raise _p.ParameterError("flange_thickness", flange_thickness, f"<= (gauge - back_to_back) / 2 = "
                                f"{0.5 * (gauge - b2b):g} (the wheelset must fit the track)", "m")
    C_H = hertz_coefficient.C_H if isinstance(hertz_coefficient, GuardRailHertz) else hertz_coefficient
    law = ContactLaw("guard_rail", K=C_H, n=1.5, c=gr.damping, mu=gr.friction, v_friction=gr.v_friction,
                     support_stiffness=gr.support_stiffness)
    # head face: gauge face + flange-to-gauge clearance + flange thickness + L_gb = back_to_back / 2 - L_gb
    clear_flange = 0.5 * (gauge - b2b) - tf
    face = 0.5 * gauge - clear_flange - tf - gr.clearance     # distance of the head face from the centre line
    r = gr.head_radius
    z0, z1 = gr.height - r, gr.height + r
    r = min(r, 0.5 * (z1 - z0))     # round-off: the box must admit its own nose radius
    if side == "right":
        y0, y1, index, y_nose = -face, -face + gr.head_width, 1, -face + gr.head_radius
    else:
        y0, y1, index, y_nose = face - gr.head_width, face, 0, face - gr.head_radius
    if shape == "line":
        return (LineFeature(a, b, y_nose, gr.height, gr.head_radius, law, "guard_rail", index),)
    return (BoxFeature(a, b, y0, y1, z0, z1, law, r, "guard_rail", index),)


@dataclass(frozen=True)
class GuardRailWheelset:
    """What the guard-rail set needs of the wheelset.

    Parameters
    ----------
    wheel_radius : float
        Tape-circle radius r0 [m], > 0.
    back_to_back : float
        Back-to-back distance of the wheels [m], in [0.9, 1.7].
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"wheel_radius": "length", "back_to_back": "length"}

    wheel_radius: float = 0.46
    back_to_back: float = 1.360

    def __post_init__(self):
        _p.positive("wheel_radius", self.wheel_radius, "m")
        _p.in_range("back_to_back", self.back_to_back, 0.9, 1.7, unit="m")


_GUARD_SECTIONS = {"guard_rail": GuardRail, "flange_back": FlangeBackGeometry, "wheelset": GuardRailWheelset}


@dataclass(frozen=True)
class GuardRailParameters(_p.SourcedRecord):
    """A guard-rail parameter set (``data/obstacles/<name>.toml`` with ``[guard_rail]``, ``[flange_back]``,
    ``[wheelset]``) with the source of every value.

    Attributes
    ----------
    name, title : str
    guard_rail : GuardRail
    flange_back : FlangeBackGeometry
    wheelset : GuardRailWheelset
    sources : tuple of (str, str)
    """

    name: str
    title: str
    guard_rail: GuardRail
    flange_back: FlangeBackGeometry
    wheelset: GuardRailWheelset
    sources: tuple = field(repr=False)
    path: str = field(repr=False)

    def hertz(self, material: ContactMaterial = STEEL) -> GuardRailHertz:
        """C_H from the wheel radius at the back-face edge, the flange-back rounding and the head radius."""
        return guard_rail_hertz_coefficient(self.wheelset.wheel_radius + self.flange_back.edge_height,
                                            self.flange_back.profile_radius, self.guard_rail.head_radius, material)

    def features(self, track, side: str, s_start: float, s_end: float, material: ContactMaterial = STEEL,
                 shape: str = "line", **overrides) -> tuple:
        """:func:`guard_rail_features` with this set's values; ``overrides`` replace GuardRail fields
        (``clearance``, ``height``, ``support_stiffness``, ...), e.g. for a containment map."""
        gr = GuardRail(**{**{f.name: getattr(self.guard_rail, f.name) for f in fields(GuardRail)}, **overrides})
        hz = guard_rail_hertz_coefficient(self.wheelset.wheel_radius + self.flange_back.edge_height,
                                          self.flange_back.profile_radius, gr.head_radius, material)
        return guard_rail_features(track, side, s_start, s_end, gr.clearance, gr.height, gr.support_stiffness, hz,
                                   gr.friction, back_to_back=self.wheelset.back_to_back,
                                   flange_thickness=self.flange_back.flange_thickness, head_radius=gr.head_radius,
                                   head_width=gr.head_width, damping=gr.damping, v_friction=gr.v_friction,
                                   shape=shape)

    def candidate(self, body: int, side: str) -> ContactCandidate:
        """The flange-back candidate of one wheel of a wheelset whose frame is centred between the wheels."""
        _p.choice("side", side, ("left", "right"))
        y_tape = 0.5 * self.wheelset.back_to_back + self.flange_back.face_offset
        return flange_back_candidate(body, side, y_tape if side == "left" else -y_tape,
                                     self.wheelset.wheel_radius, self.flange_back)


def load_guard_rail_parameters(name_or_path="overturning_guard_rail") -> GuardRailParameters:
    """Read a guard-rail parameter set from ``data/obstacles/<name>.toml`` or a path.

    Raises
    ------
    ObstacleParameterFileError
        For a missing file, section, unit or source, or an unknown key or section.
    ParameterError
        For a value outside its range (names the parameter).
    """
    p = parameter_file(name_or_path)
    doc, built, sources = read_parameter_sections(p, _GUARD_SECTIONS)
    return GuardRailParameters(name=p.stem, title=str(doc.get("title", p.stem)), sources=sources, path=str(p),
                               **built)


def guard_rail_push(params: GuardRailParameters | None = None, shifts_m=None, lift_m: float = 0.0,
                    roll_rad: float = 0.0, side: str = "right", yaw_rad: float = 0.0, **overrides) -> pd.DataFrame:
    """Quasi-static demo (no engine): a rigid wheelset pushed sideways against a guard rail; force vs shift.

    A straight track 200 m long with one guard rail (``params.features``,
    ``overrides`` as there) beside the ``side`` rail; a wheelset with the six
    candidates of its two wheels (flange back, flange tip, tread) centred at
    s = 100 m, its wheels' tape circles on the rail-top plane, is rolled by
    ``roll_rad`` about the tape-circle point of the other wheel on its rail
    (positive lifts the guarded wheel: the overturning motion), lifted by
    ``lift_m`` and shifted toward the guard rail (toward the other rail) by
    each shift, and yawed by ``yaw_rad`` about its centre (an angle of
    attack), at rest. The contact forces come from
    :func:`~workbench.contact.obstacles.obstacle_forces` (the compiled
    projection and :func:`~workbench.contact.obstacles.candidate_forces`, the
    contact model the engine calls). Only the
    guard rail is an obstacle: the wheel-rail contact itself is not part of it.

    Parameters
    ----------
    params : GuardRailParameters, optional
        Default :func:`load_guard_rail_parameters` ().
    shifts_m : array_like, optional
        Lateral shifts toward the guard rail [m] (default 0 to L_gb + 2 mm, 0.1 mm steps).
    lift_m, roll_rad : float
        Lift of the wheelset [m] and its roll about the other wheel's tape point [rad], in [-0.2, 0.2].
    side : str
        ``"left"`` or ``"right"``: the rail the guard rail is beside.
    yaw_rad : float
        Yaw of the wheelset about its vertical axis [rad], in [-0.1, 0.1].

    Returns
    -------
    DataFrame
        ``shift_m``, ``force_y_N`` (on the wheelset, toward the guard rail
        positive), ``force_z_N``, ``moment_x_N_m`` and ``moment_z_N_m`` (about
        the wheelset centre, global), ``contact_s_m`` (of the guard-rail
        contact, from the wheelset centre, forward), ``penetration_m``, ``hertz_part_m`` and ``support_part_m``
        (the split of the penetration), ``elastic_energy_J``,
        ``contact_height_m`` (of the guard-rail contact point, above the
        rail-top plane), ``contacts`` (names of the candidates in contact),
        ``deepest_candidate``, ``guarded_wheel_lift_m`` (of its tape point), and
        ``series_law_N``: the closed-form series force at the shift minus L_gb
        (equal to the lateral force while the flat back face is in contact).
    """
    gp = load_guard_rail_parameters() if params is None else params
    if not isinstance(gp, GuardRailParameters):
        raise _p.ParameterError("params", gp, "a GuardRailParameters or None")
    _p.choice("side", side, ("left", "right"))
    lift = _p.finite("lift_m", lift_m, "m")
    roll = _p.in_range("roll_rad", roll_rad, -0.2, 0.2, unit="rad")
    yaw = _p.in_range("yaw_rad", yaw_rad, -0.1, 0.1, unit="rad")
    align = Alignment((Tangent(200.0),))
    feats = gp.features(align, side, 1.0, 199.0, **overrides)
    obs = ObstacleSet(feats)
    gr = GuardRail(**{**{f.name: getattr(gp.guard_rail, f.name) for f in fields(GuardRail)}, **overrides})
    C_H = feats[0].law.K
    y_tape = 0.5 * gp.wheelset.back_to_back + gp.flange_back.face_offset
    r0 = gp.wheelset.wheel_radius
    cands = []
    for sd, yt in (("left", y_tape), ("right", -y_tape)):
        cands += [gp.candidate(0, sd), *wheel_candidates(0, sd, yt, r0)]
    cset = CandidateSet(tuple(cands))
    shifts = (np.arange(0.0, gr.clearance + 0.002 + 1e-12, 1e-4) if shifts_m is None
              else np.atleast_1d(np.asarray(shifts_m, dtype=float)))
    toward = 1.0 if side == "right" else -1.0     # the right rail's guard rail lies toward +y of its wheel
    n = len(cset)
    rot = np.zeros((1, 3, 3))
    phi = -toward * roll        # rotation about +x; the guarded wheel lies at -toward * y_tape
    c, s = math.cos(phi), math.sin(phi)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rot[0] = np.array(((cy, -sy, 0.0), (sy, cy, 0.0), (0.0, 0.0, 1.0))) @ np.array(
        ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c)))
    y_pivot = toward * y_tape   # tape point of the other wheel, on the rail-top plane
    y_c = y_pivot + c * (0.0 - y_pivot) - s * r0
    z_c = s * (0.0 - y_pivot) + c * r0
    zero = np.zeros((1, 3))
    rows = []
    for sh in shifts:
        pos = np.array([[100.0, y_c + toward * sh, z_c + lift]])
        out = np.zeros((n, N_OUT))
        fl = np.zeros((obs.n_features + 1, 6))
        gl = np.zeros((obs.n_groups + 1, 3))
        obstacle_forces(align.tables, obs.tables, cset.table, pos, rot, zero, zero, np.full(n, 100.0),
                        new_contact_state(n), True, out, fl, gl, np.zeros(N_WORK))
        pen = float(out[:, OUT_MAX_PEN].max())
        dh = series_hertz_split(pen, C_H, gr.support_stiffness)
        deepest = int(np.argmax(out[:, OUT_MAX_PEN]))
        rows.append({
            "shift_m": float(sh), "force_y_N": float(toward * out[:, OUT_FYG].sum()),
            "force_z_N": float(out[:, OUT_FZG].sum()), "moment_x_N_m": float(out[:, OUT_MXG].sum()),
            "moment_z_N_m": float(out[:, OUT_MZG].sum()),
            "contact_s_m": float(fl[0, 3]) - 100.0 if pen > 0.0 else np.nan,
            "penetration_m": pen, "hertz_part_m": dh, "support_part_m": pen - dh,
            "elastic_energy_J": float(out[:, OUT_ENERGY].sum()),
            "contact_height_m": float(fl[0, 5]) if pen > 0.0 else np.nan,
            "contacts": ",".join(cset.names[i] for i in range(n) if out[i, OUT_N_ACTIVE] > 0.0),
            "series_law_N": -guard_rail_force(sh - gr.clearance, 0.0, C_H, gr.support_stiffness, 0.0),
            "deepest_candidate": cset.names[deepest] if pen > 0.0 else "",
            "guarded_wheel_lift_m": z_c + lift + s * (-toward * y_tape) - c * r0})
    return pd.DataFrame(rows)
