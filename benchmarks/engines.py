"""One adapter per engine: the same coordinate arrays in, coordinate arrays out.

An adapter splits a call into three timed phases:

1. ``convert(a, b)``: from the common input (:class:`benchmarks.families.Polygons`,
   numpy arrays in geom's flat layout) to the engine's native operands;
2. ``operate(op, native)``: the boolean operation alone, native in, native out;
3. ``output(result, native)``: from the native result back to coordinate arrays
   (:class:`Output`).

"Operation alone" is phase 2; "whole call" is 1 + 2 + 3. Each engine is used the way
its documentation recommends and at its fastest where there is a choice (noted per
adapter), so the comparison is against the peer at its best:

- engines that return *oriented rings* (shells one way, holes the other, no nesting:
  manifold3d, pyclipper, pyclipr, skia-pathops) are not asked for a polygon tree; the
  harness nests their rings afterwards, outside the timing, to check validity;
- engines with limited precision get their coordinates moved next to the origin (the
  joint bounding-box centre is subtracted) and, for the integer engines, scaled by a
  power of two fitted to the joint extent (:func:`grid_scale`) — a favour to them,
  since otherwise far-from-origin input (the ``far`` family) loses digits. The shift
  and the scale are part of the conversion phases.

Integer grids, with ``h`` the half-extent of the joint bounding box (after centring):

============  =====================================================================
pyclipper     Clipper 1 (6.4.2) on int64; scale 2^k with ``h * 2^k <= 2^52`` (beyond
              2^30 it uses 128-bit products, which measured no slower here); grid
              about ``2^-52`` of the extent
pyclipr       Clipper 2 on int64; ``scaleFactor = 2^k`` with ``h * 2^k <= 2^52``
              (coordinates stay exact in float64, which Clipper 2 uses for its
              intersection points); grid about ``2^-52`` of the extent
manifold3d    ``CrossSection`` runs Clipper 2 with a fixed precision of 1e-8 units;
              coordinates scaled by ``2^k`` with ``h * 2^k <= 2^26`` so that its grid
              is about ``2^-52`` of the extent too (``2^26 * 1e8 < 2^53``)
skia-pathops  float32 (Skia's ``SkPathOps``): only centred, not scaled (floats have
              the same relative precision at any scale)
============  =====================================================================

geom and shapely take the coordinates as they are (float64 end to end).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import numpy as np
from numpy.typing import NDArray

from benchmarks.families import Polygons, closed_rings

__all__ = [
    "ENGINES",
    "OPS",
    "Engine",
    "Output",
    "available_engines",
    "grid_scale",
    "shapely_multipolygon",
]

OPS = ("union", "intersection", "difference", "xor")


@dataclass
class Output:
    """An engine's answer as coordinate arrays.

    ``coords`` holds every ring, ring after ring (``closed``: each ring repeats its first
    vertex at its end, as shapely returns them). ``polygon_offsets`` groups the rings
    into polygons (shell first) for engines that return polygon structure; it is
    ``None`` for engines that return oriented rings (counter-clockwise shells,
    clockwise holes, or the reverse), whose polygon structure the reader infers.
    """

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64] | None
    closed: bool = False

    def open_rings(self) -> Output:
        """The same answer with open rings (the closing vertices dropped)."""
        if not self.closed:
            return self
        lengths = np.diff(self.ring_offsets)
        keep = np.ones(len(self.coords), dtype=bool)
        keep[self.ring_offsets[1:][lengths > 0] - 1] = False
        offsets = np.concatenate([[0], np.cumsum(np.maximum(lengths - 1, 0))]).astype(np.int64)
        return Output(self.coords[keep], offsets, self.polygon_offsets, closed=False)


def _offsets(lengths: Any) -> NDArray[np.int64]:
    out = np.zeros(len(lengths) + 1, dtype=np.int64)
    np.cumsum(lengths, out=out[1:])
    return out


def _concat_rings(rings: list[Any], dtype: Any = np.float64) -> tuple[NDArray, NDArray[np.int64]]:
    """One coordinate array and its ring offsets from a list of (k, 2) point lists."""
    arrays = [np.asarray(r, dtype=dtype).reshape(-1, 2) for r in rings]
    if not arrays:
        return np.zeros((0, 2), dtype=dtype), np.zeros(1, dtype=np.int64)
    return np.concatenate(arrays), _offsets([len(r) for r in arrays])


@dataclass(frozen=True)
class Frame:
    """Shift and scale into an engine's working coordinates: ``(p - centre) * scale``."""

    centre: NDArray[np.float64]
    scale: float

    def forward(self, coords: NDArray[np.float64]) -> NDArray[np.float64]:
        return (coords - self.centre) * self.scale

    def back(self, coords: NDArray[np.float64]) -> NDArray[np.float64]:
        return coords / self.scale + self.centre


