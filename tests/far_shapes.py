"""Shapes and checks for small features beside huge coordinates (the window's tests).

A huge triangle ``(0,0), (L,0), (0,L)`` or square ``[-L, L]^2`` and small squares;
:func:`assert_valid` judges an answer with shapely (scaled where GEOS overflows) and with
geom's exact validator where its predicates reach.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import shapely

import geom
from benchmarks import checks


def polygon(*rings: list[list[float]]) -> dict[str, Any]:
    """A GeoJSON Polygon of open rings (closed here)."""
    return {"type": "Polygon", "coordinates": [[*r, r[0]] for r in rings]}


def square(x0: float, y0: float, x1: float, y1: float) -> list[list[float]]:
    """The open counter-clockwise ring of a box."""
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def triangle(big: float) -> dict[str, Any]:
    """The triangle ``(0,0), (big,0), (0,big)``."""
    return polygon([[0.0, 0.0], [big, 0.0], [0.0, big]])


def huge_square(big: float, *holes: list[list[float]]) -> dict[str, Any]:
    """The square ``[-big, big]^2`` with ``holes``."""
    return polygon(square(-big, -big, big, big), *holes)


def span_bits(result: geom.Shape) -> float:
    """``log2`` of the answer's largest nonzero magnitude over its least."""
    magnitudes = np.abs(np.concatenate([r for p in result.polygons for r in p]))
    nonzero = magnitudes[magnitudes > 0]
    return math.log2(float(nonzero.max()) / float(nonzero.min()))


def assert_valid(result: geom.Shape) -> None:
    """shapely's verdict always; geom's where its exact predicates reach (``2^930``).

    GEOS squares coordinates, which overflow beyond ``1e154``: it judges the answer
    scaled by ``2^-500`` there (a power of two changes no sign and no equality).
    """
    if not result.polygons:
        return
    largest = max(float(np.abs(r).max()) for p in result.polygons for r in p)
    scale = math.ldexp(1.0, -500) if largest > 1e150 else 1.0
    flat = shapely.MultiPolygon(
        [shapely.Polygon(p[0] * scale, [r * scale for r in p[1:]]) for p in result.polygons]
    )
    span = span_bits(result)
    try:
        assert shapely.is_valid(flat), shapely.is_valid_reason(flat)
    except shapely.errors.GEOSException:
        # GEOS's double-double predicates hold 106 bits: over wider spans it can fail
        # to decide (a topology exception), and geom's exact verdict below stands alone
        assert 106 < span < 929
    if span < 929:
        assert geom.validate(result, rfc7946=True) == []
        if scale == 1.0:  # numpy's float areas overflow beyond 1e154
            assert checks.structure_errors(result) == []
    else:
        with pytest.raises(geom.InvalidGeometryError, match="too wide"):
            geom.validate(result)


def points(g: dict[str, Any] | geom.Shape) -> set[tuple[float, float]]:
    """Every vertex of a shape or a GeoJSON (Multi)Polygon."""
    if isinstance(g, geom.Shape):
        return {(float(x), float(y)) for p in g.polygons for r in p for x, y in r.tolist()}
    polygons = [g["coordinates"]] if g["type"] == "Polygon" else g["coordinates"]
    return {(float(x), float(y)) for p in polygons for r in p for x, y in r}


def rings(result: geom.Shape | dict[str, Any]) -> list[list[list[tuple[float, float]]]]:
    """Each polygon's rings as point lists, each rotated to start at its least point.

    A GeoJSON (Multi)Polygon is read as written (without its closing points), not
    through :func:`geom.shape`, whose normalized form is computed on one grid.
    """
    if isinstance(result, geom.Shape):
        polygons = [[r.tolist() for r in p] for p in result.polygons]
    else:
        coords = result["coordinates"]
        polygons = [
            [r[:-1] for r in p] for p in ([coords] if result["type"] == "Polygon" else coords)
        ]
    out = []
    for poly in polygons:
        rotated = []
        for ring in poly:
            pts = [(float(x), float(y)) for x, y in ring]
            k = pts.index(min(pts))
            rotated.append(pts[k:] + pts[:k])
        out.append(rotated)
    return out
