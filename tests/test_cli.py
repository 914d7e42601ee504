"""The geom command line (click CliRunner): operations, stdin/stdout, exit codes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

import geom
from geom import _overlay
from geom.cli import cli, main
from geom.errors import KernelError

UNIT = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
SHIFTED = [[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]]


def polygon(*rings: Any) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [list(r) for r in rings]}


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


@pytest.fixture
def files(tmp_path: Path) -> dict[str, str]:
    paths = {}
    for name, obj in [
        ("a", polygon(UNIT)),
        ("b", polygon(SHIFTED)),
        ("c", polygon([[x + 2, y] for x, y in UNIT])),
    ]:
        path = tmp_path / f"{name}.geojson"
        path.write_text(json.dumps(obj))
        paths[name] = str(path)
    bad = tmp_path / "bad.geojson"
    bad.write_text(json.dumps({"type": "Polygon", "coordinates": [[[0, 0], [1, "x"], [1, 1]]]}))
    paths["bad"] = str(bad)
    broken = tmp_path / "broken.geojson"
    broken.write_text('{"type": "Polygon", ')
    paths["broken"] = str(broken)
    return paths


def feature(output: str | bytes) -> Any:
    return json.loads(output)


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
    runner: CliRunner, files: dict[str, str], command: str, area: float, op: str
) -> None:
    result = runner.invoke(cli, [command, files["a"], files["b"]])
    assert result.exit_code == 0, result.output
    out = feature(result.stdout)
    assert out["type"] == "Feature"
    assert out["geometry"]["type"] == "MultiPolygon"
    assert out["properties"]["area"] == area
    assert out["properties"]["op"] == op
    assert out["properties"]["grid_unit"] > 0
    assert result.stderr == ""


def test_output_file(runner: CliRunner, files: dict[str, str], tmp_path: Path) -> None:
    target = tmp_path / "out.geojson"
    result = runner.invoke(cli, ["intersection", files["a"], files["b"], "-o", str(target)])
    assert result.exit_code == 0
    assert result.stdout == ""
    written = feature(target.read_bytes())
    assert written["properties"]["area"] == 0.5
    # the output is valid input again
    assert geom.shape(written).area == 0.5


def test_stdin(runner: CliRunner, files: dict[str, str]) -> None:
    result = runner.invoke(cli, ["union", files["a"], "-"], input=json.dumps(polygon(SHIFTED)))
    assert result.exit_code == 0
    assert feature(result.stdout)["properties"]["area"] == 1.5


def test_only_one_stdin(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["union", "-", "-"], input="{}")
    assert result.exit_code == 2
    assert result.stderr == "geom: error: only one input can be '-' (standard input)\n"


def test_union_all_and_dissolve(runner: CliRunner, files: dict[str, str]) -> None:
    for command in ("union_all", "dissolve"):
        result = runner.invoke(cli, [command, files["a"], files["b"], files["c"]])
        assert result.exit_code == 0, result.output
        out = feature(result.stdout)
        assert out["properties"]["area"] == 2.5
        assert out["properties"]["op"] == "union_all"
        assert len(out["geometry"]["coordinates"]) == 2


def test_options(runner: CliRunner, files: dict[str, str], tmp_path: Path) -> None:
    bowtie = tmp_path / "bowtie.geojson"
    bowtie.write_text(json.dumps(polygon([[0, 0], [2, 2], [2, 0], [0, 2]])))
    result = runner.invoke(cli, ["union", str(bowtie), files["a"], "--fill-rule", "evenodd"])
    assert feature(result.stdout)["properties"]["area"] == 2.5
    result = runner.invoke(cli, ["intersection", files["a"], files["b"], "--grid-size", "0.25"])
    assert feature(result.stdout)["properties"]["grid_unit"] == 0.25
    third = tmp_path / "third.geojson"
    third.write_text(json.dumps(polygon([[0, 0], [1 / 3, 0], [1 / 3, 1 / 3], [0, 1 / 3]])))
    result = runner.invoke(cli, ["union", str(third), str(third), "--precision", "2"])
    ring = feature(result.stdout)["geometry"]["coordinates"][0][0]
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


def test_missing_file_exits_2(runner: CliRunner, files: dict[str, str], tmp_path: Path) -> None:
    missing = tmp_path / "missing.geojson"
    result = runner.invoke(cli, ["union", files["a"], str(missing)])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: cannot read {missing}:")
    assert result.stderr.count("\n") == 1


def test_bad_geojson_exits_2_naming_the_file(runner: CliRunner, files: dict[str, str]) -> None:
    result = runner.invoke(cli, ["union", files["a"], files["bad"]])
    assert result.exit_code == 2
    assert result.stderr == (
        f"geom: error: {files['bad']}: operand b: coordinates[0][1][1]: "
        "expected a number, got 'x' (string)\n"
    )
    result = runner.invoke(cli, ["union", files["broken"], files["a"]])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: {files['broken']}: operand a: not valid JSON")
    assert result.stderr.count("\n") == 1


def test_bad_geometry_from_stdin_exits_2(runner: CliRunner, files: dict[str, str]) -> None:
    mixed = polygon([[0, 0], [1, 0, 0], [1, 1]])
    result = runner.invoke(cli, ["union", "-", files["a"]], input=json.dumps(mixed))
    assert result.exit_code == 2
    assert result.stderr.startswith("geom: error: <stdin>: operand a, polygon 0, ring 0, vertex 1")


def test_kernel_error_exits_1(
    runner: CliRunner, files: dict[str, str], monkeypatch: pytest.MonkeyPatch
) -> None:
    class Broken:
        @staticmethod
        def boolean(*args: Any) -> Any:
            raise KernelError("internal kernel error: invariant broken")

    monkeypatch.setattr(_overlay, "_kernel", Broken)
    result = runner.invoke(cli, ["union", files["a"], files["b"]])
    assert result.exit_code == 1
    assert result.stderr == "geom: error: internal kernel error: invariant broken\n"


def test_degenerate_warning_goes_to_stderr(
    runner: CliRunner, files: dict[str, str], tmp_path: Path
) -> None:
    sliver = tmp_path / "sliver.geojson"
    sliver.write_text(json.dumps(polygon(SHIFTED, [[0.2, 0.2], [0.4, 0.4], [0.2, 0.2]])))
    result = runner.invoke(cli, ["union", files["a"], str(sliver)])
    assert result.exit_code == 0
    assert result.stderr.startswith("geom: warning: 1 degenerate ring")
    assert feature(result.stdout)["properties"]["area"] == 1.5


@pytest.fixture
def serve_env(monkeypatch: pytest.MonkeyPatch) -> None:
    """No GEOM_* / multiprocess variables from outside; whatever serve sets is undone."""
    for name in ("GEOM_HOST", "GEOM_PORT", "GEOM_WORKERS", "GEOM_KERNEL_PROCESSES"):
        monkeypatch.setenv(name, "")
        monkeypatch.delenv(name)
    monkeypatch.setenv("PROMETHEUS_MULTIPROC_DIR", "")
    monkeypatch.delenv("PROMETHEUS_MULTIPROC_DIR")


@pytest.mark.usefixtures("serve_env")
def test_serve_runs_uvicorn(runner: CliRunner, monkeypatch: pytest.MonkeyPatch) -> None:
    import os

    import uvicorn

    calls: list[tuple[Any, ...]] = []

    def run(*args: Any, **kwargs: Any) -> None:
        directory = os.environ["PROMETHEUS_MULTIPROC_DIR"]
        assert Path(directory).is_dir()
        calls.append((args, kwargs, directory, os.environ["GEOM_KERNEL_PROCESSES"]))

    monkeypatch.setattr(uvicorn, "run", run)
    result = runner.invoke(cli, ["serve", "--host", "0.0.0.0", "--port", "9000", "--workers", "2"])
    assert result.exit_code == 0, result.output
    ((args, kwargs, directory, processes),) = calls
    assert args == ("service.main:app",)
    assert kwargs == {"host": "0.0.0.0", "port": 9000, "workers": 2}
    assert not Path(directory).exists()  # a fresh metrics directory per run, removed after
    assert int(processes) >= 1  # the CPUs shared among the 2 server processes


@pytest.mark.usefixtures("serve_env")
def test_serve_options_from_the_environment(
    runner: CliRunner, monkeypatch: pytest.MonkeyPatch
) -> None:
    import os

    import uvicorn

    calls: list[dict[str, Any]] = []
    monkeypatch.setattr(uvicorn, "run", lambda *args, **kwargs: calls.append(kwargs))
    monkeypatch.setenv("GEOM_HOST", "0.0.0.0")
    monkeypatch.setenv("GEOM_PORT", "8080")
    result = runner.invoke(cli, ["serve"])
    assert result.exit_code == 0, result.output
    assert calls == [{"host": "0.0.0.0", "port": 8080, "workers": 1}]
    assert "PROMETHEUS_MULTIPROC_DIR" not in os.environ  # one process: plain metrics


@pytest.mark.usefixtures("serve_env")
def test_serve_refuses_a_bad_setting(runner: CliRunner, monkeypatch: pytest.MonkeyPatch) -> None:
    import uvicorn

    monkeypatch.setattr(uvicorn, "run", lambda *args, **kwargs: pytest.fail("started"))
    monkeypatch.setenv("GEOM_TIMEOUT_SECONDS", "soon")
    result = runner.invoke(cli, ["serve"])
    assert result.exit_code == 2
    assert result.stderr == "geom: error: GEOM_TIMEOUT_SECONDS must be a number, got 'soon'\n"


def test_version_and_help(runner: CliRunner) -> None:
    result = runner.invoke(cli, ["--version"])
    assert result.exit_code == 0
    assert geom.__version__ in result.stdout
    help_text = runner.invoke(cli, ["--help"]).stdout
    for command in ("union", "intersection", "difference", "xor", "union_all", "serve"):
        assert command in help_text


def test_main_turns_unexpected_errors_into_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], files: dict[str, str]
) -> None:
    def explode(*args: Any, **kwargs: Any) -> Any:
        raise MemoryError("out of memory")

    monkeypatch.setattr(geom, "boolean", explode)
    with pytest.raises(SystemExit) as caught:
        main(["union", files["a"], files["b"]])
    assert caught.value.code == 1
    assert capsys.readouterr().err == "geom: error: MemoryError: out of memory\n"
