"""Control points as numpy arrays: float64, or exact ``Fraction`` objects.

Every curve stores its control points as an ``(n, 2)`` array. When any
coordinate given is a :class:`fractions.Fraction`, the array holds Python
objects and every construction (de Casteljau splits, basis conversions,
Green areas) stays exact in rationals; otherwise it is float64.

Examples
--------
>>> from fractions import Fraction
>>> as_points([(0, 0), (1, 2)]).dtype
dtype('float64')
>>> as_points([(Fraction(1, 3), 0)]).dtype
dtype('O')
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["Points", "as_points", "cross", "is_exact", "scalar", "to_float"]

Points = NDArray[Any]
"""An ``(n, 2)`` array of control points (float64 or Fraction objects)."""


def as_points(points: Any) -> Points:
    """``points`` as an ``(n, 2)`` array: exact when any coordinate is a Fraction.

    Raises ``ValueError`` when the shape is not ``(n, 2)`` or a float
    coordinate is not finite.

    Examples
    --------
    >>> as_points([[0, 1], [2, 3]]).tolist()
    [[0.0, 1.0], [2.0, 3.0]]
    """
    if not (isinstance(points, np.ndarray) and points.dtype != object):
        rows = [list(row) for row in points]
        if any(isinstance(v, Fraction) for row in rows for v in row):
            if any(len(row) != 2 for row in rows):
                raise ValueError("expected points of two coordinates each")
            exact = np.empty((len(rows), 2), dtype=object)
            for i, (x, y) in enumerate(rows):
                exact[i, 0], exact[i, 1] = Fraction(x), Fraction(y)
            return exact
    array = np.array(points, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"expected points of shape (n, 2), got {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError("control points must be finite")
    array.setflags(write=False)
    return array


def scalar(value: Any) -> Any:
    """A numpy scalar as the Python number it holds; anything else unchanged.

    Examples
    --------
    >>> scalar(np.float64(1.5)), scalar(Fraction(1, 2))
    (1.5, Fraction(1, 2))
    """
    return value.item() if isinstance(value, np.generic) else value


def is_exact(points: Points) -> bool:
    """Whether ``points`` holds exact rationals.

    Examples
    --------
    >>> is_exact(as_points([(Fraction(1), 0)])), is_exact(as_points([(1, 0)]))
    (True, False)
    """
    return bool(points.dtype == object)


def to_float(points: Points) -> NDArray[np.float64]:
    """``points`` as float64 (rationals rounded to nearest).

    Examples
    --------
    >>> to_float(as_points([(Fraction(1, 4), 2)])).tolist()
    [[0.25, 2.0]]
    """
    return np.asarray(points, dtype=np.float64)


def cross(a: Any, b: Any) -> Any:
    """The z component of the cross product of 2D vectors ``a`` and ``b``.

    Examples
    --------
    >>> float(cross(np.array([1.0, 0.0]), np.array([0.0, 2.0])))
    2.0
    """
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
