"""Faces seen by a camera: projected onto its screen, and with hidden parts removed.

:func:`project_faces` maps each face through the camera (:class:`geom.frames.Camera`):
its rings, in the eye's coordinates, are clipped to what lies beyond the screen
(depth at least the screen's distance; Sutherland and Hodgman's re-entrant clip
against one plane, ring by ring, which clips a polygon with holes correctly under
geom's polygon structure), then projected centrally onto the screen. Each face's
screen polygon is geom's normal form of those rings, a valid Shape; a face seen
edge-on has none and is left out.

:func:`visible_faces` removes hidden parts with geom's own 2D booleans, not by
painting in order: for every pair of faces whose screen boxes meet, the overlap of
their screen polygons is computed, and each connected part of it is assigned to the
face behind there, decided by the depths of the two faces' planes along the sight
line through an interior point of that part. A face's visible part is its screen
polygon minus the union of the parts where it is behind. For faces that do not cut
through each other the order is the same all over a connected overlap (else their
depths would be equal somewhere, and they would meet), so the answer is exact up to
the kernel's grid; faces that do cut through each other are ordered by that one
point per overlap part.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

import geom
from geom.core import Shape
from geom.frames import Camera
from geom.index import BoxIndex
from geom.scene.faces import Face
from geom.scene.rings import offsets, ring_shape
from geom.scene.stats import SceneStats

__all__ = ["ProjectedFace", "interior_point", "project_faces", "visible_faces"]


@dataclass(frozen=True, slots=True)
class ProjectedFace:
    """A face on the screen.

    Attributes
    ----------
    face : Face
    polygon : geom.Shape
        Its screen polygon (2D, valid): the whole face for :func:`project_faces`,
        the visible part for :func:`visible_faces`.
    depth : float
        The least depth of its vertices beyond the screen (for drawing order only).
    facing_camera : bool
        Whether the camera sees the side its normal points to.
    """

    face: Face
    polygon: Shape
    depth: float
    facing_camera: bool


def project_faces(faces: Sequence[Face], camera: Camera) -> tuple[list[ProjectedFace], SceneStats]:
    """Every face's screen polygon (see the module docs).

    Examples
    --------
    >>> from geom.scene import Scene
    >>> from geom.frames import Camera
    >>> ring = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
    >>> scene = Scene([{"type": "Polygon", "coordinates": [ring]}])
    >>> camera = Camera.looking_at((0, 0, 10), (0, 0, 0), up=(0, 1, 0), distance=5)
    >>> seen, _ = project_faces(scene.faces, camera)
    >>> seen[0].polygon.area, seen[0].depth, seen[0].facing_camera
    (1.0, 10.0, True)
    """
    stats = SceneStats("project", faces=len(faces))
    out: list[ProjectedFace] = []
    for face in faces:
        layout = face.shape.input_layout
        eye = camera.view(layout.coords)
        rings: list[NDArray[np.float64]] = []
        bounds = layout.ring_offsets.tolist()
        counts: list[int] = []
        starts = layout.polygon_offsets.tolist()
        for p in range(len(starts) - 1):
            kept = 0
            for r in range(starts[p], starts[p + 1]):
                clipped = _clip_beyond(eye[bounds[r] : bounds[r + 1]], camera.distance)
                if len(clipped) >= 3:
                    rings.append(clipped)
                    kept += 1
            counts.append(kept)
        if not rings:
            continue
        depth = np.concatenate([-ring[:, 2] for ring in rings])
        screen = [camera.distance * ring[:, :2] / -ring[:, 2:3] for ring in rings]
        ring_offsets = offsets([len(ring) for ring in screen])
        given = Shape(np.concatenate(screen), ring_offsets, offsets(counts))
        polygon = geom.union_all([given], on_degenerate="ignore")
        stats.kernel_calls += 1
        if polygon.is_empty:
            continue
        sight = camera.world.vectors_to_world(face.normal[None, :])[0] @ camera.eye.basis[2]
        out.append(ProjectedFace(face, polygon, float(depth.min()), bool(sight > 0)))
    stats.faces_tested = len(out)
    return out, stats


def _clip_beyond(ring: NDArray[np.float64], near: float) -> NDArray[np.float64]:
    """The part of a ring (eye coordinates) with depth ``-z >= near``."""
    if len(ring) and np.array_equal(ring[0], ring[-1]):
        ring = ring[:-1]
    inside = -ring[:, 2] >= near
    if inside.all():
        return ring
    out: list[NDArray[np.float64]] = []
    for i in range(len(ring)):
        j = (i + 1) % len(ring)
        if inside[i]:
            out.append(ring[i])
        if inside[i] != inside[j]:
            di, dj = -ring[i, 2] - near, -ring[j, 2] - near
            point = ring[i] + (di / (di - dj)) * (ring[j] - ring[i])
            point[2] = -near  # on the clip plane exactly
            out.append(point)
    return np.array(out) if out else np.zeros((0, 3))


def interior_point(
    polygon: NDArray[np.float64], holes: Sequence[NDArray[np.float64]]
) -> NDArray[np.float64] | None:
    """A point strictly inside a valid polygon with holes: on the horizontal line
    midway across the widest gap between vertex heights, the middle of the widest
    stretch inside; None for a sliver too thin for floats to have a point inside
    (its heights adjacent doubles), which hides nothing.

    Examples
    --------
    >>> square = np.array([[0.0, 0], [4, 0], [4, 4], [0, 4]])
    >>> hole = np.array([[1.0, 1], [1, 3], [2, 3], [2, 1]])
    >>> interior_point(square, [hole]).tolist()
    [3.0, 2.0]
    """
    rings = [polygon, *holes]
    heights = np.unique(np.concatenate([ring[:, 1] for ring in rings]))
    if len(heights) < 2:
        return None
    gaps = np.diff(heights)
    k = int(np.argmax(gaps))
    y = (heights[k] + heights[k + 1]) / 2
    if not heights[k] < y < heights[k + 1]:
        return None
    crossings: list[float] = []
    for ring in rings:
        start, end = ring, np.roll(ring, -1, axis=0)
        straddle = (start[:, 1] > y) != (end[:, 1] > y)
        s, e = start[straddle], end[straddle]
        crossings.extend(
            (s[:, 0] + (y - s[:, 1]) * (e[:, 0] - s[:, 0]) / (e[:, 1] - s[:, 1])).tolist()
        )
    xs = sorted(crossings)
    widths = [xs[i + 1] - xs[i] for i in range(0, len(xs) - 1, 2)]
    if not widths:
        return None
    i = 2 * int(np.argmax(widths))
    return np.array([(xs[i] + xs[i + 1]) / 2, y])


def _depth_along(face: Face, camera: Camera, screen: NDArray[np.float64]) -> float:
    """The depth of the face's plane along the sight line through a screen point."""
    frame = face.plane.frame
    normal = camera.world.vectors_to_world(frame.normal[None, :])[0] @ camera.eye.basis.T
    point = camera.view(frame.origin[None, :])[0]
    sight = np.array([screen[0], screen[1], -camera.distance])
    rate = float(normal @ sight)
    if rate == 0:
        return float("inf")
    return float(normal @ point) / rate * camera.distance


