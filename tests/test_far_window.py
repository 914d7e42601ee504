"""Union, difference and xor of small features beside huge coordinates (the window).

One grid fitted to a triangle reaching ``L = 1e300`` has a unit of ``2^-60 L``: a unit
square inside it collapses. Outside a box ``D`` around the small operand every
operation's answer is the huge operand or nothing, so the kernel computes the answer
inside ``D`` on ``D``'s own grid and splices it with the huge operand's boundary outside
``D`` (``geom_kernel::window``); the cut points on ``D``'s boundary are dropped again.

The cases: a huge triangle ``(0,0), (L,0), (0,L)`` or square ``[-L, L]^2`` (with and
without a hole beside the feature) against unit squares inside, across the triangle's
edge, tiny hole-makers and stars, at ``L = 1e20, 1e100, 1e300``. Checked on each:

- the area and the point set against the exact rational oracle (``benchmarks/oracle``):
  for squares whose corners and crossings are doubles the answer is exact (the area of
  its symmetric difference with the truth is 0); for stars the error is bounded by the
  small feature's own ulps, not ``L``'s;
- validity by shapely and by geom's exact validator; where the answer's magnitudes span
  more than the validator's ``2^930`` (unit features beside ``1e300``) geom refuses it
  as ``too_wide``, and shapely judges alone (on the answer scaled by ``2^-500``, which
  GEOS can square) beside the exact comparison with the known answer;
- the huge operand's vertices outside ``D`` come back bit for bit, and no vertex is
  output that is neither an input vertex nor a crossing of the two operands.
"""

from __future__ import annotations

import math
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import geom
from benchmarks import checks
from tests import common
from tests.far_shapes import (
    assert_valid,
    huge_square,
    points,
    polygon,
    rings,
    square,
    triangle,
)

SCALES = (1e20, 1e100, 1e300)
OPS = ("union", "intersection", "difference", "xor")


def _exact(op: str, a: dict[str, Any], b: dict[str, Any]) -> geom.Shape:
    """``op(a, b)``, valid and exactly the true point set."""
    result: geom.Shape = getattr(geom, op)(a, b)
    assert_valid(result)
    error, mismatch, _ = checks.oracle_errors(op, result, a, b)
    assert error == 0, (op, float(error))
    assert mismatch == 0, (op, float(mismatch))
    return result


@pytest.mark.parametrize("big", SCALES)
def test_a_unit_square_inside_a_hugetriangle(big: float) -> None:
    a, b = triangle(big), polygon(square(1.0, 1.0, 2.0, 2.0))
    corners = [(0.0, 0.0), (big, 0.0), (0.0, big)]
    hole = [(1.0, 1.0), (1.0, 2.0), (2.0, 2.0), (2.0, 1.0)]
    union = _exact("union", a, b)
    assert rings(union) == [[corners]]
    # computed on the window's grid (2^-60 of about 2^7), not on one fitted to big
    assert union.grid_unit is not None
    assert union.grid_unit <= 2.0**-50
    assert rings(_exact("difference", a, b)) == [[corners, hole]]
    assert rings(_exact("xor", a, b)) == [[corners, hole]]
    assert rings(_exact("xor", b, a)) == [[corners, hole]]
    assert _exact("difference", b, a).polygons == []
    assert rings(_exact("intersection", a, b)) == [
        [[(1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0)]]
    ]


@pytest.mark.parametrize("big", SCALES)
def test_a_square_across_the_huge_edge(big: float) -> None:
    a, b = triangle(big), polygon(square(1.0, -1.0, 2.0, 1.0))
    union = _exact("union", a, b)
    assert rings(union) == [
        [[(0.0, 0.0), (1.0, 0.0), (1.0, -1.0), (2.0, -1.0), (2.0, 0.0), (big, 0.0), (0.0, big)]]
    ]
    difference = _exact("difference", a, b)
    assert rings(difference) == [
        [[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (2.0, 1.0), (2.0, 0.0), (big, 0.0), (0.0, big)]]
    ]
    below = _exact("difference", b, a)
    assert rings(below) == [[[(1.0, -1.0), (2.0, -1.0), (2.0, 0.0), (1.0, 0.0)]]]
    xor = _exact("xor", a, b)
    assert sorted(rings(xor)) == sorted(rings(difference) + rings(below))
    _exact("intersection", a, b)


@pytest.mark.parametrize("big", SCALES)
@pytest.mark.parametrize("side", [2.0**-10, 2.0**-40])
def test_a_tiny_square_makes_a_hole(big: float, side: float) -> None:
    a = huge_square(big)
    b = polygon(square(0.5, 0.25, 0.5 + side, 0.25 + side))
    result = _exact("difference", a, b)
    assert len(result.polygons) == 1
    assert len(result.polygons[0]) == 2, "a shell and the hole"
    assert points(result) == points(a) | points(b)
    corners = [(-big, -big), (big, -big), (big, big), (-big, big)]
    assert rings(_exact("union", a, b)) == [[corners]]


