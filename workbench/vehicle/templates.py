"""Vehicle templates: parameter records read from ``data/vehicles/*.toml``, with provenance.

A template is the complete parameter set of one vehicle of a study, as data:
bodies (mass, inertias, centre-of-gravity height), geometry, suspension stages
and the nonlinear elements (dampers with force-velocity curves, bumpstops and
clearances, wedges, side bearings). The equations of motion are not here; the
engine builds its element tables from these records.

Two kinds::

    conventional   carbody + 2 bogie frames + 4 wheelsets (optional bolsters,
                   carried on the secondary springs and lumped with the carbody)

          carbody  ===========================================
                      | secondary (per side)     | secondary
                  [bogie frame]              [bogie frame]
                   | primary | (per axle box)   |        |
                  (ws)      (ws)              (ws)      (ws)

    three_piece    freight wagon: carbody on 2 bolsters (centre plate, side
                   bearings), each bolster on 2 side frames through spring
                   groups and friction wedges, side frames on wheelsets through
                   adapters

Conventions (the same in the files and in the records): SI units; x forward,
y left, z up; heights are above the top of rail (ToR) in the nominal static
position; a "semi" distance is half a distance (e.g. ``semi_wheelbase`` =
wheelbase / 2); inertias are about the body's own centre of gravity along the
body axes. Multiplicity of each element is fixed by the schema (see
:data:`MULTIPLICITY` and ``data/vehicles/README.md``): primary values are per
axle box, secondary spring values per bogie side, the anti-roll bar and the
traction rod per bogie.

Every value carries its source; ``template.source("secondary.kz")`` returns it
and ``template.assumed()`` lists every value marked ``assumed:``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from types import MappingProxyType

import numpy as np

from workbench import params as _p
from workbench.params.units import SI_UNIT, UNITS  # noqa: F401 (the one unit table; names kept for callers)
from workbench.track.alignment import (
    DEFAULT_RAIL_CENTRE_DISTANCE,
    STANDARD_GRAVITY,
    SUPPORTED_GAUGES,
    uncompensated_lateral_acceleration,
)

#: How many of an element one vehicle carries, by the element's ``per`` key.
MULTIPLICITY = {"axle_box": 8, "wheelset": 4, "bogie_side": 4, "bogie": 2}

#: Abscissa and ordinate names a tabulated curve may use, with their dimension.
CURVE_ABSCISSAE = {"velocity": "velocity", "deflection": "length", "angle": "angle"}
CURVE_ORDINATES = {"force": "force", "moment": "moment"}

KINDS = ("conventional", "three_piece")
DIRECTIONS = ("x", "y", "z")
SIDES = ("both", "positive", "negative")
_BODIES = {"conventional": ("wheelset", "bogie_frame", "carbody"),
           "three_piece": ("wheelset", "side_frame", "bolster", "carbody")}


class VehicleParameterError(_p.DataParameterError):
    """A value outside its physical range in a template file (names file, key, value, allowed range)."""

    what = "vehicle file"


class VehicleFileError(_p.DataFileError):
    """A vehicle template file that cannot be used: names the file and the key."""

    what = "vehicle file"
    noun = "vehicle"
    range_error = VehicleParameterError


# ----------------------------------------------------------------------------
# records
# ----------------------------------------------------------------------------

@dataclass(frozen=True)
class TabulatedLaw:
    """Tabulated piecewise-linear characteristic ``y(x)`` (force-velocity, force-deflection).

    Parameters
    ----------
    x, y : tuple of float
        Abscissa (strictly increasing, finite) and ordinate (finite), SI units.
    x_name, y_name : str
        Quantities: ``x_name`` in :data:`CURVE_ABSCISSAE`, ``y_name`` in
        :data:`CURVE_ORDINATES` (units m/s, m, rad and N, N m).
    symmetry : str
        ``"odd"``: points are given for x >= 0 from (0, 0) and y(-x) = -y(x)
        (dampers, symmetric stops); ``"none"``: the points cover the range.
    source : str
        Where the points come from.
    name : str
        Key of the curve in its file (for messages).

    Beyond the last point the curve continues with the slope of the last
    segment (a damper keeps its last damping rate, a stop its last stiffness).
    """

    x: tuple
    y: tuple
    x_name: str
    y_name: str
    symmetry: str
    source: str
    name: str = "curve"

    def __post_init__(self):
        _p.choice(f"{self.name}.x_name", self.x_name, tuple(CURVE_ABSCISSAE))
        _p.choice(f"{self.name}.y_name", self.y_name, tuple(CURVE_ORDINATES))
        _p.choice(f"{self.name}.symmetry", self.symmetry, ("odd", "none"))
        _p.Source(self.source)
        x = tuple(_p.finite(f"{self.name}.{self.x_name}[{i}]", v) for i, v in enumerate(self.x))
        y = tuple(_p.finite(f"{self.name}.{self.y_name}[{i}]", v) for i, v in enumerate(self.y))
        if len(x) != len(y):
            raise _p.ParameterError(f"{self.name}.{self.y_name}", list(self.y),
                                    f"as many points as {self.x_name} ({len(x)}), got {len(y)}")
        if len(x) < 2:
            raise _p.ParameterError(f"{self.name}.{self.x_name}", list(self.x), "at least 2 points")
        if any(b <= a for a, b in zip(x, x[1:])):
            raise _p.ParameterError(f"{self.name}.{self.x_name}", list(self.x), "strictly increasing")
        if self.symmetry == "odd" and (x[0] != 0.0 or y[0] != 0.0):
            raise _p.ParameterError(f"{self.name}", (x[0], y[0]),
                                    "starting at (0, 0) for an odd curve (points given for x >= 0)")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "y", y)

    def full(self) -> tuple[np.ndarray, np.ndarray]:
        """All points as arrays, mirrored to x < 0 for an odd curve."""
        x, y = np.asarray(self.x), np.asarray(self.y)
        if self.symmetry == "odd":
            x = np.concatenate([-x[:0:-1], x])
            y = np.concatenate([-y[:0:-1], y])
        return x, y

    def __call__(self, value):
        """y at ``value`` (piecewise-linear, end segments extended)."""
        x, y = self.full()
        v = np.asarray(value, dtype=float)
        out = np.interp(v, x, y)
        lo, hi = v < x[0], v > x[-1]
        out = np.where(lo, y[0] + (v - x[0]) * (y[1] - y[0]) / (x[1] - x[0]), out)
        out = np.where(hi, y[-1] + (v - x[-1]) * (y[-1] - y[-2]) / (x[-1] - x[-2]), out)
        return float(out) if out.ndim == 0 else out


@dataclass(frozen=True)
class BodyData:
    """A rigid body: mass [kg], inertias about its centre of gravity [kg m^2], cg height above ToR [m]."""

    name: str
    mass: float
    Ixx: float
    Iyy: float
    Izz: float
    cg_height: float

    def __post_init__(self):
        _p.positive(f"{self.name}.mass", self.mass, "kg")
        for k in ("Ixx", "Iyy", "Izz"):
            _p.positive(f"{self.name}.{k}", getattr(self, k), "kg m^2")
        _p.positive(f"{self.name}.cg_height", self.cg_height, "m")


def combine_bodies(name: str, parts) -> BodyData:
    """One rigid body from parts rigidly joined, by the parallel-axis theorem.

    Parameters
    ----------
    name : str
    parts : iterable of (BodyData, float)
        Each part with the longitudinal position x [m] of its cg (all parts on
        y = 0, so no products of inertia arise for parts placed symmetrically).

    Returns
    -------
    BodyData
        Mass sum, cg height mass-weighted, inertias about the combined cg.
    """
    parts = list(parts)
    m = sum(b.mass for b, _ in parts)
    xc = sum(b.mass * x for b, x in parts) / m
    zc = sum(b.mass * b.cg_height for b, _ in parts) / m
    ixx = sum(b.Ixx + b.mass * (b.cg_height - zc) ** 2 for b, _ in parts)
    iyy = sum(b.Iyy + b.mass * ((x - xc) ** 2 + (b.cg_height - zc) ** 2) for b, x in parts)
    izz = sum(b.Izz + b.mass * (x - xc) ** 2 for b, x in parts)
    return BodyData(name, m, ixx, iyy, izz, zc)


@dataclass(frozen=True)
class Geometry:
    """Main dimensions [m] and the wheel profile.

    Attributes
    ----------
    semi_bogie_centre_distance : float
        Half the distance between the bogie centres (pivots), a.
    semi_wheelbase : float
        Half the bogie wheelbase (wheelset centre to bogie centre).
    wheel_radius : float
        Nominal rolling radius of a new wheel r0; the wheelset centre is at
        this height above ToR.
    back_to_back : float
        Distance between the inner (back) faces of the wheels of a wheelset.
    track_gauge : float
        Nominal gauge the wheelsets are set for (1.435 or 1.668).
    semi_length : float
        Half the length over coupling faces or buffers (where the couplers act).
    wheel_profile : str
        Profile name known to ``workbench.contact.profiles`` (e.g. S1002, LM).
    coupler_height : float or None
        Coupler / buffer centre height above ToR where the paper gives it.
    """

    semi_bogie_centre_distance: float
    semi_wheelbase: float
    wheel_radius: float
    back_to_back: float
    track_gauge: float
    semi_length: float
    wheel_profile: str
    coupler_height: float | None = None


@dataclass(frozen=True)
class PrimarySuspension:
    """Primary stage, per axle box (per adapter on a three-piece bogie).

    Stiffness [N/m] and viscous damping [N s/m] in x, y, z between wheelset
    and bogie frame (side frame), acting at ``(+-lateral_semi_spacing, height)``
    on each wheelset.
    """

    kx: float
    ky: float
    kz: float
    cx: float
    cy: float
    cz: float
    lateral_semi_spacing: float
    height: float


@dataclass(frozen=True)
class AdapterSuspension(PrimarySuspension):
    """Three-piece bogie primary stage (per adapter): as :class:`PrimarySuspension`, plus
    ``adapter_semi_width`` [m], half the width over which the adapter pad bears on the side frame
    (two half springs at +-this across the journal)."""

    adapter_semi_width: float = None


@dataclass(frozen=True)
class SecondarySuspension:
    """Secondary stage of a conventional vehicle.

    ``kx, ky, kz, cx, cy, cz`` per bogie side (the springs and any damping
    built into them), acting at ``(+-lateral_semi_spacing, height)`` about each
    bogie centre. ``anti_roll_stiffness`` [N m/rad], ``traction_rod_stiffness``
    [N/m] and ``traction_rod_damping`` [N s/m] per bogie; the traction rod acts
    longitudinally at ``traction_rod_height`` (0 stiffness: no rod).
    """

    kx: float
    ky: float
    kz: float
    cx: float
    cy: float
    cz: float
    lateral_semi_spacing: float
    height: float
    anti_roll_stiffness: float
    traction_rod_stiffness: float
    traction_rod_damping: float
    traction_rod_height: float

    @property
    def roll_stiffness(self) -> float:
        """Secondary roll stiffness per bogie [N m/rad]: 2 kz bs^2 + anti-roll bar."""
        return 2.0 * self.kz * self.lateral_semi_spacing ** 2 + self.anti_roll_stiffness


@dataclass(frozen=True)
class _Placed:
    """Where an element sits: between ``bodies`` ("first/second"), acting along ``direction``.

    One element per ``per`` position (:data:`MULTIPLICITY`), at lateral
    offsets +-``lateral_semi_spacing`` (0: on the centre line; one element for
    ``per = wheelset / bogie``) and height ``height``; with a
    ``longitudinal_offset`` > 0 the element is doubled fore and aft of the
    wheelset or bogie centre.
    """

    name: str
    bodies: tuple
    direction: str
    per: str
    lateral_semi_spacing: float
    height: float
    longitudinal_offset: float

    @property
    def count(self) -> int:
        """Number of such elements in one vehicle."""
        return MULTIPLICITY[self.per] * (2 if self.longitudinal_offset > 0.0 else 1)


@dataclass(frozen=True)
class Damper(_Placed):
    """A damper between two bodies: linear ``damping`` [N s/m] or a ``force_velocity`` curve.

    ``series_stiffness`` [N/m] (rubber bushes, oil compliance: the damper is a
    Maxwell element with one internal state) and ``force_limit`` [N] (blow-off)
    where given, else None. Force opposes the relative velocity of the second
    body with respect to the first along ``direction``.
    """

    damping: float | None = None
    force_velocity: TabulatedLaw | None = None
    series_stiffness: float | None = None
    force_limit: float | None = None

    def force(self, velocity):
        """Damper force [N] for a relative velocity [m/s] (no series spring, limit applied)."""
        v = np.asarray(velocity, dtype=float)
        f = self.damping * v if self.force_velocity is None else np.asarray(self.force_velocity(v))
        if self.force_limit is not None:
            f = np.clip(f, -self.force_limit, self.force_limit)
        return float(f) if np.ndim(f) == 0 else f


@dataclass(frozen=True)
class Stop(_Placed):
    """A bumpstop / clearance ("semi-flexible restriction") between two bodies.

    Deflection d is the displacement of the second body relative to the first
    along ``direction``. No force inside the clearance; beyond it either a
    linear ``stiffness`` [N/m] or a ``force_deflection`` curve (force against
    the deflection measured from zero, including the free play). ``sides``:
    ``both`` (acts for +d and -d), ``positive`` (only d > clearance),
    ``negative`` (only d < -clearance).
    """

    sides: str = "both"
    clearance: float | None = None
    stiffness: float | None = None
    force_deflection: TabulatedLaw | None = None

    def force(self, deflection):
        """Restoring force magnitude [N] against the deflection (signed like d)."""
        d = np.asarray(deflection, dtype=float)
        if self.force_deflection is not None:
            mag = np.asarray(self.force_deflection(np.abs(d)))
        else:
            mag = self.stiffness * np.maximum(np.abs(d) - self.clearance, 0.0)
        f = np.sign(d) * mag
        if self.sides == "positive":
            f = np.where(d > 0.0, f, 0.0)
        elif self.sides == "negative":
            f = np.where(d < 0.0, f, 0.0)
        return float(f) if np.ndim(f) == 0 else f


@dataclass(frozen=True)
class SpringGroup:
    """Three-piece bogie: the central spring group of one side (per bogie side).

    ``force_deflection``: vertical force [N] against compression [m] from the
    unloaded length (two-stage: inner springs engage after a free gap; no
    force in extension, the springs lift off);
    ``kx, ky`` shear stiffness [N/m]; at ``(+-lateral_semi_spacing, height)``;
    ``semi_height`` [m]: half the nest's working height (it acts from its seat
    at ``height - semi_height`` to the bolster underside at ``height + semi_height``).
    The wedge springs are separate (:class:`Wedge`).
    """

    force_deflection: TabulatedLaw
    kx: float
    ky: float
    lateral_semi_spacing: float
    height: float
    semi_height: float


@dataclass(frozen=True)
class Wedge:
    """Three-piece bogie friction wedge, per wedge (2 per bogie side, fore and aft of the bolster).

    ``angle`` [rad] of the sloped face (bolster pocket) from the vertical
    column face; ``friction_column`` and ``friction_slope`` Coulomb
    coefficients on the column wear plate and on the bolster slope;
    ``spring_stiffness`` [N/m] of the wedge (damping) spring under it;
    ``longitudinal_offset`` [m] of the column face from the bolster centre;
    ``regularisation_velocity`` [m/s] v_f of the regularised Coulomb law
    (freight paper Eq. 6).
    """

    angle: float
    friction_column: float
    friction_slope: float
    spring_stiffness: float
    longitudinal_offset: float
    regularisation_velocity: float


@dataclass(frozen=True)
class SideBearing:
    """Three-piece bogie side bearing between bolster and carbody, per bogie side.

    Elastic constant-contact bearing: ``preload`` [N] at the static position,
    ``stiffness`` [N/m]; after ``clearance`` [m] of further compression a rigid
    stop of ``stop_stiffness`` [N/m]; Coulomb ``friction`` against bolster yaw.
    """

    lateral_semi_spacing: float
    height: float
    preload: float
    stiffness: float
    clearance: float
    stop_stiffness: float
    friction: float


@dataclass(frozen=True)
class CentrePlate:
    """Three-piece bogie centre plate (bowl) between bolster and carbody, per bogie.

    ``radius`` [m] of the friction face, ``friction`` Coulomb coefficient
    against yaw, contact ``stiffness`` [N/m] (vertical and lateral), face at
    ``height`` above ToR.
    """

    radius: float
    height: float
    friction: float
    stiffness: float


@dataclass(frozen=True)
class CrossBracing:
    """Three-piece bogie cross bracing between the side frames, per bogie.

    ``axial_stiffness`` [N/m] of each diagonal bar; the bars attach to the
    side frames at ``x = +-semi_x`` [m] and ``height`` [m] above top of rail.
    """

    axial_stiffness: float
    semi_x: float
    height: float


@dataclass(frozen=True)
class StaticLoads:
    """Static forces [N] of a vehicle at rest on level tangent track (symmetric mass distribution).

    Attributes
    ----------
    wheel : float
        Q0, vertical load of one wheel on the rail.
    primary : float
        Vertical force in one primary element (axle box / adapter).
    secondary : float
        Vertical force in one secondary element (bogie side; three-piece: the
        spring group plus the two wedge springs of one side).
    """

    wheel: float
    primary: float
    secondary: float


@dataclass(frozen=True)
class _Template:
    """Fields and helpers common to both kinds."""

    name: str
    kind: str
    title: str
    load_case: str
    load_cases: tuple
    geometry: Geometry
    carbody: BodyData
    carbody_tare: BodyData
    payload: BodyData | None
    wheelset: BodyData
    primary: PrimarySuspension
    dampers: tuple
    stops: tuple
    sources: MappingProxyType = field(repr=False, compare=False)
    path: str = field(repr=False, compare=False)

    # -- provenance ---------------------------------------------------------
    def source(self, key: str) -> str:
        """Source text of a value by its file key, e.g. ``'secondary.kz'`` or ``'dampers.yaw.damping'``."""
        if key not in self.sources:
            near = [k for k in self.sources if k.split(".")[0] == key.split(".")[0]] or sorted(self.sources)
            raise KeyError(f"{key!r} is not a value of vehicle {self.name!r}; keys of that section: {sorted(near)}")
        return self.sources[key]

    def assumed(self) -> dict:
        """Every value marked ``assumed:`` (key -> source text)."""
        return {k: v for k, v in self.sources.items() if _p.Source(v).assumed}

    # -- derived quantities ---------------------------------------------------
    def _bodies(self):
        """(BodyData, count) of every body of the vehicle."""
        raise NotImplementedError

    @property
    def total_mass(self) -> float:
        """Mass of the whole vehicle [kg] for the selected load case."""
        return sum(b.mass * n for b, n in self._bodies())

    @property
    def cg_height(self) -> float:
        """Height of the whole vehicle's centre of gravity above ToR [m] (static, nominal)."""
        return sum(b.mass * n * b.cg_height for b, n in self._bodies()) / self.total_mass

    def static_loads(self, gravity: float = STANDARD_GRAVITY) -> StaticLoads:
        """Static wheel, primary and secondary element forces [N] (by kind)."""
        raise NotImplementedError

    def static_wheel_load(self, gravity: float = STANDARD_GRAVITY) -> float:
        """Q0 [N]: static vertical load of one wheel, g M / 8 (masses placed symmetrically)."""
        return self.static_loads(gravity).wheel

    def damper(self, name: str) -> Damper:
        """The damper ``[dampers.<name>]`` of the file."""
        return self._named(self.dampers, "damper", name)

    def stop(self, name: str) -> Stop:
        """The stop ``[stops.<name>]`` of the file."""
        return self._named(self.stops, "stop", name)

    def _named(self, elements, what: str, name: str):
        for e in elements:
            if e.name == name:
                return e
        raise KeyError(f"no {what} {name!r} in vehicle {self.name!r}; known: {[e.name for e in elements]}")

    def rail_centre_distance(self, rail_centre_distance: float | None = None) -> float:
        """2 b0 [m]: ``rail_centre_distance`` checked (> 0), or, given None, that of the template's gauge."""
        if rail_centre_distance is not None:
            return _p.positive("rail_centre_distance", rail_centre_distance, "m")
        return DEFAULT_RAIL_CENTRE_DISTANCE[self.geometry.track_gauge]

    def overturning_speed(self, radius: float, cant: float, *, rail_centre_distance: float | None = None,
                          gravity: float = STANDARD_GRAVITY, small_angle: bool = False) -> float:
        """Quasi-static overturning speed [m/s] of the vehicle taken as one rigid body.

        The speed at which the wheels on the low (inner) rail unload fully: the
        resultant of gravity and the centrifugal force passes through the
        high-rail contact. Assumptions: one rigid body (no suspension roll, no
        lateral shift of the carbody, no wheelset lateral displacement), cg on
        the track centre line at height ``h_cg = self.cg_height`` above the
        track plane, contact points at +-b0 with ``2 b0`` the rail-centre
        distance, steady curving, no wind, no coupler forces.

        In the track plane (cant angle phi, ``sin phi = h / (2 b0)``) the
        lateral and normal specific forces are
        ``a_y = v^2/R cos phi - g sin phi`` and ``a_n = g cos phi + v^2/R sin phi``;
        the moment about the high-rail contact vanishes for the low rail when
        ``a_y h_cg = a_n b0`` (the balance is written about the high rail; the
        low-rail wheel load is what goes to zero), so::

            v^2 / R = g (b0 / h_cg + tan phi) / (1 - tan phi b0 / h_cg)

        exact in phi. ``small_angle=True`` replaces tan phi by h / (2 b0), the
        common textbook form (for R = 200 m, h = 140 mm, 2 b0 = 1.5 m the two
        differ by 0.04 % in v).

        Parameters
        ----------
        radius : float
            Curve radius R [m] (> 0).
        cant : float
            Cant h [m] (>= 0, raising the outer rail).
        rail_centre_distance : float, optional
            2 b0 [m]; default ``DEFAULT_RAIL_CENTRE_DISTANCE`` for the
            template's gauge (1.500 m for 1435 mm, 1.733 m for 1668 mm).
        gravity : float
            g [m/s^2].
        small_angle : bool
            Use tan phi ~ h / (2 b0).

        Returns
        -------
        float
            v [m/s]; ``math.inf`` when ``tan phi >= h_cg / b0`` (the resultant
            cannot pass outside the high rail at any speed).

        References
        ----------
        The standard quasi-static moment balance of a rigid vehicle on canted
        track; the mechanism as described in the overturning study paper
        (Sun 2018, Introduction, after Matsumoto et al. 2016).
        """
        R = _p.positive("radius", radius, "m")
        h = _p.non_negative("cant", cant, "m")
        b = self.rail_centre_distance(rail_centre_distance)
        b0 = b / 2.0
        s = _p.in_range("cant / rail_centre_distance", h / b, 0.0, 1.0, high_open=True)
        g = _p.positive("gravity", gravity, "m/s^2")
        tan_phi = s if small_angle else s / math.sqrt(1.0 - s * s)
        hcg = self.cg_height
        denominator = 1.0 - tan_phi * b0 / hcg
        if denominator <= 0.0:
            return math.inf
        return math.sqrt(R * g * (b0 / hcg + tan_phi) / denominator)

    def uncompensated_acceleration(self, speed, radius: float, cant: float, *,
                                   rail_centre_distance: float | None = None,
                                   gravity: float = STANDARD_GRAVITY):
        """a_nc = v^2 / R - g h / (2 b0) [m/s^2] on a left curve of radius R with cant h.

        The formula of :func:`workbench.track.alignment.uncompensated_lateral_acceleration`
        (the one the runs use); the rail-centre distance defaults to the
        template's gauge. ``speed`` [m/s] may be an array.
        """
        R = _p.positive("radius", radius, "m")
        return uncompensated_lateral_acceleration(speed, 1.0 / R, cant, self.rail_centre_distance(
            rail_centre_distance), gravity)


