//! Step 4, edge classification: for every segment of the noded arrangement, whether each
//! operand is inside on its left and on its right.
//!
//! One sweep in lexicographic `(x, y)` order (a sweep line turned infinitesimally, so
//! vertical segments need no special case) keeps the segments that span the sweep line
//! ordered from bottom to top. When segments start at a point, the segment just below
//! that point gives the winding numbers of the face they start in; each segment raises
//! them by its own windings for the face above it. Because the arrangement is noded, a
//! point met by the sweep lies strictly above or below every active segment that does
//! not end there, so the active list's order never changes and each segment is placed
//! with one binary search. This classifies every fragment at once, a whole untouched
//! chain included, in `O(n log n)` comparisons and `O(n)` memory.
//!
//! The classes are the bits of [`EdgeClass`]: the step's "outside B / inside B" for a
//! fragment of A is its B bits, and its own A bits say which side A fills.

use crate::error::{GeomError, Result};
use crate::grid::Point;
use crate::predicates::{cross, orient};
use crate::shape::Segment;
use crate::FillRule;
use std::cmp::Ordering;

/// Which operands fill which side of a segment, as a bit mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EdgeClass(pub u8);

impl EdgeClass {
    /// Operand A (subject) fills the left side (above, for the sweep).
    pub const A_LEFT: u8 = 1;
    /// Operand A fills the right side.
    pub const A_RIGHT: u8 = 2;
    /// Operand B (clip) fills the left side.
    pub const B_LEFT: u8 = 4;
    /// Operand B fills the right side.
    pub const B_RIGHT: u8 = 8;

    /// Whether A and B fill the left side.
    pub fn left(self) -> (bool, bool) {
        (self.0 & Self::A_LEFT != 0, self.0 & Self::B_LEFT != 0)
    }

    /// Whether A and B fill the right side.
    pub fn right(self) -> (bool, bool) {
        (self.0 & Self::A_RIGHT != 0, self.0 & Self::B_RIGHT != 0)
    }
}

/// What the sweep learns: winding numbers of both operands on the right ("below") side of
/// every segment, and the vertex ids of its ends (vertices numbered in sweep order), which
/// let assembly link edges without sorting them again.
pub(crate) struct Sweep {
    pub below: Vec<[i32; 2]>,
    pub ends: Vec<[u32; 2]>,
    pub vertices: u32,
}

/// Winding numbers of both operands on the right ("below") side of every segment.
///
/// `segs` must be noded and sorted by `(a, b)`. Events are the start points (in that
/// order) and the few points where segments only end (local maxima in sweep order),
/// found by galloping forward from each segment to where its end would start another:
/// in ring order that is a few places on, so no sort of all ends is needed.
pub(crate) fn windings_below(segs: &[Segment]) -> Result<Sweep> {
    let n = segs.len();
    debug_assert!(segs
        .windows(2)
        .all(|w| (w[0].a, w[0].b) <= (w[1].a, w[1].b)));
    // Segments starting at one point, from bottom to top: for directions in the right
    // half plane, clockwise first. Only runs with a common start need reordering.
    let mut starts: Vec<u32> = (0..n as u32).collect();
    let mut run = 0;
    while run < n {
        let mut end = run + 1;
        while end < n && segs[end].a == segs[run].a {
            end += 1;
        }
        if end - run > 1 {
            starts[run..end].sort_unstable_by(|&i, &j| {
                let (s, t) = (&segs[i as usize], &segs[j as usize]);
                0.cmp(&cross(
                    s.b.x - s.a.x,
                    s.b.y - s.a.y,
                    t.b.x - t.a.x,
                    t.b.y - t.a.y,
                ))
            });
        }
        run = end;
    }
    let mut end_only: Vec<Point> = segs
        .iter()
        .enumerate()
        .filter(|&(i, s)| !starts_somewhere(segs, i, s.b))
        .map(|(_, s)| s.b)
        .collect();
    end_only.sort_unstable();
    end_only.dedup();

    let mut ids = vec![[u32::MAX; 2]; n];
    let mut vertex = 0u32;
    let mut below = vec![[0i32; 2]; n];
    let mut active: Vec<u32> = Vec::new();
    let (mut si, mut ei) = (0usize, 0usize);
    let mut inserting: Vec<u32> = Vec::new();
    loop {
        // The next event point: the smaller of the next start and the next end-only point.
        let p = match (starts.get(si), end_only.get(ei)) {
            (Some(&s), Some(&e)) => segs[s as usize].a.min(e),
            (Some(&s), None) => segs[s as usize].a,
            (None, Some(&e)) => e,
            (None, None) => break,
        };
        if end_only.get(ei) == Some(&p) {
            ei += 1;
        }
        // Segments strictly below p come first in the active list; those through p end
        // there (the arrangement is noded).
        let k = active.partition_point(|&j| {
            let s = &segs[j as usize];
            orient(s.a, s.b, p) == Ordering::Greater
        });
        let mut m = 0;
        while k + m < active.len() {
            let j = active[k + m] as usize;
            if orient(segs[j].a, segs[j].b, p) != Ordering::Equal {
                break;
            }
            if segs[j].b != p {
                return Err(GeomError::Internal(format!(
                    "classification sweep: ({}, {}) lies inside an active segment",
                    p.x, p.y
                )));
            }
            ids[j][1] = vertex;
            m += 1;
        }
        inserting.clear();
        while si < n && segs[starts[si] as usize].a == p {
            ids[starts[si] as usize][0] = vertex;
            inserting.push(starts[si]);
            si += 1;
        }
        let mut w = if k > 0 {
            let j = active[k - 1] as usize;
            [below[j][0] + segs[j].wind[0], below[j][1] + segs[j].wind[1]]
        } else {
            [0, 0]
        };
        for &i in &inserting {
            below[i as usize] = w;
            let s = &segs[i as usize];
            w = [w[0] + s.wind[0], w[1] + s.wind[1]];
        }
        active.splice(k..k + m, inserting.iter().copied());
        vertex += 1;
    }
    if !active.is_empty() || ids.iter().any(|e| e[1] == u32::MAX) {
        return Err(GeomError::Internal(
            "classification sweep: a segment never ended".into(),
        ));
    }
    Ok(Sweep {
        below,
        ends: ids,
        vertices: vertex,
    })
}

