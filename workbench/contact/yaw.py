r"""Contact points of a yawed wheelset on straight track, by direct 3-D search, to quantify the yaw effect.

The contact tables of ``geometry`` are computed at zero yaw, in the vertical
plane through the axle. A wheelset yawed by psi (rotation about the vertical,
+ nose to the left) touches the rail off that plane: each wheel is a surface of
revolution about the yawed axle and the rail, on straight track, a prism along
x. This module finds the contact points of that exact geometry and compares
them with the zero-yaw ones, so that the tables' neglect of yaw is measured,
not assumed (the numbers are in the ``geometry`` module docstring).

Model (track frame x forward, y left, z up; canonical left wheel, the right one
mirrored). The wheelset centre is at (0, shift, r0 + z), its orientation
R = Rz(psi) Rx(phi). The wheel circle at wheelset-frame lateral coordinate u
has radius rho(u) (the prepared wheel curve of ``ContactGeometry``); its point
at angle theta from the bottom is

    P(u, theta) = centre + R (rho sin(theta), u, -rho cos(theta)).

The vertical gap to the prismatic rail is G(u, theta) = P_z - z_rail(P_y), with
the rail's smooth Hermite curve of ``geometry``. For each wheel node the
smallest gap over theta is found (grid of 121 over |theta| <= 0.15 rad, i.e.
leads up to 70 mm, then golden section); separate local minima of that curve along the
wheel (prominence ``min_prominence`` as in ``geometry``) are the candidates,
each refined in (u, theta) by nested golden sections. A candidate's contact
angle is the rail's profile angle at P_y (the rail normal lies in the y-z plane
of a prism), its rolling radius rho(u), its lead the x of P. At psi = 0 the
search reduces to theta = 0 and reproduces ``ContactGeometry.contacts``.

First-order check: tangency of the yawed circle on the rail gives the lead
x_c = r tan(delta) sin(psi) (left wheel, + forward), the formula ``steady``
uses; the 3-D search agrees to O(psi^2).

References
----------
J.J. Kalker, Three-dimensional elastic bodies in rolling contact, Kluwer 1990, ch. 1
(wheel-rail contact geometry of a yawed wheelset). A.H. Wickens, Fundamentals of rail
vehicle dynamics, Swets & Zeitlinger 2003, sec. 2.2 (contact point lead under yaw).
S. Iwnicki (ed.), Handbook of railway vehicle dynamics, CRC 2006, ch. 4 (contact locus).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from workbench.contact.geometry import (C_TH, C_Y, C_YP, C_Z, MAX_ROLL, P_HR, P_HW, P_PROM, P_R0, ContactGeometry,
                                        profile_z_at)
from workbench.params import in_range

__all__ = ["MAX_YAW_SEARCH", "YawedPoint", "yawed_contacts"]

MAX_YAW_SEARCH = 0.05
"""Largest |yaw| [rad] searched (leads up to ~70 mm at 70 deg flange contact stay inside |theta| <= 0.15)."""

_THETA_MAX = 0.15
_N_THETA = 121
_GOLD = 0.5 * (math.sqrt(5.0) - 1.0)


@numba.njit(cache=True)
def _gap(W, R, par, shift, roll, yaw, z, u, theta):
    """(gap, lead, P_y, P_z, rho, rail angle, wheel profile angle, y_wheel) of circle u at angle theta.

    The lead is the x of P relative to the centre of its wheel circle (the axle point at u), + forward."""
    hw, hr, r0 = par[P_HW], par[P_HR], par[P_R0]
    iw, tw, zw, thw = profile_z_at(W[:, C_Y], W[:, C_Z], W[:, C_TH], hw, u)
    rho = -zw
    cr, sr = math.cos(roll), math.sin(roll)
    cy, sy = math.cos(yaw), math.sin(yaw)
    qx = rho * math.sin(theta)
    qy = u * cr + rho * math.cos(theta) * sr
    qz = u * sr - rho * math.cos(theta) * cr
    px = qx * cy - qy * sy
    py = shift + qx * sy + qy * cy
    pz = r0 + z + qz
    ir, trr, zr, thr = profile_z_at(R[:, C_Y], R[:, C_Z], R[:, C_TH], hr, py)
    if py < R[0, C_Y] or py > R[R.shape[0] - 1, C_Y]:
        zr = -np.inf  # off the rail's searched part: no contact there
    yw = W[iw, C_YP] + tw * (W[iw + 1, C_YP] - W[iw, C_YP])
    lead = qx * cy - (qy - u * cr) * sy  # x relative to the centre of the wheel circle (axle at u)
    return pz - zr, lead, py, zr, rho, thr, thw, yw


@numba.njit(cache=True)
def _min_theta(W, R, par, shift, roll, yaw, z, u, lo, hi):
    """Golden-section minimum of the gap over theta in [lo, hi] for circle u: (gap, theta)."""
    a, b = lo, hi
    c = b - _GOLD * (b - a)
    d = a + _GOLD * (b - a)
    fc = _gap(W, R, par, shift, roll, yaw, z, u, c)[0]
    fd = _gap(W, R, par, shift, roll, yaw, z, u, d)[0]
    for _ in range(80):
        if b - a < 1e-12:
            break
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - _GOLD * (b - a)
            fc = _gap(W, R, par, shift, roll, yaw, z, u, c)[0]
        else:
            a, c, fc = c, d, fd
            d = a + _GOLD * (b - a)
            fd = _gap(W, R, par, shift, roll, yaw, z, u, d)[0]
    t = 0.5 * (a + b)
    return _gap(W, R, par, shift, roll, yaw, z, u, t)[0], t


@numba.njit(cache=True)
def _theta_bracket(W, R, par, shift, roll, yaw, z, u, tgrid):
    best, k = np.inf, 0
    for j in range(tgrid.size):
        g = _gap(W, R, par, shift, roll, yaw, z, u, tgrid[j])[0]
        if g < best:
            best, k = g, j
    lo = tgrid[max(k - 1, 0)]
    hi = tgrid[min(k + 1, tgrid.size - 1)]
    return lo, hi


@numba.njit(cache=True)
def _best_theta(W, R, par, shift, roll, yaw, z, u, tgrid):
    """Smallest gap over theta of circle u, and its theta: (gap, theta); theta = 0 for an unyawed wheel."""
    if yaw == 0.0:
        return _gap(W, R, par, shift, roll, yaw, z, u, 0.0)[0], 0.0
    lo, hi = _theta_bracket(W, R, par, shift, roll, yaw, z, u, tgrid)
    return _min_theta(W, R, par, shift, roll, yaw, z, u, lo, hi)


@numba.njit(cache=True)
def _profile_min(W, R, par, shift, roll, yaw, z, tgrid, out_g, out_t):
    """Smallest gap over theta at every wheel node (inf where the circle misses the rail's lateral range)."""
    for i in range(W.shape[0]):
        out_g[i], out_t[i] = _best_theta(W, R, par, shift, roll, yaw, z, W[i, C_Y], tgrid)


@numba.njit(cache=True)
def _refine(W, R, par, shift, roll, yaw, z, ulo, uhi, tgrid):
    """Golden section along the wheel (u in [ulo, uhi]) of the theta-minimised gap: (u, theta)."""
    def f(u):
        return _best_theta(W, R, par, shift, roll, yaw, z, u, tgrid)

    a, b = ulo, uhi
    c = b - _GOLD * (b - a)
    d = a + _GOLD * (b - a)
    fc = f(c)[0]
    fd = f(d)[0]
    for _ in range(80):
        if b - a < 1e-11:
            break
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - _GOLD * (b - a)
            fc = f(c)[0]
        else:
            a, c, fc = c, d, fd
            d = a + _GOLD * (b - a)
            fd = f(d)[0]
    u = 0.5 * (a + b)
    return u, f(u)[1]


@dataclass(frozen=True)
class YawedPoint:
    """One contact candidate of a yawed wheel (track frame; signs as in ``geometry``, canonical wheel mirrored).

    Attributes
    ----------
    slot : str
        Wheel region, as in ``geometry`` ("tread", "flange_root", "flange").
    gap : float
        Vertical gap [m] at the given wheelset height (< 0: penetration).
    x, y, z : float
        Contact point on the rail [m]; x is the lead (+ forward), y lateral (+ left).
    y_wheel : float
        Lateral position on the wheel profile [m] (its frame, 0 at the tape circle, + field side).
    rolling_radius : float
        Radius of the wheel circle through the point [m].
    contact_angle : float
        Angle of the rail normal to the vertical, + when the rail pushes the wheel toward the track centre [rad].
    """

    slot: str
    gap: float
    x: float
    y: float
    z: float
    y_wheel: float
    rolling_radius: float
    contact_angle: float


def _wheel_points(g: ContactGeometry, shift, roll, yaw, z, sign):
    tables = g.tables
    W, R, par = tables.wheel, tables.rail, tables.parameters
    sh, ro, ya = sign * shift, sign * roll, sign * yaw
    tgrid = np.linspace(-_THETA_MAX, _THETA_MAX, _N_THETA)
    gmin = np.empty(W.shape[0])
    tmin = np.empty(W.shape[0])
    _profile_min(W, R, par, sh, ro, ya, z, tgrid, gmin, tmin)
    ok = np.isfinite(gmin)
    idx = np.nonzero(ok)[0]
    if idx.size < 3:
        return []
    gg = gmin[idx]
    # separate local minima along the wheel, with the prominence rule of the geometry's search
    mins = [k for k in range(gg.size) if (k == 0 or gg[k] < gg[k - 1]) and (k == gg.size - 1 or gg[k] <= gg[k + 1])]
    deepest = int(np.argmin(gg))
    keep = []
    for m in mins:
        if m != deepest:
            left = gg[:m][::-1]
            right = gg[m + 1:]
            walls = []
            for side in (left, right):
                deeper = np.nonzero(side < gg[m])[0]
                walls.append(np.inf if deeper.size == 0 else side[:deeper[0]].max(initial=-np.inf))
            if min(walls) - gg[m] < par[P_PROM]:
                continue
        keep.append(m)
    keep = sorted(keep, key=lambda m: gg[m])[:3]
    yp_root, yp_flange = g.region_bounds
    pts = []
    for m in keep:
        i = idx[m]
        ulo, uhi = W[max(i - 1, 0), C_Y], W[min(i + 1, W.shape[0] - 1), C_Y]
        u, t = _refine(W, R, par, sh, ro, ya, z, ulo, uhi, tgrid)
        gap, px, py, pz, rho, thr, _thw, yw = _gap(W, R, par, sh, ro, ya, z, u, t)
        slot = "tread" if yw > yp_root else ("flange_root" if yw > yp_flange else "flange")
        pts.append(YawedPoint(slot=slot, gap=float(gap), x=float(px), y=float(sign * py), z=float(pz),
                              y_wheel=float(yw), rolling_radius=float(rho), contact_angle=float(thr)))
    return sorted(pts, key=lambda p: p.gap)


def yawed_contacts(geometry: ContactGeometry, shift: float, yaw: float, roll: float = 0.0, z: float = 0.0):
    """Contact candidates of both wheels of a yawed wheelset, by direct 3-D search (module docstring).

    Parameters
    ----------
    geometry : ContactGeometry
        Prepared wheel-rail pair (its curves, rail range and search settings are used).
    shift : float
        Lateral shift of the wheelset [m], + left.
    yaw : float
        Yaw angle [rad], + nose to the left, |yaw| <= ``MAX_YAW_SEARCH``.
    roll : float
        Roll angle [rad], + lifts the left wheel.
    z : float
        Height of the axle centre above r0 [m].

    Returns
    -------
    (list of YawedPoint, list of YawedPoint)
        Left and right wheel candidates, smallest gap first (up to three each).
    """
    if not isinstance(geometry, ContactGeometry):
        from workbench.params import ParameterError

        raise ParameterError("geometry", type(geometry).__name__, "a ContactGeometry")
    in_range("shift", shift, -0.1, 0.1, unit="m")
    in_range("yaw", yaw, -MAX_YAW_SEARCH, MAX_YAW_SEARCH, unit="rad")
    in_range("roll", roll, -MAX_ROLL, MAX_ROLL, unit="rad")
    return (_wheel_points(geometry, float(shift), float(roll), float(yaw), float(z), 1.0),
            _wheel_points(geometry, float(shift), float(roll), float(yaw), float(z), -1.0))
