"""geom.dask on a distributed.LocalCluster of 2 worker processes, started and stopped
here: answers identical to single-process geom.overlay / geom.dissolve (same pieces,
same attributes, areas within 1e-12 of the extent, every geometry valid by geom's
validator and shapely's), with a feature crossing every partition border, a worker
killed mid-run, peak memory per worker, and the inputs read in chunks.
"""

from __future__ import annotations

import json
import os
import resource
import signal
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import geom
from tests import layers

geopandas = pytest.importorskip("geopandas")
pd = pytest.importorskip("pandas")
shapely = pytest.importorskip("shapely")
dask = pytest.importorskip("dask")
dask_geopandas = pytest.importorskip("dask_geopandas")
distributed = pytest.importorskip("distributed")
import geom.dask  # noqa: E402
from geom.dask import partition  # noqa: E402

HOWS = ("intersection", "union", "identity", "symmetric_difference", "difference")

PEAK_MEMORY = 1 << 30
"""Peak resident memory allowed per worker on these layers (it measures ~250 MB:
the interpreter, geopandas, dask and the partitions in flight)."""


@pytest.fixture(scope="module")
def client() -> Any:
    # the scheduler's HTTP server on a free port: with the default (8787) a cluster
    # already running on this host turns the test into a port-in-use warning
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as connected,
    ):
        yield connected


@pytest.fixture(scope="module")
def parcels() -> Any:
    """Four rows of 60 parcels: holes, islands in holes, shared edges; cut into 3 input
    partitions and 4 to 11 spatial ones, so that pieces and groups cross borders."""
    return geopandas.GeoDataFrame.from_features(layers.parcels()["features"][:240])


@pytest.fixture(scope="module")
def flood() -> Any:
    return geopandas.GeoDataFrame.from_features(layers.flood()["features"])


def ordered(frame: Any) -> Any:
    """Rows sorted by their attributes (the Dask result comes partition by partition),
    attribute columns as objects (Dask reads strings as its own dtype)."""
    data = frame.drop(columns=frame.geometry.name).astype(object)
    data = data.where(data.notna(), None)
    keys = data.map(repr)
    order = (
        np.lexsort([keys[c].to_numpy() for c in reversed(keys.columns)])
        if len(keys.columns)
        else np.arange(len(frame))
    )
    out = data.iloc[order].reset_index(drop=True)
    out["geometry"] = frame.geometry.to_numpy()[order]
    return out


def assert_same_answer(ours: Any, single: Any) -> None:
    assert list(ours.columns) == list(single.columns)
    assert len(ours) == len(single)
    a, b = ordered(ours), ordered(single)
    pd.testing.assert_frame_equal(a.drop(columns="geometry"), b.drop(columns="geometry"))
    if len(b):
        x0, y0, x1, y1 = shapely.total_bounds(b["geometry"].to_numpy())
        scale = (x1 - x0) * (y1 - y0)
        areas = shapely.area(a["geometry"].to_numpy()) - shapely.area(b["geometry"].to_numpy())
        assert np.abs(areas).max() <= 1e-12 * scale
        apart = shapely.symmetric_difference(a["geometry"].to_numpy(), b["geometry"].to_numpy())
        assert shapely.area(apart).max() <= 1e-12 * scale
    for geometry in ours.geometry:
        assert shapely.is_valid(geometry), shapely.is_valid_reason(geometry)
        assert geom.validate(geometry) == []


def test_overlay_on_the_cluster_is_the_single_process_answer(
    client: Any, parcels: Any, flood: Any
) -> None:
    # identity's tasks are union's left ones, difference's are xor's: test_features_
    # crossing_every_border runs all five; one compute call for the three (one round trip)
    hows = ("intersection", "union", "symmetric_difference")
    left = dask_geopandas.from_geopandas(parcels, npartitions=3)
    right = dask_geopandas.from_geopandas(flood, npartitions=2)
    lazy = [geom.dask.overlay(left, right, how=how, npartitions=4) for how in hows]
    for how, ours in zip(hows, dask.compute(*lazy), strict=True):
        assert len(ours) > 40, how
        assert_same_answer(ours, geom.overlay(parcels, flood, how=how))


