"""Flat layout of a compiled System: state vector, element-table columns, record types.

Everything the compiled right-hand side reads is here, as integer column
indices into plain ``int64`` / ``float64`` arrays, so the hot loop sees no
Python objects. Python code (builder, run) uses the same constants.

State vector ``y``
------------------
Per body b (``BODY_STATES = 13`` entries from ``13 b``)::

    r (3) [m] global CoM | q (4) [-] unit quaternion body->global | v (3) [m/s] global | omega (3) [rad/s] body axes

then the internal states of the elements (e.g. the damper extension of a
series spring-damper) [m], then two energy accumulators [J]:
``dissipated`` (work turned into heat by dampers, friction, stop damping,
>= 0 and non-decreasing) and ``support work`` (work done on the bodies by
supports that move with the track). Neither accumulator enters the step-size
control.

Element tables
--------------
Each element type has an ``int64`` table (rows = elements) and a ``float64``
table. The first columns are common to every type:

====  ==================  ====================================================
int   ``BODY_I, BODY_J``  body slots; the ground is the extra slot ``n_bodies``
      ``FRAME``           reference frame of the element axes (``FRAME_*``)
      ``GROUND``          ``GROUND_FIXED`` or ``GROUND_TRACK`` (point i follows
                          the track at body j's projected arc length)
      ``OUT``             first index of the element's outputs in ``eout``
      ``STATE``           first index of its internal states in ``y`` (-1: none)
float ``ACTIVE``          1.0 active, 0.0 switched off (events write it)
      ``POINT_I/J``       attachment points [m] in the body frames (or in the
                          track frame for a track-following ground point)
      ``AXES``            3x3 row-major; column k = element axis k in the
                          reference frame (identity by default)
      ``L0``              3 free offsets [m] (or free length / twist at [0])
====  ==================  ====================================================

Type-specific columns follow from ``INT_SPECIFIC`` / ``FLOAT_SPECIFIC``, by
name, as each element module declares them (its ``TYPE``, see
:mod:`.element_type`). All element float tables are views into one flat
buffer so that an event can change any parameter by a single flat index.

Other tables
------------
``body`` (n_bodies, N_BODY): mass, the six inertia components, a flag for
the bodies projected onto the track. Curves: ``curve_nodes`` (x, y and the
integral G of y from the first node, all curves concatenated),
``curve_index`` (first node, node count, extrapolation mode),
``curve_g0`` (G(0), so the spring energy is G(u) - G(0)). Events:
``ev_i`` / ``ev_f`` (kind, body, direction, flat target index, fired; the
trigger value, the value written, the firing time, the last trigger
quantity). An element type may add tables of its own (the wheel-rail
contact tables, the obstacle set): its ``TYPE.system_arrays``.

The record types ``SystemArrays`` and ``Work`` are generated from
:data:`SYSTEM_FIELDS`, :data:`WORK_FIELDS` and the element types
(``solve/generated/dispatch.py``).

Scratch of a run (``Work``)
---------------------------
``kin`` holds per body (and the ground, last row) position, velocity,
global angular velocity, the accumulated force and moment, and the track
projection (``K_*`` columns); ``R`` and ``TT`` the body and track
rotations; ``geo`` the geometry of the element being evaluated (``G_*``
rows). Few arrays indexed directly, no views: see :mod:`._jit`.
"""

from __future__ import annotations

import numpy as np

# [m] regularizes |P_j - P_i| of line elements (length sqrt(|D|^2 + eps^2)); one value for the engine and the
# Python reference evaluators (workbench.coupling.evaluate)
from ..kernels.regularisation import EPS_LENGTH  # noqa: F401

BODY_STATES = 13
R_OFF, Q_OFF, V_OFF, W_OFF = 0, 3, 7, 10

# --- common int columns
BODY_I, BODY_J, FRAME, GROUND, OUT, STATE = range(6)
INT_SPECIFIC = 6
# --- common float columns
ACTIVE = 0
POINT_I = 1
POINT_J = 4
AXES = 7
L0 = 16
FLOAT_SPECIFIC = 19

#: common columns by name (name, first index, width), for element_type.Columns
COMMON_INT_COLUMNS = (("body_i", BODY_I, 1), ("body_j", BODY_J, 1), ("frame", FRAME, 1), ("ground", GROUND, 1),
                      ("out", OUT, 1), ("state", STATE, 1))
COMMON_FLOAT_COLUMNS = (("active", ACTIVE, 1), ("point_i", POINT_I, 3), ("point_j", POINT_J, 3), ("axes", AXES, 9),
                        ("L0", L0, 3))

FRAME_I, FRAME_J, FRAME_GLOBAL, FRAME_TRACK = range(4)
FRAME_CODES = {"i": FRAME_I, "j": FRAME_J, "global": FRAME_GLOBAL, "track": FRAME_TRACK}
GROUND_FIXED, GROUND_TRACK = 0, 1

# the type-specific columns are declared by each element module (element_type.Columns): elements/<type>.py
N_PAIR_SCRATCH = 6                # columns of Work.pair (the longest kernel array output: 6 deflections)
N_PAIR_ROWS = 6                   # rows of Work.pair (most array outputs of one kernel pair: q, qdot, F1, M1, M2)

