"""Flattening: the parameters at which a curve is cut into chords, with a proven
bound on the Hausdorff distance between the curve and the polyline.

Every function returns increasing parameters ``0 = t_0 < ... < t_k = 1``; the
polyline is the curve evaluated there, so its vertices lie on the curve. Each
chord is accepted only when a bound on its distance to the curve's piece is
within the tolerance (:func:`chord_errors`), and a piece that fails is halved,
so the bound holds whatever the first guess was: at cusps, loops,
inflections, coincident control points and zero-length curves alike.

The first guess is what makes the count small:

* quadratics: Levien's closed-form subdivision ("Flattening quadratic
  Béziers", 2019): the curve is mapped onto the parabola ``y = x^2``, where the
  number of chords a tolerance needs is an integral of ``(1 + 4x^2)^(-1/4)``,
  approximated in closed form; cutting that integral into equal parts spreads
  the error evenly over the chords;
* cubics: the same, on the midpoint quadratics approximating each of
  ``ceil((sqrt(3)/36 |P3 - 3P2 + 3P1 - P0| / (0.1 tol))^(1/3))`` equal pieces
  (kurbo's scheme), with one count shared across the pieces;
* arcs: equal angle steps, from the exact sagitta of a circular arc.

Examples
--------
>>> import numpy as np
>>> arch = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]])
>>> ts = quadratic_parameters(arch, 0.01)
>>> len(ts) - 1, float(chord_errors(arch, ts).max()) <= 0.01
(9, True)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "CHORDS",
    "CUT_SHARE",
    "arc_steps",
    "bezier_parameters",
    "check_chords",
    "check_tolerance",
    "chord_errors",
    "cubic_parameters",
    "quadratic_parameters",
]

Floats = NDArray[np.float64]

_MAX_HALVINGS = 60
"""Pieces narrower than ``2^-60`` in t are accepted as they are: their chords are
below float64 resolution of any curve (a curve that still fails there is made of
coordinates too large for the tolerance)."""


CHORDS = ("on_curve", "balanced")
"""Where a flattening's vertices go: ``"on_curve"``, every vertex on the curve (each
chord on one side of its piece, so the area error is one-sided, about
``2/3 · tolerance · length``); ``"balanced"``, vertices moved off the curve so that each
chord gives back the area it cuts off, still within ``tolerance`` of the curve both ways
(see :mod:`geom.curves.booleans`)."""

CUT_SHARE = 0.6
"""With ``chords="balanced"`` the curves are cut to this share of the tolerance and each
vertex moved off the curve by at most the rest (the kernel's ``flatten::CUT_SHARE``)."""


def check_chords(chords: str) -> str:
    """``chords`` if it is one of :data:`CHORDS`, or ``ValueError``.

    Examples
    --------
    >>> check_chords("balanced")
    'balanced'
    >>> check_chords("inside")
    Traceback (most recent call last):
    ...
    ValueError: chords must be 'on_curve' or 'balanced', got 'inside'
    """
    if chords not in CHORDS:
        raise ValueError(f"chords must be 'on_curve' or 'balanced', got {chords!r}")
    return chords


def check_tolerance(tolerance: float) -> float:
    """``tolerance`` as a positive finite float, or ``ValueError``.

    Examples
    --------
    >>> check_tolerance(1e-3)
    0.001
    """
    value = float(tolerance)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"tolerance must be a positive finite number, got {tolerance!r}")
    return value


def _bernstein_points(points: Floats, ts: Floats) -> Floats:
    """The Bézier with control ``points`` at each of ``ts`` (de Casteljau, vectorised)."""
    level = np.broadcast_to(points, (len(ts), *points.shape)).copy()
    t = ts[:, None, None]
    while level.shape[1] > 1:
        level = (1 - t) * level[:, :-1] + t * level[:, 1:]
    return level[:, 0]


def _pieces(points: Floats, ts: Floats) -> Floats:
    """Control points of the pieces ``[ts[i], ts[i+1]]``, shape ``(k, n + 1, 2)``.

    The piece's power coefficients are the curve's, re-centred and scaled
    (``t = a + (b - a) s``), converted back to Bernstein form.
    """
    n = len(points) - 1
    a, b = ts[:-1], ts[1:]
    # a piece's control points are blossom values: P_i = B(a, ..., a, b, ..., b)
    # (n - i copies of a), computed by de Casteljau steps at a then b
    out = np.empty((len(a), n + 1, 2))
    for i in range(n + 1):
        level = np.broadcast_to(points, (len(a), *points.shape)).copy()
        for step in range(n):
            t = (a if step < n - i else b)[:, None, None]
            level = (1 - t) * level[:, :-1] + t * level[:, 1:]
        out[:, i] = level[:, 0]
    return out


