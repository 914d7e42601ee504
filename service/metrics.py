"""Prometheus metrics of the service (``GET /metrics``, text exposition format).

=====================================  =======================================================
metric                                 labels
=====================================  =======================================================
``geom_http_requests_total``           ``route``, ``method``, ``status``
``geom_http_request_duration_seconds`` ``route`` (histogram, from first byte in to last out)
``geom_vertices_processed_total``      ``direction``: ``input`` (operands of computed
                                       results) or ``output`` (result vertices)
``geom_errors_total``                  ``route``, ``type`` (the error body's ``type``;
                                       ``invalid_request`` for pydantic's)
``geom_timeouts_total``                ``route``: operations stopped at the time limit
``geom_kernel_restarts_total``         ``reason``: ``timeout`` (killed) or ``crash``
``geom_batch_items_total``             ``status``: the HTTP status each item alone would have
=====================================  =======================================================

``route`` is the route's path (``/v1/boolean``), ``/static`` for static files and
``other`` for anything unknown, so that the label set stays small.

Several server processes (``geom serve --workers N``) share their counts through
prometheus_client's multiprocess mode: ``geom serve`` points
``PROMETHEUS_MULTIPROC_DIR`` at a fresh directory, and every process then reports
the sum over all of them.
"""

from __future__ import annotations

import os

from prometheus_client import (
    CollectorRegistry,
    Counter,
    Histogram,
    disable_created_metrics,
    generate_latest,
    multiprocess,
)
from prometheus_client import exposition as _exposition

__all__ = ["CONTENT_TYPE", "ERROR_TYPES", "ROUTES", "Metrics", "route_label"]

CONTENT_TYPE = _exposition.CONTENT_TYPE_LATEST

ROUTES = frozenset(
    {
        "/",
        "/v1/boolean",
        "/v1/union_all",
        "/v1/batch",
        "/v1/scene/boolean",
        "/v1/scene/merge",
        "/healthz",
        "/readyz",
        "/metrics",
        "/docs",
        "/docs/oauth2-redirect",
        "/redoc",
        "/openapi.json",
    }
)

# No "*_created" series: they double the output and nothing here reads them.
disable_created_metrics()  # type: ignore[no-untyped-call]

# The error types of service.errors; anything else is a request validation error.
ERROR_TYPES = frozenset(
    {
        "invalid_geojson",
        "invalid_geometry",
        "body_too_large",
        "too_many_vertices",
        "too_many_items",
        "unsupported_encoding",
        "bad_encoding",
        "timeout",
        "overloaded",
        "unavailable",
        "kernel_error",
        "internal_error",
    }
)

# Small requests take about a millisecond, 10^4-vertex ones some; the time limit 10 s.
_BUCKETS = (0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0)


def route_label(path: str) -> str:
    """The ``route`` label of a request path."""
    if path in ROUTES:
        return path
    if path.startswith("/static/"):
        return "/static"
    return "other"


class Metrics:
    """The service's metrics, in a registry of their own (one per app)."""

    def __init__(self) -> None:
        self.registry = CollectorRegistry(auto_describe=True)
        registry = self.registry
        self.requests = Counter(
            "geom_http_requests",
            "HTTP requests by route, method and status.",
            ["route", "method", "status"],
            registry=registry,
        )
        self.latency = Histogram(
            "geom_http_request_duration_seconds",
            "Time from the request's arrival to the end of its response.",
            ["route"],
            buckets=_BUCKETS,
            registry=registry,
        )
        self.vertices = Counter(
            "geom_vertices_processed",
            "Vertices of operands computed on (input) and of results (output).",
            ["direction"],
            registry=registry,
        )
        self.errors = Counter(
            "geom_errors",
            "Error responses (and failed batch items) by route and error type.",
            ["route", "type"],
            registry=registry,
        )
        self.timeouts = Counter(
            "geom_timeouts",
            "Operations stopped because they reached the time limit.",
            ["route"],
            registry=registry,
        )
        self.restarts = Counter(
            "geom_kernel_restarts",
            "Kernel worker processes replaced, by reason.",
            ["reason"],
            registry=registry,
        )
        self.batch_items = Counter(
            "geom_batch_items",
            "Batch items by the status each would have had alone.",
            ["status"],
            registry=registry,
        )

    def error(self, route: str, kind: str) -> None:
        """Count an error response (or a failed batch item) of type ``kind``.

        pydantic's many validation types (``missing``, ``literal_error``...) are
        counted together as ``invalid_request``.
        """
        if kind not in ERROR_TYPES:
            kind = "invalid_request"
        self.errors.labels(route, kind).inc()
        if kind == "timeout":
            self.timeouts.labels(route).inc()

    def computed(self, vertices: int, result_vertices: int) -> None:
        self.vertices.labels("input").inc(vertices)
        self.vertices.labels("output").inc(result_vertices)

    def exposition(self) -> bytes:
        """The text format; the sum over all server processes in multiprocess mode."""
        if os.environ.get("PROMETHEUS_MULTIPROC_DIR"):
            registry = CollectorRegistry()
            multiprocess.MultiProcessCollector(registry)  # type: ignore[no-untyped-call]
            return generate_latest(registry)
        return generate_latest(self.registry)
