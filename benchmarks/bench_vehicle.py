"""Time one conventional vehicle on the engine: 20 s simulated on a curve and on tangent track (issue 4, Speed).

The vehicle is the Australian passenger car (``load_vehicle("australian_passenger_car")``: carbody, two
bogies, four wheelsets, the wheel-rail element on its 2-D contact table) built by
:func:`workbench.vehicle.assemble.build_vehicle`, run with the default DOPRI5 settings (environment.md,
"Integrator tolerances") and channels at 1 kHz (``--output-rate``; from the continuous extension, so the
sampling interval does not cap the step). Cases:

* ``curve``: R 600 m, cant 0.10 m, 30 m/s, the vehicle in the circular curve from the start (the first
  steady-curving case of tests/vehicle/test_engine_checks.py);
* ``tangent``: straight track, 30 m/s, from the static position.

A 0.2 s warm-up run compiles (or loads from ``NUMBA_CACHE_DIR``) every kernel first, so the figures exclude
compile time. Reported per case, medians over ``--repeat`` runs: wall time of ``run`` (the compiled
integration only: ``RunResult.wall_time_s``), the real-time factor wall / simulated, the number of
right-hand-side evaluations and steps, the mean step, the wall time per RHS inside the run (integrator
overhead and output included), and the time of one bare RHS evaluation at the initial state (compiled loop,
no integrator). One core: the engine is serial compiled code (no Numba parallelism).

No assertion: speed is reported, not tested.

    python benchmarks/bench_vehicle.py [--repeat 3] [--t-end 20] [--output-rate 1000]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

from workbench.solve import run
from workbench.track import Alignment, Curve, RailSetup, Tangent, Transition
from workbench.vehicle import load_vehicle
from workbench.vehicle.assemble import build_vehicle

from _timing import bare_rhs_us, describe

TEMPLATE = "australian_passenger_car"
SPEED = 30.0      # [m/s]
RADIUS = 600.0    # [m]
CANT = 0.10       # [m]
RHS_CALLS = 20_000


def _systems(t_end: float):
    """(name, System) of the two cases, long enough for t_end at SPEED."""
    tpl = load_vehicle(TEMPLATE)
    length = SPEED * t_end + 500.0
    curve = Alignment([Tangent(30.0), Transition.between_radii(40.0, math.inf, RADIUS, 0.0, CANT),
                       Curve(length, RADIUS, CANT)])
    tangent = Alignment([Tangent(length)], rails=RailSetup(gauge=tpl.geometry.track_gauge))
    return [("curve", build_vehicle(tpl, curve, s0=109.0, speed=SPEED)[0]),     # whole vehicle in the curve
            ("tangent", build_vehicle(tpl, tangent, s0=50.0, speed=SPEED)[0])]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--t-end", type=float, default=20.0, help="simulated time per run [s]")
    ap.add_argument("--output-rate", type=float, default=1000.0, help="channel sampling rate [Hz]")
    args = ap.parse_args()
    print(describe())
    t0 = time.perf_counter()
    cases = _systems(args.t_end)
    print(f"vehicle {TEMPLATE!r}: {cases[0][1].n_bodies} bodies, {len(cases[0][1].elements)} force elements, "
          f"{cases[0][1].arrays.n_state} states; both systems built in {time.perf_counter() - t0:.1f} s")
    for name, system in cases:
        t0 = time.perf_counter()
        run(system, 0.2, output_rate_hz=args.output_rate)
        warm = time.perf_counter() - t0
        walls, rhs_counts, steps, rejected = [], [], [], []
        for _ in range(args.repeat):
            res = run(system, args.t_end, output_rate_hz=args.output_rate)
            walls.append(res.wall_time_s)
            rhs_counts.append(res.n_rhs)
            steps.append(res.n_steps)
            rejected.append(res.summary["n_rejected"])
        wall = statistics.median(walls)
        n_rhs = int(statistics.median(rhs_counts))
        n_steps = int(statistics.median(steps))
        bare = bare_rhs_us(system, args.repeat, RHS_CALLS) * 1e3   # [ns]
        print(f"\n[{name}] {args.t_end:g} s simulated at {SPEED:g} m/s"
              + (f", R {RADIUS:g} m, cant {CANT:g} m" if name == "curve" else "")
              + f" (warm-up 0.2 s run incl. compile/cache load: {warm:.1f} s)")
        print(f"  wall time          {wall:8.3f} s   (runs: {', '.join(f'{w:.3f}' for w in walls)})")
        print(f"  real-time factor   {wall / args.t_end:8.4f}     (wall / simulated; target < 0.2)")
        print(f"  RHS evaluations    {n_rhs:8d}     steps {n_steps} (rejected {int(statistics.median(rejected))}), "
              f"mean step {args.t_end / max(n_steps, 1) * 1e6:.0f} us")
        print(f"  wall per RHS       {wall / n_rhs * 1e6:8.2f} us  (inside the run: integrator and "
              f"{args.output_rate:g} Hz output included)")
        print(f"  bare RHS           {bare / 1e3:8.2f} us  (compiled loop at the initial state)")


if __name__ == "__main__":
    main()
