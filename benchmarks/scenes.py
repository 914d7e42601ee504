"""Scene benchmark: generated buildings, terrains and CAD-like plates of 10^3 to 10^5
faces, timed against a naive all-pairs loop (what skipping saves), manifold3d's
CrossSection per plane (the per-plane booleans), and trimesh (sections and picking).

    python -m benchmarks.scenes                 # 10^3 and 10^4 faces
    python -m benchmarks.scenes --large         # and 10^5
    python -m benchmarks.scenes --renders docs/img   # the pictures of docs/scenes.md

Every timing is the best of ``--repeat`` runs; each row also says whether the
answers agree (areas to 1e-9, section lengths to 1e-9, pick distances to 1e-9).
Needs the bench extra (manifold3d, trimesh, rtree).
"""

from __future__ import annotations

import argparse
import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import geom
from benchmarks import cross_sections
from benchmarks import scenes_models as models
from geom.frames import Camera
from geom.scene import Scene

__all__ = ["Row", "main", "measure"]


@dataclass
class Row:
    """One scene's timings (seconds) and agreement."""

    scene: str
    faces: int
    planes: int
    build: float
    merge: float
    boolean: float
    skipped: str
    naive: float | None
    manifold: float | None
    boolean_agrees: bool | None
    section: float
    trimesh_section: float | None
    section_agrees: bool | None
    pick: float
    trimesh_pick: float | None
    pick_agrees: bool | None


