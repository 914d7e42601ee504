"""Pairs where one operand lies wholly inside or outside the other (``overlay/contained.rs``,
``overlay/simple_ring.rs``): answered without noding the two together.

The outer operands are integer squares with holes, stray holes (outside their shell),
overlapping polygons, islands in holes and rings given the wrong way round, under polygon
structure and under fill rules; the inner operands are small squares (a simple ring, read
off directly), squares with a courtyard and squares with a kiosk in the courtyard (left
to the pipeline), placed deep inside, deep outside, in holes and across edges. Every
answer of every operation is checked against the exact area (unit cells of the integer
grid) and by geom's validator and shapely.
"""

from __future__ import annotations

import random
from fractions import Fraction

import pytest

shapely = pytest.importorskip("shapely")

import geom  # noqa: E402
from geom import batched  # noqa: E402

Square = tuple[int, int, int]  # x, y, side
Cells = frozenset[tuple[int, int]]


def _ring(square: Square, clockwise: bool = False) -> list[list[float]]:
    x, y, side = square
    pts = [[x, y], [x + side, y], [x + side, y + side], [x, y + side]]
    if clockwise:
        pts.reverse()
    return [[float(a), float(b)] for a, b in [*pts, pts[0]]]


def _cells(square: Square) -> set[tuple[int, int]]:
    x, y, side = square
    return {(i, j) for i in range(x, x + side) for j in range(y, y + side)}


# An outer operand: polygons of (shell, holes), the holes' winding as given.
Outer = list[tuple[Square, list[Square]]]

OUTERS: dict[str, Outer] = {
    # a district with a lake, and an island in the lake (a polygon of its own)
    "lake and island": [((0, 0, 60), [(15, 15, 30)]), ((26, 26, 8), [])],
    # polygon 0's hole lies outside its shell, inside polygon 1: it cuts nothing
    "stray hole": [((0, 0, 30), [(40, 5, 10)]), ((30, 0, 30), [])],
    # overlapping polygons: their union
    "overlapping": [((0, 0, 40), []), ((20, 20, 40), [(45, 45, 10)])],
    # two holes, one inside the other: both cut
    "nested holes": [((0, 0, 60), [(10, 10, 40), (20, 20, 10)])],
}


def _outer_geometry(outer: Outer, wrong_way: bool = False) -> dict[str, object]:
    return {
        "type": "MultiPolygon",
        "coordinates": [
            [_ring(shell, clockwise=wrong_way)]
            + [_ring(hole, clockwise=not wrong_way) for hole in holes]
            for shell, holes in outer
        ],
    }


def _outer_cells(outer: Outer) -> set[tuple[int, int]]:
    """Polygon structure: each polygon its shell minus its holes, polygons unioned."""
    out: set[tuple[int, int]] = set()
    for shell, holes in outer:
        cells = _cells(shell)
        for hole in holes:
            cells -= _cells(hole)
        out |= cells
    return out


# Inner operands, at a corner (x, y) of a 6 x 6 box: a square (one simple ring), a
# courtyard, a courtyard with a kiosk (a MultiPolygon).
def _inner(kind: str, x: int, y: int) -> tuple[dict[str, object], set[tuple[int, int]]]:
    square = (x, y, 6)
    if kind == "square":
        return {"type": "Polygon", "coordinates": [_ring(square)]}, _cells(square)
    courtyard = (x + 2, y + 2, 2)
    polygon = [_ring(square), _ring(courtyard, clockwise=True)]
    cells = _cells(square) - _cells(courtyard)
    if kind == "courtyard":
        return {"type": "Polygon", "coordinates": polygon}, cells
    kiosk = (x + 2, y + 2, 1)
    return (
        {"type": "MultiPolygon", "coordinates": [polygon, [_ring(kiosk)]]},
        cells | _cells(kiosk),
    )


def _expected(op: str, a: set[tuple[int, int]], b: set[tuple[int, int]]) -> Fraction:
    found = {
        "intersection": a & b,
        "union": a | b,
        "difference": a - b,
        "xor": a ^ b,
    }[op]
    return Fraction(len(found))


def _check(out: geom.Shape, expected: Fraction, what: str) -> None:
    assert Fraction(out.area) == expected, what
    assert not len(geom.validate(out)), what
    assert shapely.is_valid(shapely.geometry.shape(out.__geo_interface__)), what


OPS = ("intersection", "union", "difference", "xor")


