"""geom's whole call against skia-pathops' at equal error: per case and chord mode
(vertices on the curves, or ``balanced``), the coarsest tolerance (four steps a decade)
at which geom's area error is at most skia-pathops', then both timed in turn in one
process (median of rounds), so load on a shared machine moves both alike.

    .venv/bin/python -m benchmarks.curves_equal_error --rounds 7 --chords on_curve,balanced

``--clock cpu`` times the process's CPU time instead of the wall clock: on a shared,
loaded machine a call of a millisecond waits ten for a core, and the wall clock counts
the wait (both calls are single-threaded, so CPU time is their work).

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


def equal_error(
    rounds: int, modes: tuple[str, ...] = ("on_curve",), clock: str = "wall"
) -> list[dict[str, Any]]:
    """Per case and chord mode: skia-pathops' time and error, and geom's at the coarsest
    tolerance that reaches that error (none when no tolerance from ``1e-2`` (balanced) or
    ``1e-6`` (on the curves) of the size down to ``1e-11`` does)."""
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
        for chords in modes:
            row: dict[str, Any] = {"name": case.name, "chords": chords, "skia_error": skia_error}
            found = None
            # balanced chords reach float32-level errors at far coarser tolerances
            first, steps = (2, 37) if chords == "balanced" else (6, 21)
            for step in range(steps):
                tolerance = size * 10 ** (-first - step / 4)
                outcome = geom.curves.boolean(
                    "intersection", a, b, tolerance=tolerance, chords=chords
                )
                if abs(outcome.shape.area - exact) <= skia_error:
                    found = (tolerance, outcome)
                    break
            if found is not None:
                row.update(_timed(case, chords, found, skia, rounds, clock))
                row["tolerance"] /= size
                row["error"] = abs(found[1].shape.area - exact)
            out.append(row)
    return out


def _timed(
    case: Any, chords: str, found: tuple[float, Any], skia: Any, rounds: int, clock: str
) -> dict[str, Any]:
    """Both calls timed in turn, alternating which goes first."""
    tolerance, outcome = found
    now = time.process_time if clock == "cpu" else time.perf_counter

    def ours() -> Any:
        return geom.curves.boolean(
            "intersection",
            geom.path(case.a),
            geom.path(case.b),
            tolerance=tolerance,
            chords=chords,
        )

    times: dict[str, list[float]] = {"skia": [], "geom": []}
    for k in range(rounds):
        for name in ("skia", "geom") if k % 2 == 0 else ("geom", "skia"):
            start = now()
            (skia if name == "skia" else ours)()
            times[name].append(now() - start)
    return {
        "tolerance": tolerance,
        "chords_made": outcome.report.segments,
        "skia_ms": statistics.median(times["skia"]) * 1e3,
        "geom_ms": statistics.median(times["geom"]) * 1e3,
    }


def table(rows: list[dict[str, Any]]) -> str:
    """The rows as a markdown table.

    >>> table([{"name": "x", "chords": "balanced", "skia_error": 1e-5}]).splitlines()[-1]
    '| x | balanced | 1.0e-05 | not reached | | | | | |'
    """
    lines = [
        "| case | vertices | skia error | geom tolerance (of size) | geom error | chords "
        "| skia ms | geom ms | geom / skia |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        head = f"| {r['name']} | {r['chords']} | {r['skia_error']:.1e}"
        if "geom_ms" not in r:
            lines.append(f"{head} | not reached | | | | | |")
            continue
        lines.append(
            f"{head} | {r['tolerance']:.1e} | {r['error']:.1e} "
            f"| {r['chords_made']} | {r['skia_ms']:.2f} | {r['geom_ms']:.2f} "
            f"| {r['geom_ms'] / r['skia_ms']:.2f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument(
        "--chords",
        default="on_curve,balanced",
        help="chord modes to run, comma-separated (on_curve, balanced)",
    )
    parser.add_argument(
        "--clock", choices=("wall", "cpu"), default="wall", help="what a call's time is"
    )
    args = parser.parse_args(argv)
    modes = tuple(m for m in args.chords.split(",") if m)
    for mode in modes:
        geom.curves.flatten.check_chords(mode)
    print(table(equal_error(args.rounds, modes, args.clock)))


if __name__ == "__main__":
    main()
