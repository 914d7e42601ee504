"""Errors traced back to the call: a kernel error names its operand by position; here it
gets the call's name for it (``"a"``/``"b"``, a position in ``union_all``, a label) and
the JSON path of its polygon, ring and vertex. The message follows from those fields
(:mod:`geom.errors` formats it).
"""

from __future__ import annotations

from collections.abc import Sequence

from geom.core.layout import Operand
from geom.errors import InvalidGeometryError, OperandName

__all__ = ["locate", "trace"]


def locate(
    error: InvalidGeometryError,
    operands: Sequence[Operand],
    names: Sequence[OperandName | None],
    labels: Sequence[str | None],
) -> None:
    """Name the operand of a kernel error (which gives its position) as the call does,
    and attach its GeoJSON location.

    Examples
    --------
    >>> import numpy as np
    >>> given = Operand(np.zeros((0, 2)), np.array([0]), np.array([0]), paths=(("coordinates",),))
    >>> error = InvalidGeometryError("non-finite coordinate", kind="non_finite", operand=1,
    ...                              polygon=0, ring=0, vertex=2)
    >>> locate(error, [given, given], ["a", "b"], [None, None])
    >>> error.operand, error.path
    ('b', ['coordinates', 0, 2])
    """
    position = error.operand
    if isinstance(position, int) and 0 <= position < len(names):
        error.operand = names[position]
        error.label = labels[position]
    trace(error, operands, names)


def trace(
    error: InvalidGeometryError,
    operands: Sequence[Operand],
    names: Sequence[OperandName | None],
) -> None:
    """Attach the GeoJSON location of the error's operand, polygon, ring and vertex
    (an error already named as the call names its operands).

    Examples
    --------
    >>> import numpy as np
    >>> given = Operand(np.zeros((0, 2)), np.array([0]), np.array([0]), paths=(("coordinates",),))
    >>> error = InvalidGeometryError("too few points", kind="too_few_points", polygon=0, ring=1)
    >>> trace(error, [given], [None])
    >>> error.path
    ['coordinates', 1]
    """
    if error.path is not None:
        return
    if len(operands) == 1:
        position = 0
    elif error.operand is not None and error.operand in names:
        position = list(names).index(error.operand)
    else:
        return
    error.path = operands[position].path_of(error.polygon, error.ring, error.vertex)
