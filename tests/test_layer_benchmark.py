"""The generated administrative layers (``benchmarks/layers.py``) and the layer
dissolve/overlay benchmark's engines (``benchmarks/layer_engines.py``), on a small layer.

No timing is asserted: this checks that the generators are seeded and make valid
coverages with the features the benchmark is about (shared borders, slivers, holes,
islands in holes), and that geom's dissolve and overlay answers on them are valid by
geom's validator and by shapely and agree with shapely's areas per group and per piece.
"""

from __future__ import annotations

import hashlib
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")
pytest.importorskip("geopandas")

import geom  # noqa: E402
from benchmarks import layer_engines, layer_report, layer_runs, layers  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SIZE = 100


@pytest.fixture(scope="module")
def case() -> layer_engines.LayerCase:
    return layer_runs.make_case(SIZE)


def _digest(layer: layers.Layer) -> str:
    parts = (layer.coords, layer.ring_offsets, layer.polygon_offsets, layer.part_offsets)
    return hashlib.sha256(b"".join(np.ascontiguousarray(p).tobytes() for p in parts)).hexdigest()


def test_layers_are_seeded() -> None:
    for make in (layers.parcels, layers.districts):
        first, again = make(SIZE), make(SIZE)
        assert _digest(first) == _digest(again)
        np.testing.assert_array_equal(first.zone, again.zone)
        assert _digest(make(SIZE, seed=1)) != _digest(first)
    # another interpreter, with another hash seed, draws the same layer
    code = (
        "from benchmarks import layers; from tests.test_layer_benchmark import _digest; "
        f"print(_digest(layers.parcels({SIZE})))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
        env={"PYTHONHASHSEED": "12345", "PATH": ""},
    )
    assert out.stdout.strip() == _digest(layers.parcels(SIZE))


@pytest.mark.parametrize("make", [layers.parcels, layers.districts])
def test_features_are_valid_and_tile(make: object) -> None:
    layer = make(SIZE)  # type: ignore[operator]
    features = layer.shapely()
    reasons = [shapely.is_valid_reason(g) for g in features if not shapely.is_valid(g)]
    assert not reasons
    for k in range(layer.features):
        f = layer.feature(k)
        assert not len(geom.validate(geom.Shape(f.coords, f.ring_offsets, f.polygon_offsets)))
    # a coverage: no two features overlap, so the union's area is the sum of theirs
    union = shapely.union_all(features)
    assert union.area == pytest.approx(float(shapely.area(features).sum()), rel=1e-12)
    assert bool(shapely.coverage_is_valid(features))


def _directed_edges(layer: layers.Layer) -> Counter[tuple[tuple[float, float], ...]]:
    edges: Counter[tuple[tuple[float, float], ...]] = Counter()
    for start, end in zip(layer.ring_offsets[:-1], layer.ring_offsets[1:], strict=True):
        ring = [tuple(p) for p in layer.coords[start:end].tolist()]
        for k, p in enumerate(ring):
            edges[(p, ring[(k + 1) % len(ring)])] += 1
    return edges


def test_parcels_share_borders_vertex_for_vertex(case: layer_engines.LayerCase) -> None:
    edges = _directed_edges(case.parcels)
    assert max(edges.values()) == 1  # no edge walked twice the same way
    shared = sum(1 for (p, q) in edges if (q, p) in edges)
    # every edge inside the grid is walked both ways: most edges are shared
    assert shared > 0.6 * len(edges)


def test_parcels_have_slivers_holes_and_islands(case: layer_engines.LayerCase) -> None:
    parcels = case.parcels
    assert parcels.features > SIZE  # a sliver is a feature of its own
    polygons = np.diff(parcels.part_offsets)
    rings = np.diff(parcels.polygon_offsets)
    assert (polygons == 2).any()  # a kiosk in a courtyard: a MultiPolygon
    assert (rings == 2).any()  # a courtyard hole
    areas = shapely.area(parcels.shapely())
    assert areas.min() < 0.05 * np.median(areas)  # slivers
    assert set(parcels.zone_labels().tolist()) <= set(layers.ZONES)
    assert case.districts.features >= 4


@pytest.mark.parametrize("task", layer_engines.TASKS)
def test_geom_answers_are_valid_and_agree_with_shapely(
    case: layer_engines.LayerCase, task: str
) -> None:
    engines, _ = layer_engines.available(task)
    by_name = {e.name: e for e in engines}
    reference = by_name[layer_runs.REFERENCE[task]]
    theirs = reference.output(reference.operate(reference.convert(case)), None)
    scale = float(case.parcels.all_polygons().area())
    ours = [e for e in engines if e.name.startswith("geom")]
    assert ours
    for engine in ours:
        native = engine.convert(case)
        pieces = engine.output(engine.operate(native), native)
        result = layer_runs.check(pieces, theirs, scale, by_geom=True)
        assert result.valid, result.reason
        assert result.geom_valid, result.reason
        assert result.error is not None
        assert result.error < 1e-12, (engine.name, result.error)
        assert {p.key for p in pieces} == {p.key for p in theirs}


def test_dissolve_by_zone_has_one_answer_per_zone(case: layer_engines.LayerCase) -> None:
    (engine, *_), _ = layer_engines.available("dissolve by zone")
    native = engine.convert(case)
    pieces = engine.output(engine.operate(native), native)
    assert sorted(p.key for p in pieces) == sorted(set(case.parcels.zone_labels().tolist()))


def test_the_benchmark_runs_and_reports() -> None:
    records = layer_runs.measure_all([SIZE], repeats=1, budget=5.0)
    assert {r.task for r in records} == set(layer_engines.TASKS)
    assert all(r.status == "ok" for r in records), [r.status for r in records]
    ours = [r for r in records if r.engine.startswith("geom")]
    assert all(r.valid and r.geom_valid for r in ours)
    rows = layer_runs.as_dicts(records)
    page = "\n".join(layer_report.section({"layers": rows}))
    for task in layer_engines.TASKS:
        assert f"### Layers: {task}" in page
    titles = [title for title, _, _ in layer_report.verdicts({"layers": rows})]
    assert len(titles) == 2
