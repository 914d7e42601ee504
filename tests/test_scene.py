"""geom.scene: grouping by plane, per-plane booleans against 2D booleans in each plane's
frame, merges against exact areas, sections against exact plane-segment
intersections, picking against brute force; every output face valid (geom's
validator and shapely, in the plane)."""

from __future__ import annotations

import doctest
import importlib
import math
from fractions import Fraction

import numpy as np
import pytest
import shapely

import geom
from benchmarks import checks, oracle
from benchmarks import scenes_models as models
from geom import intersect
from geom.errors import DegenerateGeometryWarning, InvalidGeometryError
from geom.frames import rotation
from geom.plane import fit_frame
from geom.scene import Scene, read_faces
from geom.scene.grouping import newell_normals

MODULES = [
    "geom.scene",
    "geom.scene.faces",
    "geom.scene.planes",
    "geom.scene.grouping",
    "geom.scene.bounds",
    "geom.scene.booleans",
    "geom.scene.section",
    "geom.scene.picking",
    "geom.scene.projection",
    "geom.scene.render",
    "geom.scene.meshes",
    "geom.scene.stats",
    "geom.scene.scene",
]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name: str) -> None:
    failures, tried = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert tried > 0
    assert failures == 0


def square(x: float, y: float, z: float, side: float = 2) -> dict:
    ring = [[x, y, z], [x + side, y, z], [x + side, y + side, z], [x, y + side, z]]
    return {"type": "Polygon", "coordinates": [ring]}


def placed(faces: list[dict], turn: np.ndarray, shift: np.ndarray) -> list[dict]:
    """The faces moved by a rotation and a shift (off every axis plane)."""
    out = []
    for face in faces:
        geometry = face.get("geometry", face)
        rings = [
            (np.asarray(ring, dtype=np.float64) @ turn.T + shift).tolist()
            for ring in geometry["coordinates"]
        ]
        out.append({"type": "Polygon", "coordinates": rings})
    return out


TURN = rotation((1, 2, 3), 37)
SHIFT = np.array([10.0, -20.0, 5.0])


def assert_valid(face) -> None:
    """The face as written (its shape's normal form: a result is its own) is valid."""
    written = face.shape if face.shape.grid_unit is not None else geom.union_all([face.shape])
    assert checks.problems(written) == [], face.id


# ------------------------------------------------------------------------ grouping


def test_same_plane_within_tolerance_and_not_beyond() -> None:
    scene = Scene([square(0, 0, 1), square(5, 0, 1 + 1e-12), square(0, 5, 1 + 1e-6)])
    assert [face.plane.index for face in scene.faces] == [0, 0, 1]


def test_opposite_normals_share_a_plane_with_their_facing() -> None:
    up = square(0, 0, 3)
    down = {"type": "Polygon", "coordinates": [up["coordinates"][0][::-1]]}
    scene = Scene([up, down])
    assert len(scene.planes) == 1
    assert [face.facing for face in scene.faces] == [1, -1]
    assert scene.faces[1].normal.tolist() == [0.0, 0.0, -1.0]
    # the written face keeps its orientation: its Newell normal points down
    ring = np.array(scene.faces[1].to_feature()["geometry"]["coordinates"][0][0])
    assert np.cross(ring[1] - ring[0], ring[2] - ring[1])[2] < 0


def test_tilted_mesh_is_one_plane() -> None:
    wall = placed(models.wall_with_window(6, 4, (2, 1, 4, 3)), TURN, SHIFT)
    scene = Scene(wall)
    assert len(scene.planes) == 1
    assert np.allclose(scene.planes[0].normal, TURN[:, 2], atol=1e-12)


def test_quick_normals_agree_with_the_careful_fit() -> None:
    items = placed(models.plates(2) + models.wall_with_window(3, 3, (1, 1, 2, 2)), TURN, SHIFT)
    rings = list(read_faces(items))
    quick = newell_normals(rings, 1e-9)
    for face, normal in zip(rings, quick, strict=True):
        assert np.allclose(normal, fit_frame(face.rings()).normal, rtol=0, atol=1e-12)


def test_one_tilted_plane_far_from_the_origin() -> None:
    wall = placed(models.wall_with_window(6, 4, (2, 1, 4, 3)), TURN, np.array([3e6, -1e6, 2e6]))
    scene = Scene(wall)
    assert len(scene.planes) == 1
    assert scene.merge_coplanar().faces[0].area == pytest.approx(20.0, rel=1e-9)


