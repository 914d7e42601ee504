"""The HTTP service: every route and error through FastAPI's TestClient, the kernel
worker processes (time limit, crashes), and a real ``geom serve`` on loopback.

Most tests use an app whose work runs in the request thread (``kernel_processes=0``),
which is quick; the ``pooled`` app runs it in worker processes, as served."""

from __future__ import annotations

import gzip
import math
import os
import socket
import threading
import time
import urllib.request
import zlib
from collections.abc import Iterator
from typing import Any

import httpx
import orjson
import pytest
import shapely
from fastapi.testclient import TestClient

import geom
from benchmarks.live_server import HOST, LiveServer, alive
from geom.core import kernel
from geom.errors import KernelError
from service.main import create_app
from service.middleware import decode
from service.settings import Settings

UNIT = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
SHIFTED = [[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]]


def polygon(*rings: Any) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [list(r) for r in rings]}


def star(n: int, cx: float) -> dict[str, Any]:
    """A star of n spikes: two of them overlapping give ~n^2/4 crossings (slow on purpose)."""
    ring = [
        [
            cx + (1.0 if i % 2 == 0 else 0.6) * math.cos(2 * math.pi * i / n),
            (1.0 if i % 2 == 0 else 0.6) * math.sin(2 * math.pi * i / n),
        ]
        for i in range(n)
    ]
    return polygon(ring)


# Two 3000-spike stars: about a second of kernel work (0.2 s would be a 5x margin).
SLOW_PAIR = {"a": star(3000, 0.0), "b": star(3000, 0.5)}
SLOW = {"op": "intersection", **SLOW_PAIR}


def app_client(**settings: Any) -> TestClient:
    settings.setdefault("kernel_processes", 0)
    return TestClient(create_app(Settings(**settings)))


@pytest.fixture
def client() -> Iterator[TestClient]:
    with app_client() as test_client:
        yield test_client


@pytest.fixture(scope="module")
def pooled() -> Iterator[TestClient]:
    """Work in 2 worker processes, a short time limit."""
    with app_client(kernel_processes=2, timeout_seconds=0.2) as test_client:
        yield test_client


def post(client: TestClient, **body: Any) -> Any:
    body.setdefault("a", polygon(UNIT))
    body.setdefault("b", polygon(SHIFTED))
    return client.post("/v1/boolean", json=body)


def only_error(response: Any, status: int) -> dict[str, Any]:
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == "application/json"
    (entry,) = response.json()["detail"]
    return dict(entry)


def metric(text: str, name: str, **labels: str) -> float:
    """The value of one sample in Prometheus text (0 when absent)."""
    wanted = ",".join(f'{key}="{value}"' for key, value in sorted(labels.items()))
    for line in text.splitlines():
        if line.startswith("#") or " " not in line:
            continue
        series, value = line.rsplit(" ", 1)
        sample, _, rest = series.partition("{")
        got = ",".join(sorted(rest.rstrip("}").split(","))) if rest else ""
        if sample == name and got == wanted:
            return float(value)
    return 0.0


# ---------------------------------------------------------------------- /v1/boolean


def test_healthz(client: TestClient) -> None:
    response = client.get("/healthz")
    assert response.status_code == 200
    assert response.json() == {"status": "ok", "version": geom.__version__}


def test_intersection_returns_a_geojson_feature(client: TestClient) -> None:
    response = post(client, op="intersection")
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/geo+json"
    feature = response.json()
    assert feature["type"] == "Feature"
    assert feature["geometry"]["type"] == "MultiPolygon"
    (rings,) = feature["geometry"]["coordinates"]
    assert rings[0][0] == rings[0][-1]  # closed
    assert sorted(map(tuple, rings[0][:-1])) == [(0.5, 0.0), (0.5, 1.0), (1.0, 0.0), (1.0, 1.0)]
    properties = feature["properties"]
    assert properties["op"] == "intersection"
    assert properties["area"] == 0.5
    assert properties["vertices"] == 4
    assert 0 < properties["grid_unit"] < 1e-9
    assert "warnings" not in properties


@pytest.mark.parametrize(
    ("op", "area", "name"),
    [
        ("union", 1.5, "union"),
        ("difference", 0.5, "difference"),
        ("xor", 1.0, "xor"),
        ("symmetric_difference", 1.0, "xor"),
    ],
)
def test_every_operation(client: TestClient, op: str, area: float, name: str) -> None:
    properties = post(client, op=op).json()["properties"]
    assert properties["area"] == area
    assert properties["op"] == name


def test_fill_rule_grid_size_and_precision(client: TestClient) -> None:
    bowtie = polygon([[0, 0], [2, 2], [2, 0], [0, 2]])
    response = post(client, op="union", a=bowtie, b=polygon(UNIT), fill_rule="evenodd")
    assert response.json()["properties"]["area"] == 2.5
    third = polygon([[0, 0], [1 / 3, 0], [1 / 3, 1 / 3], [0, 1 / 3]])
    response = post(client, op="union", a=third, b=third, precision=2)
    values = {v for ring in response.json()["geometry"]["coordinates"][0] for p in ring for v in p}
    assert values == {0.0, 0.33}
    response = post(client, op="intersection", grid_size=0.25)
    assert response.json()["properties"]["grid_unit"] == 0.25


