r"""Study ``x2000_guidance`` (KTH X2000 guidance mechanisms); its first case, the Tierp check: an axle journal
failure on an X2000 power car in the Tierp curve (issue 5, KTH sec. 2.1).

::

      tangent      transition (clothoid, cant 0 -> 110 mm)      circular curve R 1805 m, cant 110 mm
    ----------|------------------------------------------------|==================================>
        ^ Tfp1: 25 m before the transition start                  ^ wheelset 1 derails over the low rail
          (wheelset 2 fails at its high = left box)                 within a few metres (first damaged
                                                                    sleeper 11 m into the circle)

The incident (KTH paper Table 1): 200 km/h, axle failure at wheelset 2,
"left-hand (high) wheel", wheelset 1 "derails in a circular curve over the
low rail", R = 1805 m, D = 110 mm, dry (wheel-rail mu 0.3-0.5 tested). With
the high rail on the left the curve turns right: signed radius -1805 m, cant
-0.110 m in :mod:`workbench.track.alignment`'s convention. The paper's
explanation (sec. 2.1.2): the failed high wheel of wheelset 2 loses its load
and its creep forces, wheelset 2 moves toward the high rail, the low wheel
of wheelset 1 (diagonal to the failure) is unloaded, the bogie's yaw steers
wheelset 1 toward the low rail and its low wheel climbs; with tight
restrictions (small vertical play dz_t) the bogie corner cannot drop and the
load is not lost.

What is ours and what is assumed
    Alignment: tangent, a clothoid transition of ``TRANSITION_LENGTH`` =
    150 m (assumed: the paper's Fig. 2(a) gives the measured curvature, not
    in our text; 150 m is a cant ramp of 41 mm/s at 200 km/h, inside usual
    limits), the circular curve. No track irregularities (the paper uses the
    STRIX measurement, which we do not have). Rigid track by default (the
    paper: a moving track piece; ``track="flexible"`` gives ours). Wheel-rail
    friction 0.4 (the middle of the tested 0.3-0.5), mu_a-t 0.1 or 0.3 (both
    tested). The X2000 template (``data/vehicles/x2000_power_car.toml``:
    many values assumed there).
Locations
    ``"Tfp1"``: wheelset 2 fails 25 m before the transition start (the
    location of the KTH sec. 2.2 studies), ``"Tfp2"`` 5 m and ``"Tfp3"``
    55 m after it; the vehicle starts ``SETTLE_DISTANCE`` before the failure
    and runs until its leading wheelset is ``RUN_INTO_CURVE`` into the
    circle. ``"curve"`` (the quick check): the whole vehicle starts in the
    circular curve and the journal fails at ``t_fail_s``.
Judgement
    Flange climb, per wheel, with :func:`workbench.criteria.derailment_flags`
    (freight paper sec. 4.2.2: the rise and the lateral displacement "taken
    into account simultaneously"): the wheel's rise reaches the S1002 flange
    height (28 mm, ``criteria.limits``: the flange tip at the railhead) while
    its wheelset is displaced TOWARD that wheel's rail by more than the
    flangeway play (the flange bears on that rail; 6.7 mm for S1002 on 60E1
    1:30 at 1435/1360 mm, ``ContactGeometry.flangeway_play``). The freight
    paper's 54 mm (LM tread) cannot be used: it lies beyond the +-30 mm shift
    range of build_vehicle's contact table. A wheel that rises with its
    wheelset pushed the other way is an unloaded wheel lifted off its tread
    (it falls back), not a climb: reported in ``max_rise_<wheel>_m`` only.
    A wheelset displaced toward a rail by more than 30 mm (``OFF_RAIL``, the
    end of the contact table, where the flange tip is at the railhead) is
    off that rail too (the freight paper's "lateral" reading, with the limit
    where our geometry ends): beyond the table the clamped geometry holds the
    rise near 28 mm while the wheelset runs off sideways.
    "The leading wheelset derails toward the low rail": the low (right)
    wheel of wheelset 1 meets either condition during the run (``wheel`` is
    the first wheel that does, which may be the failed wheelset's high wheel).

References
----------
Brabie and Andersson (2009), Proc. IMechE F 223, sec. 2.1 (Table 1, Figs 2-3), sec. 2.2.1 (Tfp1).
"""

from __future__ import annotations

import math
import time

import numpy as np

