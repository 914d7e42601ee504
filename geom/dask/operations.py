"""Overlay, dissolve, union_all, clip and erase of Dask GeoDataFrames, lazily.

Each operation partitions its layers spatially (:func:`geom.dask.partition.spatial`:
a pass that reads the boxes) and returns a lazy result whose tasks run geom's
single-process operations (:func:`geom.overlay`, :func:`geom.dissolve`, and
:func:`geom.batched.dissolve` for ``union_all``) on partitions: each task's pairs in
batched kernel calls over the kernel's threads, without the GIL (:mod:`geom.batched`),
so a task is one partition's share of the single-process work. The border rules,
which make the answer that of the single-process operation on the whole layers:

overlay
    Every feature is in exactly one partition. The task of left partition
    ``p`` overlays its features with *all* right features of the right
    partitions whose boxes meet ``p``'s box: it emits every intersection piece
    ``(i, j)`` with ``i`` in ``p`` (no other task holds ``i``, so no piece is
    emitted twice) and each left feature minus every right feature it could
    meet. For ``union`` and ``symmetric_difference``, the task of right
    partition ``q`` emits each right feature minus the left features of the
    partitions meeting ``q``.
dissolve
    The task of each partition unions each group's features there; the
    partial unions of a group are then unioned by a tree reduction (fan-in
    :data:`FAN_IN`). The other columns are aggregated by Dask's groupby over
    the input order, as pandas would over the whole frame.

Examples
--------
>>> import geopandas, dask_geopandas
>>> from shapely.geometry import box
>>> frame = geopandas.GeoDataFrame({"zone": ["a", "b", "a"]},
...     geometry=[box(0, 0, 1, 1), box(5, 5, 6, 6), box(1, 0, 2, 1)])
>>> layer = dask_geopandas.from_geopandas(frame, npartitions=2)
>>> out = dissolve(layer, by="zone").compute()
>>> out.area.to_dict()
{'a': 2.0, 'b': 1.0}
"""

from __future__ import annotations

from typing import Any

import dask
import dask.dataframe as dd
import geopandas
import numpy as np
import pandas as pd

import geom
from geom import batched, dataframes
from geom.aggregate import AGGREGATIONS, for_pandas
from geom.dask.partition import meeting, meta_of, spatial, spatial_all

__all__ = ["FAN_IN", "clip", "dissolve", "erase", "overlay", "union_all"]

FAN_IN = 8
"""How many partial unions one task of the dissolve's tree reduction unions."""

_LEFT_HOW = {
    "intersection": "intersection",
    "identity": "identity",
    "union": "identity",
    "difference": "difference",
    "symmetric_difference": "difference",
}
"""What a left partition's task computes against its right neighbours, per ``how``."""


def _as_layer(layer: Any, name: str) -> Any:
    """A dask-geopandas GeoDataFrame; a GeoDataFrame is made one (one partition)."""
    if isinstance(layer, geopandas.GeoDataFrame):
        import dask_geopandas

        return dask_geopandas.from_geopandas(layer, npartitions=1)
    if not hasattr(layer, "to_delayed") or not isinstance(meta_of(layer), geopandas.GeoDataFrame):
        raise TypeError(
            f"{name} must be a dask-geopandas GeoDataFrame (see geom.dask.read), "
            f"got {type(layer).__name__}"
        )
    return layer


def _together(parts: tuple[Any, ...]) -> Any:
    """The partitions' features as one GeoDataFrame (callers pass the empty meta
    frame alone when no partition is near)."""
    return pd.concat(parts) if len(parts) > 1 else parts[0]


def _suffixed(frame: Any, shared: set[str], suffix: str) -> Any:
    return frame.rename(columns={c: f"{c}{suffix}" for c in shared})


def _data_columns(frame: Any) -> set[str]:
    return set(frame.columns) - {frame.geometry.name}


