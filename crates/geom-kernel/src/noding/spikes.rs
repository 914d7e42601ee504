//! Spikes narrower than a cell: a ring's vertex `v` whose neighbouring edge `u .. v`
//! passes through the open cell of the ring's next vertex `w` (or `v .. w` through the
//! cell of `u`). A ring's own neighbouring edges are never snapped to each other
//! ([`super::hot_pixels::vertex_snaps`]), so such a spike stays a spike; cutting `u ..
//! v` at `w` would fold `w .. v` back onto `v .. w` and drop the spike's sliver.
//!
//! Another ring with a vertex at `w` (a copy of the ring: `union(A, A)`; an answer `R`
//! that kept the spike, overlaid with the operand it came from) would cut `u .. v` at
//! `w` all the same, and the answer would lose the sliver that the ring alone keeps. So
//! the exemption is kept by position, not by ring: an edge with an end at a spike's tip
//! `v` is not cut at the spike's far vertex `w`, whichever rings they are of. The edge
//! then passes through `w`'s cell uncut, as the ring's own edge does; they meet only at
//! `v`, so the arrangement stays noded, and every operand holding the spike treats it
//! alike.

use super::hot_pixels::snaps_onto;
use super::RingInput;
use crate::grid::Point;
use crate::pair_predicates::Cuts;
use crate::predicates::line_cross;

/// A spike's tip and the vertex beside the edge from it whose cell the other edge from
/// the tip passes through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Spike {
    tip: Point,
    beside: Point,
}

/// The spikes of the input rings, sorted (empty on nearly every input).
#[derive(Debug, Default)]
pub(super) struct Spikes {
    spikes: Vec<Spike>,
}

impl Spikes {
    /// The spikes of `rings`: one box test a vertex and edge, two products where a
    /// neighbour lies in an edge's box (a ring folding back).
    pub(super) fn find(rings: &[RingInput<'_>]) -> Spikes {
        let mut spikes = Vec::new();
        for ring in rings {
            let p = ring.pts;
            let n = p.len();
            if n < 3 {
                continue;
            }
            for i in 0..n {
                let (u, v, w) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
                let sorted = |a: Point, b: Point| if a < b { (a, b) } else { (b, a) };
                for (edge, beside) in [(sorted(u, v), w), (sorted(v, w), u)] {
                    if snaps_onto(edge, beside, || line_cross(edge.0, edge.1, beside)) {
                        spikes.push(Spike { tip: v, beside });
                    }
                }
            }
        }
        spikes.sort_unstable();
        spikes.dedup();
        Spikes { spikes }
    }

    /// Whether edge `s` is exempt from a cut at `v`: one of its ends is the tip of a
    /// spike whose far vertex is `v`.
    fn exempt(&self, s: (Point, Point), v: Point) -> bool {
        [s.0, s.1]
            .into_iter()
            .any(|tip| self.spikes.binary_search(&Spike { tip, beside: v }).is_ok())
    }

    /// The cuts of [`super::hot_pixels::vertex_snaps`] on edges `s` and `t` less those
    /// the spikes exempt; `None` when none is left.
    #[inline]
    pub(super) fn keep(&self, cuts: Cuts, s: (Point, Point), t: (Point, Point)) -> Option<Cuts> {
        if self.spikes.is_empty() {
            return Some(cuts);
        }
        let (on_s, on_t) = cuts;
        let on_s = on_s.map(|v| v.filter(|&v| !self.exempt(s, v)));
        let on_t = on_t.map(|v| v.filter(|&v| !self.exempt(t, v)));
        (on_s != [None; 2] || on_t != [None; 2]).then_some((on_s, on_t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    /// The spikes of one ring.
    fn spikes_of(ring: &[Point]) -> Spikes {
        Spikes::find(&[RingInput {
            pts: ring,
            operand: 0,
            tag: 0,
            watch: false,
        }])
    }

    /// A ring going out to (100, 30) and back to (33, 10), within half a unit of the
    /// way out: one spike, at (100, 30), beside (33, 10); a square has none.
    #[test]
    fn a_spike_narrower_than_a_cell_is_found() {
        let spikes = spikes_of(&[p(0, 0), p(100, 30), p(33, 10), p(0, 100)]);
        assert_eq!(
            spikes.spikes,
            [Spike {
                tip: p(100, 30),
                beside: p(33, 10)
            }]
        );
        let cut = ([Some(p(33, 10)), None], [None, None]);
        assert_eq!(
            spikes.keep(cut, (p(0, 0), p(100, 30)), (p(33, 10), p(0, 100))),
            None
        );
        // An edge not from the tip is still cut there.
        let other = (p(0, 1), p(99, 31));
        assert_eq!(spikes.keep(cut, other, (p(33, 10), p(0, 100))), Some(cut));
        let square = spikes_of(&[p(0, 0), p(4, 0), p(4, 4), p(0, 4)]);
        assert!(square.spikes.is_empty());
    }
}