@pytest.mark.parametrize("name", sorted(OUTERS))
@pytest.mark.parametrize("kind", ["square", "courtyard", "kiosk"])
def test_inner_shapes_anywhere_against_outer_structures(name: str, kind: str) -> None:
    outer = OUTERS[name]
    rng = random.Random(f"{name}/{kind}")
    for wrong_way in (False, True):
        big = _outer_geometry(outer, wrong_way)
        big_cells = _outer_cells(outer)
        for _ in range(6):
            x, y = rng.randrange(-10, 66), rng.randrange(-10, 66)
            small, small_cells = _inner(kind, x, y)
            for op in OPS:
                what = f"{name}, {kind} at ({x}, {y}), {op}, wrong way {wrong_way}"
                # the inner operand as subject and as clip: both sides of the table
                _check(geom.boolean(op, small, big), _expected(op, small_cells, big_cells), what)
                _check(
                    geom.boolean(op, big, small),
                    _expected(op, big_cells, small_cells),
                    what + ", reversed",
                )


@pytest.mark.parametrize(
    ("x", "y", "inside"),
    [(5, 5, True), (17, 17, False), (27, 27, True), (70, 5, False), (58, 30, None)],
)
def test_the_answers_of_the_settled_cases(x: int, y: int, inside: bool | None) -> None:
    # deep in the district, in its lake, on the island, outside, across its edge
    outer = OUTERS["lake and island"]
    big, big_cells = _outer_geometry(outer), _outer_cells(outer)
    small, small_cells = _inner("square", x, y)
    meet = geom.intersection(small, big)
    if inside is True:
        assert meet.area == 36.0
        assert geom.difference(small, big).is_empty
        assert geom.union(small, big).area == float(len(big_cells))
    elif inside is False:
        assert meet.is_empty
        assert geom.difference(small, big).area == 36.0
        assert geom.difference(big, small).area == float(len(big_cells))
    else:
        assert 0 < meet.area < 36.0
    _check(meet, _expected("intersection", small_cells, big_cells), f"({x}, {y})")


@pytest.mark.parametrize("rule", ["evenodd", "nonzero", "positive", "negative"])
def test_fill_rules_decide_the_side(rule: str) -> None:
    # two overlapping counter-clockwise squares and a clockwise one: windings 1, 2, -1
    rings = [_ring((0, 0, 40)), _ring((10, 10, 20)), _ring((50, 0, 20), clockwise=True)]
    big = {"type": "MultiPolygon", "coordinates": [[r] for r in rings]}
    windings: dict[tuple[int, int], int] = {}
    for square, w in (((0, 0, 40), 1), ((10, 10, 20), 1), ((50, 0, 20), -1)):
        for cell in _cells(square):
            windings[cell] = windings.get(cell, 0) + w
    keep = {
        "evenodd": lambda w: w % 2 == 1,
        "nonzero": lambda w: w != 0,
        "positive": lambda w: w > 0,
        "negative": lambda w: w < 0,
    }[rule]
    big_cells = {c for c, w in windings.items() if keep(w)}
    for x, y in [(2, 2), (15, 15), (55, 5), (80, 80), (8, 8)]:
        small, small_cells = _inner("square", x, y)
        inner_cells = small_cells if keep(1) else set()
        for op in OPS:
            out = geom.boolean(op, small, big, fill_rule=rule)
            _check(out, _expected(op, inner_cells, big_cells), f"{rule}, ({x}, {y}), {op}")


def test_a_degenerate_ring_of_the_outer_operand_is_still_reported() -> None:
    # the district has a zero-area ring far from the parcel: the pair is settled without
    # noding, and the warning still names the dropped ring
    needle = [[100.0, 100.0], [110.0, 110.0], [120.0, 120.0], [100.0, 100.0]]
    big = {"type": "MultiPolygon", "coordinates": [[_ring((0, 0, 60))], [needle]]}
    small, _ = _inner("square", 10, 10)
    with pytest.warns(geom.DegenerateGeometryWarning, match="polygon 1"):
        out = geom.intersection(small, big)
    assert out.area == 36.0


def test_contained_pairs_in_a_ragged_batch_match_their_own_calls() -> None:
    # parcels on a grid over a district with a lake: most pairs are settled; every one
    # agrees with its own call and with the exact area
    outer = OUTERS["lake and island"]
    big = shapely.geometry.shape(_outer_geometry(outer))
    big_cells = _outer_cells(outer)
    parcels = [shapely.box(x, y, x + 6, y + 6) for x in range(-6, 66, 6) for y in range(-6, 66, 6)]
    frames = batched.overlay(batched.ragged(parcels), batched.ragged([big]), "intersection")
    by_parcel = dict(zip(frames.left.tolist(), frames.shapes, strict=True))
    for k, parcel in enumerate(parcels):
        x, y = (int(v) for v in parcel.bounds[:2])
        expected = _expected("intersection", _cells((x, y, 6)), big_cells)
        found = by_parcel.get(k)
        assert (Fraction(found.area) if found is not None else 0) == expected, (x, y)
        if found is not None:
            _check(found, expected, f"parcel {k}")
            alone = geom.intersection(parcel, big)
            assert alone.coords.tolist() == found.coords.tolist()
