"""Faces as read, fitted to planes and grouped: the construction of a scene."""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from geom.core import Shape
from geom.errors import DegenerateGeometryWarning, InvalidGeometryError
from geom.plane import Frame, fit_frame
from geom.scene.faces import Face, FaceRings
from geom.scene.planes import PlaneIndex, ScenePlane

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
    for face in rings:
        coords = face.coords
        if face.fitted is not None:
            fitted = face.fitted  # a face of a scene: fitted and checked already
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
