"""Compiled integrators over the flat System: fixed-step RK4 and adaptive Dormand-Prince 5(4).

Both drivers run the whole simulation inside one compiled function: no
Python per step; the scratch is allocated once per run by the caller (the
hot path is compiled without Numba's runtime, see :mod:`._jit`).

Output sampling
---------------
DOPRI5 (``dense``, the default): the steps are set by accuracy alone and
land only on time events and ``t_end``; the channels at the output times
inside an accepted step come from its continuous extension of order 4
(Hairer's ``contd5``, from the step's own stages), each sample state
evaluated once with a second scratch for its element outputs and energies
(:func:`_dense_samples`). Landing on every 1 kHz sample instead added 26-64 %
steps, and each landing cut the step the controller had proposed.
``landing`` (and RK4 always): a step is shortened to end exactly on the next
output time, time event or ``t_end``, so every output sample is a computed
state and its element forces come from the right-hand-side evaluation at
that very state: the first-same-as-last stage of DOPRI5, and for RK4 the
evaluation at the step end, which is reused as the next step's first stage
(4 evaluations per step either way). After a shortened step the step-size
controller continues from the un-shortened proposal.

Dormand-Prince 5(4)
-------------------
Coefficients of Dormand & Prince (1980), J. Comput. Appl. Math. 6:19-26
(Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed. 1993, table II.5.2),
local extrapolation (the 5th-order solution is kept). Error norm
``sqrt(mean((err_i / (atol_i + rtol_i max(|y_i|, |y_new_i|)))^2))`` over the body
and internal states (not the energy accumulators), with a tolerance pair per
state kind (``run``'s ``rtol`` and ``atol``); the step is accepted for norm <= 1. PI step control as in Hairer's DOPRI5 (beta = 0.04, safety 0.9,
step ratio in [0.2, 10]); no increase right after a rejection. A step that
would fall below ``h_min`` stops the run (step-size collapse).

Quaternion drift
----------------
The exact flow keeps |q| = 1; the discrete one does not. Every body's
quaternion is renormalised after each step (for DOPRI5 before the last
stage, so the first-same-as-last evaluation is at the normalised state).
Within a step the stages use R(q / |q|), which is exactly orthogonal.

Events
------
A time event ends a step (landing). A position event (a body's x, or its
projected track arc length s, passing a value in a stated direction) is
detected at the end of an accepted step; its crossing time is located by
cubic Hermite interpolation of the body position over the step (positions
and velocities at both ends, error O(h^4)) and root finding, and the step is
redone to end at that time, where the event fires. An output event (an
element output, e.g. a coupler force, passing a value) is checked the same
way on the outputs of the evaluation at the step end; with no interpolant of
the outputs its crossing is located linearly between the step ends (time
error O(h^2)). Firing writes a value
into the flat float buffer (an element's ``active`` flag or any parameter;
an event with action "record" writes nothing and only keeps its time);
the derivative is then re-evaluated. The elastic energy that disappears with
the change (a stretched spring switched off) is booked as ``event_energy``
so the balance still closes. A sample at an event time shows the state just
before the event.

Why no semi-implicit method
---------------------------
Measured on the vehicle-sized benchmark System (benchmarks/bench_engine_core.py:
7 bodies, 62 elements, 107 integrated states, 4 us per right-hand side):
DOPRI5 at rtol 1e-6 takes 0.48 ms steps on average while the explicit
stability limit set by the largest Jacobian eigenvalue (341 1/s) is about
10 ms, so the steps are limited by accuracy, not stability. A semi-implicit
method pays off only when it can take much longer steps than the explicit
stability limit allows; at equal accuracy its steps are no longer than
DOPRI5's, and each costs more: a 4th-order Rosenbrock step is 6 evaluations
plus 6 back-substitutions (>= 64 us with the Jacobian reused) against 24 us
for DOPRI5, and a fresh finite-difference Jacobian plus LU adds about 0.5 ms.
Wheel-rail contact stiffness (~1e9 N/m on a 1.5 t wheelset: ~4 ms limit)
does not change this; a very soft creep regime (speed near zero) might.
Flexible track comes close (measured 2026-12-24, environment.md "Speed"):
the track blocks' vertical and roll mode on the Hertz contact
(-440 +- 2660i 1/s) against 0.75 ms steps at the default tolerances gives
h |lambda| = 2.0, where DOPRI5's stability along that ray ends at 2.9. A
semi-implicit step on the block states alone would be the way past it.

Divergence
----------
The run stops, with the channels computed so far, on a non-finite state or
error estimate (NaN), on a kinetic energy above ``energy_factor`` times the
reference energy (initial kinetic + elastic energy + every body lifted by
1 m), or on a step-size collapse below ``h_min`` (DOPRI5).
"""

