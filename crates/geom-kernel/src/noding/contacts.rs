//! One pass of comparisons: the edges of every candidate pair of chains tested against
//! each other, recording where they must be cut, the rounded crossings (hot pixels), and
//! the vertices where two chains touch.

use super::build::{is_junction, Chain};
use super::hot_pixels::vertex_snaps;
use super::hubs::Hubs;
use super::near::{far_beside, many_cuts, NearPairs};
use super::pairs::{boxes_meet, chain_pairs, edge_pairs, EdgePair, EdgeRef};
use super::self_contact::{TrackedRings, NO_TRACKED_RINGS};
use super::spikes::Spikes;
use crate::arrangement::Segment;
use crate::bits::Bits;
use crate::grid::{gap_above, Point, MAX_COORD};
use crate::pair_predicates::{pair_cuts_oriented, Cuts};
use crate::predicates::line_cross;
use std::cmp::Ordering;

/// Chains of up to this many points are compared edge against edge in [`compare`]: the
/// bisection's frames and merge cost more there than the few tests they save.
const SHORT: usize = 4;

/// A point where an edge is to be cut.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(super) struct EdgeCut {
    pub edge: EdgeRef,
    pub at: Point,
}

impl EdgeCut {
    pub(super) fn new(chain: usize, edge: usize, at: Point) -> EdgeCut {
        EdgeCut {
            edge: EdgeRef {
                chain: chain as u32,
                edge: edge as u32,
            },
            at,
        }
    }
}

/// What one pass of comparisons finds.
#[derive(Default)]
pub(super) struct Found {
    pub cuts: Vec<EdgeCut>,
    /// Rounded crossings (hot pixels).
    pub hot: Vec<Point>,
    /// When recording near pairs: each rounded crossing on each of its two edges
    /// ([`super::snap::snap_from_near_pairs`]).
    pub crossings: Vec<EdgeCut>,
}

/// What the passes mark, kept from pass to pass: the vertices (by index into the
/// points) where pieces must end, and the watched rings found to meet themselves.
#[derive(Default)]
pub(super) struct Marks {
    pub nodes: Bits,
    pub nonsimple: Vec<u32>,
}

/// One pass's chains and what it compares of them.
pub(super) struct Pass<'a> {
    pub pts: &'a [Point],
    /// Sorted by `x0`.
    pub chains: &'a [Chain],
    /// Every pair whose boxes meet (the first pass), else only pairs with a dirty chain.
    pub all: bool,
    /// Watching rings for self-contact, with the watched rings the merged segments run
    /// along ([`super::self_contact`]).
    pub track: Option<&'a TrackedRings>,
    /// Stop once the cuts found while the sweep is at a chain before this one are many
    /// ([`many_cuts`]); `0` never stops.
    pub stop_before: usize,
    /// The chains' hubs ([`super::hubs`]); empty when recording near pairs.
    pub hubs: &'a Hubs,
    /// The input's spikes narrower than a cell, whose far vertices cut no edge from
    /// their tips ([`super::spikes`]).
    pub spikes: &'a Spikes,
}

/// Where a pass puts the pairs of edges it finds near each other: nowhere
/// ([`NoRecord`]) or in [`NearPairs`]. Decided by the type, so the pass that does not
/// record is compiled without the tests and pushes recording takes.
pub(super) trait NearRecord {
    const ON: bool;
    /// The distance within which pairs are recorded.
    fn margin(&self) -> i64;
    /// Keeps the pairs the sweep settled and the pairs the edge tests found close.
    fn keep(self, settled: Vec<EdgePair>, close: Vec<EdgePair>);
}

/// A pass that records no near pairs.
pub(super) struct NoRecord;

impl NearRecord for NoRecord {
    const ON: bool = false;
    /// Half the widest cell, at least: the bisection passes over a run of edges only
    /// when it lies farther than that beside an edge's line, so every vertex whose
    /// cell an edge passes through reaches the edge tests ([`vertex_snaps`]).
    fn margin(&self) -> i64 {
        gap_above(MAX_COORD)
    }
    fn keep(self, _: Vec<EdgePair>, _: Vec<EdgePair>) {}
}

