"""``geom overlay LEFT RIGHT --how HOW``: two layers, feature by feature.

The semantics of ``geopandas.overlay`` (see :func:`geom.layer.overlay`):

``intersection``
    every non-empty intersection of a LEFT feature with a RIGHT one, with the
    properties of both;
``union``
    those pieces, plus the part of each feature of either side that the other
    side does not cover (properties of its side, nulls for the other);
``identity``
    the intersection pieces plus each LEFT feature minus the RIGHT layer;
``difference``
    each LEFT feature minus the RIGHT layer, LEFT properties only;
``xor`` (or ``symmetric_difference``)
    the parts of each side that the other does not cover.

Property names used by both layers get ``--suffixes`` (``_1`` and ``_2``).
Pairs whose bounds are disjoint are skipped through a spatial index. With
``--dask`` (``--scheduler``, ``--partitions``) the work runs on Dask; see
:mod:`geom.commands.on_dask`.

::

    geom overlay parcels.geojson flood.geojson --how intersection --ndjson
    geom overlay big.ndjson flood.geojson --how identity --dask --partitions 16 --ndjson
"""

from __future__ import annotations

import click

import geom
from geom import layer
from geom.commands import on_dask
from geom.commands.common import (
    Crs,
    Inputs,
    Options,
    bad_input,
    display_name,
    progress_bar,
    shared_options,
)

__all__ = ["overlay"]


@click.command()
@click.argument("left", metavar="LEFT")
@click.argument("right", metavar="RIGHT")
@click.option(
    "--how",
    type=click.Choice([*layer.OVERLAY_HOWS, *geom.ALIASES]),
    default="intersection",
    show_default=True,
    help="Which pieces to keep.",
)
@click.option(
    "--suffixes",
    nargs=2,
    default=("_1", "_2"),
    show_default=True,
    metavar="LEFT RIGHT",
    help="Appended to property names both layers use.",
)
@on_dask.dask_options
@shared_options()
def overlay(
    left: str,
    right: str,
    how: str,
    suffixes: tuple[str, str],
    use_dask: bool,
    scheduler: str | None,
    partitions: int | None,
    options: Options,
) -> None:
    """Overlay the features of LEFT and RIGHT, as geopandas.overlay does."""
    on_dask.check(options, scheduler, partitions, use_dask)
    if use_dask:
        if suffixes != ("_1", "_2"):
            raise click.UsageError("--dask uses geopandas' suffixes _1 and _2")
        options.write_layer(_on_dask(left, right, how, scheduler, partitions))
        return
    inputs = Inputs()
    left_features = inputs.layer(left, options)
    right_features = inputs.layer(right, options)
    names = (display_name(left), display_name(right))
    with bad_input(), progress_bar(f"overlay {how}") as step:
        results = layer.overlay(
            left_features,
            right_features,
            how,
            suffixes=suffixes,
            grid_size=options.grid_size,
            names=names,
            on_progress=step,
        )
    options.write_layer(results, Crs.of(inputs))


def _on_dask(
    left: str, right: str, how: str, scheduler: str | None, partitions: int | None
) -> list[layer.Feature]:
    dask_api = on_dask.modules()

    def build() -> object:
        a, b = on_dask.read(left), on_dask.read(right)
        return dask_api.overlay(a, b, how=how, npartitions=partitions)

    with bad_input():
        frame = on_dask.compute(build, scheduler)
    return on_dask.features_of(frame)
