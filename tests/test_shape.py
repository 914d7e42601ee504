"""geom.Shape: construction, normalized views, output formats."""

from __future__ import annotations

import math
import pickle
from typing import Any

import numpy as np
import pytest
import shapely

import geom
from geom import Shape
from geom.plane import Frame

UNIT = [[0, 0], [1, 0], [1, 1], [0, 1]]
BIG = [[0, 0], [4, 0], [4, 4], [0, 4]]
HOLE = [[1, 1], [1, 3], [3, 3], [3, 1]]  # clockwise
HOLE_CCW = HOLE[::-1]
BOWTIE = [[0, 0], [2, 2], [2, 0], [0, 2]]  # two triangles of area 1 each


def polygon(*rings: Any) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [list(r) for r in rings]}


def signed_area(ring: np.ndarray) -> float:
    x, y = ring[:, 0], ring[:, 1]
    return float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) / 2)


def test_constructor_from_the_flat_layout() -> None:
    shape = Shape(np.array(UNIT, dtype=float), [0, 4], [0, 1])
    assert shape.area == 1.0
    assert shape.bounds == (0.0, 0.0, 1.0, 1.0)
    assert shape.dimension == 2
    assert shape.fill_rule is None
    assert shape.grid_unit is None  # an input, not a result
    assert shape.frame is None


@pytest.mark.parametrize(
    ("coords", "rings", "polygons", "words"),
    [
        (np.zeros((4, 4)), [0, 4], [0, 1], "shape \\(n, 2\\) or \\(n, 3\\)"),
        (UNIT, [1, 4], [0, 1], "ring_offsets must start with 0"),
        (UNIT, [0, 3], [0, 1], "ring_offsets must end with 4"),
        (UNIT, [0, 3, 2, 4], [0, 3], "non-decreasing"),
        (UNIT, [0, 4], [0, 2], "polygon_offsets must end with 1"),
        (UNIT, [0, 4], [], "polygon_offsets must start with 0"),
    ],
)
def test_constructor_validates(coords: Any, rings: Any, polygons: Any, words: str) -> None:
    with pytest.raises(ValueError, match=words):
        Shape(coords, rings, polygons)


def test_constructor_validates_fill_rule_and_frame() -> None:
    with pytest.raises(ValueError, match="fill_rule must be None or one of 'evenodd'"):
        Shape(UNIT, [0, 4], [0, 1], fill_rule="odd")
    with pytest.raises(ValueError, match="frame is only meaningful for 3D"):
        Shape(UNIT, [0, 4], [0, 1], frame=Frame.from_plane((0, 0, 1)))


def test_constructor_copies_its_input() -> None:
    coords = np.array(UNIT, dtype=float)
    shape = Shape(coords, [0, 4], [0, 1])
    coords *= 10
    assert shape.area == 1.0


def test_views_are_normalized_rfc7946() -> None:
    clockwise_closed = [*UNIT[::-1], UNIT[-1]]
    shape = geom.shape(polygon(clockwise_closed))
    (shell,) = shape.polygons[0]
    assert len(shell) == 4  # the closing vertex is gone
    assert signed_area(shell) == 1.0  # and the shell is counter-clockwise now
    assert shape.vertex_count == 4


def test_square_with_hole() -> None:
    shape = geom.shape(polygon(BIG, HOLE_CCW))  # the hole given counter-clockwise
    assert shape.area == 12.0
    assert len(shape) == 1
    shell, hole = shape.polygons[0]
    assert signed_area(shell) == 16.0
    assert signed_area(hole) == -4.0
    assert shape.ring_offsets.tolist() == [0, 4, 8]
    assert shape.polygon_offsets.tolist() == [0, 2]


def test_overlapping_parts_are_unioned_under_polygon_structure() -> None:
    right = [[x + 0.5, y] for x, y in UNIT]
    shape = geom.shape({"type": "MultiPolygon", "coordinates": [[UNIT], [right]]})
    assert shape.area == 1.5
    assert len(shape) == 1


