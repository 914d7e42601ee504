"""The glue between the public operations and ``geom._kernel``.

Converts operands to :class:`~geom.shape.Shape`, handles 3D (fit a plane,
project, call the kernel, lift), traces kernel errors back to GeoJSON
locations, and returns the degenerate-ring report instead of warning, so that
callers (the public functions, the HTTP service) decide how to surface it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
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
from geom.errors import (
    DegenerateGeometryWarning,
    GeoJSONError,
    InvalidGeometryError,
    format_location,
    format_path,
    operand_name,
)
from geom.io import parse_geojson
from geom.plane import Frame, check_coplanar
from geom.shape import Shape, check_fill_rule

OPERATIONS = ("union", "intersection", "difference", "xor")
ALIASES = {"symmetric_difference": "xor"}

Operand = tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]


@dataclass(frozen=True, slots=True)
class Outcome:
    """A result with the input rings the kernel dropped as degenerate."""

    shape: Shape
    degenerate: list[tuple[int, int, int]]
    labels: list[str | None]
    operands: list[Shape]

    def degenerate_warning(self) -> DegenerateGeometryWarning | None:
        """The warning to emit for the dropped rings, if any."""
        if not self.degenerate:
            return None
        shown = []
        for operand, polygon, ring in self.degenerate[:5]:
            label = self.labels[operand] if 0 <= operand < len(self.labels) else None
            text = format_location(operand, polygon, ring, label=label)
            if 0 <= operand < len(self.operands):
                path = self.operands[operand]._path_of(polygon, ring)
                if path is not None:
                    text += f" ({format_path(path)})"
            shown.append(text)
        count = len(self.degenerate)
        more = f"; and {count - len(shown)} more" if count > len(shown) else ""
        noun = "ring" if count == 1 else "rings"
        return DegenerateGeometryWarning(
            f"{count} degenerate {noun} (fewer than 3 distinct points on the grid, "
            f"or all on one line) contributed nothing: {'; '.join(shown)}{more}",
            self.degenerate,
        )


def check_operation(op: object) -> str:
    """Return the kernel's name of an operation, or raise ``ValueError``."""
    if isinstance(op, str):
        name = ALIASES.get(op, op)
        if name in OPERATIONS:
            return name
    allowed = ", ".join(repr(o) for o in (*OPERATIONS, *ALIASES))
    raise ValueError(f"op must be one of {allowed}; got {op!r}")


def check_grid_size(grid_size: object) -> float | None:
    """Return a valid grid size (positive, finite) or raise ``ValueError``."""
    if grid_size is None:
        return None
    if isinstance(grid_size, bool) or not isinstance(grid_size, int | float | np.number):
        raise TypeError(f"grid_size must be a positive number or None, got {grid_size!r}")
    value = float(grid_size)
    if not (value > 0 and math.isfinite(value)):
        raise ValueError(f"grid_size must be a positive finite number, got {grid_size!r}")
    return value


def as_shape(
    obj: Any, fill_rule: str | None, operand: int | None = None, label: str | None = None
) -> Shape:
    """A Shape as is; anything else parsed as GeoJSON with ``fill_rule``."""
    if isinstance(obj, Shape):
        return obj
    if obj is None:
        raise GeoJSONError(
            f"{format_location(operand, label=label) or 'shape'}: expected a GeoJSON object, "
            "got None",
            operand=operand,
        )
    layout = parse_geojson(obj, operand=operand, label=label)
    return Shape._from_layout(layout, fill_rule)


def boolean(op: str, a: Any, b: Any, fill_rule: str | None, grid_size: float | None) -> Outcome:
    """``op(a, b)`` with argument checking; see :func:`geom.boolean`."""
    name = check_operation(op)
    fill = check_fill_rule(fill_rule)
    grid = check_grid_size(grid_size)
    shapes = [as_shape(a, fill, 0), as_shape(b, fill, 1)]
    return _run(name, shapes, [None, None], grid)


def union_all(shapes: Iterable[Any], fill_rule: str | None, grid_size: float | None) -> Outcome:
    """The union of any number of operands; see :func:`geom.union_all`."""
    if isinstance(shapes, str | bytes | dict | Shape):
        raise TypeError("union_all takes an iterable of shapes, not a single shape")
    fill = check_fill_rule(fill_rule)
    grid = check_grid_size(grid_size)
    operands = []
    labels: list[str | None] = []
    for i, obj in enumerate(shapes):
        label = f"shapes[{i}]"
        operands.append(as_shape(obj, fill, i, label))
        labels.append(label)
    return _run("union_all", operands, labels, grid)


