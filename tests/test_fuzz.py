"""Hypothesis fuzz of the whole Python path, with shrinking: random and structured
operands, every operation, both fill semantics.

Two strategies, as in the cargo-fuzz target (``crates/geom-kernel/fuzz``):

- *random*: rings of 0-8 points of a 13 x 13 lattice (so shared vertices, collinear
  overlaps, repeated points, spikes and self-crossings are common), mapped by a scale
  (powers of two and non-dyadic factors from 1e-9 to 3.7e12) and an offset (up to
  1e15), some points moved by one ulp, under any fill rule;
- *structured*: a case of the stress families (``benchmarks/stress_cases.py``) under an
  exact symmetry (swap of axes, reflection, scaling by a power of two, translation by
  a multiple of a large power of two), so the degeneracies survive the map.

Every example must finish without an exception, give valid output (shapely and geom's
validator, RFC 7946 winding) for every operation, satisfy the area identities within
the bound of ``benchmarks/checks.py``, and, when small, match the exact oracle (the area of
``result xor truth``). A failure prints the shrunk case as a regression fixture ready
for ``benchmarks.checks.dump_regression`` (then ``tests/test_regressions.py`` keeps it).

CI runs a bounded, derandomized set. For a longer, random run:
``GEOM_FUZZ_EXAMPLES=20000 .venv/bin/python -m pytest -q tests/test_fuzz.py``.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import geom
from benchmarks import checks, oracle
from benchmarks import stress_cases as sc

EXAMPLES = int(os.environ.get("GEOM_FUZZ_EXAMPLES", "0"))
SETTINGS = settings(
    max_examples=EXAMPLES or 80,
    derandomize=not EXAMPLES,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
FILLS = (None, "evenodd", "nonzero", "positive", "negative")
SCALES = (1.0, 0.1, 2.0**-20, 1e-9, 3.7e12, 1 / 3)
OFFSETS = (0.0, 1.0, -7.5, 1e6, 1e15)
ORACLE_VERTICES = 24  # the exact oracle is quick up to about this many


def _ulp(value: float, k: int) -> float:
    return math.nextafter(value, math.inf if k > 0 else -math.inf) if k else value


@st.composite
def random_operands(draw: st.DrawFn) -> dict[str, Any]:
    scale = draw(st.sampled_from(SCALES))
    ox, oy = draw(st.sampled_from(OFFSETS)), draw(st.sampled_from(OFFSETS))
    polygons = []
    for _ in range(draw(st.integers(0, 3))):
        rings = []
        for _ in range(draw(st.integers(1, 2))):
            points = draw(
                st.lists(
                    st.tuples(
                        st.integers(0, 12), st.integers(0, 12), st.sampled_from((0, 0, 0, 1, -1))
                    ),
                    max_size=8,
                )
            )
            rings.append([[_ulp(ox + x * scale, k), oy + y * scale] for x, y, k in points])
        polygons.append(rings)
    return {"type": "MultiPolygon", "coordinates": polygons}


SYMMETRIES = ("identity", "swap", "reflect", "scale", "translate")


def _apply(geometry: dict[str, Any], symmetry: str, k: int) -> dict[str, Any]:
    """An exact map of every coordinate (no rounding): the case's degeneracies stay."""

    def point(x: float, y: float) -> list[float]:
        if symmetry == "swap":
            return [y, x]
        if symmetry == "reflect":
            return [-x, y]
        if symmetry == "scale":
            return [math.ldexp(x, k), math.ldexp(y, k)]
        if symmetry == "translate":  # by a multiple of 2^k where the data is coarser
            return [x + math.ldexp(3, k), y - math.ldexp(5, k)]
        return [x, y]

    polygons = (
        geometry["coordinates"] if geometry["type"] == "MultiPolygon" else [geometry["coordinates"]]
    )
    return {
        "type": "MultiPolygon",
        "coordinates": [[[point(x, y) for x, y in ring] for ring in poly] for poly in polygons],
    }


