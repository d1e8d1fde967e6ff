"""The engine against a hand-written Numba right-hand side on the 546-DOF yardstick of ``../shared/bench546/``.

The model (``model.py``: 91 rigid bodies, 142 connections of four linear Cartesian point spring-dampers
each = 568 elements, gravity, initial velocities) is built through the engine's public API: one body per
model body (principal inertia, reference position, initial velocity and angular velocity; the model's
Euler rates are the angular velocity at zero angles), one ``add_spring_damper`` per point element in the
global frame, relaxed in the reference configuration, ground points as global points. Before timing, the
engine's accelerations at t = 0 are checked against ``impl_numba.rhs_nb`` (to 1e-9 relative: the two
compute the same sums in a different order).

Timed in one process, interleaved, medians of ``--repeat``, CPU time of this process (one core):

* one bare RHS evaluation (compiled loops of ``--calls`` evaluations at the initial state);
* RK4 with h = 1e-4 s for ``--t-end`` s (the engine's ``run(method="rk4")``, channels at 100 Hz).

No assertion: speed is reported (ratios: engine / prototype).

    python benchmarks/bench546.py [--repeat 5] [--calls 2000] [--t-end 0.5]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from workbench.solve import SystemBuilder, evaluate, run

from _timing import bare_rhs_us, describe

BENCH = Path(__file__).resolve().parents[2] / "shared" / "bench546"


def build_engine(m):
    """The model's System through the public builder API."""
    b = SystemBuilder(gravity=(0.0, 0.0, -9.81))
    for i in range(len(m["mass"])):
        b.add_body(f"b{i}", float(m["mass"][i]), tuple(m["inertia"][i]), r0=tuple(m["ref_pos"][i]),
                   v0=tuple(m["v0"][i, :3]), omega0=tuple(m["v0"][i, 3:]))
    for s in range(len(m["b0"])):
        i0, i1 = int(m["b0"][s]), int(m["b1"][s])
        b.add_spring_damper(f"s{s}", "ground" if i0 < 0 else f"b{i0}", tuple(m["s0"][s]), f"b{i1}",
                            tuple(m["s1"][s]), stiffness=tuple(m["k"][s]), damping=tuple(m["d"][s]),
                            frame="global")
    return b.build()


def check_accelerations(system, proto, m, y0) -> float:
    """Largest relative difference of the linear and angular accelerations at t = 0 (engine vs prototype)."""
    nb = len(m["mass"])
    out = proto.rhs(0.0, y0)
    n = 6 * nb
    rates = y0[n:].reshape(nb, 6)[:, 3:]
    acc = out[n:].reshape(nb, 6)
    ad, bd, cd = rates[:, 0], rates[:, 1], rates[:, 2]
    # zero angles: body angular acceleration = Euler second derivatives + the rate terms of the Rxyz map
    alpha = np.column_stack([acc[:, 3] + cd * bd, acc[:, 4] - cd * ad, acc[:, 5] + bd * ad])
    d = evaluate(system).derivative[:13 * nb].reshape(nb, 13)
    lin = np.abs(d[:, 7:10] - acc[:, :3]).max() / np.abs(acc[:, :3]).max()
    ang = np.abs(d[:, 10:13] - alpha).max() / np.abs(alpha).max()
    return max(lin, ang)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--t-end", type=float, default=0.5)
    args = ap.parse_args()
    if not BENCH.is_dir():
        sys.exit(f"no {BENCH}: the benchmark model lives beside the checkout in ../shared/bench546/")
    sys.path.insert(0, str(BENCH))
    import impl_numba
    import model

    print(describe())
    m = model.build_model()
    proto = impl_numba.NumbaModel(m)
    y0 = model.initial_state(m)
    system = build_engine(m)
    print(f"model: {model.summary(m)}; engine System: {system.n_bodies} bodies, {len(system.elements)} elements")
    diff = check_accelerations(system, proto, m, y0)
    print(f"accelerations at t = 0, engine vs prototype: largest relative difference {diff:.2e}")
    if not diff < 1e-9:
        sys.exit("the engine and the prototype disagree: not timing different models")

    out = np.empty_like(y0)
    impl_numba.rhs_loop_nb(y0, 10, *proto.args)
    h = 1e-4
    steps = int(round(args.t_end / h))
    proto.rk4(y0, h, 10)
    run(system, 10 * h, method="rk4", dt=h, output_rate_hz=100.0)
    eng_rhs, pro_rhs, eng_rk4, pro_rk4 = [], [], [], []
    for _ in range(args.repeat):
        eng_rhs.append(bare_rhs_us(system, 1, args.calls))
        t0 = time.process_time()
        impl_numba.rhs_loop_nb(y0, args.calls, *proto.args)
        pro_rhs.append((time.process_time() - t0) / args.calls * 1e6)
        t0 = time.process_time()
        run(system, args.t_end, method="rk4", dt=h, output_rate_hz=100.0)
        eng_rk4.append((time.process_time() - t0) / args.t_end)
        t0 = time.process_time()
        proto.rk4(y0, h, steps)
        pro_rk4.append((time.process_time() - t0) / args.t_end)
    med = statistics.median
    print(f"medians of {args.repeat} interleaved repeats (CPU time, one core)")
    print(f"{'':>26} {'engine':>10} {'prototype':>10} {'ratio':>7}")
    print(f"{'one RHS [us]':>26} {med(eng_rhs):10.1f} {med(pro_rhs):10.1f} {med(eng_rhs) / med(pro_rhs):7.2f}")
    print(f"{'RK4 h=1e-4 [s per sim s]':>26} {med(eng_rk4):10.2f} {med(pro_rk4):10.2f} "
          f"{med(eng_rk4) / med(pro_rk4):7.2f}")


if __name__ == "__main__":
    main()
