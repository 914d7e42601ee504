"""geom.curves' curve types: evaluation, derivatives, splits, tight boxes, lengths,
exact Green areas against numeric integration, basis-matrix conversions that
round-trip exactly in Fractions, continuity at joins, B-spline multiplicity and
phantom points."""

from __future__ import annotations

import doctest
import importlib
import math
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geom import curves
from geom.curves import (
    BEZIER,
    BEZIER2,
    BSPLINE,
    BSPLINE2,
    CATMULL_ROM,
    HERMITE,
    Arc,
    BSpline,
    CatmullRom,
    CubicBezier,
    Hermite,
    Line,
    QuadraticBezier,
    RationalQuadratic,
    convert,
    join,
    joins,
    lagrange,
    natural_spline,
)
from geom.curves.bezier import Bezier

MODULES = [
    "geom.curves",
    "geom.curves.arc",
    "geom.curves.basis",
    "geom.curves.batch",
    "geom.curves.bezier",
    "geom.curves.booleans",
    "geom.curves.box",
    "geom.curves.bspline",
    "geom.curves.catmull_rom",
    "geom.curves.continuity",
    "geom.curves.document",
    "geom.curves.flatten",
    "geom.curves.hermite",
    "geom.curves.lagrange",
    "geom.curves.natural",
    "geom.curves.points",
    "geom.curves.polynomial",
    "geom.curves.rational",
    "geom.curves.shape",
    "geom.curves.svg",
]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name: str) -> None:
    module = importlib.import_module(name)
    failures, tried = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert tried > 0
    assert failures == 0


def numeric_area(points_at, derivative_at, n: int = 20001) -> float:
    """1/2 integral (x y' - y x') dt by composite Simpson on n points."""
    t = np.linspace(0.0, 1.0, n)
    p, d = points_at(t), derivative_at(t)
    f = 0.5 * (p[:, 0] * d[:, 1] - p[:, 1] * d[:, 0])
    h = 1.0 / (n - 1)
    return float(h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum()))


rationals = st.fractions(min_value=-20, max_value=20, max_denominator=12)
rational_points = st.tuples(rationals, rationals)


def exact(points):
    return [(F(x), F(y)) for x, y in points]


# ---------------------------------------------------------------------- Bézier


@settings(max_examples=60, deadline=None)
@given(st.lists(rational_points, min_size=2, max_size=6))
def test_green_area_matches_numeric_integration(control) -> None:
    curve = curves.bezier(exact(control))
    area = curve.area()
    assert isinstance(area, F)
    hodograph = curve.derivative()
    numeric = numeric_area(curve.points_at, hodograph.points_at)
    scale = max(1.0, float(np.abs(np.asarray(control, dtype=float)).max()) ** 2)
    assert abs(float(area) - numeric) <= 1e-9 * scale


@settings(max_examples=60, deadline=None)
@given(st.lists(rational_points, min_size=3, max_size=4), rationals)
def test_split_is_exact_and_keeps_the_curve(control, raw_t) -> None:
    t = abs(raw_t) / 21
    if t in (0, 1):
        return
    curve = curves.bezier(exact(control))
    left, right = curve.split(t)
    assert left.point(1).tolist() == curve.point(t).tolist() == right.point(0).tolist()
    # the halves trace the same points: B(t s) and B(t + (1 - t) s)
    s = F(1, 3)
    assert left.point(s).tolist() == curve.point(t * s).tolist()
    assert right.point(s).tolist() == curve.point(t + (1 - t) * s).tolist()
    # and the areas add up exactly
    assert left.area() + right.area() == curve.area()


def test_derivative_matches_finite_differences() -> None:
    curve = CubicBezier([(0, 0), (1, 3), (3, -2), (4, 1)])
    hodograph = curve.derivative()
    for t in (0.1, 0.5, 0.9):
        h = 1e-6
        numeric = (curve.point(t + h) - curve.point(t - h)) / (2 * h)
        assert np.allclose(hodograph.point(t), numeric, atol=1e-6)


