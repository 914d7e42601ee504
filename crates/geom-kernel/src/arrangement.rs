//! The arrangement: the directed segments the noder reads and the noded pieces the
//! classification sweep and assembly read.
//!
//! A [`Segment`] carries the windings of both operands along it; a noded
//! [`Arrangement`] is a set of [`Piece`]s, polylines over one point buffer that meet the
//! rest only at their two ends. The invariant: pieces are kept in sweep order (by first
//! point as one integer, then clockwise around it), with coincident two-point pieces
//! merged into one and pieces whose windings cancel dropped.

use crate::bucket::{biased, sort_spread};
use crate::grid::Point;
use crate::predicates::cross;

/// A segment of the arrangement, stored with `a < b` in sweep order.
///
/// `wind[k]` is the net number of times operand `k`'s boundary runs along the segment
/// from `a` to `b` (minus the times it runs from `b` to `a`): crossing the segment from
/// its right to its left side raises operand `k`'s winding number by `wind[k]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Segment {
    pub a: Point,
    pub b: Point,
    pub wind: [i32; 2],
    /// The input ring it came from (a tag for messages and self-contact).
    pub(crate) ring: u32,
}

impl Segment {
    /// The segment from `p` to `q` run once by operand `operand`, stored in sweep order.
    #[cfg(test)]
    pub(crate) fn directed(p: Point, q: Point, operand: usize, ring: u32) -> Segment {
        let mut wind = [0; 2];
        if p < q {
            wind[operand] = 1;
            Segment {
                a: p,
                b: q,
                wind,
                ring,
            }
        } else {
            wind[operand] = -1;
            Segment {
                a: q,
                b: p,
                wind,
                ring,
            }
        }
    }
}

/// A piece of a noded [`Arrangement`]: the polyline `pts[start..end]` (at least two
/// points, increasing in sweep order), which meets the rest of the arrangement at its
/// two ends only. `wind` as for [`Segment`], for every edge of the piece.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Piece {
    pub start: u32,
    pub end: u32,
    pub wind: [i32; 2],
}

/// A noded arrangement: pieces over one point buffer, in sweep order (see
/// [`Arrangement::sweep_order`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct Arrangement {
    pub pts: Vec<Point>,
    pub pieces: Vec<Piece>,
}

/// A point as one integer whose order is the sweep order `(x, y)`: x above y, each
/// [`biased`] to unsigned.
fn sweep_key(p: Point) -> u128 {
    u128::from(biased(p.x)) << 64 | u128::from(biased(p.y))
}

impl Arrangement {
    /// Noded segments as an arrangement of two-point pieces, in sweep order.
    #[cfg(test)]
    pub(crate) fn from_segments(segs: &[Segment]) -> Arrangement {
        let pts = segs.iter().flat_map(|s| [s.a, s.b]).collect();
        let pieces = (0..segs.len() as u32)
            .map(|i| Piece {
                start: 2 * i,
                end: 2 * i + 2,
                wind: segs[i as usize].wind,
            })
            .collect();
        Arrangement::sweep_order(pts, pieces)
    }

