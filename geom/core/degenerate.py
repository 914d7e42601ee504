"""The report of input rings the kernel dropped as degenerate: each located as an error
would be, and the warning or error the ``on_degenerate`` policy turns them into.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from geom.core.layout import Operand
from geom.errors import (
    DegenerateGeometryWarning,
    InvalidGeometryError,
    OperandName,
    format_location,
)

__all__ = ["DESCRIPTION", "DegenerateRing", "degenerate_error", "degenerate_warning", "located"]

DESCRIPTION = "fewer than 3 distinct points on the grid, or all on one line"
"""What makes a ring degenerate, as warnings and errors say it."""


@dataclass(frozen=True, slots=True)
class DegenerateRing:
    """One input ring the kernel dropped: where, as an error would say it."""

    operand: OperandName | None
    polygon: int
    ring: int
    path: list[str | int] | None
    label: str | None = None

    def location(self) -> str:
        """``operand b, polygon 0, ring 1 (coordinates[1])``."""
        return format_location(
            self.operand, self.polygon, self.ring, path=self.path, label=self.label
        )


def located(
    degenerate: Sequence[tuple[int, int, int]],
    names: Sequence[OperandName | None],
    labels: Sequence[str | None],
    operands: Sequence[Operand],
) -> list[DegenerateRing]:
    """The dropped ``(position, polygon, ring)`` rings, named as the call names its
    operands, with their JSON paths.

    Examples
    --------
    >>> import numpy as np
    >>> given = Operand(np.zeros((0, 2)), np.array([0]), np.array([0]), paths=(("coordinates",),))
    >>> located([(1, 0, 0)], ["a", "b"], [None, None], [given, given])[0].location()
    'operand b, polygon 0, ring 0 (coordinates[0])'
    """
    return [
        DegenerateRing(
            names[operand] if 0 <= operand < len(names) else operand,
            polygon,
            ring,
            operands[operand].path_of(polygon, ring) if 0 <= operand < len(operands) else None,
            labels[operand] if 0 <= operand < len(labels) else None,
        )
        for operand, polygon, ring in degenerate
    ]


def degenerate_warning(
    degenerate: list[tuple[int, int, int]], rings: Sequence[DegenerateRing]
) -> DegenerateGeometryWarning | None:
    """The warning for the dropped rings (``rings``: them located), if any.

    Examples
    --------
    >>> ring = DegenerateRing(None, 0, 0, None)
    >>> str(degenerate_warning([(0, 0, 0)], [ring]))  # doctest: +ELLIPSIS
    '1 degenerate ring (fewer than 3 distinct points ...) contributed nothing: polygon 0, ring 0'
    """
    if not degenerate:
        return None
    shown = [ring.location() for ring in rings[:5]]
    count = len(degenerate)
    more = f"; and {count - len(shown)} more" if count > len(shown) else ""
    noun = "ring" if count == 1 else "rings"
    return DegenerateGeometryWarning(
        f"{count} degenerate {noun} ({DESCRIPTION}) contributed nothing: {'; '.join(shown)}{more}",
        degenerate,
    )


def degenerate_error(rings: Sequence[DegenerateRing]) -> InvalidGeometryError | None:
    """The error ``on_degenerate="raise"`` raises: the first dropped ring, located.

    Examples
    --------
    >>> degenerate_error([DegenerateRing("a", 0, 1, ["coordinates", 1])]).kind
    'degenerate'
    """
    if not rings:
        return None
    first = rings[0]
    others = len(rings) - 1
    more = f" (and {others} more degenerate ring{'' if others == 1 else 's'})" if others else ""
    return InvalidGeometryError(
        f"degenerate ring ({DESCRIPTION}){more}",
        kind="degenerate",
        operand=first.operand,
        polygon=first.polygon,
        ring=first.ring,
        path=first.path,
        label=first.label,
    )
