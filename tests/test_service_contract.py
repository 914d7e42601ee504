"""The service keeps the contract its OpenAPI document states: a short schemathesis run
(every check, a fixed seed) against the app, and what the document must say exactly.

schemathesis generates requests from the document, valid and invalid, and checks each
answer: no 5xx, a status and media type the document lists for it, a body its schema
describes, invalid requests rejected and valid ones accepted."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

pytest.importorskip("schemathesis")

import jsonschema_rs
import schemathesis
from fastapi import FastAPI
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, seed, settings
from schemathesis.openapi.checks import RejectedPositiveData
from schemathesis.specs.openapi.checks import positive_data_acceptance

from service.main import create_app
from service.schemas import BEYOND_SCHEMA
from service.settings import Settings


def make_app() -> FastAPI:
    return create_app(Settings(kernel_processes=0))


SCHEMA = schemathesis.openapi.from_asgi("/openapi.json", make_app())
# The explicit examples and generated requests, valid and invalid; the coverage phase (every
# boundary of every field, some minutes here) is the full run of docs/service.md.
SCHEMA.config.phases.update(phases=["examples", "fuzzing"])


@pytest.fixture
def app() -> FastAPI:
    """An app of the test's own: schemathesis ends an app's lifespan (which closes its
    kernel pool) after each test."""
    return make_app()


@schemathesis.check
def valid_data_accepted(ctx: Any, response: Any, case: Any) -> bool | None:
    """schemathesis' positive_data_acceptance, with the exceptions the document states:
    a schema-valid request may be a 422 ``invalid_geometry`` of a kind in BEYOND_SCHEMA,
    or an ``invalid_path`` (path data that does not read as a path)."""
    try:
        return positive_data_acceptance(ctx, response, case)
    except RejectedPositiveData:
        if response.status_code != 422:
            raise
        detail = response.json()["detail"]
        if {entry["type"] for entry in detail} == {"invalid_path"}:
            return None
        kinds = {entry.get("ctx", {}).get("kind") for entry in detail}
        if {entry["type"] for entry in detail} != {"invalid_geometry"}:
            raise
        if not kinds <= set(BEYOND_SCHEMA):
            raise
        return None


@SCHEMA.parametrize()
@settings(
    max_examples=15,
    deadline=None,
    database=None,
    suppress_health_check=list(HealthCheck),
)
# schemathesis 4.32.5's generator of invalid bodies sometimes gives up on the recursive
# GeometryCollection schema ("Cannot generate an array with 1 demanded elements", an error
# of the generator, raised before any request; upstream schemathesis#4282): this seed's
# stream does not reach it. Another seed that reaches it fails loudly, never passes quietly.
@seed(20261221)
def test_the_service_keeps_its_openapi_contract(case: Any, app: FastAPI) -> None:
    case.call_and_validate(
        app=app, excluded_checks=[positive_data_acceptance], additional_checks=[valid_data_accepted]
    )


@pytest.fixture(scope="module")
def document() -> dict[str, Any]:
    with TestClient(make_app()) as client:
        found: dict[str, Any] = client.get("/openapi.json").json()
    return found


def nodes(tree: Any) -> Iterator[dict[str, Any]]:
    if isinstance(tree, dict):
        yield tree
        for value in tree.values():
            yield from nodes(value)
    elif isinstance(tree, list):
        for value in tree:
            yield from nodes(value)


def test_no_schema_puts_anything_beside_a_ref(document: dict[str, Any]) -> None:
    beside = [node for node in nodes(document) if "$ref" in node and len(node) > 1]
    assert beside == []
    assert any("$ref" in node for node in nodes(document))


def test_media_types_are_those_sent(document: dict[str, Any]) -> None:
    for path, operations in document["paths"].items():
        for operation in operations.values():
            for status, response in operation["responses"].items():
                content = set(response.get("content", {}))
                if int(status) >= 400:
                    assert content == {"application/json"}, (path, status)
                elif path.startswith("/v1/"):
                    assert "application/geo+json" in content, (path, status)
    batch = document["paths"]["/v1/batch"]["post"]["responses"]["200"]["content"]
    assert batch["application/geo+json"]["schema"] == {"$ref": "#/components/schemas/BatchResponse"}
    assert batch["application/x-ndjson"]["schema"] == {"$ref": "#/components/schemas/BatchFeature"}


TRIANGLE = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]}
SEGMENTS = [["M", 0, 0], ["L", 1, 0], ["L", 0, 1], ["Z"]]


def resolve(document: dict[str, Any], name: str) -> dict[str, Any]:
    """A component with the document's references resolvable by jsonschema."""
    return {**document["components"]["schemas"][name], "components": document["components"]}


