//! Flattening curved paths into rings, with a proven bound on the Hausdorff distance
//! between each curve and its chords.
//!
//! Every curve of every path is cut in one call: lines and Béziers of any degree, and
//! elliptical arcs. The polyline of a curve is the curve evaluated at its cut parameters,
//! so its vertices lie on the curve; each chord is accepted only when a bound on its
//! distance to its piece of curve holds (`chord`), a piece that fails is halved, and so
//! the bound holds whatever the first guess (`guess`: Levien's for quadratics, kurbo's
//! for cubics) — at cusps, loops, inflections, coincident control points and
//! zero-length curves alike. Arcs take equal angle steps from the exact sagitta
//! ([`EllipseArc::steps`]).
//!
//! Only what an answer needs is cut finely: given a region, a curve whose box misses it
//! is one chord (replacing a curve by its chord changes the filled region only inside
//! the curve's convex hull, which its box holds), and a ring whose box misses it is left
//! out. [`flatten_pair`] goes further for the two operands of one boolean: it cuts both
//! boundaries where they may meet (`cover`) and draws as its chord every piece that lies
//! wholly on the side of the other operand the answer drops (`pair`).
//!
//! geom's Python package keeps a numpy implementation of the same steps as its
//! reference (`geom/curves/flatten.py`); both make the same cuts.
//!
//! # Examples
//! ```
//! use geom_kernel::flatten::{flatten, Curve, CurvePaths, EllipseArc};
//! use std::f64::consts::PI;
//! // a disc as two half circles
//! let curves = [
//!     Curve::Arc(EllipseArc::circle([0.0, 0.0], 1.0, 0.0, PI)),
//!     Curve::Arc(EllipseArc::circle([0.0, 0.0], 1.0, PI, PI)),
//! ];
//! let paths = CurvePaths { curves: &curves, ring_offsets: &[0, 2] };
//! let disc = flatten(&paths, 1e-3, None).unwrap();
//! assert_eq!((disc.chords, disc.coords.len()), (72, 72));
//! assert_eq!(disc.ring_offsets, vec![0, 72]);
//! assert_eq!((disc.curve[36], disc.parameter[36]), (1, 0.0));
//! ```

mod arc;
mod balance;
mod chord;
mod cover;
mod guess;
mod pair;
mod table;

pub use arc::EllipseArc;
pub use balance::{sliver, Chords, CUT_SHARE};
pub use pair::{flatten_pair, flatten_pair_with, PairOperand};
pub use table::{CurveBuffers, KIND_ARC, KIND_BEZIER};

use crate::error::{ErrorKind, GeomError, Location, Result};
use balance::{balance_ring, RingVertices};
use chord::{point_at, polygon_length, refine, Scratch};

/// At most this many chords in one call: a tolerance that needs more is far below the
/// resolution that any use of the rings can have, and is refused rather than allowed to
/// exhaust memory.
pub const MAX_CHORDS: usize = 1 << 24;

/// One curve of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Curve<'a> {
    /// A Bézier of degree `points.len() - 1` (a line for two points).
    Bezier(&'a [[f64; 2]]),
    /// An elliptical arc.
    Arc(EllipseArc),
}

impl Curve<'_> {
    fn is_line(&self) -> bool {
        matches!(self, Curve::Bezier(points) if points.len() <= 2)
    }

    /// A box holding the curve: a Bézier's control points', an arc's tight box.
    fn quick_box(&self) -> Region {
        match self {
            Curve::Bezier(points) => Region::of_points(points),
            Curve::Arc(arc) => arc.bounds(),
        }
    }

    /// The largest absolute coordinate of its points (an arc's: of its box).
    fn largest_coordinate(&self) -> f64 {
        let b = self.quick_box();
        [b.xmin, b.ymin, b.xmax, b.ymax]
            .iter()
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    }

    /// The curve's points at the parameters `ts`, appended to `out`.
    fn push_points(&self, ts: &[f64], evaluation: &mut Vec<[f64; 2]>, out: &mut Vec<[f64; 2]>) {
        out.extend(ts.iter().map(|&t| match self {
            Curve::Bezier(points) => point_at(points, t, evaluation),
            Curve::Arc(arc) => arc.point(t),
        }));
    }

    /// An upper bound on the curve's length without flattening it.
    fn length_bound(&self) -> f64 {
        match self {
            Curve::Bezier(points) => polygon_length(points),
            Curve::Arc(arc) => arc.length_bound(),
        }
    }
}

/// Closed paths of curves: ring `r` is `curves[ring_offsets[r]..ring_offsets[r + 1]]`,
/// each curve starting where the previous one ends (the last ends at the first's start).
#[derive(Debug, Clone, Copy)]
pub struct CurvePaths<'a> {
    pub curves: &'a [Curve<'a>],
    pub ring_offsets: &'a [i64],
}

