"""Canonical shapes and seeded case generators shared by the tests.

Every shape is a GeoJSON-like mapping (``Polygon`` or ``MultiPolygon``, rings closed
by repeating the first position) built from plain Python numbers, so a failing case
prints as a reproducer that can be pasted into ``geom.intersection(a, b)``.

Two families of generators:

- *exact* cases (:func:`exact_case`): integer or dyadic coordinates (multiples of a
  power of two within a small range), so the input is exactly representable in f64
  and on any power-of-two grid; judged by the rational oracle in ``benchmarks/oracle.py``.
  They are built to hit the degenerate configurations on purpose: collinear shared
  edges in both directions, shared vertices, vertices on the other's edges, mixed
  windings, overlapping parts of one multipolygon, self-intersecting paths for the
  explicit fill rules.
- *peer* cases (:func:`peer_case`): larger, float coordinates, valid OGC input, for
  the comparisons with shapely (GEOS) and manifold3d.

All randomness goes through a :class:`random.Random` seeded from a string, so a
case is named by ``(kind, index)`` alone and never depends on test order.
"""

from __future__ import annotations

import itertools
import math
import random
from collections.abc import Callable
from typing import Any

from benchmarks.shapes import _num, multipolygon, polygon, rings_of, rng_for

__all__ = [
    "BOWTIE",
    "CANONICAL",
    "EMPTY",
    "EXACT_KINDS",
    "FILL_RULES",
    "NESTED_ISLAND",
    "PEER_KINDS",
    "SQUARE_WITH_HOLE",
    "TOUCHING_SQUARES",
    "TRIANGLE",
    "TWO_SQUARES",
    "UNIT_SQUARE",
    "exact_case",
    "exact_cases",
    "fill_rule_case",
    "lattice_ring",
    "multipolygon",
    "peer_case",
    "polygon",
    "reverse_rings",
    "rings_of",
    "rng_for",
    "star_ring",
    "translate",
]

Point = list[float]
RingT = list[Point]
Geometry = dict[str, Any]

FILL_RULES = ("evenodd", "nonzero", "positive", "negative")


# ------------------------------------------------------------------ construction


def reverse_rings(geometry: Geometry, rng: random.Random, p: float = 0.5) -> Geometry:
    """Copy with each ring reversed with probability ``p`` (random windings)."""
    parts = [
        [ring[::-1] if rng.random() < p else ring for ring in poly] for poly in rings_of(geometry)
    ]
    return {"type": "MultiPolygon", "coordinates": parts}


def translate(geometry: Geometry, dx: float, dy: float) -> Geometry:
    parts = [
        [[[_num(x + dx), _num(y + dy)] for x, y in ring] for ring in poly]
        for poly in rings_of(geometry)
    ]
    return {
        "type": geometry["type"],
        "coordinates": parts if geometry["type"] == "MultiPolygon" else parts[0],
    }


# ------------------------------------------------------------------ canonical shapes

EMPTY: Geometry = {"type": "MultiPolygon", "coordinates": []}
UNIT_SQUARE: Geometry = polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
SQUARE_WITH_HOLE: Geometry = polygon(
    [(0, 0), (4, 0), (4, 4), (0, 4)],
    [(1, 1), (1, 3), (3, 3), (3, 1)],
)
TWO_SQUARES: Geometry = multipolygon(
    polygon([(0, 0), (1, 0), (1, 1), (0, 1)]),
    polygon([(2, 0), (3, 0), (3, 1), (2, 1)]),
)
#: A self-intersecting ring: two triangles of area 1 meeting at (1, 1), wound
#: oppositely (total winding +1 in one lobe, -1 in the other).
BOWTIE: Geometry = polygon([(0, 0), (2, 2), (2, 0), (0, 2)])
TRIANGLE: Geometry = polygon([(0, 0), (4, 0), (0, 4)])
#: A square with a hole and an island inside the hole (two polygons).
NESTED_ISLAND: Geometry = multipolygon(
    SQUARE_WITH_HOLE,
    polygon([(1.5, 1.5), (2.5, 1.5), (2.5, 2.5), (1.5, 2.5)]),
)
#: Two squares sharing the edge x = 1 (collinear overlap, opposite directions).
TOUCHING_SQUARES: Geometry = multipolygon(
    polygon([(0, 0), (1, 0), (1, 1), (0, 1)]),
    polygon([(1, 0), (2, 0), (2, 1), (1, 1)]),
)