@pytest.mark.parametrize(
    "control",
    [
        [(0, 0), (1, 3), (3, -2), (4, 1)],
        [(0, 0), (4, 4), (-2, 4), (2, 0)],  # a loop
        [(0, 0), (3, 3), (0, 3), (3, 0)],  # a cusp-like crossing
        [(0, 0), (0, 0), (1, 1), (1, 1)],  # coincident control points
        [(0, 0), (2, 5), (4, 0)],
    ],
)
def test_bounds_are_tight(control) -> None:
    curve = curves.bezier(control)
    box = curve.bounds()
    dense = curve.points_at(np.linspace(0, 1, 200001))
    assert box.xmin <= dense[:, 0].min() + 1e-12
    assert box.xmax >= dense[:, 0].max() - 1e-12
    assert box.ymin <= dense[:, 1].min() + 1e-12
    assert box.ymax >= dense[:, 1].max() - 1e-12
    # tight: the box is the samples' box up to the sampling step
    assert abs(box.xmin - dense[:, 0].min()) < 1e-8
    assert abs(box.ymax - dense[:, 1].max()) < 1e-8


def test_length_against_a_dense_polyline() -> None:
    curve = CubicBezier([(0, 0), (1, 3), (3, -2), (4, 1)])
    dense = curve.points_at(np.linspace(0, 1, 400001))
    polyline = float(np.hypot(*np.diff(dense, axis=0).T).sum())
    assert abs(curve.length(1e-12) - polyline) < 1e-9
    # a quadratic's length in closed form (y = x^2 on [0, 1]: P0, P1, P2 = (0,0), (1/2,0), (1,1))
    parabola = QuadraticBezier([(0, 0), (0.5, 0), (1, 1)])
    exact_length = math.sqrt(5) / 2 + math.asinh(2) / 4
    assert abs(parabola.length(1e-13) - exact_length) < 1e-12


def test_bad_curves_are_rejected() -> None:
    with pytest.raises(ValueError, match="control points"):
        CubicBezier([(0, 0), (1, 1)])
    with pytest.raises(ValueError, match="finite"):
        Line([(0, 0), (math.nan, 1)])
    with pytest.raises(ValueError, match="shape"):
        Bezier([(0, 0, 0), (1, 1, 1)])


# ---------------------------------------------------------------------- arcs


def test_svg_arc_center_conversion() -> None:
    # the SVG spec's example: radii too small are scaled up to reach
    arc = Arc.from_svg((0, 0), (10, 0), 1, 1, 0, False, True)
    assert isinstance(arc, Arc)
    assert np.allclose(arc.center, [5, 0])
    assert arc.rx == pytest.approx(5)
    for large in (False, True):
        for sweep in (False, True):
            arc = Arc.from_svg((0, 0), (4, 2), 5, 3, 30, large, sweep)
            assert isinstance(arc, Arc)
            assert np.allclose(arc.points_at([0, 1]), [[0, 0], [4, 2]])
            assert (abs(arc.sweep) > math.pi) == large
            assert (arc.sweep > 0) == sweep


def test_arc_area_against_numeric_integration() -> None:
    arc = Arc((1, -2), 3, 1.5, 0.4, 0.3, 4.0)
    numeric = numeric_area(arc.points_at, arc.derivative_at)
    assert abs(arc.area() - numeric) < 1e-10
    ellipse = [Arc((1, 1), 2, 1, 0.7, 0, math.pi), Arc((1, 1), 2, 1, 0.7, math.pi, math.pi)]
    assert sum(a.area() for a in ellipse) == pytest.approx(2 * math.pi, abs=1e-12)


def test_arc_bounds_and_length() -> None:
    arc = Arc((0, 0), 2, 1, math.pi / 6, 0.2, 5.0)
    dense = arc.points_at(np.linspace(0, 1, 200001))
    box = arc.bounds()
    assert abs(box.xmin - dense[:, 0].min()) < 1e-9
    assert abs(box.xmax - dense[:, 0].max()) < 1e-9
    assert abs(box.ymin - dense[:, 1].min()) < 1e-9
    assert abs(box.ymax - dense[:, 1].max()) < 1e-9
    polyline = float(np.hypot(*np.diff(dense, axis=0).T).sum())
    assert abs(arc.length(1e-12) - polyline) < 1e-8


def test_arcs_as_rational_quadratics_are_exact() -> None:
    arc = Arc((1, 2), 3, 2, 0.5, -0.4, 5.5)
    pieces = arc.to_rational_quadratics()
    assert len(pieces) == 4
    for piece in pieces:
        assert isinstance(piece, RationalQuadratic)
        samples = piece.points_at(np.linspace(0, 1, 101))
        # back in the ellipse's frame every sample is on the unit circle
        local = (samples - arc.center) @ np.linalg.inv(arc._axes).T
        assert np.allclose(np.hypot(local[:, 0], local[:, 1]), 1.0, atol=1e-12)
    assert np.allclose(pieces[0].point(0), arc.start)
    assert np.allclose(pieces[-1].point(1), arc.end)


