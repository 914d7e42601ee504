"""geom.io: GeoJSON into the flat layout (with located errors) and back out."""

from __future__ import annotations

import json
import math
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import pytest
import shapely

import geom
from geom.errors import GeoJSONError, InvalidGeometryError
from geom.io import dumps, parse_geojson, to_geojson

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
HOLE = [[0.25, 0.25], [0.25, 0.75], [0.75, 0.75], [0.75, 0.25], [0.25, 0.25]]


def polygon(*rings: Any) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [list(r) for r in rings]}


def feature(geometry: dict[str, Any] | None) -> dict[str, Any]:
    return {"type": "Feature", "geometry": geometry, "properties": {}}


# ----------------------------------------------------------------------------- reading


def test_polygon_closed_ring_is_kept_as_given() -> None:
    layout = parse_geojson(polygon(SQUARE))
    assert layout.coords.dtype == np.float64
    assert layout.coords.flags.c_contiguous
    assert layout.coords.tolist() == [[float(x), float(y)] for x, y in SQUARE]
    assert layout.ring_offsets.dtype == np.int64
    assert layout.ring_offsets.tolist() == [0, 5]
    assert layout.polygon_offsets.tolist() == [0, 1]
    assert layout.polygon_paths == (("coordinates",),)
    assert layout.dimension == 2


def test_polygon_open_ring_and_hole() -> None:
    layout = parse_geojson(polygon(SQUARE[:-1], HOLE))
    assert layout.ring_offsets.tolist() == [0, 4, 9]
    assert layout.polygon_offsets.tolist() == [0, 2]


def test_multipolygon_offsets_and_paths() -> None:
    far = [[x + 5, y] for x, y in SQUARE]
    layout = parse_geojson({"type": "MultiPolygon", "coordinates": [[SQUARE, HOLE], [far]]})
    assert layout.ring_offsets.tolist() == [0, 5, 10, 15]
    assert layout.polygon_offsets.tolist() == [0, 2, 3]
    assert layout.polygon_paths == (("coordinates", 0), ("coordinates", 1))
    assert layout.path_of(1, 0, 2) == ["coordinates", 1, 0, 2]
    assert layout.path_of(None) is None
    assert layout.path_of(7) is None


def test_feature_collection_gathers_every_polygon() -> None:
    far = [[x + 5, y] for x, y in SQUARE]
    collection = {
        "type": "FeatureCollection",
        "features": [
            feature(polygon(SQUARE)),
            feature(None),
            feature({"type": "MultiPolygon", "coordinates": [[far], [HOLE]]}),
        ],
    }
    layout = parse_geojson(collection)
    assert layout.polygon_offsets.tolist() == [0, 1, 2, 3]
    assert layout.polygon_paths == (
        ("features", 0, "geometry", "coordinates"),
        ("features", 2, "geometry", "coordinates", 0),
        ("features", 2, "geometry", "coordinates", 1),
    )


def test_geometry_collection_nested() -> None:
    inner = {"type": "GeometryCollection", "geometries": [polygon(HOLE)]}
    layout = parse_geojson({"type": "GeometryCollection", "geometries": [polygon(SQUARE), inner]})
    assert layout.polygon_offsets.tolist() == [0, 1, 2]
    assert layout.polygon_paths[1] == ("geometries", 1, "geometries", 0, "coordinates")


@pytest.mark.parametrize(
    "empty",
    [
        {"type": "Polygon", "coordinates": []},
        {"type": "MultiPolygon", "coordinates": []},
        {"type": "MultiPolygon", "coordinates": [[]]},
        {"type": "GeometryCollection", "geometries": []},
        {"type": "FeatureCollection", "features": []},
        {"type": "Feature", "geometry": None, "properties": None},
    ],
)
def test_empty_geometries(empty: dict[str, Any]) -> None:
    layout = parse_geojson(empty)
    assert layout.coords.shape == (0, 2)
    assert layout.ring_offsets.tolist() == [0]
    assert layout.polygon_offsets.tolist() == [0]


