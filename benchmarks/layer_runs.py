"""The layer dissolve and overlay benchmark: every engine of each task, in one process.

    .venv/bin/python -m benchmarks.layer_runs --sizes 100 1000 10000 --repeats 5

prints the two layer targets and a table per task (``--save FILE`` keeps the records).

For each size (parcels, :func:`benchmarks.layers.parcels`) and task
(:data:`benchmarks.layer_engines.TASKS`), every engine runs once, untimed checks
follow on that answer, then the other timed runs, round-robin over the engines (as
:mod:`benchmarks.run` does; garbage collected before and off during each run). A run
slower than the budget is not repeated, and an engine other than geom's whose time,
scaled by the size ratio, predicts more than ten budgets at the next size is not run
there. Every engine runs once on a tiny layer first, untimed (:func:`warm_up`).

The checks: each answer's pieces against the reference engine's (shapely for the
dissolve and the overlay, geopandas' dissolve by zone), by area per key (the whole
layer, a zone, a (parcel, district) pair), the largest difference relative to the
layer's area over the keys (``error``); validity of every piece by shapely's
``is_valid`` and, for geom's answers, by geom's own validator too. :mod:`benchmarks.run`
calls :func:`measure` and keeps the records in ``meta["layers"]``;
:mod:`benchmarks.layer_report` writes the targets and tables.
"""

from __future__ import annotations

import argparse
import gc
import json
import statistics
import sys
import time
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from benchmarks import layers, measure
from benchmarks.layer_engines import TASKS, LayerCase, LayerEngine, Piece, available

__all__ = [
    "FULL",
    "QUICK",
    "REFERENCE",
    "SMALLEST",
    "LayerRecord",
    "check",
    "make_case",
    "measure_all",
]

QUICK = (300, 1_000)  # benchmarks.run --quick: about 30 s on a quiet machine
FULL = (100, 1_000, 10_000, 100_000)
SMALLEST = 100  # benchmarks.run --sizes smallest (the harness's test)
REFERENCE = {"dissolve": "shapely", "dissolve by zone": "geopandas", "overlay": "shapely"}
"""The engine each task's answers are compared with."""
PREDICT_EXPONENT = 1.2
PREDICT_FROM = 0.005  # seconds: shorter times are mostly fixed costs and predict nothing


@dataclass
class LayerRecord:
    """One engine on one task and size."""

    task: str
    size: int
    features: int
    vertices: int
    engine: str
    status: str = "ok"  # "ok", "skipped: why", "failed: error"
    pieces: int | None = None
    runs: int = 0
    op_seconds: list[float] = field(default_factory=list)
    whole_seconds: list[float] = field(default_factory=list)
    error: float | None = None  # largest |area - reference| per key / layer area
    valid: bool | None = None  # every piece, by shapely
    geom_valid: bool | None = None  # every piece, by geom's validator (geom's answers)
    reason: str = ""

    @property
    def whole_median(self) -> float | None:
        """The median whole-call time (None before a run)."""
        return statistics.median(self.whole_seconds) if self.whole_seconds else None


def make_case(size: int, seed: int = 0) -> LayerCase:
    """The parcels of ``size`` cells and the districts over them."""
    return LayerCase(size, layers.parcels(size, seed), layers.districts(size, seed))


@dataclass
class _Timed:
    pieces: list[Piece]
    op_seconds: float
    whole_seconds: float


def _timed(engine: LayerEngine, case: LayerCase) -> _Timed:
    gc.collect()
    enabled = gc.isenabled()
    gc.disable()
    try:
        t0 = time.perf_counter()
        native = engine.convert(case)
        t1 = time.perf_counter()
        result = engine.operate(native)
        t2 = time.perf_counter()
        pieces = engine.output(result, native)
        t3 = time.perf_counter()
    finally:
        if enabled:
            gc.enable()
    return _Timed(pieces, t2 - t1, t3 - t0)


def warm_up() -> None:
    """Every engine once on a tiny layer, untimed: a first call imports and sets up
    what later calls reuse (geom.dissolve's first call took 1.9 s, pandas' groupby
    machinery), which would otherwise be a timed run's and skew the size predictions."""
    case = make_case(10)
    for task in TASKS:
        for engine in available(task)[0]:
            native = engine.convert(case)
            engine.output(engine.operate(native), native)


def _areas(pieces: list[Piece]) -> dict[Any, float]:
    out: dict[Any, float] = defaultdict(float)
    for p in pieces:
        out[p.key] += measure.area(p.output)
    return out


@dataclass(frozen=True)
class Check:
    """The untimed checks of one answer."""

    error: float | None
    valid: bool
    geom_valid: bool | None
    reason: str


