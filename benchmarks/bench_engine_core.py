"""Time the engine core: one right-hand-side evaluation and integrator steps for a vehicle-sized System.

The System has the size of one conventional vehicle (issue 4): a carbody, two
bogie frames and four wheelsets (7 bodies, 91 states) joined by 60 force
elements of every type: per axle box a 3-direction primary spring-damper
(half of them with a tabulated vertical damper), a vertical bumpstop and a
series spring-damper (primary damper); per bogie side a secondary spring
(two-stage vertical characteristic), a yaw damper with end stops, a
vertical secondary damper (series) and a side bearing with Coulomb friction
whose normal force is the secondary spring's; per bogie a lateral and a
longitudinal bumpstop, a traction rod, an anti-roll bar and a lateral damper
(traction rod, damping only); per wheelset a STAND-IN for the wheel-rail
contact (the lead engineer adds the real element): a 3-direction
spring-damper to a ground point that follows the track at the wheelset's
projected arc length, and a longitudinal wheelset stop. The track is a
tangent, a 100 m transition and a 1000 m curve with 100 mm cant; the vehicle
starts on the tangent at 30 m/s, wheelsets spinning at v / r0.

Every value here is ASSUMED, of the order of a passenger coach, chosen only
to make the element mix and the step sizes representative; nothing is a
physics result.

Reported (median of ``--repeat`` repeats, with the machine):

* ns per right-hand-side evaluation (compiled loop over perturbed states);
* steps per second and wall time per simulated second for RK4 (fixed step
  ``--dt``) and DOPRI5 (``--rtol``), 1 kHz output;
* the stiffness behind the choice of an explicit integrator: the largest
  eigenvalue magnitude of the numerical Jacobian at the initial state, the
  explicit stability limit it sets, and the mean DOPRI5 step actually taken;
  and the cost of the pieces of a semi-implicit step (finite-difference
  Jacobian, LU with scipy, a compiled back-substitution) against a DOPRI5
  step (see workbench/solve/integrate.py, "Why no semi-implicit method").

No timing is asserted (speed goes in benchmarks, not in tests).

    python benchmarks/bench_engine_core.py [--repeat 5] [--calls 100000] [--t-end 2.0]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numba
import numpy as np
import scipy.linalg

from workbench.solve import SystemBuilder, evaluate, run
from workbench.solve._jit import hot
from workbench.solve.rhs import rhs
from workbench.solve.evaluation import prepare as _prepare
from workbench.track import Alignment, Curve, Tangent, Transition

V0 = 30.0          # [m/s] initial speed (assumed)
R0 = 0.46          # [m] wheel radius (assumed)
BOGIE_X = 9.5      # [m] half bogie distance (assumed)
AXLE_X = 1.25      # [m] half wheelbase (assumed)
Y_BOX = 1.0        # [m] half lateral axle-box distance (assumed)
Y_SEC = 1.0        # [m] half lateral secondary-spring distance (assumed)


def vehicle_system():
    """The benchmark System (see the module docstring); returns (System, alignment)."""
    alignment = Alignment([Tangent(200.0), Transition.between_radii(100.0, radius_end=1000.0, cant_end=0.1),
                           Curve(2000.0, 1000.0, cant=0.1)])
    b = SystemBuilder(alignment)
    z_cb, z_bf, z_ws = 1.8, 0.65, R0
    b.add_body("carbody", 32e3, (5.6e4, 1.97e6, 1.97e6), r0=(0.0, 0.0, z_cb), v0=(V0, 0, 0))
    for kb, xb in enumerate((BOGIE_X, -BOGIE_X)):
        b.add_body(f"bogie{kb}", 2.6e3, (1.6e3, 1.7e3, 3.3e3), r0=(xb, 0.0, z_bf), v0=(V0, 0, 0))
        for ka, xa in enumerate((AXLE_X, -AXLE_X)):
            b.add_body(f"ws{kb}{ka}", 1.8e3, (1.1e3, 1.0e2, 1.1e3), r0=(xb + xa, 0.0, z_ws), v0=(V0, 0, 0),
                       omega0=(0.0, V0 / R0, 0.0))
    damper = b.add_curve([-1.0, -0.1, 0.0, 0.1, 1.0], [-6e3, -4e3, 0.0, 4e3, 6e3])
    series_damper = b.add_curve([-1.0, -0.1, 0.0, 0.1, 1.0], [-3e4, -2e4, 0.0, 2e4, 3e4])
    stop = b.add_curve([0.0, 0.01, 0.02], [0.0, 5e4, 2e5])
    n = 0
    for kb, xb in enumerate((BOGIE_X, -BOGIE_X)):
        bogie = f"bogie{kb}"
        for ka, xa in enumerate((AXLE_X, -AXLE_X)):
            ws = f"ws{kb}{ka}"
            for side, ys in (("l", Y_BOX), ("r", -Y_BOX)):
                p_bf = (xa, ys, z_ws - z_bf + 0.1)
                p_ws = (0.0, ys, 0.1)
                curves = (None, None, damper if side == "l" else None)
                b.add_spring_damper(f"primary_{ws}{side}", ws, p_ws, bogie, p_bf, stiffness=(1.2e7, 4e6, 1.2e6),
                                    damping=(0, 0, 2e3), damping_curves=curves)
                b.add_bumpstop(f"primary_stop_{ws}{side}", ws, p_ws, bogie, p_bf, clearance=0.03, curve=stop,
                               axis="z", damping=1e3)
                b.add_series_spring_damper(f"primary_damper_{ws}{side}", ws, (0.0, ys, 0.0), bogie,
                                           (xa, ys + 0.05, 0.2), stiffness=5e6, damping_curve=series_damper)
                n += 3
            # wheel-rail contact STAND-IN: track-following ground springs
            b.add_spring_damper(f"track_{ws}", "ground", (0.0, 0.0, R0), ws, (0.0, 0.0, 0.0),
                                stiffness=(0.0, 2e7, 2e8), damping=(0.0, 2e4, 2e5), ground="track")
            b.add_bumpstop(f"ws_stop_{ws}", ws, (0, 0, 0), bogie, (xa, 0, z_ws - z_bf), clearance=0.005,
                           stiffness=1e7, axis="x")
            n += 2
        for side, ys in (("l", Y_SEC), ("r", -Y_SEC)):
            p_cb = (xb * 1.0, ys, z_bf - z_cb + 0.3)
            p_bf = (0.0, ys, 0.3)
            sec = f"secondary_{bogie}{side}"
            b.add_two_stage_spring(sec, bogie, p_bf, "carbody", p_cb, k1=4e5, k2=1.2e6, switch_deflection=0.04)
            b.add_spring_damper(f"secondary_shear_{bogie}{side}", bogie, p_bf, "carbody", p_cb,
                                stiffness=(1.6e5, 1.6e5, 0.0))
            b.add_yaw_damper(f"yaw_damper_{bogie}{side}", bogie, (1.5, ys + 0.3, 0.1), "carbody",
                             (xb + 3.0, ys + 0.3, z_bf - z_cb + 0.1), series_stiffness=6e6, damping=2.5e5,
                             stroke=(0.05, 0.05), stop_stiffness=2e7)
            b.add_series_spring_damper(f"secondary_damper_{bogie}{side}", bogie, (0.2, ys, 0.2), "carbody",
                                       (xb + 0.2, ys, z_bf - z_cb + 0.6), stiffness=2e6, damping=3e4)
            b.add_friction(f"side_bearing_{bogie}{side}", bogie, "carbody", (xb, ys * 0.8, z_bf - z_cb + 0.3),
                           mu=0.1, slip_velocity=1e-3, normal_from=(sec, "force_z_N"), normal_gain=-0.1)
            n += 5
        b.add_bumpstop(f"lateral_stop_{bogie}", bogie, (0, 0, 0.4), "carbody", (xb, 0, z_bf - z_cb + 0.4),
                       clearance=0.04, stiffness=2e6, curve=stop, axis="y")
        b.add_bumpstop(f"longitudinal_stop_{bogie}", bogie, (0, 0, 0.4), "carbody", (xb, 0, z_bf - z_cb + 0.4),
                       clearance=0.02, stiffness=5e6, axis="x")
        b.add_traction_rod(f"traction_rod_{bogie}", bogie, (0.0, 0.0, 0.35), "carbody",
                           (xb - 1.5, 0.0, z_bf - z_cb + 0.35), stiffness=5e6, damping=1e4)
        b.add_anti_roll_bar(f"anti_roll_{bogie}", bogie, "carbody", stiffness=2.5e6, damping=1e3)
        b.add_traction_rod(f"lateral_damper_{bogie}", bogie, (0.0, 0.8, 0.4), "carbody",
                           (xb, -0.2, z_bf - z_cb + 0.4), damping=4e4)
        n += 5
    return b.build(), n


@hot
def _rhs_loop(S, W, y0, y, dy, n):
    """n evaluations at slightly different states (the sum keeps the work from being optimised away)."""
    acc = 0.0
    for i in range(n):
        for k in range(y.size):
            y[k] = y0[k]
        y[0] += 1e-9 * (i % 17)
        y[BODY_VZ] += 1e-6 * (i % 13)
        rhs(0.0, y, dy, S, W)
        acc += dy[BODY_VZ]
    return acc


BODY_VZ = 9  # carbody vz in the state vector


@hot
def _lu_solve_loop(lu, piv, b, x, n_calls):
    """n_calls forward/back substitutions with scipy's LU factors (LAPACK getrf pivots), compiled."""
    n = b.size
    acc = 0.0
    for _ in range(n_calls):
        for i in range(n):
            x[i] = b[i]
        for i in range(n):
            p = piv[i]
            if p != i:
                tmp = x[i]
                x[i] = x[p]
                x[p] = tmp
        for i in range(n):
            s = x[i]
            for j in range(i):
                s -= lu[i, j] * x[j]
            x[i] = s
        for i in range(n - 1, -1, -1):
            s = x[i]
            for j in range(i + 1, n):
                s -= lu[i, j] * x[j]
            x[i] = s / lu[i, i]
        acc += x[0]
    return acc


