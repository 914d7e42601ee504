"""Booleans on curved shapes: valid outputs (geom's validator and shapely), area
error within the stated bound of exact curved areas, the flattening report, and
curves fitted back onto the answer."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

import geom
from geom import curves
from geom.curves import CurvedShape, Subpath, circle


def disc(cx: float, cy: float, r: float) -> str:
    return f"M{cx + r} {cy} A{r} {r} 0 0 1 {cx - r} {cy} A{r} {r} 0 0 1 {cx + r} {cy} Z"


def lens_area(r: float, d: float) -> float:
    """The exact area of two discs of radius r whose centres are d apart."""
    return 2 * r * r * math.acos(d / (2 * r)) - d / 2 * math.sqrt(4 * r * r - d * d)


def assert_valid(shape: geom.Shape) -> None:
    assert geom.validate(shape) == []
    assert shapely.is_valid(shape.to_shapely())


SQUARE = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2]]]}


@pytest.mark.parametrize("tolerance", [1e-1, 1e-3, 1e-6, 1e-9])
def test_two_discs_against_the_exact_lens(tolerance: float) -> None:
    a, b = geom.path(disc(0, 0, 1)), geom.path(disc(1, 0, 1))
    lens = lens_area(1, 1)
    union = 2 * math.pi - lens
    expected = {
        "intersection": lens,
        "union": union,
        "difference": math.pi - lens,
        "xor": union - lens,
    }
    for op, exact in expected.items():
        outcome = curves.boolean(op, a, b, tolerance=tolerance)
        shape = outcome.shape
        assert_valid(shape)
        error = abs(shape.area - exact)
        assert error <= outcome.report.area_bound
        # and the bound is not vacuous: it is of the order of tolerance * perimeter
        assert outcome.report.area_bound <= 3 * tolerance * 4 * math.pi
        # the flattening is inside the curves (chords of convex arcs): never larger
        if op in ("intersection", "union"):
            assert shape.area <= exact + 1e-12 * exact


def test_public_operations_take_curved_operands_and_tolerance() -> None:
    quarter = geom.intersection(geom.path(disc(0, 0, 1)), SQUARE, tolerance=1e-7)
    assert quarter.area == pytest.approx(math.pi / 4, abs=1e-6)
    assert_valid(quarter)
    mapping = {"type": "Path", "d": disc(0, 0, 1)}
    assert geom.union(mapping, SQUARE).area == pytest.approx(4 + 3 * math.pi / 4, abs=1e-2)
    hole = geom.difference(SQUARE, geom.path(disc(1, 1, 0.5)), tolerance=1e-6)
    assert hole.area == pytest.approx(4 - math.pi / 4, abs=1e-5)
    assert_valid(hole)
    assert len(hole.polygons[0]) == 2  # shell and hole
    both = geom.xor(geom.path(disc(0, 0, 1)), geom.path(disc(0, 0, 1)), tolerance=1e-3)
    assert both.is_empty
    assert geom.boolean("union", SQUARE, SQUARE, tolerance=1e-3).area == 4
    outcome = geom.boolean_outcome("intersection", mapping, SQUARE, tolerance=1e-3)
    assert outcome.shape.area == pytest.approx(math.pi / 4, abs=1e-2)


def test_cubic_glyph_with_a_counter() -> None:
    # a bowl (cubic outline) with a counter wound the other way, cut by a bar
    bowl = (
        "M0 -10 C5.523 -10 10 -5.523 10 0 C10 5.523 5.523 10 0 10 "
        "C-5.523 10 -10 5.523 -10 0 C-10 -5.523 -5.523 -10 0 -10 Z "
        "M0 -5 C-2.761 -5 -5 -2.761 -5 0 C-5 2.761 -2.761 5 0 5 "
        "C2.761 5 5 2.761 5 0 C5 -2.761 2.761 -5 0 -5 Z"
    )
    glyph = geom.path(bowl)
    exact = glyph.signed_area()
    bar = {"type": "Polygon", "coordinates": [[[-12, -1], [12, -1], [12, 1], [-12, 1]]]}
    for tolerance in (1e-2, 1e-5):
        outcome = curves.boolean("union", glyph, bar, tolerance=tolerance)
        assert_valid(outcome.shape)
        # the bar adds the two strips of the counter (10 x 2) and the two outside (2 x 2 each)
        # minus the parts of the bowl it covers: checked against the same bar on the exact curve
        # through the invariant |A u B| + |A n B| = |A| + |B|, each within its bound (the
        # two are flattened differently: each finely only where its answer runs)
        inter = curves.boolean("intersection", glyph, bar, tolerance=tolerance)
        assert_valid(inter.shape)
        total = outcome.shape.area + inter.shape.area
        assert abs(total - (exact + 48)) <= outcome.report.area_bound + inter.report.area_bound
        flat = glyph.flatten(tolerance).area
        assert abs(flat - exact) <= 2 * tolerance * glyph.length(1e-6)


def test_report_skips_curves_far_from_the_other_operand() -> None:
    shapes = CurvedShape([Subpath(circle((x, 0), 1)) for x in (0, 10, 20)])
    small = {
        "type": "Polygon",
        "coordinates": [[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]],
    }
    outcome = curves.boolean("intersection", shapes, small, tolerance=1e-6)
    assert outcome.report.unsplit == 4  # both arcs of the two far circles
    assert outcome.report.curves == 6
    near = curves.boolean(
        "intersection", CurvedShape([Subpath(circle((0, 0), 1))]), small, tolerance=1e-6
    )
    assert outcome.report.segments == near.report.segments
    assert outcome.shape.area == pytest.approx(1.0)
    # union needs every curve
    union = curves.boolean("union", shapes, small, tolerance=1e-6)
    assert union.report.unsplit == 0
    assert union.shape.area == pytest.approx(3 * math.pi, abs=1e-4)
    # difference: the subtrahend's far curves are not needed
    minus = curves.boolean("difference", small, shapes, tolerance=1e-6)
    assert minus.report.unsplit == 4
    assert minus.shape.is_empty


def test_keep_curves_fits_the_answer_back_onto_the_arcs() -> None:
    a, b = geom.path(disc(0, 0, 1)), geom.path(disc(1, 0, 1))
    outcome = curves.boolean("intersection", a, b, tolerance=1e-4, keep_curves=True)
    fitted = outcome.curved
    assert fitted is not None
    kinds = {type(s).__name__ for s in fitted.all_segments()}
    assert kinds == {"Arc"}
    assert len(fitted.all_segments()) <= 4
    assert fitted.signed_area() == pytest.approx(lens_area(1, 1), abs=1e-3)
    data = fitted.to_svg_path(precision=6)
    assert data.count("A") == len(fitted.all_segments())
    # the fitted answer flattens again to the answer within the tolerance
    again = geom.path(data).flatten(1e-6)
    assert abs(again.area - outcome.shape.area) <= outcome.report.area_bound + 2e-6 * 4


def test_keep_curves_with_cubics_and_lines() -> None:
    drop = geom.path("M0 0 C0 4 4 4 4 0 Z")
    box = {"type": "Polygon", "coordinates": [[[2, -1], [6, -1], [6, 6], [2, 6]]]}
    outcome = curves.boolean("difference", drop, box, tolerance=1e-5, keep_curves=True)
    fitted = outcome.curved
    assert fitted is not None
    kinds = sorted(type(s).__name__ for s in fitted.all_segments())
    assert kinds.count("CubicBezier") == 1
    assert fitted.signed_area() == pytest.approx(outcome.shape.area, abs=1e-4)
    np.testing.assert_allclose(
        sorted(map(tuple, geom.path(fitted.to_svg_path()).flatten(1e-5).coords.tolist()))[0],
        [0.0, 0.0],
        atol=1e-9,
    )


def test_bad_curved_operands() -> None:
    with pytest.raises(geom.GeoJSONError, match="offset 6") as caught:
        geom.union({"type": "Path", "d": "M0 0 L"}, SQUARE)
    assert caught.value.operand == "a"
    with pytest.raises(geom.GeoJSONError, match="needs 'd'"):
        geom.union(SQUARE, {"type": "Path"})
    with pytest.raises(ValueError, match="tolerance"):
        geom.union(geom.path(disc(0, 0, 1)), SQUARE, tolerance=0)
    with pytest.raises(geom.GeoJSONError, match="fill_rule"):
        geom.union({"type": "Path", "d": "M0 0 L1 0 L0 1 Z", "fill_rule": "odd"}, SQUARE)
