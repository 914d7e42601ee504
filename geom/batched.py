"""Overlay and dissolve of whole columns of geometries, in batched kernel calls.

The GeoDataFrame operations (:mod:`geom.dataframes`) and, through them, the Dask
tasks (:mod:`geom.dask`) run here. A column of polygonal geometries is held as one
:class:`Ragged` (shapely's ragged arrays: coordinates, ring, polygon and part
offsets, and every row's box), so that nothing is done per row in Python that numpy
can do for all rows at once:

* the pairs of rows whose boxes meet come from one :meth:`geom.index.BoxIndex.query_pairs`
  call;
* the pieces of all pairs are computed by one :func:`geom.core.boolean_pairs` call (the
  kernel's threads, the GIL released), and so are all the remainders (a row minus the
  rows of the other side it could meet, those rows passed as one operand: under
  polygon structure the polygons of an operand are unioned);
* a dissolve group is one operand holding all its rows' polygons, whose normal form
  (one kernel call) is the group's union.

The rows are handed to the kernel as read: the kernel fixes orientation and makes
invalid rings valid as part of every operation, so no separate normalization pass is
made. What that pass would have reported still is: a row with a ring the kernel
dropped as degenerate gets the warning a normalization of that row gives, and an
input the kernel refuses raises the error that row's normalization raises (found by
computing the rows of the failing call one by one).

Examples
--------
>>> from shapely.geometry import box
>>> left = ragged([box(0, 0, 2, 2), box(5, 5, 6, 6)], "df1 row")
>>> right = ragged([box(1, 1, 3, 3)], "df2 row")
>>> pieces = overlay(left, right, "identity")
>>> pieces.left.tolist(), pieces.right.tolist(), [s.area for s in pieces.shapes]
([0, 0, 1], [0, -1, -1], [1.0, 3.0, 1.0])
>>> dissolve(left, [0, 1]).area
5.0
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

from geom import core
from geom.core import Shape
from geom.errors import DegenerateGeometryWarning, GeoJSONError, InvalidGeometryError
from geom.index import BoxIndex

__all__ = ["Pieces", "Ragged", "dissolve", "overlay", "ragged"]

_POLYGONAL = {
    shapely.GeometryType.POLYGON,
    shapely.GeometryType.MULTIPOLYGON,
    shapely.GeometryType.MISSING,
}

_EMPTY = Shape(np.empty((0, 2)), [0], [0])

_HOWS = ("intersection", "union", "identity", "difference", "xor")

_CHUNK = 2048
"""Pairs handed to the kernel at once (their operands are built just before)."""


@dataclass(frozen=True, slots=True)
class Ragged:
    """A column of Polygons and MultiPolygons in one flat layout.

    Attributes
    ----------
    coords : ndarray, shape (n, 2) or (n, 3)
    ring_offsets : ndarray of int64
        Ring ``r`` is ``coords[ring_offsets[r]:ring_offsets[r + 1]]`` (closed, as
        shapely stores it).
    polygon_offsets : ndarray of int64
        Polygon ``p`` is rings ``polygon_offsets[p]`` to ``polygon_offsets[p + 1]``.
    part_offsets : ndarray of int64
        Row ``i`` is polygons ``part_offsets[i]`` to ``part_offsets[i + 1]`` (none
        for a missing or empty geometry).
    boxes : ndarray, shape (rows, 4)
        Each row's (minx, miny, maxx, maxy); NaN where it has no polygon.
    label : str
        How errors name a row (``"df1 row"``: ``df1 row 3``).
    """

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    part_offsets: NDArray[np.int64]
    boxes: NDArray[np.float64]
    label: str

    def __len__(self) -> int:
        """Number of rows."""
        return len(self.part_offsets) - 1

    def has_polygons(self) -> NDArray[np.bool_]:
        """Whether each row has a polygon (not missing, not empty)."""
        return np.asarray(np.diff(self.part_offsets) > 0)

    def shape(self, rows: Sequence[int] | NDArray[np.int64]) -> Shape:
        """One Shape holding the polygons of ``rows`` (as read; their union once
        computed, under polygon structure).

        Examples
        --------
        >>> from shapely.geometry import box
        >>> column = ragged([box(0, 0, 1, 1), None, box(2, 0, 3, 1)], "row")
        >>> column.shape([0, 2]).area, column.shape([1]).is_empty
        (2.0, True)
        """
        rows = np.asarray(rows, dtype=np.int64)
        polygons = _ranges(self.part_offsets[rows], self.part_offsets[rows + 1])
        rings = _ranges(self.polygon_offsets[polygons], self.polygon_offsets[polygons + 1])
        points = _ranges(self.ring_offsets[rings], self.ring_offsets[rings + 1])
        ring_lengths = self.ring_offsets[rings + 1] - self.ring_offsets[rings]
        polygon_rings = self.polygon_offsets[polygons + 1] - self.polygon_offsets[polygons]
        return Shape(
            self.coords[points],
            np.concatenate([[0], np.cumsum(ring_lengths)]),
            np.concatenate([[0], np.cumsum(polygon_rings)]),
        )

    def row_shape(self, row: int) -> Shape:
        """The Shape of one row (its polygons are contiguous: slices, no gather)."""
        first, last = int(self.part_offsets[row]), int(self.part_offsets[row + 1])
        if first == last:
            return _EMPTY
        rings = self.polygon_offsets[first : last + 1]
        points = self.ring_offsets[rings[0] : rings[-1] + 1]
        return Shape(self.coords[points[0] : points[-1]], points - points[0], rings - rings[0])


def ragged(geometries: Any, label: str = "row") -> Ragged:
    """A GeoSeries or an array of shapely geometries as one :class:`Ragged`.

    Raises
    ------
    GeoJSONError
        A geometry is not polygonal (``label N: Point is not polygonal``, N its
        index label in a GeoSeries, else its position).

    Examples
    --------
    >>> from shapely.geometry import box
    >>> column = ragged([box(0, 0, 1, 2), None], "row")
    >>> len(column), column.has_polygons().tolist(), column.boxes[0].tolist()
    (2, [True, False], [0.0, 0.0, 1.0, 2.0])
    """
    values = np.asarray(getattr(geometries, "values", geometries), dtype=object)
    kinds = shapely.get_type_id(values)
    bad = np.flatnonzero(~np.isin(kinds, list(_POLYGONAL)))
    if len(bad):
        position = int(bad[0])
        index = None if isinstance(geometries, list | tuple | np.ndarray) else geometries.index
        name = position if index is None else index[position]
        shown = repr(name) if isinstance(name, str) else str(name)
        raise GeoJSONError(f"{label} {shown}: {values[position].geom_type} is not polygonal")
    empty = np.zeros(0, dtype=np.int64)
    if not len(values):
        return Ragged(
            np.empty((0, 2)), empty + 0, empty + 0, np.zeros(1, np.int64), np.empty((0, 4)), label
        )
    kind, coords, offsets = shapely.to_ragged_array(values, include_z=None)
    if kind == shapely.GeometryType.POLYGON:  # all Polygons: one part each
        (ring_offsets, polygon_offsets), part_offsets = offsets, np.arange(len(values) + 1)
    else:
        ring_offsets, polygon_offsets, part_offsets = offsets
    parts = np.asarray(part_offsets, dtype=np.int64)
    # shapely gives a missing or empty Polygon one polygon of no rings: here it has none
    rings_of = np.diff(np.asarray(polygon_offsets, dtype=np.int64))
    hollow = np.concatenate([[0], np.cumsum(rings_of == 0)])
    counts = np.diff(parts) - (hollow[parts[1:]] - hollow[parts[:-1]])
    polygon_offsets = np.concatenate([[0], np.cumsum(rings_of[rings_of > 0])])
    parts = np.concatenate([[0], np.cumsum(counts)])
    boxes = np.asarray(shapely.bounds(values), dtype=np.float64).reshape(-1, 4)
    return Ragged(
        np.ascontiguousarray(coords, dtype=np.float64),
        np.asarray(ring_offsets, dtype=np.int64),
        np.asarray(polygon_offsets, dtype=np.int64),
        parts,
        boxes,
        label,
    )


def _ranges(starts: NDArray[np.int64], stops: NDArray[np.int64]) -> NDArray[np.int64]:
    """``concatenate([arange(a, b) for a, b in zip(starts, stops)])``, without the loop."""
    lengths = stops - starts
    total = int(lengths.sum())
    if not total:
        return np.zeros(0, dtype=np.int64)
    ends = np.cumsum(lengths)
    out: NDArray[np.int64] = np.repeat(starts - ends + lengths, lengths)
    return out + np.arange(total, dtype=np.int64)


@dataclass(frozen=True, slots=True)
class Pieces:
    """The pieces of an overlay, in geopandas' order.

    Attributes
    ----------
    left, right : ndarray of int64
        The rows of ``df1`` and ``df2`` each piece comes from (``-1``: none).
    shapes : list of Shape
    """

    left: NDArray[np.int64]
    right: NDArray[np.int64]
    shapes: list[Shape]


def overlay(left: Ragged, right: Ragged, how: str, grid_size: float | None = None) -> Pieces:
    """The pieces of ``geopandas.overlay(left, right, how)``, computed by geom.

    Pieces, each with area: the intersections of the rows whose boxes meet (by left
    row, then right row) for ``intersection``, ``union`` and ``identity``; each left
    row minus the right rows it could meet for all but ``intersection``; each right
    row minus the left rows for ``union`` and ``symmetric_difference`` (``xor``).

    Examples
    --------
    >>> from shapely.geometry import box
    >>> a = ragged([box(0, 0, 2, 2)], "df1 row")
    >>> b = ragged([box(1, 1, 3, 3)], "df2 row")
    >>> pieces = overlay(a, b, "xor")
    >>> pieces.left.tolist(), pieces.right.tolist(), [s.area for s in pieces.shapes]
    ([0, -1], [-1, 0], [3.0, 3.0])
    """
    kind = "xor" if how == "symmetric_difference" else core.ALIASES.get(how, how)
    if kind not in _HOWS:
        raise ValueError(f"how must be one of {', '.join(_HOWS)}; got {how!r}")
    grid = core.check_grid_size(grid_size)
    for column in (left, right):
        _check_finite(column, grid)
    which, ids = BoxIndex(right.boxes).query_pairs(left.boxes)
    out_left: list[NDArray[np.int64]] = []
    out_right: list[NDArray[np.int64]] = []
    shapes: list[Shape] = []

    def keep(rows_1: NDArray[np.int64], rows_2: NDArray[np.int64], found: list[Shape]) -> None:
        kept = [k for k, shape in enumerate(found) if not shape.is_empty]
        out_left.append(rows_1[kept])
        out_right.append(rows_2[kept])
        shapes.extend(found[k] for k in kept)

    left_shapes, right_shapes = _Rows(left), _Rows(right)
    warned: set[tuple[int, int]] = set()  # (id of column, row): each row warned once
    if kind in ("intersection", "union", "identity"):
        pairs = list(zip(which.tolist(), ids.tolist(), strict=True))
        found = _computed(
            "intersection",
            [(left_shapes[i], right_shapes[j]) for i, j in pairs],
            [((left, i), (right, j)) for i, j in pairs],
            grid,
            warned,
        )
        keep(which, ids, found)
    if kind != "intersection":
        rows = np.flatnonzero(left.has_polygons())
        partners = _grouped(which, ids, len(left))
        found = _remainders(left_shapes, rows, right_shapes, partners, grid, warned)
        keep(rows, np.full(len(rows), -1), found)
    if kind in ("union", "xor"):
        rows = np.flatnonzero(right.has_polygons())
        partners = _grouped(ids, which, len(right))
        found = _remainders(right_shapes, rows, left_shapes, partners, grid, warned)
        keep(np.full(len(rows), -1), rows, found)
    empty = np.zeros(0, dtype=np.int64)
    return Pieces(
        np.concatenate(out_left) if out_left else empty,
        np.concatenate(out_right) if out_right else empty,
        shapes,
    )


class _Rows:
    """The Shape of each row of a column, built once, when first asked for."""

    def __init__(self, column: Ragged) -> None:
        self.column = column
        self._shapes: dict[int, Shape] = {}

    def __getitem__(self, row: int) -> Shape:
        shape = self._shapes.get(row)
        if shape is None:
            shape = self._shapes[row] = self.column.row_shape(row)
        return shape

    def together(self, rows: NDArray[np.int64]) -> Shape:
        """One Shape of the polygons of ``rows`` (one row: its own Shape)."""
        if not len(rows):
            return _EMPTY
        if len(rows) == 1:
            return self[int(rows[0])]
        return self.column.shape(rows)


def _grouped(
    keys: NDArray[np.int64], values: NDArray[np.int64], size: int
) -> list[NDArray[np.int64]]:
    """``values`` split by ``keys`` (sorted or not) into ``size`` arrays, values sorted."""
    order = np.lexsort((values, keys))
    cuts = np.searchsorted(keys[order], np.arange(size + 1))
    ordered = values[order]
    return [ordered[cuts[k] : cuts[k + 1]] for k in range(size)]


def _remainders(
    own: _Rows,
    rows: NDArray[np.int64],
    other: _Rows,
    partners: list[NDArray[np.int64]],
    grid: float | None,
    warned: set[tuple[int, int]],
) -> list[Shape]:
    """Each row minus the union of the other column's rows its box meets (nothing:
    the row's own normal form)."""
    operands = [(own[r], other.together(partners[r])) for r in rows.tolist()]
    sources = [((own.column, r), (other.column, partners[r])) for r in rows.tolist()]
    return _computed("difference", operands, sources, grid, warned)


