"""geom's validator against GEOS on the generated cases of ``tests/validity_cases.py``.

On every case the verdict (valid or not) must equal ``shapely.is_valid``, and GEOS's
reason class must be among geom's problem kinds through ``GEOS_KINDS``.
"""

from __future__ import annotations

from collections import Counter
from functools import cache

import pytest
import shapely
import shapely.geometry

import geom
from tests.validity_cases import COUNT, GEOS_KINDS, Case, cases, reason_class

CHUNKS = 10


@cache
def _generated() -> list[tuple[Case, str]]:
    """Every case with GEOS's reason class, computed once for all the tests here."""
    return [
        (c, reason_class(shapely.is_valid_reason(shapely.geometry.shape(c.geometry))))
        for c in cases()
    ]


@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_verdict_and_reason_agree_with_geos(chunk: int) -> None:
    disagreements = []
    for case, reason in _generated()[chunk::CHUNKS]:
        found = geom.validate(case.geometry)
        kinds = {p.kind for p in found}
        ok = not found if reason == "Valid Geometry" else bool(kinds & GEOS_KINDS[reason])
        if not ok:
            disagreements.append((case.family, reason, sorted(kinds), case.geometry))
    assert not disagreements, (len(disagreements), disagreements[:3])


def test_the_cases_cover_every_rule() -> None:
    """Every GEOS reason class the mapping names is met (but an unclosed ring, which
    shapely closes, and a non-finite coordinate, which geom refuses to read)."""
    reasons = Counter(reason for _, reason in _generated())
    assert sum(reasons.values()) == COUNT >= 20_000
    for reason in set(GEOS_KINDS) - {"Ring is not closed", "Invalid Coordinate"}:
        assert reasons[reason] >= 20, reasons
    assert reasons["Valid Geometry"] >= 2_000, reasons