from __future__ import annotations

import math

import numpy as np

from ..kernels import get as _kernel
from ..track.alignment import track_project
from ._jit import hot
from .layout import (A_ELASTIC, B_INERTIA, B_MASS, BODY_STATES, EV_BODY, EV_DIRECTION, EV_FIRED, EV_KIND, EV_LAST,
                     EV_TARGET, EV_TIME, EV_TRIGGER, EV_VALUE, EVENT_OUTPUT, EVENT_TIME, EVENT_X, K_TS, Q_OFF, R_OFF,
                     TRACK_WINDOW, V_OFF, W_OFF)
from .generated.dispatch import accepted_step
from .rhs import rhs

_euler = _kernel("quaternion_euler_angles").function

STATUS_OK, STATUS_NAN, STATUS_ENERGY, STATUS_STEP = 0, 1, 2, 3
STATUS_TEXT = {STATUS_NAN: "non-finite state (NaN or inf)",
               STATUS_ENERGY: "runaway energy",
               STATUS_STEP: "step-size collapse below h_min"}
# stats array: status, accepted steps, rejected steps, rhs evaluations, rows written
ST_STATUS, ST_STEPS, ST_REJECTED, ST_RHS, ST_ROWS = range(5)
# info array: time of stop [s], last step [s], event energy [J], reference energy [J], energy balance at t = 0
# [J], largest drift of the balance at the accepted step ends [J]
IN_TIME, IN_H, IN_EVENT_ENERGY, IN_E_REF, IN_BALANCE0, IN_BALANCE_ERR = range(6)
N_INFO = 6
N_ENERGY_CHANNELS = 7
BODY_CHANNELS = 12
N_SCRATCH = 11  # integrator scratch rows: 7 stages, the stage state, the new state, a sample and its rate

# Dormand-Prince 5(4) tableau
C2, C3, C4, C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
A71, A73, A74, A75, A76 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
E1, E3, E4, E5, E6, E7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0,
                          -1.0 / 40.0)
# continuous extension of order 4 (Hairer, Norsett & Wanner, Solving ODEs I, sec. II.6; Hairer's dopri5.f)
D1, D3, D4, D5, D6, D7 = (-12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0,
                          -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
                          -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0)
BETA = 0.04
EXPO1 = 0.2 - 0.75 * BETA
SAFE = 0.9
FAC_MIN = 0.2    # smallest step ratio after a rejection or an accepted step
FAC_MAX = 10.0   # largest step ratio
# a step that would end within 1e-9 of its length before a landing time is stretched onto it,
# so that round-off in t never leaves a sliver step of ~1e-19 s behind
LANDING_SLACK = 1.0 + 1e-9


# ----------------------------------------------------------------------------------------- energies and output
@hot
def kinetic_energy(S, y):
    """Translational + rotational kinetic energy of all bodies [J]."""
    ke = 0.0
    for b in range(S.n_bodies):
        o = BODY_STATES * b
        m = S.body[b, B_MASS]
        vx = y[o + V_OFF]
        vy = y[o + V_OFF + 1]
        vz = y[o + V_OFF + 2]
        wx = y[o + W_OFF]
        wy = y[o + W_OFF + 1]
        wz = y[o + W_OFF + 2]
        i = S.body
        j = B_INERTIA  # Ixx Iyy Izz Ixy Ixz Iyz
        lx = i[b, j] * wx + i[b, j + 3] * wy + i[b, j + 4] * wz
        ly = i[b, j + 3] * wx + i[b, j + 1] * wy + i[b, j + 5] * wz
        lz = i[b, j + 4] * wx + i[b, j + 5] * wy + i[b, j + 2] * wz
        ke += 0.5 * m * (vx * vx + vy * vy + vz * vz) + 0.5 * (wx * lx + wy * ly + wz * lz)
    return ke


