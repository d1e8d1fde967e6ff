"""The obstacle set: features and ballast compiled into the flat tables the contact code reads.

:class:`ObstacleSet` turns a sequence of features and an optional :class:`BallastLaw` into
``tables`` -- the feature table sorted for an s-window broad phase, the long features apart, the
sleeper positions for the ballast footprint and the ballast vector -- and
:func:`new_contact_state` allocates the per-candidate impact-velocity slots (slot columns
``SLOT_*``: feature, v0, touched flag, caller's event, last normal force). How the slots are used:
``docs/physics/obstacle_contact.md`` ("Impact-velocity state").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ... import params as _p
from .features import BoxFeature, LineFeature, PlaneFeature
from .laws import BallastLaw
from .layout import (B_C, B_CD, B_E, B_HALF_LEN, B_MU, B_ON, B_RHO, B_RMIN, B_SHOULDER, B_SLOPE, B_VFRIC, B_VMIN,
                     B_WIDTH, B_ZS, F_C, F_E, F_INDEX, F_K, F_KSUP, F_MU, F_N, F_RADIUS, F_S0, F_S1, F_Y0,
                     F_Y1, F_Z0, F_Z1, MAX_ACTIVE, N_BCOL, N_FCOL, N_SLOT, SLOT_EVENT, SLOT_FEATURE)

_LONG_FEATURE = 5.0  # [m] features longer than this are checked on every call instead of through the s-index


@dataclass(frozen=True, eq=False)
class ObstacleSet:
    """Features and ballast compiled into flat tables.

    Parameters
    ----------
    features : sequence of BoxFeature / PlaneFeature / LineFeature
    ballast : BallastLaw or None
    sleeper_positions : (n,) array
        Sleeper centres [m] for the ballast footprint (may be empty).
    sleeper_length, sleeper_width, sleeper_top_z : float
        Sleeper length and width [m] and top height in track coordinates [m]
        (negative: below top of rail); needed with a ballast law.
    description : str

    Attributes
    ----------
    tables : tuple
        ``(features, order, s0_sorted, long_idx, meta, sleeper_positions,
        ballast)`` for the compiled functions.
    group_names : tuple of str
        Group labels; their index is the feature's ``F_GROUP`` and
        ``len(group_names)`` is the ballast's group.
    """

    features: tuple
    ballast: BallastLaw | None = None
    sleeper_positions: np.ndarray | None = None
    sleeper_length: float = 2.6
    sleeper_width: float = 0.25
    sleeper_top_z: float = -0.182
    description: str = ""
    tables: tuple = field(init=False, repr=False)
    group_names: tuple = field(init=False)

    def __post_init__(self):
        feats = tuple(self.features)
        for i, f in enumerate(feats):
            if not isinstance(f, (BoxFeature, PlaneFeature, LineFeature)):
                raise _p.ParameterError(f"features[{i}]", f, "a BoxFeature, PlaneFeature or LineFeature")
        object.__setattr__(self, "features", feats)
        groups = tuple(dict.fromkeys(f.group for f in feats))
        object.__setattr__(self, "group_names", groups)
        code = {g: i for i, g in enumerate(groups)}
        table = np.zeros((max(len(feats), 0), N_FCOL))
        for i, f in enumerate(feats):
            table[i] = f.row(code[f.group])
        lengths = table[:, F_S1] - table[:, F_S0]
        is_long = lengths > _LONG_FEATURE
        short = np.flatnonzero(~is_long)
        order = short[np.argsort(table[short, F_S0], kind="stable")].astype(np.int64)
        s0_sorted = np.ascontiguousarray(table[order, F_S0])
        long_idx = np.flatnonzero(is_long).astype(np.int64)
        meta = np.array([float(lengths[short].max()) if short.size else 0.0, float(len(feats)), float(len(groups))])
        pos = np.zeros(0) if self.sleeper_positions is None else np.array(self.sleeper_positions, dtype=float)
        if pos.ndim != 1 or (pos.size > 1 and np.any(np.diff(pos) <= 0)):
            raise _p.ParameterError("sleeper_positions", f"shape {pos.shape}", "a strictly increasing 1-D array", "m")
        _p.positive("sleeper_length", self.sleeper_length, "m")
        _p.positive("sleeper_width", self.sleeper_width, "m")
        _p.finite("sleeper_top_z", self.sleeper_top_z, "m")
        b = np.zeros(N_BCOL)
        if self.ballast is not None:
            if not isinstance(self.ballast, BallastLaw):
                raise _p.ParameterError("ballast", self.ballast, "a BallastLaw or None")
            bl = self.ballast
            b[B_ON] = 1.0
            b[B_ZS] = self.sleeper_top_z - bl.surface_below_sleeper_top
            b[B_HALF_LEN] = 0.5 * self.sleeper_length
            b[B_SHOULDER] = bl.shoulder_width
            b[B_SLOPE] = bl.shoulder_slope
            b[B_WIDTH] = self.sleeper_width
            b[B_C] = bl.bedding_modulus
            b[B_E] = bl.e
            b[B_VMIN] = bl.v_min
            b[B_MU] = bl.mu
            b[B_VFRIC] = bl.v_friction
            b[B_RHO] = bl.density
            b[B_CD] = bl.drag_coefficient
            b[B_RMIN] = bl.min_radius
        for a in (table, order, s0_sorted, long_idx, meta, pos, b):
            a.setflags(write=False)
        object.__setattr__(self, "sleeper_positions", pos)
        object.__setattr__(self, "tables", (np.ascontiguousarray(table), order, s0_sorted, long_idx, meta, pos, b))

    @property
    def n_features(self) -> int:
        return len(self.features)

    @property
    def n_groups(self) -> int:
        """Number of feature groups; the ballast adds one more row in group loads."""
        return len(self.group_names)

    def group_index(self, name: str) -> int:
        """Index of group ``name`` (``"ballast"`` is ``n_groups``)."""
        if name == "ballast":
            return self.n_groups
        if name not in self.group_names:
            raise KeyError(f"no feature group {name!r}; groups: {list(self.group_names) + ['ballast']}")
        return self.group_names.index(name)

    def with_features(self, extra) -> "ObstacleSet":
        """A new set with ``extra`` features appended (walls, guard rails, guidance rectangles)."""
        return ObstacleSet(self.features + tuple(extra), self.ballast, self.sleeper_positions, self.sleeper_length,
                           self.sleeper_width, self.sleeper_top_z, self.description)

    def feature_frame(self) -> pd.DataFrame:
        """One row per feature: kind, extents [m], law, group (support stiffness: ``guard_rail`` laws, else 0)."""
        t = self.tables[0]
        return pd.DataFrame({
            "kind": [f.kind for f in self.features], "group": [f.group for f in self.features],
            "index": t[:, F_INDEX].astype(int), "s_start_m": t[:, F_S0], "s_end_m": t[:, F_S1],
            "y_min_m": t[:, F_Y0], "y_max_m": t[:, F_Y1], "z_min_m": t[:, F_Z0], "z_max_m": t[:, F_Z1],
            "edge_radius_m": t[:, F_RADIUS], "law": [f.law.kind for f in self.features],
            "K": t[:, F_K], "n": t[:, F_N], "e": t[:, F_E], "c_N_s_per_m": t[:, F_C], "mu": t[:, F_MU],
            "support_stiffness_N_per_m": t[:, F_KSUP]})


def new_contact_state(n_candidates: int) -> np.ndarray:
    """Empty per-candidate contact slots, shape (n_candidates, MAX_ACTIVE, N_SLOT)."""
    st = np.zeros((int(n_candidates), MAX_ACTIVE, N_SLOT))
    st[:, :, SLOT_FEATURE] = -1.0
    st[:, :, SLOT_EVENT] = -1.0
    return st
