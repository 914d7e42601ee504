"""geom.batched: whole columns in batched kernel calls give the per-pair answer.

The oracle (:func:`oracle`) normalizes every row and then computes geopandas'
pieces pair by pair, one public geom call each (the candidates from box queries):
on valid layers (the parcels fixture with its holes and islands, overlapping flood
zones, random overlapping rectangles and triangles) the pieces are the same bit for
bit, in the same order; on invalid rows (a bow tie, a needle ring, missing and
empty geometries) they are the same regions. Every output passes geom's validator
and shapely's ``is_valid``.
"""

from __future__ import annotations

import random
import warnings
from typing import Any

import numpy as np
import pytest

import geom
from geom import layer
from geom.index import BoxIndex, meeting_pairs
from tests import layers

shapely = pytest.importorskip("shapely")
geopandas = pytest.importorskip("geopandas")
from shapely.geometry import MultiPolygon, Polygon, box, mapping  # noqa: E402

from geom import batched  # noqa: E402
from geom.dataframes import to_geometries  # noqa: E402

HOWS = ("intersection", "union", "identity", "xor", "difference")


def scattered(seed: int, count: int) -> list[Any]:
    """Rectangles and triangles on a 20 x 20 field, overlapping one another."""
    rng = random.Random(seed)
    out = []
    for k in range(count):
        x, y, w, h = (
            rng.uniform(0, 16),
            rng.uniform(0, 16),
            rng.uniform(0.5, 4),
            rng.uniform(0.5, 4),
        )
        out.append(
            box(x, y, x + w, y + h) if k % 3 else Polygon([(x, y), (x + w, y), (x + w / 3, y + h)])
        )
    return out


def fixture_layers() -> tuple[list[Any], list[Any]]:
    parcels = geopandas.GeoDataFrame.from_features(layers.parcels()["features"][:240])
    flood = geopandas.GeoDataFrame.from_features(layers.flood()["features"])
    return list(parcels.geometry), list(flood.geometry)


def features(geometries: list[Any]) -> list[layer.Feature]:
    """The oracle's layer: each geometry a normalized feature, its row as property."""
    records = [
        {"type": "Feature", "properties": {"row": k}, "geometry": None if g is None else mapping(g)}
        for k, g in enumerate(geometries)
    ]
    normalized, _ = layer.normalized(layer.read_features(records))
    return normalized


def together(shapes: list[geom.Shape]) -> geom.Shape:
    """One operand holding every shape's polygons (their union, under polygon structure)."""
    if len(shapes) == 1:
        return shapes[0]
    rings = [[0]]
    polygons = [[0]]
    for shape in shapes:
        rings.append(shape.ring_offsets[1:] + rings[-1][-1])
        polygons.append(shape.polygon_offsets[1:] + polygons[-1][-1])
    coords = np.concatenate([shape.coords for shape in shapes])
    return geom.Shape(coords, np.concatenate(rings), np.concatenate(polygons))


def oracle(left: list[Any], right: list[Any], how: str) -> list[tuple[int, int, geom.Shape]]:
    """(left row, right row, piece) of geopandas' overlay, pair by pair: each row
    normalized, the intersections of the rows whose boxes meet, each row minus the
    union of the other side's rows its box meets (a row that meets none as it is);
    -1 for the side a piece lacks."""
    kind = "xor" if how == "symmetric_difference" else how
    sides = [[f.region for f in features(rows)] for rows in (left, right)]

    def boxes(shapes: list[geom.Shape]) -> Any:
        return np.array([s.bounds if not s.is_empty else [np.nan] * 4 for s in shapes])

    meets = [
        [BoxIndex(boxes(other)).query(box).tolist() for box in boxes(own)]
        for own, other in ((sides[0], sides[1]), (sides[1], sides[0]))
    ]
    out: list[tuple[int, int, geom.Shape]] = []
    if kind in ("intersection", "union", "identity"):
        for i, a in enumerate(sides[0]):
            out.extend((i, j, geom.intersection(a, sides[1][j])) for j in meets[0][i])
    for side in (0, 1):
        if (side == 0 and kind == "intersection") or (side == 1 and kind not in ("union", "xor")):
            continue
        for k, a in enumerate(sides[side]):
            others = [sides[1 - side][j] for j in meets[side][k] if not sides[1 - side][j].is_empty]
            rest = geom.difference(a, together(others)) if others else a
            out.append((k, -1, rest) if side == 0 else (-1, k, rest))
    return [piece for piece in out if not piece[2].is_empty]


