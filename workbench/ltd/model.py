"""Longitudinal train model: vehicles, couplings, route and driver controls as named records.

One longitudinal degree of freedom per vehicle (freight paper, eqs. 2-4).
Vehicles are numbered from the front, 1..n; coupling i joins vehicles i and
i + 1. SI units inside: kg, m, s, N.

Sign conventions
----------------
* x (and the route coordinate s) forward, in the running direction.
* Coupling force > 0 in tension (draft), < 0 in compression (buff).
* Grade i = rise / run in the running direction: i < 0 is downhill, and the
  grade force -m g sin(atan i) then accelerates the train.
* Resistances and brake forces are magnitudes that oppose the motion.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..params import ParameterError, Source, finite, in_range, non_negative, positive
from .curves import DraftGearCurve, SpeedCurve, series

G = 9.81  # m/s^2, standard gravity rounded as in TB/T 1407 traction calculations


@dataclass(frozen=True)
class DavisResistance:
    """Running resistance per unit weight, w0 = a + b v + c v^2 [N/kN], v in km/h (Chinese TB/T 1407 form).

    Parameters
    ----------
    a : float
        Constant term [N/kN].
    b : float
        Linear term [N/kN per km/h].
    c : float
        Quadratic term [N/kN per (km/h)^2].
    source : Source
        Where the coefficients come from.

    References
    ----------
    Train Traction Calculation Regulations TB/T 1407, as quoted in the reference pack
    (shared/reference/running_resistance.csv); Davis (1926) form.
    """

    a: float
    b: float
    c: float
    source: Source

    def __post_init__(self):
        for name in ("a", "b", "c"):
            object.__setattr__(self, name, non_negative(f"davis_{name}", getattr(self, name), "N/kN"))

    def si(self, mass: float) -> tuple[float, float, float]:
        """Coefficients (A [N], B [N s/m], C [N s^2/m^2]) of A + B |v| + C v^2 for a vehicle of ``mass`` [kg]."""
        weight_kN = mass * G / 1000.0
        return self.a * weight_kN, self.b * 3.6 * weight_kN, self.c * 3.6**2 * weight_kN

    def force(self, v, mass: float):
        """Resistance magnitude [N] at speed v [m/s] for a vehicle of ``mass`` [kg].

        References
        ----------
        TB/T 1407 running resistance, reference pack running_resistance.csv.
        """
        A, B, C = self.si(mass)
        v = np.abs(v)
        return A + B * v + C * v * v


@dataclass(frozen=True)
class VehicleType:
    """A vehicle as the longitudinal model sees it.

    Parameters
    ----------
    name : str
        Type name used in the make-up, e.g. ``"C80"``.
    mass : float
        Total mass [kg] (no rotating-mass allowance: eqs. 2-4 of the paper use m).
    length : float
        Length over the coupler pulling faces [m].
    draft_gear : DraftGearCurve
        The gear at each end of the vehicle.
    resistance : DavisResistance
        Running resistance.
    traction, dynamic_brake, air_brake : SpeedCurve or None
        Full-notch force [N] against speed; None when the vehicle has none.
    sources : tuple of (str, Source)
        Provenance of mass and length.
    """

    name: str
    mass: float
    length: float
    draft_gear: DraftGearCurve
    resistance: DavisResistance
    traction: SpeedCurve | None = None
    dynamic_brake: SpeedCurve | None = None
    air_brake: SpeedCurve | None = None
    sources: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "mass", positive(f"{self.name}.mass", self.mass, "kg"))
        object.__setattr__(self, "length", positive(f"{self.name}.length", self.length, "m"))


@dataclass(frozen=True)
class CouplingType:
    """What joins two vehicles: a coupler with slack, or a drawbar (slack 0).

    Parameters
    ----------
    name : str
        ``"drawbar"``, ``"interlock"``, ...
    slack : float
        Total free slack g of the coupler pair [m], centred on the unstrained
        position; zero force inside (freight paper sec. 3.1.1: zero for drawbars).
    source : Source
        Where the slack comes from.
    """

    name: str
    slack: float
    source: Source

    def __post_init__(self):
        object.__setattr__(self, "slack", non_negative(f"{self.name}.slack", self.slack, "m"))


@dataclass(frozen=True)
class Coupling:
    """One coupling of the train: its type and the two draft gears in series as one curve pair."""

    kind: CouplingType
    gear: DraftGearCurve


@dataclass(frozen=True)
class Train:
    """Vehicles from the front and the couplings between neighbours.

    Parameters
    ----------
    vehicles : tuple of VehicleType
        From the front (vehicle 1) to the rear (vehicle n).
    couplings : tuple of Coupling
        n - 1 couplings; coupling i joins vehicles i and i + 1.
    title : str
        What the train is.
    """

    vehicles: tuple
    couplings: tuple
    title: str = ""

    def __post_init__(self):
        if len(self.vehicles) < 1:
            raise ParameterError("vehicles", len(self.vehicles), "at least one vehicle")
        if len(self.couplings) != len(self.vehicles) - 1:
            raise ParameterError("couplings", len(self.couplings), f"{len(self.vehicles) - 1} (one between each pair of neighbours)")

    @classmethod
    def from_vehicles(cls, vehicles, coupling_types, title: str = "") -> "Train":
        """Train from vehicles and the coupling type behind each (draft gears of both neighbours in series)."""
        vehicles = tuple(vehicles)
        coupling_types = tuple(coupling_types)
        if len(coupling_types) != len(vehicles) - 1:
            raise ParameterError("coupling_types", len(coupling_types), f"{len(vehicles) - 1} (one per neighbour pair)")
        pairs: dict = {}
        couplings = []
        for front, rear, kind in zip(vehicles[:-1], vehicles[1:], coupling_types):
            key = (id(front.draft_gear), id(rear.draft_gear))
            if key not in pairs:
                pairs[key] = series(front.draft_gear, rear.draft_gear)
            couplings.append(Coupling(kind, pairs[key]))
        return cls(vehicles, tuple(couplings), title)

    @property
    def n(self) -> int:
        return len(self.vehicles)

    @property
    def masses(self) -> np.ndarray:
        """Vehicle masses from the front [kg]."""
        return np.array([v.mass for v in self.vehicles])

    @property
    def centre_offsets(self) -> np.ndarray:
        """Distance of each vehicle's centre behind the lead vehicle's centre [m], at unstrained couplings."""
        lengths = np.array([v.length for v in self.vehicles])
        return np.concatenate([[0.0], np.cumsum(0.5 * (lengths[:-1] + lengths[1:]))])

    @property
    def length(self) -> float:
        """Length over the end pulling faces [m]."""
        return float(sum(v.length for v in self.vehicles))

    def describe(self) -> str:
        """Make-up in one line, e.g. ``2 x SS4 + 105 x C80 (couplings: drawbar 70, interlock 34, ...)``."""
        names = [v.name for v in self.vehicles]
        groups, last, count = [], None, 0
        for nm in names + [None]:
            if nm == last:
                count += 1
                continue
            if last is not None:
                groups.append(f"{count} x {last}")
            last, count = nm, 1
        kinds: dict = {}
        for c in self.couplings:
            kinds[c.kind.name] = kinds.get(c.kind.name, 0) + 1
        return " + ".join(groups) + " (couplings: " + ", ".join(f"{k} {v}" for k, v in kinds.items()) + ")"


def _table(name: str, xs, ys, x_unit: str, y_unit: str):
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    if xs.ndim != 1 or xs.shape != ys.shape or xs.size < 1:
        raise ParameterError(name, (xs.tolist(), ys.tolist()), "equal-length lists with at least one point")
    for k in range(xs.size):
        finite(f"{name}[{k}].x", float(xs[k]), x_unit)
        finite(f"{name}[{k}].y", float(ys[k]), y_unit)
    if np.any(np.diff(xs) <= 0.0):
        k = int(np.flatnonzero(np.diff(xs) <= 0.0)[0]) + 1
        raise ParameterError(f"{name}[{k}].x", float(xs[k]), "greater than the previous point (strictly increasing)", x_unit)
    xs.setflags(write=False)
    ys.setflags(write=False)
    return xs, ys


@dataclass(frozen=True)
class Route:
    """Grade and curvature along the route, piecewise linear in the route coordinate s.

    Parameters
    ----------
    grade_s : array_like
        Route positions [m] of the grade points, strictly increasing.
    grade : array_like
        Grade i = rise / run [-] at those points (negative downhill); held
        constant beyond the ends.
    curvature_s, curvature : array_like
        Curvature |1/R| [1/m] against s (linear in the transitions).
    curve_resistance_coefficient : float
        K in w_r = K / R [N/kN, R in m] (Chinese rule: 600).
    sources : tuple of (str, Source)
        Provenance.

    References
    ----------
    Freight paper sec. 2.1 (grade -0.28 .. -0.14 %, curve R = 400 m) and eqs. (2)-(4) (F_W includes
    curving resistance and the grade component); curve resistance 600/R N/kN from TB/T 1407
    (reference pack running_resistance.csv).
    """

    grade_s: np.ndarray
    grade: np.ndarray
    curvature_s: np.ndarray = field(default_factory=lambda: np.array([0.0]))
    curvature: np.ndarray = field(default_factory=lambda: np.array([0.0]))
    curve_resistance_coefficient: float = 600.0
    sources: tuple = ()

    def __post_init__(self):
        gs, gi = _table("route.grade", self.grade_s, self.grade, "m", "-")
        for k, i in enumerate(gi):
            in_range(f"route.grade[{k}]", float(i), -0.1, 0.1, unit="- (rise/run)")
        cs, ck = _table("route.curvature", self.curvature_s, self.curvature, "m", "1/m")
        for k, c in enumerate(ck):
            in_range(f"route.curvature[{k}]", float(c), 0.0, 1.0 / 50.0, unit="1/m (radius >= 50 m)")
        object.__setattr__(self, "grade_s", gs)
        object.__setattr__(self, "grade", gi)
        object.__setattr__(self, "curvature_s", cs)
        object.__setattr__(self, "curvature", ck)
        object.__setattr__(self, "curve_resistance_coefficient",
                           non_negative("route.curve_resistance_coefficient", self.curve_resistance_coefficient, "N/kN m"))

    @classmethod
    def level_tangent(cls) -> "Route":
        """Level straight track (no grade, no curves)."""
        return cls(np.array([0.0]), np.array([0.0]))

    @staticmethod
    def curvature_profile(curves) -> tuple[np.ndarray, np.ndarray]:
        """Curvature points from circular curves ``(start, length, radius, transition)`` [m].

        Each curve: curvature rises linearly from 0 at ``start`` over ``transition``,
        stays 1/radius over ``length``, and falls back over ``transition``.
        """
        s, k = [], []
        for n, (start, length, radius, transition) in enumerate(curves):
            positive(f"route.curves[{n}].radius", radius, "m")
            non_negative(f"route.curves[{n}].length", length, "m")
            non_negative(f"route.curves[{n}].transition", transition, "m")
            tr = max(transition, 1e-3)  # a curve without transition still needs two distinct points
            pts = [(start, 0.0), (start + tr, 1.0 / radius), (start + tr + length, 1.0 / radius),
                   (start + 2 * tr + length, 0.0)]
            if s and pts[0][0] <= s[-1]:
                raise ParameterError(f"route.curves[{n}].start", start, f"after the end of the previous curve ({s[-1]:g} m)", "m")
            for a, b in pts:
                if s and a <= s[-1]:
                    continue  # zero circular length: merge the coincident points
                s.append(a)
                k.append(b)
        if not s:
            return np.array([0.0]), np.array([0.0])
        return np.array(s), np.array(k)

    def grade_at(self, s):
        """Grade i [-] at route position s [m]."""
        return np.interp(s, self.grade_s, self.grade)

    def curvature_at(self, s):
        """Curvature [1/m] at route position s [m]."""
        return np.interp(s, self.curvature_s, self.curvature)


@dataclass(frozen=True)
class Controls:
    """Driver commands against time: notch fractions in [0, 1], piecewise linear in time.

    Parameters
    ----------
    traction, dynamic_brake, air_brake : tuple of (array, array)
        (time [s], notch [-]) for each command; held constant beyond the ends.
    air_brake_propagation_speed : float
        Speed at which the air-brake command travels down the train [m/s]; vehicle k
        sees the command delayed by its distance from the front over this speed.
    sources : tuple of (str, Source)
        Provenance.

    References
    ----------
    Freight paper eqs. (2)-(4): F_TE, F_DB and F_B are functions of speed and notch.
    """

    traction: tuple = ((0.0,), (0.0,))
    dynamic_brake: tuple = ((0.0,), (0.0,))
    air_brake: tuple = ((0.0,), (0.0,))
    air_brake_propagation_speed: float = 250.0
    sources: tuple = ()

    def __post_init__(self):
        for name in ("traction", "dynamic_brake", "air_brake"):
            ts, ys = _table(f"controls.{name}", *getattr(self, name), "s", "-")
            for k, y in enumerate(ys):
                in_range(f"controls.{name}[{k}].notch", float(y), 0.0, 1.0)
            object.__setattr__(self, name, (ts, ys))
        object.__setattr__(self, "air_brake_propagation_speed",
                           positive("controls.air_brake_propagation_speed", self.air_brake_propagation_speed, "m/s"))

    @staticmethod
    def ramp(notch: float, start: float = 0.0, ramp_time: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(time, notch) table: 0 until ``start`` [s], linear to ``notch`` over ``ramp_time`` [s], then held."""
        in_range("notch", notch, 0.0, 1.0)
        non_negative("ramp_time", ramp_time, "s")
        finite("start_time", start, "s")
        if notch == 0.0:
            return np.array([0.0]), np.array([0.0])
        return np.array([start, start + max(ramp_time, 1e-6)]), np.array([0.0, notch])


