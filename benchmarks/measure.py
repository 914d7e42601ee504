"""What the harness measures of one call: time, area, validity, peak memory.

Time
    Each run times the three phases of an adapter (:mod:`benchmarks.engines`) with
    ``time.perf_counter``, garbage collection off and a collection before the run.
    "Operation alone" is the middle phase, "whole call" all three. The collection sees
    only the objects of the case at hand: :func:`benchmarks.run.run` freezes everything
    older first. Over the whole heap it took 14 ms before every call, which made a quick
    run take 2.6 minutes, and every call started with the caches swept by the walk over
    a million objects (small calls then read up to 1.5x slower for some engines, geom
    less so).

Slope
    The log-log slope of geom's time against size that the scaling target reads comes
    from calls at every size interleaved round by round (:func:`interleaved_slope`), not
    from the tables' medians, which are timed a minute apart.

Area
    Computed by the harness from the output arrays, the same way for every engine:
    the shoelace sum of every ring about its first vertex, in extended precision
    (``np.longdouble``, so that summing 10^6 terms adds no noise at the 1e-16 level the
    engines differ at; shells count ``+|area|``
    and holes ``-|area|`` when the engine returns polygon structure; signed ring areas
    when it returns oriented rings). When the case is small enough for the exact oracle
    the output's area is summed in rationals too (:func:`exact_area`), so that the error
    is the output's own, with no float rounding of the area on top.

Validity
    OGC validity by GEOS (``shapely.is_valid``) of the output as a MultiPolygon.
    Engines that return oriented rings get their polygon structure inferred first
    (:func:`nest`): positive rings are shells, negative rings holes, each hole goes to the
    smallest shell (larger than the hole) that contains a point inside the hole. A ring
    that cannot be placed, or has zero area, makes the output invalid.

Peak memory
    :func:`fresh_peak_memory` starts a new Python process per (engine, case) that
    generates the case, imports the engine and runs each operation once on a tiny case
    (so that code pages and library set-up are not counted); for each operation
    it forks a child (:func:`peak_memory`) that gives freed heap memory back to the system
    (glibc ``malloc_trim``), resets the kernel's high-water mark
    (``/proc/self/clear_refs``, "5"), runs the whole call once and reports ``VmHWM`` minus
    ``VmRSS`` before the call: the largest resident memory the call added, input
    conversion and output arrays included, from a cold start. (Measured in the
    benchmark's own, warm process the figure would be too low: memory freed by earlier
    calls but kept by the allocator, or kept on purpose as scratch space, is reused
    without showing.) Linux only; elsewhere memory is not reported.
"""

from __future__ import annotations

import contextlib
import ctypes
import gc
import itertools
import json
import math
import os
import statistics
import struct
import subprocess
import sys
import time
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from benchmarks.compare_builds import call_order
from benchmarks.engines import Engine, Output, shapely_multipolygon
from benchmarks.families import Case, Polygons, closed_rings, ring_areas

__all__ = [
    "Quality",
    "Run",
    "area",
    "exact_area",
    "fresh_peak_memory",
    "interleaved_slope",
    "log_log_slope",
    "nest",
    "peak_memory",
    "quality",
    "timed_run",
    "to_shapely",
]


@dataclass
class Run:
    """One timed whole call."""

    output: Output
    op_seconds: float
    whole_seconds: float


@contextlib.contextmanager
def _collected_then_off() -> Iterator[None]:
    """A collection, then garbage collection off for the timed block (see the module
    docs), back on afterwards if it was on."""
    gc.collect()
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def timed_run(engine: Engine, op: str, a: Polygons, b: Polygons) -> Run:
    """One call, its phases timed (see the module docs)."""
    with _collected_then_off():
        t0 = time.perf_counter()
        native = engine.convert(a, b)
        t1 = time.perf_counter()
        result = engine.operate(op, native)
        t2 = time.perf_counter()
        out = engine.output(result, native)
        t3 = time.perf_counter()
    return Run(out, t2 - t1, t3 - t0)


def log_log_slope(points: list[tuple[float, float]]) -> float:
    """Least-squares slope of ``log y`` against ``log x`` through ``(x, y)`` points.

    >>> round(log_log_slope([(10, 3.0), (100, 30.0), (1000, 300.0)]), 12)
    1.0
    """
    xs = [math.log(x) for x, _ in points]
    ys = [math.log(y) for _, y in points]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx


