"""Rings into the flat layout: the offsets of consecutive rings, and Shapes built so."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from geom.core import Shape
from geom.plane import Frame

__all__ = ["offsets", "ring_shape"]


def offsets(lengths: Sequence[int] | NDArray[np.int64]) -> NDArray[np.int64]:
    """Offsets of consecutive runs of these lengths: ``[0, l0, l0 + l1, ...]``.

    Examples
    --------
    >>> offsets([4, 3]).tolist()
    [0, 4, 7]
    """
    out = np.zeros(len(lengths) + 1, dtype=np.int64)
    np.cumsum(lengths, out=out[1:])
    return out


def ring_shape(
    rings: Sequence[NDArray[np.float64]],
    *,
    fill_rule: str | None = None,
    frame: Frame | None = None,
) -> Shape:
    """One polygon of these rings (shell first) or, with a ``fill_rule``, the rings
    as one set of paths.

    Examples
    --------
    >>> square = np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]])
    >>> ring_shape([square, square[::-1] / 2 + 0.5]).area
    3.0
    """
    return Shape(
        np.concatenate(rings),
        offsets([len(ring) for ring in rings]),
        [0, len(rings)],
        fill_rule=fill_rule,
        frame=frame,
    )