@hot
def gravity_energy(S, y):
    """Potential energy of gravity, -sum m g . r [J] (zero at the global origin)."""
    pe = 0.0
    for b in range(S.n_bodies):
        o = BODY_STATES * b
        pe -= S.body[b, B_MASS] * (S.gravity[0] * y[o] + S.gravity[1] * y[o + 1] + S.gravity[2] * y[o + 2])
    return pe


@hot
def energy_balance(S, W, y, event_energy):
    """kinetic + gravity + elastic + dissipated - support work + event energy [J] (the last evaluation at y)."""
    return (kinetic_energy(S, y) + gravity_energy(S, y) + W.acc[A_ELASTIC] + y[S.i_diss] - y[S.i_work]
            + event_energy)


@hot
def _track_balance(S, W, y, info):
    """Largest drift of the energy balance at computed (accepted) states, independent of output sampling."""
    err = abs(energy_balance(S, W, y, info[IN_EVENT_ENERGY]) - info[IN_BALANCE0])
    if err > info[IN_BALANCE_ERR] or not math.isfinite(err):
        info[IN_BALANCE_ERR] = err


@hot
def sample(S, W, y, t, event_energy, row, chan):
    """Write one output row: time, body channels, element outputs, energies (from the last evaluation at y)."""
    chan[row, 0] = t
    col = 1
    for b in range(S.n_bodies):
        o = BODY_STATES * b
        for k in range(3):
            chan[row, col + k] = y[o + R_OFF + k]
        yaw, pitch, roll = _euler(y[o + Q_OFF], y[o + Q_OFF + 1], y[o + Q_OFF + 2], y[o + Q_OFF + 3])
        chan[row, col + 3] = yaw
        chan[row, col + 4] = pitch
        chan[row, col + 5] = roll
        for k in range(3):
            chan[row, col + 6 + k] = y[o + V_OFF + k]
            chan[row, col + 9 + k] = y[o + W_OFF + k]
        col += BODY_CHANNELS
    n_eout = chan.shape[1] - col - N_ENERGY_CHANNELS
    for k in range(n_eout):
        chan[row, col + k] = W.eout[k]
    col += n_eout
    ke = kinetic_energy(S, y)
    pe = gravity_energy(S, y)
    el = W.acc[A_ELASTIC]
    diss = y[S.i_diss]
    work = y[S.i_work]
    chan[row, col] = ke
    chan[row, col + 1] = pe
    chan[row, col + 2] = el
    chan[row, col + 3] = diss
    chan[row, col + 4] = work
    chan[row, col + 5] = event_energy
    chan[row, col + 6] = ke + pe + el + diss - work + event_energy


@hot
def normalise_quaternions(S, y):
    for b in range(S.n_bodies):
        o = BODY_STATES * b + Q_OFF
        n = math.sqrt(y[o] * y[o] + y[o + 1] * y[o + 1] + y[o + 2] * y[o + 2] + y[o + 3] * y[o + 3])
        for k in range(4):
            y[o + k] /= n


@hot
def _copy(dst, src):
    for k in range(dst.size):
        dst[k] = src[k]


@hot
def all_finite(y):
    for k in range(y.size):
        if not math.isfinite(y[k]):
            return False
    return True


