r"""Flange climb of one wheel: Nadal's limit and the quasi-static climbing L/V at an angle of attack.

::

            Q (vertical wheel force, down)
            |
      Y --> O   wheel flange on the rail gauge face, contact angle beta
             \\  friction mu opposing the wheel sliding down the flange
              \\ (the wheel climbs when Y/Q exceeds the limit)

``nadal_limit``: a wheel pressed against the rail by the lateral force Y and
loaded by Q is in limiting equilibrium on its flange, at contact angle beta,
with the friction force saturated at mu N and acting up the flange (the wheel
slips down it, as at a positive angle of attack), when

    (Y/Q)_lim = (tan(beta) - mu) / (1 + mu tan(beta)).

It is the lowest Y/Q at which a flange can climb (saturated creep). The
criteria layer checks channels against it (:mod:`workbench.criteria.nadal`,
:func:`workbench.criteria.nadal_check`); it lives here, in the contact layer,
because the contact model below needs it too.

``flange_climb_lv``: at small angles of attack the creep force stays below
mu N and the climbing Y/Q is higher: one point of contact on the flange at
the largest contact angle the geometry gives, the tread unloaded, the lateral
creep force from the creepages the angle of attack produces (FASTSIM by
default, see there why), with the contact physics of
:mod:`workbench.contact.steady`. At large angles of attack the creep force
saturates at mu N and L/V tends to Nadal's limit; at small ones it lies above.
``flange_climb_table`` tabulates it over friction and angle of attack.

References
----------
M.J. Nadal, Theorie de la stabilite des locomotives, part 2: mouvement de lacet,
Annales des Mines 10 (1896) 232 (the formula); also his Locomotives a vapeur (1908),
the date used in ``../shared/reference/derailment_criteria.md``.
``../shared/reference/derailment_criteria.md`` and ``derailment_criteria_limits.csv``:
formula confirmed (Wikipedia "Nadal formula"; Marquis & Greif, JRC2011-56064),
derived values beta = 70 deg: mu = 0.36 -> 1.20, mu = 0.30 -> 1.34.
H. Wu, J.A. Elkins, Investigation of wheel flange climb derailment criteria, AAR report R-931 (1999)
(flange-climb L/V against angle of attack).
S. Iwnicki (ed.), Handbook of railway vehicle dynamics, CRC 2006 (flange climb).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from workbench import params as _p
from workbench.contact import creep as _creep
from workbench.contact.creep import MODELS, FastsimParameters, PolachParameters
from workbench.contact.geometry import ContactGeometry, parse_inclination
from workbench.contact.hertz import STEEL, ContactMaterial, ellipse_coefficients, hertz_normal_contact
from workbench.contact.steady import (MAX_YAW, ContactPhysics, EquilibriumError, prepared_geometry,
                                      tangential_forces)
from workbench.params import ParameterError

__all__ = ["nadal_limit", "FlangeClimbResult", "flange_climb_lv", "flange_climb_table"]


def nadal_limit(flange_angle_rad, friction):
    """Nadal's limit (Y/Q)_lim = (tan(beta) - mu) / (1 + mu tan(beta)) [-].

    Parameters
    ----------
    flange_angle_rad : float or array_like
        Flange contact angle beta [rad], in (0, pi/2) (70 deg = 1.2217 rad for S1002).
    friction : float or array_like
        Friction coefficient mu at the flange contact [-], >= 0.

    Returns
    -------
    float or numpy.ndarray
        Limit Y/Q [-]; a float when both inputs are scalars. It can be negative
        (mu > tan(beta)): such a flange climbs under any inward push.

    Raises
    ------
    ParameterError
        Angle not in (0, pi/2) or friction negative or not finite; the message
        names the parameter and its value.

    References
    ----------
    Nadal, M.J. (1896). Theorie de la stabilite des locomotives, part 2: mouvement de lacet.
    Annales des Mines 10, 232.
    """
    beta = _array("flange_angle_rad", flange_angle_rad, "rad")
    mu = _array("friction", friction, "-")
    if np.any(~(beta > 0.0) | ~(beta < 0.5 * math.pi)):
        bad = beta[~((beta > 0.0) & (beta < 0.5 * math.pi))].ravel()[0]
        raise ParameterError("flange_angle_rad", float(bad), "in (0, pi/2) (0 to 90 deg, exclusive)", "rad")
    if np.any(~np.isfinite(mu) | (mu < 0.0)):
        bad = mu[~(np.isfinite(mu) & (mu >= 0.0))].ravel()[0]
        raise ParameterError("friction", float(bad), "finite and >= 0", "-")
    t = np.tan(beta)
    out = (t - mu) / (1.0 + mu * t)
    return float(out) if out.ndim == 0 else out


def _array(name, value, unit):
    try:
        x = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a real number or an array of them", unit) from None
    if np.any(np.isnan(x)):
        raise ParameterError(name, value, "a number (got NaN)", unit)
    return x


@dataclass(frozen=True)
class FlangeClimbResult:
    """Quasi-static flange-climb limit of one wheel (see ``flange_climb_lv``).

    Attributes
    ----------
    lv_climb : float
        L/V at the climbing limit [-].
    nadal_lv : float
        Nadal's limit for the same contact angle and friction [-].
    contact_angle_rad : float
        Largest flange contact angle of the geometry, where the limit is taken [rad].
    shift_m : float
        Lateral wheel position (wheelset shift, roll 0) at which that angle occurs [m].
    angle_of_attack_rad, friction, load_N : float
        Inputs [rad, -, N].
    normal_force_N, creep_force_lateral_N, creep_force_longitudinal_N : float
        Flange contact forces at the limit [N] (patch frame, on the wheel; lateral + up the flange).
    creepage_longitudinal, creepage_lateral, spin_1_m : float
        Creepages at the flange contact [-, -, 1/m].
    semi_axis_a_m, semi_axis_b_m : float
        Contact ellipse [m].
    creep_force_ratio : float
        creep_force_lateral_N / (friction normal_force_N) [-] (1 = saturated); NaN for mu = 0.
    creep_model : str
    """

    lv_climb: float
    nadal_lv: float
    contact_angle_rad: float
    shift_m: float
    angle_of_attack_rad: float
    friction: float
    load_N: float
    normal_force_N: float
    creep_force_lateral_N: float
    creep_force_longitudinal_N: float
    creepage_longitudinal: float
    creepage_lateral: float
    spin_1_m: float
    semi_axis_a_m: float
    semi_axis_b_m: float
    creep_force_ratio: float
    creep_model: str


@functools.lru_cache(maxsize=16)
def _max_flange_angle(g: ContactGeometry, shift_max: float = 0.03):
    """Flange candidate (left wheel, roll 0) with the largest contact angle: (shift, ContactPoint)."""

    def flange_point(y):
        pts = [p for p in g.contacts(y, 0.0, 0.0).left.points if p.slot == "flange" and not p.edge]
        return max(pts, key=lambda p: p.contact_angle) if pts else None

    grid = np.arange(0.0, shift_max + 1e-12, 2.5e-4)
    angles = []
    for y in grid:
        p = flange_point(y)
        angles.append(p.contact_angle if p is not None else -np.inf)
    angles = np.array(angles)
    if not np.isfinite(angles).any():
        raise ParameterError("wheel", g.setup.wheel.name, "a flanged wheel: the geometry finds no flange contact "
                             f"for shifts up to {shift_max * 1e3:.0f} mm")
    i = int(np.argmax(angles))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]

    def neg(y):
        p = flange_point(y)
        return -p.contact_angle if p is not None else 10.0

    res = minimize_scalar(neg, bounds=(lo, hi), method="bounded", options=dict(xatol=1e-8))
    y = float(res.x) if -res.fun >= angles[i] else float(grid[i])
    return y, flange_point(y)


def _flange_forces(p, N, psi, mu, ph: ContactPhysics, E_star):
    """Creep forces at the flange point for normal force N, with the wheel free to rotate (Fx = 0)."""
    A = 0.5 * (p.curv_wheel_long + p.curv_rail_long)
    B = max(0.5 * (p.curv_wheel_lat + p.curv_rail_lat), ph.b_min)
    kappa = ellipse_coefficients(A, B)[2]
    C_H = kappa * E_star / math.sqrt(A + B)
    delta = (N / C_H) ** (2.0 / 3.0)
    _N, a, b, _p0, _C = hertz_normal_contact(A, B, E_star, delta, 0.0, 0.0)
    d, th, r = p.contact_angle, p.wheel_profile_angle, p.rolling_radius

    def forces(xi_x):
        w = (1.0 - xi_x) / (r * math.cos(psi))  # Omega / V from xi_x = 1 - Omega r cos(psi) / V
        xi_y = -w * r * math.sin(psi) / math.cos(d)
        spin = -w * math.cos(psi) * math.sin(th)
        return (xi_x, xi_y, spin) + tangential_forces(xi_x, xi_y, spin, N, a, b, mu, ph)

    out = forces(0.0)
    if abs(out[3]) > 1e-12 * max(N, 1.0):  # spin alone gives Fx (FASTSIM): find the free-rolling xi_x
        fx = lambda x: forces(x)[3]  # noqa: E731
        lo, hi = -1e-4, 1e-4
        while fx(lo) * fx(hi) > 0.0 and hi < 0.5:
            lo, hi = 2 * lo, 2 * hi
        out = forces(brentq(fx, lo, hi, xtol=1e-16))
    return out, a, b


def flange_climb_lv(angle_of_attack_rad: float, friction: float, *, wheel="S1002", rail="60E1",
                    gauge_m: float = 1.435, back_to_back_m: float = 1.360, wheel_radius_m: float = 0.46,
                    inclination="1:40", load_N: float = 80e3, creep_model: str = "fastsim",
                    material: ContactMaterial = STEEL, polach_params: PolachParameters = PolachParameters(),
                    fastsim_params: FastsimParameters = FastsimParameters()) -> FlangeClimbResult:
    r"""L/V of a single wheel at its quasi-static flange-climbing limit, at a given angle of attack.

    Model (single wheel, quasi-static)::

              V (load, down)
              |        flange contact at the largest contact angle d
        L --> O  ...  N along n = (0, -sin d, cos d),  creep force F up the flange
             wheel                            (left wheel on the left rail)

    - One wheel, upright (roll 0), in single-point contact on its flange at the
      largest contact angle d the contact geometry gives for this wheel-rail
      pair (S1002: the straight 70 deg flank); the tread is unloaded at the
      limit. Past that point the angle falls and less L/V holds the wheel: the
      L/V needed at d_max is the climbing limit.
    - Equilibrium of the wheel under the vertical load V and the lateral push L
      toward the rail:  L = N sin d - F cos d,  V = N cos d + F sin d,
      so L/V = (tan d - F/N) / (1 + (F/N) tan d).
    - F is the lateral (in the contact plane, + up the flange) creep force of
      the chosen model at the creepages the angle of attack psi produces at
      that point (:mod:`workbench.contact.steady` docstring): lateral xi_y = -(Omega r/V)
      sin(psi)/cos(d), spin -(Omega/V) cos(psi) sin(d) (the contact angle
      equals the wheel profile angle at roll 0), and the longitudinal creepage
      for a wheel free to rotate with one contact (Fx = 0: xi_x = 0 for
      Polach, Shen-Hedrick-Elkins and Kalker; solved for FASTSIM, whose spin
      gives Fx). Positive psi (wheel pointing toward the flanging rail, the
      case that climbs) makes the wheel slip down the flange and F point up
      it. N (hence the ellipse and the saturation) follows from V by the
      vertical equilibrium, solved by fixed-point iteration.
    - As psi grows the creep force saturates, F -> mu N, and L/V tends to
      Nadal's limit (tan d - mu)/(1 + mu tan d) from above. Not modelled:
      longitudinal creep of a solid wheelset (it lowers F and raises the
      limit), the dynamic (time/distance) aspect of climbing, yaw in the
      contact geometry (the lead of the flange point is in the creepages only).

    Parameters
    ----------
    angle_of_attack_rad : float
        Angle of attack psi [rad], + toward the flanging rail, |psi| <= 0.1.
    friction : float
        Friction coefficient at the flange contact [-], >= 0.
    wheel, rail, gauge_m, back_to_back_m, wheel_radius_m, inclination
        The wheel-rail pair and its setting, as in :func:`evaluate_wheelset` (the
        flange contact angle depends on the rail inclination).
    load_N : float
        Vertical wheel load V [N], > 0 (80 kN: a 16 t axle, assumed typical).
    creep_model : str
        ``"fastsim"`` (default), ``"polach"`` or ``"shen_hedrick_elkins"``; Kalker's linear
        theory has no friction limit and so no climbing limit (refused). FASTSIM is the
        default because the flange contact is long and narrow (a/b ~ 20 on S1002/60E1)
        with a large spin (phi a comparable to xi_y): FASTSIM resolves that slip over
        the patch and reaches mu N as the creepage grows; Polach's combined creepage
        keeps the lateral force near xi_y / (xi_y + phi a) of mu N even when fully
        sliding, so its L/V comes down to Nadal only slowly (31 % above at 20 mrad,
        mu = 0.4); Shen-Hedrick-Elkins saturates on the spin alone and gives Nadal's
        value at any positive angle of attack.
    material, polach_params, fastsim_params
        As in :func:`workbench.contact.steady.evaluate_wheelset`.

    Returns
    -------
    FlangeClimbResult

    References
    ----------
    Nadal, M.J. (1896). Theorie de la stabilite des locomotives, part 2. Annales des Mines 10, 232.
    Wu, H., Elkins, J.A. (1999). Investigation of wheel flange climb derailment criteria. AAR R-931.
    Iwnicki, S. (ed.) (2006). Handbook of railway vehicle dynamics. CRC Press (flange climb).
    """
    psi = _p.in_range("angle_of_attack_rad", angle_of_attack_rad, -MAX_YAW, MAX_YAW, unit="rad")
    mu = _p.non_negative("friction", friction, "-")
    V = _p.positive("load_N", load_N, "N")
    if creep_model == "kalker_linear":
        raise ParameterError("creep_model", creep_model, "a saturating model ('fastsim', 'polach', "
                             "'shen_hedrick_elkins'): Kalker's linear theory has no friction limit, hence no "
                             "climbing limit")
    _p.choice("creep_model", creep_model, MODELS)
    inc = parse_inclination(inclination)
    g = prepared_geometry(wheel, rail, gauge_m, back_to_back_m, wheel_radius_m, inc)
    y, pt = _max_flange_angle(g)
    ph = ContactPhysics(E_star=material.E_star, G=material.G, nu=material.nu, model=_creep.MODEL_CODES[creep_model],
                  k_A=polach_params.k_A, k_S=polach_params.k_S, nx=fastsim_params.nx, ny=fastsim_params.ny,
                  b_min=1.0)
    d = pt.contact_angle
    N = V / math.cos(d)
    for _ in range(200):
        (xi_x, xi_y, spin, Fx, Fy, _Mz), a, b = _flange_forces(pt, N, psi, mu, ph, material.E_star)
        N_new = V / (math.cos(d) + Fy / N * math.sin(d))
        if abs(N_new - N) <= 1e-13 * N:
            N = N_new
            break
        N = N_new
    else:
        raise EquilibriumError(f"flange climb: vertical equilibrium of the flange contact did not converge "
                               f"(angle_of_attack_rad = {psi}, friction = {mu})")
    (xi_x, xi_y, spin, Fx, Fy, _Mz), a, b = _flange_forces(pt, N, psi, mu, ph, material.E_star)
    L = N * math.sin(d) - Fy * math.cos(d)
    Vc = N * math.cos(d) + Fy * math.sin(d)
    return FlangeClimbResult(
        lv_climb=L / Vc, nadal_lv=nadal_limit(d, mu), contact_angle_rad=d, shift_m=y,
        angle_of_attack_rad=psi, friction=mu, load_N=V, normal_force_N=N, creep_force_lateral_N=Fy,
        creep_force_longitudinal_N=Fx, creepage_longitudinal=xi_x, creepage_lateral=xi_y, spin_1_m=spin,
        semi_axis_a_m=float(a), semi_axis_b_m=float(b),
        creep_force_ratio=Fy / (mu * N) if mu > 0.0 else math.nan, creep_model=creep_model)


def flange_climb_table(frictions=(0.2, 0.3, 0.4, 0.5), angles_of_attack_mrad=(1.0, 2.0, 5.0, 10.0, 20.0), **kwargs):
    """Table of the flange-climb L/V against Nadal's limit over friction and angle of attack.

    Parameters
    ----------
    frictions : sequence of float
        Friction coefficients [-].
    angles_of_attack_mrad : sequence of float
        Angles of attack [mrad] (+ toward the flanging rail).
    **kwargs
        Passed to :func:`flange_climb_lv` (wheel, rail, load_N, creep_model, ...).

    Returns
    -------
    pandas.DataFrame
        One row per (friction, angle of attack): ``friction``, ``angle_of_attack_mrad``,
        ``lv_climb``, ``nadal_lv``, ``lv_over_nadal``, ``contact_angle_deg``,
        ``creep_force_ratio`` (F / (mu N)), ``normal_force_kN``.

    References
    ----------
    Nadal, M.J. (1896). Annales des Mines 10, 232.
    Wu, H., Elkins, J.A. (1999). AAR R-931.
    """
    import pandas as pd

    rows = []
    for mu in frictions:
        for aoa in angles_of_attack_mrad:
            r = flange_climb_lv(float(aoa) * 1e-3, float(mu), **kwargs)
            rows.append(dict(friction=r.friction, angle_of_attack_mrad=float(aoa), lv_climb=r.lv_climb,
                             nadal_lv=r.nadal_lv, lv_over_nadal=r.lv_climb / r.nadal_lv,
                             contact_angle_deg=math.degrees(r.contact_angle_rad),
                             creep_force_ratio=r.creep_force_ratio, normal_force_kN=r.normal_force_N * 1e-3))
    return pd.DataFrame(rows)
