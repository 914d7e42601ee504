"""The flat layout the core stores and the kernel reads: coords ring after ring, ring
offsets into them, polygon offsets into the rings (parsed from GeoJSON by :mod:`geom.io`,
which also gives each polygon its JSON path).

:class:`Operand` is one operand as an operation reads it: the rings as stored, the fill
rule the kernel applies, the plane it lies on in 3D and the JSON paths that locate its
errors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geom.io import json_path
from geom.plane import Frame

__all__ = ["Operand", "check_offsets", "read_only", "shoelace_area"]

JSONPath = tuple[str | int, ...]


@dataclass(frozen=True, slots=True)
class Operand:
    """One operand of an operation, as stored.

    Attributes
    ----------
    coords : ndarray, shape (n, 2) or (n, 3)
        World coordinates, ring after ring.
    ring_offsets, polygon_offsets : ndarray of int64
        The flat layout's offsets.
    fill_rule : str or None
        What the kernel applies (``None`` for polygon structure and for a normal form).
    frame : Frame or None
        The plane a 3D operand was given or computed on.
    plane_coords : ndarray, shape (n, 2), or None
        A 3D result's exact kernel output in ``frame`` (reused, never re-rounded).
    paths : tuple of JSON paths, or None
        Each polygon's JSON location, when the operand was read from GeoJSON.

    Examples
    --------
    >>> square = Operand(np.array([[0.0, 0], [1, 0], [1, 1]]), np.array([0, 3]), np.array([0, 1]))
    >>> square.fill_rule, square.path_of(0, 0, 1)
    (None, None)
    """

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    fill_rule: str | None = None
    frame: Frame | None = None
    plane_coords: NDArray[np.float64] | None = None
    paths: tuple[JSONPath, ...] | None = None

    def path_of(
        self, polygon: int | None, ring: int | None = None, vertex: int | None = None
    ) -> list[str | int] | None:
        """JSON location of a polygon, ring or vertex (``None`` when not from GeoJSON)."""
        return json_path(self.paths or (), polygon, ring, vertex)


def read_only(array: NDArray[Any]) -> NDArray[Any]:
    """``array``, flagged read-only (a Shape's arrays are shared, never copied on read).

    Examples
    --------
    >>> read_only(np.zeros(2)).flags.writeable
    False
    """
    array.setflags(write=False)
    return array


def check_offsets(values: ArrayLike, name: str, end: int) -> NDArray[np.int64]:
    """``values`` as offsets: int64, from 0 to ``end``, non-decreasing; or ``ValueError``.

    Examples
    --------
    >>> check_offsets([0, 4], "ring_offsets", 4).tolist()
    [0, 4]
    >>> check_offsets([0, 3], "ring_offsets", 4)
    Traceback (most recent call last):
    ...
    ValueError: ring_offsets must end with 4, got 3
    """
    array = np.array(values, dtype=np.int64).reshape(-1)
    if len(array) == 0 or array[0] != 0:
        raise ValueError(f"{name} must start with 0")
    if array[-1] != end:
        raise ValueError(f"{name} must end with {end}, got {int(array[-1])}")
    # Slices, not np.diff: this runs for every Shape built.
    if (array[1:] < array[:-1]).any():
        raise ValueError(f"{name} must be non-decreasing")
    return array


def shoelace_area(coords: NDArray[np.float64], ring_offsets: NDArray[np.int64]) -> float:
    """Signed shoelace sum over all rings (shells CCW, holes CW: holes subtract).

    Each ring is measured about its first vertex, which keeps the products small
    when the shape is far from the origin. Huge coordinates are first scaled by a
    power of two (exact), so that only a truly unrepresentable area overflows, to
    ``inf`` rather than ``nan``.

    Examples
    --------
    >>> shoelace_area(np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]]), np.array([0, 4]))
    4.0
    """
    if len(coords) == 0:
        return 0.0
    largest = float(np.abs(coords).max())
    scale = 1.0
    if largest > 2.0**500:
        scale = math.ldexp(1.0, math.frexp(largest)[1] - 1)  # coords / scale < 2
        coords = coords / scale
    lengths = np.diff(ring_offsets)
    ring_of = np.repeat(np.arange(len(lengths)), lengths)
    local = coords - coords[ring_offsets[:-1][ring_of]]
    following = np.arange(1, len(coords) + 1)
    nonempty = lengths > 0
    following[ring_offsets[1:][nonempty] - 1] = ring_offsets[:-1][nonempty]
    x, y = local[:, 0], local[:, 1]
    area = float(np.sum(x * y[following] - x[following] * y) / 2.0)
    if scale != 1.0:
        with np.errstate(over="ignore"):
            area = float(np.float64(area) * scale * scale)
    return area
