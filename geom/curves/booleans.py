"""Boolean operations on curved shapes: both operands flattened to a tolerance,
the kernel computes, and optionally the answer's edges are fitted back onto the
curves they lie on.

Flattening is only as fine as the answer needs. Both operands' boundaries are cut
into pieces by halving the parameter ranges whose boxes meet a box of the other
operand (``geom_kernel::flatten::flatten_pair``); a piece whose box meets none lies
wholly inside or wholly outside the other operand (a crossing count of one of its
points against the other's pieces says which). Where that side is one the answer
drops (inside the other operand for a union, outside for an intersection; for a
difference the first operand's pieces inside the second and the second's outside
the first) the piece is drawn as its chord: that changes its operand only inside the
piece's box, where the answer does not depend on it. Everything else is flattened to
the tolerance. The report counts the chords made (``segments``), the pieces drawn
coarsely (``coarse``) and the curves drawn as one chord, or left out with their ring,
because their boxes do not meet the other operand (``unsplit``).

Error bound
-----------
Each chord is within ``tolerance`` (Hausdorff) of its piece of curve, so the
region between them lies in the chord's ``tolerance``-neighbourhood, of area at
most ``2 tolerance |chord| + pi tolerance^2``. A boolean operation changes by
at most the symmetric differences of its operands, so

``|area(result) - area(exact answer)| <= 2 tolerance (L_a + L_b) + pi tolerance^2 n``

with ``L`` the length of the finely flattened parts of the curved boundaries (bounded
from above by the control polygons of the accepted pieces; coarse pieces lie where the
answer does not depend on them and add nothing) and ``n`` the chords made
(:attr:`FlatteningReport.area_bound`). Every vertex of the answer is within
``tolerance`` of the exact boundary, plus the kernel's grid unit at crossings.

Balanced chords
---------------
With ``chords="on_curve"`` (the default) every vertex lies on its curve, so each
chord of a convex piece lies inside it and the area error is one-sided, about
``2/3 tolerance L``. With ``chords="balanced"`` the curves are cut to
``CUT_SHARE = 3/5`` of the tolerance and each vertex is moved off the curve, by at
most the other ``2/5``, along the normal of its two neighbours' chord, so that it adds
half of the area each of its two chords cuts off its piece of curve (the exact signed
area between piece and chord: Green's integral of the Bézier piece,
``rx ry (D - sin D) / 2`` for an arc piece of parametric angle ``D``). Moving a vertex
``v_i`` by ``w`` changes the polygon's area by exactly
``cross(w, v_{i+1} - v_{i-1}) / 2``, so the slivers are given back up to the products
of neighbouring moves, which a second pass takes off (what is left is smaller by the
fourth power of the chords' angle). Inflections (the sliver changes sign), cusps, loops
and straight pieces (no sliver, no move) need no case of their own; coarse chords keep
their ends on the curve.

*The Hausdorff bound, both ways, is still* ``tolerance``: a moved chord ``a' b'`` with
``|a' - a|, |b' - b| <= d`` is within ``d`` of the chord ``a b``, which is within its
proven bound ``e`` of the piece, and the piece within ``e`` of the chord, so within
``e + d <= 3/5 tol + 2/5 tol``. So the proven area bound above holds unchanged. What
changes is the error itself: along a run of the answer's boundary on one curve the
slivers cancel chord by chord, and what is left is the partial chords where the
answer's boundary leaves one curve for the other (at most one chord's sliver,
``~2/3 tol |chord|``, at each crossing) and the second-order products; tests measure it
far below the one-sided ``2/3 tol L``.

Examples
--------
>>> import math
>>> from geom.curves.svg import read
>>> a = read("M -1 0 A 1 1 0 0 1 1 0 A 1 1 0 0 1 -1 0 Z")
>>> b = read("M 0 0 A 1 1 0 0 1 2 0 A 1 1 0 0 1 0 0 Z")
>>> outcome = boolean("intersection", a, b, tolerance=1e-4)
>>> lens = 2 * math.pi / 3 - math.sqrt(3) / 2
>>> bool(abs(outcome.shape.area - lens) <= outcome.report.area_bound)
True
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geom.core import CurveFlattening, Outcome, Shape, check_operation, operations
from geom.curves import batch
from geom.curves import flatten as flattening
from geom.curves.bezier import Bezier, Line
from geom.curves.shape import CurvedShape, Flattened, Segment, Subpath, polygon_shape
from geom.curves.svg import read, read_json
from geom.errors import GeoJSONError, InvalidGeometryError, OperandName

__all__ = [
    "DEFAULT_TOLERANCE",
    "CurvedOutcome",
    "FlatteningReport",
    "boolean",
    "curved_operand",
    "is_curved",
]

DEFAULT_TOLERANCE = 1e-3
"""The default flattening tolerance, absolute, in coordinate units: a thousandth
of a unit (of a pixel in SVG, a micrometre in millimetre drawings). Pass
``tolerance=`` for data in other units."""


def is_curved(obj: Any) -> bool:
    """Whether ``obj`` is a curved operand: a :class:`CurvedShape` or a ``Path`` mapping.

    Examples
    --------
    >>> is_curved({"type": "Path", "d": "M0 0 L1 0 L0 1 Z"}), is_curved({"type": "Polygon"})
    (True, False)
    """
    return isinstance(obj, CurvedShape) or (isinstance(obj, Mapping) and obj.get("type") == "Path")


def curved_operand(obj: Any, operand: OperandName | None = None) -> CurvedShape:
    """A curved operand as a CurvedShape: ``{"type": "Path", "d": "..."}`` (SVG path
    data) or ``{"type": "Path", "segments": [...]}`` (the JSON form), with an
    optional ``"fill_rule"`` (``"nonzero"`` or ``"evenodd"``).

    Examples
    --------
    >>> curved_operand({"type": "Path", "d": "M0 0 L2 0 L0 2 Z"}).signed_area()
    2.0
    """
    if isinstance(obj, CurvedShape):
        return obj
    fill_rule = obj.get("fill_rule", "nonzero")
    if fill_rule not in ("nonzero", "evenodd"):
        raise GeoJSONError(
            f"fill_rule must be 'nonzero' or 'evenodd', got {fill_rule!r}",
            path=["fill_rule"],
            operand=operand,
        )
    # A null member is an absent one, as the service's schema declares them.
    field = "d" if obj.get("d") is not None else "segments"
    try:
        if field == "d":
            return read(obj["d"], fill_rule)
        if obj.get("segments") is not None:
            return read_json(obj["segments"], fill_rule)
    except GeoJSONError as error:
        error.operand = operand
        error.path = [field, *error.path]
        raise
    raise GeoJSONError("a Path needs 'd' (SVG path data) or 'segments'", operand=operand)


@dataclass(frozen=True, slots=True)
class FlatteningReport:
    """How the operands were flattened.

    ``chords`` is where the vertices were placed (:data:`~geom.curves.flatten.CHORDS`),
    ``segments`` counts the chords made for both operands, ``curves`` the
    curved (non-line) segments met, ``unsplit`` those drawn as a single chord (or
    left out with their ring) because their boxes do not meet the other operand and
    they lie on the side the answer drops, ``area_bound`` the proven bound on the
    area error (see the module docs), and ``coarse`` the pieces of curves drawn as
    their chord for that reason (whole unsplit curves included).

    Examples
    --------
    >>> FlatteningReport(1e-3, 10, 2, 1, 0.5).unsplit
    1
    """

    tolerance: float
    segments: int
    curves: int
    unsplit: int
    area_bound: float
    coarse: int = 0
    chords: str = "on_curve"


@dataclass(frozen=True)
class CurvedOutcome:
    """A boolean's answer, the flattening report and, with ``keep_curves``, the
    answer with its edges fitted back onto the input curves.

    Examples
    --------
    >>> from geom.curves.svg import read
    >>> square = read("M0 0 H2 V2 H0 Z")
    >>> boolean("union", square, square).shape.area
    4.0
    """

    outcome: Outcome
    report: FlatteningReport
    curved: CurvedShape | None = None

    @property
    def shape(self) -> Shape:
        """The answer, a valid polygonal Shape (the on_degenerate policy applied)."""
        return self.outcome.result(depth=2)


@dataclass
class _Operand:
    """One operand as the boolean reads it: its Shape and, when curved, its flattening."""

    shape: Shape
    curved: CurvedShape | None
    flat: Flattened | None


def _side(operand: _Operand) -> batch.PairSide:
    """The operand as the paired flattening reads it: a curved one to be flattened, a
    polygonal one's edges as lines (2D only)."""
    if operand.curved is not None:
        return batch.PairSide(operand.curved.packed(), operand.curved.fill_rule, True)
    coords = operand.shape.input_layout.coords
    if len(coords) and coords.shape[1] != 2:
        raise InvalidGeometryError(
            "a curved operand is 2D but the other operand is 3D: operands must both be 2D "
            "or both 3D",
            kind="different_dimensions",
        )
    packed, rule = batch.pack_polygon(operand.shape)
    return batch.PairSide(packed, rule, False)


