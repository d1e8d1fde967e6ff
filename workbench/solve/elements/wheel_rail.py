r"""Wheel-rail contact of one wheelset on its two rails: table geometry, Hertz normal force, creep forces.

::

        wheelset j (centre C, axle a)          contact point P of wheel w (side s = +1 left, -1 right)
            |<---- y shift --->|                 n  = (0, -s sin d, cos d)   normal, rail -> wheel
      ======o==================o======           ex = (1, 0, 0)              rolling direction
        (P_L)                  (P_R)             ey = (0, cos d, s sin d)    patch lateral (= n x ex)
      rail frame: origin on the centreline at s, x forward, y left (in the cant plane), z normal

Rail frame
    Rigid track (body i = ground): the track frame of the wheelset's own
    projection onto the alignment (:func:`..kinematics.track_frame`, warm
    started per body from the previous evaluation), origin the centreline
    point at top-of-rail level, rolled by the cant (h > 0 raises the right
    rail). Flexible track (body i = a track piece): the frame of body i,
    which the builder places at the centreline with the track frame's
    orientation; its motion moves the rails.
Wheelset pose relative to the rails
    ``p = T^T (C - origin)``: lateral shift ``y = p_y``, table height
    ``z = p_z - r0`` (axle centre height minus the nominal radius, the 2-D
    table's z); the axle direction ``a = T^T R_j e_y`` gives the roll
    ``atan2(a_z, a_y)`` (positive lifts the left wheel) and the yaw
    ``atan2(-a_x, a_y)`` (positive: nose to the left). The spin angle does
    not enter (wheels are bodies of revolution).
Contact points
    ``interp_contact_2d`` at (y, roll): up to three candidates per wheel
    (tread, flange root, flange) with vertical gap g(z=0), contact angle d,
    rolling radius r, principal curvatures. Gap at the actual height
    ``g + z``; normal penetration ``delta = -(g + z) cos d`` (as
    :mod:`workbench.contact.steady`). The table is that of the unyawed
    wheelset; for a yawed one the point is placed exactly on the wheel of
    revolution: ``P = C + (a . (P0 - C)) a + r u`` with ``u`` the unit
    vector from the axle toward the rail in the plane of a and n
    (``u = -(n - (n.a) a)/|...|``), P0 the table point. This reproduces the
    contact lead ``x_c = s r sin(psi) tan(d)`` of the steady model to first
    order in the yaw.
Normal force
    Hertz with damping (``hertz.hertz_normal_contact``): ``N = C_H
    delta^1.5 + c_n sqrt(delta) d(delta)/dt``, clipped at >= 0, relative
    curvatures ``A = (rho_wx + rho_rx)/2``, ``B = (rho_wy + rho_ry)/2``
    from the table, B raised to ``b_min`` at (nearly) conformal points (the
    steady model's regularisation). ``d(delta)/dt = -n . (v_w(P) - v_r(P))``,
    the approach of the wheel material toward the rail material along n
    (on rigid track plus the twist rate below).
Twisting track (rigid rails)
    The rail frame is the track frame at the wheelset's projected s, so the
    table's penetration depends on s as well as on the pose relative to
    the frame: in a cant transition the frame rolls with s (rate
    ``Omega_x = w_T . ex / (ds/dt) = -d(phi)/ds`` [rad/m], phi the cant
    angle, plus ``kappa grade / sqrt(1 + grade^2)`` on a curved grade;
    the other components of the frame's rate turn it about axes the
    unyawed table does not see, since p_x = 0). Rolling the frame by ``Omega_x ds``
    under a fixed wheelset changes delta of a point P by ``Omega_x ds
    n . (ex x (P - c))`` (frame coordinates: ``Omega_x (n_z y_P - n_y
    z_P) ds``, the rail's ramp at that point relative to the centreline).
    Hence (i) the twist rate ``ds/dt Omega_x n . (ex x (P - c)) = (w_T .
    ex) n . (ex x (P - c))`` is added to d(delta)/dt (the normal damping
    sees a wheel following its rising rail as at rest), and (ii) the
    gradient of the Hertz energy along s gives the wheelset the force
    ``-N d(delta)/ds grad_C(s)`` at its CoM, ``grad_C(s) = (cos psi,
    sin psi, 0) / (1 - kappa d)`` (s is the plan projection of the CoM;
    computed as ``-N twist (cos psi, sin psi, 0) / ((cos psi, sin psi, 0)
    . v_C)``), the opposite on the ground: a wheel rolling up its rising
    rail is pushed back, one rolling down pushed on, about ``N Omega_x
    y_P``. It acts on the CoM, not at P, because the potential depends
    on the CoM's s (at P, where the rolling wheel's material is nearly at
    rest, it would do no work); it is included in ``X_N`` / ``Y_N`` /
    ``Q_N``. At exactly ds/dt = 0 (a wheelset at rest) the rate per metre
    is not available (only ``w_T`` is stored) and the force is left out.
    Not included: the yaw moment of the true 3-D geometry (a yawed
    wheelset's two contact points lie at different s, about ``Omega_x
    b^2 (N_left + N_right)``, up to 120 N m per wheelset in the overturning
    transition) and the tilt of the rolling direction ``ex`` by
    ``Omega_x y_P`` (~1 mrad) in the creep forces (their power is
    accounted exactly either way). Flexible track: the rails are fixed in
    the piece's frame, the penetration has no explicit s, so no term.
Creepages (Kalker's, the ``creep`` convention)
    Relative velocity of the wheel material at P (``v_C + omega_j x (P - C)``)
    over the rail material at P (0 on ground; for a track piece its rigid
    motion, less the carrying motion of the track frame at its projected s
    when the piece is projected on the track: a moving track piece is a
    window travelling along rails at rest), in the contact frame, divided by the rolling speed
    ``V = max(|ex . v_C|, v_min)``: ``xi_x = slip . ex / V``,
    ``xi_y = slip . ey / V``, spin ``phi = (omega_j - omega_i) . n / V``
    [1/m]. ``v_min`` [m/s] keeps the normalisation finite at standstill
    (creepages are then velocity/v_min: a stiff viscous law, not a
    standstill model).
Creep forces
    ``creep.creep_forces_kernel`` (model code of ``creep.MODEL_CODES``,
    Polach by default) with the wheel's friction coefficient (a table
    parameter ``mu_left`` / ``mu_right``, so an event can change it at a time
    or a position) and Kalker's coefficients at the ellipse's a/b. Force on
    the wheelset at P: ``N n + Fx ex + Fy ey`` and the spin couple ``Mz n``;
    the exact opposite on body i (the track piece, or the ground slot).
A wheel off its rail
    A wheel whose geometry status is ``derailed_field_side`` or
    ``dropped_inside`` (no rail under it) gets no rail force; its
    ``derailed`` output is 1. The status of a look-up is the largest of its
    four table corners, so the wheel is off from the first cell that holds
    an off node. A table that runs on to
    :func:`workbench.contact.geometry.rail_contact_end_shift` (both wheels
    off at every roll of its range; ``build_vehicle(...,
    contact_range="full")``, the default with ``post_derailment=True``)
    makes the element hand a climbing or thrown wheelset over by itself: the
    rail force of each wheel ends where its flange tip passes the field side
    of the head or its outer edge the gauge side, and the post-derailment
    contact (:mod:`.obstacle`) takes the wheel.
Beyond the table
    Shift: the look-up is clamped to the table's last row. In a full-range
    table that row has both wheels off at every roll, so a wheelset further
    out gets no rail force, ``derailed`` = 1 on both wheels (the geometry is
    monotone: more shift moves the flange tip further to the field side and
    the other wheel's outer edge further inside). In a narrower table (the
    +-30 mm running table of ``build_vehicle``) a wheel still on its rail at
    the last row keeps that row's clamped geometry (not physical: flag
    ``table_clamped``). Roll: a roll xr beyond the table's edge roll is
    looked up, per wheel, at the edge roll and at the shift ``y_q = y + r0
    sin(xr) + s b_t (cos(xr) - 1)`` (where the extra roll about the axle
    centre moves that wheel's tread point), each point's gap raised by
    ``(y_P - y_q) sin(xr) + r (1 - cos(xr))`` (the rise of a point at
    lateral lever y_P - y_q and radius r under the extra roll; exact for
    the point matched laterally). Lateral mismatch elsewhere on the wheel:
    ``(r - r0) sin(xr) + (y_P - y_q - s b_t)(cos(xr) - 1)``, 1.4 mm at the
    flange tip (r - r0 = 28 mm) for xr = 50 mrad, 0.6 mm for 20 mrad, which
    the flange's steep slope turns into a gap error of the same order: a
    flange contact far beyond the table's roll is rough. The points keep
    their table positions on the profile (the tangency moving on the more
    rolled wheel is second order in xr): against a wider table, tread load
    within 1 % at 4 mrad beyond, 11 % at 10 mrad beyond
    (tests/vehicle/test_wheel_rail_range.py). Continuous at the edge roll.
    ``table_clamped`` is 1 whenever shift or roll lay outside the table.
A rail removed
    Event parameters ``rail_removed_left`` / ``rail_removed_right`` (0 at
    build: intact) scale that rail's contact force, creep forces, elastic
    energy and dissipation by ``1 - value`` (1: no rail; the high rail
    failure of :mod:`workbench.failures`).

Outputs (per wheel ``left_`` / ``right_``)
    ``Y_N``: lateral force of the rail ON THE WHEEL, rail-frame y (in the
    track plane), positive to the left (the criteria's ``wheel_<id>_Y_N``);
    ``Q_N``: force on the wheel along the rail-frame normal, positive up
    (compression); ``X_N`` longitudinal; ``contact_angle_rad`` of the most
    loaded point (0 with no load); ``creepage_x``, ``creepage_y``,
    ``spin_1_per_m`` of that point; ``rise_m``: height of the wheel's
    nominal tread point (the tape circle at ``+-b_t`` from the wheelset
    centre) above its nominal position on the rail crown, ``z + s b_t
    sin(roll)`` (0 at the centred, unloaded wheelset; the freight paper's
    Z_up; a loaded wheel at rest shows -delta, about -0.1 mm); ``derailed``
    (0/1). Wheelset: ``lateral_m`` (shift y), ``vertical_m`` (table z),
    ``roll_rad``, ``yaw_rad`` relative to the rails, ``s_m``,
    ``table_clamped`` (0/1: shift or roll outside the table, see above).
Energy
    Elastic: ``(2/5) C_H delta^2.5`` per loaded point. Dissipated: normal
    damping ``(N - C_H delta^1.5) d(delta)/dt`` and creep
    ``-V (Fx xi_x + Fy xi_y + Mz phi)``. The table-based penetration is not
    exactly the integral of the material approach rate, so the energy
    balance of a run with contact closes only to that geometric error.
    Without the twist terms (above) a cant transition drifted by the work
    of the missing force: one Australian passenger car at 25 m/s into R
    300 m through a 60 m transition to 150 mm cant gained 8.2 kJ in 3 s
    (the same at rtol 1e-6 and 1e-8), against 8.7 J on the pure curve;
    with them 6 J (tests/vehicle/test_transition_energy.py).
    Support power (flexible track): the creepages and the damping rate
    are taken against the rail material, i.e. without the window's
    carrying motion ``c_P = ds/dt c'(s) + w_T x (P - c)`` (see
    "Creepages"), while the bodies move with it; the difference, the power
    ``-[(N - C_H delta^1.5) n + Fx ex + Fy ey] . c_P - Mz n . w_T`` that
    the window's travel puts into the contact, is returned as support
    power (the work of the moving supports in the balance, as for the
    track-following ground points of the piece's springs). It changes no
    force. Without it the same car on flexible track drifted by 28 kJ in
    3 s (26 kJ with the curvature change alone, 10 kJ on the pure curve,
    0 on tangent track: the yaw couple of the longitudinal creep forces
    times the window's yaw rate V kappa); with it 6, 5 and 10 J.
    The creep power is >= 0 for Kalker's linear theory, Shen-Hedrick-Elkins
    and FASTSIM (their spin moment cancels the spin-lateral coupling);
    Polach has a lateral spin force but no spin moment, so at a spinning
    (flange) contact with the lateral creepage against that force its
    "dissipation" is negative: the model, not the accounting, creates
    energy there (tests/vehicle/test_wheel_rail_range.py). In violent flange
    impacts (a bare wheelset at 2 m/s lateral: MN loads, 0.6 mm lateral
    overlap) the table's slots (tread, root, flange, each its own Hertz
    point) appear and vanish while still penetrating and the balance gains
    some 10 % of the lateral impact energy; at 0.5 m/s (156 kN) 3 %.

Not modelled: yawed-wheelset geometry in the table (first order in yaw,
see above), track curvature in the rail curvatures, contact points on the
back of the flange or on a guard rail (the obstacles' layer).

References
----------
Kalker, J.J. (1990). Three-dimensional elastic bodies in rolling contact. Kluwer (creepages).
Iwnicki, S. (ed.) (2006). Handbook of railway vehicle dynamics. CRC, ch. 4 and 7 (contact frame,
creepages of a yawed wheelset, contact lead).
Johnson, K.L. (1985). Contact Mechanics, ch. 4 (Hertz).
"""

