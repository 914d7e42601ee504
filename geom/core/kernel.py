"""The seam to the Rust extension: the only module of geom that imports ``geom._kernel``.

Plain functions on flat arrays (see docs/kernel-ffi.md) that return named records; no
:class:`~geom.Shape` here. Kernel input errors come out as raised, with the operand as
the kernel's position; :mod:`geom.core.locate` names and locates them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

try:
    from geom import _kernel
except ImportError as _error:  # pragma: no cover - only without a build
    raise ImportError(
        "the Rust extension geom._kernel is not built: run scripts/setup (or pip install -e .)"
    ) from _error

__all__ = [
    "Arrays",
    "CurveFlattening",
    "DroppedRing",
    "KernelProblem",
    "Overlay",
    "RaggedOverlay",
    "Validation",
    "boolean",
    "boolean_pairs",
    "boolean_ragged",
    "flatten_curve_pair",
    "flatten_curves",
    "intervals",
    "union_all",
    "validate",
]

Arrays = tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]
"""One operand as the kernel reads it: 2D coords (C-contiguous), ring and polygon offsets."""


@dataclass(frozen=True, slots=True)
class DroppedRing:
    """An input ring the kernel dropped as degenerate: its operand's position, polygon, ring."""

    operand: int
    polygon: int
    ring: int


@dataclass(frozen=True, slots=True)
class Overlay:
    """A kernel result: 2D coords in the flat layout, the grid unit, the dropped rings."""

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    grid_unit: float
    dropped: list[DroppedRing]


@dataclass(frozen=True, slots=True)
class KernelProblem:
    """One validity problem as the kernel's validator reports it."""

    kind: str
    polygon: int
    ring: int | None
    vertex: int | None
    point: tuple[float, float] | None
    reason: str


@dataclass(frozen=True, slots=True)
class Validation:
    """The validator's problems, and how many more it found beyond the limit."""

    problems: list[KernelProblem]
    more: int


def _readable(operand: Arrays) -> Arrays:
    # The kernel borrows the buffers as Rust slices, which must be C-contiguous and
    # aligned; buffers rebuilt by pickling (dask.distributed ships shapes that way)
    # can be unaligned, and are copied here rather than refused.
    coords, ring_offsets, polygon_offsets = operand
    return (
        _borrowable(coords, _FLOAT64),
        _borrowable(ring_offsets, _INT64),
        _borrowable(polygon_offsets, _INT64),
    )


_FLOAT64 = np.dtype(np.float64)
_INT64 = np.dtype(np.int64)


def _borrowable(array: NDArray[Any], dtype: np.dtype[Any]) -> NDArray[Any]:
    """``array`` as the kernel borrows it: itself when it already is (a Shape's arrays
    always are; two flag reads, where ``np.require`` took a quarter of a small call),
    else a C-contiguous, aligned copy of that dtype."""
    flags = array.flags
    if array.dtype == dtype and flags.c_contiguous and flags.aligned:
        return array
    return np.require(array, dtype, ["C", "A"])


def _overlay_of(result: tuple[object, ...]) -> Overlay:
    coords, ring_offsets, polygon_offsets, grid_unit, degenerate = result
    return Overlay(
        coords,  # type: ignore[arg-type]
        ring_offsets,  # type: ignore[arg-type]
        polygon_offsets,  # type: ignore[arg-type]
        float(grid_unit),  # type: ignore[arg-type]
        [DroppedRing(*d) for d in degenerate],  # type: ignore[attr-defined]
    )