# ----------------------------------------------------------------------------------------------------- events
@hot
def next_time_event(S, t):
    """Earliest unfired time event after t [s] (inf if none)."""
    best = np.inf
    for e in range(S.ev_i.shape[0]):
        if S.ev_i[e, EV_KIND] == EVENT_TIME and S.ev_i[e, EV_FIRED] == 0:
            te = S.ev_f[e, EV_TRIGGER]
            if te > t and te < best:
                best = te
    return best


@hot
def _trigger_quantity(S, W, e, y):
    """Current x [m] or projected s [m] of the event's body, or the element output of an output event
    (s and outputs from the last evaluation at y)."""
    b = S.ev_i[e, EV_BODY]
    kind = S.ev_i[e, EV_KIND]
    if kind == EVENT_OUTPUT:
        return W.eout[b]  # output events: EV_BODY is the flat output index
    if kind == EVENT_X:
        return y[BODY_STATES * b]
    return W.kin[b, K_TS]


@hot
def _crossed(direction, old, new, value):
    if direction >= 0 and old < value <= new:
        return True
    if direction <= 0 and old > value >= new:
        return True
    return False


@hot
def _hermite(p0, v0, p1, v1, h, th):
    h00 = (1.0 + 2.0 * th) * (1.0 - th) * (1.0 - th)
    h10 = th * (1.0 - th) * (1.0 - th)
    h01 = th * th * (3.0 - 2.0 * th)
    h11 = th * th * (th - 1.0)
    return h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1


@hot
def _interpolated_quantity(S, e, y0, y1, h, th, s_guess):
    b = S.ev_i[e, EV_BODY]
    o = BODY_STATES * b
    x = _hermite(y0[o], y0[o + V_OFF], y1[o], y1[o + V_OFF], h, th)
    if S.ev_i[e, EV_KIND] == EVENT_X:
        return x
    yy = _hermite(y0[o + 1], y0[o + V_OFF + 1], y1[o + 1], y1[o + V_OFF + 1], h, th)
    s, _d, _status = track_project(S.track, x, yy, s_guess, TRACK_WINDOW)
    return s


@hot
def locate_position_event(S, W, y0, y1, h):
    """Earliest crossing in the step (y0 -> y1, length h): (event index, theta in (0, 1]) or (-1, 1)."""
    best_e = -1
    best_th = 2.0
    for e in range(S.ev_i.shape[0]):
        kind = S.ev_i[e, EV_KIND]
        if kind == EVENT_TIME or S.ev_i[e, EV_FIRED] != 0:
            continue
        old = S.ev_f[e, EV_LAST]
        new = _trigger_quantity(S, W, e, y1)
        value = S.ev_f[e, EV_TRIGGER]
        if not _crossed(S.ev_i[e, EV_DIRECTION], old, new, value):
            continue
        if kind == EVENT_OUTPUT:
            # no interpolant of the outputs: linear in theta between the step ends (crossing time error O(h^2))
            th = (value - old) / (new - old)
            if th < best_th:
                best_th = th
                best_e = e
            continue
        # Illinois regula falsi on g(theta) = quantity(theta) - value, bracket [0, 1]
        a = 0.0
        b = 1.0
        ga = old - value
        gb = new - value
        side = 0
        th = 1.0
        for _ in range(60):
            th = (a * gb - b * ga) / (gb - ga)
            g = _interpolated_quantity(S, e, y0, y1, h, th, old) - value
            if g == 0.0 or b - a < 1e-13:
                break
            if (g > 0.0) == (gb > 0.0):
                b = th
                gb = g
                if side == 1:
                    ga *= 0.5
                side = 1
            else:
                a = th
                ga = g
                if side == -1:
                    gb *= 0.5
                side = -1
        if th < best_th:
            best_th = th
            best_e = e
    if best_e < 0:
        return -1, 1.0
    return best_e, best_th


@hot
def remember_trigger_quantities(S, W, y):
    for e in range(S.ev_i.shape[0]):
        if S.ev_i[e, EV_KIND] != EVENT_TIME:
            S.ev_f[e, EV_LAST] = _trigger_quantity(S, W, e, y)


