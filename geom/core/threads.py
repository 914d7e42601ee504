"""How many threads a vectorized operation, or the large phases of a single one, use:
the ``threads=`` argument, else the ``GEOM_THREADS`` environment setting, else every
core the calling thread may run on. The kernel keeps its threads across calls and
runs small batches and small operations on the calling thread whatever the count.
"""

from __future__ import annotations

import os

__all__ = ["ENVIRONMENT", "SPREAD_VERTICES", "operation_threads", "thread_count"]

ENVIRONMENT = "GEOM_THREADS"
"""The environment setting read when ``threads`` is not given."""

SPREAD_VERTICES = 2**15
"""The vertices (both operands together) from which the kernel spreads one operation's
phases over threads: its ``MIN_PARALLEL_ITEMS`` (crates/geom-kernel/src/pool.rs)."""


def thread_count(threads: object = None) -> int:
    """The number of threads to use, checked: a positive int.

    ``None`` reads ``GEOM_THREADS``, and without it the cores available to this process.

    Examples
    --------
    >>> thread_count(3)
    3
    >>> thread_count(None) >= 1
    True
    >>> thread_count(0)
    Traceback (most recent call last):
    ...
    ValueError: threads must be a positive integer or None; got 0
    """
    if threads is None:
        setting = os.environ.get(ENVIRONMENT, "").strip()
        if not setting:
            return _available_cores()
        try:
            count = int(setting)
        except ValueError:
            count = 0
        if count < 1:
            raise ValueError(f"{ENVIRONMENT} must be a positive integer; got {setting!r}")
        return count
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError(f"threads must be a positive integer or None; got {threads!r}")
    return threads


def _available_cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def operation_threads(threads: int | None, vertices: int) -> int:
    """The thread count of one operation on ``vertices`` vertices: ``threads`` (checked by
    the caller), else :func:`thread_count` -- except that an operation too small for the
    kernel to spread takes 1 without reading ``GEOM_THREADS`` or the CPUs, a read that
    costs about as much as a small operation.

    Examples
    --------
    >>> operation_threads(3, 10), operation_threads(None, 10)
    (3, 1)
    >>> operation_threads(None, SPREAD_VERTICES) == thread_count(None)
    True
    """
    if threads is not None:
        return threads
    if vertices < SPREAD_VERTICES:
        return 1
    return thread_count(None)
