"""Study ``overturning_guard_rail``: a passenger train overturning on a sharp curve, and the guard rail that holds it.

The study of Sun (2018), "Mitigating train derailments due to sharp curve and
overspeed", Front. Mech. Eng. 4:8 (``shared/papers/overturning-guard-rail-sharp-curve.txt``,
"the paper"), rebuilt from the workbench's parts::

      direction of travel -->                      low rail (left, inner) + guard rail
    [car 5]=[car 4]=[car 3]=[car 2]=[car 1]  ====|==== 80 m clothoid, cant 0 -> 140 mm ====|==== R 200 m, 140 mm
     tangent (leading wheelset 10 m before the transition)                                      left-hand curve

Model
    * Vehicles: ``n_cars`` = 5 Australian passenger cars
      (``data/trainsets/overturning_five_car.toml``: template
      ``data/vehicles/australian_passenger_car.toml``, Appendix A1 of the
      paper with the missing values marked ``assumed``; the paper's coupler
      ``data/couplers/overturning_coupler.toml``), built by
      :func:`workbench.vehicle.trainset.build_trainset`; or one car
      (``n_cars`` = 1) by :func:`workbench.vehicle.assemble.build_vehicle`.
      Wheelsets 5 DOF as the paper (their spin is free but carries no load).
    * Track: 1435 mm, tangent, 80 m clothoid with linear cant, R 200 m left
      curve, cant 140 mm, no irregularities (paper, Fig. 5). ``track =
      "flexible"`` (default): GENSYS-like moving track pieces, one per
      wheelset (rails on a track block, ``data/track/standard_ballasted.toml``;
      see :mod:`workbench.vehicle.conventional`); ``"rigid"``: rails fixed to the
      alignment. The flexible track costs about twice the rigid one, which
      is affordable (a 10 s run of one car on flexible track takes a few
      seconds), so it is the default, as in the paper.
    * Wheel-rail contact: 60E1 1:40 rails, S1002 wheels (assumed), Hertz
      normal force and Polach's creep law on Kalker's coefficients
      (``creep_model``; ``fastsim`` is Kalker's simplified theory itself).
    * Guard rail (``guard_rail=True``): a head inside the LOW rail (here the
      left rail: cant > 0 raises the right rail of a left curve) from the
      start of the transition to the end of the track, with the paper's
      L_gb, H_gt, K_gr and friction 0.3 by default
      (``data/obstacles/overturning_guard_rail.toml``), the Hertz law of
      eq. (1) with C_H computed from the contacting radii
      (:meth:`~workbench.devices.GuardRailParameters.hertz`) and
      Coulomb friction of eq. (2) (:func:`workbench.devices.guard_rail_features`),
      against the flange-back candidate of every low-rail wheel
      (:meth:`~workbench.devices.GuardRailParameters.candidate`),
      applied by :meth:`workbench.solve.SystemBuilder.add_obstacle_contact`.

Derailed
    A wheel has derailed when its rise (height of its tape-circle point above
    its nominal position on the rail, ``wheel_<id>_rise_m``) reaches the
    height at which nothing holds it laterally any more (rule ``rise`` of
    :func:`workbench.criteria.derailed` with that limit,
    ``derailment_rise_limit_m``): without a guard rail the S1002 flange
    height, 28 mm (the flange tip is then at the rail top); with a guard
    rail the larger of that and the lift at which the lower edge of the
    wheel's back face clears the top of the guard-rail head, ``H_gt + r_h +
    edge_height`` (15 + 13 + 9.5 = 37.5 mm for the paper's rail): up to
    there the head still holds the wheel, which may come back (the paper's
    Fig. 10 cycles). In an overturning it is the low-rail wheels that rise;
    the summary names the wheel, so a flange climb on the high rail (a
    ``2`` wheel) would show as such.

Parameters that move the critical speed (and where they come from)
    Paper: track geometry, masses, primary and secondary vertical stiffness,
    secondary damping, wheel radius, wheelbase, bogie centres, coupler,
    guard-rail L_gb / H_gt / K_gr / friction. Assumed (the paper gives no
    value; ``data/vehicles/australian_passenger_car.toml`` states each):
    carbody cg height 1.75 m (the most consequential one; override
    ``carbody_cg_height_m``), anti-roll bar 1.5 MN m/rad, i.e. secondary roll
    stiffness 2.2 MN m/rad per bogie (override
    ``secondary_roll_stiffness_MNm_per_rad``), secondary lateral bumpstop
    (40 mm free play, progressive), secondary and primary lateral stiffness,
    spring heights and spacings, wheel/rail profiles, wheel-rail friction
    0.3 (``friction``), the creep law. Nothing is fitted to the paper's
    critical speed.

Summary (units in the names; the leading car, ``car 1``, unless stated)
    ``derailed``, ``derailed_time_s``, ``derailed_wheel`` (``<car>:<wheel id>``);
    ``max_rise_<wheel>_m`` for the eight wheels of car 1; ``min_Q_low_rail_N``
    (the least load of a low-rail wheel before derailment, 0 = lift-off),
    ``first_lift_time_s`` (first time a low-rail wheel of car 1 leaves the
    rail, Q = 0); ``max_abs_Y_over_Q``; ``max_abs_wheelset_lateral_m``;
    ``max_guard_rail_force_y_<wheel>_N`` and ``..._s_<wheel>_N`` (lateral and
    longitudinal force of the guard rail on the low-rail wheels of car 1,
    None without a guard rail); ``n_cars``, ``case_wall_time_s``,
    ``real_time_factor``. All maxima are taken up to the derailment (after it
    the model leaves its range: the contact tables end at 30 mm of shift).
Channels
    The run's, with the criteria names per car (``car_1_wheel_11_Q_N``; for
    one car without the prefix) and the guard-rail elements'
    (``guard_rail_car_1_ws_1_<candidate>_force_y_N`` ...); :func:`wheel_channel` and
    :func:`guard_rail_channel` name them.
Beside the paper
    :func:`paper_table` sets the workbench's results beside the paper's numbers
    (``data/overturning_guard_rail/paper_targets.toml``, each with its place in
    the paper; never used by the model).
"""

