"""Rational quadratic Béziers: the exact form of conic arcs (circles, ellipses).

``R(t) = ((1-t)^2 P0 + 2 w t (1-t) P1 + t^2 P2) / ((1-t)^2 + 2 w t (1-t) + t^2)``.

Examples
--------
>>> import math
>>> quarter = RationalQuadratic([(1, 0), (1, 1), (0, 1)], math.sqrt(0.5))
>>> round(float(np.hypot(*quarter.point(0.3))), 12)
1.0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["RationalQuadratic"]


@dataclass(frozen=True, eq=False)
class RationalQuadratic:
    """A rational quadratic Bézier with end weights 1 and middle weight ``weight``.

    Examples
    --------
    >>> RationalQuadratic([(0, 0), (1, 1), (2, 0)], 1.0).point(0.5).tolist()
    [1.0, 0.5]
    """

    points: NDArray[np.float64]
    weight: float

    def __post_init__(self) -> None:
        points = np.array(self.points, dtype=np.float64)
        if points.shape != (3, 2) or not np.isfinite(points).all():
            raise ValueError("a rational quadratic needs three finite 2D points")
        if not self.weight > 0:
            raise ValueError(f"the weight must be positive, got {self.weight}")
        points.setflags(write=False)
        object.__setattr__(self, "points", points)

    def points_at(self, ts: Any) -> NDArray[np.float64]:
        """``R`` at each parameter of ``ts``.

        Examples
        --------
        >>> RationalQuadratic([(0, 0), (1, 1), (2, 0)], 2.0).points_at([0, 1]).tolist()
        [[0.0, 0.0], [2.0, 0.0]]
        """
        t = np.atleast_1d(np.asarray(ts, dtype=np.float64))[:, None]
        b0, b1, b2 = (1 - t) ** 2, 2 * self.weight * t * (1 - t), t * t
        top = b0 * self.points[0] + b1 * self.points[1] + b2 * self.points[2]
        return np.asarray(top / (b0 + b1 + b2))

    def point(self, t: float) -> NDArray[np.float64]:
        """``R(t)``.

        Examples
        --------
        >>> RationalQuadratic([(0, 0), (1, 1), (2, 0)], 1.0).point(0).tolist()
        [0.0, 0.0]
        """
        return np.asarray(self.points_at([t])[0], dtype=np.float64)
