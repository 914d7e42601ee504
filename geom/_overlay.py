"""The glue between the public operations and ``geom._kernel``.

Converts operands to :class:`~geom.shape.Shape`, handles 3D (fit a plane,
project, call the kernel, lift), traces kernel errors back to GeoJSON
locations, and returns the degenerate-ring report with the result
(:class:`Outcome`). The ``on_degenerate`` policy of the public functions is
applied here, once, by :meth:`Outcome.result`; the HTTP service and the CLI
read the report themselves. :func:`validate` is the thin layer over the
kernel's exact validator.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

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
    OperandName,
    format_location,
    format_path,
    operand_name,
)
from geom.io import parse_geojson
from geom.plane import Frame, check_coplanar
from geom.shape import Shape, check_fill_rule

OPERATIONS = ("union", "intersection", "difference", "xor")
ALIASES = {"symmetric_difference": "xor"}
ON_DEGENERATE = ("warn", "raise", "ignore")
"""What to do about input rings that bound nothing (see :meth:`Outcome.result`)."""

OnDegenerate = Literal["warn", "raise", "ignore"]

_DEGENERATE = "fewer than 3 distinct points on the grid, or all on one line"

Operand = tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]


@dataclass(frozen=True, slots=True)
class DegenerateRing:
    """One input ring the kernel dropped: where, as an error would say it."""

    operand: OperandName | None
    polygon: int
    ring: int
    path: list[str | int] | None
    label: str | None = None

    def location(self) -> str:
        """``operand b, polygon 0, ring 1 (coordinates[1])``."""
        return format_location(
            self.operand, self.polygon, self.ring, path=self.path, label=self.label
        )


@dataclass(frozen=True, slots=True)
class Outcome:
    """A result with the input rings the kernel dropped as degenerate.

    ``degenerate`` holds ``(position, polygon, ring)`` of each dropped ring;
    ``names`` says how errors name the operand at each position (``"a"``/``"b"``,
    the position in ``union_all``, ``None`` for a single shape, where "operand a"
    would mislead) and ``labels`` names it verbatim instead, when given.
    ``on_degenerate`` is the caller's policy for them, applied by :meth:`result`.
    """

    shape: Shape
    degenerate: list[tuple[int, int, int]]
    names: list[OperandName | None]
    labels: list[str | None]
    operands: list[Shape]
    on_degenerate: OnDegenerate = "warn"

    def degenerate_rings(self) -> list[DegenerateRing]:
        """The dropped rings, located as errors are (operand name, indices, JSON path)."""
        return [
            DegenerateRing(
                self.names[operand] if 0 <= operand < len(self.names) else operand,
                polygon,
                ring,
                self.operands[operand].path_of(polygon, ring)
                if 0 <= operand < len(self.operands)
                else None,
                self.labels[operand] if 0 <= operand < len(self.labels) else None,
            )
            for operand, polygon, ring in self.degenerate
        ]

    def degenerate_warning(self) -> DegenerateGeometryWarning | None:
        """The warning to emit for the dropped rings, if any."""
        if not self.degenerate:
            return None
        shown = [ring.location() for ring in self.degenerate_rings()[:5]]
        count = len(self.degenerate)
        more = f"; and {count - len(shown)} more" if count > len(shown) else ""
        noun = "ring" if count == 1 else "rings"
        return DegenerateGeometryWarning(
            f"{count} degenerate {noun} ({_DEGENERATE}) contributed nothing: "
            f"{'; '.join(shown)}{more}",
            self.degenerate,
        )

    def degenerate_error(self) -> InvalidGeometryError | None:
        """The error ``on_degenerate="raise"`` raises: the first dropped ring, located."""
        if not self.degenerate:
            return None
        first = self.degenerate_rings()[0]
        others = len(self.degenerate) - 1
        more = f" (and {others} more degenerate ring{'' if others == 1 else 's'})" if others else ""
        return InvalidGeometryError(
            f"degenerate ring ({_DEGENERATE}){more}",
            kind="degenerate",
            operand=first.operand,
            polygon=first.polygon,
            ring=first.ring,
            path=first.path,
            label=first.label,
        )

    def result(self, depth: int = 1) -> Shape:
        """The result, after applying the ``on_degenerate`` policy to the dropped rings.

        ``"warn"`` emits a :class:`DegenerateGeometryWarning` attributed to the code
        ``depth`` frames above the caller of this method (1: the caller's caller,
        the user of a public function); ``"raise"`` raises
        :class:`InvalidGeometryError` for the first dropped ring; ``"ignore"``
        returns the result quietly.
        """
        if self.on_degenerate == "warn":
            warning = self.degenerate_warning()
            if warning is not None:
                # warn() -> result() -> depth frames -> the line to blame
                warnings.warn(warning, stacklevel=2 + depth)
        elif self.on_degenerate == "raise":
            error = self.degenerate_error()
            if error is not None:
                raise error
        return self.shape


def check_on_degenerate(on_degenerate: object) -> OnDegenerate:
    """Return a valid ``on_degenerate`` policy or raise ``ValueError``.

    Examples
    --------
    >>> check_on_degenerate("raise")
    'raise'
    >>> check_on_degenerate("error")
    Traceback (most recent call last):
    ...
    ValueError: on_degenerate must be one of 'warn', 'raise', 'ignore'; got 'error'
    """
    if isinstance(on_degenerate, str) and on_degenerate in ON_DEGENERATE:
        return on_degenerate  # type: ignore[return-value]
    allowed = ", ".join(repr(value) for value in ON_DEGENERATE)
    raise ValueError(f"on_degenerate must be one of {allowed}; got {on_degenerate!r}")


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


def precision_grid(precision: object) -> float:
    """The grid spacing ``10**-precision`` that ``precision`` output is computed on.

    The nearest ``float`` to the decimal, so that the kernel treats it as a decimal
    grid (points come back as the correctly rounded ``i / 10**precision``).

    Examples
    --------
    >>> precision_grid(3), precision_grid(0), precision_grid(-2)
    (0.001, 1.0, 100.0)
    >>> precision_grid(2.5)
    Traceback (most recent call last):
    ...
    TypeError: precision must be an int or None, got 2.5
    """
    if isinstance(precision, bool) or not isinstance(precision, int):
        raise TypeError(f"precision must be an int or None, got {precision!r}")
    return 1.0 / 10**precision if precision >= 0 else float(10**-precision)


def at_precision(shape: Shape, precision: int, on_degenerate: str = "warn") -> Outcome:
    """``shape`` computed again on the grid ``10**-precision``: snap-rounded and re-noded.

    The result is valid and its coordinates are the ones to write: the short decimals
    of at most ``precision`` places, but for the rare vertices the kernel's last
    re-node adds or moves by a few ulps (see docs/robustness.md). Rings that collapse
    at that precision are the :class:`Outcome`'s degenerate rings. A 3D shape is
    returned as it is (its grid lives in its plane, not in the written coordinates),
    and so is a shape whose largest coordinate is ``2**59`` grid units or more: the
    kernel's grid cannot hold it, and ``float64`` is coarser than ``10**-precision``
    there anyway.
    """
    grid = precision_grid(precision)
    policy = check_on_degenerate(on_degenerate)
    coords = shape._layout()[0]
    too_fine = len(coords) > 0 and float(np.abs(coords).max()) / grid >= 2.0**59
    if shape.dimension == 3 or too_fine:
        return Outcome(shape, [], [None], [None], [shape], policy)
    return _run("union_all", [shape], [None], [None], grid, on_degenerate=policy)


def as_shape(
    obj: Any,
    fill_rule: str | None,
    operand: OperandName | None = None,
    label: str | None = None,
) -> Shape:
    """A Shape as is; anything else parsed as GeoJSON with ``fill_rule``.

    ``operand`` and ``label`` locate its errors (see :mod:`geom.errors`).
    """
    if isinstance(obj, Shape):
        return obj
    if obj is None:
        raise GeoJSONError(
            "expected a GeoJSON object, got None",
            operand=operand,
            label=label if label is not None or operand is not None else "shape",
        )
    layout = parse_geojson(obj, operand=operand, label=label)
    return Shape._from_layout(layout, fill_rule)


def shape(obj: Any, fill_rule: str | None, on_degenerate: str = "warn") -> Outcome:
    """``obj`` as a Shape; see :func:`geom.shape`.

    Unless the policy is ``"ignore"`` (or ``obj`` is a Shape already), the
    normalized form is computed now, so that degenerate rings are found: it is
    the form every geometric view of the Shape reads, and is kept.
    """
    policy = check_on_degenerate(on_degenerate)
    fill = check_fill_rule(fill_rule)
    result = as_shape(obj, fill)
    if policy == "ignore" or result is obj or result._is_normalized:
        return Outcome(result, [], [None], [None], [result], policy)
    outcome = _run("union_all", [result], [None], [None], None)
    result._normal_form = outcome.shape
    return Outcome(result, outcome.degenerate, [None], [None], [result], policy)


def boolean(
    op: str,
    a: Any,
    b: Any,
    fill_rule: str | None,
    grid_size: float | None,
    on_degenerate: str = "warn",
) -> Outcome:
    """``op(a, b)`` with argument checking; see :func:`geom.boolean`."""
    name = check_operation(op)
    fill = check_fill_rule(fill_rule)
    grid = check_grid_size(grid_size)
    policy = check_on_degenerate(on_degenerate)
    shapes = [as_shape(a, fill, "a"), as_shape(b, fill, "b")]
    return _run(name, shapes, ["a", "b"], [None, None], grid, on_degenerate=policy)


def union_all(
    shapes: Iterable[Any],
    fill_rule: str | None,
    grid_size: float | None,
    on_degenerate: str = "warn",
) -> Outcome:
    """The union of any number of operands; see :func:`geom.union_all`."""
    if isinstance(shapes, str | bytes | dict | Shape):
        raise TypeError("union_all takes an iterable of shapes, not a single shape")
    fill = check_fill_rule(fill_rule)
    grid = check_grid_size(grid_size)
    policy = check_on_degenerate(on_degenerate)
    operands = [as_shape(obj, fill, i) for i, obj in enumerate(shapes)]
    positions: list[OperandName | None] = list(range(len(operands)))
    return _run(
        "union_all", operands, positions, [None] * len(operands), grid, on_degenerate=policy
    )


def normalize(shape: Shape, grid_size: float | None = None, label: str | None = None) -> Outcome:
    """The normalized form of an input shape (its union with nothing), with its
    dropped rings; ``label`` names the shape in errors and warnings.

    Examples
    --------
    >>> square = as_shape({"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}, None)
    >>> normalize(square, label="b").shape.area
    0.5
    """
    return _run("union_all", [shape], [None], [label], grid_size)


def _run(
    op: str,
    shapes: list[Shape],
    names: list[OperandName | None],
    labels: list[str | None],
    grid_size: float | None,
    *,
    on_degenerate: OnDegenerate = "warn",
) -> Outcome:
    dimension = _common_dimension(shapes, names, labels)
    frame: Frame | None = None
    if dimension == 3:
        frame, operands = _project(shapes, names, labels)
    else:
        operands = [shape._layout() for shape in shapes]
    fills = [shape._kernel_fill for shape in shapes]
    try:
        if op == "union_all":
            result = _kernel.union_all(operands, fills, grid_size)
        else:
            result = _kernel.boolean(op, operands[0], operands[1], fills[0], fills[1], grid_size)
    except InvalidGeometryError as error:
        _locate(error, shapes, names, labels)
        raise
    coords, ring_offsets, polygon_offsets, grid_unit, degenerate = result
    shape = Shape._from_result(coords, ring_offsets, polygon_offsets, grid_unit, frame)
    return Outcome(
        shape,
        [tuple(d) for d in degenerate],  # type: ignore[misc]
        names,
        labels,
        shapes,
        on_degenerate,
    )


PROBLEM_KINDS = (
    "too_few_points",
    "not_closed",
    "non_finite",
    "self_intersection",
    "self_touch",
    "rings_intersect",
    "hole_outside_shell",
    "nested_holes",
    "disconnected_interior",
    "nested_shells",
    "overlap",
    "shared_edge",
    "shell_clockwise",
    "hole_counter_clockwise",
)
"""Every :attr:`Problem.kind`, in the kernel's order (see :class:`Problem`)."""


@dataclass(frozen=True, slots=True)
class Problem:
    """One reason a shape is not a valid OGC MultiPolygon, found by :func:`geom.validate`.

    Attributes
    ----------
    polygon : int
        Zero-based polygon index (as in :attr:`geom.Shape.polygons` of the rings as
        given: shell first, then holes).
    ring, vertex : int or None
        Ring within the polygon and vertex within the ring, when the problem has one.
    reason : str
        What is wrong, e.g. ``"ring crosses itself near [1.0, 1.0]"``.
    path : list of str or int, or None
        JSON location of the ring or vertex, when the shape came from GeoJSON
        (starting with ``"features", i`` for a feature of a FeatureCollection).
    kind : str
        The rule broken, one of :data:`PROBLEM_KINDS`:

        ``too_few_points``
            a ring has fewer than three distinct points;
        ``not_closed``
            a GeoJSON ring does not repeat its first position (checked with
            ``rfc7946=True``; otherwise an open ring is read as closed);
        ``non_finite``
            a coordinate is NaN or infinite;
        ``self_intersection``
            a ring crosses or overlaps itself, folds back, or encloses no area;
        ``self_touch``
            a ring touches itself at a point;
        ``rings_intersect``
            two rings of one polygon cross or overlap along an edge;
        ``hole_outside_shell``, ``nested_holes``
            a hole outside its shell, a hole inside another hole;
        ``disconnected_interior``
            rings touch in a cycle that cuts the polygon's interior in two;
        ``nested_shells``
            a polygon lies inside another (not in one of its holes);
        ``overlap``, ``shared_edge``
            two polygons' interiors overlap, or they meet along an edge;
        ``shell_clockwise``, ``hole_counter_clockwise``
            RFC 7946 winding (with ``rfc7946=True``).
    point : tuple of float, or None
        Where, in the shape's coordinates (a crossing point is rounded to floats).
    feature : int or None
        The feature's index, for a problem of one feature of a FeatureCollection.

    Examples
    --------
    >>> str(Problem(0, 1, None, "hole lies outside its polygon's shell", kind="hole_outside_shell"))
    "polygon 0, ring 1: hole lies outside its polygon's shell"
    """

    polygon: int
    ring: int | None
    vertex: int | None
    reason: str
    path: list[str | int] | None = None
    kind: str = ""
    point: tuple[float, float] | None = None
    feature: int | None = None

    def __str__(self) -> str:
        text = format_location(None, self.polygon, self.ring, self.vertex)
        if self.feature is not None:
            text = f"feature {self.feature}, {text}"
        if self.path is not None:
            text += f" ({format_path(self.path)})"
        return f"{text}: {self.reason}"


class Problems(list[Problem]):
    """The problems :func:`geom.validate` lists, and how many more it found.

    A plain list of :class:`Problem` (``== []`` when the shape is valid) with one
    more attribute: ``more``, the number of problems found beyond ``max_problems``
    and not listed (0 without a limit).

    Examples
    --------
    >>> found = Problems([], more=3)
    >>> found == [], found.more, found.summary()
    (True, 3, 'and 3 more')
    """

    more: int

    def __init__(self, problems: Iterable[Problem] = (), more: int = 0) -> None:
        super().__init__(problems)
        self.more = more

    def summary(self) -> str | None:
        """``"and N more"`` when the listing stopped at the limit, else ``None``."""
        return f"and {self.more} more" if self.more else None


def _check_limit(max_problems: int | None) -> None:
    if max_problems is not None and (
        isinstance(max_problems, bool) or not isinstance(max_problems, int) or max_problems < 0
    ):
        raise TypeError(f"max_problems must be None or an int >= 0, got {max_problems!r}")


def validate(
    obj: Any,
    rfc7946: bool,
    max_problems: int | None = None,
    feature: int | None = None,
    path_prefix: Sequence[str | int] = (),
) -> Problems:
    """Every reason ``obj`` is not a valid multipolygon; see :func:`geom.validate`."""
    if not isinstance(rfc7946, bool):
        raise TypeError(f"rfc7946 must be a bool, got {rfc7946!r}")
    _check_limit(max_problems)
    target = as_shape(obj, None)
    coords, rings, polygons = target._layout()
    if target.dimension == 3:
        if target._plane_coords is not None:
            coords = target._plane_coords
        elif len(coords):
            frame = target.frame
            assert frame is not None  # a 3D shape with vertices has one (or raised)
            plane = frame.project(coords)
            coords = _snap(plane, _projection_unit([plane], [coords]))
        else:
            coords = np.empty((0, 2))
    # GeoJSON rings keep their closing position; other layouts store rings open.
    closed = rfc7946 and target._paths is not None
    try:
        found, more = _kernel.validate(
            (np.ascontiguousarray(coords), rings, polygons), rfc7946, closed, max_problems
        )
    except InvalidGeometryError as error:
        _locate(error, [target], [None], [None])
        raise
    problems = []
    for kind, polygon, ring, vertex, point, reason in found:
        path = target.path_of(polygon, ring, vertex)
        if path is not None and path_prefix:
            path = [*path_prefix, *path]
        problems.append(Problem(polygon, ring, vertex, reason, path, kind, point, feature))
    return Problems(problems, more)


def _common_dimension(
    shapes: Sequence[Shape], names: Sequence[OperandName | None], labels: Sequence[str | None]
) -> int:
    """2 or 3; every operand that has vertices must agree."""
    first: int | None = None
    for i, shape in enumerate(shapes):
        if len(shape._coords) == 0:
            continue
        if first is None:
            first = i
        elif shape.dimension != shapes[first].dimension:
            name_first = labels[first] or operand_name(names[first]) or f"operand {first}"
            name = labels[i] or operand_name(names[i]) or f"operand {i}"
            raise InvalidGeometryError(
                f"{name} is {shape.dimension}D but {name_first} is "
                f"{shapes[first].dimension}D: operands must both be 2D or both 3D",
                kind="different_dimensions",
                operand=names[i],
            )
    if first is not None:
        return shapes[first].dimension
    return 3 if any(shape.dimension == 3 for shape in shapes) else 2


def _project(
    shapes: Sequence[Shape], names: Sequence[OperandName | None], labels: Sequence[str | None]
) -> tuple[Frame, list[Operand]]:
    """Fit (or reuse) a plane for 3D operands and project them into it."""
    given = next((s._frame for s in shapes if s._frame is not None), None)
    layouts = [s._layout() for s in shapes]
    try:
        frame = check_coplanar(
            layouts, frame=given, operand_ids=list(names), operand_labels=list(labels)
        )
    except InvalidGeometryError as error:
        _trace(error, shapes, names)
        raise
    planes: list[NDArray[np.float64]] = []
    fresh: list[bool] = []
    for shape, (coords, _rings, _polygons) in zip(shapes, layouts, strict=True):
        reused = shape._plane_coords if shape._frame == frame else None
        # the exact kernel output of an earlier operation is used as it is, no re-rounding
        planes.append(frame.project(coords) if reused is None else reused)
        fresh.append(reused is None)
    unit = _projection_unit(
        [p for p, new in zip(planes, fresh, strict=True) if new],
        [c for (c, _r, _p), new in zip(layouts, fresh, strict=True) if new],
    )
    operands: list[Operand] = []
    for plane, new, (_coords, rings, polygons) in zip(planes, fresh, layouts, strict=True):
        operands.append((_snap(plane, unit) if new else plane, rings, polygons))
    return frame, operands


_PROJECTION_BITS = 49
"""Plane coordinates of 3D input carry rounding: the input's own (coplanar vertices
stored as doubles sit off the plane by an ulp of their 3D magnitude) and the
projection's (a difference and a three-term dot product, a few ulps more). Together that
is under 8 ulps of the largest 3D coordinate. So they are snapped to the power-of-two grid
of ``2^-49`` of the largest 3D coordinate or plane coordinate (16 ulps: the noise rounds
away unless it straddles a grid midpoint) before the kernel sees them; its finer grid
would otherwise keep that noise as geometry: slivers and steps an ulp high along edges
that are shared or collinear in 3D, which do not survive the lift back to 3D. One unit
serves both axes, since the rounding of either plane coordinate scales with the 3D
magnitude, not with that axis's extent."""


def _projection_unit(
    planes: Sequence[NDArray[np.float64]], points: Sequence[NDArray[np.float64]]
) -> float:
    """The snapping unit of :data:`_PROJECTION_BITS` for these plane coordinates,
    projected from these 3D ``points``."""
    largest = max(
        (float(np.abs(p).max()) for p in [*planes, *points] if p.size),
        default=0.0,
    )
    if largest == 0.0:
        return 1.0
    exponent = math.frexp(largest)[1] - _PROJECTION_BITS
    return math.ldexp(1.0, max(exponent, -1074))


def _snap(plane: NDArray[np.float64], unit: float) -> NDArray[np.float64]:
    """``plane`` rounded to multiples of the power of two ``unit`` (exact doubles)."""
    return np.ascontiguousarray(np.rint(plane / unit) * unit)


def _locate(
    error: InvalidGeometryError,
    shapes: Sequence[Shape],
    names: Sequence[OperandName | None],
    labels: Sequence[str | None],
) -> None:
    """Name the operand of a kernel error (which gives its position) as the call does,
    and attach its GeoJSON location; the message follows from the fields."""
    position = error.operand
    if isinstance(position, int) and 0 <= position < len(names):
        error.operand = names[position]
        error.label = labels[position]
    _trace(error, shapes, names)


def _trace(
    error: InvalidGeometryError, shapes: Sequence[Shape], names: Sequence[OperandName | None]
) -> None:
    """Attach the GeoJSON location of the error's operand, polygon, ring and vertex."""
    if error.path is not None:
        return
    if len(shapes) == 1:
        position = 0
    elif error.operand is not None and error.operand in names:
        position = list(names).index(error.operand)
    else:
        return
    error.path = shapes[position].path_of(error.polygon, error.ring, error.vertex)


__all__ = [
    "ALIASES",
    "ON_DEGENERATE",
    "OPERATIONS",
    "PROBLEM_KINDS",
    "DegenerateRing",
    "OnDegenerate",
    "Outcome",
    "Problem",
    "Problems",
    "as_shape",
    "boolean",
    "check_grid_size",
    "check_on_degenerate",
    "check_operation",
    "normalize",
    "shape",
    "union_all",
    "validate",
]
