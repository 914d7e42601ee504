"""Coplanar 3D operands: the 2D cases rotated onto random tilted planes.

A 2D case mapped by a random rotation and offset into 3D must give the same
answer as in 2D: the same area (``1e-9`` relative, the coplanarity tolerance),
the same point set once projected back into the case's own plane, 3D output
lying on the plane. Operands off their plane (one vertex lifted) or on two
different planes raise :class:`geom.errors.InvalidGeometryError`, saying how far.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
import shapely

import geom
from benchmarks import checks, oracle
from geom.errors import InvalidGeometryError
from tests import common

OPS = ("union", "intersection", "difference", "xor")
RELATIVE = 1e-9
FLOOR = 1e-12  # of s^2
ON_PLANE = 1e-12  # of the extent: lifting is exact up to f64 rounding

KINDS = ("star", "holes", "multi", "rectangles", "lattice", "on_edges", "shared_vertices")
CASES = [f"{kind}-{i}" for kind in KINDS for i in range(6)]


def _rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly random rotation (unit quaternion), never near an axis plane."""
    while True:
        q = rng.normal(size=4)
        w, x, y, z = q / np.linalg.norm(q)
        r = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
        if np.abs(r[:, 2]).min() > 0.05:  # a genuinely tilted plane
            return r


class Placement:
    """``p -> origin + R @ (x, y, 0)``: columns 0, 1 of R span the plane, column 2 is its normal."""

    def __init__(self, seed: str) -> None:
        rng = np.random.default_rng(list(seed.encode()))
        self.rotation = _rotation(rng)
        self.origin = rng.uniform(-100, 100, size=3)

    @property
    def normal(self) -> np.ndarray:
        return self.rotation[:, 2]

    def lift(self, geometry: dict) -> dict:
        parts = []
        for poly in common.rings_of(geometry):
            rings = []
            for ring in poly:
                xy = np.asarray(ring, dtype=np.float64)
                xyz = self.origin + xy @ self.rotation[:, :2].T
                rings.append(xyz.tolist())
            parts.append(rings)
        return {"type": "MultiPolygon", "coordinates": parts}

    def project(self, points: np.ndarray) -> np.ndarray:
        return (np.asarray(points) - self.origin) @ self.rotation[:, :2]

    def distance(self, points: np.ndarray) -> np.ndarray:
        return (np.asarray(points) - self.origin) @ self.normal


def _newell_area(polygons: list) -> float:
    """Area of 3D polygons from their vector areas (shells minus holes)."""
    total = 0.0
    for poly in polygons:
        for r, ring in enumerate(poly):
            p = np.asarray(ring) - np.asarray(ring)[0]
            area = float(np.linalg.norm(np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0))) / 2
            total += area if r == 0 else -area
    return total


def _extent(geometry: dict) -> float:
    points = np.array(
        [p for poly in common.rings_of(geometry) for ring in poly for p in ring], dtype=np.float64
    )
    return float((points.max(axis=0) - points.min(axis=0)).max()) if len(points) else 1.0


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("case_id", CASES)
def test_tilted_plane_matches_2d(case_id: str, op: str) -> None:
    kind, index = case_id.rsplit("-", 1)
    a, b = common.exact_case(kind, int(index))
    placement = Placement(case_id)
    a3, b3 = placement.lift(a), placement.lift(b)
    where = f"geom.{op}(\n  {json.dumps(a3)},\n  {json.dumps(b3)})"

    flat = getattr(geom, op)(a, b)
    tilted = getattr(geom, op)(a3, b3)
    s = max(_extent(a3), _extent(b3))
    truth = float(oracle.boolean_area(op, a, b))
    tolerance = RELATIVE * truth + FLOOR * s * s

    assert abs(flat.area - truth) <= tolerance, f"2D area {flat.area!r}, exact {truth!r}"
    assert checks.problems(flat) == [], where
    # Valid in the plane's frame: the kernel's exact answer there, before the lift to
    # float64 3D points (which moves a vertex touching another part's edge by ~1e-16
    # of the extent, so projecting the lifted points back cannot carry validity).
    assert checks.problems(tilted) == [], where
    assert tilted.dimension == 3, where
    polygons = tilted.polygons
    assert all(np.asarray(ring).shape[1:] == (3,) for poly in polygons for ring in poly), where
    assert abs(tilted.area - truth) <= tolerance, (
        f"3D area {tilted.area!r}, exact {truth!r}\n{where}"
    )
    assert abs(_newell_area(polygons) - truth) <= tolerance, (
        f"Newell area {_newell_area(polygons)!r}, exact {truth!r}\n{where}"
    )

    if polygons:
        vertices = np.concatenate([np.asarray(ring) for poly in polygons for ring in poly])
        off = float(np.abs(placement.distance(vertices)).max())
        assert off <= ON_PLANE * s + 1e-15 * float(np.abs(vertices).max()), (
            f"output {off:.3g} off the plane\n{where}"
        )

    # back in the case's own plane coordinates, the same point set as in 2D
    back = shapely.MultiPolygon(
        [
            shapely.Polygon(placement.project(poly[0]), [placement.project(h) for h in poly[1:]])
            for poly in polygons
        ]
    )
    mismatch = shapely.symmetric_difference(back, flat.to_shapely()).area
    assert mismatch <= tolerance, (
        f"area(3D result xor 2D result) = {mismatch:.3g} > {tolerance:.3g}\n{where}"
    )