def _left_task(how: str, columns: list[str], shared: set[str], left: Any, *right: Any) -> Any:
    """Pieces of a left partition against the right features of its neighbours."""
    others = _together(right)
    out = geom.overlay(left, others, how=_LEFT_HOW[how])
    if how == "symmetric_difference":  # difference keeps df1's names; xor suffixes them
        out = _suffixed(out, shared, "_1")
    return out.reindex(columns=columns) if how != "difference" else out


def _right_task(columns: list[str], shared: set[str], right: Any, *left: Any) -> Any:
    """A right partition's features minus the left features of its neighbours."""
    others = _together(left)
    out = _suffixed(geom.overlay(right, others, how="difference"), shared, "_2")
    return out.reindex(columns=columns)


def overlay(a: Any, b: Any, how: str = "intersection", *, npartitions: int | None = None) -> Any:
    """Overlay two Dask GeoDataFrames as :func:`geom.overlay` does, lazily.

    Parameters
    ----------
    a, b : dask_geopandas.GeoDataFrame (or geopandas.GeoDataFrame)
    how : {"intersection", "union", "identity", "symmetric_difference", "difference"}
        ``xor`` is accepted for ``symmetric_difference``.
    npartitions : int, optional
        Spatial partitions of each side (default: as many as it has).

    Returns
    -------
    dask_geopandas.GeoDataFrame
        The rows of ``geom.overlay(a, b, how)``: the same pieces with the same
        columns, grouped by partition (left partitions' pieces, then right
        partitions' remainders), each partition's index from 0.

    Examples
    --------
    >>> import geopandas, dask_geopandas
    >>> from shapely.geometry import box
    >>> a = geopandas.GeoDataFrame({"v": [1, 2]}, geometry=[box(0, 0, 2, 2), box(8, 8, 9, 9)])
    >>> b = geopandas.GeoDataFrame({"w": [3]}, geometry=[box(1, 1, 3, 3)])
    >>> out = overlay(dask_geopandas.from_geopandas(a, 2), b, how="intersection")
    >>> out.compute()[["v", "w"]].values.tolist(), out.compute().area.tolist()
    ([[1, 3]], [1.0])
    """
    kind = "symmetric_difference" if how == "xor" else how
    if kind not in dataframes.HOWS:
        raise ValueError(f"how must be one of {', '.join(dataframes.HOWS)}; got {how!r}")
    left, right = _as_layer(a, "a"), _as_layer(b, "b")
    meta = geom.overlay(meta_of(left), meta_of(right), how=kind)
    columns = list(meta.columns)
    shared = _data_columns(meta_of(left)) & _data_columns(meta_of(right))
    lefts, rights = spatial_all([left, right], npartitions)
    tasks = []
    for p, frame in enumerate(lefts.frames):
        near = [rights.frames[q] for q in meeting(rights.boxes, lefts.boxes[p])]
        tasks.append(
            dask.delayed(_left_task)(kind, columns, shared, frame, *(near or [rights.meta]))
        )
    if kind in ("union", "symmetric_difference"):
        for q, frame in enumerate(rights.frames):
            near = [lefts.frames[p] for p in meeting(lefts.boxes, rights.boxes[q])]
            tasks.append(dask.delayed(_right_task)(columns, shared, frame, *(near or [lefts.meta])))
    return dd.from_delayed(tasks, meta=meta, verify_meta=False)


def _group_unions(by: Any, dropna: bool, frame: Any) -> Any:
    """Each group's union in one partition: a frame of geometries indexed by group."""
    keyed = frame[[frame.geometry.name]].copy()
    return geom.dissolve(keyed, by=_keys(frame, by), dropna=dropna, sort=False)


def _keys(frame: Any, by: Any) -> Any:
    """The group keys of a frame's rows, as pandas' groupby takes them."""
    if by is None:
        return np.zeros(len(frame), dtype="int64")
    if isinstance(by, str):
        return frame[by]
    return [frame[b] for b in by]


