"""Concurrency and resource use: one Robot shared by 8 threads, robots pickled to
multiprocessing workers ("fork" after the parent's rayon pool has run, and "spawn"), and
memory that stays flat over 10**6 calls.

Every result must equal the serial result bit for bit (``np.array_equal``; raised errors:
same type and message). The threaded run and the memory run are child interpreters, so
that a deadlock or a crash fails the test (timeout / exit code) instead of stopping pytest.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import pathlib
import pickle
import subprocess
import sys
import textwrap
import threading
import time
import warnings
from typing import Any, Callable

import numpy as np
import pytest

import limbkin
from limbkin import Robot

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
PANDA = ("tests/models/panda.urdf", "panda_link0", "panda_hand")  # relative to ROOT
ROWS = 1000  # a batch: >= 256 rows, the parallel (rayon) path
ROUNDS = 6  # each of the 8 threads runs every task this many times
START_METHODS = [m for m in ("fork", "spawn") if m in multiprocessing.get_all_start_methods()]


def panda() -> Robot:
    path, base, tip = PANDA
    return Robot.from_urdf(str(ROOT / path), base=base, tip=tip)


def robots() -> dict[str, Robot]:
    return {"panda": panda(), "puma": limbkin.robots.puma560()}


# ------------------------------------------------------------------------- the work


class Flip:
    """A torque callback (Python, called from Rust with the GIL): a sign-alternating PD."""

    def __init__(self, q_ref: np.ndarray) -> None:
        self.q_ref = q_ref

    def __call__(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return 5.0 * (self.q_ref - q) - 0.5 * qd + (0.1 if int(t * 1000) % 2 else -0.1)


def tasks(r: Robot, seed: int) -> dict[str, Callable[[Robot], Any]]:
    """Name -> call on a robot, with fixed inputs (the same robot kind gives the same result)."""
    q1 = r.random_configuration(seed=seed)
    qd1 = np.random.default_rng(seed).uniform(-1.0, 1.0, r.dof)
    qb = r.random_configuration(ROWS, seed=seed + 1)
    qdb = np.random.default_rng(seed + 2).uniform(-1.0, 1.0, qb.shape)
    qddb = np.random.default_rng(seed + 3).uniform(-1.0, 1.0, qb.shape)
    wrench = np.random.default_rng(seed + 4).uniform(-2.0, 2.0, (ROWS, 6))
    targets = r.fk(r.random_configuration(6, seed=seed + 5))
    bad = np.full(r.dof, np.nan)
    tip = r.frame_names[r.dof - 2]
    return {
        "fk": lambda r: r.fk(q1),
        "fk_batch": lambda r: r.fk(qb),
        "fk_batch_out": lambda r: r.fk(qb, out=np.empty((ROWS, 4, 4))),
        "fk_frame_batch": lambda r: r.fk(qb, frame=tip),
        "jacobian": lambda r: r.jacobian(q1, reference="world"),
        "jacobian_batch": lambda r: r.jacobian(qb, frame=tip, reference="local"),
        "fk_jacobian_batch": lambda r: r.fk_jacobian(qb),
        "rnea": lambda r: r.rnea(q1, qd1, qd1),
        "rnea_batch_f_ext": lambda r: r.rnea(qb, qdb, qddb, f_ext={r.tip_name: wrench}),
        "aba": lambda r: r.aba(q1, qd1, qd1),
        "aba_batch": lambda r: r.aba(qb, qdb, qddb),
        "mass_matrix": lambda r: r.mass_matrix(q1),
        "mass_matrix_batch": lambda r: r.mass_matrix(qb),
        "minv_batch": lambda r: r.minv(qb[:300], method="cholesky"),
        "manipulability_batch": lambda r: r.manipulability(qb),
        "joint_velocities_batch": lambda r: r.joint_velocities(qb, 0.01 * wrench, method="adaptive"),
        "ik": lambda r: r.ik(targets[0], seed=1),
        "ik_batch": lambda r: r.ik(targets, seed=2, restarts=5),
        "simulate": lambda r: r.simulate(q1, qd1, 0.02, 1e-3, torque="computed_torque", kp=50.0, kd=10.0, q_ref=q1),
        "simulate_callback": lambda r: r.simulate(q1, qd1, 0.01, 1e-3, torque=Flip(q1)),
        "singularity": lambda r: r.singularity(q1),
        "properties": lambda r: (r.frame_names, r.joint_names, r.lower_limits, r.gravity, r.tool, r.total_mass),
        "pickle_round_trip": lambda r: pickle.loads(pickle.dumps(r)).fk(qb[:10]),
        "raises_nan": lambda r: r.fk(bad),
        "raises_frame": lambda r: r.jacobian(qb, frame="panda_lnk7"),
    }


def run(call: Callable[[Robot], Any], r: Robot) -> Any:
    """The result, or ("raised", type name, message)."""
    try:
        return call(r)
    except Exception as e:  # a BaseException (a Rust panic) is left to fail the run
        return ("raised", type(e).__name__, str(e))


def same(a: Any, b: Any) -> bool:
    """Bit-for-bit equality of results (arrays, tuples, dicts, dataclasses, numbers)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.dtype == b.dtype
                and a.shape == b.shape and np.array_equal(a, b))
    if isinstance(a, (tuple, list)):
        return type(a) is type(b) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if hasattr(a, "__dataclass_fields__"):
        return type(a) is type(b) and all(same(getattr(a, f), getattr(b, f)) for f in a.__dataclass_fields__)
    return type(a) is type(b) and a == b