def test_axis_aligned_plane_is_exact() -> None:
    lifted = {
        "type": "Polygon",
        "coordinates": [
            [[x, y, 5.0] for x, y in ring] for ring in common.SQUARE_WITH_HOLE["coordinates"]
        ],
    }
    other = {
        "type": "Polygon",
        "coordinates": [
            [[x + 0.5, y + 0.5, 5.0] for x, y in ring] for ring in common.UNIT_SQUARE["coordinates"]
        ],
    }
    result = geom.union(lifted, other)
    flat = geom.union(common.SQUARE_WITH_HOLE, common.translate(common.UNIT_SQUARE, 0.5, 0.5))
    truth = oracle.boolean_area(
        "union", common.SQUARE_WITH_HOLE, common.translate(common.UNIT_SQUARE, 0.5, 0.5)
    )
    assert result.area == flat.area == truth
    assert checks.problems(result) == []
    assert [[r[:, :2].tolist() for r in p] for p in result.polygons] == [
        [r.tolist() for r in p] for p in flat.polygons
    ]
    for poly in result.polygons:
        for ring in poly:
            assert (np.asarray(ring)[:, 2] == 5.0).all()


def test_result_feeds_back_on_its_plane() -> None:
    placement = Placement("feedback")
    a, b = common.exact_case("holes", 3)
    a3, b3 = placement.lift(a), placement.lift(b)
    first = geom.intersection(a3, b3)
    again = geom.union(first, b3)
    # (A n B) u B = B
    assert again.area == pytest.approx(float(oracle.region_area([b], [None], bool)), rel=RELATIVE)
    assert checks.problems(first) == []
    assert checks.problems(again) == []


def _lift_one_vertex(geometry: dict, normal: np.ndarray, height: float) -> dict:
    lifted = json.loads(json.dumps(geometry))
    ring = lifted["coordinates"][0][0]
    vertex = np.asarray(ring[2]) + height * normal
    ring[2] = vertex.tolist()
    return lifted


def _distance_in(message: str) -> float:
    match = re.search(r"not coplanar: ([0-9.eE+-]+) off", message)
    assert match, message
    return float(match.group(1))


@pytest.mark.parametrize("relative_height", [1e-6, 1e-3, 0.3])
@pytest.mark.parametrize("which", ["a", "b"])
def test_vertex_off_the_plane_is_rejected(relative_height: float, which: str) -> None:
    placement = Placement(f"off-{relative_height}-{which}")
    a, b = common.exact_case("star", 1)
    a3, b3 = placement.lift(a), placement.lift(b)
    height = relative_height * _extent(a3)
    if which == "a":
        a3 = _lift_one_vertex(a3, placement.normal, height)
    else:
        b3 = _lift_one_vertex(b3, placement.normal, height)
    for op in OPS:
        with pytest.raises(InvalidGeometryError) as caught:
            getattr(geom, op)(a3, b3)
        message = str(caught.value)
        assert caught.value.operand == which, message
        assert f"operand {which}" in message, message
        # the distance reported is that of the worst vertex from the best-fit plane:
        # the same order as the lift (the plane tilts towards the lifted vertex)
        off = _distance_in(message)
        assert height / 10 <= off <= height * 1.01, (height, message)


def test_within_tolerance_is_accepted() -> None:
    placement = Placement("tolerance")
    a, b = common.exact_case("star", 2)
    a3, b3 = placement.lift(a), placement.lift(b)
    a3 = _lift_one_vertex(a3, placement.normal, 1e-12 * _extent(a3))
    result = geom.union(a3, b3)
    assert result.area == pytest.approx(float(oracle.boolean_area("union", a, b)), rel=RELATIVE)
    assert checks.problems(result) == []


def test_parallel_planes_are_rejected() -> None:
    placement = Placement("parallel")
    a, b = common.exact_case("star", 4)
    a3 = placement.lift(a)
    shift = 0.25 * _extent(a3)
    b3 = placement.lift(b)
    b3["coordinates"] = [
        [(np.asarray(r) + shift * placement.normal).tolist() for r in poly]
        for poly in b3["coordinates"]
    ]
    with pytest.raises(InvalidGeometryError, match="different planes") as caught:
        geom.intersection(a3, b3)
    numbers = [float(x) for x in re.findall(r"([0-9.]+(?:e[+-]?\d+)?) apart", str(caught.value))]
    assert numbers, str(caught.value)
    assert math.isclose(numbers[0], shift, rel_tol=1e-5), str(caught.value)  # printed %.6g


def test_crossing_planes_are_rejected() -> None:
    first, second = Placement("plane-1"), Placement("plane-2")
    a, b = common.exact_case("star", 5)
    with pytest.raises(InvalidGeometryError, match="different planes") as caught:
        geom.union(first.lift(a), second.lift(b))
    angle = math.degrees(math.acos(min(1.0, abs(float(first.normal @ second.normal)))))
    match = re.search(r"meet at ([0-9.eE+-]+) degrees", str(caught.value))
    assert match, str(caught.value)
    assert float(match.group(1)) == pytest.approx(angle, rel=1e-6)


def test_mixing_2d_and_3d_is_rejected() -> None:
    placement = Placement("mixed")
    a, b = common.exact_case("star", 6)
    with pytest.raises(InvalidGeometryError):
        geom.union(placement.lift(a), b)
