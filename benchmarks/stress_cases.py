"""Seeded generators of the numerical stress families, shared by ``tests/test_stress.py``
(bounded sizes) and ``benchmarks/robustness.py`` (larger sizes, against shapely and
manifold3d).

Every family aims at one way floating-point clippers fail: edges that are nearly
collinear, vertices on (or one rounding away from) the other operand's edges, shared
vertices one ulp apart, duplicate and zero-length pieces, point touches, identical and
near-identical operands, coincident edges run both ways, deep nesting, coordinates far
from the origin next to tiny features, many edge-sharing squares, many edges through
one point, huge nearly-collinear circles, and all of it again on tilted planes in 3D.

A case is named by ``(family, index, size)`` alone: all randomness comes from
:func:`tests.common.rng_for`, so ``case("near_collinear", 3, 12)`` is the same input on
every machine. ``size`` scales the case (vertex count, squares per side, wedges); each
family lists the sizes the tests afford and the larger ones of the benchmark.

Coordinates are plain Python floats (any float64 is an exact rational, so the oracle of
``benchmarks/oracle.py`` is exact on every case it can afford, which ``Family.oracle_limit``
says: the largest ``size`` for which the rational sweep is quick).
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from benchmarks.shapes import multipolygon, polygon, rings_of, rng_for

__all__ = [
    "FAMILIES",
    "FAMILIES_2D",
    "Family",
    "StressCase",
    "case",
    "cases",
    "perimeter",
]

Geometry = dict[str, Any]
Ring = list[list[float]]


@dataclass(frozen=True)
class StressCase:
    """Operands of one stress case, with what they exercise.

    ``pieces``, when given, are operands whose :func:`geom.union_all` must equal
    ``union(a, b)`` (the checkerboard's squares one by one). ``dimension`` 3 cases
    lie on ``normal``'s plane through ``point``.
    """

    family: str
    index: int
    size: int
    label: str
    a: Geometry
    b: Geometry
    fill_rule: str | None = None
    pieces: tuple[Geometry, ...] = ()
    dimension: int = 2
    normal: tuple[float, float, float] | None = None
    point: tuple[float, float, float] | None = None

    @property
    def id(self) -> str:
        return f"{self.family}-{self.index}-n{self.size}"


@dataclass(frozen=True)
class Family:
    """A generator and the sizes it is run at."""

    make: Callable[[random.Random, int, int], StressCase]
    test_sizes: tuple[int, ...]
    bench_sizes: tuple[int, ...]
    oracle_limit: int
    description: str = ""
    count: int = field(default=4)  # cases per size in the tests


# ------------------------------------------------------------------ helpers


def _star(rng: random.Random, n: int, cx: float, cy: float, r_min: float, r_max: float) -> Ring:
    """Counter-clockwise star-shaped ring of ``n`` vertices at evenly jittered angles
    (gaps below pi, so it is simple), generic float coordinates."""
    step = 2 * math.pi / n
    pts = []
    for i in range(n):
        angle = (i + rng.uniform(0.05, 0.95)) * step
        radius = rng.uniform(r_min, r_max)
        pts.append([cx + radius * math.cos(angle), cy + radius * math.sin(angle)])
    return pts


def _rotate(ring: Ring, angle: float, cx: float, cy: float) -> Ring:
    c, s = math.cos(angle), math.sin(angle)
    return [[cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy)] for x, y in ring]


def _ulps(value: float, k: int) -> float:
    """``value`` moved by ``k`` ulps (negative: downwards)."""
    direction = math.inf if k > 0 else -math.inf
    for _ in range(abs(k)):
        value = math.nextafter(value, direction)
    return value


def perimeter(geometry: Geometry) -> float:
    """Total length of every ring of a Polygon/MultiPolygon mapping (2D or 3D)."""
    total = 0.0
    for poly in rings_of(geometry):
        for ring in poly:
            if len(ring) > 1:
                pts = np.asarray(ring, dtype=np.float64)
                total += float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())
                total += float(np.linalg.norm(pts[0] - pts[-1]))
    return total


# ------------------------------------------------------------------ families


def _near_collinear(rng: random.Random, index: int, size: int) -> StressCase:
    """A star and the same star rotated by 1e-6 .. 1e-15 rad about one of its vertices:
    every edge of B is nearly collinear with its twin in A, and the pivot's two edges
    nearly coincide."""
    exponent = 6 + index % 10
    angle = 10.0**-exponent * rng.choice((1, -1))
    a = _star(rng, max(size, 3), rng.uniform(-1, 1), rng.uniform(-1, 1), 0.5, 1.0)
    px, py = a[rng.randrange(len(a))]
    b = _rotate(a, angle, px, py)
    return StressCase(
        "near_collinear", index, size, f"rotation {angle:.0e} rad", polygon(a), polygon(b)
    )


def _vertex_on_edge(rng: random.Random, index: int, size: int) -> StressCase:
    """B's vertices at float points of A's edges (each one rounding away from the exact
    edge), A's vertices too, plus a few free ones."""
    a = _star(rng, max(size, 3), 0.0, 0.0, 0.6, 1.0)
    pts = []
    for i in rng.sample(range(len(a)), min(len(a), rng.randint(3, 6))):
        (x0, y0), (x1, y1) = a[i], a[(i + 1) % len(a)]
        t = rng.random() if index % 2 else rng.choice((0.0, 0.5, 0.25))
        pts.append([x0 + t * (x1 - x0), y0 + t * (y1 - y0)])
    for _ in range(rng.randint(1, 3)):
        pts.append([rng.uniform(-1.3, 1.3), rng.uniform(-1.3, 1.3)])
    cx = sum(p[0] for p in pts) / len(pts)
    cy = sum(p[1] for p in pts) / len(pts)
    b = sorted(pts, key=lambda p: math.atan2(p[1] - cy, p[0] - cx))
    return StressCase(
        "vertex_on_edge", index, size, "float points on edges", polygon(a), polygon(b)
    )


def _ulp_vertices(rng: random.Random, index: int, size: int) -> StressCase:
    """A and B share vertices, and B's copies are moved by one ulp in x, y or both."""
    a = _star(rng, max(size, 3), rng.uniform(-10, 10), rng.uniform(-10, 10), 2.0, 5.0)
    b = _star(rng, max(size, 3), a[0][0] + rng.uniform(-3, 3), a[0][1], 2.0, 5.0)
    # Splice some of A's vertices into B at their angular place, nudged by one ulp.
    cx = sum(p[0] for p in b) / len(b)
    cy = sum(p[1] for p in b) / len(b)
    for x, y in rng.sample(a, min(len(a), 4)):
        kx, ky = rng.choice(((1, 0), (0, 1), (-1, 1), (1, -1), (-1, 0)))
        b.append([_ulps(x, kx), _ulps(y, ky)])
    b.sort(key=lambda p: math.atan2(p[1] - cy, p[0] - cx))
    return StressCase(
        "ulp_vertices", index, size, "shared vertices 1 ulp apart", polygon(a), polygon(b)
    )


def _duplicates(rng: random.Random, index: int, size: int) -> StressCase:
    """Consecutive duplicate vertices (2-4 copies), a closing point repeated, and a
    vertex revisited later in the ring (a point touch of the ring with itself)."""
    base = _star(rng, max(size, 4), 0.0, 0.0, 0.5, 1.0)
    ring: Ring = []
    for p in base:
        ring.extend([list(p)] * (1 if rng.random() < 0.5 else rng.randint(2, 4)))
    ring.extend([list(base[0])] * rng.randint(1, 3))
    other = _star(rng, max(size, 4), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.4, 0.9)
    dup: Ring = []
    for p in other:
        dup.extend([list(p)] * rng.randint(1, 3))
    return StressCase("duplicates", index, size, "repeated vertices", polygon(ring), polygon(dup))


def _spikes(rng: random.Random, index: int, size: int) -> StressCase:
    """Zero-length edges and zero-area spikes: out-and-back excursions from vertices,
    outward, inward and along an edge."""
    base = _star(rng, max(size, 4), 0.0, 0.0, 0.5, 1.0)
    ring: Ring = []
    for i, p in enumerate(base):
        ring.append(list(p))
        roll = rng.random()
        if roll < 0.3:  # spike out (or in) and back
            f = rng.choice((1.6, 0.3, -0.2))
            ring.extend([[p[0] * f, p[1] * f], list(p)])
        elif roll < 0.45:  # back along the next edge: a collinear fold
            q = base[(i + 1) % len(base)]
            ring.extend([[p[0] + 0.5 * (q[0] - p[0]), p[1] + 0.5 * (q[1] - p[1])], list(p)])
        elif roll < 0.6:
            ring.append(list(p))  # zero-length edge
    b = _star(rng, max(size, 4), rng.uniform(-0.6, 0.6), 0.0, 0.3, 0.8)
    spiky_b: Ring = []
    for p in b:
        spiky_b.append(p)
        if rng.random() < 0.3:
            spiky_b.extend([[p[0] * 1.8, p[1] * 1.8], list(p)])
    return StressCase(
        "spikes", index, size, "spikes and zero-length edges", polygon(ring), polygon(spiky_b)
    )


def _self_touching(rng: random.Random, index: int, size: int) -> StressCase:
    """A shell that touches itself at a point (an inverted hole), and a polygon whose
    holes touch its shell and each other at points."""
    n = max(size, 4)
    outer = _star(rng, n, 0.0, 0.0, 3.0, 4.0)
    # inverted hole: leave the shell at vertex k, go round an inner loop, come back to it
    k = rng.randrange(n)
    px, py = outer[k]
    loop = [[px * f, py * f] for f in (0.5,)] + [
        [px * 0.3 + rng.uniform(-0.5, 0.5), py * 0.3 + rng.uniform(-0.5, 0.5)]
    ]
    if (loop[0][0] - px) * (loop[1][1] - py) - (loop[0][1] - py) * (loop[1][0] - px) > 0:
        loop.reverse()  # clockwise pocket, so the inside stays on the left
    inverted = outer[: k + 1] + loop + [[px, py]] + outer[k + 1 :]
    # holes touching the shell (at a shell vertex) and each other (at a shared vertex)
    square = [[-2.0, -2.0], [2.0, -2.0], [2.0, 2.0], [-2.0, 2.0]]
    apex = [rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)]
    hole1 = [[-2.0, -2.0], apex, [-2.0, 0.5]][::-1]
    hole2 = [apex, [2.0, 2.0], [0.5, 2.0]][::-1]
    touching = polygon(square, hole1, hole2)
    a, b = polygon(inverted), touching
    if index % 2:
        a, b = b, a
    return StressCase("self_touching", index, size, "point touches", a, b)