def _flattened_shape(out: CurveFlattening, fill_rule: str) -> Shape:
    """The kernel's rings as one Shape read under ``fill_rule``, from its buffers as they
    are (the kernel leaves out empty rings)."""
    rings = len(out.ring_offsets) - 1
    if rings == 0:
        return polygon_shape([], fill_rule)
    return Shape(out.coords, out.ring_offsets, [0, rings], fill_rule=fill_rule)


def boolean(
    op: str,
    a: Any,
    b: Any,
    *,
    tolerance: float | None = None,
    keep_curves: bool = False,
    fill_rule: str | None = None,
    grid_size: float | None = None,
    on_degenerate: str = "warn",
    chords: str = "on_curve",
) -> CurvedOutcome:
    """``op(a, b)`` where either operand may be curved, flattened to ``tolerance``.

    Parameters
    ----------
    op : {"union", "intersection", "difference", "xor", "symmetric_difference"}
    a, b : CurvedShape, ``{"type": "Path", ...}`` mapping, or anything :func:`geom.shape` takes
    tolerance : float, optional
        Largest distance between a curve and its chords, absolute, in
        coordinate units (default :data:`DEFAULT_TOLERANCE`).
    keep_curves : bool
        Also fit the answer's edges that lie on one input curve back onto that
        curve's sub-segment (``outcome.curved``, writable with
        :meth:`CurvedShape.to_svg_path`). With balanced chords the answer's
        vertices lie off the curves; its edges are mapped to the curves by the
        parameters of the flattened vertices they run from.
    fill_rule, grid_size, on_degenerate
        As in :func:`geom.boolean`; ``fill_rule`` applies to polygonal operands
        (curved ones carry their own).
    chords : {"on_curve", "balanced"}
        Where the flattening's vertices go (see *Balanced chords* in the module
        docs): on the curves, or moved off them so that the area errors cancel.

    Examples
    --------
    >>> from geom.curves.svg import read
    >>> disc = read("M 1 0 A 1 1 0 0 1 -1 0 A 1 1 0 0 1 1 0 Z")
    >>> far = {"type": "Polygon", "coordinates": [[[5, 5], [6, 5], [6, 6]]]}
    >>> outcome = boolean("intersection", disc, far)
    >>> outcome.shape.is_empty, outcome.report.unsplit, outcome.report.segments
    (True, 2, 0)
    >>> fitted = boolean("union", disc, disc, keep_curves=True).curved
    >>> fitted.to_svg_path(precision=6)  # doctest: +ELLIPSIS
    'M-1 0A1 1 0 0 1 1 0A1 1 0 0 1 -1 0Z'
    """
    name = check_operation(op)
    tol = flattening.check_tolerance(DEFAULT_TOLERANCE if tolerance is None else tolerance)
    chords = flattening.check_chords(chords)
    checks_fill = fill_rule
    operands: list[_Operand] = []
    for position, obj in enumerate((a, b)):
        label: OperandName = "ab"[position]
        if is_curved(obj):
            curved = curved_operand(obj, label)
            operands.append(_Operand(Shape(np.zeros((0, 2)), [0], [0]), curved, None))
        else:
            operands.append(_Operand(operations.as_shape(obj, checks_fill, label), None, None))
    made = curves = unsplit = coarse = 0
    lengths = 0.0
    if any(operand.curved is not None for operand in operands):
        found = batch.flatten_pair(name, _side(operands[0]), _side(operands[1]), tol, chords)
        for operand, out in zip(operands, found, strict=True):
            if operand.curved is None:
                continue
            flat = Flattened.of(out)
            operand.flat = flat
            operand.shape = _flattened_shape(out, operand.curved.fill_rule)
            made += flat.segments
            unsplit += flat.unsplit
            curves += flat.curves
            coarse += flat.coarse
            lengths += flat.length
    outcome = operations.boolean(
        name, operands[0].shape, operands[1].shape, fill_rule, grid_size, on_degenerate
    )
    bound = 2 * tol * lengths + math.pi * tol * tol * made
    report = FlatteningReport(tol, made, curves, unsplit, bound, coarse, chords)
    fitted = _fit(outcome.shape, operands) if keep_curves else None
    return CurvedOutcome(outcome, report, fitted)


