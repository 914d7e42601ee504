"""Layers: lists of GeoJSON features, and the operations the CLI runs on them.

A *layer* is a list of :class:`Feature` objects read from GeoJSON records (a
FeatureCollection, a Feature, a bare geometry, or a stream of those). Each
feature is read on its own with the layer's fill rule, then *normalized* (its
union with nothing), so that everything below works on valid OGC polygons with
RFC 7946 winding, and a problem is reported once, with the feature's index.

Operations, all returning a new layer:

:func:`each`
    ``op(feature, b)`` for every feature of a layer and one shape ``b``, the
    feature's properties and id kept (one result per feature, empty or not).
:func:`dissolve`
    The union of all features, or of the features with the same value of a
    property, the other properties aggregated (:mod:`geom.aggregate`).
:func:`overlay`
    Feature by feature, like ``geopandas.overlay``: ``intersection`` (the
    pairwise intersections, properties of both), ``union`` (those, plus the
    parts of each side that the other does not cover), ``identity`` (the
    intersections plus each left feature minus all of the right layer),
    ``difference`` (each left feature minus all of the right layer, left
    properties only) and ``xor`` (the parts of each side the other does not
    cover). Property names found on both sides get suffixes (``_1``, ``_2``);
    the side a piece does not come from has nulls.

Overlay and dissolve run in :mod:`geom.batched`, on the layer's normalized
regions held as one set of ragged arrays, as :func:`geom.overlay` and
:func:`geom.dissolve` run on GeoDataFrames: pairs of features whose bounding
boxes are disjoint are never handed to the kernel (one R-tree walk picks the
candidates), the pieces of all pairs and the remainders ("minus all of the right
layer" is the difference with the union of the candidates alone) are each one
kernel call, and a dissolve group is one operand holding all its features'
polygons (under polygon structure, the parts of an operand are unioned).

Examples
--------
>>> import geom.layer as layer
>>> square = lambda x, y, **props: {"type": "Feature", "properties": props, "geometry": {
...     "type": "Polygon", "coordinates": [[[x, y], [x + 2, y], [x + 2, y + 2], [x, y + 2]]]}}
>>> left, _ = layer.normalized(layer.read_features([square(0, 0, name="a")]))
>>> right, _ = layer.normalized(layer.read_features([square(1, 1, name="b"), square(5, 5)]))
>>> [(f.properties, f.shape.area) for f in layer.overlay(left, right, "intersection")]
[({'name_1': 'a', 'name_2': 'b'}, 1.0)]
>>> [(f.properties, f.shape.area) for f in layer.overlay(left, right, "difference")]
[({'name': 'a'}, 3.0)]
"""

from __future__ import annotations

import copy
import dataclasses
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import orjson
from numpy.typing import NDArray

from geom import core
from geom.aggregate import Aggregation, aggregate
from geom.core import Shape, check_fill_rule
from geom.errors import DegenerateGeometryWarning, GeoJSONError, InvalidGeometryError
from geom.index import BoxIndex
from geom.io import to_geojson

__all__ = [
    "OVERLAY_HOWS",
    "Feature",
    "dissolve",
    "each",
    "feature_geojson",
    "normalized",
    "normalized_shape",
    "overlay",
    "problems",
    "read_features",
    "result_properties",
]

OVERLAY_HOWS = ("intersection", "union", "identity", "difference", "xor")
"""The ``how`` values of :func:`overlay` (``symmetric_difference`` is an alias of xor)."""

Progress = Callable[[int, int], None]
"""Called with (done, total) as a long operation advances."""

_GEOMETRIES = ("Polygon", "MultiPolygon", "GeometryCollection")


@dataclass(frozen=True, slots=True)
class Feature:
    """One feature of a layer.

    Attributes
    ----------
    index : int
        Position in the layer it was read from (results keep their source's).
    source : Shape or None
        The region as read: rings as given, with the layer's fill rule (what
        :func:`geom.validate` checks). None for a null geometry.
    properties : dict or None
        The GeoJSON properties (None when the feature had ``null``).
    id : str, int or None
        The GeoJSON Feature ``id``, if any.
    shape : Shape or None
        The normalized region (valid, RFC 7946 winding), once
        :func:`normalized` has run or for results; None for a null geometry.
    vertices : int
        Positions as given in the file (closing positions included).
    """

    index: int
    source: Shape | None
    properties: dict[str, Any] | None = None
    id: Any = None
    shape: Shape | None = None
    vertices: int = 0

    @property
    def region(self) -> Shape:
        """The normalized region; an empty shape for a null geometry.

        Raises
        ------
        ValueError
            The feature was not normalized (see :func:`normalized`).
        """
        if self.shape is not None:
            return self.shape
        if self.source is None:
            return _EMPTY
        raise ValueError(f"feature {self.index} is not normalized: call geom.layer.normalized")


