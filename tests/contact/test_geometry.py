"""Contact geometry: symmetry, closed-form cone, flange angle, two-point contact, tables, look-ups, bad input."""

import math

import numba
import numpy as np
import pytest
from scipy.optimize import brentq

from workbench.contact import geometry as G
from workbench.contact.geometry import (ContactGeometry, WheelsetOnTrack, build_contact_table,
                                        build_contact_table_2d, parse_inclination)
from workbench.contact.profiles import Profile, s1002_radius_offset
from workbench.params import ParameterError

LAMBDA, R_RAIL, R0 = 0.05, 0.010, 0.45  # synthetic cone on a round-topped rail


@pytest.fixture(scope="module")
def s1002_60e1():
    return ContactGeometry(WheelsetOnTrack(wheel="S1002", rail="60E1", inclination="1:40"))


@pytest.fixture(scope="module")
def s1002_table(s1002_60e1):
    return build_contact_table(s1002_60e1)


def _cone_and_round_rail():
    y = np.linspace(-0.070, 0.060, 1301)
    cone = Profile("cone", "wheel", y, LAMBDA * y, "synthetic cone", "none", flange_back_y=-0.070)
    # crown circle R_RAIL down to where its tangent is 1:20 from vertical, then straight 1:20 flanks
    al = math.atan(1.0 / 20.0)
    t = np.linspace(-(math.pi / 2 - al), math.pi / 2 - al, 4001)
    yc, zc = R_RAIL * np.sin(t), -R_RAIL + R_RAIL * np.cos(t)
    fz = np.linspace(zc[-1], -0.030, 200)
    fy = yc[-1] + (zc[-1] - fz) * math.tan(al)
    rail = Profile("round", "rail", np.concatenate((-fy[:0:-1], yc, fy[1:])),
                   np.concatenate((fz[:0:-1], zc, fz[1:])), "synthetic", "none")
    return cone, rail


@pytest.fixture(scope="module")
def cone_geometry():
    cone, rail = _cone_and_round_rail()
    return ContactGeometry(WheelsetOnTrack(wheel=cone, rail=rail, inclination=0, wheel_radius=R0))


def _cone_exact(g, y):
    """Rigid cone wheelset on round rails, solved independently: tangency of the rolled cone lines."""
    b, c = g.wheel_y, g.rail_y

    def heights(phi):
        out = []
        for sg in (1.0, -1.0):  # left, then the right wheel mirrored
            ph = sg * phi
            p = np.array([sg * y + b * math.cos(ph) + R0 * math.sin(ph), R0 + b * math.sin(ph) - R0 * math.cos(ph)])
            a = math.atan(LAMBDA) + ph
            n = np.array([-math.sin(a), math.cos(a)])
            centre = np.array([c, -R_RAIL])
            out.append(((R_RAIL - (p - centre) @ n) / math.cos(a), p, a, n, centre))
        return out

    phi = brentq(lambda q: heights(q)[0][0] - heights(q)[1][0], -0.01, 0.01, xtol=1e-17)
    radii = []
    for z, p, a, n, centre in heights(phi):
        q = centre + R_RAIL * n  # tangent point on the rail circle
        along = (q - (p + [0.0, z])) @ np.array([math.cos(a), math.sin(a)])
        radii.append(R0 - LAMBDA * along / math.sqrt(1 + LAMBDA ** 2))
    return radii[0] - radii[1], phi


# -- closed form ------------------------------------------------------------------------------------

def test_pure_cone_rolling_radius_difference_matches_closed_form(cone_geometry):
    tab = build_contact_table(cone_geometry, -0.008, 0.008, 0.002)
    for y, dr, roll in zip(tab.shift, tab.delta_r, tab.roll):
        dr_exact, roll_exact = _cone_exact(cone_geometry, y)
        # a line and a circle are represented to < 1e-12 m by the Hermite curves; observed 3e-14 m
        assert dr == pytest.approx(dr_exact, abs=1e-12)
        assert roll == pytest.approx(roll_exact, abs=1e-12)


