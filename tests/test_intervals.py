"""geom.intervals: half-open interval-list booleans (hand-derived expected values)."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from geom.intervals import IntervalList

INF = math.inf


def il(*pairs: tuple[float, float]) -> IntervalList:
    return IntervalList(list(pairs))


def pairs(intervals: IntervalList) -> list[tuple[float, float]]:
    return list(intervals)


# ----------------------------------------------------------------------------- building


@pytest.mark.parametrize(
    ("given", "expected"),
    [
        ([], []),
        ([(0, 1)], [(0.0, 1.0)]),
        ([(3, 4), (0, 1)], [(0.0, 1.0), (3.0, 4.0)]),  # sorted
        ([(0, 2), (1, 3)], [(0.0, 3.0)]),  # overlapping merged
        ([(0, 1), (1, 2)], [(0.0, 2.0)]),  # touching joined
        ([(0, 10), (2, 3), (4, 5)], [(0.0, 10.0)]),  # nested swallowed
        ([(0, 1), (0, 1)], [(0.0, 1.0)]),  # duplicates
        ([(1, 1), (5, 2)], []),  # empty ones ignored (end <= start)
        ([(2, 2), (0, 1), (1, 1)], [(0.0, 1.0)]),
        ([(-INF, 0), (5, INF)], [(-INF, 0.0), (5.0, INF)]),
        ([(-INF, INF), (0, 1)], [(-INF, INF)]),
    ],
)
def test_construction_normalizes(
    given: list[tuple[float, float]], expected: list[tuple[float, float]]
) -> None:
    assert pairs(IntervalList(given)) == expected


def test_construction_from_arrays_and_interval_lists() -> None:
    array = np.array([[2.0, 3.0], [0.0, 1.0]])
    built = IntervalList(array)
    assert pairs(built) == [(0.0, 1.0), (2.0, 3.0)]
    array[0, 0] = 100.0  # the list keeps its own copy
    assert pairs(built) == [(0.0, 1.0), (2.0, 3.0)]
    assert IntervalList(built) == built
    assert pairs(IntervalList(np.empty((0, 2)))) == []
    assert pairs(IntervalList()) == []


@pytest.mark.parametrize(
    ("bad", "words"),
    [
        ([(0, math.nan)], "NaN"),
        ([(0, 1, 2)], "shape"),
        ((0, 1), "sequence of \\(start, end\\) pairs"),
        ([("a", 1)], "pairs of numbers"),
    ],
)
def test_construction_rejects(bad: object, words: str) -> None:
    with pytest.raises(ValueError, match=words):
        IntervalList(bad)  # type: ignore[arg-type]


# ----------------------------------------------------------------------------- negation


@pytest.mark.parametrize(
    ("given", "bounds", "expected"),
    [
        ([(1, 2)], (0, 3), [(0.0, 1.0), (2.0, 3.0)]),
        ([], (0, 1), [(0.0, 1.0)]),
        ([(0, 3)], (0, 3), []),  # covers the bounds exactly
        ([(-5, 5)], (0, 3), []),  # covers more than the bounds
        ([(0, 1)], (0, 3), [(1.0, 3.0)]),  # touching the low bound
        ([(2, 3)], (0, 3), [(0.0, 2.0)]),  # touching the high bound
        ([(-1, 1), (2, 4)], (0, 3), [(1.0, 2.0)]),  # sticking out on both sides
        ([(5, 6)], (0, 3), [(0.0, 3.0)]),  # outside the bounds
        ([(1, 2)], (2, 2), []),  # empty bounds
        ([(0, 1)], (-INF, INF), [(-INF, 0.0), (1.0, INF)]),
        ([(-INF, 0)], (-INF, INF), [(0.0, INF)]),
        ([(-INF, INF)], (-INF, INF), []),
        ([], (-INF, INF), [(-INF, INF)]),
        ([(0, 1)], (-INF, 0.5), [(-INF, 0.0)]),
    ],
)
def test_negation(
    given: list[tuple[float, float]],
    bounds: tuple[float, float],
    expected: list[tuple[float, float]],
) -> None:
    assert pairs(IntervalList(given).negation(bounds)) == expected


def test_invert_negates_within_the_real_line() -> None:
    assert pairs(~il((0, 1))) == [(-INF, 0.0), (1.0, INF)]
    assert ~~il((0, 1), (2, 3)) == il((0, 1), (2, 3))
    assert il((0, 1)).negation() == ~il((0, 1))


@pytest.mark.parametrize("bounds", [(1, 0), (math.nan, 1), (0,), "ab", None])
def test_negation_rejects_bad_bounds(bounds: object) -> None:
    with pytest.raises(ValueError, match="bounds"):
        il((0, 1)).negation(bounds)  # type: ignore[arg-type]


# ----------------------------------------------------------------------------- binary ops

Pairs = list[tuple[float, float]]
CASES: dict[str, tuple[Pairs, Pairs, Pairs, Pairs, Pairs]] = {
    # name: (a, b, a & b, a | b, a - b)
    "overlapping": ([(0, 2)], [(1, 3)], [(1.0, 2.0)], [(0.0, 3.0)], [(0.0, 1.0)]),
    "touching": ([(0, 1)], [(1, 2)], [], [(0.0, 2.0)], [(0.0, 1.0)]),
    "nested": ([(0, 10)], [(2, 3)], [(2.0, 3.0)], [(0.0, 10.0)], [(0.0, 2.0), (3.0, 10.0)]),
    "nested-reversed": ([(2, 3)], [(0, 10)], [(2.0, 3.0)], [(0.0, 10.0)], []),
    "disjoint": ([(0, 1)], [(2, 3)], [], [(0.0, 1.0), (2.0, 3.0)], [(0.0, 1.0)]),
    "equal": ([(0, 1)], [(0, 1)], [(0.0, 1.0)], [(0.0, 1.0)], []),
    "same-start": ([(0, 2)], [(0, 1)], [(0.0, 1.0)], [(0.0, 2.0)], [(1.0, 2.0)]),
    "same-end": ([(0, 2)], [(1, 2)], [(1.0, 2.0)], [(0.0, 2.0)], [(0.0, 1.0)]),
    "empty-b": ([(0, 1)], [], [], [(0.0, 1.0)], [(0.0, 1.0)]),
    "empty-a": ([], [(0, 1)], [], [(0.0, 1.0)], []),
    "both-empty": ([], [], [], [], []),
    "many": (
        [(0, 2), (4, 6), (8, 10)],
        [(1, 5), (9, 12)],
        [(1.0, 2.0), (4.0, 5.0), (9.0, 10.0)],
        [(0.0, 6.0), (8.0, 12.0)],
        [(0.0, 1.0), (5.0, 6.0), (8.0, 9.0)],
    ),
    "bridging": ([(0, 1), (2, 3)], [(1, 2)], [], [(0.0, 3.0)], [(0.0, 1.0), (2.0, 3.0)]),
    "infinite": (
        [(-INF, 0), (1, INF)],
        [(-1, 2)],
        [(-1.0, 0.0), (1.0, 2.0)],
        [(-INF, INF)],
        [(-INF, -1.0), (2.0, INF)],
    ),
    "infinite-b": ([(0, 5)], [(-INF, INF)], [(0.0, 5.0)], [(-INF, INF)], []),
}


@pytest.mark.parametrize("name", list(CASES))
def test_binary_operations(name: str) -> None:
    a_pairs, b_pairs, both, either, only_a = CASES[name]
    a, b = IntervalList(a_pairs), IntervalList(b_pairs)
    assert pairs(a.intersection(b)) == both
    assert pairs(a & b) == both
    assert pairs(a.union(b)) == either
    assert pairs(a | b) == either
    assert pairs(a.difference(b)) == only_a
    assert pairs(a - b) == only_a
    # the design's identities: A \ B = A & ~B and A | B = ~(~A & ~B)
    assert a - b == a & ~b
    assert a | b == ~(~a & ~b)
    # symmetric difference: (A - B) | (B - A)
    assert a ^ b == (a - b) | (b - a)


def test_symmetric_difference() -> None:
    assert pairs(il((0, 2)).symmetric_difference([(1, 3)])) == [(0.0, 1.0), (2.0, 3.0)]
    assert pairs(il((0, 1)) ^ il((1, 2))) == [(0.0, 2.0)]
    assert pairs(il((0, 1)) ^ il((0, 1))) == []


def test_methods_accept_plain_pairs() -> None:
    a = il((0, 4))
    assert pairs(a.intersection([(1, 2)])) == [(1.0, 2.0)]
    assert pairs(a.union(np.array([[4.0, 5.0]]))) == [(0.0, 5.0)]
    assert pairs(a.difference([(1, 2), (3, 3)])) == [(0.0, 1.0), (2.0, 4.0)]


def test_operators_need_interval_lists() -> None:
    with pytest.raises(TypeError):
        _ = il((0, 1)) & [(0, 1)]
    with pytest.raises(TypeError):
        _ = il((0, 1)) | 3


# ----------------------------------------------------------------------------- views


def test_length() -> None:
    assert il((0, 1), (2, 4)).length == 3.0
    assert il().length == 0.0
    assert il((0, INF)).length == INF
    assert il((0.5, 0.75)).length == 0.25


def test_sequence_protocol() -> None:
    a = il((2, 3), (0, 1))
    assert len(a) == 2
    assert a[0] == (0.0, 1.0)
    assert a[-1] == (2.0, 3.0)
    assert [start for start, _ in a] == [0.0, 2.0]
    assert bool(a)
    assert not il()
    assert il().is_empty
    assert not a.is_empty
    assert a.span == (0.0, 3.0)
    assert il().span is None


@pytest.mark.parametrize(
    ("value", "inside"),
    [(0, True), (0.5, True), (1, False), (1.5, False), (2, True), (-1, False), (3, False)],
)
def test_contains_is_half_open(value: float, inside: bool) -> None:
    assert (value in il((0, 1), (2, 3))) is inside


def test_contains_other_things() -> None:
    assert "a" not in il((0, 1))
    assert True not in il((0, 2))
    assert 0.0 not in il()
    assert 1e300 in il((0, INF))


def test_equality_hash_repr_pickle() -> None:
    a = il((0, 1), (1, 2))
    b = il((0, 2))
    assert a == b
    assert hash(a) == hash(b)
    assert a != il((0, 3))
    assert a != [(0.0, 2.0)]
    assert repr(a) == "IntervalList([(0.0, 2.0)])"
    assert repr(il()) == "IntervalList([])"
    assert repr(il((-INF, 0))) == "IntervalList([(-inf, 0.0)])"
    assert pickle.loads(pickle.dumps(a)) == a


def test_immutable() -> None:
    a = il((0, 1))
    array = a.to_array()
    array[0, 0] = 5.0
    assert a == il((0, 1))
    assert np.asarray(a).tolist() == [[0.0, 1.0]]
    with pytest.raises(AttributeError):
        a.extra = 1  # type: ignore[attr-defined]