def _holed(rng: random.Random, n: int, scale: float = 1.0) -> Geometry:
    shell = _star(rng, n, 0.0, 0.0, 0.8 * scale, scale)
    hole = _star(
        rng, max(3, n // 2), rng.uniform(-0.1, 0.1) * scale, 0.0, 0.2 * scale, 0.5 * scale
    )[::-1]
    return polygon(shell, hole)


def _identical(rng: random.Random, index: int, size: int) -> StressCase:
    """op(A, A) for a polygon with a hole (its copy a separate but equal object)."""
    a = _holed(rng, max(size, 3))
    b = {"type": a["type"], "coordinates": [[list(p) for p in r] for r in a["coordinates"]]}
    return StressCase("identical", index, size, "A op A", a, b)


def _ulp_shift(rng: random.Random, index: int, size: int) -> StressCase:
    """A against itself with every coordinate moved by 1-4 ulps (in x, y or both)."""
    k = 1 + index % 4
    kx, ky = rng.choice(((k, 0), (0, k), (k, k), (-k, k)))
    a = _holed(rng, max(size, 3), scale=rng.choice((1.0, 1e3, 3e-4)))
    b = {
        "type": "Polygon",
        "coordinates": [[[_ulps(x, kx), _ulps(y, ky)] for x, y in r] for r in a["coordinates"]],
    }
    return StressCase("ulp_shift", index, size, f"shift ({kx}, {ky}) ulps", a, b)


def _opposite_edges(rng: random.Random, index: int, size: int) -> StressCase:
    """A star cut in two along a path through its centre: A and B share that path's
    edges, each running them the other way; with polygon structure B's winding is
    sometimes reversed too."""
    n = max(size, 4)
    cx, cy = rng.uniform(-1, 1), rng.uniform(-1, 1)
    star = _star(rng, n, cx, cy, 0.6, 1.0)
    # star-shaped about (cx, cy): the segments from it to the vertices lie inside
    i, j = sorted(rng.sample(range(n), 2))
    centre = [cx, cy]
    a = star[i : j + 1] + [centre]
    b = star[j:] + star[: i + 1] + [centre]
    if rng.random() < 0.5:
        b = b[::-1]
    return StressCase(
        "opposite_edges", index, size, "shared edges, opposite directions", polygon(a), polygon(b)
    )


def _nested(rng: random.Random, index: int, size: int) -> StressCase:
    """Shell, hole, shell in the hole, hole in that, ... as a MultiPolygon, against the
    same nesting slightly moved (or against a plain shape straddling the levels).

    All rings of one nesting share their vertex angles, with radii decreasing level by
    level, so each lies strictly inside the one before (two star-shaped rings on the
    same rays nest when every vertex of the inner one is nearer the centre)."""
    levels = 2 + index % 3
    n = max(size, 4)
    radii = [1.0 - 0.9 * k / (2 * levels) for k in range(2 * levels)]

    def nest(dx: float, dy: float, turn: float) -> Geometry:
        step = 2 * math.pi / n
        angles = [(i + rng.uniform(0.05, 0.95)) * step + turn for i in range(n)]
        parts = []
        for level in range(levels):
            rings = []
            for r in (radii[2 * level], radii[2 * level + 1]):
                # one radius per vertex, on its ray: the ring stays star-shaped
                scaled = [(t, rng.uniform(0.97, 1.0) * r) for t in angles]
                rings.append([[dx + q * math.cos(t), dy + q * math.sin(t)] for t, q in scaled])
            parts.append(polygon(rings[0], rings[1][::-1]))
        return multipolygon(*parts)

    a = nest(0.0, 0.0, 0.0)
    if index % 2:
        b = nest(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.1, 0.1))
    else:
        b = polygon(_star(rng, n, 0.3, 0.0, 0.2, 0.9))
    return StressCase("nested", index, size, f"{levels} levels", a, b)


