"""The cost of giving rounded input vertices back (``originals.rs``), where it fires.

A family's case is moved to lon/lat-like data: its operands scaled into ``[-1, 1]^2``
beside a triangle reaching ``(180, 89)``, so the fitted unit is ``2^-52`` and most
coordinates are finer than it. Two builds are timed on it call by call, as
``benchmarks.compare_builds`` does: one without the step (the grid values come back)
and one with it (the originals come back after the exact validator's check).

Usage::

    .venv/bin/python -m benchmarks.originals_cost /tmp/before.so /tmp/after.so \\
        --cases blobs:10000:union coastlines:10000:intersection --rounds 10
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.compare_builds import call_order, kernel_inputs, load_kernel, parse_case

FAR = np.array([[170.0, 80.0], [180.0, 80.0], [179.0, 89.0]])


def lonlat_inputs(family: str, size: int) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
    """The case's operands scaled into ``[-1, 1]^2``, with the far triangle as a
    second polygon of the first.

    >>> a, b = lonlat_inputs("stars", 100)
    >>> a[0].shape, a[1].tolist(), a[2].tolist(), float(abs(b[0]).max()) <= 1.0
    ((103, 2), [0, 100, 103], [0, 1, 2], True)
    """
    a, b = kernel_inputs(family, size)
    scale = max(float(np.abs(a[0]).max()), float(np.abs(b[0]).max()))
    a_coords = np.concatenate([a[0] / scale, FAR])
    a_rings = np.append(a[1], a[1][-1] + len(FAR))
    a_polygons = np.append(a[2], a[2][-1] + 1)
    return (a_coords, a_rings, a_polygons), (b[0] / scale, b[1], b[2])


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kernels", nargs=2, type=Path, help="without, with the step")
    parser.add_argument("--cases", nargs="+", type=parse_case, required=True)
    parser.add_argument("--rounds", type=int, default=10)
    args = parser.parse_args(argv)
    kernels = [load_kernel(path) for path in args.kernels]
    for family, size, op in args.cases:
        a, b = lonlat_inputs(family, size)
        first = [kernel.boolean(op, a, b) for kernel in kernels]
        moved = int((first[0][0] != first[1][0]).any(axis=1).sum())
        times: list[list[float]] = [[] for _ in kernels]
        for order in call_order(args.rounds, len(kernels)):
            for k in order:
                start = time.perf_counter()
                kernels[k].boolean(op, a, b)
                times[k].append(time.perf_counter() - start)
        ratio = statistics.median(x / y for x, y in zip(times[1], times[0], strict=True))
        print(
            f"{family} {size} {op}: without {statistics.median(times[0]) * 1e3:.2f} ms, "
            f"with {statistics.median(times[1]) * 1e3:.2f} ms ({ratio:.2f}), "
            f"{moved} of {len(first[1][0])} vertices given back",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