@dataclass(frozen=True)
class VehicleTemplate(_Template):
    """A conventional vehicle: carbody, 2 bogie frames, 4 wheelsets (optional bolsters).

    ``carbody`` is the body the engine uses: the tare carbody of the file
    (``carbody_tare``) with the payload of ``load_case`` rigidly added.
    ``bolster`` (or None) rides on the secondary springs and turns with the
    carbody; :meth:`carbody_with_bolsters` lumps the two bolsters into the
    carbody for a 7-body model.
    """

    bogie_frame: BodyData = None
    bolster: BodyData | None = None
    secondary: SecondarySuspension = None

    def _bodies(self):
        out = [(self.carbody, 1), (self.bogie_frame, 2), (self.wheelset, 4)]
        if self.bolster is not None:
            out.append((self.bolster, 2))
        return out

    def carbody_with_bolsters(self) -> BodyData:
        """The carbody with both bolsters (at x = +-a) rigidly added; the carbody itself if none."""
        if self.bolster is None:
            return self.carbody
        a = self.geometry.semi_bogie_centre_distance
        return combine_bodies("carbody+bolsters", [(self.carbody, 0.0), (self.bolster, a), (self.bolster, -a)])

    def static_loads(self, gravity: float = STANDARD_GRAVITY) -> StaticLoads:
        """Static wheel, primary (per axle box) and secondary (per side) forces [N]."""
        g = _p.positive("gravity", gravity, "m/s^2")
        sprung = self.carbody.mass + (2 * self.bolster.mass if self.bolster else 0.0)
        above_primary = sprung + 2 * self.bogie_frame.mass
        return StaticLoads(wheel=g * self.total_mass / 8.0, primary=g * above_primary / 8.0,
                           secondary=g * sprung / 4.0)

    def static_deflections(self, gravity: float = STANDARD_GRAVITY) -> dict:
        """Static deflection [m] of the primary and secondary springs (linear kz)."""
        s = self.static_loads(gravity)
        return {"primary": s.primary / self.primary.kz, "secondary": s.secondary / self.secondary.kz}


