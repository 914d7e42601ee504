"""The geom command line (click CliRunner): the four operations and union_all,
stdin/stdout, streams, options, 3D, exit codes, serve, and the group itself.

Layer commands are in ``test_cli_layers.py``, validate and info in
``test_cli_validate.py``, render in ``test_cli_render.py``. Inputs
are the files in ``tests/fixtures/cli/``.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

import geom
from geom.cli import cli, main
from geom.core import kernel
from geom.errors import KernelError

FIXTURES = Path(__file__).parent / "fixtures" / "cli"


def fixture(name: str) -> str:
    return str(FIXTURES / name)


A, B = fixture("a.geojson"), fixture("b.geojson")


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def records(output: str) -> list[Any]:
    """The JSON texts of an output: one text, a sequence or lines."""
    text = output.replace("\x1e", "\n")
    return [json.loads(line) for line in text.splitlines() if line.strip()]


@pytest.mark.parametrize(
    ("command", "area", "op"),
    [
        ("union", 1.5, "union"),
        ("intersection", 0.5, "intersection"),
        ("difference", 0.5, "difference"),
        ("xor", 1.0, "xor"),
        ("clip", 0.5, "intersection"),
        ("erase", 0.5, "difference"),
        ("symmetric_difference", 1.0, "xor"),
    ],
)
def test_operations_write_a_feature_to_stdout(
    runner: CliRunner, command: str, area: float, op: str
) -> None:
    result = runner.invoke(cli, [command, A, B])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["type"] == "Feature"
    assert out["geometry"]["type"] == "MultiPolygon"
    assert out["properties"]["area"] == area
    assert out["properties"]["op"] == op
    assert out["properties"]["grid_unit"] > 0
    assert result.stderr == ""


def test_output_file(runner: CliRunner, tmp_path: Path) -> None:
    target = tmp_path / "out.geojson"
    result = runner.invoke(cli, ["intersection", A, B, "-o", str(target)])
    assert result.exit_code == 0
    assert result.stdout == ""
    written = json.loads(target.read_bytes())
    assert written["properties"]["area"] == 0.5
    assert geom.shape(written).area == 0.5  # the output is valid input again


def test_stdin(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["union", A, "-"], input=Path(B).read_text())
    assert result.exit_code == 0
    assert json.loads(result.stdout)["properties"]["area"] == 1.5


def test_only_one_stdin(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["union", "-", "-"], input="{}")
    assert result.exit_code == 2
    assert result.stderr == "geom: error: only one input can be '-' (standard input)\n"


def test_a_feature_collection_is_one_shape(runner: CliRunner) -> None:
    # squares: [0,2]^2 and [1,3]^2 overlapping by 1, and a unit square far away
    result = runner.invoke(cli, ["union", fixture("squares.geojson"), A])
    out = json.loads(result.stdout)
    assert out["properties"]["area"] == 8.0
    assert len(out["geometry"]["coordinates"]) == 2


@pytest.mark.parametrize("stream", ["squares.geojsons", "squares.ndjson"])
def test_streams_in_are_one_shape_too(runner: CliRunner, stream: str) -> None:
    for source in [fixture(stream), "-"]:
        result = runner.invoke(cli, ["union", source, A], input=Path(fixture(stream)).read_bytes())
        assert result.exit_code == 0, result.output
        assert json.loads(result.stdout)["properties"]["area"] == 8.0


def test_seq_and_ndjson_out(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["intersection", A, B, "--seq"])
    assert result.stdout.startswith("\x1e{")
    assert result.stdout.endswith("}\n")
    assert records(result.stdout)[0]["properties"]["area"] == 0.5
    result = runner.invoke(cli, ["intersection", A, B, "--ndjson"])
    assert result.stdout.startswith("{")
    assert result.stdout.count("\n") == 1
    assert json.loads(result.stdout)["properties"]["area"] == 0.5


def test_union_all(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["union_all", A, B, fixture("bars.geojson")])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["properties"]["area"] == 5.75
    assert out["properties"]["op"] == "union_all"
    assert len(out["geometry"]["coordinates"]) == 2


def test_output_is_rfc7946_whatever_the_input_winding(runner: CliRunner) -> None:
    # frame.geojson: a clockwise shell around a counter-clockwise hole
    result = runner.invoke(cli, ["union", fixture("frame.geojson"), A])
    out = json.loads(result.stdout)
    assert out["properties"]["area"] == 12.0
    assert geom.validate(out["geometry"], rfc7946=True) == []


def test_3d_coordinates_are_kept(runner: CliRunner) -> None:
    result = runner.invoke(
        cli, ["intersection", fixture("tilted_a.geojson"), fixture("tilted_b.geojson")]
    )
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    positions = [p for polygon in out["geometry"]["coordinates"] for ring in polygon for p in ring]
    assert {len(p) for p in positions} == {3}
    for x, y, z in positions:  # on the plane z = x + 2y + 1
        assert z == pytest.approx(x + 2 * y + 1, abs=1e-12)
    assert out["properties"]["area"] == pytest.approx(0.5 * 6**0.5)


def test_options(runner: CliRunner, tmp_path: Path) -> None:
    bowtie = fixture("invalid.geojson")  # feature 1 is a bowtie; under evenodd all rings count
    result = runner.invoke(cli, ["intersection", bowtie, A, "--fill-rule", "evenodd"])
    assert result.exit_code == 0, result.output
    result = runner.invoke(cli, ["intersection", A, B, "--grid-size", "0.25"])
    assert json.loads(result.stdout)["properties"]["grid_unit"] == 0.25
    third = tmp_path / "third.geojson"
    third.write_text(
        json.dumps(
            {"type": "Polygon", "coordinates": [[[0, 0], [1 / 3, 0], [1 / 3, 1 / 3], [0, 1 / 3]]]}
        )
    )
    result = runner.invoke(cli, ["union", str(third), str(third), "--precision", "2"])
    ring = json.loads(result.stdout)["geometry"]["coordinates"][0][0]
    assert {v for p in ring for v in p} == {0.0, 0.33}


@pytest.mark.parametrize(
    "args",
    [
        ["union", "A"],
        ["union", "a", "b", "--fill-rule", "odd"],
        ["union", "a", "b", "--grid-size", "0"],
        ["union", "a", "b", "--precision", "-1"],
        ["nonsense"],
    ],
)
def test_usage_errors_exit_2(runner: CliRunner, args: list[str]) -> None:
    assert runner.invoke(cli, args).exit_code == 2


def test_missing_file_exits_2(runner: CliRunner, tmp_path: Path) -> None:
    missing = tmp_path / "missing.geojson"
    result = runner.invoke(cli, ["union", A, str(missing)])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: cannot read {missing}:")
    assert result.stderr.count("\n") == 1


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
            "feature 2, polygon 0, ring 0, vertex 1 (geometry.coordinates[0][1]): "
            "mixes 2D and 3D positions",
        ),
        ("bad_json.geojson", "not valid JSON: unexpected end of data"),
        ("bad_line.ndjson", "line 3: not valid JSON"),
        ("bad_not_coplanar.geojson", "feature 2, polygon 0, ring 0, vertex "),
    ],
)
@pytest.mark.parametrize("command", ["union", "union_all", "difference --each", "dissolve"])
def test_bad_input_exits_2_naming_the_file(
    runner: CliRunner, name: str, message: str, command: str
) -> None:
    """Every command words the place one way: the file, then the feature (the README's)."""
    a = fixture("tilted_a.geojson") if "coplanar" in name else A
    args = {
        "union": ["union", a, fixture(name)],
        "union_all": ["union_all", a, fixture(name)],
        "difference --each": ["difference", fixture(name), a, "--each"],
        "dissolve": ["dissolve", fixture(name)],
    }[command]
    result = runner.invoke(cli, args)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: {fixture(name)}: {message}"), result.stderr
    assert result.stderr.count("\n") == 1


def test_errors_of_the_whole_shape_name_the_feature(runner: CliRunner, tmp_path: Path) -> None:
    """Two features each on a plane, but not one plane: found only when the file is one
    shape, and still reported at the feature (and its own polygon) the error is in."""
    tilted = json.loads(Path(fixture("tilted_a.geojson")).read_text())
    other = json.loads(json.dumps(tilted))
    for ring in other["coordinates"] if other["type"] == "Polygon" else []:
        for position in ring:
            position[2] += 5.0
    assert tilted["type"] == "Polygon", "the fixture is one polygon"
    layer = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "properties": {}, "geometry": g} for g in (tilted, other)],
    }
    path = tmp_path / "two_planes.geojson"
    path.write_text(json.dumps(layer))
    result = runner.invoke(cli, ["union", fixture("tilted_b.geojson"), str(path)])
    assert result.exit_code == 2
    pattern = rf"geom: error: {re.escape(str(path))}: feature [01], polygon 0, ring 0, vertex \d"
    assert re.match(pattern, result.stderr), result.stderr
    assert re.search(r"\(geometry\.coordinates\[0\]\[\d\]\): not coplanar", result.stderr)