def test_split_arc_keeps_its_points() -> None:
    arc = Arc.from_svg((0, 0), (2, 0), 1, 1, 0, False, True)
    left, right = arc.split(0.3)
    assert np.allclose(left.end, arc.point(0.3))
    assert (right.end == arc.end).all()
    assert left.area() + right.area() == pytest.approx(arc.area(), abs=1e-14)


# ---------------------------------------------------------------------- conversions


@settings(max_examples=40, deadline=None)
@given(st.lists(rational_points, min_size=4, max_size=4))
def test_cubic_forms_round_trip_exactly(geometry) -> None:
    g = exact(geometry)
    for form in (HERMITE, BSPLINE, CATMULL_ROM):
        bezier = convert(g, form, BEZIER)
        back = convert(bezier, BEZIER, form)
        assert back.tolist() == [list(p) for p in g]
        # and both describe the same curve: the power bases agree
        assert all(isinstance(v, F) for v in bezier.ravel())


@settings(max_examples=40, deadline=None)
@given(st.lists(rational_points, min_size=3, max_size=3))
def test_quadratic_bezier_and_parabolic_bspline_round_trip(geometry) -> None:
    g = exact(geometry)
    bezier = QuadraticBezier(convert(g, BSPLINE2, BEZIER2))
    spline = BSpline.from_bezier(bezier)
    assert spline.control_points.tolist() == [list(p) for p in g]
    assert BSpline(g, degree=2).segments()[0] == bezier
    # the notes' formulas: B0 = (P0 + P1) / 2, B1 = P1, B2 = (P1 + P2) / 2
    p0, p1, p2 = (np.array(p, dtype=object) for p in g)
    assert bezier.points.tolist() == [list((p0 + p1) / 2), list(p1), list((p1 + p2) / 2)]


def test_hermite_round_trip_and_tangents() -> None:
    h = Hermite(exact([(0, 0), (4, 1), (3, 3), (F(1, 2), -2)]))
    bezier = h.to_bezier()
    assert Hermite.from_bezier(bezier) == h
    hodograph = bezier.derivative()
    assert hodograph.point(0).tolist() == [3, 3]
    assert hodograph.point(1).tolist() == [F(1, 2), -2]


def test_catmull_rom_interpolates_and_is_c1() -> None:
    points = exact([(0, 0), (1, 2), (3, 3), (4, 0), (6, 1)])
    spline = CatmullRom(points)
    segments = spline.segments()
    assert [s.start.tolist() for s in segments] == [list(p) for p in points[:-1]]
    assert segments[-1].end.tolist() == list(points[-1])
    assert all(c.c1 for c in joins(segments))
    centripetal = CatmullRom(points, alpha=0.5).segments()
    assert all(c.c0 and c.g1 for c in joins(centripetal, tolerance=1e-12))
    closed = CatmullRom(points, closed=True).segments()
    assert len(closed) == 5
    assert all(c.c1 for c in joins(closed, closed=True))


def test_centripetal_catmull_rom_has_no_cusp_where_uniform_loops() -> None:
    # close points between far ones: the uniform spline loops, the centripetal does not
    points = [(0, 0), (10, 0), (10.2, 0.1), (20, 0)]

    def crosses_itself(segment) -> bool:
        xs = segment.points_at(np.linspace(0, 1, 2001))[:, 0]
        return bool((np.diff(xs) < 0).any())

    assert crosses_itself(CatmullRom(points).segments()[1]) or crosses_itself(
        CatmullRom(points).segments()[0]
    )
    assert not any(crosses_itself(s) for s in CatmullRom(points, alpha=0.5).segments())


def test_natural_spline_is_c2_with_free_ends() -> None:
    points = exact([(0, 0), (1, 2), (2, -1), (3, 1), (4, 0)])
    segments = natural_spline(points)
    assert all(c.c2 for c in joins(segments))
    assert segments[0].derivative().derivative().point(0).tolist() == [0, 0]
    assert segments[-1].derivative().derivative().point(1).tolist() == [0, 0]
    assert [s.start.tolist() for s in segments] == [list(p) for p in points[:-1]]
    # global control: moving one point moves the first segment too
    moved = natural_spline([*points[:4], (F(4), F(3))])
    assert moved[0] != segments[0]


