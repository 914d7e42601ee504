"""Every error of the service, in one shape: FastAPI's validation-error body.

``{"detail": [{"loc": ["body", "a", "coordinates", 0, 3], "msg": ..., "type": ...}]}``
(``ctx`` added where there is more to say), so that clients handle one format:

=====  ====================================================================
422    the request does not validate, the GeoJSON is malformed
       (``invalid_geojson``) or the geometry is unusable
       (``invalid_geometry``); ``loc`` is the JSON location in the body
413    the body is over the byte limit (``body_too_large``), the operands over
       the vertex limit (``too_many_vertices``), the batch over the item limit
       (``too_many_items``)
415    a ``Content-Encoding`` other than gzip or deflate
       (``unsupported_encoding``)
400    a gzip or deflate body that does not decode (``bad_encoding``)
504    the operation ran past the time limit and was stopped (``timeout``)
503    every kernel process stayed busy for the time limit, so the operation was
       not started (``overloaded``), or the service is shutting down
       (``unavailable``); with ``Retry-After``
500    the kernel broke one of its invariants, or its process died
       (``kernel_error``): a bug in geom
=====  ====================================================================

This module has no web framework in it: it also runs in the kernel worker
processes (:mod:`service.operations`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import orjson
from pydantic import ValidationError

from geom.errors import GeoJSONError, InvalidGeometryError

__all__ = [
    "ServiceError",
    "detail_body",
    "geometry_detail",
    "item",
    "kernel_fault",
    "validation_detail",
]

Loc = list[str | int]


def item(loc: Sequence[str | int], msg: str, type_: str, **context: Any) -> dict[str, Any]:
    """One entry of ``detail``."""
    entry: dict[str, Any] = {"loc": list(loc), "msg": msg, "type": type_}
    if context:
        entry["ctx"] = context
    return entry


def detail_body(detail: list[dict[str, Any]]) -> bytes:
    """The JSON body of an error response."""
    return orjson.dumps({"detail": detail})


class ServiceError(Exception):
    """An error response: HTTP ``status`` and the ``detail`` list."""

    def __init__(self, status: int, detail: list[dict[str, Any]]) -> None:
        super().__init__(detail[0]["msg"] if detail else str(status))
        self.status = status
        self.detail = detail

    @property
    def kind(self) -> str:
        """The ``type`` of the first detail entry (metrics count errors by it)."""
        return str(self.detail[0]["type"]) if self.detail else "error"

    @classmethod
    def one(
        cls, status: int, loc: Sequence[str | int], msg: str, kind: str, **context: Any
    ) -> ServiceError:
        return cls(status, [item(loc, msg, kind, **context)])


def kernel_fault(error: Exception) -> ServiceError:
    """The 500 for a broken kernel invariant or a dead kernel process."""
    return ServiceError.one(
        500, [], f"internal error in the geometry kernel (a bug in geom): {error}", "kernel_error"
    )


def geometry_detail(
    error: GeoJSONError | InvalidGeometryError, prefix: Sequence[str | int]
) -> list[dict[str, Any]]:
    """The 422 detail for a geom input error.

    ``prefix`` is where the operands are (``["body"]``, ``["body", "shapes"]``,
    ``["body", "items", 3]``); the operand's key there is the error's ``operand``
    (``"a"``/``"b"``, or the position in ``shapes``), then its JSON ``path`` inside the
    operand. ``ctx`` holds the error's fields (:meth:`geom.InvalidGeometryError.fields`)
    that are set: the same ``kind``, ``operand``, ``polygon``, ``ring``, ``vertex`` and
    ``path`` as in Python and the CLI.
    """
    loc: Loc = list(prefix)
    if error.operand is not None:
        loc.append(error.operand)
        if error.path:
            loc.extend(error.path)
    type_ = "invalid_geometry" if isinstance(error, InvalidGeometryError) else "invalid_geojson"
    context = {key: value for key, value in error.fields().items() if value is not None}
    return [item(loc, str(error), type_, **context)]


def validation_detail(error: ValidationError, prefix: Sequence[str | int]) -> list[dict[str, Any]]:
    """pydantic's errors as FastAPI reports them (without echoing the input)."""
    detail = []
    for entry in error.errors(include_url=False, include_input=False):
        found = item([*prefix, *entry["loc"]], entry["msg"], entry["type"])
        context = entry.get("ctx")
        if context:
            # ctx values can be exceptions or other objects; keep them JSON-safe
            found["ctx"] = {
                key: value if isinstance(value, str | int | float | bool) else str(value)
                for key, value in context.items()
            }
        detail.append(found)
    return detail
