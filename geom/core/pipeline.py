"""Running the kernel on operands: their common dimension, the 3D projection, the
kernel call and its errors located; no Shape here (:mod:`geom.core.shape` wraps the
result).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from geom.core import kernel, lift, locate
from geom.core.layout import Operand
from geom.errors import InvalidGeometryError, OperandName, operand_name
from geom.plane import Frame

__all__ = ["Computed", "common_dimension", "run", "run_pairs"]


@dataclass(frozen=True, slots=True)
class Computed:
    """A kernel result and the plane frame it is in (``None`` in 2D)."""

    overlay: kernel.Overlay
    frame: Frame | None


def run(
    op: str,
    operands: Sequence[Operand],
    names: Sequence[OperandName | None],
    labels: Sequence[str | None],
    grid_size: float | None,
    threads: int = 1,
) -> Computed:
    """``op`` (a kernel name, or ``"union_all"``) on the operands, errors located, over
    up to ``threads`` threads where the operation is large.

    ``names`` and ``labels`` say how the call names each operand in errors.

    Examples
    --------
    >>> import numpy as np
    >>> square = Operand(np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]), np.array([0, 4]),
    ...                  np.array([0, 1]))
    >>> computed = run("union_all", [square], [None], [None], None)
    >>> computed.overlay.coords.tolist(), computed.frame
    ([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], None)
    """
    frame, arrays = _projected(operands, names, labels)
    fills = [o.fill_rule for o in operands]
    try:
        if op == "union_all":
            overlay = kernel.union_all(arrays, fills, grid_size, threads)
        else:
            a, b = arrays
            overlay = kernel.boolean(op, a, b, fills[0], fills[1], grid_size, threads)
    except InvalidGeometryError as error:
        locate.locate(error, operands, names, labels)
        raise
    return Computed(overlay, frame)


def run_pairs(
    op: str,
    pairs: Sequence[tuple[Operand, Operand]],
    grid_size: float | None,
    threads: int,
) -> list[Computed | Exception]:
    """``op`` (a kernel name) on every pair ``(a, b)``, on up to ``threads`` threads.

    One entry per pair, in order: its result, or the error :func:`run` would raise for
    that pair alone (located as ``a``/``b``; a ``KernelError`` as raised), returned so
    that the other pairs' answers are kept. Each answer is the one :func:`run` gives, bit for bit.

    Examples
    --------
    >>> import numpy as np
    >>> square = Operand(np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]]), np.array([0, 4]),
    ...                  np.array([0, 1]))
    >>> bad = Operand(np.array([[0.0, 0], [np.nan, 0], [1, 1]]), np.array([0, 3]),
    ...               np.array([0, 1]))
    >>> first, second = run_pairs("intersection", [(square, square), (square, bad)], None, 2)
    >>> first.overlay.coords.tolist()[:2], second.operand, second.vertex
    ([[0.0, 0.0], [2.0, 0.0]], 'b', 1)
    """
    names: list[OperandName | None] = ["a", "b"]
    labels: list[str | None] = [None, None]
    out: list[Computed | Exception | None] = [None] * len(pairs)
    frames: list[Frame | None] = []
    batch: list[tuple[kernel.Arrays, kernel.Arrays]] = []
    fills: list[tuple[str | None, str | None]] = []
    sent: list[int] = []
    for i, (a, b) in enumerate(pairs):
        try:
            frame, (arrays_a, arrays_b) = _projected([a, b], names, labels)
        except InvalidGeometryError as error:
            out[i] = error
            continue
        frames.append(frame)
        batch.append((arrays_a, arrays_b))
        fills.append((a.fill_rule, b.fill_rule))
        sent.append(i)
    answers = kernel.boolean_pairs(op, batch, fills, grid_size, threads)
    for i, frame, answer in zip(sent, frames, answers, strict=True):
        if isinstance(answer, InvalidGeometryError):
            locate.locate(answer, pairs[i], names, labels)
            out[i] = answer
        elif isinstance(answer, Exception):
            out[i] = answer
        else:
            out[i] = Computed(answer, frame)
    return [entry for entry in out if entry is not None]


def _projected(
    operands: Sequence[Operand],
    names: Sequence[OperandName | None],
    labels: Sequence[str | None],
) -> tuple[Frame | None, list[kernel.Arrays]]:
    """The operands' 2D arrays as the kernel reads them, and their plane frame in 3D."""
    if common_dimension(operands, names, labels) == 3:
        try:
            projection = lift.project(operands, names, labels)
        except InvalidGeometryError as error:
            locate.trace(error, operands, names)
            raise
        return projection.frame, list(projection.operands)
    return None, [(o.coords, o.ring_offsets, o.polygon_offsets) for o in operands]


def common_dimension(
    operands: Sequence[Operand],
    names: Sequence[OperandName | None],
    labels: Sequence[str | None],
) -> int:
    """2 or 3; every operand that has vertices must agree.

    Examples
    --------
    >>> import numpy as np
    >>> flat = Operand(np.zeros((0, 2)), np.array([0]), np.array([0]))
    >>> common_dimension([flat], [None], [None])
    2
    """
    first: int | None = None
    for i, operand in enumerate(operands):
        if len(operand.coords) == 0:
            continue
        if first is None:
            first = i
        elif _dimension(operand) != _dimension(operands[first]):
            name_first = labels[first] or operand_name(names[first]) or f"operand {first}"
            name = labels[i] or operand_name(names[i]) or f"operand {i}"
            raise InvalidGeometryError(
                f"{name} is {_dimension(operand)}D but {name_first} is "
                f"{_dimension(operands[first])}D: operands must both be 2D or both 3D",
                kind="different_dimensions",
                operand=names[i],
            )
    if first is not None:
        return _dimension(operands[first])
    return 3 if any(_dimension(operand) == 3 for operand in operands) else 2


def _dimension(operand: Operand) -> int:
    return int(operand.coords.shape[1])
