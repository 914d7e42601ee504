"""The FastAPI application: ``uvicorn service.main:app`` or ``geom serve``."""

from __future__ import annotations

from fastapi import FastAPI

import geom
from service import errors, routes


def create_app() -> FastAPI:
    """Build the app: routes and error handlers."""
    app = FastAPI(
        title="geom",
        version=geom.__version__,
        summary="Polygon boolean operations on GeoJSON: union, intersection, difference, xor.",
    )
    app.include_router(routes.router)
    errors.install(app)
    return app


app = create_app()
