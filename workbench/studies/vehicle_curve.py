"""Study ``vehicle_curve``: one conventional vehicle from tangent track through a transition into a curve.

Track: 50 m tangent, a clothoid transition of ``transition_m`` with linear cant,
then the circular curve (radius ``radius_m``, cant ``cant_m``, left-hand; a
negative radius bends right). The vehicle starts at rest on its static
position on the tangent (centre at s = 30 m) at ``speed_kmh`` and runs for
``duration_s``. Summary: maxima of named channels (units in the names), the
derailed flag of :func:`workbench.criteria.derailed` (rule ``rise``: wheel rise
above the flange height 28 mm of S1002) with its time and wheel, the largest
|Y/Q|, and the wall time. Channels: the run's, with the criteria names.

Run-time note: near the flange root the contact point can sweep quickly
across the contact table; the tables continue every candidate across cells so
forces stay continuous (workbench/contact/geometry.py). With that, the default
case runs 4 s in about 1 s of wall time with |Y/Q| <= 0.25.
"""

from __future__ import annotations

import time

from ..criteria import derailed
from ..params import ParameterError
from ..solve import run as run_system
from ..track import Alignment, Curve, RailSetup, Tangent, Transition
from ..vehicle.assemble import build_vehicle, vehicle_channels
from ..vehicle.setup import RunSetup
from ..vehicle.templates import load_vehicle
from .scenarios import ParameterSpec, Scenario, ScenarioResult, register

#: flange height of S1002 [m] (criteria layer: "flange heights 28 mm S1002"), the rise limit of the summary
FLANGE_HEIGHT = 0.028

PARAMETERS = {
    "vehicle": ParameterSpec("australian_passenger_car", "", kind="str", doc="vehicle template (data/vehicles)"),
    "radius_m": ParameterSpec(600.0, "m", doc="curve radius, + left (|R| >= 100 m)"),
    "cant_m": ParameterSpec(0.1, "m", low=-0.2, high=0.2, doc="cant h, > 0 raises the right rail"),
    "transition_m": ParameterSpec(60.0, "m", low=1.0, high=1000.0, doc="clothoid length"),
    "speed_kmh": ParameterSpec(100.0, "km/h", low=1.0, high=400.0, doc="running speed"),
    "duration_s": ParameterSpec(6.0, "s", low=0.01, high=600.0, doc="simulated time"),
    "friction": ParameterSpec(0.3, "-", low=0.0, high=1.0, doc="wheel-rail friction, both wheels"),
    "track": ParameterSpec("rigid", "", kind="str", choices=("rigid", "flexible"),
                           doc="track model: rigid rails, or a moving track piece per wheelset "
                               "(data/track/standard_ballasted.toml)"),
    "creep_model": ParameterSpec("polach", "", kind="str",
                                 choices=("polach", "kalker_linear", "shen_hedrick_elkins", "fastsim"),
                                 doc="creep force law"),
}

_WHEELS = [f"{k}{s}" for k in range(1, 5) for s in (1, 2)]
METRICS = {
    "max_abs_Y_N": "[N] largest |Y| of any wheel",
    "max_Q_N": "[N] largest wheel load",
    "min_Q_N": "[N] smallest wheel load",
    "max_abs_Y_over_Q": "[-] largest |Y/Q| (Q floored at 1 N)",
    "max_rise_m": "[m] largest wheel rise",
    "max_abs_wheelset_lateral_m": "[m] largest wheelset shift",
    "derailed": "[-] wheel rise >= 28 mm at any wheel",
    "derailed_time_s": "[s] first time derailed (None: not derailed)",
    "derailed_wheel": "wheel id where it derailed ('' if not)",
    "case_wall_time_s": "[s] wall time of the case (build + run)",
    "real_time_factor": "[-] integration wall time / simulated time",
}


def run(params: dict) -> ScenarioResult:
    """One case; ``params`` as in :data:`PARAMETERS`."""
    t0 = time.perf_counter()
    tpl = load_vehicle(params["vehicle"])
    R = params["radius_m"]
    if not abs(R) >= 100.0:
        raise ParameterError("radius_m", R, "|R| >= 100 m", "m")
    kappa = 1.0 / R
    h = params["cant_m"]
    L = params["transition_m"]
    V = params["speed_kmh"] / 3.6
    track = Alignment([Tangent(50.0), Transition(L, 0.0, kappa, 0.0, h),
                       Curve(max(100.0, V * params["duration_s"] + 100.0), R, h)],
                      rails=RailSetup(gauge=tpl.geometry.track_gauge))
    setup = RunSetup(speed=V, track=params["track"], friction=params["friction"], creep_model=params["creep_model"])
    system, names = build_vehicle(tpl, track, setup, s0=30.0)
    res = run_system(system, params["duration_s"], output_rate_hz=200.0)
    ch = vehicle_channels(res.channels, names)
    Y = [ch[f"wheel_{w}_Y_N"].abs().max() for w in _WHEELS]
    Q = [ch[f"wheel_{w}_Q_N"] for w in _WHEELS]
    yq = [(ch[f"wheel_{w}_Y_N"] / ch[f"wheel_{w}_Q_N"].clip(lower=1.0)).abs().max() for w in _WHEELS]
    d = derailed(ch, rule="rise", flange_height_m=FLANGE_HEIGHT)
    summary = {
        "max_abs_Y_N": float(max(Y)), "max_Q_N": float(max(q.max() for q in Q)),
        "min_Q_N": float(min(q.min() for q in Q)), "max_abs_Y_over_Q": float(max(yq)),
        "max_rise_m": float(max(ch[f"wheel_{w}_rise_m"].max() for w in _WHEELS)),
        "max_abs_wheelset_lateral_m": float(max(ch[f"wheelset_{k}_lateral_m"].abs().max() for k in range(1, 5))),
        "derailed": bool(d.derailed), "derailed_time_s": None if d.at is None else float(d.at),
        "derailed_wheel": d.wheel or "", "case_wall_time_s": time.perf_counter() - t0,
        "real_time_factor": float(res.summary["real_time_factor"]),
    }
    return ScenarioResult(summary=summary, channels=ch)


VEHICLE_CURVE = register(Scenario(
    name="vehicle_curve", parameters=PARAMETERS, run=run, metrics=METRICS,
    doc="one conventional vehicle through a transition into a curve (workbench.vehicle.assemble.build_vehicle)",
))
