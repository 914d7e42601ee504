"""``geom union|intersection|difference|xor A B`` and ``geom union_all FILES...``.

A and B are GeoJSON inputs; a FeatureCollection (or a stream of features) is
one shape, all its polygons together. The result is one Feature whose
geometry is the result MultiPolygon and whose properties are ``op``, ``area``,
``vertices`` and ``grid_unit`` (the Feature the HTTP service returns).

With ``--each``, the operation is applied to every feature of A on its own
(B still one shape), and the output is a layer with one result per feature of
A, in order, the feature's ``id`` and properties kept (a result may be empty).
For intersection and difference only the polygons of B whose bounds meet the
feature's take part.

::

    geom intersection parcels.geojson flood.geojson --each --ndjson
    geom union a.geojson - < b.geojson
    geom union_all parts/*.geojson --precision 6
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import click

import geom
from geom import layer
from geom.commands.common import (
    Inputs,
    bad_input,
    display_name,
    fail,
    geometry_options,
    one_object,
    output_option,
    progress_bar,
    relay_warnings,
    stream_options,
    write_features,
    write_layer,
)
from geom.errors import GeoJSONError, GeomError, InvalidGeometryError
from geom.io import to_geojson

__all__ = ["COMMANDS", "binary_command", "union_all_command"]

SUMMARIES = {
    "union": "The region covered by A or B.",
    "intersection": "The region covered by both A and B (alias: clip).",
    "difference": "The region covered by A but not B (alias: erase).",
    "xor": "The region covered by exactly one of A and B (alias: symmetric_difference).",
}


def binary_command(op: str) -> click.Command:
    """The command of one of the four operations."""

    @click.command(
        name=op,
        help=f"{SUMMARIES[op]}\n\nA and B are GeoJSON files, '-' for standard input; "
        "a FeatureCollection is one shape unless --each asks for one result per "
        "feature of A.",
    )
    @click.argument("a", metavar="A")
    @click.argument("b", metavar="B")
    @click.option(
        "--each", is_flag=True, help="One result per feature of A (a layer), properties kept."
    )
    @output_option
    @geometry_options
    @stream_options
    def command(
        a: str,
        b: str,
        each: bool,
        output: str,
        fill_rule: str | None,
        grid_size: float | None,
        precision: int | None,
        stream: str | None,
    ) -> None:
        if each:
            _each(op, a, b, output, fill_rule, grid_size, precision, stream)
        else:
            _single(op, [a, b], output, fill_rule, grid_size, precision, stream)

    return command


@click.command(name="union_all")
@click.argument("sources", metavar="FILES...", nargs=-1, required=True)
@output_option
@geometry_options
@stream_options
def union_all_command(
    sources: tuple[str, ...],
    output: str,
    fill_rule: str | None,
    grid_size: float | None,
    precision: int | None,
    stream: str | None,
) -> None:
    """The union of all FILES (each file one shape)."""
    _single("union_all", sources, output, fill_rule, grid_size, precision, stream)


def _single(
    op: str,
    sources: Sequence[str],
    output: str,
    fill_rule: str | None,
    grid_size: float | None,
    precision: int | None,
    stream: str | None,
) -> None:
    inputs = Inputs()
    objects = [one_object(inputs.records(source)) for source in sources]
    with relay_warnings():
        try:
            if op == "union_all":
                result = geom.union_all(objects, fill_rule=fill_rule, grid_size=grid_size)
            else:
                result = geom.boolean(
                    op, objects[0], objects[1], fill_rule=fill_rule, grid_size=grid_size
                )
        except (GeoJSONError, InvalidGeometryError) as error:
            fail(_name_input(error, sources), 2)
        except GeomError as error:
            fail(str(error), 1)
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
    write_features(output, [feature], stream, single=True)


def _name_input(error: GeoJSONError | InvalidGeometryError, sources: Sequence[str]) -> str:
    """The message prefixed with the file the operand came from."""
    operand = error.operand
    if operand is None or not 0 <= operand < len(sources):
        return str(error)
    return f"{display_name(sources[operand])}: {error}"


def _each(
    op: str,
    a: str,
    b: str,
    output: str,
    fill_rule: str | None,
    grid_size: float | None,
    precision: int | None,
    stream: str | None,
) -> None:
    inputs = Inputs()
    features = inputs.layer(a, fill_rule, grid_size)
    other = inputs.shape(b, fill_rule, grid_size, "b")
    with bad_input(display_name(a)), progress_bar(op) as step:
        results = layer.each(op, features, other, grid_size=grid_size, on_progress=step)
    write_layer(output, results, stream, precision)


COMMANDS: list[Any] = [*(binary_command(op) for op in SUMMARIES), union_all_command]
