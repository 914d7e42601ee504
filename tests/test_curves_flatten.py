"""Flattening: the Hausdorff bound checked by dense sampling, on ordinary curves and
on the hard ones (cusps, loops, inflections, coincident control points,
zero-length curves), with segment counts near the optimum."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geom.curves import Arc, CubicBezier, Line, QuadraticBezier, bezier, lagrange
from geom.curves.flatten import arc_steps, check_tolerance, chord_errors
from tests.curve_checks import piece_distance

HARD_CUBICS = {
    "s-curve": [(0, 0), (1, 3), (3, -2), (4, 1)],
    "loop": [(0, 0), (4, 4), (-2, 4), (2, 0)],
    "cusp": [(0, 0), (3, 3), (0, 3), (3, 0)],
    "inflection": [(0, 0), (2, 2), (2, -2), (4, 0)],
    "coincident-start": [(0, 0), (0, 0), (1, 1), (2, 0)],
    "coincident-middle": [(0, 0), (1, 1), (1, 1), (2, 0)],
    "all-coincident": [(1, 1), (1, 1), (1, 1), (1, 1)],
    "collinear-overshoot": [(0, 0), (3, 0), (-1, 0), (2, 0)],
    "tiny": [(0, 0), (1e-9, 2e-9), (2e-9, -1e-9), (3e-9, 0)],
    "huge": [(0, 0), (1e6, 3e6), (3e6, -2e6), (4e6, 1e6)],
}

HARD_QUADRATICS = {
    "arch": [(0, 0), (1, 2), (2, 0)],
    "sharp": [(0, 0), (100, 1), (0, 2)],
    "overshoot": [(0, 0), (3, 0), (1, 0)],
    "zero": [(1, 1), (1, 1), (1, 1)],
    "straight": [(0, 0), (1, 1), (2, 2)],
}


def check(curve, tolerance: float) -> int:
    ts = curve.flatten_parameters(tolerance)
    polyline = curve.flatten(tolerance)
    assert (np.diff(ts) > 0).all()
    assert ts[0] == 0
    assert ts[-1] == 1
    assert np.allclose(polyline, curve.points_at(ts))
    distance = piece_distance(curve, ts, samples=100 if len(ts) < 500 else 30)
    # sampling finds a lower bound of each piece's distance: it must be within the bound
    assert distance <= tolerance * (1 + 1e-7), (distance, tolerance)
    return len(polyline) - 1


@pytest.mark.parametrize("name", sorted(HARD_CUBICS))
@pytest.mark.parametrize("relative", [1e-1, 1e-3, 1e-6])
def test_cubic_bound(name: str, relative: float) -> None:
    curve = CubicBezier(HARD_CUBICS[name])
    size = max(curve.bounds().width, curve.bounds().height, 1e-300)
    check(curve, relative * size if size > 0 else relative)


@pytest.mark.parametrize("name", sorted(HARD_QUADRATICS))
@pytest.mark.parametrize("relative", [1e-1, 1e-3, 1e-6])
def test_quadratic_bound(name: str, relative: float) -> None:
    curve = QuadraticBezier(HARD_QUADRATICS[name])
    check(curve, relative * max(curve.bounds().width, curve.bounds().height, 1.0))


coordinates = st.floats(min_value=-100, max_value=100, allow_nan=False)
point = st.tuples(coordinates, coordinates)


@settings(max_examples=25, deadline=None)
@given(st.lists(point, min_size=3, max_size=4), st.sampled_from([1e-1, 1e-2, 1e-4]))
def test_random_curves_meet_the_bound(control, tolerance) -> None:
    check(bezier(control), tolerance)


def test_higher_degree_curves_meet_the_bound() -> None:
    curve = lagrange([(0, 0), (1, 2), (2, -1), (3, 3), (4, 0), (5, 1)])
    check(curve, 1e-3)


@pytest.mark.parametrize("tolerance", [1e-1, 1e-3, 1e-6])
def test_arc_bound_and_count(tolerance: float) -> None:
    for arc in (
        Arc((0, 0), 1, 1, 0, 0.3, 2 * math.pi),
        Arc((1, 2), 3, 0.5, 0.6, -1.0, -4.0),
        Arc((0, 0), 1e-4, 1e-4, 0, 0, math.pi),  # smaller than the tolerance
    ):
        segments = check(arc, tolerance)
        assert segments == arc_steps(arc.sweep, max(arc.rx, arc.ry), tolerance)
    # a circle: the count is the fewest equal steps whose sagitta is within tolerance
    circle = Arc((0, 0), 1, 1, 0, 0, 2 * math.pi)
    n = len(circle.flatten(tolerance)) - 1
    assert 1 - math.cos(math.pi / n) <= tolerance < 1 - math.cos(math.pi / (n - 1))


def test_counts_are_near_the_optimum() -> None:
    # a parabola arch: Levien's count is within one chord of the best uniform-error split,
    # and well under uniform subdivision in t
    arch = QuadraticBezier([(0, 0), (50, 100), (100, 0)])
    for tolerance in (1e-1, 1e-3):
        levien = len(arch.flatten(tolerance)) - 1
        uniform = math.ceil(math.sqrt(200 / (4 * tolerance)))  # |P0 - 2P1 + P2| / 4 / n^2
        assert levien <= uniform
    sharp = QuadraticBezier([(0, 0), (100, 1), (0, 2)])
    assert len(sharp.flatten(1e-2)) - 1 < math.ceil(math.sqrt(200 / 4e-2)) / 3


def test_chord_errors_bound_the_true_distance() -> None:
    curve = CubicBezier(HARD_CUBICS["loop"])
    ts = np.linspace(0, 1, 9)
    errors = chord_errors(np.asarray(curve.points, dtype=float), ts)
    for k, error in enumerate(errors):
        found = piece_distance(curve, ts[k : k + 2], samples=1000)
        assert found <= error + 1e-12
        assert found >= 0.5 * error  # and the bound is not loose


def test_zero_length_and_bad_tolerances() -> None:
    assert Line([(1, 1), (1, 1)]).flatten(1e-3).shape == (2, 2)
    assert len(CubicBezier([(1, 1)] * 4).flatten(1e-3)) == 2
    for bad in (0, -1, math.nan, math.inf):
        with pytest.raises(ValueError, match="tolerance"):
            check_tolerance(bad)
        with pytest.raises(ValueError, match="tolerance"):
            QuadraticBezier([(0, 0), (1, 1), (2, 0)]).flatten(bad)
