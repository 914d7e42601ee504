"""The core of geom: the :class:`~geom.Shape` type, the operations on it, and the one
seam to the Rust kernel (``geom._kernel``).

Imports inside the core point one way, each module only importing those above it here:

``kernel``
    The seam: the only module of geom that imports ``geom._kernel``. Plain functions
    on flat arrays (``boolean``, ``union_all``, ``validate``, ``intervals``,
    ``flatten_curves``) returning named records (``Overlay``, ``DroppedRing``,
    ``Validation``, ``KernelProblem``, ``CurveFlattening``).
``layout``
    The flat layout (coords, ring and polygon offsets) and ``Operand``, one operand as
    an operation reads it (with its fill rule, plane frame and JSON paths); offset
    checks and the shoelace area.
``columns``
    A column of shapely geometries read at once as one operand (``union_all`` of a
    GeoSeries).
``checks``
    Argument checks of the public operations (fill rule, operation name and aliases,
    grid size, precision, ``on_degenerate``, ``max_problems``).
``threads``
    How many threads a vectorized operation uses (``threads=``, ``GEOM_THREADS``).
``lift``
    3D: the plane frame of coplanar operands and their projection into it, snapped
    (lifting back is ``Frame.lift``).
``locate``
    Kernel errors named as the call names its operands, with their JSON paths.
``pipeline``
    Operands -> common dimension -> projection -> kernel, errors located (``run``).
``degenerate``
    The dropped-ring report: located rings, the warning, the ``raise`` error.
``shape``
    The ``Shape`` class (it computes and keeps its own normal form, validity and
    ``at_precision`` through ``pipeline``), plus the functions the operations use to
    build Shapes and read their stored rings.
``ragged``
    One operation on a ragged batch of pairs of rows of two columns in one kernel
    call (``boolean_ragged``): ``Column`` in, ``RaggedResults`` (one ragged answer
    set, errors and dropped rings located by row) out.
``problems``
    ``Problem`` and ``Problems``, what ``geom.validate`` reports.
``operations``
    The public operations' bodies: ``as_shape``, ``shape`` (not re-exported here, where
    the name is the submodule's), ``boolean``, ``boolean_each`` (over
    ``boolean_pairs``), ``union_all``, ``normalize``, ``at_precision``, ``validate``,
    each returning an ``Outcome`` (the result and its degenerate rings, with the
    ``on_degenerate`` policy; a list of them for the vectorized two).

The rest of geom (the public API in ``geom/__init__.py``, ``geom.layer``,
``geom.intervals``, ``geom.io``) uses only the names exported below and the public
modules' public names; nothing outside the core imports ``geom._kernel`` or reads a
private name of the core (``tests/test_architecture.py`` checks both).

Examples
--------
>>> from geom import core
>>> triangle = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}
>>> outcome = core.boolean("union", triangle, triangle, None, None)
>>> core.check_operation("symmetric_difference"), outcome.shape.area, outcome.degenerate
('xor', 0.5, [])
"""

from geom.core.checks import (
    ALIASES,
    FILL_RULES,
    ON_DEGENERATE,
    OPERATIONS,
    OnDegenerate,
    check_fill_rule,
    check_grid_size,
    check_limit,
    check_on_degenerate,
    check_operation,
    precision_grid,
)
from geom.core.degenerate import DegenerateRing
from geom.core.kernel import CurveFlattening, flatten_curve_pair, flatten_curves
from geom.core.operations import (
    Outcome,
    as_shape,
    at_precision,
    boolean,
    boolean_each,
    boolean_pairs,
    normalize,
    union_all,
    validate,
)
from geom.core.problems import PROBLEM_KINDS, Problem, Problems
from geom.core.ragged import Column, RaggedResults, boolean_ragged, part_shape
from geom.core.shape import Shape
from geom.core.threads import thread_count

__all__ = [
    "ALIASES",
    "FILL_RULES",
    "ON_DEGENERATE",
    "OPERATIONS",
    "PROBLEM_KINDS",
    "Column",
    "CurveFlattening",
    "DegenerateRing",
    "OnDegenerate",
    "Outcome",
    "Problem",
    "Problems",
    "RaggedResults",
    "Shape",
    "as_shape",
    "at_precision",
    "boolean",
    "boolean_each",
    "boolean_pairs",
    "boolean_ragged",
    "check_fill_rule",
    "check_grid_size",
    "check_limit",
    "check_on_degenerate",
    "check_operation",
    "flatten_curve_pair",
    "flatten_curves",
    "normalize",
    "part_shape",
    "precision_grid",
    "thread_count",
    "union_all",
    "validate",
]
