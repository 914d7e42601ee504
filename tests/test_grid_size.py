"""Grid sizes that are not powers of two (0.1, 0.05, 0.01, 1e-6, 3): valid output, on the grid.

The cases are small lattice polygons mapped by an integer affine map far from the
origin (in grid units), so that vertices lie exactly on other polygons' slanted
edges, edges overlap collinearly and vertices sit a fraction of a unit from long
edges: the spots where the float64 image of a decimal grid (the correctly rounded
``i / s``) can cross where the integers only touched. Every raw output passes
shapely's ``is_valid`` and geom's validator, and its coordinates are grid points:
``i / s`` exactly, or within a few ulps of the largest coordinate where the kernel's last
re-node moved a small coordinate or added a vertex (docs/robustness.md).
"""

from __future__ import annotations

import math
import random
from typing import Any

import numpy as np
import pytest
import shapely

import geom
from benchmarks import checks
from tests.common import lattice_ring, polygon

GRIDS = (0.1, 0.05, 0.01, 1e-6, 3.0)
CASES_PER_GRID = 60


def scale_of(grid: float) -> int | None:
    """The integer ``s`` with ``grid`` the float nearest to ``1 / s``, if any."""
    s = round(1 / grid)
    return s if s >= 2 and 1 / s == grid else None


def coordinate(i: int, grid: float) -> float:
    s = scale_of(grid)
    return i / s if s else i * grid


def lattice_polygon(
    rng: random.Random, grid: float, origin: tuple[int, int], size: int, matrix: list[int]
) -> dict[str, Any]:
    a, b, c, d = matrix

    def point(x: int, y: int) -> list[float]:
        return [
            coordinate(origin[0] + a * x + b * y, grid),
            coordinate(origin[1] + c * x + d * y, grid),
        ]

    for _ in range(200):
        ring = lattice_ring(rng, rng.randint(3, 9), 0, 0, size)
        if len(ring) >= 3:
            candidate = polygon([point(x, y) for x, y in ring])
            if shapely.is_valid(shapely.geometry.shape(candidate)):
                return candidate
    raise RuntimeError("no valid lattice polygon in 200 tries")


def grid_case(grid: float, index: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """Two polygons on one small lattice, mapped by one integer affine map."""
    rng = random.Random(f"grid-size-{grid}-{index}")
    reach = rng.choice([0, 10, 10**4, 10**7, 10**9, 10**12])
    origin = (rng.randint(-reach, reach), rng.randint(-reach, reach))
    matrix = [rng.randint(-9, 9) for _ in range(4)]
    while matrix[0] * matrix[3] == matrix[1] * matrix[2]:
        matrix = [rng.randint(-9, 9) for _ in range(4)]
    size = rng.choice([3, 4, 6, 10])
    return (
        lattice_polygon(rng, grid, origin, size, matrix),
        lattice_polygon(rng, grid, origin, size, matrix),
    )


def off_grid(result: geom.Shape, grid: float) -> float:
    """The largest distance of a coordinate from its grid point, in ulps of the
    largest coordinate (of either axis: a crossing the re-node adds on an edge of
    slope 1 moves y as far as x)."""
    coords = result.coords
    if len(coords) == 0:
        return 0.0
    s = scale_of(grid)
    back = np.round(coords * s) / s if s else np.round(coords / grid) * grid
    spacing = np.spacing(np.abs(coords).max())
    return float((np.abs(coords - back) / spacing).max())


@pytest.mark.parametrize("grid", GRIDS)
def test_generated_cases_are_valid_and_on_the_grid(grid: float) -> None:
    exact = 0
    total = 0
    for index in range(CASES_PER_GRID):
        a, b = grid_case(grid, index)
        for op in checks.OPS:
            result = geom.boolean(op, a, b, grid_size=grid, on_degenerate="ignore")
            assert checks.problems(result) == [], (grid, index, op, a, b)
            assert off_grid(result, grid) <= 64, (grid, index, op)
            s = scale_of(grid)
            if len(result.coords):
                back = np.round(result.coords * s) / s if s else result.coords
                exact += int(np.sum(np.all(result.coords == back, axis=1)))
                total += len(result.coords)
    # The re-node moves only small coordinates and near-degenerate spots.
    assert exact >= 0.9 * total, (exact, total)


def star(
    rng: random.Random, center: tuple[float, float], r0: float, r1: float
) -> list[list[float]]:
    angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(rng.randint(3, 12)))
    return [
        [
            center[0] + rng.uniform(r0, r1) * math.cos(t),
            center[1] + rng.uniform(r0, r1) * math.sin(t),
        ]
        for t in angles
    ]


