"""``geom dissolve IN [--by PROPERTY]``: the union of a layer's features.

Without ``--by``, one feature: the union of all features of IN. With ``--by``,
one feature per value of the property, in the order the values first appear,
with the property as its only one (features without it form the group of
``null``). A property that no feature has is bad input.

::

    geom dissolve parcels.geojson --by zone -o zones.geojson
"""

from __future__ import annotations

import click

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

__all__ = ["dissolve"]


@click.command()
@click.argument("source", metavar="IN")
@click.option("--by", metavar="PROPERTY", default=None, help="Dissolve per value of this property.")
@shared_options()
def dissolve(source: str, by: str | None, options: Options) -> None:
    """The union of all features of IN, or of those with the same value of PROPERTY."""
    inputs = Inputs()
    features = inputs.layer(source, options)
    with bad_input(display_name(source)), progress_bar("dissolve") as step:
        results = layer.dissolve(features, by, grid_size=options.grid_size, on_progress=step)
    options.write_layer(results, Crs.of(inputs))
