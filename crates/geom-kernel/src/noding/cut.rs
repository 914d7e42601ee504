//! Cutting: the chains cut at a pass's points into fragments (dirty two-point chains)
//! and the uncut runs between them (clean chains over the same points), and the noded
//! chains cut into pieces at their marked vertices.

use super::build::{bbox_of, x0_order, Chain, DERIVED};
use super::contacts::EdgeCut;
use super::pairs::EdgeRef;
use crate::arrangement::Piece;
use crate::bits::Bits;
use crate::bucket::sort_spread;
use crate::grid::Point;
use crate::predicates::dot;

/// A cut edge and its fragments, `pts[start + 2k] .. pts[start + 2k + 1]` for
/// `k < count`, in order along the edge.
#[derive(Debug, Clone, Copy)]
pub(super) struct CutEdge {
    pub edge: EdgeRef,
    pub start: u32,
    pub count: u32,
}

impl CutEdge {
    /// Its fragment `k`.
    #[inline]
    pub(super) fn fragment(&self, pts: &[Point], k: u32) -> (Point, Point) {
        let at = (self.start + 2 * k) as usize;
        (pts[at], pts[at + 1])
    }
}

/// Cuts the chains (sorted by `x0`) at the found points: each cut edge becomes dirty
/// fragments (new two-point chains), the uncut runs between them stay clean chains over
/// the same points. With `cut_edges`, also lists every cut edge and its fragments.
#[inline(never)]
pub(super) fn apply_cuts(
    pts: &mut Vec<Point>,
    chains: &[Chain],
    cuts: Vec<EdgeCut>,
    mut cut_edges: Option<&mut Vec<CutEdge>>,
) -> CutChains {
    // By chain, edge and point: bucketed by chain (the cuts of a pass are many), then
    // each chain's few cuts sorted.
    let mut cuts = cuts;
    sort_spread(&mut cuts, |cut| u64::from(cut.edge.chain));
    cuts.dedup();
    // Each cut edge adds at most two points a fragment, one fragment more than its cuts:
    // room made once, where growing by doubling would hold the old points and twice
    // their number at once.
    let cut_edges_count = cuts.chunk_by(|c, d| c.edge == d.edge).count();
    pts.reserve_exact(2 * (cuts.len() + cut_edges_count));
    let mut firsts = Vec::with_capacity(chains.len());
    let mut rest = Vec::with_capacity(2 * cuts.len());
    let mut k = 0;
    let mut along: Vec<Point> = Vec::new();
    for (c, &chain) in chains.iter().enumerate() {
        if k >= cuts.len() || cuts[k].edge.chain as usize != c {
            firsts.push(Chain {
                dirty: false,
                ..chain
            });
            continue;
        }
        let base = chain.start as usize;
        let edges = (chain.end - chain.start) as usize - 1;
        let mut clean_from = 0usize;
        let derived = |start: usize, end: usize, pts: &[Point], dirty: bool| Chain {
            start: start as u32,
            end: end as u32,
            pos: DERIVED,
            dirty,
            bbox: bbox_of(&pts[start..end]),
            ..chain
        };
        let mut first = true;
        let mut push = |part: Chain| {
            if std::mem::take(&mut first) {
                firsts.push(part);
            } else {
                rest.push(part);
            }
        };
        while k < cuts.len() && cuts[k].edge.chain as usize == c {
            let edge = cuts[k].edge;
            let i = edge.edge as usize;
            along.clear();
            while k < cuts.len() && cuts[k].edge == edge {
                along.push(cuts[k].at);
                k += 1;
            }
            if i > clean_from {
                push(derived(base + clean_from, base + i + 1, pts, false));
            }
            let (a, b) = (pts[base + i], pts[base + i + 1]);
            along.sort_by_key(|&v| dot(a, b, v));
            let from = pts.len();
            let mut prev = a;
            for v in along.iter().copied().chain(std::iter::once(b)) {
                if v == prev {
                    continue;
                }
                let start = pts.len();
                let (lo, hi, sign) = if prev < v {
                    (prev, v, 1)
                } else {
                    (v, prev, -1)
                };
                pts.extend([lo, hi]);
                push(Chain {
                    wind: [sign * chain.wind[0], sign * chain.wind[1]],
                    ..derived(start, start + 2, pts, true)
                });
                prev = v;
            }
            if let Some(list) = cut_edges.as_mut() {
                list.push(CutEdge {
                    edge,
                    start: from as u32,
                    count: ((pts.len() - from) / 2) as u32,
                });
            }
            clean_from = i + 1;
        }
        if clean_from < edges {
            push(derived(base + clean_from, base + edges + 1, pts, false));
        }
    }
    debug_assert!(firsts.windows(2).all(|w| w[0].bbox.x0 <= w[1].bbox.x0));
    CutChains { firsts, rest }
}

/// The chains after a pass's cuts: the uncut chains and the first part of every cut
/// one, still sorted by `x0` (a first part starts at its chain's first point), and the
/// other parts.
#[derive(Clone)]
pub(super) struct CutChains {
    firsts: Vec<Chain>,
    rest: Vec<Chain>,
}

impl CutChains {
    /// All of them sorted by `x0`, for another pass: only the other parts are sorted (by
    /// small keys, [`x0_order`]) and merged into the first parts, which are in order.
    pub(super) fn in_x0_order(self) -> Vec<Chain> {
        let mut out = Vec::new();
        self.into_x0_order(&mut out);
        out
    }

    /// [`CutChains::in_x0_order`] into `out`, cleared first: the pass's own chains, whose
    /// buffer is then reused rather than held beside a new one at the noder's peak.
    pub(super) fn into_x0_order(self, out: &mut Vec<Chain>) {
        let CutChains { firsts, rest } = self;
        out.clear();
        out.reserve_exact(firsts.len() + rest.len());
        let mut later = x0_order(&rest).map(|i| rest[i as usize]).peekable();
        for ch in firsts {
            while let Some(r) = later.next_if(|r| r.bbox.x0 < ch.bbox.x0) {
                out.push(r);
            }
            out.push(ch);
        }
        out.extend(later);
    }

    /// All of them in no particular order, where no pass follows (the pieces are
    /// sorted on their own): the two lists as they are, not appended into one (which
    /// held both and a copy of the first at the noder's peak).
    pub(super) fn parts(&self) -> [&[Chain]; 2] {
        [&self.firsts, &self.rest]
    }
}

/// Cuts the noded chains (in one or more lists) into pieces at the vertices marked in
/// `nodes` (see [`super::contacts::compare`]); [`Arrangement::sweep_order`] then puts
/// them in sweep order, coincident pieces merged (windings added, cancelled ones
/// dropped), once the caller has freed the chains.
#[inline(never)]
pub(super) fn pieces(chains: &[&[Chain]], nodes: &Bits) -> Vec<Piece> {
    let count: usize = chains.iter().map(|c| c.len()).sum();
    let mut pieces: Vec<Piece> = Vec::with_capacity(count + count / 2);
    for ch in chains.iter().copied().flatten() {
        let (start, end) = (ch.start as usize, ch.end as usize);
        let mut from = start;
        while let Some(at) = nodes.next(from + 1, end - 1) {
            pieces.push(Piece {
                start: from as u32,
                end: at as u32 + 1,
                wind: ch.wind,
            });
            from = at;
        }
        pieces.push(Piece {
            start: from as u32,
            end: ch.end,
            wind: ch.wind,
        });
    }
    pieces
}
