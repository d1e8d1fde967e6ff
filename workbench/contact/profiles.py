r"""Wheel and rail profiles: built-in definitions, file loaders and the ``get_profile`` entry point.

A profile is the cross-section curve of a wheel tread or a rail head, stored as
points (y, z) in metres in the *profile frame* of that wheel or rail::

        wheel (material above)                 z up
     back face |      flange       tread        ^
               |  __                            |
               | /  \      ___________________  +----> y (toward the field side)
               |/    \____/   tape circle y=0
              -70 mm   tip
                      __________
                     /   crown  \             rail (material below), crown top z = 0
                    /            \
              gauge side  y=0   field side

- ``y`` lateral, positive toward the **field side** (away from the track
  centre), for wheels and rails alike. Left and right wheels/rails use the same
  profile; the contact geometry mirrors it for the right side.
- ``z`` up. Wheels: ``z = -(r - r0)``, i.e. minus the radius increase over the
  nominal rolling radius r0, with ``y = 0`` on the nominal rolling (tape)
  circle; the flange back face is a vertical plane at ``flange_back_y``
  (-70 mm for S1002 and LM: tape circle 70 mm from the back face). Rails:
  built-in rails are upright (not inclined), ``y = 0`` on the rail's vertical
  axis and ``z = 0`` at the crown top; rails read from a file keep the file's
  origin and may already carry a cant (``inclination_included``).

Built-in profiles (``builtin_names()``), shipped as point files in
``data/profiles/`` so that a fresh install needs nothing from outside the
repository (``data/profiles/make_profiles.py`` writes the CSV files from the
constructors here):

========================  ==================================================================
``S1002``                 wheel, UIC/EN 13715 S1002 from its piecewise analytic definition
``60E1`` (``UIC60``)      rail, EN 13674-1 60E1 head: R300/R80/R13 arcs and 1:20 flank
``LM``                    wheel, Chinese LM worn-type tread -- *approximate: reconstructed
                          from key dimensions, not the TB/T drawing*
``CHN60``                 rail, Chinese 60 kg/m head -- *approximate: reconstructed from key
                          dimensions, not the TB/T drawing*
``MBench_S1002_v3``       wheel, Manchester benchmark S1002 (SIMPACK .prw, CONTACT, Apache-2.0)
``MBench_UIC60_v3``       rail, Manchester benchmark UIC60, canted 1:40 in the file (.prr)
========================  ==================================================================

References
----------
H. Netter (DLR), piecewise representation of S1002 used in the ODE/DAE
"wheelset" benchmark; coefficients as in ``../shared/reference/wheel_S1002_definition.csv``.
EN 13674-1 60E1 head radii as encoded in github.com/rohrbecka/EN13674 (P60E1.swift).
E.A.H. Vollebregt, CONTACT (github.com/eve70a/CONTACT, examples/MBench_*), Apache-2.0;
the Manchester benchmark: P. Shackleton, S. Iwnicki, Vehicle System Dynamics 46 (2008).
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from workbench.params import UNITS, ParameterError, choice, data_path, finite, in_range, positive

__all__ = [
    "APPROXIMATE_MARK",
    "MIN_POINTS",
    "Profile",
    "ProfileError",
    "builtin_names",
    "chn60_approximate",
    "get_profile",
    "lm_approximate",
    "load_csv",
    "load_simpack",
    "profile_data_dir",
    "rail_60e1",
    "rail_head_contour",
    "s1002",
    "s1002_radius_offset",
    "save_csv",
    "RailHead",
]

MIN_POINTS = 10
"""Fewest points a profile may have: fewer cannot describe a tread and a flange."""

APPROXIMATE_MARK = "approximate: reconstructed from key dimensions, not the TB/T drawing"
"""The words every reconstructed (not officially defined) profile carries."""

KINDS = ("wheel", "rail")


class ProfileError(ValueError):
    """A profile file or point set that cannot be used; the message names the file and line."""


@dataclass(frozen=True, eq=False)
class Profile:
    """Cross-section curve of a wheel or rail, as points in its profile frame.

    Parameters
    ----------
    name : str
        Short name (``"S1002"``).
    kind : {"wheel", "rail"}
    y : array_like
        Lateral coordinates [m], strictly increasing, positive toward the field side.
    z : array_like
        Vertical coordinates [m], up. Wheels: ``-(r - r0)``; rails: 0 at the crown
        top for the built-in ones.
    source : str
        Where the points come from (definition, file, standard, ``assumed``).
    licence : str
        Licence of the data (``"public definition"``, ``"Apache-2.0"``, ...).
    flange_back_y : float, optional
        Wheels only: lateral position of the flange back face (the wheel's inner
        face) [m] in the profile frame, at or below ``y[0]``; -0.070 for S1002.
    inclination_included : float
        Rails only: cant (tan of the angle, e.g. 1/40) already contained in the
        points; 0 for an upright rail. The contact geometry refuses to add a
        second inclination on top of it.
    approximate : bool
        True for profiles reconstructed from key dimensions rather than an
        official definition; ``note`` then says how.
    note : str
        Free text: frame details, assumptions.
    origin : str
        File the points were read from (used in error messages), empty otherwise.
    """

    name: str
    kind: str
    y: np.ndarray
    z: np.ndarray
    source: str
    licence: str
    flange_back_y: float | None = None
    inclination_included: float = 0.0
    approximate: bool = False
    note: str = ""
    origin: str = field(default="", repr=False)  # file the points came from, for error messages

    def __post_init__(self):
        where = self.origin or f"profile {self.name!r}"
        choice("kind", self.kind, KINDS)
        y = np.array(self.y, dtype=float).ravel()
        z = np.array(self.z, dtype=float).ravel()
        if y.shape != z.shape:
            raise ProfileError(f"{where}: y has {y.size} points but z has {z.size}")
        _check_points(y, z, where, lines=None)
        y.setflags(write=False)
        z.setflags(write=False)
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)
        if self.kind == "wheel":
            if self.flange_back_y is None:
                raise ParameterError("flange_back_y", None, "given for a wheel profile (the back face position)", "m")
            fb = finite("flange_back_y", self.flange_back_y, "m")
            if not (y[0] - 0.01 <= fb <= y[0] + 1e-9):
                # the back face bounds the profile on the flange side; 10 mm leeway covers
                # files whose first point lies on the back rounding rather than on the face
                raise ParameterError("flange_back_y", fb,
                                     f"in [{y[0] - 0.01:.4f}, {y[0]:.4f}] (at or just before the first point)", "m")
            object.__setattr__(self, "flange_back_y", fb)
        else:
            if self.flange_back_y is not None:
                raise ParameterError("flange_back_y", self.flange_back_y, "None for a rail profile")
        inc = in_range("inclination_included", self.inclination_included, 0.0, 0.1)
        if self.kind == "wheel" and inc != 0.0:
            raise ParameterError("inclination_included", inc, "0 for a wheel profile")
        object.__setattr__(self, "inclination_included", inc)

    @property
    def n_points(self) -> int:
        return int(self.y.size)

    @property
    def flange_tip(self) -> tuple[float, float]:
        """(y, z) of the lowest point of the wheel [m]: the flange tip for a flanged wheel."""
        if self.kind != "wheel":
            raise ParameterError("kind", self.kind, "'wheel' for a flange tip")
        i = int(np.argmin(self.z))
        return float(self.y[i]), float(self.z[i])

    def __repr__(self) -> str:
        tag = " approximate" if self.approximate else ""
        return (f"Profile({self.name!r}, {self.kind}{tag}, {self.n_points} points, "
                f"y {self.y[0] * 1e3:.2f}..{self.y[-1] * 1e3:.2f} mm)")


def _check_points(y: np.ndarray, z: np.ndarray, where: str, lines) -> None:
    """Raise ProfileError for too few points, non-finite values or non-monotonic y."""

    def at(i):
        return f"{where}:{lines[i]}" if lines is not None else f"{where}, point {i}"

    if y.size < MIN_POINTS:
        raise ProfileError(f"{where}: {y.size} points, a profile needs at least {MIN_POINTS}")
    bad = ~(np.isfinite(y) & np.isfinite(z))
    if bad.any():
        i = int(np.argmax(bad))
        raise ProfileError(f"{at(i)}: non-finite value (y={float(y[i])}, z={float(z[i])})")
    dy = np.diff(y)
    if not (dy > 0).all():
        i = int(np.argmax(~(dy > 0))) + 1
        raise ProfileError(f"{at(i)}: y is not strictly increasing (y = {float(y[i - 1]):.9g} then {float(y[i]):.9g} m); "
                           "a profile must be a single-valued curve ordered across the section")


# ---------------------------------------------------------------------------------------------
# S1002 wheel: piecewise analytic definition (s, F in mm)
# ---------------------------------------------------------------------------------------------

# Section, s_from, s_to, type, coefficients. s [mm] from the tape circle, >0 toward the field
# side; F [mm] radius increase. Values from ../shared/reference/wheel_S1002_definition.csv
# (H. Netter's representation; confirmed there against MBench_S1002_v3.prw within 1.6e-6 mm).
_S1002_SECTIONS = (
    ("A", 32.15796, 60.0, "line", (1.364323640, -0.066666667)),
    ("B", -26.0, 32.15796, "poly", (0.0, -3.358537058e-02, 1.565681624e-03, -2.810427944e-05, 5.844240864e-08,
                                    -1.562379023e-08, 5.309217349e-15, -5.957839843e-12, 2.646656573e-13)),
    ("C", -35.0, -26.0, "poly", (-4.320221063e+03, -1.038384026e+03, -1.065501873e+02, -6.051367875,
                                 -2.054332446e-01, -4.169739389e-03, -4.687195829e-05, -2.252755540e-07)),
    ("D", -38.426669071, -35.0, "arc_concave", (16.446, 13.0, 26.210665)),
    ("E", -39.764473993, -38.426669071, "line", (-93.576667419, -2.747477419)),
    ("F", -49.662510381, -39.764473993, "arc_convex", (8.834924130, 20.0, 58.558326413)),
    ("G", -62.764705882, -49.662510381, "arc_convex", (16.0, 12.0, 55.0)),
    ("H", -70.0, -62.764705882, "arc_convex", (9.519259302, 20.5, 49.5)),
)
S1002_RANGE_MM = (-70.0, 60.0)


def s1002_radius_offset(s_mm) -> np.ndarray:
    """Radius increase F(s) of the S1002 wheel over the nominal rolling radius [mm].

    Parameters
    ----------
    s_mm : array_like
        Lateral coordinate from the tape circle [mm], positive toward the field
        side, in [-70, 60] (flange back face at -70).

    Returns
    -------
    numpy.ndarray
        F [mm]; the wheel radius is r0 + F. F = 28 mm at the flange tip (s = -55).

    References
    ----------
    H. Netter (DLR), S1002 representation used in the ODE/DAE test set "wheelset"
    benchmark; ../shared/reference/wheel_S1002_definition.csv (sections A-H).
    """
    s = np.asarray(s_mm, dtype=float)
    lo, hi = S1002_RANGE_MM
    if np.any(~np.isfinite(s)) or np.any(s < lo - 1e-9) or np.any(s > hi + 1e-9):
        raise ParameterError("s_mm", s.min() if s.size else s, f"finite and in [{lo}, {hi}]", "mm")
    s = np.clip(s, lo, hi)
    out = np.full(s.shape, np.nan)
    # later sections win at shared end points: order A..H walks from field to flange back
    for _, a, b, kind, c in _S1002_SECTIONS:
        m = (s >= a) & (s <= b)
        if not m.any():
            continue
        x = s[m]
        if kind in ("line", "poly"):
            out[m] = np.polynomial.polynomial.polyval(x, c)
        elif kind == "arc_concave":
            out[m] = c[0] - np.sqrt(np.maximum(c[1] ** 2 - (x + c[2]) ** 2, 0.0))
        else:
            out[m] = c[0] + np.sqrt(np.maximum(c[1] ** 2 - (x + c[2]) ** 2, 0.0))
    return out


def _resample_by_arc_length(yd: np.ndarray, zd: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Points at (nearly) uniform arc length ``step`` along a dense polyline, end points kept."""
    seg = np.hypot(np.diff(yd), np.diff(zd))
    sig = np.concatenate(([0.0], np.cumsum(seg)))
    n = max(int(math.ceil(sig[-1] / step)), MIN_POINTS)
    targets = np.linspace(0.0, sig[-1], n + 1)
    return np.interp(targets, sig, yd), np.interp(targets, sig, zd)