# ---------------------------------------------------------------------- curves back


@dataclass(frozen=True, slots=True)
class _Place:
    """Where a flattened vertex sits: operand, ring, index in the ring."""

    operand: int
    ring: int
    index: int


class _Places:
    """Flattened vertices by grid cell: the kernel returns an input vertex rounded to
    its grid, so an answer vertex is looked up in its cell and the cells around it."""

    def __init__(self, operands: list[_Operand], unit: float | None) -> None:
        self.unit = unit if unit else 0.0
        self.cells: dict[tuple[float, float], list[_Place]] = {}
        for k, operand in enumerate(operands):
            if operand.flat is None:
                continue
            for r, ring in enumerate(operand.flat.rings):
                for i, point in enumerate(ring):
                    self.cells.setdefault(self._cell(point), []).append(_Place(k, r, i))

    def _cell(self, point: NDArray[np.float64]) -> tuple[float, float]:
        if not self.unit:
            return (float(point[0]), float(point[1]))
        return (round(float(point[0]) / self.unit), round(float(point[1]) / self.unit))

    def near(self, point: NDArray[np.float64]) -> list[_Place]:
        """The flattened vertices at ``point``, up to the grid's rounding."""
        x, y = self._cell(point)
        if not self.unit:
            return self.cells.get((x, y), [])
        found = []
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                found.extend(self.cells.get((x + dx, y + dy), []))
        return found


