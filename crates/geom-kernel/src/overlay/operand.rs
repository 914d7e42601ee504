//! Grid conversion: an operand's `f64` rings as rings of grid points.
//!
//! Every coordinate is snapped to the grid in one pass; consecutive repeats and the
//! closing point go, and rings that bound nothing (fewer than three distinct points, or
//! all on one line) are left out and reported by location. The invariant handed on: a
//! [`GridRing`] has at least three distinct points off one line and no consecutive
//! repeats, and it keeps the polygon and ring index of its input for messages. A
//! coordinate that is not finite or too large for the grid is an input error naming its
//! vertex, never a clamped point.

use super::originals::Rounding;
use crate::assemble::GridPolygons;
use crate::error::{ErrorKind, GeomError, Location, Result};
use crate::grid::{Grid, Point, Snapped, MAX_COORD};
use crate::layout::RingsView;
use crate::FillRule;

/// One ring on the grid, with where it came from.
#[derive(Debug, Clone)]
pub(crate) struct GridRing {
    pub pts: Vec<Point>,
    pub polygon: usize,
    pub ring: usize,
    /// Already in the orientation convention and simple (from the kernel itself).
    pub oriented: bool,
}

/// An operand on the grid.
#[derive(Debug, Clone, Default)]
pub(crate) struct GridOperand {
    pub rings: Vec<GridRing>,
    pub fill: Option<FillRule>,
    /// Produced by the kernel: simple rings, fixed orientation, polygon structure.
    pub valid: bool,
}

impl GridOperand {
    /// A kernel result as an operand of a further operation.
    pub fn from_polygons(polys: GridPolygons) -> GridOperand {
        let rings = polys
            .into_iter()
            .enumerate()
            .flat_map(|(p, rings)| {
                rings.into_iter().enumerate().map(move |(r, pts)| GridRing {
                    pts,
                    polygon: p,
                    ring: r,
                    oriented: true,
                })
            })
            .collect();
        GridOperand {
            rings,
            fill: None,
            valid: true,
        }
    }
}

/// The largest finite absolute x and y coordinates of an operand (what the grid must hold).
pub(crate) fn max_abs(view: &RingsView<'_>) -> (f64, f64) {
    let big = |m: f64, v: f64| if v.is_finite() { m.max(v.abs()) } else { m };
    // Four independent running maxima: one would make every step wait for the last
    // (this pass reads every coordinate before anything else can start).
    let mut m = [0.0f64; 8];
    let mut quads = view.coords.chunks_exact(4);
    for q in &mut quads {
        for (k, &[x, y]) in q.iter().enumerate() {
            m[2 * k] = big(m[2 * k], x);
            m[2 * k + 1] = big(m[2 * k + 1], y);
        }
    }
    for &[x, y] in quads.remainder() {
        m[0] = big(m[0], x);
        m[1] = big(m[1], y);
    }
    (
        m[0].max(m[2]).max(m[4]).max(m[6]),
        m[1].max(m[3]).max(m[5]).max(m[7]),
    )
}

/// Converts an operand to the grid. Consecutive repeated points (and the closing point)
/// are removed; rings with fewer than three distinct points, or all on one line, bound
/// nothing and are left out, and their locations returned so the caller can say so.
/// Under polygon structure the holes of a polygon whose shell is degenerate go too.
pub(crate) fn to_grid(
    view: &RingsView<'_>,
    operand: usize,
    fill: Option<FillRule>,
    grid: &Grid,
) -> Result<(GridOperand, Vec<Location>)> {
    convert(view, operand, fill, grid, &mut ())
}

/// [`to_grid`], noting in `rounding` the coordinates the grid rounds as it snaps them
/// (for [`super::Originals`]: the one pass over the coordinates serves both).
pub(crate) fn to_grid_noting(
    view: &RingsView<'_>,
    operand: usize,
    fill: Option<FillRule>,
    grid: &Grid,
    rounding: &mut Rounding,
) -> Result<(GridOperand, Vec<Location>)> {
    convert(view, operand, fill, grid, rounding)
}

/// What grid conversion tells about each coordinate it snaps: nothing, or a [`Rounding`].
pub(crate) trait NoteSnaps {
    /// `(x, y)` snapped to `snapped` on `grid`.
    fn note(&mut self, x: f64, y: f64, snapped: Snapped, grid: &Grid);

