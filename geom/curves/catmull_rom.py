"""Catmull-Rom splines through points: uniform (the basis matrix, exact in
rationals) and centripetal (knot spacing ``|P_{i+1} - P_i|^(1/2)``, which never
forms cusps or self-intersections inside a segment; Yuksel, Schaefer and Keyser,
"Parameterization and applications of Catmull-Rom curves", 2011).

Each segment from ``P_i`` to ``P_{i+1}`` is a cubic Bézier; the tangent at
``P_i`` is that of the Barry-Goldman pyramid on knots ``t_{i-1}..t_{i+2}``,
which for uniform knots is ``(P_{i+1} - P_{i-1}) / 2``. An open spline passes
through every point: phantom ends ``2 P_0 - P_1`` and ``2 P_m - P_{m-1}`` supply
the missing neighbours.

Examples
--------
>>> from fractions import Fraction as F
>>> spline = CatmullRom([(F(0), F(0)), (F(1), F(1)), (F(2), F(0)), (F(3), F(1))])
>>> spline.segments()[1].points.tolist()[1]
[Fraction(4, 3), Fraction(1, 1)]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geom.curves.basis import BEZIER, CATMULL_ROM, convert
from geom.curves.bezier import CubicBezier
from geom.curves.points import Points, as_points, is_exact, to_float

__all__ = ["CatmullRom"]


@dataclass(frozen=True, eq=False)
class CatmullRom:
    """A Catmull-Rom spline through ``points``.

    Parameters
    ----------
    points : array_like, shape (m + 1, 2)
        At least two points; repeated consecutive points are merged.
    alpha : float
        Knot exponent: 0 uniform, 0.5 centripetal, 1 chordal.
    closed : bool
        Join the last point back to the first.

    Examples
    --------
    >>> len(CatmullRom([(0, 0), (1, 0), (1, 1), (0, 1)], closed=True).segments())
    4
    """

    points: Points
    alpha: float = 0.0
    closed: bool = False

    def __post_init__(self) -> None:
        points = as_points(self.points)
        keep = [0] + [i for i in range(1, len(points)) if (points[i] != points[i - 1]).any()]
        points = points[keep]
        if self.closed and len(points) > 1 and (points[0] == points[-1]).all():
            points = points[:-1]
        if len(points) < 2:
            raise ValueError("a Catmull-Rom spline needs two distinct points")
        object.__setattr__(self, "points", points)

    def _windows(self) -> list[Points]:
        p = self.points
        if self.closed:
            ring = np.concatenate([p[-1:], p, p[:2]])
        else:
            ring = np.concatenate([(2 * p[0] - p[1])[None], p, (2 * p[-1] - p[-2])[None]])
        count = len(p) if self.closed else len(p) - 1
        return [ring[i : i + 4] for i in range(count)]

    def segments(self) -> list[CubicBezier]:
        """The cubic Bézier segments, ``P_i`` to ``P_{i+1}``.

        Examples
        --------
        >>> CatmullRom([(0, 0), (1, 0), (2, 0)], alpha=0.5).segments()[0].points.round(6).tolist()
        [[0.0, 0.0], [0.333333, 0.0], [0.666667, 0.0], [1.0, 0.0]]
        """
        if self.alpha == 0:
            return [CubicBezier(convert(w, CATMULL_ROM, BEZIER)) for w in self._windows()]
        return [self._segment(w) for w in self._windows()]

    def _segment(self, window: Points) -> CubicBezier:
        p = to_float(window) if not is_exact(window) else window.astype(float)
        gaps = np.hypot(*np.diff(p, axis=0).T) ** self.alpha
        gaps = np.where(gaps > 0, gaps, 1.0)
        d0, d1, d2 = gaps
        # Barry-Goldman tangents at P1 and P2, scaled to the segment's knot span d1
        m1 = (p[1] - p[0]) / d0 - (p[2] - p[0]) / (d0 + d1) + (p[2] - p[1]) / d1
        m2 = (p[2] - p[1]) / d1 - (p[3] - p[1]) / (d1 + d2) + (p[3] - p[2]) / d2
        return CubicBezier(np.array([p[1], p[1] + m1 * d1 / 3, p[2] - m2 * d1 / 3, p[2]]))
