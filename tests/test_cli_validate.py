"""``geom validate`` and ``geom info`` (CliRunner) on the fixtures."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

import geom
from geom.cli import cli

FIXTURES = Path(__file__).parent / "fixtures"
PARCELS = str(FIXTURES / "parcels.geojson")


def fixture(name: str) -> str:
    return str(FIXTURES / "cli" / name)


INVALID = fixture("invalid.geojson")  # 0 fine, 1 bowtie, 2 stray hole, 3 clockwise, 4 null


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def test_valid_layers_print_a_summary_and_exit_0(runner: CliRunner) -> None:
    for source, count in [(PARCELS, 3000), (fixture("squares.ndjson"), 3)]:
        result = runner.invoke(cli, ["validate", source])
        assert result.exit_code == 0, result.output
        assert result.stdout == ""
        assert result.stderr == f"{source}: valid: {count} features\n"
    result = runner.invoke(cli, ["validate", fixture("frame.geojson"), "--quiet"])
    assert result.exit_code == 0, result.output
    assert result.stdout == result.stderr == ""


def _row_of_squares(path: Path, n: int) -> str:
    squares = [
        {
            "type": "Feature",
            "properties": {},
            "geometry": {
                "type": "MultiPolygon",
                "coordinates": [
                    [[[x, 0], [x + 1, 0], [x + 1, 1], [x, 1], [x, 0]]] for x in range(n)
                ],
            },
        }
    ]
    path.write_text(json.dumps({"type": "FeatureCollection", "features": squares}))
    return str(path)


def test_every_problem_is_listed_unless_limited(runner: CliRunner, tmp_path: Path) -> None:
    source = _row_of_squares(tmp_path / "row.geojson", 30)
    result = runner.invoke(cli, ["validate", source])
    assert result.exit_code == 2
    lines = result.stdout.splitlines()
    assert len(lines) == 29
    assert all("is shared with polygon" in line for line in lines)
    assert result.stderr == f"geom: error: {source}: 29 problems in 1 of 1 feature\n"
    limited = runner.invoke(cli, ["validate", source, "--max-problems", "5"])
    assert limited.exit_code == 2
    assert limited.stdout.splitlines() == [*lines[:5], f"{source}: and 24 more"]
    assert limited.stderr == result.stderr
    everything = runner.invoke(cli, ["validate", source, "--max-problems", "29"])
    assert everything.stdout == result.stdout
    bad = runner.invoke(cli, ["validate", source, "--max-problems", "-1"])
    assert bad.exit_code == 2


def test_problems_are_listed_with_feature_ring_vertex_and_reason(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["validate", INVALID])
    assert result.exit_code == 2
    lines = result.stdout.splitlines()
    assert lines
    assert all(line.startswith(f"{INVALID}: feature ") for line in lines)
    assert (
        f"{INVALID}: feature 1, polygon 0, ring 0 (geometry.coordinates[0]): ring crosses itself"
        in (result.stdout)
    )
    assert (
        f"{INVALID}: feature 2, polygon 0, ring 1, vertex 0 (geometry.coordinates[1][0]): "
        "hole lies outside its polygon's shell\n" in result.stdout
    )
    assert not any("feature 3" in line or "feature 0" in line for line in lines)  # valid OGC
    # one line on stderr: how many problems in how many features
    assert result.stderr == f"geom: error: {INVALID}: {len(lines)} problems in 2 of 5 features\n"


def test_rfc7946_winding(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["validate", INVALID, "--rfc7946"])
    assert result.exit_code == 2
    assert (
        f"{INVALID}: feature 3, polygon 0, ring 0 (geometry.coordinates[0]): "
        "shell is clockwise; RFC 7946 wants counter-clockwise shells\n" in result.stdout
    )
    assert result.stderr.endswith("in 3 of 5 features\n")


def test_report_to_a_file_and_from_stdin(runner: CliRunner, tmp_path: Path) -> None:
    target = tmp_path / "report.txt"
    result = runner.invoke(
        cli, ["validate", "-", "-o", str(target)], input=Path(INVALID).read_bytes()
    )
    assert result.exit_code == 2
    assert result.stdout == ""
    assert target.read_text().startswith("<stdin>: feature 1, polygon 0")


def test_fix_writes_the_repaired_layer(runner: CliRunner) -> None:
    result = runner.invoke(
        cli, ["validate", INVALID, "--fix", "--rfc7946", "--ndjson", "--precision", "6"]
    )
    assert result.exit_code == 0, result.output
    out = [json.loads(line) for line in result.stdout.splitlines()]
    assert [f["properties"]["name"] for f in out] == [
        "fine",
        "bowtie",
        "stray hole",
        "clockwise",
        "nothing",
    ]
    for feature in out[:4]:
        assert feature["geometry"]["type"] == "MultiPolygon"
        assert geom.validate(feature["geometry"], rfc7946=True) == []
    assert out[4]["geometry"] is None
    areas = [geom.shape(f["geometry"]).area for f in out[:4]]
    assert areas == [1.0, 2.0, 16.0, 1.0]  # the bowtie is its two triangles
    warnings = result.stderr.splitlines()
    assert all(line.startswith(f"geom: warning: {INVALID}: feature ") for line in warnings)
    assert all(line.endswith("(fixed)") for line in warnings)
    assert any("feature 3" in line for line in warnings)


def test_fix_with_a_fill_rule_and_a_sequence_out(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["validate", INVALID, "--fix", "--fill-rule", "evenodd", "--seq"])
    assert result.exit_code == 0
    out = [json.loads(t) for t in result.stdout.split("\x1e") if t.strip()]
    assert geom.shape(out[2]["geometry"]).area == 17.0  # under evenodd the stray hole is a part


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("bad_coordinate.geojson", "feature 2: geometry.coordinates[0][1][1]: expected a number"),
        ("bad_point.geojson", "feature 2: geometry.type: Point is not polygonal"),
        ("bad_json.geojson", "not valid JSON"),
        ("bad_not_coplanar.geojson", "feature 2, polygon 0, ring 0"),
    ],
)
@pytest.mark.parametrize("command", ["validate", "info"])
def test_unreadable_input_exits_2(runner: CliRunner, command: str, name: str, message: str) -> None:
    result = runner.invoke(cli, [command, fixture(name)])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: {fixture(name)}: {message}"), result.stderr
    assert result.stderr.count("\n") == 1


def info(runner: CliRunner, *args: str, **kwargs: Any) -> dict[str, Any]:
    result = runner.invoke(cli, ["info", *args], **kwargs)
    assert result.exit_code == 0, result.output
    return dict(json.loads(result.stdout))


def test_info_on_the_parcels(runner: CliRunner) -> None:
    summary = info(runner, PARCELS)
    layer = json.loads(Path(PARCELS).read_text())
    rings = [
        ring
        for f in layer["features"]
        for polygon in (
            [f["geometry"]["coordinates"]]
            if f["geometry"]["type"] == "Polygon"
            else f["geometry"]["coordinates"]
        )
        for ring in polygon
    ]
    positions = [p for ring in rings for p in ring]
    closing = sum(ring[0] == ring[-1] for ring in rings)
    assert closing > 3000  # the file's rings are closed: the closing positions are not counted
    xs, ys = [p[0] for p in positions], [p[1] for p in positions]
    assert summary["file"] == PARCELS
    assert summary["features"] == 3000
    assert summary["null_geometries"] == 0
    assert summary["dimension"] == 2
    assert summary["vertices"] == len(positions) - closing
    assert summary["crs"] is None
    assert summary["area_units"] == "square degrees"
    assert summary["polygons"] > 3000  # some parcels are MultiPolygons
    assert summary["holes"] > 100
    assert summary["bounds"] == [min(xs), min(ys), max(xs), max(ys)]
    assert summary["area"] == pytest.approx(geom.shape(layer).area, rel=1e-9)
    assert summary["properties"] == ["parcel_id", "block", "zone", "year", "value"]
    assert summary["valid"] is True
    assert summary["invalid_features"] == summary["problems"] == 0


def test_info_on_invalid_3d_and_streamed_input(runner: CliRunner, tmp_path: Path) -> None:
    summary = info(runner, INVALID)
    assert summary["features"] == 5
    assert summary["null_geometries"] == 1
    assert summary["valid"] is False
    assert summary["invalid_features"] == 2
    assert summary["problems"] > 2
    assert summary["area"] == 1 + 2 + 16 + 1
    tilted = info(runner, fixture("tilted_a.geojson"))
    assert tilted["dimension"] == 3
    assert tilted["bounds"] == [0.0, 0.0, 1.0, 1.0, 1.0, 4.0]
    assert tilted["area"] == pytest.approx(6**0.5)
    streamed = info(runner, "-", input=Path(fixture("squares.geojsons")).read_bytes())
    assert streamed["file"] == "<stdin>"
    assert streamed["features"] == 3
    assert streamed["area"] == 9.0
    target = tmp_path / "info.json"
    assert runner.invoke(cli, ["info", fixture("squares.ndjson"), "-o", str(target)]).exit_code == 0
    assert json.loads(target.read_text())["features"] == 3


@pytest.mark.parametrize("closed", [True, False])
def test_vertices_mean_one_thing(runner: CliRunner, tmp_path: Path, closed: bool) -> None:
    """info, a result's properties and the viewer count a ring's vertices without the
    position that repeats the first: a square has 4, written closed or open."""
    ring = [[0, 0], [3, 0], [3, 3], [0, 3]] + ([[0, 0]] if closed else [])
    path = tmp_path / "square.geojson"
    path.write_text(json.dumps({"type": "Polygon", "coordinates": [ring]}))
    assert info(runner, str(path))["vertices"] == 4
    result = runner.invoke(cli, ["union", str(path), str(path)])
    assert json.loads(result.stdout)["properties"]["vertices"] == 4


def test_info_says_the_units_of_areas_and_keeps_the_crs(runner: CliRunner, tmp_path: Path) -> None:
    crs = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::2056"}}
    square = [[2600000, 1200000], [2600100, 1200000], [2600100, 1200100], [2600000, 1200100]]
    layer = {
        "type": "FeatureCollection",
        "crs": crs,
        "features": [
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "Polygon", "coordinates": [square]},
            }
        ],
    }
    path = tmp_path / "swiss.geojson"
    path.write_text(json.dumps(layer))
    summary = info(runner, str(path))
    assert summary["crs"] == crs
    assert summary["area"] == 10000.0
    assert summary["area_units"] == "square units of urn:ogc:def:crs:EPSG::2056"
    del layer["crs"]
    path.write_text(json.dumps(layer))
    assert info(runner, str(path))["area_units"] == (
        "square units of the coordinates (no crs member, and not longitude/latitude)"
    )
