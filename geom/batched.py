"""Overlay and dissolve of whole columns of geometries, in batched kernel calls.

The GeoDataFrame operations (:mod:`geom.dataframes`) and, through them, the Dask
tasks (:mod:`geom.dask`) run here. A column of polygonal geometries is held as one
:class:`Ragged` (shapely's ragged arrays: coordinates, ring, polygon and part
offsets, and every row's box), so that nothing is done per row in Python that numpy
can do for all rows at once:

* the pairs of rows whose boxes meet come from one :func:`geom.index.meeting_pairs`
  call (one vectorized walk of an R-tree over the larger side's boxes);
* the pieces of all pairs are computed by one :func:`geom.core.boolean_ragged` call
  (the columns' buffers and the pairs' row indices cross once; the kernel's threads,
  the GIL released; one ragged answer set back), and so are all the remainders (a row
  minus the rows of the other side it could meet, those rows passed as one operand:
  under polygon structure the polygons of an operand are unioned);
* a dissolve group is one operand holding all its rows' polygons, whose normal form
  (one kernel call) is the group's union.

A column of 3D rows goes pair by pair instead (:func:`geom.core.boolean_pairs`: each
pair's plane is found in Python). The rows are handed to the kernel as read: the
kernel fixes orientation and makes invalid rings valid as part of every operation, so
no separate normalization pass is made. What that pass would have reported still is: a
row with a ring the kernel dropped as degenerate gets the warning a normalization of
that row gives, and an input the kernel refuses raises the error that row's
normalization raises (found by computing the rows of the failing call one by one).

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
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geom import core
from geom.core import Shape
from geom.errors import DegenerateGeometryWarning, GeoJSONError, InvalidGeometryError
from geom.index import meeting_pairs
from geom.io import closed_layout

__all__ = ["Pieces", "Ragged", "dissolve", "from_shapes", "overlay", "ragged"]

_EMPTY = Shape(np.empty((0, 2)), [0], [0])

_HOWS = ("intersection", "union", "identity", "difference", "xor")

_CHUNK = 2048
"""Pairs of 3D rows handed to the kernel at once (their operands are built just before)."""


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
    import shapely  # the geopandas extra's: geom.layer builds its columns without it

    values = np.asarray(getattr(geometries, "values", geometries), dtype=object)
    kinds = shapely.get_type_id(values)
    polygonal = [shapely.GeometryType.POLYGON, shapely.GeometryType.MULTIPOLYGON, -1]
    bad = np.flatnonzero(~np.isin(kinds, polygonal))
    if len(bad):
        position = int(bad[0])
        index = None if isinstance(geometries, list | tuple | np.ndarray) else geometries.index
        name = position if index is None else index[position]
        shown = repr(name) if isinstance(name, str) else str(name)
        raise GeoJSONError(f"{label} {shown}: {values[position].geom_type} is not polygonal")
    if not len(values):
        start = np.zeros(1, dtype=np.int64)
        return Ragged(np.empty((0, 2)), start, start + 0, start + 0, np.empty((0, 4)), label)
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


def from_shapes(shapes: Sequence[Shape | None], label: str = "row") -> Ragged:
    """Shapes (``None``: a missing row) as one :class:`Ragged`, their rings as stored.

    The shapes must have one dimension (2D or 3D) between them, unless empty.

    Examples
    --------
    >>> import geom
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> column = from_shapes([geom.shape(square), None], "feature")
    >>> len(column), column.has_polygons().tolist(), column.row_shape(0).area
    (2, [True, False], 1.0)
    """
    present = [shape for shape in shapes if shape is not None and len(shape.coords)]
    dimensions = {shape.dimension for shape in present} or {2}
    if len(dimensions) > 1:
        raise InvalidGeometryError(
            "2D and 3D features cannot be combined", kind="different_dimensions"
        )
    (dimension,) = dimensions
    rows = [_EMPTY if shape is None else shape for shape in shapes]
    vertices = np.cumsum([0, *(len(shape.coords) for shape in rows)])
    rings = np.cumsum([0, *(len(shape.ring_offsets) - 1 for shape in rows)])
    polygons = [len(shape.polygon_offsets) - 1 for shape in rows]
    coords = [shape.coords.reshape(-1, dimension) for shape in rows]
    boxes = np.full((len(rows), 4), np.nan)
    for k, shape in enumerate(rows):
        if len(shape.polygon_offsets) > 1:
            xy = coords[k][:, :2]
            boxes[k] = [*xy.min(axis=0), *xy.max(axis=0)]
    return Ragged(
        np.ascontiguousarray(np.concatenate([np.empty((0, dimension)), *coords])),
        np.concatenate(
            [[0], *(s.ring_offsets[1:] + v for s, v in zip(rows, vertices, strict=False))]
        ).astype(np.int64),
        np.concatenate(
            [[0], *(s.polygon_offsets[1:] + r for s, r in zip(rows, rings, strict=False))]
        ).astype(np.int64),
        np.concatenate([[0], np.cumsum(polygons)]).astype(np.int64),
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


@dataclass(frozen=True)
class Pieces:
    """The pieces of an overlay, in geopandas' order, as one ragged set.

    Attributes
    ----------
    left, right : ndarray of int64
        The rows of ``df1`` and ``df2`` each piece comes from (``-1``: none).
    coords, ring_offsets, polygon_offsets : ndarray
        Every piece's polygons, piece after piece (open rings, RFC 7946 winding).
    part_offsets : ndarray of int64
        Piece ``k`` is polygons ``part_offsets[k]`` to ``part_offsets[k + 1]``.
    grid_units : ndarray
        The grid unit each piece was computed on.
    """

    left: NDArray[np.int64]
    right: NDArray[np.int64]
    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    part_offsets: NDArray[np.int64]
    grid_units: NDArray[np.float64]
    found: list[Shape] | None = None
    """The pieces as Shapes already (computed pair by pair, as 3D columns are)."""

    def __len__(self) -> int:
        """Number of pieces."""
        return len(self.left)

    @cached_property
    def shapes(self) -> list[Shape]:
        """Each piece as a :class:`~geom.Shape` (built when first asked for)."""
        if self.found is not None:
            return self.found
        return [
            core.part_shape(
                self.coords,
                self.ring_offsets,
                self.polygon_offsets,
                self.part_offsets,
                self.grid_units,
                k,
            )
            for k in range(len(self))
        ]

    def geometries(self) -> Any:
        """The pieces as an array of shapely geometries, in one shapely call: a Polygon
        where a piece has one polygon (as GEOS's overlay gives), else a MultiPolygon.

        Examples
        --------
        >>> from shapely.geometry import box
        >>> pieces = overlay(ragged([box(0, 0, 2, 2)]), ragged([box(1, 1, 3, 3)]), "union")
        >>> [(g.geom_type, g.area) for g in pieces.geometries()]
        [('Polygon', 1.0), ('Polygon', 3.0), ('Polygon', 3.0)]
        """
        import shapely

        if self.found is not None or self.coords.shape[1] != 2:
            from geom.dataframes import to_geometries

            return to_geometries(self.shapes)
        out = np.empty(len(self), dtype=object)
        if not len(self):
            return out
        points, closed = closed_layout(self.coords, self.ring_offsets)
        multi = shapely.from_ragged_array(
            shapely.GeometryType.MULTIPOLYGON,
            np.ascontiguousarray(points),
            (closed, self.polygon_offsets, self.part_offsets),
        )
        single = np.diff(self.part_offsets) == 1
        out[:] = multi
        out[single] = shapely.get_geometry(multi[single], 0)
        return out


def overlay(
    left: Ragged,
    right: Ragged,
    how: str,
    grid_size: float | None = None,
    on_progress: Callable[[int, int], None] | None = None,
) -> Pieces:
    """The pieces of ``geopandas.overlay(left, right, how)``, computed by geom.

    Pieces, each with area: the intersections of the rows whose boxes meet (by left
    row, then right row) for ``intersection``, ``union`` and ``identity``; each left
    row minus the right rows it could meet for all but ``intersection``; each right
    row minus the left rows for ``union`` and ``symmetric_difference`` (``xor``).
    Each of those three sets is one kernel call (:func:`geom.core.boolean_ragged`)
    on the columns' buffers and the pairs' row indices. ``on_progress(done, total)``
    is called as the rows are done (total: the left rows, plus the right ones for
    ``union`` and ``xor``).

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
    which, ids = meeting_pairs(left.boxes, right.boxes)
    if left.coords.shape[1] != 2 or right.coords.shape[1] != 2:
        return _overlay_each(left, right, kind, which, ids, grid)
    one = np.arange(len(which) + 1, dtype=np.int64)
    sets: list[_Set] = []
    warned: set[tuple[int, int]] = set()  # (id of column, row): each row warned once
    if kind in ("intersection", "union", "identity"):
        sources = ((left, which, one), (right, ids, one))
        sets.append(_Set(which, ids, _ragged("intersection", *sources, grid), sources))
    if kind != "intersection":
        sets.append(_remainders(left, right, which, ids, grid, first=True))
    total = len(left) + (len(right) if kind in ("union", "xor") else 0)
    if on_progress is not None:
        on_progress(len(left), total)
    if kind in ("union", "xor"):
        sets.append(_remainders(right, left, ids, which, grid, first=False))
        if on_progress is not None:
            on_progress(total, total)
    for found in sets:
        _report(found.results, found.sources, grid, warned)
    return _pieces(sets)


@dataclass(frozen=True, slots=True)
class _Set:
    """One kernel call's pairs: the left and right row of each (-1: none), its answers,
    and the columns and row lists of its operands."""

    left: NDArray[np.int64]
    right: NDArray[np.int64]
    results: core.RaggedResults
    sources: tuple[_Rows, _Rows]


_Rows = tuple[Ragged, NDArray[np.int64], NDArray[np.int64]]
"""A side of a kernel call: its column, and the row list of each pair (rows, offsets)."""


def _ragged(op: str, subjects: _Rows, clips: _Rows, grid: float | None) -> core.RaggedResults:
    """``op`` of every pair of row lists, one kernel call."""
    return core.boolean_ragged(
        op,
        _column(subjects[0]),
        _column(clips[0]),
        subjects[1],
        subjects[2],
        clips[1],
        clips[2],
        grid,
        core.thread_count(),
    )


def _column(column: Ragged) -> core.Column:
    return core.Column(
        column.coords, column.ring_offsets, column.polygon_offsets, column.part_offsets
    )


def _remainders(
    own: Ragged,
    other: Ragged,
    keys: NDArray[np.int64],
    values: NDArray[np.int64],
    grid: float | None,
    first: bool,
) -> _Set:
    """Each row of ``own`` with polygons minus the rows of ``other`` its box meets
    (``values[keys == row]``, sorted; none: the row's own normal form), one kernel
    call; ``first``: ``own`` is the left column."""
    rows = np.flatnonzero(own.has_polygons())
    order = np.lexsort((values, keys))
    cuts = np.searchsorted(keys[order], rows)
    stops = np.searchsorted(keys[order], rows, side="right")
    partners = values[order][_ranges(cuts, stops)]
    offsets = np.concatenate([[0], np.cumsum(stops - cuts)]).astype(np.int64)
    subjects = (own, rows, np.arange(len(rows) + 1, dtype=np.int64))
    clips = (other, partners, offsets)
    results = _ragged("difference", subjects, clips, grid)
    none = np.full(len(rows), -1, dtype=np.int64)
    sides = (rows, none) if first else (none, rows)
    return _Set(sides[0], sides[1], results, (subjects, clips))


def _report(
    results: core.RaggedResults,
    sources: tuple[_Rows, _Rows],
    grid: float | None,
    warned: set[tuple[int, int]],
) -> None:
    """Raise the first failed pair's error, and warn about the rows that had rings
    dropped, as the normalization of the rows they come from would (each row once:
    ``warned`` holds those already warned about)."""
    if results.errors:
        pair, _, error = results.errors[0]
        origin = tuple(
            (column, rows[offsets[pair] : offsets[pair + 1]]) for column, rows, offsets in sources
        )
        raise _row_error(error, origin, grid)
    for operand, row in results.dropped[:, 1:3].tolist():
        _warn_rows((sources[operand][0], row), grid, warned)


def _pieces(sets: list[_Set]) -> Pieces:
    """The non-empty answers of the calls, in order, as one ragged set."""
    lefts, rights, coords, rings, polygons, counts, units = [], [], [], [], [], [], []
    vertices = ring_count = 0
    for found in sets:
        results = found.results
        per_pair = results.polygon_counts()
        kept = per_pair > 0
        lefts.append(found.left[kept])
        rights.append(found.right[kept])
        coords.append(results.coords)
        rings.append(results.ring_offsets[1:] + vertices)
        polygons.append(results.polygon_offsets[1:] + ring_count)
        counts.append(per_pair[kept])
        units.append(results.grid_units[kept])
        vertices += len(results.coords)
        ring_count += len(results.ring_offsets) - 1
    empty = np.zeros(0, dtype=np.int64)
    return Pieces(
        np.concatenate([empty, *lefts]),
        np.concatenate([empty, *rights]),
        np.concatenate([np.empty((0, 2)), *coords]),
        np.concatenate([[0], *rings]).astype(np.int64),
        np.concatenate([[0], *polygons]).astype(np.int64),
        np.concatenate([[0], np.cumsum(np.concatenate([empty, *counts]))]).astype(np.int64),
        np.concatenate([np.empty(0), *units]),
    )


def _overlay_each(
    left: Ragged,
    right: Ragged,
    kind: str,
    which: NDArray[np.int64],
    ids: NDArray[np.int64],
    grid: float | None,
) -> Pieces:
    """:func:`overlay` of columns with 3D rows, pair by pair (each pair's plane is
    found and its operands projected into it in Python)."""
    out_left: list[NDArray[np.int64]] = []
    out_right: list[NDArray[np.int64]] = []
    shapes: list[Shape] = []

    def keep(rows_1: NDArray[np.int64], rows_2: NDArray[np.int64], found: list[Shape]) -> None:
        kept = [k for k, shape in enumerate(found) if not shape.is_empty]
        out_left.append(rows_1[kept])
        out_right.append(rows_2[kept])
        shapes.extend(found[k] for k in kept)

    warned: set[tuple[int, int]] = set()
    if kind in ("intersection", "union", "identity"):
        pairs = list(zip(which.tolist(), ids.tolist(), strict=True))
        found = _computed(
            "intersection",
            [(left.row_shape(i), right.row_shape(j)) for i, j in pairs],
            [((left, i), (right, j)) for i, j in pairs],
            grid,
            warned,
        )
        keep(which, ids, found)
    for own, other, keys, values, first in (
        (left, right, which, ids, True),
        (right, left, ids, which, False),
    ):
        if (kind == "intersection") if first else kind not in ("union", "xor"):
            continue
        rows = np.flatnonzero(own.has_polygons())
        partners = _grouped(keys, values, len(own))
        found = _computed(
            "difference",
            [(own.row_shape(r), other.shape(partners[r])) for r in rows.tolist()],
            [((own, r), (other, partners[r])) for r in rows.tolist()],
            grid,
            warned,
        )
        none = np.full(len(rows), -1)
        sides = (rows, none) if first else (none, rows)
        keep(sides[0], sides[1], found)
    empty = np.zeros(0, dtype=np.int64)
    return Pieces(
        np.concatenate([empty, *out_left]),
        np.concatenate([empty, *out_right]),
        np.empty((0, 3)),
        np.zeros(1, np.int64),
        np.zeros(1, np.int64),
        np.zeros(1, np.int64),
        np.empty(0),
        shapes,
    )


def _grouped(
    keys: NDArray[np.int64], values: NDArray[np.int64], size: int
) -> list[NDArray[np.int64]]:
    """``values`` split by ``keys`` (sorted or not) into ``size`` arrays, values sorted."""
    order = np.lexsort((values, keys))
    cuts = np.searchsorted(keys[order], np.arange(size + 1))
    ordered = values[order]
    return [ordered[cuts[k] : cuts[k + 1]] for k in range(size)]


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
