"""geom.index.BoxIndex: the packed R-tree answers exactly what a scan would."""

from __future__ import annotations

import numpy as np
import pytest

from geom.index import BoxIndex, meeting_pairs


def scan(boxes: np.ndarray, query: np.ndarray) -> list[int]:
    d = boxes.shape[1] // 2
    meets = np.all(boxes[:, :d] <= query[d:], axis=1) & np.all(boxes[:, d:] >= query[:d], axis=1)
    return np.flatnonzero(meets).tolist()


@pytest.mark.parametrize(
    ("count", "capacity", "dimension"), [(1, 16, 2), (17, 4, 2), (3000, 16, 2), (500, 8, 3)]
)
def test_queries_match_a_scan(count: int, capacity: int, dimension: int) -> None:
    rng = np.random.default_rng(count)
    low = rng.random((count, dimension)) * 100
    boxes = np.hstack([low, low + rng.random((count, dimension)) * 5])
    index = BoxIndex(boxes, node_capacity=capacity)
    assert len(index) == count
    corners = rng.random((200, dimension)) * 100
    for query in np.hstack([corners, corners + rng.random((200, dimension)) * 8]):
        assert index.query(query).tolist() == scan(boxes, query)


def test_touching_boxes_meet_and_nan_boxes_never_do() -> None:
    index = BoxIndex([(0, 0, 1, 1), (np.nan, np.nan, np.nan, np.nan), (1, 1, 2, 2), (3, 0, 4, 1)])
    assert index.query((1, 1, 1, 1)).tolist() == [0, 2]
    assert index.query((2, 0, 2.5, 5)).tolist() == [2]
    assert index.query((np.nan, 0, 1, 1)).tolist() == []
    assert BoxIndex(np.empty((0, 4))).query((0, 0, 1, 1)).tolist() == []
    assert BoxIndex([]).query((0, 0, 1, 1)).tolist() == []


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="shape"):
        BoxIndex([[0, 1, 2]])
    with pytest.raises(ValueError, match="node_capacity"):
        BoxIndex([(0, 0, 1, 1)], node_capacity=1)
    with pytest.raises(ValueError, match="4 numbers"):
        BoxIndex([(0, 0, 1, 1)]).query((0, 0, 1))


@pytest.mark.parametrize("dimension", [2, 3])
def test_meeting_pairs_of_few_boxes_are_every_meeting_combination(dimension: int) -> None:
    # few enough combinations to be tested all at once (no index): the same pairs, in
    # the same order, as an index over either side gives
    rng = np.random.default_rng(dimension)
    low = rng.integers(0, 20, (300, dimension)).astype(float)
    boxes = np.hstack([low, low + rng.integers(0, 4, (300, dimension))])  # touching ones too
    boxes[7] = np.nan
    a, b = boxes[:200], boxes[200:]
    i, j = meeting_pairs(a, b)
    expected = [(q, k) for q in range(len(a)) for k in scan(b, a[q]) if not np.isnan(a[q]).any()]
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == expected
    assert len(expected) > 100
    assert i.dtype == j.dtype == np.int64
    none = meeting_pairs(np.empty((0, 2 * dimension)), b)
    assert none[0].tolist() == none[1].tolist() == []
