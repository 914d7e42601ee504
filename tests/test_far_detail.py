"""Small features inside one polygon whose other parts are huge (detail windows).

A unit notch in the edge of a triangle reaching ``L``, a unit hole in the square
``[-L, L]^2``, and a unit island in such a hole are single polygons (or one
multipolygon) whose own parts differ in scale by ``L``. One grid fitted to them has a
unit of ``2^-60 L``, so the feature collapses on it; the kernel computes the answer
inside a box around each cluster of short edges on that box's own grid and splices it
with the answer on the coarse grid outside (``geom_kernel::window::detail``), or, where
the polygon is already valid polygon structure and only needs normalizing, gives its
rings back reoriented.

Every answer is checked valid (geom's exact validator where its predicates reach, and
shapely) and exactly equal to the true point set (the exact rational oracle: area error
and the area of the symmetric difference with the truth are both 0), at
``L = 1e20, 1e100, 1e300``, through ``geom.shape`` (normalizing: a reversed ring, a
repeated vertex, a fill rule), ``union_all``, the four operations with a huge second
operand far from the feature, the CLI and ``/v1/boolean``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from fastapi.testclient import TestClient

import geom
from benchmarks import checks
from geom.cli import cli
from service.main import create_app
from service.settings import Settings
from tests.far_shapes import assert_valid, points, polygon, rings, square

SCALES = (1e20, 1e100, 1e300)


def notched_triangle(big: float) -> dict[str, Any]:
    """The triangle ``(0,0), (big,0), (0,big)`` less the unit square ``[1,2] x [0,1]``
    notched into its bottom edge: one simple ring."""
    return polygon(
        [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.0], [2.0, 0.0], [big, 0.0], [0.0, big]]
    )


def holed_square(big: float) -> dict[str, Any]:
    """The square ``[-big, big]^2`` with the unit hole ``[1, 2]^2``."""
    hole = square(1.0, 1.0, 2.0, 2.0)[::-1]
    return polygon(square(-big, -big, big, big), hole)


def island_in_hole(big: float) -> dict[str, Any]:
    """The square ``[-big, big]^2`` with the hole ``[1, 4]^2`` holding the island
    ``[2, 3]^2``: one multipolygon."""
    shell = polygon(square(-big, -big, big, big), square(1.0, 1.0, 4.0, 4.0)[::-1])
    island = polygon(square(2.0, 2.0, 3.0, 3.0))
    return {"type": "MultiPolygon", "coordinates": [shell["coordinates"], island["coordinates"]]}


SHAPES = {"notch": notched_triangle, "hole": holed_square, "island": island_in_hole}


def far_operand(name: str, big: float) -> dict[str, Any]:
    """A huge square crossing the shape's huge edges far from the feature, at doubles."""
    if name == "notch":
        return polygon(square(big / 2, -big / 2, 2 * big, 2 * big))
    return polygon(square(big / 2, big / 2, 2 * big, 2 * big))


def around_operand(big: float) -> dict[str, Any]:
    """A huge square holding the feature, crossing every shape's huge edges at doubles."""
    return polygon(square(-big / 2, -big / 2, big / 2, big / 2))


def _exact(
    result: geom.Shape,
    op: str,
    a: dict[str, Any],
    b: dict[str, Any] | None,
    fill_a: str | None = None,
) -> geom.Shape:
    """``result`` valid and exactly the true point set of ``op(a, b)``."""
    assert_valid(result)
    error, mismatch, _ = checks.oracle_errors(op, result, a, b, fill_a=fill_a)
    assert error == 0, (op, float(error))
    assert mismatch == 0, (op, float(mismatch))
    return result


def _reversed(g: dict[str, Any]) -> dict[str, Any]:
    """Every ring of ``g`` in the other direction."""
    if g["type"] == "Polygon":
        return {"type": "Polygon", "coordinates": [r[::-1] for r in g["coordinates"]]}
    return {
        "type": "MultiPolygon",
        "coordinates": [[r[::-1] for r in p] for p in g["coordinates"]],
    }


def _geojson(result: geom.Shape) -> dict[str, Any]:
    """The polygons of ``result`` as a GeoJSON MultiPolygon of closed rings."""
    return {
        "type": "MultiPolygon",
        "coordinates": [[[*r.tolist(), r[0].tolist()] for r in p] for p in result.polygons],
    }


