"""Exceptions and warnings raised by geom.

Every exception geom raises on purpose derives from :class:`GeomError`, and each
one also subclasses the standard exception a caller would expect
(``ValueError`` for bad input, ``RuntimeError`` for a broken kernel invariant),
so ``except ValueError`` keeps working for code that does not know geom.

Errors about a place in the input say where: operand (``0`` is ``a``, ``1`` is
``b``; in :func:`geom.union_all` the position in the list), polygon, ring and
vertex, all zero-based indices into the operand's polygons as geom sees them
(shell first, then holes; rings as given, open or closed). When the operand came
from GeoJSON, ``path`` is the JSON location of the offending item, e.g.
``["features", 2, "geometry", "coordinates", 0, 1, 3]``.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "DegenerateGeometryWarning",
    "GeoJSONError",
    "GeomError",
    "InvalidGeometryError",
    "KernelError",
    "format_location",
    "format_path",
    "operand_name",
]

JSONPath = list[str | int]


def operand_name(operand: int | None) -> str | None:
    """Name an operand the way messages do: ``a``, ``b``, then ``operand 2``, ...

    Examples
    --------
    >>> operand_name(0), operand_name(1), operand_name(3), operand_name(None)
    ('a', 'b', 'operand 3', None)
    """
    if operand is None:
        return None
    if operand in (0, 1):
        return "ab"[operand]
    return f"operand {operand}"


def format_location(
    operand: int | None = None,
    polygon: int | None = None,
    ring: int | None = None,
    vertex: int | None = None,
    *,
    label: str | None = None,
) -> str:
    """The ``operand a, polygon 0, ring 1, vertex 3`` prefix of a message.

    ``label`` names the operand verbatim instead of ``operand`` + :func:`operand_name`
    (e.g. ``"shapes[0]"`` in :func:`geom.union_all`, where ``a`` would mislead).

    Examples
    --------
    >>> format_location(0, 2, 1, 3)
    'operand a, polygon 2, ring 1, vertex 3'
    >>> format_location(polygon=0)
    'polygon 0'
    >>> format_location(0, 1, label="shapes[0]")
    'shapes[0], polygon 1'
    """
    parts = []
    if label is not None:
        parts.append(label)
    else:
        name = operand_name(operand)
        if name is not None:
            parts.append(name if name.startswith("operand") else f"operand {name}")
    for label, value in (("polygon", polygon), ("ring", ring), ("vertex", vertex)):
        if value is not None:
            parts.append(f"{label} {value}")
    return ", ".join(parts)


def format_path(path: Sequence[str | int]) -> str:
    """Render a JSON location as ``features[1].geometry.coordinates[0][2]``.

    Examples
    --------
    >>> format_path(["features", 1, "geometry", "coordinates", 0, 2])
    'features[1].geometry.coordinates[0][2]'
    >>> format_path([])
    '(root)'
    """
    out = ""
    for item in path:
        if isinstance(item, int):
            out += f"[{item}]"
        else:
            out += f".{item}" if out else str(item)
    return out or "(root)"


class GeomError(Exception):
    """Base class of every exception geom raises on purpose."""


class InvalidGeometryError(GeomError, ValueError):
    """The input is well-formed but cannot be used as a polygon operand.

    Raised for non-finite coordinates, rings that mix 2D and 3D positions,
    operands of different dimensions, 3D rings that are not coplanar, and
    coordinates too large for the kernel's integer grid.

    Parameters
    ----------
    message : str
        What is wrong; by convention it starts with the location, e.g.
        ``"operand a, polygon 0, ring 1, vertex 3: non-finite coordinate (nan, 1.0)"``.
    operand, polygon, ring, vertex : int or None
        Where, as zero-based indices (``None`` when not applicable).
    feature : int or None
        Index of the GeoJSON Feature in a FeatureCollection, when known.
    path : list of str or int, or None
        JSON location of the offending item inside the operand, when known.
    """

    def __init__(
        self,
        message: str,
        *,
        operand: int | None = None,
        polygon: int | None = None,
        ring: int | None = None,
        vertex: int | None = None,
        feature: int | None = None,
        path: Sequence[str | int] | None = None,
    ) -> None:
        super().__init__(message)
        self.operand = operand
        self.polygon = polygon
        self.ring = ring
        self.vertex = vertex
        self.feature = feature
        self.path: JSONPath | None = list(path) if path is not None else None

    @property
    def message(self) -> str:
        """The message, without the exception class name."""
        return str(self.args[0]) if self.args else ""

    def __reduce__(self) -> tuple[object, ...]:
        # Keep the keyword attributes through pickling (multiprocessing, etc.).
        return (_rebuild, (type(self), self.message, self.__dict__.copy()))


class GeoJSONError(GeomError, ValueError):
    """The input is not GeoJSON geom understands (wrong type, shape or member).

    Parameters
    ----------
    message : str
        What is wrong.
    path : list of str or int, optional
        JSON location of the offending item, e.g. ``["coordinates", 0, 3]``
        (empty for the object itself).
    operand : int or None
        Which operand it was, when parsed as part of an operation.
    """

    def __init__(
        self,
        message: str,
        *,
        path: Sequence[str | int] = (),
        operand: int | None = None,
    ) -> None:
        super().__init__(message)
        self.path: JSONPath = list(path)
        self.operand = operand

    @property
    def message(self) -> str:
        """The message, without the exception class name."""
        return str(self.args[0]) if self.args else ""

    def __reduce__(self) -> tuple[object, ...]:
        return (_rebuild, (type(self), self.message, self.__dict__.copy()))


class KernelError(GeomError, RuntimeError):
    """The Rust kernel broke one of its own invariants.

    This is a bug in geom, never a problem with the input; please report it with
    the operands that triggered it.
    """


class DegenerateGeometryWarning(UserWarning):
    """Some input rings have no area on the grid and contributed nothing.

    A ring with fewer than three distinct points, or with all its points on one
    line (after snapping to the kernel's integer grid), encloses nothing; it is
    dropped rather than rejected.

    Attributes
    ----------
    rings : list of tuple of int
        The dropped rings as ``(operand, polygon, ring)`` indices.
    """

    def __init__(self, message: str, rings: Sequence[tuple[int, int, int]] = ()) -> None:
        super().__init__(message)
        self.rings: list[tuple[int, int, int]] = [(int(o), int(p), int(r)) for o, p, r in rings]


def _rebuild(cls: type[Exception], message: str, state: dict[str, object]) -> Exception:
    error = cls.__new__(cls)
    Exception.__init__(error, message)
    error.__dict__.update(state)
    return error