/// A closed axis-aligned box.
///
/// # Examples
/// ```
/// use geom_kernel::flatten::Region;
/// let unit = Region { xmin: 0.0, ymin: 0.0, xmax: 1.0, ymax: 1.0 };
/// assert!(unit.intersects(&Region { xmin: 1.0, ymin: 1.0, xmax: 2.0, ymax: 2.0 }));
/// assert!(!unit.intersects(&Region { xmin: 1.5, ymin: 0.0, xmax: 2.0, ymax: 1.0 }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    pub xmin: f64,
    pub ymin: f64,
    pub xmax: f64,
    pub ymax: f64,
}

impl Region {
    /// Whether the closed boxes share a point.
    pub fn intersects(&self, other: &Region) -> bool {
        self.xmin <= other.xmax
            && other.xmin <= self.xmax
            && self.ymin <= other.ymax
            && other.ymin <= self.ymax
    }

    /// The box of some points (of none: an empty box, which meets nothing).
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::flatten::Region;
    /// let b = Region::of_points(&[[0.0, 1.0], [2.0, -1.0]]);
    /// assert_eq!((b.xmin, b.ymin, b.xmax, b.ymax), (0.0, -1.0, 2.0, 1.0));
    /// ```
    pub fn of_points(points: &[[f64; 2]]) -> Region {
        let empty = Region {
            xmin: f64::INFINITY,
            ymin: f64::INFINITY,
            xmax: f64::NEG_INFINITY,
            ymax: f64::NEG_INFINITY,
        };
        points
            .iter()
            .fold(empty, |b, p| b.union(&Region::point(*p)))
    }

    fn point(p: [f64; 2]) -> Region {
        Region {
            xmin: p[0],
            ymin: p[1],
            xmax: p[0],
            ymax: p[1],
        }
    }

    /// The box grown by `m` on every side.
    pub(crate) fn padded(&self, m: f64) -> Region {
        Region {
            xmin: self.xmin - m,
            ymin: self.ymin - m,
            xmax: self.xmax + m,
            ymax: self.ymax + m,
        }
    }

    fn union(&self, other: &Region) -> Region {
        Region {
            xmin: self.xmin.min(other.xmin),
            ymin: self.ymin.min(other.ymin),
            xmax: self.xmax.max(other.xmax),
            ymax: self.ymax.max(other.ymax),
        }
    }
}

/// The rings of a flattening, in the flat layout, and what it did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Flattening {
    /// Every ring's vertices (open rings), ring after ring.
    pub coords: Vec<[f64; 2]>,
    /// Ring `r` is `coords[ring_offsets[r]..ring_offsets[r + 1]]`; rings whose box misses
    /// the region, and rings of no curves, are left out.
    pub ring_offsets: Vec<i64>,
    /// Per vertex: the index (into `CurvePaths::curves`) of the curve whose chord starts
    /// there.
    pub curve: Vec<i64>,
    /// Per vertex: its parameter on that curve.
    pub parameter: Vec<f64>,
    /// The chords made.
    pub chords: usize,
    /// The curves (not lines) met, in every ring.
    pub curves: usize,
    /// The curves left as one chord, or left out with their ring, because their boxes
    /// miss the region.
    pub unsplit: usize,
    /// An upper bound on the total length of the curves (not lines): the control
    /// polygons' lengths of the accepted pieces for Béziers (a Bézier is never longer
    /// than its control polygon), `max(rx, ry) |sweep|` for arcs.
    pub length_bound: f64,
    /// The parts of curves drawn as one chord because they lie on the side of the other
    /// operand that the answer drops ([`flatten_pair`]; `0` from [`flatten`]).
    pub coarse: usize,
}

fn invalid(kind: ErrorKind, location: Location, reason: String) -> GeomError {
    GeomError::invalid(kind, location, reason)
}

/// A tolerance below this share of a curve's largest coordinate is below what `f64`
/// chord bounds can resolve there (rounding alone is `2^-53` of it): every piece would
/// fail its check until halving stops.
const RESOLUTION: f64 = 1.0 / (1u64 << 50) as f64;

