"""Seeded families of inputs whose rings touch at points, where assembly has to choose.

Ring assembly (``crates/geom-kernel/src/assemble.rs``) splits traced cycles at pinch
points and puts every hole under the shell that contains it. Areas cannot see a hole
under the wrong shell (a signed sum of ring areas is the same either way), so these
families make the choice hard and the tests judge structure: validity by geom and by
shapely, and the area of ``result xor truth`` by the exact oracle.

The families and what each exercises are in :data:`FAMILIES`.

All coordinates are lattice points mapped by ``x * scale + offset`` with ``scale = m
2^e`` (``m`` a small odd integer) and the offset a multiple of ``2^e``: every coordinate
is an exact float64 and the map is exact, so touching and collinear points stay exactly
so at any offset and scale. Inputs are valid (each piece is kept only if shapely still
says so), because the point here is what the kernel does with valid operands.

``python -m benchmarks.touching_cases --report`` prints the table of ``docs/robustness.md``
(*Validity*; ``--write docs/robustness.md`` rewrites that section): per family, the
outputs, the invalid ones (geom, shapely), those with a hole whose box lies inside two or
more shells' boxes, and the mutants that move such a hole.
"""

from __future__ import annotations

import argparse
import random
import sys
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import shapely

from benchmarks.shapes import rng_for

__all__ = [
    "FAMILIES",
    "Family",
    "Mutant",
    "TouchingCase",
    "as_mapping",
    "candidate_shells",
    "case",
    "cases",
    "keep_section",
    "multi_candidate_holes",
    "mutants",
    "write_section",
]

Geometry = dict[str, Any]
LatticeRing = list[tuple[int, int]]
LatticePolygon = list[LatticeRing]


@dataclass(frozen=True)
class TouchingCase:
    """Operands of one case, as GeoJSON MultiPolygons of exact float coordinates."""

    family: str
    index: int
    size: int
    a: Geometry
    b: Geometry

    @property
    def id(self) -> str:
        return f"{self.family}-{self.index}-n{self.size}"


# ------------------------------------------------------------------ lattice pieces


def _triangles(x: int, y: int) -> list[LatticeRing]:
    """The four half-cell triangles of the unit cell at ``(x, y)`` (two per diagonal)."""
    return [
        [(x, y), (x + 1, y), (x + 1, y + 1)],
        [(x, y), (x + 1, y + 1), (x, y + 1)],
        [(x, y), (x + 1, y), (x, y + 1)],
        [(x + 1, y), (x + 1, y + 1), (x, y + 1)],
    ]


def _diamond(x: int, y: int, r: int = 1) -> LatticeRing:
    return [(x + r, y), (x + 2 * r, y + r), (x + r, y + 2 * r), (x, y + r)]


def _box(x0: int, y0: int, x1: int, y1: int) -> LatticeRing:
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def _random_piece(rng: random.Random, lo: int, hi: int) -> LatticeRing:
    """A lattice triangle, diamond or rectangle with corners in ``[lo, hi]``."""
    kind = rng.random()
    if kind < 0.5:
        return rng.choice(_triangles(rng.randrange(lo, hi), rng.randrange(lo, hi)))
    if kind < 0.75 and hi - lo >= 2:
        return _diamond(rng.randrange(lo, hi - 1), rng.randrange(lo, hi - 1))
    x0, y0 = rng.randrange(lo, hi), rng.randrange(lo, hi)
    return _box(x0, y0, rng.randint(x0 + 1, hi), rng.randint(y0 + 1, hi))


def _valid(polygons: Sequence[LatticePolygon]) -> bool:
    shape = shapely.MultiPolygon([shapely.Polygon(p[0], p[1:]) for p in polygons])
    return bool(shapely.is_valid(shape))


def _add_holes(polygon: LatticePolygon, rings: Iterator[LatticeRing] | list[LatticeRing]) -> None:
    """Append each ring as a hole of ``polygon`` while the polygon stays valid."""
    for ring in rings:
        polygon.append(ring)
        if not _valid([polygon]):
            polygon.pop()


