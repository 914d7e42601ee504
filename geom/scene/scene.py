"""The :class:`Scene`: faces on planes, and what can be done with them."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

import geom
from geom.frames import Camera
from geom.plane import DEFAULT_RTOL
from geom.scene.booleans import boolean_faces, merge_faces
from geom.scene.bounds import FaceBounds
from geom.scene.faces import Face, read_faces
from geom.scene.grouping import Grouped, group_faces, renumber
from geom.scene.picking import Hit, pick_face
from geom.scene.planes import ScenePlane
from geom.scene.projection import ProjectedFace, project_faces, visible_faces
from geom.scene.render import write_png, write_svg
from geom.scene.section import Section, cutting_plane, section_faces
from geom.scene.stats import SceneStats

__all__ = ["Scene"]


class Scene:
    """Planar faces in 3D, grouped by plane.

    Parameters
    ----------
    faces : iterable
        3D GeoJSON Polygons, MultiPolygons (one face per polygon), Features and
        FeatureCollections (their ids and properties kept), :class:`geom.Shape`
        objects and :class:`~geom.scene.Face` objects (see
        :func:`geom.scene.faces.read_faces`).
    rtol : float, default 1e-9
        Faces are on the same plane when each vertex is within ``rtol`` times the
        face's own extent of it (see :mod:`geom.scene.planes`).

    Raises
    ------
    GeoJSONError
        An item is not polygonal GeoJSON.
    InvalidGeometryError
        A face is not planar within the tolerance (``context`` names it), or a
        coordinate is not finite.

    Warns
    -----
    DegenerateGeometryWarning
        Faces that span no plane were dropped (their ids are listed).

    Examples
    --------
    >>> from geom.scene import Scene
    >>> def square(z):
    ...     return {"type": "Polygon",
    ...             "coordinates": [[[0, 0, z], [1, 0, z], [1, 1, z], [0, 1, z]]]}
    >>> scene = Scene([square(0), square(0), square(2)])
    >>> len(scene), len(scene.planes), scene.stats.planes
    (3, 2, 2)
    """

    __slots__ = ("_bounds", "_faces", "_planes", "_rtol", "stats")

    def __init__(self, faces: Iterable[Any] = (), *, rtol: float = DEFAULT_RTOL) -> None:
        grouped = group_faces(list(read_faces(faces)), rtol)
        self._set(grouped, rtol, SceneStats("read", len(grouped.faces), len(grouped.planes)))

    def _set(self, grouped: Grouped, rtol: float, stats: SceneStats) -> None:
        self._faces = tuple(grouped.faces)
        self._planes = tuple(grouped.planes)
        self._rtol = rtol
        self._bounds: FaceBounds | None = None
        self.stats = stats

    @classmethod
    def _of(cls, faces: Iterable[Face], rtol: float, stats: SceneStats) -> Scene:
        scene = cls.__new__(cls)
        scene._set(renumber(list(faces)), rtol, stats)
        return scene

    # ------------------------------------------------------------------ contents

    @property
    def faces(self) -> tuple[Face, ...]:
        """The faces, in the order read."""
        return self._faces

    @property
    def planes(self) -> tuple[ScenePlane, ...]:
        """The planes, in the order their first face was read."""
        return self._planes

    @property
    def rtol(self) -> float:
        """The same-plane tolerance."""
        return self._rtol

    def faces_on(self, plane: ScenePlane | int) -> list[Face]:
        """The faces on one plane (a plane of this scene, or its index).

        Examples
        --------
        >>> from geom.scene import Scene
        >>> tri = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0], [0, 1, 0]]]}
        >>> [face.id for face in Scene([tri, tri]).faces_on(0)]
        [0, 1]
        """
        target = self._planes[plane] if isinstance(plane, int) else plane
        return [face for face in self._faces if face.plane is target]

    @property
    def area(self) -> float:
        """The sum of the faces' areas."""
        return float(sum(face.area for face in self._faces))

    @property
    def bounds(self) -> tuple[float, ...]:
        """``(minx, miny, minz, maxx, maxy, maxz)`` of every face (NaN when empty)."""
        if not self._faces:
            return (float("nan"),) * 6
        boxes = np.array([face.bounds for face in self._faces])
        return (*boxes[:, :3].min(axis=0).tolist(), *boxes[:, 3:].max(axis=0).tolist())

    def __len__(self) -> int:
        return len(self._faces)

    def __iter__(self) -> Iterator[Face]:
        return iter(self._faces)

    def __repr__(self) -> str:
        return f"<Scene: {len(self._faces)} faces on {len(self._planes)} planes>"

    def _face_bounds(self) -> FaceBounds:
        if self._bounds is None:
            self._bounds = FaceBounds.of(self._faces)
        return self._bounds

    # ------------------------------------------------------------------ operations

    def boolean(self, op: str, other: Scene | Iterable[Any]) -> Scene:
        """The operation ``op`` on every plane the two scenes share.

        See :mod:`geom.scene.booleans` for what is skipped and why it cannot
        change the answer; ``self.stats`` then counts it.

        Parameters
        ----------
        op : {"union", "intersection", "difference", "xor", "symmetric_difference"}
        other : Scene, or anything :class:`Scene` takes

        Examples
        --------
        >>> from geom.scene import Scene
        >>> def square(x, z):
        ...     return {"type": "Polygon", "coordinates": [
        ...         [[x, 0, z], [x + 2, 0, z], [x + 2, 2, z], [x, 2, z]]]}
        >>> a, b = Scene([square(0, 0), square(0, 5)]), Scene([square(1, 0), square(9, 7)])
        >>> result = a.boolean("difference", b)
        >>> sorted(face.area for face in result.faces), a.stats.planes_skipped
        ([2.0, 4.0], 2)
        """
        name = geom.operation_name(op)
        if not isinstance(other, Scene):
            other = Scene(other, rtol=self._rtol)
        mine = [face.rings() for face in self._faces]
        grouped = group_faces([*mine, *(face.rings() for face in other.faces)], self._rtol)
        split = len(self._faces)
        found = boolean_faces(
            name, grouped.faces[:split], grouped.faces[split:], len(grouped.planes)
        )
        self.stats = found.stats
        return Scene._of(found.faces, self._rtol, SceneStats("read", len(found.faces)))

    def merge_coplanar(self) -> Scene:
        """The union of the faces of each plane (and facing): one valid face each.

        A triangulated mesh's facets become polygons with holes: a building exported
        as triangles becomes its walls and roof. Faces with opposite facings on one
        plane (the two sides of a thin wall) stay apart.

        Examples
        --------
        >>> from geom.scene import Scene
        >>> triangles = [[[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 0, 0], [1, 1, 0], [0, 1, 0]]]
        >>> merged = Scene([{"type": "Polygon", "coordinates": [t]} for t in triangles])
        >>> [(face.area, face.plane.index) for face in merged.merge_coplanar().faces]
        [(1.0, 0)]
        """
        found = merge_faces(self._faces, len(self._planes))
        self.stats = found.stats
        return Scene._of(found.faces, self._rtol, SceneStats("read", len(found.faces)))

    def section(self, plane: Any) -> Section:
        """Where the faces meet a cutting plane, as polylines and polygons.

        Parameters
        ----------
        plane : (point, normal), geom.plane.Frame, or "x=..", "y=..", "z=.."

        Examples
        --------
        >>> from geom.scene import Scene
        >>> ring = [[0, 0, 0], [4, 0, 0], [4, 0, 2], [0, 0, 2]]
        >>> wall = Scene([{"type": "Polygon", "coordinates": [ring]}])
        >>> cut = wall.section(((0, 0, 1), (0, 0, 1)))
        >>> cut.length, len(cut.polylines)
        (4.0, 1)
        """
        found = section_faces(self._faces, self._face_bounds(), cutting_plane(plane))
        self.stats = found.stats
        return found

    def pick(self, origin: ArrayLike, direction: ArrayLike) -> Hit | None:
        """The first face the ray ``origin + t direction`` (``t >= 0``) hits, or None.

        Examples
        --------
        >>> from geom.scene import Scene
        >>> ring = [[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]]
        >>> floor = {"type": "Polygon", "coordinates": [ring]}
        >>> hit = Scene([floor]).pick((1, 1, 3), (0, 0, -1))
        >>> hit.face.id, hit.point.tolist(), hit.distance
        (0, [1.0, 1.0, 0.0], 3.0)
        >>> Scene([floor]).pick((5, 5, 3), (0, 0, -1)) is None
        True
        """
        start = np.asarray(origin, dtype=np.float64).reshape(-1)
        toward = np.asarray(direction, dtype=np.float64).reshape(-1)
        if start.shape != (3,) or toward.shape != (3,):
            raise ValueError("origin and direction must be 3D points")
        if not (np.isfinite(start).all() and np.isfinite(toward).all()) or not toward.any():
            raise ValueError("origin and direction must be finite, direction non-zero")
        hit, stats = pick_face(self._faces, self._face_bounds(), start, toward)
        self.stats = stats
        return hit

    def project(self, camera: Camera) -> list[ProjectedFace]:
        """Every face's polygon on the camera's screen (2D, valid), hidden parts kept.

        Parts nearer than the screen are cut away; faces seen edge-on are left out
        (see :mod:`geom.scene.projection`).

        Examples
        --------
        >>> from geom.scene import Scene
        >>> from geom.frames import Camera
        >>> wall = {"type": "Polygon", "coordinates": [[[0, 0, 0], [4, 0, 0], [4, 0, 4]]]}
        >>> camera = Camera.looking_at((2, -8, 2), (2, 0, 2), distance=4)
        >>> [(seen.polygon.area, seen.facing_camera) for seen in Scene([wall]).project(camera)]
        [(2.0, True)]
        """
        seen, stats = project_faces(self._faces, camera)
        self.stats = stats
        return seen

    def visible(self, camera: Camera) -> list[ProjectedFace]:
        """The visible part of each face on the camera's screen, nearest first: each
        face minus the faces in front of it, by geom's own 2D booleans.

        Examples
        --------
        >>> from geom.scene import Scene
        >>> from geom.frames import Camera
        >>> def square(z):
        ...     ring = [[-1, -1, z], [1, -1, z], [1, 1, z], [-1, 1, z]]
        ...     return {"type": "Polygon", "coordinates": [ring]}
        >>> camera = Camera.looking_at((0, 0, 10), (0, 0, 0), up=(0, 1, 0), distance=5)
        >>> [(s.face.id, s.polygon.area) for s in Scene([square(0), square(5)]).visible(camera)]
        [(1, 4.0)]
        """
        seen, stats = project_faces(self._faces, camera)
        stats.operation = "render"
        found = visible_faces(seen, camera, stats)
        self.stats = stats
        return found

    def render(self, camera: Camera, path: str | Path, *, width: int = 800) -> None:
        """Draw what ``camera`` sees to ``path`` (``.svg``, or ``.png`` with matplotlib),
        hidden parts removed (:meth:`visible`).

        Examples
        --------
        >>> import os, tempfile
        >>> from geom.scene import Scene
        >>> from geom.frames import Camera
        >>> ring = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
        >>> target = os.path.join(tempfile.mkdtemp(), "view.svg")
        >>> Scene([{"type": "Polygon", "coordinates": [ring]}]).render(
        ...     Camera.looking_at((0, 0, 4), (0, 0, 0), up=(0, 1, 0)), target)
        >>> Path(target).read_text().count("<path")
        1
        """
        suffix = Path(path).suffix.lower()
        if suffix not in (".svg", ".png"):
            raise ValueError(f"render writes .svg or .png, got {str(path)!r}")
        found = self.visible(camera)
        if suffix == ".svg":
            write_svg(found, camera, path, width=width)
        else:
            write_png(found, camera, path, width=width)

    # ------------------------------------------------------------------ output

    def to_geojson(self, precision: int | None = None) -> dict[str, Any]:
        """A FeatureCollection of the faces (:meth:`Face.to_feature`).

        Examples
        --------
        >>> from geom.scene import Scene
        >>> tri = {"type": "Polygon", "coordinates": [[[0, 0, 0], [1, 0, 0], [0, 1, 0]]]}
        >>> Scene([tri]).to_geojson()["features"][0]["properties"]["plane"]["normal"]
        [0.0, 0.0, 1.0]
        """
        return {
            "type": "FeatureCollection",
            "features": [face.to_feature(precision) for face in self._faces],
        }
