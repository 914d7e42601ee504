"""Seeded benchmark inputs: pairs of polygon operands in geom's flat layout.

Every family is a function ``family(size, seed=0) -> Case``; the same arguments give
the same coordinates on every machine (numpy's PCG64 seeded from the family name, the
size and the seed). Operands are :class:`Polygons` in the layout of
``docs/kernel-ffi.md``: ``coords`` (n, 2) float64 with every ring open, ring after
ring, ``ring_offsets`` and ``polygon_offsets``. Rings follow RFC 7946 (shells
counter-clockwise, holes clockwise), so engines that read rings under the non-zero
rule (Clipper, manifold3d, Skia) see the same regions as engines that read polygon
structure (geom, shapely). Every operand is a valid OGC (multi)polygon.

``size`` is the family's own parameter (vertices per operand, squares, holes, cells);
``Case.vertices`` is the total vertex count of both operands, the x axis of the plots.

>>> from benchmarks import families
>>> case = families.FAMILIES["stars"].make(100)
>>> case.vertices, case.a.coords.shape
(200, (100, 2))

Other developers may reuse the generators: ``families.generate("circles", 10_000)``.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "FAMILIES",
    "Case",
    "Family",
    "Polygons",
    "checkerboard",
    "circles",
    "closed_rings",
    "coastlines",
    "fans",
    "far",
    "generate",
    "grid",
    "holes",
    "many_holes",
    "rng",
    "rotated",
    "smooth_blobs",
    "spiky_stars",
]

TAU = 2.0 * math.pi


@dataclass(frozen=True)
class Polygons:
    """A (multi)polygon in geom's flat layout (open rings, RFC 7946 winding)."""

    coords: NDArray[np.float64]
    ring_offsets: NDArray[np.int64]
    polygon_offsets: NDArray[np.int64]

    @property
    def vertices(self) -> int:
        return len(self.coords)

    @property
    def rings(self) -> list[NDArray[np.float64]]:
        """Each ring's vertices (views into ``coords``)."""
        return np.split(self.coords, self.ring_offsets[1:-1]) if len(self.coords) else []

    def area(self) -> float:
        """Signed shoelace sum (holes are clockwise, so they subtract)."""
        return float(ring_areas(self.coords, self.ring_offsets, np.longdouble).sum())

    def to_geojson(self) -> dict[str, object]:
        """A GeoJSON MultiPolygon (rings closed), e.g. for the exact oracle."""
        rings = [r.tolist() + [r[0].tolist()] for r in self.rings]
        polygons = [
            rings[self.polygon_offsets[p] : self.polygon_offsets[p + 1]]
            for p in range(len(self.polygon_offsets) - 1)
        ]
        return {"type": "MultiPolygon", "coordinates": polygons}

    @classmethod
    def from_rings(cls, polygons: Sequence[Sequence[NDArray[np.float64]]]) -> Polygons:
        """From polygons given as lists of rings (shell first), each an (k, 2) array."""
        rings = [np.asarray(r, dtype=np.float64) for polygon in polygons for r in polygon]
        lengths = [len(r) for r in rings]
        counts = [len(polygon) for polygon in polygons]
        coords = np.concatenate(rings) if rings else np.zeros((0, 2))
        return cls(
            np.ascontiguousarray(coords),
            np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
            np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
        )


@dataclass(frozen=True)
class Case:
    """One benchmark input: operands ``a`` and ``b`` of a family at a size."""

    family: str
    size: int
    seed: int
    a: Polygons
    b: Polygons

    @property
    def vertices(self) -> int:
        return self.a.vertices + self.b.vertices

    @property
    def name(self) -> str:
        return f"{self.family}-{self.size}"


@dataclass(frozen=True)
class Family:
    """A generator with the sizes the quick and full runs use."""

    name: str
    description: str
    generator: Callable[[int, int], Case]
    quick: tuple[int, ...]
    full: tuple[int, ...]
    size_unit: str = "vertices per operand"
    tags: tuple[str, ...] = field(default=())
    #: The size of a ``--sizes smallest`` run (the harness's test) when the sizes the
    #: runs time are too large for it; by default the least of those.
    smallest: int | None = None

    def make(self, size: int, seed: int = 0) -> Case:
        return self.generator(size, seed)


def rng(family: str, size: int, seed: int = 0) -> np.random.Generator:
    """The generator of a (family, size, seed): stable across runs and machines."""
    return np.random.default_rng([zlib.crc32(family.encode()), size, seed])


