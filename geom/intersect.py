"""The classic intersection formulas of points, lines, circles, planes, rays and solids.

Every function is written in plain arithmetic (``+ - * /`` and comparisons) on
sequences of numbers, so it runs on floats and, unchanged, exactly on
:class:`fractions.Fraction` (or ints): then every *decision* (parallel or not,
tangent or not, hit or miss) is exact, and so is every result that needs no square
root. Results that do need one (distances, circle and sphere crossings) are floats
computed from the exact squared quantities, which the records keep as well
(``distance_squared``, ``discriminant``).

Each result is a named record whose ``kind`` says which case happened:

==========================  ==============================================================
function                    kinds
==========================  ==============================================================
:func:`point_line`          (always a foot point)
:func:`solve_3x3`           ``"unique"``, ``"singular"``
:func:`line_line_2d`        ``"point"``, ``"parallel"``, ``"coincident"``
:func:`line_line_3d`        ``"intersecting"``, ``"skew"``, ``"parallel"``, ``"coincident"``
:func:`circle_line`         ``"secant"``, ``"tangent"``, ``"miss"``
:func:`circle_circle`       ``"two"``, ``"tangent_outside"``, ``"tangent_inside"``,
                            ``"apart"``, ``"nested"``, ``"coincident"``
:func:`plane_plane`         ``"line"``, ``"parallel"``, ``"coincident"``
:func:`three_planes`        ``"point"``, ``"degenerate"``
:func:`line_plane`          ``"point"``, ``"parallel"``, ``"contained"``
:func:`segment_plane`       ``"point"``, ``"miss"``, ``"parallel"``, ``"contained"``
:func:`ray_triangle`        ``"hit"``, ``"miss"``, ``"parallel"``
:func:`ray_sphere`          ``"secant"``, ``"tangent"``, ``"miss"``, ``"behind"``
:func:`ray_box`             ``"hit"``, ``"miss"``
==========================  ==============================================================

Lines are ``p + t d`` (a point and a direction, not necessarily unit); rays are
the same with ``t >= 0``, and their ``t`` is in units of ``d`` (the distance along
the ray is ``t |d|``). A plane is :class:`Plane`: ``normal . x = offset``.

Examples
--------
>>> from fractions import Fraction
>>> line_line_2d((0, 0), (1, 1), (0, 1), (1, -1)).point
(Fraction(1, 2), Fraction(1, 2))
>>> ray_sphere((0, 0, -5), (0, 0, 1), (0, 0, 0), 1).t_near
4.0
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Literal, TypeAlias

__all__ = [
    "CircleCircle",
    "CircleLine",
    "LineLine2D",
    "LineLine3D",
    "LinePlane",
    "LinearSystem",
    "Plane",
    "PlanePlane",
    "PointLine",
    "RayBox",
    "RaySphere",
    "RayTriangle",
    "SegmentPlane",
    "ThreePlanes",
    "circle_circle",
    "circle_line",
    "cross",
    "dot",
    "line_line_2d",
    "line_line_3d",
    "line_plane",
    "plane_plane",
    "point_line",
    "ray_box",
    "ray_sphere",
    "ray_triangle",
    "segment_plane",
    "solve_3x3",
    "three_planes",
    "triple_product",
]

Number: TypeAlias = float | Fraction
"""Any real number type with exact comparisons: float, int or Fraction."""
Vector: TypeAlias = tuple[Number, ...]
VectorLike: TypeAlias = Sequence[Number]


# ------------------------------------------------------------------------ vector algebra


def dot(a: VectorLike, b: VectorLike) -> Number:
    """The scalar product ``a . b``.

    Examples
    --------
    >>> dot((1, 2, 3), (4, 5, 6))
    32
    """
    return sum((x * y for x, y in zip(a, b, strict=True)), start=0)


def cross(a: VectorLike, b: VectorLike) -> Vector:
    """The vector product ``a x b`` of 3-vectors.

    Examples
    --------
    >>> cross((1, 0, 0), (0, 1, 0))
    (0, 0, 1)
    """
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def triple_product(a: VectorLike, b: VectorLike, c: VectorLike) -> Number:
    """``[a b c] = a . (b x c)``, the determinant of the rows ``a, b, c``.

    Examples
    --------
    >>> triple_product((1, 0, 0), (0, 1, 0), (0, 0, 1))
    1
    """
    return dot(a, cross(b, c))


def _add(a: VectorLike, b: VectorLike) -> Vector:
    return tuple(x + y for x, y in zip(a, b, strict=True))


def _sub(a: VectorLike, b: VectorLike) -> Vector:
    return tuple(x - y for x, y in zip(a, b, strict=True))


def _scale(a: VectorLike, k: Number) -> Vector:
    return tuple(x * k for x in a)


def _along(p: VectorLike, d: VectorLike, t: Number) -> Vector:
    return tuple(x + t * y for x, y in zip(p, d, strict=True))


def _cross2(a: VectorLike, b: VectorLike) -> Number:
    return a[0] * b[1] - a[1] * b[0]


def _is_zero(v: VectorLike) -> bool:
    return all(x == 0 for x in v)


def _div(a: Number, b: Number) -> Number:
    """``a / b``, exact for ints and Fractions (Python's int / int would round)."""
    if isinstance(a, int | Fraction) and isinstance(b, int | Fraction):
        return Fraction(a) / Fraction(b)
    return a / b


def _sqrt(x: Number) -> float:
    return math.sqrt(float(x))


def _check_dimension(name: str, v: VectorLike, dim: int) -> None:
    if len(v) != dim:
        raise ValueError(f"{name} must have {dim} coordinates, got {len(v)}")


def _check_direction(name: str, d: VectorLike) -> None:
    if _is_zero(d):
        raise ValueError(f"{name} must be a non-zero vector")


# ------------------------------------------------------------------------ point and line


@dataclass(frozen=True, slots=True)
class PointLine:
    """The foot of the perpendicular from a point to a line.

    Attributes
    ----------
    foot : tuple
        The nearest point of the line, ``p + parameter d``.
    parameter : number
        ``t`` of the foot: ``((q - p) . d) / (d . d)``.
    distance_squared : number
        ``|q - foot|^2`` (exact on exact input).
    distance : float
    """

    foot: Vector
    parameter: Number
    distance_squared: Number
    distance: float


def point_line(point: VectorLike, line_point: VectorLike, direction: VectorLike) -> PointLine:
    """The distance from ``point`` to the line ``line_point + t direction`` (2D or 3D).

    Examples
    --------
    >>> found = point_line((0, 2), (0, 0), (4, 0))
    >>> found.foot, found.distance
    ((Fraction(0, 1), Fraction(0, 1)), 2.0)
    """
    _check_dimension("line_point", line_point, len(point))
    _check_dimension("direction", direction, len(point))
    _check_direction("direction", direction)
    t = _div(dot(_sub(point, line_point), direction), dot(direction, direction))
    foot = _along(line_point, direction, t)
    offset = _sub(point, foot)
    squared = dot(offset, offset)
    return PointLine(foot, t, squared, _sqrt(squared))


# ------------------------------------------------------------------------ linear systems


@dataclass(frozen=True, slots=True)
class LinearSystem:
    """The solution of ``x a + y b + z c = d`` (three column vectors and a right side).

    Attributes
    ----------
    kind : {"unique", "singular"}
        ``"singular"`` when ``[a b c] = 0`` (the columns are coplanar); then
        ``solution`` is None.
    solution : tuple or None
        ``(x, y, z)``.
    determinant : number
        ``[a b c]``.
    """

    kind: Literal["unique", "singular"]
    solution: Vector | None
    determinant: Number


def solve_3x3(a: VectorLike, b: VectorLike, c: VectorLike, d: VectorLike) -> LinearSystem:
    """Solve ``x a + y b + z c = d`` by Cramer's rule in triple products.

    ``x = [d b c] / [a b c]``, ``y = [a d c] / [a b c]``, ``z = [a b d] / [a b c]``.

    Examples
    --------
    >>> solve_3x3((1, 0, 0), (0, 2, 0), (0, 0, 4), (1, 1, 1)).solution
    (Fraction(1, 1), Fraction(1, 2), Fraction(1, 4))
    >>> solve_3x3((1, 0, 0), (2, 0, 0), (0, 0, 1), (1, 1, 1)).kind
    'singular'
    """
    for name, v in (("a", a), ("b", b), ("c", c), ("d", d)):
        _check_dimension(name, v, 3)
    det = triple_product(a, b, c)
    if det == 0:
        return LinearSystem("singular", None, det)
    solution = (
        _div(triple_product(d, b, c), det),
        _div(triple_product(a, d, c), det),
        _div(triple_product(a, b, d), det),
    )
    return LinearSystem("unique", solution, det)


# ------------------------------------------------------------------------ line and line


@dataclass(frozen=True, slots=True)
class LineLine2D:
    """Where two lines of the plane meet.

    Attributes
    ----------
    kind : {"point", "parallel", "coincident"}
    point : tuple or None
        The crossing (``"point"`` only).
    t, u : number or None
        Its parameters on the first and second line.
    """

    kind: Literal["point", "parallel", "coincident"]
    point: Vector | None
    t: Number | None
    u: Number | None


def line_line_2d(p: VectorLike, r: VectorLike, q: VectorLike, s: VectorLike) -> LineLine2D:
    """The crossing of the lines ``p + t r`` and ``q + u s`` in 2D.

    ``t = (q - p) x s / (r x s)``, ``u = (q - p) x r / (r x s)`` (``x`` the 2D cross
    product). ``r x s = 0``: the lines are parallel, and coincident when ``q - p`` is
    along ``r`` too.

    Examples
    --------
    >>> line_line_2d((0, 0), (1, 0), (0, 1), (2, 0)).kind
    'parallel'
    >>> line_line_2d((0, 0), (1, 0), (5, 0), (-2, 0)).kind
    'coincident'
    """
    for name, v in (("p", p), ("r", r), ("q", q), ("s", s)):
        _check_dimension(name, v, 2)
    _check_direction("r", r)
    _check_direction("s", s)
    denominator = _cross2(r, s)
    gap = _sub(q, p)
    if denominator == 0:
        kind: Literal["parallel", "coincident"] = (
            "coincident" if _cross2(gap, r) == 0 else "parallel"
        )
        return LineLine2D(kind, None, None, None)
    t = _div(_cross2(gap, s), denominator)
    u = _div(_cross2(gap, r), denominator)
    return LineLine2D("point", _along(p, r, t), t, u)


@dataclass(frozen=True, slots=True)
class LineLine3D:
    """The closest points of two lines in space.

    Attributes
    ----------
    kind : {"intersecting", "skew", "parallel", "coincident"}
    closest_first, closest_second : tuple
        The nearest points ``p + t d1`` and ``q + u d2`` (for parallel lines, the
        first line's ``p`` and its foot on the second).
    t, u : number
    distance_squared : number
    distance : float
    """

    kind: Literal["intersecting", "skew", "parallel", "coincident"]
    closest_first: Vector
    closest_second: Vector
    t: Number
    u: Number
    distance_squared: Number
    distance: float


def line_line_3d(p: VectorLike, d1: VectorLike, q: VectorLike, d2: VectorLike) -> LineLine3D:
    """The closest points of the lines ``p + t d1`` and ``q + u d2`` in 3D.

    With ``w = p - q``, ``a = d1.d1``, ``b = d1.d2``, ``c = d2.d2``, ``d = d1.w``,
    ``e = d2.w``: ``t = (b e - c d) / (a c - b^2)``, ``u = (a e - b d) / (a c - b^2)``;
    ``a c - b^2 = |d1 x d2|^2`` is zero exactly when the lines are parallel.

    Examples
    --------
    >>> found = line_line_3d((0, 0, 0), (1, 0, 0), (0, 1, 1), (0, 1, 0))
    >>> found.kind, found.closest_first, found.distance
    ('skew', (Fraction(0, 1), Fraction(0, 1), Fraction(0, 1)), 1.0)
    """
    for name, v in (("p", p), ("d1", d1), ("q", q), ("d2", d2)):
        _check_dimension(name, v, 3)
    _check_direction("d1", d1)
    _check_direction("d2", d2)
    w = _sub(p, q)
    a, b, c = dot(d1, d1), dot(d1, d2), dot(d2, d2)
    d, e = dot(d1, w), dot(d2, w)
    denominator = a * c - b * b
    if _is_zero(cross(d1, d2)):
        t: Number = _div(0, 1) if isinstance(a, int | Fraction) else 0.0
        u = _div(e, c)
        first, second = tuple(p), _along(q, d2, u)
        gap = _sub(first, second)
        squared = dot(gap, gap)
        kind: Literal["intersecting", "skew", "parallel", "coincident"] = (
            "coincident" if squared == 0 else "parallel"
        )
        return LineLine3D(kind, first, second, t, u, squared, _sqrt(squared))
    t = _div(b * e - c * d, denominator)
    u = _div(a * e - b * d, denominator)
    first, second = _along(p, d1, t), _along(q, d2, u)
    gap = _sub(first, second)
    squared = dot(gap, gap)
    kind = "intersecting" if squared == 0 else "skew"
    return LineLine3D(kind, first, second, t, u, squared, _sqrt(squared))


# ------------------------------------------------------------------------ circles and spheres


@dataclass(frozen=True, slots=True)
class _Roots:
    discriminant: Number
    vertex: Number  # -b/a, the parameter of the foot of the centre
    a: Number


def _line_quadric(
    center: VectorLike, radius: Number, point: VectorLike, direction: VectorLike
) -> _Roots:
    """``|point + t direction - center|^2 = radius^2`` as ``a t^2 + 2 b t + c = 0``."""
    if not radius >= 0:
        raise ValueError(f"radius must be >= 0, got {radius!r}")
    _check_direction("direction", direction)
    offset = _sub(point, center)
    a = dot(direction, direction)
    b = dot(direction, offset)
    c = dot(offset, offset) - radius * radius
    return _Roots(b * b - a * c, _div(-b, a), a)


@dataclass(frozen=True, slots=True)
class CircleLine:
    """Where a line crosses a circle (2D).

    Attributes
    ----------
    kind : {"secant", "tangent", "miss"}
    points : tuple of tuples
        Two crossings (by increasing ``t``), one touching point, or none.
    parameters : tuple
        Their ``t`` on the line.
    discriminant : number
        ``b^2 - a c`` of the quadratic in ``t``: its sign decides the kind.
    """

    kind: Literal["secant", "tangent", "miss"]
    points: tuple[Vector, ...]
    parameters: tuple[Number, ...]
    discriminant: Number


def circle_line(
    center: VectorLike, radius: Number, point: VectorLike, direction: VectorLike
) -> CircleLine:
    """Where the line ``point + t direction`` meets the circle ``|x - center| = radius``.

    The tangent point is exact on exact input (``t = -b / a``); secant points carry
    the square root of the discriminant.

    Examples
    --------
    >>> circle_line((0, 0), 1, (-2, 1), (1, 0)).points
    ((Fraction(0, 1), Fraction(1, 1)),)
    >>> circle_line((0, 0), 1, (-2, 0), (1, 0)).parameters
    (1.0, 3.0)
    """
    _check_dimension("center", center, 2)
    _check_dimension("point", point, 2)
    _check_dimension("direction", direction, 2)
    roots = _line_quadric(center, radius, point, direction)
    if roots.discriminant < 0:
        return CircleLine("miss", (), (), roots.discriminant)
    if roots.discriminant == 0:
        t = roots.vertex
        return CircleLine("tangent", (_along(point, direction, t),), (t,), roots.discriminant)
    half = _sqrt(roots.discriminant) / float(roots.a)
    ts = (float(roots.vertex) - half, float(roots.vertex) + half)
    floats = tuple(float(x) for x in point), tuple(float(x) for x in direction)
    points = tuple(_along(floats[0], floats[1], t) for t in ts)
    return CircleLine("secant", points, ts, roots.discriminant)


@dataclass(frozen=True, slots=True)
class CircleCircle:
    """Where two circles meet (2D).

    Attributes
    ----------
    kind : {"two", "tangent_outside", "tangent_inside", "apart", "nested", "coincident"}
        ``"apart"``: each outside the other; ``"nested"``: one inside the other
        (concentric circles of different radii included); tangent: one common point.
    points : tuple of tuples
        Two crossings, one touching point (exact on exact input), or none.
    chord_midpoint : tuple or None
        Where the common chord crosses the line of centres (on the radical axis).
    """

    kind: Literal["two", "tangent_outside", "tangent_inside", "apart", "nested", "coincident"]
    points: tuple[Vector, ...]
    chord_midpoint: Vector | None


def circle_circle(
    center1: VectorLike, radius1: Number, center2: VectorLike, radius2: Number
) -> CircleCircle:
    """The crossings of the circles ``|x - c1| = r1`` and ``|x - c2| = r2``.

    With ``D = |c2 - c1|^2``, the chord midpoint is ``c1 + k (c2 - c1)``,
    ``k = (D + r1^2 - r2^2) / (2 D)``, and the half chord ``h`` has
    ``h^2 / D = r1^2 / D - k^2``: everything is rational until the final square
    root. The kind compares ``D`` with ``(r1 + r2)^2`` and ``(r1 - r2)^2`` exactly.

    Examples
    --------
    >>> circle_circle((0, 0), 1, (2, 0), 1).kind, circle_circle((0, 0), 1, (2, 0), 1).points
    ('tangent_outside', ((Fraction(1, 1), Fraction(0, 1)),))
    >>> found = circle_circle((0, 0), 5, (8, 0), 5)
    >>> found.kind, found.points
    ('two', ((4.0, -3.0), (4.0, 3.0)))
    """
    _check_dimension("center1", center1, 2)
    _check_dimension("center2", center2, 2)
    for name, r in (("radius1", radius1), ("radius2", radius2)):
        if not r >= 0:
            raise ValueError(f"{name} must be >= 0, got {r!r}")
    step = _sub(center2, center1)
    squared = dot(step, step)
    if squared == 0:
        kind: Literal["nested", "coincident"] = "coincident" if radius1 == radius2 else "nested"
        return CircleCircle(kind, (), None)
    outer = (radius1 + radius2) * (radius1 + radius2)
    inner = (radius1 - radius2) * (radius1 - radius2)
    k = _div(squared + radius1 * radius1 - radius2 * radius2, 2 * squared)
    middle = _along(center1, step, k)
    if squared > outer:
        return CircleCircle("apart", (), middle)
    if squared < inner:
        return CircleCircle("nested", (), middle)
    if squared == outer:
        return CircleCircle("tangent_outside", (middle,), middle)
    if squared == inner:
        return CircleCircle("tangent_inside", (middle,), middle)
    half = _sqrt(_div(radius1 * radius1, squared) - k * k)  # h / sqrt(D)
    across = (-float(step[1]) * half, float(step[0]) * half)  # perpendicular, length h
    base = tuple(float(x) for x in middle)
    return CircleCircle("two", (_sub(base, across), _add(base, across)), middle)


# ------------------------------------------------------------------------ planes


@dataclass(frozen=True, slots=True)
class Plane:
    """The plane ``normal . x = offset`` (``normal`` non-zero, not necessarily unit).

    Examples
    --------
    >>> Plane.through((0, 0, 3), (0, 0, 2))
    Plane(normal=(0, 0, 2), offset=6)
    >>> Plane.from_points((0, 0, 1), (1, 0, 1), (0, 1, 1)).offset
    1
    """

    normal: Vector
    offset: Number

    def __post_init__(self) -> None:
        _check_dimension("normal", self.normal, 3)
        _check_direction("normal", self.normal)

    @classmethod
    def through(cls, point: VectorLike, normal: VectorLike) -> Plane:
        """The plane through ``point`` with ``normal``."""
        _check_dimension("point", point, 3)
        return cls(tuple(normal), dot(normal, point))

    @classmethod
    def from_points(cls, a: VectorLike, b: VectorLike, c: VectorLike) -> Plane:
        """The plane through three points, normal ``(b - a) x (c - a)`` (``ValueError``
        when they are collinear)."""
        normal = cross(_sub(b, a), _sub(c, a))
        if _is_zero(normal):
            raise ValueError("the three points are collinear: they span no plane")
        return cls(normal, dot(normal, a))

    def signed(self, point: VectorLike) -> Number:
        """``normal . point - offset``: positive on the side the normal points to
        (``|normal|`` times the signed distance).

        Examples
        --------
        >>> Plane((0, 0, 1), 2).signed((5, 5, 3))
        1
        """
        return dot(self.normal, point) - self.offset


@dataclass(frozen=True, slots=True)
class PlanePlane:
    """Where two planes meet.

    Attributes
    ----------
    kind : {"line", "parallel", "coincident"}
    point : tuple or None
        The point of the common line nearest the origin.
    direction : tuple or None
        ``n1 x n2``.
    """

    kind: Literal["line", "parallel", "coincident"]
    point: Vector | None
    direction: Vector | None


def plane_plane(first: Plane, second: Plane) -> PlanePlane:
    """The line common to two planes.

    ``u = n1 x n2``; the line's point nearest the origin is
    ``(d1 (n2 x u) + d2 (u x n1)) / |u|^2``. ``u = 0``: parallel planes, coincident
    when ``d1 n2 = d2 n1``.

    Examples
    --------
    >>> plane_plane(Plane((0, 0, 1), 1), Plane((1, 0, 0), 2))
    PlanePlane(kind='line', point=(Fraction(2, 1), Fraction(0, 1), Fraction(1, 1)), direction=(0, 1, 0))
    >>> plane_plane(Plane((0, 0, 1), 1), Plane((0, 0, -2), -2)).kind
    'coincident'
    """  # noqa: E501
    n1, n2 = first.normal, second.normal
    u = cross(n1, n2)
    if _is_zero(u):
        same = _is_zero(_sub(_scale(n2, first.offset), _scale(n1, second.offset)))
        return PlanePlane("coincident" if same else "parallel", None, None)
    numerator = _add(_scale(cross(n2, u), first.offset), _scale(cross(u, n1), second.offset))
    length = dot(u, u)
    return PlanePlane("line", tuple(_div(x, length) for x in numerator), u)


@dataclass(frozen=True, slots=True)
class ThreePlanes:
    """The common point of three planes.

    Attributes
    ----------
    kind : {"point", "degenerate"}
        ``"degenerate"`` when the normals are coplanar (``[n1 n2 n3] = 0``: the
        planes share a line, or two are parallel, or there is no common point).
    point : tuple or None
    """

    kind: Literal["point", "degenerate"]
    point: Vector | None


def three_planes(first: Plane, second: Plane, third: Plane) -> ThreePlanes:
    """The point on three planes: the 3x3 system ``n_i . x = d_i`` in vector notation,
    ``x = (d1 (n2 x n3) + d2 (n3 x n1) + d3 (n1 x n2)) / [n1 n2 n3]``.

    Examples
    --------
    >>> three_planes(Plane((1, 0, 0), 1), Plane((0, 1, 0), 2), Plane((0, 0, 1), 3)).point
    (Fraction(1, 1), Fraction(2, 1), Fraction(3, 1))
    """
    n1, n2, n3 = first.normal, second.normal, third.normal
    det = triple_product(n1, n2, n3)
    if det == 0:
        return ThreePlanes("degenerate", None)
    total = _add(
        _add(_scale(cross(n2, n3), first.offset), _scale(cross(n3, n1), second.offset)),
        _scale(cross(n1, n2), third.offset),
    )
    return ThreePlanes("point", tuple(_div(x, det) for x in total))


@dataclass(frozen=True, slots=True)
class LinePlane:
    """Where a line meets a plane.

    Attributes
    ----------
    kind : {"point", "parallel", "contained"}
    point : tuple or None
    parameter : number or None
        ``t = (offset - n . p) / (n . d)``.
    """

    kind: Literal["point", "parallel", "contained"]
    point: Vector | None
    parameter: Number | None


def line_plane(point: VectorLike, direction: VectorLike, plane: Plane) -> LinePlane:
    """Where the line ``point + t direction`` meets ``plane``.

    Examples
    --------
    >>> line_plane((0, 0, 0), (1, 1, 2), Plane((0, 0, 1), 1)).point
    (Fraction(1, 2), Fraction(1, 2), Fraction(1, 1))
    >>> line_plane((0, 0, 1), (1, 0, 0), Plane((0, 0, 1), 1)).kind
    'contained'
    """
    _check_dimension("point", point, 3)
    _check_dimension("direction", direction, 3)
    _check_direction("direction", direction)
    rate = dot(plane.normal, direction)
    if rate == 0:
        on = plane.signed(point) == 0
        return LinePlane("contained" if on else "parallel", None, None)
    t = _div(-plane.signed(point), rate)
    return LinePlane("point", _along(point, direction, t), t)


@dataclass(frozen=True, slots=True)
class SegmentPlane:
    """Where a segment meets a plane.

    Attributes
    ----------
    kind : {"point", "miss", "parallel", "contained"}
        ``"point"`` includes an end on the plane; ``"parallel"`` is a segment
        parallel to the plane off it, ``"contained"`` one lying in it.
    point : tuple or None
    parameter : number or None
        ``t`` in ``[0, 1]`` from ``start`` to ``end``.
    """

    kind: Literal["point", "miss", "parallel", "contained"]
    point: Vector | None
    parameter: Number | None


def segment_plane(start: VectorLike, end: VectorLike, plane: Plane) -> SegmentPlane:
    """Where the segment from ``start`` to ``end`` meets ``plane``.

    The ends' signed values ``s0, s1`` decide it: opposite signs (or a zero) give
    ``t = s0 / (s0 - s1)``.

    Examples
    --------
    >>> segment_plane((0, 0, 0), (0, 0, 4), Plane((0, 0, 1), 1)).point
    (Fraction(0, 1), Fraction(0, 1), Fraction(1, 1))
    >>> segment_plane((0, 0, 0), (0, 0, 4), Plane((0, 0, 1), 5)).kind
    'miss'
    """
    _check_dimension("start", start, 3)
    _check_dimension("end", end, 3)
    s0, s1 = plane.signed(start), plane.signed(end)
    if s0 == s1:
        if s0 == 0:
            return SegmentPlane("contained", None, None)
        return SegmentPlane("parallel", None, None)
    if (s0 > 0 and s1 > 0) or (s0 < 0 and s1 < 0):
        return SegmentPlane("miss", None, None)
    t = _div(s0, s0 - s1)
    return SegmentPlane("point", _along(start, _sub(end, start), t), t)


# ------------------------------------------------------------------------ rays


@dataclass(frozen=True, slots=True)
class RayTriangle:
    """Where a ray meets a triangle (Moller and Trumbore, 1997).

    Attributes
    ----------
    kind : {"hit", "miss", "parallel"}
        ``"parallel"``: the ray is parallel to the triangle's plane (a ray lying in
        the plane is reported so too, never as a hit: it meets no area).
    point : tuple or None
    t : number or None
        The ray parameter of the hit (``>= 0``).
    u, v : number or None
        Barycentric coordinates: ``point = a + u (b - a) + v (c - a)``.
    """

    kind: Literal["hit", "miss", "parallel"]
    point: Vector | None
    t: Number | None
    u: Number | None
    v: Number | None


def ray_triangle(
    origin: VectorLike, direction: VectorLike, a: VectorLike, b: VectorLike, c: VectorLike
) -> RayTriangle:
    """The ray ``origin + t direction`` (``t >= 0``) against triangle ``a, b, c``.

    Cramer's rule on ``origin + t direction = a + u (b - a) + v (c - a)`` in triple
    products; edges and vertices count as hits, from either side.

    Examples
    --------
    >>> hit = ray_triangle((0, 0, 5), (0, 0, -1), (-1, -1, 0), (2, -1, 0), (-1, 2, 0))
    >>> hit.kind, hit.t, hit.point
    ('hit', Fraction(5, 1), (Fraction(0, 1), Fraction(0, 1), Fraction(0, 1)))
    """
    for name, vector in (
        ("origin", origin),
        ("direction", direction),
        ("a", a),
        ("b", b),
        ("c", c),
    ):
        _check_dimension(name, vector, 3)
    _check_direction("direction", direction)
    edge1, edge2 = _sub(b, a), _sub(c, a)
    p = cross(direction, edge2)
    det = dot(edge1, p)
    if det == 0:
        return RayTriangle("parallel", None, None, None, None)
    s = _sub(origin, a)
    u = _div(dot(s, p), det)
    q = cross(s, edge1)
    v = _div(dot(direction, q), det)
    t = _div(dot(edge2, q), det)
    if u < 0 or v < 0 or u + v > 1 or t < 0:
        return RayTriangle("miss", None, t, u, v)
    return RayTriangle("hit", _along(origin, direction, t), t, u, v)


@dataclass(frozen=True, slots=True)
class RaySphere:
    """Where a ray meets a sphere.

    Attributes
    ----------
    kind : {"secant", "tangent", "miss", "behind"}
        ``"behind"``: the line meets the sphere only at ``t < 0``. A ray starting
        inside the sphere is ``"secant"`` with ``t_near < 0 <= t_far``.
    t_near, t_far : number or None
        The line's parameters where it enters and leaves (equal when tangent).
    point : tuple or None
        The first point at ``t >= 0``.
    discriminant : number
    """

    kind: Literal["secant", "tangent", "miss", "behind"]
    t_near: Number | None
    t_far: Number | None
    point: Vector | None
    discriminant: Number


def ray_sphere(
    origin: VectorLike, direction: VectorLike, center: VectorLike, radius: Number
) -> RaySphere:
    """The ray ``origin + t direction`` (``t >= 0``) against the sphere ``|x - c| = r``.

    Examples
    --------
    >>> ray_sphere((0, 0, 0), (1, 0, 0), (5, 1, 0), 1).kind
    'tangent'
    >>> ray_sphere((0, 0, 0), (1, 0, 0), (-5, 0, 0), 1).kind
    'behind'
    """
    for name, v in (("origin", origin), ("direction", direction), ("center", center)):
        _check_dimension(name, v, 3)
    roots = _line_quadric(center, radius, origin, direction)
    if roots.discriminant < 0:
        return RaySphere("miss", None, None, None, roots.discriminant)
    if roots.discriminant == 0:
        t = roots.vertex
        if t < 0:
            return RaySphere("behind", t, t, None, roots.discriminant)
        return RaySphere("tangent", t, t, _along(origin, direction, t), roots.discriminant)
    half = _sqrt(roots.discriminant) / float(roots.a)
    near, far = float(roots.vertex) - half, float(roots.vertex) + half
    if far < 0:
        return RaySphere("behind", near, far, None, roots.discriminant)
    first = near if near >= 0 else far
    point = _along(tuple(float(x) for x in origin), tuple(float(x) for x in direction), first)
    return RaySphere("secant", near, far, point, roots.discriminant)


@dataclass(frozen=True, slots=True)
class RayBox:
    """Where a ray meets an axis-aligned box (the slab method, Kay and Kajiya 1986).

    Attributes
    ----------
    kind : {"hit", "miss"}
    t_enter, t_exit : number or None
        The line's parameters at entry and exit (``t_enter < 0`` when the ray
        starts inside); a ray touching only the boundary has ``t_enter == t_exit``.
    """

    kind: Literal["hit", "miss"]
    t_enter: Number | None
    t_exit: Number | None


def ray_box(origin: VectorLike, direction: VectorLike, low: VectorLike, high: VectorLike) -> RayBox:
    """The ray ``origin + t direction`` (``t >= 0``) against the box ``low <= x <= high``.

    For each axis the ray is inside the slab for ``t`` between
    ``(low_i - o_i) / d_i`` and ``(high_i - o_i) / d_i``; a zero ``d_i`` keeps it in
    the slab for every ``t`` or none. The box is hit where all three ranges overlap
    at some ``t >= 0``; its faces count.

    Examples
    --------
    >>> ray_box((-5.0, 0.5, 0.5), (1.0, 0.0, 0.0), (0, 0, 0), (1, 1, 1))
    RayBox(kind='hit', t_enter=5.0, t_exit=6.0)
    >>> ray_box((-5, 2, 0.5), (1, 0, 0), (0, 0, 0), (1, 1, 1)).kind
    'miss'
    """
    for name, v in (("origin", origin), ("direction", direction), ("low", low), ("high", high)):
        _check_dimension(name, v, 3)
    _check_direction("direction", direction)
    enter: Number = -math.inf
    leave: Number = math.inf
    for o, d, lo, hi in zip(origin, direction, low, high, strict=True):
        if d == 0:
            if o < lo or o > hi:
                return RayBox("miss", None, None)
            continue
        t1, t2 = _div(lo - o, d), _div(hi - o, d)
        if t1 > t2:
            t1, t2 = t2, t1
        enter = max(enter, t1)
        leave = min(leave, t2)
    if enter > leave or leave < 0:
        return RayBox("miss", None, None)
    return RayBox("hit", enter, leave)
