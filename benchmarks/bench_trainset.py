"""Time two ETR500 vehicles against one vehicle of the same scenario on the engine (issue 6, Speed).

Cases, both from ``data/trainsets/etr500_pair.toml`` built by
:func:`workbench.vehicle.trainset.build_trainset` on a 5450 m left curve (the
containment paper's curve, no cant) at 30 m/s:

* ``pair``: locomotive + trailer, one gap (screw coupler, two buffer pairs with their internal states);
* ``single``: the locomotive alone (``single_vehicle=0``), same placement and speed.

A 0.2 s warm-up run compiles (or loads from ``NUMBA_CACHE_DIR``) every kernel first, so the figures exclude
compile time. Default DOPRI5 settings (environment.md, "Integrator tolerances"), channels at ``--output-rate``. Reported per case,
medians over ``--repeat`` runs: wall time of ``run`` (``RunResult.wall_time_s``), wall per simulated
second, RHS evaluations and steps, wall per RHS inside the run, the time of one bare RHS evaluation at the
initial state (compiled loop); then the pair / single ratios. One core (serial compiled engine).

No assertion: speed is reported, not tested.

    python benchmarks/bench_trainset.py [--repeat 5] [--t-end 5] [--output-rate 1000]
"""

from __future__ import annotations

import argparse
import time


from workbench.track import Alignment, Curve
from workbench.vehicle.trainset import build_trainset

from _timing import bare_rhs_us, describe, median_runs

TRAINSET = "etr500_pair"
SPEED = 30.0      # [m/s]
RADIUS = 5450.0   # [m]
RHS_CALLS = 20_000


def _measure(system, t_end, rate, repeat):
    m = median_runs(system, t_end, repeat, rate)
    return {**m, "per_s": m["wall_s"] / t_end, "bare_us": bare_rhs_us(system, repeat, RHS_CALLS)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--t-end", type=float, default=5.0, help="simulated time per run [s]")
    ap.add_argument("--output-rate", type=float, default=1000.0, help="channel sampling rate [Hz]")
    args = ap.parse_args()
    print(describe())
    track = Alignment([Curve(SPEED * args.t_end + 500.0, RADIUS)])
    t0 = time.perf_counter()
    pair, _ = build_trainset(TRAINSET, track, s0=150.0, speed=SPEED)
    single, _ = build_trainset(TRAINSET, track, s0=150.0, speed=SPEED, single_vehicle=0)
    print(f"built in {time.perf_counter() - t0:.1f} s; pair: {pair.n_bodies} bodies, {len(pair.elements)} elements, "
          f"{pair.arrays.n_state} states; single: {single.n_bodies} bodies, {len(single.elements)} elements, "
          f"{single.arrays.n_state} states")
    out = {}
    for name, system in (("pair", pair), ("single", single)):
        m = out[name] = _measure(system, args.t_end, args.output_rate, args.repeat)
        print(f"\n[{name}] {args.t_end:g} s simulated at {SPEED:g} m/s on R {RADIUS:g} m")
        print(f"  wall time            {m['wall_s']:8.3f} s   (runs: {', '.join(f'{w:.3f}' for w in m['walls_s'])})")
        print(f"  wall per simulated s {m['per_s']:8.4f} s")
        print(f"  RHS evaluations      {m['n_rhs']:8d}     steps {m['n_steps']}")
        print(f"  wall per RHS         {m['per_rhs_us']:8.2f} us  (inside the run)")
        print(f"  bare RHS             {m['bare_us']:8.2f} us  (compiled loop at the initial state)")
    p, s = out["pair"], out["single"]
    print(f"\nratio pair / single: wall per simulated s {p['per_s'] / s['per_s']:.2f}, "
          f"per RHS in the run {p['per_rhs_us'] / s['per_rhs_us']:.2f}, bare RHS {p['bare_us'] / s['bare_us']:.2f}, "
          f"steps {p['n_steps'] / s['n_steps']:.2f}")


if __name__ == "__main__":
    main()
