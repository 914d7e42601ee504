"""The public API in geom/__init__.py: operations, arguments, errors, warnings, 3D, interop."""

from __future__ import annotations

import ast
import doctest
import importlib
import inspect
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import pytest
import shapely

import geom
from benchmarks import checks
from geom import DegenerateGeometryWarning, GeoJSONError, InvalidGeometryError, Shape
from geom.plane import Frame

UNIT: list[list[float]] = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
SHIFTED: list[list[float]] = [[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]]


def polygon(*rings: Any) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [list(r) for r in rings]}


def moved(ring: list[list[float]], dx: float = 0.0, dy: float = 0.0) -> list[list[float]]:
    return [[x + dx, y + dy] for x, y in ring]


def lifted(ring: list[list[float]], frame: Frame) -> list[list[float]]:
    points: list[list[float]] = frame.lift(np.array(ring, dtype=float)).tolist()
    return points


A = polygon(UNIT)
B = polygon(SHIFTED)


# ----------------------------------------------------------------------------- operations


@pytest.mark.parametrize(
    ("function", "area", "bounds", "parts"),
    [
        (geom.union, 1.5, (0.0, 0.0, 1.5, 1.0), 1),
        (geom.intersection, 0.5, (0.5, 0.0, 1.0, 1.0), 1),
        (geom.difference, 0.5, (0.0, 0.0, 0.5, 1.0), 1),
        (geom.xor, 1.0, (0.0, 0.0, 1.5, 1.0), 2),
        (geom.symmetric_difference, 1.0, (0.0, 0.0, 1.5, 1.0), 2),
    ],
)
def test_operations_on_unit_squares(
    function: Any, area: float, bounds: tuple[float, ...], parts: int
) -> None:
    result = function(A, B)
    assert isinstance(result, Shape)
    assert checks.problems(result) == []
    assert result.area == area
    assert result.bounds == bounds
    assert len(result) == parts
    for polygon_rings in result.polygons:
        assert len(polygon_rings) == 1
        assert len(polygon_rings[0]) == 4  # rectangles: no collinear-redundant vertices


@pytest.mark.parametrize(
    "op", ["union", "intersection", "difference", "xor", "symmetric_difference"]
)
def test_boolean_matches_the_named_functions(op: str) -> None:
    named = getattr(geom, op)
    assert geom.boolean(op, A, B).to_geojson() == named(A, B).to_geojson()


def test_operand_with_itself() -> None:
    assert geom.union(A, A).area == 1.0
    assert geom.intersection(A, A).area == 1.0
    assert geom.difference(A, A).is_empty
    assert geom.xor(A, A).is_empty


def test_touching_squares_merge_into_one_rectangle() -> None:
    result = geom.union(A, polygon(moved(UNIT, 1)))
    assert len(result) == 1
    assert result.vertex_count == 4
    assert result.area == 2.0
    assert geom.intersection(A, polygon(moved(UNIT, 1))).is_empty


def test_difference_makes_a_hole() -> None:
    big = polygon([[0, 0], [4, 0], [4, 4], [0, 4]])
    small = polygon([[1, 1], [3, 1], [3, 3], [1, 3]])
    result = geom.difference(big, small)
    assert result.area == 12.0
    assert checks.problems(result) == []
    # shell counter-clockwise, hole clockwise, each from its smallest vertex
    assert [[ring.tolist() for ring in poly] for poly in result.polygons] == [
        [[[0, 0], [4, 0], [4, 4], [0, 4]], [[1, 1], [1, 3], [3, 3], [3, 1]]]
    ]


@pytest.mark.parametrize("op", ["difference", "xor"])
def test_holes_around_an_island_stay_with_the_outer_shell(op: str) -> None:
    """Issue 15: A's three holes and B touch at the diamond's corners. The answer is the
    square with the hole (1,1)-(3,3), and the diamond as a polygon of its own touching
    that hole at four points (not the diamond holding the hole)."""
    a = polygon(
        [[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]],
        [[1, 1], [1, 2], [2, 1], [1, 1]],
        [[1, 2], [1, 3], [2, 3], [1, 2]],
        [[2, 3], [3, 3], [3, 2], [2, 3]],
    )
    b = polygon([[2, 1], [3, 1], [3, 2], [2, 1]])
    result = getattr(geom, op)(a, b)
    assert checks.problems(result) == []
    assert [[ring.tolist() for ring in poly] for poly in result.polygons] == [
        [[[0, 0], [4, 0], [4, 4], [0, 4]], [[1, 1], [1, 3], [3, 3], [3, 1]]],
        [[[1, 2], [2, 1], [3, 2], [2, 3]]],
    ]


