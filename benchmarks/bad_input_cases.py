"""Input that has no answer, with the error each one must raise: one table shared by
``tests/test_bad_input.py`` (which asserts class, location and message) and
``benchmarks/robustness.py`` (which lists the messages of a real run in
``docs/robustness.md``).

Each case is a call of the public API and what it must raise: the class, the location
attributes (``operand``, ``polygon``, ``ring``, ``vertex``, ``path``; only those given
are checked) and the exact message a user sees.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import geom

__all__ = ["BAD_INPUTS", "SQUARE", "BadInput"]

SQUARE = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]]}
NAN = float("nan")
INF = float("inf")


def _polygon(*rings: Any) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": list(rings)}


def _nested_collections(depth: int) -> dict[str, Any]:
    g: dict[str, Any] = SQUARE
    for _ in range(depth):
        g = {"type": "GeometryCollection", "geometries": [g]}
    return g


@dataclass(frozen=True)
class BadInput:
    """One bad input: ``call()`` must raise ``error`` with ``where`` and ``message``."""

    name: str
    category: str
    call: Callable[[], Any]
    error: type[Exception]
    message: str
    where: dict[str, Any] = field(default_factory=dict)
    shown: str = ""  # how the docs show the call


_TRIANGLE_3D = _polygon([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 0, 0]])
_SLIVER = [[0.2, 0.2], [0.4, 0.4], [0.2, 0.2]]

BAD_INPUTS: list[BadInput] = [
    # ---------------------------------------------------------------- non-finite
    BadInput(
        "nan",
        "non-finite coordinates",
        lambda: geom.union(_polygon([[0, 0], [1, 0], [NAN, 1], [0, 0]]), SQUARE),
        geom.InvalidGeometryError,
        "operand a, polygon 0, ring 0, vertex 2 (coordinates[0][2]): "
        "non-finite coordinate (nan, 1.0)",
        {"operand": "a", "polygon": 0, "ring": 0, "vertex": 2, "path": ["coordinates", 0, 2]},
        "geom.union(Polygon with [nan, 1], square)",
    ),
    BadInput(
        "infinity_in_a_feature",
        "non-finite coordinates",
        lambda: geom.intersection(
            SQUARE,
            {
                "type": "Feature",
                "properties": None,
                "geometry": _polygon([[0, 0], [1, 0], [1, INF], [0, 0]]),
            },
        ),
        geom.InvalidGeometryError,
        "operand b, polygon 0, ring 0, vertex 2 (geometry.coordinates[0][2]): "
        "non-finite coordinate (1.0, inf)",
        {"operand": "b", "polygon": 0, "ring": 0, "vertex": 2},
        "geom.intersection(square, Feature with [1, inf])",
    ),
    BadInput(
        "nan_in_numpy_rings",
        "non-finite coordinates",
        lambda: geom.union_all(
            [
                SQUARE,
                _polygon(
                    np.array([[0, 0], [2, 0], [2, 2]]), np.array([[1, 1], [NAN, 1.5], [1.5, 1]])
                ),
            ]
        ),
        geom.InvalidGeometryError,
        "shapes[1], polygon 0, ring 1, vertex 1 (coordinates[1][1]): "
        "non-finite coordinate (nan, 1.5)",
        {"operand": 1, "polygon": 0, "ring": 1, "vertex": 1},
        "geom.union_all([square, Polygon of numpy rings, a hole with nan])",
    ),
    BadInput(
        "integer_too_large_for_float64",
        "non-finite coordinates",
        lambda: geom.union(_polygon([[0, 0], [10**400, 0], [1, 1]]), SQUARE),
        geom.InvalidGeometryError,
        "operand a, polygon 0, ring 0, vertex 1 (coordinates[0][1]): "
        "non-finite coordinate (inf, 0.0)",
        {"vertex": 1},
        "geom.union(Polygon with [10**400, 0], square)",
    ),
    BadInput(
        "nan_in_json_text",
        "non-finite coordinates",
        lambda: geom.union(
            '{"type": "Polygon", "coordinates": [[[0, 0], [NaN, 1], [1, 1]]]}', SQUARE
        ),
        geom.GeoJSONError,
        "operand a: not valid JSON: unexpected character, expected a JSON value: "
        "line 1 column 47 (char 46)",
        {"operand": "a"},
        "geom.union('{... [NaN, 1] ...}', square)",
    ),
    # ---------------------------------------------------------------- degenerate rings
    BadInput(
        "two_distinct_points",
        "rings with fewer than 3 distinct points (on_degenerate='raise')",
        lambda: geom.union(
            SQUARE, _polygon([[0, 0], [2, 0], [2, 2]], _SLIVER), on_degenerate="raise"
        ),
        geom.InvalidGeometryError,
        "operand b, polygon 0, ring 1 (coordinates[1]): degenerate ring "
        "(fewer than 3 distinct points on the grid, or all on one line)",
        {"operand": "b", "polygon": 0, "ring": 1, "vertex": None, "path": ["coordinates", 1]},
        "geom.union(square, Polygon with hole [[0.2, 0.2], [0.4, 0.4], [0.2, 0.2]], "
        "on_degenerate='raise')",
    ),
    BadInput(
        "collinear_ring",
        "rings with fewer than 3 distinct points (on_degenerate='raise')",
        lambda: geom.union_all(
            [SQUARE, {"type": "MultiPolygon", "coordinates": [[[[0, 0], [1, 1], [3, 3]]]]}],
            on_degenerate="raise",
        ),
        geom.InvalidGeometryError,
        "shapes[1], polygon 0, ring 0 (coordinates[0][0]): degenerate ring "
        "(fewer than 3 distinct points on the grid, or all on one line)",
        {"operand": 1, "polygon": 0, "ring": 0},
        "geom.union_all([square, MultiPolygon [[[0, 0], [1, 1], [3, 3]]]], on_degenerate='raise')",
    ),
    BadInput(
        "empty_ring",
        "rings with fewer than 3 distinct points (on_degenerate='raise')",
        lambda: geom.shape(_polygon([]), on_degenerate="raise"),
        geom.InvalidGeometryError,
        "polygon 0, ring 0 (coordinates[0]): degenerate ring "
        "(fewer than 3 distinct points on the grid, or all on one line)",
        {"operand": None, "polygon": 0, "ring": 0},
        "geom.shape({'type': 'Polygon', 'coordinates': [[]]}, on_degenerate='raise')",
    ),
    BadInput(
        "ring_collapsing_on_the_grid",
        "rings with fewer than 3 distinct points (on_degenerate='raise')",
        lambda: geom.xor(
            SQUARE,
            _polygon([[2, 2], [2 + 1e-17, 2], [2, 2 + 1e-17]]),
            on_degenerate="raise",
        ),
        geom.InvalidGeometryError,
        "operand b, polygon 0, ring 0 (coordinates[0]): degenerate ring "
        "(fewer than 3 distinct points on the grid, or all on one line)",
        {"operand": "b"},
        "geom.xor(square, triangle of side 1e-17 at (2, 2), on_degenerate='raise')",
    ),
    # ---------------------------------------------------------------- nesting
    BadInput(
        "polygon_one_level_too_shallow",
        "wrong nesting",
        lambda: geom.union({"type": "Polygon", "coordinates": [[0, 0], [1, 0], [1, 1]]}, SQUARE),
        geom.GeoJSONError,
        "operand a: coordinates[0][0]: expected a position (an array of 2 or 3 numbers), got int",
        {"operand": "a", "path": ["coordinates", 0, 0]},
        "geom.union({'type': 'Polygon', 'coordinates': [[0, 0], [1, 0], [1, 1]]}, square)",
    ),
    BadInput(
        "polygon_one_level_too_deep",
        "wrong nesting",
        lambda: geom.union(
            SQUARE, {"type": "Polygon", "coordinates": [[[[0, 0], [1, 0], [1, 1]]]]}
        ),
        geom.GeoJSONError,
        "operand b: coordinates[0][0][0]: expected a number, got array",
        {"operand": "b", "path": ["coordinates", 0, 0, 0]},
        "geom.union(square, Polygon with coordinates [[[[0, 0], [1, 0], [1, 1]]]])",
    ),
    BadInput(
        "multipolygon_with_polygon_depth",
        "wrong nesting",
        lambda: geom.union(SQUARE, {"type": "MultiPolygon", "coordinates": SQUARE["coordinates"]}),
        geom.GeoJSONError,
        "operand b: coordinates[0][0][0]: expected a position (an array of 2 or 3 numbers), "
        "got int",
        {"operand": "b", "path": ["coordinates", 0, 0, 0]},
        "geom.union(square, MultiPolygon with a Polygon's coordinates)",
    ),
    BadInput(
        "collections_nested_too_deep",
        "wrong nesting",
        lambda: geom.union(_nested_collections(100), SQUARE),
        geom.GeoJSONError,
        "operand a: "
        + ".".join(["geometries[0]"] * 65)
        + ": GeoJSON objects nested more than 64 levels deep",
        {"operand": "a"},
        "geom.union(100 GeometryCollections nested in each other, square)",
    ),
    # ---------------------------------------------------------------- JSON types and shapes
    BadInput(
        "string_coordinate",
        "wrong JSON types and shapes",
        lambda: geom.union(_polygon([[0, 0], [1, "1"], [1, 1]]), SQUARE),
        geom.GeoJSONError,
        "operand a: coordinates[0][1][1]: expected a number, got '1' (string)",
        {"operand": "a", "path": ["coordinates", 0, 1, 1]},
        "geom.union(Polygon with [1, '1'], square)",
    ),
    BadInput(
        "boolean_coordinate",
        "wrong JSON types and shapes",
        lambda: geom.union(_polygon([[0, 0], [1, True], [1, 1]]), SQUARE),
        geom.GeoJSONError,
        "operand a: coordinates[0][1][1]: expected a number, got boolean",
        {"path": ["coordinates", 0, 1, 1]},
        "geom.union(Polygon with [1, True], square)",
    ),
    BadInput(
        "null_coordinate",
        "wrong JSON types and shapes",
        lambda: geom.union(_polygon([[0, 0], [1, None], [1, 1]]), SQUARE),
        geom.GeoJSONError,
        "operand a: coordinates[0][1][1]: expected a number, got null",
        {"path": ["coordinates", 0, 1, 1]},
        "geom.union(Polygon with [1, None], square)",
    ),
    BadInput(
        "position_of_one_number",
        "wrong JSON types and shapes",
        lambda: geom.union(_polygon([[0, 0], [1], [1, 1]]), SQUARE),
        geom.GeoJSONError,
        "operand a: coordinates[0][1]: a position needs at least 2 numbers (x, y), got 1",
        {"path": ["coordinates", 0, 1]},
        "geom.union(Polygon with [1], square)",
    ),
    BadInput(
        "position_of_four_numbers",
        "wrong JSON types and shapes",
        lambda: geom.union(_polygon([[0, 0], [1, 0, 0, 0], [1, 1]]), SQUARE),
        geom.GeoJSONError,
        "operand a: coordinates[0][1]: a position has 2 (x, y) or 3 (x, y, z) numbers, got 4",
        {"path": ["coordinates", 0, 1]},
        "geom.union(Polygon with [1, 0, 0, 0], square)",
    ),
    BadInput(
        "coordinates_not_an_array",
        "wrong JSON types and shapes",
        lambda: geom.union({"type": "Polygon", "coordinates": {"x": 1}}, SQUARE),
        geom.GeoJSONError,
        "operand a: coordinates: expected an array of rings, got object",
        {"path": ["coordinates"]},
        "geom.union({'type': 'Polygon', 'coordinates': {'x': 1}}, square)",
    ),
    BadInput(
        "missing_type",
        "wrong JSON types and shapes",
        lambda: geom.union({"coordinates": []}, SQUARE),
        geom.GeoJSONError,
        "operand a: missing member 'type'",
        {"path": []},
        "geom.union({'coordinates': []}, square)",
    ),
    BadInput(
        "type_not_a_string",
        "wrong JSON types and shapes",
        lambda: geom.union(SQUARE, {"type": 3, "coordinates": []}),
        geom.GeoJSONError,
        "operand b: type: 'type' must be a string, got int",
        {"operand": "b", "path": ["type"]},
        "geom.union(square, {'type': 3, 'coordinates': []})",
    ),
    BadInput(
        "unknown_type",
        "wrong JSON types and shapes",
        lambda: geom.union({"type": "Polygn", "coordinates": []}, SQUARE),
        geom.GeoJSONError,
        "operand a: type: unknown GeoJSON type 'Polygn'; expected one of Polygon, "
        "MultiPolygon, GeometryCollection, Feature, FeatureCollection",
        {"path": ["type"]},
        "geom.union({'type': 'Polygn', ...}, square)",
    ),
    BadInput(
        "not_polygonal",
        "wrong JSON types and shapes",
        lambda: geom.union({"type": "LineString", "coordinates": [[0, 0], [1, 1]]}, SQUARE),
        geom.GeoJSONError,
        "operand a: type: LineString is not polygonal: geom works on Polygon and "
        "MultiPolygon geometries (alone, in a GeometryCollection, or in Features)",
        {"path": ["type"]},
        "geom.union(LineString, square)",
    ),
    BadInput(
        "feature_collection_of_geometries",
        "wrong JSON types and shapes",
        lambda: geom.union({"type": "FeatureCollection", "features": [SQUARE]}, SQUARE),
        geom.GeoJSONError,
        "operand a: features[0].type: a FeatureCollection holds Features, got Polygon",
        {"path": ["features", 0, "type"]},
        "geom.union(FeatureCollection whose features are Polygons, square)",
    ),
    BadInput(
        "not_json",
        "wrong JSON types and shapes",
        lambda: geom.union("{not json", SQUARE),
        geom.GeoJSONError,
        "operand a: not valid JSON: unexpected character, expected a string key: "
        "line 1 column 2 (char 1)",
        {"operand": "a"},
        "geom.union('{not json', square)",
    ),
    BadInput(
        "operand_is_a_list",
        "wrong JSON types and shapes",
        lambda: geom.union([[0, 0], [1, 0], [1, 1]], SQUARE),
        geom.GeoJSONError,
        "operand a: expected a GeoJSON object, got array",
        {"operand": "a", "path": []},
        "geom.union([[0, 0], [1, 0], [1, 1]], square)",
    ),
    BadInput(
        "operand_is_none",
        "wrong JSON types and shapes",
        lambda: geom.union(SQUARE, None),
        geom.GeoJSONError,
        "operand b: expected a GeoJSON object, got None",
        {"operand": "b"},
        "geom.union(square, None)",
    ),
    # ---------------------------------------------------------------- dimensions
    BadInput(
        "2d_and_3d_in_one_ring",
        "mixed 2D/3D",
        lambda: geom.union(_polygon([[0, 0, 0], [1, 0], [1, 1, 0]]), SQUARE),
        geom.InvalidGeometryError,
        "operand a, polygon 0, ring 0, vertex 1 (coordinates[0][1]): mixes 2D and 3D "
        "positions (vertex 0 has 3 coordinates, vertex 1 has 2)",
        {"operand": "a", "polygon": 0, "ring": 0, "vertex": 1},
        "geom.union(Polygon [[0, 0, 0], [1, 0], [1, 1, 0]], square)",
    ),
    BadInput(
        "2d_hole_in_a_3d_shell",
        "mixed 2D/3D",
        lambda: geom.union(
            _polygon([[0, 0, 0], [4, 0, 0], [4, 4, 0]], [[1, 1], [2, 1], [2, 1.5]]), _TRIANGLE_3D
        ),
        geom.InvalidGeometryError,
        "operand a, polygon 0, ring 1, vertex 0 (coordinates[1][0]): 2D position in a shape "
        "whose first ring is 3D; all positions must be 2D or all 3D",
        {"operand": "a", "polygon": 0, "ring": 1, "vertex": 0},
        "geom.union(3D Polygon with a 2D hole, 3D triangle)",
    ),
    BadInput(
        "2d_and_3d_operands",
        "mixed 2D/3D",
        lambda: geom.difference(_TRIANGLE_3D, SQUARE),
        geom.InvalidGeometryError,
        "b is 2D but a is 3D: operands must both be 2D or both 3D",
        {"operand": "b"},
        "geom.difference(3D triangle, square)",
    ),
    BadInput(
        "not_coplanar",
        "non-coplanar 3D",
        lambda: geom.union(
            _polygon([[0, 0, 0], [1, 0, 0], [1, 1, 0.5], [0, 1, 0], [0, 0, 0]]), _TRIANGLE_3D
        ),
        geom.InvalidGeometryError,
        "operand a, polygon 0, ring 0, vertex 0 (coordinates[0][0]): not coplanar: 0.117851 "
        "off the plane of its own rings (tolerance 1e-09 = 1e-09 x extent 1)",
        {"operand": "a", "polygon": 0, "ring": 0, "vertex": 0},
        "geom.union(3D square with one corner lifted by 0.5, 3D triangle)",
    ),
    BadInput(
        "different_planes",
        "non-coplanar 3D",
        lambda: geom.intersection(
            _TRIANGLE_3D, _polygon([[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 0, 1]])
        ),
        geom.InvalidGeometryError,
        "a and b lie on different planes: parallel planes 1 apart (tolerance 1e-09)",
        {"operand": "b"},
        "geom.intersection(triangle at z = 0, triangle at z = 1)",
    ),
    # ---------------------------------------------------------------- capacity and sizes
    BadInput(
        "beyond_the_grid",
        "coordinates beyond the grid's capacity",
        lambda: geom.union(_polygon([[0, 0], [1e20, 0], [0, 1e20]]), SQUARE, grid_size=1e-3),
        geom.InvalidGeometryError,
        "operand a, polygon 0, ring 0, vertex 1 (coordinates[0][1]): coordinate "
        "(1e20, 0) is too large for the grid: at most 1152921504606846976 "
        "units of 1e-3 from the origin",
        {"operand": "a", "polygon": 0, "ring": 0, "vertex": 1, "path": ["coordinates", 0, 1]},
        "geom.union(triangle of side 1e20, square, grid_size=1e-3)",
    ),
    BadInput(
        "beyond_the_grid_in_union_all",
        "coordinates beyond the grid's capacity",
        lambda: geom.union_all(
            [SQUARE, SQUARE, _polygon([[0, 0], [1, 0], [0, 1e300]])], grid_size=1e-300
        ),
        geom.InvalidGeometryError,
        "shapes[0], polygon 0, ring 0, vertex 1 (coordinates[0][1]): coordinate (1, 0) is too "
        "large for the grid: at most 1152921504606846976 units of 1e-300 from the origin",
        {"operand": 0, "vertex": 1},
        "geom.union_all([square, square, triangle], grid_size=1e-300)",
    ),
    BadInput(
        "grid_size_zero",
        "absurd sizes",
        lambda: geom.union(SQUARE, SQUARE, grid_size=0.0),
        ValueError,
        "grid_size must be a positive finite number, got 0.0",
        {},
        "geom.union(square, square, grid_size=0.0)",
    ),
    BadInput(
        "grid_size_infinite",
        "absurd sizes",
        lambda: geom.union(SQUARE, SQUARE, grid_size=INF),
        ValueError,
        "grid_size must be a positive finite number, got inf",
        {},
        "geom.union(square, square, grid_size=float('inf'))",
    ),
    BadInput(
        "grid_size_not_a_number",
        "absurd sizes",
        lambda: geom.union(SQUARE, SQUARE, grid_size="1"),
        TypeError,
        "grid_size must be a positive number or None, got '1'",
        {},
        "geom.union(square, square, grid_size='1')",
    ),
    BadInput(
        "grid_coarser_than_the_shapes",
        "absurd sizes",
        lambda: geom.union(SQUARE, SQUARE, grid_size=1e300, on_degenerate="raise"),
        geom.InvalidGeometryError,
        "operand a, polygon 0, ring 0 (coordinates[0]): degenerate ring (fewer than 3 distinct "
        "points on the grid, or all on one line) (and 1 more degenerate ring)",
        {"operand": "a", "polygon": 0, "ring": 0},
        "geom.union(square, square, grid_size=1e300, on_degenerate='raise')",
    ),
    BadInput(
        "offsets_past_the_coordinates",
        "absurd sizes",
        lambda: geom.Shape(np.zeros((3, 2)), [0, 1_000_000], [0, 1]),
        ValueError,
        "ring_offsets must end with 3, got 1000000",
        {},
        "geom.Shape(np.zeros((3, 2)), [0, 1_000_000], [0, 1])",
    ),
    BadInput(
        "four_columns",
        "absurd sizes",
        lambda: geom.Shape(np.zeros((3, 4)), [0, 3], [0, 1]),
        ValueError,
        "coords must have shape (n, 2) or (n, 3), got (3, 4)",
        {},
        "geom.Shape(np.zeros((3, 4)), [0, 3], [0, 1])",
    ),
    BadInput(
        "on_degenerate_unknown",
        "absurd sizes",
        lambda: geom.union(SQUARE, SQUARE, on_degenerate="error"),
        ValueError,
        "on_degenerate must be one of 'warn', 'raise', 'ignore'; got 'error'",
        {},
        "geom.union(square, square, on_degenerate='error')",
    ),
]