_Source = tuple[Ragged, Any]
"""Where an operand comes from: a column and a row (or an array of rows)."""


def _computed(
    op: str,
    pairs: list[tuple[Shape, Shape]],
    sources: list[tuple[_Source, _Source]],
    grid: float | None,
    warned: set[tuple[int, int]],
) -> list[Shape]:
    """``op`` of every pair over the kernel's threads, in chunks; errors and dropped
    rings reported as the normalization of the rows they come from would (each row
    once: ``warned`` holds those already warned about)."""
    threads = core.thread_count()
    out: list[Shape] = []
    for start in range(0, len(pairs), _CHUNK):
        chunk = pairs[start : start + _CHUNK]
        entries = core.boolean_pairs(op, chunk, grid, "ignore", threads)
        for k, entry in enumerate(entries):
            origin = sources[start + k]
            if isinstance(entry, Exception):
                raise _row_error(entry, origin, grid)
            if entry.degenerate:
                for position in {d[0] for d in entry.degenerate}:
                    _warn_rows(origin[int(position)], grid, warned)
            out.append(entry.shape)
    return out


def _rows_of(source: _Source) -> list[int]:
    return [int(r) for r in np.atleast_1d(source[1])]


def _row_outcome(column: Ragged, row: int, grid: float | None) -> core.Outcome:
    """The normalization of one row, errors and rings named ``feature N``."""
    return core.normalize(column.row_shape(row), grid, f"feature {row}")


