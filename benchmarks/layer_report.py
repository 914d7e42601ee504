"""The layer section of ``docs/benchmarks.md``: the two layer targets of issue 17 and a
table per task, from the records of :mod:`benchmarks.layer_runs` (``meta["layers"]``).

>>> rows = [
...     {"task": "dissolve", "size": 1000, "features": 1000, "vertices": 9000, "engine": e,
...      "status": "ok", "runs": 1, "op_seconds": [s], "whole_seconds": [s],
...      "pieces": 1, "error": 0.0, "valid": True, "geom_valid": True, "reason": ""}
...     for e, s in (("geom", 0.01), ("manifold3d", 0.04))]
>>> title, passed, lines = verdicts({"layers": rows})[0]
>>> passed, lines[0]
(True, '1000 parcels (9000 vertices): geom 10 ms, manifold3d 40 ms: 0.25x')
"""

from __future__ import annotations

import statistics
from collections import defaultdict
from typing import Any

from benchmarks.layer_engines import TASKS
from benchmarks.measure import log_log_slope

__all__ = ["JUDGED_FROM", "SLOPE_FROM", "section", "tables", "verdicts"]

JUDGED_FROM = 1_000  # parcels: below, a call's fixed costs are most of it
SLOPE_FROM = 300  # parcels: the slopes leave out the sizes where fixed costs dominate
LIMIT = 0.5

Verdict = tuple[str, bool | None, list[str]]


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def _by_size(rows: list[dict[str, Any]], task: str) -> dict[int, dict[str, dict[str, Any]]]:
    out: dict[int, dict[str, dict[str, Any]]] = defaultdict(dict)
    for r in rows:
        if r["task"] == task:
            out[r["size"]][r["engine"]] = r
    return dict(sorted(out.items()))


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.3g} ms"


def _ratio_lines(
    rows: list[dict[str, Any]], task: str, ours: list[str], peer: str
) -> tuple[bool | None, list[str]]:
    """Each of ``ours`` against ``peer``, whole call, per size; judged from JUDGED_FROM."""
    passed: bool | None = None
    lines = []
    for size, group in _by_size(rows, task).items():
        theirs = _median(group.get(peer, {}).get("whole_seconds", []))
        if theirs is None:
            continue
        cells = []
        for name in ours:
            mine = _median(group.get(name, {}).get("whole_seconds", []))
            if mine is None:
                continue
            ratio = mine / theirs
            cells.append(f"{name} {_ms(mine)}")
            judged = size >= JUDGED_FROM
            if judged:
                passed = (passed is not False) and ratio <= LIMIT
            mark = "" if not judged else (" — miss" if ratio > LIMIT else "")
            cells[-1] += f" ({ratio:.2f}x{mark})" if len(ours) > 1 else ""
            last_ratio = ratio
        if not cells:
            continue
        vertices = next(iter(group.values()))["vertices"]
        line = f"{size} parcels ({vertices} vertices): " + ", ".join(cells)
        line += f", {peer} {_ms(theirs)}"
        if len(ours) == 1:
            line += f": {last_ratio:.2f}x" + (
                " — miss" if size >= JUDGED_FROM and last_ratio > LIMIT else ""
            )
        if size < JUDGED_FROM:
            line += " (not judged: below 1000 parcels)"
        lines.append(line)
    return passed, lines


def verdicts(meta: dict[str, Any]) -> list[Verdict]:
    """The two layer targets: (title, passed or None when not measured, lines)."""
    rows = meta.get("layers") or []
    dissolve_passed, dissolve_lines = _ratio_lines(rows, "dissolve", ["geom"], "manifold3d")
    overlay_passed, overlay_lines = _ratio_lines(
        rows, "overlay", ["geom", "geom arrays"], "shapely"
    )
    invalid = [
        f"{r['task']} {r['size']} {r['engine']}: {r['reason']}"
        for r in rows
        if r["engine"].startswith("geom") and (r["valid"] is False or r["geom_valid"] is False)
    ]
    errors = [r["error"] for r in rows if r["engine"].startswith("geom") and r["error"] is not None]
    tail = [
        f"geom's layer answers invalid (shapely or geom's validator): {len(invalid)}"
        + "".join(f"; {line}" for line in invalid[:3])
        + (
            f"; largest area difference from the reference, per key over the layer's area: "
            f"{max(errors):.1g}"
            if errors
            else ""
        )
    ]
    return [
        (
            "Layer dissolve (issue 17): geom.union_all's whole call <= 0.5x manifold3d's "
            f"batch union, from {JUDGED_FROM} parcels",
            dissolve_passed,
            dissolve_lines + (tail if rows else []),
        ),
        (
            "Layer overlay (issue 17): geom.overlay (GeoDataFrames) and geom's array path "
            f"<= 0.5x shapely's vectorized path (STRtree + intersection), from {JUDGED_FROM} "
            "parcels",
            overlay_passed,
            overlay_lines,
        ),
    ]


