"""The FastAPI application: ``geom serve`` or ``uvicorn service.main:app``.

:func:`create_app` builds it from :class:`~service.settings.Settings` (by default
read from the ``GEOM_*`` environment variables). Middleware, outermost first:
request metrics, CORS (when ``GEOM_CORS_ORIGINS`` is set), gzip responses, and
the body limit with gzip request decoding. The kernel worker processes start
with the app (lifespan) and stop with it. ``/docs`` (Swagger UI) and ``/redoc``
load their scripts from the service itself (fastapi-offline's copies), so they
work offline; the OpenAPI document is :mod:`service.openapi`'s.
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

import anyio
from fastapi import FastAPI, Request
from fastapi.middleware.cors import CORSMiddleware
from fastapi.middleware.gzip import GZipMiddleware
from fastapi.responses import JSONResponse
from fastapi.staticfiles import StaticFiles
from fastapi_offline import FastAPIOffline

import geom
from service import routes, scene_routes
from service.errors import item
from service.metrics import Metrics
from service.middleware import BodyLimit, RequestMetrics
from service.openapi import document
from service.pool import KernelPool
from service.settings import Settings

__all__ = ["app", "create_app"]


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the app: routes, middleware, error handlers, kernel processes."""
    settings = Settings.from_environment() if settings is None else settings
    metrics = Metrics()
    pool = KernelPool(
        settings.kernel_processes,
        settings.max_kernel_processes,
        on_restart=lambda reason: metrics.restarts.labels(reason).inc(),
    )

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        await anyio.to_thread.run_sync(pool.start)
        try:
            yield
        finally:
            pool.close()

    # Swagger UI and ReDoc from the installed fastapi-offline, not a CDN: /docs works
    # without the internet
    app = FastAPIOffline(
        title="geom",
        favicon_url="/favicon.ico",
        version=geom.__version__,
        summary="Polygon boolean operations on GeoJSON: union, intersection, difference, xor.",
        lifespan=lifespan,
    )
    app.state.settings = settings
    app.state.pool = pool
    app.state.metrics = metrics
    app.include_router(routes.router)
    app.include_router(scene_routes.router)
    app.mount("/static", StaticFiles(directory=routes.STATIC), name="static")
    _install_error_handlers(app)

    # add_middleware wraps: the last added is the outermost
    app.add_middleware(BodyLimit, limit=settings.max_body_bytes, on_error=metrics.error)
    app.add_middleware(GZipMiddleware, minimum_size=settings.gzip_min_bytes)
    if settings.cors_origins:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=list(settings.cors_origins),
            allow_methods=["GET", "POST"],
            allow_headers=["Content-Type", "Content-Encoding", "Accept"],
            max_age=600,
        )
    app.add_middleware(RequestMetrics, metrics=metrics)

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = document(
                app, [*routes.REQUEST_MODELS, *scene_routes.REQUEST_MODELS]
            )
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]
    return app


def _install_error_handlers(app: FastAPI) -> None:
    """A bug in the service itself is a 500 in the service's error shape, not plain text."""

    async def unexpected(request: Request, error: Exception) -> JSONResponse:
        msg = f"internal error in the service (a bug in geom): {type(error).__name__}: {error}"
        return JSONResponse({"detail": [item([], msg, "internal_error")]}, 500)

    app.add_exception_handler(Exception, unexpected)


app = create_app()
