"""Build a System: bodies, force elements, curves and events in Python, compiled into flat arrays.

    b = SystemBuilder(alignment=None)                       # None: straight level track along +x
    b.add_body("carbody", mass=32e3, inertia=(5.6e4, 1.97e6, 1.97e6), r0=(0, 0, 1.8))
    k = b.add_curve([-0.1, 0.0, 0.1], [-2e5, 0.0, 2e5])      # piecewise-linear characteristic
    b.add_spring_damper("secondary_left", "bogie", (0, 1, 0.5), "carbody", (0, 1, -1.3),
                        stiffness=(1.6e5, 1.6e5, 0.0), damping=(0, 0, 2e4), stiffness_curves=(None, None, k))
    b.add_event("secondary_left_fails", element="secondary_left", action="deactivate", time=1.0)
    system = b.build()                                       # frozen System (numpy arrays + name tables)

Conventions
-----------
* Body references are names; ``"ground"`` (or None, or -1) is the fixed
  ground. Points are given in the body frame [m] (ground: global; a
  track-following ground point: the track frame at body j's projected s).
* Element axes are the columns of ``axes`` (a 3x3 rotation matrix, default
  identity) in the reference ``frame``: ``"i"`` (body i, the default),
  ``"j"`` (body j) or ``"global"``. With ``ground="track"`` the reference is
  the track frame at body j's projected arc length.
* Free offsets / lengths default to the initial configuration (the element
  is relaxed at the start, computed from the initial state at build time);
  give them explicitly for a preload.
* Every numeric parameter is validated here (ParameterError naming it);
  nothing is a literal in the engine: all values come from the caller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import params as _p
from ..kernels import get as _kernel
from ..track.alignment import Alignment, STANDARD_GRAVITY, Tangent
from . import curves as _curves
from . import layout as L
from .elements import buffer_pair as _buffer_pair
from .elements import centre_coupler as _centre_coupler
from .elements import drawbar as _drawbar
from .elements import overturning_coupler as _overturning_coupler
from .elements import screw_coupler as _screw_coupler
from .elements import (ANTI_ROLL_BAR, BUMPSTOP, ELEMENT_TYPES, FRICTION, SERIES_SPRING_DAMPER, SPRING_DAMPER,
                       TRACTION_ROD, WHEEL_RAIL)
from .elements import OBSTACLE
from .integrate import BODY_CHANNELS, N_ENERGY_CHANNELS

GROUND = "ground"
BODY_CHANNEL_NAMES = ("x_m", "y_m", "z_m", "yaw_rad", "pitch_rad", "roll_rad", "vx_m_per_s", "vy_m_per_s",
                      "vz_m_per_s", "omega_x_rad_per_s", "omega_y_rad_per_s", "omega_z_rad_per_s")
ENERGY_CHANNEL_NAMES = ("kinetic_energy_J", "gravity_energy_J", "elastic_energy_J", "dissipated_energy_J",
                        "support_work_J", "event_energy_J", "energy_balance_J")
AXIS_NAMES = {"x": 0, "y": 1, "z": 2}
assert len(BODY_CHANNEL_NAMES) == BODY_CHANNELS and len(ENERGY_CHANNEL_NAMES) == N_ENERGY_CHANNELS

#: default straight track when the builder gets no alignment (10 km, continued beyond its ends)
_DEFAULT_TRACK_LENGTH = 10_000.0


@dataclass(frozen=True)
class ElementInfo:
    """Where one element lives in the flat System."""

    name: str
    type: str          # ElementType.name
    row: int           # row in its type's tables
    out: int           # first index of its outputs in eout
    outputs: tuple     # output names (without the element prefix)
    state: int         # first internal state index in y, -1 if none
    bodies: tuple      # (body_i name, body_j name)


@dataclass(frozen=True)
class System:
    """A compiled multibody system: flat arrays for the engine plus the name tables.

    Attributes
    ----------
    arrays : SystemArrays
        Everything the compiled right-hand side reads (see :mod:`.layout`).
    body_names : tuple of str
        Body names in state order (body b owns ``y[13 b : 13 b + 13]``).
    elements : dict
        :class:`ElementInfo` by element name, in creation order.
    output_names : tuple of str
        Names of the element outputs, ``<element>_<output>`` with units.
    channel_names : tuple of str
        Columns of a run's channels: ``time_s``, 12 per body, the element
        outputs, 7 energy channels.
    event_names : tuple of str
    state_names : tuple of str
        Name of every entry of the state vector.
    initial_state : ndarray
        The state at t = 0 from the bodies' initial values (internal states 0).
    alignment : Alignment
        The track the bodies are projected on.
    """

    arrays: L.SystemArrays
    body_names: tuple
    elements: dict
    output_names: tuple
    channel_names: tuple
    event_names: tuple
    state_names: tuple
    initial_state: np.ndarray
    alignment: Alignment
    float_blocks: dict = field(repr=False)   # type key -> (start, rows, cols) in arrays.fbuf

    @property
    def n_bodies(self) -> int:
        return self.arrays.n_bodies

    @property
    def element_names(self) -> tuple:
        """Element names in creation order (the order of their outputs in the channels)."""
        return tuple(self.elements)

    def body_index(self, name: str) -> int:
        """Index of a body by name (KeyError listing the bodies otherwise)."""
        try:
            return self.body_names.index(name)
        except ValueError:
            raise KeyError(f"no body {name!r}; bodies: {', '.join(self.body_names)}") from None

    def mutable_copy(self) -> L.SystemArrays:
        """Arrays for one run: the tables events may change are copies, the float views rebuilt on them."""
        a = self.arrays
        fbuf = a.fbuf.copy()
        views = {}
        for t in ELEMENT_TYPES:
            start, rows, cols = self.float_blocks[t.key]
            views[f"{t.key}_f"] = fbuf[start:start + rows * cols].reshape(rows, cols)
        return a._replace(fbuf=fbuf, ev_i=a.ev_i.copy(), ev_f=a.ev_f.copy(), **views)


def _vector(name: str, value, n: int = 3, unit: str = "") -> np.ndarray:
    arr = np.asarray(value, dtype=float).ravel() if value is not None else None
    if arr is None or arr.size != n or not np.all(np.isfinite(arr)):
        raise _p.ParameterError(name, value, f"{n} finite numbers", unit)
    return arr


def _inertia(name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape == (3,):
        t = np.diag(arr)
    elif arr.shape == (6,):
        ixx, iyy, izz, ixy, ixz, iyz = arr
        t = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    elif arr.shape == (3, 3):
        t = arr
    else:
        raise _p.ParameterError(name, value, "(Ixx, Iyy, Izz), (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) or a 3x3 tensor",
                                "kg m^2")
    if not np.all(np.isfinite(t)) or not np.allclose(t, t.T, rtol=0.0, atol=1e-12 * np.abs(t).max()):
        raise _p.ParameterError(name, value, "a finite symmetric tensor", "kg m^2")
    lam = np.linalg.eigvalsh(t)
    # principal moments of a real body: positive and obeying the triangle inequality
    if lam[0] <= 0.0 or lam[0] + lam[1] < lam[2] * (1.0 - 1e-9):
        raise _p.ParameterError(name, value, "positive definite with principal moments satisfying "
                                "I1 + I2 >= I3 (a physical mass distribution)", "kg m^2")
    return np.array([t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2]])


def _rotation(name: str, value) -> np.ndarray:
    if value is None:
        return np.eye(3)
    a = np.asarray(value, dtype=float)
    # orthonormal to round-off of typed-in matrices (1e-9), proper (det +1)
    if a.shape != (3, 3) or not np.allclose(a.T @ a, np.eye(3), atol=1e-9) or np.linalg.det(a) < 0.0:
        raise _p.ParameterError(name, value, "a 3x3 rotation matrix (orthonormal columns, det +1): "
                                "column k = element axis k in the reference frame")
    return a


def _axis_index(name: str, value) -> int:
    if isinstance(value, str) and value.lower() in AXIS_NAMES:
        return AXIS_NAMES[value.lower()]
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and 0 <= int(value) <= 2:
        return int(value)
    raise _p.ParameterError(name, value, "'x', 'y', 'z' or 0, 1, 2 (an element axis)")


def _clearance(name: str, value) -> float:
    x = _p._as_float(name, value, "m")
    if not (x >= 0.0):
        raise _p.ParameterError(name, value, ">= 0 (math.inf: no stop on that side)", "m")
    return x


def quaternion_from_euler(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll), angles [rad] (generated kernel)."""
    return _kernel("quaternion_from_euler")(float(yaw), float(pitch), float(roll))


