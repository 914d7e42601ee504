"""Elliptical and circular arcs: the SVG endpoint parameterisation, circles, and
their exact rational-quadratic form.

An :class:`Arc` is ``E(theta) = c + R(phi) diag(rx, ry) (cos theta, sin theta)``
for ``theta`` from ``start`` to ``start + sweep``, traced with parameter
``t = (theta - start) / sweep`` in ``[0, 1]``.

Examples
--------
>>> import math
>>> quarter = Arc.from_svg((1, 0), (0, 1), 1, 1, 0, False, True)
>>> quarter.center.tolist(), round(quarter.sweep / math.pi, 12)
([0.0, 0.0], 0.5)
>>> round(sum(a.area() for a in circle((0, 0), 1)) / math.pi, 12)
1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geom.curves import flatten
from geom.curves.bezier import Line
from geom.curves.box import Box
from geom.curves.polynomial import integrate
from geom.curves.rational import RationalQuadratic

__all__ = ["Arc", "circle"]

Floats = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Arc:
    """An arc of an ellipse (a circle when ``rx == ry``).

    Parameters
    ----------
    center : array_like, shape (2,)
    rx, ry : float
        The semi-axes, positive.
    rotation : float
        Angle of the ``rx`` axis from the x axis, in radians.
    start, sweep : float
        Start angle and signed sweep (positive: counter-clockwise in the
        ellipse's own frame), in radians; ``|sweep| <= 2 pi``.

    Examples
    --------
    >>> Arc((0, 0), 2, 1, 0, 0, math.pi / 2).end.round(12).tolist()
    [0.0, 1.0]
    """

    center: Floats
    rx: float
    ry: float
    rotation: float
    start_angle: float
    sweep: float
    start_point: Floats | None = None
    end_point: Floats | None = None
    """Exact end points, when the arc was given by them (SVG): ``points_at`` returns
    them at ``t = 0`` and ``t = 1``, so chained segments meet exactly."""

    def __post_init__(self) -> None:
        center = np.array(self.center, dtype=np.float64)
        values = [self.rx, self.ry, self.rotation, self.start_angle, self.sweep]
        if center.shape != (2,) or not (np.isfinite(center).all() and np.isfinite(values).all()):
            raise ValueError("an arc needs a finite 2D center, radii and angles")
        if self.rx <= 0 or self.ry <= 0:
            raise ValueError(f"arc radii must be positive, got {self.rx}, {self.ry}")
        if abs(self.sweep) > 2 * math.pi + 1e-12:
            raise ValueError(f"arc sweep beyond a full turn: {self.sweep}")
        center.setflags(write=False)
        object.__setattr__(self, "center", center)
        for name in ("start_point", "end_point"):
            given = getattr(self, name)
            if given is not None:
                point = np.array(given, dtype=np.float64)
                point.setflags(write=False)
                object.__setattr__(self, name, point)
        for name in ("rx", "ry", "rotation", "start_angle", "sweep"):
            object.__setattr__(self, name, float(getattr(self, name)))

    def __repr__(self) -> str:
        return (
            f"Arc(center={self.center.tolist()}, rx={self.rx}, ry={self.ry}, "
            f"rotation={self.rotation}, start_angle={self.start_angle}, sweep={self.sweep})"
        )

    @staticmethod
    def from_svg(
        start: Any,
        end: Any,
        rx: float,
        ry: float,
        rotation_degrees: float,
        large_arc: bool,
        sweep_flag: bool,
    ) -> Arc | Line:
        """The arc of an SVG ``A`` command from ``start`` to ``end``.

        Follows SVG's implementation notes: radii too small to reach are scaled
        up, a zero radius gives a :class:`~geom.curves.bezier.Line`, and equal
        end points give a zero-length line.

        Examples
        --------
        >>> half = Arc.from_svg((0, 0), (2, 0), 1, 1, 0, False, False)
        >>> half.center.tolist(), round(half.sweep / math.pi, 12)
        ([1.0, 0.0], -1.0)
        >>> type(Arc.from_svg((0, 0), (2, 0), 0, 1, 0, False, False)).__name__
        'Line'
        """
        # the endpoint-to-centre conversion of SVG 1.1, appendix F.6.5 and F.6.6
        p0 = np.array(start, dtype=np.float64)
        p1 = np.array(end, dtype=np.float64)
        if (p0 == p1).all():
            return Line(np.array([p0, p1]))
        rx, ry = abs(rx), abs(ry)
        if rx == 0 or ry == 0:
            return Line(np.array([p0, p1]))  # F.6.6: zero radius means a straight line
        phi = math.radians(rotation_degrees % 360)
        c, s = math.cos(phi), math.sin(phi)
        dx, dy = (p0 - p1) / 2
        x1 = c * dx + s * dy
        y1 = -s * dx + c * dy
        # F.6.6 step 3: radii too small for the end points are scaled up just enough
        scale = (x1 / rx) ** 2 + (y1 / ry) ** 2
        if scale > 1:
            root = math.sqrt(scale)
            rx, ry = rx * root, ry * root
        numerator = max(rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1, 0.0)
        denominator = rx * rx * y1 * y1 + ry * ry * x1 * x1
        factor = math.sqrt(numerator / denominator)
        if large_arc == sweep_flag:
            factor = -factor
        cx1 = factor * rx * y1 / ry
        cy1 = -factor * ry * x1 / rx
        mid = (p0 + p1) / 2
        center = np.array([c * cx1 - s * cy1, s * cx1 + c * cy1]) + mid
        theta = math.atan2((y1 - cy1) / ry, (x1 - cx1) / rx)
        theta_end = math.atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx)
        sweep = theta_end - theta
        if sweep_flag and sweep < 0:
            sweep += 2 * math.pi
        elif not sweep_flag and sweep > 0:
            sweep -= 2 * math.pi
        return Arc(center, rx, ry, phi, theta, sweep, p0, p1)

    @property
    def _axes(self) -> Floats:
        """The matrix ``R(phi) diag(rx, ry)`` mapping the unit circle onto the ellipse."""
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        return np.array([[c * self.rx, -s * self.ry], [s * self.rx, c * self.ry]])

    def angle(self, t: Any) -> Any:
        """The ellipse angle at parameter ``t``."""
        return self.start_angle + self.sweep * np.asarray(t, dtype=np.float64)

    def points_at(self, ts: Any) -> Floats:
        """``E`` at each parameter of ``ts``.

        Examples
        --------
        >>> Arc((0, 0), 1, 1, 0, 0, math.pi).points_at([0, 1]).round(12).tolist()
        [[1.0, 0.0], [-1.0, 0.0]]
        """
        parameters = np.atleast_1d(np.asarray(ts, dtype=np.float64))
        theta = self.angle(parameters)
        unit = np.stack([np.cos(theta), np.sin(theta)], axis=1)
        out = np.asarray(self.center + unit @ self._axes.T)
        if self.start_point is not None:
            out[parameters == 0] = self.start_point
        if self.end_point is not None:
            out[parameters == 1] = self.end_point
        return out

    def point(self, t: float) -> Floats:
        """``E`` at parameter ``t``.

        Examples
        --------
        >>> Arc((1, 1), 1, 1, 0, 0, math.pi).point(0.5).round(12).tolist()
        [1.0, 2.0]
        """
        return np.asarray(self.points_at([t])[0], dtype=np.float64)

    @property
    def start(self) -> Floats:
        """The first point."""
        return self.point(0.0)

    @property
    def end(self) -> Floats:
        """The last point."""
        return self.point(1.0)

    def derivative_at(self, ts: Any) -> Floats:
        """``dE/dt`` at each of ``ts`` (``sweep * A (-sin, cos)``).

        Examples
        --------
        >>> Arc((0, 0), 1, 1, 0, 0, math.pi).derivative_at([0]).round(12).tolist()
        [[0.0, 3.14159265359]]
        """
        theta = self.angle(np.atleast_1d(np.asarray(ts, dtype=np.float64)))
        unit = np.stack([-np.sin(theta), np.cos(theta)], axis=1)
        return np.asarray(self.sweep * unit @ self._axes.T)

    def split(self, t: float) -> tuple[Arc, Arc]:
        """The arc cut at parameter ``t``.

        Examples
        --------
        >>> left, right = Arc((0, 0), 1, 1, 0, 0, math.pi).split(0.5)
        >>> round(left.sweep, 12) == round(right.sweep, 12)
        True
        """
        cut = self.sweep * t
        middle = self.point(t)
        left = replace(self, sweep=cut, end_point=middle)
        right = replace(
            self, start_angle=self.start_angle + cut, sweep=self.sweep - cut, start_point=middle
        )
        return left, right

    def subsegment(self, t0: float, t1: float) -> Arc:
        """The arc between parameters ``t0 < t1``.

        Examples
        --------
        >>> round(Arc((0, 0), 1, 1, 0, 0, math.pi).subsegment(0.25, 0.75).sweep / math.pi, 12)
        0.5
        """
        return replace(
            self,
            start_angle=self.start_angle + self.sweep * t0,
            sweep=self.sweep * (t1 - t0),
            start_point=self.point(t0),
            end_point=self.point(t1),
        )

    def reversed(self) -> Arc:
        """The arc traced backwards.

        Examples
        --------
        >>> Arc((0, 0), 1, 1, 0, 0, math.pi).reversed().start.round(12).tolist()
        [-1.0, 0.0]
        """
        return replace(
            self,
            start_angle=self.start_angle + self.sweep,
            sweep=-self.sweep,
            start_point=self.end_point,
            end_point=self.start_point,
        )

    def extrema(self) -> list[float]:
        """Parameters in ``(0, 1)`` where ``x'`` or ``y'`` is zero.

        ``x(theta) = cx + a cos theta + b sin theta`` is extreme where
        ``tan theta = b / a``, at two angles ``pi`` apart; likewise ``y``.

        Examples
        --------
        >>> Arc((0, 0), 1, 1, 0, -math.pi / 2, math.pi).extrema()
        [0.5]
        """
        found = set()
        for row in self._axes:
            base = math.atan2(row[1], row[0])
            for k in range(-4, 5):
                t = (base + k * math.pi - self.start_angle) / self.sweep if self.sweep else -1
                if 0 < t < 1:
                    found.add(round(t, 15))
        return sorted(found)

    def bounds(self) -> Box:
        """The tight axis-aligned box (end points and axis extrema).

        Examples
        --------
        >>> Arc((0, 0), 1, 1, 0, 0, math.pi).bounds()
        Box(xmin=-1.0, ymin=0.0, xmax=1.0, ymax=1.0)
        """
        ts = [0.0, *self.extrema(), 1.0]
        return Box.of_points(np.round(self.points_at(ts), 15))

    def length(self, tolerance: float = 1e-10) -> float:
        """Arc length: ``r |sweep|`` for a circle, adaptive Gauss-Legendre for an ellipse.

        Examples
        --------
        >>> round(Arc((0, 0), 2, 2, 0, 0, math.pi).length() / math.pi, 12)
        2.0
        """
        if self.rx == self.ry:
            return self.rx * abs(self.sweep)

        def speed(ts: Floats) -> Floats:
            d = self.derivative_at(ts)
            return np.asarray(np.hypot(d[:, 0], d[:, 1]))

        return integrate(speed, 0.0, 1.0, flatten.check_tolerance(tolerance))

    def area(self) -> float:
        """The exact contribution ``1/2 integral (x dy - y dx)`` to an enclosed area.

        With ``E = c + A u(theta)``: ``1/2 [c x A (u(theta_1) - u(theta_0))]
        + 1/2 det(A) sweep``, since ``u x u' = 1``.

        Examples
        --------
        >>> round(Arc((0, 0), 1, 1, 0, 0, 2 * math.pi).area() / math.pi, 12)
        1.0
        """
        # the exact ellipse's end points (not the stored ones: the closed form is
        # of the ellipse arc itself)
        ends = replace(self, start_point=None, end_point=None).points_at([0.0, 1.0])
        chord = ends[1] - ends[0]
        moment = self.center[0] * chord[1] - self.center[1] * chord[0]
        return float(0.5 * moment + 0.5 * self.rx * self.ry * self.sweep)

    def flatten_parameters(self, tolerance: float) -> Floats:
        """Equal angle steps whose chords stay within ``tolerance`` (see :func:`flatten.arc_steps`).

        Examples
        --------
        >>> len(Arc((0, 0), 1, 1, 0, 0, math.pi).flatten_parameters(1e-3)) - 1
        36
        """
        steps = flatten.arc_steps(self.sweep, max(self.rx, self.ry), tolerance)
        return np.linspace(0.0, 1.0, steps + 1)

    def flatten(self, tolerance: float) -> Floats:
        """A polyline within ``tolerance`` of the arc, its vertices on it.

        Examples
        --------
        >>> Arc((0, 0), 1, 1, 0, 0, math.pi).flatten(0.5).shape
        (3, 2)
        """
        return self.points_at(self.flatten_parameters(tolerance))

    def to_rational_quadratics(self) -> list[RationalQuadratic]:
        """The arc exactly, as rational quadratics of at most a quarter turn each.

        A circular arc of angle ``2a`` is the rational quadratic with end
        points on the circle, control point where the end tangents meet, and
        middle weight ``cos a``; an ellipse is its linear image (weights and
        control points map through the same matrix).

        Examples
        --------
        >>> pieces = Arc((0, 0), 1, 1, 0, 0, math.pi).to_rational_quadratics()
        >>> len(pieces), pieces[0].point(0.5).round(12).tolist()
        (2, [0.707106781187, 0.707106781187])
        """
        count = max(math.ceil(abs(self.sweep) / (math.pi / 2) - 1e-12), 1)
        step = self.sweep / count
        half = step / 2
        out = []
        for k in range(count):
            mid = self.start_angle + step * (k + 0.5)
            unit = np.array(
                [
                    [math.cos(mid - half), math.sin(mid - half)],
                    [math.cos(mid) / math.cos(half), math.sin(mid) / math.cos(half)],
                    [math.cos(mid + half), math.sin(mid + half)],
                ]
            )
            points = self.center + unit @ self._axes.T
            out.append(RationalQuadratic(points, math.cos(half)))
        return out


def circle(center: Any, radius: float, clockwise: bool = False) -> list[Arc]:
    """A full circle as two half-turn arcs starting at its rightmost point.

    Examples
    --------
    >>> [round(a.sweep, 6) for a in circle((0, 0), 1, clockwise=True)]
    [-3.141593, -3.141593]
    """
    sweep = -math.pi if clockwise else math.pi
    return [
        Arc(center, radius, radius, 0.0, 0.0, sweep),
        Arc(center, radius, radius, 0.0, sweep, sweep),
    ]