def best(function: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    """The least wall time of ``repeat`` calls, and the last answer."""
    times = []
    answer = None
    for _ in range(repeat):
        start = time.perf_counter()
        answer = function()
        times.append(time.perf_counter() - start)
    return min(times), answer


def shifted(items: list[dict], dx: float, dy: float) -> list[dict]:
    """The faces moved in x and y (planes z = c stay common, walls mostly do not)."""
    out = []
    for item in items:
        geometry = item["geometry"]
        rings = [[[x + dx, y + dy, z] for x, y, z in ring] for ring in geometry["coordinates"]]
        out.append({**item, "geometry": {"type": "Polygon", "coordinates": rings}})
    return out


def naive_intersection_area(a: Scene, b: Scene) -> float:
    """Every pair of faces: same plane (normals and offsets within 1e-9), then the
    kernel, with no box or plane skipping."""
    total = 0.0
    for fa in a.faces:
        na, da = fa.plane.normal, fa.plane.offset
        for fb in b.faces:
            nb = fb.plane.normal
            if abs(abs(float(na @ nb)) - 1) > 1e-12:
                continue
            db = fb.plane.offset * float(na @ nb)
            if abs(da - db) > 1e-9 * max(1.0, abs(da)):
                continue
            shape = geom.Shape(
                fb.shape.input_layout.coords,
                fb.shape.input_layout.ring_offsets,
                fb.shape.input_layout.polygon_offsets,
                frame=fa.plane.frame,
            )
            total += geom.intersection(fa.shape, shape).area
    return total


def manifold_intersection_area(a: Scene, b: Scene) -> float:
    """manifold3d's CrossSection per common plane: the union of each operand's faces in
    the plane's frame, then their intersection."""
    joint = Scene([*a.faces, *b.faces])
    split = len(a)
    total = 0.0
    for plane in joint.planes:
        sides: list[list[Any]] = [[], []]
        for k, face in enumerate(joint.faces):
            if face.plane is plane:
                layout = face.shape.input_layout
                step = face.facing  # shells counter-clockwise in the plane's frame
                rings = [
                    plane.frame.project(layout.coords[s:e])[::step].tolist()
                    for s, e in zip(layout.ring_offsets[:-1], layout.ring_offsets[1:], strict=True)
                ]
                sides[k >= split].append(rings)
        if not sides[0] or not sides[1]:
            continue
        unions = [
            cross_sections.cross_section([np.array(r) for poly in side for r in poly], "positive")
            for side in sides
        ]
        total += cross_sections.boolean("intersection", unions[0], unions[1]).area()
    return total


def _triangles(items: list[dict]) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and triangles of faces that are triangles or convex quads."""
    points: list[list[float]] = []
    triangles: list[list[int]] = []
    for item in items:
        ring = item["geometry"]["coordinates"][0]
        start = len(points)
        points.extend(ring)
        triangles.extend([start, start + i, start + i + 1] for i in range(1, len(ring) - 1))
    return np.array(points, dtype=float), np.array(triangles, dtype=np.int64)


def measure(name: str, items: list[dict], repeat: int, naive_limit: int) -> Row:
    """Every timing of one scene."""
    build, scene = best(lambda: Scene(items), repeat)
    merge, _ = best(scene.merge_coplanar, repeat)
    other = Scene(shifted(items, 3, 3))
    boolean, result = best(lambda: scene.boolean("intersection", other), repeat)
    stats = scene.stats
    skipped = (
        f"{stats.planes_skipped} planes, {stats.pairs_skipped:,} of "
        f"{stats.pairs_skipped + stats.pairs_tested:,} pairs"
    )
    area = result.area
    naive = manifold = None
    agrees = None
    if len(scene) <= naive_limit:
        naive, naive_area = best(lambda: naive_intersection_area(scene, other), 1)
        agrees = math.isclose(naive_area, area, rel_tol=1e-9, abs_tol=1e-9)
    try:
        manifold, manifold_area = best(lambda: manifold_intersection_area(scene, other), 1)
        agrees = (agrees is not False) and math.isclose(manifold_area, area, rel_tol=1e-9)
    except ImportError:  # pragma: no cover - the bench extra is missing
        pass
    bounds = np.array(scene.bounds)
    middle = (bounds[:3] + bounds[3:]) / 2
    cut = ((middle[0], middle[1], middle[2] + 0.37), (0.0, 0.0, 1.0))
    section, found = best(lambda: scene.section(cut), repeat)
    rng = np.random.default_rng(1)
    origins = rng.uniform(bounds[:3] - 5, bounds[3:] + 5, size=(200, 3))
    origins[:, 2] = bounds[5] + 10
    directions = rng.uniform(bounds[:3], bounds[3:], size=(200, 3)) - origins
    pick, hits = best(
        lambda: [scene.pick(o, d) for o, d in zip(origins, directions, strict=True)], 1
    )
    trimesh_section = trimesh_pick = None
    section_agrees = pick_agrees = None
    if all(len(item["geometry"]["coordinates"]) == 1 for item in items):
        try:
            import trimesh
            from trimesh.intersections import mesh_plane

            vertices, triangles = _triangles(items)
            mesh = trimesh.Trimesh(vertices, triangles, process=False)
            trimesh_section, segments = best(lambda: mesh_plane(mesh, cut[1], cut[0]), repeat)
            length = float(np.linalg.norm(segments[:, 0] - segments[:, 1], axis=1).sum())
            section_agrees = math.isclose(length, found.length, rel_tol=1e-9)
            units = directions / np.linalg.norm(directions, axis=1)[:, None]
            trimesh_pick, first = best(
                lambda: mesh.ray.intersects_location(origins, units, multiple_hits=False), 1
            )
            located, rays, _ = first
            theirs = dict.fromkeys(range(len(origins)), math.inf)
            for point, ray in zip(located, rays, strict=True):
                theirs[int(ray)] = float(np.linalg.norm(point - origins[ray]))
            ours = [math.inf if h is None else h.distance for h in hits]
            pick_agrees = all(
                math.isclose(ours[k], theirs[k], rel_tol=1e-9) or ours[k] == theirs[k]
                for k in range(len(origins))
            )
        except ImportError:  # pragma: no cover - the bench extra is missing
            pass
    return Row(name, len(scene), len(scene.planes), build, merge, boolean, skipped, naive,
               manifold, agrees, section, trimesh_section, section_agrees, pick, trimesh_pick,
               pick_agrees)  # fmt: skip


def scenes(large: bool) -> list[tuple[str, list[dict]]]:
    """The benchmark's scenes, about 10^3 and 10^4 faces (and 10^5 with ``large``)."""
    out = [
        ("buildings 10x17", models.buildings(10, 17, seed=1)),
        ("terrain 23x23", models.terrain(23, seed=1)),
        ("plates 170", models.plates(170, seed=1)),
        ("buildings 40x42", models.buildings(40, 42, seed=1)),
        ("terrain 71x71", models.terrain(71, seed=1)),
        ("plates 1700", models.plates(1700, seed=1)),
    ]
    if large:
        out += [
            ("buildings 128x130", models.buildings(128, 130, seed=1)),
            ("terrain 224x224", models.terrain(224, seed=1)),
        ]
    return out


def _cell(value: float | None) -> str:
    return "—" if value is None else f"{value:.3f}"


def _agree(value: bool | None) -> str:
    return "—" if value is None else ("yes" if value else "**no**")


def table(rows: list[Row]) -> str:
    """The rows as a markdown table (seconds)."""
    lines = [
        "| scene | faces | planes | build | merge | ∩ geom | skipped | ∩ all pairs | ∩ manifold3d "
        "| agree | section | trimesh | agree | 200 picks | trimesh | agree |",
        "|---|---:|---:|---:|---:|---:|---|---:|---:|---|---:|---:|---|---:|---:|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.scene} | {r.faces:,} | {r.planes:,} | {r.build:.3f} | {r.merge:.3f} | "
            f"{r.boolean:.3f} | {r.skipped} | {_cell(r.naive)} | {_cell(r.manifold)} | "
            f"{_agree(r.boolean_agrees)} | {r.section:.3f} | {_cell(r.trimesh_section)} | "
            f"{_agree(r.section_agrees)} | {r.pick:.3f} | {_cell(r.trimesh_pick)} | "
            f"{_agree(r.pick_agrees)} |"
        )
    return "\n".join(lines)


def renders(folder: Path) -> list[Path]:
    """The pictures of docs/scenes.md."""
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    views = [
        ("scene-buildings.svg", models.buildings(3, 4, seed=2), (-25, -35, 45), (20, 15, 5)),
        ("scene-terrain.svg", models.terrain(12, seed=3), (-8, -14, 14), (6, 6, 1)),
        ("scene-plates.svg", models.plates(3, seed=4), (-6, -14, 16), (17, 5, 1)),
    ]
    for name, items, observer, target in views:
        scene = Scene(items).merge_coplanar()
        camera = Camera.looking_at(observer, target, distance=1)
        scene.render(camera, folder / name, width=640)
        written.append(folder / name)
    block = Scene(models.buildings(3, 4, seed=2))
    plan = block.section("z=2")  # the floor plan: each building's footprint
    floor = Scene([{"type": "Feature", "properties": {"color": "#4a90d9"},
                    "geometry": plan.polygons.to_geojson()}])  # fmt: skip
    above = Camera.looking_at((19, 14, 60), (19, 14, 2), up=(0, 1, 0))
    floor.render(above, folder / "scene-plan.svg", width=400)
    written.append(folder / "scene-plan.svg")
    return written


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--large", action="store_true", help="also the 10^5-face scenes")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--naive-limit", type=int, default=1100, help="faces for all-pairs")
    parser.add_argument("--renders", type=Path, help="write the docs' pictures here and stop")
    parser.add_argument("--only", default="", help="only the scenes whose name has this")
    args = parser.parse_args(argv)
    if args.renders:
        for path in renders(args.renders):
            print(path)
        return
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for name, items in scenes(args.large):
            if args.only not in name:
                continue
            rows.append(measure(name, items, args.repeat, args.naive_limit))
            print(f"{name}: done", flush=True)
    print(table(rows))


if __name__ == "__main__":
    main()
