"""The memory of small results (crates/limbkin-py/src/result_memory.rs): numpy arrays that
own blocks from a per-thread pool, freed and resized through numpy's per-array memory
handler (NEP 49). Everything numpy does with an array's own memory must work on them,
on any thread, and every block must come back."""

from __future__ import annotations

import copy
import pickle
import threading

import limbkin
import numpy as np
import pytest
from limbkin import Robot

#: this thread's pool: (blocks out, free blocks kept, bytes kept)
pool = limbkin._limbkin._result_memory
#: result_memory.rs: the largest pooled block and the bytes a thread keeps
POOLED = 4096
CACHE_LIMIT = 32 << 20


def handler_name(a: np.ndarray) -> str:
    multiarray = getattr(np, "_core", None) or np.core  # numpy 2 / numpy 1
    return str(multiarray.multiarray.get_handler_name(a))


@pytest.fixture(scope="module")
def ur5() -> Robot:
    return limbkin.robots.ur5()


def test_small_results_use_the_pool_and_large_ones_numpys_memory(ur5: Robot) -> None:
    q = np.linspace(-1.0, 1.0, 6)
    single = ur5.fk(q)
    assert handler_name(single) == "limbkin_results"
    small_batch = ur5.fk(np.tile(q, (3, 1)))  # 3 × 128 bytes: pooled
    assert handler_name(small_batch) == "limbkin_results"
    big_batch = ur5.fk(np.tile(q, (1000, 1)))  # 128 kB: numpy's own
    assert handler_name(big_batch) != "limbkin_results"
    assert np.array_equal(small_batch[1], single) and np.array_equal(big_batch[999], single)
    # with out=, nothing new is made
    out = np.empty((4, 4))
    assert ur5.fk(q, out=out) is out and handler_name(out) != "limbkin_results"


def test_blocks_are_reused_and_the_kept_bytes_are_capped(ur5: Robot) -> None:
    q = np.zeros(6)
    out0, _, _ = pool()
    results = [ur5.fk(q) for _ in range(100)]
    assert pool()[0] == out0 + 100
    del results
    out1, kept1, bytes1 = pool()
    assert out1 == out0 and kept1 >= 100
    # the next results take the kept blocks
    results = [ur5.fk(q) for _ in range(100)]
    assert pool()[1] == kept1 - 100 and pool()[2] < bytes1
    del results
    # 10,000 results of 31 poses (blocks of 3,984 bytes: 40 MB): freed, at most CACHE_LIMIT
    # is kept
    q31 = np.zeros((31, 6))
    results = [ur5.fk(q31) for _ in range(10_000)]
    assert handler_name(results[0]) == "limbkin_results"
    del results
    _, _, kept_bytes = pool()
    assert CACHE_LIMIT - POOLED < kept_bytes <= CACHE_LIMIT


def test_resize_copy_pickle_and_views_of_a_pooled_result(ur5: Robot) -> None:
    m = ur5.mass_matrix(np.linspace(-1.0, 1.0, 6))
    want = m.copy()
    view = m[1:3, 2:]
    assert view.base is m
    del m  # the view keeps the block alive
    assert np.array_equal(view, want[1:3, 2:])
    m = ur5.mass_matrix(np.linspace(-1.0, 1.0, 6))
    # grow within the block, beyond it, beyond the pooled sizes, and shrink: the handler's
    # realloc keeps the entries
    for size in (40, 100, 2 * POOLED, 10):
        m.resize((size,), refcheck=False)
        assert np.array_equal(m[:10], want.ravel()[:10])
        m[-1] = 7.0
        assert handler_name(m) == "limbkin_results"
    m.resize((0,), refcheck=False)
    assert m.size == 0
    m.resize((36,), refcheck=False)
    m[:] = want.ravel()
    assert np.array_equal(m.reshape(6, 6), want)
    for c in (copy.copy(m), copy.deepcopy(m), pickle.loads(pickle.dumps(m)), np.array(m)):
        assert np.array_equal(c, m) and not np.shares_memory(c, m)


def test_results_freed_on_another_thread_and_made_on_many(ur5: Robot) -> None:
    """A block made on one thread and freed on another goes to the freeing thread's pool;
    single calls on several threads at once each use their own."""
    q = np.linspace(-1.0, 1.0, 6)
    want = ur5.jacobian(q)
    results = [ur5.jacobian(q) for _ in range(500)]
    out_main = pool()[0]
    seen: dict[str, object] = {}

    def free_them() -> None:
        before = pool()
        results.clear()  # the arrays die on this thread
        seen["pool"] = (before, pool())

    t = threading.Thread(target=free_them)
    t.start()
    t.join()
    (out_before, kept_before, _), (out_after, kept_after, _) = seen["pool"]  # type: ignore[misc]
    assert out_after == out_before - 500 and kept_after == kept_before + 500
    assert pool()[0] == out_main  # the main thread's count is not touched

    errors: list[BaseException] = []

    def work() -> None:
        try:
            for _ in range(2000):
                r = ur5.jacobian(q)
                assert np.array_equal(r, want)
        except BaseException as e:  # noqa: BLE001 (reported below)
            errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors


def test_the_buffer_protocol_and_numpy_functions_on_a_pooled_result(ur5: Robot) -> None:
    r = ur5.fk(np.zeros(6))
    mv = memoryview(r)
    assert mv.shape == (4, 4) and mv.format == "d"
    b = bytes(r)
    del mv
    assert np.array_equal(np.frombuffer(b).reshape(4, 4), r)
    assert np.allclose(np.linalg.inv(np.linalg.inv(r)), r, atol=1e-12)
    r.sort(axis=1)
    assert np.all(np.diff(r, axis=1) >= 0)
