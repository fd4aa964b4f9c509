"""IK from Python: batched solves per second and success on UR5 and the Panda arm
(example-robot-data), issue 7's protocol: reachable targets made by FK of random
configurations within the limits, random starts within the limits, tolerance 1e-9.

Usage: ``python benches/ik_python.py [--targets N] [--repeats R]``; the median of R runs.
Batched target i is seeded with ``seed + i`` (bit-identical to single solves).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

import limbkin

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python" / "tests"))
from robots_catalog import CATALOG  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--targets", type=int, default=10_000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    entries = {e.id: e for e in CATALOG}
    print(f"{args.targets} targets, tolerance 1e-9 m / rad, median of {args.repeats} runs")
    print(f"{'robot':<7} {'success':>9} {'solves/s (batch)':>17} {'µs per solve (single)':>22}")
    for rid in ("ur5", "panda"):
        e = entries[rid]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", limbkin.ModelWarning)
            robot = limbkin.Robot.from_urdf(str(e.urdf), base=e.base, tip=e.tip)
        goals = robot.random_configuration(args.targets, seed=1)
        starts = robot.random_configuration(args.targets, seed=2)
        targets = robot.fk(goals)
        times = []
        result = None
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            result = robot.ik(targets, q0=starts, seed=0)
            times.append(time.perf_counter() - t0)
        assert result is not None
        batch_rate = args.targets / statistics.median(times)
        singles = []
        for i in range(min(500, args.targets)):
            t0 = time.perf_counter()
            robot.ik(targets[i], q0=starts[i], seed=i)
            singles.append(time.perf_counter() - t0)
        print(f"{rid:<7} {100 * float(np.mean(result.success)):8.2f}% {batch_rate:17.0f} "
              f"{1e6 * statistics.median(singles):22.1f}")


if __name__ == "__main__":
    main()
