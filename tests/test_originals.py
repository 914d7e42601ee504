"""Input vertices that no crossing touches come back bit for bit, also where the grid
rounded them (coordinates finer than the grid unit: values near 0 beside 180).

Operands are star-shaped rings of arbitrary floats in ``[-1, 1]^2`` beside a triangle
reaching ``(180, 89)``, so the fitted grid unit is ``2^-52`` on x and ``2^-53`` on y
and most coordinates are not on it. Which input vertices must survive is decided by
shapely (inside or outside the other operand, away from its boundary), and every
output is checked by geom's validator and shapely's ``is_valid``.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction

import shapely
from hypothesis import assume, given
from hypothesis import strategies as st

import geom
from benchmarks import checks
from tests import common
from tests.test_invariants import SETTINGS

OPS = ("union", "intersection", "difference", "xor")
EMPTY = common.EMPTY
FAR = [[170.0, 80.0], [180.0, 80.0], [179.0, 89.0]]


def _cross(o: list[float], p: list[float], q: list[float]) -> Fraction:
    o_, p_, q_ = ([Fraction(v) for v in r] for r in (o, p, q))
    return (p_[0] - o_[0]) * (q_[1] - o_[1]) - (p_[1] - o_[1]) * (q_[0] - o_[0])


def _clearly_turning(ring: list[list[float]]) -> bool:
    # a vertex that is (nearly) on its neighbours' line may be dropped as collinear
    n = len(ring)
    for i in range(n):
        o, p, q = ring[i - 1], ring[i], ring[(i + 1) % n]
        if abs(_cross(o, p, q)) <= Fraction(1, 10**9) * Fraction(math.dist(o, p) * math.dist(p, q)):
            return False
    return True


@st.composite
def fine_rings(draw: st.DrawFn) -> list[list[float]]:
    """A counter-clockwise star-shaped ring of 3-8 vertices, any float coordinates."""
    cx = draw(st.floats(-0.5, 0.5, allow_subnormal=False))
    cy = draw(st.floats(-0.5, 0.5, allow_subnormal=False))
    n = draw(st.integers(3, 8))
    angles = sorted(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n, unique=True)))
    radii = draw(st.lists(st.floats(0.05, 0.5), min_size=n, max_size=n))
    ring = [
        [cx + r * math.cos(t), cy + r * math.sin(t)] for t, r in zip(angles, radii, strict=True)
    ]
    polygon = shapely.Polygon(ring)
    assume(polygon.is_valid and polygon.area > 1e-3)
    # vertices and edges apart by far more than a grid unit (2^-52): points closer than
    # that share a grid point or touch on the grid, and the grid answer merges them
    assume(shapely.minimum_clearance(polygon) > 1e-9)
    assume(_clearly_turning(ring))
    # the exact validator covers magnitudes within 2^930 of each other; beyond, the
    # answer keeps its grid values (a coordinate that small beside 180 rounds to 0)
    assume(all(v == 0 or abs(v) > 1e-200 for p in ring for v in p))
    # counter-clockwise, as answers are (angular order is clockwise when the ring
    # does not wind around the centre)
    return ring if polygon.exterior.is_ccw else ring[::-1]


def _operand(ring: list[list[float]], far: bool) -> dict:
    parts = [[ring]] + ([[FAR]] if far else [])
    return {"type": "MultiPolygon", "coordinates": parts}


def _vertices(shape: geom.Shape) -> set[tuple[float, float]]:
    return {(float(x), float(y)) for poly in shape.polygons for ring in poly for x, y in ring}


def _normal(polygons: list[list[list[list[float]]]]) -> list:
    """Rings as tuples starting at their least vertex, polygons sorted."""

    def ring_form(ring: list[list[float]]) -> tuple:
        points = [(float(x), float(y)) for x, y in ring]
        if points[0] == points[-1]:
            points.pop()
        k = points.index(min(points))
        return tuple(points[k:] + points[:k])

    return sorted((ring_form(poly[0]), sorted(ring_form(h) for h in poly[1:])) for poly in polygons)


def _valid(shape: geom.Shape) -> None:
    assert checks.problems(shape) == []


def _case(a: dict, b: dict) -> str:
    return f"a = {json.dumps(a)}\nb = {json.dumps(b)}"


@SETTINGS
@given(fine_rings())
def test_union_with_itself_returns_the_fine_coordinates(ring: list[list[float]]) -> None:
    a = _operand(ring, far=True)
    twice = geom.union(a, a)
    _valid(twice)
    assert _normal(twice.polygons) == _normal(a["coordinates"]), _case(a, a)
    # the ring's coordinates are finer than the grid: the grid alone would move them
    assert twice.grid_unit == 2.0**-52


# which operand's region keeps a vertex of A outside B (True) or inside B (False)
KEEPS_A = {"union": {True}, "intersection": {False}, "difference": {True}, "xor": {True, False}}
KEEPS_B = {"union": {True}, "intersection": {False}, "difference": {False}, "xor": {True, False}}


@SETTINGS
@given(fine_rings(), fine_rings(), st.sampled_from(OPS))
def test_untouched_fine_vertices_come_back_bit_for_bit(
    ring_a: list[list[float]], ring_b: list[list[float]], op: str
) -> None:
    a, b = _operand(ring_a, far=True), _operand(ring_b, far=False)
    result = getattr(geom, op)(a, b)
    _valid(result)
    got = _vertices(result)
    for ring, other, keeps in ((ring_a, ring_b, KEEPS_A), (ring_b, ring_a, KEEPS_B)):
        region = shapely.Polygon(other)
        for x, y in ring:
            point = shapely.Point(x, y)
            if region.exterior.distance(point) < 1e-9:
                continue
            if (not region.contains(point)) in keeps[op]:
                assert (x, y) in got, (x, y, _case(a, b), op)


# A shell corner p and a hole vertex c a few grid units from it (units 2^-52 on x, 2^-53
# on y), found by a search over ulps as the kernel's own test does
# (`overlay/originals.rs`, `across_the_line`): c is left of the line from p to (179, 89)
# exactly in f64, and its grid point is right of the line between the grid points by more
# than a cell, so the line is not cut at c (vertices are hot pixels)
CORNER = [0.10000000000000017, 0.0500000000000001]
ACROSS = [0.10000000000000775, 0.05000000000000387]


def _grid_point(p: list[float]) -> tuple[int, int]:
    # the grid rounds halves away from zero (these coordinates are positive)
    return math.floor(p[0] * 2.0**52 + 0.5), math.floor(p[1] * 2.0**53 + 0.5)


def test_the_hole_vertex_rounds_across_the_shell_edge_clear_of_its_cell() -> None:
    far = [179.0, 89.0]
    (px, py), (bx, by), (cx, cy) = ([Fraction(v) for v in q] for q in (CORNER, far, ACROSS))
    assert (bx - px) * (cy - py) - (by - py) * (cx - px) > 0
    (gx, gy), (hx, hy), (kx, ky) = (_grid_point(q) for q in (CORNER, far, ACROSS))
    # every corner of the cell of c's grid point (doubled coordinates) strictly right
    for dx, dy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        assert 2 * (hx - gx) * (2 * ky + dy - 2 * gy) - 2 * (hy - gy) * (2 * kx + dx - 2 * gx) < 0


def test_originals_that_would_be_invalid_fall_back_to_grid_values() -> None:
    # A hole vertex c pokes out of its shell by less than a grid unit in f64 and lies
    # inside on the grid: c given back would make the hole cross the shell, so that
    # ring keeps its grid values; the polygon beside it keeps its originals
    c = ACROSS
    shell = [CORNER, [180.0, 0.0], [179.0, 89.0]]
    hole = [c, [1.0, 0.4], [1.0, 0.1]]
    beside = [[-10.1, 0.123456789], [-5.3, 0.2], [-7.7, 1.1]]
    a = {"type": "MultiPolygon", "coordinates": [[shell, hole], [beside]]}
    assert not shapely.is_valid(shapely.Polygon(shell, [hole]))
    result = geom.union(a, EMPTY)
    _valid(result)
    got = _vertices(result)
    assert tuple(c) not in got
    assert {tuple(p) for p in beside + shell[1:] + hole[1:]} <= got


def _geojson(shape: geom.Shape) -> dict:
    return {"type": "MultiPolygon", "coordinates": shape.__geo_interface__["coordinates"]}


@SETTINGS
@given(fine_rings(), fine_rings(), st.sampled_from(OPS))
def test_an_operand_that_changes_nothing_gives_fine_coordinates_back(
    ring_a: list[list[float]], ring_b: list[list[float]], op: str
) -> None:
    # union(result, part) for a part of result is result, coordinate for coordinate, with
    # the fine coordinates it gave back: result itself and, for a union whose every
    # vertex is an input vertex (no crossing rounded), its operands. Polygons are
    # compared in any order: result's parts may be box-apart groups computed apart
    a, b = _operand(ring_a, far=True), _operand(ring_b, far=False)
    result = getattr(geom, op)(a, b)
    parts = [_geojson(result), EMPTY]
    inputs = {(x, y) for x, y in ring_a + ring_b + FAR}
    if op == "union" and _vertices(result) <= inputs:
        parts += [a, b]
    for part in parts:
        again = geom.union(_geojson(result), part)
        _valid(again)
        assert _normal(again.polygons) == _normal(result.polygons), (_case(a, b), op)


def _crowded_star(spikes: int) -> list[list[float]]:
    """A counter-clockwise star of long spikes about the origin, tips at radius 0.45
    (its grid unit is 2^-61). Its coordinates are multiples of 2^-30 (on the grid),
    but one inner vertex in three lies at radius 0.001, where coordinates have bits
    below the unit: about a sixth of the answer's vertices are restored (fewer than
    the quarter the clearance proof needs), and their spikes' boxes meet most others,
    past the local check's search budget, so the whole-answer validator judges them."""
    ring = []
    for k in range(2 * spikes):
        t = 2 * math.pi * k / (2 * spikes)
        if k % 6 == 1:
            ring.append([0.001 * math.cos(t), 0.001 * math.sin(t)])
            continue
        r = 0.45 if k % 2 == 0 else 0.05
        ring.append(
            [round(r * math.cos(t) * 2**30) / 2**30, round(r * math.sin(t) * 2**30) / 2**30]
        )
    return ring


def test_a_crowded_answer_gives_its_fine_vertices_back() -> None:
    star = _crowded_star(150)
    a = {"type": "MultiPolygon", "coordinates": [[star]]}
    assert shapely.is_valid(shapely.Polygon(star))
    twice = geom.union(a, a)
    _valid(twice)
    assert twice.grid_unit == 2.0**-61
    assert _normal(twice.polygons) == _normal(a["coordinates"]), "every vertex given back"
    fine = [(x, y) for x, y in star if x * 2**61 % 1 != 0 or y * 2**61 % 1 != 0]
    assert len(fine) > len(star) / 10, "many vertices are off the grid"
    assert len(fine) < len(star) / 4