def _huge_offset(rng: random.Random, index: int, size: int) -> StressCase:
    """Coordinates 1e6 .. 1e15 from the origin next to features of 1e-12 of the extent.

    Even index: two stars of extent 1 around an offset O = 10^k (their coordinates are
    float64 at that magnitude, so a handful of ulps across). Odd index: a shape of
    extent E = 10^k spanning [0, E], with islands and notches of 1e-12 E near the
    origin, where float64 still resolves them."""
    k = 6 + (index // 2) % 10
    offset = 10.0**k
    n = max(size, 4)
    if index % 2 == 0:
        a = _star(rng, n, offset, offset * 0.5, 0.5, 1.0)
        b = _star(rng, n, offset + 0.3, offset * 0.5 + 0.2, 0.5, 1.0)
        return StressCase("huge_offset", index, size, f"offset 1e{k}", polygon(a), polygon(b))
    extent = offset
    tiny = 1e-12 * extent
    big = _star(rng, n, 0.5 * extent, 0.5 * extent, 0.3 * extent, 0.5 * extent)
    island = [[-3 * tiny, -3 * tiny], [-tiny, -3 * tiny], [-tiny, -tiny], [-3 * tiny, -tiny]]
    sliver = [[-2 * tiny, -2.5 * tiny], [-0.5 * tiny, -2 * tiny], [-2 * tiny, -1.5 * tiny]]
    other = _star(rng, n, 0.45 * extent, 0.55 * extent, 0.3 * extent, 0.5 * extent)
    a = multipolygon(polygon(big), polygon(island))
    b = multipolygon(polygon(other), polygon(sliver))
    return StressCase("huge_offset", index, size, f"extent 1e{k}, features 1e-12 of it", a, b)


def _checkerboard(rng: random.Random, index: int, size: int) -> StressCase:
    """``size`` x ``size`` unit squares sharing edges, every corner of every square
    moved independently by 0 or 1 ulp: A the black squares, B the white ones, and the
    squares one by one as ``pieces`` (their union_all must equal A union B)."""
    n = max(size, 2)
    origin = rng.choice((0.0, 1.0, 1000.0))
    black: list[Geometry] = []
    white: list[Geometry] = []
    for i in range(n):
        for j in range(n):
            corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]
            ring = [
                [
                    _ulps(origin + x, rng.choice((-1, 0, 1))),
                    _ulps(origin + y, rng.choice((-1, 0, 1))),
                ]
                for x, y in corners
            ]
            (black if (i + j) % 2 == 0 else white).append(polygon(ring))
    return StressCase(
        "checkerboard",
        index,
        size,
        f"{n}x{n} squares, 1-ulp jitter",
        multipolygon(*black),
        multipolygon(*white),
        pieces=(*black, *white),
    )


