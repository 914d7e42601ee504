"""Smoke test of the benchmark harness (``benchmarks/``): it runs and writes its report.

No timing is asserted (speed lives in ``benchmarks/``, never in a test);
this only checks that every family generates valid operands, that the harness runs the
smallest size of each family once, and that the report, its tables and plots appear.
Engines that are not installed (the ``bench`` extra) are left out by the harness.
"""

from __future__ import annotations

import doctest
import importlib
import itertools
import json
import shutil
import types
from pathlib import Path

import numpy as np
import pytest
import shapely
import shapely.geometry

import geom
from benchmarks import (
    compare_builds,
    cores,
    cross_sections,
    engines,
    families,
    measure,
    report,
    run,
)


@pytest.mark.parametrize("name", list(families.FAMILIES))
def test_family_is_seeded_and_valid(name: str) -> None:
    family = families.FAMILIES[name]
    case = family.make(family.quick[0])
    again = family.make(family.quick[0])
    for ours, theirs in ((case.a, again.a), (case.b, again.b)):
        np.testing.assert_array_equal(ours.coords, theirs.coords)
        geometry = measure.to_shapely(
            engines.Output(ours.coords, ours.ring_offsets, ours.polygon_offsets)
        )[0]
        assert shapely.is_valid(geometry), shapely.is_valid_reason(geometry)
        assert ours.area() == pytest.approx(geometry.area, rel=1e-12)


def test_nest_recovers_polygon_structure() -> None:
    # a shell with a hole holding an island, as oriented rings in a shuffled order
    shell = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=float)
    hole = np.array([[2, 2], [2, 8], [8, 8], [8, 2]], dtype=float)
    island = np.array([[4, 4], [6, 4], [6, 6], [4, 6]], dtype=float)
    coords = np.concatenate([island, hole, shell])
    out = engines.Output(coords, np.array([0, 4, 8, 12]), None)
    geometry, problem = measure.to_shapely(out)
    assert problem is None
    assert shapely.is_valid(geometry)
    assert geometry.area == pytest.approx(100 - 36 + 4)
    assert measure.area(out) == pytest.approx(68)
    assert measure.exact_area(out) == 68


def test_harness_writes_the_report(tmp_path: Path) -> None:
    arguments = ["--sizes", "smallest", "--repeats", "1", "--no-memory", "--output", str(tmp_path)]
    status = run.main(arguments)
    assert status == 0
    page = (tmp_path / "benchmarks.md").read_text()
    assert "## Targets" in page
    for name in families.FAMILIES:
        assert f"### {name} — " in page
    assert "## Layers: dissolve and overlay" in page  # benchmarks.layer_runs, as an extra
    assert "Layer dissolve (issue 17)" in page
    assert "Layer overlay (issue 17)" in page
    data = json.loads((tmp_path / "benchmarks.json").read_text())
    records = [run.Record(**r) for r in data["records"]]
    assert {r.family for r in records} == set(families.FAMILIES)
    ours = [r for r in records if r.engine == "geom"]
    assert len(ours) == len(families.FAMILIES) * len(engines.OPS)
    assert all(r.status == "ok" and r.valid and r.error is not None for r in ours)
    assert all(r.error < 1e-9 for r in ours if r.reference == "exact")  # type: ignore[operator]
    assert len(report.targets(records)) == 9  # issue 3's five, two of memory, two of layers
    layer_targets = report.targets(records, data["meta"])[-2:]
    assert all(t.passed is None for t in report.targets(records)[-2:])  # no layers measured
    assert all(t.lines for t in layer_targets)  # the smallest run's sizes, listed
    # beyond the cases: small calls against shapely, one core against two
    assert "## Small calls: fixed costs" in page
    assert {c["case"] for c in data["meta"]["small_calls"]} == {"octagons", "stars 100"}
    if len(cores.cores_available()) >= 2:
        assert "## One core against two" in page
        assert [t["family"] for t in data["meta"]["cores"]] == list(families.FAMILIES)
    pytest.importorskip("matplotlib")
    assert (tmp_path / "img" / "time_vs_error.png").stat().st_size > 0
    assert (tmp_path / "img" / "time_vs_size.png").stat().st_size > 0


def test_peak_memory_is_measured_in_a_fresh_process() -> None:
    if not measure.memory_supported():
        pytest.skip("peak memory needs Linux's /proc/self/clear_refs")
    small = measure.fresh_peak_memory("geom", "stars", 100, ["union"])
    large = measure.fresh_peak_memory("geom", "stars", 1000, ["union"])
    assert set(small) == set(large) == {"union"}
    # the call's own data is measured: some, and more for ten times the vertices
    assert 0 < small["union"] < large["union"]


@pytest.mark.parametrize("rule", cross_sections.RULES)
def test_cross_section_reads_the_fill_rule(rule: str) -> None:
    # two counter-clockwise unit squares overlapping in a 0.5 x 1 strip, and one clockwise
    # square apart: windings 1, 2 (the strip), -1; the areas each rule fills are exact
    a = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    b = a + [0.5, 0.0]
    c = (a + [3.0, 0.0])[::-1]
    expected = {"evenodd": 2.0, "nonzero": 2.5, "positive": 1.5, "negative": 1.0}
    assert cross_sections.cross_section([a, b, c], rule).area() == pytest.approx(expected[rule])