@dataclass(frozen=True, slots=True)
class _Piece:
    """An answer edge on one curve: the curve and the parameters of its ends."""

    curve: Segment
    key: tuple[int, int]
    t0: float
    t1: float


def _on_curve(
    operands: list[_Operand], place: _Place, step: int
) -> tuple[tuple[int, int], Segment, float, float] | None:
    """The curve holding the chord from ``place`` to its neighbour ``step`` (+1/-1) away,
    with the parameters at both ends."""
    flat = operands[place.operand].flat
    curved = operands[place.operand].curved
    assert flat is not None
    assert curved is not None
    ring = flat.rings[place.ring]
    i, j = place.index, (place.index + step) % len(ring)
    lo = i if step > 0 else j
    owner = int(flat.segment[place.ring][lo])
    segments = curved.all_segments()
    t_lo = float(flat.parameter[place.ring][lo])
    hi = (lo + 1) % len(ring)
    t_hi = (
        float(flat.parameter[place.ring][hi]) if int(flat.segment[place.ring][hi]) == owner else 1.0
    )
    if t_hi <= t_lo:
        t_hi = 1.0
    t_i, t_j = (t_lo, t_hi) if step > 0 else (t_hi, t_lo)
    return (place.operand, owner), segments[owner], t_i, t_j


