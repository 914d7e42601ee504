"""``geom union a.svg b.svg -o out.svg``: SVG files as operands (paths, circles,
rectangles, polygons), ``--tolerance``, SVG and GeoJSON output, errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
import shapely
from click.testing import CliRunner

import geom
from geom.cli import cli

SVG = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">{}</svg>'


def write_svg(folder: Path, name: str, body: str) -> str:
    path = folder / name
    path.write_text(SVG.format(body))
    return str(path)


@pytest.fixture
def files(tmp_path: Path) -> tuple[str, str]:
    a = write_svg(tmp_path, "a.svg", '<circle cx="0" cy="0" r="10"/>')
    b = write_svg(tmp_path, "b.svg", '<path d="M 20 0 A 10 10 0 0 1 0 0 A 10 10 0 0 1 20 0 Z"/>')
    return a, b


def lens(r: float, d: float) -> float:
    return 2 * r * r * math.acos(d / (2 * r)) - d / 2 * math.sqrt(4 * r * r - d * d)


def test_geojson_output(files: tuple[str, str]) -> None:
    a, b = files
    result = CliRunner().invoke(cli, ["intersection", a, b, "--tolerance", "1e-6"])
    assert result.exit_code == 0, result.output
    feature = json.loads(result.output)
    shape = geom.shape(feature["geometry"])
    assert shape.area == pytest.approx(lens(10, 10), abs=1e-3)
    assert shapely.is_valid(shape.to_shapely())


def test_svg_output(files: tuple[str, str], tmp_path: Path) -> None:
    a, b = files
    out = tmp_path / "out.svg"
    result = CliRunner().invoke(cli, ["union", a, b, "-o", str(out), "--tolerance", "1e-4"])
    assert result.exit_code == 0, result.output
    back = geom.curves.read_svg(out.read_text(), 1e-6)
    area = back.flatten(1e-6).area if isinstance(back, geom.curves.CurvedShape) else back.area
    assert area == pytest.approx(2 * math.pi * 100 - lens(10, 10), abs=0.05)
    # a coarser tolerance makes fewer vertices
    coarse = tmp_path / "coarse.svg"
    CliRunner().invoke(cli, ["union", a, b, "-o", str(coarse), "--tolerance", "1"])
    assert len(coarse.read_text()) < len(out.read_text()) / 10


def test_several_elements_are_their_union(tmp_path: Path) -> None:
    a = write_svg(tmp_path, "a.svg", '<rect width="10" height="10"/><rect x="5" width="10" '
                  'height="10" rx="2"/><polygon points="0,20 10,20 10,30"/>')  # fmt: skip
    b = write_svg(tmp_path, "b.svg", '<rect x="-100" y="-100" width="300" height="300"/>')
    result = CliRunner().invoke(cli, ["intersection", a, b, "--tolerance", "1e-6"])
    assert result.exit_code == 0, result.output
    corners = 2 * (4 - math.pi) / 4 * 4  # two rounded corners on the right of the second rect
    area = geom.shape(json.loads(result.output)["geometry"]).area
    assert area == pytest.approx(150 - corners + 50, abs=1e-4)


def test_bad_svg_files(tmp_path: Path) -> None:
    good = write_svg(tmp_path, "good.svg", '<circle r="1"/>')
    bad = write_svg(tmp_path, "bad.svg", '<path d="M0 0 L 1 x"/>')
    result = CliRunner().invoke(cli, ["union", good, bad])
    assert result.exit_code == 2
    assert "bad.svg" in result.output
    assert "offset 9" in result.output
    moved = write_svg(tmp_path, "moved.svg", '<g transform="scale(2)"><circle r="1"/></g>')
    result = CliRunner().invoke(cli, ["union", good, moved])
    assert result.exit_code == 2
    assert "transform" in result.output
    broken = tmp_path / "broken.svg"
    broken.write_text("<svg><path")
    result = CliRunner().invoke(cli, ["union", good, str(broken)])
    assert result.exit_code == 2
    assert "not an SVG document" in result.output