def _add_parts(polygons: list[LatticePolygon], parts: Sequence[LatticePolygon]) -> None:
    """Append each polygon while the multipolygon stays valid."""
    for part in parts:
        polygons.append(part)
        if not _valid(polygons):
            polygons.pop()


def _cutters(rng: random.Random, lo: int, hi: int, count: int) -> list[LatticePolygon]:
    parts: list[LatticePolygon] = []
    _add_parts(parts, [[_random_piece(rng, lo, hi)] for _ in range(count)])
    return parts


# ------------------------------------------------------------------ families


def _pinched_holes(rng: random.Random, size: int) -> tuple[list[LatticePolygon], ...]:
    n = size + 3
    shell: LatticePolygon = [_box(0, 0, n, n)]
    _add_holes(shell, (_random_piece(rng, 0, n) for _ in range(3 * n * n)))
    b = _cutters(rng, 0, n, 2 * n)
    return [shell], b


def _hole_chains(rng: random.Random, size: int) -> tuple[list[LatticePolygon], ...]:
    step = rng.choice((2, 3))
    n = step * size + 2
    shell: LatticePolygon = [_box(0, 0, n, n)]
    b: list[LatticePolygon] = []
    holes: list[LatticeRing] = []
    pieces: list[LatticePolygon] = []
    for i in range(size):
        for j in range(size):
            x, y = 1 + step * i, 1 + step * j
            corners = [
                [(x, y), (x + 1, y), (x, y + 1)],
                [(x + 1, y), (x + 2, y), (x + 2, y + 1)],
                [(x + 2, y + 1), (x + 2, y + 2), (x + 1, y + 2)],
                [(x, y + 1), (x + 1, y + 2), (x, y + 2)],
            ]
            for corner in corners:
                r = rng.random()
                if r < 0.55:
                    holes.append(corner)
                elif r < 0.9:
                    pieces.append([corner])
            if rng.random() < 0.2:
                pieces.append([_diamond(x, y)])
    _add_holes(shell, holes)
    _add_parts(b, pieces)
    return [shell], b


def _shells_touching_holes(rng: random.Random, size: int) -> tuple[list[LatticePolygon], ...]:
    n = 3 * size + 1
    shell: LatticePolygon = [_box(0, 0, n, n)]
    holes = []
    for i in range(size):
        for j in range(size):
            if rng.random() < 0.7:
                x, y = 1 + 3 * i, 1 + 3 * j
                holes.append(_box(x, y, x + 2, y + 2))
    _add_holes(shell, holes)
    inside: list[LatticePolygon] = []
    for hole in shell[1:]:
        x, y = hole[0]
        options = [
            [_diamond(x, y)],
            *([t] for t in _triangles(x + rng.randrange(2), y + rng.randrange(2))),
        ]
        inside.append(rng.choice(options))
        if rng.random() < 0.3:
            inside.append([_box(x + 2, y + 2, x + 3, y + 3)])  # touches two holes' corners
    b: list[LatticePolygon] = []
    _add_parts(b, inside + _cutters(rng, -1, n + 1, size))
    return [shell], b


def _checkerboard(rng: random.Random, size: int) -> tuple[list[LatticePolygon], ...]:
    n = size + 2
    a = [
        [_box(i, j, i + 1, j + 1)]
        for i in range(n)
        for j in range(n)
        if (i + j) % 2 == 0 and rng.random() < 0.85
    ]
    frame: LatticePolygon = [_box(-1, -1, n + 1, n + 1)]
    _add_holes(
        frame,
        [
            _box(i, j, i + 1, j + 1)
            for i in range(n)
            for j in range(n)
            if (i + j) % 2 == 1 and rng.random() < 0.4
        ],
    )
    b = [frame]
    if rng.random() < 0.5:  # shift B by one cell: its holes meet A's cells
        b = [[[(x + 1, y) for x, y in ring] for ring in poly] for poly in b]
    return a, b


