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
from . import checks
from . import curves as _curves
from . import layout as L
from .element_type import ElementType, Row
from .elements import (ELEMENT_TYPES, anti_roll_bar, buffer_pair, bumpstop, centre_coupler, drawbar, friction,
                       obstacle, overturning_coupler, screw_coupler, series_spring_damper, spring_damper, traction_rod,
                       wheel_rail)
from .evaluation import evaluate
from .generated.dispatch import SystemArrays
from .integrate import BODY_CHANNELS, N_ENERGY_CHANNELS

GROUND = checks.GROUND
BODY_CHANNEL_NAMES = ("x_m", "y_m", "z_m", "yaw_rad", "pitch_rad", "roll_rad", "vx_m_per_s", "vy_m_per_s",
                      "vz_m_per_s", "omega_x_rad_per_s", "omega_y_rad_per_s", "omega_z_rad_per_s")
ENERGY_CHANNEL_NAMES = ("kinetic_energy_J", "gravity_energy_J", "elastic_energy_J", "dissipated_energy_J",
                        "support_work_J", "event_energy_J", "energy_balance_J")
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

    arrays: SystemArrays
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

    def mutable_copy(self) -> SystemArrays:
        """Arrays for one run: the tables events may change are copies, the float views rebuilt on them."""
        a = self.arrays
        fbuf = a.fbuf.copy()
        views = {}
        for t in ELEMENT_TYPES:
            start, rows, cols = self.float_blocks[t.key]
            views[f"{t.key}_f"] = fbuf[start:start + rows * cols].reshape(rows, cols)
        return a._replace(fbuf=fbuf, ev_i=a.ev_i.copy(), ev_f=a.ev_f.copy(), **views)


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
    output_ref: tuple | None = None  # (int column, what, (element, output)): a flat eout index resolved at build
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
        self.gravity = checks.vector("gravity", gravity, 3, "m/s^2")
        self._bodies: list[_Body] = []
        self._elements: list[_Element] = []
        self._curves: list[tuple] = []
        self._events: list[_Event] = []
        self._stores: dict = {t.key: {} for t in ELEMENT_TYPES}   # per element type: what its add() collects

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
        q = checks.vector(f"{name}.q0", q0, 4)
        if abs(np.linalg.norm(q) - 1.0) > 1e-6:
            raise _p.ParameterError(f"{name}.q0", tuple(q0), "a unit quaternion (|q| = 1 within 1e-6)")
        self._bodies.append(_Body(name, _p.positive(f"{name}.mass", mass, "kg"), _inertia(f"{name}.inertia", inertia),
                                  checks.vector(f"{name}.r0", r0, 3, "m"), q / np.linalg.norm(q),
                                  checks.vector(f"{name}.v0", v0, 3, "m/s"),
                                  checks.vector(f"{name}.omega0", omega0, 3, "rad/s")))
        return len(self._bodies) - 1

    def initial_pose(self, body) -> tuple[np.ndarray, np.ndarray]:
        """Initial position r0 [m] and unit quaternion q0 (w, x, y, z; body -> global) of a body added before.

        ``body``: its name or index (a ParameterError lists the known bodies otherwise). Copies: changing
        them changes nothing in the builder.
        """
        name = self.body_ref("body", body)
        if name == GROUND:
            raise _p.ParameterError("body", body, "a body added before (the ground has no initial pose)")
        rec = next(b for b in self._bodies if b.name == name)
        return np.array(rec.r0, dtype=float), np.array(rec.q0, dtype=float)

    @property
    def obstacles(self):
        """The System's one :class:`~workbench.contact.obstacles.ObstacleSet` (None until obstacle contact is added)."""
        return obstacle.obstacle_set(self)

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

    def curve_data(self, curve: int) -> tuple:
        """(x, y, extrapolation mode) of a curve added before (copies of the arrays)."""
        c = self.curve_ref("curve", curve)
        if c < 0:
            raise _p.ParameterError("curve", curve, "a curve id from add_curve")
        x, y, mode = self._curves[c]
        return x.copy(), y.copy(), mode

    # ------------------------------------------------------------------------------------- references, rows
    def body_ref(self, what: str, ref) -> str:
        """Name of a body reference (name, index, or ``"ground"``/None/-1); ParameterError listing the bodies."""
        if ref is None or ref == GROUND or (isinstance(ref, int) and not isinstance(ref, bool) and ref == -1):
            return GROUND
        if isinstance(ref, (int, np.integer)) and not isinstance(ref, bool) and 0 <= ref < len(self._bodies):
            return self._bodies[int(ref)].name
        if isinstance(ref, str) and any(b.name == ref for b in self._bodies):
            return ref
        known = ", ".join(b.name for b in self._bodies) or "(none yet)"
        raise _p.ParameterError(what, ref, f"a body added before ('ground' or one of: {known})")

    def curve_ref(self, what: str, ref) -> int:
        """Curve id (-1 for None) of a curve added before."""
        if ref is None:
            return -1
        if isinstance(ref, (int, np.integer)) and not isinstance(ref, bool) and 0 <= ref < len(self._curves):
            return int(ref)
        raise _p.ParameterError(what, ref, f"None or a curve id from add_curve (0 .. {len(self._curves) - 1})")

    def damper_curve(self, what: str, ref) -> int:
        """Curve id of a passive damper law (non-decreasing through the origin), -1 for None."""
        c = self.curve_ref(what, ref)
        if c >= 0 and not _curves.is_non_decreasing_through_origin(*self._curves[c]):
            raise _p.ParameterError(what, ref, "a passive damper law: non-decreasing and through (0, 0)")
        return c

    def type_store(self, etype: ElementType) -> dict:
        """The mutable dict where an element type's ``add`` keeps what its System arrays are built from."""
        try:
            return self._stores[etype.key]
        except (KeyError, AttributeError):
            raise _p.ParameterError("etype", getattr(etype, "name", etype), "one of the engine's ELEMENT_TYPES: "
                                    + ", ".join(t.name for t in ELEMENT_TYPES)) from None

    def new_row(self, etype: ElementType, name: str, body_i, point_i, body_j, point_j, *, frame: str = "i",
                axes=None, ground: str = "fixed") -> Row:
        """A new element row with its common columns checked and filled (see :mod:`.element_type`).

        Parameters
        ----------
        etype : ElementType
            One of :data:`.elements.ELEMENT_TYPES`.
        name : str
            Unique element name.
        body_i, body_j : str
            Body references (``"ground"`` for the fixed ground); they must differ.
        point_i, point_j : sequence of 3 float
            Attachment points in the body frames [m] (a track-following ground point: in the track frame).
        frame : {"i", "j", "global"}
            Reference frame of the element axes.
        axes : 3x3 rotation or None
            Element axes (columns) in the reference frame.
        ground : {"fixed", "track"}
            With body_i = "ground": a fixed point, or one that follows the track at body j's projected s.

        The element's ``add`` then sets its own columns by name and calls :meth:`append_row`.
        """
        self.type_store(etype)
        if not isinstance(name, str) or not name:
            raise _p.ParameterError("name", name, "a non-empty string")
        if any(e.name == name for e in self._elements):
            raise _p.ParameterError("name", name, "unique among the elements")
        bi = self.body_ref(f"{name}.body_i", body_i)
        bj = self.body_ref(f"{name}.body_j", body_j)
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
        floats[L.POINT_I:L.POINT_I + 3] = checks.vector(f"{name}.point_i", point_i, 3, "m")
        floats[L.POINT_J:L.POINT_J + 3] = checks.vector(f"{name}.point_j", point_j, 3, "m")
        floats[L.AXES:L.AXES + 9] = checks.rotation(f"{name}.axes", axes).ravel()
        return Row(etype, name, bi, bj, ints, floats)

    def append_row(self, row: Row, *, relax=(), output_ref=None, state0=()) -> str:
        """Add a filled row to the System; returns the element name.

        Parameters
        ----------
        row : Row
            From :meth:`new_row`.
        relax : sequence of (float column, output index)
            Columns set at build time from the element's outputs in the initial configuration
            (free offsets and lengths left to the start).
        output_ref : (int column name, parameter name, (element, output)), optional
            An int column that receives the flat index of another element's output (resolved at build;
            the element must be of a type evaluated before this one).
        state0 : sequence of float
            Initial values of the element's internal states (default all 0).
        """
        if not isinstance(row, Row):
            raise _p.ParameterError("row", type(row).__name__, "a Row from SystemBuilder.new_row")
        if any(e.name == row.name for e in self._elements):
            raise _p.ParameterError("name", row.name, "unique among the elements")
        etype = row.etype
        state0 = tuple(float(v) for v in state0)
        if state0 and len(state0) != etype.n_states:
            raise _p.ParameterError(f"{row.name}.state0", state0, f"{etype.n_states} initial internal state values")
        self._elements.append(_Element(row.name, etype, row.ints, row.floats, row.body_i, row.body_j,
                                       tuple(relax), output_ref, state0))
        return row.name

    # ----------------------------------------------------------------------------------------- element types
    # each adder is the element module's public add() (documented there)
    add_spring_damper = spring_damper.add
    add_two_stage_spring = spring_damper.add_two_stage
    add_bumpstop = bumpstop.add
    add_series_spring_damper = series_spring_damper.add
    add_yaw_damper = series_spring_damper.add_yaw_damper
    add_anti_roll_bar = anti_roll_bar.add
    add_traction_rod = traction_rod.add
    add_friction = friction.add
    add_wheel_rail = wheel_rail.add
    add_obstacle_contact = obstacle.add
    # inter-vehicle elements (car 1 = body_1 ahead, car 2 = body_2 behind)
    add_screw_coupler = screw_coupler.add
    add_buffer_pair = buffer_pair.add
    add_overturning_coupler = overturning_coupler.add
    add_centre_coupler = centre_coupler.add
    add_drawbar = drawbar.add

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
            params = el.etype.event_parameters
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
            bname = self.body_ref(f"{name}.body", body)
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
        # references to other elements' outputs -> flat eout indices (the source is evaluated before the user)
        order = {t.name: k for k, t in enumerate(ELEMENT_TYPES)}
        for t in ELEMENT_TYPES:
            for ints, _floats, el in rows_by_type[t.key]:
                if el.output_ref is None:
                    continue
                column, what, (src, output) = el.output_ref
                info = infos.get(src)
                if info is None or order[info.type] >= order[t.name] or output not in info.outputs:
                    allowed = ", ".join(f"{n}.{o}" for n, i in infos.items() if order[i.type] < order[t.name]
                                        for o in i.outputs)
                    raise _p.ParameterError(f"{el.name}.{what}", (src, output),
                                            f"(element, output) of an element evaluated before a {t.name}: {allowed}")
                ints[t.ints[column]] = info.out + info.outputs.index(output)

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

        # bodies projected onto the track at every evaluation: those with track-following ground points, s-events
        # and the bodies j of the types that need it (wheel-rail contact, obstacle candidates)
        on_track = {el.body_j for el in self._elements if el.ints[L.GROUND] == L.GROUND_TRACK}
        on_track |= {ev.body for ev in self._events if ev.kind == L.EVENT_S}
        on_track |= {el.body_j for el in self._elements if el.etype.projects_body_j}
        body = np.zeros((nb, L.N_BODY))
        for k, b in enumerate(self._bodies):
            body[k, L.B_MASS] = b.mass
            body[k, L.B_INERTIA:L.B_INERTIA + 6] = b.inertia
            body[k, L.B_TRACK] = 1.0 if b.name in on_track else 0.0
        typed = {}
        for t in ELEMENT_TYPES:
            if t.make_system_arrays is not None:
                typed.update(t.make_system_arrays(self._stores[t.key], rows_by_type[t.key], slot))
        n_err = L.BODY_STATES * nb + n_state_int
        arrays = SystemArrays(
            n_bodies=nb, n_state=n_err + 2, n_err=n_err, i_diss=n_err, i_work=n_err + 1, body=body,
            gravity=self.gravity.copy(),
            curve_nodes=np.ascontiguousarray(nodes), curve_index=index, curve_g0=g0.reshape(len(self._curves)),
            track=self.alignment.tables, fbuf=fbuf, ev_i=ev_i, ev_f=ev_f, **typed, **tables)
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
    ev = evaluate(system)
    for t, row, el in pending:
        info = system.elements[el.name]
        table = getattr(system.arrays, f"{t.key}_f")
        for column, output in el.relax:
            table[row, column] = ev.element_outputs[info.out + output]
