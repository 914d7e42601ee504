"""``geom render IN... -o out.svg|out.png``: draw layers, holes and all.

Every input is drawn in its own colour (the first blue, the second orange,
the third green, ...), translucent so that overlaps show, each feature one
path outlined in the same colour, with a legend naming the files. Pipe a
result in to see it over its operands::

    geom intersection a.geojson b.geojson | geom render a.geojson b.geojson - -o ab.svg

SVG is written directly: each feature is a path whose rings are subpaths,
filled with ``fill-rule="evenodd"``, so holes are holes whatever the
renderer. PNG needs matplotlib (``pip install 'geom[render]'``) and draws the
same paths with its Agg backend, without touching pyplot's global state. 3D
inputs are drawn from above (x, y). Longitude/latitude (an extent within
[-180, 180] x [-90, 90], and no other ``crs``) is drawn with x scaled by the
cosine of the middle latitude, so that shapes look as they do on the ground
there. The format is the output's suffix, or
``--format`` (needed for ``-o -``, which writes SVG unless told otherwise).
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click
import numpy as np
from numpy.typing import NDArray

from geom import Shape, formats
from geom.commands.common import Inputs, Options, display_name, fail, shared_options, write

__all__ = ["COLOURS", "Frame", "is_geographic", "png", "render", "svg"]

COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
"""Fill and outline colours of the inputs, in order (then again from the start)."""

MARGIN = 10
LEGEND_LINE = 18

Layer = tuple[str, list[Shape]]


@click.command()
@click.argument("sources", metavar="IN...", nargs=-1, required=True)
@click.option(
    "-o",
    "--output",
    required=True,
    metavar="FILE",
    help="The picture: FILE.svg or FILE.png ('-' = SVG on standard output).",
)
@click.option(
    "--format",
    "image_format",
    type=click.Choice(["svg", "png"]),
    default=None,
    help="The picture's format (default: the output's suffix).",
)
@click.option(
    "--width",
    type=click.IntRange(min=16, max=20000),
    default=800,
    show_default=True,
    help="Width in pixels (the height follows the data's aspect).",
)
@shared_options(output=False, stream=False)
def render(
    sources: tuple[str, ...], output: str, image_format: str | None, width: int, options: Options
) -> None:
    """Draw the features of every IN (a file or '-') into one SVG or PNG picture."""
    kind = image_format or _format_of(output)
    inputs = Inputs()
    layers: list[Layer] = []
    for source in sources:
        features = inputs.layer(source, options)
        shapes = [f.region for f in features if not f.region.is_empty]
        layers.append((display_name(source), shapes))
    geographic = is_geographic(_extent(layers), inputs.crs)
    if kind == "svg":
        write(output, svg(layers, width, geographic).encode())
    else:
        write(output, png(layers, width, geographic))


def _format_of(output: str) -> str:
    suffix = Path(output).suffix.lower()
    if output == "-" or suffix == ".svg":
        return "svg"
    if suffix != ".png":
        fail(
            f"cannot tell the picture format of {output}: name it .svg or .png, or give --format", 2
        )
    return "png"


def _extent(layers: Sequence[Layer]) -> tuple[float, float, float, float]:
    """Joint (minx, miny, maxx, maxy) of every shape; a unit square when there are none."""
    boxes = [
        (b[0], b[1], b[s.dimension], b[s.dimension + 1])
        for _, shapes in layers
        for s in shapes
        for b in [s.bounds]
    ]
    if not boxes:
        return (0.0, 0.0, 1.0, 1.0)
    array = np.array(boxes)
    return (
        float(array[:, 0].min()),
        float(array[:, 1].min()),
        float(array[:, 2].max()),
        float(array[:, 3].max()),
    )


@dataclass(frozen=True, slots=True)
class Frame:
    """Where the data goes in the picture.

    Attributes
    ----------
    scale_x, scale_y : float
        Pixels per unit of x and of y. For longitude/latitude ``scale_x`` is
        ``scale_y`` times the cosine of the middle latitude, so that shapes have
        their shape on the ground there (as mapshaper draws them).
    minx, maxy : float
        The data's left and top.
    plot_height : float
        Pixels of the data's part of the picture.
    height : int
        Pixels of the picture, legend included.
    """

    scale_x: float
    scale_y: float
    minx: float
    maxy: float
    plot_height: float
    height: int


def is_geographic(extent: tuple[float, float, float, float], crs: Any = None) -> bool:
    """Whether data with this extent (and ``crs`` member) looks like longitude/latitude:
    no crs other than WGS 84's, and within [-180, 180] x [-90, 90].

    Examples
    --------
    >>> is_geographic((7.0, 46.0, 8.0, 47.0)), is_geographic((2.6e6, 1.2e6, 2.7e6, 1.3e6))
    (True, False)
    >>> is_geographic((7.0, 46.0, 8.0, 47.0), {"type": "name", "properties": {"name": "EPSG:2056"}})
    False
    """
    minx, miny, maxx, maxy = extent
    inside = -180 <= minx <= maxx <= 180 and -90 <= miny <= maxy <= 90
    return inside and formats.is_wgs84(crs)


def _frame(layers: Sequence[Layer], width: int, geographic: bool | None = None) -> Frame:
    """The frame of the layers in a picture ``width`` pixels wide (``geographic``: None
    to tell by the extent)."""
    extent = _extent(layers)
    minx, miny, maxx, maxy = extent
    if geographic is None:
        geographic = is_geographic(extent)
    aspect = math.cos(math.radians((miny + maxy) / 2)) if geographic else 1.0
    span_x, span_y = (maxx - minx) * aspect, maxy - miny
    span = max(span_x, span_y) or 1.0
    scale = (width - 2 * MARGIN) / (span_x or span)
    plot_height = max(1, math.ceil((span_y or span) * scale))
    height = plot_height + 2 * MARGIN + LEGEND_LINE * len(layers)
    return Frame(scale * aspect, scale, minx, maxy, float(plot_height), height)


def _rings(shape: Shape) -> list[NDArray[np.float64]]:
    coords, rings = shape.coords, shape.ring_offsets
    return [coords[int(rings[r]) : int(rings[r + 1]), :2] for r in range(len(rings) - 1)]


def svg(layers: Sequence[Layer], width: int = 800, geographic: bool | None = None) -> str:
    """The SVG picture of named layers (lists of shapes).

    ``geographic``: whether x and y are longitude and latitude (None: as
    :func:`is_geographic` tells by the extent); x is then scaled by the cosine of
    the middle latitude.

    Examples
    --------
    >>> import geom
    >>> square = geom.shape({"type": "Polygon", "coordinates": [
    ...     [[0, 0], [4, 0], [4, 4], [0, 4]], [[1, 1], [1, 3], [3, 3], [3, 1]]]})
    >>> text = svg([("a.geojson", [square])], width=100)
    >>> 'fill-rule="evenodd"' in text, text.count("<path"), text.count(" Z")
    (True, 1, 2)
    """
    frame = _frame(layers, width, geographic)
    height = frame.height
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}">',
        '<rect width="100%" height="100%" fill="white"/>',
        '<g fill-rule="evenodd" fill-opacity="0.45" stroke-width="1" stroke-linejoin="round">',
    ]
    for number, (name, shapes) in enumerate(layers):
        colour = COLOURS[number % len(COLOURS)]
        out.append(f'<g fill="{colour}" stroke="{colour}"><title>{_escape(name)}</title>')
        for shape in shapes:
            parts = []
            for ring in _rings(shape):
                x = MARGIN + (ring[:, 0] - frame.minx) * frame.scale_x
                y = MARGIN + (frame.maxy - ring[:, 1]) * frame.scale_y
                points = " L".join(f"{a:.2f} {b:.2f}" for a, b in zip(x, y, strict=True))
                parts.append(f"M{points} Z")
            out.append(f'<path d="{" ".join(parts)}"/>')
        out.append("</g>")
    out.append("</g>")
    out.append('<g font-family="sans-serif" font-size="12">')
    top = height - MARGIN - LEGEND_LINE * len(layers)
    for number, (name, shapes) in enumerate(layers):
        colour = COLOURS[number % len(COLOURS)]
        line = top + number * LEGEND_LINE
        out.append(
            f'<rect x="{MARGIN}" y="{line + 3}" width="12" height="12" fill="{colour}" '
            f'fill-opacity="0.45" stroke="{colour}"/>'
            f'<text x="{MARGIN + 18}" y="{line + 13}">{_escape(name)} '
            f"({len(shapes)} feature{'' if len(shapes) == 1 else 's'})</text>"
        )
    out.append("</g>")
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def png(layers: Sequence[Layer], width: int = 800, geographic: bool | None = None) -> bytes:
    """The PNG picture of named layers, drawn by matplotlib's Agg backend (``geographic``
    as in :func:`svg`)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.collections import PathCollection
        from matplotlib.figure import Figure
        from matplotlib.patches import Patch
        from matplotlib.path import Path as MplPath
    except ImportError:
        fail("PNG output needs matplotlib: pip install 'geom[render]' (or write .svg)", 1)
    frame = _frame(layers, width, geographic)
    plot_height, height = frame.plot_height, frame.height
    dpi = 100
    figure = Figure(figsize=(width / dpi, height / dpi), dpi=dpi, facecolor="white")
    FigureCanvasAgg(figure)
    # axes placed so that one data unit is `scale_x` and `scale_y` pixels, as in the SVG
    axes = figure.add_axes(
        (
            MARGIN / width,
            1 - (MARGIN + plot_height) / height,
            (width - 2 * MARGIN) / width,
            plot_height / height,
        )
    )
    axes.set_axis_off()
    axes.set_xlim(frame.minx, frame.minx + (width - 2 * MARGIN) / frame.scale_x)
    axes.set_ylim(frame.maxy - plot_height / frame.scale_y, frame.maxy)
    handles: list[Any] = []
    for number, (name, shapes) in enumerate(layers):
        colour = COLOURS[number % len(COLOURS)]
        paths = []
        for shape in shapes:
            vertices, codes = [], []
            for ring in _rings(shape):
                vertices.append(np.vstack([ring, ring[:1]]))
                ring_codes = np.full(len(ring) + 1, MplPath.LINETO, dtype=np.uint8)
                ring_codes[0], ring_codes[-1] = MplPath.MOVETO, MplPath.CLOSEPOLY
                codes.append(ring_codes)
            # results wind holes against their shell, so the non-zero rule Agg uses
            # leaves them open, as evenodd does in the SVG
            paths.append(MplPath(np.vstack(vertices), np.concatenate(codes)))
        axes.add_collection(
            PathCollection(paths, facecolors=colour, edgecolors=colour, alpha=0.45, linewidths=0.8)
        )
        label = f"{name} ({len(shapes)} feature{'' if len(shapes) == 1 else 's'})"
        handles.append(Patch(facecolor=colour, edgecolor=colour, alpha=0.45, label=label))
    figure.legend(
        handles=handles,
        loc="lower left",
        bbox_to_anchor=(MARGIN / width, MARGIN / height),
        borderpad=0,
        borderaxespad=0,
        labelspacing=0.3,
        handleheight=1.0,
        frameon=False,
        fontsize=9,
    )
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, facecolor="white")
    return buffer.getvalue()