CANONICAL: dict[str, Geometry] = {
    "empty": EMPTY,
    "unit_square": UNIT_SQUARE,
    "square_with_hole": SQUARE_WITH_HOLE,
    "two_squares": TWO_SQUARES,
    "bowtie": BOWTIE,
    "triangle": TRIANGLE,
    "nested_island": NESTED_ISLAND,
    "touching_squares": TOUCHING_SQUARES,
}


# ------------------------------------------------------------------ rings


def _snap(value: float, step: float) -> float:
    return round(value / step) * step


def star_ring(
    rng: random.Random,
    n: int,
    center: tuple[float, float],
    r_min: float,
    r_max: float,
    step: float | None = None,
) -> RingT:
    """Open counter-clockwise star-shaped ring: ``n`` vertices at sorted random angles.

    With ``step`` the vertices are snapped to multiples of it (a power of two keeps
    them exact). Snapping can make vertices coincide; those are dropped. The ring is
    simple when the angular gaps stay below pi, which :func:`_valid` checks anyway.
    """
    angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(n))
    pts: RingT = []
    for angle in angles:
        radius = rng.uniform(r_min, r_max)
        x = center[0] + radius * math.cos(angle)
        y = center[1] + radius * math.sin(angle)
        if step is not None:
            x, y = _snap(x, step), _snap(y, step)
        point = [_num(x), _num(y)]
        if not pts or pts[-1] != point:
            pts.append(point)
    while len(pts) > 1 and pts[0] == pts[-1]:
        pts.pop()
    return pts


def lattice_ring(rng: random.Random, n: int, x0: int, y0: int, size: int) -> RingT:
    """Open ring through ``n`` distinct points of the lattice ``[x0, x0+size]^2``,
    in angular order around a random non-lattice point of the box.

    Small lattices force shared vertices, collinear overlapping edges and vertices
    lying on other edges between the operands.
    """
    cx = x0 + rng.randrange(size) + 0.5 + rng.choice((-0.25, 0.25))
    cy = y0 + rng.randrange(size) + 0.5 + rng.choice((-0.25, 0.25))
    points = {(x0 + rng.randint(0, size), y0 + rng.randint(0, size)) for _ in range(n)}
    by_angle: dict[float, tuple[int, int]] = {}
    for x, y in points:
        angle = math.atan2(y - cy, x - cx)
        # equal angles (collinear with the centre) would fold the ring: keep the nearer
        if angle not in by_angle or math.hypot(x - cx, y - cy) < math.hypot(
            by_angle[angle][0] - cx, by_angle[angle][1] - cy
        ):
            by_angle[angle] = (x, y)
    return [[x, y] for _, (x, y) in sorted(by_angle.items())]


def _shapely() -> Any:
    import shapely

    return shapely


def _valid(geometry: Geometry) -> bool:
    """OGC validity per shapely, and every ring has at least 3 distinct points."""
    shapely = _shapely()
    for poly in rings_of(geometry):
        for ring in poly:
            if len({(x, y) for x, y in ring}) < 3:
                return False
    return bool(shapely.is_valid(shapely.geometry.shape(geometry)))


def _until(
    rng: random.Random,
    make: Callable[[random.Random], Geometry],
    accept: Callable[[Geometry], bool],
) -> Geometry:
    for _ in range(1000):
        candidate = make(rng)
        if accept(candidate):
            return candidate
    raise RuntimeError("generator did not produce an acceptable shape in 1000 tries")


def _has_three_points(geometry: Geometry) -> bool:
    return all(len({(x, y) for x, y in ring}) >= 3 for poly in rings_of(geometry) for ring in poly)


