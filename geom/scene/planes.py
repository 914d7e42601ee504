"""The planes of a scene: which faces lie on the same plane.

A face's plane is fitted to its rings by Newell's method (:func:`geom.plane.fit_frame`).
Two faces are on *the same plane* when every vertex of the later face lies within
``rtol * extent`` of the plane the group was founded with, ``extent`` being that
face's own largest bounding-box side and ``rtol`` geom's coplanarity tolerance
(:data:`geom.plane.DEFAULT_RTOL`, ``1e-9``): exactly the test geom applies to two
coplanar operands, so a group's faces can always be operands of one boolean
operation on its frame. The first face of a group defines its plane; later faces
never move it (so grouping cannot drift along a slowly curving surface).

Orientation is not part of the plane: a group's normal has a canonical sign (its
largest component positive), and each face keeps a ``facing`` of ``+1`` (its own
normal along the group's) or ``-1`` (opposite), so the two sides of a wall are one
plane with two facings.

Finding the group of a face is a hash lookup: the canonical unit normal and the
offset (measured from the scene's centre, so that normal noise is not magnified by
far-away coordinates) are cut into cells far larger than the tolerance, and only the
neighbouring cells a value is near are searched too.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from geom.plane import DEFAULT_RTOL, Frame

__all__ = ["PlaneIndex", "ScenePlane", "canonical_normal"]

_NORMAL_CELL = 1e-6
"""Cell side for normal components; two normals of faces that pass the vertex test
differ by about ``2 rtol`` (radians), three orders below it."""
_OFFSET_CELL = 1e-6
"""Cell side for offsets, as a fraction of the scene's extent."""
_NEAR_EDGE = 0.01
"""Search a neighbouring cell when a value is within this fraction of a cell of it."""


@dataclass(frozen=True, slots=True)
class ScenePlane:
    """One plane of a scene.

    Attributes
    ----------
    index : int
        Its position in the scene's list of planes.
    frame : geom.plane.Frame
        The frame booleans on the plane run in; ``frame.normal`` is the canonical
        unit normal (largest component positive).
    offset : float
        ``normal . x`` for points ``x`` of the plane.

    Examples
    --------
    >>> plane = ScenePlane(0, Frame.from_plane((0, 0, 1), (0, 0, 2)))
    >>> plane.normal.tolist(), plane.offset
    ([0.0, 0.0, 1.0], 2.0)
    """

    index: int
    frame: Frame
    offset: float = field(init=False)
    _flipped: list[Frame] = field(init=False, repr=False, compare=False, default_factory=list)

    def __post_init__(self) -> None:
        object.__setattr__(self, "offset", float(self.frame.origin @ self.frame.normal))

    def oriented(self, facing: int) -> Frame:
        """The plane's frame with its normal along ``facing`` (``1`` or ``-1``): what a
        face on it with that facing fits to.

        Examples
        --------
        >>> ScenePlane(0, Frame.from_plane((0, 0, 1))).oriented(-1).normal.tolist()
        [0.0, 0.0, -1.0]
        """
        if facing == 1:
            return self.frame
        if not self._flipped:
            self._flipped.append(Frame.from_plane(-self.frame.normal, self.frame.origin))
        return self._flipped[0]

    @property
    def normal(self) -> NDArray[np.float64]:
        """The canonical unit normal."""
        return self.frame.normal

    def to_json(self) -> dict[str, object]:
        """The plane as JSON: ``{"normal": [...], "offset": d}`` (``normal . x = d``).

        Examples
        --------
        >>> ScenePlane(3, Frame.from_plane((0, 0, 1), (0, 0, 2))).to_json()
        {'index': 3, 'normal': [0.0, 0.0, 1.0], 'offset': 2.0}
        """
        return {"index": self.index, "normal": self.normal.tolist(), "offset": self.offset}


def canonical_normal(normal: NDArray[np.float64]) -> tuple[NDArray[np.float64], int]:
    """The normal with its largest component made positive, and the sign that took.

    Examples
    --------
    >>> n, sign = canonical_normal(np.array([0.0, -1.0, 0.0]))
    >>> n.tolist(), sign
    ([0.0, 1.0, 0.0], -1)
    """
    k = int(np.argmax(np.abs(normal)))
    sign = 1 if normal[k] > 0 else -1
    return np.asarray(normal * sign + 0.0, dtype=np.float64), sign