def test_union_all() -> None:
    squares = [polygon(moved(UNIT, x)) for x in range(4)]
    merged = geom.union_all(squares)
    assert merged.area == 4.0
    assert checks.problems(merged) == []
    assert len(merged) == 1
    assert merged.vertex_count == 4
    assert geom.union_all(iter(squares)).area == 4.0  # any iterable
    assert geom.union_all([A]).area == 1.0
    empty = geom.union_all([])
    assert empty.is_empty
    assert isinstance(empty, Shape)


def test_union_all_rejects_a_single_shape() -> None:
    with pytest.raises(TypeError, match="iterable of shapes"):
        geom.union_all(A)


# ----------------------------------------------------------------------------- operand kinds


def test_operands_of_every_kind() -> None:
    as_shapely = shapely.Polygon(SHIFTED)
    as_feature = {"type": "Feature", "geometry": B, "properties": {"name": "b"}}
    as_collection = {"type": "FeatureCollection", "features": [as_feature]}
    as_text = orjson.dumps(B).decode()

    class Interface:
        __geo_interface__ = B

    as_shape = geom.shape(B)
    for operand in (as_shapely, as_feature, as_collection, as_text, Interface(), as_shape):
        assert geom.intersection(A, operand).area == 0.5


def test_shape_returns_shapes_unchanged() -> None:
    square = geom.shape(A)
    assert geom.shape(square) is square


def test_fill_rule_applies_to_operands_that_are_not_shapes() -> None:
    # the bowtie's left lobe (0,0)-(0,2)-(1,1) runs counter-clockwise, the right one clockwise
    bowtie = polygon([[0, 0], [2, 2], [2, 0], [0, 2]])
    unit_square = polygon([[0, 0], [1, 0], [1, 1], [0, 1]])  # counter-clockwise
    # the unit square meets the left lobe in y in [x, 1]: area 1/2
    assert geom.intersection(bowtie, unit_square, fill_rule="evenodd").area == 0.5
    left_lobe = geom.shape(bowtie, fill_rule="positive")
    assert left_lobe.area == 1.0
    assert geom.shape(bowtie, fill_rule="negative").area == 1.0
    assert geom.shape(bowtie, fill_rule="nonzero").area == 2.0
    # the op's fill rule reaches only the raw square: under "negative" a CCW ring is empty,
    # while the Shape keeps its own "positive"
    assert geom.union(left_lobe, unit_square, fill_rule="negative").area == 1.0
    assert geom.union(left_lobe, unit_square).area == 1.5


# ----------------------------------------------------------------------------- arguments


@pytest.mark.parametrize("op", ["Union", "or", "", None, 3])
def test_bad_op(op: Any) -> None:
    with pytest.raises(ValueError, match="op must be one of 'union', 'intersection'"):
        geom.boolean(op, A, B)


@pytest.mark.parametrize("fill_rule", ["even-odd", "EvenOdd", 1, ""])
def test_bad_fill_rule(fill_rule: Any) -> None:
    with pytest.raises(ValueError, match="fill_rule must be None or one of 'evenodd', 'nonzero'"):
        geom.union(A, B, fill_rule=fill_rule)
    with pytest.raises(ValueError, match="fill_rule"):
        geom.shape(A, fill_rule=fill_rule)


@pytest.mark.parametrize(
    ("grid_size", "error"),
    [
        (0, ValueError),
        (-1.0, ValueError),
        (math.nan, ValueError),
        (math.inf, ValueError),
        ("0.1", TypeError),
        (True, TypeError),
    ],
)
def test_bad_grid_size(grid_size: Any, error: type[Exception]) -> None:
    with pytest.raises(error, match="grid_size"):
        geom.union(A, B, grid_size=grid_size)


