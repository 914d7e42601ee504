"""geom.overlay and geom.dissolve on GeoDataFrames, against geopandas' own (GEOS).

The frames must match geopandas' column for column (names, order, dtypes, values,
index) and row for row, with each geometry's area within 1e-12 of GEOS's (relative
to the layer's extent) and its symmetric difference with GEOS's negligible; every
output geometry passes geom's validator and shapely's ``is_valid``. Layers: the
parcels and flood fixtures (shared edges, holes, islands in holes) and random
overlapping rectangles and triangles (pieces crossing, features overlapping within
one layer).
"""

from __future__ import annotations

import random
import warnings
from typing import Any

import numpy as np
import pytest

import geom
from tests import layers

geopandas = pytest.importorskip("geopandas")
pd = pytest.importorskip("pandas")
shapely = pytest.importorskip("shapely")
from shapely.geometry import Polygon, box  # noqa: E402

HOWS = ("intersection", "union", "identity", "symmetric_difference", "difference")


def parcels(count: int = 300) -> Any:
    """The first ``count`` parcels (rows of 60) of the fixture layer."""
    features = layers.parcels()["features"][:count]
    return geopandas.GeoDataFrame.from_features(features)


def flood() -> Any:
    return geopandas.GeoDataFrame.from_features(layers.flood()["features"])


def scattered(seed: int, count: int, name: str) -> Any:
    """Rectangles and triangles on a 20 x 20 field, overlapping one another."""
    rng = random.Random(seed)
    shapes, values = [], []
    for k in range(count):
        x, y = rng.uniform(0, 16), rng.uniform(0, 16)
        w, h = rng.uniform(0.5, 4), rng.uniform(0.5, 4)
        if k % 3:
            shapes.append(box(x, y, x + w, y + h))
        else:
            shapes.append(Polygon([(x, y), (x + w, y), (x + w / 3, y + h)]))
        values.append(rng.randrange(5))
    return geopandas.GeoDataFrame(
        {"name": [f"{name}{k}" for k in range(count)], "value": values, "kind": name},
        geometry=shapes,
    )


def assert_valid(geometries: Any) -> None:
    for geometry in geometries:
        assert shapely.is_valid(geometry), shapely.is_valid_reason(geometry)
        assert geom.validate(geometry) == [], geometry.wkt[:200]


def assert_same_frames(ours: Any, theirs: Any) -> None:
    """Same columns, dtypes, index, attribute values; geometries equal in area."""
    assert list(ours.columns) == list(theirs.columns)
    assert ours.geometry.name == theirs.geometry.name
    pd.testing.assert_index_equal(ours.index, theirs.index)
    name = theirs.geometry.name
    pd.testing.assert_frame_equal(ours.drop(columns=name), theirs.drop(columns=name))
    assert ours.crs == theirs.crs
    if len(theirs):
        x0, y0, x1, y1 = theirs.total_bounds
        scale = (x1 - x0) * (y1 - y0)
        area_ours, area_theirs = ours.area.to_numpy(), theirs.area.to_numpy()
        assert np.abs(area_ours - area_theirs).max() <= 1e-12 * scale
        apart = shapely.symmetric_difference(ours.geometry.values, theirs.geometry.values)
        assert shapely.area(apart).max() <= 1e-12 * scale
    assert ours.geom_type.isin(["Polygon", "MultiPolygon"]).all()
    assert_valid(ours.geometry)


