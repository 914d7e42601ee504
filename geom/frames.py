"""Coordinate systems in 3D: an origin and an orthonormal basis, and a camera.

A :class:`CoordinateSystem` is a local frame given in world coordinates: its
``origin`` and the rows ``e0, e1, e2`` of its ``basis`` (orthonormal,
right-handed). A point with local coordinates ``(x, y, z)`` is the world point
``origin + x e0 + y e1 + z e2``; :meth:`~CoordinateSystem.to_world` maps local to
world, :meth:`~CoordinateSystem.to_local` world to local. Systems compose (a frame
given in another frame's coordinates) and invert, which is how the classic
viewing chain is built:

* the **fixed world** (:data:`WORLD`, the identity);
* a **rotated world**: the scene's own frame, turned about axes
  (:meth:`~CoordinateSystem.rotated`) in front of a fixed observer;
* the **eye** of an observer: origin at the observer, ``e0`` to the right, ``e1``
  up and ``e2`` pointing back at the observer from the scene (so that the basis is
  right-handed); the depth of a point is ``-z`` in the eye's coordinates;
* the **screen**: a plane at ``distance`` in front of the observer, on which a
  point at eye coordinates ``(x, y, z)`` lands at ``distance * (x, y) / depth``
  (central projection).

A :class:`Camera` puts these together.

Examples
--------
>>> turned = WORLD.rotated("z", 90)
>>> turned.to_world([[1.0, 0.0, 0.0]]).round(12).tolist()
[[0.0, 1.0, 0.0]]
>>> camera = Camera.looking_at(observer=(0, -10, 0), target=(0, 0, 0), distance=2)
>>> camera.project([[1.0, 0.0, 1.0]]).screen.round(12).tolist()
[[0.2, 0.2]]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geom.plane import Frame

__all__ = [
    "WORLD",
    "Camera",
    "CoordinateSystem",
    "Projected",
    "rotation",
]

_AXES = {"x": 0, "y": 1, "z": 2}
_IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def rotation(axis: str | ArrayLike, degrees: float) -> NDArray[np.float64]:
    """The 3x3 matrix turning vectors by ``degrees`` about ``axis`` (right-hand rule).

    ``axis`` is ``"x"``, ``"y"``, ``"z"`` or any non-zero vector (Rodrigues'
    formula). Quarter turns about a coordinate axis are exact.

    Examples
    --------
    >>> (rotation("z", 90) @ [1.0, 0.0, 0.0]).tolist()
    [0.0, 1.0, 0.0]
    >>> (rotation((1, 1, 1), 120) @ [1.0, 0.0, 0.0]).round(12).tolist()
    [0.0, 1.0, 0.0]
    """
    turns = degrees / 90.0
    if turns == round(turns):
        quarter = round(turns) % 4
        cosine = (1.0, 0.0, -1.0, 0.0)[quarter]
        sine = (0.0, 1.0, 0.0, -1.0)[quarter]
    else:
        radians = math.radians(degrees)
        cosine, sine = math.cos(radians), math.sin(radians)
    if isinstance(axis, str):
        if axis not in _AXES:
            raise ValueError(f"axis must be 'x', 'y', 'z' or a vector, got {axis!r}")
        unit = np.zeros(3)
        unit[_AXES[axis]] = 1.0
    else:
        vector = np.asarray(axis, dtype=np.float64).reshape(-1)
        length = float(np.linalg.norm(vector)) if vector.shape == (3,) else 0.0
        if not (math.isfinite(length) and length > 0):
            raise ValueError(f"axis must be a finite non-zero 3-vector, got {vector.tolist()}")
        unit = vector / length
    x, y, z = unit
    # Rodrigues: R = cos I + sin [u]x + (1 - cos) u u^T
    cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    matrix = cosine * np.eye(3) + sine * cross + (1.0 - cosine) * np.outer(unit, unit)
    return np.asarray(matrix + 0.0, dtype=np.float64)


class CoordinateSystem(Frame):
    """An origin and an orthonormal right-handed basis, given in world coordinates.

    A :class:`geom.plane.Frame` (whose ``project`` and ``lift`` are the ``e0, e1``
    plane's), with the maps of a coordinate system; equality is to ``1e-12`` (so it has
    no hash).

    Parameters
    ----------
    origin : array_like, shape (3,)
    basis : array_like, shape (3, 3)
        Rows ``e0, e1, e2``: orthonormal (to ``1e-9``) with ``e0 x e1 = e2``.

    Examples
    --------
    >>> local = CoordinateSystem((1, 2, 3), [[0, 1, 0], [-1, 0, 0], [0, 0, 1]])
    >>> local.to_world([[1.0, 0.0, 0.0]]).tolist()
    [[1.0, 3.0, 3.0]]
    >>> local.to_local(local.to_world([[4.0, 5.0, 6.0]])).tolist()
    [[4.0, 5.0, 6.0]]
    >>> local.inverse().compose(local) == WORLD
    True
    """

    __slots__ = ()

    def __init__(self, origin: ArrayLike = (0.0, 0.0, 0.0), basis: ArrayLike = _IDENTITY) -> None:
        # a plane's frame is the same record: it checks shapes, finiteness, orthonormal
        # rows (to 1e-9) and handedness, and keeps read-only copies (``origin``, ``basis``)
        super().__init__(origin, basis)

    def to_world(self, points: ArrayLike) -> NDArray[np.float64]:
        """World coordinates of points given in this system, shape (n, 3).

        Examples
        --------
        >>> CoordinateSystem((0, 0, 5)).to_world([[1.0, 2.0, 3.0]]).tolist()
        [[1.0, 2.0, 8.0]]
        """
        return np.asarray(_points(points) @ self._basis + self._origin, dtype=np.float64)

    def to_local(self, points: ArrayLike) -> NDArray[np.float64]:
        """This system's coordinates of world points, shape (n, 3).

        Examples
        --------
        >>> CoordinateSystem((0, 0, 5)).to_local([[1.0, 2.0, 3.0]]).tolist()
        [[1.0, 2.0, -2.0]]
        """
        return np.asarray((_points(points) - self._origin) @ self._basis.T, dtype=np.float64)

    def vectors_to_world(self, vectors: ArrayLike) -> NDArray[np.float64]:
        """World components of directions given in this system (no translation).

        Examples
        --------
        >>> CoordinateSystem((9, 9, 9)).vectors_to_world([[0.0, 0.0, 1.0]]).tolist()
        [[0.0, 0.0, 1.0]]
        """
        return np.asarray(_points(vectors) @ self._basis, dtype=np.float64)

    def compose(self, inner: CoordinateSystem) -> CoordinateSystem:
        """The system ``inner``, given in this system's coordinates, in world coordinates.

        ``a.compose(b).to_world(p) == a.to_world(b.to_world(p))``.

        Examples
        --------
        >>> shifted = CoordinateSystem((1, 0, 0))
        >>> shifted.compose(shifted).origin.tolist()
        [2.0, 0.0, 0.0]
        """
        origin = self.to_world(inner.origin[None, :])[0]
        basis = inner.basis @ self._basis
        return CoordinateSystem(origin, _orthonormalized(basis))

    def inverse(self) -> CoordinateSystem:
        """The world frame as seen from this system: ``s.inverse().to_world = s.to_local``.

        Examples
        --------
        >>> CoordinateSystem((1, 2, 3)).inverse().origin.tolist()
        [-1.0, -2.0, -3.0]
        """
        basis = self._basis.T
        return CoordinateSystem(-(self._origin @ basis) + 0.0, basis)

    def rotated(self, axis: str | ArrayLike, degrees: float) -> CoordinateSystem:
        """This system turned by ``degrees`` about one of its own axes through its origin.

        ``axis`` is ``"x"``, ``"y"``, ``"z"`` (this system's ``e0``, ``e1``, ``e2``)
        or a vector in this system's coordinates.

        Examples
        --------
        >>> WORLD.rotated("x", 90).basis.tolist()
        [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]
        """
        turn = rotation(axis, degrees)
        return CoordinateSystem(self._origin, _orthonormalized(turn.T @ self._basis))

    def translated(self, offset: ArrayLike) -> CoordinateSystem:
        """This system moved by ``offset`` (world coordinates).

        Examples
        --------
        >>> WORLD.translated((0, 0, 2)).origin.tolist()
        [0.0, 0.0, 2.0]
        """
        step = np.asarray(offset, dtype=np.float64).reshape(3)
        return CoordinateSystem(self._origin + step, self._basis)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, CoordinateSystem):
            return NotImplemented
        return bool(
            np.allclose(self._origin, other._origin, rtol=0, atol=1e-12)
            and np.allclose(self._basis, other._basis, rtol=0, atol=1e-12)
        )

    # equality is approximate, so no hash could agree with it
    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"CoordinateSystem(origin={self._origin.tolist()}, basis={self._basis.tolist()})"

    def __reduce__(self) -> tuple[object, ...]:
        return (CoordinateSystem, (self._origin.copy(), self._basis.copy()))


WORLD = CoordinateSystem()
"""The fixed world: origin ``(0, 0, 0)``, basis ``x, y, z``."""


@dataclass(frozen=True, slots=True)
class Projected:
    """Points seen by a :class:`Camera`.

    Attributes
    ----------
    screen : ndarray, shape (n, 2)
        Screen coordinates (``x`` right, ``y`` up, in the scene's units at the
        screen's distance); NaN for points not in front of the observer.
    depth : ndarray, shape (n,)
        Distance in front of the observer along the view direction (negative
        behind).
    """

    screen: NDArray[np.float64]
    depth: NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Camera:
    """An observer with a screen at ``distance`` in front, looking at a (rotated) world.

    Attributes
    ----------
    eye : CoordinateSystem
        Origin at the observer; ``e0`` right, ``e1`` up, ``e2`` backwards (the view
        direction is ``-e2``), in fixed-world coordinates.
    distance : float
        From the observer to the screen, > 0.
    world : CoordinateSystem
        Where the scene's coordinates live in the fixed world (:data:`WORLD`, or
        one turned with :meth:`CoordinateSystem.rotated` to view the scene from
        another side).

    Examples
    --------
    >>> camera = Camera.looking_at((0, 0, 10), (0, 0, 0), up=(0, 1, 0))
    >>> seen = camera.project([[1.0, 1.0, 0.0], [0.0, 0.0, 20.0]])
    >>> seen.screen[0].round(12).tolist(), seen.depth.tolist()
    ([0.1, 0.1], [10.0, -10.0])
    """

    eye: CoordinateSystem
    distance: float = 1.0
    world: CoordinateSystem = field(default_factory=lambda: WORLD)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.distance) and self.distance > 0):
            raise ValueError(f"distance must be a finite number > 0, got {self.distance!r}")

    @classmethod
    def looking_at(
        cls,
        observer: ArrayLike,
        target: ArrayLike,
        *,
        up: ArrayLike = (0.0, 0.0, 1.0),
        distance: float = 1.0,
        world: CoordinateSystem = WORLD,
    ) -> Camera:
        """A camera at ``observer`` looking at ``target`` with ``up`` pointing up.

        Raises ``ValueError`` when ``observer == target`` or ``up`` is along the
        view direction.

        Examples
        --------
        >>> Camera.looking_at((0, -5, 0), (0, 0, 0)).eye.basis.tolist()
        [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]
        """
        eye_at = np.asarray(observer, dtype=np.float64).reshape(3)
        forward = np.asarray(target, dtype=np.float64).reshape(3) - eye_at
        length = float(np.linalg.norm(forward))
        if not (math.isfinite(length) and length > 0):
            raise ValueError("observer and target must be distinct finite points")
        back = -forward / length
        right = np.cross(np.asarray(up, dtype=np.float64).reshape(3), back)
        width = float(np.linalg.norm(right))
        if not width > 1e-12:
            raise ValueError(f"up {np.asarray(up).tolist()} is along the view direction")
        right /= width
        basis = np.array([right, np.cross(back, right), back]) + 0.0  # no -0.0
        return cls(CoordinateSystem(eye_at, basis), distance, world)

    @property
    def observer(self) -> NDArray[np.float64]:
        """The observer's position in the fixed world."""
        return self.eye.origin

    def view(self, points: ArrayLike) -> NDArray[np.float64]:
        """Eye coordinates of scene points (through the world frame), shape (n, 3).

        Examples
        --------
        >>> Camera(WORLD).view([[1.0, 2.0, -3.0]]).tolist()
        [[1.0, 2.0, -3.0]]
        """
        return self.eye.to_local(self.world.to_world(points))

    def project(self, points: ArrayLike) -> Projected:
        """Screen coordinates and depths of scene points (central projection).

        Examples
        --------
        >>> Camera(WORLD, distance=2).project([[1.0, 1.0, -4.0]]).screen.tolist()
        [[0.5, 0.5]]
        """
        local = self.view(points)
        depth = -local[:, 2]
        # a point at (almost) the observer's depth maps to infinity, not an error
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            scale = np.where(depth > 0, self.distance / depth, np.nan)
            screen = local[:, :2] * scale[:, None]
        return Projected(screen, depth)


def _points(points: ArrayLike) -> NDArray[np.float64]:
    array = np.asarray(points, dtype=np.float64)
    if array.size == 0:
        return array.reshape(0, 3)
    if array.ndim == 1 and array.shape == (3,):
        array = array[None, :]
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"expected points of shape (n, 3), got {array.shape}")
    return array


def _orthonormalized(basis: NDArray[np.float64]) -> NDArray[np.float64]:
    """Gram-Schmidt on the rows, to keep long products of rotations orthonormal."""
    e0 = basis[0] / np.linalg.norm(basis[0])
    e1 = basis[1] - (basis[1] @ e0) * e0
    e1 /= np.linalg.norm(e1)
    return np.array([e0, e1, np.cross(e0, e1)], dtype=np.float64)
