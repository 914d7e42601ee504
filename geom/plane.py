"""Plane frames for coplanar 3D polygons.

The kernel is 2D. Coplanar 3D rings are projected into a :class:`Frame` (an
origin and an orthonormal basis ``e0, e1, e2`` whose ``e2`` is the plane's unit
normal), clipped in 2D, and lifted back onto the plane.

How a frame is chosen (:func:`fit_frame`):

* The normal comes from Newell's method (M. E. Newell; see F. S. Hill,
  *Computer Graphics*, or Sutherland, Sproull & Schumacker 1974): for a ring
  ``p_0 .. p_{k-1}`` it is ``sum(p_i x p_{i+1})``, twice the ring's vector area,
  which is robust for non-convex rings and nearly-planar input. Each ring's
  vector is computed about the bounding-box centre (for accuracy) and flipped to
  agree with the largest one before summing, so rings of either winding
  reinforce rather than cancel.
* A normal along a coordinate axis is kept exact, and the basis is then made of
  exact axis vectors (for the normal ``+z``: ``e0 = +x``, ``e1 = +y``).
  Otherwise ``e0`` is the coordinate axis least aligned with the normal, made
  orthogonal to it, and ``e1 = e2 x e0`` (right-handed, so counter-clockwise in
  the plane means counter-clockwise seen from the tip of ``e2``).
* The origin is the foot of the perpendicular from ``(0, 0, 0)`` to the plane.
  With the exact axis basis this makes projection and lifting of axis-aligned
  planes exact: a square at ``z = 5`` projects to its ``x, y`` and lifts back to
  the very same coordinates.

Degenerate input: rings whose vertices are all collinear (or coincide) span no
plane. :func:`fit_frame` raises :class:`~geom.errors.InvalidGeometryError` for
them unless ``allow_degenerate=True``, which picks some plane through the
points. The operations in :mod:`geom` use that: degenerate rings are then
reported by the kernel like degenerate 2D rings (a
:class:`~geom.errors.DegenerateGeometryWarning`) and contribute nothing.

Tolerance: 3D input is accepted as coplanar when every vertex is within
``rtol * extent`` of the plane, ``extent`` being the largest side of the joint
bounding box (``rtol`` defaults to ``1e-9``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geom.errors import InvalidGeometryError, OperandName, operand_name

__all__ = ["DEFAULT_RTOL", "Frame", "check_coplanar", "fit_frame"]

DEFAULT_RTOL = 1e-9
"""Default coplanarity tolerance, relative to the extent of the input."""

# A summed Newell vector below this fraction of extent**2 means "no plane":
# the vertices are collinear up to rounding, so its direction is noise.
_DEGENERATE_RATIO = 1e-12

Operand = tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]


class Frame:
    """An origin and an orthonormal, right-handed basis of a plane in 3D.

    Parameters
    ----------
    origin : array_like, shape (3,)
        A point of the plane.
    basis : array_like, shape (3, 3)
        Rows ``e0, e1, e2``: two in-plane unit vectors and the unit normal.

    Examples
    --------
    >>> frame = Frame.from_plane(normal=(0, 0, 1), point=(0, 0, 5))
    >>> frame.origin.tolist(), frame.basis.tolist()
    ([0.0, 0.0, 5.0], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    >>> frame.project([[2.0, 3.0, 5.0]]).tolist()
    [[2.0, 3.0]]
    >>> frame.lift([[2.0, 3.0]]).tolist()
    [[2.0, 3.0, 5.0]]
    """

    __slots__ = ("_basis", "_origin")

    def __init__(self, origin: ArrayLike, basis: ArrayLike) -> None:
        origin_array = np.array(origin, dtype=np.float64).reshape(-1)
        basis_array = np.array(basis, dtype=np.float64)
        if origin_array.shape != (3,):
            raise ValueError(f"origin must have shape (3,), got {origin_array.shape}")
        if basis_array.shape != (3, 3):
            raise ValueError(f"basis must have shape (3, 3), got {basis_array.shape}")
        if not (np.isfinite(origin_array).all() and np.isfinite(basis_array).all()):
            raise ValueError("origin and basis must be finite")
        if not np.allclose(basis_array @ basis_array.T, np.eye(3), atol=1e-9):
            raise ValueError("basis rows must be orthonormal")
        if np.linalg.det(basis_array) < 0:
            raise ValueError("basis must be right-handed (e2 = e0 x e1)")
        origin_array.setflags(write=False)
        basis_array.setflags(write=False)
        self._origin = origin_array
        self._basis = basis_array

    @classmethod
    def from_plane(cls, normal: ArrayLike, point: ArrayLike = (0.0, 0.0, 0.0)) -> Frame:
        """The frame geom uses for the plane through ``point`` with ``normal``.

        Parameters
        ----------
        normal : array_like, shape (3,)
            Any non-zero normal vector (it is normalized).
        point : array_like, shape (3,)
            Any point of the plane.

        Examples
        --------
        >>> Frame.from_plane((0, 0, -2), (1, 1, 1)).basis.tolist()
        [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
        """
        n = np.asarray(normal, dtype=np.float64).reshape(3)
        length = float(np.linalg.norm(n))
        if not math.isfinite(length) or length == 0.0:
            raise ValueError(f"normal must be a finite non-zero vector, got {n.tolist()}")
        basis = _basis_for(n / length)
        p = np.asarray(point, dtype=np.float64).reshape(3)
        return cls(float(p @ basis[2]) * basis[2] + 0.0, basis)

    @property
    def origin(self) -> NDArray[np.float64]:
        """A point of the plane, shape (3,), read-only."""
        return self._origin

    @property
    def basis(self) -> NDArray[np.float64]:
        """Rows ``e0, e1, e2``, shape (3, 3), read-only."""
        return self._basis

    @property
    def normal(self) -> NDArray[np.float64]:
        """The unit normal ``e2``."""
        normal: NDArray[np.float64] = self._basis[2]
        return normal

    def project(self, coords: ArrayLike) -> NDArray[np.float64]:
        """Plane coordinates ``(u, v)`` of 3D points, shape (n, 2).

        The distance from the plane is dropped; check it first with
        :meth:`distance` or :func:`check_coplanar`.
        """
        points = _points(coords, 3)
        return np.ascontiguousarray((points - self._origin) @ self._basis[:2].T)

    def lift(self, coords: ArrayLike) -> NDArray[np.float64]:
        """3D points on the plane from plane coordinates ``(u, v)``, shape (n, 3)."""
        points = _points(coords, 2)
        return np.ascontiguousarray(points @ self._basis[:2] + self._origin)

    def distance(self, coords: ArrayLike) -> NDArray[np.float64]:
        """Signed distances of 3D points from the plane (positive along ``e2``)."""
        points = _points(coords, 3)
        return np.asarray((points - self._origin) @ self._basis[2], dtype=np.float64)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Frame):
            return NotImplemented
        return bool(
            np.array_equal(self._origin, other._origin)
            and np.array_equal(self._basis, other._basis)
        )

    def __hash__(self) -> int:
        return hash((self._origin.tobytes(), self._basis.tobytes()))

    def __repr__(self) -> str:
        return f"Frame(origin={self._origin.tolist()}, basis={self._basis.tolist()})"

    def __reduce__(self) -> tuple[object, ...]:
        return (Frame, (self._origin.copy(), self._basis.copy()))


def fit_frame(rings: Iterable[ArrayLike], *, allow_degenerate: bool = False) -> Frame:
    """Fit a plane frame to 3D rings with Newell's method.

    Parameters
    ----------
    rings : iterable of array_like, each shape (k, 3)
        The rings, open or closed, any winding.
    allow_degenerate : bool, default False
        When the rings span no plane (all vertices collinear or coincident),
        return some frame through them instead of raising.

    Returns
    -------
    Frame
        The normal points to the side from which the largest ring runs
        counter-clockwise.

    Raises
    ------
    InvalidGeometryError
        The rings span no plane and ``allow_degenerate`` is False.

    Examples
    --------
    >>> square = [[0, 0, 2], [1, 0, 2], [1, 1, 2], [0, 1, 2]]
    >>> fit_frame([square]).origin.tolist()
    [0.0, 0.0, 2.0]
    >>> fit_frame([[[0, 0, 0], [1, 1, 1], [2, 2, 2]]])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geom.errors.InvalidGeometryError: the rings span no plane: all their vertices are collinear...
    """
    arrays = [_points(ring, 3) for ring in rings]
    coords = np.concatenate(arrays) if arrays else np.empty((0, 3))
    ring_offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    np.cumsum([len(a) for a in arrays], out=ring_offsets[1:])
    return _fit(coords, ring_offsets, allow_degenerate=allow_degenerate)


def check_coplanar(
    operands: Sequence[Operand],
    *,
    frame: Frame | None = None,
    rtol: float = DEFAULT_RTOL,
    operand_ids: Sequence[OperandName | None] | None = None,
    operand_labels: Sequence[str | None] | None = None,
) -> Frame:
    """Check that the operands lie on one plane and return its frame.

    Parameters
    ----------
    operands : sequence of (coords, ring_offsets, polygon_offsets)
        3D operands in the flat layout (coords of shape (n, 3)).
    frame : Frame, optional
        Try this frame first (e.g. the frame of an earlier result); when the
        operands do not fit it, a frame is fitted to all of them.
    rtol : float, default 1e-9
        Accept vertices within ``rtol * extent`` of the plane, ``extent``
        being the largest side of the operands' joint bounding box.
    operand_ids : sequence of str, int or None, optional
        The operand to report for each (``error.operand``; default ``"a"``, ``"b"`` for
        two operands, else the positions, as in :func:`geom.union_all`).
    operand_labels : sequence of str or None, optional
        How messages name each operand instead of by its id.

    Returns
    -------
    Frame

    Raises
    ------
    InvalidGeometryError
        A vertex is farther than the tolerance from the plane (the error says
        which and how far), or the operands are each planar but on different
        planes.

    Examples
    --------
    >>> import numpy as np
    >>> def square(z):
    ...     return (np.array([[0, 0, z], [1, 0, z], [1, 1, z], [0, 1, z]], float),
    ...             np.array([0, 4]), np.array([0, 1]))
    >>> check_coplanar([square(0.0), square(0.0)]).normal.tolist()
    [0.0, 0.0, 1.0]
    >>> check_coplanar([square(0.0), square(0.5)])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geom.errors.InvalidGeometryError: a and b lie on different planes: parallel planes 0.5 apart...
    """
    if not (rtol >= 0 and math.isfinite(rtol)):
        raise ValueError(f"rtol must be a finite number >= 0, got {rtol!r}")
    ids: list[OperandName | None]
    if operand_ids is not None:
        ids = list(operand_ids)
    else:
        ids = ["a", "b"] if len(operands) == 2 else list(range(len(operands)))
    labels: list[str | None] = (
        list(operand_labels) if operand_labels is not None else [None] * len(ids)
    )
    if len(ids) != len(operands) or len(labels) != len(operands):
        raise ValueError("operand_ids and operand_labels must have one entry per operand")
    parts = [
        (_points(c, 3), np.asarray(r, np.int64), np.asarray(p, np.int64)) for c, r, p in operands
    ]
    coords = np.concatenate([c for c, _, _ in parts]) if parts else np.empty((0, 3))
    extent = _extent(coords)
    tolerance = rtol * extent

    def fits(candidate: Frame, points: NDArray[np.float64]) -> bool:
        return len(points) == 0 or float(np.abs(candidate.distance(points)).max()) <= tolerance

    if frame is not None and fits(frame, coords):
        return frame
    joint = _fit_operands(parts, allow_degenerate=True)
    if fits(joint, coords):
        return joint
    return _diagnose(parts, ids, labels, joint, tolerance, rtol, extent)


# --------------------------------------------------------------------------- internals


def _points(coords: ArrayLike, dim: int) -> NDArray[np.float64]:
    points = np.asarray(coords, dtype=np.float64)
    if points.size == 0:
        return points.reshape(0, dim)
    if points.ndim != 2 or points.shape[1] != dim:
        raise ValueError(f"expected points of shape (n, {dim}), got {points.shape}")
    return points


def _extent(coords: NDArray[np.float64]) -> float:
    if len(coords) == 0:
        return 0.0
    return float((coords.max(axis=0) - coords.min(axis=0)).max())


def _basis_for(normal: NDArray[np.float64]) -> NDArray[np.float64]:
    """Right-handed orthonormal rows (e0, e1, e2 = normal); exact for axis normals."""
    axes = np.eye(3)
    nonzero = np.flatnonzero(normal)
    if len(nonzero) == 1:
        k = int(nonzero[0])
        e2 = np.zeros(3)
        e2[k] = 1.0 if normal[k] > 0 else -1.0
        e0 = axes[(k + 1) % 3]
    else:
        e2 = normal / np.linalg.norm(normal)
        helper = axes[int(np.argmin(np.abs(e2)))]
        e0 = helper - (helper @ e2) * e2
        e0 /= np.linalg.norm(e0)
    e1 = np.cross(e2, e0)
    return np.array([e0, e1, e2], dtype=np.float64)


def _ring_normals(
    coords: NDArray[np.float64], ring_offsets: NDArray[np.int64], center: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Newell vector of every ring, shape (R, 3), vectorized over the flat layout."""
    n_rings = len(ring_offsets) - 1
    if n_rings <= 0 or len(coords) == 0:
        return np.zeros((max(n_rings, 0), 3))
    lengths = np.diff(ring_offsets)
    local = coords - center
    following = np.arange(1, len(coords) + 1, dtype=np.int64)
    nonempty = lengths > 0
    following[ring_offsets[1:][nonempty] - 1] = ring_offsets[:-1][nonempty]
    cross = np.cross(local, local[following])
    ring_of = np.repeat(np.arange(n_rings), lengths)
    return np.stack(
        [np.bincount(ring_of, weights=cross[:, k], minlength=n_rings) for k in range(3)], axis=1
    )


def _fit(
    coords: NDArray[np.float64], ring_offsets: NDArray[np.int64], *, allow_degenerate: bool
) -> Frame:
    if len(coords) == 0:
        if allow_degenerate:
            return Frame(np.zeros(3), np.eye(3))
        raise InvalidGeometryError(
            "the rings span no plane: there are no vertices", kind="no_plane"
        )
    low, high = coords.min(axis=0), coords.max(axis=0)
    center = (low + high) / 2  # exact for a coordinate that is constant
    extent = float((high - low).max())
    normals = _ring_normals(coords, ring_offsets, center)
    reference = normals[int(np.argmax(np.einsum("ij,ij->i", normals, normals)))]
    signs = np.where(normals @ reference < 0, -1.0, 1.0)
    normal = (normals * signs[:, None]).sum(axis=0)
    length = float(np.linalg.norm(normal))
    if not length > _DEGENERATE_RATIO * extent * extent:
        # No area vector: either the vertices are collinear, or the rings' signed areas
        # cancel (a bowtie's two lobes, a ring run once each way); those still span a
        # plane, which a least-squares fit finds.
        spread = _normal_of_spread(coords - center)
        if spread is not None:
            normal = spread
        elif not allow_degenerate:
            raise InvalidGeometryError(
                "the rings span no plane: all their vertices are collinear or coincide",
                kind="no_plane",
            )
        else:
            normal = _normal_of_line(coords - center)
    basis = _basis_for(normal)
    # Put the plane midway between the extreme vertices, measured about the centre.
    offsets = (coords - center) @ basis[2]
    middle = center + (float(offsets.min()) + float(offsets.max())) / 2 * basis[2]
    # + 0.0 turns -0.0 into 0.0 (cosmetic: the origin of a -z plane prints cleanly)
    return Frame(float(middle @ basis[2]) * basis[2] + 0.0, basis)


def _normal_of_spread(local: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """The least-squares plane normal of centred points that spread in two directions
    (the right singular vector of the smallest singular value), or None when they lie
    on a line. Its largest component is made positive, and a normal along an axis is
    that axis exactly (so axis-aligned planes stay exact)."""
    if len(local) < 3:
        return None
    _, singular, rows = np.linalg.svd(local, full_matrices=False)
    if len(singular) < 3 or not singular[1] > 1e-6 * singular[0]:
        return None
    normal = rows[2]
    k = int(np.argmax(np.abs(normal)))
    if normal[k] < 0:
        normal = -normal
    if float(np.delete(np.abs(normal), k).max()) <= 1e-15:
        return np.asarray(np.eye(3)[k], dtype=np.float64)
    return np.asarray(normal, dtype=np.float64)


def _normal_of_line(local: NDArray[np.float64]) -> NDArray[np.float64]:
    """Some normal of a plane containing collinear points (local = centred)."""
    distances = np.einsum("ij,ij->i", local, local)
    far = local[int(np.argmax(distances))]
    if not float(distances.max()) > 0:
        return np.array([0.0, 0.0, 1.0])
    direction = far / np.linalg.norm(far)
    # Prefer the normal closest to +z, then +x, so that lines in axis planes stay simple.
    for axis in (np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])):
        candidate = axis - (axis @ direction) * direction
        if np.linalg.norm(candidate) > 1e-6:
            return np.asarray(candidate / np.linalg.norm(candidate), dtype=np.float64)
    raise AssertionError("unreachable: a direction is orthogonal to z or x")  # pragma: no cover


def _fit_operands(parts: Sequence[Operand], *, allow_degenerate: bool) -> Frame:
    coords = np.concatenate([c for c, _, _ in parts]) if parts else np.empty((0, 3))
    offsets = [np.zeros(1, dtype=np.int64)]
    start = 0
    for c, r, _ in parts:
        offsets.append(np.asarray(r[1:], dtype=np.int64) + start)
        start += len(c)
    return _fit(coords, np.concatenate(offsets), allow_degenerate=allow_degenerate)


def _worst_vertex_error(
    part: Operand,
    operand: OperandName | None,
    label: str | None,
    frame: Frame,
    tolerance: float,
    rtol: float,
    extent: float,
    against: str,
) -> InvalidGeometryError:
    coords, ring_offsets, polygon_offsets = part
    distances = np.abs(frame.distance(coords))
    index = int(np.argmax(distances))
    ring = int(np.searchsorted(ring_offsets, index, side="right")) - 1
    polygon = int(np.searchsorted(polygon_offsets, ring, side="right")) - 1
    ring_in_polygon = ring - int(polygon_offsets[polygon])
    vertex = index - int(ring_offsets[ring])
    return InvalidGeometryError(
        f"not coplanar: {float(distances[index]):.6g} off {against} "
        f"(tolerance {tolerance:.3g} = {rtol:g} x extent {extent:.6g})",
        kind="not_coplanar",
        label=label,
        operand=operand,
        polygon=polygon,
        ring=ring_in_polygon,
        vertex=vertex,
    )


def _diagnose(
    parts: Sequence[Operand],
    ids: Sequence[OperandName | None],
    labels: Sequence[str | None],
    joint: Frame,
    tolerance: float,
    rtol: float,
    extent: float,
) -> Frame:
    """Raise the most helpful error for operands that do not share a plane.

    Returns a frame only in the corner case where the joint fit was pulled off
    by rounding although every operand fits the first operand's own plane.
    """
    own: list[Frame | None] = []
    for part, operand, label in zip(parts, ids, labels, strict=True):
        coords = part[0]
        try:
            frame = _fit(coords, part[1], allow_degenerate=False)
        except InvalidGeometryError:
            own.append(None)  # collinear: it fits any plane through its line
            continue
        if len(coords) and float(np.abs(frame.distance(coords)).max()) > tolerance:
            against = "the plane of its own rings" if len(parts) > 1 else "the plane of the rings"
            raise _worst_vertex_error(part, operand, label, frame, tolerance, rtol, extent, against)
        own.append(frame)
    planar = [(i, f) for i, f in enumerate(own) if f is not None]
    if not planar:  # pragma: no cover - collinear operands always fit a joint frame
        raise _worst_vertex_error(
            parts[0], ids[0], labels[0], joint, tolerance, rtol, extent, "the plane"
        )
    first, base = planar[0]
    for i, part in enumerate(parts):
        if i == first or len(part[0]) == 0:
            continue
        distances = np.abs(base.distance(part[0]))
        if float(distances.max()) <= tolerance:
            continue
        name_a = labels[first] or operand_name(ids[first]) or f"operand {first}"
        name_b = labels[i] or operand_name(ids[i]) or f"operand {i}"
        other = own[i]
        if other is None:
            raise _worst_vertex_error(
                part, ids[i], labels[i], base, tolerance, rtol, extent, f"the plane of {name_a}"
            )
        cosine = min(1.0, abs(float(base.normal @ other.normal)))
        angle = math.degrees(math.acos(cosine))
        if angle < 1e-6:
            gap = float(np.abs(base.distance(other.origin[None, :]))[0])
            how = f"parallel planes {gap:.6g} apart"
        else:
            how = (
                f"the planes meet at {angle:.6g} degrees; {name_b} is up to "
                f"{float(distances.max()):.6g} off the plane of {name_a}"
            )
        raise InvalidGeometryError(
            f"{name_a} and {name_b} lie on different planes: {how} (tolerance {tolerance:.3g})",
            kind="different_planes",
            operand=ids[i],
        )
    return base
