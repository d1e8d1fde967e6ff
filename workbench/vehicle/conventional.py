"""One conventional vehicle (two bogies, four wheelsets) on a track: bodies, suspension, wheel-rail contact.

::

        carbody (+ bolsters lumped)                      x forward, wheelset 1 leads
     ===========================================
        | secondary (2 per bogie)  | secondary           bogie 1 at +a, bogie 2 at -a
     [bogie 1]                  [bogie 2]                wheelsets at +-a +-w
      | primary |  (per box)      |       |
     (ws 1)    (ws 2)           (ws 3)  (ws 4)
     ======== rails (rigid: the alignment; flexible: a track piece per wheelset) ========

Placement (:mod:`workbench.vehicle.placement`)
    Every body sits at its static position at arc length s0 (vehicle centre)
    of the alignment: a wheelset on the centreline at its own s, a bogie and
    the carbody at the chord midpoint of what carries them (inside the curve
    by the versine), all with the heading of their chord, the cant angle and
    grade at their centre, and their template height above the track plane
    (heights are above ToR, measured along the track normal). Bodies move at
    the speed V along their x axes, turn at V kappa about the vertical, and
    the wheelsets spin at V / r_c, r_c the free-rolling radius of the centred
    wheelset (the contact point is not exactly on the tape circle). Every body is lowered by the static Hertz
    approach of the wheels (from :func:`workbench.contact.steady.evaluate_wheelset`
    at the static wheel load), so the contact starts loaded.
Preload
    The primary and secondary springs carry ``template.static_loads()`` at
    that position (free offsets given explicitly); every other element
    (dampers, stops, anti-roll bar, traction rod) is relaxed there: stop and
    damper deflections are measured from the static position, as the
    template files say. On a canted or curved track the static loads are
    those of level tangent track; the run settles to the actual equilibrium.
Elements
    Wheelset points lie on the axle (the wheelset spins about its y axis, so
    only points on it stay put): a primary element acts between the bogie
    point at the axle box (x of the wheelset, y = +-b_p, axle height) and
    the axle point (0, +-b_p, 0). All suspension axes are those of the first
    body of the pair (bogie for primary and secondary), except when that body
    is a wheelset: it spins about its y axis, so a damper or stop from a
    wheelset measures along the axes of the second body (frame ``"j"``). Dampers and stops
    follow the template's ``bodies``, ``direction``, ``per``,
    ``lateral_semi_spacing``, ``height``, ``longitudinal_offset``; an element
    ``per = wheelset`` or ``per = bogie`` is one, on the centre line. A damper
    with ``series_stiffness`` is a series spring-damper (one internal state);
    a ``force_limit`` becomes a blow-off curve whose slope beyond the limit is
    ``BLOW_OFF_SLOPE`` of the damping (the series element needs a strictly
    increasing law).
Wheel-rail contact
    One :mod:`workbench.solve.elements.wheel_rail` element per wheelset, all
    on one 2-D contact table (shift, roll) of the template's wheel profile on
    the chosen rail and the alignment's gauge and rail inclination.
Flexible track (``RunSetup.track = "flexible"``, GENSYS-like, as the overturning and KTH papers)
    One moving track piece per wheelset from
    :class:`workbench.track.flexible.MovingTrackPiece` (``RunSetup.track_parameters``,
    a ``data/track`` set): a block body ``track_piece_<k>`` (mass m_t, roll
    inertia J_t; yaw and pitch inertia assumed J_t too, they only set the
    holders' frequency) whose frame carries both rails; the wheel-rail
    element reacts on it. Its origin is the centreline point at top-of-rail
    level, so the rail frame is the block frame. Springs and dampers go to
    ground points that follow the track at the block's own projected s
    (track-frame axes)::

              wheelset (rails in the block frame, contact reacts here)
        ======[ block m_t, J_t ]======  --tie (x)-- wheelset centre
          |k_z,c_z   |k_y,c_y    |k_z,c_z          +-d: vertical (and yaw holder x)
        ground(s)  ground(s)   ground(s)           0: lateral; (0, 0, +-d): pitch holder x

    The rails are massless (rail_mass 0), so each rail's spring is folded
    in series with the block-to-ground spring under it:
    vertical, per side at +-d, ``k_zrt`` in series with ``k_ztt``; lateral,
    one spring at the origin, ``k_yrt`` of ONE rail in series with
    ``k_ytt`` (the flange force is carried by one rail; this is
    :meth:`MovingTrackPiece.static_rail_stiffness`, K_h of the data). A
    damper folded with its spring keeps the low-frequency loss of two
    Kelvin elements in series, ``c = (c1 k2^2 + c2 k1^2) / (k1 + k2)^2``.
    Roll comes from the two vertical springs (``2 k_z d^2``). Yaw and pitch
    of the block are held by stiff x-springs at (0, +-d, 0) and (0, 0, +-d)
    (``TRACK_HOLD_FREQUENCY``, critically damped); the block's position
    along s follows its wheelset through a stiff longitudinal tie to the
    wheelset centre (block x axis), because a ground point following the
    block's own s cannot hold it. The tie also returns the longitudinal
    creep reaction to the wheelset: on flexible track the vehicle gets no
    net longitudinal force from the rails (coasting only; no braking or
    traction through the track). Placement: the block sits at its static
    deflection ``(2 Q0 + m_t g) / (2 k_z)`` below the unloaded rail level
    and every vehicle body is lowered by the same amount; the ground
    springs are relaxed at the unloaded level, so their deflection outputs
    are the track deflections.
Channels
    :func:`workbench.vehicle.names.vehicle_channels` renames the wheel-rail outputs to the criteria
    layer's names (``wheel_11_Y_N``: wheel of axle 1, left; see
    :mod:`workbench.criteria.channels`) and adds ``position_m`` (vehicle
    centre arc length).

Articulated ends (``ends``, ``end_loads``; used by :mod:`.articulated`)
    A ``"supported"`` end has no bogie: its bogie, wheelsets (and track
    pieces), primary and secondary suspension and every element of that
    bogie are left out (the names keep the numbering: a car supported at
    the front has ``bogie_2``, ``wheelset_3``, ``wheelset_4``). A carrying
    end's ``end_load`` [N] (the neighbour's share through the joint) is added
    to that bogie's static loads, and its wheelsets, bogie and track pieces
    sit at that bogie's own static Hertz approach and track sink (the carbody
    at the mean of its bogies'), so the preloads still balance exactly.

Not here yet: rail bodies with mass and failed fasteners on the flexible track, irregularities, couplers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import params as _p
from ..contact.hertz import STEEL
from ..solve import SystemBuilder
from ..track.flexible import load_track_parameters
from .names import VehicleNames, wheel_rail_channel_map
from .placement import (CONTACT_DAMPING, MIN_CREEP_SPEED, InitialPoses, check_run_inputs, kelvin_in_series,
                        pose_on_track, static_rolling)
from .setup import RunSetup
from .templates import VehicleTemplate

__all__ = ["DEFAULT_RAIL", "ENDS", "build_conventional", "place_bodies", "add_track_pieces", "add_suspension",
           "add_dampers_and_stops", "add_wheel_rail", "check_ends"]

#: rail profile of a conventional vehicle when the run set-up names none
DEFAULT_RAIL = "60E1"
#: what an end of a carbody stands on: its own bogie, or (articulated) the neighbour's joint
ENDS = ("bogie", "supported")
#: slope of a damper law beyond its force limit, as a fraction of its damping [-]. assumed: a blow-off
#: valve that keeps a small rate (the series damper law must be strictly increasing to be inverted).
BLOW_OFF_SLOPE = 0.01
#: length of the traction rod between bogie and carbody [m]. assumed: typical 0.5 m rod; only its
#: direction (longitudinal) matters for a linear rod.
TRACTION_ROD_LENGTH = 0.5
#: natural frequency of the stiff holders of the track pieces (yaw, pitch, longitudinal tie) [Hz]. assumed:
#: well above the vehicle modes (< 20 Hz) and below the block's bounce on the contact (~ 280 Hz), so the
#: holders neither move the block nor set the step size.
TRACK_HOLD_FREQUENCY = 50.0
#: damping ratio of those holders [-]. assumed: critical, so they do not ring.
TRACK_HOLD_DAMPING_RATIO = 1.0


@dataclass(frozen=True)
class ConventionalLayout:
    """Where the parts of one conventional vehicle go, and its static state (what the steps share).

    Names carry the vehicle's prefix; indices: bogie 0 front, 1 rear; wheelset 0..3 from the front.
    ``built`` / ``built_ws``: the bogies and wheelsets that exist (an articulated ``"supported"`` end has
    none). Per bogie: ``wheel_load`` [N], ``rolling`` (static Hertz approach [m], free-rolling radius [m])
    and ``sink`` (static track deflection [m], 0 on rigid track).
    """

    template: VehicleTemplate
    car: object                    # the carbody body with the bolsters lumped (BodyData)
    setup: RunSetup
    prefix: str
    s0: float
    table: object
    end_loads: tuple
    built: tuple
    built_ws: tuple
    x_bogie: tuple
    x_ws: tuple
    carbody: str
    bogies: tuple
    wheelsets: tuple
    pieces: tuple
    wheel_load: tuple
    rolling: tuple
    sink: tuple
    piece: object = None           # MovingTrackPiece of the flexible track, None on rigid track
    track_springs: tuple = ()      # (k_y, c_y, k_z, c_z) of a track piece to ground, rail folded in

    def name(self, s: str) -> str:
        """``s`` with the vehicle's prefix."""
        return f"{self.prefix}{s}"

    def bogie_of(self, k: int) -> str:
        """The bogie above wheelset k."""
        return self.bogies[0 if k < 2 else 1]


