"""Map geom's exceptions to HTTP responses.

Bad input is a 422 in the same shape as FastAPI's own validation errors,
``{"detail": [{"loc": ["body", "a", "coordinates", 0, 3], "msg": ..., "type": ...}]}``,
so clients handle one format; a broken kernel invariant is a 500.
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse

from geom.errors import GeoJSONError, InvalidGeometryError, KernelError, operand_name


def _location(error: GeoJSONError | InvalidGeometryError) -> list[str | int]:
    loc: list[str | int] = ["body"]
    name = operand_name(error.operand)
    if name in ("a", "b"):
        loc.append(name)
        if error.path:
            loc.extend(error.path)
    return loc


def _unprocessable(error: GeoJSONError | InvalidGeometryError, kind: str) -> JSONResponse:
    item: dict[str, Any] = {"loc": _location(error), "msg": str(error), "type": kind}
    if isinstance(error, InvalidGeometryError):
        context = {
            key: value
            for key in ("polygon", "ring", "vertex")
            if (value := getattr(error, key)) is not None
        }
        if context:
            item["ctx"] = context
    return JSONResponse({"detail": [item]}, status_code=422)


async def _invalid_geometry(request: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, InvalidGeometryError)
    return _unprocessable(error, "invalid_geometry")


async def _invalid_geojson(request: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, GeoJSONError)
    return _unprocessable(error, "invalid_geojson")


async def _kernel_error(request: Request, error: Exception) -> JSONResponse:
    return JSONResponse(
        {"detail": f"internal error in the geometry kernel (a bug in geom): {error}"},
        status_code=500,
    )


def install(app: FastAPI) -> None:
    """Register the handlers on ``app``."""
    app.add_exception_handler(InvalidGeometryError, _invalid_geometry)
    app.add_exception_handler(GeoJSONError, _invalid_geojson)
    app.add_exception_handler(KernelError, _kernel_error)
