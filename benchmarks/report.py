"""``docs/benchmarks.md`` and its plots from the records of a run.

The targets of issue 3 are checked here (:func:`targets`); the hand-written analysis of
the numbers, which the generated page includes, lives in ``benchmarks/notes.md``.
"""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from benchmarks import kernel_peers, layer_report, report_sections
from benchmarks.families import FAMILIES
from benchmarks.measure import log_log_slope
from benchmarks.run import SCALING_FAMILIES, Record

__all__ = ["Target", "ratios", "slopes", "targets", "write"]

GEOM = "geom"
LARGE = 10_000  # vertices, both operands together
SMALL = 500
ERROR_FLOOR = 1e-15  # below this a relative area error is float64 noise of an area sum
MEMORY_FLOOR = (
    8 << 20
)  # bytes: below 8 MiB an added peak is allocator noise (a 200-vertex call adds 4-5 MiB)
ZERO_ERROR = 1e-18  # where an exact zero error is drawn on a log axis
NOTES = Path(__file__).resolve().parent / "notes.md"

Key = tuple[str, int, str]  # family, size, op


def _by_case(records: Iterable[Record]) -> dict[Key, dict[str, Record]]:
    cases: dict[Key, dict[str, Record]] = defaultdict(dict)
    for r in records:
        cases[(r.family, r.size, r.op)][r.engine] = r
    return cases


def _fastest_peer(group: dict[str, Record], attr: str) -> tuple[str, float] | None:
    times = [
        (getattr(r, attr), name)
        for name, r in group.items()
        if name != GEOM and getattr(r, attr) is not None
    ]
    if not times:
        return None
    seconds, name = min(times)
    return name, seconds


def ratios(records: Iterable[Record]) -> dict[Key, dict[str, Any]]:
    """Per case and op: geom's time over the fastest peer's, for the op and the call."""
    out: dict[Key, dict[str, Any]] = {}
    for key, group in _by_case(records).items():
        geom = group.get(GEOM)
        if geom is None or geom.op_median is None:
            continue
        entry: dict[str, Any] = {"vertices": geom.vertices}
        for attr, label in (("op_median", "op"), ("whole_median", "whole")):
            peer = _fastest_peer(group, attr)
            if peer is None:
                continue
            entry[label] = getattr(geom, attr) / peer[1]
            entry[label + "_peer"] = peer[0]
            entry[label + "_geom_s"] = getattr(geom, attr)
            entry[label + "_peer_s"] = peer[1]
        out[key] = entry
    return out


def slopes(records: Iterable[Record], engine: str = GEOM) -> dict[tuple[str, str], float]:
    """Least-squares slope of log(op time) against log(vertices), per family and op."""
    points: dict[tuple[str, str], list[tuple[float, float]]] = defaultdict(list)
    for r in records:
        if r.engine == engine and r.op_median is not None and r.op_median > 0:
            points[(r.family, r.op)].append((r.vertices, r.op_median))
    return {key: log_log_slope(xy) for key, xy in points.items() if len({x for x, _ in xy}) >= 2}


class Target:
    """A target's verdict: ``passed`` (None: not measured) and the lines that say why."""

    def __init__(self, title: str) -> None:
        self.title = title
        self.passed: bool | None = None
        self.lines: list[str] = []

    def verdict(self) -> str:
        return {True: "**pass**", False: "**miss**", None: "not measured"}[self.passed]


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.3g} ms"


