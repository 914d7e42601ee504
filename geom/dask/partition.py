"""Spatial partitioning of a Dask GeoDataFrame: Hilbert order, known boxes.

A layer whose partitions' boxes are known without reading it (its
``spatial_partitions``: GeoParquet written by dask-geopandas records them) keeps
its partitions as they are: each is read once, by the task that computes on it,
and nothing is shuffled between workers. Otherwise :func:`spatial` reads every
feature's box once (a light pass: four numbers a feature, computed where the
partitions live), sorts the features by the Hilbert key of their box centres
(:mod:`geom.dask.hilbert`) and cuts the order into runs of equal length. The
result, a :class:`Partitioned`, holds one lazy GeoDataFrame per partition and its
box, so that the operations can build task graphs in which only partitions whose
boxes meet are ever joined.

Every feature lands in exactly one partition; in a Hilbert run its index is its
position in the input (0, 1, ... over all input partitions), which keeps input
order recoverable.

Examples
--------
>>> import geopandas, dask_geopandas
>>> from shapely.geometry import box
>>> frame = geopandas.GeoDataFrame({"v": range(4)},
...     geometry=[box(0, 0, 1, 1), box(9, 9, 10, 10), box(1, 0, 2, 1), box(9, 8, 10, 9)])
>>> parts = spatial(dask_geopandas.from_geopandas(frame, npartitions=2), 2)
>>> [sorted(part.compute().index) for part in parts.frames], parts.boxes.tolist()
([[0, 2], [1, 3]], [[0.0, 0.0, 2.0, 1.0], [9.0, 8.0, 10.0, 10.0]])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import dask
import numpy as np
import pandas as pd
from numpy.typing import NDArray

from geom.dask import hilbert

__all__ = ["Partitioned", "meeting", "meta_of", "spatial", "spatial_all"]


@dataclass(frozen=True, slots=True)
class Partitioned:
    """A layer cut into spatial partitions.

    Attributes
    ----------
    frames : list of dask.delayed.Delayed
        One GeoDataFrame each, indexed by the features' input positions, in
        Hilbert order (or the layer's own partitions, when their boxes are known).
    boxes : ndarray, shape (P, 4)
        Each partition's box (minx, miny, maxx, maxy); NaN for a partition of
        missing or empty geometries only.
    meta : geopandas.GeoDataFrame
        An empty frame with the layer's columns and dtypes.
    """

    frames: list[Any]
    boxes: NDArray[np.float64]
    meta: Any


def _bounds(frame: Any) -> NDArray[np.float64]:
    return np.asarray(frame.geometry.bounds, dtype=np.float64).reshape(-1, 4)


def _take(
    order: NDArray[np.int64], rows: list[NDArray[np.int64]], firsts: list[int], *frames: Any
) -> Any:
    """Rows of some input partitions (``rows``: positions within each, ``firsts``: the
    input position of each one's first row) as one frame indexed by input position,
    in the order of ``order`` (input positions)."""
    pieces = [
        frame.iloc[positions].set_axis(pd.Index(positions + first), axis=0)
        for frame, positions, first in zip(frames, rows, firsts, strict=True)
    ]
    together = pd.concat(pieces) if len(pieces) > 1 else pieces[0]
    return together.loc[order]


def meta_of(layer: Any) -> Any:
    """The empty frame with a Dask collection's columns and dtypes (its ``_meta``)."""
    return getattr(layer, "_meta")  # noqa: B009 - dask's meta, read without a private name


def spatial(layer: Any, npartitions: int | None = None) -> Partitioned:
    """``layer`` (a dask-geopandas GeoDataFrame) in ``npartitions`` spatial partitions.

    The boxes are computed now (one pass over the input); the partitions
    themselves stay lazy. By default as many partitions as the input has.

    Raises
    ------
    ValueError
        ``npartitions`` is not a positive integer.
    """
    (parts,) = spatial_all([layer], npartitions)
    return parts


def spatial_all(layers: list[Any], npartitions: int | None = None) -> list[Partitioned]:
    """:func:`spatial` of several layers, their boxes read in one pass (one round trip
    to the scheduler, not one per layer).

    Examples
    --------
    >>> import geopandas, dask_geopandas
    >>> from shapely.geometry import box
    >>> frame = geopandas.GeoDataFrame(geometry=[box(0, 0, 1, 1), box(5, 5, 6, 6)])
    >>> layer = dask_geopandas.from_geopandas(frame, npartitions=1)
    >>> [len(p.frames) for p in spatial_all([layer, layer], 2)]
    [2, 2]
    """
    counts = [layer.npartitions if npartitions is None else npartitions for layer in layers]
    for count in counts:
        if not isinstance(count, int) or count < 1:
            raise ValueError(f"npartitions must be a positive integer, got {npartitions!r}")
    inputs = [layer.to_delayed() for layer in layers]
    known = [
        _known_boxes(layer) if count == layer.npartitions else None
        for layer, count in zip(layers, counts, strict=True)
    ]
    passes = [
        [dask.delayed(_bounds)(part) for part in parts] if boxes is None else []
        for parts, boxes in zip(inputs, known, strict=True)
    ]
    (boxes,) = dask.compute(passes)
    return [
        Partitioned(parts, ready, meta_of(layer))
        if ready is not None
        else _cut(layer, parts, per_input, count)
        for layer, parts, ready, per_input, count in zip(
            layers, inputs, known, boxes, counts, strict=True
        )
    ]


def _known_boxes(layer: Any) -> NDArray[np.float64] | None:
    """The boxes of a layer's partitions when it knows them without a read (GeoParquet
    written by dask-geopandas records them in its metadata; ``calculate_spatial_partitions``
    sets them): its partitions are then used as they are, each read once, by the task
    that computes on it. ``None`` when they are not known."""
    regions = getattr(layer, "spatial_partitions", None)
    if regions is None or len(regions) != layer.npartitions:
        return None
    return np.asarray(regions.bounds, dtype=np.float64).reshape(-1, 4)


def _cut(
    layer: Any, inputs: list[Any], per_input: list[NDArray[np.float64]], count: int
) -> Partitioned:
    """The Hilbert runs of a layer whose input partitions have boxes ``per_input``."""
    lengths = [len(b) for b in per_input]
    firsts = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    boxes = np.concatenate(per_input) if per_input else np.empty((0, 4))
    whole = _box(boxes)
    x0, y0, x1, y1 = (0.0, 0.0, 0.0, 0.0) if np.isnan(whole[0]) else whole
    extent = (x0, y0, x1, y1)
    centres = np.column_stack([(boxes[:, 0] + boxes[:, 2]) / 2, (boxes[:, 1] + boxes[:, 3]) / 2])
    order = np.argsort(hilbert.keys(centres, extent), kind="stable")
    count = max(1, min(count, len(order)))
    frames, run_boxes = [], []
    owner = np.searchsorted(firsts, np.arange(len(order)), side="right") - 1
    for run in np.array_split(order, count):
        parts = owner[run]
        used = list(dict.fromkeys(parts.tolist()))
        rows = [run[parts == p] - firsts[p] for p in used]
        starts = [int(firsts[p]) for p in used]
        frames.append(dask.delayed(_take)(run, rows, starts, *[inputs[p] for p in used]))
        run_boxes.append(_box(boxes[run]))
    return Partitioned(frames, np.array(run_boxes, dtype=np.float64).reshape(-1, 4), meta_of(layer))


def _box(boxes: NDArray[np.float64]) -> list[float]:
    """The box around some boxes, NaN ones left out (NaN when all are)."""
    present = boxes[~np.isnan(boxes).any(axis=1)]
    if not len(present):
        return [np.nan] * 4
    return [*present[:, :2].min(axis=0).tolist(), *present[:, 2:].max(axis=0).tolist()]


def meeting(boxes: NDArray[np.float64], box: NDArray[np.float64]) -> list[int]:
    """The partitions whose boxes meet ``box`` (closed boxes; NaN boxes meet nothing).

    Examples
    --------
    >>> import numpy as np
    >>> meeting(np.array([[0, 0, 1, 1], [2, 2, 3, 3], [np.nan] * 4]), np.array([1, 1, 2, 2]))
    [0, 1]
    """
    with np.errstate(invalid="ignore"):
        hit = (
            (boxes[:, 0] <= box[2])
            & (box[0] <= boxes[:, 2])
            & (boxes[:, 1] <= box[3])
            & (box[1] <= boxes[:, 3])
        )
    return [int(k) for k in np.flatnonzero(hit)]
