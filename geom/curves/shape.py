"""Curved shapes: closed paths of lines, Bézier curves and arcs, with a fill rule,
flattened to polygons on demand.

Examples
--------
>>> import math
>>> from geom.curves.arc import circle
>>> disc = CurvedShape([Subpath(circle((0, 0), 1))])
>>> round(disc.signed_area() / math.pi, 12)
1.0
>>> shape = disc.flatten(1e-3)
>>> bool(abs(shape.area - math.pi) < 2 * math.pi * 1e-3)
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from itertools import pairwise
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geom.core import CurveFlattening, Shape
from geom.curves import batch
from geom.curves import flatten as flattening
from geom.curves.arc import Arc
from geom.curves.bezier import Bezier, Line
from geom.curves.box import Box

__all__ = ["CurvedShape", "Flattened", "Segment", "Subpath", "segment_end", "segment_start"]

Segment = Bezier | Arc
"""One piece of a path: a :class:`~geom.curves.bezier.Bezier` (lines included) or an
:class:`~geom.curves.arc.Arc`."""


def segment_start(segment: Segment) -> NDArray[np.float64]:
    """The first point of a segment, in float64.

    Examples
    --------
    >>> segment_start(Line([(1, 2), (3, 4)])).tolist()
    [1.0, 2.0]
    """
    if isinstance(segment, Bezier):
        # de Casteljau at 0 is the first control point exactly: no evaluation needed
        return np.asarray(segment.points[0], dtype=np.float64)
    return np.asarray(segment.points_at([0.0])[0], dtype=np.float64)


def segment_end(segment: Segment) -> NDArray[np.float64]:
    """The last point of a segment, in float64.

    Examples
    --------
    >>> segment_end(Line([(1, 2), (3, 4)])).tolist()
    [3.0, 4.0]
    """
    if isinstance(segment, Bezier):
        return np.asarray(segment.points[-1], dtype=np.float64)
    return np.asarray(segment.points_at([1.0])[0], dtype=np.float64)


@dataclass(frozen=True)
class Subpath:
    """A chain of segments, each starting where the previous ends.

    Filled shapes read every subpath as closed: an open one is closed by a
    straight line back to its start (as SVG fills do).

    Examples
    --------
    >>> Subpath([Line([(0, 0), (1, 0)]), Line([(1, 0), (0, 1)])]).closed
    True
    """

    segments: Sequence[Segment]
    closed: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "segments", tuple(self.segments))

    def closing(self) -> Line | None:
        """The line from the last point back to the first, when they differ.

        Examples
        --------
        >>> Subpath([Line([(0, 0), (1, 0)])]).closing()
        Line([[1.0, 0.0], [0.0, 0.0]])
        """
        if not self.segments:
            return None
        first, last = segment_start(self.segments[0]), segment_end(self.segments[-1])
        if (first == last).all():
            return None
        return Line(np.array([last, first]))

    def filled_segments(self) -> list[Segment]:
        """The segments with the closing line, if any: the boundary a fill reads."""
        closing = self.closing()
        return [*self.segments, closing] if closing is not None else list(self.segments)


@dataclass(frozen=True)
class Flattened:
    """A shape's flattening: rings, and for each ring vertex the segment and
    parameter it came from (for fitting curves back onto results).

    ``segment[r][i]`` indexes :meth:`CurvedShape.all_segments`; ``parameter[r][i]`` is
    the curve parameter of vertex ``i`` of ring ``r``. ``segments`` counts the chords
    made, ``unsplit`` the curves left as one chord (or left out with their ring)
    because their boxes miss the region of interest, ``curves`` the curves (not lines)
    of the shape, and ``length`` their total length, from above: the kernel's is an
    upper bound (the control polygons of the accepted pieces), the reference's a
    numerical integral. Flattened as one operand of a boolean
    (:func:`geom.curves.batch.flatten_pair`), ``coarse`` counts the pieces of curves
    drawn as their chord because the answer drops their side of the other operand, and
    ``length`` bounds the finely flattened parts only.
    """

    rings: list[NDArray[np.float64]]
    segment: list[NDArray[np.int64]]
    parameter: list[NDArray[np.float64]]
    segments: int
    unsplit: int
    curves: int = 0
    length: float = 0.0
    coarse: int = 0

    @classmethod
    def of(cls, out: CurveFlattening) -> Flattened:
        """The kernel's flattening (:class:`geom.core.CurveFlattening`) split per ring.

        Examples
        --------
        >>> from geom.curves.arc import circle
        >>> packed = batch.pack([list(circle((0, 0), 1))])
        >>> Flattened.of(batch.flatten_packed(packed, 1e-3, None)).rings[0].shape
        (72, 2)
        """
        spans = list(pairwise(out.ring_offsets.tolist()))
        return cls(
            [out.coords[i:j] for i, j in spans],
            [out.curve[i:j] for i, j in spans],
            [out.parameter[i:j] for i, j in spans],
            out.chords,
            out.unsplit,
            out.curves,
            out.length_bound,
            out.coarse,
        )


@dataclass(frozen=True)
class CurvedShape:
    """A region bounded by curved closed paths, filled by ``fill_rule``.

    Parameters
    ----------
    subpaths : sequence of Subpath
    fill_rule : {"nonzero", "evenodd"}
        SVG's ``fill-rule``; ``"nonzero"`` is SVG's default.

    Examples
    --------
    >>> square = CurvedShape([Subpath([Line([(0, 0), (1, 0)]), Line([(1, 0), (1, 1)]),
    ...                                Line([(1, 1), (0, 1)])])])
    >>> square.signed_area(), square.bounds()
    (1.0, Box(xmin=0.0, ymin=0.0, xmax=1.0, ymax=1.0))
    """

    subpaths: Sequence[Subpath]
    fill_rule: str = "nonzero"
    _segments: list[Segment] = field(default_factory=list, init=False, repr=False, compare=False)
    _packed: list[batch.PackedCurves] = field(
        default_factory=list, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        if self.fill_rule not in ("nonzero", "evenodd"):
            raise ValueError(f"fill_rule must be 'nonzero' or 'evenodd', got {self.fill_rule!r}")
        object.__setattr__(self, "subpaths", tuple(self.subpaths))
        self._segments.extend(s for p in self.subpaths for s in p.filled_segments())

    def all_segments(self) -> list[Segment]:
        """Every boundary segment, closing lines included, subpath after subpath."""
        return list(self._segments)

    def __iter__(self) -> Iterator[Subpath]:
        return iter(self.subpaths)

    def __len__(self) -> int:
        return len(self.subpaths)

    def signed_area(self) -> Any:
        """The sum of the closed subpaths' signed areas (Green's theorem, exact).

        Positive for counter-clockwise paths; for non-overlapping subpaths
        with holes wound opposite to their shells it is the filled area.
        """
        return sum((s.area() for s in self._segments), 0.0)

    def bounds(self) -> Box:
        """The tight box of all segments."""
        if not self._segments:
            raise ValueError("an empty curved shape has no bounds")
        return _box(self._segments)

    def hull_box(self) -> Box | None:
        """A box holding every curve's convex hull, from the packed curves in one numpy
        pass (control points; an arc's centre plus and minus its largest radius): looser
        than :meth:`bounds`, never smaller, and ``None`` for a shape of no curves.

        Examples
        --------
        >>> from geom.curves.arc import circle
        >>> CurvedShape([Subpath(circle((1, 0), 2))]).hull_box()
        Box(xmin=-1.0, ymin=-2.0, xmax=3.0, ymax=2.0)
        """
        packed = self.packed()
        if len(packed.points) == 0:
            return None
        arcs = packed.arcs
        radius = np.maximum(arcs[:, 2], arcs[:, 3])[:, None]
        corners = np.concatenate([packed.points, arcs[:, :2] - radius, arcs[:, :2] + radius])
        low, high = corners.min(axis=0), corners.max(axis=0)
        return Box(float(low[0]), float(low[1]), float(high[0]), float(high[1]))

    def packed(self) -> batch.PackedCurves:
        """Every curve in the kernel's flat buffers (:mod:`geom.curves.batch`), packed once."""
        if not self._packed:
            self._packed.append(batch.pack([p.filled_segments() for p in self.subpaths]))
        return self._packed[0]

    def length(self, tolerance: float = 1e-10) -> float:
        """The total length of the boundary (closing lines included)."""
        return float(sum(s.length(tolerance) for s in self._segments))

    def segment_bound(self, tolerance: float) -> int:
        """An upper estimate of the chords :meth:`flatten` makes at ``tolerance``, from the
        control points alone (nothing is flattened), for callers that must refuse
        work before doing it.

        A Bézier of degree ``d`` is counted by Wang's formula: ``n`` equal parameter
        steps with ``n >= sqrt(d (d - 1) M / (8 tolerance))``, ``M`` the largest second
        difference of the control points, keep every chord within ``tolerance``
        (the adaptive flattening never needs more than about that); an arc by its
        equal angle steps (:func:`~geom.curves.flatten.arc_steps`).

        Examples
        --------
        >>> from geom.curves.arc import circle
        >>> disc = CurvedShape([Subpath(circle((0, 0), 1))])
        >>> disc.segment_bound(1e-3) >= len(disc.flatten(1e-3).polygons[0][0]) - 1
        True
        """
        tolerance = flattening.check_tolerance(tolerance)
        total = 0
        for segment in self.all_segments():
            if isinstance(segment, Arc):
                radius = max(abs(float(segment.rx)), abs(float(segment.ry)))
                total += flattening.arc_steps(float(segment.sweep), radius, tolerance)
                continue
            points = np.asarray(segment.points, dtype=np.float64)
            degree = len(points) - 1
            if degree <= 1:
                total += 1
                continue
            second = points[2:] - 2 * points[1:-1] + points[:-2]
            largest = float(np.max(np.hypot(second[:, 0], second[:, 1])))
            steps = math.sqrt(degree * (degree - 1) * largest / (8 * tolerance))
            # twice Wang's count: the adaptive halving may split a piece Wang's
            # uniform steps would have kept
            total += 2 * max(math.ceil(steps), 1) if math.isfinite(steps) else 2**62
        return total

    def flattened(
        self, tolerance: float, region: Box | None = None, chords: str = "on_curve"
    ) -> Flattened:
        """Rings within ``tolerance`` of the boundary; curves whose boxes miss
        ``region`` (when given) become single chords. ``chords="balanced"`` moves the
        vertices off the curves (still within ``tolerance``, both ways) so that each
        chord gives back the area it cuts off (:data:`~geom.curves.flatten.CHORDS`).

        Replacing a curve by its chord changes the filled region only inside
        the curve's convex hull, which its box holds; so where the box misses
        ``region`` the shape inside ``region`` is unchanged. Every curve is
        flattened in one kernel call (:mod:`geom.curves.batch`);
        :meth:`reference_flattened` is the same in numpy, curve by curve.

        Examples
        --------
        >>> from geom.curves.arc import circle
        >>> disc = CurvedShape([Subpath(circle((0, 0), 1))])
        >>> flat = disc.flattened(1e-3)
        >>> flat.segments, len(flat.rings[0]), flat.curves, round(flat.length, 9)
        (73, 73, 2, 6.283185307)
        >>> on_curve, balanced = disc.flatten(1e-3), disc.flatten(1e-3, chords="balanced")
        >>> bool(math.pi - on_curve.area > 1e-3), bool(abs(balanced.area - math.pi) < 1e-8)
        (True, True)
        """
        tolerance = flattening.check_tolerance(tolerance)
        chords = flattening.check_chords(chords)
        return Flattened.of(batch.flatten_packed(self.packed(), tolerance, region, chords))

    def reference_flattened(self, tolerance: float, region: Box | None = None) -> Flattened:
        """:meth:`flattened` in numpy, curve by curve (each curve's
        ``flatten_parameters``): the reference the kernel's flattening is tested against.

        Examples
        --------
        >>> from geom.curves.arc import circle
        >>> disc = CurvedShape([Subpath(circle((0, 0), 1))])
        >>> disc.reference_flattened(1e-3).segments == disc.flattened(1e-3).segments
        True
        """
        tolerance = flattening.check_tolerance(tolerance)
        rings, owners, parameters = [], [], []
        made = unsplit = 0
        index = 0
        for subpath in self.subpaths:
            points, owner, params = [], [], []
            filled = subpath.filled_segments()
            if region is not None and filled and not _box(filled, _quick_box).intersects(region):
                # the whole ring lies outside: it bounds nothing of the answer
                unsplit += sum(not isinstance(s, Line) for s in filled)
                index += len(filled)
                continue
            for segment in filled:
                if region is not None and not isinstance(segment, Line):
                    skip = not _quick_box(segment).intersects(region)
                else:
                    skip = False
                if skip:
                    ts = np.array([0.0, 1.0])
                    unsplit += 1
                else:
                    ts = segment.flatten_parameters(tolerance)
                made += len(ts) - 1
                points.append(segment.points_at(ts[:-1]))
                owner.append(np.full(len(ts) - 1, index, dtype=np.int64))
                params.append(ts[:-1])
                index += 1
            if points:
                rings.append(np.concatenate(points))
                owners.append(np.concatenate(owner))
                parameters.append(np.concatenate(params))
        curved = [s for s in self._segments if not isinstance(s, Line)]
        length = float(sum(s.length(1e-6) for s in curved))
        return Flattened(rings, owners, parameters, made, unsplit, len(curved), length)

    def flatten(self, tolerance: float, chords: str = "on_curve") -> Shape:
        """The shape as a polygonal :class:`~geom.Shape` within ``tolerance`` of it
        (``chords`` as in :meth:`flattened`).

        The rings keep this shape's fill rule, so the Shape is the region the
        paths fill, for any winding or overlap.
        """
        return polygon_shape(self.flattened(tolerance, chords=chords).rings, self.fill_rule)

    def to_svg_path(self, precision: int | None = None) -> str:
        """SVG path data of the shape (see :func:`geom.curves.svg.write`)."""
        from geom.curves.svg import write

        return write(self, precision)


def _quick_box(segment: Segment) -> Box:
    """A box holding the segment: a Bézier's control points' (no root finding)."""
    return segment.control_box() if isinstance(segment, Bezier) else segment.bounds()


def _box(segments: Sequence[Segment], box: Callable[[Segment], Box] | None = None) -> Box:
    measure = box or (lambda segment: segment.bounds())
    out: Box = measure(segments[0])
    for segment in segments[1:]:
        out = out.union(measure(segment))
    return out


def polygon_shape(rings: list[NDArray[np.float64]], fill_rule: str) -> Shape:
    """A Shape of ``rings``, all read together under ``fill_rule``.

    Examples
    --------
    >>> polygon_shape([np.array([[0.0, 0], [2, 0], [0, 2]])], "nonzero").area
    2.0
    """
    kept = [ring for ring in rings if len(ring)]
    if not kept:
        return Shape(np.zeros((0, 2)), [0], [0], fill_rule=fill_rule)
    offsets = np.cumsum([0] + [len(r) for r in kept])
    return Shape(np.concatenate(kept), offsets, [0, len(kept)], fill_rule=fill_rule)
