"""Two builds of limbkin's compiled module, A and B, timed in one process, alternating.

Usage: ``python benches/ab_python.py A.so B.so [--rounds R] [--states N] [--batch]`` (each path a
``_limbkin*.so``, e.g. a copy of ``python/limbkin/_limbkin.abi3.so`` kept before a change).

This VM's speed drifts by 2× within seconds, and not evenly: code that touches more memory
slows more. Two builds timed in separate processes, minutes apart, cannot be compared;
here both modules are loaded side by side (each ``.so`` has its own statics, so PyO3
allows it) and every round runs A, B, B, A on one CPU. For each method the figure is the
median over the rounds of B's time over A's, with the middle half of the rounds' ratios.
Single calls without ``out=``, each loop keeping its results in a list (as ``make compare``
does), on example-robot-data's UR5 and Panda arm. With ``--batch``: one call on the whole
batch instead (the fused ``fk_jacobian``, ``fk`` and ``jacobian``), on both CPUs.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import sys
import time
from pathlib import Path
from types import ModuleType
from typing import Any, Callable, List

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python" / "tests"))
from robots_catalog import CATALOG  # noqa: E402

ROBOTS = ("ur5", "panda", "xarm7")


def load(tag: str, path: Path) -> ModuleType:
    """The compiled module at ``path`` under a package name of its own."""
    spec = importlib.util.spec_from_file_location(f"limbkin_{tag}._limbkin", path)
    assert spec is not None and spec.loader is not None, path
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def loops(robot: Any, n: int, seed: int) -> dict[str, Callable[[], object]]:
    rng = np.random.default_rng(seed)
    q, v, a = (list(rng.uniform(-1, 1, (n, robot.dof))) for _ in range(3))
    return {
        "fk": lambda: [robot.fk(x) for x in q],
        "jacobian": lambda: [robot.jacobian(x) for x in q],
        "rnea": lambda: [robot.rnea(x, y, z) for x, y, z in zip(q, v, a)],
        "gravity": lambda: [robot.gravity_torques(x) for x in q],
        "mass_matrix": lambda: [robot.mass_matrix(x) for x in q],
        "minv": lambda: [robot.minv(x) for x in q],
    }


def batch_loops(robot: Any, n: int, seed: int) -> dict[str, Callable[[], object]]:
    q = np.random.default_rng(seed).uniform(-1, 1, (n, robot.dof))
    return {
        "fk_jacobian batch": lambda: robot.fk_jacobian(q),
        "fk batch": lambda: robot.fk(q),
        "jacobian batch": lambda: robot.jacobian(q),
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--states", type=int, default=10_000)
    ap.add_argument("--batch", action="store_true", help="batched calls, on every CPU")
    args = ap.parse_args()
    modules = {"a": load("a", args.a), "b": load("b", args.b)}
    make = batch_loops if args.batch else loops
    if hasattr(os, "sched_setaffinity") and not args.batch:
        os.sched_setaffinity(0, {max(os.sched_getaffinity(0))})
    where = "on every CPU" if args.batch else "on one CPU"
    print(f"B / A, µs per call: median over {args.rounds} rounds of A, B, B, A {where} "
          f"({args.states} states per loop); middle half of the rounds' ratios in brackets")
    catalog = {e.id: e for e in CATALOG}
    for rid in ROBOTS:
        e = catalog[rid]
        made = {k: make(m.Robot.from_urdf(str(e.urdf), base=e.base, tip=e.tip), args.states, 1)
                for k, m in modules.items()}
        for name in made["a"]:
            fa, fb = made["a"][name], made["b"][name]
            ratios: List[float] = []
            ta: List[float] = []
            tb: List[float] = []
            for _ in range(args.rounds):
                t = []
                for f in (fa, fb, fb, fa):
                    t0 = time.perf_counter()
                    f()
                    t.append((time.perf_counter() - t0) / args.states * 1e6)
                ta += [t[0], t[3]]
                tb += [t[1], t[2]]
                ratios.append((t[1] + t[2]) / (t[0] + t[3]))
            q = statistics.quantiles(ratios, n=4)
            print(f"{rid:6s} {name:12s} A {statistics.median(ta):.3f}  B {statistics.median(tb):.3f}  "
                  f"B/A {statistics.median(ratios):.3f} [{q[0]:.3f}–{q[2]:.3f}]")


if __name__ == "__main__":
    main()