def _warn_rows(source: _Source, grid: float | None, warned: set[tuple[int, int]]) -> None:
    """The degenerate-ring warning of each row of ``source`` not yet warned about."""
    column = source[0]
    for row in _rows_of(source):
        if (id(column), row) in warned:
            continue
        warned.add((id(column), row))
        warning = _row_outcome(column, row, grid).degenerate_warning()
        if warning is not None:
            name = column.label.split()[0]
            warnings.warn(DegenerateGeometryWarning(f"{name}: {warning}"), stacklevel=5)


def _row_error(error: Exception, origin: tuple[_Source, ...], grid: float | None) -> Exception:
    """The error of the first row of ``origin`` that fails alone, else ``error`` saying
    which rows the call combined."""
    for source in origin:
        for row in _rows_of(source):
            try:
                _row_outcome(source[0], row, grid)
            except InvalidGeometryError as alone:
                alone.context = source[0].label.split()[0]
                return alone
    if isinstance(error, InvalidGeometryError):
        located = copy.copy(error)
        located.context = " with ".join(f"{s[0].label}s {_shown(_rows_of(s))}" for s in origin)
        return located
    return error


def _shown(rows: list[int]) -> str:
    return ", ".join(map(str, rows[:5])) + (", ..." if len(rows) > 5 else "")


