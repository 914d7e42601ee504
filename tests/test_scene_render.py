"""Projection and hidden-surface removal: exact visible areas, the visible parts tiling
the projected scene, and pixel tests on rendered PNGs where drawing in depth order
(painter's) would be wrong."""

from __future__ import annotations

import re

import matplotlib.image
import numpy as np
import pytest

import geom
from benchmarks import checks
from benchmarks import scenes_models as models
from geom.frames import WORLD, Camera
from geom.scene import Scene
from geom.scene.projection import interior_point

RED, BLUE, GREEN = "#ff0000", "#0000ff", "#00ff00"


def rect(x0, y0, x1, y1, z, color, hole=None) -> dict:
    rings = [[[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]]]
    if hole:
        hx0, hy0, hx1, hy1 = hole
        rings.append([[hx0, hy0, z], [hx0, hy1, z], [hx1, hy1, z], [hx1, hy0, z]])
    return {
        "type": "Feature",
        "properties": {"color": color},
        "geometry": {"type": "Polygon", "coordinates": rings},
    }


TOP = Camera.looking_at((0, 0, 10), (0, 0, 0), up=(0, 1, 0), distance=5)


def pixel(image: np.ndarray, seen: list, x: float, y: float) -> str:
    """The colour at screen point (x, y) of a PNG written by Scene.render."""
    boxes = np.array([s.polygon.bounds for s in seen])
    low, high = boxes[:, :2].min(axis=0), boxes[:, 2:].max(axis=0)
    pad = 0.02 * float((high - low).max())
    x0, y0, x1, y1 = low[0] - pad, low[1] - pad, high[0] + pad, high[1] + pad
    rows, columns = image.shape[:2]
    column = int((x - x0) / (x1 - x0) * columns)
    row = int((y1 - y) / (y1 - y0) * rows)
    r, g, b = (np.round(image[row, column, :3] * 255)).astype(int)
    return f"#{r:02x}{g:02x}{b:02x}"


def render_png(
    scene: Scene, camera: Camera, tmp_path, name: str, width: int = 200
) -> tuple[np.ndarray, list]:
    target = tmp_path / name
    scene.render(camera, target, width=width)
    return matplotlib.image.imread(str(target)), scene.visible(camera)


def test_visible_areas_are_exact() -> None:
    scene = Scene([rect(-2, -2, 2, 2, 0, BLUE), rect(-0.5, -0.5, 0.5, 0.5, 5, RED)])
    seen = scene.visible(TOP)
    assert [(s.face.properties["color"], s.polygon.area) for s in seen] == [(RED, 1.0), (BLUE, 3.0)]
    assert [len(p) for p in seen[1].polygon.polygons] == [2]  # the back face has a hole
    assert scene.stats.pairs_tested == 1


@pytest.mark.parametrize("order", [1, -1])
def test_pixels_of_a_square_in_front_of_another(tmp_path, order: int) -> None:
    faces = [rect(-2, -2, 2, 2, 0, BLUE), rect(-0.5, -0.5, 0.5, 0.5, 5, RED)][::order]
    image, seen = render_png(Scene(faces), TOP, tmp_path, "two.png")
    assert pixel(image, seen, 0.0, 0.0) == RED
    assert pixel(image, seen, 0.8, 0.8) == BLUE
    assert pixel(image, seen, -0.7, 0.2) == BLUE


def test_pixels_where_painters_order_is_wrong(tmp_path) -> None:
    # a long tilted strip whose nearest vertex is nearer than the small square, but
    # which is behind it where they overlap (depth 6 against 5 at the centre)
    strip = {
        "type": "Feature",
        "properties": {"color": GREEN},
        "geometry": {
            "type": "Polygon",
            "coordinates": [[[-3, -0.5, 8], [3, -0.5, 0], [3, 0.5, 0], [-3, 0.5, 8]]],
        },
    }
    small = rect(-0.3, -0.3, 0.3, 0.3, 5, RED)
    camera = Camera.looking_at((0, 0, 10), (0, 0, 0), up=(0, 1, 0), distance=1)
    scene = Scene([strip, small])
    nearest = {s.face.properties["color"]: s.depth for s in scene.project(camera)}
    assert nearest[GREEN] < nearest[RED]  # so painting by depth would put green on top
    image, seen = render_png(scene, camera, tmp_path, "painter.png", width=800)
    # on screen the square is |y| <= 0.3 / 5 and the strip, at x = 0, |y| <= 0.5 / 6
    assert pixel(image, seen, 0.0, 0.0) == RED
    assert pixel(image, seen, 0.0, 0.072) == GREEN


