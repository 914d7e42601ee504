"""geom on one core against two: the same work timed with one CPU and with two.

Two measurements per family, at one size:

* **one call** — the whole call (:class:`benchmarks.engines.Engine`'s three phases) with
  the calling thread pinned to one CPU (``os.sched_setaffinity``) and then allowed both;
  ``geom.boolean``'s default thread count is the CPUs the caller may run on, so the
  first runs on one thread, as under ``taskset -c 0``, and the second spreads its large
  phases over two; the CPU time of the process (every thread's) is recorded beside the
  wall time, so that the cost of the second thread shows even where no second core was
  free;
* **pairs** — ``geom.boolean_each`` over ``PAIRS`` pairs of the family (seeds 0 to
  ``PAIRS - 1``) with ``threads=1`` and ``threads=2``: the vectorized call's spread over
  the cores.

The configurations alternate within each round, medians over rounds. On a shared
machine two cores are only as good as the second one is free: the load average is
recorded with the figures. ::

    .venv/bin/python -m benchmarks.cores --families stars circles --rounds 7
"""

from __future__ import annotations

import argparse
import contextlib
import os
import statistics
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import geom
from benchmarks.engines import available_engines
from benchmarks.families import FAMILIES, generate
from benchmarks.threads import pairs_of

__all__ = ["PAIRS", "CoreTiming", "cores_available", "measure", "pinned"]

PAIRS = 8
"""Pairs of one boolean_each call (a few per thread, so that both threads have work)."""


@dataclass(frozen=True)
class CoreTiming:
    """One family's medians (seconds) on one core and on two."""

    family: str
    size: int
    op: str
    vertices: int
    call_one: float
    call_two: float
    pairs_one: float
    pairs_two: float
    pairs: int = PAIRS
    call_cpu_one: float = 0.0
    call_cpu_two: float = 0.0

    @property
    def call_ratio(self) -> float:
        """Two cores' time over one core's for a single call (below 1: faster on two)."""
        return self.call_two / self.call_one

    @property
    def pairs_ratio(self) -> float:
        """The same for ``boolean_each`` over the pairs."""
        return self.pairs_two / self.pairs_one


def cores_available() -> list[int]:
    """The CPUs this process may run on (Linux), sorted; ``[]`` where unknown."""
    try:
        return sorted(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return []


@contextlib.contextmanager
def pinned(cpus: Sequence[int]) -> Iterator[None]:
    """``with pinned(cpus):`` the calling thread runs on ``cpus`` only, then as before.

    >>> cpus = cores_available()
    >>> with pinned(cpus[:1]):
    ...     len(os.sched_getaffinity(0))
    1
    """
    before = os.sched_getaffinity(0)
    os.sched_setaffinity(0, set(cpus))
    try:
        yield
    finally:
        os.sched_setaffinity(0, before)


def _median_time(function: Callable[[], Any], runs: int) -> float:
    """The median of ``runs`` timings of ``function``."""
    return _median_times(function, runs)[0]


def _median_times(function: Callable[[], Any], runs: int) -> tuple[float, float]:
    """The medians of ``runs`` wall times and process CPU times of ``function``."""
    seconds, cpu = [], []
    for _ in range(runs):
        started, started_cpu = time.perf_counter(), time.process_time()
        function()
        seconds.append(time.perf_counter() - started)
        cpu.append(time.process_time() - started_cpu)
    return statistics.median(seconds), statistics.median(cpu)


def measure(
    families: Sequence[str], sizes: dict[str, int], op: str = "union", rounds: int = 7
) -> list[CoreTiming]:
    """:class:`CoreTiming` of each family at ``sizes[family]``; ``[]`` with fewer than
    two CPUs to run on.

    >>> [t.family for t in measure(["stars"], {"stars": 20}, rounds=1)]
    ['stars']
    """
    cpus = cores_available()
    if len(cpus) < 2:
        return []
    (engine,), _ = available_engines(["geom"])
    one, two = cpus[:1], cpus[:2]
    out = []
    for family in families:
        size = sizes[family]
        case = generate(family, size)
        a, b = pairs_of(family, size, PAIRS)

        def call(c: Any = case) -> Any:
            return engine.call(op, c.a, c.b)

        # a call shorter than a millisecond is repeated inside each timing, so that the
        # clock's resolution and a scheduler tick do not decide the median
        first = _median_time(call, 1)
        repeat = max(1, min(50, int(2e-3 / max(first, 1e-7))))
        keys = ("c1", "c2", "p1", "p2", "u1", "u2")
        timings: dict[str, list[float]] = {k: [] for k in keys}
        for _ in range(rounds):
            for cores, key, cpu in ((one, "c1", "u1"), (two, "c2", "u2")):
                with pinned(cores):
                    run, used = _median_times(call, repeat)
                timings[key].append(run)
                timings[cpu].append(used)
            with pinned(two):
                for threads, key in ((1, "p1"), (2, "p2")):
                    started = time.perf_counter()
                    geom.boolean_each(op, a, b, threads=threads)
                    timings[key].append(time.perf_counter() - started)
        medians = {k: statistics.median(v) for k, v in timings.items()}
        out.append(
            CoreTiming(
                family,
                size,
                op,
                case.vertices,
                medians["c1"],
                medians["c2"],
                medians["p1"],
                medians["p2"],
                call_cpu_one=medians["u1"],
                call_cpu_two=medians["u2"],
            )
        )
    return out


def as_records(timings: Sequence[CoreTiming]) -> list[dict[str, Any]]:
    """The timings as JSON-ready dicts (for ``docs/benchmarks.json``)."""
    return [asdict(t) for t in timings]


def main(argv: Sequence[str] | None = None) -> int:
    """Print one line per family."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.cores", description=__doc__)
    parser.add_argument("--families", nargs="+", default=list(FAMILIES), choices=list(FAMILIES))
    parser.add_argument("--size", type=int, help="one size for every family (default: quick's)")
    parser.add_argument("--op", default="union")
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args(argv)
    sizes = {f: args.size or FAMILIES[f].quick[-1] for f in args.families}
    timings = measure(args.families, sizes, args.op, args.rounds)
    if not timings:
        print("fewer than two CPUs to run on", file=sys.stderr)
        return 1
    for t in timings:
        print(
            f"{t.family} {t.size} {t.op}: one call {t.call_one * 1e3:.3g} ms on 1 core, "
            f"{t.call_two * 1e3:.3g} ms on 2 ({t.call_ratio:.2f}x), CPU "
            f"{t.call_cpu_one * 1e3:.3g} and {t.call_cpu_two * 1e3:.3g} ms; {PAIRS} pairs "
            f"{t.pairs_one * 1e3:.3g} ms on 1 thread, {t.pairs_two * 1e3:.3g} ms on 2 "
            f"({t.pairs_ratio:.2f}x)"
        )
    print(f"load average: {' '.join(f'{x:.1f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
