//! # geom-kernel
//!
//! Robust boolean operations — union, intersection, difference, xor — on polygons with
//! holes and many parts, any winding, under polygon structure or an explicit fill rule.
//!
//! The algorithm is the classic coplanar polygon boolean, on an integer grid. The
//! modules, in the order an operation runs them:
//!
//! - [`layout`]: the flat buffers (coordinates, ring and polygon offsets) that cross the
//!   boundary, in and out, offsets checked before any ring is read;
//! - [`grid`] and `overlay::operand`: `f64` input mapped to integer grid points, rings
//!   that bound nothing reported; `focus` picks a finer grid for small intersections
//!   beside huge coordinates, `window` for union, difference and xor with a small
//!   operand inside a huge one's box;
//! - `overlay::normalize`: the parts of polygon structure that summed windings cannot
//!   take as given (entangled polygons with holes, self-crossing rings) replaced by their
//!   own region;
//! - `overlay::pipeline`, which runs the steps:
//!   1. `orient`: orientation fixing (shells counter-clockwise, holes clockwise);
//!   2. `noding` and `pair_predicates`: parametric split of crossing edges, found
//!      monotone chain against monotone chain and repeated on rounded fragments until
//!      the arrangement is noded, then cut into the `arrangement`'s pieces that meet only
//!      at their ends;
//!   3. `collinear`: collinear overlaps resolved with [`intervals`] booleans into shared
//!      pieces carrying both operands' windings;
//!   4. [`classify`]: every fragment classified inside/outside each operand in one sweep;
//!   5. selection per operation ([`BoolOp::keeps`]) and `assemble`: closed, simple,
//!      nested rings — a valid OGC multi-polygon with RFC 7946 winding;
//! - `overlay::output`: the grid polygons back to the flat `f64` layout, valid in `f64`;
//! - [`boolean_pairs`]: one operation on many pairs of operands, over threads;
//!   [`boolean_ragged`] the same on pairs of rows drawn from two columns, one ragged
//!   answer set;
//! - `pool`: the worker threads that live across calls, and [`with_threads`], the thread
//!   count the parallel phases of one operation may use;
//! - [`mod@validate`]: the exact validity check of any multi-polygon, independent of the
//!   pipeline.
//!
//! Every decision takes the sign of an exact integer determinant ([`predicates`]); the
//! [`grid`] maps `f64` input to integers and back.
//!
//! # Examples
//! ```
//! use geom_kernel::{boolean, BoolOp, Operand, Options, RingsView};
//! let square = |x0: f64| vec![[x0, 0.0], [x0 + 2.0, 0.0], [x0 + 2.0, 2.0], [x0, 2.0]];
//! let (a, b) = (square(0.0), square(1.0));
//! let view = |c: &'static [[f64; 2]]| RingsView { coords: c, ring_offsets: &[0, 4], polygon_offsets: &[0, 1] };
//! let (a, b): (&'static [[f64; 2]], &'static [[f64; 2]]) = (a.leak(), b.leak());
//! let out = boolean(BoolOp::Intersection, &Operand::new(view(a)), &Operand::new(view(b)), &Options::default()).unwrap();
//! assert_eq!(out.polygons.area(), 2.0);
//! assert_eq!(out.polygons.polygon(0)[0], &[[1.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 2.0]]);
//! ```
//!
//! # Validity
//! Output rings are simple and closed implicitly (open in the buffers), shells
//! counter-clockwise and holes clockwise, holes inside their shells touching them at
//! points at most, polygons with disjoint interiors, no repeated or collinear vertices.
//! Vertices are grid points: the input's, and crossings rounded to the nearest grid point
//! that is an `f64` — half a grid unit at most per coordinate (about `2^-61` of the
//! largest coordinate by default, at most `2^-60`), or where that is coarser, half the
//! gap between the doubles there — so the output coordinates are exact and its validity
//! holds in `f64`. On a caller's grid whose points are not all doubles (a decimal
//! `grid_size` such as 0.1, whose points go back as the correctly rounded `i / s`) the
//! `f64` answer is re-noded once more on a power-of-two grid, so it is valid in `f64`
//! too (see [`Grid::is_exact`]).
//!
//! # Performance
//! Rings are cut into monotone chains; chain pairs come from a banded sweep over x and
//! edge pairs from recursive bisection, so the work is about linear in the vertices plus
//! the edges near the other boundary. The classification sweep and assembly run per
//! piece (a maximal untouched run of a chain), not per edge. `docs/benchmarks.md` has
//! the figures against GEOS and Clipper2.

