"""Continuity at the joins of a composite curve: parametric (C⁰, C¹, C²: equal
derivatives) against geometric (G¹: tangents in the same direction; G²: that and
equal curvature).

Exact for Fraction control points: G¹ compares directions by cross and dot
products, and G² compares squared curvatures cross-multiplied
(``k = (d1 x d2) / |d1|^3``, so ``k_a = k_b`` iff the signs agree and
``(d1a x d2a)^2 |d1b|^6 = (d1b x d2b)^2 |d1a|^6``), with no square roots.
With floats, ``tolerance`` allows relative rounding.

Examples
--------
>>> from fractions import Fraction as F
>>> from geom.curves.bezier import CubicBezier
>>> a = CubicBezier([(F(0), F(0)), (F(1), F(1)), (F(2), F(1)), (F(3), F(0))])
>>> b = CubicBezier([(F(3), F(0)), (F(5), F(-2)), (F(6), F(-1)), (F(7), F(0))])
>>> join(a, b)
Continuity(c0=True, c1=False, c2=False, g1=True, g2=False)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise
from typing import Any

from geom.curves.bezier import Bezier
from geom.curves.points import cross

__all__ = ["Continuity", "join", "joins"]


@dataclass(frozen=True, slots=True)
class Continuity:
    """Which continuity conditions hold where one segment ends and the next begins.

    Examples
    --------
    >>> Continuity(True, True, True, True, True).order()
    'C2'
    """

    c0: bool
    c1: bool
    c2: bool
    g1: bool
    g2: bool

    def order(self) -> str:
        """The strongest condition: ``"C2"``, ``"C1"``, ``"G2"``, ``"G1"``, ``"C0"`` or ``"none"``.

        Examples
        --------
        >>> Continuity(True, False, False, True, False).order()
        'G1'
        """
        for name in ("c2", "c1", "g2", "g1", "c0"):
            if getattr(self, name):
                return name.upper()
        return "none"


def _close(a: Any, b: Any, tolerance: float, scale: Any) -> bool:
    if tolerance == 0:
        return bool(a == b)
    return bool(abs(a - b) <= tolerance * scale)


def _vectors_equal(u: Any, v: Any, tolerance: float) -> bool:
    scale = max(abs(u[0]), abs(u[1]), abs(v[0]), abs(v[1]), 1e-300)
    return _close(u[0], v[0], tolerance, scale) and _close(u[1], v[1], tolerance, scale)


def _ends(curve: Bezier, at_end: bool) -> tuple[Any, Any, Any]:
    d1 = curve.derivative()
    d2 = d1.derivative() if curve.degree >= 2 else None
    t = 1 if at_end else 0
    second = d2.point(t) if d2 is not None else 0 * curve.start
    return curve.point(t), d1.point(t), second


def join(a: Bezier, b: Bezier, tolerance: float = 0.0) -> Continuity:
    """The continuity where ``a`` ends and ``b`` starts.

    Examples
    --------
    >>> from geom.curves.bezier import Line
    >>> join(Line([(0, 0), (1, 0)]), Line([(1, 0), (3, 0)]))
    Continuity(c0=True, c1=False, c2=False, g1=True, g2=True)
    """
    pa, da, sa = _ends(a, True)
    pb, db, sb = _ends(b, False)
    c0 = _vectors_equal(pa, pb, tolerance)
    c1 = c0 and _vectors_equal(da, db, tolerance)
    c2 = c1 and _vectors_equal(sa, sb, tolerance)
    if not c0:
        return Continuity(False, False, False, False, False)
    turn, along = cross(da, db), da[0] * db[0] + da[1] * db[1]
    size = (da[0] ** 2 + da[1] ** 2) * (db[0] ** 2 + db[1] ** 2)
    g1 = bool(along > 0) and _close(turn * turn, 0 * turn, tolerance, size)
    g2 = False
    if g1:
        ka, kb = cross(da, sa), cross(db, sb)
        na, nb = da[0] ** 2 + da[1] ** 2, db[0] ** 2 + db[1] ** 2
        left, right = ka * ka * nb**3, kb * kb * na**3
        same_sign = (ka >= 0) == (kb >= 0) or (ka == 0 and kb == 0)
        scale = max(abs(left), abs(right), 1e-300)
        g2 = (same_sign or tolerance > 0) and _close(left, right, tolerance, scale)
    return Continuity(c0, c1, c2, g1, bool(g2))


def joins(
    segments: Sequence[Bezier], closed: bool = False, tolerance: float = 0.0
) -> list[Continuity]:
    """The continuity at every join of a chain of segments (and the closing join).

    Examples
    --------
    >>> from geom.curves.bspline import BSpline
    >>> spline = BSpline([(0, 0), (1, 2), (2, 0), (3, 2), (4, 0)])
    >>> [c.order() for c in joins(spline.segments(), tolerance=1e-12)]
    ['C2']
    """
    pairs = list(pairwise(segments))
    if closed and segments:
        pairs.append((segments[-1], segments[0]))
    return [join(a, b, tolerance) for a, b in pairs]