def interleaved_slope(engine: Engine, op: str, cases: list[Case], rounds: int) -> float:
    """The log-log slope of the engine's operation-alone time against vertices over
    ``cases`` (two sizes or more of one family): every round calls the operation once at
    each size, in an order rotated by one each round
    (:func:`benchmarks.compare_builds.call_order`), and fits a slope to that round's
    times; the median over the rounds is returned.

    The main tables time each size on its own, a minute apart on a quick run: a slope
    from two of their medians takes in whatever the shared machine did in between (a
    fifth faster or slower moves a slope over sizes 5x apart by 0.1, and the verdict of
    the 1.2 target flipped between runs on that). Interleaved, a change of speed touches
    every size of a round alike.
    """
    natives = [engine.convert(c.a, c.b) for c in cases]
    for native in natives:
        engine.operate(op, native)  # warm, as the tables' calls are
    fits = []
    for order in call_order(rounds, len(cases)):
        times = [0.0] * len(cases)
        for i in order:
            with _collected_then_off():
                t0 = time.perf_counter()
                engine.operate(op, natives[i])
                times[i] = time.perf_counter() - t0
        fits.append(log_log_slope([(c.vertices, t) for c, t in zip(cases, times, strict=True)]))
    return statistics.median(fits)


def _roles(out: Output) -> np.ndarray | None:
    """True for shells, False for holes (polygon structure), None for oriented rings."""
    if out.polygon_offsets is None:
        return None
    shell = np.zeros(len(out.ring_offsets) - 1, dtype=bool)
    starts = out.polygon_offsets[:-1]
    shell[starts[starts < len(shell)]] = True
    return shell


def area(out: Output) -> float:
    """The area an output covers, from its arrays (see the module docs)."""
    out = out.open_rings()
    areas = ring_areas(out.coords, out.ring_offsets, np.longdouble)
    shell = _roles(out)
    if shell is None:
        return abs(float(areas.sum()))  # oriented rings: shells may run either way
    return float(np.abs(areas[shell]).sum() - np.abs(areas[~shell]).sum())


def exact_area(out: Output) -> Fraction:
    """:func:`area` in rationals (each float coordinate is an exact fraction)."""
    out = out.open_rings()
    shell = _roles(out)
    total = Fraction(0)
    xs = out.coords[:, 0].tolist()
    ys = out.coords[:, 1].tolist()
    offsets = out.ring_offsets.tolist()
    for r, (start, end) in enumerate(itertools.pairwise(offsets)):
        if end - start < 3:
            continue
        ox, oy = Fraction(xs[start]), Fraction(ys[start])
        px = [Fraction(x) - ox for x in xs[start:end]]
        py = [Fraction(y) - oy for y in ys[start:end]]
        n = len(px)
        twice = sum(px[i] * py[(i + 1) % n] - px[(i + 1) % n] * py[i] for i in range(n))
        ring = twice / 2
        if shell is None:
            total += ring  # the sign is fixed at the end
        else:
            total += abs(ring) if shell[r] else -abs(ring)
    return abs(total) if shell is None else total


def nest(out: Output) -> tuple[Output, str | None]:
    """Polygon structure for oriented rings (see the module docs), and a problem if any."""
    out = out.open_rings()
    if out.polygon_offsets is not None:
        return out, None
    areas = ring_areas(out.coords, out.ring_offsets)
    lengths = np.diff(out.ring_offsets)
    if (lengths < 3).any() or (areas == 0).any():
        return out, "a ring with fewer than 3 vertices or zero area"
    if len(areas) == 0:
        return Output(out.coords, out.ring_offsets, np.zeros(1, np.int64)), None
    if areas.sum() < 0:  # shells clockwise (Skia's habit): flip the convention
        areas = -areas
    shells = np.flatnonzero(areas > 0)
    holes = np.flatnonzero(areas < 0)
    problem = None
    owner = np.full(len(areas), -1)
    owner[shells] = shells
    if len(holes):
        closed, closed_offsets = closed_rings(out.coords, out.ring_offsets)
        rings = shapely.from_ragged_array(
            shapely.GeometryType.POLYGON,
            closed,
            (closed_offsets, np.arange(len(areas) + 1, dtype=np.int64)),
        )
        points = shapely.point_on_surface(rings[holes])
        tree = shapely.STRtree(rings[shells])
        hole_index, shell_index = tree.query(points, predicate="within")
        candidate = shells[shell_index]
        larger = areas[candidate] > -areas[holes[hole_index]]
        hole_index, candidate = hole_index[larger], candidate[larger]
        order = np.lexsort((areas[candidate], hole_index))
        hole_index, candidate = hole_index[order], candidate[order]
        first = np.unique(hole_index, return_index=True)[1]
        owner[holes[hole_index[first]]] = candidate[first]
        if (owner[holes] < 0).any():
            problem = "a hole outside every shell"
    placed = np.flatnonzero(owner >= 0)
    # rings grouped by shell, the shell first
    order = placed[np.lexsort((placed != owner[placed], owner[placed]))]
    lengths = lengths[order]
    starts = out.ring_offsets[:-1][order]
    index = np.repeat(starts - np.concatenate([[0], np.cumsum(lengths)[:-1]]), lengths)
    coords = out.coords[np.arange(lengths.sum()) + index]
    ring_offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    is_shell = owner[order] == order
    polygon_offsets = np.concatenate([np.flatnonzero(is_shell), [len(order)]]).astype(np.int64)
    return Output(coords, ring_offsets, polygon_offsets), problem


