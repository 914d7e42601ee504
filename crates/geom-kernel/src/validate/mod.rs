//! Validity of a multi-polygon: every OGC Simple Features rule for Polygon and
//! MultiPolygon (the set GEOS's `IsValidOp` checks) and, on request, RFC 7946 winding.
//!
//! Every decision is exact on the float64 coordinates as given (no grid, no rounding):
//! orientations are exact expansions ([`exact`]), equal points are equal bits. The
//! steps, each in its own module:
//!
//! 1. [`rings`]: each ring on its own: finite coordinates, at least three distinct
//!    points, some area, closed (on request), winding (on request).
//! 2. [`meetings`]: a sweep over the edges finds every pair that meets; a ring may not
//!    cross, overlap or touch itself, two rings may not cross or overlap (within a
//!    polygon: a self-intersection; across polygons: an overlap or a shared edge), and
//!    rings that meet at a point must not pass through each other there.
//! 3. [`topology`]: for rings that do not cross, one vertex each locates them: every
//!    hole inside its shell, no hole inside another, no shell inside another polygon
//!    (outside that polygon's holes); and the rings linked by their touch points must
//!    form no cycle (a cycle cuts the interior in two). Points where many rings meet
//!    at a vertex are judged at once by the order of their edges around it ([`hubs`]).
//!
//! Every problem is reported, in polygon and ring order; [`validate_with`] can stop at a
//! number of problems and says how many more there were.

pub(crate) mod exact;
mod hubs;
mod meetings;
mod rings;
#[cfg(test)]
mod tests;
mod topology;

use crate::error::Result;
use crate::layout::RingsView;

/// What rule a [`Problem`] breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProblemKind {
    /// A ring has fewer than three distinct points.
    TooFewPoints,
    /// A ring's last position is not its first (reported only when closed rings are
    /// required: [`ValidateOptions::closed`]).
    NotClosed,
    /// A coordinate is NaN or infinite.
    NonFinite,
    /// A ring crosses or overlaps itself, folds back on an edge, or encloses no area.
    SelfIntersection,
    /// A ring touches itself at a point (a vertex repeated, or on one of its own edges).
    SelfTouch,
    /// Two rings of one polygon cross or overlap along an edge.
    RingsIntersect,
    /// A hole lies outside its polygon's shell.
    HoleOutsideShell,
    /// A hole lies inside another hole of its polygon.
    NestedHoles,
    /// A polygon's rings touch in a cycle, cutting its interior in two.
    DisconnectedInterior,
    /// A polygon's shell lies inside another polygon (not in one of its holes).
    NestedShells,
    /// Two polygons' boundaries cross, so their interiors overlap.
    Overlap,
    /// Two polygons meet along an edge (they may touch only at points).
    SharedEdge,
    /// RFC 7946: a shell is clockwise.
    ShellClockwise,
    /// RFC 7946: a hole is counter-clockwise.
    HoleCounterClockwise,
}

impl ProblemKind {
    /// Every kind, in declaration order.
    pub const ALL: [ProblemKind; 14] = [
        ProblemKind::TooFewPoints,
        ProblemKind::NotClosed,
        ProblemKind::NonFinite,
        ProblemKind::SelfIntersection,
        ProblemKind::SelfTouch,
        ProblemKind::RingsIntersect,
        ProblemKind::HoleOutsideShell,
        ProblemKind::NestedHoles,
        ProblemKind::DisconnectedInterior,
        ProblemKind::NestedShells,
        ProblemKind::Overlap,
        ProblemKind::SharedEdge,
        ProblemKind::ShellClockwise,
        ProblemKind::HoleCounterClockwise,
    ];

    /// The kind's snake-case name, as the Python binding spells it.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::ProblemKind;
    /// assert_eq!(ProblemKind::HoleOutsideShell.name(), "hole_outside_shell");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            ProblemKind::TooFewPoints => "too_few_points",
            ProblemKind::NotClosed => "not_closed",
            ProblemKind::NonFinite => "non_finite",
            ProblemKind::SelfIntersection => "self_intersection",
            ProblemKind::SelfTouch => "self_touch",
            ProblemKind::RingsIntersect => "rings_intersect",
            ProblemKind::HoleOutsideShell => "hole_outside_shell",
            ProblemKind::NestedHoles => "nested_holes",
            ProblemKind::DisconnectedInterior => "disconnected_interior",
            ProblemKind::NestedShells => "nested_shells",
            ProblemKind::Overlap => "overlap",
            ProblemKind::SharedEdge => "shared_edge",
            ProblemKind::ShellClockwise => "shell_clockwise",
            ProblemKind::HoleCounterClockwise => "hole_counter_clockwise",
        }
    }

    /// Whether the kind means rings cross, overlap or touch where they may not; the
    /// location rules are not checked for polygons with such a problem.
    fn is_meeting(self) -> bool {
        matches!(
            self,
            ProblemKind::SelfIntersection
                | ProblemKind::SelfTouch
                | ProblemKind::RingsIntersect
                | ProblemKind::Overlap
                | ProblemKind::SharedEdge
        )
    }
}