def test_dissolve_on_the_cluster_is_the_single_process_answer(client: Any, parcels: Any) -> None:
    cases = [(None, "first"), ("zone", "first"), ("block", {"value": "sum", "year": "mean"})]
    layer = dask_geopandas.from_geopandas(parcels, npartitions=3)
    lazy = [geom.dask.dissolve(layer, by=by, agg=agg, npartitions=11) for by, agg in cases]
    for (by, agg), ours in zip(cases, dask.compute(*lazy), strict=True):
        single = geom.dissolve(parcels, by=by, aggfunc=agg)
        assert list(ours.index.astype(object)) == list(single.index.astype(object))  # sorted
        assert_same_answer(ours, single)
    # the peak resident memory of each worker, after this and whatever ran before
    peaks = client.run(peak_memory)
    assert len(peaks) == 2
    assert all(0 < peak < PEAK_MEMORY for peak in peaks.values()), peaks


def test_union_all_clip_and_erase_on_the_cluster(client: Any, parcels: Any, flood: Any) -> None:
    layer = dask_geopandas.from_geopandas(parcels, npartitions=3)
    x0, y0, x1, y1 = parcels.total_bounds
    zone = shapely.Polygon([(x0, y0), (x1, (y0 + y1) / 2), ((x0 + x1) / 2, y1)])
    union = geom.dask.union_all(layer, npartitions=9).compute()  # a Delayed: on its own
    clipped, erased = dask.compute(geom.dask.clip(layer, zone), geom.dask.erase(layer, zone))
    expected = geom.union_all(parcels)
    assert union.area == pytest.approx(expected.area, rel=1e-12)
    assert geom.xor(union, expected).area <= 1e-12 * expected.area
    inside = geom.boolean_each("intersection", list(parcels.geometry), zone)
    outside = geom.boolean_each("difference", list(parcels.geometry), zone)
    assert list(clipped.index) == [k for k, s in enumerate(inside) if not s.is_empty]
    assert list(erased.index) == [k for k, s in enumerate(outside) if not s.is_empty]
    assert 0 < len(clipped) < len(parcels)
    assert np.allclose(clipped.area, [s.area for s in inside if not s.is_empty], rtol=1e-12)
    assert np.allclose(erased.area, [s.area for s in outside if not s.is_empty], rtol=1e-12)


def crossing_layer() -> Any:
    """An 8 x 8 grid of unit squares with two strips crossing the whole field, one
    across and one down, in the same dissolve group as far-apart squares."""
    squares = [shapely.box(i, j, i + 0.9, j + 0.9) for i in range(8) for j in range(8)]
    strips = [shapely.box(-0.5, 3.5, 8.5, 3.7), shapely.box(3.3, -0.5, 3.5, 8.5)]
    zones = [f"z{(k * 7) % 5}" for k in range(len(squares))] + ["z0", "z1"]
    return geopandas.GeoDataFrame(
        {"zone": zones, "k": range(len(zones))}, geometry=[*squares, *strips]
    )


def test_features_crossing_every_border(client: Any) -> None:
    frame = crossing_layer()
    layer = dask_geopandas.from_geopandas(frame, npartitions=2)
    parts = partition.spatial(layer, 4)
    for box in parts.boxes:  # the strips' partitions meet every other
        assert len(partition.meeting(parts.boxes, box)) >= 2
    assert max(len(partition.meeting(parts.boxes, box)) for box in parts.boxes) == 4
    other = frame.assign(k=frame["k"] + 1000).set_geometry(frame.translate(0.45, 0.45))
    *overlays, dissolved = dask.compute(
        *(geom.dask.overlay(layer, other, how=how, npartitions=4) for how in HOWS),
        geom.dask.dissolve(layer, by="zone", agg="list", npartitions=4),
    )
    for how, ours in zip(HOWS, overlays, strict=True):
        assert_same_answer(ours, geom.overlay(frame, other, how=how))
    assert_same_answer(dissolved, geom.dissolve(frame, by="zone", aggfunc="list"))


