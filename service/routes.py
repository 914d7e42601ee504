"""HTTP routes.

Handlers are plain ``def`` (FastAPI runs them in its thread pool). The geometry
routes hand the raw body to a kernel worker process (:mod:`service.pool`) that
runs :mod:`service.operations` and answers with the response bytes; the handler
waits for it until the time limit and turns what comes back into a response.
The request models in :mod:`service.schemas` document the bodies (OpenAPI) and
validate them, in the worker.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Request
from fastapi.responses import FileResponse, JSONResponse, Response, StreamingResponse
from pydantic import ValidationError

import geom
from geom.errors import KernelError
from service import operations
from service.batch import batch_results
from service.errors import ServiceError, detail_body, item, kernel_fault, validation_detail
from service.metrics import CONTENT_TYPE as METRICS_CONTENT_TYPE
from service.metrics import Metrics
from service.operations import Reply
from service.pool import KernelPool, KernelTimeout, PoolBusy, PoolClosed
from service.schemas import (
    BEYOND_SCHEMA,
    REFERENCE_MARK,
    BatchItem,
    BatchRequest,
    BatchResponse,
    BooleanRequest,
    BooleanResponse,
    ErrorResponse,
    Health,
    Readiness,
    UnionAllRequest,
)
from service.settings import Settings

router = APIRouter()

GEOJSON = "application/geo+json"
NDJSON = "application/x-ndjson"
STATIC = Path(__file__).parent / "static"


class GeoJSONResponse(Response):
    media_type = GEOJSON


async def _body(request: Request) -> bytes:
    """The raw request body (already size-checked and decoded by the middleware)."""
    return await request.body()


Body = Annotated[bytes, Depends(_body)]


def request_body(model: type[Any]) -> dict[str, Any]:
    """OpenAPI for a body that the handler does not let FastAPI parse."""
    return {
        "requestBody": {
            "required": True,
            "content": {
                "application/json": {"schema": {"$ref": f"#/components/schemas/{model.__name__}"}}
            },
        }
    }


ERRORS: dict[int | str, dict[str, Any]] = {
    413: {"model": ErrorResponse, "description": "Body or operands over the limits"},
    422: {
        "model": ErrorResponse,
        "description": "Invalid request, GeoJSON or geometry. A request this document "
        "allows is a 422 only for what a schema cannot say: `type` invalid_geometry, "
        f"`ctx.kind` one of {', '.join(BEYOND_SCHEMA)}.",
    },
    500: {"model": ErrorResponse, "description": "Internal kernel error (a bug in geom)"},
    503: {"model": ErrorResponse, "description": "Every kernel process busy, or shutting down"},
    504: {"model": ErrorResponse, "description": "Past the time limit (the work was stopped)"},
}
REQUEST_MODELS = (BooleanRequest, UnionAllRequest, BatchRequest, BatchItem)


def _state(request: Request) -> tuple[Settings, KernelPool, Metrics]:
    state = request.app.state
    return state.settings, state.pool, state.metrics


def _call(
    pool: KernelPool,
    function: Callable[..., Any],
    args: tuple[Any, ...],
    limit: float,
    deadline: float | None = None,
) -> Any:
    """Run ``function`` in a kernel worker and return what it returns (a Reply, or a
    batch chunk's list of them); failures of the call itself as ServiceError."""
    try:
        reply = pool.call(function, args, limit, deadline)
    except KernelTimeout:
        raise ServiceError.one(
            504,
            [],
            f"the operation did not finish within the time limit of {limit:g} s and was stopped",
            "timeout",
            limit_seconds=limit,
        ) from None
    except PoolBusy:
        raise ServiceError.one(
            503,
            [],
            f"every kernel process stayed busy for {limit:g} s: the operation was not started; "
            "retry later",
            "overloaded",
            limit_seconds=limit,
        ) from None
    except KernelError as fault:
        raise kernel_fault(fault) from None
    except PoolClosed:
        raise ServiceError.one(503, [], "the service is shutting down", "unavailable") from None
    return reply


def _respond(reply: Reply, route: str, metrics: Metrics) -> Response:
    if reply.error is not None:
        metrics.error(route, reply.error)
        # 503: busy or shutting down, both passing
        headers = {"Retry-After": "1"} if reply.status == 503 else None
        return Response(
            reply.body, status_code=reply.status, media_type="application/json", headers=headers
        )
    metrics.computed(reply.vertices, reply.result_vertices)
    return GeoJSONResponse(reply.body, status_code=reply.status)


def run_operation(
    request: Request, body: bytes, function: Callable[[bytes, int], Reply], route: str
) -> Response:
    """Run ``function(body, max_vertices)`` in a kernel worker and answer with its Reply,
    a failure of the call itself (timeout, busy, a kernel fault) as its error, counted in
    the metrics under ``route``."""
    settings, pool, metrics = _state(request)
    try:
        reply: Reply = _call(
            pool, function, (body, settings.max_vertices), settings.timeout_seconds
        )
    except ServiceError as error:
        reply = Reply(error.status, detail_body(error.detail), error.kind)
    return _respond(reply, route, metrics)


@router.post(
    "/v1/boolean",
    response_class=GeoJSONResponse,
    summary="Boolean operation on two polygonal GeoJSON operands",
    openapi_extra=request_body(BooleanRequest),
    responses={200: {"model": BooleanResponse, "content": {GEOJSON: {}}}, **ERRORS},
)
def boolean(request: Request, body: Body) -> Response:
    """Union, intersection, difference or xor of ``a`` and ``b``, as a GeoJSON Feature.

    The geometry is a MultiPolygon; the properties are ``op``, ``area``,
    ``vertices`` and ``grid_unit``, plus ``warnings`` and ``degenerate_rings``
    when input rings bounded nothing and were dropped.
    """
    return run_operation(request, body, operations.boolean, "/v1/boolean")


@router.post(
    "/v1/union_all",
    response_class=GeoJSONResponse,
    summary="Union of any number of polygonal GeoJSON operands",
    openapi_extra=request_body(UnionAllRequest),
    responses={200: {"model": BooleanResponse, "content": {GEOJSON: {}}}, **ERRORS},
)
def union_all(request: Request, body: Body) -> Response:
    """The union of every shape in ``shapes``, in one pass, as a GeoJSON Feature.

    Errors locate the operand by its position: ``["body", "shapes", 2, ...]``.
    """
    return run_operation(request, body, operations.union_all, "/v1/union_all")


@router.post(
    "/v1/batch",
    summary="One operation on many pairs of operands",
    response_class=GeoJSONResponse,
    openapi_extra=request_body(BatchRequest),
    responses={
        200: {
            "model": BatchResponse,
            "content": {
                GEOJSON: {},
                NDJSON: {"schema": {REFERENCE_MARK: "BatchFeature"}},
            },
            "description": "A FeatureCollection, one Feature per item in item order; with "
            "`Accept: application/x-ndjson`, those Features one a line (each line one "
            "`BatchFeature`). A failed item is a Feature with `geometry: null` and an "
            "`error` property; the status stays 200.",
        },
        **ERRORS,
    },
)
def batch(request: Request, body: Body) -> Response:
    """Apply ``op`` to every item's ``a`` and ``b``: a GeoJSON FeatureCollection.

    ``features[i]`` is item ``i``'s Feature, ``id`` ``i``: the Feature
    ``/v1/boolean`` returns, with ``index`` ``i`` among its properties, or for an
    item that failed ``{"type": "Feature", "id": i, "geometry": null,
    "properties": {"index": i, "error": {"status": ..., "detail": [...]}}}``: a
    bad item does not fail the batch. With ``Accept: application/x-ndjson``
    the Features are streamed, one a line, in item order, each as soon as it
    and those before it are done. Items run in chunks, each chunk in one kernel
    process over the kernel's threads (:mod:`service.batch`); each item has the
    time limit of one operation, and the batch as a whole
    ``GEOM_BATCH_TIMEOUT_SECONDS``.
    """
    settings, pool, metrics = _state(request)
    route = "/v1/batch"
    try:
        envelope = BatchRequest.model_validate_json(body)
    except ValidationError as invalid:
        error = ServiceError(422, validation_detail(invalid, ["body"]))
        metrics.error(route, error.kind)
        return JSONResponse({"detail": error.detail}, status_code=422)
    if len(envelope.items) > settings.max_batch_items:
        error = ServiceError(
            413,
            [
                item(
                    ["body", "items"],
                    f"the batch has {len(envelope.items):,} items; "
                    f"the limit is {settings.max_batch_items:,}",
                    "too_many_items",
                    limit=settings.max_batch_items,
                    items=len(envelope.items),
                )
            ],
        )
        metrics.error(route, error.kind)
        return JSONResponse({"detail": error.detail}, status_code=413)
    results = batch_results(envelope, settings, pool, metrics, _call)
    if NDJSON in request.headers.get("accept", ""):
        return StreamingResponse((line + b"\n" for line in results), media_type=NDJSON)
    collection = b'{"type":"FeatureCollection","features":[' + b",".join(results) + b"]}"
    return GeoJSONResponse(collection)


@router.get("/healthz", response_model=Health, summary="Liveness check")
def healthz() -> Health:
    """``{"status": "ok"}`` while the server process is up."""
    return Health(status="ok", version=geom.__version__)


@router.get(
    "/readyz",
    response_model=Readiness,
    summary="Readiness check",
    responses={503: {"model": Readiness, "description": "Not ready"}},
)
def readyz(request: Request) -> JSONResponse:
    """``ready`` when a kernel worker process is up to take work; 503 otherwise."""
    pool: KernelPool = request.app.state.pool
    ready = pool.ready
    body = Readiness(status="ready" if ready else "not ready", kernel_processes=len(pool.pids()))
    return JSONResponse(body.model_dump(), status_code=200 if ready else 503)


@router.get(
    "/metrics",
    summary="Prometheus metrics",
    response_class=Response,
    responses={200: {"content": {METRICS_CONTENT_TYPE: {}}, "description": "Text format"}},
)
def metrics(request: Request) -> Response:
    """Requests by route and status, latency, vertices, errors, timeouts, restarts."""
    registry: Metrics = request.app.state.metrics
    return Response(registry.exposition(), media_type=METRICS_CONTENT_TYPE)


@router.api_route("/", methods=["GET", "HEAD"], include_in_schema=False)
def viewer() -> FileResponse:
    """The viewer page: draw or paste two shapes, run an operation, see the result
    (``HEAD /`` too, as link checkers and uptime probes ask)."""
    return FileResponse(STATIC / "index.html", media_type="text/html")


@router.api_route("/favicon.ico", methods=["GET", "HEAD"], include_in_schema=False)
def favicon() -> FileResponse:
    """The icon browsers ask for: A and B overlapping."""
    return FileResponse(STATIC / "favicon.ico", media_type="image/vnd.microsoft.icon")
