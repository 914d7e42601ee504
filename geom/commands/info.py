"""``geom info IN``: what a GeoJSON file holds, as JSON.

::

    $ geom info parcels.geojson
    {
      "file": "parcels.geojson",
      "features": 3000,
      ...
    }

Members: ``features`` (and how many have a ``null`` geometry), ``dimension``,
``polygons``, ``holes`` and ``vertices`` as given in the file (closing
positions included), ``bounds`` of those positions (``null`` when there are
none), ``area`` (the sum of the features' areas, each feature read on its own
with ``--fill-rule``; overlaps count twice), ``properties`` (every property
name, in order of first appearance), and validity: ``valid``,
``invalid_features`` and ``problems`` (see ``geom validate``).
"""

from __future__ import annotations

from typing import Any

import click
import numpy as np
import orjson

from geom import layer
from geom.commands.common import Inputs, Options, bad_input, display_name, shared_options, write
from geom.layer import Feature

__all__ = ["info"]


@click.command()
@click.argument("source", metavar="IN")
@shared_options(stream=False)
def info(source: str, options: Options) -> None:
    """Features, vertices, bounds, area and validity of IN, as JSON."""
    name = display_name(source)
    features = Inputs().layer(source, options)
    with bad_input(name):
        summary = {"file": name, **describe(features)}
    write(options.output, orjson.dumps(summary, option=orjson.OPT_INDENT_2) + b"\n")


def describe(features: list[Feature]) -> dict[str, Any]:
    """The members of ``geom info`` for a normalized layer."""
    present = [f for f in features if f.source is not None]
    polygons = holes = vertices = 0
    dimension = 3 if present and all(f.source.dimension == 3 for f in present if f.source) else 2
    low = np.full(dimension, np.inf)
    high = np.full(dimension, -np.inf)
    problems = invalid = 0
    names: dict[str, None] = {}
    for feature in features:
        names.update(dict.fromkeys(feature.properties or ()))
        if feature.source is None:
            continue
        given = feature.source.input_layout  # the rings as given
        coords, rings, parts = given.coords, given.ring_offsets, given.polygon_offsets
        polygons += len(parts) - 1
        holes += len(rings) - len(parts)
        vertices += len(coords)
        if len(coords):
            low = np.minimum(low, coords[:, :dimension].min(axis=0))
            high = np.maximum(high, coords[:, :dimension].max(axis=0))
        found = len(layer.problems(feature))
        problems += found
        invalid += bool(found)
    bounds = [*low.tolist(), *high.tolist()] if vertices else None
    return {
        "features": len(features),
        "null_geometries": len(features) - len(present),
        "dimension": dimension,
        "polygons": polygons,
        "holes": holes,
        "vertices": vertices,
        "bounds": bounds,
        "area": sum(feature.region.area for feature in features),
        "properties": list(names),
        "valid": invalid == 0,
        "invalid_features": invalid,
        "problems": problems,
    }
