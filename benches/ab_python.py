"""Two builds of limbkin's compiled module, A and B, timed side by side in alternating bursts.

Usage: ``python benches/ab_python.py A.so B.so [--rounds R] [--states N] [--batch]`` (each path
a ``_limbkin*.so``, e.g. a copy of ``python/limbkin/_limbkin.abi3.so`` kept before a change).
``python benches/ab_python.py A.so A.so`` is the control: it must read 1.00 within the
bracket, or the figures mean nothing.

This VM's speed drifts by 2× within seconds, and not evenly: code that touches more memory
slows more. Two builds timed minutes apart cannot be compared. Here each build runs in a
worker process of its own, both kept loaded on the same CPU, and every round times one
burst per worker in the order A, B, B, A (a burst is one loop over N states, a few
milliseconds), so that both see the same machine. For each method the figure is the
median over the rounds of B's time over A's, with the middle half of the rounds' ratios.

Both builds in one process were tried first (each ``.so`` has its own statics, so PyO3
allows it): two copies of the same build then read B/A = 0.84–0.95 on the 7-joint arms, for
the module loaded second, so that harness measured where a module sits in memory, not the
code. In separate processes the control reads 1.00 ± 0.02.

Single calls without ``out=``, each loop keeping its results in a list (as ``make compare``
does), on example-robot-data's UR5, Panda arm and xArm7. With ``--batch``: one call on the
whole batch instead (the fused ``fk_jacobian``, ``fk`` and ``jacobian``), the workers on
every CPU.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path
from types import ModuleType
from typing import Any, Callable, Dict, List

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python" / "tests"))
from robots_catalog import CATALOG  # noqa: E402

ROBOTS = ("ur5", "panda", "xarm7")


def load(path: Path) -> ModuleType:
    """The compiled module at ``path`` under a package name of its own."""
    spec = importlib.util.spec_from_file_location("limbkin_ab._limbkin", path)
    assert spec is not None and spec.loader is not None, path
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def loops(robot: Any, n: int, seed: int) -> Dict[str, Callable[[], object]]:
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


def batch_loops(robot: Any, n: int, seed: int) -> Dict[str, Callable[[], object]]:
    q = np.random.default_rng(seed).uniform(-1, 1, (n, robot.dof))
    return {
        "fk_jacobian batch": lambda: robot.fk_jacobian(q),
        "fk batch": lambda: robot.fk(q),
        "jacobian batch": lambda: robot.jacobian(q),
    }


def worker(path: Path, states: int, batch: bool) -> None:
    """Loads the build at ``path`` and the robots, then answers each line ``ROBOT METHOD``
    on stdin with the µs per state of one run of that loop (``names`` lists the methods)."""
    module = load(path)
    catalog = {e.id: e for e in CATALOG}
    make = batch_loops if batch else loops
    made = {rid: make(module.Robot.from_urdf(str(catalog[rid].urdf), base=catalog[rid].base,
                                             tip=catalog[rid].tip), states, 1) for rid in ROBOTS}
    for fns in made.values():  # first calls, caches, result memory
        for f in fns.values():
            f()
    for line in sys.stdin:
        if line.strip() == "names":
            print(",".join(made[ROBOTS[0]]), flush=True)
            continue
        rid, name = line.rstrip("\n").split(" ", 1)
        f = made[rid][name]
        t0 = time.perf_counter()
        f()
        print((time.perf_counter() - t0) / states * 1e6, flush=True)


class Worker:
    def __init__(self, path: Path, args: argparse.Namespace) -> None:
        cmd = [sys.executable, __file__, "--worker", str(path), "--states", str(args.states)]
        if args.batch:
            cmd.append("--batch")
        # single calls: both workers on the same (last) CPU; batches: on every CPU
        pre = None
        if hasattr(os, "sched_setaffinity") and not args.batch:
            cpu = {max(os.sched_getaffinity(0))}
            pre = lambda: os.sched_setaffinity(0, cpu)  # noqa: E731
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                                     preexec_fn=pre)

    def ask(self, line: str) -> str:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        return self.proc.stdout.readline().strip()

    def close(self) -> None:
        if self.proc.stdin:
            self.proc.stdin.close()
        self.proc.wait(timeout=60)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("a", type=Path, nargs="?")
    ap.add_argument("b", type=Path, nargs="?")
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--states", type=int, default=10_000)
    ap.add_argument("--batch", action="store_true", help="batched calls, on every CPU")
    ap.add_argument("--worker", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.worker, args.states, args.batch)
        return
    if args.a is None or args.b is None:
        ap.error("two builds A.so B.so are needed")
    workers = {"a": Worker(args.a, args), "b": Worker(args.b, args)}
    names = workers["a"].ask("names").split(",")
    where = "on every CPU" if args.batch else "both workers on one CPU"
    print(f"B / A, µs per state: median over {args.rounds} rounds of bursts A, B, B, A ({where}, "
          f"{args.states} states per burst); middle half of the rounds' ratios in brackets")
    for rid in ROBOTS:
        for name in names:
            ratios: List[float] = []
            ta: List[float] = []
            tb: List[float] = []
            for _ in range(args.rounds):
                t = [float(workers[k].ask(f"{rid} {name}")) for k in ("a", "b", "b", "a")]
                ta += [t[0], t[3]]
                tb += [t[1], t[2]]
                ratios.append((t[1] + t[2]) / (t[0] + t[3]))
            q = statistics.quantiles(ratios, n=4)
            print(f"{rid:6s} {name:18s} A {statistics.median(ta):.3f}  B {statistics.median(tb):.3f}  "
                  f"B/A {statistics.median(ratios):.3f} [{q[0]:.3f}–{q[2]:.3f}]", flush=True)
    for w in workers.values():
        w.close()


if __name__ == "__main__":
    main()