def geopandas_overlay(df1: Any, df2: Any, how: str) -> Any:
    """geopandas' answer; it warns when it drops the lines of features that only touch."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="`keep_geom_type=True` in overlay")
        return geopandas.overlay(df1, df2, how=how)


@pytest.mark.parametrize("how", HOWS)
def test_overlay_scattered_layers_as_geopandas(how: str) -> None:
    left, right = scattered(1, 40, "a"), scattered(2, 30, "b")
    assert_same_frames(geom.overlay(left, right, how=how), geopandas_overlay(left, right, how))


@pytest.mark.parametrize("how", HOWS)
def test_overlay_parcels_with_flood_zones_as_geopandas(how: str) -> None:
    left, right = parcels(), flood()
    ours = geom.overlay(left, right, how=how)
    assert_same_frames(ours, geopandas_overlay(left, right, how))


def test_overlay_keeps_the_crs_and_a_named_index_is_replaced() -> None:
    left = scattered(3, 12, "a").set_crs("EPSG:3857")
    left.index = [f"r{k}" for k in range(len(left))]
    right = scattered(4, 12, "b").set_crs("EPSG:3857")
    for how in HOWS:
        ours = geom.overlay(left, right, how=how)
        assert_same_frames(ours, geopandas_overlay(left, right, how))


def test_overlay_and_dissolve_with_other_geometry_column_names() -> None:
    left = scattered(13, 10, "a").rename_geometry("geom")
    right = scattered(14, 10, "b").rename_geometry("shape")
    for how in HOWS:  # geopandas names the result's column "geometry", but for difference
        assert_same_frames(geom.overlay(left, right, how=how), geopandas_overlay(left, right, how))
    assert_same_frames(geom.dissolve(left, by="value"), left.dissolve(by="value"))


def test_overlay_of_layers_that_do_not_meet_is_empty_with_the_columns() -> None:
    left, right = scattered(5, 5, "a"), scattered(6, 5, "b")
    right = right.set_geometry(right.translate(100, 100))
    for how in ("intersection", "union", "difference", "identity"):
        ours = geom.overlay(left, right, how=how)
        theirs = geopandas_overlay(left, right, how)
        assert list(ours.columns) == list(theirs.columns)
        assert len(ours) == len(theirs)
        assert ours.area.sum() == pytest.approx(theirs.area.sum(), rel=1e-12)


def test_overlay_xor_is_symmetric_difference_and_bad_options_are_refused() -> None:
    left, right = scattered(7, 10, "a"), scattered(8, 10, "b")
    xor = geom.overlay(left, right, how="xor")
    assert_same_frames(xor, geopandas_overlay(left, right, "symmetric_difference"))
    with pytest.raises(ValueError, match="how must be one of"):
        geom.overlay(left, right, how="mosaic")
    with pytest.raises(ValueError, match="keep_geom_type=False"):
        geom.overlay(left, right, keep_geom_type=False)
    with pytest.raises(TypeError, match=r"df2 must be a geopandas\.GeoDataFrame"):
        geom.overlay(left, right.geometry)


def test_overlay_reads_invalid_rings_as_make_valid_does_or_refuses_them() -> None:
    bowtie = Polygon([(0, 0), (2, 2), (2, 0), (0, 2)])
    left = geopandas.GeoDataFrame({"v": [1]}, geometry=[bowtie])
    right = geopandas.GeoDataFrame({"w": [2]}, geometry=[box(0, 0, 1, 2)])
    ours = geom.overlay(left, right, how="intersection")
    theirs = geopandas_overlay(left, right, "intersection")
    assert_same_frames(ours, theirs)
    with pytest.raises(ValueError, match="make_valid=False with 1 invalid geometries in df1"):
        geom.overlay(left, right, make_valid=False)


def test_overlay_refuses_lines_naming_the_row() -> None:
    left = geopandas.GeoDataFrame(geometry=[box(0, 0, 1, 1), shapely.LineString([(0, 0), (1, 1)])])
    with pytest.raises(geom.GeoJSONError, match="df1 row 1: LineString is not polygonal"):
        geom.overlay(left, left)


@pytest.mark.parametrize(
    ("by", "aggfunc"),
    [
        (None, "first"),
        ("value", "first"),
        ("kind", "sum"),
        (["kind", "value"], "count"),
        ("value", {"name": "max", "kind": "min"}),
        ("value", "list"),
    ],
)
def test_dissolve_as_geopandas(by: Any, aggfunc: Any) -> None:
    df = pd.concat([scattered(9, 30, "a"), scattered(10, 20, "b")], ignore_index=True)
    ours = geom.dissolve(df, by=by, aggfunc=aggfunc)
    theirs = df.dissolve(by=by, aggfunc=list if aggfunc == "list" else aggfunc)
    assert_same_frames(ours, theirs)


def test_dissolve_the_parcels_by_zone_as_geopandas() -> None:
    df = parcels(600)
    for options in ({"by": "zone"}, {"by": "block", "aggfunc": "mean", "numeric_only": True}):
        ours = geom.dissolve(df, **options)
        theirs = df.dissolve(**options)
        assert_same_frames(ours, theirs)
        # shared edges dissolved: the zones are few polygons, not the parcels' outlines
        assert max(len(g.geoms) if g.geom_type == "MultiPolygon" else 1 for g in ours.geometry) < 60


def test_dissolve_options_as_geopandas() -> None:
    df = scattered(11, 25, "a")
    df.loc[3, "value"] = None  # a missing key: dropped with dropna=True, a group otherwise
    for options in (
        {"by": "value", "as_index": False},
        {"by": "value", "dropna": False},
        {"by": "value", "sort": False},
    ):
        assert_same_frames(geom.dissolve(df, **options), df.dissolve(**options))
    indexed = df.set_index("value")
    assert_same_frames(geom.dissolve(indexed, level=0), indexed.dissolve(level=0))


def test_union_all_takes_a_geoseries_a_shapely_array_and_a_frame() -> None:
    df = scattered(12, 20, "a")
    expected = shapely.union_all(df.geometry.values).area
    for shapes in (df.geometry, df.geometry.values, np.asarray(df.geometry.values), df):
        assert geom.union_all(shapes).area == pytest.approx(expected, rel=1e-12)