def grid_scale(half_extent: float, bits: int) -> float:
    """The power of two ``2^k`` with ``half_extent * 2^k <= 2^bits`` (largest such)."""
    if not half_extent > 0:
        return 1.0
    return math.ldexp(1.0, bits - math.frexp(half_extent)[1])


def _frame(a: Polygons, b: Polygons, bits: int | None) -> Frame:
    both = [p.coords for p in (a, b) if len(p.coords)]
    if not both:
        return Frame(np.zeros(2), 1.0)
    lo = np.min([c.min(axis=0) for c in both], axis=0)
    hi = np.max([c.max(axis=0) for c in both], axis=0)
    centre = (lo + hi) / 2.0
    half = float(np.max(hi - lo)) / 2.0
    return Frame(centre, 1.0 if bits is None else grid_scale(half, bits))


@dataclass(frozen=True)
class Engine:
    """An adapter: three phases (see the module docs) and a description."""

    name: str
    package: str
    description: str
    convert: Callable[[Polygons, Polygons], Any]
    operate: Callable[[str, Any], Any]
    output: Callable[[Any, Any], Output]

    def version(self) -> str:
        try:
            return version(self.package)
        except PackageNotFoundError:
            return "?"

    def call(self, op: str, a: Polygons, b: Polygons) -> Output:
        """The whole call, untimed."""
        native = self.convert(a, b)
        return self.output(self.operate(op, native), native)


# --------------------------------------------------------------------------- geom


def _geom() -> Engine:
    import geom

    def convert(a: Polygons, b: Polygons) -> tuple[geom.Shape, geom.Shape]:
        return (
            geom.Shape(a.coords, a.ring_offsets, a.polygon_offsets),
            geom.Shape(b.coords, b.ring_offsets, b.polygon_offsets),
        )

    def operate(op: str, native: tuple[geom.Shape, geom.Shape]) -> geom.Shape:
        return geom.boolean(op, native[0], native[1])

    def output(result: geom.Shape, native: Any) -> Output:
        return Output(result.coords, result.ring_offsets, result.polygon_offsets)

    return Engine(
        "geom",
        "geom",
        "geom.Shape from the arrays, geom.boolean(op, a, b), the result's arrays",
        convert,
        operate,
        output,
    )


# --------------------------------------------------------------------------- shapely


def shapely_multipolygon(
    coords: NDArray[np.float64], ring_offsets: NDArray[np.int64], polygon_offsets: NDArray
) -> Any:
    """A shapely MultiPolygon from open rings in geom's flat layout."""
    import shapely

    if len(polygon_offsets) <= 1:
        return shapely.MultiPolygon()
    closed, closed_offsets = closed_rings(coords, ring_offsets)
    geometry_offsets = np.array([0, len(polygon_offsets) - 1], dtype=np.int64)
    return shapely.from_ragged_array(
        shapely.GeometryType.MULTIPOLYGON,
        closed,
        (closed_offsets, polygon_offsets, geometry_offsets),
    )[0]


