"""Small features beside huge coordinates.

One grid fitted to every coordinate has a unit of ``2^-60`` of the largest: a feature
``1e-12`` of that size keeps a few hundred grid steps, one of ``1e-18`` none. An
intersection lies inside the common box of its operands, so the kernel cuts both
operands to a box around it first and fits the grid there (``geom_kernel::focus``).

The family: a small star ``B`` of size ``s`` near the origin, against an operand ``A``
reaching ``L = s / ratio`` for ratios ``1e-6 .. 1e-12`` (and ``1e-200`` for the
intersection):

- ``hole``: a square of half-side ``L`` with a small star-shaped hole beside ``B``;
- ``spike``: a triangle with one vertex beside ``B`` and two at distance ``L``, so its
  edges from the small vertex to the far ones cross ``B``;
- ``far part``: ``A`` is a small star beside ``B`` plus a square far away.

Every operation's output is valid (geom's validator and shapely). The intersection's
area and its symmetric difference with the truth are checked against the exact rational
oracle with an error bound from the answer's own coordinates: ``16 * perimeter(B) * u``
with ``u = 2^-52 * max |coordinate of the answer|``, whatever ``L``. The other
operations, whose answers reach ``L``, are checked against the same oracle with the
bound of ``tests/checks.py`` (relative to their own coordinates too, which reach ``L``).
"""

from __future__ import annotations

import itertools
import math
import random
from typing import Any

import numpy as np
import pytest
import shapely

import geom
from benchmarks import checks, oracle
from tests import common

RATIOS = (1e-6, 1e-8, 1e-10, 1e-12)
KINDS = ("hole", "spike", "far part")
OPS = ("union", "intersection", "difference", "xor")
FACTOR = 16


def _star(rng: random.Random, center: tuple[float, float], size: float) -> list[list[float]]:
    ring = common.star_ring(rng, rng.randint(5, 12), center, 0.4 * size, size)
    return [*ring, ring[0]]


def _case(kind: str, index: int, ratio: float) -> tuple[dict[str, Any], dict[str, Any]]:
    rng = common.rng_for("scale", kind, index)
    s = math.ldexp(rng.uniform(1.0, 2.0), rng.randint(-20, 20))
    big = s / ratio
    c = (rng.uniform(-2, 2) * s, rng.uniform(-2, 2) * s)
    b = {"type": "Polygon", "coordinates": [_star(rng, c, s)]}
    near = (c[0] + rng.uniform(-0.25, 0.25) * s, c[1] + rng.uniform(-0.25, 0.25) * s)
    if kind == "hole":
        shell = [[-big, -big], [big, -big], [big, big], [-big, big], [-big, -big]]
        hole = _star(rng, near, 0.5 * s)[::-1]
        a = {"type": "Polygon", "coordinates": [shell, hole]}
    elif kind == "spike":
        far_x = [big, c[1] + rng.uniform(-0.5, 0.5) * s]
        far_y = [c[0] + rng.uniform(-0.5, 0.5) * s, big]
        a = {"type": "Polygon", "coordinates": [[list(near), far_x, far_y, list(near)]]}
    else:
        far = [[big, big], [1.5 * big, big], [1.5 * big, 1.25 * big], [big, big]]
        a = {"type": "MultiPolygon", "coordinates": [[_star(rng, near, 0.7 * s)], [far]]}
    return a, b


CASES = [(kind, index, ratio) for kind in KINDS for index, ratio in enumerate(RATIOS * 3)]


def _perimeter(g: dict[str, Any]) -> float:
    polygons = [g["coordinates"]] if g["type"] == "Polygon" else g["coordinates"]
    return sum(
        math.dist(p, q) for poly in polygons for ring in poly for p, q in itertools.pairwise(ring)
    )


def _own_unit(result: geom.Shape) -> float:
    """``2^-52`` of the answer's own largest coordinate (not the operands')."""
    rings = [ring for poly in result.polygons for ring in poly if len(ring)]
    largest = max((float(abs(ring).max()) for ring in rings), default=0.0)
    return math.ldexp(largest, -52)


@pytest.mark.parametrize(("kind", "index", "ratio"), CASES)
def test_the_intersection_keeps_the_small_features_precision(
    kind: str, index: int, ratio: float
) -> None:
    a, b = _case(kind, index, ratio)
    result = geom.intersection(a, b)
    assert checks.problems(result) == [], (kind, index)
    error, mismatch, truth = checks.oracle_errors("intersection", result, a, b)
    assert truth > 0, "the family's intersections are not empty"
    bound = FACTOR * _perimeter(b) * _own_unit(result)
    assert error <= bound, (kind, index, float(error), bound)
    assert mismatch <= bound, (kind, index, float(mismatch), bound)


