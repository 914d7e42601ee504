"""Cubic Hermite segments: end points and end tangents, converted exactly to and
from cubic Bézier (``B1 = P0 + T0 / 3``, ``B2 = P1 - T1 / 3``).

Examples
--------
>>> from fractions import Fraction as F
>>> h = Hermite([(F(0), F(0)), (F(3), F(0)), (F(3), F(3)), (F(3), F(-3))])
>>> h.to_bezier().points.tolist()[1]
[Fraction(1, 1), Fraction(1, 1)]
>>> Hermite.from_bezier(h.to_bezier()) == h
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from geom.curves.basis import BEZIER, HERMITE, convert
from geom.curves.bezier import CubicBezier
from geom.curves.points import Points, as_points

__all__ = ["Hermite"]


@dataclass(frozen=True, eq=False)
class Hermite:
    """A cubic Hermite segment with geometry ``[P0, P1, T0, T1]``.

    Evaluation and everything else go through :meth:`to_bezier`, which is exact.

    Examples
    --------
    >>> Hermite([(0, 0), (1, 0), (0, 1), (0, -1)]).point(0.5).tolist()
    [0.5, 0.25]
    """

    geometry: Points

    def __post_init__(self) -> None:
        geometry = as_points(self.geometry)
        if len(geometry) != 4:
            raise ValueError("a Hermite segment takes [P0, P1, T0, T1]")
        object.__setattr__(self, "geometry", geometry)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Hermite) and bool((self.geometry == other.geometry).all())

    def __hash__(self) -> int:
        return hash(tuple(map(tuple, self.geometry.tolist())))

    def to_bezier(self) -> CubicBezier:
        """The same curve as a cubic Bézier (``G_B = M_B^-1 M_H G_H``).

        Examples
        --------
        >>> Hermite([(0, 0), (3, 0), (3, 0), (3, 0)]).to_bezier().points.tolist()
        [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]
        """
        return CubicBezier(convert(self.geometry, HERMITE, BEZIER))

    @staticmethod
    def from_bezier(curve: CubicBezier) -> Hermite:
        """The Hermite form of a cubic Bézier (``T0 = 3 (B1 - B0)``, ``T1 = 3 (B3 - B2)``).

        Examples
        --------
        >>> Hermite.from_bezier(CubicBezier([(0, 0), (1, 1), (2, 1), (3, 0)])).geometry.tolist()
        [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [3.0, -3.0]]
        """
        return Hermite(convert(curve.points, BEZIER, HERMITE))

    def point(self, t: Any) -> Points:
        """The point at ``t``."""
        return self.to_bezier().point(t)