from __future__ import annotations

import dataclasses
import math
import time
import tomllib
from pathlib import Path
from typing import Mapping

import numpy as np
import pandas as pd

from ..criteria import derailed as derailed_at
from ..params import ParameterError
from ..solve import SystemBuilder
from ..solve import run as run_system
from ..solve.run import DivergenceError
from ..track import Alignment, Curve, RailSetup, Tangent, Transition
from ..vehicle import trainset as _ts
from ..vehicle import names as _names
from ..vehicle.assemble import build_vehicle
from ..vehicle.setup import RunSetup
from ..vehicle.templates import load_vehicle
from .scenarios import Divergence, ParameterSpec, Scenario, ScenarioResult, register
from .spaces import Bisection, Cases
from .sweep import run_sweep

#: vehicle, trainset and guard-rail parameter sets (data/)
VEHICLE = "australian_passenger_car"
TRAINSET = "overturning_five_car"
GUARD_RAIL = "overturning_guard_rail"
#: track of the paper (Fig. 5): curve radius [m], cant [m], transition length [m]
RADIUS_M = 200.0
CANT_M = 0.140
TRANSITION_M = 80.0
#: leading wheelset's distance before the transition at t = 0 [m]. assumed: the paper's front bogie enters the
#: transition at 0.16 s (about 5 m at 119 km/h); 10 m leaves a short settling run on the tangent
LEAD_IN_M = 10.0
#: track behind the rear wheelset at t = 0 [m] (it must stand on s >= 0)
TAIL_M = 5.0
#: S1002 flange height [m] (EN 13715): the rise at which a wheel counts as derailed
FLANGE_HEIGHT_M = 0.028
#: output rate of the channels [Hz]: resolves the wheel-lift cycles (about 1 Hz) and the guard-rail impacts
OUTPUT_RATE_HZ = 200.0
#: length of one integration piece when the run stops at the derailment [s]: the run ends at most this long
#: after it. Short, because past the derailment the running table is clamped and the integrator slows down
#: (one car, line head, L_gb 5 mm at 119 km/h: 1.6 s of wall time before the derailment, minutes after it)
CHUNK_S = 0.25
#: the paper's numbers for the comparison table (never used by the model). A path of its own until the
#: workbench has one data_path() (architecture review, problem 5)
PAPER_TARGETS = Path(__file__).resolve().parents[2] / "data" / "overturning_guard_rail" / "paper_targets.toml"
#: low-rail side of a left curve with cant > 0 (the right rail is raised): wheel ids end in "1"
LOW_SIDE = "left"
WHEELS = tuple(f"{k}{s}" for k in range(1, 5) for s in (1, 2))
LOW_WHEELS = tuple(w for w in WHEELS if w.endswith("1"))


def _template_defaults():
    t = load_vehicle(VEHICLE)
    return t.carbody.cg_height, t.secondary.roll_stiffness


_CG0, _KROLL0 = _template_defaults()