_EMPTY = Shape(np.empty((0, 2)), [0], [0])


# --------------------------------------------------------------------------- reading


def read_features(records: Iterable[Any], fill_rule: str | None = None) -> list[Feature]:
    """The features of GeoJSON records, each read on its own.

    Parameters
    ----------
    records : iterable
        GeoJSON objects (mappings): FeatureCollections (each of their features
        counts), Features, and bare polygonal geometries (a feature without
        properties). A GeoJSON text sequence is one record per text.
    fill_rule : {None, "evenodd", "nonzero", "positive", "negative"}
        How each feature's rings define its region.

    Returns
    -------
    list of Feature
        Numbered in order from 0, not yet normalized.

    Raises
    ------
    GeoJSONError, InvalidGeometryError
        Messages start with ``feature N`` (and say polygon, ring, vertex and the
        JSON path within the feature, where they apply).

    Examples
    --------
    >>> features = read_features([{"type": "FeatureCollection", "features": [
    ...     {"type": "Feature", "id": 7, "properties": {"name": "x"}, "geometry": None}]}])
    >>> features[0].index, features[0].id, features[0].properties, features[0].source
    (0, 7, {'name': 'x'}, None)
    >>> read_features([{"type": "Point", "coordinates": [0, 0]}])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geom.errors.GeoJSONError: feature 0: type: Point is not polygonal: ...
    """
    fill = check_fill_rule(fill_rule)
    features: list[Feature] = []
    for record in records:
        for obj in _feature_objects(record, len(features)):
            features.append(_read_feature(obj, len(features), fill))
    return features


def _feature_objects(record: Any, first: int) -> Iterable[Any]:
    """The features of one record: its own features if a FeatureCollection, else itself."""
    if isinstance(record, Mapping) and record.get("type") == "FeatureCollection":
        members = record.get("features")
        if not isinstance(members, list):
            raise GeoJSONError(
                "a FeatureCollection needs an array here, "
                f"got {_json_type(members) if 'features' in record else 'none'}",
                path=["features"],
                label=f"feature {first}",
            )
        return members
    return (record,)


def _read_feature(obj: Any, index: int, fill: str | None) -> Feature:
    label = f"feature {index}"
    if not isinstance(obj, Mapping):
        raise GeoJSONError(f"{label}: expected a GeoJSON Feature, got {_json_type(obj)}")
    kind = obj.get("type")
    properties: dict[str, Any] | None = None
    identifier = None
    if kind == "Feature":
        raw = obj.get("properties")
        if raw is not None and not isinstance(raw, Mapping):
            raise GeoJSONError(
                f"must be an object or null, got {_json_type(raw)}",
                path=["properties"],
                label=label,
            )
        properties = dict(raw) if raw is not None else None
        identifier = obj.get("id")
        if "geometry" in obj and obj["geometry"] is None:
            return Feature(index, None, properties, identifier)
    elif kind not in _GEOMETRIES:
        properties = {}
    # the parser says what is wrong with anything else (a Point, a missing member...)
    source = core.as_shape(obj, fill, None, label)
    return Feature(index, source, properties, identifier, vertices=len(source.input_layout.coords))


def _json_type(value: Any) -> str:
    """The JSON name of a parsed value's type, for messages."""
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int | float):
        return "number"
    for kind, name in ((str, "string"), (list, "array"), (Mapping, "object")):
        if isinstance(value, kind):
            return name
    return "null" if value is None else type(value).__name__


