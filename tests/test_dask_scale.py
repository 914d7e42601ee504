"""benchmarks.scale's pieces that need no cluster: the generated layers, the projection
from a task stream, the CPU clock and the table."""

from __future__ import annotations

import pytest

from benchmarks import scale

shapely = pytest.importorskip("shapely")
pytest.importorskip("geopandas")


def test_parcels_tile_the_grid_and_flood_zones_overlap_them() -> None:
    layer = scale.parcels(300)
    assert len(layer) == 300
    assert all(shapely.is_valid(layer.geometry.values))
    union = shapely.union_all(layer.geometry.values)
    assert union.area == pytest.approx(layer.area.sum(), rel=1e-12)  # no overlaps, no gaps
    assert set(layer["zone"]) <= set(scale.ZONES)
    zones = scale.flood(8, tuple(layer.total_bounds))
    assert len(zones) == 8
    assert layer.geometry.values[0].equals_exact(scale.parcels(300).geometry.values[0], 0)


def stream(*busy: float) -> list[dict[str, object]]:
    return [
        {
            "startstops": [
                {"action": "transfer", "start": 0.0, "stop": 5.0},
                {"action": "compute", "start": 1.0, "stop": 1.0 + b},
            ]
        }
        for b in busy
    ]


def test_projection_shares_the_busy_time_never_below_the_longest_task() -> None:
    tasks = stream(4.0, 2.0, 2.0)  # 8 s of compute, the longest 4 s
    projected = scale.projection(tasks, wall=6.0, workers=2)  # 2 s outside tasks
    assert projected == {"1": 10.0, "2": 6.0, "4": 6.0, "8": 6.0, "16": 6.0, "32": 6.0}
    assert scale.busy_seconds(tasks) == [4.0, 2.0, 2.0]


def test_cpu_seconds_count_this_process_work() -> None:
    wall, cpu, total = scale.timed_cpu(lambda: sum(i * i for i in range(300_000)))
    assert total > 0
    assert cpu > 0
    assert wall > 0


def test_markdown_table() -> None:
    results = {
        "features": 10,
        "flood_zones": 4,
        "partitions": 2,
        "source": "parquet",
        "process_peak_mb": 100,
        "worker_peak_mb": {"2": [90, 95]},
        "runs": {
            "geom overlay": {"seconds": 1.0, "cpu_seconds": 0.5, "rows": 3},
            "geom.dask overlay, 2 workers": {
                "seconds": 2.0,
                "cpu_seconds": 1.5,
                "client_cpu_seconds": 0.25,
                "rows": 3,
                "busy_seconds": 1.8,
                "longest_task_seconds": 0.9,
                "projected_seconds_by_workers": {"1": 3.0, "2": 2.0},
            },
        },
    }
    lines = scale.markdown(results).splitlines()
    assert lines[0] == "10 parcels, 4 flood zones, 2 partitions, source parquet"
    assert lines[4] == "| geom overlay | 1.0 | 0.5 | 3 |  |  |"
    assert (
        lines[5]
        == "| geom.dask overlay, 2 workers | 2.0 | 1.5 + 0.25 | 3 | 1.8 / 0.9 | 3.0 / 2.0 |"
    )
    assert lines[-1] == "Peak memory: this process 100 MB; 2 worker(s): 90, 95 MB."