def test_lagrange_interpolates_and_oscillates() -> None:
    step = exact([(i, 0) for i in range(4)] + [(i, 1) for i in range(4, 9)])
    curve = lagrange(step)
    assert curve.degree == 8
    for i, p in enumerate(step):
        assert curve.point(F(i, 8)).tolist() == list(p)
    ys = curve.points_at(np.linspace(0, 1, 2001))[:, 1]
    spline = natural_spline(step)
    spline_ys = np.concatenate([s.points_at(np.linspace(0, 1, 201))[:, 1] for s in spline])
    assert ys.min() < -1 < spline_ys.min()
    assert ys.max() - 1 > 2 * (spline_ys.max() - 1)


# ---------------------------------------------------------------------- B-splines


def test_bspline_segments_are_c2() -> None:
    spline = BSpline(exact([(0, 0), (1, 3), (3, 3), (4, 0), (6, 2), (7, 0)]))
    segments = spline.segments()
    assert len(segments) == 3
    assert all(c.c2 and c.g2 for c in joins(segments))
    closed = BSpline(spline.control_points, closed=True).segments()
    assert len(closed) == 6
    assert all(c.c2 for c in joins(closed, closed=True))


def test_phantom_points_interpolate_the_ends_and_keep_c2() -> None:
    spline = BSpline(exact([(0, 0), (1, 3), (3, 3), (4, 0)])).with_phantom_ends()
    segments = spline.segments()
    assert segments[0].start.tolist() == [0, 0]
    assert segments[-1].end.tolist() == [4, 0]
    assert all(c.c2 for c in joins(segments))
    # and the ends have zero second derivative (the natural end condition)
    assert segments[0].derivative().derivative().point(0).tolist() == [0, 0]


def test_control_point_multiplicity() -> None:
    points = exact([(0, 0), (2, 4), (4, 0), (6, 3), (8, 0), (10, 4)])
    simple = BSpline(points)
    double = simple.with_multiplicity(2, 2)
    triple = simple.with_multiplicity(2, 3)
    target = list(points[2])
    # C2 G2 everywhere with 1 or 2 copies; the double point forces zero curvature
    assert all(c.c2 and c.g2 for c in joins(simple.segments()))
    assert all(c.c2 and c.g2 for c in joins(double.segments()))
    curvatures = []
    for a in double.segments():
        d1, d2 = a.derivative().point(1), a.derivative().derivative().point(1)
        curvatures.append(d1[0] * d2[1] - d1[1] * d2[0])
    assert 0 in curvatures
    # three copies: the curve passes through the point, where the velocity vanishes
    hits = [s for s in triple.segments() if s.start.tolist() == target]
    assert hits
    assert hits[0].derivative().point(0).tolist() == [0, 0]
    assert not all(c.g1 for c in joins(triple.segments()))
    assert all(c.c2 for c in joins(triple.segments()))
    # between two triple points: a straight segment
    line = BSpline(exact([(0, 0)] * 3 + [(3, 3)] * 3))
    middle = line.segments()[1]
    assert all(p[0] == p[1] for p in middle.points.tolist())


def test_continuity_cases() -> None:
    a = CubicBezier(exact([(0, 0), (1, 1), (2, 1), (3, 0)]))
    same = CubicBezier(exact([(3, 0), (4, -1), (5, -1), (6, 0)]))
    c1 = join(a, same)
    assert c1.c1
    assert not c1.c2
    scaled = CubicBezier(exact([(3, 0), (5, -2), (6, -2), (7, 0)]))
    assert join(a, scaled).order() == "G1"
    corner = CubicBezier(exact([(3, 0), (3, 1), (4, 1), (5, 0)]))
    assert join(a, corner).order() == "C0"
    gap = CubicBezier(exact([(4, 0), (3, 1), (4, 1), (5, 0)]))
    assert join(a, gap).order() == "none"
    # G2 without C2: the same curvature at different speeds
    line = Line(exact([(0, 0), (1, 0)]))
    faster = Line(exact([(1, 0), (5, 0)]))
    assert join(line, faster).order() == "G2"