class PlaneIndex:
    """The planes found so far, looked up by a face's fitted frame and vertices.

    Parameters
    ----------
    center : array_like, shape (3,)
        A point near the scene (its bounding-box centre) offsets are measured from.
    extent : float
        The scene's largest bounding-box side (sets the offset cells).
    rtol : float
        The same-plane tolerance, relative to each face's own extent.

    Examples
    --------
    >>> index = PlaneIndex((0, 0, 0), 10.0)
    >>> square = np.array([[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)
    >>> from geom.plane import fit_frame
    >>> first = index.place(fit_frame([square]), square)
    >>> again = index.place(fit_frame([square[::-1]]), square[::-1])
    >>> first, again, len(index.planes)
    ((0, 1), (0, -1), 1)
    """

    def __init__(self, center: object, extent: float, rtol: float = DEFAULT_RTOL) -> None:
        if not (rtol >= 0 and math.isfinite(rtol)):
            raise ValueError(f"rtol must be a finite number >= 0, got {rtol!r}")
        self._center = np.asarray(center, dtype=np.float64).reshape(3)
        self._offset_cell = max(float(extent), 1e-300) * _OFFSET_CELL
        self._rtol = rtol
        self._cells: dict[tuple[int, ...], list[int]] = {}
        self.planes: list[ScenePlane] = []

    def place(
        self,
        fitted: Frame | NDArray[np.float64],
        coords: NDArray[np.float64],
        fit: Callable[[], Frame] | None = None,
    ) -> tuple[int, int]:
        """The index of the plane ``coords`` (a face's vertices) lie on, founding a new
        one when none fits, and the face's facing on it.

        ``fitted`` is the face's fitted frame, or only its unit normal, with ``fit``
        to fit the frame (:func:`geom.plane.fit_frame` of its rings) should the face
        found a plane.
        """
        own = fitted.normal if isinstance(fitted, Frame) else fitted
        normal, sign = canonical_normal(own)
        tolerance = self._rtol * _extent(coords)
        offset = float((coords[0] - self._center) @ normal) if len(coords) else 0.0
        for candidate in self._candidates(normal, offset):
            plane = self.planes[candidate]
            if float(np.abs(plane.frame.distance(coords)).max()) <= tolerance:
                facing = 1 if float(plane.normal @ own) > 0 else -1
                return candidate, facing
        if isinstance(fitted, Frame):
            frame = fitted
        elif fit is not None:
            frame = fit()
        else:
            raise ValueError("a face given by its normal needs fit to found a plane")
        normal, sign = canonical_normal(frame.normal)
        offset = float((coords[0] - self._center) @ normal) if len(coords) else 0.0
        if sign == -1:
            frame = Frame.from_plane(normal, frame.origin)
        index = len(self.planes)
        self.planes.append(ScenePlane(index, frame))
        self._cells.setdefault(self._key(normal, offset), []).append(index)
        return index, sign

    def _key(self, normal: NDArray[np.float64], offset: float) -> tuple[int, ...]:
        values = [*(normal / _NORMAL_CELL).tolist(), offset / self._offset_cell]
        return tuple(math.floor(v) for v in values)

    def _candidates(self, normal: NDArray[np.float64], offset: float) -> Iterator[int]:
        # A canonical sign is ambiguous when the two largest components tie: look the
        # opposite normal up too.
        magnitudes = np.sort(np.abs(normal))
        signs = (1, -1) if magnitudes[2] - magnitudes[1] < 1e-6 else (1,)
        seen: set[int] = set()
        for sign in signs:
            values = [*(sign * normal / _NORMAL_CELL).tolist(), sign * offset / self._offset_cell]
            choices = []
            for value in values:
                cell = math.floor(value)
                part = value - cell
                near = [cell]
                if part < _NEAR_EDGE:
                    near.append(cell - 1)
                if part > 1 - _NEAR_EDGE:
                    near.append(cell + 1)
                choices.append(near)
            for key in itertools.product(*choices):
                for candidate in self._cells.get(key, ()):
                    if candidate not in seen:
                        seen.add(candidate)
                        yield candidate


def _extent(coords: NDArray[np.float64]) -> float:
    return float((coords.max(axis=0) - coords.min(axis=0)).max()) if len(coords) else 0.0
