"""``POST /v1/boolean`` with ``{"type": "Path", "d": ...}`` operands and ``tolerance``."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest
import shapely
from fastapi.testclient import TestClient

import geom
from service.main import create_app
from service.settings import Settings

DISC = "M1 0 A1 1 0 0 1 -1 0 A1 1 0 0 1 1 0 Z"
SQUARE = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]]}


@pytest.fixture
def client() -> Iterator[TestClient]:
    with TestClient(create_app(Settings(kernel_processes=0))) as test_client:
        yield test_client


def test_path_operands(client: TestClient) -> None:
    body = {"op": "intersection", "a": {"type": "Path", "d": DISC}, "b": SQUARE, "tolerance": 1e-6}
    response = client.post("/v1/boolean", json=body)
    assert response.status_code == 200, response.text
    shape = geom.shape(response.json()["geometry"])
    assert shape.area == pytest.approx(math.pi / 4, abs=1e-5)
    assert shapely.is_valid(shape.to_shapely())
    segments = {"type": "Path", "segments": [["M", 0, 0], ["L", 1, 0, 1, 1], ["Z"]]}
    response = client.post("/v1/boolean", json={"op": "union", "a": segments, "b": SQUARE})
    assert response.status_code == 200, response.text


def test_bad_path_operands(client: TestClient) -> None:
    response = client.post(
        "/v1/boolean", json={"op": "union", "a": {"type": "Path", "d": "M0 0 L1"}, "b": SQUARE}
    )
    assert response.status_code == 422
    assert "offset 7" in response.text
    (problem,) = response.json()["detail"]
    assert (problem["type"], problem["loc"], problem["ctx"]["offset"]) == (
        "invalid_path",
        ["body", "a"],
        7,
    )
    response = client.post(
        "/v1/boolean", json={"op": "union", "a": SQUARE, "b": {"type": "Path", "dee": "M0 0"}}
    )
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"][:2] == ["body", "b"]
    response = client.post(
        "/v1/boolean",
        json={"op": "union", "a": {"type": "Path", "d": DISC}, "b": SQUARE, "tolerance": 0},
    )
    assert response.status_code == 422


def test_path_operands_count_their_chords_against_the_vertex_limit() -> None:
    disc = geom.path(DISC)
    body = {"op": "union", "a": {"type": "Path", "d": DISC}, "b": SQUARE, "tolerance": 1e-9}
    chords = disc.segment_bound(1e-9)
    assert chords >= disc.flattened(1e-9).segments
    with TestClient(create_app(Settings(kernel_processes=0, max_vertices=chords))) as small:
        response = small.post("/v1/boolean", json=body)
        assert response.status_code == 413, response.text
        assert response.json()["detail"][0]["type"] == "too_many_vertices"
        coarse = small.post("/v1/boolean", json={**body, "tolerance": 1e-3})
        assert coarse.status_code == 200, coarse.text


def test_keep_curves_returns_the_answer_as_curves(client: TestClient) -> None:
    body = {
        "op": "intersection",
        "a": {"type": "Path", "d": DISC},
        "b": SQUARE,
        "tolerance": 1e-6,
        "keep_curves": True,
    }
    response = client.post("/v1/boolean", json=body)
    assert response.status_code == 200, response.text
    properties = response.json()["properties"]
    polygonal = geom.shape(response.json()["geometry"])
    # the quarter disc: two lines along the square's sides and the arc between them
    path = properties["path"]
    assert path.count("A") == 1, path
    curved = geom.path(path)
    assert curved.signed_area() == pytest.approx(math.pi / 4, abs=1e-9)
    assert polygonal.area == pytest.approx(math.pi / 4, abs=1e-5)
    assert properties["area"] == polygonal.area
    # without a curved operand, or unasked, there is no path
    plain = client.post("/v1/boolean", json={**body, "a": SQUARE}).json()["properties"]
    unasked = client.post("/v1/boolean", json={**body, "keep_curves": False}).json()["properties"]
    assert "path" not in plain
    assert "path" not in unasked