from __future__ import annotations

import math

import numpy as np

from ... import params as _p
from ...contact import creep as _creep
from ...contact import geometry as _geometry
from ...contact.creep import creep_forces_kernel, kalker_coefficients
from ...contact.geometry import (CP_ANGLE, CP_CURV_RAIL_LAT, CP_CURV_RAIL_LONG, CP_CURV_WHEEL_LAT,
                                 CP_CURV_WHEEL_LONG, CP_GAP, CP_RADIUS, CP_VALID, CP_Y, CP_Z, WH_STATUS,
                                 WHEEL_DERAILED_FIELD_SIDE, ContactTable2D, interp_contact_2d, interp_wheel_2d)
from ...contact.hertz import ContactMaterial, hertz_normal_contact
from .. import checks
from .._jit import hot
from ..element_type import ElementType, float_columns, int_columns
from ..kinematics import add_force, add_moment
from ..layout import ACTIVE, BODY_I, BODY_J, K_OMG, K_POS, K_TC, K_TS, K_TSD, K_TT, K_TW, K_VEL, OUT

# creep model code (contact.creep.MODEL_CODES); index of the contact table in wr_contact / wr_wheel; FASTSIM
# elements per strip and strips; rail_body 1: the rails move with body i (track piece), 0: track frame at s
INTS = int_columns(model=1, table=1, nx=1, ny=1, rail_body=1)
FLOATS = float_columns(
    r0=1,            # nominal rolling radius r0 [m] (table height z = axle height - r0)
    mu=2,            # friction coefficient left, right [-]
    E_star=1,        # contact modulus E* [Pa]
    G=1,             # combined shear modulus G [Pa]
    nu=1,            # combined Poisson ratio [-]
    c_n=1,           # Hertz normal damping c_n [N s/m^1.5]
    B_min=1,         # lower bound of the lateral relative curvature B [1/m]
    v_min=1,         # floor of the rolling speed in the creepages [m/s]
    k_A=1,           # Polach k_A [-]
    k_S=1,           # Polach k_S [-]
    y0=1, dy=1,      # table shift start and step [m]
    phi0=1, dphi=1,  # table roll start and step [rad]
    b_t=1,           # lateral distance of the nominal tread point from the wheelset centre [m]
    rail_off=2,      # rail removed, left, right [-]: contact scaled by (1 - value); 0 intact (events)
)
WR_MODEL, WR_TABLE, WR_NX, WR_NY, WR_RAIL_BODY = (INTS[n] for n in ("model", "table", "nx", "ny", "rail_body"))
(WR_R0, WR_MU, WR_ESTAR, WR_G, WR_NU, WR_CN, WR_BMIN, WR_VMIN, WR_KA, WR_KS, WR_Y0, WR_DY, WR_PHI0, WR_DPHI, WR_BT,
 WR_RAIL_OFF) = (FLOATS[n] for n in ("r0", "mu", "E_star", "G", "nu", "c_n", "B_min", "v_min", "k_A", "k_S", "y0",
                                     "dy", "phi0", "dphi", "b_t", "rail_off"))
