"""Count the work of builds of geom's kernel under callgrind: instructions, data cache
misses and mispredicted branches of one call, each build on the same cases.

Timing two builds in one process (`benchmarks.compare_builds`) is stable to a few per
cent on a quiet machine, but when the shared machine is busy a case's time moves by a
fifth between minutes, and changes worth 1-5 % cannot be told apart. Valgrind's
callgrind counts what the call executes, on a simulated cache and branch predictor, the
same on every run: a change's effect on the kernel's work, exactly. It is not a time —
memory stalls beyond the first-level cache are not counted, and callgrind's predictor is
simpler than a real one — so a change is confirmed in time with `compare_builds`; but it
says which way a small change goes, and by how much, without noise.

Each (build, case) runs in a child process under ``valgrind --tool=callgrind`` with
collection switched on only inside the kernel's entry point (``boolean_many``), one call
after the inputs are built. The summary column ``cost`` weighs the counts as a rough
cycle estimate: instructions, plus 10 per first-level miss and 15 per mispredicted
branch.

Usage::

    .venv/bin/python -m benchmarks.instructions /tmp/before.so /tmp/after.so \\
        --cases holes:1000:union rotated:10000:union

Needs ``valgrind`` (Debian package ``valgrind``) on the path; about 15 s per case and
build at the quick sizes.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from benchmarks.compare_builds import kernel_inputs, load_kernel, parse_case

# The events callgrind records with --cache-sim=yes --branch-sim=yes, in its order.
EVENTS = (
    *("Ir", "Dr", "Dw", "I1mr", "D1mr", "D1mw", "ILmr", "DLmr", "DLmw"),
    *("Bc", "Bcm", "Bi", "Bim"),
)


@dataclass(frozen=True)
class Counts:
    """What one call executed: instructions, first-level cache misses (instruction and
    data), mispredicted branches (conditional and indirect)."""

    instructions: int
    cache_misses: int
    mispredicts: int

    @property
    def cost(self) -> int:
        """A rough cycle estimate: instructions, 10 a first-level miss, 15 a mispredict.

        >>> Counts(1000, 10, 2).cost
        1130
        """
        return self.instructions + 10 * self.cache_misses + 15 * self.mispredicts


def parse_totals(line: str) -> Counts:
    """The counts from callgrind_annotate's ``PROGRAM TOTALS`` line.

    >>> parse_totals("1,000 (100.0%) 5 (100.0%) 6 (100.0%) 1 (100.0%) 2 (100.0%) "
    ...     "3 (100.0%) 0 (0%) 0 (0%) 0 (0%) 50 (100.0%) 4 (100.0%) 7 (100.0%) 1 (100.0%)"
    ...     "  PROGRAM TOTALS")
    Counts(instructions=1000, cache_misses=6, mispredicts=5)
    """
    numbers = [int(x.replace(",", "")) for x in re.findall(r"([\d,]+) \(", line)]
    if len(numbers) < len(EVENTS):
        raise ValueError(f"not a callgrind totals line with {len(EVENTS)} events: {line!r}")
    e = dict(zip(EVENTS, numbers, strict=False))
    return Counts(e["Ir"], e["I1mr"] + e["D1mr"] + e["D1mw"], e["Bcm"] + e["Bim"])


def count(build: Path, case: tuple[str, int, str]) -> Counts:
    """Runs one call of ``case`` on ``build`` under callgrind and returns its counts."""
    family, size, op = case
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        subprocess.run(
            [
                "valgrind",
                "--tool=callgrind",
                f"--callgrind-out-file={out}",
                "--toggle-collect=geom_kernel::boolean_many*",
                "--cache-sim=yes",
                "--branch-sim=yes",
                sys.executable,
                "-m",
                "benchmarks.instructions",
                "--child",
                str(build),
                f"{family}:{size}:{op}",
            ],
            check=True,
            capture_output=True,
        )
        report = subprocess.run(
            ["callgrind_annotate", str(out)], check=True, capture_output=True, text=True
        ).stdout
    totals = next((line for line in report.splitlines() if "PROGRAM TOTALS" in line), None)
    if totals is None:
        raise RuntimeError(f"callgrind_annotate gave no totals for {build} on {case}")
    return parse_totals(totals)


def _child(build: Path, case: tuple[str, int, str]) -> None:
    """The call callgrind watches: the inputs are built first, outside the kernel."""
    family, size, op = case
    kernel = load_kernel(build)
    a, b = kernel_inputs(family, size)
    kernel.boolean(op, a, b)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kernels", nargs="*", type=Path, help="copies of _kernel.abi3.so")
    parser.add_argument("--cases", nargs="+", type=parse_case, default=[])
    parser.add_argument("--child", nargs=2, metavar=("BUILD", "CASE"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        _child(Path(args.child[0]), parse_case(args.child[1]))
        return 0
    if not args.kernels or not args.cases:
        parser.error("give one or more builds and --cases")
    if shutil.which("valgrind") is None or shutil.which("callgrind_annotate") is None:
        parser.error("needs valgrind and callgrind_annotate on the path (Debian: valgrind)")
    for case in args.cases:
        counts = [count(build, case) for build in args.kernels]
        base = counts[0].cost
        cells = [
            f"{build.stem} Ir {c.instructions / 1e6:.2f}M D1m {c.cache_misses / 1e6:.3f}M "
            f"Bm {c.mispredicts / 1e6:.3f}M cost {c.cost / 1e6:.2f}M ({c.cost / base:.3f})"
            for build, c in zip(args.kernels, counts, strict=True)
        ]
        print(f"{case[0]} {case[1]} {case[2]}: " + "  ".join(cells), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
