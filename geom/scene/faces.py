"""Faces: planar 3D polygons with holes, each with an id and properties.

:func:`read_faces` turns what a :class:`~geom.scene.Scene` is given into
:class:`FaceRings` (the rings of one face as given, in the flat layout):

* a GeoJSON ``Polygon`` (Z) is one face; a ``MultiPolygon`` (Z) or a
  ``GeometryCollection`` is one face per polygon (a building exported as one
  MultiPolygon Z is its walls and roof);
* a ``Feature`` gives its faces its ``id`` (else its position) and its
  ``properties``; a ``FeatureCollection`` is its features;
* a :class:`geom.Shape` is one face (a 3D Shape is coplanar already);
* a :class:`Face` is read back as it is.

2D positions are read at ``z = 0`` (a floor plan). A face split from a polygon list
of several polygons gets the id ``"<id>.<k>"``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geom.core import Shape
from geom.errors import GeoJSONError
from geom.io import parse_geojson, to_geojson
from geom.plane import Frame
from geom.scene.planes import ScenePlane

__all__ = ["Face", "FaceId", "FaceRings", "read_faces"]

FaceId = str | int
"""A face's id: a Feature's ``id``, or the position of what it was read from."""


@dataclass(frozen=True, slots=True, eq=False)
class FaceRings:
    """One face's rings as given: flat 3D coordinates and offsets.

    Attributes
    ----------
    id : str or int
    properties : mapping
    coords : ndarray, shape (n, 3)
    ring_offsets, polygon_offsets : ndarray of int64
    fitted : geom.plane.Frame or None
        The plane the rings were already found on (for a face of a scene), so that
        grouping them again need not fit and check them again.
    """

    id: FaceId
    properties: Mapping[str, Any]
    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    fitted: Frame | None = None

    def rings(self) -> list[NDArray[np.float64]]:
        """Every ring's vertices, shape (k, 3) each."""
        bounds = self.ring_offsets.tolist()
        return [self.coords[bounds[r] : bounds[r + 1]] for r in range(len(bounds) - 1)]


@dataclass(frozen=True, slots=True, eq=False)
class Face:
    """A planar polygon (with holes) of a scene, on one of its planes.

    Attributes
    ----------
    id : str or int
    shape : geom.Shape
        The face's region, a 3D Shape on ``plane.frame``: a kernel result for faces
        an operation computed, the rings as given for faces read (whose ``area``,
        ``polygons`` and :meth:`to_feature` are of geom's valid normal form).
    plane : ScenePlane
    facing : {1, -1}
        ``1`` when the face's own normal (right-hand rule on its shells) is the
        plane's normal, ``-1`` when it is the opposite.
    properties : mapping

    Examples
    --------
    >>> from geom.scene import Scene
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0, 1], [0, 1, 1], [1, 1, 1], [1, 0, 1]]]}
    >>> face = Scene([square]).faces[0]
    >>> face.area, face.facing, face.normal.tolist()
    (1.0, -1, [0.0, 0.0, -1.0])
    """

    id: FaceId
    shape: Shape
    plane: ScenePlane
    facing: int
    properties: Mapping[str, Any]

    @property
    def area(self) -> float:
        """The area of the face's region."""
        return self.shape.area

    @property
    def normal(self) -> NDArray[np.float64]:
        """The face's own unit normal: ``facing`` times the plane's."""
        return np.asarray(self.plane.normal * self.facing + 0.0, dtype=np.float64)

    @property
    def bounds(self) -> tuple[float, float, float, float, float, float]:
        """``(minx, miny, minz, maxx, maxy, maxz)`` of the rings as given."""
        coords = self.shape.input_layout.coords
        low, high = coords.min(axis=0), coords.max(axis=0)
        return (*(float(x) for x in low), *(float(x) for x in high))  # type: ignore[return-value]

    @property
    def polygons(self) -> list[list[NDArray[np.float64]]]:
        """The face's valid polygons in 3D, shells counter-clockwise seen from the tip
        of :attr:`normal` (holes clockwise)."""
        polygons = self.shape.polygons
        if self.facing == 1:
            return polygons
        return [[ring[::-1] for ring in polygon] for polygon in polygons]

    def rings(self) -> FaceRings:
        """The rings as given (what the face was read from)."""
        layout = self.shape.input_layout
        return FaceRings(
            self.id,
            self.properties,
            layout.coords,
            layout.ring_offsets,
            layout.polygon_offsets,
            self.plane.oriented(self.facing),
        )

    def to_feature(self, precision: int | None = None) -> dict[str, Any]:
        """The face as a GeoJSON Feature: a MultiPolygon Z of its valid polygons
        (oriented by :attr:`polygons`), its id, and its properties with the plane.

        Examples
        --------
        >>> from geom.scene import Scene
        >>> square = {"type": "Polygon", "coordinates": [[[0, 0, 1], [1, 0, 1], [1, 1, 1]]]}
        >>> feature = Scene([square]).faces[0].to_feature()
        >>> feature["geometry"]["coordinates"][0][0][:2], feature["properties"]["plane"]
        ([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]], {'index': 0, 'normal': [0.0, 0.0, 1.0], 'offset': 1.0})
        """
        shape = self.shape
        coords, rings, polygons = shape.coords, shape.ring_offsets, shape.polygon_offsets
        if self.facing == -1:
            coords = _reversed_rings(coords, rings)
        geometry = to_geojson(coords, rings, polygons, precision=precision)
        properties = {**self.properties, "plane": self.plane.to_json(), "facing": self.facing}
        return {"type": "Feature", "id": self.id, "properties": properties, "geometry": geometry}


