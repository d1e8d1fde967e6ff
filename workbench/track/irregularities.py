"""Track irregularities: spectra, seeded synthesis, measured records, compiled lookup.

Four components, each a function of arc length s [m]:

=================  =====================================================  ======
column             meaning                                                unit
=================  =====================================================  ======
``vertical_m``     mean vertical position of the two rails, + up          m
``alignment_m``    mean lateral position of the two rails, + left (+y)    m
``cross_level_m``  height of the right rail over the left rail, + right    m
                   rail higher: it adds to the design cant h (same sign)
``gauge_m``        gauge deviation, + wider                               m
=================  =====================================================  ======

so the rail offsets are ``y_left = alignment + gauge/2``, ``y_right =
alignment - gauge/2``, ``z_left = vertical - cross_level/2``, ``z_right =
vertical + cross_level/2`` (:func:`rail_irregularities`). Cross-level is a
level difference; divide by the spectrum's reference rail distance (1.5 m
for ERRI) for an angle.

Spectra are one-sided PSDs in spatial angular frequency Omega [rad/m],
returned in SI: ``S(Omega)`` [m^2/(rad/m)]. Conversions: ``f = Omega / 2pi``
[1/m], ``S_f(f) = 2pi S(Omega)`` [m^2/(1/m)], temporal at speed V:
``F = V f`` [Hz], ``S_t(F) = S_f(f) / V``.

Synthesis is the harmonic superposition ``z(s) = sum_k sqrt(2 S(Omega_k)
dOmega) cos(Omega_k s + phi_k)`` with phases phi_k uniform in [0, 2pi) from a
seeded generator, on the FFT frequencies of a period ``T >= max(length,
4 lambda_max)`` restricted to the wavelength band, evaluated by one inverse
real FFT (O(n log n), 80 000 samples in milliseconds). Amplitudes are
deterministic, phases random: the variance of a realisation over one period
is exactly ``sum_k S(Omega_k) dOmega``. Each component draws its phases from
its own stream ``default_rng([seed, component_index])``, so a component's
realisation does not depend on which other components are synthesized.

References
----------
Hamid, Rasmussen, Baluja & Yang, Analytical descriptions of track geometry
variations, FRA report (1983), as reproduced by Garg & Dukkipati, Dynamics of
Railway Vehicle Systems (1984); ERRI B176 / ORE B176 and the German
high-speed spectra as implemented in GENSYS (gensys.se/doc_html/trc_ipsd.html);
TB/T 3352-2014 Chinese high-speed spectrum. Values and their status:
``../shared/reference/track_irregularity_psd.md``,
``track_psd_analytic_parameters.csv``, ``track_psd_china_hsr.csv``.
Shinozuka & Jan, Digital simulation of random processes and its
applications, J. Sound Vib. 25 (1972) 111-128 (harmonic superposition).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np
import pandas as pd

from .. import params as _p

COMPONENTS = ("vertical", "alignment", "cross_level", "gauge")
#: column index of each component in :attr:`Irregularities.tables` values
VERTICAL, ALIGNMENT, CROSS_LEVEL, GAUGE = range(4)
COLUMNS = ("s_m", "vertical_m", "alignment_m", "cross_level_m", "gauge_m")


# ----------------------------------------------------------------------------
# spectra
# ----------------------------------------------------------------------------

# FRA: A in cm^2 rad/m (-> x 1e-4 for m^2 rad/m), Omega in rad/m, k = 0.25
_FRA = {  # class: (A_v, A_a, Omega_s)
    1: (1.2107, 3.3634, 0.6046),
    2: (1.0181, 1.2107, 0.9308),
    3: (0.6816, 0.4128, 0.8520),
    4: (0.5376, 0.3027, 1.1312),
    5: (0.2095, 0.0762, 0.8209),
    6: (0.0339, 0.0339, 0.4380),
}
_FRA_OMEGA_C = 0.8245  # [rad/m]
_FRA_K = 0.25
_FRA_STATUS = {
    "vertical": "confirmed (A_v, Omega_c, k = 0.25 in a public train-bridge code)",
    "alignment": "unconfirmed (A_a recalled from textbooks)",
    "cross_level": "unconfirmed (form and Omega_s recalled from textbooks)",
    "gauge": "unconfirmed (same form as cross-level in the Chinese reproductions)",
}

# ERRI B176 / German: A in m^2 rad/m, Omega in rad/m; b = 0.75 m half rail distance for cross-level
_ERRI = {"low": (4.032e-7, 2.119e-7, 0.532e-7), "high": (1.080e-6, 6.125e-7, 1.032e-7)}  # A_v, A_a, A_g
_ERRI_OMEGA_C, _ERRI_OMEGA_R, _ERRI_OMEGA_S, _ERRI_B = 0.8246, 0.0206, 0.4380, 0.75
_ERRI_STATUS = {
    "high": {
        "vertical": "confirmed: reproduces the GENSYS 'ORE B176 high level' table to 4 digits",
        "alignment": "confirmed: reproduces the GENSYS 'ORE B176 high level' table to 4 digits",
        "cross_level": "German high interference form (public codes); B176 cross-level form unconfirmed",
        "gauge": "German high interference form (public codes); B176 gauge form unconfirmed",
    },
    "low": {
        "vertical": "German low interference (public codes); equality with ERRI B176 low unconfirmed",
        "alignment": "German low interference (public codes); equality with ERRI B176 low unconfirmed",
        "cross_level": "German low interference (public codes); B176 cross-level form unconfirmed",
        "gauge": "German low interference (public codes); B176 gauge form unconfirmed",
    },
}

# Chinese HSR (TB/T 3352): S(f) = A / f^n [mm^2/(1/m)], f [1/m]; rows (f_lo, f_hi, A, n)
_CN_HSR = {
    "vertical": ((0.005, 0.0187, 1.0544e-5, 3.3891), (0.0187, 0.0474, 3.5588e-3, 1.9271),
                 (0.0474, 0.1533, 1.9784e-2, 1.3643), (0.1533, 0.5, 3.9488e-4, 3.4516)),
    "alignment": ((0.005, 0.0450, 3.9513e-3, 1.8670), (0.0450, 0.1234, 1.1047e-2, 1.5354),
                  (0.1234, 0.5, 7.5633e-4, 2.8171)),
    "cross_level": ((0.005, 0.0258, 3.6148e-3, 1.7278), (0.0258, 0.1163, 4.3685e-2, 1.0461),
                    (0.1163, 0.5, 4.5867e-3, 2.0939)),
    "gauge": ((0.005, 0.1090, 5.4978e-2, 0.8282), (0.1090, 0.2938, 5.0701e-3, 1.9037),
              (0.2938, 0.5, 1.8778e-4, 4.5948)),
}
_CN_STATUS = "confirmed coefficients (3 public implementations); standard number TB/T 3352-2014 recalled"


@dataclass(frozen=True)
class TrackSpectrum:
    """One-sided PSD of the four irregularity components of one track quality.

    Build it with :func:`fra_spectrum`, :func:`erri_spectrum`,
    :func:`china_hsr_spectrum` or :func:`track_spectrum`.

    Attributes
    ----------
    name : str
        E.g. ``'FRA class 5'``, ``'ERRI B176 high'``.
    family : str
        ``'FRA'``, ``'ERRI'`` or ``'CN-HSR'``.
    level : str
        Class number or level within the family.
    wavelength_band : (float, float)
        Wavelengths [m] over which the spectrum is defined (synthesis default).
    source : str
        Where the formula and coefficients come from.
    """

    name: str
    family: str
    level: str
    wavelength_band: tuple
    source: str

    def status(self, component: str) -> str:
        """Confirmation status of one component's formula and coefficients."""
        component = _p.choice("component", component, COMPONENTS)
        if self.family == "FRA":
            return _FRA_STATUS[component]
        if self.family == "ERRI":
            return _ERRI_STATUS[self.level][component]
        return _CN_STATUS

    def psd(self, omega, component: str) -> np.ndarray:
        """PSD S(Omega) [m^2/(rad/m)] of a component at spatial angular frequencies Omega [rad/m] > 0.

        References
        ----------
        See the module docstring; formulas in
        ``../shared/reference/track_irregularity_psd.md``.
        """
        component = _p.choice("component", component, COMPONENTS)
        w = np.asarray(omega, dtype=float)
        if np.any(~np.isfinite(w)) or np.any(w <= 0.0):
            raise _p.ParameterError("omega", omega, "finite and > 0 everywhere", "rad/m")
        w2 = w * w
        if self.family == "FRA":
            a_v, a_a, om_s = _FRA[int(self.level)]
            a_v, a_a = a_v * 1e-4, a_a * 1e-4  # cm^2 rad/m -> m^2 rad/m
            oc2 = _FRA_OMEGA_C ** 2
            if component == "vertical":
                return _FRA_K * a_v * oc2 / (w2 * (w2 + oc2))
            if component == "alignment":
                return _FRA_K * a_a * oc2 / (w2 * (w2 + oc2))
            # cross-level (as level difference) and gauge share the form
            return 4.0 * _FRA_K * a_v * oc2 / ((w2 + oc2) * (w2 + om_s ** 2))
        if self.family == "ERRI":
            a_v, a_a, a_g = _ERRI[self.level]
            oc2, or2, os2 = _ERRI_OMEGA_C ** 2, _ERRI_OMEGA_R ** 2, _ERRI_OMEGA_S ** 2
            if component == "vertical":
                return a_v * oc2 / ((w2 + or2) * (w2 + oc2))
            if component == "alignment":
                return a_a * oc2 / ((w2 + or2) * (w2 + oc2))
            shape = oc2 * w2 / ((w2 + or2) * (w2 + oc2) * (w2 + os2))
            if component == "cross_level":
                # the spectrum is an angle with A_v / b^2; level difference over 2b: x (2b)^2
                return (2.0 * _ERRI_B) ** 2 * (a_v / _ERRI_B ** 2) * shape
            return a_g * shape
        # CN-HSR: piecewise power law in f, mm^2/(1/m); end segments extended beyond the band
        f = w / (2.0 * math.pi)
        rows = _CN_HSR[component]
        s_f = np.empty_like(f)
        for j, (f_lo, f_hi, a, n) in enumerate(rows):
            lo = -np.inf if j == 0 else f_lo
            hi = np.inf if j == len(rows) - 1 else f_hi
            sel = (f >= lo) & (f < hi)
            s_f[sel] = a / f[sel] ** n
        return s_f * 1e-6 / (2.0 * math.pi)

    def psd_f(self, f, component: str) -> np.ndarray:
        """PSD S_f(f) [m^2/(1/m)] at spatial frequencies f [1/m] (= 2pi S(2pi f))."""
        f = np.asarray(f, dtype=float)
        return 2.0 * math.pi * self.psd(2.0 * math.pi * f, component)

    def variance(self, component: str, wavelength_band=None) -> float:
        """Variance [m^2] of a component over a wavelength band [m] (default: the spectrum's band)."""
        lam_min, lam_max = _check_band(wavelength_band or self.wavelength_band)
        # trapezoid on a fine log grid (2000 points per decade: relative error < 1e-7 for these smooth PSDs)
        n = int(2000 * math.log10(lam_max / lam_min)) + 2
        w = np.geomspace(2 * math.pi / lam_max, 2 * math.pi / lam_min, n)
        return float(np.trapezoid(self.psd(w, component), w))


