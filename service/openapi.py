"""The OpenAPI document of the service, exact about what each route takes and answers.

FastAPI's own document is the start; on it:

- the request bodies the geometry routes read raw (they are parsed in the kernel
  processes) get their models (:data:`service.routes.REQUEST_MODELS`), and the
  operands in them the GeoJSON schemas of :func:`service.schemas.operand_schemas`,
  the union ``Operand`` of Polygon, MultiPolygon, GeometryCollection, Feature and
  FeatureCollection;
- every response has the media type it is sent with: results
  ``application/geo+json`` (batch results also ``application/x-ndjson``, a Feature a
  line), errors ``application/json`` in :class:`~service.schemas.ErrorResponse`'s shape;
- the route's class does not add a ``type`` beside a ``$ref``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from pydantic import BaseModel, TypeAdapter

from service.schemas import REFERENCE_MARK, BatchFeature, operand_schemas

__all__ = ["ERROR_MEDIA_TYPE", "document"]

ERROR_MEDIA_TYPE = "application/json"
"""What errors are sent as (FastAPI's validation errors are too)."""

_REF = "#/components/schemas/{model}"


def document(app: FastAPI, request_models: Sequence[type[BaseModel]]) -> dict[str, Any]:
    """The OpenAPI document of ``app`` (see the module docs).

    Examples
    --------
    >>> from service.main import create_app
    >>> from service.settings import Settings
    >>> schema = create_app(Settings(kernel_processes=0)).openapi()
    >>> schema["components"]["schemas"]["BooleanRequest"]["properties"]["a"]
    {'$ref': '#/components/schemas/Operand'}
    """
    schema = get_openapi(
        title=app.title, version=app.version, summary=app.summary, routes=app.routes
    )
    components = schema.setdefault("components", {}).setdefault("schemas", {})
    for model in request_models:
        found = model.model_json_schema(ref_template=_REF)
        components.update(found.pop("$defs", {}))
        components[model.__name__] = found
    components.update(operand_schemas())
    # one line of a batch's NDJSON answer
    line = TypeAdapter(BatchFeature).json_schema(ref_template=_REF)
    components.update(line.pop("$defs", {}))
    components["BatchFeature"] = line
    schema = _referenced(schema)
    for operations in schema.get("paths", {}).values():
        for operation in operations.values():
            for status, response in operation.get("responses", {}).items():
                _exact_content(status, response)
    result: dict[str, Any] = schema
    return result


def _referenced(node: Any) -> Any:
    """``node`` with every reference mark replaced by the reference it names."""
    if isinstance(node, dict):
        if REFERENCE_MARK in node:
            return {"$ref": _REF.format(model=node[REFERENCE_MARK])}
        return {key: _referenced(value) for key, value in node.items()}
    if isinstance(node, list):
        return [_referenced(value) for value in node]
    return node


def _exact_content(status: str, response: dict[str, Any]) -> None:
    """Errors as sent (``application/json``); no ``type`` beside a schema's ``$ref``."""
    content = response.get("content")
    if not content:
        return
    if status.isdigit() and int(status) >= 400:
        schemas = [media.get("schema") for media in content.values() if media.get("schema")]
        response["content"] = {ERROR_MEDIA_TYPE: {"schema": schemas[0]}} if schemas else {}
        return
    for media in content.values():
        found = media.get("schema")
        if isinstance(found, dict) and "$ref" in found:
            media["schema"] = {"$ref": found["$ref"]}
