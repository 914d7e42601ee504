"""Overlay and dissolve on GeoDataFrames, as geopandas does them, computed by geom.

:func:`overlay` and :func:`dissolve` take and return ``geopandas.GeoDataFrame``
objects with the semantics of ``geopandas.overlay`` and
``GeoDataFrame.dissolve``: the same ``how`` values, the same columns (names
both frames use get the suffixes ``_1`` and ``_2``), the same row order and
index (a fresh ``RangeIndex`` for overlay; the group keys, sorted, for
dissolve), the same aggregation of the other columns (pandas' own). Only the
geometry is geom's: every feature is normalized by the kernel (its union with
nothing, which makes invalid rings valid as ``make_valid`` would), pieces are
computed exactly on the kernel's grid, and every output is a valid Polygon or
MultiPolygon.

The work itself is :mod:`geom.batched`'s (the geometry column as ragged arrays,
the pairs whose boxes meet found in one packed R-tree query, all pieces and all
remainders in batched kernel calls over threads, a dissolve group as one kernel
call); this module builds the frames geopandas would.
Requires geopandas (``pip install 'geom[geopandas]'``).

Examples
--------
>>> import geopandas
>>> from shapely.geometry import box
>>> left = geopandas.GeoDataFrame({"name": ["a"]}, geometry=[box(0, 0, 2, 2)])
>>> right = geopandas.GeoDataFrame(
...     {"name": ["b", "c"]}, geometry=[box(1, 1, 3, 3), box(5, 5, 6, 6)])
>>> out = overlay(left, right, how="intersection")
>>> list(out.columns), out.area.tolist()
(['name_1', 'name_2', 'geometry'], [1.0])
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import geopandas
import numpy as np
import pandas as pd
import shapely

from geom import batched, core, layer
from geom.aggregate import for_pandas
from geom.core import Shape
from geom.errors import DegenerateGeometryWarning
from geom.io import closed_layout
from geom.layer import Feature

__all__ = ["HOWS", "dissolve", "each", "from_geometries", "overlay", "to_geometries"]

HOWS = ("intersection", "union", "identity", "symmetric_difference", "difference")
"""geopandas' ``how`` values (geom's ``xor`` is accepted for ``symmetric_difference``)."""


def from_geometries(geometries: Any, label: str = "row") -> list[Shape | None]:
    """Shapes of a GeoSeries or an array of shapely geometries (``None`` where missing).

    The rings are read as given (through :func:`geom.batched.ragged`, which also
    raises its ``GeoJSONError`` for a geometry that is not polygonal); empty
    geometries are empty shapes.

    Examples
    --------
    >>> from shapely.geometry import box
    >>> [None if s is None else s.area for s in from_geometries([box(0, 0, 1, 2), None])]
    [2.0, None]
    """
    column = batched.ragged(geometries, label)
    missing = shapely.is_missing(
        np.asarray(getattr(geometries, "values", geometries), dtype=object)
    )
    return [None if gone else column.row_shape(k) for k, gone in enumerate(missing.tolist())]


def to_geometries(shapes: Sequence[Shape]) -> Any:
    """Shapely geometries of shapes: a Polygon where a shape has one polygon (as
    GEOS's overlay gives), else a MultiPolygon (empty for an empty shape).

    Examples
    --------
    >>> import geom
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> [g.geom_type for g in to_geometries([geom.shape(square), geom.union_all([])])]
    ['Polygon', 'MultiPolygon']
    """
    out = np.empty(len(shapes), dtype=object)
    if not len(shapes):
        return out
    dimensions = {shape.dimension for shape in shapes if not shape.is_empty} or {2}
    if len(dimensions) > 1:  # 2D and 3D shapes: each its own ragged array
        for position, shape in enumerate(shapes):
            out[position] = to_geometries([shape])[0]
        return out
    # all shapes as one ragged MultiPolygon array: one shapely call, no per-shape loop
    (dimension,) = dimensions
    coords = [shape.coords.reshape(-1, dimension) for shape in shapes]
    vertices = np.cumsum([0, *(len(c) for c in coords)])
    rings = np.cumsum([0, *(len(shape.ring_offsets) - 1 for shape in shapes)])
    ring_offsets = np.concatenate(
        [
            [0],
            *(shape.ring_offsets[1:] + base for shape, base in zip(shapes, vertices, strict=False)),
        ]
    )
    polygon_offsets = np.concatenate(
        [
            [0],
            *(shape.polygon_offsets[1:] + base for shape, base in zip(shapes, rings, strict=False)),
        ]
    )
    counts = np.array([len(shape.polygon_offsets) - 1 for shape in shapes], dtype=np.int64)
    parts = np.concatenate([[0], np.cumsum(counts)])
    points, closed = closed_layout(np.concatenate(coords), ring_offsets.astype(np.int64))
    multi = shapely.from_ragged_array(
        shapely.GeometryType.MULTIPOLYGON,
        np.ascontiguousarray(points),
        (closed, polygon_offsets.astype(np.int64), parts),
    )
    single = counts == 1
    out[:] = multi
    out[single] = shapely.get_geometry(multi[single], 0)
    return out


def each(op: str, geometries: Any, b: Any, grid_size: float | None = None) -> list[Shape]:
    """``op(geometry, b)`` for every geometry of a GeoSeries (an empty shape where it
    is missing), with :func:`geom.layer.each` (only the polygons of ``b`` near each
    geometry take part).

    Examples
    --------
    >>> from shapely.geometry import box
    >>> [s.area for s in each("intersection", [box(0, 0, 2, 2), None], box(1, 1, 3, 3))]
    [1.0, 0.0]
    """
    operand = core.union_all([core.as_shape(b, None, "b")], None, grid_size).shape
    features = [
        Feature(position, shape) for position, shape in enumerate(from_geometries(geometries))
    ]
    normalized, messages = layer.normalized(features, grid_size)
    for message in messages:
        warnings.warn(DegenerateGeometryWarning(message), stacklevel=2)
    return [f.region for f in layer.each(op, normalized, operand, grid_size=grid_size)]


def _column(frame: Any, name: str) -> batched.Ragged:
    """The frame's geometry column, as :mod:`geom.batched` computes on it."""
    if not isinstance(frame, geopandas.GeoDataFrame):
        raise TypeError(f"{name} must be a geopandas.GeoDataFrame, got {type(frame).__name__}")
    return batched.ragged(frame.geometry, f"{name} row")


def overlay(
    df1: Any,
    df2: Any,
    how: str = "intersection",
    keep_geom_type: bool | None = None,
    make_valid: bool = True,
    *,
    grid_size: float | None = None,
) -> Any:
    """Overlay two GeoDataFrames of polygons, as ``geopandas.overlay`` does.

    Parameters
    ----------
    df1, df2 : geopandas.GeoDataFrame
        Polygons and MultiPolygons (missing and empty geometries take no part).
    how : {"intersection", "union", "identity", "symmetric_difference", "difference"}
        Which pieces to keep (``xor`` is accepted too); see :func:`geom.layer.overlay`.
    keep_geom_type : None or True
        geom's pieces are always polygonal, so the lines and points where
        features only touch never appear (geopandas drops them by default too);
        ``False`` (keep them) is refused.
    make_valid : bool, default True
        Invalid input rings are made valid by the normalization; with ``False``
        an invalid input geometry is a ``ValueError``, as in geopandas.
    grid_size : float, optional
        Grid spacing of every operation (default: fitted to each pair).

    Returns
    -------
    geopandas.GeoDataFrame
        Columns of ``df1`` then ``df2`` (names both use suffixed ``_1``, ``_2``;
        ``difference`` keeps ``df1``'s columns as they are), then the geometry;
        a ``RangeIndex``; the CRS of ``df1``. Rows: the intersection pieces by
        ``df1`` row then ``df2`` row, then ``df1``'s remainders, then ``df2``'s.

    Raises
    ------
    TypeError
        An input is not a GeoDataFrame.
    ValueError
        ``how`` is unknown; ``keep_geom_type=False``; an invalid geometry with
        ``make_valid=False``.
    GeoJSONError
        A geometry is not polygonal.

    Examples
    --------
    >>> import geopandas
    >>> from shapely.geometry import box
    >>> a = geopandas.GeoDataFrame({"v": [1, 2]}, geometry=[box(0, 0, 2, 2), box(2, 2, 4, 4)])
    >>> b = geopandas.GeoDataFrame({"w": [1]}, geometry=[box(1, 1, 3, 3)])
    >>> out = overlay(a, b, how="union")
    >>> out[["v", "w"]].to_dict("list"), out.area.tolist()
    ({'v': [1.0, 2.0, 1.0, 2.0, nan], 'w': [1.0, 1.0, nan, nan, 1.0]}, [1.0, 1.0, 3.0, 3.0, 2.0])
    """
    kind = "symmetric_difference" if how == "xor" else how
    if kind not in HOWS:
        raise ValueError(f"how must be one of {', '.join(HOWS)}; got {how!r}")
    if keep_geom_type is False:
        raise ValueError("keep_geom_type=False: geom computes polygonal pieces only")
    left, right = _column(df1, "df1"), _column(df2, "df2")
    if not make_valid:
        for name, column in (("df1", left), ("df2", right)):
            rows = np.flatnonzero(column.has_polygons()).tolist()
            invalid = sum(1 for row in rows if core.validate(column.row_shape(row), False))
            if invalid:
                raise ValueError(
                    f"make_valid=False with {invalid} invalid geometries in {name}: "
                    "use make_valid=True or make them valid first"
                )
    pieces = batched.overlay(left, right, kind, grid_size=grid_size)
    return _frame(df1, df2, kind, pieces)


def _frame(df1: Any, df2: Any, kind: str, pieces: batched.Pieces) -> Any:
    """The GeoDataFrame geopandas' overlay builds, for geom's pieces."""
    geometries = pieces.geometries()
    crs = df1.crs
    if kind == "difference":
        rows = pieces.left.tolist()
        out = df1.iloc[rows].copy()
        out[df1.geometry.name] = geopandas.GeoSeries(geometries, index=out.index, crs=crs)
        return out.reset_index(drop=True)
    data1 = _data(df1)
    data2 = _data(df2)
    shared = set(data1.columns) & set(data2.columns)
    data1 = data1.rename(columns={c: f"{c}_1" for c in shared})
    data2 = data2.rename(columns={c: f"{c}_2" for c in shared})
    # "identity" keeps df1's columns as they are where df2 has no partner name
    groups: list[Any] = []
    has_left, has_right = pieces.left >= 0, pieces.right >= 0
    for side, chosen in (
        ("both", has_left & has_right),
        ("left", has_left & ~has_right),
        ("right", ~has_left & has_right),
    ):
        positions = np.flatnonzero(chosen)
        if not len(positions):
            continue
        part = pd.DataFrame(index=range(len(positions)))
        if side in ("both", "left"):
            part = part.join(data1.iloc[pieces.left[positions]].reset_index(drop=True))
        if side in ("both", "right"):
            part = part.join(data2.iloc[pieces.right[positions]].reset_index(drop=True))
        part["geometry"] = geopandas.GeoSeries(geometries[positions], crs=crs)
        groups.append(part)
    columns = [*data1.columns, *data2.columns, "geometry"]
    if groups:
        result = pd.concat(groups, ignore_index=True, sort=False)
    else:  # geopandas' empty result: the merged columns of empty frames
        result = pd.concat([data1.iloc[:0], data2.iloc[:0].reset_index(drop=True)], axis=1).assign(
            geometry=geopandas.GeoSeries([], crs=crs)
        )
        if kind in ("union", "symmetric_difference"):
            result = result.astype({c: float for c in columns[:-1] if _is_integer(result[c])})
    result = result.reindex(columns=columns)
    return geopandas.GeoDataFrame(result, geometry="geometry", crs=crs)


def _is_integer(column: Any) -> bool:
    return bool(pd.api.types.is_integer_dtype(column.dtype))


def _data(frame: Any) -> Any:
    """The frame without its geometry, rows numbered from 0."""
    return frame.drop(columns=frame.geometry.name).reset_index(drop=True)


def dissolve(
    df: Any,
    by: Any = None,
    aggfunc: Any = "first",
    as_index: bool = True,
    level: Any = None,
    sort: bool = True,
    observed: bool = False,
    dropna: bool = True,
    *,
    grid_size: float | None = None,
    **kwargs: Any,
) -> Any:
    """Dissolve a GeoDataFrame's polygons by group, as ``GeoDataFrame.dissolve`` does.

    The attribute columns are aggregated by pandas exactly as geopandas does
    (``aggfunc``: a name, a function, a list, or a mapping of columns to them;
    the names of :mod:`geom.aggregate` include ``"list"``); each group's
    geometry is geom's :func:`~geom.union_all` of its rows.

    Parameters
    ----------
    df : geopandas.GeoDataFrame
    by, level, sort, observed, dropna, as_index
        As in ``GeoDataFrame.dissolve`` (pandas' ``groupby``); without ``by`` and
        ``level`` all rows are one group.
    aggfunc : str, callable, list or dict, default "first"
    grid_size : float, optional
        Grid spacing of the unions (default: fitted to each group).
    **kwargs
        Passed to pandas' ``agg``.

    Returns
    -------
    geopandas.GeoDataFrame
        One row per group, indexed by the group keys (sorted unless
        ``sort=False``), the geometry column first, then the aggregated columns.

    Examples
    --------
    >>> import geopandas
    >>> from shapely.geometry import box
    >>> df = geopandas.GeoDataFrame({"zone": ["b", "a", "a"], "pop": [1, 2, 3]},
    ...     geometry=[box(5, 0, 6, 1), box(0, 0, 1, 1), box(1, 0, 2, 1)])
    >>> out = dissolve(df, by="zone", aggfunc={"pop": "sum"})
    >>> out["pop"].to_dict(), out.area.to_dict(), out.geom_type.tolist()
    ({'a': 5, 'b': 1}, {'a': 2.0, 'b': 1.0}, ['Polygon', 'Polygon'])
    """
    column = _column(df, "df")
    if by is None and level is None:
        by = np.zeros(len(df), dtype="int64")
    groupby = {"by": by, "level": level, "sort": sort, "observed": observed, "dropna": dropna}
    data = df.drop(labels=df.geometry.name, axis=1)
    aggregated = data.groupby(**groupby).agg(for_pandas(aggfunc), **kwargs)
    aggregated.columns = aggregated.columns.to_flat_index()
    positions = pd.Series(np.arange(len(df)), index=df.index)
    members = positions.groupby(**{**groupby, "by": _positional(by, df)}).agg(list)

    unions = to_geometries([batched.dissolve(column, rows, grid_size) for rows in members])
    geometry = geopandas.GeoSeries(unions, index=members.index, crs=df.crs, name=df.geometry.name)
    result = geopandas.GeoDataFrame(
        {df.geometry.name: geometry}, geometry=df.geometry.name, crs=df.crs
    ).join(aggregated)
    if not as_index:
        result = result.reset_index()
    return result


def _positional(by: Any, df: Any) -> Any:
    """``by`` for grouping a Series of row positions indexed like ``df``: column names
    become the columns' values (a Series groups by arrays, not by names)."""
    if isinstance(by, str) or (np.ndim(by) == 0 and by is not None):
        return df[by] if by in df.columns else by
    if isinstance(by, list) and all(isinstance(b, str) and b in df.columns for b in by):
        return [df[b] for b in by]
    return by
