"""Helpers shared by the curve tests: dense sampling and distances to polylines."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray


def distances_to_segments(
    points: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Distance from ``points[k, j]`` to the segment ``a[k] -> b[k]`` (one segment per row)."""
    d = (b - a)[:, None, :]
    rel = points - a[:, None, :]
    lengths = (d * d).sum(axis=2)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(lengths > 0, (rel * d).sum(axis=2) / lengths, 0.0)
    t = np.clip(t, 0.0, 1.0)
    offset = rel - t[..., None] * d
    return np.asarray(np.hypot(offset[..., 0], offset[..., 1]))


def piece_distance(curve: Any, ts: NDArray[np.float64], samples: int = 400) -> float:
    """An upper bound, found by dense sampling, of the Hausdorff distance between
    the curve and its polyline at parameters ``ts``: each piece of curve against its
    own chord, both ways (the curve's samples to the chord, and the chord's samples
    to the piece's sampled polyline)."""
    s = np.linspace(0.0, 1.0, samples)
    params = ts[:-1, None] + s[None, :] * (ts[1:] - ts[:-1])[:, None]
    points = curve.points_at(params.ravel()).reshape(len(ts) - 1, samples, 2)
    a, b = points[:, 0], points[:, -1]
    forward = distances_to_segments(points, a, b).max()
    chord = a[:, None] + np.linspace(0.0, 1.0, 17)[None, :, None] * (b - a)[:, None]
    # chord samples to the piece: the nearest of the piece's sample segments
    best = 0.0
    for k in range(0, len(points), 256):
        p = points[k : k + 256]
        c = chord[k : k + 256, :, None, :]
        start, step = p[:, None, :-1], (p[:, 1:] - p[:, :-1])[:, None]
        lengths = (step * step).sum(axis=3)
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.where(lengths > 0, ((c - start) * step).sum(axis=3) / lengths, 0.0)
        offset = c - start - np.clip(t, 0.0, 1.0)[..., None] * step
        near = np.hypot(offset[..., 0], offset[..., 1]).min(axis=2)
        best = max(best, float(near.max()))
    return float(max(forward, best))
