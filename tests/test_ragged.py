"""geom.core.boolean_ragged: a ragged batch of pairs of rows in one kernel call gives,
pair by pair, bit for bit the answer of core.boolean_pairs on the same rows gathered
in the same order (random columns of boxes, triangles and two-part rows, empty rows,
zero to three rows an operand, all four operations); a failing pair fails alone, its
error and the rings it drops located by row; a row list that does not fit the
columns is refused. Every answer passes geom's validator and shapely's ``is_valid``.
"""

from __future__ import annotations

import random
import warnings
from typing import Any

import numpy as np
import pytest

import geom
from geom import core

shapely = pytest.importorskip("shapely")
from shapely.geometry import MultiPolygon, Polygon, box  # noqa: E402

from geom import batched  # noqa: E402


def random_rows(seed: int, count: int) -> list[Any]:
    """Boxes, triangles, two-part rows and empty rows on a 7 x 7 field, overlapping."""
    rng = random.Random(seed)
    rows: list[Any] = []
    for k in range(count):
        x, y, w, h = rng.uniform(0, 4), rng.uniform(0, 4), rng.uniform(0.5, 3), rng.uniform(1, 3)
        if k % 7 == 3:
            rows.append(None if k % 2 else Polygon())
        elif k % 5 == 1:
            far = box(x + w + 1, y, x + w + 2, y + 1)
            rows.append(MultiPolygon([box(x, y, x + w, y + h), far]))
        elif k % 3:
            rows.append(box(x, y, x + w, y + h))
        else:
            rows.append(Polygon([(x, y), (x + w, y), (x + w / 2, y + h)]))
    return rows


def column_of(rows: list[Any]) -> tuple[batched.Ragged, core.Column]:
    ragged = batched.ragged(rows, "row")
    return ragged, core.Column(
        ragged.coords, ragged.ring_offsets, ragged.polygon_offsets, ragged.part_offsets
    )


def row_lists(rng: random.Random, pairs: int, rows: int, least: int, most: int) -> tuple[Any, Any]:
    """``pairs`` lists of ``least`` to ``most`` rows (repeats allowed), as rows and offsets."""
    lists = [[rng.randrange(rows) for _ in range(rng.randint(least, most))] for _ in range(pairs)]
    flat = np.array([r for rows_of in lists for r in rows_of], dtype=np.int64)
    offsets = np.cumsum([0, *(len(rows_of) for rows_of in lists)])
    return flat, offsets


def same_bits(a: geom.Shape, b: geom.Shape) -> bool:
    return (
        np.array_equal(a.coords, b.coords)
        and np.array_equal(a.ring_offsets, b.ring_offsets)
        and np.array_equal(a.polygon_offsets, b.polygon_offsets)
        and a.grid_unit == b.grid_unit
    )


@pytest.mark.parametrize("op", ["intersection", "union", "difference", "xor"])
def test_each_pair_is_its_per_pair_answer_bit_for_bit(op: str) -> None:
    rng = random.Random(op)
    left, left_column = column_of(random_rows(1, 40))
    right, right_column = column_of(random_rows(2, 30))
    subject_rows, subject_offsets = row_lists(rng, 120, len(left), 1, 2)
    clip_rows, clip_offsets = row_lists(rng, 120, len(right), 0, 3)
    out = core.boolean_ragged(
        op, left_column, right_column, subject_rows, subject_offsets, clip_rows, clip_offsets,
        None, 2,
    )  # fmt: skip
    assert len(out) == 120
    assert out.errors == []
    assert len(out.dropped) == 0
    operands = [
        (
            left.shape(subject_rows[subject_offsets[k] : subject_offsets[k + 1]]),
            right.shape(clip_rows[clip_offsets[k] : clip_offsets[k + 1]]),
        )
        for k in range(120)
    ]
    expected = core.boolean_pairs(op, operands, None, "ignore", 2)
    answers = [out.shape(k) for k in range(120)]
    assert sum(not shape.is_empty for shape in answers) > 40
    for k, (shape, entry) in enumerate(zip(answers, expected, strict=True)):
        assert isinstance(entry, core.Outcome)
        assert same_bits(shape, entry.shape), k
        assert out.polygon_counts()[k] == len(entry.shape)
        assert geom.validate(shape) == []
        assert shapely.is_valid(shape.to_shapely())


def test_a_failing_pair_fails_alone_and_is_located_by_row() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # shapely's, on making it
        bad = Polygon([(0, 0), (1, 0), (np.nan, 1), (0, 1)])
    needle = MultiPolygon([box(5, 5, 6, 6), Polygon([(7, 7), (8, 8), (9, 9)])])
    _, column = column_of([box(0, 0, 1, 1), needle, MultiPolygon([box(3, 3, 4, 4), bad])])
    # pair 0: row 0 with rows 1 and 2 (row 2's polygon 1 is bad); pair 1: row 1 with row 0
    out = core.boolean_ragged("union", column, column, [0, 1], [0, 1, 2], [1, 2, 0], [0, 2, 3],
                              None, 1)  # fmt: skip
    ((pair, row, error),) = out.errors
    assert (pair, row) == (0, 2)
    assert isinstance(error, geom.InvalidGeometryError)
    assert (error.kind, error.operand, error.polygon, error.ring, error.vertex) == (
        "non_finite",
        "b",
        1,
        0,
        2,
    )
    assert out.polygon_counts().tolist() == [0, 2]
    assert np.isnan(out.grid_units[0])
    # pair 1 dropped row 1's needle: polygon 1 of row 1 of the subjects' column
    assert out.dropped.tolist() == [[1, 0, 1, 1, 0]]
    assert out.shape(1).area == 2.0


def test_row_lists_that_do_not_fit_are_refused() -> None:
    _, column = column_of([box(0, 0, 1, 1), box(2, 2, 3, 3)])
    with pytest.raises(geom.InvalidGeometryError, match="row 2 is not a row of a column of 2"):
        core.boolean_ragged("union", column, column, [0], [0, 1], [2], [0, 1], None, 1)
    with pytest.raises(geom.InvalidGeometryError, match="clip_offsets lists 2 pairs"):
        core.boolean_ragged("union", column, column, [0], [0, 1], [0, 1], [0, 1, 2], None, 1)