@pytest.mark.parametrize(
    "name",
    [
        "benchmarks.cross_sections",
        "benchmarks.compare_builds",
        "benchmarks.instructions",
        "benchmarks.cores",
        "benchmarks.small_calls",
        "benchmarks.report_sections",
        "benchmarks.batch_service",
        "benchmarks.union_all_builds",
        "benchmarks.peak_memory",
    ],
)
def test_doctests(name: str) -> None:
    module = importlib.import_module(name)
    failures, tried = doctest.testmod(module)
    assert tried > 0
    assert failures == 0


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not installed")
def test_instruction_counts_of_one_build_repeat_exactly() -> None:
    """Two runs of one build under callgrind execute the same instructions: the count is
    what `benchmarks.instructions` compares builds by."""
    from benchmarks import instructions

    build = Path(geom._kernel.__file__)
    first, second = (instructions.count(build, ("stars", 100, "union")) for _ in range(2))
    assert first.instructions > 100_000
    assert first.instructions == second.instructions
    assert first.mispredicts > 0


def test_robustness_projects_3d_cases_as_geom_does() -> None:
    from benchmarks import robustness, stress_cases

    case = stress_cases.case("tilted_3d", 0, 8)
    a, b = robustness._plane_inputs(case)
    # the operands in the plane (what every engine gets) have the 3D operands' areas
    for planar, spatial in ((a, case.a), (b, case.b)):
        expected = geom.shape(spatial, on_degenerate="ignore").area
        assert shapely.geometry.shape(planar).area == pytest.approx(expected, rel=1e-12)


def test_compare_builds_times_copies_of_one_build_alike(tmp_path: Path) -> None:
    source = Path(geom._kernel.__file__)
    copies = []
    for name in ("before", "after"):
        copy = tmp_path / f"{name}.so"
        copy.write_bytes(source.read_bytes())
        copies.append(compare_builds.load_kernel(copy))
    (timing,) = compare_builds.compare(copies, [("circles", 1000, "xor")], rounds=6)
    assert timing.same_output
    assert timing.ratios[0] == 1.0
    assert all(m > 0 for m in timing.medians)
    # The two copies are the same code: far from a 2x difference, however noisy the host.
    assert 0.5 < timing.ratios[1] < 2.0


@pytest.mark.parametrize("builds", [1, 2, 3, 5])
def test_compare_builds_gives_every_build_every_place(builds: int) -> None:
    rounds = 4 * builds
    order = compare_builds.call_order(rounds, builds)
    assert all(sorted(r) == list(range(builds)) for r in order)
    # every build in every place equally often
    for place in range(builds):
        counts = [sum(r[place] == k for r in order) for k in range(builds)]
        assert counts == [rounds // builds] * builds
    # from three builds on, no build runs twice in a row across a round's end
    if builds >= 3:
        assert all(a[-1] != b[0] for a, b in itertools.pairwise(order))


def test_compare_builds_reports_builds_that_disagree() -> None:
    class Kernel:
        def __init__(self, shift: float) -> None:
            self.shift = shift

        def boolean(self, op: str, a: tuple, b: tuple) -> tuple:  # type: ignore[type-arg]
            return (a[0] + self.shift, a[1], a[2], 1.0, [])

    kernels = [Kernel(0.0), Kernel(0.0), Kernel(1e-9)]
    (agree,) = compare_builds.compare(kernels[:2], [("stars", 100, "union")], rounds=2)  # type: ignore[arg-type]
    (differ,) = compare_builds.compare(kernels, [("stars", 100, "union")], rounds=2)  # type: ignore[arg-type]
    assert agree.same_output
    assert not differ.same_output


@pytest.mark.parametrize("power", [1.0, 1.5])
def test_interleaved_slope_reads_the_cost_of_an_operation(
    power: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    # An engine whose operation costs vertices**power on a clock of the test's own: the
    # slope read is that power, and every size is called once a round. (A real clock
    # would read the machine's load: a busy-wait overshoots when it is descheduled.)
    calls: list[int] = []
    now = [0.0]

    def operate(op: str, native: int) -> None:
        calls.append(native)
        now[0] += 2e-8 * native**power

    monkeypatch.setattr(measure, "time", types.SimpleNamespace(perf_counter=lambda: now[0]))
    fake = engines.Engine(
        "fake",
        "fake",
        "costs vertices**power",
        lambda a, b: len(a.coords) + len(b.coords),
        operate,
        lambda result, native: None,  # type: ignore[arg-type,return-value]
    )
    cases = [families.FAMILIES["circles"].make(size) for size in (2_000, 10_000)]
    slope = measure.interleaved_slope(fake, "union", cases, rounds=9)
    assert slope == pytest.approx(power, abs=0.15)
    # one warm-up call per size, then each round calls each size once
    timed = calls[len(cases) :]
    assert len(timed) == 9 * len(cases)
    sizes = sorted(c.vertices for c in cases)
    assert all(sorted(pair) == sizes for pair in zip(timed[::2], timed[1::2], strict=True))


def test_scaling_target_reads_the_interleaved_slopes() -> None:
    # Records whose medians say 1.5 (a miss) and interleaved slopes that say 1.0.
    def record(size: int, seconds: float) -> run.Record:
        return run.Record(
            family="blobs",
            size=size,
            vertices=2 * size,
            op="union",
            engine="geom",
            op_seconds=[seconds],
            whole_seconds=[seconds],
        )

    records = [record(10_000, 1e-3), record(50_000, 1e-3 * 5**1.5)]
    tables = next(t for t in report.targets(records) if "slope" in t.title)
    assert tables.passed is False
    meta = {"slopes": {"blobs union": 1.0}, "slope_rounds": 31}
    target = next(t for t in report.targets(records, meta) if "slope" in t.title)
    assert target.passed is True
    assert "blobs union: 1.00 (1.50)" in target.lines
