"""Bounding boxes and spheres of a scene's faces, and the tests that skip faces."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from geom.scene.faces import Face
from geom.scene.rings import offsets

__all__ = ["SLACK", "FaceBounds"]

SLACK = 1e-9
"""Boxes and spheres are grown by this fraction of the scene's extent, so that
rounding in the tests never skips a face that is met (a skip must be certain)."""


@dataclass(frozen=True, slots=True)
class FaceBounds:
    """Per face: the box of its rings (``low``, ``high``) and a sphere about the box
    centre through its farthest vertex, each grown by :data:`SLACK`.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]]]}
    >>> bounds = FaceBounds.of(Scene([square]).faces)
    >>> bounds.center.tolist(), bounds.radius.round(6).tolist()
    ([[1.0, 1.0, 0.0]], [1.414214])
    """

    low: NDArray[np.float64]
    high: NDArray[np.float64]
    center: NDArray[np.float64]
    radius: NDArray[np.float64]

    @classmethod
    def of(cls, faces: Sequence[Face]) -> FaceBounds:
        """The bounds of ``faces``, from their rings as given."""
        if not faces:
            empty = np.zeros((0, 3))
            return cls(empty, empty, empty, np.zeros(0))
        arrays = [face.shape.input_layout.coords for face in faces]
        lengths = np.array([len(coords) for coords in arrays])
        coords = np.concatenate(arrays)
        starts = offsets(lengths)[:-1]
        low = np.minimum.reduceat(coords, starts)
        high = np.maximum.reduceat(coords, starts)
        middle = np.repeat((low + high) / 2, lengths, axis=0)
        radius = np.sqrt(np.maximum.reduceat(((coords - middle) ** 2).sum(axis=1), starts))
        extent = float((high.max(axis=0) - low.min(axis=0)).max())
        grow = SLACK * extent
        center = (low + high) / 2
        return cls(low - grow, high + grow, center, radius + grow)

    def plane_misses_sphere(
        self, point: NDArray[np.float64], normal: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Faces whose sphere lies wholly on one side of the plane (unit ``normal``)."""
        return np.asarray(np.abs((self.center - point) @ normal) > self.radius)

    def plane_misses_box(
        self, point: NDArray[np.float64], normal: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Faces whose box lies wholly on one side of the plane."""
        half = (self.high - self.low) / 2
        reach = half @ np.abs(normal)
        return np.asarray(np.abs((self.center - point) @ normal) > reach)

    def ray_misses_sphere(
        self, origin: NDArray[np.float64], direction: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Faces whose sphere the ray ``origin + t direction, t >= 0`` misses."""
        w = origin - self.center
        a = float(direction @ direction)
        b = w @ direction
        c = (w * w).sum(axis=1) - self.radius**2
        discriminant = b * b - a * c
        far = (-b + np.sqrt(np.maximum(discriminant, 0.0))) / a
        return np.asarray((discriminant < 0) | (far < 0))

    def ray_misses_box(
        self, origin: NDArray[np.float64], direction: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Faces whose box the ray misses (the slab method, vectorized)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (self.low - origin) / direction
            t2 = (self.high - origin) / direction
        parallel = direction == 0
        outside = parallel & ((origin < self.low) | (origin > self.high))
        near = np.where(parallel, -np.inf, np.minimum(t1, t2))
        far = np.where(parallel, np.inf, np.maximum(t1, t2))
        enter, leave = near.max(axis=1), far.min(axis=1)
        return np.asarray(outside.any(axis=1) | (enter > leave) | (leave < 0))