def _fan(rng: random.Random, index: int, size: int) -> StressCase:
    """``size`` thin wedges around one apex: A the even ones, B the odd ones (edges
    through one point, shared in opposite directions), or B the whole fan turned by a
    tiny angle."""
    n = max(size, 4)
    if n % 2:
        n += 1
    cx, cy = rng.uniform(-1, 1), rng.uniform(-1, 1)
    rim = [
        [cx + math.cos(2 * math.pi * t / n), cy + math.sin(2 * math.pi * t / n)] for t in range(n)
    ]
    wedges = [[[cx, cy], rim[t], rim[(t + 1) % n]] for t in range(n)]
    a = multipolygon(*(polygon(w) for w in wedges[0::2]))
    if index % 2 == 0:
        b = multipolygon(*(polygon(w) for w in wedges[1::2]))
        label = f"{n} wedges, even against odd"
    else:
        angle = 10.0 ** -rng.randint(7, 14)
        b = multipolygon(*(polygon(_rotate(w, angle, cx, cy)) for w in wedges[0::2]))
        label = f"{n // 2} wedges against themselves turned {angle:.0e}"
    return StressCase("fan", index, size, label, a, b)


def _circle(rng: random.Random, index: int, size: int) -> StressCase:
    """Circles of ``size`` vertices (consecutive edges nearly collinear): against the
    same circle turned by half a step, scaled by 1 + 1e-12, or moved by 1e-9."""
    n = max(size, 8)
    r = rng.choice((1.0, 1e4))
    cx, cy = rng.uniform(-1, 1) * r, rng.uniform(-1, 1) * r

    def ring(phase: float, radius: float, dx: float = 0.0) -> Ring:
        t = np.linspace(0.0, 2 * np.pi, n, endpoint=False) + phase
        xy = np.column_stack([cx + dx + radius * np.cos(t), cy + radius * np.sin(t)])
        return xy.tolist()  # type: ignore[no-any-return]

    variant = index % 3
    a = ring(0.0, r)
    if variant == 0:
        b, label = ring(math.pi / n, r), "turned half a step"
    elif variant == 1:
        b, label = ring(0.0, r * (1 + 1e-12)), "scaled by 1 + 1e-12"
    else:
        b, label = ring(0.0, r, dx=1e-9 * r), "moved by 1e-9 of the radius"
    return StressCase("circle", index, size, f"{n} vertices, {label}", polygon(a), polygon(b))


