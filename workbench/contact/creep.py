"""Tangential wheel-rail contact forces from creepages: Kalker linear, Polach, Shen-Hedrick-Elkins, FASTSIM.

::

                 z (normal, rail -> wheel)
                 |   Mz (spin moment)
        y <------o                 contact ellipse: a along x, b along y
                  \\
                   x (rolling direction)     forces Fx, Fy, Mz act ON THE WHEEL, FROM THE RAIL

Sign convention. The contact-patch frame has x along the rolling direction,
z along the contact normal pointing from the rail into the wheel, y = z x x
(for a wheel on the rail top with x forward: y to the left, z up, as the
workbench's axes). Creepages are the relative velocity of the wheel material
with respect to the rail material at the contact point, divided by the rolling
speed V:

    xi_x = (v_wx - v_rx) / V,   xi_y = (v_wy - v_ry) / V,   phi = (Omega_wz - Omega_rz) / V  [1/m]

The forces on the wheel oppose the slip: for small creepages (Kalker's linear
theory, c = sqrt(a b), G combined shear modulus)

    Fx = -G c^2 C11 xi_x
    Fy = -G c^2 (C22 xi_y + c C23 phi)
    Mz =  G c^3 (C23 xi_y - c C33 phi)

so a positive spin gives a negative lateral force. A braking wheel
(omega r < V) has xi_x > 0 and Fx < 0.

Models
------
``kalker_linear``        no saturation (reference at small creepage).
``polach``               Polach (1999): closed form F = (2 mu N/pi)(k_A eps/(1 + (k_A eps)^2) + atan(k_S eps)),
                         eps = G pi a b c_jj s_C /(4 mu N), with Polach's spin term F_yS (his K_M
                         simplifies exactly to K_M = -(2/3) eps_M/(1 + eps_M^2)^2) and his combined
                         creepage s_C; k_A = k_S = 1 is the 1999 model, k_A <= k_S <= 1 the reduction
                         of the initial slope of Polach (2005). No spin moment (Polach gives none).
``shen_hedrick_elkins``  Kalker's linear forces scaled by F'/F, F' = mu N (beta - beta^2/3 + beta^3/27)
                         for beta = F/(mu N) < 3, mu N above; the same factor is applied to Mz
                         (an assumption: the 1983 paper treats forces).
``fastsim``              Kalker's simplified theory (1982), three flexibilities L1, L2, L3 chosen so that
                         FASTSIM reproduces C11, C22, C23 at small creepage; parabolic pressure
                         (the simplified theory's own), normalised so the element pressures carry
                         exactly N; ny strips across 2b, nx elements per strip from the leading edge
                         (default 20 x 20); traction saturated element by element along the direction
                         of the trial traction.

The saturated models keep |(Fx, Fy)| <= mu N: Shen-Hedrick-Elkins by
construction, FASTSIM because every element traction is bounded, Polach
because for xi_y and phi a of the same sign his creep and spin terms are each
bounded by mu N times the share of s_C they stand for (for opposite signs
checked by random sampling in the tests). One exception is
published: with k_A < k_S the 2005 expression approaches mu N from above at
large eps (by (2/pi)(1/k_A - 1/k_S)/eps asymptotically). Under pure spin,
Polach and FASTSIM give a lateral force that peaks below mu N and decays as
the patch slides in rotation; Shen-Hedrick-Elkins saturates it at mu N (the
known overestimate of that model). The friction coefficient mu is an argument
of every call, so it can change per wheel and per time step.

Differences to expect between the saturated models (pure longitudinal or
lateral creepage, F/(mu N) against beta = G a b C11 |xi|/(mu N)): the curves
depend on beta only; FASTSIM and Shen-Hedrick-Elkins differ by at most about
0.011 mu N, FASTSIM and Polach by at most about 0.043 mu N (Polach above
FASTSIM near beta = 0.8, below it near saturation, which FASTSIM reaches at
beta = 3 and Polach only asymptotically).

Kalker coefficients
-------------------
``kalker_coefficients(a_over_b, nu)``: the table of Kalker (1990, Table E.3) for
nu = 0, 0.25, 0.5 as transcribed in CONTACT's routine ``linrol`` (C11, C22, C23;
confirmed), plus C33 from Kalker's 1967 table as reproduced in textbooks
(UNCONFIRMED, see ``../shared/reference/kalker_creep_coefficients.csv``). The
19 rows a/b = 0.1 ... 1 and b/a = 0.9 ... 0.1 are laid on one uniform axis
t = a/b (a <= b) or t = 2 - b/a (a > b), t in [0.1, 1.9], which is C1 across
a = b. Each column's 1/Cij is interpolated in t by a monotone piecewise-cubic
Hermite interpolant (PCHIP, Fritsch-Carlson: C1, no overshoot between nodes),
and in nu by the quadratic interpolation of 1/Cij through nu = 0, 0.25, 0.5
that CONTACT uses (it reproduces the csv's derived nu = 0.3 columns). CONTACT
itself interpolates linearly in a/b within each half of the table; PCHIP gives
the same node values with a continuous slope. Beyond the table (g = a/b < 0.1
or g = b/a < 0.1) CONTACT's asymptotes for C11, C22, C23 are used, multiplied
by a correction that makes them continuous with the table at g = 0.1 and fades
linearly to 1 as g -> 0 (CONTACT switches with a jump of up to 6%); C33 is
extended by the power law through its last two table values.

Units: creepages [-], spin [1/m], semi-axes [m], G [Pa], N [N], forces [N], Mz [N m].

References
----------
Kalker, J.J. (1967). On the rolling contact of two elastic bodies in the presence of dry friction. Thesis, TH Delft.
Kalker, J.J. (1982). A fast algorithm for the simplified theory of rolling contact. Vehicle System Dynamics 11, 1-13.
Kalker, J.J. (1990). Three-dimensional Elastic Bodies in Rolling Contact. Kluwer, Table E.3.
Shen, Z.Y., Hedrick, J.K., Elkins, J.A. (1983). A comparison of alternative creep force models for rail vehicle
    dynamic analysis. Proc. 8th IAVSD Symposium, Cambridge MA, Swets & Zeitlinger, 591-605.
Polach, O. (1999). A fast wheel-rail forces calculation computer code. Vehicle System Dynamics 33 (Suppl.),
    728-739 (Proc. 16th IAVSD Symposium, published 2000).
Polach, O. (2005). Creep forces in simulations of traction vehicles running on adhesion limit. Wear 258, 992-1000.
Vollebregt, E.A.H., Kalker, J.J., CONTACT (open source, Apache-2.0), module m_hertz, routines linrol, simpflex.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np
from scipy.interpolate import PchipInterpolator

from .. import params as _p
from .hertz import STEEL, ContactMaterial

__all__ = [
    "MODELS", "KalkerCoefficients", "PolachParameters", "FastsimParameters", "CreepForces", "creep_forces",
    "kalker_coefficients", "kalker_linear", "polach", "shen_hedrick_elkins", "fastsim", "creep_forces_kernel",
    "polach_falling_friction", "C33_STATUS",
]

MODELS = ("kalker_linear", "polach", "shen_hedrick_elkins", "fastsim")
MODEL_CODES = {name: i for i, name in enumerate(MODELS)}

C33_STATUS = ("unconfirmed: C33 recalled from Kalker's 1967 thesis table as reproduced in railway textbooks "
              "(e.g. Garg & Dukkipati 1984), not found in a searchable source")

# ----------------------------------------------------------------------------- Kalker table
# Kalker (1990) Table E.3 via CONTACT linrol (C11, C22, C23), C33 unconfirmed; copied from
# ../shared/reference/kalker_creep_coefficients.csv (columns nu = 0, 0.25, 0.5). The cell
# C23(a/b = 0.8, nu = 0.25) = 1.25 is flagged unconfirmed there (consistent with its neighbours).
# Row order: a/b = 0.1 ... 1.0, then b/a = 0.9 ... 0.1, i.e. t = 0.1, 0.2, ..., 1.9.
_KALKER_ROWS = np.array([
    # C11 (nu 0, .25, .5)   C22                  C23                   C33 (unconfirmed)
    [2.51, 3.31, 4.85, 2.51, 2.52, 2.53, 0.334, 0.473, 0.731, 6.42, 8.28, 11.7],
    [2.59, 3.37, 4.81, 2.59, 2.63, 2.66, 0.483, 0.603, 0.809, 3.46, 4.27, 5.66],
    [2.68, 3.44, 4.80, 2.68, 2.75, 2.81, 0.607, 0.715, 0.889, 2.49, 2.96, 3.72],
    [2.78, 3.53, 4.82, 2.78, 2.88, 2.98, 0.720, 0.823, 0.977, 2.02, 2.32, 2.77],
    [2.88, 3.62, 4.83, 2.88, 3.01, 3.14, 0.827, 0.929, 1.07, 1.74, 1.93, 2.22],
    [2.98, 3.72, 4.91, 2.98, 3.14, 3.31, 0.930, 1.03, 1.18, 1.56, 1.68, 1.86],
    [3.09, 3.81, 4.97, 3.09, 3.28, 3.48, 1.03, 1.14, 1.29, 1.43, 1.50, 1.60],
    [3.19, 3.91, 5.05, 3.19, 3.41, 3.65, 1.13, 1.25, 1.40, 1.34, 1.37, 1.42],
    [3.29, 4.01, 5.12, 3.29, 3.54, 3.82, 1.23, 1.36, 1.51, 1.27, 1.27, 1.27],
    [3.40, 4.12, 5.20, 3.40, 3.67, 3.98, 1.33, 1.47, 1.63, 1.21, 1.19, 1.16],
    [3.51, 4.22, 5.30, 3.51, 3.81, 4.16, 1.44, 1.59, 1.77, 1.16, 1.11, 1.06],
    [3.65, 4.36, 5.42, 3.65, 3.99, 4.39, 1.58, 1.75, 1.94, 1.10, 1.04, 0.954],
    [3.82, 4.54, 5.58, 3.82, 4.21, 4.67, 1.76, 1.95, 2.18, 1.05, 0.965, 0.852],
    [4.06, 4.78, 5.80, 4.06, 4.50, 5.04, 2.01, 2.23, 2.50, 1.01, 0.892, 0.751],
    [4.37, 5.10, 6.11, 4.37, 4.90, 5.56, 2.35, 2.62, 2.96, 0.958, 0.819, 0.65],
    [4.84, 5.57, 6.57, 4.84, 5.48, 6.31, 2.88, 3.24, 3.70, 0.912, 0.747, 0.549],
    [5.57, 6.34, 7.34, 5.57, 6.40, 7.51, 3.79, 4.32, 5.01, 0.868, 0.674, 0.446],
    [6.96, 7.78, 8.82, 6.96, 8.14, 9.79, 5.72, 6.63, 7.89, 0.828, 0.601, 0.341],
    [10.7, 11.7, 12.9, 10.7, 12.8, 16.0, 12.2, 14.6, 18.0, 0.795, 0.526, 0.228],
])
KALKER_T = np.round(np.arange(1, 20) * 0.1, 10)   # the table axis t (see module docstring)
KALKER_NU = np.array([0.0, 0.25, 0.5])


def kalker_table() -> np.ndarray:
    """The tabulated Kalker coefficients, shape (4, 3, 19): (C11, C22, C23, C33) x nu (0, 0.25, 0.5) x t."""
    return _KALKER_ROWS.T.reshape(4, 3, 19).copy()


def _build_pchip():
    table = kalker_table()
    coef = np.empty((4, 3, 18, 4))
    for k in range(4):
        for j in range(3):
            # PCHIP of 1/C (monotone iff C is), so the quadratic in nu below needs no division per column
            coef[k, j] = PchipInterpolator(KALKER_T, 1.0 / table[k, j]).c.T  # local cubic, highest power first
    return np.ascontiguousarray(coef)


_KC = _build_pchip()   # frozen into the compiled code as a constant
_LN4 = math.log(4.0)


@numba.njit(cache=True, inline="always")
def _table_coefficients(t, nu):
    """C11, C22, C23, C33 from the PCHIP table of 1/C at axis value t in [0.1, 1.9], quadratic in nu."""
    i = int((t - 0.1) * 10.0)
    if i < 0:
        i = 0
    elif i > 17:
        i = 17
    u = t - 0.1 * (i + 1)
    # Lagrange weights through nu = 0, 0.25, 0.5, applied to 1/C (CONTACT linrol)
    w0 = 8.0 * (nu - 0.25) * (nu - 0.5)
    w1 = -16.0 * nu * (nu - 0.5)
    w2 = 8.0 * nu * (nu - 0.25)
    out0 = 0.0
    out1 = 0.0
    out2 = 0.0
    out3 = 0.0
    for k in range(4):
        r = 0.0
        for j in range(3):
            c = _KC[k, j, i]
            inv_c = ((c[0] * u + c[1]) * u + c[2]) * u + c[3]
            w = w0 if j == 0 else (w1 if j == 1 else w2)
            r += w * inv_c
        if k == 0:
            out0 = 1.0 / r
        elif k == 1:
            out1 = 1.0 / r
        elif k == 2:
            out2 = 1.0 / r
        else:
            out3 = 1.0 / r
    return out0, out1, out2, out3


@numba.njit(cache=True)
def _asymptotes(g, nu, a_longer):
    """CONTACT linrol asymptotes of C11, C22, C23 for g = min(a/b, b/a) -> 0."""
    if not a_longer:   # a < b, g = a/b
        c11 = math.pi**2 / (4.0 * (1.0 - nu))
        c22 = math.pi**2 / 4.0
        c23 = math.pi * math.sqrt(g) / (3.0 * (1.0 - nu)) * (1.0 + nu * (math.log(16.0 / g) - 5.0))
    else:              # a > b, g = b/a
        L = math.log(16.0 / (g * g))
        c11 = 2.0 * math.pi / ((L - 2.0 * nu) * g) * (1.0 + (3.0 - _LN4) / (L - 2.0 * nu))
        d = (1.0 - nu) * L + 2.0 * nu
        c22 = 2.0 * math.pi / g * (1.0 + (1.0 - nu) * (3.0 - _LN4) / d) / d
        c23 = 2.0 * math.pi / (3.0 * g**1.5 * ((1.0 - nu) * L - 2.0 + 4.0 * nu))
    return c11, c22, c23


@numba.njit(cache=True, inline="always")
def kalker_coefficients(a_over_b, nu):
    """Kalker's linear creep coefficients C11, C22, C23, C33 [-] for an ellipse a/b and Poisson ratio nu.

    Parameters
    ----------
    a_over_b : float
        Semi-axis ratio, a along the rolling direction [-], > 0.
    nu : float
        Combined Poisson ratio [-], in [0, 0.5).

    Returns
    -------
    C11, C22, C23, C33 : float
        Coefficients [-]. C33 is UNCONFIRMED (see ``C33_STATUS``).

    Notes
    -----
    Interpolation scheme in the module docstring. No input checks (compiled hot
    path); use :meth:`KalkerCoefficients.at` from Python.

    References
    ----------
    Kalker, J.J. (1990). Three-dimensional Elastic Bodies in Rolling Contact. Kluwer, Table E.3.
    Vollebregt, E.A.H., Kalker, J.J., CONTACT, routine linrol (interpolation in nu, asymptotes).
    """
    if a_over_b <= 1.0:
        g = a_over_b
        t = g
        a_longer = False
    else:
        g = 1.0 / a_over_b
        t = 2.0 - g
        a_longer = True
    if g >= 0.1:
        return _table_coefficients(t, nu)
    # beyond the table: asymptotes made continuous at g = 0.1, correction fading linearly as g -> 0
    t_end = 1.9 if a_longer else 0.1
    t_in = 1.8 if a_longer else 0.2
    e11, e22, e23, e33 = _table_coefficients(t_end, nu)
    _i11, _i22, _i23, i33 = _table_coefficients(t_in, nu)
    s11, s22, s23 = _asymptotes(0.1, nu, a_longer)
    c11, c22, c23 = _asymptotes(g, nu, a_longer)
    w = g / 0.1
    c11 *= 1.0 + (e11 / s11 - 1.0) * w
    c22 *= 1.0 + (e22 / s22 - 1.0) * w
    c23 *= 1.0 + (e23 / s23 - 1.0) * w
    # C33: power law through the last two table values (g = 0.1 and 0.2)
    p = math.log(e33 / i33) / math.log(0.5)
    c33 = e33 * w**p
    return c11, c22, c23, c33


# ----------------------------------------------------------------------------- force laws


@numba.njit(cache=True)
def kalker_linear(xi_x, xi_y, phi, a, b, G, C11, C22, C23, C33):
    """Kalker's linear theory: forces on the wheel for small creepages, no saturation.

    Parameters
    ----------
    xi_x, xi_y : float
        Longitudinal and lateral creepage [-].
    phi : float
        Spin creepage [1/m].
    a, b : float
        Semi-axes in the rolling and lateral directions [m].
    G : float
        Combined shear modulus [Pa].
    C11, C22, C23, C33 : float
        Kalker coefficients [-] (C33 unconfirmed).

    Returns
    -------
    Fx, Fy : float
        Tangential forces on the wheel in the patch frame [N].
    Mz : float
        Spin moment on the wheel about the contact normal [N m].

    References
    ----------
    Kalker, J.J. (1967). Thesis, TH Delft; Kalker, J.J. (1990), Table E.3.
    """
    c2 = a * b
    c = math.sqrt(c2)
    Fx = -G * c2 * C11 * xi_x
    Fy = -G * c2 * (C22 * xi_y + c * C23 * phi)
    Mz = G * c2 * c * (C23 * xi_y - c * C33 * phi)
    return Fx, Fy, Mz


@numba.njit(cache=True)
def polach(xi_x, xi_y, phi, N, mu, a, b, G, C11, C22, C23, k_A, k_S):
    """Polach's saturated creep forces with spin (1999), optionally with the 2005 slope reductions.

    Parameters
    ----------
    xi_x, xi_y : float
        Longitudinal and lateral creepage [-].
    phi : float
        Spin creepage [1/m].
    N : float
        Normal force [N], >= 0.
    mu : float
        Friction coefficient [-], >= 0 (Polach's maximal adhesion coefficient).
    a, b : float
        Semi-axes in the rolling and lateral directions [m].
    G : float
        Combined shear modulus [Pa].
    C11, C22, C23 : float
        Kalker coefficients [-].
    k_A, k_S : float
        Reduction factors of the initial slope in the adhesion and slip areas (Polach 2005) [-];
        1, 1 gives the 1999 model.

    Returns
    -------
    Fx, Fy : float
        Tangential forces on the wheel [N] (sign convention of the module).

    Notes
    -----
    s = |(xi_x, xi_y)|; the spin enters the combined creepage through
    s_yC = xi_y + phi a when that increases |xi_y|, else xi_y, and
    s_C = |(xi_x, s_yC)|. Polach's
    K_M = |eps_M| (d^3/3 - d^2/2 + 1/6) - sqrt((1 - d^2)^3)/3, d = (eps_M^2 - 1)/(eps_M^2 + 1),
    equals -(2/3) eps_M / (1 + eps_M^2)^2 identically; that form is used (no cancellation).
    Zero creepage or mu N = 0 give zero force (the exact limits).

    References
    ----------
    Polach, O. (1999). Vehicle System Dynamics 33 (Suppl.), 728-739, eqs. for F, eps, F_yS, K_M, s_C.
    Polach, O. (2005). Wear 258, 992-1000 (k_A, k_S).
    """
    muN = mu * N
    if muN <= 0.0:
        return 0.0, 0.0
    s_yC = xi_y
    if abs(xi_y + phi * a) > abs(xi_y):
        s_yC = xi_y + phi * a
    s_C = math.sqrt(xi_x * xi_x + s_yC * s_yC)
    if s_C == 0.0:
        return 0.0, 0.0
    s = math.sqrt(xi_x * xi_x + xi_y * xi_y)
    if s > 0.0:
        c_jj = math.sqrt((C11 * xi_x) ** 2 + (C22 * xi_y) ** 2) / s
    else:
        c_jj = C22  # pure spin: the creep-force part is multiplied by xi/s_C = 0 anyway
    eps = G * math.pi * a * b * c_jj * s_C / (4.0 * muN)
    kae = k_A * eps
    F = (2.0 * muN / math.pi) * (kae / (1.0 + kae * kae) + math.atan(k_S * eps))
    k_spin = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
    eps_M = 8.0 * b * math.sqrt(a * b) * G * C23 * abs(s_yC) / (3.0 * k_spin * muN)
    q = 1.0 + eps_M * eps_M
    # F_yS = (9/16) a mu N k_spin K_M phi / s_C with K_M = -(2/3) eps_M / q^2
    F_yS = -0.375 * a * muN * k_spin * eps_M / (q * q) * phi / s_C
    return -F * xi_x / s_C, -F * xi_y / s_C + F_yS


@numba.njit(cache=True)
def shen_hedrick_elkins(xi_x, xi_y, phi, N, mu, a, b, G, C11, C22, C23, C33):
    """Shen-Hedrick-Elkins saturation of Kalker's linear forces (and of Mz, by the same factor).

    Parameters
    ----------
    xi_x, xi_y, phi, a, b, G, C11, C22, C23, C33 : float
        As in :func:`kalker_linear`.
    N : float
        Normal force [N], >= 0.
    mu : float
        Friction coefficient [-], >= 0.

    Returns
    -------
    Fx, Fy : float
        Tangential forces on the wheel [N].
    Mz : float
        Spin moment [N m] (linear Mz times the force reduction factor; an assumption).

    Notes
    -----
    beta = |F_lin| / (mu N); F = mu N (beta - beta^2/3 + beta^3/27) for beta < 3,
    mu N beyond; the reduction factor F/|F_lin| = 1 - beta/3 + beta^2/27 needs
    no division by |F_lin|.

    References
    ----------
    Shen, Z.Y., Hedrick, J.K., Elkins, J.A. (1983). Proc. 8th IAVSD Symposium, 591-605.
    """
    Fx, Fy, Mz = kalker_linear(xi_x, xi_y, phi, a, b, G, C11, C22, C23, C33)
    muN = mu * N
    if muN <= 0.0:
        return 0.0, 0.0, 0.0
    F_lin = math.sqrt(Fx * Fx + Fy * Fy)
    beta = F_lin / muN
    if beta < 3.0:
        r = 1.0 - beta / 3.0 + beta * beta / 27.0
    else:
        r = muN / F_lin
    return r * Fx, r * Fy, r * Mz


@numba.njit(cache=True)
def fastsim(xi_x, xi_y, phi, N, mu, a, b, G, C11, C22, C23, nx, ny):
    """Kalker's FASTSIM (simplified theory) on ny strips x nx elements; forces and spin moment.

    Parameters
    ----------
    xi_x, xi_y, phi, a, b, G, C11, C22, C23 : float
        As in :func:`kalker_linear`.
    N : float
        Normal force [N], >= 0.
    mu : float
        Friction coefficient [-], >= 0.
    nx : int
        Elements per strip in the rolling direction (20 typical).
    ny : int
        Strips across the width 2b (20 typical).

    Returns
    -------
    Fx, Fy : float
        Tangential forces on the wheel [N].
    Mz : float
        Spin moment on the wheel [N m] (FASTSIM's own; it does not reproduce C33).

    Notes
    -----
    Flexibilities L1 = 8a/(3 G C11), L2 = 8a/(3 G C22), L3 = pi a sqrt(a/b)/(4 G C23).
    Along a strip at y, from the leading edge x = a(y), the elastic traction grows as
    p_x = (xi_x/L1 - phi y/L3)(x - a(y)), p_y = xi_y/L2 (x - a(y)) + phi/(2 L3)(x^2 - a(y)^2),
    evaluated at element centres; where |p| exceeds mu p_z it is scaled back to mu p_z.
    p_z is the parabolic pressure of the simplified theory, scaled so that the element
    pressures sum to N, which makes |F| <= mu N hold exactly for the discrete sum.
    No allocation.

    References
    ----------
    Kalker, J.J. (1982). A fast algorithm for the simplified theory of rolling contact.
    Vehicle System Dynamics 11, 1-13.
    """
    L1 = 8.0 * a / (3.0 * G * C11)
    L2 = 8.0 * a / (3.0 * G * C22)
    L3 = math.pi * a * math.sqrt(a / b) / (4.0 * G * C23)
    kx = xi_x / L1
    ky = xi_y / L2
    ks = phi / L3
    dy = 2.0 * b / ny
    inv_nx = 1.0 / nx
    # element weights (1 - eta^2)(1 - t^2), t = x/a(y) at element centres; their integral W
    s_t = 0.0
    for i in range(nx):
        t = 1.0 - (2.0 * i + 1.0) / nx
        s_t += 1.0 - t * t
    W = 0.0
    for j in range(ny):
        eta = -1.0 + (2.0 * j + 1.0) / ny
        one_m = 1.0 - eta * eta
        W += one_m * (2.0 * a * math.sqrt(one_m) / nx)
    W *= s_t * dy
    g_scale = mu * N / W
    Fx = 0.0
    Fy = 0.0
    Mz = 0.0
    for j in range(ny):
        eta = -1.0 + (2.0 * j + 1.0) / ny
        y = b * eta
        one_m = 1.0 - eta * eta
        aj = a * math.sqrt(one_m)
        dx = 2.0 * aj / nx
        dA = dx * dy
        cx = kx - ks * y
        px = 0.0
        py = 0.0
        x_prev = aj
        g_strip = g_scale * one_m
        for i in range(nx):
            t = 1.0 - (2.0 * i + 1.0) * inv_nx  # x / a(y), the same for every strip
            x = aj * t
            step = x - x_prev
            px += cx * step
            py += (ky + 0.5 * ks * (x + x_prev)) * step
            bound = g_strip * (1.0 - t * t)
            pt2 = px * px + py * py
            if pt2 > bound * bound:  # slip: traction on the bound, along the trial traction
                scale = bound / math.sqrt(pt2)
                px *= scale
                py *= scale
            Fx += px * dA
            Fy += py * dA
            Mz += (x * py - y * px) * dA
            x_prev = x
    return Fx, Fy, Mz


@numba.njit(cache=True)
def creep_forces_kernel(model, xi_x, xi_y, phi, N, mu, a, b, G, C11, C22, C23, C33, k_A, k_S, nx, ny):
    """Dispatch to one creep model by its code (``MODEL_CODES``); returns (Fx, Fy, Mz).

    Parameters
    ----------
    model : int
        0 kalker_linear, 1 polach (Mz = 0: Polach gives no spin moment),
        2 shen_hedrick_elkins, 3 fastsim.
    xi_x, xi_y, phi, N, mu, a, b, G, C11, C22, C23, C33, k_A, k_S, nx, ny
        As in the model functions; unused ones are ignored.

    Returns
    -------
    Fx, Fy : float
        Tangential forces on the wheel [N].
    Mz : float
        Spin moment [N m].

    References
    ----------
    See the model functions.
    """
    if model == 0:
        return kalker_linear(xi_x, xi_y, phi, a, b, G, C11, C22, C23, C33)
    if model == 1:
        Fx, Fy = polach(xi_x, xi_y, phi, N, mu, a, b, G, C11, C22, C23, k_A, k_S)
        return Fx, Fy, 0.0
    if model == 2:
        return shen_hedrick_elkins(xi_x, xi_y, phi, N, mu, a, b, G, C11, C22, C23, C33)
    return fastsim(xi_x, xi_y, phi, N, mu, a, b, G, C11, C22, C23, nx, ny)


@numba.njit(cache=True)
def polach_falling_friction(mu_0, A_ratio, B_decay, slip_speed):
    """Friction coefficient falling with slip speed, mu = mu_0 ((1 - A) exp(-B w) + A).

    Parameters
    ----------
    mu_0 : float
        Maximum friction coefficient at zero slip [-].
    A_ratio : float
        Ratio of the limit friction at infinite slip to mu_0 [-].
    B_decay : float
        Coefficient of exponential friction decrease [s/m].
    slip_speed : float
        Magnitude of the slip velocity w = V |s_C| [m/s].

    References
    ----------
    Polach, O. (2005). Wear 258, 992-1000.
    """
    return mu_0 * ((1.0 - A_ratio) * math.exp(-B_decay * abs(slip_speed)) + A_ratio)


# ----------------------------------------------------------------------------- Python-side records


@dataclass(frozen=True)
class KalkerCoefficients:
    """Kalker's linear creep coefficients for one ellipse shape and Poisson ratio.

    Attributes
    ----------
    C11, C22, C23 : float
        Coefficients [-] from Kalker (1990) Table E.3 (via CONTACT linrol).
    C33 : float
        Coefficient [-], UNCONFIRMED (``C33_STATUS``).
    a_over_b : float
        Semi-axis ratio [-].
    nu : float
        Poisson ratio [-].

    References
    ----------
    Kalker, J.J. (1990). Three-dimensional Elastic Bodies in Rolling Contact. Kluwer, Table E.3.
    """

    C11: float
    C22: float
    C23: float
    C33: float
    a_over_b: float
    nu: float
    c33_status: str = C33_STATUS

    @classmethod
    def at(cls, a_over_b: float, nu: float) -> "KalkerCoefficients":
        """Coefficients at a/b [-] > 0 and nu [-] in [0, 0.5)."""
        g = _p.positive("a_over_b", a_over_b, "-")
        v = _p.in_range("nu", nu, 0.0, 0.5, high_open=True, unit="-")
        C11, C22, C23, C33 = kalker_coefficients(g, v)
        return cls(C11=C11, C22=C22, C23=C23, C33=C33, a_over_b=g, nu=v)


@dataclass(frozen=True)
class PolachParameters:
    """Reduction factors of Polach's creep-force law.

    Parameters
    ----------
    k_A : float
        Reduction of Kalker's coefficient in the area of adhesion [-], in (0, 1].
    k_S : float
        Reduction in the area of slip [-], in [k_A, 1].
    source : params.Source

    References
    ----------
    Polach, O. (2005). Wear 258, 992-1000 (k_A <= k_S <= 1; 1, 1 reproduces Polach 1999).
    """

    k_A: float = 1.0
    k_S: float = 1.0
    source: _p.Source = field(default=_p.Source("Polach (1999): no reduction (k_A = k_S = 1)"))

    def __post_init__(self):
        _p.in_range("k_A", self.k_A, 0.0, 1.0, low_open=True, unit="-")
        _p.in_range("k_S", self.k_S, self.k_A, 1.0, unit="-")


@dataclass(frozen=True)
class FastsimParameters:
    """FASTSIM discretisation: ``ny`` strips across the ellipse, ``nx`` elements along each strip."""

    nx: int = 20
    ny: int = 20

    def __post_init__(self):
        for name in ("nx", "ny"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 1 <= v <= 1000:
                raise _p.ParameterError(name, v, "an integer in [1, 1000]")


@dataclass(frozen=True)
class CreepForces:
    """Tangential forces on the wheel, from the rail, in the contact-patch frame.

    Attributes
    ----------
    Fx : float
        Longitudinal force [N].
    Fy : float
        Lateral force [N].
    Mz : float
        Spin moment about the contact normal [N m] (0 for Polach: not part of the method).
    model : str
        The creep model used.
    """

    Fx: float
    Fy: float
    Mz: float
    model: str


def creep_forces(xi_x: float, xi_y: float, phi: float, *, a: float, b: float, normal_force: float, mu: float,
                 material: ContactMaterial = STEEL, model: str = "polach",
                 polach_params: PolachParameters = PolachParameters(),
                 fastsim_params: FastsimParameters = FastsimParameters()) -> CreepForces:
    """Creep forces of one contact from its creepages, ellipse, load and friction (validated).

    Parameters
    ----------
    xi_x, xi_y : float
        Longitudinal and lateral creepage [-].
    phi : float
        Spin creepage [1/m].
    a, b : float
        Semi-axes in the rolling and lateral directions [m], > 0.
    normal_force : float
        Normal force [N], >= 0.
    mu : float
        Friction coefficient [-], >= 0.
    material : ContactMaterial
        Gives G and nu (Kalker's combined constants).
    model : str
        One of ``MODELS``.
    polach_params, fastsim_params
        Model parameters.

    Returns
    -------
    CreepForces

    References
    ----------
    See the module docstring.
    """
    xs = [_p.finite(n, v, u) for n, v, u in (("xi_x", xi_x, "-"), ("xi_y", xi_y, "-"), ("phi", phi, "1/m"))]
    a = _p.positive("a", a, "m")
    b = _p.positive("b", b, "m")
    N = _p.non_negative("normal_force", normal_force, "N")
    mu = _p.non_negative("mu", mu, "-")
    _p.choice("model", model, MODELS)
    if not isinstance(material, ContactMaterial):
        raise _p.ParameterError("material", material, "a ContactMaterial")
    k = KalkerCoefficients.at(a / b, material.nu)
    Fx, Fy, Mz = creep_forces_kernel(MODEL_CODES[model], xs[0], xs[1], xs[2], N, mu, a, b, material.G,
                                     k.C11, k.C22, k.C23, k.C33, polach_params.k_A, polach_params.k_S,
                                     fastsim_params.nx, fastsim_params.ny)
    return CreepForces(Fx=float(Fx), Fy=float(Fy), Mz=float(Mz), model=model)
