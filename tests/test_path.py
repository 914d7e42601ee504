"""SVG path data: every command, absolute and relative, implicit repeats, arc flags,
compact numbers; the JSON form; errors with the character offset; writing back."""

from __future__ import annotations

import math

import numpy as np
import pytest

import geom
from geom.curves import Arc, CubicBezier, Line, PathDataError, QuadraticBezier, read, read_json
from geom.errors import GeoJSONError

SQUARE = 100.0

# (path data, expected signed area) - a corpus covering every command and its
# relative form; areas worked out by hand from the closed forms
CORPUS = [
    ("M0 0 L10 0 L10 10 L0 10 Z", SQUARE),
    ("m0 0 l10 0 l0 10 l-10 0 z", SQUARE),
    ("M0 0 H10 V10 H0 Z", SQUARE),
    ("M0 0 h10 v10 h-10 z", SQUARE),
    ("M0,0 10,0 10,10 0,10z", SQUARE),  # implicit lineto after moveto
    ("m0 0 10 0 0 10 -10 0z", SQUARE),
    ("M0 0h10v10h-10z", SQUARE),
    ("M0-0L10-0L10 10L0 10Z", SQUARE),
    ("M 0 0 L 1e1 0 L 1E1 10 L 0 .1e2 Z", SQUARE),
    ("M0 0 Q5 10 10 0 Z", -100 / 3),
    ("M0 0 q5 10 10 0 z", -100 / 3),
    ("M0 0 Q5 10 10 0 T20 0 Z", 0.0),  # T mirrors: the second arch points down
    ("M0 0 q5 10 10 0 t10 0 z", 0.0),
    ("M0 0 C0 10 10 10 10 0 Z", -60.0),
    ("M0 0 c0 10 10 10 10 0 z", -60.0),
    ("M0 0 C0 10 10 10 10 0 S20 -10 20 0 Z", 0.0),
    ("M0 0 c0 10 10 10 10 0 s10 -10 10 0 z", 0.0),
    ("M0 0 S10 10 10 0 Z", None),  # S with no previous C: first control is the current point
    ("M0 0 T10 0 Z", 0.0),  # T with no previous Q: a straight line
    ("M10 0 A10 10 0 0 1 -10 0 A10 10 0 0 1 10 0 Z", 100 * math.pi),
    ("M10 0 a10 10 0 0 1 -20 0 a10 10 0 0 1 20 0 z", 100 * math.pi),
    ("M10 0 A10 10 0 1 1 -10 0 A10 10 0 1 1 10 0 Z", 100 * math.pi),
    ("M10 0a10 10 0 1110 0", None),  # compact arc flags
    ("M0 0 L1.5.5 L0 1 Z", 0.75),
    ("M0 0 L10 0 10 10 Z M2 2 L2 4 L4 4 Z", 50.0 - 2.0),  # two subpaths
    ("M0 0 L10 0 L10 10 Z m0 0 l1 0 l0 1 z", 50.5),  # relative moveto after Z starts at the start
]


@pytest.mark.parametrize(("data", "area"), CORPUS)
def test_corpus(data: str, area: float | None) -> None:
    shape = read(data)
    assert len(shape.all_segments()) > 0
    if area is not None:
        assert shape.signed_area() == pytest.approx(area, abs=1e-9)
    # writing and reading back gives the same boundary
    again = read(shape.to_svg_path())
    assert again.signed_area() == pytest.approx(shape.signed_area(), abs=1e-9)
    assert len(again.subpaths) == len(shape.subpaths)


def test_segment_types_and_reflections() -> None:
    shape = read("M0 0 C1 2 3 2 4 0 S7 -2 8 0 Q9 1 10 0 T12 0 A1 1 0 0 0 14 0 H15 V1 Z")
    kinds = [type(s).__name__ for s in shape.all_segments()]
    assert kinds == [
        "CubicBezier", "CubicBezier", "QuadraticBezier", "QuadraticBezier", "Arc", "Line",
        "Line", "Line",
    ]  # fmt: skip
    segments = shape.all_segments()
    smooth = segments[1]
    assert isinstance(smooth, CubicBezier)
    assert smooth.points[1].tolist() == [5, -2]  # 2 * (4, 0) - (3, 2)
    assert isinstance(segments[3], QuadraticBezier)
    assert segments[3].points[1].tolist() == [11, -1]  # 2 * (10, 0) - (9, 1)
    arc = segments[4]
    assert isinstance(arc, Arc)
    assert (arc.end == [14, 0]).all()