def _reversed_rings(coords: NDArray[np.float64], ring_offsets: NDArray[np.int64]) -> Any:
    """Every ring's vertices in reverse order, the flat layout kept."""
    bounds = ring_offsets.tolist()
    parts = [coords[bounds[r] : bounds[r + 1]][::-1] for r in range(len(bounds) - 1)]
    return np.concatenate(parts) if parts else coords


def read_faces(items: Iterable[Any]) -> Iterator[FaceRings]:
    """The faces of every item (see the module docs), in order.

    A face without an id of its own is named by its record's position: the
    position among the items, a FeatureCollection counting as its features.

    Examples
    --------
    >>> square = [[0, 0, 0], [1, 0, 0], [1, 1, 0]]
    >>> two = {"type": "Feature", "id": "roof", "properties": {"color": "red"},
    ...        "geometry": {"type": "MultiPolygon", "coordinates": [[square], [square]]}}
    >>> [(f.id, dict(f.properties), len(f.coords)) for f in read_faces([two])]
    [('roof.0', {'color': 'red'}, 3), ('roof.1', {'color': 'red'}, 3)]
    """
    for position, record in enumerate(_records(items)):
        yield from _faces_of(record, position)


def _records(items: Iterable[Any]) -> Iterator[Any]:
    for item in items:
        if isinstance(item, Mapping) and item.get("type") == "FeatureCollection":
            features = item.get("features")
            if not isinstance(features, list):
                raise GeoJSONError("a FeatureCollection needs a list of features", path=[])
            yield from features
        else:
            yield item


def _faces_of(item: Any, position: int) -> Iterator[FaceRings]:
    if isinstance(item, Face):
        yield item.rings()
        return
    if isinstance(item, Shape):
        layout = item.input_layout
        yield _face(position, {}, layout.coords, layout.ring_offsets, layout.polygon_offsets)
        return
    identity: FaceId = position
    properties: Mapping[str, Any] = {}
    geometry = item
    if isinstance(item, Mapping) and item.get("type") == "Feature":
        identity = item.get("id", position)
        properties = item.get("properties") or {}
        geometry = item.get("geometry")
        if geometry is None:
            return
    layout = parse_geojson(geometry, label=f"face {identity}")
    count = len(layout.polygon_offsets) - 1
    for k in range(count):
        start, stop = int(layout.polygon_offsets[k]), int(layout.polygon_offsets[k + 1])
        rings = layout.ring_offsets[start : stop + 1]
        coords = layout.coords[int(rings[0]) : int(rings[-1])]
        name: FaceId = f"{identity}.{k}" if count > 1 else identity
        yield _face(name, properties, coords, rings - rings[0], np.array([0, stop - start]))


def _face(
    identity: FaceId,
    properties: Mapping[str, Any],
    coords: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    polygon_offsets: NDArray[np.int64],
) -> FaceRings:
    points = np.asarray(coords, dtype=np.float64)
    if points.ndim == 2 and points.shape[1] == 2:
        points = np.column_stack([points, np.zeros(len(points))])
    return FaceRings(
        identity,
        dict(properties),
        points.reshape(-1, 3),
        np.asarray(ring_offsets, dtype=np.int64),
        np.asarray(polygon_offsets, dtype=np.int64),
    )
