"""Candidate contact shapes on bodies: rounded points, tori and cylinders, and the wheel's candidates.

A candidate (one row of the candidate table, columns ``C_*``) is a core -- a point, a circle of
radius R about an axis, or that circle swept by +-h along the axis -- inflated by a rounding
radius rho, fixed on a body. A wheel is a flange-tip torus and a tread cylinder
(:func:`wheel_candidates`); the back of its flange, for guard and check rails, is a torus whose
outer side is the back face (:func:`flange_back_candidate`). Why closed forms and not point sets:
``docs/physics/obstacle_contact.md`` ("Candidates").

References
----------
Santelia, Bruni, Corradi et al.: candidate contact points fixed a priori on the bodies (ETR500 paper,
ref. 17, ``../shared/papers``). S1002 and EN 13715 wheel profile dimensions.
"""

from __future__ import annotations

from typing import ClassVar

import math
from dataclasses import dataclass, field

import numpy as np

from ... import params as _p
from .layout import C_AX, C_AZ, C_BALLAST, C_BODY, C_H, C_PX, C_PZ, C_R, C_RHO, N_CCOL


@dataclass(frozen=True)
class ContactCandidate:
    """A potential contact on a body: a rounded point, torus or cylinder.

    Parameters
    ----------
    body : int
        Index of the body carrying it, >= 0.
    point : (3,) sequence
        Centre of the core in the body frame [m].
    axis : (3,) sequence
        Axis of the circle / cylinder in the body frame (normalized here);
        ignored for a point.
    radius : float
        Core circle radius R [m], >= 0 (0: a point).
    half_width : float
        Half-length h of the cylinder along the axis [m], >= 0.
    rounding : float
        Rounding radius rho added all round [m], >= 0.
    ballast : bool
        Whether the ballast acts on this candidate.
    name : str
        Label.
    """

    body: int
    point: tuple
    axis: tuple = (0.0, 1.0, 0.0)
    radius: float = 0.0
    half_width: float = 0.0
    rounding: float = 0.0
    ballast: bool = True
    name: str = ""

    def __post_init__(self):
        if isinstance(self.body, bool) or not isinstance(self.body, (int, np.integer)) or self.body < 0:
            raise _p.ParameterError("body", self.body, "an integer >= 0")
        pt = np.asarray(self.point, dtype=float)
        if pt.shape != (3,) or not np.all(np.isfinite(pt)):
            raise _p.ParameterError("point", self.point, "three finite body-frame coordinates", "m")
        ax = np.asarray(self.axis, dtype=float)
        norm = float(np.linalg.norm(ax)) if ax.shape == (3,) else 0.0
        if ax.shape != (3,) or not np.isfinite(norm) or norm < 1e-9:
            raise _p.ParameterError("axis", self.axis, "a non-zero finite 3-vector")
        object.__setattr__(self, "point", tuple(float(v) for v in pt))
        object.__setattr__(self, "axis", tuple(float(v) for v in ax / norm))
        _p.non_negative("radius", self.radius, "m")
        _p.non_negative("half_width", self.half_width, "m")
        _p.non_negative("rounding", self.rounding, "m")

    def row(self) -> np.ndarray:
        r = np.zeros(N_CCOL)
        r[C_BODY] = self.body
        r[C_PX:C_PZ + 1] = self.point
        r[C_AX:C_AZ + 1] = self.axis
        r[C_R], r[C_H], r[C_RHO] = self.radius, self.half_width, self.rounding
        r[C_BALLAST] = 1.0 if self.ballast else 0.0
        return r


@dataclass(frozen=True, eq=False)
class CandidateSet:
    """Candidate table for compiled code: one row per candidate (columns ``C_*``)."""

    candidates: tuple
    table: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        cands = tuple(self.candidates)
        if not cands or not all(isinstance(c, ContactCandidate) for c in cands):
            raise _p.ParameterError("candidates", self.candidates, "a non-empty sequence of ContactCandidate")
        object.__setattr__(self, "candidates", cands)
        t = np.ascontiguousarray(np.vstack([c.row() for c in cands]))
        object.__setattr__(self, "table", t)

    @property
    def names(self) -> tuple:
        return tuple(c.name for c in self.candidates)

    def __len__(self) -> int:
        return len(self.candidates)


