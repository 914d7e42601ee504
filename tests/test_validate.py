"""``geom.validate`` and ``Shape.is_valid``: the kernel's exact validator from Python."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import shapely
import shapely.geometry

import geom
from geom import Problem
from geom.plane import Frame
from tests import common


def _polygon(*rings: list[list[float]]) -> dict:
    return {"type": "Polygon", "coordinates": [list(r) for r in rings]}


SQUARE = [[0, 0], [4, 0], [4, 4], [0, 4]]


def test_valid_input_and_results() -> None:
    for name, geometry in common.CANONICAL.items():
        if name in ("bowtie", "touching_squares"):  # a crossing; polygons sharing an edge
            continue
        assert geom.validate(geometry) == [], name
    result = geom.xor(common.SQUARE_WITH_HOLE, common.TRIANGLE)
    assert geom.validate(result, rfc7946=True) == []
    assert result.is_valid


@pytest.mark.parametrize(
    ("geometry", "expected"),
    [
        (common.BOWTIE, (0, 0, "ring crosses itself near [1.0, 1.0]", ["coordinates", 0])),
        (
            _polygon(SQUARE, [[1, 1], [5, 1], [5, 3]][::-1]),
            (0, 0, "ring crosses polygon 0, ring 1 near [4.0, 1.0]", ["coordinates", 0]),
        ),
        (
            _polygon(SQUARE, [[1, 1], [2, 2], [1, 1]]),
            (0, 1, "ring has 2 distinct points, at least 3 are needed", ["coordinates", 1]),
        ),
        (
            common.TOUCHING_SQUARES,
            (
                0,
                0,
                "an edge from [1.0, 0.0] is shared with polygon 1, ring 0",
                ["coordinates", 0, 0],
            ),
        ),
    ],
    ids=["bowtie", "hole-crossing-shell", "two-points", "shared-edge"],
)
def test_problems_are_located(geometry: dict, expected: tuple) -> None:
    problems = geom.validate(geometry)
    found = [(p.polygon, p.ring, p.reason, p.path) for p in problems]
    assert expected in found, problems
    assert not geom.shape(geometry, on_degenerate="ignore").is_valid


def test_problem_text() -> None:
    problem = Problem(
        2, 1, 3, "ring touches itself at vertex 3 [1.0, 2.0]", ["coordinates", 2, 1, 3]
    )
    assert str(problem) == (
        "polygon 2, ring 1, vertex 3 (coordinates[2][1][3]): ring touches itself at vertex 3 "
        "[1.0, 2.0]"
    )
    assert str(Problem(0, None, None, "polygons overlap")) == "polygon 0: polygons overlap"


def test_rfc7946_winding() -> None:
    clockwise = _polygon([*SQUARE[::-1], SQUARE[-1]])
    assert geom.validate(clockwise) == []
    (problem,) = geom.validate(clockwise, rfc7946=True)
    assert problem.reason == "shell is clockwise; RFC 7946 wants counter-clockwise shells"
    with pytest.raises(TypeError, match="rfc7946 must be a bool"):
        geom.validate(clockwise, rfc7946="yes")  # type: ignore[arg-type]


def test_agrees_with_shapely_on_the_exact_cases() -> None:
    """Inputs of the exact families: geom's validator and GEOS agree on every one."""
    for kind in common.EXACT_KINDS:
        for index in range(10):
            for geometry in common.exact_case(kind, index):
                ours = geom.validate(geometry) == []
                theirs = bool(shapely.is_valid(shapely.geometry.shape(geometry)))
                assert ours == theirs, (kind, index, geom.validate(geometry))


def test_3d_is_validated_in_its_plane() -> None:
    frame = Frame.from_plane((1.0, -2.0, 0.5), (3.0, 1.0, -7.0))
    bowtie = frame.lift(np.array([[0, 0], [2, 2], [2, 0], [0, 2]], dtype=float)).tolist()
    problems = geom.validate(_polygon(bowtie))
    # the same two problems as in 2D: zero net area, and the crossing
    assert [p.kind for p in problems] == ["self_intersection", "self_intersection"]
    assert [p.reason.split(" near ")[0] for p in problems] == [
        "ring encloses no area",
        "ring crosses itself",
    ]
    square = frame.lift(np.array(SQUARE, dtype=float)).tolist()
    result = geom.union(_polygon(square), _polygon(square))
    assert result.dimension == 3
    assert result.is_valid
    assert geom.validate(result, rfc7946=True) == []


