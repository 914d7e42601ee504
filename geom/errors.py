"""Exceptions and warnings raised by geom.

Every exception geom raises on purpose derives from :class:`GeomError`, and each
one also subclasses the standard exception a caller would expect
(``ValueError`` for bad input, ``RuntimeError`` for a broken kernel invariant),
so ``except ValueError`` keeps working for code that does not know geom.

Errors about a place in the input carry it as fields, the same in Python, in the
CLI's ``--error-format json`` and in the HTTP service's ``ctx``:

``kind``
    What is wrong, one of :data:`KINDS` (``"non_finite"``, ``"not_coplanar"``, ...).
``operand``
    Which operand: ``"a"`` or ``"b"`` in the binary operations, the position in the
    list (an ``int``) in :func:`geom.union_all`, ``None`` for a single shape
    (:func:`geom.shape`, :func:`geom.validate`) or a problem of the whole call.
``polygon``, ``ring``, ``vertex``
    Zero-based indices into the operand's polygons as geom sees them (shell first,
    then holes; rings as given, open or closed).
``path``
    When the operand came from GeoJSON, the JSON location of the offending item,
    e.g. ``["features", 2, "geometry", "coordinates", 0, 1, 3]``.

The message is made from these fields, here and nowhere else
(:func:`format_location`, :func:`format_message`), so it always says what the
fields say: ``operand b, polygon 0, ring 1, vertex 3 (coordinates[1][3]): reason``.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "KINDS",
    "DegenerateGeometryWarning",
    "GeoJSONError",
    "GeomError",
    "InvalidGeometryError",
    "KernelError",
    "OperandName",
    "format_location",
    "format_message",
    "format_path",
    "operand_name",
    "operand_position",
]

JSONPath = list[str | int]

OperandName = str | int
"""How errors name an operand: ``"a"``/``"b"``, or the position in :func:`geom.union_all`."""

KINDS: dict[str, str] = {
    "non_finite": "a coordinate is NaN or infinite",
    "too_large": "a coordinate is beyond the integer grid's capacity",
    "grid_size": "grid_size is not a positive finite number",
    "layout": "offsets that do not describe rings and polygons of the coordinates",
    "too_wide": "magnitudes spanning more than 2^930 (geom.validate's exact predicates)",
    "tolerance": "a flattening tolerance is not a positive finite number",
    "degenerate": "a ring bounds nothing on the grid (with on_degenerate='raise')",
    "mixed_dimensions": "2D and 3D positions in one shape",
    "different_dimensions": "a 2D and a 3D operand",
    "not_coplanar": "a 3D vertex off the plane of its shape or of the other operand",
    "different_planes": "3D operands on two different planes",
    "no_plane": "3D rings that span no plane (all vertices on one line)",
    "invalid_geojson": "not GeoJSON geom understands (GeoJSONError)",
}
"""Every ``kind`` of :class:`InvalidGeometryError` and :class:`GeoJSONError`, with
what it means. The first six come from the kernel."""

_BETWEEN_OPERANDS = frozenset({"different_dimensions", "different_planes"})
"""Kinds whose reason names both operands ("b is 3D but a is 2D"): the fields say
which one is at fault, the message has no location prefix."""


def operand_name(operand: OperandName | None) -> str | None:
    """Name an operand as messages do: ``a``, ``b``, and ``shapes[i]`` in ``union_all``.

    Examples
    --------
    >>> operand_name("b"), operand_name(3), operand_name(None)
    ('b', 'shapes[3]', None)
    """
    if operand is None:
        return None
    if isinstance(operand, str):
        return operand
    return f"shapes[{operand}]"


def operand_position(operand: OperandName | None) -> int | None:
    """The position of the operand in its call: ``a`` is 0, ``b`` 1, ``shapes[i]`` ``i``.

    Examples
    --------
    >>> operand_position("a"), operand_position("b"), operand_position(4)
    (0, 1, 4)
    >>> operand_position(None) is None
    True
    """
    if isinstance(operand, str):
        return "ab".index(operand) if operand in ("a", "b") else None
    return operand


def format_location(
    operand: OperandName | None = None,
    polygon: int | None = None,
    ring: int | None = None,
    vertex: int | None = None,
    *,
    path: Sequence[str | int] | None = None,
    label: str | None = None,
) -> str:
    """Where an error is, as messages say it: ``operand a, polygon 0, ring 1 (path)``.

    The one place a location becomes text. ``label`` names the operand verbatim
    instead (``"feature 3"`` in a layer, where "operand a" would mislead).

    Examples
    --------
    >>> format_location("a", 2, 1, 3)
    'operand a, polygon 2, ring 1, vertex 3'
    >>> format_location(polygon=0, ring=1, path=["coordinates", 1])
    'polygon 0, ring 1 (coordinates[1])'
    >>> format_location(0, 1)
    'shapes[0], polygon 1'
    >>> format_location(None, 1, label="feature 3")
    'feature 3, polygon 1'
    """
    parts = []
    if label is not None:
        parts.append(label)
    elif isinstance(operand, str):
        parts.append(f"operand {operand}")
    elif operand is not None:
        parts.append(f"shapes[{operand}]")
    for name, value in (("polygon", polygon), ("ring", ring), ("vertex", vertex)):
        if value is not None:
            parts.append(f"{name} {value}")
    text = ", ".join(parts)
    if path is not None:
        text += f" ({format_path(path)})"
    return text


def format_message(reason: str, location: str, context: str | None = None) -> str:
    """``context: location: reason``, leaving out the parts that are empty.

    Examples
    --------
    >>> format_message("non-finite coordinate (nan, 1.0)", "operand a, polygon 0")
    'operand a, polygon 0: non-finite coordinate (nan, 1.0)'
    >>> format_message("no plane", "", context="feature 2")
    'feature 2: no plane'
    """
    return ": ".join(part for part in (context, location, reason) if part)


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


class _Located(GeomError, ValueError):
    """An input error whose message is made from its fields (see the module docs)."""

    kind: str
    operand: OperandName | None
    label: str | None
    context: str | None

    def __init__(self, reason: str) -> None:
        super().__init__(reason)

    @property
    def reason(self) -> str:
        """What is wrong, without where."""
        return str(self.args[0]) if self.args else ""

    @property
    def message(self) -> str:
        """The message, without the exception class name."""
        return str(self)

    def location(self) -> str:
        """Where, as text (:func:`format_location` of the fields)."""
        raise NotImplementedError

    def __str__(self) -> str:
        return format_message(self.reason, self.location(), self.context)

    def fields(self) -> dict[str, object]:
        """The location fields and ``kind``, as every front-end reports them.

        Examples
        --------
        >>> InvalidGeometryError("bad", kind="non_finite", operand="b", polygon=0).fields()
        {'kind': 'non_finite', 'operand': 'b', 'polygon': 0, 'ring': None, 'vertex': None, \
'path': None}
        """
        return {key: getattr(self, key, None) for key in _FIELDS}

    def __reduce__(self) -> tuple[object, ...]:
        # Keep the keyword attributes through pickling (multiprocessing, etc.).
        return (_rebuild, (type(self), self.reason, self.__dict__.copy()))


_FIELDS = ("kind", "operand", "polygon", "ring", "vertex", "path")


class InvalidGeometryError(_Located):
    """The input is well-formed but cannot be used as a polygon operand.

    Raised for non-finite coordinates, rings that mix 2D and 3D positions,
    operands of different dimensions, 3D rings that are not coplanar, and
    coordinates too large for the kernel's integer grid. ``str(error)`` is made
    from the fields: ``"operand a, polygon 0, ring 1, vertex 3 (coordinates[1][3]):
    non-finite coordinate (nan, 1.0)"``.

    Parameters
    ----------
    reason : str
        What is wrong, without where (:attr:`reason`).
    kind : str
        What is wrong, as one of :data:`KINDS`.
    operand : str, int or None
        ``"a"``/``"b"``, the position in :func:`geom.union_all`, or ``None``.
    polygon, ring, vertex : int or None
        Where, as zero-based indices (``None`` when not applicable).
    feature : int or None
        Index of the GeoJSON Feature in a FeatureCollection, when known.
    path : list of str or int, or None
        JSON location of the offending item inside the operand, when known.
    label : str or None
        Names the operand in the message instead of ``operand``.
    context : str or None
        What the error happened in (``"feature 3"``), before the location.

    Examples
    --------
    >>> error = InvalidGeometryError("non-finite coordinate (nan, 1.0)", kind="non_finite",
    ...                              operand="b", polygon=0, ring=1, vertex=3)
    >>> str(error)
    'operand b, polygon 0, ring 1, vertex 3: non-finite coordinate (nan, 1.0)'
    """

    def __init__(
        self,
        reason: str,
        *,
        kind: str,
        operand: OperandName | None = None,
        polygon: int | None = None,
        ring: int | None = None,
        vertex: int | None = None,
        feature: int | None = None,
        path: Sequence[str | int] | None = None,
        label: str | None = None,
        context: str | None = None,
    ) -> None:
        super().__init__(reason)
        self.kind = kind
        self.operand = operand
        self.polygon = polygon
        self.ring = ring
        self.vertex = vertex
        self.feature = feature
        self.path: JSONPath | None = list(path) if path is not None else None
        self.label = label
        self.context = context

    def location(self) -> str:
        """Where, as text (:func:`format_location` of the fields)."""
        if self.kind in _BETWEEN_OPERANDS:
            return ""
        return format_location(
            self.operand, self.polygon, self.ring, self.vertex, path=self.path, label=self.label
        )


class GeoJSONError(_Located):
    """The input is not GeoJSON geom understands (wrong type, shape or member).

    ``str(error)`` is ``operand a: coordinates[0][1]: reason``; ``kind`` is
    ``"invalid_geojson"``.

    Parameters
    ----------
    reason : str
        What is wrong.
    path : list of str or int, optional
        JSON location of the offending item, e.g. ``["coordinates", 0, 3]``
        (empty for the object itself).
    operand : str, int or None
        Which operand it was, when parsed as part of an operation.
    label, context : str or None
        As in :class:`InvalidGeometryError`.

    Examples
    --------
    >>> str(GeoJSONError("expected a number, got array", path=["coordinates", 0], operand="a"))
    'operand a: coordinates[0]: expected a number, got array'
    """

    kind = "invalid_geojson"
    polygon = ring = vertex = None

    def __init__(
        self,
        reason: str,
        *,
        path: Sequence[str | int] = (),
        operand: OperandName | None = None,
        label: str | None = None,
        context: str | None = None,
    ) -> None:
        super().__init__(reason)
        self.path: JSONPath = list(path)
        self.operand = operand
        self.label = label
        self.context = context

    def location(self) -> str:
        """Where, as text: the operand, then the JSON path."""
        name = format_location(self.operand, label=self.label)
        where = format_path(self.path) if self.path else ""
        return ": ".join(part for part in (name, where) if part)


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
        The dropped rings as ``(operand, polygon, ring)`` indices, the operand by its
        position in the call (0 is ``a``; see :func:`operand_position`).
    """

    def __init__(self, message: str, rings: Sequence[tuple[int, int, int]] = ()) -> None:
        super().__init__(message)
        self.rings: list[tuple[int, int, int]] = [(int(o), int(p), int(r)) for o, p, r in rings]


def _rebuild(cls: type[Exception], message: str, state: dict[str, object]) -> Exception:
    error = cls.__new__(cls)
    Exception.__init__(error, message)
    error.__dict__.update(state)
    return error