WR_NF, WR_NW = _geometry.NF, _geometry.NW   # fields per contact point and per wheel of a table look-up

WHEEL_OUTPUTS = ("Y_N", "Q_N", "X_N", "contact_angle_rad", "creepage_x", "creepage_y", "spin_1_per_m", "rise_m",
                 "derailed")
N_WHEEL_OUT = len(WHEEL_OUTPUTS)
WHEELSET_OUTPUTS = ("lateral_m", "vertical_m", "roll_rad", "yaw_rad", "s_m", "table_clamped")
OUTPUTS = WHEELSET_OUTPUTS + tuple(f"{side}_{o}" for side in ("left", "right") for o in WHEEL_OUTPUTS)
N_WS_OUT = len(WHEELSET_OUTPUTS)


def _system_arrays(store, rows, slot) -> dict:
    """Stacked contact and wheel tables of the System's wheel-rail elements (a 2 x 2 dummy when there are none)."""
    tables = store.get("tables", [])
    if not tables:
        return {"wr_contact": np.zeros((1, 2, 2, 2, 3, WR_NF)), "wr_wheel": np.zeros((1, 2, 2, 2, WR_NW))}
    return {"wr_contact": np.ascontiguousarray(np.stack([t.contact for t in tables])),
            "wr_wheel": np.ascontiguousarray(np.stack([t.wheel for t in tables]))}


