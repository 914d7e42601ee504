"""Bézier curves of any degree: lines (1), quadratics (2), cubics (3) and the
higher-degree curves Lagrange interpolation makes.

A Bézier of degree ``n`` with control points ``P_0..P_n`` is
``B(t) = sum_i C(n, i) t^i (1 - t)^(n - i) P_i`` for ``t`` in ``[0, 1]``.

Examples
--------
>>> from fractions import Fraction as F
>>> c = CubicBezier([(0, 0), (0, 1), (1, 1), (1, 0)])
>>> c.point(0.5).tolist(), c.bounds()
([0.5, 0.75], Box(xmin=0.0, ymin=0.0, xmax=1.0, ymax=0.75))
>>> exact = QuadraticBezier([(F(0), F(0)), (F(1), F(2)), (F(2), F(0))])
>>> exact.area()  # with the closing chord: 2/3 of the base times the height
Fraction(-4, 3)
>>> left, right = exact.split(F(1, 2))
>>> left.points[-1].tolist()
[Fraction(1, 1), Fraction(1, 1)]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import pairwise
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from geom.curves import flatten
from geom.curves.box import Box
from geom.curves.points import Points, as_points, is_exact, scalar, to_float
from geom.curves.polynomial import bezier_to_power, green_area, integrate

__all__ = ["Bezier", "CubicBezier", "Line", "QuadraticBezier", "bezier"]


@dataclass(frozen=True, eq=False)
class Bezier:
    """A Bézier curve of any degree (``len(points) - 1``).

    Parameters
    ----------
    points : array_like, shape (n + 1, 2)
        The control points; Fractions keep every construction exact.

    Examples
    --------
    >>> Bezier([(0, 0), (1, 2), (2, 2), (3, 0), (4, 1)]).degree
    4
    """

    points: Points
    DEGREE: ClassVar[int | None] = None
    """The degree a subclass requires (``None``: any)."""

    def __post_init__(self) -> None:
        points = as_points(self.points)
        if len(points) < 2:
            raise ValueError("a Bézier needs at least two control points")
        if self.DEGREE is not None and len(points) != self.DEGREE + 1:
            raise ValueError(
                f"{type(self).__name__} takes {self.DEGREE + 1} control points, got {len(points)}"
            )
        object.__setattr__(self, "points", points)

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Bezier)
            and self.points.shape == other.points.shape
            and bool((self.points == other.points).all())
        )

    def __hash__(self) -> int:
        return hash(tuple(map(tuple, self.points.tolist())))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.points.tolist()!r})"

    @property
    def degree(self) -> int:
        """The polynomial degree, ``len(points) - 1``."""
        return len(self.points) - 1

    @property
    def start(self) -> Points:
        """``B(0) = P_0``."""
        return np.asarray(self.points[0])

    @property
    def end(self) -> Points:
        """``B(1) = P_n``."""
        return np.asarray(self.points[-1])

    def point(self, t: Any) -> Points:
        """``B(t)`` by de Casteljau's algorithm (exact for Fraction points and ``t``).

        Examples
        --------
        >>> Line([(0, 0), (2, 4)]).point(0.25).tolist()
        [0.5, 1.0]
        """
        level = list(self.points)
        while len(level) > 1:
            level = [(1 - t) * a + t * b for a, b in pairwise(level)]
        return np.asarray(level[0])

    def points_at(self, ts: Any) -> NDArray[np.float64]:
        """``B(t)`` at each parameter of ``ts``, in float64 (vectorised).

        Examples
        --------
        >>> Line([(0, 0), (2, 4)]).points_at([0, 0.5, 1]).tolist()
        [[0.0, 0.0], [1.0, 2.0], [2.0, 4.0]]
        """
        parameters = np.asarray(ts, dtype=np.float64)
        level = np.broadcast_to(to_float(self.points), (len(parameters), *self.points.shape))
        t = parameters[:, None, None]
        while level.shape[1] > 1:
            level = (1 - t) * level[:, :-1] + t * level[:, 1:]
        return np.array(level[:, 0])

    def derivative(self) -> Bezier:
        """The hodograph ``B'``: degree ``n - 1``, control points ``n (P_{i+1} - P_i)``.

        A line's derivative is a constant, returned as a degree-0 curve of two
        equal points, so ``point`` still works on it.

        Examples
        --------
        >>> QuadraticBezier([(0, 0), (1, 2), (2, 0)]).derivative().points.tolist()
        [[2.0, 4.0], [2.0, -4.0]]
        """
        steps = self.degree * (self.points[1:] - self.points[:-1])
        if len(steps) == 1:
            steps = np.concatenate([steps, steps])
        return Bezier(steps)

    def split(self, t: Any) -> tuple[Bezier, Bezier]:
        """The curve cut at ``t`` into ``[0, t]`` and ``[t, 1]`` (de Casteljau).

        Examples
        --------
        >>> left, right = Line([(0, 0), (4, 0)]).split(0.25)
        >>> left.end.tolist(), right.start.tolist()
        ([1.0, 0.0], [1.0, 0.0])
        """
        level = list(self.points)
        left, right = [level[0]], [level[-1]]
        while len(level) > 1:
            level = [(1 - t) * a + t * b for a, b in pairwise(level)]
            left.append(level[0])
            right.append(level[-1])
        kind = type(self)
        return kind(np.array(left)), kind(np.array(right[::-1]))

    def subsegment(self, t0: Any, t1: Any) -> Bezier:
        """The piece of the curve between parameters ``t0 < t1``, as a curve of its own.

        Examples
        --------
        >>> Line([(0, 0), (4, 0)]).subsegment(0.25, 0.5).points.tolist()
        [[1.0, 0.0], [2.0, 0.0]]
        """
        if t1 == 1:
            return self.split(t0)[1]
        head = self.split(t1)[0]
        return head if t0 == 0 else head.split(t0 / t1)[1]

    def reversed(self) -> Bezier:
        """The same curve traced from end to start.

        Examples
        --------
        >>> Line([(0, 0), (1, 0)]).reversed().points.tolist()
        [[1.0, 0.0], [0.0, 0.0]]
        """
        return type(self)(self.points[::-1])

    def extrema(self) -> list[float]:
        """Parameters in ``(0, 1)`` where ``x'`` or ``y'`` is zero (the roots of the hodograph).

        Examples
        --------
        >>> QuadraticBezier([(0, 0), (1, 2), (2, 0)]).extrema()
        [0.5]
        """
        if self.degree < 2:
            return []
        power = bezier_to_power(to_float(self.derivative().points))
        found: set[float] = set()
        for axis in (0, 1):
            coefficients = [float(c[axis]) for c in power]
            found.update(t for t in _roots(coefficients) if 0 < t < 1)
        return sorted(found)

    def control_box(self) -> Box:
        """The box of the control points: it holds the curve (convex hull property).

        Examples
        --------
        >>> QuadraticBezier([(0, 0), (1, 2), (2, 0)]).control_box().ymax
        2.0
        """
        return Box.of_points(to_float(self.points))

    def bounds(self) -> Box:
        """The tight axis-aligned box: the end points and the extrema of ``x`` and ``y``.

        Examples
        --------
        >>> QuadraticBezier([(0, 0), (1, 2), (2, 0)]).bounds()
        Box(xmin=0.0, ymin=0.0, xmax=2.0, ymax=1.0)
        """
        ts = [0.0, *self.extrema(), 1.0]
        return Box.of_points(self.points_at(ts))

    def length(self, tolerance: float = 1e-10) -> float:
        """Arc length ``integral_0^1 |B'(t)| dt`` by adaptive Gauss-Legendre to ``tolerance``.

        Examples
        --------
        >>> round(Line([(0, 0), (3, 4)]).length(), 12)
        5.0
        """
        hodograph = self.derivative()

        def speed(ts: NDArray[np.float64]) -> NDArray[np.float64]:
            velocity = hodograph.points_at(ts)
            return np.asarray(np.hypot(velocity[:, 0], velocity[:, 1]))

        return integrate(speed, 0.0, 1.0, flatten.check_tolerance(tolerance))

    def area(self) -> Any:
        """The curve's exact contribution ``1/2 integral (x dy - y dx)`` to an enclosed area.

        Summed over the curves of a closed path it is the path's signed area
        (Green's theorem), positive counter-clockwise; exact Fraction for
        Fraction points.

        Examples
        --------
        >>> Line([(1, 0), (0, 1)]).area()
        0.5
        """
        return scalar(green_area(bezier_to_power(self.points)))

    def flatten_parameters(self, tolerance: float) -> NDArray[np.float64]:
        """Parameters where the polyline of :meth:`flatten` meets the curve.

        Examples
        --------
        >>> Line([(0, 0), (1, 1)]).flatten_parameters(0.1).tolist()
        [0.0, 1.0]
        """
        return flatten.bezier_parameters(to_float(self.points), tolerance)

    def flatten(self, tolerance: float) -> NDArray[np.float64]:
        """A polyline from start to end within ``tolerance`` (Hausdorff) of the curve.

        Its vertices lie on the curve; see :mod:`geom.curves.flatten` for the
        bound and the method.

        Examples
        --------
        >>> CubicBezier([(0, 0), (0, 1), (1, 1), (1, 0)]).flatten(0.1).shape
        (4, 2)
        """
        return self.points_at(self.flatten_parameters(tolerance))

    @property
    def exact(self) -> bool:
        """Whether the control points are Fractions."""
        return is_exact(self.points)


def _roots(coefficients: list[float]) -> list[float]:
    """Real roots of ``sum c_k t^k``: closed form up to degree 2, numpy beyond."""
    while coefficients and coefficients[-1] == 0:
        coefficients = coefficients[:-1]
    if len(coefficients) <= 1:
        return []
    if len(coefficients) == 2:
        return [-coefficients[0] / coefficients[1]]
    if len(coefficients) == 3:
        c, b, a = coefficients
        disc = b * b - 4 * a * c
        if disc < 0:
            return []
        root = math.sqrt(disc)
        # the stable pair: q = -(b + sign(b) root) / 2, roots q / a and c / q
        q = -(b + math.copysign(root, b)) / 2
        return [q / a] + ([c / q] if q != 0 else [])
    return [float(r.real) for r in np.roots(coefficients[::-1]) if abs(r.imag) < 1e-12]


class Line(Bezier):
    """A straight segment: a Bézier of degree 1.

    Examples
    --------
    >>> round(Line([(0, 0), (1, 0)]).length(), 12)
    1.0
    """

    DEGREE = 1


class QuadraticBezier(Bezier):
    """A quadratic Bézier: start, one control point, end.

    Examples
    --------
    >>> QuadraticBezier([(0, 0), (1, 1), (2, 0)]).point(0.5).tolist()
    [1.0, 0.5]
    """

    DEGREE = 2


class CubicBezier(Bezier):
    """A cubic Bézier: start, two control points, end.

    Examples
    --------
    >>> CubicBezier([(0, 0), (1, 1), (2, 1), (3, 0)]).degree
    3
    """

    DEGREE = 3


def bezier(points: Any) -> Bezier:
    """The Bézier class named after the degree of ``points`` (Line, QuadraticBezier, ...).

    Examples
    --------
    >>> type(bezier([(0, 0), (1, 1), (2, 0)])).__name__
    'QuadraticBezier'
    """
    given = as_points(points)
    kind = {2: Line, 3: QuadraticBezier, 4: CubicBezier}.get(len(given), Bezier)
    return kind(given)