@pytest.mark.parametrize(
    ("body", "valid"),
    [
        ({"op": "union", "a": {}, "b": {}}, False),
        ({"op": "union", "a": {"type": "Point", "coordinates": [0, 0]}, "b": {}}, False),
        ({"op": "union", "a": {"type": "Polygon", "coordinates": [[[0, 0], [1]]]}, "b": {}}, False),
        (
            {
                "op": "union",
                "a": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]},
                "b": {
                    "type": "FeatureCollection",
                    "features": [{"type": "Feature", "properties": {"x": 1}, "geometry": None}],
                },
            },
            True,
        ),
        ({"op": "union", "a": {"type": "Polygon", "coordinates": []}, "b": {}}, False),
        ({"op": "union", "a": {"type": "Path"}, "b": TRIANGLE}, False),
        ({"op": "union", "a": {"type": "Path", "d": "M0 0 L1 0 L0 1 Z"}, "b": TRIANGLE}, True),
        # a null member is an absent one, in the schema and in the service
        ({"op": "union", "a": {"type": "Path", "d": None, "segments": SEGMENTS}, "b": {}}, False),
        (
            {"op": "union", "a": {"type": "Path", "d": None, "segments": SEGMENTS}, "b": TRIANGLE},
            True,
        ),
    ],
)
def test_operands_are_geojson_in_the_schema_and_the_service_agrees(
    document: dict[str, Any], body: dict[str, Any], valid: bool
) -> None:
    """What the document calls an operand is what the service takes: ``{"a": {}, "b": {}}``
    is neither (the issue's case), and a Feature(Collection) is both."""
    validator = jsonschema_rs.Draft202012Validator(resolve(document, "BooleanRequest"))
    assert validator.is_valid(body) == valid
    with TestClient(make_app()) as client:
        status = client.post("/v1/boolean", json=body).status_code
    assert (status == 200) == valid


@pytest.mark.parametrize(
    ("shapes", "valid"),
    [
        ([TRIANGLE, TRIANGLE], True),
        # a Path is an operand of the binary operations only
        ([TRIANGLE, {"type": "Path", "d": "M0 0 L1 0 L0 1 Z"}], False),
    ],
)
def test_union_all_operands_in_the_schema_and_the_service_agree(
    document: dict[str, Any], shapes: list[Any], valid: bool
) -> None:
    validator = jsonschema_rs.Draft202012Validator(resolve(document, "UnionAllRequest"))
    assert validator.is_valid({"shapes": shapes}) == valid
    with TestClient(make_app()) as client:
        status = client.post("/v1/union_all", json={"shapes": shapes}).status_code
    assert (status == 200) == valid


def test_batch_errors_are_documented_features(document: dict[str, Any]) -> None:
    with TestClient(make_app()) as client:
        answer = client.post("/v1/batch", json={"op": "union", "items": [{"a": 1}]}).json()
    validator = jsonschema_rs.Draft202012Validator(resolve(document, "BatchResponse"))
    validator.validate(answer)
    (feature,) = answer["features"]
    assert feature["geometry"] is None
    assert feature["properties"]["error"]["status"] == 422


SQUARE_Z = [[0, 0, 1], [2, 0, 1], [2, 2, 1], [0, 2, 1], [0, 0, 1]]
FACE = {"type": "Polygon", "coordinates": [SQUARE_Z]}


