"""The CLI on files other than GeoJSON (geom[formats]: Shapefile, GeoPackage,
FlatGeobuf, GeoParquet), and the ``crs`` member kept from input to output."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

import geom
from geom import formats
from geom.cli import cli

pytest.importorskip("pyogrio")
pytest.importorskip("pyarrow")

FIXTURES = Path(__file__).parent / "fixtures"
SQUARES = str(FIXTURES / "cli" / "squares.geojson")
BARS = str(FIXTURES / "cli" / "bars.geojson")
SUFFIXES = [".gpkg", ".fgb", ".shp", ".parquet"]
SWISS = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::2056"}}


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def collection(text: str) -> dict[str, Any]:
    out = json.loads(text)
    assert out["type"] == "FeatureCollection"
    return dict(out)


def areas(layer: dict[str, Any]) -> list[float]:
    return [geom.shape(f["geometry"]).area for f in layer["features"]]


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_a_layer_goes_through_every_format(runner: CliRunner, tmp_path: Path, suffix: str) -> None:
    """GeoJSON -> format -> GeoJSON keeps the features, their order, properties and areas."""
    target = tmp_path / f"each{suffix}"
    result = runner.invoke(cli, ["difference", SQUARES, BARS, "--each", "-o", str(target)])
    assert result.exit_code == 0, result.output
    assert target.exists()
    expected = collection(runner.invoke(cli, ["difference", SQUARES, BARS, "--each"]).stdout)
    back = collection(runner.invoke(cli, ["validate", str(target), "--fix"]).stdout)
    assert [f["properties"]["name"] for f in back["features"]] == ["s0", "s1", "s2"]
    assert areas(back) == areas(expected) == [2.0, 3.0, 1.0]
    assert "crs" not in back  # WGS 84 longitude/latitude, RFC 7946's own: no member
    # and as an operand, one shape like any other input
    union = runner.invoke(cli, ["union", str(target), BARS])
    assert union.exit_code == 0, union.output
    assert json.loads(union.stdout)["properties"]["area"] == pytest.approx(
        geom.union(geom.shape(Path(SQUARES).read_text()), Path(BARS)).area
    )


@pytest.mark.parametrize("suffix", [".gpkg", ".parquet"])
def test_a_projected_crs_is_kept_with_a_warning(
    runner: CliRunner, tmp_path: Path, suffix: str
) -> None:
    layer = json.loads(Path(SQUARES).read_text())
    layer["crs"] = SWISS
    source = tmp_path / "swiss.geojson"
    source.write_text(json.dumps(layer))
    result = runner.invoke(cli, ["dissolve", str(source)])
    assert result.exit_code == 0
    assert collection(result.stdout)["crs"] == SWISS
    assert f"geom: warning: {source}: crs urn:ogc:def:crs:EPSG::2056 kept in the output" in (
        result.stderr
    )
    assert "not RFC 7946 GeoJSON" in result.stderr
    target = tmp_path / f"swiss{suffix}"
    assert runner.invoke(cli, ["dissolve", str(source), "-o", str(target)]).exit_code == 0
    assert formats.read_layer(target)[0]["crs"] == SWISS
    validated = runner.invoke(cli, ["validate", str(source), "--rfc7946"])
    assert "RFC 7946 GeoJSON is WGS 84 longitude/latitude, without a crs member" in (
        validated.stderr
    )


def test_a_crs_with_nowhere_to_go_is_a_warning(runner: CliRunner, tmp_path: Path) -> None:
    layer = json.loads(Path(SQUARES).read_text())
    layer["crs"] = SWISS
    source = tmp_path / "swiss.geojson"
    source.write_text(json.dumps(layer))
    result = runner.invoke(cli, ["difference", str(source), BARS, "--each", "--ndjson"])
    assert result.exit_code == 0
    assert "crs urn:ogc:def:crs:EPSG::2056 not written: a Feature or a stream" in result.stderr


def test_a_stream_form_into_a_format_file_is_bad_input(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(cli, ["dissolve", SQUARES, "--seq", "-o", str(tmp_path / "x.gpkg")])
    assert result.exit_code == 2
    assert "--seq writes GeoJSON, not GPKG" in result.stderr


def test_a_missing_or_broken_format_file_is_one_line(runner: CliRunner, tmp_path: Path) -> None:
    missing = tmp_path / "missing.gpkg"
    result = runner.invoke(cli, ["info", str(missing)])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: cannot read {missing}:")
    broken = tmp_path / "broken.fgb"
    broken.write_bytes(b"not a flatgeobuf")
    result = runner.invoke(cli, ["info", str(broken)])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: cannot read {broken}:")
    assert result.stderr.count("\n") == 1


def test_geom_read_takes_every_format(tmp_path: Path) -> None:
    squares = geom.read(SQUARES)
    for suffix in SUFFIXES:
        target = tmp_path / f"squares{suffix}"
        features = json.loads(Path(SQUARES).read_text())["features"]
        formats.write_layer(target, features)
        read = geom.read(target)
        assert read.area == squares.area == 8.0
        assert geom.xor(read, squares).is_empty
