"""Small inputs, where a call's fixed costs are most of it: geom against shapely.

Two cases — two octagons (8 vertices each) overlapping by half, and the ``stars``
family at 100 vertices per operand — each called two ways:

* **GeoJSON**: from GeoJSON mappings (as parsed JSON gives them) to the result:
  ``geom.boolean(op, a, b)`` on the dicts; ``shapely.geometry.shape`` of each, then
  shapely's operation;
* **objects**: from the library's own objects, built beforehand (``geom.Shape`` from
  numpy arrays; shapely geometries).

Each (case, way, op) times both engines in turn within every round, each timing the
mean of enough calls to take about a millisecond; the figure is the median over rounds.
::

    .venv/bin/python -m benchmarks.small_calls --rounds 15
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import geom
from benchmarks.engines import OPS
from benchmarks.families import generate

__all__ = ["SmallCall", "measure", "octagon"]


@dataclass(frozen=True)
class SmallCall:
    """Median seconds of one call, geom's and shapely's."""

    case: str
    vertices: int
    way: str  # "GeoJSON" or "objects"
    op: str
    geom: float
    shapely: float

    @property
    def ratio(self) -> float:
        """geom's time over shapely's."""
        return self.geom / self.shapely


def octagon(cx: float, cy: float = 0.0) -> dict[str, Any]:
    """A regular octagon of radius 1 around ``(cx, cy)``, as a closed GeoJSON Polygon.

    >>> len(octagon(0)["coordinates"][0])
    9
    """
    ring = [[cx + math.cos(math.pi * k / 4), cy + math.sin(math.pi * k / 4)] for k in range(8)]
    return {"type": "Polygon", "coordinates": [[*ring, ring[0]]]}


def _cases() -> dict[str, tuple[dict[str, Any], dict[str, Any]]]:
    stars = generate("stars", 100)
    return {
        "octagons": (octagon(0.0), octagon(1.0)),
        "stars 100": (stars.a.to_geojson(), stars.b.to_geojson()),
    }


def _per_call(function: Callable[[], Any], repeat: int) -> float:
    started = time.perf_counter()
    for _ in range(repeat):
        function()
    return (time.perf_counter() - started) / repeat


Contender = tuple[Callable[[], Any], Callable[[], Any]]


def _contenders(
    op: str,
    mappings: tuple[dict[str, Any], dict[str, Any]],
    shapes: tuple[geom.Shape, geom.Shape],
    geometries: tuple[Any, Any],
    shapely_op: Callable[[Any, Any], Any],
) -> dict[str, Contender]:
    """geom's call and shapely's, for each way of calling."""
    import shapely.geometry

    a, b = mappings
    return {
        "GeoJSON": (
            lambda: geom.boolean(op, a, b),
            lambda: shapely_op(shapely.geometry.shape(a), shapely.geometry.shape(b)),
        ),
        "objects": (lambda: geom.boolean(op, *shapes), lambda: shapely_op(*geometries)),
    }


def measure(ops: Sequence[str] = OPS, rounds: int = 15) -> list[SmallCall]:
    """Every case, way and op; ``[]`` without shapely.

    >>> calls = measure(["union"], rounds=1)
    >>> sorted({(c.case, c.way) for c in calls})[0]
    ('octagons', 'GeoJSON')
    """
    try:
        import shapely
        import shapely.geometry
    except ImportError:  # pragma: no cover - shapely is a test dependency
        return []
    functions = {
        "union": shapely.union,
        "intersection": shapely.intersection,
        "difference": shapely.difference,
        "xor": shapely.symmetric_difference,
    }
    out = []
    for name, (a, b) in _cases().items():
        vertices = sum(len(ring) - 1 for g in (a, b) for p in g["coordinates"] for ring in p)
        shapes = geom.shape(a), geom.shape(b)
        geometries = shapely.geometry.shape(a), shapely.geometry.shape(b)
        for op in ops:
            contenders = _contenders(op, (a, b), shapes, geometries, functions[op])
            for way, (mine, theirs) in contenders.items():
                once = max(_per_call(mine, 3), _per_call(theirs, 3), 1e-7)
                repeat = max(1, min(2000, int(1e-3 / once)))
                times: tuple[list[float], list[float]] = ([], [])
                for _ in range(rounds):
                    times[0].append(_per_call(mine, repeat))
                    times[1].append(_per_call(theirs, repeat))
                geom_s, shapely_s = (statistics.median(t) for t in times)
                out.append(SmallCall(name, vertices, way, op, geom_s, shapely_s))
    return out


def as_records(calls: Sequence[SmallCall]) -> list[dict[str, Any]]:
    """The calls as JSON-ready dicts (for ``docs/benchmarks.json``)."""
    return [asdict(c) for c in calls]


def main(argv: Sequence[str] | None = None) -> int:
    """Print one line per case, way and op."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.small_calls")
    parser.add_argument("--ops", nargs="+", default=list(OPS), choices=OPS)
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args(argv)
    for c in measure(args.ops, args.rounds):
        print(
            f"{c.case:9s} {c.way:7s} {c.op:12s} geom {c.geom * 1e6:7.1f} us, "
            f"shapely {c.shapely * 1e6:7.1f} us: {c.ratio:.2f}x"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