def boolean(
    op: str,
    a: Arrays,
    b: Arrays,
    fill_a: str | None,
    fill_b: str | None,
    grid_size: float | None,
    threads: int = 1,
) -> Overlay:
    """``op(a, b)`` in the kernel; ``op`` is one of the kernel's four names. A large
    operation spreads its phases over up to ``threads`` threads (the answer is the same
    on any number).

    Examples
    --------
    >>> square = (np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]]), np.array([0, 4]), np.array([0, 1]))
    >>> shifted = (square[0] + 1, square[1], square[2])
    >>> out = boolean("intersection", square, shifted, None, None, None)
    >>> out.coords.tolist(), out.dropped
    ([[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]], [])
    """
    answer = _kernel.boolean(op, _readable(a), _readable(b), fill_a, fill_b, grid_size, threads)
    return _overlay_of(answer)


def boolean_pairs(
    op: str,
    pairs: list[tuple[Arrays, Arrays]],
    fills: list[tuple[str | None, str | None]],
    grid_size: float | None,
    threads: int,
) -> list[Overlay | Exception]:
    """:func:`boolean` on every pair, on up to ``threads`` threads, without the GIL.

    One entry per pair: its result, or the exception :func:`boolean` raises for it
    alone (returned, not raised; the operand is its position in the pair).

    Examples
    --------
    >>> square = (np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]]), np.array([0, 4]), np.array([0, 1]))
    >>> bad = (np.array([[0.0, 0], [np.nan, 0], [1, 1]]), np.array([0, 3]), np.array([0, 1]))
    >>> fills = [(None, None), (None, None)]
    >>> ok, failed = boolean_pairs("union", [(square, square), (square, bad)], fills, None, 2)
    >>> len(ok.coords), failed.operand, failed.vertex
    (4, 1, 1)
    """
    readable = [(_readable(a), _readable(b)) for a, b in pairs]
    answers = _kernel.boolean_pairs(op, readable, fills, grid_size, threads)
    return [answer if isinstance(answer, Exception) else _overlay_of(answer) for answer in answers]


Column = tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]
"""Rows in one flat layout, as the kernel reads them: an operand's :data:`Arrays`, then
``part_offsets`` (row ``i`` is polygons ``part_offsets[i]`` to ``part_offsets[i + 1]``)."""


@dataclass(frozen=True, slots=True)
class RaggedOverlay:
    """The answers of :func:`boolean_ragged`, one ragged set: pair ``k`` is polygons
    ``pair_offsets[k]`` to ``pair_offsets[k + 1]``; its grid unit (NaN where it
    failed); the dropped rings as rows ``(pair, operand, row, polygon in the row,
    ring)``; the failed pairs as ``(pair, row or None, exception)``."""

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    pair_offsets: NDArray[np.int64]
    grid_units: NDArray[np.float64]
    dropped: NDArray[np.int64]
    errors: list[tuple[int, int | None, Exception]]


def boolean_ragged(
    op: str,
    subjects: Column,
    clips: Column,
    subject_rows: tuple[NDArray[np.int64], NDArray[np.int64]],
    clip_rows: tuple[NDArray[np.int64], NDArray[np.int64]],
    grid_size: float | None,
    threads: int,
) -> RaggedOverlay:
    """``op`` of every pair of rows over ``threads`` threads, without the GIL: pair ``k``
    is the rows ``rows[offsets[k]:offsets[k + 1]]`` of ``subjects`` (one operand of
    all their polygons) against those of ``clip_rows`` in ``clips``; each answer the
    one :func:`boolean` gives on those operands, bit for bit.

    Examples
    --------
    >>> squares = np.array([[0.0, 0], [2, 0], [2, 2], [0, 2], [1, 1], [3, 1], [3, 3], [1, 3]])
    >>> column = (squares, np.array([0, 4, 8]), np.array([0, 1, 2]), np.array([0, 1, 2]))
    >>> one_each = (np.array([0, 1]), np.array([0, 1, 2]))
    >>> out = boolean_ragged("intersection", column, column, one_each, (np.array([1, 0]),
    ...                      np.array([0, 1, 2])), None, 2)
    >>> out.pair_offsets.tolist(), out.coords[:4].tolist(), out.errors
    ([0, 1, 2], [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]], [])
    """
    found = _kernel.boolean_ragged(
        op,
        (_readable(subjects[:3]), _borrowable(subjects[3], _INT64)),
        (_readable(clips[:3]), _borrowable(clips[3], _INT64)),
        (_borrowable(subject_rows[0], _INT64), _borrowable(subject_rows[1], _INT64)),
        (_borrowable(clip_rows[0], _INT64), _borrowable(clip_rows[1], _INT64)),
        grid_size,
        threads,
    )
    coords, ring_offsets, polygon_offsets, pair_offsets, grid_units, dropped, errors = found
    return RaggedOverlay(
        coords, ring_offsets, polygon_offsets, pair_offsets, grid_units, dropped, errors
    )


