"""Time builds of geom's kernel against each other in one process, call by call.

On a shared machine (a VM that loses CPU time to its host) the same build timed in two
fresh processes can differ by 20-30 %, which hides the few per cent a kernel change is
worth. Loaded side by side in one process and called in turn (the order rotated every
round, see `call_order`), the builds see the same machine state, and the median over
rounds of the per-round ratio to the first build is stable to a few per cent: on the
same build it reads 1.00 +- 0.05.

Each build is a copy of the compiled extension (``geom/_kernel.abi3.so`` after
``bash scripts/setup``), kept under its own file name: one ``dlopen`` per file, so each
copy keeps its own statics and allocator. The builds must also agree: every case's
output is compared between them, and a difference is reported (a speed change that
changes answers is a different change).

Usage::

    bash scripts/setup && cp geom/_kernel.abi3.so /tmp/before.so
    # ... change the kernel ...
    bash scripts/setup && cp geom/_kernel.abi3.so /tmp/after.so
    .venv/bin/python -m benchmarks.compare_builds /tmp/before.so /tmp/after.so \\
        --cases rotated:10000:union checkerboard:2500:intersection --rounds 30
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from benchmarks import families


@dataclass(frozen=True)
class Timing:
    """One case timed on every build: median seconds per build, the median per-round
    ratio of each build to the first, and whether every build gave the first's output."""

    case: str
    medians: list[float]
    ratios: list[float]
    same_output: bool


def load_kernel(path: Path) -> ModuleType:
    """Loads a compiled ``_kernel`` extension from ``path`` as a module of its own.

    >>> from pathlib import Path
    >>> import geom
    >>> kernel = load_kernel(Path(geom._kernel.__file__))
    >>> callable(kernel.boolean)
    True
    """
    spec = importlib.util.spec_from_file_location("_kernel", path)
    if spec is None or spec.loader is None:
        raise ImportError(f"{path}: not a loadable extension module")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def parse_case(text: str) -> tuple[str, int, str]:
    """``family:size:op`` as a triple.

    >>> parse_case("rotated:10000:union")
    ('rotated', 10000, 'union')
    """
    family, size, op = text.split(":")
    if family not in families.FAMILIES and family != "parcels":
        known = ", ".join([*families.FAMILIES, "parcels"])
        raise ValueError(f"unknown family {family!r}: one of {known}")
    return family, int(size), op


def parcel_operands(size: int) -> tuple[families.Polygons, families.Polygons]:
    """The layer family's parcels (:func:`benchmarks.layers.parcels`, about ``size``
    features) as two operands, the features of even and of odd number: their union is
    the layer's dissolve, and neighbours share their borders vertex for vertex within
    each operand and across the two.

    >>> a, b = parcel_operands(100)
    >>> len(a.polygon_offsets) + len(b.polygon_offsets) - 2 >= 100
    True
    """
    from benchmarks.layers import parcels

    layer = parcels(size)
    offsets = (layer.part_offsets, layer.polygon_offsets, layer.ring_offsets)

    def polygon(q: int) -> list[np.ndarray]:
        rings = range(int(offsets[1][q]), int(offsets[1][q + 1]))
        return [layer.coords[int(offsets[2][r]) : int(offsets[2][r + 1])] for r in rings]

    def half(parity: int) -> families.Polygons:
        features = range(parity, layer.features, 2)
        polygons = [range(int(offsets[0][k]), int(offsets[0][k + 1])) for k in features]
        return families.Polygons.from_rings([polygon(q) for qs in polygons for q in qs])

    return half(0), half(1)


def kernel_inputs(family: str, size: int) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
    """A family's case as the kernel's ``boolean`` takes its operands: each the
    coordinates, ring offsets and polygon offsets. ``parcels`` is the layer family's
    parcels split in two (:func:`parcel_operands`).

    >>> a, b = kernel_inputs("stars", 100)
    >>> len(a), a[0].shape, a[1].tolist(), a[2].tolist()
    (3, (100, 2), [0, 100], [0, 1])
    """
    if family == "parcels":
        pair = parcel_operands(size)
    else:
        case = families.FAMILIES[family].make(size)
        pair = (case.a, case.b)
    a, b = ((p.coords, p.ring_offsets, p.polygon_offsets) for p in pair)
    return a, b


def call_order(rounds: int, builds: int) -> list[list[int]]:
    """The order the builds are called in, round by round: rotated one place per round,
    so over ``builds`` rounds each build takes each place once, and (from three builds
    on) none is called twice running across a round's end.

    A build called twice running finds its code and data warm in the caches. Reversing
    the order every round, as this first did, gave that to the first and last builds at
    every round's end and never to the middle ones: a copy of the first build in the
    middle read 2-5 % slower than the first.

    >>> call_order(3, 3)
    [[0, 1, 2], [1, 2, 0], [2, 0, 1]]
    >>> call_order(2, 2)
    [[0, 1], [1, 0]]
    """
    return [[(r + k) % builds for k in range(builds)] for r in range(rounds)]


def compare(
    kernels: Sequence[ModuleType], cases: Sequence[tuple[str, int, str]], rounds: int = 30
) -> list[Timing]:
    """Times every case on every kernel, alternating calls, ``rounds`` rounds each.

    >>> from pathlib import Path
    >>> import geom
    >>> kernel = load_kernel(Path(geom._kernel.__file__))
    >>> [t.same_output for t in compare([kernel], [("stars", 100, "union")], rounds=3)]
    [True]
    """
    out = []
    for family, size, op in cases:
        a, b = kernel_inputs(family, size)
        # One call each first: page faults of the first use of memory are not the
        # kernel's speed, and the answers are compared on these.
        first = [kernel.boolean(op, a, b) for kernel in kernels]
        same = all(
            all(np.array_equal(x, y) for x, y in zip(result[:3], first[0][:3], strict=True))
            for result in first[1:]
        )
        times: list[list[float]] = [[] for _ in kernels]
        for order in call_order(rounds, len(kernels)):
            for k in order:
                start = time.perf_counter()
                kernels[k].boolean(op, a, b)
                times[k].append(time.perf_counter() - start)
        out.append(
            Timing(
                f"{family} {size} {op}",
                [statistics.median(t) for t in times],
                [statistics.median(x / y for x, y in zip(t, times[0], strict=True)) for t in times],
                same,
            )
        )
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kernels", nargs="+", type=Path, help="copies of _kernel.abi3.so")
    parser.add_argument("--cases", nargs="+", type=parse_case, required=True)
    parser.add_argument("--rounds", type=int, default=30)
    args = parser.parse_args(argv)
    if len(set(map(Path.resolve, args.kernels))) != len(args.kernels):
        parser.error("each build must be its own file (one dlopen per file)")
    kernels = [load_kernel(path) for path in args.kernels]
    names = [path.stem for path in args.kernels]
    for t in compare(kernels, args.cases, args.rounds):
        cells = [
            f"{name} {median * 1e3:.2f} ms ({ratio:.3f})"
            for name, median, ratio in zip(names, t.medians, t.ratios, strict=True)
        ]
        same = "" if t.same_output else "  OUTPUTS DIFFER"
        print(f"{t.case}: " + "  ".join(cells) + same, flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
