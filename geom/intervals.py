"""Boolean operations on lists of 1-D half-open intervals.

The kernel uses these to resolve collinear overlaps (the parts of two edges on
one line become parameter intervals on that line); they are public because
they are useful on their own: time ranges, ranges along a path, and so on.

An :class:`IntervalList` is an immutable set of real numbers written as
sorted, disjoint, non-touching half-open intervals ``[start, end)``. It is
built from any pairs (in any order, overlapping or touching, empty ones
ignored), and combined with :meth:`~IntervalList.union` (``|``),
:meth:`~IntervalList.intersection` (``&``), :meth:`~IntervalList.difference`
(``-``), :meth:`~IntervalList.symmetric_difference` (``^``) and
:meth:`~IntervalList.negation` within bounds (``~`` negates within the whole
real line). Endpoints may be infinite.

Following the design, difference and union come from negation and
intersection: ``A \\ B = A & ~B`` and ``A | B = ~(~A & ~B)``; the kernel
implements all four directly and the identities hold (see the tests).

Examples
--------
>>> from geom.intervals import IntervalList
>>> a = IntervalList([(0, 2), (5, 7)])
>>> b = IntervalList([(1, 6)])
>>> a & b
IntervalList([(1.0, 2.0), (5.0, 6.0)])
>>> a | b
IntervalList([(0.0, 7.0)])
>>> a - b
IntervalList([(0.0, 1.0), (6.0, 7.0)])
>>> a.negation((0, 10))
IntervalList([(2.0, 5.0), (7.0, 10.0)])
>>> (a - b).length
2.0
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geom.core import kernel

__all__ = ["IntervalList"]

_EMPTY = np.empty((0, 2), dtype=np.float64)
_EMPTY.setflags(write=False)

Bounds = tuple[float, float]


def _pairs(intervals: Any) -> NDArray[np.float64]:
    if isinstance(intervals, IntervalList):
        return intervals._data
    try:
        array = np.array(intervals, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(
            f"intervals must be (start, end) pairs of numbers, got {intervals!r}"
        ) from error
    if array.size == 0:
        return _EMPTY
    if array.ndim == 1 and array.shape == (2,):
        raise ValueError(
            "intervals must be a sequence of (start, end) pairs; "
            f"for one interval write [{tuple(array.tolist())!r}]"
        )
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"intervals must have shape (k, 2), got {array.shape}")
    if np.isnan(array).any():
        raise ValueError("interval endpoints must not be NaN")
    return np.ascontiguousarray(array)


def _bounds(bounds: Any) -> Bounds:
    try:
        low, high = (float(b) for b in bounds)
    except (TypeError, ValueError) as error:
        raise ValueError(f"bounds must be a (low, high) pair of numbers, got {bounds!r}") from error
    if math.isnan(low) or math.isnan(high) or low > high:
        raise ValueError(f"bounds must satisfy low <= high (no NaN), got {bounds!r}")
    return (low, high)


class IntervalList:
    """A set of reals as sorted, disjoint half-open intervals ``[start, end)``.

    Parameters
    ----------
    intervals : iterable of (start, end), or array_like of shape (k, 2)
        Any pairs: unsorted, overlapping and touching ones are merged; pairs
        with ``end <= start`` are empty and ignored. Endpoints may be
        infinite, never NaN.

    Examples
    --------
    >>> IntervalList([(3, 4), (0, 1), (1, 2), (5, 5)])
    IntervalList([(0.0, 2.0), (3.0, 4.0)])
    >>> 1.5 in IntervalList([(0, 2)]), 2 in IntervalList([(0, 2)])
    (True, False)
    >>> IntervalList([(0, float("inf"))]).negation()
    IntervalList([(-inf, 0.0)])
    """

    __slots__ = ("_data",)

    _data: NDArray[np.float64]

    def __init__(self, intervals: Iterable[tuple[float, float]] | ArrayLike = ()) -> None:
        array = _pairs(intervals)
        if isinstance(intervals, IntervalList) or len(array) == 0:
            self._data = array if len(array) else _EMPTY
            return
        self._data = _wrap(kernel.intervals("union", array, _EMPTY, None))._data

    @classmethod
    def _normalized(cls, array: NDArray[np.float64]) -> IntervalList:
        result = cls.__new__(cls)
        result._data = array
        return result

    # ------------------------------------------------------------------ operations

    def negation(self, bounds: tuple[float, float] = (-math.inf, math.inf)) -> IntervalList:
        """The points of ``bounds`` (half-open ``[low, high)``) not in this list.

        Examples
        --------
        >>> IntervalList([(1, 2)]).negation((0, 3))
        IntervalList([(0.0, 1.0), (2.0, 3.0)])
        >>> IntervalList([]).negation((0, 1))
        IntervalList([(0.0, 1.0)])
        """
        return _wrap(kernel.intervals("negation", self._data, None, _bounds(bounds)))

    def intersection(self, other: IntervalList | Iterable[tuple[float, float]]) -> IntervalList:
        """Points in both lists.

        Examples
        --------
        >>> IntervalList([(0, 2)]).intersection([(1, 3)])
        IntervalList([(1.0, 2.0)])
        >>> IntervalList([(0, 1)]).intersection([(1, 2)])  # touching: nothing in common
        IntervalList([])
        """
        return self._binary("intersection", other)

    def union(self, other: IntervalList | Iterable[tuple[float, float]]) -> IntervalList:
        """Points in either list (touching intervals are joined).

        Examples
        --------
        >>> IntervalList([(0, 1)]).union([(1, 2), (4, 5)])
        IntervalList([(0.0, 2.0), (4.0, 5.0)])
        """
        return self._binary("union", other)

    def difference(self, other: IntervalList | Iterable[tuple[float, float]]) -> IntervalList:
        """Points in this list and not in ``other``.

        Examples
        --------
        >>> IntervalList([(0, 4)]).difference([(1, 2)])
        IntervalList([(0.0, 1.0), (2.0, 4.0)])
        """
        return self._binary("difference", other)

    def symmetric_difference(
        self, other: IntervalList | Iterable[tuple[float, float]]
    ) -> IntervalList:
        """Points in exactly one of the lists.

        Examples
        --------
        >>> IntervalList([(0, 2)]).symmetric_difference([(1, 3)])
        IntervalList([(0.0, 1.0), (2.0, 3.0)])
        """
        other_list = other if isinstance(other, IntervalList) else IntervalList(other)
        return self.difference(other_list).union(other_list.difference(self))

    def _binary(self, op: str, other: IntervalList | Iterable[tuple[float, float]]) -> IntervalList:
        other_data = _pairs(other)
        return _wrap(kernel.intervals(op, self._data, other_data, None))

    def __and__(self, other: object) -> IntervalList:
        if not isinstance(other, IntervalList):
            return NotImplemented
        return self.intersection(other)

    def __or__(self, other: object) -> IntervalList:
        if not isinstance(other, IntervalList):
            return NotImplemented
        return self.union(other)

    def __sub__(self, other: object) -> IntervalList:
        if not isinstance(other, IntervalList):
            return NotImplemented
        return self.difference(other)

    def __xor__(self, other: object) -> IntervalList:
        if not isinstance(other, IntervalList):
            return NotImplemented
        return self.symmetric_difference(other)

    def __invert__(self) -> IntervalList:
        """Negation within the whole real line ``(-inf, inf)``."""
        return self.negation()

    # ------------------------------------------------------------------ views

    @property
    def length(self) -> float:
        """Total length (``inf`` when unbounded).

        Examples
        --------
        >>> IntervalList([(0, 1), (2, 4)]).length
        3.0
        """
        if len(self._data) == 0:
            return 0.0
        return float(np.sum(self._data[:, 1] - self._data[:, 0]))

    @property
    def is_empty(self) -> bool:
        """True when the list contains no point."""
        return len(self._data) == 0

    @property
    def span(self) -> Bounds | None:
        """``(start of the first, end of the last)`` interval, or None when empty."""
        if len(self._data) == 0:
            return None
        return (float(self._data[0, 0]), float(self._data[-1, 1]))

    def to_array(self) -> NDArray[np.float64]:
        """A (k, 2) float64 copy of the intervals."""
        return self._data.copy()

    def __array__(self, dtype: Any = None, copy: bool | None = None) -> NDArray[Any]:
        return np.array(self._data, dtype=dtype)

    def __len__(self) -> int:
        """Number of intervals."""
        return len(self._data)

    def __iter__(self) -> Iterator[tuple[float, float]]:
        return ((start, end) for start, end in self._data.tolist())

    def __getitem__(self, index: int) -> tuple[float, float]:
        start, end = self._data[index].tolist()
        return (start, end)

    def __contains__(self, value: object) -> bool:
        if isinstance(value, bool) or not isinstance(value, int | float | np.number):
            return False
        x = float(value)
        i = int(np.searchsorted(self._data[:, 0], x, side="right")) - 1
        return i >= 0 and x < float(self._data[i, 1])

    def __bool__(self) -> bool:
        return len(self._data) > 0

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, IntervalList):
            return NotImplemented
        return bool(np.array_equal(self._data, other._data))

    def __hash__(self) -> int:
        return hash(self._data.tobytes())

    def __repr__(self) -> str:
        return f"IntervalList({list(self)!r})"

    def __reduce__(self) -> tuple[object, ...]:
        return (IntervalList, (self._data.tolist(),))


def _wrap(array: NDArray[np.float64]) -> IntervalList:
    data = np.ascontiguousarray(array, dtype=np.float64).reshape(-1, 2)
    data.setflags(write=False)
    return IntervalList._normalized(data if len(data) else _EMPTY)
