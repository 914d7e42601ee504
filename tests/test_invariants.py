"""Set-algebra invariants of geom's operations, as hypothesis properties.

Operands come from two strategies: polygons drawn point by point on a small
integer lattice, scaled by a power of two and shifted (so hypothesis can shrink
them to a few vertices), and the seeded generators of ``tests/common.py`` (holes,
multipolygons, shared edges, vertices on edges, mixed windings). Runs are
derandomized and bounded, so CI sees the same examples every time.

Areas are measured exactly (``benchmarks/oracle.py``): area of a result from its f64
coordinates in rationals, and area of the symmetric difference of two results by
the rational sweep, so the only slack is geom's own rounding. Every output vertex
is within about one grid unit of the true one, plus half an ulp of the coordinate
magnitude when converted to f64; a boundary of length L thus moves an area by at
most ``L * (grid_unit + ulp)``. Tolerance: ``TOLERANCE_FACTOR * (perimeter(A) +
perimeter(B)) * max(grid_unit, 2^-52 * extent)``, extent the largest coordinate
magnitude (chained operations stack a few such errors, hence the factor).
"""

from __future__ import annotations

import json
import math
from fractions import Fraction

import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import geom
from benchmarks import checks, oracle
from tests import common

OPS = ("union", "intersection", "difference", "xor")
TOLERANCE_FACTOR = 16
EMPTY = common.EMPTY

SETTINGS = settings(
    max_examples=100,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)


# ------------------------------------------------------------------ strategies


@st.composite
def lattice_polygons(draw: st.DrawFn) -> dict:
    """A polygon through 3-10 lattice points of ``[0, 8]^2`` in angular order
    (possibly non-simple where points line up), either winding, maybe with a
    second part, scaled by ``2^k`` and shifted by a dyadic offset."""
    parts = []
    for _ in range(draw(st.integers(1, 2))):
        points = draw(
            st.lists(
                st.tuples(st.integers(0, 8), st.integers(0, 8)),
                min_size=3,
                max_size=10,
                unique=True,
            )
        )
        (x0, y0), (x1, y1) = points[0], points[1]
        # A ring with all points on one line is degenerate (a warning, tested in
        # test_api); these properties are about rings that bound something.
        assume(any((x - x0) * (y1 - y0) != (y - y0) * (x1 - x0) for x, y in points))
        cx = sum(p[0] for p in points) / len(points) + 0.1
        cy = sum(p[1] for p in points) / len(points) + 0.07
        ring = sorted(points, key=lambda p: math.atan2(p[1] - cy, p[0] - cx))
        if draw(st.booleans()):
            ring.reverse()
        parts.append([[list(p) for p in ring]])
    k = draw(st.integers(-4, 12))
    dx = draw(st.integers(-64, 64)) * 2.0**k
    dy = draw(st.integers(-64, 64)) * 2.0**k
    geometry = common.multipolygon(*parts)
    scaled = [
        [[[x * 2.0**k + dx, y * 2.0**k + dy] for x, y in ring] for ring in poly]
        for poly in geometry["coordinates"]
    ]
    return {"type": "MultiPolygon", "coordinates": scaled}


def _has_area(geometry: dict) -> bool:
    # rings of fewer than 3 distinct points raise DegenerateGeometryWarning (an error
    # under the test settings); collinear rings are fine
    return all(
        len({(x, y) for x, y in ring}) >= 3 for poly in common.rings_of(geometry) for ring in poly
    )


seeded_shapes = st.builds(
    lambda kind, index, which: common.exact_case(kind, index)[which],
    st.sampled_from(common.EXACT_KINDS),
    st.integers(0, 10_000),
    st.integers(0, 1),
)

shapes = st.one_of(lattice_polygons(), seeded_shapes).filter(_has_area)


# ------------------------------------------------------------------ measures


def _perimeter(geometry: dict) -> float:
    return sum(
        math.dist(p, q)
        for poly in common.rings_of(geometry)
        for ring in poly
        for p, q in zip(ring, ring[1:] + ring[:1], strict=False)
    )


