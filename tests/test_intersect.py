"""geom.intersect: every formula run exactly on Fractions and checked by an independent
exact property (the point lies on both objects, the gap is perpendicular to both
lines, the kind agrees with an exact comparison derived another way), and on floats
against numpy."""

from __future__ import annotations

import doctest
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geom import intersect
from geom.intersect import Plane, cross, dot

SMALL = st.integers(-4, 4)
RATIONAL = st.builds(Fraction, st.integers(-40, 40), st.integers(1, 6))
V2 = st.tuples(SMALL, SMALL)
V3 = st.tuples(SMALL, SMALL, SMALL)
Q3 = st.tuples(RATIONAL, RATIONAL, RATIONAL)
NONZERO3 = V3.filter(lambda v: any(v))
NONZERO2 = V2.filter(lambda v: any(v))
FLOAT = st.floats(-100, 100, allow_nan=False)
F3 = st.tuples(FLOAT, FLOAT, FLOAT)


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b, strict=True))


def cross2(a, b):
    return a[0] * b[1] - a[1] * b[0]


def on_plane(plane: Plane, point) -> bool:
    return dot(plane.normal, point) == plane.offset


FEW = settings(max_examples=60, deadline=None)
"""A small budget per property: the strategies draw small integers, where the
degenerate cases (parallel, tangent, on the plane) are frequent."""


def test_doctests() -> None:
    failures, tried = doctest.testmod(intersect, optionflags=doctest.ELLIPSIS)
    assert tried > 20
    assert failures == 0


# ------------------------------------------------------------------------ point, line, systems


@FEW
@given(Q3, Q3, NONZERO3)
def test_point_line_foot_is_perpendicular(point, line_point, direction) -> None:
    found = intersect.point_line(point, line_point, direction)
    assert dot(sub(point, found.foot), direction) == 0
    assert cross(sub(found.foot, line_point), direction) == (0, 0, 0)
    # |w x d|^2 / |d|^2: the distance by another formula
    w = sub(point, line_point)
    assert found.distance_squared == Fraction(dot(cross(w, direction), cross(w, direction))) / dot(
        direction, direction
    )
    assert found.distance == pytest.approx(math.sqrt(found.distance_squared))


@FEW
@given(V3, V3, V3, Q3)
def test_solve_3x3_exact(a, b, c, d) -> None:
    found = intersect.solve_3x3(a, b, c, d)
    assert found.determinant == round(np.linalg.det(np.array([a, b, c], dtype=float)))
    if found.kind == "singular":
        assert found.determinant == 0
        assert found.solution is None
        return
    x, y, z = found.solution
    assert tuple(x * p + y * q + z * r for p, q, r in zip(a, b, c, strict=True)) == d


@FEW
@given(F3, F3, F3, F3)
def test_solve_3x3_floats_match_numpy(a, b, c, d) -> None:
    matrix = np.array([a, b, c], dtype=float).T
    found = intersect.solve_3x3(a, b, c, d)
    if found.kind == "singular" or abs(np.linalg.det(matrix)) < 1e-3:
        return
    assert np.allclose(found.solution, np.linalg.solve(matrix, d), rtol=1e-6, atol=1e-6)


@FEW
@given(V2, NONZERO2, V2, NONZERO2)
def test_line_line_2d(p, r, q, s) -> None:
    found = intersect.line_line_2d(p, r, q, s)
    if cross2(r, s) != 0:
        assert found.kind == "point"
        assert cross2(sub(found.point, p), r) == 0
        assert cross2(sub(found.point, q), s) == 0
    elif cross2(sub(q, p), r) == 0:
        assert found.kind == "coincident"
    else:
        assert found.kind == "parallel"
        assert found.point is None


@FEW
@given(V3, NONZERO3, V3, NONZERO3)
def test_line_line_3d(p, d1, q, d2) -> None:
    found = intersect.line_line_3d(p, d1, q, d2)
    gap = sub(found.closest_first, found.closest_second)
    assert cross(sub(found.closest_first, p), d1) == (0, 0, 0)
    assert cross(sub(found.closest_second, q), d2) == (0, 0, 0)
    assert dot(gap, d2) == 0  # the foot on the second line
    normal = cross(d1, d2)
    if normal == (0, 0, 0):
        assert found.kind in ("parallel", "coincident")
        assert (found.kind == "coincident") == (cross(sub(q, p), d1) == (0, 0, 0))
    else:
        assert dot(gap, d1) == 0
        # the classic distance of skew lines, |w . (d1 x d2)| / |d1 x d2|
        w = sub(p, q)
        assert found.distance_squared == Fraction(dot(w, normal) ** 2, dot(normal, normal))
        assert (found.kind == "intersecting") == (dot(w, normal) == 0)


