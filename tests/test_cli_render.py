"""``geom render`` (SVG and PNG, holes visible), CliRunner; and that ``geom bench`` is gone."""

from __future__ import annotations

import io
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest
from click.testing import CliRunner

from geom.cli import cli

FIXTURES = Path(__file__).parent / "fixtures"
SVG = "{http://www.w3.org/2000/svg}"


def fixture(name: str) -> str:
    return str(FIXTURES / "cli" / name)


FRAME = fixture("frame.geojson")  # a 4 x 4 square with a 2 x 2 hole


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def test_svg_draws_every_input_with_holes(runner: CliRunner, tmp_path: Path) -> None:
    target = tmp_path / "out.svg"
    sources = [fixture("squares.geojson"), fixture("bars.geojson"), FRAME]
    result = runner.invoke(cli, ["render", *sources, "-o", str(target), "--width", "400"])
    assert result.exit_code == 0, result.output
    root = ElementTree.fromstring(target.read_text())
    assert root.get("width") == "400"
    (drawing,) = [g for g in root.findall(f"{SVG}g") if g.get("fill-rule")]
    assert drawing.get("fill-rule") == "evenodd"
    layers = drawing.findall(f"{SVG}g")
    assert [layer.findtext(f"{SVG}title") for layer in layers] == sources
    assert [len(layer.findall(f"{SVG}path")) for layer in layers] == [3, 2, 1]
    assert len({layer.get("fill") for layer in layers}) == 3
    frame_path = layers[2].find(f"{SVG}path")
    assert frame_path is not None
    assert frame_path.get("d", "").count("M") == 2  # shell and hole: one path, two rings
    assert "(3 features)" in target.read_text()  # the legend


def test_svg_to_stdout_and_from_stdin(runner: CliRunner) -> None:
    result = runner.invoke(
        cli, ["render", fixture("a.geojson"), "-", "-o", "-"], input=Path(FRAME).read_bytes()
    )
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("<svg ")
    assert "<title>&lt;stdin&gt;</title>" in result.stdout
    result = runner.invoke(cli, ["render", FRAME, "-o", "-", "--format", "svg"])
    assert result.stdout.startswith("<svg ")


def test_png_shows_the_hole(runner: CliRunner, tmp_path: Path) -> None:
    from PIL import Image  # pillow comes with matplotlib

    target = tmp_path / "frame.png"
    result = runner.invoke(cli, ["render", FRAME, "-o", str(target), "--width", "220"])
    assert result.exit_code == 0, result.output
    image = Image.open(io.BytesIO(target.read_bytes())).convert("RGB")
    assert image.size[0] == 220
    # the picture maps x in [0, 4] to pixels 10..210 (50 px a unit), y downwards from 10
    inside_the_hole = image.getpixel((110, 110))
    on_the_frame = image.getpixel((35, 110))
    assert inside_the_hole == (255, 255, 255)
    assert on_the_frame != (255, 255, 255)
    assert on_the_frame[2] > on_the_frame[0]  # the first input is blue


def test_png_without_matplotlib_exits_1(
    runner: CliRunner, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib.backends.backend_agg", None)
    result = runner.invoke(cli, ["render", FRAME, "-o", str(tmp_path / "x.png")])
    assert result.exit_code == 1
    assert result.stderr == (
        "geom: error: PNG output needs matplotlib: pip install 'geom[render]' (or write .svg)\n"
    )


def test_render_errors(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(cli, ["render", FRAME, "-o", str(tmp_path / "x.gif")])
    assert result.exit_code == 2
    assert result.stderr.startswith("geom: error: cannot tell the picture format of")
    assert runner.invoke(cli, ["render", FRAME]).exit_code == 2  # -o is required
    result = runner.invoke(cli, ["render", fixture("bad_point.geojson"), "-o", "-"])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"geom: error: {fixture('bad_point.geojson')}: feature 2:")


def test_empty_input_renders_a_blank_picture(runner: CliRunner, tmp_path: Path) -> None:
    empty = tmp_path / "empty.geojson"
    empty.write_text('{"type": "FeatureCollection", "features": []}')
    result = runner.invoke(cli, ["render", str(empty), "-o", "-"])
    assert result.exit_code == 0
    assert "<path" not in result.stdout


# --------------------------------------------------------------------------- bench


def test_there_is_no_bench_command(runner: CliRunner) -> None:
    """The benchmark needs its peers and the source tree: python -m benchmarks.run."""
    result = runner.invoke(cli, ["bench"])
    assert result.exit_code == 2
    assert "No such command 'bench'" in result.stderr


def path_extent(svg_text: str) -> tuple[float, float]:
    """Width and height of everything the picture's paths draw."""
    root = ElementTree.fromstring(svg_text)
    numbers = [
        float(n)
        for path in root.iter(f"{SVG}path")
        for n in path.get("d", "").replace("M", " ").replace("L", " ").replace("Z", " ").split()
    ]
    xs, ys = numbers[0::2], numbers[1::2]
    return max(xs) - min(xs), max(ys) - min(ys)


@pytest.mark.parametrize(
    ("ring", "crs", "aspect"),
    [
        # a 1 x 1 degree cell at 46-47 N: as wide as high on the ground times cos(46.5 deg)
        ([[7, 46], [8, 46], [8, 47], [7, 47]], None, 0.6883545756937539),
        # the same numbers in a projected crs are drawn as they are
        (
            [[7, 46], [8, 46], [8, 47], [7, 47]],
            {"type": "name", "properties": {"name": "EPSG:2056"}},
            1.0,
        ),
        # metres: 1:1
        (
            [[2600000, 1200000], [2601000, 1200000], [2601000, 1201000], [2600000, 1201000]],
            None,
            1.0,
        ),
    ],
)
def test_longitude_latitude_is_drawn_at_the_aspect_of_its_latitude(
    runner: CliRunner, tmp_path: Path, ring: list[list[float]], crs: object, aspect: float
) -> None:
    import json

    layer: dict[str, object] = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "Polygon", "coordinates": [ring]},
            }
        ],
    }
    if crs is not None:
        layer["crs"] = crs
    source = tmp_path / "cell.geojson"
    source.write_text(json.dumps(layer))
    result = runner.invoke(cli, ["render", str(source), "-o", "-", "--width", "400"])
    assert result.exit_code == 0, result.output
    width, height = path_extent(result.stdout)
    assert width / height == pytest.approx(aspect, rel=2e-3)
