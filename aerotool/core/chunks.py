"""Many conditions solved in chunks, on several processor cores at once where that pays.

A batch of trims is array arithmetic; numpy releases the interpreter lock inside its
array operations, so chunks solved in threads run on separate cores. Chunks are
independent (a condition's result depends on that condition alone), so the numbers are
the same whatever the chunking and the number of threads; only the wall time changes.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable
from typing import TypeVar

from aerotool.core.errors import ParameterError
from aerotool.core.progress import Progress

T = TypeVar("T")

MAX_WORKERS = 4
"""At most this many threads by default: past it the interpreter lock (held between array operations)
takes what more cores would give."""
MIN_PARALLEL = 4000
"""Fewer conditions than this are solved in the calling thread (a thread costs more than it saves)."""


def usable_cpus() -> int:
    """Processor cores this process may run on (its affinity where the system says, else all of them)."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except (AttributeError, OSError):  # not on every system
        return max(os.cpu_count() or 1, 1)


def chunk_slices(n: int, chunk: int, workers: int) -> list[slice]:
    """Slices of ``range(n)`` of at most `chunk` items, as equal as they can be, in a number of
    chunks that `workers` threads share evenly (a multiple of `workers` where there are enough items)."""
    if n <= 0:
        return []
    count = -(-n // chunk)
    if workers > 1:
        count = min(-(-count // workers) * workers, n)
    size, extra = divmod(n, count)
    bounds = [i * size + min(i, extra) for i in range(count + 1)]
    return [slice(a, b) for a, b in itertools.pairwise(bounds)]


def solve_chunks(n: int, solve: Callable[[slice], T], chunk: int, progress: Progress | None = None,
                 workers: int | None = None) -> list[T]:
    """``solve(part)`` for slices of ``range(n)`` of at most `chunk` items, in order.

    Parameters
    ----------
    n : int
        Number of conditions.
    solve : callable
        Solves the conditions of one slice; it must not share mutable state between calls.
    chunk : int
        Most conditions per call (bounds the memory of one call).
    progress : callable, optional
        ``progress(done, total)`` in conditions, from the calling thread, as chunks finish in order.
    workers : int, optional
        Threads; default the usable cores (at most :data:`MAX_WORKERS`), one below
        :data:`MIN_PARALLEL` conditions.

    Returns
    -------
    list
        The results of the slices, in order.

    Raises
    ------
    ParameterError
        `workers` below 1.
    """
    if workers is None:
        workers = 1 if n < MIN_PARALLEL else min(usable_cpus(), MAX_WORKERS)
    elif workers < 1:
        raise ParameterError("workers", f"expected at least 1 thread, got {workers}")
    parts = chunk_slices(n, chunk, workers)
    workers = min(workers, len(parts))
    results: list[T] = []
    if workers <= 1:
        for part in parts:
            results.append(solve(part))
            if progress is not None:
                progress(part.stop, n)
        return results
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="aerotool-chunk") as pool:
        try:
            futures = [pool.submit(solve, part) for part in parts]
            for part, future in zip(parts, futures):
                results.append(future.result())
                if progress is not None:
                    progress(part.stop, n)
        except BaseException:  # an error in a chunk, an interrupt: the chunks not started are dropped
            pool.shutdown(wait=False, cancel_futures=True)
            raise
    return results
