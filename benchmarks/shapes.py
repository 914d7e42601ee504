"""GeoJSON mappings from plain rings, and seeded generators: what the stress families
(:mod:`benchmarks.stress_cases`) and the tests' canonical shapes (``tests/common.py``)
are built from.

Rings are closed by repeating the first position and hold plain Python numbers (ints
when integral), so a failing case prints as a reproducer that can be pasted into
``geom.intersection(a, b)``.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from typing import Any

__all__ = ["multipolygon", "polygon", "rings_of", "rng_for"]

Point = list[float]
RingT = list[Point]
Geometry = dict[str, Any]


def _close(ring: Sequence[Sequence[float]]) -> RingT:
    pts = [[_num(x), _num(y)] for x, y in ring]
    if pts and pts[0] != pts[-1]:
        pts.append(list(pts[0]))
    return pts


def _num(value: float) -> float:
    """Plain int when integral (prettier reproducers), else the float itself."""
    value = float(value)
    return int(value) if value.is_integer() and abs(value) < 2**53 else value


def polygon(shell: Sequence[Sequence[float]], *holes: Sequence[Sequence[float]]) -> Geometry:
    """GeoJSON Polygon from open or closed rings, taken with the given winding."""
    return {"type": "Polygon", "coordinates": [_close(shell), *(_close(h) for h in holes)]}


def multipolygon(*polygons: Geometry | Sequence[Sequence[Sequence[float]]]) -> Geometry:
    """GeoJSON MultiPolygon from Polygons (mappings) or lists of rings."""
    parts = []
    for part in polygons:
        if isinstance(part, dict):
            if part["type"] == "Polygon":
                parts.append(part["coordinates"])
            else:
                parts.extend(part["coordinates"])
        else:
            parts.append([_close(r) for r in part])
    return {"type": "MultiPolygon", "coordinates": parts}


def rings_of(geometry: Geometry) -> list[list[RingT]]:
    """Polygons of closed rings of a Polygon or MultiPolygon mapping."""
    if geometry["type"] == "Polygon":
        return [geometry["coordinates"]] if geometry["coordinates"] else []
    return list(geometry["coordinates"])


def rng_for(*key: object) -> random.Random:
    """A generator seeded from the key's text (stable across runs and platforms)."""
    return random.Random(":".join(str(k) for k in key))
