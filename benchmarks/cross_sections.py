"""manifold3d ``CrossSection`` from contours under a named fill rule, on 3.x and 4.x.

manifold3d 3.x takes the rule as a constructor argument
(``CrossSection(contours, FillRule.NonZero)``); 4.0 dropped ``FillRule`` and reads
contours by the positive rule in the constructor, with ``CrossSection.even_odd`` and
``CrossSection.non_zero`` for two of the others. The benchmark peer and the test oracle
both go through :func:`cross_section` so either release gives the same region.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["RULES", "boolean", "cross_section"]

RULES = ("evenodd", "nonzero", "positive", "negative")


def boolean(op: str, a: Any, b: Any) -> Any:
    """``op`` (``union``, ``intersection``, ``difference``, ``xor``) of two CrossSections:
    the ``+ ^ -`` operators, and xor as ``(a - b) + (b - a)`` (CrossSection has none).

    >>> import numpy as np
    >>> unit = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> a, b = cross_section([unit]), cross_section([unit + [0.5, 0.0]])
    >>> [boolean(op, a, b).area() for op in ("union", "intersection", "difference", "xor")]
    [1.5, 0.5, 0.5, 1.0]
    """
    if op == "union":
        return a + b
    if op == "intersection":
        return a ^ b
    if op == "difference":
        return a - b
    if op == "xor":
        return (a - b) + (b - a)
    raise ValueError(f"unknown operation {op!r}")


def cross_section(contours: Sequence[np.ndarray], rule: str = "nonzero") -> Any:
    """The region the contours enclose under ``rule`` (one of :data:`RULES`).

    >>> import numpy as np
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> cross_section([square], "nonzero").area()
    1.0
    >>> cross_section([square[::-1]], "negative").area()  # clockwise: winding -1
    1.0
    """
    import manifold3d

    if rule not in RULES:
        raise ValueError(f"fill rule must be one of {', '.join(RULES)}, got {rule!r}")
    contours = [np.asarray(c, dtype=np.float64) for c in contours]
    fill_rule = getattr(manifold3d, "FillRule", None)
    if fill_rule is not None:  # 3.x
        names = {
            "evenodd": "EvenOdd",
            "nonzero": "NonZero",
            "positive": "Positive",
            "negative": "Negative",
        }
        return manifold3d.CrossSection(contours, getattr(fill_rule, names[rule]))
    if rule == "evenodd":
        return manifold3d.CrossSection.even_odd(contours)
    if rule == "nonzero":
        return manifold3d.CrossSection.non_zero(contours)
    if rule == "negative":
        # winding < 0 is winding > 0 of the reversed contours
        contours = [np.ascontiguousarray(c[::-1]) for c in contours]
    return manifold3d.CrossSection(contours)
