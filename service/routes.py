"""HTTP routes. Handlers are plain ``def``: FastAPI runs them in its thread pool,
and the kernel releases the GIL while it computes."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from fastapi.responses import Response

import geom
from geom import _overlay
from geom.errors import format_path, operand_name
from geom.io import dumps, to_geojson
from service.schemas import BooleanRequest, BooleanResponse, ErrorResponse, Health

router = APIRouter()

GEOJSON = "application/geo+json"


class GeoJSONResponse(Response):
    media_type = GEOJSON


@router.post(
    "/v1/boolean",
    response_class=GeoJSONResponse,
    summary="Boolean operation on two polygonal GeoJSON operands",
    responses={
        200: {"model": BooleanResponse, "content": {GEOJSON: {}}},
        422: {"model": ErrorResponse, "description": "Invalid request, GeoJSON or geometry"},
        500: {"description": "Internal kernel error (a bug in geom)"},
    },
)
def boolean(request: BooleanRequest) -> Response:
    """Union, intersection, difference or xor of ``a`` and ``b``, as a GeoJSON Feature."""
    outcome = _overlay.boolean(
        request.op, request.a, request.b, request.fill_rule, request.grid_size
    )
    result = outcome.shape
    properties: dict[str, Any] = {
        "op": _overlay.check_operation(request.op),
        "area": result.area,
        "vertices": result.vertex_count,
        "grid_unit": result.grid_unit,
    }
    if outcome.degenerate:
        properties["warnings"] = [str(outcome.degenerate_warning())]
        properties["degenerate_rings"] = [
            _ring_report(outcome, operand, polygon, ring)
            for operand, polygon, ring in outcome.degenerate
        ]
    # numpy rings: orjson writes them several times faster than nested lists
    geometry = to_geojson(
        result.coords,
        result.ring_offsets,
        result.polygon_offsets,
        precision=request.precision,
        arrays=True,
    )
    feature = {"type": "Feature", "geometry": geometry, "properties": properties}
    return GeoJSONResponse(dumps(feature))


def _ring_report(
    outcome: _overlay.Outcome, operand: int, polygon: int, ring: int
) -> dict[str, Any]:
    name = operand_name(operand) or str(operand)
    path = outcome.operands[operand]._path_of(polygon, ring) if operand < 2 else None
    report: dict[str, Any] = {"operand": name, "polygon": polygon, "ring": ring}
    if path is not None:
        report["loc"] = ["body", name, *path]
        report["path"] = format_path(path)
    return report


@router.get("/healthz", response_model=Health, summary="Liveness check")
def healthz() -> Health:
    """``{"status": "ok"}`` when the service (and its kernel) is up."""
    return Health(status="ok", version=geom.__version__)