from .. import params as _p
from ..contact.geometry import ContactGeometry
from ..criteria import derailment_flags
from ..criteria.limits import LIMITS
from ..failures import AxleJournalFailure
from ..solve import run
from ..solve.run import DivergenceError
from ..track import Alignment, Curve, RailSetup, Tangent, Transition
from ..vehicle import load_vehicle
from ..vehicle.assemble import build_vehicle
from ..vehicle.names import vehicle_channels
from ..vehicle.placement import TABLE_SHIFT
from ..vehicle.setup import RunSetup
from .scenarios import ParameterSpec, Scenario, ScenarioResult, register

#: KTH Table 1 (Tierp): signed radius [m] (right-hand curve: the failed left wheel is the high one)
RADIUS = -1805.0
#: KTH Table 1: cant D = 110 mm, raising the left rail (negative in the alignment convention) [m]
CANT = -0.110
#: KTH Table 1: 200 km/h [m/s]
SPEED = 200.0 / 3.6
#: assumed transition length [m] (see the module docstring)
TRANSITION_LENGTH = 150.0
#: tangent before the transition [m]: room for the vehicle before Tfp1
LEAD_IN = 100.0
#: KTH sec. 2.1.1: failure locations relative to the transition start [m]
LOCATIONS = {"Tfp1": -25.0, "Tfp2": 5.0, "Tfp3": 55.0}
#: run from this distance before the failure [m] (0.18 s at 200 km/h: the static start settles in ~0.1 s)
SETTLE_DISTANCE = 10.0
#: run until the leading wheelset is this far into the circular curve [m] (paper: derailment within a few m)
RUN_INTO_CURVE = 60.0
#: lateral displacement toward a rail [m] beyond which the wheelset is off it: the edge of build_vehicle's
#: contact table (TABLE_SHIFT), where the S1002 flange tip is at the railhead; the geometry ends there
OFF_RAIL = TABLE_SHIFT[1]
#: the derailment rule's flange height [m]: S1002
FLANGE_HEIGHT = LIMITS["s1002_flange_height"].value
VEHICLE = "x2000_power_car"
#: KTH sec. 2.1.1: UIC 60 rails inclined 1:30 (60E1, the same head, is the rail profile used)
RAIL_INCLINATION = "1:30"
LOW_SIDE = "right"   # the low rail of the right-hand curve


def tierp_alignment(transition_length: float = TRANSITION_LENGTH, curve_length: float = 1000.0) -> Alignment:
    """Tangent (LEAD_IN), clothoid transition, circular curve R 1805 m with 110 mm cant (right-hand)."""
    transition = Transition.between_radii(_p.positive("transition_length", transition_length, "m"), math.inf,
                                          RADIUS, 0.0, CANT)
    curve = Curve(_p.positive("curve_length", curve_length, "m"), RADIUS, CANT)
    return Alignment([Tangent(LEAD_IN), transition, curve], rails=RailSetup(gauge=1.435, inclination=RAIL_INCLINATION))