PARAMETERS = {
    "speed_kmh": ParameterSpec(110.0, "km/h", low=10.0, high=250.0,
                               doc="running speed (paper: 118 survives, 119 derails)"),
    "guard_rail": ParameterSpec(False, "", kind="bool",
                                doc="guard rail inside the low rail along transition and curve"),
    "L_gb_mm": ParameterSpec(10.0, "mm", low=0.0, high=100.0,
                             doc="guard-rail head to wheel back, centred wheelset (paper 10 mm)"),
    "H_gt_mm": ParameterSpec(15.0, "mm", low=0.0, high=60.0,
                             doc="guard-rail head centre line above the low-rail top (paper 15 mm)"),
    "guard_rail_head": ParameterSpec("line", "", kind="str", choices=("line", "box"),
                                     doc="guard-rail head model: 'line' follows the wheel's yaw (the contact "
                                         "leads the axle, its friction has a vertical part); 'box' keeps the "
                                         "contact in the axle plane (friction along the track, as eq. 2 reads)"),
    "K_gr_MN_per_m": ParameterSpec(250.0, "MN/m", low=1.0, high=1e4,
                                   doc="lateral support stiffness of the guard rail (paper 250 MN/m)"),
    "n_cars": ParameterSpec(5, "-", low=1, high=5, kind="int",
                            doc="1 (one car) or 5 (the paper's train, data/trainsets)"),
    "duration_s": ParameterSpec(10.0, "s", low=0.01, high=120.0, doc="simulated time (paper: derailment at ~7.5 s)"),
    "stop_at_derailment": ParameterSpec(True, "", kind="bool",
                                        doc="end the run within 0.25 s of the first derailment (saves time in searches)"),
    "friction": ParameterSpec(0.3, "-", low=0.0, high=1.0, doc="wheel-rail friction, both rails (assumed 0.3)"),
    "track": ParameterSpec("flexible", "", kind="str", choices=("flexible", "rigid"),
                           doc="GENSYS-like moving track pieces (paper) or rigid rails"),
    "creep_model": ParameterSpec("polach", "", kind="str", choices=("polach", "fastsim", "shen_hedrick_elkins"),
                                 doc="creep law (all on Kalker's coefficients)"),
    "carbody_cg_height_m": ParameterSpec(_CG0, "m", low=1.0, high=2.5,
                                         doc=f"carbody cg above top of rail (template: {_CG0:g} m, assumed)"),
    "secondary_roll_stiffness_MNm_per_rad": ParameterSpec(
        _KROLL0 / 1e6, "MN m/rad", low=0.0, high=20.0,
        doc=f"secondary roll stiffness per bogie, springs + anti-roll bar (template: {_KROLL0 / 1e6:.3g}, assumed)"),
}

METRICS = {
    "derailed": "[-] a wheel rose to derailment_rise_limit_m (module docstring, Derailed)",
    "derailed_time_s": "[s] first time derailed (None: not derailed)",
    "derailed_wheel": "'<car>:<wheel id>' where it derailed ('' if not)",
    "derailment_rise_limit_m": "[m] wheel rise counted as derailed (flange height, or the guard-rail's reach)",
    **{f"max_rise_{w}_m": f"[m] largest rise of wheel {w} of car 1 (up to the derailment)" for w in WHEELS},
    "min_Q_low_rail_N": "[N] least vertical load of a low-rail wheel of car 1 (0: lift-off)",
    "first_lift_time_s": "[s] first time a low-rail wheel of car 1 carries no load (None: never)",
    "max_abs_Y_over_Q": "[-] largest |Y/Q| of car 1 while Q > 10 % of the static load",
    "max_abs_wheelset_lateral_m": "[m] largest lateral shift of a wheelset of car 1",
    **{f"max_guard_rail_force_y_{w}_N": f"[N] largest |lateral| guard-rail force on wheel {w} of car 1 "
                                        "(None: no guard rail)" for w in LOW_WHEELS},
    **{f"max_guard_rail_force_s_{w}_N": f"[N] largest |longitudinal| guard-rail force on wheel {w} of car 1"
       for w in LOW_WHEELS},
    "n_cars": "[-] cars built",
    "case_wall_time_s": "[s] wall time of the case (build + run)",
    "real_time_factor": "[-] integration wall time / simulated time",
}


def vehicle_template(carbody_cg_height_m: float | None = None,
                     secondary_roll_stiffness_N_m_per_rad: float | None = None):
    """The car's template with the sensitivity overrides applied (None: the file's value).

    The roll stiffness override changes the anti-roll bar only (the springs' part, ``2 k_z b_s^2``, is the
    paper's secondary stiffness); it must be at least the springs' part.
    """
    t = load_vehicle(VEHICLE)
    if carbody_cg_height_m is not None and carbody_cg_height_m != t.carbody.cg_height:
        t = dataclasses.replace(t, carbody=dataclasses.replace(t.carbody, cg_height=float(carbody_cg_height_m)))
    if secondary_roll_stiffness_N_m_per_rad is not None:
        sec = t.secondary
        springs = 2.0 * sec.kz * sec.lateral_semi_spacing ** 2
        k = float(secondary_roll_stiffness_N_m_per_rad)
        if k < springs * (1.0 - 1e-9):
            raise ParameterError("secondary_roll_stiffness_MNm_per_rad", k / 1e6,
                                 f">= {springs / 1e6:.4g} (the secondary springs alone, 2 k_z b_s^2; the override "
                                 "changes the anti-roll bar)", "MN m/rad")
        if abs(k - sec.roll_stiffness) > 1e-6 * sec.roll_stiffness:
            t = dataclasses.replace(t, secondary=dataclasses.replace(sec, anti_roll_stiffness=max(0.0, k - springs)))
    return t


