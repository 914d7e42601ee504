"""Area-balanced flattening (``chords="balanced"``): vertices moved off the curves so
that each chord gives back the area it cuts off. Checked: the polyline within the
tolerance of the curve both ways by dense sampling (cusps, loops, inflections,
coincident and collinear control points, arcs, a degree-5 curve, every benchmark
shape); the area error against the exact curved area far below the on-curve
flattening's at the same tolerance; curved booleans valid (geom's validator and
shapely) with their area within the stated bound and far closer to the closed form;
curves fitted back with ``keep_curves``; the CLI's ``--chords`` and the HTTP field."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

import geom
from benchmarks.curves_cases import cases, disc
from geom import curves
from geom.cli import cli
from geom.curves import Arc, CurvedShape, Line
from tests.curve_checks import distances_to_segments
from tests.test_curves_adaptive import OPS, Segments, assert_valid, edge_samples, reference
from tests.test_curves_kernel_flatten import CORPUS, closed, segment, size_of

CASES = {case.name: case for case in cases()}


def chord_pieces(shape: CurvedShape, tolerance: float, chords: str = "balanced"):
    """Per chord of the flattening: its curve, the parameters of its piece, its two ends."""
    flat = shape.flattened(tolerance, chords=chords)
    segments = shape.all_segments()
    for ring, owners, ts in zip(flat.rings, flat.segment, flat.parameter, strict=True):
        n = len(ring)
        for i in range(n):
            j = (i + 1) % n
            owner, t0 = int(owners[i]), float(ts[i])
            t1 = float(ts[j]) if int(owners[j]) == owner and ts[j] > t0 else 1.0
            yield segments[owner], t0, t1, ring[i], ring[j]


def moved_chord_distance(curve, t0: float, t1: float, a, b, samples: int = 200) -> float:
    """By dense sampling, the Hausdorff distance between a piece of curve and a segment
    ``a -> b`` whose ends need not lie on it, both ways."""
    s = np.linspace(t0, t1, samples)
    points = curve.points_at(s)
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    forward = float(distances_to_segments(points[None], a[None], b[None]).max())
    chord = a + np.linspace(0.0, 1.0, 33)[:, None] * (b - a)
    # each chord sample against the piece's sampled polyline
    starts, ends = points[:-1], points[1:]
    near = distances_to_segments(np.broadcast_to(chord, (len(starts), *chord.shape)), starts, ends)
    return max(forward, float(near.min(axis=0).max()))


def exact_area(shape: CurvedShape) -> float:
    return float(sum(s.area() for s in shape.all_segments()))


def ring_area(rings: list[np.ndarray]) -> float:
    total = 0.0
    for ring in rings:
        x, y = ring[:, 0], ring[:, 1]
        total += 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    return total


BOUND_CASES = [
    "cubic loop",
    "cubic cusp",
    "cubic s-curve",
    "cubic inflection",
    "cubic coincident-middle",
    "cubic collinear-overshoot",
    "quadratic sharp",
    "quadratic straight",
    "rotated ellipse",
    "lagrange",
    "svg commands",
    "bowl and stem vs bar a",
    "cubic blobs 0 a",
]


@pytest.mark.parametrize("name", BOUND_CASES)
@pytest.mark.parametrize("relative", [1e-2, 1e-4])
def test_balanced_chords_stay_within_the_tolerance_both_ways(name: str, relative: float) -> None:
    shape = CORPUS[name]
    tolerance = relative * size_of(shape)
    worst = 0.0
    for curve, t0, t1, a, b in chord_pieces(shape, tolerance):
        worst = max(worst, moved_chord_distance(curve, t0, t1, a, b, samples=60))
    assert worst <= tolerance * (1 + 1e-6), (name, worst / tolerance)


@settings(max_examples=25, deadline=None)
@given(segment, st.sampled_from([1e-1, 1e-3]))
def test_random_curves_stay_within_the_tolerance(curve, tolerance: float) -> None:
    # one curve closed by a line: a chain (the flattening reads a ring's curves as one)
    shape = closed([curve])
    worst = 0.0
    for curve, t0, t1, a, b in chord_pieces(shape, tolerance):
        worst = max(worst, moved_chord_distance(curve, t0, t1, a, b, samples=40))
    assert worst <= tolerance * (1 + 1e-6)


def test_curves_outside_the_region_keep_their_vertices_on_the_curve() -> None:
    shape = geom.path(disc(0, 0, 1))
    # the region meets the upper half circle's box only
    region = curves.Box(-2, 0.5, 2, 2)
    flat = shape.flattened(1e-4, region, chords="balanced")
    ring, owners = flat.rings[0], flat.segment[0]
    assert flat.unsplit == 1
    lower = ring[owners == 1]
    assert len(lower) == 1
    # the lower half is one chord, whose ends stay where the circle has them
    np.testing.assert_array_equal(lower[0], [-1.0, 0.0])
    np.testing.assert_array_equal(ring[0], [1.0, 0.0])
    assert (np.abs(np.hypot(*ring[1:-1].T) - 1) > 0).any()


@pytest.mark.parametrize("name", ["circle", "rotated ellipse", "cubic loop", "lagrange"])
def test_vertices_move_off_the_curve_by_at_most_the_rest_of_the_tolerance(name: str) -> None:
    shape = CORPUS[name]
    tolerance = 1e-3 * size_of(shape)
    on = shape.flattened(tolerance * curves.CUT_SHARE)
    off = shape.flattened(tolerance, chords="balanced")
    # the same cuts (the balanced mode cuts to CUT_SHARE of the tolerance) ...
    assert on.segments == off.segments
    for r0, r1 in zip(on.rings, off.rings, strict=True):
        moved = np.hypot(*(r1 - r0).T)
        # ... with the vertices moved by at most the rest, and most of them moved
        assert moved.max() <= (1 - curves.CUT_SHARE) * tolerance * (1 + 1e-9)
        assert (moved > 0).mean() > 0.5


def test_straight_pieces_and_polygons_do_not_move() -> None:
    square = geom.path("M0 0 H2 V2 H0 Z")
    flat = square.flattened(1e-3, chords="balanced")
    np.testing.assert_array_equal(flat.rings[0], [[0, 0], [2, 0], [2, 2], [0, 2]])
    straight = CORPUS["quadratic straight"].flattened(1e-3, chords="balanced")
    assert ring_area(straight.rings) == 0.0


AREA_CASES = ["circle", "rotated ellipse", "cubic loop", "cubic cusp", "lagrange"] + [
    f"{case} {side}"
    for case in ("cubic blobs 1", "bowl and stem vs bar", "rounded square vs dots")
    for side in "ab"
]


@pytest.mark.parametrize("name", AREA_CASES)
def test_the_area_error_cancels(name: str) -> None:
    shape = CORPUS[name]
    exact = exact_area(shape)
    for relative in (1e-2, 1e-4):
        tolerance = relative * size_of(shape)
        on = abs(ring_area(shape.flattened(tolerance).rings) - exact)
        off = abs(ring_area(shape.flattened(tolerance, chords="balanced").rings) - exact)
        # float64 rounding of the area sums sets a floor far below both
        floor = 1e-12 * size_of(shape) ** 2
        assert off <= 1e-3 * on + floor, (name, relative, off, on)


@pytest.mark.parametrize("name", list(CASES))
def test_balanced_booleans_are_valid_and_within_the_bound(name: str) -> None:
    case = CASES[name]
    a, b = geom.path(case.a), geom.path(case.b)
    size = 100.0 if "r=1 " not in name + " " else 2.0
    tolerance = 1e-3 * size
    fine = tolerance / 100
    curves_ = Segments(a.flattened(fine).rings + b.flattened(fine).rings)
    for op in OPS:
        outcome = curves.boolean(op, a, b, tolerance=tolerance, chords="balanced")
        assert outcome.report.chords == "balanced"
        answer = outcome.shape
        assert_valid(answer)
        ref = reference(op, a, b, fine)
        ref_bound = 2 * fine * (a.length(1e-9) + b.length(1e-9)) + 1e-9
        assert abs(answer.area - ref.area) <= outcome.report.area_bound + ref_bound
        if answer.is_empty:
            continue
        # every point of the answer's boundary is within the tolerance of the curves
        gap = curves_.distance(edge_samples(answer, 3)).max()
        assert gap <= tolerance + fine + 1e-10, (op, gap / tolerance)


@pytest.mark.parametrize("op", OPS)
def test_the_lens_is_far_closer_to_its_closed_form(op: str) -> None:
    case = CASES["discs r=50 d=50"]
    a, b = geom.path(case.a), geom.path(case.b)
    lens = case.exact_intersection
    assert lens is not None
    area = math.pi * 50**2
    exact = {
        "intersection": lens,
        "union": 2 * area - lens,
        "difference": area - lens,
        "xor": 2 * (area - lens),
    }[op]
    for tolerance in (1e-2, 1e-4):
        on = curves.boolean(op, a, b, tolerance=tolerance)
        off = curves.boolean(op, a, b, tolerance=tolerance, chords="balanced")
        assert_valid(off.shape)
        error = abs(off.shape.area - exact)
        assert error <= off.report.area_bound
        assert error <= 0.05 * abs(on.shape.area - exact), (op, tolerance)


def test_keep_curves_fits_balanced_edges_back_by_parameter() -> None:
    a, b = geom.path(disc(0, 0, 1)), geom.path(disc(1, 0, 1))
    outcome = curves.boolean(
        "intersection", a, b, tolerance=1e-4, keep_curves=True, chords="balanced"
    )
    fitted = outcome.curved
    assert fitted is not None
    segments = fitted.all_segments()
    # the lens is four arcs (each circle's two halves meet on it), back from hundreds of
    # chords, as with the vertices on the curves
    assert outcome.report.segments > 100
    assert len(segments) == 4
    assert all(isinstance(s, Arc) for s in segments)
    on_curve = curves.boolean("intersection", a, b, tolerance=1e-4, keep_curves=True).curved
    assert on_curve is not None
    assert len(on_curve.all_segments()) == 4
    lens = 2 * math.pi / 3 - math.sqrt(3) / 2
    # the arcs' ends at the crossings are read off the chords by parameter
    assert abs(fitted.signed_area() - lens) <= outcome.report.area_bound
    union = curves.boolean("union", a, a, keep_curves=True, chords="balanced").curved
    assert union is not None
    assert not any(isinstance(s, Line) for s in union.all_segments())


def test_bad_chords_are_clear_errors() -> None:
    a = geom.path(disc(0, 0, 1))
    with pytest.raises(ValueError, match="chords must be 'on_curve' or 'balanced', got 'x'"):
        curves.boolean("union", a, a, chords="x")
    with pytest.raises(ValueError, match="chords must be"):
        a.flattened(1e-3, chords="inside")


def test_the_public_operations_take_chords() -> None:
    a, b = geom.path(disc(0, 0, 1)), geom.path(disc(1, 0, 1))
    lens = 2 * math.pi / 3 - math.sqrt(3) / 2
    on = geom.intersection(a, b, tolerance=1e-3)
    off = geom.intersection(a, b, tolerance=1e-3, chords="balanced")
    assert abs(off.area - lens) < 0.05 * abs(on.area - lens)
    outcome = geom.boolean_outcome("intersection", a, b, tolerance=1e-3, chords="balanced")
    assert outcome.shape.area == off.area


def test_the_cli_takes_chords(tmp_path) -> None:
    for name, x in (("a.svg", 0), ("b.svg", 1)):
        (tmp_path / name).write_text(
            f'<svg xmlns="http://www.w3.org/2000/svg"><circle cx="{x}" cy="0" r="1"/></svg>'
        )
    runner = CliRunner()
    areas = {}
    for chords in ("on_curve", "balanced"):
        result = runner.invoke(
            cli,
            [
                "intersection",
                str(tmp_path / "a.svg"),
                str(tmp_path / "b.svg"),
                "--tolerance",
                "0.001",
                "--chords",
                chords,
            ],
        )
        assert result.exit_code == 0, result.output
        areas[chords] = json.loads(result.output)["properties"]["area"]
    lens = 2 * math.pi / 3 - math.sqrt(3) / 2
    assert abs(areas["balanced"] - lens) < 0.05 * abs(areas["on_curve"] - lens)
    bad = runner.invoke(cli, ["intersection", "a.svg", "b.svg", "--chords", "inside"])
    assert bad.exit_code == 2


def test_the_service_takes_chords() -> None:
    from fastapi.testclient import TestClient

    from service.main import app

    client = TestClient(app)
    body = {
        "op": "intersection",
        "a": {"type": "Path", "d": disc(0, 0, 1)},
        "b": {"type": "Path", "d": disc(1, 0, 1)},
        "tolerance": 1e-3,
    }
    lens = 2 * math.pi / 3 - math.sqrt(3) / 2
    errors = {}
    for chords in ("on_curve", "balanced"):
        reply = client.post("/v1/boolean", json={**body, "chords": chords, "keep_curves": True})
        assert reply.status_code == 200, reply.text
        errors[chords] = abs(reply.json()["properties"]["area"] - lens)
        assert reply.json()["properties"]["path"].count("A") == 4
    assert errors["balanced"] < 0.05 * errors["on_curve"]
    bad = client.post("/v1/boolean", json={**body, "chords": "inside"})
    assert bad.status_code == 422
