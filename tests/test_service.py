"""The HTTP service (FastAPI TestClient): /v1/boolean, /healthz, error mapping."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient

import geom
from geom import _overlay
from geom.errors import KernelError
from service.main import create_app

UNIT = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
SHIFTED = [[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]]


def polygon(*rings: Any) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [list(r) for r in rings]}


@pytest.fixture
def client() -> Iterator[TestClient]:
    with TestClient(create_app()) as test_client:
        yield test_client


def post(client: TestClient, **body: Any) -> Any:
    body.setdefault("a", polygon(UNIT))
    body.setdefault("b", polygon(SHIFTED))
    return client.post("/v1/boolean", json=body)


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


def test_feature_collection_operand(client: TestClient) -> None:
    collection = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "geometry": polygon(SHIFTED), "properties": {}}],
    }
    assert post(client, op="intersection", b=collection).json()["properties"]["area"] == 0.5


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
    response = post(client, **body)
    assert response.status_code == 422
    (item,) = response.json()["detail"]
    assert item["loc"] == loc
    assert item["type"] == kind


def test_missing_operand(client: TestClient) -> None:
    response = client.post("/v1/boolean", json={"op": "union", "a": polygon(UNIT)})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["body", "b"]


def test_invalid_geojson_is_422_with_its_location(client: TestClient) -> None:
    bad = polygon(UNIT, [[0.2, 0.2], [0.4, "x"], [0.4, 0.4]])
    response = post(client, op="union", b=bad)
    assert response.status_code == 422
    (item,) = response.json()["detail"]
    assert item["loc"] == ["body", "b", "coordinates", 1, 1, 1]
    assert item["type"] == "invalid_geojson"
    assert "expected a number, got 'x'" in item["msg"]


def test_unknown_geojson_type(client: TestClient) -> None:
    response = post(client, op="union", a={"type": "Point", "coordinates": [0, 0]})
    assert response.status_code == 422
    (item,) = response.json()["detail"]
    assert item["loc"] == ["body", "a", "type"]


def test_invalid_geometry_is_422_with_its_location(client: TestClient) -> None:
    mixed = polygon([[0, 0], [1, 0, 0], [1, 1], [0, 1]])
    response = post(client, op="union", a=mixed)
    assert response.status_code == 422
    (item,) = response.json()["detail"]
    assert item["loc"] == ["body", "a", "coordinates", 0, 1]
    assert item["type"] == "invalid_geometry"
    assert item["ctx"] == {"polygon": 0, "ring": 0, "vertex": 1}


def test_non_finite_coordinate(client: TestClient) -> None:
    body = b'{"op": "union", "a": {"type": "Polygon", "coordinates": [[[0, 0], [NaN, 0], [1, 1]]]},'
    body += b' "b": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}}'
    response = client.post(
        "/v1/boolean", content=body, headers={"content-type": "application/json"}
    )
    assert response.status_code == 422
    (item,) = response.json()["detail"]
    assert item["loc"] == ["body", "a", "coordinates", 0, 1]
    assert "non-finite" in item["msg"]


def test_3d_not_coplanar_is_422(client: TestClient) -> None:
    a = polygon([[x, y, 0.0] for x, y in UNIT])
    bent = [[x, y, 0.0] for x, y in SHIFTED]
    bent[2][2] = 0.5
    response = post(client, op="union", a=a, b=polygon(bent))
    assert response.status_code == 422
    (item,) = response.json()["detail"]
    assert item["loc"][:3] == ["body", "b", "coordinates"]
    assert "not coplanar" in item["msg"]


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

    monkeypatch.setattr(_overlay, "_kernel", Broken)
    response = post(client, op="union")
    assert response.status_code == 500
    assert "invariant broken" in response.json()["detail"]


def test_openapi_schema(client: TestClient) -> None:
    schema = client.get("/openapi.json").json()
    assert "/v1/boolean" in schema["paths"]
    assert "/healthz" in schema["paths"]
    responses = schema["paths"]["/v1/boolean"]["post"]["responses"]
    assert {"200", "422", "500"} <= set(responses)
