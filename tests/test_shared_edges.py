"""Shared edges: checkerboards, cell layers with holes and stacked cells under fill rules.

The kernel merges an edge that several rings run along (either way) into one segment
before its sweep. These inputs are made of such edges: every cell border of a
checkerboard lies on a neighbour's, reversed; a layer's parcels share their borders
with each other and with the other layer's; under a fill rule, stacked cells run the
same edges in the same direction. Every answer is held to the exact rational area of
the oracle (``benchmarks/oracle.py``), to a zero-area xor with the true point set, and
to geom's validator and shapely's.
"""

from __future__ import annotations

import random
from fractions import Fraction
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import geom
from benchmarks import checks, oracle

OPS = ("union", "intersection", "difference", "xor")
Ring = list[list[float]]


def _square(x: float, y: float, side: float, clockwise: bool = False) -> Ring:
    ring = [[x, y], [x + side, y], [x + side, y + side], [x, y + side]]
    return ring[::-1] if clockwise else ring


def _multipolygon(polygons: list[list[Ring]]) -> dict[str, Any]:
    closed = [[ring + [ring[0]] for ring in polygon] for polygon in polygons]
    return {"type": "MultiPolygon", "coordinates": closed}


def checkerboard(m: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """The black against the white cells of an ``m`` x ``m`` checkerboard."""
    cells = [[(i + j) % 2 for i in range(m)] for j in range(m)]
    black = [[_square(i, j, 1)] for j in range(m) for i in range(m) if cells[j][i] == 0]
    white = [[_square(i, j, 1)] for j in range(m) for i in range(m) if cells[j][i] == 1]
    return _multipolygon(black), _multipolygon(white)


def layers(seed: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """Two layers of parcels on one lattice: each cell of side 4 is a square parcel
    (some with a square hole of side 2, some with an island in that hole), or two
    triangles split along a diagonal, or left empty; layer B's lattice is shifted by
    half a cell on some rows, so its borders run along A's and across them."""
    rng = random.Random(seed)
    m = rng.randint(3, 5)

    def layer(shift: float) -> list[list[Ring]]:
        parts: list[list[Ring]] = []
        for j in range(m):
            dx = shift if j % 2 else 0.0
            for i in range(m):
                x, y = 4 * i + dx, 4 * j
                kind = rng.randrange(6)
                if kind == 0:
                    continue
                if kind == 1:
                    a, b, c, d = [x, y], [x + 4, y], [x + 4, y + 4], [x, y + 4]
                    parts += [[[a, b, c]], [[a, c, d]]]
                elif kind == 2:
                    parts.append([_square(x, y, 4), _square(x + 1, y + 1, 2, clockwise=True)])
                elif kind == 3:
                    parts.append([_square(x, y, 4), _square(x + 1, y + 1, 2, clockwise=True)])
                    parts.append([_square(x + 1.5, y + 1.5, 1)])
                else:
                    parts.append([_square(x, y, 4)])
        return parts

    return _multipolygon(layer(0.0)), _multipolygon(layer(rng.choice([0.0, 2.0])))


def stacked(seed: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """Rings of unit cells stacked on each other (each drawn once to three times, either
    orientation) in both operands: the same edges run in one direction by several rings,
    what a fill rule reads."""
    rng = random.Random(seed)
    m = rng.randint(3, 5)

    def operand() -> list[list[Ring]]:
        parts: list[list[Ring]] = []
        for j in range(m):
            for i in range(m):
                for _ in range(rng.choice([0, 1, 1, 2, 3])):
                    parts.append([_square(i, j, 1, clockwise=rng.random() < 0.3)])
        return parts or [[_square(0, 0, 1)]]

    return _multipolygon(operand()), _multipolygon(operand())


def check(
    op: str, a: dict[str, Any], b: dict[str, Any], fill_rule: str | None, expected: Fraction
) -> None:
    """The answer's exact area is ``expected``, it covers exactly the true point set, and
    it is valid by geom's validator and shapely's."""
    result = getattr(geom, op)(a, b, fill_rule=fill_rule)
    assert oracle.exact_area_of_output(result.polygons) == expected, (op, fill_rule)
    assert oracle.exact_xor_with_truth(result.polygons, op, a, b, fill_rule, fill_rule) == 0
    assert checks.problems(result) == [], (op, fill_rule)


@pytest.mark.parametrize("m", [2, 3, 4, 7])
def test_checkerboards_match_the_exact_areas(m: int) -> None:
    a, b = checkerboard(m)
    truth = oracle.boolean_areas(a, b)
    # The two colours tile the square, meeting only along their borders.
    assert truth["union"] == m * m
    assert truth["intersection"] == 0
    for op in OPS:
        check(op, a, b, None, truth[op])


def test_a_checkerboard_unions_to_one_square_ring() -> None:
    a, b = checkerboard(6)
    result = geom.union(a, b)
    assert len(result.polygons) == 1
    assert len(result.polygons[0]) == 1
    # Every cell corner on the square's border is a vertex of the answer or lies on one
    # of its straight sides: the answer's ring runs along the border only.
    ring = result.polygons[0][0]
    assert {(float(x), float(y)) for x, y in ring} >= {(0.0, 0.0), (6.0, 0.0), (6.0, 6.0)}
    assert all(x in (0, 6) or y in (0, 6) for x, y in ring)


@pytest.mark.parametrize("seed", range(12))
def test_layers_with_holes_match_the_exact_areas(seed: int) -> None:
    a, b = layers(seed)
    truth = oracle.boolean_areas(a, b)
    for op in OPS:
        check(op, a, b, None, truth[op])


@pytest.mark.parametrize("fill_rule", ["evenodd", "nonzero", "positive", "negative"])
@pytest.mark.parametrize("seed", range(4))
def test_stacked_cells_match_the_exact_areas_under_every_fill_rule(
    seed: int, fill_rule: str
) -> None:
    a, b = stacked(seed)
    truth = oracle.boolean_areas(a, b, fill_rule, fill_rule)
    for op in OPS:
        check(op, a, b, fill_rule, truth[op])


def test_a_layer_against_itself_is_itself() -> None:
    # Every edge shared by the two operands in one direction, and inside each operand
    # by neighbours the other way.
    a, _ = layers(3)
    truth = oracle.boolean_areas(a, a)
    assert truth["union"] == truth["intersection"] == truth["a"]
    assert truth["xor"] == 0
    for op in OPS:
        check(op, a, a, None, truth[op])


def bordered_parcels(
    rng: random.Random, m: int, side: int = 8, empty: float = 0.1
) -> list[list[Ring]]:
    """An ``m`` x ``m`` layer of parcels whose borders are polylines shared vertex for
    vertex by both neighbours (each walks it the other way): up to three points a
    border, a quarter cell off its line at most, so the parcels are mostly not convex
    and never meet themselves. A cell is left empty with probability ``empty``."""

    def border(a: tuple[int, int], b: tuple[int, int]) -> list[tuple[int, int]]:
        along = (0, 1) if a[0] == b[0] else (1, 0)
        steps = sorted(rng.sample(range(side // 4 + 1, 3 * side // 4), rng.randint(0, 3)))
        reach = side // 4 - 1
        inner = []
        for t in steps:
            off = rng.randint(-reach, reach)
            inner.append(
                (a[0] + along[0] * t + along[1] * off, a[1] + along[1] * t + along[0] * off)
            )
        return [a, *inner, b]

    corner = lambda i, j: (i * side, j * side)  # noqa: E731
    bottom = {
        (i, j): border(corner(i, j), corner(i + 1, j)) for i in range(m) for j in range(m + 1)
    }
    left = {(i, j): border(corner(i, j), corner(i, j + 1)) for i in range(m + 1) for j in range(m)}
    parcels: list[list[Ring]] = []
    for j in range(m):
        for i in range(m):
            if rng.random() < empty:
                continue
            ring = (
                bottom[i, j][:-1]
                + left[i + 1, j][:-1]
                + bottom[i, j + 1][::-1][:-1]
                + left[i, j][::-1][:-1]
            )
            parcels.append([[[float(x), float(y)] for x, y in ring]])
    return parcels


@pytest.mark.parametrize("seed", range(10))
def test_parcels_with_bent_shared_borders_match_the_exact_areas(seed: int) -> None:
    # Non-convex parcels (input, so watched for self-contact) merge their shared borders
    # and are tracked: the even parcels against the odd ones, and on every third seed
    # the whole layer against itself (every border shared across too).
    rng = random.Random(seed)
    parcels = bordered_parcels(rng, rng.randint(3, 5))
    a = _multipolygon(parcels[0::2])
    b = _multipolygon(parcels[1::2])
    if seed % 3 == 0:
        a = b = _multipolygon(parcels)
    truth = oracle.boolean_areas(a, b)
    for op in OPS:
        check(op, a, b, None, truth[op])


@pytest.mark.parametrize("seed", range(6))
def test_a_dissolve_of_bent_parcels_is_one_ring_of_their_area(seed: int) -> None:
    # Every cell a parcel: the union of all is one ring (the lattice's square with its
    # outer borders bent), of the parcels' summed area (they tile it).
    rng = random.Random(100 + seed)
    m = rng.randint(3, 6)
    parcels = bordered_parcels(rng, m, empty=0.0)
    result = geom.union_all([_multipolygon([p]) for p in parcels])
    assert checks.problems(result) == []
    assert [len(polygon) for polygon in result.polygons] == [1]
    total = sum((oracle.exact_area_of_output([p]) for p in parcels), Fraction(0))
    assert oracle.exact_area_of_output(result.polygons) == total


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    m=st.integers(2, 4),
    empty=st.sampled_from([0.0, 0.25]),
    op=st.sampled_from(OPS),
)
def test_bent_parcel_layers_under_hypothesis(seed: int, m: int, empty: float, op: str) -> None:
    # Two halves of a layer of bent parcels, or the layer against itself.
    rng = random.Random(seed)
    parcels = bordered_parcels(rng, m, empty=empty) or [[_square(0, 0, 1)]]
    a = _multipolygon(parcels[0::2])
    b = _multipolygon(parcels[1::2] or parcels)
    check(op, a, b, None, oracle.boolean_areas(a, b)[op])
