r"""Wheelset-on-track contact geometry: contact points, rolling radii, contact angles, curvatures, tables.

A rigid wheelset without yaw on straight track, seen in the vertical plane
through its axle (for zero yaw the contact points lie in that plane)::

          left wheel (index 0)                       right wheel (index 1)
       back face|   ___________  ....axle.... ___________   |back face
                |__/ tape circle                tape    \___|
      y <-----  ==R==  left rail               right rail  ==R==
      (+ left)        gauge point (14 mm below top)  <-- gauge -->

Track frame: y to the left, z up, origin on the track centreline at the
level of the rail profiles' origin (crown top of an upright built-in rail).
The wheelset is shifted laterally by ``shift`` [m] (positive to the left),
rolled by ``roll`` [rad] about x (positive lifts the left wheel) and raised by
``z`` [m] (axle centre height minus the nominal wheel radius r0).

Set-up. Each rail is inclined toward the track centre by ``inclination``
(tan of the cant) about its profile origin and placed so that its gauge point
-- the gauge-side point ``gauge_point_depth`` below the top of the inclined
rail -- lies at y = +-gauge/2. Each wheel's back face sits at
y = +-back_to_back/2 in the wheelset frame. Left and right use the same
profiles, mirrored.

Contact search (per wheel). The vertical gap between wheel and rail,
g(y) = z_wheel(y) - z_rail(y), is sampled on a lateral grid (``grid_step``)
from the lower envelope of the rolled wheel and the upper envelope of the
rail. Its separate local minima are the contact candidates: a minimum is kept
if its prominence (rise of g to the lower of the two humps that separate it
from a deeper minimum or from the ends) is at least ``min_prominence``; the
deepest is always kept. Up to three candidates per wheel, the three smallest
gaps, are refined on the smooth curves to where the wheel and rail tangents
are parallel (g'(y) = 0), and sorted into slots by where they lie on the wheel:
slot 0 tread, 1 flange root, 2 flange (boundaries where the wheel profile
angle first reaches ``root_angle`` and ``flange_angle`` going from the tape
circle toward the flange). A slot holds only a point of its own region (of two
in one region the smaller gap), so a slot never changes to another part of the
wheel between table nodes. All candidates keep their gap, so an elastic
contact model can use penetration = -gap; two-point contact is a second
candidate with a gap within ``contact_tolerance`` of the smallest.

Profile curves. The points of each profile are thinned to
``min_point_distance``, joined by a parametric cubic spline (scipy
CubicSpline, not-a-knot, chord-length parameter) and resampled at uniform arc
length ``node_step``; positions between nodes are cubic Hermite with the
spline's tangent angle at the nodes, so tangents are continuous and the
conformal tread contacts (wheel and rail radii within 10 %) do not jitter.
Curvature is the spline's d(angle)/d(arc), smoothed by a Gaussian of standard
deviation ``curvature_smoothing`` (0.5 mm) along the arc: that is the
"smoothed second derivative" behind the principal curvatures. Parts of a
profile steeper than ``max_profile_angle`` (80 deg: the wheel back face, the
rail flanks) are left out of the vertical-gap search; no standard wheel
touches there before it is derailed.

Per contact point: lateral positions on wheel and rail (their profile frames),
track position, rolling radius, contact angle (angle of the common tangent to
the track plane, positive when the rail pushes the wheel toward the track
centre: both are positive at the centred position on coned wheels), wheel
profile angle, principal curvatures (convex positive): wheel lateral (profile)
and longitudinal cos(profile angle)/r, rail lateral and longitudinal (0 on
straight track). Per wheel: a status (on rail / flange over the crown /
derailed to the field side / dropped inside, ``WHEEL_*``), number of points
in contact, flange back face and flange tip positions, and the lateral
clearance between back face and rail gauge point (for guard and check rails).

Tables. ``build_contact_table`` tabulates over the lateral shift with roll and
height from the kinematic constraint (both wheels touching); gaps are then
relative to that height. ``build_contact_table_2d`` tabulates over (shift,
roll) with the gaps at z = 0 (the elastic / wheel-lift case: at height z the
gap is table + z); there each slot is continued one node into where its
candidate does not exist, out of contact by ``fade_gap`` (``_continue_missing``),
so the bilinear look-up fades a point's penetration in and out across one cell
instead of switching it at a cell edge. Shifts up to ``MAX_SHIFT`` (0.25 m) are accepted, so a table
can run on to the end of rail contact, where both wheels are off their rails at every roll of its
range: ``rail_contact_end_shift`` gives that shift (94 mm for S1002 on 60E1 at roll 0), past which
every row has the statuses ``derailed_field_side`` / ``dropped_inside``. The ``interp_*`` functions are ``numba.njit`` look-ups that
a compiled vehicle loop calls; field indices are the ``CP_*``, ``WH_*``,
``WS_*`` constants.

Not covered: left/right different profiles, track curvature in the rail
curvature, and yaw of the wheelset (the contact points leave the axle plane).

Yaw, quantified (``workbench.contact.yaw.yawed_contacts``, a direct 3-D search
of the yawed wheels on the prismatic rails; tests/contact/test_yaw.py). S1002 on
60E1 1:40, left wheel at the zero-yaw kinematic roll and height, yaw psi:
the contact point leads the axle by x_c = r tan(delta) sin(psi) -- 0.06 mm on
the tread at 5 mrad, 6.5 mm (5 mrad) to 26 mm (20 mrad) on the 70 deg flank;
the gap changes only at second order, dg = -(psi^2/2) tan(delta)
(r tan(delta) - u) with u the circle's distance from the wheelset centre
(~0.74 m): tread +0.8 um at 5 mrad, +12 um at 20 mrad (3 mm shift); 55 deg upper
flange (8 mm) +0.7 to +13 um; 70 deg flank -20 um at 5 mrad, -81 um at 10 mrad,
-0.33 mm at 20 mrad. The contact angle moves by < 0.4 deg, the rolling radius
by < 0.03 mm on the tread and +0.07 mm (5 mrad) to +1.05 mm (20 mrad) on the
flank, where the deeper point slides down it. In two-point contact (5 mm) yaw
shifts the tread/root gap balance by 3 um at 10 mrad (the tread becomes the
main point). The tables neglect yaw: up to 5 mrad every gap error is below
~20 um (~10 % of the ~0.2 mm vertical gap of a loaded flange contact); above
about 10 mrad in flange contact it is not negligible -- the tables then put
flange contact ~|dg|/tan(delta) = 0.03 mm (10 mrad) to 0.12 mm (20 mrad) of
shift too late and underestimate the flange force at a given shift. No
correction is applied (the table layout is kept); the lead enters the steady
tool's creepages and yaw moment at first order (``steady``).

References
----------
J.J. Kalker, Three-dimensional elastic bodies in rolling contact, Kluwer 1990 (contact geometry).
A.H. Wickens, Fundamentals of rail vehicle dynamics, Swets & Zeitlinger 2003, ch. 2
(rolling radius difference, contact angle difference, roll coefficient).
EN 15302 (equivalent conicity; see ``conicity``). S. Iwnicki (ed.), Handbook of railway
vehicle dynamics, CRC 2006, ch. 4 (wheel-rail contact geometry, multi-point contact).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

from workbench.contact.profiles import Profile, get_profile
from workbench.params import ParameterError, in_range, non_negative, positive

__all__ = [
    "CONTACT_FIELDS", "WHEEL_FIELDS", "WHEELSET_FIELDS", "SLOT_NAMES", "WHEEL_STATUS",
    "CP_VALID", "CP_GAP", "CP_Y", "CP_Z", "CP_Y_WHEEL", "CP_Y_RAIL", "CP_RADIUS", "CP_ANGLE",
    "CP_WHEEL_ANGLE", "CP_CURV_WHEEL_LAT", "CP_CURV_WHEEL_LONG", "CP_CURV_RAIL_LAT", "CP_CURV_RAIL_LONG",
    "CP_EDGE", "WH_STATUS", "WH_N_CONTACT", "WH_MIN_GAP", "WH_MAIN_SLOT", "WH_BACK_FACE_Y",
    "WH_BACK_FACE_Z", "WH_BACK_FACE_CLEARANCE", "WH_FLANGE_TIP_Y", "WH_FLANGE_TIP_Z",
    "WS_VALID", "WS_ROLL", "WS_Z", "WS_DELTA_R", "WS_DELTA_ANGLE", "WS_ROLL_PARAMETER",
    "WHEEL_ON_RAIL", "WHEEL_FLANGE_OVER_CROWN", "WHEEL_DERAILED_FIELD_SIDE", "WHEEL_DROPPED_INSIDE",
    "MAX_ROLL", "CurveSettings", "ContactSettings", "WheelsetOnTrack", "PreparedCurve", "ContactGeometry",
    "ContactPoint", "WheelContact", "WheelsetContact", "ContactTable", "ContactTable2D",
    "parse_inclination", "prepare_curve", "build_contact_table", "build_contact_table_2d",
    "interp_contact_1d", "interp_wheel_1d", "interp_wheelset_1d", "interp_contact_2d", "interp_wheel_2d",
    "MAX_SHIFT", "rail_contact_end_shift", "GeometryTables", "profile_z_at",
]

# -- table layout -------------------------------------------------------------------------------
CONTACT_FIELDS = ("valid", "gap_m", "y_m", "z_m", "y_wheel_m", "y_rail_m", "rolling_radius_m",
                  "contact_angle_rad", "wheel_profile_angle_rad", "curv_wheel_lat_1_m",
                  "curv_wheel_long_1_m", "curv_rail_lat_1_m", "curv_rail_long_1_m", "edge")
(CP_VALID, CP_GAP, CP_Y, CP_Z, CP_Y_WHEEL, CP_Y_RAIL, CP_RADIUS, CP_ANGLE, CP_WHEEL_ANGLE,
 CP_CURV_WHEEL_LAT, CP_CURV_WHEEL_LONG, CP_CURV_RAIL_LAT, CP_CURV_RAIL_LONG, CP_EDGE) = range(len(CONTACT_FIELDS))
NF = len(CONTACT_FIELDS)

WHEEL_FIELDS = ("status", "n_contact", "min_gap_m", "main_slot", "back_face_y_m", "back_face_z_m",
                "back_face_clearance_m", "flange_tip_y_m", "flange_tip_z_m")
(WH_STATUS, WH_N_CONTACT, WH_MIN_GAP, WH_MAIN_SLOT, WH_BACK_FACE_Y, WH_BACK_FACE_Z,
 WH_BACK_FACE_CLEARANCE, WH_FLANGE_TIP_Y, WH_FLANGE_TIP_Z) = range(len(WHEEL_FIELDS))
NW = len(WHEEL_FIELDS)

WHEELSET_FIELDS = ("valid", "roll_rad", "z_m", "delta_r_m", "delta_contact_angle_rad", "roll_parameter")
WS_VALID, WS_ROLL, WS_Z, WS_DELTA_R, WS_DELTA_ANGLE, WS_ROLL_PARAMETER = range(len(WHEELSET_FIELDS))
NS = len(WHEELSET_FIELDS)

SLOT_NAMES = ("tread", "flange_root", "flange")
N_SLOTS = 3

WHEEL_ON_RAIL = 0             # in contact with the rail head
WHEEL_FLANGE_OVER_CROWN = 1   # flange tip at or past the rail's highest point: climbed, derailing
WHEEL_DERAILED_FIELD_SIDE = 2  # no rail contact: flange tip past the rail head toward the field side
WHEEL_DROPPED_INSIDE = 3      # no rail contact: rail head outside the wheel's outer edge (wheel drops inside)
WHEEL_STATUS = ("on_rail", "flange_over_crown", "derailed_field_side", "dropped_inside")

MAX_ROLL = 0.08
"""Largest roll [rad] the curves are valid for: 80 deg clip + 4.6 deg stays below vertical."""
MAX_SHIFT = 0.25
"""Largest |lateral shift| [m] of a look-up or table: past the end of rail contact of standard wheelsets
(about 0.1 m, ``rail_contact_end_shift``), so a table can reach the wheels' loss of their rails."""