@pytest.mark.parametrize(("kind", "index", "ratio"), CASES[::3])
@pytest.mark.parametrize("op", OPS)
def test_every_operation_is_valid_beside_huge_coordinates(
    kind: str, index: int, ratio: float, op: str
) -> None:
    a, b = _case(kind, index, ratio)
    result = getattr(geom, op)(a, b)
    assert checks.problems(result) == [], (kind, index, op)
    error, _, truth = checks.oracle_errors(op, result, a, b)
    side = checks.side(a, b)
    bound = checks.bound(
        float(truth), side, _perimeter(a) + _perimeter(b), checks.rounding_unit(result)
    )
    assert error <= bound, (kind, index, op, float(error), bound)


def test_a_unit_square_in_a_triangle_reaching_1e300() -> None:
    # the case: the triangle contains the square (x + y <= 2 < 1e300), so the
    # intersection is the square, area 1 by the exact oracle (not 0.5)
    triangle = {"type": "Polygon", "coordinates": [[[0, 0], [1e300, 0], [0, 1e300], [0, 0]]]}
    square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]]}
    assert oracle.boolean_area("intersection", triangle, square) == 1
    result = geom.intersection(triangle, square)
    assert checks.problems(result) == []
    assert result.__geo_interface__ == square | {
        "type": "MultiPolygon",
        "coordinates": [square["coordinates"]],
    }


@pytest.mark.parametrize("exponent", [20, 100, 200, 300])
def test_a_small_star_inside_a_huge_square(exponent: int) -> None:
    rng = common.rng_for("scale", "huge square", exponent)
    big = 10.0**exponent
    a = {
        "type": "Polygon",
        "coordinates": [[[-big, -big], [big, -big], [big, big], [-big, big], [-big, -big]]],
    }
    b = {"type": "Polygon", "coordinates": [_star(rng, (0.25, -0.5), 1.0)]}
    rng_again = common.rng_for("scale", "huge square", exponent)
    result = geom.intersection(a, b)
    assert checks.problems(result) == []
    # inside the square, the intersection is the star itself: its vertices, each within
    # half a unit of the focused grid (coordinates finer than the unit are rounded)
    unit = result.grid_unit
    assert unit is not None
    got = sorted((float(x), float(y)) for x, y in result.polygons[0][0].tolist())
    want = sorted((float(x), float(y)) for x, y in _star(rng_again, (0.25, -0.5), 1.0)[:-1])
    assert len(result.polygons) == 1
    assert len(got) == len(want)
    assert unit <= 2.0**-50
    assert all(math.dist(p, q) <= unit for p, q in zip(got, want, strict=True))
    error = abs(
        oracle.exact_area_of_output(result.polygons) - oracle.boolean_area("intersection", a, b)
    )
    assert error <= FACTOR * _perimeter(b) * unit


