"""3D scenes: many planar faces on many planes, booleans per plane, sections, picking.

A :class:`Scene` holds faces (planar 3D polygons with holes, each with an id and
properties), grouped by plane with a stated tolerance (:mod:`geom.scene.planes`).
Its operations skip what cannot matter and count it in :attr:`Scene.stats`:

* :meth:`Scene.boolean` runs geom's boolean on each plane both scenes have
  (:mod:`geom.scene.booleans`);
* :meth:`Scene.merge_coplanar` unions each plane's faces;
* :meth:`Scene.section` cuts the faces with a plane (:mod:`geom.scene.section`);
* :meth:`Scene.pick` finds the first face a ray hits (:mod:`geom.scene.picking`);
* :meth:`Scene.project`, :meth:`Scene.visible` and :meth:`Scene.render` show it
  through a :class:`geom.frames.Camera`, hidden parts removed by geom's 2D booleans
  (:mod:`geom.scene.projection`, :mod:`geom.scene.render`).

Modules: ``faces`` (the Face record, reading), ``planes`` (same-plane grouping),
``grouping`` (a scene's construction), ``bounds`` (boxes and spheres that skip),
``booleans``, ``section``, ``picking``, ``projection``, ``render``, ``stats``,
``scene``.

Examples
--------
>>> from geom.scene import Scene
>>> box = [{"type": "Polygon", "coordinates": [[[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]]]},
...        {"type": "Polygon", "coordinates": [[[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]]}]
>>> scene = Scene(box)
>>> [face.facing for face in scene.faces], len(scene.planes)
([-1, 1], 2)
>>> scene.pick((0.5, 0.5, 5), (0, 0, -1)).distance
4.0
"""

from geom.scene.faces import Face, FaceRings, read_faces
from geom.scene.picking import Hit
from geom.scene.planes import ScenePlane
from geom.scene.projection import ProjectedFace
from geom.scene.scene import Scene
from geom.scene.section import Polyline, Section
from geom.scene.stats import SceneStats

__all__ = [
    "Face",
    "FaceRings",
    "Hit",
    "Polyline",
    "ProjectedFace",
    "Scene",
    "ScenePlane",
    "SceneStats",
    "Section",
    "read_faces",
]
