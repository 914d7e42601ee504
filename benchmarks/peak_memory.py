"""Peak memory alone: the extra resident memory of one whole call, geom against shapely.

The same measurement as the report's "Peak memory against shapely" table
(:func:`benchmarks.measure.fresh_peak_memory`: a fresh process per engine and family, a
forked child per operation), without the timed runs, so that a change to what the
kernel allocates can be read in a minute. The ratio counts shapely's peak as at least
the report's floor (:data:`benchmarks.report.MEMORY_FLOOR`).

Usage::

    .venv/bin/python -m benchmarks.peak_memory --families coastlines far rotated

Each family runs at the size of the report's table (its largest quick size) unless
``--size`` says otherwise.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from benchmarks.measure import fresh_peak_memory
from benchmarks.report import MEMORY_FLOOR

__all__ = ["SIZES", "main", "ratio"]

SIZES = {
    "blobs": 50000,
    "checkerboard": 2500,
    "circles": 50000,
    "coastlines": 10000,
    "fans": 2000,
    "far": 10000,
    "grid": 2500,
    "holes": 1000,
    "many_holes": 40000,
    "rotated": 10000,
    "stars": 100,
}
"""The families at the sizes of the report's memory table."""

OPS = ("difference", "intersection", "union", "xor")


def ratio(geom: int, shapely: int, floor: int = MEMORY_FLOOR) -> float:
    """geom's peak over shapely's, shapely's counted as at least ``floor`` bytes.

    >>> ratio(6 << 20, 4 << 20, 8 << 20), ratio(12 << 20, 10 << 20, 8 << 20)
    (0.75, 1.2)
    """
    return geom / max(shapely, floor)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--families", nargs="+", default=list(SIZES), choices=list(SIZES))
    parser.add_argument("--ops", nargs="+", default=list(OPS), choices=OPS)
    parser.add_argument("--size", type=int, help="one size for every family")
    args = parser.parse_args(argv)
    print("| family | size | op | geom MiB | shapely MiB | geom / shapely |")
    print("|---|---:|---|---:|---:|---:|")
    for family in args.families:
        size = args.size or SIZES[family]
        peaks = {e: fresh_peak_memory(e, family, size, args.ops) for e in ("geom", "shapely")}
        for op in args.ops:
            print(_row(family, size, op, peaks["geom"].get(op), peaks["shapely"].get(op)))
    return 0


def _row(family: str, size: int, op: str, geom: int | None, shapely: int | None) -> str:
    """One line of the table (a dash where a peak could not be measured)."""
    if geom is None or shapely is None:
        return f"| {family} | {size} | {op} | - | - | not measured |"
    mib = f"{geom / 2**20:.1f} | {shapely / 2**20:.1f}"
    return f"| {family} | {size} | {op} | {mib} | {ratio(geom, shapely):.2f} |"


if __name__ == "__main__":
    raise SystemExit(main())
