"""Robustness report: the stress families of ``benchmarks/stress_cases.py`` through geom,
shapely (GEOS) and manifold3d (Clipper2), and the bad-input list; writes
``docs/robustness.md`` and ``docs/robustness.png``.

Run from the repository root::

    .venv/bin/python benchmarks/robustness.py            # the full report (a few minutes)
    .venv/bin/python benchmarks/robustness.py --quick    # fewer cases, to try it out

Two tiers:

- *exact*: every family at the sizes the rational oracle affords, many cases each;
  each engine's area is compared with the exact area of the true result (bound of
  ``benchmarks/checks.py``: ``max(1e-12 max(|T|, 1e-3 s^2), 2 P u)``, where u is geom's
  rounding step for geom (``checks.rounding_unit``: the grid unit, or the float64 spacing
  of the largest result coordinate) and the float64 resolution ``2^-53 max|x|`` for the
  others);
- *large*: the benchmark sizes (10^4 squares, 10^4 edges through one point, 10^5-vertex
  circles, ...); no oracle, so each engine's own area identities
  (``|A u B| + |A n B| = |A| + |B|`` and two more) and its distance from geom's area.

Every output is checked for validity with shapely (GEOS) and, for geom, with its own
validator (RFC 7946 winding). Operands are given to every engine as they are, in
polygon-structure terms: shapely reads the GeoJSON, manifold3d gets every ring
oriented by its signed area (shells counter-clockwise, holes clockwise) under the
non-zero fill rule. manifold3d rounds to a fixed absolute precision (about 1e-8) in
64-bit integers, so it is run twice: on the raw coordinates, as a user would, and
"centred", mapped into ``[-1, 1]^2`` first (a favour) and its output mapped back.
The 3D family is given to the 2D engines projected into geom's plane frame.
"""

from __future__ import annotations

import argparse
import math
import platform
import subprocess
import sys
import time
import warnings
from collections import defaultdict
from dataclasses import dataclass, field
from importlib.metadata import version
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import shapely  # noqa: E402
from shapely.geometry import shape as to_shapely  # noqa: E402

import geom  # noqa: E402
from benchmarks import (  # noqa: E402
    checks,
    cross_sections,
    oracle,
    touching_cases,
)
from benchmarks import stress_cases as sc  # noqa: E402
from benchmarks.bad_input_cases import BAD_INPUTS  # noqa: E402
from benchmarks.cross_sections import cross_section  # noqa: E402

ENGINES = ("geom", "shapely", "manifold3d", "manifold3d centred")
OPS = checks.OPS
SHAPELY_OPS = {
    "union": shapely.union,
    "intersection": shapely.intersection,
    "difference": shapely.difference,
    "xor": shapely.symmetric_difference,
}


@dataclass
class Outcome:
    """One engine's answer to one operation of one case."""

    area: float | None = None  # None: an exception
    valid: bool = True
    problem: str = ""
    seconds: float = 0.0


@dataclass
class Tally:
    """Per engine and family: what went wrong, over all cases and operations."""

    runs: int = 0
    exceptions: int = 0
    invalid: int = 0
    over_bound: int = 0
    worst: float = 0.0  # largest relative area error (or identity residual)
    seconds: float = 0.0
    examples: list[str] = field(default_factory=list)

    def note(self, text: str) -> None:
        if not self.examples:
            self.examples.append(text)


# ------------------------------------------------------------------ engines


