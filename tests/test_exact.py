"""geom against the exact rational oracle on small, exactly representable cases.

Every case's coordinates are integers or multiples of 1/8, exact in f64 and on the
kernel's power-of-two grid, so the only error left in geom's answer is the rounding
of new vertices (crossings) to the grid and then to f64. The oracle
(``benchmarks/oracle.py``, checked against shapely in ``test_oracle.py``) gives the exact
area of the true result. Per case and operation:

- ``|area(R) - area(T)| <= 1e-12 * max(area(T), 1e-3 * s^2)``, where R is geom's
  result read exactly (``Fraction(float)``), T the true result and s the larger
  side of the operands' joint bounding box. The floor: rounding a new vertex to
  f64 moves it by at most ``2^-53 s`` per coordinate, so a handful of them move an
  area by about ``1e-15 s^2``;
- the same bound on ``area(R xor T)``, exactly: a wrong piece of R cannot hide
  behind a compensating one;
- R is valid (shapely and geom, ``tests/checks.py``), shells are counter-clockwise and
  holes clockwise.

Cases are seeded (``tests/common.py``), so an id like ``on_edges-17-difference``
names one reproducible case; the assertion message carries it as GeoJSON.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction
from functools import cache

import pytest

import geom
from benchmarks import checks, oracle
from geom import _kernel
from tests import common

OPS = ("union", "intersection", "difference", "xor")
PER_KIND = 30  # x 9 kinds = 270 cases per operation
N_FILL_CASES = 15  # x 4 rules = 60 cases per operation
RELATIVE = 1e-12
FLOOR = 1e-3  # of s^2

EXACT = common.exact_cases(PER_KIND)
EXACT_BY_ID = {case_id: (a, b) for case_id, a, b in EXACT}
FILL_BY_ID = {
    f"{rule}-{i}": (rule, *common.fill_rule_case(i))
    for rule in common.FILL_RULES
    for i in range(N_FILL_CASES)
}


def _side(*operands: dict) -> float:
    xs = [x for g in operands for poly in common.rings_of(g) for ring in poly for x, _ in ring]
    ys = [y for g in operands for poly in common.rings_of(g) for ring in poly for _, y in ring]
    if not xs:
        return 1.0
    return max(max(xs) - min(xs), max(ys) - min(ys), 1e-300)


@cache
def _truth(case_id: str) -> dict[str, Fraction]:
    if case_id in EXACT_BY_ID:
        a, b = EXACT_BY_ID[case_id]
        return oracle.boolean_areas(a, b)
    rule, a, b = FILL_BY_ID[case_id]
    return oracle.boolean_areas(a, b, rule, rule)


def _reproducer(op: str, a: dict, b: dict, fill_rule: str | None) -> str:
    return f"geom.{op}(\n  {json.dumps(a)},\n  {json.dumps(b)},\n  fill_rule={fill_rule!r})"


def _signed_area(ring: object) -> Fraction:
    pts = [(Fraction(float(p[0])), Fraction(float(p[1]))) for p in ring]  # type: ignore[attr-defined]
    return (
        sum(
            (x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1], strict=True)),
            Fraction(0),
        )
        / 2
    )


def check(op: str, a: dict, b: dict, fill_rule: str | None, expected: Fraction) -> None:
    result = getattr(geom, op)(a, b, fill_rule=fill_rule)
    where = _reproducer(op, a, b, fill_rule)
    s = _side(a, b)
    tolerance = RELATIVE * max(float(expected), FLOOR * s * s)

    got = oracle.exact_area_of_output(result.polygons)
    error = abs(got - expected)
    assert error <= tolerance, (
        f"area {float(got)!r}, exact {float(expected)!r} "
        f"(error {float(error):.3g} > {tolerance:.3g})\n{where}"
    )

    assert checks.problems(result) == [], where
    for p, polygon in enumerate(result.polygons):
        for r, ring in enumerate(polygon):
            area = _signed_area(ring)
            assert (area > 0) if r == 0 else (area < 0), (
                f"polygon {p} ring {r} wound wrongly (signed area {float(area)})\n{where}"
            )

    mismatch = oracle.exact_xor_with_truth(result.polygons, op, a, b, fill_rule, fill_rule)
    assert mismatch <= tolerance, (
        f"area(result xor truth) = {float(mismatch):.3g} > {tolerance:.3g}\n{where}"
    )


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("case_id", list(EXACT_BY_ID))
def test_polygon_structure(case_id: str, op: str) -> None:
    a, b = EXACT_BY_ID[case_id]
    check(op, a, b, None, _truth(case_id)[op])


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("case_id", list(FILL_BY_ID))
def test_fill_rule(case_id: str, op: str) -> None:
    rule, a, b = FILL_BY_ID[case_id]
    check(op, a, b, rule, _truth(case_id)[op])


# ------------------------------------------------------- coordinates below the largest one


def _rotated_square(centre: float, half: float, angle: float) -> dict:
    c, s = math.cos(angle), math.sin(angle)
    corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
    return common.polygon(
        [[centre + dx * c - dy * s, centre + dx * s + dy * c] for dx, dy in corners]
    )


_DECIMALS = [3.1, 17.3, 31.7, 45.9]
# Largest coordinate about 50, the others decimals with a smaller exponent (ulps of 2^-48
# to 2^-51): the benchmark's "grid" family in small. A thin strip (its area is all
# boundary), and small squares against a rotated square (crossings to round).
BELOW_LARGEST = {
    "strip": (
        common.polygon([[0.4, 3.1], [31.7, 3.1], [31.7, 47.3], [0.4, 47.3]]),
        common.polygon([[31.6, 17.3], [49.7, 17.3], [49.7, 45.1], [31.6, 45.1]]),
    ),
    "squares": (
        common.multipolygon(
            *(
                [[[x, y], [x + 0.7, y], [x + 0.7, y + 0.7], [x, y + 0.7]]]
                for x in _DECIMALS
                for y in _DECIMALS
            )
        ),
        _rotated_square(24.6, 18.2, 0.3),
    ),
}


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("name", list(BELOW_LARGEST))
def test_coordinates_below_the_largest_convert_exactly(name: str, op: str) -> None:
    """The fitted grid has 7 bits over f64 (``_kernel.GRID_BITS`` = 60), so every input
    coordinate within ``2^-7`` of the largest is exact on it and the answer is as exact
    as f64 allows: within 1e-15 of the true area of the f64 input. With ``max / unit <
    2^53`` 31.7 and 17.3 moved by half a unit (2^-48), and the strip's intersection was
    off by 3.5e-14, the squares' by 1e-14.
    """
    a, b = BELOW_LARGEST[name]
    result = getattr(geom, op)(a, b)
    assert result.grid_unit == 2.0 ** (6 - _kernel.GRID_BITS)  # largest 49.7 < 2^6
    expected = oracle.boolean_area(op, a, b)
    where = _reproducer(op, a, b, None)
    error = abs(oracle.exact_area_of_output(result.polygons) - expected)
    assert error <= 1e-15 * expected, f"relative error {float(error / expected):.3g}\n{where}"
    mismatch = oracle.exact_xor_with_truth(result.polygons, op, a, b, None, None)
    assert mismatch <= 1e-15 * expected, f"area(result xor truth) {float(mismatch):.3g}\n{where}"


# ------------------------------------------------------------------ explicit fill-rule cases

SQUARE = [[0, 0], [4, 0], [4, 4], [0, 4]]
INNER = [[1, 1], [3, 1], [3, 3], [1, 3]]
SHIFTED = [[2, 2], [6, 2], [6, 6], [2, 6]]
BIG = common.polygon([[-1, -1], [7, -1], [7, 7], [-1, 7]])


def _paths(*rings: list[list[int]]) -> dict:
    return common.multipolygon(*([ring] for ring in rings))


# (name, operand, fill rule, exact area of the operand resolved alone)
SELF_CASES = [
    ("bowtie-evenodd", common.BOWTIE, "evenodd", 2),
    ("bowtie-nonzero", common.BOWTIE, "nonzero", 2),
    ("bowtie-positive", common.BOWTIE, "positive", 1),
    ("bowtie-negative", common.BOWTIE, "negative", 1),
    # two nested counter-clockwise squares: winding 2 inside the inner one
    ("nested-same-evenodd", _paths(SQUARE, INNER), "evenodd", 12),
    ("nested-same-nonzero", _paths(SQUARE, INNER), "nonzero", 16),
    ("nested-same-positive", _paths(SQUARE, INNER), "positive", 16),
    ("nested-same-negative", _paths(SQUARE, INNER), "negative", 0),
    # inner square clockwise: winding 0 inside it
    ("nested-opposite-nonzero", _paths(SQUARE, INNER[::-1]), "nonzero", 12),
    ("nested-opposite-positive", _paths(SQUARE, INNER[::-1]), "positive", 12),
    # both clockwise: only the negative rule fills
    ("clockwise-positive", _paths(SQUARE[::-1], SHIFTED[::-1]), "positive", 0),
    ("clockwise-negative", _paths(SQUARE[::-1], SHIFTED[::-1]), "negative", 28),
    ("overlap-evenodd", _paths(SQUARE, SHIFTED), "evenodd", 24),
    ("overlap-opposite-negative", _paths(SQUARE, SHIFTED[::-1]), "negative", 12),
    # the same square twice, opposite windings: winding 0 everywhere
    ("cancelling-nonzero", _paths(SQUARE, SQUARE[::-1]), "nonzero", 0),
]


@pytest.mark.parametrize(
    ("name", "operand", "rule", "area"), SELF_CASES, ids=[c[0] for c in SELF_CASES]
)
def test_explicit_fill_rule_cases(name: str, operand: dict, rule: str, area: int) -> None:
    assert oracle.boolean_area("union", operand, None, rule) == area
    check("union", operand, common.EMPTY, rule, Fraction(area))
    # the other operand is counter-clockwise: under "negative" it is empty
    for op, a, b in (
        ("intersection", operand, common.polygon(SQUARE)),
        ("difference", BIG, operand),
        ("xor", operand, BIG),
    ):
        check(op, a, b, rule, oracle.boolean_area(op, a, b, rule, rule))


def test_fill_rule_changes_the_answer() -> None:
    # the same paths give four different answers under the four rules
    operand = _paths(SQUARE, INNER, SHIFTED[::-1])
    areas = {
        rule: geom.union(operand, common.EMPTY, fill_rule=rule).area for rule in common.FILL_RULES
    }
    for rule, area in areas.items():
        assert area == pytest.approx(
            float(oracle.boolean_area("union", operand, None, rule)), rel=1e-12
        ), rule
    assert len(set(areas.values())) == 4