def _check_band(band) -> tuple:
    try:
        lam_min, lam_max = band
    except (TypeError, ValueError):
        raise _p.ParameterError("wavelength_band", band, "a pair (lambda_min, lambda_max) in m") from None
    lam_min = _p.positive("wavelength_band[0]", lam_min, "m")
    lam_max = _p.positive("wavelength_band[1]", lam_max, "m")
    if not lam_max > lam_min:
        raise _p.ParameterError("wavelength_band", band, "lambda_min < lambda_max", "m")
    return lam_min, lam_max


def fra_spectrum(track_class: int) -> TrackSpectrum:
    """FRA track spectrum for track class 1-6 (6 best; "American 5-level" is class 5).

    Vertical confirmed; alignment, cross-level and gauge unconfirmed (see
    :meth:`TrackSpectrum.status`). Valid for wavelengths 1.5-300 m.
    """
    if isinstance(track_class, bool) or not isinstance(track_class, (int, np.integer)) or track_class not in _FRA:
        raise _p.ParameterError("track_class", track_class, "one of 1, 2, 3, 4, 5, 6 (FRA classes)")
    return TrackSpectrum(f"FRA class {int(track_class)}", "FRA", str(int(track_class)), (1.5, 300.0),
                         "FRA report L16793 (Hamid et al. 1983) via Garg & Dukkipati (1984); reference pack "
                         "track_psd_analytic_parameters.csv")


