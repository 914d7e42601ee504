"""GeoJSON in and out of the flat numpy layout the kernel works on.

The layout (see ``docs/kernel-ffi.md``) is three arrays:

``coords``
    float64, shape ``(n, 2)`` or ``(n, 3)``: every ring's vertices, ring after ring.
``ring_offsets``
    int64, shape ``(R + 1,)``: ring ``r`` is ``coords[ring_offsets[r]:ring_offsets[r + 1]]``.
``polygon_offsets``
    int64, shape ``(P + 1,)``: polygon ``p`` is rings
    ``polygon_offsets[p]:polygon_offsets[p + 1]``, shell first.

:func:`parse_geojson` reads Polygon, MultiPolygon, GeometryCollection (of
polygonal geometries), Feature and FeatureCollection objects (all their polygons
become one shape), JSON text, and anything with ``__geo_interface__`` (shapely
geometries among them). Rings may be open or closed and are passed on as given.

Problems with the *form* of the input (a wrong type, a missing member, a
position that is not two or three numbers) raise
:class:`~geom.errors.GeoJSONError` with the JSON ``path``; problems with the
*values* (a non-finite coordinate, 2D and 3D positions mixed in one shape) raise
:class:`~geom.errors.InvalidGeometryError` with polygon, ring and vertex indices.

:func:`to_geojson` writes the layout back as a MultiPolygon with closed rings.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import orjson
from numpy.typing import NDArray

from geom.errors import GeoJSONError, InvalidGeometryError, OperandName

__all__ = ["Layout", "closed_layout", "dumps", "json_path", "parse_geojson", "to_geojson"]

JSONPath = tuple[str | int, ...]

_POLYGONAL = ("Polygon", "MultiPolygon")
_NOT_POLYGONAL = ("Point", "MultiPoint", "LineString", "MultiLineString")
_KNOWN = (*_POLYGONAL, "GeometryCollection", "Feature", "FeatureCollection")
#: How deep GeoJSON objects may nest (collections in collections): far beyond any real
#: document, and well within Python's recursion limit.
MAX_NESTING = 64


@dataclass(frozen=True, slots=True, eq=False)
class Layout:
    """A parsed operand: the flat arrays plus where each polygon came from.

    Attributes
    ----------
    coords : ndarray of float64, shape (n, 2) or (n, 3)
    ring_offsets : ndarray of int64, shape (R + 1,)
    polygon_offsets : ndarray of int64, shape (P + 1,)
    polygon_paths : tuple of tuple
        For each polygon, the JSON location of its list of rings
        (e.g. ``("features", 1, "geometry", "coordinates", 0)``), so that an
        error found later by polygon, ring and vertex index can be traced back.
    """

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    polygon_paths: tuple[JSONPath, ...]

    @property
    def dimension(self) -> int:
        """2 or 3 (2 for an empty layout without 3D hints)."""
        return int(self.coords.shape[1])

    def path_of(
        self, polygon: int | None, ring: int | None = None, vertex: int | None = None
    ) -> list[str | int] | None:
        """JSON location of a polygon, ring or vertex, or None when unknown
        (:func:`json_path` of :attr:`polygon_paths`)."""
        return json_path(self.polygon_paths, polygon, ring, vertex)


def json_path(
    polygon_paths: Sequence[Sequence[str | int]],
    polygon: int | None,
    ring: int | None = None,
    vertex: int | None = None,
) -> list[str | int] | None:
    """JSON location of a polygon, ring or vertex, given each polygon's list of rings.

    ``None`` when the polygon is unknown (not from GeoJSON, or out of range).

    Examples
    --------
    >>> json_path([("coordinates",)], 0, 1, 3)
    ['coordinates', 1, 3]
    >>> json_path([("coordinates",)], 2) is None
    True
    """
    if polygon is None or not 0 <= polygon < len(polygon_paths):
        return None
    path: list[str | int] = list(polygon_paths[polygon])
    if ring is not None:
        path.append(ring)
        if vertex is not None:
            path.append(vertex)
    return path


def parse_geojson(
    obj: Any, *, operand: OperandName | None = None, label: str | None = None
) -> Layout:
    """Read a polygonal GeoJSON object into the flat layout.

    Parameters
    ----------
    obj : mapping, str, bytes, path-like or object with ``__geo_interface__``
        A GeoJSON Polygon, MultiPolygon, GeometryCollection, Feature or
        FeatureCollection, as a mapping, as JSON text, as a ``pathlib.Path`` to
        a ``.geojson`` file, or as any object with a ``__geo_interface__``
        (e.g. a shapely geometry). A string is always JSON text; one that looks
        like a file name gets an error saying so. Feature geometries may
        be ``null``; collections may be empty.
    operand : str or int, optional
        Which operand this is (``"a"``, ``"b"``, or the position in
        :func:`geom.union_all`); only used to locate errors.
    label : str, optional
        How messages name the operand instead (``feature 3``, say).

    Returns
    -------
    Layout

    Raises
    ------
    GeoJSONError
        The object is not polygonal GeoJSON; ``path`` says where.
    InvalidGeometryError
        A coordinate is not finite, or 2D and 3D positions are mixed.

    Examples
    --------
    >>> layout = parse_geojson({"type": "Polygon",
    ...                         "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]})
    >>> layout.coords.shape, layout.ring_offsets.tolist(), layout.polygon_offsets.tolist()
    ((4, 2), [0, 4], [0, 1])
    >>> parse_geojson({"type": "Polygon", "coordinates": [[[0, 0], [1, "x"]]]})
    Traceback (most recent call last):
    ...
    geom.errors.GeoJSONError: coordinates[0][1][1]: expected a number, got 'x' (string)
    """
    if type(obj) is dict:  # parsed JSON, the usual case: none of the checks below apply
        builder = _Builder(operand, label)
        builder.add_object(obj, ())
        return builder.finish()
    fast = _from_shapely(obj)
    if fast is not None:
        builder = _Builder(operand, label)
        builder.add_arrays(*fast)
        return builder.finish()
    if isinstance(obj, os.PathLike):
        obj = _read_path(obj, operand, label)
    elif isinstance(obj, str | bytes | bytearray | memoryview):
        try:
            obj = orjson.loads(obj)
        except orjson.JSONDecodeError as error:
            hint = _path_hint(obj)
            raise GeoJSONError(
                f"not valid JSON: {error}{hint}", operand=operand, label=label
            ) from None
    elif not isinstance(obj, Mapping) and hasattr(obj, "__geo_interface__"):
        obj = obj.__geo_interface__
    builder = _Builder(operand, label)
    builder.add_object(obj, ())
    return builder.finish()


_GEOJSON_SUFFIXES = (".geojson", ".json")
_FILE_SUFFIXES = (*_GEOJSON_SUFFIXES, ".geojsons", ".ndjson", ".shp", ".gpkg", ".fgb", ".parquet")


def _read_path(path: os.PathLike[str], operand: OperandName | None, label: str | None) -> Any:
    """The GeoJSON object in the file ``path`` (one text: a layer is one shape)."""
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix not in _GEOJSON_SUFFIXES:
        raise GeoJSONError(
            f"{os.fspath(path)!r} is not a .geojson or .json file: read other formats and "
            "streams with geom.read(path)",
            operand=operand,
            label=label,
        )
    with open(path, "rb") as file:
        data = file.read()
    try:
        return orjson.loads(data)
    except orjson.JSONDecodeError as error:
        raise GeoJSONError(
            f"{os.fspath(path)}: not valid JSON: {error}", operand=operand, label=label
        ) from None


def _path_hint(text: str | bytes | bytearray | memoryview) -> str:
    """What to say when text that is not JSON looks like a file name instead."""
    if not isinstance(text, str) or len(text) > 4096 or text.lstrip()[:1] in ("{", "["):
        return ""
    if text.lower().endswith(_FILE_SUFFIXES) or os.path.exists(text):
        return (
            f" ({text!r} looks like a file path: a string is read as GeoJSON text; "
            f"pass pathlib.Path({text!r}) or geom.read({text!r}))"
        )
    return ""


def to_geojson(
    coords: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    polygon_offsets: NDArray[np.int64],
    *,
    precision: int | None = None,
    arrays: bool = False,
) -> dict[str, Any]:
    """Write the flat layout as a GeoJSON MultiPolygon with closed rings.

    Ring orientation is kept as given; results of geom operations are already
    in RFC 7946 order (shells counter-clockwise, holes clockwise).

    Parameters
    ----------
    coords, ring_offsets, polygon_offsets : ndarray
        The layout, rings open (the closing vertex is added here).
    precision : int, optional
        3D rings only: coordinates rounded to ``precision`` decimals (their grid is
        in their plane). 2D rings at a precision are computed again by the kernel on
        the grid ``10**-precision`` so that they stay valid: that is
        :meth:`geom.Shape.to_geojson` (or :meth:`geom.Shape.at_precision`), and here
        it is a ``ValueError`` that says so, since this module sits below the kernel's
        seam.
    arrays : bool, default False
        Give each ring as a (k, 2) or (k, 3) numpy array instead of nested lists:
        several times faster to serialize with :func:`dumps` (orjson), for large
        outputs.

    Returns
    -------
    dict
        ``{"type": "MultiPolygon", "coordinates": [...]}``

    Examples
    --------
    >>> coords = np.array([[0, 0], [1, 0], [1, 1]], dtype=float)
    >>> to_geojson(coords, np.array([0, 3]), np.array([0, 1]))
    {'type': 'MultiPolygon', 'coordinates': [[[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]]]]}
    >>> to_geojson(np.array([[0.123, 0.0, 2.0], [1, 0, 2], [1, 1, 2]]), np.array([0, 3]),
    ...            np.array([0, 1]), precision=1)["coordinates"][0][0][0]
    [0.1, 0.0, 2.0]
    """
    if precision is not None and (isinstance(precision, bool) or not isinstance(precision, int)):
        raise TypeError(f"precision must be an int or None, got {precision!r}")
    coords = np.asarray(coords, dtype=np.float64)
    ring_offsets = np.asarray(ring_offsets, dtype=np.int64)
    polygon_offsets = np.asarray(polygon_offsets, dtype=np.int64)
    if precision is not None and coords.ndim == 2 and coords.shape[1] == 2:
        raise ValueError(
            "precision on 2D rings is computed by the kernel, so that the rings written "
            "stay valid: use geom.Shape(coords, ring_offsets, polygon_offsets)"
            f".to_geojson(precision={precision})"
        )
    rings = _closed_rings(coords, ring_offsets, precision, arrays)
    starts = polygon_offsets.tolist()
    polygons = [rings[starts[p] : starts[p + 1]] for p in range(len(starts) - 1)]
    return {"type": "MultiPolygon", "coordinates": polygons}


def dumps(obj: Any) -> bytes:
    """Serialize a GeoJSON mapping to compact UTF-8 JSON (numpy arrays allowed).

    Examples
    --------
    >>> dumps({"type": "MultiPolygon", "coordinates": []})
    b'{"type":"MultiPolygon","coordinates":[]}'
    """
    return orjson.dumps(obj, option=orjson.OPT_SERIALIZE_NUMPY)


# --------------------------------------------------------------------------- output


def closed_layout(
    coords: NDArray[np.float64], ring_offsets: NDArray[np.int64]
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Close every ring (repeat its first vertex) with one gather, no Python loop.

    Returns the new coordinates and ring offsets; polygon offsets are unchanged.
    Empty rings stay empty.

    Examples
    --------
    >>> points, offsets = closed_layout(np.array([[0., 0], [1, 0], [1, 1]]), np.array([0, 3]))
    >>> points.tolist(), offsets.tolist()
    ([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]], [0, 4])
    """
    n_rings = len(ring_offsets) - 1
    if n_rings <= 0:
        return coords[:0], np.zeros(1, dtype=np.int64)
    count = len(coords)
    if n_rings == 1 and count and ring_offsets[0] == 0 and ring_offsets[1] == count:
        # one ring, the usual small answer: one copy
        return np.concatenate((coords, coords[:1])), np.array([0, count + 1], dtype=np.int64)
    lengths = np.diff(ring_offsets)
    closing = (lengths > 0).astype(np.int64)
    out_offsets = np.zeros(n_rings + 1, dtype=np.int64)
    np.cumsum(lengths + closing, out=out_offsets[1:])
    # source index of every output position: ring_offsets[r] .. end, then the start again
    ring_of = np.repeat(np.arange(n_rings, dtype=np.int64), lengths + closing)
    source = (
        np.arange(int(out_offsets[-1]), dtype=np.int64)
        - out_offsets[ring_of]
        + ring_offsets[ring_of]
    )
    last = out_offsets[1:][closing > 0] - 1
    source[last] = ring_offsets[:-1][closing > 0]
    return coords[source], out_offsets


def _closed_rings(
    coords: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    precision: int | None,
    arrays: bool,
) -> list[Any]:
    """Every ring closed, as a list of positions (or a (k, d) array view)."""
    points, out_offsets = closed_layout(coords, ring_offsets)
    if precision is not None:
        # + 0.0 turns the -0.0 that rounding produces into 0.0
        points = np.round(points, precision) + 0.0
    bounds = out_offsets.tolist()
    if arrays:
        return [points[bounds[r] : bounds[r + 1]] for r in range(len(bounds) - 1)]
    flat: list[list[float]] = points.tolist()
    return [flat[bounds[r] : bounds[r + 1]] for r in range(len(bounds) - 1)]


# --------------------------------------------------------------------------- input


def _type_name(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, str):
        return "string"
    if isinstance(value, Mapping):
        return "object"
    if isinstance(value, list | tuple):
        return "array"
    return type(value).__name__


def _is_array(value: Any) -> bool:
    return type(value) is list or isinstance(value, list | tuple | np.ndarray)


def _error(
    message: str, path: Sequence[str | int], operand: OperandName | None, label: str | None = None
) -> GeoJSONError:
    return GeoJSONError(message, path=list(path), operand=operand, label=label)


def _from_shapely(
    obj: Any,
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], list[JSONPath]] | None:
    """Fast path for shapely Polygon and MultiPolygon: no Python-level loops."""
    module = type(obj).__module__
    if not module.startswith("shapely"):
        return None
    try:
        import shapely
    except ImportError:  # pragma: no cover - a shapely object without shapely
        return None
    kind = shapely.get_type_id(obj)
    if kind not in (3, 6):  # Polygon, MultiPolygon
        return None
    if shapely.is_empty(obj):
        return (np.empty((0, 2)), np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64), [])
    include_z = bool(shapely.has_z(obj))
    _, coords, offsets = shapely.to_ragged_array([obj], include_z=include_z)
    if include_z and np.isnan(coords[:, 2]).any():
        # shapely pads parts without z with NaN: that is 2D mixed with 3D, which the
        # general path reports with its location.
        return None
    ring_offsets = np.asarray(offsets[0], dtype=np.int64)
    polygon_offsets = np.asarray(offsets[1], dtype=np.int64)
    n_polygons = len(polygon_offsets) - 1
    if kind == 3:
        paths: list[JSONPath] = [("coordinates",)]
    else:
        paths = [("coordinates", p) for p in range(n_polygons)]
    return (np.ascontiguousarray(coords, dtype=np.float64), ring_offsets, polygon_offsets, paths)