def test_pure_cone_delta_r_is_2_lambda_y_with_the_roll_effect(cone_geometry):
    tab = build_contact_table(cone_geometry, -0.008, 0.008, 0.002)
    ok = tab.shift != 0
    # rigid roll phi ~ Delta r/(2 b0) moves both contact points by (r0 + R_rail) phi (Wickens 2003, 2.3):
    # Delta r = 2 lambda y / (1 - lambda (r0 + R_rail)/b0); second-order terms observed 6e-5 relative
    lam_eff = LAMBDA / (1 - LAMBDA * (R0 + R_RAIL) / tab.b0)
    assert np.allclose(tab.delta_r[ok] / (2 * tab.shift[ok]), lam_eff, rtol=5e-4)
    assert lam_eff / LAMBDA - 1 > 0.03  # the effect is real (3.3 %), not hidden in the tolerance


def test_centred_wheelset_is_symmetric(s1002_60e1):
    k = s1002_60e1.kinematic(0.0)
    assert abs(k.roll) < 1e-14  # exact mirror symmetry, root-finder round-off only
    L, R = k.left.main, k.right.main
    assert L.y == pytest.approx(-R.y, abs=1e-14)
    assert L.rolling_radius == pytest.approx(R.rolling_radius, abs=1e-15)
    assert L.contact_angle == pytest.approx(R.contact_angle, abs=1e-15)
    assert k.delta_r == 0.0
    assert L.gap == 0.0 == R.gap


def test_rolling_radius_and_curvatures_follow_the_profiles(s1002_60e1):
    k = s1002_60e1.kinematic(0.002)
    p = k.left.main
    F = float(s1002_radius_offset(p.y_wheel * 1e3)) * 1e-3
    assert p.rolling_radius == pytest.approx(0.46 + F, abs=1e-8)  # spline vs definition, < 1e-5 mm
    assert p.curv_wheel_long == pytest.approx(math.cos(p.wheel_profile_angle) / p.rolling_radius, rel=1e-12)
    # crown arc R300 (|y_rail| < 10.2 mm) or shoulder R80: constant-curvature arcs, smoothing 0.5 mm
    rail_r = 0.300 if abs(p.y_rail) < 0.0095 else 0.080
    assert p.curv_rail_lat == pytest.approx(1 / rail_r, rel=2e-3)
    # wheel tread (hollow, concave): curvature of F(s) = F''/(1+F'^2)^1.5, negative = concave
    s = p.y_wheel * 1e3 + np.array([-0.01, 0.0, 0.01])
    f = s1002_radius_offset(s)
    f1, f2 = (f[2] - f[0]) / 0.02, (f[2] - 2 * f[1] + f[0]) / 1e-4
    assert p.curv_wheel_lat == pytest.approx(-1e3 * f2 / (1 + f1 ** 2) ** 1.5, rel=0.02)  # 0.5 mm Gaussian
    assert p.curv_rail_long == 0.0


@pytest.mark.parametrize("slope,offset_mm", [(1 / 40, 35.54), (1 / 30, 35.37), (1 / 20, 35.01), (0.0, 35.98)])
def test_gauge_point_offsets_match_the_reference(slope, offset_mm):
    g = ContactGeometry(WheelsetOnTrack(wheel="S1002", rail="60E1", inclination=slope))
    # track_gauge_and_inclination.csv: gauge point to rail-axis crown point, derived to 0.01 mm
    assert (g.rail_y - 1.435 / 2) * 1e3 == pytest.approx(offset_mm, abs=0.01)
    assert g.rail_top[1] - g.gauge_point[1] == pytest.approx(0.014, abs=1e-12)


# -- flange contact -----------------------------------------------------------------------------------