def test_empty_is_valid() -> None:
    assert geom.validate(common.EMPTY) == []
    assert geom.shape(common.EMPTY).is_valid


ISSUE_FIXTURES = sorted(
    (Path(__file__).parent / "fixtures" / "validator" / "issue15").glob("*.json")
)


@pytest.mark.parametrize("path", ISSUE_FIXTURES, ids=[p.stem for p in ISSUE_FIXTURES])
def test_issue_examples(path: Path) -> None:
    case = json.loads(path.read_text())
    theirs = shapely.is_valid_reason(shapely.geometry.shape(case["geometry"]))
    assert theirs.split("[")[0] == case["geos"], "the fixture's truth is GEOS's"
    found = geom.validate(case["geometry"])
    if case["valid"]:
        assert found == [], found
    else:
        assert case["kind"] in {p.kind for p in found}, found


def test_every_kind_is_named() -> None:
    assert len(set(geom.PROBLEM_KINDS)) == 14
    found = geom.validate(
        _polygon([[0, 0], [10, 0], [10, 10], [0, 10]], [[0, 5], [5, 10], [10, 5], [5, 0]])
    )
    (problem,) = found
    assert problem.kind == "disconnected_interior"
    assert problem.kind in geom.PROBLEM_KINDS
    assert problem.point is not None
    assert problem.point in [(0.0, 5.0), (5.0, 0.0), (10.0, 5.0), (5.0, 10.0)]


def test_unclosed_rings_under_rfc7946() -> None:
    """An open ring is read as closed; RFC 7946 (GeoJSON) wants it closed."""
    open_square = _polygon(SQUARE)
    assert geom.validate(open_square) == []
    (problem,) = geom.validate(open_square, rfc7946=True)
    assert (problem.kind, problem.ring, problem.vertex) == ("not_closed", 0, 3)
    # results of operations store rings open and are not reported
    assert geom.validate(geom.union(open_square, open_square), rfc7946=True) == []


def _row_of_squares(n: int) -> dict:
    return {
        "type": "MultiPolygon",
        "coordinates": [[[[x, 0], [x + 1, 0], [x + 1, 1], [x, 1], [x, 0]]] for x in range(n)],
    }


@pytest.mark.parametrize("n", [5, 15, 30, 60])
def test_squares_sharing_edges_report_every_problem(n: int) -> None:
    found = geom.validate(_row_of_squares(n))
    assert len(found) == n - 1
    assert {p.kind for p in found} == {"shared_edge"}
    assert [p.polygon for p in found] == list(range(n - 1))
    assert found.more == 0
    assert found.summary() is None


def test_max_problems_says_how_many_more() -> None:
    everything = geom.validate(_row_of_squares(30))
    some = geom.validate(_row_of_squares(30), max_problems=4)
    assert list(some) == everything[:4]
    assert some.more == 25
    assert some.summary() == "and 25 more"
    assert geom.validate(_row_of_squares(30), max_problems=0) == []
    with pytest.raises(TypeError, match="max_problems"):
        geom.validate(SQUARE_POLYGON, max_problems=-1)
    with pytest.raises(TypeError, match="max_problems"):
        geom.validate(SQUARE_POLYGON, max_problems=1.5)  # type: ignore[arg-type]


SQUARE_POLYGON = _polygon([*SQUARE, SQUARE[0]])


def test_a_feature_collection_is_checked_per_feature() -> None:
    touching = {
        "type": "Feature",
        "properties": {},
        "geometry": _polygon([[4, 0], [8, 0], [8, 4], [4, 4]]),
    }
    layer = {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "properties": {"name": "fine"}, "geometry": SQUARE_POLYGON},
            {"type": "Feature", "properties": {}, "geometry": common.BOWTIE},
            {"type": "Feature", "properties": {}, "geometry": None},
            touching,  # shares an edge with feature 0, but features are checked alone
            {"type": "Feature", "properties": {}, "geometry": common.TOUCHING_SQUARES},
        ],
    }
    found = geom.validate(layer)
    assert {p.feature for p in found} == {1, 4}
    for p in found:
        assert p.path is not None
        assert p.path[:2] == ["features", p.feature]
    (shared,) = [p for p in found if p.feature == 4]
    assert shared.kind == "shared_edge"
    assert shared.path == ["features", 4, "geometry", "coordinates", 0, 0]
    assert str(shared).startswith(
        "feature 4, polygon 0, ring 0 (features[4].geometry.coordinates[0][0]): "
    )
    limited = geom.validate(layer, max_problems=1)
    assert list(limited) == found[:1]
    assert limited.more == len(found) - 1