def alignment(duration_s: float, speed_m_s: float, lead_length_m: float, gauge: float = 1.435):
    """Tangent, 80 m transition, R 200 m curve (paper Fig. 5); the tangent holds the train ahead of the transition.

    Returns (Alignment, s of the transition start [m]).
    """
    tangent = lead_length_m + LEAD_IN_M
    curve = max(100.0, speed_m_s * duration_s + 50.0)
    track = Alignment([Tangent(tangent), Transition(TRANSITION_M, 0.0, 1.0 / RADIUS_M, 0.0, CANT_M),
                       Curve(curve, RADIUS_M, CANT_M)], rails=RailSetup(gauge=gauge))
    return track, tangent


def build(params: dict):
    """The System of one case and what the summary needs: (system, info dict)."""
    p = params
    n_cars = p["n_cars"]
    if n_cars not in (1, 5):
        raise ParameterError("n_cars", n_cars, "1 or 5")
    tpl = vehicle_template(p["carbody_cg_height_m"], p["secondary_roll_stiffness_MNm_per_rad"] * 1e6)
    geo = tpl.geometry
    V = p["speed_kmh"] / 3.6
    semi = geo.semi_bogie_centre_distance + geo.semi_wheelbase          # centre to the leading wheelset [m]
    setup = RunSetup(speed=V, track=p["track"], friction=p["friction"], creep_model=p["creep_model"])
    if n_cars == 5:
        ts = _ts.load_trainset(TRAINSET)
        rel = _ts.placement(ts, 0.0)                 # centres relative to the leading car's [m]
        lead_length = 2.0 * semi - rel[-1] + TAIL_M     # leading wheelset to the rear one, and a margin
        track, s_tr = alignment(p["duration_s"], V, lead_length, geo.track_gauge)
        s0 = s_tr - LEAD_IN_M - semi
        b, tn = _ts.build_trainset(ts, track, setup, s0=s0, build=False, templates={VEHICLE: tpl})
        cars = list(tn.vehicles)
        prefixes = [f"{name}_" for name in tn.vehicle_names]
    else:
        track, s_tr = alignment(p["duration_s"], V, 2.0 * semi + TAIL_M, geo.track_gauge)
        s0 = s_tr - LEAD_IN_M - semi
        b = SystemBuilder(track)
        _b, names = build_vehicle(tpl, track, setup, s0=s0, builder=b, build=False)
        cars, prefixes = [names], [""]
    guard = {}
    C_H = None
    limit = FLANGE_HEIGHT_M
    if p["guard_rail"]:
        from .. import devices as _dev
        from ..contact import obstacles as _ob

        gp = _dev.load_guard_rail_parameters(GUARD_RAIL)
        feats = gp.features(track, "low", s_tr, track.length, clearance=p["L_gb_mm"] * 1e-3,
                            height=p["H_gt_mm"] * 1e-3, support_stiffness=p["K_gr_MN_per_m"] * 1e6,
                            shape=p["guard_rail_head"])
        C_H = gp.hertz().C_H
        # the back face's lower edge (edge_height below the tread) clears the head's top (H_gt + r_h)
        limit = max(FLANGE_HEIGHT_M, p["H_gt_mm"] * 1e-3 + gp.guard_rail.head_radius + gp.flange_back.edge_height)
        obstacles = _ob.ObstacleSet(feats, description="overturning guard rail")
        cand = gp.candidate(0, LOW_SIDE)
        for ci, names in enumerate(cars):
            for k, ws in enumerate(names.wheelsets):
                el = b.add_obstacle_contact(guard_rail_element(k + 1, ci + 1), obstacles, [(ws, cand)])
                if ci == 0:
                    guard[f"{k + 1}1"] = el[0]
    return b.build(), {"cars": cars, "prefixes": prefixes, "guard": guard, "C_H": C_H, "transition_start_m": s_tr,
                       "rise_limit_m": limit}


def wheel_channel(wheel: str, quantity: str, *, n_cars: int, car: int = 1) -> str:
    """The run's channel of ``quantity`` (``rise_m``, ``Q_N``, ...) of wheel ``wheel`` (``"11"``) of car ``car``.

    Car 1 leads. One car (``n_cars`` = 1): no prefix (``wheel_11_rise_m``); the train: the trainset's vehicle
    name (``car_1_wheel_11_rise_m``).
    """
    if n_cars == 1:
        if car != 1:
            raise ParameterError("car", car, "1 (one car)")
        return _names.wheel_channel(wheel, quantity)
    vehicles = _ts.load_trainset(TRAINSET).vehicles
    if isinstance(car, bool) or not isinstance(car, int) or not 1 <= car <= len(vehicles):
        raise ParameterError("car", car, f"1 .. {len(vehicles)}")
    return _names.wheel_channel(wheel, quantity, f"{vehicles[car - 1].name}_")


