"""``geom scene merge|section|boolean|render`` through click's CliRunner, and the
HTTP routes ``/v1/scene/boolean`` and ``/v1/scene/merge`` through FastAPI's
TestClient: the same answers as the Python API, errors in each front-end's shape."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import orjson
import pytest
from click.testing import CliRunner
from fastapi.testclient import TestClient

from benchmarks import scenes_models as models
from geom.cli import cli
from geom.scene import Scene
from geom.scene.meshes import obj_text, write_scene_file
from service.main import create_app
from service.settings import Settings


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


@pytest.fixture
def model(tmp_path: Path) -> Path:
    """Two boxes as triangles, one on the other (the top of one on the bottom's plane)."""
    scene = Scene(
        models.box_triangles((0, 0, 0), (4, 4, 2)) + models.box_triangles((1, 1, 2), (3, 3, 5))
    )
    target = tmp_path / "model.obj"
    target.write_text(obj_text(scene))
    return target


def test_merge_writes_one_face_per_plane_and_facing(runner: CliRunner, model: Path) -> None:
    result = runner.invoke(cli, ["scene", "merge", str(model), "--stats"])
    assert result.exit_code == 0, result.output
    faces = json.loads(result.stdout)["features"]
    expected = Scene(json.loads(result.stdout)["features"])
    # 11 planes: z = 2 is the top of one box (facing up) and the bottom of the other
    assert (len(faces), len(expected.planes)) == (12, 11)
    areas = sorted(round(f.area, 9) for f in expected.faces)
    assert areas == sorted([16, 16, 8, 8, 8, 8, 4, 4, 6, 6, 6, 6])
    assert '"operation":"merge"' in result.stderr


def test_section_by_text_and_by_point_and_normal(
    runner: CliRunner, model: Path, tmp_path: Path
) -> None:
    target = tmp_path / "plan.geojson"
    result = runner.invoke(
        cli, ["scene", "section", str(model), "--plane", "z=3", "-o", str(target)]
    )
    assert result.exit_code == 0, result.output
    found = orjson.loads(target.read_bytes())["features"]
    lines = [f for f in found if f["geometry"]["type"] == "LineString"]
    assert [f["properties"]["closed"] for f in lines] == [True]
    assert sum(f["properties"]["length"] for f in lines) == 8.0
    assert found[-1]["properties"]["area"] == 4.0
    same = runner.invoke(cli, ["scene", "section", str(model), "--plane", "0,0,3,0,0,1"])
    assert orjson.loads(same.stdout) == orjson.loads(target.read_bytes())


def test_boolean_to_obj(runner: CliRunner, model: Path, tmp_path: Path) -> None:
    other = tmp_path / "cut.geojson"
    write_scene_file(Scene(models.box_quads((2, 2, 0), (6, 6, 2))), other)
    target = tmp_path / "rest.obj"
    result = runner.invoke(
        cli, ["scene", "boolean", "difference", str(model), str(other), "-o", str(target)]
    )
    assert result.exit_code == 0, result.output
    rest = Scene(json.loads(runner.invoke(cli, ["scene", "merge", str(target)]).stdout)["features"])
    bottom = [f for f in rest.faces if f.plane.normal.tolist() == [0, 0, 1] and f.facing == -1]
    assert sorted(round(f.area, 9) for f in bottom) == [12.0]  # 16 minus the 2 x 2 corner


def test_render_svg_and_png(runner: CliRunner, model: Path, tmp_path: Path) -> None:
    for name in ("view.svg", "view.png"):
        target = tmp_path / name
        result = runner.invoke(
            cli, ["scene", "render", str(model), "--camera", "20,-30,25", "-o", str(target)]
        )
        assert result.exit_code == 0, result.output
        assert target.stat().st_size > 0
    assert (tmp_path / "view.svg").read_text().count("<path") >= 3


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["section", "{model}", "--plane", "1,2"], "--plane takes 6 comma-separated numbers"),
        (["section", "{model}", "--plane", "w=1"], "cutting plane as text"),
        (["render", "{model}", "--camera", "1,1", "-o", "x.svg"], "--camera takes 3"),
        (["render", "{model}", "--camera", "1,1,1", "-o", "x.jpg"], r"\.svg or \.png"),
        (["merge", "{bad}"], "line 2: a face needs at least 3 vertices"),
    ],
)
def test_errors_exit_2_with_one_line(
    runner: CliRunner, model: Path, tmp_path: Path, arguments: list[str], message: str
) -> None:
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nf 1 1\n")
    args = [a.format(model=model, bad=bad) for a in arguments]
    result = runner.invoke(cli, ["scene", *args])
    assert result.exit_code == 2, result.output
    assert len(result.stderr.strip().splitlines()) == 1
    assert pytest.importorskip("re").search(message, result.stderr), result.stderr


