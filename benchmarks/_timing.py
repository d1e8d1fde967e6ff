"""What the benchmarks share: the machine line stated with every figure, medians of repeated engine runs,
and the bare right-hand-side cost.

Imported by the scripts beside it (``python benchmarks/bench_x.py`` puts this folder on ``sys.path``).
"""

from __future__ import annotations

import os
import platform
import statistics
import time

import numpy as np

from workbench.solve._jit import hot
from workbench.solve.rhs import rhs
from workbench.solve.evaluation import prepare as _prepare


def cpu_name() -> str:
    """The processor's model name (/proc/cpuinfo), else what ``platform`` knows."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def describe() -> str:
    """One line: processor, logical cores, OS, Python, numba (threads), numpy; the engine runs on one core."""
    import numba

    return (f"machine: {cpu_name()}, cpu_count={os.cpu_count()}, {platform.system()} {platform.machine()}, "
            f"Python {platform.python_version()}, numba {numba.__version__} (NUMBA_NUM_THREADS="
            f"{numba.config.NUMBA_NUM_THREADS}, engine serial: one core), numpy {np.__version__}")


def median_runs(system, t_end: float, repeat: int, output_rate_hz: float, warmup_s: float = 0.2) -> dict:
    """Run ``system`` ``repeat`` times for ``t_end`` [s] after a warm-up run (compile or cache load).

    Returns medians: ``wall_s`` [s] of ``run``, ``n_rhs``, ``n_steps``, ``per_step_us`` and ``per_rhs_us``
    [us], and every run's wall time (``walls_s``).
    """
    from workbench.solve import run

    run(system, warmup_s, output_rate_hz=output_rate_hz)
    rows = [run(system, t_end, output_rate_hz=output_rate_hz) for _ in range(repeat)]
    wall = statistics.median(r.wall_time_s for r in rows)
    n_rhs = int(statistics.median(r.n_rhs for r in rows))
    n_steps = int(statistics.median(r.n_steps for r in rows))
    return {"wall_s": wall, "walls_s": [r.wall_time_s for r in rows], "n_rhs": n_rhs, "n_steps": n_steps,
            "per_step_us": wall / max(n_steps, 1) * 1e6, "per_rhs_us": wall / max(n_rhs, 1) * 1e6}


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


def bare_rhs_us(system, repeat: int, calls: int = 20_000) -> float:
    """Median CPU time [us] of one right-hand-side evaluation in a compiled loop at the initial state.

    CPU time of this process (``time.process_time``): the loop is serial, so it is the time on one core,
    and a busy second core does not count (a shared machine).
    """
    S, W, y = _prepare(system, None)
    y0, dy = y.copy(), np.zeros_like(y)
    _rhs_loop(S, W, y0, y, dy, 10)
    times = []
    acc = 0.0
    for _ in range(repeat):
        t0 = time.process_time()
        acc = _rhs_loop(S, W, y0, y, dy, calls)
        times.append((time.process_time() - t0) / calls * 1e6)
    if not np.isfinite(acc):
        raise RuntimeError("non-finite right-hand side in the timing loop")
    return statistics.median(times)
