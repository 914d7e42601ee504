"""Faces as read, fitted to planes and grouped: the construction of a scene."""

from __future__ import annotations

import dataclasses
import functools
import warnings
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from geom.core import Shape
from geom.errors import DegenerateGeometryWarning, InvalidGeometryError
from geom.plane import Frame, fit_frame
from geom.scene.faces import Face, FaceRings
from geom.scene.planes import PlaneIndex, ScenePlane
from geom.scene.rings import offsets

__all__ = ["Grouped", "group_faces", "renumber"]


@dataclasses.dataclass(frozen=True, slots=True)
class Grouped:
    """Faces on their planes, in the order read; ``planes[i].index == i``."""

    faces: list[Face]
    planes: list[ScenePlane]


def group_faces(rings: Sequence[FaceRings], rtol: float, *, stacklevel: int = 3) -> Grouped:
    """Fit each face's plane, check the face is planar, and group the faces by plane.

    Faces that span no plane (all vertices on one line, or none) are dropped with a
    :class:`~geom.errors.DegenerateGeometryWarning` naming them; a face whose vertices
    are off the plane of its own rings by more than the tolerance raises
    :class:`~geom.errors.InvalidGeometryError` (``context`` names the face).

    Examples
    --------
    >>> square = np.array([[0, 0, 2], [1, 0, 2], [1, 1, 2]], float)
    >>> face = FaceRings("a", {}, square, np.array([0, 3]), np.array([0, 1]))
    >>> grouped = group_faces([face, face], 1e-9)
    >>> len(grouped.faces), len(grouped.planes), grouped.faces[1].plane is grouped.planes[0]
    (2, 1, True)
    """
    present = [r.coords for r in rings if len(r.coords)]
    every = np.concatenate(present) if present else np.zeros((1, 3))
    low, high = every.min(axis=0), every.max(axis=0)
    index = PlaneIndex((low + high) / 2, float((high - low).max()), rtol)
    faces: list[Face] = []
    dropped: list[str] = []
    fresh = [k for k, face in enumerate(rings) if face.fitted is None]
    normals = newell_normals([rings[k] for k in fresh], rtol)
    quick: dict[int, NDArray[np.float64]] = {
        k: normals[i] for i, k in enumerate(fresh) if not np.isnan(normals[i, 0])
    }
    for k, face in enumerate(rings):
        coords = face.coords
        if face.fitted is not None:  # a face of a scene: fitted and checked already
            number, facing = index.place(face.fitted, coords)
        elif k in quick:  # planar by its Newell normal; a frame only if it founds a plane
            number, facing = index.place(quick[k], coords, functools.partial(_fit_rings, face))
        else:
            try:
                fitted = fit_frame(face.rings())
            except InvalidGeometryError:
                dropped.append(repr(face.id))
                continue
            _check_planar(face, fitted, rtol)
            number, facing = index.place(fitted, coords)
        plane = index.planes[number]
        shape = Shape(coords, face.ring_offsets, face.polygon_offsets, frame=plane.frame)
        faces.append(Face(face.id, shape, plane, facing, face.properties))
    if dropped:
        warnings.warn(
            DegenerateGeometryWarning(
                f"{len(dropped)} face(s) span no plane (their vertices are collinear or "
                f"coincide) and were dropped: {', '.join(dropped[:10])}"
                + (" ..." if len(dropped) > 10 else "")
            ),
            stacklevel=stacklevel,
        )
    return Grouped(faces, index.planes)