def test_precision_is_valid_and_states_the_written_area(client: TestClient) -> None:
    """Two squares 0.0006 apart share an edge at precision 2: one polygon, area 2."""
    a = polygon([[0, 0], [1.004, 0], [1.004, 1], [0, 1]])
    b = polygon([[1.0046, 0], [2, 0], [2, 1.0004], [1.0046, 1]])
    feature = post(client, op="union", a=a, b=b, precision=2).json()
    written = shapely.geometry.shape(feature["geometry"])
    assert shapely.is_valid(written)
    assert len(feature["geometry"]["coordinates"]) == 1
    assert feature["properties"]["area"] == pytest.approx(written.area, rel=1e-15) == 2.0


def test_feature_collection_operand(client: TestClient) -> None:
    collection = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "geometry": polygon(SHIFTED), "properties": {}}],
    }
    assert post(client, op="intersection", b=collection).json()["properties"]["area"] == 0.5


def test_empty_result_is_an_empty_multipolygon(client: TestClient) -> None:
    feature = post(client, op="difference", b=polygon(UNIT)).json()
    assert feature["geometry"] == {"type": "MultiPolygon", "coordinates": []}
    assert feature["properties"]["area"] == 0.0


@pytest.mark.parametrize(
    ("body", "loc", "kind"),
    [
        ({"op": "clip"}, ["body", "op"], "literal_error"),
        ({"op": "union", "b": None}, ["body", "b"], "dict_type"),
        ({"op": "union", "fill_rule": "odd"}, ["body", "fill_rule"], "literal_error"),
        ({"op": "union", "grid_size": -1}, ["body", "grid_size"], "greater_than"),
        ({"op": "union", "precision": 40}, ["body", "precision"], "less_than_equal"),
        ({"op": "union", "extra": 1}, ["body", "extra"], "extra_forbidden"),
    ],
)
def test_request_validation(
    client: TestClient, body: dict[str, Any], loc: list[Any], kind: str
) -> None:
    entry = only_error(post(client, **body), 422)
    assert entry["loc"] == loc
    assert entry["type"] == kind


def test_missing_operand(client: TestClient) -> None:
    response = client.post("/v1/boolean", json={"op": "union", "a": polygon(UNIT)})
    assert only_error(response, 422)["loc"] == ["body", "b"]


def test_malformed_json(client: TestClient) -> None:
    response = client.post("/v1/boolean", content=b'{"op": "union", "a": {', headers={})
    entry = only_error(response, 422)
    assert entry["type"] == "json_invalid"
    assert entry["loc"] == ["body"]


def test_invalid_geojson_is_422_with_its_location(client: TestClient) -> None:
    bad = polygon(UNIT, [[0.2, 0.2], [0.4, "x"], [0.4, 0.4]])
    entry = only_error(post(client, op="union", b=bad), 422)
    assert entry["loc"] == ["body", "b", "coordinates", 1, 1, 1]
    assert entry["type"] == "invalid_geojson"
    assert "expected a number, got 'x'" in entry["msg"]


def test_unknown_geojson_type(client: TestClient) -> None:
    entry = only_error(post(client, op="union", a={"type": "Point", "coordinates": [0, 0]}), 422)
    assert entry["loc"] == ["body", "a", "type"]


def test_invalid_geometry_is_422_with_its_location(client: TestClient) -> None:
    mixed = polygon([[0, 0], [1, 0, 0], [1, 1], [0, 1]])
    entry = only_error(post(client, op="union", a=mixed), 422)
    assert entry["loc"] == ["body", "a", "coordinates", 0, 1]
    assert entry["type"] == "invalid_geometry"
    context = entry["ctx"]  # the error's fields (tests/test_bad_input.py: as in Python)
    assert (context["kind"], context["operand"], context["path"]) == (
        "mixed_dimensions",
        "a",
        ["coordinates", 0, 1],
    )
    assert (context["polygon"], context["ring"], context["vertex"]) == (0, 0, 1)


def test_non_finite_coordinate(client: TestClient) -> None:
    body = b'{"op": "union", "a": {"type": "Polygon", "coordinates": [[[0, 0], [NaN, 0], [1, 1]]]},'
    body += b' "b": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}}'
    response = client.post(
        "/v1/boolean", content=body, headers={"content-type": "application/json"}
    )
    entry = only_error(response, 422)
    assert entry["loc"] == ["body", "a", "coordinates", 0, 1]
    assert "non-finite" in entry["msg"]


def test_3d_not_coplanar_is_422(client: TestClient) -> None:
    a = polygon([[x, y, 0.0] for x, y in UNIT])
    bent = [[x, y, 0.0] for x, y in SHIFTED]
    bent[2][2] = 0.5
    entry = only_error(post(client, op="union", a=a, b=polygon(bent)), 422)
    assert entry["loc"][:3] == ["body", "b", "coordinates"]
    assert "not coplanar" in entry["msg"]