def _extent(*geometries: dict) -> float:
    values = [
        abs(v)
        for g in geometries
        for poly in common.rings_of(g)
        for ring in poly
        for point in ring
        for v in point
    ]
    return max(values, default=1.0)


def _tolerance(a: dict, b: dict, *results: geom.Shape) -> float:
    unit = max([r.grid_unit for r in results if r.grid_unit], default=0.0)
    return TOLERANCE_FACTOR * (_perimeter(a) + _perimeter(b)) * max(unit, 2.0**-52 * _extent(a, b))


def _area(shape: geom.Shape) -> Fraction:
    return oracle.exact_area_of_output(shape.polygons)


def _xor_area(r: geom.Shape, s: geom.Shape) -> Fraction:
    return oracle.region_area([r.polygons, s.polygons], [None, None], lambda x, y: x != y)


def _valid(*results: geom.Shape) -> None:
    """Valid by shapely and geom, and the structure reads back to the area."""
    for r in results:
        assert checks.problems(r) == []


def _exact(a: dict) -> Fraction:
    """``|A|`` by the rational oracle, not by geom."""
    return oracle.boolean_area("union", a, None)


def _case(a: dict, b: dict) -> str:
    return f"a = {json.dumps(a)}\nb = {json.dumps(b)}"


# ------------------------------------------------------------------ properties


@SETTINGS
@given(shapes, shapes)
def test_inclusion_exclusion(a: dict, b: dict) -> None:
    union, intersection = geom.union(a, b), geom.intersection(a, b)
    _valid(union, intersection)
    lhs = _area(union) + _area(intersection)
    rhs = _exact(a) + _exact(b)
    assert abs(lhs - rhs) <= _tolerance(a, b, union, intersection), _case(a, b)


@SETTINGS
@given(shapes, shapes)
def test_difference_is_disjoint_from_b(a: dict, b: dict) -> None:
    difference = geom.difference(a, b)
    overlap = geom.intersection(difference, b)
    _valid(difference, overlap)
    assert _area(overlap) <= _tolerance(a, b, difference, overlap), _case(a, b)
    # and A = (A - B) + (A n B), disjointly
    intersection = geom.intersection(a, b)
    assert abs(_area(difference) + _area(intersection) - _exact(a)) <= _tolerance(
        a, b, difference, intersection
    ), _case(a, b)


@SETTINGS
@given(shapes, shapes)
def test_xor_is_union_minus_intersection(a: dict, b: dict) -> None:
    xor = geom.xor(a, b)
    other = geom.difference(geom.union(a, b), geom.intersection(a, b))
    _valid(xor, other)
    assert _xor_area(xor, other) <= _tolerance(a, b, xor, other), _case(a, b)
    both_ways = geom.union(geom.difference(a, b), geom.difference(b, a))
    assert _xor_area(xor, both_ways) <= _tolerance(a, b, xor, both_ways), _case(a, b)
    assert geom.symmetric_difference(a, b).area == xor.area


@SETTINGS
@given(shapes, shapes, st.sampled_from(("union", "intersection", "xor")))
def test_commutativity(a: dict, b: dict, op: str) -> None:
    ab, ba = getattr(geom, op)(a, b), getattr(geom, op)(b, a)
    _valid(ab, ba)
    assert _xor_area(ab, ba) <= _tolerance(a, b, ab, ba), _case(a, b)


@SETTINGS
@given(shapes)
def test_op_with_itself(a: dict) -> None:
    itself = geom.union(a, EMPTY)
    union, intersection = geom.union(a, a), geom.intersection(a, a)
    difference, xor = geom.difference(a, a), geom.xor(a, a)
    _valid(itself, union, intersection, difference, xor)
    tolerance = _tolerance(a, a, union, intersection)
    assert _xor_area(union, itself) <= tolerance, _case(a, a)
    assert _xor_area(intersection, itself) <= tolerance, _case(a, a)
    # identical operands leave nothing at all, whatever the rounding
    for nothing in (difference, xor):
        assert nothing.is_empty, _case(a, a)
        assert nothing.polygons == [], _case(a, a)