def _ratio_target(
    title: str, entries: list[tuple[Key, dict[str, Any]]], label: str, limit: float, aim: float
) -> Target:
    target = Target(title)
    measured = [(k, e) for k, e in entries if label in e]
    if not measured:
        return target
    values = [e[label] for _, e in measured]
    misses = sorted(((e[label], k, e) for k, e in measured if e[label] > limit), reverse=True)
    target.passed = not misses
    target.lines.append(
        f"{len(measured)} cases; geom/fastest peer: median {statistics.median(values):.2f}x, "
        f"worst {max(values):.2f}x; {sum(v <= limit for v in values)} within {limit}x, "
        f"{sum(v <= aim for v in values)} within the aim of {aim}x."
    )
    for value, (family, size, op), e in misses:
        target.lines.append(
            f"miss: {family} {size} {op}: {value:.2f}x ({e[label + '_peer']} "
            f"{_ms(e[label + '_peer_s'])}, geom {_ms(e[label + '_geom_s'])}): "
            f"{100 * (value / limit - 1):.0f}% over {limit}x"
        )
    return target


def targets(records: list[Record], meta: dict[str, Any] | None = None) -> list[Target]:
    """The targets of issue 3, each with pass/miss and its numbers. The scaling target
    reads the interleaved slopes of ``meta["slopes"]`` where the run measured them
    (:func:`benchmarks.measure.interleaved_slope`), else the tables' medians."""
    table = ratios(records)
    entries = sorted(table.items())
    large = [(k, e) for k, e in entries if e["vertices"] >= LARGE]
    small = [(k, e) for k, e in entries if e["vertices"] <= SMALL]
    out = [
        _ratio_target(
            "At >= 10^4 vertices, operation alone: geom <= 1.0x the fastest peer (aim 0.5x)",
            large,
            "op",
            1.0,
            0.5,
        ),
        _ratio_target(
            "At >= 10^4 vertices, whole call: geom <= 1.0x the fastest peer (aim 0.5x)",
            large,
            "whole",
            1.0,
            0.5,
        ),
        _ratio_target(
            f"Around 100 vertices (<= {SMALL} in both operands), whole call: "
            "geom <= 1.5x the fastest peer",
            small,
            "whole",
            1.5,
            1.0,
        ),
    ]
    # slopes
    slope = slopes(records)
    target = Target(
        "Log-log slope of geom's time (operation alone) against size <= 1.2 on "
        + ", ".join(SCALING_FAMILIES[:-1])
        + " and "
        + SCALING_FAMILIES[-1]
    )
    wanted = {k: v for k, v in slope.items() if k[0] in SCALING_FAMILIES}
    meta = meta or {}
    measured: dict[tuple[str, str], float] = {}
    for key, value in (meta.get("slopes") or {}).items():
        family, op = key.split(" ", 1)
        measured[(family, op)] = value
    if measured:
        target.lines.append(
            f"from calls at every size interleaved, the median of {meta.get('slope_rounds')} "
            "rounds' slopes (from the tables' medians, timed apart, in brackets)"
        )
    if wanted or measured:
        shown = measured or wanted
        target.passed = all(v <= 1.2 for v in shown.values())
        for (family, op), value in sorted(shown.items()):
            mark = "" if value <= 1.2 else f" — miss by {value - 1.2:.2f}"
            apart = f" ({wanted[(family, op)]:.2f})" if measured and (family, op) in wanted else ""
            target.lines.append(f"{family} {op}: {value:.2f}{apart}{mark}")
        others = {k: v for k, v in slope.items() if k[0] not in SCALING_FAMILIES}
        if others:
            target.lines.append(
                "other families (for information): "
                + ", ".join(f"{f} {o} {v:.2f}" for (f, o), v in sorted(others.items()))
            )
    out.append(target)
    # error
    target = Target(
        "Error no worse than shapely's on any family (per case: geom's error at most "
        f"shapely's, or within the consensus' own spread, or below {ERROR_FLOOR:g})"
    )
    verdicts = []
    for family in [f for f in FAMILIES if any(r.family == f for r in records)]:
        pairs = [
            (group[GEOM], group["shapely"])
            for (f, _, _), group in _by_case(records).items()
            if f == family
            and GEOM in group
            and "shapely" in group
            and group[GEOM].error is not None
            and group["shapely"].error is not None
        ]
        if not pairs:
            continue
        worse = []
        for g, s in pairs:
            assert g.error is not None
            assert s.error is not None
            tolerance = max(s.error, 2 * (g.reference_spread or 0.0), ERROR_FLOOR)
            if g.error > tolerance:
                worse.append((g.error / max(s.error, 1e-300), g, s))
        verdicts.append(not worse)
        worst_geom = max(g.error for g, _ in pairs)  # type: ignore[type-var]
        worst_shapely = max(s.error for _, s in pairs)  # type: ignore[type-var]
        exact = sum(g.reference == "exact" for g, _ in pairs)
        line = (
            f"{family}: worst error geom {worst_geom:.2g}, shapely {worst_shapely:.2g} "
            f"({len(pairs)} cases, {exact} exact)"
        )
        if worse:
            _, g, s = max(worse, key=lambda w: w[0])
            line += (
                f" — miss in {len(worse)} cases, worst {g.size} {g.op}: geom {g.error:.2g} "
                f"vs shapely {s.error:.2g}"
            )
        target.lines.append(line)
    target.passed = all(verdicts) if verdicts else None
    invalid = [r for r in records if r.engine == GEOM and r.valid is False]
    target.lines.append(
        f"geom outputs invalid: {len(invalid)}"
        + "".join(f"; {r.family} {r.size} {r.op}: {r.reason}" for r in invalid[:5])
    )
    out.append(target)
    # memory: issue 3 asked for at most twice shapely's peak, issue 17 for at most its peak
    for factor, title in (
        (2.0, "Peak memory <= 2x shapely's"),
        (1.0, "Peak memory <= shapely's (issue 17)"),
    ):
        target = Target(
            f"{title} (largest size of each family; shapely's peak counted as at least "
            f"{MEMORY_FLOOR >> 20} MiB)"
        )
        passed, target.lines = report_sections.memory_verdict(records, factor, MEMORY_FLOOR)
        target.passed = passed if target.lines else None
        out.append(target)
    for title, verdict, lines in layer_report.verdicts(meta):
        target = Target(title)
        target.passed, target.lines = verdict, lines
        out.append(target)
    return out