def guard_rail_element(wheelset: int, car: int = 1) -> str:
    """Name of the guard-rail contact element of wheelset ``wheelset`` (1 leads) of car ``car`` (one car: 1)."""
    return f"guard_rail_car_{car}_ws_{wheelset}"


def guard_rail_channel(channels: pd.DataFrame, wheelset: int, quantity: str, car: int = 1) -> str | None:
    """The column of ``channels`` holding the guard rail's ``quantity`` (``force_y_N``, ``force_s_N``, ...) on the
    low wheel of wheelset ``wheelset`` of car ``car``; None in a run without a guard rail.

    The element :func:`guard_rail_element` has one output set per contact candidate (``<element>_<candidate>``);
    the low wheel's flange back is its only candidate.
    """
    head, tail = guard_rail_element(wheelset, car) + "_", "_" + quantity
    found = [c for c in channels.columns if c.startswith(head) and c.endswith(tail)]
    if len(found) > 1:
        raise KeyError(f"{len(found)} guard-rail channels match wheelset {wheelset}, {quantity!r}: {found}")
    return found[0] if found else None


def _criteria_channels(channels: pd.DataFrame, cars) -> pd.DataFrame:
    extra = {}
    for names in cars:
        extra.update({new: channels[old] for old, new in names.channel_map.items() if old in channels})
    return pd.concat([channels, pd.DataFrame(extra, index=channels.index)], axis=1)


def _first_derailment(ch: pd.DataFrame, prefixes, limit: float) -> tuple | None:
    """(time [s], '<car>:<wheel>') of the first wheel to rise by ``limit`` [m], or None."""
    first = None
    for ci, pre in enumerate(prefixes):
        d = derailed_at(ch, list(WHEELS), rule="rise", flange_height_m=limit,
                        rise=pre + "wheel_{wheel}_rise_m")
        if d.derailed and (first is None or d.at < first[0]):
            first = (float(d.at), f"{ci + 1}:{d.wheel}")
    return first


def _run_chunks(system, info, duration_s: float, stop: bool):
    """Integrate in CHUNK_S pieces, each from the previous final state; stop after the one that derails.

    Returns (channels with the criteria names, real-time factor, first derailment or None). Nothing in this
    scenario depends on absolute time (no events), so a chunk restarts exactly where the last ended; the
    integrator's step size and the obstacle elements' impact-velocity slots restart (the guard-rail law has
    no impact damping, c = 0, so the slots do not change its force). A run that diverges after the
    derailment keeps what it computed; one that diverges before raises :class:`Divergence`.
    """
    parts, state, t_done, wall = [], None, 0.0, 0.0
    first = None
    while t_done < duration_s - 1e-9:
        step = min(CHUNK_S if stop else duration_s, duration_s - t_done)
        try:
            res = run_system(system, step, output_rate_hz=OUTPUT_RATE_HZ, initial_state=state)
        except DivergenceError as exc:
            part = exc.channels.copy()
            part["time_s"] += t_done
            parts.append(part if not parts else part.iloc[1:])
            ch = _criteria_channels(pd.concat(parts, ignore_index=True), info["cars"])
            first = _first_derailment(ch, info["prefixes"], info["rise_limit_m"])
            if first is None:
                raise Divergence(f"overturning run diverged before any derailment: {exc}") from exc
            return ch, wall / max(t_done, 1e-9), first
        part = res.channels.copy()
        part["time_s"] += t_done
        parts.append(part if not parts else part.iloc[1:])
        wall += res.wall_time_s
        t_done += step
        state = res.final_state
        if stop:
            tail = _criteria_channels(part, info["cars"])
            if _first_derailment(tail, info["prefixes"], info["rise_limit_m"]) is not None:
                break
    ch = _criteria_channels(pd.concat(parts, ignore_index=True), info["cars"])
    return ch, wall / t_done, _first_derailment(ch, info["prefixes"], info["rise_limit_m"])


