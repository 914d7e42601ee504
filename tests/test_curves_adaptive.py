"""Booleans on curved shapes flattened finely only where the answer's boundary runs
(``geom_kernel::flatten::flatten_pair``): on every benchmark family, every operation and
several tolerances, the answer is valid (geom's validator and shapely), its area is
within the stated bound of a reference, and its boundary is within the tolerance of the
reference's boundary both ways by dense sampling; the report's counts say what was
drawn coarsely."""

from __future__ import annotations

import doctest
import importlib
import math

import numpy as np
import pytest
import shapely

import geom
from benchmarks.curves_cases import cases, disc
from geom import curves
from geom.core import operations

OPS = ["union", "intersection", "difference", "xor"]
CASES = {case.name: case for case in cases()}


def assert_valid(shape: geom.Shape) -> None:
    assert geom.validate(shape) == []
    assert shapely.is_valid(shape.to_shapely())


class Segments:
    """The edges of some rings, indexed (shapely's STRtree) for distances from many points."""

    def __init__(self, rings: list[np.ndarray]) -> None:
        self.trees = []
        for ring in rings:
            ring = np.asarray(ring)
            ends = np.stack([ring, np.roll(ring, -1, axis=0)], axis=1)
            self.trees.append(shapely.STRtree(shapely.linestrings(ends)))

    def distances(self, points: np.ndarray) -> np.ndarray:
        """Each point's distance to each ring, ``(rings, points)``."""
        out = np.full((len(self.trees), len(points)), np.inf)
        geometries = shapely.points(points)
        for r, tree in enumerate(self.trees):
            found, distances = tree.query_nearest(
                geometries, return_distance=True, all_matches=False
            )
            np.minimum.at(out[r], found[0], distances)
        return out

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Each point's distance to the nearest edge."""
        return self.distances(points).min(axis=0, initial=np.inf)


def rings_of(shape: geom.Shape) -> list[np.ndarray]:
    return [np.asarray(ring) for polygon in shape.polygons for ring in polygon]


def edge_samples(shape: geom.Shape, per_edge: int = 4) -> np.ndarray:
    """Points along every edge of the answer: its vertices and ``per_edge - 1`` between
    (a chord is farthest from its curve inside, not at its ends)."""
    out = []
    for polygon in shape.polygons:
        for ring in polygon:
            ring = np.asarray(ring)
            following = np.roll(ring, -1, axis=0)
            for k in range(per_edge):
                s = k / per_edge
                out.append((1 - s) * ring + s * following)
    return np.concatenate(out) if out else np.zeros((0, 2))


def reference(
    op: str, a: curves.CurvedShape, b: curves.CurvedShape, tolerance: float
) -> geom.Shape:
    """The answer with both operands flattened whole (no piece coarse) to ``tolerance``."""
    flat_a, flat_b = a.flatten(tolerance), b.flatten(tolerance)
    return operations.boolean(op, flat_a, flat_b, None, None, "warn").shape


def check(op: str, a: curves.CurvedShape, b: curves.CurvedShape, tolerance: float) -> None:
    outcome = curves.boolean(op, a, b, tolerance=tolerance)
    answer = outcome.shape
    assert_valid(answer)
    fine = tolerance / 100
    ref = reference(op, a, b, fine)
    # the reference's own area error is bounded as ours is, at a hundredth the tolerance
    ref_bound = 2 * fine * (a.length(1e-9) + b.length(1e-9)) + 1e-9
    assert abs(answer.area - ref.area) <= outcome.report.area_bound + ref_bound
    if answer.is_empty or ref.is_empty:
        assert answer.area <= outcome.report.area_bound + ref_bound
        assert ref.area <= outcome.report.area_bound + ref_bound
        return
    slack = tolerance + fine + 1e-12 * 100
    # the curves: every ring of both operands as given (a ring's part inside another
    # ring of its operand is a curve too), flattened far finer than the tolerance
    curves_ = Segments(a.flattened(fine).rings + b.flattened(fine).rings)
    ours, theirs = edge_samples(answer, 3), edge_samples(ref, 1)
    # every point of the answer's boundary is within the tolerance of the curves
    to_curves = curves_.distance(ours)
    assert to_curves.max() <= slack, (op, tolerance, to_curves.max())
    # and of the exact answer's boundary, and back, except beside a crossing of two
    # curves, where chords meeting at an angle may cut a corner by more
    for points, other in ((ours, rings_of(ref)), (theirs, rings_of(answer))):
        far = (curves_.distances(points) <= 20 * tolerance).sum(axis=0) < 2
        gap = Segments(other).distance(points[far])
        assert gap.max(initial=0.0) <= slack, (op, tolerance, gap.max(initial=0.0))


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("relative", [1e-2, 1e-3])
def test_every_family_within_the_bound(name: str, relative: float) -> None:
    case = CASES[name]
    a, b = geom.path(case.a), geom.path(case.b)
    size = 100.0 if "r=1 " not in name + " " else 2.0
    for op in OPS:
        check(op, a, b, size * relative)


