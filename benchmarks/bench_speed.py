"""The speed goals of issue 14 in one script: real-time factors, peak memory, first run, with the machine.

Cases (``--cases``, comma-separated; every figure a median over ``--repeat`` runs, CPU time of this
process, ``time.process_time``: the engine is serial, so it is the time on one core and a busy second
core does not count; default settings of ``workbench.solve.run``; compile and cache load in a warm-up
run before timing):

* ``vehicle``: the Australian passenger car on the R 600 m curve of ``bench_vehicle.py`` (cant 0.10 m,
  30 m/s, the whole vehicle in the circular curve), 1 kHz channels, on rigid track and on flexible track
  (``RunSetup(track="flexible")``: a moving track piece per wheelset, data/track/standard_ballasted.toml);
  real-time factor = CPU s per simulated s (goal: <= 0.05 rigid, <= 0.1 flexible);
* ``trainset``: the 13-car ETR500 set (data/trainsets/etr500.toml) at 300 km/h on the containment
  paper's R 5450 m curve (no cant), rigid track, channels at 1 kHz and at 100 Hz (goal: <= 1);
* ``memory``: the 13-car set, ``--memory-t-end`` s at 1 kHz, in a fresh interpreter: the largest
  resident set during ``run`` above the resident set just before it, against the channel array's size
  (goal: <= 1.2x); tracemalloc's peak of the numpy allocations inside ``run`` as a second figure;
* ``first_run``: ``workbench run vehicle_curve`` (its defaults: 6 s simulated) in a fresh interpreter
  against an empty Numba cache folder (cold: every compiled function compiled), then again on that
  cache (warm); wall time of the whole command, what it printed on stderr while compiling (goal: cold
  <= 60 s with a progress line, warm <= 2 s). Wall time, so the machine's load is printed with it.

No assertion: speed is reported, not tested.

    python benchmarks/bench_speed.py [--cases vehicle,trainset,memory,first_run] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import describe

REPO = Path(__file__).resolve().parent.parent
SPEED_VEHICLE = 30.0       # [m/s]
RADIUS_VEHICLE = 600.0     # [m]
CANT_VEHICLE = 0.10        # [m]
SPEED_TRAIN = 300.0 / 3.6  # [m/s]
RADIUS_TRAIN = 5450.0      # [m]


def cpu_runs(system, t_end: float, repeat: int, rate: float) -> dict:
    """Medians of ``repeat`` runs after a 0.2 s warm-up: CPU s per simulated s, steps, RHS evaluations."""
    from workbench.solve import run

    run(system, 0.2, output_rate_hz=rate)
    cpu, steps, n_rhs = [], [], []
    for _ in range(repeat):
        t0 = time.process_time()
        res = run(system, t_end, output_rate_hz=rate)
        cpu.append((time.process_time() - t0) / t_end)
        steps.append(res.n_steps)
        n_rhs.append(res.n_rhs)
    return {"rtf": statistics.median(cpu), "runs": cpu, "steps": int(statistics.median(steps)),
            "n_rhs": int(statistics.median(n_rhs))}


def _line(name: str, m: dict, t_end: float, goal: float) -> str:
    return (f"  {name:28s} real-time factor {m['rtf']:7.4f}  (goal <= {goal:g}; runs "
            f"{', '.join(f'{r:.4f}' for r in m['runs'])})  steps/s {m['steps'] / t_end:7.0f}  "
            f"RHS/s {m['n_rhs'] / t_end:7.0f}  CPU per RHS {m['rtf'] * t_end / max(m['n_rhs'], 1) * 1e6:5.2f} us")


def vehicle(args) -> None:
    from workbench.track import Alignment, Curve, Tangent, Transition
    from workbench.vehicle import load_vehicle
    from workbench.vehicle.assemble import build_vehicle
    from workbench.vehicle.setup import RunSetup

    tpl = load_vehicle("australian_passenger_car")
    length = SPEED_VEHICLE * args.t_end + 500.0
    track = Alignment([Tangent(30.0), Transition.between_radii(40.0, math.inf, RADIUS_VEHICLE, 0.0, CANT_VEHICLE),
                       Curve(length, RADIUS_VEHICLE, CANT_VEHICLE)])
    print(f"\n[vehicle] Australian passenger car, R {RADIUS_VEHICLE:g} m, cant {CANT_VEHICLE:g} m, "
          f"{SPEED_VEHICLE:g} m/s, {args.t_end:g} s simulated, 1 kHz channels")
    for kind, goal in (("rigid", 0.05), ("flexible", 0.1)):
        system = build_vehicle(tpl, track, RunSetup(speed=SPEED_VEHICLE, track=kind), s0=109.0)[0]
        print(_line(f"{kind} track ({system.arrays.n_state} states)", cpu_runs(system, args.t_end, args.repeat, 1000.0),
                    args.t_end, goal), flush=True)


def _etr500(t_end: float):
    from workbench.track import Alignment, Curve
    from workbench.vehicle.trainset import build_trainset

    track = Alignment([Curve(SPEED_TRAIN * t_end + 900.0, RADIUS_TRAIN)])
    return build_trainset("etr500", track, s0=400.0, speed=SPEED_TRAIN)[0]


def trainset(args) -> None:
    t_end = args.train_t_end
    system = _etr500(t_end)
    print(f"\n[trainset] ETR500, 13 vehicles ({system.n_bodies} bodies, {system.arrays.n_state} states), "
          f"{SPEED_TRAIN * 3.6:g} km/h, R {RADIUS_TRAIN:g} m, rigid track, {t_end:g} s simulated")
    for rate in (1000.0, 100.0):
        print(_line(f"channels at {rate:g} Hz", cpu_runs(system, t_end, args.repeat, rate), t_end, 1.0), flush=True)


MEMORY_CHILD = r"""
import json, resource, sys, threading, time, tracemalloc
sys.path.insert(0, sys.argv[2])
from bench_speed import _etr500
from workbench.solve import run
t_end = float(sys.argv[1])
system = _etr500(t_end)
run(system, 0.05, output_rate_hz=1000.0)            # compile / load the cache
def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize()
peak = [0]
stop = threading.Event()
def watch():
    while not stop.is_set():
        peak[0] = max(peak[0], rss())
        time.sleep(0.005)
