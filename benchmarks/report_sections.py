"""Sections of ``docs/benchmarks.md`` beyond the per-case tables: peak memory against
shapely (a target at a given factor, and the table), small calls' fixed costs, and one
core against two. :mod:`benchmarks.report` places them; the figures come from the run's
records and from ``meta["small_calls"]`` and ``meta["cores"]`` (:mod:`benchmarks.run`).
"""

from __future__ import annotations

import statistics
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from benchmarks.run import Record

__all__ = ["MemoryPair", "cores_section", "memory_pairs", "memory_table", "small_calls_section"]

GEOM = "geom"


@dataclass(frozen=True)
class MemoryPair:
    """geom's and shapely's peak (bytes) on one case and operation."""

    family: str
    size: int
    vertices: int
    op: str
    geom: int
    shapely: int

    def ratio(self, floor: int) -> float:
        """geom's peak over shapely's, shapely's counted as at least ``floor`` bytes."""
        return self.geom / max(self.shapely, floor)


def memory_pairs(records: Iterable[Record]) -> list[MemoryPair]:
    """Every case and operation where both geom's and shapely's peaks were measured.

    >>> a = Record("stars", 100, 200, "union", "geom", peak_bytes=2 << 20)
    >>> b = Record("stars", 100, 200, "union", "shapely", peak_bytes=4 << 20)
    >>> [p.ratio(1) for p in memory_pairs([a, b])]
    [0.5]
    """
    by_case: dict[tuple[str, int, str], dict[str, Record]] = {}
    for r in records:
        if r.peak_bytes is not None:
            by_case.setdefault((r.family, r.size, r.op), {})[r.engine] = r
    pairs = []
    for (family, size, op), group in sorted(by_case.items()):
        mine, theirs = group.get(GEOM), group.get("shapely")
        if mine is not None and theirs is not None:
            assert mine.peak_bytes is not None
            assert theirs.peak_bytes is not None
            pairs.append(
                MemoryPair(family, size, mine.vertices, op, mine.peak_bytes, theirs.peak_bytes)
            )
    return pairs


def memory_table(records: Iterable[Record], floor: int) -> list[str]:
    """The peaks per family (largest size) and operation, geom against shapely."""
    pairs = memory_pairs(records)
    if not pairs:
        return []
    lines = [
        "## Peak memory against shapely",
        "",
        "Extra resident memory of one whole call (see Method), at each family's largest "
        f"size; the ratio counts shapely's peak as at least {floor >> 20} MiB (below it a "
        "peak is allocator noise).",
        "",
        "| family | size | vertices | op | geom MiB | shapely MiB | geom / shapely |",
        "|---|---:|---:|---|---:|---:|---:|",
    ]
    for p in pairs:
        lines.append(
            f"| {p.family} | {p.size} | {p.vertices} | {p.op} | {p.geom / 2**20:.1f} | "
            f"{p.shapely / 2**20:.1f} | {p.ratio(floor):.2f} |"
        )
    return [*lines, ""]


def memory_verdict(records: Iterable[Record], factor: float, floor: int) -> tuple[bool, list[str]]:
    """Whether geom's peak is at most ``factor`` times shapely's in every case, and the
    lines saying so (a summary, then each miss, largest first); ``(True, [])`` when
    nothing was measured.

    >>> a = Record("stars", 100, 200, "union", "geom", peak_bytes=12 << 20)
    >>> b = Record("stars", 100, 200, "union", "shapely", peak_bytes=10 << 20)
    >>> memory_verdict([a, b], 1.0, 8 << 20)[0]
    False
    """
    pairs = memory_pairs(records)
    if not pairs:
        return True, []
    values = [p.ratio(floor) for p in pairs]
    lines = [
        f"{len(pairs)} cases; geom/shapely peak: median {statistics.median(values):.2f}x, "
        f"worst {max(values):.2f}x; {sum(v <= factor for v in values)} within {factor:g}x."
    ]
    misses = sorted((p for p in pairs if p.ratio(floor) > factor), key=lambda p: -p.ratio(floor))
    lines += [
        f"miss: {p.family} {p.size} {p.op}: geom {p.geom / 2**20:.1f} MiB, shapely "
        f"{p.shapely / 2**20:.1f} MiB ({p.ratio(floor):.2f}x)"
        for p in misses
    ]
    return not misses, lines


