"""Input that has no answer raises the documented error, saying where.

The table of cases is ``benchmarks/bad_input_cases.py`` (also the source of the list in
``docs/robustness.md``): each must raise its class (``GeoJSONError`` for input that is
not polygonal GeoJSON, ``InvalidGeometryError`` for geometry that has no answer,
``ValueError``/``TypeError`` for bad arguments), with the location attributes and the
exact message. Then the ``on_degenerate`` policy for rings that bound nothing, in its
three settings, and the ways bad input arrives (JSON text, numpy, shapely, the
kernel's own buffers).
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import orjson
import pytest
import shapely

import geom
from benchmarks.bad_input_cases import BAD_INPUTS, SQUARE, BadInput
from geom import DegenerateGeometryWarning, GeoJSONError, InvalidGeometryError


@pytest.mark.parametrize("case", BAD_INPUTS, ids=[c.name for c in BAD_INPUTS])
def test_bad_input_raises_the_documented_error(case: BadInput) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an error, never a warning plus a result
        with pytest.raises(case.error) as caught:
            case.call()
    error = caught.value
    assert str(error) == case.message
    for key, value in case.where.items():
        assert getattr(error, key) == value, key
    if isinstance(error, geom.GeomError):
        assert isinstance(error, ValueError)  # both geom errors are ValueErrors too


def test_every_category_of_the_issue_is_covered() -> None:
    categories = {c.category for c in BAD_INPUTS}
    assert categories == {
        "non-finite coordinates",
        "rings with fewer than 3 distinct points (on_degenerate='raise')",
        "wrong nesting",
        "wrong JSON types and shapes",
        "mixed 2D/3D",
        "non-coplanar 3D",
        "coordinates beyond the grid's capacity",
        "absurd sizes",
    }
    assert len({c.name for c in BAD_INPUTS}) == len(BAD_INPUTS)


# ------------------------------------------------------------------ on_degenerate

HOLED = {
    "type": "Polygon",
    "coordinates": [
        [[0, 0], [4, 0], [4, 4], [0, 4]],
        [[1, 1], [2, 2], [1, 1]],  # two distinct points: bounds nothing
        [[3, 3], [3.5, 3.5], [3.75, 3.75]],  # all on one line
    ],
}
DEGENERATE_TEXT = "(fewer than 3 distinct points on the grid, or all on one line)"


def _calls(on_degenerate: str) -> dict[str, Any]:
    return {
        "union": lambda: geom.union(SQUARE, HOLED, on_degenerate=on_degenerate),
        "intersection": lambda: geom.intersection(SQUARE, HOLED, on_degenerate=on_degenerate),
        "difference": lambda: geom.difference(SQUARE, HOLED, on_degenerate=on_degenerate),
        "xor": lambda: geom.xor(SQUARE, HOLED, on_degenerate=on_degenerate),
        "symmetric_difference": lambda: geom.symmetric_difference(
            SQUARE, HOLED, on_degenerate=on_degenerate
        ),
        "boolean": lambda: geom.boolean("union", SQUARE, HOLED, on_degenerate=on_degenerate),
        "union_all": lambda: geom.union_all([SQUARE, HOLED], on_degenerate=on_degenerate),
        "shape": lambda: geom.shape(HOLED, on_degenerate=on_degenerate),
    }


CALLS = list(_calls("warn"))
EXPECTED_AREA = {
    "union": 16.0,
    "intersection": 1.0,
    "difference": 0.0,
    "xor": 15.0,
    "symmetric_difference": 15.0,
    "boolean": 16.0,
    "union_all": 16.0,
    "shape": 16.0,
}


@pytest.mark.parametrize("call", CALLS)
def test_on_degenerate_warn_is_the_default(call: str) -> None:
    with pytest.warns(DegenerateGeometryWarning) as record:
        result = _calls("warn")[call]()
    assert len(record) == 1
    warning = record[0].message
    assert isinstance(warning, DegenerateGeometryWarning)
    operand = None if call == "shape" else 1
    name = {None: "", 1: "operand b, "}[operand] if call != "union_all" else "shapes[1], "
    assert str(warning) == (
        f"2 degenerate rings {DEGENERATE_TEXT} contributed nothing: "
        f"{name}polygon 0, ring 1 (coordinates[1]); {name}polygon 0, ring 2 (coordinates[2])"
    )
    assert record[0].filename == __file__  # attributed to the caller's line
    assert isinstance(result, geom.Shape)
    # HOLED's degenerate holes remove nothing: it is the square [0, 4]^2, SQUARE [0, 1]^2
    assert result.area == EXPECTED_AREA[call]


@pytest.mark.parametrize("call", CALLS)
def test_on_degenerate_raise(call: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidGeometryError) as caught:
            _calls("raise")[call]()
    error = caught.value
    name = {"shape": "", "union_all": "shapes[1], "}.get(call, "operand b, ")
    assert str(error) == (
        f"{name}polygon 0, ring 1 (coordinates[1]): degenerate ring {DEGENERATE_TEXT} "
        "(and 1 more degenerate ring)"
    )
    assert error.operand == {"shape": None, "union_all": 1}.get(call, "b")
    assert error.kind == "degenerate"
    assert (error.polygon, error.ring, error.vertex) == (0, 1, None)
    assert error.path == ["coordinates", 1]


@pytest.mark.parametrize("call", CALLS)
def test_on_degenerate_ignore(call: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = _calls("ignore")[call]()
    expected = {"intersection": 1.0, "difference": 0.0, "xor": 15.0, "symmetric_difference": 15.0}
    assert result.area == expected.get(call, 16.0)


def test_on_degenerate_applies_to_the_call_not_to_shapes_made_before() -> None:
    operand = geom.shape(HOLED, on_degenerate="ignore")  # lazy: nothing checked yet
    with pytest.raises(InvalidGeometryError, match="operand a, polygon 0, ring 1"):
        geom.union(operand, SQUARE, on_degenerate="raise")
    with pytest.warns(DegenerateGeometryWarning, match="operand a, polygon 0, ring 1"):
        geom.union(operand, SQUARE)
    assert operand.area == 16.0  # its own views never warn


def test_shape_checks_now_unless_ignored() -> None:
    bent = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0], [1, 1, 1], [0, 1, 0]]]}
    lazy = geom.shape(bent, on_degenerate="ignore")  # nothing computed yet
    with pytest.raises(InvalidGeometryError, match="not coplanar"):
        _ = lazy.area
    with pytest.raises(InvalidGeometryError, match="not coplanar"):
        geom.shape(bent)  # checked at once


@pytest.mark.parametrize("bad", ["error", "", None, 1, "WARN"])
def test_on_degenerate_must_be_known(bad: Any) -> None:
    with pytest.raises(ValueError, match="on_degenerate must be one of"):
        geom.union(SQUARE, SQUARE, on_degenerate=bad)
    with pytest.raises(ValueError, match="on_degenerate must be one of"):
        geom.shape(SQUARE, on_degenerate=bad)
    with pytest.raises(ValueError, match="on_degenerate must be one of"):
        geom.union_all([SQUARE], on_degenerate=bad)


def test_on_degenerate_in_3d() -> None:
    triangle = {"type": "Polygon", "coordinates": [[[0, 0, 2], [1, 0, 2], [0, 1, 2]]]}
    line = {"type": "Polygon", "coordinates": [[[0, 0, 2], [1, 1, 2], [2, 2, 2]]]}
    with pytest.raises(InvalidGeometryError, match="operand b, polygon 0, ring 0"):
        geom.union(triangle, line, on_degenerate="raise")
    assert geom.union(triangle, line, on_degenerate="ignore").area == 0.5


# ------------------------------------------------------------------ other routes in


def test_non_finite_through_shapely() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # shapely's own, on creation
        bad = shapely.Polygon([(0, 0), (1, 0), (1, np.nan)])
    with pytest.raises(InvalidGeometryError, match=r"vertex 2 \(coordinates\[0\]\[2\]\)"):
        geom.union(SQUARE, bad)


def test_non_finite_through_numpy_layout() -> None:
    coords = np.array([[0, 0], [1, 0], [np.inf, 1]], dtype=float)
    operand = geom.Shape(coords, [0, 3], [0, 1])
    with pytest.raises(InvalidGeometryError) as caught:
        geom.union(operand, SQUARE)
    assert (caught.value.operand, caught.value.vertex, caught.value.kind) == ("a", 2, "non_finite")
    assert "non-finite coordinate (inf, 1)" in str(caught.value)


def test_kernel_rejects_inconsistent_buffers() -> None:
    """The extension checks its own input too (offsets past the coordinates)."""
    from geom import _kernel

    coords = np.zeros((3, 2))
    good = (coords, np.array([0, 3]), np.array([0, 1]))
    bad = (coords, np.array([0, 5]), np.array([0, 1]))
    with pytest.raises(InvalidGeometryError, match="ring_offsets must start at 0 and end"):
        _kernel.boolean("union", bad, good, None, None, None)


def test_json_text_too_deep() -> None:
    text = '{"type":"GeometryCollection","geometries":[' * 2000 + '{"type":"Polygon"}' + "]}" * 2000
    with pytest.raises(GeoJSONError, match="not valid JSON"):
        geom.union(text, SQUARE)


def test_huge_finite_coordinates_have_an_answer() -> None:
    """Near the float64 maximum the grid still fits; only the area overflows (to inf,
    never nan), as the true area is beyond float64."""
    a = {"type": "Polygon", "coordinates": [[[0, 0], [1e308, 0], [1e308, 1e308]]]}
    b = {"type": "Polygon", "coordinates": [[[0, 0], [-1e308, 0], [-1e308, -1e308]]]}
    result = geom.union(a, b)
    assert len(result) == 2
    assert result.area == float("inf")
    assert geom.validate(result, rfc7946=True) == []


def test_coplanar_rings_whose_areas_cancel_are_coplanar() -> None:
    """A tilted bowtie has no Newell area vector (its lobes cancel) but does span a
    plane: it must be clipped, not called "not coplanar" (it once was)."""
    from geom.plane import Frame

    frame = Frame.from_plane((1.0, -2.0, 0.5), (3.0, 1.0, -7.0))
    bowtie = frame.lift(np.array([[0, 0], [2, 2], [2, 0], [0, 2]], dtype=float)).tolist()
    operand = {"type": "Polygon", "coordinates": [bowtie]}
    result = geom.union(operand, operand, fill_rule="evenodd")
    assert result.area == pytest.approx(2.0, rel=1e-12)
    assert result.frame is not None
    assert abs(float(result.frame.normal @ frame.normal)) == pytest.approx(1.0, abs=1e-12)


def test_grid_capacity_message_stays_short() -> None:
    huge = {"type": "Polygon", "coordinates": [[[1e20, 1e-300], [0, 0], [0, 1]]]}
    with pytest.raises(InvalidGeometryError, match="too large for the grid") as caught:
        geom.union(huge, SQUARE, grid_size=1e-3)
    assert len(str(caught.value)) < 200, str(caught.value)


# ------------------------------------------------------------ the same fields at every door


def _square(x: float = 0.0, z: float | None = None, size: float = 1.0) -> list[list[float]]:
    corners = [[x, 0], [x + size, 0], [x + size, size], [x, size], [x, 0]]
    return [[*c, z] if z is not None else c for c in corners]


def _bent() -> dict[str, Any]:
    ring = _square(0.5, z=0.0)
    ring[2][2] = 0.5
    return {"type": "Polygon", "coordinates": [ring]}


def _at(kind: str, operand: str, *where: int, path: list[Any] | None = None) -> dict[str, Any]:
    """The fields an error must have: ``where`` is polygon, ring, vertex, as far as known."""
    return {
        "kind": kind,
        "operand": operand,
        **dict(zip(("polygon", "ring", "vertex"), where, strict=False)),
        "path": path,
    }


DOOR_CASES = {
    # a kernel error: its operand, polygon, ring and vertex come across the FFI as fields
    "too_large": (
        {"type": "Polygon", "coordinates": [_square()]},
        {"type": "Polygon", "coordinates": [_square(size=1e10)]},
        1e-9,
        _at("too_large", "b", 0, 0, 1, path=["coordinates", 0, 1]),
    ),
    # found in Python by the plane fit, the path traced afterwards
    "not_coplanar": (
        {"type": "Polygon", "coordinates": [_square(z=0.0)]},
        _bent(),
        None,
        _at("not_coplanar", "b", 0, 0, 2, path=["coordinates", 0, 2]),
    ),
    "different_dimensions": (
        {"type": "Polygon", "coordinates": [_square()]},
        {"type": "Polygon", "coordinates": [_square(z=1.0)]},
        None,
        _at("different_dimensions", "b"),
    ),
    "mixed_dimensions": (
        {"type": "Polygon", "coordinates": [[[0, 0], [1, 0, 0], [1, 1], [0, 0]]]},
        {"type": "Polygon", "coordinates": [_square()]},
        None,
        _at("mixed_dimensions", "a", 0, 0, 1, path=["coordinates", 0, 1]),
    ),
    "invalid_geojson": (
        {"type": "Polygon", "coordinates": [_square()]},
        {"type": "Polygon", "coordinates": [[[0, 0], [1, "x"], [1, 1]]]},
        None,
        _at("invalid_geojson", "b", path=["coordinates", 0, 1, 1]),
    ),
}

_FIELDS = ("kind", "operand", "polygon", "ring", "vertex", "path")


def _complete(fields: dict[str, Any]) -> dict[str, Any]:
    return {key: fields.get(key) for key in _FIELDS}


def _through_python(a: Any, b: Any, grid_size: float | None) -> dict[str, Any]:
    with pytest.raises((GeoJSONError, InvalidGeometryError)) as caught:
        geom.union(a, b, grid_size=grid_size)
    return {**caught.value.fields(), "message": str(caught.value), "reason": caught.value.reason}


def _through_cli(a: Any, b: Any, grid_size: float | None, tmp_path: Any) -> dict[str, Any]:
    from click.testing import CliRunner

    from geom.cli import cli

    paths = []
    for name, obj in (("a", a), ("b", b)):
        path = tmp_path / f"{name}.geojson"
        path.write_bytes(orjson.dumps(obj))
        paths.append(str(path))
    args = ["--error-format", "json", "union", *paths]
    if grid_size is not None:
        args += ["--grid-size", repr(grid_size)]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.splitlines()
    record = orjson.loads(line)
    source = paths["ab".index(record["operand"])]  # the message names the operand's file
    assert record["file"] == source
    assert record["error"].startswith(f"{source}: ")
    return {**record, "message": record["error"].removeprefix(f"{source}: ")}


def _through_http(a: Any, b: Any, grid_size: float | None) -> dict[str, Any]:
    pytest.importorskip("fastapi")
    from fastapi.testclient import TestClient

    from service.main import create_app
    from service.settings import Settings

    with TestClient(create_app(Settings(kernel_processes=0))) as client:
        response = client.post(
            "/v1/boolean", json={"op": "union", "a": a, "b": b, "grid_size": grid_size}
        )
    assert response.status_code == 422
    (entry,) = response.json()["detail"]
    context = entry["ctx"]
    assert entry["loc"] == ["body", context["operand"], *(context.get("path") or [])]
    return {**context, "message": entry["msg"]}


@pytest.mark.parametrize("name", DOOR_CASES)
def test_python_cli_and_http_report_the_same_fields(name: str, tmp_path: Any) -> None:
    a, b, grid_size, expected = DOOR_CASES[name]
    python = _through_python(a, b, grid_size)
    cli = _through_cli(a, b, grid_size, tmp_path)
    http = _through_http(a, b, grid_size)
    for door in (python, cli, http):
        assert _complete(door) == _complete(expected)
    # one formatter: the same message in Python and HTTP; the CLI names the place as all
    # its commands do (the file, then the feature and what is in it), with the same reason
    assert python["message"] == http["message"]
    if name.startswith("different"):
        assert cli["message"] == python["message"]
    else:
        assert cli["message"].startswith("feature 0")
        assert cli["message"].endswith(f": {python['reason']}")
    assert python["message"].startswith(f"operand {expected['operand']}") or name.startswith(
        "different"
    )
