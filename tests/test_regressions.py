"""Named regression cases, run through the Python API: ``tests/fixtures/regressions/``.

Each fixture is ``{"name", "source", "op", "a", "b", "fill_a", "fill_b", "why"}``
(``op`` is one operation or ``"all"``; optional ``grid_size``, and ``xfail`` with the
reason when it reproduces a known kernel bug). The cargo-fuzz finds of
``crates/geom-kernel/tests/regressions.rs`` are mirrored here with their inputs
decoded exactly as there; every later failure found by the stress suite, the
hypothesis fuzz or cargo-fuzz becomes one more file (``benchmarks.checks.dump_regression``).

Per case and operation: no exception, valid output (shapely and geom's validator,
RFC 7946 winding), and the exact oracle's area within the bound of ``benchmarks/checks.py``.

``tests/fixtures/validator/`` holds cases where geom's own validator is wrong, with
the truth (``valid``) decided by GEOS and exact rational orientation tests.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import shapely

import geom
from benchmarks import checks, oracle
from benchmarks import stress_cases as sc

CASES = checks.load_regressions()
VALIDATOR_CASES = [
    json.loads(path.read_text())
    for path in sorted((Path(__file__).parent / "fixtures" / "validator").glob("*.json"))
]


def _params() -> list[Any]:
    params = []
    for case in CASES:
        ops = checks.OPS if case["op"] == "all" else (case["op"],)
        marks = [pytest.mark.xfail(strict=True, reason=case["xfail"])] if case.get("xfail") else []
        for op in ops:
            params.append(pytest.param(case, op, marks=marks, id=f"{case['name']}-{op}"))
    return params


@pytest.mark.parametrize(("case", "op"), _params())
def test_regression(case: dict[str, Any], op: str) -> None:
    a, b = checks.operands(case["a"], case["b"], case["fill_a"], case["fill_b"])
    result = geom.boolean(op, a, b, grid_size=case.get("grid_size"), on_degenerate="ignore")
    assert checks.problems(result) == [], case["why"]
    if case.get("grid_size") is None:
        error, mismatch, truth = checks.oracle_errors(
            op, result, case["a"], case["b"], case["fill_a"], case["fill_b"]
        )
        perimeter = sc.perimeter(case["a"]) + sc.perimeter(case["b"])
        limit = checks.bound(
            float(truth), checks.side(case["a"], case["b"]), perimeter, checks.rounding_unit(result)
        )
        assert error <= limit
        assert mismatch <= limit


def test_fixtures_are_well_formed() -> None:
    names = [case["name"] for case in CASES]
    assert len(names) == len(set(names))
    for case in CASES:
        assert case["op"] in (*checks.OPS, "all"), case["name"]
        path = checks.FIXTURES / f"{case['name']}.json"
        assert path.exists(), f"{case['name']}: the file is named after the case"
    # the two fuzz finds of crates/geom-kernel/tests/regressions.rs are mirrored
    assert {
        "nearly_parallel_crossings_walking_along_an_edge",
        "touch_inside_an_edge_after_collinear_vertex_removal",
    } <= set(names)


def test_the_first_fuzz_find_decodes_as_in_rust() -> None:
    """b is one polygon of five vertices and a second polygon of one empty ring, as the
    Rust test's offsets ``[0, 5, 5]`` / ``[0, 1, 2]`` say."""
    (case,) = [c for c in CASES if c["name"] == "nearly_parallel_crossings_walking_along_an_edge"]
    b = geom.shape(case["b"], fill_rule="negative", on_degenerate="ignore")
    assert b._ring_offsets.tolist() == [0, 5, 5]
    assert b._polygon_offsets.tolist() == [0, 1, 2]
    assert b._coords[4].tolist() == [8e-09, 0.0]


@pytest.mark.parametrize(
    "case",
    [
        pytest.param(c, marks=[pytest.mark.xfail(strict=True, reason=c["xfail"])], id=c["name"])
        if c.get("xfail")
        else pytest.param(c, id=c["name"])
        for c in VALIDATOR_CASES
    ],
)
def test_validator_case(case: dict[str, Any]) -> None:
    truth = bool(shapely.is_valid(shapely.geometry.shape(case["geometry"])))
    assert truth == case["valid"], "the fixture's truth is GEOS's"
    assert (geom.validate(case["geometry"]) == []) == case["valid"], case["why"]


def test_oracle_agrees_with_the_validator_fixtures() -> None:
    """The truth of the validator fixtures, exactly: a valid multipolygon's parts do
    not overlap, so its area equals the sum of its rings' areas."""
    for case in VALIDATOR_CASES:
        g = case["geometry"]
        covered = oracle.exact_areas_of_result(g)
        summed = oracle.exact_area_of_output(g)
        assert (covered == summed) == case["valid"], case["name"]