before = rss()
w = threading.Thread(target=watch); w.start()
tracemalloc.start()
res = run(system, t_end, output_rate_hz=1000.0)
_, traced = tracemalloc.get_traced_memory()
tracemalloc.stop()
stop.set(); w.join()
peak[0] = max(peak[0], rss())
chan = res.channels.to_numpy(copy=False)
print(json.dumps({"before": before, "peak": peak[0], "traced_peak": traced, "channels": chan.nbytes,
                  "shape": list(chan.shape)}))
"""


def memory(args) -> None:
    out = subprocess.run([sys.executable, "-c", MEMORY_CHILD, str(args.memory_t_end), str(Path(__file__).parent)],
                         capture_output=True, text=True, env={**os.environ, "WORKBENCH_QUIET": "1"})
    if out.returncode:
        raise RuntimeError(out.stderr)
    m = json.loads(out.stdout.strip().splitlines()[-1])
    mib = 1 << 20
    grow = m["peak"] - m["before"]
    print(f"\n[memory] ETR500, 13 vehicles, {args.memory_t_end:g} s at 1 kHz (fresh interpreter)")
    print(f"  channel array            {m['channels'] / mib:8.1f} MiB  ({m['shape'][0]} x {m['shape'][1]} float64)")
    print(f"  resident set growth      {grow / mib:8.1f} MiB  = {grow / m['channels']:.3f} x the channel array "
          f"(goal <= 1.2)")
    print(f"  tracemalloc peak in run  {m['traced_peak'] / mib:8.1f} MiB  = {m['traced_peak'] / m['channels']:.3f} x")


def _workbench_run(cache: str) -> tuple[float, str]:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache}
    env.pop("WORKBENCH_QUIET", None)
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "workbench", "run", "vehicle_curve"], capture_output=True,
                         text=True, env=env, cwd=REPO)
    wall = time.perf_counter() - t0
    if out.returncode:
        raise RuntimeError(out.stderr)
    return wall, out.stderr


def first_run(args) -> None:
    print(f"\n[first_run] `workbench run vehicle_curve` (6 s simulated), fresh interpreter; load average "
          f"{os.getloadavg()[0]:.2f} before")
    cold, warm = [], []
    for _ in range(args.cold_repeat):
        with tempfile.TemporaryDirectory() as cache:
            wall, err = _workbench_run(cache)
            cold.append(wall)
            warm.extend(_workbench_run(cache)[0] for _ in range(args.repeat))
    print(f"  cold cache   {statistics.median(cold):6.1f} s wall  (goal <= 60; runs "
          f"{', '.join(f'{c:.1f}' for c in cold)}); stderr of the last cold run:")
    for line in err.strip().splitlines():
        print(f"      | {line}")
    print(f"  warm cache   {statistics.median(warm):6.2f} s wall  (goal <= 2; runs {', '.join(f'{w:.2f}' for w in warm)})")
    print(f"  load average {os.getloadavg()[0]:.2f} after")


CASES = {"vehicle": vehicle, "trainset": trainset, "memory": memory, "first_run": first_run}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cold-repeat", type=int, default=1, help="cold first runs (each compiles everything)")
    ap.add_argument("--t-end", type=float, default=10.0, help="simulated time of the vehicle runs [s]")
    ap.add_argument("--train-t-end", type=float, default=3.0, help="simulated time of the trainset runs [s]")
    ap.add_argument("--memory-t-end", type=float, default=10.0, help="simulated time of the memory run [s]")
    args = ap.parse_args()
    print(describe())
    for name in args.cases.split(","):
        if name not in CASES:
            raise SystemExit(f"--cases: unknown case {name!r}; known: {', '.join(CASES)}")
        CASES[name](args)


if __name__ == "__main__":
    main()