@pytest.mark.parametrize(
    ("fill_rule", "rings", "area"),
    [
        ("evenodd", [BOWTIE], 2.0),
        ("nonzero", [BOWTIE], 2.0),
        ("evenodd", [BIG, BIG], 0.0),  # twice around: even
        ("nonzero", [BIG, BIG], 16.0),
        ("nonzero", [BIG, HOLE_CCW], 16.0),  # both CCW: winding 2 inside the small one
        ("nonzero", [BIG, HOLE], 12.0),  # opposite: winding 0 inside the small one
        ("evenodd", [BIG, HOLE_CCW], 12.0),
        ("evenodd", [BIG, HOLE], 12.0),
        ("positive", [UNIT], 1.0),
        ("positive", [UNIT[::-1]], 0.0),  # clockwise: winding -1
        ("negative", [UNIT[::-1]], 1.0),
        ("negative", [UNIT], 0.0),
    ],
)
def test_fill_rules(fill_rule: str, rings: list[list[list[float]]], area: float) -> None:
    shape = geom.shape(polygon(*rings), fill_rule=fill_rule)
    assert shape.fill_rule == fill_rule
    assert shape.area == area
    assert shape.is_empty is (area == 0.0)


def test_bounds() -> None:
    assert geom.shape(polygon(BIG, HOLE)).bounds == (0.0, 0.0, 4.0, 4.0)
    square_3d = [[x, y, 2.0] for x, y in UNIT]
    assert geom.shape(polygon(square_3d)).bounds == (0.0, 0.0, 2.0, 1.0, 1.0, 2.0)
    empty = geom.shape({"type": "MultiPolygon", "coordinates": []})
    assert len(empty.bounds) == 4
    assert all(math.isnan(v) for v in empty.bounds)


def test_empty_shape() -> None:
    empty = geom.shape({"type": "MultiPolygon", "coordinates": []})
    assert empty.is_empty
    assert empty.area == 0.0
    assert len(empty) == 0
    assert not empty
    assert empty.polygons == []
    assert empty.vertex_count == 0
    assert empty.__geo_interface__ == {"type": "MultiPolygon", "coordinates": []}
    assert empty.to_shapely().is_empty
    assert repr(empty) == "<Shape 2D: 0 polygons, 0 holes, 0 vertices, area 0>"


def test_polygons_and_iteration() -> None:
    far = [[x + 10, y] for x, y in UNIT]
    shape = geom.shape({"type": "MultiPolygon", "coordinates": [[BIG, HOLE], [far]]})
    polygons = shape.polygons
    assert [len(p) for p in sorted(polygons, key=len)] == [1, 2]
    assert [[r.tolist() for r in p] for p in shape] == [[r.tolist() for r in p] for p in polygons]
    for p in polygons:
        for ring in p:
            assert ring.dtype == np.float64
            assert ring.shape[1] == 2
            assert not ring.flags.writeable
    assert len(shape) == 2


def test_arrays_are_read_only() -> None:
    shape = geom.shape(polygon(UNIT))
    for array in (shape.coords, shape.ring_offsets, shape.polygon_offsets):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 0


def test_geo_interface_is_a_closed_rfc7946_multipolygon() -> None:
    shape = geom.shape(polygon(BIG[::-1], HOLE))
    interface = shape.__geo_interface__
    assert interface["type"] == "MultiPolygon"
    (rings,) = interface["coordinates"]
    assert len(rings) == 2
    for ring in rings:
        assert ring[0] == ring[-1]
    assert signed_area(np.array(rings[0][:-1])) > 0
    assert signed_area(np.array(rings[1][:-1])) < 0
    # shapely reads it back as the same region
    assert shapely.geometry.shape(shape).area == 12.0


def test_to_geojson_precision() -> None:
    third = [[0, 0], [1 / 3, 0], [1 / 3, 1 / 3], [0, 1 / 3]]
    out = geom.shape(polygon(third)).to_geojson(precision=3)
    values = {v for ring in out["coordinates"][0] for point in ring for v in point}
    assert values <= {0.0, 0.333}


def test_to_shapely() -> None:
    shape = geom.shape(polygon(BIG, HOLE))
    geometry = shape.to_shapely()
    assert isinstance(geometry, shapely.MultiPolygon)
    assert geometry.is_valid
    assert geometry.area == 12.0
    square_3d = geom.shape(polygon([[x, y, 5.0] for x, y in UNIT])).to_shapely()
    assert square_3d.has_z
    assert set(shapely.get_coordinates(square_3d, include_z=True)[:, 2]) == {5.0}