/// Whether some segment starts at `p`, the end of segment `i`: galloping forward from `i`
/// (every start at `p > segs[i].a` comes after `i` in `(a, b)` order).
fn starts_somewhere(segs: &[Segment], i: usize, p: Point) -> bool {
    let (mut lo, mut step) = (i + 1, 1);
    // Find a bound `hi` with segs[hi].a >= p, doubling the step.
    let mut hi = lo;
    while hi < segs.len() && segs[hi].a < p {
        lo = hi + 1;
        hi += step;
        step *= 2;
    }
    let hi = hi.min(segs.len());
    let at = lo + segs[lo..hi].partition_point(|s| s.a < p);
    at < segs.len() && segs[at].a == p
}

/// The class of every segment under each operand's fill rule (`None`: winding > 0, the
/// rule of polygon structure once orientations are fixed).
pub(crate) fn classify(
    segs: &[Segment],
    fills: [Option<FillRule>; 2],
) -> Result<(Vec<EdgeClass>, Sweep)> {
    let sweep = windings_below(segs)?;
    let fills = fills.map(|f| f.unwrap_or(FillRule::Positive));
    let classes = segs
        .iter()
        .zip(&sweep.below)
        .map(|(s, w)| {
            let mut bits = 0;
            for k in 0..2 {
                let above = w[k] + s.wind[k];
                if fills[k].is_inside(above) {
                    bits |= [EdgeClass::A_LEFT, EdgeClass::B_LEFT][k];
                }
                if fills[k].is_inside(w[k]) {
                    bits |= [EdgeClass::A_RIGHT, EdgeClass::B_RIGHT][k];
                }
            }
            EdgeClass(bits)
        })
        .collect();
    Ok((classes, sweep))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(p: (i64, i64), q: (i64, i64), op: usize) -> Segment {
        Segment::directed(Point { x: p.0, y: p.1 }, Point { x: q.0, y: q.1 }, op, 0)
    }

    #[test]
    fn nested_squares_have_winding_two_inside() {
        let square = |lo: i64, hi: i64| {
            [(lo, lo), (hi, lo), (hi, hi), (lo, hi)]
                .iter()
                .enumerate()
                .map(|(i, &p)| seg(p, [(hi, lo), (hi, hi), (lo, hi), (lo, lo)][i], 0))
                .collect::<Vec<_>>()
        };
        let mut segs = square(0, 10);
        segs.extend(square(2, 4));
        segs.sort_unstable_by_key(|s| (s.a, s.b));
        let below = windings_below(&segs).unwrap().below;
        for (s, w) in segs.iter().zip(&below) {
            let inner = s.a.x >= 2 && s.b.x <= 4 && s.a.y >= 2 && s.b.y <= 4;
            let horizontal = s.a.y == s.b.y;
            let expect = match (inner, horizontal, s.a.y) {
                (false, true, 0) => 0,
                (false, true, _) => 1,
                (true, true, 2) => 1,
                (true, true, _) => 2,
                // Vertical: "below" is the right (east) side.
                (false, false, _) => i32::from(s.a.x == 0),
                (true, false, _) => 1 + i32::from(s.a.x == 2),
            };
            assert_eq!(w[0], expect, "{s:?}");
        }
    }
}