@pytest.mark.parametrize(
    ("body", "valid"),
    [
        ({"scene": FACE}, True),
        ({"scene": [FACE, {"type": "MultiPolygon", "coordinates": [[SQUARE_Z]]}]}, True),
        (
            {
                "scene": {
                    "type": "FeatureCollection",
                    "features": [
                        {"type": "Feature", "id": "roof", "properties": {"c": 1}, "geometry": FACE},
                        {"type": "Feature", "properties": None, "geometry": None},
                    ],
                },
                "rtol": 0,
            },
            True,
        ),
        ({"scene": []}, True),
        ({"scene": {}}, False),
        ({"scene": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]}}, False),
        ({"scene": {"type": "Polygon", "coordinates": [[[0, 0, 0, 1], [1, 0, 0, 1]]]}}, False),
        ({"scene": {"type": "Polygon", "coordinates": [[["0", 0, 0]]]}}, False),
        ({"scene": {"type": "GeometryCollection", "geometries": [FACE]}}, False),
        ({"scene": {"type": "Feature", "properties": [1], "geometry": FACE}}, False),
        ({"scene": {"type": "Feature", "id": [1], "geometry": FACE}}, False),
        ({"scene": [[FACE]]}, False),
        ({"scene": FACE, "rtol": "0"}, False),
        ({"scene": FACE, "rtol": -1}, False),
    ],
)
def test_scene_operands_are_3d_geojson_in_the_schema_and_the_service_agrees(
    document: dict[str, Any], body: dict[str, Any], valid: bool
) -> None:
    """What the document calls a scene is what ``/v1/scene/merge`` takes: 3D positions of
    exactly three JSON numbers, a Feature's properties an object, no GeometryCollection."""
    validator = jsonschema_rs.Draft202012Validator(resolve(document, "SceneMergeRequest"))
    assert validator.is_valid(body) == valid
    with TestClient(make_app()) as client:
        answer = client.post("/v1/scene/merge", json=body)
    assert (answer.status_code == 200) == valid, answer.text
    if valid:
        response = jsonschema_rs.Draft202012Validator(resolve(document, "SceneResponse"))
        response.validate(answer.json())
    else:
        assert answer.status_code == 422
        assert {entry["type"] for entry in answer.json()["detail"]} != {"invalid_geometry"}


@pytest.mark.parametrize(
    ("face", "kind"),
    [
        ([[0, 0, 0], [1, 0, 0], [1, 1, 1], [0, 1, 0]], "not_coplanar"),
        ([[0, 0, 0], [1, 0, 0], [2, 0, 0]], "no_plane"),
        ([], "no_plane"),
        ([[0, 0, 0], [1e300, 0, 0], [0, 1e300, 0]], "too_large"),
    ],
)
def test_what_a_scene_schema_cannot_say_is_a_422_beyond_it(
    document: dict[str, Any], face: list[list[float]], kind: str
) -> None:
    """Schema-valid scenes that geom cannot take: 422 ``invalid_geometry`` of a kind the
    document lists, located at the scene, in both scene routes."""
    polygon = {"type": "Polygon", "coordinates": [face]}
    bodies = {
        "/v1/scene/merge": ({"scene": [FACE, polygon]}, "SceneMergeRequest", ["body", "scene"]),
        "/v1/scene/boolean": (
            {"op": "union", "a": FACE, "b": polygon},
            "SceneBooleanRequest",
            ["body", "b"],
        ),
    }
    for route, (body, model, loc) in bodies.items():
        assert jsonschema_rs.Draft202012Validator(resolve(document, model)).is_valid(body)
        with TestClient(make_app()) as client:
            answer = client.post(route, json=body)
        assert answer.status_code == 422, answer.text
        (entry,) = answer.json()["detail"]
        assert (entry["type"], entry["ctx"]["kind"]) == ("invalid_geometry", kind)
        assert kind in BEYOND_SCHEMA
        assert entry["loc"][: len(loc)] == loc


def test_a_face_that_rounds_away_on_the_grid_is_a_422_degenerate() -> None:
    """Planar on its own, a 1e-9 triangle 5e6 from a 1e6 square bounds nothing on the grid
    of their plane: merging would drop it, so the service says so rather than lose it."""
    big = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1e6, 0, 0], [1e6, 1e6, 0], [0, 1e6, 0]]]}
    tiny = {"type": "Polygon", "coordinates": [[[5e6, 0, 0], [5e6 + 1e-9, 0, 0], [5e6, 1e-9, 0]]]}
    with TestClient(make_app()) as client:
        answer = client.post("/v1/scene/merge", json={"scene": [big, tiny]})
    assert answer.status_code == 422, answer.text
    (entry,) = answer.json()["detail"]
    assert (entry["type"], entry["ctx"]["kind"], entry["loc"]) == (
        "invalid_geometry",
        "degenerate",
        ["body", "scene"],
    )
