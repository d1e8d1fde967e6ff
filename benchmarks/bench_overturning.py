"""Wall time of the overturning_guard_rail scenario (workbench/studies/overturning_guard_rail.py): one case per set-up.

Each set-up is run twice in this process; the first run includes the compile (or cache load), the
second is reported as the steady cost. Prints one JSON line per set-up: wall time of build + run [s],
real-time factor (integration wall time / simulated time), with the machine.

    python benchmarks/bench_overturning.py [--duration 4] [--five-cars]
"""

from __future__ import annotations

import argparse
import json
import time

from workbench.studies import overturning_guard_rail as ov

from _timing import describe


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=4.0, help="simulated time per case [s]")
    ap.add_argument("--five-cars", action="store_true", help="also the five-car train (about 5x one car)")
    args = ap.parse_args()
    setups = [dict(n_cars=1, track="rigid"), dict(n_cars=1, track="flexible"),
              dict(n_cars=1, track="flexible", guard_rail=True)]
    if args.five_cars:
        setups.append(dict(n_cars=5, track="flexible"))
    for s in setups:
        walls = []
        for _ in range(2):
            t0 = time.perf_counter()
            r = ov.OVERTURNING_GUARD_RAIL(**s, speed_kmh=110.0, duration_s=args.duration, stop_at_derailment=False)
            walls.append(time.perf_counter() - t0)
        print(json.dumps({"setup": s, "duration_s": args.duration, "first_wall_s": round(walls[0], 2),
                          "wall_s": round(walls[1], 2), "real_time_factor": round(r.summary["real_time_factor"], 3),
                          "machine": describe()}), flush=True)


if __name__ == "__main__":
    main()