def assert_valid(shapes: list[geom.Shape]) -> None:
    for shape in shapes:
        assert geom.validate(shape) == []
        geometry = shape.to_shapely()
        assert shapely.is_valid(geometry), shapely.is_valid_reason(geometry)


def same_bits(a: geom.Shape, b: geom.Shape) -> bool:
    return (
        np.array_equal(a.coords, b.coords)
        and np.array_equal(a.ring_offsets, b.ring_offsets)
        and np.array_equal(a.polygon_offsets, b.polygon_offsets)
    )


@pytest.mark.parametrize("how", HOWS)
@pytest.mark.parametrize("case", ["fixtures", "scattered"])
def test_overlay_gives_the_per_pair_pieces_bit_for_bit(case: str, how: str) -> None:
    left, right = fixture_layers() if case == "fixtures" else (scattered(1, 60), scattered(2, 50))
    pieces = batched.overlay(batched.ragged(left, "df1 row"), batched.ragged(right, "df2 row"), how)
    expected = oracle(left, right, how)
    assert len(expected) > 20
    assert pieces.left.tolist() == [e[0] for e in expected]
    assert pieces.right.tolist() == [e[1] for e in expected]
    assert all(same_bits(s, e[2]) for s, e in zip(pieces.shapes, expected, strict=True))
    assert_valid(pieces.shapes)


def test_dissolve_is_the_union_of_the_rows() -> None:
    left, _ = fixture_layers()
    column = batched.ragged([*left, None, Polygon()], "df row")
    rows = [k for k in range(len(left)) if k % 3] + [len(left), len(left) + 1]
    union = batched.dissolve(column, rows)
    expected = geom.union_all([left[k] for k in rows if k < len(left)])
    assert union.area == pytest.approx(expected.area, rel=1e-12)
    assert geom.xor(union, expected).area <= 1e-12 * expected.area
    assert 1 < len(union) < len(rows)  # parts and holes: every third parcel is missing
    assert_valid([union])
    assert batched.dissolve(column, [len(left)]).is_empty


def invalid_rows() -> list[Any]:
    bow_tie = Polygon([(0, 0), (2, 2), (2, 0), (0, 2)])
    with_needle = MultiPolygon([box(5, 5, 6, 6), Polygon([(7, 7), (8, 8), (9, 9)])])
    return [bow_tie, with_needle, None, Polygon(), box(20, 20, 21, 21)]


