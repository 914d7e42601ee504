"""Uniform B-splines of degree 2 (parabolic) and 3, open and closed, as chains of
Bézier segments converted exactly through the basis matrices.

A uniform cubic B-spline with control points ``P_0..P_m`` has ``m - 2`` segments,
each from four consecutive points; joins are C² (and G² where the curve does not
stop). Repeating a control point pulls the curve towards it: at a double point
the joins stay C² and G², but there the second derivative is parallel to the
first, so the curvature is forced to zero (the notes' "G¹": the bend is lost);
at a triple point the velocity vanishes, so the curve passes through the point
and may turn a corner there (C² in ``t``, G⁰ only); between two triple points
the curve is the straight line. Phantom end points
``P_-1 = 2 P_0 - P_1`` make the open curve start at ``P_0`` (and end at
``P_m``) while keeping C² throughout.

Examples
--------
>>> from fractions import Fraction as F
>>> spline = BSpline([(F(0), F(0)), (F(6), F(6)), (F(12), F(0)), (F(18), F(6))])
>>> [s.start.tolist() for s in spline.segments()]
[[Fraction(6, 1), Fraction(4, 1)]]
>>> spline.with_phantom_ends().segments()[0].start.tolist()
[Fraction(0, 1), Fraction(0, 1)]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from geom.curves.basis import BEZIER, BEZIER2, BSPLINE, BSPLINE2, convert
from geom.curves.bezier import Bezier, CubicBezier, QuadraticBezier
from geom.curves.points import Points, as_points

__all__ = ["BSpline"]


@dataclass(frozen=True, eq=False)
class BSpline:
    """A uniform B-spline of ``degree`` 2 or 3 on ``control_points``.

    Parameters
    ----------
    control_points : array_like, shape (m + 1, 2)
        At least ``degree + 1`` points (``degree`` for a closed curve).
    degree : {2, 3}
    closed : bool
        Wrap the control points round: a closed curve with one segment per point.

    Examples
    --------
    >>> square = BSpline([(0, 0), (1, 0), (1, 1), (0, 1)], closed=True)
    >>> len(square.segments()), square.segments()[0].start.round(6).tolist()
    (4, [0.833333, 0.166667])
    """

    control_points: Points
    degree: int = 3
    closed: bool = False

    def __post_init__(self) -> None:
        points = as_points(self.control_points)
        if self.degree not in (2, 3):
            raise ValueError(f"uniform B-splines here are of degree 2 or 3, not {self.degree}")
        needed = self.degree if self.closed else self.degree + 1
        if len(points) < needed:
            raise ValueError(f"a degree-{self.degree} B-spline needs {needed} control points")
        object.__setattr__(self, "control_points", points)

    def _windows(self) -> list[Points]:
        points = self.control_points
        size = self.degree + 1
        if self.closed:
            points = np.concatenate([points, points[: self.degree]])
        return [points[i : i + size] for i in range(len(points) - self.degree)]

    def segments(self) -> list[Bezier]:
        """The Bézier segments, one per window of ``degree + 1`` control points.

        Examples
        --------
        >>> BSpline([(0, 0), (2, 2), (4, 0)], degree=2).segments()[0].points.tolist()
        [[1.0, 1.0], [2.0, 2.0], [3.0, 1.0]]
        """
        if self.degree == 2:
            return [QuadraticBezier(convert(w, BSPLINE2, BEZIER2)) for w in self._windows()]
        return [CubicBezier(convert(w, BSPLINE, BEZIER)) for w in self._windows()]

    @staticmethod
    def from_bezier(curve: Bezier) -> BSpline:
        """The B-spline control points of one quadratic or cubic Bézier segment.

        ``G_BS = M_BS^-1 M_B G_B``: for a quadratic ``P_0 = 2 B_0 - B_1``,
        ``P_1 = B_1``, ``P_2 = 2 B_2 - B_1``.

        Examples
        --------
        >>> BSpline.from_bezier(QuadraticBezier([(1, 1), (2, 2), (3, 1)])).control_points.tolist()
        [[0.0, 0.0], [2.0, 2.0], [4.0, 0.0]]
        """
        if curve.degree == 2:
            return BSpline(convert(curve.points, BEZIER2, BSPLINE2), degree=2)
        if curve.degree == 3:
            return BSpline(convert(curve.points, BEZIER, BSPLINE))
        raise ValueError(f"no uniform B-spline form of degree {curve.degree} here")

    def with_phantom_ends(self) -> BSpline:
        """The open spline with ``2 P_0 - P_1`` and ``2 P_m - P_{m-1}`` added at the ends.

        Its first segment starts at ``P_0`` and its last ends at ``P_m``.

        Examples
        --------
        >>> BSpline([(0, 0), (1, 1), (2, 0), (3, 1)]).with_phantom_ends().control_points[0].tolist()
        [-1.0, -1.0]
        """
        if self.closed:
            raise ValueError("a closed B-spline has no ends")
        p = self.control_points
        first = 2 * p[0] - p[1]
        last = 2 * p[-1] - p[-2]
        return BSpline(np.concatenate([first[None], p, last[None]]), self.degree)

    def with_multiplicity(self, index: int, count: int) -> BSpline:
        """The spline with control point ``index`` repeated ``count`` times in all.

        Examples
        --------
        >>> len(BSpline([(0, 0), (1, 1), (2, 0), (3, 1)]).with_multiplicity(1, 3).control_points)
        6
        """
        if count < 1:
            raise ValueError("a multiplicity is at least 1")
        p = self.control_points
        repeated = np.repeat(p[index : index + 1], count, axis=0)
        return BSpline(
            np.concatenate([p[:index], repeated, p[index + 1 :]]), self.degree, self.closed
        )

    def points_at(self, ts: Any) -> Any:
        """Points at parameters in ``[0, segments]`` (segment ``k`` covers ``[k, k + 1]``).

        Examples
        --------
        >>> BSpline([(0, 0), (2, 2), (4, 0)], degree=2).points_at([0.5]).tolist()
        [[2.0, 1.5]]
        """
        segments = self.segments()
        parameters = np.asarray(ts, dtype=np.float64)
        index = np.clip(np.floor(parameters).astype(int), 0, len(segments) - 1)
        out = np.empty((len(parameters), 2))
        for k in np.unique(index):
            mask = index == k
            out[mask] = segments[k].points_at(parameters[mask] - k)
        return out