def erri_spectrum(level: str) -> TrackSpectrum:
    """ERRI / ORE B176 spectrum, ``'low'`` or ``'high'`` (German low / high interference).

    High level: vertical and lateral confirmed against GENSYS; low level and
    the cross-level / gauge forms: see :meth:`TrackSpectrum.status`. Valid for
    wavelengths 1-80 m.
    """
    level = _p.choice("level", level, ("low", "high"))
    return TrackSpectrum(f"ERRI B176 {level}", "ERRI", level, (1.0, 80.0),
                         "ERRI B176 / German high-speed spectra (GENSYS trc_ipsd; public codes); reference pack "
                         "track_psd_analytic_parameters.csv")


def china_hsr_spectrum() -> TrackSpectrum:
    """Chinese high-speed ballastless track spectrum (TB/T 3352-2014), wavelengths 2-200 m, confirmed."""
    return TrackSpectrum("CN-HSR TB/T 3352", "CN-HSR", "", (2.0, 200.0),
                         "TB/T 3352-2014 fit (3 public implementations); reference pack track_psd_china_hsr.csv")


_ALIASES = {**{f"fraclass{c}": c for c in _FRA}, **{f"fra{c}": c for c in _FRA},
            **{f"americanclass{c}": c for c in _FRA}, **{f"american{c}level": c for c in _FRA}}
