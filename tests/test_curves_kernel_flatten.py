"""The kernel's flattening (one call per shape) against the numpy reference (curve by
curve, ``CurvedShape.reference_flattened``): the same cuts on a corpus of hard curves,
arcs and the benchmark's shapes, and under hypothesis; the bound checked by dense
sampling; the region skip; the length bound; bad buffers as located errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import geom
from benchmarks.curves_cases import cases
from geom.core import flatten_curves
from geom.curves import Arc, CurvedShape, Line, Subpath, bezier, lagrange
from geom.curves.batch import pack
from geom.curves.box import Box
from geom.errors import InvalidGeometryError
from tests.curve_checks import piece_distance
from tests.test_curves_flatten import HARD_CUBICS, HARD_QUADRATICS


def closed(segments: list) -> CurvedShape:
    """One subpath of ``segments`` (closed by a line when its ends differ)."""
    return CurvedShape([Subpath(segments)])


def corpus() -> dict[str, CurvedShape]:
    shapes = {f"cubic {k}": closed([bezier(v)]) for k, v in HARD_CUBICS.items()}
    shapes.update({f"quadratic {k}": closed([bezier(v)]) for k, v in HARD_QUADRATICS.items()})
    shapes["circle"] = closed([Arc((0, 0), 1, 1, 0, 0.3, 2 * math.pi)])
    shapes["rotated ellipse"] = closed([Arc((1, 2), 3, 0.5, 0.6, -1.0, -4.0)])
    shapes["tiny arc"] = closed([Arc((0, 0), 1e-4, 1e-4, 0, 0, math.pi)])
    shapes["lagrange"] = closed([lagrange([(0, 0), (1, 2), (2, -1), (3, 3), (4, 0), (5, 1)])])
    for case in cases():
        shapes[f"{case.name} a"] = geom.path(case.a)
        shapes[f"{case.name} b"] = geom.path(case.b)
    shapes["svg commands"] = geom.path(
        "M0 0 L10 0 H12 V3 C12 5 10 6 8 6 S4 4 3 6 Q1 8 0 6 T-2 3 A2 3 20 0 1 0 0 Z "
        "m20 20 h5 v5 a2.5 2.5 0 1 1 -5 0 z"
    )
    return shapes


CORPUS = corpus()


def size_of(shape: CurvedShape) -> float:
    """The shape's size; 1 for a shape that is one point (tolerances are relative to it)."""
    box = shape.bounds()
    return max(box.width, box.height) or 1.0


