"""Hertz elliptical contact between wheel and rail: semi-axes, approach-force law, peak pressure.

::

         wheel  (rolling radius R_wx, lateral profile radius R_wy)
     ~~~~(     )~~~~        gap between the undeformed surfaces  h = A x^2 + B y^2
    ======(===)======       contact ellipse, semi-axes a (along x) and b (along y)
         rail   (flat along x, head radius R_ry)          delta > 0: mutual approach [m]

x is the rolling direction and y the lateral direction of the contact-patch
frame (z along the common normal, pointing from the rail into the wheel). The
principal directions of both bodies are assumed to coincide with x and y (no
relative rotation of the principal axes; the usual wheel-rail assumption).
Curvatures are positive for convex surfaces (centre of curvature inside the
body), negative for concave ones (flange root, hollow-worn tread):

    A = (rho_wx + rho_rx) / 2,   B = (rho_wy + rho_ry) / 2        [1/m], both > 0

Hertz's solution, in the form of Johnson (1985, ch. 3-4) and Timoshenko &
Goodier (1970), with e the eccentricity of the ellipse (short/long
semi-axis ratio sqrt(1 - e^2)) and K(e), E(e) the complete elliptic integrals
of the first and second kind, for A <= B (long axis along the smaller
curvature):

    B/A       = (E/(1 - e^2) - K) / (K - E)                   eccentricity equation
    m^3       = 2 E / (pi (1 - e^2)),    n = m sqrt(1 - e^2)
    c         = (3 N / (4 E* (A + B)))^(1/3),   a = m c,  b = n c
    N         = C_H delta^(3/2),   C_H = kappa E* (A + B)^(-1/2)
    kappa     = (2 pi / 3) sqrt(E / (1 - e^2)) / K^(3/2)      (kappa = 4/3 for a circle)
    p0        = 3 N / (2 pi a b)                              peak pressure
    1/E*      = (1 - nu_w^2)/E_w + (1 - nu_r^2)/E_r
    cos(theta) = |B - A| / (A + B)                            the classical table argument

For A > B the roles of m and n swap (the long axis is then lateral); kappa is
symmetric. The form a = m [3 pi N (k1 + k2) / (4 (A + B))]^(1/3),
k_i = (1 - nu_i^2)/(pi E_i), of the classical tables is the same relation,
since E* = 1/(pi (k1 + k2)).

How m, n, kappa are computed
----------------------------
Exactly (``ellipse_coefficients_exact``): the eccentricity equation is solved
for x = ln(b/a) by Newton's method with the analytic derivative, safeguarded
by bisection, started from Johnson's approximation b/a ~ (A/B)^(2/3). K(e) and
K(e) - E(e) come from the arithmetic-geometric mean (AGM) in the complementary
modulus b/a, so that neither very elongated ellipses (K large) nor nearly
circular ones (K - E small) lose digits. Typically 3-5 Newton steps, about
0.7 us a call: too slow for the hot loop, hence the table.

Fast (``ellipse_coefficients``, the one the hot loop calls): a cubic spline
(not-a-knot) of m, n, kappa over s = ln(B/A) = 2 ln(cot(theta/2)), uniform in s
on [0, 16] (theta from 90 deg down to 0.04 deg, B/A up to 8.9e6) with 512
intervals, built at import from the exact solver. Interpolation error
about 1e-9 relative (< 5e-9 checked in the tests); for B/A beyond the table
the exact solver is called. About 15 ns a call.

Units: curvatures [1/m], E* [Pa], N [N], delta [m], semi-axes [m],
C_H [N/m^1.5], p0 [Pa].

References
----------
Hertz, H. (1882). Ueber die Beruehrung fester elastischer Koerper. J. reine angew. Math. 92, 156-171.
Johnson, K.L. (1985). Contact Mechanics. Cambridge University Press, ch. 3 and 4.
Timoshenko, S.P., Goodier, J.N. (1970). Theory of Elasticity, 3rd ed., McGraw-Hill (Hertz contact).
Abramowitz, M., Stegun, I.A. (1964). Handbook of Mathematical Functions, 17.6 (AGM for K and E).
Reference table: ``../shared/reference/hertz_ellipse_coefficients.csv`` (m, n, kappa vs theta,
derived from the same relations; textbook values for comparison).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np
from scipy.interpolate import CubicSpline

from .. import kernels
from .. import params as _p

__all__ = [
    "ContactMaterial", "STEEL", "HertzContact", "curvatures_from_radii",
    "relative_curvatures", "ellipse_coefficients", "ellipse_coefficients_exact",
    "hertz_stiffness", "hertz_ellipse", "hertz_normal_contact", "contact_modulus",
]

_hertz_normal_force = kernels.get("hertz_normal_force").function

# ----------------------------------------------------------------------------- exact solution


@numba.njit(cache=True)
def _agm_K_D(kp):
    """K(e) and D = K(e) - E(e) from the complementary modulus kp = sqrt(1 - e^2) in (0, 1].

    AGM (Abramowitz & Stegun 17.6): K = pi / (2 a_N),
    K - E = K * sum_{n>=0} 2^(n-1) c_n^2 with c_0 = e, which has no cancellation.
    """
    a = 1.0
    b = kp
    s = 0.5 * (1.0 - kp) * (1.0 + kp)  # 2^-1 c_0^2, c_0^2 = e^2 written without cancellation
    weight = 0.5
    for _ in range(60):
        c = 0.5 * (a - b)
        a_next = 0.5 * (a + b)
        b = math.sqrt(a * b)
        a = a_next
        weight *= 2.0
        s += weight * c * c
        # quadratic convergence: once c < 1e-9 a, the next c^2 term and the error of a are < 1e-18
        if c <= 1e-9 * a:
            break
    K = math.pi / (2.0 * a)
    return K, K * s


@numba.njit(cache=True)
def _log_ratio_and_slope(x):
    """ln(B/A) and its derivative with respect to x = ln(b/a), for b/a = exp(x) in (0, 1]."""
    kp = math.exp(x)
    kp2 = kp * kp
    e2 = (1.0 - kp) * (1.0 + kp)
    K, D = _agm_K_D(kp)
    E = K - D
    P = (K * e2 - D) / kp2  # E/(1 - e^2) - K
    g = math.log(P / D)
    # d ln(P/D)/dx from dK/de = E/(e kp^2) - K/e, dE/de = (E - K)/e, de/dx = -kp^2/e
    dg = E / D - (2.0 * E / kp2 - K) / P
    return g, dg, K, E


@numba.njit(cache=True)
def _coefficients_long_short(s):
    """Hertz coefficients (m_long >= 1, n_short <= 1, kappa) for s = ln(B/A) >= 0 (A <= B), exact."""
    if s <= 0.0:
        return 1.0, 1.0, 4.0 / 3.0
    lo = -s  # ln(B/A) > -1.5 ln(b/a) for every ellipse, so g(-s) > s; checked below anyway
    while _log_ratio_and_slope(lo)[0] < s:
        lo *= 2.0
    hi = 0.0
    x = -2.0 * s / 3.0  # Johnson's approximation b/a = (A/B)^(2/3)
    for _ in range(100):
        g, dg, K, E = _log_ratio_and_slope(x)
        f = g - s
        if f > 0.0:  # g decreases with x: root to the right
            lo = x
        else:
            hi = x
        x_new = x - f / dg
        if not (lo < x_new < hi):
            x_new = 0.5 * (lo + hi)
        if abs(x_new - x) <= 1e-15 * (1.0 + abs(x)):
            x = x_new
            break
        x = x_new
    kp = math.exp(x)
    K, D = _agm_K_D(kp)
    E = K - D
    m = (2.0 * E / (math.pi * kp * kp)) ** (1.0 / 3.0)
    kappa = (2.0 * math.pi / 3.0) * math.sqrt(E) / kp / K**1.5
    return m, m * kp, kappa


@numba.njit(cache=True)
def ellipse_coefficients_exact(A, B):
    """Hertz coefficients m, n, kappa by solving the eccentricity equation (compiled Newton/AGM).

    Parameters
    ----------
    A : float
        Relative curvature in the rolling direction x [1/m], > 0.
    B : float
        Relative curvature in the lateral direction y [1/m], > 0.

    Returns
    -------
    m : float
        Coefficient of the semi-axis along x [-]: a = m c.
    n : float
        Coefficient of the semi-axis along y [-]: b = n c.
    kappa : float
        Stiffness coefficient [-]: C_H = kappa E* (A + B)^(-1/2).

    Notes
    -----
    No input checks (compiled hot path); A, B must be positive.

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 3-4.
    Abramowitz, M., Stegun, I.A. (1964). Handbook of Mathematical Functions, 17.6.
    """
    if A <= B:
        m, n, kappa = _coefficients_long_short(math.log(B / A))
        return m, n, kappa
    m, n, kappa = _coefficients_long_short(math.log(A / B))
    return n, m, kappa


# ----------------------------------------------------------------------------- table (fast path)

_S_MAX = 16.0      # ln(B/A) covered by the table: B/A <= 8.9e6, theta >= 0.039 deg
_N_INTERVALS = 512


def _build_table():
    s = np.linspace(0.0, _S_MAX, _N_INTERVALS + 1)
    vals = np.array([_coefficients_long_short(si) for si in s])
    coef = np.empty((_N_INTERVALS, 3, 4))
    for j in range(3):
        c = CubicSpline(s, vals[:, j], bc_type="not-a-knot").c  # shape (4, n): highest power first
        coef[:, j, :] = c.T
    return np.ascontiguousarray(coef)


_TABLE = _build_table()          # frozen into the compiled code as a constant
_H = _S_MAX / _N_INTERVALS
_INV_H = 1.0 / _H


@numba.njit(cache=True, inline="always")
def _coefficients_long_short_fast(s):
    if s >= _S_MAX:
        return _coefficients_long_short(s)
    i = int(s * _INV_H)
    t = s - i * _H
    c = _TABLE[i]
    m = ((c[0, 0] * t + c[0, 1]) * t + c[0, 2]) * t + c[0, 3]
    n = ((c[1, 0] * t + c[1, 1]) * t + c[1, 2]) * t + c[1, 3]
    kappa = ((c[2, 0] * t + c[2, 1]) * t + c[2, 2]) * t + c[2, 3]
    return m, n, kappa


@numba.njit(cache=True, inline="always")
def ellipse_coefficients(A, B):
    """Hertz coefficients m, n, kappa from the precomputed spline table (exact solver beyond it).

    Parameters
    ----------
    A : float
        Relative curvature in the rolling direction x [1/m], > 0.
    B : float
        Relative curvature in the lateral direction y [1/m], > 0.

    Returns
    -------
    m, n, kappa : float
        As in :func:`ellipse_coefficients_exact` [-]; relative difference about 1e-9.

    Notes
    -----
    No input checks (compiled hot path).

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 3-4.
    """
    if A <= B:
        m, n, kappa = _coefficients_long_short_fast(math.log(B / A))
        return m, n, kappa
    m, n, kappa = _coefficients_long_short_fast(math.log(A / B))
    return n, m, kappa


# ----------------------------------------------------------------------------- contact quantities


@numba.njit(cache=True)
def relative_curvatures(rho_wheel_x, rho_wheel_y, rho_rail_x, rho_rail_y):
    """Relative curvatures A, B [1/m] of the gap h = A x^2 + B y^2 from the principal curvatures.

    Parameters
    ----------
    rho_wheel_x, rho_wheel_y : float
        Wheel curvatures in the rolling and lateral directions [1/m]; convex > 0
        (rolling: 1/rolling radius), concave < 0 (e.g. flange root).
    rho_rail_x, rho_rail_y : float
        Rail curvatures [1/m]; 0 along a straight rail, 1/head radius laterally.

    Returns
    -------
    A, B : float
        Relative curvatures [1/m]; Hertz theory needs both > 0 (not checked here).

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 4 (geometry of non-conforming surfaces).
    """
    return 0.5 * (rho_wheel_x + rho_rail_x), 0.5 * (rho_wheel_y + rho_rail_y)


@numba.njit(cache=True)
def hertz_stiffness(A, B, E_star):
    """Hertz constant C_H [N/m^1.5] of N = C_H delta^1.5: C_H = kappa E* (A + B)^(-1/2).

    Parameters
    ----------
    A, B : float
        Relative curvatures [1/m], > 0.
    E_star : float
        Contact modulus [Pa].

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 3-4.
    """
    kappa = ellipse_coefficients(A, B)[2]
    return kappa * E_star / math.sqrt(A + B)


@numba.njit(cache=True, inline="always")
def _semi_axes(m, n, A, B, E_star, N):
    # c^3 = 3N / (4 E* (A+B));  p0 = 3N/(2 pi a b) = 3 c (4 E* (A+B)/3) / (2 pi m n), finite at N = 0
    q = 4.0 * E_star * (A + B) / 3.0
    c = np.cbrt(N / q)
    return m * c, n * c, 1.5 * c * q / (math.pi * m * n)


@numba.njit(cache=True)
def hertz_ellipse(A, B, E_star, N):
    """Contact ellipse for a given normal force: semi-axes a, b [m] and peak pressure p0 [Pa].

    Parameters
    ----------
    A, B : float
        Relative curvatures in the rolling and lateral directions [1/m], > 0.
    E_star : float
        Contact modulus [Pa].
    N : float
        Normal force [N], >= 0.

    Returns
    -------
    a : float
        Semi-axis in the rolling direction [m].
    b : float
        Semi-axis in the lateral direction [m].
    p0 : float
        Peak (centre) pressure 3N/(2 pi a b) [Pa]; 0 at N = 0.

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 3-4.
    """
    m, n, _kappa = ellipse_coefficients(A, B)
    return _semi_axes(m, n, A, B, E_star, N)


@numba.njit(cache=True, inline="always")
def hertz_normal_contact(A, B, E_star, delta, ddelta, c_n):
    """Normal force from the penetration, with damping, and the ellipse it produces.

    N = max(0, C_H delta^1.5 + c_n sqrt(delta) ddelta) for delta > 0, else 0
    (the generated kernel ``hertz_normal_force``); the semi-axes follow from the
    transmitted force N, so they shrink to zero with it.

    Parameters
    ----------
    A, B : float
        Relative curvatures [1/m], > 0.
    E_star : float
        Contact modulus [Pa].
    delta : float
        Penetration (mutual approach) [m]; <= 0 is separation.
    ddelta : float
        Penetration rate [m/s], > 0 while approaching.
    c_n : float
        Normal damping [N s/m^1.5], >= 0.

    Returns
    -------
    N : float
        Normal force [N], >= 0, pushing wheel and rail apart.
    a, b : float
        Semi-axes in the rolling and lateral directions [m]; both 0 when N = 0
        (no contact: a/b is undefined there, skip the creep forces).
    p0 : float
        Peak pressure [Pa].
    C_H : float
        Hertz constant [N/m^1.5].

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 3-4.
    """
    m, n, kappa = ellipse_coefficients(A, B)
    C_H = kappa * E_star / math.sqrt(A + B)
    N = _hertz_normal_force(delta, ddelta, C_H, c_n)
    a, b, p0 = _semi_axes(m, n, A, B, E_star, N)
    return N, a, b, p0, C_H


# ----------------------------------------------------------------------------- Python-side records


def contact_modulus(E_wheel: float, nu_wheel: float, E_rail: float, nu_rail: float) -> float:
    """Contact modulus E* [Pa]: 1/E* = (1 - nu_w^2)/E_w + (1 - nu_r^2)/E_r.

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 4.
    """
    return 1.0 / ((1.0 - nu_wheel**2) / E_wheel + (1.0 - nu_rail**2) / E_rail)


@dataclass(frozen=True)
class ContactMaterial:
    """Elastic constants of wheel and rail, and the combined constants the contact laws use.

    Parameters
    ----------
    E_wheel, E_rail : float
        Young's moduli [Pa], > 0.
    nu_wheel, nu_rail : float
        Poisson ratios [-], in [0, 0.5).
    source : params.Source
        Where the values come from.

    Notes
    -----
    ``E_star`` is the contact modulus of Hertz theory. ``G`` and ``nu`` are
    Kalker's combined shear modulus and Poisson ratio for dissimilar bodies,
    2/G = 1/G_w + 1/G_r and nu = (G/2)(nu_w/G_w + nu_r/G_r), which reduce to
    the material values for equal materials.

    References
    ----------
    Kalker, J.J. (1990). Three-dimensional Elastic Bodies in Rolling Contact. Kluwer.
    Johnson, K.L. (1985). Contact Mechanics, ch. 4.
    """

    E_wheel: float = 210e9
    nu_wheel: float = 0.3
    E_rail: float = 210e9
    nu_rail: float = 0.3
    source: _p.Source = field(default=_p.Source(
        "../shared/reference/materials_steel.csv: E = 210 GPa, nu = 0.30 (CONTACT / rail database "
        "modelling values, confirmed)"))

    def __post_init__(self):
        _p.positive("E_wheel", self.E_wheel, "Pa")
        _p.positive("E_rail", self.E_rail, "Pa")
        _p.in_range("nu_wheel", self.nu_wheel, 0.0, 0.5, high_open=True, unit="-")
        _p.in_range("nu_rail", self.nu_rail, 0.0, 0.5, high_open=True, unit="-")

    @property
    def E_star(self) -> float:
        """Contact modulus [Pa] (115.4 GPa for steel on steel)."""
        return contact_modulus(self.E_wheel, self.nu_wheel, self.E_rail, self.nu_rail)

    @property
    def G(self) -> float:
        """Combined shear modulus [Pa] (80.8 GPa for steel on steel)."""
        G_w = self.E_wheel / (2.0 * (1.0 + self.nu_wheel))
        G_r = self.E_rail / (2.0 * (1.0 + self.nu_rail))
        return 2.0 / (1.0 / G_w + 1.0 / G_r)

    @property
    def nu(self) -> float:
        """Combined Poisson ratio [-]."""
        G_w = self.E_wheel / (2.0 * (1.0 + self.nu_wheel))
        G_r = self.E_rail / (2.0 * (1.0 + self.nu_rail))
        return 0.5 * self.G * (self.nu_wheel / G_w + self.nu_rail / G_r)


STEEL = ContactMaterial()


def curvatures_from_radii(R_wheel_rolling: float, R_wheel_lateral: float, R_rail_lateral: float,
                          R_rail_rolling: float = math.inf) -> tuple[float, float]:
    """Relative curvatures A, B [1/m] from principal radii of wheel and rail.

    Parameters
    ----------
    R_wheel_rolling : float
        Wheel rolling radius [m], > 0.
    R_wheel_lateral : float
        Wheel profile radius in the lateral direction at the contact point [m];
        > 0 convex, < 0 concave, ``math.inf`` for a straight (conical) generatrix.
    R_rail_lateral : float
        Rail head radius at the contact point [m]; same sign rule.
    R_rail_rolling : float
        Rail radius along the track [m]; ``math.inf`` (default) for straight rail.

    Returns
    -------
    A, B : float
        Relative curvatures in the rolling and lateral directions [1/m].

    Raises
    ------
    ParameterError
        If a radius is zero or NaN, or the surfaces conform (A <= 0 or B <= 0),
        where Hertz theory does not apply.

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 4.
    """
    _p.positive("R_wheel_rolling", R_wheel_rolling, "m")
    rho = []
    for name, R in (("R_wheel_rolling", R_wheel_rolling), ("R_wheel_lateral", R_wheel_lateral),
                    ("R_rail_rolling", R_rail_rolling), ("R_rail_lateral", R_rail_lateral)):
        x = _p.real(name, R, "m")
        if x == 0.0:
            raise _p.ParameterError(name, R, "non-zero (use math.inf for a flat direction)", "m")
        rho.append(0.0 if math.isinf(x) else 1.0 / x)
    A, B = 0.5 * (rho[0] + rho[2]), 0.5 * (rho[1] + rho[3])
    if not A > 0.0:
        raise _p.ParameterError("A", A, "> 0 (rolling-direction curvatures conform; not a Hertz contact)", "1/m")
    if not B > 0.0:
        raise _p.ParameterError("B", B, "> 0 (lateral curvatures conform, e.g. concave wheel radius "
                                "<= rail head radius; not a Hertz contact)", "1/m")
    return A, B


@dataclass(frozen=True)
class HertzContact:
    """A solved Hertz contact: ellipse, force, penetration and pressure.

    Attributes
    ----------
    A, B : float
        Relative curvatures in the rolling and lateral directions [1/m].
    normal_force : float
        Normal force N [N].
    penetration : float
        Mutual approach delta [m], N = C_H delta^1.5.
    a, b : float
        Semi-axes in the rolling and lateral directions [m].
    max_pressure : float
        Peak pressure p0 [Pa].
    C_H : float
        Hertz constant [N/m^1.5].
    m, n, kappa : float
        Hertz coefficients [-].
    theta : float
        Auxiliary angle, cos(theta) = |B - A|/(A + B) [rad].

    References
    ----------
    Johnson, K.L. (1985). Contact Mechanics, ch. 3-4.
    """

    A: float
    B: float
    normal_force: float
    penetration: float
    a: float
    b: float
    max_pressure: float
    C_H: float
    m: float
    n: float
    kappa: float
    theta: float

    @classmethod
    def _solve(cls, A, B, material, N=None, delta=None):
        A = _p.positive("A", A, "1/m")
        B = _p.positive("B", B, "1/m")
        if not isinstance(material, ContactMaterial):
            raise _p.ParameterError("material", material, "a ContactMaterial")
        E_star = material.E_star
        m, n, kappa = ellipse_coefficients(A, B)
        C_H = kappa * E_star / math.sqrt(A + B)
        if N is None:
            N = C_H * delta**1.5
        else:
            delta = (N / C_H) ** (2.0 / 3.0)
        a, b, p0 = _semi_axes(m, n, A, B, E_star, N)
        theta = math.acos(abs(B - A) / (A + B))
        return cls(A=A, B=B, normal_force=N, penetration=delta, a=a, b=b, max_pressure=p0, C_H=C_H,
                   m=m, n=n, kappa=kappa, theta=theta)

    @classmethod
    def from_normal_force(cls, A: float, B: float, normal_force: float,
                          material: ContactMaterial = STEEL) -> "HertzContact":
        """Contact carrying ``normal_force`` [N] >= 0 between surfaces of relative curvatures A, B [1/m]."""
        N = _p.non_negative("normal_force", normal_force, "N")
        return cls._solve(A, B, material, N=N)

    @classmethod
    def from_penetration(cls, A: float, B: float, penetration: float,
                         material: ContactMaterial = STEEL) -> "HertzContact":
        """Contact at mutual approach ``penetration`` [m] >= 0 (use the kernel for separation)."""
        d = _p.non_negative("penetration", penetration, "m")
        return cls._solve(A, B, material, delta=d)