@hot
def _crossed_at_landing(S, W, e, y, pending):
    """Whether position/output event e also crossed its value at the state y the step landed on.

    A step shortened to land on the crossing of the pending event leaves another event with the
    same trigger value (two elements switched at one s, say) within round-off of its value; its
    remembered quantity would be reset to the landing value and the crossing lost. Such events
    fire together with the pending one.
    """
    if pending < 0 or S.ev_i[e, EV_KIND] == EVENT_TIME:
        return False
    value = S.ev_f[e, EV_TRIGGER]
    new = _trigger_quantity(S, W, e, y)
    old = S.ev_f[e, EV_LAST]
    if _crossed(S.ev_i[e, EV_DIRECTION], old, new, value):
        return True
    # landed within round-off short of the value, moving toward it
    tol = 1e-9 * (1.0 + abs(value))
    direction = S.ev_i[e, EV_DIRECTION]
    if abs(new - value) <= tol and new != old:
        return direction == 0 or (direction > 0) == (new > old)
    return False


@hot
def fire_events(S, W, t, y, pending):
    """Fire the time events due at t, the pending position event and any event that crossed with it;
    number fired."""
    fired = 0
    for e in range(S.ev_i.shape[0]):
        if S.ev_i[e, EV_FIRED] != 0:
            continue
        due = (e == pending or (S.ev_i[e, EV_KIND] == EVENT_TIME and S.ev_f[e, EV_TRIGGER] <= t)
               or _crossed_at_landing(S, W, e, y, pending))
        if due:
            if S.ev_i[e, EV_TARGET] >= 0:  # -1: an event that only records its time
                S.fbuf[S.ev_i[e, EV_TARGET]] = S.ev_f[e, EV_VALUE]
            S.ev_i[e, EV_FIRED] = 1
            S.ev_f[e, EV_TIME] = t
            fired += 1
    return fired


@hot
def _after_events(S, W, t, y, f, info):
    """Re-evaluate after events fired; book the elastic energy removed by them."""
    before = W.acc[A_ELASTIC]
    rhs(t, y, f, S, W)
    info[IN_EVENT_ENERGY] += before - W.acc[A_ELASTIC]


# ------------------------------------------------------------------------------------------------ the drivers
@hot
def _start(S, W, y, f, out_t, chan, stats, info):
    """First evaluation, events due at t = 0, first sample; returns the next output row."""
    rhs(0.0, y, f, S, W)
    stats[ST_RHS] += 1
    accepted_step(S, W)  # element hooks (obstacle impact velocities): written at accepted states only
    if fire_events(S, W, 0.0, y, -1) > 0:
        _after_events(S, W, 0.0, y, f, info)
        stats[ST_RHS] += 1
    remember_trigger_quantities(S, W, y)
    info[IN_BALANCE0] = energy_balance(S, W, y, info[IN_EVENT_ENERGY])
    row = 0
    if out_t.size > 0 and out_t[0] <= 0.0:
        sample(S, W, y, 0.0, info[IN_EVENT_ENERGY], 0, chan)
        row = 1
    stats[ST_ROWS] = row
    return row


@hot
def _stop_time(S, t, t_end, out_t, row, land):
    t_stop = t_end
    if land and row < out_t.size and out_t[row] < t_stop:
        t_stop = out_t[row]
    te = next_time_event(S, t)
    if te < t_stop:
        t_stop = te
    return t_stop


@hot
def _diverged(S, y, energy_factor, info):
    if not all_finite(y):
        return STATUS_NAN
    if kinetic_energy(S, y) > energy_factor * info[IN_E_REF]:
        return STATUS_ENERGY
    return STATUS_OK


@hot
def _finish_step(S, W, t, y, f, out_t, chan, row, pending, stats, info, land):
    """Sample (before events; when steps land on the outputs), fire events, re-evaluate; the next output row."""
    accepted_step(S, W)  # element hooks; the last evaluation was at the accepted state y (kin holds it)
    _track_balance(S, W, y, info)
    if land and row < out_t.size and t == out_t[row]:
        sample(S, W, y, t, info[IN_EVENT_ENERGY], row, chan)
        row += 1
        stats[ST_ROWS] = row
    if fire_events(S, W, t, y, pending) > 0:
        _after_events(S, W, t, y, f, info)
        stats[ST_RHS] += 1
    remember_trigger_quantities(S, W, y)
    return row


