"""Curves and curved shapes: Bézier curves (lines, quadratics, cubics and higher),
circular and elliptical arcs, Hermite segments, uniform B-splines, Catmull-Rom and
natural cubic splines, Lagrange interpolation; conversions between the cubic forms
through their basis matrices; continuity checks; flattening with a proven
Hausdorff bound; SVG path data; and booleans on curved shapes.

Every curve has ``points_at`` (evaluation), a derivative, ``split`` at ``t``,
``bounds`` (tight, from the derivative's roots), ``length`` (adaptive
Gauss-Legendre) and ``area`` (its exact Green's-theorem contribution); see
``docs/curves.md``.

Examples
--------
>>> import math
>>> import geom
>>> disc = geom.path("M 1 0 A 1 1 0 0 1 -1 0 A 1 1 0 0 1 1 0 Z")
>>> square = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2]]]}
>>> quarter = geom.intersection(disc, square, tolerance=1e-6)
>>> bool(abs(quarter.area - math.pi / 4) < 1e-5)
True
"""

from __future__ import annotations

from geom.curves.arc import Arc, circle
from geom.curves.basis import (
    BEZIER,
    BEZIER2,
    BSPLINE,
    BSPLINE2,
    CATMULL_ROM,
    HERMITE,
    Basis,
    convert,
)
from geom.curves.bezier import Bezier, CubicBezier, Line, QuadraticBezier, bezier
from geom.curves.booleans import (
    DEFAULT_TOLERANCE,
    CurvedOutcome,
    FlatteningReport,
    boolean,
    curved_operand,
    is_curved,
)
from geom.curves.box import Box
from geom.curves.bspline import BSpline
from geom.curves.catmull_rom import CatmullRom
from geom.curves.continuity import Continuity, join, joins
from geom.curves.document import element_paths, read_svg, svg_document
from geom.curves.flatten import CHORDS, CUT_SHARE
from geom.curves.hermite import Hermite
from geom.curves.lagrange import lagrange
from geom.curves.natural import natural_spline
from geom.curves.rational import RationalQuadratic
from geom.curves.shape import CurvedShape, Subpath
from geom.curves.svg import PathDataError, read, read_json, write

__all__ = [
    "BEZIER",
    "BEZIER2",
    "BSPLINE",
    "BSPLINE2",
    "CATMULL_ROM",
    "CHORDS",
    "CUT_SHARE",
    "DEFAULT_TOLERANCE",
    "HERMITE",
    "Arc",
    "BSpline",
    "Basis",
    "Bezier",
    "Box",
    "CatmullRom",
    "Continuity",
    "CubicBezier",
    "CurvedOutcome",
    "CurvedShape",
    "FlatteningReport",
    "Hermite",
    "Line",
    "PathDataError",
    "QuadraticBezier",
    "RationalQuadratic",
    "Subpath",
    "bezier",
    "boolean",
    "circle",
    "convert",
    "curved_operand",
    "element_paths",
    "is_curved",
    "join",
    "joins",
    "lagrange",
    "natural_spline",
    "read",
    "read_json",
    "read_svg",
    "svg_document",
    "write",
]