def test_the_lens_against_its_closed_form_at_fine_tolerances() -> None:
    case = CASES["discs r=50 d=50"]
    a, b = geom.path(case.a), geom.path(case.b)
    whole = a.flattened(1e-7).segments + b.flattened(1e-7).segments
    for tolerance in (1e-3, 1e-5, 1e-7):
        outcome = curves.boolean("intersection", a, b, tolerance=tolerance)
        assert_valid(outcome.shape)
        assert case.exact_intersection is not None
        assert abs(outcome.shape.area - case.exact_intersection) <= outcome.report.area_bound
    # a third of each circle bounds the lens: the rest is coarse
    assert outcome.report.coarse > 0
    assert outcome.report.segments < 0.4 * whole


def test_the_report_counts_coarse_pieces_and_unsplit_curves() -> None:
    a = geom.path(disc(0, 0, 1))
    b = geom.path(disc(1, 0, 1) + disc(10, 0, 1))  # a second disc far from a
    inter = curves.boolean("intersection", a, b, tolerance=1e-6)
    union = curves.boolean("union", a, b, tolerance=1e-6)
    xor = curves.boolean("xor", a, b, tolerance=1e-6)
    whole = xor.report.segments
    assert xor.report.coarse == 0
    assert xor.report.unsplit == 0
    # the far disc bounds nothing of the intersection: left out, both its arcs unsplit
    assert inter.report.unsplit == 2
    assert inter.report.coarse > 0
    assert inter.report.segments < whole / 2
    # union keeps the far disc whole, and draws a's part inside b coarsely
    assert union.report.unsplit == 0
    assert union.report.coarse > 0
    assert inter.report.segments < union.report.segments < whole
    lens = 2 * math.pi / 3 - math.sqrt(3) / 2
    assert abs(inter.shape.area - lens) <= inter.report.area_bound
    assert abs(union.shape.area - (3 * math.pi - lens)) <= union.report.area_bound
    # the bound counts the fine parts only: a third of each circle for the lens
    assert inter.report.area_bound < 2 * 1e-6 * (2 * 2 * math.pi / 3) * 1.01 + 1e-9


def test_a_polygonal_operand_under_its_orientation_and_fill_rule() -> None:
    # a clockwise square with a hole: the kernel's orientation fixing, which the pair
    # flattening reads the same way (shell counter-clockwise, hole clockwise)
    shell = [[-2, -2], [-2, 2], [2, 2], [2, -2]]
    hole = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
    holed = {"type": "Polygon", "coordinates": [shell, hole]}
    a = geom.path(disc(0, 0, 1))
    for op in OPS:
        outcome = curves.boolean(op, a, holed, tolerance=1e-5)
        assert_valid(outcome.shape)
        exact = {
            "intersection": math.pi - 1,
            "union": 16.0,
            "difference": 1.0,
            "xor": 17 - math.pi,
        }[op]
        assert abs(outcome.shape.area - exact) <= outcome.report.area_bound
    # the disc lies inside the holed square's shell and around its hole: for the
    # intersection none of the disc is dropped; for the union all of it is
    assert curves.boolean("intersection", a, holed, tolerance=1e-5).report.coarse == 0
    assert curves.boolean("union", a, holed, tolerance=1e-5).report.coarse > 0
    # under an explicit fill rule the rings are read as given: two counter-clockwise
    # squares overlapping, evenodd, cut a disc's middle out
    squares = geom.shape(
        {
            "type": "MultiPolygon",
            "coordinates": [
                [[[-3, -3], [3, -3], [3, 3], [-3, 3]]],
                [[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]],
            ],
        },
        fill_rule="evenodd",
    )
    outcome = curves.boolean("intersection", a, squares, tolerance=1e-5)
    assert abs(outcome.shape.area - (math.pi - 1)) <= outcome.report.area_bound
    assert_valid(outcome.shape)


@pytest.mark.parametrize("seed", range(4))
def test_random_blobs_and_discs(seed: int) -> None:
    rng = np.random.default_rng(seed)
    blob = geom.path(CASES["cubic blobs 1"].a)
    polygon = geom.path(CASES["cubic blobs 0"].b).flatten(1.0)  # a polygon of many edges
    x0, y0 = rng.uniform(40, 60, 2)
    moved = geom.path(disc(x0, y0, rng.uniform(5, 30)))
    tolerance = float(rng.choice([1e-2, 1e-3]))
    for op in OPS:
        check(op, blob, moved, tolerance)
        outcome = curves.boolean(op, moved, polygon, tolerance=tolerance)
        assert_valid(outcome.shape)
        exact = geom.boolean(op, moved.flatten(tolerance / 1000), polygon)
        slack = outcome.report.area_bound + 2 * tolerance / 1000 * 2 * math.pi * 30
        assert abs(outcome.shape.area - exact.area) <= slack


@pytest.mark.parametrize("name", ["benchmarks.curves_bench", "benchmarks.curves_equal_error"])
def test_benchmark_doctests(name: str) -> None:
    module = importlib.import_module(name)
    failures, tried = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert tried > 0
    assert failures == 0
