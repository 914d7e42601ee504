"""One operation on a ragged batch of pairs of rows, in one kernel call.

Columns of rows (a GeoDataFrame's geometry column as ragged arrays: a
:class:`Column`) cross to the kernel once, with the pairs as index arrays: pair ``k``
is some rows of the subject column (one operand holding all their polygons: under
polygon structure, their union) against some rows of the clip column. The answers
come back as one ragged set (:class:`RaggedResults`), no Python object per pair; a
pair's :class:`~geom.Shape` is built only when asked for. Each answer is bit for bit
the one :func:`geom.core.boolean_pairs` gives on the same rows gathered in the same
order.

Examples
--------
>>> import numpy as np
>>> squares = np.array([[0.0, 0], [2, 0], [2, 2], [0, 2], [1, 1], [3, 1], [3, 3], [1, 3]])
>>> column = Column(squares, np.array([0, 4, 8]), np.array([0, 1, 2]), np.array([0, 1, 2]))
>>> out = boolean_ragged("difference", column, column, [0, 1], [0, 1, 2], [1, 0], [0, 1, 2],
...                      None, 2)
>>> out.polygon_counts().tolist(), out.shape(0).area, out.shape(1).grid_unit > 0
([1, 1], 3.0, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geom.core import kernel, pipeline
from geom.core.shape import Shape, from_result
from geom.errors import InvalidGeometryError

__all__ = ["Column", "RaggedResults", "boolean_ragged", "part_shape"]


@dataclass(frozen=True, slots=True)
class Column:
    """Rows of polygons in one flat 2D layout.

    Attributes
    ----------
    coords : ndarray, shape (n, 2)
    ring_offsets, polygon_offsets : ndarray of int64
        The flat layout (rings may be closed, as shapely stores them).
    part_offsets : ndarray of int64
        Row ``i`` is polygons ``part_offsets[i]`` to ``part_offsets[i + 1]``.
    """

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    part_offsets: NDArray[np.int64]

    def arrays(self) -> kernel.Column:
        """The buffers as the kernel reads them."""
        return (self.coords, self.ring_offsets, self.polygon_offsets, self.part_offsets)


@dataclass(frozen=True, slots=True)
class RaggedResults:
    """The answers of :func:`boolean_ragged`.

    Attributes
    ----------
    coords, ring_offsets, polygon_offsets : ndarray
        Every answer's polygons, pair after pair (open rings).
    pair_offsets : ndarray of int64
        Pair ``k``'s answer is polygons ``pair_offsets[k]`` to ``pair_offsets[k + 1]``.
    grid_units : ndarray
        The grid unit of each pair's answer (NaN where it failed).
    dropped : ndarray of int64, shape (d, 5)
        The input rings each pair dropped as degenerate: pair, operand (0 the
        subject, 1 the clip), row of that operand's column, polygon in the row, ring.
    errors : list of (int, int or None, Exception)
        The failed pairs, in order: the pair, the row of the error's operand its
        polygon is in (when it names one; the polygon is counted within that row),
        and the error its own :func:`geom.core.boolean` call raises (operand
        ``"a"``/``"b"``).
    """

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    pair_offsets: NDArray[np.int64]
    grid_units: NDArray[np.float64]
    dropped: NDArray[np.int64]
    errors: list[tuple[int, int | None, Exception]]

    def __len__(self) -> int:
        """Number of pairs."""
        return len(self.pair_offsets) - 1

    def polygon_counts(self) -> NDArray[np.int64]:
        """How many polygons each pair's answer has (0: empty or failed)."""
        return np.diff(self.pair_offsets)

    def shape(self, pair: int) -> Shape:
        """Pair ``pair``'s answer as a Shape, as :func:`geom.core.boolean_pairs` builds it."""
        return part_shape(
            self.coords,
            self.ring_offsets,
            self.polygon_offsets,
            self.pair_offsets,
            self.grid_units,
            pair,
        )


def part_shape(
    coords: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    polygon_offsets: NDArray[np.int64],
    part_offsets: NDArray[np.int64],
    grid_units: NDArray[np.float64],
    part: int,
) -> Shape:
    """Part ``part`` of a ragged set of answers (polygons ``part_offsets[part]`` to
    ``part_offsets[part + 1]``, open rings) as a Shape on its grid unit.

    Examples
    --------
    >>> square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    >>> one = part_shape(square, np.array([0, 4]), np.array([0, 1]), np.array([0, 0, 1]),
    ...                  np.array([np.nan, 2.0**-52]), 1)
    >>> one.area, one.bounds
    (1.0, (0.0, 0.0, 1.0, 1.0))
    """
    first, last = int(part_offsets[part]), int(part_offsets[part + 1])
    rings = polygon_offsets[first : last + 1]
    points = ring_offsets[rings[0] : rings[-1] + 1]
    overlay = kernel.Overlay(
        coords[points[0] : points[-1]],
        points - points[0],
        rings - rings[0],
        float(grid_units[part]),
        [],
    )
    return from_result(pipeline.Computed(overlay, None))


def _int64(values: ArrayLike) -> NDArray[np.int64]:
    return np.ascontiguousarray(values, dtype=np.int64)


def boolean_ragged(
    op: str,
    subjects: Column,
    clips: Column,
    subject_rows: ArrayLike,
    subject_offsets: ArrayLike,
    clip_rows: ArrayLike,
    clip_offsets: ArrayLike,
    grid_size: float | None,
    threads: int,
) -> RaggedResults:
    """``op`` (a checked kernel name) of every pair over ``threads`` threads: pair ``k``
    is rows ``subject_rows[subject_offsets[k]:subject_offsets[k + 1]]`` of
    ``subjects`` against rows ``clip_rows[clip_offsets[k]:clip_offsets[k + 1]]`` of
    ``clips`` (under polygon structure, no fill rule).

    Raises
    ------
    InvalidGeometryError
        The columns' offsets or the row lists do not hold together (a failing pair
        is one of the results' ``errors`` instead).
    """
    found = kernel.boolean_ragged(
        op,
        subjects.arrays(),
        clips.arrays(),
        (_int64(subject_rows), _int64(subject_offsets)),
        (_int64(clip_rows), _int64(clip_offsets)),
        grid_size,
        threads,
    )
    errors: list[tuple[int, int | None, Exception]] = []
    for pair, row, error in found.errors:
        if isinstance(error, InvalidGeometryError) and isinstance(error.operand, int):
            error.operand = "ab"[error.operand]
        errors.append((int(pair), row, error))
    return RaggedResults(
        found.coords,
        found.ring_offsets,
        found.polygon_offsets,
        found.pair_offsets,
        found.grid_units,
        np.asarray(found.dropped, dtype=np.int64).reshape(-1, 5),
        errors,
    )
