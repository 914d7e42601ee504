//! The two operands of one boolean flattened together, each finely only where the
//! answer's boundary can run.
//!
//! Both boundaries are cut into pieces ([`cover`](super::cover)): near the other
//! operand's boundary pieces are small, elsewhere they are *clear* and lie wholly inside
//! or wholly outside the other operand. A clear piece on the side the operation drops
//! (inside the other operand for a union, outside for an intersection; for a difference
//! the subject's pieces inside the clip and the clip's outside the subject) is drawn as
//! its chord: replacing it by its chord changes its operand only inside the piece's box,
//! where the answer does not depend on that operand (the box is wholly inside, or wholly
//! outside, the other operand, exactly and as flattened). Every other piece is flattened
//! to the tolerance. So the answer, its area error and the distance of its boundary to the
//! exact one are bounded as when everything is flattened finely, with the lengths of the
//! fine parts alone in the area bound.
//!
//! A piece's side is "kept" when the operation's answer differs on its two sides with the
//! other operand's side fixed: `keeps(true, x) != keeps(false, x)`.

use super::balance::{balance_ring, RingVertices};
use super::chord::{last_piece, piece, refine_span, Scratch};
use super::cover::{inside, sub_arc, subdivide, Cover, Piece};
use super::{
    check_curves, check_tolerance, cuts, flatten_with, guess, too_many, Chords, Curve, CurvePaths,
    Flattening, Region, MAX_CHORDS,
};
use crate::error::{GeomError, Location, Result};
use crate::{BoolOp, FillRule};

/// One operand of a boolean on curved paths.
#[derive(Debug, Clone, Copy)]
pub struct PairOperand<'a> {
    /// Its boundary: curves in closed rings (a polygon's edges as two-point Béziers).
    pub paths: CurvePaths<'a>,
    /// How its rings fill the plane.
    pub fill: FillRule,
    /// Whether its flattening is wanted; a polygonal operand is only read for the other
    /// operand's decisions.
    pub flatten: bool,
}

/// The error located in operand `k` (the checks locate in operand 0).
fn in_operand(error: GeomError, k: usize) -> GeomError {
    match error {
        GeomError::InvalidInput {
            kind,
            mut location,
            reason,
        } => {
            location.operand = k;
            GeomError::InvalidInput {
                kind,
                location,
                reason,
            }
        }
        other => other,
    }
}

/// Whether the answer of `op` changes across operand `k`'s boundary where the other
/// operand's side is `inside_other`.
fn kept(op: BoolOp, k: usize, inside_other: bool) -> bool {
    if k == 0 {
        op.keeps(true, inside_other) != op.keeps(false, inside_other)
    } else {
        op.keeps(inside_other, true) != op.keeps(inside_other, false)
    }
}

/// The box of some pieces (of none: an empty box, which meets nothing).
fn box_of(cover: &Cover, range: std::ops::Range<usize>) -> Region {
    let empty = Region::of_points(&[]);
    cover.pieces[range]
        .iter()
        .fold(empty, |b, p| b.union(&p.bounds))
}

/// The cut starts and length bound of the part `[lo, hi]` of a curve flattened to
/// `tolerance` (the whole curve as [`flatten`] cuts it).
fn span_cuts(
    curve: &Curve<'_>,
    span: [f64; 2],
    tolerance: f64,
    budget: usize,
    scratch: &mut Scratch,
) -> Result<(Vec<f64>, f64)> {
    let [lo, hi] = span;
    if lo == 0.0 && hi == 1.0 {
        return cuts(curve, tolerance, false, budget, scratch);
    }
    match *curve {
        Curve::Bezier(points) if points.len() <= 2 => Ok((vec![lo], 0.0)),
        Curve::Bezier(points) => {
            // the first guess on the part as a Bézier of its own, read back on the curve
            piece(points, lo, hi, scratch);
            let part: Vec<[f64; 2]> = last_piece(scratch).to_vec();
            let mut guesses = Vec::new();
            match part.len() {
                3 => guess::quadratic(&part, tolerance, &mut guesses),
                4 => guess::cubic(&part, tolerance, &mut guesses, scratch),
                _ => {}
            }
            for g in guesses.iter_mut() {
                *g = lo + *g * (hi - lo);
            }
            let refined = refine_span(points, &mut guesses, span, tolerance, budget, scratch)
                .ok_or_else(|| too_many(tolerance))?;
            Ok((refined.starts, refined.length_bound))
        }
        Curve::Arc(arc) => {
            let part = sub_arc(&arc, lo, hi);
            let steps = part
                .steps(tolerance)
                .filter(|&n| n <= budget)
                .ok_or_else(|| too_many(tolerance))?;
            let step = (hi - lo) / steps as f64;
            Ok((
                (0..steps).map(|i| lo + i as f64 * step).collect(),
                part.length_bound(),
            ))
        }
    }
}

