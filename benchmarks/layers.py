"""Generated administrative layers for the dissolve and overlay benchmarks.

Two partitions of one area, in metres near (390 km E, 5 810 km N), as a projected
cadastre would be:

``parcels(features)``
    about ``features`` parcels tiling a grid of jittered cells (110 m each). Neighbours
    share their boundary vertex for vertex: an edge carries up to two extra jittered
    points, made once per edge and walked by both cells in opposite directions. About
    one parcel in sixteen has a courtyard hole, a third of those a kiosk inside the hole
    (an island in a hole: the parcel is a MultiPolygon); about one cell in twelve whose
    lower edge is straight is split into a sliver (a triangle 2 % of the cell high along
    that edge) and the rest. A zone per 10 x 10 block of cells, one parcel in twelve
    differing (the column ``dissolve(by="zone")`` groups by).
``districts(features)``
    the zones of another partition over the same area: cells 7.3 parcels across, offset
    by a fraction of a cell and extending past the parcels on every side, with wavier
    shared edges (up to six extra points) and an enclave hole (a lake) in one district in
    ten. The layer the parcels are overlaid with.

Both are exactly a coverage (no overlaps, no gaps inside a district; parcels' holes are
holes of the coverage), and every feature is a valid OGC (Multi)Polygon with RFC 7946
winding. All randomness is numpy's PCG64 seeded from the layer's name, the size and the
seed (:func:`benchmarks.families.rng`), and every coordinate is rounded to 1 cm, so the
same arguments give the same layer on every machine and Python.

>>> layer = parcels(100)
>>> layer.features >= 100, layer.vertices == len(layer.coords)
(True, True)
>>> districts(100).features
9
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from benchmarks.families import Polygons, closed_rings, rng

__all__ = ["Layer", "PartitionSpec", "districts", "parcels", "partition"]

ORIGIN = (390_000.0, 5_810_000.0)  # metres: a UTM zone's easting and northing
CELL = 110.0  # metres: a parcel cell
DECIMALS = 2  # centimetres
BLOCK = 10  # cells per zone block, each way
ZONES = ("residential", "commercial", "industrial", "park", "agricultural", "mixed")
DISTRICT_SCALE = 7.3  # parcel cells per district cell


@dataclass(frozen=True)
class Layer:
    """A layer of features in geom's flat layout (open rings, RFC 7946 winding).

    Feature ``k`` is polygons ``part_offsets[k]`` to ``part_offsets[k + 1]``, polygon
    ``p`` rings ``polygon_offsets[p]`` to ``polygon_offsets[p + 1]`` (shell first), ring
    ``r`` ``coords[ring_offsets[r]:ring_offsets[r + 1]]``. ``zone[k]`` indexes
    ``zone_names``.
    """

    name: str
    size: int
    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]
    part_offsets: NDArray[np.int64]
    zone: NDArray[np.int64]
    zone_names: tuple[str, ...]

    @property
    def features(self) -> int:
        return len(self.part_offsets) - 1

    @property
    def vertices(self) -> int:
        return len(self.coords)

    def feature(self, k: int) -> Polygons:
        """Feature ``k`` alone (its polygons, offsets from zero)."""
        first, last = int(self.part_offsets[k]), int(self.part_offsets[k + 1])
        rings = self.polygon_offsets[first : last + 1]
        points = self.ring_offsets[rings[0] : rings[-1] + 1]
        return Polygons(self.coords[points[0] : points[-1]], points - points[0], rings - rings[0])

    def all_polygons(self) -> Polygons:
        """Every feature's polygons as one operand."""
        return Polygons(self.coords, self.ring_offsets, self.polygon_offsets)

    def zone_labels(self) -> NDArray[np.str_]:
        """Each feature's zone name."""
        return np.asarray(self.zone_names)[self.zone]

    def shapely(self) -> NDArray[np.object_]:
        """One shapely (Multi)Polygon per feature (rings closed, as shapely keeps them)."""
        import shapely

        closed, closed_offsets = closed_rings(self.coords, self.ring_offsets)
        kind = shapely.GeometryType.MULTIPOLYGON
        offsets = (closed_offsets, self.polygon_offsets, self.part_offsets)
        return np.asarray(shapely.from_ragged_array(kind, closed, offsets), dtype=object)


