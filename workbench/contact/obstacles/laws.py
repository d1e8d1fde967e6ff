"""Normal laws of the obstacle contact: the feature laws, the guard-rail series law and the ballast bed.

:class:`ContactLaw` is the law and friction of one feature, :class:`BallastLaw` the bed under the
cribs and shoulders. The compiled functions evaluate a feature's law from its table row
(``F_LAW``, ``F_K``, ...): ``lankarani_nikravesh`` and ``flores``, ``F = K delta^n [1 + D(e) ddelta / v0]``
(the generated kernels of ``derivations/impact_law.py``); ``linear``, ``F = K delta + c ddelta``
(the KTH guidance element); ``guard_rail``, Hertz ``C_H d_H^1.5`` in series with the support
stiffness (:func:`series_hertz_split`) plus ``c ddelta``. Every law is clipped at zero (never
tensile). Why these laws: ``docs/physics/obstacle_contact.md`` ("Laws").

References
----------
Lankarani, H.M., Nikravesh, P.E. (1990). J. Mech. Des. 112, 369-376.
Flores, P. et al. (2011). Multibody Syst. Dyn. 25, 357-375.
Brabie, D., Andersson, E. (2009). Proc. IMechE F 223, 543-566, sec. 3.3.2 (linear guidance element).
Sun, Y.Q. (2018). Front. Mech. Eng. 4:8, eqs. (1)-(2) (guard rail: Hertz force on a 250 MN/m support).
Johnson, K.L. (1985). Contact Mechanics, ch. 4.
The ballast bed's sources are listed in :class:`BallastLaw`.
"""

from __future__ import annotations

from typing import ClassVar

import math
from dataclasses import dataclass

import numba

from ... import kernels
from ... import params as _p
from .layout import (F_C, F_E, F_K, F_KSUP, F_LAW, F_MU, F_N, F_VFRIC, F_VMIN, LAW_FLORES, LAW_GUARD, LAW_KINDS,
                     LAW_LN)

# generated kernels (derivations/impact_law.py, derivations/hertz_contact.py), called from compiled code
lankarani_nikravesh_force = kernels.get("lankarani_nikravesh_force").function
flores_force = kernels.get("flores_force").function
coulomb_friction_force = kernels.get("coulomb_friction_force").function