def small_calls_section(meta: dict[str, Any]) -> list[str]:
    """The small calls' table (:mod:`benchmarks.small_calls`), if the run measured them."""
    calls = meta.get("small_calls") or []
    if not calls:
        return []
    lines = [
        "## Small calls: fixed costs",
        "",
        "Whole calls on small inputs, where a call's fixed costs are most of its time "
        "(`python -m benchmarks.small_calls`): two octagons of 8 vertices overlapping by "
        "half, and the `stars` family at 100 vertices per operand; *GeoJSON* from parsed "
        "GeoJSON mappings (`geom.boolean` on the dicts; `shapely.geometry.shape` of each, "
        "then the operation), *objects* from the library's own objects built beforehand "
        "(`geom.Shape`; shapely geometries). Median over rounds, geom and shapely in turn "
        "within each round.",
        "",
        "| case | vertices | from | op | geom µs | shapely µs | geom / shapely |",
        "|---|---:|---|---|---:|---:|---:|",
    ]
    for c in calls:
        lines.append(
            f"| {c['case']} | {c['vertices']} | {c['way']} | {c['op']} | "
            f"{c['geom'] * 1e6:.1f} | {c['shapely'] * 1e6:.1f} | "
            f"{c['geom'] / c['shapely']:.2f} |"
        )
    return [*lines, ""]


def cores_section(meta: dict[str, Any]) -> list[str]:
    """The one-core-against-two table (:mod:`benchmarks.cores`), if measured."""
    timings = meta.get("cores") or []
    if not timings:
        return []
    load = meta.get("load")
    said = f" Load average at the start and end of the run: {load}." if load else ""
    lines = [
        "## One core against two",
        "",
        "geom on one CPU against two (`python -m benchmarks.cores`), at each family's "
        "smallest size of the run, union: *one call* is the whole call with the calling "
        "thread pinned to one CPU, then allowed two (`os.sched_setaffinity`; "
        "`geom.boolean` takes as many threads as the CPUs it may run on, and spreads a "
        "call's large phases over them from 2^15 vertices on), with the process's CPU "
        "time beside it; *pairs* is `geom.boolean_each` over "
        f"{timings[0].get('pairs', 8)} pairs of the family (seeds 0 to "
        f"{timings[0].get('pairs', 8) - 1}) with `threads=1` "
        "and `threads=2`. A ratio is two cores' time over one's: 1.00 where the work "
        "runs on one core either way, 0.50 if the second core halved it. On this shared "
        "machine the second core is only as free as the other work on it leaves it." + said,
        "",
        "| family | size | vertices | one call, 1 core | 2 cores | ratio | CPU, 1 core "
        "| 2 cores | pairs, 1 thread | 2 threads | ratio |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for t in timings:
        cpu = [t.get("call_cpu_one"), t.get("call_cpu_two")]
        shown = [f"{c * 1e3:.3g} ms" if c else "" for c in cpu]
        lines.append(
            f"| {t['family']} | {t['size']} | {t['vertices']} | {t['call_one'] * 1e3:.3g} ms "
            f"| {t['call_two'] * 1e3:.3g} ms | {t['call_two'] / t['call_one']:.2f} | "
            f"{shown[0]} | {shown[1]} | "
            f"{t['pairs_one'] * 1e3:.3g} ms | {t['pairs_two'] * 1e3:.3g} ms | "
            f"{t['pairs_two'] / t['pairs_one']:.2f} |"
        )
    return [*lines, ""]