# The validator's part (its figure is `python -m tests.validity_cases`'s output).
ORIGINALS_SECTION = [
    "- Vertices finer than the grid unit (an ulp below it: 0.1 beside 1e6, 0.123456789 "
    "beside 180) are computed on the grid and given back as the caller sent them "
    "(`overlay/originals.rs`): an answer vertex at the grid point of an input vertex is "
    "that vertex bit for bit. `tests/test_originals.py` checks it as hypothesis "
    "properties on arbitrary floats in [-1, 1]^2 beside a triangle reaching (180, 89), "
    "with every answer judged by geom's validator and shapely: `union(A, A)` is A, the "
    "input vertices no crossing touches come back in every operation, and "
    "`union(result, result)` and `union(result, empty)` are `result`. The check is local "
    "(`overlay/nearby.rs`): a restored vertex moved by at most half a unit per axis, so "
    "only an edge incident to one, against an edge whose box is within a unit of it, can "
    "change a relation; every orientation sign of such a pair must be the grid answer's, "
    "and only the vertices of a test whose sign changed (a vertex a fraction of a unit "
    "across an edge it nearly touched) keep their grid values (where such pairs are too "
    "many to find by boxes, long restored spikes among many, the exact validator judges "
    "the whole answer instead). Exact inputs pay nothing: "
    "grid conversion notes rounding as it snaps, and nothing is kept or checked. Under a "
    "caller's `grid_size` the answer is snapped to that grid, as asked. The cost where "
    "it fires is in `benchmarks/notes.md` (`python -m benchmarks.originals_cost`).",
    "- `union(R, part)` is `R`, also where `R = A u B` has rounded crossings: the noder "
    "is snap rounding whose hot pixels are every vertex as well as every rounded crossing"
    " (Hobby's scheme; GEOS's `SnapRoundingNoder` puts every vertex in its pixel index "
    "too; `noding/hot_pixels.rs`). The crossing x of an edge e of A with an edge f of B "
    "is not a float64 point, so R's vertex x' is x rounded, and R's boundary runs from "
    "e's start to x', off e by under a unit. Overlaying R with A again, e passes through "
    "the cell of x' (x is in it), so e is cut at x', a vertex of R, and its crossing with"
    " R's edge from x' is not made (e's pieces meet that edge at x' and nowhere else): "
    "e's pieces coincide with R's edges, and the answer is R bit for bit. "
    "`tests/test_hot_pixels.py` checks `union(R, A) = union(R, B) = intersection(R, R) = "
    "R` as hypothesis properties on random triangles in [-1, 1]^2 and on fine star rings "
    "beside a far triangle, and on a seeded sample of 150 unions with rounded crossings, "
    "every answer judged by geom's validator and shapely (on the noder before, 232 of 600"
    " such unions came back changed; now none of 1,800 in three seeds). How it holds: "
    "every pair of edges the noder compares (their boxes meet) is also tested for one "
    "passing through the open cell of an end of the other (a one-product filter, then the"
    " exact test on the cell's corners); a vertex whose cell an edge passes through is in"
    " that edge's box and in the boxes of the edges ending at it, so the pair is among "
    "those compared, and the bisection inside a pair of chains passes over a run of edges"
    " only when it lies farther than the widest cell beside an edge's line. Cells are "
    "open: a line through a cell's corner only does not snap to it (two diagonals through"
    " the common corner of four cells would otherwise cut each other at their ends "
    "without end). The first pass's certificate counts a fragment passing through the "
    "cell of a near edge's end as a contact, so such fragments get a full pass. Not "
    "snapped: a ring's own neighbouring edges (a spike narrower than a cell stays a "
    "spike); collinear edges (their overlap cuts them at each other's ends); and pairs "
    "the sweep settles without comparing edges: two single edges of different rings with "
    "one common end, and two chains one after the other in x that meet only on one "
    "vertical line, where an edge leaving that line steeply within half a unit of the "
    "other chain's end is not cut there. What this changes elsewhere: an edge passing "
    "within half a unit of another ring's vertex now bends through it, as snap rounding "
    "does; the cost is in `benchmarks/notes.md`.",
]

