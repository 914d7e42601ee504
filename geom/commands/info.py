"""``geom info IN``: what a GeoJSON file holds, as JSON.

::

    $ geom info parcels.geojson
    {
      "file": "parcels.geojson",
      "features": 3000,
      ...
    }

Members: ``features`` (and how many have a ``null`` geometry), ``dimension``,
``polygons``, ``holes`` and ``vertices`` as given in the file (a ring's
vertices not counting the position that repeats its first to close it, as
results and the viewer count them), ``bounds`` of those positions (``null``
when there are none), ``crs`` (the file's ``crs`` member, ``null`` for RFC
7946's WGS 84 longitude/latitude), ``area`` (the sum of the features' areas,
each feature read on its own with ``--fill-rule``; overlaps count twice) and
``area_units`` (the square of the coordinates' unit: ``square degrees`` for
longitude/latitude, else the square units of the ``crs``), ``properties``
(every property name, in order of first appearance), and validity: ``valid``,
``invalid_features`` and ``problems`` (see ``geom validate``).
"""

from __future__ import annotations

from typing import Any

import click
import numpy as np
import orjson
from numpy.typing import NDArray

from geom import formats, layer
from geom.commands.common import Inputs, Options, bad_input, display_name, shared_options, write
from geom.layer import Feature

__all__ = ["info"]


@click.command()
@click.argument("source", metavar="IN")
@shared_options(stream=False)
def info(source: str, options: Options) -> None:
    """Features, vertices, bounds, area and validity of IN, as JSON."""
    name = display_name(source)
    inputs = Inputs()
    features = inputs.layer(source, options)
    with bad_input(name):
        summary = {"file": name, **describe(features, inputs.crs)}
    write(options.output, orjson.dumps(summary, option=orjson.OPT_INDENT_2) + b"\n")


def describe(features: list[Feature], crs: Any = None) -> dict[str, Any]:
    """The members of ``geom info`` for a normalized layer whose ``crs`` member is ``crs``.

    Examples
    --------
    >>> from geom import layer
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]]}
    >>> features, _ = layer.normalized(layer.read_features([square]))
    >>> summary = describe(features)
    >>> summary["vertices"], summary["area"], summary["area_units"]
    (4, 4.0, 'square degrees')
    """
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
        vertices += open_vertices(coords, rings)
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
        "crs": crs,
        "area": sum(feature.region.area for feature in features),
        "area_units": area_units(crs, bounds),
        "properties": list(names),
        "valid": invalid == 0,
        "invalid_features": invalid,
        "problems": problems,
    }


def open_vertices(coords: NDArray[np.float64], ring_offsets: NDArray[np.int64]) -> int:
    """The vertices of rings as given, a last position equal to the first not counted.

    Examples
    --------
    >>> closed = np.array([[0, 0], [1, 0], [0, 1], [0, 0]], dtype=float)
    >>> open_vertices(closed, np.array([0, 4])), open_vertices(closed[:3], np.array([0, 3]))
    (3, 3)
    """
    starts, ends = ring_offsets[:-1], ring_offsets[1:]
    long_enough = ends - starts > 1
    first, last = coords[starts[long_enough]], coords[ends[long_enough] - 1]
    closing = int(np.all(first == last, axis=1).sum())
    return len(coords) - closing


def area_units(crs: Any, bounds: list[float] | None = None) -> str:
    """What an area is measured in: the square of the coordinates' unit.

    Without a ``crs`` member the coordinates are RFC 7946's longitude/latitude,
    unless their ``bounds`` (minimum x, y, ..., maximum x, y, ...) say otherwise.

    Examples
    --------
    >>> area_units(None, [13.3, 52.4, 13.4, 52.5])
    'square degrees'
    >>> area_units(None, [2600000.0, 1200000.0, 2600100.0, 1200100.0])
    'square units of the coordinates (no crs member, and not longitude/latitude)'
    >>> area_units({"type": "name", "properties": {"name": "EPSG:2056"}})
    'square units of EPSG:2056'
    """
    if crs is None and bounds is not None:
        half = len(bounds) // 2
        low, high = bounds[:2], bounds[half : half + 2]
        if min(low[0], -high[0]) < -180 or min(low[1], -high[1]) < -90:
            return "square units of the coordinates (no crs member, and not longitude/latitude)"
    if formats.is_wgs84(crs):
        return "square degrees"
    return f"square units of {formats.crs_name(crs) or 'the crs member'}"