@SETTINGS
@given(shapes)
def test_op_with_empty(a: dict) -> None:
    itself = geom.union(a, EMPTY)
    tolerance = _tolerance(a, EMPTY, itself)
    for r in (
        geom.union(EMPTY, a),
        geom.difference(a, EMPTY),
        geom.xor(a, EMPTY),
        geom.xor(EMPTY, a),
    ):
        _valid(r)
        assert _xor_area(r, itself) <= tolerance, _case(a, EMPTY)
    for r in (geom.intersection(a, EMPTY), geom.intersection(EMPTY, a), geom.difference(EMPTY, a)):
        assert r.is_empty, _case(a, EMPTY)
        assert r.polygons == [], _case(a, EMPTY)
    # resolving one operand alone gives its true area
    assert abs(_area(itself) - _exact(a)) <= tolerance, _case(a, EMPTY)


@SETTINGS
@given(shapes, shapes, st.sampled_from(OPS))
def test_result_is_idempotent_input(a: dict, b: dict, op: str) -> None:
    # a result fed back in unchanged comes out unchanged (it is already resolved)
    r = getattr(geom, op)(a, b)
    again = geom.union(r, EMPTY)
    _valid(r, again)
    assert _xor_area(r, again) <= _tolerance(a, b, r, again), _case(a, b)
    assert r.area == pytest.approx(float(_area(r)), rel=1e-12, abs=1e-300)


@SETTINGS
@given(shapes, shapes)
def test_union_all_matches_pairwise_union(a: dict, b: dict) -> None:
    together = geom.union_all([a, b])
    pairwise = geom.union(a, b)
    _valid(together)
    assert _xor_area(together, pairwise) <= _tolerance(a, b, together, pairwise), _case(a, b)


@SETTINGS
@given(shapes, shapes, st.lists(st.integers(0, 1), min_size=1, max_size=5))
def test_union_all_with_repeated_operands_is_union_all(a: dict, b: dict, extra: list[int]) -> None:
    # one overlay over all operands: repeating one adds no crossing and moves no vertex
    once = geom.union_all([a, b])
    again = geom.union_all([a, b] + [(a, b)[k] for k in extra])
    _valid(once, again)
    assert again.__geo_interface__ == once.__geo_interface__, _case(a, b)


def _vertices(shape: geom.Shape) -> set[tuple[float, float]]:
    return {(float(x), float(y)) for poly in shape.polygons for ring in poly for x, y in ring}


@SETTINGS
@given(shapes, shapes, st.sampled_from(OPS))
def test_an_operand_that_changes_nothing_comes_back_unchanged(a: dict, b: dict, op: str) -> None:
    # union(result, part) for a part of result: result itself for any op, and A and B
    # when result = A u B has no rounded crossing (every vertex one of the inputs', so
    # result covers A and B exactly): the answer is result, coordinate for coordinate
    # (a resolved shape is its own normal form). Where a crossing was rounded, A or B
    # pokes out of result by a sliver under a unit wide, and the answer is not result
    result = getattr(geom, op)(a, b)
    parts = [result]
    inputs = {
        (float(x), float(y)) for g in (a, b) for p in common.rings_of(g) for r in p for x, y in r
    }
    if op == "union" and _vertices(result) <= inputs:
        parts += [a, b]
    for part in parts:
        again = geom.union(result, part)
        _valid(again)
        assert again.__geo_interface__ == result.__geo_interface__, _case(a, b)


@SETTINGS
@given(shapes)
def test_union_with_itself_gives_the_resolved_shape_back(a: dict) -> None:
    # union(A, A) is union(A) (A resolved alone), coordinate for coordinate, and every
    # vertex that no crossing touches is one of A's own, bit for bit (these operands'
    # coordinates are exact on the grid)
    resolved = geom.union(a, EMPTY)
    twice = geom.union(a, a)
    _valid(twice)
    assert twice.__geo_interface__ == resolved.__geo_interface__, _case(a, a)
    own = {(float(x), float(y)) for poly in common.rings_of(a) for ring in poly for x, y in ring}
    if shapely.is_valid(shapely.geometry.shape(a)):
        assert _vertices(twice) <= own, _case(a, a)
