"""The Tierp axle-journal-failure check (issue 5): plays at which the leading wheelset's derailment changes.

Runs :func:`workbench.studies.x2000_guidance.play_thresholds` (scan 10-120 mm, bisection to 1 mm) for the KTH
conditional parameters: longitudinal play 40/50/60 mm, mu_a-t 0.1/0.3, wheel-rail mu 0.4, failure at Tfp1.
Prints every run and the brackets, and the wall time. Plain script:

    NUMBA_CACHE_DIR=/tmp/numba .venv/bin/python benchmarks/bench_tierp_ajf.py [--quick]

``--quick``: one combination (dx 50 mm, mu_a-t 0.1).
"""

import sys
import time

from workbench.studies.x2000_guidance import play_thresholds


def main(quick: bool) -> None:
    combos = [(0.05, 0.1)] if quick else [(dx, mat) for mat in (0.1, 0.3) for dx in (0.04, 0.05, 0.06)]
    t0 = time.perf_counter()
    for dx, mat in combos:
        print(f"--- dx = {1e3 * dx:.0f} mm, mu_a-t = {mat}, mu = 0.4, Tfp1", flush=True)
        res = play_thresholds(dx, mu=0.4, mu_at=mat, log=lambda m: print("   ", m, flush=True))
        for lo, hi, o_lo in res["flips"]:
            print(f"    flip: {1e3 * lo:.1f} .. {1e3 * hi:.1f} mm (leading derails toward the low rail "
                  f"{'below' if o_lo else 'above'})", flush=True)
        print(f"    {res['runs']} runs, {res['wall_time_s']:.0f} s", flush=True)
    print(f"total wall time {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main("--quick" in sys.argv)