/// Checks every curve: at least two points, finite numbers, positive radii, coordinates
/// that `f64` resolves to `tolerance`.
fn check_curves(paths: &CurvePaths<'_>, tolerance: f64) -> Result<()> {
    crate::layout::check_offsets(
        paths.ring_offsets,
        paths.curves.len(),
        "ring_offsets",
        "curves",
        Location::operand(0),
    )?;
    for (r, w) in paths.ring_offsets.windows(2).enumerate() {
        for k in w[0] as usize..w[1] as usize {
            let here = Location {
                ring: Some(r),
                vertex: Some(k),
                ..Location::operand(0)
            };
            let (finite, what) = match &paths.curves[k] {
                Curve::Bezier(points) if points.len() < 2 => {
                    return Err(invalid(
                        ErrorKind::Layout,
                        here,
                        format!(
                            "curve {k} is a Bézier of {} control points (two at least)",
                            points.len()
                        ),
                    ))
                }
                Curve::Bezier(points) => (
                    points.iter().flatten().all(|v| v.is_finite()),
                    "control point",
                ),
                Curve::Arc(a) => {
                    if !(a.rx > 0.0 && a.ry > 0.0) {
                        return Err(invalid(
                            ErrorKind::NonFinite,
                            here,
                            format!("arc {k} has radii {} and {} (positive needed)", a.rx, a.ry),
                        ));
                    }
                    let numbers = [a.rx, a.ry, a.rotation, a.start_angle, a.sweep];
                    let points = [a.center, a.start_point, a.end_point];
                    (
                        numbers
                            .iter()
                            .chain(points.iter().flatten())
                            .all(|v| v.is_finite()),
                        "arc number",
                    )
                }
            };
            if !finite {
                return Err(invalid(
                    ErrorKind::NonFinite,
                    here,
                    format!("curve {k} has a non-finite {what}"),
                ));
            }
            let largest = paths.curves[k].largest_coordinate();
            if tolerance < largest * RESOLUTION {
                return Err(invalid(
                    ErrorKind::Tolerance,
                    here,
                    format!(
                        "tolerance {tolerance:e} is below the float64 resolution of curve {k}, \
                         whose coordinates reach {largest:e}"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The cut parameters' starts of one curve (`0` first; `1` implied), and its length
/// bound.
fn cuts(
    curve: &Curve<'_>,
    tolerance: f64,
    whole: bool,
    budget: usize,
    scratch: &mut Scratch,
) -> Result<(Vec<f64>, f64)> {
    let mut guess = Vec::new();
    let refined = match *curve {
        Curve::Bezier(points) if whole || points.len() <= 2 => {
            return Ok((vec![0.0], polygon_length(points)))
        }
        Curve::Bezier(points) if points.len() == 3 => {
            guess::quadratic(points, tolerance, &mut guess);
            refine(points, &mut guess, tolerance, budget, scratch)
        }
        Curve::Bezier(points) if points.len() == 4 => {
            guess::cubic(points, tolerance, &mut guess, scratch);
            refine(points, &mut guess, tolerance, budget, scratch)
        }
        Curve::Bezier(points) => refine(points, &mut guess, tolerance, budget, scratch),
        Curve::Arc(arc) if whole => return Ok((vec![0.0], arc.length_bound())),
        Curve::Arc(arc) => {
            let steps = arc
                .steps(tolerance)
                .filter(|&n| n <= budget)
                .ok_or_else(|| too_many(tolerance))?;
            let step = 1.0 / steps as f64;
            return Ok((
                (0..steps).map(|i| i as f64 * step).collect(),
                arc.length_bound(),
            ));
        }
    };
    let refined = refined.ok_or_else(|| too_many(tolerance))?;
    Ok((refined.starts, refined.length_bound))
}

fn too_many(tolerance: f64) -> GeomError {
    invalid(
        ErrorKind::TooLarge,
        Location::operand(0),
        format!("flattening to tolerance {tolerance:e} needs more than {MAX_CHORDS} chords"),
    )
}

/// Every ring of `paths` flattened to `tolerance` (absolute, in coordinate units); with
/// a `region`, curves whose boxes miss it are single chords and rings whose boxes miss
/// it are left out (see the module docs).
///
/// Errors: a tolerance that is not positive and finite; ring offsets that do not
/// describe rings of the curves; a Bézier of fewer than two points; a non-finite number,
/// a non-positive radius, or a tolerance below `2^-50` of the curve's largest coordinate
/// (located by ring and, as `vertex`, the curve's index); more than [`MAX_CHORDS`]
/// chords.
///
/// # Examples
/// ```
/// use geom_kernel::flatten::{flatten, Curve, CurvePaths, Region};
/// // a quadratic arch closed by a line
/// let arch = [[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]];
/// let back = [[2.0, 0.0], [0.0, 0.0]];
/// let curves = [Curve::Bezier(&arch), Curve::Bezier(&back)];
/// let paths = CurvePaths { curves: &curves, ring_offsets: &[0, 2] };
/// let out = flatten(&paths, 0.01, None).unwrap();
/// assert_eq!(out.chords, 9 + 1);
/// let far = Region { xmin: 5.0, ymin: 5.0, xmax: 6.0, ymax: 6.0 };
/// let skipped = flatten(&paths, 0.01, Some(far)).unwrap();
/// assert_eq!((skipped.chords, skipped.unsplit, skipped.ring_offsets), (0, 1, vec![0]));
/// ```
pub fn flatten(
    paths: &CurvePaths<'_>,
    tolerance: f64,
    region: Option<Region>,
) -> Result<Flattening> {
    flatten_with(paths, tolerance, region, Chords::OnCurve)
}

/// The tolerance, checked: positive and finite.
fn check_tolerance(tolerance: f64) -> Result<()> {
    if tolerance.is_finite() && tolerance > 0.0 {
        return Ok(());
    }
    Err(invalid(
        ErrorKind::Tolerance,
        Location::operand(0),
        format!("tolerance must be a positive finite number, got {tolerance}"),
    ))
}

/// [`flatten`] with its vertices placed as `chords` says: [`Chords::Balanced`] cuts to
/// [`CUT_SHARE`] of the tolerance and moves the vertices off the curve so that every
/// chord gives back the area it cuts off (the polyline still within `tolerance` of the
/// curve, both ways; see [`Chords`]). The curves drawn as one chord because their boxes
/// miss the region keep their ends on the curve.
///
/// # Examples
/// ```
/// use geom_kernel::flatten::{flatten_with, Chords, Curve, CurvePaths, EllipseArc};
/// use std::f64::consts::PI;
/// let disc = [Curve::Arc(EllipseArc::circle([0.0, 0.0], 1.0, 0.0, 2.0 * PI))];
/// let paths = CurvePaths { curves: &disc, ring_offsets: &[0, 1] };
/// let area = |c: &[[f64; 2]]| {
///     (0..c.len()).map(|i| {
///         let (p, q) = (c[i], c[(i + 1) % c.len()]);
///         p[0] * q[1] - q[0] * p[1]
///     }).sum::<f64>() / 2.0
/// };
/// let on_curve = flatten_with(&paths, 1e-3, None, Chords::OnCurve).unwrap();
/// let balanced = flatten_with(&paths, 1e-3, None, Chords::Balanced).unwrap();
/// assert!(PI - area(&on_curve.coords) > 1e-3);
/// assert!((PI - area(&balanced.coords)).abs() < 1e-8);
/// ```
pub fn flatten_with(
    paths: &CurvePaths<'_>,
    tolerance: f64,
    region: Option<Region>,
    chords: Chords,
) -> Result<Flattening> {
    check_tolerance(tolerance)?;
    let largest_move = chords.largest_move(tolerance);
    let tolerance = chords.cut_tolerance(tolerance);
    check_curves(paths, tolerance)?;
    let mut out = Flattening {
        ring_offsets: vec![0],
        ..Flattening::default()
    };
    let mut scratch = Scratch::default();
    let mut evaluation = Vec::new();
    for w in paths.ring_offsets.windows(2) {
        let (first, last) = (w[0] as usize, w[1] as usize);
        let ring = &paths.curves[first..last];
        let curved = ring.iter().filter(|c| !c.is_line());
        out.curves += curved.clone().count();
        if ring.is_empty() {
            continue;
        }
        if let Some(region) = &region {
            let ring_box = ring
                .iter()
                .fold(ring[0].quick_box(), |b, c| b.union(&c.quick_box()));
            if !ring_box.intersects(region) {
                // the whole ring lies outside: it bounds nothing of the answer
                out.unsplit += curved.clone().count();
                out.length_bound += curved.map(Curve::length_bound).sum::<f64>();
                continue;
            }
        }
        let ring_start = out.coords.len();
        let mut coarse = Vec::new();
        for (k, curve) in ring.iter().enumerate() {
            let whole = region
                .as_ref()
                .is_some_and(|r| !curve.is_line() && !curve.quick_box().intersects(r));
            out.unsplit += usize::from(whole);
            let budget = MAX_CHORDS - out.chords;
            let (starts, length) = cuts(curve, tolerance, whole, budget, &mut scratch)?;
            if !curve.is_line() {
                out.length_bound += length;
            }
            out.chords += starts.len();
            if out.chords > MAX_CHORDS {
                return Err(too_many(tolerance));
            }
            curve.push_points(&starts, &mut evaluation, &mut out.coords);
            out.curve
                .extend(std::iter::repeat_n((first + k) as i64, starts.len()));
            out.parameter.extend_from_slice(&starts);
            coarse.extend(std::iter::repeat_n(whole, starts.len()));
        }
        if chords == Chords::Balanced {
            let ring_vertices = RingVertices {
                coords: &mut out.coords[ring_start..],
                curve: &out.curve[ring_start..],
                parameter: &out.parameter[ring_start..],
                coarse: &coarse,
            };
            balance_ring(paths.curves, ring_vertices, largest_move, &mut scratch);
        }
        out.ring_offsets.push(out.coords.len() as i64);
    }
    Ok(out)
}
