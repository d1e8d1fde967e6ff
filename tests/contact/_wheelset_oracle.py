r"""Reference oracle for the obstacle tests: a compiled rigid wheelset share on the obstacles, without the engine.

Not part of the library: ``tests/contact/test_obstacles.py`` checks the obstacle contact with it
(bounces, stopping, handover) and ``tests/solve/test_obstacle_element.py`` compares the engine's
obstacle element with it, an integrator written independently of ``workbench.solve``.

A **wheelset share**: one wheelset (x, y, z, roll phi, spin theta; yaw held at zero, so the
gyroscopic yaw moment is carried by that constraint and the roll and spin equations are exact) and
a sprung share of the vehicle that follows it in x and y and moves vertically on its own,
connected by two compression-only spring-dampers at the axle boxes::

            sprung share m_s (z_s)
          ____________________________
            |  k/2, c/2        |  k/2, c/2      at y = +-b_s (axle boxes)
       =====o=================o=====   wheelset m_w, I_xx, I_yy
         (flange|tread)     (tread|flange)      4 candidates: flange torus + tread cylinder per wheel
     ___[sleeper]___ballast___[sleeper]___       obstacles of workbench.contact.obstacles

The wheels are free to spin (no brakes, no traction): the only longitudinal
forces are the obstacle and ballast forces. Integration: classical
Runge-Kutta 4 with a fixed step; the contact slots (impact velocities) are
updated at the start of each step only (``update=True``), the three later
stages read them. Impacts are logged as events (first touch of a
candidate-feature pair: time, place, impact speed v0, peak normal force).

Entry points (each returns DataFrames whose column names carry units):

* :func:`bounce_over_sleepers` -- a derailed X2000 power-car wheelset dropped
  from the rail-top level onto sleepers at 200 km/h (the KTH description:
  bounces over consecutive sleepers, flange dipping into the cribs);
* :func:`wagon_stopping` -- a derailed C80 wheelset with a quarter of the
  tare or laden wagon decelerating on sleepers and ballast: deceleration and
  stopping distance;
* :func:`wheel_off_rail` -- one wheel (roll locked) sliding laterally off the
  rail head onto the sleepers (handover from the rail to the sleeper contact);
* :func:`drop_on_sleeper` -- a point mass dropped on a sleeper top.

The track is straight and level (global = track frame), but the candidates
go through :func:`workbench.contact.obstacles.obstacle_forces`, i.e. the
global-to-track projection the engine uses. :func:`track_to_global` (the inverse of
:func:`workbench.contact.obstacles.global_to_track`) and :func:`track_frame` build test states on
any alignment.

References
----------
Brabie, D., Andersson, E. (2009). Proc. IMechE F 223, 543-566, sec. 3.1 (wheelset
bouncing over sleepers, FE-based post-derailment module); Brabie, D. (2007).
Wheel-sleeper impact model in rail vehicle analysis. J. Syst. Des. Dyn. 1(3).
Santelia et al. (ETR500 paper, ref. 17): deceleration and distance to stop of a
derailed freight wagon, tare and laden, against full-scale tests.
"""

from __future__ import annotations

from typing import ClassVar

import math
from dataclasses import dataclass

import numba
import numpy as np
import pandas as pd

from workbench import params as _p
from workbench.contact import obstacles as ob
from workbench.track import STANDARD_GRAVITY, Alignment, Tangent, load_track_parameters
from workbench.track.alignment import CANT_ANGLE, GRADE, HEADING, X, Y, Z, track_rotation, track_state

__all__ = ["WheelsetShare", "load_wheelset_share", "available_wheelset_shares", "ObstacleRun",
           "run_wheelset", "bounce_over_sleepers", "wagon_stopping", "wheel_off_rail", "drop_on_sleeper",
           "impact_spacing", "track_to_global", "track_frame"]

# -- integrator parameter vector --------------------------------------------------------------
(P_MW, P_IXX, P_IYY, P_MS, P_K, P_C, P_BS, P_G, P_ROLL_FREE, P_SPIN_FREE, P_DELTA0, P_DREF, P_STOP_REVERSE,
 P_Z_FLOOR, P_SLEEPER_TOP, P_X_MAX) = range(16)
N_PAR = 16
#: why a run ended early
STOP_NONE, STOP_REVERSED, STOP_FELL, STOP_X_MAX = range(4)
STOP_REASONS = ("duration", "speed_reversed", "fell_below_floor", "passed_x_max")
_MAX_RECORDS = 100_000  # rows kept per run; record_every is raised to stay below

# -- state vector: positions then velocities ----------------------------------------------------
(Q_X, Q_Y, Q_Z, Q_PHI, Q_TH, Q_ZS) = range(6)
N_Q = 6

# -- record channels ----------------------------------------------------------------------------
CHANNELS = ("t_s", "x_m", "y_m", "z_m", "roll_rad", "vx_m_per_s", "vy_m_per_s", "vz_m_per_s",
            "spin_rad_per_s", "z_sprung_m", "vz_sprung_m_per_s", "energy_J",
            "left_force_x_N", "left_force_y_N", "left_force_z_N", "right_force_x_N", "right_force_y_N",
            "right_force_z_N",
            "sleeper_force_s_N", "sleeper_force_y_N", "sleeper_force_z_N",
            "fastener_force_s_N", "fastener_force_y_N", "fastener_force_z_N",
            "rail_force_s_N", "rail_force_y_N", "rail_force_z_N",
            "ballast_force_s_N", "ballast_force_y_N", "ballast_force_z_N",
            "left_flange_above_sleeper_top_m", "right_flange_above_sleeper_top_m",
            "left_sinkage_m", "right_sinkage_m", "suspension_force_N", "max_penetration_m")
