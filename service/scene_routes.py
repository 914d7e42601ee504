"""HTTP routes for 3D scenes: ``POST /v1/scene/boolean`` and ``POST /v1/scene/merge``.

Bodies are JSON with 3D GeoJSON scenes: a FeatureCollection, one geometry or
Feature, or a list of them (see :class:`geom.scene.Scene`), validated with the models
the OpenAPI document states (:data:`service.schemas.SceneOperand`: positions of exactly
three numbers), then read by geom; what no schema says (a face off its plane, one
spanning no plane) is a 422 ``invalid_geometry`` of a kind in
:data:`service.schemas.BEYOND_SCHEMA`. The answer is a GeoJSON
FeatureCollection of the result's faces (each with its ``id``, ``properties``,
``plane`` and ``facing``) and a foreign member ``stats``: what the operation
computed and skipped. The work runs in the service's kernel processes under its
time limit, like ``/v1/boolean``; errors have the service's shape (422 with the
location of the bad operand, 413 over the vertex limit, 504 past the time limit).
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, TypeVar

import numpy as np
import orjson
from fastapi import APIRouter, Request
from fastapi.responses import Response
from pydantic import BaseModel, ConfigDict, Field, ValidationError

import geom
from geom.errors import DegenerateGeometryWarning, GeoJSONError, InvalidGeometryError, KernelError
from geom.io import dumps
from geom.plane import DEFAULT_RTOL
from geom.scene import Scene
from service.errors import (
    ServiceError,
    detail_body,
    geometry_detail,
    item,
    kernel_fault,
    validation_detail,
)
from service.operations import Reply
from service.routes import ERRORS, GEOJSON, Body, GeoJSONResponse, request_body, run_operation
from service.schemas import Operation, SceneOperand, SceneResponse

__all__ = [
    "REQUEST_MODELS",
    "SceneBooleanRequest",
    "SceneMergeRequest",
    "router",
    "scene_boolean",
    "scene_merge",
]

router = APIRouter()

Model = TypeVar("Model", bound=BaseModel)

_SCENE = (
    "A 3D GeoJSON scene: a FeatureCollection, a Polygon Z, MultiPolygon Z or Feature, or a "
    "list of them. What this schema cannot say is a 422 of type invalid_geometry: a face off "
    "its own plane (ctx.kind not_coplanar), a face that spans no plane (no_plane) or bounds "
    "nothing on the grid (degenerate), coordinates too large to fit a plane to (too_large)."
)
_SQUARE: dict[str, Any] = {
    "type": "Polygon",
    "coordinates": [[[0, 0, 1], [2, 0, 1], [2, 2, 1], [0, 2, 1], [0, 0, 1]]],
}


class _SceneOptions(BaseModel):
    """What every scene route takes besides its scenes."""

    rtol: float = Field(
        DEFAULT_RTOL, ge=0, allow_inf_nan=False, description="The same-plane tolerance."
    )


class SceneBooleanRequest(_SceneOptions):
    """``POST /v1/scene/boolean``: ``op`` of the scenes ``a`` and ``b``, plane by plane."""

    model_config = ConfigDict(
        extra="forbid",
        strict=True,
        json_schema_extra={"examples": [{"op": "difference", "a": [_SQUARE], "b": [_SQUARE]}]},
    )

    op: Operation
    a: SceneOperand = Field(description=_SCENE)
    b: SceneOperand = Field(description=_SCENE)


class SceneMergeRequest(_SceneOptions):
    """``POST /v1/scene/merge``: the union of each plane's faces."""

    model_config = ConfigDict(
        extra="forbid",
        strict=True,
        json_schema_extra={"examples": [{"scene": [_SQUARE, _SQUARE]}]},
    )

    scene: SceneOperand = Field(description=_SCENE)


REQUEST_MODELS = (SceneBooleanRequest, SceneMergeRequest)
"""The bodies of the scene routes, for the OpenAPI document."""


def _items(body: bytes, name: str) -> list[Any]:
    """The operand ``name`` as sent (the request model has validated it)."""
    value = orjson.loads(body)[name]
    return value if isinstance(value, list) else [value]


def _invalid(loc: list[str | int], message: str, kind: str) -> ServiceError:
    return ServiceError(422, [item(loc, message, "invalid_geometry", kind=kind)])


