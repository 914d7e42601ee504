"""The natural cubic spline through points: C² everywhere, zero second derivative
at both ends, with global control (moving one point moves every segment).

With uniform parameters, the end-point derivatives ``D_i`` solve the
tridiagonal system ``2 D_0 + D_1 = 3 (P_1 - P_0)``,
``D_{i-1} + 4 D_i + D_{i+1} = 3 (P_{i+1} - P_{i-1})``,
``D_{m-1} + 2 D_m = 3 (P_m - P_{m-1})``, solved by the Thomas algorithm
(exact in Fractions); segment ``i`` is the Hermite segment
``(P_i, P_{i+1}, D_i, D_{i+1})``.

Examples
--------
>>> from fractions import Fraction as F
>>> segments = natural_spline([(F(0), F(0)), (F(1), F(1)), (F(2), F(0))])
>>> [s.points.tolist()[1] for s in segments]
[[Fraction(1, 3), Fraction(1, 2)], [Fraction(4, 3), Fraction(1, 1)]]
"""

from __future__ import annotations

from typing import Any

import numpy as np

from geom.curves.bezier import CubicBezier
from geom.curves.hermite import Hermite
from geom.curves.points import as_points

__all__ = ["natural_spline", "solve_tridiagonal"]


def solve_tridiagonal(lower: list[Any], diagonal: list[Any], upper: list[Any], rhs: Any) -> Any:
    """Solve a tridiagonal system by the Thomas algorithm (no pivoting: for diagonally
    dominant systems such as the spline's).

    ``lower[i]`` multiplies ``x[i - 1]`` in row ``i`` (``lower[0]`` unused),
    ``upper[i]`` multiplies ``x[i + 1]``; ``rhs`` may have columns.

    Examples
    --------
    >>> solve_tridiagonal([0, 1], [2, 2], [1, 0], np.array([3.0, 3.0])).tolist()
    [1.0, 1.0]
    """
    n = len(diagonal)
    c = list(upper)
    d = list(rhs)
    b = list(diagonal)
    for i in range(1, n):
        w = lower[i] / b[i - 1]
        b[i] = b[i] - w * c[i - 1]
        d[i] = d[i] - w * d[i - 1]
    x = [d[-1] / b[-1]]
    for i in range(n - 2, -1, -1):
        x.append((d[i] - c[i] * x[-1]) / b[i])
    return np.array(x[::-1])


def natural_spline(points: Any) -> list[CubicBezier]:
    """The natural cubic spline through ``points`` as cubic Bézier segments.

    Examples
    --------
    >>> [s.end.tolist() for s in natural_spline([(0, 0), (1, 1), (2, 0)])]
    [[1.0, 1.0], [2.0, 0.0]]
    """
    p = as_points(points)
    m = len(p) - 1
    if m < 1:
        raise ValueError("a spline needs two points")
    one = p[0, 0] * 0 + 1
    diagonal = [2 * one] + [4 * one] * (m - 1) + [2 * one]
    lower = [0 * one] + [one] * m
    upper = [one] * m + [0 * one]
    rhs = [3 * (p[1] - p[0])]
    rhs += [3 * (p[i + 1] - p[i - 1]) for i in range(1, m)]
    rhs += [3 * (p[m] - p[m - 1])]
    d = solve_tridiagonal(lower, diagonal, upper, rhs)
    return [Hermite(np.array([p[i], p[i + 1], d[i], d[i + 1]])).to_bezier() for i in range(m)]
