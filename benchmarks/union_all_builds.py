"""Time ``union_all`` of two kernel builds against each other, in one process.

The cases are many-operand unions: the realistic layers of ``tests/layers.py`` (each
feature an operand; flood repeated five times) and the benchmark families with every
polygon of both operands an operand of its own. Builds are loaded and called in turn
as :mod:`benchmarks.compare_builds` does, and the output vertex counts are printed so a
change of answer shows.

Usage::

    bash scripts/setup && cp geom/_kernel.abi3.so /tmp/before.so
    # ... change the kernel ...
    bash scripts/setup && cp geom/_kernel.abi3.so /tmp/after.so
    .venv/bin/python -m benchmarks.union_all_builds /tmp/before.so /tmp/after.so --rounds 9
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

import geom
from benchmarks import families
from benchmarks.compare_builds import call_order, load_kernel

FIXTURES = Path(__file__).resolve().parent.parent / "tests" / "fixtures"
FAMILY_SIZES = (
    ("stars", 1000),
    ("coastlines", 10000),
    ("grid", 2500),
    ("holes", 1000),
    ("checkerboard", 2500),
    ("rotated", 10000),
)


def split(operand: Any) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """A family operand's polygons as operands of their own, in the kernel's layout.

    >>> case = families.FAMILIES["checkerboard"].make(16)
    >>> len(split(case.a)) == len(case.a.polygon_offsets) - 1
    True
    """
    out = []
    po, ro, coords = operand.polygon_offsets, operand.ring_offsets, operand.coords
    for k in range(len(po) - 1):
        r0, r1 = po[k], po[k + 1]
        s, e = ro[r0], ro[r1]
        rings = (ro[r0 : r1 + 1] - s).astype(np.int64)
        out.append(
            (np.ascontiguousarray(coords[s:e]), rings, np.array([0, r1 - r0], dtype=np.int64))
        )
    return out


def _operand(shape: geom.Shape) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A shape's normalized region in the kernel's layout (coordinates, ring offsets,
    polygon offsets).

    >>> ring = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
    >>> square = geom.shape({"type": "Polygon", "coordinates": [ring]})
    >>> [a.tolist() for a in _operand(square)[1:]]
    [[0, 4], [0, 1]]
    """
    rings = np.asarray(shape.ring_offsets, dtype=np.int64)
    polygons = np.asarray(shape.polygon_offsets, dtype=np.int64)
    return np.ascontiguousarray(shape.coords, dtype=np.float64), rings, polygons


def cases() -> dict[str, list[Any]]:
    """Every case's operands, by name.

    >>> "flood x5" in cases()
    True
    """
    out: dict[str, list[Any]] = {}
    for name in ("parcels", "flood"):
        with open(FIXTURES / f"{name}.geojson") as file:
            features = json.load(file)["features"]
        out[name] = [_operand(geom.shape(f["geometry"])) for f in features]
    out["parcels+flood"] = out["parcels"] + out["flood"]
    out["flood x5"] = out["flood"] * 5
    for family, size in FAMILY_SIZES:
        case = families.FAMILIES[family].make(size)
        operands = split(case.a) + split(case.b)
        out[f"{family}:{size} ({len(operands)} operands)"] = operands
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--rounds", type=int, default=9)
    args = parser.parse_args()
    kernels = [load_kernel(args.before), load_kernel(args.after)]
    for name, operands in cases().items():
        fills = [None] * len(operands)
        vertices = [len(k.union_all(operands, fills, None)[0]) for k in kernels]
        times: list[list[float]] = [[], []]
        for order in call_order(args.rounds, 2):
            for k in order:
                start = time.perf_counter()
                kernels[k].union_all(operands, fills, None)
                times[k].append(time.perf_counter() - start)
        ratio = statistics.median(b / a for a, b in zip(*times, strict=True))
        before, after = (statistics.median(t) * 1e3 for t in times)
        print(
            f"{name:38s} before {before:8.1f} ms  after {after:8.1f} ms  "
            f"ratio {ratio:.2f}  vertices {vertices}"
        )


if __name__ == "__main__":
    main()