# packed scalar parameters of the compiled search
(P_HW, P_HR, P_GY0, P_GH, P_R0, P_PROM, P_YP_ROOT, P_YP_FLANGE, P_TIP_Y0, P_TIP_Z0, P_BF_Y0, P_BF_Z0,
 P_OUTER_Y0, P_OUTER_Z0, P_Y_TOP, P_Y_GAUGE, P_TOL, P_PHIMAX) = range(18)
NPAR = 18
# prepared-curve columns: y, z, tangent angle, convex-positive curvature, profile-frame y
C_Y, C_Z, C_TH, C_KA, C_YP = range(5)


# -- parameters ------------------------------------------------------------------------------------

def parse_inclination(value) -> float:
    """Rail inclination as tan of the cant angle: accepts 1/40, 0.025, "1:40", "1/40", 0.

    Parameters
    ----------
    value : float or str

    Returns
    -------
    float
        tan of the inclination [-], in [0, 0.1].
    """
    if isinstance(value, str):
        txt = value.strip().replace(" ", "")
        for sep in (":", "/"):
            if sep in txt:
                a, _, b = txt.partition(sep)
                try:
                    num, den = float(a), float(b)
                except ValueError:
                    break
                if den <= 0 or num < 0:
                    break
                return in_range("inclination", num / den, 0.0, 0.1)
        else:
            try:
                return in_range("inclination", float(txt), 0.0, 0.1)
            except ValueError:
                pass
        raise ParameterError("inclination", value, "a slope such as '1:40', '1:20', 1/30 or 0")
    return in_range("inclination", value, 0.0, 0.1)


@dataclass(frozen=True)
class CurveSettings:
    """How profile points become smooth curves (see the module docstring)."""

    node_step: float = 5e-5            # [m] arc-length spacing of the prepared nodes
    min_point_distance: float = 5e-5   # [m] input points closer than this are dropped (file rounding)
    curvature_smoothing: float = 5e-4  # [m] std of the Gaussian applied to the curvature along the arc
    max_profile_angle: float = math.radians(80.0)  # [rad] steeper parts are left out of the search

    def __post_init__(self):
        in_range("node_step", self.node_step, 1e-6, 1e-3, unit="m")
        in_range("min_point_distance", self.min_point_distance, 0.0, 1e-3, unit="m")
        non_negative("curvature_smoothing", self.curvature_smoothing, "m")
        in_range("max_profile_angle", self.max_profile_angle, math.radians(30), math.radians(85), unit="rad")


@dataclass(frozen=True)
class ContactSettings:
    """Resolution and thresholds of the contact search."""

    grid_step: float = 5e-5         # [m] lateral grid of the discrete gap search
    min_prominence: float = 2e-6    # [m] shallower minima merge with their neighbour; far below the
    #                                 ~50-100 um elastic approach of a loaded wheel, above the grid ripple
    contact_tolerance: float = 5e-5  # [m] a candidate this close to the smallest gap counts as in contact
    fade_gap: float = 1e-4  # [m] 2-D tables: a candidate missing at a node next to one where it exists is
    #                         continued there with gap = smallest gap + fade_gap (about the Hertz approach of
    #                         a loaded wheel), so its force fades across one cell instead of switching
    root_angle: float = math.radians(15.0)    # [rad] wheel profile angle where the flange root begins
    flange_angle: float = math.radians(60.0)  # [rad] ... and where the flange begins
    curve: CurveSettings = field(default_factory=CurveSettings)

    def __post_init__(self):
        in_range("grid_step", self.grid_step, 1e-6, 5e-4, unit="m")
        non_negative("min_prominence", self.min_prominence, "m")
        non_negative("contact_tolerance", self.contact_tolerance, "m")
        non_negative("fade_gap", self.fade_gap, "m")
        in_range("root_angle", self.root_angle, 0.0, math.radians(80), unit="rad")
        in_range("flange_angle", self.flange_angle, self.root_angle, math.radians(85), unit="rad")


@dataclass(frozen=True)
class WheelsetOnTrack:
    """A wheelset on straight track: profiles, gauge, back-to-back, wheel radius, inclination.

    Parameters
    ----------
    wheel, rail : Profile or str
        Profiles or names/paths for ``get_profile``.
    gauge : float
        Track gauge between the gauge points [m] (1.435 standard, 1.668 Iberian).
    back_to_back : float
        Distance between the wheels' back faces [m] (1.360 for standard gauge).
    wheel_radius : float
        Nominal rolling radius r0 at the tape circle [m].
    inclination : float or str
        Rail inclination, tan of the cant ("1:40" = 0.025, "1:20", "1:30", 0).
        0 when the rail profile already carries its cant.
    gauge_point_depth : float
        Depth of the gauge measuring point below the top of the rail [m] (14 mm EN/UIC).
    settings : ContactSettings
    """

    wheel: Profile
    rail: Profile
    gauge: float = 1.435
    back_to_back: float = 1.360
    wheel_radius: float = 0.46
    inclination: float = 1.0 / 40.0
    gauge_point_depth: float = 0.014
    settings: ContactSettings = field(default_factory=ContactSettings)

    def __post_init__(self):
        w, r = get_profile(self.wheel), get_profile(self.rail)
        if w.kind != "wheel":
            raise ParameterError("wheel", w.name, "a wheel profile (got a rail profile)")
        if r.kind != "rail":
            raise ParameterError("rail", r.name, "a rail profile (got a wheel profile)")
        object.__setattr__(self, "wheel", w)
        object.__setattr__(self, "rail", r)
        in_range("gauge", self.gauge, 0.5, 2.0, unit="m")
        in_range("back_to_back", self.back_to_back, 0.4, 2.0, unit="m")
        in_range("wheel_radius", self.wheel_radius, 0.1, 1.0, unit="m")
        inc = parse_inclination(self.inclination)
        if inc != 0.0 and r.inclination_included != 0.0:
            raise ParameterError("inclination", self.inclination,
                                 f"0: rail profile {r.name!r} already carries inclination "
                                 f"1:{1.0 / r.inclination_included:g}")
        object.__setattr__(self, "inclination", inc)
        in_range("gauge_point_depth", self.gauge_point_depth, 0.0, 0.03, low_open=True, unit="m")
        if self.back_to_back >= self.gauge:
            raise ParameterError("back_to_back", self.back_to_back,
                                 f"smaller than gauge = {self.gauge} m (wheels must sit inside the rails)", "m")