@contextmanager
def _beyond_schema(loc: list[str | int], dropped: str) -> Iterator[None]:
    """What the schema cannot say, as the 422 ``invalid_geometry`` of a ``BEYOND_SCHEMA``
    kind: geom's input errors, faces it would drop (kind ``dropped``: ``no_plane`` when
    read, ``degenerate`` on the grid), and coordinates whose squares overflow."""
    try:
        with warnings.catch_warnings(), np.errstate(over="raise", invalid="raise"):
            # a face dropped with a warning would be input lost without a word to the client
            warnings.simplefilter("error", DegenerateGeometryWarning)
            yield
    except (GeoJSONError, InvalidGeometryError) as error:
        raise ServiceError(422, geometry_detail(error, loc)) from None
    except DegenerateGeometryWarning as warning:
        raise _invalid(loc, str(warning), dropped) from None
    except FloatingPointError:
        message = "coordinates too large to fit planes to (their squares overflow)"
        raise _invalid(loc, message, "too_large") from None


def _read(body: bytes, name: str, rtol: float, limit: int) -> Scene:
    with _beyond_schema(["body", name], "no_plane"):
        found = Scene(_items(body, name), rtol=rtol)
    vertices = sum(len(face.shape.input_layout.coords) for face in found.faces)
    if vertices > limit:
        raise ServiceError.one(
            413,
            ["body", name],
            f"the scene has {vertices:,} vertices; the limit is {limit:,}",
            "too_many_vertices",
            limit=limit,
            vertices=vertices,
        )
    return found


def _answer(result: Scene, stats: Any) -> Reply:
    body = {**result.to_geojson(), "stats": dataclasses.asdict(stats)}
    vertices = sum(len(face.shape.coords) for face in result.faces)
    return Reply(200, dumps(body), result_vertices=vertices)


def _guarded(work: Any) -> Reply:
    try:
        try:
            return work()  # type: ignore[no-any-return]
        except KernelError as error:
            raise kernel_fault(error) from None
    except ServiceError as error:
        return Reply(error.status, detail_body(error.detail), error.kind)


def _parse(model: type[Model], body: bytes) -> Model:
    try:
        return model.model_validate_json(body)
    except ValidationError as error:
        raise ServiceError(422, validation_detail(error, ["body"])) from None


def scene_boolean(body: bytes, max_vertices: int) -> Reply:
    """The work of ``POST /v1/scene/boolean`` (run in a kernel process)."""

    def work() -> Reply:
        request = _parse(SceneBooleanRequest, body)
        try:
            op = geom.operation_name(request.op)
        except ValueError as error:
            raise ServiceError.one(422, ["body", "op"], str(error), "value_error") from None
        a = _read(body, "a", request.rtol, max_vertices)
        b = _read(body, "b", request.rtol, max_vertices)
        with _beyond_schema(["body"], "degenerate"):
            result = a.boolean(op, b)
        return _answer(result, a.stats)

    return _guarded(work)


def scene_merge(body: bytes, max_vertices: int) -> Reply:
    """The work of ``POST /v1/scene/merge`` (run in a kernel process)."""

    def work() -> Reply:
        request = _parse(SceneMergeRequest, body)
        scene = _read(body, "scene", request.rtol, max_vertices)
        with _beyond_schema(["body", "scene"], "degenerate"):
            merged = scene.merge_coplanar()
        return _answer(merged, scene.stats)

    return _guarded(work)


@router.post(
    "/v1/scene/boolean",
    response_class=GeoJSONResponse,
    summary="Boolean of 3D scenes",
    openapi_extra=request_body(SceneBooleanRequest),
    responses={200: {"model": SceneResponse, "content": {GEOJSON: {}}}, **ERRORS},
)
def boolean(request: Request, body: Body) -> Response:
    """``op`` of the scenes ``a`` and ``b`` on each plane they share (a FeatureCollection)."""
    return run_operation(request, body, scene_boolean, "/v1/scene/boolean")


@router.post(
    "/v1/scene/merge",
    response_class=GeoJSONResponse,
    summary="Merge coplanar faces",
    openapi_extra=request_body(SceneMergeRequest),
    responses={200: {"model": SceneResponse, "content": {GEOJSON: {}}}, **ERRORS},
)
def merge(request: Request, body: Body) -> Response:
    """The union of the faces of each plane of ``scene`` (a FeatureCollection)."""
    return run_operation(request, body, scene_merge, "/v1/scene/merge")
