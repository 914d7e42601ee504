"""geom's validator against GEOS on the generated cases of ``tests/validity_cases.py``.

On every case the verdict (valid or not) must equal ``shapely.is_valid``, and GEOS's
reason class must be among geom's problem kinds through ``GEOS_KINDS``.
"""

from __future__ import annotations

from collections import Counter

import pytest
import shapely
import shapely.geometry

import geom
from tests.validity_cases import COUNT, GEOS_KINDS, cases, reason_class

CHUNKS = 10


@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_verdict_and_reason_agree_with_geos(chunk: int) -> None:
    generated = list(cases())[chunk::CHUNKS]
    disagreements = []
    for case in generated:
        found = geom.validate(case.geometry)
        reason = reason_class(shapely.is_valid_reason(shapely.geometry.shape(case.geometry)))
        kinds = {p.kind for p in found}
        if reason == "Valid Geometry":
            ok = not found
        else:
            ok = bool(kinds & GEOS_KINDS[reason])
        if not ok:
            disagreements.append((case.family, reason, sorted(kinds), case.geometry))
    assert not disagreements, (len(disagreements), disagreements[:3])


def test_the_cases_cover_every_rule() -> None:
    """Every GEOS reason class the mapping names is met (but an unclosed ring, which
    shapely closes, and a non-finite coordinate, which geom refuses to read)."""
    reasons = Counter(
        reason_class(shapely.is_valid_reason(shapely.geometry.shape(c.geometry)))
        for c in cases()
    )
    assert sum(reasons.values()) == COUNT >= 20_000
    for reason in set(GEOS_KINDS) - {"Ring is not closed", "Invalid Coordinate"}:
        assert reasons[reason] >= 20, reasons
    assert reasons["Valid Geometry"] >= 2_000, reasons