N_CH = len(CHANNELS)
(R_T, R_X, R_Y, R_Z, R_PHI, R_VX, R_VY, R_VZ, R_SPIN, R_ZS, R_VZS, R_E, R_LFX, R_LFY, R_LFZ, R_RFX, R_RFY, R_RFZ,
 R_SL, R_SLY, R_SLZ, R_FA, R_FAY, R_FAZ, R_RA, R_RAY, R_RAZ, R_BA, R_BAY, R_BAZ, R_HZL, R_HZR, R_SKL, R_SKR,
 R_SUSP, R_PEN) = range(N_CH)

EVENT_COLUMNS = ("t_start_s", "candidate", "feature", "s_contact_m", "impact_speed_m_per_s", "peak_force_N",
                 "t_end_s", "s_feature_centre_m", "group")
N_EV = len(EVENT_COLUMNS)
(E_T0, E_CAND, E_FEAT, E_S, E_V0, E_PEAK, E_T1, E_SFEAT, E_GROUP) = range(N_EV)


# ============================================================================================
# parameter records
# ============================================================================================

@dataclass(frozen=True)
class WheelsetShare:
    """A wheelset with a sprung share of its vehicle, for the scenario helpers.

    Parameters
    ----------
    obstacles : str
        Obstacle parameter set (``data/obstacles``) of the track it runs on.
    wheelset_mass : float
        Unsprung mass [kg], > 0.
    roll_inertia, spin_inertia : float
        Wheelset moments of inertia about x and the axle [kg m^2], > 0.
    sprung_mass : float
        Sprung share [kg], >= 0.
    r0 : float
        Tape-circle radius [m], > 0.
    back_to_back : float
        Wheel back-to-back distance [m]; tape circles at +-(b2b/2 + 0.070).
    suspension_stiffness : float
        Total vertical stiffness between wheelset and share [N/m], >= 0 (split over two springs).
    suspension_damping : float
        Total vertical damping [N s/m], >= 0.
    suspension_semi_spacing : float
        Lateral half-distance of the two springs [m], > 0.
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"obstacles": None, "wheelset_mass": "mass", "roll_inertia": "inertia",
                                       "spin_inertia": "inertia", "sprung_mass": "mass", "r0": "length",
                                       "back_to_back": "length", "suspension_stiffness": "stiffness",
                                       "suspension_damping": "damping", "suspension_semi_spacing": "length"}

    obstacles: str
    wheelset_mass: float
    roll_inertia: float
    spin_inertia: float
    sprung_mass: float
    r0: float
    back_to_back: float
    suspension_stiffness: float
    suspension_damping: float
    suspension_semi_spacing: float

    def __post_init__(self):
        for name, unit in (("wheelset_mass", "kg"), ("roll_inertia", "kg m^2"), ("spin_inertia", "kg m^2"),
                           ("r0", "m"), ("suspension_semi_spacing", "m")):
            _p.positive(name, getattr(self, name), unit)
        _p.non_negative("sprung_mass", self.sprung_mass, "kg")
        _p.in_range("back_to_back", self.back_to_back, 1.0, 1.7, unit="m")
        _p.non_negative("suspension_stiffness", self.suspension_stiffness, "N/m")
        _p.non_negative("suspension_damping", self.suspension_damping, "N s/m")
        if self.sprung_mass > 0.0 and self.suspension_stiffness == 0.0:
            raise _p.ParameterError("suspension_stiffness", 0.0, "> 0 when sprung_mass > 0", "N/m")

    @property
    def tape_circle_y(self) -> float:
        """Lateral position of the left tape circle in the wheelset frame [m] (S1002/LM: 70 mm from the back face)."""
        return 0.5 * self.back_to_back + 0.070

    @property
    def total_mass(self) -> float:
        return self.wheelset_mass + self.sprung_mass

    def half(self) -> "WheelsetShare":
        """The share of one wheel: masses, inertias, stiffness and damping halved."""
        return WheelsetShare(self.obstacles, 0.5 * self.wheelset_mass, 0.5 * self.roll_inertia,
                             0.5 * self.spin_inertia, 0.5 * self.sprung_mass, self.r0, self.back_to_back,
                             0.5 * self.suspension_stiffness, 0.5 * self.suspension_damping,
                             self.suspension_semi_spacing)


_SHARES_FILE = _p.data_path("obstacles", "demo_vehicles")


def available_wheelset_shares() -> list:
    """Section names of ``data/obstacles/demo_vehicles.toml``."""
    import tomllib
    return sorted(tomllib.loads(_SHARES_FILE.read_text(encoding="utf-8")))


def load_wheelset_share(name: str) -> WheelsetShare:
    """Wheelset share ``name`` from ``data/obstacles/demo_vehicles.toml`` (``x2000_power_car``, ``c80_tare``, ...)."""
    known = available_wheelset_shares()
    _p.choice("name", name, tuple(known))
    _doc, built, _src = ob.read_parameter_sections(_SHARES_FILE, {name: WheelsetShare}, others="ignore")
    return built[name]


@dataclass(frozen=True, eq=False)
class ObstacleRun:
    """Result of a scenario run.

    Attributes
    ----------
    trajectory : pandas.DataFrame
        One row per record (columns :data:`CHANNELS`; forces on the wheelset).
    impacts : pandas.DataFrame
        One row per candidate-feature contact (columns :data:`EVENT_COLUMNS`
        plus ``candidate_name`` and ``group_name``).
    summary : dict
        Scalar results, keys with units.
    """

    trajectory: pd.DataFrame
    impacts: pd.DataFrame
    summary: dict


# ============================================================================================
# track coordinates of test states
# ============================================================================================

@numba.njit(cache=True)
def track_to_global(align_tables, s, y, z, state, out):
    """Global position of the track point (s, y, z); inverse of :func:`workbench.contact.obstacles.global_to_track`.

    Parameters
    ----------
    align_tables : tuple
    s, y, z : float
        Track coordinates [m].
    state : (N_STATE,) float array
        Work array (receives the alignment state at s).
    out : (3,) float array
        Receives x, y, z [m].

    References
    ----------
    Cant rotation about the centreline at top-of-rail level, ``workbench.track.alignment``.
    """
    track_state(align_tables, s, state)
    ph = state[CANT_ANGLE]
    c, sn = math.cos(ph), math.sin(ph)
    d = y * c + z * sn
    dz = -y * sn + z * c
    psi = state[HEADING]
    out[0] = state[X] - d * math.sin(psi)
    out[1] = state[Y] + d * math.cos(psi)
    out[2] = state[Z] + dz


def track_frame(align_tables, s, state, Q):
    """Fill ``state`` with the alignment state at s [m] and ``Q`` with the track frame there (track -> global)."""
    track_state(align_tables, s, state)
    Q[:, :] = np.reshape(track_rotation(state[HEADING], state[GRADE], state[CANT_ANGLE]), (3, 3))


# ============================================================================================
# compiled integrator
# ============================================================================================

@numba.njit(cache=True)
def _deriv(y, par, align, tables, cand, wheel_of, groups, update, st, s_guess, out, fl, gl, bpos, brot, bvel, bom,
           work, dy, diag):
    """dy/dt of the wheelset share; diag <- per-record diagnostics (forces, energy)."""
    mw = par[P_MW]
    ms = par[P_MS]
    g = par[P_G]
    phi = y[Q_PHI]
    c = math.cos(phi)
    sn = math.sin(phi)
    vx = y[N_Q + Q_X]
    vy = y[N_Q + Q_Y]
    vz = y[N_Q + Q_Z]
    phid = y[N_Q + Q_PHI]
    thd = y[N_Q + Q_TH]
    bpos[0, 0] = y[Q_X]
    bpos[0, 1] = y[Q_Y]
    bpos[0, 2] = y[Q_Z]
    # R = Rx(phi); spin is left out of R: every candidate is axisymmetric about the axle
    brot[0, 0, 0] = 1.0
    brot[0, 0, 1] = 0.0
    brot[0, 0, 2] = 0.0
    brot[0, 1, 0] = 0.0
    brot[0, 1, 1] = c
    brot[0, 1, 2] = -sn
    brot[0, 2, 0] = 0.0
    brot[0, 2, 1] = sn
    brot[0, 2, 2] = c
    bvel[0, 0] = vx
    bvel[0, 1] = vy
    bvel[0, 2] = vz
    # omega = phid e_x + thd a, a = (0, cos phi, sin phi)
    bom[0, 0] = phid
    bom[0, 1] = thd * c
    bom[0, 2] = thd * sn
    for i in range(fl.shape[0]):
        for j in range(fl.shape[1]):
            fl[i, j] = 0.0
    for i in range(gl.shape[0]):
        for j in range(gl.shape[1]):
            gl[i, j] = 0.0
    ob.obstacle_forces(align, tables, cand, bpos, brot, bvel, bom, s_guess, st, update, out, fl, gl, work)
    Fx = 0.0
    Fy = 0.0
    Fz = 0.0
    Mx = 0.0
    My = 0.0
    Mz = 0.0
    e_contact = 0.0
    pen = 0.0
    for j in range(diag.shape[0]):
        diag[j] = 0.0
    diag[R_HZL] = np.inf
    diag[R_HZR] = np.inf
    for ci in range(cand.shape[0]):
        Fx += out[ci, ob.OUT_FXG]
        Fy += out[ci, ob.OUT_FYG]
        Fz += out[ci, ob.OUT_FZG]
        Mx += out[ci, ob.OUT_MXG]
        My += out[ci, ob.OUT_MYG]
        Mz += out[ci, ob.OUT_MZG]
        e_contact += out[ci, ob.OUT_ENERGY]
        pen = max(pen, out[ci, ob.OUT_MAX_PEN])
        w = wheel_of[ci]
        base = R_LFX if w == 0 else R_RFX
        diag[base] += out[ci, ob.OUT_FXG]
        diag[base + 1] += out[ci, ob.OUT_FYG]
        diag[base + 2] += out[ci, ob.OUT_FZG]
        hz = out[ci, ob.OUT_LOWEST_Z] - par[P_SLEEPER_TOP]
        sk = out[ci, ob.OUT_SINKAGE]
        if w == 0:
            diag[R_HZL] = min(diag[R_HZL], hz)
            diag[R_SKL] = max(diag[R_SKL], sk)
        else:
            diag[R_HZR] = min(diag[R_HZR], hz)
            diag[R_SKR] = max(diag[R_SKR], sk)
    # per-group forces on the wheelset = minus the reactions on the features
    for k in range(4):
        gi = groups[k]
        if gi >= 0 and gi < gl.shape[0]:
            diag[R_SL + 3 * k] = -gl[gi, 0]
            diag[R_SL + 3 * k + 1] = -gl[gi, 1]
            diag[R_SL + 3 * k + 2] = -gl[gi, 2]
    # suspension: two compression-only spring-dampers at y = +-b_s
    fs_total = 0.0
    e_spring = 0.0
    Fz_s = 0.0
    if ms > 0.0:
        k2 = 0.5 * par[P_K]
        c2 = 0.5 * par[P_C]
        bs = par[P_BS]
        for side in range(2):
            sgn = 1.0 if side == 0 else -1.0
            zb = y[Q_Z] + sgn * bs * sn
            vb = vz + sgn * bs * c * phid
            comp = par[P_DELTA0] - ((y[Q_ZS] - zb) - par[P_DREF])
            rate = -(y[N_Q + Q_ZS] - vb)
            f = max(0.0, k2 * comp + c2 * rate)
            if comp > 0.0:
                e_spring += 0.5 * k2 * comp * comp
            fs_total += f
            Fz -= f
            Fz_s += f
            Mx -= sgn * bs * c * f
    # accelerations
    mxy = mw + ms
    dy[Q_X] = vx
    dy[Q_Y] = vy
    dy[Q_Z] = vz
    dy[Q_PHI] = phid
    dy[Q_TH] = thd
    dy[Q_ZS] = y[N_Q + Q_ZS]
    dy[N_Q + Q_X] = Fx / mxy
    dy[N_Q + Q_Y] = Fy / mxy
    dy[N_Q + Q_Z] = Fz / mw - g
    dy[N_Q + Q_PHI] = Mx / par[P_IXX] if par[P_ROLL_FREE] != 0.0 else 0.0
    Ma = My * c + Mz * sn
    dy[N_Q + Q_TH] = Ma / par[P_IYY] if par[P_SPIN_FREE] != 0.0 else 0.0
    dy[N_Q + Q_ZS] = Fz_s / ms - g if ms > 0.0 else 0.0
    kin = (0.5 * mxy * (vx * vx + vy * vy) + 0.5 * mw * vz * vz + 0.5 * ms * y[N_Q + Q_ZS] ** 2
           + 0.5 * par[P_IXX] * phid * phid + 0.5 * par[P_IYY] * thd * thd)
    pot = mw * g * y[Q_Z] + ms * g * y[Q_ZS] + e_spring + e_contact
    diag[R_E] = kin + pot
    diag[R_SUSP] = fs_total
    diag[R_PEN] = pen


@numba.njit(cache=True)
def _integrate(y0, par, align, tables, cand, wheel_of, groups, dt, n_steps, record_every, rec, events, st,
               s_guess):
    nc = cand.shape[0]
    nf = tables[0].shape[0]
    ng = int(tables[4][ob.M_N_GROUPS])
    out = np.zeros((nc, ob.N_OUT))
    fl = np.zeros((nf + 1, 6))
    gl = np.zeros((ng + 1, 3))
    bpos = np.zeros((1, 3))
    brot = np.zeros((1, 3, 3))
    bvel = np.zeros((1, 3))
    bom = np.zeros((1, 3))
    work = np.zeros(ob.N_WORK)
    n = y0.shape[0]
    y = y0.copy()
    yt = np.zeros(n)
    k1 = np.zeros(n)
    k2 = np.zeros(n)
    k3 = np.zeros(n)
    k4 = np.zeros(n)
    diag = np.zeros(N_CH)
    scratch = np.zeros(N_CH)
    n_rec = 0
    n_ev = 0
    started = y[N_Q + Q_X] > 0.0
    t = 0.0
    stop_step = -1
    reason = STOP_NONE
    for step in range(n_steps + 1):
        # stage 1 updates the contact slots (v0 at first touch, release on separation)
        _deriv(y, par, align, tables, cand, wheel_of, groups, True, st, s_guess, out, fl, gl, bpos, brot, bvel, bom,
               work, k1, diag)
        # impact events: newly claimed slots get an event row; running ones track their peak
        for ci in range(nc):
            for k in range(st.shape[1]):
                fi = st[ci, k, ob.SLOT_FEATURE]
                if fi < 0.0:
                    continue
                ev = int(st[ci, k, ob.SLOT_EVENT])
                if ev < 0 and n_ev < events.shape[0]:
                    ev = n_ev
                    n_ev += 1
                    st[ci, k, ob.SLOT_EVENT] = ev
                    events[ev, E_T0] = t
                    events[ev, E_CAND] = ci
                    events[ev, E_FEAT] = fi
                    events[ev, E_S] = out[ci, ob.OUT_S]
                    events[ev, E_V0] = st[ci, k, ob.SLOT_V0]
                    events[ev, E_PEAK] = 0.0
                    fii = int(fi)
                    if fii < nf:
                        events[ev, E_SFEAT] = 0.5 * (tables[0][fii, ob.F_S0] + tables[0][fii, ob.F_S1])
                        events[ev, E_GROUP] = tables[0][fii, ob.F_GROUP]
                    else:
                        events[ev, E_SFEAT] = np.nan
                        events[ev, E_GROUP] = ng
                if ev >= 0:
                    events[ev, E_PEAK] = max(events[ev, E_PEAK], st[ci, k, ob.SLOT_FORCE])
                    events[ev, E_T1] = t
        if step % record_every == 0 and n_rec < rec.shape[0]:
            rec[n_rec, R_T] = t
            rec[n_rec, R_X] = y[Q_X]
            rec[n_rec, R_Y] = y[Q_Y]
            rec[n_rec, R_Z] = y[Q_Z]
            rec[n_rec, R_PHI] = y[Q_PHI]
            rec[n_rec, R_VX] = y[N_Q + Q_X]
            rec[n_rec, R_VY] = y[N_Q + Q_Y]
            rec[n_rec, R_VZ] = y[N_Q + Q_Z]
            rec[n_rec, R_SPIN] = y[N_Q + Q_TH]
            rec[n_rec, R_ZS] = y[Q_ZS]
            rec[n_rec, R_VZS] = y[N_Q + Q_ZS]
            for j in range(R_E, N_CH):
                rec[n_rec, j] = diag[j]
            n_rec += 1
        if step == n_steps:
            break
        vx = y[N_Q + Q_X]
        if par[P_STOP_REVERSE] != 0.0 and started and vx <= 0.0:
            stop_step = step
            reason = STOP_REVERSED
            break
        if vx > 0.0:
            started = True
        if y[Q_Z] < par[P_Z_FLOOR]:
            stop_step = step
            reason = STOP_FELL
            break
        if y[Q_X] > par[P_X_MAX]:
            stop_step = step
            reason = STOP_X_MAX
            break
        for j in range(n):
            yt[j] = y[j] + 0.5 * dt * k1[j]
        _deriv(yt, par, align, tables, cand, wheel_of, groups, False, st, s_guess, out, fl, gl, bpos, brot, bvel,
               bom, work, k2, scratch)
        for j in range(n):
            yt[j] = y[j] + 0.5 * dt * k2[j]
        _deriv(yt, par, align, tables, cand, wheel_of, groups, False, st, s_guess, out, fl, gl, bpos, brot, bvel,
               bom, work, k3, scratch)
        for j in range(n):
            yt[j] = y[j] + dt * k3[j]
        _deriv(yt, par, align, tables, cand, wheel_of, groups, False, st, s_guess, out, fl, gl, bpos, brot, bvel,
               bom, work, k4, scratch)
        for j in range(n):
            y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
        t += dt
    return n_rec, n_ev, stop_step, reason


# ============================================================================================
# Python drivers
# ============================================================================================

def _setup_track(obstacle_set: str, length: float, shift: float = 0.0, fasteners: bool = True):
    params = ob.load_obstacle_parameters(obstacle_set)
    track = load_track_parameters(params.track)
    structure = track.structure(0.0, length, shift=shift)
    obstacles = ob.track_obstacles(structure, track.rails.gauge, params, s_start=-5.0, s_end=length + 5.0,
                                   fasteners=fasteners)
    # straight level track from s = 0; before s = 0 it continues straight (alignment convention)
    align = Alignment([Tangent(length + 20.0)], rails=track.rails)
    return params, track, structure, obstacles, align


def run_wheelset(share: WheelsetShare, obstacles: ob.ObstacleSet, wheel: ob.WheelGeometry, *, align, speed: float,
                 lateral_shift: float, height: float, roll: float = 0.0, lateral_speed: float = 0.0,
                 duration: float = 1.0, dt: float = 1e-5, record_every: int = 10, wheels=("left", "right"),
                 roll_free: bool = True, stop_on_reverse: bool = False, x0: float = 0.0,
                 gravity: float = STANDARD_GRAVITY, sleeper_top_z: float | None = None,
                 max_events: int = 20000, x_max: float = np.inf) -> ObstacleRun:
    """Integrate a wheelset share over the obstacles.

    Parameters
    ----------
    share : WheelsetShare
    obstacles : ObstacleSet
    wheel : WheelGeometry
    align : Alignment
        Straight, level track (the share has no curving model).
    speed : float
        Initial forward speed [m/s]; the wheels start rolling at this speed
        on their flange-tip circle.
    lateral_shift : float
        Initial lateral position of the wheelset centre [m] (positive left).
    height : float
        Initial height of the wheelset centre above top of rail [m].
    roll : float
        Initial roll [rad] (positive lifts the left wheel).
    lateral_speed : float
        Initial lateral velocity [m/s].
    duration, dt : float
        Simulated time and step [s].
    record_every : int
        Steps between records.
    wheels : tuple of str
        Wheels with candidates (``("left",)`` for a single wheel).
    roll_free : bool
        False locks the roll (single-wheel cases).
    stop_on_reverse : bool
        Stop when the forward speed reaches zero (stopping runs).
    x0 : float
        Initial arc length [m].
    gravity : float
        [m/s^2].
    sleeper_top_z : float, optional
        Reference for the ``*_flange_above_sleeper_top_m`` channels (default the obstacles' sleeper top).
    max_events : int
        Impact events kept.
    x_max : float
        Stop when the wheelset passes this arc length [m].

    Returns
    -------
    ObstacleRun
    """
    _p.positive("dt", dt, "s")
    _p.positive("duration", duration, "s")
    if isinstance(record_every, bool) or not isinstance(record_every, (int, np.integer)) or record_every < 1:
        raise _p.ParameterError("record_every", record_every, "an integer >= 1")
    cands, wheel_of = [], []
    for w, side in enumerate(("left", "right")):
        if side not in wheels:
            continue
        yt = share.tape_circle_y if side == "left" else -share.tape_circle_y
        for c in ob.wheel_candidates(0, side, yt, share.r0, wheel):
            cands.append(c)
            wheel_of.append(w)
    cset = ob.CandidateSet(tuple(cands))
    g = float(gravity)
    ms = float(share.sprung_mass)
    k = float(share.suspension_stiffness)
    delta0 = ms * g / k if ms > 0.0 else 0.0
    d_ref = 1.0  # [m] sprung share 1 m above the wheelset centre at the static compression (any value works)
    par = np.zeros(N_PAR)
    par[P_MW], par[P_IXX], par[P_IYY], par[P_MS] = share.wheelset_mass, share.roll_inertia, share.spin_inertia, ms
    par[P_K], par[P_C], par[P_BS], par[P_G] = k, share.suspension_damping, share.suspension_semi_spacing, g
    par[P_ROLL_FREE] = 1.0 if roll_free else 0.0
    par[P_SPIN_FREE] = 1.0
    par[P_DELTA0], par[P_DREF] = delta0, d_ref
    par[P_STOP_REVERSE] = 1.0 if stop_on_reverse else 0.0
    par[P_Z_FLOOR] = -2.0
    par[P_SLEEPER_TOP] = obstacles.sleeper_top_z if sleeper_top_z is None else sleeper_top_z
    par[P_X_MAX] = x_max
    y0 = np.zeros(2 * N_Q)
    y0[Q_X], y0[Q_Y], y0[Q_Z], y0[Q_PHI] = x0, lateral_shift, height, roll
    y0[Q_ZS] = height + d_ref
    y0[N_Q + Q_X] = speed
    y0[N_Q + Q_Y] = lateral_speed
    y0[N_Q + Q_TH] = speed / (share.r0 + wheel.flange_height)
    n_steps = int(round(duration / dt))
    record_every = max(int(record_every), n_steps // _MAX_RECORDS + 1)
    rec = np.full((n_steps // record_every + 2, N_CH), np.nan)
    events = np.full((max_events, N_EV), np.nan)
    st = ob.new_contact_state(len(cset))
    s_guess = np.full(len(cset), float(x0))
    groups = np.array([obstacles.group_names.index(gname) if gname in obstacles.group_names else -1
                       for gname in ("sleeper", "fastener", "rail")] + [obstacles.n_groups], dtype=np.int64)
    n_rec, n_ev, stop_step, reason = _integrate(y0, par, align.tables, obstacles.tables, cset.table,
                                        np.array(wheel_of, dtype=np.int64), groups, float(dt), n_steps,
                                        int(record_every), rec, events, st, s_guess)
    traj = pd.DataFrame(rec[:n_rec], columns=list(CHANNELS))
    imp = pd.DataFrame(events[:n_ev], columns=list(EVENT_COLUMNS))
    imp["candidate"] = imp["candidate"].astype(int)
    imp["feature"] = imp["feature"].astype(int)
    names = cset.names
    gnames = obstacles.group_names + ("ballast",)
    imp["candidate_name"] = [names[i] for i in imp["candidate"]]
    imp["group_name"] = [gnames[int(gi)] for gi in imp["group"]]
    summary = {"steps": n_steps if stop_step < 0 else stop_step, "end": STOP_REASONS[reason],
               "stopped": reason == STOP_REVERSED, "dt_s": dt, "record_every": record_every}
    return ObstacleRun(traj, imp, summary)


def impact_spacing(run: ObstacleRun, candidate: str, group: str = "sleeper", s_min: float = -np.inf) -> np.ndarray:
    """Distances [m] between consecutive first touches of ``candidate`` on features of ``group`` beyond s_min."""
    imp = run.impacts
    sel = imp[(imp["candidate_name"] == candidate) & (imp["group_name"] == group) & (imp["s_contact_m"] >= s_min)]
    return np.diff(np.sort(sel["s_contact_m"].to_numpy()))


def bounce_over_sleepers(speed_kmh: float = 200.0, lateral_shift: float = 0.25, drop_height: float | None = None,
                         distance: float = 30.0, dt: float = 1e-5, record_every: int = 5,
                         share: str = "x2000_power_car", ballast: bool = True) -> ObstacleRun:
    """A derailed X2000 power-car wheelset dropped onto the sleepers, running on at constant initial speed.

    The wheelset starts with its flange tips level with the top of rail
    (the height it leaves the rail at) displaced ``lateral_shift`` to the
    left, so that with the default 0.25 m the left wheel lands outside the
    left rail and the right wheel inside the gauge, both on the sleeper
    tops clear of the fastenings (the "relatively safe sleeper surface" of
    the KTH paper, sec. 3.4.3). No traction, no brakes: the wheels spin freely.

    Parameters
    ----------
    speed_kmh : float
        Initial speed [km/h] (KTH: 200).
    lateral_shift : float
        Wheelset lateral position [m].
    drop_height : float, optional
        Flange-tip height above the sleeper top at the start [m]; default the
        rail height (top of rail minus sleeper top).
    distance : float
        Track length run [m] (sets the duration at the initial speed).
    dt : float
        Step [s].
    record_every : int
    share : str
        Wheelset share (``data/obstacles/demo_vehicles.toml``).
    ballast : bool
        Include the ballast (KTH: none).

    Returns
    -------
    ObstacleRun
        ``summary`` holds the median spacing of the sleeper impacts of the
        left flange [m], the largest impact force [N] and the speed lost.

    References
    ----------
    Brabie & Andersson (2009), sec. 3.1 and Fig. 7.
    """
    v = _p.positive("speed_kmh", speed_kmh, "km/h") / 3.6
    sh = load_wheelset_share(share)
    params, track, structure, obstacles, align = _setup_track(sh.obstacles, distance + 10.0)
    if not ballast:
        obstacles = ob.ObstacleSet(obstacles.features, None, obstacles.sleeper_positions, obstacles.sleeper_length,
                                   obstacles.sleeper_width, obstacles.sleeper_top_z, obstacles.description)
    top = obstacles.sleeper_top_z
    hz0 = -top if drop_height is None else _p.non_negative("drop_height", drop_height, "m")
    outer = sh.r0 + params.wheel.flange_height
    height = top + hz0 + outer
    run = run_wheelset(sh, obstacles, params.wheel, align=align, speed=v, lateral_shift=lateral_shift, height=height,
                       duration=distance / v, dt=dt, record_every=record_every)
    traj = run.trajectory
    spacing = impact_spacing(run, "left_flange", "sleeper", s_min=5.0)
    imp = run.impacts
    sl = imp[imp["group_name"] == "sleeper"]
    summary = dict(run.summary)
    summary.update({
        "speed_initial_m_per_s": v, "speed_final_m_per_s": float(traj["vx_m_per_s"].iloc[-1]),
        "sleeper_spacing_m": track.sleeper.spacing,
        "median_impact_spacing_left_flange_m": float(np.median(spacing)) if spacing.size else np.nan,
        "n_sleeper_impacts": int(len(sl)),
        "peak_sleeper_force_N": float(sl["peak_force_N"].max()) if len(sl) else 0.0,
        "first_impact_peak_force_N": float(sl.sort_values("t_start_s")["peak_force_N"].iloc[0]) if len(sl) else 0.0,
        "mean_sleeper_impact_force_N": float(sl["peak_force_N"].mean()) if len(sl) else 0.0,
        "max_flange_dip_below_sleeper_top_m": float(-min(traj["left_flange_above_sleeper_top_m"].min(),
                                                         traj["right_flange_above_sleeper_top_m"].min())),
    })
    return ObstacleRun(traj, imp, summary)


def wagon_stopping(speed_kmh: float = 40.0, cases=("c80_tare", "c80_laden"), lateral_shift: float = 0.25,
                   max_distance: float = 200.0, dt: float = 1e-5, record_every: int = 50) -> pd.DataFrame:
    """Deceleration and stopping distance of a derailed C80 wheelset share, tare and laden.

    Each case starts with the wheels just settled on the sleepers (flange tips
    at the sleeper top, suspension at static compression) at
    ``speed_kmh``, free-rolling, and runs until the forward speed reaches
    zero. Mean deceleration = v0^2 / (2 d).

    Parameters
    ----------
    speed_kmh : float
        Initial speed [km/h].
    cases : sequence of str
        Wheelset shares.
    lateral_shift : float
        Wheelset lateral position [m] (0.25: both wheels on the sleepers, clear of the fastenings).
    max_distance : float
        Run cut-off [m].
    dt : float
        Step [s].

    Returns
    -------
    pandas.DataFrame
        One row per case: ``case``, ``total_mass_kg``, ``speed_initial_m_per_s``,
        ``stopping_distance_m``, ``stopping_time_s``, ``mean_deceleration_m_per_s2``,
        ``mean_deceleration_g``, ``peak_sleeper_force_N``, ``mean_ballast_sinkage_m``, ``stopped``.

    Notes
    -----
    Two regimes. At low speed the wheels follow the sleeper profile (the
    rebound after an edge impact flies ``2 e v^2 alpha / a`` -- alpha the tilt
    of the edge normal, a the wheelset's downward acceleration under its
    share -- less than a crib); the edge-impact losses are then limited by the
    unsprung mass, the same for tare and laden, and the laden share runs
    farther (up to the mass ratio). At higher speed the lightly loaded tare
    wheelset bounces over several sleepers between impacts and runs farther
    than the laden one, whose suspension load keeps it in every crib. In
    the bouncing regime the distance is sensitive to small changes (the
    bounce pattern is chaotic): a few per cent between time steps.

    References
    ----------
    Santelia et al. (ETR500 paper, ref. 17, validation against derailed freight wagon tests, tare and laden).
    """
    v = _p.positive("speed_kmh", speed_kmh, "km/h") / 3.6
    _p.positive("max_distance", max_distance, "m")
    rows, runs = [], {}
    for case in cases:
        sh = load_wheelset_share(case)
        params, track, structure, obstacles, align = _setup_track(sh.obstacles, max_distance + 10.0)
        outer = sh.r0 + params.wheel.flange_height
        height = obstacles.sleeper_top_z + outer
        # a body that stops within max_distance at non-increasing speed needs at most 2 max_distance / v0
        # (equality for constant deceleration); 1.5 x that as margin, and stop at max_distance regardless
        run = run_wheelset(sh, obstacles, params.wheel, align=align, speed=v, lateral_shift=lateral_shift,
                           height=height, duration=3.0 * max_distance / v, dt=dt, record_every=record_every,
                           stop_on_reverse=True, x_max=max_distance)
        tr = run.trajectory
        d = float(tr["x_m"].max())
        t_stop = float(tr["t_s"].iloc[-1])
        imp = run.impacts
        sl = imp[imp["group_name"] == "sleeper"]
        rows.append({"case": case, "total_mass_kg": sh.total_mass, "speed_initial_m_per_s": v,
                     "stopping_distance_m": d, "stopping_time_s": t_stop,
                     "mean_deceleration_m_per_s2": v * v / (2.0 * d), "mean_deceleration_g": v * v / (2.0 * d) /
                     STANDARD_GRAVITY, "peak_sleeper_force_N": float(sl["peak_force_N"].max()) if len(sl) else 0.0,
                     "mean_ballast_sinkage_m": float(np.mean(np.maximum(tr["left_sinkage_m"], tr["right_sinkage_m"]))),
                     "stopped": bool(run.summary["stopped"])})
        runs[case] = run
    df = pd.DataFrame(rows)
    df.attrs["runs"] = runs
    return df


def wheel_off_rail(speed_kmh: float = 200.0, lateral_speed: float = 1.0, share: str = "x2000_power_car",
                   duration: float = 0.3, dt: float = 1e-5, record_every: int = 1,
                   fasteners: bool = False) -> ObstacleRun:
    """One wheel riding on its flange on the rail top slides off to the field side and lands on the sleepers.

    The left wheel alone, with half the wheelset share (:meth:`WheelsetShare.half`)
    and the roll locked, starts with its flange tip on the crown of the left
    rail at its static deflection and moves outward at ``lateral_speed``; the
    rail contact gives way over the rounded corner (R13) and the wheel falls
    onto the next obstacle. Without fasteners (the KTH tangent-track case,
    sec. 3.2: "the rail fasteners are not considered") that is a sleeper.

    Parameters
    ----------
    speed_kmh : float
        Forward speed [km/h].
    lateral_speed : float
        Outward lateral speed [m/s], > 0.
    share : str
    duration, dt : float
        [s].
    record_every : int
    fasteners : bool
        Include the fastening envelopes.

    Returns
    -------
    ObstacleRun
        ``summary``: ``t_handover_end_s`` (first touch of anything but the
        rail), ``peak_force_handover_N`` (largest total contact force on the
        wheel until then), ``largest_force_step_handover_N`` (largest change
        of the total force between records until then),
        ``first_impact_peak_force_N`` (peak normal force of that first touch),
        ``static_wheel_load_N``.
    """
    v = _p.positive("speed_kmh", speed_kmh, "km/h") / 3.6
    vy = _p.positive("lateral_speed", lateral_speed, "m/s")
    sh = load_wheelset_share(share).half()
    params, track, structure, obstacles, align = _setup_track(sh.obstacles, v * duration + 10.0,
                                                              fasteners=fasteners)
    wheel = params.wheel
    # flange tip centred over the left rail crown, resting on the rail with its static deflection
    y_rail = 0.5 * track.rails.gauge + 0.5 * params.rail_head.width
    y_tip = sh.tape_circle_y - wheel.flange_tip_offset
    shift = y_rail - y_tip
    load = sh.total_mass * STANDARD_GRAVITY
    height = -params.rail_head.top_below_rail_top + sh.r0 + wheel.flange_height - load / params.rail_law.K
    run = run_wheelset(sh, obstacles, wheel, align=align, speed=v, lateral_shift=shift, height=height,
                       lateral_speed=vy, duration=duration, dt=dt, record_every=record_every, wheels=("left",),
                       roll_free=False)
    tr = run.trajectory
    ftot = np.sqrt(tr["left_force_x_N"] ** 2 + tr["left_force_y_N"] ** 2 + tr["left_force_z_N"] ** 2).to_numpy()
    imp = run.impacts
    other = imp[imp["group_name"] != "rail"].sort_values("t_start_s")
    t_end = float(other["t_start_s"].iloc[0]) if len(other) else np.inf
    window = tr["t_s"].to_numpy() < t_end
    steps = np.abs(np.diff(ftot[window])) if window.sum() > 1 else np.zeros(1)
    summary = dict(run.summary)
    summary.update({
        "lateral_shift_start_m": shift, "t_handover_end_s": t_end,
        "first_obstacle_group": str(other["group_name"].iloc[0]) if len(other) else "",
        "peak_force_handover_N": float(ftot[window].max()),
        "largest_force_step_handover_N": float(steps.max()),
        "first_impact_peak_force_N": float(other["peak_force_N"].iloc[0]) if len(other) else 0.0,
        "static_wheel_load_N": load,
    })
    return ObstacleRun(tr, imp, summary)


def drop_on_sleeper(law: ob.ContactLaw | None = None, mass: float = 500.0, impact_speed: float = 2.0,
                    gravity: float = 0.0, dt: float = 2e-6, duration: float = 0.02, rounding: float = 0.0,
                    obstacle_set: str = "x2000_guidance") -> ObstacleRun:
    """A point mass dropped on the top face of one sleeper (translation only).

    The point (a candidate of radius 0 and ``rounding``) starts just above
    the sleeper top at ``impact_speed`` downward; with ``gravity = 0`` it is
    the situation of :func:`workbench.contact.impact.drop_test`.

    Parameters
    ----------
    law : ContactLaw, optional
        Law of the sleeper (default: the set's sleeper law).
    mass : float
        [kg].
    impact_speed : float
        [m/s], > 0.
    gravity : float
        [m/s^2].
    dt, duration : float
        [s].
    rounding : float
        Candidate rounding [m].
    obstacle_set : str

    Returns
    -------
    ObstacleRun
        ``summary["restitution"]``: rebound / impact speed.
    """
    m = _p.positive("mass", mass, "kg")
    v0 = _p.positive("impact_speed", impact_speed, "m/s")
    params = ob.load_obstacle_parameters(obstacle_set)
    track = load_track_parameters(params.track)
    sl = track.sleeper
    law = params.sleeper_law if law is None else law
    top = -sl.top_below_rail_top
    box = ob.BoxFeature(-0.5 * sl.width, 0.5 * sl.width, -0.5 * sl.length, 0.5 * sl.length, top - 0.2, top, law,
                        0.0, "sleeper", 0)
    obstacles = ob.ObstacleSet((box,), None, np.array([0.0]), sl.length, sl.width, top)
    cset = ob.CandidateSet((ob.ContactCandidate(0, (0.0, 0.0, 0.0), rounding=rounding, ballast=False,
                                                name="point"),))
    par = np.zeros(N_PAR)
    par[P_MW], par[P_IXX], par[P_IYY] = m, 1.0, 1.0
    par[P_G] = float(gravity)
    par[P_Z_FLOOR] = -10.0
    par[P_SLEEPER_TOP] = top
    par[P_X_MAX] = np.inf
    y0 = np.zeros(2 * N_Q)
    y0[Q_Z] = top + rounding + 1e-9
    y0[N_Q + Q_Z] = -v0
    # the point falls at s = 0, the sleeper centre, at the start of a straight 20 m alignment
    align = Alignment([Tangent(20.0)])
    n_steps = int(round(duration / dt))
    rec = np.full((n_steps + 2, N_CH), np.nan)
    events = np.full((100, N_EV), np.nan)
    st = ob.new_contact_state(1)
    _integrate(y0, par, align.tables, obstacles.tables, cset.table, np.zeros(1, dtype=np.int64),
               np.array([0, -1, -1, 1], dtype=np.int64), float(dt), n_steps, 1, rec, events, st, np.zeros(1))
    tr = pd.DataFrame(rec[:n_steps + 1], columns=list(CHANNELS))
    vz = tr["vz_m_per_s"].to_numpy()
    pen = tr["max_penetration_m"].to_numpy()
    in_contact = pen > 0.0
    after = np.flatnonzero(in_contact)
    v_out = float(vz[after.max() + 1]) if after.size and after.max() + 1 < vz.size else np.nan
    fz = tr["sleeper_force_z_N"].to_numpy()
    summary = {"restitution": v_out / v0, "max_force_N": float(np.nanmax(fz)),
               "max_penetration_m": float(np.nanmax(pen)),
               "contact_time_s": float(in_contact.sum() * dt)}
    return ObstacleRun(tr, pd.DataFrame(events[:0], columns=list(EVENT_COLUMNS)), summary)
