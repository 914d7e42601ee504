"""``geom.boolean_each`` on one core against several: the same pairs timed with
``threads=1`` and with more, in turn in one process, medians over rounds.

The pairs are a family's cases at one size over consecutive seeds (so each pair is a
different input of the same kind)::

    .venv/bin/python -m benchmarks.threads --case stars:200:intersection --pairs 400
    .venv/bin/python -m benchmarks.threads --case coastlines:1000:union --threads 1 2

Prints the median time of each thread count and its ratio to one thread. On a shared
machine the ratio is only as good as the cores that were free: say what the load was.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass

import geom
from benchmarks import families
from benchmarks.compare_builds import parse_case

__all__ = ["Timing", "pairs_of", "time_threads"]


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


def main(argv: Sequence[str] | None = None) -> int:
    """Time the pairs of ``--case`` (``family:size:op``) on each ``--threads`` count."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", default="stars:200:intersection", help="family:size:op")
    parser.add_argument("--pairs", type=int, default=200)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args(argv)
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