impl NearRecord for &mut NearPairs {
    const ON: bool = true;
    fn margin(&self) -> i64 {
        self.margin
    }
    fn keep(self, mut settled: Vec<EdgePair>, mut close: Vec<EdgePair>) {
        self.pairs.append(&mut settled);
        self.pairs.append(&mut close);
    }
}

/// Records the cuts of edge `i` of chain `c` (`cs`) and of edge `j` of chain `d` (`ct`).
#[inline]
fn push_cuts(found: &mut Found, (c, i): (usize, usize), (d, j): (usize, usize), (cs, ct): Cuts) {
    found
        .cuts
        .extend(cs.into_iter().flatten().map(|v| EdgeCut::new(c, i, v)));
    found
        .cuts
        .extend(ct.into_iter().flatten().map(|v| EdgeCut::new(d, j, v)));
}

/// Compares the edges of every pair of chains that may meet (all pairs when
/// `pass.all`, else pairs with a dirty chain), recording cuts and hot pixels in `found`,
/// and marking in `marks.nodes` (by index into `pts`) the vertices where two chains
/// touch: where pieces must end.
///
/// A contact is marked on the vertices themselves, not recorded as a point: every vertex
/// touched by another boundary is found here as the common vertex of two edges, in the
/// pass that first compares the two, and uncut runs of a chain keep their indices into
/// `pts` in later passes. Points where an edge is cut need no mark: they become fragment
/// ends, and the fragments meet any vertex at such a point in the next pass (where an
/// edge is cut at another's vertex, or a crossing rounds onto a third ring's vertex).
/// Marks need no search of a contact's point in every chain.
///
/// Recording (the first pass, `near` a [`NearPairs`]), it also keeps every pair of edges
/// that may come within its margin of each other, those the sweep settles included.
/// Otherwise it stops once the cuts found before `pass.stop_before` are many, and
/// returns `false` then: the caller runs the pass again recording, at the cost of that
/// prefix.
#[inline(never)]
pub(super) fn compare<R: NearRecord>(
    pass: &Pass<'_>,
    found: &mut Found,
    marks: &mut Marks,
    near: R,
) -> bool {
    let Pass {
        pts,
        chains,
        all,
        track,
        stop_before,
        hubs,
        spikes,
    } = *pass;
    let Marks { nodes, nonsimple } = marks;
    let margin = near.margin();
    let tracked = track.unwrap_or(&NO_TRACKED_RINGS);
    let (track, copies) = (track.is_some(), !tracked.is_empty());
    // The pairs settled in the sweep in one list, the others in another: one closure
    // borrows each.
    let (mut settled, mut close) = (Vec::new(), Vec::new());
    let mut stopped = false;
    let per_pair = |c: usize, d: usize| {
        let (cc, dc) = (&chains[c], &chains[d]);
        let p = &pts[cc.start as usize..cc.end as usize];
        let q = &pts[dc.start as usize..dc.end as usize];
        let (pc, qc) = (cc.start as usize, dc.start as usize);
        // Whose self-contact a contact of the two is: one watched ring's (`same`), or,
        // for chains of different tags, that of the tracked rings both run along.
        let same = track && cc.watch && cc.tag == dc.tag;
        let along = copies && (cc.watch || dc.watch) && cc.tag != dc.tag;
        // The edges `p[i]..p[i + 1] = sa..sb` and `q[j]..q[j + 1] = ta..tb`, whose boxes
        // meet (the caller has their points at hand).
        let mut edge = |i: usize, j: usize, (sa, sb): (Point, Point), (ta, tb): (Point, Point)| {
            let (x1, x2) = (line_cross(sa, sb, ta), line_cross(sa, sb, tb));
            let (o1, o2) = (x1.cmp(&0), x2.cmp(&0));
            // `t` strictly on one side of `s`'s line (most pairs whose boxes meet): no
            // contact, and no common vertex to mark.
            let one_side = o1 == o2 && o1 != Ordering::Equal;
            // Recorded unless provably farther apart than the margin (by either line), or
            // coincident: those are cut at the same points (by the same pairs), so their
            // fragments coincide.
            if R::ON
                && !(one_side && far_beside(sa, sb, x1, x2, margin))
                && !far_beside(
                    ta,
                    tb,
                    line_cross(ta, tb, sa),
                    line_cross(ta, tb, sb),
                    margin,
                )
                && (sa, sb) != (ta, tb)
            {
                close.push(EdgePair::new(c, i, d, j));
            }
            // Every vertex is a hot pixel ([`vertex_snaps`]): an edge through the cell of
            // an end of the other is cut there, and their crossing is not made.
            let snapped = vertex_snaps((sa, sb), (ta, tb), (x1, x2), cc.tag == dc.tag)
                .and_then(|cuts| spikes.keep(cuts, (sa, sb), (ta, tb)));
            if let Some(cuts) = snapped {
                push_cuts(found, (c, i), (d, j), cuts);
                // A ring cut at its own vertex now visits it twice.
                if same {
                    nonsimple.push(cc.tag);
                } else if along && ![ta, tb].contains(&sa) && ![ta, tb].contains(&sb) {
                    // Of the copy, off its common ends with the other edge (at a common
                    // end, edges of one ring do not snap).
                    tracked.report(c, d, None, nonsimple);
                }
            }
            if one_side {
                return;
            }
            for (k, v) in [(i, sa), (i + 1, sb)] {
                let at = if v == ta { j } else { j + 1 };
                if v != ta && v != tb {
                    continue;
                }
                let junction = is_junction(cc, dc, v, pts);
                if !junction {
                    // Marks on chain ends are harmless: the pieces read interior ones.
                    nodes.set(pc + k);
                    nodes.set(qc + at);
                }
                // Two chains of one ring meeting at a vertex other than where the ring
                // turns: the ring visits that vertex twice (a ring with tracked copies
                // reads its turns through its owners).
                let turn = || {
                    if copies {
                        tracked.junction((c, cc), (d, dc), v, pts)
                    } else {
                        junction
                    }
                };
                if same && !turn() {
                    nonsimple.push(cc.tag);
                } else if along {
                    tracked.report(c, d, Some(v), nonsimple);
                }
            }
            if snapped.is_some() {
                return;
            }
            let s = Segment {
                a: sa,
                b: sb,
                wind: cc.wind,
                ring: cc.tag,
            };
            let t = Segment {
                a: ta,
                b: tb,
                wind: dc.wind,
                ring: dc.tag,
            };
            let Some((cs, ct)) = pair_cuts_oriented(&s, &t, o1, o2) else {
                return;
            };
            for v in cs.into_iter().chain(ct).flatten() {
                if ![sa, sb, ta, tb].contains(&v) {
                    found.hot.push(v);
                }
            }
            // A rounded crossing is the first cut of both (the others are ends).
            if let (true, Some(x)) = (R::ON, cs[0]) {
                if ![sa, sb, ta, tb].contains(&x) {
                    found.crossings.push(EdgeCut::new(c, i, x));
                    found.crossings.push(EdgeCut::new(d, j, x));
                }
            }
            push_cuts(found, (c, i), (d, j), (cs, ct));
            if same {
                nonsimple.push(cc.tag);
            } else if along {
                tracked.report(c, d, None, nonsimple);
            }
        };
        // Short chains (most of a rough input's: squares are two chains of two edges)
        // every edge against every edge. Either way the box test comes before the call:
        // most pairs of edges fail it, and the edge test is out of line.
        if p.len() <= SHORT && q.len() <= SHORT {
            for (i, s) in p.windows(2).enumerate() {
                for (j, t) in q.windows(2).enumerate() {
                    let (s, t) = ((s[0], s[1]), (t[0], t[1]));
                    if boxes_meet(s, t) {
                        edge(i, j, s, t);
                    }
                }
            }
        } else {
            edge_pairs(p, q, margin, &mut |i, j| {
                let (s, t) = ((p[i], p[i + 1]), (q[j], q[j + 1]));
                if boxes_meet(s, t) {
                    edge(i, j, s, t);
                }
            });
        }
        stopped = c < stop_before && many_cuts(found.cuts.len(), c);
        !stopped
    };
    chain_pairs(
        pts,
        chains,
        all,
        track.then_some(tracked),
        hubs,
        R::ON.then_some(&mut settled),
        per_pair,
    );
    near.keep(settled, close);
    !stopped
}