@dataclass(frozen=True)
class ThreePieceTemplate(_Template):
    """A freight wagon on two three-piece bogies.

    Bodies: carbody (tare + payload of ``load_case``), 2 bolsters, 4 side
    frames, 4 wheelsets. Adapters are the ``primary`` stage (per axle box).
    """

    bolster: BodyData = None
    side_frame: BodyData = None
    spring_group: SpringGroup = None
    wedge: Wedge = None
    side_bearing: SideBearing = None
    centre_plate: CentrePlate = None
    cross_bracing: CrossBracing = None

    def _bodies(self):
        return [(self.carbody, 1), (self.bolster, 2), (self.side_frame, 4), (self.wheelset, 4)]

    def static_loads(self, gravity: float = STANDARD_GRAVITY) -> StaticLoads:
        """Static wheel, adapter and per-side spring-nest forces [N]."""
        g = _p.positive("gravity", gravity, "m/s^2")
        on_springs = self.carbody.mass + 2 * self.bolster.mass
        return StaticLoads(wheel=g * self.total_mass / 8.0,
                           primary=g * (on_springs + 4 * self.side_frame.mass) / 8.0,
                           secondary=g * on_springs / 4.0)

    def spring_nest_force(self, compression):
        """Vertical force [N] of one side's spring nest (group + 2 wedge springs) at a compression [m]."""
        c = np.maximum(np.asarray(compression, dtype=float), 0.0)  # coil springs do not pull
        f = np.asarray(self.spring_group.force_deflection(c)) + 2.0 * self.wedge.spring_stiffness * c
        return float(f) if f.ndim == 0 else f

    def static_deflections(self, gravity: float = STANDARD_GRAVITY) -> dict:
        """Static compression [m] of the adapters (linear kz) and of the spring nests (two-stage curve)."""
        s = self.static_loads(gravity)
        lo, hi = 0.0, 1.0
        if self.spring_nest_force(hi) < s.secondary:
            raise _p.ParameterError("spring_group.force_deflection", self.spring_group.force_deflection.y,
                                    f"able to carry the static load {s.secondary:.0f} N within 1 m")
        for _ in range(200):  # bisection on a monotonic curve: 200 halvings reach round-off
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.spring_nest_force(mid) < s.secondary else (lo, mid)
        return {"primary": s.primary / self.primary.kz, "secondary": 0.5 * (lo + hi)}