mod arrangement;
mod assemble;
mod bits;
mod bucket;
pub mod classify;
mod collinear;
pub mod error;
pub mod flatten;
mod focus;
pub mod grid;
pub mod intervals;
pub mod layout;
mod noding;
mod orient;
mod overlay;
mod pair_predicates;
mod pairs_batch;
mod pool;
pub mod predicates;
mod ragged_pairs;
mod search;
#[cfg(test)]
mod test_rng;
pub mod validate;
mod window;

pub use error::{ErrorKind, GeomError, Location, Result};
pub use grid::{Grid, Point};
pub use intervals::IntervalList;
pub use layout::{MultiPolygon, RingsView};
pub use pairs_batch::{boolean_pairs, caught, Pair, MIN_PARALLEL_VERTICES};
pub use pool::with_threads;
pub use ragged_pairs::{
    boolean_ragged, Column, PairError, RaggedBatch, RaggedOutput, RowRing, RowSets,
};
pub use validate::{validate, validate_with, Problem, ProblemKind, Report, ValidateOptions};

use overlay::{
    max_abs, overlay_grid_many, to_grid, to_grid_noting, union_all_grid, GridOperand, Originals,
    Rounding,
};
use std::str::FromStr;

/// The four boolean operations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BoolOp {
    Union,
    Intersection,
    /// Subject minus clip.
    Difference,
    /// Symmetric difference.
    Xor,
}

impl BoolOp {
    /// Whether a point inside the subject (`in_a`) and/or the clip (`in_b`) is in the
    /// result: the one place where the operations differ.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::BoolOp;
    /// assert!(BoolOp::Difference.keeps(true, false));
    /// assert!(!BoolOp::Difference.keeps(true, true));
    /// ```
    pub fn keeps(self, in_a: bool, in_b: bool) -> bool {
        match self {
            BoolOp::Union => in_a || in_b,
            BoolOp::Intersection => in_a && in_b,
            BoolOp::Difference => in_a && !in_b,
            BoolOp::Xor => in_a != in_b,
        }
    }
}

impl FromStr for BoolOp {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Ok(match s {
            "union" => BoolOp::Union,
            "intersection" => BoolOp::Intersection,
            "difference" => BoolOp::Difference,
            "xor" | "symmetric_difference" => BoolOp::Xor,
            _ => {
                return Err(format!(
                    "unknown operation {s:?}: expected union, intersection, difference or xor"
                ))
            }
        })
    }
}

/// How a set of closed paths fills the plane: a point's winding number `w` (each
/// counter-clockwise loop around it counts +1) decides whether it is inside.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FillRule {
    /// `w` odd.
    EvenOdd,
    /// `w != 0`.
    NonZero,
    /// `w > 0`.
    Positive,
    /// `w < 0`.
    Negative,
}

impl FillRule {
    /// Whether winding number `w` is inside under this rule.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::FillRule;
    /// assert!(FillRule::EvenOdd.is_inside(-1));
    /// assert!(!FillRule::EvenOdd.is_inside(2));
    /// assert!(FillRule::Negative.is_inside(-2));
    /// ```
    #[inline]
    pub fn is_inside(self, w: i32) -> bool {
        match self {
            FillRule::EvenOdd => w % 2 != 0,
            FillRule::NonZero => w != 0,
            FillRule::Positive => w > 0,
            FillRule::Negative => w < 0,
        }
    }
}

impl FromStr for FillRule {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Ok(match s {
            "evenodd" => FillRule::EvenOdd,
            "nonzero" => FillRule::NonZero,
            "positive" => FillRule::Positive,
            "negative" => FillRule::Negative,
            _ => {
                return Err(format!(
                    "unknown fill rule {s:?}: expected evenodd, nonzero, positive or negative"
                ))
            }
        })
    }
}

/// One operand: its rings and how they fill the plane (`None`: polygon structure —
/// exterior minus holes, parts unioned, any winding).
#[derive(Debug, Clone, Copy)]
pub struct Operand<'a> {
    pub rings: RingsView<'a>,
    pub fill: Option<FillRule>,
}

impl<'a> Operand<'a> {
    /// An operand of polygon structure.
    pub fn new(rings: RingsView<'a>) -> Self {
        Operand { rings, fill: None }
    }

    /// The same rings under an explicit fill rule.
    pub fn with_fill(self, fill: Option<FillRule>) -> Self {
        Operand { fill, ..self }
    }
}

/// Options of an operation.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// Compute on (and snap the result to) this grid spacing instead of the fitted one.
    pub grid_size: Option<f64>,
}

