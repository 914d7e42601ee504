"""``POST /v1/batch`` in chunks (service/batch.py): every item's Feature is the one
``/v1/boolean`` answers for its pair, byte for byte but for ``id`` and ``index``; every
error stays in its item; the time limit and the isolation still hold per item."""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Iterator
from typing import Any

import orjson
import pytest
import shapely
from fastapi.testclient import TestClient

import geom
from service import batch
from service.main import create_app
from service.settings import Settings
from tests.test_service import SLOW_PAIR, UNIT, polygon, star


def square(x: float, y: float, size: float = 1.0) -> list[list[float]]:
    return [[x, y], [x + size, y], [x + size, y + size], [x, y + size], [x, y]]


PAIRS: list[dict[str, Any]] = [
    {"a": polygon(UNIT), "b": polygon(square(0.5, 0.25))},
    # a hole, and b inside it touching its corner
    {"a": polygon(square(0, 0, 4), square(1, 1, 2)), "b": polygon(square(1, 1))},
    # a ring that bounds nothing: dropped and reported as degenerate_rings
    {"a": polygon(UNIT), "b": polygon([[0, 0], [1, 1], [2, 2], [0, 0]])},
    # a MultiPolygon in a Feature against a FeatureCollection
    {
        "a": {
            "type": "Feature",
            "properties": {},
            "geometry": {
                "type": "MultiPolygon",
                "coordinates": [[square(0, 0)], [square(2, 0)]],
            },
        },
        "b": {
            "type": "FeatureCollection",
            "features": [
                {"type": "Feature", "properties": {}, "geometry": polygon(square(0.5, 0.5, 2))}
            ],
        },
    },
    # smooth shapes whose vertices are off the grid (restored as sent)
    {"a": star(40, 0.0), "b": star(40, 0.3)},
    {"a": polygon(UNIT), "b": polygon(square(5, 5))},
]

BAD_PAIRS: list[dict[str, Any]] = [
    {"a": polygon(UNIT), "b": polygon([[0, 0], [1, "x"], [1, 1]])},  # invalid GeoJSON
    {"a": polygon([[0, 0], [1, 0, 0], [1, 1]]), "b": polygon(UNIT)},  # 2D and 3D mixed
    {"a": {"type": "Point", "coordinates": [0, 0]}, "b": polygon(UNIT)},  # not polygonal
    {"a": polygon(UNIT), "b": polygon([[x, y, 1.0] for x, y in UNIT])},  # 2D against 3D
]


def client_with(**settings: Any) -> TestClient:
    settings.setdefault("kernel_processes", 0)
    return TestClient(create_app(Settings(**settings)))


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with client_with() as test_client:
        yield test_client


@pytest.fixture(scope="module")
def pooled() -> Iterator[TestClient]:
    """Work in 2 worker processes, as served."""
    with client_with(kernel_processes=2) as test_client:
        yield test_client


@pytest.fixture(scope="module")
def hasty() -> Iterator[TestClient]:
    """Work in 2 worker processes, a time limit SLOW_PAIR cannot meet (small items can,
    however loaded the machine)."""
    with client_with(kernel_processes=2, timeout_seconds=0.5) as test_client:
        yield test_client


def as_item(feature: dict[str, Any], index: int) -> dict[str, Any]:
    """``/v1/boolean``'s Feature as the batch's item ``index`` (``id`` and ``index``; a
    dropped ring's ``loc`` inside the item)."""
    properties = dict(feature["properties"])
    if "degenerate_rings" in properties:
        properties["degenerate_rings"] = [
            {**ring, "loc": ["body", "items", index, *ring["loc"][1:]]}
            for ring in properties["degenerate_rings"]
        ]
    return {
        "type": "Feature",
        "id": index,
        "geometry": feature["geometry"],
        "properties": {"index": index, **properties},
    }


def single(client: TestClient, op: str, pair: dict[str, Any], **options: Any) -> Any:
    return client.post("/v1/boolean", content=orjson.dumps({"op": op, **pair, **options}))


