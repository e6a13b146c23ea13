"""Threads share models safely; memory stays flat over 10⁵ calls."""

import threading
import tracemalloc

import numpy as np

import gait_dyn as gd
from conftest import states


def test_threads_equal_sequential(regular, rng):
    q, v, a = states(regular, rng, 200)
    expected_single = [gd.rnea(regular, q[i], v[i], a[i]) for i in range(200)]
    expected_batch = gd.aba(regular, q, v, gd.rnea(regular, q, v, a))
    results = {}
    errors = []

    def work(k):
        try:
            out = []
            for rep in range(5):
                for i in range(200):
                    out.append(gd.rnea(regular, q[i], v[i], a[i]))
                batch = gd.aba(regular, q, v, gd.rnea(regular, q, v, a))
            results[k] = (out, batch)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert len(results) == 8
    for out, batch in results.values():
        for rep in range(5):
            for i in range(200):
                np.testing.assert_array_equal(out[rep * 200 + i], expected_single[i])
        np.testing.assert_array_equal(batch, expected_batch)


def test_memory_flat_over_1e5_calls(regular):
    q = np.full(regular.nv, 0.1)
    Q = np.full((32, regular.nv), 0.1)
    fext = [gd.ExternalForce("shoulder", [0, 0, 0], [0, 0, 10.0])]
    for _ in range(1000):  # warm caches (interned names, numpy's allocator)
        gd.rnea(regular, q, q, q, fext=fext)
        gd.crba(regular, q)
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    for i in range(100_000):
        gd.rnea(regular, q, q, q)
        if i % 10 == 0:
            gd.rnea(regular, q, q, q, fext=fext)
            gd.crba(regular, q)
            gd.kinetic_energy(regular, q, q)
        if i % 1000 == 0:
            gd.rnea(regular, Q, Q, Q)
            try:
                gd.rnea(regular, q[:3], q, q)
            except gd.InputError:
                pass
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    growth = sum(s.size_diff for s in after.compare_to(before, "filename"))
    assert growth < 64 * 1024, f"memory grew by {growth} bytes over 1e5 calls"