/// The answer of an operation.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    pub polygons: MultiPolygon,
    /// The grid spacing the answer was computed on.
    pub grid_unit: f64,
    /// Input rings with fewer than three distinct grid points, or all on one line, which
    /// bound nothing.
    pub degenerate: Vec<Location>,
}

fn grid_for(operands: &[Operand<'_>], options: &Options) -> Result<Grid> {
    match options.grid_size {
        Some(size) => Grid::with_size(size),
        None => {
            let (mx, my) = operands
                .iter()
                .map(|o| max_abs(&o.rings))
                .fold((0.0, 0.0), |(ax, ay), (x, y)| {
                    (f64::max(ax, x), f64::max(ay, y))
                });
            Ok(Grid::fitted(mx, my))
        }
    }
}

/// The operands on `grid`, the degenerate rings, and the input vertices the answer gives
/// back as sent (see `overlay::originals`): none under a caller's grid (`options`), whose
/// answer is snapped to it by request.
fn on_grid(
    operands: &[Operand<'_>],
    grid: &Grid,
    options: &Options,
) -> Result<(Vec<GridOperand>, Vec<Location>, Originals)> {
    let mut degenerate = Vec::new();
    let mut ops = Vec::with_capacity(operands.len());
    let mut roundings = Vec::new();
    // Each operand on a thread of its own: the conversions share nothing, and the first
    // operand's error (in order) is the one reported, as one thread would find it.
    let vertices = operands.iter().map(|o| o.rings.coords.len()).sum();
    let converted = pool::map_indexed(operands.len(), pool::threads_for(vertices), |k| {
        let o = &operands[k];
        if options.grid_size.is_none() {
            let mut rounding = Rounding::for_coordinates(o.rings.coords.len());
            let converted = to_grid_noting(&o.rings, k, o.fill, grid, &mut rounding)?;
            Ok((converted, Some(rounding)))
        } else {
            Ok((to_grid(&o.rings, k, o.fill, grid)?, None))
        }
    });
    for one in converted {
        let ((g, d), rounding) = one?;
        ops.push(g);
        degenerate.extend(d);
        roundings.extend(rounding);
    }
    let originals = Originals::of(roundings, operands, grid);
    Ok((ops, degenerate, originals))
}

/// `op(subject, clip)`.
///
/// # Examples
/// ```
/// use geom_kernel::{boolean, BoolOp, Operand, Options, RingsView};
/// const A: [[f64; 2]; 4] = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
/// const B: [[f64; 2]; 4] = [[1.0, 1.0], [1.0, 2.0], [2.0, 2.0], [2.0, 1.0]];
/// let ring = |c: &'static [[f64; 2]]| Operand::new(RingsView { coords: c, ring_offsets: &[0, 4], polygon_offsets: &[0, 1] });
/// let out = boolean(BoolOp::Difference, &ring(&A), &ring(&B), &Options::default()).unwrap();
/// assert_eq!(out.polygons.area(), 15.0);
/// assert_eq!(out.polygons.polygon(0).len(), 2, "a shell and a hole");
/// ```
pub fn boolean(
    op: BoolOp,
    subject: &Operand<'_>,
    clip: &Operand<'_>,
    options: &Options,
) -> Result<Output> {
    let mut outs = boolean_many(&[op], subject, clip, options)?;
    outs.pop()
        .ok_or_else(|| GeomError::Internal("one result expected".into()))
}

/// Several operations on one pair of operands, sharing the work they have in common:
/// grid conversion, orientation fixing, split, overlap and classification run once,
/// selection and assembly once per operation asked for.
///
/// # Examples
/// ```
/// use geom_kernel::{boolean_many, BoolOp, Operand, Options, RingsView};
/// const A: [[f64; 2]; 4] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
/// const B: [[f64; 2]; 4] = [[1.0, 0.0], [3.0, 0.0], [3.0, 2.0], [1.0, 2.0]];
/// let ring = |c: &'static [[f64; 2]]| Operand::new(RingsView { coords: c, ring_offsets: &[0, 4], polygon_offsets: &[0, 1] });
/// let ops = [BoolOp::Union, BoolOp::Intersection, BoolOp::Xor];
/// let outs = boolean_many(&ops, &ring(&A), &ring(&B), &Options::default()).unwrap();
/// let areas: Vec<f64> = outs.iter().map(|o| o.polygons.area()).collect();
/// assert_eq!(areas, vec![6.0, 2.0, 4.0]);
/// ```
pub fn boolean_many(
    ops: &[BoolOp],
    subject: &Operand<'_>,
    clip: &Operand<'_>,
    options: &Options,
) -> Result<Vec<Output>> {
    let operands = [*subject, *clip];
    let extent = extent_of(&operands, options)?;
    if let Some(groups) = extent.as_ref().and_then(focus::Extent::groups) {
        return grouped(&operands, &groups, ops.len(), |group| {
            boolean_many(ops, &group[0], &group[1], &Options::default())
        });
    }
    // The operands' boxes, read once: for the window, the focus and the grid.
    let boxes = extent
        .as_ref()
        .and_then(|e| e.operands[0].zip(e.operands[1]));
    if let Some((ba, bb)) = boxes {
        if ops.iter().any(|&op| op != BoolOp::Intersection) {
            if let Some(outs) = window::windowed(ops, &operands, [ba, bb])? {
                return Ok(outs);
            }
        } else if let Some(d) = focus::intersection_focus(&ba, &bb) {
            return focused_intersection(ops, &operands, &d);
        }
    }
    let grid = match &extent {
        Some(e) => e.grid(),
        None => grid_for(&operands, options)?,
    };
    let (grid_ops, degenerate, originals) = on_grid(&operands, &grid, options)?;
    if let Some(e) = extent
        .as_ref()
        .filter(|_| window::lost_vertices(&operands, &grid_ops, &degenerate))
    {
        let coarse = || overlay_outputs(ops, grid_ops, &grid, &degenerate, &originals);
        let inside =
            |parts: &[Operand<'_>]| boolean_many(ops, &parts[0], &parts[1], &Options::default());
        return window::detail_windowed(ops, &operands, e, coarse, inside);
    }
    overlay_outputs(ops, grid_ops, &grid, &degenerate, &originals)
}

/// Each group's polygons (see [`focus::groups`]) as operands of their own, given to
/// `compute`, and its `answers` answers put together: groups' boxes are apart, so their
/// answers are too, and together they are the answer. Each group is computed on the grid
/// fitted to it; locations name the whole operands' polygons.
fn grouped(
    operands: &[Operand<'_>],
    groups: &[focus::Group],
    answers: usize,
    compute: impl Fn(&[Operand<'_>]) -> Result<Vec<Output>>,
) -> Result<Vec<Output>> {
    let mut outs: Vec<Output> = (0..answers)
        .map(|_| Output {
            polygons: MultiPolygon {
                coords: Vec::new(),
                ring_offsets: vec![0],
                polygon_offsets: vec![0],
            },
            grid_unit: 0.0,
            degenerate: Vec::new(),
        })
        .collect();
    for group in groups {
        let rings = group.select(operands);
        let parts: Vec<Operand<'_>> = rings
            .iter()
            .zip(operands)
            .map(|(r, o)| Operand {
                rings: r.view(),
                fill: o.fill,
            })
            .collect();
        for (out, part) in outs.iter_mut().zip(compute(&parts)?) {
            let polygons = &mut out.polygons;
            let (points, rings) = (
                polygons.coords.len() as i64,
                polygons.ring_offsets.len() as i64 - 1,
            );
            polygons.coords.extend_from_slice(&part.polygons.coords);
            polygons
                .ring_offsets
                .extend(part.polygons.ring_offsets[1..].iter().map(|&o| o + points));
            polygons.polygon_offsets.extend(
                part.polygons.polygon_offsets[1..]
                    .iter()
                    .map(|&o| o + rings),
            );
            out.grid_unit = out.grid_unit.max(part.grid_unit);
            out.degenerate
                .extend(part.degenerate.iter().map(|&here| group.locate(here)));
        }
    }
    Ok(outs)
}

/// The boxes of the operands' polygons (see [`focus::Extent`]), after the offsets they
/// index by are checked; `None` on a given grid, or when a coordinate is not finite (the
/// ordinary path reports it).
fn extent_of(operands: &[Operand<'_>], options: &Options) -> Result<Option<focus::Extent>> {
    if options.grid_size.is_some() {
        return Ok(None);
    }
    for (k, o) in operands.iter().enumerate() {
        let _ = o.rings.rings(k)?;
    }
    let views: Vec<RingsView<'_>> = operands.iter().map(|o| o.rings).collect();
    Ok(focus::Extent::of(&views))
}

/// The intersection computed on the grid of the box `d` around the operands' common box
/// (see [`focus`]): both operands clipped to `d` first. Degenerate rings are those the
/// whole operands have; a ring that only the cut leaves without area is not reported.
fn focused_intersection(
    ops: &[BoolOp],
    operands: &[Operand<'_>; 2],
    d: &focus::Bounds,
) -> Result<Vec<Output>> {
    // The clip indexes by the offsets: `extent_of`, which `boolean_many` runs first on
    // the same operands whenever it can come here (no grid size), has checked them.
    let cut = operands.map(|o| focus::clip_to(&o.rings, d));
    let focused = [0, 1].map(|k| Operand {
        rings: cut[k].view(),
        fill: operands[k].fill,
    });
    let grid = grid_for(&focused, &Options::default())?;
    let (grid_ops, degenerate, originals) = on_grid(&focused, &grid, &Options::default())?;
    let whole = grid_for(operands, &Options::default())?;
    let mut really = Vec::new();
    for here in degenerate {
        if let (Some(p), Some(r)) = (here.polygon, here.ring) {
            let rings = &operands[here.operand].rings;
            let ring = rings.polygon_offsets[p] as usize + r;
            let (s, e) = (
                rings.ring_offsets[ring] as usize,
                rings.ring_offsets[ring + 1] as usize,
            );
            let alone = RingsView {
                coords: &rings.coords[s..e],
                ring_offsets: &[0, (e - s) as i64],
                polygon_offsets: &[0, 1],
            };
            let (_, d) = to_grid(&alone, here.operand, operands[here.operand].fill, &whole)?;
            if d.is_empty() {
                continue;
            }
        }
        really.push(here);
    }
    overlay_outputs(ops, grid_ops, &grid, &really, &originals)
}

/// The operations asked for on two operands on `grid`, as outputs.
fn overlay_outputs(
    ops: &[BoolOp],
    grid_ops: Vec<GridOperand>,
    grid: &Grid,
    degenerate: &[Location],
    originals: &Originals,
) -> Result<Vec<Output>> {
    let [a, b]: [GridOperand; 2] = grid_ops
        .try_into()
        .map_err(|_| GeomError::Internal("two operands expected".into()))?;
    let results = overlay_grid_many(ops, [a, b])?;
    results
        .iter()
        .map(|polys| {
            Ok(Output {
                polygons: originals.restore(polys, grid)?,
                grid_unit: grid.unit(),
                degenerate: degenerate.to_vec(),
            })
        })
        .collect()
}

/// The union of any number of operands, in one overlay: all operands' polygons are the
/// parts of one operand, so every crossing is computed once from the input edges and a
/// repeated operand changes nothing (`union_all([z, a, z])` is `union_all([z, a])`).
///
/// # Examples
/// ```
/// use geom_kernel::{union_all, Operand, Options, RingsView};
/// const C: [[f64; 2]; 12] = [[0., 0.], [2., 0.], [2., 1.], [0., 1.],
///                            [1., 0.], [3., 0.], [3., 1.], [1., 1.],
///                            [2., 0.], [4., 0.], [4., 1.], [2., 1.]];
/// let op = |i: usize| Operand::new(RingsView { coords: &C[4 * i..4 * i + 4], ring_offsets: &[0, 4], polygon_offsets: &[0, 1] });
/// let out = union_all(&[op(0), op(1), op(2)], &Options::default()).unwrap();
/// assert_eq!(out.polygons.area(), 4.0);
/// assert_eq!(out.polygons.len(), 1);
/// ```
pub fn union_all(operands: &[Operand<'_>], options: &Options) -> Result<Output> {
    let extent = extent_of(operands, options)?;
    if let Some(groups) = extent.as_ref().and_then(focus::Extent::groups) {
        let mut outs = grouped(operands, &groups, 1, |group| {
            Ok(vec![union_all(group, &Options::default())?])
        })?;
        return outs
            .pop()
            .ok_or_else(|| GeomError::Internal("one result expected".into()));
    }
    if let Some(extent) = &extent {
        if let Some(out) = window::union_all_windowed(operands, extent)? {
            return Ok(out);
        }
    }
    let grid = match &extent {
        Some(e) => e.grid(),
        None => grid_for(operands, options)?,
    };
    let (ops, degenerate, originals) = on_grid(operands, &grid, options)?;
    let lost = window::lost_vertices(operands, &ops, &degenerate);
    let coarse = || {
        let polys = union_all_grid(ops)?;
        Ok(Output {
            polygons: originals.restore(&polys, &grid)?,
            grid_unit: grid.unit(),
            degenerate,
        })
    };
    match extent.as_ref().filter(|_| lost) {
        Some(e) => {
            let coarse = || Ok(vec![coarse()?]);
            let inside = |parts: &[Operand<'_>]| Ok(vec![union_all(parts, &Options::default())?]);
            window::detail_windowed(&[BoolOp::Union], operands, e, coarse, inside)?
                .pop()
                .ok_or_else(|| GeomError::Internal("one result expected".into()))
        }
        None => coarse(),
    }
}