def test_empty_polygons_keep_no_index() -> None:
    layout = parse_geojson({"type": "MultiPolygon", "coordinates": [[], [SQUARE]]})
    assert layout.polygon_offsets.tolist() == [0, 1]
    assert layout.polygon_paths == (("coordinates", 1),)


def test_empty_ring_is_passed_on() -> None:
    layout = parse_geojson(polygon(SQUARE, []))
    assert layout.ring_offsets.tolist() == [0, 5, 5]


@pytest.mark.parametrize("as_bytes", [False, True])
def test_json_text(as_bytes: bool) -> None:
    text = orjson.dumps(polygon(SQUARE))
    layout = parse_geojson(text if as_bytes else text.decode())
    assert layout.ring_offsets.tolist() == [0, 5]


def test_geo_interface_object() -> None:
    class Thing:
        __geo_interface__ = polygon(SQUARE)

    assert parse_geojson(Thing()).coords.shape == (5, 2)


def test_shapely_polygon_fast_path() -> None:
    geometry = shapely.Polygon(SQUARE, [HOLE])
    layout = parse_geojson(geometry)
    assert layout.ring_offsets.tolist() == [0, 5, 10]
    assert layout.polygon_offsets.tolist() == [0, 2]
    assert layout.polygon_paths == (("coordinates",),)
    assert layout.coords.dtype == np.float64
    # same vertices as the __geo_interface__ route
    slow = parse_geojson(geometry.__geo_interface__)
    np.testing.assert_array_equal(layout.coords, slow.coords)


def test_shapely_multipolygon_3d_and_empty() -> None:
    geometry = shapely.MultiPolygon(
        [
            shapely.Polygon([(x, y, 2.0) for x, y in SQUARE]),
            shapely.Polygon([(x + 5, y, 2.0) for x, y in SQUARE]),
        ]
    )
    layout = parse_geojson(geometry)
    assert layout.coords.shape == (10, 3)
    assert layout.polygon_paths == (("coordinates", 0), ("coordinates", 1))
    assert parse_geojson(shapely.Polygon()).coords.shape == (0, 2)
    assert parse_geojson(shapely.MultiPolygon()).polygon_offsets.tolist() == [0]


def test_shapely_mixed_z_is_reported_as_mixed_dimensions() -> None:
    geometry = shapely.MultiPolygon(
        [shapely.Polygon([(x, y, 2.0) for x, y in SQUARE]), shapely.box(5, 5, 6, 6)]
    )
    with pytest.raises(InvalidGeometryError, match="2D position in a shape whose first ring is 3D"):
        parse_geojson(geometry)


def test_shapely_geometry_collection_uses_geo_interface() -> None:
    collection = shapely.GeometryCollection([shapely.box(0, 0, 1, 1), shapely.box(2, 0, 3, 1)])
    assert parse_geojson(collection).polygon_offsets.tolist() == [0, 1, 2]


def test_3d_positions() -> None:
    ring = [[x, y, 7.5] for x, y in SQUARE]
    layout = parse_geojson(polygon(ring))
    assert layout.dimension == 3
    assert layout.coords[:, 2].tolist() == [7.5] * 5


def test_numpy_ring_input() -> None:
    ring = np.array(SQUARE, dtype=np.int32)
    layout = parse_geojson({"type": "Polygon", "coordinates": [ring]})
    assert layout.coords.dtype == np.float64
    assert layout.coords.tolist() == np.array(SQUARE, dtype=float).tolist()


def test_large_ring_values_survive() -> None:
    angles = np.linspace(0, 2 * np.pi, 100_000, endpoint=False)
    ring = np.column_stack([np.cos(angles), np.sin(angles)])
    layout = parse_geojson(polygon(ring.tolist()))
    np.testing.assert_array_equal(layout.coords, ring)


def test_big_integers_are_converted() -> None:
    layout = parse_geojson(polygon([[2**70, 0], [2**70 + 1, 0], [2**70, 1]]))
    assert layout.coords[0, 0] == float(2**70)