_ERRI_ALIASES = {f"{p}{lvl}": lvl for p in ("erri", "errib176", "oreb176", "german", "b176") for lvl in ("low", "high")}
_CN_ALIASES = ("cnhsr", "chinahsr", "chinesehsr", "tbt3352", "cnhsrtbt3352")


def track_spectrum(name: str) -> TrackSpectrum:
    """Spectrum by name: ``'FRA class 1'`` ... ``'FRA class 6'``, ``'American 5-level'``,
    ``'ERRI low'``, ``'ERRI high'`` (also ``'ORE B176 ...'``, ``'German low/high'``), ``'China HSR'``."""
    if not isinstance(name, str):
        raise _p.ParameterError("spectrum", name, "a spectrum name (str)")
    key = "".join(ch for ch in name.lower() if ch.isalnum())
    if key in _ALIASES:
        return fra_spectrum(_ALIASES[key])
    if key in _ERRI_ALIASES:
        return erri_spectrum(_ERRI_ALIASES[key])
    if key in _CN_ALIASES:
        return china_hsr_spectrum()
    raise _p.ParameterError("spectrum", name, "one of 'FRA class 1'..'FRA class 6', 'American 5-level', "
                            "'ERRI low', 'ERRI high', 'German low', 'German high', 'China HSR'")


# ----------------------------------------------------------------------------
# realisations
# ----------------------------------------------------------------------------

class IrregularityFileError(ValueError):
    """A measured-irregularity file that cannot be read: names the file, column or row."""


