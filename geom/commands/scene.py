"""``geom scene merge|section|boolean|render``: 3D scenes of planar faces.

::

    geom scene merge model.obj -o faces.geojson
    geom scene section model.obj --plane "z=3" -o plan.geojson
    geom scene section model.obj --plane "0,0,3,0,0,1"        # point x,y,z then normal
    geom scene boolean difference a.obj b.obj -o rest.obj
    geom scene render model.obj --camera 30,-40,25 -o view.svg   # or view.png

Inputs are Wavefront OBJ, PLY, or 3D GeoJSON (``.geojson``, ``.json``, or ``-`` for
standard input), by suffix. Outputs are GeoJSON FeatureCollections (faces with their
ids, properties, plane and facing), or OBJ when ``-o`` ends in ``.obj``; a section is
GeoJSON LineStrings and its closed loops' MultiPolygon. What an operation skipped
(``Scene.stats``) is printed to standard error with ``--stats``.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import click
import numpy as np
import orjson

from geom.commands.common import Inputs, bad_input, display_name, fail, relay_warnings, write
from geom.frames import Camera
from geom.scene import Scene
from geom.scene.meshes import scene_bytes, scene_items

__all__ = ["scene"]

_OPERATIONS = ("union", "intersection", "difference", "xor", "symmetric_difference")


def _read(inputs: Inputs, source: str) -> Scene:
    name = display_name(source)
    data = inputs.read(source)
    with bad_input(name), relay_warnings(name):
        return Scene(scene_items(data, "-" if source == "-" else source))


def _vector(text: str, count: int, option: str) -> np.ndarray:
    try:
        values = [float(part) for part in text.replace(" ", "").split(",")]
    except ValueError:
        values = []
    if len(values) != count or not np.isfinite(values).all():
        fail(f"{option} takes {count} comma-separated numbers, got {text!r}", 2)
    return np.array(values)


def _report(scene: Scene, show: bool) -> None:
    if show:
        click.echo(orjson.dumps(dataclasses.asdict(scene.stats)).decode(), err=True)


def _write_scene(result: Scene, output: str) -> None:
    with bad_input():
        data = scene_bytes(result, output)
    write(output, data)


_output = click.option(
    "-o", "--output", default="-", show_default=True, help="Output file ('-' for stdout)."
)
_stats = click.option("--stats", is_flag=True, help="Print what was skipped to stderr.")


@click.group()
def scene() -> None:
    """3D scenes: faces on planes, merged, cut, combined and drawn."""


@scene.command()
@click.argument("source", metavar="IN")
@_output
@_stats
def merge(source: str, output: str, stats: bool) -> None:
    """The union of the faces of each plane of IN (a mesh's facets become polygons)."""
    model = _read(Inputs(), source)
    with bad_input(display_name(source)):
        merged = model.merge_coplanar()
    _report(model, stats)
    _write_scene(merged, output)


@scene.command()
@click.argument("source", metavar="IN")
@click.option(
    "--plane",
    required=True,
    help="The cutting plane: 'x=..', 'y=..', 'z=..', or 'px,py,pz,nx,ny,nz'.",
)
@_output
@_stats
def section(source: str, plane: str, output: str, stats: bool) -> None:
    """Where the faces of IN meet a plane: polylines, and polygons where closed."""
    model = _read(Inputs(), source)
    cut: Any = plane
    if "=" not in plane:
        values = _vector(plane, 6, "--plane")
        cut = (values[:3], values[3:])
    with bad_input(display_name(source)):
        found = model.section(cut)
    _report(model, stats)
    write(output, orjson.dumps(found.to_geojson()))


@scene.command()
@click.argument("op", type=click.Choice(_OPERATIONS))
@click.argument("first", metavar="A")
@click.argument("second", metavar="B")
@_output
@_stats
def boolean(op: str, first: str, second: str, output: str, stats: bool) -> None:
    """OP of the scenes A and B on every plane they share."""
    inputs = Inputs()
    a, b = _read(inputs, first), _read(inputs, second)
    with bad_input():
        result = a.boolean(op, b)
    _report(a, stats)
    _write_scene(result, output)


@scene.command()
@click.argument("source", metavar="IN")
@click.option("--camera", "observer", required=True, help="The observer's position x,y,z.")
@click.option("--target", help="The point looked at, x,y,z [default: the scene's centre].")
@click.option("--up", default="0,0,1", show_default=True, help="The direction shown up.")
@click.option(
    "--distance", type=float, default=1.0, show_default=True, help="From observer to screen."
)
@click.option("--width", type=click.IntRange(16, 20000), default=800, show_default=True)
@click.option("-o", "--output", required=True, help="Picture file: .svg or .png.")
@_stats
def render(
    source: str,
    observer: str,
    target: str | None,
    up: str,
    distance: float,
    width: int,
    output: str,
    stats: bool,
) -> None:
    """Draw what a camera sees of IN, hidden parts removed."""
    model = _read(Inputs(), source)
    eye = _vector(observer, 3, "--camera")
    if target is None:
        bounds = np.array(model.bounds)
        look = (bounds[:3] + bounds[3:]) / 2 if len(model) else np.zeros(3)
    else:
        look = _vector(target, 3, "--target")
    with bad_input():
        camera = Camera.looking_at(eye, look, up=_vector(up, 3, "--up"), distance=distance)
        model.render(camera, output, width=width)
    _report(model, stats)