def run_tierp(play_vertical_m: float, play_longitudinal_m: float = 0.05, *, mu: float = 0.4, mu_at: float = 0.1,
              location: str = "Tfp1", t_fail_s: float = 0.1, t_end_s: float | None = None,
              track: str = "rigid", output_rate_hz: float = 200.0, transition_length: float = TRANSITION_LENGTH):
    """One AJF run on the Tierp curve; returns (summary dict, channels DataFrame).

    Parameters
    ----------
    play_vertical_m, play_longitudinal_m : float
        Plays dz_t, dx_t [m] of the failed side's axle-tube restriction (KTH: plausible 40-60, 40-50 mm).
    mu, mu_at : float
        Wheel-rail and axle-tube friction [-].
    location : {"Tfp1", "Tfp2", "Tfp3", "curve"}
        Failure location (module docstring).
    t_fail_s : float
        Failure time [s] for ``location="curve"``.
    t_end_s : float, optional
        End time [s]; default: the leading wheelset RUN_INTO_CURVE into the circle (``"curve"``: 1.0 s).
    track : {"rigid", "flexible"}
    output_rate_hz : float

    Returns
    -------
    summary : dict
        ``derailed`` (bool: some wheel), ``leading_toward_low_rail`` (the low wheel of wheelset 1
        derailed), ``derailed_<wheel>``, ``wheel`` (first derailed wheel id or ""), ``time_s``,
        ``position_m`` (vehicle centre), ``lateral_m`` (that wheelset's lateral displacement then),
        ``max_rise_<wheel>_m``, ``min_lateral_1_m``, ``diverged`` (bool), ``wall_time_s``.
    channels : pandas.DataFrame
        The run's channels with the criteria names (:func:`vehicle_channels`).
    """
    _p.choice("location", location, tuple(LOCATIONS) + ("curve",))
    tpl = load_vehicle(VEHICLE)
    al = tierp_alignment(transition_length)
    geo = tpl.geometry
    a, w = geo.semi_bogie_centre_distance, geo.semi_wheelbase
    s_circle = LEAD_IN + transition_length
    if location == "curve":
        s0 = s_circle + 20.0 + a + w
        failure = dict(at_time=_p.non_negative("t_fail_s", t_fail_s, "s"))
        t_end = 1.0 if t_end_s is None else t_end_s
    else:
        s_fail = LEAD_IN + LOCATIONS[location]          # wheelset 2 (at a - w ahead of the centre) fails here
        s0 = s_fail - SETTLE_DISTANCE - (a - w)
        failure = dict(at_s=s_fail)
        t_end = (s_circle + RUN_INTO_CURVE - (s0 + a + w)) / SPEED if t_end_s is None else t_end_s
    builder, names = build_vehicle(tpl, al, RunSetup(speed=SPEED, friction=mu, track=track), s0=s0, build=False)
    AxleJournalFailure(axle=2, side="left", play_vertical_m=play_vertical_m, play_longitudinal_m=play_longitudinal_m,
                       mu_at=mu_at, **failure).apply(builder, names, tpl)
    system = builder.build()
    start = time.perf_counter()
    diverged = False
    try:
        ch = run(system, t_end, output_rate_hz=output_rate_hz).channels
    except DivergenceError as err:   # keep what was computed: a derailment may precede the divergence
        ch, diverged = err.channels, True
    wall = time.perf_counter() - start
    ch = vehicle_channels(ch, names)
    play = ContactGeometry(names.contact_table.setup).flangeway_play
    return judge(ch, flangeway_play_m=play, diverged=diverged, wall_time_s=wall), ch


def judge(ch, *, flangeway_play_m: float, off_rail_m: float = OFF_RAIL, diverged: bool = False,
          wall_time_s: float = float("nan")) -> dict:
    """Derailment summary of a Tierp run's channels (module docstring, "Judgement").

    A wheel is derailed at the first sample where its rise reaches the S1002 flange height while its wheelset
    is displaced toward that wheel's rail by more than the flangeway play ``flangeway_play_m`` [m] (a flange
    climb), or where that displacement exceeds ``off_rail_m`` [m] (off the rail);
    :func:`workbench.criteria.derailment_flags` on the signed displacement.
    """
    t = ch["time_s"].to_numpy()
    out = {"derailed": False, "wheel": "", "time_s": float("nan"), "position_m": float("nan"),
           "lateral_m": float("nan"), "leading_toward_low_rail": False, "diverged": bool(diverged),
           "wall_time_s": float(wall_time_s)}
    first = None
    for k in range(1, 5):
        y = ch[f"wheelset_{k}_lateral_m"].to_numpy()
        for sid, toward in (("1", np.maximum(y, 0.0)), ("2", np.minimum(y, 0.0))):   # left: y > 0, right: y < 0
            wid = f"{k}{sid}"
            z = ch[f"wheel_{wid}_rise_m"].to_numpy()
            out[f"max_rise_{wid}_m"] = float(z.max())
            climb = derailment_flags(z, toward, flange_height_m=FLANGE_HEIGHT, lateral_limit_m=flangeway_play_m)
            off = derailment_flags(None, toward, lateral_limit_m=off_rail_m, rule="lateral")
            hit = np.flatnonzero(climb | off)
            out[f"derailed_{wid}"] = bool(hit.size)
            if hit.size and (first is None or hit[0] < first[0]):
                first = (int(hit[0]), wid)
    if first is not None:
        i, wid = first
        lat = float(ch[f"wheelset_{wid[0]}_lateral_m"].iloc[i])
        out.update(derailed=True, wheel=wid, time_s=float(t[i]), position_m=float(ch["position_m"].iloc[i]),
                   lateral_m=lat)
    out["leading_toward_low_rail"] = out["derailed_1" + ("2" if LOW_SIDE == "right" else "1")]
    out["min_lateral_1_m"] = float(ch["wheelset_1_lateral_m"].min())
    return out


