"""What the default integrator settings cost and change: today's defaults against the earlier tight ones.

The earlier defaults were DOPRI5 at rtol 1e-6, atol 1e-8 for every state, with every step landing on the
next 1 kHz output sample. The defaults now (``workbench.solve.run.DEFAULT_*``): steps set by accuracy
alone, channels from the continuous extension (each sample evaluated once), rtol 1e-4 (positions by their
absolute tolerance alone), atol 1e-9 m on positions and 1e-6 on the other kinds. The reference runs set
the engine's module defaults to the earlier values, so every study function below runs unchanged.

Cases (what an analysis reads, compared between the two settings):

* ``vehicle``: the Australian passenger car on an R 600 m curve at 30 m/s, ``--t-end`` s: largest change
  of the wheel loads Q and lateral forces Y (relative to the largest |Q|, |Y|), of Y/Q and of the rise;
  steps, RHS evaluations and CPU time per simulated second;
* ``overturning``: the overturning study, one car on flexible track, at the speeds of ``--speeds``:
  derailed or not, the derailment time, the least low-rail wheel load and the largest Y/Q;
* ``tierp``: the X2000 axle-journal failure on the Tierp curve at the vertical plays of ``--plays``:
  derailed or not, the first derailed wheel, its time and lateral displacement, the largest rise.

    python benchmarks/bench_integrator_settings.py [--cases vehicle,overturning,tierp] [--t-end 10]
"""

from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

from _timing import describe

OLD = {"DEFAULT_RTOL": 1e-6, "DEFAULT_ATOL": 1e-8, "DEFAULT_SAMPLING": "landing"}
#: [Hz] channels of the Tierp runs here: the judge takes the first sample that meets the criterion, so the
#: derailment time is resolved to 0.5 ms (the study's 200 Hz would quantize it to 5 ms, 0.2 % at 2.3 s)
TIERP_RATE_HZ = 2000.0


class settings:
    """Context: the engine's run() defaults set to ``values`` (module globals of workbench.solve.run)."""

    def __init__(self, values: dict):
        import workbench.solve  # noqa: F401

        self.module = sys.modules["workbench.solve.run"]
        self.values = values

    def __enter__(self):
        self.saved = {k: getattr(self.module, k) for k in self.values}
        for k, v in self.values.items():
            setattr(self.module, k, v if not isinstance(v, float) else
                    {kind: v for kind in self.module.STATE_KINDS})
        return self

    def __exit__(self, *exc):
        for k, v in self.saved.items():
            setattr(self.module, k, v)


def vehicle(t_end: float) -> None:
    from workbench.solve import run
    from workbench.track import Alignment, Curve, Tangent, Transition
    from workbench.vehicle import load_vehicle
    from workbench.vehicle.assemble import build_vehicle

    tpl = load_vehicle("australian_passenger_car")
    track = Alignment([Tangent(30.0), Transition.between_radii(40.0, math.inf, 600.0, 0.0, 0.10),
                       Curve(30.0 * t_end + 500.0, 600.0, 0.10)])
    system = build_vehicle(tpl, track, s0=109.0, speed=30.0)[0]
    run(system, 0.1)
    cols = {q: [c for c in system.channel_names if c.endswith(q)] for q in ("_Q_N", "_Y_N", "_rise_m")}
    out = {}
    for name, values in (("earlier", OLD), ("now", {})):
        with settings(values):
            t0 = time.process_time()
            r = run(system, t_end)
            cpu = time.process_time() - t0
        out[name] = (r, cpu)
    ref, now = out["earlier"][0].channels, out["now"][0].channels
    Q, Y, Z = (ref[cols[k]].to_numpy() for k in cols)
    q, y, z = (now[cols[k]].to_numpy() for k in cols)
    print(f"\nvehicle on R 600 m, 30 m/s, {t_end:g} s, 1 kHz channels")
    for name, (r, cpu) in out.items():
        print(f"  {name:8s} steps {r.n_steps:7d}  rhs {r.n_rhs:7d}  rejected {r.summary['n_rejected']:5d}  "
              f"CPU s per simulated s {cpu / t_end:.3f}")
    print(f"  largest change, now vs earlier: Q {np.abs(q - Q).max() / np.abs(Q).max():.1e} of max |Q|, "
          f"Y {np.abs(y - Y).max() / np.abs(Y).max():.1e} of max |Y|, Y/Q {np.abs(y / q - Y / Q).max():.1e}, "
          f"rise {np.abs(z - Z).max():.1e} m")


def overturning(speeds) -> None:
    from workbench.studies import overturning_guard_rail as ov

    print("\noverturning study, one car, flexible track (derailed, time [s], min low-rail Q [N], max |Y/Q|)")
    for v in speeds:
        row = []
        for values in (OLD, {}):
            with settings(values):
                p = ov.OVERTURNING_GUARD_RAIL.defaults()
                p.update(speed_kmh=v, n_cars=1, track="flexible")
                s = ov.run(p).summary
            row.append(s)
        a, b = row
        dt = (b["derailed_time_s"] - a["derailed_time_s"]) if a["derailed"] and b["derailed"] else float("nan")
        print(f"  {v:6.1f} km/h  earlier: {a['derailed']!s:5} {a['derailed_time_s'] or float('nan'):7.4f} "
              f"{a['min_Q_low_rail_N']:9.0f} {a['max_abs_Y_over_Q']:.4f}   now: {b['derailed']!s:5} "
              f"{b['derailed_time_s'] or float('nan'):7.4f} {b['min_Q_low_rail_N']:9.0f} "
              f"{b['max_abs_Y_over_Q']:.4f}   time change {dt * 1e3:+.2f} ms")


def tierp(plays) -> None:
    from workbench.studies import x2000_guidance as x

    print(f"\nTierp axle-journal failure, channels at {TIERP_RATE_HZ:g} Hz (derailed, wheel, time [s], lateral [m], "
          "max rise 12 [m])")
    for dz in plays:
        row = []
        for values in (OLD, {}):
            with settings(values):
                row.append(x.run_tierp(dz, output_rate_hz=TIERP_RATE_HZ)[0])
        a, b = row
        print(f"  dz {dz * 1e3:5.1f} mm  earlier: {a['derailed']!s:5} {a['wheel']:>2} {a['time_s']:7.4f} "
              f"{a['lateral_m']:8.5f} {a['max_rise_12_m']:.5f}   now: {b['derailed']!s:5} {b['wheel']:>2} "
              f"{b['time_s']:7.4f} {b['lateral_m']:8.5f} {b['max_rise_12_m']:.5f}   "
              f"time change {(b['time_s'] - a['time_s']) * 1e3:+.2f} ms")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="vehicle,overturning,tierp")
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--speeds", default="110,117,118,118.5,119,121")
    ap.add_argument("--plays", default="0.03,0.05,0.08")
    args = ap.parse_args()
    print(describe())
    cases = args.cases.split(",")
    if "vehicle" in cases:
        vehicle(args.t_end)
    if "overturning" in cases:
        overturning([float(v) for v in args.speeds.split(",")])
    if "tierp" in cases:
        tierp([float(v) for v in args.plays.split(",")])


if __name__ == "__main__":
    main()