def test_geoparquet_partitions_with_known_boxes_are_used_as_they_are(
    client: Any, parcels: Any, flood: Any, tmp_path: Path
) -> None:
    path = tmp_path / "parcels.parquet"
    dask_geopandas.from_geopandas(parcels, npartitions=3).to_parquet(path)
    layer = geom.dask.read(path)
    assert layer.spatial_partitions is not None  # the files' metadata has the boxes
    parts = partition.spatial(layer)
    assert len(parts.frames) == 3
    assert parts.boxes.tolist() == layer.spatial_partitions.bounds.to_numpy().tolist()
    right = dask_geopandas.from_geopandas(flood, npartitions=2)
    right.calculate_spatial_partitions()  # known boxes too: nothing of either is moved
    lazy = geom.dask.overlay(layer, right, how="union")
    assert not any("_take" in str(key) for key in lazy.__dask_graph__())
    ours, dissolved = dask.compute(lazy, geom.dask.dissolve(layer, by="zone"))
    assert_same_answer(ours, geom.overlay(parcels, flood, how="union"))
    assert_same_answer(dissolved, geom.dissolve(parcels, by="zone"))


def test_a_worker_killed_mid_run_changes_nothing(client: Any, parcels: Any, flood: Any) -> None:
    left = dask_geopandas.from_geopandas(parcels, npartitions=3)
    lazy = geom.dask.overlay(left, flood, how="intersection", npartitions=8)
    expected = geom.overlay(parcels, flood, how="intersection")
    future = client.compute(lazy)
    pids = client.run(os.getpid)
    deadline = time.monotonic() + 30
    busy: list[str] = []
    while not busy and time.monotonic() < deadline:
        busy = [address for address, tasks in client.processing().items() if tasks]
        time.sleep(0.005)
    victim = busy[0]
    os.kill(pids[victim], signal.SIGKILL)
    assert_same_answer(future.result(timeout=120), expected)
    with pytest.raises(ProcessLookupError):
        os.kill(pids[victim], 0)  # it was killed, and the nanny started another
    client.wait_for_workers(2, timeout=30)