def _fmt(seconds: float | None) -> str:
    if seconds is None:
        return "—"
    ms = seconds * 1e3
    return f"{ms:.3g}" if ms < 1000 else f"{ms:,.0f}"


def _valid(r: dict[str, Any]) -> str:
    if r["valid"] is None:
        return "—"
    ok = r["valid"] and r["geom_valid"] is not False
    return "yes" if ok else "**no**: " + r["reason"].replace("|", "/")[:48]


def tables(rows: list[dict[str, Any]]) -> list[str]:
    """A table per task (time, ratio to geom, error, validity) and each engine's log-log
    slope of whole-call time against vertices."""
    lines: list[str] = []
    for task in TASKS:
        groups = _by_size(rows, task)
        if not groups:
            continue
        lines += [
            f"### Layers: {task}",
            "",
            "| parcels | vertices | engine | op ms | whole ms | whole / geom | pieces | "
            "error | valid | runs |",
            "|---:|---:|---|---:|---:|---:|---:|---:|---|---:|",
        ]
        points: dict[str, list[tuple[float, float]]] = defaultdict(list)
        for size, group in groups.items():
            geom = _median(group.get("geom", {}).get("whole_seconds", []))
            for name, r in group.items():
                whole = _median(r["whole_seconds"])
                if r["status"] != "ok":
                    lines.append(
                        f"| {size} | {r['vertices']} | {name} | {r['status'][:80]} | | | | | | |"
                    )
                    continue
                if whole is not None and whole > 0 and size >= SLOPE_FROM:
                    points[name].append((r["vertices"], whole))
                ratio = f"{whole / geom:.2f}" if geom and whole is not None else "—"
                error = "—" if r["error"] is None else f"{r['error']:.1e}"
                label = f"**{name}**" if name.startswith("geom") else name
                lines.append(
                    f"| {size} | {r['vertices']} | {label} | {_fmt(_median(r['op_seconds']))} "
                    f"| {_fmt(whole)} | {ratio} | {r['pieces']} | {error} | {_valid(r)} | "
                    f"{r['runs']} |"
                )
        slopes = [
            f"{name} {log_log_slope(xy):.2f}"
            for name, xy in points.items()
            if len({x for x, _ in xy}) >= 2
        ]
        lines.append("")
        if slopes:
            lines += [
                f"Log-log slope of the whole call against vertices, from {SLOPE_FROM} parcels: "
                + ", ".join(slopes),
                "",
            ]
    return lines


def section(meta: dict[str, Any]) -> list[str]:
    """The layers' section of the page (empty when the run did not measure them)."""
    rows = meta.get("layers") or []
    if not rows:
        return []
    return [
        "## Layers: dissolve and overlay",
        "",
        "Generated administrative layers (`benchmarks/layers.py`): parcels on a jittered "
        "grid sharing every border vertex for vertex, with slivers, courtyard holes, kiosks "
        "in the holes (MultiPolygons) and zones by block; districts of a coarser, offset "
        "partition with wavier borders and lakes. *dissolve*: the union of every parcel; "
        "*dissolve by zone*: one union per zone; *overlay*: every parcel intersected with "
        "every district it meets. Whole call from the layers' coordinate arrays to the "
        "pieces' coordinate arrays (`benchmarks/layer_engines.py` says how each engine is "
        "called); *op*: the task alone on native objects; *error*: the largest area "
        "difference from the reference engine's answer (shapely; geopandas for the dissolve "
        "by zone) per key, over the layer's area; *valid*: every piece by shapely, and "
        "geom's by geom's validator too. `python -m benchmarks.layer_runs` runs it alone.",
        "",
        *tables(rows),
    ]