def _jacobian_eigenvalue(system):
    """Largest |lambda| of the finite-difference Jacobian at the initial state [1/s]."""
    y0 = np.array(system.initial_state)
    f0 = evaluate(system, y0).derivative
    n = system.arrays.n_err
    J = np.zeros((n, n))
    for k in range(n):
        h = 1e-7 * max(1.0, abs(y0[k]))
        y = y0.copy()
        y[k] += h
        J[:, k] = (evaluate(system, y).derivative[:n] - f0[:n]) / h
    lam = np.linalg.eigvals(J)
    return float(np.max(np.abs(lam)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--calls", type=int, default=100_000)
    ap.add_argument("--t-end", type=float, default=2.0, help="simulated time per integrator run [s]")
    ap.add_argument("--dt", type=float, default=1e-4, help="RK4 step [s]")
    ap.add_argument("--rtol", type=float, default=1e-6, help="DOPRI5 relative tolerance")
    args = ap.parse_args()
    print(f"machine: processor={platform.processor() or platform.machine()!r}, cpu_count={os.cpu_count()}, "
          f"Python {platform.python_version()}, numba {numba.__version__}, numpy {np.__version__}")
    t0 = time.perf_counter()
    system, n_el = vehicle_system()
    print(f"system: {system.n_bodies} bodies, {n_el} force elements, {system.arrays.n_state} states, "
          f"{len(system.output_names)} element outputs; built in {time.perf_counter() - t0:.2f} s")

    S, W, y = _prepare(system, None)
    y0 = y.copy()
    dy = np.zeros_like(y)
    _rhs_loop(S, W, y0, y, dy, 10)
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        acc = _rhs_loop(S, W, y0, y, dy, args.calls)
        times.append((time.perf_counter() - t0) / args.calls * 1e9)
    if not np.isfinite(acc):
        raise RuntimeError(f"non-finite accumulated derivative {acc}")
    print(f"right-hand side: {statistics.median(times):.0f} ns per evaluation "
          f"[{min(times):.0f}, {max(times):.0f}] over {args.repeat} x {args.calls} calls "
          f"({statistics.median(times) / n_el:.0f} ns per element, bodies and track projections included)")

    for method, kw in (("rk4", {"dt": args.dt}), ("dopri5", {"rtol": args.rtol, "atol": 1e-8})):
        run(system, 0.01, method=method, **kw)  # compile or load from the cache
        walls, res = [], None
        for _ in range(args.repeat):
            res = run(system, args.t_end, method=method, **kw)
            walls.append(res.wall_time_s)
        wall = statistics.median(walls)
        extra = f"dt = {args.dt:g} s" if method == "rk4" else (
            f"rtol = {args.rtol:g}, mean step {args.t_end / res.n_steps * 1e3:.3f} ms, "
            f"{res.summary['n_rejected']} rejected")
        print(f"{method:7s} ({extra}): {res.n_steps / wall:,.0f} steps/s, {res.n_rhs / wall:,.0f} rhs/s, "
              f"wall {wall:.3f} s for {args.t_end:g} s simulated (real-time factor {wall / args.t_end:.3f}) "
              f"[{min(walls):.3f}, {max(walls):.3f}]")
        dopri_mean = args.t_end / res.n_steps

    lam = _jacobian_eigenvalue(system)
    n = system.arrays.n_err
    a = np.random.default_rng(1).normal(size=(n, n)) + n * np.eye(n)
    lu_times, solve_times = [], []
    lu, piv = scipy.linalg.lu_factor(a)
    b = np.ones(n)
    x = np.zeros(n)
    piv = piv.astype(np.int64)
    _lu_solve_loop(lu, piv, b, x, 1)
    if not np.allclose(x, scipy.linalg.lu_solve((lu, piv), b)):
        raise RuntimeError("compiled back-substitution disagrees with scipy")
    for _ in range(max(args.repeat, 3)):
        t0 = time.perf_counter()
        for _ in range(100):
            scipy.linalg.lu_factor(a)
        lu_times.append((time.perf_counter() - t0) / 100)
        t0 = time.perf_counter()
        _lu_solve_loop(lu, piv, b, x, 10000)
        solve_times.append((time.perf_counter() - t0) / 10000)
    t_rhs = statistics.median(times) * 1e-9
    t_lu = statistics.median(lu_times)
    t_solve = statistics.median(solve_times)
    print(f"stiffness: largest |eigenvalue| of the Jacobian {lam:.3g} 1/s -> explicit stability limit "
          f"~3.3/|lambda| = {3.3 / lam * 1e3:.2f} ms (DOPRI5), 2.8/|lambda| = {2.8 / lam * 1e3:.2f} ms (RK4); "
          f"DOPRI5 mean step {dopri_mean * 1e3:.3f} ms: accuracy-limited, {3.3 / lam / dopri_mean:.0f}x below it")
    rosenbrock = 6 * (t_rhs + t_solve)
    print(f"semi-implicit estimate (n = {n}): Jacobian by differences {n * t_rhs * 1e6:.0f} us + LU "
          f"{t_lu * 1e6:.0f} us (scipy); a 4th-order Rosenbrock step (6 stages: rhs + back-substitution "
          f"{t_solve * 1e6:.1f} us each, compiled) >= {rosenbrock * 1e6:.0f} us even with the Jacobian reused, vs "
          f"{6 * t_rhs * 1e6:.0f} us for a DOPRI5 step; since neither is stability-limited their steps at equal "
          f"accuracy are alike, so a semi-implicit method would be slower here.")


if __name__ == "__main__":
    main()
