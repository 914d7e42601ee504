"""geom.layer: reading features, each, dissolve and overlay, against shapely (GEOS).

The overlay oracle is geopandas' definition computed pair by pair with shapely,
without any index: what the spatial index skips must not matter.
"""

from __future__ import annotations

import doctest
import importlib
import json
from pathlib import Path
from typing import Any

import pytest
import shapely
from shapely.geometry import shape as shapely_shape

import geom
from benchmarks import checks
from geom import layer
from geom.aggregate import Aggregation
from geom.errors import GeoJSONError, InvalidGeometryError

FIXTURES = Path(__file__).parent / "fixtures"


def load(name: str) -> dict[str, Any]:
    return json.loads((FIXTURES / name).read_text())


@pytest.fixture(scope="module")
def sides() -> tuple[list[layer.Feature], list[layer.Feature], list[Any], list[Any]]:
    """The first 400 parcels and the flood zones, as layers and as shapely geometries."""
    parcels = load("parcels.geojson")
    parcels["features"] = parcels["features"][:400]
    flood = load("flood.geojson")
    left, _ = layer.normalized(layer.read_features([parcels]))
    right, _ = layer.normalized(layer.read_features([flood]))
    left_shapely = [shapely_shape(f["geometry"]) for f in parcels["features"]]
    right_shapely = [shapely_shape(f["geometry"]) for f in flood["features"]]
    return left, right, left_shapely, right_shapely


def oracle(
    how: str, left: list[Any], right: list[Any]
) -> list[tuple[str, int | None, int | None, float]]:
    """(kind, left index, right index, area) of every piece geopandas would make."""
    pieces: list[tuple[str, int | None, int | None, float]] = []
    if how in ("intersection", "union", "identity"):
        for i, a in enumerate(left):
            for j, b in enumerate(right):
                area = a.intersection(b).area
                if area > 0:
                    pieces.append(("both", i, j, area))
    right_union, left_union = shapely.union_all(right), shapely.union_all(left)
    if how in ("union", "identity", "difference", "xor"):
        for i, a in enumerate(left):
            area = a.difference(right_union).area
            if area > 0:
                pieces.append(("left", i, None, area))
    if how in ("union", "xor"):
        for j, b in enumerate(right):
            area = b.difference(left_union).area
            if area > 0:
                pieces.append(("right", None, j, area))
    return pieces


@pytest.mark.parametrize("how", layer.OVERLAY_HOWS)
def test_overlay_matches_geopandas_semantics(how: str, sides: Any) -> None:
    left, right, left_shapely, right_shapely = sides
    results = layer.overlay(left, right, how)
    expected = oracle(how, left_shapely, right_shapely)
    assert len(results) == len(expected)
    right_union, left_union = shapely.union_all(right_shapely), shapely.union_all(left_shapely)
    for result, (kind, i, j, area) in zip(results, expected, strict=True):
        assert result.shape is not None
        assert result.shape.area == pytest.approx(area, rel=1e-9)
        if kind == "both":
            region = left_shapely[i].intersection(right_shapely[j])
        elif kind == "left":
            region = left_shapely[i].difference(right_union)
        else:
            region = right_shapely[j].difference(left_union)
        assert checks.region_errors(result.shape, region, 1e-9 * area) == []
        properties = result.properties or {}
        if how == "difference":
            assert properties == left[i].properties
            continue
        # parcels and flood zones both have "zone": suffixed; the rest as is
        assert properties["parcel_id"] == (
            left[i].properties["parcel_id"] if i is not None else None
        )
        assert properties["zone_1"] == (left[i].properties["zone"] if i is not None else None)
        assert properties["zone_2"] == (right[j].properties["zone"] if j is not None else None)
        assert properties["risk"] == (right[j].properties["risk"] if j is not None else None)
        assert "zone" not in properties
    assert [r.index for r in results] == list(range(len(results)))


def test_overlay_options() -> None:
    left, _ = layer.normalized(layer.read_features([load("cli/squares.geojson")]))
    right, _ = layer.normalized(layer.read_features([load("cli/bars.geojson")]))
    results = layer.overlay(left, right, "symmetric_difference", suffixes=("_l", "_r"))
    assert set(results[0].properties or {}) == {"name_l", "kind", "name_r", "depth"}
    calls: list[tuple[int, int]] = []
    layer.overlay(left, right, "union", on_progress=lambda done, total: calls.append((done, total)))
    assert calls == [(3, 5), (5, 5)]  # the left features (one kernel call), then the right
    with pytest.raises(ValueError, match="how must be one of"):
        layer.overlay(left, right, "mosaic")


def test_dissolve_by_a_property(sides: Any) -> None:
    left, _, left_shapely, _ = sides
    zones = layer.dissolve(left, "zone")
    values = sorted({f.properties["zone"] for f in left if f.properties})
    firsts = {}  # geopandas' aggfunc="first": each column's first value in the group
    for f in left:
        firsts.setdefault((f.properties or {})["zone"], f.properties)
    assert [f.properties for f in zones] == [{**firsts[value], "zone": value} for value in values]
    assert [next(iter(f.properties or {})) for f in zones] == ["zone"] * len(values)
    for feature in zones:
        value = (feature.properties or {})["zone"]
        members = [
            g for f, g in zip(left, left_shapely, strict=True) if f.properties["zone"] == value
        ]
        assert feature.shape is not None
        expected = shapely.union_all(members)
        assert feature.shape.area == pytest.approx(expected.area, rel=1e-9)
        assert checks.region_errors(feature.shape, expected, 1e-9 * expected.area) == []
    everything = layer.dissolve(left)
    assert len(everything) == 1
    assert everything[0].properties == left[0].properties
    expected = shapely.union_all(left_shapely)
    assert everything[0].region.area == pytest.approx(expected.area, rel=1e-9)
    assert checks.region_errors(everything[0].region, expected, 1e-9 * expected.area) == []
    with pytest.raises(ValueError, match="no feature has the property 'zones'"):
        layer.dissolve(left, "zones")