def normalized(
    features: Sequence[Feature],
    grid_size: float | None = None,
    on_progress: Progress | None = None,
) -> tuple[list[Feature], list[str]]:
    """Every feature with its normalized region (:attr:`Feature.shape`) computed.

    Parameters
    ----------
    features : sequence of Feature
    grid_size : float, optional
        Grid spacing for the normalization (default: fitted to each feature).
    on_progress : callable, optional
        Called as ``on_progress(done, total)``.

    Returns
    -------
    features : list of Feature
    warnings : list of str
        One message per feature that had rings bounding nothing (fewer than
        three distinct points on the grid, or all on one line); they were
        dropped.

    Raises
    ------
    InvalidGeometryError
        A feature cannot be normalized (3D rings not on one plane, a coordinate
        too large for the grid); the message starts with ``feature N``.
    """
    grid = core.check_grid_size(grid_size)
    out: list[Feature] = []
    messages: list[str] = []
    for done, feature in enumerate(features, 1):
        if feature.source is None or feature.shape is not None:
            out.append(feature)
        else:
            shape, message = _normalize(feature.source, f"feature {feature.index}", grid)
            if message is not None:
                messages.append(message)
            out.append(dataclasses.replace(feature, shape=shape))
        if on_progress is not None:
            on_progress(done, len(features))
    return out, messages


def normalized_shape(
    obj: Any, fill_rule: str | None = None, grid_size: float | None = None, label: str = "shape"
) -> tuple[Shape, str | None]:
    """``obj`` read as one shape (all its features together) and normalized.

    Returns the shape and the warning about degenerate rings, if any; errors
    and the warning name the shape ``label``.

    Examples
    --------
    >>> shape, warning = normalized_shape({"type": "Polygon", "coordinates": [
    ...     [[0, 0], [0, 1], [1, 1], [1, 0]], [[2, 2], [3, 3], [2, 2]]]}, label="b")
    >>> shape.area, warning  # doctest: +ELLIPSIS
    (1.0, '1 degenerate ring (...) contributed nothing: b, polygon 0, ring 1 (coordinates[1])')
    """
    source = core.as_shape(obj, check_fill_rule(fill_rule), None, label)
    return _normalize(source, label, core.check_grid_size(grid_size))


def _normalize(source: Shape, label: str, grid: float | None) -> tuple[Shape, str | None]:
    """The union of ``source`` with nothing, and the degenerate-ring warning."""
    outcome = core.normalize(source, grid, label)
    warning = outcome.degenerate_warning()
    return outcome.shape, None if warning is None else str(warning)


def problems(feature: Feature, rfc7946: bool = False) -> list[core.Problem]:
    """Every reason the feature's rings (as given) are not valid; see :func:`geom.validate`.

    Raises
    ------
    InvalidGeometryError
        The rings cannot be checked (3D rings not on one plane, say); the
        message starts with ``feature N``.

    Examples
    --------
    >>> bowtie = {"type": "Polygon", "coordinates": [[[0, 0], [2, 2], [2, 0], [0, 2]]]}
    >>> [p.reason for p in problems(read_features([bowtie])[0])]  # doctest: +ELLIPSIS
    ['ring encloses no area', 'ring crosses itself near [1.0, 1.0]']
    """
    if feature.source is None:
        return []
    try:
        return core.validate(feature.source, rfc7946)
    except InvalidGeometryError as error:
        raise _located(error, f"feature {feature.index}", separator=", ") from None


def result_properties(op: str, result: Shape) -> dict[str, Any]:
    """The properties of the Feature an operation's result is written as, by the CLI
    and the HTTP service alike: ``op``, ``area``, ``vertices`` and ``grid_unit``.

    Examples
    --------
    >>> import geom
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> result_properties("union", geom.union(square, square))  # doctest: +ELLIPSIS
    {'op': 'union', 'area': 1.0, 'vertices': 4, 'grid_unit': ...}
    """
    return {
        "op": op,
        "area": result.area,
        "vertices": result.vertex_count,
        "grid_unit": result.grid_unit,
    }