/// One reason a multi-polygon is not valid, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The rule broken.
    pub kind: ProblemKind,
    /// Polygon index in the input.
    pub polygon: usize,
    /// Ring index within the polygon (0 = shell).
    pub ring: Option<usize>,
    /// Vertex index within the input ring, when one vertex is to blame.
    pub vertex: Option<usize>,
    /// Where, in input coordinates (a computed crossing point is rounded to floats).
    pub point: Option<[f64; 2]>,
    /// What is wrong, for people.
    pub reason: String,
}

/// How [`validate_with`] checks.
#[derive(Debug, Clone, Copy, Default)]
pub struct ValidateOptions {
    /// Also require RFC 7946 winding: shells counter-clockwise, holes clockwise.
    pub rfc7946: bool,
    /// Require every ring to repeat its first position last (GeoJSON's rule); without
    /// it an open ring is read as closed by its last edge.
    pub closed: bool,
    /// Report at most this many problems (`None`: all).
    pub max_problems: Option<usize>,
}

/// The problems found, and how many more there were beyond `max_problems`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    pub problems: Vec<Problem>,
    /// Problems found but not listed because of [`ValidateOptions::max_problems`].
    pub more: usize,
}

/// Every reason `rings` is not a valid multi-polygon (empty when it is valid). With
/// `rfc7946`, shells must also be counter-clockwise and holes clockwise.
///
/// # Examples
/// ```
/// use geom_kernel::{validate, ProblemKind, RingsView};
/// let bowtie = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
/// let view = RingsView { coords: &bowtie, ring_offsets: &[0, 4], polygon_offsets: &[0, 1] };
/// let problems = validate(&view, false).unwrap();
/// assert!(problems.iter().any(|p| p.kind == ProblemKind::SelfIntersection), "{problems:?}");
/// ```
pub fn validate(view: &RingsView<'_>, rfc7946: bool) -> Result<Vec<Problem>> {
    let options = ValidateOptions {
        rfc7946,
        ..ValidateOptions::default()
    };
    Ok(validate_with(view, &options)?.problems)
}

/// Every reason `rings` is not a valid multi-polygon, checked as `options` say.
///
/// # Errors
/// `InvalidInput` when the offsets are inconsistent, or when the nonzero coordinate
/// magnitudes span more than `2^930` (no exact float64 predicate covers them).
///
/// # Examples
/// ```
/// use geom_kernel::{validate_with, ProblemKind, RingsView, ValidateOptions};
/// // a square whose hole is a diamond touching all four sides: the interior is cut
/// let coords = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0],
///               [0.0, 5.0], [5.0, 10.0], [10.0, 5.0], [5.0, 0.0]];
/// let view = RingsView { coords: &coords, ring_offsets: &[0, 4, 8], polygon_offsets: &[0, 2] };
/// let options = ValidateOptions { max_problems: Some(0), ..ValidateOptions::default() };
/// let report = validate_with(&view, &options).unwrap();
/// assert_eq!((report.problems.len(), report.more), (0, 1));
/// let report = validate_with(&view, &ValidateOptions::default()).unwrap();
/// assert_eq!(report.problems[0].kind, ProblemKind::DisconnectedInterior);
/// ```
pub fn validate_with(view: &RingsView<'_>, options: &ValidateOptions) -> Result<Report> {
    let mut problems = Vec::new();
    let read = rings::read(view, options.rfc7946, options.closed, &mut problems)?;
    let found = meetings::find(&read, &mut problems);
    let mut tainted = found.tainted;
    tainted.extend(
        problems
            .iter()
            .filter(|p| p.kind.is_meeting())
            .map(|p| p.polygon),
    );
    topology::check(&read, &found.touches, &tainted, &mut problems);
    problems.sort_by_key(|p| (p.polygon, p.ring));
    let mut more = 0;
    if let Some(max) = options.max_problems {
        more = problems.len().saturating_sub(max);
        problems.truncate(max);
    }
    Ok(Report { problems, more })
}