def ring_areas(
    coords: NDArray[np.float64], ring_offsets: NDArray[np.int64], dtype: type = np.float64
) -> NDArray:
    """Signed area of every ring, measured about the ring's first vertex (so that
    coordinates far from the origin lose nothing to cancellation), computed in ``dtype``
    (``np.longdouble`` makes the sum's rounding negligible where numpy has 80-bit floats)."""
    lengths = np.diff(ring_offsets)
    if len(coords) == 0:
        return np.zeros(len(lengths), dtype=dtype)
    starts = ring_offsets[:-1]
    ring_of = np.repeat(np.arange(len(lengths)), lengths)
    points = np.asarray(coords, dtype=dtype)
    local = points - points[starts[ring_of]]
    following = np.arange(1, len(coords) + 1)
    nonempty = lengths > 0
    following[ring_offsets[1:][nonempty] - 1] = starts[nonempty]
    x, y = local[:, 0], local[:, 1]
    cross = x * y[following] - x[following] * y
    sums = np.add.reduceat(cross, starts[nonempty]) if nonempty.any() else np.zeros(0, dtype)
    out = np.zeros(len(lengths), dtype=dtype)
    out[nonempty] = sums / 2
    return out


def closed_rings(
    coords: NDArray[np.float64], ring_offsets: NDArray[np.int64]
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The same rings with each first vertex repeated at its end (shapely's layout)."""
    lengths = np.diff(ring_offsets)
    closed_offsets = ring_offsets + np.arange(len(ring_offsets))
    ring_of = np.repeat(np.arange(len(lengths)), lengths + 1)
    position = np.arange(len(coords) + len(lengths)) - closed_offsets[ring_of]
    source = np.where(position == lengths[ring_of], 0, position) + ring_offsets[ring_of]
    return coords[source], closed_offsets


# --------------------------------------------------------------------------- shapes


def _polar(theta: NDArray[np.float64], r: NDArray[np.float64], cx: float, cy: float) -> NDArray:
    return np.column_stack([cx + r * np.cos(theta), cy + r * np.sin(theta)])


def _star(g: np.random.Generator, n: int, cx: float, cy: float) -> NDArray[np.float64]:
    """A spiky star: ``n`` jittered angles, independent radii in [0.25, 1]."""
    theta = TAU * (np.arange(n) + 0.8 * g.random(n)) / n
    r = g.uniform(0.25, 1.0, n)
    return _polar(theta, r, cx, cy)


def _blob(g: np.random.Generator, n: int, cx: float, cy: float) -> NDArray[np.float64]:
    """A smooth blob: radius 1 plus six low harmonics with random phases."""
    theta = TAU * np.arange(n) / n + g.random() * TAU / n
    r = np.ones(n)
    for k in range(1, 7):
        r += g.uniform(0.0, 0.25 / k) * np.cos(k * theta + g.random() * TAU)
    return _polar(theta, r, cx, cy)


def _coastline(g: np.random.Generator, n: int, cx: float, cy: float) -> NDArray[np.float64]:
    """A fractal coastline: log-radius is periodic fractional Brownian noise (spectral
    synthesis, power spectrum k^-2.5, Hurst exponent 0.75, box dimension about 1.25)
    sampled at ``n`` equal angles. Star-shaped around the centre, hence simple."""
    k = np.arange(1, n // 2 + 1)
    amplitude = k**-1.25
    spectrum = np.zeros(n // 2 + 1, dtype=np.complex128)
    spectrum[1:] = amplitude * (g.standard_normal(len(k)) + 1j * g.standard_normal(len(k)))
    noise = np.fft.irfft(spectrum, n)
    noise *= 0.35 / noise.std()
    theta = TAU * np.arange(n) / n
    return _polar(theta, np.exp(noise), cx, cy)


def _circle(n: int, radius: float, cx: float, cy: float, phase: float = 0.0) -> NDArray:
    theta = TAU * (np.arange(n) + phase) / n
    return _polar(theta, np.full(n, radius), cx, cy)


def _square(x0: float, y0: float, side: float) -> NDArray[np.float64]:
    return np.array([[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side]])


def _single(ring: NDArray[np.float64]) -> Polygons:
    return Polygons.from_rings([[ring]])


def _rotate(points: NDArray[np.float64], angle: float, cx: float, cy: float) -> NDArray:
    c, s = math.cos(angle), math.sin(angle)
    x, y = points[:, 0] - cx, points[:, 1] - cy
    return np.column_stack([cx + c * x - s * y, cy + s * x + c * y])


# --------------------------------------------------------------------------- families


def spiky_stars(size: int, seed: int = 0) -> Case:
    """Two random spiky stars of ``size`` vertices each, centres 0.18 apart."""
    g = rng("stars", size, seed)
    return Case(
        "stars", size, seed, _single(_star(g, size, 0.0, 0.0)), _single(_star(g, size, 0.15, 0.1))
    )


def smooth_blobs(size: int, seed: int = 0) -> Case:
    """Two smooth random blobs of ``size`` vertices each, offset by (0.4, 0.2)."""
    g = rng("blobs", size, seed)
    return Case(
        "blobs", size, seed, _single(_blob(g, size, 0.0, 0.0)), _single(_blob(g, size, 0.4, 0.2))
    )


def coastlines(size: int, seed: int = 0) -> Case:
    """Two fractal coastlines ("islands") of ``size`` vertices each."""
    g = rng("coastlines", size, seed)
    a = _coastline(g, size, 0.0, 0.0)
    b = _coastline(g, size, 0.3, 0.2)
    return Case("coastlines", size, seed, _single(a), _single(b))


def circles(size: int, seed: int = 0) -> Case:
    """Two unit circles of ``size`` vertices each, centres (0, 0) and (0.5, 0.25)."""
    g = rng("circles", size, seed)
    phase = float(g.random())
    return Case(
        "circles",
        size,
        seed,
        _single(_circle(size, 1.0, 0.0, 0.0)),
        _single(_circle(size, 1.0, 0.5, 0.25, phase)),
    )


def grid(size: int, seed: int = 0) -> Case:
    """About ``size`` disjoint small squares (an m x m grid, m = round(sqrt(size))) as
    one multipolygon, against one large square rotated by 0.3 rad over its middle."""
    g = rng("grid", size, seed)
    m = max(1, round(math.sqrt(size)))
    squares = [[_square(i, j, 0.7)] for j in range(m) for i in range(m)]
    centre = m / 2.0 + g.uniform(-0.1, 0.1)
    side = 0.75 * m
    big = _square(centre - side / 2, centre - side / 2, side)
    return Case(
        "grid",
        size,
        seed,
        Polygons.from_rings(squares),
        _single(_rotate(big, 0.3, centre, centre)),
    )


def holes(size: int, seed: int = 0) -> Case:
    """A disc with ``size`` octagonal holes (on a jittered lattice) against a spiky star
    of ``max(100, size)`` vertices."""
    g = rng("holes", size, seed)
    m = max(1, math.ceil(math.sqrt(size * 4 / math.pi)) + 1)
    spacing = 1.7 / m
    centres = []
    for j in range(m + 1):
        for i in range(m + 1):
            x, y = -0.85 + i * spacing, -0.85 + j * spacing
            if math.hypot(x, y) < 0.85:
                centres.append((x, y))
    picked = g.permutation(len(centres))[:size]
    ring_holes = []
    for index in sorted(picked):
        x, y = centres[index]
        x += g.uniform(-0.1, 0.1) * spacing
        y += g.uniform(-0.1, 0.1) * spacing
        ring_holes.append(_circle(8, 0.3 * spacing, x, y, float(g.random()))[::-1])
    disc = _circle(max(64, size), 1.0, 0.0, 0.0)
    star = _star(g, max(100, size), 0.1, 0.05) * np.array([1.1, 1.1])
    return Case("holes", size, seed, Polygons.from_rings([[disc, *ring_holes]]), _single(star))


def checkerboard(size: int, seed: int = 0) -> Case:
    """The black against the white cells of an m x m checkerboard (m = round(sqrt(size))):
    every edge of one operand lies on an edge of the other, in the opposite direction."""
    del seed  # nothing random: the degeneracy is the point
    m = max(2, round(math.sqrt(size)))
    black = [[_square(i, j, 1.0)] for j in range(m) for i in range(m) if (i + j) % 2 == 0]
    white = [[_square(i, j, 1.0)] for j in range(m) for i in range(m) if (i + j) % 2 == 1]
    return Case("checkerboard", size, 0, Polygons.from_rings(black), Polygons.from_rings(white))


def rotated(size: int, seed: int = 0) -> Case:
    """A fractal coastline of ``size`` vertices against itself rotated by 1e-9 rad about
    a point near its centre: nearly coincident edges everywhere."""
    g = rng("rotated", size, seed)
    ring = _coastline(g, size, 0.0, 0.0)
    return Case("rotated", size, seed, _single(ring), _single(_rotate(ring, 1e-9, 0.013, -0.007)))


def far(size: int, seed: int = 0) -> Case:
    """Two fractal coastlines of ``size`` vertices each, of extent about 4, at (1e7, 1e7):
    float64 keeps only about 2e-9 of absolute resolution there."""
    g = rng("far", size, seed)
    a = _coastline(g, size, 0.0, 0.0) + 1e7
    b = _coastline(g, size, 0.3, 0.2) + 1e7
    return Case("far", size, seed, _single(a), _single(b))


def fans(size: int, seed: int = 0) -> Case:
    """``size`` wedges of one disc sharing their apex at the origin, the even ones one
    multipolygon and the odd ones the other: ``size`` edges meet at one point, each
    shared by the two operands (in opposite directions)."""
    g = rng("fans", size, seed)
    n = max(2, size + size % 2)
    # jittered angles, so that no three wedge edges fall on a line by symmetry
    theta = (np.arange(n) + g.uniform(-0.3, 0.3, n)) * (TAU / n)
    rim = _polar(theta, np.ones(n), 0.0, 0.0)
    wedges = [[np.array([[0.0, 0.0], rim[k], rim[(k + 1) % n]])] for k in range(n)]
    return Case(
        "fans", size, seed, Polygons.from_rings(wedges[0::2]), Polygons.from_rings(wedges[1::2])
    )


def many_holes(size: int, seed: int = 0) -> Case:
    """About ``size`` disjoint small squares (an m x m grid) as one multipolygon, against
    one large square around all of them: the xor is one shell with ``size`` holes."""
    del seed  # nothing random
    m = max(1, round(math.sqrt(size)))
    squares = [[_square(i, j, 0.6)] for j in range(m) for i in range(m)]
    big = _square(-0.5, -0.5, m + 0.1)
    return Case("many_holes", size, 0, Polygons.from_rings(squares), _single(big))


FAMILIES: dict[str, Family] = {
    f.name: f
    for f in [
        Family(
            "stars",
            "random spiky stars",
            spiky_stars,
            quick=(100,),
            full=(100, 1_000, 10_000),
        ),
        Family(
            "blobs",
            "smooth random blobs",
            smooth_blobs,
            quick=(10_000, 50_000),
            full=(1_000, 10_000, 100_000, 1_000_000),
        ),
        Family(
            "coastlines",
            "fractal coastlines",
            coastlines,
            quick=(1_000, 10_000),
            full=(1_000, 10_000, 100_000, 250_000),
        ),
        Family(
            "circles",
            "two large offset circles",
            circles,
            quick=(10_000, 50_000),
            full=(10_000, 100_000, 1_000_000),
        ),
        Family(
            "grid",
            "grid of small squares against a rotated large square",
            grid,
            quick=(100, 2_500),
            full=(100, 1_000, 10_000, 100_000),
            size_unit="squares",
        ),
        Family(
            "holes",
            "disc with many holes against a star",
            holes,
            quick=(10, 1_000),
            full=(10, 100, 1_000, 10_000),
            size_unit="holes",
        ),
        Family(
            "checkerboard",
            "checkerboard of edge-sharing squares (black against white)",
            checkerboard,
            quick=(100, 2_500),
            full=(100, 1_000, 10_000, 100_000),
            size_unit="cells",
        ),
        Family(
            "rotated",
            "a coastline against itself rotated by 1e-9 rad",
            rotated,
            quick=(100, 10_000),
            full=(100, 1_000, 10_000, 100_000),
        ),
        Family(
            "far",
            "coastlines far from the origin (offset 1e7)",
            far,
            quick=(100, 10_000),
            full=(100, 1_000, 10_000, 100_000),
        ),
        Family(
            "fans",
            "wedges through one apex, alternate ones in each operand",
            fans,
            quick=(1_000, 2_000),
            full=(1_000, 2_000, 4_000),
            size_unit="wedges",
            smallest=50,
        ),
        Family(
            "many_holes",
            "small squares against one large square around them all",
            many_holes,
            quick=(10_000, 40_000),
            full=(10_000, 22_500, 40_000, 90_000),
            size_unit="squares",
            smallest=100,
        ),
    ]
}


def generate(family: str, size: int, seed: int = 0) -> Case:
    """The case of ``family`` at ``size`` (see :data:`FAMILIES` for the names)."""
    return FAMILIES[family].make(size, seed)
