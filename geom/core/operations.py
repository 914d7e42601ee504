"""The operations behind the public API: operands checked and converted to
:class:`~geom.Shape`, run through the kernel (:mod:`geom.core.pipeline`), and returned
with the degenerate-ring report (:class:`Outcome`). The ``on_degenerate`` policy of the
public functions is applied here, once, by :meth:`Outcome.result`; the HTTP service and
the CLI read the report themselves. :func:`validate` is the thin layer over the kernel's
exact validator.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from geom.core import checks, pipeline
from geom.core.checks import OnDegenerate
from geom.core.columns import shapely_column
from geom.core.degenerate import DegenerateRing, degenerate_error, degenerate_warning, located
from geom.core.layout import Operand
from geom.core.problems import Problem, Problems
from geom.core.shape import (
    Shape,
    from_layout,
    from_result,
    is_normal_form,
    kernel_problems,
    normalize_input,
    operand_of,
    snap_rounded,
)
from geom.core.threads import operation_threads, thread_count
from geom.errors import (
    DegenerateGeometryWarning,
    GeoJSONError,
    GeomError,
    InvalidGeometryError,
    OperandName,
)
from geom.io import parse_geojson

__all__ = [
    "Outcome",
    "as_shape",
    "at_precision",
    "boolean",
    "boolean_each",
    "boolean_each_outcome",
    "boolean_pairs",
    "normalize",
    "shape",
    "union_all",
    "validate",
]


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
        operands = [operand_of(operand) for operand in self.operands]
        return located(self.degenerate, self.names, self.labels, operands)

    def degenerate_warning(self) -> DegenerateGeometryWarning | None:
        """The warning to emit for the dropped rings, if any."""
        if not self.degenerate:
            return None
        return degenerate_warning(self.degenerate, self.degenerate_rings())

    def degenerate_error(self) -> InvalidGeometryError | None:
        """The error ``on_degenerate="raise"`` raises: the first dropped ring, located."""
        if not self.degenerate:
            return None
        return degenerate_error(self.degenerate_rings())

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


def at_precision(shape: Shape, precision: int, on_degenerate: str = "warn") -> Outcome:
    """``shape`` computed again on the grid ``10**-precision``: snap-rounded and re-noded.

    See :func:`geom.core.shape.snap_rounded`; rings that collapse at that precision
    are the :class:`Outcome`'s degenerate rings, and a shape that stays as it is comes
    back itself.

    Examples
    --------
    >>> thin = as_shape({"type": "MultiPolygon", "coordinates": [
    ...     [[[0, 0], [1, 0], [1, 1], [0, 1]]], [[[3, 0], [3.04, 0], [3, 2]]]]}, None)
    >>> outcome = at_precision(thin, 1, on_degenerate="ignore")
    >>> outcome.shape.area, outcome.degenerate
    (1.0, [(0, 1, 0)])
    """
    checks.precision_grid(precision)
    policy = checks.check_on_degenerate(on_degenerate)
    computed = snap_rounded(shape, precision)
    if computed is None:
        return Outcome(shape, [], [None], [None], [shape], policy)
    return _outcome(computed, [None], [None], [shape], policy)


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
    return from_layout(layout, fill_rule)


def shape(obj: Any, fill_rule: str | None, on_degenerate: str = "warn") -> Outcome:
    """``obj`` as a Shape; see :func:`geom.shape`.

    Unless the policy is ``"ignore"`` (or ``obj`` is a Shape already), the
    normalized form is computed now, so that degenerate rings are found: it is
    the form every geometric view of the Shape reads, and is kept.
    """
    policy = checks.check_on_degenerate(on_degenerate)
    fill = checks.check_fill_rule(fill_rule)
    result = as_shape(obj, fill)
    if policy == "ignore" or result is obj or is_normal_form(result):
        return Outcome(result, [], [None], [None], [result], policy)
    dropped = normalize_input(result)
    degenerate = [(d.operand, d.polygon, d.ring) for d in dropped]
    return Outcome(result, degenerate, [None], [None], [result], policy)


def boolean(
    op: str,
    a: Any,
    b: Any,
    fill_rule: str | None,
    grid_size: float | None,
    on_degenerate: str = "warn",
    threads: int | None = 1,
) -> Outcome:
    """``op(a, b)`` with argument checking; see :func:`geom.boolean`. ``threads`` as in
    :func:`geom.core.threads.thread_count` (``None``: ``GEOM_THREADS``, else every core,
    read only when the operation is large enough to be spread)."""
    name, fill, grid, policy = _checked(op, fill_rule, grid_size, on_degenerate)
    count = None if threads is None else thread_count(threads)
    operands = [as_shape(a, fill, "a"), as_shape(b, fill, "b")]
    return _run(name, operands, ["a", "b"], [None, None], grid, policy, count)


def _checked(
    op: str, fill_rule: str | None, grid_size: float | None, on_degenerate: str
) -> tuple[str, str | None, float | None, OnDegenerate]:
    """The binary operations' arguments checked: the operation's kernel name, the fill
    rule, the grid size and the ``on_degenerate`` policy."""
    return (
        checks.check_operation(op),
        checks.check_fill_rule(fill_rule),
        checks.check_grid_size(grid_size),
        checks.check_on_degenerate(on_degenerate),
    )


def boolean_each(
    op: str,
    a: Any,
    b: Any,
    fill_rule: str | None,
    grid_size: float | None,
    on_degenerate: str = "warn",
    threads: int | None = None,
) -> list[Outcome]:
    """``op(a[i], b[i])`` for every ``i``, over threads; see :func:`geom.boolean_each`.

    Errors name the element (``error.context`` is ``"element i"``); of several failing
    elements, the first is raised.
    """
    name, fill, grid, policy = _checked(op, fill_rule, grid_size, on_degenerate)
    count = thread_count(threads)
    many_a, many_b = _elements(a, fill, "a"), _elements(b, fill, "b")
    if many_a.single and many_b.single:
        raise TypeError("boolean_each takes a sequence of shapes as a or b (or both)")
    pairs = _broadcast(many_a, many_b)
    outcomes: list[Outcome] = []
    for i, entry in enumerate(boolean_pairs(name, pairs, grid, policy, count)):
        if isinstance(entry, Exception):
            raise _in_element(entry, i)
        outcomes.append(entry)
    return outcomes


def boolean_each_outcome(
    op: str,
    a: Any,
    b: Any,
    fill_rule: str | None,
    grid_size: float | None,
    threads: int | None = None,
) -> list[Outcome | GeomError]:
    """``op(a[i], b[i])`` for every ``i``, each element's failure returned in place;
    see :func:`geom.boolean_each_outcome`.

    An element fails with the error its own :func:`boolean` call raises (operand
    ``"a"``/``"b"``, no element context): ``a``'s reading first, then ``b``'s, then
    the kernel's.
    """
    name, fill, grid, _ = _checked(op, fill_rule, grid_size, "ignore")
    count = thread_count(threads)
    many_a, many_b = _read_each(a, fill, "a"), _read_each(b, fill, "b")
    if many_a.single and many_b.single:
        raise TypeError("boolean_each_outcome takes a sequence of shapes as a or b (or both)")
    entries: list[Outcome | GeomError | None] = []
    work: list[tuple[Shape, Shape]] = []
    pairs: list[tuple[Any, Any]] = list(_broadcast(many_a, many_b))
    for x, y in pairs:
        failed = x if isinstance(x, GeomError) else y if isinstance(y, GeomError) else None
        entries.append(failed)
        if failed is None:
            work.append((x, y))
    computed = iter(boolean_pairs(name, work, grid, "ignore", count))
    outcomes: list[Outcome | GeomError] = []
    for entry in entries:
        if entry is None:
            found = next(computed)
            if not isinstance(found, Outcome | GeomError):
                raise found  # not an input or kernel error: nothing a caller can place
            entry = found
        outcomes.append(entry)
    return outcomes


def _read_each(obj: Any, fill: str | None, operand: str) -> _Elements:
    """Like :func:`_elements`, but an element that does not read is its error, in place
    (a single shape that does not read is every element's)."""
    items, single = _items(obj, operand)
    shapes: list[Any] = []
    for item in items:
        try:
            shapes.append(as_shape(item, fill, operand))
        except GeomError as error:
            shapes.append(error)
    return _Elements(shapes, single=single)


def boolean_pairs(
    op: str,
    pairs: Sequence[tuple[Shape, Shape]],
    grid_size: float | None,
    on_degenerate: OnDegenerate,
    threads: int,
) -> list[Outcome | Exception]:
    """``op`` (a checked kernel name) on every pair of Shapes over ``threads`` threads:
    one outcome per pair, or the error its own :func:`boolean` call raises (operand
    ``"a"``/``"b"``), returned so that front-ends report each pair on its own.

    Examples
    --------
    >>> square = as_shape({"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2]]]},
    ...                   None)
    >>> far = as_shape({"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1e20]]]}, None)
    >>> ok, failed = boolean_pairs("union", [(square, square), (far, square)], 1.0, "warn", 2)
    >>> ok.shape.area, failed.kind, failed.operand, failed.vertex
    (4.0, 'too_large', 'a', 2)
    """
    stored = [(operand_of(x), operand_of(y)) for x, y in pairs]
    computed = pipeline.run_pairs(op, stored, grid_size, threads)
    entries: list[Outcome | Exception] = []
    for entry, (x, y) in zip(computed, pairs, strict=True):
        if isinstance(entry, Exception):
            entries.append(entry)
        else:
            entries.append(_outcome(entry, ["a", "b"], [None, None], [x, y], on_degenerate))
    return entries


@dataclass(frozen=True, slots=True)
class _Elements:
    """One side of :func:`boolean_each`: its shapes, and whether it was one shape."""

    shapes: list[Shape]
    single: bool


def _items(obj: Any, operand: str) -> tuple[list[Any], bool]:
    """The elements of a list, tuple or 1-D array, or ``[obj]`` for anything else; and
    whether ``obj`` was that single shape."""
    if isinstance(obj, np.ndarray) and obj.ndim == 0:
        obj = obj.item()
    if not isinstance(obj, list | tuple | np.ndarray):
        return [obj], True
    if isinstance(obj, np.ndarray) and obj.ndim != 1:
        raise ValueError(f"{operand} must be one-dimensional; got an array of shape {obj.shape}")
    return list(obj), False


def _elements(obj: Any, fill: str | None, operand: str) -> _Elements:
    """A list, tuple or 1-D array as its shapes; anything else as one shape."""
    items, single = _items(obj, operand)
    if single:
        return _Elements([as_shape(items[0], fill, operand)], single=True)
    shapes = []
    for i, item in enumerate(items):
        try:
            shapes.append(as_shape(item, fill, operand))
        except GeomError as error:
            raise _in_element(error, i) from None
    return _Elements(shapes, single=False)


def _broadcast(a: _Elements, b: _Elements) -> list[tuple[Shape, Shape]]:
    """The pairs, element by element; a single shape, or a sequence of one, repeated."""
    n, m = len(a.shapes), len(b.shapes)
    if a.single or b.single:
        size = m if a.single else n
    elif n == m or 1 in (n, m):
        size = max(n, m)
    else:
        raise ValueError(f"a has {n} shapes and b has {m}: lengths must match (or one be 1)")
    pick_a = a.shapes * size if n == 1 else a.shapes
    pick_b = b.shapes * size if m == 1 else b.shapes
    return list(zip(pick_a, pick_b, strict=True))


def _in_element(error: Exception, index: int) -> Exception:
    """``error`` saying which element of a vectorized call it concerns."""
    if isinstance(error, GeoJSONError | InvalidGeometryError):
        error.context = f"element {index}"
    else:
        error.add_note(f"in element {index} of the call")
    return error


def union_all(
    shapes: Iterable[Any],
    fill_rule: str | None,
    grid_size: float | None,
    on_degenerate: str = "warn",
    threads: int | None = 1,
) -> Outcome:
    """The union of any number of operands; see :func:`geom.union_all`."""
    if isinstance(shapes, str | bytes | dict | Shape):
        raise TypeError("union_all takes an iterable of shapes, not a single shape")
    fill = checks.check_fill_rule(fill_rule)
    grid = checks.check_grid_size(grid_size)
    policy = checks.check_on_degenerate(on_degenerate)
    count = None if threads is None else thread_count(threads)
    column = shapely_column(shapes) if fill is None else None
    if column is not None:
        read_at_once = _union_all_column(column, grid, policy, count)
        if read_at_once is not None:
            return read_at_once
    operands = [as_shape(obj, fill, i) for i, obj in enumerate(shapes)]
    positions: list[OperandName | None] = list(range(len(operands)))
    return _run("union_all", operands, positions, [None] * len(operands), grid, policy, count)


def _union_all_column(
    column: Operand, grid: float | None, policy: OnDegenerate, threads: int | None
) -> Outcome | None:
    """The union of a column read at once (:mod:`geom.core.columns`), or ``None`` when
    the kernel refuses it or drops a ring: the general path then computes it again, one
    operand per feature, to name the feature in the error or warning."""
    count = operation_threads(threads, len(column.coords))
    try:
        computed = pipeline.run("union_all", [column], [0], [None], grid, count)
    except GeomError:
        return None
    if computed.overlay.dropped:
        return None
    return Outcome(from_result(computed), [], [0], [None], [], policy)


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
    operands: list[Shape],
    names: list[OperandName | None],
    labels: list[str | None],
    grid_size: float | None,
    on_degenerate: OnDegenerate = "warn",
    threads: int | None = 1,
) -> Outcome:
    """``op`` on the Shapes through the pipeline; ``threads=None``: as many as
    :func:`~geom.core.threads.operation_threads` gives for their size."""
    stored = [operand_of(operand) for operand in operands]
    count = operation_threads(threads, sum(len(o.coords) for o in stored))
    computed = pipeline.run(op, stored, names, labels, grid_size, count)
    return _outcome(computed, names, labels, operands, on_degenerate)


def _outcome(
    computed: pipeline.Computed,
    names: list[OperandName | None],
    labels: list[str | None],
    operands: list[Shape],
    on_degenerate: OnDegenerate,
) -> Outcome:
    degenerate = [(d.operand, d.polygon, d.ring) for d in computed.overlay.dropped]
    result = from_result(computed)
    return Outcome(result, degenerate, names, labels, operands, on_degenerate)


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
    checks.check_limit(max_problems)
    target = as_shape(obj, None)
    validation = kernel_problems(target, rfc7946, max_problems)
    problems = []
    for found in validation.problems:
        path = target.path_of(found.polygon, found.ring, found.vertex)
        if path is not None and path_prefix:
            path = [*path_prefix, *path]
        problems.append(
            Problem(
                found.polygon,
                found.ring,
                found.vertex,
                found.reason,
                path,
                found.kind,
                found.point,
                feature,
            )
        )
    return Problems(problems, validation.more)