# ----------------------------------------------------------------------------
# schema: key -> (dimension, check); dimension None for a text value
# ----------------------------------------------------------------------------

_POS, _NONNEG, _FRAC, _ANGLE = "positive", "non_negative", "fraction", "acute angle"
_BODY = {"mass": ("mass", _POS), "Ixx": ("inertia", _POS), "Iyy": ("inertia", _POS),
         "Izz": ("inertia", _POS), "cg_height": ("length", _POS)}
_WHEELSET = {k: v for k, v in _BODY.items() if k != "cg_height"}
_GEOMETRY = {"semi_bogie_centre_distance": ("length", _POS), "semi_wheelbase": ("length", _POS),
             "wheel_radius": ("length", _POS), "back_to_back": ("length", _POS),
             "track_gauge": ("length", _POS), "semi_length": ("length", _POS), "wheel_profile": (None, None)}
_GEOMETRY_OPTIONAL = {"coupler_height": ("length", _POS)}
_PRIMARY = {"kx": ("stiffness", _POS), "ky": ("stiffness", _POS), "kz": ("stiffness", _POS),
            "cx": ("damping", _NONNEG), "cy": ("damping", _NONNEG), "cz": ("damping", _NONNEG),
            "lateral_semi_spacing": ("length", _POS), "height": ("length", _POS)}