def feature_geojson(feature: Feature, precision: int | None = None) -> dict[str, Any]:
    """A GeoJSON Feature mapping: the normalized region as a MultiPolygon.

    Coordinates are numpy arrays (serialize with :func:`geom.io.dumps`). With
    ``precision`` the region is computed again on the grid ``10**-precision``
    (:meth:`geom.Shape.at_precision`) and written as that; rings that collapse
    warn with :class:`~geom.DegenerateGeometryWarning`, naming the feature.

    Examples
    --------
    >>> sliver = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0.04, 0.03]]]}
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     out = feature_geojson(normalized(read_features([sliver]))[0][0], precision=1)
    >>> out["geometry"]["coordinates"], str(caught[0].message)[:33]
    ([], 'feature 0: 1 degenerate ring (few')
    """
    out: dict[str, Any] = {"type": "Feature"}
    if feature.id is not None:
        out["id"] = feature.id
    geometry = None
    if feature.source is not None or feature.shape is not None:
        region = feature.region
        if precision is not None:
            snapped = core.at_precision(region, precision, on_degenerate="ignore")
            collapsed = snapped.degenerate_warning()
            if collapsed is not None:
                message = f"feature {feature.index}: {collapsed}"
                warnings.warn(DegenerateGeometryWarning(message, snapped.degenerate), stacklevel=2)
            region = snapped.shape
        geometry = to_geojson(
            region.coords,
            region.ring_offsets,
            region.polygon_offsets,
            precision=precision if region.dimension == 3 else None,
            arrays=True,
        )
    out["geometry"] = geometry
    out["properties"] = feature.properties
    return out


# --------------------------------------------------------------------------- operations


def each(
    op: str,
    features: Sequence[Feature],
    b: Shape,
    *,
    grid_size: float | None = None,
    on_progress: Progress | None = None,
) -> list[Feature]:
    """``op(feature, b)`` for every (normalized) feature; properties and ids kept.

    ``b`` should be a normalized shape (a result). For intersection and
    difference only the polygons of ``b`` whose boxes meet the feature's box
    take part. The pairs go to the kernel in chunks, computed over threads
    (``GEOM_THREADS``, else every core), each result the one a call of its own
    gives.

    Examples
    --------
    >>> import geom
    >>> features, _ = normalized(read_features([{"type": "Polygon",
    ...     "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2]]]}]))
    >>> b = geom.union_all([{"type": "Polygon", "coordinates": [[[1, 0], [3, 0], [3, 2], [1, 2]]]}])
    >>> [f.shape.area for f in each("difference", features, b)]
    [2.0]
    """
    name = core.check_operation(op)
    grid = core.check_grid_size(grid_size)
    selective = name in ("intersection", "difference")
    index = BoxIndex(_polygon_boxes(b)) if selective else None
    results: list[Shape] = []
    work: list[tuple[int, Shape, Shape]] = []  # (position, feature's region, its operand b)
    for k, feature in enumerate(features):
        a = feature.region
        operand, nothing = b, b.is_empty
        if index is not None and not a.is_empty:
            ids = index.query(_xy_bounds(a))
            operand, nothing = _polygons(b, ids), not len(ids)
        if a.is_empty and selective:
            results.append(_EMPTY)
        elif nothing:
            results.append(_EMPTY if name == "intersection" else a)
        else:
            results.append(_EMPTY)
            work.append((k, a, operand))
    threads = core.thread_count()
    # In chunks, so that progress is reported while the kernel's threads work.
    for start in range(0, len(work), _EACH_CHUNK):
        chunk = work[start : start + _EACH_CHUNK]
        entries = core.boolean_pairs(name, [(a, o) for _, a, o in chunk], grid, "ignore", threads)
        for (k, _, _), entry in zip(chunk, entries, strict=True):
            if isinstance(entry, InvalidGeometryError):
                raise _located(entry, f"feature {features[k].index}") from None
            if isinstance(entry, Exception):
                raise entry
            results[k] = entry.shape
        if on_progress is not None:
            on_progress(chunk[-1][0] + 1, len(features))
    if on_progress is not None and features:
        on_progress(len(features), len(features))
    return [
        dataclasses.replace(feature, shape=result)
        for feature, result in zip(features, results, strict=True)
    ]


_EACH_CHUNK = 256
"""Pairs :func:`each` hands to the kernel at once."""


