"""The peer cases (1,509 third-party cases, read from ``$GEOM_PEER_CASES``) and the
rule that judges geom on them.

Shared by ``tests/test_peer_cases.py`` (one test per case) and
``scripts/conformance.py`` (which writes ``docs/conformance.md``), so both apply
the same rule, the one of the corpus' README:

- a case with an expectation E (``expected``, or any of
  ``notes.expected_alternatives``) passes when geom's result R is valid and, for
  some alternative, ``area(R xor E) <= 1e-9 * max(area(R), area(E))`` or
  ``<= 1e-12 * s^2`` (s: the larger side of the operands' bounding box), or, for
  cases on an integer grid (``notes.integer_coordinates`` /
  ``notes.snap_rounded_output``), ``<= 0.5 * (perimeter(R) + perimeter(E))``:
  one grid unit of the peer's snap rounding;
- a case without one passes when all four operations on its operands give valid
  results and the area identities hold: ``|A u B| + |A n B| = |A| + |B|``,
  ``|A - B| = |A| - |A n B|``, ``|A xor B| = |A u B| - |A n B|`` (within
  ``1e-9 * (|A| + |B|) + 1e-12 * s^2``).

Known exceptions live in :data:`KNOWN_EXCEPTIONS`, one dict keyed by case id; the
test marks them strict xfail, the report lists them with their reasons.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import shapely
from shapely.geometry import shape

import geom
from geom.errors import DegenerateGeometryWarning

__all__ = ["CASES_PATH", "KNOWN_EXCEPTIONS", "Verdict", "has_expectation", "judge", "load_cases"]

REPO = Path(__file__).resolve().parent.parent
CASES_PATH = Path(os.environ.get("GEOM_PEER_CASES", REPO / "peer-cases")) / "cases.jsonl"
"""The corpus file: in the folder ``$GEOM_PEER_CASES`` (``scripts/test`` sets it when
the corpus sits beside the checkout), else ``peer-cases/`` in the repository."""

RELATIVE = 1e-9
FLOOR = 1e-12  # of s^2
SNAP_UNIT = 1.0  # the integer grid of the ioverlay expectations

#: Case id -> why geom is allowed to fail it. Every entry is a strict xfail in
#: ``test_peer_cases.py``: when the case starts passing, remove it here.
KNOWN_EXCEPTIONS: dict[str, str] = {}

#: Operation names of the peers' suites, mapped to geom's: (op, swap operands).
#: The normalized file already uses geom's four names; the rest are kept so that
#: a re-normalized file with the source names still reads right.
OP_ALIASES: dict[str, tuple[str, bool]] = {
    "union": ("union", False),
    "intersection": ("intersection", False),
    "intersect": ("intersection", False),
    "difference": ("difference", False),
    "inverseDifference": ("difference", True),
    "difference_ba": ("difference", True),
    "xor": ("xor", False),
}

EMPTY = {"type": "MultiPolygon", "coordinates": []}


def load_cases(path: Path = CASES_PATH) -> list[dict[str, Any]]:
    with path.open(encoding="utf-8") as handle:
        return [json.loads(line) for line in handle if line.strip()]


def expectations(case: dict[str, Any]) -> list[dict[str, Any]]:
    """Every acceptable expected geometry of a case (none when it has no expectation)."""
    alternatives = list(case.get("notes", {}).get("expected_alternatives") or [])
    if case.get("expected") is not None and case["expected"] not in alternatives:
        alternatives.insert(0, case["expected"])
    return alternatives


def has_expectation(case: dict[str, Any]) -> bool:
    return bool(expectations(case))


@dataclass
class Verdict:
    passed: bool
    detail: str
    with_expectation: bool
    warnings: list[str] = field(default_factory=list)
    #: which clause passed: "tight" (1e-9 relative or 1e-12 s^2), "snap" (one grid
    #: unit along the perimeters), "identities"; empty when failed
    clause: str = ""
    #: geom's result for the case's own operation (None when it raised)
    result: geom.Shape | None = None


def _polygonal(geometry: dict[str, Any]) -> shapely.Geometry:
    """Point set of an expected geometry: each part made valid, the parts unioned.

    A MultiPolygon is the union of its parts (the README's semantics). Reading an
    invalid expectation with ``make_valid`` as a whole would instead turn nested
    parts into holes: ``martinez:fatal4:union`` stores a triangle (half of input A)
    as a second part lying inside the first, and only the union reading gives its
    true area.
    """
    polygons = (
        [geometry["coordinates"]] if geometry["type"] == "Polygon" else geometry["coordinates"]
    )
    parts = []
    for rings in polygons:
        if not rings or len(rings[0]) < 4:
            continue
        polygon = shapely.Polygon(rings[0], [r for r in rings[1:] if len(r) >= 4])
        if not polygon.is_valid:
            polygon = shapely.make_valid(polygon)
        parts.extend(
            p
            for p in getattr(polygon, "geoms", [polygon])
            if p.geom_type in ("Polygon", "MultiPolygon") and not p.is_empty
        )
    return shapely.union_all(parts) if parts else shapely.MultiPolygon()


def bounding_side(case: dict[str, Any]) -> float:
    boxes = [
        shape(case[k]).bounds for k in ("a", "b") if case.get(k) and not shape(case[k]).is_empty
    ]
    if not boxes:
        return 1.0
    x0, y0 = min(b[0] for b in boxes), min(b[1] for b in boxes)
    x1, y1 = max(b[2] for b in boxes), max(b[3] for b in boxes)
    return max(x1 - x0, y1 - y0)


def _run(op: str, a: Any, b: Any, fill_rule: str | None, caught: list[str]) -> geom.Shape:
    # Degenerate input rings (fewer than 3 distinct points) are part of some peer
    # suites on purpose; geom drops them with a warning, which is recorded here.
    with warnings.catch_warnings(record=True) as records:
        warnings.simplefilter("always", DegenerateGeometryWarning)
        result = getattr(geom, op)(a, b, fill_rule=fill_rule)
    for record in records:
        if not issubclass(record.category, DegenerateGeometryWarning):
            warnings.warn_explicit(record.message, record.category, record.filename, record.lineno)
        else:
            caught.append(str(record.message))
    return result


def _check_valid(result: geom.Shape, label: str) -> str | None:
    g = result.to_shapely()
    if not shapely.is_valid(g):
        return f"{label}: invalid output ({shapely.is_valid_reason(g)})"
    return None


def judge(case: dict[str, Any]) -> Verdict:
    """Apply the README's rule to geom's answer for one case."""
    op, swap = OP_ALIASES[case["op"]]
    a, b = case["a"], case["b"] if case.get("b") is not None else EMPTY
    if swap:
        a, b = b, a
    rule = case.get("fill_rule")
    notes = case.get("notes", {})
    side = bounding_side(case)
    caught: list[str] = []
    alternatives = expectations(case)

    if alternatives:
        result = _run(op, a, b, rule, caught)
        problem = _check_valid(result, op)
        if problem:
            return Verdict(False, problem, True, caught, "", result)
        r = result.to_shapely()
        snapped = bool(notes.get("integer_coordinates") or notes.get("snap_rounded_output"))
        details = []
        snap_match = None
        for i, expected in enumerate(alternatives):
            e = _polygonal(expected)
            mismatch = shapely.symmetric_difference(r, e).area
            tight = max(RELATIVE * max(r.area, e.area), FLOOR * side * side)
            if mismatch <= tight:
                detail = f"area(R xor E{i}) = {mismatch:.3g} <= {tight:.3g}"
                return Verdict(True, detail, True, caught, "tight", result)
            snap = 0.5 * (r.length + e.length) * SNAP_UNIT
            if snapped and mismatch <= snap and snap_match is None:
                snap_match = f"area(R xor E{i}) = {mismatch:.3g} <= {snap:.3g} (snap rounding)"
            details.append(
                f"E{i}: area(R xor E) = {mismatch:.6g} > {max(tight, snap if snapped else 0):.3g} "
                f"(area R {r.area:.10g}, E {e.area:.10g})"
            )
        if snap_match is not None:
            return Verdict(True, snap_match, True, caught, "snap", result)
        return Verdict(False, "; ".join(details), True, caught, "", result)

    results = {
        name: _run(name, a, b, rule, caught)
        for name in ("union", "intersection", "difference", "xor")
    }
    alone_a = _run("union", a, EMPTY, rule, caught)
    alone_b = _run("union", b, EMPTY, rule, caught)
    problems = [
        p
        for name, r in {**results, "A": alone_a, "B": alone_b}.items()
        if (p := _check_valid(r, name))
    ]
    if problems:
        return Verdict(False, "; ".join(problems), False, caught, "", results[op])
    u, i, d, x = (results[k].area for k in ("union", "intersection", "difference", "xor"))
    area_a, area_b = alone_a.area, alone_b.area
    tolerance = RELATIVE * (area_a + area_b) + FLOOR * side * side
    checks = {
        "|A u B| + |A n B| = |A| + |B|": (u + i, area_a + area_b),
        "|A - B| = |A| - |A n B|": (d, area_a - i),
        "|A xor B| = |A u B| - |A n B|": (x, u - i),
    }
    failed = [
        f"{name}: {lhs!r} vs {rhs!r}"
        for name, (lhs, rhs) in checks.items()
        if not math.isclose(lhs, rhs, rel_tol=0, abs_tol=tolerance)
    ]
    if failed:
        detail = "; ".join(failed) + f" (tolerance {tolerance:.3g})"
        return Verdict(False, detail, False, caught, "", results[op])
    return Verdict(True, "valid, identities hold", False, caught, "identities", results[op])
