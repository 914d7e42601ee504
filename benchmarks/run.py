"""The benchmark: every engine on the same seeded inputs, in one process.

Regenerate the committed report (quick mode, under two minutes on 2 cores)::

    .venv/bin/python -m benchmarks.run --quick

and the complete one (all sizes up to 10^6 vertices; tens of minutes)::

    .venv/bin/python -m benchmarks.run --full

Both write ``docs/benchmarks.md``, ``docs/benchmarks.json`` and ``docs/img/*.png``
(``--output DIR`` puts them elsewhere). ``--families``, ``--ops``, ``--engines``,
``--sizes`` (``smallest``, ``quick``, ``full`` or a list of numbers) and ``--repeats``
narrow or widen a run; ``--from-json docs/benchmarks.json`` rewrites the page and plots
from saved results without running anything. :func:`main` is the entry point
(``python -m benchmarks.run --quick``; there is no ``geom bench``: the benchmark needs its
peers and lives in the source tree).

For every case and operation, every engine runs once (its output is checked for area
error and validity), then the other ``--repeats - 1`` timed runs follow, round-robin over
the engines so that noise from other work on the machine spreads over all of them (calls
under 10 ms get more runs, up to 25, as many as take 50 ms). A run slower than
``--budget`` seconds is not repeated (the table says how many runs a median is of); an
engine other than geom whose median time at the previous size (if at least
5 ms), scaled by the size ratio to the power 1.5, predicts more than ten budgets is not
run at the larger size, and nor is one that failed at a smaller size.
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from benchmarks.engines import OPS, Engine, available_engines
from benchmarks.families import FAMILIES, Case
from benchmarks.measure import (
    fresh_peak_memory,
    interleaved_slope,
    memory_supported,
    quality,
    timed_run,
)

__all__ = ["ORACLE_MAX_VERTICES", "Record", "Settings", "main", "run"]

ROOT = Path(__file__).resolve().parent.parent
ORACLE_MAX_VERTICES = 500  # the exact oracle is O((V + X) E) in rationals
# An engine is not run at a size when its time at the previous size, times the size ratio
# to this power, exceeds ten budgets; times below PREDICT_FROM seconds are mostly call
# overhead and predict nothing.
PREDICT_EXPONENT = 1.5
# Short calls get more runs (when --repeats is at least 5): as many as take SHORT_TOTAL
# seconds, at most SHORT_RUNS.
SHORT_TOTAL = 0.05
SHORT_RUNS = 25
# Engines whose time grows too fast to finish the larger cases in a run's time: Skia's
# path ops take seconds at 2 x 10^4 vertices and minutes beyond.
# Peak memory is measured for every engine in full mode, for these in the others (the
# memory target compares geom with shapely).
QUICK_MEMORY_ENGINES = ("geom", "shapely")
VERTEX_CAPS = {"quick": {"skia-pathops": 5_000}, "full": {"skia-pathops": 50_000}}
PREDICT_FROM = 0.005


@dataclass
class Record:
    """One engine on one case and operation."""

    family: str
    size: int
    vertices: int
    op: str
    engine: str
    status: str = "ok"  # "ok", "skipped: why", "failed: error"
    runs: int = 0
    op_seconds: list[float] = field(default_factory=list)
    whole_seconds: list[float] = field(default_factory=list)
    area: float | None = None
    reference: str = ""  # "exact" or "consensus"
    reference_area: float | None = None
    # consensus only: median |area - reference| / (|A| + |B|) of the engines that make the
    # consensus, i.e. how far the reference itself can be trusted
    reference_spread: float | None = None
    error: float | None = None  # |area - reference| / (|A| + |B|)
    valid: bool | None = None
    reason: str = ""
    output_vertices: int | None = None
    peak_bytes: int | None = None

    @property
    def op_median(self) -> float | None:
        return statistics.median(self.op_seconds) if self.op_seconds else None

    @property
    def whole_median(self) -> float | None:
        return statistics.median(self.whole_seconds) if self.whole_seconds else None


@dataclass
class Settings:
    mode: str
    families: list[str]
    ops: list[str]
    engines: list[str]
    sizes: str | list[int]
    repeats: int
    budget: float
    memory: bool
    output: Path
    command: str
    extras: bool = True


def _sizes(family: str, sizes: str | list[int]) -> list[int]:
    spec = FAMILIES[family]
    if sizes == "smallest":
        return [spec.smallest or min(spec.quick[0], spec.full[0])]
    if sizes == "quick":
        return list(spec.quick)
    if sizes == "full":
        return list(spec.full)
    assert isinstance(sizes, list)
    return sorted(sizes)


def _exact_truth(case: Case) -> dict[str, Fraction] | None:
    if case.vertices > ORACLE_MAX_VERTICES:
        return None
    try:
        from benchmarks import oracle
    except ImportError:  # running outside the source tree
        return None
    return oracle.boolean_areas(case.a.to_geojson(), case.b.to_geojson())


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _run_case(
    case: Case,
    engines: list[Engine],
    settings: Settings,
    history: dict[tuple[str, str, str], tuple[int, float]],
    memory: bool,
) -> list[Record]:
    truth = _exact_truth(case)
    if truth is not None:
        scale = float(abs(truth["a"]) + abs(truth["b"]))
    else:
        scale = abs(case.a.area()) + abs(case.b.area())
    records: list[Record] = []
    for op in settings.ops:
        by_engine: dict[str, Record] = {}
        exact_areas: dict[str, Fraction] = {}
        active: list[Engine] = []
        for engine in engines:
            record = Record(case.family, case.size, case.vertices, op, engine.name)
            by_engine[engine.name] = record
            cap = VERTEX_CAPS["full" if settings.mode == "full" else "quick"].get(engine.name)
            if cap is not None and case.vertices > cap:
                record.status = f"skipped: over {cap} vertices (its cap in {settings.mode} mode)"
                continue
            previous = history.get((engine.name, case.family, op))
            if previous is not None and previous[1] < 0:
                record.status = f"skipped: failed at {previous[0]} vertices"
                continue
            if engine.name != "geom" and previous is not None and previous[1] >= PREDICT_FROM:
                vertices, seconds = previous
                predicted = seconds * (case.vertices / vertices) ** PREDICT_EXPONENT
                if predicted > 10 * settings.budget:
                    record.status = (
                        f"skipped: predicted {predicted:.0f} s from {seconds:.2g} s at "
                        f"{vertices} vertices"
                    )
                    continue
            try:
                first = timed_run(engine, op, case.a, case.b)
            except Exception as error:  # an engine's failure is a result, not a crash
                history[(engine.name, case.family, op)] = (case.vertices, -1.0)
                record.status = f"failed: {type(error).__name__}: {error}"[:200]
                continue
            q = quality(first.output, exact=truth is not None)
            record.area, record.valid, record.reason = q.area, q.valid, q.reason
            record.output_vertices = q.vertices
            if q.exact_area is not None:
                exact_areas[engine.name] = q.exact_area
            record.op_seconds, record.whole_seconds = [first.op_seconds], [first.whole_seconds]
            record.runs = 1
            del first
            if record.whole_seconds[0] <= settings.budget:
                active.append(engine)
        # the other timed runs, round-robin (the first run above is the first of them);
        # calls shorter than SHORT_TOTAL / repeats get more runs, up to SHORT_RUNS, so that
        # one preemption on a busy machine cannot move a median of sub-millisecond times
        wanted = {e.name: settings.repeats for e in active}
        if settings.repeats >= 5:  # a median worth steadying (not a one-run smoke test)
            for e in active:
                short = math.ceil(SHORT_TOTAL / by_engine[e.name].whole_seconds[0])
                wanted[e.name] = max(settings.repeats, min(SHORT_RUNS, short))
        for repeat in range(1, max(wanted.values(), default=1)):
            shift = repeat % len(active) if active else 0
            for engine in active[shift:] + active[:shift]:
                if repeat >= wanted[engine.name]:
                    continue
                result = timed_run(engine, op, case.a, case.b)
                record = by_engine[engine.name]
                record.op_seconds.append(result.op_seconds)
                record.whole_seconds.append(result.whole_seconds)
                record.runs += 1
                del result
        # errors: the exact oracle, or the median of the other engines' valid outputs
        finished = [r for r in by_engine.values() if r.area is not None]
        for record in finished:
            if truth is not None:
                record.reference = "exact"
                record.reference_area = float(truth[op])
                record.error = float(abs(exact_areas[record.engine] - truth[op])) / scale
                continue
            others = [r.area for r in finished if r.engine != record.engine and r.valid]
            if not others:
                others = [r.area for r in finished if r.engine != record.engine]
            if not others:
                continue
            record.reference = "consensus"
            record.reference_area = statistics.median(others)  # type: ignore[type-var]
            record.reference_spread = (
                statistics.median(abs(a - record.reference_area) for a in others) / scale
            )
            assert record.area is not None
            record.error = abs(record.area - record.reference_area) / scale
        for record in by_engine.values():
            if record.whole_median is not None:
                history[(record.engine, case.family, op)] = (case.vertices, record.whole_median)
        records.extend(by_engine.values())
        times = ", ".join(
            f"{r.engine} {r.whole_median * 1e3:.3g}"
            for r in by_engine.values()
            if r.whole_median is not None
        )
        _log(f"  {op:12s} ms: {times}")
    if memory:
        for engine in engines:
            if settings.mode != "full" and engine.name not in QUICK_MEMORY_ENGINES:
                continue
            mine = [r for r in records if r.engine == engine.name and r.area is not None]
            peaks = fresh_peak_memory(engine.name, case.family, case.size, [r.op for r in mine])
            for record in mine:
                record.peak_bytes = peaks.get(record.op)
    return records


def run(settings: Settings) -> tuple[list[Record], dict[str, Any]]:
    """Measure every selected (family, size, op, engine); returns records and metadata."""
    engines, missing = available_engines(settings.engines)
    memory = settings.memory and memory_supported()
    records: list[Record] = []
    history: dict[tuple[str, str, str], tuple[int, float]] = {}
    started = time.perf_counter()
    for family in settings.families:
        sizes = _sizes(family, settings.sizes)
        for size in sizes:
            case = FAMILIES[family].make(size)
            _log(f"{case.name} ({case.vertices} vertices)")
            # What lives through the case (modules, the records so far, the case itself)
            # out of the collector's sight: `timed_run` collects before every call, and a
            # full collection over all of it was 14 ms a call, 60 % of a quick run
            # (cProfile); the calls' own garbage is still collected.
            gc.collect()
            gc.freeze()
            try:
                records.extend(
                    _run_case(case, engines, settings, history, memory and size == sizes[-1])
                )
            finally:
                gc.unfreeze()
    slope_rounds = 31
    extras = _extras(settings)
    meta = {
        **extras,
        "slopes": _scaling(settings, engines, slope_rounds),
        "slope_rounds": slope_rounds,
        "mode": settings.mode,
        "command": settings.command,
        "repeats": settings.repeats,
        "budget": settings.budget,
        "ops": settings.ops,
        "families": settings.families,
        "engines": {e.name: {"version": e.version(), "how": e.description} for e in engines},
        "missing": missing,
        "memory": memory,
        "seconds": time.perf_counter() - started,
        "date": time.strftime("%Y-%m-%d %H:%M"),
        "python": platform.python_version(),
        "machine": _machine(),
        "revision": _revision(),
        "oracle_max_vertices": ORACLE_MAX_VERTICES,
    }
    return records, meta


#: The families whose scaling is a target (issue 3: slope <= 1.2; issue 17: no quadratic
#: corners, many edges through one point or many holes).
SCALING_FAMILIES = ("blobs", "circles", "fans", "many_holes")


def _scaling(settings: Settings, engines: list[Engine], rounds: int) -> dict[str, float]:
    """geom's slopes on the scaling families at the run's sizes, by
    :func:`benchmarks.measure.interleaved_slope`: ``{"blobs union": 1.01, ...}``."""
    geom = next((e for e in engines if e.name == "geom"), None)
    out: dict[str, float] = {}
    for family in (f for f in SCALING_FAMILIES if f in settings.families):
        sizes = _sizes(family, settings.sizes)
        if geom is None or len(sizes) < 2:
            continue
        _log(f"{family}: slopes from interleaved calls at sizes {sizes}")
        cases = [FAMILIES[family].make(size) for size in sizes]
        for op in settings.ops:
            out[f"{family} {op}"] = interleaved_slope(geom, op, cases, rounds)
    return out


def _extras(settings: Settings) -> dict[str, Any]:
    """What the run measures beyond the cases: small calls' fixed costs
    (:mod:`benchmarks.small_calls`) and one core against two (:mod:`benchmarks.cores`,
    each family at its smallest size of the run, union), with the load average they saw."""
    from benchmarks import cores, small_calls

    out: dict[str, Any] = {}
    if not settings.extras:
        return out
    rounds = max(1, min(settings.repeats, 7))
    before = os.getloadavg()
    _log("small calls: geom against shapely")
    out["small_calls"] = small_calls.as_records(small_calls.measure(settings.ops, rounds * 2))
    _log("one core against two")
    sizes = {family: _sizes(family, settings.sizes)[0] for family in settings.families}
    out["cores"] = cores.as_records(cores.measure(settings.families, sizes, "union", rounds))
    out["layers"] = _layers(settings)
    after = os.getloadavg()
    out["load"] = f"{before[0]:.1f} and {after[0]:.1f}"
    return out


def _layers(settings: Settings) -> list[dict[str, Any]]:
    """The layer dissolve and overlay (:mod:`benchmarks.layer_runs`) at the mode's sizes."""
    from benchmarks import layer_runs

    _log("layers: dissolve and overlay")
    sizes = layer_runs.sizes_for(settings.sizes if isinstance(settings.sizes, str) else "quick")
    repeats = max(1, min(settings.repeats, 5))
    records = layer_runs.measure_all(sizes, repeats, max(settings.budget, 2.0))
    return layer_runs.as_dicts(records)