    /// The arrangement of these pieces in the order the classification sweep reads them:
    /// by first point, and pieces with a common first point from bottom to top
    /// (clockwise, their directions all in the right half-plane). Coincident two-point
    /// pieces — a shared edge of neighbours — become one with their windings added, and
    /// pieces whose windings cancel are dropped.
    ///
    /// Sorted by the first point alone, as one integer, and only runs with a common first
    /// point ordered by direction: sorting every piece by its first two points compared
    /// field by field was most of this step on a checkerboard (where every vertex starts
    /// several pieces), and the sweep then reordered those runs by direction anyway.
    /// In a noded arrangement two pieces leaving a point in one direction coincide and
    /// have two points each (a longer one would have a node at the first edge's end).
    pub(crate) fn sweep_order(pts: Vec<Point>, pieces: Vec<Piece>) -> Arrangement {
        let mut keys: Vec<(u128, u32)> = pieces
            .iter()
            .enumerate()
            .map(|(i, q)| (sweep_key(pts[q.start as usize]), i as u32))
            .collect();
        sort_spread(&mut keys, |&(k, _)| (k >> 64) as u64);
        let second = |i: u32| pts[pieces[i as usize].start as usize + 1];
        let mut out: Vec<Piece> = Vec::with_capacity(pieces.len());
        let mut run = Vec::new();
        let mut k = 0;
        while k < keys.len() {
            let mut end = k + 1;
            while end < keys.len() && keys[end].0 == keys[k].0 {
                end += 1;
            }
            let from = out.len();
            if end - k == 1 {
                out.push(pieces[keys[k].1 as usize]);
            } else {
                let p = pts[pieces[keys[k].1 as usize].start as usize];
                run.clear();
                run.extend(keys[k..end].iter().map(|&(_, i)| i));
                // Clockwise first; ties (one direction) by index, for a fixed order.
                run.sort_unstable_by(|&i, &j| {
                    let (u, v) = (second(i), second(j));
                    0.cmp(&cross(u.x - p.x, u.y - p.y, v.x - p.x, v.y - p.y))
                        .then(i.cmp(&j))
                });
                for &i in &run {
                    let q = pieces[i as usize];
                    match out[from..].last_mut() {
                        Some(last)
                            if last.end - last.start == 2
                                && q.end - q.start == 2
                                && pts[last.start as usize + 1] == second(i) =>
                        {
                            last.wind[0] += q.wind[0];
                            last.wind[1] += q.wind[1];
                        }
                        _ => out.push(q),
                    }
                }
            }
            k = end;
        }
        out.retain(|q| q.wind != [0, 0]);
        Arrangement { pts, pieces: out }
    }

    /// The points of a piece, in sweep order.
    #[cfg(test)]
    pub(crate) fn points(&self, q: &Piece) -> &[Point] {
        &self.pts[q.start as usize..q.end as usize]
    }

    /// A piece's first point.
    #[inline]
    #[cfg(test)]
    pub(crate) fn first(&self, q: &Piece) -> Point {
        self.pts[q.start as usize]
    }

    /// A piece's last point.
    #[inline]
    pub(crate) fn last(&self, q: &Piece) -> Point {
        self.pts[q.end as usize - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// [`Arrangement::sweep_order`] gives what a plain sort does: two-point pieces
    /// grouped by their two points with windings added, cancelled ones dropped, in order
    /// of first point and, leaving one point, clockwise (by exact cross products). The
    /// pieces are noded: none leave a point in one direction with different ends.
    #[test]
    fn sweep_order_merges_and_orders_as_a_plain_sort_does() {
        let mut next = crate::test_rng::uniform(5);
        for case in 0..200 {
            let side = 2 + case % 6;
            let (mut pts, mut pieces) = (Vec::new(), Vec::new());
            let mut expect: BTreeMap<(Point, Point), [i32; 2]> = BTreeMap::new();
            for _ in 0..(1 + next(40)) {
                let mut pick = || Point {
                    x: next(side),
                    y: next(side),
                };
                let (a, b) = (pick(), pick());
                if a == b {
                    continue;
                }
                let (a, b) = (a.min(b), a.max(b));
                // Noded: two pieces leaving a point in one direction coincide.
                let along = |q: Point| cross(b.x - a.x, b.y - a.y, q.x - a.x, q.y - a.y) == 0;
                if expect.keys().any(|&(s, t)| s == a && t != b && along(t)) {
                    continue;
                }
                let mut wind = [0; 2];
                wind[next(2) as usize] = if next(2) == 0 { 1 } else { -1 };
                let start = pts.len() as u32;
                pts.extend([a, b]);
                pieces.push(Piece {
                    start,
                    end: start + 2,
                    wind,
                });
                let w = expect.entry((a, b)).or_insert([0, 0]);
                (w[0], w[1]) = (w[0] + wind[0], w[1] + wind[1]);
            }
            let arr = Arrangement::sweep_order(pts, pieces);
            let got: Vec<(Point, Point, [i32; 2])> = arr
                .pieces
                .iter()
                .map(|q| (arr.first(q), arr.last(q), q.wind))
                .collect();
            let mut want: Vec<(Point, Point, [i32; 2])> = expect
                .into_iter()
                .filter(|&(_, w)| w != [0, 0])
                .map(|((a, b), w)| (a, b, w))
                .collect();
            want.sort_by(|s, t| {
                s.0.cmp(&t.0).then_with(|| {
                    let (u, v) = (s.1, t.1);
                    let p = s.0;
                    0.cmp(&cross(u.x - p.x, u.y - p.y, v.x - p.x, v.y - p.y))
                })
            });
            assert_eq!(got, want, "case {case}");
        }
    }
}