def test_grid_size_is_the_result_grid_unit() -> None:
    result = geom.intersection(A, B, grid_size=0.25)
    assert result.grid_unit == 0.25
    assert result.area == 0.5
    snapped = geom.union(polygon([[0, 0], [1.1, 0], [1.1, 1], [0, 1]]), A, grid_size=0.5)
    assert set(np.unique(snapped.coords).tolist()) <= {0.0, 0.5, 1.0, 1.5}


def test_none_operand() -> None:
    with pytest.raises(GeoJSONError, match="operand b: expected a GeoJSON object, got None"):
        geom.union(A, None)


# ----------------------------------------------------------------------------- errors


def test_geojson_error_names_the_operand_and_path() -> None:
    bad = polygon(UNIT, [[0.2, 0.2], [0.4, "x"], [0.4, 0.4]])
    with pytest.raises(GeoJSONError) as caught:
        geom.union(A, bad)
    assert caught.value.operand == "b"
    assert caught.value.path == ["coordinates", 1, 1, 1]
    assert str(caught.value).startswith("operand b: coordinates[1][1][1]: expected a number")


def test_non_finite_coordinate_is_located() -> None:
    bad: dict[str, Any] = {"type": "MultiPolygon", "coordinates": [[UNIT], [moved(UNIT, 3)]]}
    bad["coordinates"][1][0][2] = [math.nan, 1.0]
    with pytest.raises(InvalidGeometryError) as caught:
        geom.intersection(bad, B)
    error = caught.value
    assert (error.operand, error.polygon, error.ring, error.vertex) == ("a", 1, 0, 2)
    assert error.kind == "non_finite"
    assert error.path == ["coordinates", 1, 0, 2]
    assert "operand a, polygon 1, ring 0, vertex 2" in str(error)
    assert "non-finite coordinate (nan, 1.0)" in str(error)


def test_union_all_errors_name_the_position() -> None:
    with pytest.raises(InvalidGeometryError) as caught:
        geom.union_all([A, B, polygon([[0, 0], [1, math.inf], [1, 1]])])
    assert (caught.value.operand, caught.value.kind) == (2, "non_finite")
    assert str(caught.value).startswith("shapes[2], polygon 0, ring 0, vertex 1")


def test_coordinates_too_large_for_the_grid() -> None:
    far = polygon(moved(UNIT, 1.0))
    with pytest.raises(InvalidGeometryError) as caught:
        geom.union(A, far, grid_size=1e-20)
    error = caught.value
    # a kernel error: the operand named as the message names it, the same as over HTTP
    assert error.operand in ("a", "b")
    assert error.kind == "too_large"
    assert str(error).startswith(
        f"operand {error.operand}, polygon 0, ring 0, vertex {error.vertex} ("
    )
    assert error.polygon == 0
    assert error.ring == 0
    assert error.vertex is not None
    assert error.path == ["coordinates", 0, error.vertex]
    assert "too large for the grid" in str(error)


def test_mixed_2d_and_3d_operands() -> None:
    square_3d = polygon([[x, y, 0.0] for x, y in UNIT])
    with pytest.raises(InvalidGeometryError) as caught:
        geom.union(A, square_3d)
    assert str(caught.value) == "b is 3D but a is 2D: operands must both be 2D or both 3D"
    assert (caught.value.operand, caught.value.kind) == ("b", "different_dimensions")
    with pytest.raises(InvalidGeometryError, match="shapes\\[1\\] is 2D but shapes\\[0\\] is 3D"):
        geom.union_all([square_3d, A])


def test_empty_operand_goes_with_either_dimension() -> None:
    square_3d = polygon([[x, y, 2.0] for x, y in UNIT])
    empty = {"type": "MultiPolygon", "coordinates": []}
    result = geom.union(square_3d, empty)
    assert result.dimension == 3
    assert result.area == 1.0
    assert geom.union(A, empty).dimension == 2


# ----------------------------------------------------------------------------- warnings