def _shapely() -> Engine:
    import shapely

    functions = {
        "union": shapely.union,
        "intersection": shapely.intersection,
        "difference": shapely.difference,
        "xor": shapely.symmetric_difference,
    }

    def to_shapely(p: Polygons) -> Any:
        return shapely_multipolygon(p.coords, p.ring_offsets, p.polygon_offsets)

    def convert(a: Polygons, b: Polygons) -> tuple[Any, Any]:
        return to_shapely(a), to_shapely(b)

    def operate(op: str, native: tuple[Any, Any]) -> Any:
        return functions[op](native[0], native[1])

    def output(result: Any, native: Any) -> Output:
        kind = shapely.get_type_id(result)
        if kind not in (3, 6):  # not a Polygon or MultiPolygon: keep the polygonal parts
            parts = shapely.get_parts(result)
            parts = parts[np.isin(shapely.get_type_id(parts), (3, 6))]
            result = shapely.union_all(parts) if len(parts) else shapely.Polygon()
        if result.is_empty:
            return Output(np.zeros((0, 2)), np.zeros(1, np.int64), np.zeros(1, np.int64))
        _, coords, offsets = shapely.to_ragged_array([result])
        return Output(coords, offsets[0], offsets[1], closed=True)

    return Engine(
        "shapely",
        "shapely",
        "GEOS OverlayNG: from_ragged_array, shapely.<op>(a, b), to_ragged_array",
        convert,
        operate,
        output,
    )


# --------------------------------------------------------------------------- manifold3d


MANIFOLD_BITS = 26


def _manifold() -> Engine:
    from benchmarks import cross_sections

    def convert(a: Polygons, b: Polygons) -> tuple[Any, Any, Frame]:
        frame = _frame(a, b, MANIFOLD_BITS)
        sections = []
        for p in (a, b):
            moved = frame.forward(p.coords)
            sections.append(cross_sections.cross_section(np.split(moved, p.ring_offsets[1:-1])))
        return sections[0], sections[1], frame

    def operate(op: str, native: tuple[Any, Any, Frame]) -> Any:
        return cross_sections.boolean(op, native[0], native[1])

    def output(result: Any, native: tuple[Any, Any, Frame]) -> Output:
        coords, offsets = _concat_rings(result.to_polygons())
        return Output(native[2].back(coords), offsets, None)

    return Engine(
        "manifold3d",
        "manifold3d",
        "CrossSection (Clipper 2 inside, 1e-8 precision) from the rings (non-zero), "
        "+ ^ - operators; xor as (a - b) + (b - a); to_polygons()",
        convert,
        operate,
        output,
    )


# --------------------------------------------------------------------------- pyclipper


PYCLIPPER_BITS = 52


def _pyclipper() -> Engine:
    import pyclipper

    clip_types = {
        "union": pyclipper.CT_UNION,
        "intersection": pyclipper.CT_INTERSECTION,
        "difference": pyclipper.CT_DIFFERENCE,
        "xor": pyclipper.CT_XOR,
    }

    def convert(a: Polygons, b: Polygons) -> tuple[list, list, Frame]:
        frame = _frame(a, b, PYCLIPPER_BITS)
        paths = []
        for p in (a, b):
            points = np.rint(frame.forward(p.coords)).astype(np.int64).tolist()
            offsets = p.ring_offsets.tolist()
            paths.append([points[s:e] for s, e in itertools.pairwise(offsets)])
        return paths[0], paths[1], frame

    def operate(op: str, native: tuple[list, list, Frame]) -> Any:
        clipper = pyclipper.Pyclipper()
        clipper.AddPaths(native[0], pyclipper.PT_SUBJECT, True)
        clipper.AddPaths(native[1], pyclipper.PT_CLIP, True)
        return clipper.Execute(clip_types[op], pyclipper.PFT_NONZERO, pyclipper.PFT_NONZERO)

    def output(result: Any, native: tuple[list, list, Frame]) -> Output:
        coords, offsets = _concat_rings(result)
        return Output(native[2].back(coords), offsets, None)

    return Engine(
        "pyclipper",
        "pyclipper",
        "Clipper 1 (int64, scaled to 2^52 / extent): AddPaths(subject), AddPaths(clip), "
        "Execute(op, non-zero, non-zero) to oriented paths",
        convert,
        operate,
        output,
    )