def check_ends(ends, end_loads):
    """``ends`` (two of ENDS, not both supported) and ``end_loads`` (two forces >= 0 [N], 0 at a supported end)."""
    ends = tuple(ends)
    if len(ends) != 2 or any(e not in ENDS for e in ends) or ends == ("supported", "supported"):
        raise _p.ParameterError("ends", ends, "(front, rear), each 'bogie' or 'supported', at least one 'bogie'")
    end_loads = tuple(end_loads)
    if len(end_loads) != 2:
        raise _p.ParameterError("end_loads", end_loads, "(front, rear) vertical loads [N]")
    end_loads = tuple(_p.non_negative(f"end_loads[{e}]", float(f), "N") for e, f in enumerate(end_loads))
    for e in range(2):
        if ends[e] == "supported" and end_loads[e] != 0.0:
            raise _p.ParameterError(f"end_loads[{e}]", end_loads[e], "0 at a supported end (it has no bogie)", "N")
    return ends, end_loads


def _layout(template, alignment, setup: RunSetup, gravity, s0, table, rail, prefix, ends, end_loads):
    """The vehicle's ConventionalLayout: names, positions, static wheel loads, Hertz approach, track sink."""
    geo = template.geometry
    gauge, inc = alignment.rails.gauge, alignment.rails.inclination_slope
    a, w, r0 = geo.semi_bogie_centre_distance, geo.semi_wheelbase, geo.wheel_radius
    loads = template.static_loads()
    built = tuple(e for e in range(2) if ends[e] == "bogie")        # bogies built (0 front, 1 rear)
    wheel_load = tuple(loads.wheel + 0.25 * end_loads[e] for e in range(2))
    rolling = tuple(static_rolling(geo.wheel_profile, rail, gauge, geo.back_to_back, r0, inc, wheel_load[e],
                                   setup.friction[0]) for e in range(2))
    piece, springs, sink = None, (), (0.0, 0.0)
    if setup.track == "flexible":
        tp = load_track_parameters(setup.track_parameters)
        if abs(tp.rails.gauge - gauge) > 1e-9:
            raise _p.ParameterError("track_parameters", setup.track_parameters,
                                    f"a set with the alignment's gauge {gauge} m (it has {tp.rails.gauge} m)")
        piece = tp.track_piece
        k_z, c_z = kelvin_in_series(piece.rail_vertical_stiffness, piece.rail_vertical_damping,
                                    piece.ground_vertical_stiffness, piece.ground_vertical_damping)
        k_y, c_y = kelvin_in_series(piece.rail_lateral_stiffness, piece.rail_lateral_damping,
                                    piece.ground_lateral_stiffness, piece.ground_lateral_damping)
        springs = (k_y, c_y, k_z, c_z)
        # static deflection under the two wheel loads and the block's weight, shared by the two side springs
        sink = tuple((2.0 * wheel_load[e] + piece.block_mass * float(np.linalg.norm(gravity))) / (2.0 * k_z)
                     for e in range(2))
    n = lambda s: f"{prefix}{s}"  # noqa: E731 - name helper
    return ConventionalLayout(
        template=template, car=template.carbody_with_bolsters(), setup=setup, prefix=prefix, s0=s0, table=table,
        end_loads=end_loads, built=built, built_ws=tuple(k for k in range(4) if k // 2 in built), x_bogie=(a, -a),
        x_ws=(a + w, a - w, -a + w, -a - w),
        carbody=n("carbody"), bogies=tuple(n(f"bogie_{k + 1}") for k in range(2)),
        wheelsets=tuple(n(f"wheelset_{k + 1}") for k in range(4)),
        pieces=tuple(n(f"track_piece_{k + 1}") for k in range(4)) if piece is not None else (),
        wheel_load=wheel_load, rolling=rolling, sink=sink, piece=piece, track_springs=springs)


def place_bodies(b: SystemBuilder, alignment, lay: ConventionalLayout) -> InitialPoses:
    """Carbody (bolsters lumped), bogies and wheelsets at their static poses, moving at the set-up's speed."""
    V = lay.setup.speed
    tpl, s0 = lay.template, lay.s0
    a, w, r0 = tpl.geometry.semi_bogie_centre_distance, tpl.geometry.semi_wheelbase, tpl.geometry.wheel_radius
    dz, sink = tuple(r[0] for r in lay.rolling), lay.sink
    place = InitialPoses()

    def add(name, body, s_lo, s_hi, height, e, spin=0.0):
        # e: the bogie whose static wheel approach and track sink lower this body (the carbody: their mean)
        drop = float(np.mean([dz[i] - sink[i] for i in lay.built])) if e is None else dz[e] - sink[e]
        r, q, R, kappa = pose_on_track(alignment, s_lo, s_hi, height + drop)
        omega = R.T @ np.array([0.0, 0.0, V * kappa])
        omega[1] += spin
        b.add_body(name, body.mass, (body.Ixx, body.Iyy, body.Izz), r0=r, q0=q, v0=V * R[:, 0], omega0=omega)
        place.place(name, r, R)

    add(lay.carbody, lay.car, s0 - a, s0 + a, lay.car.cg_height, None)
    for k in lay.built:
        xb = lay.x_bogie[k]
        add(lay.bogies[k], tpl.bogie_frame, s0 + xb - w, s0 + xb + w, tpl.bogie_frame.cg_height, k)
    for k in lay.built_ws:
        add(lay.wheelsets[k], tpl.wheelset, s0 + lay.x_ws[k], s0 + lay.x_ws[k], r0, k // 2,
            spin=V / lay.rolling[k // 2][1])
    return place


def add_track_pieces(b: SystemBuilder, alignment, lay: ConventionalLayout) -> None:
    """One block per wheelset at its static deflection, its ground springs, holders and tie (module docstring)."""
    if lay.piece is None:
        return
    k_y, c_y, k_z, c_z = lay.track_springs
    piece, V = lay.piece, lay.setup.speed
    J, m, d = piece.block_roll_inertia, piece.block_mass, piece.ground_spring_half_distance
    om = 2.0 * math.pi * TRACK_HOLD_FREQUENCY
    zeta = TRACK_HOLD_DAMPING_RATIO
    # rotational holder k_rot = J om^2 by two x-springs at lever d: 2 k d^2 = k_rot
    k_rot = J * om * om
    k_hold = k_rot / (2.0 * d * d)
    c_hold = 2.0 * zeta * math.sqrt(k_rot * J) / (2.0 * d * d)
    k_tie = m * om * om
    c_tie = 2.0 * zeta * math.sqrt(k_tie * m)
    zero = np.zeros(3)
    for e in lay.built:
        for k in (2 * e, 2 * e + 1):
            name = lay.pieces[k]
            s_ws = lay.s0 + lay.x_ws[k]
            r, q, R, kappa = pose_on_track(alignment, s_ws, s_ws, -lay.sink[e])
            b.add_body(name, m, (J, J, J), r0=r, q0=q, v0=V * R[:, 0], omega0=R.T @ np.array([0.0, 0.0, V * kappa]))
            # ground springs relaxed at the unloaded rail level: deflection outputs are track deflections
            b.add_spring_damper(f"{name}_lateral", "ground", zero, name, zero, stiffness=(0.0, k_y, 0.0),
                                damping=(0.0, c_y, 0.0), free_offset=zero, ground="track")
            for side, sy in (("1", 1.0), ("2", -1.0)):
                p = (0.0, sy * d, 0.0)
                b.add_spring_damper(f"{name}_vertical_{side}", "ground", p, name, p, stiffness=(k_hold, 0.0, k_z),
                                    damping=(c_hold, 0.0, c_z), free_offset=zero, ground="track")
            for side, sz in (("1", 1.0), ("2", -1.0)):
                p = (0.0, 0.0, sz * d)
                b.add_spring_damper(f"{name}_pitch_{side}", "ground", p, name, p, stiffness=(k_hold, 0.0, 0.0),
                                    damping=(c_hold, 0.0, 0.0), free_offset=zero, ground="track")
            b.add_spring_damper(f"{name}_tie", name, zero, lay.wheelsets[k], zero, stiffness=(k_tie, 0.0, 0.0),
                                damping=(c_tie, 0.0, 0.0))


def add_suspension(b: SystemBuilder, lay: ConventionalLayout, place: InitialPoses) -> None:
    """Primary and secondary springs preloaded with the static loads; anti-roll bars and traction rods."""
    tpl, n = lay.template, lay.name
    loads = tpl.static_loads()
    r0 = tpl.geometry.wheel_radius
    hb, hc = tpl.bogie_frame.cg_height, lay.car.cg_height
    # primary springs: bogie (i) above wheelset (j); preload pushes the wheelset down: L0 = rel - F/k
    pr = tpl.primary
    for k in lay.built_ws:
        xb = lay.x_bogie[0 if k < 2 else 1]
        f_primary = loads.primary + 0.25 * lay.end_loads[k // 2]
        for side, sy in (("1", 1.0), ("2", -1.0)):
            pi = (lay.x_ws[k] - xb, sy * pr.lateral_semi_spacing, r0 - hb)
            pj = (0.0, sy * pr.lateral_semi_spacing, 0.0)
            rel = place.rel(lay.bogie_of(k), pi, lay.wheelsets[k], pj)
            b.add_spring_damper(n(f"primary_{k + 1}{side}"), lay.bogie_of(k), pi, lay.wheelsets[k], pj,
                                stiffness=(pr.kx, pr.ky, pr.kz), damping=(pr.cx, pr.cy, pr.cz),
                                free_offset=rel - np.array([0.0, 0.0, f_primary / pr.kz]))
    # secondary springs: carbody (j) above bogie (i); preload pushes the carbody up: L0 = rel + F/k
    sec = tpl.secondary
    for k in lay.built:
        xb = lay.x_bogie[k]
        f_secondary = loads.secondary + 0.5 * lay.end_loads[k]
        for side, sy in (("1", 1.0), ("2", -1.0)):
            pi = (0.0, sy * sec.lateral_semi_spacing, sec.height - hb)
            pj = (xb, sy * sec.lateral_semi_spacing, sec.height - hc)
            rel = place.rel(lay.bogies[k], pi, lay.carbody, pj)
            b.add_spring_damper(n(f"secondary_{k + 1}{side}"), lay.bogies[k], pi, lay.carbody, pj,
                                stiffness=(sec.kx, sec.ky, sec.kz), damping=(sec.cx, sec.cy, sec.cz),
                                free_offset=rel + np.array([0.0, 0.0, f_secondary / sec.kz]))
        if sec.anti_roll_stiffness > 0.0:
            b.add_anti_roll_bar(n(f"anti_roll_bar_{k + 1}"), lay.bogies[k], lay.carbody,
                                stiffness=sec.anti_roll_stiffness)
        if sec.traction_rod_stiffness > 0.0:
            b.add_traction_rod(n(f"traction_rod_{k + 1}"), lay.bogies[k], (0.0, 0.0, sec.traction_rod_height - hb),
                               lay.carbody, (xb - TRACTION_ROD_LENGTH, 0.0, sec.traction_rod_height - hc),
                               stiffness=sec.traction_rod_stiffness, damping=sec.traction_rod_damping)


def _positions(lay: ConventionalLayout, el):
    """(suffix, first body, point, second body, point) of every copy of a damper or stop."""
    hb, hc = lay.template.bogie_frame.cg_height, lay.car.cg_height
    out = []
    if el.per in ("axle_box", "wheelset"):
        units = [(f"{k + 1}", lay.x_ws[k], k) for k in lay.built_ws]
    else:
        units = [(f"{k + 1}", lay.x_bogie[k], k) for k in lay.built]
    sides = [("1", 1.0), ("2", -1.0)] if el.per in ("axle_box", "bogie_side") else [("", 0.0)]
    offsets = [("f", 1.0), ("r", -1.0)] if el.longitudinal_offset > 0.0 else [("", 0.0)]
    for label, x0, k in units:
        for sl, sy in sides:
            for ol, sx in offsets:
                x = x0 + sx * el.longitudinal_offset
                y = sy * el.lateral_semi_spacing
                pts = []
                for body in el.bodies:
                    if body == "wheelset":
                        if el.per not in ("axle_box", "wheelset"):
                            raise NotImplementedError(f"element {el.name!r}: a wheelset element per {el.per}")
                        pts.append((lay.wheelsets[k], (0.0, y, 0.0)))   # on the axle (see the docstring)
                    elif body == "bogie_frame":
                        kb = (0 if k < 2 else 1) if el.per in ("axle_box", "wheelset") else k
                        pts.append((lay.bogies[kb], (x - lay.x_bogie[kb], y, el.height - hb)))
                    elif body == "carbody":
                        pts.append((lay.carbody, (x, y, el.height - hc)))
                    else:
                        raise _p.ParameterError(f"{el.name}.bodies", el.bodies,
                                                "wheelset, bogie_frame or carbody (conventional vehicle)")
                out.append((f"{label}{sl}{ol}", pts[0][0], pts[0][1], pts[1][0], pts[1][1]))
    return out


def _blow_off_curve(builder, damping, limit):
    v = limit / damping
    slope = BLOW_OFF_SLOPE * damping
    x = [-2.0 * v, -v, 0.0, v, 2.0 * v]
    y = [-limit - slope * v, -limit, 0.0, limit, limit + slope * v]
    return builder.add_curve(x, y)


def add_dampers_and_stops(b: SystemBuilder, lay: ConventionalLayout) -> None:
    """The template's dampers and stops at their positions (relaxed at the static position)."""
    n, wheelsets = lay.name, lay.wheelsets
    for d in lay.template.dampers:
        for suffix, bi, pi, bj, pj in _positions(lay, d):
            name = n(f"damper_{d.name}_{suffix}")
            curve = None
            if d.force_velocity is not None:
                x, y = d.force_velocity.full()
                if d.force_limit is not None:
                    y = np.clip(y, -d.force_limit, d.force_limit) + BLOW_OFF_SLOPE * (
                        y - np.clip(y, -d.force_limit, d.force_limit))
                curve = b.add_curve(x, y)
            elif d.force_limit is not None:
                curve = _blow_off_curve(b, d.damping, d.force_limit)
            if d.series_stiffness is not None:
                lin = d.damping if curve is None else None
                b.add_series_spring_damper(name, bi, pi, bj, pj, stiffness=d.series_stiffness, damping=lin,
                                           damping_curve=curve, along=d.direction,
                                           frame="j" if bi in wheelsets else "i")
            else:
                damp = [0.0, 0.0, 0.0]
                curves = [None, None, None]
                ax = "xyz".index(d.direction)
                if curve is None:
                    damp[ax] = d.damping
                else:
                    curves[ax] = curve
                b.add_spring_damper(name, bi, pi, bj, pj, damping=damp, damping_curves=tuple(curves),
                                    frame="j" if bi in wheelsets else "i")  # not the spinning wheelset's axes
    for st in lay.template.stops:
        for suffix, bi, pi, bj, pj in _positions(lay, st):
            name = n(f"stop_{st.name}_{suffix}")
            if st.force_deflection is not None:
                x, y = (np.asarray(v, dtype=float) for v in (st.force_deflection.x, st.force_deflection.y))
                free = x[y == 0.0]
                gap = float(free.max()) if free.size else 0.0
                keep = x >= gap
                curve = b.add_curve(x[keep] - gap, y[keep])
                k_lin = 0.0
            else:
                gap, curve, k_lin = st.clearance, None, st.stiffness
            gaps = {"both": (gap, gap), "positive": (math.inf, gap), "negative": (gap, math.inf)}[st.sides]
            # a wheelset spins about its y axis: a stop from it measures along the other body's axes (frame j)
            b.add_bumpstop(name, bi, pi, bj, pj, clearance=gaps, stiffness=k_lin, curve=curve, axis=st.direction,
                           frame="j" if bi in wheelsets else "i")


def add_wheel_rail(b: SystemBuilder, lay: ConventionalLayout) -> tuple:
    """One wheel-rail element per built wheelset (on its track piece, or the rigid rails); (names, channel map)."""
    wr = tuple(lay.name(f"wr{k + 1}") for k in range(4))
    mu, r0 = lay.setup.friction, lay.template.geometry.wheel_radius
    cmap = {}
    for k in lay.built_ws:
        b.add_wheel_rail(wr[k], lay.wheelsets[k], "ground" if lay.piece is None else lay.pieces[k], lay.table, r0,
                         STEEL, mu[0], mu[1], creep_model=lay.setup.creep_model, normal_damping=CONTACT_DAMPING,
                         min_speed=MIN_CREEP_SPEED)
        cmap.update(wheel_rail_channel_map(wr[k], k + 1, lay.prefix))
    return wr, cmap


def build_conventional(template, alignment, setup: RunSetup, *, s0: float, builder: SystemBuilder | None = None,
                       prefix: str = "", ends=("bogie", "bogie"), end_loads=(0.0, 0.0)):
    """One conventional vehicle at its static position on the track, added to a builder.

    Parameters
    ----------
    template : VehicleTemplate
        Kind ``conventional`` (:func:`workbench.vehicle.load_vehicle`).
    alignment : Alignment
        The track; its ``rails`` give gauge (the template's) and rail inclination.
    setup : RunSetup
        Speed, friction, creep model, rail (default ``DEFAULT_RAIL``), track model, table range.
    s0 : float
        Arc length of the vehicle centre [m]; the whole vehicle must lie on s >= 0.
    builder : SystemBuilder, optional
        Add to this builder (several vehicles); default a new one on ``alignment``.
    prefix : str
        Prefix of every body and element name.
    ends, end_loads
        Articulated ends (module docstring): each end ``"bogie"`` or ``"supported"``, and the vertical
        load [N] a carrying end takes from the neighbour's supported end.

    Returns
    -------
    (SystemBuilder, VehicleNames)
    """
    if not isinstance(template, VehicleTemplate):
        raise _p.ParameterError("template", type(template).__name__, "a VehicleTemplate (load_vehicle(name))")
    if not isinstance(setup, RunSetup):
        raise _p.ParameterError("setup", type(setup).__name__, "a RunSetup")
    ends, end_loads = check_ends(ends, end_loads)
    rail = setup.rail or DEFAULT_RAIL
    s0, table = check_run_inputs(template, alignment, setup, s0, rail)
    b = SystemBuilder(alignment) if builder is None else builder
    lay = _layout(template, alignment, setup, b.gravity, s0, table, rail, prefix, ends, end_loads)
    place = place_bodies(b, alignment, lay)
    add_track_pieces(b, alignment, lay)
    add_suspension(b, lay, place)
    add_dampers_and_stops(b, lay)
    wr, cmap = add_wheel_rail(b, lay)
    pick = lambda seq, idx: tuple(seq[i] for i in idx) if seq else ()  # noqa: E731 - the built ones
    names = VehicleNames(carbody=lay.carbody, bogies=pick(lay.bogies, lay.built),
                         wheelsets=pick(lay.wheelsets, lay.built_ws), wheel_rail=pick(wr, lay.built_ws),
                         channel_map=cmap, static_wheel_load_N=lay.wheel_load[lay.built[0]],
                         wheel_radius_m=template.geometry.wheel_radius, reference_offset_m=-lay.x_ws[lay.built_ws[0]],
                         contact_table=lay.table, track_pieces=pick(lay.pieces, lay.built_ws))
    return b, names