# -- prepared curves -------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class PreparedCurve:
    """A profile resampled at uniform arc length (profile frame).

    ``nodes`` columns: y [m], z [m], tangent angle [rad] (of the curve ordered by
    increasing y), convex-positive curvature [1/m] (smoothed), y again (kept for
    the profile-frame position after transformation). ``lo``..``hi`` (inclusive)
    is the part flatter than ``max_profile_angle`` used in the contact search.
    """

    nodes: np.ndarray
    step: float
    lo: int
    hi: int

    @property
    def searched(self) -> np.ndarray:
        return self.nodes[self.lo:self.hi + 1]


def prepare_curve(profile: Profile, settings: CurveSettings = CurveSettings()) -> PreparedCurve:
    """Smooth, uniformly resampled curve of a profile, with smoothed curvature.

    Parameters
    ----------
    profile : Profile
    settings : CurveSettings

    Returns
    -------
    PreparedCurve

    References
    ----------
    C. de Boor, A practical guide to splines, Springer 1978 (cubic spline interpolation).
    """
    from scipy.interpolate import CubicSpline
    from scipy.ndimage import gaussian_filter1d

    y, z = np.asarray(profile.y), np.asarray(profile.z)
    keep = [0]
    for i in range(1, y.size):
        if math.hypot(y[i] - y[keep[-1]], z[i] - z[keep[-1]]) >= settings.min_point_distance:
            keep.append(i)
    if keep[-1] != y.size - 1:
        keep[-1] = y.size - 1  # keep the true end point
    y, z = y[keep], z[keep]
    if y.size < 4:
        raise ParameterError("profile", profile.name, "at least 4 points farther apart than min_point_distance")
    u = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))))
    sp = CubicSpline(u, np.column_stack((y, z)), axis=0)
    d1 = sp.derivative(1)
    d2 = sp.derivative(2)
    sub = 20
    uf = np.concatenate([np.linspace(u[i], u[i + 1], sub, endpoint=False) for i in range(u.size - 1)] + [u[-1:]])
    speed = np.hypot(*d1(uf).T)
    arc = np.concatenate(([0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(uf))))
    n = max(int(math.ceil(arc[-1] / settings.node_step)), 8)
    step = arc[-1] / n
    un = np.interp(np.linspace(0.0, arc[-1], n + 1), arc, uf)
    p, v, a = sp(un), d1(un), d2(un)
    th = np.arctan2(v[:, 1], v[:, 0])
    kap = (v[:, 0] * a[:, 1] - v[:, 1] * a[:, 0]) / np.hypot(v[:, 0], v[:, 1]) ** 3  # d(theta)/d(arc)
    if settings.curvature_smoothing > 0.0:
        kap = gaussian_filter1d(kap, settings.curvature_smoothing / step, mode="nearest")
    # convex positive: wheel material lies above its curve (convex where theta grows),
    # rail material below (convex where theta falls)
    ka = kap if profile.kind == "wheel" else -kap
    nodes = np.column_stack((p[:, 0], p[:, 1], th, ka, p[:, 0]))
    if profile.kind == "wheel":
        ref = int(np.argmin(np.abs(p[:, 0])))  # tape circle
    else:
        ref = int(np.argmax(p[:, 1]))  # crown top
    flat = np.abs(th) < settings.max_profile_angle
    if not flat[ref]:
        raise ParameterError("profile", profile.name, "flatter than max_profile_angle at its reference point")
    lo, hi = ref, ref
    while lo > 0 and flat[lo - 1]:
        lo -= 1
    while hi < n and flat[hi + 1]:
        hi += 1
    return PreparedCurve(nodes=nodes, step=float(step), lo=lo, hi=hi)


# -- compiled core ---------------------------------------------------------------------------------

@numba.njit(cache=True)
def _locate(Y, y):
    n = Y.size
    if y <= Y[0]:
        return 0
    if y >= Y[n - 1]:
        return n - 2
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if Y[mid] <= y:
            lo = mid
        else:
            hi = mid
    return lo


@numba.njit(cache=True)
def _hermite(a, b, ta, tb, t):
    t2 = t * t
    t3 = t2 * t
    return (2 * t3 - 3 * t2 + 1) * a + (t3 - 2 * t2 + t) * ta + (-2 * t3 + 3 * t2) * b + (t3 - t2) * tb