def test_pixels_through_a_hole(tmp_path) -> None:
    front = rect(-0.8, -0.8, 0.8, 0.8, 5, RED, hole=(-0.3, -0.3, 0.3, 0.3))
    image, seen = render_png(Scene([rect(-2, -2, 2, 2, 0, BLUE), front]), TOP, tmp_path, "hole.png")
    assert pixel(image, seen, 0.0, 0.0) == BLUE
    assert pixel(image, seen, 0.6, 0.0) == RED
    assert pixel(image, seen, 0.9, 0.9) == BLUE


def test_visible_parts_tile_the_projected_scene() -> None:
    scene = Scene(models.buildings(2, 3, seed=4) + models.plates(1))
    camera = Camera.looking_at((-30, -40, 60), (15, 10, 5), distance=2)
    projected = scene.project(camera)
    seen = scene.visible(camera)
    everything = geom.union_all([s.polygon for s in projected])
    shown = geom.union_all([s.polygon for s in seen])
    for part in seen:
        assert checks.problems(part.polygon) == []
    assert sum(s.polygon.area for s in seen) == pytest.approx(everything.area, rel=1e-9)
    assert geom.xor(shown, everything).area <= 1e-9 * everything.area
    assert scene.stats.pairs_skipped > 0


def test_world_rotation_turns_the_picture() -> None:
    scene = Scene([rect(0, 0, 2, 1, 0, RED)])
    straight = scene.project(TOP)[0].polygon
    turned = scene.project(Camera(TOP.eye, TOP.distance, WORLD.rotated("z", 90)))[0].polygon
    assert turned.area == pytest.approx(straight.area)
    sx0, sy0, sx1, sy1 = straight.bounds
    tx0, ty0, tx1, ty1 = turned.bounds
    assert (tx1 - tx0, ty1 - ty0) == pytest.approx((sy1 - sy0, sx1 - sx0))


def test_faces_behind_the_screen_are_clipped() -> None:
    floor = rect(-5, -5, 5, 20, 0, BLUE)
    camera = Camera.looking_at((0, 0, 2), (0, 10, 0), distance=1)
    projected = scene_floor = Scene([floor]).project(camera)
    assert len(projected) == 1
    assert checks.problems(scene_floor[0].polygon) == []
    # behind the observer entirely: nothing
    assert Scene([rect(-1, -1, 1, 1, 50, RED)]).project(TOP) == []


def test_svg_has_one_path_per_visible_face(tmp_path) -> None:
    scene = Scene([rect(-2, -2, 2, 2, 0, BLUE), rect(-0.5, -0.5, 0.5, 0.5, 5, RED)])
    target = tmp_path / "view.svg"
    scene.render(TOP, target)
    text = target.read_text()
    assert re.findall(r'data-face="(\d+)"', text) == ["0", "1"]  # back first
    assert 'fill-rule="evenodd"' in text
    with pytest.raises(ValueError, match=r"\.svg or \.png"):
        scene.render(TOP, tmp_path / "view.jpg")


def test_regression_sliver_overlap_hides_nothing() -> None:
    """A sliver overlap whose heights are adjacent doubles has no float point inside:
    it is skipped, not an error (the merged block of buildings seen from (-25, -35, 45))."""
    sliver = np.array(
        [
            [0.06613619450914365, 0.13484058387223294],
            [0.0661361945091437, 0.13484058387223294],
            [0.06613619450914367, 0.13484058387223297],
        ]
    )
    assert interior_point(sliver, []) is None
    scene = Scene(models.buildings(3, 4, seed=2)).merge_coplanar()
    camera = Camera.looking_at((-25, -35, 45), (20, 15, 5), distance=1)
    seen = scene.visible(camera)
    everything = geom.union_all([s.polygon for s in scene.project(camera)])
    assert sum(s.polygon.area for s in seen) == pytest.approx(everything.area, rel=1e-9)