def test_bad_geometry_from_stdin_exits_2(runner: CliRunner) -> None:
    mixed = Path(fixture("bad_mixed_dimensions.geojson")).read_text()
    result = runner.invoke(cli, ["union", "-", A], input=mixed)
    assert result.exit_code == 2
    assert result.stderr.startswith(
        "geom: error: <stdin>: feature 2, polygon 0, ring 0, vertex 1 (geometry.coordinates[0][1])"
    )


def test_kernel_error_exits_1(runner: CliRunner, monkeypatch: pytest.MonkeyPatch) -> None:
    class Broken:
        @staticmethod
        def boolean(*args: Any) -> Any:
            raise KernelError("internal kernel error: invariant broken")

    monkeypatch.setattr(kernel, "_kernel", Broken)
    result = runner.invoke(cli, ["union", A, B])
    assert result.exit_code == 1
    assert result.stderr == "geom: error: internal kernel error: invariant broken\n"


def test_degenerate_warning_goes_to_stderr(runner: CliRunner, tmp_path: Path) -> None:
    sliver = tmp_path / "sliver.geojson"
    sliver.write_text(
        json.dumps(
            {
                "type": "Polygon",
                "coordinates": [
                    [[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]],
                    [[0.2, 0.2], [0.4, 0.4], [0.2, 0.2]],
                ],
            }
        )
    )
    result = runner.invoke(cli, ["union", A, str(sliver)])
    assert result.exit_code == 0
    assert result.stderr.startswith(f"geom: warning: {sliver}: 1 degenerate ring")
    assert result.stderr.endswith(
        "contributed nothing: feature 0, polygon 0, ring 1 (coordinates[1])\n"
    )
    assert json.loads(result.stdout)["properties"]["area"] == 1.5