@hot
def integrate_rk4(S, W, y, t_end, dt, out_t, chan, energy_factor, stats, info, y_fail, scratch):
    """Classical RK4 with fixed step dt [s] (shortened to land on outputs and time events).

    ``y`` holds the initial state and receives the final one. ``stats`` and
    ``info`` are filled as described by the ST_* and IN_* indices;
    ``scratch`` is an (N_SCRATCH, n) array allocated by the caller.
    """
    n = y.size
    K = scratch
    yt = scratch[7]
    ynew = scratch[8]
    t = 0.0
    row = _start(S, W, y, K[0], out_t, chan, stats, info)
    forced_h = 0.0
    pending = -1
    while t < t_end:
        t_stop = _stop_time(S, t, t_end, out_t, row, True)
        h = dt
        if forced_h > 0.0:
            h = forced_h
        landing = False
        if t + h * LANDING_SLACK >= t_stop:
            h = t_stop - t
            landing = True
        for k in range(n):
            yt[k] = y[k] + 0.5 * h * K[0, k]
        rhs(t + 0.5 * h, yt, K[1], S, W)
        for k in range(n):
            yt[k] = y[k] + 0.5 * h * K[1, k]
        rhs(t + 0.5 * h, yt, K[2], S, W)
        for k in range(n):
            yt[k] = y[k] + h * K[2, k]
        rhs(t + h, yt, K[3], S, W)
        for k in range(n):
            ynew[k] = y[k] + h / 6.0 * (K[0, k] + 2.0 * K[1, k] + 2.0 * K[2, k] + K[3, k])
        normalise_quaternions(S, ynew)
        t_new = t_stop if landing else t + h
        rhs(t_new, ynew, K[4], S, W)
        stats[ST_RHS] += 4
        if forced_h == 0.0 and S.ev_i.shape[0] > 0:
            e, th = locate_position_event(S, W, y, ynew, h)
            if e >= 0 and th < 1.0 - 1e-12:
                forced_h = th * h
                pending = e
                continue
            pending = e
        if forced_h > 0.0 and h < forced_h:
            pending = -1  # the step was cut short of the crossing (landing): locate it again next step
        forced_h = 0.0
        status = _diverged(S, ynew, energy_factor, info)
        if status != STATUS_OK:
            _copy(y_fail, ynew)
            stats[ST_STATUS] = status
            info[IN_TIME] = t_new
            info[IN_H] = h
            return
        t = t_new
        _copy(y, ynew)
        _copy(K[0], K[4])
        stats[ST_STEPS] += 1
        info[IN_H] = h
        row = _finish_step(S, W, t, y, K[0], out_t, chan, row, pending, stats, info, True)
        pending = -1
    info[IN_TIME] = t


@hot
def _dense_samples(S, Ws, y, ynew, K, h, t, t_new, out_t, chan, row, stats, info, ys, fs):
    """Channel rows at the output times in (t, t_new] of an accepted DOPRI5 step; returns the next row.

    Each sample state comes from the continuous extension of order 4 (the step's stages, no extra step)
    with its quaternions normalised, and is evaluated once with the scratch ``Ws`` so that its element
    outputs and energies are those of that very state (``Ws`` shares the element types' persistent scratch
    with the run's, so the evaluation sees the same impact memory; the run's scratch is not touched).
    """
    lo = y[S.i_diss]
    while row < out_t.size and out_t[row] <= t_new:
        ts = out_t[row]
        if ts >= t_new:
            _copy(ys, ynew)
        else:
            th = (ts - t) / h
            th1 = 1.0 - th
            for k in range(y.size):
                r2 = ynew[k] - y[k]
                r3 = h * K[0, k] - r2
                r4 = r2 - h * K[6, k] - r3
                r5 = h * (D1 * K[0, k] + D3 * K[2, k] + D4 * K[3, k] + D5 * K[4, k] + D6 * K[5, k] + D7 * K[6, k])
                ys[k] = y[k] + th * (r2 + th1 * (r3 + th * (r4 + th1 * r5)))
            normalise_quaternions(S, ys)
            # the dissipated energy never decreases: its interpolant is kept between the previous sample
            # and the step end (it may overshoot where the dissipation is a short pulse, an impact)
            d = ys[S.i_diss]
            ys[S.i_diss] = min(max(d, lo), ynew[S.i_diss])
        lo = ys[S.i_diss]
        rhs(ts, ys, fs, S, Ws)
        stats[ST_RHS] += 1
        sample(S, Ws, ys, ts, info[IN_EVENT_ENERGY], row, chan)
        row += 1
        stats[ST_ROWS] = row
    return row