def dissolve(
    features: Sequence[Feature],
    by: str | None = None,
    *,
    agg: Aggregation | None = None,
    grid_size: float | None = None,
    on_progress: Progress | None = None,
) -> list[Feature]:
    """The union of all features, or one union per value of property ``by``,
    with the other properties aggregated, as ``GeoDataFrame.dissolve`` does.

    Groups are sorted by their value (numbers, then strings, then other JSON
    values by their text); features without the property (or with ``null``)
    form the group of ``null``, last. Each result's properties are ``{by:
    value}`` followed by every other property of the layer (in order of first
    appearance), aggregated over the group by ``agg`` (default: the first
    value that is not null; see :mod:`geom.aggregate`).

    Raises
    ------
    ValueError
        No feature has the property ``by`` (a misspelt name, most likely); an
        aggregation does not apply to a group's values (the message names the
        property and the group).

    Examples
    --------
    >>> square = lambda x, kind, pop: {"type": "Feature", "properties": {"kind": kind, "pop": pop},
    ...     "geometry": {"type": "Polygon",
    ...                  "coordinates": [[[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]]}}
    >>> rows = [square(5, "b", 1), square(0, "a", 2), square(1, "a", 3)]
    >>> layer, _ = normalized(read_features(rows))
    >>> [(f.properties, f.shape.area, len(f.shape)) for f in dissolve(layer, "kind")]
    [({'kind': 'a', 'pop': 2}, 2.0, 1), ({'kind': 'b', 'pop': 1}, 1.0, 1)]
    >>> [f.properties for f in dissolve(layer, "kind", agg=Aggregation.parse(["pop=sum"]))]
    [{'kind': 'a', 'pop': 5}, {'kind': 'b', 'pop': 1}]
    """
    grid = core.check_grid_size(grid_size)
    spec = agg if agg is not None else Aggregation()
    groups: dict[bytes, tuple[Any, list[Feature], list[int]]] = {}
    found = by is None
    for row, feature in enumerate(features):
        value = None
        if by is not None and feature.properties is not None and by in feature.properties:
            value = feature.properties[by]
            found = True
        key = orjson.dumps(value, option=orjson.OPT_SORT_KEYS)
        group = groups.setdefault(key, (value, [], []))
        group[1].append(feature)
        group[2].append(row)
    if not found:
        raise ValueError(f"no feature has the property {by!r}")
    columns = [column for column in _columns(features) if column != by]
    ordered = sorted(groups.items(), key=lambda item: _group_order(item[1][0], item[0]))
    from geom import batched  # needs numpy only; imported on use, as geom.dataframes

    regions = batched.from_shapes([f.region for f in features], "feature")
    out: list[Feature] = []
    for done, (_, (value, members, rows)) in enumerate(ordered, 1):
        where = f"the features with {by} = {value!r}" if by is not None else "the features"
        try:
            union = batched.dissolve(regions, rows, grid)
        except InvalidGeometryError as error:
            raise _located(error, where) from None
        properties = {by: value} if by is not None else {}
        for column in columns:
            values = [(f.properties or {}).get(column) for f in members]
            try:
                properties[column] = aggregate(spec.name_for(column), values)
            except ValueError as error:
                raise ValueError(f"property {column!r} of {where}: {error}") from None
        out.append(Feature(done - 1, None, properties, shape=union))
        if on_progress is not None:
            on_progress(done, len(groups))
    return out


def _group_order(value: Any, key: bytes) -> tuple[int, Any]:
    """Where a group goes: numbers by value, then strings, then other values by their
    JSON text, then null (pandas puts missing keys last too, with ``dropna=False``)."""
    if value is None:
        return (3, b"")
    if isinstance(value, int | float) and not isinstance(value, bool):
        return (0, value)
    if isinstance(value, str):
        return (1, value)
    return (2, key)