def _c_shape(x: int, y: int, turn: int) -> LatticePolygon:
    """A C of side 16 (arms 4 wide, an 8-high bay) with a hole in its back, turned by
    ``turn`` quarter turns about its centre, and an island with a hole in its bay."""
    outer = [(0, 0), (16, 0), (16, 4), (4, 4), (4, 12), (16, 12), (16, 16), (0, 16)]
    hole = [(1, 6), (1, 10), (3, 10), (3, 6)]

    def place(ring: LatticeRing) -> LatticeRing:
        out = []
        for px, py in ring:
            for _ in range(turn % 4):
                px, py = 16 - py, px
            out.append((x + px, y + py))
        return out

    return [place(outer), place(hole)]


def _interlocking(rng: random.Random, size: int) -> tuple[list[LatticePolygon], ...]:
    a: list[LatticePolygon] = []
    parts: list[LatticePolygon] = []
    for i in range(size):
        for j in range(size):
            x, y, turn = 14 * i, 14 * j, rng.randrange(4)
            parts.append(_c_shape(x, y, turn))
            # The bay is the C's box minus its arms: an island (with a hole) sits there.
            island = [_box(x + 6, y + 6, x + 11, y + 10), _box(x + 7, y + 7, x + 9, y + 9)]
            parts.append(island)
            # An L whose arm reaches into the neighbour's box.
            lx, ly = x + rng.randrange(0, 3), y + 16
            parts.append(
                [
                    [
                        (lx, ly),
                        (lx + 10, ly),
                        (lx + 10, ly + 3),
                        (lx + 3, ly + 3),
                        (lx + 3, ly + 9),
                        (lx, ly + 9),
                    ],
                    _box(lx + 1, ly + 1, lx + 2, ly + 2),
                ]
            )
    _add_parts(a, parts)
    n = 14 * size + 16
    b = _cutters(rng, -2, n + 2, 3 * size)
    return a, b


def _islands_in_hole(rng: random.Random, size: int) -> tuple[list[LatticePolygon], ...]:
    n = 6 * size + 2
    a: list[LatticePolygon] = [[_box(0, 0, n, n), _box(1, 1, n - 1, n - 1)]]
    islands: list[LatticePolygon] = []
    for i in range(size):
        for j in range(size):
            x, y = 1 + 6 * i + rng.randrange(2), 1 + 6 * j + rng.randrange(2)
            side = rng.choice((4, 5, 6))
            island = [
                _box(x, y, x + side, y + side),
                _box(x + 1, y + 1, x + side - 1, y + side - 1),
            ]
            islands.append(island)
            if side >= 5:  # an island in the island's hole, with a hole of its own
                islands.append(
                    [
                        _box(x + 1, y + 1, x + side - 1, y + side - 1),
                        _diamond(x + 1, y + 1, (side - 2) // 2),
                    ]
                )
    _add_parts(a, islands)
    b = _cutters(rng, 0, n, 2 * size)
    return a, b


Maker = Callable[[random.Random, int], tuple[list[LatticePolygon], ...]]


@dataclass(frozen=True)
class Family:
    """A generator, the sizes the tests run it at, and what it exercises."""

    make: Maker
    sizes: tuple[int, ...]
    description: str


FAMILIES: dict[str, Family] = {
    "pinched_holes": Family(
        _pinched_holes,
        (3, 5),
        "a square with lattice triangle, diamond and box holes touching each other and "
        "the shell at points; the other operand's pieces fill some gaps",
    ),
    "hole_chains": Family(
        _hole_chains,
        (2, 4),
        "rings of four corner triangles around a diamond, some holes of A, some pieces of "
        "B: differences and xors close chains of holes around islands (issue 15's case)",
    ),
    "shells_touching_holes": Family(
        _shells_touching_holes,
        (2, 3),
        "holes of A holding shapes of B that touch the hole's boundary at vertices",
    ),
    "checkerboard": Family(
        _checkerboard,
        (3, 5),
        "cells touching at corners only, against a frame with cells as holes",
    ),
    "interlocking": Family(
        _interlocking,
        (1, 2),
        "C- and L-shaped shells with holes and islands with holes in their bays: shell "
        "boxes overlap, holes have several candidate shells",
    ),
    "islands_in_hole": Family(
        _islands_in_hole,
        (1, 2),
        "one big hole holding several islands, each with a hole, some with an island "
        "with a hole in it",
    ),
}
COUNT = 10  # cases per family and size in the tests


# ------------------------------------------------------------------ cases


def _oriented(ring: LatticeRing, ccw: bool) -> LatticeRing:
    pairs = zip(ring, ring[1:] + ring[:1], strict=True)
    twice = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in pairs)
    return ring if (twice > 0) == ccw else ring[::-1]


