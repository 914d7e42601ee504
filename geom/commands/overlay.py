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
Pairs whose bounds are disjoint are skipped through a spatial index.

::

    geom overlay parcels.geojson flood.geojson --how intersection --ndjson
"""

from __future__ import annotations

import click

import geom
from geom import layer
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
@shared_options()
def overlay(left: str, right: str, how: str, suffixes: tuple[str, str], options: Options) -> None:
    """Overlay the features of LEFT and RIGHT, as geopandas.overlay does."""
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