def _repeated(g: dict[str, Any]) -> dict[str, Any]:
    """``g`` with the second vertex of its first ring given twice."""
    coords = json.loads(json.dumps(g["coordinates"]))
    first = coords[0] if g["type"] == "Polygon" else coords[0][0]
    first.insert(1, list(first[1]))
    return {"type": g["type"], "coordinates": coords}


@pytest.mark.parametrize("name", SHAPES)
@pytest.mark.parametrize("big", SCALES)
def test_union_all_alone_keeps_the_feature(name: str, big: float) -> None:
    shape = SHAPES[name](big)
    result = _exact(geom.union_all([shape]), "union", shape, None)
    # no vertex is made: the answer's vertices are the input's
    assert points(result) == points(shape)


@pytest.mark.parametrize("name", SHAPES)
@pytest.mark.parametrize("big", SCALES)
@pytest.mark.parametrize("how", ["reversed", "repeated", "evenodd"])
def test_shape_normalizes_without_losing_the_feature(name: str, big: float, how: str) -> None:
    given = SHAPES[name](big)
    if how == "evenodd":
        # as a fill rule reads them: the island and hole rings as given
        normal = geom.shape(_reversed(given), fill_rule="evenodd")
    else:
        normal = geom.shape(_reversed(given) if how == "reversed" else _repeated(given))
    # the normalized rings, judged as given (a Shape made by geom.shape validates as
    # the rings it was given)
    result = geom.shape(_geojson(normal), on_degenerate="ignore")
    _exact(result, "union", given, None)
    assert points(result) == points(given)


def test_the_notch_comes_back_as_its_ring() -> None:
    big = 1e300
    want = [[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (2.0, 1.0), (2.0, 0.0), (big, 0.0), (0.0, big)]]
    assert rings(geom.shape(_reversed(notched_triangle(big)))) == [want]
    assert rings(geom.union_all([notched_triangle(big)])) == [want]


@pytest.mark.parametrize("name", SHAPES)
@pytest.mark.parametrize("big", SCALES)
@pytest.mark.parametrize("op", ["union", "difference", "xor"])
def test_a_huge_operand_far_from_the_feature(name: str, big: float, op: str) -> None:
    a, b = SHAPES[name](big), far_operand(name, big)
    _exact(getattr(geom, op)(a, b), op, a, b)
    _exact(getattr(geom, op)(b, a), op, b, a)


@pytest.mark.parametrize("name", SHAPES)
@pytest.mark.parametrize("big", SCALES)
@pytest.mark.parametrize("op", ["intersection", "difference", "xor"])
def test_a_huge_operand_around_the_feature(name: str, big: float, op: str) -> None:
    a, b = SHAPES[name](big), around_operand(big)
    _exact(getattr(geom, op)(a, b), op, a, b)
    _exact(getattr(geom, op)(b, a), op, b, a)


def test_scales_alike_keep_the_one_grid() -> None:
    # a unit notch in a triangle reaching 1e3: the grid leaves it 2^50 steps across
    result = geom.union_all([notched_triangle(1e3)])
    assert result.grid_unit == 2.0**-50  # the grid fitted to 1e3 < 2^10
    _exact(result, "union", notched_triangle(1e3), None)


def test_the_cli_keeps_the_feature(tmp_path: Path) -> None:
    big = 1e300
    a, b = notched_triangle(big), far_operand("notch", big)
    (tmp_path / "a.geojson").write_text(json.dumps(a))
    (tmp_path / "b.geojson").write_text(json.dumps(b))
    result = CliRunner().invoke(
        cli, ["union", str(tmp_path / "a.geojson"), str(tmp_path / "b.geojson")]
    )
    assert result.exit_code == 0, result.output
    geometry = json.loads(result.stdout)["geometry"]
    assert rings(geometry) == rings(geom.union(a, b))
    assert {(1.0, 1.0), (2.0, 1.0)} <= points(geometry)


def test_the_service_keeps_the_feature() -> None:
    big = 1e300
    a, b = holed_square(big), far_operand("hole", big)
    with TestClient(create_app(Settings(kernel_processes=0))) as client:
        response = client.post("/v1/boolean", json={"op": "difference", "a": a, "b": b})
    assert response.status_code == 200, response.text
    geometry = response.json()["geometry"]
    assert rings(geometry) == rings(geom.difference(a, b))
    assert {(1.0, 1.0), (2.0, 2.0)} <= points(geometry)
