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

With ``--dask`` (``--scheduler``, ``--partitions``) the work runs on Dask; see
:mod:`geom.commands.on_dask`.

::

    geom dissolve parcels.geojson --by zone --agg value=sum --agg year=min -o zones.geojson
    geom dissolve big.ndjson --by zone --dask --partitions 16 --ndjson -o zones.ndjson
"""

from __future__ import annotations

import click

from geom import layer
from geom.aggregate import AGGREGATIONS, Aggregation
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
@on_dask.dask_options
@shared_options()
def dissolve(
    source: str,
    by: str | None,
    aggregations: tuple[str, ...],
    use_dask: bool,
    scheduler: str | None,
    partitions: int | None,
    options: Options,
) -> None:
    """The union of all features of IN, or of those with the same value of PROPERTY."""
    try:
        agg = Aggregation.parse(aggregations)
    except ValueError as error:
        raise click.BadParameter(str(error), param_hint="--agg") from None
    on_dask.check(options, scheduler, partitions, use_dask)
    if use_dask:
        options.write_layer(_on_dask(source, by, agg, scheduler, partitions))
        return
    inputs = Inputs()
    features = inputs.layer(source, options)
    with bad_input(display_name(source)), progress_bar("dissolve") as step:
        results = layer.dissolve(
            features, by, agg=agg, grid_size=options.grid_size, on_progress=step
        )
    options.write_layer(results, Crs.of(inputs))


def _on_dask(
    source: str, by: str | None, agg: Aggregation, scheduler: str | None, partitions: int | None
) -> list[layer.Feature]:
    dask_api = on_dask.modules()

    def build() -> object:
        lazy = on_dask.read(source)
        columns = [c for c in lazy.columns if c not in (by, lazy.geometry.name)]
        if by is not None and by not in lazy.columns:
            raise ValueError(f"no feature has the property {by!r}")
        spec = {c: agg.name_for(c) for c in columns}
        return dask_api.dissolve(
            lazy, by, spec, dropna=False, as_index=by is None, npartitions=partitions
        )

    with bad_input(display_name(source)):
        frame = on_dask.compute(build, scheduler)
    if by is None:
        frame = frame.reset_index(drop=True)
    return on_dask.features_of(frame)
