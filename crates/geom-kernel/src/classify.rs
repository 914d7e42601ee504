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

use crate::arrangement::{Arrangement, Piece};
use crate::error::{GeomError, Result};
use crate::grid::Point;
use crate::predicates::{cross, orient};
use crate::search::gallop;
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

/// Winding numbers of both operands on the right ("below") side of every piece.
///
/// The pieces must be noded and in sweep order ([`Arrangement::sweep_order`]: pieces with
/// a common start already from bottom to top). Events are the start points (in that
/// order) and the few points where pieces only end (local maxima in sweep order). Each
/// piece's end event is found by galloping forward from it to where its end would start
/// another (in ring order a few places on), so no sort of all ends is needed; at an event
/// where some piece ends — most of them, a ring going on through the point — the pieces
/// ending there are found around that piece's place in the active list, without a
/// search. An active piece is compared with an event point through its edge spanning the
/// point's place in sweep order, kept in a cursor that only moves forward, since events
/// come in sweep order: a piece of many edges costs one comparison per event it is
/// compared with, plus one step per edge over the whole sweep.
pub(crate) fn windings_below(arr: &Arrangement) -> Result<Sweep> {
    let (pts, segs) = (&arr.pts, &arr.pieces);
    let n = segs.len();
    let first = |q: &Piece| pts[q.start as usize];
    debug_assert!(segs.windows(2).all(|w| {
        let (s, t) = (&w[0], &w[1]);
        let (sa, sb, tb) = (
            first(s),
            pts[s.start as usize + 1],
            pts[t.start as usize + 1],
        );
        sa < first(t)
            || (sa == first(t) && cross(sb.x - sa.x, sb.y - sa.y, tb.x - sa.x, tb.y - sa.y) >= 0)
    }));
    // The first points side by side: the searches below read them, not the points the
    // pieces index (which lie in chain order, all over the buffer).
    let firsts: Vec<Point> = segs.iter().map(first).collect();
    // Per piece, the event where it ends: the first piece starting at its last point
    // (galloping forward: in ring order that is a few places on), or `n` plus the place of
    // that point among the points where pieces only end.
    let mut end_event = vec![0u32; n];
    let mut end_only_at: Vec<(Point, u32)> = Vec::new();
    for (i, s) in segs.iter().enumerate() {
        let p = arr.last(s);
        let at = i + 1 + gallop(&firsts[i + 1..], |&f| f < p);
        if at < n && firsts[at] == p {
            end_event[i] = at as u32;
        } else {
            end_only_at.push((p, i as u32));
        }
    }
    end_only_at.sort_unstable();
    let mut end_only: Vec<Point> = Vec::new();
    for &(p, i) in &end_only_at {
        if end_only.last() != Some(&p) {
            end_only.push(p);
        }
        end_event[i as usize] = (n + end_only.len() - 1) as u32;
    }
    // Per event, one piece ending there, if any.
    let mut one_ending = vec![u32::MAX; n + end_only.len()];
    for (i, &e) in end_event.iter().enumerate() {
        one_ending[e as usize] = i as u32;
    }

    let mut ids = vec![[u32::MAX; 2]; n];
    let mut vertex = 0u32;
    let mut below = vec![[0i32; 2]; n];
    // Per piece, the index in `pts` of the first point of its edge at the sweep line.
    let mut cursor: Vec<u32> = segs.iter().map(|q| q.start).collect();
    let mut side = |j: u32, p: Point| -> Ordering {
        let q = &segs[j as usize];
        let c = &mut cursor[j as usize];
        while *c + 2 < q.end && pts[*c as usize + 1] < p {
            *c += 1;
        }
        orient(pts[*c as usize], pts[*c as usize + 1], p)
    };
    let inside = |p: Point| {
        GeomError::Internal(format!(
            "classification sweep: ({}, {}) lies inside an active piece",
            p.x, p.y
        ))
    };
    let mut active: Vec<u32> = Vec::new();
    // Per active piece, its index in `active`.
    let mut pos = vec![0u32; n];
    let (mut si, mut ei) = (0usize, 0usize);
    let mut inserting: Vec<u32> = Vec::new();
    loop {
        // The next event point: the smaller of the next start and the next end-only point.
        let (p, event) = match (firsts.get(si), end_only.get(ei)) {
            (Some(&s), Some(&e)) if e < s => (e, n + ei),
            (Some(&s), _) => (s, si),
            (None, Some(&e)) => (e, n + ei),
            (None, None) => break,
        };
        if event >= n {
            ei += 1;
        }
        // The pieces through p end there (the arrangement is noded) and lie together in
        // the active list, the pieces strictly below p before them. Where some piece
        // ends (most events: a ring goes on through p), they are found around its place,
        // and only their two neighbours are compared with p, to check they pass it;
        // where pieces only start, by binary search.
        let (k, m) = match one_ending[event] {
            u32::MAX => {
                let k = active.partition_point(|&j| side(j, p) == Ordering::Greater);
                if k < active.len() && side(active[k], p) == Ordering::Equal {
                    return Err(inside(p));
                }
                (k, 0)
            }
            j => {
                let at = pos[j as usize] as usize;
                let mut k = at;
                while k > 0 && end_event[active[k - 1] as usize] as usize == event {
                    k -= 1;
                }
                let mut e = at + 1;
                while e < active.len() && end_event[active[e] as usize] as usize == event {
                    e += 1;
                }
                if (k > 0 && side(active[k - 1], p) != Ordering::Greater)
                    || (e < active.len() && side(active[e], p) != Ordering::Less)
                {
                    return Err(inside(p));
                }
                (k, e - k)
            }
        };
        for &j in &active[k..k + m] {
            ids[j as usize][1] = vertex;
        }
        inserting.clear();
        while si < n && firsts[si] == p {
            ids[si][0] = vertex;
            inserting.push(si as u32);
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
        // The places after the new pieces move only where more or fewer pieces start
        // than end.
        let moved = if inserting.len() == m {
            k + m
        } else {
            active.len()
        };
        for (t, &j) in active.iter().enumerate().take(moved).skip(k) {
            pos[j as usize] = t as u32;
        }
        vertex += 1;
    }
    if !active.is_empty() || ids.iter().any(|e| e[1] == u32::MAX) {
        return Err(GeomError::Internal(
            "classification sweep: a piece never ended".into(),
        ));
    }
    Ok(Sweep {
        below,
        ends: ids,
        vertices: vertex,
    })
}

/// The class of every piece under each operand's fill rule (`None`: winding > 0, the
/// rule of polygon structure once orientations are fixed).
pub(crate) fn classify(
    arr: &Arrangement,
    fills: [Option<FillRule>; 2],
) -> Result<(Vec<EdgeClass>, Sweep)> {
    let sweep = windings_below(arr)?;
    let fills = fills.map(|f| f.unwrap_or(FillRule::Positive));
    let classes = arr
        .pieces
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
    use crate::arrangement::Segment;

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
        let arr = Arrangement::from_segments(&segs);
        let below = windings_below(&arr).unwrap().below;
        assert_eq!(arr.pieces.len(), segs.len());
        for (q, w) in arr.pieces.iter().zip(&below) {
            let (a, b) = (arr.first(q), arr.last(q));
            let inner = a.x >= 2 && b.x <= 4 && a.y >= 2 && b.y <= 4;
            let horizontal = a.y == b.y;
            let expect = match (inner, horizontal, a.y) {
                (false, true, 0) => 0,
                (false, true, _) => 1,
                (true, true, 2) => 1,
                (true, true, _) => 2,
                // Vertical: "below" is the right (east) side.
                (false, false, _) => i32::from(a.x == 0),
                (true, false, _) => 1 + i32::from(a.x == 2),
            };
            assert_eq!(w[0], expect, "{a:?}-{b:?}");
        }
    }

    /// The sweep trusts the noding but checks it where it looks: a crossing found at the
    /// end of a piece (by its neighbour there), a vertex inside a piece (where pieces
    /// only start). Both are internal errors, not silent windings.
    #[test]
    fn an_arrangement_that_is_not_noded_is_an_internal_error() {
        for segs in [
            vec![seg((0, 0), (4, 4), 0), seg((0, 4), (4, 0), 1)],
            vec![seg((0, 0), (4, 0), 0), seg((2, 0), (2, 3), 1)],
        ] {
            let err = windings_below(&Arrangement::from_segments(&segs));
            assert!(
                matches!(&err, Err(GeomError::Internal(m)) if m.contains("inside an active piece")),
                "{segs:?}"
            );
        }
    }
}
