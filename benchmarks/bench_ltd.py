"""Wall time of the freight study's longitudinal run: 107 vehicles, 80 s simulated, on one core.

The scenario is ``data/freight_3pack_braking/`` (2 x SS4 + 105 empty C80, 60 %
dynamic braking from 73 km/h), integrated by the default linearly implicit ROS2
loop at the step :func:`workbench.ltd.stable_time_step` chooses. Reported:

* compile (or cache load) + first run of a 0.1 s case in this process, separately;
* the median (and min / max) of ``--repeat`` full runs, each ``workbench.studies.freight_3pack_braking.run()``
  from the loaded scenario (flattening, the compiled loop, building the DataFrame);
* the compiled loop alone (``_run``) for the same case;
* optionally (``--rk4``) the explicit RK4 reference at its stability step.

No timing is asserted; the target from issue 6 is < 1 s for the full run.

    NUMBA_CACHE_DIR=.cache/numba python benchmarks/bench_ltd.py [--repeat 7] [--rk4]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np


def _cpu() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--rk4", action="store_true", help="also time the explicit RK4 reference (slow)")
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")

    t0 = time.perf_counter()
    from workbench.ltd import integrate, load_scenario
    from workbench.studies import freight_3pack_braking as freight
    t_import = time.perf_counter() - t0
    sc = load_scenario("freight_3pack_braking")

    t0 = time.perf_counter()
    freight.run(sc, duration=0.1)
    t_compile = time.perf_counter() - t0

    walls = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        res = freight.run(sc)
        walls.append(time.perf_counter() - t0)

    flat = integrate.flatten(sc.train, sc.route, sc.controls, sc.head_position)
    n = sc.train.n
    every = int(round(sc.output_interval / res.dt_s))
    n_steps = int(round(sc.duration / res.dt_s))
    loops = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        integrate._run(flat, np.zeros(n), np.full(n, sc.initial_speed), res.dt_s, n_steps, every, False, 0)
        loops.append(time.perf_counter() - t0)

    print(f"machine: {platform.machine()}, {_cpu()}, {os.cpu_count()} logical cores (one used), "
          f"Python {platform.python_version()}, numba {__import__('numba').__version__}")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average (1 min) at the end: {load:.2f}  (other processes share the cores when > 0)")
    print(f"case: {sc.train.describe()}, {sc.duration:g} s simulated, dt = {res.dt_s * 1e3:.3f} ms "
          f"({n_steps} steps, {res.method}), output every {sc.output_interval:g} s")
    print(f"import: {t_import:.2f} s; compile or cache load + first 0.1 s run: {t_compile:.2f} s (excluded below)")
    print(f"full run  (freight.run):  median {statistics.median(walls):.3f} s  min {min(walls):.3f}  max {max(walls):.3f}"
          f"  over {args.repeat} repeats  (target < 1 s)")
    print(f"loop only (_run):         median {statistics.median(loops):.3f} s  "
          f"= {statistics.median(loops) / n_steps * 1e6:.2f} us per step")
    if args.rk4:
        t0 = time.perf_counter()
        r = integrate.simulate(sc.train, sc.route, sc.controls, initial_speed=sc.initial_speed, duration=sc.duration,
                               output_interval=sc.output_interval, force_bound=sc.force_bound, method="rk4")
        print(f"rk4 reference: {time.perf_counter() - t0:.2f} s at dt = {r.dt_s * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