def check(pieces: list[Piece], reference: list[Piece] | None, scale: float, by_geom: bool) -> Check:
    """Areas per key against ``reference`` (the largest difference over ``scale``) and
    validity of every piece (shapely; geom's validator too when ``by_geom``).

    >>> from benchmarks.engines import Output
    >>> square = Output(np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]), np.array([0, 4]),
    ...                 np.array([0, 1]))
    >>> result = check([Piece("a", square)], [Piece("a", square)], 1.0, by_geom=True)
    >>> result.error, result.valid, result.geom_valid
    (0.0, True, True)
    """
    import shapely

    reasons: list[str] = []
    valid = True
    for p in pieces:
        geometry, problem = measure.to_shapely(p.output)
        if problem is not None or not shapely.is_valid(geometry):
            valid = False
            reasons.append(f"{p.key}: {problem or shapely.is_valid_reason(geometry)}")
    geom_valid = None
    if by_geom:
        import geom

        geom_valid = True
        for p in pieces:
            out, _ = measure.nest(p.output)  # geom's answers have polygon structure already
            assert out.polygon_offsets is not None
            problems = geom.validate(geom.Shape(out.coords, out.ring_offsets, out.polygon_offsets))
            if len(problems):
                geom_valid = False
                reasons.append(f"{p.key}: geom: {problems[0]}")
    error = None
    if reference is not None:
        ours, theirs = _areas(pieces), _areas(reference)
        keys = set(ours) | set(theirs)
        error = max((abs(ours.get(k, 0.0) - theirs.get(k, 0.0)) for k in keys), default=0.0)
        error /= scale
    return Check(error, valid, geom_valid, "; ".join(reasons)[:200])


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _predicted(
    history: dict[tuple[str, str], tuple[int, float]], key: tuple[str, str], size: int
) -> float | None:
    previous = history.get(key)
    if previous is None or previous[1] < PREDICT_FROM:
        return None
    return float(previous[1] * (size / previous[0]) ** PREDICT_EXPONENT)


def measure_all(sizes: Sequence[int], repeats: int, budget: float) -> list[LayerRecord]:
    """Every task and engine at every size (see the module docs)."""
    records: list[LayerRecord] = []
    history: dict[tuple[str, str], tuple[int, float]] = {}
    warm_up()
    for size in sizes:
        case = make_case(size)
        scale = float(abs(case.parcels.all_polygons().area()))
        _log(f"layers {size}: {case.parcels.features} parcels, {case.districts.features} districts")
        for task in TASKS:
            engines, _ = available(task)
            by_engine: dict[str, LayerRecord] = {}
            answers: dict[str, list[Piece]] = {}
            active: list[LayerEngine] = []
            for engine in engines:
                record = LayerRecord(
                    task, size, case.parcels.features, case.vertices(task), engine.name
                )
                by_engine[engine.name] = record
                key = (task, engine.name)
                if history.get(key, (0, 0.0))[1] < 0:
                    record.status = "skipped: failed at a smaller size"
                    continue
                predicted = _predicted(history, key, size)
                mine = engine.name.startswith("geom")  # geom runs at every size
                if not mine and predicted is not None and predicted > 10 * budget:
                    record.status = f"skipped: predicted {predicted:.0f} s"
                    continue
                try:
                    first = _timed(engine, case)
                except Exception as error:  # an engine's failure is a result, not a crash
                    history[key] = (size, -1.0)
                    record.status = f"failed: {type(error).__name__}: {error}"[:200]
                    continue
                answers[engine.name] = first.pieces
                record.op_seconds, record.whole_seconds = [first.op_seconds], [first.whole_seconds]
                record.runs, record.pieces = 1, len(first.pieces)
                if first.whole_seconds <= budget:
                    active.append(engine)
            reference = answers.get(REFERENCE[task])
            for name, pieces in answers.items():
                result = check(pieces, reference, scale, by_geom=name.startswith("geom"))
                record = by_engine[name]
                record.error, record.valid = result.error, result.valid
                record.geom_valid, record.reason = result.geom_valid, result.reason
            answers.clear()
            for repeat in range(1, repeats):
                shift = repeat % len(active) if active else 0
                for engine in active[shift:] + active[:shift]:
                    timed = _timed(engine, case)
                    record = by_engine[engine.name]
                    record.op_seconds.append(timed.op_seconds)
                    record.whole_seconds.append(timed.whole_seconds)
                    record.runs += 1
            medians = {
                name: r.whole_median for name, r in by_engine.items() if r.whole_median is not None
            }
            history.update({(task, name): (size, m) for name, m in medians.items()})
            records.extend(by_engine.values())
            _log(f"  {task:16s} ms: " + ", ".join(f"{n} {m * 1e3:.3g}" for n, m in medians.items()))
    return records


def as_dicts(records: list[LayerRecord]) -> list[dict[str, Any]]:
    """The records as JSON-ready dicts (for ``meta["layers"]``)."""
    return [asdict(r) for r in records]


def sizes_for(mode: str | list[int]) -> list[int]:
    """The sizes of a run of :mod:`benchmarks.run`'s mode (``smallest``: the least)."""
    if mode == "smallest":
        return [SMALLEST]
    if mode == "full":
        return list(FULL)
    return list(QUICK)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.layer_runs",
        description="Dissolve and overlay of generated administrative layers, every engine.",
    )
    parser.add_argument("--sizes", nargs="+", type=int, default=list(QUICK), help="parcels")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--budget", type=float, default=5.0, help="seconds; longer runs once")
    parser.add_argument("--json", action="store_true", help="the records as JSON on stdout")
    parser.add_argument("--save", type=Path, help="also write the records to this JSON file")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark and print a table (or JSON); returns the exit status."""
    args = _parser().parse_args(argv)
    records = measure_all(args.sizes, max(1, args.repeats), args.budget)
    rows = as_dicts(records)
    if args.save is not None:
        args.save.write_text(json.dumps(rows) + "\n")
    if args.json:
        print(json.dumps(rows))
        return 0
    from benchmarks import layer_report

    for title, passed, lines in layer_report.verdicts({"layers": rows}):
        verdict = {True: "**pass**", False: "**miss**", None: "not measured"}[passed]
        print(f"- {verdict} — {title}")
        print("\n".join(f"  - {line}" for line in lines))
    print()
    print("\n".join(layer_report.tables(rows)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