def test_contact_angle_at_flange_is_the_s1002_flange_angle(s1002_table):
    flange = s1002_table.field("valid", 0)[:, 2] > 0
    assert flange.any()
    wheel_angle = s1002_table.field("wheel_profile_angle_rad", 0)[flange, 2]
    # the S1002 flank E is a straight 70.00 deg line; it is reached at first flange contact
    assert math.degrees(wheel_angle.max()) == pytest.approx(70.0, abs=0.05)
    # in the track frame the contact angle is the wheel's plus the roll
    delta = s1002_table.field("contact_angle_rad", 0)[flange, 2]
    assert np.allclose(delta - wheel_angle, s1002_table.roll[flange], atol=1e-9)
    # flange contact only after the play is taken up: not before 5 mm (flangeway of 1435/1360)
    assert s1002_table.shift[flange].min() > 0.005


def test_two_point_contact_appears_near_flange_contact(s1002_table):
    n = s1002_table.wheel[:, 0, G.WH_N_CONTACT]
    # (S1002 on 1:40 also has two tread points near 0.2 mm, where the centred contact jumps)
    two = np.nonzero((n >= 2) & (s1002_table.shift > 0.003))[0]
    assert two.size > 0
    assert 0.004 < s1002_table.shift[two].min() and s1002_table.shift[two].max() < 0.007
    i = two[0]
    gaps = s1002_table.field("gap_m", 0)[i]
    angles = np.degrees(s1002_table.field("contact_angle_rad", 0)[i])
    valid = s1002_table.field("valid", 0)[i] > 0
    assert (gaps[valid] <= s1002_table.setup.settings.contact_tolerance).sum() >= 2
    # the two points are distinct places: tread and flange root, far apart in contact angle
    assert np.ptp(angles[valid]) > 5.0
    # right wheel mirrors the left at the mirrored shift
    j = np.argmin(np.abs(s1002_table.shift + s1002_table.shift[i]))
    assert s1002_table.wheel[j, 1, G.WH_N_CONTACT] == n[i]


def test_delta_r_is_odd_and_jumps_at_flange_contact(s1002_table):
    dr = s1002_table.delta_r
    # symmetric profiles: Delta r(-y) = -Delta r(y) to the solver's precision
    assert np.allclose(dr, -dr[::-1], atol=1e-9)
    assert dr[-1] > 0.015  # on the flange the radius difference exceeds 15 mm (flange height 28 mm)
    d = np.diff(dr)
    assert d.max() > 5e-3 and np.all(d > -1e-9)  # a jump at flange contact; never decreasing


def test_wheel_off_the_rail_is_reported(s1002_60e1):
    c = s1002_60e1.contacts(0.1)
    assert c.left.status == "derailed_field_side" and c.left.points == ()
    assert c.right.status == "dropped_inside" and c.right.points == ()
    c = s1002_60e1.contacts(-0.07)
    assert c.right.status == "flange_over_crown" and c.left.status == "on_rail"
    assert c.right.flange_tip_y < -s1002_60e1.rail_top[0]  # tip past the right rail's highest point


def test_back_face_clearance_follows_the_shift(s1002_60e1):
    for y in (0.0, 0.004):
        c = s1002_60e1.contacts(y, 0.0)
        # back faces at +-0.680 m in the wheelset, gauge points at +-0.7175 m
        assert c.left.back_face_clearance == pytest.approx(0.0375 - y, abs=1e-12)
        assert c.right.back_face_clearance == pytest.approx(0.0375 + y, abs=1e-12)
        assert c.left.back_face_y == pytest.approx(0.680 + y, abs=1e-12)


# -- tables and compiled look-ups ----------------------------------------------------------------------

