"""Lagrange interpolation: the one polynomial curve of degree ``m`` through
``m + 1`` points at equally spaced parameters, as a Bézier of degree ``m``.

It is here for completeness and as a warning: the curve is global (every point
moves all of it) and it oscillates, worse with every point added (Runge's
phenomenon). Through the 9 points of a step, ``y = 0`` then ``y = 1``, it
swings down to ``y = -1.33`` and up to ``1.23`` between the nodes, where the
natural cubic spline through the same points stays within ``-0.11 .. 1.11``;
that is why design uses piecewise cubics instead.

Examples
--------
>>> from fractions import Fraction as F
>>> step = [(F(i), F(0)) for i in range(4)] + [(F(i), F(1)) for i in range(4, 9)]
>>> curve = lagrange(step)
>>> curve.degree, curve.point(F(4, 8)).tolist()
(8, [Fraction(4, 1), Fraction(1, 1)])
>>> ys = curve.points_at(np.linspace(0, 1, 801))[:, 1]
>>> round(float(ys.min()), 2), round(float(ys.max()), 2)
(-1.33, 1.23)
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np

from geom.curves.bezier import Bezier, bezier
from geom.curves.points import as_points, is_exact
from geom.curves.polynomial import power_to_bezier

__all__ = ["lagrange"]


def lagrange(points: Any) -> Bezier:
    """The Lagrange interpolant through ``points`` at ``t_i = i / m``, exactly.

    Built in the power basis from the basis polynomials
    ``L_i(t) = prod_{j != i} (t - t_j) / (t_i - t_j)`` and converted to
    Bernstein form (:func:`geom.curves.polynomial.power_to_bezier`).

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> lagrange([(F(0), F(0)), (F(1), F(1)), (F(2), F(0))]).points[1].tolist()
    [Fraction(1, 1), Fraction(2, 1)]
    """
    p = as_points(points)
    m = len(p) - 1
    if m < 1:
        raise ValueError("interpolation needs two points")
    exact = is_exact(p)
    nodes: list[Any] = [Fraction(i, m) if exact else i / m for i in range(m + 1)]
    zero: Any = Fraction(0) if exact else 0.0
    coefficients = [[zero, zero] for _ in range(m + 1)]
    for i in range(m + 1):
        basis: list[Any] = [zero + 1]
        for j in range(m + 1):
            if j == i:
                continue
            scale = 1 / (nodes[i] - nodes[j])
            shifted = [zero] * (len(basis) + 1)
            for k, c in enumerate(basis):
                shifted[k + 1] += c * scale
                shifted[k] -= c * nodes[j] * scale
            basis = shifted
        for k, c in enumerate(basis):
            coefficients[k][0] += c * p[i, 0]
            coefficients[k][1] += c * p[i, 1]
    control = power_to_bezier([(x, y) for x, y in coefficients])
    if exact:
        out = np.empty((m + 1, 2), dtype=object)
        for i, (x, y) in enumerate(control):
            out[i, 0], out[i, 1] = x, y
        return bezier(out)
    return bezier(np.array(control, dtype=np.float64))