@st.composite
def structured_pairs(draw: st.DrawFn) -> tuple[dict[str, Any], dict[str, Any], str]:
    family = draw(st.sampled_from(sc.FAMILIES_2D))
    spec = sc.FAMILIES[family]
    c = sc.case(family, draw(st.integers(0, 50)), spec.test_sizes[0])
    symmetry = draw(st.sampled_from(SYMMETRIES))
    k = draw(st.integers(-30, 30)) if symmetry == "scale" else draw(st.integers(-2, 3))
    a, b = _apply(c.a, symmetry, k), _apply(c.b, symmetry, k)
    return a, b, f"{c.id} under {symmetry}({k})"


def _vertices(*geometries: dict[str, Any]) -> int:
    return sum(len(ring) for g in geometries for poly in g["coordinates"] for ring in poly)


def _reproducer(a: Any, b: Any, fill_a: str | None, fill_b: str | None, why: str) -> str:
    case = {"name": "fuzz_...", "source": "tests/test_fuzz.py", "op": "all", "a": a, "b": b,
            "fill_a": fill_a, "fill_b": fill_b, "why": why}  # fmt: skip
    return "save with benchmarks.checks.dump_regression(" + json.dumps(case) + ")"


def check_everything(a: Any, b: Any, fill_a: str | None, fill_b: str | None, where: str) -> None:
    results = {op: checks.run(op, a, b, fill_a, fill_b) for op in checks.OPS}
    for op, result in results.items():
        found = checks.problems(result)
        assert found == [], f"{op}: {found}\n" + _reproducer(a, b, fill_a, fill_b, where)

    sa, sb = checks.operands(a, b, fill_a, fill_b)
    areas = {op: r.area for op, r in results.items()}
    areas["a"], areas["b"] = sa.area, sb.area
    unit = max(checks.rounding_unit(r) for r in results.values())
    s = checks.side(a, b)
    perimeter = sc.perimeter(a) + sc.perimeter(b)
    limit = checks.bound(max(areas["a"], areas["b"]), s, perimeter, unit)
    for name, residual in checks.identity_errors(areas).items():
        assert residual <= limit, f"{name}: {residual:.3g} > {limit:.3g}\n" + _reproducer(
            a, b, fill_a, fill_b, where
        )

    if _vertices(a, b) <= ORACLE_VERTICES:
        truths = oracle.boolean_areas(a, b, fill_a, fill_b)
        for op, result in results.items():
            error, mismatch, truth = checks.oracle_errors(
                op, result, a, b, fill_a, fill_b, truth=truths[op]
            )
            limit = checks.bound(float(truth), s, perimeter, unit)
            message = (
                f"{op}: area error {float(error):.3g}, xor with truth {float(mismatch):.3g} "
                f"> {limit:.3g}\n" + _reproducer(a, b, fill_a, fill_b, where)
            )
            assert error <= limit, message
            assert mismatch <= limit, message


@SETTINGS
@given(random_operands(), random_operands(), st.sampled_from(FILLS), st.sampled_from(FILLS))
def test_fuzz_random(a: dict, b: dict, fill_a: str | None, fill_b: str | None) -> None:
    check_everything(a, b, fill_a, fill_b, "random lattice operands")


@SETTINGS
@given(structured_pairs())
def test_fuzz_structured(pair: tuple[dict, dict, str]) -> None:
    a, b, where = pair
    check_everything(a, b, None, None, where)


@SETTINGS
@given(st.lists(random_operands(), min_size=1, max_size=4))
def test_fuzz_union_all(operands: list[dict]) -> None:
    """union_all of several operands is valid and equals the chain of unions."""
    merged = geom.union_all(operands, on_degenerate="ignore")
    assert checks.problems(merged) == [], json.dumps(operands)
    chained = geom.union_all(operands[:1], on_degenerate="ignore")
    for operand in operands[1:]:
        chained = geom.union(chained, operand, on_degenerate="ignore")
    s = checks.side(*operands)
    perimeter = sum(sc.perimeter(o) for o in operands)
    unit = max(checks.rounding_unit(merged), checks.rounding_unit(chained))
    mismatch = oracle.region_area(
        [merged.polygons, chained.polygons], [None, None], lambda x, y: x != y
    )
    assert mismatch <= len(operands) * checks.bound(merged.area, s, perimeter, unit), json.dumps(
        operands
    )