def assert_same(kernel, reference) -> None:
    """The same rings, chord for chord: counts and curve indices equal, parameters and
    vertices equal up to the last bits of the trigonometry."""
    assert kernel.segments == reference.segments
    assert kernel.unsplit == reference.unsplit
    assert kernel.curves == reference.curves
    assert len(kernel.rings) == len(reference.rings)
    for ring, ref, owner, ref_owner, t, ref_t in zip(
        kernel.rings,
        reference.rings,
        kernel.segment,
        reference.segment,
        kernel.parameter,
        reference.parameter,
        strict=True,
    ):
        np.testing.assert_array_equal(owner, ref_owner)
        np.testing.assert_allclose(t, ref_t, rtol=0, atol=1e-13)
        scale = max(1.0, float(np.abs(ref).max(initial=0.0)))
        np.testing.assert_allclose(ring, ref, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("name", sorted(CORPUS))
@pytest.mark.parametrize("relative", [1e-1, 1e-3, 1e-6, 1e-9])
def test_the_kernel_cuts_as_the_reference_does(name: str, relative: float) -> None:
    shape = CORPUS[name]
    tolerance = relative * size_of(shape)
    assert_same(shape.flattened(tolerance), shape.reference_flattened(tolerance))


@pytest.mark.parametrize("name", sorted(CORPUS))
def test_the_region_skips_as_the_reference_does(name: str) -> None:
    shape = CORPUS[name]
    box = shape.bounds()
    tolerance = 1e-4 * size_of(shape)
    corner = Box(box.xmin, box.ymin, box.xmin + box.width / 3, box.ymin + box.height / 3)
    # beyond the control points too (the boxes the skip reads)
    away = 10 * size_of(shape)
    far = Box(box.xmax + away, box.ymax + away, box.xmax + 2 * away, box.ymax + 2 * away)
    for region in (corner, far):
        assert_same(
            shape.flattened(tolerance, region), shape.reference_flattened(tolerance, region)
        )
    # far away, every curve is left out with its ring
    assert shape.flattened(tolerance, far).unsplit == shape.flattened(tolerance).curves


def kernel_cuts(shape: CurvedShape, tolerance: float) -> dict[int, np.ndarray]:
    """Each curve's cut parameters (with the end, 1) as the kernel made them."""
    flat = shape.flattened(tolerance)
    cuts: dict[int, list[float]] = {}
    for owners, ts in zip(flat.segment, flat.parameter, strict=True):
        for owner, t in zip(owners.tolist(), ts.tolist(), strict=True):
            cuts.setdefault(owner, []).append(t)
    return {k: np.array([*v, 1.0]) for k, v in cuts.items()}


@pytest.mark.parametrize("name", ["cubic loop", "cubic cusp", "rotated ellipse", "lagrange"])
@pytest.mark.parametrize("relative", [1e-2, 1e-5])
def test_the_kernel_s_chords_meet_the_bound(name: str, relative: float) -> None:
    shape = CORPUS[name]
    tolerance = relative * size_of(shape)
    segments = shape.all_segments()
    for index, ts in kernel_cuts(shape, tolerance).items():
        found = piece_distance(segments[index], ts, samples=60)
        assert found <= tolerance * (1 + 1e-7), (index, found, tolerance)


def test_the_length_bound_is_from_above() -> None:
    # an ellipse is bounded by its largest radius times its sweep: from above, loosely
    ellipse = CORPUS["rotated ellipse"]
    assert ellipse.reference_flattened(1e-3).length < ellipse.flattened(1e-3).length == 3 * 4
    for name in ("cubic s-curve", "circle", "cubic blobs 0 a"):
        shape = CORPUS[name]
        reference = shape.reference_flattened(1e-3).length  # a numerical integral
        fine = shape.flattened(1e-9 * size_of(shape)).length
        coarse = shape.flattened(1e-1 * size_of(shape)).length
        assert reference * (1 - 1e-9) <= fine <= reference * (1 + 1e-6), name
        assert fine <= coarse * (1 + 1e-12), name


coordinates = st.floats(min_value=-100, max_value=100, allow_nan=False)
point = st.tuples(coordinates, coordinates)
angle = st.floats(min_value=-2 * math.pi, max_value=2 * math.pi, allow_nan=False)
radius = st.floats(min_value=1e-3, max_value=100)
segment = st.one_of(
    st.lists(point, min_size=2, max_size=5).map(bezier),
    st.builds(
        lambda c, rx, ry, rot, a, s: Arc(c, rx, ry, rot, a, s),
        point,
        radius,
        radius,
        angle,
        angle,
        angle,
    ),
)


@settings(max_examples=40, deadline=None)
@given(st.lists(segment, min_size=1, max_size=5), st.sampled_from([1e-1, 1e-3, 1e-6]))
def test_random_paths_cut_as_the_reference(segments: list, tolerance: float) -> None:
    shape = closed(segments)
    assert_same(shape.flattened(tolerance), shape.reference_flattened(tolerance))


@settings(max_examples=15, deadline=None)
@given(st.lists(point, min_size=3, max_size=4), st.sampled_from([1e-1, 1e-3]))
def test_random_curves_meet_the_bound_in_the_kernel(control: list, tolerance: float) -> None:
    shape = closed([bezier(control)])
    curve = shape.all_segments()[0]
    found = piece_distance(curve, kernel_cuts(shape, tolerance)[0], samples=60)
    assert found <= tolerance * (1 + 1e-7)


def buffers(shape: CurvedShape):
    packed = pack([p.filled_segments() for p in shape.subpaths])
    return packed.kinds, packed.points, packed.point_offsets, packed.arcs, packed.ring_offsets


def test_bad_buffers_are_located_errors() -> None:
    kinds, points, point_offsets, arcs, rings = buffers(CORPUS["svg commands"])
    with pytest.raises(InvalidGeometryError, match="ring_offsets") as error:
        flatten_curves(kinds, points, point_offsets, arcs, rings + 1, 1e-3, None)
    assert error.value.kind == "layout"
    with pytest.raises(InvalidGeometryError, match="unknown kind 7"):
        flatten_curves(kinds + 7, points, point_offsets, arcs, rings, 1e-3, None)
    with pytest.raises(InvalidGeometryError, match="arc rows"):
        flatten_curves(kinds, points, point_offsets, arcs[:0], rings, 1e-3, None)
    with pytest.raises(InvalidGeometryError, match="point_offsets must start at 0"):
        flatten_curves(kinds, points, point_offsets[:-1], arcs, rings, 1e-3, None)
    with pytest.raises(InvalidGeometryError, match="curve kinds but"):
        flatten_curves(kinds[:-1], points, point_offsets, arcs, rings, 1e-3, None)
    broken = points.copy()
    broken[4] = (np.nan, 0)
    with pytest.raises(InvalidGeometryError, match="non-finite") as error:
        flatten_curves(kinds, broken, point_offsets, arcs, rings, 1e-3, None)
    assert (error.value.kind, error.value.ring) == ("non_finite", 0)
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(InvalidGeometryError, match="tolerance"):
            flatten_curves(kinds, points, point_offsets, arcs, rings, bad, None)
    for name in ("circle", "cubic s-curve"):
        # a tolerance below float64 resolution: refused, not halved forever
        with pytest.raises(InvalidGeometryError, match="resolution of curve 0") as error:
            flatten_curves(*buffers(CORPUS[name]), 1e-300, None)
        assert (error.value.kind, error.value.ring, error.value.vertex) == ("tolerance", 0, 0)
    # a fine but resolvable tolerance on a huge circle: more chords than the kernel makes
    huge = closed([Arc((0, 0), 1e9, 1e9, 0, 0, 2 * math.pi)])
    with pytest.raises(InvalidGeometryError, match="chords") as error:
        flatten_curves(*buffers(huge), 1e-5, None)
    assert error.value.kind == "too_large"


def test_rings_of_no_curves_and_no_rings() -> None:
    empty = CurvedShape([])
    flat = empty.flattened(1e-3)
    assert (flat.rings, flat.segments, flat.curves) == ([], 0, 0)
    lines = closed([Line([(0, 0), (1, 0)]), Line([(1, 0), (0, 1)])])
    flat = lines.flattened(1e-3)
    assert (flat.segments, flat.curves, flat.length) == (3, 0, 0.0)
    assert lines.flatten(1e-3).area == 0.5
