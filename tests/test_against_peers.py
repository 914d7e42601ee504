"""geom against shapely (GEOS OverlayNG) and manifold3d (Clipper2) on random cases.

Operands are valid OGC polygons with float coordinates at random scales and
offsets (``tests/common.py``, :func:`~tests.common.peer_case`), 1,000 cases per
operation, including near-degenerate ones: shared and nearly collinear edges from
an affinely mapped lattice, vertices (nearly) on the other operand's edges.

Per case and operation, with R geom's result and s the larger side of the joint
bounding box:

- shapely: ``area(R xor S) <= 1e-9 * max(area(R), area(S)) + 1e-12 * s^2`` (the
  point sets agree, not just the areas);
- manifold3d: it rounds to a fixed grid of 1e-8 after we map the operands into
  ``[-1, 1]^2`` (without that mapping it loses precision on large coordinates),
  so ``|area(R) - area(M)| <= 1e-8 * (perimeter(A) + perimeter(B)) * s / 2 +
  1e-9 * area``: one grid unit along every input edge. manifold3d 3.5.4 is
  occasionally wrong on near-degenerate input (a vertex within rounding of an
  edge, e.g. ``on_edges`` case 1517's union is off by 6.5e-4 relative); where it
  disagrees, the exact rational oracle decides, and geom must then match the
  oracle;
- R is valid (``shapely.is_valid``).

Explicit fill rules have no shapely counterpart; they are compared with
manifold3d's ``CrossSection`` under the same rule (``benchmarks.cross_sections``)
on self-intersecting paths.
"""

from __future__ import annotations

import json

import manifold3d
import numpy as np
import pytest
import shapely
from shapely.geometry import shape

import geom
from benchmarks import cross_sections, oracle
from tests import common

OPS = ("union", "intersection", "difference", "xor")
N_CASES = 1000  # per operation
N_FILL_CASES = 50  # per operation and fill rule
SHAPELY_RELATIVE = 1e-9
SHAPELY_FLOOR = 1e-12  # of s^2
MANIFOLD_GRID = 1e-8  # of s/2, after mapping into [-1, 1]^2
SHAPELY_OPS = {
    "union": shapely.union,
    "intersection": shapely.intersection,
    "difference": shapely.difference,
    "xor": shapely.symmetric_difference,
}

CASE_IDS = [f"{common.PEER_KINDS[i % len(common.PEER_KINDS)]}-{i}" for i in range(N_CASES)]


def _case(case_id: str) -> tuple[dict, dict]:
    kind, index = case_id.rsplit("-", 1)
    return common.peer_case(kind, int(index))


def _frame(*geometries: shapely.Geometry) -> tuple[np.ndarray, float]:
    x0, y0, x1, y1 = shapely.total_bounds(list(geometries))
    return np.array([(x0 + x1) / 2, (y0 + y1) / 2]), max(x1 - x0, y1 - y0, 1e-300) / 2


def _cross_section(
    rings: list[np.ndarray], centre: np.ndarray, half: float, rule: str
) -> manifold3d.CrossSection:
    return cross_sections.cross_section(
        [(np.asarray(r, dtype=np.float64) - centre) / half for r in rings], rule
    )


def _oriented_rings(g: shapely.Geometry) -> list[np.ndarray]:
    """Shells counter-clockwise, holes clockwise: the non-zero rule then reads the
    polygon structure (valid input, so parts do not overlap)."""
    g = shapely.orient_polygons(g)
    rings = []
    for part in getattr(g, "geoms", [g]):
        if part.is_empty:
            continue
        rings.append(np.asarray(part.exterior.coords)[:-1])
        rings.extend(np.asarray(h.coords)[:-1] for h in part.interiors)
    return rings


