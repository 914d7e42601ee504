"""``geom validate IN [--fix]``: every reason a feature is not a valid polygon.

Each feature is checked on its own by the kernel's exact validator (see
:func:`geom.validate`), every OGC rule GEOS checks: rings with fewer than
three distinct points, rings that cross, overlap or touch themselves, rings
that cross each other, holes outside their shell or inside each other, an
interior cut in two by touching rings, polygons nested, overlapping or sharing
an edge; with ``--rfc7946`` also the winding (shells counter-clockwise, holes
clockwise) and closed rings, and a warning when the file has a ``crs`` member
other than WGS 84's. One line per
problem (shown here on two)::

    parcels.geojson: feature 17, polygon 0, ring 1, vertex 3
        (geometry.coordinates[1][3]): ring crosses itself

The report goes to ``-o`` (standard output by default). The exit status is 0
when every feature is valid, with one line on standard error saying so
(``IN: valid: 96 features``, silenced by ``--quiet``), and 2 (bad input) when
some are not, with one line on standard error counting them. Every problem is
listed unless ``--max-problems N`` says otherwise; a report that stops there
ends with a line saying how many more there were (``IN: and 12 more``).

With ``--fix`` the output is the layer instead, every feature replaced by its
repaired region (the union of its rings with nothing, under ``--fill-rule``: a
valid MultiPolygon with RFC 7946 winding), and the problems found are warnings
on standard error; the exit status is 0.
"""

from __future__ import annotations

import click

from geom import Problem, formats, layer
from geom.commands.common import (
    Crs,
    Inputs,
    Options,
    bad_input,
    display_name,
    fail,
    shared_options,
    warn,
    write,
)
from geom.errors import format_location, format_path

__all__ = ["validate"]


@click.command()
@click.argument("source", metavar="IN")
@click.option("--fix", is_flag=True, help="Write the repaired layer instead of a report.")
@click.option("--rfc7946", is_flag=True, help="Also require RFC 7946 winding.")
@click.option(
    "--max-problems",
    type=click.IntRange(min=0),
    default=None,
    metavar="N",
    help="List at most N problems (default: all), then say how many more.",
)
@click.option("--quiet", "-q", is_flag=True, help="No summary line for a valid layer.")
@shared_options()
def validate(
    source: str,
    fix: bool,
    rfc7946: bool,
    max_problems: int | None,
    quiet: bool,
    options: Options,
) -> None:
    """Check every feature of IN; with --fix, write the repaired features."""
    name = display_name(source)
    inputs = Inputs()
    features = inputs.features(source, options)
    if rfc7946 and not formats.is_wgs84(inputs.crs):
        warn(
            f"{name}: crs {formats.crs_name(inputs.crs)}: RFC 7946 GeoJSON is WGS 84 "
            "longitude/latitude, without a crs member"
        )
    lines: list[str] = []
    invalid = 0
    count = 0
    with bad_input(name):
        for feature in features:
            found = layer.problems(feature, rfc7946)
            invalid += bool(found)
            count += len(found)
            lines.extend(f"{name}: {_describe(feature.index, problem)}" for problem in found)
    listed = lines if fix or max_problems is None else lines[:max_problems]
    if fix:
        for line in lines:
            warn(f"{line} (fixed)")
        with bad_input(name):
            # degenerate rings are among the problems just reported: no second warning
            repaired, _ = layer.normalized(features, options.grid_size)
        options.write_layer(repaired, Crs.of(inputs))
        return
    if lines:
        if len(listed) < count:
            listed.append(f"{name}: and {count - len(listed)} more")
        write(options.output, "".join(line + "\n" for line in listed).encode())
        fail(
            f"{name}: {count} problem{'s' if count > 1 else ''} in {invalid} of "
            f"{len(features)} feature{'s' if len(features) > 1 else ''}",
            2,
        )
    if not quiet:
        plural = "s" if len(features) != 1 else ""
        click.echo(f"{name}: valid: {len(features)} feature{plural}", err=True)


def _describe(index: int, problem: Problem) -> str:
    """``feature 17, polygon 0, ring 1, vertex 3 (geometry.coordinates[1][3]): reason``."""
    text = format_location(None, problem.polygon, problem.ring, problem.vertex)
    text = f"feature {index}, {text}" if text else f"feature {index}"
    if problem.path is not None:
        text += f" ({format_path(problem.path)})"
    return f"{text}: {problem.reason}"
