"""Every vertex is a hot pixel also where the noder's sweep settles a pair without
comparing its edges, and spikes narrower than a cell stay spikes whichever operand
holds them.

Coordinates are ``1.5 + k 2^-52``: one float64 step apart, so the grid's cells (the
points that round to a vertex) are the lattice's own unit squares and an edge one step
off a vertex passes through its cell. On such lattices chains of different rings often
end on one vertical line, where the sweep settles them (``noding/settled.rs``).
"""

from __future__ import annotations

import itertools
import json
import random
from fractions import Fraction

import pytest
import shapely

import geom
from benchmarks import checks

STEP = 2.0**-52
BASE = 1.5


def _point(x: int, y: int, base: tuple[float, float] = (BASE, BASE)) -> list[float]:
    return [base[0] + x * STEP, base[1] + y * STEP]


def _polygon(ring: list[list[float]]) -> dict:
    return {"type": "Polygon", "coordinates": [ring + [ring[0]]]}


def _multipolygon(rings: list[list[list[float]]]) -> dict:
    return {"type": "MultiPolygon", "coordinates": [[r + [r[0]]] for r in rings]}


def _geojson(shape: geom.Shape) -> dict:
    return {"type": "MultiPolygon", "coordinates": shape.__geo_interface__["coordinates"]}


def _canonical(shape: dict) -> list:
    """The answer's polygons, each ring started at its least point and the polygons
    sorted: the same coordinates bit for bit, whatever order the parts come in (parts
    an operation leaves untouched come back in their operands' order)."""

    def ring(r: list) -> tuple:
        points = [tuple(p) for p in r[:-1]]
        k = points.index(min(points))
        return tuple(points[k:] + points[:k])

    return sorted((ring(p[0]), tuple(sorted(ring(h) for h in p[1:]))) for p in shape["coordinates"])


def _cross(a: tuple, b: tuple, c: tuple) -> Fraction:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _through_cell(a: tuple, b: tuple, v: tuple) -> bool:
    """Whether segment a-b (exact) has v in its box, not as an end nor on its line (a
    contact, where the answer may run straight on), and passes through v's cell: the
    points that round to v, half a step each way, with the sides that round to it (halves
    go away from zero: the lower side of a positive coordinate, the upper of a negative
    one). So its line has corners of the cell strictly on both sides, or passes through
    a corner the cell holds."""
    if v in (a, b) or _cross(a, b, v) == 0:
        return False
    if not (min(a[0], b[0]) <= v[0] <= max(a[0], b[0])):
        return False
    if not (min(a[1], b[1]) <= v[1] <= max(a[1], b[1])):
        return False
    h = Fraction(STEP) / 2
    sides = {
        (dx, dy): _sign(_cross(a, b, (v[0] + dx, v[1] + dy))) for dx in (-h, h) for dy in (-h, h)
    }
    if {1, -1} <= set(sides.values()):
        return True

    def held(c: Fraction, d: Fraction) -> bool:
        return d < 0 if c > 0 else d > 0

    return any(side == 0 and held(v[0], dx) and held(v[1], dy) for (dx, dy), side in sides.items())


def _sign(v: Fraction) -> int:
    return (v > 0) - (v < 0)


def _exact(p: list[float]) -> tuple[Fraction, Fraction]:
    return Fraction(p[0]), Fraction(p[1])


def _unsnapped(answer: dict, vertices: list[list[float]]) -> list:
    """The answer's edges passing through the cell of an input vertex."""
    points = [_exact(v) for v in vertices]
    missed = []
    for polygon in answer["coordinates"]:
        for ring in polygon:
            for a, b in itertools.pairwise(ring):
                ea, eb = _exact(a), _exact(b)
                missed.extend((a, b, v) for v in points if _through_cell(ea, eb, v))
    return missed


def _crossings(a: list, b: list) -> list[tuple[Fraction, Fraction]]:
    """The points where an edge of ring a crosses an edge of ring b (exact), each inside
    both edges."""
    found = []
    for p, q in itertools.pairwise([*a, a[0]]):
        for u, w in itertools.pairwise([*b, b[0]]):
            p0, q0, u0, w0 = (_exact(x) for x in (p, q, u, w))
            d = (q0[0] - p0[0]) * (w0[1] - u0[1]) - (q0[1] - p0[1]) * (w0[0] - u0[0])
            if d == 0:
                continue
            t = ((u0[0] - p0[0]) * (w0[1] - u0[1]) - (u0[1] - p0[1]) * (w0[0] - u0[0])) / d
            s = ((u0[0] - p0[0]) * (q0[1] - p0[1]) - (u0[1] - p0[1]) * (q0[0] - p0[0])) / d
            if 0 < t < 1 and 0 < s < 1:
                found.append((p0[0] + t * (q0[0] - p0[0]), p0[1] + t * (q0[1] - p0[1])))
    return found