def run(params: dict) -> ScenarioResult:
    """One case; ``params`` as in :data:`PARAMETERS`."""
    t0 = time.perf_counter()
    system, info = build(params)
    ch, rtf, first = _run_chunks(system, info, params["duration_s"], params["stop_at_derailment"])
    t = ch["time_s"]
    upto = t <= (first[0] if first else math.inf)
    pre = info["prefixes"][0]
    q_low = np.vstack([ch[f"{pre}wheel_{w}_Q_N"][upto].to_numpy() for w in LOW_WHEELS])
    lifted = np.flatnonzero((q_low <= 0.0).any(axis=0))
    Q0 = info["cars"][0].static_wheel_load_N
    yq = []
    for w in WHEELS:
        Q = ch[f"{pre}wheel_{w}_Q_N"][upto]
        Y = ch[f"{pre}wheel_{w}_Y_N"][upto]
        keep = Q > 0.1 * Q0
        yq.append(float((Y[keep] / Q[keep]).abs().max()) if keep.any() else 0.0)
    summary = {
        "derailed": first is not None,
        "derailed_time_s": None if first is None else first[0],
        "derailed_wheel": "" if first is None else first[1],
        "derailment_rise_limit_m": info["rise_limit_m"],
        **{f"max_rise_{w}_m": float(ch[f"{pre}wheel_{w}_rise_m"][upto].max()) for w in WHEELS},
        "min_Q_low_rail_N": float(max(0.0, q_low.min())),
        "first_lift_time_s": None if lifted.size == 0 else float(t[upto].to_numpy()[lifted[0]]),
        "max_abs_Y_over_Q": max(yq),
        "max_abs_wheelset_lateral_m": float(max(ch[f"{pre}wheelset_{k}_lateral_m"][upto].abs().max()
                                                for k in range(1, 5))),
    }
    for w in LOW_WHEELS:
        el = info["guard"].get(w)
        for comp in ("y", "s"):
            summary[f"max_guard_rail_force_{comp}_{w}_N"] = (
                None if el is None else float(ch[f"{el}_force_{comp}_N"][upto].abs().max()))
    summary.update(n_cars=len(info["cars"]), case_wall_time_s=time.perf_counter() - t0, real_time_factor=rtf)
    return ScenarioResult(summary=summary, channels=ch)


def guard_rail_hertz_constant() -> float:
    """C_H [N/m^1.5] of the wheel back on the guard-rail head, from the radii of the guard-rail set (eq. 1)."""
    from .. import devices as _dev

    return float(_dev.load_guard_rail_parameters(GUARD_RAIL).hertz().C_H)


def paper_targets() -> dict:
    """The paper's values, by key: ``{quantity, value, unit, source, one_car}`` (``PAPER_TARGETS``)."""
    with open(PAPER_TARGETS, "rb") as fh:
        doc = tomllib.load(fh)
    return {k: v for k, v in doc.items() if isinstance(v, dict)}


def paper_table(results: Mapping, *, set_up: str = "", one_car_set_up: str = "") -> pd.DataFrame:
    """Paper vs workbench, one row per quantity of ``PAPER_TARGETS``.

    Parameters
    ----------
    results : mapping
        What the workbench computed; a missing entry leaves its rows NaN:
        ``critical_kmh`` (highest speed survived, lowest derailed) [km/h] of the critical-speed search;
        ``derailment_time_s`` [s] at the lowest derailing speed; ``guard_rail``: the summary of the run at
        the paper's overspeed with the paper's guard rail; ``box_head``: the summary of the one-car run
        with the box head at L_gb 5 mm.
    set_up, one_car_set_up : str
        What the rows were run on (cars, track, mode), for the train's rows and the one-car rows.

    Returns
    -------
    pandas.DataFrame
        ``quantity``, ``paper``, ``paper source``, ``workbench``, ``difference`` (workbench - paper),
        ``difference [%]`` (of the paper's value, NaN where it is 0), ``workbench set-up``.
    """
    wb = {}
    if "critical_kmh" in results:
        wb["critical_speed_survives"], wb["critical_speed_derails"] = (float(v) for v in results["critical_kmh"])
    if "derailment_time_s" in results:
        wb["derailment_time"] = float(results["derailment_time_s"])
    g = results.get("guard_rail")
    if g is not None:
        wb["guard_rail_derailed"] = float(g["derailed"])
        wb["guard_rail_force_leading"] = g["max_guard_rail_force_y_11_N"] / 1e3
        wb["guard_rail_force_others"] = max(g[f"max_guard_rail_force_y_{w}_N"] for w in LOW_WHEELS[1:]) / 1e3
    box = results.get("box_head")
    if box is not None:
        wb["box_head_derailed"] = float(box["derailed"])
        wb["box_head_force_leading"] = box["max_guard_rail_force_y_11_N"] / 1e3
    targets = paper_targets()
    table = pd.DataFrame([{"quantity": t["quantity"], "paper": t["value"], "paper source": t["source"],
                           "workbench": wb.get(k, np.nan)} for k, t in targets.items()])
    table["difference"] = table["workbench"] - table["paper"]
    table["difference [%]"] = 100 * table["difference"] / table["paper"].where(table["paper"] != 0)
    table["workbench set-up"] = [one_car_set_up if t.get("one_car", False) else set_up for t in targets.values()]
    return table


