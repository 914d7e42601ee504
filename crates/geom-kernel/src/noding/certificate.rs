//! Certifying the first pass's cuts from the pairs of edges it found near each other,
//! instead of a second full pass over every fragment.
//!
//! The first pass records every pair of edges whose boxes meet and which it cannot
//! prove farther apart than the margin ([`super::near`]: the fragments of any other
//! pair cannot meet; pairs the sweep settles without a walk included), and
//! [`certify_cuts`] compares again only the fragments of those pairs, and the fragments
//! of each cut edge among themselves. Two edges of one monotone chain need no look:
//! their boxes meet at most at their common vertex (a corner of both), where their
//! fragments can meet only end to end.
//!
//! Full snap rounding (Hobby) proves more, that no fragment passes through a hot pixel
//! its edge missed, but needs cells of one size; beyond `2^53` grid units these cells
//! grow with the magnitude, and the argument here needs only a bound on the rounding.

use super::build::{points_of, Chain};
use super::contacts::{compare, Found, Marks, NoRecord, Pass};
use super::cut::CutEdge;
use super::hot_pixels::vertex_snaps;
use super::hubs::Hubs;
use super::near::{far_beside, NearPairs};
use super::pairs::{boxes_meet, EdgePair, EdgeRef};
use super::spikes::Spikes;
use crate::arrangement::Segment;
use crate::bits::Bits;
use crate::grid::Point;
use crate::pair_predicates::pair_cuts;
use crate::predicates::{dot, line_cross};

/// Up to this many fragments of a cut edge are all tested against a segment near it;
/// beyond, only those whose projection on the edge overlaps the segment's.
const FEW: u32 = 4;

/// Not a cut edge (in [`CutIndex::cut_at`]).
const UNCUT: u32 = u32::MAX;

/// The segment from `a` to `b`, for the predicates that read only its ends.
fn bare(a: Point, b: Point) -> Segment {
    Segment {
        a,
        b,
        wind: [0, 0],
        ring: 0,
    }
}

/// Whether two fragments or edges (stored in sweep order, of one ring when
/// `same_ring`) meet other than at common ends, or one passes through the cell of an
/// end of the other ([`vertex_snaps`]): what a full pass would cut. Their boxes first.
#[inline]
fn meet(s: (Point, Point), t: (Point, Point), same_ring: bool) -> bool {
    boxes_meet(s, t)
        && (pair_cuts(&bare(s.0, s.1), &bare(t.0, t.1)).is_some()
            || vertex_snaps(
                s,
                t,
                (line_cross(s.0, s.1, t.0), line_cross(s.0, s.1, t.1)),
                same_ring,
            )
            .is_some())
}

/// The first pass's cut edges, found by their edge, with the projections of their
/// fragments on them.
struct CutIndex<'a> {
    pts: &'a [Point],
    chains: &'a [Chain],
    cut_edges: &'a [CutEdge],
    margin: i64,
    /// The cut edge starting at each point of the first pass's chains, or [`UNCUT`]: a
    /// lookup, where a search among a chain's cut edges would run twice for every pair.
    cut_at: Vec<u32>,
    /// For each cut edge of more than [`FEW`] fragments, where its fragments'
    /// projections start in `spans`.
    offset: Vec<u32>,
    /// The projections of those edges' fragments on them (in order along the edge),
    /// computed once: those edges are searched, and a search would otherwise load the
    /// fragments' points at every step.
    spans: Vec<(i128, i128)>,
}

impl<'a> CutIndex<'a> {
    fn new(pts: &'a [Point], chains: &'a [Chain], cut_edges: &'a [CutEdge], margin: i64) -> Self {
        let mut index = CutIndex {
            pts,
            chains,
            cut_edges,
            margin,
            cut_at: vec![UNCUT; points_of(chains)],
            offset: vec![0u32; cut_edges.len()],
            spans: Vec::new(),
        };
        for (k, e) in cut_edges.iter().enumerate() {
            let at = e.edge.start(chains);
            index.cut_at[at] = k as u32;
        }
        let long: usize = cut_edges
            .iter()
            .filter(|e| e.count > FEW)
            .map(|e| e.count as usize)
            .sum();
        let mut spans = Vec::with_capacity(long);
        for (e, cut) in cut_edges.iter().enumerate().filter(|(_, e)| e.count > FEW) {
            index.offset[e] = spans.len() as u32;
            spans.extend((0..cut.count).map(|k| index.project(cut, k)));
        }
        index.spans = spans;
        index
    }

