"""One adapter per engine and layer task: the same layers in, pieces out.

The tasks (:data:`TASKS`), on the layers of :mod:`benchmarks.layers`:

``dissolve``
    the union of every parcel: one answer;
``dissolve by zone``
    the union of the parcels of each zone: one answer per zone;
``overlay``
    the intersection of every parcel with every district it meets: one piece per
    (parcel, district) pair whose intersection has area.

As :mod:`benchmarks.engines` does for two operands, an adapter splits a call into
``convert`` (from the layers' coordinate arrays to the engine's native objects),
``operate`` (the task alone) and ``output`` (back to coordinate arrays, a list of
:class:`Piece`); the *whole call* is the three. Each engine is called as its
documentation recommends for the task:

- geom: ``geom.union_all`` on the layer's polygons as one operand (the flat arrays
  make one :class:`geom.Shape`), and on the parcels as a column of shapely geometries
  (``geom.union_all(geometries)``, as ``geom.union_all(frame.geometry)`` is called);
  ``geom.dissolve(frame, by="zone")``; ``geom.overlay(parcels, districts)`` on
  GeoDataFrames, and the array path a script without frames takes (geom's packed
  R-tree for the pairs whose boxes meet, one ragged kernel call on them:
  ``geom.core.boolean_ragged``, what ``geom.overlay`` runs, without the frames);
- shapely (GEOS): ``shapely.union_all`` and ``shapely.coverage_union_all`` (the layers
  are coverages, so its answer is valid here); geopandas' ``dissolve`` (unary union, and
  ``method="coverage"``); the vectorized overlay, ``STRtree.query(parcels,
  predicate="intersects")`` then ``shapely.intersection`` of the pairs, and
  ``geopandas.overlay``;
- manifold3d: a ``CrossSection`` per feature (its constructor runs a Clipper 2 union),
  ``CrossSection.batch_boolean(parts, OpType.Add)`` per answer, and for the overlay
  ``a ^ b`` on the pairs whose boxes meet (from an ``STRtree`` of the boxes).

Integer engines get the coordinates centred and scaled as in :mod:`benchmarks.engines`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import numpy as np

from benchmarks import cross_sections
from benchmarks.engines import MANIFOLD_BITS, Output, _concat_rings, _frame
from benchmarks.families import Polygons
from benchmarks.layers import Layer

__all__ = ["LAYER_ENGINES", "TASKS", "LayerCase", "LayerEngine", "Piece", "available"]

TASKS = ("dissolve", "dissolve by zone", "overlay")


@dataclass(frozen=True)
class LayerCase:
    """The parcels of a size and the districts over them."""

    size: int
    parcels: Layer
    districts: Layer

    def vertices(self, task: str) -> int:
        """Input vertices of ``task`` (the districts count for the overlay)."""
        extra = self.districts.vertices if task == "overlay" else 0
        return self.parcels.vertices + extra


@dataclass(frozen=True)
class Piece:
    """One answer: a group's union (``key`` the group) or an overlay piece (``key`` the
    (parcel, district) pair)."""

    key: Any
    output: Output


@dataclass(frozen=True)
class LayerEngine:
    """An adapter for one task (see the module docs)."""

    name: str
    task: str
    package: str
    description: str
    convert: Callable[[LayerCase], Any]
    operate: Callable[[Any], Any]
    output: Callable[[Any, Any], list[Piece]]

    def version(self) -> str:
        try:
            return version(self.package)
        except PackageNotFoundError:
            return "?"


# --------------------------------------------------------------------------- conversions


def _shapely_column(layer: Layer) -> Any:
    return layer.shapely()


def _frame_of(layer: Layer, key: str) -> Any:
    import geopandas

    return geopandas.GeoDataFrame(
        {key: np.arange(layer.features), "zone": layer.zone_labels()}, geometry=layer.shapely()
    )


def _polygonal(geometries: Any) -> Any:
    """Each geometry's polygonal parts (a collection, line or point keeps only those)."""
    import shapely

    out = np.asarray(geometries, dtype=object).copy()
    mixed = np.flatnonzero(~np.isin(shapely.get_type_id(out), (3, 6)))
    for k in mixed.tolist():
        parts = shapely.get_parts(out[k])
        parts = shapely.get_parts(parts[np.isin(shapely.get_type_id(parts), (3, 6))])
        out[k] = shapely.multipolygons(parts) if len(parts) else shapely.Polygon()
    return out


