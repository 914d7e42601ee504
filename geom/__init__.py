"""geom: robust polygon boolean operations in 2D and on planes in 3D.

Union, intersection, difference and xor of polygons with holes and
multi-part polygons, computed by a Rust kernel on an integer grid with exact
predicates.

Operands are anything :func:`shape` accepts: GeoJSON mappings (Polygon,
MultiPolygon, GeometryCollection, Feature, FeatureCollection), GeoJSON text,
objects with ``__geo_interface__`` (shapely geometries), and :class:`Shape`.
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

import warnings
from collections.abc import Iterable
from importlib.metadata import PackageNotFoundError, version
from typing import Any

from geom import _overlay, intervals, plane
from geom._overlay import OPERATIONS
from geom.errors import (
    DegenerateGeometryWarning,
    GeoJSONError,
    GeomError,
    InvalidGeometryError,
    KernelError,
)
from geom.shape import FILL_RULES, Shape, check_fill_rule

try:
    __version__ = version("geom")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"

__all__ = [
    "FILL_RULES",
    "OPERATIONS",
    "DegenerateGeometryWarning",
    "GeoJSONError",
    "GeomError",
    "InvalidGeometryError",
    "KernelError",
    "Shape",
    "__version__",
    "boolean",
    "difference",
    "intersection",
    "intervals",
    "plane",
    "shape",
    "symmetric_difference",
    "union",
    "union_all",
    "xor",
]


def _finish(outcome: _overlay.Outcome) -> Shape:
    warning = outcome.degenerate_warning()
    if warning is not None:
        # warn() -> _finish -> public function -> the caller's line
        warnings.warn(warning, stacklevel=3)
    return outcome.shape


def shape(obj: Any, *, fill_rule: str | None = None) -> Shape:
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

    Returns
    -------
    Shape

    Raises
    ------
    GeoJSONError
        ``obj`` is not polygonal GeoJSON (``error.path`` says where).
    InvalidGeometryError
        A coordinate is not finite, or 2D and 3D positions are mixed.
    ValueError
        ``fill_rule`` is not one of the allowed values.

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
    """
    rule = check_fill_rule(fill_rule)
    return _overlay.as_shape(obj, rule)


def boolean(
    op: str,
    a: Any,
    b: Any,
    *,
    fill_rule: str | None = None,
    grid_size: float | None = None,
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
        ``2**-60`` of it), so the result is as exact as float64 allows.

    Returns
    -------
    Shape

    Raises
    ------
    ValueError
        ``op`` or ``fill_rule`` is not an allowed value, or ``grid_size`` is
        not a positive finite number.
    GeoJSONError, InvalidGeometryError
        An operand is not usable (see :func:`shape`); 3D operands are not
        coplanar; one operand is 2D and the other 3D.

    Warns
    -----
    DegenerateGeometryWarning
        Some input rings had fewer than three distinct points on the grid (or
        all their points on one line) and were dropped.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> b = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]]]}
    >>> geom.boolean("xor", a, b).area
    1.0
    """
    return _finish(_overlay.boolean(op, a, b, fill_rule, grid_size))


def union(a: Any, b: Any, *, fill_rule: str | None = None, grid_size: float | None = None) -> Shape:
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
    return _finish(_overlay.boolean("union", a, b, fill_rule, grid_size))


def intersection(
    a: Any, b: Any, *, fill_rule: str | None = None, grid_size: float | None = None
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
    return _finish(_overlay.boolean("intersection", a, b, fill_rule, grid_size))


def difference(
    a: Any, b: Any, *, fill_rule: str | None = None, grid_size: float | None = None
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
    return _finish(_overlay.boolean("difference", a, b, fill_rule, grid_size))


def xor(a: Any, b: Any, *, fill_rule: str | None = None, grid_size: float | None = None) -> Shape:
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
    return _finish(_overlay.boolean("xor", a, b, fill_rule, grid_size))


def symmetric_difference(
    a: Any, b: Any, *, fill_rule: str | None = None, grid_size: float | None = None
) -> Shape:
    """Alias of :func:`xor`.

    Examples
    --------
    >>> import geom
    >>> a = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> geom.symmetric_difference(a, a).is_empty
    True
    """
    return _finish(_overlay.boolean("xor", a, b, fill_rule, grid_size))


def union_all(
    shapes: Iterable[Any], *, fill_rule: str | None = None, grid_size: float | None = None
) -> Shape:
    """The union of any number of operands, in one pass.

    Parameters
    ----------
    shapes : iterable of shape-like
        Anything :func:`shape` accepts, each. An empty iterable gives an
        empty Shape. Errors name the operand by its position (``shapes[2]``).
    fill_rule, grid_size
        As in :func:`boolean`.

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
    return _finish(_overlay.union_all(shapes, fill_rule, grid_size))
