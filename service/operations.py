"""What one request computes: from its JSON body to the response bytes.

These functions are what the kernel worker processes run (:mod:`service.pool`):
the server process hands over the raw body and gets back a :class:`Reply`, so
JSON parsing, validation, GeoJSON reading, the kernel and serialization all
happen in a process that can be killed past the time limit, and on as many
cores as there are workers. They are plain functions of picklable arguments
and import no web framework.

The geometry itself is geom's public API (:func:`geom.boolean_outcome`,
:func:`geom.union_all_outcome`), the same code the Python API and the CLI call;
degenerate input rings are reported in the result's properties.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from pydantic import ValidationError

import geom
from geom.errors import (
    DegenerateGeometryWarning,
    GeoJSONError,
    InvalidGeometryError,
    KernelError,
    format_path,
)
from geom.io import dumps, to_geojson
from geom.layer import result_properties
from service.errors import (
    ServiceError,
    detail_body,
    geometry_detail,
    kernel_fault,
    validation_detail,
)
from service.schemas import BatchItem, BooleanRequest, Options, PathOperand, UnionAllRequest

__all__ = ["Reply", "batch_items", "boolean", "error_entry", "positions", "union_all"]


@dataclass(frozen=True, slots=True)
class Reply:
    """A response, and what the metrics count about it."""

    status: int
    body: bytes
    error: str | None = None  # the detail ``type`` of an error
    vertices: int = 0  # input vertices of a computed result
    result_vertices: int = 0


def boolean(body: bytes, max_vertices: int) -> Reply:
    """``POST /v1/boolean``."""
    try:
        request = _validate(BooleanRequest, body)
        return _binary(request.op, request.a, request.b, request, ["body"], max_vertices)
    except ServiceError as error:
        return _error_reply(error)


def union_all(body: bytes, max_vertices: int) -> Reply:
    """``POST /v1/union_all``."""
    try:
        request = _validate(UnionAllRequest, body)
        prefix: list[str | int] = ["body", "shapes"]
        vertices = _check_vertices(request.shapes, max_vertices)
        try:
            outcome = geom.union_all_outcome(
                request.shapes, fill_rule=request.fill_rule, grid_size=request.grid_size
            )
        except (GeoJSONError, InvalidGeometryError, KernelError) as error:
            raise _operation_error(error, prefix) from None
        return _feature(outcome, "union_all", request, prefix, vertices)
    except ServiceError as error:
        return _error_reply(error)


def batch_items(
    op: str,
    options: dict[str, Any],
    items: Sequence[tuple[int, Any]],
    max_vertices: int,
    threads: int | None = None,
) -> list[Reply]:
    """Items of ``POST /v1/batch`` (``(index, item)`` pairs; ``options``: the batch's fill
    rule, grid, precision), computed together: one reply per item, in order.

    Each item is validated and counted against the vertex limit on its own; the items
    that pass go to the kernel in one :func:`geom.boolean_each_outcome` call (on
    ``threads`` threads, the GIL released), each answer the one ``/v1/boolean`` gives
    for the pair. A
    Path operand's item is computed by itself (its chords are the operation's own).
    The reply body is the item's Feature in the FeatureCollection answered, ``id``
    and property ``index`` its position: the result, or for an item that failed
    ``geometry: null`` and the property ``error`` (``{"status": ..., "detail": [...]}``).
    """
    settings = Options.model_validate(options)
    name = geom.operation_name(op)
    replies: list[Reply] = []
    together: list[_Pair] = []
    for index, item in items:
        prefix: list[str | int] = ["body", "items", index]
        try:
            try:
                pair = BatchItem.model_validate(item)
            except ValidationError as error:
                raise ServiceError(422, validation_detail(error, prefix)) from None
            if _has_path(pair.a) or _has_path(pair.b):
                replies.append(
                    _binary(op, pair.a, pair.b, settings, prefix, max_vertices, index=index)
                )
                continue
            vertices = _check_vertices([pair.a, pair.b], max_vertices)
        except ServiceError as error:
            replies.append(error_entry(error, index))
            continue
        together.append(_Pair(len(replies), index, pair.a, pair.b, vertices))
        replies.append(_PENDING)
    if together:
        outcomes = geom.boolean_each_outcome(
            op,
            [pair.a for pair in together],
            [pair.b for pair in together],
            fill_rule=settings.fill_rule,
            grid_size=settings.grid_size,
            threads=threads,
        )
        for done, outcome in zip(together, outcomes, strict=True):
            prefix = ["body", "items", done.index]
            try:
                if isinstance(outcome, geom.GeomError):
                    raise _operation_error(outcome, prefix)
                reply = _feature(outcome, name, settings, prefix, done.vertices, index=done.index)
            except ServiceError as error:
                reply = error_entry(error, done.index)
            replies[done.position] = reply
    return replies


@dataclass(frozen=True, slots=True)
class _Pair:
    """A batch item that passed its checks: where its reply goes, its operands."""

    position: int  # in the replies
    index: int  # in the batch
    a: Any
    b: Any
    vertices: int


_PENDING = Reply(0, b"")  # a reply to come from the kernel call


def _has_path(operand: Any) -> bool:
    return isinstance(operand, dict) and operand.get("type") == "Path"


def _operation_error(error: Exception, prefix: list[str | int]) -> ServiceError:
    """The error response for what a geom operation raised: 422 for the input, else 500."""
    if isinstance(error, GeoJSONError | InvalidGeometryError):
        return ServiceError(422, geometry_detail(error, prefix))
    return kernel_fault(error)


def error_entry(error: ServiceError, index: int) -> Reply:
    """A batch item that failed (also made by the server for timeouts): a Feature
    without geometry, the error among its properties, ``id`` its index."""
    entry = {
        "type": "Feature",
        "id": index,
        "geometry": None,
        "properties": {
            "index": index,
            "error": {"status": error.status, "detail": error.detail},
        },
    }
    return Reply(error.status, dumps(entry), error.kind)


def _validate(model: type[BooleanRequest] | type[UnionAllRequest], body: bytes) -> Any:
    try:
        return model.model_validate_json(body)
    except ValidationError as error:
        raise ServiceError(422, validation_detail(error, ["body"])) from None


def _binary(
    op: str,
    a: dict[str, Any],
    b: dict[str, Any],
    options: Options,
    prefix: list[str | int],
    max_vertices: int,
    *,
    index: int | None = None,
) -> Reply:
    tolerance = getattr(options, "tolerance", None)
    chords = getattr(options, "chords", "on_curve")
    a, b = (_read_path(operand, [*prefix, name]) for name, operand in (("a", a), ("b", b)))
    vertices = _check_vertices([a, b], max_vertices, tolerance, chords)
    curved = getattr(options, "keep_curves", False) and any(map(geom.curves.is_curved, (a, b)))
    path = None
    try:
        if curved:
            fitted = geom.curves.boolean(
                op,
                a,
                b,
                tolerance=tolerance,
                chords=chords,
                keep_curves=True,
                fill_rule=options.fill_rule,
                grid_size=options.grid_size,
                on_degenerate="ignore",  # reported in the properties, as boolean_outcome's
            )
            outcome = fitted.outcome
            path = fitted.curved.to_svg_path() if fitted.curved is not None else None
        else:
            outcome = geom.boolean_outcome(
                op,
                a,
                b,
                fill_rule=options.fill_rule,
                grid_size=options.grid_size,
                tolerance=tolerance,
                chords=chords,
            )
    except (GeoJSONError, InvalidGeometryError, KernelError) as error:
        raise _operation_error(error, prefix) from None
    name = geom.operation_name(op)
    return _feature(outcome, name, options, prefix, vertices, index=index, path=path)


def _check_vertices(
    operands: Sequence[Any], limit: int, tolerance: float | None = None, chords: str = "on_curve"
) -> int:
    """Input vertices of the operands; 413 over the limit, before they are even read.

    A curved operand counts the chords its flattening at ``tolerance`` can make (an
    estimate from its control points; balanced chords cut to a share of it), so a fine
    tolerance cannot make unbounded work.
    """
    chord_tolerance = geom.curves.DEFAULT_TOLERANCE if tolerance is None else tolerance
    if chords == "balanced":
        chord_tolerance *= geom.curves.CUT_SHARE
    total = sum(
        obj.segment_bound(chord_tolerance)
        if isinstance(obj, geom.curves.CurvedShape)
        else positions(obj)
        for obj in operands
    )
    if total > limit:
        raise ServiceError.one(
            413,
            ["body"],
            f"the operands have {total:,} vertices; the limit is {limit:,}",
            "too_many_vertices",
            limit=limit,
            vertices=total,
        )
    return total


def _read_path(operand: Any, where: list[str | int]) -> Any:
    """A Path operand read once, as the CurvedShape the operation takes (its chords are
    counted from it); any other operand as it is."""
    if not (isinstance(operand, dict) and operand.get("type") == "Path"):
        return operand
    try:
        PathOperand.model_validate(operand)
    except ValidationError as error:
        raise ServiceError(422, validation_detail(error, where)) from None
    try:
        return geom.curves.curved_operand(operand, where[-1])
    except geom.curves.PathDataError as error:
        raise ServiceError.one(
            422, where, f"operand {where[-1]}: {error.reason}", "invalid_path", offset=error.offset
        ) from None
    except GeoJSONError as error:
        raise ServiceError(422, geometry_detail(error, where[:-1])) from None


def positions(obj: Any) -> int:
    """Positions in a GeoJSON object, counted by ring lengths (positions are not read).

    Parts of the wrong shape count nothing: reading the operand reports them.
    """
    if not isinstance(obj, dict):
        return 0
    kind = obj.get("type")
    if kind in ("Polygon", "MultiPolygon"):
        polygons = obj.get("coordinates")
        if kind == "Polygon":
            polygons = [polygons]
        if not isinstance(polygons, list):
            return 0
        return sum(
            len(ring)
            for polygon in polygons
            if isinstance(polygon, list)
            for ring in polygon
            if isinstance(ring, list)
        )
    if kind == "GeometryCollection":
        parts = obj.get("geometries")
    elif kind == "FeatureCollection":
        parts = obj.get("features")
    elif kind == "Feature":
        parts = [obj.get("geometry")]
    else:
        return 0
    return sum(positions(part) for part in parts) if isinstance(parts, list) else 0


def _feature(
    outcome: geom.Outcome,
    name: str,
    options: Options,
    prefix: list[str | int],
    vertices: int,
    *,
    index: int | None = None,
    path: str | None = None,
) -> Reply:
    result = outcome.shape
    notes: list[str] = []
    if options.precision is not None:
        # Computed again on the grid 10^-precision: the area and vertices below are
        # those of the coordinates written, and the rings are valid as written.
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", DegenerateGeometryWarning)
            result = result.at_precision(options.precision)
        notes.extend(
            f"at precision {options.precision}: {w.message}"
            for w in caught
            if issubclass(w.category, DegenerateGeometryWarning)
        )
    properties = result_properties(name, result)
    rings = outcome.degenerate_rings()
    if rings:
        notes.insert(0, str(outcome.degenerate_warning()))
        properties["degenerate_rings"] = [_ring_report(ring, prefix) for ring in rings]
    if notes:
        properties["warnings"] = notes
    if path is not None:
        properties["path"] = path
    # numpy rings: orjson writes them several times faster than nested lists
    geometry = to_geojson(result.coords, result.ring_offsets, result.polygon_offsets, arrays=True)
    feature: dict[str, Any] = {"type": "Feature", "geometry": geometry, "properties": properties}
    if index is not None:  # a batch item: its position is the Feature's id and a property
        feature = {
            "type": "Feature",
            "id": index,
            "geometry": geometry,
            "properties": {"index": index, **properties},
        }
    return Reply(200, dumps(feature), None, vertices, result.vertex_count)


def _ring_report(ring: geom.DegenerateRing, prefix: list[str | int]) -> dict[str, Any]:
    report: dict[str, Any] = {"operand": ring.operand, "polygon": ring.polygon, "ring": ring.ring}
    if ring.path is not None:
        report["loc"] = [*prefix, ring.operand, *ring.path]
        report["path"] = format_path(ring.path)
    return report


def _error_reply(error: ServiceError) -> Reply:
    return Reply(error.status, detail_body(error.detail), error.kind)