def _shapely_pieces(keys: list[Any], geometries: Any) -> list[Piece]:
    """The non-empty polygonal geometries as pieces: one ``to_ragged_array`` call for all,
    then each piece's slices."""
    import shapely

    polygonal = _polygonal(geometries)
    kept = np.flatnonzero(~shapely.is_empty(polygonal))
    if not len(kept):
        return []
    as_multi = shapely.multipolygons(
        shapely.get_parts(polygonal[kept]), indices=_part_index(polygonal[kept])
    )
    _, coords, (rings, polygons, parts) = shapely.to_ragged_array(as_multi)
    out = []
    for n, k in enumerate(kept.tolist()):
        p0, p1 = int(parts[n]), int(parts[n + 1])
        r0, r1 = int(polygons[p0]), int(polygons[p1])
        c0, c1 = int(rings[r0]), int(rings[r1])
        output = Output(
            coords[c0:c1], rings[r0 : r1 + 1] - c0, polygons[p0 : p1 + 1] - r0, closed=True
        )
        out.append(Piece(keys[k], output))
    return out


def _part_index(geometries: Any) -> Any:
    """For ``get_parts(geometries)``: the geometry each part comes from."""
    import shapely

    counts = shapely.get_num_geometries(geometries)
    return np.repeat(np.arange(len(geometries)), counts)


def _geom_output(shape: Any) -> Output:
    return Output(shape.coords, shape.ring_offsets, shape.polygon_offsets)


def _sections(layer: Layer, frame: Any) -> list[Any]:
    """A manifold3d CrossSection per feature, in ``frame``'s coordinates."""
    moved = frame.forward(layer.coords)
    out = []
    for k in range(layer.features):
        first, last = int(layer.part_offsets[k]), int(layer.part_offsets[k + 1])
        r0, r1 = int(layer.polygon_offsets[first]), int(layer.polygon_offsets[last])
        cuts = layer.ring_offsets[r0 : r1 + 1]
        out.append(
            cross_sections.cross_section(np.split(moved[cuts[0] : cuts[-1]], cuts[1:-1] - cuts[0]))
        )
    return out


def _manifold_frame(case: LayerCase) -> Any:
    both = Polygons(
        np.concatenate([case.parcels.coords, case.districts.coords]),
        np.zeros(1, np.int64),
        np.zeros(1, np.int64),
    )
    return _frame(both, both, MANIFOLD_BITS)


def _manifold_output(section: Any, frame: Any) -> Output:
    coords, offsets = _concat_rings(section.to_polygons())
    return Output(frame.back(coords), offsets, None)


def _groups(layer: Layer) -> dict[str, np.ndarray]:
    labels = layer.zone_labels()
    return {str(z): np.flatnonzero(labels == z) for z in sorted(set(labels.tolist()))}


# --------------------------------------------------------------------------- dissolve


def _geom_dissolve() -> LayerEngine:
    import geom

    def convert(case: LayerCase) -> Any:
        p = case.parcels
        return geom.Shape(p.coords, p.ring_offsets, p.polygon_offsets)

    return LayerEngine(
        "geom",
        "dissolve",
        "geom",
        "geom.union_all([Shape of every parcel's polygons])",
        convert,
        lambda native: geom.union_all([native]),
        lambda result, native: [Piece("all", _geom_output(result))],
    )


def _geom_dissolve_column() -> LayerEngine:
    import geom

    return LayerEngine(
        "geom, per feature",
        "dissolve",
        "geom",
        "geom.union_all(shapely geometries, one per parcel)",
        lambda case: _shapely_column(case.parcels),
        geom.union_all,
        lambda result, native: [Piece("all", _geom_output(result))],
    )


def _shapely_dissolve() -> LayerEngine:
    import shapely

    return LayerEngine(
        "shapely",
        "dissolve",
        "shapely",
        "shapely.union_all(geometries)",
        lambda case: _shapely_column(case.parcels),
        shapely.union_all,
        lambda result, native: _shapely_pieces(["all"], [result]),
    )


def _shapely_coverage_dissolve() -> LayerEngine:
    import shapely

    return LayerEngine(
        "shapely coverage",
        "dissolve",
        "shapely",
        "shapely.coverage_union_all(geometries) (valid input: the layer is a coverage)",
        lambda case: _shapely_column(case.parcels),
        shapely.coverage_union_all,
        lambda result, native: _shapely_pieces(["all"], [result]),
    )