def _mapped(polygons: list[LatticePolygon], scale: float, ox: float, oy: float) -> Geometry:
    coordinates = []
    for poly in polygons:
        rings = []
        for r, ring in enumerate(poly):
            pts = [[x * scale + ox, y * scale + oy] for x, y in _oriented(ring, r == 0)]
            rings.append([*pts, pts[0]])
        coordinates.append(rings)
    return {"type": "MultiPolygon", "coordinates": coordinates}


def case(family: str, index: int, size: int) -> TouchingCase:
    """The case ``(family, index, size)``: the same on every machine.

    >>> c = case("hole_chains", 0, 2)
    >>> c.a["type"], c.id
    ('MultiPolygon', 'hole_chains-0-n2')
    """
    rng = rng_for("touching", family, index, size)
    a, b = FAMILIES[family].make(rng, size)
    exponent = rng.randint(-30, 20)
    scale = rng.randrange(1, 1000, 2) * 2.0**exponent
    ox, oy = (rng.randint(-(2**40), 2**40) * 2.0**exponent for _ in range(2))
    if index == 0:  # one plain case per family and size, on the lattice itself
        scale, ox, oy = 1.0, 0.0, 0.0
    return TouchingCase(family, index, size, _mapped(a, scale, ox, oy), _mapped(b, scale, ox, oy))


def cases(count: int = COUNT) -> list[TouchingCase]:
    """Every case of the tests: each family at each of its sizes, ``count`` seeds.

    >>> len(cases(1)) == sum(len(f.sizes) for f in FAMILIES.values())
    True
    """
    return [
        case(family, index, size)
        for family, spec in FAMILIES.items()
        for size in spec.sizes
        for index in range(count)
    ]


# ------------------------------------------------------------------ candidate shells


def _bbox(ring: Any) -> tuple[float, float, float, float]:
    xs = [p[0] for p in ring]
    ys = [p[1] for p in ring]
    return min(xs), min(ys), max(xs), max(ys)


def candidate_shells(polygons: Sequence[Sequence[Any]]) -> list[list[list[int]]]:
    """For each polygon and each of its holes, the polygons whose shell box contains the
    hole's box (its own shell included when it does): the choice ``nest()`` makes.

    >>> square = [(0, 0), (4, 0), (4, 4), (0, 4)]
    >>> candidate_shells([[square, [(1, 1), (1, 2), (2, 1)]]])
    [[[0]]]
    """
    boxes = [_bbox(poly[0]) for poly in polygons]
    out = []
    for poly in polygons:
        per_hole = []
        for hole in poly[1:]:
            h = _bbox(hole)
            per_hole.append(
                [
                    s
                    for s, b in enumerate(boxes)
                    if b[0] <= h[0] and b[1] <= h[1] and b[2] >= h[2] and b[3] >= h[3]
                ]
            )
        out.append(per_hole)
    return out