def _check_finite(column: Ragged, grid: float | None) -> None:
    """A row with a non-finite coordinate raises its normalization's error now: its
    box is NaN, so it would meet nothing and never reach the kernel."""
    bad = ~np.isfinite(column.coords).all(axis=1)
    if not bad.any():
        return
    point = int(np.argmax(bad))
    ring = int(np.searchsorted(column.ring_offsets, point, side="right")) - 1
    polygon = int(np.searchsorted(column.polygon_offsets, ring, side="right")) - 1
    row = int(np.searchsorted(column.part_offsets, polygon, side="right")) - 1
    raise _row_error(ValueError("non-finite coordinate"), ((column, row),), grid)


def dissolve(column: Ragged, rows: Sequence[int], grid_size: float | None = None) -> Shape:
    """The union of some rows of a column: one kernel call on all their polygons.

    Raises
    ------
    InvalidGeometryError
        A row cannot be computed (the error its own normalization raises, named
        ``feature N``), or the rows cannot be together (context: which rows).

    Examples
    --------
    >>> from shapely.geometry import box
    >>> column = ragged([box(0, 0, 2, 1), box(1, 0, 3, 1), box(9, 9, 10, 10)], "df row")
    >>> dissolve(column, [0, 1]).area
    3.0
    """
    grid = core.check_grid_size(grid_size)
    chosen = [int(r) for r in rows]
    try:
        outcome = core.normalize(column.shape(chosen), grid)
    except InvalidGeometryError as error:
        raise _row_error(error, ((column, np.asarray(chosen)),), grid) from None
    if outcome.degenerate:
        polygons_of = np.repeat(
            np.asarray(chosen), np.diff(column.part_offsets)[np.asarray(chosen, dtype=np.int64)]
        )
        dropped = sorted({int(polygons_of[d[1]]) for d in outcome.degenerate})
        _warn_rows((column, np.asarray(dropped)), grid, set())
    return outcome.shape
