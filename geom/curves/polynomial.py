"""Polynomial curves in the power basis: conversions from and to Bézier control
points, the Green's-theorem area in closed form, and adaptive Gauss-Legendre
integration for arc lengths.

Every function here works on Python numbers generically, so Fraction inputs give
exact Fraction outputs.

Examples
--------
>>> from fractions import Fraction as F
>>> power = bezier_to_power([(F(0), F(0)), (F(1), F(2)), (F(2), F(0))])
>>> [tuple(map(int, c)) for c in power]
[(0, 0), (2, 4), (0, -4)]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from fractions import Fraction
from math import comb
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geom.curves.points import scalar

__all__ = [
    "bezier_to_power",
    "green_area",
    "integrate",
    "power_to_bezier",
]

Pair = tuple[Any, Any]


def _pairs(points: Any) -> list[Pair]:
    return [(scalar(p[0]), scalar(p[1])) for p in points]


def bezier_to_power(points: Any) -> list[Pair]:
    """Power-basis coefficients ``c_k`` with ``B(t) = sum_k c_k t^k``.

    ``c_k = C(n, k) sum_{i <= k} (-1)^(k - i) C(k, i) P_i`` (the Bernstein
    polynomials expanded).

    Examples
    --------
    >>> bezier_to_power([(0.0, 0.0), (2.0, 2.0)])
    [(0.0, 0.0), (2.0, 2.0)]
    """
    given = _pairs(points)
    n = len(given) - 1
    out = []
    for k in range(n + 1):
        x = y = 0 * given[0][0]
        for i in range(k + 1):
            w = (-1) ** (k - i) * comb(k, i)
            x += w * given[i][0]
            y += w * given[i][1]
        out.append((comb(n, k) * x, comb(n, k) * y))
    return out


def power_to_bezier(coefficients: Sequence[Pair]) -> list[Pair]:
    """Bézier control points of the polynomial curve ``sum_k c_k t^k``.

    ``P_i = sum_{k <= i} C(i, k) / C(n, k) c_k``, the inverse of
    :func:`bezier_to_power`; exact when the coefficients are Fractions.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> power_to_bezier([(F(0), F(0)), (F(2), F(4)), (F(0), F(-4))])[1]
    (Fraction(1, 1), Fraction(2, 1))
    """
    given = [(scalar(x), scalar(y)) for x, y in coefficients]
    n = len(given) - 1
    exact = isinstance(given[0][0], Fraction)
    out = []
    for i in range(n + 1):
        x = y = 0 * given[0][0]
        for k in range(i + 1):
            w: Any = Fraction(comb(i, k), comb(n, k)) if exact else comb(i, k) / comb(n, k)
            x += w * given[k][0]
            y += w * given[k][1]
        out.append((x, y))
    return out


def green_area(coefficients: Sequence[Pair]) -> Any:
    """``1/2 * integral_0^1 (x y' - y x') dt`` of the power-basis curve, exactly.

    The contribution of the curve to the signed area of a closed path by Green's
    theorem: with ``x = sum x_i t^i``, ``y = sum y_j t^j`` the integrand is a
    polynomial and ``integral t^i * j t^(j-1) dt = j / (i + j)``.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> green_area([(F(1), F(0)), (F(-1), F(1))])  # the segment (1, 0) -> (0, 1)
    Fraction(1, 2)
    """
    given = [(scalar(x), scalar(y)) for x, y in coefficients]
    exact = isinstance(given[0][0], Fraction)
    total: Any = Fraction(0) if exact else 0.0
    for i, (xi, yi) in enumerate(given):
        for j in range(1, len(given)):
            xj, yj = given[j]
            w: Any = Fraction(j, i + j) if exact else j / (i + j)
            total += w * (xi * yj - yi * xj)
    return total / 2


_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(8)


def integrate(
    f: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    a: float,
    b: float,
    tolerance: float,
    depth: int = 40,
) -> float:
    """``integral_a^b f``, by adaptive 8-point Gauss-Legendre to ``tolerance``.

    Each interval's rule is compared with the sum of the rules on its halves;
    the interval is accepted when they agree within its share of the tolerance
    (the usual estimate of the coarser rule's error), and halved otherwise.
    ``f`` takes an array of parameters.

    Examples
    --------
    >>> round(integrate(np.sqrt, 0.0, 1.0, 1e-12), 10)
    0.6666666667
    """

    def rule(lo: float, hi: float) -> float:
        half = (hi - lo) / 2
        return float(half * np.dot(_WEIGHTS, f(lo + half * (_NODES + 1))))

    total = 0.0
    stack = [(a, b, rule(a, b), tolerance, 0)]
    while stack:
        lo, hi, whole, tol, level = stack.pop()
        mid = (lo + hi) / 2
        left, right = rule(lo, mid), rule(mid, hi)
        if abs(left + right - whole) <= tol or level >= depth:
            total += left + right
        else:
            stack.append((lo, mid, left, tol / 2, level + 1))
            stack.append((mid, hi, right, tol / 2, level + 1))
    return total
