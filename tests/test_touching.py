"""Rings that touch at points (``benchmarks/touching_cases.py``): every hole under the shell
that contains it.

For every case and operation the raw output is valid by geom's validator and by
shapely, reads back to its own area (``checks.problems``), and matches the exact
rational oracle in area and in ``area(result xor truth)``. The families must really
make assembly choose: a stated minimum of outputs has a hole whose box lies inside two
or more shells' boxes. A mutation test moves each such hole to every other candidate
shell and checks that the validators reject each mutant.
"""

from __future__ import annotations

import doctest
import functools
import importlib
from typing import Any

import pytest
import shapely

import geom
from benchmarks import checks, oracle
from benchmarks import touching_cases as tc

CASES = tc.cases()
IDS = [c.id for c in CASES]
# Outputs (of the 4 x 120) with a multi-candidate hole, at least; measured: 131.
MIN_MULTI_CANDIDATE = 110
# Mutants (one hole moved to another candidate shell), at least; measured: 256.
MIN_MUTANTS = 200


@functools.cache
def _results(key: str) -> dict[str, geom.Shape]:
    c = next(c for c in CASES if c.id == key)
    return {op: checks.run(op, c.a, c.b) for op in checks.OPS}


@pytest.mark.parametrize("c", CASES, ids=IDS)
def test_touching_case(c: tc.TouchingCase) -> None:
    results = _results(c.id)
    truths = oracle.boolean_areas(c.a, c.b)
    s = checks.side(c.a, c.b)
    for op, result in results.items():
        where = f"{c.id}, {op}; reproduce: touching_cases.case{(c.family, c.index, c.size)}"
        assert checks.problems(result) == [], where
        error, mismatch, truth = checks.oracle_errors(op, result, c.a, c.b, truth=truths[op])
        limit = checks.bound(float(truth), s, 0.0, 0.0)
        assert error <= limit, where
        assert mismatch <= limit, where


def test_families_make_assembly_choose() -> None:
    """Enough outputs have a hole with two or more candidate shells (the issue counted 9
    in 5,712 outputs of the other suites)."""
    count = sum(
        tc.multi_candidate_holes(checks.plane_polygons(r)) > 0
        for c in CASES
        for r in _results(c.id).values()
    )
    assert count >= MIN_MULTI_CANDIDATE


@functools.cache
def _mutants() -> list[tuple[str, list[list[Any]]]]:
    """Each output with one multi-candidate hole moved to each other candidate shell."""
    found = []
    for c in CASES:
        for op, result in _results(c.id).items():
            polygons = [[[tuple(p) for p in ring] for ring in poly] for poly in result.polygons]
            for m in tc.mutants(polygons):
                name = f"{c.id} {op}: hole {m.hole} of {m.owner} to {m.to}"
                found.append((name, m.polygons))
    return found


def test_enough_mutants() -> None:
    assert len(_mutants()) >= MIN_MUTANTS


def test_shapely_rejects_every_mutant() -> None:
    accepted = [
        name
        for name, mutant in _mutants()
        if shapely.is_valid(shapely.MultiPolygon([shapely.Polygon(p[0], p[1:]) for p in mutant]))
    ]
    assert accepted == []


def test_geom_rejects_every_mutant() -> None:
    accepted = [name for name, mutant in _mutants() if not geom.validate(tc.as_mapping(mutant))]
    assert accepted == []


def test_structure_check_sees_every_mutant() -> None:
    """The read-back of ``checks.structure_errors`` on its own: a mutant's shells minus
    their own holes cover more than its signed ring areas say."""
    missed = []
    for name, mutant in _mutants():
        read = checks.covered_area(mutant)
        if (
            abs(read.covered - read.signed)
            <= checks.STRUCTURE_RELATIVE * read.scale + read.rounding
        ):
            missed.append(name)
    assert missed == []


@pytest.mark.parametrize("name", ["benchmarks.touching_cases", "benchmarks.checks"])
def test_doctests(name: str) -> None:
    failures, tried = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert tried > 0
    assert failures == 0