_SECONDARY = dict(_PRIMARY, anti_roll_stiffness=("rotational stiffness", _NONNEG),
                  traction_rod_stiffness=("stiffness", _NONNEG), traction_rod_damping=("damping", _NONNEG),
                  traction_rod_height=("length", _POS))
_PLACED = {"lateral_semi_spacing": ("length", _NONNEG), "height": ("length", _POS)}
_PLACED_OPTIONAL = {"longitudinal_offset": ("length", _NONNEG)}
_DAMPER_OPTIONAL = dict(_PLACED_OPTIONAL, damping=("damping", _POS), series_stiffness=("stiffness", _POS),
                        force_limit=("force", _POS))
_STOP_OPTIONAL = dict(_PLACED_OPTIONAL, clearance=("length", _NONNEG), stiffness=("stiffness", _POS))
_PLACED_TEXT = ("bodies", "direction", "per")
_SPRING_GROUP = {"kx": ("stiffness", _POS), "ky": ("stiffness", _POS),
                 "lateral_semi_spacing": ("length", _POS), "height": ("length", _POS),
                 "semi_height": ("length", _POS)}
_WEDGE = {"angle": ("angle", _ANGLE), "friction_column": ("dimensionless", _FRAC),
          "friction_slope": ("dimensionless", _FRAC), "spring_stiffness": ("stiffness", _POS),
          "longitudinal_offset": ("length", _POS), "regularisation_velocity": ("velocity", _POS)}
