"""Generated polygons and multipolygons, valid and invalid, for the validator's agreement test.

:func:`cases` yields seeded :class:`Case` records (a GeoJSON Polygon or MultiPolygon with
closed rings, and the family that made it). The families cover every rule of
:class:`geom.Problem`'s ``kind`` and the configurations where validators go wrong:

- *shapes*: hand-built templates on a small integer grid, one or more per rule, valid and
  invalid: holes touching their shell or each other at a vertex or inside an edge,
  diamond holes and chains of holes that cut the interior, islands in holes (touching
  them or not), nested holes and shells, polygons that overlap, share an edge or meet at
  a corner, rings that cross, fold back, repeat a vertex or touch their own edge, rings
  with too few points;
- *soup*: random rings of 3 to 6 vertices on a 5 x 5 integer grid, 1 to 3 rings in 1 or
  2 polygons: every kind of exact touch, overlap and crossing, most of them invalid;
- *stars*: random star-shaped (valid) and shuffled (mostly self-crossing) rings;
- *fine_beside_large*: a triangle with coordinates near ``1e6`` and small shapes with
  coordinates near ``0.1`` on its vertex and edges, exactly or one ulp off;
- *nudged*: a shape whose vertex touches another ring exactly, moved one ulp either way.

Each template is placed by one of four maps, chosen at random: the identity, a power of
two scale with an integer offset (exact: every touch stays exact), a rotation about a
random offset (rounded: touches inside edges become near-touches), or a float map per axis
``x -> ox + sx * x`` with ``ox`` up to ``1e6`` and ``sx`` from ``1e-3`` to ``1e3``, which
rounds; since rounding is monotone, equal coordinates stay equal and axis-parallel edges
stay axis-parallel, so touches on them stay exact. The verdict is whatever the final
coordinates say; the agreement test (``tests/test_validity_agreement.py``) compares it with
GEOS.

Run ``python -m tests.validity_cases`` to print how many generated cases geom's verdict
and GEOS's agree on (the figure in ``docs/robustness.md``).

Examples
--------
>>> from tests.validity_cases import cases
>>> generated = list(cases(count=50, seed=1))
>>> len(generated), generated[0].geometry["type"] in ("Polygon", "MultiPolygon")
(50, True)
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

Point = tuple[float, float]
Ring = list[Point]
Polygon = list[Ring]

__all__ = ["COUNT", "GEOS_KINDS", "Case", "cases", "reason_class"]

COUNT = 20_000
"""How many cases the agreement test checks."""

GEOS_KINDS: dict[str, frozenset[str]] = {
    "Self-intersection": frozenset(
        {"self_intersection", "self_touch", "rings_intersect", "overlap", "shared_edge"}
    ),
    "Ring Self-intersection": frozenset({"self_touch", "self_intersection"}),
    "Hole lies outside shell": frozenset({"hole_outside_shell"}),
    "Holes are nested": frozenset({"nested_holes"}),
    "Interior is disconnected": frozenset({"disconnected_interior"}),
    "Nested shells": frozenset({"nested_shells"}),
    "Too few points in geometry component": frozenset({"too_few_points"}),
    "Invalid Coordinate": frozenset({"non_finite"}),
    "Ring is not closed": frozenset({"not_closed"}),
}
"""GEOS's reason class (``shapely.is_valid_reason`` up to the ``[x y]`` location) and the
geom problem kinds that report the same fault. GEOS stops at its first problem and calls
every crossing or overlap of boundaries a "Self-intersection": rings crossing themselves or
each other, polygons overlapping or sharing an edge."""


def reason_class(reason: str) -> str:
    """GEOS's reason without its location: ``"Self-intersection[1 1]"`` -> ``"Self-intersection"``.

    Examples
    --------
    >>> reason_class("Holes are nested[3 3]")
    'Holes are nested'
    """
    return reason.split("[", 1)[0].strip()


@dataclass(frozen=True)
class Case:
    """One generated geometry and the family (and template) that made it."""

    family: str
    geometry: dict[str, Any]


def _square(x: float, y: float, side: float) -> Ring:
    return [(x, y), (x + side, y), (x + side, y + side), (x, y + side)]


def _templates() -> dict[str, Callable[[random.Random], list[Polygon]]]:
    """Hand-built shapes on small integers, each a list of polygons."""
    sq = _square

    def hole_inside(r: random.Random) -> list[Polygon]:
        k = r.randint(1, 3)
        return [[sq(0, 0, 10), *[sq(1 + 3 * i, 1 + r.randint(0, 5), 2)[::-1] for i in range(k)]]]

    return {
        "valid_hole": hole_inside,
        "hole_touches_shell_vertex": lambda r: [[sq(0, 0, 4), [(0, 0), (1, 2), (2, 1)]]],
        "hole_touches_shell_edge": lambda r: [[sq(0, 0, 4), [(2, 0), (1, 1), (3, 1)]]],
        "holes_touch_at_point": lambda r: [
            [sq(0, 0, 4), [(1, 1), (2, 2), (1, 2)], [(2, 2), (3, 3), (3, 2)]]
        ],
        "issue_three_holes": lambda r: [
            [
                sq(0, 0, 4),
                [(1, 1), (1, 2), (2, 1)],
                [(1, 2), (1, 3), (2, 3)],
                [(2, 3), (3, 3), (3, 2)],
            ]
        ],
        "corner_cells": lambda r: [
            [sq(x, y, 1)] for x in range(3) for y in range(3) if (x + y) % 2 == 0
        ],
        "island_in_hole": lambda r: [[sq(0, 0, 10), sq(1, 1, 8)], [sq(2, 2, 6), sq(3, 3, 4)]],
        "island_touches_hole": lambda r: [[sq(0, 0, 10), sq(1, 1, 5)], [[(1, 1), (3, 2), (2, 3)]]],
        "apex_on_edge": lambda r: [[sq(0, 0, 2)], [[(2, 1), (3, 0), (3, 2)]]],
        "holes_chain_open": lambda r: [
            [sq(0, 0, 3), [(1, 0), (2, 1), (1, 1)], [(2, 1), (2, 2), (1, 2)]]
        ],
        "bowtie": lambda r: [[[(0, 0), (2, 2), (2, 0), (0, 2)]]],
        "pinched": lambda r: [[[(0, 0), (2, 0), (1, 1), (2, 2), (0, 2), (1, 1)]]],
        "vertex_on_own_edge": lambda r: [[[(0, 0), (4, 0), (4, 4), (2, 0), (0, 4)]]],
        "spike": lambda r: [[[(0, 0), (2, 0), (3, 0), (2, 0), (2, 2)]]],
        "hole_crosses_shell": lambda r: [[sq(0, 0, 4), [(1, 1), (5, 1), (5, 3)]]],
        "hole_crosses_at_vertex": lambda r: [[sq(0, 0, 4), [(4, 4), (2, 3), (5, 2)]]],
        "hole_outside": lambda r: [[sq(0, 0, 4), sq(5 + r.randint(0, 3), 1, 1)]],
        "hole_outside_touching": lambda r: [[sq(0, 0, 4), [(4, 2), (5, 1), (5, 3)]]],
        "issue_wrong_shell": lambda r: [
            [sq(0, 0, 4)],
            [[(1, 2), (2, 1), (3, 2), (2, 3)], sq(1, 1, 2)[::-1]],
        ],
        "nested_holes": lambda r: [[sq(0, 0, 10), sq(1, 1, 8), sq(3, 3, 4)], [sq(2, 2, 6)]],
        "diamond_hole": lambda r: [[sq(0, 0, 10), [(0, 5), (5, 10), (10, 5), (5, 0)]]],
        "hole_touches_twice": lambda r: [[sq(0, 0, 4), [(0, 2), (2, 3), (4, 2), (2, 1)]]],
        "holes_chain_closed": lambda r: [
            [
                sq(0, 0, 3),
                [(1, 0), (2, 1), (1, 1)],
                [(2, 1), (2, 2), (1, 2)],
                [(1, 2), (1.5, 2.5), (1, 3)],
            ]
        ],
        "nested_shells": lambda r: [[sq(0, 0, 10)], [sq(2 + r.randint(0, 3), 2, 2)]],
        "nested_shell_touching": lambda r: [[sq(0, 0, 10)], [[(0, 0), (3, 1), (1, 3)]]],
        "overlapping": lambda r: [[sq(0, 0, 2)], [sq(1, r.randint(-1, 1), 2)]],
        "overlap_through_corners": lambda r: [
            [sq(0, 0, 2)],
            [[(0, 0), (1.5, 0.5), (2, 2), (-1, 3)]],
        ],
        "shared_edges": lambda r: [[sq(x, 0, 1)] for x in range(r.randint(2, 6))],
        "partly_shared_edge": lambda r: [[sq(0, 0, 2)], [sq(2, 1, 2)]],
        "too_few_points": lambda r: [[[(0, 0), (1, 1), (0, 0)]]],
        "collinear_ring": lambda r: [[[(0, 0), (1, 0), (2, 0)]]],
    }


def _soup(r: random.Random) -> list[Polygon]:
    """1-3 random rings of 3-6 vertices on a 5 x 5 grid, in 1 or 2 polygons."""
    rings = [
        [(r.randint(0, 4), r.randint(0, 4)) for _ in range(r.randint(3, 6))]
        for _ in range(r.randint(1, 3))
    ]
    if len(rings) > 1 and r.random() < 0.4:
        return [[rings[0], *rings[2:]], [rings[1]]]
    return [rings]


def _star(r: random.Random) -> list[Polygon]:
    """A star-shaped ring (simple), or the same vertices shuffled (usually crossing)."""
    n = r.randint(4, 12)
    angles = sorted(r.uniform(0, 2 * math.pi) for _ in range(n))
    ring = [
        (round(10 * math.cos(a) * rad), round(10 * math.sin(a) * rad))
        for a, rad in ((a, r.uniform(0.3, 1.0)) for a in angles)
    ]
    if r.random() < 0.4:
        r.shuffle(ring)
    return [[ring]]


def _fine_beside_large(r: random.Random) -> list[Polygon]:
    """A 1e6 triangle and a 0.1-sized triangle on its vertex or edge, exact or one ulp off."""
    big = [(0.0, 0.0), (1e6, 0.0), (1e6, 1e6)]
    x = r.choice([0.1, 0.3, 0.7, 1.1])
    where = r.choice(["hypotenuse", "bottom", "vertex"])
    off = r.choice([-1, 0, 0, 1])
    if where == "hypotenuse":  # (x, x) is exactly on y = x
        y = x if off == 0 else math.nextafter(x, math.inf if off > 0 else -math.inf)
        small = [(x, y), (x, y + 0.2), (x - 0.3, y + 0.2)]
    elif where == "bottom":
        y = 0.0 if off == 0 else off * 2.0**-60
        small = [(x, y), (x + 0.1, -0.2), (x - 0.1, -0.2)]
    else:
        small = [(0.0, 0.0), (-0.1, 0.1 * (1 + off)), (-0.2, -0.1)]
    return [[big], [small]]


def _nudged(r: random.Random) -> list[Polygon]:
    """A hole whose vertex is exactly on a diagonal shell edge, or one ulp either side."""
    a = r.choice([0.1, 0.25, 1 / 3, 0.6])
    scale = r.choice([1.0, 1e3, 1e6, 1e-6])
    p = a * scale
    off = r.choice([-1, 0, 1])
    q = p if off == 0 else math.nextafter(p, math.inf if off > 0 else -math.inf)
    s = 1.0 * scale
    shell = [(0.0, 0.0), (s, 0.0), (s, s), (0.0, s)]
    # the shell's diagonal would be an edge of a triangle shell: use the triangle
    shell = [(0.0, 0.0), (s, 0.0), (s, s)]
    hole = [(p, q), (p + 0.1 * s * 0.5, q - 0.05 * s), (p + 0.1 * s * 0.5, q - 0.1 * s)]
    return [[shell, hole]]


def _place(r: random.Random, polygons: list[Polygon]) -> list[Polygon]:
    """Move the shape by one of the four maps of the module docs."""
    choice = r.random()
    if choice < 0.3:
        return polygons
    if choice < 0.65:
        k = 2.0 ** r.randint(-30, 30)
        ox, oy = r.randint(-(2**20), 2**20), r.randint(-(2**20), 2**20)

        def exact(p: Point) -> Point:
            return ((p[0] + ox) * k, (p[1] + oy) * k)

        return [[[exact(p) for p in ring] for ring in poly] for poly in polygons]
    ox, oy = r.uniform(-1e6, 1e6), r.uniform(-1e6, 1e6)
    if choice < 0.75:
        # a rotation rounds every vertex off its exact touch: near-touches, either way
        c, s = math.cos(r.uniform(0, 2 * math.pi)), math.sin(r.uniform(0, 2 * math.pi))
        c, s = c / math.hypot(c, s), s / math.hypot(c, s)
        return [
            [[(ox + c * x - s * y, oy + s * x + c * y) for x, y in ring] for ring in poly]
            for poly in polygons
        ]
    sx, sy = 10 ** r.uniform(-3, 3), 10 ** r.uniform(-3, 3)

    def rounding(p: Point) -> Point:
        return (ox + sx * p[0], oy + sy * p[1])

    return [[[rounding(p) for p in ring] for ring in poly] for poly in polygons]


def _geojson(polygons: list[Polygon], r: random.Random) -> dict[str, Any]:
    closed = [[[[x, y] for x, y in [*ring, ring[0]]] for ring in poly] for poly in polygons]
    if len(closed) == 1 and r.random() < 0.7:
        return {"type": "Polygon", "coordinates": closed[0]}
    return {"type": "MultiPolygon", "coordinates": closed}


def cases(count: int = COUNT, seed: int = 15) -> Iterator[Case]:
    """``count`` generated cases from ``seed``: templates (30%), soup (40%), stars (15%),
    fine beside large (7.5%), nudged (7.5%), each placed by a random map.

    Examples
    --------
    >>> [c.family for c in cases(count=3, seed=2)]  # doctest: +SKIP
    ['soup', 'shapes/bowtie', 'stars']
    """
    r = random.Random(seed)
    templates = sorted(_templates().items())
    for i in range(count):
        pick = r.random()
        if pick < 0.3:
            name, make = templates[i % len(templates)]
            family, polygons = f"shapes/{name}", _place(r, make(r))
        elif pick < 0.7:
            family, polygons = "soup", _place(r, _soup(r))
        elif pick < 0.85:
            family, polygons = "stars", _place(r, _star(r))
        elif pick < 0.925:
            family, polygons = "fine_beside_large", _fine_beside_large(r)
        else:
            family, polygons = "nudged", _nudged(r)
        yield Case(family, _geojson(polygons, r))


def main() -> None:
    """Print how many generated cases geom and GEOS agree on, verdict and reason class."""
    from collections import Counter

    import shapely
    import shapely.geometry

    import geom

    total = agree = 0
    reasons: Counter[str] = Counter()
    for case in cases():
        total += 1
        found = geom.validate(case.geometry)
        theirs = shapely.geometry.shape(case.geometry)
        reason = reason_class(shapely.is_valid_reason(theirs))
        reasons[reason] += 1
        kinds = {p.kind for p in found}
        if reason == "Valid Geometry":
            agree += not found
        else:
            agree += bool(kinds & GEOS_KINDS.get(reason, frozenset()))
    print(f"{total} cases, {agree} agree (verdict and reason class)")
    for reason, n in reasons.most_common():
        print(f"  {reason}: {n}")


if __name__ == "__main__":
    main()