/// One ring's chords: per vertex its point, curve and parameter, and whether the chord
/// starting there is coarse.
#[derive(Debug, Default)]
struct RingChords {
    coords: Vec<[f64; 2]>,
    curve: Vec<i64>,
    parameter: Vec<f64>,
    coarse_chord: Vec<bool>,
    coarse: usize,
    unsplit: usize,
    length_bound: f64,
}

impl RingChords {
    /// Whether the ring encloses nothing: fewer than three vertices or a zero shoelace
    /// area (coarse chords of a small ring may leave such a ring, which the kernel would
    /// report as a degenerate input).
    fn is_degenerate(&self) -> bool {
        let n = self.coords.len();
        if n < 3 {
            return true;
        }
        let twice: f64 = (0..n)
            .map(|i| {
                let (p, q) = (self.coords[i], self.coords[(i + 1) % n]);
                p[0] * q[1] - q[0] * p[1]
            })
            .sum();
        twice == 0.0
    }
}

/// The chords of the pieces of one ring (sorted, every curve of the ring covered), the
/// pieces marked `fine` flattened to the tolerance and the others drawn as their chord.
fn ring_chords(
    curves: &[Curve<'_>],
    pieces: &[Piece],
    fine: &[bool],
    tolerance: f64,
    budget: usize,
    scratch: &mut Scratch,
) -> Result<RingChords> {
    let mut out = RingChords::default();
    let mut evaluation = Vec::new();
    let mut i = 0;
    while i < pieces.len() {
        let c = pieces[i].curve;
        let mut j = i;
        while j < pieces.len() && pieces[j].curve == c {
            j += 1;
        }
        let curve = &curves[c];
        let mut starts: Vec<f64> = Vec::new();
        let first_chord = out.coarse_chord.len();
        if curve.is_line() {
            starts.push(0.0);
            out.coarse_chord.push(false);
        } else if j == i + 1 && !fine[i] {
            out.unsplit += 1;
            out.coarse += 1;
            starts.push(0.0);
            out.coarse_chord.push(true);
        } else {
            let mut s = i;
            while s < j {
                if !fine[s] {
                    starts.push(pieces[s].t0);
                    out.coarse_chord.push(true);
                    out.coarse += 1;
                    s += 1;
                    continue;
                }
                let mut e = s;
                while e < j && fine[e] {
                    e += 1;
                }
                let span = [pieces[s].t0, pieces[e - 1].t1];
                let left = budget.saturating_sub(out.coords.len() + starts.len());
                let (cut, length) = span_cuts(curve, span, tolerance, left, scratch)?;
                starts.extend_from_slice(&cut);
                out.coarse_chord.resize(first_chord + starts.len(), false);
                out.length_bound += length;
                s = e;
            }
        }
        if out.coords.len() + starts.len() > budget {
            return Err(too_many(tolerance));
        }
        curve.push_points(&starts, &mut evaluation, &mut out.coords);
        out.curve
            .extend(std::iter::repeat_n(c as i64, starts.len()));
        out.parameter.extend_from_slice(&starts);
        i = j;
    }
    Ok(out)
}

/// Operand `k`'s flattening from its cover: fine parts to the tolerance, dropped clear
/// pieces as their chords, rings that cannot bound the answer left out.
fn flatten_one(
    op: BoolOp,
    k: usize,
    operands: [&PairOperand<'_>; 2],
    covers: &[Cover; 2],
    precision: Precision,
) -> Result<Flattening> {
    let tolerance = precision.cut;
    let (me, other) = (operands[k], operands[1 - k]);
    let (cover, other_cover) = (&covers[k], &covers[1 - k]);
    let curves = me.paths.curves;
    let mut out = Flattening {
        ring_offsets: vec![0],
        ..Flattening::default()
    };
    let mut scratch = Scratch::default();
    let mut first = 0usize;
    for w in me.paths.ring_offsets.windows(2) {
        let (c0, c1) = (w[0] as usize, w[1] as usize);
        let mut last = first;
        while last < cover.pieces.len() && cover.pieces[last].curve < c1 {
            last += 1;
        }
        let ring = first..last;
        first = last;
        let curved = curves[c0..c1].iter().filter(|c| !c.is_line()).count();
        out.curves += curved;
        if ring.is_empty() {
            continue;
        }
        // fine or not, per piece: near ones are fine; a run of clear ones shares one side
        let pieces = &cover.pieces[ring.clone()];
        let near = &cover.near[ring.clone()];
        let mut fine = vec![true; pieces.len()];
        let mut side: Option<bool> = None;
        for (i, p) in pieces.iter().enumerate() {
            if near[i] {
                side = None;
                continue;
            }
            let inside_other = *side.get_or_insert_with(|| {
                inside(other_cover, other.paths.ring_offsets, other.fill, p.start)
            });
            fine[i] = kept(op, k, inside_other);
        }
        if fine.iter().all(|f| !f) {
            // a ring on the dropped side whose box meets no piece of the other operand
            // holds none of it: the ring changes its operand only where the answer does
            // not depend on it, so it is left out
            let ring_box = box_of(cover, ring.clone()).padded(precision.gap);
            if !other_cover
                .pieces
                .iter()
                .any(|p| p.bounds.intersects(&ring_box))
            {
                out.unsplit += curved;
                continue;
            }
        }
        let budget = MAX_CHORDS - out.chords;
        let mut chords = ring_chords(curves, pieces, &fine, tolerance, budget, &mut scratch)?;
        if chords.coarse > 0 && chords.is_degenerate() {
            fine.fill(true);
            chords = ring_chords(curves, pieces, &fine, tolerance, budget, &mut scratch)?;
        }
        if let Some(largest_move) = precision.balance {
            let ring_vertices = RingVertices {
                coords: &mut chords.coords,
                curve: &chords.curve,
                parameter: &chords.parameter,
                coarse: &chords.coarse_chord,
            };
            balance_ring(curves, ring_vertices, largest_move, &mut scratch);
        }
        out.chords += chords.coords.len();
        out.coarse += chords.coarse;
        out.unsplit += chords.unsplit;
        out.length_bound += chords.length_bound;
        out.coords.extend_from_slice(&chords.coords);
        out.curve.extend_from_slice(&chords.curve);
        out.parameter.extend_from_slice(&chords.parameter);
        out.ring_offsets.push(out.coords.len() as i64);
    }
    Ok(out)
}

/// Both operands of `op` flattened to `tolerance`, each finely only where the answer's
/// boundary can run (see the module docs); an operand with `flatten: false` gets an empty
/// flattening. In each, `coarse` counts the pieces drawn as one chord, `unsplit` the curves
/// drawn as one chord or left out with their ring because they lie on the side the answer
/// drops, and `length_bound` bounds the length of the finely flattened parts only (the
/// parts whose chords can move the answer). Xor keeps every piece: both are flattened
/// whole, as [`flatten`] does.
///
/// Errors: as [`flatten`] (a polygonal operand's curves are checked for their layout only).
///
/// # Examples
/// ```
/// use geom_kernel::flatten::{flatten, flatten_pair, Curve, CurvePaths, EllipseArc, PairOperand};
/// use geom_kernel::{BoolOp, FillRule};
/// use std::f64::consts::PI;
/// let disc = |x: f64| [
///     Curve::Arc(EllipseArc::circle([x, 0.0], 1.0, 0.0, PI)),
///     Curve::Arc(EllipseArc::circle([x, 0.0], 1.0, PI, PI)),
/// ];
/// let (a, b) = (disc(0.0), disc(1.0));
/// let operand = |curves| PairOperand {
///     paths: CurvePaths { curves, ring_offsets: &[0, 2] },
///     fill: FillRule::NonZero,
///     flatten: true,
/// };
/// let [fa, fb] = flatten_pair(BoolOp::Intersection, [&operand(&a), &operand(&b)], 1e-6).unwrap();
/// let whole = flatten(&operand(&a).paths, 1e-6, None).unwrap();
/// // a third of each circle bounds the lens: the rest is a few coarse chords
/// assert!(fa.chords < whole.chords / 2 && fb.chords < whole.chords / 2);
/// assert!(fa.coarse > 0 && fa.length_bound < 2.2);
/// ```
pub fn flatten_pair(
    op: BoolOp,
    operands: [&PairOperand<'_>; 2],
    tolerance: f64,
) -> Result<[Flattening; 2]> {
    flatten_pair_with(op, operands, tolerance, Chords::OnCurve)
}

/// What a tolerance asks of a pair's flattening.
#[derive(Debug, Clone, Copy)]
struct Precision {
    /// The tolerance the cuts are made to.
    cut: f64,
    /// The largest move of a vertex off its curve (balanced chords), or `None`.
    balance: Option<f64>,
    /// How far apart two pieces' boxes must be to count as clear of each other.
    gap: f64,
}

/// [`flatten_pair`] with its vertices placed as `chords` says (see [`Chords`]). With
/// [`Chords::Balanced`] the cuts are made to [`CUT_SHARE`](super::CUT_SHARE) of the
/// tolerance and the fine chords' vertices moved off the curve by at most the rest (the
/// coarse chords' ends stay on it); pieces count as clear of each other only when their
/// boxes are more than `2 tolerance` apart, so that no flattening within the tolerance of
/// its curve (whose pieces lie in their boxes) reaches the other operand's clear pieces.
///
/// # Examples
/// ```
/// use geom_kernel::flatten::{flatten_pair_with, Chords, Curve, CurvePaths, EllipseArc, PairOperand};
/// use geom_kernel::{BoolOp, FillRule};
/// use std::f64::consts::PI;
/// let disc = |x: f64| [Curve::Arc(EllipseArc::circle([x, 0.0], 1.0, 0.0, 2.0 * PI))];
/// let (a, b) = (disc(0.0), disc(1.0));
/// let operand = |curves| PairOperand {
///     paths: CurvePaths { curves, ring_offsets: &[0, 1] },
///     fill: FillRule::NonZero,
///     flatten: true,
/// };
/// let pair = [&operand(&a), &operand(&b)];
/// let [fa, _] = flatten_pair_with(BoolOp::Intersection, pair, 1e-6, Chords::Balanced).unwrap();
/// // the fine vertices lie off the circle, by at most 2/5 of the tolerance
/// let off = |p: &[f64; 2]| (p[0].hypot(p[1]) - 1.0).abs();
/// assert!(fa.coords.iter().any(|p| off(p) > 1e-7));
/// assert!(fa.coords.iter().all(|p| off(p) <= 0.4e-6 * (1.0 + 1e-9)));
/// ```
pub fn flatten_pair_with(
    op: BoolOp,
    operands: [&PairOperand<'_>; 2],
    tolerance: f64,
    chords: Chords,
) -> Result<[Flattening; 2]> {
    check_tolerance(tolerance)?;
    let precision = Precision {
        cut: chords.cut_tolerance(tolerance),
        balance: (chords == Chords::Balanced).then(|| chords.largest_move(tolerance)),
        gap: if chords == Chords::Balanced {
            2.0 * tolerance
        } else {
            0.0
        },
    };
    for (k, operand) in operands.iter().enumerate() {
        if operand.flatten {
            check_curves(&operand.paths, precision.cut).map_err(|e| in_operand(e, k))?;
        } else {
            crate::layout::check_offsets(
                operand.paths.ring_offsets,
                operand.paths.curves.len(),
                "ring_offsets",
                "curves",
                Location::operand(k),
            )?;
        }
    }
    if op == BoolOp::Xor {
        return Ok([0, 1].map(|k| {
            if operands[k].flatten {
                flatten_with(&operands[k].paths, tolerance, None, chords)
            } else {
                Ok(Flattening::default())
            }
        }))
        .and_then(|[a, b]| Ok([a?, b?]));
    }
    let covers = subdivide(
        [operands[0].paths.curves, operands[1].paths.curves],
        precision.cut,
        precision.gap,
    );
    let mut out = [Flattening::default(), Flattening::default()];
    for k in 0..2 {
        if operands[k].flatten {
            out[k] = flatten_one(op, k, operands, &covers, precision)?;
        }
    }
    Ok(out)
}