def _manifold_dissolve() -> LayerEngine:
    import manifold3d

    def convert(case: LayerCase) -> Any:
        frame = _manifold_frame(case)
        return _sections(case.parcels, frame), frame

    return LayerEngine(
        "manifold3d",
        "dissolve",
        "manifold3d",
        "CrossSection per parcel, CrossSection.batch_boolean(parts, OpType.Add)",
        convert,
        lambda native: manifold3d.CrossSection.batch_boolean(native[0], manifold3d.OpType.Add),
        lambda result, native: [Piece("all", _manifold_output(result, native[1]))],
    )


# --------------------------------------------------------------------------- by zone


def _frame_pieces(frame: Any) -> list[Piece]:
    return _shapely_pieces([str(k) for k in frame.index], frame.geometry.values)


def _geom_by_zone() -> LayerEngine:
    import geom

    return LayerEngine(
        "geom",
        "dissolve by zone",
        "geom",
        'geom.dissolve(GeoDataFrame, by="zone")',
        lambda case: _frame_of(case.parcels, "parcel"),
        lambda frame: geom.dissolve(frame, by="zone"),
        lambda result, native: _frame_pieces(result),
    )


def _geopandas_by_zone() -> LayerEngine:
    return LayerEngine(
        "geopandas",
        "dissolve by zone",
        "geopandas",
        'GeoDataFrame.dissolve(by="zone") (GEOS unary union per group)',
        lambda case: _frame_of(case.parcels, "parcel"),
        lambda frame: frame.dissolve(by="zone"),
        lambda result, native: _frame_pieces(result),
    )


def _geopandas_coverage_by_zone() -> LayerEngine:
    return LayerEngine(
        "geopandas coverage",
        "dissolve by zone",
        "geopandas",
        'GeoDataFrame.dissolve(by="zone", method="coverage") (GEOS coverage union)',
        lambda case: _frame_of(case.parcels, "parcel"),
        lambda frame: frame.dissolve(by="zone", method="coverage"),
        lambda result, native: _frame_pieces(result),
    )


def _manifold_by_zone() -> LayerEngine:
    import manifold3d

    def convert(case: LayerCase) -> Any:
        frame = _manifold_frame(case)
        return _sections(case.parcels, frame), _groups(case.parcels), frame

    def operate(native: Any) -> Any:
        sections, groups, _ = native
        add = manifold3d.OpType.Add
        return {
            zone: manifold3d.CrossSection.batch_boolean([sections[k] for k in rows], add)
            for zone, rows in groups.items()
        }

    return LayerEngine(
        "manifold3d",
        "dissolve by zone",
        "manifold3d",
        "CrossSection per parcel, batch_boolean(parts, OpType.Add) per zone",
        convert,
        operate,
        lambda result, native: [
            Piece(z, _manifold_output(s, native[2])) for z, s in result.items()
        ],
    )


# --------------------------------------------------------------------------- overlay


def _overlay_pieces(result: Any, native: Any) -> list[Piece]:
    """An overlay's GeoDataFrame as pieces keyed by (parcel, district)."""
    keys = list(zip(result["parcel"].tolist(), result["district"].tolist(), strict=True))
    return _shapely_pieces(keys, result.geometry.values)


def _overlay_frames(case: LayerCase) -> Any:
    return _frame_of(case.parcels, "parcel"), _frame_of(case.districts, "district")


def _geom_overlay() -> LayerEngine:
    import geom

    return LayerEngine(
        "geom",
        "overlay",
        "geom",
        'geom.overlay(parcels, districts, how="intersection") on GeoDataFrames',
        _overlay_frames,
        lambda frames: geom.overlay(frames[0], frames[1], how="intersection"),
        _overlay_pieces,
    )


def _geom_overlay_arrays() -> LayerEngine:
    from geom import core
    from geom.index import meeting_pairs

    def convert(case: LayerCase) -> Any:
        return [
            (
                core.Column(
                    layer.coords, layer.ring_offsets, layer.polygon_offsets, layer.part_offsets
                ),
                _boxes(layer),
            )
            for layer in (case.parcels, case.districts)
        ]

    def operate(native: Any) -> Any:
        (a, a_boxes), (b, b_boxes) = native
        left, right = meeting_pairs(a_boxes, b_boxes)
        one = np.arange(len(left) + 1, dtype=np.int64)
        found = core.boolean_ragged(
            "intersection", a, b, left, one, right, one, None, core.thread_count()
        )
        return left, right, found

    def output(result: Any, native: Any) -> list[Piece]:
        left, right, found = result
        pairs, polygons = found.pair_offsets, found.polygon_offsets
        out = []
        for k in np.flatnonzero(np.diff(pairs) > 0).tolist():
            r0, r1 = int(polygons[pairs[k]]), int(polygons[pairs[k + 1]])
            rings = found.ring_offsets[r0 : r1 + 1]
            c0 = int(rings[0])
            output = Output(
                found.coords[c0 : int(rings[-1])],
                rings - c0,
                polygons[pairs[k] : pairs[k + 1] + 1] - r0,
            )
            out.append(Piece((int(left[k]), int(right[k])), output))
        return out

    return LayerEngine(
        "geom arrays",
        "overlay",
        "geom",
        "the layers' flat arrays as geom.core.Column; geom.index.meeting_pairs for the pairs "
        'whose boxes meet; one geom.core.boolean_ragged("intersection", ...) call on them',
        convert,
        operate,
        output,
    )