@pytest.mark.parametrize("how", HOWS)
def test_invalid_rows_are_made_valid_and_warned_about_once(how: str) -> None:
    left, right = invalid_rows(), [box(1, 0, 3, 3), box(5.5, 5.5, 8, 8), box(0, 0, 0.5, 0.5)]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pieces = batched.overlay(
            batched.ragged(left, "df1 row"), batched.ragged(right, "df2 row"), how
        )
    messages = [str(w.message) for w in caught]
    assert messages == [
        "df1: 1 degenerate ring (fewer than 3 distinct points on the grid, or all on one "
        "line) contributed nothing: feature 1, polygon 1, ring 0"
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        expected = oracle(left, right, how)
    assert pieces.left.tolist() == [e[0] for e in expected]
    assert pieces.right.tolist() == [e[1] for e in expected]
    for shape, (_, _, piece) in zip(pieces.shapes, expected, strict=True):
        assert geom.xor(shape, piece).area <= 1e-12
        assert shape.area == pytest.approx(piece.area, rel=1e-12)
    assert_valid(pieces.shapes)


def test_a_row_the_kernel_refuses_is_named() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # shapely's, on making it
        bad = Polygon([(0, 0), (np.nan, 0), (1, 1)])
    column = batched.ragged([box(0, 0, 1, 1), bad], "df1 row")
    other = batched.ragged([box(5, 5, 6, 6)], "df2 row")  # meets nothing: still refused
    message = r"^df1: feature 1, polygon 0, ring 0, vertex 1: non-finite coordinate"
    with pytest.raises(geom.InvalidGeometryError, match=message):
        batched.overlay(column, other, "intersection")
    with pytest.raises(geom.InvalidGeometryError, match=message.replace("df1", "df2")):
        batched.overlay(other, batched.ragged([box(0, 0, 1, 1), bad], "df2 row"), "union")
    huge = batched.ragged([box(0, 0, 1, 1), box(0, 0, 1e20, 1)], "df row")
    with pytest.raises(geom.InvalidGeometryError, match=r"^df: feature 1, .*too large"):
        batched.dissolve(huge, [0, 1], grid_size=1.0)
    with pytest.raises(geom.GeoJSONError, match="df row 1: LineString is not polygonal"):
        batched.ragged([box(0, 0, 1, 1), shapely.LineString([(0, 0), (1, 1)])], "df row")


@pytest.mark.parametrize(
    "rows",
    [
        [box(0, 0, 1, 2), None, Polygon(), box(3, 0, 4, 1)],
        [MultiPolygon([box(0, 0, 1, 2)]), Polygon(), None, box(3, 0, 4, 1)],
    ],
)
def test_ragged_rows_missing_and_empty(rows: list[Any]) -> None:
    column = batched.ragged(rows, "row")
    assert len(column) == 4
    assert column.has_polygons().tolist() == [True, False, False, True]
    assert np.isnan(column.boxes[1:3]).all()
    assert column.boxes[3].tolist() == [3, 0, 4, 1]
    assert column.shape([3, 1, 0]).area == 3.0
    assert column.row_shape(2).is_empty
    assert column.row_shape(3).area == 1.0


def test_to_geometries_in_one_call() -> None:
    shapes = [
        geom.union_all([box(0, 0, 1, 1)]),
        geom.union_all([]),
        geom.union_all([box(0, 0, 1, 1), box(3, 3, 4, 4)]),
        geom.union_all([Polygon([(0, 0, 1), (1, 0, 1), (1, 1, 1)])]),
    ]
    out = to_geometries(shapes)
    assert [g.geom_type for g in out] == ["Polygon", "MultiPolygon", "MultiPolygon", "Polygon"]
    for shape, geometry in zip(shapes, out, strict=True):
        whole = shape.to_shapely()
        assert (whole.geoms[0] if len(whole.geoms) == 1 else whole).equals_exact(geometry, 0)
    assert out[3].has_z


@pytest.mark.parametrize("capacity", [2, 16])
@pytest.mark.parametrize("dimension", [2, 3])
def test_query_pairs_are_the_single_queries(capacity: int, dimension: int) -> None:
    rng = np.random.default_rng(capacity + dimension)
    low = rng.uniform(0, 100, (700, dimension))
    boxes = np.hstack([low, low + rng.uniform(0, 8, (700, dimension))])
    boxes[[3, 50]] = np.nan
    queries = np.vstack([boxes[:400] + 1.5, np.full((1, 2 * dimension), np.nan)])
    index = BoxIndex(boxes, node_capacity=capacity)
    which, ids = index.query_pairs(queries)
    expected = [(q, int(k)) for q in range(len(queries)) for k in index.query(queries[q])]
    assert list(zip(which.tolist(), ids.tolist(), strict=True)) == expected
    assert len(expected) > 300
    empty = BoxIndex(np.empty((0, 4))).query_pairs(
        queries[:, :4] if dimension == 2 else np.empty((0, 4))
    )
    assert [a.tolist() for a in empty] == [[], []]


@pytest.mark.parametrize(
    ("many", "few"), [(600, 40), (40, 600), (50, 50), (3000, 200), (200, 3000)]
)
def test_meeting_pairs_index_the_larger_side(many: int, few: int) -> None:
    rng = np.random.default_rng(many + few)

    def boxes(count: int) -> Any:
        low = rng.uniform(0, 100, (count, 2))
        out = np.hstack([low, low + rng.uniform(0, 12, (count, 2))])
        out[count // 3] = np.nan
        return out

    a, b = boxes(many), boxes(few)
    i, j = meeting_pairs(a, b)
    index = BoxIndex(b)
    expected = [(q, int(k)) for q in range(len(a)) for k in index.query(a[q])]
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == expected
    assert len(expected) > 30


def test_an_unknown_how_is_refused() -> None:
    column = batched.ragged([box(0, 0, 1, 1)], "df1 row")
    with pytest.raises(ValueError, match=r"how must be one of .*; got 'mosaic'"):
        batched.overlay(column, column, "mosaic")
    assert len(batched.overlay(column, column, "symmetric_difference").shapes) == 0