# --- curves: nodes (x, y, G) with G the integral of y from the first node; per curve (first, n, mode)
CURVE_X, CURVE_Y, CURVE_G = range(3)
CURVE_FIRST, CURVE_N, CURVE_MODE = range(3)
EXTRAPOLATE_LINEAR, EXTRAPOLATE_CLAMP = 0, 1

# --- events
EV_KIND, EV_BODY, EV_DIRECTION, EV_TARGET, EV_FIRED = range(5)
EV_NINT = 5
EV_TRIGGER, EV_VALUE, EV_TIME, EV_LAST = range(4)
EV_NFLOAT = 4
EVENT_TIME, EVENT_X, EVENT_S = range(3)
EVENT_OUTPUT = 3   # an element output crossing a value; EV_BODY holds the flat eout index (EV_TARGET -1: record only)

# --- per-body kinematics table ``kin`` (rows: bodies, then the ground slot)
K_POS, K_VEL, K_OMG, K_F, K_M = 0, 3, 6, 9, 12   # CoM [m], velocity [m/s], omega GLOBAL [rad/s], F [N], M [N m]
K_TS, K_TD, K_TSD = 15, 16, 17                    # projected s [m], lateral offset [m], ds/dt [m/s]
K_TC, K_TT, K_TW = 18, 21, 24                     # centreline point [m], dc/ds [-], track-frame rate [rad/s]
N_KIN = 27

# --- geometry scratch ``geo`` (rows of 3): attachment points, velocities, frame rate, deflection, element axes
G_RI, G_VI, G_RJ, G_VJ, G_WE, G_D, G_DD, G_E, G_A, G_B, G_C = 0, 1, 2, 3, 4, 5, 6, 7, 10, 11, 12
N_GEO = 13   # G_E .. G_E + 2 hold E[r, :], the element axes (columns) in global

# --- accumulators of the last evaluation ``acc``
A_ELASTIC = 0   # elastic energy of the conservative element parts [J]
N_ACC = 1

TRACK_WINDOW = 10.0  # [m] projection search half-window around the previous arc length
EPS_TWIST = 1e-12    # [-] regularizes the twist gradient at a relative half-turn normal to the bar axis

# body table columns
B_MASS, B_INERTIA, B_TRACK = 0, 1, 7
N_BODY = 8




#: fields of the System arrays common to every System (name, annotation, comment); the element types add theirs
SYSTEM_FIELDS = (
    ("n_bodies", "int", ""),
    ("n_state", "int", ""),
    ("n_err", "int", "leading states that enter the error norm (bodies + internal states)"),
    ("i_diss", "int", "index of the dissipated-energy accumulator in y"),
    ("i_work", "int", "index of the support-work accumulator in y"),
    ("body", "np.ndarray", "(nb, N_BODY): mass [kg], Ixx Iyy Izz Ixy Ixz Iyz [kg m^2], track flag (1: project)"),
    ("gravity", "np.ndarray", "(3,) [m/s^2]"),
    ("curve_nodes", "np.ndarray", "(N, 3) x, y, G"),
    ("curve_index", "np.ndarray", "(nc, 3) int first, n, mode"),
    ("curve_g0", "np.ndarray", "(nc,) G(0): V(u) = G(u) - G(0)"),
    ("track", "tuple", "Alignment.tables"),
    ("fbuf", "np.ndarray", "flat buffer behind every element float table"),
    ("ev_i", "np.ndarray", "(n_events, EV_NINT) kind, body, direction, flat target, fired"),
    ("ev_f", "np.ndarray", "(n_events, EV_NFLOAT) trigger, value, firing time, last trigger quantity"),
)

#: fields of the scratch of one run common to every System (name, annotation, comment)
WORK_FIELDS = (
    ("kin", "np.ndarray", "(nb+1, N_KIN) per-body kinematics, forces, track projection; last row: the ground"),
    ("R", "np.ndarray", "(nb+1, 3, 3) rotation body -> global (ground: identity)"),
    ("TT", "np.ndarray", "(nb+1, 3, 3) track frame at each body's projected s (columns forward, left, normal)"),
    ("geo", "np.ndarray", "(N_GEO, 3) attachment geometry of the current element"),
    ("eout", "np.ndarray", "(n_eout,) element outputs of the last evaluation"),
    ("acc", "np.ndarray", "(N_ACC,) accumulators of the last evaluation"),
    ("trk", "np.ndarray", "(11,) track_state output"),
    ("dq", "np.ndarray", "(4,) kernel outputs of rigid_body_derivatives"),
    ("dv", "np.ndarray", "(3,)"),
    ("dw", "np.ndarray", "(3,)"),
)


def common_work(n_bodies: int, n_eout: int) -> dict:
    """The common scratch of one run (ground slot: identity rotation, at rest, at the origin)."""
    nb1 = n_bodies + 1
    R = np.zeros((nb1, 3, 3))
    R[:] = np.eye(3)
    return dict(kin=np.zeros((nb1, N_KIN)), R=R, TT=R.copy(), geo=np.zeros((N_GEO, 3)),
                eout=np.zeros(max(n_eout, 1)), acc=np.zeros(N_ACC), trk=np.zeros(11), dq=np.zeros(4),
                dv=np.zeros(3), dw=np.zeros(3))
