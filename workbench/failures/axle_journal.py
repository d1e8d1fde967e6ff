r"""Axle journal failure (AJF) at one axle box: events and elements added to a vehicle being built.

::

      bogie frame ---------------------------------------------------- (failed side)
        |primary (healthy side)        restriction (play dz, dx)     | primary x, z: REMOVED
        |                              at +-0.52 m, + axle-tube       | lateral: one-sided stop, only
      ==o==== wheelset axle ===========[ tube ]=====================X  while the wheelset pushes toward
                                        friction mu_a-t |F_restr|        the broken journal
                                                                      failed-interface dampers c = 10 kN s/m

The model of Brabie and Andersson (2009), section 2.1.1 ("the KTH paper",
``/work/shared/papers/kth-x2000-derailment-guidance.txt``), element by element.
At the failure (a time, or the failed wheelset's projected arc length, as
compiled events of :meth:`workbench.solve.SystemBuilder.add_event`):

Removed
    "removing the longitudinal and vertical primary suspension elements at
    the involved axle side": the primary spring-damper of that axle box
    (``primary_<axle><side>``, all three axes) is deactivated, and with it
    every other template element between that wheelset and its bogie that
    acts at the journal (per ``axle_box``, at the primary's lateral position:
    the axle box-frame stops of the X2000, Table 2 elements 3 and 4), since the
    broken journal no longer connects axle and axle box. assumed: the paper
    names only the primary elements; the axle-box stops act through the
    same journal, so they go with it.
Lateral kept while pushed toward the failed side
    "The lateral stiffness is maintained as long as the wheelset is pushed
    towards the decoupled axle journal": a one-sided stop between the same
    points with the primary's lateral stiffness and damping and zero
    clearance on the failed side only (infinite before the failure), relaxed
    where the primary is laterally relaxed (the initial configuration: the
    primary has no lateral preload). A failure on the left acts for a
    wheelset displaced to the left of its bogie position.
Failed-interface dampers
    "linear longitudinal and vertical viscous dampers are activated at the
    interface of the failed axle ... 10 kNs/m for both": a spring-damper
    with zero stiffness between the axle-box point of the bogie and the
    axle, its x and z damping set to ``damping`` by the failure event
    (0 before).
Mechanical restrictions
    "semi-flexible" restrictions of Table 2 elements 1 and 2 (axle and tube
    drive, vertical and longitudinal), "at a distance of +-0.52 m on both
    sides of the wheelset centre-line" (Fig. 1): two stops on the failed side
    at ``restriction_semi_spacing_m`` (KTH 0.52 m), clearances
    ``play_vertical_m`` (dz_t) and ``play_longitudinal_m`` (dx_t) both ways,
    stiffness ``restriction_stiffness`` ("a high stiffness ... of an
    eventual metallic contact"; the template's value, 80 MN/m assumed for the
    X2000). Template stops at the same place and direction (the X2000's
    ``axle_tube_vertical`` / ``axle_tube_longitudinal`` on the failed side,
    with the 50 mm of the healthy bogie) are replaced: deactivated at the
    failure, when this restriction takes the stated plays. assumed: before
    the failure the tube restriction keeps the template's clearance (the
    healthy primary never reaches it). The gear side keeps its 50 mm
    (dx_g = dz_g = 50 mm, known, KTH section 2.1.1).
Axle-tube friction
    "the surface of the rotating axle may come into contact with stationary
    parts of the tube drive system ... a force that opposes the rotation ...
    recording the force values emerging from the longitudinal and vertical
    restrictions ... scaling them by ... mu_a-t": regularized Coulomb
    friction (:mod:`workbench.solve.elements.friction`) at the four contact
    points of the axle surface in the tube (top and bottom for the vertical
    restriction, front and rear for the longitudinal one: bogie points at
    play + ``axle_radius_m`` from the axle's place, where the axle surface
    is when that restriction is in contact), normal force = the restriction force
    on that side, coefficient ``mu_at``. The friction opposes the slip of the
    axle surface on the bogie, i.e. mostly the spin omega r_a, so it acts
    longitudinally at the vertical contact and vertically at the
    longitudinal one, with a moment against the rotation, on wheelset and
    bogie alike, as the paper states. assumed: axle radius 0.1 m (a 200 mm
    axle; not given), regularization velocity 0.01 m/s (far below omega r_a
    ~ 10 m/s at 200 km/h: the friction is saturated).

Not modelled: the broken journal stub as a body, the fracture surface's
lateral contact beyond the primary's stiffness, the brake-shoe side effect
discussed for Gnesta (the template's brake-shoe stop is kept as it is).

References
----------
Brabie, D. and Andersson, E. (2009). On minimizing derailment risks and consequences for passenger trains
at higher speeds. Proc. IMechE Part F 223, 543-566, section 2.1.1, Table 2, Fig. 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import params as _p
from ._common import axle_index, check_s, check_target, check_trigger, initial_s, prefix_of, side

#: where each default of :class:`AxleJournalFailure` comes from
SOURCES = {
    "damping": _p.Source("KTH paper sec. 2.1.1: failed-interface dampers 10 kNs/m, longitudinal and vertical"),
    "restriction_semi_spacing_m": _p.Source("KTH paper sec. 2.1.1 and Fig. 1: +-0.52 m from the wheelset centre "
                                            "line"),
    "mu_at": _p.Source("KTH paper sec. 2.1.1: mu_a-t 'cannot be assessed'; 0.1 and 0.3 tested (0.1 default)"),
    "restriction_stiffness": _p.Source("assumed: the template stop's (X2000: 80 MN/m, the paper's metallic "
                                       "contact element, sec. 3.3.2)"),
    "axle_radius_m": _p.Source("assumed: 200 mm axle at the tube (not given)"),
    "slip_velocity": _p.Source("assumed: 0.01 m/s, far below the axle surface speed omega r_a ~ 10 m/s"),
}
#: failed-interface damping [N s/m] (KTH sec. 2.1.1: 10 kNs/m longitudinal and vertical)
KTH_INTERFACE_DAMPING = 10e3
#: assumed restriction stiffness when the template has none [N/m]: the paper's 80 MN/m contact element (sec. 3.3.2)
DEFAULT_RESTRICTION_STIFFNESS = 80e6
#: assumed axle radius at the tube contact [m]: a 200 mm axle (not given in the paper)
DEFAULT_AXLE_RADIUS = 0.1
#: assumed regularization velocity of the axle-tube friction [m/s] (far below the axle surface speed)
DEFAULT_SLIP_VELOCITY = 0.01
#: template stops this failure replaces on the failed side when they sit at the restriction's place
RESTRICTION_STOPS = {"z": "axle_tube_vertical", "x": "axle_tube_longitudinal"}
#: rotation whose column 2 (the friction plane normal) is the bogie x axis: Ry(+90 deg)
_NORMAL_X = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


@dataclass(frozen=True)
class AxleJournalFailure:
    """Axle journal failure at one axle box (KTH section 2.1.1); :meth:`apply` adds it to a vehicle being built.

    Parameters
    ----------
    axle : int
        Wheelset 1 .. n (1 leads, as :func:`workbench.vehicle.assemble.build_vehicle`).
    side : {"left", "right"}
        Failed axle box (track left / right in the running direction).
    at_time : float, optional
        Failure time [s], >= 0; or
    at_s : float, optional
        arc length [m] of the failed wheelset's projection at which it fails (on the track, ahead of its start).
    play_vertical_m, play_longitudinal_m : float, optional
        Plays dz_t, dx_t [m] of the axle-tube restriction on the failed side, >= 0; None: the template's
        clearance of its ``axle_tube_vertical`` / ``axle_tube_longitudinal`` stop.
    mu_at : float
        Axle-tube friction coefficient mu_a-t [-], >= 0 (KTH tests 0.1 and 0.3).
    damping : float
        Failed-interface damping [N s/m], >= 0 (KTH: 10 kN s/m).
    restriction_semi_spacing_m : float
        Lateral distance of the restriction from the wheelset centre [m], > 0 (KTH Fig. 1: 0.52 m).
    restriction_stiffness : float, optional
        Restriction contact stiffness [N/m], > 0; None: the template stop's, else 80 MN/m (assumed).
    axle_radius_m : float
        Axle radius at the tube contact [m], > 0 (assumed 0.1 m).
    slip_velocity : float
        Regularization velocity of the axle-tube friction [m/s], > 0.
    """

    axle: int
    side: str
    at_time: float | None = None
    at_s: float | None = None
    play_vertical_m: float | None = None
    play_longitudinal_m: float | None = None
    mu_at: float = 0.1
    damping: float = KTH_INTERFACE_DAMPING
    restriction_semi_spacing_m: float = 0.52
    restriction_stiffness: float | None = None
    axle_radius_m: float = DEFAULT_AXLE_RADIUS
    slip_velocity: float = DEFAULT_SLIP_VELOCITY

    def __post_init__(self):
        side(self.side)
        check_trigger(self.at_time, self.at_s)
        for name in ("play_vertical_m", "play_longitudinal_m"):
            v = getattr(self, name)
            if v is not None:
                x = _p.real(name, v, "m")
                if not (x >= 0.0 and math.isfinite(x)):
                    raise _p.ParameterError(name, v, "a finite play >= 0 (or None: the template's clearance)", "m")
        _p.non_negative("mu_at", self.mu_at)
        _p.non_negative("damping", self.damping, "N s/m")
        _p.positive("restriction_semi_spacing_m", self.restriction_semi_spacing_m, "m")
        if self.restriction_stiffness is not None:
            _p.positive("restriction_stiffness", self.restriction_stiffness, "N/m")
        _p.positive("axle_radius_m", self.axle_radius_m, "m")
        _p.positive("slip_velocity", self.slip_velocity, "m/s")

    # ------------------------------------------------------------------------------------------------------
    def apply(self, builder, names, template) -> dict:
        """Add the failure to a vehicle being built (``build_vehicle(..., build=False)``).

        Parameters
        ----------
        builder : SystemBuilder
            The builder holding the vehicle (not built yet).
        names : VehicleNames
            Its names, from ``build_vehicle``.
        template : VehicleTemplate
            The template it was built from (element positions and values).

        Returns
        -------
        dict
            ``events`` (names of the events of the failure), ``removed`` (elements switched off),
            ``added`` (elements added), ``restriction`` (the names of the vertical and longitudinal
            restriction stops, for their channels).
        """
        check_target(builder, names, template)
        k = axle_index(self.axle, names)
        sc, sy = side(self.side)
        pre = prefix_of(names)
        ws = names.wheelsets[k]
        per_bogie = len(names.wheelsets) // len(names.bogies)
        bogie = names.bogies[k // per_bogie]
        trigger = {}
        if self.at_time is not None:
            trigger["time"] = self.at_time
        else:
            s_fail = check_s("at_s", self.at_s, builder.alignment)
            s_ws = initial_s(builder, ws)
            if s_fail <= s_ws:
                raise _p.ParameterError("at_s", self.at_s, f"ahead of wheelset {self.axle}'s start at "
                                        f"s = {s_ws:.3f} m (the event fires when it passes at_s)", "m")
            trigger.update(body=ws, s=s_fail)

        geo, pr = template.geometry, template.primary
        a, w, r0 = geo.semi_bogie_centre_distance, geo.semi_wheelbase, geo.wheel_radius
        if len(names.wheelsets) != 4 or len(names.bogies) != 2:
            raise NotImplementedError("axle journal failure: two-bogie, four-wheelset vehicles only so far")
        x_ws = (a + w, a - w, -a + w, -a - w)[k]
        xb = (a, -a)[k // per_bogie]
        hb = template.bogie_frame.cg_height
        label = f"{self.axle}{sc}"

        def box_point(y):
            return (x_ws - xb, y, r0 - hb), (0.0, y, 0.0)   # bogie point at axle height, axle point

        # template elements acting at the broken journal, and the template restrictions being replaced
        removed = [f"{pre}primary_{label}"]
        replaced = {}
        y_r = sy * _p.positive("restriction_semi_spacing_m", self.restriction_semi_spacing_m, "m")
        for el, kind in [(d, "damper") for d in template.dampers] + [(s, "stop") for s in template.stops]:
            if el.per != "axle_box" or set(el.bodies) != {"wheelset", "bogie_frame"}:
                continue
            offsets = ("f", "r") if el.longitudinal_offset > 0.0 else ("",)
            elnames = [f"{pre}{kind}_{el.name}_{label}{o}" for o in offsets]
            if abs(el.lateral_semi_spacing - pr.lateral_semi_spacing) < 1e-9:
                removed += elnames
            elif kind == "stop" and abs(el.lateral_semi_spacing - abs(y_r)) < 1e-9 and el.direction in "xz" \
                    and RESTRICTION_STOPS[el.direction] == el.name:
                replaced[el.direction] = (el, elnames)
        plays = {}
        for axis, given in (("z", self.play_vertical_m), ("x", self.play_longitudinal_m)):
            if given is not None:
                plays[axis] = float(given)
            elif axis in replaced and replaced[axis][0].clearance is not None:
                plays[axis] = float(replaced[axis][0].clearance)
            else:
                raise _p.ParameterError("play_vertical_m" if axis == "z" else "play_longitudinal_m", given,
                                        f"a play [m]: template {template.name!r} has no "
                                        f"{RESTRICTION_STOPS[axis]!r} stop to take it from")
        k_r = self.restriction_stiffness
        if k_r is None:
            st = replaced.get("z", (None,))[0]
            k_r = st.stiffness if (st is not None and st.stiffness) else DEFAULT_RESTRICTION_STIFFNESS

        events, added = [], []

        def event(name, element, **kw):
            events.append(builder.add_event(f"{pre}ajf_{label}_{name}", element=element,
                                        **trigger, **kw))

        for el in removed:
            event(f"off_{el[len(pre):]}", el, action="deactivate")
        for _st, elnames in replaced.values():
            for el in elnames:
                event(f"off_{el[len(pre):]}", el, action="deactivate")

        # lateral: one-sided stop with the primary's lateral values, closing on the failed side at the failure
        pi, pj = box_point(sy * pr.lateral_semi_spacing)
        lat = builder.add_bumpstop(f"{pre}ajf_{label}_lateral", bogie, pi, ws, pj, clearance=(math.inf, math.inf),
                                   stiffness=pr.ky, damping=pr.cy, axis="y")
        added.append(lat)
        event("lateral_on", lat, action="set", parameter="gap_pos" if sy > 0 else "gap_neg", value=0.0)
        # failed-interface dampers, x and z
        dmp = builder.add_spring_damper(f"{pre}ajf_{label}_interface", bogie, pi, ws, pj, damping=0.0)
        added.append(dmp)
        for ax in ("x", "z"):
            event(f"interface_c_{ax}", dmp, action="set", parameter=f"c_{ax}", value=float(self.damping))
        # restrictions (vertical, longitudinal) at +-restriction_semi_spacing, plays set at the failure
        ri, rj = box_point(y_r)
        restriction = {}
        for axis in ("z", "x"):
            st = builder.add_bumpstop(f"{pre}ajf_{label}_restriction_{axis}", bogie, ri, ws, rj,
                                      clearance=(math.inf, math.inf), stiffness=k_r, axis=axis)
            added.append(st)
            restriction[axis] = st
            for gap in ("gap_neg", "gap_pos"):
                event(f"restriction_{axis}_{gap}", st, action="set", parameter=gap, value=plays[axis])
        # axle-tube friction at the contact points on the axle surface, normal force from the restriction
        ra = _p.positive("axle_radius_m", self.axle_radius_m, "m")
        # in contact the axle centre is a play away from its place in the bogie, so the axle surface point
        # on the bogie side is play + r_a from it: top/bottom (vertical), front/rear (longitudinal)
        hz, hx = plays["z"] + ra, plays["x"] + ra
        contacts = (("top", "z", +1.0, (0.0, 0.0, hz), None), ("bottom", "z", -1.0, (0.0, 0.0, -hz), None),
                    ("front", "x", +1.0, (hx, 0.0, 0.0), _NORMAL_X), ("rear", "x", -1.0, (-hx, 0.0, 0.0), _NORMAL_X))
        for where, axis, gain, dp, axes in contacts:
            p = tuple(np.add(ri, dp))
            fr = builder.add_friction(f"{pre}ajf_{label}_tube_friction_{where}", ws, bogie, p, mu=self.mu_at,
                                      slip_velocity=self.slip_velocity, normal_from=(restriction[axis], "force_N"),
                                      normal_gain=gain, frame="j", axes=axes)
            added.append(fr)
        return {"events": tuple(events), "removed": tuple(removed) + tuple(
            el for _st, els in replaced.values() for el in els), "added": tuple(added),
            "restriction": {"vertical": restriction["z"], "longitudinal": restriction["x"]}}
