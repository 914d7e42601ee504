"""Sections: where a scene's faces meet a cutting plane, as polylines and polygons.

For each face that the plane can meet (its bounding sphere, then its box, straddle
the plane), every edge of its rings *as given* is tested against the plane by the
signs of its ends' signed distances ``s``: a vertex counts as above when ``s >= 0``
(the half-open rule, so that a vertex on the plane is counted once, by the edges
that really cross, and a face merely touching the plane from above gives nothing).
The crossing of an edge is ``lo + s_lo / (s_lo - s_hi) (hi - lo)`` with its ends in
lexicographic order, and a vertex on the plane is the vertex itself, so the faces
sharing an edge compute the very same point and the segments join exactly. Along
the line where the face's plane meets the cutting plane, the crossings, sorted, pair
into segments inside the face (even-odd: the rings as given are read as a valid
polygon with holes). An edge lying in the cutting plane is drawn by the face below
it.

The segments are joined at equal end points into polylines; a point where more
than two segments meet ends the polylines there. Closed polylines, read with the
even-odd rule on the cutting plane, are the section's polygons (a valid Shape,
geom's normal form of those rings): the floor plan of a model, or the contour of
a terrain at one height. Faces lying in the cutting plane are reported apart
(``coplanar``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import geom
from geom.core import Shape
from geom.plane import Frame
from geom.scene.bounds import FaceBounds
from geom.scene.faces import Face
from geom.scene.stats import SceneStats

__all__ = ["Polyline", "Section", "cutting_plane", "section_faces"]

Point = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class Polyline:
    """A chain of section segments.

    Attributes
    ----------
    points : ndarray, shape (k, 3)
        The vertices in order; a closed polyline does not repeat its first.
    closed : bool

    Examples
    --------
    >>> Polyline(np.array([[0.0, 0, 0], [3, 4, 0]]), False).length
    5.0
    """

    points: NDArray[np.float64]
    closed: bool

    @property
    def length(self) -> float:
        """The sum of its segments' lengths."""
        points = np.vstack([self.points, self.points[:1]]) if self.closed else self.points
        return float(np.sqrt((np.diff(points, axis=0) ** 2).sum(axis=1)).sum())

    def to_geojson(self) -> dict[str, Any]:
        """A GeoJSON LineString Z (closed ones repeat their first point)."""
        points = np.vstack([self.points, self.points[:1]]) if self.closed else self.points
        return {"type": "LineString", "coordinates": points.tolist()}


@dataclass(frozen=True, slots=True)
class Section:
    """Where a scene meets a cutting plane.

    Attributes
    ----------
    frame : geom.plane.Frame
        The cutting plane.
    polylines : list of Polyline
    polygons : geom.Shape
        The closed polylines as polygons on the cutting plane (even-odd), valid.
    coplanar : list of Face
        The faces lying in the cutting plane.
    stats : SceneStats
    """

    frame: Frame
    polylines: list[Polyline]
    polygons: Shape
    coplanar: list[Face] = field(default_factory=list)
    stats: SceneStats = field(default_factory=lambda: SceneStats("section"))

    @property
    def length(self) -> float:
        """The total length of the polylines."""
        return math.fsum(line.length for line in self.polylines)

    def to_geojson(self) -> dict[str, Any]:
        """A FeatureCollection: each polyline (``closed`` in its properties), then the
        polygons as one MultiPolygon Z feature."""
        features: list[dict[str, Any]] = [
            {
                "type": "Feature",
                "properties": {"closed": line.closed, "length": line.length},
                "geometry": line.to_geojson(),
            }
            for line in self.polylines
        ]
        if not self.polygons.is_empty:
            features.append(
                {
                    "type": "Feature",
                    "properties": {"area": self.polygons.area},
                    "geometry": self.polygons.to_geojson(),
                }
            )
        return {"type": "FeatureCollection", "features": features}


def cutting_plane(plane: Any) -> Frame:
    """The frame of a cutting plane given as ``(point, normal)``, a
    :class:`geom.plane.Frame`, or text ``"x=3"``, ``"y=-1.5"``, ``"z=0"``.

    Examples
    --------
    >>> cutting_plane("z=3").origin.tolist()
    [0.0, 0.0, 3.0]
    >>> cutting_plane(((0, 0, 0), (0, 2, 0))).normal.tolist()
    [0.0, 1.0, 0.0]
    """
    if isinstance(plane, Frame):
        return plane
    if isinstance(plane, str):
        axis, _, value = plane.replace(" ", "").partition("=")
        if axis not in ("x", "y", "z") or not value:
            raise ValueError(f"a cutting plane as text is 'x=..', 'y=..' or 'z=..', got {plane!r}")
        k = "xyz".index(axis)
        normal = np.zeros(3)
        normal[k] = 1.0
        return Frame.from_plane(normal, normal * float(value))
    try:
        point, normal = plane
    except (TypeError, ValueError):
        raise ValueError(f"a cutting plane is (point, normal), got {plane!r}") from None
    return Frame.from_plane(_vector(normal, "normal"), _vector(point, "point"))