def peak_memory() -> int:
    """The peak resident memory of this process's own address space (VmHWM; ru_maxrss
    would count the parent's from before a spawned worker's exec)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) * 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


# --------------------------------------------------------------------------- inputs


def feature_lines(count: int) -> list[dict[str, Any]]:
    return list(layers.parcels()["features"][:count])


def test_read_cuts_ndjson_and_text_sequences_into_ranges(tmp_path: Path) -> None:
    features = feature_lines(60)
    expected = [f["properties"]["parcel_id"] for f in features]
    ndjson = tmp_path / "parcels.ndjson"
    ndjson.write_text("".join(json.dumps(f) + "\n" for f in features))
    sequence = tmp_path / "parcels.geojsons"
    sequence.write_text("".join("\x1e" + json.dumps(f) + "\n" for f in features))
    collection = tmp_path / "parcels.geojson"
    collection.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    for path in (ndjson, sequence):
        for blocksize in (997, 1 << 20):  # ranges that cut records anywhere; one range
            layer = geom.dask.read(path, blocksize=blocksize)
            assert layer.npartitions == -(-path.stat().st_size // blocksize)
            frame = layer.compute(scheduler="sync")
            assert frame["parcel_id"].tolist() == expected
    frame = geom.dask.read(collection).compute(scheduler="sync")
    assert frame["parcel_id"].tolist() == expected
    single = geopandas.GeoDataFrame.from_features(features)
    assert np.allclose(frame.area, single.area, rtol=0)


def test_read_names_the_range_of_a_bad_record(tmp_path: Path) -> None:
    path = tmp_path / "bad.ndjson"
    path.write_text(json.dumps(feature_lines(1)[0]) + "\n{nope\n")
    with pytest.raises(
        geom.GeoJSONError, match=r"bad\.ndjson: bytes 0\.\.\d+, record 1: not valid"
    ):
        geom.dask.read(path).compute(scheduler="sync")


def test_from_features_and_files_per_partition(tmp_path: Path) -> None:
    features = feature_lines(120)
    layer = geom.dask.from_features(iter(features), chunk=50)
    assert layer.npartitions == 3
    dissolved = geom.dask.dissolve(layer, by="block", npartitions=4)
    paths = geom.dask.to_files(
        geom.dask.clip(layer, shapely.box(13.3, 52.45, 13.32, 52.451)), tmp_path
    )
    assert [Path(p).name for p in paths] == [f"part-{k:05d}.ndjson" for k in range(3)]
    written = [json.loads(line) for p in paths for line in Path(p).read_text().splitlines()]
    assert 0 < len(written) < len(features)
    assert all(geom.validate(f["geometry"]) == [] for f in written)
    single = geom.dissolve(geopandas.GeoDataFrame.from_features(features), by="block")
    assert_same_answer(dissolved.compute(scheduler="sync"), single)


# --------------------------------------------------------------------------- the CLI


def cli_features(output: str) -> list[dict[str, Any]]:
    return [json.loads(line) for line in output.splitlines() if line.strip()]


def same_features(ours: list[dict[str, Any]], theirs: list[dict[str, Any]]) -> None:
    """The same features, in any order: properties exact, areas within 1e-12."""

    def key(feature: dict[str, Any]) -> str:
        return json.dumps(feature["properties"], sort_keys=True)

    assert sorted(map(key, ours)) == sorted(map(key, theirs))
    areas = {key(f): geom.shape(f["geometry"]).area for f in theirs}
    total = sum(areas.values())
    for feature in ours:
        assert geom.validate(feature["geometry"], rfc7946=True) == []
        assert abs(geom.shape(feature["geometry"]).area - areas[key(feature)]) <= 1e-12 * total


@pytest.fixture(scope="module")
def ndjson(tmp_path_factory: pytest.TempPathFactory) -> tuple[str, str]:
    folder = tmp_path_factory.mktemp("cli")
    parcels, flood = folder / "parcels.ndjson", folder / "flood.ndjson"
    parcels.write_text("".join(json.dumps(f) + "\n" for f in feature_lines(180)))
    flood.write_text("".join(json.dumps(f) + "\n" for f in layers.flood()["features"]))
    return str(parcels), str(flood)


def test_cli_dissolve_and_overlay_with_dask_locally(ndjson: tuple[str, str]) -> None:
    from click.testing import CliRunner

    from geom.cli import cli

    runner = CliRunner()
    parcels, flood = ndjson
    for command in (
        ["dissolve", parcels, "--by", "zone", "--agg", "value=sum", "--agg", "list"],
        ["dissolve", parcels],
        ["overlay", parcels, flood, "--how", "identity"],
    ):
        single = runner.invoke(cli, [*command, "--ndjson"])
        assert single.exit_code == 0, single.output
        ours = runner.invoke(cli, [*command, "--ndjson", "--dask", "--partitions", "3"])
        assert ours.exit_code == 0, ours.output
        assert "% Completed" in ours.stderr  # dask.diagnostics' progress bar
        if command[0] == "dissolve":  # groups sorted, as single-process
            properties = [f["properties"] for f in cli_features(ours.stdout)]
            assert properties == [f["properties"] for f in cli_features(single.stdout)]
        same_features(cli_features(ours.stdout), cli_features(single.stdout))


def test_cli_with_a_scheduler_address(client: Any, ndjson: tuple[str, str]) -> None:
    from click.testing import CliRunner

    from geom.cli import cli

    parcels, flood = ndjson
    address = client.scheduler.address
    runner = CliRunner()
    single = runner.invoke(cli, ["overlay", parcels, flood, "--how", "union", "--ndjson"])
    ours = runner.invoke(
        cli,
        ["overlay", parcels, flood, "--how", "union", "--ndjson", "--dask", "--scheduler", address],
    )
    assert ours.exit_code == 0, ours.output
    same_features(cli_features(ours.stdout), cli_features(single.stdout))


def test_cli_dask_usage_errors(ndjson: tuple[str, str]) -> None:
    from click.testing import CliRunner

    from geom.cli import cli

    parcels, flood = ndjson
    runner = CliRunner()
    for command, message in (
        (["dissolve", parcels, "--partitions", "2"], "--scheduler and --partitions go with --dask"),
        (["dissolve", parcels, "--dask", "--grid-size", "1"], "no --fill-rule or --grid-size"),
        (["dissolve", "-", "--dask"], "--dask reads files, not standard input"),
        (["overlay", parcels, flood, "--dask", "--suffixes", "a", "b"], "suffixes _1 and _2"),
    ):
        result = runner.invoke(cli, command)
        assert result.exit_code == 2, result.output
        assert message in result.stderr
    result = runner.invoke(cli, ["dissolve", parcels + ".missing", "--dask"])
    assert result.exit_code == 2
    assert (
        result.stderr == f"geom: error: cannot read {parcels}.missing: No such file or directory\n"
    )
    result = runner.invoke(cli, ["dissolve", parcels, "--dask", "--by", "colour"])
    assert result.exit_code == 2
    assert result.stderr.endswith("no feature has the property 'colour'\n")
