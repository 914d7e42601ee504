"""The :class:`Shape` type: a polygonal region in 2D, or on a plane in 3D.

A Shape stores polygons in the flat layout of the kernel (``coords``,
``ring_offsets``, ``polygon_offsets``; see :mod:`geom.io`). It is immutable.

There are two kinds of Shape, and they behave the same from the outside:

* **results** of :func:`geom.union` and the other operations: valid OGC
  MultiPolygons, shells counter-clockwise and holes clockwise (RFC 7946), no
  repeated or collinear-redundant vertices, with the ``grid_unit`` they were
  computed on;
* **inputs** built by :func:`geom.shape` or the constructor: the rings exactly
  as given (open or closed, any winding, possibly overlapping), with an optional
  ``fill_rule``. Every geometric view of an input (``area``, ``bounds``,
  ``polygons``, ``__geo_interface__``, ...) is taken of its *normalized* form,
  which the kernel computes once, as the union of the input with nothing: on
  first use, or at once when :func:`geom.shape` checks the rings for degenerate
  ones (its default ``on_degenerate="warn"``). Operations read the rings as given.

Fill rules (``fill_rule``):

``None`` (default)
    Polygon structure: each polygon is its exterior ring minus its holes, and
    the polygons are unioned. Winding does not matter.
``"evenodd"``, ``"nonzero"``, ``"positive"``, ``"negative"``
    All rings of the shape are one set of closed paths with their orientation
    kept (counter-clockwise counts +1, clockwise -1); a point is inside when its
    winding number is odd, non-zero, positive or negative respectively.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geom.io import Layout, closed_layout, json_path, to_geojson
from geom.plane import Frame

if TYPE_CHECKING:
    import shapely

__all__ = ["FILL_RULES", "Shape", "check_fill_rule"]

FILL_RULES = ("evenodd", "nonzero", "positive", "negative")
"""The explicit fill rules; ``None`` means polygon structure."""

Polygon = list[NDArray[np.float64]]


def check_fill_rule(fill_rule: object) -> str | None:
    """Return a valid fill rule or raise ``ValueError`` naming the allowed values.

    Examples
    --------
    >>> check_fill_rule("evenodd") is None, check_fill_rule(None)
    (False, None)
    >>> check_fill_rule("odd")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: fill_rule must be None or one of 'evenodd', 'nonzero', ...; got 'odd'
    """
    if fill_rule is None or (isinstance(fill_rule, str) and fill_rule in FILL_RULES):
        return fill_rule
    allowed = ", ".join(repr(rule) for rule in FILL_RULES)
    raise ValueError(f"fill_rule must be None or one of {allowed}; got {fill_rule!r}")


def _read_only(array: NDArray[Any]) -> NDArray[Any]:
    array.setflags(write=False)
    return array


class Shape:
    """A polygonal region: polygons with holes, in 2D or on a plane in 3D.

    Most code gets Shapes from :func:`geom.shape` or from the operations; the
    constructor takes the flat layout directly.

    Parameters
    ----------
    coords : array_like, shape (n, 2) or (n, 3)
        Every ring's vertices, ring after ring. Rings may be open or closed.
    ring_offsets : array_like of int, shape (R + 1,)
        Ring ``r`` is ``coords[ring_offsets[r]:ring_offsets[r + 1]]``.
    polygon_offsets : array_like of int, shape (P + 1,)
        Polygon ``p`` is rings ``polygon_offsets[p]:polygon_offsets[p + 1]``,
        its shell first.
    fill_rule : {None, "evenodd", "nonzero", "positive", "negative"}
        How the rings define the region (see the module docs).
    frame : Frame, optional
        For 3D coords: the plane they lie on (otherwise it is fitted when needed).

    Examples
    --------
    >>> import numpy as np
    >>> square = Shape(np.array([[0, 0], [1, 0], [1, 1], [0, 1]]), [0, 4], [0, 1])
    >>> square.area, square.bounds
    (1.0, (0.0, 0.0, 1.0, 1.0))
    >>> square
    <Shape 2D: 1 polygon, 0 holes, 4 vertices, area 1>
    """

    __slots__ = (
        "_area",
        "_coords",
        "_fill_rule",
        "_frame",
        "_grid_unit",
        "_normal_form",
        "_paths",
        "_plane_coords",
        "_polygon_offsets",
        "_ring_offsets",
    )

    _coords: NDArray[np.float64]
    _ring_offsets: NDArray[np.int64]
    _polygon_offsets: NDArray[np.int64]
    _fill_rule: str | None
    _frame: Frame | None
    _grid_unit: float | None
    _normal_form: Shape | None
    _paths: tuple[tuple[str | int, ...], ...] | None
    _plane_coords: NDArray[np.float64] | None
    _area: float | None

    def __init__(
        self,
        coords: ArrayLike,
        ring_offsets: ArrayLike,
        polygon_offsets: ArrayLike,
        *,
        fill_rule: str | None = None,
        frame: Frame | None = None,
    ) -> None:
        points = np.array(coords, dtype=np.float64)  # a private copy
        if points.size == 0:
            points = points.reshape(0, points.shape[1] if points.ndim == 2 else 2)
        if points.ndim != 2 or points.shape[1] not in (2, 3):
            raise ValueError(f"coords must have shape (n, 2) or (n, 3), got {points.shape}")
        rings = _offsets(ring_offsets, "ring_offsets", len(points))
        polygons = _offsets(polygon_offsets, "polygon_offsets", len(rings) - 1)
        if frame is not None and points.shape[1] != 3:
            raise ValueError("a frame is only meaningful for 3D coords")
        if frame is not None and not isinstance(frame, Frame):
            raise TypeError(f"frame must be a geom.plane.Frame, got {type(frame).__name__}")
        self._init(
            _read_only(np.ascontiguousarray(points)),
            _read_only(rings),
            _read_only(polygons),
            fill_rule=check_fill_rule(fill_rule),
            frame=frame,
        )

    def _init(
        self,
        coords: NDArray[np.float64],
        ring_offsets: NDArray[np.int64],
        polygon_offsets: NDArray[np.int64],
        *,
        fill_rule: str | None = None,
        frame: Frame | None = None,
        grid_unit: float | None = None,
        normalized: bool = False,
        plane_coords: NDArray[np.float64] | None = None,
        paths: tuple[tuple[str | int, ...], ...] | None = None,
    ) -> None:
        self._coords = coords
        self._ring_offsets = ring_offsets
        self._polygon_offsets = polygon_offsets
        self._fill_rule = fill_rule
        self._frame = frame
        self._grid_unit = grid_unit
        self._normal_form = self if normalized else None
        self._plane_coords = plane_coords
        self._paths = paths
        self._area = None

    # ------------------------------------------------------------------ building

    @classmethod
    def _from_layout(cls, layout: Layout, fill_rule: str | None) -> Shape:
        shape = cls.__new__(cls)
        shape._init(
            _read_only(layout.coords),
            _read_only(layout.ring_offsets),
            _read_only(layout.polygon_offsets),
            fill_rule=fill_rule,
            paths=layout.polygon_paths,
        )
        return shape

    @classmethod
    def _from_result(
        cls,
        coords: NDArray[np.float64],
        ring_offsets: NDArray[np.int64],
        polygon_offsets: NDArray[np.int64],
        grid_unit: float,
        frame: Frame | None = None,
    ) -> Shape:
        """Wrap a kernel result (2D plane coordinates, lifted when a frame is given)."""
        plane = _read_only(np.ascontiguousarray(coords, dtype=np.float64).reshape(-1, 2))
        world = plane if frame is None else _read_only(frame.lift(plane))
        shape = cls.__new__(cls)
        shape._init(
            world,
            _read_only(np.asarray(ring_offsets, dtype=np.int64)),
            _read_only(np.asarray(polygon_offsets, dtype=np.int64)),
            frame=frame,
            grid_unit=float(grid_unit),
            normalized=True,
            plane_coords=plane if frame is not None else None,
        )
        return shape

    # ------------------------------------------------------------------ kernel side

    @property
    def _is_normalized(self) -> bool:
        return self._normal_form is self

    @property
    def _kernel_fill(self) -> str | None:
        return None if self._is_normalized else self._fill_rule

    def _layout(self) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]:
        """The rings as stored (world coordinates)."""
        return (self._coords, self._ring_offsets, self._polygon_offsets)

    @property
    def input_layout(self) -> Layout:
        """The rings as given (not normalized), in the flat layout, with the JSON path
        of each polygon when the shape was read from GeoJSON.

        :attr:`coords` and the offsets are the normalized region's; this is what the
        shape was made from, as errors and :func:`geom.validate` index it.

        Examples
        --------
        >>> import geom
        >>> bowtie = [[0, 0], [2, 2], [2, 0], [0, 2]]
        >>> given = geom.shape({"type": "Polygon", "coordinates": [bowtie]}).input_layout
        >>> len(given.coords), given.ring_offsets.tolist(), given.polygon_paths
        (4, [0, 4], (('coordinates',),))
        """
        coords, ring_offsets, polygon_offsets = self._layout()
        return Layout(coords, ring_offsets, polygon_offsets, tuple(self._paths or ()))

    def path_of(
        self, polygon: int | None, ring: int | None = None, vertex: int | None = None
    ) -> list[str | int] | None:
        """JSON location of a polygon, ring or vertex of the GeoJSON this came from.

        Indices are those of the rings as given (as in errors and
        :func:`geom.validate`); ``None`` when the shape was not read from GeoJSON.

        Examples
        --------
        >>> import geom
        >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
        >>> geom.shape({"type": "MultiPolygon", "coordinates": [[square]]}).path_of(0, 0, 2)
        ['coordinates', 0, 0, 2]
        """
        return json_path(self._paths or (), polygon, ring, vertex)

    def _normalized(self) -> Shape:
        if self._normal_form is None:
            from geom import _overlay  # here: _overlay imports this module

            self._normal_form = _overlay.normalize(self).shape
        return self._normal_form

    # ------------------------------------------------------------------ properties

    @property
    def fill_rule(self) -> str | None:
        """The fill rule the rings are read with (``None`` for results)."""
        return self._fill_rule

    @property
    def grid_unit(self) -> float | None:
        """Spacing of the integer grid a result was computed on (``None`` for inputs)."""
        return self._grid_unit

    @property
    def frame(self) -> Frame | None:
        """The plane frame of a 3D shape; None in 2D.

        Results carry the frame they were computed in; for an input it is the
        frame given to the constructor, or else fitted on first use (which
        raises :class:`~geom.errors.InvalidGeometryError` when the rings are not
        coplanar).
        """
        if self._frame is None and self.dimension == 3:
            return self._normalized()._frame
        return self._frame

    @property
    def dimension(self) -> int:
        """2 for planar shapes, 3 for shapes on a plane in 3D."""
        return int(self._coords.shape[1])

    @property
    def coords(self) -> NDArray[np.float64]:
        """Vertices of the normalized shape, ring after ring, rings open (read-only)."""
        return self._normalized()._coords

    @property
    def ring_offsets(self) -> NDArray[np.int64]:
        """Ring offsets of the normalized shape into :attr:`coords` (read-only)."""
        return self._normalized()._ring_offsets

    @property
    def polygon_offsets(self) -> NDArray[np.int64]:
        """Polygon offsets of the normalized shape into its rings (read-only)."""
        return self._normalized()._polygon_offsets

    @property
    def is_valid(self) -> bool:
        """Whether the rings as given form a valid OGC MultiPolygon.

        Decided exactly by the kernel's validator; :func:`geom.validate` lists
        the reasons. Results of operations are always valid; an input Shape
        (rings as given, whatever its fill rule) may not be.

        Examples
        --------
        >>> import geom
        >>> bowtie = {"type": "Polygon", "coordinates": [[[0, 0], [2, 2], [2, 0], [0, 2]]]}
        >>> geom.shape(bowtie, fill_rule="evenodd").is_valid
        False
        >>> geom.union(bowtie, bowtie, fill_rule="evenodd").is_valid
        True
        """
        from geom import _overlay  # here: _overlay imports this module

        return not _overlay.validate(self, False)

    @property
    def is_empty(self) -> bool:
        """True when the region has no area (no polygons)."""
        if len(self._coords) == 0:
            return True
        return len(self._normalized()._polygon_offsets) <= 1

    @property
    def area(self) -> float:
        """Area of the region (measured in its plane for 3D shapes).

        Examples
        --------
        >>> import geom
        >>> geom.shape({"type": "Polygon", "coordinates": [
        ...     [[0, 0], [4, 0], [4, 4], [0, 4]], [[1, 1], [1, 3], [3, 3], [3, 1]]]}).area
        12.0
        """
        normal = self._normalized()
        if normal._area is None:
            plane = normal._plane_coords if normal._plane_coords is not None else normal._coords
            normal._area = _area(plane, normal._ring_offsets)
        return normal._area

    @property
    def bounds(self) -> tuple[float, ...]:
        """``(minx, miny, maxx, maxy)``, or ``(minx, miny, minz, maxx, maxy, maxz)`` in 3D.

        All NaN for an empty shape.
        """
        coords = self._normalized()._coords
        dim = self.dimension
        if len(coords) == 0:
            return (math.nan,) * (2 * dim)
        low = coords.min(axis=0)
        high = coords.max(axis=0)
        return tuple(float(v) for v in (*low, *high))

    @property
    def vertex_count(self) -> int:
        """Number of vertices of the normalized shape (rings open)."""
        return len(self._normalized()._coords)

    @property
    def polygons(self) -> list[Polygon]:
        """The polygons, each a list of open rings (shell first) as read-only arrays.

        Examples
        --------
        >>> import geom
        >>> [ring.tolist() for ring in geom.shape(
        ...     {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
        ... ).polygons[0]]
        [[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]]
        """
        normal = self._normalized()
        coords, rings, polygons = normal._coords, normal._ring_offsets, normal._polygon_offsets
        return [
            [
                coords[int(rings[r]) : int(rings[r + 1])]
                for r in range(int(polygons[p]), int(polygons[p + 1]))
            ]
            for p in range(len(polygons) - 1)
        ]

    def __len__(self) -> int:
        """Number of polygons."""
        return len(self._normalized()._polygon_offsets) - 1

    def __iter__(self) -> Iterator[Polygon]:
        """Iterate over the polygons (see :attr:`polygons`)."""
        return iter(self.polygons)

    # ------------------------------------------------------------------ output

    @property
    def __geo_interface__(self) -> dict[str, Any]:
        """GeoJSON MultiPolygon mapping: closed rings, RFC 7946 winding."""
        return self.to_geojson()

    def to_geojson(self, precision: int | None = None) -> dict[str, Any]:
        """The shape as a GeoJSON MultiPolygon mapping.

        Parameters
        ----------
        precision : int, optional
            Write the shape computed again on the grid ``10**-precision``: its
            rings snap-rounded to that grid and re-noded by the kernel, never
            rounded after the fact, so the output is valid and its area is that
            of the coordinates written (:meth:`at_precision` gives that shape).
            Coordinates have at most ``precision`` decimals, but for the rare
            vertices the kernel's last re-node adds or moves by a few ulps where
            the decimals alone would make rings cross. Rings that collapse
            disappear with a :class:`~geom.DegenerateGeometryWarning`. 3D shapes
            are rounded as they are (their grid is in their plane).

        Returns
        -------
        dict
            Closed rings; shells counter-clockwise, holes clockwise (RFC 7946).

        Examples
        --------
        >>> import geom
        >>> triangle = geom.shape({"type": "Polygon", "coordinates": [[[0, 0], [0, 1], [1, 0]]]})
        >>> out = triangle.to_geojson()  # closed, and counter-clockwise now
        >>> out["type"], out["coordinates"]
        ('MultiPolygon', [[[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]]])

        At one decimal the sliver's tip lands on the square's corner, which the
        result then has as a vertex; the area is that of the written rings:

        >>> sliver = geom.shape({"type": "MultiPolygon", "coordinates": [
        ...     [[[0, 0], [1, 0], [1, 1], [0, 1]]],
        ...     [[[1.04, 1.02], [2, 1.3], [2, 1.7]]]]})
        >>> out = sliver.to_geojson(precision=1)
        >>> out["coordinates"][1]
        [[[1.0, 1.0], [2.0, 1.3], [2.0, 1.7], [1.0, 1.0]]]
        >>> round(sliver.at_precision(1).area, 12)
        1.2
        """
        normal = self._normalized()
        if precision is not None and self.dimension == 2:
            normal = self.at_precision(precision, stacklevel=2)
            precision = None
        return to_geojson(
            normal._coords, normal._ring_offsets, normal._polygon_offsets, precision=precision
        )

    def at_precision(self, precision: int, *, stacklevel: int = 1) -> Shape:
        """The shape computed again on the grid ``10**-precision``: what
        ``to_geojson(precision=precision)`` writes.

        Snap rounding to that grid and re-noding, in the kernel: valid, with
        coordinates of at most ``precision`` decimals (but for the rare vertices a
        re-node adds, a few ulps from the grid), and :attr:`area` the area of those
        coordinates. A ring that collapses at that precision disappears with a
        :class:`~geom.DegenerateGeometryWarning`. A 3D shape is returned as it is.

        Examples
        --------
        >>> import geom
        >>> thin = geom.shape({"type": "MultiPolygon", "coordinates": [
        ...     [[[0, 0], [1, 0], [1, 1], [0, 1]]], [[[3, 0], [3.04, 0], [3, 2]]]]})
        >>> import warnings
        >>> with warnings.catch_warnings(record=True) as caught:
        ...     warnings.simplefilter("always")
        ...     snapped = thin.at_precision(1)
        >>> snapped.area, len(snapped), caught[0].category.__name__
        (1.0, 1, 'DegenerateGeometryWarning')
        """
        from geom import _overlay  # the kernel seam imports this module

        return _overlay.at_precision(self, precision).result(depth=stacklevel)

    def to_shapely(self) -> shapely.MultiPolygon:
        """The shape as a ``shapely.MultiPolygon`` (with z for 3D shapes).

        Requires shapely (``pip install 'geom[shapely]'``).

        Examples
        --------
        >>> import geom
        >>> triangle = geom.shape({"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]})
        >>> triangle.to_shapely().wkt
        'MULTIPOLYGON (((0 0, 1 0, 1 1, 0 0)))'
        """
        try:
            import shapely  # optional dependency
        except ImportError as error:  # pragma: no cover - shapely is a test dependency
            raise ImportError(
                "Shape.to_shapely needs shapely: pip install 'geom[shapely]'"
            ) from error
        normal = self._normalized()
        if len(normal._polygon_offsets) <= 1:
            return shapely.MultiPolygon()
        points, ring_offsets = closed_layout(normal._coords, normal._ring_offsets)
        parts = np.array([0, len(normal._polygon_offsets) - 1], dtype=np.int64)
        (result,) = shapely.from_ragged_array(
            shapely.GeometryType.MULTIPOLYGON,
            np.ascontiguousarray(points),
            (ring_offsets, normal._polygon_offsets, parts),
        )
        assert isinstance(result, shapely.MultiPolygon)
        return result

    def __repr__(self) -> str:
        normal = self._normalized()
        polygons = len(normal._polygon_offsets) - 1
        holes = len(normal._ring_offsets) - 1 - polygons
        vertices = len(normal._coords)
        return (
            f"<Shape {self.dimension}D: {polygons} polygon{'' if polygons == 1 else 's'}, "
            f"{holes} hole{'' if holes == 1 else 's'}, {vertices} vertices, "
            f"area {self.area:.12g}>"
        )


def _offsets(values: ArrayLike, name: str, end: int) -> NDArray[np.int64]:
    array = np.array(values, dtype=np.int64).reshape(-1)
    if len(array) == 0 or array[0] != 0:
        raise ValueError(f"{name} must start with 0")
    if array[-1] != end:
        raise ValueError(f"{name} must end with {end}, got {int(array[-1])}")
    # Slices, not np.diff: this runs for every Shape built, and np.diff's overhead was a
    # tenth of a boolean call on a pair of 100-vertex stars.
    if (array[1:] < array[:-1]).any():
        raise ValueError(f"{name} must be non-decreasing")
    return array


def _area(coords: NDArray[np.float64], ring_offsets: NDArray[np.int64]) -> float:
    """Signed shoelace sum over all rings (shells CCW, holes CW: holes subtract).

    Each ring is measured about its first vertex, which keeps the products small
    when the shape is far from the origin. Huge coordinates are first scaled by a
    power of two (exact), so that only a truly unrepresentable area overflows, to
    ``inf`` rather than ``nan``.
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