def union_all(
    operands: list[Arrays], fills: list[str | None], grid_size: float | None, threads: int = 1
) -> Overlay:
    """The union of any number of operands in the kernel (one operand: its normal form),
    a large one over up to ``threads`` threads.

    Examples
    --------
    >>> needle = (np.array([[0.0, 0], [1, 0], [2, 0]]), np.array([0, 3]), np.array([0, 1]))
    >>> out = union_all([needle], [None], None)
    >>> len(out.coords), out.dropped
    (0, [DroppedRing(operand=0, polygon=0, ring=0)])
    """
    readable = [_readable(o) for o in operands]
    return _overlay_of(_kernel.union_all(readable, fills, grid_size, threads))


def validate(operand: Arrays, rfc7946: bool, closed: bool, max_problems: int | None) -> Validation:
    """The kernel's exact validator on one operand (``closed``: rings repeat their first
    position).

    Examples
    --------
    >>> bowtie = (np.array([[0.0, 0], [2, 2], [2, 0], [0, 2]]), np.array([0, 4]), np.array([0, 1]))
    >>> sorted({problem.kind for problem in validate(bowtie, False, False, None).problems})
    ['self_intersection']
    """
    found, more = _kernel.validate(_readable(operand), rfc7946, closed, max_problems)
    return Validation([KernelProblem(*problem) for problem in found], more)


def intervals(
    op: str,
    a: NDArray[np.float64],
    b: NDArray[np.float64] | None,
    bounds: tuple[float, float] | None,
) -> NDArray[np.float64]:
    """A 1-D interval-list boolean in the kernel, on ``(n, 2)`` arrays of ``[start, end]``.

    Examples
    --------
    >>> intervals("union", np.array([[0.0, 2.0]]), np.array([[1.0, 3.0]]), None).tolist()
    [[0.0, 3.0]]
    """
    return _kernel.intervals(op, a, b, bounds)


@dataclass(frozen=True, slots=True)
class CurveFlattening:
    """The kernel's flattening of curved paths: rings in the flat layout, per vertex the
    curve and parameter it came from, the chords made, the curves met and left unsplit,
    and an upper bound on the curves' length (see docs/kernel-ffi.md)."""

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    curve: NDArray[np.int64]
    parameter: NDArray[np.float64]
    chords: int
    curves: int
    unsplit: int
    length_bound: float
    coarse: int = 0


CurveBuffers = tuple[
    NDArray[np.uint8],
    NDArray[np.float64],
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.int64],
]
"""Curves in the kernel's flat layout: kinds, points, point_offsets, arcs, ring_offsets
(as :func:`flatten_curves` takes them)."""


