"""Quasi-static overturning speed of a conventional vehicle with suspension roll and lateral shift.

The rigid-body moment balance (:meth:`VehicleTemplate.overturning_speed`)
keeps every centre of gravity on the track centre line. On its suspension the
carbody rolls outward and shifts outward under the uncompensated acceleration,
so its weight acts closer to the high rail and the low-rail wheels unload at a
lower speed. This module adds that correction, from the template's data only,
in the track cross-section (track-plane axes: y towards the low rail of a left
curve is +, the outward shift is counted positive towards the high rail)::

        carbody m_c, h_c    --> a_y (outward)      theta_s: secondary roll about h_s
     ~~~~~~~~~~~~~~~~~~~~~~ secondary, K_s         y_s: secondary lateral shift (springs + stop)
        bogies 2 m_b, h_b                          theta_p: primary roll about h_p = r0
     ~~~~~~~~~~~~~~~~~~~~~~ primary, K_p           y_p: primary lateral shift
        wheelsets 4 m_w, r0
     low rail  o-------------- 2 b0 --------------o  high rail (moments taken here)

Stage equilibria (small relative angles, gravity's destabilising term kept)::

    K_s theta_s = m_c (h_c - h_s) (a_y + a_n theta_s)
    K_p theta_p = a_y S_p + a_n [m_c (y_s + theta_s (h_c - h_s)) + theta_p S_p],
                  S_p = m_c (h_c - h_p) + 2 m_b (h_b - h_p)

and the low-rail wheel loads of the whole vehicle follow from the moments
about the high-rail contact line::

    Q_low 2 b0 = M a_n b0 - M a_y h_cg - a_n (m_c delta_c + 2 m_b delta_b)

with delta_c, delta_b the outward cg shifts of carbody and bogies. ``a_y``
and ``a_n`` are the exact track-plane specific forces of the rigid balance.
Not included: the wheelsets' lateral shift into flange contact and the move of
the high-rail contact point towards the gauge corner, the lateral creep forces'
distribution between axles, and dynamic effects (roll overshoot at curve entry).

Sign and units: SI; ``radius`` > 0 and ``cant`` >= 0 as in
:meth:`VehicleTemplate.overturning_speed`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .. import params as _p
from ..track.alignment import STANDARD_GRAVITY
from .templates import VehicleTemplate


@dataclass(frozen=True)
class FlexibleBalance:
    """Quasi-static state of the suspended vehicle at one speed (track-plane axes, outward positive).

    Attributes
    ----------
    speed : float
        v [m/s].
    a_y, a_n : float
        Track-plane lateral and normal specific forces [m/s^2].
    theta_s, theta_p : float
        Secondary (carbody on bogies) and primary (bogies on wheelsets) roll [rad].
    y_s, y_p : float
        Secondary and primary lateral shift [m].
    delta_c, delta_b : float
        Outward lateral shift of the carbody and bogie cgs relative to the wheelsets [m].
    q_low : float
        Mean low-rail wheel load [N] (total over the four low-rail wheels / 4).
    """

    speed: float
    a_y: float
    a_n: float
    theta_s: float
    theta_p: float
    y_s: float
    y_p: float
    delta_c: float
    delta_b: float
    q_low: float


def _secondary_lateral_shift(template: VehicleTemplate, force: float) -> float:
    """Carbody lateral shift [m] on the secondary stage under a total lateral force [N] (springs + stops)."""
    sec = template.secondary
    stops = [s for s in template.stops if s.bodies == ("bogie_frame", "carbody") and s.direction == "y"]

    def resisting(y):
        return 4.0 * sec.ky * y + sum(st.count * st.force(y) for st in stops)

    if force == 0.0:
        return 0.0
    sign = math.copysign(1.0, force)
    lo, hi = 0.0, 1e-3
    while resisting(sign * hi) * sign < abs(force):
        hi *= 2.0
        if hi > 10.0:
            raise _p.ParameterError("secondary lateral force", force, "within the springs' and stops' capacity", "N")
    for _ in range(80):        # bisection on a monotone law: 80 halvings reach far below 1 um
        mid = 0.5 * (lo + hi)
        if resisting(sign * mid) * sign < abs(force):
            lo = mid
        else:
            hi = mid
    return sign * 0.5 * (lo + hi)


def flexible_balance(template: VehicleTemplate, speed: float, radius: float, cant: float, *,
                     rail_centre_distance: float | None = None,
                     gravity: float = STANDARD_GRAVITY) -> FlexibleBalance:
    """Quasi-static roll, lateral shift and low-rail wheel load of the suspended vehicle at one speed.

    Parameters
    ----------
    template : VehicleTemplate
        A conventional vehicle.
    speed : float
        v [m/s], >= 0.
    radius : float
        Curve radius R [m], > 0 (left curve).
    cant : float
        Cant h [m], >= 0.
    rail_centre_distance : float, optional
        2 b0 [m]; default that of the template's gauge.
    gravity : float
        g [m/s^2].

    Returns
    -------
    FlexibleBalance

    References
    ----------
    The quasi-static roll model of a two-stage suspension (e.g. S. Iwnicki (ed.), Handbook of
    Railway Vehicle Dynamics, 2006, ch. on curving / EN 14363 roll coefficient), written here
    with the template's stiffnesses; the rigid balance of ``VehicleTemplate.overturning_speed``.
    """
    if not isinstance(template, VehicleTemplate):
        raise _p.ParameterError("template", type(template).__name__, "a conventional VehicleTemplate")
    v = _p.non_negative("speed", speed, "m/s")
    R = _p.positive("radius", radius, "m")
    h = _p.non_negative("cant", cant, "m")
    g = _p.positive("gravity", gravity, "m/s^2")
    b = template.rail_centre_distance(rail_centre_distance)
    b0 = b / 2.0
    s_phi = _p.in_range("cant / rail_centre_distance", h / b, 0.0, 1.0, high_open=True)
    c_phi = math.sqrt(1.0 - s_phi * s_phi)
    a_y = v * v / R * c_phi - g * s_phi
    a_n = g * c_phi + v * v / R * s_phi

    car = template.carbody_with_bolsters()
    m_c, h_c = car.mass, car.cg_height
    m_b, h_b = template.bogie_frame.mass, template.bogie_frame.cg_height
    sec, pri = template.secondary, template.primary
    h_s, h_p = sec.height, template.geometry.wheel_radius
    K_s = 2.0 * sec.roll_stiffness                                   # two bogies
    K_p = 4.0 * 2.0 * pri.kz * pri.lateral_semi_spacing ** 2         # four wheelsets, two boxes each

    arm_s = m_c * (h_c - h_s)
    k_s = K_s - a_n * arm_s
    if k_s <= 0.0:
        raise _p.ParameterError("secondary roll stiffness", K_s, f"> m_c a_n (h_c - h_s) = {a_n * arm_s:g} "
                                "(the carbody is unstable in roll on its springs)", "N m/rad")
    theta_s = arm_s * a_y / k_s
    y_s = _secondary_lateral_shift(template, m_c * a_y)
    S_p = m_c * (h_c - h_p) + 2.0 * m_b * (h_b - h_p)
    k_p = K_p - a_n * S_p
    if k_p <= 0.0:
        raise _p.ParameterError("primary roll stiffness", K_p, f"> a_n S_p = {a_n * S_p:g} "
                                "(the sprung masses are unstable in roll on the primary)", "N m/rad")
    theta_p = (a_y * S_p + a_n * m_c * (y_s + theta_s * (h_c - h_s))) / k_p
    y_p = (m_c + 2.0 * m_b) * a_y / (8.0 * pri.ky)                  # eight axle boxes
    delta_c = y_p + y_s + theta_p * (h_c - h_p) + theta_s * (h_c - h_s)
    delta_b = y_p + theta_p * (h_b - h_p)
    M, h_cg = template.total_mass, template.cg_height
    q_low_total = (M * a_n * b0 - M * a_y * h_cg - a_n * (m_c * delta_c + 2.0 * m_b * delta_b)) / (2.0 * b0)
    return FlexibleBalance(v, a_y, a_n, theta_s, theta_p, y_s, y_p, delta_c, delta_b, q_low_total / 4.0)


def flexible_overturning_speed(template: VehicleTemplate, radius: float, cant: float, *,
                               rail_centre_distance: float | None = None,
                               gravity: float = STANDARD_GRAVITY) -> FlexibleBalance:
    """The speed at which the low-rail wheels unload fully with suspension roll and shift, and the state there.

    Bisection of :func:`flexible_balance`'s ``q_low`` between 0 and the rigid
    overturning speed (the flexible value is never above it: every shift is
    outward for a cant deficiency).

    Returns
    -------
    FlexibleBalance
        At the unloading speed (``q_low`` ~ 0); ``.speed`` [m/s].
    """
    kw = dict(rail_centre_distance=rail_centre_distance, gravity=gravity)
    hi = template.overturning_speed(radius, cant, **kw)
    if not math.isfinite(hi):
        raise _p.ParameterError("cant", cant, "small enough for a finite rigid overturning speed", "m")
    lo = 0.0
    for _ in range(60):        # 60 halvings of ~40 m/s: far below 1 mm/s
        mid = 0.5 * (lo + hi)
        if flexible_balance(template, mid, radius, cant, **kw).q_low > 0.0:
            lo = mid
        else:
            hi = mid
    return flexible_balance(template, 0.5 * (lo + hi), radius, cant, **kw)