# ---------------------------------------------------------------- (a) 8 threads

THREADS_CHILD = """
import json, sys, threading, time
sys.path.insert(0, {here!r})
import numpy as np
import test_concurrency as tc

THREADS, ROUNDS = 8, {rounds}
out = {{}}
for key, robot in tc.robots().items():
    work = tc.tasks(robot, seed=11)
    names = sorted(work)
    serial = {{name: tc.run(work[name], robot) for name in names}}
    assert serial["raises_nan"][0] == "raised" and serial["raises_frame"][1] == "KeyError", serial["raises_nan"]
    barrier = threading.Barrier(THREADS)
    mismatches, counts = [], [0] * THREADS

    def worker(k):
        barrier.wait()
        for i in range(ROUNDS * len(names)):
            name = names[(7 * k + 3 * i) % len(names)]  # every thread its own order
            got = tc.run(work[name], robot)
            counts[k] += 1
            if not tc.same(got, serial[name]):
                mismatches.append([k, i, name, repr(got)[:300], repr(serial[name])[:300]])

    t0 = time.perf_counter()
    threads = [threading.Thread(target=worker, args=(k,)) for k in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    out[key] = {{"calls": sum(counts), "mismatches": mismatches, "tasks": names,
                 "seconds": round(time.perf_counter() - t0, 2)}}
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def threaded() -> dict[str, Any]:
    code = THREADS_CHILD.format(here=str(HERE), rounds=ROUNDS)
    try:
        done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=240)
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"8 threads on one robot: no result after {e.timeout} s (a deadlock?)")
    assert done.returncode == 0, f"exit code {done.returncode}: {done.stderr[-3000:]}"
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("robot", ["panda", "puma"])
def test_8_threads_on_one_robot_give_the_serial_results(threaded: dict[str, Any], robot: str) -> None:
    report = threaded[robot]
    assert report["calls"] == 8 * ROUNDS * len(report["tasks"])
    assert not report["mismatches"], f"{len(report['mismatches'])} results differ from the serial ones, e.g. " \
                                     f"{report['mismatches'][:3]}"


# ------------------------------------------------------- (b) multiprocessing workers


def work_in_worker(args: tuple[Robot, str, int]) -> tuple[str, Any, int]:
    """In a worker: the task on the robot it received pickled (and its pid)."""
    robot, name, seed = args
    return name, run(tasks(robot, seed)[name], robot), os.getpid()


def big_batch_in_worker(robot: Robot) -> np.ndarray:
    """In a worker: a batch long enough for the interruptible worker path (>= 16,384 rows)."""
    return robot.fk(robot.random_configuration(20_000, seed=7))


@pytest.mark.parametrize("method", START_METHODS)
@pytest.mark.parametrize("key", ["panda", "puma"])
def test_pickled_robots_in_worker_processes_give_the_parents_results(method: str, key: str) -> None:
    robot = robots()[key]
    work = tasks(robot, seed=5)
    expected = {name: run(work[name], robot) for name in work}  # batched: this process ran rayon
    big = big_batch_in_worker(robot)
    assert pickle.loads(pickle.dumps(robot)) == robot
    ctx = multiprocessing.get_context(method)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # Python >= 3.12: fork with threads
        with ctx.Pool(2) as pool:
            results = pool.map_async(work_in_worker, [(robot, name, 5) for name in sorted(work)] * 2,
                                     chunksize=1).get(timeout=120)
            bigs = pool.map_async(big_batch_in_worker, [robot, robot]).get(timeout=120)
    assert len({pid for _, _, pid in results}) >= 1 and all(pid != os.getpid() for _, _, pid in results)
    wrong = [name for name, got, _ in results if not same(got, expected[name])]
    assert not wrong, f"results in {method} workers differ from the parent's: {sorted(set(wrong))}"
    for b in bigs:
        assert np.array_equal(b, big)


def fork_child(robot: Robot, conn: Any) -> None:
    q = robot.random_configuration(ROWS, seed=3)
    conn.send((robot.fk(q), robot.mass_matrix(q), robot.fk(robot.random_configuration(20_000, seed=4))))
    conn.close()


@pytest.mark.skipif("fork" not in START_METHODS, reason="no fork")
def test_fork_while_a_batched_call_runs_in_another_thread() -> None:
    """The parent forks while one of its threads is inside a parallel batched call (rayon
    workers busy, locks held): the child's own batched calls must still complete."""
    robot = panda()
    q = robot.random_configuration(ROWS, seed=3)
    expected = (robot.fk(q), robot.mass_matrix(q), robot.fk(robot.random_configuration(20_000, seed=4)))
    busy_q = robot.random_configuration(400_000, seed=9)
    stop = threading.Event()

    def busy() -> None:
        while not stop.is_set():
            robot.mass_matrix(busy_q[:100_000])

    thread = threading.Thread(target=busy)
    thread.start()
    ctx = multiprocessing.get_context("fork")
    failures = []
    try:
        for attempt in range(3):
            time.sleep(0.05)
            parent_end, child_end = ctx.Pipe(duplex=False)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", DeprecationWarning)
                child = ctx.Process(target=fork_child, args=(robot, child_end))
                child.start()
            child_end.close()
            if parent_end.poll(60):
                got = parent_end.recv()
                if not all(np.array_equal(a, b) for a, b in zip(got, expected)):
                    failures.append(f"attempt {attempt}: different results")
            else:
                failures.append(f"attempt {attempt}: the forked child gave no result within 60 s")
            child.join(5)
            if child.is_alive():
                child.kill()
                child.join()
            elif child.exitcode != 0:
                failures.append(f"attempt {attempt}: exit code {child.exitcode}")
    finally:
        stop.set()
        thread.join()
    assert not failures, failures