def post_batch(client: TestClient, op: str, items: list[Any], **options: Any) -> Any:
    response = client.post("/v1/batch", content=orjson.dumps({"op": op, "items": items, **options}))
    assert response.status_code == 200, response.text
    return response.json()["features"]


def item_error(single_error: dict[str, Any], index: int) -> dict[str, Any]:
    """A ``/v1/boolean`` error detail entry as item ``index``'s: ``loc`` inside the item."""
    entry = dict(single_error)
    entry["loc"] = ["body", "items", index, *entry["loc"][1:]]
    return entry


@pytest.mark.parametrize("op", ["union", "intersection", "difference", "xor"])
@pytest.mark.parametrize("options", [{}, {"precision": 2}, {"fill_rule": "evenodd"}])
def test_every_item_is_the_single_calls_feature(
    client: TestClient, op: str, options: dict[str, Any]
) -> None:
    items = PAIRS * 3  # several chunks' worth, over the kernel's threads
    features = post_batch(client, op, items, **options)
    assert len(features) == len(items)
    for index, (pair, feature) in enumerate(zip(items, features, strict=True)):
        response = single(client, op, pair, **options)
        assert response.status_code == 200
        assert feature == as_item(response.json(), index)
        assert not geom.validate(feature["geometry"], rfc7946=True)
        assert shapely.geometry.shape(feature["geometry"]).is_valid


def test_errors_stay_in_their_items_and_say_what_a_single_call_says(client: TestClient) -> None:
    items = [PAIRS[0], *BAD_PAIRS, PAIRS[1], {"a": polygon(UNIT)}, 7, PAIRS[0]]
    features = post_batch(client, "union", items)
    assert [f["id"] for f in features] == list(range(len(items)))
    for index, (pair, feature) in enumerate(zip(items, features, strict=True)):
        if pair in PAIRS:
            assert feature == as_item(single(client, "union", pair).json(), index)
            continue
        assert feature["geometry"] is None
        error = feature["properties"]["error"]
        if isinstance(pair, dict) and "b" in pair:
            response = single(client, "union", pair)
            assert error["status"] == response.status_code == 422
            expected = [item_error(entry, index) for entry in response.json()["detail"]]
            assert error["detail"] == expected
        else:  # not a pair at all: the item's schema says so
            assert error["status"] == 422
            assert error["detail"][0]["loc"][:3] == ["body", "items", index]
    kinds = [f["properties"]["error"]["detail"][0]["type"] for f in features[1:5]]
    assert kinds == ["invalid_geojson", "invalid_geometry", "invalid_geojson", "invalid_geometry"]
    assert features[4]["properties"]["error"]["detail"][0]["ctx"]["kind"] == "different_dimensions"
    # the kernel's own input errors, under the batch's grid
    far = {"a": polygon(UNIT), "b": polygon([[0, 0], [1, 0], [1, 1e20]])}
    features = post_batch(client, "union", [PAIRS[0], far, PAIRS[0]], grid_size=1.0)
    response = single(client, "union", far, grid_size=1.0)
    assert features[1]["properties"]["error"]["detail"] == [
        item_error(entry, 1) for entry in response.json()["detail"]
    ]
    assert response.json()["detail"][0]["ctx"]["kind"] == "too_large"
    assert features[0] == as_item(single(client, "union", PAIRS[0], grid_size=1.0).json(), 0)


def test_the_vertex_limit_is_per_item() -> None:
    big = {"a": star(30, 0.0), "b": polygon(UNIT)}
    with client_with(max_vertices=20) as client:
        features = post_batch(client, "union", [PAIRS[0], big, PAIRS[0]])
    assert features[1]["properties"]["error"]["status"] == 413
    assert features[1]["properties"]["error"]["detail"][0]["ctx"] == {"limit": 20, "vertices": 35}
    assert features[0]["properties"]["area"] == features[2]["properties"]["area"] == 1.625


