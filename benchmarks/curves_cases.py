"""The curved benchmark families, seeded: circles and arcs, random cubic blobs,
glyph-like outlines, icon-like compositions, and curves with cusps and loops.

Each case is two operands as SVG path data on a canvas of about 100 units, and
the exact area of their intersection when a closed form exists (the two-disc
lens), else ``None`` (the benchmark then uses geom at a tolerance far finer than
any it measures, whose proven area bound is stated with it).
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

__all__ = ["CurvedCase", "cases", "disc"]

KAPPA = 0.5522847498307936
"""The cubic circle approximation's handle length (4/3 tan(pi/8))."""


@dataclass(frozen=True)
class CurvedCase:
    """One benchmark case: a family, a name, two path-data operands, the exact
    intersection area when known."""

    family: str
    name: str
    a: str
    b: str
    exact_intersection: float | None


def disc(cx: float, cy: float, r: float, clockwise: bool = False) -> str:
    """A circle as two SVG arcs.

    >>> disc(0, 0, 1)
    'M1 0A1 1 0 0 1 -1 0A1 1 0 0 1 1 0Z'
    """
    s = 0 if clockwise else 1
    arc = f"A{r:g} {r:g} 0 0 {s}"
    return f"M{cx + r:g} {cy:g}{arc} {cx - r:g} {cy:g}{arc} {cx + r:g} {cy:g}Z"


def _cubic_circle(cx: float, cy: float, r: float, reverse: bool = False) -> str:
    k = KAPPA * r
    if not reverse:
        return (
            f"M{cx + r} {cy}C{cx + r} {cy + k} {cx + k} {cy + r} {cx} {cy + r}"
            f"C{cx - k} {cy + r} {cx - r} {cy + k} {cx - r} {cy}"
            f"C{cx - r} {cy - k} {cx - k} {cy - r} {cx} {cy - r}"
            f"C{cx + k} {cy - r} {cx + r} {cy - k} {cx + r} {cy}Z"
        )
    return (
        f"M{cx + r} {cy}C{cx + r} {cy - k} {cx + k} {cy - r} {cx} {cy - r}"
        f"C{cx - k} {cy - r} {cx - r} {cy - k} {cx - r} {cy}"
        f"C{cx - r} {cy + k} {cx - k} {cy + r} {cx} {cy + r}"
        f"C{cx + k} {cy + r} {cx + r} {cy + k} {cx + r} {cy}Z"
    )


def _blob(rng: random.Random, cx: float, cy: float, r: float, lobes: int) -> str:
    """A smooth star-shaped closed curve of cubic segments (C1 joins)."""
    angles = [2 * math.pi * i / lobes for i in range(lobes)]
    radii = [r * rng.uniform(0.6, 1.0) for _ in angles]
    points = [
        (cx + q * math.cos(t), cy + q * math.sin(t)) for q, t in zip(radii, angles, strict=True)
    ]
    out = f"M{points[0][0]} {points[0][1]}"
    for i in range(lobes):
        p0, p1 = points[i], points[(i + 1) % lobes]
        prev, nxt = points[i - 1], points[(i + 2) % lobes]
        c1 = (p0[0] + (p1[0] - prev[0]) / 6, p0[1] + (p1[1] - prev[1]) / 6)
        c2 = (p1[0] - (nxt[0] - p0[0]) / 6, p1[1] - (nxt[1] - p0[1]) / 6)
        out += f"C{c1[0]} {c1[1]} {c2[0]} {c2[1]} {p1[0]} {p1[1]}"
    return out + "Z"


def _glyph(x: float) -> str:
    """An 'o'-like bowl with a counter, and a serifed stem: cubic outlines and lines."""
    bowl = _cubic_circle(x, 40, 30) + _cubic_circle(x, 40, 18, reverse=True)
    stem = f"M{x + 22} 5H{x + 38}V75H{x + 22}Z" + f"M{x + 15} 5H{x + 45}V10H{x + 15}Z"
    return bowl + stem


def _rounded_rectangle(x: float, y: float, w: float, h: float, r: float) -> str:
    return (
        f"M{x + r} {y}H{x + w - r}A{r} {r} 0 0 1 {x + w} {y + r}V{y + h - r}"
        f"A{r} {r} 0 0 1 {x + w - r} {y + h}H{x + r}A{r} {r} 0 0 1 {x} {y + h - r}"
        f"V{y + r}A{r} {r} 0 0 1 {x + r} {y}Z"
    )


def cases(seed: int = 7) -> list[CurvedCase]:
    """Every benchmark case.

    >>> [c.family for c in cases()][:2]
    ['circles', 'circles']
    """
    rng = random.Random(seed)
    out = []
    for r, d in ((50.0, 50.0), (1.0, 0.3), (50.0, 99.0)):
        lens = 2 * r * r * math.acos(d / (2 * r)) - d / 2 * math.sqrt(4 * r * r - d * d)
        out.append(
            CurvedCase("circles", f"discs r={r:g} d={d:g}", disc(0, 0, r), disc(d, 0, r), lens)
        )
    for k in range(2):
        a = _blob(rng, 50, 50, 45, 12 + 4 * k)
        b = _blob(rng, 60, 45, 40, 10 + 4 * k)
        out.append(CurvedCase("blobs", f"cubic blobs {k}", a, b, None))
    out.append(CurvedCase("glyphs", "bowl and stem vs bar", _glyph(40), "M0 35H100V45H0Z", None))
    icon = _rounded_rectangle(10, 10, 80, 80, 16)
    badge = "".join(disc(x, y, 12) for x, y in ((30, 30), (70, 30), (50, 70)))
    out.append(CurvedCase("icons", "rounded square vs dots", icon, badge, None))
    loop = "M10 10C90 90 -10 90 70 10Z"  # a cubic with a loop
    cusp = "M20 0C90 60 0 60 70 0Z"  # a cubic with a cusp
    out.append(CurvedCase("cusps", "loop vs cusp", loop, cusp, None))
    return out