def _reproducer(op: str, a: dict, b: dict, fill_rule: str | None = None) -> str:
    return f"geom.{op}(\n  {json.dumps(a)},\n  {json.dumps(b)},\n  fill_rule={fill_rule!r})"


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("case_id", CASE_IDS)
def test_against_shapely_and_manifold(case_id: str, op: str) -> None:
    a, b = _case(case_id)
    sa, sb = shape(a), shape(b)
    assert sa.is_valid, "generator must give valid operands"
    assert sb.is_valid, "generator must give valid operands"
    where = _reproducer(op, a, b)

    result = getattr(geom, op)(a, b)
    r = result.to_shapely()
    assert bool(shapely.is_valid(r)), f"invalid output: {shapely.is_valid_reason(r)}\n{where}"

    # shapely: the point sets agree
    centre, half = _frame(sa, sb)
    side = 2 * half
    expected = SHAPELY_OPS[op](sa, sb)
    mismatch = shapely.symmetric_difference(r, expected).area
    tolerance = SHAPELY_RELATIVE * max(r.area, expected.area) + SHAPELY_FLOOR * side * side
    assert mismatch <= tolerance, (
        f"area(geom xor shapely) = {mismatch:.3g} > {tolerance:.3g} "
        f"(geom area {r.area!r}, shapely area {expected.area!r})\n{where}"
    )
    assert result.area == pytest.approx(r.area, rel=1e-12, abs=1e-15 * side * side)

    # manifold3d: the areas agree within its grid
    ma = _cross_section(_oriented_rings(sa), centre, half, "nonzero")
    mb = _cross_section(_oriented_rings(sb), centre, half, "nonzero")
    manifold_area = cross_sections.boolean(op, ma, mb).area() * half * half
    tolerance = MANIFOLD_GRID * (sa.length + sb.length) * half + 1e-9 * max(r.area, manifold_area)
    if abs(result.area - manifold_area) > tolerance:
        exact = float(oracle.boolean_area(op, a, b))
        assert abs(manifold_area - exact) > tolerance, (
            f"geom area {result.area!r}, manifold3d {manifold_area!r} "
            f"(tolerance {tolerance:.3g}), exact {exact!r}\n{where}"
        )
        # manifold3d is the one that is off: geom must match the exact area
        assert abs(result.area - exact) <= SHAPELY_RELATIVE * exact + SHAPELY_FLOOR * side * side, (
            where
        )


# ------------------------------------------------------------------ fill rules


def _fill_case(index: int) -> tuple[dict, dict]:
    """Sets of closed float paths, self-intersecting and overlapping, orientation kept."""
    rng = common.rng_for("peer-fill", index)
    scale = 10 ** rng.uniform(-2, 3)
    origin = (rng.uniform(-5, 5) * scale, rng.uniform(-5, 5) * scale)

    def path() -> list[list[float]]:
        if rng.random() < 0.5:  # random points: self-intersecting
            ring = [
                [origin[0] + rng.uniform(-1, 1) * scale, origin[1] + rng.uniform(-1, 1) * scale]
                for _ in range(rng.randint(3, 12))
            ]
        else:  # star, either winding
            centre = (
                origin[0] + rng.uniform(-0.5, 0.5) * scale,
                origin[1] + rng.uniform(-0.5, 0.5) * scale,
            )
            ring = common.star_ring(rng, rng.randint(3, 20), centre, 0.2 * scale, scale)
            if rng.random() < 0.5:
                ring.reverse()
        return ring

    def operand() -> dict:
        return common.multipolygon(*([path()] for _ in range(rng.randint(1, 3))))

    return operand(), operand()


FILL_IDS = [f"{rule}-{i}" for rule in common.FILL_RULES for i in range(N_FILL_CASES)]


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("case_id", FILL_IDS)
def test_fill_rules_against_manifold(case_id: str, op: str) -> None:
    rule, index = case_id.rsplit("-", 1)
    a, b = _fill_case(int(index))
    where = _reproducer(op, a, b, rule)
    result = getattr(geom, op)(a, b, fill_rule=rule)
    r = result.to_shapely()
    assert bool(shapely.is_valid(r)), f"invalid output: {shapely.is_valid_reason(r)}\n{where}"

    rings_a = [np.asarray(ring)[:-1] for poly in common.rings_of(a) for ring in poly]
    rings_b = [np.asarray(ring)[:-1] for poly in common.rings_of(b) for ring in poly]
    everything = shapely.MultiPoint(np.concatenate(rings_a + rings_b))
    centre, half = _frame(everything)
    manifold_area = (
        cross_sections.boolean(
            op,
            _cross_section(rings_a, centre, half, rule),
            _cross_section(rings_b, centre, half, rule),
        ).area()
        * half
        * half
    )
    perimeter = sum(
        float(np.sum(np.hypot(*(np.roll(r, -1, axis=0) - r).T))) for r in rings_a + rings_b
    )
    tolerance = MANIFOLD_GRID * perimeter * half + 1e-9 * max(result.area, manifold_area)
    if abs(result.area - manifold_area) > tolerance:
        exact = float(oracle.boolean_area(op, a, b, rule, rule))
        assert abs(manifold_area - exact) > tolerance, (
            f"geom area {result.area!r}, manifold3d {manifold_area!r} "
            f"(tolerance {tolerance:.3g}), exact {exact!r}\n{where}"
        )
        assert (
            abs(result.area - exact) <= SHAPELY_RELATIVE * exact + SHAPELY_FLOOR * (2 * half) ** 2
        ), where