def _halves(x: Fraction) -> bool:
    """Whether x is half-way between lattice lines (every lattice coordinate is an even
    multiple of half a step)."""
    k = x / (Fraction(STEP) / 2)
    return k.denominator == 1 and k % 2 == 1


def _crossing_on_a_cell_side(a: list, b: list) -> bool:
    """Whether an edge of ring a crosses an edge of ring b at a point half-way between
    two lattice lines (a tie: it lies on a cell's side, and rounds to the point whose
    cell holds that side)."""
    return any(_halves(x) or _halves(y) for x, y in _crossings(a, b))


def _crossing_at_a_cell_corner(a: list, b: list) -> bool:
    """Whether an edge of ring a crosses an edge of ring b at the corner of four cells."""
    return any(_halves(x) and _halves(y) for x, y in _crossings(a, b))


def _clear(v: list[tuple[int, int]]) -> bool:
    """Whether each vertex of triangle v is two steps or more from its opposite side (no
    spike narrower than a cell)."""
    return all(
        abs(_cross(v[k], v[(k + 1) % 3], v[(k + 2) % 3]))
        > 2 * ((v[(k + 1) % 3][0] - v[k][0]) ** 2 + (v[(k + 1) % 3][1] - v[k][1]) ** 2) ** 0.5
        for k in range(3)
    )


def _lattice_triangle(rng: random.Random) -> list[list[float]]:
    """A counter-clockwise triangle on the lattice, x on every sixth column (so chains
    end on shared vertical lines), each vertex two steps or more from its opposite side."""
    while True:
        v = [(6 * rng.randrange(5), rng.randrange(-20, 21)) for _ in range(3)]
        area = _cross(*v)
        if area != 0 and _clear(v):
            v = v if area > 0 else v[::-1]
            if rng.randrange(2):
                moved = [(v[0][0], v[0][1] + 1), v[1], v[2]]
                if _cross(*moved) > 0:
                    v = moved
            return [_point(x, y) for x, y in v]