class _Builder:
    """Collects rings while walking a GeoJSON object, then packs the layout."""

    def __init__(self, operand: OperandName | None, label: str | None = None) -> None:
        self.operand = operand
        self.label = label
        self.rings: list[NDArray[np.float64]] = []
        self.owned: list[bool] = []  # whether each ring's array was made here
        self.ring_paths: list[JSONPath] = []
        self.polygon_ring_counts: list[int] = []
        self.polygon_paths: list[JSONPath] = []
        self.prepacked: tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]] | None = (
            None
        )

    # -- walking

    def add_object(self, obj: Any, path: JSONPath, *, inside: str | None = None) -> None:
        # every object level adds one member name to the path
        if sum(isinstance(step, str) for step in path) > MAX_NESTING:
            raise _error(
                f"GeoJSON objects nested more than {MAX_NESTING} levels deep",
                path,
                self.operand,
                self.label,
            )
        if type(obj) is not dict and not isinstance(obj, Mapping):
            if hasattr(obj, "__geo_interface__") and inside is None:
                obj = obj.__geo_interface__
            else:
                raise _error(
                    f"expected a GeoJSON object, got {_type_name(obj)}",
                    path,
                    self.operand,
                    self.label,
                )
        kind = obj.get("type")
        if kind is None:
            raise _error("missing member 'type'", path, self.operand, self.label)
        if not isinstance(kind, str):
            raise _error(
                f"'type' must be a string, got {_type_name(kind)}",
                (*path, "type"),
                self.operand,
                self.label,
            )
        if inside == "FeatureCollection" and kind != "Feature":
            raise _error(
                f"a FeatureCollection holds Features, got {kind}",
                (*path, "type"),
                self.operand,
                self.label,
            )
        if inside == "GeometryCollection" and kind in ("Feature", "FeatureCollection"):
            raise _error(
                f"a GeometryCollection holds geometries, got {kind}",
                (*path, "type"),
                self.operand,
                self.label,
            )
        if kind == "Polygon":
            self.add_polygon(self._member(obj, "coordinates", path), (*path, "coordinates"))
        elif kind == "MultiPolygon":
            polygons = self._member(obj, "coordinates", path)
            self._require_array(polygons, (*path, "coordinates"), "an array of polygons")
            for i, rings in enumerate(polygons):
                self.add_polygon(rings, (*path, "coordinates", i))
        elif kind == "GeometryCollection":
            members = self._member(obj, "geometries", path)
            self._require_array(members, (*path, "geometries"), "an array of geometries")
            for i, member in enumerate(members):
                self.add_object(member, (*path, "geometries", i), inside="GeometryCollection")
        elif kind == "Feature":
            geometry = self._member(obj, "geometry", path)
            if geometry is not None:
                self.add_object(geometry, (*path, "geometry"), inside="Feature")
        elif kind == "FeatureCollection":
            features = self._member(obj, "features", path)
            self._require_array(features, (*path, "features"), "an array of Features")
            for i, feature in enumerate(features):
                self.add_object(feature, (*path, "features", i), inside="FeatureCollection")
        elif kind in _NOT_POLYGONAL:
            raise _error(
                f"{kind} is not polygonal: geom works on Polygon and MultiPolygon "
                "geometries (alone, in a GeometryCollection, or in Features)",
                (*path, "type"),
                self.operand,
                self.label,
            )
        else:
            raise _error(
                f"unknown GeoJSON type {kind!r}; expected one of {', '.join(_KNOWN)}",
                (*path, "type"),
                self.operand,
                self.label,
            )

    def _member(self, obj: Mapping[str, Any], name: str, path: JSONPath) -> Any:
        try:
            return obj[name]
        except KeyError:
            raise _error(f"missing member {name!r}", path, self.operand, self.label) from None

    def _require_array(self, value: Any, path: JSONPath, what: str) -> None:
        if not _is_array(value):
            raise _error(
                f"expected {what}, got {_type_name(value)}", path, self.operand, self.label
            )

    def add_polygon(self, rings: Any, path: JSONPath) -> None:
        self._require_array(rings, path, "an array of rings")
        if len(rings) == 0:
            return  # an empty polygon contributes nothing and keeps no index
        polygon = len(self.polygon_paths)
        for r, ring in enumerate(rings):
            self.rings.append(self._ring_array(ring, (*path, r), polygon, r))
            self.owned.append(not isinstance(ring, np.ndarray))
            self.ring_paths.append((*path, r))
        self.polygon_ring_counts.append(len(rings))
        self.polygon_paths.append(path)

    def add_arrays(
        self,
        coords: NDArray[np.float64],
        ring_offsets: NDArray[np.int64],
        polygon_offsets: NDArray[np.int64],
        paths: list[JSONPath],
    ) -> None:
        self.prepacked = (coords, ring_offsets, polygon_offsets)
        self.polygon_paths = paths

    # -- one ring

    def _ring_array(self, ring: Any, path: JSONPath, polygon: int, r: int) -> NDArray[np.float64]:
        """One ring as an (k, d) float64 array; the fast path is one np.asarray."""
        if isinstance(ring, np.ndarray):
            array = ring
        else:
            self._require_array(ring, path, "an array of positions")
            if len(ring) == 0:
                return np.empty((0, 0), dtype=np.float64)
            try:
                array = np.asarray(ring)
            except (ValueError, TypeError):
                array = None  # ragged: some position has a different length
        if (
            array is not None
            and array.ndim == 2
            and array.shape[1] in (2, 3)
            and array.dtype.kind in "fiu"
            and (array is ring or not _has_booleans(ring))
        ):
            return np.ascontiguousarray(array, dtype=np.float64)
        if array is not None and array.ndim == 2 and array.shape[0] == 0:
            return np.empty((0, 0), dtype=np.float64)
        return self._ring_slowly(ring, path, polygon, r)

    def _ring_slowly(self, ring: Any, path: JSONPath, polygon: int, r: int) -> NDArray[np.float64]:
        """Walk the ring position by position to say exactly what is wrong."""
        rows: list[list[float]] = []
        first_dim = 0
        for v, position in enumerate(ring):
            where = (*path, v)
            if not _is_array(position):
                raise _error(
                    f"expected a position (an array of 2 or 3 numbers), got {_type_name(position)}",
                    where,
                    self.operand,
                    self.label,
                )
            if len(position) < 2:
                raise _error(
                    f"a position needs at least 2 numbers (x, y), got {len(position)}",
                    where,
                    self.operand,
                    self.label,
                )
            if len(position) > 3:
                raise _error(
                    f"a position has 2 (x, y) or 3 (x, y, z) numbers, got {len(position)}",
                    where,
                    self.operand,
                    self.label,
                )
            row = []
            for k, value in enumerate(position):
                if isinstance(value, bool) or not isinstance(value, int | float | np.number):
                    shown = repr(value) if isinstance(value, str) else _type_name(value)
                    suffix = f" ({_type_name(value)})" if isinstance(value, str) else ""
                    raise _error(
                        f"expected a number, got {shown}{suffix}",
                        (*where, k),
                        self.operand,
                        self.label,
                    )
                try:
                    row.append(float(value))
                except OverflowError:
                    row.append(math.inf)  # reported as non-finite in finish()
            if first_dim == 0:
                first_dim = len(row)
            elif len(row) != first_dim:
                raise InvalidGeometryError(
                    "mixes 2D and 3D positions "
                    f"(vertex 0 has {first_dim} coordinates, vertex {v} has {len(row)})",
                    kind="mixed_dimensions",
                    label=self.label,
                    operand=self.operand,
                    polygon=polygon,
                    ring=r,
                    vertex=v,
                    path=list(where),
                )
            rows.append(row)
        return np.asarray(rows, dtype=np.float64).reshape(len(rows), first_dim or 2)

    # -- packing

    def finish(self) -> Layout:
        if self.prepacked is not None:
            coords, ring_offsets, polygon_offsets = self.prepacked
        else:
            coords, ring_offsets, polygon_offsets = self._pack()
        _check_finite(
            coords, ring_offsets, polygon_offsets, self.operand, self.label, self.polygon_paths
        )
        return Layout(coords, ring_offsets, polygon_offsets, tuple(self.polygon_paths))

    def _pack(self) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]:
        rings = self.rings
        if len(rings) == 1 and self.owned[0] and rings[0].shape[0]:
            # one ring read from JSON here (the usual small polygon): nobody else holds it
            count = rings[0].shape[0]
            return rings[0], np.array([0, count], dtype=np.int64), np.array([0, 1], dtype=np.int64)
        lengths = [ring.shape[0] for ring in rings]
        dims = [ring.shape[1] for ring, length in zip(rings, lengths, strict=True) if length]
        dim = dims[0] if dims else 2
        if any(d != dim for d in dims):
            self._raise_mixed_dimensions(dim)
        if any(lengths):
            coords = np.concatenate([ring for ring in rings if ring.shape[0]])
        else:
            coords = np.empty((0, dim), dtype=np.float64)
        # offsets summed in Python: np.cumsum converting a short list cost more than
        # the rest of reading a small polygon
        ring_offsets = np.array(list(itertools.accumulate(lengths, initial=0)), dtype=np.int64)
        counts = self.polygon_ring_counts
        polygon_offsets = np.array(list(itertools.accumulate(counts, initial=0)), dtype=np.int64)
        return coords, ring_offsets, polygon_offsets

    def _raise_mixed_dimensions(self, dim: int) -> None:
        index = 0
        for p, count in enumerate(self.polygon_ring_counts):
            for r in range(count):
                ring = self.rings[index]
                if ring.shape[0] > 0 and ring.shape[1] != dim:
                    where = (*self.ring_paths[index], 0)
                    raise InvalidGeometryError(
                        f"{ring.shape[1]}D position in a "
                        f"shape whose first ring is {dim}D; all positions must be 2D or all 3D",
                        kind="mixed_dimensions",
                        label=self.label,
                        operand=self.operand,
                        polygon=p,
                        ring=r,
                        vertex=0,
                        path=list(where),
                    )
                index += 1
        raise AssertionError("unreachable: no ring of another dimension")  # pragma: no cover