def normalize(shape: Shape) -> Shape:
    """The normalized form of an input shape: its union with nothing."""
    return _run("union_all", [shape], [None], None, labels_in_errors=False).shape


def _run(
    op: str,
    shapes: list[Shape],
    labels: list[str | None],
    grid_size: float | None,
    *,
    labels_in_errors: bool = True,
) -> Outcome:
    dimension = _common_dimension(shapes, labels)
    frame: Frame | None = None
    if dimension == 3:
        frame, operands = _project(shapes, labels if labels_in_errors else None)
    else:
        operands = [shape._layout() for shape in shapes]
    fills = [shape._kernel_fill for shape in shapes]
    try:
        if op == "union_all":
            result = _kernel.union_all(operands, fills, grid_size)
        else:
            result = _kernel.boolean(op, operands[0], operands[1], fills[0], fills[1], grid_size)
    except InvalidGeometryError as error:
        _normalize_operand(error)
        _trace(error, shapes)
        if not labels_in_errors:
            error.operand = None
        raise
    coords, ring_offsets, polygon_offsets, grid_unit, degenerate = result
    shape = Shape._from_result(coords, ring_offsets, polygon_offsets, grid_unit, frame)
    return Outcome(shape, [tuple(d) for d in degenerate], labels, shapes)  # type: ignore[misc]


def _common_dimension(shapes: Sequence[Shape], labels: Sequence[str | None]) -> int:
    """2 or 3; every operand that has vertices must agree."""
    first: int | None = None
    for i, shape in enumerate(shapes):
        if len(shape._coords) == 0:
            continue
        if first is None:
            first = i
        elif shape.dimension != shapes[first].dimension:
            name_first = labels[first] or operand_name(first)
            name = labels[i] or operand_name(i)
            raise InvalidGeometryError(
                f"{name} is {shape.dimension}D but {name_first} is "
                f"{shapes[first].dimension}D: operands must both be 2D or both 3D",
                operand=i,
            )
    if first is not None:
        return shapes[first].dimension
    return 3 if any(shape.dimension == 3 for shape in shapes) else 2


def _project(
    shapes: Sequence[Shape], labels: Sequence[str | None] | None
) -> tuple[Frame, list[Operand]]:
    """Fit (or reuse) a plane for 3D operands and project them into it."""
    given = next((s._frame for s in shapes if s._frame is not None), None)
    layouts = [s._layout() for s in shapes]
    try:
        frame = check_coplanar(
            layouts,
            frame=given,
            operand_ids=list(range(len(shapes))) if labels is not None else [None] * len(shapes),
            operand_labels=list(labels) if labels is not None else [None] * len(shapes),
        )
    except InvalidGeometryError as error:
        _trace(error, shapes)
        raise
    operands: list[Operand] = []
    for shape, (coords, rings, polygons) in zip(shapes, layouts, strict=True):
        if shape._frame == frame and shape._plane_coords is not None:
            plane = shape._plane_coords  # the exact kernel output, no re-rounding
        else:
            plane = frame.project(coords)
        operands.append((plane, rings, polygons))
    return frame, operands


def _normalize_operand(error: InvalidGeometryError) -> None:
    """The extension names binary operands "a"/"b"; the Python side uses 0/1."""
    operand: object = error.operand
    if isinstance(operand, str):
        error.operand = {"a": 0, "b": 1}.get(operand)


def _trace(error: InvalidGeometryError, shapes: Sequence[Shape]) -> None:
    """Attach the GeoJSON location of a kernel or plane error to it."""
    if error.path is not None:
        return
    operand = error.operand
    if operand is None and len(shapes) == 1:
        operand = 0
    if operand is None or not 0 <= operand < len(shapes):
        return
    error.path = shapes[operand]._path_of(error.polygon, error.ring, error.vertex)


__all__ = [
    "ALIASES",
    "OPERATIONS",
    "Outcome",
    "as_shape",
    "boolean",
    "check_grid_size",
    "check_operation",
    "normalize",
    "union_all",
]
