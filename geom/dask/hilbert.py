"""Hilbert-curve keys of points, for sorting features into compact partitions.

Features sorted by the Hilbert key of their box centre and cut into runs of
equal length give partitions that are compact in space (the curve never jumps),
so each partition's box is small and meets few others. The key is the
position along the curve of order ``order`` (a ``2**order`` square grid over
``extent``), computed for all points at once with the classic bit-by-bit walk
(Hilbert 1891; the iterative form of Warren, *Hacker's Delight*, 2nd ed., 16-2).

Examples
--------
>>> import numpy as np
>>> keys(np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]]), (0, 0, 1, 1), order=1)
array([0, 1, 2, 3], dtype=uint64)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["keys"]


def keys(
    points: NDArray[np.float64], extent: tuple[float, float, float, float], order: int = 16
) -> NDArray[np.uint64]:
    """The Hilbert key of every point (rows ``x, y``) in ``extent`` (minx, miny, maxx, maxy).

    Points outside the extent are clamped to it; NaN rows (missing geometries)
    get key 0. ``order`` is at most 31 (keys fit 62 bits).

    Examples
    --------
    >>> import numpy as np
    >>> square = (0.0, 0.0, 4.0, 4.0)
    >>> keys(np.array([[0.5, 0.5], [0.5, 3.5], [3.5, 3.5], [3.5, 0.5]]), square, order=2)
    array([ 0,  5, 10, 15], dtype=uint64)
    """
    if not 1 <= order <= 31:
        raise ValueError(f"order must be in 1..31, got {order}")
    side = 1 << order
    x0, y0, x1, y1 = extent
    width, height = max(x1 - x0, 0.0), max(y1 - y0, 0.0)
    present = ~np.isnan(points).any(axis=1)
    cells = np.zeros((len(points), 2), dtype=np.uint64)
    for axis, (low, span) in enumerate(((x0, width), (y0, height))):
        column = points[present, axis]
        scaled = (column - low) / span * side if span > 0 else np.zeros_like(column)
        cells[present, axis] = np.clip(scaled, 0, side - 1).astype(np.uint64)
    x, y = cells[:, 0].copy(), cells[:, 1].copy()
    key = np.zeros(len(points), dtype=np.uint64)
    top = np.uint64(side - 1)
    s = side >> 1
    while s > 0:
        bit = np.uint64(s)
        rx = (x & bit) > 0
        ry = (y & bit) > 0
        key += bit * bit * ((3 * rx.astype(np.uint64)) ^ ry.astype(np.uint64))
        # rotate the quadrant so the curve's sub-curve starts where the last ended
        turn = ~ry
        flip = turn & rx
        x[flip], y[flip] = top - x[flip], top - y[flip]
        x[turn], y[turn] = y[turn], x[turn].copy()
        s >>= 1
    return key
