"""The exact oracle of ``benchmarks/oracle.py`` is checked against shapely (GEOS) and by hand.

If the oracle were wrong, ``test_exact.py`` would judge the kernel against a wrong
answer, so it is validated independently here: known values, shapely's overlay on
valid random cases, and, for explicit fill rules, GEOS's arrangement of the ring
boundaries (``shapely.polygonize``) with each face classified by a winding number
computed point-wise (Sunday's crossing rule), not by the oracle's sweep.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import pytest
import shapely
from shapely.geometry import LineString, Polygon, shape

from benchmarks import oracle
from tests import common

OPS = ("union", "intersection", "difference", "xor")
SHAPELY_OPS = {
    "union": shapely.union,
    "intersection": shapely.intersection,
    "difference": shapely.difference,
    "xor": shapely.symmetric_difference,
}


def _structured(geometry: dict) -> shapely.Geometry:
    """Point set of polygon-structure semantics, built with GEOS: each polygon is the
    region of its shell minus that of its holes (which may stray outside the shell),
    the polygons are unioned; winding does not matter. Rings here are simple."""
    parts = []
    for poly in common.rings_of(geometry):
        shell = shapely.make_valid(Polygon(poly[0]))
        holes = shapely.union_all([shapely.make_valid(Polygon(h)) for h in poly[1:]])
        parts.append(shapely.difference(shell, holes))
    return shapely.union_all(parts) if parts else Polygon()


# ------------------------------------------------------------------ known values


def test_unit_squares() -> None:
    b = common.translate(common.UNIT_SQUARE, 0.5, 0.5)
    areas = oracle.boolean_areas(common.UNIT_SQUARE, b)
    assert areas == {
        "a": 1,
        "b": 1,
        "union": Fraction(7, 4),
        "intersection": Fraction(1, 4),
        "difference": Fraction(3, 4),
        "reverse_difference": Fraction(3, 4),
        "xor": Fraction(3, 2),
    }


def test_hole_and_island() -> None:
    assert oracle.boolean_area("union", common.SQUARE_WITH_HOLE, None) == 12
    assert oracle.boolean_area("union", common.NESTED_ISLAND, None) == 13
    assert oracle.boolean_area("intersection", common.SQUARE_WITH_HOLE, common.NESTED_ISLAND) == 12
    assert oracle.boolean_area("xor", common.SQUARE_WITH_HOLE, common.NESTED_ISLAND) == 1


def test_winding_does_not_matter_under_polygon_structure() -> None:
    reversed_all = common.reverse_rings(common.SQUARE_WITH_HOLE, common.rng_for("x"), p=1.0)
    assert oracle.boolean_area("union", reversed_all, None) == 12


def test_touching_parts_and_shared_edges() -> None:
    assert oracle.boolean_area("union", common.TOUCHING_SQUARES, None) == 2
    assert oracle.boolean_area("intersection", common.TOUCHING_SQUARES, common.UNIT_SQUARE) == 1
    # overlapping parts of one multipolygon count once
    doubled = common.multipolygon(common.UNIT_SQUARE, common.UNIT_SQUARE)
    assert oracle.boolean_area("union", doubled, None) == 1
    assert oracle.boolean_area("union", doubled, None, fill_a="nonzero") == 1
    assert oracle.boolean_area("union", doubled, None, fill_a="evenodd") == 0


def test_bowtie_fill_rules() -> None:
    # lobes: left (0,0)-(1,1)-(0,2) is wound clockwise (-1), right one +1
    assert oracle.boolean_area("union", common.BOWTIE, None) == 2
    assert oracle.boolean_area("union", common.BOWTIE, None, "evenodd") == 2
    assert oracle.boolean_area("union", common.BOWTIE, None, "nonzero") == 2
    assert oracle.boolean_area("union", common.BOWTIE, None, "positive") == 1
    assert oracle.boolean_area("union", common.BOWTIE, None, "negative") == 1


def test_pentagram_fill_rules() -> None:
    # {5/2} star: the centre pentagon has winding 2
    import math

    pts = [
        [math.cos(math.pi / 2 + 4 * math.pi * k / 5), math.sin(math.pi / 2 + 4 * math.pi * k / 5)]
        for k in range(5)
    ]
    star = common.polygon(pts)
    faces = list(shapely.polygonize([shapely.union_all([LineString([*pts, pts[0]])])]).geoms)
    centre = next(f for f in faces if f.contains(shapely.Point(0, 0)))
    total = sum(f.area for f in faces)
    assert float(oracle.boolean_area("union", star, None, "nonzero")) == pytest.approx(
        total, rel=1e-12
    )
    assert float(oracle.boolean_area("union", star, None, "evenodd")) == pytest.approx(
        total - centre.area, rel=1e-12
    )
    assert float(oracle.boolean_area("union", star, None, "positive")) == pytest.approx(
        total, rel=1e-12
    )
    assert oracle.boolean_area("union", star, None, "negative") == 0
    assert len(faces) == 6


def test_empty_operands() -> None:
    assert oracle.boolean_areas(None, common.EMPTY)["union"] == 0
    assert oracle.boolean_area("difference", common.EMPTY, common.UNIT_SQUARE) == 0
    assert oracle.boolean_area("union", common.EMPTY, common.UNIT_SQUARE) == 1


def test_degenerate_rings_contribute_nothing() -> None:
    sliver = common.polygon([(0, 0), (2, 0), (1, 0)])
    assert oracle.boolean_area("union", sliver, common.UNIT_SQUARE) == 1
    assert oracle.boolean_area("union", sliver, None, "nonzero") == 0


def test_output_area_helpers() -> None:
    polygons = [
        [
            [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)],
            [(1.0, 1.0), (1.0, 3.0), (3.0, 3.0), (3.0, 1.0)],
        ]
    ]
    assert oracle.exact_area_of_output(polygons) == 12
    assert oracle.exact_area_of_output(common.SQUARE_WITH_HOLE) == 12
    assert oracle.exact_areas_of_result(polygons) == 12
    assert oracle.exact_xor_with_truth(polygons, "union", common.SQUARE_WITH_HOLE, None) == 0
    assert (
        oracle.exact_xor_with_truth(
            polygons, "intersection", common.SQUARE_WITH_HOLE, common.UNIT_SQUARE
        )
        == 11
    )
    # a float that is not dyadic-short is still read exactly
    tenth = [[[(0.0, 0.0), (0.1, 0.0), (0.1, 0.1), (0.0, 0.1)]]]
    assert oracle.exact_area_of_output(tenth) == Fraction(0.1) ** 2


# ------------------------------------------------------------------ against shapely


@pytest.mark.parametrize("kind", common.EXACT_KINDS)
def test_against_shapely(kind: str) -> None:
    for index in range(25):
        a, b = common.exact_case(kind, index)
        sa, sb = _structured(a), _structured(b)
        areas = oracle.boolean_areas(a, b)
        extent = max(1.0, *(abs(v) for v in shapely.total_bounds([sa, sb])))
        assert float(areas["a"]) == pytest.approx(sa.area, abs=1e-12 * extent**2), (
            kind,
            index,
            "a",
        )
        assert float(areas["b"]) == pytest.approx(sb.area, abs=1e-12 * extent**2), (
            kind,
            index,
            "b",
        )
        for op in OPS:
            expected = SHAPELY_OPS[op](sa, sb).area
            assert float(areas[op]) == pytest.approx(expected, abs=1e-9 * extent**2), (
                kind,
                index,
                op,
            )


def test_float_coordinates_against_shapely() -> None:
    for index in range(15):
        kind = common.PEER_KINDS[index % len(common.PEER_KINDS)]
        a, b = common.peer_case(kind, index)
        if sum(len(r) for p in common.rings_of(a) + common.rings_of(b) for r in p) > 120:
            continue  # keep the rational sweep small
        sa, sb = shape(a), shape(b)
        areas = oracle.boolean_areas(a, b)
        scale = max(sa.area, sb.area)
        for op in OPS:
            assert float(areas[op]) == pytest.approx(
                SHAPELY_OPS[op](sa, sb).area, abs=1e-9 * scale
            ), (kind, index, op)


def test_xor_with_truth_of_shapely_output() -> None:
    # shapely's answer on exact lattice input is exact up to float rounding of crossings
    for index in range(10):
        a, b = common.exact_case("lattice", index)
        for op in OPS:
            result = SHAPELY_OPS[op](_structured(a), _structured(b))
            polygons = [
                [list(g.exterior.coords), *(list(h.coords) for h in g.interiors)]
                for g in getattr(result, "geoms", [result])
                if g.geom_type == "Polygon" and not g.is_empty
            ]
            assert oracle.exact_area_of_output(polygons) == pytest.approx(
                float(oracle.boolean_area(op, a, b)), abs=1e-12
            )
            assert oracle.exact_xor_with_truth(polygons, op, a, b) <= 1e-12


# ------------------------------------------------------------------ fill rules


def _winding(point: tuple[float, float], ring: list[list[float]]) -> int:
    """Winding number of ``point`` about a closed ring (Sunday 2001, crossing rule)."""
    px, py = point
    w = 0
    for (x0, y0), (x1, y1) in itertools.pairwise(ring):
        side = (x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)
        if y0 <= py < y1 and side > 0:
            w += 1
        elif y1 <= py < y0 and side < 0:
            w -= 1
    return w


def _fill_rule_area_by_faces(geometry: dict, rule: str) -> float:
    rings = [ring for poly in common.rings_of(geometry) for ring in poly]
    lines = shapely.union_all([LineString(r) for r in rings])
    total = 0.0
    for face in shapely.polygonize([lines]).geoms:
        point = face.representative_point()
        w = sum(_winding((point.x, point.y), r) for r in rings)
        if oracle.FILL_RULES[rule](w):
            total += face.area
    return total


@pytest.mark.parametrize("rule", common.FILL_RULES)
def test_fill_rules_against_arrangement(rule: str) -> None:
    for index in range(40):
        a, _b = common.fill_rule_case(index)
        expected = _fill_rule_area_by_faces(a, rule)
        got = oracle.boolean_area("union", a, None, rule)
        assert float(got) == pytest.approx(expected, abs=1e-9), (index, rule)


@pytest.mark.parametrize("rule", common.FILL_RULES)
def test_fill_rule_boolean_consistency(rule: str) -> None:
    # |A u B| + |A n B| = |A| + |B| and xor = union - intersection hold exactly
    for index in range(20):
        a, b = common.fill_rule_case(index)
        r = oracle.boolean_areas(a, b, rule, rule)
        assert r["union"] + r["intersection"] == r["a"] + r["b"]
        assert r["xor"] == r["union"] - r["intersection"]
        assert r["difference"] == r["a"] - r["intersection"]
        ua = oracle.boolean_area("union", a, None, rule)
        assert ua == r["a"]