def _scenario_run(params) -> ScenarioResult:
    summary, _ch = run_tierp(params["play_vertical_m"], params["play_longitudinal_m"], mu=params["mu"],
                             mu_at=params["mu_at"], location=params["location"], track=params["track"])
    keep = ("derailed", "leading_toward_low_rail", "wheel", "time_s", "position_m", "lateral_m", "diverged",
            "min_lateral_1_m", "max_rise_12_m", "max_rise_21_m")
    # None: not applicable (the time of a derailment that did not happen), unlike a computed NaN
    return ScenarioResult({k: (None if isinstance(summary[k], float) and math.isnan(summary[k]) else summary[k])
                           for k in keep})


#: the study's scenario (``workbench run x2000_guidance``): the Tierp check, e.g. a Bisection over play_vertical_m
X2000_GUIDANCE = register(Scenario("x2000_guidance", {
    "play_vertical_m": ParameterSpec(0.05, "m", low=0.0, high=0.2, doc="dz_t, KTH sec. 2.1.1 (plausible 40-60 mm)"),
    "play_longitudinal_m": ParameterSpec(0.05, "m", low=0.0, high=0.2, doc="dx_t (plausible 40-50 mm)"),
    "mu": ParameterSpec(0.4, "-", low=0.0, high=1.0, doc="wheel-rail friction (Tierp: 0.3-0.5 tested)"),
    "mu_at": ParameterSpec(0.1, "-", low=0.0, high=1.0, doc="axle-tube friction (0.1, 0.3 tested)"),
    "location": ParameterSpec("Tfp1", "", kind="str", choices=tuple(LOCATIONS) + ("curve",), doc="failure location"),
    "track": ParameterSpec("rigid", "", kind="str", choices=("rigid", "flexible"), doc="track model"),
}, _scenario_run, doc="AJF of an X2000 power car on the Tierp curve (KTH sec. 2.1)", metrics={
    "derailed": "[-] some wheel climbed its rail or ran off it (judge())", "leading_toward_low_rail":
    "[-] wheelset 1 derailed over the low rail", "wheel": "[-] first derailed wheel id", "time_s": "[s] when",
    "position_m": "[m] vehicle centre then", "lateral_m": "[m] that wheelset's lateral displacement then",
    "diverged": "[-] the run stopped early", "min_lateral_1_m": "[m] wheelset 1", "max_rise_12_m": "[m]",
    "max_rise_21_m": "[m]"}))


def play_thresholds(play_longitudinal_m: float = 0.05, *, mu: float = 0.4, mu_at: float = 0.1,
                    location: str = "Tfp1", grid=None, tol: float = 1e-3, track: str = "rigid", log=None) -> dict:
    """Vertical plays [m] at which "the leading wheelset derails toward the low rail" changes, to ``tol``.

    A coarse scan over ``grid`` (default 10 to 120 mm in 10 mm steps, the KTH range 10-100 mm and beyond),
    then a bisection of every interval where the outcome differs at its ends (the outcome need not flip
    only once: a very loose restriction lets the low wheel hang in the air instead of climbing).

    Returns
    -------
    dict
        ``scan``: [(play [m], outcome)], ``flips``: [(play_low [m], play_high [m], outcome at play_low)]
        brackets no wider than ``tol``, ``runs``: number of runs, ``wall_time_s``.
    """
    grid = np.round(np.arange(0.01, 0.1201, 0.01), 6) if grid is None else np.asarray(grid, dtype=float)
    tol = _p.positive("tol", tol, "m")
    start = time.perf_counter()
    runs = 0

    def outcome(dz):
        nonlocal runs
        runs += 1
        s, _ch = run_tierp(float(dz), play_longitudinal_m, mu=mu, mu_at=mu_at, location=location, track=track)
        if log is not None:
            log(f"dz = {1e3 * dz:.2f} mm: leading toward low rail {s['leading_toward_low_rail']}, first "
                f"{s['wheel'] or '-'}, max rise 12 {1e3 * s['max_rise_12_m']:.1f} mm, min lateral 1 "
                f"{1e3 * s['min_lateral_1_m']:.1f} mm")
        return bool(s["leading_toward_low_rail"])

    scan = [(float(dz), outcome(dz)) for dz in grid]
    flips = []
    for (lo, o_lo), (hi, o_hi) in zip(scan[:-1], scan[1:]):
        if o_lo == o_hi:
            continue
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            if outcome(mid) == o_lo:
                lo = mid
            else:
                hi = mid
        flips.append((lo, hi, o_lo))
    return {"scan": scan, "flips": flips, "runs": runs, "wall_time_s": time.perf_counter() - start}
