"""Build one freight wagon on two three-piece (K6) bogies on a track as a System.

::

                      carbody (tare + payload)                         x forward, wheelset 1 leads
     ====================================================
      side bearing | centre plate | side bearing                      per bogie: plate + 2 bearings
     [======== bolster k ========]                                     bolster k at x = +-a
      wedge|spring group|wedge   (one side; the other side mirrored)
     [---- side frame k1 ----]  [---- side frame k2 ----]  --X-- cross bracing (2 diagonal rods)
      adapter        adapter                                           primary: one per axle box
     (ws)           (ws)
     ======== rigid rails along the alignment ========

Bodies (11, all 6 DOF): carbody, ``bolster_1/2``, ``side_frame_11/12/21/22``
(bogie k, side 1 left / 2 right, centred at y = +-primary.lateral_semi_spacing),
``wheelset_1..4``, all placed at their static positions at s0 with
:func:`workbench.vehicle.placement.pose_on_track` and lowered by the static Hertz
approach (:func:`workbench.vehicle.placement.static_rolling`), as the
conventional vehicles of :mod:`workbench.vehicle.conventional`.

Elements, per what the template gives them (data/vehicles/README.md):

- ``adapter_<ws><side><o|i>``: side frame - wheelset spring, two halves (half
  of kx, ky, kz, cx, cy, cz of ``[primary]`` each) at +-``primary.adapter_semi_width``
  across the journal, together preloaded with ``static_loads().primary``.
- ``spring_group_<k><side>``: side frame (spring seat) - bolster (underside), vertical force = the
  template's two-stage curve against compression (no tension: the springs
  lift off) plus the shear stiffnesses kx, ky; preloaded at the nest's static
  compression ``static_deflections()["secondary"]``.
- ``wedge_spring_<k><side><f|r>``: the wedge (damping) spring, linear
  ``wedge.spring_stiffness`` in compression, none in extension, at
  x = +-wedge.longitudinal_offset; with the group it carries the nest load.
- ``wedge_<k><side><f|r>``: friction element (freight paper eq. 6,
  :mod:`workbench.solve.elements.friction`) between the side frame's column
  wear plate (plane normal = side-frame x axis) and the bolster, at the column
  face, ``mu = wedge.friction_column``, ``v_f = wedge.regularisation_velocity``.
  It resists vertical and lateral sliding of the bolster on the column.
- ``centre_plate_<k>``: bolster - carbody horizontal pivot (stiffness in x
  and y, free in yaw); ``centre_plate_<k><f|r>``: two one-sided vertical stops
  (contact stiffness/2 each, lift off in tension) at x = +-2R/3 (R the plate
  radius: the mean moment arm of uniform pressure on a flat disc) carrying
  together the carbody load not taken by the side bearings;
  ``centre_plate_friction_<k><f|r>``: friction at those points with the normal
  force of their stop, so that the yaw moment is mu N 2R/3.
- ``side_bearing_<k><side>``: one-sided vertical stop (elastic bearing at
  ``stiffness``, preloaded with ``preload``; after ``clearance`` of further
  compression the rigid stop adds ``stop_stiffness``; lifts off in tension),
  and ``side_bearing_friction_<k><side>`` with its normal force.
- ``cross_bracing_<k><a|b>``: two diagonal axial rods between the side frames
  of bogie k (``axial_stiffness`` each), crossing at the bogie centre.
- ``stop_<name>_<suffix>``: the template's ``[stops.*]``.
- ``wr1..wr4``: wheel-rail contact on one contact table (template wheel
  profile on ``rail``).

Wedge normal force (what is implemented): the wedge is massless and rides
with the bolster; the wedge spring pushes it up with F_s and the bolster slope
(angle theta from the vertical column) wedges it against the column. Balancing
the wedge with the slope and column reactions, slope friction neglected,
gives the column normal force ``N = F_s cot(theta)`` (freight paper Fig. 8;
the usual variable-damping wedge of Chinese three-piece bogies). It is taken
in the run from the wedge spring's own force output (``normal_from``), so it
follows the bolster's bounce: N rises with compression and vanishes if the
spring unloads. ``wedge.friction_slope`` is not used (the loading/unloading
asymmetry it causes needs a wedge body, not here).

Centre plate and side-bearing friction use ``wedge.regularisation_velocity``
as their v_f: the template gives no other, and it is a numerical choice.

Rail: ``RunSetup.rail``, default ``DEFAULT_RAIL`` (CHN60, the freight study's track).
Not here: template dampers (none in the C80 file; ``NotImplementedError``),
the flexible track (``NotImplementedError``), wedge bodies and slope friction, bolster-carbody roll
stops other than the side bearings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import params as _p
from ..contact.hertz import STEEL
from ..solve import SystemBuilder
from ..track.alignment import STANDARD_GRAVITY
from .names import VehicleNames, wheel_rail_channel_map
from .placement import CONTACT_DAMPING, MIN_CREEP_SPEED, InitialPoses, check_run_inputs, pose_on_track, static_rolling
from .setup import RunSetup
from .templates import ThreePieceTemplate, load_vehicle

__all__ = ["DEFAULT_RAIL", "ThreePieceNames", "build_three_piece"]

#: rail profile of a three-piece wagon when the run set-up names none: CHN60 (the freight study's track)
DEFAULT_RAIL = "CHN60"

#: span [m] of the no-tension curves beyond their last node (only sets node positions; linear beyond).
_CURVE_SPAN = 1.0

# element axes for a friction plane whose normal (axis z) is the reference body's x axis: the column
# wear plate; element x = body z (vertical sliding), element y = -body y (lateral sliding)
_COLUMN_AXES = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])


@dataclass(frozen=True)
class ThreePieceNames(VehicleNames):
    """Names of a built three-piece wagon; ``bogies`` are the bolsters (for code written for VehicleNames)."""

    bolsters: tuple = ()
    side_frames: tuple = ()
    adapters: tuple = ()
    spring_groups: tuple = ()
    wedge_springs: tuple = ()
    wedges: tuple = ()
    centre_plates: tuple = ()
    side_bearings: tuple = ()
    frictions: tuple = ()       # every friction element: wedges, centre plates, side bearings
    static_nest_compression_m: float = 0.0


def _no_tension_curve(builder, compression, force):
    """Curve id of a compression-only spring: F(u) with u = -compression < 0, F = 0 for u >= 0."""
    c = np.asarray(compression, dtype=float)
    f = np.asarray(force, dtype=float)
    if c[0] != 0.0 or f[0] != 0.0:
        raise _p.ParameterError("spring curve", (c[0], f[0]), "starting at (0, 0) (compression from free length)")
    x = np.concatenate([-c[:0:-1], [0.0, _CURVE_SPAN]])
    y = np.concatenate([-f[:0:-1], [0.0, 0.0]])
    return builder.add_curve(x, y)


def build_three_piece(template, alignment, setup: RunSetup, *, s0: float, load_case: str | None = None,
                      builder: SystemBuilder | None = None, prefix: str = ""):
    """One wagon on two three-piece bogies at its static position on rigid track, added to a builder.

    Parameters
    ----------
    template : ThreePieceTemplate
        From :func:`workbench.vehicle.load_vehicle` (kind ``three_piece``).
    alignment : Alignment
        The track; its gauge must be the template's.
    setup : RunSetup
        Speed, friction, creep model, rail (default ``DEFAULT_RAIL``: the template names none), table range
        (``"running"``: +-30 mm, or ``"full"``: on to where both wheels have left their rails); the track
        must be ``"rigid"``.
    s0 : float
        Arc length of the vehicle centre [m]; the whole vehicle on s >= 0.
    load_case : str, optional
        A load case of the template (``"tare"``, ``"laden"``); default the template's own.
    builder, prefix :
        As :func:`workbench.vehicle.assemble.build_vehicle`.

    Returns
    -------
    (SystemBuilder, ThreePieceNames)

    References
    ----------
    Freight 3-pack paper ("Investigation on Derailment of Empty Wagons of Long Freight Train during Dynamic
    Braking", Shock and Vibration 2018), sec. 3.2.1, eq. 6, Fig. 8, Table 2.
    """
    if not isinstance(template, ThreePieceTemplate):
        raise _p.ParameterError("template", type(template).__name__, "a ThreePieceTemplate (kind 'three_piece')")
    if not isinstance(setup, RunSetup):
        raise _p.ParameterError("setup", type(setup).__name__, "a RunSetup")
    if setup.track != "rigid":
        raise NotImplementedError(f"vehicle {template.name!r} (three-piece bogies) runs on rigid track only so far; "
                                  f"track = {setup.track!r}")
    if load_case is not None and load_case != template.load_case:
        _p.choice("load_case", load_case, tuple(template.load_cases))
        template = load_vehicle(template.path, load_case)
    if template.dampers:
        raise NotImplementedError(f"vehicle {template.name!r}: [dampers.*] on a three-piece wagon are not built yet")
    rail = setup.rail or DEFAULT_RAIL
    s0, table = check_run_inputs(template, alignment, setup, s0, rail)
    V, mu = setup.speed, setup.friction
    geo = template.geometry
    gauge, inc = alignment.rails.gauge, alignment.rails.inclination_slope
    a, w, r0 = geo.semi_bogie_centre_distance, geo.semi_wheelbase, geo.wheel_radius
    # static loads with standard gravity: the SystemBuilder default (a builder with other gravity: preload off)
    loads = template.static_loads(STANDARD_GRAVITY)
    c_nest = template.static_deflections(STANDARD_GRAVITY)["secondary"]
    dz, r_roll = static_rolling(geo.wheel_profile, rail, gauge, geo.back_to_back, r0, inc, loads.wheel, mu[0])

    b = SystemBuilder(alignment) if builder is None else builder
    n = lambda s: f"{prefix}{s}"  # noqa: E731 - name helper
    place = InitialPoses()
    car, bol, sf, ws = template.carbody, template.bolster, template.side_frame, template.wheelset
    pr, sg, wd = template.primary, template.spring_group, template.wedge
    sb, cp, xb_ = template.side_bearing, template.centre_plate, template.cross_bracing
    y_sf = pr.lateral_semi_spacing          # side frames run over the adapters
    x_bogie = (a, -a)
    x_ws = (a + w, a - w, -a + w, -a - w)
    SIDES = (("1", 1.0), ("2", -1.0))

    def add(name, body, s_lo, s_hi, height, y=0.0, spin=0.0):
        r, q, R, kappa = pose_on_track(alignment, s_lo, s_hi, height + dz)
        r = r + R[:, 1] * y
        omega = R.T @ np.array([0.0, 0.0, V * kappa])
        omega[1] += spin
        b.add_body(name, body.mass, (body.Ixx, body.Iyy, body.Izz), r0=r, q0=q, v0=V * R[:, 0], omega0=omega)
        place.place(name, r, R)

    carbody = n("carbody")
    add(carbody, car, s0 - a, s0 + a, car.cg_height)
    bolsters = tuple(n(f"bolster_{k + 1}") for k in range(2))
    side_frames = {}
    for k, xb in enumerate(x_bogie):
        add(bolsters[k], bol, s0 + xb - w, s0 + xb + w, bol.cg_height)
        for sl, sy in SIDES:
            side_frames[k, sl] = n(f"side_frame_{k + 1}{sl}")
            add(side_frames[k, sl], sf, s0 + xb - w, s0 + xb + w, sf.cg_height, y=sy * y_sf)
    wheelsets = tuple(n(f"wheelset_{k + 1}") for k in range(4))
    for k, xw in enumerate(x_ws):
        add(wheelsets[k], ws, s0 + xw, s0 + xw, r0, spin=V / r_roll)
    hc, hb, hs = car.cg_height, bol.cg_height, sf.cg_height

    # adapters: side frame (i) above wheelset (j), points on the axle; preload pushes the wheelset down
    adapters = []
    for k in range(4):
        kb = 0 if k < 2 else 1
        for sl, sy in SIDES:
            frame = side_frames[kb, sl]
            # two halves across the pad width: the adapter holds the side frame in roll to the wheelset
            for hl, hy in (("o", 1.0), ("i", -1.0)):
                y = sy * (pr.lateral_semi_spacing + hy * pr.adapter_semi_width)
                pi = (x_ws[k] - x_bogie[kb], y - sy * y_sf, pr.height - hs)
                pj = (0.0, y, 0.0)
                rel = place.rel(frame, pi, wheelsets[k], pj)
                adapters.append(b.add_spring_damper(
                    n(f"adapter_{k + 1}{sl}{hl}"), frame, pi, wheelsets[k], pj,
                    stiffness=tuple(0.5 * np.array((pr.kx, pr.ky, pr.kz))),
                    damping=tuple(0.5 * np.array((pr.cx, pr.cy, pr.cz))),
                    free_offset=rel - np.array([0.0, 0.0, loads.primary / pr.kz])))

    # spring nests and wedges: side frame (i) below bolster (j); L0 = rel + c so that d_z = -c (compressed)
    group_curve = _no_tension_curve(b, sg.force_deflection.x, sg.force_deflection.y)
    wedge_curve = _no_tension_curve(b, (0.0, _CURVE_SPAN), (0.0, wd.spring_stiffness * _CURVE_SPAN))
    groups, wedge_springs, wedges, frictions = [], [], [], []
    cot = 1.0 / math.tan(wd.angle)
    for k in range(2):
        for sl, sy in SIDES:
            frame = side_frames[k, sl]
            ys = sy * sg.lateral_semi_spacing
            z_seat, z_top = sg.height - sg.semi_height - hs, sg.height + sg.semi_height - hb
            pi = (0.0, ys - sy * y_sf, z_seat)
            pj = (0.0, ys, z_top)
            rel = place.rel(frame, pi, bolsters[k], pj)
            groups.append(b.add_spring_damper(n(f"spring_group_{k + 1}{sl}"), frame, pi, bolsters[k], pj,
                                              stiffness=(sg.kx, sg.ky, 0.0), stiffness_curves=(None, None, group_curve),
                                              free_offset=rel + np.array([0.0, 0.0, c_nest])))
            for fl, sx in (("f", 1.0), ("r", -1.0)):
                xw = sx * wd.longitudinal_offset
                pi = (xw, ys - sy * y_sf, z_seat)
                pj = (xw, ys, z_top)
                rel = place.rel(frame, pi, bolsters[k], pj)
                spring = b.add_spring_damper(n(f"wedge_spring_{k + 1}{sl}{fl}"), frame, pi, bolsters[k], pj,
                                             stiffness_curves=(None, None, wedge_curve),
                                             free_offset=rel + np.array([0.0, 0.0, c_nest]))
                wedge_springs.append(spring)
                # column normal force N = F_s cot(theta); force_z_N < 0 in compression (module docstring)
                wedges.append(b.add_friction(n(f"wedge_{k + 1}{sl}{fl}"), frame, bolsters[k], pj, mu=wd.friction_column,
                                             slip_velocity=wd.regularisation_velocity,
                                             normal_from=(spring, "force_z_N"), normal_gain=-cot, axes=_COLUMN_AXES))
    frictions += wedges

    # centre plates and side bearings: bolster (i) below carbody (j)
    # per bogie: half the (loaded) carbody weight, less what the two preloaded side bearings carry
    plate_load = 0.5 * car.mass * STANDARD_GRAVITY - 2 * sb.preload
    if plate_load <= 0.0:
        raise _p.ParameterError("side_bearing.preload", sb.preload,
                                f"< half the carbody weight per bogie side ({plate_load + 2 * sb.preload:.0f} N)", "N")
    r_eff = 2.0 * cp.radius / 3.0
    plates, bearings = [], []
    pre = sb.preload / sb.stiffness
    sb_curve = b.add_curve([0.0, pre + sb.clearance, pre + sb.clearance + _CURVE_SPAN],
                           [0.0, sb.stiffness * (pre + sb.clearance),
                            sb.stiffness * (pre + sb.clearance) + (sb.stiffness + sb.stop_stiffness) * _CURVE_SPAN])
    for k, xb in enumerate(x_bogie):
        pi, pj = (0.0, 0.0, cp.height - hb), (xb, 0.0, cp.height - hc)
        plates.append(b.add_spring_damper(n(f"centre_plate_{k + 1}"), bolsters[k], pi, carbody, pj,
                                          stiffness=(cp.stiffness, cp.stiffness, 0.0)))
        for fl, sx in (("f", 1.0), ("r", -1.0)):
            pi, pj = (sx * r_eff, 0.0, cp.height - hb), (xb + sx * r_eff, 0.0, cp.height - hc)
            rel = place.rel(bolsters[k], pi, carbody, pj)
            k_half = 0.5 * cp.stiffness
            stop = b.add_bumpstop(n(f"centre_plate_{k + 1}{fl}"), bolsters[k], pi, carbody, pj,
                                  clearance=(0.0, math.inf), stiffness=k_half, axis="z",
                                  free_offset=rel + np.array([0.0, 0.0, 0.5 * plate_load / k_half]))
            plates.append(stop)
            frictions.append(b.add_friction(n(f"centre_plate_friction_{k + 1}{fl}"), bolsters[k], carbody, pj,
                                            mu=cp.friction, slip_velocity=wd.regularisation_velocity,
                                            normal_from=(stop, "force_N"), normal_gain=-1.0))
        for sl, sy in SIDES:
            pi, pj = (0.0, sy * sb.lateral_semi_spacing, sb.height - hb), (xb, sy * sb.lateral_semi_spacing,
                                                                          sb.height - hc)
            rel = place.rel(bolsters[k], pi, carbody, pj)
            stop = b.add_bumpstop(n(f"side_bearing_{k + 1}{sl}"), bolsters[k], pi, carbody, pj,
                                  clearance=(0.0, math.inf), curve=sb_curve, axis="z",
                                  free_offset=rel + np.array([0.0, 0.0, pre]))
            bearings.append(stop)
            frictions.append(b.add_friction(n(f"side_bearing_friction_{k + 1}{sl}"), bolsters[k], carbody, pj,
                                            mu=sb.friction, slip_velocity=wd.regularisation_velocity,
                                            normal_from=(stop, "force_N"), normal_gain=-1.0))
        # cross bracing: two diagonal rods between the side frames, relaxed at the static position
        if xb_ is not None:
            z = xb_.height - hs
            for rl, sx in (("a", 1.0), ("b", -1.0)):
                b.add_traction_rod(n(f"cross_bracing_{k + 1}{rl}"), side_frames[k, "1"],
                                   (sx * xb_.semi_x, 0.0, z), side_frames[k, "2"],
                                   (-sx * xb_.semi_x, 0.0, z), stiffness=xb_.axial_stiffness)

    # the template's stops
    def body_point(body, k, x, y, h, per):
        """(body name, point) of a stop end; k is the wheelset (per axle box) or bogie index."""
        kb = (0 if k < 2 else 1) if per in ("axle_box", "wheelset") else k
        side = "1" if y >= 0.0 else "2"
        if body == "wheelset":
            if per not in ("axle_box", "wheelset"):
                raise NotImplementedError(f"a wheelset stop per {per}")
            return wheelsets[k], (0.0, y, 0.0)
        if body == "side_frame":
            if y == 0.0:
                raise NotImplementedError("a side-frame stop on the centre line")
            xk = x_ws[k] if per in ("axle_box", "wheelset") else x_bogie[kb]
            return side_frames[kb, side], (xk + x - x_bogie[kb], y - math.copysign(y_sf, y), h - hs)
        xk = x_ws[k] if per in ("axle_box", "wheelset") else x_bogie[kb]
        if body == "bolster":
            return bolsters[kb], (xk + x - x_bogie[kb], y, h - hb)
        if body == "carbody":
            return carbody, (xk + x, y, h - hc)
        raise _p.ParameterError("stop bodies", body, "wheelset, side_frame, bolster or carbody (three-piece)")

    for st in template.stops:
        if st.force_deflection is not None:
            raise NotImplementedError(f"stop {st.name!r}: curve stops on a three-piece wagon")
        units = range(4) if st.per in ("axle_box", "wheelset") else range(2)
        sides = SIDES if st.per in ("axle_box", "bogie_side") else (("", 0.0),)
        offs = (("f", 1.0), ("r", -1.0)) if st.longitudinal_offset > 0.0 else (("", 0.0),)
        gaps = {"both": (st.clearance, st.clearance), "positive": (math.inf, st.clearance),
                "negative": (st.clearance, math.inf)}[st.sides]
        for k in units:
            for sl, sy in sides:
                for ol, sx in offs:
                    x, y = sx * st.longitudinal_offset, sy * st.lateral_semi_spacing
                    (bi, pi), (bj, pj) = (body_point(body, k, x, y, st.height, st.per) for body in st.bodies)
                    # a wheelset spins about its y axis: refer the stop axis to the other body
                    frame = "j" if st.bodies[0] == "wheelset" else "i"
                    b.add_bumpstop(n(f"stop_{st.name}_{k + 1}{sl}{ol}"), bi, pi, bj, pj, clearance=gaps,
                                   stiffness=st.stiffness, axis=st.direction, frame=frame)

    wr = tuple(n(f"wr{k + 1}") for k in range(4))
    cmap = {}
    for k in range(4):
        b.add_wheel_rail(wr[k], wheelsets[k], "ground", table, r0, STEEL, mu[0], mu[1],
                         creep_model=setup.creep_model, normal_damping=CONTACT_DAMPING, min_speed=MIN_CREEP_SPEED)
        cmap.update(wheel_rail_channel_map(wr[k], k + 1, prefix))
    names = ThreePieceNames(
        carbody=carbody, bogies=bolsters, wheelsets=wheelsets, wheel_rail=wr, channel_map=cmap,
        static_wheel_load_N=loads.wheel, wheel_radius_m=r0, reference_offset_m=-(a + w), contact_table=table,
        bolsters=bolsters, side_frames=tuple(side_frames[k, s] for k in range(2) for s in ("1", "2")),
        adapters=tuple(adapters), spring_groups=tuple(groups), wedge_springs=tuple(wedge_springs),
        wedges=tuple(wedges), centre_plates=tuple(plates), side_bearings=tuple(bearings), frictions=tuple(frictions),
        static_nest_compression_m=c_nest)
    return b, names