def test_2d_table_holds_single_evaluations_and_interpolates_them(s1002_60e1, s1002_table):
    t2 = build_contact_table_2d(s1002_60e1, -0.004, 0.004, 0.002, -0.002, 0.002, 0.001)
    for i, y in enumerate(t2.shift):
        for j, phi in enumerate(t2.roll):
            c = s1002_60e1.contacts(y, phi)
            assert t2.contact[i, j, 0, :, G.CP_GAP].min() == c.left.main.gap  # same computation, bit for bit
        k = s1002_60e1.kinematic(y)
        assert s1002_60e1.contacts(y, k.roll).left.main.gap + k.z == pytest.approx(0.0, abs=1e-15)
        i1 = int(np.argmin(np.abs(s1002_table.shift - y)))
        assert s1002_table.z[i1] == pytest.approx(k.z, abs=1e-15)  # same solver, same numbers
        assert s1002_table.roll[i1] == pytest.approx(k.roll, abs=1e-15)
        # bilinear look-up at the kinematic roll (between grid lines): within the interpolation
        # bound (d phi)^2/8 max|d2 gap/d phi2|, the curvature taken from single evaluations
        slot = int(s1002_table.wheel[i1, 0, G.WH_MAIN_SLOT])
        h = 1e-4
        g = [s1002_60e1.contacts(y, k.roll + d).left.main.gap for d in (-h, 0.0, h)]
        bound = 1e-3 ** 2 / 8 * abs(g[0] - 2 * g[1] + g[2]) / h ** 2
        out = t2.lookup(y, k.roll)["contact"]
        assert abs(out[0, slot, G.CP_GAP] + k.z) <= 1.5 * bound + 1e-12


@numba.njit(cache=True)
def _compiled_lookup(contact, wheel, y0, dy, y, out_c, out_w):
    s = G.interp_contact_1d(contact, y0, dy, y, out_c)
    G.interp_wheel_1d(wheel, y0, dy, y, out_w)
    return s


def test_compiled_lookup_interpolates_the_table(s1002_table):
    t = s1002_table
    c = np.zeros((2, 3, G.NF))
    w = np.zeros((2, G.NW))
    i = 40
    assert _compiled_lookup(t.contact, t.wheel, t.y0, t.dy, t.shift[i], c, w) == 0
    valid = t.contact[i, :, :, G.CP_VALID] > 0
    # on a node: the row itself, up to the round-off of (y - y0)/dy (~1e-14 of a cell)
    assert np.allclose(c[valid], t.contact[i][valid], rtol=1e-10, atol=1e-15)
    ym = 0.5 * (t.shift[i] + t.shift[i + 1])
    _compiled_lookup(t.contact, t.wheel, t.y0, t.dy, ym, c, w)
    both = valid & (t.contact[i + 1, :, :, G.CP_VALID] > 0)
    assert np.allclose(c[both], 0.5 * (t.contact[i][both] + t.contact[i + 1][both]), rtol=1e-14, atol=1e-18)
    assert _compiled_lookup(t.contact, t.wheel, t.y0, t.dy, 1.0, c, w) == 1  # clamped beyond the table
    assert np.array_equal(w, t.wheel[-1])


# -- bad input -------------------------------------------------------------------------------------------

def test_back_to_back_larger_than_gauge_is_refused():
    with pytest.raises(ParameterError, match="'back_to_back' = 1.44 m .*smaller than gauge = 1.435"):
        WheelsetOnTrack(wheel="S1002", rail="60E1", back_to_back=1.44)


def test_wheelset_that_does_not_fit_the_gauge_is_refused():
    # S1002 flange tip 15 mm inside the back face: back-to-back must stay below 1.435 - 0.030 m
    with pytest.raises(ParameterError, match=r"'back_to_back' = 1.41 m .*< 1\.4050 m for gauge = 1.435"):
        ContactGeometry(WheelsetOnTrack(wheel="S1002", rail="60E1", back_to_back=1.41))
    with pytest.raises(ParameterError, match="rail tops would lie outside the wheel treads"):
        ContactGeometry(WheelsetOnTrack(wheel="S1002", rail="60E1", gauge=1.668, back_to_back=1.36))


def test_second_inclination_on_a_canted_rail_is_refused():
    with pytest.raises(ParameterError, match="already carries inclination 1:40"):
        WheelsetOnTrack(wheel="MBench_S1002_v3", rail="MBench_UIC60_v3", inclination="1:40")
    with pytest.raises(ParameterError, match="'wheel'"):
        WheelsetOnTrack(wheel="60E1", rail="60E1")


def test_inclination_strings():
    assert parse_inclination("1:40") == 0.025 and parse_inclination("1/20") == 0.05
    assert parse_inclination(0) == 0.0 and parse_inclination("0") == 0.0
    for bad in ("1:0", "steep", -0.01, 0.2):
        with pytest.raises(ParameterError, match="'inclination'"):
            parse_inclination(bad)