def _edge_piece(
    operands: list[_Operand],
    places: _Places,
    p: NDArray[np.float64],
    q: NDArray[np.float64],
) -> _Piece | None:
    """The input curve an answer edge ``p -> q`` lies on, when one of its ends is a
    flattened vertex and the edge runs along a chord next to it."""
    for here, there, forward in ((p, q, True), (q, p, False)):
        for place in places.near(here):
            ring = operands[place.operand].flat.rings[place.ring]  # type: ignore[union-attr]
            for step in (1, -1):
                neighbour = ring[(place.index + step) % len(ring)]
                chord = neighbour - here
                span = float(chord @ chord)
                if span == 0:
                    continue
                fraction = float((there - here) @ chord) / span
                offset = abs(float(chord[0] * (there - here)[1] - chord[1] * (there - here)[0]))
                if not (0 < fraction <= 1 + 1e-9) or offset > 1e-9 * span + 1e-300:
                    continue
                found = _on_curve(operands, place, step)
                if found is None:
                    continue
                key, curve, t_here, t_next = found
                if isinstance(curve, Line):
                    return None
                t_there = t_here + min(fraction, 1.0) * (t_next - t_here)
                return _Piece(curve, key, *((t_here, t_there) if forward else (t_there, t_here)))
    return None


def _fit(answer: Shape, operands: list[_Operand]) -> CurvedShape:
    """The answer with runs of edges on one input curve replaced by that curve's piece."""
    places = _Places(operands, answer.grid_unit)
    coords, rings = answer.coords, answer.ring_offsets
    subpaths = []
    for r in range(len(rings) - 1):
        ring = coords[rings[r] : rings[r + 1]]
        n = len(ring)
        pieces = [_edge_piece(operands, places, ring[i], ring[(i + 1) % n]) for i in range(n)]
        # start at an edge that does not continue the previous one's run
        start = next((i for i in range(n) if not _continues(pieces[i - 1], pieces[i])), 0)
        segments: list[Segment] = []
        i = 0
        while i < n:
            k = (start + i) % n
            piece = pieces[k]
            run_end = i
            while (
                piece is not None
                and run_end + 1 < n
                and _continues(pieces[(start + run_end) % n], pieces[(start + run_end + 1) % n])
            ):
                run_end += 1
            first, last = ring[k], ring[(start + run_end + 1) % n]
            if piece is None:
                segments.append(Line(np.array([first, last])))
            else:
                t_end = pieces[(start + run_end) % n].t1  # type: ignore[union-attr]
                segments.append(_sub_curve(piece.curve, piece.t0, t_end, first, last))
            i = run_end + 1
        subpaths.append(Subpath(segments, closed=True))
    return CurvedShape(subpaths)


def _continues(before: _Piece | None, after: _Piece | None) -> bool:
    return (
        before is not None
        and after is not None
        and before.key == after.key
        and before.t1 == after.t0
        and (before.t1 - before.t0) * (after.t1 - after.t0) > 0
    )


def _sub_curve(
    curve: Segment, t0: float, t1: float, first: NDArray[np.float64], last: NDArray[np.float64]
) -> Segment:
    """``curve`` from ``t0`` to ``t1`` (reversed when ``t1 < t0``), its ends put on
    the answer's vertices (they differ by at most the grid unit and the tolerance)."""
    lo, hi = min(t0, t1), max(t0, t1)
    piece = curve.subsegment(lo, hi)
    if t1 < t0:
        piece = piece.reversed()
    if isinstance(piece, Bezier):
        points = np.array(piece.points, dtype=np.float64)
        points[0], points[-1] = first, last
        return type(piece)(points)
    return piece
