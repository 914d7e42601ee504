"""Drawing what a camera sees: SVG (written here) or PNG (matplotlib, ``geom[render]``).

Only visible parts are drawn (:func:`geom.scene.projection.visible_faces`), each with
the even-odd fill rule so holes stay open. A face is filled with its ``color``
property when it has one, else a grey shaded by how squarely it faces the camera
(Lambert's cosine with the light at the observer); faces seen from behind are a
little darker.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from geom.frames import Camera
from geom.scene.projection import ProjectedFace

__all__ = ["face_color", "write_png", "write_svg"]


def face_color(seen: ProjectedFace, camera: Camera) -> str:
    """The fill of a visible face: its ``color`` property, or a shaded grey.

    Examples
    --------
    >>> from geom.scene import Scene
    >>> from geom.scene.projection import project_faces
    >>> ring = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
    >>> scene = Scene([{"type": "Polygon", "coordinates": [ring]}])
    >>> camera = Camera.looking_at((0, 0, 10), (0, 0, 0), up=(0, 1, 0))
    >>> face_color(project_faces(scene.faces, camera)[0][0], camera)
    '#f2f2f2'
    """
    color = seen.face.properties.get("color")
    if isinstance(color, str) and color:
        return color
    normal = camera.world.vectors_to_world(seen.face.normal[None, :])[0]
    cosine = abs(float(normal @ camera.eye.basis[2]))
    level = 0.25 + 0.7 * cosine if seen.facing_camera else 0.15 + 0.5 * cosine
    grey = round(255 * min(level, 1.0))
    return f"#{grey:02x}{grey:02x}{grey:02x}"


def _extent(visible: Sequence[ProjectedFace]) -> tuple[float, float, float, float]:
    if not visible:
        return (-1.0, -1.0, 1.0, 1.0)
    boxes = np.array([seen.polygon.bounds for seen in visible])
    low, high = boxes[:, :2].min(axis=0), boxes[:, 2:].max(axis=0)
    pad = 0.02 * float(max((high - low).max(), 1e-12))
    return (float(low[0] - pad), float(low[1] - pad), float(high[0] + pad), float(high[1] + pad))


def write_svg(
    visible: Sequence[ProjectedFace],
    camera: Camera,
    path: str | Path,
    *,
    width: int = 800,
    stroke: str = "#333333",
) -> None:
    """Write the visible faces as an SVG picture ``width`` pixels wide.

    Examples
    --------
    >>> import tempfile, os
    >>> target = os.path.join(tempfile.mkdtemp(), "empty.svg")
    >>> write_svg([], Camera.looking_at((0, 0, 1), (0, 0, 0), up=(0, 1, 0)), target)
    >>> Path(target).read_text().startswith("<svg")
    True
    """
    x0, y0, x1, y1 = _extent(visible)
    scale = width / (x1 - x0)
    height = max(1, round((y1 - y0) * scale))
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}">',
        f'<rect width="{width}" height="{height}" fill="white"/>',
    ]
    for seen in reversed(visible):  # nearest last: only edges overlap, at most
        commands = []
        for polygon in seen.polygon.polygons:
            for ring in polygon:
                xs = (ring[:, 0] - x0) * scale
                ys = (y1 - ring[:, 1]) * scale  # SVG's y grows downwards
                points = " L ".join(f"{x:.3f} {y:.3f}" for x, y in zip(xs, ys, strict=True))
                commands.append(f"M {points} Z")
        parts.append(
            f'<path d="{" ".join(commands)}" fill="{face_color(seen, camera)}" '
            f'fill-rule="evenodd" stroke="{stroke}" stroke-width="0.5" '
            f'data-face="{seen.face.id}"/>'
        )
    parts.append("</svg>")
    Path(path).write_text("\n".join(parts) + "\n", encoding="utf-8")


def write_png(
    visible: Sequence[ProjectedFace],
    camera: Camera,
    path: str | Path,
    *,
    width: int = 800,
    edges: bool = True,
) -> None:
    """Write the visible faces as a PNG ``width`` pixels wide (needs matplotlib).

    Raises ``ImportError`` saying which extra to install when matplotlib is missing.
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib.figure import Figure
        from matplotlib.patches import PathPatch
        from matplotlib.path import Path as MplPath
    except ImportError as error:  # pragma: no cover - matplotlib is a test dependency
        raise ImportError("PNG output needs matplotlib: pip install 'geom[render]'") from error
    x0, y0, x1, y1 = _extent(visible)
    height = max(1, round((y1 - y0) * width / (x1 - x0)))
    figure = Figure(figsize=(width / 100, height / 100), dpi=100)
    axes = figure.add_axes((0, 0, 1, 1))
    axes.set_xlim(x0, x1)
    axes.set_ylim(y0, y1)
    axes.set_axis_off()
    for seen in reversed(visible):
        vertices: list[np.ndarray] = []
        codes: list[int] = []
        for polygon in seen.polygon.polygons:
            for ring in polygon:
                closed = np.vstack([ring, ring[:1]])
                vertices.append(closed)
                codes += [int(MplPath.MOVETO)] + [int(MplPath.LINETO)] * (len(ring) - 1)
                codes.append(int(MplPath.CLOSEPOLY))
        patch = PathPatch(
            MplPath(np.concatenate(vertices), codes),
            facecolor=face_color(seen, camera),
            edgecolor="#333333" if edges else "none",
            linewidth=0.5 if edges else 0.0,
            antialiased=edges,
        )
        axes.add_patch(patch)
    figure.savefig(str(path), dpi=100, facecolor="white")