@dataclass(frozen=True)
class WheelGeometry:
    """Wheel shape as the obstacle layer sees it: flange-tip torus and tread cylinder.

    Lateral offsets are measured from the tape circle, positive toward the
    flange (the track centre for a wheel on its rail).

    Parameters
    ----------
    flange_height : float
        Flange tip above the tape circle radius [m] (S1002: 0.028).
    flange_tip_radius : float
        Profile radius of the flange tip [m] (S1002 arc G: 0.012).
    flange_tip_offset : float
        Flange tip from the tape circle toward the flange [m] (S1002: 0.055).
    tread_half_width : float
        Half-width of the tread cylinder [m].
    tread_centre_offset : float
        Tread cylinder centre from the tape circle toward the flange [m]
        (negative: toward the outer face).
    tread_edge_radius : float
        Rounding of the tread cylinder [m].
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"flange_height": "length", "flange_tip_radius": "length",
                                       "flange_tip_offset": "length", "tread_half_width": "length",
                                       "tread_centre_offset": "length", "tread_edge_radius": "length"}

    flange_height: float = 0.028
    flange_tip_radius: float = 0.012
    flange_tip_offset: float = 0.055
    tread_half_width: float = 0.043
    tread_centre_offset: float = -0.017
    tread_edge_radius: float = 0.005

    def __post_init__(self):
        _p.positive("flange_height", self.flange_height, "m")
        _p.positive("flange_tip_radius", self.flange_tip_radius, "m")
        _p.finite("flange_tip_offset", self.flange_tip_offset, "m")
        _p.positive("tread_half_width", self.tread_half_width, "m")
        _p.finite("tread_centre_offset", self.tread_centre_offset, "m")
        _p.in_range("tread_edge_radius", self.tread_edge_radius, 0.0, self.tread_half_width, unit="m")


def wheel_candidates(body: int, side: str, tape_circle_y: float, r0: float,
                     wheel: WheelGeometry = WheelGeometry()) -> tuple:
    """The two candidates of one wheel of a wheelset: flange-tip torus and tread cylinder.

    Parameters
    ----------
    body : int
        Wheelset body index.
    side : str
        ``"left"`` (flange toward -y) or ``"right"`` (flange toward +y).
    tape_circle_y : float
        Lateral position of the tape circle in the wheelset frame [m], e.g.
        +-(back-to-back / 2 + 0.070).
    r0 : float
        Tape-circle (nominal rolling) radius [m].
    wheel : WheelGeometry

    Returns
    -------
    (flange, tread) : ContactCandidate
        Outer radii: r0 + flange_height and r0 (core radius plus rounding).
    """
    _p.choice("side", side, ("left", "right"))
    r0 = _p.positive("r0", r0, "m")
    toward_flange = -1.0 if side == "left" else 1.0
    y_f = tape_circle_y + toward_flange * wheel.flange_tip_offset
    y_t = tape_circle_y + toward_flange * wheel.tread_centre_offset
    flange = ContactCandidate(body, (0.0, y_f, 0.0), (0.0, 1.0, 0.0),
                              radius=r0 + wheel.flange_height - wheel.flange_tip_radius,
                              rounding=wheel.flange_tip_radius, name=f"{side}_flange")
    tread = ContactCandidate(body, (0.0, y_t, 0.0), (0.0, 1.0, 0.0), radius=r0 - wheel.tread_edge_radius,
                             half_width=wheel.tread_half_width - wheel.tread_edge_radius,
                             rounding=wheel.tread_edge_radius, name=f"{side}_tread")
    return flange, tread


@dataclass(frozen=True)
class FlangeBackGeometry:
    """Back of the wheel flange as the obstacle layer sees it (guard-rail contact).

    Lateral offsets from the tape circle, positive toward the flange, as in
    :class:`WheelGeometry`. The flange back face is the plane of the wheel's
    inner side; in the profile frame it is ``y = flange_back_y`` for radii
    below ``r0 + edge_height``, where the profile leaves it (S1002: arc H,
    R 20.5 mm, tangent to the face at F = 9.519 mm)::

             axle side (smaller radius)
              |
        back  |  rim                                 z (profile frame, up = toward the axle)
        face  |                                      ^
              |____ r0 + edge_height  <- edge         |
              |    '.  flange-back rounding           +--> y (field side)
              |  (.)  '.  (profile_radius)
              |rho       \\___ flange tip
           face_offset from the tape circle

    Parameters
    ----------
    face_offset : float
        Tape circle to the back face [m] (S1002, LM: 0.070).
    edge_height : float
        Radius increase over r0 where the profile leaves the back face [m]
        (S1002: 0.009519).
    rounding : float
        Tube radius rho of the candidate torus [m]: the largest circle tangent
        to the back face at the edge that lies inside the profile (S1002:
        0.015733; limited by the flange flank), so the candidate never stands
        out of the real wheel.
    profile_radius : float
        Radius of the profile at the edge, the flange-back rounding [m] (S1002
        arc H: 0.0205); used for the Hertz constant.
    flange_thickness : float
        Back face to the flank at 10 mm below the tape-circle radius [m]
        (S1002: 0.0325, EN 13715).

    :func:`flange_back_geometry` computes all five from a wheel profile; the
    defaults are its S1002 values.
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"face_offset": "length", "edge_height": "length", "rounding": "length",
                                       "profile_radius": "length", "flange_thickness": "length"}

    face_offset: float = 0.070
    edge_height: float = 0.009519259302
    rounding: float = 0.015733214
    profile_radius: float = 0.0205
    flange_thickness: float = 0.0325

    def __post_init__(self):
        _p.positive("face_offset", self.face_offset, "m")
        _p.in_range("edge_height", self.edge_height, 0.0, 0.05, unit="m")
        _p.in_range("rounding", self.rounding, 0.0, self.face_offset, low_open=True, unit="m")
        _p.positive("profile_radius", self.profile_radius, "m")
        _p.in_range("flange_thickness", self.flange_thickness, 0.0, self.face_offset, low_open=True, unit="m")