def _revision() -> str:
    """The commit measured, "+ local changes" when the work tree differs from it."""
    import subprocess

    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "crates", "geom"],
            cwd=ROOT,
            capture_output=True,
            text=True,
        ).stdout.strip()
    except OSError:
        return "?"
    return (commit or "?") + (" + local changes to crates/ or geom/" if dirty else "")


def _machine() -> str:
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def write_json(path: Path, meta: dict[str, Any], records: list[dict[str, Any]]) -> None:
    """The results, one record a line (so that a rerun diffs by case)."""
    lines = ",\n".join(json.dumps(r) for r in records)
    path.write_text(f'{{"meta": {json.dumps(meta)},\n"records": [\n{lines}\n]}}\n')


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.run",
        description="Time, error and validity of geom and its peers on seeded families; "
        "writes docs/benchmarks.md and docs/img/*.png.",
    )
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="small sizes, under 2 minutes")
    mode.add_argument("--full", action="store_true", help="every size, up to 10^6 vertices")
    parser.add_argument(
        "--families",
        nargs="+",
        choices=list(FAMILIES),
        metavar="FAMILY",
        help=f"families to run (default all: {', '.join(FAMILIES)})",
    )
    parser.add_argument(
        "--ops", nargs="+", choices=OPS, metavar="OP", help="operations (default all four)"
    )
    parser.add_argument(
        "--engines", nargs="+", metavar="ENGINE", help="engines (default every installed one)"
    )
    parser.add_argument(
        "--sizes", nargs="+", help="'smallest', 'quick', 'full' or sizes in the family's unit"
    )
    parser.add_argument("--repeats", type=int, help="timed runs per engine (quick 7, full 5)")
    parser.add_argument(
        "--budget",
        type=float,
        help="seconds above which a run is not repeated (quick 0.5, full 30)",
    )
    parser.add_argument("--no-memory", action="store_true", help="skip peak-memory runs")
    parser.add_argument(
        "--no-extras",
        action="store_true",
        help="skip the small calls and the one-core-against-two timings",
    )
    parser.add_argument(
        "--from-json",
        type=Path,
        metavar="PATH",
        help="no run: rewrite the report from a saved benchmarks.json",
    )
    parser.add_argument(
        "--output",
        type=Path,
        default=ROOT / "docs",
        help="folder for benchmarks.md, benchmarks.json and img/ (docs/)",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark from command-line arguments; returns the exit status."""
    args = _parser().parse_args(argv)
    if args.from_json is not None:
        from benchmarks import report

        data = json.loads(args.from_json.read_text())
        saved = [Record(**r) for r in data["records"]]
        page = report.write(saved, data["meta"], args.output)
        _log(f"wrote {page} from {args.from_json}")
        return 0
    full = bool(args.full)
    mode = "full" if full else "quick"
    if args.sizes is None:
        sizes: str | list[int] = mode
    elif len(args.sizes) == 1 and args.sizes[0] in ("smallest", "quick", "full"):
        sizes = args.sizes[0]
    else:
        sizes = [int(float(s)) for s in args.sizes]
    if args.repeats is None:
        # Quick mode has the time for more (with 7 runs it took 66-69 s of its two
        # minutes, with 9 94 s): its slopes come from two sizes 5x apart, where a 20 %
        # wobble of one median moves a slope by 0.1.
        args.repeats = 5 if full else 7
    if args.repeats < 1:
        raise SystemExit("--repeats must be at least 1")
    from benchmarks.engines import ENGINES

    engines = args.engines or list(ENGINES)
    unknown = [e for e in engines if e not in ENGINES]
    if unknown:
        raise SystemExit(f"unknown engines {unknown}; known: {list(ENGINES)}")
    shown = list(argv) if argv is not None else sys.argv[1:]
    settings = Settings(
        mode=mode if isinstance(sizes, str) and sizes == mode else "custom",
        families=args.families or list(FAMILIES),
        ops=args.ops or list(OPS),
        engines=engines,
        sizes=sizes,
        repeats=args.repeats,
        budget=args.budget if args.budget is not None else (30.0 if full else 0.5),
        memory=not args.no_memory,
        output=args.output,
        command=" ".join([".venv/bin/python -m benchmarks.run", *shown]),
        extras=not args.no_extras,
    )
    records, meta = run(settings)
    from benchmarks import report

    settings.output.mkdir(parents=True, exist_ok=True)
    write_json(settings.output / "benchmarks.json", meta, [asdict(r) for r in records])
    report.write(records, meta, settings.output)
    _log(f"wrote {settings.output / 'benchmarks.md'} in {meta['seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