def newell_normals(rings: Sequence[FaceRings], rtol: float) -> NDArray[np.float64]:
    """Every face's unit Newell normal, in one vectorized pass, or NaN for a face that
    needs the careful fit: no clear area vector (collinear vertices, cancelling rings,
    rings of fewer than 3 vertices) or a vertex off the plane by more than the
    tolerance (which the careful path then reports).

    Newell's vector of each ring is taken about its face's box centre, and the rings
    are flipped to agree with the face's largest before summing, as
    :func:`geom.plane.fit_frame` does; the face is planar when its vertices lie within
    ``rtol`` times its extent of the plane midway between its extreme ones.

    Examples
    --------
    >>> square = np.array([[0, 0, 2], [1, 0, 2], [1, 1, 2], [0, 1, 2]], float)
    >>> bent = square + [[0, 0, 0], [0, 0, 0], [0, 0, 0.5], [0, 0, 0]]
    >>> faces = [FaceRings(k, {}, c, np.array([0, 4]), np.array([0, 1]))
    ...          for k, c in enumerate([square, bent])]
    >>> newell_normals(faces, 1e-9).tolist()
    [[0.0, 0.0, 1.0], [nan, nan, nan]]
    """
    out = np.full((len(rings), 3), np.nan)
    if not rings:
        return out
    lengths = np.array([len(face.coords) for face in rings])
    ring_lengths = [np.diff(face.ring_offsets) for face in rings]
    if min(lengths) == 0 or min(int(r.min()) for r in ring_lengths) < 3:
        usable = [k for k, face in enumerate(rings) if len(face.coords) and
                  int(np.diff(face.ring_offsets).min()) >= 3]  # fmt: skip
        if usable:
            out[usable] = newell_normals([rings[k] for k in usable], rtol)
        return out
    coords = np.concatenate([face.coords for face in rings])
    starts = offsets(lengths)[:-1]
    low = np.minimum.reduceat(coords, starts)
    high = np.maximum.reduceat(coords, starts)
    extent = (high - low).max(axis=1)
    face_of_vertex = np.repeat(np.arange(len(rings)), lengths)
    local = coords - ((low + high) / 2)[face_of_vertex]
    per_ring = np.concatenate(ring_lengths)
    ring_starts = offsets(per_ring)
    following = np.arange(1, len(coords) + 1)
    following[ring_starts[1:] - 1] = ring_starts[:-1]
    vectors = np.add.reduceat(np.cross(local, local[following]), ring_starts[:-1])
    face_of_ring = np.repeat(np.arange(len(rings)), [len(r) for r in ring_lengths])
    sizes = np.einsum("ij,ij->i", vectors, vectors)
    order = np.lexsort((-sizes, face_of_ring))
    first = order[np.searchsorted(face_of_ring[order], np.arange(len(rings)))]
    signs = np.where(np.einsum("ij,ij->i", vectors, vectors[first][face_of_ring]) < 0, -1.0, 1.0)
    total = np.stack(
        [np.bincount(face_of_ring, vectors[:, i] * signs, minlength=len(rings)) for i in range(3)],
        axis=1,
    )
    norm = np.linalg.norm(total, axis=1)
    clear = norm > 1e-12 * extent * extent
    unit = total / np.where(clear, norm, 1.0)[:, None]
    height = np.einsum("ij,ij->i", local, unit[face_of_vertex])
    thickness = np.maximum.reduceat(height, starts) - np.minimum.reduceat(height, starts)
    planar = clear & (thickness / 2 <= rtol * extent)
    out[planar] = unit[planar] + 0.0
    return out


def _fit_rings(face: FaceRings) -> Frame:
    return fit_frame(face.rings())


def _check_planar(face: FaceRings, fitted: Frame, rtol: float) -> None:
    """Raise when a vertex is off the plane of the face's own rings."""
    tolerance = rtol * _extent(face.coords)
    distances = np.abs(fitted.distance(face.coords))
    worst = int(np.argmax(distances))
    if float(distances[worst]) > tolerance:
        ring = int(np.searchsorted(face.ring_offsets, worst, side="right")) - 1
        raise InvalidGeometryError(
            f"not planar: {float(distances[worst]):.6g} off the plane of the face's "
            f"rings (tolerance {tolerance:.3g} = {rtol:g} x its extent)",
            kind="not_coplanar",
            ring=ring,
            vertex=worst - int(face.ring_offsets[ring]),
            context=f"face {face.id!r}",
        )


def renumber(faces: Sequence[Face]) -> Grouped:
    """The faces with the planes they use, numbered in order of first use.

    Examples
    --------
    >>> from geom.plane import Frame
    >>> plane = ScenePlane(7, Frame.from_plane((0, 0, 1)))
    >>> square = Shape([[0, 0, 0], [1, 0, 0], [1, 1, 0]], [0, 3], [0, 1], frame=plane.frame)
    >>> renumber([Face("a", square, plane, 1, {})]).faces[0].plane.index
    0
    """
    planes: dict[int, ScenePlane] = {}
    out: list[Face] = []
    for face in faces:
        plane = planes.get(id(face.plane))
        if plane is None:
            plane = ScenePlane(len(planes), face.plane.frame)
            planes[id(face.plane)] = plane
        out.append(dataclasses.replace(face, plane=plane))
    return Grouped(out, list(planes.values()))


def _extent(coords: NDArray[np.float64]) -> float:
    return float((coords.max(axis=0) - coords.min(axis=0)).max()) if len(coords) else 0.0