def _merged(*partials: Any) -> Any:
    """The union of each group's partial unions (tasks of the tree reduction)."""
    together = pd.concat(partials)
    levels = list(range(together.index.nlevels))
    return geom.dissolve(together, level=levels, sort=False)


def _finish(geometries: Any, attributes: Any, sort: bool, as_index: bool) -> Any:
    """The dissolved frame: geometry first, then the aggregated columns, as geopandas."""
    result = geometries.join(attributes) if attributes is not None else geometries
    if sort:
        result = result.sort_index()
    return result.reset_index() if not as_index else result


def _list_aggregation() -> Any:
    """``list`` as a Dask aggregation: lists per partition, concatenated in order."""
    return dd.Aggregation(
        "list",
        chunk=lambda group: group.apply(list),
        agg=lambda lists: lists.apply(lambda parts: [v for part in parts for v in part]),
    )


def _for_dask(aggfunc: Any) -> Any:
    if aggfunc == "list":
        return _list_aggregation()
    if isinstance(aggfunc, dict):
        return {column: _for_dask(name) for column, name in aggfunc.items()}
    return for_pandas(aggfunc)


def dissolve(
    layer: Any,
    by: str | list[str] | None = None,
    agg: Any = "first",
    *,
    sort: bool = True,
    dropna: bool = True,
    as_index: bool = True,
    npartitions: int | None = None,
) -> Any:
    """Dissolve a Dask GeoDataFrame as :func:`geom.dissolve` does, lazily.

    Parameters
    ----------
    layer : dask_geopandas.GeoDataFrame (or geopandas.GeoDataFrame)
    by : column name or list of them, optional
        Without it, all features are one group.
    agg : str or dict, default "first"
        One of :data:`geom.aggregate.AGGREGATIONS` for every column, or a
        mapping of columns to them (the other columns are left out).
    sort, dropna, as_index
        As in ``GeoDataFrame.dissolve``.
    npartitions : int, optional
        Spatial partitions (default: as many as the layer has).

    Returns
    -------
    dask_geopandas.GeoDataFrame
        One partition: the dissolved frame of :func:`geom.dissolve`.
    """
    layer = _as_layer(layer, "layer")
    names = agg.values() if isinstance(agg, dict) else [agg]
    for name in names:
        if name not in AGGREGATIONS:
            raise ValueError(f"agg must be one of {', '.join(AGGREGATIONS)}; got {name!r}")
    meta_frame = meta_of(layer)
    meta = geom.dissolve(
        meta_frame, by=by, aggfunc=agg, sort=sort, dropna=dropna, as_index=as_index
    )
    parts = spatial(layer, npartitions)
    partials = [dask.delayed(_group_unions)(by, dropna, f) for f in parts.frames]
    while len(partials) > 1:
        partials = [
            dask.delayed(_merged)(*partials[k : k + FAN_IN])
            for k in range(0, len(partials), FAN_IN)
        ]
    attributes = None
    columns = [c for c in meta_frame.columns if c != meta_frame.geometry.name]
    others = [c for c in columns if by is None or c not in ([by] if isinstance(by, str) else by)]
    if others:
        data = layer[others].assign(__key=0) if by is None else layer[columns]
        grouped = data.groupby("__key" if by is None else by, sort=False, dropna=dropna)
        spec = _for_dask(agg)
        # a tree reduction into one partition: the result is one row per group and
        # goes to one task anyway, where Dask's default for many partitions would
        # shuffle the partial tables between workers first
        per_column = spec if isinstance(spec, dict) else dict.fromkeys(others, spec)
        table = grouped.agg(per_column, split_out=1)
        attributes = table.to_delayed()[0]
        if by is None:
            attributes = dask.delayed(_unnamed)(attributes)
    result = dask.delayed(_finish)(partials[0], attributes, sort, as_index)
    return dd.from_delayed([result], meta=meta, verify_meta=False)


