"""Time against error on curved shapes: geom (flattening to a tolerance, then the
kernel) against skia-pathops (booleans on the curves themselves, float32 inside),
shapely (circles as ``buffer(quad_segs=...)``) and manifold3d (on geom's
flattening), plus segment counts against kurbo and lyon.

Regenerate ``docs/curves.md``'s figures and tables::

    .venv/bin/python -m benchmarks.curves_bench

(about two minutes; the kurbo/lyon counts need cargo, and are skipped without it).
The error of an answer is ``|area - exact|`` for the intersection of two discs
(closed form) and ``|area - reference|`` elsewhere, the reference being geom at a
tolerance of ``1e-11`` of the size, whose proven area bound is printed with it.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import statistics
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np

import geom
from benchmarks.curves_cases import CurvedCase, cases
from geom.curves import Arc, CubicBezier, CurvedShape, Line, QuadraticBezier, bezier

ROOT = Path(__file__).resolve().parent.parent
RELATIVE = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
"""Tolerances as shares of each case's size (the larger side of its operands' joint box)."""
REFERENCE_FINEST = 1e-8
"""The numpy reference flattening is timed down to this share only (it takes seconds
below)."""


def case_size(a: CurvedShape, b: CurvedShape) -> float:
    """The larger side of the joint box of two curved operands.

    >>> import geom
    >>> case_size(geom.path("M0 0H2V1H0Z"), geom.path("M1 0H3V4H1Z"))
    4.0
    """
    box = a.bounds().union(b.bounds())
    return float(max(box.xmax - box.xmin, box.ymax - box.ymin))


def timed(call: Any, repeats: int) -> tuple[float, Any]:
    """The median wall time of ``repeats`` calls, and the last result."""
    times = []
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def _rings(shape: geom.Shape) -> list[Any]:
    return [ring for polygon in shape.polygons for ring in polygon]


def _rings_vertices(shape: geom.Shape) -> Any:
    """The vertices of a Shape's rings as given (a flattening's chords, one per vertex)."""
    return shape.input_layout.coords


def skia_path(data: str) -> Any:
    """A skia-pathops Path of the same path data (arcs as conics, made quads by skia)."""
    import pathops

    path = pathops.Path()
    for subpath in geom.path(data):
        first = subpath.segments[0]
        path.moveTo(*map(float, first.points_at([0.0])[0]))
        for segment in subpath.segments:
            if isinstance(segment, Arc):
                for cubic in arc_cubics(segment):
                    path.cubicTo(*map(float, cubic.ravel()))
            elif isinstance(segment, Line):
                path.lineTo(*map(float, segment.points[1]))
            elif isinstance(segment, QuadraticBezier):
                path.quadTo(*map(float, segment.points[1:].ravel()))
            elif isinstance(segment, CubicBezier):
                path.cubicTo(*map(float, segment.points[1:].ravel()))
        path.close()
    return path


def arc_cubics(arc: Arc, per_turn: int = 64) -> list[np.ndarray]:
    """An arc as cubics, each's three last control points (skia-pathops 0.9's
    ``conicTo`` loses the control point of every conic after the first, so arcs go to
    skia as cubics: a cubic of a 1/64 turn is within 1e-11 of the radius of its arc)."""
    count = max(1, math.ceil(abs(arc.sweep) / (2 * math.pi) * per_turn))
    step = arc.sweep / count
    k = 4 / 3 * math.tan(step / 4)
    out = []
    for i in range(count):
        t0 = arc.start_angle + i * step
        t1 = t0 + step
        unit = np.array(
            [
                [math.cos(t0), math.sin(t0)],
                [math.cos(t0) - k * math.sin(t0), math.sin(t0) + k * math.cos(t0)],
                [math.cos(t1) + k * math.sin(t1), math.sin(t1) - k * math.cos(t1)],
                [math.cos(t1), math.sin(t1)],
            ]
        )
        c, s = math.cos(arc.rotation), math.sin(arc.rotation)
        axes = np.array([[c * arc.rx, -s * arc.ry], [s * arc.rx, c * arc.ry]])
        out.append((arc.center + unit @ axes.T)[1:])
    return out


def skia_area(path: Any) -> float:
    """The exact area of a skia path of lines, quads and cubics (Green's theorem)."""
    total, start, current = 0.0, None, None
    for verb, points in path:
        name = verb.name
        if name == "MOVE":
            start = current = points[0]
        elif name == "CLOSE":
            if current is not None and start is not None and current != start:
                total += float(bezier([current, start]).area())
            current = start
        else:
            control = [current, *points]
            total += float(bezier(control).area())
            current = points[-1]
    return abs(total)


def run(repeats: int) -> dict[str, Any]:
    import manifold3d
    import pathops
    import shapely

    results: list[dict[str, Any]] = []
    for case in cases():
        a, b = geom.path(case.a), geom.path(case.b)
        size = case_size(a, b)
        exact = case.exact_intersection
        reference_bound = 0.0
        if exact is None:
            outcome = geom.curves.boolean("intersection", a, b, tolerance=size * 1e-12)
            exact = outcome.shape.area
            reference_bound = outcome.report.area_bound
        row: dict[str, Any] = {
            "family": case.family,
            "name": case.name,
            "exact": exact,
            "reference_bound": reference_bound,
            "size": size,
            "engines": {},
        }
        for rel in RELATIVE:
            tol = size * rel

            def geom_call(tol: float = tol, case: CurvedCase = case) -> Any:
                return geom.curves.boolean(
                    "intersection", geom.path(case.a), geom.path(case.b), tolerance=tol
                )

            seconds, outcome = timed(geom_call, repeats)
            area = outcome.shape.area
            # the flattening alone, in the kernel and in the numpy reference (same cuts)
            kernel_flat, _ = timed(
                lambda tol=tol, a=a, b=b: (a.flattened(tol), b.flattened(tol)), repeats
            )
            numpy_flat = None
            if rel >= REFERENCE_FINEST:
                numpy_flat, _ = timed(
                    lambda tol=tol, a=a, b=b: (
                        a.reference_flattened(tol),
                        b.reference_flattened(tol),
                    ),
                    1,
                )
            row["engines"].setdefault("geom", []).append(
                {
                    "tolerance": rel,
                    "seconds": seconds,
                    "error": abs(area - exact),
                    "segments": outcome.report.segments,
                    "coarse": outcome.report.coarse,
                    "bound": outcome.report.area_bound,
                    "flatten_seconds": kernel_flat,
                    "reference_flatten_seconds": numpy_flat,
                }
            )

            def whole_call(tol: float = tol, case: CurvedCase = case) -> Any:
                # the same call with both operands flattened whole (no piece coarse)
                x, y = geom.path(case.a).flatten(tol), geom.path(case.b).flatten(tol)
                return geom.intersection(x, y)

            seconds, answer = timed(whole_call, repeats)
            whole = len(_rings_vertices(a.flatten(tol))) + len(_rings_vertices(b.flatten(tol)))
            row["engines"].setdefault("geom, whole flattening", []).append(
                {
                    "tolerance": rel,
                    "seconds": seconds,
                    "error": abs(answer.area - exact),
                    "segments": whole,
                }
            )

            def manifold_call(tol: float = tol, a: CurvedShape = a, b: CurvedShape = b) -> Any:
                # the same flattening (timed with it), then manifold's boolean
                x = manifold3d.CrossSection([np.asarray(r) for r in _rings(a.flatten(tol))])
                y = manifold3d.CrossSection([np.asarray(r) for r in _rings(b.flatten(tol))])
                return x ^ y

            seconds, section = timed(manifold_call, repeats)
            row["engines"].setdefault("manifold3d (geom's flattening)", []).append(
                {"tolerance": rel, "seconds": seconds, "error": abs(section.area() - exact)}
            )
            if case.family == "circles":
                r = float(case.a.split("A")[1].split()[0])
                d = float(case.b[1:].split()[0]) - r
                segs = max(1, math.ceil(math.pi / (2 * math.acos(max(1 - tol / r, -1))) / 4))

                def shapely_call(segs: int = segs, r: float = r, d: float = d) -> Any:
                    x = shapely.Point(0, 0).buffer(r, quad_segs=segs)
                    y = shapely.Point(d, 0).buffer(r, quad_segs=segs)
                    return x.intersection(y)

                seconds, answer = timed(shapely_call, repeats)
                row["engines"].setdefault("shapely (buffer circles)", []).append(
                    {"tolerance": rel, "seconds": seconds, "error": abs(answer.area - exact)}
                )

        def skia_call(case: CurvedCase = case) -> Any:
            return pathops.op(skia_path(case.a), skia_path(case.b), pathops.PathOp.INTERSECTION)

        seconds, answer = timed(skia_call, repeats)
        row["engines"]["skia-pathops"] = [
            {"tolerance": None, "seconds": seconds, "error": abs(skia_area(answer) - exact)}
        ]
        results.append(row)
    return {"cases": results}


COUNT_CURVES = {
    "quadratic arch": [[0, 0], [50, 100], [100, 0]],
    "quadratic sharp": [[0, 0], [100, 1], [0, 2]],
    "cubic s-curve": [[0, 0], [25, 75], [75, -50], [100, 25]],
    "cubic loop": [[0, 0], [100, 100], [-50, 100], [50, 0]],
    "cubic cusp": [[0, 0], [100, 100], [0, 100], [100, 0]],
    "cubic quarter circle": [[100, 0], [100, 55.23], [55.23, 100], [0, 100]],
}
COUNT_TOLERANCES = [1.0, 0.1, 0.01, 0.001, 0.0001]


def counts() -> dict[str, Any]:
    """Segments per curve and tolerance: geom, and kurbo and lyon when cargo runs."""
    out: dict[str, Any] = {"tolerances": COUNT_TOLERANCES, "curves": {}}
    for name, points in COUNT_CURVES.items():
        curve = bezier(points)
        out["curves"][name] = {"geom": [len(curve.flatten(t)) - 1 for t in COUNT_TOLERANCES]}
    crate = ROOT / "benchmarks" / "curves_counts"
    if shutil.which("cargo"):
        payload = json.dumps(
            {
                "tolerances": COUNT_TOLERANCES,
                "curves": [{"name": n, "points": p} for n, p in COUNT_CURVES.items()],
            }
        )
        done = subprocess.run(
            ["cargo", "run", "--release", "-q"],
            cwd=crate,
            input=payload,
            text=True,
            capture_output=True,
            check=True,
            timeout=900,
        )
        for item in json.loads(done.stdout):
            out["curves"][item["name"]]["kurbo"] = item["kurbo"]
            out["curves"][item["name"]]["lyon"] = item["lyon"]
    return out


def plot(results: dict[str, Any], segment_counts: dict[str, Any], folder: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    families = sorted({row["family"] for row in results["cases"]})
    fig, axes = plt.subplots(1, len(families), figsize=(4 * len(families), 3.6))
    for ax, family in zip(axes, families, strict=True):
        for row in (r for r in results["cases"] if r["family"] == family):
            for engine, runs in row["engines"].items():
                xs = [max(run["error"], 1e-16) for run in runs]
                ys = [run["seconds"] * 1e3 for run in runs]
                style = "o" if len(runs) == 1 else ".-"
                ax.plot(xs, ys, style, label=engine, alpha=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(family)
        ax.set_xlabel("|area error|")
        ax.set_ylabel("ms per intersection")
    handles, labels = axes[0].get_legend_handles_labels()
    seen = dict(zip(labels, handles, strict=True))
    fig.legend(seen.values(), seen.keys(), loc="lower center", ncol=4, fontsize=8)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    fig.savefig(folder / "curves_time_error.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, series in segment_counts["curves"].items():
        for engine, marker in (("geom", "-"), ("kurbo", "--"), ("lyon", ":")):
            if engine in series:
                ax.plot(
                    segment_counts["tolerances"], series[engine], marker, label=f"{name} ({engine})"
                )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("tolerance")
    ax.set_ylabel("segments")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(folder / "curves_segments.png", dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark, write ``docs/curves.json`` and the plots in ``docs/img/``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--output", type=Path, default=ROOT / "docs")
    args = parser.parse_args(argv)
    results = run(args.repeats)
    segment_counts = counts()
    (args.output / "img").mkdir(parents=True, exist_ok=True)
    data = {"time_error": results, "counts": segment_counts}
    (args.output / "curves.json").write_text(json.dumps(data, indent=1))
    plot(results, segment_counts, args.output / "img")
    for row in results["cases"]:
        print(
            row["name"],
            {
                e: [
                    (r["tolerance"], f"{r['seconds'] * 1e3:.2f}ms", f"{r['error']:.1e}")
                    for r in runs
                ]
                for e, runs in row["engines"].items()
            },
        )
    print(summary(data))


def summary(data: dict[str, Any]) -> str:
    """Markdown tables: per case, skia-pathops against geom's fastest answer at equal
    or smaller error; and the segment counts against kurbo and lyon.

    >>> summary({"time_error": {"cases": []}, "counts": {"tolerances": [], "curves": {}}})
    ... # doctest: +ELLIPSIS
    '| case | skia-pathops ...'
    """
    lines = [
        "| case | skia-pathops ms | skia error | geom ms at <= that error | geom tolerance "
        "(of size) | geom / skia time |",
        "|---|---|---|---|---|---|",
    ]
    for row in data["time_error"]["cases"]:
        skia = row["engines"]["skia-pathops"][0]
        good = [r for r in row["engines"]["geom"] if r["error"] <= skia["error"]]
        if good:
            best = min(good, key=lambda r: r["seconds"])
            lines.append(
                f"| {row['name']} | {skia['seconds'] * 1e3:.2f} | {skia['error']:.1e} | "
                f"{best['seconds'] * 1e3:.2f} | {best['tolerance']:.0e} | "
                f"{best['seconds'] / skia['seconds']:.1f} |"
            )
        else:
            lines.append(
                f"| {row['name']} | {skia['seconds'] * 1e3:.2f} | {skia['error']:.1e} | "
                "not reached | | |"
            )
    lines += ["", *per_tolerance(data)]
    counts = data["counts"]
    lines += ["", "| curve | " + " | ".join(f"tol {t:g}" for t in counts["tolerances"]) + " |"]
    lines.append("|---" * (len(counts["tolerances"]) + 1) + "|")
    for name, series in counts["curves"].items():
        cells = []
        for k in range(len(counts["tolerances"])):
            cells.append(
                " / ".join(str(series[e][k]) for e in ("geom", "kurbo", "lyon") if e in series)
            )
        lines.append(f"| {name} (geom / kurbo / lyon) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def per_tolerance(data: dict[str, Any]) -> list[str]:
    """Markdown: per case and tolerance, geom's whole call against skia-pathops' (one
    call, its own float32 error): "beats skia" where geom takes less time at no larger
    error, else which of the two it misses; and the flattening alone in the kernel
    against the numpy reference (the same cuts).

    >>> per_tolerance({"time_error": {"cases": []}})[0]  # doctest: +ELLIPSIS
    '| case | tolerance ...'
    """
    lines = [
        "| case | tolerance (of size) | geom ms | geom error | chords (coarse) | whole flattening "
        "ms (chords) | skia ms | skia error | geom vs skia | flatten ms (kernel / numpy) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in data["time_error"]["cases"]:
        skia = row["engines"]["skia-pathops"][0]
        wholes = row["engines"].get("geom, whole flattening", [])
        for k, run in enumerate(row["engines"]["geom"]):
            whole = (
                f"{wholes[k]['seconds'] * 1e3:.2f} ({wholes[k]['segments']})"
                if k < len(wholes)
                else ""
            )
            faster = run["seconds"] < skia["seconds"]
            good = run["error"] <= skia["error"]
            verdict = (
                "beats skia"
                if faster and good
                else "faster, larger error"
                if faster
                else "slower, error <= skia's"
                if good
                else "slower, larger error"
            )
            numpy_ms = run.get("reference_flatten_seconds")
            flat = (
                f"{run['flatten_seconds'] * 1e3:.2f} / "
                + (f"{numpy_ms * 1e3:.1f}" if numpy_ms is not None else "-")
                if "flatten_seconds" in run
                else ""
            )
            lines.append(
                f"| {row['name']} | {run['tolerance']:.0e} | {run['seconds'] * 1e3:.2f} | "
                f"{run['error']:.1e} | {run.get('segments', '')} ({run.get('coarse', '')}) | "
                f"{whole} | {skia['seconds'] * 1e3:.2f} | {skia['error']:.1e} | "
                f"{verdict} | {flat} |"
            )
    return lines


if __name__ == "__main__":
    main()
