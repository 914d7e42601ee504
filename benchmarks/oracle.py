"""Exact rational area oracle for polygon boolean operations, independent of geom.

The oracle answers "what is the exact area of ``op(A, B)``?" for small inputs whose
coordinates are exactly representable (ints, :class:`fractions.Fraction`, or floats,
which :class:`~fractions.Fraction` converts exactly). It shares no code and no idea
with the kernel beyond the definition of the semantics, so that it can judge it.

Method: vertical slab decomposition (the trapezoidal decomposition of a planar
arrangement, de Berg et al., *Computational Geometry*, 3rd ed., ch. 6).

1. Collect every vertex x and the x of every proper crossing of two edges (exact
   rationals). Between two consecutive such x's (a *slab*) no two edges cross, so
   the non-vertical edges spanning the slab are totally ordered by their y at the
   middle of the slab.
2. Walk the edges of a slab bottom to top. Crossing an edge upwards changes the
   winding number of the edge's ring by +1 if the edge runs left to right and -1
   if it runs right to left (counter-clockwise rings count +1 inside).
3. Every gap between consecutive edges is a trapezoid whose area is the slab width
   times the gap at mid-slab (edges are linear). Its membership in each operand
   follows from the winding numbers of its rings and the fill semantics; the
   trapezoid counts when ``predicate(in_A, in_B, ...)`` holds.

Fill semantics, per operand (the same as ``docs/kernel-ffi.md``):

- ``None``: polygon structure. Each ring is filled by its own non-zero winding; a
  polygon is its shell minus its holes; a multipolygon is the union of its polygons.
- ``"evenodd" | "nonzero" | "positive" | "negative"``: every ring of the operand is
  one closed path; the rule is applied to the total winding number.

Operands are given as GeoJSON-like mappings (``Polygon`` / ``MultiPolygon``), objects
with ``__geo_interface__``, or directly as a list of polygons, each a list of rings,
each a sequence of ``(x, y)`` pairs (open or closed). All computation is done in
integers after scaling every coordinate by the least common denominator, so the
answer is exact.

Cost is about O((V + X) * E) rational operations for V vertices, X crossings and
E edges: meant for cases of up to a few hundred edges.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from fractions import Fraction
from typing import Any

__all__ = [
    "FILL_RULES",
    "OPS",
    "as_operand",
    "boolean_area",
    "boolean_areas",
    "exact_area_of_output",
    "exact_areas_of_result",
    "exact_xor_with_truth",
    "region_area",
    "region_areas",
]

Number = int | float | Fraction
Ring = list[tuple[Fraction, Fraction]]
Operand = list[list[Ring]]

OPS: dict[str, Callable[[bool, bool], bool]] = {
    "union": lambda a, b: a or b,
    "intersection": lambda a, b: a and b,
    "difference": lambda a, b: a and not b,
    "xor": lambda a, b: a != b,
}

FILL_RULES: dict[str, Callable[[int], bool]] = {
    "evenodd": lambda w: w % 2 == 1,
    "nonzero": lambda w: w != 0,
    "positive": lambda w: w > 0,
    "negative": lambda w: w < 0,
}


# --------------------------------------------------------------------------- input


def _fraction(value: Number) -> Fraction:
    if isinstance(value, Fraction):
        return value
    if isinstance(value, bool):
        raise TypeError("boolean coordinate")
    if isinstance(value, int):
        return Fraction(value)
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"non-finite coordinate {value!r}")
    return Fraction(value)


def _ring(points: Iterable[Sequence[Number]]) -> Ring:
    """Open ring of exact 2D points: consecutive repeats and the closing point dropped."""
    ring: Ring = []
    for point in points:
        p = (_fraction(point[0]), _fraction(point[1]))
        if not ring or ring[-1] != p:
            ring.append(p)
    while len(ring) > 1 and ring[0] == ring[-1]:
        ring.pop()
    return ring


def as_operand(obj: Any) -> Operand:
    """Normalize an operand to a list of polygons of exact open rings.

    Accepts a GeoJSON-like ``Polygon``/``MultiPolygon`` mapping (or anything with
    ``__geo_interface__``), ``None`` or an empty geometry (the empty set), or an
    already nested ``[[ring, ...], ...]`` list of polygons.
    """
    if obj is None:
        return []
    if hasattr(obj, "__geo_interface__"):
        obj = obj.__geo_interface__
    if isinstance(obj, Mapping):
        kind = obj.get("type")
        coords = obj.get("coordinates", [])
        if kind == "Polygon":
            polygons = [coords] if coords else []
        elif kind == "MultiPolygon":
            polygons = list(coords)
        elif kind == "GeometryCollection" and not obj.get("geometries"):
            polygons = []
        else:
            raise ValueError(f"unsupported geometry type {kind!r}")
    else:
        polygons = list(obj)
    out: Operand = []
    for polygon in polygons:
        rings = [_ring(ring) for ring in polygon]
        out.append(rings)
    return out


# --------------------------------------------------------------------------- sweep


class _Membership:
    """Incremental inside/outside state of one operand while walking up a slab."""

    __slots__ = (
        "holes_nonzero",
        "inside_polygons",
        "ring_winding",
        "rule",
        "shell_nonzero",
        "total",
    )

    def __init__(self, operand: Operand, fill: str | None) -> None:
        if fill is not None and fill not in FILL_RULES:
            raise ValueError(f"unknown fill rule {fill!r}")
        self.rule = FILL_RULES[fill] if fill is not None else None
        n_polygons = len(operand)
        self.ring_winding: dict[tuple[int, int], int] = {}
        self.total = 0
        self.shell_nonzero = [False] * n_polygons
        self.holes_nonzero = [0] * n_polygons
        self.inside_polygons = 0

    def reset(self) -> None:
        self.ring_winding.clear()
        self.total = 0
        self.shell_nonzero = [False] * len(self.shell_nonzero)
        self.holes_nonzero = [0] * len(self.holes_nonzero)
        self.inside_polygons = 0

    def cross(self, polygon: int, ring: int, sign: int) -> None:
        self.total += sign
        if self.rule is not None:
            return
        key = (polygon, ring)
        before = self.ring_winding.get(key, 0)
        after = before + sign
        self.ring_winding[key] = after
        if (before != 0) == (after != 0):
            return
        was_inside = self.shell_nonzero[polygon] and self.holes_nonzero[polygon] == 0
        if ring == 0:
            self.shell_nonzero[polygon] = after != 0
        else:
            self.holes_nonzero[polygon] += 1 if after != 0 else -1
        now_inside = self.shell_nonzero[polygon] and self.holes_nonzero[polygon] == 0
        if was_inside != now_inside:
            self.inside_polygons += 1 if now_inside else -1

    def inside(self) -> bool:
        if self.rule is not None:
            return self.rule(self.total)
        return self.inside_polygons > 0


def _scale(operands: Sequence[Operand]) -> int:
    """Least common denominator of all coordinates (a power of two for float input)."""
    denominator = 1
    for operand in operands:
        for polygon in operand:
            for ring in polygon:
                for x, y in ring:
                    denominator = math.lcm(denominator, x.denominator, y.denominator)
    return denominator


def _orient(ax: int, ay: int, bx: int, by: int, cx: int, cy: int) -> int:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def region_areas(
    operands: Sequence[Any],
    fills: Sequence[str | None],
    predicates: Mapping[str, Callable[..., bool]],
) -> dict[str, Fraction]:
    """Exact area of ``{p : predicate(p in operand_0, p in operand_1, ...)}`` per predicate.

    One sweep serves all predicates. ``fills[k]`` is the fill semantics of operand k.
    A predicate must be false when every argument is false (the unbounded outside).
    """
    ops = [as_operand(operand) for operand in operands]
    if len(fills) != len(ops):
        raise ValueError("one fill rule per operand")
    scale = _scale(ops)

    # Edges as integer segments, left endpoint first. sign: +1 when the ring runs
    # left to right along the edge (crossing it upwards enters a CCW ring).
    edges: list[tuple[int, int, int, int, int, int, int, int]] = []
    xs: set[int] = set()
    for k, operand in enumerate(ops):
        for p, polygon in enumerate(operand):
            for r, ring in enumerate(polygon):
                pts = [(int(x * scale), int(y * scale)) for x, y in ring]
                n = len(pts)
                for i in range(n):
                    x0, y0 = pts[i]
                    x1, y1 = pts[(i + 1) % n]
                    xs.add(x0)
                    if x0 == x1:
                        continue  # vertical (or zero-length): never spans a slab interior
                    if x0 < x1:
                        edges.append((x0, y0, x1, y1, 1, k, p, r))
                    else:
                        edges.append((x1, y1, x0, y0, -1, k, p, r))

    # Proper crossings: sort by left x, compare only edges whose x-ranges overlap.
    crossing_xs: set[Fraction] = set()
    edges.sort()
    for i, (ax, ay, bx, by, *_rest) in enumerate(edges):
        a_ymin, a_ymax = (ay, by) if ay <= by else (by, ay)
        for j in range(i + 1, len(edges)):
            cx, cy, dx, dy = edges[j][:4]
            if cx >= bx:
                break
            if max(cy, dy) <= a_ymin or min(cy, dy) >= a_ymax:
                continue
            o1 = _orient(ax, ay, bx, by, cx, cy)
            o2 = _orient(ax, ay, bx, by, dx, dy)
            if (o1 > 0) == (o2 > 0) or o1 == 0 or o2 == 0:
                continue
            o3 = _orient(cx, cy, dx, dy, ax, ay)
            o4 = _orient(cx, cy, dx, dy, bx, by)
            if (o3 > 0) == (o4 > 0) or o3 == 0 or o4 == 0:
                continue
            # a + t (b - a) with t = o3 / (o3 - o4)
            crossing_xs.add(Fraction(ax * (o3 - o4) + o3 * (bx - ax), o3 - o4))

    # Fraction(n) == n and hashes alike, so ints and Fractions mix in one set.
    slab_xs: list[Fraction | int] = sorted(xs | crossing_xs)
    index = {x: i for i, x in enumerate(slab_xs)}
    n_slabs = len(slab_xs) - 1
    active: list[list[int]] = [[] for _ in range(max(n_slabs, 0))]
    for e, (x0, _y0, x1, *_rest) in enumerate(edges):
        for s in range(index[x0], index[x1]):
            active[s].append(e)

    # Per edge: y(x) = (y0 * (x1 - x) + y1 * (x - x0)) / (x1 - x0).
    states = [_Membership(operand, fill) for operand, fill in zip(ops, fills, strict=True)]
    names = list(predicates)
    tests = [predicates[name] for name in names]
    if any(test(*([False] * len(ops))) for test in tests):
        raise ValueError("a predicate holds outside every operand: unbounded area")
    totals = [Fraction(0)] * len(names)
    for s in range(n_slabs):
        members = active[s]
        if len(members) < 2:
            continue
        left = Fraction(slab_xs[s])
        width = Fraction(slab_xs[s + 1]) - left
        mid = left + width / 2
        keyed = []
        for e in members:
            x0, y0, x1, y1 = edges[e][:4]
            keyed.append(((y0 * (x1 - mid) + y1 * (mid - x0)) / (x1 - x0), e))
        keyed.sort(key=lambda item: item[0])
        for state in states:
            state.reset()
        previous_y = None
        for y, e in keyed:
            if previous_y is not None and y != previous_y:
                flags = [state.inside() for state in states]
                gap = (y - previous_y) * width
                for t, test in enumerate(tests):
                    if test(*flags):
                        totals[t] += gap
            _x0, _y0, _x1, _y1, sign, k, p, r = edges[e]
            states[k].cross(p, r, sign)
            previous_y = y
    denominator = scale * scale
    return {name: total / denominator for name, total in zip(names, totals, strict=True)}


def region_area(
    operands: Sequence[Any], fills: Sequence[str | None], predicate: Callable[..., bool]
) -> Fraction:
    """Exact area of the region where ``predicate(p in operand_0, ...)`` holds."""
    return region_areas(operands, fills, {"area": predicate})["area"]


def boolean_areas(
    a: Any, b: Any, fill_a: str | None = None, fill_b: str | None = None
) -> dict[str, Fraction]:
    """Exact areas of ``A``, ``B`` and of every op of :data:`OPS`, from one sweep.

    Keys: ``"a"``, ``"b"``, ``"union"``, ``"intersection"``, ``"difference"``
    (``A - B``), ``"reverse_difference"`` (``B - A``) and ``"xor"``.
    """
    predicates: dict[str, Callable[..., bool]] = {"a": lambda x, y: x, "b": lambda x, y: y}
    predicates.update(OPS)
    predicates["reverse_difference"] = lambda x, y: y and not x
    return region_areas([a, b], [fill_a, fill_b], predicates)


def boolean_area(
    op: str, a: Any, b: Any, fill_a: str | None = None, fill_b: str | None = None
) -> Fraction:
    """Exact area of ``op(A, B)``; op is ``union | intersection | difference | xor``."""
    return region_areas([a, b], [fill_a, fill_b], {op: OPS[op]})[op]


def exact_area_of_output(polygons: Any) -> Fraction:
    """Exact area enclosed by a (valid) result: shoelace in rationals of its coordinates.

    ``polygons`` is ``Shape.polygons``-like (polygons of open or closed rings, arrays
    or lists, 2D; the first two columns are used) or a GeoJSON-like mapping. Each
    shell counts ``+|area|`` and each hole ``-|area|``, whatever the winding, so this
    is the area of a valid (OGC) polygon set; orientation and validity are checked
    elsewhere. ``Fraction(float)`` is exact, so the only error is the output's own.
    """
    if hasattr(polygons, "__geo_interface__") or isinstance(polygons, Mapping):
        polygons = as_operand(polygons)
    total = Fraction(0)
    for polygon in polygons:
        for r, ring in enumerate(polygon):
            pts = _ring((point[0], point[1]) for point in ring)
            twice = Fraction(0)
            n = len(pts)
            for i in range(n):
                x0, y0 = pts[i]
                x1, y1 = pts[(i + 1) % n]
                twice += x0 * y1 - x1 * y0
            area = abs(twice) / 2
            total += area if r == 0 else -area
    return total


def exact_areas_of_result(polygons: Any) -> Fraction:
    """Exact area of the point set a result covers (per-ring non-zero, holes subtracted).

    Unlike :func:`exact_area_of_output` this does not trust the result's structure:
    overlapping parts are counted once. Equal to it for a valid result.
    """
    return region_area([_as_rings(polygons)], [None], lambda r: r)


def _as_rings(polygons: Any) -> Any:
    if hasattr(polygons, "__geo_interface__") or isinstance(polygons, Mapping):
        return polygons
    return [[[(point[0], point[1]) for point in ring] for ring in polygon] for polygon in polygons]


def exact_xor_with_truth(
    result: Any,
    op: str,
    a: Any,
    b: Any,
    fill_a: str | None = None,
    fill_b: str | None = None,
) -> Fraction:
    """Exact area of ``result XOR op(A, B)``: zero iff the result is the true point set.

    ``result`` is read with polygon structure (fill ``None``), as a valid output is.
    A wrong piece of the result shows up here even where it cancels in the areas.
    """
    test = OPS[op]
    return region_area(
        [_as_rings(result), a, b],
        [None, fill_a, fill_b],
        lambda r, x, y: r != test(x, y),
    )
