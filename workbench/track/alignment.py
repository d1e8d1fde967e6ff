"""Track alignment: plan geometry, cant and vertical profile as functions of arc length.

An alignment is a list of plan segments (:class:`Tangent`, :class:`Transition`
with linear curvature and cant, :class:`Curve` with constant radius and cant)
and an independent list of vertical segments (:class:`Grade`,
:class:`VerticalCurve`). Reverse curves, with or without an intermediate
tangent (the 190 m S-curve of the KTH study), are two :class:`Curve` segments
of opposite sign, optionally with a :class:`Tangent` or :class:`Transition`
between them.

Conventions
-----------
- ``s`` [m] is the arc length of the plan (horizontal) curve, measured from the
  alignment start; the vertical profile is a function of the same ``s``.
- The reference line is the track centreline at top-of-rail level; x forward
  at the start, y to the left, z up.
- Curvature ``kappa`` [1/m] is positive for a curve bending to the left; a
  :class:`Curve` takes a signed radius (positive = left).
- Cant ``h`` [m] is the superelevation of one rail over the other measured over
  the rail-centre distance ``b`` [m] of :class:`RailSetup` (1.500 m for 1435 mm
  gauge). ``h > 0`` raises the **right** rail, i.e. it compensates a left
  (positive-curvature) curve, so that cant and curvature of a normal curve carry
  the same sign and the uncompensated lateral acceleration is
  ``a_nc = v^2 kappa - g h / b``. The cant angle is ``phi = asin(h / b)``
  (same sign as ``h``); the track plane is rolled by ``-phi`` about the forward
  axis (right-handed), about the centreline. Cant changes linearly in ``s`` on
  transitions, so ``dphi/ds = (dh/ds) / sqrt(b^2 - h^2)``.
- Curvature and cant may jump between segments (a curve without transition,
  the reverse curve of an S-curve); position and heading are always
  continuous. At a jump the value of the segment that starts there is returned.
- Before ``s = 0`` and after the end the alignment continues with the end
  curvature, cant and grade held constant (a circular arc or a tangent).

Numerics
--------
Tangents and circular arcs are evaluated in closed form, by the chord
``c = sigma * sinc(kappa sigma / 2)`` along the mean heading, which is exact
and has no 1/kappa singularity. A clothoid has no closed form (its position is
a Fresnel integral), so each transition is cut at build time into panels over
which the heading changes by at most ``0.25 rad``, at most 50 m long; panel
start points are accumulated once with 8-point Gauss-Legendre quadrature, and
an evaluation integrates with the same rule from the panel start to ``s``.
With a heading variation ``<= 0.25 rad`` over a panel the 8-point rule's
error term ``~ (0.25)^16 / 16!`` is far below round-off, so the positions are
accurate to round-off (a 1 km clothoid agrees with ``scipy.special.fresnel``
to better than 1e-12 m, see the tests) at a fixed cost of 8 cos/sin pairs per
call (about 0.2 us for a full :func:`track_state`). A cubic Hermite table
(error ~ h^4 kappa^3 / 384) would reach 1e-6 m with steps of a few metres,
but adds interpolation error, a second source of truth for the geometry and
memory per transition, for no gain in speed.

Compiled use
------------
:attr:`Alignment.tables` is a tuple of flat arrays ``(segments, panels,
vertical, b)``; :func:`track_state` fills an output array with every
quantity at ``s`` (indices :data:`X`, :data:`Y`, ... below) and
:func:`track_project` finds the nearest ``s`` for a point from a previous
guess. Both are ``numba.njit(cache=True)`` and can be called from compiled
code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np
import pandas as pd

from .. import params as _p

STANDARD_GRAVITY = 9.80665  # [m/s^2], CGPM 1901 conventional value

# ----------------------------------------------------------------------------
# rails: gauge and inclination
# ----------------------------------------------------------------------------

#: Supported track gauges [m]: standard (EN 13848-1) and Iberian broad gauge.
SUPPORTED_GAUGES = (1.435, 1.668)

#: Rail inclination (rail cant towards the track centre) as tan of the angle.
RAIL_INCLINATIONS = {"vertical": 0.0, "1:20": 1.0 / 20.0, "1:30": 1.0 / 30.0, "1:40": 1.0 / 40.0}

#: Default rail-centre distance b [m] over which cant is measured, per gauge.
#: 1435 mm: 1.500 m, the conventional modelling value (2 b0 = 1500 mm, reference
#: pack track_gauge_and_inclination.csv). 1668 mm: assumed gauge + 65 mm = 1.733 m,
#: the same 65 mm head allowance; no Iberian source was available. Override it
#: with ``RailSetup(rail_centre_distance=...)``.
DEFAULT_RAIL_CENTRE_DISTANCE = {1.435: 1.500, 1.668: 1.733}


def _match_gauge(gauge) -> float:
    g = _p.positive("gauge", gauge, "m")
    for supported in SUPPORTED_GAUGES:
        if abs(g - supported) < 1e-9:
            return supported
    raise _p.ParameterError("gauge", gauge, "one of " + ", ".join(f"{x:g}" for x in SUPPORTED_GAUGES)
                            + " (1435 or 1668 mm)", "m")


def _match_inclination(value) -> str:
    if isinstance(value, str):
        key = value.strip().lower().replace(" ", "")
        if key in ("0", "vertical", "upright"):
            return "vertical"
        if key in RAIL_INCLINATIONS:
            return key
    elif not isinstance(value, bool) and isinstance(value, (int, float)):
        for label, slope in RAIL_INCLINATIONS.items():
            if abs(float(value) - slope) < 1e-9:
                return label
    raise _p.ParameterError("inclination", value, "one of 'vertical' (0), '1:20', '1:30', '1:40' "
                            "(or the slope 0, 1/20, 1/30, 1/40)")


@dataclass(frozen=True)
class RailSetup:
    """Track gauge, rail inclination and the rail-centre distance used for cant.

    Parameters
    ----------
    gauge : float
        Track gauge [m], measured 14 mm below top of rail; 1.435 or 1.668.
    inclination : str or float
        Rail inclination towards the track centre: ``'vertical'`` (0),
        ``'1:20'``, ``'1:30'`` or ``'1:40'``, or the slope as a number.
    rail_centre_distance : float, optional
        Lateral distance b [m] between the rail centres over which cant is
        measured. Default :data:`DEFAULT_RAIL_CENTRE_DISTANCE` for the gauge.
        Must lie in [gauge, gauge + 0.15] m.
    """

    gauge: float = 1.435
    inclination: str = "1:40"
    rail_centre_distance: float | None = None

    def __post_init__(self):
        gauge = _match_gauge(self.gauge)
        object.__setattr__(self, "gauge", gauge)
        object.__setattr__(self, "inclination", _match_inclination(self.inclination))
        b = self.rail_centre_distance
        b = DEFAULT_RAIL_CENTRE_DISTANCE[gauge] if b is None else _p.in_range(
            "rail_centre_distance", b, gauge, gauge + 0.15, unit="m")
        object.__setattr__(self, "rail_centre_distance", float(b))

    @property
    def inclination_slope(self) -> float:
        """tan of the rail inclination angle [-] (0 for vertical rails)."""
        return RAIL_INCLINATIONS[self.inclination]

    @property
    def inclination_angle(self) -> float:
        """Rail inclination angle [rad], positive towards the track centre."""
        return math.atan(self.inclination_slope)


# ----------------------------------------------------------------------------
# segments
# ----------------------------------------------------------------------------

def _curvature_from_radius(name: str, radius) -> float:
    if isinstance(radius, (int, float)) and not isinstance(radius, bool) and math.isinf(radius):
        return 0.0  # infinite radius: straight track
    r = _p.finite(name, radius, "m")
    if r == 0.0:
        raise _p.ParameterError(name, radius, "nonzero (positive bends left, negative right; "
                                "math.inf for straight track)", "m")
    return 1.0 / r


@dataclass(frozen=True)
class Tangent:
    """Straight track of a given length.

    Parameters
    ----------
    length : float
        Length [m], > 0.
    cant : float
        Constant cant h [m] (normally 0; see the module docstring for the sign).
    """

    length: float
    cant: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "length", _p.positive("length", self.length, "m"))
        object.__setattr__(self, "cant", _p.finite("cant", self.cant, "m"))

    def _rates(self):
        return 0.0, 0.0, self.cant, 0.0


@dataclass(frozen=True)
class Curve:
    """Circular curve with constant signed radius and constant cant.

    Parameters
    ----------
    length : float
        Arc length [m], > 0.
    radius : float
        Signed radius [m]: positive bends left (positive curvature), negative
        bends right; zero is not allowed.
    cant : float
        Cant h [m]; positive raises the right rail (compensates a left curve).
    """

    length: float
    radius: float
    cant: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "length", _p.positive("length", self.length, "m"))
        _p.finite("radius", self.radius, "m")
        if self.radius == 0.0:
            raise _p.ParameterError("radius", self.radius, "nonzero (positive bends left, negative right)", "m")
        object.__setattr__(self, "radius", float(self.radius))
        object.__setattr__(self, "cant", _p.finite("cant", self.cant, "m"))

    @property
    def curvature(self) -> float:
        """Curvature 1/radius [1/m]."""
        return 1.0 / self.radius

    def _rates(self):
        return self.curvature, 0.0, self.cant, 0.0


@dataclass(frozen=True)
class Transition:
    """Clothoid transition: curvature and cant change linearly with s.

    Parameters
    ----------
    length : float
        Length [m], > 0.
    curvature_start, curvature_end : float
        Signed curvature [1/m] at the start and end (positive = left).
    cant_start, cant_end : float
        Cant h [m] at the start and end (linear ramp).
    """

    length: float
    curvature_start: float = 0.0
    curvature_end: float = 0.0
    cant_start: float = 0.0
    cant_end: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "length", _p.positive("length", self.length, "m"))
        for name in ("curvature_start", "curvature_end"):
            object.__setattr__(self, name, _p.finite(name, getattr(self, name), "1/m"))
        for name in ("cant_start", "cant_end"):
            object.__setattr__(self, name, _p.finite(name, getattr(self, name), "m"))

    @classmethod
    def between_radii(cls, length, radius_start=math.inf, radius_end=math.inf, cant_start=0.0, cant_end=0.0):
        """Transition given signed radii [m] (``math.inf`` for straight track) and cants [m]."""
        return cls(length, _curvature_from_radius("radius_start", radius_start),
                   _curvature_from_radius("radius_end", radius_end), cant_start, cant_end)

    def _rates(self):
        return (self.curvature_start, (self.curvature_end - self.curvature_start) / self.length,
                self.cant_start, (self.cant_end - self.cant_start) / self.length)


@dataclass(frozen=True)
class Grade:
    """Vertical segment of constant grade.

    Parameters
    ----------
    length : float
        Length along s [m], > 0.
    grade : float
        dz/ds [-] (0.01 = 10 per mille rising), |grade| <= 0.1.
    """

    length: float
    grade: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "length", _p.positive("length", self.length, "m"))
        object.__setattr__(self, "grade", _p.in_range("grade", self.grade, -0.1, 0.1))


@dataclass(frozen=True)
class VerticalCurve:
    """Parabolic vertical curve: the grade changes linearly from the previous grade to ``grade_end``.

    Parameters
    ----------
    length : float
        Length along s [m], > 0.
    grade_end : float
        Grade dz/ds [-] at the end, |grade_end| <= 0.1.
    """

    length: float
    grade_end: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "length", _p.positive("length", self.length, "m"))
        object.__setattr__(self, "grade_end", _p.in_range("grade_end", self.grade_end, -0.1, 0.1))


# ----------------------------------------------------------------------------
# flat tables
# ----------------------------------------------------------------------------

# columns of the segment table
S0, LENGTH, K0, DK, H0, DH, PSI0, X0, Y0, PANEL_LEN, PANEL_OFF, N_PANELS = range(12)
_SEG_COLS = 12
# columns of the vertical table
VS0, VZ0, VG0, VDG = range(4)

#: indices of the state vector written by :func:`track_state`
X, Y, Z, HEADING, CURVATURE, CURVATURE_RATE, CANT, CANT_ANGLE, CANT_ANGLE_RATE, GRADE, VERTICAL_CURVATURE = range(11)
N_STATE = 11
#: names (with units) of the state vector entries, in index order
STATE_NAMES = ("x_m", "y_m", "z_m", "heading_rad", "curvature_per_m", "curvature_rate_per_m2", "cant_m",
               "cant_angle_rad", "cant_angle_rate_rad_per_m", "grade", "vertical_curvature_per_m")

_MAX_PANEL_HEADING = 0.25  # [rad] heading change per clothoid panel (see module docstring)
_MAX_PANEL_LENGTH = 50.0  # [m]

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(8)


@numba.njit(cache=True)
def _sinc(x):
    # sin(x)/x with its Taylor series near 0 (relative error < 1e-17 for |x| < 1e-4)
    if abs(x) < 1e-4:
        return 1.0 - x * x / 6.0
    return math.sin(x) / x


@numba.njit(cache=True)
def _clothoid_chord(psi0, k0, dk, a, b):
    """Integral of (cos, sin)(psi0 + k0 t + dk t^2 / 2) dt from a to b (8-point Gauss-Legendre)."""
    half = 0.5 * (b - a)
    mid = 0.5 * (b + a)
    cx = 0.0
    cy = 0.0
    for j in range(_GL_NODES.shape[0]):
        t = mid + half * _GL_NODES[j]
        psi = psi0 + t * (k0 + 0.5 * dk * t)
        cx += _GL_WEIGHTS[j] * math.cos(psi)
        cy += _GL_WEIGHTS[j] * math.sin(psi)
    return half * cx, half * cy


@numba.njit(cache=True)
def _find_segment(seg, s):
    # last segment whose start is <= s (0 if s is before the start)
    lo = 0
    hi = seg.shape[0] - 1
    if s <= seg[0, S0]:
        return 0
    if s >= seg[hi, S0]:
        return hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if seg[mid, S0] <= s:
            lo = mid
        else:
            hi = mid
    return lo


@numba.njit(cache=True)
def _plan(seg, pan, s):
    """Plan position, heading, curvature, curvature rate, segment index and distance into it at s."""
    i = _find_segment(seg, s)
    sig = s - seg[i, S0]
    k0 = seg[i, K0]
    dk = seg[i, DK]
    if sig < 0.0:
        dk = 0.0  # before the start: continue with the start curvature
    psi0 = seg[i, PSI0]
    kappa = k0 + dk * sig
    psi = psi0 + sig * (k0 + 0.5 * dk * sig)
    if dk == 0.0:
        half = 0.5 * k0 * sig
        chord = sig * _sinc(half)
        x = seg[i, X0] + chord * math.cos(psi0 + half)
        y = seg[i, Y0] + chord * math.sin(psi0 + half)
    else:
        plen = seg[i, PANEL_LEN]
        npan = int(seg[i, N_PANELS])
        p = int(sig / plen) if sig == sig else 0  # NaN s: any valid panel, the result stays NaN
        if p > npan - 1:
            p = npan - 1
        if p < 0:
            p = 0
        row = int(seg[i, PANEL_OFF]) + p
        a = p * plen
        cx, cy = _clothoid_chord(psi0, k0, dk, a, sig)
        x = pan[row, 0] + cx
        y = pan[row, 1] + cy
    return x, y, psi, kappa, dk, i, sig


@numba.njit(cache=True)
def _vertical(vert, s):
    """Elevation, grade and vertical curvature at s."""
    lo = 0
    hi = vert.shape[0] - 1
    if s >= vert[hi, VS0]:
        lo = hi
    elif s > vert[0, VS0]:
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if vert[mid, VS0] <= s:
                lo = mid
            else:
                hi = mid
    sig = s - vert[lo, VS0]
    dg = vert[lo, VDG]
    if sig < 0.0:
        dg = 0.0
    g = vert[lo, VG0] + dg * sig
    z = vert[lo, VZ0] + sig * (vert[lo, VG0] + 0.5 * dg * sig)
    return z, g, dg


@numba.njit(cache=True)
def track_state(tables, s, out):
    """Write every alignment quantity at arc length s into ``out``.

    Parameters
    ----------
    tables : tuple
        :attr:`Alignment.tables` ``(segments, panels, vertical, b)``.
    s : float
        Arc length [m].
    out : (N_STATE,) float array
        Receives, at the indices :data:`X` ... :data:`VERTICAL_CURVATURE`:
        x, y, z [m]; heading psi [rad] (from +x towards +y); curvature
        [1/m] and its rate [1/m^2]; cant h [m]; cant angle phi = asin(h/b)
        [rad] and dphi/ds [rad/m]; grade dz/ds [-]; vertical curvature
        d(grade)/ds [1/m].

    References
    ----------
    Clothoid (Euler spiral) geometry: e.g. Lamm, Psarianos & Mailaender,
    Highway Design and Traffic Safety Engineering Handbook (1999), ch. 9;
    cant and cant angle: EN 13803 (2017) definitions of cant over the
    rail-centre distance.
    """
    seg = tables[0]
    pan = tables[1]
    vert = tables[2]
    b = tables[3]
    x, y, psi, kappa, dk, i, sig = _plan(seg, pan, s)
    dh = seg[i, DH]
    if sig < 0.0:
        dh = 0.0
    h = seg[i, H0] + dh * sig
    z, g, dg = _vertical(vert, s)
    out[X] = x
    out[Y] = y
    out[Z] = z
    out[HEADING] = psi
    out[CURVATURE] = kappa
    out[CURVATURE_RATE] = dk
    out[CANT] = h
    out[CANT_ANGLE] = math.asin(h / b)
    out[CANT_ANGLE_RATE] = dh / math.sqrt(b * b - h * h)
    out[GRADE] = g
    out[VERTICAL_CURVATURE] = dg


@numba.njit(cache=True)
def track_rotation(psi, grade, phi):
    """Track frame T = Rz(psi) Ry(-atan(grade)) Rx(-phi), its 9 entries row-major (track -> global).

    Columns: forward along the centreline including grade, left in the cant
    plane, normal to the track plane. ``psi`` heading [rad], ``grade`` dz/ds
    [-], ``phi`` cant angle [rad] (positive raises the right rail, so the
    left axis dips by phi). The one routine for the track frame: the engine's
    body pass, the obstacle contact, initial states and vehicle placement
    call it (compiled or from Python).

    References
    ----------
    EN 13803 (2017) cant definitions; rotation sequence of this module's
    docstring (track plane rolled by -phi).
    """
    cp = math.cos(psi)
    sp = math.sin(psi)
    den = 1.0 / math.sqrt(1.0 + grade * grade)
    ct = den            # cos(theta), theta = -atan(grade)
    stt = -grade * den  # sin(theta)
    ca = math.cos(phi)  # alpha = -phi
    sa = -math.sin(phi)
    # A = Ry(theta) Rx(alpha); T = Rz(psi) A
    a00, a01, a02 = ct, stt * sa, stt * ca
    a10, a11, a12 = 0.0, ca, -sa
    a20, a21, a22 = -stt, ct * sa, ct * ca
    return (cp * a00 - sp * a10, cp * a01 - sp * a11, cp * a02 - sp * a12,
            sp * a00 + cp * a10, sp * a01 + cp * a11, sp * a02 + cp * a12,
            a20, a21, a22)


@numba.njit(cache=True)
def _tangent_residual(seg, pan, x, y, s):
    # f = (P - r(s)) . t(s), d = (P - r(s)) . n(s), and the curvature at s
    px, py, psi, kappa, _dk, _i, _sig = _plan(seg, pan, s)
    dx = x - px
    dy = y - py
    c = math.cos(psi)
    sn = math.sin(psi)
    return dx * c + dy * sn, -dx * sn + dy * c, kappa


_PROJ_TOL = 1e-10  # [m] bisection resolution of the bracket fallback (round-off level for km-long tracks)
# [m] a Newton step this small is the last one: it leaves ~ kappa step^2 (< 1e-12 m for R > 100 m) and spares
# the evaluation that would confirm it (issue 14: two plan evaluations per projection from a warm start)
_PROJ_ACCEPT = 1e-5
_PROJ_MAXIT = 20
_PROJ_SAMPLES = 64


@numba.njit(cache=True)
def track_project(tables, x, y, s_guess, window):
    """Nearest arc length of a plan point (x, y), starting from a previous guess.

    Newton's method on the tangent condition ``f(s) = (P - r(s)) . t(s) = 0``
    with ``f'(s) = -(1 - kappa d)``, d the lateral offset; converges in 2-3
    iterations from a guess within a few metres. If a step leaves the window,
    or the point lies near the centre of curvature (``1 - kappa d < 0.1``), a
    bracket search samples f over ``[s_guess - window, s_guess + window]``
    and refines the sign change nearest the guess by bisection.

    Parameters
    ----------
    tables : tuple
        :attr:`Alignment.tables`.
    x, y : float
        Plan coordinates of the point [m].
    s_guess : float
        Previous arc length [m] (e.g. the last time step's).
    window : float
        Half-width [m] of the search interval around ``s_guess``, > 0.

    Returns
    -------
    s : float
        Arc length of the foot point [m].
    offset : float
        Signed lateral offset of the point from the centreline [m], positive
        to the left.
    status : int
        0 Newton converged, 1 bracket search converged, -1 no foot point in
        the window (``s`` is then the sampled point nearest to P).

    References
    ----------
    Point projection on parametric curves by Newton iteration: Hu & Wallner,
    "A second order algorithm for orthogonal projection onto curves and
    surfaces", Computer Aided Geometric Design 22 (2005) 251-260.
    """
    seg = tables[0]
    pan = tables[1]
    s = s_guess
    for _ in range(_PROJ_MAXIT):
        f, d, kappa = _tangent_residual(seg, pan, x, y, s)
        den = 1.0 - kappa * d
        if den < 0.1:
            break
        step = f / den
        if abs(s + step - s_guess) > window:
            break
        if abs(step) < _PROJ_ACCEPT:
            # quadratic convergence: the error this step leaves is ~ kappa step^2 < 1e-12 m, and the offset
            # changes over it by ~ f kappa step, below round-off: no further evaluation
            return s + step, d, 0
        s += step
    # bracket fallback: sample, pick the + to - sign change nearest the guess, bisect
    lo_s = s_guess - window
    h = 2.0 * window / _PROJ_SAMPLES
    best_a = 0.0
    best_dist = np.inf
    found = False
    f_prev, d_prev, _k = _tangent_residual(seg, pan, x, y, lo_s)
    near_s = lo_s
    near_r2 = f_prev * f_prev + d_prev * d_prev
    for j in range(1, _PROJ_SAMPLES + 1):
        sj = lo_s + j * h
        fj, dj, _k = _tangent_residual(seg, pan, x, y, sj)
        r2 = fj * fj + dj * dj
        if r2 < near_r2:
            near_r2 = r2
            near_s = sj
        if f_prev >= 0.0 and fj < 0.0:
            dist = abs(sj - h * 0.5 - s_guess)
            if dist < best_dist:
                best_dist = dist
                best_a = sj - h
                found = True
        f_prev = fj
    if not found:
        f, d, kappa = _tangent_residual(seg, pan, x, y, near_s)
        return near_s, d, -1
    a = best_a
    bnd = best_a + h
    for _ in range(200):
        m = 0.5 * (a + bnd)
        fm, dm, _k = _tangent_residual(seg, pan, x, y, m)
        if fm >= 0.0:
            a = m
        else:
            bnd = m
        if bnd - a < _PROJ_TOL:
            break
    s = 0.5 * (a + bnd)
    f, d, kappa = _tangent_residual(seg, pan, x, y, s)
    return s, d, 1


@numba.njit(cache=True)
def _project_global(tables, x, y, s_lo, s_hi, step):
    # cold start: nearest sample on [s_lo, s_hi], then a local projection around it
    seg = tables[0]
    pan = tables[1]
    n = int((s_hi - s_lo) / step) + 1
    best = s_lo
    best_r2 = np.inf
    for j in range(n + 1):
        sj = s_lo + j * step
        px, py, _psi, _kappa, _dk, _i, _sig = _plan(seg, pan, sj)
        r2 = (x - px) ** 2 + (y - py) ** 2
        if r2 < best_r2:
            best_r2 = r2
            best = sj
    return track_project(tables, x, y, best, 2.0 * step)


@numba.njit(cache=True)
def _state_many(tables, s, out):
    buf = np.empty(N_STATE)
    for j in range(s.shape[0]):
        track_state(tables, s[j], buf)
        for q in range(N_STATE):
            out[j, q] = buf[q]


@numba.njit(cache=True)
def _project_many(tables, x, y, s_guess, window, global_lo, global_hi, global_step, cold, out_s, out_d, out_status):
    for j in range(x.shape[0]):
        if cold:
            s, d, st = _project_global(tables, x[j], y[j], global_lo, global_hi, global_step)
        else:
            s, d, st = track_project(tables, x[j], y[j], s_guess[j], window)
        out_s[j] = s
        out_d[j] = d
        out_status[j] = st


# ----------------------------------------------------------------------------
# the alignment
# ----------------------------------------------------------------------------

def _build_plan(segments, x0, y0, psi0):
    rows, panels = [], []
    s = 0.0
    x, y, psi = x0, y0, psi0
    for seg in segments:
        k0, dk, h0, dh = seg._rates()
        L = seg.length
        row = np.zeros(_SEG_COLS)
        row[[S0, LENGTH, K0, DK, H0, DH, PSI0, X0, Y0]] = s, L, k0, dk, h0, dh, psi, x, y
        if dk != 0.0:
            kmax = max(abs(k0), abs(k0 + dk * L))
            n_p = max(1, math.ceil(kmax * L / _MAX_PANEL_HEADING), math.ceil(L / _MAX_PANEL_LENGTH))
            plen = L / n_p
            row[PANEL_LEN], row[PANEL_OFF], row[N_PANELS] = plen, len(panels), n_p
            px, py = x, y
            for p in range(n_p):
                panels.append((px, py))
                cx, cy = _clothoid_chord(psi, k0, dk, p * plen, (p + 1) * plen)
                px, py = px + cx, py + cy
            x, y = px, py
        else:
            half = 0.5 * k0 * L
            chord = L * _sinc(half)
            x, y = x + chord * math.cos(psi + half), y + chord * math.sin(psi + half)
        psi = psi + L * (k0 + 0.5 * dk * L)
        rows.append(row)
        s += L
    # sentinel: beyond the end, end curvature and cant held constant
    k_end = rows[-1][K0] + rows[-1][DK] * rows[-1][LENGTH]
    h_end = rows[-1][H0] + rows[-1][DH] * rows[-1][LENGTH]
    tail = np.zeros(_SEG_COLS)
    tail[[S0, LENGTH, K0, DK, H0, DH, PSI0, X0, Y0]] = s, np.inf, k_end, 0.0, h_end, 0.0, psi, x, y
    rows.append(tail)
    pan = np.array(panels, dtype=float).reshape(-1, 2) if panels else np.zeros((1, 2))
    return np.ascontiguousarray(np.array(rows)), np.ascontiguousarray(pan)


def _build_vertical(vertical, z0):
    rows = []
    s, z, g = 0.0, z0, 0.0  # a profile starting with a vertical curve starts level
    for i, v in enumerate(vertical):
        if isinstance(v, Grade):
            g0, dg = v.grade, 0.0
        elif isinstance(v, VerticalCurve):
            g0 = g
            dg = (v.grade_end - g) / v.length
        else:
            raise _p.ParameterError(f"vertical[{i}]", type(v).__name__, "a Grade or a VerticalCurve")
        rows.append((s, z, g0, dg))
        z += v.length * (g0 + 0.5 * dg * v.length)
        g = g0 + dg * v.length
        s += v.length
    rows.append((s, z, g, 0.0))  # sentinel: constant grade beyond the end
    return np.ascontiguousarray(np.array(rows, dtype=float))


@dataclass(frozen=True)
class Alignment:
    """Track alignment built from plan and vertical segments.

    Parameters
    ----------
    segments : sequence of Tangent, Transition, Curve
        Plan segments in order along the track; at least one.
    rails : RailSetup
        Gauge, rail inclination and the rail-centre distance b used for cant.
    vertical : sequence of Grade, VerticalCurve
        Vertical profile from s = 0 (empty: level track). A
        :class:`VerticalCurve` ramps the grade linearly from the previous
        segment's grade.
    x0, y0, z0 : float
        Start point of the centreline [m].
    heading0 : float
        Start heading [rad] from +x towards +y.

    Notes
    -----
    Evaluation (vectorised over arrays of ``s``) is by the methods; compiled
    code passes :attr:`tables` to :func:`track_state` and
    :func:`track_project`.
    """

    segments: tuple
    rails: RailSetup = RailSetup()
    vertical: tuple = ()
    x0: float = 0.0
    y0: float = 0.0
    z0: float = 0.0
    heading0: float = 0.0
    tables: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        segs = tuple(self.segments)
        if not segs:
            raise _p.ParameterError("segments", self.segments, "a non-empty sequence of Tangent/Transition/Curve")
        b = self.rails.rail_centre_distance
        for i, seg in enumerate(segs):
            if not isinstance(seg, (Tangent, Transition, Curve)):
                raise _p.ParameterError(f"segments[{i}]", type(seg).__name__, "a Tangent, Transition or Curve")
            names = ("cant_start", "cant_end") if isinstance(seg, Transition) else ("cant",)
            for name in names:
                h = getattr(seg, name)
                if not abs(h) < b:
                    raise _p.ParameterError(f"segments[{i}].{name}", h,
                                            f"|cant| < rail_centre_distance = {b:g} m", "m")
        object.__setattr__(self, "segments", segs)
        object.__setattr__(self, "vertical", tuple(self.vertical))
        for name in ("x0", "y0", "z0", "heading0"):
            object.__setattr__(self, name, _p.finite(name, getattr(self, name)))
        seg, pan = _build_plan(segs, self.x0, self.y0, self.heading0)
        vert = _build_vertical(self.vertical, self.z0)
        for a in (seg, pan, vert):
            a.setflags(write=False)
        object.__setattr__(self, "tables", (seg, pan, vert, float(b)))

    # -- geometry summary ---------------------------------------------------
    @property
    def length(self) -> float:
        """Total plan length [m]."""
        return float(self.tables[0][-1, S0])

    @property
    def segment_starts(self) -> np.ndarray:
        """Arc length at the start of each segment and at the end [m]."""
        return np.array(self.tables[0][:, S0])

    def discontinuities(self, tol: float = 1e-12) -> np.ndarray:
        """Arc lengths [m] where curvature or cant jump (integrator event candidates)."""
        seg = self.tables[0]
        out = []
        for i in range(1, seg.shape[0]):
            L = seg[i - 1, LENGTH]
            k_end = seg[i - 1, K0] + seg[i - 1, DK] * L
            h_end = seg[i - 1, H0] + seg[i - 1, DH] * L
            if abs(k_end - seg[i, K0]) > tol or abs(h_end - seg[i, H0]) > tol:
                out.append(seg[i, S0])
        return np.array(out)

    # -- vectorised evaluation ---------------------------------------------
    def state(self, s) -> np.ndarray:
        """All quantities at s, shape ``s.shape + (N_STATE,)``, columns as :data:`STATE_NAMES`."""
        s_arr = np.asarray(s, dtype=float)
        flat = np.ascontiguousarray(s_arr.ravel())
        out = np.empty((flat.size, N_STATE))
        _state_many(self.tables, flat, out)
        return out.reshape(s_arr.shape + (N_STATE,))

    def frame(self, s) -> pd.DataFrame:
        """All quantities at s as a DataFrame with columns ``s_m`` and :data:`STATE_NAMES`."""
        s_arr = np.atleast_1d(np.asarray(s, dtype=float))
        df = pd.DataFrame(self.state(s_arr), columns=list(STATE_NAMES))
        df.insert(0, "s_m", s_arr)
        return df

    def position(self, s) -> np.ndarray:
        """Centreline position (x, y, z) [m] at s, shape ``s.shape + (3,)``."""
        return self.state(s)[..., [X, Y, Z]]

    def heading(self, s) -> np.ndarray:
        """Heading psi [rad] at s, from +x towards +y."""
        return self.state(s)[..., HEADING]

    def curvature(self, s) -> np.ndarray:
        """Plan curvature [1/m] at s (positive bends left)."""
        return self.state(s)[..., CURVATURE]

    def curvature_rate(self, s) -> np.ndarray:
        """d(curvature)/ds [1/m^2] at s."""
        return self.state(s)[..., CURVATURE_RATE]

    def cant(self, s) -> np.ndarray:
        """Cant h [m] at s (positive raises the right rail)."""
        return self.state(s)[..., CANT]

    def cant_angle(self, s) -> np.ndarray:
        """Cant angle phi = asin(h / b) [rad] at s."""
        return self.state(s)[..., CANT_ANGLE]

    def cant_angle_rate(self, s) -> np.ndarray:
        """dphi/ds [rad/m] at s."""
        return self.state(s)[..., CANT_ANGLE_RATE]

    def grade(self, s) -> np.ndarray:
        """Grade dz/ds [-] at s."""
        return self.state(s)[..., GRADE]

    def project(self, x, y, s_guess=None, window: float = 20.0):
        """Nearest arc length of plan points (x, y).

        Parameters
        ----------
        x, y : float or array
            Plan coordinates [m].
        s_guess : float or array, optional
            Previous arc lengths [m]; without it every point is located by a
            coarse scan of the whole alignment (plus 50 m beyond each end)
            before the local search.
        window : float
            Half-width [m] of the local search interval around ``s_guess``.

        Returns
        -------
        s, offset : arrays
            Arc length [m] and signed lateral offset [m] (positive left).

        Raises
        ------
        RuntimeError
            If a point has no foot point in its search window.
        """
        window = _p.positive("window", window, "m")
        xa = np.ascontiguousarray(np.atleast_1d(np.asarray(x, dtype=float)).ravel())
        ya = np.ascontiguousarray(np.broadcast_to(np.asarray(y, dtype=float), np.shape(x)).ravel())
        cold = s_guess is None
        guess = np.zeros(xa.size) if cold else np.ascontiguousarray(
            np.broadcast_to(np.asarray(s_guess, dtype=float), np.shape(x)).ravel())
        seg = self.tables[0]
        step = max(0.5, min(5.0, 0.25 * float(np.min(seg[:-1, LENGTH]))))
        out_s, out_d = np.empty(xa.size), np.empty(xa.size)
        status = np.empty(xa.size, dtype=np.int64)
        _project_many(self.tables, xa, ya, guess, window, -50.0, self.length + 50.0, step, cold,
                      out_s, out_d, status)
        if np.any(status < 0):
            j = int(np.flatnonzero(status < 0)[0])
            raise RuntimeError(f"no foot point on the alignment for point ({xa[j]:g}, {ya[j]:g}) m within "
                               f"{window:g} m of s_guess = {guess[j]:g} m")
        shape = np.shape(x)
        return out_s.reshape(shape), out_d.reshape(shape)


def reverse_curve(radius, arc_length, *, intermediate_length: float = 0.0, cant: float = 0.0,
                  lead_in: float = 0.0, lead_out: float = 0.0) -> tuple:
    """Segments of a reverse (S-) curve: left arc, optional tangent, right arc.

    Parameters
    ----------
    radius : float
        Radius of both arcs [m], > 0; the first bends left, the second right
        (negate it to start to the right).
    arc_length : float
        Length of each arc [m], > 0.
    intermediate_length : float
        Tangent between the arcs [m], >= 0 (0: the curvature reverses at once,
        as in the KTH 190 m S-curve).
    cant : float
        Cant magnitude [m] in the arcs, signed with each arc's curvature.
    lead_in, lead_out : float
        Tangents before and after [m], >= 0.

    Returns
    -------
    tuple of segments for :class:`Alignment`.
    """
    r = _p.finite("radius", radius, "m")
    if r == 0.0:
        raise _p.ParameterError("radius", radius, "nonzero", "m")
    arc = _p.positive("arc_length", arc_length, "m")
    mid = _p.non_negative("intermediate_length", intermediate_length, "m")
    segs = []
    if _p.non_negative("lead_in", lead_in, "m") > 0:
        segs.append(Tangent(lead_in))
    sign = 1.0 if r > 0 else -1.0
    segs.append(Curve(arc, r, sign * cant))
    if mid > 0:
        segs.append(Tangent(mid))
    segs.append(Curve(arc, -r, -sign * cant))
    if _p.non_negative("lead_out", lead_out, "m") > 0:
        segs.append(Tangent(lead_out))
    return tuple(segs)


def uncompensated_lateral_acceleration(speed, curvature, cant, rail_centre_distance, gravity=STANDARD_GRAVITY, *,
                                       exact=False):
    """Uncompensated lateral acceleration in the track plane.

    ``a_nc = v^2 kappa - g h / b``: the centripetal acceleration the curve
    demands minus the part the cant supplies through gravity. Positive values
    are cant deficiency (the vehicle is pushed towards the outer rail),
    negative values cant excess. This is the conventional form (fasteners
    paper Eq. 3, EN 13803); the exact track-plane value
    ``v^2 kappa cos(phi) - g sin(phi)`` with ``sin(phi) = h / b`` differs by
    the factor ``cos(phi)`` on the first term (0.6 % at h / b = 0.107).

    Parameters
    ----------
    speed : float or array
        Vehicle speed v [m/s].
    curvature : float or array
        Plan curvature kappa [1/m] (positive = left curve).
    cant : float or array
        Cant h [m] (positive raises the right rail, compensating kappa > 0).
    rail_centre_distance : float
        Distance b [m] over which the cant is measured.
    gravity : float
        Gravitational acceleration g [m/s^2].
    exact : bool
        False (default): the conventional form above, as the papers and
        standards state it. True: the exact track-plane value with cos(phi),
        the specific force the vehicle runs balance in steady curving.

    Returns
    -------
    float or array
        a_nc [m/s^2].

    References
    ----------
    EN 13803:2017, Railway applications - Track alignment design parameters,
    definitions of cant and cant deficiency. "Derailment risk and dynamics of
    railway vehicles in curved tracks: Analysis of the effect of failed
    fasteners" (the failed_fasteners study paper), Eq. (3) and Table 6.
    """
    b = _p.positive("rail_centre_distance", rail_centre_distance, "m")
    g = _p.positive("gravity", gravity, "m/s^2")
    v = np.asarray(speed, dtype=float)
    sin_phi = np.asarray(cant, dtype=float) / b
    centripetal = v * v * np.asarray(curvature, dtype=float)
    if exact:
        centripetal = centripetal * np.sqrt(1.0 - sin_phi * sin_phi)
    result = centripetal - g * sin_phi
    return float(result) if np.ndim(result) == 0 else result
