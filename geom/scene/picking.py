"""Picking: the first face a ray hits.

Faces whose bounding sphere the ray misses are skipped, then those whose box it
misses (both vectorized over the scene, grown by a little slack so that a skip is
certain); the rest are tested in full: the ray meets the face's plane at
``t = -h / (n . d)`` (``h`` the origin's signed distance from it, no hit when the
ray is parallel to it), and that point, in the plane's frame, is inside the face's
valid polygons by the even-odd crossing count (a point on an edge counts either
way). The hit with the least ``t >= 0`` wins; on a tie, the face listed first.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from geom.scene.bounds import FaceBounds
from geom.scene.faces import Face
from geom.scene.stats import SceneStats

__all__ = ["Hit", "contains_point", "pick_face"]


@dataclass(frozen=True, slots=True)
class Hit:
    """The first face a ray meets.

    Attributes
    ----------
    face : Face
    point : ndarray, shape (3,)
    distance : float
        From the ray's origin to ``point``.
    parameter : float
        ``t`` with ``point = origin + t direction``.
    """

    face: Face
    point: NDArray[np.float64]
    distance: float
    parameter: float


def contains_point(face: Face, uv: NDArray[np.float64]) -> bool:
    """Whether plane coordinates ``uv`` (in ``face.plane.frame``) are in the face.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]]]}
    >>> face = Scene([square]).faces[0]
    >>> contains_point(face, np.array([1.0, 1.0])), contains_point(face, np.array([3.0, 1.0]))
    (True, False)
    """
    shape = face.shape
    plane = shape.plane_coordinates
    if plane is None or not len(plane):
        return False
    following = np.arange(1, len(plane) + 1)
    offsets = shape.ring_offsets
    following[offsets[1:] - 1] = offsets[:-1]
    start, end = plane, plane[following]
    u, v = float(uv[0]), float(uv[1])
    straddles = (start[:, 1] > v) != (end[:, 1] > v)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = start[:, 0] + (v - start[:, 1]) * (end[:, 0] - start[:, 0]) / (end[:, 1] - start[:, 1])
    return bool(np.count_nonzero(straddles & (u < at)) % 2)


def pick_face(
    faces: Sequence[Face],
    bounds: FaceBounds,
    origin: NDArray[np.float64],
    direction: NDArray[np.float64],
) -> tuple[Hit | None, SceneStats]:
    """The first of ``faces`` the ray ``origin + t direction`` (``t >= 0``) hits.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> floor = {"type": "Polygon", "coordinates": [[[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]]]}
    >>> scene = Scene([floor])
    >>> hit, stats = pick_face(scene.faces, FaceBounds.of(scene.faces),
    ...                        np.array([1.0, 1.0, 5.0]), np.array([0.0, 0.0, -2.0]))
    >>> hit.point.tolist(), hit.distance, hit.parameter, stats.faces_tested
    ([1.0, 1.0, 0.0], 5.0, 2.5, 1)
    """
    stats = SceneStats("pick", faces=len(faces))
    by_sphere = bounds.ray_misses_sphere(origin, direction)
    by_box = ~by_sphere & bounds.ray_misses_box(origin, direction)
    stats.faces_skipped_by_sphere = int(by_sphere.sum())
    stats.faces_skipped_by_box = int(by_box.sum())
    best: Hit | None = None
    for i in np.flatnonzero(~(by_sphere | by_box)).tolist():
        stats.faces_tested += 1
        face = faces[i]
        frame = face.plane.frame
        rate = float(frame.normal @ direction)
        if rate == 0:
            continue
        t = -float(frame.distance(origin[None, :])[0]) / rate
        if t < 0 or (best is not None and t >= best.parameter):
            continue
        point = origin + t * direction
        if contains_point(face, frame.project(point[None, :])[0]):
            length = float(np.linalg.norm(direction))
            best = Hit(face, point, t * length, t)
    return best, stats