def test_serve_runs_uvicorn(runner: CliRunner, monkeypatch: pytest.MonkeyPatch) -> None:
    import uvicorn

    calls: list[tuple[Any, ...]] = []
    monkeypatch.setattr(uvicorn, "run", lambda *args, **kwargs: calls.append((args, kwargs)))
    monkeypatch.setenv("PROMETHEUS_MULTIPROC_DIR", str(Path.cwd()))  # no temporary folder
    result = runner.invoke(cli, ["serve", "--host", "0.0.0.0", "--port", "9000", "--workers", "2"])
    assert result.exit_code == 0, result.output
    assert calls == [(("service.main:app",), {"host": "0.0.0.0", "port": 9000, "workers": 2})]


def test_version_and_help(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["--version"])
    assert result.exit_code == 0
    assert geom.__version__ in result.stdout
    help_text = runner.invoke(cli, ["--help"]).stdout
    for command in (
        "union",
        "intersection",
        "difference",
        "xor",
        "union_all",
        "dissolve",
        "overlay",
        "validate",
        "info",
        "render",
        "serve",
    ):
        assert f"  {command} " in help_text
    for command in ("union", "dissolve", "overlay", "validate", "info", "render"):
        assert runner.invoke(cli, [command, "--help"]).exit_code == 0


def test_main_turns_unexpected_errors_into_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def explode(*args: Any, **kwargs: Any) -> Any:
        raise MemoryError("out of memory")

    monkeypatch.setattr(geom, "boolean_outcome", explode)
    with pytest.raises(SystemExit) as caught:
        main(["union", A, B])
    assert caught.value.code == 1
    assert capsys.readouterr().err == "geom: error: MemoryError: out of memory\n"


def test_console_script_pipes() -> None:
    """The installed ``geom`` script: one operation's output piped into the next."""
    script = Path(sys.executable).parent / "geom"
    first = subprocess.run(
        [str(script), "intersection", A, B], capture_output=True, check=True, timeout=60
    )
    second = subprocess.run(
        [str(script), "union", "-", fixture("squares.geojson"), "--ndjson"],
        input=first.stdout,
        capture_output=True,
        check=True,
        timeout=60,
    )
    assert json.loads(second.stdout)["properties"]["area"] == 8.0
    bad = subprocess.run(
        [str(script), "union", fixture("bad_json.geojson"), A], capture_output=True, timeout=60
    )
    assert bad.returncode == 2
    assert bad.stdout == b""
    assert bad.stderr.decode().count("\n") == 1


def test_serve_without_the_service_extra_says_how_to_install_it(
    runner: CliRunner, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "uvicorn", None)  # import uvicorn raises ImportError
    result = runner.invoke(cli, ["serve"])
    assert result.exit_code == 1
    assert result.stderr.startswith("geom: error: geom serve needs the service extra")
    assert "pip install 'geom[service]'" in result.stderr
