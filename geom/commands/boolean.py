"""``geom union|intersection|difference|xor A B`` and ``geom union_all FILES...``.

A and B are GeoJSON inputs; a FeatureCollection (or a stream of features) is
one shape, all its polygons together; an SVG file (``.svg``) is the region its
paths and shapes fill, flattened to ``--tolerance``. The result is one Feature whose
geometry is the result MultiPolygon and whose properties are ``op``, ``area``,
``vertices`` and ``grid_unit`` (the Feature the HTTP service returns).

With ``--each``, the operation is applied to every feature of A on its own
(B still one shape), and the output is a layer with one result per feature of
A, in order, the feature's ``id`` and properties kept; features whose result is
empty are left out, as geopandas' overlay leaves them out, unless ``--keep-empty``.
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
    Crs,
    Inputs,
    Options,
    WholeFile,
    bad_input,
    compute,
    display_name,
    progress_bar,
    relay_warnings,
    shared_options,
    write,
    write_features,
)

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
        help=f"{SUMMARIES[op]}\n\nA and B are GeoJSON files (or, with geom[formats], "
        "Shapefile, GeoPackage, FlatGeobuf or GeoParquet), '-' for standard input; "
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
    @click.option(
        "--chords",
        type=click.Choice(geom.curves.CHORDS),
        default="on_curve",
        show_default=True,
        help="Where the chords of curves (SVG inputs) go: vertices on the curves, or "
        "'balanced', moved off them within the tolerance so that the area errors cancel.",
    )
    @click.option(
        "--keep-empty",
        is_flag=True,
        help="With --each, keep the features whose result is empty (dropped by default, "
        "as geopandas' overlay drops them).",
    )
    @shared_options()
    def command(
        a: str,
        b: str,
        each: bool,
        tolerance: float | None,
        chords: str,
        keep_empty: bool,
        options: Options,
    ) -> None:
        if keep_empty and not each:
            raise click.UsageError("--keep-empty applies to --each only")
        if each:
            _each(op, a, b, keep_empty, options)
        else:
            _single(op, [a, b], options, tolerance, chords)

    return command


@click.command(name="union_all")
@click.argument("sources", metavar="FILES...", nargs=-1, required=True)
@shared_options()
def union_all_command(sources: tuple[str, ...], options: Options) -> None:
    """The union of all FILES (each file one shape)."""
    _single("union_all", sources, options)


def _single(
    op: str,
    sources: Sequence[str],
    options: Options,
    tolerance: float | None = None,
    chords: str = "on_curve",
) -> None:
    inputs = Inputs()
    files = [WholeFile(s, [] if _is_svg(s) else inputs.records(s)) for s in sources]
    objects = [_operand(inputs, whole, tolerance) for whole in files]
    fill_rule, grid_size = options.fill_rule, options.grid_size
    if op == "union_all":
        outcome = compute(
            files,
            options,
            lambda: geom.union_all_outcome(objects, fill_rule=fill_rule, grid_size=grid_size),
        )
    else:
        outcome = compute(
            files,
            options,
            lambda: geom.boolean_outcome(
                op,
                objects[0],
                objects[1],
                fill_rule=fill_rule,
                grid_size=grid_size,
                tolerance=tolerance,
                chords=chords,
            ),
        )
    result = outcome.shape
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
    write_features(options.output, [feature], options.stream, single=True, crs=Crs.of(inputs))


def _is_svg(source: str) -> bool:
    return source.lower().endswith(".svg")


def _operand(inputs: Inputs, whole: WholeFile, tolerance: float | None) -> Any:
    """One input: GeoJSON as one object, or an SVG file's filled region."""
    if _is_svg(whole.source):
        data = inputs.read(whole.source)
        with bad_input(whole.name):
            tol = geom.curves.DEFAULT_TOLERANCE if tolerance is None else tolerance
            return geom.curves.read_svg(data, tol)
    return whole.object


def _each(op: str, a: str, b: str, keep_empty: bool, options: Options) -> None:
    inputs = Inputs()
    features = inputs.layer(a, options)
    other = inputs.normalized_shape(b, options)
    with bad_input(display_name(a)), progress_bar(op) as step:
        results = layer.each(op, features, other, grid_size=options.grid_size, on_progress=step)
    if not keep_empty:
        results = [feature for feature in results if not feature.region.is_empty]
    options.write_layer(results, Crs.of(inputs))


COMMANDS: list[Any] = [*(binary_command(op) for op in SUMMARIES), union_all_command]