def _work_arrays(S) -> dict:
    return {"wr_cp": np.zeros((2, 3, WR_NF)), "wr_wh": np.zeros((2, WR_NW))}


TYPE = ElementType(
    "wheel_rail", "wr", __name__, INTS, FLOATS, OUTPUTS,
    # a rail removed (high rail failure, workbench.failures): that rail's whole contact force, elastic energy and
    # dissipation are scaled by (1 - rail_removed_<side>); 0 (the build default) is the intact rail, 1 no rail
    parameters={"mu_left": WR_MU, "mu_right": WR_MU + 1, "normal_damping": WR_CN,
                "rail_removed_left": WR_RAIL_OFF, "rail_removed_right": WR_RAIL_OFF + 1},
    evaluate_args=("S.wr_contact", "S.wr_wheel", "W.wr_cp", "W.wr_wh"),
    system_arrays=(("wr_contact", "np.ndarray", "(n_tables, ny, nphi, 2, 3, NF) stacked ContactTable2D.contact"),
                   ("wr_wheel", "np.ndarray", "(n_tables, ny, nphi, 2, NW) stacked ContactTable2D.wheel")),
    work_arrays=(("wr_cp", "np.ndarray", "(2, 3, NF) one contact-table look-up (wheel_rail)"),
                 ("wr_wh", "np.ndarray", "(2, NW) one wheel-table look-up (wheel_rail)")),
    make_system_arrays=_system_arrays, make_work_arrays=_work_arrays, projects_body_j=True)


