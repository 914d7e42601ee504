"""A column of shapely geometries read at once, for :func:`geom.union_all`.

``geom.union_all(frame.geometry)`` hands over a column of shapely Polygons and
MultiPolygons. Read one by one, each costs a ``shapely.to_ragged_array`` call and a
Shape of its own, about a millisecond of Python per feature, which on a layer of 10^4
features was twenty times the kernel's work. Read here, the whole column is one
``to_ragged_array`` call and one operand holding every feature's polygons: the union of
all operands' polygons is what ``union_all`` computes anyway (the kernel makes them the
parts of one operand), so the answer is the same, coordinate for coordinate.

Only a column the fast reading cannot get wrong is read here: every element a
non-empty 2D shapely Polygon or MultiPolygon (empty ones are skipped: they add
nothing), every coordinate finite. Anything else (GeoJSON, Shapes, None, 3D, a
non-finite coordinate) returns ``None`` and takes the general path, which names the
operand an error or a degenerate ring belongs to.

Examples
--------
>>> import shapely
>>> from shapely.geometry import box
>>> column = shapely_column(np.array([box(0, 0, 1, 1), box(1, 0, 2, 1)]))
>>> column.ring_offsets.tolist(), column.polygon_offsets.tolist()
([0, 5, 10], [0, 1, 2])
>>> shapely_column([box(0, 0, 1, 1), {"type": "Polygon", "coordinates": []}]) is None
True
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from geom.core.layout import Operand

__all__ = ["shapely_column"]

_POLYGONAL = (3, 6)  # shapely's type ids of Polygon and MultiPolygon


def shapely_column(shapes: Any) -> Operand | None:
    """Every polygon of a column of shapely geometries as one operand (rings as shapely
    stores them, closed), or ``None`` when the column is not one the fast reading takes
    (see the module docs).
    """
    shapely = sys.modules.get("shapely")
    if shapely is None:  # nothing can be a shapely geometry
        return None
    values = getattr(shapes, "values", shapes)  # a GeoSeries: its GeometryArray
    if isinstance(values, list | tuple):
        if not values or not all(isinstance(v, shapely.Geometry) for v in values):
            return None
        values = np.asarray(values, dtype=object)
    elif type(values).__name__ == "GeometryArray":
        values = np.asarray(values, dtype=object)
    if not isinstance(values, np.ndarray) or values.dtype != object or values.ndim != 1:
        return None
    if not len(values) or not all(isinstance(v, shapely.Geometry) for v in values.tolist()):
        return None
    kinds = shapely.get_type_id(values)
    if not np.isin(kinds, _POLYGONAL).all() or shapely.has_z(values).any():
        return None
    values = values[~shapely.is_empty(values)]
    if not len(values):
        return None
    _, coords, offsets = shapely.to_ragged_array(values)
    if not np.isfinite(coords).all():
        return None
    return Operand(
        np.ascontiguousarray(coords, dtype=np.float64),
        np.asarray(offsets[0], dtype=np.int64),
        np.asarray(offsets[1], dtype=np.int64),
    )