# --------------------------------------------------------------- (c) flat memory

MEMORY_CHILD = """
import gc, json, os, sys, time
import numpy as np
import limbkin

PAGE = os.sysconf("SC_PAGE_SIZE")
def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE

r = limbkin.Robot.from_urdf("tests/models/panda.urdf", base="panda_link0", tip="panda_hand")
q = r.neutral_configuration()
qd = np.full(7, 0.1)
out44, out6 = np.empty((4, 4)), np.empty((6, 7))
nan = np.full(7, np.nan)
batch, batch_out = r.random_configuration(300, seed=1), np.empty((300, 7))

def raises(f, exc):
    def call():
        try:
            f()
        except exc:
            pass
        else:
            raise AssertionError("no exception")
    return call

CALLS = {{
    "fk(q, out=)": (lambda: r.fk(q, out=out44), {n}),
    "fk(q)": (lambda: r.fk(q), {n}),
    "fk(nan) -> ValueError": (raises(lambda: r.fk(nan), ValueError), {n}),
    "fk(q, frame=unknown) -> KeyError": (raises(lambda: r.fk(q, frame="panda_lnk7"), KeyError), {n}),
    "jacobian(q, out=)": (lambda: r.jacobian(q, out=out6), {n}),
    "rnea(q, qd, qd)": (lambda: r.rnea(q, qd, qd), {n}),
    "gravity_torques(300 rows, out=)": (lambda: r.gravity_torques(batch, out=batch_out), {n} // 100),
}}
report = {{}}
for name, (call, count) in CALLS.items():
    for _ in range(count // 10):  # warm-up: 10**5 calls (10% of the run)
        call()
    gc.collect()
    before = rss()
    t0 = time.perf_counter()
    for _ in range(count):
        call()
    seconds = time.perf_counter() - t0
    gc.collect()
    report[name] = {{"calls": count, "before": before, "after": rss(), "seconds": round(seconds, 2)}}
print(json.dumps(report))
"""
CALLS_PER_KIND = 10**6
MAX_GROWTH = 4 * 2**20  # bytes over the 10**6 calls after the warm-up: 4 bytes a call would show


@pytest.fixture(scope="module")
def memory() -> dict[str, Any]:
    if not pathlib.Path("/proc/self/statm").exists():
        pytest.skip("no /proc/self/statm")
    code = MEMORY_CHILD.format(n=CALLS_PER_KIND)
    try:
        done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"the memory run gave no result after {e.timeout} s")
    assert done.returncode == 0, f"exit code {done.returncode}: {done.stderr[-3000:]}"
    return json.loads(done.stdout.strip().splitlines()[-1])


MEMORY_KINDS = ["fk(q, out=)", "fk(q)", "fk(nan) -> ValueError", "fk(q, frame=unknown) -> KeyError",
                "jacobian(q, out=)", "rnea(q, qd, qd)", "gravity_torques(300 rows, out=)"]


@pytest.mark.parametrize("kind", MEMORY_KINDS)
def test_memory_stays_flat(memory: dict[str, Any], kind: str) -> None:
    m = memory[kind]
    growth = m["after"] - m["before"]
    assert growth < MAX_GROWTH, f"{kind}: RSS grew by {growth / 2**20:.1f} MiB over {m['calls']} calls " \
                                f"(from {m['before'] / 2**20:.1f} MiB)"
