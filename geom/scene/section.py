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
from geom.scene.rings import offsets, ring_shape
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
    tested = [faces[i] for i in np.flatnonzero(~(by_sphere | by_box)).tolist()]
    stats.faces_tested = len(tested)
    segments, coplanar = _segments(tested, point, normal)
    polylines = _join(sorted(segments))
    return Section(frame, polylines, _polygons(polylines, frame), coplanar, stats)


def _segments(
    faces: Sequence[Face], point: NDArray[np.float64], normal: NDArray[np.float64]
) -> tuple[set[tuple[Point, Point]], list[Face]]:
    """The section segments of every face (vectorized over all their edges), each
    with its ends in order, and the faces lying in the plane."""
    if not faces:
        return set(), []
    layouts = [face.shape.input_layout for face in faces]
    lengths = np.array([len(layout.coords) for layout in layouts])
    coords = np.concatenate([layout.coords for layout in layouts])
    starts = offsets(lengths)
    signed = (coords - point) @ normal
    flat = np.maximum.reduceat(np.abs(signed), starts[:-1]) == 0
    coplanar = [face for face, lies in zip(faces, flat.tolist(), strict=True) if lies]
    ring_starts = offsets(np.concatenate([np.diff(layout.ring_offsets) for layout in layouts]))
    following = np.arange(1, len(coords) + 1)
    nonempty = ring_starts[1:] > ring_starts[:-1]
    following[ring_starts[1:][nonempty] - 1] = ring_starts[:-1][nonempty]
    above = signed >= 0
    crossing = np.flatnonzero(above != above[following])
    # each edge with its ends in lexicographic order, so neighbours compute one point
    first, second = crossing, following[crossing]
    a, b = coords[first], coords[second]
    swap = (b[:, 0] < a[:, 0]) | (
        (b[:, 0] == a[:, 0]) & ((b[:, 1] < a[:, 1]) | ((b[:, 1] == a[:, 1]) & (b[:, 2] < a[:, 2])))
    )
    low = np.where(swap[:, None], b, a)
    high = np.where(swap[:, None], a, b)
    s_low = np.where(swap, signed[second], signed[first])
    s_high = np.where(swap, signed[first], signed[second])
    with np.errstate(divide="ignore", invalid="ignore"):
        at = low + (s_low / (s_low - s_high))[:, None] * (high - low)
    at = np.where((s_low == 0)[:, None], low, np.where((s_high == 0)[:, None], high, at))
    # pair the crossings of each face along the line its plane meets the cutting plane
    face_of = np.repeat(np.arange(len(faces)), lengths)[crossing]
    lines = np.cross(np.array([face.plane.normal for face in faces]), normal)
    along = np.einsum("ij,ij->i", at, lines[face_of])
    order = np.lexsort((along, face_of))
    pairs = at[order].reshape(-1, 2, 3).tolist()
    segments: set[tuple[Point, Point]] = set()
    for start_point, end_point in pairs:
        u, v = tuple(start_point), tuple(end_point)
        if u != v:
            segments.add((u, v) if u < v else (v, u))
    return segments, coplanar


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
    rings = ring_shape(loops, fill_rule="evenodd", frame=frame)
    return geom.union_all([rings], on_degenerate="ignore")
