"""Two builds of the ``timings`` binary (``make bench-cpp``'s Rust side), A and B, timed side
by side in alternating bursts.

Usage: ``python benches/ab_rust.py A B [--names fk,jacobian,...] [--rounds R] [--states N]``
(each path a ``timings`` binary, e.g. a copy of ``target/release/timings`` kept before a
change). ``python benches/ab_rust.py A A`` is the control: it reads 1.00 ± 0.02 here.

Both binaries are kept loaded in ``--serve`` mode on one CPU (the last this process may
use), on example-robot-data's UR5, Panda arm and xArm7; every round asks each for one burst
of N states in the order A, B, B, A, so that a drift of the machine's speed cancels. For
each algorithm the figure is the median over the rounds of B's time over A's, with the
middle half of the rounds' ratios.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path
from typing import List

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python" / "tests"))
from robots_catalog import CATALOG  # noqa: E402

ROBOTS = ("ur5", "panda", "xarm7")
NAMES = "fk,jacobian,jacobian_dot,rnea,gravity,crba,aba,minv,coriolis,fk_jacobian"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--names", default=NAMES, help="comma-separated timings names")
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--states", type=int, default=5000, help="states per burst")
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {max(os.sched_getaffinity(0))})  # the children inherit it
    catalog = {e.id: e for e in CATALOG}
    print(f"B / A, µs per call: median over {args.rounds} rounds of bursts A, B, B, A on one CPU "
          f"({args.states} states per burst); middle half of the rounds' ratios in brackets")
    for rid in ROBOTS:
        e = catalog[rid]
        serve = [str(e.urdf), e.tip] + ([e.base] if e.base else []) + ["--serve"]
        procs = {k: subprocess.Popen([str(p), *serve], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     text=True) for k, p in (("a", args.a), ("b", args.b))}

        def burst(k: str, name: str, k0: int) -> float:
            p = procs[k]
            assert p.stdin is not None and p.stdout is not None
            p.stdin.write(f"{name} {k0} {args.states}\n")
            p.stdin.flush()
            reply = p.stdout.readline().strip()
            if reply.startswith("error") or not reply:
                raise SystemExit(f"{[args.a, args.b][k == 'b']}: no timing for {name!r}: {reply}")
            return float(reply)

        for name in args.names.split(","):
            ratios: List[float] = []
            for r in range(args.rounds):
                t = [burst(k, name, r * args.states) for k in ("a", "b", "b", "a")]
                ratios.append((t[1] + t[2]) / (t[0] + t[3]))
            q = statistics.quantiles(ratios, n=4)
            print(f"{rid:6s} {name:14s} B/A {statistics.median(ratios):.3f} [{q[0]:.3f}–{q[2]:.3f}]",
                  flush=True)
        for p in procs.values():
            if p.stdin:
                p.stdin.close()
            p.wait(timeout=30)


if __name__ == "__main__":
    main()