def s1002(step_mm: float = 0.1) -> Profile:
    """S1002 wheel profile from its piecewise analytic definition.

    Parameters
    ----------
    step_mm : float
        Spacing of the points along the curve [mm]; 0.1 mm keeps the cubic
        spline through them within 1e-5 mm of the definition.

    Returns
    -------
    Profile
        Wheel profile, y from -70 mm (flange back face) to +60 mm, z = -F.

    References
    ----------
    H. Netter (DLR), S1002 representation (ODE/DAE "wheelset" benchmark);
    EN 13715 profile S1002 (flange height 28 mm, thickness 32.5 mm, qR 10.8 mm).
    """
    step = positive("step_mm", step_mm, "mm")
    lo, hi = S1002_RANGE_MM
    # dense in s, and geometrically refined toward the vertical back face at s = -70
    s = np.unique(np.concatenate((lo + np.geomspace(1e-10, 1.0, 400), np.arange(lo, hi, 1e-3), [lo, hi])))
    s = s[(s >= lo) & (s <= hi)]
    F = s1002_radius_offset(s)
    yy, zz = _resample_by_arc_length(s, -F, step)
    return Profile(
        name="S1002", kind="wheel", y=yy * 1e-3, z=zz * 1e-3,
        source="S1002 (EN 13715 / UIC-ORE) evaluated from H. Netter's piecewise analytic definition "
               "(../shared/reference/wheel_S1002_definition.csv)",
        licence="public definition (coefficients published in the ODE/DAE test-set literature)",
        flange_back_y=-0.070,
        note="frame: y from the tape circle (70 mm from the back face), + toward the field side; z = -(r - r0)",
    )