@numba.njit(cache=True)
def _invert(Y, TH, h, y):
    """Segment i and parameter t where the Hermite curve has abscissa y (Y increasing)."""
    i = _locate(Y, y)
    y0, y1 = Y[i], Y[i + 1]
    c0, c1 = math.cos(TH[i]) * h, math.cos(TH[i + 1]) * h
    t = (y - y0) / (y1 - y0)
    t = min(max(t, 0.0), 1.0)
    for _ in range(12):
        t2 = t * t
        f = _hermite(y0, y1, c0, c1, t) - y
        df = (6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * c0 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * c1
        if df <= 0.0:
            break
        dt = f / df
        t -= dt
        if abs(dt) < 1e-15:
            break
    return i, min(max(t, 0.0), 1.0)


@numba.njit(cache=True)
def profile_z_at(Y, Z, TH, h, y):
    """(node index i, local parameter t, height z, angle theta) of a placed profile curve at lateral y.

    ``Y, Z, TH``: node columns ``C_Y, C_Z, C_TH`` of one of :attr:`ContactGeometry.tables`' curves;
    ``h``: its node step (``P_HW`` / ``P_HR`` of the parameters).
    """
    i, t = _invert(Y, TH, h, y)
    z = _hermite(Z[i], Z[i + 1], math.sin(TH[i]) * h, math.sin(TH[i + 1]) * h, t)
    th = TH[i] + t * (TH[i + 1] - TH[i])
    return i, t, z, th


@numba.njit(cache=True)
def _envelope(Y, Z, gy0, gh, out, lower):
    """Lower (or upper) envelope of a polyline on the grid gy0 + j gh (out pre-filled)."""
    ng = out.size
    for i in range(Y.size - 1):
        ya, yb, za, zb = Y[i], Y[i + 1], Z[i], Z[i + 1]
        if yb < ya:
            ya, yb, za, zb = yb, ya, zb, za
        ja = int(math.ceil((ya - gy0) / gh))
        jb = int(math.floor((yb - gy0) / gh))
        if ja < 0:
            ja = 0
        if jb > ng - 1:
            jb = ng - 1
        for j in range(ja, jb + 1):
            yg = gy0 + j * gh
            z = za if yb <= ya else za + (yg - ya) / (yb - ya) * (zb - za)
            if lower:
                if z < out[j]:
                    out[j] = z
            elif z > out[j]:
                out[j] = z


@numba.njit(cache=True)
def _wheel_candidates(W, R, rz, par, shift, roll, nmax, out):
    """Contact candidates of the canonical (left) wheel at z = 0, sorted by gap; returns their number.

    W: wheel nodes in the wheelset frame (searched part), R: rail nodes in the track frame
    (searched part), rz: rail upper envelope on the grid. out rows use the CP_* layout.
    """
    hw, hr, gy0, gh, r0 = par[P_HW], par[P_HR], par[P_GY0], par[P_GH], par[P_R0]
    c, s = math.cos(roll), math.sin(roll)
    nw = W.shape[0]
    Yt = np.empty(nw)
    Zt = np.empty(nw)
    THt = np.empty(nw)
    for i in range(nw):
        Yt[i] = shift + c * W[i, C_Y] - s * W[i, C_Z]
        Zt[i] = r0 + s * W[i, C_Y] + c * W[i, C_Z]
        THt[i] = W[i, C_TH] + roll
    ng = rz.size
    g = np.full(ng, np.inf)
    _envelope(Yt, Zt, gy0, gh, g, True)
    j0, j1 = -1, -1
    for j in range(ng):
        if g[j] < np.inf:
            g[j] -= rz[j]
            if j0 < 0:
                j0 = j
            j1 = j
    if j0 < 0:
        return 0
    # local minima (edges count as minima when the gap rises inward)
    mins = np.empty(j1 - j0 + 1, np.int64)
    nm = 0
    jg = j0
    for j in range(j0, j1 + 1):
        if g[j] < g[jg]:
            jg = j
        left_ok = j == j0 or g[j] < g[j - 1]
        right_ok = j == j1 or g[j] <= g[j + 1]
        if left_ok and right_ok:
            mins[nm] = j
            nm += 1
    keep = np.empty(nm, np.int64)
    nk = 0
    for q in range(nm):
        m = mins[q]
        if m == jg:
            keep[nk] = m
            nk += 1
            continue
        # highest gap between m and the nearest deeper point on each side (an end counts as a wall)
        lmax = -np.inf
        k = m - 1
        while k >= j0 and g[k] >= g[m]:
            lmax = max(lmax, g[k])
            k -= 1
        if m == j0:
            lmax = np.inf
        rmax = -np.inf
        k = m + 1
        while k <= j1 and g[k] >= g[m]:
            rmax = max(rmax, g[k])
            k += 1
        if m == j1:
            rmax = np.inf
        if min(lmax, rmax) - g[m] >= par[P_PROM]:
            keep[nk] = m
            nk += 1
    # the nmax smallest gaps
    nsel = min(nk, nmax)
    sel = np.empty(nsel, np.int64)
    used = np.zeros(nk, np.bool_)
    for q in range(nsel):
        best = -1
        for p in range(nk):
            if not used[p] and (best < 0 or g[keep[p]] < g[keep[best]]):
                best = p
        used[best] = True
        sel[q] = keep[best]
    RY, RZ, RTH = R[:, C_Y], R[:, C_Z], R[:, C_TH]
    W0Y, W0Z, WTH = W[:, C_Y], W[:, C_Z], W[:, C_TH]
    for q in range(nsel):
        m = sel[q]
        ylo = gy0 + max(m - 1, j0) * gh
        yhi = gy0 + min(m + 1, j1) * gh
        ym = gy0 + m * gh
        edge = 0.0
        # g'(y) = tan(th_w) - tan(th_r): find th_w = th_r between the neighbours of the grid minimum
        _, _, _, tw = profile_z_at(Yt, Zt, THt, hw, ylo)
        _, _, _, tr = profile_z_at(RY, RZ, RTH, hr, ylo)
        alo = tw - tr
        _, _, _, tw = profile_z_at(Yt, Zt, THt, hw, yhi)
        _, _, _, tr = profile_z_at(RY, RZ, RTH, hr, yhi)
        ahi = tw - tr
        if alo < 0.0 < ahi:
            a, b, fa, fb = ylo, yhi, alo, ahi
            side = 0
            ys = ym
            for _ in range(100):
                ys = (a * fb - b * fa) / (fb - fa)
                _, _, _, tw = profile_z_at(Yt, Zt, THt, hw, ys)
                _, _, _, tr = profile_z_at(RY, RZ, RTH, hr, ys)
                fs = tw - tr
                if fs == 0.0 or b - a < 1e-13:
                    break
                if fs < 0.0:
                    a, fa = ys, fs
                    if side == -1:
                        fb *= 0.5  # Illinois: keep the bracket shrinking from both ends
                    side = -1
                else:
                    b, fb = ys, fs
                    if side == 1:
                        fa *= 0.5
                    side = 1
        else:
            ys = ym
            edge = 1.0
        iw, tw_, zw, thw = profile_z_at(Yt, Zt, THt, hw, ys)
        ir, tr_, zr, thr = profile_z_at(RY, RZ, RTH, hr, ys)
        z0 = _hermite(W0Z[iw], W0Z[iw + 1], math.sin(WTH[iw]) * hw, math.sin(WTH[iw + 1]) * hw, tw_)
        radius = -z0
        thp = WTH[iw] + tw_ * (WTH[iw + 1] - WTH[iw])
        out[q, CP_VALID] = 1.0
        out[q, CP_GAP] = zw - zr
        out[q, CP_Y] = ys
        out[q, CP_Z] = zr
        out[q, CP_Y_WHEEL] = W[iw, C_YP] + tw_ * (W[iw + 1, C_YP] - W[iw, C_YP])
        out[q, CP_Y_RAIL] = R[ir, C_YP] + tr_ * (R[ir + 1, C_YP] - R[ir, C_YP])
        out[q, CP_RADIUS] = radius
        out[q, CP_ANGLE] = thr
        out[q, CP_WHEEL_ANGLE] = thp
        out[q, CP_CURV_WHEEL_LAT] = W[iw, C_KA] + tw_ * (W[iw + 1, C_KA] - W[iw, C_KA])
        out[q, CP_CURV_WHEEL_LONG] = math.cos(thp) / radius
        out[q, CP_CURV_RAIL_LAT] = R[ir, C_KA] + tr_ * (R[ir + 1, C_KA] - R[ir, C_KA])
        out[q, CP_CURV_RAIL_LONG] = 0.0
        out[q, CP_EDGE] = edge
    # sort by gap (insertion sort, nsel <= 3)
    for q in range(1, nsel):
        p = q
        while p > 0 and out[p, CP_GAP] < out[p - 1, CP_GAP]:
            for f in range(NF):
                tmp = out[p, f]
                out[p, f] = out[p - 1, f]
                out[p - 1, f] = tmp
            p -= 1
    return nsel


@numba.njit(cache=True)
def _min_gap(W, R, rz, par, shift, roll, buf):
    n = _wheel_candidates(W, R, rz, par, shift, roll, N_SLOTS, buf)
    if n == 0:
        return np.nan
    return buf[0, CP_GAP]


@numba.njit(cache=True)
def _solve_roll(W, R, rz, par, shift, buf):
    """Roll at which both wheels touch: h_left(roll) = h_right(roll); NaN if not bracketed."""
    phimax = par[P_PHIMAX]
    a, b = -phimax, phimax
    fa = _min_gap(W, R, rz, par, shift, a, buf) - _min_gap(W, R, rz, par, -shift, -a, buf)
    fb = _min_gap(W, R, rz, par, shift, b, buf) - _min_gap(W, R, rz, par, -shift, -b, buf)
    if not (fa < 0.0 < fb):
        return np.nan
    side = 0
    x = 0.0
    for _ in range(200):
        x = (a * fb - b * fa) / (fb - fa)
        fx = _min_gap(W, R, rz, par, shift, x, buf) - _min_gap(W, R, rz, par, -shift, -x, buf)
        if fx == 0.0 or b - a < 1e-14:
            break
        if fx < 0.0:
            a, fa = x, fx
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b, fb = x, fx
            if side == 1:
                fa *= 0.5
            side = 1
    return x


@numba.njit(cache=True)
def _assign_slots(cand, n, par, contact_w):
    """Sort candidates (rows of cand, canonical) into tread / root / flange slots of contact_w."""
    for k in range(N_SLOTS):
        for f in range(NF):
            contact_w[k, f] = 0.0
        contact_w[k, CP_GAP] = np.inf
    if n == 0:
        return
    order = np.arange(n)
    for q in range(1, n):  # field side first (descending wheel y)
        p = q
        while p > 0 and cand[order[p], CP_Y_WHEEL] > cand[order[p - 1], CP_Y_WHEEL]:
            tmp = order[p]
            order[p] = order[p - 1]
            order[p - 1] = tmp
            p -= 1
    # each candidate goes to the slot of the wheel region it lies in, so a slot always holds the same
    # physical part of the wheel; of two candidates in one region the smaller gap takes the slot (the gap
    # of a slot is then the smallest over its region's minima, continuous where one of them vanishes)
    for q in range(n):
        yw = cand[order[q], CP_Y_WHEEL]
        k = 0 if yw > par[P_YP_ROOT] else (1 if yw > par[P_YP_FLANGE] else 2)
        if contact_w[k, CP_VALID] > 0.0 and contact_w[k, CP_GAP] <= cand[order[q], CP_GAP]:
            continue
        for f in range(NF):
            contact_w[k, f] = cand[order[q], f]


@numba.njit(cache=True)
def _wheel_state(cand, n, par, shift, roll, z, contact_w, wheel_w, sign):
    """Fill one wheel's slots and wheel fields; sign = +1 left, -1 right (mirrors y)."""
    c, s = math.cos(roll), math.sin(roll)
    r0 = par[P_R0]
    ytip = shift + c * par[P_TIP_Y0] - s * par[P_TIP_Z0]
    ztip = r0 + s * par[P_TIP_Y0] + c * par[P_TIP_Z0] + z
    ybf = shift + c * par[P_BF_Y0] - s * par[P_BF_Z0]
    zbf = r0 + s * par[P_BF_Y0] + c * par[P_BF_Z0] + z
    yout = shift + c * par[P_OUTER_Y0] - s * par[P_OUTER_Z0]
    # canonical (left) frame: the flange tip moving to +y past the rail's highest point has climbed it
    wheel_w[WH_STATUS] = WHEEL_FLANGE_OVER_CROWN if ytip >= par[P_Y_TOP] else WHEEL_ON_RAIL
    for q in range(n):
        cand[q, CP_GAP] += z  # the rail point (CP_Z) stays where it is; only the wheel moves
    _assign_slots(cand, n, par, contact_w)
    ming = np.inf
    main = -1
    for k in range(N_SLOTS):
        if contact_w[k, CP_VALID] > 0.0:
            contact_w[k, CP_Y] *= sign
            if contact_w[k, CP_GAP] < ming:
                ming = contact_w[k, CP_GAP]
                main = k
    nc = 0
    for k in range(N_SLOTS):
        if contact_w[k, CP_VALID] > 0.0 and contact_w[k, CP_GAP] <= ming + par[P_TOL]:
            nc += 1
    wheel_w[WH_N_CONTACT] = nc
    wheel_w[WH_MIN_GAP] = ming
    wheel_w[WH_MAIN_SLOT] = main
    wheel_w[WH_BACK_FACE_Y] = sign * ybf
    wheel_w[WH_BACK_FACE_Z] = zbf
    wheel_w[WH_BACK_FACE_CLEARANCE] = par[P_Y_GAUGE] - ybf
    wheel_w[WH_FLANGE_TIP_Y] = sign * ytip
    wheel_w[WH_FLANGE_TIP_Z] = ztip
    return ytip, yout


@numba.njit(cache=True)
def _evaluate(W, R, rz, par, ry_min, ry_max, shift, roll, z, contact, wheel):
    """Both wheels at (shift, roll, z): contact (2, 3, NF) and wheel (2, NW) filled."""
    buf = np.zeros((N_SLOTS, NF))
    for w in range(2):
        sign = 1.0 if w == 0 else -1.0
        sh, ro = sign * shift, sign * roll
        n = _wheel_candidates(W, R, rz, par, sh, ro, N_SLOTS, buf)
        ytip, yout = _wheel_state(buf, n, par, sh, ro, z, contact[w], wheel[w], sign)
        status = int(wheel[w, WH_STATUS])
        if ytip > ry_max:
            status = WHEEL_DERAILED_FIELD_SIDE
        elif yout < ry_min:
            status = WHEEL_DROPPED_INSIDE
        elif n == 0:
            status = WHEEL_DERAILED_FIELD_SIDE if ytip > par[P_Y_TOP] else WHEEL_DROPPED_INSIDE
        wheel[w, WH_STATUS] = status
        if status >= WHEEL_DERAILED_FIELD_SIDE:
            for k in range(N_SLOTS):
                contact[w, k, CP_VALID] = 0.0
                contact[w, k, CP_GAP] = np.inf
            wheel[w, WH_N_CONTACT] = 0.0
            wheel[w, WH_MIN_GAP] = np.inf
            wheel[w, WH_MAIN_SLOT] = -1.0


@numba.njit(cache=True)
def _table_1d(W, R, rz, par, ry_min, ry_max, shifts, contact, wheel, wheelset):
    buf = np.zeros((N_SLOTS, NF))
    for i in range(shifts.size):
        y = shifts[i]
        phi = _solve_roll(W, R, rz, par, y, buf)
        if not np.isfinite(phi):  # no roll lets both wheels touch: a wheel is off its rail
            for f in range(NS):
                wheelset[i, f] = np.nan
            wheelset[i, WS_VALID] = 0.0
            _evaluate(W, R, rz, par, ry_min, ry_max, y, 0.0, 0.0, contact[i], wheel[i])
            continue
        h = _min_gap(W, R, rz, par, y, phi, buf)
        _evaluate(W, R, rz, par, ry_min, ry_max, y, phi, -h, contact[i], wheel[i])
        wheelset[i, WS_VALID] = 1.0
        wheelset[i, WS_ROLL] = phi
        wheelset[i, WS_Z] = -h
        mL, mR = int(wheel[i, 0, WH_MAIN_SLOT]), int(wheel[i, 1, WH_MAIN_SLOT])
        if mL >= 0 and mR >= 0:
            wheelset[i, WS_DELTA_R] = contact[i, 0, mL, CP_RADIUS] - contact[i, 1, mR, CP_RADIUS]
            wheelset[i, WS_DELTA_ANGLE] = contact[i, 0, mL, CP_ANGLE] - contact[i, 1, mR, CP_ANGLE]
        else:
            wheelset[i, WS_DELTA_R] = np.nan
            wheelset[i, WS_DELTA_ANGLE] = np.nan
        wheelset[i, WS_ROLL_PARAMETER] = np.nan  # filled from the roll curve afterwards


@numba.njit(cache=True)
def _table_2d(W, R, rz, par, ry_min, ry_max, shifts, rolls, contact, wheel):
    for i in range(shifts.size):
        for j in range(rolls.size):
            _evaluate(W, R, rz, par, ry_min, ry_max, shifts[i], rolls[j], 0.0, contact[i, j], wheel[i, j])


# -- compiled look-ups for the vehicle loop ---------------------------------------------------------

@numba.njit(cache=True, inline="always")
def _cell(x, x0, dx, n):
    u = (x - x0) / dx
    clamped = 0
    if u < 0.0:
        u = 0.0
        clamped = 1
    elif u > n - 1:
        u = n - 1.0
        clamped = 1
    i = int(math.floor(u))
    if i > n - 2:
        i = n - 2
    if i < 0:
        i = 0
    return i, u - i, clamped


@numba.njit(cache=True)
def interp_contact_1d(contact, y0, dy, y, out):
    """Contact points at lateral shift y from a 1-D table (linear in y).

    Parameters
    ----------
    contact : ndarray (n, 2, 3, NF)
        ``ContactTable.contact``.
    y0, dy : float
        First shift and step of the table [m].
    y : float
        Lateral shift of the wheelset [m].
    out : ndarray (2, 3, NF)
        Filled with the interpolated fields (``CP_*``). A slot valid in only one
        of the two bracketing rows takes that row's values; invalid slots get
        valid = 0 and gap = inf.

    Returns
    -------
    int
        0 inside the table, 1 if y was clamped to its range.
    """
    n = contact.shape[0]
    i, t, clamped = _cell(y, y0, dy, n)
    for w in range(2):
        for k in range(N_SLOTS):
            va = contact[i, w, k, CP_VALID] > 0.0
            vb = contact[i + 1, w, k, CP_VALID] > 0.0
            if va and vb:
                for f in range(NF):
                    out[w, k, f] = (1.0 - t) * contact[i, w, k, f] + t * contact[i + 1, w, k, f]
            elif va or vb:
                r = i if va else i + 1
                for f in range(NF):
                    out[w, k, f] = contact[r, w, k, f]
            else:
                for f in range(NF):
                    out[w, k, f] = 0.0
                out[w, k, CP_GAP] = np.inf
    return clamped


@numba.njit(cache=True)
def interp_wheel_1d(wheel, y0, dy, y, out):
    """Wheel fields (``WH_*``) at shift y: linear, except status and counts (the larger of the two rows).

    Parameters
    ----------
    wheel : ndarray (n, 2, NW)
    y0, dy, y : float
        Table start, step and query shift [m].
    out : ndarray (2, NW)

    Returns
    -------
    int
        0 inside the table, 1 if clamped.
    """
    n = wheel.shape[0]
    i, t, clamped = _cell(y, y0, dy, n)
    for w in range(2):
        for f in range(NW):
            a, b = wheel[i, w, f], wheel[i + 1, w, f]
            if f == WH_STATUS or f == WH_N_CONTACT:
                out[w, f] = max(a, b)
            elif f == WH_MAIN_SLOT:
                out[w, f] = a if t < 0.5 else b
            elif f == WH_MIN_GAP and not (np.isfinite(a) and np.isfinite(b)):
                out[w, f] = a if t < 0.5 else b
            else:
                out[w, f] = (1.0 - t) * a + t * b
    return clamped


@numba.njit(cache=True)
def interp_wheelset_1d(wheelset, y0, dy, y, out):
    """Wheelset fields (``WS_*``: roll, height, Delta r, ...) at shift y, linear; returns 1 if clamped."""
    n = wheelset.shape[0]
    i, t, clamped = _cell(y, y0, dy, n)
    for f in range(NS):
        out[f] = (1.0 - t) * wheelset[i, f] + t * wheelset[i + 1, f]
    return clamped


@numba.njit(cache=True, inline="always")
def interp_contact_2d(contact, y0, dy, phi0, dphi, y, phi, out):
    """Contact points at (shift y, roll phi) from a 2-D table, bilinear over the valid corners.

    Parameters
    ----------
    contact : ndarray (ny, nphi, 2, 3, NF)
        ``ContactTable2D.contact`` (gaps at wheelset height z = 0: add z).
    y0, dy, phi0, dphi : float
        Table starts and steps [m, rad].
    y, phi : float
        Query shift [m] and roll [rad].
    out : ndarray (2, 3, NF)
        Corners where a slot is invalid are left out and the weights of the
        others renormalised; a slot invalid at all four corners gets valid = 0,
        gap = inf.

    Returns
    -------
    int
        0 inside, 1 if y or phi was clamped.
    """
    i, t, c1 = _cell(y, y0, dy, contact.shape[0])
    j, u, c2 = _cell(phi, phi0, dphi, contact.shape[1])
    for w in range(2):
        for k in range(N_SLOTS):
            wsum = 0.0
            for f in range(NF):
                out[w, k, f] = 0.0
            for a in range(2):
                for b in range(2):
                    wt = (t if a else 1.0 - t) * (u if b else 1.0 - u)
                    if contact[i + a, j + b, w, k, CP_VALID] > 0.0 and wt > 0.0:
                        wsum += wt
                        for f in range(NF):
                            out[w, k, f] += wt * contact[i + a, j + b, w, k, f]
            if wsum > 0.0:
                for f in range(NF):
                    out[w, k, f] /= wsum
                out[w, k, CP_VALID] = 1.0
            else:
                # no weighted valid corner: fall back to any valid corner (weights exactly 0)
                found = False
                for a in range(2):
                    for b in range(2):
                        if not found and contact[i + a, j + b, w, k, CP_VALID] > 0.0:
                            for f in range(NF):
                                out[w, k, f] = contact[i + a, j + b, w, k, f]
                            found = True
                if not found:
                    out[w, k, CP_GAP] = np.inf
    return 1 if (c1 or c2) else 0


@numba.njit(cache=True, inline="always")
def interp_wheel_2d(wheel, y0, dy, phi0, dphi, y, phi, out):
    """Wheel fields at (y, phi), bilinear; status and counts take the largest corner value; returns 1 if clamped."""
    i, t, c1 = _cell(y, y0, dy, wheel.shape[0])
    j, u, c2 = _cell(phi, phi0, dphi, wheel.shape[1])
    for w in range(2):
        for f in range(NW):
            if f == WH_STATUS or f == WH_N_CONTACT:
                out[w, f] = max(max(wheel[i, j, w, f], wheel[i + 1, j, w, f]),
                                max(wheel[i, j + 1, w, f], wheel[i + 1, j + 1, w, f]))
            elif f == WH_MAIN_SLOT or (f == WH_MIN_GAP and not np.isfinite(
                    wheel[i, j, w, f] + wheel[i + 1, j, w, f] + wheel[i, j + 1, w, f] + wheel[i + 1, j + 1, w, f])):
                out[w, f] = wheel[i + (1 if t >= 0.5 else 0), j + (1 if u >= 0.5 else 0), w, f]
            else:
                out[w, f] = ((1 - t) * (1 - u) * wheel[i, j, w, f] + t * (1 - u) * wheel[i + 1, j, w, f]
                             + (1 - t) * u * wheel[i, j + 1, w, f] + t * u * wheel[i + 1, j + 1, w, f])
    return 1 if (c1 or c2) else 0


# -- Python API ----------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ContactPoint:
    """One contact candidate of one wheel (track frame; see the module docstring for signs)."""

    slot: str
    gap: float                  # [m] vertical gap, < 0 is penetration
    y: float                    # [m] lateral position in the track frame
    z: float                    # [m] height of the rail surface there
    y_wheel: float              # [m] on the wheel profile (its frame, + field side, 0 at the tape circle)
    y_rail: float               # [m] on the rail profile (its frame, + field side)
    rolling_radius: float       # [m]
    contact_angle: float        # [rad] + when the rail pushes the wheel toward the track centre
    wheel_profile_angle: float  # [rad] slope angle of the wheel profile in the wheel's own frame
    curv_wheel_lat: float       # [1/m] convex positive
    curv_wheel_long: float      # [1/m]
    curv_rail_lat: float        # [1/m]
    curv_rail_long: float       # [1/m]
    edge: bool                  # at the end of a searched curve, not a smooth tangency


@dataclass(frozen=True)
class WheelContact:
    """All contact candidates of one wheel and its status."""

    side: str
    status: str
    points: tuple[ContactPoint, ...]
    n_contact: int
    back_face_y: float          # [m] track frame, at the lower end of the back face
    back_face_z: float          # [m]
    back_face_clearance: float  # [m] from the back face to the rail gauge point, + toward the track centre
    flange_tip_y: float         # [m]
    flange_tip_z: float         # [m]

    @property
    def main(self) -> ContactPoint | None:
        """The point with the smallest gap."""
        return min(self.points, key=lambda p: p.gap) if self.points else None


@dataclass(frozen=True)
class WheelsetContact:
    """Both wheels at one wheelset position."""

    shift: float
    roll: float
    z: float
    left: WheelContact
    right: WheelContact

    @property
    def delta_r(self) -> float:
        """Rolling radius difference r_left - r_right of the main points [m]."""
        if self.left.main is None or self.right.main is None:
            return math.nan
        return self.left.main.rolling_radius - self.right.main.rolling_radius


def _to_wheel(side, contact_w, wheel_w) -> WheelContact:
    pts = []
    for k in range(N_SLOTS):
        row = contact_w[k]
        if row[CP_VALID] > 0.0:
            pts.append(ContactPoint(SLOT_NAMES[k], *(float(row[f]) for f in range(CP_GAP, CP_EDGE)), bool(row[CP_EDGE])))
    return WheelContact(side=side, status=WHEEL_STATUS[int(wheel_w[WH_STATUS])], points=tuple(pts),
                        n_contact=int(wheel_w[WH_N_CONTACT]), back_face_y=float(wheel_w[WH_BACK_FACE_Y]),
                        back_face_z=float(wheel_w[WH_BACK_FACE_Z]),
                        back_face_clearance=float(wheel_w[WH_BACK_FACE_CLEARANCE]),
                        flange_tip_y=float(wheel_w[WH_FLANGE_TIP_Y]), flange_tip_z=float(wheel_w[WH_FLANGE_TIP_Z]))


class ContactGeometry:
    """Prepared contact geometry of a ``WheelsetOnTrack``: curves placed, grid and rail envelope ready.

    Parameters
    ----------
    setup : WheelsetOnTrack

    Attributes
    ----------
    rail_y : float
        Lateral position of the left rail's profile origin in the track frame [m].
    wheel_y : float
        Lateral position of the left wheel's tape circle in the wheelset frame [m].
    gauge_point : tuple
        (y, z) of the left rail's gauge point [m].
    rail_top : tuple
        (y, z) of the left rail's highest point [m].
    flangeway_play : float
        Lateral shift from centre to first flange contact estimated from the
        gauge-point level [m] (informative; the tables give the exact value).
    """

    def __init__(self, setup: WheelsetOnTrack):
        self.setup = setup
        st = setup.settings
        wc = prepare_curve(setup.wheel, st.curve)
        rc = prepare_curve(setup.rail, st.curve)
        r0 = setup.wheel_radius
        # rail: incline about the profile origin (top toward the track centre), place the gauge point
        inc = math.atan(setup.inclination)
        ci, si = math.cos(inc), math.sin(inc)
        rn = rc.nodes.copy()
        ry = ci * rc.nodes[:, C_Y] - si * rc.nodes[:, C_Z]
        rz = si * rc.nodes[:, C_Y] + ci * rc.nodes[:, C_Z]
        itop = int(np.argmax(rz))
        ztop = rz[itop]
        level = ztop - setup.gauge_point_depth
        below = np.nonzero(rz[:itop + 1] < level)[0]
        if below.size == 0:
            raise ParameterError("gauge_point_depth", setup.gauge_point_depth,
                                 f"within the depth of rail profile {setup.rail.name!r} on its gauge side "
                                 f"(it reaches only {1e3 * (ztop - rz[0]):.2f} mm below the top)", "m")
        k = below[-1]
        yg = ry[k] + (level - rz[k]) / (rz[k + 1] - rz[k]) * (ry[k + 1] - ry[k])
        self.rail_y = setup.gauge / 2.0 - yg
        rn[:, C_Y] = self.rail_y + ry
        rn[:, C_Z] = rz
        rn[:, C_TH] = rc.nodes[:, C_TH] + inc
        self.gauge_point = (setup.gauge / 2.0, level)
        self.rail_top = (float(rn[itop, C_Y]), float(ztop))
        self._R = np.ascontiguousarray(rn[rc.lo:rc.hi + 1])
        if not (np.diff(self._R[:, C_Y]) > 0).all():
            raise ParameterError("inclination", setup.inclination, "small enough that the rail head stays single-valued")
        # wheel: tape circle at back_to_back/2 - flange_back_y from the wheelset centre
        self.wheel_y = setup.back_to_back / 2.0 - setup.wheel.flange_back_y
        wn = wc.nodes.copy()
        wn[:, C_Y] = self.wheel_y + wc.nodes[:, C_Y]
        wn[:, C_Z] = -r0 + wc.nodes[:, C_Z]
        self._W = np.ascontiguousarray(wn[wc.lo:wc.hi + 1])
        self.wheel_curve, self.rail_curve = wc, rc
        # regions of the wheel: first points (from the tape circle toward the flange) reaching the angles
        yp, th = wc.nodes[:, C_Y], wc.nodes[:, C_TH]
        iz = int(np.argmin(np.abs(yp)))
        yp_root, yp_flange = -np.inf, -np.inf
        for i in range(iz, -1, -1):
            if yp_root == -np.inf and th[i] >= st.root_angle:
                yp_root = yp[i]
            if th[i] >= st.flange_angle:
                yp_flange = yp[i]
                break
        self.region_bounds = (float(yp_root), float(yp_flange))
        tip_y, tip_z = setup.wheel.flange_tip
        fb = setup.wheel.flange_back_y
        bf_z = float(setup.wheel.z[0])
        gy0 = float(self._R[0, C_Y])
        gh = st.grid_step
        ng = int(math.floor((self._R[-1, C_Y] - gy0) / gh)) + 1
        self._rz_grid = np.full(ng, -np.inf)
        _envelope(self._R[:, C_Y].copy(), self._R[:, C_Z].copy(), gy0, gh, self._rz_grid, False)
        if not np.isfinite(self._rz_grid).all():
            raise RuntimeError("rail envelope does not cover its own grid")  # cannot happen for increasing y
        par = np.zeros(NPAR)
        par[P_HW], par[P_HR], par[P_GY0], par[P_GH], par[P_R0] = wc.step, rc.step, gy0, gh, r0
        par[P_PROM], par[P_YP_ROOT], par[P_YP_FLANGE] = st.min_prominence, yp_root, yp_flange
        par[P_TIP_Y0], par[P_TIP_Z0] = self.wheel_y + tip_y, -r0 + tip_z
        par[P_BF_Y0], par[P_BF_Z0] = self.wheel_y + fb, -r0 + bf_z
        par[P_OUTER_Y0], par[P_OUTER_Z0] = self._W[-1, C_Y], self._W[-1, C_Z]
        par[P_Y_TOP], par[P_Y_GAUGE] = self.rail_top[0], setup.gauge / 2.0
        par[P_TOL], par[P_PHIMAX] = st.contact_tolerance, MAX_ROLL
        self._par = par
        self._ry_min, self._ry_max = float(self._R[0, C_Y]), float(self._R[-1, C_Y])
        # the wheelset must fit the track: flange tips inside the gauge points, rail heads under the treads
        tip_track = self.wheel_y + tip_y
        if tip_track >= setup.gauge / 2.0:
            bmax = setup.gauge - 2.0 * (tip_y - fb)
            raise ParameterError("back_to_back", setup.back_to_back,
                                 f"< {bmax:.4f} m for gauge = {setup.gauge} m: with this wheel the flange tips "
                                 f"({1e3 * tip_track:.1f} mm from the centre) would stand outside the gauge points "
                                 f"({1e3 * setup.gauge / 2:.1f} mm)", "m")
        if par[P_OUTER_Y0] <= self.rail_top[0]:
            bmin = 2.0 * (self.rail_top[0] - (self._W[-1, C_Y] - self.wheel_y) + fb)
            raise ParameterError("back_to_back", setup.back_to_back,
                                 f"> {bmin:.4f} m for gauge = {setup.gauge} m: the rail tops would lie outside "
                                 "the wheel treads", "m")
        self.flangeway_play = self._estimate_play()

    def _estimate_play(self) -> float:
        """Lateral clearance between flange flank and gauge point at the gauge-point level [m] (informative).

        The centred wheel is placed with its tape circle at the rail top; the
        tables give the exact shift of first flange contact.
        """
        w = self.setup.wheel
        lvl = self.gauge_point[1] - self.rail_top[1]
        itip = int(np.argmin(w.z))
        zf, yf = w.z[itip:], w.y[itip:]  # field-facing flank: z rises from the tip toward the tread
        above = np.nonzero(zf >= lvl)[0]
        if w.z[itip] >= lvl or above.size == 0:
            return math.nan
        k = above[0]
        y_at = yf[k - 1] + (lvl - zf[k - 1]) / (zf[k] - zf[k - 1]) * (yf[k] - yf[k - 1])
        return float(self.gauge_point[0] - (self.wheel_y + y_at))

    @property
    def tables(self) -> GeometryTables:
        """The placed curves and parameters the compiled searches work on (for searches outside this module)."""
        return GeometryTables(self._W, self._R, self._rz_grid, self._par, self._ry_min, self._ry_max)

    # -- single evaluations --
    def contacts(self, shift: float, roll: float = 0.0, z: float = 0.0) -> WheelsetContact:
        """Contact candidates of both wheels at a given wheelset position.

        Parameters
        ----------
        shift : float
            Lateral shift of the wheelset [m], positive to the left.
        roll : float
            Roll angle [rad], positive lifts the left wheel; |roll| <= MAX_ROLL.
        z : float
            Height of the axle centre above r0 [m]; gaps shift by z.

        Returns
        -------
        WheelsetContact
        """
        in_range("shift", shift, -MAX_SHIFT, MAX_SHIFT, unit="m")
        in_range("roll", roll, -MAX_ROLL, MAX_ROLL, unit="rad")
        contact = np.zeros((2, N_SLOTS, NF))
        wheel = np.zeros((2, NW))
        _evaluate(self._W, self._R, self._rz_grid, self._par, self._ry_min, self._ry_max,
                  float(shift), float(roll), float(z), contact, wheel)
        return WheelsetContact(shift=float(shift), roll=float(roll), z=float(z),
                               left=_to_wheel("left", contact[0], wheel[0]),
                               right=_to_wheel("right", contact[1], wheel[1]))

    def kinematic(self, shift: float) -> WheelsetContact:
        """Roll and height at which both wheels touch at ``shift`` [m], with the contacts there."""
        in_range("shift", shift, -MAX_SHIFT, MAX_SHIFT, unit="m")
        buf = np.zeros((N_SLOTS, NF))
        phi = _solve_roll(self._W, self._R, self._rz_grid, self._par, float(shift), buf)
        if not np.isfinite(phi):
            raise ParameterError("shift", shift, "a shift where both wheels can touch their rails", "m")
        h = _min_gap(self._W, self._R, self._rz_grid, self._par, float(shift), phi, buf)
        return self.contacts(shift, phi, -h)


@dataclass(frozen=True, eq=False)
class GeometryTables:
    """The placed profile curves and search parameters of a :class:`ContactGeometry`, for compiled searches.

    Attributes
    ----------
    wheel, rail : numpy.ndarray
        Nodes of the left wheel (wheelset frame) and left rail (track frame), columns ``C_Y, C_Z, C_TH, ...``.
    rail_envelope : numpy.ndarray
        Upper envelope of the rail head on the grid ``P_GY0 + j P_GH`` [m].
    parameters : numpy.ndarray
        Search parameters, indexed by the ``P_*`` constants.
    rail_y_min, rail_y_max : float
        Lateral extent of the rail curve [m].
    """

    wheel: np.ndarray
    rail: np.ndarray
    rail_envelope: np.ndarray
    parameters: np.ndarray
    rail_y_min: float
    rail_y_max: float


@dataclass(frozen=True, eq=False)
class ContactTable:
    """Contact geometry over lateral shift, roll and height from the kinematic constraint.

    Attributes
    ----------
    shift : ndarray (n,)
        Uniform grid of wheelset lateral shifts [m].
    contact : ndarray (n, 2, 3, NF)
        Per shift, wheel (0 left, 1 right) and slot (tread, root, flange): ``CP_*``
        fields; gaps relative to the kinematic height (0 at the touching point).
    wheel : ndarray (n, 2, NW)
        ``WH_*`` fields.
    wheelset : ndarray (n, NS)
        ``WS_*`` fields: roll [rad], height [m], Delta r [m], contact angle
        difference [rad], roll parameter b0 d(roll)/d(shift) [-].
    b0 : float
        Half the lateral distance between the main contact points at zero shift [m].
    """

    setup: WheelsetOnTrack
    shift: np.ndarray
    contact: np.ndarray
    wheel: np.ndarray
    wheelset: np.ndarray
    b0: float

    @property
    def y0(self) -> float:
        return float(self.shift[0])

    @property
    def dy(self) -> float:
        return float(self.shift[1] - self.shift[0])

    @property
    def roll(self) -> np.ndarray:
        return self.wheelset[:, WS_ROLL]

    @property
    def z(self) -> np.ndarray:
        return self.wheelset[:, WS_Z]

    @property
    def delta_r(self) -> np.ndarray:
        """Rolling radius difference r_left - r_right [m]."""
        return self.wheelset[:, WS_DELTA_R]

    @property
    def delta_angle(self) -> np.ndarray:
        return self.wheelset[:, WS_DELTA_ANGLE]

    @property
    def roll_parameter(self) -> np.ndarray:
        return self.wheelset[:, WS_ROLL_PARAMETER]

    def field(self, name: str, wheel: int = 0) -> np.ndarray:
        """(n, 3) array of one contact field (``CONTACT_FIELDS``) of one wheel (0 left, 1 right)."""
        if name not in CONTACT_FIELDS:
            raise ParameterError("name", name, "one of " + ", ".join(CONTACT_FIELDS))
        return self.contact[:, wheel, :, CONTACT_FIELDS.index(name)]

    def main(self, name: str, wheel: int = 0) -> np.ndarray:
        """(n,) array of one contact field at each row's main (smallest-gap) point."""
        slot = self.wheel[:, wheel, WH_MAIN_SLOT].astype(int)
        vals = self.field(name, wheel)
        out = np.full(self.shift.size, np.nan)
        ok = slot >= 0
        out[ok] = vals[np.nonzero(ok)[0], slot[ok]]
        return out

    def lookup(self, y: float) -> dict:
        """Interpolated contact, wheel and wheelset arrays at shift y [m] (calls the compiled look-ups)."""
        c = np.zeros((2, N_SLOTS, NF))
        w = np.zeros((2, NW))
        s = np.zeros(NS)
        clamped = interp_contact_1d(self.contact, self.y0, self.dy, float(y), c)
        interp_wheel_1d(self.wheel, self.y0, self.dy, float(y), w)
        interp_wheelset_1d(self.wheelset, self.y0, self.dy, float(y), s)
        return {"contact": c, "wheel": w, "wheelset": s, "clamped": bool(clamped)}


@dataclass(frozen=True, eq=False)
class ContactTable2D:
    """Contact geometry over (shift, roll) with gaps at wheelset height z = 0 (add z for another height).

    ``contact`` (ny, nphi, 2, 3, NF), ``wheel`` (ny, nphi, 2, NW); grids ``shift`` [m], ``roll`` [rad].
    """

    setup: WheelsetOnTrack
    shift: np.ndarray
    roll: np.ndarray
    contact: np.ndarray
    wheel: np.ndarray

    def lookup(self, y: float, phi: float) -> dict:
        c = np.zeros((2, N_SLOTS, NF))
        w = np.zeros((2, NW))
        y0, dy = float(self.shift[0]), float(self.shift[1] - self.shift[0])
        p0, dp = float(self.roll[0]), float(self.roll[1] - self.roll[0])
        clamped = interp_contact_2d(self.contact, y0, dy, p0, dp, float(y), float(phi), c)
        interp_wheel_2d(self.wheel, y0, dy, p0, dp, float(y), float(phi), w)
        return {"contact": c, "wheel": w, "clamped": bool(clamped)}


def _grid(name, lo, hi, step, unit):
    step = positive(f"{name}_step", step, unit)
    if not hi > lo:
        raise ParameterError(f"{name}_max", hi, f"> {name}_min = {lo}", unit)
    n = int(round((hi - lo) / step))
    if abs(lo + n * step - hi) > 1e-9 * max(1.0, abs(hi)) + 1e-12:
        raise ParameterError(f"{name}_step", step, f"dividing [{lo}, {hi}] into whole steps", unit)
    if n < 1 or n > 200000:
        raise ParameterError(f"{name}_step", step, f"giving 1..200000 steps over [{lo}, {hi}]", unit)
    return lo + step * np.arange(n + 1)


def _geometry(setup_or_geometry) -> ContactGeometry:
    if isinstance(setup_or_geometry, ContactGeometry):
        return setup_or_geometry
    if isinstance(setup_or_geometry, WheelsetOnTrack):
        return ContactGeometry(setup_or_geometry)
    raise ParameterError("setup", type(setup_or_geometry).__name__, "a WheelsetOnTrack or a ContactGeometry")


def _continue_missing(contact, wheel, fade_gap):
    """Continue each slot one node into where its candidate does not exist (in place), for the bilinear look-up.

    A node where slot k is missing but one of its 8 neighbours holds it gets the mean of those
    neighbours' fields, with the gap raised to at least the node's smallest gap + ``fade_gap``
    and ``CP_EDGE`` = 1 (not a tangency of this node). The look-up then blends the point's gap from
    its value at the node where it exists to out of contact at the next one: its penetration, and
    the force, vary continuously. Nodes of a wheel off its rail are not filled.
    """
    ny, nphi = contact.shape[:2]
    for w in range(2):
        on = wheel[:, :, w, WH_STATUS] < WHEEL_DERAILED_FIELD_SIDE
        ming = wheel[:, :, w, WH_MIN_GAP]
        for k in range(N_SLOTS):
            sl = contact[:, :, w, k]
            valid = sl[:, :, CP_VALID] > 0.0
            acc = np.zeros((ny, nphi, NF))
            cnt = np.zeros((ny, nphi))
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    if di == 0 and dj == 0:
                        continue
                    src_i = slice(max(di, 0), ny + min(di, 0))
                    dst_i = slice(max(-di, 0), ny + min(-di, 0))
                    src_j = slice(max(dj, 0), nphi + min(dj, 0))
                    dst_j = slice(max(-dj, 0), nphi + min(-dj, 0))
                    v = valid[src_i, src_j]
                    acc[dst_i, dst_j] += np.where(v[..., None], sl[src_i, src_j], 0.0)
                    cnt[dst_i, dst_j] += v
            fill = ~valid & (cnt > 0) & on & np.isfinite(ming)
            if not fill.any():
                continue
            new = acc[fill] / cnt[fill][:, None]
            new[:, CP_VALID] = 1.0
            new[:, CP_EDGE] = 1.0
            new[:, CP_GAP] = np.maximum(new[:, CP_GAP], ming[fill] + fade_gap)
            sl[fill] = new


def build_contact_table(setup, shift_min: float = -0.015, shift_max: float = 0.015,
                        shift_step: float = 1e-4) -> ContactTable:
    """Tabulate the contact geometry over lateral shift, roll from the kinematic constraint.

    Parameters
    ----------
    setup : WheelsetOnTrack or ContactGeometry
    shift_min, shift_max, shift_step : float
        Uniform shift grid [m] (default -15..15 mm every 0.1 mm).

    Returns
    -------
    ContactTable
        Rows where no roll lets both wheels touch (a wheel off its rail) have
        wheelset valid = 0 and NaN roll.

    References
    ----------
    A.H. Wickens, Fundamentals of rail vehicle dynamics (2003), sec. 2.3
    (kinematic constraint, roll coefficient).
    """
    g = _geometry(setup)
    in_range("shift_min", shift_min, -MAX_SHIFT, MAX_SHIFT, unit="m")
    in_range("shift_max", shift_max, -MAX_SHIFT, MAX_SHIFT, unit="m")
    shifts = _grid("shift", float(shift_min), float(shift_max), float(shift_step), "m")
    n = shifts.size
    contact = np.zeros((n, 2, N_SLOTS, NF))
    wheel = np.zeros((n, 2, NW))
    wheelset = np.zeros((n, NS))
    _table_1d(g._W, g._R, g._rz_grid, g._par, g._ry_min, g._ry_max, shifts, contact, wheel, wheelset)
    centre = g.kinematic(0.0)
    b0 = 0.5 * (centre.left.main.y - centre.right.main.y)
    ok = wheelset[:, WS_VALID] > 0
    if ok.sum() >= 2:
        wheelset[ok, WS_ROLL_PARAMETER] = b0 * np.gradient(wheelset[ok, WS_ROLL], shifts[ok])
    return ContactTable(setup=g.setup, shift=shifts, contact=contact, wheel=wheel, wheelset=wheelset, b0=float(b0))


def build_contact_table_2d(setup, shift_min: float = -0.015, shift_max: float = 0.015, shift_step: float = 5e-4,
                           roll_min: float = -0.02, roll_max: float = 0.02, roll_step: float = 2e-3) -> ContactTable2D:
    """Tabulate the contact geometry over (shift, roll) with gaps at z = 0 (elastic contact, wheel lift).

    Parameters
    ----------
    setup : WheelsetOnTrack or ContactGeometry
    shift_min, shift_max, shift_step : float
        Shift grid [m].
    roll_min, roll_max, roll_step : float
        Roll grid [rad], within +-MAX_ROLL.

    Returns
    -------
    ContactTable2D
    """
    g = _geometry(setup)
    in_range("shift_min", shift_min, -MAX_SHIFT, MAX_SHIFT, unit="m")
    in_range("shift_max", shift_max, -MAX_SHIFT, MAX_SHIFT, unit="m")
    in_range("roll_min", roll_min, -MAX_ROLL, MAX_ROLL, unit="rad")
    in_range("roll_max", roll_max, -MAX_ROLL, MAX_ROLL, unit="rad")
    shifts = _grid("shift", float(shift_min), float(shift_max), float(shift_step), "m")
    rolls = _grid("roll", float(roll_min), float(roll_max), float(roll_step), "rad")
    contact = np.zeros((shifts.size, rolls.size, 2, N_SLOTS, NF))
    wheel = np.zeros((shifts.size, rolls.size, 2, NW))
    _table_2d(g._W, g._R, g._rz_grid, g._par, g._ry_min, g._ry_max, shifts, rolls, contact, wheel)
    _continue_missing(contact, wheel, g.setup.settings.fade_gap)
    return ContactTable2D(setup=g.setup, shift=shifts, roll=rolls, contact=contact, wheel=wheel)


def rail_contact_end_shift(setup, roll_min: float = 0.0, roll_max: float = 0.0) -> float:
    """Lateral shift [m] beyond which neither wheel touches its rail, at any roll in [roll_min, roll_max].

    The end of rail contact as this module marks it (``_evaluate``): the flanging wheel's flange tip
    past the field-side end of its rail's searched head (``derailed_field_side``) and the other
    wheel's outer tread end past the gauge-side end of its rail's head (``dropped_inside``). Both
    are rigid rotations of fixed profile points, exact in shift and roll, so the bound is exact for
    the tables: every row of a 2-D table with ``|shift|`` above it, on either side (the two sides are
    mirror images, so the roll range is taken with its mirror), has both wheels off at every roll of
    the range. S1002 on 60E1 1:40, 1435 / 1360 mm: at roll 0 the other wheel's outer edge passes the
    gauge side of its head at 92.5 mm and the flange tip leaves the field side at 94.2 mm; over
    +-30 mrad the bound is 109 mm (r0 0.46 m; 112 mm for r0 0.55 m on 1:30: the roll moves the flange
    tip sideways by about (r0 + flange height) roll).

    Parameters
    ----------
    setup : WheelsetOnTrack or ContactGeometry
    roll_min, roll_max : float
        Roll range [rad] of the table, within +-MAX_ROLL.

    Returns
    -------
    float
        The shift [m] (positive; the same on the negative side).
    """
    g = _geometry(setup)
    in_range("roll_min", roll_min, -MAX_ROLL, MAX_ROLL, unit="rad")
    in_range("roll_max", roll_max, roll_min, MAX_ROLL, unit="rad")
    par = g._par
    phi = np.linspace(float(roll_min), float(roll_max), 201)
    phi = np.concatenate((phi, -phi))
    c, s = np.cos(phi), np.sin(phi)
    # left wheel (canonical shift y, roll phi): flange tip y + c tip_y - s tip_z past the head's field end
    field = g._ry_max - (c * par[P_TIP_Y0] - s * par[P_TIP_Z0])
    # right wheel (canonical -y, -phi): outer end -y + c out_y + s out_z inside the head's gauge end
    inside = c * par[P_OUTER_Y0] + s * par[P_OUTER_Z0] - g._ry_min
    return float(max(field.max(), inside.max()))