# ------------------------------------------------------------------ exact shapes

#: Dyadic grid step of the exact star cases: every coordinate is a multiple of 1/8.
STEP = 0.125


def _exact_star(rng: random.Random, extent: float = 8.0) -> Geometry:
    def make(r: random.Random) -> Geometry:
        n = r.randint(3, 12)
        center = (
            _snap(r.uniform(-extent / 2, extent / 2), STEP),
            _snap(r.uniform(-extent / 2, extent / 2), STEP),
        )
        r_max = r.uniform(1.0, extent / 2)
        return polygon(star_ring(r, n, center, r.uniform(0.1, 1.0) * r_max, r_max, STEP))

    return _until(rng, make, _valid)


def _exact_holed(rng: random.Random) -> Geometry:
    def make(r: random.Random) -> Geometry:
        center = (_snap(r.uniform(-3, 3), STEP), _snap(r.uniform(-3, 3), STEP))
        r_max = r.uniform(3, 6)
        shell = star_ring(r, r.randint(5, 12), center, 0.8 * r_max, r_max, STEP)
        holes = []
        for _ in range(r.randint(1, 2)):
            hc = (center[0] + r.uniform(-1.5, 1.5), center[1] + r.uniform(-1.5, 1.5))
            holes.append(star_ring(r, r.randint(3, 7), hc, 0.3, r.uniform(0.6, 1.6), STEP)[::-1])
        return polygon(shell, *holes)

    return _until(rng, make, _valid)


def _exact_multi(rng: random.Random, overlapping: bool) -> Geometry:
    """Multipolygon of 2-3 parts; with ``overlapping`` the parts may overlap
    (legal under polygon-structure semantics: the parts are unioned)."""

    def make(r: random.Random) -> Geometry:
        parts = []
        for _ in range(r.randint(2, 3)):
            parts.append(_exact_star(r, extent=6.0) if r.random() < 0.7 else _exact_holed(r))
        return multipolygon(*parts)

    return _until(rng, make, _has_three_points if overlapping else _valid)


def _stray_holes(rng: random.Random) -> Geometry:
    """Multipolygon whose holes need not lie in their own shell: a hole may cross its
    shell, lie outside it, or lie inside another part. Under polygon structure a
    polygon is its shell minus its holes, so a hole removes nothing outside its own
    shell (and in particular nothing from another part)."""

    def make(r: random.Random) -> Geometry:
        parts = []
        for _ in range(r.randint(2, 3)):
            center = (_snap(r.uniform(-4, 4), STEP), _snap(r.uniform(-4, 4), STEP))
            shell = star_ring(r, r.randint(3, 9), center, 1.0, r.uniform(1.5, 4), STEP)
            holes = []
            for _ in range(r.randint(0, 2)):
                hc = (_snap(r.uniform(-5, 5), STEP), _snap(r.uniform(-5, 5), STEP))
                holes.append(star_ring(r, r.randint(3, 6), hc, 0.3, r.uniform(0.6, 2), STEP)[::-1])
            parts.append(polygon(shell, *holes))
        return multipolygon(*parts)

    return _until(rng, make, _has_three_points)


def _rectangles(rng: random.Random, size: int, count: int) -> Geometry:
    """Axis-aligned rectangles with corners on the lattice ``[0, size]^2`` (they may
    overlap and share edges), each wound at random."""
    parts = []
    for _ in range(count):
        x0, x1 = sorted(rng.sample(range(size + 1), 2))
        y0, y1 = sorted(rng.sample(range(size + 1), 2))
        ring = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
        if rng.random() < 0.5:
            ring.reverse()
        parts.append([ring])
    return multipolygon(*parts)


def _lattice_polygon(rng: random.Random, size: int = 4) -> Geometry:
    def make(r: random.Random) -> Geometry:
        return polygon(lattice_ring(r, r.randint(3, 9), 0, 0, size))

    return _until(rng, make, _valid)


