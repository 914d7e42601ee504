"""Booleans of scenes, plane by plane, and the merge of each plane's faces.

On every plane the operation is ``op(union of a's faces, union of b's faces)``, and
what cannot change the answer is skipped:

* a plane only one operand has is not computed: its faces pass through (``a``'s
  for union, difference and xor, ``b``'s for union and xor) or are dropped;
* on a common plane, faces are put into *components*, linked by pairs of faces of
  different operands whose boxes meet. Faces of different components are disjoint,
  so ``op`` distributes over the components: each component with faces of both
  operands is one kernel call, a component of one operand passes through or is
  dropped as a plane of one operand would be.

So every face of the result is valid (a kernel result, or a face as given), and
faces of one operand that overlap each other without meeting the other operand are
kept as they were (:meth:`geom.scene.Scene.merge_coplanar` unions them).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

import geom
from geom.core import Shape
from geom.index import BoxIndex
from geom.scene.faces import Face
from geom.scene.planes import ScenePlane
from geom.scene.rings import offsets
from geom.scene.stats import SceneStats

__all__ = ["PlaneResult", "boolean_faces", "joined", "merge_faces"]

_KEEPS_A_ALONE = frozenset({"union", "difference", "xor"})
_KEEPS_B_ALONE = frozenset({"union", "xor"})


@dataclass(frozen=True, slots=True)
class PlaneResult:
    """The faces of a boolean's answer and what computing them skipped."""

    faces: list[Face]
    stats: SceneStats


def joined(faces: Sequence[Face], plane: ScenePlane) -> Shape:
    """One Shape of the faces' rings as given (its polygons unioned), on ``plane``.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> square = [[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]]
    >>> moved = [[1, 1, 0], [3, 1, 0], [3, 3, 0], [1, 3, 0]]
    >>> scene = Scene([{"type": "Polygon", "coordinates": [r]} for r in (square, moved)])
    >>> joined(scene.faces, scene.planes[0]).area
    7.0
    """
    layouts = [face.shape.input_layout for face in faces]
    coords = np.concatenate([layout.coords for layout in layouts])
    rings = offsets(np.concatenate([np.diff(layout.ring_offsets) for layout in layouts]))
    polygons = offsets(np.concatenate([np.diff(layout.polygon_offsets) for layout in layouts]))
    return Shape(coords, rings, polygons, frame=plane.frame)


def boolean_faces(op: str, a: Sequence[Face], b: Sequence[Face], planes: int) -> PlaneResult:
    """``op`` of two scenes' faces (grouped on shared planes), plane by plane.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0, 1], [2, 0, 1], [2, 2, 1], [0, 2, 1]]]}
    >>> wall = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]]]}
    >>> scene = Scene([square, wall])
    >>> found = boolean_faces("intersection", scene.faces[:1], scene.faces, len(scene.planes))
    >>> [face.area for face in found.faces], found.stats.planes_skipped
    ([4.0], 1)
    """
    stats = SceneStats("boolean", faces=len(a) + len(b), planes=planes)
    on_a: dict[int, list[Face]] = defaultdict(list)
    on_b: dict[int, list[Face]] = defaultdict(list)
    for face in a:
        on_a[id(face.plane)].append(face)
    for face in b:
        on_b[id(face.plane)].append(face)
    out: list[Face] = []
    seen: set[int] = set()
    for face in [*a, *b]:
        key = id(face.plane)
        if key in seen:
            continue
        seen.add(key)
        faces_a, faces_b = on_a.get(key, []), on_b.get(key, [])
        if not faces_a or not faces_b:
            stats.planes_skipped += 1
            out.extend(_alone(op, faces_a, faces_b))
            continue
        stats.planes_computed += 1
        out.extend(_on_plane(op, face.plane, faces_a, faces_b, stats))
    return PlaneResult(out, stats)


def _alone(op: str, faces_a: Sequence[Face], faces_b: Sequence[Face]) -> list[Face]:
    kept: list[Face] = []
    if op in _KEEPS_A_ALONE:
        kept.extend(faces_a)
    if op in _KEEPS_B_ALONE:
        kept.extend(faces_b)
    return kept


def _on_plane(
    op: str,
    plane: ScenePlane,
    faces_a: Sequence[Face],
    faces_b: Sequence[Face],
    stats: SceneStats,
) -> list[Face]:
    boxes_b = np.array([face.bounds for face in faces_b])
    index = BoxIndex(boxes_b)
    # components: union-find over a's faces and b's faces (b offset by len(a))
    parent = list(range(len(faces_a) + len(faces_b)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    tested = 0
    for i, face in enumerate(faces_a):
        met = index.query(face.bounds)
        tested += len(met)
        for j in met.tolist():
            parent[root(i)] = root(len(faces_a) + j)
    stats.pairs_tested += tested
    stats.pairs_skipped += len(faces_a) * len(faces_b) - tested
    groups: dict[int, tuple[list[Face], list[Face]]] = {}
    for i in range(len(parent)):
        group = groups.setdefault(root(i), ([], []))
        if i < len(faces_a):
            group[0].append(faces_a[i])
        else:
            group[1].append(faces_b[i - len(faces_a)])
    out: list[Face] = []
    for members_a, members_b in groups.values():
        if not members_a or not members_b:
            out.extend(_alone(op, members_a, members_b))
            continue
        stats.kernel_calls += 1
        result = geom.boolean(op, joined(members_a, plane), joined(members_b, plane))
        if result.is_empty:
            continue
        properties: dict[str, Any] = {
            "a": [face.id for face in members_a],
            "b": [face.id for face in members_b],
        }
        first = members_a[0]
        out.append(Face(f"{op}.{first.id}", result, plane, first.facing, properties))
    return out


def merge_faces(faces: Sequence[Face], planes: int) -> PlaneResult:
    """The union of the faces of each plane and facing: one face each.

    A merged face's properties are those its faces agree on, and ``faces``, the
    list of their ids; its id is ``"<plane>+"`` or ``"<plane>-"`` by facing.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> left = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0], [1, 1, 0]]]}
    >>> right = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 1, 0], [0, 1, 0]]]}
    >>> merged = merge_faces(Scene([left, right]).faces, 1)
    >>> [(face.id, face.area, face.shape.vertex_count) for face in merged.faces]
    [('0+', 1.0, 4)]
    """
    stats = SceneStats("merge", faces=len(faces), planes=planes)
    groups: dict[tuple[int, int], list[Face]] = {}
    for face in faces:
        groups.setdefault((id(face.plane), face.facing), []).append(face)
    out: list[Face] = []
    for members in groups.values():
        first = members[0]
        plane = first.plane
        stats.kernel_calls += 1
        merged = geom.union_all([joined(members, plane)])
        if merged.is_empty:
            continue
        properties = _common(members)
        properties["faces"] = [face.id for face in members]
        sign = "+" if first.facing == 1 else "-"
        out.append(Face(f"{plane.index}{sign}", merged, plane, first.facing, properties))
    stats.planes_computed = len({id(face.plane) for face in faces})
    return PlaneResult(out, stats)


def _common(faces: Sequence[Face]) -> dict[str, Any]:
    """The properties every face has with the same value."""
    first = dict(faces[0].properties)
    for face in faces[1:]:
        first = {k: v for k, v in first.items() if k in face.properties and face.properties[k] == v}
    return first