def test_features_keep_ids_and_properties_and_multipolygons_split() -> None:
    two = {
        "type": "Feature",
        "id": "roof",
        "properties": {"color": "red"},
        "geometry": {
            "type": "MultiPolygon",
            "coordinates": [square(0, 0, 0)["coordinates"], square(0, 0, 4)["coordinates"]],
        },
    }
    scene = Scene([{"type": "FeatureCollection", "features": [two]}, square(9, 9, 9)])
    assert [face.id for face in scene.faces] == ["roof.0", "roof.1", 1]
    assert scene.faces[0].properties == {"color": "red"}
    assert len(scene.planes) == 3


def test_non_planar_face_is_an_error_naming_it() -> None:
    bent = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0], [1, 1, 0.5], [0, 1, 0]]]}
    with pytest.raises(InvalidGeometryError, match=r"face 1.*not planar") as caught:
        Scene([square(0, 0, 0), bent])
    assert caught.value.kind == "not_coplanar"


def test_collinear_face_is_dropped_with_a_warning() -> None:
    needle = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 1, 1], [2, 2, 2]]]}
    with pytest.warns(DegenerateGeometryWarning, match=r"span no plane.*1"):
        scene = Scene([square(0, 0, 0), needle])
    assert len(scene) == 1


# ------------------------------------------------------------------------ booleans


def plane_truth(op: str, a_faces, b_faces, frame) -> geom.Shape:
    """The 2D boolean in the plane's frame, from the faces as given."""

    def flat(faces):
        shapes = [
            geom.Shape(
                frame.project(f.shape.input_layout.coords),
                f.shape.input_layout.ring_offsets,
                f.shape.input_layout.polygon_offsets,
            )
            for f in faces
        ]
        return geom.union_all(shapes)

    return geom.boolean(op, flat(a_faces), flat(b_faces))


def region_in(frame, faces) -> shapely.MultiPolygon:
    parts = []
    for face in faces:
        for poly in face.shape.polygons:
            rings = [frame.project(ring) for ring in poly]
            parts.append(shapely.Polygon(rings[0], rings[1:]))
    return shapely.union_all(parts) if parts else shapely.MultiPolygon()


def scene_pair(kind: str) -> tuple[list, list]:
    if kind == "axis":
        a = [*models.box_quads((0, 0, 0), (4, 4, 4)), *models.plates(2)]
        b = [*models.box_quads((2, 2, 0), (6, 6, 4)), square(30, 30, 2), *models.plates(1, seed=5)]
        return a, b
    a = models.wall_with_window(6, 4, (2, 1, 4, 3)) + [square(20, 0, 0), square(0.5, 0.5, 1)]
    b = models.wall_with_window(5, 5, (1, 1, 2, 2), place=lambda u, v: (u + 1.5, v - 0.5, 0))
    return placed(a, TURN, SHIFT), placed(b + models.box_quads((0, 0, 0), (1, 1, 1)), TURN, SHIFT)


@pytest.mark.parametrize("kind", ["axis", "tilted"])
@pytest.mark.parametrize("op", ["union", "intersection", "difference", "xor"])
def test_boolean_matches_2d_booleans_in_each_plane(kind: str, op: str) -> None:
    a_items, b_items = scene_pair(kind)
    a, b = Scene(a_items), Scene(b_items)
    result = a.boolean(op, b)
    joint = Scene([*a.faces, *b.faces])
    split = len(a)
    checked = 0
    for plane in joint.planes:
        on = [f for f in joint.faces if f.plane is plane]
        a_on = [f for f in on if joint.faces.index(f) < split]
        b_on = [f for f in on if joint.faces.index(f) >= split]
        truth = plane_truth(op, a_on, b_on, plane.frame)
        got = [f for f in result.faces if f.plane.frame == plane.frame]
        for face in got:
            assert_valid(face)
        region = region_in(plane.frame, got)
        tolerance = 1e-9 * max(truth.area, 1.0)
        assert abs(region.area - truth.area) <= tolerance, (op, plane.index)
        assert shapely.symmetric_difference(region, truth.to_shapely()).area <= tolerance
        checked += bool(a_on and b_on)
    assert checked >= 2
    assert a.stats.planes_skipped > 0
    assert a.stats.planes_computed == checked


def test_boolean_exact_areas_and_skips_on_an_axis_plane() -> None:
    a = Scene([square(0, 0, 0), square(10, 0, 0), square(0, 0, 7)])
    b = Scene([square(1, 1, 0), square(0, 0, 9)])
    result = a.boolean("union", b)
    flat = [oracle.boolean_area("union", sq(0, 0), sq(1, 1)), 4, 4, 4]
    assert sorted(f.area for f in result.faces) == sorted(float(x) for x in flat)
    stats = a.stats
    assert (stats.planes_computed, stats.planes_skipped) == (1, 2)
    assert (stats.pairs_tested, stats.pairs_skipped, stats.kernel_calls) == (1, 1, 1)