def test_dissolve_groups_missing_values_as_null() -> None:
    features, _ = layer.normalized(layer.read_features([load("cli/invalid.geojson")]))
    features[0] = layer.Feature(0, features[0].source, {}, shape=features[0].shape)
    groups = layer.dissolve(features, "name")
    # sorted by value, the group of null last
    assert [g.properties for g in groups] == [
        {"name": "bowtie"},
        {"name": "clockwise"},
        {"name": "nothing"},
        {"name": "stray hole"},
        {"name": None},
    ]
    assert groups[2].region.is_empty  # a null geometry unions to nothing


def test_dissolve_aggregates_the_other_properties() -> None:
    def square(x: int, **properties: Any) -> dict[str, Any]:
        ring = [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]
        geometry = {"type": "Polygon", "coordinates": [ring]}
        return {"type": "Feature", "properties": properties, "geometry": geometry}

    features, _ = layer.normalized(
        layer.read_features(
            [
                square(0, zone=2, pop=None, name="a"),
                square(1, zone=1, pop=3, name="b"),
                square(2, zone=2, pop=4.5, name=None),
                square(5, zone=2, pop=1, name="c"),
            ]
        )
    )
    spec = Aggregation.parse(["list", "pop=sum"])
    assert [
        (g.properties, g.region.area, len(g.region))
        for g in layer.dissolve(features, "zone", agg=spec)
    ] == [
        ({"zone": 1, "pop": 3, "name": ["b"]}, 1.0, 1),
        ({"zone": 2, "pop": 5.5, "name": ["a", None, "c"]}, 3.0, 3),
    ]
    (everything,) = layer.dissolve(features, agg=Aggregation.parse(["count", "zone=max"]))
    assert everything.properties == {"zone": 2, "pop": 3, "name": 3}
    with pytest.raises(ValueError, match="property 'name' of the features with zone = 1: sum"):
        layer.dissolve(features, "zone", agg=Aggregation("sum"))


def test_each_selects_the_polygons_that_matter(sides: Any) -> None:
    left, right, left_shapely, right_shapely = sides
    b = geom.union_all([f.shape for f in right])
    flood = shapely.union_all(right_shapely)
    for op, reference in [
        ("intersection", shapely.intersection),
        ("difference", shapely.difference),
        ("union", shapely.union),
    ]:
        results = layer.each(op, left[:100], b)
        assert [r.properties for r in results] == [f.properties for f in left[:100]]
        assert [r.id for r in results] == list(range(100))
        for result, a in zip(results, left_shapely, strict=False):
            expected = reference(a, flood)
            assert result.region.area == pytest.approx(expected.area, rel=1e-9, abs=1e-18)
            tolerance = 1e-9 * expected.area + 1e-18
            assert checks.region_errors(result.region, expected, tolerance) == []


def test_read_features_says_which_feature() -> None:
    with pytest.raises(
        GeoJSONError, match=r"^feature 2: geometry.coordinates\[0\]\[1\]\[1\]: expected a number"
    ):
        layer.read_features([load("cli/bad_coordinate.geojson")])
    with pytest.raises(
        GeoJSONError, match=r"^feature 2: properties: must be an object or null, got array"
    ):
        layer.read_features([load("cli/bad_properties.geojson")])
    with pytest.raises(
        GeoJSONError, match=r"^feature 0: features: a FeatureCollection needs an array here"
    ):
        layer.read_features([{"type": "FeatureCollection"}])
    with pytest.raises(GeoJSONError, match=r"^feature 1: expected a GeoJSON Feature, got array"):
        layer.read_features([{"type": "Polygon", "coordinates": []}, [1, 2]])
    features = layer.read_features([load("cli/bad_not_coplanar.geojson")])
    with pytest.raises(
        InvalidGeometryError, match=r"^feature 2, polygon 0, ring 0, vertex \d .*not coplanar"
    ):
        layer.normalized(features)
    with pytest.raises(ValueError, match="not normalized"):
        _ = features[0].region


def test_streams_number_features_across_records() -> None:
    lines = (FIXTURES / "cli" / "squares.ndjson").read_text().splitlines()
    features = layer.read_features([json.loads(line) for line in lines] * 2)
    assert [f.index for f in features] == list(range(6))
    assert [f.id for f in features] == ["s0", "s1", "s2"] * 2


def test_3d_layers_keep_their_plane() -> None:
    tilted = [load("cli/tilted_a.geojson"), load("cli/tilted_b.geojson")]
    features, _ = layer.normalized(layer.read_features(tilted))
    (merged,) = layer.dissolve(features)
    assert merged.region.dimension == 3
    assert merged.region.area == pytest.approx(1.5 * 6**0.5)
    pieces = layer.overlay(features[:1], features[1:], "identity")
    assert [p.region.area for p in pieces] == pytest.approx([0.5 * 6**0.5, 0.5 * 6**0.5])
    geometry = layer.feature_geojson(pieces[0], precision=9)["geometry"]
    assert geometry["coordinates"][0][0].shape[1] == 3


@pytest.mark.parametrize(
    "name",
    [
        "geom.index",
        "geom.layer",
        "geom.commands.common",
        "geom.commands.locations",
        "geom.formats",
        "geom.commands.render",
    ],
)
def test_doctests(name: str) -> None:
    module = importlib.import_module(name)
    failures, tried = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert tried > 0
    assert failures == 0
