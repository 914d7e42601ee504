"""geom's kernel against iOverlay's, from the criterion benches' own records.

``cargo bench -p geom-kernel --bench families`` times ``geom_kernel::boolean`` and the
``i_overlay`` crate's float overlay (non-zero rule) on the same inputs, in one Rust
process, interleaved per family and size. Criterion keeps each benchmark's estimates in
``target/criterion/<family>/<engine>_<op>/<size>/new/estimates.json``; this reads them
back and prints the markdown table of medians and geom/iOverlay ratios that
docs/benchmarks.md shows::

    cargo bench -p geom-kernel --bench families            # every family (a few minutes)
    .venv/bin/python -m benchmarks.kernel_peers            # the table from its records

Only records with both engines at a (family, op, size) are shown.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Pair", "read_pairs", "table"]

ENGINES = ("geom", "ioverlay")
OPS = ("union", "intersection", "difference", "xor")


@dataclass(frozen=True)
class Pair:
    """Both engines' median times (seconds) on one family, operation and size."""

    family: str
    op: str
    size: int
    geom: float
    ioverlay: float

    @property
    def ratio(self) -> float:
        """geom's time over iOverlay's: below 1 geom is faster."""
        return self.geom / self.ioverlay


def read_pairs(root: Path) -> list[Pair]:
    """Every (family, op, size) that criterion's records under ``root`` have for both
    engines, in family, size and operation order.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     for engine, ns in (("geom", 2e6), ("ioverlay", 4e6)):
    ...         where = Path(folder, "fans", f"{engine}_union", "1000", "new")
    ...         where.mkdir(parents=True)
    ...         _ = (where / "estimates.json").write_text(json.dumps(
    ...             {"median": {"point_estimate": ns}}))
    ...     [(p.family, p.op, p.size, p.ratio) for p in read_pairs(Path(folder))]
    [('fans', 'union', 1000, 0.5)]
    """
    medians: dict[tuple[str, str, int, str], float] = {}
    for path in root.glob("*/*_*/*/new/estimates.json"):
        size_dir, bench_dir, family_dir = path.parents[1], path.parents[2], path.parents[3]
        engine, _, op = bench_dir.name.partition("_")
        if engine not in ENGINES or op not in OPS or not size_dir.name.isdigit():
            continue
        estimate = json.loads(path.read_text())["median"]["point_estimate"]
        medians[(family_dir.name, op, int(size_dir.name), engine)] = estimate * 1e-9
    pairs = []
    for (family, op, size, engine), seconds in medians.items():
        other = medians.get((family, op, size, "ioverlay"))
        if engine == "geom" and other is not None:
            pairs.append(Pair(family, op, size, seconds, other))
    return sorted(pairs, key=lambda p: (p.family, p.size, OPS.index(p.op)))


def _time(seconds: float) -> str:
    return f"{seconds * 1e3:.3g} ms" if seconds >= 1e-3 else f"{seconds * 1e6:.3g} µs"


def table(pairs: Sequence[Pair]) -> str:
    """The markdown table: one row per family and size, geom / iOverlay per operation.

    >>> print(table([Pair("fans", "union", 1000, 2e-3, 4e-3)]))
    | family | size | union | intersection | difference | xor |
    |---|---:|---:|---:|---:|---:|
    | fans | 1000 | 2 ms / 4 ms (0.50x) |  |  |  |
    """
    rows: dict[tuple[str, int], dict[str, Pair]] = {}
    for pair in pairs:
        rows.setdefault((pair.family, pair.size), {})[pair.op] = pair
    lines = ["| family | size | " + " | ".join(OPS) + " |", "|---|---:|" + "---:|" * len(OPS)]
    for (family, size), by_op in rows.items():
        cells = [
            f"{_time(p.geom)} / {_time(p.ioverlay)} ({p.ratio:.2f}x)" if p else ""
            for p in (by_op.get(op) for op in OPS)
        ]
        lines.append(f"| {family} | {size} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Print the table of the records under ``--criterion`` (default target/criterion)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--criterion", type=Path, default=Path("target/criterion"))
    args = parser.parse_args(argv)
    pairs = read_pairs(args.criterion)
    if not pairs:
        parser.error(f"no records of both engines under {args.criterion}: run the benches first")
    print(table(pairs))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
