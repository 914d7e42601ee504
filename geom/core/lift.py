"""3D: fit (or reuse) the plane of coplanar operands, project them into its frame for the
2D kernel, snapped to a grid that rounds the projection's noise away. Lifting a result
back is :meth:`geom.plane.Frame.lift`, done where the result Shape is built.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from geom.core.kernel import Arrays
from geom.core.layout import Operand
from geom.errors import OperandName
from geom.plane import Frame, check_coplanar

__all__ = ["PROJECTION_BITS", "Projection", "flatten", "project", "projection_unit", "snap"]

PROJECTION_BITS = 49
"""Plane coordinates of 3D input carry rounding: the input's own (coplanar vertices
stored as doubles sit off the plane by an ulp of their 3D magnitude) and the
projection's (a difference and a three-term dot product, a few ulps more). Together that
is under 8 ulps of the largest 3D coordinate. So they are snapped to the power-of-two grid
of ``2^-49`` of the largest 3D coordinate or plane coordinate (16 ulps: the noise rounds
away unless it straddles a grid midpoint) before the kernel sees them; its finer grid
would otherwise keep that noise as geometry: slivers and steps an ulp high along edges
that are shared or collinear in 3D, which do not survive the lift back to 3D. One unit
serves both axes, since the rounding of either plane coordinate scales with the 3D
magnitude, not with that axis's extent."""


@dataclass(frozen=True, slots=True)
class Projection:
    """3D operands in their common plane: the frame, and each operand's 2D arrays."""

    frame: Frame
    operands: list[Arrays]


def project(
    operands: Sequence[Operand],
    names: Sequence[OperandName | None],
    labels: Sequence[str | None],
) -> Projection:
    """Fit (or reuse) a plane for 3D operands and project them into it.

    Raises :class:`~geom.errors.InvalidGeometryError` (named, not yet traced to JSON)
    when they are not coplanar.

    Examples
    --------
    >>> tilted = Operand(np.array([[0.0, 0, 0], [1, 0, 1], [1, 1, 1]]), np.array([0, 3]),
    ...                  np.array([0, 1]))
    >>> projected = project([tilted], [None], [None])
    >>> projected.operands[0][0].shape, projected.frame.lift(projected.operands[0][0]).round(12)
    ((3, 2), array([[0., 0., 0.],
           [1., 0., 1.],
           [1., 1., 1.]]))
    """
    given = next((o.frame for o in operands if o.frame is not None), None)
    layouts = [(o.coords, o.ring_offsets, o.polygon_offsets) for o in operands]
    frame = check_coplanar(
        layouts, frame=given, operand_ids=list(names), operand_labels=list(labels)
    )
    planes: list[NDArray[np.float64]] = []
    fresh: list[bool] = []
    for operand in operands:
        reused = operand.plane_coords if operand.frame == frame else None
        # the exact kernel output of an earlier operation is used as it is, no re-rounding
        planes.append(frame.project(operand.coords) if reused is None else reused)
        fresh.append(reused is None)
    unit = projection_unit(
        [p for p, new in zip(planes, fresh, strict=True) if new],
        [o.coords for o, new in zip(operands, fresh, strict=True) if new],
    )
    arrays: list[Arrays] = [
        (snap(plane, unit) if new else plane, o.ring_offsets, o.polygon_offsets)
        for plane, new, o in zip(planes, fresh, operands, strict=True)
    ]
    return Projection(frame, arrays)


def flatten(coords: NDArray[np.float64], frame: Frame) -> NDArray[np.float64]:
    """One operand's 3D ``coords`` in ``frame``, snapped as :func:`project` snaps them.

    Examples
    --------
    >>> from geom.plane import fit_frame
    >>> points = np.array([[0.0, 0, 2], [1, 0, 2], [1, 1, 2]])
    >>> flatten(points, fit_frame([points])).shape
    (3, 2)
    """
    plane = frame.project(coords)
    return snap(plane, projection_unit([plane], [coords]))


def projection_unit(
    planes: Sequence[NDArray[np.float64]], points: Sequence[NDArray[np.float64]]
) -> float:
    """The snapping unit of :data:`PROJECTION_BITS` for these plane coordinates,
    projected from these 3D ``points``.

    Examples
    --------
    >>> projection_unit([np.array([[3.0, 0.0]])], [np.array([[3.0, 0.0, 0.0]])]) == 2.0**-47
    True
    """
    largest = max(
        (float(np.abs(p).max()) for p in [*planes, *points] if p.size),
        default=0.0,
    )
    if largest == 0.0:
        return 1.0
    exponent = math.frexp(largest)[1] - PROJECTION_BITS
    return math.ldexp(1.0, max(exponent, -1074))


def snap(plane: NDArray[np.float64], unit: float) -> NDArray[np.float64]:
    """``plane`` rounded to multiples of the power of two ``unit`` (exact doubles).

    Examples
    --------
    >>> snap(np.array([[0.3, 1.6]]), 0.5).tolist()
    [[0.5, 1.5]]
    """
    return np.ascontiguousarray(np.rint(plane / unit) * unit)
