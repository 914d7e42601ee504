"""Scene files: Wavefront OBJ and PLY meshes in, OBJ out, and 3D GeoJSON both ways.

The mesh readers are small parsers of our own rather than trimesh: a scene needs
only the faces as polygons, which both formats state plainly, and a reader of our
own keeps every polygon as given (trimesh triangulates on load and merges
vertices), reports a bad line by its number, and adds no dependency.

OBJ (the full face syntax): ``v x y z [w]`` vertices; ``f`` faces of any number of
vertices given as ``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn``, with negative indices
counting back from the latest vertex; ``o``, ``g`` and ``usemtl`` become the faces'
``object``, ``group`` and ``material`` properties; a trailing backslash continues a
line; comments and all other statements (``vt``, ``vn``, ``l``, ``s``, ``mtllib``,
...) are skipped.

PLY: ``ascii``, ``binary_little_endian`` and ``binary_big_endian``; any elements and
properties (those other than the vertices' ``x, y, z`` and the faces'
``vertex_indices`` / ``vertex_index`` list are read past).

OBJ has no holes, so :func:`write_obj` cuts every polygon with holes into pieces
without any, with geom's own booleans: the polygon is split by a line across one of
its holes (which then opens onto the cut), and so on until no piece has a hole; the
pieces share the cut edges, and :meth:`geom.scene.Scene.merge_coplanar` joins them
again.
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np
import orjson
from numpy.typing import NDArray

import geom
from geom.core import Shape
from geom.scene.rings import ring_shape

__all__ = [
    "obj_text",
    "read_obj",
    "read_ply",
    "read_scene_file",
    "scene_bytes",
    "scene_items",
    "write_obj",
    "write_scene_file",
]

Feature = dict[str, Any]


def _feature(ring: NDArray[np.float64], properties: dict[str, Any]) -> Feature:
    return {
        "type": "Feature",
        "properties": properties,
        "geometry": {"type": "Polygon", "coordinates": [ring.tolist()]},
    }


def _logical_lines(text: str) -> Iterator[tuple[int, str]]:
    """Lines with backslash continuations joined, numbered from 1."""
    pending = ""
    first = 0
    for number, line in enumerate(text.splitlines(), start=1):
        if not pending:
            first = number
        stripped = line.rstrip()
        if stripped.endswith("\\"):
            pending += stripped[:-1] + " "
            continue
        yield first, pending + line
        pending = ""
    if pending:
        yield first, pending


def read_obj(text: str) -> list[Feature]:
    """The faces of a Wavefront OBJ text, as GeoJSON Polygon Z Features.

    Raises ``ValueError`` naming the line of a malformed vertex or face.

    Examples
    --------
    >>> obj = "v 0 0 0\\nv 1 0 0\\nv 1 1 0\\nv 0 1 0\\ng floor\\nf 1/1/1 2/2/1 3//1 -1\\n"
    >>> [f["properties"] for f in read_obj(obj)]
    [{'group': 'floor'}]
    >>> read_obj(obj)[0]["geometry"]["coordinates"][0][3]
    [0.0, 1.0, 0.0]
    >>> read_obj("v 0 0 0\\nf 1 2 3\\n")
    Traceback (most recent call last):
    ...
    ValueError: OBJ line 2: vertex index 2 is out of range (1 vertices so far)
    """
    vertices: list[tuple[float, float, float]] = []
    state: dict[str, Any] = {}
    faces: list[Feature] = []
    for number, line in _logical_lines(text):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        keyword, args = words[0], words[1:]
        if keyword == "v":
            if len(args) < 3:
                raise ValueError(f"OBJ line {number}: a vertex needs x y z, got {line.strip()!r}")
            try:
                x, y, z = (float(a) for a in args[:3])
            except ValueError:
                raise ValueError(f"OBJ line {number}: not a number in {line.strip()!r}") from None
            vertices.append((x, y, z))
        elif keyword == "f":
            if len(args) < 3:
                raise ValueError(f"OBJ line {number}: a face needs at least 3 vertices")
            ring = []
            for ref in args:
                try:
                    index = int(ref.split("/", 1)[0])
                except ValueError:
                    raise ValueError(f"OBJ line {number}: bad vertex reference {ref!r}") from None
                position = index - 1 if index > 0 else len(vertices) + index
                if index == 0 or not 0 <= position < len(vertices):
                    raise ValueError(
                        f"OBJ line {number}: vertex index {index} is out of range "
                        f"({len(vertices)} vertices so far)"
                    )
                ring.append(vertices[position])
            faces.append(_feature(np.array(ring, dtype=np.float64), dict(state)))
        elif keyword in ("o", "g", "usemtl"):
            name = {"o": "object", "g": "group", "usemtl": "material"}[keyword]
            if args:
                state[name] = " ".join(args)
            else:
                state.pop(name, None)
    return faces


_PLY_TYPES = {
    "char": "b", "int8": "b", "uchar": "B", "uint8": "B",
    "short": "h", "int16": "h", "ushort": "H", "uint16": "H",
    "int": "i", "int32": "i", "uint": "I", "uint32": "I",
    "float": "f", "float32": "f", "double": "d", "float64": "d",
}  # fmt: skip


def read_ply(data: bytes) -> list[Feature]:
    """The faces of a PLY file (ASCII or binary), as GeoJSON Polygon Z Features.

    Examples
    --------
    >>> ply = b'''ply
    ... format ascii 1.0
    ... element vertex 3
    ... property float x
    ... property float y
    ... property float z
    ... element face 1
    ... property list uchar int vertex_indices
    ... end_header
    ... 0 0 0
    ... 1 0 0
    ... 0 1 0
    ... 3 0 1 2
    ... '''
    >>> read_ply(ply)[0]["geometry"]["coordinates"]
    [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]
    """
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ValueError("not a PLY file: it must start with 'ply' and have 'end_header'")
    body_start = data.index(b"\n", end) + 1
    header = data[:end].decode("ascii", errors="replace").splitlines()
    layout = "ascii"
    elements: list[tuple[str, int, list[tuple[str, ...]]]] = []
    for line in header[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format":
            layout = words[1]
        elif words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property" and elements:
            elements[-1][2].append(tuple(words[1:]))
    if layout not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise ValueError(f"PLY format {layout!r} is not ascii or binary")
    reader = _PlyReader(data[body_start:], layout)
    vertices = np.zeros((0, 3))
    faces: list[Feature] = []
    for name, count, properties in elements:
        rows = [reader.row(properties) for _ in range(count)]
        names = [p[-1] for p in properties]
        if name == "vertex":
            columns = [names.index(axis) for axis in ("x", "y", "z")]
            vertices = np.array([[row[c] for c in columns] for row in rows], dtype=np.float64)
            vertices = vertices.reshape(-1, 3)
        elif name == "face":
            key = "vertex_indices" if "vertex_indices" in names else "vertex_index"
            column = names.index(key)
            for k, row in enumerate(rows):
                indices = np.asarray(row[column], dtype=np.int64)
                if len(indices) < 3 or indices.min() < 0 or indices.max() >= len(vertices):
                    raise ValueError(f"PLY face {k}: bad vertex indices {indices.tolist()}")
                faces.append(_feature(vertices[indices], {}))
    return faces


class _PlyReader:
    """Reads rows of properties from a PLY body, text or binary."""

    def __init__(self, body: bytes, layout: str) -> None:
        self._layout = layout
        self._body = body
        self._at = 0
        self._order = ">" if layout == "binary_big_endian" else "<"
        self._words: Iterator[bytes] = iter(body.split()) if layout == "ascii" else iter(())

    def _scalar(self, kind: str) -> Any:
        code = _PLY_TYPES.get(kind)
        if code is None:
            raise ValueError(f"PLY property type {kind!r} is unknown")
        if self._layout == "ascii":
            word = next(self._words, None)
            if word is None:
                raise ValueError("PLY body ends before its elements do")
            return float(word) if code in "fd" else int(word)
        size = struct.calcsize(code)
        if self._at + size > len(self._body):
            raise ValueError("PLY body ends before its elements do")
        (value,) = struct.unpack_from(self._order + code, self._body, self._at)
        self._at += size
        return value

    def row(self, properties: list[tuple[str, ...]]) -> list[Any]:
        out: list[Any] = []
        for prop in properties:
            if prop[0] == "list":
                count = int(self._scalar(prop[1]))
                out.append([self._scalar(prop[2]) for _ in range(count)])
            else:
                out.append(self._scalar(prop[0]))
        return out


def read_scene_file(path: str | Path | IO[bytes]) -> list[Feature]:
    """The faces of a ``.obj``, ``.ply``, ``.geojson`` or ``.json`` file (by suffix), as
    items :class:`geom.scene.Scene` takes.

    Examples
    --------
    >>> import os, tempfile
    >>> target = os.path.join(tempfile.mkdtemp(), "tri.obj")
    >>> _ = Path(target).write_text("v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 3\\n")
    >>> len(read_scene_file(target))
    1
    """
    name = str(getattr(path, "name", path))
    data = Path(path).read_bytes() if isinstance(path, str | Path) else path.read()
    return scene_items(data, name)


def scene_items(data: bytes, name: str) -> list[Feature]:
    """The faces in the bytes of a scene file called ``name`` (its suffix says the format;
    no suffix, or ``-``, is GeoJSON).

    Examples
    --------
    >>> len(scene_items(b"v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 3\\n", "tri.obj"))
    1
    """
    suffix = Path(name).suffix.lower()
    if suffix == ".obj":
        return read_obj(data.decode("utf-8", errors="replace"))
    if suffix == ".ply":
        return read_ply(data)
    if suffix in (".geojson", ".json", ""):
        loaded = orjson.loads(data)
        return list(loaded) if isinstance(loaded, list) else [loaded]
    raise ValueError(f"scene files are .obj, .ply, .geojson or .json, got {name!r}")


def _without_holes(polygon: Shape) -> list[Shape]:
    """A 2D valid polygon set cut into pieces that have no holes (see the module docs)."""
    done: list[Shape] = []
    pending = [polygon]
    while pending:
        shape = pending.pop()
        for rings in shape.polygons:
            if len(rings) == 1:
                done.append(ring_shape(rings))
                continue
            hole = rings[1]
            cut = float((hole[:, 0].min() + hole[:, 0].max()) / 2)
            x0, y0, x1, y1 = (float(v) for v in _bounds(rings[0]))
            pad = max(x1 - x0, y1 - y0) + 1.0
            piece = ring_shape(rings)
            for low, high in ((x0 - pad, cut), (cut, x1 + pad)):
                half = ring_shape([np.array([[low, y0 - pad], [high, y0 - pad], [high, y1 + pad],
                                          [low, y1 + pad]])])  # fmt: skip
                part = geom.intersection(piece, half)
                if not part.is_empty:
                    pending.append(part)
    return done


def _bounds(ring: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.concatenate([ring.min(axis=0), ring.max(axis=0)])


def write_obj(scene: Any, path: str | Path) -> None:
    """Write :func:`obj_text` of a scene to ``path``.

    Examples
    --------
    >>> import os, tempfile
    >>> from geom.scene import Scene
    >>> outer = [[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 4, 0]]
    >>> hole = [[1, 1, 0], [1, 3, 0], [3, 3, 0], [3, 1, 0]]
    >>> target = os.path.join(tempfile.mkdtemp(), "frame.obj")
    >>> write_obj(Scene([{"type": "Polygon", "coordinates": [outer, hole]}]), target)
    >>> again = Scene(read_obj(Path(target).read_text()))
    >>> len(again), again.merge_coplanar().faces[0].area
    (2, 12.0)
    """
    Path(path).write_text(obj_text(scene), encoding="utf-8")


def obj_text(scene: Any) -> str:
    """A scene's faces as OBJ polygons (holes cut open, see the module docs), vertices
    shared where equal; each face is a group named by its id.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> print(obj_text(Scene([{"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0],
    ...                                                             [0, 1, 0]]]}])), end="")
    # written by geom.scene
    v 0.0 0.0 0.0
    v 1.0 0.0 0.0
    v 0.0 1.0 0.0
    g 0
    f 1 2 3
    """
    index: dict[tuple[float, float, float], int] = {}
    vertex_lines: list[str] = []
    face_lines: list[str] = []
    for face in scene.faces:
        frame = face.plane.frame
        shape = face.shape
        plane = shape.plane_coordinates
        flat = Shape(plane, shape.ring_offsets, shape.polygon_offsets)
        face_lines.append(f"g {face.id}")
        for piece in _without_holes(flat):
            ring = frame.lift(piece.polygons[0][0])
            if face.facing == -1:
                ring = ring[::-1]
            refs = []
            for point in ring.tolist():
                key = (point[0], point[1], point[2])
                if key not in index:
                    index[key] = len(index) + 1
                    vertex_lines.append(f"v {key[0]!r} {key[1]!r} {key[2]!r}")
                refs.append(str(index[key]))
            face_lines.append("f " + " ".join(refs))
    return "# written by geom.scene\n" + "\n".join(vertex_lines + face_lines) + "\n"


def write_scene_file(scene: Any, path: str | Path) -> None:
    """Write a scene as ``.obj`` or as GeoJSON (``.geojson``, ``.json``), by suffix.

    Examples
    --------
    >>> import os, tempfile
    >>> from geom.scene import Scene
    >>> target = os.path.join(tempfile.mkdtemp(), "tri.geojson")
    >>> write_scene_file(Scene([{"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0],
    ...                                                              [0, 1, 0]]]}]), target)
    >>> len(read_scene_file(target)[0]["features"])
    1
    """
    Path(path).write_bytes(scene_bytes(scene, str(path)))


def scene_bytes(scene: Any, name: str) -> bytes:
    """A scene as the bytes of a file called ``name``: OBJ for ``.obj``, else GeoJSON
    (``.geojson``, ``.json``, or ``-`` for standard output).

    Examples
    --------
    >>> from geom.scene import Scene
    >>> scene_bytes(Scene([]), "-")
    b'{"type":"FeatureCollection","features":[]}'
    """
    suffix = Path(name).suffix.lower()
    if suffix == ".obj":
        return obj_text(scene).encode("utf-8")
    if suffix in (".geojson", ".json") or name == "-":
        return orjson.dumps(scene.to_geojson())
    raise ValueError(f"scenes are written as .obj, .geojson or .json, got {name!r}")