def grade_force(mass: float, grade):
    """Grade component of the weight along the track [N], > 0 resisting (uphill), for grade i = rise/run.

    References
    ----------
    Freight paper eqs. (2)-(4), F_W: gravity component due to the track grade alpha, m g sin(alpha).
    """
    return mass * G * np.sin(np.arctan(grade))


def curve_resistance(mass: float, curvature, coefficient: float = 600.0):
    """Curving resistance [N] = K |kappa| / 1000 m g, i.e. w_r = K / R [N/kN].

    References
    ----------
    TB/T 1407 (reference pack running_resistance.csv): w_r = 600 / R N/kN.
    """
    return coefficient * np.abs(curvature) / 1000.0 * mass * G


def deceleration_steady_forces(n: int, mass: float, brake_force: float) -> np.ndarray:
    """Closed form: coupling forces [N] of n equal masses braked only at the front by ``brake_force`` [N].

    At constant deceleration a = -brake_force / (n m) the vehicles behind coupling i
    (n - i of them) are decelerated by it alone: F_i = m a (n - i), negative (compression)
    for a braking force > 0.

    References
    ----------
    Newton's second law for the rigid train and for the part behind each coupling.
    """
    a = -brake_force / (n * mass)
    i = np.arange(1, n)
    return mass * a * (n - i)


