"""Numerical stress families (``benchmarks/stress_cases.py``) at bounded sizes.

For every case and every operation (see ``benchmarks/checks.py`` for the bound):

- it finishes (a generous wall-clock guard against hangs, never a speed claim: speed
  lives in ``benchmarks/``), without an exception;
- the output is valid by shapely and by geom's exact validator, with RFC 7946 winding
  (3D results: in their plane, and every lifted vertex on that plane to rounding);
- where the rational oracle is affordable (``Family.oracle_limit``): the area of the
  result and the area of ``result xor truth`` are within the bound of the exact
  answer; elsewhere the area identities hold within it.

The same generators at larger sizes, against shapely and manifold3d, make the tables
of ``docs/robustness.md`` (``benchmarks/robustness.py``).
"""

from __future__ import annotations

import time
from fractions import Fraction

import numpy as np
import pytest

import geom
from benchmarks import checks, oracle
from benchmarks import stress_cases as sc

HANG_GUARD = 30.0  # seconds per case, all four operations

CASE_KEYS = [
    (family, i, size)
    for family, spec in sc.FAMILIES.items()
    for size in spec.test_sizes
    for i in range(spec.count)
]


def _describe(c: sc.StressCase, op: str) -> str:
    return f"{c.id} ({c.label}), {op}; reproduce: stress_cases.case{(c.family, c.index, c.size)}"


def _kernel_inputs(c: sc.StressCase, result: geom.Shape) -> tuple[dict, dict]:
    """The operands as the kernel saw them: 2D as given, 3D projected into the plane and
    snapped."""
    if c.dimension == 2:
        return c.a, c.b
    return checks.projected(c.a, c.b, result.frame)


@pytest.mark.parametrize(
    ("family", "index", "size"), CASE_KEYS, ids=[f"{f}-{i}-n{s}" for f, i, s in CASE_KEYS]
)
def test_stress_case(family: str, index: int, size: int) -> None:
    c = sc.case(family, index, size)
    start = time.perf_counter()
    results = {op: checks.run(op, c.a, c.b) for op in checks.OPS}
    elapsed = time.perf_counter() - start
    assert elapsed < HANG_GUARD, f"{c.id}: {elapsed:.1f} s"

    for op, result in results.items():
        assert checks.problems(result) == [], _describe(c, op)
        if c.dimension == 3 and not result.is_empty:
            _assert_on_plane(c, result, op)

    s = checks.side(c.a, c.b) if c.dimension == 2 else checks.side(*results.values())
    perimeter = sc.perimeter(c.a) + sc.perimeter(c.b)
    unit = max(checks.rounding_unit(r) for r in results.values())
    if size <= sc.FAMILIES[family].oracle_limit:
        a, b = _kernel_inputs(c, results["union"])
        truths = oracle.boolean_areas(a, b)
        for op, result in results.items():
            a, b = _kernel_inputs(c, result)
            error, mismatch, truth = checks.oracle_errors(op, result, a, b, truth=truths[op])
            limit = checks.bound(float(truth), s, perimeter, unit)
            assert error <= limit, (
                f"area error {float(error):.3g} > {limit:.3g} (exact {float(truth)!r}), "
                + _describe(c, op)
            )
            assert mismatch <= limit, (
                f"area(result xor truth) {float(mismatch):.3g} > {limit:.3g}, " + _describe(c, op)
            )
    else:
        areas = {op: r.area for op, r in results.items()}
        areas["a"] = geom.shape(c.a, on_degenerate="ignore").area
        areas["b"] = geom.shape(c.b, on_degenerate="ignore").area
        limit = checks.bound(max(areas["a"], areas["b"]), s, perimeter, unit)
        for name, residual in checks.identity_errors(areas).items():
            assert residual <= limit, f"{name}: {residual:.3g} > {limit:.3g}, {c.id} ({c.label})"

    if family == "identical":  # op(A, A) is exact: nothing to round
        assert results["difference"].is_empty
        assert results["xor"].is_empty
        assert results["union"].area == results["intersection"].area
    if c.pieces:
        merged = geom.union_all(c.pieces, on_degenerate="ignore")
        assert checks.problems(merged) == [], f"{c.id}: union_all"
        limit = checks.bound(results["union"].area, s, perimeter, unit)
        assert abs(merged.area - results["union"].area) <= limit, c.id
        if size <= sc.FAMILIES[family].oracle_limit:
            truth = oracle.region_area(list(c.pieces), [None] * len(c.pieces), lambda *x: any(x))
            got = oracle.exact_area_of_output(merged.polygons)
            assert abs(got - truth) <= Fraction(limit), f"{c.id}: union_all area"


def _assert_on_plane(c: sc.StressCase, result: geom.Shape, op: str) -> None:
    """Lifted vertices sit on the result's plane to a few ulps of the coordinates, and
    that plane is the case's (within the 1e-9 coplanarity tolerance of geom)."""
    frame = result.frame
    assert frame is not None
    coords = result.coords
    magnitude = float(np.abs(coords).max())
    assert float(np.abs(frame.distance(coords)).max()) <= 16 * 2.0**-52 * magnitude, op
    assert c.normal is not None
    normal = np.asarray(c.normal) / np.linalg.norm(c.normal)
    assert abs(abs(float(normal @ frame.normal)) - 1.0) <= 1e-9, _describe(c, op)


def test_every_family_is_covered() -> None:
    """Each family of the issue is generated and run here at two sizes at least (3D:
    one, over every 2D family)."""
    expected = {
        "near_collinear", "vertex_on_edge", "ulp_vertices", "duplicates", "spikes",
        "self_touching", "identical", "ulp_shift", "opposite_edges", "nested",
        "huge_offset", "checkerboard", "fan", "circle", "tilted_3d",
    }  # fmt: skip
    assert set(sc.FAMILIES) == expected
    for family, spec in sc.FAMILIES.items():
        assert len(spec.test_sizes) >= (1 if family == "tilted_3d" else 2), family


def test_cases_are_reproducible() -> None:
    assert sc.case("near_collinear", 3, 12) == sc.case("near_collinear", 3, 12)
    assert sc.case("checkerboard", 1, 4).a != sc.case("checkerboard", 0, 4).a