_SIDE_BEARING = {"lateral_semi_spacing": ("length", _POS), "height": ("length", _POS),
                 "preload": ("force", _NONNEG), "stiffness": ("stiffness", _POS),
                 "clearance": ("length", _NONNEG), "stop_stiffness": ("stiffness", _POS),
                 "friction": ("dimensionless", _FRAC)}
_CENTRE_PLATE = {"radius": ("length", _POS), "height": ("length", _POS), "friction": ("dimensionless", _FRAC),
                 "stiffness": ("stiffness", _POS)}
_CROSS_BRACING = {"axial_stiffness": ("stiffness", _POS), "semi_x": ("length", _POS), "height": ("length", _POS)}
# an adapter bears on the side frame over a width: two half springs at +-adapter_semi_width
_PRIMARY_THREE_PIECE = dict(_PRIMARY, adapter_semi_width=("length", _POS))
_LOAD_CASE_OPTIONAL = {"payload_cg_height": ("length", _POS), "payload_Ixx": ("inertia", _POS),
                       "payload_Iyy": ("inertia", _POS), "payload_Izz": ("inertia", _POS)}

_CHECKS = {_POS: _p.positive, _NONNEG: _p.non_negative,
           _FRAC: lambda name, x, unit: _p.in_range(name, x, 0.0, 1.0, unit=unit),
           _ANGLE: lambda name, x, unit: _p.in_range(name, x, 0.0, math.pi / 2, low_open=True, high_open=True,
                                                     unit=unit)}


def _table(spec: dict, optional: dict | None = None, *, text: tuple = (), curves: dict | None = None,
           required: bool = True) -> _p.Table:
    """The reader's table of a spec (key -> (dimension, check); dimension None: a text with a source)."""
    def node(dim, check, required):
        absent = {} if required else {"required": False, "default": None}
        return _p.Text(**absent) if dim is None else _p.Value(dim, check=_CHECKS[check], **absent)

    fields = {k: node(dim, check, True) for k, (dim, check) in spec.items()}
    fields.update({k: node(dim, check, False) for k, (dim, check) in (optional or {}).items()})
    fields.update({k: _p.Plain(str) for k in text})
    fields.update({k: _p.Tabulated({a: CURVE_ABSCISSAE[a] for a in abscissae}, {ordinate: CURVE_ORDINATES[ordinate]},
                                   required=False, default=None)
                   for k, (abscissae, ordinate) in (curves or {}).items()})
    return _p.Table(fields, required=required)


