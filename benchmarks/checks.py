"""What every stress, regression and fuzz case must satisfy, in one place.

- :func:`problems`: the result is valid by shapely (GEOS) and by geom's own exact
  validator, with RFC 7946 winding (for 3D results, in their plane), and its structure
  reads back to its area (:func:`structure_errors`);
- :func:`oracle_errors`: the area of the result and of ``result xor truth`` against
  the exact rational oracle of ``benchmarks/oracle.py``;
- :func:`identity_errors`: the area identities between the four operations, for cases
  too large for the oracle.

The error bound is stated from the grid (``docs/algorithm.md``, *Accuracy*): a result
vertex is an input vertex or a crossing rounded to the nearest grid point that is a
float64, so it moves by at most half a step ``u`` per axis — the grid unit, or where
coordinates are large the float64 spacing there, at most ``2^-52`` of the largest
coordinate (:func:`rounding_unit`) — and the area moves by at most about
``perimeter x u``. Hence, with ``P`` the operands' total perimeter, ``s`` the larger
side of their joint bounding box and ``T`` the true area,

    bound = max(1e-12 * max(|T|, 1e-3 s^2), 2 P u)

The first term is the 1e-12 relative claim (with the floor of ``tests/test_exact.py``
for results much smaller than the operands); the second matters only where ``u`` is
coarse next to the features, i.e. far from the origin (``u`` about ``2^-52`` of the
largest coordinate, so at an offset of 1e15 it is 0.125).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import shapely

import geom
from benchmarks import oracle

__all__ = [
    "FIXTURES",
    "OPS",
    "ReadBack",
    "bound",
    "covered_area",
    "dump_regression",
    "identity_errors",
    "load_regressions",
    "operands",
    "oracle_errors",
    "plane_polygons",
    "problems",
    "projected",
    "region_errors",
    "rounding_unit",
    "run",
    "side",
    "structure_errors",
]

OPS = ("union", "intersection", "difference", "xor")
RELATIVE = 1e-12
FLOOR = 1e-3  # of s^2
GRID_FACTOR = 2.0  # of perimeter x grid unit
FIXTURES = Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "regressions"
"""The regression cases: data of the test suite (``tests/test_regressions.py`` runs them)."""
STRUCTURE_RELATIVE = 1e-9  # of the summed ring areas: float shoelace vs GEOS's overlay


def operands(a: Any, b: Any, fill_a: str | None, fill_b: str | None) -> tuple[Any, Any]:
    """``a`` and ``b`` as Shapes carrying their own fill rules (the Python API takes one
    fill rule per call; Shapes keep theirs), read lazily as given."""
    return (
        geom.shape(a, fill_rule=fill_a, on_degenerate="ignore"),
        geom.shape(b, fill_rule=fill_b, on_degenerate="ignore"),
    )


def run(
    op: str, a: Any, b: Any, fill_a: str | None = None, fill_b: str | None = None
) -> geom.Shape:
    """``op(a, b)`` with degenerate rings dropped quietly (they are part of the cases)."""
    sa, sb = operands(a, b, fill_a, fill_b)
    return geom.boolean(op, sa, sb, on_degenerate="ignore")


def plane_polygons(result: geom.Shape) -> list[list[np.ndarray]]:
    """The result's polygons in 2D: as they are, or for 3D results the kernel's exact
    answer in their plane (before the lift to float64 3D points, which rounds each
    coordinate once more: a sub-ulp sliver cannot survive that exactly)."""
    if result.dimension == 2:
        return result.polygons
    plane, rings, polys = result.plane_coordinates, result.ring_offsets, result.polygon_offsets
    assert plane is not None, "a 3D result keeps its plane coordinates"
    return [
        [plane[rings[r] : rings[r + 1]] for r in range(polys[p], polys[p + 1])]
        for p in range(len(polys) - 1)
    ]


def rounding_unit(result: geom.Shape) -> float:
    """The step ``u`` of the bound: how far apart the points a crossing of ``result`` could
    round to are, at most. The kernel rounds a crossing to the nearest grid point whose
    coordinates are float64s: the grid unit, or where coordinates exceed ``2^53`` units the
    float64 spacing there, at most ``2^-52`` of the largest coordinate of the result (in
    its plane, for 3D results)."""
    rings = [ring for poly in plane_polygons(result) for ring in poly if len(ring)]
    largest = max((float(np.abs(ring).max()) for ring in rings), default=0.0)
    return max(result.grid_unit or 0.0, math.ldexp(largest, -52))


def projected(
    a: dict[str, Any], b: dict[str, Any], frame: Any
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Two 3D mappings' rings in the plane coordinates of ``frame``, snapped as geom snaps
    them (``geom.core.lift.snap``, one unit for both operands): what the kernel sees."""
    from geom.core import lift

    rings = [
        [[np.asarray(ring, dtype=np.float64) for ring in poly] for poly in _polygons(g)]
        for g in (a, b)
    ]
    points = [ring for g in rings for poly in g for ring in poly]
    planes = [frame.project(ring) for ring in points]
    unit = lift.projection_unit(planes, points)
    snapped = iter(lift.snap(plane, unit).tolist() for plane in planes)
    parts = [[[next(snapped) for _ring in poly] for poly in g] for g in rings]
    return (
        {"type": "MultiPolygon", "coordinates": parts[0]},
        {"type": "MultiPolygon", "coordinates": parts[1]},
    )