    /// How many rounded vertices are noted so far (a ring's start, for [`Self::ring`]).
    fn noted(&self) -> usize;

    /// A ring's coordinates and grid points, all noted since `from`: the spikes its
    /// rounding folded are unfolded in `pts` (where the originals are kept:
    /// [`super::unfold`]).
    fn ring(&mut self, coords: &[[f64; 2]], pts: &mut [Point], grid: &Grid, from: usize);
}

impl NoteSnaps for () {
    #[inline(always)]
    fn note(&mut self, _: f64, _: f64, _: Snapped, _: &Grid) {}

    #[inline(always)]
    fn noted(&self) -> usize {
        0
    }

    #[inline(always)]
    fn ring(&mut self, _: &[[f64; 2]], _: &mut [Point], _: &Grid, _: usize) {}
}

fn convert<N: NoteSnaps>(
    view: &RingsView<'_>,
    operand: usize,
    fill: Option<FillRule>,
    grid: &Grid,
    notes: &mut N,
) -> Result<(GridOperand, Vec<Location>)> {
    let mut rings = Vec::new();
    let mut degenerate = Vec::new();
    let mut empty_shell: Option<usize> = None;
    for (polygon, ring, coords) in view.rings(operand)? {
        let here = Location::ring(operand, polygon, ring);
        // One branch-free pass (every coordinate snapped, validity gathered), then the
        // consecutive repeats dropped; only a ring with a bad coordinate is read again,
        // to say which vertex.
        let mut ok = true;
        let from = notes.noted();
        let mut pts: Vec<Point> = coords
            .iter()
            .map(|&[x, y]| {
                let snapped = grid.snap_noting(x, y);
                ok &= snapped.on_grid;
                notes.note(x, y, snapped, grid);
                snapped.point
            })
            .collect();
        if !ok {
            return Err(bad_coordinate(coords, here, grid));
        }
        notes.ring(coords, &mut pts, grid, from);
        pts.dedup();
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        if distinct_at_least_three(&pts) {
            // Under polygon structure a polygon whose shell bounds nothing is empty: its
            // holes must not subtract from other polygons.
            if fill.is_none() && ring > 0 && empty_shell == Some(polygon) {
                continue;
            }
            rings.push(GridRing {
                pts,
                polygon,
                ring,
                oriented: false,
            });
        } else {
            if ring == 0 {
                empty_shell = Some(polygon);
            }
            degenerate.push(here);
        }
    }
    Ok((
        GridOperand {
            rings,
            fill,
            valid: false,
        },
        degenerate,
    ))
}

/// The error for the first coordinate of a ring that is not finite or not on the grid.
fn bad_coordinate(coords: &[[f64; 2]], here: Location, grid: &Grid) -> GeomError {
    for (v, &[x, y]) in coords.iter().enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            return GeomError::invalid(
                ErrorKind::NonFinite,
                here.with_vertex(v),
                format!("non-finite coordinate ({}, {})", show(x), show(y)),
            );
        }
        if grid.to_grid(x, y).is_none() {
            return GeomError::invalid(
                ErrorKind::TooLarge,
                here.with_vertex(v),
                format!(
                    "coordinate ({}, {}) is too large for the grid: at most {} units of {:e} from the origin",
                    show(x),
                    show(y),
                    MAX_COORD,
                    grid.unit()
                ),
            );
        }
    }
    GeomError::Internal("a coordinate was refused but none is bad".into())
}

/// A coordinate as people read it: positional in the usual range, exponent notation
/// beyond it (Rust's `{}` would print 1e-300 with 300 zeros), as Python's `repr` does.
pub(crate) fn show(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Whether a ring (consecutive repeats removed) bounds anything: at least three distinct
/// points, not all on one line. A ring that fails bounds no area under any fill rule.
fn distinct_at_least_three(pts: &[Point]) -> bool {
    if pts.len() < 3 {
        return false;
    }
    let p0 = pts[0];
    // Two distinct points only (they may alternate) or all on one line: degenerate.
    let Some(&p1) = pts.iter().find(|&&p| p != p0) else {
        return false;
    };
    pts.iter()
        .any(|&p| crate::predicates::orient(p0, p1, p) != std::cmp::Ordering::Equal)
}
