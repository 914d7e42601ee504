"""Scene files: OBJ (the full face syntax) and PLY (ascii and both binaries) read to
the faces they state, OBJ written with holes cut open and read back to the same
areas, GeoJSON both ways; bad files rejected with the line or face named."""

from __future__ import annotations

import struct

import pytest

from benchmarks import checks
from benchmarks import scenes_models as models
from geom.scene import Scene
from geom.scene.meshes import (
    obj_text,
    read_obj,
    read_ply,
    read_scene_file,
    scene_bytes,
    scene_items,
    write_scene_file,
)

CUBE_OBJ = """# a unit cube, quads, every face syntax
mtllib cube.mtl
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1 1.0
v 1 0 1
v 1 1 1
v 0 1 1
vt 0 0
vn 0 0 1
g bottom
usemtl grey
f 1 4 3 2
g top
f 5/1 6/1 7/1 8/1
g sides
f 1//1 2//1 6//1 5//1
f 2/1/1 3/1/1 \\
  7/1/1 6/1/1
f -5 -1 -2 -6
s off
l 1 2
f 4 1 5 8
"""


def test_obj_faces_groups_and_syntax() -> None:
    faces = read_obj(CUBE_OBJ)
    assert len(faces) == 6
    groups = [f["properties"].get("group") for f in faces]
    assert groups == ["bottom", "top", "sides", "sides", "sides", "sides"]
    assert faces[0]["properties"] == {"object": "cube", "group": "bottom", "material": "grey"}
    # the negative references count back from the latest vertex
    assert faces[4]["geometry"]["coordinates"][0] == [
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 1.0],
        [1.0, 1.0, 1.0],
        [1.0, 1.0, 0.0],
    ]
    scene = Scene(faces)
    assert len(scene.planes) == 6
    assert scene.area == 6.0
    # every face points out of the cube
    center = [0.5, 0.5, 0.5]
    for face in scene.faces:
        ring = face.shape.input_layout.coords
        assert (ring[0] - center) @ face.normal > 0


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("v 0 0\n", "line 1: a vertex needs x y z"),
        ("v 0 0 x\n", "line 1: not a number"),
        ("v 0 0 0\nv 1 0 0\nf 1 2\n", "line 3: a face needs at least 3"),
        ("v 0 0 0\nf 1 0 1\n", "vertex index 0 is out of range"),
        ("v 0 0 0\nf 1 1 a/2\n", "bad vertex reference 'a/2'"),
        ("v 0 0 0\nf -2 1 1\n", "vertex index -2 is out of range"),
    ],
)
def test_bad_obj_names_the_line(text: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        read_obj(text)


def _ply_header(layout: str, extra: str = "") -> bytes:
    return (
        "ply\n"
        f"format {layout} 1.0\n"
        "comment made by hand\n"
        "element vertex 4\n"
        "property double x\nproperty double y\nproperty double z\nproperty uchar red\n"
        f"{extra}"
        "element face 2\n"
        "property list uchar int vertex_indices\n"
        "property float quality\n"
        "end_header\n"
    ).encode()


VERTICES = [(0.0, 0.0, 2.0), (3.0, 0.0, 2.0), (3.0, 3.0, 2.0), (0.0, 3.0, 2.0)]
FACES = [(0, 1, 2), (0, 2, 3)]


@pytest.mark.parametrize("layout", ["ascii", "binary_little_endian", "binary_big_endian"])
def test_ply_layouts(layout: str) -> None:
    if layout == "ascii":
        body = "".join(f"{x} {y} {z} 255\n" for x, y, z in VERTICES)
        body += "".join(f"3 {a} {b} {c} 0.5\n" for a, b, c in FACES)
        data = _ply_header(layout) + body.encode()
    else:
        order = "<" if layout == "binary_little_endian" else ">"
        data = _ply_header(layout)
        for vertex in VERTICES:
            data += struct.pack(order + "dddB", *vertex, 255)
        for face in FACES:
            data += struct.pack(order + "B3if", 3, *face, 0.5)
    faces = read_ply(data)
    assert [f["geometry"]["coordinates"][0] for f in faces] == [
        [list(VERTICES[i]) for i in face] for face in FACES
    ]
    merged = Scene(faces).merge_coplanar()
    assert [f.area for f in merged.faces] == [9.0]


def test_bad_ply() -> None:
    with pytest.raises(ValueError, match="not a PLY file"):
        read_ply(b"obj\n")
    data = _ply_header("ascii") + b"0 0 0 1\n"
    with pytest.raises(ValueError, match="ends before"):
        read_ply(data)
    body = "".join(f"{x} {y} {z} 255\n" for x, y, z in VERTICES) + "3 0 1 9 0.5\n3 0 1 2 0\n"
    with pytest.raises(ValueError, match=r"PLY face 0: bad vertex indices \[0, 1, 9\]"):
        read_ply(_ply_header("ascii") + body.encode())


def test_obj_round_trip_cuts_holes_open_and_keeps_areas(tmp_path) -> None:
    plates = Scene(models.plates(2, holes=3, seed=1))
    target = tmp_path / "plates.obj"
    write_scene_file(plates, target)
    text = target.read_text()
    assert text.count("\ng ") == len(plates)
    again = Scene(read_scene_file(target))
    assert len(again) > len(plates)  # the capped faces were cut into pieces
    for face in again.faces:
        assert len(face.shape.input_layout.ring_offsets) == 2  # one ring: no holes in OBJ
    merged = again.merge_coplanar()
    assert sorted(f.area for f in merged.faces) == pytest.approx(
        sorted(f.area for f in plates.merge_coplanar().faces), rel=1e-12
    )
    assert len(merged.planes) == len(plates.planes)
    for face in merged.faces:
        assert checks.problems(face.shape) == []


def test_geojson_round_trip(tmp_path) -> None:
    scene = Scene(models.box_quads((0, 0, 0), (2, 3, 4), {"name": "box"}))
    target = tmp_path / "box.geojson"
    write_scene_file(scene, target)
    again = Scene(read_scene_file(target))
    assert [f.id for f in again.faces] == [f.id for f in scene.faces]
    assert [f.properties["name"] for f in again.faces] == ["box"] * 6
    assert [f.facing for f in again.faces] == [f.facing for f in scene.faces]
    assert again.area == scene.area == 2 * (6 + 8 + 12)


def test_formats_by_suffix() -> None:
    assert len(scene_items(obj_text(Scene(models.box_triangles((0, 0, 0), (1, 1, 1)))).encode(),
                           "x.obj")) == 12  # fmt: skip
    assert scene_bytes(Scene([]), "out.json") == b'{"type":"FeatureCollection","features":[]}'
    with pytest.raises(ValueError, match=r"\.obj, \.ply"):
        scene_items(b"", "model.stl")
    with pytest.raises(ValueError, match="written as"):
        scene_bytes(Scene([]), "out.stl")