def visible_faces(
    projected: Sequence[ProjectedFace], camera: Camera, stats: SceneStats
) -> list[ProjectedFace]:
    """The visible part of each projected face (see the module docs), nearest first.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> from geom.frames import Camera
    >>> def square(side, z):
    ...     ring = [[-side, -side, z], [side, -side, z], [side, side, z], [-side, side, z]]
    ...     return {"type": "Polygon", "coordinates": [ring]}
    >>> camera = Camera.looking_at((0, 0, 10), (0, 0, 0), up=(0, 1, 0), distance=5)
    >>> scene = Scene([square(2, 0), square(0.5, 5)])
    >>> seen, stats = project_faces(scene.faces, camera)
    >>> [(p.face.id, p.polygon.area) for p in visible_faces(seen, camera, stats)]
    [(1, 1.0), (0, 3.0)]
    """
    if not projected:
        return []
    boxes = np.array([p.polygon.bounds for p in projected])
    index = BoxIndex(boxes)
    hidden: list[list[Shape]] = [[] for _ in projected]
    tested = 0
    for i, first in enumerate(projected):
        for j in index.query(boxes[i]).tolist():
            if j <= i:
                continue
            tested += 1
            second = projected[j]
            overlap = geom.intersection(first.polygon, second.polygon)
            stats.kernel_calls += 1
            for part in overlap.polygons:
                inside = interior_point(part[0], part[1:])
                if inside is None:
                    continue
                behind = (
                    i
                    if _depth_along(first.face, camera, inside)
                    > _depth_along(second.face, camera, inside)
                    else j
                )
                hidden[behind].append(ring_shape(part))
    count = len(projected)
    stats.pairs_tested += tested
    stats.pairs_skipped += count * (count - 1) // 2 - tested
    out: list[ProjectedFace] = []
    for seen, covered in zip(projected, hidden, strict=True):
        polygon = seen.polygon
        if covered:
            polygon = geom.difference(polygon, geom.union_all(covered))
            stats.kernel_calls += 2
        if not polygon.is_empty:
            out.append(ProjectedFace(seen.face, polygon, seen.depth, seen.facing_camera))
    out.sort(key=lambda p: p.depth)
    return out
