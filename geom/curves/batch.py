"""Every curve of a shape flattened in one kernel call: the curves packed into flat
buffers once, the kernel's rings split back per ring.

The kernel (``geom_kernel::flatten``) runs the same steps as :mod:`geom.curves.flatten`,
the numpy reference (Levien's guess for quadratics, kurbo's for cubics, the chord check
and halving, equal angle steps for arcs), on every curve at once, so a shape of many
curves costs one call rather than several numpy calls per curve.

Examples
--------
>>> from geom.curves.arc import circle
>>> from geom.curves.bezier import Line
>>> rings = [list(circle((0, 0), 1)), [Line([(5, 0), (6, 0)]), Line([(6, 0), (5, 1)])]]
>>> packed = pack(rings)
>>> packed.kinds.tolist(), packed.ring_offsets.tolist(), packed.arcs.shape
([1, 1, 0, 0], [0, 2, 4], (2, 7))
>>> out = flatten_packed(packed, 1e-3, None)
>>> out.chords, out.curves, out.ring_offsets.tolist()
(74, 2, [0, 72, 74])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from geom.core import CurveFlattening, Shape, flatten_curve_pair, flatten_curves
from geom.curves.arc import Arc
from geom.curves.bezier import Bezier
from geom.curves.box import Box
from geom.curves.points import to_float

__all__ = ["PackedCurves", "PairSide", "flatten_packed", "flatten_pair", "pack", "pack_polygon"]

KIND_BEZIER = 0
KIND_ARC = 1


@dataclass(frozen=True, slots=True)
class PackedCurves:
    """Curves in the kernel's flat layout: curve ``k`` is a Bézier (kind 0, its control
    points ``points[point_offsets[k]:point_offsets[k + 1]]``) or an arc (kind 1: its
    exact start and end points there, ``[cx, cy, rx, ry, rotation, start, sweep]`` its
    row of ``arcs``); ring ``r`` is curves ``ring_offsets[r]:ring_offsets[r + 1]``."""

    kinds: NDArray[np.uint8]
    points: NDArray[np.float64]
    point_offsets: NDArray[np.int64]
    arcs: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]


def _arc_ends(arc: Arc) -> NDArray[np.float64]:
    start = arc.start_point if arc.start_point is not None else arc.point(0.0)
    end = arc.end_point if arc.end_point is not None else arc.point(1.0)
    return np.array([start, end], dtype=np.float64)


def pack(rings: Sequence[Sequence[Bezier | Arc]]) -> PackedCurves:
    """The curves of ``rings`` (each a closed chain of segments) in flat buffers.

    Examples
    --------
    >>> from geom.curves.bezier import QuadraticBezier
    >>> pack([[QuadraticBezier([(0, 0), (1, 2), (2, 0)])]]).point_offsets.tolist()
    [0, 3]
    """
    kinds: list[int] = []
    points: list[NDArray[np.float64]] = []
    arcs: list[tuple[float, ...]] = []
    sizes: list[int] = [0]
    ring_offsets = [0]
    for ring in rings:
        for segment in ring:
            if isinstance(segment, Arc):
                kinds.append(KIND_ARC)
                ends = _arc_ends(segment)
                points.append(ends)
                center = segment.center
                arcs.append(
                    (
                        float(center[0]),
                        float(center[1]),
                        segment.rx,
                        segment.ry,
                        segment.rotation,
                        segment.start_angle,
                        segment.sweep,
                    )
                )
            else:
                kinds.append(KIND_BEZIER)
                points.append(to_float(segment.points))
            sizes.append(len(points[-1]))
        ring_offsets.append(len(kinds))
    return PackedCurves(
        np.array(kinds, dtype=np.uint8),
        np.concatenate(points) if points else np.zeros((0, 2)),
        np.cumsum(sizes, dtype=np.int64),
        np.array(arcs, dtype=np.float64).reshape(-1, 7),
        np.array(ring_offsets, dtype=np.int64),
    )


def flatten_packed(
    packed: PackedCurves, tolerance: float, region: Box | None, chords: str = "on_curve"
) -> CurveFlattening:
    """The kernel's flattening of ``packed`` to ``tolerance``; curves whose boxes miss
    ``region`` (when given) are single chords, rings whose boxes miss it left out;
    ``chords`` as in :data:`geom.curves.flatten.CHORDS`.

    Examples
    --------
    >>> from geom.curves.bezier import CubicBezier, Line
    >>> cubic = CubicBezier([(0, 0), (0, 1), (1, 1), (1, 0)])
    >>> out = flatten_packed(pack([[cubic, Line([(1, 0), (0, 0)])]]), 1e-3, None)
    >>> out.chords, out.curve.tolist()[-1]
    (31, 1)
    """
    box = None
    if region is not None:
        box = (float(region.xmin), float(region.ymin), float(region.xmax), float(region.ymax))
    return flatten_curves(
        packed.kinds,
        packed.points,
        packed.point_offsets,
        packed.arcs,
        packed.ring_offsets,
        tolerance,
        box,
        chords,
    )


def pack_polygon(shape: Shape) -> tuple[PackedCurves, str]:
    """A polygonal Shape's rings as lines in the flat layout, and the fill rule the
    kernel reads them under: with the shape's ``fill_rule`` the rings as given; without,
    shells turned counter-clockwise and holes clockwise, read as ``"positive"`` (the
    kernel's orientation fixing, so the same region).

    Examples
    --------
    >>> clockwise = Shape(np.array([[0.0, 0], [0, 1], [1, 1], [1, 0]]), [0, 4], [0, 1])
    >>> packed, rule = pack_polygon(clockwise)
    >>> packed.points[:4].tolist(), rule
    ([[1.0, 0.0], [1.0, 1.0], [1.0, 1.0], [0.0, 1.0]], 'positive')
    """
    layout = shape.input_layout
    coords = np.asarray(layout.coords, dtype=np.float64)
    rings = np.asarray(layout.ring_offsets, dtype=np.int64)
    n = len(coords)
    starts, ends = rings[:-1], rings[1:]
    ring_of = np.repeat(np.arange(len(starts)), ends - starts)
    order = np.arange(n)
    rule = shape.fill_rule
    if rule is None and n:
        nxt = order + 1
        nxt[ends[ends > starts] - 1] = starts[ends > starts]
        x, y = coords[:, 0], coords[:, 1]
        twice = np.bincount(ring_of, x * y[nxt] - x[nxt] * y, minlength=len(starts))
        shell = np.zeros(len(starts), dtype=bool)
        shell[np.asarray(layout.polygon_offsets[:-1], dtype=np.int64)] = True
        flip = np.where(shell, twice < 0, twice > 0)
        reverse = flip[ring_of]
        order = np.where(reverse, starts[ring_of] + ends[ring_of] - 1 - order, order)
        rule = "positive"
    ordered = coords[order]
    nxt = np.arange(n) + 1
    nxt[ends[ends > starts] - 1] = starts[ends > starts]
    points = np.stack([ordered, ordered[nxt]], axis=1).reshape(-1, 2)
    packed = PackedCurves(
        np.zeros(n, dtype=np.uint8),
        np.ascontiguousarray(points),
        np.arange(0, 2 * n + 1, 2, dtype=np.int64),
        np.zeros((0, 7)),
        rings,
    )
    return packed, rule or "positive"


@dataclass(frozen=True, slots=True)
class PairSide:
    """One operand as :func:`flatten_pair` reads it: its curves, the fill rule they are
    read under, and whether its flattening is wanted (``False`` for a polygon's edges)."""

    packed: PackedCurves
    fill_rule: str
    flatten: bool


def _buffers(
    p: PackedCurves,
) -> tuple[
    NDArray[np.uint8],
    NDArray[np.float64],
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.int64],
]:
    return p.kinds, p.points, p.point_offsets, p.arcs, p.ring_offsets


def flatten_pair(
    op: str, a: PairSide, b: PairSide, tolerance: float, chords: str = "on_curve"
) -> tuple[CurveFlattening, CurveFlattening]:
    """Both operands of ``op`` flattened together in one kernel call, each finely only
    where the answer's boundary can run (``geom_kernel::flatten::flatten_pair``);
    ``chords`` as in :data:`geom.curves.flatten.CHORDS`.

    Examples
    --------
    >>> from geom.curves.arc import circle
    >>> a, b = pack([list(circle((0, 0), 1))]), pack([list(circle((1, 0), 1))])
    >>> whole = flatten_packed(a, 1e-6, None).chords
    >>> fa, fb = flatten_pair(
    ...     "intersection", PairSide(a, "nonzero", True), PairSide(b, "nonzero", True), 1e-6
    ... )
    >>> fa.chords < whole / 2, fa.coarse > 0
    (True, True)
    """
    return flatten_curve_pair(
        op,
        _buffers(a.packed),
        a.fill_rule,
        a.flatten,
        _buffers(b.packed),
        b.fill_rule,
        b.flatten,
        tolerance,
        chords,
    )