def chord_errors(points: Floats, ts: Floats) -> Floats:
    """An upper bound on the Hausdorff distance of each chord to its piece of curve.

    For a piece with control points ``Q_0..Q_n`` and chord ``c = Q_n - Q_0``,
    the curve minus the chord's linear parametrisation is a Bézier with
    control points ``e_i = Q_i - (Q_0 + i/n c)``, zero at both ends. When the
    piece's projection onto ``c`` is monotone (every control polygon step
    has a non-negative component along ``c``), each point of the curve and of
    the chord has a partner with the same projection, so the distance is the
    largest perpendicular offset: for degrees 2 and 3 computed exactly from
    the roots of its derivative, otherwise bounded by the largest ``|e_i|``
    perpendicular component. Without monotonicity, the parametric bound
    ``max |e_i|`` (convex hull property) is used.

    Examples
    --------
    >>> line = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    >>> chord_errors(line, np.array([0.0, 1.0])).tolist()
    [0.0]
    """
    pieces = _pieces(points, ts)
    n = pieces.shape[1] - 1
    start, end = pieces[:, 0], pieces[:, -1]
    chord = end - start
    length = np.hypot(chord[:, 0], chord[:, 1])
    fractions = np.arange(n + 1)[None, :, None] / n
    offsets = pieces - (start[:, None] + fractions * chord[:, None])
    parametric = np.hypot(offsets[..., 0], offsets[..., 1]).max(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = chord / length[:, None]
        steps = np.diff(pieces, axis=1)
        along = steps[..., 0] * unit[:, None, 0] + steps[..., 1] * unit[:, None, 1]
        monotone = (along >= 0).all(axis=1) & (length > 0)
        perpendicular = offsets[..., 1] * unit[:, None, 0] - offsets[..., 0] * unit[:, None, 1]
        if n == 2:
            # t(1 - t) * 2 e_1: largest at t = 1/2
            tight = np.abs(perpendicular[:, 1]) / 2
        elif n == 3:
            tight = _cubic_offset_max(perpendicular[:, 1], perpendicular[:, 2])
        else:
            tight = np.abs(perpendicular).max(axis=1)
    return np.asarray(np.where(monotone, tight, parametric), dtype=np.float64)


def _cubic_offset_max(a: Floats, b: Floats) -> Floats:
    """``max_{s in [0,1]} |f(s)|`` for ``f = 3s(1-s)^2 a + 3s^2(1-s) b``, exactly."""
    # f = 3(a s + (b - 2a) s^2 + (a - b) s^3); f' / 3 = a + 2(b - 2a) s + 3(a - b) s^2
    qa, qb, qc = 3 * (a - b), 2 * (b - 2 * a), a
    best = np.zeros_like(a)
    disc = qb * qb - 4 * qa * qc
    root = np.sqrt(np.maximum(disc, 0))
    with np.errstate(invalid="ignore", divide="ignore"):
        linear = np.abs(qa) < 1e-300
        candidates = [
            np.where(linear, -qc / qb, (-qb + root) / (2 * qa)),
            np.where(linear, np.nan, (-qb - root) / (2 * qa)),
        ]
    for s in candidates:
        ok = np.isfinite(s) & (s > 0) & (s < 1) & (disc >= 0)
        s = np.where(ok, s, 0.5)
        value = np.abs(3 * s * (1 - s) * ((1 - s) * a + s * b))
        best = np.maximum(best, np.where(ok, value, 0))
    # s = 1/2 is always a lower bound and guards a root lost to rounding
    return np.maximum(best, np.abs(0.375 * (a + b)))


def _refine(points: Floats, ts: Floats, tolerance: float) -> Floats:
    """``ts`` with every piece whose chord bound exceeds ``tolerance`` halved, repeatedly."""
    ts = np.unique(np.clip(ts[np.isfinite(ts)], 0.0, 1.0))
    ts = np.union1d(ts, [0.0, 1.0])
    for _ in range(_MAX_HALVINGS):
        errors = chord_errors(points, ts)
        bad = errors > tolerance
        if not bad.any():
            break
        mids = (ts[:-1][bad] + ts[1:][bad]) / 2
        ts = np.union1d(ts, mids)
    return ts


def _parabola_integral(x: Floats) -> Floats:
    """Levien's closed-form approximation of ``integral (1 + 4x^2)^(-1/4) dx``."""
    d = 0.67
    return x / (1 - d + np.sqrt(np.sqrt(d**4 + 0.25 * x * x)))


def _parabola_inverse(x: Floats) -> Floats:
    """The approximate inverse of :func:`_parabola_integral`."""
    b = 0.39
    return x * (1 - b + np.sqrt(b * b + 0.25 * x * x))


def _levien(quads: Floats, sqrt_tol: float) -> tuple[Floats, Floats, Floats, Floats, Floats]:
    """Per quadratic: its integral ends ``a0, a2``, ``u0``, ``1 / (u2 - u0)`` and count value."""
    p0, p1, p2 = quads[:, 0], quads[:, 1], quads[:, 2]
    d01, d12 = p1 - p0, p2 - p1
    dd = d01 - d12
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        across = (p2 - p0)[:, 0] * dd[:, 1] - (p2 - p0)[:, 1] * dd[:, 0]
        x0 = (d01 * dd).sum(axis=1) / across
        x2 = (d12 * dd).sum(axis=1) / across
        scale = np.abs(across / (np.hypot(dd[:, 0], dd[:, 1]) * (x2 - x0)))
        a0, a2 = _parabola_integral(x0), _parabola_integral(x2)
        da = np.abs(a2 - a0)
        sqrt_scale = np.sqrt(scale)
        same_side = np.sign(x0) == np.sign(x2)
        # a piece holding the parabola's vertex (the curvature peak) is counted
        # from the vertex outwards, where the parabola is within tolerance of flat
        xmin = sqrt_tol / sqrt_scale
        cusp = sqrt_tol * da / _parabola_integral(xmin)
        value = np.where(same_side, da * sqrt_scale, cusp)
        value = np.where(np.isfinite(scale) & np.isfinite(value), value, 0.0)
        u0, u2 = _parabola_inverse(a0), _parabola_inverse(a2)
        uscale = 1 / (u2 - u0)
    return a0, a2, u0, uscale, value


def _levien_parameters(quads: Floats, tolerance: float) -> Floats:
    """Levien's cut parameters over a chain of quadratics (parameters ``0..len(quads)``)."""
    sqrt_tol = math.sqrt(tolerance)
    a0, a2, u0, uscale, value = _levien(quads, sqrt_tol)
    total = float(value.sum())
    count = max(math.ceil(0.5 * total / sqrt_tol), 1)
    if not math.isfinite(total) or count > 10_000_000:
        return np.linspace(0.0, 1.0, len(quads) + 1)
    # one count over the whole chain: cut k falls in the quadratic whose share of
    # the summed value holds it, at the matching fraction of its own integral
    cumulative = np.concatenate([[0.0], np.cumsum(value)])
    targets = np.arange(1, count) * (total / count)
    which = np.clip(np.searchsorted(cumulative, targets, side="right") - 1, 0, len(quads) - 1)
    share = value[which]
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = np.where(share > 0, (targets - cumulative[which]) / share, 0.5)
        a = a0[which] + (a2[which] - a0[which]) * fraction
        local = (_parabola_inverse(a) - u0[which]) * uscale[which]
    local = np.where(np.isfinite(local), local, fraction)
    ts = (which + np.clip(local, 0.0, 1.0)) / len(quads)
    return np.union1d(ts, [0.0, 1.0])


def quadratic_parameters(points: Floats, tolerance: float) -> Floats:
    """Cut parameters of a quadratic Bézier: Levien's, then checked and halved as needed.

    Examples
    --------
    >>> quadratic_parameters(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]), 0.1).tolist()
    [0.0, 1.0]
    """
    guess = _levien_parameters(points[None], tolerance)
    return _refine(points, guess, tolerance)


def cubic_parameters(points: Floats, tolerance: float) -> Floats:
    """Cut parameters of a cubic Bézier: via midpoint quadratics, then checked.

    Examples
    --------
    >>> cubic = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]])
    >>> len(cubic_parameters(cubic, 1e-3)) - 1
    30
    """
    p0, p1, p2, p3 = points
    third = p3 - 3 * p2 + 3 * p1 - p0
    quad_error = math.sqrt(3) / 36 * math.hypot(*third)
    share = 0.1 * tolerance
    count = max(math.ceil((quad_error / share) ** (1 / 3)), 1) if quad_error > 0 else 1
    count = min(count, 100_000)
    edges = np.linspace(0.0, 1.0, count + 1)
    pieces = _pieces(points, edges)
    # the midpoint quadratic of a cubic piece: control (3 (Q1 + Q2) - Q0 - Q3) / 4
    control = (3 * (pieces[:, 1] + pieces[:, 2]) - pieces[:, 0] - pieces[:, 3]) / 4
    quads = np.stack([pieces[:, 0], control, pieces[:, 3]], axis=1)
    guess = _levien_parameters(quads, tolerance - share)
    return _refine(points, guess, tolerance)


def bezier_parameters(points: Floats, tolerance: float) -> Floats:
    """Cut parameters of a Bézier of any degree (line, quadratic, cubic, higher).

    Examples
    --------
    >>> bezier_parameters(np.array([[0.0, 0.0], [3.0, 4.0]]), 1e-9).tolist()
    [0.0, 1.0]
    """
    tolerance = check_tolerance(tolerance)
    degree = len(points) - 1
    if degree <= 1:
        return np.array([0.0, 1.0])
    if degree == 2:
        return quadratic_parameters(points, tolerance)
    if degree == 3:
        return cubic_parameters(points, tolerance)
    return _refine(points, np.array([0.0, 1.0]), tolerance)


def arc_steps(sweep: float, radius: float, tolerance: float) -> int:
    """How many equal angle steps keep chords of an arc within ``tolerance``.

    A chord of a circular arc of angle ``d <= pi`` is ``r (1 - cos(d / 2))``
    from it (the sagitta) in Hausdorff distance; an ellipse is a linear image
    of a circle, so its largest radius bounds it the same way.

    Examples
    --------
    >>> arc_steps(2 * math.pi, 1.0, 1e-3)
    71
    """
    tolerance = check_tolerance(tolerance)
    if radius <= tolerance:
        largest = math.pi
    else:
        largest = min(2 * math.acos(1 - tolerance / radius), math.pi)
    return max(math.ceil(abs(sweep) / largest - 1e-12), 1)
