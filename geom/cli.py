"""The ``geom`` command line: polygon booleans on GeoJSON files, scriptable.

::

    geom intersection a.geojson b.geojson -o out.geojson
    geom union a.geojson - < b.geojson                  # '-' reads stdin
    geom difference parcels.geojson flood.geojson --each --ndjson
    geom union_all parts/*.geojson --precision 6
    geom dissolve parcels.geojson --by zone
    geom overlay parcels.geojson flood.geojson --how identity --seq
    geom validate parcels.geojson [--fix]
    geom info parcels.geojson
    geom render a.geojson b.geojson out.geojson -o picture.svg
    geom serve --port 8000

Each command is a module of :mod:`geom.commands` (Fiona ``fio`` style), with
the shared options ``-o/--output``, ``--fill-rule``, ``--grid-size``,
``--precision N``, and ``--seq`` (RFC 8142 text sequence) or ``--ndjson``
for the features written. Inputs may be a GeoJSON text, a text sequence or
newline-delimited GeoJSON, or with ``geom[formats]`` a Shapefile, GeoPackage,
FlatGeobuf or GeoParquet file (told by the suffix, also for ``-o``); outputs
have RFC 7946 winding, keep 3D coordinates and the input's ``crs`` member.
Long layer work shows a progress bar when standard error is a terminal. The
benchmark is not a command: it needs the peers it compares with
and lives in the source tree (``python -m benchmarks.run``).

Aliases: ``clip`` = intersection, ``erase`` = difference,
``symmetric_difference`` = xor.

Exit status: 0 on success; 2 for bad input (unreadable file, invalid GeoJSON
or geometry, bad option; ``validate``: invalid features), with one line on
standard error naming the file and feature; 1 for any other failure.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Sequence

import click

import geom
from geom.commands import COMMANDS
from geom.commands.common import ERROR_FORMATS
from geom.commands.common import fail as _fail

__all__ = ["cli", "main"]

_ALIASES = {"clip": "intersection", "erase": "difference", **geom.ALIASES}


class _Group(click.Group):
    """A group that resolves the command aliases."""

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        return super().get_command(ctx, _ALIASES.get(cmd_name, cmd_name))

    def resolve_command(
        self, ctx: click.Context, args: list[str]
    ) -> tuple[str | None, click.Command | None, list[str]]:
        _, command, rest = super().resolve_command(ctx, args)
        return (command.name if command else None), command, rest


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(geom.__version__, prog_name="geom")
@click.option(
    "--error-format",
    type=click.Choice(ERROR_FORMATS),
    default="text",
    show_default=True,
    envvar="GEOM_ERROR_FORMAT",
    help="Bad-input errors as a line of text, or as JSON with their fields "
    "(kind, operand, polygon, ring, vertex, path).",
)
def cli(error_format: str) -> None:
    """Polygon boolean operations on GeoJSON files."""


for _command in COMMANDS:
    cli.add_command(_command)


@cli.command()
@click.option(
    "--host", default="127.0.0.1", show_default=True, envvar="GEOM_HOST", help="Address to bind."
)
@click.option(
    "--port", type=click.IntRange(0, 65535), default=8000, show_default=True, envvar="GEOM_PORT"
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    envvar="GEOM_WORKERS",
    help="Server processes (each with its own kernel processes).",
)
def serve(host: str, port: int, workers: int) -> None:
    """Run the HTTP service (FastAPI app service.main:app under uvicorn).

    Limits and options come from GEOM_* environment variables (see
    docs/service.md); options default to GEOM_HOST, GEOM_PORT and GEOM_WORKERS.
    """
    try:  # the service is the extra geom[service]: only this command needs it
        import uvicorn

        from service.pool import default_processes
        from service.settings import Settings
    except ImportError as error:
        _fail(
            f"geom serve needs the service extra ({error.name or error} is missing): "
            "pip install 'geom[service]'",
            1,
        )
    try:
        Settings.from_environment()  # a bad GEOM_* value fails here, not per request
    except ValueError as error:
        _fail(str(error), 2)
    if workers > 1 and "GEOM_KERNEL_PROCESSES" not in os.environ:
        # the CPUs are shared by the server processes
        os.environ["GEOM_KERNEL_PROCESSES"] = str(max(1, default_processes() // workers))
    with contextlib.ExitStack() as stack:
        if workers > 1 and not os.environ.get("PROMETHEUS_MULTIPROC_DIR"):
            # /metrics sums over the server processes (prometheus_client multiprocess mode)
            directory = stack.enter_context(tempfile.TemporaryDirectory(prefix="geom-metrics-"))
            os.environ["PROMETHEUS_MULTIPROC_DIR"] = directory
        uvicorn.run("service.main:app", host=host, port=port, workers=workers)


def main(argv: Sequence[str] | None = None) -> None:
    """Entry point of the ``geom`` script."""
    try:
        cli.main(args=list(argv) if argv is not None else None, prog_name="geom")
    except SystemExit:
        raise
    except Exception as error:  # one line, never a traceback
        _fail(f"{type(error).__name__}: {error}", 1)


if __name__ == "__main__":  # pragma: no cover
    main()
