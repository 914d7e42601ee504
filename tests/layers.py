"""The realistic layers in ``tests/fixtures/``, generated from a seed.

``parcels.geojson``
    3000 parcels tiling a 60 x 50 grid of jittered cells near 13.3 E, 52.45 N
    (about 110 m each). Neighbours share their boundary vertex for vertex: the
    edges carry up to two extra jittered points, made once per edge. About one
    parcel in sixteen has a courtyard hole, and a third of those a kiosk inside
    the hole (a MultiPolygon). Properties: ``parcel_id``, ``block`` (10 x 10
    cells), ``zone`` (one per block, with some parcels that differ), ``year``,
    ``value``; the Feature ``id`` is the parcel's index.
``flood.geojson``
    24 overlapping wavy flood zones over the same area, a quarter of them with
    an island of dry ground (a hole). Properties: ``name``, ``zone`` (a name the
    parcels use too, to exercise overlay's suffixes), ``risk``.

All randomness is one :class:`random.Random` per file, seeded by a string, so
the output is the same on every Python. Rewrite both files with::

    .venv/bin/python -m tests.layers

``tests/test_cli_layers.py`` checks that the committed files are what this
module generates, so they cannot drift apart.
"""

from __future__ import annotations

import json
import math
import random
from pathlib import Path
from typing import Any

FIXTURES = Path(__file__).resolve().parent / "fixtures"

ORIGIN = (13.30, 52.45)
CELL = (0.0016, 0.001)  # degrees of longitude and latitude: about 110 m by 110 m there
COLUMNS, ROWS = 60, 50
BLOCK = 10
ZONES = ("residential", "commercial", "industrial", "park", "agricultural", "mixed")
DECIMALS = 7  # about a centimetre

Point = tuple[float, float]
Node = tuple[int, int]


def _degrees(x: float, y: float) -> Point:
    """Cell units to rounded degrees."""
    return (
        round(ORIGIN[0] + x * CELL[0], DECIMALS),
        round(ORIGIN[1] + y * CELL[1], DECIMALS),
    )


def parcels(seed: str = "parcels") -> dict[str, Any]:
    """The parcels FeatureCollection."""
    rng = random.Random(seed)
    nodes = {
        (i, j): (i + rng.uniform(-0.25, 0.25), j + rng.uniform(-0.25, 0.25))
        for i in range(COLUMNS + 1)
        for j in range(ROWS + 1)
    }
    edges: dict[tuple[Node, Node], list[Point]] = {}

    def walk(start: Node, end: Node) -> list[Point]:
        """The edge's points from ``start`` up to, not including, ``end``."""
        key = (min(start, end), max(start, end))
        if key not in edges:
            (x0, y0), (x1, y1) = nodes[key[0]], nodes[key[1]]
            dx, dy = x1 - x0, y1 - y0
            length = math.hypot(dx, dy)
            extra = rng.choice((0, 1, 1, 2))
            points = [(x0, y0)]
            for m in range(1, extra + 1):
                t, offset = m / (extra + 1), rng.uniform(-0.08, 0.08)  # offset: across the edge
                points.append(
                    (x0 + t * dx - offset * dy / length, y0 + t * dy + offset * dx / length)
                )
            points.append((x1, y1))
            edges[key] = [_degrees(x, y) for x, y in points]
        points = edges[key] if key[0] == start else edges[key][::-1]
        return points[:-1]

    zone_of_block = {
        (bi, bj): rng.choice(ZONES) for bi in range(COLUMNS // BLOCK) for bj in range(ROWS // BLOCK)
    }
    features = []
    for j in range(ROWS):
        for i in range(COLUMNS):
            corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]  # counter-clockwise
            shell = [p for k in range(4) for p in walk(corners[k], corners[(k + 1) % 4])]
            rings = [[*shell, shell[0]]]
            polygons = [rings]
            if rng.random() < 1 / 16:
                low, high = 0.38 + rng.uniform(0, 0.04), 0.62 - rng.uniform(0, 0.04)
                hole = [(low, low), (low, high), (high, high), (high, low), (low, low)]  # clockwise
                rings.append([_degrees(i + x, j + y) for x, y in hole])
                if rng.random() < 1 / 3:
                    kiosk = [(0.46, 0.46), (0.54, 0.46), (0.54, 0.54), (0.46, 0.54), (0.46, 0.46)]
                    polygons.append([[_degrees(i + x, j + y) for x, y in kiosk]])
            block = (i // BLOCK, j // BLOCK)
            zone = zone_of_block[block] if rng.random() > 0.08 else rng.choice(ZONES)
            geometry: dict[str, Any] = (
                {"type": "Polygon", "coordinates": polygons[0]}
                if len(polygons) == 1
                else {"type": "MultiPolygon", "coordinates": polygons}
            )
            number = len(features)
            features.append(
                {
                    "type": "Feature",
                    "id": number,
                    "properties": {
                        "parcel_id": f"P-{number:05d}",
                        "block": f"B{block[0]}{block[1]}",
                        "zone": zone,
                        "year": rng.randrange(1890, 2024),
                        "value": rng.randrange(50, 5000) * 1000,
                    },
                    "geometry": geometry,
                }
            )
    return {"type": "FeatureCollection", "features": features}


def flood(seed: str = "flood") -> dict[str, Any]:
    """The flood zones FeatureCollection."""
    rng = random.Random(seed)
    features = []
    for number in range(24):
        cx, cy = rng.uniform(0, COLUMNS), rng.uniform(0, ROWS)
        radius = rng.uniform(2, 6)
        waves, phase, depth = rng.randrange(2, 6), rng.uniform(0, math.tau), rng.uniform(0.1, 0.3)
        count = rng.randrange(24, 48)
        shell = []
        for k in range(count):
            angle = math.tau * k / count
            r = radius * (1 + depth * math.sin(waves * angle + phase))
            shell.append(_degrees(cx + r * math.cos(angle), cy + r * math.sin(angle)))
        rings = [[*shell, shell[0]]]
        if rng.random() < 0.25:
            island = []
            for k in range(12):
                angle = -math.tau * k / 12  # clockwise
                r = 0.3 * radius * (1 - depth)
                island.append(_degrees(cx + r * math.cos(angle), cy + r * math.sin(angle)))
            rings.append([*island, island[0]])
        features.append(
            {
                "type": "Feature",
                "properties": {
                    "name": f"F{number:02d}",
                    "zone": rng.choice(("flood-A", "flood-B")),
                    "risk": rng.randrange(1, 4),
                },
                "geometry": {"type": "Polygon", "coordinates": rings},
            }
        )
    return {"type": "FeatureCollection", "features": features}


LAYERS = {"parcels.geojson": parcels, "flood.geojson": flood}


def text(layer: dict[str, Any]) -> str:
    """The file's text: one feature a line, so that diffs stay readable."""
    lines = [json.dumps(feature, separators=(",", ":")) for feature in layer["features"]]
    return '{"type":"FeatureCollection","features":[\n' + ",\n".join(lines) + "\n]}\n"


def main() -> None:
    for name, make in LAYERS.items():
        (FIXTURES / name).write_text(text(make()))


if __name__ == "__main__":
    main()