OVERTURNING_GUARD_RAIL = register(Scenario(
    name="overturning_guard_rail", parameters=PARAMETERS, run=run, metrics=METRICS,
    doc="passenger train (1 or 5 cars) overturning on an R 200 m curve with 140 mm cant; optional guard rail",
))


def critical_speed(out, *, low: float = 110.0, high: float = 130.0, tol: float = 0.5, outer=None,
                   executor: str = "serial", workers: int | None = None, progress: bool = False, **fixed):
    """Critical overturning speed by bisection over ``speed_kmh``: the bracket where ``derailed`` flips.

    A :class:`~workbench.studies.spaces.Bisection` run by :func:`~workbench.studies.sweep.run_sweep`
    into the results folder ``out`` (resumable: a finished search replays from the store).

    Parameters
    ----------
    out : str or Path
        Results folder.
    low, high : float
        Search range [km/h]; ``derailed`` must be False at ``low`` and True at ``high``.
    tol : float
        Width of the final bracket [km/h] (the issue asks for 0.5 km/h).
    outer : static space, optional
        One search per outer case (e.g. ``Grid({"carbody_cg_height_m": [1.6, 1.9]})``).
    executor, workers, progress
        As :func:`~workbench.studies.sweep.run_sweep`.
    **fixed
        Scenario parameters held for every case.

    Returns
    -------
    (pandas.DataFrame, SweepResult)
        One row per search: ``speed_kmh_low`` (highest speed that survived), ``speed_kmh_high``
        (lowest that derailed), ``status`` (``found`` / ``no_flip`` / ``failed``), ``low_case_id`` /
        ``high_case_id`` (their stored channels: :func:`workbench.studies.load_channels`), the outer
        parameters as ``param.<name>``; and the sweep's record.
    """
    space = Bisection("speed_kmh", low, high, tol, metric="derailed", outer=outer)
    res = run_sweep(OVERTURNING_GUARD_RAIL, space, out, fixed=fixed, executor=executor, workers=workers, progress=progress)
    return res.thresholds, res


#: guard-rail geometry parameters a containment-map cell sets (the rest are the scenario's defaults or fixed)
MAP_AXES = ("guard_rail_head", "L_gb_mm", "H_gt_mm", "K_gr_MN_per_m")


def containment_cells(L_gb_mm, H_gt_mm, K_gr_MN_per_m, heads=("line",), *, H_gt_for_K_gr_mm: float = 15.0,
                      K_gr_for_H_gt_MN_per_m: float = 250.0) -> list[dict]:
    """The guard-rail geometries of a containment map: two planes through the paper's rail, per head model.

    The plane L_gb x H_gt at K_gr = ``K_gr_for_H_gt_MN_per_m`` and the plane L_gb x K_gr at H_gt =
    ``H_gt_for_K_gr_mm`` (the two share their line through the paper's values; each cell once). A full
    L_gb x H_gt x K_gr box costs the product of the three counts; the planes cost their sum, and the
    paper's open question names L_gb and H_gt first, K_gr second ("and the guard rail's supporting
    stiffness"). Returns a list of ``{guard_rail_head, L_gb_mm, H_gt_mm, K_gr_MN_per_m}`` in that order.
    """
    for name, values in (("L_gb_mm", L_gb_mm), ("H_gt_mm", H_gt_mm), ("K_gr_MN_per_m", K_gr_MN_per_m),
                         ("heads", heads)):
        if len(values) == 0:
            raise ParameterError(name, list(values), "at least one value")
    for h in heads:
        if h not in PARAMETERS["guard_rail_head"].choices:
            raise ParameterError("heads", h, f"one of {PARAMETERS['guard_rail_head'].choices}")
    cells, seen = [], set()
    for head in heads:
        plane = [(lgb, hgt, K_gr_for_H_gt_MN_per_m) for lgb in L_gb_mm for hgt in H_gt_mm]
        plane += [(lgb, H_gt_for_K_gr_mm, k) for lgb in L_gb_mm for k in K_gr_MN_per_m]
        for lgb, hgt, k in plane:
            key = (head, float(lgb), float(hgt), float(k))
            if key not in seen:
                seen.add(key)
                cells.append(dict(zip(MAP_AXES, key)))
    return cells