def holed_star(rng: random.Random, origin: tuple[float, float], scale: float) -> dict[str, Any]:
    """A star off the grid (snap rounding moves every vertex), with a hole half the time."""
    for _ in range(200):
        center = (origin[0] + rng.uniform(-1, 1) * scale, origin[1] + rng.uniform(-1, 1) * scale)
        rings = [star(rng, center, 0.6 * scale, 1.2 * scale)]
        if rng.random() < 0.5:
            rings.append(star(rng, center, 0.1 * scale, 0.5 * scale)[::-1])
        candidate = polygon(*rings)
        if shapely.is_valid(shapely.geometry.shape(candidate)):
            return candidate
    raise RuntimeError("no valid star in 200 tries")


@pytest.mark.parametrize("grid", GRIDS)
def test_snap_rounded_stars_and_union_all_are_valid(grid: float) -> None:
    rng = random.Random(f"grid-size-stars-{grid}")
    for index in range(20):
        origin = (
            rng.choice([0, 1e3, 1e6, -1e8]) * rng.random(),
            rng.choice([0, 1e3]) * rng.random(),
        )
        scale = grid * rng.choice([3, 10, 100, 1e4])
        a, b = holed_star(rng, origin, scale), holed_star(rng, origin, scale)
        results = [
            geom.boolean(op, a, b, grid_size=grid, on_degenerate="ignore") for op in checks.OPS
        ]
        results.append(geom.union_all([a, b, a], grid_size=grid, on_degenerate="ignore"))
        for result in results:
            assert checks.problems(result) == [], (grid, index, a, b)
            assert off_grid(result, grid) <= 64, (grid, index)


def test_integer_grid_is_exact() -> None:
    """On the grid 3 with coordinates far below 2^53 / 3 the image i * 3 is exact."""
    for index in range(20):
        a, b = grid_case(3.0, index)
        for op in checks.OPS:
            result = geom.boolean(op, a, b, grid_size=3.0, on_degenerate="ignore")
            coords = result.coords
            if len(coords) and np.abs(coords).max() < 2**40:
                assert np.array_equal(np.round(coords / 3) * 3, coords), (index, op)


def test_decimal_grid_writes_the_short_decimals() -> None:
    """Grid points come back as the correctly rounded i / 10: 1.9, not 19 * 0.1."""
    a = polygon([[0, 0], [1.93, 0], [1.93, 2.66], [0, 2.66]])
    result = geom.union(a, a, grid_size=0.1)
    assert sorted(map(tuple, result.coords.tolist())) == [
        (0.0, 0.0),
        (0.0, 2.7),
        (1.9, 0.0),
        (1.9, 2.7),
    ]
    assert 19 * 0.1 != 1.9


def test_a_ulp_crossing_is_noded() -> None:
    """The regression fixture's spot: on the grid 0.1, (1.5, 2.7) lies on the edge
    (0, 0)-(2, 3.6) in the integers but inside it in float64; the answer has it as a
    vertex of both triangles."""
    a = polygon([[0, 0], [2.0, 3.6], [-0.2, 3.6]])
    b = polygon([[1.5, 2.7], [2.1, 1.8], [1.9, 2.6]])
    result = geom.union(a, b, grid_size=0.1)
    assert checks.problems(result) == []
    shells = [ring[:-1] for poly in result.to_geojson()["coordinates"] for ring in poly]
    assert all([1.5, 2.7] in ring for ring in shells)