def pack_couplings(train: Train, pack: int, inside: str = "drawbar") -> tuple[int, int]:
    """Numbers (1-based) of the couplings in front of and behind the ``pack``-th drawbar-coupled unit.

    A pack is a maximal run of vehicles joined by couplings of type ``inside``;
    packs are counted from the front, starting at 1.
    """
    runs, start = [], None
    kinds = [c.kind.name for c in train.couplings]
    for j, k in enumerate(kinds + [None]):
        if k == inside and start is None:
            start = j
        elif k != inside and start is not None:
            runs.append((start, j))  # couplings start..j-1 inside: vehicles start..j (0-based)
            start = None
    if not 1 <= pack <= len(runs):
        raise ParameterError("pack", pack, f"in 1..{len(runs)} (packs of {inside!r} couplings in this train)")
    first_vehicle, last_vehicle = runs[pack - 1][0], runs[pack - 1][1]
    if first_vehicle == 0 or last_vehicle == train.n - 1:
        raise ParameterError("pack", pack, "a pack with a coupling in front and behind")
    # coupling j (1-based) joins vehicles j and j + 1 (1-based)
    return first_vehicle, last_vehicle + 1


__all__ = ["G", "DavisResistance", "VehicleType", "CouplingType", "Coupling", "Train", "Route", "Controls",
           "grade_force", "curve_resistance", "deceleration_steady_forces", "pack_couplings"]