def held_speeds(thresholds: pd.DataFrame, low: float, high: float) -> pd.DataFrame:
    """The highest speed each searched case holds, from :func:`critical_speed`'s table.

    Adds ``held_kmh`` [km/h] (the highest speed that survived), ``derails_kmh`` [km/h] (the lowest that
    derailed) and ``held`` (text): ``found`` with survival at the low end -> the final bracket
    (``speed_kmh_low``, ``speed_kmh_high``); derailed already at the low end (``no_flip`` derailed at both
    ends, or a flip the other way) -> (NaN, ``low``), ``< low``; survived at the high end as well
    (``no_flip``) -> (``high``, NaN), ``>= high``; a failed or unfinished search -> NaN, its status.
    The true threshold lies in [held_kmh, derails_kmh): a single held speed is a lower bound, resolved to
    the search's ``tol``.
    """
    out = thresholds.copy()
    held, derails, text = [], [], []
    for _, r in out.iterrows():
        if r["status"] not in ("found", "no_flip") or pd.isna(r["criterion_at_low"]):
            held.append(np.nan)                      # failed (or never finished): see the row's error
            derails.append(np.nan)
            text.append(str(r["status"]))
        elif bool(r["criterion_at_low"]):            # derailed at the low end: holds nothing in the range
            held.append(np.nan)
            derails.append(float(low))
            text.append(f"< {low:g}")
        elif r["status"] == "found":
            held.append(float(r["speed_kmh_low"]))
            derails.append(float(r["speed_kmh_high"]))
            text.append(f"{float(r['speed_kmh_low']):.1f}")
        else:                                        # no flip, survived at both ends
            held.append(float(high))
            derails.append(np.nan)
            text.append(f">= {high:g}")
    out["held_kmh"] = held
    out["derails_kmh"] = derails
    out["held"] = text
    return out


def compare_brackets(held_kmh, derails_kmh, reference) -> dict:
    """How a threshold bracket [held, derails) compares with a reference bracket (survived, derailed) [km/h].

    An end may be NaN (open: nothing survived, or nothing derailed, in the searched range). Returns
    ``change_kmh`` (difference of the bracket middles; NaN when an end is open), ``resolution_kmh`` (half the sum of the two widths: the change is known to that) and ``effect``:
    ``raises`` (survives a speed at which the reference derails), ``lowers`` (derails at a speed the
    reference survives), ``none within the brackets`` (they overlap), or ``unknown`` (an open end leaves
    it undecided).
    """
    ref_ok, ref_bad = (float(reference), float(reference)) if np.ndim(reference) == 0 else map(float, reference)
    held_kmh, derails_kmh = float(held_kmh), float(derails_kmh)
    if ref_ok > ref_bad:
        raise ParameterError("reference", reference, "(highest speed survived, lowest derailed), survived <= derailed",
                             "km/h")
    ends = (held_kmh, derails_kmh, ref_ok, ref_bad)
    if held_kmh >= ref_bad:                  # comparisons with NaN (an open end) are False
        effect = "raises"
    elif derails_kmh <= ref_ok:
        effect = "lowers"
    elif any(np.isnan(v) for v in ends):     # an open end leaves it undecided
        effect = "unknown"
    else:
        effect = "none within the brackets"
    if any(np.isnan(v) for v in ends):
        return {"change_kmh": np.nan, "resolution_kmh": np.nan, "effect": effect}
    return {"change_kmh": 0.5 * (held_kmh + derails_kmh) - 0.5 * (ref_ok + ref_bad),
            "resolution_kmh": 0.5 * ((derails_kmh - held_kmh) + (ref_bad - ref_ok)), "effect": effect}


def containment_map(out, cells, *, low: float = 110.0, high: float = 160.0, tol: float = 2.0,
                    reference_kmh=None, executor: str = "serial", workers: int | None = None,
                    progress: bool = False, **fixed):
    """Highest speed each guard-rail geometry holds (the paper's closing question), by bisection per cell.

    ``cells``: guard-rail geometries (:func:`containment_cells`, or any list of mappings of scenario
    parameters); ``fixed``: parameters held for every case (``n_cars``, ``track``, ...); ``guard_rail`` is
    on. ``reference_kmh``: the critical-speed bracket of the same set-up without a guard rail, (highest
    speed survived, lowest derailed) [km/h] (or one speed); given, the table gets the guard rail's effect
    on the critical speed per cell, :func:`compare_brackets`: ``change_vs_no_guard_rail_kmh``,
    ``change_resolution_kmh`` and ``effect``.

    Returns (table: one row per cell, the cell's parameters as ``param.<name>``, the search's columns and
    those of :func:`held_speeds`; the sweep's record).
    """
    if "guard_rail" in fixed and not fixed["guard_rail"]:
        raise ParameterError("guard_rail", fixed["guard_rail"], "True (a containment map has a guard rail)")
    fixed = {**fixed, "guard_rail": True}
    table, res = critical_speed(out, low=low, high=high, tol=tol, outer=Cases([dict(c) for c in cells]),
                                executor=executor, workers=workers, progress=progress, **fixed)
    table = held_speeds(table, low, high)
    if reference_kmh is not None:
        cmp = [compare_brackets(h, d, reference_kmh) for h, d in zip(table["held_kmh"], table["derails_kmh"])]
        table["change_vs_no_guard_rail_kmh"] = [c["change_kmh"] for c in cmp]
        table["change_resolution_kmh"] = [c["resolution_kmh"] for c in cmp]
        table["effect"] = [c["effect"] for c in cmp]
    return table, res