def sq(x: float, y: float) -> dict:
    return {"type": "Polygon", "coordinates": [[[x, y], [x + 2, y], [x + 2, y + 2], [x, y + 2]]]}


def test_boolean_takes_geojson_and_aliases() -> None:
    a = Scene([square(0, 0, 0)])
    assert [f.area for f in a.boolean("symmetric_difference", [square(1, 0, 0)]).faces] == [4.0]
    with pytest.raises(ValueError, match="op must be one of"):
        a.boolean("mosaic", a)


# ------------------------------------------------------------------------ merge


def test_merge_of_a_triangulated_wall_is_a_polygon_with_a_hole() -> None:
    wall = models.wall_with_window(6, 4, (2, 1, 4, 3), place=lambda u, v: (0, u, v))
    merged = Scene(wall).merge_coplanar()
    assert len(merged.faces) == 1
    face = merged.faces[0]
    assert face.area == 6 * 4 - 2 * 2  # exact: an axis plane projects exactly
    assert [len(poly) for poly in face.polygons] == [2]
    assert face.properties["faces"] == list(range(len(wall)))
    assert face.plane.normal.tolist() == [1.0, 0.0, 0.0]
    assert_valid(face)


def test_merge_of_a_tilted_wall_and_a_box() -> None:
    wall = placed(models.wall_with_window(6, 4, (2, 1, 4, 3)), TURN, SHIFT)
    merged = Scene(wall + models.box_triangles((0, 0, 0), (2, 3, 5))).merge_coplanar()
    areas = sorted(round(face.area, 9) for face in merged.faces)
    assert areas == sorted([20.0, 6.0, 6.0, 10.0, 10.0, 15.0, 15.0])
    for face in merged.faces:
        assert_valid(face)
    # the box's faces face outwards: bottom down, top up
    by_area = {round(f.area, 9): f for f in merged.faces if f.plane.normal[2] == 1}
    assert sorted(f.facing for f in merged.faces if f.plane.normal.tolist() == [0, 0, 1]) == [
        -1,
        1,
    ]
    assert by_area


def test_merge_exact_areas_per_plane_on_a_terrain() -> None:
    faces = models.terrain(6, seed=3)
    scene = Scene(faces)
    merged = scene.merge_coplanar()
    # per plane, the exact area of its triangles' shadows on z = 0 (they never overlap)
    shadows: dict[int, Fraction] = {}
    for face in scene.faces:
        a, b, c = (tuple(Fraction(x) for x in row) for row in face.shape.input_layout.coords)
        normal = intersect.cross(
            tuple(q - p for p, q in zip(a, b, strict=True)),
            tuple(q - p for p, q in zip(a, c, strict=True)),
        )
        shadows[face.plane.index] = shadows.get(face.plane.index, Fraction(0)) + abs(
            Fraction(normal[2], 2)
        )
    assert len(merged.faces) == len(shadows) < len(faces)
    for face, plane in zip(merged.faces, scene.planes, strict=True):
        assert face.plane.frame == plane.frame
        # the area on the plane is the shadow's over the cosine of the plane's tilt
        assert face.area == pytest.approx(
            float(shadows[plane.index]) / abs(plane.normal[2]), rel=1e-12
        )
        assert_valid(face)


# ------------------------------------------------------------------------ section


def exact_section(faces: list[dict], plane: intersect.Plane) -> tuple[set, float]:
    """Exact crossing points of every face edge, and the exact total segment length
    (summed per face: its crossing points paired along the line, as in a convex face)."""
    points: set = set()
    total = 0.0
    for face in faces:
        ring = [tuple(Fraction(x) for x in p) for p in face["geometry"]["coordinates"][0]]
        found = []
        for start, end in zip(ring, ring[1:] + ring[:1], strict=True):
            hit = intersect.segment_plane(start, end, plane)
            if hit.kind == "point" and hit.point not in found:
                found.append(hit.point)
        points.update(found)
        if len(found) == 2:
            gap = [a - b for a, b in zip(found[0], found[1], strict=True)]
            total += math.sqrt(sum(x * x for x in gap))
    return points, total