_TOP_TEXT = {"kind": _p.Plain(str, choices=KINDS), "title": _p.Plain(str), "default_load_case": _p.Plain(str)}
_LOAD_CASES = _p.TableOf(_table({"payload_mass": ("mass", _NONNEG)}, _LOAD_CASE_OPTIONAL))
_DAMPERS = _p.TableOf(_table(_PLACED, _DAMPER_OPTIONAL, text=_PLACED_TEXT,
                             curves={"force_velocity": (("velocity",), "force")}), required=False, nonempty=False)
_STOPS = _p.TableOf(_table(_PLACED, _STOP_OPTIONAL, text=_PLACED_TEXT + ("sides",),
                           curves={"force_deflection": (("deflection",), "force")}), required=False, nonempty=False)
_SCHEMAS = {
    "conventional": _p.Table({
        **_TOP_TEXT, "geometry": _table(_GEOMETRY, _GEOMETRY_OPTIONAL), "carbody": _table(_BODY),
        "bogie_frame": _table(_BODY), "wheelset": _table(_WHEELSET), "primary": _table(_PRIMARY),
        "secondary": _table(_SECONDARY), "load_cases": _LOAD_CASES,
        "bolster": _table(_BODY, required=False),
        "dampers": _DAMPERS, "stops": _STOPS}),
    "three_piece": _p.Table({
        **_TOP_TEXT, "geometry": _table(_GEOMETRY, _GEOMETRY_OPTIONAL), "carbody": _table(_BODY),
        "bolster": _table(_BODY), "side_frame": _table(_BODY), "wheelset": _table(_WHEELSET),
        "primary": _table(_PRIMARY_THREE_PIECE),
        "spring_group": _table(_SPRING_GROUP, curves={"force_deflection": (("deflection",), "force")}),
        "wedge": _table(_WEDGE), "side_bearing": _table(_SIDE_BEARING), "centre_plate": _table(_CENTRE_PLATE),
        "cross_bracing": _table(_CROSS_BRACING), "load_cases": _LOAD_CASES, "dampers": _DAMPERS, "stops": _STOPS}),
}


def available_vehicles() -> list:
    """Names of the templates shipped in ``data/vehicles/``."""
    return _p.available("vehicles")


def _fail(path, where: str, message: str):
    """A VehicleFileError for the section ``where`` (``'stops.primary_lateral'``) of the file."""
    raise VehicleFileError.at(path, tuple(where.split(".")), message, table=True)


def _law(path, key: str, v: dict | None) -> TabulatedLaw | None:
    if v is None:
        return None
    try:
        return TabulatedLaw(v["x"], v["y"], v["x_name"], v["y_name"], v["symmetry"], v["source"], name=key)
    except _p.ParameterError as err:
        raise VehicleParameterError(path, err) from None


def _body(path, v: dict, name: str, cg_height: float | None = None) -> BodyData:
    try:
        return BodyData(name, v["mass"], v["Ixx"], v["Iyy"], v["Izz"], v["cg_height"] if cg_height is None
                        else cg_height)
    except _p.ParameterError as err:
        raise VehicleParameterError(path, err) from None


def _placed(path, kind: str, key: str, v: dict, sources: dict, curve: str) -> dict:
    v = dict(v)
    bodies = tuple(v["bodies"].split("/"))
    if len(bodies) != 2 or any(b not in _BODIES[kind] for b in bodies) or bodies[0] == bodies[1]:
        _fail(path, key, f"bodies = {v['bodies']!r} is not 'first/second' of two different bodies of "
                         f"{list(_BODIES[kind])}")
    for k, allowed in (("direction", DIRECTIONS), ("per", tuple(MULTIPLICITY)), ("sides", SIDES)):
        if k in v and v[k] not in allowed:
            _fail(path, key, f"{k} = {v[k]!r} is not one of {list(allowed)}")
    v["bodies"] = bodies
    if v["longitudinal_offset"] is None:
        v["longitudinal_offset"] = 0.0
        sources[f"{key}.longitudinal_offset"] = ("structure: no longitudinal_offset in the file, the element "
                                                 "sits at the wheelset or bogie centre (0 m)")
    v[curve] = _law(path, f"{key}.{curve}", v[curve])
    return v


def _dampers(path, kind: str, values: dict, sources: dict) -> tuple:
    out = []
    for name, table in values["dampers"].items():
        v = _placed(path, kind, f"dampers.{name}", table, sources, "force_velocity")
        if (v["damping"] is None) == (v["force_velocity"] is None):
            _fail(path, f"dampers.{name}", "give exactly one of 'damping' (linear) or 'force_velocity' (curve)")
        out.append(Damper(name=name, **v))
    return tuple(out)


def _stops(path, kind: str, values: dict, sources: dict) -> tuple:
    out = []
    for name, table in values["stops"].items():
        v = _placed(path, kind, f"stops.{name}", table, sources, "force_deflection")
        linear = v["clearance"] is not None and v["stiffness"] is not None
        partial = (v["clearance"] is None) != (v["stiffness"] is None)
        if partial or linear == (v["force_deflection"] is not None):
            _fail(path, f"stops.{name}", "give either 'clearance' and 'stiffness' or a 'force_deflection' curve")
        if v["force_deflection"] is not None and v["force_deflection"].symmetry != "odd":
            _fail(path, f"stops.{name}", "a stop curve gives |force| for deflection >= 0 from (0, 0): "
                                         "force_deflection needs symmetry = \"odd\" ('sides' says where it acts)")
        out.append(Stop(name=name, **v))
    return tuple(out)


def _payload(path, v: dict, case: str) -> BodyData | None:
    key = f"load_cases.{case}"
    if v["payload_mass"] == 0.0:
        given = [k for k in _LOAD_CASE_OPTIONAL if v[k] is not None]
        if given:
            _fail(path, key, f"an empty load case (payload_mass = 0) takes no other keys (got {given[0]!r})")
        return None
    missing = [k for k in _LOAD_CASE_OPTIONAL if v[k] is None]
    if missing:
        _fail(path, key, f"missing key {missing[0]!r}: a payload needs {list(_LOAD_CASE_OPTIONAL)}")
    return BodyData(f"payload ({case})", v["payload_mass"], v["payload_Ixx"], v["payload_Iyy"],
                    v["payload_Izz"], v["payload_cg_height"])