# ------------------------------------------------------------------------ HTTP


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app(Settings(kernel_processes=0))) as test_client:
        yield test_client


def square(x: float, z: float) -> dict[str, Any]:
    ring = [[x, 0, z], [x + 2, 0, z], [x + 2, 2, z], [x, 2, z], [x, 0, z]]
    return {"type": "Polygon", "coordinates": [ring]}


def test_http_boolean(client: TestClient) -> None:
    body = {"op": "difference", "a": [square(0, 0), square(0, 5)], "b": [square(1, 0)]}
    response = client.post("/v1/scene/boolean", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/geo+json"
    found = response.json()
    expected = Scene(body["a"]).boolean("difference", body["b"])
    assert sorted(Scene(found["features"]).faces, key=lambda f: f.area)[0].area == 2.0
    assert len(found["features"]) == len(expected)
    assert found["stats"]["planes_skipped"] == 1


def test_http_merge(client: TestClient) -> None:
    wall = models.wall_with_window(4, 3, (1, 1, 2, 2))
    response = client.post("/v1/scene/merge", json={"scene": {"type": "FeatureCollection",
                                                               "features": wall}})  # fmt: skip
    assert response.status_code == 200, response.text
    (face,) = response.json()["features"]
    assert len(face["geometry"]["coordinates"][0]) == 2  # a shell and the window
    assert face["properties"]["faces"] == list(range(len(wall)))


def test_http_errors(client: TestClient) -> None:
    bent = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0], [1, 1, 1], [0, 1, 0]]]}
    response = client.post("/v1/scene/merge", json={"scene": [bent]})
    assert response.status_code == 422
    (entry,) = response.json()["detail"]
    assert entry["loc"][:2] == ["body", "scene"]
    assert entry["ctx"]["kind"] == "not_coplanar"
    response = client.post("/v1/scene/boolean", json={"op": "mosaic", "a": [], "b": []})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["body", "op"]
    response = client.post("/v1/scene/merge", json={"scene": 3})
    assert response.status_code == 422
    small = TestClient(create_app(Settings(kernel_processes=0, max_vertices=10)))
    with small:
        response = small.post("/v1/scene/merge", json={"scene": [square(0, 0)] * 3})
    assert response.status_code == 413
    assert response.json()["detail"][0]["type"] == "too_many_vertices"


@pytest.mark.parametrize(
    ("failure", "status", "kind"),
    [("timeout", 504, "timeout"), ("busy", 503, "overloaded"), ("fault", 500, "kernel_error")],
)
def test_http_failures_of_the_call_read_as_the_boolean_routes(
    monkeypatch: pytest.MonkeyPatch, failure: str, status: int, kind: str
) -> None:
    from geom.errors import KernelError
    from service.pool import KernelTimeout, PoolBusy

    raised = {
        "timeout": KernelTimeout("stopped"),
        "busy": PoolBusy("no kernel process became free in time"),
        "fault": KernelError("broken invariant"),
    }[failure]
    with TestClient(create_app(Settings(kernel_processes=0))) as fresh:

        def fails(*args: Any) -> Any:
            raise raised

        monkeypatch.setattr(fresh.app.state.pool, "call", fails)  # type: ignore[attr-defined]
        wall = models.wall_with_window(4, 3, (1, 1, 2, 2))
        scene = {"scene": {"type": "FeatureCollection", "features": wall}}
        answers = [
            fresh.post("/v1/scene/merge", json=scene),
            fresh.post("/v1/boolean", json={"op": "union", "a": square(0, 0), "b": square(0, 0)}),
        ]
        for response in answers:
            assert response.status_code == status, response.text
            (entry,) = response.json()["detail"]
            assert entry["type"] == kind
        assert answers[0].json() == answers[1].json()
        metrics = fresh.get("/metrics").text
        assert f'route="/v1/scene/merge",type="{kind}"' in metrics