@hot
def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, contact, wheel, cp, wh):
    """Contact forces of every wheelset; returns (elastic energy [J], dissipated power [W], support power [W]).

    ``contact``, ``wheel``: the stacked 2-D contact tables (table, shift, roll, ...); ``cp``, ``wh``: scratch
    (2, 3, NF) and (2, NW) for one look-up.
    """
    energy = 0.0
    diss = 0.0
    support = 0.0
    for e in range(it.shape[0]):
        o = it[e, OUT]
        if ft[e, ACTIVE] == 0.0:
            for k in range(N_WS_OUT + 2 * N_WHEEL_OUT):
                eout[o + k] = 0.0
            continue
        bi = it[e, BODY_I]
        bj = it[e, BODY_J]
        # rail frame F (columns x, y, z in global) and origin c: track frame at the wheelset's s, or body i
        if it[e, WR_RAIL_BODY] != 0:
            F = R
            fb = bi
            cx = kin[bi, K_POS]
            cy = kin[bi, K_POS + 1]
            cz = kin[bi, K_POS + 2]
        else:
            F = TT
            fb = bj
            cx = kin[bj, K_TC]
            cy = kin[bj, K_TC + 1]
            cz = kin[bj, K_TC + 2]
        dx = kin[bj, K_POS] - cx
        dyy = kin[bj, K_POS + 1] - cy
        dz = kin[bj, K_POS + 2] - cz
        px = F[fb, 0, 0] * dx + F[fb, 1, 0] * dyy + F[fb, 2, 0] * dz
        py = F[fb, 0, 1] * dx + F[fb, 1, 1] * dyy + F[fb, 2, 1] * dz
        pz = F[fb, 0, 2] * dx + F[fb, 1, 2] * dyy + F[fb, 2, 2] * dz
        # axle direction (body y axis) in the rail frame
        ax = F[fb, 0, 0] * R[bj, 0, 1] + F[fb, 1, 0] * R[bj, 1, 1] + F[fb, 2, 0] * R[bj, 2, 1]
        ay = F[fb, 0, 1] * R[bj, 0, 1] + F[fb, 1, 1] * R[bj, 1, 1] + F[fb, 2, 1] * R[bj, 2, 1]
        az = F[fb, 0, 2] * R[bj, 0, 1] + F[fb, 1, 2] * R[bj, 1, 1] + F[fb, 2, 2] * R[bj, 2, 1]
        roll = math.atan2(az, ay)
        yaw = math.atan2(-ax, ay)
        z = pz - ft[e, WR_R0]
        eout[o] = py
        eout[o + 1] = z
        eout[o + 2] = roll
        eout[o + 3] = yaw
        eout[o + 4] = kin[bj, K_TS]
        tab = it[e, WR_TABLE]
        # roll beyond the table: looked up at its edge roll with the shift the extra roll xr gives the lower
        # wheel parts, per wheel in the loop below, the gaps corrected there (docstring "Beyond the table")
        xr = 0.0
        phi_end = ft[e, WR_PHI0] + (contact.shape[2] - 1) * ft[e, WR_DPHI]
        if roll > phi_end:
            xr = roll - phi_end
        elif roll < ft[e, WR_PHI0]:
            xr = roll - ft[e, WR_PHI0]
        sxr = math.sin(xr)
        yq = py + ft[e, WR_R0] * sxr
        clamped = interp_contact_2d(contact[tab], ft[e, WR_Y0], ft[e, WR_DY], ft[e, WR_PHI0], ft[e, WR_DPHI], yq,
                                    roll - xr, cp)
        interp_wheel_2d(wheel[tab], ft[e, WR_Y0], ft[e, WR_DY], ft[e, WR_PHI0], ft[e, WR_DPHI], yq, roll - xr, wh)
        eout[o + 5] = 1.0 if (clamped != 0 or xr != 0.0) else 0.0
        # rolling speed along the rails
        vcx = kin[bj, K_VEL]
        vcy = kin[bj, K_VEL + 1]
        vcz = kin[bj, K_VEL + 2]
        vroll = abs(F[fb, 0, 0] * vcx + F[fb, 1, 0] * vcy + F[fb, 2, 0] * vcz)
        V = vroll if vroll > ft[e, WR_VMIN] else ft[e, WR_VMIN]
        # global axle direction
        gax = R[bj, 0, 1]
        gay = R[bj, 1, 1]
        gaz = R[bj, 2, 1]
        for w in range(2):
            s = 1.0 if w == 0 else -1.0
            ow = o + N_WS_OUT + N_WHEEL_OUT * w
            eout[ow + 7] = z + s * ft[e, WR_BT] * math.sin(roll)
            if xr != 0.0:
                # beyond the table's roll: this wheel's own look-up shift, its tread point at lever s b_t
                yq = py + ft[e, WR_R0] * sxr + s * ft[e, WR_BT] * (math.cos(xr) - 1.0)
                interp_contact_2d(contact[tab], ft[e, WR_Y0], ft[e, WR_DY], ft[e, WR_PHI0], ft[e, WR_DPHI], yq,
                                  roll - xr, cp)
                interp_wheel_2d(wheel[tab], ft[e, WR_Y0], ft[e, WR_DY], ft[e, WR_PHI0], ft[e, WR_DPHI], yq,
                                roll - xr, wh)
            off = wh[w, WH_STATUS] >= WHEEL_DERAILED_FIELD_SIDE
            eout[ow + 8] = 1.0 if off else 0.0
            fy_sum = 0.0
            fz_sum = 0.0
            fx_sum = 0.0
            n_best = 0.0
            d_best = 0.0
            x_best = 0.0
            yb_best = 0.0
            sp_best = 0.0
            mu = ft[e, WR_MU + w]
            keep = 1.0 - ft[e, WR_RAIL_OFF + w]  # 0: this rail removed (event parameter rail_removed_<side>)
            if not off and keep > 0.0:
                for k in range(3):
                    if cp[w, k, CP_VALID] == 0.0:
                        continue
                    gap = cp[w, k, CP_GAP] + z
                    if xr != 0.0:  # the extra roll lifts the point by its lever and its radius' tilt
                        gap += (cp[w, k, CP_Y] - yq) * sxr + cp[w, k, CP_RADIUS] * (1.0 - math.cos(xr))
                    if not gap < 0.0:
                        continue
                    d = cp[w, k, CP_ANGLE]
                    sd = math.sin(d)
                    cd = math.cos(d)
                    delta = -gap * cd
                    # contact frame in the rail frame -> global
                    nly = -s * sd
                    nlz = cd
                    eyy = cd
                    eyz = s * sd
                    nx = F[fb, 0, 1] * nly + F[fb, 0, 2] * nlz
                    ny = F[fb, 1, 1] * nly + F[fb, 1, 2] * nlz
                    nz = F[fb, 2, 1] * nly + F[fb, 2, 2] * nlz
                    ex = F[fb, 0, 0]
                    ey = F[fb, 1, 0]
                    ez = F[fb, 2, 0]
                    tx = F[fb, 0, 1] * eyy + F[fb, 0, 2] * eyz
                    ty = F[fb, 1, 1] * eyy + F[fb, 1, 2] * eyz
                    tz = F[fb, 2, 1] * eyy + F[fb, 2, 2] * eyz
                    # table point P0 (rail frame x = p_x) -> axial station; P on the wheel of revolution
                    qy = cp[w, k, CP_Y]
                    qz = cp[w, k, CP_Z]
                    p0x = cx + F[fb, 0, 0] * px + F[fb, 0, 1] * qy + F[fb, 0, 2] * qz
                    p0y = cy + F[fb, 1, 0] * px + F[fb, 1, 1] * qy + F[fb, 1, 2] * qz
                    p0z = cz + F[fb, 2, 0] * px + F[fb, 2, 1] * qy + F[fb, 2, 2] * qz
                    axial = (gax * (p0x - kin[bj, K_POS]) + gay * (p0y - kin[bj, K_POS + 1])
                             + gaz * (p0z - kin[bj, K_POS + 2]))
                    na = nx * gax + ny * gay + nz * gaz
                    ux = -(nx - na * gax)
                    uy = -(ny - na * gay)
                    uz = -(nz - na * gaz)
                    un = math.sqrt(ux * ux + uy * uy + uz * uz)
                    r = cp[w, k, CP_RADIUS]
                    rx = axial * gax + r * ux / un
                    ry = axial * gay + r * uy / un
                    rz = axial * gaz + r * uz / un
                    Px = kin[bj, K_POS] + rx
                    Py = kin[bj, K_POS + 1] + ry
                    Pz = kin[bj, K_POS + 2] + rz
                    # material velocities at P: wheel minus rail
                    wjx = kin[bj, K_OMG]
                    wjy = kin[bj, K_OMG + 1]
                    wjz = kin[bj, K_OMG + 2]
                    sx = vcx + wjy * rz - wjz * ry
                    sy = vcy + wjz * rx - wjx * rz
                    sz = vcz + wjx * ry - wjy * rx
                    wrx = 0.0
                    wry = 0.0
                    wrz = 0.0
                    # carrying velocity of the window at P and its rate (track piece only; docstring "Energy")
                    carx = 0.0
                    cary = 0.0
                    carz = 0.0
                    twx = 0.0
                    twy = 0.0
                    twz = 0.0
                    if it[e, WR_RAIL_BODY] != 0:
                        wrx = kin[bi, K_OMG]
                        wry = kin[bi, K_OMG + 1]
                        wrz = kin[bi, K_OMG + 2]
                        qx = Px - kin[bi, K_POS]
                        qyy = Py - kin[bi, K_POS + 1]
                        qzz = Pz - kin[bi, K_POS + 2]
                        sx -= kin[bi, K_VEL] + wry * qzz - wrz * qyy
                        sy -= kin[bi, K_VEL + 1] + wrz * qx - wrx * qzz
                        sz -= kin[bi, K_VEL + 2] + wrx * qyy - wry * qx
                        # a piece projected on the track is a window moving along rails at rest: its
                        # carrying motion (the track frame at its s, ds/dt c'(s) + w_T x (P - c)) is not
                        # rail material motion. Zero for a body not projected (its K_T* slots stay 0).
                        sdi = kin[bi, K_TSD]
                        twx = kin[bi, K_TW]
                        twy = kin[bi, K_TW + 1]
                        twz = kin[bi, K_TW + 2]
                        qx = Px - kin[bi, K_TC]
                        qyy = Py - kin[bi, K_TC + 1]
                        qzz = Pz - kin[bi, K_TC + 2]
                        carx = sdi * kin[bi, K_TT] + twy * qzz - twz * qyy
                        cary = sdi * kin[bi, K_TT + 1] + twz * qx - twx * qzz
                        carz = sdi * kin[bi, K_TT + 2] + twx * qyy - twy * qx
                        sx += carx
                        sy += cary
                        sz += carz
                        wrx -= twx
                        wry -= twy
                        wrz -= twz
                    # rigid rails: the table's penetration also changes as the frame rolls with the wheelset's
                    # s (docstring "Twisting track"): twist = ds/dt d(delta)/ds = (w_T . ex) n . (ex x (P - c))
                    twist = 0.0
                    if it[e, WR_RAIL_BODY] == 0:
                        wroll = kin[bj, K_TW] * ex + kin[bj, K_TW + 1] * ey + kin[bj, K_TW + 2] * ez
                        qx = Px - cx
                        qyy = Py - cy
                        qzz = Pz - cz
                        twist = wroll * (nx * (ey * qzz - ez * qyy) + ny * (ez * qx - ex * qzz)
                                         + nz * (ex * qyy - ey * qx))
                    ddelta = twist - (sx * nx + sy * ny + sz * nz)
                    A = 0.5 * (cp[w, k, CP_CURV_WHEEL_LONG] + cp[w, k, CP_CURV_RAIL_LONG])
                    B = 0.5 * (cp[w, k, CP_CURV_WHEEL_LAT] + cp[w, k, CP_CURV_RAIL_LAT])
                    if B < ft[e, WR_BMIN]:
                        B = ft[e, WR_BMIN]  # (nearly) conformal point: regularisation of the steady model
                    if not A > 0.0:
                        continue
                    N, a, b, _p0, C_H = hertz_normal_contact(A, B, ft[e, WR_ESTAR], delta, ddelta, ft[e, WR_CN])
                    n_el = C_H * delta * math.sqrt(delta)
                    energy += 0.4 * n_el * delta * keep
                    diss += (N - n_el) * ddelta * keep
                    # the window's carrying motion is in the damping rate but not in the bodies' motion
                    support -= (N - n_el) * keep * (nx * carx + ny * cary + nz * carz)
                    if N <= 0.0:
                        continue
                    xi_x = (sx * ex + sy * ey + sz * ez) / V
                    xi_y = (sx * tx + sy * ty + sz * tz) / V
                    phi = ((wjx - wrx) * nx + (wjy - wry) * ny + (wjz - wrz) * nz) / V
                    C11, C22, C23, C33 = kalker_coefficients(a / b, ft[e, WR_NU])
                    Fx, Fy, Mz = creep_forces_kernel(it[e, WR_MODEL], xi_x, xi_y, phi, N, mu, a, b, ft[e, WR_G],
                                                     C11, C22, C23, C33, ft[e, WR_KA], ft[e, WR_KS],
                                                     it[e, WR_NX], it[e, WR_NY])
                    N *= keep
                    Fx *= keep
                    Fy *= keep
                    Mz *= keep
                    diss -= V * (Fx * xi_x + Fy * xi_y + Mz * phi)
                    support -= (Fx * (ex * carx + ey * cary + ez * carz) + Fy * (tx * carx + ty * cary + tz * carz)
                                + Mz * (nx * twx + ny * twy + nz * twz))
                    fgx = N * nx + Fx * ex + Fy * tx
                    fgy = N * ny + Fx * ey + Fy * ty
                    fgz = N * nz + Fx * ez + Fy * tz
                    add_force(kin, bj, fgx, fgy, fgz, Px, Py, Pz)
                    add_force(kin, bi, -fgx, -fgy, -fgz, Px, Py, Pz)
                    if twist != 0.0:
                        # -N d(delta)/ds grad_C(s), at the CoM: grad_C(s) = (cos psi, sin psi, 0) / (1 - kappa d)
                        # and ds/dt = grad_C(s) . v_C, so the force is -N twist (cos psi, sin psi, 0) / (that . v_C)
                        tcp = kin[bj, K_TT]
                        tsp = kin[bj, K_TT + 1]
                        den = tcp * vcx + tsp * vcy
                        if den != 0.0:
                            ftw = -N * twist / den
                            add_force(kin, bj, ftw * tcp, ftw * tsp, 0.0, kin[bj, K_POS], kin[bj, K_POS + 1],
                                      kin[bj, K_POS + 2])
                            add_force(kin, bi, -ftw * tcp, -ftw * tsp, 0.0, kin[bj, K_POS], kin[bj, K_POS + 1],
                                      kin[bj, K_POS + 2])
                            fx_sum += ftw * (tcp * F[fb, 0, 0] + tsp * F[fb, 1, 0])
                            fy_sum += ftw * (tcp * F[fb, 0, 1] + tsp * F[fb, 1, 1])
                            fz_sum += ftw * (tcp * F[fb, 0, 2] + tsp * F[fb, 1, 2])
                    if Mz != 0.0:
                        add_moment(kin, bj, Mz * nx, Mz * ny, Mz * nz)
                        add_moment(kin, bi, -Mz * nx, -Mz * ny, -Mz * nz)
                    # rail-frame components of the force on the wheel
                    fx_sum += Fx
                    fy_sum += N * nly + Fy * eyy
                    fz_sum += N * nlz + Fy * eyz
                    if N > n_best:
                        n_best = N
                        d_best = d
                        x_best = xi_x
                        yb_best = xi_y
                        sp_best = phi
            eout[ow] = fy_sum
            eout[ow + 1] = fz_sum
            eout[ow + 2] = fx_sum
            eout[ow + 3] = d_best
            eout[ow + 4] = x_best
            eout[ow + 5] = yb_best
            eout[ow + 6] = sp_best
    return energy, diss, support