def test_pooled_batch_equals_the_single_calls(pooled: TestClient) -> None:
    items = [*PAIRS, BAD_PAIRS[0], *PAIRS] * 4
    features = post_batch(pooled, "intersection", items)
    for index, (pair, feature) in enumerate(zip(items, features, strict=True)):
        response = single(pooled, "intersection", pair)
        if response.status_code == 200:
            assert feature == as_item(response.json(), index)
        else:
            assert feature["properties"]["error"]["detail"] == [
                item_error(entry, index) for entry in response.json()["detail"]
            ]


def test_a_slow_item_among_many_fails_alone(hasty: TestClient) -> None:
    """The slow pair's chunk runs past its 0.5 s limit; its items run again one by one
    and only the slow one is a 504."""
    items = [PAIRS[0]] * 10 + [SLOW_PAIR] + [PAIRS[0]] * 10
    features = post_batch(hasty, "intersection", items)
    statuses = [f["properties"].get("error", {}).get("status", 200) for f in features]
    assert statuses == [200] * 10 + [504] + [200] * 10
    assert features[10]["properties"]["error"]["detail"][0]["type"] == "timeout"
    assert all(f["properties"]["area"] == 0.375 for f in features if f["geometry"] is not None)


def test_a_worker_killed_during_a_chunk_loses_no_item() -> None:
    """A chunk whose worker dies is run again one item at a time: a fault that does not
    come back (here the worker was killed from outside) costs no item its answer."""
    items = [PAIRS[0]] * 5 + [SLOW_PAIR] + [PAIRS[0]] * 5
    with client_with(kernel_processes=1, timeout_seconds=30) as client:
        pool = client.app.state.pool  # type: ignore[attr-defined]
        (pid,) = pool.pids()
        answer: dict[str, Any] = {}
        thread = threading.Thread(
            target=lambda: answer.update(features=post_batch(client, "intersection", items))
        )
        thread.start()
        time.sleep(0.3)  # the worker is computing the chunk with the slow pair
        os.kill(pid, 9)
        thread.join(60)
        assert not thread.is_alive()
        restarts = client.get("/metrics").text
    features = answer["features"]
    assert all(f["geometry"] is not None for f in features), features
    assert features[5]["properties"]["area"] > 0
    assert 'geom_kernel_restarts_total{reason="crash"} 1.0' in restarts


def test_ndjson_lines_are_the_collections_features(client: TestClient) -> None:
    items = [*PAIRS, BAD_PAIRS[0]] * 12
    body = orjson.dumps({"op": "xor", "items": items})
    collection = client.post("/v1/batch", content=body).json()["features"]
    with client.stream(
        "POST", "/v1/batch", content=body, headers={"accept": "application/x-ndjson"}
    ) as response:
        lines = [orjson.loads(line) for line in response.iter_lines() if line]
    assert lines == collection


def test_chunks_respect_the_item_and_vertex_budgets() -> None:
    small = {"a": polygon(UNIT), "b": polygon(UNIT)}  # 10 vertices
    large = {"a": star(batch.CHUNK_VERTICES, 0.0), "b": polygon(UNIT)}
    path = {"a": {"type": "Path", "d": "M0 0 h1 v1 z"}, "b": polygon(UNIT)}
    items = [small] * 3 + [large] + [small] * 2 + [path] + [small] * 200
    found = batch.chunks(items, workers=2)
    indices = [index for chunk in found for index, _ in chunk.items]
    assert indices == list(range(len(items)))  # every item once, in order
    sizes = [len(chunk.items) for chunk in found]
    assert sizes[:4] == [3, 1, 2, 1]  # the large item and the Path item alone
    assert max(sizes) == batch.CHUNK_ITEMS
    # a few items share out over the workers
    assert [len(c.items) for c in batch.chunks([small] * 3, workers=2)] == [2, 1]
    # chunks fill up to the vertex budget, not past it
    medium = {"a": star(batch.CHUNK_VERTICES // 4, 0.0), "b": polygon(UNIT)}
    assert [len(c.items) for c in batch.chunks([medium] * 8, workers=1)] == [3, 3, 2]