# ----------------------------------------------------------------------------- errors


@pytest.mark.parametrize(
    ("obj", "path", "words"),
    [
        ([1, 2], [], "expected a GeoJSON object, got array"),
        ({"coordinates": []}, [], "missing member 'type'"),
        ({"type": 3}, ["type"], "'type' must be a string"),
        ({"type": "Polygonn", "coordinates": []}, ["type"], "unknown GeoJSON type 'Polygonn'"),
        ({"type": "Point", "coordinates": [0, 0]}, ["type"], "Point is not polygonal"),
        ({"type": "LineString", "coordinates": [[0, 0], [1, 1]]}, ["type"], "not polygonal"),
        ({"type": "Polygon"}, [], "missing member 'coordinates'"),
        ({"type": "Polygon", "coordinates": 5}, ["coordinates"], "expected an array of rings"),
        ({"type": "Polygon", "coordinates": [5]}, ["coordinates", 0], "array of positions"),
        ({"type": "Polygon", "coordinates": [[[0, 0], 5]]}, ["coordinates", 0, 1], "a position"),
        ({"type": "Polygon", "coordinates": [[[0, 0], [1]]]}, ["coordinates", 0, 1], "at least 2"),
        (
            {"type": "Polygon", "coordinates": [[[0, 0], [1, 0, 0, 0]]]},
            ["coordinates", 0, 1],
            "got 4",
        ),
        (
            {"type": "Polygon", "coordinates": [[[0, 0], [1, "2"]]]},
            ["coordinates", 0, 1, 1],
            "expected a number, got '2' (string)",
        ),
        (
            {"type": "Polygon", "coordinates": [[[False, True], [True, False]]]},
            ["coordinates", 0, 0, 0],
            "got boolean",
        ),
        (
            {"type": "Polygon", "coordinates": [[[0, 0], [None, 1]]]},
            ["coordinates", 0, 1, 0],
            "got null",
        ),
        (
            {"type": "MultiPolygon", "coordinates": {"a": 1}},
            ["coordinates"],
            "expected an array of polygons",
        ),
        ({"type": "Feature", "properties": {}}, [], "missing member 'geometry'"),
        (
            {"type": "FeatureCollection", "features": [polygon(SQUARE)]},
            ["features", 0, "type"],
            "holds Features, got Polygon",
        ),
        (
            {"type": "GeometryCollection", "geometries": [feature(polygon(SQUARE))]},
            ["geometries", 0, "type"],
            "holds geometries, got Feature",
        ),
        ({"type": "FeatureCollection", "features": None}, ["features"], "array of Features"),
    ],
)
def test_geojson_errors_say_where(obj: Any, path: list[str | int], words: str) -> None:
    with pytest.raises(GeoJSONError) as caught:
        parse_geojson(obj)
    assert caught.value.path == path
    assert words in str(caught.value)
    assert isinstance(caught.value, ValueError)


def test_geojson_error_deep_in_a_feature_collection() -> None:
    bad = polygon(SQUARE, [[0, 0], [1, 0], [1, "x"]])
    collection = {"type": "FeatureCollection", "features": [feature(polygon(SQUARE)), feature(bad)]}
    with pytest.raises(GeoJSONError) as caught:
        parse_geojson(collection, operand="b")
    assert caught.value.path == ["features", 1, "geometry", "coordinates", 1, 2, 1]
    assert (caught.value.operand, caught.value.kind) == ("b", "invalid_geojson")
    assert str(caught.value).startswith(
        "operand b: features[1].geometry.coordinates[1][2][1]: expected a number"
    )