def test_3d_result(client: TestClient) -> None:
    a = polygon([[x, y, 2.0] for x, y in UNIT])
    b = polygon([[x, y, 2.0] for x, y in SHIFTED])
    feature = post(client, op="intersection", a=a, b=b).json()
    assert feature["properties"]["area"] == 0.5
    ring = feature["geometry"]["coordinates"][0][0]
    assert {p[2] for p in ring} == {2.0}


def test_degenerate_rings_are_reported(client: TestClient) -> None:
    sliver = [[0.2, 0.2], [0.4, 0.4], [0.2, 0.2]]
    properties = post(client, op="union", b=polygon(SHIFTED, sliver)).json()["properties"]
    assert properties["area"] == 1.5
    assert properties["degenerate_rings"] == [
        {
            "operand": "b",
            "polygon": 0,
            "ring": 1,
            "loc": ["body", "b", "coordinates", 1],
            "path": "coordinates[1]",
        }
    ]
    (message,) = properties["warnings"]
    assert "operand b, polygon 0, ring 1" in message


def test_kernel_error_is_500(client: TestClient, monkeypatch: pytest.MonkeyPatch) -> None:
    class Broken:
        @staticmethod
        def boolean(*args: Any) -> Any:
            raise KernelError("internal kernel error: invariant broken")

    monkeypatch.setattr(kernel, "_kernel", Broken)
    entry = only_error(post(client, op="union"), 500)
    assert entry["type"] == "kernel_error"
    assert "invariant broken" in entry["msg"]


def test_a_bug_in_the_service_is_a_json_500(monkeypatch: pytest.MonkeyPatch) -> None:
    from service import operations

    def broken(body: bytes, max_vertices: int) -> Any:
        raise AttributeError("oops")

    monkeypatch.setattr(operations, "boolean", broken)
    with TestClient(create_app(Settings(kernel_processes=0)), raise_server_exceptions=False) as c:
        entry = only_error(post(c, op="union"), 500)
    assert entry["type"] == "internal_error"


# ---------------------------------------------------------------------- /v1/union_all


