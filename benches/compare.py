"""limbkin vs Pinocchio from Python, same states, one run: per-call times and ratios.

Usage: ``python benches/compare.py [--states N] [--repeats R]`` (``make compare``).

For each robot (example-robot-data's UR5 and Panda) and algorithm, both libraries compute
the same N random states; each timing is the median over R repeats of the loop; the
ratio is Pinocchio time / limbkin time (> 1: limbkin is faster). "batched" times limbkin's
(B, dof) call against Pinocchio's per-state loop (Pinocchio's Python API has no batch call).
Results go to stdout; BENCHMARKS.md keeps dated runs.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time
import warnings
from pathlib import Path
from typing import Callable, Dict, List, Tuple

import numpy as np
import pinocchio as pin

import limbkin

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python" / "tests"))
from robots_catalog import CATALOG  # noqa: E402
from pin_oracle import pinocchio_chain  # noqa: E402


def median_time(fn: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--states", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    n, reps = args.states, args.repeats
    print(f"limbkin {limbkin.__version__} vs pinocchio {pin.__version__}; python {platform.python_version()}, "
          f"{platform.machine()}; {n} states, median of {reps} repeats")
    print(f"{'robot':<7} {'algorithm':<22} {'pinocchio µs':>13} {'limbkin µs':>11} {'ratio':>7}")
    entries = {e.id: e for e in CATALOG}
    for rid in ("ur5", "panda"):
        entry = entries[rid]
        chain = pinocchio_chain(entry)
        model, data, fid = chain.model, chain.data, chain.tip_fid
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", limbkin.ModelWarning)
            robot = limbkin.Robot.from_urdf(str(entry.urdf), base=entry.base, tip=entry.tip)
        model.gravity.linear = np.array([0.0, 0.0, -9.81])
        rng = np.random.default_rng(0)
        Q = robot.random_configuration(n, seed=1)
        QD, QDD = rng.uniform(-1, 1, Q.shape), rng.uniform(-1, 1, Q.shape)
        QP = np.array([chain.to_pin_q(q) for q in Q])
        lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

        def pin_fk() -> None:
            for qp in QP:
                pin.forwardKinematics(model, data, qp)
                pin.updateFramePlacement(model, data, fid)

        def pin_jac() -> None:
            for qp in QP:
                pin.computeFrameJacobian(model, data, qp, fid, lwa)

        cases: List[Tuple[str, Callable[[], object], Callable[[], object]]] = [
            ("fk (tip)", pin_fk, lambda: [robot.fk(q) for q in Q]),
            ("jacobian (tip, LWA)", pin_jac, lambda: [robot.jacobian(q) for q in Q]),
            ("rnea", lambda: [pin.rnea(model, data, qp, v, a) for qp, v, a in zip(QP, QD, QDD)],
             lambda: [robot.rnea(q, v, a) for q, v, a in zip(Q, QD, QDD)]),
            ("crba", lambda: [pin.crba(model, data, qp) for qp in QP], lambda: [robot.mass_matrix(q) for q in Q]),
            ("aba", lambda: [pin.aba(model, data, qp, v, a) for qp, v, a in zip(QP, QD, QDD)],
             lambda: [robot.aba(q, v, a) for q, v, a in zip(Q, QD, QDD)]),
            ("minv", lambda: [pin.computeMinverse(model, data, qp) for qp in QP], lambda: [robot.minv(q) for q in Q]),
            ("fk batched", pin_fk, lambda: robot.fk(Q)),
            ("jacobian batched", pin_jac, lambda: robot.jacobian(Q)),
            ("rnea batched", lambda: [pin.rnea(model, data, qp, v, a) for qp, v, a in zip(QP, QD, QDD)],
             lambda: robot.rnea(Q, QD, QDD)),
            ("aba batched", lambda: [pin.aba(model, data, qp, v, a) for qp, v, a in zip(QP, QD, QDD)],
             lambda: robot.aba(Q, QD, QDD)),
        ]
        results: Dict[str, float] = {}
        for name, pin_fn, lk_fn in cases:
            tp = median_time(pin_fn, reps) / n * 1e6
            tl = median_time(lk_fn, reps) / n * 1e6
            results[name] = tp / tl
            print(f"{rid:<7} {name:<22} {tp:>13.3f} {tl:>11.3f} {tp / tl:>7.2f}")


if __name__ == "__main__":
    main()