@dataclass(frozen=True)
class ContactLaw:
    """Normal law and friction of one feature.

    Parameters
    ----------
    kind : str
        ``"lankarani_nikravesh"`` (D = 3(1 - e^2)/4, valid for e >= ~0.9),
        ``"flores"`` (D = 8(1 - e)/(5e), any e), ``"linear"``
        (F = K delta + c ddelta, the KTH guidance element) or
        ``"guard_rail"`` (Hertz contact ``F = K d_H^1.5`` in series with the
        linear support ``support_stiffness``, plus ``c ddelta``; see
        :func:`series_hertz_split`).
    K : float
        Stiffness [N/m^n] (``linear``: [N/m]; ``guard_rail``: the Hertz
        constant C_H [N/m^1.5]), > 0.
    n : float
        Force exponent [-], in [1, 3] (``linear``: must be 1; ``guard_rail``:
        must be 1.5).
    e : float
        Coefficient of restitution the law is built for, in (0, 1]
        (not used by ``linear`` and ``guard_rail``).
    c : float
        Linear damping [N s/m], >= 0 (``linear`` and ``guard_rail`` only).
    mu : float
        Coulomb friction coefficient [-], >= 0.
    v_min : float
        Lower bound of the impact velocity v0 in the damping term [m/s], > 0:
        bounds the hysteresis damping of contacts that start grazing (a wheel
        rolling from the rail onto a sleeper).
    v_friction : float
        Regularization velocity of the friction law [m/s], > 0.
    support_stiffness : float
        ``guard_rail`` only: lateral stiffness of the device's support in
        series with the Hertz contact [N/m], > 0 (``math.inf``: a rigid
        support, pure Hertz). Must stay ``math.inf`` for the other laws.

    References
    ----------
    Lankarani & Nikravesh (1990); Flores et al. (2011); Brabie & Andersson
    (2009), sec. 3.3.2 (linear guidance element); Sun (2018), eqs. (1)-(2)
    (guard rail: Hertz normal force, Coulomb friction, 250 MN/m support).
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"kind": None, "K": ("stiffness", "Hertz constant"), "n": "dimensionless",
                                       "e": "dimensionless", "c": "damping", "mu": "dimensionless",
                                       "v_min": "velocity", "v_friction": "velocity", "support_stiffness": "stiffness"}

    kind: str
    K: float
    n: float = 1.0
    e: float = 0.4
    c: float = 0.0
    mu: float = 0.0
    v_min: float = 0.05
    v_friction: float = 0.01
    support_stiffness: float = math.inf

    def __post_init__(self):
        _p.choice("kind", self.kind, LAW_KINDS)
        _p.positive("K", self.K, "N/m^n")
        _p.in_range("n", self.n, 1.0, 3.0, unit="-")
        if self.kind == "linear" and self.n != 1.0:
            raise _p.ParameterError("n", self.n, "1 for a 'linear' law", "-")
        if self.kind == "guard_rail" and self.n != 1.5:
            raise _p.ParameterError("n", self.n, "1.5 for a 'guard_rail' law (Hertz point contact)", "-")
        _p.in_range("e", self.e, 0.0, 1.0, low_open=True, unit="-")
        _p.non_negative("c", self.c, "N s/m")
        if self.kind not in ("linear", "guard_rail") and self.c != 0.0:
            raise _p.ParameterError("c", self.c, "0 unless kind = 'linear' or 'guard_rail' (the hysteresis laws "
                                    "damp through e)", "N s/m")
        ks = _p.real("support_stiffness", self.support_stiffness, "N/m")
        if self.kind == "guard_rail":
            if not ks > 0.0:
                raise _p.ParameterError("support_stiffness", self.support_stiffness,
                                        "> 0 (math.inf for a rigid support)", "N/m")
        elif ks != math.inf:
            raise _p.ParameterError("support_stiffness", self.support_stiffness,
                                    "math.inf unless kind = 'guard_rail' (only that law has a support in series)",
                                    "N/m")
        _p.non_negative("mu", self.mu, "-")
        _p.positive("v_min", self.v_min, "m/s")
        _p.positive("v_friction", self.v_friction, "m/s")

    def row_values(self) -> dict:
        return {F_LAW: LAW_KINDS.index(self.kind), F_K: self.K, F_N: self.n, F_E: self.e, F_C: self.c,
                F_MU: self.mu, F_VMIN: self.v_min, F_VFRIC: self.v_friction,
                F_KSUP: self.support_stiffness if self.kind == "guard_rail" else 0.0}


@dataclass(frozen=True)
class BallastLaw:
    r"""Ballast resistance to a candidate sunk below the ballast surface (cribs and shoulders).

    The surface lies ``surface_below_sleeper_top`` below the sleeper top for
    ``|y| <= L/2 + shoulder_width`` (L the sleeper length) and falls away at
    ``1 : shoulder_slope`` (vertical : horizontal) beyond. For a sinkage p of
    the candidate's lowest point below the surface, with footprint semi-axes
    ``a = sqrt(2 R_a p)`` (along the motion, R_a the candidate's outer radius)
    and ``b = sqrt(2 R_b min(p, R_b))`` (across, R_b its rounding radius) and
    cylinder half-width h:

    * vertical: ``F_z = C_b V f [1 + D(e_b) p'/v0] + rho_b C_d A_z p'^2``
      (second term while sinking), ``V = a p (pi b / 2 + 8 h / 3)`` the
      displaced volume of the paraboloid cap, f the part of the footprint
      not over a sleeper, D the Flores factor;
    * horizontal, per direction i = s, y: ``-F_z mu_p,i w_i / |w| - mu_b F_z
      v_i / |v| - rho_b C_d A_i |w_i| w_i`` with w the velocity of the shape
      (spin excluded), v the material slip velocity, ploughing coefficients
      ``mu_p = sqrt(p / (2 R - p))`` (<= 1) with R = R_a along s and R_b
      across, and projected areas A_s (frontal), A_y (side), A_z (footprint).

    Every term opposes the motion or vanishes: the law only dissipates, apart
    from the elastic ``C_b V f`` which it stores (energy ``C_b f int V dp``).

    Parameters
    ----------
    surface_below_sleeper_top : float
        Depth of the ballast surface below the sleeper top [m], >= 0.
    shoulder_width : float
        Flat shoulder beyond the sleeper ends [m], >= 0.
    shoulder_slope : float
        Horizontal run per unit drop of the shoulder slope [-], > 0.
    bedding_modulus : float
        Winkler modulus C_b [N/m^3], > 0.
    e : float
        Restitution of the Flores hysteresis, in (0, 1].
    v_min : float
        Lower bound of v0 [m/s], > 0.
    mu : float
        Steel-on-ballast friction mu_b [-], >= 0.
    v_friction : float
        Regularization velocity of friction and ploughing [m/s], > 0.
    density : float
        Bulk density rho_b [kg/m^3], >= 0.
    drag_coefficient : float
        C_d of the inertial drag [-], >= 0.
    min_radius : float
        Radius given to a bare point (R = rho = 0) [m], > 0.

    References
    ----------
    Winkler bed and ballast bed modulus: Esveld (2001), sec. 7. Rigid wheel
    on deformable ground: Wong (2008), ch. 2. Inertial drag in granular
    media: Katsuragi & Durian (2007). Flores et al. (2011) for the hysteresis.
    """

    #: quantity of each field in a data file (params.record_table: units checked and converted to SI)
    FILE_QUANTITIES: ClassVar[dict] = {"surface_below_sleeper_top": "length", "shoulder_width": "length",
                                       "shoulder_slope": "dimensionless", "bedding_modulus": "bedding modulus",
                                       "e": "dimensionless", "v_min": "velocity", "mu": "dimensionless",
                                       "v_friction": "velocity", "density": "density",
                                       "drag_coefficient": "dimensionless", "min_radius": "length"}

    surface_below_sleeper_top: float = 0.02
    shoulder_width: float = 0.40
    shoulder_slope: float = 1.5
    bedding_modulus: float = 5e7
    e: float = 0.2
    v_min: float = 0.05
    mu: float = 0.5
    v_friction: float = 0.01
    density: float = 1700.0
    drag_coefficient: float = 1.0
    min_radius: float = 0.005

    def __post_init__(self):
        _p.non_negative("surface_below_sleeper_top", self.surface_below_sleeper_top, "m")
        _p.non_negative("shoulder_width", self.shoulder_width, "m")
        _p.positive("shoulder_slope", self.shoulder_slope, "-")
        _p.positive("bedding_modulus", self.bedding_modulus, "N/m^3")
        _p.in_range("e", self.e, 0.0, 1.0, low_open=True, unit="-")
        _p.positive("v_min", self.v_min, "m/s")
        _p.non_negative("mu", self.mu, "-")
        _p.positive("v_friction", self.v_friction, "m/s")
        _p.non_negative("density", self.density, "kg/m^3")
        _p.non_negative("drag_coefficient", self.drag_coefficient, "-")
        _p.positive("min_radius", self.min_radius, "m")


@numba.njit(cache=True)
def series_hertz_split(delta, C_H, K_s):
    r"""Hertz share d_H [m] of a total approach ``delta`` taken by a Hertz contact and a spring in series.

    The contact force ``F = C_H d_H^1.5`` also compresses the support spring
    by ``F / K_s``, so ``delta = d_H + C_H d_H^1.5 / K_s``. With ``u =
    sqrt(d_H)`` and ``a = C_H / K_s`` the residual ``g(u) = u^2 + a u^3 -
    delta`` is increasing and convex on u >= 0, so Newton's method started
    above the root decreases monotonically onto it without overshoot. The
    start ``u0 = min(sqrt(delta), (delta / a)^(1/3))`` is above the root
    (each term alone would take the whole delta) and within a factor sqrt(2)
    of it (one term carries at least delta / 2), so a few steps reach machine
    precision; at most 40 are taken. Scalar, allocation-free.

    Parameters
    ----------
    delta : float
        Total approach [m]; <= 0 gives 0.
    C_H : float
        Hertz constant [N/m^1.5], > 0.
    K_s : float
        Support stiffness [N/m], > 0; ``inf`` gives ``d_H = delta``.

    Returns
    -------
    float
        d_H [m], in [0, delta]; the force is ``C_H d_H^1.5`` and the spring
        takes ``delta - d_H``.

    References
    ----------
    Sun (2018), eq. (1) (Hertz force of the wheel back on the guard rail, the
    guard rail on a 250 MN/m lateral support); Johnson (1985), ch. 4.
    """
    if not delta > 0.0:
        return 0.0
    a = C_H / K_s
    if a == 0.0:
        return delta
    u = min(math.sqrt(delta), (delta / a) ** (1.0 / 3.0))
    for _ in range(40):
        g = u * u * (1.0 + a * u) - delta
        if g <= 0.0:
            break
        step = g / (u * (2.0 + 3.0 * a * u))
        u -= step
        if step <= 1e-15 * u:
            break
    return u * u


@numba.njit(cache=True)
def guard_rail_force(delta, ddelta, C_H, K_s, c):
    """Normal force [N] of the ``guard_rail`` law: Hertz in series with the support, plus damping, never tensile.

    ``F = max(0, C_H d_H^1.5 + c ddelta)`` for ``delta > 0`` (d_H from
    :func:`series_hertz_split`), else 0.

    Parameters
    ----------
    delta : float
        Total approach of wheel back and guard-rail head [m].
    ddelta : float
        Approach rate [m/s], > 0 closing.
    C_H : float
        Hertz constant [N/m^1.5].
    K_s : float
        Support stiffness [N/m] (``inf``: rigid).
    c : float
        Damping in parallel with the elastic pair [N s/m], >= 0.

    References
    ----------
    Sun (2018), eq. (1); damping: the paper has none (c = 0 reproduces it).
    """
    if not delta > 0.0:
        return 0.0
    dh = series_hertz_split(delta, C_H, K_s)
    return max(0.0, C_H * dh * math.sqrt(dh) + c * ddelta)


@numba.njit(cache=True)
def guard_rail_energy(delta, C_H, K_s):
    """Elastic energy [J] stored at total approach ``delta``: ``(2/5) C_H d_H^2.5 + F^2 / (2 K_s)``.

    The integral of the elastic force over delta (Hertz energy plus the
    spring's; for springs in series the energies add at the common force).

    References
    ----------
    Johnson (1985), ch. 4 (Hertz energy 2/5 F delta).
    """
    if not delta > 0.0:
        return 0.0
    dh = series_hertz_split(delta, C_H, K_s)
    F = C_H * dh * math.sqrt(dh)
    e = 0.4 * F * dh
    if K_s < math.inf:
        e += 0.5 * F * F / K_s
    return e


@numba.njit(cache=True)
def normal_force(f, delta, ddelta, v0):
    """Normal force [N] of the law in feature row ``f`` at penetration delta [m], rate ddelta [m/s], impact speed v0."""
    law = int(f[F_LAW])
    if law == LAW_LN:
        return lankarani_nikravesh_force(delta, ddelta, v0, f[F_K], f[F_N], f[F_E], f[F_VMIN])
    if law == LAW_FLORES:
        return flores_force(delta, ddelta, v0, f[F_K], f[F_N], f[F_E], f[F_VMIN])
    if law == LAW_GUARD:
        return guard_rail_force(delta, ddelta, f[F_K], f[F_KSUP], f[F_C])
    if delta <= 0.0:
        return 0.0
    return max(0.0, f[F_K] * delta + f[F_C] * ddelta)


@numba.njit(cache=True)
def elastic_force(f, delta):
    # elastic part of the normal force (d/d delta of elastic_energy): K delta^n, or the guard rail's series pair
    if not delta > 0.0:
        return 0.0
    if int(f[F_LAW]) == LAW_GUARD:
        return guard_rail_force(delta, 0.0, f[F_K], f[F_KSUP], 0.0)
    return f[F_K] * delta ** f[F_N]


@numba.njit(cache=True)
def elastic_energy(f, delta):
    """Energy [J] stored by the elastic part of the law of row ``f`` at penetration delta [m]."""
    # the hysteresis and damping terms dissipate; only this part is stored
    if int(f[F_LAW]) == LAW_GUARD:
        return guard_rail_energy(delta, f[F_K], f[F_KSUP])
    nn = f[F_N]
    return f[F_K] * delta ** (nn + 1.0) / (nn + 1.0)