def _points_on_edges(rng: random.Random, geometry: Geometry, k: int) -> list[list[float]]:
    """``k`` points on the boundary of ``geometry`` at dyadic fractions of its edges
    (vertices included), so they are exact when the geometry is."""
    edges = []
    for poly in rings_of(geometry):
        for ring in poly:
            edges.extend(itertools.pairwise(ring))
    points = []
    for _ in range(k):
        (x0, y0), (x1, y1) = rng.choice(edges)
        t = rng.choice((0, 0.25, 0.5, 0.75))
        points.append([_num(x0 + t * (x1 - x0)), _num(y0 + t * (y1 - y0))])
    return points


def _on_edges_polygon(rng: random.Random, other: Geometry) -> Geometry:
    """A polygon whose vertices lie on ``other``'s edges or at its vertices, ordered
    around their centroid, plus one or two free vertices."""

    def make(r: random.Random) -> Geometry:
        pts = _points_on_edges(r, other, r.randint(3, 6))
        for _ in range(r.randint(0, 2)):
            pts.append([_snap(r.uniform(-6, 6), STEP), _snap(r.uniform(-6, 6), STEP)])
        cx = sum(p[0] for p in pts) / len(pts) + 1e-3
        cy = sum(p[1] for p in pts) / len(pts) + 2e-3
        unique = {(p[0], p[1]) for p in pts}
        ordered = sorted(unique, key=lambda p: math.atan2(p[1] - cy, p[0] - cx))
        return polygon(ordered)

    return _until(rng, make, _valid)


def _shared_vertices_polygon(rng: random.Random, other: Geometry) -> Geometry:
    """A star around one of ``other``'s vertices that reuses some of its vertices."""
    shell = rings_of(other)[0][0][:-1]

    def make(r: random.Random) -> Geometry:
        pivot = r.choice(shell)
        pts = {tuple(p) for p in r.sample(shell, min(len(shell), r.randint(2, 4)))}
        for _ in range(r.randint(1, 4)):
            pts.add(
                (_snap(pivot[0] + r.uniform(-4, 4), STEP), _snap(pivot[1] + r.uniform(-4, 4), STEP))
            )
        cx = sum(p[0] for p in pts) / len(pts) + 1e-3
        cy = sum(p[1] for p in pts) / len(pts) + 2e-3
        return polygon(sorted(pts, key=lambda p: math.atan2(p[1] - cy, p[0] - cx)))

    return _until(rng, make, _valid)


def _exact_pair(kind: str, rng: random.Random) -> tuple[Geometry, Geometry]:
    if kind == "star":
        return _exact_star(rng), _exact_star(rng)
    if kind == "holes":
        return _exact_holed(rng), (_exact_holed(rng) if rng.random() < 0.5 else _exact_star(rng))
    if kind == "multi":
        return _exact_multi(rng, overlapping=False), _exact_multi(rng, overlapping=False)
    if kind == "overlapping_parts":
        return _exact_multi(rng, overlapping=True), _exact_multi(rng, overlapping=True)
    if kind == "stray_holes":
        return _stray_holes(rng), (_stray_holes(rng) if rng.random() < 0.5 else _exact_star(rng))
    if kind == "rectangles":
        size = rng.choice((3, 4, 6))
        return _rectangles(rng, size, rng.randint(1, 4)), _rectangles(rng, size, rng.randint(1, 4))
    if kind == "lattice":
        size = rng.choice((2, 3, 4))
        return _lattice_polygon(rng, size), _lattice_polygon(rng, size)
    if kind == "on_edges":
        a = _exact_star(rng) if rng.random() < 0.6 else _lattice_polygon(rng, 4)
        return a, _on_edges_polygon(rng, a)
    if kind == "shared_vertices":
        a = _exact_star(rng)
        return a, _shared_vertices_polygon(rng, a)
    if kind == "same_shape":
        a = _exact_star(rng) if rng.random() < 0.5 else _exact_holed(rng)
        return a, (
            a
            if rng.random() < 0.5
            else translate(a, rng.choice((0, 1, 0.5)), rng.choice((0, 1, 0.5)))
        )
    raise ValueError(f"unknown kind {kind!r}")


