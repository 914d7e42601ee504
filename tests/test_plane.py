"""geom.plane: frames, Newell normals, exact axis planes, coplanarity errors."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from geom.errors import InvalidGeometryError
from geom.plane import DEFAULT_RTOL, Frame, check_coplanar, fit_frame

SQUARE_2D = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)


def on_plane(points_2d: np.ndarray, frame: Frame) -> np.ndarray:
    return frame.lift(points_2d)


def operand(*rings: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One polygon with the given rings, in the flat layout."""
    coords = np.concatenate(rings)
    ring_offsets = np.concatenate([[0], np.cumsum([len(r) for r in rings])]).astype(np.int64)
    return coords, ring_offsets, np.array([0, len(rings)], dtype=np.int64)


def at_z(points_2d: np.ndarray, z: float) -> np.ndarray:
    return np.column_stack([points_2d, np.full(len(points_2d), z)])


TILTED = Frame.from_plane(normal=(1.0, 2.0, 3.0), point=(10.0, -4.0, 2.5))


# ----------------------------------------------------------------------------- Frame


def test_axis_plane_projects_and_lifts_exactly() -> None:
    frame = Frame.from_plane((0, 0, 1), (3, 4, 5))
    assert frame.origin.tolist() == [0.0, 0.0, 5.0]
    points = at_z(np.array([[0.1, 0.7], [1e-300, 3e10], [-2.5, 1 / 3]]), 5.0)
    plane = frame.project(points)
    assert plane.tolist() == points[:, :2].tolist()  # bit for bit
    assert frame.lift(plane).tolist() == points.tolist()


@pytest.mark.parametrize(
    ("normal", "basis"),
    [
        ((0, 0, 1), [[1, 0, 0], [0, 1, 0], [0, 0, 1]]),
        ((0, 0, -3), [[1, 0, 0], [0, -1, 0], [0, 0, -1]]),
        ((2, 0, 0), [[0, 1, 0], [0, 0, 1], [1, 0, 0]]),
        ((0, 1, 0), [[0, 0, 1], [1, 0, 0], [0, 1, 0]]),
        ((0, -1, 0), [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]),
    ],
)
def test_axis_normals_get_exact_right_handed_bases(
    normal: tuple[float, float, float], basis: list[list[float]]
) -> None:
    frame = Frame.from_plane(normal)
    assert frame.basis.tolist() == [[float(v) for v in row] for row in basis]
    assert np.linalg.det(frame.basis) == 1.0


