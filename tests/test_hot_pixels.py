"""Snap rounding with every vertex a hot pixel: an answer that does not change when an
operand is added again comes back bit for bit, also where its crossings were rounded.

``R = A u B`` has a vertex ``x'`` where an edge ``e`` of A crossed an edge ``f`` of B at a
point that is not a float64 (rounded to the grid). ``e`` passes through the cell of
``x'``, so overlaying ``R`` with A again cuts ``e`` at ``x'`` and its pieces coincide with
R's edges: ``union(R, A)`` is R, coordinate for coordinate. Operands are triangles and
star-shaped rings of arbitrary floats in ``[-1, 1]^2`` (nearly every crossing of two of
their edges rounds); every answer is judged by geom's validator and shapely.
"""

from __future__ import annotations

import json
import random

import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import geom
from benchmarks import checks
from tests.test_invariants import SETTINGS
from tests.test_originals import FAR, fine_rings


@st.composite
def triangles(draw: st.DrawFn) -> list[list[float]]:
    """A counter-clockwise triangle of arbitrary floats in ``[-1, 1]^2``, not a sliver."""
    coordinate = st.floats(-1, 1, allow_subnormal=False)
    ring = [[draw(coordinate), draw(coordinate)] for _ in range(3)]
    polygon = shapely.Polygon(ring)
    assume(polygon.area > 1e-3 and shapely.minimum_clearance(polygon) > 1e-6)
    return ring if polygon.exterior.is_ccw else ring[::-1]


def _polygon(ring: list[list[float]]) -> dict:
    return {"type": "Polygon", "coordinates": [ring + [ring[0]]]}


def _geojson(shape: geom.Shape) -> dict:
    return {"type": "MultiPolygon", "coordinates": shape.__geo_interface__["coordinates"]}


def _vertices(shape: geom.Shape) -> set[tuple[float, float]]:
    return {(float(x), float(y)) for poly in shape.polygons for ring in poly for x, y in ring}


def _case(a: dict, b: dict) -> str:
    return f"a = {json.dumps(a)}\nb = {json.dumps(b)}"


def _rounded_crossings(r: geom.Shape, a: dict, b: dict) -> int:
    """How many of R's vertices are no input vertex: crossings, nearly all rounded."""
    inputs = {tuple(p) for g in (a, b) for poly in _geojson_rings(g) for ring in poly for p in ring}
    return len(_vertices(r) - inputs)


def _geojson_rings(g: dict) -> list:
    return [g["coordinates"]] if g["type"] == "Polygon" else g["coordinates"]


def _check_parts_give_r_back(a: dict, b: dict) -> geom.Shape:
    """R = A u B is valid, and union(R, A), union(R, B) and intersection(R, R) are R."""
    r = geom.union(a, b)
    assert checks.problems(r) == [], _case(a, b)
    whole = _geojson(r)
    for name, again in (
        ("union(R, A)", geom.union(whole, a)),
        ("union(R, B)", geom.union(whole, b)),
        ("intersection(R, R)", geom.intersection(whole, whole)),
    ):
        assert checks.problems(again) == [], (name, _case(a, b))
        assert _geojson(again) == whole, (name, _case(a, b))
    return r


@SETTINGS
@given(triangles(), triangles())
def test_union_with_an_operand_is_the_union(ring_a: list, ring_b: list) -> None:
    _check_parts_give_r_back(_polygon(ring_a), _polygon(ring_b))


@settings(SETTINGS, max_examples=40)
@given(fine_rings(), fine_rings())
def test_union_with_an_operand_is_the_union_beside_a_far_part(ring_a: list, ring_b: list) -> None:
    # star-shaped rings of 3-8 vertices beside a triangle reaching (180, 89): most
    # coordinates are finer than the grid and come back as given; the crossings are
    # grid points
    a = {"type": "MultiPolygon", "coordinates": [[ring_a], [FAR]]}
    _check_parts_give_r_back(a, _polygon(ring_b))


def test_seeded_unions_with_rounded_crossings_give_r_back() -> None:
    # a deterministic sample that certainly has rounded crossings: 150 pairs of random
    # triangles, most of which cross (before vertices were hot pixels, about a third of
    # such unions came back changed)
    rng = random.Random(15)
    crossings = 0
    for _ in range(150):
        rings = []
        while len(rings) < 2:
            ring = [[rng.uniform(-1, 1), rng.uniform(-1, 1)] for _ in range(3)]
            if shapely.Polygon(ring).area > 1e-3:
                rings.append(ring if shapely.Polygon(ring).exterior.is_ccw else ring[::-1])
        a, b = _polygon(rings[0]), _polygon(rings[1])
        r = _check_parts_give_r_back(a, b)
        crossings += _rounded_crossings(r, a, b)
    assert crossings > 100, crossings