def test_union_all(client: TestClient) -> None:
    squares = [polygon([[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]) for x in range(3)]
    response = client.post("/v1/union_all", json={"shapes": squares, "precision": 6})
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/geo+json"
    properties = response.json()["properties"]
    assert properties["op"] == "union_all"
    assert properties["area"] == 3.0
    assert properties["vertices"] == 4


def test_union_all_of_nothing(client: TestClient) -> None:
    feature = client.post("/v1/union_all", json={"shapes": []}).json()
    assert feature["geometry"]["coordinates"] == []


def test_union_all_errors_name_the_shape(client: TestClient) -> None:
    bad = polygon(UNIT, [[0.2, 0.2], [0.4, "x"], [0.4, 0.4]])
    response = client.post("/v1/union_all", json={"shapes": [polygon(UNIT), bad]})
    entry = only_error(response, 422)
    assert entry["loc"] == ["body", "shapes", 1, "coordinates", 1, 1, 1]
    assert "shapes[1]" in entry["msg"]
    response = client.post("/v1/union_all", json={"shapes": [polygon(UNIT), 3]})
    assert only_error(response, 422)["loc"] == ["body", "shapes", 1]


def test_union_all_reports_degenerate_rings(client: TestClient) -> None:
    needle = polygon([[0, 0], [1, 1], [2, 2]])
    properties = client.post("/v1/union_all", json={"shapes": [polygon(UNIT), needle]}).json()[
        "properties"
    ]
    assert properties["degenerate_rings"][0]["operand"] == 1
    assert properties["degenerate_rings"][0]["loc"] == ["body", "shapes", 1, "coordinates", 0]


# ---------------------------------------------------------------------- /v1/batch

BATCH = {
    "op": "intersection",
    "items": [
        {"a": polygon(UNIT), "b": polygon(SHIFTED)},
        {"a": polygon(UNIT), "b": polygon([[0, 0], [1, "x"], [1, 1]])},
        {"a": polygon(UNIT)},
        {"a": polygon(UNIT), "b": polygon(UNIT)},
    ],
}


def check_batch(results: list[dict[str, Any]]) -> None:
    """The Features of BATCH's answer: in item order, index as id and property, the
    failed items Features without geometry, with an error property."""
    assert [r["id"] for r in results] == [0, 1, 2, 3]
    assert [r["properties"]["index"] for r in results] == [0, 1, 2, 3]
    assert all(r["type"] == "Feature" for r in results)
    assert [r["geometry"] is None for r in results] == [False, True, True, False]
    for result in results:
        if result["geometry"] is not None:
            assert not geom.validate(result["geometry"], rfc7946=True)
            assert shapely.geometry.shape(result["geometry"]).is_valid
    assert results[0]["properties"]["area"] == 0.5
    assert results[0]["geometry"]["type"] == "MultiPolygon"
    assert results[1]["properties"]["error"]["status"] == 422
    (entry,) = results[1]["properties"]["error"]["detail"]
    assert entry["loc"] == ["body", "items", 1, "b", "coordinates", 0, 1, 1]
    assert entry["type"] == "invalid_geojson"
    assert results[2]["properties"]["error"]["detail"][0]["loc"] == ["body", "items", 2, "b"]
    assert results[3]["properties"]["area"] == 1.0


def test_batch_results_are_aligned_and_a_bad_item_does_not_fail_the_batch(
    client: TestClient,
) -> None:
    response = client.post("/v1/batch", json=BATCH)
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/geo+json"
    collection = response.json()
    assert collection["type"] == "FeatureCollection"
    assert set(collection) == {"type", "features"}
    check_batch(collection["features"])


def test_batch_streams_ndjson(client: TestClient) -> None:
    with client.stream(
        "POST", "/v1/batch", json=BATCH, headers={"accept": "application/x-ndjson"}
    ) as response:
        assert response.status_code == 200
        assert response.headers["content-type"] == "application/x-ndjson"
        lines = list(response.iter_lines())
    check_batch([orjson.loads(line) for line in lines if line])


def test_batch_options_apply_to_every_item(client: TestClient) -> None:
    bowtie = polygon([[0, 0], [2, 2], [2, 0], [0, 2]])
    body = {"op": "union", "fill_rule": "evenodd", "items": [{"a": bowtie, "b": polygon(UNIT)}]}
    (result,) = client.post("/v1/batch", json=body).json()["features"]
    assert result["properties"]["area"] == 2.5


@pytest.mark.parametrize(
    ("body", "loc"),
    [
        ({"op": "clip", "items": []}, ["body", "op"]),
        ({"op": "union"}, ["body", "items"]),
        ({"op": "union", "items": {}}, ["body", "items"]),
    ],
)
def test_batch_request_validation(client: TestClient, body: dict[str, Any], loc: list[Any]) -> None:
    assert only_error(client.post("/v1/batch", json=body), 422)["loc"] == loc


def test_batch_item_limit() -> None:
    with app_client(max_batch_items=2) as client:
        entry = only_error(client.post("/v1/batch", json=BATCH), 413)
    assert entry["type"] == "too_many_items"
    assert entry["ctx"] == {"limit": 2, "items": 4}


def test_batch_item_over_the_vertex_limit_is_its_own_error() -> None:
    body = {"op": "union", "items": [{"a": polygon(UNIT), "b": polygon(UNIT)}, BATCH["items"][0]]}
    body["items"][0]["a"] = star(20, 0.0)
    with app_client(max_vertices=12) as client:
        results = client.post("/v1/batch", json=body).json()["features"]
    assert results[0]["properties"]["error"]["status"] == 413
    assert results[0]["properties"]["error"]["detail"][0]["type"] == "too_many_vertices"
    assert results[1]["properties"]["area"] == 1.5  # the union of UNIT and SHIFTED


# ---------------------------------------------------------------------- limits


def test_body_over_the_limit_is_refused_before_parsing() -> None:
    with app_client(max_body_bytes=1000) as client:
        # not even JSON: a 422 would mean it was parsed
        entry = only_error(client.post("/v1/boolean", content=b"x" * 1001), 413)
        assert entry["type"] == "body_too_large"
        assert entry["ctx"] == {"limit": 1000}
        assert post(client, op="union").status_code == 200  # a small body passes


def test_body_limit_without_content_length() -> None:
    def chunks() -> Iterator[bytes]:
        for _ in range(20):
            yield b"x" * 100

    with app_client(max_body_bytes=1000) as client:
        response = client.post("/v1/boolean", content=chunks())
        assert only_error(response, 413)["type"] == "body_too_large"
        assert post(client, op="union").status_code == 200  # a small body passes


def test_gzip_request_body(client: TestClient) -> None:
    body = orjson.dumps({"op": "union", "a": polygon(UNIT), "b": polygon(SHIFTED)})
    for encoding, data in (
        ("gzip", gzip.compress(body)),
        ("deflate", zlib.compress(body)),
        ("deflate", _raw_deflate(body)),
    ):
        response = client.post(
            "/v1/boolean",
            content=data,
            headers={"content-type": "application/json", "content-encoding": encoding},
        )
        assert response.status_code == 200, (encoding, response.text)
        assert response.json()["properties"]["area"] == 1.5


def _raw_deflate(data: bytes) -> bytes:
    compressor = zlib.compressobj(wbits=-15)
    return compressor.compress(data) + compressor.flush()


def test_gzip_bomb_is_413_and_bad_encodings_are_refused() -> None:
    bomb = gzip.compress(b" " * 100_000)
    with app_client(max_body_bytes=10_000) as client:
        headers = {"content-encoding": "gzip"}
        entry = only_error(client.post("/v1/boolean", content=bomb, headers=headers), 413)
        assert "decoded" in entry["msg"]
        entry = only_error(client.post("/v1/boolean", content=b"not gzip", headers=headers), 400)
        assert entry["type"] == "bad_encoding"
        truncated = gzip.compress(b'{"op": "union"}')[:-6]
        assert only_error(client.post("/v1/boolean", content=truncated, headers=headers), 400)
        response = client.post("/v1/boolean", content=b"{}", headers={"content-encoding": "br"})
        assert only_error(response, 415)["type"] == "unsupported_encoding"


def test_decode_reads_concatenated_gzip_members() -> None:
    assert decode(gzip.compress(b"ab") + gzip.compress(b"cd"), "gzip", 10) == b"abcd"


def test_gzip_response(client: TestClient) -> None:
    a = star(400, 0.0)
    response = client.post(
        "/v1/boolean",
        json={"op": "union", "a": a, "b": polygon(UNIT)},
        headers={"accept-encoding": "gzip"},
    )
    assert response.status_code == 200
    assert response.headers["content-encoding"] == "gzip"
    assert response.json()["type"] == "Feature"  # httpx decoded it
    small = client.get("/healthz", headers={"accept-encoding": "gzip"})
    assert "content-encoding" not in small.headers


def test_vertex_limit() -> None:
    with app_client(max_vertices=9) as client:
        entry = only_error(post(client, op="union"), 413)  # 5 + 5 vertices as given
        assert entry["type"] == "too_many_vertices"
        assert entry["ctx"] == {"limit": 9, "vertices": 10}
        shapes = {"shapes": [polygon(UNIT), polygon(UNIT)]}
        assert only_error(client.post("/v1/union_all", json=shapes), 413)["loc"] == ["body"]
        # counted in every kind of container, before the positions are read
        nested = {
            "type": "FeatureCollection",
            "features": [
                {"type": "Feature", "geometry": polygon(UNIT), "properties": {}},
                {"type": "Feature", "geometry": {"type": "GeometryCollection", "geometries": [
                    {"type": "MultiPolygon", "coordinates": [[UNIT]]}
                ]}, "properties": {}},
            ],
        }  # fmt: skip
        entry = only_error(client.post("/v1/union_all", json={"shapes": [nested]}), 413)
        assert entry["ctx"]["vertices"] == 10
        assert (
            post(client, op="union", a=nested, b={"type": "FeatureCollection"}).status_code == 413
        )


def test_cors() -> None:
    preflight = {"origin": "https://maps.example", "access-control-request-method": "POST"}
    with app_client() as client:
        response = client.options("/v1/boolean", headers=preflight)
        assert "access-control-allow-origin" not in response.headers
    with app_client(cors_origins=("https://maps.example",)) as client:
        response = client.options("/v1/boolean", headers=preflight)
        assert response.status_code == 200
        assert response.headers["access-control-allow-origin"] == "https://maps.example"
        response = client.post(
            "/v1/boolean",
            json={"op": "union", "a": polygon(UNIT), "b": polygon(SHIFTED)},
            headers={"origin": "https://maps.example"},
        )
        assert response.headers["access-control-allow-origin"] == "https://maps.example"
        other = client.options("/v1/boolean", headers={**preflight, "origin": "https://x.example"})
        assert "access-control-allow-origin" not in other.headers


# ---------------------------------------------------------------------- worker processes


def test_pooled_app_computes_in_worker_processes(pooled: TestClient) -> None:
    response = post(pooled, op="union")
    assert response.status_code == 200
    assert response.json()["properties"]["area"] == 1.5
    bad = polygon(UNIT, [[0.2, 0.2], [0.4, "x"], [0.4, 0.4]])
    assert only_error(post(pooled, op="union", b=bad), 422)["loc"][:2] == ["body", "b"]
    assert pooled.get("/readyz").json() == {"status": "ready", "kernel_processes": 2}


def test_timeout_is_504_and_the_work_is_stopped(pooled: TestClient) -> None:
    pool = pooled.app.state.pool  # type: ignore[attr-defined]
    before = set(pool.pids())
    started = time.monotonic()
    entry = only_error(pooled.post("/v1/boolean", json=SLOW), 504)
    elapsed = time.monotonic() - started
    assert entry["type"] == "timeout"
    assert entry["ctx"] == {"limit_seconds": 0.2}
    assert elapsed < 1.0  # answered at the limit, not when the work would have ended
    killed = before - set(pool.pids())
    assert len(killed) == 1
    (pid,) = killed
    for _ in range(50):
        if not alive(pid):
            break
        time.sleep(0.02)
    assert not alive(pid)  # really stopped, not just abandoned
    # the pool is whole again and the next request is served
    for _ in range(100):
        if len(pool.pids()) == 2:
            break
        time.sleep(0.02)
    assert len(pool.pids()) == 2
    assert post(pooled, op="union").json()["properties"]["area"] == 1.5
    text = pooled.get("/metrics").text
    assert metric(text, "geom_timeouts_total", route="/v1/boolean") >= 1
    assert metric(text, "geom_kernel_restarts_total", reason="timeout") >= 1


def test_batch_item_past_the_time_limit_fails_alone(pooled: TestClient) -> None:
    body = {"op": "intersection", "items": [BATCH["items"][0], SLOW_PAIR, BATCH["items"][0]]}
    results = pooled.post("/v1/batch", json=body).json()["features"]
    assert results[0]["properties"]["area"] == 0.5
    assert results[1]["properties"]["error"]["status"] == 504
    assert results[1]["properties"]["error"]["detail"][0]["type"] == "timeout"
    assert results[2]["properties"]["area"] == 0.5


def test_batch_time_limit() -> None:
    items = [BATCH["items"][0]] * 3
    with app_client(kernel_processes=1, timeout_seconds=0.2, batch_timeout_seconds=0.3) as client:
        body = {"op": "intersection", "items": [SLOW_PAIR, *items]}
        results = client.post("/v1/batch", json=body).json()["features"]
    assert results[0]["properties"]["error"]["status"] == 504
    # the rest either ran in the remaining 0.1 s or were not started — past the batch's
    # deadline (504) or, while the killed worker is being replaced, found no worker in
    # time (503 overloaded); none ran past it
    for result in results[1:]:
        properties = result["properties"]
        assert "area" in properties or properties["error"]["status"] in (503, 504), result
        if "error" in properties and properties["error"]["status"] == 503:
            assert result["properties"]["error"]["detail"][0]["type"] == "overloaded"


def test_worker_crash_is_500_and_the_worker_is_replaced() -> None:
    with app_client(kernel_processes=1, timeout_seconds=30) as client:
        pool = client.app.state.pool  # type: ignore[attr-defined]
        (pid,) = pool.pids()
        outcome: dict[str, Any] = {}
        thread = threading.Thread(
            target=lambda: outcome.update(response=client.post("/v1/boolean", json=SLOW))
        )
        thread.start()
        time.sleep(0.3)  # the worker is computing
        os.kill(pid, 9)
        thread.join(30)
        entry = only_error(outcome["response"], 500)
        assert entry["type"] == "kernel_error"
        assert "died" in entry["msg"]
        for _ in range(100):
            if pool.pids() and pool.pids() != [pid]:
                break
            time.sleep(0.02)
        assert post(client, op="union").status_code == 200
        text = client.get("/metrics").text
        assert metric(text, "geom_kernel_restarts_total", reason="crash") == 1


def test_pool_calls_functions_in_worker_processes() -> None:
    from service.pool import KernelPool, KernelTimeout

    pool = KernelPool(1)
    pool.start()
    try:
        (pid,) = pool.pids()
        assert pool.call(os.getpid, (), 10) == pid
        with pytest.raises(ZeroDivisionError):  # exceptions come back as themselves
            pool.call(divmod, (1, 0), 10)
        with pytest.raises(KernelTimeout):
            pool.call(time.sleep, (5,), 0.1)
        with pytest.raises(KernelError, match="died"):
            pool.call(os._exit, (3,), 10)
        assert pool.call(os.getpid, (), 10) not in (pid, os.getpid())
    finally:
        pool.close()
    assert not pool.ready


def test_slow_work_does_not_hold_up_quick_work() -> None:
    """All workers on a slow task: a quick call gets a new worker instead of waiting."""
    from service import operations
    from service.pool import KernelPool

    pool = KernelPool(1, 3)
    pool.start()
    try:
        (slow_pid,) = pool.pids()
        body = orjson.dumps(SLOW)
        slow = threading.Thread(target=pool.call, args=(operations.boolean, (body, 10**6), 30))
        slow.start()
        time.sleep(0.1)
        started = time.monotonic()
        quick_pid = pool.call(os.getpid, (), 10)
        waited = time.monotonic() - started
        assert quick_pid != slow_pid
        assert waited < 0.8  # not the second or more the slow task takes
        slow.join(30)
        assert pool.pids() == sorted([slow_pid, quick_pid])  # both kept, up to max_processes
    finally:
        pool.close()


def test_quick_work_does_not_grow_the_pool() -> None:
    """Contention alone (busy workers, none of them slow) makes calls wait, not fork."""
    from service.pool import KernelPool

    pool = KernelPool(1, 4)
    pool.start()
    try:
        threads = [
            threading.Thread(target=lambda: [pool.call(time.sleep, (0.03,), 10) for _ in range(5)])
            for _ in range(4)
        ]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        assert len(pool.pids()) == 1  # sleeping uses no CPU: never slow
    finally:
        pool.close()


def test_waiting_for_a_worker_is_bounded_apart_from_the_work() -> None:
    from service.pool import KernelPool, PoolBusy

    pool = KernelPool(1, 1)
    pool.start()
    try:
        sleeper = threading.Thread(target=pool.call, args=(time.sleep, (1.0,), 5))
        sleeper.start()
        time.sleep(0.1)
        with pytest.raises(PoolBusy):  # no worker free within 0.2 s: not started
            pool.call(os.getpid, (), 0.2)
        # a call that gets a worker after waiting still has its whole time limit
        assert pool.call(time.sleep, (0.5,), 0.9) is None  # waited ~0.7 s, then worked 0.5 s
        sleeper.join()
    finally:
        pool.close()


def test_busy_pool_is_503_with_retry_after(monkeypatch: pytest.MonkeyPatch) -> None:
    from service.pool import PoolBusy

    with app_client() as client:

        def busy(*args: Any) -> Any:
            raise PoolBusy("no kernel process became free in time")

        monkeypatch.setattr(client.app.state.pool, "call", busy)  # type: ignore[attr-defined]
        response = post(client, op="union")
        entry = only_error(response, 503)
        assert entry["type"] == "overloaded"
        assert response.headers["retry-after"] == "1"
        (result,) = client.post(
            "/v1/batch", json={"op": "union", "items": BATCH["items"][:1]}
        ).json()["features"]
        assert result["properties"]["error"]["status"] == 503


def test_readyz_is_503_when_the_pool_is_closed() -> None:
    client = app_client(kernel_processes=1)
    with client:
        assert client.get("/readyz").status_code == 200
        client.app.state.pool.close()  # type: ignore[attr-defined]
        response = client.get("/readyz")
        assert response.status_code == 503
        assert response.json()["status"] == "not ready"
        assert only_error(post(client, op="union"), 503)["type"] == "unavailable"


# ---------------------------------------------------------------------- the rest


def test_metrics(client: TestClient) -> None:
    post(client, op="union")
    post(client, op="union", b=polygon([[0, 0], [1, "x"], [1, 1]]))
    client.post("/v1/boolean", json={"op": "clip"})
    client.get("/nowhere")
    response = client.get("/metrics")
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("text/plain")
    text = response.text
    assert (
        metric(text, "geom_http_requests_total", route="/v1/boolean", method="POST", status="200")
        == 1
    )
    assert (
        metric(text, "geom_http_requests_total", route="/v1/boolean", method="POST", status="422")
        == 2
    )
    assert metric(text, "geom_http_requests_total", route="other", method="GET", status="404") == 1
    assert metric(text, "geom_http_request_duration_seconds_count", route="/v1/boolean") == 3
    assert metric(text, "geom_vertices_processed_total", direction="input") == 10
    assert metric(text, "geom_vertices_processed_total", direction="output") == 4
    assert metric(text, "geom_errors_total", route="/v1/boolean", type="invalid_geojson") == 1
    assert metric(text, "geom_errors_total", route="/v1/boolean", type="invalid_request") == 1
    assert "geom_timeouts_total" in text
    assert "_created" not in text


def test_body_limit_refusals_are_counted() -> None:
    with app_client(max_body_bytes=10) as client:
        client.post("/v1/boolean", content=b"x" * 11)
        text = client.get("/metrics").text
    assert metric(text, "geom_errors_total", route="/v1/boolean", type="body_too_large") == 1
    assert (
        metric(text, "geom_http_requests_total", route="/v1/boolean", method="POST", status="413")
        == 1
    )


def test_openapi_schema(client: TestClient) -> None:
    schema = client.get("/openapi.json").json()
    paths = schema["paths"]
    for path in ("/v1/boolean", "/v1/union_all", "/v1/batch", "/healthz", "/readyz", "/metrics"):
        assert path in paths
    components = schema["components"]["schemas"]
    for path, model in (
        ("/v1/boolean", "BooleanRequest"),
        ("/v1/union_all", "UnionAllRequest"),
        ("/v1/batch", "BatchRequest"),
    ):
        operation = paths[path]["post"]
        body = operation["requestBody"]["content"]["application/json"]["schema"]
        assert body == {"$ref": f"#/components/schemas/{model}"}
        assert model in components
        assert {"200", "413", "422", "500", "504"} <= set(operation["responses"])
    assert set(components["BooleanRequest"]["properties"]) == {
        "op",
        "a",
        "b",
        "fill_rule",
        "grid_size",
        "precision",
        "tolerance",
        "keep_curves",
        "chords",
    }
    assert "application/geo+json" in paths["/v1/boolean"]["post"]["responses"]["200"]["content"]
    assert client.get("/docs").status_code == 200


def test_viewer_page_and_static_files(client: TestClient) -> None:
    page = client.get("/")
    assert page.status_code == 200
    assert page.headers["content-type"].startswith("text/html")
    assert 'src="/static/viewer.js"' in page.text
    script = client.get("/static/viewer.js")
    assert script.status_code == 200
    assert "javascript" in script.headers["content-type"]
    assert client.get("/static/viewer.css").status_code == 200


def test_settings_from_environment() -> None:
    settings = Settings.from_environment(
        {
            "GEOM_MAX_BODY_BYTES": "2048",
            "GEOM_TIMEOUT_SECONDS": "2.5",
            "GEOM_KERNEL_PROCESSES": "0",
            "GEOM_CORS_ORIGINS": "https://a.example, https://b.example",
            "GEOM_MAX_VERTICES": " ",
        }
    )
    assert settings.max_body_bytes == 2048
    assert settings.timeout_seconds == 2.5
    assert settings.kernel_processes == 0
    assert settings.cors_origins == ("https://a.example", "https://b.example")
    assert settings.max_vertices == Settings().max_vertices
    with pytest.raises(ValueError, match="GEOM_TIMEOUT_SECONDS"):
        Settings.from_environment({"GEOM_TIMEOUT_SECONDS": "0"})
    with pytest.raises(ValueError, match="GEOM_MAX_BODY_BYTES must be an integer"):
        Settings.from_environment({"GEOM_MAX_BODY_BYTES": "1e6"})


# ---------------------------------------------------------------------- a real server


def test_real_server_on_loopback() -> None:
    """geom serve under uvicorn: every route over real HTTP, gzip, NDJSON, time limit."""
    env = {
        "GEOM_KERNEL_PROCESSES": "1",
        # far below the slow request's time (~1.6 s alone), far above any other's on a
        # loaded machine
        "GEOM_TIMEOUT_SECONDS": "1.0",
        "GEOM_MAX_BODY_BYTES": "1000000",
    }
    slow = {"op": "intersection", "a": star(6000, 0.0), "b": star(6000, 0.5)}
    with LiveServer(env=env) as server, httpx.Client(base_url=server.url, timeout=30) as http:
        assert http.get("/healthz").json()["status"] == "ok"
        body = {"op": "union", "a": polygon(UNIT), "b": polygon(SHIFTED)}
        response = http.post(
            "/v1/boolean",
            content=gzip.compress(orjson.dumps(body)),
            headers={"content-type": "application/json", "content-encoding": "gzip"},
        )
        assert response.status_code == 200
        assert response.json()["properties"]["area"] == 1.5
        # the worker process of a request past the time limit is killed
        pids = set(server.pids())
        assert http.post("/v1/boolean", json=slow).status_code == 504
        for _ in range(100):
            if set(server.pids()) - pids:
                break
            time.sleep(0.05)
        assert set(server.pids()) - pids, "no replacement worker started"
        # the replacement answers once it has started (a 503 "busy" until then)
        for _ in range(100):
            if http.post("/v1/boolean", json=body).status_code == 200:
                break
            time.sleep(0.1)
        with http.stream(
            "POST", "/v1/batch", json=BATCH, headers={"accept": "application/x-ndjson"}
        ) as stream:
            lines = [orjson.loads(line) for line in stream.iter_lines() if line]
        check_batch(lines)
        assert http.post("/v1/union_all", json={"shapes": [polygon(UNIT)]}).status_code == 200
        # a client that writes its whole body first still reads the 413 (the rest is drained)
        too_big = http.post("/v1/boolean", content=b"x" * 3_000_000)
        assert too_big.status_code == 413
        assert too_big.json()["detail"][0]["type"] == "body_too_large"
        # a body announced far past the limit is refused at once, before it is sent
        with socket.create_connection((HOST, server.port), timeout=10) as raw:
            raw.sendall(
                b"POST /v1/boolean HTTP/1.1\r\nHost: x\r\nContent-Length: 100000000000\r\n\r\n"
            )
            assert raw.recv(100).startswith(b"HTTP/1.1 413 ")
        page = urllib.request.urlopen(server.url + "/", timeout=10).read()
        assert b"geom viewer" in page
        text = http.get("/metrics").text
        assert metric(text, "geom_timeouts_total", route="/v1/boolean") == 1
        assert (
            metric(text, "geom_http_requests_total", route="/v1/batch", method="POST", status="200")
            == 1
        )
    # a graceful shutdown: uvicorn re-raises the SIGTERM it handled, the pool is gone
    assert server.process is not None
    assert server.process.returncode in (0, -15), server.output
    assert "Application shutdown complete" in server.output
    assert server.leftovers == []


def test_real_server_with_two_workers_sums_metrics() -> None:
    with LiveServer(workers=2, env={"GEOM_KERNEL_PROCESSES": "1"}) as server:
        body = {"op": "union", "a": polygon(UNIT), "b": polygon(SHIFTED)}
        for _ in range(6):  # new connections: uvicorn's workers share the socket
            with httpx.Client(base_url=server.url, timeout=30) as http:
                assert http.post("/v1/boolean", json=body).status_code == 200
        with httpx.Client(base_url=server.url, timeout=30) as http:
            text = http.get("/metrics").text
        assert (
            metric(
                text, "geom_http_requests_total", route="/v1/boolean", method="POST", status="200"
            )
            == 6
        )


def test_cpu_time_is_measured_below_a_clock_tick() -> None:
    """The pool's CPU time is the scheduler's nanosecond count: a few milliseconds of
    work show as such (clock-tick sampling, 10 ms, often showed 0 or a whole tick)."""
    from service.pool import _cpu_seconds

    before = _cpu_seconds(os.getpid())
    start = time.process_time()
    while time.process_time() - start < 0.003:
        pass
    used = _cpu_seconds(os.getpid()) - before
    assert 0.002 <= used < 0.5
    assert _cpu_seconds(2**22 + 12345) == -1.0  # no such process


def test_the_operations_of_the_schema_are_geoms() -> None:
    from typing import get_args

    from service.schemas import Operation

    assert get_args(Operation) == (*geom.OPERATIONS, *geom.ALIASES)
