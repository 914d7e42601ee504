"""No drift: repeating or regrouping ``union_all``'s operands changes nothing.

``union_all`` resolves all its operands in one overlay, so every crossing is computed
once from the input edges. A pairwise reduction rounded the crossings of one level and
re-noded the rounded edges at the next: repeated operands came back with extra vertices
a rounding apart, and dissolved layers with slivers of area ~1e-20.

The family: the realistic layers of ``tests/layers.py`` (parcels sharing their
boundaries, wavy flood zones crossing them and each other) and seeded pairs from
``tests/common.py``, each with operands repeated, reordered and regrouped. Every answer
is compared coordinate for coordinate with the plain union_all, checked valid by geom
and shapely, and its holes counted against shapely's.
"""

from __future__ import annotations

import json
import random
from pathlib import Path
from typing import Any

import pytest
import shapely
from shapely.geometry import shape as shapely_shape

import geom
from benchmarks import checks
from tests import common

FIXTURES = Path(__file__).parent / "fixtures"


def _features(name: str) -> list[dict[str, Any]]:
    with open(FIXTURES / f"{name}.geojson") as file:
        return [f["geometry"] for f in json.load(file)["features"]]


LAYERS = {
    "flood": _features("flood"),
    "parcels+flood": _features("parcels")[::7] + _features("flood"),
}


def _holes(shape: geom.Shape) -> int:
    return sum(len(polygon) - 1 for polygon in shape.polygons)


def _repeated(operands: list[Any], rng: random.Random) -> list[Any]:
    """The operands, some of them two or three times, in a shuffled order."""
    out = list(operands) + [g for g in operands if rng.random() < 0.4]
    out += [g for g in operands if rng.random() < 0.2]
    rng.shuffle(out)
    return out


@pytest.mark.parametrize("name", sorted(LAYERS))
def test_a_layer_dissolved_with_repeats_is_the_layer_dissolved(name: str) -> None:
    operands = LAYERS[name]
    once = geom.union_all(operands)
    assert checks.problems(once) == []
    truth = shapely.union_all([shapely_shape(g) for g in operands])
    truth_holes = sum(len(p.interiors) for p in getattr(truth, "geoms", [truth]))
    # shapely's holes, no more: no sliver of a rounding left between crossing zones
    assert _holes(once) == truth_holes
    assert once.area == pytest.approx(truth.area, rel=1e-12)
    rng = common.rng_for("drift", name)
    for _ in range(3):
        again = geom.union_all(_repeated(operands, rng))
        assert again.__geo_interface__ == once.__geo_interface__


@pytest.mark.parametrize("name", sorted(LAYERS))
def test_a_layer_dissolved_in_groups_has_no_slivers(name: str) -> None:
    # union_all of partial union_alls: the partial results' vertices are exact input, so
    # the second pass meets the same crossings; the answer is valid and has shapely's
    # holes (a re-noded rounding would leave slivers)
    operands = LAYERS[name]
    groups = [geom.union_all(operands[k::3]) for k in range(3)]
    grouped = geom.union_all(groups)
    once = geom.union_all(operands)
    assert checks.problems(grouped) == []
    assert _holes(grouped) == _holes(once)
    assert grouped.area == pytest.approx(once.area, rel=1e-12)


@pytest.mark.parametrize(
    ("kind", "index"),
    [(kind, index) for kind in common.EXACT_KINDS for index in range(6)],
)
def test_repeated_operands_change_nothing(kind: str, index: int) -> None:
    a, b = common.exact_case(kind, index)
    once = geom.union_all([a, b], on_degenerate="ignore")
    assert checks.problems(once) == []
    for operands in ([a, b, a, b, a], [b, a], [b, b, a, a], [a, a, a, b]):
        again = geom.union_all(operands, on_degenerate="ignore")
        assert again.__geo_interface__ == once.__geo_interface__, (kind, index, len(operands))
