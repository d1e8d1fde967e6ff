"""Tabulated characteristics: draft-gear hysteresis curves and speed curves, with a compiled lookup.

A draft gear is a pair of piecewise-linear curves over the stroke magnitude,
loading ``f_l(s)`` and unloading ``f_u(s)`` (freight paper, eq. 5 and
Fig. 6), plus its switch velocity ``ev``. Two gears in series (one in each
vehicle of a coupling) are combined here into one pair of curves by adding
their strokes at equal force (:func:`series`), so that the hot loop sees one
element per coupling.

Speed curves (tractive effort, dynamic brake, air brake) are piecewise-linear
in speed. Everything is SI inside: stroke [m], force [N], speed [m/s].
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from ..params import ParameterError, Source, non_negative, positive


def _points(name: str, xs, ys, x_label: str, y_label: str, x_unit: str, y_unit: str):
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    if xs.ndim != 1 or xs.shape != ys.shape or xs.size < 2:
        raise ParameterError(name, (xs.tolist(), ys.tolist()), f"two equal-length lists of at least 2 {x_label}/{y_label} points")
    for k, (x, y) in enumerate(zip(xs, ys)):
        if not np.isfinite(x) or x < 0.0:
            raise ParameterError(f"{name}[{k}].{x_label}", float(x), "finite and >= 0", x_unit)
        if not np.isfinite(y):
            raise ParameterError(f"{name}[{k}].{y_label}", float(y), "finite", y_unit)
    return xs, ys


def _strictly_increasing(name: str, values: np.ndarray, label: str, unit: str) -> None:
    steps = np.diff(values)
    bad = np.flatnonzero(steps <= 0.0)
    if bad.size:
        k = int(bad[0]) + 1
        raise ParameterError(f"{name}[{k}].{label}", float(values[k]),
                             f"greater than the previous point's {float(values[k - 1]):g} "
                             f"(the curve must be strictly increasing)", unit)


@dataclass(frozen=True)
class DraftGearCurve:
    """Loading and unloading characteristics of a draft gear (or of two in series).

    Parameters
    ----------
    name : str
        Gear type, e.g. ``"MT-2"``.
    stroke_load, force_load : array_like
        Loading curve f_l: stroke magnitude [m] and force [N], from (0, 0),
        both strictly increasing.
    stroke_unload, force_unload : array_like
        Unloading curve f_u: stroke [m] and force [N], from (0, 0), strictly
        increasing, ending at the same stroke as the loading curve and never
        above it.
    switch_velocity : float
        ev of eq. (5) [m/s]: stroke rate at which the force has fully switched
        from the mean curve to f_l (or f_u).
    stop_stiffness : float
        Stiffness of the end stop beyond the last stroke point [N/m].
    source : Source
        Where the points, ev and the stop come from.

    Raises
    ------
    ParameterError
        Naming the point of a curve that is negative, not monotonic, does not
        start at (0, 0), or lies above the loading curve.

    References
    ----------
    Freight paper (shared/papers/freight-3pack-dynamic-braking.txt), sec. 3.1.2, eq. (5), Fig. 6.
    """

    name: str
    stroke_load: np.ndarray
    force_load: np.ndarray
    stroke_unload: np.ndarray
    force_unload: np.ndarray
    switch_velocity: float
    stop_stiffness: float
    source: Source

    def __post_init__(self):
        n = self.name
        curves = {}
        for kind, xs, ys in (("loading", self.stroke_load, self.force_load),
                             ("unloading", self.stroke_unload, self.force_unload)):
            label = f"{n}.{kind}"
            xs, ys = _points(label, xs, ys, "stroke", "force", "m", "N")
            if xs[0] != 0.0 or ys[0] != 0.0:
                raise ParameterError(f"{label}[0]", (float(xs[0]), float(ys[0])),
                                     "(0 m, 0 N): the curve starts unloaded at zero stroke (model a preload "
                                     "as a steep first segment)")
            _strictly_increasing(label, xs, "stroke", "m")
            _strictly_increasing(label, ys, "force", "N")
            xs.setflags(write=False)
            ys.setflags(write=False)
            curves[kind] = (xs, ys)
        (xl, fl), (xu, fu) = curves["loading"], curves["unloading"]
        if not np.isclose(xl[-1], xu[-1], rtol=0.0, atol=1e-9):
            raise ParameterError(f"{n}.unloading[-1].stroke", float(xu[-1]),
                                 f"equal to the loading curve's last stroke {float(xl[-1]):g} m (the gear's travel)", "m")
        grid = np.union1d(xl, xu)
        above = np.interp(grid, xu, fu) - np.interp(grid, xl, fl)
        if np.any(above > 1e-6 * max(float(fl[-1]), 1.0)):
            k = int(np.argmax(above))
            raise ParameterError(f"{n}.unloading", f"f_u({grid[k]:g} m) = {np.interp(grid[k], xu, fu):g} N",
                                 f"<= the loading curve there ({np.interp(grid[k], xl, fl):g} N)")
        object.__setattr__(self, "stroke_load", xl)
        object.__setattr__(self, "force_load", fl)
        object.__setattr__(self, "stroke_unload", xu)
        object.__setattr__(self, "force_unload", fu)
        object.__setattr__(self, "switch_velocity", positive(f"{n}.switch_velocity", self.switch_velocity, "m/s"))
        object.__setattr__(self, "stop_stiffness", positive(f"{n}.stop_stiffness", self.stop_stiffness, "N/m"))
        if not isinstance(self.source, Source):
            object.__setattr__(self, "source", Source(str(self.source)))

    @property
    def travel(self) -> float:
        """Stroke at the end of the curves, where the end stop begins [m]."""
        return float(self.stroke_load[-1])

    # kernel symbols of draft_gear_force / coupler_pair_force
    @property
    def x_max(self) -> float:
        """Travel [m] (kernel symbol)."""
        return self.travel

    @property
    def ev(self) -> float:
        """Switch velocity [m/s] (kernel symbol)."""
        return self.switch_velocity

    @property
    def k_stop(self) -> float:
        """End-stop stiffness [N/m] (kernel symbol)."""
        return self.stop_stiffness

    def loading(self, s):
        """f_l at stroke magnitude s [m] (clamped at the travel) [N]."""
        return np.interp(np.minimum(np.abs(s), self.travel), self.stroke_load, self.force_load)

    def unloading(self, s):
        """f_u at stroke magnitude s [m] (clamped at the travel) [N]."""
        return np.interp(np.minimum(np.abs(s), self.travel), self.stroke_unload, self.force_unload)

    def capacity(self) -> float:
        """Work to close the gear along the loading curve, the integral of f_l ds [J] (exact for the table)."""
        return float(np.trapezoid(self.force_load, self.stroke_load))

    def loop_area(self) -> float:
        """Energy absorbed in one full closed cycle, the integral of (f_l - f_u) ds [J] (exact for the table).

        References
        ----------
        Freight paper, sec. 3.1.2: the margin between the curves is the energy the gear absorbs.
        """
        return self.capacity() - float(np.trapezoid(self.force_unload, self.stroke_unload))

    def max_slope(self, force_bound: float) -> float:
        """Largest slope of either curve [N/m] on the segments that start below ``force_bound`` [N]."""
        out = 0.0
        for xs, ys in ((self.stroke_load, self.force_load), (self.stroke_unload, self.force_unload)):
            slopes = np.diff(ys) / np.diff(xs)
            mask = ys[:-1] < force_bound
            if np.any(mask):
                out = max(out, float(np.max(slopes[mask])))
        return out

    def max_hysteresis(self, force_bound: float) -> float:
        """Largest f_l - f_u [N] over the strokes where the mean curve is below ``force_bound`` [N]."""
        grid = np.union1d(self.stroke_load, self.stroke_unload)
        fl, fu = self.loading(grid), self.unloading(grid)
        fm = 0.5 * (fl + fu)
        # extend to the stroke where f_m reaches the bound (one more grid point covers the segment)
        k = int(np.searchsorted(fm, force_bound, side="right"))
        k = min(k + 1, grid.size)
        return float(np.max((fl - fu)[:k]))


def series(a: DraftGearCurve, b: DraftGearCurve, name: str | None = None) -> DraftGearCurve:
    """Two draft gears in series (same force, strokes add): one curve pair for the coupling.

    For a force F on a curve, each gear's stroke is the inverse of its curve,
    s_a(F) and s_b(F); the pair's stroke is s_a(F) + s_b(F). Both curves are
    piecewise linear and strictly increasing, so the inverse is piecewise linear
    with breakpoints at the gear's force points and the sum is exact on the
    union of both gears' force points. A gear whose curve ends below the other's
    last force is held at its travel (its end stop taken as rigid) while the
    other closes, so both pair curves end at the sum of the travels. Loading
    pairs with loading, unloading with unloading: the two gears carry the same
    force and are assumed to be in the same phase.

    The pair's switch velocity is ev_a + ev_b (the pair's stroke rate is the sum
    of the gears' rates) and its end stop is the two stops in series.

    Parameters
    ----------
    a, b : DraftGearCurve
        The gears at the two ends of the coupling.
    name : str, optional
        Name of the pair (default ``"a+b"``).

    Returns
    -------
    DraftGearCurve
        The pair, stroke [m] = total coupling deflection outside any slack.

    References
    ----------
    Freight paper, sec. 3.1.1 (one nonlinear element per connection) and eq. (5);
    series springs: strokes add at equal force.
    """

    def combine(xa, fa, xb, fb):
        top = max(fa[-1], fb[-1])
        forces = np.union1d(fa, fb)
        forces = forces[forces <= top]
        s = np.interp(np.minimum(forces, fa[-1]), fa, xa) + np.interp(np.minimum(forces, fb[-1]), fb, xb)
        return s, forces

    xl, fl = combine(a.stroke_load, a.force_load, b.stroke_load, b.force_load)
    xu, fu = combine(a.stroke_unload, a.force_unload, b.stroke_unload, b.force_unload)
    # the two top points coincide in stroke only up to rounding; make them equal exactly
    xu[-1] = xl[-1]
    src = Source(f"derived: {a.name} and {b.name} in series (strokes added at equal force); "
                 f"{a.name}: {a.source.text} | {b.name}: {b.source.text}")
    return DraftGearCurve(
        name=name or f"{a.name}+{b.name}",
        stroke_load=xl, force_load=fl, stroke_unload=xu, force_unload=fu,
        switch_velocity=a.switch_velocity + b.switch_velocity,
        stop_stiffness=1.0 / (1.0 / a.stop_stiffness + 1.0 / b.stop_stiffness),
        source=src,
    )


@dataclass(frozen=True)
class SpeedCurve:
    """A force that depends on speed, piecewise linear, e.g. the SS4 dynamic-brake limit curve.

    Parameters
    ----------
    name : str
        What it is, e.g. ``"SS4 dynamic brake"``.
    speed : array_like
        Speeds [m/s], from 0, strictly increasing; beyond the last point the
        last force holds.
    force : array_like
        Force at full notch [N], >= 0.
    source : Source
        Where the points come from.

    References
    ----------
    Freight paper, eqs. (2)-(4): F_TE, F_DB, F_B per vehicle.
    """

    name: str
    speed: np.ndarray
    force: np.ndarray
    source: Source

    def __post_init__(self):
        xs, ys = _points(self.name, self.speed, self.force, "speed", "force", "m/s", "N")
        if xs[0] != 0.0:
            raise ParameterError(f"{self.name}[0].speed", float(xs[0]), "0 m/s (the curve starts at standstill)", "m/s")
        _strictly_increasing(self.name, xs, "speed", "m/s")
        for k, y in enumerate(ys):
            non_negative(f"{self.name}[{k}].force", float(y), "N")
        xs.setflags(write=False)
        ys.setflags(write=False)
        object.__setattr__(self, "speed", xs)
        object.__setattr__(self, "force", ys)
        if not isinstance(self.source, Source):
            object.__setattr__(self, "source", Source(str(self.source)))

    def __call__(self, v):
        """Force at full notch [N] at speed |v| [m/s]."""
        return np.interp(np.abs(v), self.speed, self.force)


@numba.njit(cache=True)
def lookup(xs, ys, lo, hi, x):
    """Piecewise-linear y(x) on the table xs[lo:hi], ys[lo:hi]; clamped at both ends.

    Binary search: the tables are short (tens of points), so this costs a few
    comparisons; no allocation.
    """
    if x <= xs[lo]:
        return ys[lo]
    if x >= xs[hi - 1]:
        return ys[hi - 1]
    a, b = lo, hi - 1
    while b - a > 1:
        m = (a + b) >> 1
        if xs[m] <= x:
            a = m
        else:
            b = m
    t = (x - xs[a]) / (xs[b] - xs[a])
    return ys[a] + t * (ys[b] - ys[a])


@numba.njit(cache=True)
def lookup_slope(xs, ys, lo, hi, x):
    """(y, dy/dx) of the piecewise-linear table xs[lo:hi], ys[lo:hi]; slope 0 where the value is clamped.

    At a breakpoint the slope of the segment to its right is returned.
    """
    if x < xs[lo] or x >= xs[hi - 1] or hi - lo < 2:
        return lookup(xs, ys, lo, hi, x), 0.0
    a, b = lo, hi - 1
    while b - a > 1:
        m = (a + b) >> 1
        if xs[m] <= x:
            a = m
        else:
            b = m
    slope = (ys[b] - ys[a]) / (xs[b] - xs[a])
    return ys[a] + (x - xs[a]) * slope, slope


class CurveTable:
    """Many piecewise-linear curves packed into flat arrays for compiled code.

    ``add(xs, ys)`` returns the curve's index; ``arrays()`` returns
    ``(xs, ys, start)`` where curve k occupies ``start[k]:start[k + 1]``.
    """

    def __init__(self):
        self._xs: list[np.ndarray] = []
        self._ys: list[np.ndarray] = []

    def add(self, xs, ys) -> int:
        self._xs.append(np.asarray(xs, dtype=float))
        self._ys.append(np.asarray(ys, dtype=float))
        return len(self._xs) - 1

    def arrays(self):
        if not self._xs:
            return np.zeros(1), np.zeros(1), np.zeros(1, dtype=np.int64)
        start = np.zeros(len(self._xs) + 1, dtype=np.int64)
        start[1:] = np.cumsum([x.size for x in self._xs])
        return np.concatenate(self._xs), np.concatenate(self._ys), start
