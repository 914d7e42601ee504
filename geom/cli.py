"""The ``geom`` command line.

::

    geom intersection a.geojson b.geojson -o out.geojson
    geom union a.geojson - < b.geojson          # '-' reads stdin
    geom union_all parts/*.geojson --precision 6
    geom serve --port 8000

Each operation reads two GeoJSON files (``union_all``: any number; ``-`` is
standard input, for at most one of them) and writes one GeoJSON Feature whose
geometry is the result MultiPolygon and whose properties are ``op``,
``area``, ``vertices`` and ``grid_unit`` — the same Feature the HTTP service
returns. Output goes to ``-o FILE`` or standard output.

Aliases: ``clip`` = intersection, ``erase`` = difference,
``symmetric_difference`` = xor, ``dissolve`` = union_all.

Exit status: 0 on success; 2 for bad input (unreadable file, invalid GeoJSON
or geometry, bad option), with one line on standard error; 1 for any other
failure.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
import warnings
from collections.abc import Callable, Sequence
from typing import Any, NoReturn, TypeVar

import click

import geom
from geom.errors import GeoJSONError, GeomError, InvalidGeometryError
from geom.io import dumps, to_geojson

__all__ = ["cli", "main"]

F = TypeVar("F", bound=Callable[..., Any])

_ALIASES = {
    "clip": "intersection",
    "erase": "difference",
    "symmetric_difference": "xor",
    "dissolve": "union_all",
}


class _Group(click.Group):
    """A group that resolves the command aliases."""

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        return super().get_command(ctx, _ALIASES.get(cmd_name, cmd_name))

    def resolve_command(
        self, ctx: click.Context, args: list[str]
    ) -> tuple[str | None, click.Command | None, list[str]]:
        _, command, rest = super().resolve_command(ctx, args)
        return (command.name if command else None), command, rest


def _fail(message: str, code: int) -> NoReturn:
    click.echo(f"geom: error: {' '.join(message.split())}", err=True)
    sys.exit(code)


def _read(source: str, stdin_used: list[bool]) -> bytes:
    if source == "-":
        if stdin_used[0]:
            _fail("only one input can be '-' (standard input)", 2)
        stdin_used[0] = True
        return sys.stdin.buffer.read()
    try:
        with open(source, "rb") as file:
            return file.read()
    except OSError as error:
        _fail(f"cannot read {source}: {error.strerror or error}", 2)


def _write(target: str, data: bytes) -> None:
    if target == "-":
        stream = sys.stdout.buffer
        stream.write(data)
        stream.flush()
        return
    try:
        with open(target, "wb") as file:
            file.write(data)
    except OSError as error:
        _fail(f"cannot write {target}: {error.strerror or error}", 1)


def _shared_options(function: F) -> F:
    """Options common to every operation (Fiona ``fio`` style)."""
    options = [
        click.option(
            "-o",
            "--output",
            default="-",
            metavar="FILE",
            help="Write the result here ('-' = standard output, the default).",
        ),
        click.option(
            "--fill-rule",
            type=click.Choice(geom.FILL_RULES),
            default=None,
            help="Read the inputs' rings with this fill rule (default: polygon structure).",
        ),
        click.option(
            "--grid-size",
            type=click.FloatRange(min=0, min_open=True),
            default=None,
            help="Spacing of the integer grid (default: fitted to the inputs).",
        ),
        click.option(
            "--precision",
            type=click.IntRange(min=0, max=17),
            default=None,
            help="Round output coordinates to this many decimals.",
        ),
    ]
    for option in reversed(options):
        function = option(function)
    return function


def _run(
    op: str,
    sources: Sequence[str],
    output: str,
    fill_rule: str | None,
    grid_size: float | None,
    precision: int | None,
) -> None:
    stdin_used = [False]
    texts = [_read(source, stdin_used) for source in sources]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", geom.DegenerateGeometryWarning)
        try:
            if op == "union_all":
                result = geom.union_all(texts, fill_rule=fill_rule, grid_size=grid_size)
            else:
                result = geom.boolean(
                    op, texts[0], texts[1], fill_rule=fill_rule, grid_size=grid_size
                )
        except (GeoJSONError, InvalidGeometryError) as error:
            _fail(_name_input(error, sources, op), 2)
        except GeomError as error:
            _fail(str(error), 1)
    for warning in caught:
        click.echo(f"geom: warning: {warning.message}", err=True)
    geometry = to_geojson(
        result.coords, result.ring_offsets, result.polygon_offsets, precision=precision, arrays=True
    )
    feature = {
        "type": "Feature",
        "geometry": geometry,
        "properties": {
            "op": op,
            "area": result.area,
            "vertices": result.vertex_count,
            "grid_unit": result.grid_unit,
        },
    }
    _write(output, dumps(feature) + b"\n")


def _name_input(error: GeoJSONError | InvalidGeometryError, sources: Sequence[str], op: str) -> str:
    """Prefix the message with the file the operand came from."""
    operand = error.operand
    if operand is None or not 0 <= operand < len(sources):
        return str(error)
    source = sources[operand]
    name = "<stdin>" if source == "-" else source
    return f"{name}: {error}"


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(geom.__version__, prog_name="geom")
def cli() -> None:
    """Polygon boolean operations on GeoJSON files."""


def _binary_command(op: str, summary: str) -> None:
    @cli.command(name=op, help=f"{summary}\n\nA and B are GeoJSON files, '-' for standard input.")
    @click.argument("a", metavar="A")
    @click.argument("b", metavar="B")
    @_shared_options
    def command(
        a: str,
        b: str,
        output: str,
        fill_rule: str | None,
        grid_size: float | None,
        precision: int | None,
    ) -> None:
        _run(op, [a, b], output, fill_rule, grid_size, precision)


_binary_command("union", "The region covered by A or B.")
_binary_command("intersection", "The region covered by both A and B (alias: clip).")
_binary_command("difference", "The region covered by A but not B (alias: erase).")
_binary_command(
    "xor", "The region covered by exactly one of A and B (alias: symmetric_difference)."
)


@cli.command(name="union_all")
@click.argument("sources", metavar="FILES...", nargs=-1, required=True)
@_shared_options
def union_all_command(
    sources: tuple[str, ...],
    output: str,
    fill_rule: str | None,
    grid_size: float | None,
    precision: int | None,
) -> None:
    """The union of all FILES in one pass (alias: dissolve)."""
    _run("union_all", sources, output, fill_rule, grid_size, precision)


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
    import uvicorn  # only this command needs it

    from service.pool import default_processes
    from service.settings import Settings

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
