"""Initial states away from the static one: bodies shifted laterally and yawed in the track frame (WFOR).

::

       track left (y)
         ^     wheelset 1: +80 mm, 1.58 deg      the KTH 'wheel flange on rail' (WFOR) start,
         |     bogie 1:    +40 mm, 1.58 deg      Table 3 / section 3.2: the leading wheelset's flange
         |     carbody:    +20 mm, 0.13 deg      over the rail, the bogie and carbody turned with it
      ---+------------------------------> s

:class:`InitialOffsets` moves named bodies of a built System: each CoM by a
lateral offset along the track-frame y at the body's projected arc length
(and optionally along the track normal), each orientation turned by a yaw
angle about the track normal through the CoM. Velocities are kept (global);
the angular velocity is kept in global axes, so the body-axes values are
re-expressed in the turned body. The elements are NOT re-relaxed: the
springs and dampers keep the free lengths of the static build, so the
offsets load them as a real displacement would. The result is a state
vector for :func:`workbench.solve.run` (``initial_state=``).

:class:`WheelFlangeOnRail` is the KTH WFOR preset: "an initial lateral
displacement of 80 mm in combination with a yaw angle of 1.58 deg. The
leading bogie and carbody midpoints are also displaced laterally 40 and 20
mm, with yaw angles of 1.58 and 0.13 deg, respectively" (section 3.2).
assumed (the paper is silent): the yaw turns each body toward the side it
is displaced to (positive yaw with a left offset); the other wheelset of
the bogie turns with the bogie (its yaw, and the bogie's rigid-body offset
at its position, 40 mm - 1.45 m tan 1.58 deg ~ 0 for the X2000), so the
primary springs of that wheelset are not strained; the leading wheelset is
not lifted (``wheelset_lift_m`` 0: the flange tip stands in the rail head
until the contact pushes it out; the 2-D contact table of build_vehicle
covers +-30 mm shift, so a start at 80 mm needs the post-derailment contact
layer to be meaningful).

References
----------
Brabie and Andersson (2009), Proc. IMechE F 223, section 3.2 and Table 3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import params as _p
from ..kernels import get as _kernel
from ..solve import System
from ..solve.layout import BODY_STATES, Q_OFF, R_OFF, W_OFF
from ..track.alignment import CANT_ANGLE, GRADE, HEADING, track_rotation
from ._common import axle_index

#: KTH Table 3 / sec. 3.2 WFOR start: (lateral offset [m], yaw [deg]) of the leading wheelset, bogie, carbody
KTH_WFOR = {"wheelset": (0.080, 1.58), "bogie": (0.040, 1.58), "carbody": (0.020, 0.13)}
SOURCE = _p.Source("KTH paper sec. 3.2 / Table 3 (WFOR): 80 mm and 1.58 deg wheelset, 40 mm and 1.58 deg bogie, "
                   "20 mm and 0.13 deg carbody")


def _qmul(a, b):
    """Hamilton product of quaternions (w, x, y, z)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw])


def _qmat(q) -> np.ndarray:
    """Rotation body -> global of a quaternion (w, x, y, z), the generated ``quaternion_matrix`` kernel."""
    return _kernel("quaternion_matrix")(*np.asarray(q, dtype=float))


def track_frame(alignment, s: float) -> np.ndarray:
    """Track frame at s: columns forward, left (in the cant plane), normal (``track.alignment.track_rotation``)."""
    st = alignment.state(np.array([float(s)]))[0]
    return np.array(track_rotation(float(st[HEADING]), float(st[GRADE]), float(st[CANT_ANGLE]))).reshape(3, 3)


