"""``geom dissolve IN [--by PROPERTY] [--agg [PROPERTY=]NAME ...]``: the union of a
layer's features.

Without ``--by``, one feature: the union of all features of IN. With ``--by``,
one feature per value of the property, sorted by value (features without it
form the group of ``null``, last), as ``GeoDataFrame.dissolve`` does. The other
properties are aggregated over each group: the first value that is not null
by default, or what ``--agg`` says, for all properties (``--agg sum``) or one
(``--agg pop=sum``); the names are those of :mod:`geom.aggregate` (``first``,
``sum``, ``mean``, ``min``, ``max``, ``count``, ``list``). A property that no
feature has is bad input, and so is an aggregation that does not apply (the sum
of a text).

::

    geom dissolve parcels.geojson --by zone --agg value=sum --agg year=min -o zones.geojson
"""

from __future__ import annotations

import click

from geom import layer
from geom.aggregate import AGGREGATIONS, Aggregation
from geom.commands.common import (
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
@click.option(
    "--agg",
    "aggregations",
    metavar="[PROPERTY=]NAME",
    multiple=True,
    help=f"Aggregate every property (NAME) or one (PROPERTY=NAME): {'|'.join(AGGREGATIONS)}."
    " Repeatable; default first.",
)
@shared_options()
def dissolve(source: str, by: str | None, aggregations: tuple[str, ...], options: Options) -> None:
    """The union of all features of IN, or of those with the same value of PROPERTY."""
    try:
        agg = Aggregation.parse(aggregations)
    except ValueError as error:
        raise click.BadParameter(str(error), param_hint="--agg") from None
    features = Inputs().layer(source, options)
    with bad_input(display_name(source)), progress_bar("dissolve") as step:
        results = layer.dissolve(
            features, by, agg=agg, grid_size=options.grid_size, on_progress=step
        )
    options.write_layer(results)