def flange_back_geometry(profile, flange_depth: float = 0.010, fit_length: float = 0.002) -> FlangeBackGeometry:
    """The :class:`FlangeBackGeometry` of a wheel profile (:class:`workbench.contact.profiles.Profile`).

    * ``edge_height``: minus the profile's z at the back face (its first point);
    * ``profile_radius``: the circle through the edge point and the profile
      points at arc lengths ``fit_length / 2`` and ``fit_length`` from it;
    * ``rounding``: the largest rho for which the circle of centre
      ``(flange_back_y + rho, z_edge)`` is at least rho from every profile
      point (bisection to 1e-9 m);
    * ``flange_thickness``: back face to the flank where the profile is
      ``flange_depth`` below the tape circle (``z = -flange_depth``, after the tip).

    Raises
    ------
    ParameterError
        Not a wheel profile, or its first point is not on the back face.
    """
    kind = getattr(profile, "kind", None)
    if kind != "wheel":
        raise _p.ParameterError("profile", getattr(profile, "name", profile), "a wheel Profile")
    y = np.asarray(profile.y, dtype=float)
    z = np.asarray(profile.z, dtype=float)
    yb = float(profile.flange_back_y)
    if abs(y[0] - yb) > 1e-6:
        raise _p.ParameterError("profile", profile.name, "a wheel profile whose first point lies on the back face "
                                f"(first y = {y[0]:g} m, flange_back_y = {yb:g} m)")
    zt = float(z[0])
    sig = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))))
    p1 = np.array([np.interp(0.5 * fit_length, sig, y), np.interp(0.5 * fit_length, sig, z)])
    p2 = np.array([np.interp(fit_length, sig, y), np.interp(fit_length, sig, z)])
    p0 = np.array([y[0], zt])
    a, b, c = np.linalg.norm(p1 - p2), np.linalg.norm(p0 - p2), np.linalg.norm(p0 - p1)
    cross = abs((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]))
    r_profile = a * b * c / (2.0 * cross) if cross > 0.0 else math.inf

    def clear(rho):
        return float(np.min(np.hypot(y - (yb + rho), z - zt))) - rho >= -1e-9

    lo, hi = 0.0, 0.05
    while hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if clear(mid) else (lo, mid)
    tip = int(np.argmin(z))
    zz, yy = z[tip:], y[tip:]
    k = np.flatnonzero((zz[:-1] <= -flange_depth) & (zz[1:] > -flange_depth))
    if k.size == 0:
        raise _p.ParameterError("flange_depth", flange_depth, "a depth the flank of the profile reaches", "m")
    i = int(k[0])
    y_f = yy[i] + (yy[i + 1] - yy[i]) * (-flange_depth - zz[i]) / (zz[i + 1] - zz[i])
    return FlangeBackGeometry(face_offset=-yb, edge_height=-zt, rounding=float(lo), profile_radius=float(r_profile),
                              flange_thickness=float(y_f - yb))


