"""geom's whole call against skia-pathops' at equal error: per case, the coarsest
tolerance (four steps a decade) at which geom's area error is at most skia-pathops', then
both timed in turn in one process (median of rounds), so load on a shared machine moves
both alike.

    .venv/bin/python -m benchmarks.curves_equal_error --rounds 7

The error is as in :mod:`benchmarks.curves_bench` (the closed-form lens for two discs;
geom at ``1e-12`` of the size elsewhere).
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import geom
from benchmarks.curves_bench import case_size, skia_area, skia_path
from benchmarks.curves_cases import cases


def equal_error(rounds: int) -> list[dict[str, Any]]:
    """Per case: skia-pathops' time and error, and geom's at the coarsest tolerance that
    reaches that error (``None`` when none of ``1e-6 … 1e-11`` of the size does)."""
    import pathops

    out = []
    for case in cases():
        a, b = geom.path(case.a), geom.path(case.b)
        size = case_size(a, b)
        exact = case.exact_intersection
        if exact is None:
            exact = geom.curves.boolean("intersection", a, b, tolerance=size * 1e-12).shape.area

        def skia(case: Any = case) -> Any:
            return pathops.op(skia_path(case.a), skia_path(case.b), pathops.PathOp.INTERSECTION)

        skia_error = abs(skia_area(skia()) - exact)
        found = None
        for step in range(21):
            tolerance = size * 1e-6 * 10 ** (-step / 4)
            outcome = geom.curves.boolean("intersection", a, b, tolerance=tolerance)
            if abs(outcome.shape.area - exact) <= skia_error:
                found = (tolerance, outcome)
                break
        row: dict[str, Any] = {"name": case.name, "skia_error": skia_error}
        if found is None:
            out.append(row)
            continue
        tolerance, outcome = found

        def ours(tolerance: float = tolerance, case: Any = case) -> Any:
            return geom.curves.boolean(
                "intersection", geom.path(case.a), geom.path(case.b), tolerance=tolerance
            )

        times: dict[str, list[float]] = {"skia": [], "geom": []}
        for k in range(rounds):
            for name in ("skia", "geom") if k % 2 == 0 else ("geom", "skia"):
                start = time.perf_counter()
                (skia if name == "skia" else ours)()
                times[name].append(time.perf_counter() - start)
        row.update(
            {
                "tolerance": tolerance / size,
                "error": abs(outcome.shape.area - exact),
                "chords": outcome.report.segments,
                "skia_ms": statistics.median(times["skia"]) * 1e3,
                "geom_ms": statistics.median(times["geom"]) * 1e3,
            }
        )
        out.append(row)
    return out


def table(rows: list[dict[str, Any]]) -> str:
    """The rows as a markdown table.

    >>> table([{"name": "x", "skia_error": 1e-5}]).splitlines()[-1]
    '| x | 1.0e-05 | not reached | | | | | |'
    """
    lines = [
        "| case | skia error | geom tolerance (of size) | geom error | chords | skia ms "
        "| geom ms | geom / skia |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "geom_ms" not in r:
            lines.append(f"| {r['name']} | {r['skia_error']:.1e} | not reached | | | | | |")
            continue
        lines.append(
            f"| {r['name']} | {r['skia_error']:.1e} | {r['tolerance']:.1e} | {r['error']:.1e} "
            f"| {r['chords']} | {r['skia_ms']:.2f} | {r['geom_ms']:.2f} "
            f"| {r['geom_ms'] / r['skia_ms']:.2f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args(argv)
    print(table(equal_error(args.rounds)))


if __name__ == "__main__":
    main()