@pytest.mark.parametrize("big", [1e20, 1e100, 1e250])
@pytest.mark.parametrize("op", OPS)
def test_a_huge_square_with_a_hole_beside_the_feature(big: float, op: str) -> None:
    # the hole (3,3)-(5,5) is wholly inside the window; the feature overlaps it (the
    # huge operand passes through as given, so it must be proven valid: its own
    # magnitudes stay within the exact validator's 2^930, unlike 3 beside 1e300)
    a = huge_square(big, square(3.0, 3.0, 5.0, 5.0)[::-1])
    b = polygon(square(4.0, 4.0, 6.0, 6.0))
    corners = {(-big, -big), (big, -big), (big, big), (-big, big)}
    for first, second in ((a, b), (b, a)):
        result = _exact(op, first, second)
        # the huge corners are there, exactly, in every answer that keeps the outside
        keeps_outside = op in ("union", "xor") or (op == "difference" and first is a)
        assert (corners <= points(result)) == keeps_outside


@pytest.mark.parametrize("big", SCALES)
@pytest.mark.parametrize("op", ["union", "difference", "xor"])
def test_a_star_keeps_its_own_precision(big: float, op: str) -> None:
    rng = common.rng_for("far window", "star", big, op)
    star = common.star_ring(rng, 9, (1.5, -0.25), 0.4, 1.0)
    a, b = triangle(big), polygon(star)
    result = getattr(geom, op)(a, b)
    assert_valid(result)
    error, mismatch, truth = checks.oracle_errors(op, result, a, b)
    # the part of the star below the x axis is computed on the window's grid: its
    # error is an ulp of the star's coordinates (here at most 4), whatever big is
    perimeter = sum(math.dist(p, q) for p, q in zip(star, star[1:] + star[:1], strict=True))
    bound = 16 * perimeter * math.ldexp(4.0, -52)
    assert error <= bound, (op, float(error), bound)
    assert mismatch <= bound, (op, float(mismatch), bound)
    assert truth > 0
    assert {(big, 0.0), (0.0, big)} <= points(result)
    # nothing but input vertices and crossings with the x axis (y = 0 exactly)
    assert all(p in points(a) | points(b) or p[1] == 0.0 for p in points(result))


@settings(max_examples=40, deadline=None)
@given(
    exponent=st.integers(20, 270),
    corner=st.tuples(st.integers(-64, 64), st.integers(-64, 64)),
    size=st.tuples(st.integers(1, 64), st.integers(1, 64)),
    shift=st.integers(-30, 0),
    op=st.sampled_from(OPS),
    swap=st.booleans(),
    huge=st.sampled_from(("triangle", "square")),
)
def test_random_scales_give_the_exact_answer(
    exponent: int,
    corner: tuple[int, int],
    size: tuple[int, int],
    shift: int,
    op: str,
    swap: bool,
    huge: str,
) -> None:
    # a small square on a dyadic lattice, anywhere around the triangle's corner or the
    # square's centre: every corner and crossing is a double, so the answer is exact
    unit = math.ldexp(1.0, shift)
    x0, y0 = corner[0] * unit, corner[1] * unit
    small = polygon(square(x0, y0, x0 + size[0] * unit, y0 + size[1] * unit))
    big = float(10**exponent)
    large = triangle(big) if huge == "triangle" else huge_square(big)
    a, b = (small, large) if swap else (large, small)
    result = _exact(op, a, b)
    # the huge operand's far vertices are given back exactly wherever they are kept
    far = {p for p in points(large) if max(abs(p[0]), abs(p[1])) >= big}
    kept = points(result) & far
    assert kept in (set(), far)


def test_scales_alike_keep_the_ordinary_path() -> None:
    # a square of side 1e3 around a unit one: the one grid of both (its unit 2^-60 of
    # 1024) leaves the unit square 2^50 steps, over the window's 2^20: nothing changes
    a = huge_square(1e3)
    b = polygon(square(1.0, 1.0, 2.0, 2.0))
    result = geom.difference(a, b)
    assert result.grid_unit == math.ldexp(1.0, 10 - 60)


@pytest.mark.parametrize("big", SCALES)
@pytest.mark.parametrize("fill_rule", ["nonzero", "evenodd", "positive"])
@pytest.mark.parametrize("op", ["union", "difference", "xor"])
def test_a_huge_operand_under_a_fill_rule(big: float, fill_rule: str, op: str) -> None:
    # its rings are normalized on their own grid first (as the one grid would), then
    # the window keeps the small square's precision
    a, b = triangle(big), polygon(square(1.0, -1.0, 2.0, 1.0))
    result = getattr(geom, op)(a, b, fill_rule=fill_rule)
    assert_valid(result)
    error, mismatch, _ = checks.oracle_errors(op, result, a, b, fill_rule, fill_rule)
    assert error == 0, float(error)
    assert mismatch == 0, float(mismatch)
    assert rings(result) == rings(getattr(geom, op)(a, b))


@pytest.mark.parametrize("big", SCALES)
@pytest.mark.parametrize("op", ["union", "difference", "xor"])
def test_a_huge_operand_of_overlapping_parts(big: float, op: str) -> None:
    # two huge triangles that overlap are not valid polygon structure: their union is
    # computed on their own grid first, then the window splices the square into it
    a = {
        "type": "MultiPolygon",
        "coordinates": [
            triangle(big)["coordinates"],
            polygon([[0.0, 0.0], [big, 0.0], [big, big]])["coordinates"],
        ],
    }
    b = polygon(square(1.0, -1.0, 2.0, 1.0))
    result = _exact(op, a, b)
    assert {(big, 0.0), (big, big), (big / 2, big / 2), (0.0, big)} <= points(result)
    # the notch: the square's corners on the huge edge are the answer's vertices
    assert {(1.0, 0.0), (2.0, 0.0)} <= points(result)