@dataclass
class _Body:
    name: str
    mass: float
    inertia: np.ndarray
    r0: np.ndarray
    q0: np.ndarray
    v0: np.ndarray
    omega0: np.ndarray


@dataclass
class _Element:
    name: str
    etype: object
    ints: list
    floats: list
    body_i: str
    body_j: str
    relax: tuple = ()          # (float column, output index) pairs: L0 from the initial configuration
    source: tuple | None = None  # friction: (element, output)
    state0: tuple = ()         # initial values of the internal states (default 0)


@dataclass
class _Event:
    name: str
    kind: int
    body: str | None
    direction: int
    trigger: float
    element: str
    column: int
    value: float
    output: tuple | None = None  # output events: (element, output name)


class SystemBuilder:
    """Collect bodies, force elements, curves and events; :meth:`build` compiles them into a :class:`System`.

    Parameters
    ----------
    alignment : Alignment, optional
        Track the bodies are projected on (track-following ground points,
        s-events). Default: straight level track from the origin along +x.
    gravity : sequence of 3 float
        Gravity acceleration, global axes [m/s^2]; default (0, 0, -g0) with
        the standard gravity g0 = 9.80665 m/s^2.
    """

    def __init__(self, alignment: Alignment | None = None, gravity=(0.0, 0.0, -STANDARD_GRAVITY)):
        if alignment is None:
            alignment = Alignment([Tangent(_DEFAULT_TRACK_LENGTH)])
        if not isinstance(alignment, Alignment):
            raise _p.ParameterError("alignment", type(alignment).__name__, "a workbench.track.Alignment or None")
        self.alignment = alignment
        self.gravity = _vector("gravity", gravity, 3, "m/s^2")
        self._bodies: list[_Body] = []
        self._elements: list[_Element] = []
        self._curves: list[tuple] = []
        self._events: list[_Event] = []
        self._wr_tables: list = []   # ContactTable2D objects of the wheel-rail elements (identity-shared)
        self._obstacles = None       # the System's one ObstacleSet (add_obstacle_contact)
        self._ob_candidates: dict = {}  # obstacle element name -> ContactCandidate

    # ----------------------------------------------------------------------------------------- bodies, curves
    def add_body(self, name: str, mass: float, inertia, r0=(0.0, 0.0, 0.0), q0=(1.0, 0.0, 0.0, 0.0),
                 v0=(0.0, 0.0, 0.0), omega0=(0.0, 0.0, 0.0)) -> int:
        """Add a rigid body; returns its index.

        Parameters
        ----------
        name : str
            Unique body name (not ``"ground"``); channels are ``<name>_x_m`` etc.
        mass : float
            Mass [kg], > 0.
        inertia : sequence
            Inertia about the CoM in body axes [kg m^2]: principal
            (Ixx, Iyy, Izz), or (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) with the tensor
            entries Ixy = -int x y dm, or a symmetric 3x3 tensor.
        r0 : sequence of 3 float
            Initial CoM position, global [m].
        q0 : sequence of 4 float
            Initial orientation, unit quaternion (w, x, y, z) body -> global
            (see :func:`quaternion_from_euler`); |q0| must be 1 within 1e-6.
        v0 : sequence of 3 float
            Initial CoM velocity, global [m/s].
        omega0 : sequence of 3 float
            Initial angular velocity, BODY axes [rad/s].
        """
        if not isinstance(name, str) or not name or name == GROUND:
            raise _p.ParameterError("name", name, f"a non-empty string other than {GROUND!r}")
        if any(b.name == name for b in self._bodies):
            raise _p.ParameterError("name", name, "unique among the bodies")
        q = _vector(f"{name}.q0", q0, 4)
        if abs(np.linalg.norm(q) - 1.0) > 1e-6:
            raise _p.ParameterError(f"{name}.q0", tuple(q0), "a unit quaternion (|q| = 1 within 1e-6)")
        self._bodies.append(_Body(name, _p.positive(f"{name}.mass", mass, "kg"), _inertia(f"{name}.inertia", inertia),
                                  _vector(f"{name}.r0", r0, 3, "m"), q / np.linalg.norm(q),
                                  _vector(f"{name}.v0", v0, 3, "m/s"), _vector(f"{name}.omega0", omega0, 3, "rad/s")))
        return len(self._bodies) - 1

    def initial_pose(self, body) -> tuple[np.ndarray, np.ndarray]:
        """Initial position r0 [m] and unit quaternion q0 (w, x, y, z; body -> global) of a body added before.

        ``body``: its name or index (a ParameterError lists the known bodies otherwise). Copies: changing
        them changes nothing in the builder.
        """
        name = self._body_ref("body", body)
        if name == GROUND:
            raise _p.ParameterError("body", body, "a body added before (the ground has no initial pose)")
        rec = next(b for b in self._bodies if b.name == name)
        return np.array(rec.r0, dtype=float), np.array(rec.q0, dtype=float)

    @property
    def obstacles(self):
        """The System's one :class:`~workbench.contact.obstacles.ObstacleSet` (None until obstacle contact is added)."""
        return self._obstacles

    def add_curve(self, x, y, extrapolation: str = "linear") -> int:
        """Add a piecewise-linear characteristic y(x); returns its id for the element adders.

        Parameters
        ----------
        x : sequence of float
            Strictly increasing abscissae (deflection [m], velocity [m/s], angle [rad], ...).
        y : sequence of float
            Values (force [N] or moment [N m]) at the nodes.
        extrapolation : {"linear", "clamp"}
            Beyond the table: continue the end segments' slopes, or hold the end values.
        """
        xa, ya, mode = _curves.check_curve(f"curve[{len(self._curves)}]", x, y, extrapolation)
        self._curves.append((xa, ya, mode))
        return len(self._curves) - 1

    # -------------------------------------------------------------------------------------------- helpers
    def _body_ref(self, what: str, ref) -> str:
        if ref is None or ref == GROUND or (isinstance(ref, int) and not isinstance(ref, bool) and ref == -1):
            return GROUND
        if isinstance(ref, (int, np.integer)) and not isinstance(ref, bool) and 0 <= ref < len(self._bodies):
            return self._bodies[int(ref)].name
        if isinstance(ref, str) and any(b.name == ref for b in self._bodies):
            return ref
        known = ", ".join(b.name for b in self._bodies) or "(none yet)"
        raise _p.ParameterError(what, ref, f"a body added before ('ground' or one of: {known})")

    def _curve_ref(self, what: str, ref) -> int:
        if ref is None:
            return -1
        if isinstance(ref, (int, np.integer)) and not isinstance(ref, bool) and 0 <= ref < len(self._curves):
            return int(ref)
        raise _p.ParameterError(what, ref, f"None or a curve id from add_curve (0 .. {len(self._curves) - 1})")

    def _damper_curve(self, what: str, ref) -> int:
        c = self._curve_ref(what, ref)
        if c >= 0 and not _curves.is_non_decreasing_through_origin(*self._curves[c]):
            raise _p.ParameterError(what, ref, "a passive damper law: non-decreasing and through (0, 0)")
        return c

    def _check_name(self, name):
        if not isinstance(name, str) or not name:
            raise _p.ParameterError("name", name, "a non-empty string")
        if any(e.name == name for e in self._elements):
            raise _p.ParameterError("name", name, "unique among the elements")

    def _common(self, name, etype, body_i, point_i, body_j, point_j, frame, axes, ground):
        """Common int and float columns of a new element row."""
        self._check_name(name)
        bi = self._body_ref(f"{name}.body_i", body_i)
        bj = self._body_ref(f"{name}.body_j", body_j)
        if bi == bj:
            raise _p.ParameterError(f"{name}.body_j", body_j, f"a body other than body_i = {bi!r}")
        frame_code = L.FRAME_CODES.get(_p.choice(f"{name}.frame", frame, ("i", "j", "global")))
        ground_code = L.GROUND_FIXED
        if _p.choice(f"{name}.ground", ground, ("fixed", "track")) == "track":
            if bi != GROUND or bj == GROUND:
                raise _p.ParameterError(f"{name}.ground", ground,
                                        "'track' only with body_i = 'ground' and body_j a body")
            ground_code = L.GROUND_TRACK
            frame_code = L.FRAME_TRACK
        ints = [0] * etype.n_int
        floats = [0.0] * etype.n_float
        ints[L.FRAME] = frame_code
        ints[L.GROUND] = ground_code
        ints[L.STATE] = -1
        floats[L.ACTIVE] = 1.0
        floats[L.POINT_I:L.POINT_I + 3] = _vector(f"{name}.point_i", point_i, 3, "m")
        floats[L.POINT_J:L.POINT_J + 3] = _vector(f"{name}.point_j", point_j, 3, "m")
        floats[L.AXES:L.AXES + 9] = _rotation(f"{name}.axes", axes).ravel()
        return bi, bj, ints, floats

    def _add_row(self, name, etype, bi, bj, ints, floats, relax=(), source=None, state0=()) -> str:
        """Append a packed element row (for element types added on top of the engine).

        ``state0``: initial values of the element's internal states (default all 0).
        """
        state0 = tuple(float(v) for v in state0)
        if state0 and len(state0) != etype.n_states:
            raise _p.ParameterError(f"{name}.state0", state0, f"{etype.n_states} initial internal state values")
        self._elements.append(_Element(name, etype, ints, floats, bi, bj, tuple(relax), source, state0))
        return name

    # inter-vehicle elements (car 1 = body_1 ahead, car 2 = body_2 behind); documented in their modules
    add_screw_coupler = _screw_coupler.add_to_builder
    add_buffer_pair = _buffer_pair.add_to_builder
    add_overturning_coupler = _overturning_coupler.add_to_builder
    add_centre_coupler = _centre_coupler.add_to_builder
    add_drawbar = _drawbar.add_to_builder

    @staticmethod
    def _three(name, value, unit, check=_p.non_negative):
        vals = np.broadcast_to(np.asarray(value, dtype=float), (3,)) if np.ndim(value) == 0 else value
        if len(vals) != 3:
            raise _p.ParameterError(name, value, "a number or 3 numbers (element axes x, y, z)", unit)
        return [check(f"{name}[{k}]", float(v), unit) for k, v in enumerate(vals)]

    # ------------------------------------------------------------------------------------------- elements
    def add_spring_damper(self, name, body_i, point_i, body_j, point_j, *, stiffness=0.0, damping=0.0,
                          stiffness_curves=(None, None, None), damping_curves=(None, None, None),
                          free_offset=None, frame="i", axes=None, ground="fixed") -> str:
        """Spring and damper along up to three element axes (see :mod:`.elements.spring_damper`).

        Parameters
        ----------
        name : str
            Unique element name; channels ``<name>_force_x_N`` ... ``<name>_deflection_z_m``.
        body_i, body_j : str
            Body names (``"ground"`` for the fixed ground).
        point_i, point_j : sequence of 3 float
            Attachment points in the bodies' frames [m].
        stiffness : float or 3 floats
            Linear stiffness per element axis [N/m], >= 0 (0: none).
        damping : float or 3 floats
            Linear damping per element axis [N s/m], >= 0.
        stiffness_curves, damping_curves : 3 curve ids or None
            Tabulated force vs deflection [N vs m] and force vs deflection
            rate [N vs m/s] per axis, added to the linear parts. Damper curves
            must be passive (non-decreasing through the origin).
        free_offset : 3 floats or None
            Deflection origin L0 per axis [m]; None: the initial configuration.
        frame : {"i", "j", "global"}
            Reference frame of the element axes.
        axes : 3x3 rotation or None
            Element axes (columns) in the reference frame; None: identity.
        ground : {"fixed", "track"}
            With body_i = "ground": a fixed point, or one that follows the
            track at body j's projected s (point_i in the track frame; the
            element axes then refer to the track frame).
        """
        bi, bj, ints, floats = self._common(name, SPRING_DAMPER, body_i, point_i, body_j, point_j, frame, axes,
                                            ground)
        floats[L.SD_K:L.SD_K + 3] = self._three(f"{name}.stiffness", stiffness, "N/m")
        floats[L.SD_C:L.SD_C + 3] = self._three(f"{name}.damping", damping, "N s/m")
        for k in range(3):
            ints[L.SD_KCURVE + k] = self._curve_ref(f"{name}.stiffness_curves[{k}]", tuple(stiffness_curves)[k])
            ints[L.SD_CCURVE + k] = self._damper_curve(f"{name}.damping_curves[{k}]", tuple(damping_curves)[k])
        relax = ()
        if free_offset is None:
            relax = tuple((L.L0 + k, 3 + k) for k in range(3))
        else:
            floats[L.L0:L.L0 + 3] = _vector(f"{name}.free_offset", free_offset, 3, "m")
        return self._add_row(name, SPRING_DAMPER, bi, bj, ints, floats, relax)

    def add_two_stage_spring(self, name, body_i, point_i, body_j, point_j, *, k1, k2, switch_deflection,
                             axis="z", damping=0.0, free_offset=None, frame="i", axes=None,
                             ground="fixed") -> str:
        """Two-stage spring group along one axis (e.g. the K6 bogie's coil groups); a spring_damper row.

        The characteristic is :func:`.curves.two_stage_characteristic` (k1,
        then k2 beyond the compression ``switch_deflection`` [m]); the other
        two axes carry nothing. ``damping`` [N s/m] acts along the same axis.
        """
        a = _axis_index(f"{name}.axis", axis)
        c = self.add_curve(*_curves.two_stage_characteristic(k1, k2, switch_deflection))
        curves = [None, None, None]
        curves[a] = c
        damp = [0.0, 0.0, 0.0]
        damp[a] = _p.non_negative(f"{name}.damping", damping, "N s/m")
        return self.add_spring_damper(name, body_i, point_i, body_j, point_j, stiffness_curves=tuple(curves),
                                      damping=damp, free_offset=free_offset, frame=frame, axes=axes,
                                      ground=ground)

    def add_bumpstop(self, name, body_i, point_i, body_j, point_j, *, clearance, stiffness=0.0, curve=None,
                     damping=0.0, axis="z", free_offset=None, frame="i", axes=None, ground="fixed") -> str:
        """Stop beyond a clearance along one element axis (see :mod:`.elements.bumpstop`).

        Parameters
        ----------
        clearance : float or (float, float)
            Free play [m] before the stop engages: one value for both sides,
            or (negative side, positive side); ``math.inf`` for no stop.
        stiffness : float
            Linear stop stiffness [N/m], >= 0.
        curve : curve id or None
            Stop force [N] vs penetration beyond the clearance [m] (added).
        damping : float
            Damping while in contact [N s/m], >= 0 (clipped: never pulls).
        axis : {"x", "y", "z"}
            Element axis of the stop.
        free_offset : 3 floats or None
            Deflection origin [m]; None: the initial configuration.
        Other parameters as :meth:`add_spring_damper`.
        """
        bi, bj, ints, floats = self._common(name, BUMPSTOP, body_i, point_i, body_j, point_j, frame, axes, ground)
        a = _axis_index(f"{name}.axis", axis)
        gaps = (clearance, clearance) if np.ndim(clearance) == 0 else tuple(clearance)
        if len(gaps) != 2:
            raise _p.ParameterError(f"{name}.clearance", clearance, "one value or (negative side, positive side)", "m")
        ints[L.BS_AXIS] = a
        ints[L.BS_KCURVE] = self._curve_ref(f"{name}.curve", curve)
        floats[L.BS_GAP_NEG] = _clearance(f"{name}.clearance[0]", gaps[0])
        floats[L.BS_GAP_POS] = _clearance(f"{name}.clearance[1]", gaps[1])
        floats[L.BS_K] = _p.non_negative(f"{name}.stiffness", stiffness, "N/m")
        floats[L.BS_C] = _p.non_negative(f"{name}.damping", damping, "N s/m")
        if floats[L.BS_K] == 0.0 and ints[L.BS_KCURVE] < 0:
            raise _p.ParameterError(f"{name}.stiffness", stiffness, "> 0 or a curve (a stop needs a stiffness)", "N/m")
        relax = ()
        if free_offset is None:
            relax = ((L.L0 + a, 1),)
        else:
            floats[L.L0:L.L0 + 3] = _vector(f"{name}.free_offset", free_offset, 3, "m")
        return self._add_row(name, BUMPSTOP, bi, bj, ints, floats, relax)

    def add_series_spring_damper(self, name, body_i, point_i, body_j, point_j, *, stiffness, damping=None,
                                 stiffness_curve=None, damping_curve=None, along="line", stroke=(math.inf, math.inf),
                                 stop_stiffness=0.0, stop_curve=None, free_length=None, frame="i", axes=None,
                                 ground="fixed") -> str:
        """Spring in series with a damper, optional end stops (see :mod:`.elements.series_spring_damper`).

        Parameters
        ----------
        stiffness : float
            Series stiffness [N/m], > 0 unless ``stiffness_curve`` is given.
        damping : float or None
            Linear damping [N s/m], > 0; or None with a ``damping_curve``.
        stiffness_curve : curve id or None
            Series spring force [N] vs spring extension [m] (added to the linear part).
        damping_curve : curve id or None
            Damper force [N] vs damper velocity [m/s], strictly increasing
            through (0, 0) with linear extrapolation (it is inverted).
        along : {"line", "x", "y", "z"}
            Along the line between the points (large-motion exact) or one element axis.
        stroke : (float, float)
            Free stroke [m] in compression and extension before the end stops;
            ``math.inf``: no stop.
        stop_stiffness : float
            End-stop stiffness [N/m]; ``stop_curve``: stop force vs penetration.
        free_length : float or None
            Length (line) or axis offset at which the element is relaxed [m];
            None: the initial configuration.
        """
        bi, bj, ints, floats = self._common(name, SERIES_SPRING_DAMPER, body_i, point_i, body_j, point_j, frame,
                                            axes, ground)
        line = along == "line"
        a = 0 if line else _axis_index(f"{name}.along", along)
        ints[L.SS_LINE] = 1 if line else 0
        ints[L.SS_AXIS] = a
        ints[L.SS_KCURVE] = self._curve_ref(f"{name}.stiffness_curve", stiffness_curve)
        floats[L.SS_K] = _p.non_negative(f"{name}.stiffness", stiffness, "N/m")
        if floats[L.SS_K] == 0.0 and ints[L.SS_KCURVE] < 0:
            raise _p.ParameterError(f"{name}.stiffness", stiffness, "> 0 or a stiffness_curve", "N/m")
        c = self._curve_ref(f"{name}.damping_curve", damping_curve)
        if c >= 0:
            xa, ya, mode = self._curves[c]
            if mode != _curves.EXTRAPOLATION["linear"] or not _curves.is_non_decreasing_through_origin(xa, ya, mode):
                raise _p.ParameterError(f"{name}.damping_curve", damping_curve, "strictly increasing through (0, 0) "
                                        "with linear extrapolation (the series damper law is inverted)")
            ix, iy = _curves.invert(xa, ya, f"{name}.damping_curve")
            ints[L.SS_CINV] = self.add_curve(ix, iy)
            floats[L.SS_C] = 0.0 if damping is None else _p.non_negative(f"{name}.damping", damping, "N s/m")
        else:
            ints[L.SS_CINV] = -1
            floats[L.SS_C] = _p.positive(f"{name}.damping", damping, "N s/m")
        strokes = tuple(stroke)
        if len(strokes) != 2:
            raise _p.ParameterError(f"{name}.stroke", stroke, "(compression, extension)", "m")
        floats[L.SS_STROKE_NEG] = _clearance(f"{name}.stroke[0]", strokes[0])
        floats[L.SS_STROKE_POS] = _clearance(f"{name}.stroke[1]", strokes[1])
        floats[L.SS_KSTOP] = _p.non_negative(f"{name}.stop_stiffness", stop_stiffness, "N/m")
        ints[L.SS_STOPCURVE] = self._curve_ref(f"{name}.stop_curve", stop_curve)
        column = L.L0 if line else L.L0 + a
        relax = ()
        if free_length is None:
            relax = ((column, 2),)
        else:
            floats[column] = _p.finite(f"{name}.free_length", free_length, "m")
        return self._add_row(name, SERIES_SPRING_DAMPER, bi, bj, ints, floats, relax)

    def add_yaw_damper(self, name, body_i, point_i, body_j, point_j, *, series_stiffness, damping=None,
                       damping_curve=None, stroke, stop_stiffness, stop_curve=None, free_length=None,
                       ground="fixed") -> str:
        """Yaw damper: series stiffness + (nonlinear) damper along the line + end stops.

        A :meth:`add_series_spring_damper` along the line between the points;
        ``stroke`` = (compression, extension) [m] before the end stops of
        stiffness ``stop_stiffness`` [N/m] (and/or ``stop_curve``).
        """
        return self.add_series_spring_damper(name, body_i, point_i, body_j, point_j, stiffness=series_stiffness,
                                             damping=damping, damping_curve=damping_curve, along="line",
                                             stroke=stroke, stop_stiffness=stop_stiffness, stop_curve=stop_curve,
                                             free_length=free_length, ground=ground)

    def add_anti_roll_bar(self, name, body_i, body_j, *, stiffness=0.0, curve=None, damping=0.0,
                          axis=(1.0, 0.0, 0.0), twist0=None) -> str:
        """Torsion spring on the relative twist about an axis fixed in body i (see :mod:`.elements.anti_roll_bar`).

        Parameters
        ----------
        stiffness : float
            Torsional stiffness [N m/rad], >= 0.
        curve : curve id or None
            Moment [N m] vs twist [rad] (added).
        damping : float
            Torsional damping [N m s/rad], >= 0.
        axis : 3 floats
            Bar axis in body-i axes (normalised here); default the body's x (roll) axis.
        twist0 : float or None
            Twist at which the bar is relaxed [rad]; None: the initial configuration.
        """
        a = _vector(f"{name}.axis", axis, 3)
        norm = float(np.linalg.norm(a))
        if norm == 0.0:
            raise _p.ParameterError(f"{name}.axis", axis, "a nonzero vector")
        a = a / norm
        # element axes: column 0 = the bar axis, completed to a right-handed frame
        helper = np.array([0.0, 0.0, 1.0]) if abs(a[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
        e1 = np.cross(helper, a)
        e1 /= np.linalg.norm(e1)
        axes = np.column_stack([a, e1, np.cross(a, e1)])
        bi, bj, ints, floats = self._common(name, ANTI_ROLL_BAR, body_i, (0, 0, 0), body_j, (0, 0, 0), "i", axes,
                                            "fixed")
        floats[L.AR_K] = _p.non_negative(f"{name}.stiffness", stiffness, "N m/rad")
        floats[L.AR_C] = _p.non_negative(f"{name}.damping", damping, "N m s/rad")
        ints[L.AR_KCURVE] = self._curve_ref(f"{name}.curve", curve)
        relax = ()
        if twist0 is None:
            relax = ((L.L0, 1),)
        else:
            floats[L.L0] = _p.finite(f"{name}.twist0", twist0, "rad")
        return self._add_row(name, ANTI_ROLL_BAR, bi, bj, ints, floats, relax)

    def add_traction_rod(self, name, body_i, point_i, body_j, point_j, *, stiffness=0.0, damping=0.0,
                         stiffness_curve=None, damping_curve=None, free_length=None, ground="fixed") -> str:
        """Axial spring-damper on the line between two points (see :mod:`.elements.traction_rod`).

        Parameters
        ----------
        stiffness : float
            Axial stiffness [N/m], >= 0.
        damping : float
            Axial damping [N s/m], >= 0.
        stiffness_curve, damping_curve : curve id or None
            Force vs extension [N vs m] and force vs extension rate [N vs m/s] (added).
        free_length : float or None
            Unstretched length [m], >= 0; None: the initial distance.
        """
        bi, bj, ints, floats = self._common(name, TRACTION_ROD, body_i, point_i, body_j, point_j, "i", None, ground)
        floats[L.TR_K] = _p.non_negative(f"{name}.stiffness", stiffness, "N/m")
        floats[L.TR_C] = _p.non_negative(f"{name}.damping", damping, "N s/m")
        ints[L.TR_KCURVE] = self._curve_ref(f"{name}.stiffness_curve", stiffness_curve)
        ints[L.TR_CCURVE] = self._damper_curve(f"{name}.damping_curve", damping_curve)
        relax = ()
        if free_length is None:
            relax = ((L.L0, 1),)
        else:
            floats[L.L0] = _p.non_negative(f"{name}.free_length", free_length, "m")
        return self._add_row(name, TRACTION_ROD, bi, bj, ints, floats, relax)

    def add_friction(self, name, body_i, body_j, point_j, *, mu, slip_velocity, normal_force=0.0,
                     normal_from=None, normal_gain=1.0, frame="i", axes=None) -> str:
        """Regularized Coulomb friction at a point of body j sliding on body i (see :mod:`.elements.friction`).

        Parameters
        ----------
        body_i : str
            Body (or ground) carrying the sliding plane.
        body_j, point_j : str, 3 floats
            Body and contact point in its frame [m].
        mu : float
            Friction coefficient mu0 [-], >= 0.
        slip_velocity : float
            Critical velocity v_f of the regularization [m/s], > 0.
        normal_force : float
            Constant part N0 of the normal force [N].
        normal_from : (element name, output name) or None
            Output of another (non-friction) element added to the normal force
            as ``normal_gain * output``; N is clipped at >= 0.
        normal_gain : float
            Factor on that output [-] (e.g. -1 for a spring's ``force_z_N``,
            negative in compression).
        frame, axes :
            The plane normal is element axis z (column 2 of ``axes``) in the
            reference frame ``"i"`` (body i), ``"j"`` or ``"global"``.
        """
        bi, bj, ints, floats = self._common(name, FRICTION, body_i, (0, 0, 0), body_j, point_j, frame, axes, "fixed")
        floats[L.FR_MU] = _p.non_negative(f"{name}.mu", mu)
        floats[L.FR_VF] = _p.positive(f"{name}.slip_velocity", slip_velocity, "m/s")
        floats[L.FR_N0] = _p.finite(f"{name}.normal_force", normal_force, "N")
        floats[L.FR_GAIN] = _p.finite(f"{name}.normal_gain", normal_gain)
        ints[L.FR_SOURCE] = -1
        source = None
        if normal_from is not None:
            if not (isinstance(normal_from, tuple) and len(normal_from) == 2):
                raise _p.ParameterError(f"{name}.normal_from", normal_from, "(element name, output name)")
            source = normal_from
        return self._add_row(name, FRICTION, bi, bj, ints, floats, source=source)

    def add_wheel_rail(self, name, wheelset_body, track_body_or_ground, contact_table, wheel_radius, material,
                       friction_left, friction_right, creep_model="polach", *, normal_damping, min_speed,
                       min_relative_curvature=1.0, polach_params=None, fastsim_params=None) -> str:
        """Wheel-rail contact of one wheelset on its two rails (see :mod:`.elements.wheel_rail`).

        Parameters
        ----------
        name : str
            Unique element name; channels ``<name>_left_Y_N``, ``<name>_lateral_m``, ...
        wheelset_body : str
            The wheelset (its body y axis is the axle).
        track_body_or_ground : str
            ``"ground"``: rigid rails along the alignment (track frame at the
            wheelset's projected s, cant included); a body: a track piece whose
            frame carries the rails (placed at the centreline, track-frame axes).
        contact_table : workbench.contact.geometry.ContactTable2D
            Contact geometry over (shift, roll) for this wheel/rail pair; the
            same table object may serve several wheelsets (all tables of one
            System must share the grid shape).
        wheel_radius : float
            Nominal rolling radius r0 [m] the table was built for (axle centre height at z = 0).
        material : workbench.contact.hertz.ContactMaterial
            E*, G, nu of the contact.
        friction_left, friction_right : float
            Friction coefficients [-], >= 0 (event parameters ``mu_left``, ``mu_right``).
        creep_model : str
            One of ``workbench.contact.creep.MODELS`` (default ``"polach"``).
        normal_damping : float
            Hertz damping c_n [N s/m^1.5], >= 0 (event parameter ``normal_damping``).
        min_speed : float
            Floor of the rolling speed in the creepages [m/s], > 0.
        min_relative_curvature : float
            Lower bound of B [1/m] at (nearly) conformal points, > 0 (as ``contact.steady``).
        polach_params, fastsim_params : PolachParameters, FastsimParameters, optional
            Creep-model parameters (defaults: the creep module's).
        """
        from ..contact import creep as _creep
        from ..contact.geometry import CP_GAP, CP_VALID, CP_Y, ContactTable2D
        from ..contact.hertz import ContactMaterial

        if not isinstance(contact_table, ContactTable2D):
            raise _p.ParameterError(f"{name}.contact_table", type(contact_table).__name__,
                                    "a ContactTable2D (workbench.contact.geometry.build_contact_table_2d)")
        if not isinstance(material, ContactMaterial):
            raise _p.ParameterError(f"{name}.material", type(material).__name__, "a ContactMaterial")
        _p.choice(f"{name}.creep_model", creep_model, _creep.MODELS)
        polach_params = _creep.PolachParameters() if polach_params is None else polach_params
        fastsim_params = _creep.FastsimParameters() if fastsim_params is None else fastsim_params
        track = self._body_ref(f"{name}.track_body_or_ground", track_body_or_ground)
        bi, bj, ints, floats = self._common(name, WHEEL_RAIL, track, (0, 0, 0), wheelset_body, (0, 0, 0), "i", None,
                                            "fixed")
        if bj == GROUND:
            raise _p.ParameterError(f"{name}.wheelset_body", wheelset_body, "a body (not the ground)")
        shape = contact_table.contact.shape
        if self._wr_tables and self._wr_tables[0].contact.shape != shape:
            raise _p.ParameterError(f"{name}.contact_table", shape, "the grid shape of the System's first table "
                                    f"{self._wr_tables[0].contact.shape}")
        tab = next((k for k, t in enumerate(self._wr_tables) if t is contact_table), None)
        if tab is None:
            self._wr_tables.append(contact_table)
            tab = len(self._wr_tables) - 1
        ints[L.WR_MODEL] = _creep.MODEL_CODES[creep_model]
        ints[L.WR_TABLE] = tab
        ints[L.WR_NX] = fastsim_params.nx
        ints[L.WR_NY] = fastsim_params.ny
        ints[L.WR_RAIL_BODY] = 0 if bi == GROUND else 1
        floats[L.WR_R0] = _p.positive(f"{name}.wheel_radius", wheel_radius, "m")
        floats[L.WR_MU] = _p.non_negative(f"{name}.friction_left", friction_left)
        floats[L.WR_MU + 1] = _p.non_negative(f"{name}.friction_right", friction_right)
        floats[L.WR_ESTAR] = material.E_star
        floats[L.WR_G] = material.G
        floats[L.WR_NU] = material.nu
        floats[L.WR_CN] = _p.non_negative(f"{name}.normal_damping", normal_damping, "N s/m^1.5")
        floats[L.WR_BMIN] = _p.positive(f"{name}.min_relative_curvature", min_relative_curvature, "1/m")
        floats[L.WR_VMIN] = _p.positive(f"{name}.min_speed", min_speed, "m/s")
        floats[L.WR_KA] = polach_params.k_A
        floats[L.WR_KS] = polach_params.k_S
        sh, rl = contact_table.shift, contact_table.roll
        floats[L.WR_Y0], floats[L.WR_DY] = float(sh[0]), float(sh[1] - sh[0])
        floats[L.WR_PHI0], floats[L.WR_DPHI] = float(rl[0]), float(rl[1] - rl[0])
        # nominal tread point: the left wheel's smallest-gap point of the centred, unrolled wheelset
        c = contact_table.lookup(0.0, 0.0)["contact"][0]
        valid = [k for k in range(c.shape[0]) if c[k, CP_VALID] > 0.0]
        if not valid:
            raise _p.ParameterError(f"{name}.contact_table", "no contact at shift 0, roll 0",
                                    "a table with the centred wheelset on its rails")
        floats[L.WR_BT] = abs(float(c[min(valid, key=lambda k: c[k, CP_GAP]), CP_Y]))
        return self._add_row(name, WHEEL_RAIL, bi, bj, ints, floats)

    def add_obstacle_contact(self, name, obstacles, candidates, *, bodies=None) -> tuple:
        """Candidate contact shapes on bodies against track-mounted obstacles (see :mod:`.elements.obstacle`).

        One element per candidate, named ``<name>_<candidate name>`` (``<name>_<k>`` for an unnamed
        one), body i the ground; channels ``<element>_force_s_N`` ... (the type's ``OUTPUTS``).

        Parameters
        ----------
        name : str
            Prefix of the element names.
        obstacles : workbench.contact.obstacles.ObstacleSet
            Sleepers, fasteners, rails, walls, ballast (:func:`workbench.contact.obstacles.track_obstacles`).
            One obstacle set per System: every call must pass the same object.
        candidates : sequence of (body, ContactCandidate), or a CandidateSet
            Each candidate with the body that carries it (a body name); for a
            :class:`~workbench.contact.obstacles.CandidateSet` the bodies are
            ``bodies`` (one name, or one per candidate) or, without it, each
            candidate's ``body`` index taken as a builder body index. Points
            and axes are in the body frame [m].
        bodies : str or sequence of str, optional
            Bodies of a CandidateSet's candidates.

        Returns
        -------
        tuple of str
            The element names, in candidate order.
        """
        from ..contact import obstacles as _ob

        if not isinstance(name, str) or not name:
            raise _p.ParameterError("name", name, "a non-empty string")
        if not isinstance(obstacles, _ob.ObstacleSet):
            raise _p.ParameterError(f"{name}.obstacles", type(obstacles).__name__,
                                    "a workbench.contact.obstacles.ObstacleSet (track_obstacles)")
        if self._obstacles is not None and obstacles is not self._obstacles:
            raise _p.ParameterError(f"{name}.obstacles", obstacles.description or "another ObstacleSet",
                                    "the ObstacleSet already used by this System (one obstacle set per System; "
                                    "merge features with ObstacleSet.with_features)")
        if isinstance(candidates, _ob.CandidateSet):
            cands = candidates.candidates
            if bodies is None:
                refs = [c.body for c in cands]
            elif isinstance(bodies, str):
                refs = [bodies] * len(cands)
            else:
                refs = list(bodies)
                if len(refs) != len(cands):
                    raise _p.ParameterError(f"{name}.bodies", bodies, f"one body per candidate ({len(cands)})")
            pairs = list(zip(refs, cands))
        elif bodies is not None:
            raise _p.ParameterError(f"{name}.bodies", bodies, "None unless candidates is a CandidateSet")
        else:
            try:
                pairs = [tuple(p) for p in candidates]
            except TypeError:
                raise _p.ParameterError(f"{name}.candidates", type(candidates).__name__,
                                        "a sequence of (body name, ContactCandidate) or a CandidateSet") from None
        if not pairs:
            raise _p.ParameterError(f"{name}.candidates", candidates, "at least one candidate")
        rows = []
        for k, pair in enumerate(pairs):
            if len(pair) != 2 or not isinstance(pair[1], _ob.ContactCandidate):
                raise _p.ParameterError(f"{name}.candidates[{k}]", pair, "a (body name, ContactCandidate) pair")
            ref, cand = pair
            el = f"{name}_{cand.name or k}"
            bj = self._body_ref(f"{el}.body", ref)
            if bj == GROUND:
                raise _p.ParameterError(f"{el}.body", ref, "a body (not the ground)")
            rows.append((el, bj, cand))
        names = [r[0] for r in rows]
        if len(set(names)) != len(names):
            raise _p.ParameterError(f"{name}.candidates", names, "candidates with unique names")
        # height broad phase: highest feature top (ballast surface included) plus the element's margin
        feats, bal = obstacles.tables[0], obstacles.tables[6]
        tops = list(feats[:, _ob.F_Z1]) + ([bal[_ob.B_ZS]] if bal[_ob.B_ON] != 0.0 else [])
        from .elements import obstacle as _obstacle_element
        z_clear = (max(tops) + _obstacle_element.CLEAR_MARGIN) if tops else -math.inf
        out = []
        for el, bj, cand in rows:
            bi, bj, ints, floats = self._common(el, OBSTACLE, GROUND, (0.0, 0.0, 0.0), bj, cand.point, "i", None,
                                                "fixed")
            floats[L.OB_ZCLEAR] = float(z_clear)
            self._ob_candidates[el] = cand
            out.append(self._add_row(el, OBSTACLE, bi, bj, ints, floats))
        self._obstacles = obstacles
        return tuple(out)

    # ---------------------------------------------------------------------------------------------- events
    def add_event(self, name, *, element=None, action="deactivate", parameter=None, value=None, time=None,
                  body=None, x=None, s=None, output=None, threshold=None, direction=1) -> str:
        """Switch an element state when a time, a body position or an output value is reached, inside the run.

        Parameters
        ----------
        name : str
            Unique event name (the run's summary gives its firing time).
        element : str
            Element the event acts on (None only with ``action="record"``).
        action : {"deactivate", "activate", "set", "record"}
            Switch the element off/on, set ``parameter`` to ``value``, or
            change nothing and only record the firing time.
        parameter, value : str, float
            For ``"set"``: a parameter name of the element type (its
            ``PARAMETERS``, e.g. ``"k_z"``, ``"mu"``) and the new value (SI).
        time : float
            Fire at this time [s] (>= 0); or
        body, x : str, float
            fire when the body's CoM x [m] passes x; or
        body, s : str, float
            fire when the body's projected track arc length [m] passes s; or
        output, threshold : (str, str), float
            fire when the output ``(element, output name)`` (e.g.
            ``("coupler_1", "force_N")``) passes ``threshold`` (its unit).
            The output is checked at the end of every accepted step; the
            crossing time is located by linear interpolation of the output
            over the step (error O(h^2) in time) and the step is redone to
            end there, where the event fires.
        direction : {1, -1, 0}
            For x/s/output: fire on increasing (1), decreasing (-1) or either passage.
        """
        if not isinstance(name, str) or not name or any(e.name == name for e in self._events):
            raise _p.ParameterError("name", name, "a non-empty string unique among the events")
        _p.choice(f"{name}.action", action, ("deactivate", "activate", "set", "record"))
        el = next((e for e in self._elements if e.name == element), None)
        if el is None and not (action == "record" and element is None):
            raise _p.ParameterError(f"{name}.element", element, "an element added before: "
                                    + ", ".join(e.name for e in self._elements))
        if action == "record":
            column, new = -1, 0.0
        elif action == "set":
            params = el.etype.parameters
            _p.choice(f"{name}.parameter", parameter, tuple(params))
            column, new = params[parameter], _p.finite(f"{name}.value", value)
        else:
            column, new = L.ACTIVE, 1.0 if action == "activate" else 0.0
        given = [k for k, v in (("time", time), ("x", x), ("s", s), ("output", output)) if v is not None]
        if len(given) != 1:
            raise _p.ParameterError(f"{name}.trigger", given, "exactly one of time, x, s, output")
        out_ref = None
        if threshold is not None and output is None:
            raise _p.ParameterError(f"{name}.threshold", threshold, "only with output=(element, output name)")
        if output is not None:
            src = None
            if isinstance(output, (tuple, list)) and len(output) == 2:
                src = next((e for e in self._elements if e.name == output[0]), None)
            if src is None or output[1] not in src.etype.outputs:
                allowed = ", ".join(f"({e.name!r}, {o!r})" for e in self._elements for o in e.etype.outputs)
                raise _p.ParameterError(f"{name}.output", output, f"(element, output) of an element added before: "
                                        f"{allowed}")
            out_ref = (src.name, output[1])
            kind, bname = L.EVENT_OUTPUT, None
            trig = _p.finite(f"{name}.threshold", threshold)
        elif time is not None:
            kind, trig, bname = L.EVENT_TIME, _p.non_negative(f"{name}.time", time, "s"), None
        else:
            bname = self._body_ref(f"{name}.body", body)
            if bname == GROUND:
                raise _p.ParameterError(f"{name}.body", body, "a body (not the ground)")
            kind = L.EVENT_X if x is not None else L.EVENT_S
            trig = _p.finite(f"{name}.{given[0]}", x if x is not None else s, "m")
        _p.choice(f"{name}.direction", direction, (1, -1, 0))
        self._events.append(_Event(name, kind, bname, int(direction), trig, element, column, new, out_ref))
        return name

    # ----------------------------------------------------------------------------------------------- build
    def build(self) -> System:
        """Compile everything into a frozen :class:`System` (numpy arrays + name tables)."""
        if not self._bodies:
            raise _p.ParameterError("bodies", [], "at least one body")
        nb = len(self._bodies)
        slot = {b.name: i for i, b in enumerate(self._bodies)}
        slot[GROUND] = nb

        # outputs and internal states, in creation order
        out_names, infos, rows_by_type = [], {}, {t.key: [] for t in ELEMENT_TYPES}
        state_names = [f"{b.name}_{q}" for b in self._bodies for q in
                       ("x", "y", "z", "q0", "q1", "q2", "q3", "vx", "vy", "vz", "omega_x", "omega_y", "omega_z")]
        n_state_int = 0
        for el in self._elements:
            rows = rows_by_type[el.etype.key]
            ints = list(el.ints)
            ints[L.BODY_I] = slot[el.body_i]
            ints[L.BODY_J] = slot[el.body_j]
            ints[L.OUT] = len(out_names)
            if el.etype.n_states:
                ints[L.STATE] = L.BODY_STATES * nb + n_state_int
                state_names += [f"{el.name}_state{k}" for k in range(el.etype.n_states)]
                n_state_int += el.etype.n_states
            infos[el.name] = ElementInfo(el.name, el.etype.name, len(rows), ints[L.OUT], el.etype.outputs,
                                         ints[L.STATE], (el.body_i, el.body_j))
            out_names += [f"{el.name}_{o}" for o in el.etype.outputs]
            rows.append((ints, list(el.floats), el))
        # friction normal-force sources -> flat eout indices
        for ints, _floats, el in rows_by_type[FRICTION.key]:
            if el.source is None:
                continue
            src, output = el.source
            info = infos.get(src)
            if info is None or info.type == FRICTION.name or output not in info.outputs:
                allowed = ", ".join(f"{n}.{o}" for n, i in infos.items() if i.type != FRICTION.name for o in i.outputs)
                raise _p.ParameterError(f"{el.name}.normal_from", el.source,
                                        f"(element, output) of a non-friction element: {allowed}")
            ints[L.FR_SOURCE] = info.out + info.outputs.index(output)

        # flat float buffer, one block per type
        blocks, chunks, offset = {}, [], 0
        for t in ELEMENT_TYPES:
            rows = rows_by_type[t.key]
            block = np.array([r[1] for r in rows], dtype=float).reshape(len(rows), t.n_float)
            blocks[t.key] = (offset, len(rows), t.n_float)
            chunks.append(block.ravel())
            offset += block.size
        fbuf = np.concatenate(chunks) if offset else np.zeros(0)
        tables = {}
        for t in ELEMENT_TYPES:
            start, n, cols = blocks[t.key]
            tables[f"{t.key}_f"] = fbuf[start:start + n * cols].reshape(n, cols)
            tables[f"{t.key}_i"] = np.array([r[0] for r in rows_by_type[t.key]], dtype=np.int64).reshape(n, t.n_int)

        # curves
        if self._curves:
            nodes = np.concatenate([np.column_stack([x, y, _curves.curve_integral_nodes(x, y)])
                                    for x, y, _m in self._curves])
            firsts = np.cumsum([0] + [len(x) for x, _y, _m in self._curves[:-1]])
            index = np.array([[f, len(x), m] for f, (x, _y, m) in zip(firsts, self._curves)], dtype=np.int64)
        else:
            nodes = np.zeros((2, 3))
            nodes[1, 0] = 1.0
            index = np.zeros((0, 3), dtype=np.int64)
        # G(0) of every curve (V(u) = G(u) - G(0)), extrapolation included
        g0 = np.array([_g_at_zero(x, y, m) for x, y, m in self._curves], dtype=float)

        # events
        ev_i = np.zeros((len(self._events), L.EV_NINT), dtype=np.int64)
        ev_f = np.zeros((len(self._events), L.EV_NFLOAT))
        for k, ev in enumerate(self._events):
            target = -1  # "record": no parameter written
            if ev.column >= 0:
                info = infos[ev.element]
                start, _n, cols = blocks[next(t.key for t in ELEMENT_TYPES if t.name == info.type)]
                target = start + info.row * cols + ev.column
            who = slot[ev.body] if ev.body is not None else -1
            if ev.output is not None:  # output events: the flat eout index in the body column
                src = infos[ev.output[0]]
                who = src.out + src.outputs.index(ev.output[1])
            ev_i[k] = (ev.kind, who, ev.direction, target, 0)
            ev_f[k] = (ev.trigger, ev.value, np.nan, np.nan)

        # bodies projected onto the track at every evaluation: those with track-following ground points or s-events
        on_track = {el.body_j for el in self._elements if el.ints[L.GROUND] == L.GROUND_TRACK}
        on_track |= {ev.body for ev in self._events if ev.kind == L.EVENT_S}
        on_track |= {el.body_j for el in self._elements if el.etype is WHEEL_RAIL}
        on_track |= {el.body_j for el in self._elements if el.etype is OBSTACLE}  # search start of the candidates
        body = np.zeros((nb, L.N_BODY))
        for k, b in enumerate(self._bodies):
            body[k, L.B_MASS] = b.mass
            body[k, L.B_INERTIA:L.B_INERTIA + 6] = b.inertia
            body[k, L.B_TRACK] = 1.0 if b.name in on_track else 0.0
        n_err = L.BODY_STATES * nb + n_state_int
        arrays = L.SystemArrays(
            n_bodies=nb, n_state=n_err + 2, n_err=n_err, i_diss=n_err, i_work=n_err + 1, body=body,
            gravity=self.gravity.copy(),
            curve_nodes=np.ascontiguousarray(nodes), curve_index=index, curve_g0=g0.reshape(len(self._curves)),
            track=self.alignment.tables, fbuf=fbuf, ev_i=ev_i, ev_f=ev_f, **_contact_tables(self._wr_tables),
            **_obstacle_tables(self._obstacles, rows_by_type[OBSTACLE.key], slot, self._ob_candidates),
            **tables)
        y0 = np.zeros(arrays.n_state)
        for b, body in enumerate(self._bodies):
            o = L.BODY_STATES * b
            y0[o:o + 3] = body.r0
            y0[o + 3:o + 7] = body.q0
            y0[o + 7:o + 10] = body.v0
            y0[o + 10:o + 13] = body.omega0
        for el in self._elements:
            if el.state0:
                js = infos[el.name].state
                y0[js:js + len(el.state0)] = el.state0
        state_names += ["dissipated_energy_J", "support_work_J"]

        channel_names = (("time_s",) + tuple(f"{b.name}_{c}" for b in self._bodies for c in BODY_CHANNEL_NAMES)
                         + tuple(out_names) + ENERGY_CHANNEL_NAMES)
        if len(set(channel_names)) != len(channel_names):
            dup = sorted({c for c in channel_names if channel_names.count(c) > 1})
            raise _p.ParameterError("names", dup, "body and element names that give unique channel names")
        system = System(arrays=arrays, body_names=tuple(b.name for b in self._bodies), elements=infos,
                        output_names=tuple(out_names), channel_names=channel_names,
                        event_names=tuple(e.name for e in self._events), state_names=tuple(state_names),
                        initial_state=y0, alignment=self.alignment, float_blocks=blocks)
        _relax(system, rows_by_type)
        y0.setflags(write=False)
        return system


def _contact_tables(tables) -> dict:
    """Stacked contact and wheel tables of the wheel-rail elements (a 2 x 2 dummy when there are none)."""
    if not tables:
        return {"wr_contact": np.zeros((1, 2, 2, 2, 3, L.WR_NF)), "wr_wheel": np.zeros((1, 2, 2, 2, L.WR_NW))}
    return {"wr_contact": np.ascontiguousarray(np.stack([t.contact for t in tables])),
            "wr_wheel": np.ascontiguousarray(np.stack([t.wheel for t in tables]))}


_EMPTY_OBSTACLES = None  # ObstacleSet(()) for Systems without obstacle contact (built once)


def _obstacle_tables(obstacles, rows, slot, candidates) -> dict:
    """Obstacle tables and the candidate table (C_BODY = body slot) in row order; an empty set if none."""
    global _EMPTY_OBSTACLES
    from ..contact import obstacles as _ob

    if obstacles is None:
        if _EMPTY_OBSTACLES is None:
            _EMPTY_OBSTACLES = _ob.ObstacleSet(())
        obstacles = _EMPTY_OBSTACLES
    cand = np.zeros((len(rows), _ob.N_CCOL))
    for k, (_ints, _floats, el) in enumerate(rows):
        cand[k] = candidates[el.name].row()
        cand[k, _ob.C_BODY] = slot[el.body_j]
    return {"ob_tables": obstacles.tables, "ob_cand": np.ascontiguousarray(cand)}


def _g_at_zero(x, y, mode) -> float:
    """G(0) = int_{x_0}^{0} y of a curve, extrapolation included (Python twin of curves.curve_energy)."""
    g = _curves.curve_integral_nodes(x, y)
    if x[0] <= 0.0 <= x[-1]:
        k = min(int(np.searchsorted(x, 0.0, side="right")) - 1, len(x) - 2)
        y0 = float(_curves.evaluate(x, y, mode, 0.0))
        return float(g[k] + (0.0 - x[k]) * 0.5 * (y[k] + y0))
    y0 = float(_curves.evaluate(x, y, mode, 0.0))
    b = 0 if 0.0 < x[0] else len(x) - 1
    return float(g[b] + (0.0 - x[b]) * 0.5 * (y[b] + y0))


def _relax(system: System, rows_by_type: dict) -> None:
    """Free offsets / lengths left to the initial configuration: one evaluation with L0 = 0, then copy."""
    pending = [(t, row, el) for t in ELEMENT_TYPES for row, (_i, _f, el) in enumerate(rows_by_type[t.key])
               if el.relax]
    if not pending:
        return
    from .run import evaluate  # the evaluation needs the compiled right-hand side

    ev = evaluate(system)
    for t, row, el in pending:
        info = system.elements[el.name]
        table = getattr(system.arrays, f"{t.key}_f")
        for column, output in el.relax:
            table[row, column] = ev.element_outputs[info.out + output]