# --------------------------------------------------------------------------- pyclipr


PYCLIPR_BITS = 52


def _pyclipr() -> Engine:
    import pyclipr

    clip_types = {
        "union": pyclipr.Union,
        "intersection": pyclipr.Intersection,
        "difference": pyclipr.Difference,
        "xor": pyclipr.Xor,
    }

    def convert(a: Polygons, b: Polygons) -> tuple[list, list, Frame]:
        frame = _frame(a, b, PYCLIPR_BITS)
        rings = [np.split(p.coords - frame.centre, p.ring_offsets[1:-1]) for p in (a, b)]
        return rings[0], rings[1], frame

    def operate(op: str, native: tuple[list, list, Frame]) -> Any:
        clipper = pyclipr.Clipper()
        clipper.scaleFactor = native[2].scale
        clipper.addPaths(native[0], pyclipr.Subject)
        clipper.addPaths(native[1], pyclipr.Clip)
        return clipper.execute(clip_types[op], pyclipr.FillRule.NonZero)

    def output(result: Any, native: tuple[list, list, Frame]) -> Output:
        coords, offsets = _concat_rings(result)
        return Output(coords + native[2].centre, offsets, None)

    return Engine(
        "pyclipr",
        "pyclipr",
        "Clipper 2 (int64, scaleFactor 2^52 / extent): addPaths(subject), addPaths(clip), "
        "execute(op, non-zero) to oriented paths",
        convert,
        operate,
        output,
    )


# --------------------------------------------------------------------------- skia-pathops


def _skia() -> Engine:
    import pathops

    path_ops = {
        "union": pathops.PathOp.UNION,
        "intersection": pathops.PathOp.INTERSECTION,
        "difference": pathops.PathOp.DIFFERENCE,
        "xor": pathops.PathOp.XOR,
    }
    move = pathops.PathVerb.MOVE
    close = pathops.PathVerb.CLOSE

    def to_path(p: Polygons, frame: Frame) -> Any:
        path = pathops.Path(fillType=pathops.FillType.WINDING)
        points = frame.forward(p.coords).tolist()
        offsets = p.ring_offsets.tolist()
        for start, end in itertools.pairwise(offsets):
            if end - start < 3:
                continue
            path.moveTo(*points[start])
            for point in points[start + 1 : end]:
                path.lineTo(*point)
            path.close()
        return path

    def convert(a: Polygons, b: Polygons) -> tuple[Any, Any, Frame]:
        frame = _frame(a, b, None)
        return to_path(a, frame), to_path(b, frame), frame

    def operate(op: str, native: tuple[Any, Any, Frame]) -> Any:
        return pathops.op(native[0], native[1], path_ops[op], keep_starting_points=False)

    def output(result: Any, native: tuple[Any, Any, Frame]) -> Output:
        points = np.array(result.points, dtype=np.float64).reshape(-1, 2)
        verbs = [v for v in result.verbs if v != close]
        starts = [i for i, v in enumerate(verbs) if v == move]
        offsets = np.array([*starts, len(points)], dtype=np.int64)
        return Output(native[2].back(points), offsets, None)

    return Engine(
        "skia-pathops",
        "skia-pathops",
        "Skia SkPathOps (float32): Path from moveTo/lineTo/close (winding fill), "
        "pathops.op(a, b, op) with fix_winding, points and verbs back",
        convert,
        operate,
        output,
    )


ENGINES: dict[str, Callable[[], Engine]] = {
    "geom": _geom,
    "shapely": _shapely,
    "manifold3d": _manifold,
    "pyclipper": _pyclipper,
    "pyclipr": _pyclipr,
    "skia-pathops": _skia,
}


def available_engines(names: list[str] | None = None) -> tuple[list[Engine], dict[str, str]]:
    """The engines that import, and why the others do not (name -> error)."""
    engines: list[Engine] = []
    missing: dict[str, str] = {}
    for name in names or list(ENGINES):
        try:
            engines.append(ENGINES[name]())
        except ImportError as error:
            missing[name] = f"not installed ({error})"
    return engines, missing
