"""Generated 3D scenes for geom.scene's tests and benchmarks: boxes, walls with windows,
terrains, blocks of buildings and CAD-like plates, as lists of GeoJSON Polygon Z
faces. Every generator is deterministic (a seed) and uses integer coordinates unless
it says otherwise, so exact oracles can be written on them."""

from __future__ import annotations

import random
from typing import Any

Face = dict[str, Any]
Point = tuple[float, float, float]

__all__ = [
    "box_quads",
    "box_triangles",
    "buildings",
    "plates",
    "polygon",
    "terrain",
    "wall_with_window",
]


def polygon(*rings: list[Point], properties: dict[str, Any] | None = None) -> Face:
    """A GeoJSON Feature with a Polygon Z of ``rings`` (open rings are fine for geom).

    >>> polygon([(0, 0, 0), (1, 0, 0), (0, 1, 0)])["geometry"]["type"]
    'Polygon'
    """
    return {
        "type": "Feature",
        "properties": dict(properties or {}),
        "geometry": {"type": "Polygon", "coordinates": [[list(p) for p in r] for r in rings]},
    }


def _box_corners(low: Point, high: Point) -> list[list[Point]]:
    """The six faces of a box as counter-clockwise quads seen from outside."""
    x0, y0, z0 = low
    x1, y1, z1 = high
    return [
        [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)],  # bottom, -z
        [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],  # top, +z
        [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],  # front, -y
        [(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)],  # back, +y
        [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)],  # left, -x
        [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)],  # right, +x
    ]


def box_quads(low: Point, high: Point, properties: dict[str, Any] | None = None) -> list[Face]:
    """The six outward-facing quads of the box ``low``..``high``.

    >>> len(box_quads((0, 0, 0), (1, 1, 1)))
    6
    """
    return [polygon(q, properties=properties) for q in _box_corners(low, high)]


def box_triangles(low: Point, high: Point) -> list[Face]:
    """The box as 12 outward-facing triangles (each quad split on a diagonal).

    >>> len(box_triangles((0, 0, 0), (1, 1, 1)))
    12
    """
    out = []
    for a, b, c, d in _box_corners(low, high):
        out += [polygon([a, b, c]), polygon([a, c, d])]
    return out


def wall_with_window(
    width: int, height: int, window: tuple[int, int, int, int], place: Any = None
) -> list[Face]:
    """A ``width`` x ``height`` grid of unit cells, two triangles each, without the cells
    of ``window = (x0, y0, x1, y1)``; ``place(u, v)`` maps the grid onto a plane (default
    the plane ``z = 0``). Its merge is one polygon with one hole of area
    ``width * height - (x1 - x0) * (y1 - y0)``.

    >>> len(wall_with_window(3, 3, (1, 1, 2, 2)))
    16
    """
    place = place or (lambda u, v: (u, v, 0))
    x0, y0, x1, y1 = window
    out = []
    for i in range(width):
        for j in range(height):
            if x0 <= i < x1 and y0 <= j < y1:
                continue
            a, b, c, d = place(i, j), place(i + 1, j), place(i + 1, j + 1), place(i, j + 1)
            out += [polygon([a, b, c]), polygon([a, c, d])]
    return out


def terrain(size: int, seed: int = 0, relief: int = 4) -> list[Face]:
    """A ``size`` x ``size`` height field of integer heights ``0..relief``, two triangles
    per cell (``2 size^2`` faces on many planes), facing up.

    >>> len(terrain(4))
    32
    """
    rng = random.Random(seed)
    height = [[rng.randint(0, relief) for _ in range(size + 1)] for _ in range(size + 1)]
    out = []
    for i in range(size):
        for j in range(size):
            a = (i, j, height[i][j])
            b = (i + 1, j, height[i + 1][j])
            c = (i + 1, j + 1, height[i + 1][j + 1])
            d = (i, j + 1, height[i][j + 1])
            out += [polygon([a, b, c]), polygon([a, c, d])]
    return out


def buildings(rows: int, columns: int, seed: int = 0, triangles: bool = False) -> list[Face]:
    """A block of box buildings on a grid (lots 10 wide, buildings 8 wide, integer
    heights 3..30): neighbours' walls share planes, roofs of equal height share a
    plane. Six faces each (twelve as ``triangles``).

    >>> len(buildings(2, 3))
    36
    """
    rng = random.Random(seed)
    out: list[Face] = []
    for r in range(rows):
        for c in range(columns):
            low = (10 * c, 10 * r, 0)
            high = (10 * c + 8, 10 * r + 8, rng.randint(3, 30))
            if triangles:
                out += box_triangles(low, high)
            else:
                out += box_quads(low, high, {"building": r * columns + c})
    return out


def plates(count: int, holes: int = 3, seed: int = 0) -> list[Face]:
    """CAD-like parts: ``count`` rectangular plates side by side, each with its caps
    (at z = 0 and z = 2, coplanar across plates) cut by ``holes`` square holes, and its
    four sides.

    >>> len(plates(2))
    12
    """
    rng = random.Random(seed)
    out: list[Face] = []
    for k in range(count):
        x0 = 12 * k
        shell = [(x0, 0), (x0 + 10, 0), (x0 + 10, 10), (x0, 10)]
        cuts = []
        for h in range(holes):
            size = rng.randint(1, 2)
            hx, hy = x0 + 1 + 3 * h, 1 + rng.randint(0, 6)
            cuts.append([(hx, hy), (hx, hy + size), (hx + size, hy + size), (hx + size, hy)])
        for z, flip in ((0, True), (2, False)):
            rings = [shell, *cuts]
            if flip:
                rings = [ring[::-1] for ring in rings]
            out.append(polygon(*[[(x, y, z) for x, y in ring] for ring in rings]))
        for a, b in zip(shell, shell[1:] + shell[:1], strict=True):
            out.append(polygon([(*a, 0), (*b, 0), (*b, 2), (*a, 2)]))
    return out
