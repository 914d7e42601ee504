//! Where two operands' boundaries may meet: both boundaries cut into parameter ranges
//! ("pieces") by recursive halving of the ranges whose boxes meet a box of the other
//! operand, and the side of the other operand each clear piece lies on.
//!
//! A piece's box holds its part of the curve and every chord between points of that part
//! (a Bézier's control points after de Casteljau's split hold its convex hull; an arc's
//! tight box holds the arc and so its hull; a line's box holds it). Halving shrinks boxes:
//! a child's box lies in its parent's. So a piece that is *clear* (its box meets no box of
//! the other operand at the level where it was tested) stays clear against every later,
//! smaller piece of the other operand, and the final pieces of the other operand, chained
//! by their chords, form a closed polygon (the *cover polygon*) none of whose chords
//! meets the clear piece's box. The clear piece, its flattening and the curve it stands
//! for are then all on one side of the other operand's exact boundary and of any
//! flattening of it whose chords stay in the pieces' boxes; which side is the winding
//! number of one of its points about the cover polygon.
//!
//! That winding number needs comparisons only: the point lies outside every chord's box,
//! so a chord whose `y` range holds the point's `y` lies wholly to its left or wholly to
//! its right, and a ray to `+x` crosses exactly the chords wholly to its right.

use super::arc::EllipseArc;
use super::chord::{chord_error, last_piece, piece, Scratch};
use super::{Curve, Region};
use crate::FillRule;

/// Halving stops after this many levels (pieces `2^-40` of a curve's parameter range).
const MAX_LEVELS: u32 = 40;

/// Halving stops when the pieces being tested number more than this plus eight per
/// curve: boundaries that run together (an operand against itself, shared edges) meet at
/// every level, and their pieces are then flattened finely as they are.
const PIECE_BUDGET: usize = 1 << 14;

/// Boxes are grown by this share of their largest coordinate, so that rounding in the
/// evaluation of the points a box is built from cannot put a point of the curve outside it.
const MARGIN: f64 = 1.0 / (1u64 << 40) as f64;

/// A parameter range `[t0, t1]` of one curve, a box holding that part of it and its
/// chords, and its first point (`curve` at `t0`, as the flattening evaluates it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    pub curve: usize,
    pub t0: f64,
    pub t1: f64,
    pub bounds: Region,
    pub start: [f64; 2],
    /// Whether its chord is within the tolerance of it (halving it gains nothing).
    pub flat: bool,
}

/// The part `[t0, t1]` of an arc, as an arc of its own (its ends the points the whole
/// arc gives at `t0` and `t1`).
pub(crate) fn sub_arc(arc: &EllipseArc, t0: f64, t1: f64) -> EllipseArc {
    EllipseArc {
        start_angle: arc.start_angle + arc.sweep * t0,
        sweep: arc.sweep * (t1 - t0),
        start_point: arc.point(t0),
        end_point: arc.point(t1),
        ..*arc
    }
}

fn grown(b: Region) -> Region {
    let largest = [b.xmin, b.ymin, b.xmax, b.ymax]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let m = largest * MARGIN;
    Region {
        xmin: b.xmin - m,
        ymin: b.ymin - m,
        xmax: b.xmax + m,
        ymax: b.ymax + m,
    }
}