def test_degenerate_ring_warns_with_its_location() -> None:
    sliver = [[0.2, 0.2], [0.4, 0.4], [0.2, 0.2]]  # two distinct points: no area
    b = {"type": "Feature", "geometry": polygon(SHIFTED, sliver), "properties": None}
    with pytest.warns(DegenerateGeometryWarning) as record:
        result = geom.union(A, b)
    assert result.area == 1.5  # the sliver contributed nothing
    assert len(record) == 1
    warning = record[0].message
    assert isinstance(warning, DegenerateGeometryWarning)
    assert warning.rings == [(1, 0, 1)]
    assert str(warning) == (
        "1 degenerate ring (fewer than 3 distinct points on the grid, or all on one line) "
        "contributed nothing: "
        "operand b, polygon 0, ring 1 (geometry.coordinates[1])"
    )
    assert record[0].filename == __file__  # points at the caller


def test_no_warning_for_clean_input() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        geom.union(A, B)


def test_degenerate_polygon_in_union_all() -> None:
    point_ring = [[5, 5], [5, 5], [5, 5]]
    with pytest.warns(DegenerateGeometryWarning, match="shapes\\[1\\], polygon 0, ring 0"):
        result = geom.union_all([A, polygon(point_ring)])
    assert result.area == 1.0


# ----------------------------------------------------------------------------- 3D


def test_3d_axis_plane_is_exact() -> None:
    a = polygon([[x, y, 5.0] for x, y in UNIT])
    b = polygon([[x, y, 5.0] for x, y in SHIFTED])
    result = geom.intersection(a, b)
    assert result.dimension == 3
    assert result.area == 0.5
    assert result.bounds == (0.5, 0.0, 5.0, 1.0, 1.0, 5.0)
    assert result.frame is not None
    assert result.frame.normal.tolist() == [0.0, 0.0, 1.0]
    for ring in result.polygons[0]:
        assert ring.shape[1] == 3
        assert set(ring[:, 2].tolist()) == {5.0}


def test_3d_tilted_round_trip() -> None:
    frame = Frame.from_plane((1.0, -2.0, 0.5), (3.0, 1.0, -7.0))
    a = polygon(lifted(UNIT, frame))
    b = polygon(lifted(SHIFTED, frame))
    result = geom.union(a, b)
    assert result.area == pytest.approx(1.5, rel=1e-12)
    coords = result.coords
    assert coords.shape == (4, 3)
    assert np.abs(frame.distance(coords)).max() < 1e-12
    expected = frame.lift(np.array([[0, 0], [1.5, 0], [1.5, 1], [0, 1]], dtype=float))
    # same rectangle corners, in some order
    distances = np.linalg.norm(coords[:, None, :] - expected[None, :, :], axis=2)
    assert distances.min(axis=1).max() < 1e-12
    # the result feeds back into the next operation on the same plane
    again = geom.difference(result, b)
    assert again.area == pytest.approx(0.5, rel=1e-12)
    assert again.frame == result.frame


def test_3d_not_coplanar() -> None:
    a = polygon([[x, y, 0.0] for x, y in UNIT])
    bent = [[x, y, 0.0] for x, y in SHIFTED]
    bent[2][2] = 0.5
    b = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "geometry": polygon(bent), "properties": {}}],
    }
    with pytest.raises(InvalidGeometryError) as caught:
        geom.union(a, b)
    error = caught.value
    assert error.operand == "b"
    assert error.polygon == 0
    assert error.ring == 0
    assert error.path is not None
    assert error.path[:4] == ["features", 0, "geometry", "coordinates"]
    assert "not coplanar" in str(error)


def test_3d_different_planes() -> None:
    a = polygon([[x, y, 0.0] for x, y in UNIT])
    b = polygon([[x, y, 1.0] for x, y in UNIT])
    with pytest.raises(
        InvalidGeometryError, match="a and b lie on different planes: parallel planes 1 apart"
    ):
        geom.intersection(a, b)


def test_3d_collinear_operand_contributes_nothing() -> None:
    a = polygon([[x, y, 2.0] for x, y in UNIT])
    line = polygon([[0, 0, 2.0], [1, 1, 2.0], [2, 2, 2.0]])
    with pytest.warns(DegenerateGeometryWarning, match="operand b, polygon 0, ring 0"):
        assert geom.union(a, line).area == 1.0
    with pytest.warns(DegenerateGeometryWarning):
        assert geom.union(line, line).is_empty  # no plane at all: still no error
    two_points = polygon([[0, 0, 2.0], [1, 1, 2.0], [0, 0, 2.0]])
    with pytest.warns(DegenerateGeometryWarning, match="operand b, polygon 0, ring 0"):
        assert geom.union(a, two_points).area == 1.0