@dataclass(frozen=True)
class Mutant:
    """``polygons`` with hole ``hole`` of polygon ``owner`` moved under polygon ``to``."""

    owner: int
    hole: int
    to: int
    polygons: list[list[Any]]


def mutants(polygons: Sequence[Sequence[Any]]) -> list[Mutant]:
    """Every way to move one hole to another of its candidate shells: each is invalid
    when ``polygons`` is a valid result (a hole belongs to exactly one shell).

    >>> big, small = [(0, 0), (9, 0), (9, 9), (0, 9)], [(1, 1), (5, 1), (5, 5), (1, 5)]
    >>> island, tiny = [(2, 2), (4, 2), (4, 4), (2, 4)], [(3, 3), (3, 3.5), (3.5, 3)]
    >>> moved = mutants([[big, small], [island, tiny]])
    >>> [(m.owner, m.hole, m.to, len(m.polygons[0])) for m in moved]
    [(1, 0, 0, 3)]
    """
    found = []
    for owner, holes in enumerate(candidate_shells(polygons)):
        for h, shells in enumerate(holes):
            for other in shells:
                if other != owner:
                    moved = [list(poly) for poly in polygons]
                    moved[other].append(moved[owner].pop(1 + h))
                    found.append(Mutant(owner, h, other, moved))
    return found


def multi_candidate_holes(polygons: Sequence[Sequence[Any]]) -> int:
    """How many holes have two or more candidate shells.

    >>> big, small = [(0, 0), (9, 0), (9, 9), (0, 9)], [(1, 1), (5, 1), (5, 5), (1, 5)]
    >>> island, tiny = [(2, 2), (4, 2), (4, 4), (2, 4)], [(3, 3), (3, 3.5), (3.5, 3)]
    >>> multi_candidate_holes([[big, small], [island, tiny]])
    1
    """
    return sum(len(c) >= 2 for poly in candidate_shells(polygons) for c in poly)


# ------------------------------------------------------------------ report


SECTION_START = "<!-- validity: written by python -m benchmarks.touching_cases --write -->"
SECTION_END = "<!-- end of validity -->"


def as_mapping(polygons: Sequence[Sequence[Any]]) -> Geometry:
    """GeoJSON MultiPolygon of polygons of open rings.

    >>> as_mapping([[[(0, 0), (1, 0), (0, 1)]]])["coordinates"]
    [[[[0, 0], [1, 0], [0, 1], [0, 0]]]]
    """
    coordinates = [[[*map(list, ring), list(ring[0])] for ring in poly] for poly in polygons]
    return {"type": "MultiPolygon", "coordinates": coordinates}


def _table(count: int) -> tuple[list[str], int, int]:
    """The report's table lines, the outputs with a multi-candidate hole, the mutants."""
    import geom
    from benchmarks import checks

    columns = ["outputs", "invalid (geom)", "invalid (shapely)"]
    columns += [f"invalid {op}s" for op in ("difference", "xor")]
    columns += ["with a multi-candidate hole", "mutants", "mutants geom accepts"]
    lines = ["| family | " + " | ".join(columns) + " |", "|---|" + "---:|" * len(columns)]
    totals = [0] * len(columns)
    for family, spec in FAMILIES.items():
        row = [0] * len(columns)
        for size in spec.sizes:
            for index in range(count):
                c = case(family, index, size)
                for op in checks.OPS:
                    result = checks.run(op, c.a, c.b)
                    polygons = checks.plane_polygons(result)
                    flat = shapely.MultiPolygon([shapely.Polygon(p[0], p[1:]) for p in polygons])
                    invalid = not shapely.is_valid(flat)
                    row[0] += 1
                    row[1] += bool(geom.validate(result, rfc7946=True))
                    row[2] += invalid
                    row[3] += invalid and op == "difference"
                    row[4] += invalid and op == "xor"
                    row[5] += multi_candidate_holes(polygons) > 0
                    moved = mutants(polygons)
                    row[6] += len(moved)
                    row[7] += sum(not geom.validate(as_mapping(m.polygons)) for m in moved)
        lines.append(f"| {family} | " + " | ".join(str(v) for v in row) + " |")
        totals = [t + v for t, v in zip(totals, row, strict=True)]
    lines.append("| all | " + " | ".join(str(v) for v in totals) + " |")
    return lines, totals[5], totals[6]


