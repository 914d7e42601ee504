"""Axis-aligned bounding boxes of curves.

Examples
--------
>>> Box(0, 0, 1, 1).union(Box(2, -1, 3, 0))
Box(xmin=0, ymin=-1, xmax=3, ymax=1)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from geom.curves.points import scalar

__all__ = ["Box"]


@dataclass(frozen=True, slots=True)
class Box:
    """The smallest axis-aligned rectangle holding a curve.

    Examples
    --------
    >>> Box(0, 0, 2, 1).intersects(Box(2, 1, 3, 3)), Box(0, 0, 1, 1).width
    (True, 1)
    """

    xmin: Any
    ymin: Any
    xmax: Any
    ymax: Any

    @property
    def width(self) -> Any:
        """``xmax - xmin``."""
        return self.xmax - self.xmin

    @property
    def height(self) -> Any:
        """``ymax - ymin``."""
        return self.ymax - self.ymin

    def union(self, other: Box) -> Box:
        """The box holding both boxes.

        Examples
        --------
        >>> Box(0, 0, 1, 1).union(Box(0, 0, 2, 0.5)).xmax
        2
        """
        return Box(
            min(self.xmin, other.xmin),
            min(self.ymin, other.ymin),
            max(self.xmax, other.xmax),
            max(self.ymax, other.ymax),
        )

    def intersects(self, other: Box) -> bool:
        """Whether the closed boxes share a point.

        Examples
        --------
        >>> Box(0, 0, 1, 1).intersects(Box(1.5, 0, 2, 1))
        False
        """
        return bool(
            self.xmin <= other.xmax
            and other.xmin <= self.xmax
            and self.ymin <= other.ymax
            and other.ymin <= self.ymax
        )

    @staticmethod
    def of_points(points: Any) -> Box:
        """The box of an ``(n, 2)`` array of points.

        Examples
        --------
        >>> import numpy as np
        >>> Box.of_points(np.array([[0.0, 1.0], [2.0, -1.0]]))
        Box(xmin=0.0, ymin=-1.0, xmax=2.0, ymax=1.0)
        """
        xs = [scalar(p[0]) for p in points]
        ys = [scalar(p[1]) for p in points]
        return Box(min(xs), min(ys), max(xs), max(ys))
