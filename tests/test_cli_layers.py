"""The layer commands (CliRunner): ``--each``, ``dissolve``, ``overlay``, on the
small fixtures and on the realistic layer (3000 parcels, ``tests/layers.py``),
with streams in and out, the progress bar, and bad input."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click._termui_impl
import pytest
from click.testing import CliRunner

import geom
from geom.cli import cli
from geom.commands import common
from tests import layers

FIXTURES = Path(__file__).parent / "fixtures"
PARCELS, FLOOD = str(FIXTURES / "parcels.geojson"), str(FIXTURES / "flood.geojson")


def fixture(name: str) -> str:
    return str(FIXTURES / "cli" / name)


SQUARES, BARS = fixture("squares.geojson"), fixture("bars.geojson")


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def features(output: str) -> list[dict[str, Any]]:
    """The features of a FeatureCollection, a text sequence or NDJSON output."""
    texts = [t for t in output.replace("\x1e", "\n").splitlines() if t.strip()]
    if len(texts) == 1 and json.loads(texts[0])["type"] == "FeatureCollection":
        return list(json.loads(texts[0])["features"])
    return [json.loads(t) for t in texts]


def area(feature: dict[str, Any]) -> float:
    return geom.shape(feature).area if feature["geometry"] else 0.0


def test_committed_layers_are_what_the_generator_makes() -> None:
    for name, make in layers.LAYERS.items():
        assert (FIXTURES / name).read_text() == layers.text(make()), "run python -m tests.layers"
    assert (FIXTURES / "parcels.geojson").stat().st_size < 2_000_000


# --------------------------------------------------------------------------- --each


@pytest.mark.parametrize(
    ("op", "areas"),
    [
        ("intersection", [2.0, 1.0, 0.0]),  # each square with both bars
        ("difference", [2.0, 3.0, 1.0]),
        ("union", [7.0, 8.0, 6.0]),
        ("xor", [5.0, 7.0, 6.0]),
    ],
)
def test_each_gives_one_result_per_feature(runner: CliRunner, op: str, areas: list[float]) -> None:
    result = runner.invoke(cli, [op, SQUARES, BARS, "--each", "--keep-empty"])
    assert result.exit_code == 0, result.output
    out = features(result.stdout)
    assert [area(f) for f in out] == areas
    assert [f["id"] for f in out] == ["s0", "s1", "s2"]
    assert [f["properties"]["name"] for f in out] == ["s0", "s1", "s2"]
    assert all(f["geometry"]["type"] == "MultiPolygon" for f in out)
    # by default the empty results are left out, as geopandas' overlay leaves them out
    kept = features(runner.invoke(cli, [op, SQUARES, BARS, "--each"]).stdout)
    assert [f["id"] for f in kept] == [f["id"] for f in out if area(f) > 0]
    assert all(f["geometry"]["coordinates"] for f in kept)


def test_keep_empty_needs_each(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["intersection", SQUARES, BARS, "--keep-empty"])
    assert result.exit_code == 2
    assert "--keep-empty applies to --each only" in result.stderr


@pytest.mark.parametrize("flags", [["--seq", "--ndjson"], ["--rs", "--ndjson"]])
def test_two_stream_forms_are_a_usage_error(runner: CliRunner, flags: list[str]) -> None:
    for command in (["intersection", SQUARES, BARS], ["dissolve", SQUARES]):
        result = runner.invoke(cli, [*command, *flags])
        assert result.exit_code == 2
        assert result.stdout == ""
        assert "--seq and --ndjson are two forms of output: give one" in result.stderr


def test_rs_is_seq(runner: CliRunner) -> None:
    """fio's --rs (cligj's option) writes the RFC 8142 sequence --seq writes."""
    seq = runner.invoke(cli, ["difference", SQUARES, BARS, "--each", "--seq"]).stdout
    assert seq.count("\x1e") == 3
    assert runner.invoke(cli, ["difference", SQUARES, BARS, "--each", "--rs"]).stdout == seq


@pytest.mark.parametrize("source", ["squares.geojsons", "squares.ndjson"])
def test_each_reads_streams_and_writes_them(runner: CliRunner, source: str) -> None:
    path = fixture(source)
    for argument, stdin in [(path, None), ("-", Path(path).read_bytes())]:
        result = runner.invoke(cli, ["difference", argument, BARS, "--each", "--seq"], input=stdin)
        assert result.exit_code == 0, result.output
        assert result.stdout.count("\x1e") == 3
        assert [area(f) for f in features(result.stdout)] == [2.0, 3.0, 1.0]
    result = runner.invoke(cli, ["difference", path, BARS, "--each", "--ndjson"])
    assert result.stdout.count("\n") == 3
    assert "\x1e" not in result.stdout


def test_each_on_the_parcels(runner: CliRunner, tmp_path: Path) -> None:
    target = tmp_path / "wet.geojsons"
    result = runner.invoke(
        cli,
        ["intersection", PARCELS, FLOOD, "--each", "--seq", "--precision", "7", "-o", str(target)],
    )
    assert result.exit_code == 0, result.output
    out = features(target.read_text())
    assert 0 < len(out) < 3000  # the dry parcels are left out
    assert all(f["geometry"]["coordinates"] for f in out)
    ids = [f["id"] for f in out]
    assert ids == sorted(ids)
    flood = geom.shape(Path(FLOOD).read_text())
    parcels = geom.shape(Path(PARCELS).read_text())
    assert sum(area(f) for f in out) == pytest.approx(
        geom.intersection(parcels, flood).area, rel=1e-6
    )


# --------------------------------------------------------------------------- dissolve


def test_dissolve(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["dissolve", SQUARES])
    assert result.exit_code == 0, result.output
    (merged,) = features(result.stdout)
    assert merged["properties"] == {"name": "s0", "kind": "x"}  # the first values
    assert area(merged) == 8.0
    result = runner.invoke(cli, ["dissolve", SQUARES, "--by", "kind", "--ndjson"])
    out = features(result.stdout)
    assert [(f["properties"], area(f)) for f in out] == [
        ({"kind": "x", "name": "s0"}, 7.0),
        ({"kind": "y", "name": "s2"}, 1.0),
    ]


@pytest.mark.parametrize(
    ("agg", "names"),
    [
        (["list"], [["s0", "s1"], ["s2"]]),
        (["count"], [2, 1]),
        (["sum", "name=max"], ["s1", "s2"]),
        (["name=min"], ["s0", "s2"]),
    ],
)
def test_dissolve_aggregates_with_agg(runner: CliRunner, agg: list[str], names: list[Any]) -> None:
    options = [option for name in agg for option in ("--agg", name)]
    result = runner.invoke(cli, ["dissolve", SQUARES, "--by", "kind", *options])
    assert result.exit_code == 0, result.output
    assert [f["properties"] for f in features(result.stdout)] == [
        {"kind": "x", "name": names[0]},
        {"kind": "y", "name": names[1]},
    ]


def test_dissolve_the_parcels_with_agg_as_geopandas(runner: CliRunner) -> None:
    geopandas = pytest.importorskip("geopandas")
    options = ["--agg", "value=sum", "--agg", "year=mean", "--agg", "parcel_id=count"]
    result = runner.invoke(cli, ["dissolve", PARCELS, "--by", "zone", *options])
    assert result.exit_code == 0, result.output
    out = features(result.stdout)
    frame = geopandas.GeoDataFrame.from_features(layers.parcels()["features"])
    aggfunc = {"value": "sum", "year": "mean", "parcel_id": "count", "block": "first"}
    theirs = frame.dissolve(by="zone", aggfunc=aggfunc).reset_index()
    theirs = theirs[["zone", "parcel_id", "block", "year", "value"]]
    assert [f["properties"] for f in out] == theirs.to_dict("records")


def test_dissolve_with_a_bad_agg_exits_2(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["dissolve", SQUARES, "--agg", "name=median"])
    assert result.exit_code == 2
    assert "--agg name=median: median is not one of first, sum, mean" in result.stderr
    result = runner.invoke(cli, ["dissolve", SQUARES, "--by", "kind", "--agg", "sum"])
    assert result.exit_code == 2
    assert result.stderr == (
        f"geom: error: {SQUARES}: property 'name' of the features with kind = 'x': "
        "sum needs numbers, got 's0'\n"
    )


def test_dissolve_the_parcels_by_zone(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["dissolve", PARCELS, "--by", "zone", "--precision", "8"])
    assert result.exit_code == 0, result.output
    out = features(result.stdout)
    parcels = json.loads(Path(PARCELS).read_text())["features"]
    zones = sorted({f["properties"]["zone"] for f in parcels})
    assert [f["properties"]["zone"] for f in out] == zones
    for feature in out:  # every other property: the group's first value
        first = next(
            p
            for p in (f["properties"] for f in parcels)
            if p["zone"] == feature["properties"]["zone"]
        )
        assert feature["properties"] == first
    total = geom.shape(Path(PARCELS).read_text()).area
    assert sum(area(f) for f in out) == pytest.approx(total, rel=1e-6)
    for feature in out:  # shared edges dissolved: few parts, each valid and RFC 7946
        assert geom.validate(feature["geometry"], rfc7946=True) == []
        assert len(feature["geometry"]["coordinates"]) < 200


def test_dissolve_by_a_missing_property_exits_2(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["dissolve", SQUARES, "--by", "colour"])
    assert result.exit_code == 2
    assert result.stderr == f"geom: error: {SQUARES}: no feature has the property 'colour'\n"


# --------------------------------------------------------------------------- overlay


@pytest.mark.parametrize(
    ("how", "expected"),
    [
        ("intersection", [("s0", "bar0", 2.0), ("s1", "bar0", 1.0)]),
        (
            "identity",
            [
                ("s0", "bar0", 2.0),
                ("s1", "bar0", 1.0),
                ("s0", None, 2.0),
                ("s1", None, 3.0),
                ("s2", None, 1.0),
            ],
        ),
        ("difference", [("s0", None, 2.0), ("s1", None, 3.0), ("s2", None, 1.0)]),
        (
            "xor",
            [
                ("s0", None, 2.0),
                ("s1", None, 3.0),
                ("s2", None, 1.0),
                (None, "bar0", 1.5),
                (None, "bar1", 1.0),
            ],
        ),
        (
            "union",
            [
                ("s0", "bar0", 2.0),
                ("s1", "bar0", 1.0),
                ("s0", None, 2.0),
                ("s1", None, 3.0),
                ("s2", None, 1.0),
                (None, "bar0", 1.5),
                (None, "bar1", 1.0),
            ],
        ),
    ],
)
def test_overlay(runner: CliRunner, how: str, expected: list[tuple[Any, Any, float]]) -> None:
    result = runner.invoke(cli, ["overlay", SQUARES, BARS, "--how", how])
    assert result.exit_code == 0, result.output
    out = features(result.stdout)
    if how == "difference":
        got = [(f["properties"]["name"], None, area(f)) for f in out]
        assert all(set(f["properties"]) == {"name", "kind"} for f in out)
    else:
        got = [(f["properties"]["name_1"], f["properties"]["name_2"], area(f)) for f in out]
        assert all(set(f["properties"]) == {"name_1", "kind", "name_2", "depth"} for f in out)
    assert got == expected


def test_overlay_options(runner: CliRunner) -> None:
    result = runner.invoke(
        cli,
        [
            "overlay",
            SQUARES,
            "-",
            "--how",
            "symmetric_difference",
            "--suffixes",
            "_a",
            "_b",
            "--seq",
        ],
        input=Path(BARS).read_bytes(),
    )
    assert result.exit_code == 0, result.output
    out = features(result.stdout)
    assert len(out) == 5
    assert set(out[0]["properties"]) == {"name_a", "kind", "name_b", "depth"}
    result = runner.invoke(cli, ["overlay", SQUARES, BARS, "--how", "mosaic"])
    assert result.exit_code == 2


def test_overlay_the_parcels_with_the_flood_zones(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["overlay", PARCELS, FLOOD, "--how", "identity", "--ndjson"])
    assert result.exit_code == 0, result.output
    out = features(result.stdout)
    parcels = geom.shape(Path(PARCELS).read_text())
    assert sum(area(f) for f in out) >= parcels.area * (1 - 1e-9)  # flood zones overlap
    kept = {f["properties"]["parcel_id"] for f in out}
    assert len(kept) == 3000  # every parcel is in the identity, whole or in pieces
    wet = [f for f in out if f["properties"]["name"] is not None]
    assert wet
    assert all(set(f["properties"]) >= {"zone_1", "zone_2", "risk"} for f in wet)


def test_progress_bar_only_on_a_terminal(
    runner: CliRunner, monkeypatch: pytest.MonkeyPatch
) -> None:
    args = ["overlay", SQUARES, BARS, "--how", "union", "-o", "/dev/null"]
    assert runner.invoke(cli, args).stderr == ""
    monkeypatch.setattr(common, "is_terminal", lambda: True)
    # click draws its bar only on a terminal too: the runner's stream stands in for one
    monkeypatch.setattr(click._termui_impl, "isatty", lambda stream: True)
    result = runner.invoke(cli, args)
    assert result.exit_code == 0
    assert "overlay union  [" in result.stderr
    assert "100%" in result.stderr
    assert result.stderr.endswith("\n")
    result = runner.invoke(cli, ["dissolve", SQUARES, "--by", "kind", "-o", "/dev/null"])
    assert "dissolve  [" in result.stderr


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("name", "message"),
    [
        (
            "bad_coordinate.geojson",
            "feature 2: geometry.coordinates[0][1][1]: expected a number, got 'x' (string)",
        ),
        ("bad_point.geojson", "feature 2: geometry.type: Point is not polygonal"),
        (
            "bad_mixed_dimensions.geojson",
            "feature 2, polygon 0, ring 0, vertex 1 (geometry.coordinates[0][1]): mixes 2D and 3D",
        ),
        ("bad_properties.geojson", "feature 2: properties: must be an object or null, got array"),
        ("bad_not_coplanar.geojson", "feature 2, polygon 0, ring 0, vertex "),
        ("bad_json.geojson", "not valid JSON: unexpected end of data"),
        ("bad_line.ndjson", "line 3: not valid JSON"),
    ],
)
@pytest.mark.parametrize(
    "command",
    [
        ["overlay", "{bad}", BARS],
        ["overlay", SQUARES, "{bad}"],
        ["dissolve", "{bad}"],
        ["intersection", "{bad}", BARS, "--each"],
    ],
)
def test_bad_input_exits_2_with_file_and_feature(
    runner: CliRunner, name: str, message: str, command: list[str]
) -> None:
    args = [fixture(name) if a == "{bad}" else a for a in command]
    result = runner.invoke(cli, args)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: {fixture(name)}: {message}"), result.stderr
    assert result.stderr.count("\n") == 1
    assert result.stdout == ""


def test_degenerate_rings_are_warnings_naming_the_feature(
    runner: CliRunner, tmp_path: Path
) -> None:
    layer = json.loads(Path(SQUARES).read_text())
    layer["features"][1]["geometry"]["coordinates"].append([[1.5, 1.5], [2, 2], [1.5, 1.5]])
    path = tmp_path / "sliver.geojson"
    path.write_text(json.dumps(layer))
    result = runner.invoke(cli, ["dissolve", str(path), "-o", "/dev/null"])
    assert result.exit_code == 0
    assert result.stderr == (
        f"geom: warning: {path}: 1 degenerate ring (fewer than 3 distinct points on the grid, "
        "or all on one line) contributed nothing: feature 1, polygon 0, ring 1 "
        "(geometry.coordinates[1])\n"
    )


@pytest.mark.parametrize(
    "command",
    [
        ["dissolve", fixture("offgrid.ndjson")],
        ["overlay", fixture("offgrid.ndjson"), fixture("offgrid.ndjson")],
        ["intersection", fixture("offgrid.ndjson"), fixture("offgrid.ndjson"), "--each"],
    ],
)
def test_layer_commands_take_grid_size_and_precision(runner: CliRunner, command: list[str]) -> None:
    # a quadrilateral with vertices off the 0.25 grid: snapped, then computed again on the
    # grid 0.1 (the kernel's snap rounds halves away from zero: 0.25 -> 0.3)
    result = runner.invoke(cli, [*command, "--grid-size", "0.25", "--ndjson"])
    (feature,) = features(result.stdout)
    assert feature["geometry"]["coordinates"][0][0] == [
        [0, 0],
        [1, 0.25],
        [0.75, 1],
        [0, 1],
        [0, 0],
    ]
    result = runner.invoke(cli, [*command, "--grid-size", "0.25", "--precision", "1", "--ndjson"])
    (feature,) = features(result.stdout)
    assert feature["geometry"]["coordinates"][0][0] == [[0, 0], [1, 0.3], [0.8, 1], [0, 1], [0, 0]]


@pytest.mark.parametrize(
    "command",
    [["dissolve", "{in}", "--by", "name"], ["overlay", "{in}", "{in}", "--how", "intersection"]],
)
def test_layer_commands_take_a_fill_rule(runner: CliRunner, command: list[str]) -> None:
    # feature 2 of invalid.geojson has a "hole" outside its shell: a second part under evenodd
    args = [fixture("invalid.geojson") if a == "{in}" else a for a in command]
    structure = features(runner.invoke(cli, args).stdout)
    evenodd = features(runner.invoke(cli, [*args, "--fill-rule", "evenodd"]).stdout)
    assert [area(f) for f in structure if area(f) >= 16] == [16.0]
    assert [area(f) for f in evenodd if area(f) >= 16] == [17.0]