def add(builder, name, wheelset_body, track_body_or_ground, contact_table, wheel_radius, material, friction_left,
        friction_right, creep_model="polach", *, normal_damping, min_speed, min_relative_curvature=1.0,
        polach_params=None, fastsim_params=None) -> str:
    """Add the wheel-rail contact of one wheelset on its two rails.

    Parameters
    ----------
    name : str
        Unique element name; channels ``<name>_left_Y_N``, ``<name>_lateral_m``, ...
    wheelset_body : str
        The wheelset (its body y axis is the axle).
    track_body_or_ground : str
        ``"ground"``: rigid rails along the alignment (track frame at the
        wheelset's projected s, cant included); a body: a track piece whose
        frame carries the rails (placed at the centreline, track-frame axes).
    contact_table : workbench.contact.geometry.ContactTable2D
        Contact geometry over (shift, roll) for this wheel/rail pair; the
        same table object may serve several wheelsets (all tables of one
        System must share the grid shape).
    wheel_radius : float
        Nominal rolling radius r0 [m] the table was built for (axle centre height at z = 0).
    material : workbench.contact.hertz.ContactMaterial
        E*, G, nu of the contact.
    friction_left, friction_right : float
        Friction coefficients [-], >= 0 (event parameters ``mu_left``, ``mu_right``).
    creep_model : str
        One of ``workbench.contact.creep.MODELS`` (default ``"polach"``).
    normal_damping : float
        Hertz damping c_n [N s/m^1.5], >= 0 (event parameter ``normal_damping``).
    min_speed : float
        Floor of the rolling speed in the creepages [m/s], > 0.
    min_relative_curvature : float
        Lower bound of B [1/m] at (nearly) conformal points, > 0 (as ``contact.steady``).
    polach_params, fastsim_params : PolachParameters, FastsimParameters, optional
        Creep-model parameters (defaults: the creep module's).
    """
    if not isinstance(contact_table, ContactTable2D):
        raise _p.ParameterError(f"{name}.contact_table", type(contact_table).__name__,
                                "a ContactTable2D (workbench.contact.geometry.build_contact_table_2d)")
    if not isinstance(material, ContactMaterial):
        raise _p.ParameterError(f"{name}.material", type(material).__name__, "a ContactMaterial")
    _p.choice(f"{name}.creep_model", creep_model, _creep.MODELS)
    polach_params = _creep.PolachParameters() if polach_params is None else polach_params
    fastsim_params = _creep.FastsimParameters() if fastsim_params is None else fastsim_params
    track = builder.body_ref(f"{name}.track_body_or_ground", track_body_or_ground)
    row = builder.new_row(TYPE, name, track, (0, 0, 0), wheelset_body, (0, 0, 0))
    if row.body_j == checks.GROUND:
        raise _p.ParameterError(f"{name}.wheelset_body", wheelset_body, "a body (not the ground)")
    tables = builder.type_store(TYPE).setdefault("tables", [])   # ContactTable2D objects (identity-shared)
    shape = contact_table.contact.shape
    if tables and tables[0].contact.shape != shape:
        raise _p.ParameterError(f"{name}.contact_table", shape, "the grid shape of the System's first table "
                                f"{tables[0].contact.shape}")
    tab = next((k for k, t in enumerate(tables) if t is contact_table), None)
    if tab is None:
        tables.append(contact_table)
        tab = len(tables) - 1
    row["model"] = _creep.MODEL_CODES[creep_model]
    row["table"] = tab
    row["nx"] = fastsim_params.nx
    row["ny"] = fastsim_params.ny
    row["rail_body"] = 0 if row.body_i == checks.GROUND else 1
    row["r0"] = _p.positive(f"{name}.wheel_radius", wheel_radius, "m")
    row["mu"] = (_p.non_negative(f"{name}.friction_left", friction_left),
                 _p.non_negative(f"{name}.friction_right", friction_right))
    row["E_star"] = material.E_star
    row["G"] = material.G
    row["nu"] = material.nu
    row["c_n"] = _p.non_negative(f"{name}.normal_damping", normal_damping, "N s/m^1.5")
    row["B_min"] = _p.positive(f"{name}.min_relative_curvature", min_relative_curvature, "1/m")
    row["v_min"] = _p.positive(f"{name}.min_speed", min_speed, "m/s")
    row["k_A"] = polach_params.k_A
    row["k_S"] = polach_params.k_S
    sh, rl = contact_table.shift, contact_table.roll
    row["y0"], row["dy"] = float(sh[0]), float(sh[1] - sh[0])
    row["phi0"], row["dphi"] = float(rl[0]), float(rl[1] - rl[0])
    # nominal tread point: the left wheel's smallest-gap point of the centred, unrolled wheelset
    c = contact_table.lookup(0.0, 0.0)["contact"][0]
    valid = [k for k in range(c.shape[0]) if c[k, CP_VALID] > 0.0]
    if not valid:
        raise _p.ParameterError(f"{name}.contact_table", "no contact at shift 0, roll 0",
                                "a table with the centred wheelset on its rails")
    row["b_t"] = abs(float(c[min(valid, key=lambda k: c[k, CP_GAP]), CP_Y]))
    return builder.append_row(row)