    /// The edge's two points.
    #[inline]
    fn edge(&self, e: EdgeRef) -> (Point, Point) {
        let at = e.start(self.chains);
        (self.pts[at], self.pts[at + 1])
    }

    /// The cut edge of `e`, if it was cut.
    #[inline]
    fn find(&self, e: EdgeRef) -> Option<usize> {
        let k = self.cut_at[e.start(self.chains)];
        (k != UNCUT).then_some(k as usize)
    }

    /// The projection of fragment `k` of `cut` on its edge.
    #[inline]
    fn project(&self, cut: &CutEdge, k: u32) -> (i128, i128) {
        let (a, b) = self.edge(cut.edge);
        let (p, q) = cut.fragment(self.pts, k);
        let (u, v) = (dot(a, b, p), dot(a, b, q));
        (u.min(v), u.max(v))
    }

    /// [`Self::project`], from `spans` where the edge has them. Inlined into the
    /// searches, where it is read at every step.
    #[inline(always)]
    fn span(&self, e: usize, k: u32) -> (i128, i128) {
        let cut = &self.cut_edges[e];
        if cut.count > FEW {
            self.spans[(self.offset[e] + k) as usize]
        } else {
            self.project(cut, k)
        }
    }

    /// Whether two fragments of one edge meet other than end to end: consecutive ones
    /// share a cut point, and one that starts beyond another's end cannot meet it.
    fn fragments_of_one_edge_meet(&self) -> bool {
        for (e, cut) in self.cut_edges.iter().enumerate() {
            for k in 0..cut.count {
                let end = self.span(e, k).1;
                for l in k + 2..cut.count {
                    if self.span(e, l).0 > end {
                        break;
                    }
                    if meet(cut.fragment(self.pts, k), cut.fragment(self.pts, l), true) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Whether the walks over the near pairs' fragments stay within a budget of a few
    /// tests a pair: where both edges of many pairs are cut many times (spikes crossing
    /// spikes) they would outweigh a full pass.
    fn walks_within_budget(&self, pairs: &[EdgePair]) -> bool {
        let budget = 8 * (pairs.len() + self.cut_edges.len());
        let count = |cut: Option<usize>| cut.map_or(1, |e| self.cut_edges[e].count as usize);
        let mut walks = 0usize;
        for pair in pairs {
            let (s, t) = (self.find(pair.first), self.find(pair.second));
            if s.is_some() || t.is_some() {
                walks += count(s).min(count(t));
                if walks > budget {
                    return false;
                }
            }
        }
        true
    }

    /// The fragments `k..end` of `cut` that may meet segment `g`: all of a few (most cut
    /// edges have two or three, and the edge tests reject them by their boxes), else the
    /// run whose projections overlap `g`'s, found by binary search (the spike of a star
    /// is cut hundreds of times, and every edge crossing it is a pair); none when `g` is
    /// farther than the margin from the edge's line.
    fn fragments_near(&self, e: usize, g: (Point, Point)) -> (u32, u32) {
        let cut = &self.cut_edges[e];
        let (mut k, mut end) = (0, cut.count);
        if cut.count <= FEW {
            return (k, end);
        }
        let (a, b) = self.edge(cut.edge);
        if far_beside(
            a,
            b,
            line_cross(a, b, g.0),
            line_cross(a, b, g.1),
            self.margin,
        ) {
            return (0, 0);
        }
        let (u, v) = (dot(a, b, g.0), dot(a, b, g.1));
        let (lo, hi) = (u.min(v), u.max(v));
        while k < end {
            let mid = (k + end) / 2;
            if self.span(e, mid).1 < lo {
                k = mid + 1;
            } else {
                end = mid;
            }
        }
        end = k;
        while end < cut.count && self.span(e, end).0 <= hi {
            end += 1;
        }
        (k, end)
    }

    /// Whether segment `g` meets a fragment of cut edge `e` other than at common ends
    /// ([`meet`]; of one ring when `same_ring`). With `mark`, `g` is the uncut edge at
    /// `pts[mark]..pts[mark + 1]`, and its ends that are fragment ends are marked in
    /// `nodes`.
    fn meets_fragment(
        &self,
        e: usize,
        g: (Point, Point),
        same_ring: bool,
        mark: Option<usize>,
        nodes: &mut Bits,
    ) -> bool {
        let cut = &self.cut_edges[e];
        let (k, end) = self.fragments_near(e, g);
        for f in (k..end).map(|k| cut.fragment(self.pts, k)) {
            if meet(f, g, same_ring) {
                return true;
            }
            if let Some(at) = mark {
                for (v, index) in [(g.0, at), (g.1, at + 1)] {
                    if v == f.0 || v == f.1 {
                        nodes.set(index);
                    }
                }
            }
        }
        false
    }

    /// Whether the two edges of a near pair, either or both cut, meet other than at
    /// common ends; marks the ends of an uncut one that fragments end at.
    fn pair_meets(&self, pair: &EdgePair, nodes: &mut Bits) -> bool {
        let (c, d) = (pair.first, pair.second);
        let uncut = |e: EdgeRef| Some(e.start(self.chains));
        let tag = |e: EdgeRef| self.chains[e.chain as usize].tag;
        let same = tag(c) == tag(d);
        match (self.find(c), self.find(d)) {
            (None, None) => false,
            (Some(cut), None) => self.meets_fragment(cut, self.edge(d), same, uncut(d), nodes),
            (None, Some(cut)) => self.meets_fragment(cut, self.edge(c), same, uncut(c), nodes),
            (Some(s), Some(t)) => {
                // The side with fewer fragments walks, the other searches.
                let (walk, search) = if self.cut_edges[s].count <= self.cut_edges[t].count {
                    (s, t)
                } else {
                    (t, s)
                };
                let walk = &self.cut_edges[walk];
                (0..walk.count).any(|k| {
                    let f = walk.fragment(self.pts, k);
                    self.meets_fragment(search, f, same, None, nodes)
                })
            }
        }
    }
}

/// Whether the first pass's cuts left the arrangement noded, judged from its near pairs
/// (module docs): every near pair with a cut edge is compared again, fragment against
/// fragment or against the uncut edge, and the fragments of each cut edge among
/// themselves. Marks in `nodes` the vertices of uncut edges that a fragment ends at (a
/// crossing rounded onto a vertex, an edge cut at another's vertex): a second pass would
/// have found them as common vertices. `false` when any two still meet other than at
/// common ends, or when the walks would cost more than a full pass; the caller then runs
/// one.
///
/// `chains` are the first pass's, whose indices the pairs and cut edges use; `pts` holds
/// the fragments after their points.
pub(super) fn certify_cuts(
    pts: &[Point],
    chains: &[Chain],
    cut_edges: &[CutEdge],
    near: &NearPairs,
    nodes: &mut Bits,
) -> bool {
    let index = CutIndex::new(pts, chains, cut_edges, near.margin);
    if index.fragments_of_one_edge_meet() || !index.walks_within_budget(&near.pairs) {
        return false;
    }
    !near.pairs.iter().any(|pair| index.pair_meets(pair, nodes))
}

/// For a debug build: whether a full pass over `chains` (after the cuts), from the marks
/// `before` [`certify_cuts`], finds what it found: no cut, and the same vertices to mark
/// inside a chain as `after`.
pub(super) fn agrees_with_full_pass(
    pts: &[Point],
    chains: &[Chain],
    before: &Bits,
    after: &Bits,
) -> bool {
    let mut check = Found::default();
    let mut full = Marks {
        nodes: before.clone(),
        nonsimple: Vec::new(),
    };
    // Without hubs, as the first pass the certificate stands on: near pairs are recorded
    // only by a pass without hubs, and a pass with them also compares spokes that a
    // sweep settles at their shared end, whose vertex cells it may snap.
    let hubs = Hubs::default();
    let pass = Pass {
        pts,
        chains,
        all: false,
        track: None,
        stop_before: 0,
        hubs: &hubs,
        spikes: &Spikes::default(),
    };
    compare(&pass, &mut check, &mut full, NoRecord);
    let inside = |bits: &Bits| -> Vec<usize> {
        let mut marks = Vec::new();
        for ch in chains {
            let mut from = ch.start as usize + 1;
            while let Some(at) = bits.next(from, ch.end as usize - 1) {
                marks.push(at);
                from = at + 1;
            }
        }
        marks
    };
    check.cuts.is_empty() && inside(&full.nodes) == inside(after)
}