@hot
def _error_norm(S, y, ynew, K, h, rtol, atol):
    acc = 0.0
    m = S.n_err
    for k in range(m):
        err = h * (E1 * K[0, k] + E3 * K[2, k] + E4 * K[3, k] + E5 * K[4, k] + E6 * K[5, k] + E7 * K[6, k])
        sc = atol[k] + rtol[k] * max(abs(y[k]), abs(ynew[k]))
        acc += (err / sc) * (err / sc)
    return math.sqrt(acc / max(m, 1))


@hot
def _initial_step(S, W, y, f0, yt, f1, rtol, atol, h_max):
    """Hairer-Norsett-Wanner starting step (Solving ODEs I, sec. II.4), one extra evaluation."""
    m = S.n_err
    d0 = 0.0
    d1 = 0.0
    for k in range(m):
        sc = atol[k] + rtol[k] * abs(y[k])
        d0 += (y[k] / sc) ** 2
        d1 += (f0[k] / sc) ** 2
    d0 = math.sqrt(d0 / m)
    d1 = math.sqrt(d1 / m)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, h_max)
    for k in range(y.size):
        yt[k] = y[k] + h0 * f0[k]
    rhs(h0, yt, f1, S, W)
    d2 = 0.0
    for k in range(m):
        sc = atol[k] + rtol[k] * abs(y[k])
        d2 += ((f1[k] - f0[k]) / sc) ** 2
    d2 = math.sqrt(d2 / m) / h0
    dm = max(d1, d2)
    h1 = max(1e-6, h0 * 1e-3) if dm <= 1e-15 else (0.01 / dm) ** 0.2
    return min(100.0 * h0, h1, h_max)