def test_tilted_frame_is_orthonormal_and_on_the_plane() -> None:
    basis = TILTED.basis
    np.testing.assert_allclose(basis @ basis.T, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(basis[2], np.array([1, 2, 3]) / math.sqrt(14), rtol=1e-15)
    assert np.linalg.det(basis) == pytest.approx(1.0)
    # the origin is the foot of the perpendicular from (0, 0, 0)
    np.testing.assert_allclose(np.cross(TILTED.origin, basis[2]), 0, atol=1e-12)
    assert TILTED.distance([[10.0, -4.0, 2.5]])[0] == pytest.approx(0, abs=1e-12)


def test_tilted_round_trip_is_close_and_lifts_onto_the_plane() -> None:
    rng = np.random.default_rng(5)
    plane = rng.uniform(-100, 100, size=(1000, 2))
    lifted = TILTED.lift(plane)
    assert np.abs(TILTED.distance(lifted)).max() < 1e-12
    np.testing.assert_allclose(TILTED.project(lifted), plane, atol=1e-12)


def test_counter_clockwise_in_the_plane_is_counter_clockwise_about_the_normal() -> None:
    lifted = TILTED.lift(SQUARE_2D)  # CCW in (u, v)
    assert fit_frame([lifted]).normal @ TILTED.normal == pytest.approx(1.0)


def test_frame_validation() -> None:
    with pytest.raises(ValueError, match="shape"):
        Frame([0, 0], np.eye(3))
    with pytest.raises(ValueError, match="orthonormal"):
        Frame([0, 0, 0], [[1, 0, 0], [1, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="right-handed"):
        Frame([0, 0, 0], [[0, 1, 0], [1, 0, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="finite"):
        Frame([0, 0, math.nan], np.eye(3))
    with pytest.raises(ValueError, match="non-zero"):
        Frame.from_plane((0, 0, 0))


def test_frame_is_immutable_comparable_and_picklable() -> None:
    frame = Frame.from_plane((0, 0, 1), (0, 0, 2))
    with pytest.raises(ValueError, match="read-only"):
        frame.origin[0] = 1.0
    assert frame == Frame([0, 0, 2], np.eye(3))
    assert frame != Frame([0, 0, 3], np.eye(3))
    assert hash(frame) == hash(Frame([0, 0, 2], np.eye(3)))
    assert pickle.loads(pickle.dumps(frame)) == frame
    assert repr(frame).startswith("Frame(origin=[0.0, 0.0, 2.0]")


def test_project_and_lift_check_shapes() -> None:
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        TILTED.project([[1.0, 2.0]])
    with pytest.raises(ValueError, match=r"\(n, 2\)"):
        TILTED.lift([[1.0, 2.0, 3.0]])
    assert TILTED.project(np.empty((0, 3))).shape == (0, 2)
    assert TILTED.lift([]).shape == (0, 3)


# ----------------------------------------------------------------------------- fit_frame


def test_fit_frame_z_plane_is_exact() -> None:
    frame = fit_frame([at_z(SQUARE_2D, 2.0)])
    assert frame.basis.tolist() == np.eye(3).tolist()
    assert frame.origin.tolist() == [0.0, 0.0, 2.0]
    clockwise = fit_frame([at_z(SQUARE_2D[::-1], 2.0)])
    assert clockwise.normal.tolist() == [0.0, 0.0, -1.0]
    assert clockwise.origin.tolist() == [0.0, 0.0, 2.0]


def test_fit_frame_tilted_plane() -> None:
    ring = TILTED.lift(np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [0, 2]], dtype=float))
    frame = fit_frame([ring])
    np.testing.assert_allclose(frame.normal, TILTED.normal, atol=1e-14)
    assert np.abs(frame.distance(ring)).max() < 1e-12


def test_rings_of_opposite_winding_reinforce() -> None:
    # two disjoint squares, one CCW and one CW: a plain Newell sum would cancel to 0
    a = at_z(SQUARE_2D, 1.0)
    b = at_z(SQUARE_2D[::-1] + [5, 0], 1.0)
    frame = fit_frame([a, b])
    assert abs(frame.normal[2]) == 1.0


def test_closed_rings_and_holes() -> None:
    shell = at_z(np.array([[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]], dtype=float), -3.0)
    hole = at_z(np.array([[1, 1], [1, 3], [3, 3], [3, 1], [1, 1]], dtype=float), -3.0)
    frame = fit_frame([shell, hole])
    assert frame.normal.tolist() == [0.0, 0.0, 1.0]
    assert frame.origin.tolist() == [0.0, 0.0, -3.0]


@pytest.mark.parametrize(
    "rings",
    [
        [np.array([[0, 0, 0], [1, 1, 1], [2, 2, 2]], dtype=float)],
        [np.array([[1, 2, 3], [1, 2, 3], [1, 2, 3]], dtype=float)],
        [],
    ],
    ids=["collinear", "one-point", "nothing"],
)
def test_degenerate_rings_span_no_plane(rings: list[np.ndarray]) -> None:
    with pytest.raises(InvalidGeometryError, match="span no plane"):
        fit_frame(rings)
    frame = fit_frame(rings, allow_degenerate=True)
    if rings:
        assert np.abs(frame.distance(rings[0])).max() < 1e-12  # the points are on it


def test_degenerate_line_prefers_a_simple_plane() -> None:
    line = np.array([[0, 0, 5], [1, 0, 5], [3, 0, 5]], dtype=float)
    frame = fit_frame([line], allow_degenerate=True)
    assert frame.normal.tolist() == [0.0, 0.0, 1.0]
    assert frame.origin.tolist() == [0.0, 0.0, 5.0]


# ----------------------------------------------------------------------------- check_coplanar


def test_coplanar_operands_pass_and_share_a_frame() -> None:
    a = operand(at_z(SQUARE_2D, 4.0))
    b = operand(at_z(SQUARE_2D + 0.5, 4.0))
    frame = check_coplanar([a, b])
    assert frame.origin.tolist() == [0.0, 0.0, 4.0]


def test_tilted_coplanar_operands_far_from_the_origin() -> None:
    far = Frame.from_plane((1, 1, 1), (1e6, 1e6, 1e6))
    a = operand(far.lift(SQUARE_2D))
    b = operand(far.lift(SQUARE_2D * 3 + 0.5))
    frame = check_coplanar([a, b])
    np.testing.assert_allclose(frame.normal, far.normal, atol=1e-9)


def test_noise_below_the_tolerance_passes() -> None:
    ring = at_z(SQUARE_2D * 100, 0.0)
    ring[2, 2] = 1e-8  # tolerance is 1e-9 * 100 = 1e-7
    check_coplanar([operand(ring)])


def test_vertex_off_the_plane_is_located() -> None:
    shell = at_z(SQUARE_2D * 4, 0.0)
    hole = at_z(np.array([[1, 1], [1, 3], [3, 3], [3, 1]], dtype=float), 0.0)
    hole[2, 2] = 0.5
    a = operand(at_z(SQUARE_2D, 0.0))
    b = operand(shell, hole)
    with pytest.raises(InvalidGeometryError) as caught:
        check_coplanar([a, b])
    error = caught.value
    assert (error.operand, error.polygon, error.ring, error.vertex) == ("b", 0, 1, 2)
    assert error.kind == "not_coplanar"
    message = str(error)
    assert message.startswith("operand b, polygon 0, ring 1, vertex 2: not coplanar:")
    assert "tolerance 4e-09" in message
    assert "off the plane of its own rings" in message


def test_single_operand_messages_name_no_operand() -> None:
    ring = at_z(SQUARE_2D, 0.0)
    ring[1, 2] = 0.25
    with pytest.raises(InvalidGeometryError) as caught:
        check_coplanar([operand(ring)], operand_ids=[None])
    assert caught.value.operand is None
    assert str(caught.value).startswith("polygon 0, ring 0, vertex ")


def test_parallel_planes() -> None:
    a = operand(at_z(SQUARE_2D, 0.0))
    b = operand(at_z(SQUARE_2D, 0.25))
    with pytest.raises(InvalidGeometryError) as caught:
        check_coplanar([a, b])
    assert str(caught.value) == (
        "a and b lie on different planes: parallel planes 0.25 apart (tolerance 1e-09)"
    )
    assert (caught.value.operand, caught.value.kind) == ("b", "different_planes")


def test_crossing_planes() -> None:
    a = operand(at_z(SQUARE_2D, 0.0))
    wall = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]], dtype=float)  # y = 0
    with pytest.raises(
        InvalidGeometryError, match="different planes: the planes meet at 90 degrees"
    ):
        check_coplanar([a, operand(wall)])