impl Piece {
    /// The piece `[t0, t1]` of `curves[curve]`.
    pub(crate) fn of(
        curves: &[Curve<'_>],
        curve: usize,
        t0: f64,
        t1: f64,
        tolerance: f64,
        scratch: &mut Scratch,
    ) -> Piece {
        let (bounds, start, flat) = match &curves[curve] {
            Curve::Bezier(points) => {
                piece(points, t0, t1, scratch);
                let q = last_piece(scratch);
                // lines are never "flat": they are halved for their boxes' sake (a long
                // diagonal edge's box covers much that its pieces' boxes do not)
                let flat = points.len() > 2 && chord_error(q) <= tolerance;
                (Region::of_points(q), q[0], flat)
            }
            Curve::Arc(arc) => {
                let part = sub_arc(arc, t0, t1);
                let radius = arc.rx.max(arc.ry);
                let half = (part.sweep.abs() / 2.0).min(std::f64::consts::FRAC_PI_2);
                let flat = radius * (1.0 - half.cos()) <= tolerance;
                (part.bounds(), part.start_point, flat)
            }
        };
        Piece {
            curve,
            t0,
            t1,
            bounds: grown(bounds),
            start,
            flat,
        }
    }
}

/// One operand's final pieces, sorted by curve and parameter (so ring after ring, in
/// order along each ring), and for each whether its box meets the other operand's.
#[derive(Debug, Default)]
pub(crate) struct Cover {
    pub pieces: Vec<Piece>,
    pub near: Vec<bool>,
}

/// The larger side of a box.
fn extent(b: &Region) -> f64 {
    (b.xmax - b.xmin).max(b.ymax - b.ymin)
}

/// For each piece of `a`, and of `b`, the largest [`extent`] of the other's pieces its
/// box meets (closed boxes), or `None` when it meets none: a sweep over the boxes' `xmin`.
fn meetings(a: &[Piece], b: &[Piece], gap: f64) -> [Vec<Option<f64>>; 2] {
    let mut near = [vec![None; a.len()], vec![None; b.len()]];
    let sets = [a, b];
    let mut order: Vec<(f64, u8, u32)> = Vec::with_capacity(a.len() + b.len());
    for (k, set) in sets.iter().enumerate() {
        order.extend(
            set.iter()
                .enumerate()
                .map(|(i, p)| (p.bounds.xmin, k as u8, i as u32)),
        );
    }
    order.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut open: [Vec<u32>; 2] = [Vec::new(), Vec::new()];
    let grow = |slot: &mut Option<f64>, size: f64| {
        *slot = Some(slot.map_or(size, |s: f64| s.max(size)));
    };
    for (xmin, k, i) in order {
        let (k, i) = (k as usize, i as usize);
        let other = 1 - k;
        let here = sets[k][i].bounds;
        open[other].retain(|&j| sets[other][j as usize].bounds.xmax + gap >= xmin);
        for &j in &open[other] {
            let there = sets[other][j as usize].bounds;
            if here.ymin <= there.ymax + gap && there.ymin <= here.ymax + gap {
                grow(&mut near[k][i], extent(&there));
                grow(&mut near[other][j as usize], extent(&here));
            }
        }
        open[k].push(i as u32);
    }
    near
}

/// Both operands' boundaries cut into pieces, halving the pieces whose boxes meet the
/// other operand's until they are flat within `tolerance`, the levels or the piece
/// budget run out, or they no longer meet (see the module docs). Boxes count as meeting
/// when they are at most `gap` apart (in `x` and in `y`).
pub(crate) fn subdivide(curves: [&[Curve<'_>]; 2], tolerance: f64, gap: f64) -> [Cover; 2] {
    let mut scratch = Scratch::default();
    let mut active: [Vec<Piece>; 2] = [0, 1].map(|k| {
        (0..curves[k].len())
            .map(|c| Piece::of(curves[k], c, 0.0, 1.0, tolerance, &mut scratch))
            .collect()
    });
    let budget = PIECE_BUDGET + 8 * (curves[0].len() + curves[1].len());
    let mut covers = [Cover::default(), Cover::default()];
    for level in 0..=MAX_LEVELS {
        let near = meetings(&active[0], &active[1], gap);
        let last = level == MAX_LEVELS || active[0].len() + active[1].len() > budget;
        let mut halved = false;
        let mut next: [Vec<Piece>; 2] = [Vec::new(), Vec::new()];
        for k in 0..2 {
            for (p, &met) in active[k].iter().zip(&near[k]) {
                let mid = 0.5 * (p.t0 + p.t1);
                let Some(reach) = met else {
                    covers[k].pieces.push(*p);
                    covers[k].near.push(false);
                    continue;
                };
                // a line is halved only while it is larger than what it meets: past that,
                // halving it separates nothing and only multiplies its pieces
                let line = curves[k][p.curve].is_line();
                if last
                    || p.flat
                    || (line && extent(&p.bounds) <= reach)
                    || !(p.t0 < mid && mid < p.t1)
                {
                    // kept for the other operand's tests, not halved
                    next[k].push(*p);
                } else {
                    halved = true;
                    next[k].push(Piece::of(
                        curves[k],
                        p.curve,
                        p.t0,
                        mid,
                        tolerance,
                        &mut scratch,
                    ));
                    next[k].push(Piece::of(
                        curves[k],
                        p.curve,
                        mid,
                        p.t1,
                        tolerance,
                        &mut scratch,
                    ));
                }
            }
        }
        active = next;
        if !halved {
            break;
        }
    }
    // what is still active met the other operand at the last test (or was not re-tested
    // after the last halving, which only makes it near when it may be clear)
    for k in 0..2 {
        covers[k]
            .near
            .extend(std::iter::repeat_n(true, active[k].len()));
        covers[k].pieces.append(&mut active[k]);
        let cover = &mut covers[k];
        let mut order: Vec<usize> = (0..cover.pieces.len()).collect();
        order.sort_by(|&i, &j| {
            let (p, q) = (&cover.pieces[i], &cover.pieces[j]);
            p.curve.cmp(&q.curve).then(p.t0.total_cmp(&q.t0))
        });
        cover.pieces = order.iter().map(|&i| cover.pieces[i]).collect();
        cover.near = order.iter().map(|&i| cover.near[i]).collect();
    }
    covers
}

/// Whether `point` is inside the region the cover polygon of `cover` fills under `fill`,
/// for a point outside every piece's box (see the module docs); `ring_offsets` groups the
/// curves, and so the pieces, into rings.
pub(crate) fn inside(cover: &Cover, ring_offsets: &[i64], fill: FillRule, point: [f64; 2]) -> bool {
    let [px, py] = point;
    let mut winding = 0i32;
    let mut first = 0usize;
    for w in ring_offsets.windows(2) {
        let end_curve = w[1] as usize;
        let mut last = first;
        while last < cover.pieces.len() && cover.pieces[last].curve < end_curve {
            last += 1;
        }
        let ring = &cover.pieces[first..last];
        for (i, p) in ring.iter().enumerate() {
            let q = ring[(i + 1) % ring.len()].start;
            let s = p.start;
            if (s[1] <= py) != (q[1] <= py) && s[0] > px {
                winding += if q[1] > s[1] { 1 } else { -1 };
            }
        }
        first = last;
    }
    fill.is_inside(winding)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn disc(center: [f64; 2], r: f64) -> [Curve<'static>; 2] {
        [
            Curve::Arc(EllipseArc::circle(center, r, 0.0, PI)),
            Curve::Arc(EllipseArc::circle(center, r, PI, PI)),
        ]
    }

    #[test]
    fn pieces_near_the_crossings_are_small_and_the_rest_clear() {
        let (a, b) = (disc([0.0, 0.0], 1.0), disc([1.0, 0.0], 1.0));
        let [ca, cb] = subdivide([&a, &b], 1e-6, 0.0);
        for cover in [&ca, &cb] {
            assert!(cover
                .pieces
                .windows(2)
                .all(|w| (w[0].curve, w[0].t1) == (w[1].curve, w[1].t0)
                    || w[0].curve + 1 == w[1].curve));
            let near: f64 = cover
                .pieces
                .iter()
                .zip(&cover.near)
                .filter(|(_, &n)| n)
                .map(|(p, _)| p.t1 - p.t0)
                .sum();
            // two crossings, each within a small share of a half circle
            assert!(near < 0.05, "{near}");
        }
        // each clear piece's side, from its first point, is the exact one
        let mut sides = [0, 0];
        for (cover, other, centre) in [(&ca, &cb, 1.0), (&cb, &ca, 0.0)] {
            for (p, _) in cover.pieces.iter().zip(&cover.near).filter(|(_, &n)| !n) {
                let [x, y] = p.start;
                let exact = (x - centre).hypot(y) < 1.0;
                assert_eq!(inside(other, &[0, 2], FillRule::NonZero, p.start), exact);
                sides[usize::from(exact)] += 1;
            }
        }
        assert!(sides[0] > 0 && sides[1] > 0, "{sides:?}");
    }

    #[test]
    fn a_line_is_not_halved_past_what_it_meets() {
        // a long line through a flat-enough piece of an arch: the line's pieces beside the
        // crossing stop at the arch piece's size instead of doubling for 40 levels
        let arch = [[0.0, 0.0], [5.0, 5.0], [10.0, 0.0]];
        let back = [[10.0, 0.0], [0.0, 0.0]];
        let a = [Curve::Bezier(&arch), Curve::Bezier(&back)];
        let (p, q, r) = ([5.0, -50.0], [5.0, 50.0], [-50.0, 50.0]);
        let (l0, l1, l2) = ([p, q], [q, r], [r, p]);
        let b = [Curve::Bezier(&l0), Curve::Bezier(&l1), Curve::Bezier(&l2)];
        let [ca, cb] = subdivide([&a, &b], 1e-4, 0.0);
        assert!(
            ca.pieces.len() + cb.pieces.len() < 400,
            "{}",
            cb.pieces.len()
        );
    }

    #[test]
    fn an_operand_against_itself_stops_at_the_budget() {
        let a = disc([0.0, 0.0], 1.0);
        let [ca, _] = subdivide([&a, &a], 1e-12, 0.0);
        assert!(ca.near.iter().all(|&n| n));
        assert!(ca.pieces.len() <= 2 * (PIECE_BUDGET + 32));
    }
}
