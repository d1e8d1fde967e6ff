"""Parameter records of the inter-vehicle elements (frozen dataclasses, validated, with provenance).

Every record checks its values on construction and raises
:class:`~workbench.params.ParameterError` naming the parameter, its value and
the allowed range. ``sources`` is a tuple of ``(parameter, Source)`` pairs;
``record.source(key)`` returns one and ``record.assumed()`` lists the values
marked ``assumed``.

Car-end frames: car 1 is the vehicle ahead, car 2 the one behind; body axes
x forward, y left, z up, origin at the carbody centre of mass. The buffer
head faces of a car lie at x = +-semi_length (its length over buffers / 2).

Sign conventions: coupling forces > 0 in tension (``coupler_force_N`` > 0 =
traction); buffer forces >= 0 in compression (they never pull).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..ltd.curves import DraftGearCurve
from ..params import ParameterError, Sourced, choice, finite, in_range, non_negative, positive
from .characteristic import Characteristic, RestraintCurve
from .static import static_equilibrium, tighten_screw


_Sourced = Sourced  # the one provenance mixin of workbench.params


# ---------------------------------------------------------------------------------------------------------------
# screw coupler and buffers (ETR500)

@dataclass(frozen=True)
class ScrewCoupler(_Sourced):
    """Screw coupler (traction gear): chain and screw between the hooks, with the draw gears in series.

    Parameters
    ----------
    name : str
    characteristic : Characteristic
        Tension f_h against elongation e of the unstretched chain [N] / [m]
        (both draw gears and the screw coupling in series).
    damping : float
        Viscous coefficient c_h [N s/m].
    preload : float
        Screw pre-tension F_h,p at the static equilibrium on tangent track [N].
    limit_load : float
        Largest tension the element bears, F_lim [N]; exceeding it is an event.
    sources : tuple of (str, Source)

    References
    ----------
    Santelia et al. (2025), "Model of the traction gear" (after Cheli et al.); derivations/screw_coupler.py.
    """

    name: str
    characteristic: Characteristic
    damping: float
    preload: float
    limit_load: float
    sources: tuple = ()

    def __post_init__(self):
        n = self.name
        object.__setattr__(self, "damping", non_negative(f"{n}.damping", self.damping, "N s/m"))
        object.__setattr__(self, "preload", positive(f"{n}.preload", self.preload, "N"))
        object.__setattr__(self, "limit_load", positive(f"{n}.limit_load", self.limit_load, "N"))
        if self.preload >= self.limit_load:
            raise ParameterError(f"{n}.preload", self.preload, f"below the limit load {self.limit_load:g} N", "N")

    @property
    def preload_elongation(self) -> float:
        """e_p = f_h^-1(F_h,p): elongation of the chain at the preload [m]."""
        return self.characteristic.inverse(self.preload)


@dataclass(frozen=True)
class Buffer(_Sourced):
    """One side buffer: tabulated spring, viscous damping, stroke and free length.

    Parameters
    ----------
    name : str
    characteristic : Characteristic
        Compression force against deformation [N] / [m]; its table ends at the
        stroke, where the end stop (buffer solid) begins.
    damping : float
        Viscous coefficient c [N s/m], > 0 (the series law of two buffers divides by c1 + c2).
    stroke : float
        Buffer stroke [m] (EN 15551: 105 / 110 / 150 mm).
    length : float
        Free length from the mounting point on the headstock to the head face [m].
        A fully compressed buffer must leave the headstocks apart: stroke < length.
    sources : tuple of (str, Source)
    """

    name: str
    characteristic: Characteristic
    damping: float
    stroke: float
    length: float
    sources: tuple = ()

    def __post_init__(self):
        n = self.name
        object.__setattr__(self, "damping", positive(f"{n}.damping", self.damping, "N s/m"))
        object.__setattr__(self, "stroke", positive(f"{n}.stroke", self.stroke, "m"))
        object.__setattr__(self, "length", positive(f"{n}.length", self.length, "m"))
        if self.stroke >= self.length:
            raise ParameterError(f"{n}.stroke", self.stroke,
                                 f"shorter than the buffer's free length {self.length:g} m (a fully compressed "
                                 "buffer would otherwise let the headstocks, i.e. the cars, overlap)", "m")
        if not math.isclose(self.characteristic.travel, self.stroke, rel_tol=0.0, abs_tol=1e-9):
            raise ParameterError(f"{n}.stroke", self.stroke,
                                 f"equal to the end of its characteristic table ({self.characteristic.travel:g} m), "
                                 "where the end stop (buffer solid) begins", "m")


@dataclass(frozen=True)
class BufferHeads(_Sourced):
    """Head geometry and friction of a buffer pair: one flat and one convex (spherical) head.

    Parameters
    ----------
    convex_radius : float
        Radius R_h of the convex head [m].
    half_width, half_height : float
        Half size of the flat head plate [m]; the convex head bears only while the
        contact point lies on it.
    friction : float
        Coulomb coefficient between the heads [-].
    slip_velocity : float
        Regularisation velocity v_eps of the friction law [m/s].
    """

    convex_radius: float
    half_width: float
    half_height: float
    friction: float
    slip_velocity: float
    sources: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "convex_radius", positive("convex_radius", self.convex_radius, "m"))
        object.__setattr__(self, "half_width", positive("half_width", self.half_width, "m"))
        object.__setattr__(self, "half_height", positive("half_height", self.half_height, "m"))
        object.__setattr__(self, "friction", in_range("friction", self.friction, 0.0, 2.0, unit="-"))
        object.__setattr__(self, "slip_velocity", positive("slip_velocity", self.slip_velocity, "m/s"))


ARRANGEMENTS = ("flat_convex", "convex_flat")


@dataclass(frozen=True)
class BufferPair:
    """Two buffers in series between car 1 (ahead) and car 2 (behind), one internal state x2.

    Parameters
    ----------
    ahead, behind : Buffer
        The buffer on car 1's rear end and on car 2's front end.
    heads : BufferHeads
    arrangement : str
        ``"flat_convex"`` (flat head on car 1; the left pair, UIC layout) or
        ``"convex_flat"`` (the right pair).
    """

    ahead: Buffer
    behind: Buffer
    heads: BufferHeads
    arrangement: str

    def __post_init__(self):
        choice("arrangement", self.arrangement, ARRANGEMENTS)

    @property
    def kernel_names(self) -> tuple[str, str]:
        """(overlap kernel, force kernel) of this arrangement."""
        return f"buffer_pair_{self.arrangement}_overlap", f"buffer_pair_{self.arrangement}_force"

    # the force kernel's parameters by their symbol names (kernels.get(kernel_names[1]).params)
    @property
    def L1(self) -> float:
        """Free length of the buffer on car 1 [m]."""
        return self.ahead.length

    @property
    def L2(self) -> float:
        """Free length of the buffer on car 2 [m]."""
        return self.behind.length

    @property
    def R_h(self) -> float:
        """Convex head radius [m]."""
        return self.heads.convex_radius

    @property
    def b_h(self) -> float:
        """Half width of the flat head plate [m]."""
        return self.heads.half_width

    @property
    def h_h(self) -> float:
        """Half height of the flat head plate [m]."""
        return self.heads.half_height

    @property
    def mu(self) -> float:
        """Friction coefficient between the heads [-]."""
        return self.heads.friction

    @property
    def v_eps(self) -> float:
        """Regularisation velocity of the head friction [m/s]."""
        return self.heads.slip_velocity

    def static_deformations(self, force: float) -> tuple[float, float]:
        """(x1, x2): deformations of the two buffers carrying ``force`` [N] at rest [m]."""
        return self.ahead.characteristic.inverse(force), self.behind.characteristic.inverse(force)


@dataclass(frozen=True)
class ScrewCouplingGeometry(_Sourced):
    """Where the hooks and buffers sit on a car end.

    Parameters
    ----------
    buffer_spacing : float
        Lateral distance between the two buffer centres [m] (UIC: 1.75 m).
    buffer_height : float
        Buffer centre height above top of rail [m].
    hook_height : float
        Height of the hooks' pulling points above top of rail [m].
    hook_inset : float
        Distance of the hook's pulling point behind the plane of its car's
        undeformed buffer head faces [m] (> 0).
    """

    buffer_spacing: float
    buffer_height: float
    hook_height: float
    hook_inset: float
    sources: tuple = ()

    def __post_init__(self):
        for k, u in (("buffer_spacing", "m"), ("buffer_height", "m"), ("hook_height", "m"), ("hook_inset", "m")):
            object.__setattr__(self, k, positive(k, getattr(self, k), u))


@dataclass(frozen=True)
class CarEndPoints:
    """Attachment points of one gap in the two body frames [m] (rows: x, y, z; origin at each carbody CoM).

    ``hook1``, ``hook2``: screw-coupler hooks; ``buffer1_left`` ... ``buffer2_right``:
    buffer mounting points on the headstocks (left = +y).
    """

    hook1: np.ndarray
    hook2: np.ndarray
    buffer1_left: np.ndarray
    buffer1_right: np.ndarray
    buffer2_left: np.ndarray
    buffer2_right: np.ndarray


@dataclass(frozen=True)
class ScrewCouplingSet(_Sourced):
    """The coupling of one gap of a buffered train: screw coupler and two buffer pairs.

    Parameters
    ----------
    name : str
    coupler : ScrewCoupler
    buffer : Buffer
        The side buffer (the same on both cars and both sides).
    heads : BufferHeads
    geometry : ScrewCouplingGeometry
    screw_length : float or None
        Unstretched hook-to-hook length L0 of the tightened screw coupling
        [m]. ``None`` (default): tightened until the coupler carries its
        preload at the static equilibrium on tangent track
        (:func:`workbench.coupling.tighten_screw`). Given explicitly, it
        must let that equilibrium exist within the buffer stroke.
    sources : tuple of (str, Source)

    Raises
    ------
    ParameterError
        ``screw_length`` that is not positive, that leaves the chain slack with
        the buffers just touching, or that would need more buffer compression
        than the stroke (the cars would overlap); a preload that closes the
        buffers solid.
    """

    name: str
    coupler: ScrewCoupler
    buffer: Buffer
    heads: BufferHeads
    geometry: ScrewCouplingGeometry
    screw_length: float | None = None
    sources: tuple = ()

    def __post_init__(self):
        if self.screw_length is None:
            object.__setattr__(self, "screw_length", tighten_screw(self))
        else:
            object.__setattr__(self, "screw_length", positive(f"{self.name}.screw_length", self.screw_length, "m"))
            static_equilibrium(self)  # raises a ParameterError naming screw_length if no equilibrium exists

    def pair(self, side: str) -> BufferPair:
        """The left (+y, flat head on car 1) or right (convex head on car 1) buffer pair."""
        choice("side", side, ("left", "right"))
        return BufferPair(self.buffer, self.buffer, self.heads, "flat_convex" if side == "left" else "convex_flat")

    def points(self, semi_length_1: float, semi_length_2: float, cg_height_1: float,
               cg_height_2: float) -> CarEndPoints:
        """Attachment points in the body frames for car 1 (ahead) and car 2 (behind).

        Parameters
        ----------
        semi_length_1, semi_length_2 : float
            Half the length over buffers of each car [m].
        cg_height_1, cg_height_2 : float
            Carbody centre-of-mass heights above top of rail [m].
        """
        g, b = self.geometry, self.buffer
        for k, v in (("semi_length_1", semi_length_1), ("semi_length_2", semi_length_2)):
            positive(k, v, "m")
        h = 0.5 * g.buffer_spacing
        x1, x2 = -(semi_length_1 - b.length), semi_length_2 - b.length
        z1, z2 = g.buffer_height - cg_height_1, g.buffer_height - cg_height_2
        return CarEndPoints(
            hook1=np.array([-(semi_length_1 - g.hook_inset), 0.0, g.hook_height - cg_height_1]),
            hook2=np.array([semi_length_2 - g.hook_inset, 0.0, g.hook_height - cg_height_2]),
            buffer1_left=np.array([x1, h, z1]), buffer1_right=np.array([x1, -h, z1]),
            buffer2_left=np.array([x2, h, z2]), buffer2_right=np.array([x2, -h, z2]),
        )

    def linearised(self, x_ref: float, name: str | None = None) -> "ScrewCouplingSet":
        """The same set with secant characteristics to ``x_ref`` (draw gear and buffers), re-tightened to the preload.

        References
        ----------
        Santelia et al. (2025), sensitivity "lin1" (x_ref = 50 mm) and "lin2" (25 mm).
        """
        coupler = replace(self.coupler, characteristic=self.coupler.characteristic.linearised(x_ref))
        buffer = replace(self.buffer, characteristic=self.buffer.characteristic.linearised(x_ref))
        return replace(self, name=name or f"{self.name} (secant to {x_ref * 1e3:g} mm)", coupler=coupler,
                       buffer=buffer, screw_length=None)


# ---------------------------------------------------------------------------------------------------------------
# centre couplers and drawbars

@dataclass(frozen=True)
class CentreCoupler(_Sourced):
    """Semi-permanent centre coupler: massless bar between pivots, draw gears, restraints at the buffer beams.

    Parameters
    ----------
    name : str
        Configuration, e.g. ``"X2000 Std"``.
    length : float
        Pivot-to-pivot distance in the coupled state, L0 [m].
    pivot_to_buffer_beam : float
        l_bb: distance along the bar from a pivot to its buffer beam [m].
    draw_gear : DraftGearCurve
        Axial characteristic of both draw gears in series (rubber springs, then
        metallic contact as its end stop).
    lateral, vertical : RestraintCurve
        Restraint of the bar's offset at each buffer beam (Fig. 17 (a), (b)).
    lateral_damping : float
        Lateral damper between buffer beam and bar at each car end [N s/m].
    yaw_free, pitch_free : float
        Free angles of the standard coupler [rad] (KTH: 13 and 4 deg), from
        which the Std restraints' free plays l_bb sin(angle) are derived
        (``data/couplers/make_curves.py``); kept for reference and output.
    sources : tuple of (str, Source)

    References
    ----------
    Brabie & Andersson (2009), sec. 3.4.1, Figs 16-17; derivations/centre_coupler.py.
    """

    name: str
    length: float
    pivot_to_buffer_beam: float
    draw_gear: DraftGearCurve
    lateral: RestraintCurve
    vertical: RestraintCurve
    lateral_damping: float
    yaw_free: float
    pitch_free: float
    sources: tuple = ()

    def __post_init__(self):
        n = self.name
        object.__setattr__(self, "length", positive(f"{n}.length", self.length, "m"))
        object.__setattr__(self, "pivot_to_buffer_beam",
                           positive(f"{n}.pivot_to_buffer_beam", self.pivot_to_buffer_beam, "m"))
        if 2.0 * self.pivot_to_buffer_beam >= self.length:
            raise ParameterError(f"{n}.length", self.length,
                                 f"longer than twice pivot_to_buffer_beam ({2 * self.pivot_to_buffer_beam:g} m): "
                                 "otherwise the buffer beams (the cars) overlap", "m")
        object.__setattr__(self, "lateral_damping", non_negative(f"{n}.lateral_damping", self.lateral_damping, "N s/m"))
        object.__setattr__(self, "yaw_free", in_range(f"{n}.yaw_free", self.yaw_free, 0.0, math.pi / 2, unit="rad"))
        object.__setattr__(self, "pitch_free", in_range(f"{n}.pitch_free", self.pitch_free, 0.0, math.pi / 2,
                                                        unit="rad"))
        for which in ("lateral", "vertical"):
            curve = getattr(self, which)
            if curve.contact_offset >= self.pivot_to_buffer_beam:
                raise ParameterError(f"{n}.{which}.contact_offset", curve.contact_offset,
                                     f"below pivot_to_buffer_beam {self.pivot_to_buffer_beam:g} m (an offset "
                                     "l_bb sin(angle) cannot exceed l_bb)", "m")

    # kernel symbols of centre_coupler_deflections / centre_coupler_force
    @property
    def L0(self) -> float:
        """Pivot-to-pivot length in the coupled state [m]."""
        return self.length

    @property
    def l_bb(self) -> float:
        """Pivot to buffer beam [m]."""
        return self.pivot_to_buffer_beam

    def intercarbody_deflection(self, offset: float) -> float:
        """Lateral offset of two parallel carbodies [m] at which the bar's buffer-beam offset is ``offset`` [m].

        The bar between the pivots makes the angle asin(offset / l_bb) with both
        cars; their ends are then offset by L0 sin(angle) = L0 offset / l_bb.
        """
        return self.length * offset / self.pivot_to_buffer_beam


@dataclass(frozen=True)
class OverturningCoupler(_Sourced):
    """The overturning paper's coupler: a bushing with a free yaw swing (derivations/centre_coupler.py).

    Parameters
    ----------
    k_x, k_y, k_z : float
        Longitudinal, lateral (beyond the free swing) and vertical stiffness [N/m].
    k_roll, k_pitch, k_yaw : float
        Roll, pitch and yaw (beyond the free swing) stiffness [N m/rad].
    yaw_free : float
        Free yaw swing psi_free [rad].
    swing_arm : float
        l_s: lever of the free swing; lateral free play y_free = l_s sin(psi_free) [m].
    c_x, c_y, c_z : float
        Damping [N s/m] (the paper gives none).
    """

    name: str
    k_x: float
    k_y: float
    k_z: float
    k_roll: float
    k_pitch: float
    k_yaw: float
    yaw_free: float
    swing_arm: float
    c_x: float = 0.0
    c_y: float = 0.0
    c_z: float = 0.0
    sources: tuple = ()

    def __post_init__(self):
        n = self.name
        for k in ("k_x", "k_y", "k_z"):
            object.__setattr__(self, k, positive(f"{n}.{k}", getattr(self, k), "N/m"))
        for k in ("k_roll", "k_pitch", "k_yaw"):
            object.__setattr__(self, k, positive(f"{n}.{k}", getattr(self, k), "N m/rad"))
        for k in ("c_x", "c_y", "c_z"):
            object.__setattr__(self, k, non_negative(f"{n}.{k}", getattr(self, k), "N s/m"))
        object.__setattr__(self, "yaw_free", in_range(f"{n}.yaw_free", self.yaw_free, 0.0, math.pi / 2, unit="rad"))
        object.__setattr__(self, "swing_arm", positive(f"{n}.swing_arm", self.swing_arm, "m"))

    @property
    def y_free(self) -> float:
        """Lateral free play of the swing, l_s sin(psi_free) [m]."""
        return self.swing_arm * math.sin(self.yaw_free)

    @property
    def psi_free(self) -> float:
        """Free yaw swing [rad] (kernel symbol of ``yaw_free``)."""
        return self.yaw_free


@dataclass(frozen=True)
class Drawbar(_Sourced):
    """RFC drawbar (no slack) or interlock coupler pair (with slack) between two wagons.

    Parameters
    ----------
    name : str
    length : float
        Distance between the centres of the spherical tails (pin holes) in the
        coupled state, L0 [m]; also the lever l of eq. (7).
    draft_gears : DraftGearCurve
        The two draft gears in series (``workbench.ltd.series``).
    slack : float
        Total free slack g of the coupling [m] (0 for the drawbar).
    K_tr : float
        Angular stiffness of the yoke stop, eq. (7) [N/rad].
    yaw_free, pitch_free : float
        Free angles of the yoke stops [rad] (13 and 6 deg for the RFC drawbar).
    sources : tuple of (str, Source)

    References
    ----------
    Freight paper, sec. 2.2.2, 3.1.1, 3.2.2 and eq. (7); derivations/drawbar.py, derivations/draft_gear.py.
    """

    name: str
    length: float
    draft_gears: DraftGearCurve
    slack: float
    K_tr: float
    yaw_free: float
    pitch_free: float
    sources: tuple = ()

    def __post_init__(self):
        n = self.name
        object.__setattr__(self, "length", positive(f"{n}.length", self.length, "m"))
        object.__setattr__(self, "slack", non_negative(f"{n}.slack", self.slack, "m"))
        if self.slack + self.draft_gears.travel >= self.length:
            raise ParameterError(f"{n}.slack", self.slack,
                                 f"with the gear travel {self.draft_gears.travel:g} m, less than the bar length "
                                 f"{self.length:g} m (the pivots, i.e. the cars, would overlap in buff)", "m")
        object.__setattr__(self, "K_tr", positive(f"{n}.K_tr", self.K_tr, "N/rad"))
        object.__setattr__(self, "yaw_free", in_range(f"{n}.yaw_free", self.yaw_free, 0.0, math.pi / 2, unit="rad"))
        object.__setattr__(self, "pitch_free", in_range(f"{n}.pitch_free", self.pitch_free, 0.0, math.pi / 2,
                                                        unit="rad"))

    # kernel symbols of drawbar_force and coupler_pair_force
    @property
    def L0(self) -> float:
        """Tail-to-tail length in the coupled state [m]."""
        return self.length

    @property
    def l_bar(self) -> float:
        """Lever of the yoke stops, eq. (7): the bar length [m]."""
        return self.length

    @property
    def gamma_yaw(self) -> float:
        """Free yaw angle of the yoke stops [rad]."""
        return self.yaw_free

    @property
    def gamma_pitch(self) -> float:
        """Free pitch angle of the yoke stops [rad]."""
        return self.pitch_free

    @property
    def g(self) -> float:
        """Total slack of the coupling [m]."""
        return self.slack


# ---------------------------------------------------------------------------------------------------------------
# articulation

@dataclass(frozen=True)
class ArticulationJoint(_Sourced):
    """Ball-and-socket joint with structural flexibility (car 1's axes).

    Parameters
    ----------
    k_x, k_y, k_z : float
        Longitudinal, lateral, vertical stiffness [N/m].
    c_x, c_y, c_z : float
        Damping [N s/m].
    height : float
        Joint centre above top of rail [m].
    """

    k_x: float
    k_y: float
    k_z: float
    c_x: float
    c_y: float
    c_z: float
    height: float
    sources: tuple = ()

    def __post_init__(self):
        for k in ("k_x", "k_y", "k_z"):
            object.__setattr__(self, k, positive(k, getattr(self, k), "N/m"))
        for k in ("c_x", "c_y", "c_z"):
            object.__setattr__(self, k, non_negative(k, getattr(self, k), "N s/m"))
        object.__setattr__(self, "height", positive("height", self.height, "m"))


@dataclass(frozen=True)
class InterCarbodyDamper(_Sourced):
    """Bilinear (blow-off) line damper between two carbody ends; ``scale`` multiplies the force.

    Parameters
    ----------
    name : str
        ``"longitudinal"`` or ``"anti-roll"``, for messages.
    c1 : float
        Slope below the knee [N s/m].
    c2 : float
        Slope above the knee [N s/m].
    knee_velocity : float
        v_k [m/s].
    scale : float
        Factor on the force (KTH: Std = 1, +50 % = 1.5, ...).
    point1, point2 : array_like
        Attachment points on car 1's rear end and car 2's front end as
        (distance out of the end wall into the gap, lateral y, height above top
        of rail) [m]; :meth:`Articulation.body_points` turns them into body frames.
    """

    name: str
    c1: float
    c2: float
    knee_velocity: float
    scale: float
    point1: np.ndarray
    point2: np.ndarray
    sources: tuple = ()

    def __post_init__(self):
        n = self.name
        object.__setattr__(self, "c1", positive(f"{n}.c1", self.c1, "N s/m"))
        object.__setattr__(self, "c2", positive(f"{n}.c2", self.c2, "N s/m"))
        object.__setattr__(self, "knee_velocity", positive(f"{n}.knee_velocity", self.knee_velocity, "m/s"))
        object.__setattr__(self, "scale", positive(f"{n}.scale", self.scale, "-"))
        for k in ("point1", "point2"):
            p = np.array(getattr(self, k), dtype=float)
            if p.shape != (3,):
                raise ParameterError(f"{n}.{k}", getattr(self, k), "three coordinates [x, y, z]", "m")
            for i, v in enumerate(p):
                finite(f"{n}.{k}[{i}]", float(v), "m")
            p.setflags(write=False)
            object.__setattr__(self, k, p)

    @property
    def v_k(self) -> float:
        """Knee velocity [m/s] (kernel symbol of ``knee_velocity``)."""
        return self.knee_velocity

    def force(self, rate):
        """Damper force [N], > 0 in extension, at extension rate ``rate`` [m/s] (vectorised)."""
        v = np.asarray(rate, dtype=float)
        a = np.abs(v)
        f = np.where(a <= self.knee_velocity, self.c1 * v,
                     np.sign(v) * (self.c1 * self.knee_velocity + self.c2 * (a - self.knee_velocity)))
        return self.scale * f


@dataclass(frozen=True)
class Articulation(_Sourced):
    """Articulated car ends on a median bogie: joint, four corner dampers, one anti-roll damper (KTH 3.5).

    Parameters
    ----------
    name : str
    joint : ArticulationJoint
    longitudinal : tuple of InterCarbodyDamper
        The four corner dampers.
    anti_roll : InterCarbodyDamper
    gap : float
        Distance between the two carbody end walls [m]; the joint sits in its middle.
    """

    name: str
    joint: ArticulationJoint
    longitudinal: tuple
    anti_roll: InterCarbodyDamper
    gap: float
    sources: tuple = field(default=())

    def __post_init__(self):
        if len(self.longitudinal) != 4:
            raise ParameterError(f"{self.name}.longitudinal", len(self.longitudinal), "4 corner dampers")
        object.__setattr__(self, "longitudinal", tuple(self.longitudinal))
        object.__setattr__(self, "gap", positive(f"{self.name}.gap", self.gap, "m"))

    def body_points(self, semi_length_1: float, semi_length_2: float, cg_height_1: float, cg_height_2: float):
        """Body-frame points [m]: ``{"joint": (ball on car 1, socket on car 2), "longitudinal": [...],
        "anti_roll": (p1, p2)}``, from the end-wall positions x = -semi_length_1 (car 1) and
        +semi_length_2 (car 2) and the CoM heights above top of rail."""
        positive("semi_length_1", semi_length_1, "m")
        positive("semi_length_2", semi_length_2, "m")

        def on1(p):
            return np.array([-(semi_length_1 + p[0]), p[1], p[2] - cg_height_1])

        def on2(p):
            return np.array([semi_length_2 + p[0], p[1], p[2] - cg_height_2])

        centre = (0.5 * self.gap, 0.0, self.joint.height)
        return {"joint": (on1(centre), on2(centre)),
                "longitudinal": [(on1(d.point1), on2(d.point2)) for d in self.longitudinal],
                "anti_roll": (on1(self.anti_roll.point1), on2(self.anti_roll.point2))}

    def scaled(self, scale: float) -> "Articulation":
        """The same articulation with every longitudinal damper's force multiplied by ``scale`` (KTH 0 .. +150 %)."""
        return replace(self, longitudinal=tuple(replace(d, scale=scale) for d in self.longitudinal))
