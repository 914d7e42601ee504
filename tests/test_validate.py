"""``geom.validate`` and ``Shape.is_valid``: the kernel's exact validator from Python."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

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
    clockwise = _polygon(SQUARE[::-1])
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