def problems(result: geom.Shape) -> list[str]:
    """Every reason the result is not valid: shapely's, then geom's (RFC 7946 winding),
    then :func:`structure_errors`.

    An answer whose nonzero magnitudes span more than 2^930 (an input vertex such as
    ``(1e-300, -1)`` given back bit for bit beside unit coordinates) is refused by
    geom's exact validator as ``too_wide``; it is then judged by shapely and the
    structural re-read alone, and never without shapely's verdict.
    """
    found = []
    polygons = plane_polygons(result)
    flat = None
    if polygons:
        flat = shapely.MultiPolygon([shapely.Polygon(poly[0], poly[1:]) for poly in polygons])
        if not shapely.is_valid(flat):
            found.append(f"shapely: {shapely.is_valid_reason(flat)}")
    try:
        found.extend(f"geom: {p}" for p in geom.validate(result, rfc7946=True))
    except geom.InvalidGeometryError as refused:
        if refused.kind != "too_wide" or flat is None:
            raise
    found.extend(structure_errors(result))
    return found


def structure_errors(result: geom.Shape) -> list[str]:
    """The result read back as written, each polygon as the point set *shell minus its
    own holes*, must cover the area its rings sum to, and (2D) the area it reports.

    2D results are read from their GeoJSON, 3D ones in their plane (the reported area of
    a 3D result is measured on the lifted points, a rounding away). The reported area is
    a signed sum over rings, the same whichever shell a hole is listed under; the point
    set is not: a hole under a shell that does not contain it subtracts nothing there.
    So with a validity check (which rejects the hole outside its shell) this catches
    holes under the wrong shell at any size.
    """
    if result.dimension == 2:
        polygons = [
            [np.asarray(ring, dtype=np.float64)[:, :2] for ring in poly]
            for poly in result.to_geojson()["coordinates"]
        ]
    else:
        polygons = plane_polygons(result)
    read = covered_area(polygons)
    found = []
    limit = STRUCTURE_RELATIVE * read.scale + read.rounding
    if abs(read.covered - read.signed) > limit:
        found.append(
            f"structure: shells minus their own holes cover {read.covered!r}, "
            f"the rings sum to {read.signed!r}"
        )
    if result.dimension == 2 and abs(read.signed - result.area) > limit:
        found.append(f"structure: the rings sum to {read.signed!r}, area is {result.area!r}")
    return found


@dataclass(frozen=True)
class ReadBack:
    """Areas of polygons read as written: ``covered``, the union over polygons of *shell
    minus its own holes* as point sets (shapely); ``signed``, each shell's area minus
    its holes' areas, summed; ``scale``, every ring's area summed; ``rounding``, a bound
    on the float64 shoelace's error (per vertex a few ulps of the ring's span times its
    largest coordinate: thin rings far from the origin lose digits to cancellation)."""

    covered: float
    signed: float
    scale: float
    rounding: float


def covered_area(polygons: Any) -> ReadBack:
    """The :class:`ReadBack` of polygons (each a list of rings, shell first).

    >>> covered_area([[[(0, 0), (4, 0), (4, 4), (0, 4)], [(1, 1), (1, 2), (2, 2), (2, 1)]]])
    ReadBack(covered=15.0, signed=15.0, scale=17.0, rounding=...)
    >>> square, triangle = [(0, 0), (4, 0), (4, 4), (0, 4)], [(5, 0), (6, 0), (6, 1)]
    >>> covered_area([[square], [triangle, [(1, 1), (1, 2), (2, 2)]]])  # a stray hole
    ReadBack(covered=16.5, signed=16.0, scale=17.0, rounding=...)
    """
    covered = signed = scale = rounding = 0.0
    for poly in polygons:
        for ring in poly:
            points = np.asarray(ring, dtype=np.float64)[:, :2]
            span = float(np.ptp(points, axis=0).max())
            rounding += 8 * len(points) * 2.0**-52 * span * (span + float(np.abs(points).max()))
        shell = shapely.Polygon(poly[0])
        holes = [shapely.Polygon(ring) for ring in poly[1:]]
        hole_area = sum(h.area for h in holes)
        scale += shell.area + hole_area
        signed += shell.area - hole_area
        covered += shapely.difference(shell, shapely.union_all(holes)).area if holes else shell.area
    return ReadBack(covered, signed, scale, rounding)


