"""Basis matrices of the cubic and quadratic segment forms, and conversion between
them: a segment is ``C(t) = T(t) M G`` with ``T = [t^3, t^2, t, 1]`` (``[t^2, t, 1]``
for quadratics), ``M`` the form's basis matrix and ``G`` its geometry (four or
three rows of points or tangents). Two forms describe the same curve when
``M_X G_X = M_Y G_Y``, so ``G_Y = M_Y^-1 M_X G_X``; the matrices are exact
Fractions, so rational geometry converts exactly.

Examples
--------
>>> from fractions import Fraction as F
>>> bspline = [(F(0), F(0)), (F(6), F(6)), (F(12), F(0)), (F(18), F(6))]
>>> convert(bspline, BSPLINE, BEZIER).tolist()[0]
[Fraction(6, 1), Fraction(4, 1)]
>>> back = convert(convert(bspline, BSPLINE, BEZIER), BEZIER, BSPLINE)
>>> back.tolist() == [list(p) for p in bspline]
True
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from geom.curves.points import Points, as_points, is_exact

__all__ = [
    "BEZIER",
    "BEZIER2",
    "BSPLINE",
    "BSPLINE2",
    "CATMULL_ROM",
    "HERMITE",
    "Basis",
    "convert",
    "inverse",
]

Matrix = tuple[tuple[Fraction, ...], ...]


def _matrix(rows: list[list[int]], scale: int = 1) -> Matrix:
    return tuple(tuple(Fraction(v, scale) for v in row) for row in rows)


@dataclass(frozen=True, slots=True)
class Basis:
    """A segment form: its name and basis matrix ``M`` (rows for ``t^3 .. 1``).

    Examples
    --------
    >>> BEZIER.degree, HERMITE.name
    (3, 'hermite')
    """

    name: str
    matrix: Matrix

    @property
    def degree(self) -> int:
        """The polynomial degree of its segments."""
        return len(self.matrix) - 1


BEZIER = Basis("bezier", _matrix([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 0, 0], [1, 0, 0, 0]]))
"""Cubic Bézier; geometry ``P0, P1, P2, P3``."""

HERMITE = Basis("hermite", _matrix([[2, -2, 1, 1], [-3, 3, -2, -1], [0, 0, 1, 0], [1, 0, 0, 0]]))
"""Cubic Hermite; geometry ``P0, P1, T0, T1`` (end points, then end tangents)."""

BSPLINE = Basis("bspline", _matrix([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]], 6))
"""Uniform cubic B-spline; geometry four consecutive control points."""

CATMULL_ROM = Basis(
    "catmull-rom", _matrix([[-1, 3, -3, 1], [2, -5, 4, -1], [-1, 0, 1, 0], [0, 2, 0, 0]], 2)
)
"""Uniform Catmull-Rom; geometry ``P0..P3``, the segment running from ``P1`` to ``P2``."""

BEZIER2 = Basis("bezier2", _matrix([[1, -2, 1], [-2, 2, 0], [1, 0, 0]]))
"""Quadratic Bézier; geometry ``P0, P1, P2``."""

BSPLINE2 = Basis("bspline2", _matrix([[1, -2, 1], [-2, 2, 0], [1, 1, 0]], 2))
"""Uniform quadratic (parabolic) B-spline; geometry three consecutive control points."""


def inverse(matrix: Matrix) -> Matrix:
    """The exact inverse of a square Fraction matrix (Gauss-Jordan).

    Examples
    --------
    >>> inverse(_matrix([[2, 0], [0, 4]]))
    ((Fraction(1, 2), Fraction(0, 1)), (Fraction(0, 1), Fraction(1, 4)))
    """
    size = len(matrix)
    rows = [[*row, *(Fraction(int(i == j)) for j in range(size))] for i, row in enumerate(matrix)]
    for col in range(size):
        pivot = next((r for r in range(col, size) if rows[r][col] != 0), None)
        if pivot is None:
            raise ValueError("the matrix is singular")
        rows[col], rows[pivot] = rows[pivot], rows[col]
        lead = rows[col][col]
        rows[col] = [v / lead for v in rows[col]]
        for r in range(size):
            if r != col and rows[r][col] != 0:
                factor = rows[r][col]
                rows[r] = [a - factor * b for a, b in zip(rows[r], rows[col], strict=True)]
    return tuple(tuple(row[size:]) for row in rows)


def _product(a: Matrix, b: Matrix) -> Matrix:
    return tuple(
        tuple(
            sum((a[i][k] * b[k][j] for k in range(len(b))), Fraction(0)) for j in range(len(b[0]))
        )
        for i in range(len(a))
    )


def convert(geometry: Any, source: Basis, target: Basis) -> Points:
    """The geometry in ``target`` form of the segment given in ``source`` form.

    ``G_target = M_target^-1 M_source G_source``, exact for Fraction geometry
    (float geometry is converted with the exact matrix rounded once).

    Examples
    --------
    >>> hermite = [(0, 0), (3, 0), (3, 3), (3, -3)]
    >>> convert(hermite, HERMITE, BEZIER).tolist()
    [[0.0, 0.0], [1.0, 1.0], [2.0, 1.0], [3.0, 0.0]]
    """
    if source.degree != target.degree:
        raise ValueError(f"cannot convert {source.name} to {target.name}: degrees differ")
    given = as_points(geometry)
    if len(given) != source.degree + 1:
        raise ValueError(f"{source.name} geometry has {source.degree + 1} rows, got {len(given)}")
    change = _product(inverse(target.matrix), source.matrix)
    if is_exact(given):
        out = np.empty_like(given)
        for i, row in enumerate(change):
            for axis in (0, 1):
                out[i, axis] = sum(
                    (w * g[axis] for w, g in zip(row, given, strict=True)), Fraction(0)
                )
        return out
    return as_points(np.array(change, dtype=np.float64) @ given)