#: Kinds of :func:`exact_case`, each aimed at one family of degeneracies.
EXACT_KINDS = (
    "star",
    "holes",
    "multi",
    "overlapping_parts",
    "stray_holes",
    "rectangles",
    "lattice",
    "on_edges",
    "shared_vertices",
    "same_shape",
)


def exact_case(kind: str, index: int) -> tuple[Geometry, Geometry]:
    """Operands ``(a, b)`` of exact case ``index`` of ``kind``; fill semantics None.

    Every ring is reversed with probability 1/3 (random windings are legal under
    polygon-structure semantics), except in ``rectangles``, already wound at random.
    """
    rng = rng_for("exact", kind, index)
    a, b = _exact_pair(kind, rng)
    if kind != "rectangles":
        a, b = reverse_rings(a, rng, 1 / 3), reverse_rings(b, rng, 1 / 3)
    return a, b


def exact_cases(per_kind: int) -> list[tuple[str, Geometry, Geometry]]:
    """``(case_id, a, b)`` for ``per_kind`` cases of every kind."""
    return [(f"{kind}-{i}", *exact_case(kind, i)) for kind in EXACT_KINDS for i in range(per_kind)]


def fill_rule_case(index: int) -> tuple[Geometry, Geometry]:
    """Operands for explicit fill rules: sets of closed paths on a small lattice,
    self-intersecting and overlapping, with random orientation (kept as given)."""
    rng = rng_for("fill", index)

    def operand() -> Geometry:
        paths = []
        for _ in range(rng.randint(1, 3)):
            n = rng.randint(3, 7)
            size = rng.choice((3, 4, 6))
            ring = [[rng.randint(0, size), rng.randint(0, size)] for _ in range(n)]
            if len({tuple(p) for p in ring}) < 3:
                ring = [[0, 0], [size, 0], [0, size]]
            paths.append([ring])
        return multipolygon(*paths)

    return operand(), operand()


# ------------------------------------------------------------------ peer shapes

PEER_KINDS = ("star", "holes", "multi", "rectangles", "lattice", "on_edges", "fine_lattice")


def _peer_star(
    rng: random.Random, center: tuple[float, float], scale: float, n_max: int = 60
) -> Geometry:
    def make(r: random.Random) -> Geometry:
        n = r.randint(3, n_max)
        r_max = scale * r.uniform(0.5, 1.0)
        return polygon(star_ring(r, n, center, r.uniform(0.05, 0.9) * r_max, r_max))

    return _until(rng, make, _valid)


def _peer_holed(rng: random.Random, center: tuple[float, float], scale: float) -> Geometry:
    def make(r: random.Random) -> Geometry:
        r_max = scale * r.uniform(0.7, 1.0)
        shell = star_ring(r, r.randint(8, 50), center, 0.85 * r_max, r_max)
        holes = []
        for _ in range(r.randint(1, 3)):
            hc = (
                center[0] + r.uniform(-0.4, 0.4) * scale,
                center[1] + r.uniform(-0.4, 0.4) * scale,
            )
            holes.append(
                star_ring(r, r.randint(3, 20), hc, 0.05 * scale, r.uniform(0.1, 0.35) * scale)[::-1]
            )
        return polygon(shell, *holes)

    return _until(rng, make, _valid)


def _peer_multi(rng: random.Random, origin: tuple[float, float], scale: float) -> Geometry:
    def make(r: random.Random) -> Geometry:
        parts = []
        for _ in range(r.randint(2, 4)):
            c = (origin[0] + r.uniform(-1, 1) * scale, origin[1] + r.uniform(-1, 1) * scale)
            parts.append(
                _peer_star(r, c, scale * 0.5, 25)
                if r.random() < 0.7
                else _peer_holed(r, c, scale * 0.5)
            )
        return multipolygon(*parts)

    return _until(rng, make, _valid)