@numba.njit(cache=True)
def _locate(s_grid, s):
    # index i with s_grid[i] <= s < s_grid[i+1], clamped to [0, n-2]
    n = s_grid.shape[0]
    if s <= s_grid[0]:
        return 0
    if s >= s_grid[n - 1]:
        return n - 2
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if s_grid[mid] <= s:
            lo = mid
        else:
            hi = mid
    return lo


@numba.njit(cache=True)
def irregularity_at(tables, s, out_value, out_slope):
    """Irregularity values and their s-derivatives at arc length s (cubic Hermite).

    Parameters
    ----------
    tables : tuple
        :attr:`Irregularities.tables` ``(s_grid, values, slopes)``.
    s : float
        Arc length [m]. Outside the record the end values are held (slope 0).
    out_value : (4,) float array
        Receives vertical, alignment, cross-level, gauge [m].
    out_slope : (4,) float array
        Receives their derivatives d/ds [m/m].

    References
    ----------
    Fritsch & Carlson, Monotone piecewise cubic interpolation, SIAM J. Numer.
    Anal. 17 (1980) 238-246 (Hermite form; here with three-point slopes).
    """
    s_grid = tables[0]
    val = tables[1]
    der = tables[2]
    n = s_grid.shape[0]
    if s <= s_grid[0] or s >= s_grid[n - 1]:
        j = 0 if s <= s_grid[0] else n - 1
        for q in range(4):
            out_value[q] = val[j, q]
            out_slope[q] = 0.0
        return
    i = _locate(s_grid, s)
    h = s_grid[i + 1] - s_grid[i]
    t = (s - s_grid[i]) / h
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + t
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    d00 = (6.0 * t2 - 6.0 * t) / h
    d10 = 3.0 * t2 - 4.0 * t + 1.0
    d01 = (-6.0 * t2 + 6.0 * t) / h
    d11 = 3.0 * t2 - 2.0 * t
    for q in range(4):
        y0 = val[i, q]
        y1 = val[i + 1, q]
        m0 = der[i, q]
        m1 = der[i + 1, q]
        out_value[q] = h00 * y0 + h10 * h * m0 + h01 * y1 + h11 * h * m1
        out_slope[q] = d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1


@numba.njit(cache=True)
def rail_irregularities(tables, s, out):
    """Lateral and vertical offsets of each rail at s from the four components.

    ``out`` (4,) receives ``dy_left, dz_left, dy_right, dz_right`` [m]:
    ``dy = alignment +- gauge/2`` (left +), ``dz = vertical -+ cross_level/2``
    (right rail raised by a positive cross-level).

    References
    ----------
    Component definitions as in EN 13848-1 (longitudinal level, alignment,
    cross-level, gauge), signs as in this module's docstring.
    """
    val = np.empty(4)
    der = np.empty(4)
    irregularity_at(tables, s, val, der)
    out[0] = val[ALIGNMENT] + 0.5 * val[GAUGE]
    out[1] = val[VERTICAL] - 0.5 * val[CROSS_LEVEL]
    out[2] = val[ALIGNMENT] - 0.5 * val[GAUGE]
    out[3] = val[VERTICAL] + 0.5 * val[CROSS_LEVEL]


@numba.njit(cache=True)
def _at_many(tables, s, out_value, out_slope):
    v = np.empty(4)
    d = np.empty(4)
    for j in range(s.shape[0]):
        irregularity_at(tables, s[j], v, d)
        for q in range(4):
            out_value[j, q] = v[q]
            out_slope[j, q] = d[q]


def _three_point_slopes(s, y):
    # second-order finite-difference slopes on a non-uniform grid, one-sided at the ends
    h = np.diff(s)
    delta = np.diff(y, axis=0) / h[:, None]
    m = np.empty_like(y)
    m[0], m[-1] = delta[0], delta[-1]
    if len(s) > 2:
        h0, h1 = h[:-1, None], h[1:, None]
        m[1:-1] = (h1 * delta[:-1] + h0 * delta[1:]) / (h0 + h1)
    return m


