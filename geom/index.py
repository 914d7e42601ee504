"""A static spatial index of bounding boxes: which boxes meet this one?

:class:`BoxIndex` is a packed R-tree built once over ``n`` axis-aligned boxes
(2D ``(minx, miny, maxx, maxy)`` or 3D ``(minx, miny, minz, maxx, maxy, maxz)``).
The leaves are filled by Sort-Tile-Recursive (Leutenegger, Lopez and
Edgington, *STR: A Simple and Efficient Algorithm for R-Tree Packing*, ICDE
1997, section 3): sort the boxes by the x of their centres, cut them into
``S = ceil(sqrt(n / M))`` vertical slices, sort each slice by y, and pack runs
of ``M`` boxes into leaves. Each upper level packs runs of ``M`` consecutive
nodes of the level below; the slice order keeps them spatially close, which is
all a query needs to prune.

A query walks the levels top-down with numpy, one vectorized box test per
level, so looking up one box costs a few array operations whatever ``n`` is.
Boxes are closed: boxes that only touch do meet. Boxes with a NaN (the bounds
of an empty shape) are never returned and a NaN query meets nothing.

The layer operations (:mod:`geom.layer`, :mod:`geom.batched`) use it to skip
pairs of features whose bounds are disjoint (:func:`meeting_pairs`).

Examples
--------
>>> index = BoxIndex([(0, 0, 1, 1), (2, 2, 3, 3), (0.5, 0.5, 2.5, 2.5)])
>>> index.query((0.9, 0.9, 1.0, 1.0)).tolist()
[0, 2]
>>> index.query((5, 5, 6, 6)).tolist()
[]
>>> len(index)
3
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["BoxIndex", "meeting_pairs"]


class BoxIndex:
    """A packed R-tree over bounding boxes (Sort-Tile-Recursive leaves).

    Parameters
    ----------
    boxes : array_like, shape (n, 2 * d)
        One box per row: the ``d`` minima, then the ``d`` maxima (the order of
        :attr:`geom.Shape.bounds`). Rows with a NaN are left out of the index.
    node_capacity : int, default 16
        Children per node (``M`` in the paper).

    Examples
    --------
    >>> index = BoxIndex(np.array([[0, 0, 1, 1], [np.nan] * 4]))
    >>> index.query((0, 0, 2, 2)).tolist(), len(index)
    ([0], 2)
    """

    __slots__ = ("_capacity", "_dimension", "_levels", "_size")

    def __init__(self, boxes: ArrayLike, node_capacity: int = 16) -> None:
        if node_capacity < 2:
            raise ValueError(f"node_capacity must be at least 2, got {node_capacity}")
        array = np.asarray(boxes, dtype=np.float64)
        if array.ndim != 2 or array.shape[1] % 2 or array.shape[1] == 0:
            if array.size == 0:
                array = array.reshape(0, 4)
            else:
                raise ValueError(f"boxes must have shape (n, 2 * d), got {array.shape}")
        self._size = len(array)
        self._dimension = array.shape[1] // 2
        ids = np.flatnonzero(~np.isnan(array).any(axis=1))
        order = _str_order(array[ids], node_capacity)
        leaf_boxes = array[ids[order]]
        # levels[0] holds the boxes themselves (and their ids); each level above it
        # holds one box per run of node_capacity entries of the level below.
        self._levels: list[tuple[NDArray[np.float64], NDArray[np.int64]]] = [
            (leaf_boxes, ids[order].astype(np.int64))
        ]
        while len(self._levels[-1][0]) > node_capacity:
            below = self._levels[-1][0]
            starts = np.arange(0, len(below), node_capacity)
            low = np.minimum.reduceat(below[:, : self._dimension], starts, axis=0)
            high = np.maximum.reduceat(below[:, self._dimension :], starts, axis=0)
            self._levels.append((np.hstack([low, high]), starts.astype(np.int64)))
        self._capacity = node_capacity

    def __len__(self) -> int:
        """Number of boxes given (NaN rows included)."""
        return self._size

    def query(self, box: ArrayLike) -> NDArray[np.int64]:
        """Indices (sorted) of the boxes that meet ``box`` (closed boxes).

        Parameters
        ----------
        box : array_like, shape (2 * d,)
            Minima then maxima, in the index's dimension.

        Returns
        -------
        ndarray of int64
        """
        query = np.asarray(box, dtype=np.float64).reshape(-1)
        d = self._dimension
        if query.shape != (2 * d,):
            raise ValueError(f"a query box has {2 * d} numbers, got {query.shape[0]}")
        if np.isnan(query).any() or not len(self._levels[0][0]):
            return np.empty(0, dtype=np.int64)
        low, high = query[:d], query[d:]
        # every node of the top level is a candidate; keep those that meet the box,
        # then their children one level down, and so on to the boxes themselves
        candidates = np.arange(len(self._levels[-1][0]), dtype=np.int64)
        for level in range(len(self._levels) - 1, -1, -1):
            boxes = self._levels[level][0][candidates]
            meets = np.all(boxes[:, :d] <= high, axis=1) & np.all(boxes[:, d:] >= low, axis=1)
            candidates = candidates[meets]
            if not len(candidates):
                return np.empty(0, dtype=np.int64)
            if level:
                # the children of node k are entries k*M .. k*M + M - 1 of the level below
                size_below = len(self._levels[level - 1][0])
                children = (
                    candidates[:, None] * self._capacity + np.arange(self._capacity)
                ).ravel()
                candidates = children[children < size_below]
        return np.sort(self._levels[0][1][candidates])

    def query_pairs(self, boxes: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Every pair (query ``q``, indexed box ``k``) whose boxes meet, for many queries
        at once: the walk of :meth:`query`, one vectorized box test per level for all
        queries together.

        Parameters
        ----------
        boxes : array_like, shape (m, 2 * d)
            The query boxes (a NaN row meets nothing).

        Returns
        -------
        queries, ids : ndarray of int64
            The pairs, sorted by query, then by indexed box (each query's ids are
            those :meth:`query` returns for it).

        Examples
        --------
        >>> index = BoxIndex([(0, 0, 1, 1), (2, 2, 3, 3), (0.5, 0.5, 2.5, 2.5)])
        >>> queries, ids = index.query_pairs([(0.9, 0.9, 1, 1), (5, 5, 6, 6), (2, 2, 2, 2)])
        >>> queries.tolist(), ids.tolist()
        ([0, 0, 2, 2], [0, 2, 1, 2])
        """
        d = self._dimension
        queries = np.asarray(boxes, dtype=np.float64).reshape(-1, 2 * d)
        found: list[tuple[NDArray[np.int64], NDArray[np.int64]]] = []
        if len(self._levels[0][0]):
            valid = np.flatnonzero(~np.isnan(queries).any(axis=1))
            # in runs of queries, so that the (query, node) candidates stay a few MB
            for start in range(0, len(valid), _PAIR_RUN):
                found.append(self._walk(queries, valid[start : start + _PAIR_RUN]))
        if not found:
            return np.empty(0, dtype=np.int64), np.empty(0, dtype=np.int64)
        which = np.concatenate([q for q, _ in found])
        ids = np.concatenate([k for _, k in found])
        order = np.lexsort((ids, which))
        return which[order], ids[order]

    def _walk(
        self, queries: NDArray[np.float64], chosen: NDArray[np.int64]
    ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """The meeting (query, box id) pairs of the queries ``chosen`` (none NaN)."""
        d = self._dimension
        top = len(self._levels[-1][0])
        which = np.repeat(chosen, top)
        nodes = np.tile(np.arange(top, dtype=np.int64), len(chosen))
        for level in range(len(self._levels) - 1, -1, -1):
            boxes, asked = self._levels[level][0][nodes], queries[which]
            meets = np.all(boxes[:, :d] <= asked[:, d:], axis=1) & np.all(
                boxes[:, d:] >= asked[:, :d], axis=1
            )
            which, nodes = which[meets], nodes[meets]
            if level:
                size_below = len(self._levels[level - 1][0])
                children = (nodes[:, None] * self._capacity + np.arange(self._capacity)).ravel()
                which = np.repeat(which, self._capacity)
                kept = children < size_below
                which, nodes = which[kept], children[kept]
        return which, self._levels[0][1][nodes]


def meeting_pairs(a: ArrayLike, b: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Every pair ``(i, j)`` whose boxes ``a[i]`` and ``b[j]`` meet, sorted by ``i`` then
    ``j``: :meth:`BoxIndex.query_pairs` with the index built over the larger side.

    A walk costs about (queries) x (top-level nodes) plus the nodes that meet a
    query: many small queries against an index of a few boxes (10^5 parcels against
    250 flood zones) test every query against every top node, the other way round
    only the few nodes near each query.

    Examples
    --------
    >>> i, j = meeting_pairs([(0, 0, 1, 1), (5, 5, 6, 6)], [(0.5, 0.5, 2, 2), (0, 0, 9, 9)])
    >>> i.tolist(), j.tolist()
    ([0, 0, 1], [0, 1, 1])
    """
    first = np.asarray(a, dtype=np.float64)
    second = np.asarray(b, dtype=np.float64)
    alike = first.ndim == second.ndim == 2 and first.shape[1] == second.shape[1]
    if alike and len(first) * len(second) <= _ALL_PAIRS:
        return _all_pairs(first, second)
    if len(first) <= len(second):
        return BoxIndex(second).query_pairs(first)
    ids, which = BoxIndex(first).query_pairs(second)
    order = np.lexsort((ids, which))
    return which[order], ids[order]


_ALL_PAIRS = 2**18
"""Up to this many (a, b) combinations, :func:`meeting_pairs` tests every one: a few
array operations, where building an index and walking it costs more (1017 parcels
against 36 districts: 0.4 ms against 12 ms)."""


def _all_pairs(
    first: NDArray[np.float64], second: NDArray[np.float64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Every meeting pair of closed boxes, by testing all of them (NaN meets nothing),
    sorted by ``first``'s row, then ``second``'s."""
    d = first.shape[1] // 2
    meets = np.ones((len(first), len(second)), dtype=bool)
    for k in range(d):
        meets &= first[:, None, k] <= second[None, :, d + k]
        meets &= second[None, :, k] <= first[:, None, d + k]
    which, ids = np.nonzero(meets)
    return which.astype(np.int64), ids.astype(np.int64)


_PAIR_RUN = 8192
"""Queries :meth:`BoxIndex.query_pairs` walks down the tree together."""


def _str_order(boxes: NDArray[np.float64], capacity: int) -> NDArray[np.int64]:
    """The Sort-Tile-Recursive leaf order of ``boxes`` (2D: by x slices, then y)."""
    n = len(boxes)
    if n == 0:
        return np.empty(0, dtype=np.int64)
    d = boxes.shape[1] // 2
    centres = (boxes[:, :d] + boxes[:, d:]) / 2
    by_x = np.argsort(centres[:, 0], kind="stable")
    if d < 2:
        return by_x.astype(np.int64)
    leaves = math.ceil(n / capacity)
    slices = math.ceil(math.sqrt(leaves))
    per_slice = slices * capacity
    order = []
    for start in range(0, n, per_slice):
        part = by_x[start : start + per_slice]
        order.append(part[np.argsort(centres[part, 1], kind="stable")])
    return np.concatenate(order).astype(np.int64)
