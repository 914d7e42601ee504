"""Type stub of the Rust extension ``geom._kernel`` (see docs/kernel-ffi.md).

``tests/test_api.py`` checks it against the built module.
"""

from typing import Any

import numpy as np
from numpy.typing import NDArray

Operand = tuple[
    NDArray[np.float64],  # coords (n, 2), C-contiguous, ring after ring
    NDArray[np.int64],  # ring_offsets (R + 1,)
    NDArray[np.int64],  # polygon_offsets (P + 1,), shell first
]
Result = tuple[
    NDArray[np.float64],  # coords (m, 2), open rings
    NDArray[np.int64],  # ring_offsets
    NDArray[np.int64],  # polygon_offsets (shell first, then holes)
    float,  # grid_unit
    list[tuple[int, int, int]],  # degenerate input rings (operand, polygon, ring)
]

# The fitted grid's unit per axis: the smallest power of two with max|x| / unit < 2**GRID_BITS.
GRID_BITS: int

def boolean(
    op: str,
    a: Operand,
    b: Operand,
    fill_a: str | None = None,
    fill_b: str | None = None,
    grid_size: float | None = None,
    threads: int = 1,
) -> Result: ...
def boolean_many(
    ops: list[str],
    a: Operand,
    b: Operand,
    fill_a: str | None = None,
    fill_b: str | None = None,
    grid_size: float | None = None,
    threads: int = 1,
) -> list[Result]: ...
def boolean_pairs(
    op: str,
    pairs: list[tuple[Operand, Operand]],
    fills: list[tuple[str | None, str | None]],
    grid_size: float | None = None,
    threads: int = 1,
) -> list[Result | Exception]: ...
def boolean_ragged(
    op: str,
    subjects: tuple[Operand, NDArray[np.int64]],
    clips: tuple[Operand, NDArray[np.int64]],
    subject_rows: tuple[NDArray[np.int64], NDArray[np.int64]],
    clip_rows: tuple[NDArray[np.int64], NDArray[np.int64]],
    grid_size: float | None = None,
    threads: int = 1,
) -> tuple[
    NDArray[np.float64],  # coords (n, 2), open rings
    NDArray[np.int64],  # ring_offsets
    NDArray[np.int64],  # polygon_offsets
    NDArray[np.int64],  # pair_offsets
    NDArray[np.float64],  # grid unit of each pair (NaN: failed)
    NDArray[np.int64],  # dropped rings (k, 5): pair, operand, row, polygon, ring
    list[tuple[int, int | None, Exception]],  # failed pairs: pair, row, exception
]: ...
def union_all(
    operands: list[Operand],
    fill_rules: list[str | None],
    grid_size: float | None = None,
    threads: int = 1,
) -> Result: ...
def intervals(
    op: str,
    a: NDArray[np.float64],
    b: NDArray[np.float64] | None = None,
    bounds: tuple[float, float] | None = None,
) -> NDArray[np.float64]: ...
def validate(
    a: Operand, rfc7946: bool = False, closed: bool = False, max_problems: int | None = None
) -> tuple[list[tuple[str, int, int | None, int | None, tuple[float, float] | None, str]], int]: ...
def flatten(
    kinds: NDArray[np.uint8],
    points: NDArray[np.float64],
    point_offsets: NDArray[np.int64],
    arcs: NDArray[np.float64],
    ring_offsets: NDArray[np.int64],
    tolerance: float,
    region: tuple[float, float, float, float] | None = None,
    chords: str = "on_curve",
) -> tuple[
    NDArray[np.float64],  # coords (n, 2), open rings
    NDArray[np.int64],  # ring_offsets
    NDArray[np.int64],  # curve of each vertex
    NDArray[np.float64],  # parameter of each vertex on its curve
    int,  # chords made
    int,  # curves (not lines) met
    int,  # curves left as one chord, or left out with their ring
    float,  # an upper bound on the curves' length
]: ...

_Curves = tuple[
    NDArray[np.uint8],
    NDArray[np.float64],
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.int64],
]

def flatten_pair(
    op: str,
    a: _Curves,
    fill_a: str,
    flatten_a: bool,
    b: _Curves,
    fill_b: str,
    flatten_b: bool,
    tolerance: float,
    chords: str = "on_curve",
) -> tuple[tuple[Any, ...], tuple[Any, ...]]: ...  # flatten's tuple, then coarse
