"""geom on the 1,509 peer cases of ``$GEOM_PEER_CASES`` (skipped when absent).

One test per case, named by the case id (``polygon-clipping:...``, ``martinez:...``,
``ioverlay:...``); the rule is in ``tests/peer_cases.py``. Cases geom is known to
fail are strict xfails with their reason, from ``peer_cases.KNOWN_EXCEPTIONS``.
``python scripts/conformance.py`` writes the same results to ``docs/conformance.md``.
"""

from __future__ import annotations

import pytest

from tests import peer_cases

if not peer_cases.CASES_PATH.exists():
    pytest.skip(f"peer cases not found at {peer_cases.CASES_PATH}", allow_module_level=True)

CASES = peer_cases.load_cases()


def _param(case: dict) -> object:
    reason = peer_cases.KNOWN_EXCEPTIONS.get(case["id"])
    marks = [pytest.mark.xfail(reason=reason, strict=True)] if reason else []
    return pytest.param(case, id=case["id"], marks=marks)


def test_known_exceptions_name_real_cases() -> None:
    ids = {case["id"] for case in CASES}
    assert set(peer_cases.KNOWN_EXCEPTIONS) <= ids, set(peer_cases.KNOWN_EXCEPTIONS) - ids


def test_case_count() -> None:
    assert len(CASES) == 1509
    assert len({case["id"] for case in CASES}) == len(CASES)


@pytest.mark.parametrize("case", [_param(c) for c in CASES if peer_cases.has_expectation(c)])
def test_with_expectation(case: dict) -> None:
    verdict = peer_cases.judge(case)
    assert verdict.passed, (
        f"{case['id']} ({case['op']}, fill_rule={case['fill_rule']!r}): {verdict.detail}"
    )


@pytest.mark.parametrize("case", [_param(c) for c in CASES if not peer_cases.has_expectation(c)])
def test_without_expectation(case: dict) -> None:
    verdict = peer_cases.judge(case)
    assert verdict.passed, (
        f"{case['id']} ({case['op']}, fill_rule={case['fill_rule']!r}): {verdict.detail}"
    )
