"""Service limits and options, read from ``GEOM_*`` environment variables.

=============================  =============  ================================================
variable                       default        meaning
=============================  =============  ================================================
``GEOM_MAX_BODY_BYTES``        ``16777216``   largest request body, in bytes, before and
                                              after gzip decoding (413 above it, refused
                                              before parsing)
``GEOM_MAX_VERTICES``          ``1000000``    most input vertices in one request, all
                                              operands (and batch items) together (413)
``GEOM_MAX_BATCH_ITEMS``       ``1000``       most items in one ``/v1/batch`` request (422)
``GEOM_TIMEOUT_SECONDS``       ``10``         time limit of one operation (504; the work
                                              is stopped)
``GEOM_BATCH_TIMEOUT_SECONDS`` ``60``         time limit of a whole batch; items not done
                                              by then are reported as 504 errors
``GEOM_KERNEL_PROCESSES``      CPUs           kernel worker processes kept ready per server
                                              process; ``0`` computes in the request thread
                                              (no isolation: the time limit is not enforced)
``GEOM_MAX_KERNEL_PROCESSES``  2 x the above   most kernel worker processes at once per
                               (at least +2)  server process (more start when the ready
                                              ones are all busy on slow tasks)
``GEOM_CORS_ORIGINS``          (none)         comma-separated origins allowed by CORS, or
                                              ``*``; empty disables CORS
``GEOM_GZIP_MIN_BYTES``        ``1024``       responses at least this large are gzipped
                                              when the client accepts gzip
=============================  =============  ================================================
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, fields

from service.pool import default_processes

__all__ = ["Settings"]


def _positive_int(name: str, text: str, *, allow_zero: bool = False) -> int:
    try:
        value = int(text)
    except ValueError:
        raise ValueError(f"{name} must be an integer, got {text!r}") from None
    if value < 0 or (value == 0 and not allow_zero):
        raise ValueError(f"{name} must be {'>= 0' if allow_zero else '> 0'}, got {value}")
    return value


def _positive_float(name: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{name} must be a number, got {text!r}") from None
    if not (value > 0 and math.isfinite(value)):
        raise ValueError(f"{name} must be a positive number, got {text!r}")
    return value


@dataclass(frozen=True)
class Settings:
    """The service's configuration (see the module docstring for the variables)."""

    max_body_bytes: int = 16 * 1024 * 1024
    max_vertices: int = 1_000_000
    max_batch_items: int = 1000
    timeout_seconds: float = 10.0
    batch_timeout_seconds: float = 60.0
    kernel_processes: int = field(default_factory=default_processes)
    max_kernel_processes: int | None = None
    cors_origins: tuple[str, ...] = ()
    gzip_min_bytes: int = 1024

    @classmethod
    def from_environment(cls, environ: Mapping[str, str] | None = None) -> Settings:
        """Settings from ``GEOM_*`` variables; unset ones keep their defaults.

        Raises ``ValueError`` naming the variable when a value is not usable, so
        that a misconfigured server fails at start rather than on a request.
        """
        env = os.environ if environ is None else environ
        values: dict[str, object] = {}
        for item in fields(cls):
            name = "GEOM_" + item.name.upper()
            text = env.get(name)
            if text is None or text.strip() == "":
                continue
            text = text.strip()
            if item.name == "cors_origins":
                values[item.name] = tuple(o.strip() for o in text.split(",") if o.strip())
            elif item.name in ("timeout_seconds", "batch_timeout_seconds"):
                values[item.name] = _positive_float(name, text)
            else:
                allow_zero = item.name in ("kernel_processes", "gzip_min_bytes")
                values[item.name] = _positive_int(name, text, allow_zero=allow_zero)
        return cls(**values)  # type: ignore[arg-type]