VALIDATOR_SECTION = [
    "## Validator",
    "",
    (
        "`geom.validate` (kernel: `crates/geom-kernel/src/validate/`) checks every OGC Simple "
        "Features rule for Polygon and MultiPolygon, the set GEOS's `IsValidOp` checks, and "
        "reports every problem it finds, each with a machine-readable `kind`:"
    ),
    "",
    "| rule | `kind` | GEOS's reason |",
    "|---|---|---|",
    (
        "| a ring has at least 3 distinct points | `too_few_points` | Too few points in "
        "geometry component |"
    ),
    (
        "| a GeoJSON ring is closed (with `rfc7946=True`; otherwise an open ring is read as "
        "closed) | `not_closed` | (shapely closes rings) |"
    ),
    (
        "| coordinates are finite (the Python readers refuse them first) | `non_finite` | "
        "Invalid Coordinate |"
    ),
    (
        "| a ring does not cross, overlap, fold back on or enclose no area | "
        "`self_intersection` | Self-intersection |"
    ),
    (
        "| a ring does not touch itself (a repeated vertex, a vertex on its own edge) | "
        "`self_touch` | Ring Self-intersection |"
    ),
    (
        "| the rings of a polygon do not cross or overlap, also not at a shared point | "
        "`rings_intersect` | Self-intersection |"
    ),
    "| every hole lies inside its shell | `hole_outside_shell` | Hole lies outside shell |",
    "| no hole lies inside another | `nested_holes` | Holes are nested |",
    "| the interior is connected | `disconnected_interior` | Interior is disconnected |",
    "| no polygon lies inside another (outside its holes) | `nested_shells` | Nested shells |",
    "| polygons do not overlap | `overlap` | Self-intersection |",
    "| polygons meet at points only, never along an edge | `shared_edge` | Self-intersection |",
    (
        "| RFC 7946 winding (with `rfc7946=True`) | `shell_clockwise`, `hole_counter_clockwise` "
        "| — |"
    ),
    "",
    (
        "- Exactness: every decision is taken on the float64 coordinates as given, with no grid "
        "and no rounding. Orientations are Shewchuk's exact expansions (a float filter, then "
        "`two_sum` / `two_product` sums whose sign is that of their largest part); equal points "
        "are equal doubles; where a ring passes through another ring's vertex the angular order "
        "of the four edges there is taken exactly too. To keep every product's error term "
        "exact, all coordinates are first multiplied by one power of two, which changes no sign "
        "and no equality, so that their nonzero magnitudes lie in `[2^-430, 2^500]`. Input "
        "whose nonzero magnitudes span more than `2^930` (say `1e-300` beside `1e300`) fits no "
        "such scale: it is refused with an `InvalidGeometryError` that says so, never judged "
        "approximately. Deciding it would need arbitrary-precision integers of up to 2,100 "
        "bits; no result of geom and no real data set comes near. Only the location a problem "
        "names for a crossing (`near [x, y]`) is rounded."
    ),
    (
        "- Rules, as GEOS has them: a sweep over the edges (by least x, pairs whose boxes meet) "
        "classifies each meeting exactly: a crossing, an overlap along a stretch, or a touch at "
        "a point; consecutive edges of a ring may only share their vertex. A touch between two "
        "rings is then examined at its node: if one ring's neighbours there lie on both sides "
        "of the other's two edges, the rings cross. The touches that remain link each ring to "
        "its touch points within its polygon; a cycle in that graph (union-find) means the "
        "interior is disconnected. For polygons whose rings do not cross, one vertex of each "
        "ring off the other ring's boundary locates it exactly (crossing number): holes in "
        "their shell, holes in holes, shells in other shells but not in one of their holes."
    ),
    (
        "- Complexity: sorting and the sweep are `O(n log n + m)` for `m` pairs of edges whose "
        "boxes meet (consecutive edges and edges that come close; quadratic only for many long "
        "edges stacked over one another); the graph is linear; a location costs the size of the "
        "ring located in, and only rings whose boxes nest are located in one another, so a "
        "polygon with `h` holes costs `O(h * shell)` at worst."
    ),
    (
        "- Every problem is listed (n squares in a row sharing edges: n - 1 shared edges); "
        "`max_problems` (CLI `--max-problems N`) stops the listing and says how many more there "
        'were (`Problems.more`, "and N more").'
    ),
    (
        "- Agreement with GEOS: `tests/validity_cases.py` generates 20,000 seeded polygons and "
        "multipolygons (templates for every rule, random rings on a small grid, star-shaped and "
        "shuffled rings, fine coordinates beside large ones and vertices one ulp off an edge, "
        "placed at random offsets and scales, exactly or with rounding): 20000 cases, 20000 "
        "agree (verdict and reason class) — 9370 Self-intersection, 6899 valid, 1237 Ring "
        "Self-intersection, 665 Too few points, 656 Interior is disconnected, 619 Hole lies "
        "outside shell, 386 Nested shells, 168 Holes are nested. Command: `.venv/bin/python -m "
        "tests.validity_cases`; the test is `tests/test_validity_agreement.py`."
    ),
    "",
]


def _rings(geometry: dict[str, Any]) -> list[np.ndarray]:
    polygons = (
        geometry["coordinates"] if geometry["type"] == "MultiPolygon" else [geometry["coordinates"]]
    )
    out = []
    for poly in polygons:
        for r, ring in enumerate(poly):
            pts = np.asarray(ring, dtype=np.float64).reshape(-1, 2)
            if len(pts) > 1 and (pts[0] == pts[-1]).all():
                pts = pts[:-1]
            if len(pts) < 3:
                continue
            if (_signed_area(pts) < 0) == (r == 0):  # shells counter-clockwise, holes clockwise
                pts = pts[::-1]
            out.append(np.ascontiguousarray(pts))
    return out


def run_geom(op: str, a: dict, b: dict) -> tuple[Outcome, geom.Shape | None]:
    start = time.perf_counter()
    try:
        result = checks.run(op, a, b)
    except Exception as error:
        return Outcome(
            None, False, f"{type(error).__name__}: {error}"[:200], time.perf_counter() - start
        ), None
    seconds = time.perf_counter() - start
    found = checks.problems(result)
    return Outcome(result.area, not found, "; ".join(found)[:200], seconds), result


def run_shapely(op: str, a: dict, b: dict) -> Outcome:
    start = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ga, gb = to_shapely(a), to_shapely(b)
            result = SHAPELY_OPS[op](ga, gb)
    except Exception as error:
        return Outcome(
            None, False, f"{type(error).__name__}: {error}"[:200], time.perf_counter() - start
        )
    seconds = time.perf_counter() - start
    valid = bool(shapely.is_valid(result))
    return Outcome(
        float(result.area), valid, "" if valid else shapely.is_valid_reason(result)[:200], seconds
    )


def _signed_area(ring: np.ndarray) -> float:
    """Shoelace area about the first vertex (counter-clockwise positive)."""
    x, y = ring[:, 0] - ring[0, 0], ring[:, 1] - ring[0, 1]
    return float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)) / 2


