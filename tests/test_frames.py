"""geom.frames: coordinate systems compose and invert as maps do, rotations are proper
and exact on quarter turns, and the camera's central projection agrees with the
pinhole formula written out independently."""

from __future__ import annotations

import doctest

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geom import frames
from geom.frames import WORLD, Camera, CoordinateSystem, rotation

ANGLE = st.floats(-720, 720, allow_nan=False)
COORD = st.floats(-50, 50, allow_nan=False)
POINT = st.tuples(COORD, COORD, COORD)
AXIS = st.one_of(
    st.sampled_from(["x", "y", "z"]),
    st.tuples(COORD, COORD, COORD).filter(lambda v: np.linalg.norm(v) > 1e-3),
)


@st.composite
def systems(draw) -> CoordinateSystem:
    system = CoordinateSystem(draw(POINT))
    for _ in range(draw(st.integers(0, 3))):
        system = system.rotated(draw(AXIS), draw(ANGLE))
    return system


FEW = settings(max_examples=60, deadline=None)
"""A small budget per property: the strategies draw small integers, where the
degenerate cases (parallel, tangent, on the plane) are frequent."""


def test_doctests() -> None:
    failures, tried = doctest.testmod(frames)
    assert tried > 10
    assert failures == 0


@FEW
@given(AXIS, ANGLE, ANGLE)
def test_rotations_are_proper_and_add(axis, first, second) -> None:
    r = rotation(axis, first)
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)
    assert np.allclose(r @ rotation(axis, second), rotation(axis, first + second), atol=1e-9)
    unit = np.eye(3)[{"x": 0, "y": 1, "z": 2}[axis]] if isinstance(axis, str) else np.array(axis)
    assert np.allclose(r @ unit, unit, atol=1e-9)  # the axis stays put


def test_quarter_turns_are_exact() -> None:
    assert (rotation("x", 90) @ [0.0, 1.0, 0.0]).tolist() == [0.0, 0.0, 1.0]
    assert (rotation("y", -90) @ [1.0, 0.0, 0.0]).tolist() == [0.0, 0.0, 1.0]
    assert rotation("z", 180).tolist() == [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]


@FEW
@given(systems(), systems(), st.lists(POINT, min_size=1, max_size=4))
def test_compose_and_invert(outer, inner, points) -> None:
    p = np.array(points)
    assert np.allclose(outer.to_local(outer.to_world(p)), p, atol=1e-9)
    assert np.allclose(
        outer.compose(inner).to_world(p), outer.to_world(inner.to_world(p)), atol=1e-9
    )
    assert np.allclose(outer.inverse().to_world(p), outer.to_local(p), atol=1e-9)
    assert outer.compose(outer.inverse()) == WORLD


@FEW
@given(systems(), AXIS, ANGLE)
def test_rotated_turns_about_own_axis(system, axis, degrees) -> None:
    turned = system.rotated(axis, degrees)
    assert np.array_equal(turned.origin, system.origin)
    # a point given in the system's coordinates, turned in those coordinates
    local = np.array([[1.0, 2.0, 3.0]])
    expected = system.to_world((rotation(axis, degrees) @ local.T).T)
    assert np.allclose(turned.to_world(local), expected, atol=1e-9)


def test_bad_systems_are_refused() -> None:
    with pytest.raises(ValueError, match="orthonormal"):
        CoordinateSystem((0, 0, 0), [[1, 0, 0], [1, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="right-handed"):
        CoordinateSystem((0, 0, 0), [[1, 0, 0], [0, 1, 0], [0, 0, -1]])
    with pytest.raises(ValueError, match="axis"):
        rotation("w", 10)
    with pytest.raises(ValueError, match="distance"):
        Camera(WORLD, distance=0)
    with pytest.raises(ValueError, match="along the view"):
        Camera.looking_at((0, 0, 5), (0, 0, 0), up=(0, 0, 1))


@settings(max_examples=40, deadline=None)
@given(
    POINT.filter(lambda p: np.linalg.norm(p) > 1),
    st.floats(0.1, 10),
    st.lists(POINT, min_size=1, max_size=5),
)
def test_camera_is_the_pinhole_formula(observer, distance, points) -> None:
    if np.linalg.norm(np.cross(observer, (0, 0, 1))) < 1e-3:
        return
    camera = Camera.looking_at(observer, (0, 0, 0), distance=distance)
    forward = -np.asarray(observer) / np.linalg.norm(observer)
    right = np.cross(forward, (0, 0, 1))
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    p = np.array(points) - observer
    depth = p @ forward
    seen = camera.project(points)
    assert np.allclose(seen.depth, depth, atol=1e-9)
    front = depth > 1e-6
    expected = distance * np.stack([p @ right, p @ up], axis=1)[front] / depth[front, None]
    assert np.allclose(seen.screen[front], expected, rtol=1e-9, atol=1e-9)
    assert np.isnan(seen.screen[depth < 0]).all()


def test_rotating_the_world_is_orbiting_the_camera() -> None:
    points = np.array([[1.0, 2.0, 0.5], [-1.0, 0.0, 2.0]])
    turned = WORLD.rotated("z", 30)
    still = Camera.looking_at((0, -10, 3), (0, 0, 0), world=turned)
    orbit_at = rotation("z", -30) @ np.array([0.0, -10.0, 3.0])
    moved = Camera.looking_at(orbit_at, (0, 0, 0))
    assert np.allclose(still.project(points).screen, moved.project(points).screen, atol=1e-12)