def region_errors(result: geom.Shape, expected: Any, tolerance: float) -> list[str]:
    """:func:`problems` of ``result``, and whether it is the point set ``expected`` (a
    shapely geometry) to ``tolerance`` in the area of their symmetric difference.

    A point set has one valid OGC form, so a valid result of the right point set has
    the right polygons and holes: this is a structural comparison, unlike areas.

    >>> square = shapely.box(0, 0, 4, 4).difference(shapely.box(1, 1, 2, 2))
    >>> region_errors(geom.union(square, square), square, 1e-12)
    []
    >>> region_errors(geom.union(shapely.box(0, 0, 4, 4), square), square, 1e-12)
    ['xor with the expected region has area 1.0']
    """
    found = problems(result)
    mismatch = float(shapely.symmetric_difference(result.to_shapely(), expected).area)
    if mismatch > tolerance:
        found.append(f"xor with the expected region has area {mismatch!r}")
    return found


def side(*geometries: Any) -> float:
    """Larger side of the joint bounding box (of 2D mappings, Shapes or ring lists)."""
    boxes = []
    for g in geometries:
        points = [
            np.asarray(ring, dtype=np.float64)[:, :2]
            for poly in _polygons(g)
            for ring in poly
            if len(ring)
        ]
        if points:
            stacked = np.concatenate(points)
            boxes.append((stacked.min(axis=0), stacked.max(axis=0)))
    if not boxes:
        return 1.0
    low = np.min([b[0] for b in boxes], axis=0)
    high = np.max([b[1] for b in boxes], axis=0)
    return max(float((high - low).max()), 1e-300)


def _polygons(g: Any) -> list[Any]:
    if isinstance(g, geom.Shape):
        return plane_polygons(g)
    if isinstance(g, dict):
        if g["type"] == "Polygon":
            return [g["coordinates"]] if g["coordinates"] else []
        return list(g["coordinates"])
    return list(g)


def bound(truth: float, s: float, perimeter: float, unit: float) -> float:
    """The error bound of the module docstring."""
    return max(RELATIVE * max(abs(truth), FLOOR * s * s), GRID_FACTOR * perimeter * unit)


def oracle_errors(
    op: str,
    result: geom.Shape,
    a: Any,
    b: Any,
    fill_a: str | None = None,
    fill_b: str | None = None,
    truth: Fraction | None = None,
) -> tuple[Fraction, Fraction, Fraction]:
    """``(|area(R) - area(T)|, area(R xor T), area(T))``, all exact.

    ``a`` and ``b`` must be 2D (for 3D cases pass their projections).
    """
    polygons = [[[(p[0], p[1]) for p in ring] for ring in poly] for poly in plane_polygons(result)]
    if truth is None:
        truth = oracle.boolean_area(op, a, b, fill_a, fill_b)
    got = oracle.exact_area_of_output(polygons)
    mismatch = oracle.exact_xor_with_truth(polygons, op, a, b, fill_a, fill_b)
    return abs(got - truth), mismatch, truth


def identity_errors(areas: dict[str, float]) -> dict[str, float]:
    """Residuals of the identities between ``|A|``, ``|B|`` and the four operations.

    ``|A u B| + |A n B| = |A| + |B|``, ``xor = union - intersection`` and
    ``difference = |A| - |A n B|``.
    """
    a, b = areas["a"], areas["b"]
    u, i, d, x = (areas[op] for op in OPS)
    return {
        "union+intersection=a+b": abs(u + i - a - b),
        "xor=union-intersection": abs(x - (u - i)),
        "difference=a-intersection": abs(d - (a - i)),
    }


# ------------------------------------------------------------------ regression fixtures


def load_regressions() -> list[dict[str, Any]]:
    """Every ``tests/fixtures/regressions/*.json`` case, sorted by name."""
    cases = [json.loads(path.read_text()) for path in sorted(FIXTURES.glob("*.json"))]
    for case in cases:
        missing = {"name", "source", "op", "a", "b", "fill_a", "fill_b", "why"} - set(case)
        assert not missing, f"{case.get('name')}: missing {sorted(missing)}"
    return cases


def dump_regression(case: dict[str, Any]) -> Path:
    """Write a regression case as ``tests/fixtures/regressions/<name>.json``: one key a
    line, each operand on one line, floats as their shortest round-trip repr."""
    path = FIXTURES / f"{case['name']}.json"
    keys = ("name", "source", "op", "a", "b", "fill_a", "fill_b", "why")
    lines = [f"  {json.dumps(k)}: {json.dumps(case[k])}" for k in keys]
    lines += [f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in case.items() if k not in keys]
    path.write_text("{\n" + ",\n".join(lines) + "\n}\n")
    return path
