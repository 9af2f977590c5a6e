"""``solve_chunks``: slices that cover the conditions once, in order, whatever the number of threads."""

from __future__ import annotations

import threading

import pytest
from hypothesis import given
from hypothesis import strategies as st

from aerotool.core.chunks import chunk_slices, solve_chunks, usable_cpus


@given(st.integers(0, 50_000), st.integers(1, 5000), st.integers(1, 8))
def test_slices_cover_once_within_the_chunk(n, chunk, workers):
    parts = chunk_slices(n, chunk, workers)
    covered = [i for p in parts for i in range(p.start, p.stop)]
    assert covered == list(range(n))
    assert all(0 < p.stop - p.start <= chunk for p in parts)
    if parts:
        sizes = [p.stop - p.start for p in parts]
        assert max(sizes) - min(sizes) <= 1
        if workers > 1 and n >= len(parts) and len(parts) >= workers:
            assert len(parts) % workers == 0 or len(parts) == n


@pytest.mark.parametrize("workers", [1, 2, 3, None])
def test_results_in_order_with_progress(workers):
    seen_threads = set()
    calls = []

    def solve(part):
        seen_threads.add(threading.get_ident())
        return list(range(part.start, part.stop))

    out = solve_chunks(10_000, solve, 700, lambda done, total: calls.append((done, total)), workers)
    assert [i for part in out for i in part] == list(range(10_000))
    assert [d for d, _ in calls] == sorted(d for d, _ in calls) and calls[-1] == (10_000, 10_000)
    assert all(t == 10_000 for _, t in calls) and len(calls) == len(out)
    if workers == 1:
        assert seen_threads == {threading.get_ident()}


def test_results_in_order_when_early_chunks_finish_last():
    """The first chunks take longest: results and progress still come in the order of the conditions."""
    import time

    calls = []

    parts = chunk_slices(10_000, 1000, 4)

    def solve(part):
        time.sleep(0.01 * (len(parts) - parts.index(part)))
        return part.start

    out = solve_chunks(10_000, solve, 1000, lambda done, total: calls.append(done), workers=4)
    assert out == [p.start for p in parts]
    assert calls == [p.stop for p in parts]


def test_an_error_in_a_chunk_reaches_the_caller():
    def solve(part):
        if part.start > 0:
            raise ArithmeticError(f"chunk at {part.start}")
        return part.start

    with pytest.raises(ArithmeticError, match="chunk at"):
        solve_chunks(9000, solve, 1000, workers=2)


def test_workers_must_be_positive():
    with pytest.raises(ValueError, match="workers"):
        solve_chunks(10, lambda p: p, 5, workers=0)


def test_usable_cpus_is_positive():
    assert usable_cpus() >= 1