def test_out_of_range_positions_are_refused(s1002_60e1):
    with pytest.raises(ParameterError, match="'roll'"):
        s1002_60e1.contacts(0.0, 0.2)
    with pytest.raises(ParameterError, match="'shift_step'"):
        build_contact_table(s1002_60e1, -0.01, 0.01, 0.0003)


# -- continuity of the 2-D table near the flange root ------------------------------------------------------

def test_2d_table_slots_are_continued_and_their_gaps_bounded_between_cells_at_the_flange_root(s1002_60e1):
    # the former problem zone: tread / flange root / flange two-point contact, R13 root on the R13 corner,
    # at the vehicle tables' resolution (0.5 mm x 1 mrad)
    dy, dphi = 5e-4, 1e-3
    t = build_contact_table_2d(s1002_60e1, 0.003, 0.009, dy, -0.01, 0.01, dphi)
    st = s1002_60e1.setup.settings
    c, ming = t.contact[:, :, 0], t.wheel[:, :, 0, G.WH_MIN_GAP]
    yp_root, yp_flange = s1002_60e1.region_bounds
    raw = np.zeros_like(t.contact)  # the search alone, without the continuation
    tb = s1002_60e1.tables
    G._table_2d(tb.wheel, tb.rail, tb.rail_envelope, tb.parameters, tb.rail_y_min, tb.rail_y_max, t.shift, t.roll,
                raw, np.zeros_like(t.wheel))
    for k in range(3):
        valid = c[..., k, G.CP_VALID] > 0
        real = raw[:, :, 0, k, G.CP_VALID] > 0
        cont = valid & ~real
        # a slot always holds its own part of the wheel (no shuffling of points between slots)
        yw = c[..., k, G.CP_Y_WHEEL][real]
        assert np.all(yw > yp_root) if k == 0 else (np.all((yw <= yp_root) & (yw > yp_flange)) if k == 1
                                                    else np.all(yw <= yp_flange))
        # every node next to one holding the slot holds it too (a real point or a continuation), so the
        # bilinear look-up never switches a point on or off inside a cell
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a = real[max(di, 0):real.shape[0] + min(di, 0), max(dj, 0):real.shape[1] + min(dj, 0)]
                b = valid[max(-di, 0):valid.shape[0] + min(-di, 0), max(-dj, 0):valid.shape[1] + min(-dj, 0)]
                assert np.all(b[a]), (k, di, dj)
        # a continuation lies out of contact by fade_gap beyond the node's smallest gap: its force fades
        assert np.all(c[..., k, G.CP_GAP][cont] >= ming[cont] + st.fade_gap - 1e-15)
        # between neighbouring real points the gap changes at most as the smallest gap of a rigid body can:
        # d g/d y = tan(d) (envelope theorem), d g/d phi <= lateral lever 0.76 m + r tan(d); 10 % for the
        # change of d within the cell, 2 um the search's prominence threshold. Before the slots followed the wheel regions this failed by 1.5 mm
        # (a 70 deg flange point and a 25 deg root point in one slot).
        g, d = c[..., k, G.CP_GAP], c[..., k, G.CP_ANGLE]
        for ax, step, lever in ((0, dy, None), (1, dphi, 0.76)):
            n = g.shape[ax]
            ga, gb = np.take(g, range(n - 1), axis=ax), np.take(g, range(1, n), axis=ax)
            ra, rb = np.take(real, range(n - 1), axis=ax), np.take(real, range(1, n), axis=ax)
            tan_d = np.tan(np.maximum(np.abs(np.take(d, range(n - 1), axis=ax)), np.abs(np.take(d, range(1, n), axis=ax))))
            bound = step * (tan_d if lever is None else lever + 0.5 * tan_d)
            both = ra & rb
            with np.errstate(invalid="ignore"):
                assert np.all(np.abs(ga - gb)[both] <= 1.1 * bound[both] + 2e-6), (k, ax)
