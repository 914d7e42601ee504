"""``geom.boolean_each`` on one core against several: the same pairs timed with
``threads=1`` and with more, in turn in one process, medians over rounds.

The pairs are a family's cases at one size over consecutive seeds (so each pair is a
different input of the same kind)::

    .venv/bin/python -m benchmarks.threads --case stars:200:intersection --pairs 400
    .venv/bin/python -m benchmarks.threads --case coastlines:1000:union --threads 1 2

Prints the median time of each thread count and its ratio to one thread. On a shared
machine the ratio is only as good as the cores that were free: say what the load was.

``--split family:size:op`` times one large call instead and says where its CPU time
went: the calling thread's and the kernel's worker threads' (Linux, from
``/proc/self/task``), medians over rounds. Unlike the wall time this does not depend on
a second core being free: the workers' share is the part of the call that ran beside
the caller, so on two free cores the call takes at least the larger of the two::

    .venv/bin/python -m benchmarks.threads --split circles:1000000:union --threads 1 2
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import geom
from benchmarks import families
from benchmarks.compare_builds import parse_case

__all__ = ["CpuSplit", "Timing", "cpu_split", "pairs_of", "time_threads"]


@dataclass(frozen=True)
class Timing:
    """The median seconds of one ``boolean_each`` call over all pairs, per thread count."""

    threads: int
    seconds: float


def pairs_of(family: str, size: int, count: int) -> tuple[list[geom.Shape], list[geom.Shape]]:
    """``count`` pairs of the family at ``size``, seeds 0 to ``count - 1``, as Shapes.

    >>> a, b = pairs_of("stars", 20, 3)
    >>> len(a), len(b), a[0].vertex_count
    (3, 3, 20)
    """
    a, b = [], []
    for seed in range(count):
        case = families.generate(family, size, seed)
        for side, operand in ((a, case.a), (b, case.b)):
            side.append(geom.Shape(operand.coords, operand.ring_offsets, operand.polygon_offsets))
    return a, b


def time_threads(
    op: str, a: list[geom.Shape], b: list[geom.Shape], threads: Sequence[int], rounds: int
) -> list[Timing]:
    """Each thread count's median time over ``rounds`` rounds, the counts in turn in each
    round (so that they see the same machine), answers checked equal to one thread's.

    >>> a, b = pairs_of("stars", 20, 4)
    >>> [t.threads for t in time_threads("union", a, b, [1, 2], rounds=1)]
    [1, 2]
    """
    first = geom.boolean_each(op, a, b, threads=1)
    times: dict[int, list[float]] = {t: [] for t in threads}
    for _ in range(rounds):
        for count in threads:
            started = time.perf_counter()
            answers = geom.boolean_each(op, a, b, threads=count)
            times[count].append(time.perf_counter() - started)
            for mine, theirs in zip(answers, first, strict=True):
                if mine.coords.tobytes() != theirs.coords.tobytes():
                    raise AssertionError(f"{count} threads answered differently from one")
    return [Timing(count, statistics.median(times[count])) for count in threads]


@dataclass(frozen=True)
class CpuSplit:
    """One large call on ``threads`` threads: median wall seconds, and median CPU
    seconds on the calling thread and on the kernel's worker threads."""

    threads: int
    wall: float
    caller: float
    workers: float


def _worker_seconds() -> float:
    """CPU seconds the kernel's pool threads (named ``geom-...``) have run so far."""
    total = 0
    for task in Path("/proc/self/task").iterdir():
        try:
            if not (task / "comm").read_text().startswith("geom-"):
                continue
            total += int((task / "schedstat").read_text().split()[0])
        except (OSError, ValueError):  # a thread that ended meanwhile
            continue
    return total / 1e9


def cpu_split(
    op: str, a: geom.Shape, b: geom.Shape, threads: Sequence[int], rounds: int
) -> list[CpuSplit]:
    """:class:`CpuSplit` of ``op(a, b)`` for each thread count, the counts in turn in each
    round, answers checked equal to one thread's.

    >>> (a,), (b,) = pairs_of("circles", 20_000, 1)
    >>> [s.threads for s in cpu_split("union", a, b, [1, 2], rounds=1)]
    [1, 2]
    """
    first = geom.boolean(op, a, b, threads=1)
    seen: dict[int, list[tuple[float, float, float]]] = {t: [] for t in threads}
    for _ in range(rounds):
        for count in threads:
            wall, caller, workers = time.perf_counter(), time.thread_time(), _worker_seconds()
            answer = geom.boolean(op, a, b, threads=count)
            seen[count].append(
                (
                    time.perf_counter() - wall,
                    time.thread_time() - caller,
                    _worker_seconds() - workers,
                )
            )
            if answer.coords.tobytes() != first.coords.tobytes():
                raise AssertionError(f"{count} threads answered differently from one")
    return [
        CpuSplit(count, *(statistics.median(column) for column in zip(*seen[count], strict=True)))
        for count in threads
    ]


def main(argv: Sequence[str] | None = None) -> int:
    """Time the pairs of ``--case`` (``family:size:op``) on each ``--threads`` count."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", default="stars:200:intersection", help="family:size:op")
    parser.add_argument("--pairs", type=int, default=200)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--split", metavar="FAMILY:SIZE:OP", help="one large call instead")
    args = parser.parse_args(argv)
    if args.split:
        family, size, op = parse_case(args.split)
        (subject,), (clip,) = pairs_of(family, size, 1)
        for split in cpu_split(op, subject, clip, args.threads, args.rounds):
            print(
                f"{family} {size} {op}, {split.threads} threads: wall {split.wall * 1e3:.1f} ms, "
                f"CPU on the caller {split.caller * 1e3:.1f} ms, on the workers "
                f"{split.workers * 1e3:.1f} ms"
            )
        print(f"load average: {' '.join(f'{x:.1f}' for x in os.getloadavg())}")
        return 0
    family, size, op = parse_case(args.case)
    a, b = pairs_of(family, size, args.pairs)
    timings = time_threads(op, a, b, args.threads, args.rounds)
    base = timings[0].seconds
    for timing in timings:
        print(
            f"{family} {size} {op}, {args.pairs} pairs, {timing.threads} threads: "
            f"{timing.seconds * 1e3:.1f} ms ({timing.seconds / base:.2f}x)"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
