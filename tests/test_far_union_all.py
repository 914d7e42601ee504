"""``union_all`` of small parts inside a huge part's box (the window, many operands).

One grid fitted to a triangle reaching ``L = 1e300`` has a unit of ``2^-60 L``: unit
squares inside its box collapse, and the box-apart groups do not help (the squares'
boxes are inside the triangle's). The kernel unions the huge parts and the small ones
apart, each on its own grid, and adds each cluster of small parts to the huge union
through the window around it (``geom_kernel::window::union_all``).

The cases: a huge triangle ``(0,0), (L,0), (0,L)`` or square ``[-L, L]^2`` (one with a
hole around the small parts) with several small squares inside, across the triangle's
edge, touching and overlapping one another, in one operand or many, at ``L = 1e20, 1e100,
1e300``; stars; random dyadic squares at random scales (hypothesis). Checked on each:

- against the exact rational oracle: the area and the point set of the union of every
  operand's polygons (for squares whose corners and crossings are doubles the answer is
  exact, its symmetric difference with the truth 0; for stars within their own ulps);
- validity by shapely and geom's exact validator (see ``tests/far_shapes.py``);
- the huge parts' vertices come back bit for bit; and ``geom.union_all``, the CLI's
  ``union_all`` and ``dissolve`` and the service's ``/v1/union_all`` give one answer.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from fastapi.testclient import TestClient
from hypothesis import given, settings
from hypothesis import strategies as st

import geom
from benchmarks import checks
from geom.cli import cli
from service.main import create_app
from service.settings import Settings
from tests import common
from tests.far_shapes import assert_valid, huge_square, points, polygon, rings, square, triangle

SCALES = (1e20, 1e100, 1e300)


def _multi(*shapes: dict[str, Any]) -> dict[str, Any]:
    """Every polygon of ``shapes`` as the parts of one MultiPolygon (their union)."""
    parts: list[Any] = []
    for s in shapes:
        parts.extend([s["coordinates"]] if s["type"] == "Polygon" else s["coordinates"])
    return {"type": "MultiPolygon", "coordinates": parts}


def _exact(shapes: list[dict[str, Any]]) -> geom.Shape:
    """``union_all(shapes)``, valid and exactly the true point set."""
    result = geom.union_all(shapes)
    assert_valid(result)
    error, mismatch, _ = checks.oracle_errors("union", result, _multi(*shapes), None)
    assert error == 0, float(error)
    assert mismatch == 0, float(mismatch)
    return result


@pytest.mark.parametrize("big", SCALES)
def test_small_squares_inside_a_huge_triangle_leave_the_triangle(big: float) -> None:
    shapes = [
        triangle(big),
        polygon(square(1.0, 1.0, 2.0, 2.0)),
        polygon(square(3.0, 1.0, 4.0, 2.0)),
        polygon(square(0.5, 0.5, 1.5, 1.5)),
    ]
    assert rings(_exact(shapes)) == [[[(0.0, 0.0), (big, 0.0), (0.0, big)]]]


@pytest.mark.parametrize("big", SCALES)
def test_squares_across_the_huge_edge_are_spliced_into_it(big: float) -> None:
    # two clusters below the x axis, one of two squares touching along x = 2
    shapes = [
        polygon(square(5.0, -1.0, 6.0, 1.0)),
        triangle(big),
        polygon(square(1.0, -1.0, 2.0, 1.0)),
        polygon(square(2.0, -1.0, 3.0, 0.5)),
    ]
    notched = [
        (0.0, 0.0),
        (1.0, 0.0),
        (1.0, -1.0),
        (3.0, -1.0),
        (3.0, 0.0),
        (5.0, 0.0),
        (5.0, -1.0),
        (6.0, -1.0),
        (6.0, 0.0),
        (big, 0.0),
        (0.0, big),
    ]
    assert rings(_exact(shapes)) == [[notched]]


@pytest.mark.parametrize("big", SCALES)
def test_squares_touching_the_huge_corner_and_edge_from_outside(big: float) -> None:
    # one meets the triangle at its corner only, one shares a piece of its edge
    shapes = [
        triangle(big),
        polygon(square(-1.0, -1.0, 0.0, 0.0)),
        polygon(square(3.0, -2.0, 4.0, 0.0)),
    ]
    result = _exact(shapes)
    assert sorted(rings(result)) == [
        [[(-1.0, -1.0), (0.0, -1.0), (0.0, 0.0), (-1.0, 0.0)]],
        [[(0.0, 0.0), (3.0, 0.0), (3.0, -2.0), (4.0, -2.0), (4.0, 0.0), (big, 0.0), (0.0, big)]],
    ]


@pytest.mark.parametrize("big", SCALES)
def test_small_squares_in_a_huge_shells_hole_are_islands(big: float) -> None:
    hole = square(-big / 2, -big / 2, big / 2, big / 2)[::-1]
    shapes = [
        huge_square(big, hole),
        polygon(square(1.0, 1.0, 2.0, 2.0)),
        polygon(square(2.0, 2.0, 3.0, 3.0)),  # touches the first at (2, 2)
        polygon(square(-8.0, 1.0, -7.0, 2.0)),
    ]
    result = _exact(shapes)
    corners = [(-big, -big), (big, -big), (big, big), (-big, big)]
    half = big / 2
    inner = [(-half, -half), (-half, half), (half, half), (half, -half)]
    islands = [
        [[(-8.0, 1.0), (-7.0, 1.0), (-7.0, 2.0), (-8.0, 2.0)]],
        [[(1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0)]],
        [[(2.0, 2.0), (3.0, 2.0), (3.0, 3.0), (2.0, 3.0)]],
    ]
    got = rings(result)
    assert [corners, inner] in got
    assert sorted(r for r in got if r != [corners, inner]) == islands


@pytest.mark.parametrize("big", SCALES)
def test_small_parts_in_many_operands_and_in_the_huge_ones(big: float) -> None:
    # the triangle shares its operand with a small square; others overlap, touch at a
    # vertex, repeat, and cross the edge
    a = square(1.0, 1.0, 3.0, 3.0)
    shapes = [
        _multi(triangle(big), polygon(a)),
        polygon(square(2.0, 2.0, 4.0, 4.0)),
        polygon(square(4.0, 4.0, 5.0, 5.0)),
        polygon(a),
        polygon(square(6.0, -2.0, 8.0, 2.0)),
    ]
    result = _exact(shapes)
    assert rings(result) == [
        [[(0.0, 0.0), (6.0, 0.0), (6.0, -2.0), (8.0, -2.0), (8.0, 0.0), (big, 0.0), (0.0, big)]]
    ]


@pytest.mark.parametrize("big", SCALES)
def test_repeated_operands_change_nothing(big: float) -> None:
    z, a = triangle(big), polygon(square(1.0, -1.0, 2.0, 1.0))
    once = geom.union_all([z, a])
    assert rings(geom.union_all([z, a, z, a, z])) == rings(once)
    assert rings(geom.union_all([a, z])) == rings(once)


@pytest.mark.parametrize("big", SCALES)
def test_stars_keep_their_own_precision(big: float) -> None:
    rng = common.rng_for("far union_all", "stars", big)
    stars = [
        common.star_ring(rng, 9, (1.5, -0.25), 0.4, 1.0),
        common.star_ring(rng, 11, (40.0, 0.3), 0.4, 1.0),
        common.star_ring(rng, 7, (0.3, 20.0), 0.2, 0.5),
    ]
    shapes = [triangle(big), *(polygon(s) for s in stars)]
    result = geom.union_all(shapes)
    assert_valid(result)
    error, mismatch, truth = checks.oracle_errors("union", result, _multi(*shapes), None)
    # each star's crossings with the huge edges are computed on its own window's grid:
    # the error is a few ulps of the star's own coordinates (2^-52 of the power of two
    # above its largest), whatever big is
    bound = 0.0
    for star in stars:
        perimeter = sum(math.dist(p, q) for p, q in zip(star, star[1:] + star[:1], strict=True))
        largest = max(abs(c) for p in star for c in p)
        bound += 16 * perimeter * math.ldexp(1.0, math.frexp(largest)[1] - 52)
    assert error <= bound, (float(error), bound)
    assert mismatch <= bound, (float(mismatch), bound)
    assert truth > 0
    assert {(0.0, 0.0), (big, 0.0), (0.0, big)} <= points(result)
    # nothing but input vertices and crossings with the axes
    inputs = set().union(*(points(s) for s in shapes))
    assert all(p in inputs or 0.0 in p for p in points(result))


@pytest.mark.parametrize("big", SCALES)
@pytest.mark.parametrize("fill_rule", ["nonzero", "evenodd", "positive"])
def test_operands_under_a_fill_rule(big: float, fill_rule: str) -> None:
    # each operand's region first (one ring each: the ring's own region), then the same
    # windows as under polygon structure
    shapes = [
        triangle(big),
        polygon(square(1.0, -1.0, 2.0, 1.0)),
        polygon(square(5.0, -1.0, 6.0, 1.0)),
    ]
    result = geom.union_all(shapes, fill_rule=fill_rule)
    assert_valid(result)
    assert rings(result) == rings(_exact(shapes))
    assert len(rings(result)[0][0]) == 11


def test_a_dropped_small_ring_is_reported_where_it_was() -> None:
    needle = [[0.5, 0.5], [1.0, 1.0], [1.5, 1.5]]
    shapes = [
        triangle(1e300),
        {
            "type": "MultiPolygon",
            "coordinates": [[[*square(1, -1, 2, 1), [1, -1]]], [[*needle, needle[0]]]],
        },
    ]
    outcome = geom.union_all_outcome(shapes)
    assert [(r.operand, r.polygon, r.ring) for r in outcome.degenerate_rings()] == [(1, 1, 0)]
    assert rings(outcome.result()) == [
        [[(0.0, 0.0), (1.0, 0.0), (1.0, -1.0), (2.0, -1.0), (2.0, 0.0), (1e300, 0.0), (0.0, 1e300)]]
    ]


@settings(max_examples=40, deadline=None)
@given(
    exponent=st.integers(20, 270),
    squares=st.lists(
        st.tuples(
            st.integers(-40, 40),
            st.integers(-40, 40),
            st.integers(1, 24),
            st.integers(1, 24),
        ),
        min_size=1,
        max_size=5,
    ),
    shift=st.integers(-30, 0),
    huge=st.sampled_from(("triangle", "square")),
    order=st.randoms(use_true_random=False),
)
def test_random_scales_give_the_exact_answer(
    exponent: int,
    squares: list[tuple[int, int, int, int]],
    shift: int,
    huge: str,
    order: Any,
) -> None:
    # small squares on a dyadic lattice around the triangle's corner or the square's
    # centre (overlapping, touching, apart): every corner and crossing is a double
    unit = math.ldexp(1.0, shift)
    small = [
        polygon(square(x * unit, y * unit, (x + w) * unit, (y + h) * unit))
        for x, y, w, h in squares
    ]
    big = float(10**exponent)
    large = triangle(big) if huge == "triangle" else huge_square(big)
    shapes = [large, *small]
    order.shuffle(shapes)
    result = _exact(shapes)
    far = {p for p in points(large) if max(abs(p[0]), abs(p[1])) >= big}
    assert far <= points(result)


def test_scales_alike_keep_the_one_grid() -> None:
    # a square of side 2e3 around unit squares: the one grid of all (its unit 2^-60 of
    # 1024) leaves them 2^50 steps, over the window's 2^20: nothing changes
    result = geom.union_all([huge_square(1e3), polygon(square(1.0, 1.0, 2.0, 2.0))])
    assert result.grid_unit == math.ldexp(1.0, 10 - 60)


# ------------------------------------------------------------ the CLI and the service

CASE = [
    triangle(1e300),
    polygon(square(1.0, -1.0, 2.0, 1.0)),
    polygon(square(5.0, -1.0, 6.0, 1.0)),
    polygon(square(2.0, 2.0, 3.0, 3.0)),
]


def _want() -> list[list[list[tuple[float, float]]]]:
    return rings(geom.union_all(CASE))


def test_the_cli_gives_the_same_answer(tmp_path: Path) -> None:
    paths = []
    for k, shape in enumerate(CASE):
        paths.append(tmp_path / f"part{k}.geojson")
        paths[-1].write_text(json.dumps(shape))
    runner = CliRunner()
    result = runner.invoke(cli, ["union_all", *map(str, paths)])
    assert result.exit_code == 0, result.output
    assert rings(json.loads(result.stdout)["geometry"]) == _want()
    layer = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "geometry": s, "properties": {}} for s in CASE],
    }
    source = tmp_path / "layer.geojson"
    source.write_text(json.dumps(layer))
    result = runner.invoke(cli, ["dissolve", str(source)])
    assert result.exit_code == 0, result.output
    features = json.loads(result.stdout)["features"]
    assert len(features) == 1
    assert rings(features[0]["geometry"]) == _want()
    assert len(_want()[0][0]) == 11, "both squares spliced into the triangle's edge"


def test_the_service_gives_the_same_answer() -> None:
    with TestClient(create_app(Settings(kernel_processes=0))) as client:
        response = client.post("/v1/union_all", json={"shapes": CASE})
    assert response.status_code == 200, response.text
    assert rings(response.json()["geometry"]) == _want()