def test_labels_for_many_operands() -> None:
    parts = [operand(at_z(SQUARE_2D + [i, 0], 0.0)) for i in range(3)]
    parts.append(operand(at_z(SQUARE_2D, 1.0)))
    with pytest.raises(InvalidGeometryError) as caught:
        check_coplanar(parts, operand_labels=[f"shapes[{i}]" for i in range(4)])
    assert str(caught.value).startswith("shapes[0] and shapes[3] lie on different planes")
    assert caught.value.operand == 3


def test_collinear_operand_off_the_plane() -> None:
    a = operand(at_z(SQUARE_2D, 0.0))
    line = np.array([[0, 0, 1], [1, 0, 1], [2, 0, 1]], dtype=float)
    with pytest.raises(InvalidGeometryError) as caught:
        check_coplanar([a, operand(line)])
    assert caught.value.operand == "b"
    assert "off the plane of a" in str(caught.value)


def test_collinear_operand_on_the_plane_passes() -> None:
    a = operand(at_z(SQUARE_2D, 2.0))
    line = np.array([[0, 0, 2], [1, 0, 2], [2, 0, 2]], dtype=float)
    assert check_coplanar([a, operand(line)]).normal.tolist() == [0.0, 0.0, 1.0]


def test_given_frame_is_reused_when_it_fits() -> None:
    points = TILTED.lift(SQUARE_2D)
    assert check_coplanar([operand(points)], frame=TILTED) is TILTED
    other = Frame.from_plane((0, 0, 1))
    refit = check_coplanar([operand(points)], frame=other)
    np.testing.assert_allclose(refit.normal, TILTED.normal, atol=1e-12)


def test_rtol() -> None:
    ring = at_z(SQUARE_2D, 0.0)
    ring[0, 2] = 1e-6
    with pytest.raises(InvalidGeometryError):
        check_coplanar([operand(ring)])
    check_coplanar([operand(ring)], rtol=1e-5)
    with pytest.raises(ValueError, match="rtol"):
        check_coplanar([operand(ring)], rtol=-1.0)
    assert DEFAULT_RTOL == 1e-9