def _has_booleans(ring: Any) -> bool:
    """Whether a ring of positions holds a boolean, which numpy would read as 0 or 1
    (JSON ``true`` is not a number); one pass at C speed over the values."""
    return bool in set(map(type, itertools.chain.from_iterable(ring)))


def _check_finite(
    coords: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    polygon_offsets: NDArray[np.int64],
    operand: OperandName | None,
    label: str | None,
    polygon_paths: Sequence[JSONPath],
) -> None:
    finite = np.isfinite(coords)
    if finite.all():
        return
    index = int(np.flatnonzero(~finite.all(axis=1))[0])
    ring = int(np.searchsorted(ring_offsets, index, side="right")) - 1
    polygon = int(np.searchsorted(polygon_offsets, ring, side="right")) - 1
    ring_in_polygon = ring - int(polygon_offsets[polygon])
    vertex = index - int(ring_offsets[ring])
    values = ", ".join(repr(float(c)) for c in coords[index])
    path: list[str | int] | None = None
    if 0 <= polygon < len(polygon_paths):
        path = [*polygon_paths[polygon], ring_in_polygon, vertex]
    raise InvalidGeometryError(
        f"non-finite coordinate ({values})",
        kind="non_finite",
        label=label,
        operand=operand,
        polygon=polygon,
        ring=ring_in_polygon,
        vertex=vertex,
        path=path,
    )
