"""Flexible track under each wheelset: the "moving track piece", and track parameter sets.

The moving track piece follows a wheelset along the track (GENSYS; used in the
KTH X2000 and the overturning studies)::

        left rail (massless)                 right rail (massless)
          |  k_yrt, c_yrt (lateral)             |
          |  k_zrt, c_zrt (vertical)            |    per rail
     =====o==================[ track block m_t, J_t ]=================o=====
                 |  k_ztt, c_ztt             |  k_ztt, c_ztt   two vertical, at +-d_ztt
                 |         k_ytt, c_ytt (lateral, at the block centre)
     ///////////////////////////// ground ////////////////////////////////

The block has lateral, vertical and roll freedom; the two vertical ground
springs at lateral +-d give the roll stiffness ``2 k_ztt d^2``. Rail masses
default to zero (massless rails, as in the overturning study's model).

Failed fasteners (:mod:`.structure`) act on the rail-to-block springs:
:func:`local_rail_support` returns, per rail, the rail-to-block stiffness and
damping at s scaled by the weighted mean of the per-fastener values around s,

    f(s) = sum_i w_i k_i / (k_nominal sum_i w_i),  w_i = exp(-|s_i - s| / l),

over the sleepers with ``|s_i - s| <= window_half_width``. The influence
length l is the decay length 1/beta of a rail on an elastic foundation,
``beta = (K / (8 EI))^(1/3)`` from the point stiffness K of the intact track
and the rail bending stiffness EI (:func:`rail_influence_length`): a wheel
load is carried by the fasteners within about 1/beta, so a failed fastener
there removes its share. The block-to-ground springs are not changed. With no
sleeper in the window the nominal values are returned.

Parameter sets live in ``data/track/*.toml`` (every value with its unit and
source); :func:`load_track_parameters` reads them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

from .. import params as _p
from .alignment import RailSetup
from .structure import FastenerProperties, SleeperGeometry, TrackStructure, sleeper_window

# indices of MovingTrackPiece.as_array()
(P_K_YRT, P_C_YRT, P_K_ZRT, P_C_ZRT, P_M_T, P_J_T, P_K_YTT, P_C_YTT, P_K_ZTT, P_C_ZTT, P_D_ZTT, P_M_R,
 P_ELL, P_WIN) = range(14)
#: indices of the rail-support quantities returned per rail by :func:`local_rail_support`
K_Y, C_Y, K_Z, C_Z = range(4)


def rail_influence_length(bending_stiffness: float, point_stiffness: float) -> float:
    """Decay length 1/beta [m] of a rail on an elastic foundation with a given point stiffness.

    A beam with bending stiffness EI on a Winkler foundation has point
    stiffness ``K = 8 EI beta^3``, so ``1/beta = (8 EI / K)^(1/3)``.

    Parameters
    ----------
    bending_stiffness : float
        EI of the rail for the bending direction [N m^2] (lateral: about the
        vertical axis).
    point_stiffness : float
        Track stiffness under a point load on one rail [N/m].

    References
    ----------
    Hetényi, Beams on Elastic Foundation (1946), ch. 2; Esveld, Modern
    Railway Track (2001), sec. 7.3.
    """
    ei = _p.positive("bending_stiffness", bending_stiffness, "N m^2")
    k = _p.positive("point_stiffness", point_stiffness, "N/m")
    return (8.0 * ei / k) ** (1.0 / 3.0)


@dataclass(frozen=True)
class MovingTrackPiece:
    """Parameters of the moving track piece under one wheelset.

    Parameters
    ----------
    rail_lateral_stiffness, rail_lateral_damping : float
        k_yrt [N/m], c_yrt [N s/m]: each rail to the block, lateral.
    rail_vertical_stiffness, rail_vertical_damping : float
        k_zrt [N/m], c_zrt [N s/m]: each rail to the block, vertical.
    block_mass : float
        m_t [kg], > 0.
    block_roll_inertia : float
        J_t [kg m^2], > 0, about the block's longitudinal axis.
    ground_lateral_stiffness, ground_lateral_damping : float
        k_ytt [N/m], c_ytt [N s/m]: block to ground, one lateral element.
    ground_vertical_stiffness, ground_vertical_damping : float
        k_ztt [N/m], c_ztt [N s/m]: each of the two vertical block-to-ground
        elements.
    ground_spring_half_distance : float
        d [m]: lateral position +-d of the vertical ground elements.
    influence_length : float
        l [m] of the fastener weighting (see the module docstring), > 0;
        :func:`rail_influence_length` gives it from the rail's EI and the
        intact track stiffness.
    rail_mass : float
        Mass of each rail body [kg], >= 0 (0: massless rails).
    window_half_width : float, optional
        Half-width [m] of the weighting window; default 5 l (weights beyond
        are below exp(-5) = 0.7 %).
    """

    rail_lateral_stiffness: float
    rail_lateral_damping: float
    rail_vertical_stiffness: float
    rail_vertical_damping: float
    block_mass: float
    block_roll_inertia: float
    ground_lateral_stiffness: float
    ground_lateral_damping: float
    ground_vertical_stiffness: float
    ground_vertical_damping: float
    ground_spring_half_distance: float
    influence_length: float
    rail_mass: float = 0.0
    window_half_width: float | None = None

    _UNITS = {"rail_lateral_stiffness": "N/m", "rail_lateral_damping": "N s/m", "rail_vertical_stiffness": "N/m",
              "rail_vertical_damping": "N s/m", "block_mass": "kg", "block_roll_inertia": "kg m^2",
              "ground_lateral_stiffness": "N/m", "ground_lateral_damping": "N s/m",
              "ground_vertical_stiffness": "N/m", "ground_vertical_damping": "N s/m",
              "ground_spring_half_distance": "m", "rail_mass": "kg", "influence_length": "m",
              "window_half_width": "m"}

    def __post_init__(self):
        for name in ("rail_lateral_stiffness", "rail_vertical_stiffness", "block_mass", "block_roll_inertia",
                     "ground_lateral_stiffness", "ground_vertical_stiffness", "ground_spring_half_distance",
                     "influence_length"):
            object.__setattr__(self, name, _p.positive(name, getattr(self, name), self._UNITS[name]))
        for name in ("rail_lateral_damping", "rail_vertical_damping", "ground_lateral_damping",
                     "ground_vertical_damping", "rail_mass"):
            object.__setattr__(self, name, _p.non_negative(name, getattr(self, name), self._UNITS[name]))
        w = 5.0 * self.influence_length if self.window_half_width is None else _p.in_range(
            "window_half_width", self.window_half_width, self.influence_length, math.inf, high_open=True, unit="m")
        object.__setattr__(self, "window_half_width", float(w))

    @property
    def ground_roll_stiffness(self) -> float:
        """Roll stiffness of the block to ground, 2 k_ztt d^2 [N m/rad]."""
        return 2.0 * self.ground_vertical_stiffness * self.ground_spring_half_distance ** 2

    @property
    def ground_roll_damping(self) -> float:
        """Roll damping of the block to ground, 2 c_ztt d^2 [N m s/rad]."""
        return 2.0 * self.ground_vertical_damping * self.ground_spring_half_distance ** 2

    def static_rail_stiffness(self) -> tuple:
        """Static (lateral, vertical) stiffness [N/m] under a load on one rail, rail springs in series with ground.

        Lateral: k_yrt in series with k_ytt. Vertical: k_zrt in series with the
        block's heave-plus-roll stiffness under the loaded rail, taken above a
        ground spring: heave F/(2 k_ztt) plus roll F d^2/(2 k_ztt d^2) gives
        F / k_ztt.
        """
        k_lat = 1.0 / (1.0 / self.rail_lateral_stiffness + 1.0 / self.ground_lateral_stiffness)
        k_vert = 1.0 / (1.0 / self.rail_vertical_stiffness + 1.0 / self.ground_vertical_stiffness)
        return k_lat, k_vert

    def as_array(self) -> np.ndarray:
        """Parameters as a flat array in the order of the ``P_*`` index constants (for compiled code)."""
        return np.array([self.rail_lateral_stiffness, self.rail_lateral_damping, self.rail_vertical_stiffness,
                         self.rail_vertical_damping, self.block_mass, self.block_roll_inertia,
                         self.ground_lateral_stiffness, self.ground_lateral_damping,
                         self.ground_vertical_stiffness, self.ground_vertical_damping,
                         self.ground_spring_half_distance, self.rail_mass, self.influence_length,
                         self.window_half_width])  # order: the P_* constants

    def local_support(self, structure: TrackStructure, s) -> np.ndarray:
        """Rail-to-block values at s, shape ``s.shape + (2, 4)``: rail (left, right) x (k_y, c_y, k_z, c_z)."""
        s_arr = np.asarray(s, dtype=float)
        flat = np.ascontiguousarray(s_arr.ravel())
        out = np.empty((flat.size, 2, 4))
        _local_many(self.as_array(), structure.tables, flat, out)
        return out.reshape(s_arr.shape + (2, 4))


@numba.njit(cache=True)
def local_rail_support(piece, structure_tables, s, out):
    """Rail-to-block stiffness and damping of each rail at s, lowered where fasteners have failed.

    Parameters
    ----------
    piece : (14,) float array
        :meth:`MovingTrackPiece.as_array`.
    structure_tables : tuple
        :attr:`TrackStructure.tables` ``(positions, support, nominal)``.
    s : float
        Arc length of the wheelset [m].
    out : (2, 4) float array
        Receives per rail (0 left, 1 right): k_y [N/m], c_y [N s/m],
        k_z [N/m], c_z [N s/m] at :data:`K_Y`, :data:`C_Y`, :data:`K_Z`,
        :data:`C_Z`.

    Notes
    -----
    Rule (module docstring): nominal value x exp(-|s_i - s|/l)-weighted mean
    of the per-fastener values over the window, divided by the intact value;
    a quantity whose intact value is zero keeps factor 1.

    References
    ----------
    Weighting length from the beam on elastic foundation (Hetényi 1946);
    the failed-fasteners study (Table 4) for the effect on lateral stiffness
    and the unchanged vertical stiffness.
    """
    pos = structure_tables[0]
    support = structure_tables[1]
    nominal = structure_tables[2]
    ell = piece[P_ELL]
    i_lo, i_hi = sleeper_window(pos, s, piece[P_WIN])
    for r in range(2):
        out[r, K_Y] = piece[P_K_YRT]
        out[r, C_Y] = piece[P_C_YRT]
        out[r, K_Z] = piece[P_K_ZRT]
        out[r, C_Z] = piece[P_C_ZRT]
    if i_hi <= i_lo:
        return
    wsum = 0.0
    acc = np.zeros((2, 4))
    for i in range(i_lo, i_hi):
        w = math.exp(-abs(pos[i] - s) / ell)
        wsum += w
        for r in range(2):
            for q in range(4):
                acc[r, q] += w * support[i, r, q]
    for r in range(2):
        for q in range(4):
            if nominal[q] > 0.0:
                out[r, q] *= acc[r, q] / (wsum * nominal[q])


@numba.njit(cache=True)
def _local_many(piece, structure_tables, s, out):
    buf = np.empty((2, 4))
    for j in range(s.shape[0]):
        local_rail_support(piece, structure_tables, s[j], buf)
        for r in range(2):
            for q in range(4):
                out[j, r, q] = buf[r, q]


# ----------------------------------------------------------------------------
# parameter sets from TOML
# ----------------------------------------------------------------------------

class TrackParameterFileError(_p.DataFileError):
    """A track parameter file that cannot be used: names the file and the entry."""

    what = "track parameter file"
    noun = "track parameter set"


@dataclass(frozen=True)
class TrackParameters(_p.SourcedRecord):
    """A track parameter set: rails, sleepers, fasteners and the moving track piece, with sources.

    Attributes
    ----------
    name : str
        File stem (e.g. ``'x2000_guidance'``).
    title : str
        What the set describes.
    rails : RailSetup
    sleeper : SleeperGeometry
    fastener : FastenerProperties
    track_piece : MovingTrackPiece
    sources : tuple of (str, str)
        ``('section.key', source)`` for every value.
    path : str
        The file read.
    """

    name: str
    title: str
    rails: RailSetup
    sleeper: SleeperGeometry
    fastener: FastenerProperties
    track_piece: MovingTrackPiece
    sources: tuple = field(repr=False)
    path: str = field(repr=False)


    def structure(self, s_start: float, s_end: float, *, shift: float = 0.0, origin: float = 0.0) -> TrackStructure:
        """Uniform sleepers of this set over ``[s_start, s_end]`` [m], grid shifted by ``shift`` [m]."""
        return TrackStructure.uniform(s_start, s_end, self.sleeper, self.fastener, shift=shift, origin=origin,
                                      description=f"{self.name}: spacing {self.sleeper.spacing:g} m, "
                                                  f"shift {shift:g} m")


_STIFFNESS, _DAMPING, _LENGTH, _FACTOR = "stiffness", "damping", "length", "dimensionless"
_SECTIONS = {
    "rails": _p.record_table(RailSetup, {"gauge": _LENGTH, "inclination": _FACTOR, "rail_centre_distance": _LENGTH},
                             text=("inclination",)),
    "sleeper": _p.record_table(SleeperGeometry, {k: _LENGTH for k in ("spacing", "length", "width",
                                                                      "top_below_rail_top")}),
    "fastener": _p.record_table(FastenerProperties, {
        "lateral_stiffness": _STIFFNESS, "vertical_stiffness": _STIFFNESS, "lateral_damping": _DAMPING,
        "vertical_damping": _DAMPING, "failed_lateral_factor": _FACTOR, "failed_vertical_factor": _FACTOR}),
    "track_piece": _p.record_table(MovingTrackPiece, {
        "rail_lateral_stiffness": _STIFFNESS, "rail_lateral_damping": _DAMPING, "rail_vertical_stiffness": _STIFFNESS,
        "rail_vertical_damping": _DAMPING, "block_mass": "mass", "block_roll_inertia": "inertia",
        "ground_lateral_stiffness": _STIFFNESS, "ground_lateral_damping": _DAMPING,
        "ground_vertical_stiffness": _STIFFNESS, "ground_vertical_damping": _DAMPING,
        "ground_spring_half_distance": _LENGTH, "influence_length": _LENGTH, "rail_mass": "mass",
        "window_half_width": _LENGTH}),
}
_RECORDS = {"rails": RailSetup, "sleeper": SleeperGeometry, "fastener": FastenerProperties,
            "track_piece": MovingTrackPiece}
_SCHEMA = _p.Table({"title": _p.Plain(str, required=False), **_SECTIONS})


def available_track_parameters() -> list:
    """Names of the parameter sets in ``data/track/``."""
    return _p.available("track")


def load_track_parameters(name_or_path) -> TrackParameters:
    """Read a track parameter set from ``data/track/<name>.toml`` or a path.

    Each value is a table ``{ value = ..., unit = "...", source = "..." }``
    (text values such as the inclination take no unit); units are converted
    to SI with :data:`workbench.params.units.UNITS`. Sections: ``[rails]`` (RailSetup),
    ``[sleeper]`` (SleeperGeometry), ``[fastener]`` (FastenerProperties),
    ``[track_piece]`` (MovingTrackPiece); top-level ``title``.

    Raises
    ------
    TrackParameterFileError
        Naming the file and entry for a missing file, section, source or
        unit, or an unknown key.
    ParameterError
        For a value outside its allowed range (names the parameter).
    """
    p = _p.data_path("track", name_or_path, error=TrackParameterFileError)
    values, sources = _p.read_sourced_toml(p, _SCHEMA, error=TrackParameterFileError)
    built = {section: cls(**values[section]) for section, cls in _RECORDS.items()}
    return TrackParameters(p.stem, str(values.get("title", p.stem)), built["rails"], built["sleeper"],
                           built["fastener"], built["track_piece"], tuple(sources.items()), str(p))