def _boxes(layer: Layer) -> np.ndarray:
    """Each feature's (minx, miny, maxx, maxy)."""
    # features are contiguous, so reduceat's segments are the features
    first = layer.ring_offsets[layer.polygon_offsets[layer.part_offsets[:-1]]]
    lo = np.column_stack([np.minimum.reduceat(layer.coords[:, d], first) for d in (0, 1)])
    hi = np.column_stack([np.maximum.reduceat(layer.coords[:, d], first) for d in (0, 1)])
    return np.hstack([lo, hi])


def _shapely_overlay() -> LayerEngine:
    import shapely

    def operate(native: Any) -> Any:
        a, b = native
        left, right = shapely.STRtree(b).query(a, predicate="intersects")
        return left, right, shapely.intersection(a[left], b[right])

    def output(result: Any, native: Any) -> list[Piece]:
        left, right, pieces = result
        keys = list(zip(left.tolist(), right.tolist(), strict=True))
        return _shapely_pieces(keys, pieces)

    return LayerEngine(
        "shapely",
        "overlay",
        "shapely",
        'STRtree(districts).query(parcels, predicate="intersects"), '
        "shapely.intersection(parcels[i], districts[j])",
        lambda case: (_shapely_column(case.parcels), _shapely_column(case.districts)),
        operate,
        output,
    )


def _geopandas_overlay() -> LayerEngine:
    import geopandas

    return LayerEngine(
        "geopandas",
        "overlay",
        "geopandas",
        'geopandas.overlay(parcels, districts, how="intersection")',
        _overlay_frames,
        lambda frames: geopandas.overlay(frames[0], frames[1], how="intersection"),
        _overlay_pieces,
    )


def _manifold_overlay() -> LayerEngine:
    import shapely

    def convert(case: LayerCase) -> Any:
        frame = _manifold_frame(case)
        sides = [
            (_sections(layer, frame), _boxes(layer)) for layer in (case.parcels, case.districts)
        ]
        return sides, frame

    def operate(native: Any) -> Any:
        ((a, a_boxes), (b, b_boxes)), _ = native
        tree = shapely.STRtree(shapely.box(*b_boxes.T))
        left, right = tree.query(shapely.box(*a_boxes.T))
        return [((i, j), a[i] ^ b[j]) for i, j in zip(left.tolist(), right.tolist(), strict=True)]

    def output(result: Any, native: Any) -> list[Piece]:
        out = [Piece(key, _manifold_output(s, native[1])) for key, s in result]
        return [p for p in out if len(p.output.coords)]

    return LayerEngine(
        "manifold3d",
        "overlay",
        "manifold3d",
        "CrossSection per feature; a ^ b on the pairs whose boxes meet (shapely STRtree of "
        "the boxes)",
        convert,
        operate,
        output,
    )


LAYER_ENGINES: dict[str, list[Callable[[], LayerEngine]]] = {
    "dissolve": [
        _geom_dissolve,
        _geom_dissolve_column,
        _shapely_dissolve,
        _shapely_coverage_dissolve,
        _manifold_dissolve,
    ],
    "dissolve by zone": [
        _geom_by_zone,
        _geopandas_by_zone,
        _geopandas_coverage_by_zone,
        _manifold_by_zone,
    ],
    "overlay": [
        _geom_overlay,
        _geom_overlay_arrays,
        _shapely_overlay,
        _geopandas_overlay,
        _manifold_overlay,
    ],
}
"""The adapters of each task, geom's first."""


def available(task: str) -> tuple[list[LayerEngine], list[str]]:
    """The task's engines that import, and the names of those that do not."""
    engines, missing = [], []
    for make in LAYER_ENGINES[task]:
        try:
            engines.append(make())
        except ImportError as error:
            missing.append(f"{make.__name__.strip('_')}: {error}")
    return engines, missing