def _tied_triangles(
    rng: random.Random, base: tuple[float, float]
) -> tuple[list[list[float]], list[list[float]]]:
    """Two lattice triangles with an edge of each through one point half-way between
    lattice lines, crossing there: on a cell's side (one coordinate a half) or at the
    corner of four cells (both). Each edge is ``c - u d / 2 .. c + w d / 2`` for the
    doubled crossing ``c``, a direction ``d`` of ``c``'s parity on each axis (so the ends
    are lattice points) and odd ``u, w``: the crossing at ``u / (u + w)`` along it."""
    while True:
        c = (2 * rng.randrange(-8, 8) + 1, 2 * rng.randrange(-8, 8) + rng.randrange(2))
        if rng.randrange(2):
            c = (c[1], c[0])

        def edge(c: tuple[int, int] = c) -> tuple[tuple[int, int], tuple[int, int]]:
            d = (
                2 * rng.randrange(0, 6) + c[0] % 2 or 2,
                2 * rng.randrange(-6, 6) + c[1] % 2,
            )
            u, w = rng.choice((1, 3)), rng.choice((1, 3))
            return (
                ((c[0] - u * d[0]) // 2, (c[1] - u * d[1]) // 2),
                ((c[0] + w * d[0]) // 2, (c[1] + w * d[1]) // 2),
            )

        (p, q), (r, t) = edge(), edge()
        if _cross(p, q, r) * _cross(p, q, t) >= 0:
            continue  # parallel, or not crossing at c
        triangles = []
        for x, y in ((p, q), (r, t)):
            apex = (rng.randrange(-20, 21), rng.randrange(-20, 21))
            v = [x, y, apex]
            area = _cross(*v)
            if area == 0 or not _clear(v):
                break
            triangles.append([_point(i, j, base) for i, j in (v if area > 0 else v[::-1])])
        if len(triangles) == 2:
            return triangles[0], triangles[1]


def test_no_answer_edge_passes_through_a_vertex_cell() -> None:
    """Unions, intersections and differences of lattice triangles: no answer edge passes
    through the cell of an input vertex, every answer is valid by geom's validator and
    shapely, and R = A u B gives union(R, A) = union(R, B) = R bit for bit, also where a
    crossing lies on a cell's side."""
    rng = random.Random(15)
    snapped_vertices = ties = 0
    for _ in range(120):
        a, b = _lattice_triangle(rng), _lattice_triangle(rng)
        vertices = a + b
        case = f"a = {json.dumps(a)}\nb = {json.dumps(b)}"
        for op in (geom.union, geom.intersection, geom.difference):
            answer = op(_polygon(a), _polygon(b))
            assert checks.problems(answer) == [], case
            whole = _geojson(answer)
            assert _unsnapped(whole, vertices) == [], (op.__name__, case)
            # A vertex of one operand on an edge of the answer that came from the
            # other: an edge bent through a cell it passed.
            inputs = {tuple(v) for v in vertices}
            for polygon in whole["coordinates"]:
                for ring in polygon:
                    snapped_vertices += sum(tuple(p) in inputs for p in ring[:-1])
        ties += _crossing_on_a_cell_side(a, b)
        r = _geojson(geom.union(_polygon(a), _polygon(b)))
        for operand in (a, b):
            again = geom.union(r, _polygon(operand))
            assert checks.problems(again) == [], case
            assert _canonical(_geojson(again)) == _canonical(r), case
    assert snapped_vertices > 500
    assert ties > 0


def test_a_crossing_on_a_cell_side_gives_r_back() -> None:
    """R = A u B where an edge of B crosses one of A at the corner of four cells (both
    coordinates half-way between lattice lines): the crossing rounds to the point whose
    cell holds that corner, so both edges pass through its cell, and union(R, B) cuts B's
    edge there again instead of crossing R one step on."""
    a = [_point(0, 9), _point(0, -17), _point(6, -1)]
    b = [_point(0, 6), _point(18, -12), _point(18, 0)]
    assert _crossing_on_a_cell_side(a, b)
    r = _geojson(geom.union(_polygon(a), _polygon(b)))
    for operand in (a, b):
        again = geom.union(r, _polygon(operand))
        assert checks.problems(again) == []
        assert _canonical(_geojson(again)) == _canonical(r)


@pytest.mark.parametrize("base", [(1.5, 1.5), (-1.5, -1.5), (1.5, -1.5)])
def test_crossings_on_cell_sides_give_r_back(base: tuple[float, float]) -> None:
    """Generated pairs of lattice triangles crossing on a cell's side or corner (halves
    round away from zero, so the cells hold their lower sides at positive coordinates
    and their upper ones at negative: both, by the bases): union(R, A) = union(R, B) =
    intersection(R, R) = R bit for bit for R = A u B, no answer of union, intersection
    or difference passes through the cell of an input vertex, and every answer is valid
    by geom's validator and shapely."""
    rng = random.Random(f"cell sides {base}")
    ties = corners = 0
    for _ in range(50):
        a, b = _tied_triangles(rng, base)
        case = f"a = {json.dumps(a)}\nb = {json.dumps(b)}"
        assert _crossing_on_a_cell_side(a, b), case
        ties += 1
        corners += _crossing_at_a_cell_corner(a, b)
        for op in (geom.union, geom.intersection, geom.difference):
            answer = op(_polygon(a), _polygon(b))
            assert checks.problems(answer) == [], (op.__name__, case)
            assert _unsnapped(_geojson(answer), a + b) == [], (op.__name__, case)
        r = _geojson(geom.union(_polygon(a), _polygon(b)))
        for again in (
            geom.union(r, _polygon(a)),
            geom.union(r, _polygon(b)),
            geom.intersection(r, r),
        ):
            assert checks.problems(again) == [], case
            assert _canonical(_geojson(again)) == _canonical(r), case
    assert ties == 50
    assert 10 <= corners <= 40


# Where the spikes start: (1, 1), whose rings convert to the grid exactly, and two
# points finer than the grid's unit (2^-59 beside 1, where those rings reach), whose
# rings' first and third vertices the grid rounds.
SPIKE_BASES = [(1.0, 1.0), (7.1e-5, 2.3e-5), (1.9e-4, 6.1e-5)]


def _spiky_ring(k: int, tilt: float, base: tuple[float, float]) -> list[list[float]]:
    """A ring out along a = base -> a + (1, 0.3 + tilt) and back to the float64 point
    nearest 1/k of the way along it: a spike narrower than a cell (the back edge's end is
    within a step of the way out), closed by a point a unit above a."""
    a = base
    v = (a[0] + 1.0, a[1] + 0.3 + tilt)
    b = (a[0] + (v[0] - a[0]) / k, a[1] + (v[1] - a[1]) / k)
    return [list(a), list(v), list(b), [a[0], a[1] + 1.0]]


def _spikes(base: tuple[float, float]) -> list[list[list[float]]]:
    rings = []
    for k in range(3, 40):
        for tilt in (0.0, 0.011, 0.027):
            ring = _spiky_ring(k, tilt, base)
            a, v, b = (_exact(p) for p in ring[:3])
            # b strictly left of a -> v (inside), less than a step from its line.
            off = _cross(a, v, b)
            length = float(((v[0] - a[0]) ** 2 + (v[1] - a[1]) ** 2) ** 0.5)
            if off > 0 and float(off) / length < STEP and shapely.Polygon(ring).is_valid:
                rings.append(ring)
    return rings


def _folds(ring: list[list[float]]) -> bool:
    """Whether rounding to the grid (unit 2^-59 on both axes, halves away from zero)
    puts the spike's return b on or right of the line a -> v, which it is left of."""
    unit = Fraction(2) ** -59

    def snapped(c: float) -> Fraction:
        q = Fraction(c) / unit
        return (1 if q >= 0 else -1) * ((abs(q) + Fraction(1, 2)) // 1)

    a, v, b = ((snapped(x), snapped(y)) for x, y in ring[:3])
    return _cross(a, v, b) <= 0


@pytest.mark.parametrize("base", SPIKE_BASES)
def test_a_spike_narrower_than_a_cell_stays_whichever_operand_holds_it(
    base: tuple[float, float],
) -> None:
    """union(P, P) and intersection(P, P) are P, and union(R, P) is R for R = P u Q,
    for rings with a spike narrower than a cell (a copy of the spike's edge from its tip
    passes through the cell of the ring's vertex beside it; that cut would fold the
    spike flat), also where the ring's coordinates are finer than the grid and rounding
    them would fold the spike (the grid conversion unfolds it)."""
    rings = _spikes(base)
    assert len(rings) > 30
    folds = sum(map(_folds, rings))
    if base == (1.0, 1.0):
        assert folds == 0
    else:
        assert folds >= 10
    far = _polygon(
        [[base[0], base[1] + 0.5], [base[0] - 0.5, base[1] + 0.9], [base[0] - 0.5, base[1] + 0.1]]
    )
    for ring in rings:
        p = _polygon(ring)
        case = json.dumps(ring)
        alone = _geojson(geom.union(p, {"type": "MultiPolygon", "coordinates": []}))
        assert {tuple(x) for x in alone["coordinates"][0][0]} == {tuple(x) for x in ring}, case
        for again in (geom.union(p, p), geom.intersection(p, p)):
            assert checks.problems(again) == [], case
            assert _canonical(_geojson(again)) == _canonical(alone), case
        r = geom.union(p, far)
        assert checks.problems(r) == [], case
        whole = _geojson(r)
        again = geom.union(whole, p)
        assert checks.problems(again) == [], case
        assert _canonical(_geojson(again)) == _canonical(whole), case


def test_no_answer_edge_passes_through_a_vertex_cell_among_many_rings() -> None:
    """Operands that are each the union of four lattice triangles (many chains ending on
    shared vertical lines, pairs the sweep settles): no answer of union, intersection or
    difference passes through the open cell of an operand's vertex, and every answer is
    valid. On the noder that settled those pairs untested, 15 of these 180 answers did."""
    rng = random.Random(15)
    parts = 0
    for _ in range(60):
        triangles = [_lattice_triangle(rng) for _ in range(8)]
        a = _geojson(geom.union_all([_polygon(t) for t in triangles[:4]]))
        b = _geojson(geom.union_all([_polygon(t) for t in triangles[4:]]))
        vertices = [p for g in (a, b) for poly in g["coordinates"] for r in poly for p in r[:-1]]
        case = f"a = {json.dumps(a)}\nb = {json.dumps(b)}"
        for op in (geom.union, geom.intersection, geom.difference):
            answer = op(a, b)
            assert checks.problems(answer) == [], (op.__name__, case)
            whole = _geojson(answer)
            assert _unsnapped(whole, vertices) == [], (op.__name__, case)
            parts += len(whole["coordinates"])
    assert parts > 100
