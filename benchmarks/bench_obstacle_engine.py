"""Cost of the post-derailment obstacle element per right-hand-side evaluation (issue 5).

The X2000 power car (``load_vehicle("x2000_power_car")``, 4 wheelsets) on 500 m of straight track, built by
:func:`workbench.vehicle.assemble.build_vehicle`, with and without
:func:`workbench.vehicle.derailment.add_post_derailment_contact` (8 wheels x 2 candidates = 16 obstacle
elements against the sleepers, fastenings and ballast of ``data/obstacles/x2000_guidance``). Timed: bare
compiled right-hand-side evaluations at

* ``on rails``: the static position (every candidate clear of the obstacles: projection and broad phase
  only, the common case of a vehicle that has not derailed);
* ``derailed``: the same state with every wheelset lowered so that its flange tips sit 2 mm into the
  sleeper tops (most candidates in contact: narrow phase, laws, ballast).

Reported: medians over ``--repeat`` timing loops of ``RHS_CALLS`` evaluations each (the four cases timed in
turn within each repeat), and the ratios to the vehicle without obstacles at the same state. One core (serial compiled code). No assertion: speed is reported, not tested.

    python benchmarks/bench_obstacle_engine.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numba
import numpy as np

from workbench.solve._jit import hot
from workbench.solve.layout import BODY_STATES
from workbench.solve.rhs import rhs
from workbench.solve.evaluation import prepare as _prepare
from workbench.track import Alignment, RailSetup, Tangent
from workbench.vehicle import load_vehicle
from workbench.vehicle.assemble import build_vehicle
from workbench.vehicle.derailment import add_post_derailment_contact

TEMPLATE = "x2000_power_car"
RHS_CALLS = 20_000


@hot
def _rhs_loop(S, W, y0, y, dy, n):
    """n evaluations at slightly different states (the sum keeps the work from being optimised away)."""
    acc = 0.0
    for i in range(n):
        for k in range(y.size):
            y[k] = y0[k]
        y[0] += 1e-9 * (i % 17)
        rhs(0.0, y, dy, S, W)
        acc += dy[9]
    return acc


def _bare_rhs_us(cases, repeat: int) -> list:
    """Median time of one evaluation [us] per (system, state) case; the cases are timed in turn within each
    repeat, so a change of the machine's load (shared cores) affects all of them alike."""
    prepared = []
    for system, state in cases:
        S, W, y = _prepare(system, state)
        y0, dy = y.copy(), np.zeros_like(y)
        _rhs_loop(S, W, y0, y, dy, 10)
        prepared.append((S, W, y0, y, dy))
    times = [[] for _ in cases]
    for _ in range(repeat):
        for k, (S, W, y0, y, dy) in enumerate(prepared):
            t0 = time.perf_counter()
            acc = _rhs_loop(S, W, y0, y, dy, RHS_CALLS)
            times[k].append((time.perf_counter() - t0) / RHS_CALLS * 1e6)
            if not np.isfinite(acc):
                raise RuntimeError("non-finite right-hand side in the timing loop")
    return [statistics.median(t) for t in times]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, cpu_count={os.cpu_count()}, "
          f"Python {platform.python_version()}, numba {numba.__version__}, numpy {np.__version__}")
    tpl = load_vehicle(TEMPLATE)
    track = Alignment([Tangent(500.0)], rails=RailSetup(gauge=tpl.geometry.track_gauge, inclination="1:30"))
    plain, names = build_vehicle(tpl, track, s0=100.0, speed=55.0)
    builder, names = build_vehicle(tpl, track, s0=100.0, speed=55.0, build=False)
    post = add_post_derailment_contact(builder, names, tpl)
    system = builder.build()
    # derailed: every wheelset lowered so that its flange tips are 2 mm into the sleeper tops
    lowered = np.array(system.initial_state)
    drop = -post.obstacles.sleeper_top_z + 0.002 - post.wheel.flange_height
    for ws in names.wheelsets:
        lowered[BODY_STATES * system.body_index(ws) + 2] -= drop
    # the plain vehicle has the same state vector (obstacle elements add no states)
    base, on_rails, base_low, derailed = _bare_rhs_us(
        [(plain, None), (system, None), (plain, lowered), (system, lowered)], args.repeat)
    n_ob = len(post.element_names)
    print(f"vehicle {TEMPLATE!r}: {system.n_bodies} bodies; {len(plain.elements)} elements without, "
          f"{len(system.elements)} with {n_ob} obstacle candidates; {post.obstacles.n_features} features")
    print(f"  without obstacles           {base:8.2f} us per RHS")
    print(f"  with, on rails              {on_rails:8.2f} us per RHS   ratio {on_rails / base:5.2f}   "
          f"({(on_rails - base) / n_ob * 1e3:.0f} ns per candidate)")
    print(f"  without, lowered state      {base_low:8.2f} us per RHS")
    print(f"  with, derailed (in contact) {derailed:8.2f} us per RHS   ratio {derailed / base_low:5.2f}   "
          f"({(derailed - base_low) / n_ob * 1e3:.0f} ns per candidate)")


if __name__ == "__main__":
    main()
