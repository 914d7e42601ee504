"""``precision=N``: computed on the grid 10^-N, valid as written, area of what is written.

Every door: :meth:`geom.Shape.to_geojson` / :meth:`geom.Shape.at_precision`,
:func:`geom.io.to_geojson` (3D only; for 2D it names the Shape call), the layer
writer of the CLI (``--precision``) and the single-result features of the CLI and the
service. The written GeoJSON is read back with shapely, independently of geom: it
must be valid, and its area must be the ``area`` reported.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import shapely
from click.testing import CliRunner

import geom
from benchmarks import checks
from geom import layer
from geom.cli import cli
from geom.io import to_geojson
from tests.common import polygon

PARCELS = Path(__file__).parent / "fixtures" / "parcels.geojson"


def written(geometry: dict[str, Any]) -> Any:
    """The written GeoJSON as shapely reads it (JSON text round trip)."""
    return shapely.geometry.shape(json.loads(json.dumps(geometry, default=_listed)))


def _listed(value: Any) -> Any:
    return value.tolist()


def short_fraction(geometry: Any, precision: int) -> float:
    """The share of written coordinates that have at most ``precision`` decimals."""
    coords = shapely.get_coordinates(geometry)
    return float(np.mean(np.round(coords, precision) == coords)) if len(coords) else 1.0


@pytest.fixture(scope="module")
def regions() -> list[layer.Feature]:
    """The parcels dissolved by block: 30 regions with shared boundaries and holes."""
    features, _ = layer.normalized(layer.read_features(json.loads(PARCELS.read_text())["features"]))
    return layer.dissolve(features, "block")


@pytest.mark.parametrize("precision", [2, 3])
def test_dissolved_regions_are_valid_as_written(
    regions: list[layer.Feature], precision: int
) -> None:
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always", geom.DegenerateGeometryWarning)
        for feature in regions:
            out = layer.feature_geojson(feature, precision)
            shape = written(out["geometry"])
            assert shapely.is_valid(shape), shapely.is_valid_reason(shape)
            assert geom.validate(out["geometry"], rfc7946=True) == []
            snapped = feature.region.at_precision(precision)
            assert snapped.area == pytest.approx(shape.area, rel=1e-12, abs=1e-18)
            assert short_fraction(shape, precision) >= 0.99


def test_rounding_after_the_fact_would_be_invalid(regions: list[layer.Feature]) -> None:
    """The regions at precision 3 rounded coordinate by coordinate (what the writers
    did before) break somewhere: the test above has something to prove."""
    broken = 0
    for feature in regions:
        region = feature.region
        coords = np.round(region.coords, 3)
        rounded = to_geojson(coords, region.ring_offsets, region.polygon_offsets)
        broken += not shapely.is_valid(shapely.geometry.shape(rounded))
    assert broken > 0


def test_to_geojson_computes_on_the_decimal_grid() -> None:
    """Two squares 0.0006 apart: rounded after the fact they would share an edge; on the grid
    0.01 they are one polygon, and the area is the written one."""
    a = geom.shape(
        {
            "type": "MultiPolygon",
            "coordinates": [
                [[[0, 0], [1.004, 0], [1.004, 1], [0, 1]]],
                [[[1.0046, 0], [2, 0], [2, 1], [1.0046, 1]]],
            ],
        }
    )
    out = a.to_geojson(precision=2)
    shape = written(out)
    assert shapely.is_valid(shape)
    assert len(out["coordinates"]) == 1
    assert a.at_precision(2).area == pytest.approx(shape.area, rel=1e-15) == 2.0
    flat = a.at_precision(2)
    # what is written is the snapped shape's own coordinates
    assert to_geojson(flat.coords, flat.ring_offsets, flat.polygon_offsets) == out


def test_a_collapsing_ring_warns() -> None:
    thin = geom.shape(
        {
            "type": "MultiPolygon",
            "coordinates": [[[[0, 0], [1, 0], [1, 1], [0, 1]]], [[[3, 0], [3.004, 0], [3, 2]]]],
        }
    )
    with pytest.warns(geom.DegenerateGeometryWarning, match="polygon 1, ring 0"):
        out = thin.to_geojson(precision=2)
    assert len(out["coordinates"]) == 1


def test_cli_precision_is_valid_and_states_the_written_area(tmp_path: Path) -> None:
    a = tmp_path / "a.geojson"
    b = tmp_path / "b.geojson"
    a.write_text(json.dumps(polygon([[0, 0], [1.004, 0], [1.004, 1], [0, 1]])))
    b.write_text(json.dumps(polygon([[1.0046, 0], [2, 0], [2, 1.0004], [1.0046, 1]])))
    result = CliRunner().invoke(cli, ["union", str(a), str(b), "--precision", "2"])
    assert result.exit_code == 0, result.output
    feature = json.loads(result.stdout)
    shape = written(feature["geometry"])
    assert shapely.is_valid(shape)
    assert feature["properties"]["area"] == pytest.approx(shape.area, rel=1e-15) == 2.0
    assert feature["properties"]["vertices"] == len(shapely.get_coordinates(shape)) - 1


def test_cli_dissolve_precision_is_valid(tmp_path: Path) -> None:
    out = tmp_path / "out.geojson"
    result = CliRunner().invoke(
        cli, ["dissolve", str(PARCELS), "--by", "block", "--precision", "3", "-o", str(out)]
    )
    assert result.exit_code == 0, result.output
    features = json.loads(out.read_text())["features"]
    assert len(features) == 30
    for feature in features:
        shape = written(feature["geometry"])
        assert shapely.is_valid(shape), shapely.is_valid_reason(shape)


def test_raw_kernel_output_of_a_precision_shape_is_valid(regions: list[layer.Feature]) -> None:
    with pytest.warns(geom.DegenerateGeometryWarning):  # courtyards of 0.001 degrees collapse
        snapped = [feature.region.at_precision(3) for feature in regions[:5]]
    for shape in snapped:
        assert checks.problems(shape) == []