def _tilted(rng: random.Random, index: int, size: int) -> StressCase:
    """A case of another family lifted onto a tilted plane in 3D (coplanar, rounded to
    float64 on the way: the kernel sees the projection of the rounded points). ``size``
    at most 8 picks the base family's smallest test size, else its smallest benchmark
    size."""
    from geom.plane import Frame

    base_family = FAMILIES_2D[index % len(FAMILIES_2D)]
    sizes = FAMILIES[base_family]
    # the base case at the family's smallest test size (so the oracle affords it), or
    # at its smallest benchmark size for a benchmark-sized 3D case
    base_size = sizes.test_sizes[0] if size <= 8 else sizes.bench_sizes[0]
    base = case(base_family, index // len(FAMILIES_2D), base_size)
    normal = (rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.2, 1))
    point = (rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5))
    frame = Frame.from_plane(normal, point)

    def lift(g: Geometry) -> Geometry:
        parts = [
            [
                frame.lift(np.asarray(ring, dtype=np.float64).reshape(-1, 2)).tolist()
                for ring in poly
            ]
            for poly in rings_of(g)
        ]
        return {"type": "MultiPolygon", "coordinates": parts}

    return StressCase(
        "tilted_3d",
        index,
        size,
        f"{base_family} ({base.label}) on a tilted plane",
        lift(base.a),
        lift(base.b),
        dimension=3,
        normal=normal,
        point=point,
    )