# --------------------------------------------------------------------------- plots


COLOURS = {
    "geom": "#d62728",
    "shapely": "#1f77b4",
    "manifold3d": "#2ca02c",
    "pyclipper": "#9467bd",
    "pyclipr": "#ff7f0e",
    "skia-pathops": "#8c564b",
}


def _plots(records: list[Record], folder: Path) -> list[str]:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.ticker
    except ImportError:
        return []
    folder.mkdir(parents=True, exist_ok=True)
    engines = list(dict.fromkeys(r.engine for r in records))
    names = []

    # time against error: every (case, op), whole call relative to the fastest engine
    fig, ax = plt.subplots(figsize=(8, 5.5), dpi=110)
    for engine in engines:
        xs, ys = [], []
        for group in _by_case(records).values():
            r = group.get(engine)
            times = [g.whole_median for g in group.values() if g.whole_median is not None]
            if r is None or r.whole_median is None or r.error is None or not times:
                continue
            xs.append(max(r.error, ZERO_ERROR))
            ys.append(r.whole_median / min(times))
        if not xs:
            continue
        colour = COLOURS.get(engine, "gray")
        ax.scatter(xs, ys, s=12, alpha=0.35, color=colour)
        mx = math.exp(statistics.median(math.log(x) for x in xs))
        my = math.exp(statistics.median(math.log(y) for y in ys))
        ax.scatter([mx], [my], s=160, color=colour, edgecolor="black", zorder=3, label=engine)
        ax.annotate(engine, (mx, my), textcoords="offset points", xytext=(8, 6), fontsize=9)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(
        f"relative area error (|area - reference| / (|A| + |B|); 0 drawn at {ZERO_ERROR:g})"
    )
    ax.set_ylabel("whole-call time / fastest engine on the case")
    ax.set_title("Time against error: every family, size and operation (large dot: median)")
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(folder / "time_vs_error.png")
    plt.close(fig)
    names.append("time_vs_error.png")

    # time against size, per family (operation alone, intersection)
    families = [f for f in FAMILIES if any(r.family == f for r in records)]
    columns = 3
    rows = max(1, math.ceil(len(families) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(12, 3.4 * rows), dpi=100, squeeze=False)
    op = "intersection" if any(r.op == "intersection" for r in records) else records[0].op
    for index, family in enumerate(families):
        ax = axes[index // columns][index % columns]
        for engine in engines:
            points = sorted(
                (r.vertices, r.op_median)
                for r in records
                if r.family == family
                and r.engine == engine
                and r.op == op
                and r.op_median is not None
            )
            if points:
                ax.plot(
                    *zip(*points, strict=True),
                    marker="o",
                    ms=3,
                    label=engine,
                    color=COLOURS.get(engine, "gray"),
                    lw=2.2 if engine == GEOM else 1.2,
                )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title(family, fontsize=10)
        ax.grid(True, which="major", alpha=0.3)
        if index % columns == 0:
            ax.set_ylabel("seconds")
        if index // columns == rows - 1:
            ax.set_xlabel("vertices (both operands)")
    for index in range(len(families), rows * columns):
        axes[index // columns][index % columns].axis("off")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.suptitle(f"Time ({op}, operation alone) against size", y=0.995, fontsize=11)
    fig.legend(
        handles,
        labels,
        loc="upper center",
        bbox_to_anchor=(0.5, 0.975),
        ncol=len(labels),
        fontsize=9,
    )
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(folder / "time_vs_size.png")
    plt.close(fig)
    names.append("time_vs_size.png")
    return names


# --------------------------------------------------------------------------- markdown


def _fmt_ms(seconds: float | None) -> str:
    if seconds is None:
        return "—"
    ms = seconds * 1e3
    return f"{ms:.3g}" if ms < 1000 else f"{ms:,.0f}"


def _fmt_error(r: Record) -> str:
    if r.error is None:
        return "—"
    text = "0" if r.error == 0 else f"{r.error:.1e}"
    return text + ("" if r.reference == "exact" else " ≈")


def _fmt_valid(r: Record) -> str:
    if r.valid is None:
        return "—"
    if r.valid:
        return "yes"
    return "**no**: " + r.reason.replace("|", "/")[:48]


def _family_table(records: list[Record], family: str) -> list[str]:
    lines = [
        "| size | vertices | op | engine | op ms | whole ms | op ratio | whole ratio | "
        "error | valid | peak MiB | runs |",
        "|---:|---:|---|---|---:|---:|---:|---:|---:|---|---:|---:|",
    ]
    groups = _by_case(r for r in records if r.family == family)
    for (_, size, op), group in sorted(groups.items(), key=lambda kv: (kv[0][1], kv[0][2])):
        peer_op = _fastest_peer(group, "op_median")
        peer_whole = _fastest_peer(group, "whole_median")
        for name, r in group.items():
            if r.status != "ok":
                cells = ["", "", "", "", "", "", "", ""]
                cells[0] = r.status.replace("|", "/")[:80]
                lines.append(
                    f"| {size} | {r.vertices} | {op} | {name} | " + " | ".join(cells) + " |"
                )
                continue
            op_ratio = (
                f"{r.op_median / peer_op[1]:.2f}" if peer_op and r.op_median is not None else "—"
            )
            whole_ratio = (
                f"{r.whole_median / peer_whole[1]:.2f}"
                if peer_whole and r.whole_median is not None
                else "—"
            )
            memory = f"{r.peak_bytes / 2**20:.1f}" if r.peak_bytes is not None else ""
            label = f"**{name}**" if name == GEOM else name
            if name == GEOM:
                op_ratio, whole_ratio = f"**{op_ratio}**", f"**{whole_ratio}**"
            lines.append(
                f"| {size} | {r.vertices} | {op} | {label} | {_fmt_ms(r.op_median)} | "
                f"{_fmt_ms(r.whole_median)} | {op_ratio} | {whole_ratio} | {_fmt_error(r)} | "
                f"{_fmt_valid(r)} | {memory} | {r.runs} |"
            )
    return lines


def _summary(records: list[Record]) -> list[str]:
    """geom/fastest peer per family and op at the family's largest size."""
    table = ratios(records)
    ops = list(dict.fromkeys(r.op for r in records))
    lines = [
        "| family | size | vertices | " + " | ".join(ops) + " |",
        "|---|---:|---:|" + "---:|" * len(ops),
    ]
    for family in FAMILIES:
        sizes = sorted({k[1] for k in table if k[0] == family})
        if not sizes:
            continue
        size = sizes[-1]
        cells = []
        vertices = ""
        for op in ops:
            e = table.get((family, size, op))
            if e is None or "op" not in e:
                cells.append("—")
                continue
            vertices = str(e["vertices"])
            cells.append(f"{e['op']:.2f} / {e.get('whole', float('nan')):.2f} ({e['op_peer']})")
        lines.append(f"| {family} | {size} | {vertices} | " + " | ".join(cells) + " |")
    return lines


CRITERION = Path(__file__).resolve().parent.parent / "target" / "criterion"
"""Where ``cargo bench -p geom-kernel --bench families`` leaves its records."""


def _kernel_peers(root: Path = CRITERION) -> list[str]:
    """The section of geom's kernel against iOverlay's, from the criterion benches'
    records when there are any (:mod:`benchmarks.kernel_peers`)."""
    pairs = kernel_peers.read_pairs(root) if root.is_dir() else []
    if not pairs:
        return []
    return [
        "## Kernel against iOverlay (Rust, one process)",
        "",
        "`geom_kernel::boolean` against the `i_overlay` crate's float overlay under the "
        "non-zero rule, on the same inputs, medians of criterion's samples "
        "(`cargo bench -p geom-kernel --bench families`, then "
        "`python -m benchmarks.kernel_peers`): geom / iOverlay (ratio; below 1 geom is "
        "faster). The Rust families draw their own coordinates (SplitMix64), the same "
        "shapes as the Python ones.",
        "",
        kernel_peers.table(pairs),
        "",
    ]


def write(records: list[Record], meta: dict[str, Any], folder: Path) -> Path:
    """Write ``benchmarks.md`` and ``img/*.png`` into ``folder``; returns the page."""
    images = _plots(records, folder / "img")
    lines = [
        "# Benchmarks",
        "",
        "<!-- generated by benchmarks/run.py: edit benchmarks/notes.md or the generator -->",
        "",
        f"Regenerate with `{meta['command']}` (this page, `docs/benchmarks.json` and "
        "`docs/img/*.png`); `--full` runs every size up to 10^6 vertices. The harness is "
        "`benchmarks/` (`families.py` the seeded inputs, `engines.py` one adapter per "
        "engine, `measure.py` timing, error, validity and memory, `report.py` this page); "
        "the Rust-only kernel benches are `cargo bench -p geom-kernel --bench families`.",
        "",
        f"Run: {meta['date']}, {meta['mode']} mode, geom at {meta.get('revision', '?')}, "
        f"{meta['machine']}, Python "
        f"{meta['python']}, {meta['seconds']:.0f} s. Engines: "
        + ", ".join(f"{n} {v['version']}" for n, v in meta["engines"].items())
        + ("; not installed: " + ", ".join(meta["missing"]) if meta["missing"] else "")
        + ". The machine is shared (2 cores, other developers' builds and tests run on it): "
        "absolute times are noisy, ratios between engines measured in the same process on "
        "the same inputs, interleaved, are what to read.",
        "",
    ]
    if "time_vs_error.png" in images:
        lines += ["![time against error](img/time_vs_error.png)", ""]
    lines += ["## Targets", ""]
    for target in targets(records, meta):
        lines.append(f"- {target.verdict()} — {target.title}")
        lines.extend(f"  - {line}" for line in target.lines)
    lines += [
        "",
        "## Summary: geom / fastest peer at each family's largest size",
        "",
        "Operation alone / whole call (the fastest peer for the operation alone). Below 1 "
        "geom is faster.",
        "",
        *_summary(records),
        "",
    ]
    lines += report_sections.small_calls_section(meta)
    lines += report_sections.cores_section(meta)
    lines += report_sections.memory_table(records, MEMORY_FLOOR)
    lines += layer_report.section(meta)
    lines += _kernel_peers()
    if NOTES.exists():
        lines += [NOTES.read_text().strip(), ""]
    lines += [
        "## Method",
        "",
        "- **Inputs**: `benchmarks/families.py`, seeded (numpy PCG64 from the family name, "
        "size and seed), valid OGC operands with RFC 7946 winding. Sizes are in the "
        "family's unit (vertices per operand, squares, holes, cells); `vertices` counts "
        "both operands.",
        "- **Time**: median of the timed runs (`runs`: 5; more, up to 25, for calls under "
        "10 ms, so that a preemption on the busy machine cannot move a median; 1 when a "
        f"single run exceeds the budget of {meta['budget']:g} s), engines interleaved "
        "round-robin, garbage "
        "collection off during a run. *op*: the operation alone on native operands; "
        "*whole*: from the input coordinate arrays to output coordinate arrays, conversions "
        "included. *ratio*: the time over the fastest peer's (engines other than geom) on "
        "the same case and operation; for geom it is the number the targets use.",
        f"- **Error**: |area - reference| / (|A| + |B|). Cases of at most "
        f"{meta['oracle_max_vertices']} vertices: the reference is the exact rational area "
        "of `benchmarks/oracle.py` and the output's area is summed exactly too. Larger cases "
        "(marked ≈): the median area of the *other* engines' valid outputs; output areas "
        "are shoelace sums about each ring's first vertex in extended precision "
        "(numpy longdouble), so the area sum adds no noise, but the reference is only as "
        "good as the engines that make it: where they disagree by about 1e-15, a geom error "
        "of that size is not a measured difference (the error target allows for it).",
        "- **Valid**: `shapely.is_valid` of the output as a MultiPolygon; engines that return "
        "oriented rings (manifold3d, pyclipper, pyclipr, skia-pathops) have their rings "
        "nested into polygons first, outside the timing (`measure.nest`).",
        "- **Peak MiB**: extra resident memory of one whole call, at the largest size of each "
        "family (quick mode: geom and shapely only), from a cold start: a fresh process per "
        "engine and case (which has run each operation once on an 8-vertex case, to page in "
        "the code) forks a child per operation, which releases free heap memory "
        "(`malloc_trim`), resets the high-water mark through `/proc/self/clear_refs` and "
        "reports `VmHWM` - `VmRSS` before the call (`measure.fresh_peak_memory`).",
        "- **Engines** and how each is called:",
        "",
    ]
    lines += [f"  - {name} {v['version']}: {v['how']}" for name, v in meta["engines"].items()]
    lines += [
        "",
        "  Integer and float32 engines get their coordinates centred on the joint bounding "
        "box and (integer engines) scaled by a power of two to a grid of about 2^-52 of the "
        "extent — their best precision at their normal speed; see `benchmarks/engines.py`.",
        "",
    ]
    if "time_vs_size.png" in images:
        lines += ["## Time against size", "", "![time against size](img/time_vs_size.png)", ""]
    lines += ["## Tables", ""]
    for family in FAMILIES:
        if not any(r.family == family for r in records):
            continue
        spec = FAMILIES[family]
        lines += [f"### {family} — {spec.description} (size: {spec.size_unit})", ""]
        lines += _family_table(records, family)
        lines.append("")
    page = folder / "benchmarks.md"
    page.write_text("\n".join(lines))
    return page