def _valid_union(geometry: Geometry) -> Geometry:
    """The union of the parts as a valid shapely geometry, back as a mapping."""
    shapely = _shapely()
    parts = [shapely.geometry.Polygon(poly[0], poly[1:]) for poly in rings_of(geometry)]
    union = shapely.union_all([shapely.make_valid(p) for p in parts])
    union = shapely.geometry.MultiPolygon(
        [g for g in getattr(union, "geoms", [union]) if g.geom_type == "Polygon" and not g.is_empty]
    )
    mapping = shapely.geometry.mapping(union)
    return {
        "type": "MultiPolygon",
        "coordinates": [
            [[list(p) for p in ring] for ring in poly] for poly in mapping["coordinates"]
        ],
    }


def _scaled(geometry: Geometry, factor: float, dx: float, dy: float) -> Geometry:
    parts = [
        [[[x * factor + dx, y * factor + dy] for x, y in ring] for ring in poly]
        for poly in rings_of(geometry)
    ]
    return {"type": "MultiPolygon", "coordinates": parts}


def peer_case(kind: str, index: int) -> tuple[Geometry, Geometry]:
    """Valid (OGC) float operands ``(a, b)`` for the shapely/manifold3d comparisons.

    Coordinates are generic floats at a random scale and offset; ``rectangles``,
    ``lattice`` and ``fine_lattice`` map a small integer lattice affinely to floats,
    so the operands still share vertices and (nearly) collinear edges.
    """
    rng = rng_for("peer", kind, index)
    scale = 10 ** rng.uniform(-2, 4)
    origin = (rng.uniform(-5, 5) * scale, rng.uniform(-5, 5) * scale)
    if kind == "star":
        a = _peer_star(rng, origin, scale)
        b = _peer_star(
            rng,
            (origin[0] + rng.uniform(-1, 1) * scale, origin[1] + rng.uniform(-1, 1) * scale),
            scale,
        )
    elif kind == "holes":
        a = _peer_holed(rng, origin, scale)
        c = (origin[0] + rng.uniform(-0.8, 0.8) * scale, origin[1] + rng.uniform(-0.8, 0.8) * scale)
        b = _peer_holed(rng, c, scale) if rng.random() < 0.5 else _peer_star(rng, c, scale)
    elif kind == "multi":
        a, b = _peer_multi(rng, origin, scale), _peer_multi(rng, origin, scale)
    elif kind in ("rectangles", "lattice", "fine_lattice"):
        if kind == "rectangles":
            size = rng.choice((4, 6, 10))
            a0 = _valid_union(_rectangles(rng, size, rng.randint(1, 6)))
            b0 = _valid_union(_rectangles(rng, size, rng.randint(1, 6)))
        else:
            size = 4 if kind == "lattice" else 12
            a0 = _until(
                rng, lambda r: polygon(lattice_ring(r, r.randint(3, 30), 0, 0, size)), _valid
            )
            b0 = _until(
                rng, lambda r: polygon(lattice_ring(r, r.randint(3, 30), 0, 0, size)), _valid
            )
        factor = scale / size * (1 if rng.random() < 0.5 else rng.uniform(0.5, 2))
        a, b = _scaled(a0, factor, *origin), _scaled(b0, factor, *origin)
    elif kind == "on_edges":
        a = _peer_star(rng, origin, scale, 30)

        def make(r: random.Random) -> Geometry:
            pts = _points_on_edges(r, a, r.randint(3, 8))
            for _ in range(r.randint(0, 3)):
                pts.append(
                    [
                        origin[0] + r.uniform(-1.5, 1.5) * scale,
                        origin[1] + r.uniform(-1.5, 1.5) * scale,
                    ]
                )
            unique = list({(p[0], p[1]) for p in pts})
            cx = sum(p[0] for p in unique) / len(unique)
            cy = sum(p[1] for p in unique) / len(unique)
            return polygon(sorted(unique, key=lambda p: math.atan2(p[1] - cy, p[0] - cx)))

        b = _until(rng, make, _valid)
    else:
        raise ValueError(f"unknown kind {kind!r}")
    return reverse_rings(a, rng, 1 / 3), reverse_rings(b, rng, 1 / 3)