FAMILIES: dict[str, Family] = {
    "near_collinear": Family(
        _near_collinear,
        (5, 12),
        (200, 2000),
        64,
        "B = A rotated by 1e-6 .. 1e-15 rad about a vertex",
        count=10,
    ),
    "vertex_on_edge": Family(
        _vertex_on_edge,
        (6, 16),
        (200, 2000),
        64,
        "B's vertices at float points of A's edges",
        count=6,
    ),
    "ulp_vertices": Family(_ulp_vertices, (6, 16), (200, 2000), 64, "shared vertices 1 ulp apart"),
    "duplicates": Family(
        _duplicates, (6, 16), (200, 2000), 64, "consecutive and repeated duplicate vertices"
    ),
    "spikes": Family(_spikes, (6, 16), (200, 2000), 64, "zero-length edges and zero-area spikes"),
    "self_touching": Family(
        _self_touching,
        (6, 16),
        (200, 2000),
        64,
        "self-touching rings, holes touching the shell at a point",
    ),
    "identical": Family(_identical, (6, 16), (200, 2000), 64, "op(A, A)"),
    "ulp_shift": Family(
        _ulp_shift, (6, 16), (200, 2000), 64, "A against A with coordinates moved 1-4 ulps"
    ),
    "opposite_edges": Family(
        _opposite_edges, (6, 16), (200, 2000), 64, "coincident edges in opposite directions"
    ),
    "nested": Family(
        _nested, (4, 12), (100, 1000), 4, "shell in a hole in a shell, 2-4 levels", count=3
    ),
    "huge_offset": Family(
        _huge_offset,
        (6, 12),
        (200, 2000),
        64,
        "offsets 1e6 .. 1e15 and features of 1e-12 of the extent",
        count=10,
    ),
    "checkerboard": Family(
        _checkerboard,
        (4, 12),
        (40, 100),
        6,
        "n x n edge-sharing squares with 1-ulp jitter",
        count=2,
    ),
    "fan": Family(_fan, (16, 400), (1000, 3000), 40, "many edges through one point", count=2),
    "circle": Family(
        _circle,
        (32, 5000),
        (20000, 100000),
        32,
        "many-vertex circles, nearly collinear consecutive edges",
        count=3,
    ),
}
FAMILIES_2D = tuple(FAMILIES)
FAMILIES["tilted_3d"] = Family(
    _tilted, (8,), (200,), 8, "the 2D families on tilted planes in 3D", count=len(FAMILIES_2D)
)


def case(family: str, index: int, size: int) -> StressCase:
    """Case ``index`` of ``family`` at ``size`` (reproducible from these three)."""
    rng = rng_for("stress", family, index, size)
    return FAMILIES[family].make(rng, index, size)


def cases(family: str, size: int, count: int | None = None) -> list[StressCase]:
    """The first ``count`` cases of ``family`` at ``size`` (default: the family's)."""
    return [
        case(family, i, size) for i in range(FAMILIES[family].count if count is None else count)
    ]