def _unnamed(table: Any) -> Any:
    """The attributes of the one group of a dissolve without ``by``, keyed as geopandas
    keys it (0, no index name)."""
    return table.rename_axis(None)


def union_all(layer: Any, *, npartitions: int | None = None) -> Any:
    """The union of all features of a Dask GeoDataFrame, lazily.

    Returns
    -------
    dask.delayed.Delayed
        Computes to the :class:`geom.Shape` :func:`geom.union_all` gives.

    Examples
    --------
    >>> import geopandas
    >>> from shapely.geometry import box
    >>> frame = geopandas.GeoDataFrame(geometry=[box(0, 0, 2, 1), box(1, 0, 3, 1)])
    >>> union_all(frame).compute().area
    3.0
    """
    layer = _as_layer(layer, "layer")
    parts = spatial(layer, npartitions)
    partials = [dask.delayed(_geometry_union)(f.geometry) for f in parts.frames]
    while len(partials) > 1:
        partials = [
            dask.delayed(_geometry_union)(partials[k : k + FAN_IN])
            for k in range(0, len(partials), FAN_IN)
        ]
    whole = partials[0] if partials else []
    return dask.delayed(_shape_of)(whole)


def _geometry_union(geometries: Any) -> Any:
    """The union of some geometries (a partition's GeoSeries, or partial unions), as a
    shapely geometry: what travels between workers is shapely's (WKB), whose arrays
    arrive aligned, not a Shape's raw buffers."""
    column = batched.ragged(np.asarray(geometries, dtype=object), "partial")
    return dataframes.to_geometries([batched.dissolve(column, range(len(column)))])[0]


def _shape_of(geometry: Any) -> Any:
    """The Shape of the final union (its normalized form: already valid)."""
    if isinstance(geometry, list):
        return geom.union_all([])
    (shape,) = dataframes.from_geometries([geometry])
    return geom.union_all([shape])


def _each(op: str, shape: Any, frame: Any) -> Any:
    """``op(feature, shape)`` of every feature of a partition; empty results dropped."""
    if not len(frame):
        return frame
    results = dataframes.each(op, frame.geometry, shape)
    out = frame.copy()
    out[frame.geometry.name] = geopandas.GeoSeries(
        dataframes.to_geometries(results), index=frame.index, crs=frame.crs
    )
    return out[[not r.is_empty for r in results]]


def clip(layer: Any, shape: Any) -> Any:
    """Every feature intersected with one shape, lazily; features outside it are dropped.

    ``shape`` is anything :func:`geom.shape` accepts. Columns and index are kept
    (as ``geopandas.clip`` keeps them).

    Examples
    --------
    >>> import geopandas
    >>> from shapely.geometry import box
    >>> frame = geopandas.GeoDataFrame({"v": [1, 2]}, geometry=[box(0, 0, 2, 2), box(5, 5, 6, 6)])
    >>> clip(frame, box(1, 1, 3, 3)).compute().area.to_dict()
    {0: 1.0}
    """
    return _feature_wise("intersection", layer, shape)


def erase(layer: Any, shape: Any) -> Any:
    """Every feature minus one shape, lazily; features it covers are dropped.

    Examples
    --------
    >>> import geopandas
    >>> from shapely.geometry import box
    >>> frame = geopandas.GeoDataFrame({"v": [1, 2]}, geometry=[box(0, 0, 2, 2), box(5, 5, 6, 6)])
    >>> erase(frame, box(1, 1, 6, 6)).compute().area.to_dict()
    {0: 3.0}
    """
    return _feature_wise("difference", layer, shape)


def _feature_wise(op: str, layer: Any, shape: Any) -> Any:
    layer = _as_layer(layer, "layer")
    operand = geom.union_all([geom.shape(shape)])
    return layer.map_partitions(lambda frame: _each(op, operand, frame), meta=meta_of(layer))
