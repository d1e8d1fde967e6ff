"""The engine's cost in two source trees side by side: bare right-hand side and whole runs, interleaved.

For a change that must not make the engine slower (issue 13: "the engine's per-RHS cost is not worse"),
or to show what a speed change bought: each round runs the same measurement in a fresh interpreter of
each tree, alternating (before, after, before, after, ...), so the machine's load drifts over both
alike; medians per tree and their ratio are printed, with the machine.

Measured per tree (its own ``.venv`` if it has one, else this interpreter; ``PYTHONPATH`` = the tree):

* ``rhs_us``: one bare right-hand-side evaluation of the Australian passenger car on an R 600 m curve
  (the System of ``bench_vehicle.py``, case ``curve``), a compiled loop at the initial state;
* ``run_cpu_s``: CPU time of ``run`` of the car for ``--t-end`` seconds with the tree's default settings, and
  ``n_rhs`` / ``n_steps`` of that run (so a change of step count and of RHS cost can be told apart).

Compile and cache loading happen in a warm-up before timing; times are CPU times of the measuring process
(``time.process_time``, one core). No assertion: speed is reported.

    python benchmarks/bench_before_after.py --before ../baseline --after . [--rounds 5] [--t-end 2]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

CHILD = r'''
import json, math, statistics, sys, time
import numpy as np
import numba
from workbench.solve import run
from workbench.solve.rhs import rhs
try:
    from workbench.solve.evaluation import prepare
except ImportError:                      # trees before issue 13
    from workbench.solve.run import _prepare as prepare
from workbench.track import Alignment, Curve, Transition, Tangent
from workbench.vehicle import load_vehicle
from workbench.vehicle.assemble import build_vehicle

@numba.njit
def loop(S, W, y0, y, dy, n):
    acc = 0.0
    for i in range(n):
        for k in range(y.size):
            y[k] = y0[k]
        y[0] += 1e-9 * (i % 17)
        rhs(0.0, y, dy, S, W)
        acc += dy[9]
    return acc

def bare(system, calls, repeat=5):
    S, W, y = prepare(system, None)
    y0, dy = y.copy(), np.zeros_like(y)
    loop(S, W, y0, y, dy, 10)
    t = []
    for _ in range(repeat):
        t0 = time.process_time()
        loop(S, W, y0, y, dy, calls)
        t.append((time.process_time() - t0) / calls * 1e6)
    return statistics.median(t)

t_end = float(sys.argv[1])
tpl = load_vehicle("australian_passenger_car")
track = Alignment([Tangent(30.0), Transition.between_radii(40.0, math.inf, 600.0, 0.0, 0.10),
                   Curve(30.0 * t_end + 500.0, 600.0, 0.10)])
system = build_vehicle(tpl, track, s0=109.0, speed=30.0)[0]
out = {"rhs_us": bare(system, 20000)}
run(system, 0.2)
t0 = time.process_time()
r = run(system, t_end)
out.update(run_cpu_s=time.process_time() - t0, n_rhs=r.n_rhs, n_steps=r.n_steps)
print("RESULT " + json.dumps(out))
'''


def _python(tree: Path) -> str:
    venv = tree / ".venv" / "bin" / "python"
    return str(venv) if venv.exists() else sys.executable


def _measure(tree: Path, t_end: float) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    env["NUMBA_CACHE_DIR"] = str(tree / ".cache" / "numba")
    out = subprocess.run([_python(tree), "-c", CHILD, str(t_end)], env=env, cwd=tree, capture_output=True,
                         text=True, timeout=3600)
    if out.returncode != 0:
        raise RuntimeError(f"{tree}: {out.stderr[-3000:]}")
    line = next(x for x in out.stdout.splitlines() if x.startswith("RESULT "))
    return json.loads(line[len("RESULT "):])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, required=True)
    ap.add_argument("--after", type=Path, default=HERE.parent)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--t-end", type=float, default=2.0)
    args = ap.parse_args()
    sys.path.insert(0, str(HERE))
    from _timing import describe

    print(describe())
    trees = {"before": args.before.resolve(), "after": args.after.resolve()}
    for name, tree in trees.items():
        rev = subprocess.run(["git", "-C", str(tree), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True).stdout.strip()
        print(f"{name}: {tree} @ {rev}")
    rows = {k: [] for k in trees}
    for _ in range(args.rounds):
        for name, tree in trees.items():
            rows[name].append(_measure(tree, args.t_end))
    keys = [k for k in rows["before"][0] if rows["before"][0][k] is not None]
    print(f"medians of {args.rounds} interleaved rounds (one process per tree and round)")
    print(f"{'quantity':>10} {'before':>12} {'after':>12} {'after/before':>13}")
    for k in keys:
        b = statistics.median(r[k] for r in rows["before"])
        a = statistics.median(r[k] for r in rows["after"])
        print(f"{k:>10} {b:12.4g} {a:12.4g} {a / b:13.3f}")


if __name__ == "__main__":
    main()
