"""geom.boolean_each: one operation on many pairs, in the kernel over threads.

Every answer must be the one ``geom.boolean`` gives for its pair alone, bit for bit,
whatever the thread count; errors say which element, operand, polygon, ring and vertex.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import pytest
import shapely

import geom
from benchmarks import checks
from geom import DegenerateGeometryWarning, GeoJSONError, InvalidGeometryError
from geom.plane import Frame
from tests.common import PEER_KINDS, peer_case

OPS = ("union", "intersection", "difference", "xor")


def square(x: float, y: float = 0.0, side: float = 2.0) -> dict[str, Any]:
    ring = [[x, y], [x + side, y], [x + side, y + side], [x, y + side], [x, y]]
    return {"type": "Polygon", "coordinates": [ring]}


def same_bits(got: geom.Shape, want: geom.Shape) -> None:
    assert got.coords.dtype == want.coords.dtype
    assert got.coords.tobytes() == want.coords.tobytes()
    assert got.ring_offsets.tobytes() == want.ring_offsets.tobytes()
    assert got.polygon_offsets.tobytes() == want.polygon_offsets.tobytes()
    assert got.grid_unit == want.grid_unit


PAIRS = [peer_case(kind, i) for kind in PEER_KINDS for i in range(3)]


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("threads", [1, 2, 5])
def test_each_answer_is_the_single_call_bit_for_bit(op: str, threads: int) -> None:
    a = [pair[0] for pair in PAIRS]
    b = [pair[1] for pair in PAIRS]
    got = geom.boolean_each(op, a, b, threads=threads)
    assert isinstance(got, list)
    assert len(got) == len(PAIRS)
    for i, (x, y) in enumerate(PAIRS):
        want = geom.boolean(op, x, y)
        same_bits(got[i], want)
        assert checks.problems(got[i]) == [], (op, i)


def test_results_are_valid_per_shapely_and_geom() -> None:
    a = [square(i * 0.7, (i % 3) * 0.4, 1.0 + 0.1 * i) for i in range(12)]
    hole = {
        "type": "Polygon",
        "coordinates": [
            [[0, 0], [9, 0], [9, 3], [0, 3], [0, 0]],
            [[1, 1], [1, 2], [8, 2], [8, 1], [1, 1]],
        ],
    }
    for op in OPS:
        for result in geom.boolean_each(op, a, hole):
            assert result.is_valid
            assert shapely.is_valid(result.to_shapely())
            assert geom.validate(result, rfc7946=True) == []


def test_a_single_shape_is_paired_with_every_element() -> None:
    many = [square(0), square(1), square(5)]
    assert [s.area for s in geom.boolean_each("intersection", many, square(1))] == [2.0, 4.0, 0.0]
    assert [s.area for s in geom.boolean_each("difference", square(1), many)] == [2.0, 0.0, 4.0]
    # a sequence of one broadcasts too
    assert [s.area for s in geom.boolean_each("union", [square(1)], many)] == [6.0, 4.0, 8.0]


def test_numpy_object_arrays_in_give_an_array_out() -> None:
    a = shapely.box(np.arange(4.0), 0.0, np.arange(4.0) + 2.0, 2.0)
    got = geom.boolean_each("intersection", a, shapely.box(1.0, 0.0, 3.0, 2.0))
    assert isinstance(got, np.ndarray)
    assert got.dtype == object
    assert got.shape == (4,)
    assert [s.area for s in got] == [2.0, 4.0, 2.0, 0.0]
    for s, x in zip(got, a, strict=True):
        same_bits(s, geom.intersection(x, shapely.box(1.0, 0.0, 3.0, 2.0)))


def test_empty_sequences_give_no_results() -> None:
    assert geom.boolean_each("union", [], square(0)) == []
    assert geom.boolean_each("union", [], []) == []


def test_lengths_must_match() -> None:
    with pytest.raises(ValueError, match="a has 2 shapes and b has 3"):
        geom.boolean_each("union", [square(0)] * 2, [square(1)] * 3)


def test_one_side_must_be_a_sequence() -> None:
    with pytest.raises(TypeError, match="sequence of shapes"):
        geom.boolean_each("union", square(0), square(1))


def test_two_dimensional_arrays_are_refused() -> None:
    grid = np.empty((2, 2), dtype=object)
    with pytest.raises(ValueError, match="one-dimensional"):
        geom.boolean_each("union", grid, square(0))


def test_a_kernel_error_names_element_operand_ring_and_vertex() -> None:
    bad = {
        "type": "Polygon",
        "coordinates": [
            [[0, 0], [1, 0], [1, 1], [0, 1]],
            [[0.2, 0.2], [0.4, 0.2], [float("inf"), 0.4]],
        ],
    }
    with pytest.raises(InvalidGeometryError) as caught:
        geom.boolean_each("union", [square(0), square(1), square(2)], [square(0), square(0), bad])
    error = caught.value
    assert (error.context, error.operand, error.polygon, error.ring, error.vertex) == (
        "element 2",
        "b",
        0,
        1,
        2,
    )
    assert error.path == ["coordinates", 1, 2]
    assert str(error).startswith("element 2: operand b, polygon 0, ring 1, vertex 2")


def test_the_first_failing_element_is_raised() -> None:
    nan = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [float("nan"), 1]]]}
    with pytest.raises(InvalidGeometryError) as caught:
        geom.boolean_each("xor", [square(0), nan, nan], square(1), threads=2)
    assert caught.value.context == "element 1"
    assert caught.value.operand == "a"


def test_a_geojson_error_names_its_element() -> None:
    with pytest.raises(GeoJSONError) as caught:
        geom.boolean_each("union", [square(0), {"type": "Point", "coordinates": [0, 0]}], square(1))
    assert caught.value.context == "element 1"
    assert caught.value.operand == "a"


def test_a_broadcast_operand_error_names_no_element() -> None:
    with pytest.raises(GeoJSONError) as caught:
        geom.boolean_each("union", [square(0)], {"type": "Polygon"})
    assert caught.value.context is None
    assert caught.value.operand == "b"


def test_degenerate_rings_warn_or_raise_per_element() -> None:
    sliver = {"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0]]]}
    with pytest.warns(DegenerateGeometryWarning):
        got = geom.boolean_each("union", [square(0), sliver], square(0))
    assert [s.area for s in got] == [4.0, 4.0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        quiet = geom.boolean_each("union", [sliver], square(0), on_degenerate="ignore")
    assert quiet[0].area == 4.0
    with pytest.raises(InvalidGeometryError, match="degenerate"):
        geom.boolean_each("union", [square(0), sliver], square(0), on_degenerate="raise")


def test_three_dimensional_pairs_match_single_calls() -> None:
    frame = Frame.from_plane((1.0, 2.0, 3.0), (0.5, -1.0, 2.0))

    def lifted(shape: dict[str, Any]) -> dict[str, Any]:
        ring = np.array(shape["coordinates"][0], dtype=float)
        return {"type": "Polygon", "coordinates": [frame.lift(ring).tolist()]}

    a = [lifted(square(i * 0.5)) for i in range(4)]
    b = lifted(square(0.75))
    got = geom.boolean_each("intersection", a, b, threads=2)
    for result, x in zip(got, a, strict=True):
        assert result.dimension == 3
        same_bits(result, geom.intersection(x, b))


def test_threads_must_be_a_positive_integer(monkeypatch: pytest.MonkeyPatch) -> None:
    with pytest.raises(ValueError, match="threads must be a positive integer"):
        geom.boolean_each("union", [square(0)], square(1), threads=0)
    monkeypatch.setenv("GEOM_THREADS", "many")
    with pytest.raises(ValueError, match="GEOM_THREADS must be a positive integer"):
        geom.boolean_each("union", [square(0)], square(1))
    monkeypatch.setenv("GEOM_THREADS", "3")
    assert geom.boolean_each("union", [square(0)], square(1))[0].area == 6.0


def test_layer_each_is_the_same_on_any_thread_count(monkeypatch: pytest.MonkeyPatch) -> None:
    from geom import layer

    records = [square(i * 0.6, (i % 4) * 0.3, 1.0) for i in range(40)]
    features, _ = layer.normalized(layer.read_features(records))
    b = geom.union_all([square(1.0, 0.5, 6.0), square(20.0, 0.0)])
    answers = []
    for threads in ("1", "2"):
        monkeypatch.setenv("GEOM_THREADS", threads)
        answers.append(layer.each("xor", features, b))
    for one, two, feature in zip(*answers, features, strict=True):
        same_bits(one.shape, two.shape)
        same_bits(one.shape, geom.xor(feature.region, b))