def flatten_curve_pair(
    op: str,
    a: CurveBuffers,
    fill_a: str,
    flatten_a: bool,
    b: CurveBuffers,
    fill_b: str,
    flatten_b: bool,
    tolerance: float,
    chords: str = "on_curve",
) -> tuple[CurveFlattening, CurveFlattening]:
    """Both operands of ``op`` flattened to ``tolerance`` in one kernel call, each finely
    only where the answer's boundary can run (pieces on the side the answer drops are
    drawn as their chords; ``coarse`` counts them). An operand is its curves (as
    :func:`flatten_curves` takes them), its fill rule and whether its flattening is
    wanted (``False``: a polygon's edges as lines, read for the other's decisions only).
    ``chords`` places the vertices (``"on_curve"`` or ``"balanced"``, as in
    :func:`flatten_curves`).

    Examples
    --------
    >>> arch = np.array([[0.0, 0], [1, 2], [2, 0], [2, 0], [0, 0]])
    >>> kinds, offsets = np.array([0, 0], np.uint8), np.array([0, 3, 5])
    >>> a = (kinds, arch, offsets, np.zeros((0, 7)), np.array([0, 2]))
    >>> b = (kinds, arch + 5, offsets, np.zeros((0, 7)), np.array([0, 2]))
    >>> fa, fb = flatten_curve_pair("intersection", a, "nonzero", True, b, "nonzero", False, 0.01)
    >>> fa.chords, fa.unsplit, fb.chords
    (0, 1, 0)
    """

    def buffers(c: CurveBuffers) -> CurveBuffers:
        kinds, points, point_offsets, arcs, ring_offsets = c
        return (
            np.require(kinds, np.uint8, ["C", "A"]),
            np.require(points, np.float64, ["C", "A"]),
            np.require(point_offsets, np.int64, ["C", "A"]),
            np.require(arcs, np.float64, ["C", "A"]),
            np.require(ring_offsets, np.int64, ["C", "A"]),
        )

    found = _kernel.flatten_pair(
        op, buffers(a), fill_a, flatten_a, buffers(b), fill_b, flatten_b, tolerance, chords
    )
    return (
        _curve_flattening(found[0]),
        _curve_flattening(found[1]),
    )


def _curve_flattening(found: tuple[Any, ...]) -> CurveFlattening:
    coords, rings, curve, parameter, chords, curves, unsplit, length_bound, *rest = found
    return CurveFlattening(
        coords,
        rings,
        curve,
        parameter,
        int(chords),
        int(curves),
        int(unsplit),
        float(length_bound),
        int(rest[0]) if rest else 0,
    )


def flatten_curves(
    kinds: NDArray[np.uint8],
    points: NDArray[np.float64],
    point_offsets: NDArray[np.int64],
    arcs: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    tolerance: float,
    region: tuple[float, float, float, float] | None,
    chords: str = "on_curve",
) -> CurveFlattening:
    """Every curve of some closed paths flattened to ``tolerance`` in one kernel call.

    Curve ``k`` is a Bézier (``kinds[k] == 0``, its control points
    ``points[point_offsets[k]:point_offsets[k + 1]]``) or an arc (``1``: its start and
    end points there, and its row ``[cx, cy, rx, ry, rotation, start, sweep]`` of
    ``arcs``); ring ``r`` is curves ``ring_offsets[r]:ring_offsets[r + 1]``. With a
    ``region`` box ``(xmin, ymin, xmax, ymax)``, curves whose boxes miss it are one
    chord and rings whose boxes miss it are left out. ``chords="balanced"`` moves the
    vertices off the curve (within the tolerance) so that the chords' area errors cancel.

    Examples
    --------
    >>> arch = np.array([[0.0, 0], [1, 2], [2, 0], [2, 0], [0, 0]])
    >>> kinds, offsets = np.array([0, 0], np.uint8), np.array([0, 3, 5])
    >>> out = flatten_curves(kinds, arch, offsets, np.zeros((0, 7)), np.array([0, 2]), 0.01, None)
    >>> out.chords, out.curve.tolist()[-2:], out.unsplit
    (10, [0, 1], 0)
    """
    found = _kernel.flatten(
        np.require(kinds, np.uint8, ["C", "A"]),
        np.require(points, np.float64, ["C", "A"]),
        np.require(point_offsets, np.int64, ["C", "A"]),
        np.require(arcs, np.float64, ["C", "A"]),
        np.require(ring_offsets, np.int64, ["C", "A"]),
        tolerance,
        region,
        chords,
    )
    return _curve_flattening(found)
