"""limbkin vs Pinocchio (and dynibo, if installed) from Python, same states, one run.

Usage: ``python benches/compare.py [--states N] [--batch B] [--rounds R] [--json PATH]
[--no-rust] [--verbose]`` (``make compare``).

For each robot (example-robot-data's UR5, Panda arm and xArm7) and algorithm, the
libraries compute the same N random states (every entry of q, q̇, q̈ uniform in [-1, 1],
generated ahead), in alternating rounds; each figure is the median over the rounds of
the mean time per call of one loop over all states. Within a round the single-call loops
run on one CPU in the order Pinocchio, limbkin, limbkin ``out=``, (dynibo,) limbkin
``out=``, limbkin, Pinocchio, and a round's ratio is that of the sums, so that a drift of
the machine's speed during the round cancels (this VM's speed drifts by 2× within
seconds); the ratio printed is the median of the rounds' ratios.

- **single**: one state per call (``robot.fk(q)``; Pinocchio's ``pin.forwardKinematics``
  + ``pin.updateFramePlacement``, …), limbkin also with ``out=`` (a preallocated result).
  Every loop is a list comprehension that keeps its N results (freed inside the timing), on
  both sides; before 2026-12-25 Pinocchio's fk and J̇ loops kept none.
  Ratio = limbkin / Pinocchio; target ≤ 0.5, never > 1.
- **batch**: one limbkin call on a (B, dof) batch (GIL released, both cores), µs per state
  and states per second, the median of 11 calls in a row (the first call of each round,
  which may find the other core asleep, is recorded as ``batch_cold``); against Pinocchio's per-state loop and against limbkin's
  single-thread Rust time for the same algorithm (the ``timings`` binary of
  ``make bench-cpp``, same URDF, kept loaded in ``--serve`` mode and timed on as many
  states right after the batches of each round, unless ``--no-rust``). Targets: FK + Jacobian
  ≥ 10 M states/s; batched rnea, aba, mass_matrix ≤ 0.6 × single-thread Rust per state.
- **the machine's limit** for the fused ``fk_jacobian`` batch: the same kernel in Rust,
  writing the same rows, on one thread and on every CPU (``timings``' ``fk_jacobian`` and
  ``fk_jacobian_all``), right after the fused batch of each round; printed as states per
  second and as the Python batch's time over the all-CPU Rust time.

Prints the tables and writes ``benches/results/latest.json`` (machine, versions, every
figure); BENCHMARKS.md keeps dated runs. Before timing, every algorithm's result is
checked against Pinocchio's on a few states (1e-9), so the loops time the same maths.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Tuple

import numpy as np
import pinocchio as pin

import limbkin

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python" / "tests"))
from robots_catalog import CATALOG  # noqa: E402
from pin_oracle import pinocchio_chain  # noqa: E402

try:  # optional third library (https://pypi.org/project/dynibo/)
    import dynibo  # type: ignore[import-not-found]
except ImportError:  # pragma: no cover - optional
    dynibo = None

ROBOTS = ("ur5", "panda", "xarm7")
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
Loop = Callable[[], object]


def mean_call_time(fn: Loop, calls: int) -> float:
    """µs per call of ``fn`` (a loop over ``calls`` states)."""
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) / calls * 1e6


#: Back-to-back batch calls per round; the round's figure is their median.
BATCH_REPEATS = 11


def batch_call_time(fn: Loop, calls: int) -> float:
    """µs per state of a batched call ``fn`` (``calls`` states): the median of
    :data:`BATCH_REPEATS` calls in a row. A batch that follows seconds of single-threaded
    work finds the other core's worker asleep (on a VM its virtual CPU descheduled), and
    waking it costs up to ~0.5 ms, a third of a 10,000-state call; code that calls batches
    in a loop pays it once. Both figures are recorded: ``batch`` (warm) and ``batch_cold``
    (the first call of the round)."""
    times = []
    for _ in range(BATCH_REPEATS):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) / calls * 1e6)
    return statistics.median(times)


@contextlib.contextmanager
def one_cpu() -> Iterator[None]:
    """The calling thread on one CPU (the last it may use) for the block; threads made
    before (the batches' workers) keep theirs."""
    if not hasattr(os, "sched_setaffinity"):
        yield
        return
    allowed = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {max(allowed)})
    try:
        yield
    finally:
        os.sched_setaffinity(0, allowed)