def load_vehicle(name_or_path, load_case: str | None = None):
    """Read a vehicle template from ``data/vehicles/<name>.toml`` or a path.

    Parameters
    ----------
    name_or_path : str or Path
        A name of :func:`available_vehicles` or the path of a ``.toml`` file.
    load_case : str, optional
        A ``[load_cases.<name>]`` of the file; default the file's
        ``default_load_case``.

    Returns
    -------
    VehicleTemplate or ThreePieceTemplate
        By the file's ``kind``.

    Raises
    ------
    VehicleFileError
        Unknown vehicle (lists the known ones), missing file, invalid TOML,
        missing or unknown key, missing source, unknown unit: the message
        names the file and the key.
    VehicleParameterError
        (a :class:`workbench.params.ParameterError`) a value outside its
        physical range (negative mass, zero inertia, non-monotonic curve),
        naming the file, the key, the value and what is allowed.
    """
    path = _p.data_path("vehicles", name_or_path, error=VehicleFileError)
    doc = _p.load_toml(path, error=VehicleFileError)
    kind = doc.get("kind")
    if kind not in KINDS:
        raise VehicleFileError.at(path, ("kind",), f"{kind!r} is not a kind of template", allowed=", ".join(KINDS))
    values, sources = _p.read_sourced(doc, _SCHEMAS[kind], path=path, error=VehicleFileError)
    cases = tuple(values["load_cases"])
    case = values["default_load_case"] if load_case is None else load_case
    if case not in cases:
        raise VehicleFileError.at(path, ("default_load_case" if load_case is None else "load_cases",),
                                  f"load case {case!r} is not in the file; known: {list(cases)}")

    g = dict(values["geometry"])
    if not any(abs(g["track_gauge"] - s) < 1e-9 for s in SUPPORTED_GAUGES):
        raise VehicleParameterError(path, _p.ParameterError("geometry.track_gauge", g["track_gauge"],
                                                            f"one of {list(SUPPORTED_GAUGES)}", "m"))
    g["track_gauge"] = min(SUPPORTED_GAUGES, key=lambda s: abs(s - g["track_gauge"]))
    _check_profile(path, g["wheel_profile"])
    if g["back_to_back"] >= g["track_gauge"]:
        raise VehicleParameterError(path, _p.ParameterError("geometry.back_to_back", g["back_to_back"],
                                                            f"< track gauge {g['track_gauge']} m", "m"))
    geometry = Geometry(**g)

    wheelset = _body(path, values["wheelset"], "wheelset", cg_height=geometry.wheel_radius)
    sources["wheelset.cg_height"] = "derived: wheelset centre at the nominal wheel radius (geometry.wheel_radius)"
    carbody_tare = _body(path, values["carbody"], "carbody")
    for c in cases:  # every load case is checked, not only the one selected
        p = _payload(path, values["load_cases"][c], c)
        if c == case:
            payload = p
    carbody = carbody_tare if payload is None else combine_bodies(
        "carbody", [(carbody_tare, 0.0), (replace(payload, name="payload"), 0.0)])
    primary = (AdapterSuspension(**values["primary"]) if kind == "three_piece"
               else PrimarySuspension(**values["primary"]))
    common = dict(name=path.stem, kind=kind, title=values["title"], load_case=case, load_cases=cases,
                  geometry=geometry, carbody=carbody, carbody_tare=carbody_tare, payload=payload,
                  wheelset=wheelset, primary=primary, dampers=_dampers(path, kind, values, sources),
                  stops=_stops(path, kind, values, sources), path=str(path))
    if kind == "conventional":
        parts = dict(bogie_frame=_body(path, values["bogie_frame"], "bogie_frame"),
                     bolster=_body(path, values["bolster"], "bolster") if "bolster" in values else None,
                     secondary=SecondarySuspension(**values["secondary"]))
        return VehicleTemplate(**common, **parts, sources=MappingProxyType(sources))
    sg = dict(values["spring_group"])
    if sg["force_deflection"] is None:
        _fail(path, "spring_group", "missing the two-stage vertical force_deflection curve")
    fd = sg["force_deflection"] = _law(path, "spring_group.force_deflection", sg["force_deflection"])
    if fd.x[0] != 0.0 or fd.y[0] != 0.0 or any(b <= a for a, b in zip(fd.y, fd.y[1:])):
        raise VehicleParameterError(path, _p.ParameterError(
            "spring_group.force_deflection.force", list(fd.y), "starting at (0, 0) and strictly increasing"))
    parts = dict(bolster=_body(path, values["bolster"], "bolster"),
                 side_frame=_body(path, values["side_frame"], "side_frame"), spring_group=SpringGroup(**sg),
                 wedge=Wedge(**values["wedge"]), side_bearing=SideBearing(**values["side_bearing"]),
                 centre_plate=CentrePlate(**values["centre_plate"]),
                 cross_bracing=CrossBracing(**values["cross_bracing"]))
    return ThreePieceTemplate(**common, **parts, sources=MappingProxyType(sources))


def _check_profile(path, name: str) -> None:
    # imported here: the profile registry is needed only to check the name
    from workbench.contact.profiles import builtin_names

    known = builtin_names()
    if name.lower() not in {k.lower() for k in known}:
        raise VehicleFileError.at(path, ("geometry", "wheel_profile"), f"{name!r} is not a profile of "
                                  f"workbench.contact.profiles; known: {list(known)}")