@dataclass(frozen=True, eq=False)
class Irregularities:
    """A realisation or measurement of the four irregularity components on a grid of s.

    Parameters
    ----------
    s_m : (n,) array
        Strictly increasing arc lengths [m], n >= 2.
    vertical_m, alignment_m, cross_level_m, gauge_m : (n,) arrays
        Components [m], signs as in the module docstring.
    description : str
        Where the record comes from (spectrum and seed, or file).

    Notes
    -----
    Arrays are stored read-only. :meth:`at` and :func:`irregularity_at`
    interpolate with C1 cubic Hermite polynomials (three-point slopes), so
    rail velocities ``V d/ds`` are continuous.
    """

    s_m: np.ndarray
    vertical_m: np.ndarray
    alignment_m: np.ndarray
    cross_level_m: np.ndarray
    gauge_m: np.ndarray
    description: str = ""
    tables: tuple = field(init=False, repr=False)

    def __post_init__(self):
        s = np.array(self.s_m, dtype=float)
        if s.ndim != 1 or s.size < 2:
            raise _p.ParameterError("s_m", f"shape {s.shape}", "a 1-D array of at least 2 arc lengths", "m")
        if not np.all(np.isfinite(s)):
            raise _p.ParameterError("s_m", "non-finite values", "finite", "m")
        bad = np.flatnonzero(np.diff(s) <= 0.0)
        if bad.size:
            k = int(bad[0]) + 1
            raise _p.ParameterError("s_m", f"s[{k}] = {s[k]!r} after s[{k - 1}] = {s[k - 1]!r}",
                                    "strictly increasing", "m")
        cols = []
        for name in COLUMNS[1:]:
            a = np.array(getattr(self, name), dtype=float)
            if a.shape != s.shape:
                raise _p.ParameterError(name, f"shape {a.shape}", f"the shape of s_m, {s.shape}", "m")
            if not np.all(np.isfinite(a)):
                raise _p.ParameterError(name, "non-finite values", "finite", "m")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
            cols.append(a)
        s.setflags(write=False)
        object.__setattr__(self, "s_m", s)
        values = np.ascontiguousarray(np.column_stack(cols))
        slopes = np.ascontiguousarray(_three_point_slopes(s, values))
        values.setflags(write=False)
        slopes.setflags(write=False)
        object.__setattr__(self, "tables", (s, values, slopes))

    def to_frame(self) -> pd.DataFrame:
        """The record as a DataFrame with columns :data:`COLUMNS`."""
        return pd.DataFrame({name: getattr(self, name) for name in COLUMNS})

    @classmethod
    def from_frame(cls, df: pd.DataFrame, description: str = "") -> "Irregularities":
        """Build from a DataFrame with columns :data:`COLUMNS` (SI units)."""
        missing = [c for c in COLUMNS if c not in df.columns]
        if missing:
            raise _p.ParameterError("df", f"columns {list(df.columns)}", f"columns including {missing}")
        return cls(*(df[c].to_numpy(dtype=float) for c in COLUMNS), description=description)

    def at(self, s, derivative: bool = False):
        """Interpolated components at s, shape ``s.shape + (4,)`` [m] (and d/ds if ``derivative``)."""
        s_arr = np.asarray(s, dtype=float)
        flat = np.ascontiguousarray(s_arr.ravel())
        val = np.empty((flat.size, 4))
        der = np.empty((flat.size, 4))
        _at_many(self.tables, flat, val, der)
        val = val.reshape(s_arr.shape + (4,))
        return (val, der.reshape(s_arr.shape + (4,))) if derivative else val

    def component(self, name: str) -> np.ndarray:
        """Samples of one component (``'vertical'``, ``'alignment'``, ``'cross_level'``, ``'gauge'``) [m]."""
        return getattr(self, _p.choice("component", name, COMPONENTS) + "_m")