def flange_back_candidate(body: int, side: str, tape_circle_y: float, r0: float,
                          back: FlangeBackGeometry = FlangeBackGeometry()) -> ContactCandidate:
    """The candidate of the back of one wheel's flange: a torus whose outer side is the back face.

    Core circle radius ``r0 + edge_height`` (the edge of the back face) in the
    wheel plane, tube radius ``rounding``, centred ``face_offset - rounding``
    from the tape circle toward the flange: its extreme point toward the
    track centre lies on the back face at the edge radius, and the whole tube
    lies inside the wheel profile.

    Against a guard-rail head (a round bar on the head line, or a box whose
    side-view rectangle the core disc overlaps) the distance is, while the
    head line is higher than the lower edge of the back face (``H_gt >
    z_wheel - edge_height`` for a wheel lifted by z_wheel), exactly the gap
    between the flat back face and the head: for the bar at the end of the
    chord the head line cuts from the face, so a yawed wheel (angle of attack)
    touches ahead of or behind its axle; the box neglects the yaw and puts the
    contact below the axle. When the wheel has lifted further, the tube
    (the flange-back rounding) takes over; the flange tip is the
    :func:`wheel_candidates` torus. The ballast is off for this candidate (the
    flange-tip torus reaches lower and carries it; no double counting).

    The flange-tip torus of the same wheel stands ``face_offset -
    flange_tip_offset - flange_tip_radius`` (S1002: 3 mm) inside the back face,
    so a guard rail at clearance L_gb touches it only after a penetration of
    3 mm (about 700 kN against 250 MN/m). Meant for sets of guard-rail features:
    against the running-rail boxes of :func:`track_obstacles` the tube of a
    centred S1002 wheelset is 6.2 mm from the rail (the real flank touches
    at ~5 mm of shift).

    Parameters
    ----------
    body : int
        Wheelset body index.
    side : str
        ``"left"`` (flange toward -y) or ``"right"`` (flange toward +y).
    tape_circle_y : float
        Lateral position of the tape circle in the wheelset frame [m]
        (``+-(back_to_back / 2 + face_offset)``).
    r0 : float
        Tape-circle radius [m].
    back : FlangeBackGeometry
    """
    _p.choice("side", side, ("left", "right"))
    r0 = _p.positive("r0", r0, "m")
    _p.finite("tape_circle_y", tape_circle_y, "m")
    toward_flange = -1.0 if side == "left" else 1.0
    y_c = tape_circle_y + toward_flange * (back.face_offset - back.rounding)
    return ContactCandidate(body, (0.0, y_c, 0.0), (0.0, 1.0, 0.0), radius=r0 + back.edge_height, half_width=0.0,
                            rounding=back.rounding, ballast=False, name=f"{side}_flange_back")