@dataclass(frozen=True)
class InitialOffsets:
    """Lateral offsets, lifts and yaw angles of named bodies, in the track frame at each body.

    Parameters
    ----------
    offsets : dict
        ``{body name: (lateral offset [m], yaw [rad])}`` or ``(lateral [m], yaw [rad], lift [m])``;
        lateral positive to the track left, yaw positive nose-left (about the track normal), lift along
        the track normal.
    """

    offsets: dict = field(default_factory=dict)

    def __post_init__(self):
        clean = {}
        for body, v in dict(self.offsets).items():
            vals = tuple(v)
            if len(vals) not in (2, 3):
                raise _p.ParameterError(f"offsets[{body!r}]", v, "(lateral [m], yaw [rad]) or (lateral, yaw, lift)")
            lat = _p.finite(f"offsets[{body!r}].lateral", vals[0], "m")
            yaw = _p.in_range(f"offsets[{body!r}].yaw", vals[1], -math.pi / 2, math.pi / 2, unit="rad")
            lift = _p.finite(f"offsets[{body!r}].lift", vals[2], "m") if len(vals) == 3 else 0.0
            clean[body] = (lat, yaw, lift)
        object.__setattr__(self, "offsets", clean)

    def initial_state(self, system: System, state=None) -> np.ndarray:
        """The state vector with the offsets applied (to ``state``, default the System's initial state)."""
        if not isinstance(system, System):
            raise _p.ParameterError("system", type(system).__name__, "a built System")
        y = np.array(system.initial_state if state is None else state, dtype=float)
        if y.shape != system.initial_state.shape:
            raise _p.ParameterError("state", f"shape {y.shape}", f"shape {system.initial_state.shape}")
        for body, (lat, yaw, lift) in self.offsets.items():
            b = system.body_index(body)   # KeyError listing the bodies
            o = BODY_STATES * b
            r = y[o + R_OFF:o + R_OFF + 3]
            s, _d = system.alignment.project(float(r[0]), float(r[1]))
            T = track_frame(system.alignment, float(s))
            n = T[:, 2]
            q_old = y[o + Q_OFF:o + Q_OFF + 4].copy()
            w_global = _qmat(q_old) @ y[o + W_OFF:o + W_OFF + 3]
            turn = np.concatenate([[math.cos(0.5 * yaw)], math.sin(0.5 * yaw) * n])
            q_new = _qmul(turn, q_old)
            q_new /= np.linalg.norm(q_new)
            y[o + R_OFF:o + R_OFF + 3] = r + lat * T[:, 1] + lift * n
            y[o + Q_OFF:o + Q_OFF + 4] = q_new
            y[o + W_OFF:o + W_OFF + 3] = _qmat(q_new).T @ w_global
        return y


@dataclass(frozen=True)
class WheelFlangeOnRail:
    """KTH 'wheel flange on rail' start (Table 3, sec. 3.2) for one bogie of a vehicle built by build_vehicle.

    Parameters
    ----------
    toward : {"left", "right"}
        Side the leading wheelset's flange is put over (the offsets' sign).
    axle : int
        The displaced wheelset (1 = leading); its bogie gets the bogie values.
    wheelset, bogie, carbody : (float, float)
        (lateral offset [m], yaw [deg]) magnitudes; defaults :data:`KTH_WFOR`.
    wheelset_lift_m : float
        Lift of the displaced wheelset along the track normal [m] (0: not given by the paper).
    """

    toward: str = "left"
    axle: int = 1
    wheelset: tuple = KTH_WFOR["wheelset"]
    bogie: tuple = KTH_WFOR["bogie"]
    carbody: tuple = KTH_WFOR["carbody"]
    wheelset_lift_m: float = 0.0

    def __post_init__(self):
        _p.choice("toward", self.toward, ("left", "right"))
        for name in ("wheelset", "bogie", "carbody"):
            v = tuple(getattr(self, name))
            if len(v) != 2:
                raise _p.ParameterError(name, v, "(lateral offset [m], yaw [deg])")
            _p.non_negative(f"{name}.offset", v[0], "m")
            _p.in_range(f"{name}.yaw", v[1], 0.0, 90.0, high_open=True, unit="deg")
        _p.finite("wheelset_lift_m", self.wheelset_lift_m, "m")

    def offsets(self, names, template) -> InitialOffsets:
        """The per-body offsets for this vehicle (the bogie's other wheelset follows the bogie, see module)."""
        k = axle_index(self.axle, names)
        sign = 1.0 if self.toward == "left" else -1.0
        per_bogie = len(names.wheelsets) // len(names.bogies)
        kb = k // per_bogie
        geo = template.geometry
        a, w = geo.semi_bogie_centre_distance, geo.semi_wheelbase
        x_ws = (a + w, a - w, -a + w, -a - w)
        x_b = (a, -a)
        yb = math.radians(self.bogie[1])
        out = {names.wheelsets[k]: (sign * self.wheelset[0], sign * math.radians(self.wheelset[1]),
                                    self.wheelset_lift_m),
               names.bogies[kb]: (sign * self.bogie[0], sign * yb),
               names.carbody: (sign * self.carbody[0], sign * math.radians(self.carbody[1]))}
        for j in range(kb * per_bogie, (kb + 1) * per_bogie):
            if j != k:   # rigid-body motion of the bogie at the wheelset's position
                out[names.wheelsets[j]] = (sign * (self.bogie[0] + (x_ws[j] - x_b[kb]) * math.tan(yb)), sign * yb)
        return InitialOffsets(out)

    def initial_state(self, system, names, template, state=None) -> np.ndarray:
        """State vector of ``system`` with the WFOR offsets (for ``run(..., initial_state=...)``)."""
        return self.offsets(names, template).initial_state(system, state)
