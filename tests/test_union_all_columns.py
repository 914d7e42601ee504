"""``geom.union_all`` on a column of shapely geometries, read at once
(``geom/core/columns.py``): the same answer, coordinate for coordinate, as one operand
per feature, and the same errors and warnings, naming the feature, where the column
cannot be read at once or the kernel drops a ring.
"""

from __future__ import annotations

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

import geom  # noqa: E402
from benchmarks import layers  # noqa: E402
from geom.core import columns  # noqa: E402


def _same(a: geom.Shape, b: geom.Shape) -> bool:
    return (
        np.array_equal(a.coords, b.coords)
        and np.array_equal(a.ring_offsets, b.ring_offsets)
        and np.array_equal(a.polygon_offsets, b.polygon_offsets)
    )


@pytest.mark.parametrize("make", [layers.parcels, layers.districts])
def test_a_column_gives_what_one_operand_per_feature_gives(make: object) -> None:
    features = make(300).shapely()  # type: ignore[operator]
    one_by_one = geom.union_all([geom.shape(g) for g in features])
    assert columns.shapely_column(features) is not None
    for given in (features, list(features), tuple(features)):
        out = geom.union_all(given)
        assert _same(out, one_by_one)
        assert not len(geom.validate(out))
        assert shapely.is_valid(shapely.geometry.shape(out.__geo_interface__))


def test_a_geoseries_is_read_at_once() -> None:
    geopandas = pytest.importorskip("geopandas")
    features = layers.parcels(100).shapely()
    series = geopandas.GeoSeries(features)
    assert columns.shapely_column(series) is not None
    assert _same(geom.union_all(series), geom.union_all([geom.shape(g) for g in features]))
    frame = geopandas.GeoDataFrame({"k": np.arange(len(features))}, geometry=features)
    assert _same(geom.union_all(frame), geom.union_all(series))


def test_overlapping_features_and_empty_ones() -> None:
    boxes = [
        shapely.box(0, 0, 2, 2),
        shapely.Polygon(),
        shapely.MultiPolygon([shapely.box(1, 1, 3, 3), shapely.box(5, 5, 6, 6)]),
        shapely.box(0.5, 0.5, 1.5, 1.5).difference(shapely.box(0.9, 0.9, 1.1, 1.1)),
    ]
    out = geom.union_all(np.array(boxes, dtype=object))
    assert out.area == pytest.approx(4 + 4 - 1 + 1)
    assert _same(out, geom.union_all([geom.shape(b) for b in boxes]))


@pytest.mark.parametrize(
    "column",
    [
        [shapely.box(0, 0, 1, 1), None],
        [shapely.box(0, 0, 1, 1), {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}],
        [shapely.box(0, 0, 1, 1), shapely.Point(0, 0)],
        [shapely.Polygon([(0, 0, 1), (1, 0, 1), (1, 1, 1)])],
        [shapely.Polygon([(0, 0), (1, 0), (1, float("inf"))])],
        [],
    ],
)
def test_columns_the_fast_reading_leaves_to_the_general_path(column: list[object]) -> None:
    assert columns.shapely_column(column) is None
    assert columns.shapely_column(np.array(column, dtype=object)) is None


def test_errors_name_the_feature() -> None:
    column = np.array([shapely.box(0, 0, 1, 1), shapely.Point(0, 0)], dtype=object)
    with pytest.raises(geom.GeoJSONError) as caught:
        geom.union_all(column)
    assert caught.value.operand == 1
    flat = shapely.Polygon([(0, 0), (1, 0), (2, 0)])  # bounds nothing: dropped
    column = np.array([shapely.box(0, 0, 1, 1), shapely.box(5, 5, 6, 6), flat], dtype=object)
    with pytest.warns(geom.DegenerateGeometryWarning, match=r"shapes\[2\]"):
        out = geom.union_all(column)
    assert out.area == 2.0
    with pytest.raises(geom.InvalidGeometryError) as raised:
        geom.union_all(column, on_degenerate="raise")
    assert raised.value.operand == 2


def test_a_fill_rule_reads_each_feature_under_it() -> None:
    # under a fill rule each operand is resolved alone: the column is not merged first
    bowtie = shapely.Polygon([(0, 0), (2, 2), (2, 0), (0, 2)])
    a = geom.union_all(np.array([bowtie, bowtie], dtype=object), fill_rule="evenodd")
    b = geom.union_all([geom.shape(bowtie, fill_rule="evenodd")] * 2)
    assert _same(a, b)
