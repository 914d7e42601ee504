"""Polygons with holes whose boxes meet others' (``overlay/entangled.rs``): each is
resolved on its own before the overlay, in batches of polygons whose extents are apart.
Overlapping holed squares, stray holes and islands in holes, in one operand, several
batches deep; every answer valid by geom's validator and shapely, and its area the
exact area of the region (``fractions`` on the input coordinates, integer squares).
"""

from __future__ import annotations

import random
from fractions import Fraction

import pytest

shapely = pytest.importorskip("shapely")

import geom  # noqa: E402

Square = tuple[int, int, int]  # x, y, side


def _ring(x: int, y: int, side: int, clockwise: bool = False) -> list[list[float]]:
    pts = [[x, y], [x + side, y], [x + side, y + side], [x, y + side]]
    if clockwise:
        pts.reverse()
    return [[float(a), float(b)] for a, b in [*pts, pts[0]]]


def _polygons(seed: int, count: int) -> list[tuple[Square, Square | None]]:
    """Squares of side 10-30 on a 60 x 60 field (overlapping, so boxes meet in both
    axes), most with a square hole inside."""
    rng = random.Random(seed)
    out = []
    for _ in range(count):
        side = rng.randrange(10, 31)
        x, y = rng.randrange(0, 60), rng.randrange(0, 60)
        hole = None
        if rng.random() < 0.7:
            inner = rng.randrange(2, side - 4)
            hx, hy = x + rng.randrange(1, side - inner), y + rng.randrange(1, side - inner)
            hole = (hx, hy, inner)
        out.append(((x, y, side), hole))
    return out


def _exact_area(polygons: list[tuple[Square, Square | None]]) -> Fraction:
    """The area of the union, exactly: unit cells of the integer grid covered by some
    shell and not inside its hole."""
    cells: set[tuple[int, int]] = set()
    for (x, y, side), hole in polygons:
        for i in range(x, x + side):
            for j in range(y, y + side):
                if hole is not None:
                    hx, hy, inner = hole
                    if hx <= i < hx + inner and hy <= j < hy + inner:
                        continue
                cells.add((i, j))
    return Fraction(len(cells))


@pytest.mark.parametrize("seed", range(6))
def test_overlapping_holed_polygons_in_one_operand(seed: int) -> None:
    polygons = _polygons(seed, 40)
    coordinates = []
    for (x, y, side), hole in polygons:
        rings = [_ring(x, y, side)]
        if hole is not None:
            rings.append(_ring(*hole, clockwise=True))
        coordinates.append(rings)
    operand = {"type": "MultiPolygon", "coordinates": coordinates}
    out = geom.union_all([operand])
    assert not len(geom.validate(out))
    assert shapely.is_valid(shapely.geometry.shape(out.__geo_interface__))
    assert Fraction(out.area) == _exact_area(polygons)
    # the same polygons as operands of their own: the same answer
    one_each = geom.union_all([{"type": "Polygon", "coordinates": c} for c in coordinates])
    assert one_each.coords.tolist() == out.coords.tolist()


def test_a_stray_hole_cancels_no_other_polygon() -> None:
    # polygon 0's hole lies outside its shell, inside polygon 1: alone, polygon 0 is its
    # shell; summed windings would cut the hole out of polygon 1
    stray = {
        "type": "MultiPolygon",
        "coordinates": [
            [_ring(0, 0, 10), _ring(13, 3, 4, clockwise=True)],
            [_ring(10, 0, 10)],
        ],
    }
    out = geom.union_all([stray])
    assert out.area == 200.0
    assert len(out) == 1
    assert not len(geom.validate(out))
