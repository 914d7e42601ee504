"""What :func:`geom.validate` reports: one :class:`Problem` per reason a shape is not a
valid OGC MultiPolygon, collected in :class:`Problems`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from geom.errors import format_location, format_path

__all__ = ["PROBLEM_KINDS", "Problem", "Problems"]

PROBLEM_KINDS = (
    "too_few_points",
    "not_closed",
    "non_finite",
    "self_intersection",
    "self_touch",
    "rings_intersect",
    "hole_outside_shell",
    "nested_holes",
    "disconnected_interior",
    "nested_shells",
    "overlap",
    "shared_edge",
    "shell_clockwise",
    "hole_counter_clockwise",
)
"""Every :attr:`Problem.kind`, in the kernel's order (see :class:`Problem`)."""


@dataclass(frozen=True, slots=True)
class Problem:
    """One reason a shape is not a valid OGC MultiPolygon, found by :func:`geom.validate`.

    Attributes
    ----------
    polygon : int
        Zero-based polygon index (as in :attr:`geom.Shape.polygons` of the rings as
        given: shell first, then holes).
    ring, vertex : int or None
        Ring within the polygon and vertex within the ring, when the problem has one.
    reason : str
        What is wrong, e.g. ``"ring crosses itself near [1.0, 1.0]"``.
    path : list of str or int, or None
        JSON location of the ring or vertex, when the shape came from GeoJSON
        (starting with ``"features", i`` for a feature of a FeatureCollection).
    kind : str
        The rule broken, one of :data:`PROBLEM_KINDS`:

        ``too_few_points``
            a ring has fewer than three distinct points;
        ``not_closed``
            a GeoJSON ring does not repeat its first position (checked with
            ``rfc7946=True``; otherwise an open ring is read as closed);
        ``non_finite``
            a coordinate is NaN or infinite;
        ``self_intersection``
            a ring crosses or overlaps itself, folds back, or encloses no area;
        ``self_touch``
            a ring touches itself at a point;
        ``rings_intersect``
            two rings of one polygon cross or overlap along an edge;
        ``hole_outside_shell``, ``nested_holes``
            a hole outside its shell, a hole inside another hole;
        ``disconnected_interior``
            rings touch in a cycle that cuts the polygon's interior in two;
        ``nested_shells``
            a polygon lies inside another (not in one of its holes);
        ``overlap``, ``shared_edge``
            two polygons' interiors overlap, or they meet along an edge;
        ``shell_clockwise``, ``hole_counter_clockwise``
            RFC 7946 winding (with ``rfc7946=True``).
    point : tuple of float, or None
        Where, in the shape's coordinates (a crossing point is rounded to floats).
    feature : int or None
        The feature's index, for a problem of one feature of a FeatureCollection.

    Examples
    --------
    >>> str(Problem(0, 1, None, "hole lies outside its polygon's shell", kind="hole_outside_shell"))
    "polygon 0, ring 1: hole lies outside its polygon's shell"
    """

    polygon: int
    ring: int | None
    vertex: int | None
    reason: str
    path: list[str | int] | None = None
    kind: str = ""
    point: tuple[float, float] | None = None
    feature: int | None = None

    def __str__(self) -> str:
        text = format_location(None, self.polygon, self.ring, self.vertex)
        if self.feature is not None:
            text = f"feature {self.feature}, {text}"
        if self.path is not None:
            text += f" ({format_path(self.path)})"
        return f"{text}: {self.reason}"


class Problems(list[Problem]):
    """The problems :func:`geom.validate` lists, and how many more it found.

    A plain list of :class:`Problem` (``== []`` when the shape is valid) with one
    more attribute: ``more``, the number of problems found beyond ``max_problems``
    and not listed (0 without a limit).

    Examples
    --------
    >>> found = Problems([], more=3)
    >>> found == [], found.more, found.summary()
    (True, 3, 'and 3 more')
    """

    more: int

    def __init__(self, problems: Iterable[Problem] = (), more: int = 0) -> None:
        super().__init__(problems)
        self.more = more

    def summary(self) -> str | None:
        """``"and N more"`` when the listing stopped at the limit, else ``None``."""
        return f"and {self.more} more" if self.more else None