def synthesize(spectrum: TrackSpectrum, length: float, *, seed: int, spacing: float = 0.25,
               wavelength_band=None, s_start: float = 0.0, components=COMPONENTS) -> Irregularities:
    """Seeded random irregularities with a target spectrum.

    Parameters
    ----------
    spectrum : TrackSpectrum
        Target PSDs (:func:`track_spectrum`).
    length : float
        Length of the record [m], > 0.
    seed : int
        Seed (>= 0); the same arguments give the same record, bit for bit.
    spacing : float
        Grid step [m], > 0; the shortest wavelength must be >= 4 steps.
    wavelength_band : (float, float), optional
        Wavelengths [m] included; default the spectrum's band.
    s_start : float
        Arc length of the first sample [m].
    components : sequence of str
        Components to synthesize; the others are zero.

    Returns
    -------
    Irregularities

    References
    ----------
    Shinozuka & Jan (1972), J. Sound Vib. 25, 111-128; sample generation as in
    ``../shared/reference/track_irregularity_psd.md`` section 4.
    """
    if not isinstance(spectrum, TrackSpectrum):
        raise _p.ParameterError("spectrum", spectrum, "a TrackSpectrum (see track_spectrum())")
    length = _p.positive("length", length, "m")
    ds = _p.positive("spacing", spacing, "m")
    s_start = _p.finite("s_start", s_start, "m")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise _p.ParameterError("seed", seed, "an integer >= 0")
    lam_min, lam_max = _check_band(wavelength_band or spectrum.wavelength_band)
    if lam_min < 4.0 * ds:
        raise _p.ParameterError("wavelength_band[0]", lam_min, f">= 4 x spacing = {4 * ds:g} m "
                                "(refine the spacing or raise the shortest wavelength)", "m")
    comps = tuple(components)
    for c in comps:
        _p.choice("components", c, COMPONENTS)
    n_out = int(math.floor(length / ds + 1e-9)) + 1
    n_fft = max(n_out, int(math.ceil(4.0 * lam_max / ds)))
    n_fft += n_fft % 2
    period = n_fft * ds
    k = np.arange(n_fft // 2 + 1)
    omega = 2.0 * math.pi * k / period
    d_omega = 2.0 * math.pi / period
    in_band = (omega >= 2.0 * math.pi / lam_max) & (omega <= 2.0 * math.pi / lam_min) & (k > 0) & (k < n_fft // 2)
    s = s_start + ds * np.arange(n_out)
    out = {}
    for idx, name in enumerate(COMPONENTS):
        if name not in comps:
            out[name] = np.zeros(n_out)
            continue
        rng = np.random.default_rng([int(seed), idx])
        phases = rng.uniform(0.0, 2.0 * math.pi, size=omega.size)
        amp = np.zeros(omega.size)
        amp[in_band] = np.sqrt(2.0 * spectrum.psd(omega[in_band], name) * d_omega)
        # x_j = sum_k amp_k cos(omega_k (s_j - s_start) + phi_k): irfft of (n/2) amp e^{i phi}
        spec = 0.5 * n_fft * amp * np.exp(1j * phases)
        out[name] = np.fft.irfft(spec, n=n_fft)[:n_out]
    desc = (f"synthesized: {spectrum.name}, seed {int(seed)}, wavelengths {lam_min:g}-{lam_max:g} m, "
            f"spacing {ds:g} m")
    return Irregularities(s, out["vertical"], out["alignment"], out["cross_level"], out["gauge"], description=desc)


def estimate_psd(s, values, segment_length: float = 1024.0):
    """Welch estimate of the one-sided PSD of a record on a uniform grid.

    Parameters
    ----------
    s : (n,) array
        Uniformly spaced arc lengths [m].
    values : (n,) array
        Samples [m].
    segment_length : float
        Welch segment length [m] (Hann window, 50 % overlap, mean removed);
        the resolution is ``dOmega = 2pi / segment_length``.

    Returns
    -------
    omega : array
        Spatial angular frequencies [rad/m] (zero frequency dropped).
    psd : array
        S(Omega) [m^2/(rad/m)].

    References
    ----------
    Welch, The use of fast Fourier transform for the estimation of power
    spectra, IEEE Trans. Audio Electroacoust. 15 (1967) 70-73.
    """
    s = np.asarray(s, dtype=float)
    v = np.asarray(values, dtype=float)
    if s.ndim != 1 or v.shape != s.shape or s.size < 8:
        raise _p.ParameterError("values", f"shape {v.shape}", f"1-D with the shape of s, {s.shape}, n >= 8")
    ds = np.diff(s)
    if np.any(np.abs(ds - ds[0]) > 1e-6 * abs(ds[0])) or ds[0] <= 0:
        raise _p.ParameterError("s", "non-uniform or non-increasing grid", "uniformly spaced and increasing", "m")
    seg_len = _p.positive("segment_length", segment_length, "m")
    nperseg = min(s.size, int(round(seg_len / ds[0])))
    import scipy.signal  # here, not at import: scipy.signal takes ~1 s to import

    f, s_f = scipy.signal.welch(v, fs=1.0 / ds[0], window="hann", nperseg=nperseg, noverlap=nperseg // 2,
                                detrend="constant", scaling="density")
    return 2.0 * math.pi * f[1:], s_f[1:] / (2.0 * math.pi)


# the units a column may name (factors from the one table, workbench.params.units)
_UNIT_FACTORS = {u: _p.UNITS[u][0] for u in ("m", "mm")}
_S_UNIT_FACTORS = {u: _p.UNITS[u][0] for u in ("m", "km")}


def load_irregularities_csv(path) -> Irregularities:
    """Read measured irregularities from a CSV file.

    The file has one header row naming each column with its unit, ``s_m`` (or
    ``s_km``) and ``vertical``, ``alignment``, ``cross_level``, ``gauge`` each
    as ``_m`` or ``_mm``; lines starting with ``#`` are comments; other
    columns are ignored. Signs as in the module docstring.

    Raises
    ------
    IrregularityFileError
        Naming the file and the column or row when a column is missing, a
        value is not a finite number, or s is not strictly increasing.
    """
    path = Path(path)
    try:
        df = pd.read_csv(path, comment="#", skipinitialspace=True)
    except FileNotFoundError:
        raise IrregularityFileError(f"irregularity file {str(path)!r} does not exist") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise IrregularityFileError(f"irregularity file {str(path)!r} is not a readable CSV: {exc}") from None
    header = {str(c).strip().lower(): c for c in df.columns}
    data = {}
    for name, factors in (("s", _S_UNIT_FACTORS),) + tuple((c, _UNIT_FACTORS) for c in COMPONENTS):
        hits = [(f"{name}_{u}", fac) for u, fac in factors.items() if f"{name}_{u}" in header]
        if not hits:
            expected = " or ".join(repr(f"{name}_{u}") for u in factors)
            raise IrregularityFileError(f"irregularity file {str(path)!r}: missing column {name!r} (expected "
                                        f"{expected}); columns found: {list(df.columns)}")
        if len(hits) > 1:
            raise IrregularityFileError(f"irregularity file {str(path)!r}: column {name!r} given twice "
                                        f"({', '.join(h for h, _ in hits)})")
        col, fac = hits[0]
        raw = pd.to_numeric(df[header[col]], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(raw))
        if bad.size:
            r = int(bad[0])
            raise IrregularityFileError(f"irregularity file {str(path)!r}: column {header[col]!r}, data row {r + 1}: "
                                        f"{df[header[col]].iloc[r]!r} is not a finite number")
        data[name] = raw * fac
    s = data["s"]
    if s.size < 2:
        raise IrregularityFileError(f"irregularity file {str(path)!r}: needs at least 2 data rows, has {s.size}")
    bad = np.flatnonzero(np.diff(s) <= 0.0)
    if bad.size:
        r = int(bad[0]) + 1
        raise IrregularityFileError(f"irregularity file {str(path)!r}: s is not strictly increasing at data row "
                                    f"{r + 1} (s = {s[r]:g} m after {s[r - 1]:g} m)")
    return Irregularities(s, data["vertical"], data["alignment"], data["cross_level"], data["gauge"],
                          description=f"measured: {path.name}")
