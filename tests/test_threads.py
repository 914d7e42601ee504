"""One large operation over several threads: ``geom.union(a, b, threads=...)`` and the
other single calls, ``union_all`` and ``boolean_each`` on batches large enough to be
spread.

The answer must be the one-thread answer bit for bit on any thread count, and valid
(geom's validator and shapely's). The cases are generated at sizes above the size
below which the kernel keeps a phase on one thread (2^15 vertices), except the spiky
stars, whose crossings make such a size take a minute: their pairs are spread by
``boolean_each`` instead, whose own threshold is 4096 vertices in all.
"""

from __future__ import annotations

import os
import signal
import time

import pytest

import geom
from benchmarks import checks
from benchmarks.families import Case, generate
from benchmarks.threads import pairs_of
from tests.test_vectorized import same_bits

THREADS = (2, 3, 8)

# (family, size, op): each family once, above the threshold, the operations in turn.
CASES = [
    ("blobs", 17_000, "difference"),
    ("circles", 17_000, "intersection"),
    ("coastlines", 17_000, "difference"),
    ("rotated", 17_000, "xor"),
    ("far", 17_000, "union"),
    ("grid", 8_500, "xor"),
    ("holes", 3_300, "intersection"),
    ("checkerboard", 8_500, "union"),
    ("fans", 11_000, "union"),
    ("many_holes", 8_500, "xor"),
]


def shapes_of(case: Case) -> tuple[geom.Shape, geom.Shape]:
    return tuple(  # type: ignore[return-value]
        geom.Shape(o.coords, o.ring_offsets, o.polygon_offsets) for o in (case.a, case.b)
    )


@pytest.mark.parametrize(("family", "size", "op"), CASES, ids=[c[0] for c in CASES])
def test_a_large_call_is_the_same_on_any_thread_count(family: str, size: int, op: str) -> None:
    case = generate(family, size)
    assert case.vertices >= 2**15, "the case must be large enough to be spread"
    a, b = shapes_of(case)
    want = geom.boolean(op, a, b, threads=1)
    assert checks.problems(want) == []
    assert want.area > 0
    for threads in THREADS:
        same_bits(geom.boolean(op, a, b, threads=threads), want)


def test_rounded_coordinates_sorted_over_threads_give_the_same_answer() -> None:
    # Circles' vertices are not on the fitted grid: every one is rounded, and the
    # rounded points are sorted (over threads where there are many) to be given back.
    case = generate("circles", 40_000)
    a, b = shapes_of(case)
    want = geom.union(a, b, threads=1)
    assert checks.problems(want) == []
    for threads in THREADS:
        same_bits(geom.union(a, b, threads=threads), want)
    # And on a caller's grid, where nothing is given back.
    want = geom.union(a, b, grid_size=2.0**-30, threads=1)
    same_bits(geom.union(a, b, grid_size=2.0**-30, threads=2), want)


def test_union_all_is_the_same_on_any_thread_count() -> None:
    parts = [shapes_of(generate("coastlines", 3_000, seed)) for seed in range(6)]
    shapes = [s for pair in parts for s in pair]
    want = geom.union_all(shapes, threads=1)
    assert checks.problems(want) == []
    for threads in THREADS:
        same_bits(geom.union_all(shapes, threads=threads), want)


@pytest.mark.parametrize("family", ["stars", "coastlines", "grid"])
def test_a_spread_batch_is_the_same_on_any_thread_count(family: str) -> None:
    a, b = pairs_of(family, {"stars": 300, "coastlines": 1_000, "grid": 200}[family], 12)
    want = geom.boolean_each("intersection", a, b, threads=1)
    for got in [geom.boolean_each("intersection", a, b, threads=t) for t in THREADS]:
        for mine, theirs in zip(got, want, strict=True):
            same_bits(mine, theirs)
    assert all(checks.problems(w) == [] for w in want)


def test_the_first_bad_operand_is_reported_on_any_thread_count() -> None:
    case = generate("circles", 17_000)
    bad_a = case.a.coords.copy()
    bad_a[5] = [float("nan"), 0.0]
    bad_b = case.b.coords.copy()
    bad_b[7] = [float("inf"), 0.0]
    both_bad = (
        geom.Shape(bad_a, case.a.ring_offsets, case.a.polygon_offsets),
        geom.Shape(bad_b, case.b.ring_offsets, case.b.polygon_offsets),
    )
    for threads in (1, 2):
        with pytest.raises(geom.InvalidGeometryError) as error:
            geom.union(*both_bad, threads=threads)
        assert (error.value.operand, error.value.vertex) == ("a", 5)


@pytest.mark.parametrize("threads", [0, -1, 1.5, "2", True])
def test_threads_must_be_a_positive_integer(threads: object) -> None:
    square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    with pytest.raises(ValueError, match="threads must be a positive integer"):
        geom.union(square, square, threads=threads)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="threads must be a positive integer"):
        geom.union_all([square], threads=threads)  # type: ignore[arg-type]


def test_geom_threads_is_read_by_large_single_calls(monkeypatch: pytest.MonkeyPatch) -> None:
    square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    a, b = shapes_of(generate("circles", 17_000))
    monkeypatch.setenv("GEOM_THREADS", "2")
    want = geom.union(a, b, threads=1)
    same_bits(geom.union(a, b), want)
    monkeypatch.setenv("GEOM_THREADS", "none")
    with pytest.raises(ValueError, match="GEOM_THREADS must be a positive integer"):
        geom.union(a, b)
    with pytest.raises(ValueError, match="GEOM_THREADS must be a positive integer"):
        geom.union_all([a, b])
    # A call too small to be spread does not read the setting; a given count wins.
    assert geom.union(square, square).area == 1.0
    same_bits(geom.union(a, b, threads=2), want)


def test_a_forked_child_starts_its_own_pool() -> None:
    # The parent's pool threads are not in a forked child; a loop posted to them would
    # wait for ever. The child must start its own and answer.
    a, b = shapes_of(generate("circles", 17_000))
    want = geom.union(a, b, threads=2)
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        got = geom.union(a, b, threads=2)
        os._exit(0 if got.coords.tobytes() == want.coords.tobytes() else 1)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            assert os.waitstatus_to_exitcode(status) == 0
            return
        time.sleep(0.05)
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    pytest.fail("the forked child hung in the kernel's pool")
