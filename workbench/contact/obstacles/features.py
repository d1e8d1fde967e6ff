"""Obstacle features in track coordinates: rounded boxes, planar faces and straight bars.

A feature is one row of the feature table (columns ``F_*``) with its own :class:`ContactLaw`:

* :class:`BoxFeature`, an axis-aligned box with rounded edges (sleeper, fastener envelope, rail head);
* :class:`PlaneFeature`, a planar face active over an extent box (walls, guard-rail faces, the
  KTH ``derailm_1`` planar boundaries);
* :class:`LineFeature`, a straight bar along the track (a guard-rail or check-rail head).

Track coordinates (s, y, z) and the narrow phase of each shape: ``docs/physics/obstacle_contact.md``.

References
----------
Brabie, D., Andersson, E. (2009). Proc. IMechE F 223, 543-566, secs. 3.1, 3.3.2 (sleepers, the
``derailm_1`` element).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import params as _p
from .layout import (F_DEPTH, F_GROUP, F_INDEX, F_KIND, F_NS, F_NY, F_NZ, F_PS, F_PY, F_PZ, F_RADIUS, F_S0, F_S1,
                     F_Y0, F_Y1, F_Z0, F_Z1, FEATURE_KINDS, KIND_BOX, KIND_LINE, KIND_PLANE, N_FCOL)
from .laws import ContactLaw


def checked_extent(lo_name, lo, hi_name, hi, unit="m"):
    """``(lo, hi)`` as floats, or a ParameterError naming ``hi_name`` unless both are finite and hi > lo."""
    a = _p.finite(lo_name, lo, unit)
    b = _p.finite(hi_name, hi, unit)
    if not b > a:
        raise _p.ParameterError(hi_name, hi, f"> {lo_name} = {a:g} (a feature needs a positive extent)", unit)
    return a, b


@dataclass(frozen=True)
class BoxFeature:
    """Axis-aligned box in track coordinates with edges rounded by ``edge_radius``.

    Parameters
    ----------
    s_start, s_end : float
        Extent along the track [m], ``s_end > s_start``.
    y_min, y_max : float
        Lateral extent [m], ``y_max > y_min``.
    z_min, z_max : float
        Vertical extent [m] (z = 0 at top of rail), ``z_max > z_min``.
    law : ContactLaw
    edge_radius : float
        Rounding of all edges [m], >= 0 and at most half the smallest extent.
    group : str
        Label for output grouping (``"sleeper"``, ``"fastener"``, ``"rail"``, ...).
    index : int
        Caller's index (sleeper number, rail side, ...), -1 if none.
    """

    s_start: float
    s_end: float
    y_min: float
    y_max: float
    z_min: float
    z_max: float
    law: ContactLaw
    edge_radius: float = 0.0
    group: str = "other"
    index: int = -1

    def __post_init__(self):
        checked_extent("s_start", self.s_start, "s_end", self.s_end)
        checked_extent("y_min", self.y_min, "y_max", self.y_max)
        checked_extent("z_min", self.z_min, "z_max", self.z_max)
        smallest = min(self.s_end - self.s_start, self.y_max - self.y_min, self.z_max - self.z_min)
        _p.in_range("edge_radius", self.edge_radius, 0.0, 0.5 * smallest, unit="m")
        if not isinstance(self.law, ContactLaw):
            raise _p.ParameterError("law", self.law, "a ContactLaw")

    kind = "box"

    def row(self, group_code: int) -> np.ndarray:
        r = np.zeros(N_FCOL)
        r[F_KIND] = KIND_BOX
        r[F_S0], r[F_S1], r[F_Y0], r[F_Y1], r[F_Z0], r[F_Z1] = (self.s_start, self.s_end, self.y_min, self.y_max,
                                                                self.z_min, self.z_max)
        r[F_RADIUS] = self.edge_radius
        for k, v in self.law.row_values().items():
            r[k] = v
        r[F_GROUP] = group_code
        r[F_INDEX] = self.index
        return r


@dataclass(frozen=True)
class PlaneFeature:
    """Planar face: contact where the foot point lies in the extent box, down to ``depth`` behind the face.

    Parameters
    ----------
    point : (3,) sequence
        A point of the face, track coordinates (s, y, z) [m].
    normal : (3,) sequence
        Outward normal (into free space), track frame; normalized here.
    s_start, s_end, y_min, y_max, z_min, z_max : float
        Extent box of the face [m]; each upper bound > its lower bound (use a
        thin range, e.g. +-1 mm, across the face).
    depth : float
        Penetration beyond which the point counts as behind the feature [m], > 0.
    law : ContactLaw
    group, index
        As for :class:`BoxFeature`.
    """

    point: tuple
    normal: tuple
    s_start: float
    s_end: float
    y_min: float
    y_max: float
    z_min: float
    z_max: float
    law: ContactLaw
    depth: float = 0.1
    group: str = "wall"
    index: int = -1

    def __post_init__(self):
        pt = np.asarray(self.point, dtype=float)
        nv = np.asarray(self.normal, dtype=float)
        if pt.shape != (3,) or not np.all(np.isfinite(pt)):
            raise _p.ParameterError("point", self.point, "three finite track coordinates (s, y, z)", "m")
        norm = float(np.linalg.norm(nv)) if nv.shape == (3,) else 0.0
        if nv.shape != (3,) or not np.isfinite(norm) or norm < 1e-9:
            raise _p.ParameterError("normal", self.normal, "a non-zero finite 3-vector (s, y, z)")
        object.__setattr__(self, "point", tuple(float(v) for v in pt))
        object.__setattr__(self, "normal", tuple(float(v) for v in nv / norm))
        checked_extent("s_start", self.s_start, "s_end", self.s_end)
        checked_extent("y_min", self.y_min, "y_max", self.y_max)
        checked_extent("z_min", self.z_min, "z_max", self.z_max)
        _p.positive("depth", self.depth, "m")
        if not isinstance(self.law, ContactLaw):
            raise _p.ParameterError("law", self.law, "a ContactLaw")

    kind = "plane"

    def row(self, group_code: int) -> np.ndarray:
        r = np.zeros(N_FCOL)
        r[F_KIND] = KIND_PLANE
        r[F_S0], r[F_S1], r[F_Y0], r[F_Y1], r[F_Z0], r[F_Z1] = (self.s_start, self.s_end, self.y_min, self.y_max,
                                                                self.z_min, self.z_max)
        r[F_PS], r[F_PY], r[F_PZ] = self.point
        r[F_NS], r[F_NY], r[F_NZ] = self.normal
        r[F_DEPTH] = self.depth
        for k, v in self.law.row_values().items():
            r[k] = v
        r[F_GROUP] = group_code
        r[F_INDEX] = self.index
        return r


@dataclass(frozen=True)
class LineFeature:
    """Straight bar along the track: the line at (y, z) for s in [s_start, s_end], inflated by ``radius``.

    A guard-rail or check-rail head seen as a round bar. Its narrow phase
    (circle to line) is exact for points, circles and tori in any roll and
    yaw -- a yawed wheel's back face touches it at the end of the chord the
    head line cuts from the face, ahead of or behind the axle -- where the box
    neglects yaw. The ends are open: there is no contact beyond them.

    Parameters
    ----------
    s_start, s_end : float
        Extent along the track [m], ``s_end > s_start``.
    y, z : float
        Position of the line in track coordinates [m].
    radius : float
        Bar radius [m], >= 0.
    law : ContactLaw
    group, index
        As for :class:`BoxFeature`.
    """

    s_start: float
    s_end: float
    y: float
    z: float
    radius: float
    law: ContactLaw
    group: str = "guard_rail"
    index: int = -1

    def __post_init__(self):
        checked_extent("s_start", self.s_start, "s_end", self.s_end)
        _p.finite("y", self.y, "m")
        _p.finite("z", self.z, "m")
        _p.non_negative("radius", self.radius, "m")
        if not isinstance(self.law, ContactLaw):
            raise _p.ParameterError("law", self.law, "a ContactLaw")

    kind = "line"

    @property
    def y_min(self) -> float:
        return self.y - self.radius

    @property
    def y_max(self) -> float:
        return self.y + self.radius

    @property
    def z_min(self) -> float:
        return self.z - self.radius

    @property
    def z_max(self) -> float:
        return self.z + self.radius

    def row(self, group_code: int) -> np.ndarray:
        r = np.zeros(N_FCOL)
        r[F_KIND] = KIND_LINE
        r[F_S0], r[F_S1] = self.s_start, self.s_end
        r[F_Y0], r[F_Y1], r[F_Z0], r[F_Z1] = self.y_min, self.y_max, self.z_min, self.z_max   # bounding box
        r[F_RADIUS] = self.radius
        r[F_PS], r[F_PY], r[F_PZ] = self.s_start, self.y, self.z
        for k, v in self.law.row_values().items():
            r[k] = v
        r[F_GROUP] = group_code
        r[F_INDEX] = self.index
        return r


def feature(kind: str, **kwargs):
    """Build a feature by kind name: ``feature("box", s_start=..., ...)``, ``"plane"`` or ``"line"``."""
    _p.choice("kind", kind, FEATURE_KINDS)
    return {"box": BoxFeature, "plane": PlaneFeature, "line": LineFeature}[kind](**kwargs)