def to_shapely(out: Output) -> tuple[Any, str | None]:
    """The output as a shapely MultiPolygon, and a structural problem if any."""
    nested, problem = nest(out)
    assert nested.polygon_offsets is not None
    return (
        shapely_multipolygon(nested.coords, nested.ring_offsets, nested.polygon_offsets),
        problem,
    )


@dataclass
class Quality:
    area: float
    exact_area: Fraction | None
    valid: bool
    reason: str
    vertices: int


def quality(out: Output, exact: bool) -> Quality:
    """Area (and exact area when asked) and validity of an output."""
    opened = out.open_rings()
    geometry, problem = to_shapely(opened)
    if problem is not None:
        valid, reason = False, problem
    else:
        valid = bool(shapely.is_valid(geometry))
        reason = "" if valid else str(shapely.is_valid_reason(geometry))
    return Quality(
        area=area(opened),
        exact_area=exact_area(opened) if exact else None,
        valid=valid,
        reason=reason,
        vertices=len(opened.coords),
    )


# --------------------------------------------------------------------------- memory


def _status_kib(field: str) -> int:
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise KeyError(field)


def _trim_heap() -> None:
    """Give the allocator's free memory back to the system (glibc ``malloc_trim``), so
    that memory the parent freed but kept resident is not reused by the call unseen."""
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL("libc.so.6").malloc_trim(0)


def memory_supported() -> bool:
    """Whether peak memory can be measured here (Linux with a writable clear_refs)."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        with open("/proc/self/clear_refs", "w") as refs:
            refs.write("5")
        _status_kib("VmHWM")
    except OSError:
        return False
    return True


def fresh_peak_memory(engine: str, family: str, size: int, ops: list[str]) -> dict[str, int]:
    """Peak memory (bytes) of one whole call per operation, each measured from a process
    that has run no operation yet (see the module docs); operations that could not be
    measured are left out."""
    if not ops or not memory_supported():
        return {}
    root = Path(__file__).resolve().parent.parent
    environment = dict(os.environ)
    environment["PYTHONPATH"] = os.pathsep.join(
        [str(root), *filter(None, [environment.get("PYTHONPATH")])]
    )
    done = subprocess.run(
        [sys.executable, "-m", "benchmarks.measure", engine, family, str(size), *ops],
        cwd=root,
        env=environment,
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        return {}
    peaks: dict[str, int | None] = json.loads(done.stdout.strip().splitlines()[-1])
    return {op: peak for op, peak in peaks.items() if peak is not None}


def _main(argv: list[str]) -> int:
    """``python -m benchmarks.measure ENGINE FAMILY SIZE OP...``: print the peaks as JSON."""
    from benchmarks.engines import ENGINES
    from benchmarks.families import FAMILIES

    name, family, size, *ops = argv
    case = FAMILIES[family].make(int(size))
    engine = ENGINES[name]()
    # page in the engine's code and let its libraries initialize on a tiny case, so the
    # peak is the call's data, not the first touch of a few megabytes of machine code
    tiny = FAMILIES["stars"].make(8)
    for op in ops:
        engine.call(op, tiny.a, tiny.b)
    print(json.dumps({op: peak_memory(engine, op, case.a, case.b) for op in ops}))
    return 0


def peak_memory(engine: Engine, op: str, a: Polygons, b: Polygons) -> int | None:
    """Peak resident memory (bytes) one whole call adds, measured in a forked child;
    None when it cannot be measured or the call failed."""
    if not memory_supported():
        return None
    read, write = os.pipe()
    with warnings.catch_warnings():
        # Python >= 3.12 warns that forking a process with threads may deadlock; the
        # child only runs this call and exits
        warnings.simplefilter("ignore", DeprecationWarning)
        pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        code = 1
        try:
            os.close(read)
            gc.collect()
            gc.disable()
            _trim_heap()
            with open("/proc/self/clear_refs", "w") as refs:
                refs.write("5")
            before = _status_kib("VmRSS")
            engine.call(op, a, b)
            peak = _status_kib("VmHWM")
            os.write(write, struct.pack("q", max(0, peak - before) * 1024))
            code = 0
        finally:
            os._exit(code)
    os.close(write)
    with os.fdopen(read, "rb") as pipe:
        data = pipe.read()
    _, status = os.waitpid(pid, 0)
    if status != 0 or len(data) != 8:
        return None
    return int(struct.unpack("q", data)[0])


if __name__ == "__main__":
    raise SystemExit(_main(sys.argv[1:]))