class RustServer:
    """limbkin's single-thread Rust (the ``timings`` binary of ``make bench-cpp``, same URDF)
    in ``--serve`` mode: ``time(NAME, count)`` is its µs per call of NAME over ``count`` of
    its own 100,000 random states (the next ones each time). Timed between the batches of
    the same round, so that a batch and its reference see the same machine (a shared VM's
    speed drifts by 2x over tenths of a second)."""

    def __init__(self, urdf: Path, tip: str, base: Optional[str]) -> None:
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "limbkin-benches", "--bin", "timings"],
                       cwd=ROOT, check=True, timeout=900)
        args = [str(urdf), tip] + ([base] if base else []) + ["--states", "100000", "--serve"]
        self.proc = subprocess.Popen([str(ROOT / "target" / "release" / "timings"), *args],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.k0 = 0

    def time(self, name: str, count: int) -> float:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write(f"{name} {self.k0} {count}\n")
        self.proc.stdin.flush()
        self.k0 = (self.k0 + count) % 100_000
        return float(self.proc.stdout.readline())

    def close(self) -> None:
        if self.proc.stdin:
            self.proc.stdin.close()
        self.proc.wait(timeout=30)


def rust_server(urdf: Path, tip: str, base: Optional[str]) -> Optional[RustServer]:
    try:
        return RustServer(urdf, tip, base)
    except (OSError, subprocess.SubprocessError) as e:
        print(f"(no single-thread Rust reference: {e})")
        return None


class Case:
    """One algorithm: Pinocchio's loop, limbkin's loops (single, out=, batch), dynibo's."""

    def __init__(self, name: str, pin_loop: Loop, lk_single: Loop, lk_out: Optional[Loop],
                 lk_batch: Optional[Loop], lk_batch_out: Optional[Loop], dyn_loop: Optional[Loop],
                 rust: Optional[str]) -> None:
        self.name, self.pin_loop, self.lk_single, self.lk_out = name, pin_loop, lk_single, lk_out
        self.lk_batch, self.lk_batch_out, self.dyn_loop, self.rust = lk_batch, lk_batch_out, dyn_loop, rust


def check_same(name: str, a: Any, b: Any) -> None:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    err = np.abs(a - b).max() / max(1.0, np.abs(b).max())
    if not err < 1e-9:
        raise SystemExit(f"compare.py: {name}: limbkin and the reference differ by {err:.3g}")


def robot_cases(rid: str, n: int, batch: int) -> Tuple[List[Case], Any, Dict[str, Any], Loop]:
    entry = {e.id: e for e in CATALOG}[rid]
    chain = pinocchio_chain(entry)
    model, data, fid = chain.model, chain.data, chain.tip_fid
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", limbkin.ModelWarning)
        robot = limbkin.Robot.from_urdf(str(entry.urdf), base=entry.base, tip=entry.tip)
    dof = robot.dof
    rng = np.random.default_rng(42)
    Q, QD, QDD = (rng.uniform(-1.0, 1.0, (n, dof)) for _ in range(3))
    QP = [chain.to_pin_q(q) for q in Q]
    q_rows, qd_rows, qdd_rows = list(Q), list(QD), list(QDD)
    QB, QDB, QDDB = Q[:batch].copy(), QD[:batch].copy(), QDD[:batch].copy()

    # correctness first: the loops below must time the same maths
    for k in range(5):
        q, v, a, qp = Q[k], QD[k], QDD[k], QP[k]
        check_same("fk", robot.fk(q), chain.fk(q))
        check_same("jacobian", robot.jacobian(q), chain.jacobian(q, "local_world_aligned"))
        check_same("jacobian_dot", robot.jacobian_dot(q, v), chain.jacobian_dot(q, v, "local_world_aligned"))
        check_same("rnea", robot.rnea(q, v, a), pin.rnea(model, data, qp, v, a))
        check_same("aba", robot.aba(q, v, a), pin.aba(model, data, qp, v, a))
        check_same("gravity", robot.gravity_torques(q), pin.computeGeneralizedGravity(model, data, qp))
        m = pin.crba(model, data, qp)
        check_same("crba", np.triu(robot.mass_matrix(q)), np.triu(m))

    out16, out6n = np.empty((4, 4)), np.empty((6, dof))
    out_n, out_nn = np.empty(dof), np.empty((dof, dof))
    b16, b6n = np.empty((batch, 4, 4)), np.empty((batch, 6, dof))
    b_n, b_nn = np.empty((batch, dof)), np.empty((batch, dof, dof))

    # every loop keeps its results, as a user's list comprehension does; the two-call
    # Pinocchio loops keep the second call's. Their `if` makes the first call and is always
    # true (forwardKinematics returns None, computeJointJacobiansTimeVariation an array): a
    # comparison per state, cheaper than a tuple or an append. Checked below.
    def pin_fk() -> List[Any]:
        return [pin.updateFramePlacement(model, data, fid) for qp in QP
                if pin.forwardKinematics(model, data, qp) is None]

    def pin_jdot() -> List[Any]:
        return [pin.getFrameJacobianTimeVariation(model, data, fid, LWA) for qp, v in zip(QP, qd_rows)
                if pin.computeJointJacobiansTimeVariation(model, data, qp, v) is not None]

    for loop, name in ((pin_fk, "fk"), (pin_jdot, "jacobian_dot")):
        kept = loop()
        if len(kept) != n:
            raise SystemExit(f"compare.py: Pinocchio's {name} loop kept {len(kept)} of {n} results")
        check_same(name, kept[3].homogeneous if name == "fk" else kept[3],
                   robot.fk(Q[3]) if name == "fk" else robot.jacobian_dot(Q[3], QD[3]))

    cases = [
        Case("fk", pin_fk,
             lambda: [robot.fk(q) for q in q_rows], lambda: [robot.fk(q, out=out16) for q in q_rows],
             lambda: robot.fk(QB), lambda: robot.fk(QB, out=b16), None, "fk"),
        Case("jacobian",
             lambda: [pin.computeFrameJacobian(model, data, qp, fid, LWA) for qp in QP],
             lambda: [robot.jacobian(q) for q in q_rows],
             lambda: [robot.jacobian(q, out=out6n) for q in q_rows],
             lambda: robot.jacobian(QB), lambda: robot.jacobian(QB, out=b6n), None, "jacobian"),
        Case("jacobian_dot", pin_jdot,
             lambda: [robot.jacobian_dot(q, v) for q, v in zip(q_rows, qd_rows)],
             lambda: [robot.jacobian_dot(q, v, out=out6n) for q, v in zip(q_rows, qd_rows)],
             lambda: robot.jacobian_dot(QB, QDB), lambda: robot.jacobian_dot(QB, QDB, out=b6n), None,
             "jacobian_dot"),
        Case("rnea",
             lambda: [pin.rnea(model, data, qp, v, a) for qp, v, a in zip(QP, qd_rows, qdd_rows)],
             lambda: [robot.rnea(q, v, a) for q, v, a in zip(q_rows, qd_rows, qdd_rows)],
             lambda: [robot.rnea(q, v, a, out=out_n) for q, v, a in zip(q_rows, qd_rows, qdd_rows)],
             lambda: robot.rnea(QB, QDB, QDDB), lambda: robot.rnea(QB, QDB, QDDB, out=b_n), None, "rnea"),
        Case("gravity",
             lambda: [pin.computeGeneralizedGravity(model, data, qp) for qp in QP],
             lambda: [robot.gravity_torques(q) for q in q_rows],
             lambda: [robot.gravity_torques(q, out=out_n) for q in q_rows],
             lambda: robot.gravity_torques(QB), lambda: robot.gravity_torques(QB, out=b_n), None, "gravity"),
        Case("nonlinear_effects",
             lambda: [pin.nonLinearEffects(model, data, qp, v) for qp, v in zip(QP, qd_rows)],
             lambda: [robot.nonlinear_effects(q, v) for q, v in zip(q_rows, qd_rows)],
             lambda: [robot.nonlinear_effects(q, v, out=out_n) for q, v in zip(q_rows, qd_rows)],
             lambda: robot.nonlinear_effects(QB, QDB), lambda: robot.nonlinear_effects(QB, QDB, out=b_n),
             None, None),
        # Pinocchio's crba and computeMinverse fill the upper triangle only; limbkin the full matrix
        Case("crba",
             lambda: [pin.crba(model, data, qp) for qp in QP],
             lambda: [robot.mass_matrix(q) for q in q_rows],
             lambda: [robot.mass_matrix(q, out=out_nn) for q in q_rows],
             lambda: robot.mass_matrix(QB), lambda: robot.mass_matrix(QB, out=b_nn), None, "crba"),
        Case("aba",
             lambda: [pin.aba(model, data, qp, v, a) for qp, v, a in zip(QP, qd_rows, qdd_rows)],
             lambda: [robot.aba(q, v, a) for q, v, a in zip(q_rows, qd_rows, qdd_rows)],
             lambda: [robot.aba(q, v, a, out=out_n) for q, v, a in zip(q_rows, qd_rows, qdd_rows)],
             lambda: robot.aba(QB, QDB, QDDB), lambda: robot.aba(QB, QDB, QDDB, out=b_n), None, "aba"),
        Case("minv",
             lambda: [pin.computeMinverse(model, data, qp) for qp in QP],
             lambda: [robot.minv(q) for q in q_rows],
             lambda: [robot.minv(q, out=out_nn) for q in q_rows],
             lambda: robot.minv(QB), lambda: robot.minv(QB, out=b_nn), None,
             # the Rust reference runs what minv's default "auto" does
             "minv_cholesky" if dof <= 8 else "minv"),
        Case("coriolis",
             lambda: [pin.computeCoriolisMatrix(model, data, qp, v) for qp, v in zip(QP, qd_rows)],
             lambda: [robot.coriolis_matrix(q, v) for q, v in zip(q_rows, qd_rows)],
             lambda: [robot.coriolis_matrix(q, v, out=out_nn) for q, v in zip(q_rows, qd_rows)],
             lambda: robot.coriolis_matrix(QB, QDB), lambda: robot.coriolis_matrix(QB, QDB, out=b_nn),
             None, "coriolis"),
    ]
    d = None
    if dynibo is not None:
        try:
            d = dynibo.Robot.from_urdf(str(entry.urdf))
        except dynibo.DyniboError as e:
            print(f"(dynibo cannot load {entry.urdf.name}: {e})")
    if d is not None:
        tid = d.link_id(entry.tip)
        dyn_loops = {
            "fk": lambda: [d.forward_kinematics(q, tid) for q in q_rows],
            "jacobian": lambda: [d.jacobian(q, tid) for q in q_rows],
            "jacobian_dot": lambda: [d.jacobian_derivative(q, v, tid) for q, v in zip(q_rows, qd_rows)],
            "rnea": lambda: [d.inverse_dynamics(q, v, a) for q, v, a in zip(q_rows, qd_rows, qdd_rows)],
            "gravity": lambda: [d.gravity(q) for q in q_rows],
            "nonlinear_effects": lambda: [d.velocity_product_forces(q, v) for q, v in zip(q_rows, qd_rows)],
            "crba": lambda: [d.mass_matrix(q) for q in q_rows],
            "aba": lambda: [d.forward_dynamics(q, v, a) for q, v, a in zip(q_rows, qd_rows, qdd_rows)],
        }
        # dynibo's conventions, checked where they are known: M as is, the Jacobian
        # column-major [angular; linear] in base axes
        check_same("dynibo mass_matrix", np.asarray(d.mass_matrix(Q[0])).reshape(dof, dof),
                   robot.mass_matrix(Q[0]))
        if entry.base == _urdf_root(entry.urdf):  # dynibo's poses are in the URDF root's frame
            jd = np.asarray(d.jacobian(Q[0], tid)).reshape(6, dof, order="F")
            check_same("dynibo jacobian", np.vstack([jd[3:], jd[:3]]), robot.jacobian(Q[0]))
        for c in cases:
            c.dyn_loop = dyn_loops.get(c.name)
    info = {"dof": dof, "urdf": str(entry.urdf.relative_to(entry.urdf.parents[3])), "base": entry.base,
            "tip": entry.tip}
    return cases, (entry.urdf, entry.tip, entry.base), info, lambda: robot.fk_jacobian(QB)


def _urdf_root(urdf: Path) -> str:
    """The root link of a URDF (dynibo's chains start there)."""
    import xml.etree.ElementTree as ET

    tree = ET.parse(urdf).getroot()
    children = {j.find("child").get("link") for j in tree.findall("joint")}  # type: ignore[union-attr]
    return next(str(link.get("name")) for link in tree.findall("link") if link.get("name") not in children)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--states", type=int, default=10000, help="states per single-call loop")
    ap.add_argument("--batch", type=int, default=10000, help="states per batched call")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--json", type=Path, default=ROOT / "benches" / "results" / "latest.json")
    ap.add_argument("--no-rust", action="store_true", help="skip the single-thread Rust reference")
    ap.add_argument("--verbose", action="store_true", help="print every round's single-call loop times")
    args = ap.parse_args()
    n, batch, rounds = args.states, min(args.batch, args.states), args.rounds
    load = os.getloadavg()[0]
    print(f"limbkin {limbkin.__version__} vs pinocchio {pin.__version__}"
          + (f" and dynibo {dynibo.__version__}" if dynibo else "")
          + f"; python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} cores, load {load:.2f}")
    print(f"{n} states per single-call loop, batches of {batch}; medians of {rounds} alternating rounds; µs")
    report: Dict[str, Any] = {
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "machine": {"python": platform.python_version(), "machine": platform.machine(),
                    "processor": _cpu_name(), "cores": os.cpu_count(), "load": load},
        "versions": {"limbkin": limbkin.__version__, "pinocchio": pin.__version__,
                     "dynibo": dynibo.__version__ if dynibo else None},
        "protocol": {"states": n, "batch": batch, "rounds": rounds}, "robots": {},
    }
    for rid in ROBOTS:
        cases, (urdf, tip, base), info, fused = robot_cases(rid, n, batch)
        server = None if args.no_rust else rust_server(urdf, tip, base)
        samples: Dict[Tuple[str, str], List[float]] = {}
        for c in cases:  # warm-up round, not counted (first-call costs, caches, page faults)
            for fn in (c.pin_loop, c.lk_single, c.lk_out, c.dyn_loop, c.lk_batch, c.lk_batch_out):
                if fn is not None:
                    fn()
        for _ in range(rounds):
            for c in cases:
                t: Dict[str, float] = {}
                # single calls in the order pin, limbkin, limbkin out=, (dynibo,) out=, limbkin,
                # pin on one CPU: a drift of the machine's speed during the sequence cancels in
                # the ratios of the sums (as ABBA bursts do in make bench-cpp), and a loop
                # cannot move between CPUs half-way
                with one_cpu():
                    seq = [("pin", c.pin_loop), ("single", c.lk_single), ("out", c.lk_out),
                           ("dynibo", c.dyn_loop), ("out", c.lk_out), ("single", c.lk_single),
                           ("pin", c.pin_loop)]
                    runs: Dict[str, List[float]] = {}
                    for kind, fn in seq:
                        if fn is not None:
                            runs.setdefault(kind, []).append(mean_call_time(fn, n))
                if args.verbose:
                    print(f"  {rid} {c.name}: " + ", ".join(
                        f"{k} {' '.join(f'{x:.3f}' for x in v)}" for k, v in runs.items()))
                for kind, values in runs.items():
                    t[kind] = statistics.fmean(values)
                    samples.setdefault((c.name, kind), []).append(t[kind])
                for kind, fn, calls in [("batch_cold", c.lk_batch, batch), ("batch", c.lk_batch, batch),
                                        ("batch_out", c.lk_batch_out, batch)]:
                    if fn is not None:
                        timer = batch_call_time if kind in ("batch", "batch_out") else mean_call_time
                        t[kind] = timer(fn, calls)
                        samples.setdefault((c.name, kind), []).append(t[kind])
                if server is not None and c.rust:
                    t["rust"] = server.time(c.rust, batch)
                    samples.setdefault((c.name, "rust"), []).append(t["rust"])
                # the ratios of each round (its loops and batches ran back to back)
                samples.setdefault((c.name, "ratio"), []).append(t["single"] / t["pin"])
                samples.setdefault((c.name, "ratio_out"), []).append(t["out"] / t["pin"])
                if "rust" in t:
                    b = min(t["batch"], t["batch_out"])
                    samples.setdefault((c.name, "vs_rust"), []).append(b / t["rust"])
            fused_batch = batch_call_time(fused, batch)
            samples.setdefault(("fk_jacobian", "batch"), []).append(fused_batch)
            if server is not None:
                # the same kernel in Rust on one thread and on every CPU, right after: the
                # machine's limit for this batch as the round sees the machine
                for kind, name in (("rust_all", "fk_jacobian_all"), ("rust", "fk_jacobian")):
                    samples.setdefault(("fk_jacobian", kind), []).append(server.time(name, batch))
                samples.setdefault(("fk_jacobian", "vs_rust_all"), []).append(
                    fused_batch / samples[("fk_jacobian", "rust_all")][-1])
        if server is not None:
            server.close()
        med = {k: statistics.median(v) for k, v in samples.items()}
        rows = {}
        print(f"\n{rid} ({info['dof']} joints, tip {tip})")
        print(f"{'algorithm':<18} {'pin':>7} {'limbkin':>8} {'ratio':>6} {'out=':>7} {'ratio':>6}"
              + (f" {'dynibo':>7}" if dynibo else "")
              + f" | {'batch/state':>11} {'M states/s':>10} {'vs pin':>6} {'Rust 1-thr':>10} {'vs Rust':>7}"
              + f" {'cold':>7}")
        for c in cases:
            p, s, o = med[(c.name, "pin")], med[(c.name, "single")], med[(c.name, "out")]
            b = min(med[(c.name, "batch")], med[(c.name, "batch_out")])
            r, vr = med.get((c.name, "rust")), med.get((c.name, "vs_rust"))
            dy = med.get((c.name, "dynibo"))
            ratio, ratio_out = med[(c.name, "ratio")], med[(c.name, "ratio_out")]
            rows[c.name] = {"pinocchio_us": p, "limbkin_us": s, "limbkin_out_us": o, "dynibo_us": dy,
                            "ratio": ratio, "ratio_out": ratio_out,
                            "ratio_rounds": samples[(c.name, "ratio")],
                            "ratio_out_rounds": samples[(c.name, "ratio_out")], "batch_us_per_state": med[(c.name, "batch")],
                            "batch_out_us_per_state": med[(c.name, "batch_out")],
                            "batch_cold_us_per_state": med[(c.name, "batch_cold")], "rust_single_thread_us": r,
                            "batch_vs_rust": vr}
            print(f"{c.name:<18} {p:>7.3f} {s:>8.3f} {ratio:>6.2f} {o:>7.3f} {ratio_out:>6.2f}"
                  + (f" {dy:>7.3f}" if dynibo and dy else (f" {'':>7}" if dynibo else ""))
                  + f" | {b:>11.4f} {1 / b:>10.2f} {b / p:>6.3f} "
                  + (f"{r:>10.3f} {vr:>7.2f}" if r and vr else f"{'':>10} {'':>7}")
                  + f" {med[(c.name, 'batch_cold')]:>7.4f}")
        fkj = min(med[("fk", "batch")], med[("fk", "batch_out")]) + min(
            med[("jacobian", "batch")], med[("jacobian", "batch_out")])
        fused = med[("fk_jacobian", "batch")]
        print(f"FK + Jacobian, batched: two calls {fkj:.4f} µs per state = {1 / fkj:.2f} M states/s; "
              f"fused fk_jacobian {fused:.4f} µs = {1 / fused:.2f} M states/s (target ≥ 10)")
        limit: Dict[str, Optional[float]] = {k: med.get(("fk_jacobian", k))
                                             for k in ("rust", "rust_all", "vs_rust_all")}
        if limit["rust_all"] and limit["rust"] and limit["vs_rust_all"]:
            print(f"  the same kernel in Rust, same rounds: one thread {1 / limit['rust']:.2f} M states/s, "
                  f"all {os.cpu_count()} CPUs {1 / limit['rust_all']:.2f} M states/s (the machine's limit); "
                  f"the Python batch takes {limit['vs_rust_all']:.2f} × its time")
        report["robots"][rid] = {**info, "algorithms": rows, "fk_plus_jacobian_batch_M_states_per_s": 1 / fkj,
                                 "fk_jacobian_fused_batch_M_states_per_s": 1 / fused,
                                 "fk_jacobian_rust_one_thread_M_states_per_s":
                                     1 / limit["rust"] if limit["rust"] else None,
                                 "fk_jacobian_rust_all_cpus_M_states_per_s":
                                     1 / limit["rust_all"] if limit["rust_all"] else None,
                                 "fk_jacobian_fused_batch_vs_rust_all_cpus": limit["vs_rust_all"],
                                 "rust_single_thread_us": {c.rust: med[(c.name, "rust")] for c in cases
                                                           if (c.name, "rust") in med}}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(report, indent=1) + "\n")
    print(f"\nwrote {args.json}")


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


if __name__ == "__main__":
    main()
