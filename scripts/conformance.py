"""Run geom on every peer case and write docs/conformance.md.

Usage (from the repository root)::

    python scripts/conformance.py            # writes docs/conformance.md
    python scripts/conformance.py --check    # also exits 1 when an unlisted case fails

The cases are ``$GEOM_PEER_CASES/cases.jsonl``; the rule that judges them and
the list of known exceptions are those of ``tests/peer_cases.py``, the same the
test suite (``tests/test_peer_cases.py``) applies. Besides the peers' verdicts the
report compares every result with the exact answer of the rational oracle
(``benchmarks/oracle.py``), which tells a right answer from one that merely matches a
snap-rounded expectation.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from benchmarks import oracle  # noqa: E402  (needs the repository on the path)
from tests import peer_cases  # noqa: E402  (needs the repository on the path)

COMMAND = "python scripts/conformance.py"
EXACT_RELATIVE = 1e-9
EXACT_FLOOR = 1e-12  # of s^2


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _exact_mismatch(case: dict[str, Any], result: Any) -> tuple[float, float]:
    """``area(R xor T)`` for the true answer T, and the bound it is held to."""
    op, swap = peer_cases.OP_ALIASES[case["op"]]
    a, b = case["a"], case["b"] if case.get("b") is not None else peer_cases.EMPTY
    if swap:
        a, b = b, a
    rule = case.get("fill_rule")
    mismatch = float(oracle.exact_xor_with_truth(result.polygons, op, a, b, rule, rule))
    side = peer_cases.bounding_side(case)
    return mismatch, EXACT_RELATIVE * result.area + EXACT_FLOOR * side * side


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", type=Path, default=REPO / "docs" / "conformance.md")
    parser.add_argument(
        "--check", action="store_true", help="exit 1 when a case outside KNOWN_EXCEPTIONS fails"
    )
    parser.add_argument(
        "--no-exact",
        action="store_true",
        help="skip the comparison with the exact oracle (most of the run time)",
    )
    args = parser.parse_args(argv)

    if not peer_cases.CASES_PATH.exists():
        print(f"no peer cases at {peer_cases.CASES_PATH}", file=sys.stderr)
        return 2
    cases = peer_cases.load_cases()
    started = time.perf_counter()

    suites: list[str] = []
    counts: dict[tuple[str, bool], Counter[str]] = defaultdict(Counter)
    exact: Counter[str] = Counter()
    failures: list[tuple[str, str, str]] = []  # id, judged by, detail
    inexact: list[tuple[str, float, float]] = []
    unexpected: list[str] = []
    degenerate: Counter[str] = Counter()
    for case in cases:
        suite = case["suite"]
        if suite not in suites:
            suites.append(suite)
        with_expectation = peer_cases.has_expectation(case)
        try:
            verdict = peer_cases.judge(case)
        except Exception as error:  # a crash is a failure, reported as such
            verdict = peer_cases.Verdict(
                False, f"{type(error).__name__}: {error}", with_expectation
            )
        tally = counts[(suite, with_expectation)]
        tally["total"] += 1
        if verdict.passed:
            tally["passed"] += 1
            tally[verdict.clause] += 1
        else:
            kind = "expectation" if with_expectation else "identities"
            failures.append((case["id"], kind, verdict.detail))
            if case["id"] not in peer_cases.KNOWN_EXCEPTIONS:
                unexpected.append(case["id"])
        if verdict.warnings:
            degenerate[suite] += 1
        if verdict.result is not None and not args.no_exact:
            mismatch, bound = _exact_mismatch(case, verdict.result)
            exact[suite + ":total"] += 1
            if mismatch <= bound:
                exact[suite] += 1
            else:
                inexact.append((case["id"], mismatch, bound))
    elapsed = time.perf_counter() - started

    lines = [
        "# Conformance on the peer cases",
        "",
        "geom on the 1,509 polygon boolean cases of the peer-case corpus (from the test",
        "suites of polygon-clipping, martinez and iOverlay), judged by the rule of that",
        "folder's README (implemented in `tests/peer_cases.py`, also run by",
        "`tests/test_peer_cases.py`):",
        "",
        "- *with expectation*: `area(R xor E) <= 1e-9 max(area R, area E)` or `<= 1e-12 s^2`",
        "  (*tight*), or for the integer-grid iOverlay cases",
        "  `<= 0.5 (perimeter R + perimeter E) x 1 unit` (*snap*: their expected vertices are",
        "  rounded to integers); any listed alternative may match; R must be valid (OGC).",
        "  E is read as the union of its parts.",
        "- *without expectation*: all four operations give valid output and",
        "  `|A u B| + |A n B| = |A| + |B|`, `|A - B| = |A| - |A n B|`,",
        "  `|A xor B| = |A u B| - |A n B|`.",
        "- *exact*: independent of the peers, `area(R xor T) <= 1e-9 area(R) + 1e-12 s^2` for",
        "  the true result T, computed in rationals by `benchmarks/oracle.py`.",
        "",
        f"Regenerate with `{COMMAND}` (from the repository root).",
        "",
        *(["The exact comparison was skipped (`--no-exact`).", ""] if args.no_exact else []),
        "| suite | with expectation: passed / total (tight, snap) "
        "| without expectation: passed / total | exact / total |",
        "|---|---|---|---|",
    ]
    totals: Counter[str] = Counter()
    for suite in suites:
        with_e, without_e = counts[(suite, True)], counts[(suite, False)]
        for key in ("passed", "total", "tight", "snap"):
            totals["e_" + key] += with_e[key]
            totals["n_" + key] += without_e[key]
        totals["x"] += exact[suite]
        totals["x_total"] += exact[suite + ":total"]
        cell_e = (
            f"{with_e['passed']} / {with_e['total']} ({with_e['tight']}, {with_e['snap']})"
            if with_e["total"]
            else "-"
        )
        cell_n = f"{without_e['passed']} / {without_e['total']}" if without_e["total"] else "-"
        lines.append(
            f"| {suite} | {cell_e} | {cell_n} | {exact[suite]} / {exact[suite + ':total']} |"
        )
    lines.append(
        f"| **all** | **{totals['e_passed']} / {totals['e_total']}** "
        f"({totals['e_tight']}, {totals['e_snap']}) "
        f"| **{totals['n_passed']} / {totals['n_total']}** "
        f"| **{totals['x']} / {totals['x_total']}** |"
    )
    lines += ["", "## Exceptions", ""]
    if peer_cases.KNOWN_EXCEPTIONS:
        lines += [
            "Known exceptions (strict xfail in `tests/test_peer_cases.py`, listed in",
            "`tests/peer_cases.py::KNOWN_EXCEPTIONS`):",
            "",
            "| case | reason |",
            "|---|---|",
        ]
        lines += [f"| `{cid}` | {_cell(why)} |" for cid, why in peer_cases.KNOWN_EXCEPTIONS.items()]
        lines.append("")
    else:
        lines += ["No known exceptions.", ""]
    if failures:
        lines += [
            "Failing cases in this run:",
            "",
            "| case | judged by | detail |",
            "|---|---|---|",
        ]
        lines += [f"| `{cid}` | {kind} | {_cell(detail)} |" for cid, kind, detail in failures]
        lines.append("")
    else:
        lines += ["Every case passes.", ""]
    if inexact:
        lines += [
            "Results that differ from the exact answer:",
            "",
            "| case | area(R xor T) | bound |",
        ]
        lines += ["|---|---|---|"]
        lines += [f"| `{cid}` | {m:.3g} | {b:.3g} |" for cid, m, b in inexact]
        lines.append("")
    if degenerate:
        lines += [
            "Cases with degenerate input rings (fewer than 3 distinct points, dropped with a",
            "`DegenerateGeometryWarning`): "
            + ", ".join(f"{suite} {n}" for suite, n in degenerate.items())
            + ".",
            "",
        ]
    lines += [
        "Notes on the expectations:",
        "",
        "- `martinez:fatal4:union` stores a second part, a triangle (half of A), nested in the",
        "  first; read as one geometry with `make_valid` it becomes a hole (area 558.385, not",
        "  the true 578.385). Read as the union of its parts (the README's semantics) it is right.",
        "- Snap-rounded iOverlay expectations drop slivers narrower than one unit (e.g.",
        "  `ioverlay:test_74:difference` expects nothing where the exact answer is a sliver",
        "  of area 1706.67 and width < 1); geom keeps them, which the *snap* clause accepts.",
        "",
        f"Run time: {elapsed:.1f} s.",
    ]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text("\n".join(lines) + "\n", encoding="utf-8")

    passed = sum(c["passed"] for c in counts.values())
    print(f"{passed} / {len(cases)} peer cases pass; wrote {args.output}")
    if unexpected:
        print(
            f"{len(unexpected)} unexpected failure(s): " + ", ".join(unexpected[:20]),
            file=sys.stderr,
        )
        return 1 if args.check else 0
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
