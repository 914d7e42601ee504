"""The :class:`Shape` type: a polygonal region in 2D, or on a plane in 3D.

A Shape stores polygons in the flat layout of the kernel (``coords``,
``ring_offsets``, ``polygon_offsets``; see :mod:`geom.core.layout`). It is immutable,
but for the normal form it computes once and keeps.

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
import warnings
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geom.core import kernel, lift, locate, pipeline
from geom.core.checks import FILL_RULES, check_fill_rule, precision_grid
from geom.core.degenerate import degenerate_warning, located
from geom.core.layout import Operand, check_offsets, read_only, shoelace_area
from geom.errors import InvalidGeometryError
from geom.io import Layout, closed_layout, json_path, to_geojson
from geom.plane import Frame

if TYPE_CHECKING:
    import shapely

__all__ = [
    "FILL_RULES",
    "Shape",
    "check_fill_rule",
    "from_layout",
    "from_result",
    "is_normal_form",
    "kernel_problems",
    "normalize_input",
    "operand_of",
    "snap_rounded",
]

Polygon = list[NDArray[np.float64]]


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
        rings = check_offsets(ring_offsets, "ring_offsets", len(points))
        polygons = check_offsets(polygon_offsets, "polygon_offsets", len(rings) - 1)
        if frame is not None and points.shape[1] != 3:
            raise ValueError("a frame is only meaningful for 3D coords")
        if frame is not None and not isinstance(frame, Frame):
            raise TypeError(f"frame must be a geom.plane.Frame, got {type(frame).__name__}")
        self._init(
            read_only(np.ascontiguousarray(points)),
            read_only(rings),
            read_only(polygons),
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

    # ------------------------------------------------------------------ kernel side

    def _operand(self) -> Operand:
        """The rings as stored (world coordinates), as an operation reads them."""
        return Operand(
            self._coords,
            self._ring_offsets,
            self._polygon_offsets,
            fill_rule=None if self._normal_form is self else self._fill_rule,
            frame=self._frame,
            plane_coords=self._plane_coords,
            paths=self._paths,
        )

    def _normalize(self) -> list[kernel.DroppedRing]:
        """Compute the normal form (the union of the rings with nothing) and keep it;
        the rings it dropped as degenerate."""
        computed = pipeline.run("union_all", [self._operand()], [None], [None], None)
        self._normal_form = from_result(computed)
        return computed.overlay.dropped

    @property
    def plane_coordinates(self) -> NDArray[np.float64] | None:
        """For a 3D shape, the normalized rings' coordinates in its plane frame, ``(n, 2)``
        and aligned with :attr:`coords` (for a result, the kernel's exact answer in the
        plane, before the lift to 3D rounds it); ``None`` for a 2D shape.

        Examples
        --------
        >>> import geom
        >>> square = [[0, 0, 5], [1, 0, 5], [1, 1, 5], [0, 1, 5]]
        >>> flat = geom.shape({"type": "Polygon", "coordinates": [square]}).plane_coordinates
        >>> flat.shape
        (4, 2)
        >>> triangle = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}
        >>> geom.shape(triangle).plane_coordinates is None
        True
        """
        if self.dimension == 2:
            return None
        normal = self._normalized()
        if normal._plane_coords is not None:
            return normal._plane_coords
        frame = normal.frame
        if frame is None or not len(normal._coords):
            return np.empty((0, 2))
        return lift.flatten(normal._coords, frame)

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
        return Layout(
            self._coords, self._ring_offsets, self._polygon_offsets, tuple(self._paths or ())
        )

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
            self._normalize()
        assert self._normal_form is not None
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
        return not kernel_problems(self, False).problems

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
            normal._area = shoelace_area(plane, normal._ring_offsets)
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
        computed = snap_rounded(self, precision)
        if computed is None:
            return self
        dropped = [(d.operand, d.polygon, d.ring) for d in computed.overlay.dropped]
        warning = degenerate_warning(dropped, located(dropped, [None], [None], [self._operand()]))
        if warning is not None:
            # warn() -> at_precision() -> stacklevel frames -> the line to blame
            warnings.warn(warning, stacklevel=1 + stacklevel)
        return from_result(computed)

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


def from_layout(layout: Layout, fill_rule: str | None) -> Shape:
    """An input Shape of parsed rings (kept as given, with their JSON paths).

    Examples
    --------
    >>> from geom.io import parse_geojson
    >>> given = from_layout(parse_geojson(
    ...     {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}), None)
    >>> given.path_of(0, 0), given.area
    (['coordinates', 0], 0.5)
    """
    shape = Shape.__new__(Shape)
    shape._init(
        read_only(layout.coords),
        read_only(layout.ring_offsets),
        read_only(layout.polygon_offsets),
        fill_rule=fill_rule,
        paths=layout.polygon_paths,
    )
    return shape


def from_result(computed: pipeline.Computed) -> Shape:
    """The Shape of a kernel result (2D plane coordinates, lifted when it has a frame).

    Examples
    --------
    >>> square = Operand(np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]), np.array([0, 4]),
    ...                  np.array([0, 1]))
    >>> result = from_result(pipeline.run("union_all", [square], [None], [None], None))
    >>> result.area, is_normal_form(result)
    (1.0, True)
    """
    overlay, frame = computed.overlay, computed.frame
    plane = read_only(np.ascontiguousarray(overlay.coords, dtype=np.float64).reshape(-1, 2))
    world = plane if frame is None else read_only(frame.lift(plane))
    shape = Shape.__new__(Shape)
    shape._init(
        world,
        read_only(np.asarray(overlay.ring_offsets, dtype=np.int64)),
        read_only(np.asarray(overlay.polygon_offsets, dtype=np.int64)),
        frame=frame,
        grid_unit=float(overlay.grid_unit),
        normalized=True,
        plane_coords=plane if frame is not None else None,
    )
    return shape


def operand_of(shape: Shape) -> Operand:
    """``shape``'s rings as stored, as an operation reads them.

    Examples
    --------
    >>> square = Shape(np.array([[0, 0], [1, 0], [1, 1]]), [0, 3], [0, 1], fill_rule="nonzero")
    >>> operand_of(square).fill_rule, len(operand_of(square).coords)
    ('nonzero', 3)
    """
    return shape._operand()


def is_normal_form(shape: Shape) -> bool:
    """Whether ``shape`` is its own normal form (a result of an operation).

    Examples
    --------
    >>> is_normal_form(Shape(np.array([[0, 0], [1, 0], [1, 1]]), [0, 3], [0, 1]))
    False
    """
    return shape._normal_form is shape


def normalize_input(shape: Shape) -> list[kernel.DroppedRing]:
    """Compute ``shape``'s normal form now (kept for every geometric view of it), and
    return the rings it dropped as degenerate.

    Examples
    --------
    >>> needle = Shape(np.array([[0, 0], [1, 0], [2, 0]]), [0, 3], [0, 1])
    >>> normalize_input(needle), needle.is_empty
    ([DroppedRing(operand=0, polygon=0, ring=0)], True)
    """
    return shape._normalize()


def kernel_problems(
    shape: Shape, rfc7946: bool, max_problems: int | None = None
) -> kernel.Validation:
    """The kernel's validator on the rings as given (a 3D shape in its plane).

    Examples
    --------
    >>> bowtie = Shape(np.array([[0, 0], [2, 2], [2, 0], [0, 2]]), [0, 4], [0, 1])
    >>> sorted({problem.kind for problem in kernel_problems(bowtie, False).problems})
    ['self_intersection']
    """
    operand = shape._operand()
    coords = operand.coords
    if shape.dimension == 3:
        if operand.plane_coords is not None:
            coords = operand.plane_coords
        elif len(coords):
            frame = shape.frame
            assert frame is not None  # a 3D shape with vertices has one (or raised)
            coords = lift.flatten(coords, frame)
        else:
            coords = np.empty((0, 2))
    # GeoJSON rings keep their closing position; other layouts store rings open.
    closed = rfc7946 and operand.paths is not None
    arrays = (np.ascontiguousarray(coords), operand.ring_offsets, operand.polygon_offsets)
    try:
        return kernel.validate(arrays, rfc7946, closed, max_problems)
    except InvalidGeometryError as error:
        locate.locate(error, [operand], [None], [None])
        raise


def snap_rounded(shape: Shape, precision: int) -> pipeline.Computed | None:
    """``shape`` computed again on the grid ``10**-precision``: snap-rounded and re-noded.

    The result is valid and its coordinates are the ones to write: the short decimals
    of at most ``precision`` places, but for the rare vertices the kernel's last
    re-node adds or moves by a few ulps (see docs/robustness.md). ``None`` when the
    shape stays as it is: a 3D shape (its grid lives in its plane, not in the written
    coordinates), and a shape whose largest coordinate is ``2**59`` grid units or
    more (the kernel's grid cannot hold it, and ``float64`` is coarser than
    ``10**-precision`` there anyway).

    Examples
    --------
    >>> square = Shape(np.array([[0, 0], [1.04, 0], [1, 1], [0, 1]]), [0, 4], [0, 1])
    >>> snap_rounded(square, 1).overlay.coords.max(axis=0).tolist()
    [1.0, 1.0]
    """
    grid = precision_grid(precision)
    coords = shape._coords
    too_fine = len(coords) > 0 and float(np.abs(coords).max()) / grid >= 2.0**59
    if shape.dimension == 3 or too_fine:
        return None
    return pipeline.run("union_all", [shape._operand()], [None], [None], grid)
