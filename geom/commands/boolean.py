"""``geom union|intersection|difference|xor A B`` and ``geom union_all FILES...``.

A and B are GeoJSON inputs; a FeatureCollection (or a stream of features) is
one shape, all its polygons together; an SVG file (``.svg``) is the region its
paths and shapes fill, flattened to ``--tolerance``. The result is one Feature whose
geometry is the result MultiPolygon and whose properties are ``op``, ``area``,
``vertices`` and ``grid_unit`` (the Feature the HTTP service returns).

With ``--each``, the operation is applied to every feature of A on its own
(B still one shape), and the output is a layer with one result per feature of
A, in order, the feature's ``id`` and properties kept (a result may be empty).
For intersection and difference only the polygons of B whose bounds meet the
feature's take part.

::

    geom intersection parcels.geojson flood.geojson --each --ndjson
    geom union a.svg b.svg -o out.svg --tolerance 0.01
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
    Options,
    bad_input,
    display_name,
    fail,
    fail_input,
    one_object,
    progress_bar,
    relay_warnings,
    shared_options,
    write,
    write_features,
)
from geom.errors import GeoJSONError, GeomError, InvalidGeometryError, operand_position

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
    @click.option(
        "--tolerance",
        type=click.FloatRange(min=0, min_open=True),
        default=None,
        help="Largest distance from curves (SVG inputs) to their chords, in input units "
        f"(default {geom.curves.DEFAULT_TOLERANCE:g}).",
    )
    @shared_options()
    def command(a: str, b: str, each: bool, tolerance: float | None, options: Options) -> None:
        if each:
            _each(op, a, b, options)
        else:
            _single(op, [a, b], options, tolerance)

    return command


@click.command(name="union_all")
@click.argument("sources", metavar="FILES...", nargs=-1, required=True)
@shared_options()
def union_all_command(sources: tuple[str, ...], options: Options) -> None:
    """The union of all FILES (each file one shape)."""
    _single("union_all", sources, options)


def _single(
    op: str, sources: Sequence[str], options: Options, tolerance: float | None = None
) -> None:
    inputs = Inputs()
    fill_rule, grid_size = options.fill_rule, options.grid_size
    with relay_warnings():
        try:
            objects = [_operand(inputs, source, tolerance) for source in sources]
            if op == "union_all":
                result = geom.union_all(objects, fill_rule=fill_rule, grid_size=grid_size)
            else:
                result = geom.boolean(
                    op,
                    objects[0],
                    objects[1],
                    fill_rule=fill_rule,
                    grid_size=grid_size,
                    tolerance=tolerance,
                )
        except (GeoJSONError, InvalidGeometryError) as error:
            fail_input(error, _name_input(error, sources))
        except GeomError as error:
            fail(str(error), 1)
    if options.precision is not None:
        # The area and vertices written are those of the coordinates written.
        with relay_warnings():
            result = result.at_precision(options.precision)
    if options.output.lower().endswith(".svg"):
        write(options.output, geom.curves.svg_document(result).encode())
        return
    feature = layer.feature_geojson(
        layer.Feature(0, None, layer.result_properties(op, result), shape=result)
    )
    write_features(options.output, [feature], options.stream, single=True)


def _operand(inputs: Inputs, source: str, tolerance: float | None) -> Any:
    """One input: GeoJSON as one object, or an SVG file's filled region."""
    if source.lower().endswith(".svg"):
        data = inputs.read(source)
        with bad_input(display_name(source)):
            tol = geom.curves.DEFAULT_TOLERANCE if tolerance is None else tolerance
            return geom.curves.read_svg(data, tol)
    return one_object(inputs.records(source))


def _name_input(error: GeoJSONError | InvalidGeometryError, sources: Sequence[str]) -> str | None:
    """The file the error's operand came from."""
    position = operand_position(error.operand)
    if position is None or not 0 <= position < len(sources):
        return None
    return display_name(sources[position])


def _each(op: str, a: str, b: str, options: Options) -> None:
    inputs = Inputs()
    features = inputs.layer(a, options)
    other = inputs.shape(b, options, "b")
    with bad_input(display_name(a)), progress_bar(op) as step:
        results = layer.each(op, features, other, grid_size=options.grid_size, on_progress=step)
    options.write_layer(results)


COMMANDS: list[Any] = [*(binary_command(op) for op in SUMMARIES), union_all_command]