def test_3d_union_all() -> None:
    frame = Frame.from_plane((0.0, 1.0, 1.0))
    squares = [polygon(lifted(moved(UNIT, x), frame)) for x in range(3)]
    merged = geom.union_all(squares)
    assert merged.area == pytest.approx(3.0, rel=1e-12)
    assert len(merged) == 1


# ----------------------------------------------------------------------------- interop


def test_shapely_agrees() -> None:
    a = shapely.Polygon([(0, 0), (3, 0), (3, 3), (0, 3)], [[(1, 1), (2, 1), (2, 2), (1, 2)]])
    b = shapely.Polygon([(2, -1), (4, 1), (2, 4), (0.5, 1)])
    for name, reference in [
        ("union", shapely.union),
        ("intersection", shapely.intersection),
        ("difference", shapely.difference),
        ("xor", shapely.symmetric_difference),
    ]:
        result = geom.boolean(name, a, b)
        expected = reference(a, b)
        assert result.area == pytest.approx(expected.area, rel=1e-12)
        assert checks.region_errors(result, expected, 1e-9) == []
        # the same polygons with the same number of holes each
        ours = shapely.MultiPolygon([shapely.Polygon(p[0], p[1:]) for p in result.polygons])
        theirs = getattr(expected, "geoms", [expected])
        assert sorted(len(p.interiors) for p in ours.geoms) == sorted(
            len(p.interiors) for p in theirs
        ), name


# ----------------------------------------------------------------------------- documentation


PUBLIC_MODULES = [
    "geom",
    "geom.errors",
    "geom.io",
    "geom.layer",
    "geom.aggregate",
    "geom.dataframes",
    "geom.batched",
    "geom.dask",
    "geom.dask.hilbert",
    "geom.dask.partition",
    "geom.dask.operations",
    "geom.dask.sources",
    "geom.plane",
    "geom.intervals",
    "geom.core",
    "geom.core.checks",
    "geom.core.degenerate",
    "geom.core.kernel",
    "geom.core.layout",
    "geom.core.lift",
    "geom.core.locate",
    "geom.core.operations",
    "geom.core.pipeline",
    "geom.core.problems",
    "geom.core.ragged",
    "geom.core.shape",
]


@pytest.mark.parametrize("name", PUBLIC_MODULES)
def test_doctests(name: str) -> None:
    module = importlib.import_module(name)
    failures, tried = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert tried > 0
    assert failures == 0


def test_all_is_explicit_and_documented() -> None:
    for name in geom.__all__:
        assert hasattr(geom, name), name
    for name in [
        "union",
        "intersection",
        "difference",
        "xor",
        "symmetric_difference",
        "union_all",
        "boolean",
        "shape",
    ]:
        function = getattr(geom, name)
        assert function.__doc__, name
        assert "Examples" in function.__doc__, name


def test_kernel_stub_matches_the_built_module() -> None:
    from geom import _kernel

    stub = ast.parse((Path(geom.__file__).parent / "_kernel.pyi").read_text())
    functions = [node for node in stub.body if isinstance(node, ast.FunctionDef)]
    assert {f.name for f in functions} == {
        "boolean",
        "boolean_many",
        "boolean_pairs",
        "boolean_ragged",
        "union_all",
        "intervals",
        "validate",
        "flatten",
        "flatten_pair",
    }
    for function in functions:
        built = inspect.signature(getattr(_kernel, function.name))
        arguments = function.args
        defaults = [None] * (len(arguments.args) - len(arguments.defaults)) + arguments.defaults
        expected = [
            (a.arg, inspect.Parameter.empty if d is None else ast.literal_eval(d))
            for a, d in zip(arguments.args, defaults, strict=True)
        ]
        actual = [(p.name, p.default) for p in built.parameters.values()]
        assert actual == expected, function.name
    constants = [
        node.target.id
        for node in stub.body
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)
    ]
    assert constants == ["GRID_BITS"]
    for name in constants:
        assert isinstance(getattr(_kernel, name), int)
