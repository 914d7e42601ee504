"""Fans: wedges sharing one apex, alternate ones in each operand (``benchmarks.families``).

Every wedge edge ends at the apex, shared by the two operands in opposite directions;
the difference is every other wedge, all touching at the apex. There the restoring of
input vertices sees every spoke's box meet every other's, and the validator sees every
pair of spokes meet. Each answer is held to the exact rational area of the oracle, to a
zero-area xor with the true point set, and to geom's validator and shapely's; the apex
sits on the grid (the origin) or off it (shifted by a fine offset, so it is rounded and
restored too).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import geom
from benchmarks import checks, families, oracle

OPS = ("union", "intersection", "difference", "xor")


def fan(size: int, seed: int, shift: tuple[float, float]) -> tuple[Any, Any]:
    """The fans case of ``size`` wedges as two GeoJSON MultiPolygons, moved by ``shift``."""
    case = families.fans(size, seed)
    out = []
    for p in (case.a, case.b):
        moved = families.Polygons(p.coords + np.array(shift), p.ring_offsets, p.polygon_offsets)
        out.append(moved.to_geojson())
    return out[0], out[1]


@pytest.mark.parametrize("shift", [(0.0, 0.0), (0.1, -0.3), (1e-9, 3.7)])
@pytest.mark.parametrize(("size", "seed"), [(24, 0), (41, 1)])
def test_fans_match_the_exact_areas_and_are_valid(
    size: int, seed: int, shift: tuple[float, float]
) -> None:
    a, b = fan(size, seed, shift)
    truth = oracle.boolean_areas(a, b)
    assert truth["intersection"] == 0
    for op in OPS:
        result = getattr(geom, op)(a, b)
        assert oracle.exact_area_of_output(result.polygons) == truth[op], op
        assert oracle.exact_xor_with_truth(result.polygons, op, a, b) == 0, op
        assert checks.problems(result) == [], op
    # The wedges of A come back apart, touching at the apex only.
    assert len(geom.difference(a, b).polygons) == len(a["coordinates"])


def test_a_large_fan_difference_is_valid_and_its_apex_is_judged_whole() -> None:
    a, b = fan(2000, 0, (0.1, -0.3))
    result = geom.difference(a, b)
    assert len(result.polygons) == 1000
    assert checks.problems(result) == []
    # The same wedges with the first turned most of the way over its neighbour: the
    # rings cross at the apex and beyond, which the validator still reports.
    wedges = [np.asarray(p[0]) for p in result.polygons]
    apex = np.array([0.1, -0.3])
    turn = 1.8 * 2 * np.pi / 2000
    c, s = np.cos(turn), np.sin(turn)
    wedges[0] = apex + (wedges[0] - apex) @ np.array([[c, s], [-s, c]])
    bad = {"type": "MultiPolygon", "coordinates": [[w.tolist()] for w in wedges]}
    assert geom.validate(result) == []
    assert [p.polygon for p in geom.validate(bad) if p.kind == "overlap"][:1] == [0]