@pytest.mark.parametrize(
    ("normal", "offset"),
    [((0, 0, 1), Fraction(3, 2)), ((1, 2, 3), Fraction(7, 2)), ((1, -1, 4), Fraction(5, 3))],
)
def test_section_of_a_terrain_against_exact_intersections(normal, offset) -> None:
    faces = models.terrain(8, seed=1)
    scene = Scene(faces)
    unit = np.array(normal, dtype=float) / np.linalg.norm(normal)
    point = np.array(normal, dtype=float) * float(offset) / float(np.dot(normal, normal))
    cut = scene.section((point, unit))
    exact, length = exact_section(faces, intersect.Plane(normal, offset))
    got = np.concatenate([line.points for line in cut.polylines])
    exact_array = np.array([[float(x) for x in p] for p in exact])
    # every vertex of the section is an exact crossing (to rounding), and back
    nearest = np.abs(got[:, None, :] - exact_array[None, :, :]).max(axis=2).min(axis=1)
    assert nearest.max() <= 1e-12 * 10
    back = np.abs(exact_array[:, None, :] - got[None, :, :]).max(axis=2).min(axis=1)
    assert back.max() <= 1e-12 * 10
    assert cut.length == pytest.approx(length, rel=1e-12)
    stats = scene.stats
    assert stats.faces_skipped_by_sphere + stats.faces_skipped_by_box > 0
    assert stats.faces_tested + stats.skipped == len(faces)


def test_section_of_a_box_is_a_closed_square_polygon() -> None:
    scene = Scene(models.box_triangles((0, 0, 0), (2, 3, 4)))
    cut = scene.section("z=1")
    assert len(cut.polylines) == 1
    assert cut.polylines[0].closed
    assert cut.length == 10.0
    assert cut.polygons.area == 6.0
    assert checks.problems(cut.polygons) == []
    # the half-open rule: at the top the side faces (below) draw the rim, at the
    # bottom the sides lie above and nothing is drawn; the caps are coplanar
    top, bottom = scene.section("z=4"), scene.section("z=0")
    assert top.length == 10.0
    assert len(top.coplanar) == 2
    assert bottom.length == 0.0
    assert len(bottom.coplanar) == 2


def test_section_of_nested_boxes_has_a_hole() -> None:
    outer = models.box_triangles((0, 0, 0), (10, 10, 4))
    inner = models.box_triangles((3, 3, -1), (6, 7, 5))
    cut = Scene(outer + inner).section(((0, 0, 2), (0, 0, 1)))
    assert sorted(line.closed for line in cut.polylines) == [True, True]
    assert cut.polygons.area == 100.0 - 12.0
    assert [len(poly) for poly in cut.polygons.polygons] == [2]


def test_section_plane_errors() -> None:
    scene = Scene([square(0, 0, 0)])
    with pytest.raises(ValueError, match="cutting plane"):
        scene.section("w=3")
    with pytest.raises(ValueError, match="normal"):
        scene.section(((0, 0, 0), (0, 0, 0)))


# ------------------------------------------------------------------------ picking


def brute_force_pick(scene: Scene, origin, direction):
    """Every face, no skipping: plane crossing and shapely's covers in the plane."""
    best = None
    for face in scene.faces:
        frame = face.plane.frame
        rate = float(frame.normal @ direction)
        if rate == 0:
            continue
        t = -float(frame.distance(origin[None, :])[0]) / rate
        if t < 0:
            continue
        uv = frame.project((origin + t * direction)[None, :])[0]
        region = shapely.MultiPolygon(
            [
                shapely.Polygon(frame.project(p[0]), [frame.project(h) for h in p[1:]])
                for p in face.shape.polygons
            ]
        )
        if region.covers(shapely.Point(uv)) and (best is None or t < best[1]):
            best = (face, t)
    return best


def test_pick_against_brute_force() -> None:
    items = (
        models.buildings(3, 3, seed=2)
        + placed(models.wall_with_window(6, 4, (2, 1, 4, 3)), TURN, SHIFT)
        + models.plates(2)
    )
    scene = Scene(items)
    rng = np.random.default_rng(7)
    low, high = np.array(scene.bounds[:3]), np.array(scene.bounds[3:])
    hits = skipped = 0
    for _ in range(60):
        origin = rng.uniform(low - 5, high + 5)
        target = rng.uniform(low, high)
        direction = target - origin
        hit = scene.pick(origin, direction)
        truth = brute_force_pick(scene, origin, direction)
        skipped += scene.stats.skipped
        if truth is None:
            assert hit is None
            continue
        hits += 1
        assert hit is not None
        assert hit.parameter == pytest.approx(truth[1], rel=1e-9)
        assert hit.distance == pytest.approx(truth[1] * np.linalg.norm(direction), rel=1e-9)
        assert np.allclose(hit.point, origin + truth[1] * direction)
    assert hits > 20
    assert skipped > 0


def test_pick_misses_and_parallel_rays() -> None:
    scene = Scene([square(0, 0, 0)])
    assert scene.pick((1, 1, 1), (0, 0, 1)) is None  # pointing away
    assert scene.pick((1, 1, 1), (1, 0, 0)) is None  # parallel to the face
    assert scene.pick((1, 1, 0), (0, 0, 1)).distance == 0.0  # starting on it
    with pytest.raises(ValueError, match="non-zero"):
        scene.pick((0, 0, 0), (0, 0, 0))