def overlay(
    left: Sequence[Feature],
    right: Sequence[Feature],
    how: str,
    *,
    suffixes: tuple[str, str] = ("_1", "_2"),
    grid_size: float | None = None,
    names: tuple[str, str] = ("left", "right"),
    on_progress: Progress | None = None,
) -> list[Feature]:
    """Overlay two layers feature by feature, as ``geopandas.overlay`` does.

    Parameters
    ----------
    left, right : sequence of Feature
        Normalized layers (see :func:`normalized`).
    how : {"intersection", "union", "identity", "difference", "xor"}
        See the module docs; ``symmetric_difference`` is an alias of ``xor``.
    suffixes : (str, str)
        Appended to property names that both layers use.
    grid_size : float, optional
        Grid spacing of every operation (default: fitted to each pair).
    names : (str, str)
        How error messages name the layers.
    on_progress : callable, optional
        Called as ``on_progress(done, total)``; total is the number of features
        that are processed (left, plus right for union and xor).

    Returns
    -------
    list of Feature
        Intersection pieces first (by left feature, then right feature), then
        the left remainders, then the right ones; pieces with no area are left
        out. Every result has every property column of the sides it can come
        from (nulls where the side does not contribute).
    """
    kind = core.ALIASES.get(how, how)
    if kind not in OVERLAY_HOWS:
        raise ValueError(f"how must be one of {', '.join(OVERLAY_HOWS)}; got {how!r}")
    grid = core.check_grid_size(grid_size)
    left_columns, right_columns = _columns(left), _columns(right)
    if kind == "difference":
        left_names = {column: column for column in left_columns}
        right_names: dict[str, str] = {}
    else:
        shared = set(left_columns) & set(right_columns)
        left_names = {c: c + suffixes[0] if c in shared else c for c in left_columns}
        right_names = {c: c + suffixes[1] if c in shared else c for c in right_columns}

    def properties(left_feature: Feature | None, right_feature: Feature | None) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for names_of, feature in ((left_names, left_feature), (right_names, right_feature)):
            values = (feature.properties if feature is not None else None) or {}
            for column, name in names_of.items():
                out[name] = values.get(column)
        return out

    from geom import batched  # needs numpy only; imported on use, as geom.dataframes

    left_rows, right_rows = (
        batched.from_shapes([f.region for f in features], f"{name} feature")
        for features, name in ((left, names[0]), (right, names[1]))
    )
    pieces = batched.overlay(left_rows, right_rows, kind, grid_size=grid, on_progress=on_progress)
    return [
        Feature(
            k,
            None,
            properties(left[i] if i >= 0 else None, right[j] if j >= 0 else None),
            shape=shape,
        )
        for k, (i, j, shape) in enumerate(
            zip(pieces.left.tolist(), pieces.right.tolist(), pieces.shapes, strict=True)
        )
    ]


# --------------------------------------------------------------------------- helpers


def _columns(features: Iterable[Feature]) -> list[str]:
    """Every property name of a layer, in order of first appearance."""
    names: dict[str, None] = {}
    for feature in features:
        if feature.properties:
            names.update(dict.fromkeys(feature.properties))
    return list(names)


def _located(
    error: InvalidGeometryError, where: str, separator: str = ": "
) -> InvalidGeometryError:
    """The error again, its message prefixed by which features it concerns."""
    located = copy.copy(error)
    if separator == ": ":
        located.context = where
    else:  # "feature 3, polygon 0, ...": the feature names the operand
        located.label = where
    return located


def _xy_bounds(shape: Shape) -> tuple[float, float, float, float]:
    """``(minx, miny, maxx, maxy)`` of a shape in 2D or 3D (NaN when empty)."""
    bounds = shape.bounds
    d = shape.dimension
    return (bounds[0], bounds[1], bounds[d], bounds[d + 1])


def _polygon_boxes(shape: Shape) -> NDArray[np.float64]:
    """The (x, y) box of every polygon of a normalized shape, one row each."""
    coords, rings, polygons = shape.coords, shape.ring_offsets, shape.polygon_offsets
    if len(polygons) <= 1:
        return np.empty((0, 4))
    # a polygon's vertices are contiguous: from its shell's start to its last ring's end
    starts = rings[polygons[:-1]]
    xy = coords[:, :2]
    return np.hstack([np.minimum.reduceat(xy, starts), np.maximum.reduceat(xy, starts)])


def _polygons(shape: Shape, ids: NDArray[np.int64]) -> Shape:
    """The shape made of some of its polygons (by index, sorted)."""
    if len(ids) == len(shape):
        return shape
    if not len(ids):
        return _EMPTY
    coords, rings, polygons = shape.coords, shape.ring_offsets, shape.polygon_offsets
    parts, ring_counts, ring_parts = [], [], []
    for p in ids.tolist():
        first, last = int(polygons[p]), int(polygons[p + 1])
        parts.append(coords[int(rings[first]) : int(rings[last])])
        ring_parts.append(np.diff(rings[first : last + 1]))
        ring_counts.append(last - first)
    ring_offsets = np.concatenate([[0], np.cumsum(np.concatenate(ring_parts))])
    polygon_offsets = np.concatenate([[0], np.cumsum(ring_counts)])
    return Shape(np.concatenate(parts), ring_offsets, polygon_offsets)