def test_arc_with_zero_radius_is_a_line() -> None:
    segments = read("M0 0 A0 5 0 0 1 10 0").all_segments()
    assert isinstance(segments[0], Line)


@pytest.mark.parametrize(
    ("data", "offset", "reason"),
    [
        ("L0 0", 0, "must start with a moveto"),
        ("  x", 2, "must start with a moveto"),
        ("M0 0 L1", 7, "expected a number"),
        ("M0 0 L1 x", 8, "expected a number"),
        ("M0 0 A1 1 0 2 0 1 1", 12, "arc flag"),
        ("M0 0 Z 3", 7, "expected a command after Z"),
        ("M0 0 L1 1 K", 10, "expected a number"),
        ("M0 0 L 1e400 0", 7, "finite"),
    ],
)
def test_errors_give_the_offset(data: str, offset: int, reason: str) -> None:
    with pytest.raises(PathDataError, match=reason) as caught:
        read(data)
    assert caught.value.offset == offset
    assert f"offset {offset}" in str(caught.value)
    assert isinstance(caught.value, GeoJSONError)
    assert isinstance(caught.value, ValueError)


def test_json_form() -> None:
    shape = read_json([["M", 0, 0], ["L", 10, 0, 10, 10], ["l", -10, 0], ["Z"]])
    assert shape.signed_area() == SQUARE
    curved = geom.path(
        [["M", 10, 0], ["A", 10, 10, 0, 0, 1, -10, 0], ["A", 10, 10, 0, 0, 1, 10, 0]]
    )
    assert curved.signed_area() == pytest.approx(100 * math.pi)
    for bad, index in (
        ([["L", 0, 0]], 0),
        ([["M", 0, 0], ["L", 1]], 1),
        ([["M", 0, 0], ["Q", 1, 2, 3, "4"]], 1),
        ([["M", 0, 0], ["X", 1, 2]], 1),
        ([["M", 0, 0], "L 1 2"], 1),
    ):
        with pytest.raises(PathDataError) as caught:
            read_json(bad)
        assert caught.value.offset == index


def test_write_round_trip_is_exact_for_bezier_paths() -> None:
    data = "M0 0C1 2 3 2 4 0Q5 -1 6 0L6 3Z"
    assert read(data).to_svg_path() == data
    assert geom.path(data).to_svg_path(precision=2) == data
    assert read("M0 0A1 1 0 0 1 2 0").to_svg_path(precision=9) == "M0 0A1 1 0 0 1 2 0"


def test_full_circle_arc_is_written_as_two() -> None:
    from geom.curves import CurvedShape, Subpath

    circle = CurvedShape([Subpath([Arc((0, 0), 1, 1, 0, 0, 2 * math.pi)])])
    data = circle.to_svg_path(precision=9)
    assert data.count("A") == 2
    assert read(data).signed_area() == pytest.approx(math.pi)


def test_evenodd_fill() -> None:
    rings = "M0 0 H10 V10 H0 Z M2 2 H8 V8 H2 Z"  # both counter-clockwise
    assert geom.path(rings).flatten(1e-3).area == pytest.approx(100)
    assert geom.path(rings, fill_rule="evenodd").flatten(1e-3).area == pytest.approx(64)
    with pytest.raises(ValueError, match="fill_rule"):
        geom.path(rings, fill_rule="positive")


def test_flatten_is_within_tolerance_of_the_exact_area() -> None:
    disc = geom.path("M10 0 A10 10 0 0 1 -10 0 A10 10 0 0 1 10 0 Z")
    for tolerance in (1e-1, 1e-3, 1e-6):
        area = disc.flatten(tolerance).area
        assert 0 < 100 * math.pi - area <= tolerance * 2 * math.pi * 10
        assert np.isfinite(area)