def test_line_line_degenerate_direction_is_an_error() -> None:
    with pytest.raises(ValueError, match="non-zero"):
        intersect.line_line_3d((0, 0, 0), (0, 0, 0), (1, 0, 0), (0, 1, 0))
    with pytest.raises(ValueError, match="3 coordinates"):
        intersect.line_line_3d((0, 0), (1, 0), (1, 0, 0), (0, 1, 0))


# ------------------------------------------------------------------------ circles


@FEW
@given(V2, st.integers(0, 4), V2, NONZERO2)
def test_circle_line(center, radius, point, direction) -> None:
    found = intersect.circle_line(center, radius, point, direction)
    # distance^2 of the centre from the line, |w x d|^2 / |d|^2, against r^2
    w = sub(point, center)
    squared = Fraction(cross2(w, direction) ** 2, dot(direction, direction))
    expected = {-1: "secant", 0: "tangent", 1: "miss"}[
        (squared > radius**2) - (squared < radius**2)
    ]
    assert found.kind == expected
    for x in found.points:
        offset = sub(x, center)
        if found.kind == "tangent":
            assert dot(offset, offset) == radius**2
        else:
            assert dot(offset, offset) == pytest.approx(radius**2, abs=1e-9)
    assert (
        len(found.points)
        == len(found.parameters)
        == {"secant": 2, "tangent": 1, "miss": 0}[expected]
    )


@FEW
@given(V2, st.integers(0, 5), V2, st.integers(0, 5))
def test_circle_circle(c1, r1, c2, r2) -> None:
    found = intersect.circle_circle(c1, r1, c2, r2)
    d2 = dot(sub(c2, c1), sub(c2, c1))
    if d2 == 0:
        assert found.kind == ("coincident" if r1 == r2 else "nested")
        return
    expected = (
        "apart"
        if d2 > (r1 + r2) ** 2
        else "nested"
        if d2 < (r1 - r2) ** 2
        else "tangent_outside"
        if d2 == (r1 + r2) ** 2
        else "tangent_inside"
        if d2 == (r1 - r2) ** 2
        else "two"
    )
    assert found.kind == expected
    for x in found.points:
        for c, r in ((c1, r1), (c2, r2)):
            squared = dot(sub(x, c), sub(x, c))
            if found.kind.startswith("tangent"):
                assert squared == r * r
            else:
                assert squared == pytest.approx(r * r, abs=1e-9)
    if found.kind == "two":
        assert found.points[0] != found.points[1]


# ------------------------------------------------------------------------ planes


PLANE = st.builds(Plane, NONZERO3, SMALL)


@FEW
@given(PLANE, PLANE)
def test_plane_plane(first, second) -> None:
    found = intersect.plane_plane(first, second)
    if cross(first.normal, second.normal) == (0, 0, 0):
        assert found.kind in ("parallel", "coincident")
        # coincident: a point of the first plane lies on the second
        k = next(i for i in range(3) if first.normal[i])
        point = [0, 0, 0]
        point[k] = Fraction(first.offset, first.normal[k])
        assert (found.kind == "coincident") == on_plane(second, point)
        return
    assert found.kind == "line"
    assert on_plane(first, found.point)
    assert on_plane(second, found.point)
    assert dot(found.direction, first.normal) == dot(found.direction, second.normal) == 0
    assert dot(found.point, found.direction) == 0  # the point nearest the origin


@FEW
@given(PLANE, PLANE, PLANE)
def test_three_planes_against_cramer(first, second, third) -> None:
    found = intersect.three_planes(first, second, third)
    # the same system by columns: x e_x-column + ... solved by solve_3x3
    columns = list(zip(first.normal, second.normal, third.normal, strict=True))
    system = intersect.solve_3x3(*columns, (first.offset, second.offset, third.offset))
    if system.kind == "singular":
        assert found.kind == "degenerate"
        return
    assert found.point == system.solution
    assert all(on_plane(p, found.point) for p in (first, second, third))


@FEW
@given(Q3, NONZERO3, PLANE)
def test_line_plane(point, direction, plane) -> None:
    found = intersect.line_plane(point, direction, plane)
    if dot(plane.normal, direction) == 0:
        assert found.kind == ("contained" if on_plane(plane, point) else "parallel")
        return
    assert found.kind == "point"
    assert on_plane(plane, found.point)
    assert cross(sub(found.point, point), direction) == (0, 0, 0)