@hot
def integrate_dopri5(S, W, y, t_end, h0, rtol, atol, h_min, h_max, out_t, chan, energy_factor, stats, info,
                     y_fail, scratch, Ws, dense):
    """Adaptive Dormand-Prince 5(4); h0 <= 0 picks the starting step automatically. Outputs as integrate_rk4.

    ``rtol``, ``atol`` hold one relative and one absolute tolerance per error-controlled state. ``dense``:
    channels from the continuous extension at the output times, each sample evaluated with the scratch
    ``Ws`` (:func:`_dense_samples`), so the steps are set by accuracy alone; otherwise every step lands on
    the next output time.
    """
    n = y.size
    K = scratch
    yt = scratch[7]
    ynew = scratch[8]
    ys = scratch[9]
    fs = scratch[10]
    land = not dense
    t = 0.0
    row = _start(S, W, y, K[0], out_t, chan, stats, info)
    if h0 > 0.0:
        h = min(h0, h_max)
    else:
        h = _initial_step(S, W, y, K[0], yt, K[1], rtol, atol, h_max)
        stats[ST_RHS] += 1
    facold = 1e-4
    last_rejected = False
    forced_h = 0.0
    pending = -1
    while t < t_end:
        t_stop = _stop_time(S, t, t_end, out_t, row, land)
        h_use = min(h, h_max)
        if forced_h > 0.0:
            h_use = min(h_use, forced_h)
        landing = False
        if t + h_use * LANDING_SLACK >= t_stop:
            h_use = t_stop - t
            landing = True
        for k in range(n):
            yt[k] = y[k] + h_use * A21 * K[0, k]
        rhs(t + C2 * h_use, yt, K[1], S, W)
        for k in range(n):
            yt[k] = y[k] + h_use * (A31 * K[0, k] + A32 * K[1, k])
        rhs(t + C3 * h_use, yt, K[2], S, W)
        for k in range(n):
            yt[k] = y[k] + h_use * (A41 * K[0, k] + A42 * K[1, k] + A43 * K[2, k])
        rhs(t + C4 * h_use, yt, K[3], S, W)
        for k in range(n):
            yt[k] = y[k] + h_use * (A51 * K[0, k] + A52 * K[1, k] + A53 * K[2, k] + A54 * K[3, k])
        rhs(t + C5 * h_use, yt, K[4], S, W)
        for k in range(n):
            yt[k] = y[k] + h_use * (A61 * K[0, k] + A62 * K[1, k] + A63 * K[2, k] + A64 * K[3, k]
                                    + A65 * K[4, k])
        t_new = t_stop if landing else t + h_use
        rhs(t_new, yt, K[5], S, W)
        for k in range(n):
            ynew[k] = y[k] + h_use * (A71 * K[0, k] + A73 * K[2, k] + A74 * K[3, k] + A75 * K[4, k]
                                      + A76 * K[5, k])
        normalise_quaternions(S, ynew)
        rhs(t_new, ynew, K[6], S, W)
        stats[ST_RHS] += 6
        err = _error_norm(S, y, ynew, K, h_use, rtol, atol)
        if not math.isfinite(err):
            _copy(y_fail, ynew)
            stats[ST_STATUS] = STATUS_NAN
            info[IN_TIME] = t_new
            info[IN_H] = h_use
            return
        if err > 1.0:
            # rejected: shrink, never below h_min
            stats[ST_REJECTED] += 1
            h = h_use / min(1.0 / FAC_MIN, (err ** EXPO1) / SAFE)
            last_rejected = True
            if h < h_min:
                _copy(y_fail, ynew)
                stats[ST_STATUS] = STATUS_STEP
                info[IN_TIME] = t
                info[IN_H] = h
                return
            continue
        if forced_h == 0.0 and S.ev_i.shape[0] > 0:
            e, th = locate_position_event(S, W, y, ynew, h_use)
            if e >= 0 and th < 1.0 - 1e-12:
                forced_h = th * h_use
                pending = e
                continue
            pending = e
        if forced_h > 0.0 and h_use < forced_h:
            pending = -1  # the step was cut short of the crossing (landing): locate it again next step
        forced_h = 0.0
        status = _diverged(S, ynew, energy_factor, info)
        if status != STATUS_OK:
            _copy(y_fail, ynew)
            stats[ST_STATUS] = status
            info[IN_TIME] = t_new
            info[IN_H] = h_use
            return
        # accepted: PI controller (Hairer's DOPRI5)
        fac11 = err ** EXPO1
        fac = fac11 / facold ** BETA
        fac = max(1.0 / FAC_MAX, min(1.0 / FAC_MIN, fac / SAFE))
        h_next = h_use / fac
        if last_rejected:
            h_next = min(h_next, h_use)
        if landing and h_use < h:
            # a step cut short to land on a time is no measure of the step the dynamics allow
            h_next = max(h_next, h)
        facold = max(err, 1e-4)
        last_rejected = False
        h = h_next
        if dense:
            row = _dense_samples(S, Ws, y, ynew, K, h_use, t, t_new, out_t, chan, row, stats, info, ys, fs)
        t = t_new
        _copy(y, ynew)
        _copy(K[0], K[6])
        stats[ST_STEPS] += 1
        info[IN_H] = h_use
        row = _finish_step(S, W, t, y, K[0], out_t, chan, row, pending, stats, info, land)
        pending = -1
    info[IN_TIME] = t