def test_repr() -> None:
    assert repr(geom.shape(polygon(UNIT))) == "<Shape 2D: 1 polygon, 0 holes, 4 vertices, area 1>"
    assert repr(geom.shape(polygon(BIG, HOLE))) == (
        "<Shape 2D: 1 polygon, 1 hole, 8 vertices, area 12>"
    )
    square_3d = geom.shape(polygon([[x, y, 1.0] for x, y in UNIT]))
    assert repr(square_3d) == "<Shape 3D: 1 polygon, 0 holes, 4 vertices, area 1>"


def test_3d_shape_area_is_measured_in_its_plane() -> None:
    frame = Frame.from_plane((1, 1, 1), (0, 0, 3))
    ring = frame.lift(np.array(BIG, dtype=float))
    shape = geom.shape(polygon(ring.tolist()))
    assert shape.dimension == 3
    assert shape.area == pytest.approx(16.0, rel=1e-12)
    assert shape.polygons[0][0].shape == (4, 3)


def test_results_carry_grid_unit_and_no_fill_rule() -> None:
    raw = geom.shape(polygon(BOWTIE), fill_rule="evenodd")
    result = geom.union(raw, polygon(UNIT))
    assert result.fill_rule is None
    assert result.grid_unit is not None
    assert 0 < result.grid_unit < 1e-9


def test_area_of_huge_coordinates_does_not_overflow_to_nan() -> None:
    triangle = [[-1.7e308, 0], [1.7e308, 0], [1.7e308, 1.7e308]]  # the width overflows
    assert geom.shape(polygon(triangle)).area == math.inf
    big = [[-1e200, -1e200], [1e200, -1e200], [1e200, 1e200], [-1e200, 1e200]]
    assert geom.shape(polygon(big)).area == math.inf


def test_pickle_round_trip() -> None:
    result = geom.union(polygon(BIG, HOLE), polygon([[x + 3, y] for x, y in UNIT]))
    copy = pickle.loads(pickle.dumps(result))
    assert copy.area == result.area
    assert copy.to_geojson() == result.to_geojson()
    assert copy.grid_unit == result.grid_unit


def test_frame_of_a_3d_input_is_fitted_on_first_use() -> None:
    square = geom.shape(polygon([[x, y, 3.0] for x, y in UNIT]))
    assert square.frame is not None
    assert square.frame.origin.tolist() == [0.0, 0.0, 3.0]
    assert geom.shape(polygon(UNIT)).frame is None
    bent = [[x, y, 0.0] for x, y in UNIT]
    bent[2][2] = 1.0
    with pytest.raises(geom.InvalidGeometryError, match="not coplanar"):
        _ = geom.shape(polygon(bent)).frame


def test_empty_3d_shape_stays_3d() -> None:
    empty = Shape(np.empty((0, 3)), [0], [0])
    assert empty.dimension == 3
    assert empty.is_empty
    assert empty.coords.shape == (0, 3)
    assert len(empty.bounds) == 6


def unaligned(values: Any) -> np.ndarray:
    """``values`` as float64 in a buffer one byte off alignment (as unpickling can leave it)."""
    data = np.asarray(values, dtype=np.float64)
    buffer = bytearray(data.nbytes + 1)
    array = np.frombuffer(buffer, dtype=np.float64, count=data.size, offset=1)
    array[:] = data.ravel()
    return array.reshape(data.shape)


def test_unaligned_buffers_reach_the_kernel() -> None:
    from geom.core import kernel

    coords = unaligned(BIG)
    assert not coords.flags["ALIGNED"]
    square = (coords, np.array([0, 4]), np.array([0, 1]))
    moved = (np.asarray(BIG, dtype=float) + 2, np.array([0, 4]), np.array([0, 1]))
    assert kernel.boolean("intersection", square, moved, None, None, None).coords.tolist() == [
        [2.0, 2.0],
        [4.0, 2.0],
        [4.0, 4.0],
        [2.0, 4.0],
    ]
    assert kernel.union_all([square], [None], None).coords.tolist() == BIG
    assert kernel.validate(square, False, False, None).problems == []
    shape = Shape(unaligned(BIG), [0, 4], [0, 1])
    assert geom.union(shape, pickle.loads(pickle.dumps(shape))).area == 16.0