@FEW
@given(V3, V3, PLANE)
def test_segment_plane(start, end, plane) -> None:
    found = intersect.segment_plane(start, end, plane)
    s0, s1 = plane.signed(start), plane.signed(end)
    if found.kind == "point":
        assert on_plane(plane, found.point)
        assert 0 <= found.parameter <= 1
        assert s0 * s1 <= 0
    elif found.kind == "miss":
        assert s0 * s1 > 0
        assert s0 != s1
    elif found.kind == "contained":
        assert s0 == s1 == 0
    else:
        assert s0 == s1 != 0


# ------------------------------------------------------------------------ rays


def _inside_triangle(point, a, b, c) -> bool:
    """Exact: on the triangle's plane, inside or on its edges (signed sub-areas)."""
    n = cross(sub(b, a), sub(c, a))
    return all(dot(cross(sub(q, p), sub(point, p)), n) >= 0 for p, q in ((a, b), (b, c), (c, a)))


@FEW
@given(V3, NONZERO3, V3, V3, V3)
def test_ray_triangle_against_plane_and_areas(origin, direction, a, b, c) -> None:
    if cross(sub(b, a), sub(c, a)) == (0, 0, 0):
        return
    found = intersect.ray_triangle(origin, direction, a, b, c)
    plane = Plane.from_points(a, b, c)
    meet = intersect.line_plane(origin, direction, plane)
    if meet.kind != "point":
        assert found.kind == "parallel"
        return
    expected = meet.parameter >= 0 and _inside_triangle(meet.point, a, b, c)
    assert (found.kind == "hit") == expected
    if expected:
        assert found.point == meet.point
        assert found.t == meet.parameter
        u, v = found.u, found.v
        assert found.point == tuple(
            x + u * (y - x) + v * (z - x) for x, y, z in zip(a, b, c, strict=True)
        )


@FEW
@given(V3, NONZERO3, V3, st.integers(0, 4))
def test_ray_sphere(origin, direction, center, radius) -> None:
    found = intersect.ray_sphere(origin, direction, center, radius)
    w = sub(origin, center)
    squared = Fraction(dot(cross(w, direction), cross(w, direction)), dot(direction, direction))
    foot = Fraction(-dot(w, direction), dot(direction, direction))
    if squared > radius**2:
        assert found.kind == "miss"
        return
    inside = dot(w, w) <= radius**2
    if found.kind in ("secant", "tangent"):
        assert foot >= 0 or inside
        offset = sub(found.point, center)
        assert dot(offset, offset) == pytest.approx(radius**2, abs=1e-9)
        assert (found.kind == "tangent") == (squared == radius**2)
    else:
        assert found.kind == "behind"
        assert foot < 0
        assert not inside


BOX_TRIANGLES = [
    # the 12 triangles of the unit-ish box [0, 2]^3, by face
    tri
    for axis in range(3)
    for side in (0, 2)
    for tri in (
        [
            tuple(
                side if i == axis else (corner[0] if i == (axis + 1) % 3 else corner[1])
                for i in range(3)
            )
            for corner in corners
        ]
        for corners in (((0, 0), (2, 0), (2, 2)), ((0, 0), (2, 2), (0, 2)))
    )
]


@settings(max_examples=150, deadline=None)
@given(st.tuples(*[st.integers(-3, 5)] * 3), NONZERO3)
def test_ray_box_against_its_triangles(origin, direction) -> None:
    found = intersect.ray_box(origin, direction, (0, 0, 0), (2, 2, 2))
    inside = all(0 <= x <= 2 for x in origin)
    crossed = any(
        intersect.ray_triangle(origin, direction, *tri).kind == "hit" for tri in BOX_TRIANGLES
    )
    assert (found.kind == "hit") == (inside or crossed)
    if found.kind == "hit":
        t = max(found.t_enter, 0)
        assert all(0 <= o + t * d <= 2 for o, d in zip(origin, direction, strict=True))


def test_ray_box_parallel_outside_misses() -> None:
    assert intersect.ray_box((0, 5, 0), (1, 0, 0), (0, 0, 0), (1, 1, 1)).kind == "miss"
    assert intersect.ray_box((2, 0.5, 0.5), (1, 0, 0), (0, 0, 0), (1, 1, 1)).kind == "miss"
    touching = intersect.ray_box((0, 1, 0.5), (1, 0, 0), (0, 0, 0), (1, 1, 1))
    assert touching.kind == "hit"
    assert touching.t_enter == 0
    assert touching.t_exit == 1


def test_float_inputs_give_floats() -> None:
    found = intersect.line_line_3d((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.5, 1.0, 2.0), (0, 1, 0))
    assert found.kind == "skew"
    assert found.distance == 2.0
    assert all(isinstance(x, float) for x in found.closest_first)