# ---------------------------------------------------------------------------------------------
# Chains of arcs and lines (rail heads, reconstructed LM)
# ---------------------------------------------------------------------------------------------

def _arc_points(c, R, a0, a1, n=None):
    n = n or max(int(abs(a1 - a0) * R / 1e-3) + 2, 3)
    a = np.linspace(a0, a1, n)
    return c[0] + R * np.cos(a), c[1] + R * np.sin(a)


def _line_points(p0, p1, n=None):
    L = math.hypot(p1[0] - p0[0], p1[1] - p0[1])
    n = n or max(int(L / 1e-3) + 2, 3)
    t = np.linspace(0.0, 1.0, n)
    return p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1])


def _join(parts):
    ys, zs = [], []
    for k, (y, z) in enumerate(parts):
        ys.append(y if k == 0 else y[1:])
        zs.append(z if k == 0 else z[1:])
    return np.concatenate(ys), np.concatenate(zs)


@dataclass(frozen=True)
class RailHead:
    """Rail head contour of tangent-continuous arcs and a straight flank (symmetric head).

    Crown arc ``r_crown`` (centre on the rail axis) to ``y_crown_end``, shoulder
    arc ``r_shoulder`` tangent to it, gauge-corner arc ``r_corner`` tangent to the
    shoulder and to a flank line of inclination ``flank_slope`` (horizontal per
    vertical, 1/20) through the point (``flank_y``, ``flank_z``), which continues
    down to ``z_bottom``. All lengths in mm, upright rail, z = 0 at the crown top.
    """

    r_crown: float = 300.0
    r_shoulder: float = 80.0
    r_corner: float = 13.0
    y_crown_end: float = 10.228
    flank_y: float = 35.9998
    flank_z: float = -14.3
    flank_slope: float = 1.0 / 20.0
    z_bottom: float = -37.49

    def __post_init__(self):
        for name in ("r_crown", "r_shoulder", "r_corner", "y_crown_end", "flank_y"):
            positive(name, getattr(self, name), "mm")
        if not self.r_crown > self.r_shoulder > self.r_corner:
            raise ParameterError("r_shoulder", self.r_shoulder,
                                 f"between r_corner={self.r_corner} and r_crown={self.r_crown}", "mm")
        in_range("flank_slope", self.flank_slope, 0.0, 0.5)
        if not self.z_bottom < self.flank_z < 0.0:
            raise ParameterError("flank_z", self.flank_z, f"in ({self.z_bottom}, 0)", "mm")

    def solve(self) -> dict:
        """Centres and tangent points of the contour (field side, mm)."""
        R0, R1, R2 = self.r_crown, self.r_shoulder, self.r_corner
        c0 = np.array([0.0, -R0])
        p1 = np.array([self.y_crown_end, -R0 + math.sqrt(R0 ** 2 - self.y_crown_end ** 2)])
        c1 = p1 - R1 * (p1 - c0) / R0  # shoulder centre on the crown normal (internal tangency)
        al = math.atan(self.flank_slope)
        d = np.array([math.sin(al), -math.cos(al)])  # down the flank, outward
        m = np.array([-math.cos(al), -math.sin(al)])  # normal into the head
        q = np.array([self.flank_y, self.flank_z])
        w = q + R2 * m - c1  # corner centre q + t d + R2 m at distance R1 - R2 from c1
        b, cq = 2.0 * (w @ d), w @ w - (R1 - R2) ** 2
        disc = b * b - 4.0 * cq
        if disc < 0.0:
            raise ParameterError("flank_y", self.flank_y,
                                 "such that the corner arc can be tangent to shoulder and flank", "mm")
        roots = [(-b + sg * math.sqrt(disc)) / 2.0 for sg in (1.0, -1.0)]
        t = min(roots, key=abs)  # the tangent point nearest the given flank point
        c2 = q + t * d + R2 * m
        p2 = c1 + R1 * (c2 - c1) / (R1 - R2)  # shoulder / corner tangent point
        p3 = q + t * d  # corner / flank tangent point
        p4 = p3 + d * (p3[1] - self.z_bottom) / math.cos(al)
        if not (p1[0] < p2[0] < p3[0] and p3[1] < p2[1] < p1[1]):
            raise ParameterError("flank_y", self.flank_y, "giving the arcs in the order crown, shoulder, corner", "mm")
        return {"c_crown": c0, "p_crown_shoulder": p1, "c_shoulder": c1, "p_shoulder_corner": p2,
                "c_corner": c2, "p_corner_flank": p3, "p_flank_bottom": p4}

    def points(self, step_mm: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
        """(y, z) [mm] from the gauge-side flank bottom over the crown to the field-side flank bottom."""
        g = self.solve()
        c0, c1, c2 = g["c_crown"], g["c_shoulder"], g["c_corner"]
        p1, p2, p3, p4 = g["p_crown_shoulder"], g["p_shoulder_corner"], g["p_corner_flank"], g["p_flank_bottom"]
        ang = lambda c, p: math.atan2(p[1] - c[1], p[0] - c[0])  # noqa: E731
        half = _join([
            _arc_points(c0, self.r_crown, math.pi / 2, ang(c0, p1)),
            _arc_points(c1, self.r_shoulder, ang(c1, p1), ang(c1, p2)),
            _arc_points(c2, self.r_corner, ang(c2, p2), ang(c2, p3)),
            _line_points(p3, p4),
        ])
        y = np.concatenate((-half[0][:0:-1], half[0]))
        z = np.concatenate((half[1][:0:-1], half[1]))
        return _resample_by_arc_length(y, z, step_mm)


def rail_head_contour(head: RailHead, *, name: str, source: str, licence: str, approximate: bool = False,
                      note: str = "", step_mm: float = 0.1) -> Profile:
    """Upright rail profile from a ``RailHead`` definition (points every ``step_mm`` of arc)."""
    y, z = head.points(positive("step_mm", step_mm, "mm"))
    return Profile(name=name, kind="rail", y=y * 1e-3, z=z * 1e-3, source=source, licence=licence,
                   approximate=approximate, note=note)


def rail_60e1(step_mm: float = 0.1) -> Profile:
    """60E1 (UIC60) rail head from its arc definition: R300 crown, R80, R13 corner, 1:20 flank.

    Parameters
    ----------
    step_mm : float
        Spacing of the points along the contour [mm].

    Returns
    -------
    Profile
        Upright rail, y from the rail axis (+ field side), z = 0 at the crown
        top, down to the flank bottom at z = -37.49 mm (head underside not included).

    References
    ----------
    EN 13674-1 60E1 as encoded in github.com/rohrbecka/EN13674 (P60E1.swift);
    tangent points derived in ../shared/reference/rail_60E1_head_geometry.csv.
    """
    return rail_head_contour(
        RailHead(), name="60E1", step_mm=step_mm,
        source="60E1 (EN 13674-1) head arcs R300/R80/R13 + 1:20 flank, radii and R300 extent from "
               "rohrbecka/EN13674 P60E1.swift, tangent points derived (../shared/reference/rail_60E1_head_geometry.csv)",
        licence="public definition (dimensions of a standard profile)",
        note="frame: upright rail, y from the rail axis, + toward the field side; z = 0 at the crown top; "
             "head only, down to the bottom of the 1:20 flank",
    )


CHN60_HEAD = RailHead(flank_y=36.5)
"""Chinese 60 kg/m head as reconstructed: 60E1 radii (R300 crown to |y| = 10.228 mm, R80,
R13), 1:20 flank, head width 73 mm taken at the corner/flank tangency level of 60E1 (z = -14.3 mm).
The 73 mm head width is from a trade article (chinarailfastener.com, see
../shared/reference/rail_section_properties.csv); radii and their extents are assumed
equal to 60E1 (the reference records R300/R80/R13 from memory of Chinese literature,
unconfirmed, and a conflicting R250 crown claim)."""


def chn60_approximate(step_mm: float = 0.1) -> Profile:
    """Chinese 60 kg/m rail head -- approximate: reconstructed from key dimensions, not the TB/T drawing.

    Not the official drawing (GB 2585 / TB/T 2344): R300/R80/R13 arcs and the
    1:20 flank of 60E1, widened to a 73 mm head (see ``CHN60_HEAD``).

    Parameters
    ----------
    step_mm : float
        Spacing of the points along the contour [mm].

    Returns
    -------
    Profile
        Upright rail in the same frame as ``rail_60e1``; ``approximate`` is True.

    References
    ----------
    ../shared/reference/rail_section_properties.csv (CHN60 row and notes);
    ../shared/reference/rail_60E1_head_geometry.csv (arc layout).
    """
    return rail_head_contour(
        CHN60_HEAD, name="CHN60", step_mm=step_mm, approximate=True,
        source=f"{APPROXIMATE_MARK}; 60E1 radii R300/R80/R13 and 1:20 flank (assumed), head width 73 mm "
               "(chinarailfastener.com article, unconfirmed)",
        licence="reconstruction by the workbench (no licence restriction)",
        note=f"{APPROXIMATE_MARK}. Frame as 60E1: upright, y from the rail axis (+ field side), z = 0 at the crown top",
    )


# ---------------------------------------------------------------------------------------------
# LM wheel, reconstructed from key dimensions
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class LMDimensions:
    """Key dimensions of the reconstructed LM tread [mm, -], with their status.

    Given (../shared/reference/wheel_profiles_other.csv, recalled, unconfirmed):
    flange height 27, flange thickness 32, tape circle 70 mm from the back face,
    rim width 135, tread arcs R100 / R500 / R220 with a 1:8 outer chamfer, flange
    arcs R14 / R18.
    Assumed by the workbench (no source): which arc sits where (R500 through the
    tape circle, R100 toward the flange, R220 toward the field side; R14 flange
    tip, R18 back rounding tangent to the back face, throat R14), the slope 1:20
    at the tape circle, the R500 extent |s| <= 20, a 70 deg flank, and the
    thickness measured 18 mm below the flange tip (as S1002 and the old Chinese
    tyre profile are measured).
    """

    flange_height: float = 27.0
    flange_thickness: float = 32.0
    thickness_depth_below_tip: float = 18.0
    flange_angle_deg: float = 70.0
    tape_slope: float = 1.0 / 20.0
    r_tread: float = 500.0
    r_root: float = 100.0
    r_field: float = 220.0
    r_throat: float = 14.0
    r_tip: float = 14.0
    r_back: float = 18.0
    s_tread_inner: float = -20.0
    s_tread_outer: float = 20.0
    chamfer_slope: float = 1.0 / 8.0
    s_outer_edge: float = 65.0


def _lm_chain(d: LMDimensions, offset: float) -> dict:
    """Geometry of the LM chain for a flank line shifted by ``offset`` along its normal (s, F in mm)."""
    k = math.tan(math.radians(d.flange_angle_deg))
    c = d.tape_slope * d.r_tread / math.sqrt(1.0 + d.tape_slope ** 2)
    c500 = np.array([c, math.sqrt(d.r_tread ** 2 - c ** 2)])  # concave tread arc through (0, 0)
    f500 = lambda s: c500[1] - math.sqrt(d.r_tread ** 2 - (s - c500[0]) ** 2)  # noqa: E731
    pa = np.array([d.s_tread_inner, f500(d.s_tread_inner)])
    c100 = pa + d.r_root * (c500 - pa) / d.r_tread
    dirn = np.array([1.0, -k]) / math.hypot(1.0, k)  # flank, toward the tread
    nrm = np.array([k, 1.0]) / math.hypot(1.0, k)  # flank normal, out of the material
    l0 = np.array([-70.0 + d.flange_thickness, d.flange_height - d.thickness_depth_below_tip]) + offset * nrm
    w = l0 + d.r_throat * nrm - c100
    b, cq = 2.0 * (w @ dirn), w @ w - (d.r_root - d.r_throat) ** 2
    disc = b * b - 4.0 * cq
    if disc < 0.0:
        raise ParameterError("LMDimensions", d, "a throat arc tangent to the root arc and the flank")
    t = (-b + math.sqrt(disc)) / 2.0
    cth = l0 + t * dirn + d.r_throat * nrm
    p_root_throat = c100 + d.r_root * (cth - c100) / (d.r_root - d.r_throat)
    p_throat_flank = l0 + t * dirn
    tt = (d.flange_height - d.r_tip - (l0[1] - d.r_tip * nrm[1])) / dirn[1]
    ctip = l0 + tt * dirn - d.r_tip * nrm
    p_flank_tip = l0 + tt * dirn
    dx = -70.0 + d.r_back - ctip[0]
    if abs(dx) > d.r_back - d.r_tip:
        raise ParameterError("LMDimensions", d, "a back rounding arc that meets both the tip arc and the back face")
    cback = np.array([-70.0 + d.r_back, ctip[1] - math.sqrt((d.r_back - d.r_tip) ** 2 - dx ** 2)])
    p_back_tip = cback + d.r_back * (ctip - cback) / (d.r_back - d.r_tip)
    pb = np.array([d.s_tread_outer, f500(d.s_tread_outer)])
    c220 = pb + d.r_field * (pb - c500) / d.r_tread  # convex field arc, opposite side
    ach = math.atan(d.chamfer_slope)
    p_field_chamfer = c220 + d.r_field * np.array([math.sin(ach), math.cos(ach)])
    p_edge = np.array([d.s_outer_edge, p_field_chamfer[1] - (d.s_outer_edge - p_field_chamfer[0]) * d.chamfer_slope])
    return dict(c500=c500, pa=pa, c100=c100, cth=cth, p_root_throat=p_root_throat, p_throat_flank=p_throat_flank,
                ctip=ctip, p_flank_tip=p_flank_tip, cback=cback, p_back_tip=p_back_tip, pb=pb, c220=c220,
                p_field_chamfer=p_field_chamfer, p_edge=p_edge, back_start=np.array([-70.0, cback[1]]))


def _lm_points(d: LMDimensions, g: dict) -> tuple[np.ndarray, np.ndarray]:
    """Dense (s, F) [mm] of the LM chain from the back face to the outer edge."""
    ang = lambda c, p: math.atan2(p[1] - c[1], p[0] - c[0])  # noqa: E731
    return _join([
        _arc_points(g["cback"], d.r_back, math.pi, ang(g["cback"], g["p_back_tip"])),
        _arc_points(g["ctip"], d.r_tip, ang(g["ctip"], g["p_back_tip"]), ang(g["ctip"], g["p_flank_tip"])),
        _line_points(g["p_flank_tip"], g["p_throat_flank"]),
        _arc_points(g["cth"], d.r_throat, ang(g["cth"], g["p_throat_flank"]), ang(g["cth"], g["p_root_throat"])),
        _arc_points(g["c100"], d.r_root, ang(g["c100"], g["p_root_throat"]), ang(g["c100"], g["pa"])),
        _arc_points(g["c500"], d.r_tread, ang(g["c500"], g["pa"]), ang(g["c500"], g["pb"])),
        _arc_points(g["c220"], d.r_field, ang(g["c220"], g["pb"]), ang(g["c220"], g["p_field_chamfer"])),
        _line_points(g["p_field_chamfer"], g["p_edge"]),
    ])


def _lm_thickness(d: LMDimensions, offset: float) -> float:
    s, F = _lm_points(d, _lm_chain(d, offset))
    level = d.flange_height - d.thickness_depth_below_tip
    flank = (s > s[np.argmax(F)]) & (s < 0.0)  # the field-facing side of the flange
    ss, FF = s[flank], F[flank]
    return float(np.interp(level, FF[::-1], ss[::-1])) + 70.0  # F decreases along the flank


def lm_approximate(step_mm: float = 0.1, dims: LMDimensions = LMDimensions()) -> Profile:
    """Chinese LM wheel profile -- approximate: reconstructed from key dimensions, not the TB/T drawing.

    Not the official drawing (TB/T 449): a tangent-continuous chain built from
    the published radii and dimensions in ``LMDimensions`` (see its docstring for
    what is given and what is assumed). The flank line is placed so that the
    flange thickness, measured ``thickness_depth_below_tip`` below the tip, is
    ``flange_thickness``.

    Parameters
    ----------
    step_mm : float
        Spacing of the points along the curve [mm].
    dims : LMDimensions
        Dimensions of the reconstruction.

    Returns
    -------
    Profile
        Wheel profile in the S1002 frame (tape circle 70 mm from the back face),
        ``approximate`` True.

    References
    ----------
    ../shared/reference/wheel_profiles_other.csv (LM key dimensions, recalled).
    """
    from scipy.optimize import brentq

    # the throat rounds the flank foot, so the line sits slightly inside the measuring point;
    # offsets beyond +-1 mm would pull the tip arc off the back rounding
    off = brentq(lambda o: _lm_thickness(dims, o) - dims.flange_thickness, -1.0, 1.0, xtol=1e-10)
    s, F = _lm_points(dims, _lm_chain(dims, off))
    yy, zz = _resample_by_arc_length(s, -F, positive("step_mm", step_mm, "mm"))
    return Profile(
        name="LM", kind="wheel", y=yy * 1e-3, z=zz * 1e-3, approximate=True,
        source=f"{APPROXIMATE_MARK}; LM (TB/T 449) key dimensions from ../shared/reference/wheel_profiles_other.csv "
               "(flange height 27, thickness 32, R100/R500/R220 tread, 1:8 chamfer, R14/R18 flange arcs; recalled), "
               "arc placement assumed (see workbench.contact.profiles.LMDimensions)",
        licence="reconstruction by the workbench (no licence restriction)",
        flange_back_y=-0.070,
        note=f"{APPROXIMATE_MARK}. Frame as S1002: y from the tape circle (70 mm from the back face), "
             "+ toward the field side; z = -(r - r0)",
    )


# ---------------------------------------------------------------------------------------------
# Files: CSV and SIMPACK .prw / .prr
# ---------------------------------------------------------------------------------------------

# the length units a CSV header may name (factors from the one table, workbench.params.units)
_UNITS = {u: UNITS[u][0] for u in ("mm", "m")}
_COLUMN = re.compile(r"^\s*([yz])\s*(?:_|\[|\()\s*([A-Za-z]+)\s*[\])]?\s*$")
_META_KEYS = ("name", "kind", "source", "licence", "flange_back_y_mm", "flange_back_y_m",
              "inclination_included", "approximate", "note")


def load_csv(path, *, name: str | None = None, kind: str | None = None, flange_back_y: float | None = None,
             inclination_included: float | None = None) -> Profile:
    """Profile from a CSV file of (y, z) points, units taken from the header.

    Lines starting with ``#`` are comments; ``# key: value`` comment lines
    before the header may give ``name``, ``kind``, ``source``, ``licence``,
    ``flange_back_y_mm``, ``inclination_included``, ``approximate``, ``note``.
    The header names the columns with their unit, ``y_mm,z_mm`` or ``y_m,z_m``
    (also ``y [mm]`` / ``y (m)``); further columns are ignored. Points are in the
    profile frame of the module docstring.

    Parameters
    ----------
    path : str or Path
    name, kind : str, optional
        Override the file's metadata (``kind`` is required from one of them).
    flange_back_y : float, optional
        Wheels: back face position [m]; default from the file, else -0.070.
    inclination_included : float, optional
        Rails: cant already in the points (tan), default from the file, else 0.

    Returns
    -------
    Profile

    Raises
    ------
    ProfileError
        Unknown unit, missing column, unreadable number, NaN, too few points,
        non-monotonic y; the message names the file and line.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ProfileError(f"{path}: cannot read profile file ({exc.strerror})") from None
    meta: dict[str, str] = {}
    header = None
    ys, zs, lines = [], [], []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            m = re.match(r"#\s*([A-Za-z_]+)\s*:\s*(.*)$", line)
            if m and header is None and m.group(1).lower() in _META_KEYS:
                meta[m.group(1).lower()] = m.group(2).strip()
            continue
        cells = [c.strip() for c in line.split(",")]
        if header is None:
            header = _csv_header(cells, path, lineno)
            continue
        try:
            y, z = float(cells[header["y"][0]]), float(cells[header["z"][0]])
        except (ValueError, IndexError):
            raise ProfileError(f"{path}:{lineno}: cannot read a y, z pair from {raw!r}") from None
        ys.append(y * header["y"][1])
        zs.append(z * header["z"][1])
        lines.append(lineno)
    if header is None:
        raise ProfileError(f"{path}: no header row (expected e.g. 'y_mm,z_mm')")
    y, z = np.array(ys), np.array(zs)
    _check_points(y, z, str(path), lines)
    kind = kind or meta.get("kind")
    if kind is None:
        raise ProfileError(f"{path}: profile kind unknown; add '# kind: wheel' (or rail) or pass kind=")
    choice("kind", kind, KINDS)
    if flange_back_y is None and kind == "wheel":
        if "flange_back_y_mm" in meta:
            flange_back_y = _meta_float(meta, "flange_back_y_mm", path) * 1e-3
        elif "flange_back_y_m" in meta:
            flange_back_y = _meta_float(meta, "flange_back_y_m", path)
        else:
            flange_back_y = -0.070
    if inclination_included is None:
        inclination_included = _meta_float(meta, "inclination_included", path) if "inclination_included" in meta else 0.0
    return Profile(
        name=name or meta.get("name", path.stem), kind=kind, y=y, z=z,
        source=meta.get("source", f"file {path.name}"), licence=meta.get("licence", "unknown"),
        flange_back_y=flange_back_y if kind == "wheel" else None,
        inclination_included=inclination_included if kind == "rail" else 0.0,
        approximate=meta.get("approximate", "no").strip().lower() in ("yes", "true", "1"),
        note=meta.get("note", ""), origin=str(path),
    )


def _meta_float(meta, key, path) -> float:
    val = meta[key]
    if "/" in val:  # a slope written as 1/40
        num, _, den = val.partition("/")
        try:
            return float(num) / float(den)
        except (ValueError, ZeroDivisionError):
            pass
    try:
        return float(val)
    except ValueError:
        raise ProfileError(f"{path}: metadata {key!r} = {val!r} is not a number") from None


def _csv_header(cells, path, lineno) -> dict:
    cols = {}
    for i, cell in enumerate(cells):
        m = _COLUMN.match(cell)
        if not m:
            continue
        axis, unit = m.group(1).lower(), m.group(2)
        if unit.lower() not in _UNITS:
            raise ProfileError(f"{path}:{lineno}: unknown length unit {unit!r} in column {cell!r}; "
                               f"known units: {', '.join(_UNITS)}")
        cols.setdefault(axis, (i, _UNITS[unit.lower()]))
    missing = [a for a in ("y", "z") if a not in cols]
    if missing:
        raise ProfileError(f"{path}:{lineno}: header {','.join(cells)!r} has no column for {' and '.join(missing)} "
                           "with a unit (expected e.g. 'y_mm,z_mm' or 'y_m,z_m')")
    return cols


def save_csv(profile: Profile, path, *, header_comment: str = "") -> None:
    """Write a profile as a CSV of (y_mm, z_mm) with its metadata in ``# key: value`` lines."""
    path = Path(path)
    rows = [f"# {line}" for line in header_comment.splitlines()]
    rows += [f"# name: {profile.name}", f"# kind: {profile.kind}", f"# source: {profile.source}",
             f"# licence: {profile.licence}", f"# approximate: {'yes' if profile.approximate else 'no'}"]
    if profile.kind == "wheel":
        rows.append(f"# flange_back_y_mm: {profile.flange_back_y * 1e3:.6f}")
    else:
        rows.append(f"# inclination_included: {profile.inclination_included:.12g}")
    if profile.note:
        rows.append(f"# note: {profile.note}")
    rows.append("y_mm,z_mm")
    rows += [f"{y * 1e3:.7f},{z * 1e3:.7f}" for y, z in zip(profile.y, profile.z)]
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")


_SIMPACK_KEY = re.compile(r"^\s*([A-Za-z][\w.]*)\s*=\s*([^!]*?)\s*(?:!.*)?$")


def load_simpack(path, *, name: str | None = None, flange_back_y: float = -0.070,
                 inclination_included: float = 0.0, source: str | None = None,
                 licence: str = "unknown") -> Profile:
    """Profile from a SIMPACK ``.prw`` (wheel) or ``.prr`` (rail) file.

    Reads ``header.begin`` (``type``: 0 rail, 1 wheel), the ``spline.begin``
    processing flags and the ``point.begin`` ... ``point.end`` block of
    ``y z [weight]`` rows (``!`` starts a comment). The flags are applied in the
    order of their numbered comments in the file: 1 ``point.dist.min``
    (thinning), 2 ``shift.y/z``, 3 ``rotate`` (about x), 4 ``bound.*`` (only when
    min < max), 5 ``mirror.y/z``, 6 ``inversion``, 7 units (``units.len.f`` =
    user length per metre, ``units.ang.f`` = user angle per radian).

    Frame: after the flags, SIMPACK points have y toward the field side and z
    *down*; the workbench frame keeps y and flips z (checked on the Manchester
    files: with mirror.y applied, the S1002 .prw coincides with the analytic
    S1002 (s, F), and the UIC60 .prr has its gauge face at negative y).

    Parameters
    ----------
    path : str or Path
    name : str, optional
        Profile name, default the file stem.
    flange_back_y : float
        Wheels: back face position [m] in the file's frame (S1002 convention -0.070).
    inclination_included : float
        Rails: cant already in the points (tan); the Manchester UIC60 .prr is 1/40.
    source, licence : str, optional

    Returns
    -------
    Profile

    Raises
    ------
    ProfileError
        Missing blocks or flags, unreadable numbers, NaN, too few points,
        non-monotonic y; the message names the file and line.

    References
    ----------
    SIMPACK rail-wheel profile format as in the Manchester benchmark files of
    CONTACT (github.com/eve70a/CONTACT, examples/MBench_S1002_v3.prw, MBench_UIC60_v3.prr).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise ProfileError(f"{path}: cannot read profile file ({exc.strerror})") from None
    keys: dict[str, tuple[str, int]] = {}
    pts, lines = [], []
    in_points = False
    block = None
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("!"):
            continue
        low = line.lower()
        if low.startswith("point.begin"):
            in_points = True
            continue
        if low.startswith("point.end"):
            in_points = False
            continue
        if in_points:
            parts = line.split("!")[0].split()
            try:
                vals = [float(p) for p in parts]
            except ValueError:
                raise ProfileError(f"{path}:{lineno}: cannot read a point from {raw.strip()!r}") from None
            if len(vals) < 2:
                raise ProfileError(f"{path}:{lineno}: a point needs y and z, got {raw.strip()!r}")
            pts.append(vals[:2])
            lines.append(lineno)
            continue
        if low.endswith(".begin") or low.endswith(".end"):
            block = low.rsplit(".", 1)[0] if low.endswith(".begin") else None
            continue
        m = _SIMPACK_KEY.match(line)
        if m:
            keys[f"{block}.{m.group(1).lower()}" if block else m.group(1).lower()] = (m.group(2).strip(), lineno)
    if not pts:
        raise ProfileError(f"{path}: no point.begin ... point.end block with points")

    def num(key, default=None):
        if key not in keys:
            if default is None:
                raise ProfileError(f"{path}: SIMPACK key {key.split('.', 1)[-1]!r} missing")
            return default
        val, ln = keys[key]
        try:
            return float(val.strip("'\""))
        except ValueError:
            raise ProfileError(f"{path}:{ln}: {key.split('.', 1)[-1]} = {val!r} is not a number") from None

    ptype = num("header.type")
    if ptype not in (0.0, 1.0):
        raise ProfileError(f"{path}:{keys['header.type'][1]}: header type = {ptype:g}, expected 0 (rail) or 1 (wheel)")
    kind = "wheel" if ptype == 1.0 else "rail"
    if "spline.units.len.f" not in keys:
        raise ProfileError(f"{path}: unknown length unit: no 'units.len.f' (user length per metre) in spline block")
    f_len = num("spline.units.len.f")
    f_ang = num("spline.units.ang.f", 1.0)
    if not f_len > 0 or not f_ang > 0:
        raise ProfileError(f"{path}: unit factors must be > 0 (units.len.f={f_len}, units.ang.f={f_ang})")
    p = np.array(pts, dtype=float)
    ln = np.array(lines)
    bad = ~np.isfinite(p).all(axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        raise ProfileError(f"{path}:{ln[i]}: non-finite value in point {p[i].tolist()}")
    dmin = num("spline.point.dist.min", 0.0)
    if dmin > 0.0:
        keep = [0]
        for i in range(1, len(p)):
            if np.hypot(*(p[i] - p[keep[-1]])) >= dmin:
                keep.append(i)
        p, ln = p[keep], ln[keep]
    p = p + np.array([num("spline.shift.y", 0.0), num("spline.shift.z", 0.0)])
    rot = num("spline.rotate", 0.0) / f_ang
    if rot != 0.0:
        c, s = math.cos(rot), math.sin(rot)
        p = np.column_stack((c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]))
    for ax, col in (("y", 0), ("z", 1)):
        lo, hi = num(f"spline.bound.{ax}.min", 1.0), num(f"spline.bound.{ax}.max", 0.0)
        if lo < hi:
            m = (p[:, col] >= lo) & (p[:, col] <= hi)
            p, ln = p[m], ln[m]
    if num("spline.mirror.y", 0.0) == 1.0:
        p[:, 0] = -p[:, 0]
    if num("spline.mirror.z", 0.0) == 1.0:
        p[:, 1] = -p[:, 1]
    if num("spline.inversion", 0.0) == 1.0:
        p, ln = p[::-1], ln[::-1]
    y, z = p[:, 0] / f_len, -p[:, 1] / f_len  # SIMPACK z points down
    if y.size >= 2 and y[-1] < y[0]:
        y, z, ln = y[::-1], z[::-1], ln[::-1]  # the workbench orders points by increasing y
    _check_points(y, z, str(path), ln)
    comment = keys.get("spline.comment", ("", 0))[0].strip("'\"")
    return Profile(
        name=name or path.stem, kind=kind, y=y, z=z,
        source=source or f"SIMPACK file {path.name}" + (f" ({comment})" if comment else ""),
        licence=licence, flange_back_y=flange_back_y if kind == "wheel" else None,
        inclination_included=inclination_included if kind == "rail" else 0.0, origin=str(path),
    )


# ---------------------------------------------------------------------------------------------
# Built-in profiles and the entry point
# ---------------------------------------------------------------------------------------------

_MBENCH_SOURCE = ("Manchester contact benchmark v3 (Shackleton & Iwnicki 2008) profile from the open CONTACT "
                  "project, github.com/eve70a/CONTACT examples/")

_BUILTIN = {
    "S1002": ("S1002.csv", {}),
    "60E1": ("60E1.csv", {}),
    "LM": ("LM.csv", {}),
    "CHN60": ("CHN60.csv", {}),
    "MBench_S1002_v3": ("MBench_S1002_v3.prw", dict(flange_back_y=-0.070, licence="Apache-2.0",
                                                    source=_MBENCH_SOURCE + "MBench_S1002_v3.prw")),
    "MBench_UIC60_v3": ("MBench_UIC60_v3.prr", dict(inclination_included=1.0 / 40.0, licence="Apache-2.0",
                                                    source=_MBENCH_SOURCE + "MBench_UIC60_v3.prr (canted 1:40 in the file)")),
}
_ALIASES = {"UIC60": "60E1"}


def profile_data_dir() -> Path:
    """Folder of the shipped profile files (``data/profiles`` of the repository).

    ``WORKBENCH_PROFILE_DIR`` overrides it (an installed copy elsewhere).
    """
    env = os.environ.get("WORKBENCH_PROFILE_DIR")
    if env:
        return Path(env)
    return data_path("profiles")


def builtin_names() -> tuple[str, ...]:
    """Names ``get_profile`` knows, aliases included."""
    return tuple(_BUILTIN) + tuple(_ALIASES)


def get_profile(name_or_path) -> Profile:
    """Wheel or rail profile by built-in name or from a file.

    Parameters
    ----------
    name_or_path : str, Path or Profile
        A built-in name (``builtin_names()``: S1002, 60E1/UIC60, LM, CHN60,
        MBench_S1002_v3, MBench_UIC60_v3; case-insensitive), or the path of a
        ``.csv``, ``.prw`` or ``.prr`` file. A Profile is returned unchanged.

    Returns
    -------
    Profile

    Raises
    ------
    ParameterError
        Unknown name and no such file; the message lists the known names.
    ProfileError
        The file exists but cannot be used.
    """
    if isinstance(name_or_path, Profile):
        return name_or_path
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise ParameterError("name_or_path", name_or_path, "a profile name, a file path or a Profile")
    key = str(name_or_path)
    lookup = {k.lower(): k for k in _BUILTIN}
    lookup.update({a.lower(): t for a, t in _ALIASES.items()})
    if key.lower() in lookup:
        fname, kw = _BUILTIN[lookup[key.lower()]]
        path = profile_data_dir() / fname
        if not path.is_file():
            raise ProfileError(f"{path}: shipped profile file missing (regenerate with "
                               "'python data/profiles/make_profiles.py')")
        prof = load_simpack(path, name=lookup[key.lower()], **kw) if path.suffix in (".prw", ".prr") else load_csv(path)
        return prof
    path = Path(key)
    if path.is_file():
        suffix = path.suffix.lower()
        if suffix == ".csv":
            return load_csv(path)
        if suffix in (".prw", ".prr"):
            return load_simpack(path)
        raise ParameterError("name_or_path", key, "a .csv, .prw or .prr file")
    raise ParameterError("name_or_path", key, "a built-in profile name (" + ", ".join(builtin_names())
                         + ") or an existing .csv/.prw/.prr file")
