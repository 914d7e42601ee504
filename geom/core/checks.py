"""Argument checks of the public operations: each returns the value the core uses, or
raises ``ValueError``/``TypeError`` naming what is allowed.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

__all__ = [
    "ALIASES",
    "FILL_RULES",
    "ON_DEGENERATE",
    "OPERATIONS",
    "OnDegenerate",
    "check_fill_rule",
    "check_grid_size",
    "check_limit",
    "check_on_degenerate",
    "check_operation",
    "precision_grid",
]

FILL_RULES = ("evenodd", "nonzero", "positive", "negative")
"""The explicit fill rules; ``None`` means polygon structure."""

OPERATIONS = ("union", "intersection", "difference", "xor")
ALIASES = {"symmetric_difference": "xor"}
ON_DEGENERATE = ("warn", "raise", "ignore")
"""What to do about input rings that bound nothing (see :meth:`geom.Outcome.result`)."""

OnDegenerate = Literal["warn", "raise", "ignore"]


def check_fill_rule(fill_rule: object) -> str | None:
    """Return a valid fill rule or raise ``ValueError`` naming the allowed values.

    Examples
    --------
    >>> check_fill_rule("evenodd") is None, check_fill_rule(None)
    (False, None)
    >>> check_fill_rule("odd")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: fill_rule must be None or one of 'evenodd', 'nonzero', ...; got 'odd'
    """
    if fill_rule is None or (isinstance(fill_rule, str) and fill_rule in FILL_RULES):
        return fill_rule
    allowed = ", ".join(repr(rule) for rule in FILL_RULES)
    raise ValueError(f"fill_rule must be None or one of {allowed}; got {fill_rule!r}")


def check_on_degenerate(on_degenerate: object) -> OnDegenerate:
    """Return a valid ``on_degenerate`` policy or raise ``ValueError``.

    Examples
    --------
    >>> check_on_degenerate("raise")
    'raise'
    >>> check_on_degenerate("error")
    Traceback (most recent call last):
    ...
    ValueError: on_degenerate must be one of 'warn', 'raise', 'ignore'; got 'error'
    """
    if isinstance(on_degenerate, str) and on_degenerate in ON_DEGENERATE:
        return on_degenerate  # type: ignore[return-value]
    allowed = ", ".join(repr(value) for value in ON_DEGENERATE)
    raise ValueError(f"on_degenerate must be one of {allowed}; got {on_degenerate!r}")


def check_operation(op: object) -> str:
    """Return the kernel's name of an operation, or raise ``ValueError``.

    Examples
    --------
    >>> check_operation("symmetric_difference")
    'xor'
    """
    if isinstance(op, str):
        name = ALIASES.get(op, op)
        if name in OPERATIONS:
            return name
    allowed = ", ".join(repr(o) for o in (*OPERATIONS, *ALIASES))
    raise ValueError(f"op must be one of {allowed}; got {op!r}")


def check_grid_size(grid_size: object) -> float | None:
    """Return a valid grid size (positive, finite) or raise ``ValueError``.

    Examples
    --------
    >>> check_grid_size(1), check_grid_size(None)
    (1.0, None)
    """
    if grid_size is None:
        return None
    if isinstance(grid_size, bool) or not isinstance(grid_size, int | float | np.number):
        raise TypeError(f"grid_size must be a positive number or None, got {grid_size!r}")
    value = float(grid_size)
    if not (value > 0 and math.isfinite(value)):
        raise ValueError(f"grid_size must be a positive finite number, got {grid_size!r}")
    return value


def check_limit(max_problems: object) -> None:
    """Raise ``TypeError`` unless ``max_problems`` is ``None`` or an int ``>= 0``.

    Examples
    --------
    >>> check_limit(-1)
    Traceback (most recent call last):
    ...
    TypeError: max_problems must be None or an int >= 0, got -1
    """
    if max_problems is not None and (
        isinstance(max_problems, bool) or not isinstance(max_problems, int) or max_problems < 0
    ):
        raise TypeError(f"max_problems must be None or an int >= 0, got {max_problems!r}")


def precision_grid(precision: object) -> float:
    """The grid spacing ``10**-precision`` that ``precision`` output is computed on.

    The nearest ``float`` to the decimal, so that the kernel treats it as a decimal
    grid (points come back as the correctly rounded ``i / 10**precision``).

    Examples
    --------
    >>> precision_grid(3), precision_grid(0), precision_grid(-2)
    (0.001, 1.0, 100.0)
    >>> precision_grid(2.5)
    Traceback (most recent call last):
    ...
    TypeError: precision must be an int or None, got 2.5
    """
    if isinstance(precision, bool) or not isinstance(precision, int):
        raise TypeError(f"precision must be an int or None, got {precision!r}")
    return 1.0 / 10**precision if precision >= 0 else float(10**-precision)
