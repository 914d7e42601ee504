"""Dissolve and overlay of generated parcel layers: one process, Dask, dask-geopandas.

    .venv/bin/python -m benchmarks.scale --features 100000 --partitions 16

The layer: ``features`` parcels on a jittered grid (neighbours share their corner
vertices exactly, as a cadastre's do), a zone per 10 x 10 block of cells with one
parcel in twelve differing, and flood zones (24-gon blobs, one per 400 parcels)
overlapping them and each other. Timed, each on the same frames:

* ``geom``: :func:`geom.dissolve` by zone and :func:`geom.overlay` intersection
  with the flood zones, in this process;
* ``geom.dask``: the same through :mod:`geom.dask` on a ``distributed.LocalCluster``
  of each of ``--workers`` processes (one thread each; ``--workers 1 2`` for the
  scaling from one worker to two);
* ``dask-geopandas``: its ``dissolve`` by zone, and the overlay as users write it
  there (``sjoin`` of the parcels with the flood zones, then GEOS's intersection of
  each pair), on the cluster of the most workers (GEOS, the peer: not geom's answer).

``--source frame`` (the default) hands the layer over with
``dask_geopandas.from_geopandas`` (its partitions travel inside the task graph);
``--source parquet`` writes it first as a GeoParquet folder of ``--partitions`` files
and every Dask run reads it from there (:func:`geom.dask.read`), as a layer larger
than memory would be.

Also: peak resident memory of this process and of each worker, the tasks' busy
time (all of them, and the longest), and the scaling with workers projected from
the task stream: the busy time of all tasks over ``P`` workers, never below the
longest task, plus the time outside tasks, for ``P`` up to 32 (the machine has 2
cores, so beyond that it is a projection). Results go to standard output as JSON
and, with ``--markdown``, as the table of docs/scale.md.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ZONES = ("residential", "commercial", "industrial", "park", "agricultural", "mixed")


def parcels(count: int, seed: int = 1) -> Any:
    """About ``count`` quadrilateral parcels tiling a jittered grid, with zones."""
    import geopandas
    import shapely

    rng = np.random.default_rng(seed)
    columns = max(1, round(math.sqrt(count * 1.25)))
    rows = max(1, math.ceil(count / columns))
    nodes = np.stack(np.meshgrid(np.arange(columns + 1), np.arange(rows + 1), indexing="ij"), -1)
    nodes = nodes + rng.uniform(-0.25, 0.25, nodes.shape)
    i, j = np.meshgrid(np.arange(columns), np.arange(rows), indexing="ij")
    i, j = i.ravel()[:count], j.ravel()[:count]
    corners = [nodes[i, j], nodes[i + 1, j], nodes[i + 1, j + 1], nodes[i, j + 1], nodes[i, j]]
    rings = np.stack(corners, axis=1)  # (count, 5, 2), counter-clockwise, closed
    geometry = shapely.polygons(rings)
    block_zone = rng.integers(0, len(ZONES), size=(columns // 10 + 1, rows // 10 + 1))
    zone = block_zone[i // 10, j // 10]
    odd = rng.random(count) < 1 / 12
    zone[odd] = rng.integers(0, len(ZONES), size=int(odd.sum()))
    return geopandas.GeoDataFrame(
        {
            "parcel": np.arange(count),
            "zone": np.array(ZONES)[zone],
            "value": rng.integers(50, 5000, count) * 1000,
        },
        geometry=geometry,
    )


def flood(count: int, extent: tuple[float, float, float, float], seed: int = 2) -> Any:
    """``count`` wavy 24-gon flood zones over ``extent``."""
    import geopandas
    import shapely

    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = extent
    angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    shapes = []
    for _ in range(count):
        cx, cy = rng.uniform(x0, x1), rng.uniform(y0, y1)
        radius = rng.uniform(2, 6) * (1 + 0.2 * np.sin(rng.integers(2, 6) * angles))
        shapes.append(
            shapely.Polygon(
                np.column_stack([cx + radius * np.cos(angles), cy + radius * np.sin(angles)])
            )
        )
    return geopandas.GeoDataFrame(
        {"name": [f"F{k}" for k in range(count)], "risk": rng.integers(1, 4, count)},
        geometry=shapes,
    )


def timed(function: Any) -> tuple[float, Any]:
    start = time.perf_counter()
    out = function()
    return time.perf_counter() - start, out


def cpu_seconds() -> float:
    """CPU time this process has used, all its threads (the kernel's too): unlike wall
    time, it does not grow when other work shares the cores."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def timed_cpu(function: Any) -> tuple[float, float, Any]:
    """Wall seconds, CPU seconds of this process, and the result of ``function()``."""
    start = cpu_seconds()
    seconds, out = timed(function)
    return seconds, cpu_seconds() - start, out


def peak_mb() -> float:
    """This process's peak resident memory: VmHWM, the high-water mark of its own
    address space (ru_maxrss would carry over the parent's from before the exec of a
    spawned worker)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _peer_overlay(left: Any, right: Any) -> Any:
    """dask-geopandas' overlay as users write it: sjoin, then GEOS's pairwise intersection."""
    import dask_geopandas
    import geopandas
    import shapely

    from geom.dask import partition

    pairs = dask_geopandas.sjoin(left, right, predicate="intersects")

    def intersect(frame: Any, others: Any) -> Any:
        other = others.geometry.to_numpy()[frame["index_right"].to_numpy()]
        pieces = shapely.intersection(frame.geometry.to_numpy(), other)
        out = frame.drop(columns="index_right")
        out = out.set_geometry(geopandas.GeoSeries(pieces, index=frame.index))
        return out[~out.is_empty]

    meta = partition.meta_of(pairs).drop(columns="index_right")
    return pairs.map_partitions(intersect, right, meta=meta)


def busy_seconds(stream: list[dict[str, Any]]) -> list[float]:
    """Each task's compute time, from a task stream."""
    return [
        sum(s["stop"] - s["start"] for s in task["startstops"] if s["action"] == "compute")
        for task in stream
    ]


def projection(stream: list[dict[str, Any]], wall: float, workers: int) -> dict[str, float]:
    """Wall time projected for more workers: all tasks' busy time shared among them,
    never below the longest task (the last reduction is one task)."""
    busy = busy_seconds(stream)
    total, longest = sum(busy), max(busy, default=0.0)
    overhead = max(wall - total / workers, 0.0)  # partitioning pass, scheduling, transfer
    return {str(p): round(max(total / p, longest) + overhead, 2) for p in (1, 2, 4, 8, 16, 32)}


def run(
    features: int,
    partitions: int,
    workers: list[int],
    peers: bool,
    source: str = "frame",
    single: bool = True,
) -> dict[str, Any]:

    import geom

    layer = parcels(features)
    zones = flood(max(4, features // 400), tuple(layer.total_bounds))
    results: dict[str, Any] = {
        "features": len(layer),
        "flood_zones": len(zones),
        "partitions": partitions,
        "workers": workers,
        "source": source,
        "runs": {},
        "worker_peak_mb": {},
    }
    runs = results["runs"]
    if not single:  # the Dask runs only (a long run whose one-process figures are known)
        return _dask_runs(results, layer, zones, partitions, workers, peers, source)
    seconds, cpu, single_dissolve = timed_cpu(lambda: geom.dissolve(layer, by="zone"))
    runs["geom dissolve"] = {
        "seconds": round(seconds, 2),
        "cpu_seconds": round(cpu, 2),
        "rows": len(single_dissolve),
    }
    seconds, cpu, single_overlay = timed_cpu(lambda: geom.overlay(layer, zones, how="intersection"))
    runs["geom overlay"] = {
        "seconds": round(seconds, 2),
        "cpu_seconds": round(cpu, 2),
        "rows": len(single_overlay),
    }
    results["process_peak_mb"] = round(peak_mb())
    results["dissolved_area"] = float(single_dissolve.area.sum())
    return _dask_runs(results, layer, zones, partitions, workers, peers, source)


def _dask_runs(
    results: dict[str, Any],
    layer: Any,
    zones: Any,
    partitions: int,
    workers: list[int],
    peers: bool,
    source: str,
) -> dict[str, Any]:
    """The Dask runs, on each cluster size, into ``results``."""
    import dask_geopandas

    with tempfile.TemporaryDirectory() as folder:
        if source == "parquet":
            path = Path(folder) / "parcels.parquet"
            dask_geopandas.from_geopandas(layer, npartitions=partitions).to_parquet(path)
            layer = None  # the Dask runs read the files
        for count in workers:
            lazy_source = layer if layer is not None else Path(folder) / "parcels.parquet"
            _on_cluster(results, count, count == max(workers) and peers, lazy_source, zones)
    return results


def _on_cluster(
    results: dict[str, Any], workers: int, peers: bool, source: Any, zones: Any
) -> None:
    """The Dask runs on a LocalCluster of ``workers`` processes, into ``results``;
    ``source``: the parcels' GeoDataFrame, or the path of their GeoParquet folder."""
    import dask_geopandas
    import distributed

    import geom.dask

    runs, partitions = results["runs"], results["partitions"]
    with (
        distributed.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        client.run(lambda: __import__("geom.dask"))
        if isinstance(source, Path):
            lazy = geom.dask.read(source)
        else:
            lazy = dask_geopandas.from_geopandas(source, npartitions=partitions)
        flood_lazy = dask_geopandas.from_geopandas(zones, npartitions=1)
        for name, build in (
            ("geom.dask dissolve", lambda: geom.dask.dissolve(lazy, by="zone")),
            ("geom.dask overlay", lambda: geom.dask.overlay(lazy, flood_lazy, "intersection")),
        ):
            before = client.run(cpu_seconds)
            with distributed.get_task_stream(client) as stream:
                seconds, here, out = timed_cpu(lambda build=build: build().compute())
            after = client.run(cpu_seconds)
            busy = busy_seconds(stream.data)
            runs[f"{name}, {workers} worker{'s' if workers > 1 else ''}"] = {
                "seconds": round(seconds, 2),
                # the workers', then this process's (the partitioning pass, the graph,
                # the scheduler: a LocalCluster's scheduler runs here)
                "cpu_seconds": round(sum(after[w] - before[w] for w in after), 2),
                "client_cpu_seconds": round(here, 2),
                "rows": len(out),
                "busy_seconds": round(sum(busy), 2),
                "longest_task_seconds": round(max(busy, default=0.0), 2),
                "projected_seconds_by_workers": projection(stream.data, seconds, workers),
            }
        if peers:
            for name, build in (
                ("dask-geopandas dissolve", lambda: lazy.dissolve(by="zone")),
                ("dask-geopandas sjoin+intersection", lambda: _peer_overlay(lazy, zones)),
            ):
                before = client.run(cpu_seconds)
                seconds, here, out = timed_cpu(lambda build=build: build().compute())
                after = client.run(cpu_seconds)
                runs[f"{name}, {workers} workers"] = {
                    "seconds": round(seconds, 2),
                    "cpu_seconds": round(sum(after[w] - before[w] for w in after), 2),
                    "client_cpu_seconds": round(here, 2),
                    "rows": len(out),
                }
        peaks = client.run(peak_mb)
        results["worker_peak_mb"][str(workers)] = sorted(round(v) for v in peaks.values())


def markdown(results: dict[str, Any]) -> str:
    """The results as the tables of docs/scale.md."""
    lines = [
        f"{results['features']} parcels, {results['flood_zones']} flood zones, "
        f"{results['partitions']} partitions, source {results['source']}",
        "",
        "| run | seconds | CPU seconds (workers + here) | rows | busy / longest task, s "
        "| projected seconds for 1 / 2 / 4 / 8 / 16 / 32 workers |",
        "|---|---:|---:|---:|---|---|",
    ]
    for name, run in results["runs"].items():
        projected = run.get("projected_seconds_by_workers")
        cells = " / ".join(str(v) for v in projected.values()) if projected else ""
        busy = (
            f"{run['busy_seconds']} / {run['longest_task_seconds']}"
            if "busy_seconds" in run
            else ""
        )
        cpu = f"{run['cpu_seconds']}" + (
            f" + {run['client_cpu_seconds']}" if "client_cpu_seconds" in run else ""
        )
        lines.append(f"| {name} | {run['seconds']} | {cpu} | {run['rows']} | {busy} | {cells} |")
    peaks = "; ".join(
        f"{count} worker(s): {', '.join(str(m) for m in mbs)} MB"
        for count, mbs in results["worker_peak_mb"].items()
    )
    here = results.get("process_peak_mb", "(not measured)")
    lines += ["", f"Peak memory: this process {here} MB; {peaks}."]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--features", type=int, default=100_000)
    parser.add_argument("--partitions", type=int, default=16)
    parser.add_argument(
        "--workers", type=int, nargs="+", default=[2], help="Cluster sizes to run on."
    )
    parser.add_argument("--source", choices=("frame", "parquet"), default="frame")
    parser.add_argument("--no-peers", action="store_true", help="Skip dask-geopandas' runs.")
    parser.add_argument("--no-single", action="store_true", help="Skip the one-process runs.")
    parser.add_argument("--markdown", action="store_true")
    args = parser.parse_args()
    results = run(
        args.features,
        args.partitions,
        args.workers,
        not args.no_peers,
        args.source,
        single=not args.no_single,
    )
    print(json.dumps(results, indent=2))
    if args.markdown:
        print(markdown(results))


if __name__ == "__main__":
    main()