def section(count: int) -> str:
    """The *Validity* section of ``docs/robustness.md``, measured now."""
    table, multi, moved = _table(count)
    families = "\n".join(f"- `{name}`: {f.description}" for name, f in FAMILIES.items())
    return "\n".join(
        [
            SECTION_START,
            "## Validity: rings that touch",
            "",
            f"Command: `.venv/bin/python -m benchmarks.touching_cases --write docs/robustness.md` "
            f"(`--count {count}` seeds per family and size; `tests/test_touching.py` runs the "
            "same cases). Inputs whose rings touch at points, on a lattice mapped by a random "
            "exact scale and offset, all valid, where ring assembly has to split rings at "
            "pinch points and choose a shell for each hole:",
            "",
            families,
            "",
            "Every operation's raw output is checked by geom's validator and by shapely's "
            "`is_valid`, its structure read back (each polygon as shell minus its own holes "
            "covers the reported area, `tests/checks.py`), and its area and `area(result xor "
            "truth)` against the exact rational oracle. A hole has several candidate shells "
            "when its box lies inside two or more shells' boxes; a mutant moves one such hole "
            "to another candidate (shapely must reject each; so must geom's validator).",
            "",
            *table,
            "",
            f"{multi} outputs have a multi-candidate hole and there are {moved} mutants "
            "(the tests assert stated minimums of both). Ring assembly probes each hole at "
            "the midpoint of an edge of the noded arrangement, a point on no other ring; the "
            "midpoint of an edge merged over collinear vertices can be a vertex where another "
            "ring touches, where inside and outside are undecided, and put holes under the "
            "wrong shell in these families. The last column counts mutants that geom's "
            "validator still accepts (a hole outside its shell or nested in another hole).",
            SECTION_END,
            "",
        ]
    )


def keep_section(path: Path, text: str) -> str:
    """``text`` with the validity section of the file at ``path`` (when it has one), so
    that a regenerated document keeps it.

    >>> keep_section(Path("no such file"), "# Doc")
    '# Doc'
    """
    previous = path.read_text() if path.exists() else ""
    if SECTION_START not in previous or SECTION_END not in previous:
        return text
    start = previous.index(SECTION_START)
    end = previous.index(SECTION_END) + len(SECTION_END)
    return write_section(text, previous[start:end] + "\n")


def write_section(text: str, new: str) -> str:
    """``text`` with its validity section replaced by ``new`` (appended when absent).

    >>> new = SECTION_START + " A " + SECTION_END
    >>> write_section("# Doc", new).endswith(new)
    True
    >>> write_section(write_section("# Doc", new), new).count(SECTION_START)
    1
    """
    if SECTION_START in text and SECTION_END in text:
        head, rest = text.split(SECTION_START, 1)
        tail = rest.split(SECTION_END, 1)[1].lstrip("\n")
        return head + new + tail
    return text.rstrip("\n") + "\n\n" + new


def main(argv: list[str] | None = None) -> int:
    """Print the table (``--report``) or write the section into a file (``--write``).

    >>> main([])
    0
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--report", action="store_true", help="print the validity table")
    parser.add_argument("--write", type=Path, help="write the Validity section into this file")
    parser.add_argument("--count", type=int, default=COUNT, help="seeds per family and size")
    args = parser.parse_args(argv)
    if args.report:
        print("\n".join(_table(args.count)[0]))
    if args.write:
        previous = args.write.read_text() if args.write.exists() else ""
        args.write.write_text(write_section(previous, section(args.count)))
        print(f"wrote the validity section of {args.write}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
