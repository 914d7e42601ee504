"""geom: robust polygon boolean operations in 2D and on planes in 3D.

Union, intersection, difference and xor of polygons with holes and
multi-part polygons, computed by a Rust kernel on an integer grid with exact
predicates.

Operands are anything :func:`shape` accepts: GeoJSON mappings (Polygon,
MultiPolygon, GeometryCollection, Feature, FeatureCollection), GeoJSON text,
a ``pathlib.Path`` to a GeoJSON file, objects with ``__geo_interface__``
(shapely geometries), and :class:`Shape`; :func:`read` reads a file of any
format (GeoJSON, and with ``geom[formats]`` Shapefile, GeoPackage,
FlatGeobuf, GeoParquet) as one shape.
Results are :class:`Shape` objects: valid OGC MultiPolygons with RFC 7946
winding (shells counter-clockwise, holes clockwise).

Fill rules
----------
``fill_rule=None`` (the default) reads polygon structure: each polygon is its
exterior minus its holes, the polygons are unioned, and winding does not
matter. ``"evenodd"``, ``"nonzero"``, ``"positive"`` and ``"negative"`` read
all rings of an operand as one set of closed paths with their orientation kept
(counter-clockwise counts +1): a point is inside when its winding number is
odd, non-zero, positive or negative. An operation's ``fill_rule`` applies to
the operands that are not already :class:`Shape` objects; a Shape keeps the
fill rule it was made with (results of operations have none: they are already
valid polygons).

3D
--
Operands whose positions have three coordinates must be coplanar (within
``1e-9`` of their extent); they are projected into a :class:`geom.plane.Frame`,
clipped in 2D, and the result is lifted back onto the plane. Mixing 2D and 3D
operands is an error.

Examples
--------
>>> import geom
>>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]]}
>>> b = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]]]}
>>> geom.intersection(a, b).area
0.5
>>> geom.union(a, b).bounds
(0.0, 0.0, 1.5, 1.0)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geom import curves, intervals, plane
from geom.core import (
    ALIASES,
    FILL_RULES,
    ON_DEGENERATE,
    OPERATIONS,
    PROBLEM_KINDS,
    DegenerateRing,
    OnDegenerate,
    Outcome,
    Problem,
    Problems,
    Shape,
    check_limit,
    check_operation,
    operations,
)
from geom.errors import (
    DegenerateGeometryWarning,
    GeoJSONError,
    GeomError,
    InvalidGeometryError,
    KernelError,
)
from geom.formats import read

try:
    __version__ = version("geom")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"

__all__ = [
    "ALIASES",
    "FILL_RULES",
    "ON_DEGENERATE",
    "OPERATIONS",
    "PROBLEM_KINDS",
    "DegenerateGeometryWarning",
    "DegenerateRing",
    "GeoJSONError",
    "GeomError",
    "InvalidGeometryError",
    "KernelError",
    "Outcome",
    "Problem",
    "Problems",
    "Shape",
    "__version__",
    "boolean",
    "boolean_each",
    "boolean_each_outcome",
    "boolean_outcome",
    "curves",
    "difference",
    "dissolve",
    "intersection",
    "intervals",
    "operation_name",
    "overlay",
    "path",
    "plane",
    "read",
    "shape",
    "symmetric_difference",
    "union",
    "union_all",
    "union_all_outcome",
    "validate",
    "xor",
]


def shape(obj: Any, *, fill_rule: str | None = None, on_degenerate: OnDegenerate = "warn") -> Shape:
    """Make a :class:`Shape` from GeoJSON or a geometry object.

    Parameters
    ----------
    obj : mapping, str, bytes, object with ``__geo_interface__``, or Shape
        A Polygon, MultiPolygon, GeometryCollection of those, Feature or
        FeatureCollection (all polygons of all features form one shape); as a
        mapping, JSON text, a shapely geometry, or any ``__geo_interface__``
        object. Rings may be open or closed, in any winding. A Shape is
        returned unchanged.
    fill_rule : {None, "evenodd", "nonzero", "positive", "negative"}
        How the rings define the region; ignored when ``obj`` is a Shape.
    on_degenerate : {"warn", "raise", "ignore"}
        What to do about rings that bound nothing (fewer than three distinct
        points on the grid, or all on one line): warn and drop them, raise, or
        drop them quietly. With ``"warn"`` or ``"raise"`` the rings are checked
        now, by computing the normalized form that :attr:`Shape.area` and the
        other views read (so an error such as 3D rings that are not coplanar
        is raised here too); ``"ignore"`` defers all of that to first use.

    Returns
    -------
    Shape

    Raises
    ------
    GeoJSONError
        ``obj`` is not polygonal GeoJSON (``error.path`` says where).
    InvalidGeometryError
        A coordinate is not finite, or 2D and 3D positions are mixed, or 3D
        rings are not coplanar; with ``on_degenerate="raise"``, a degenerate
        ring (its ``polygon``, ``ring`` and ``path``).
    ValueError
        ``fill_rule`` or ``on_degenerate`` is not one of the allowed values.

    Warns
    -----
    DegenerateGeometryWarning
        With ``on_degenerate="warn"``: rings that bound nothing were dropped.

    Examples
    --------
    >>> import geom
    >>> square = geom.shape({"type": "Polygon",
    ...                      "coordinates": [[[0, 0], [0, 1], [1, 1], [1, 0]]]})
    >>> square.area, len(square)
    (1.0, 1)
    >>> bowtie = {"type": "Polygon", "coordinates": [[[0, 0], [2, 2], [2, 0], [0, 2]]]}
    >>> geom.shape(bowtie, fill_rule="evenodd").area
    2.0
    >>> needle = {"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [2, 2]]]}
    >>> geom.shape(needle, on_degenerate="ignore").is_empty
    True
    >>> geom.shape(needle, on_degenerate="raise")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geom.errors.InvalidGeometryError: polygon 0, ring 0 (coordinates[0]): degenerate ring (...)
    """
    return operations.shape(obj, fill_rule, on_degenerate).result()


def boolean(
    op: str,
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: OnDegenerate = "warn",
    tolerance: float | None = None,
    threads: int | None = None,
    chords: str = "on_curve",
) -> Shape:
    """Apply the boolean operation named ``op`` to ``a`` and ``b``.

    Parameters
    ----------
    op : {"union", "intersection", "difference", "xor", "symmetric_difference"}
        The operation.
    a, b : shape-like
        Anything :func:`shape` accepts.
    fill_rule : {None, "evenodd", "nonzero", "positive", "negative"}
        Fill rule for the operands that are not already Shapes.
    grid_size : float, optional
        Spacing of the integer grid the operation is computed on. By default
        a power-of-two grid fitted to the operands' joint extent (about
        ``2**-60`` of its largest coordinate, seven bits finer than float64
        there), so every input coordinate within a factor ``2**-7`` of the
        largest is exact on it and the result is as exact as float64 allows.
    on_degenerate : {"warn", "raise", "ignore"}
        What to do about input rings that bound nothing on the grid (fewer
        than three distinct points, or all on one line): drop them with a
        :class:`DegenerateGeometryWarning`, raise
        :class:`InvalidGeometryError` naming the first one, or drop them
        quietly.
    tolerance : float, optional
        For curved operands (:func:`path`, :mod:`geom.curves` shapes, or
        ``{"type": "Path", "d": ...}`` mappings): the largest distance between
        a curve and the chords it is flattened to, absolute, in coordinate
        units; default ``geom.curves.DEFAULT_TOLERANCE`` (``1e-3``). See
        :func:`geom.curves.boolean` for the area bound and the flattening
        report.
    threads : int, optional
        How many threads a large operation may use: from 2**15 vertices (both
        operands together) on, its grid conversion and the sort and lookup
        of rounded input vertices run over them; smaller operations run on
        one. By default the ``GEOM_THREADS`` environment setting (read only by
        operations that large), else every core. The answer is the same, bit
        for bit, on any number of threads. Curved operands run on one thread.
    chords : {"on_curve", "balanced"}
        For curved operands: vertices on the curves, or moved off them (still
        within ``tolerance``) so that the chords' area errors cancel (see
        :func:`geom.curves.boolean`).

    Returns
    -------
    Shape

    Raises
    ------
    ValueError
        ``op``, ``fill_rule`` or ``on_degenerate`` is not an allowed value,
        ``grid_size`` is not a positive finite number, or ``threads`` (or,
        for a large operation, ``GEOM_THREADS``) is not a positive integer.
    GeoJSONError, InvalidGeometryError
        An operand is not usable (see :func:`shape`); 3D operands are not
        coplanar; one operand is 2D and the other 3D; a coordinate is too
        large for the grid; with ``on_degenerate="raise"``, a degenerate ring
        (``error.operand``, ``polygon``, ``ring`` and ``path`` say which).

    Warns
    -----
    DegenerateGeometryWarning
        With ``on_degenerate="warn"``: some input rings had fewer than three
        distinct points on the grid (or all their points on one line) and
        were dropped.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> b = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]]]}
    >>> geom.boolean("xor", a, b).area
    1.0
    >>> geom.boolean("xor", a, b, threads=2).area
    1.0
    >>> sliver = {"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0]]]}
    >>> geom.boolean("union", a, sliver, on_degenerate="ignore").area
    1.0
    >>> geom.boolean("union", a, sliver, on_degenerate="raise")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geom.errors.InvalidGeometryError: operand b, polygon 0, ring 0 (coordinates[0]): degenerate ...
    """
    return _boolean(
        op, a, b, fill_rule, grid_size, on_degenerate, tolerance, threads, chords
    ).result()


def boolean_each(
    op: str,
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: OnDegenerate = "warn",
    threads: int | None = None,
) -> list[Shape] | NDArray[np.object_]:
    """Apply ``op`` to every pair ``(a[i], b[i])``, in the kernel, over threads.

    The vectorized form of :func:`boolean`, like shapely 2's functions: each
    result is the one ``geom.boolean(op, a[i], b[i])`` gives, coordinate for
    coordinate, whatever the number of threads. The pairs run in the kernel
    without the GIL, spread over ``threads`` threads.

    Parameters
    ----------
    op : {"union", "intersection", "difference", "xor", "symmetric_difference"}
        The operation.
    a, b : sequence of shape-like, or shape-like
        Lists, tuples or 1-D numpy object arrays of anything :func:`shape`
        accepts, of one length; a single shape (or a sequence of one) is paired
        with every element of the other side. At least one side must be a
        sequence.
    fill_rule, grid_size, on_degenerate
        As in :func:`boolean`, for every pair.
    threads : int, optional
        How many threads to use. By default the ``GEOM_THREADS`` environment
        setting, and without it every core this process may run on.

    Returns
    -------
    list of Shape, or numpy object array of Shape
        One result per pair, in order; a numpy array when ``a`` or ``b`` was one.

    Raises
    ------
    ValueError
        As :func:`boolean`; the lengths of ``a`` and ``b`` differ (and neither is
        1); ``threads`` or ``GEOM_THREADS`` is not a positive integer.
    TypeError
        Neither ``a`` nor ``b`` is a sequence.
    GeoJSONError, InvalidGeometryError
        As :func:`boolean`, for the first pair that fails: ``error.context`` is
        ``"element i"``, and ``operand``, ``polygon``, ``ring``, ``vertex`` and
        ``path`` say where in it.

    Examples
    --------
    >>> import geom
    >>> square = lambda x: {"type": "Polygon",
    ...                     "coordinates": [[[x, 0], [x + 2, 0], [x + 2, 2], [x, 2]]]}
    >>> parts = geom.boolean_each("intersection", [square(0), square(1), square(5)], square(1))
    >>> [part.area for part in parts]
    [2.0, 4.0, 0.0]
    >>> [s.area for s in geom.boolean_each("union", [square(0)] * 2, [square(1), square(3)])]
    [6.0, 8.0]
    >>> bad = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [float("nan"), 1]]]}
    >>> geom.boolean_each("union", [square(0), bad], square(1))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geom.errors.InvalidGeometryError: element 1: operand a, polygon 0, ring 0, vertex 2 ...
    """
    outcomes = operations.boolean_each(op, a, b, fill_rule, grid_size, on_degenerate, threads)
    shapes = []
    for outcome in outcomes:
        shapes.append(outcome.result())
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        array = np.empty(len(shapes), dtype=object)
        array[:] = shapes
        return array
    return shapes


def boolean_each_outcome(
    op: str,
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    threads: int | None = None,
) -> list[Outcome | GeomError]:
    """:func:`boolean_each` with each pair's outcome or error in its place.

    For front-ends that report every pair on its own (the HTTP service's
    ``/v1/batch``): element ``i`` is what :func:`boolean_outcome` gives for
    ``(a[i], b[i])`` (the result and its dropped rings), or the error that call
    would raise (a :class:`GeoJSONError`, :class:`InvalidGeometryError` or
    :class:`KernelError` naming operand ``a`` or ``b``), so one bad pair fails
    nothing else. The pairs run in the kernel over ``threads`` threads, as in
    :func:`boolean_each`.

    Examples
    --------
    >>> import geom
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2]]]}
    >>> bad = {"type": "Polygon", "coordinates": [[[0, 0], [1, "x"], [1, 1]]]}
    >>> ok, failed = geom.boolean_each_outcome("union", [square, bad], square)
    >>> ok.shape.area, type(failed).__name__, failed.operand, failed.path
    (4.0, 'GeoJSONError', 'a', ['coordinates', 0, 1, 1])
    """
    return operations.boolean_each_outcome(op, a, b, fill_rule, grid_size, threads)


def boolean_outcome(
    op: str,
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    tolerance: float | None = None,
    chords: str = "on_curve",
) -> Outcome:
    """:func:`boolean` with the dropped input rings reported instead of warned about.

    For front-ends that report degenerate rings themselves (the HTTP service
    lists them in the result's properties): ``outcome.shape`` is the result,
    ``outcome.degenerate_rings()`` the dropped rings located as errors are, and
    ``outcome.degenerate_warning()`` the warning :func:`boolean` would emit.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> sliver = {"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0]]]}
    >>> outcome = geom.boolean_outcome("union", a, sliver)
    >>> outcome.shape.area, outcome.degenerate_rings()[0].location()
    (1.0, 'operand b, polygon 0, ring 0 (coordinates[0])')
    """
    return _boolean(op, a, b, fill_rule, grid_size, "ignore", tolerance, chords=chords)


def union_all_outcome(
    shapes: Iterable[Any], *, fill_rule: str | None = None, grid_size: float | None = None
) -> Outcome:
    """:func:`union_all` with the dropped input rings reported (see :func:`boolean_outcome`).

    Examples
    --------
    >>> import geom
    >>> needle = {"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [2, 2]]]}
    >>> geom.union_all_outcome([needle]).degenerate_rings()[0].operand
    0
    """
    return operations.union_all(_geometries(shapes), fill_rule, grid_size, "ignore")


def _geometries(shapes: Iterable[Any]) -> Iterable[Any]:
    """A GeoDataFrame's geometry column (iterating a frame gives its column names);
    anything else (a GeoSeries, a shapely array, a list) as it is."""
    if hasattr(shapes, "columns") and hasattr(shapes, "geometry"):
        geometry: Iterable[Any] = shapes.geometry
        return geometry
    return shapes


def path(data: str | list[Any], *, fill_rule: str = "nonzero") -> curves.CurvedShape:
    """A curved shape from SVG path data, or from its JSON form (a list of segments).

    Parameters
    ----------
    data : str or list
        SVG path data (every command, absolute and relative, implicit repeats,
        arc flags), or ``[["M", x, y], ["C", x1, y1, x2, y2, x, y], ..., ["Z"]]``.
    fill_rule : {"nonzero", "evenodd"}
        How overlapping subpaths fill (SVG's ``fill-rule``).

    Raises
    ------
    geom.curves.PathDataError
        A :class:`GeoJSONError` whose ``offset`` is the character (or list
        item) that could not be read.

    Examples
    --------
    >>> import geom
    >>> drop = geom.path("M0 0 C 0 2 2 2 2 0 Z")
    >>> round(drop.signed_area(), 12)
    -2.4
    >>> round(geom.union(drop, geom.path("M0 0 h2 v-1 h-2 z"), tolerance=1e-6).area, 5)
    4.4
    """
    if isinstance(data, str):
        return curves.read(data, fill_rule)
    return curves.read_json(data, fill_rule)


def _boolean(
    op: str,
    a: Any,
    b: Any,
    fill_rule: str | None,
    grid_size: float | None,
    on_degenerate: OnDegenerate,
    tolerance: float | None,
    threads: int | None = None,
    chords: str = "on_curve",
) -> Outcome:
    """The operation, with curved operands flattened first when there are any (their
    operation runs on one thread)."""
    if tolerance is not None or curves.is_curved(a) or curves.is_curved(b):
        return curves.boolean(
            op,
            a,
            b,
            tolerance=tolerance,
            fill_rule=fill_rule,
            grid_size=grid_size,
            on_degenerate=on_degenerate,
            chords=chords,
        ).outcome
    return operations.boolean(op, a, b, fill_rule, grid_size, on_degenerate, threads)


def operation_name(op: str) -> str:
    """The operation an ``op`` names, its aliases (:data:`ALIASES`) resolved.

    Raises ``ValueError`` for an unknown name.

    Examples
    --------
    >>> import geom
    >>> geom.operation_name("symmetric_difference"), geom.operation_name("union")
    ('xor', 'union')
    """
    return check_operation(op)


def union(
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: OnDegenerate = "warn",
    tolerance: float | None = None,
    threads: int | None = None,
    chords: str = "on_curve",
) -> Shape:
    """The region covered by ``a`` or ``b``.

    Parameters and errors as in :func:`boolean`.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> b = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]]]}
    >>> u = geom.union(a, b)
    >>> u.area, u.bounds, len(u)
    (1.5, (0.0, 0.0, 1.5, 1.0), 1)
    """
    return _boolean(
        "union", a, b, fill_rule, grid_size, on_degenerate, tolerance, threads, chords
    ).result()


def intersection(
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: OnDegenerate = "warn",
    tolerance: float | None = None,
    threads: int | None = None,
    chords: str = "on_curve",
) -> Shape:
    """The region covered by both ``a`` and ``b``.

    Parameters and errors as in :func:`boolean`.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> b = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]]]}
    >>> i = geom.intersection(a, b)
    >>> i.area, i.bounds
    (0.5, (0.5, 0.0, 1.0, 1.0))
    """
    return _boolean(
        "intersection", a, b, fill_rule, grid_size, on_degenerate, tolerance, threads, chords
    ).result()


def difference(
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: OnDegenerate = "warn",
    tolerance: float | None = None,
    threads: int | None = None,
    chords: str = "on_curve",
) -> Shape:
    """The region covered by ``a`` but not by ``b``.

    Parameters and errors as in :func:`boolean`.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> b = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]]]}
    >>> d = geom.difference(a, b)
    >>> d.area, d.bounds
    (0.5, (0.0, 0.0, 0.5, 1.0))
    """
    return _boolean(
        "difference", a, b, fill_rule, grid_size, on_degenerate, tolerance, threads, chords
    ).result()


def xor(
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: OnDegenerate = "warn",
    tolerance: float | None = None,
    threads: int | None = None,
    chords: str = "on_curve",
) -> Shape:
    """The region covered by exactly one of ``a`` and ``b``.

    Also available as :func:`symmetric_difference`. Parameters and errors as
    in :func:`boolean`.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> b = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]]]}
    >>> x = geom.xor(a, b)
    >>> x.area, len(x)
    (1.0, 2)
    """
    return _boolean(
        "xor", a, b, fill_rule, grid_size, on_degenerate, tolerance, threads, chords
    ).result()


def symmetric_difference(
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: OnDegenerate = "warn",
    tolerance: float | None = None,
    threads: int | None = None,
    chords: str = "on_curve",
) -> Shape:
    """Alias of :func:`xor`.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> geom.symmetric_difference(a, a).is_empty
    True
    """
    return _boolean(
        "xor", a, b, fill_rule, grid_size, on_degenerate, tolerance, threads, chords
    ).result()


def union_all(
    shapes: Iterable[Any],
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: OnDegenerate = "warn",
    threads: int | None = None,
) -> Shape:
    """The union of any number of operands, in one overlay.

    All operands' polygons are resolved together, so every crossing is computed
    once from the input edges: repeating or regrouping operands changes nothing
    (``union_all([z, a, z])`` is ``union_all([z, a])``, coordinate for coordinate).

    Parameters
    ----------
    shapes : iterable of shape-like
        Anything :func:`shape` accepts, each: a list, a ``geopandas.GeoSeries``
        or an array of shapely geometries (a GeoDataFrame gives its geometry
        column). An empty iterable gives an empty Shape. Errors name the
        operand by its position (``shapes[2]``).
    fill_rule, grid_size, on_degenerate, threads
        As in :func:`boolean`; a degenerate ring's ``error.operand`` is its
        position in ``shapes``.

    Returns
    -------
    Shape

    Examples
    --------
    >>> import geom
    >>> squares = [{"type": "Polygon",
    ...             "coordinates": [[[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]]}
    ...            for x in range(3)]
    >>> merged = geom.union_all(squares)
    >>> merged.area, len(merged), merged.vertex_count
    (3.0, 1, 4)
    """
    outcome = operations.union_all(
        _geometries(shapes), fill_rule, grid_size, on_degenerate, threads
    )
    return outcome.result()


def validate(obj: Any, *, rfc7946: bool = False, max_problems: int | None = None) -> Problems:
    """Every reason ``obj`` is not a valid OGC MultiPolygon (empty when it is valid).

    Every OGC Simple Features rule for Polygon and MultiPolygon, the set GEOS's
    ``IsValidOp`` checks: finite coordinates; rings of at least three distinct
    points that do not cross, overlap or touch themselves; rings of a polygon
    that meet only at points without crossing, holes inside their shell and not
    inside each other, and an interior that those touches do not cut in two;
    polygons that do not overlap, nest, or meet along an edge (only at points).
    The rings are read as given, shell first, whatever the Shape's fill rule;
    for 3D shapes, in their plane. An open ring is read as closed by its last
    edge, except with ``rfc7946=True``, where a GeoJSON ring must repeat its
    first position (kind ``not_closed``).

    Every decision is exact on the float64 coordinates as given (exact
    orientation predicates, no grid), and every problem is reported (see
    ``docs/robustness.md``, "Validator"). On a FeatureCollection each feature
    is checked on its own, as ``geom validate`` does, and each problem names its
    ``feature``.

    Parameters
    ----------
    obj : shape-like or FeatureCollection
        Anything :func:`shape` accepts, or a GeoJSON FeatureCollection mapping.
    rfc7946 : bool, default False
        Also require RFC 7946: shells counter-clockwise, holes clockwise, and
        GeoJSON rings closed.
    max_problems : int or None, default None
        List at most this many problems; ``None`` lists all. The result's
        ``more`` says how many were left out.

    Returns
    -------
    Problems
        A list of :class:`Problem`, each with its ``kind``, ``polygon``, ``ring``,
        ``vertex``, ``point`` (``None`` where not applicable), ``reason``, the
        GeoJSON ``path`` when known and the ``feature`` index on a collection;
        ``more`` counts the problems beyond ``max_problems``.

    Raises
    ------
    GeoJSONError, InvalidGeometryError
        ``obj`` cannot be read (see :func:`shape`), e.g. a coordinate is not
        finite, or 3D rings are not coplanar.

    Examples
    --------
    >>> import geom
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> geom.validate(square)
    []
    >>> bowtie = {"type": "Polygon", "coordinates": [[[0, 0], [2, 2], [2, 0], [0, 2]]]}
    >>> [str(problem) for problem in geom.validate(bowtie)]  # doctest: +ELLIPSIS
    ['polygon 0, ring 0...: ring crosses itself...']
    >>> clockwise = {"type": "Polygon", "coordinates": [[[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]]]}
    >>> geom.validate(clockwise), [p.reason for p in geom.validate(clockwise, rfc7946=True)]
    ([], ['shell is clockwise; RFC 7946 wants counter-clockwise shells'])
    >>> diamond = [[0, 5], [5, 10], [10, 5], [5, 0]]
    >>> cut = {"type": "Polygon", "coordinates": [[[0, 0], [10, 0], [10, 10], [0, 10]], diamond]}
    >>> [p.kind for p in geom.validate(cut)]
    ['disconnected_interior']
    >>> row = {"type": "FeatureCollection", "features": [
    ...     {"type": "Feature", "properties": {}, "geometry": square}, bowtie]}
    >>> found = geom.validate(row, max_problems=1)
    >>> found[0].feature, found[0].path[:2], found.more
    (1, ['features', 1], 1)
    """
    if isinstance(obj, Mapping) and obj.get("type") == "FeatureCollection":
        from geom import layer  # here: geom.layer imports this package's modules

        check_limit(max_problems)
        found: list[Problem] = []
        more = 0
        for feature in layer.read_features([obj]):
            if feature.source is None:
                continue
            left = None if max_problems is None else max(max_problems - len(found), 0)
            some = operations.validate(
                feature.source, rfc7946, left, feature.index, ("features", feature.index)
            )
            found.extend(some)
            more += some.more
        return Problems(found, more)
    return operations.validate(obj, rfc7946, max_problems)


def overlay(df1: Any, df2: Any, how: str = "intersection", **options: Any) -> Any:
    """Overlay two GeoDataFrames of polygons, as ``geopandas.overlay`` does, computed by geom.

    The same ``how`` values, columns, suffixes, row order and index as geopandas;
    every piece valid. Needs ``pip install 'geom[geopandas]'``; see
    :func:`geom.dataframes.overlay` for the options. For GeoJSON feature lists, see
    :func:`geom.layer.overlay`.

    Examples
    --------
    >>> import geom, geopandas
    >>> from shapely.geometry import box
    >>> a = geopandas.GeoDataFrame({"v": [1]}, geometry=[box(0, 0, 2, 2)])
    >>> b = geopandas.GeoDataFrame({"v": [2]}, geometry=[box(1, 1, 3, 3)])
    >>> out = geom.overlay(a, b, how="intersection")
    >>> out[["v_1", "v_2"]].values.tolist(), out.area.tolist()
    ([[1, 2]], [1.0])
    """
    from geom import dataframes  # geopandas is optional: imported on first use

    return dataframes.overlay(df1, df2, how, **options)


def dissolve(df: Any, by: Any = None, aggfunc: Any = "first", **options: Any) -> Any:
    """Dissolve a GeoDataFrame by group, as ``GeoDataFrame.dissolve`` does, computed by geom.

    The other columns are aggregated by ``aggfunc`` as pandas does (the names of
    :mod:`geom.aggregate`, ``"list"`` included); each group's geometry is the
    :func:`union_all` of its rows. Needs ``pip install 'geom[geopandas]'``; see
    :func:`geom.dataframes.dissolve` for the options.

    Examples
    --------
    >>> import geom, geopandas
    >>> from shapely.geometry import box
    >>> df = geopandas.GeoDataFrame({"zone": ["a", "a"], "pop": [2, 3]},
    ...     geometry=[box(0, 0, 1, 1), box(1, 0, 2, 1)])
    >>> out = geom.dissolve(df, by="zone", aggfunc="sum")
    >>> out["pop"].tolist(), out.area.tolist()
    ([5], [2.0])
    """
    from geom import dataframes

    return dataframes.dissolve(df, by, aggfunc, **options)