@dataclass(frozen=True)
class PartitionSpec:
    """How one partition is drawn (in its own cell units, then scaled to metres)."""

    name: str
    columns: int
    rows: int
    cells: int  # the first ``cells`` cells, row by row, are features
    scale: float  # parcel cells per cell of this partition
    shift: tuple[float, float]  # the partition's origin, in parcel cells
    extra_points: tuple[int, ...]  # drawn per edge: how many points lie between its ends
    bend: float  # how far an extra point lies off the edge's line (cell units)
    hole_rate: float
    kiosk_rate: float  # of the holed features
    sliver_rate: float
    zone_rate: float  # features whose zone differs from their block's


def _metres(points: NDArray[np.float64], spec: PartitionSpec) -> NDArray[np.float64]:
    """Cell units of ``spec`` to rounded metres."""
    x = ORIGIN[0] + (spec.shift[0] + points[:, 0] * spec.scale) * CELL
    y = ORIGIN[1] + (spec.shift[1] + points[:, 1] * spec.scale) * CELL
    return np.asarray(np.round(np.column_stack([x, y]), DECIMALS), dtype=np.float64)


def partition(spec: PartitionSpec, size: int, seed: int = 0) -> Layer:
    """The layer a :class:`PartitionSpec` describes (see the module docs)."""
    g = rng(spec.name, size, seed)
    columns, rows = spec.columns, spec.rows
    nodes = np.stack(
        np.meshgrid(np.arange(columns + 1.0), np.arange(rows + 1.0), indexing="ij"), -1
    )
    nodes = nodes + g.uniform(-0.25, 0.25, nodes.shape)
    # per edge, drawn once for all edges so that the draws do not depend on walk order:
    # horizontal edges (i, j)-(i + 1, j), then vertical ones (i, j)-(i, j + 1)
    extras = {
        "h": g.choice(spec.extra_points, size=(columns, rows + 1)),
        "v": g.choice(spec.extra_points, size=(columns + 1, rows)),
    }
    most = max(spec.extra_points)
    bends = {
        "h": g.uniform(-spec.bend, spec.bend, (columns, rows + 1, most)),
        "v": g.uniform(-spec.bend, spec.bend, (columns + 1, rows, most)),
    }
    cells = spec.cells
    holed = g.random(cells) < spec.hole_rate
    kiosk = g.random(cells) < spec.kiosk_rate
    hole_size = g.uniform(0.0, 0.04, (cells, 2))
    sliver = g.random(cells) < spec.sliver_rate
    block_zone = g.integers(0, len(ZONES), (columns // BLOCK + 1, rows // BLOCK + 1))
    differs = g.random(cells) < spec.zone_rate
    other_zone = g.integers(0, len(ZONES), cells)

    # every edge's points in metres, both ends included, computed once for all edges so
    # that the two cells on either side walk the very same numbers
    points = {
        "h": _edge_points(nodes[:-1, :], nodes[1:, :], extras["h"], bends["h"], spec),
        "v": _edge_points(nodes[:, :-1], nodes[:, 1:], extras["v"], bends["v"], spec),
    }

    def edge(kind: str, i: int, j: int) -> NDArray[np.float64]:
        """The edge's points from its lower-left end to the other, both ends included."""
        return points[kind][i, j, : int(extras[kind][i, j]) + 2]

    rings: list[NDArray[np.float64]] = []
    polygon_rings: list[int] = []  # rings per polygon
    feature_polygons: list[int] = []  # polygons per feature
    zones: list[int] = []
    for k in range(cells):
        i, j = k % columns, k // columns
        bottom, right = edge("h", i, j), edge("v", i + 1, j)
        top, left = edge("h", i, j + 1), edge("v", i, j)
        # counter-clockwise, each edge without its last point (the next edge's first)
        walk = [bottom[:-1], right[:-1], top[::-1][:-1], left[::-1][:-1]]
        zone = int(other_zone[k] if differs[k] else block_zone[i // BLOCK, j // BLOCK])
        if sliver[k] and len(bottom) == 2:
            # the sliver's apex: 2 % of the cell above the straight lower edge's middle
            a, b = nodes[i, j], nodes[i + 1, j]
            d = b - a
            apex = _metres(((a + b) / 2 + 0.02 * np.array([-d[1], d[0]]))[None, :], spec)
            rings.append(np.vstack([bottom, apex]))
            polygon_rings.append(1)
            feature_polygons.append(1)
            zones.append(zone)
            walk = [bottom[:1], apex, *walk[1:]]
        shell = np.vstack(walk)
        rings.append(shell)
        if holed[k]:
            low = 0.38 + hole_size[k, 0]
            high = 0.62 - hole_size[k, 1]
            square = np.array([[low, low], [low, high], [high, high], [high, low]])  # clockwise
            rings.append(_metres(square + [i, j], spec))
            if kiosk[k]:
                island = np.array([[0.46, 0.46], [0.54, 0.46], [0.54, 0.54], [0.46, 0.54]])
                polygon_rings.append(2)
                rings.append(_metres(island + [i, j], spec))
                polygon_rings.append(1)
                feature_polygons.append(2)
                zones.append(zone)
                continue
            polygon_rings.append(2)
        else:
            polygon_rings.append(1)
        feature_polygons.append(1)
        zones.append(zone)
    lengths = [len(r) for r in rings]
    return Layer(
        spec.name,
        size,
        np.ascontiguousarray(np.concatenate(rings)),
        _offsets(lengths),
        _offsets(polygon_rings),
        _offsets(feature_polygons),
        np.asarray(zones, dtype=np.int64),
        ZONES,
    )


def _edge_points(
    start: NDArray[np.float64],
    end: NDArray[np.float64],
    count: NDArray[np.int64],
    bend: NDArray[np.float64],
    spec: PartitionSpec,
) -> NDArray[np.float64]:
    """Points of every edge in metres, ``(..., most + 2, 2)``: the start, ``count`` points
    at equal steps along the edge and ``bend`` off it, then the end (the rest unused).
    The ends are the nodes themselves, so the edges meeting at a node share its point."""
    most = bend.shape[-1]
    d = end - start
    normal = np.stack([-d[..., 1], d[..., 0]], -1) / np.hypot(d[..., 0], d[..., 1])[..., None]
    step = np.arange(most + 2)
    t = step / (count[..., None] + 1.0)
    off = np.concatenate([np.zeros(count.shape + (1,)), bend, np.zeros(count.shape + (1,))], -1)
    off = np.where(step <= count[..., None], off, 0.0)
    inner = (
        start[..., None, :] + t[..., None] * d[..., None, :] + off[..., None] * normal[..., None, :]
    )
    last = step == count[..., None] + 1
    inner = np.where(last[..., None], end[..., None, :], inner)
    inner[..., 0, :] = start
    flat = _metres(inner.reshape(-1, 2), spec)
    return flat.reshape(inner.shape)


def _offsets(counts: list[int]) -> NDArray[np.int64]:
    return np.concatenate([[0], np.cumsum(counts, dtype=np.int64)]).astype(np.int64)


def _grid_of(features: int) -> tuple[int, int]:
    """Columns and rows of the parcel grid for about ``features`` cells (5 : 4)."""
    columns = max(1, round(math.sqrt(features * 1.25)))
    return columns, max(1, math.ceil(features / columns))


def parcels(features: int, seed: int = 0) -> Layer:
    """About ``features`` parcels (``features`` cells, plus one feature per sliver)."""
    columns, rows = _grid_of(features)
    spec = PartitionSpec(
        name="parcels",
        columns=columns,
        rows=rows,
        cells=features,
        scale=1.0,
        shift=(0.0, 0.0),
        extra_points=(0, 1, 1, 2),
        bend=0.08,
        hole_rate=1 / 16,
        kiosk_rate=1 / 3,
        sliver_rate=1 / 12,
        zone_rate=1 / 12,
    )
    return partition(spec, features, seed)


def districts(features: int, seed: int = 0) -> Layer:
    """The districts over the area of ``parcels(features)`` (see the module docs)."""
    columns, rows = _grid_of(features)
    shift = (-0.37 * DISTRICT_SCALE, -0.61 * DISTRICT_SCALE)
    span = (
        math.ceil((columns - shift[0]) / DISTRICT_SCALE + 0.5),
        math.ceil((rows - shift[1]) / DISTRICT_SCALE + 0.5),
    )
    spec = PartitionSpec(
        name="districts",
        columns=span[0],
        rows=span[1],
        cells=span[0] * span[1],
        scale=DISTRICT_SCALE,
        shift=shift,
        extra_points=(2, 3, 4, 5, 6),
        bend=0.05,
        hole_rate=1 / 10,
        kiosk_rate=0.0,
        sliver_rate=0.0,
        zone_rate=0.0,
    )
    return partition(spec, features, seed)