def _vector(value: ArrayLike, name: str) -> NDArray[np.float64]:
    array = np.asarray(value, dtype=np.float64).reshape(-1)
    if array.shape != (3,) or not np.isfinite(array).all():
        raise ValueError(f"the plane's {name} must be 3 finite numbers, got {value!r}")
    return array


def section_faces(faces: Sequence[Face], bounds: FaceBounds, frame: Frame) -> Section:
    """The section of ``faces`` by the plane of ``frame``.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> wall = {"type": "Polygon", "coordinates": [[[0, 0, 0], [4, 0, 0], [4, 0, 2], [0, 0, 2]]]}
    >>> scene = Scene([wall])
    >>> cut = section_faces(scene.faces, FaceBounds.of(scene.faces), cutting_plane("z=1"))
    >>> cut.polylines[0].points.tolist(), cut.length
    ([[0.0, 0.0, 1.0], [4.0, 0.0, 1.0]], 4.0)
    """
    stats = SceneStats("section", faces=len(faces))
    point, normal = frame.origin, frame.normal
    by_sphere = bounds.plane_misses_sphere(point, normal)
    by_box = ~by_sphere & bounds.plane_misses_box(point, normal)
    stats.faces_skipped_by_sphere = int(by_sphere.sum())
    stats.faces_skipped_by_box = int(by_box.sum())
    segments: set[tuple[Point, Point]] = set()
    coplanar: list[Face] = []
    for i in np.flatnonzero(~(by_sphere | by_box)).tolist():
        stats.faces_tested += 1
        face = faces[i]
        layout = face.shape.input_layout
        signed = (layout.coords - point) @ normal
        if not signed.any():
            coplanar.append(face)
            continue
        direction = np.cross(face.plane.normal, normal)
        for start, end in _face_segments(layout.coords, layout.ring_offsets, signed, direction):
            if start != end:
                segments.add((start, end) if start < end else (end, start))
    polylines = _join(sorted(segments))
    return Section(frame, polylines, _polygons(polylines, frame), coplanar, stats)


def _face_segments(
    coords: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    signed: NDArray[np.float64],
    direction: NDArray[np.float64],
) -> list[tuple[Point, Point]]:
    crossings: list[Point] = []
    bounds = ring_offsets.tolist()
    for r in range(len(bounds) - 1):
        start, stop = bounds[r], bounds[r + 1]
        if stop - start < 2:
            continue
        ring = coords[start:stop]
        s = signed[start:stop]
        if np.array_equal(ring[0], ring[-1]):
            ring, s = ring[:-1], s[:-1]
        above = s >= 0
        following = np.roll(np.arange(len(ring)), -1)
        for i in np.flatnonzero(above != above[following]).tolist():
            j = int(following[i])
            crossings.append(_crossing(ring[i], float(s[i]), ring[j], float(s[j])))
    crossings.sort(key=lambda p: float(np.dot(p, direction)))
    return [(crossings[k], crossings[k + 1]) for k in range(0, len(crossings) - 1, 2)]


def _crossing(p: NDArray[np.float64], sp: float, q: NDArray[np.float64], sq: float) -> Point:
    """The crossing of edge ``p q`` with the plane, the same from either direction."""
    if tuple(q.tolist()) < tuple(p.tolist()):
        p, sp, q, sq = q, sq, p, sp
    if sp == 0:
        x = p
    elif sq == 0:
        x = q
    else:
        x = p + (sp / (sp - sq)) * (q - p)
    return (float(x[0]), float(x[1]), float(x[2]))


def _join(segments: Sequence[tuple[Point, Point]]) -> list[Polyline]:
    """Chains of segments meeting end to end; closed loops marked closed."""
    ends: dict[Point, list[int]] = {}
    for k, (a, b) in enumerate(segments):
        ends.setdefault(a, []).append(k)
        ends.setdefault(b, []).append(k)
    used = [False] * len(segments)

    def walk(start: Point, first: int) -> tuple[list[Point], bool]:
        chain = [start]
        at, k = start, first
        while True:
            used[k] = True
            a, b = segments[k]
            at = b if a == at else a
            if at == start:
                return chain, True
            chain.append(at)
            following = [m for m in ends[at] if not used[m]]
            if len(ends[at]) != 2 or not following:
                return chain, False
            k = following[0]

    lines: list[Polyline] = []
    for point in sorted(ends, key=lambda p: len(ends[p]) == 2):  # chain ends first
        for k in ends[point]:
            if not used[k]:
                chain, closed = walk(point, k)
                lines.append(Polyline(np.array(chain, dtype=np.float64), closed))
    return lines


def _polygons(polylines: Sequence[Polyline], frame: Frame) -> Shape:
    loops = [line.points for line in polylines if line.closed and len(line.points) >= 3]
    if not loops:
        return geom.union_all([])
    offsets = np.zeros(len(loops) + 1, dtype=np.int64)
    np.cumsum([len(loop) for loop in loops], out=offsets[1:])
    rings = Shape(np.concatenate(loops), offsets, [0, len(loops)], fill_rule="evenodd", frame=frame)
    return geom.union_all([rings], on_degenerate="ignore")