def test_invalid_json_text() -> None:
    with pytest.raises(GeoJSONError, match="not valid JSON"):
        parse_geojson('{"type": "Polygon", ')


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_coordinate_is_located(bad: float) -> None:
    far = [[x + 5, y] for x, y in SQUARE]
    holed = [list(p) for p in HOLE]
    holed[3] = [bad, 0.25]
    obj = {"type": "MultiPolygon", "coordinates": [[far], [SQUARE, holed]]}
    with pytest.raises(InvalidGeometryError) as caught:
        parse_geojson(obj, operand="a")
    error = caught.value
    assert (error.operand, error.polygon, error.ring, error.vertex) == ("a", 1, 1, 3)
    assert (error.kind, error.reason) == ("non_finite", f"non-finite coordinate ({bad!r}, 0.25)")
    assert error.path == ["coordinates", 1, 1, 3]
    assert str(error) == (
        f"operand a, polygon 1, ring 1, vertex 3 (coordinates[1][1][3]): "
        f"non-finite coordinate ({bad!r}, 0.25)"
    )


def test_overflowing_integer_is_non_finite() -> None:
    with pytest.raises(InvalidGeometryError, match=r"non-finite coordinate \(inf, 0\.0\)"):
        parse_geojson(polygon([[0, 0], [10**400, 0], [0, 1]]))


def test_mixed_dimensions_within_a_ring() -> None:
    with pytest.raises(InvalidGeometryError) as caught:
        parse_geojson(polygon([[0, 0, 0], [1, 0, 0], [1, 1], [0, 1, 0]]))
    error = caught.value
    assert (error.polygon, error.ring, error.vertex) == (0, 0, 2)
    assert "mixes 2D and 3D positions" in str(error)


def test_mixed_dimensions_across_rings() -> None:
    hole3d = [[x, y, 1.0] for x, y in HOLE]
    with pytest.raises(InvalidGeometryError) as caught:
        parse_geojson(polygon(SQUARE, hole3d), operand="b")
    error = caught.value
    assert (error.operand, error.polygon, error.ring, error.vertex) == ("b", 0, 1, 0)
    assert error.kind == "mixed_dimensions"
    assert error.path == ["coordinates", 1, 0]
    assert str(error).startswith("operand b, polygon 0, ring 1, vertex 0")
    assert "3D position in a shape whose first ring is 2D" in str(error)


def test_errors_survive_pickling() -> None:
    error = InvalidGeometryError(
        "x", kind="non_finite", operand="b", polygon=2, ring=3, vertex=4, path=["a", 1]
    )
    copy = pickle.loads(pickle.dumps(error))
    assert copy.fields() == error.fields()
    assert (copy.operand, copy.polygon, copy.ring, copy.vertex, copy.path) == (
        "b",
        2,
        3,
        4,
        ["a", 1],
    )
    assert str(copy) == str(error) == "operand b, polygon 2, ring 3, vertex 4 (a[1]): x"
    geojson = pickle.loads(pickle.dumps(GeoJSONError("y", path=["type"], operand="a")))
    assert (geojson.path, geojson.operand, str(geojson)) == (["type"], "a", "operand a: type: y")


# ----------------------------------------------------------------------------- writing


def test_to_geojson_closes_rings_and_nests_polygons() -> None:
    coords = np.array(
        [[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [1, 3], [3, 3], [5, 0], [6, 0], [6, 1]],
        dtype=float,
    )
    out = to_geojson(coords, np.array([0, 4, 7, 10]), np.array([0, 2, 3]))
    assert out == {
        "type": "MultiPolygon",
        "coordinates": [
            [
                [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0], [0.0, 0.0]],
                [[1.0, 1.0], [1.0, 3.0], [3.0, 3.0], [1.0, 1.0]],
            ],
            [[[5.0, 0.0], [6.0, 0.0], [6.0, 1.0], [5.0, 0.0]]],
        ],
    }


def test_to_geojson_precision_and_negative_zero() -> None:
    coords = np.array([[-0.0001, 0.123456, 1.0], [1.98765, 0.0, 1.0], [1.0, 1.0, 1.0]])
    out = to_geojson(coords, np.array([0, 3]), np.array([0, 1]), precision=2)
    ring = out["coordinates"][0][0]
    assert ring == [[0.0, 0.12, 1.0], [1.99, 0.0, 1.0], [1.0, 1.0, 1.0], [0.0, 0.12, 1.0]]
    assert math.copysign(1.0, ring[0][0]) == 1.0  # no "-0.0" in the output
    with pytest.raises(TypeError):
        to_geojson(coords, np.array([0, 3]), np.array([0, 1]), precision=1.5)  # type: ignore[arg-type]
    # 2D rings at a precision are the kernel's to compute (Shape.to_geojson), never rounded
    with pytest.raises(ValueError, match=r"Shape\(coords, ring_offsets, polygon_offsets\)"):
        to_geojson(coords[:, :2], np.array([0, 3]), np.array([0, 1]), precision=2)