def _nest(rings: list[np.ndarray]) -> shapely.Geometry:
    """Oriented rings (manifold's output) as a MultiPolygon: each hole in the smallest
    shell that contains one of its vertices."""
    shells, holes = [], []
    for ring in rings:
        if len(ring) < 3:
            continue
        (shells if _signed_area(ring) > 0 else holes).append(ring)
    polygons = [shapely.Polygon(s) for s in shells]
    tree = shapely.STRtree(polygons)
    inner: dict[int, list[np.ndarray]] = defaultdict(list)
    for hole in holes:
        point = shapely.Point(hole[0])
        candidates = [i for i in tree.query(point) if polygons[i].covers(point)]
        if candidates:
            inner[min(candidates, key=lambda i: polygons[i].area)].append(hole)
    return shapely.MultiPolygon([shapely.Polygon(s, inner[i]) for i, s in enumerate(shells)])


def run_manifold(op: str, a: dict, b: dict, centred: bool) -> Outcome:
    ra, rb = _rings(a), _rings(b)
    factor, centre = 1.0, np.zeros(2)
    if centred:
        points = np.concatenate(ra + rb) if ra or rb else np.zeros((1, 2))
        low, high = points.min(axis=0), points.max(axis=0)
        centre = (low + high) / 2
        factor = max(float((high - low).max()) / 2, 1e-300)
        ra = [(r - centre) / factor for r in ra]
        rb = [(r - centre) / factor for r in rb]
    start = time.perf_counter()
    try:
        result = cross_sections.boolean(op, cross_section(ra), cross_section(rb))
        rings = [np.asarray(r) * factor + centre for r in result.to_polygons()]
        # the area of the rings handed back (mapped back from [-1, 1]^2 when centred),
        # as for geom and shapely: the answer a user gets, in float64 where it lies
        area = sum(_signed_area(r) for r in rings)
    except Exception as error:
        return Outcome(
            None, False, f"{type(error).__name__}: {error}"[:200], time.perf_counter() - start
        )
    seconds = time.perf_counter() - start
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        nested = _nest(rings)
        valid = bool(shapely.is_valid(nested))
    return Outcome(area, valid, "" if valid else shapely.is_valid_reason(nested)[:200], seconds)


def run_all(op: str, a: dict, b: dict) -> tuple[dict[str, Outcome], geom.Shape | None]:
    g, result = run_geom(op, a, b)
    return {
        "geom": g,
        "shapely": run_shapely(op, a, b),
        "manifold3d": run_manifold(op, a, b, centred=False),
        "manifold3d centred": run_manifold(op, a, b, centred=True),
    }, result


# ------------------------------------------------------------------ tiers


def _plane_inputs(c: sc.StressCase) -> tuple[dict, dict]:
    """2D operands for every engine: as they are, or a 3D case projected into geom's plane."""
    if c.dimension == 2:
        return c.a, c.b
    frame = geom.union(c.a, c.b, on_degenerate="ignore").frame
    return checks.projected(c.a, c.b, frame)


def _resolution(a: dict, b: dict) -> float:
    """float64 resolution of the operands: 2^-53 of the largest coordinate."""
    largest = max((float(np.abs(r).max()) for r in _rings(a) + _rings(b)), default=1.0)
    return math.ldexp(largest, -53)


INPUTS_VALID: dict[tuple[str, str], list[int]] = defaultdict(lambda: [0, 0])
"""Per (tier, family): [cases whose operands are both valid for GEOS, cases]."""


def _count_valid_inputs(tier: str, family: str, a: dict, b: dict) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        valid = all(bool(shapely.is_valid(to_shapely(g))) for g in (a, b))
    INPUTS_VALID[tier, family][0] += valid
    INPUTS_VALID[tier, family][1] += 1