def test_a_degenerate_ring_is_still_reported_when_focused() -> None:
    # the cut leaves the far square without area; only the input's own degenerate ring
    # is reported
    big = 1e200
    a = {
        "type": "MultiPolygon",
        "coordinates": [
            [[[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]],
            [[[big, big], [2 * big, big], [2 * big, 2 * big], [big, big]]],
            [[[1, 1], [2, 2], [3, 3], [1, 1]]],
        ],
    }
    b = {"type": "Polygon", "coordinates": [[[1, 1], [3, 1], [3, 3], [1, 3], [1, 1]]]}
    with pytest.warns(geom.DegenerateGeometryWarning, match="polygon 2, ring 0") as caught:
        result = geom.intersection(a, b)
    assert len(caught) == 1
    assert "polygon 1" not in str(caught[0].message)
    assert result.area == 4.0


def _near_part(result: geom.Shape, big: float) -> list[list[Any]]:
    """The answer's polygons near the origin (the far square's are beyond big / 2)."""
    return [
        [ring.tolist() for ring in poly]
        for poly in result.polygons
        if float(abs(poly[0]).max()) < big / 2
    ]


def _as_shape(polygons: list[list[Any]]) -> dict[str, Any]:
    return {"type": "MultiPolygon", "coordinates": [[[*r, r[0]] for r in p] for p in polygons]}


def _span_bits(result: geom.Shape) -> float:
    """``log2`` of the answer's largest nonzero coordinate magnitude over its smallest."""
    magnitudes = np.abs(np.concatenate([r for p in result.polygons for r in p]))
    nonzero = magnitudes[magnitudes > 0]
    return math.log2(float(nonzero.max()) / float(nonzero.min()))


def _assert_valid(result: geom.Shape, big: float) -> None:
    """The answer is valid by shapely and geom; where its magnitudes span more than the
    exact validator's ``2^930`` (the cases here are far from that edge), geom refuses it
    as ``too_wide`` and judges its near and far parts (boxes apart, so the whole is
    valid when both are) on their own."""
    if _span_bits(result) < 929:
        assert checks.problems(result) == []
        return
    with pytest.raises(geom.InvalidGeometryError, match="too wide") as caught:
        geom.validate(result)
    assert caught.value.kind == "too_wide"
    near = _near_part(result, big)
    far = [[r.tolist() for r in p] for p in result.polygons if float(abs(p[0]).max()) >= big / 2]
    assert near, "the near part is there"
    assert far, "the far part is there"
    for part in (near, far):
        assert geom.validate(_as_shape(part), rfc7946=True) == []
    flat = shapely.MultiPolygon([shapely.Polygon(p[0], p[1:]) for p in result.polygons])
    assert shapely.is_valid(flat), shapely.is_valid_reason(flat)


@pytest.mark.parametrize("exponent", [12, 100, 300])
@pytest.mark.parametrize("op", OPS)
def test_parts_apart_from_a_huge_one_are_computed_on_their_own_grid(exponent: int, op: str) -> None:
    # A: a small star plus a square at 10^exponent; B: a small star beside A's. The far
    # square's box meets nothing: it passes through as given (union, xor, difference)
    # or goes (intersection), and the small parts keep their own precision
    rng = common.rng_for("scale", "apart", exponent, op)
    big = 10.0**exponent
    far = [[big, big], [2 * big, big], [2 * big, 2 * big], [big, 2 * big], [big, big]]
    small_a = [_star(rng, (0.0, 0.0), 1.0)]
    b = {"type": "Polygon", "coordinates": [_star(rng, (0.5, 0.25), 1.0)]}
    a = {"type": "MultiPolygon", "coordinates": [small_a, [far]]}
    result = getattr(geom, op)(a, b)
    _assert_valid(result, big)
    far_kept = [p for p in result.polygons if float(abs(p[0]).max()) >= big / 2]
    if op == "intersection":
        assert far_kept == []
    else:
        assert len(far_kept) == 1
        assert sorted(map(tuple, far_kept[0][0].tolist())) == sorted(map(tuple, far[:-1]))
    near = _near_part(result, big)
    small = {"type": "Polygon", "coordinates": small_a}
    truth = oracle.boolean_area(op, small, b)
    error = abs(oracle.exact_area_of_output(near) - truth)
    assert error <= FACTOR * (_perimeter(small) + _perimeter(b)) * 2.0**-52


FAR_CASES = [(index, ratio) for kind, index, ratio in CASES if kind == "far part"]


@pytest.mark.parametrize(("index", "ratio"), FAR_CASES)
@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("far_in", ["a", "b"])
def test_a_small_feature_beside_a_far_part_keeps_its_own_precision(
    index: int, ratio: float, op: str, far_in: str
) -> None:
    # the family's far part: one operand a small star plus a far triangle at s / ratio,
    # the other a small star of size s. Every operation's answer, far triangle included,
    # is within the bound of the small stars' own coordinates of the exact truth (one
    # grid for everything would give 1 / ratio times that)
    with_far, other = _case("far part", index, ratio)
    a, b = (with_far, other) if far_in == "a" else (other, with_far)
    result = getattr(geom, op)(a, b)
    assert checks.problems(result) == [], (index, op)
    error, mismatch, _ = checks.oracle_errors(op, result, a, b)
    small = {"type": "Polygon", "coordinates": with_far["coordinates"][0]}
    largest = max(
        abs(v) for g in (small, other) for ring in g["coordinates"] for p in ring for v in p
    )
    bound = FACTOR * (_perimeter(small) + _perimeter(other)) * math.ldexp(largest, -52)
    assert error <= bound, (index, op, float(error), bound)
    assert mismatch <= bound, (index, op, float(mismatch), bound)
    far = with_far["coordinates"][1][0]
    kept = [p for p in result.polygons if float(abs(p[0]).max()) >= abs(far[0][0]) / 2]
    if op == "intersection" or (op == "difference" and far_in == "b"):
        assert kept == []
    else:
        # the far triangle passes through as given, bit for bit
        assert [sorted(map(tuple, p[0].tolist())) for p in kept] == [sorted(map(tuple, far[:-1]))]


@pytest.mark.parametrize("exponent", [12, 300])
def test_union_all_keeps_a_small_part_beside_a_far_one(exponent: int) -> None:
    # union_all([star, far square, star]): the stars' union on their own grid, the far
    # square as given
    rng = common.rng_for("scale", "union_all apart", exponent)
    big = 10.0**exponent
    far = [[big, big], [2 * big, big], [2 * big, 2 * big], [big, 2 * big], [big, big]]
    stars = [{"type": "Polygon", "coordinates": [_star(rng, c, 1.0)]} for c in ((0, 0), (0.5, 0))]
    square = {"type": "Polygon", "coordinates": [far]}
    result = geom.union_all([stars[0], square, stars[1]])
    _assert_valid(result, big)
    near = _near_part(result, big)
    error = abs(oracle.exact_area_of_output(near) - oracle.boolean_area("union", *stars))
    assert error <= FACTOR * (_perimeter(stars[0]) + _perimeter(stars[1])) * 2.0**-52
    kept = [
        sorted(map(tuple, p[0].tolist()))
        for p in result.polygons
        if float(abs(p[0]).max()) >= big / 2
    ]
    assert kept == [sorted(map(tuple, far[:-1]))]
