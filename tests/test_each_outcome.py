"""``geom.boolean_each_outcome``: element ``i`` is what ``geom.boolean_outcome`` gives for
``(a[i], b[i])`` — the same result bit for bit and the same dropped rings — or the error
that call raises, in its place."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import shapely

import geom

SQUARE = [[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]


def polygon(*rings: Any) -> dict[str, Any]:
    return {"type": "Polygon", "coordinates": [list(r) for r in rings]}


def moved(ring: list[list[float]], dx: float, dy: float) -> list[list[float]]:
    return [[x + dx, y + dy] for x, y in ring]


GOOD = [
    (polygon(SQUARE), polygon(moved(SQUARE, 1, 1))),
    (polygon(SQUARE, moved(SQUARE, 0.5, 0.5)[::-1]), polygon(moved(SQUARE, 0.25, 0.25))),
    (polygon(SQUARE), polygon([[0, 0], [1, 1], [2, 2], [0, 0]])),  # b bounds nothing
    (polygon(SQUARE), polygon(moved(SQUARE, 5, 0))),
    (polygon([[0.1, 0.2], [1.7, 0.3], [0.9, 1.9]]), polygon([[0.3, 0.1], [1.9, 1.1], [0.2, 1.3]])),
]
BAD = [
    (polygon(SQUARE), polygon([[0, 0], [1, "x"], [1, 1]])),  # b: not a number
    (polygon([[0, 0], [1, 0, 0], [1, 1]]), polygon(SQUARE)),  # a: 2D and 3D mixed
    ({"type": "Point", "coordinates": [0, 0]}, polygon([[0, 0], [1, "x"], [1, 1]])),  # a first
    (polygon(SQUARE), polygon([[x, y, 1.0] for x, y in SQUARE])),  # 2D against 3D
]


def single(op: str, a: Any, b: Any, **options: Any) -> geom.Outcome | geom.GeomError:
    try:
        return geom.boolean_outcome(op, a, b, **options)
    except geom.GeomError as error:
        return error


def same(mine: geom.Outcome | geom.GeomError, theirs: geom.Outcome | geom.GeomError) -> None:
    if isinstance(theirs, geom.GeomError):
        assert type(mine) is type(theirs)
        assert str(mine) == str(theirs)
        assert mine.fields() == theirs.fields()  # type: ignore[union-attr]
        return
    assert isinstance(mine, geom.Outcome)
    for name in ("coords", "ring_offsets", "polygon_offsets"):
        assert getattr(mine.shape, name).tobytes() == getattr(theirs.shape, name).tobytes()
    assert mine.shape.grid_unit == theirs.shape.grid_unit
    assert mine.degenerate_rings() == theirs.degenerate_rings()
    assert not geom.validate(mine.shape)
    assert shapely.geometry.shape(mine.shape.to_geojson()).is_valid


@pytest.mark.parametrize("op", ["union", "intersection", "difference", "xor"])
@pytest.mark.parametrize("threads", [1, 2])
def test_each_element_is_the_single_calls_outcome_or_error(op: str, threads: int) -> None:
    pairs = [GOOD[0], BAD[0], *GOOD[1:3], *BAD[1:], *GOOD[3:]]
    a, b = [p[0] for p in pairs], [p[1] for p in pairs]
    outcomes = geom.boolean_each_outcome(op, a, b, threads=threads)
    assert len(outcomes) == len(pairs)
    for (x, y), outcome in zip(pairs, outcomes, strict=True):
        same(outcome, single(op, x, y))
    failed = [type(o).__name__ for o in outcomes if isinstance(o, geom.GeomError)]
    assert failed == [
        "GeoJSONError",
        "InvalidGeometryError",
        "GeoJSONError",
        "InvalidGeometryError",
    ]


def test_options_apply_to_every_pair() -> None:
    bowtie = polygon([[0, 0], [2, 2], [2, 0], [0, 2]])
    far = polygon([[0, 0], [1, 0], [1, 1e20]])
    a = [bowtie, polygon(SQUARE)]
    b = [polygon(SQUARE), far]
    outcomes = geom.boolean_each_outcome("union", a, b, fill_rule="evenodd", grid_size=1.0)
    for x, y, outcome in zip(a, b, outcomes, strict=True):
        same(outcome, single("union", x, y, fill_rule="evenodd", grid_size=1.0))
    assert isinstance(outcomes[1], geom.InvalidGeometryError)
    assert outcomes[1].kind == "too_large"


def test_one_shape_is_paired_with_every_element() -> None:
    others = np.empty(3, dtype=object)
    others[:] = [polygon(moved(SQUARE, dx, 0)) for dx in (0, 1, 3)]
    outcomes = geom.boolean_each_outcome("intersection", polygon(SQUARE), others)
    assert [o.shape.area for o in outcomes if isinstance(o, geom.Outcome)] == [4.0, 2.0, 0.0]
    # a single operand that does not read is every element's error
    bad = polygon([[0, 0], [1, "x"], [1, 1]])
    errors = geom.boolean_each_outcome("union", [polygon(SQUARE)] * 2, bad)
    assert all(isinstance(e, geom.GeoJSONError) and e.operand == "b" for e in errors)


def test_it_takes_a_sequence() -> None:
    with pytest.raises(TypeError, match="sequence"):
        geom.boolean_each_outcome("union", polygon(SQUARE), polygon(SQUARE))
    with pytest.raises(ValueError, match="lengths must match"):
        geom.boolean_each_outcome("union", [polygon(SQUARE)] * 2, [polygon(SQUARE)] * 3)
    with pytest.raises(ValueError, match="op must be one of"):
        geom.boolean_each_outcome("clip", [polygon(SQUARE)], [polygon(SQUARE)])