def exact_tier(cases_per_size: int, quick: bool) -> tuple[dict, dict]:
    """Tallies per (family, engine) against the oracle; and the data of the figure."""
    tallies: dict[tuple[str, str], Tally] = defaultdict(Tally)
    figure: dict[str, list[tuple[float, str, float]]] = defaultdict(list)
    for family, spec in sc.FAMILIES.items():
        sizes = [s for s in spec.test_sizes if s <= spec.oracle_limit] or [spec.test_sizes[0]]
        count = max(2, cases_per_size // 3) if quick else cases_per_size
        if family in ("near_collinear", "huge_offset"):
            count = max(count, 10 if quick else 20)  # the figure wants every angle / offset
        for size in sizes[:1] if quick else sizes:
            for index in range(count):
                c = sc.case(family, index, size)
                a, b = _plane_inputs(c)
                _count_valid_inputs("exact", family, a, b)
                truths = oracle.boolean_areas(a, b)
                s = checks.side(a, b)
                perimeter = sc.perimeter(a) + sc.perimeter(b)
                resolution = _resolution(a, b)
                for op in OPS:
                    outcomes, result = run_all(op, a, b)
                    truth = float(truths[op])
                    for engine, outcome in outcomes.items():
                        unit = (
                            (checks.rounding_unit(result) or resolution)
                            if engine == "geom" and result
                            else resolution
                        )
                        error = _score(tallies[family, engine], outcome, truth, s, perimeter, unit,
                                       f"{c.id} {op}")  # fmt: skip
                        wanted = family == "near_collinear" or c.label.startswith("offset")
                        if error is not None and wanted:
                            figure[family].append((_parameter(c), engine, error))
    return tallies, figure


def _parameter(c: sc.StressCase) -> float:
    """The x of the figure: the rotation angle, or the offset / extent (from the label)."""
    return abs(float(c.label.split()[1].rstrip(",")))


def _score(
    tally: Tally,
    outcome: Outcome,
    truth: float,
    s: float,
    perimeter: float,
    unit: float,
    where: str,
) -> float | None:
    tally.runs += 1
    tally.seconds += outcome.seconds
    if outcome.area is None:
        tally.exceptions += 1
        tally.note(f"{where}: {outcome.problem}")
        return None
    if not outcome.valid:
        tally.invalid += 1
        tally.note(f"{where}: invalid ({outcome.problem})")
    error = abs(outcome.area - truth)
    limit = checks.bound(truth, s, perimeter, unit)
    relative = error / max(abs(truth), checks.FLOOR * s * s)
    tally.worst = max(tally.worst, relative)
    if error > limit:
        tally.over_bound += 1
        tally.note(f"{where}: area {outcome.area!r}, exact {truth!r}")
    return relative


def large_tier(cases_per_size: int, quick: bool) -> dict:
    tallies: dict[tuple[str, str], Tally] = defaultdict(Tally)
    for family, spec in sc.FAMILIES.items():
        sizes = spec.bench_sizes[:1] if quick else spec.bench_sizes
        for size in sizes:
            for index in range(cases_per_size):
                c = sc.case(family, index, size)
                a, b = _plane_inputs(c)
                _count_valid_inputs("large", family, a, b)
                s = checks.side(a, b)
                perimeter = sc.perimeter(a) + sc.perimeter(b)
                per_engine: dict[str, dict[str, Outcome]] = defaultdict(dict)
                geom_unit = 0.0
                for op in OPS:
                    outcomes, result = run_all(op, a, b)
                    geom_unit = max(geom_unit, checks.rounding_unit(result) if result else 0.0)
                    for engine, outcome in outcomes.items():
                        per_engine[engine][op] = outcome
                for operand in ("a", "b"):  # each engine's own |A| and |B|
                    g = a if operand == "a" else b
                    outcomes, _ = run_all("union", g, {"type": "MultiPolygon", "coordinates": []})
                    for engine, outcome in outcomes.items():
                        per_engine[engine][operand] = outcome
                resolution = _resolution(a, b)
                for engine, answers in per_engine.items():
                    tally = tallies[family, engine]
                    for op in OPS:
                        tally.runs += 1
                        tally.seconds += answers[op].seconds
                        if answers[op].area is None:
                            tally.exceptions += 1
                            tally.note(f"{c.id} {op}: {answers[op].problem}")
                        elif not answers[op].valid:
                            tally.invalid += 1
                            tally.note(f"{c.id} {op}: invalid ({answers[op].problem})")
                    areas = {k: v.area for k, v in answers.items()}
                    if any(v is None for v in areas.values()):
                        continue
                    unit = geom_unit if engine == "geom" else resolution
                    limit = checks.bound(max(areas["a"], areas["b"]), s, perimeter, unit)  # type: ignore[type-var]
                    residual = max(checks.identity_errors(areas).values())  # type: ignore[arg-type]
                    scale = max(areas["a"], areas["b"], checks.FLOOR * s * s)  # type: ignore[type-var]
                    tally.worst = max(tally.worst, residual / scale)
                    if residual > limit:
                        tally.over_bound += 1
                        tally.note(f"{c.id}: identity residual {residual:.3g} > {limit:.3g}")
    return tallies


# ------------------------------------------------------------------ extras


def bad_input_rows() -> list[tuple[str, str, str, str]]:
    rows = []
    for case in BAD_INPUTS:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                case.call()
            rows.append((case.category, case.shown, "(no error)", ""))
        except Exception as error:
            rows.append((case.category, case.shown, type(error).__name__, str(error)))
    return rows


def cargo_fuzz(seconds: int) -> str:
    if seconds <= 0:
        return "not run for this report (`--cargo-fuzz-seconds N` runs it)"
    command = ["cargo", "+nightly", "fuzz", "run", "boolean", "--", f"-max_total_time={seconds}"]
    done = subprocess.run(
        command, cwd=ROOT / "crates" / "geom-kernel", capture_output=True, text=True, check=False
    )
    lines = (done.stdout + done.stderr).splitlines()
    if "no such command: `fuzz`" in done.stderr:
        return "not run: cargo-fuzz is not installed (`cargo install cargo-fuzz`)"
    summary = [line for line in lines if line.startswith("Done ") or "crash" in line.lower()]
    verdict = "no crash, no failed assertion" if done.returncode == 0 else f"exit {done.returncode}"
    return f"{'; '.join(summary[-3:]) or '(no summary line)'}: {verdict}"


def hypothesis_fuzz(examples: int) -> str:
    if examples <= 0:
        return "not run for this report (`--hypothesis-examples N` runs it)"
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/test_fuzz.py"]
    done = subprocess.run(
        command, cwd=ROOT, capture_output=True, text=True, check=False,
        env={**__import__("os").environ, "GEOM_FUZZ_EXAMPLES": str(examples)},
    )  # fmt: skip
    last = [line for line in done.stdout.splitlines() if line.strip()][-1:]
    return f"{examples} random examples per property: {last[0] if last else '(no output)'}"


# ------------------------------------------------------------------ report


def _table(tallies: dict, columns: tuple[str, ...], worst_label: str, tier: str) -> list[str]:
    header = (
        "| family (operations; cases with GEOS-valid input) | "
        + " | ".join(f"{e}: exc / invalid / over bound / {worst_label}" for e in columns)
        + " |"
    )
    lines = [header, "|---|" + "---|" * len(columns)]
    for family in sc.FAMILIES:
        cells = []
        for engine in columns:
            t = tallies.get((family, engine))
            if t is None or t.runs == 0:
                cells.append("-")
                continue
            cells.append(f"{t.exceptions} / {t.invalid} / {t.over_bound} / {t.worst:.1e}")
        runs = tallies[(family, "geom")].runs
        valid, total = INPUTS_VALID[tier, family]
        lines.append(f"| {family} ({runs}; {valid}/{total}) | " + " | ".join(cells) + " |")
    return lines


def _totals(tallies: dict) -> list[str]:
    lines = [
        "| engine | runs | exceptions | invalid outputs | over the bound |",
        "|---|---|---|---|---|",
    ]
    for engine in ENGINES:
        ts = [t for (f, e), t in tallies.items() if e == engine]
        lines.append(
            f"| {engine} | {sum(t.runs for t in ts)} | {sum(t.exceptions for t in ts)} | "
            f"{sum(t.invalid for t in ts)} | {sum(t.over_bound for t in ts)} |"
        )
    return lines


def _examples(tallies: dict) -> list[str]:
    lines = []
    for (family, engine), t in sorted(tallies.items()):
        for example in t.examples:
            lines.append(f"- {engine}, {family}: `{example}`")
    return lines


def _where_it_failed(tallies: dict, tier: str) -> list[str]:
    lines = []
    for engine in ENGINES:
        parts = []
        for what, attribute in (
            ("exceptions", "exceptions"),
            ("invalid outputs", "invalid"),
            ("errors over the bound", "over_bound"),
        ):
            found = [
                f"{family} {getattr(tallies[family, engine], attribute)}"
                for family in sc.FAMILIES
                if getattr(tallies[family, engine], attribute)
            ]
            if found:
                parts.append(f"{what} in {', '.join(found)}")
        lines.append(f"- {tier} tier, {engine}: {'; '.join(parts) if parts else 'none'}.")
    return lines


def _seconds(tallies: dict) -> list[str]:
    lines = ["| family | " + " | ".join(ENGINES) + " |", "|---|" + "---|" * len(ENGINES)]
    for family in sc.FAMILIES:
        cells = [f"{tallies[(family, e)].seconds:.2f}" for e in ENGINES]
        lines.append(f"| {family} | " + " | ".join(cells) + " |")
    return lines


def plot(figure: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    titles = {
        "near_collinear": ("B = A rotated by an angle about a vertex", "rotation angle (rad)"),
        "huge_offset": ("stars of extent 1 at an offset", "offset"),
    }
    markers = {"geom": "o", "shapely": "s", "manifold3d": "^", "manifold3d centred": "v"}
    floor = 1e-18
    for ax, family in zip(axes, ("near_collinear", "huge_offset"), strict=True):
        by_engine: dict[str, dict[float, float]] = defaultdict(dict)
        for x, engine, error in figure.get(family, []):
            by_engine[engine][x] = max(by_engine[engine].get(x, 0.0), error)
        for engine in ENGINES:
            points = sorted(by_engine[engine].items())
            if points:
                xs, ys = zip(*points, strict=True)
                ax.plot(xs, [max(y, floor) for y in ys], marker=markers[engine], label=engine)
        ax.axhline(1e-12, color="grey", linestyle="--", linewidth=0.8, label="1e-12")
        if family == "huge_offset":  # what float64 output can resolve there: an ulp per unit
            xs = sorted({x for x, _, _ in figure.get(family, [])})
            ax.plot(xs, [math.ldexp(x, -52) for x in xs], color="grey", linestyle=":",
                    label="float64 ulp at the offset")  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(titles[family][0])
        ax.set_xlabel(titles[family][1])
        ax.set_ylabel(f"worst relative area error (floored at {floor:g})")
        ax.legend(fontsize=8)
    fig.suptitle("Area error against the exact rational oracle, all four operations")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def write_report(args: argparse.Namespace) -> str:
    started = time.perf_counter()
    exact, figure = exact_tier(args.cases, args.quick)
    large = large_tier(args.large_cases, args.quick)
    bad = bad_input_rows()
    fuzz_rust = cargo_fuzz(args.cargo_fuzz_seconds)
    fuzz_python = hypothesis_fuzz(args.hypothesis_examples)
    # beside the report, which links it by name
    plot(figure, args.output.parent / "robustness.png")
    elapsed = time.perf_counter() - started

    command = "benchmarks/robustness.py " + " ".join(sys.argv[1:])
    out = [
        "# Robustness: stress families, fuzzing and bad input",
        "",
        "<!-- written by benchmarks/robustness.py; do not edit by hand -->",
        "",
        f"Command: `.venv/bin/python {command.strip()}` ({elapsed:.0f} s on "
        f"{platform.machine()}, Python {platform.python_version()}, geom {geom.__version__}, "
        f"shapely {shapely.__version__} (GEOS {shapely.geos_version_string}), manifold3d "
        f"{version('manifold3d')}). The same generators at bounded sizes are "
        "`tests/test_stress.py`; the bound is stated in `benchmarks/checks.py`.",
        "",
        "## The families",
        "",
        "| family | what | exact-tier sizes | large-tier sizes |",
        "|---|---|---|---|",
    ]
    for family, spec in sc.FAMILIES.items():
        exact_sizes = [s for s in spec.test_sizes if s <= spec.oracle_limit] or [spec.test_sizes[0]]
        out.append(f"| {family} | {spec.description} | {', '.join(map(str, exact_sizes))} | "
                   f"{', '.join(map(str, spec.bench_sizes))} |")  # fmt: skip
    out += [
        "",
        "## Exact tier: against the rational oracle",
        "",
        "Per engine: exceptions / invalid outputs / area errors over the bound / worst relative "
        "area error `|area - T| / max(T, 1e-3 s^2)`; in brackets the number of operations run "
        "per engine. The bound is `max(1e-12 max(T, 1e-3 s^2), 2 P u)`, with u geom's rounding "
        "step for geom (its grid unit, or the float64 spacing of its largest result coordinate "
        "where that is coarser) and the float64 resolution of the input (`2^-53 max|x|`) for "
        "the others.",
        "",
        *_totals(exact),
        "",
        *_table(exact, ENGINES, "worst", "exact"),
        "",
        "![area error against the oracle](robustness.png)",
        "",
        "## Large tier: the benchmark sizes",
        "",
        "No oracle: each engine's own identities `|A u B| + |A n B| = |A| + |B|`, "
        "`xor = union - intersection`, `difference = |A| - |A n B|` (worst residual relative to "
        "`max(|A|, |B|, 1e-3 s^2)`), with the same bound.",
        "",
        *_totals(large),
        "",
        *_table(large, ENGINES, "worst identity", "large"),
        "",
        "Seconds per family (all cases, four operations; a robustness run, not a benchmark):",
        "",
        *_seconds(large),
        "",
        "## Examples of failures (the first per engine, family and tier)",
        "",
        *(_examples(exact) + _examples(large) or ["(none)"]),
        "",
        "## What went wrong, where",
        "",
        *_where_it_failed(exact, "exact"),
        *_where_it_failed(large, "large"),
        "",
        "Reading the peers' rows:",
        "",
        "- GEOS (shapely) requires valid OGC input; where a family's inputs are not valid on "
        "purpose (spikes, revisited vertices, self-touching rings, ulp-overlapping "
        "checkerboard squares; the count of valid-input cases is in each row) it may raise "
        "`GEOSException: TopologyException` or answer with another region.",
        "- manifold3d (Clipper2) rounds every coordinate to a fixed absolute precision in "
        "64-bit integers: far from the origin it loses the features; centred into `[-1, 1]^2` it "
        "keeps about 8 digits of the extent, so its area errors are of that order, and features "
        "of a few ulps (`ulp_shift`) are rounded away; its output rings, nested by "
        "containment, are not always a valid multipolygon.",
        "- geom's limits: output coordinates are float64, so far from the origin the error is "
        "that of float64 there (the `2 P u` term of the bound; both geom and GEOS sit on it in "
        "`huge_offset`); 3D results are lifted to float64 points within an ulp of the plane "
        "(validity is checked on the exact answer in the plane); a `grid_size` that is not a "
        "power of two (0.1, 1e-6, `precision=N`) gives the correctly rounded decimals `i / s`, "
        "re-noded once more on a power-of-two grid so that the float64 output is valid "
        "(docs/algorithm.md): coordinates below 2^-7 of their axis maximum move by up to "
        "2^-61 of it there, and where the decimals alone would cross the re-node adds "
        "vertices a few ulps from the grid (`tests/test_grid_size.py` checks at most 64 ulps "
        "of the largest coordinate, and at least 90% of coordinates exactly `i / s`); "
        "many edges "
        "through one vertex cost more than linear time (the `fan` row of the seconds table).",
        "- Small features beside huge coordinates (`tests/test_scale.py`, `focus.rs`): "
        "two cuts, each taken only where it makes the grid finer by more than 2^7 "
        "(otherwise nothing changes). Box-apart groups, for every operation and "
        "`union_all`: the polygons of all operands are split where their boxes' "
        "projections on x or y leave a gap, each group is computed on the grid fitted to "
        "itself, and a polygon whose box meets nothing else passes through as given "
        "(union, xor, difference's `a`) or goes (intersection, difference's `b`); so a "
        "star of size s beside a far part at s / 1e-6 .. s / 1e-12 has, in every "
        "operation, an exact-oracle area error and symmetric difference within 16 P 2^-52 "
        "of the stars' own largest coordinate, and the far part comes back bit for bit. "
        "The intersection focus: an intersection is computed on the grid of a box 2^7 "
        "times its operands' common box (both clipped to it), so a unit square inside a "
        "triangle reaching 1e300 keeps its precision (the intersection is the square, "
        "area 1 by the exact oracle), and parts far from the common box are dropped "
        "before the grid is fitted. Such answers mix magnitudes; `geom.validate` decides "
        "exactly on their float64 coordinates, but refuses (kind `too_wide`) a shape "
        "whose nonzero magnitudes span more than 2^930 (a unit star beside a square at "
        "1e300): the tests then judge the near and far parts apart (their boxes are "
        "apart, so the whole is valid when both are) and the whole with shapely. What "
        "remains: union, difference and xor where the small feature overlaps the huge "
        "operand's box (a small square inside a huge triangle, a small hole in a huge "
        "shell, a small polygon in the notch of a huge L) still use one grid for the "
        "whole answer, fitted to its largest coordinate (small features there round to "
        "2^-60 of it): the splice that would clip the operands to a box around the small "
        "feature and put the huge operand's own boundary back beyond it is not built. An "
        "edge with both ends far beyond the box is cut in float64, so it is placed only "
        "as well as its far ends' ulps allow.",
        "",
        *ORIGINALS_SECTION,
        "",
        *VALIDATOR_SECTION,
        "## Fuzzing",
        "",
        "- cargo-fuzz (`cd crates/geom-kernel && cargo +nightly fuzz run boolean -- "
        f"-max_total_time=N`): {fuzz_rust}. The target is built with debug assertions, "
        "and under `cfg(fuzzing)` the noder certifies the first pass's cuts from its near "
        "pairs on every input with a cut, so each input also checks the certificate and "
        "the snap from the pairs against a full second pass and the search over all chains.",
        "- hypothesis (`GEOM_FUZZ_EXAMPLES=N .venv/bin/python -m pytest -q tests/test_fuzz.py`; "
        f"CI runs 80 derandomized examples per property): {fuzz_python}.",
        "- Every failure found becomes a named case in `tests/fixtures/regressions/` "
        "(`tests/test_regressions.py`), or `tests/fixtures/validator/` for the validator.",
        "",
        "## Bad input",
        "",
        "Input that has no answer raises; the message is what a run of this script printed "
        "(`tests/test_bad_input.py` asserts each one). `GeoJSONError` and "
        "`InvalidGeometryError` are both `ValueError`s and carry `operand`, `path` and (for "
        "geometry) `polygon`, `ring`, `vertex`. Degenerate rings warn by default "
        '(`DegenerateGeometryWarning`) and are dropped; `on_degenerate="raise"` turns that '
        'into the error shown, `"ignore"` drops them quietly.',
        "",
        "| input | call | raises | message |",
        "|---|---|---|---|",
    ]
    for category, shown, error, message in bad:
        text = message.replace("|", "\\|")
        if len(text) > 400:
            text = text[:200] + " … " + text[-150:]
        out.append(f"| {category} | `{shown}` | `{error}` | {text} |")
    return "\n".join(out) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer cases and sizes")
    parser.add_argument(
        "--cases", type=int, default=12, help="cases per family and size (exact tier)"
    )
    parser.add_argument("--large-cases", type=int, default=2, help="cases per size (large tier)")
    parser.add_argument("--cargo-fuzz-seconds", type=int, default=0)
    parser.add_argument("--hypothesis-examples", type=int, default=0)
    parser.add_argument("--output", type=Path, default=ROOT / "docs" / "robustness.md")
    args = parser.parse_args()
    # The validity section is written by benchmarks.touching_cases; keep it.
    report = touching_cases.keep_section(args.output, write_report(args))
    args.output.write_text(report)
    print(f"wrote {args.output} and {args.output.parent / 'robustness.png'}")


if __name__ == "__main__":
    main()