def test_to_geojson_empty_and_3d() -> None:
    empty = to_geojson(np.empty((0, 2)), np.zeros(1, np.int64), np.zeros(1, np.int64))
    assert empty == {"type": "MultiPolygon", "coordinates": []}
    coords = np.array([[0, 0, 1], [1, 0, 1], [1, 1, 1]], dtype=float)
    out = to_geojson(coords, np.array([0, 3]), np.array([0, 1]))
    assert out["coordinates"][0][0][-1] == [0.0, 0.0, 1.0]


def test_round_trip() -> None:
    original = {"type": "MultiPolygon", "coordinates": [[SQUARE, HOLE]]}
    layout = parse_geojson(original)
    # parsed rings are closed as given; strip the closing vertex and write back
    open_rings = [layout.coords[0:4], layout.coords[5:9]]
    coords = np.concatenate(open_rings)
    out = to_geojson(coords, np.array([0, 4, 8]), np.array([0, 2]))
    assert parse_geojson(out).coords.tolist() == layout.coords.tolist()


def test_to_geojson_arrays_serialize_the_same() -> None:
    coords = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [1, 3], [3, 3]], dtype=float)
    rings, polygons = np.array([0, 4, 7]), np.array([0, 2])
    as_lists = to_geojson(coords, rings, polygons)
    as_arrays = to_geojson(coords, rings, polygons, arrays=True)
    assert all(isinstance(r, np.ndarray) for r in as_arrays["coordinates"][0])
    assert dumps(as_arrays) == dumps(as_lists)
    assert orjson.loads(dumps(as_arrays)) == as_lists


def test_dumps_is_compact_json_with_numpy() -> None:
    assert dumps({"a": np.array([1.5, 2.0])}) == b'{"a":[1.5,2.0]}'


# --------------------------------------------------------------------------- paths


def test_a_path_is_read_as_the_geojson_file_it_names(tmp_path: Path) -> None:
    square = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]]}
    path = tmp_path / "square.geojson"
    path.write_text(json.dumps(square))
    assert geom.intersection(path, square).area == 4.0
    assert geom.read(path).area == geom.read(str(path)).area == 4.0
    assert geom.union_all([path, path]).area == 4.0


def test_a_string_that_looks_like_a_path_says_so(tmp_path: Path) -> None:
    square = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]]}
    with pytest.raises(geom.GeoJSONError) as caught:
        geom.intersection("layer.geojson", square)
    message = str(caught.value)
    assert message.startswith("operand a: not valid JSON: ")
    assert "'layer.geojson' looks like a file path: a string is read as GeoJSON text" in message
    assert "pass pathlib.Path('layer.geojson') or geom.read('layer.geojson')" in message
    # text that is not JSON and no path gets no hint
    with pytest.raises(geom.GeoJSONError) as caught:
        geom.intersection("{not json", square)
    assert "looks like a file path" not in str(caught.value)


def test_a_path_to_another_format_points_to_geom_read(tmp_path: Path) -> None:
    with pytest.raises(geom.GeoJSONError, match=r"is not a \.geojson or \.json file: read other"):
        geom.shape(tmp_path / "layer.gpkg")
    broken = tmp_path / "broken.geojson"
    broken.write_text("{")
    with pytest.raises(geom.GeoJSONError, match=r"broken\.geojson: not valid JSON"):
        geom.shape(broken)
    with pytest.raises(geom.GeoJSONError, match=r"broken\.geojson: not valid JSON"):
        geom.read(broken)
