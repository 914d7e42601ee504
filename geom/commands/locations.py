"""Where in a file something is, worded as every command words it.

A layer's messages name the file and the feature, then the polygon, ring and
vertex within that feature and the JSON path within it::

    parcels.geojson: feature 17, polygon 0, ring 1, vertex 3 (geometry.coordinates[1][3]): ...

The operations that read a whole file as one shape (``union``, ``union_all``,
...) get errors and dropped rings located in the shape (``operand a, polygon
2``, with the path ``features[17].geometry...``); :func:`feature_location`
turns that into the layer's wording, so that every command says it one way.
"""

from __future__ import annotations

from collections.abc import Sequence

from geom.errors import format_location

__all__ = ["feature_location"]

Path = Sequence[str | int]


def feature_location(
    polygon_paths: Sequence[Path],
    polygon: int | None,
    ring: int | None = None,
    vertex: int | None = None,
) -> str | None:
    """``feature N, polygon p, ring r, vertex v (geometry.coordinates[..])`` for a polygon
    of a shape read from a file, or None when the polygon's path is not known.

    ``polygon_paths`` are the JSON paths of the shape's polygons (its
    ``input_layout.polygon_paths``); ``polygon`` is an index among them. A file
    holding one Feature or a bare geometry is feature 0, as ``geom validate``
    counts.

    Examples
    --------
    >>> paths = [("features", 0, "geometry", "coordinates"),
    ...          ("features", 1, "geometry", "coordinates", 0),
    ...          ("features", 1, "geometry", "coordinates", 1)]
    >>> feature_location(paths, 2, 0, 3)
    'feature 1, polygon 1, ring 0, vertex 3 (geometry.coordinates[1][0][3])'
    >>> feature_location([("coordinates",)], 0, 1)
    'feature 0, polygon 0, ring 1 (coordinates[1])'
    >>> feature_location(paths, None) is None
    True
    """
    if polygon is None or not 0 <= polygon < len(polygon_paths):
        return None
    path = list(polygon_paths[polygon])
    feature, head = 0, 0
    if len(path) >= 2 and path[0] == "features" and isinstance(path[1], int):
        feature, head = path[1], 2
    first = next(
        index for index, other in enumerate(polygon_paths) if list(other[:head]) == path[:head]
    )
    inner = path[head:]
    if ring is not None:
        inner.append(ring)
        if vertex is not None:
            inner.append(vertex)
    return format_location(
        None, polygon - first, ring, vertex, path=inner, label=f"feature {feature}"
    )
