"""The container's HEALTHCHECK: ``GET /healthz`` on the port ``geom serve`` listens on.

The port is the one the server was started with: ``--port N`` (or ``--port=N``)
among the arguments of the container's command (``/proc/1/cmdline``: tini, then
``geom serve ...``), else ``GEOM_PORT``, else 8000, as ``geom serve`` itself
decides. Exit status 0 when the service answers 200, 1 otherwise (what Docker
reads).

>>> port_of(["tini", "--", "geom", "serve", "--port", "9000"], {"GEOM_PORT": "8000"})
9000
>>> port_of(["tini", "--", "geom", "serve", "--port=9001", "--workers", "2"], {})
9001
>>> port_of(["tini", "--", "geom", "serve"], {"GEOM_PORT": "8080"}), port_of([], {})
(8080, 8000)
"""

from __future__ import annotations

import os
import sys
import urllib.request
from collections.abc import Mapping, Sequence

DEFAULT_PORT = 8000


def port_of(argv: Sequence[str], environ: Mapping[str, str]) -> int:
    """The port ``geom serve`` listens on, given its command line and environment."""
    port: str | None = None
    for position, word in enumerate(argv):
        if word == "--port" and position + 1 < len(argv):
            port = argv[position + 1]
        elif word.startswith("--port="):
            port = word.split("=", 1)[1]
    if port is None:
        port = environ.get("GEOM_PORT")
    return int(port) if port else DEFAULT_PORT


def command_line(path: str = "/proc/1/cmdline") -> list[str]:
    """The arguments of the container's first process."""
    with open(path, "rb") as file:
        return [part.decode() for part in file.read().split(b"\0") if part]


def main() -> int:
    """Check ``/healthz``: 0 when it answers 200."""
    port = port_of(command_line(), os.environ)
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=4) as answer:
            return 0 if answer.status == 200 else 1
    except OSError:
        return 1


if __name__ == "__main__":
    sys.exit(main())
