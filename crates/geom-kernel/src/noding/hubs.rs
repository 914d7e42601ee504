//! Hubs: vertices where many chains end (the apex of a fan of wedges, the centre of a
//! pie chart of districts), and the few pairs of edges there that the sweep of
//! [`super::pairs::chain_pairs`] must still report.
//!
//! Every edge ending at a hub has a box holding the hub, so a sweep over boxes pairs
//! each of them with every other: quadratic in the hub's degree, whatever the answer.
//! But two edges sharing an end meet nowhere else unless they leave it in the same
//! direction, where they overlap collinearly; otherwise the pair cuts neither edge and
//! makes no node (the hub is an end of both). So the sweep keeps each hub's edges in
//! lists of their own, which an edge of the same hub does not scan, and the pairs that
//! do need a look are found here by one exact angular sort around each hub: edges
//! leaving it in one direction. Under tracking (watching rings for self-contact) one
//! pair of each ring that ends two chains at the hub other than where it turns is kept
//! too: the ring visits the hub twice, which a comparison of that pair reports.

use super::build::{bbox_of, Bounds, Chain};
use super::self_contact::TrackedRings;
use crate::grid::{gap_above, Point};
use crate::predicates::{angle_cmp, cross};
use std::cmp::Ordering;

/// A vertex is a hub where at least this many chain ends meet. Below, the pairs there
/// cost the sweep less than the hub's own bookkeeping (a corner of a checkerboard is
/// the end of four chains).
pub(super) const HUB_MIN: usize = 16;

/// Not a hub's ([`HubEdge::hub`]).
pub(super) const NO_HUB: u32 = u32::MAX;

/// The edge of a chain that ends at a hub: its first edge or its last.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct HubEdge {
    /// The hub's number, or [`NO_HUB`].
    pub hub: u32,
    /// Whether the hub is the chain's first point (else its last).
    pub at_first: bool,
}

impl HubEdge {
    const NONE: HubEdge = HubEdge {
        hub: NO_HUB,
        at_first: false,
    };
}

/// Two chains whose edges at one hub must be compared though the sweep skips them:
/// `earlier` comes before `later` in the sweep's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct HubPair {
    pub later: u32,
    pub earlier: u32,
}

/// The hubs of one pass's chains.
#[derive(Debug, Default)]
pub(super) struct Hubs {
    /// Per chain, its edge at a hub (at most one: at its first point when both ends
    /// are hubs); empty when there is no hub.
    pub edge_of: Vec<HubEdge>,
    /// The pairs to compare anyway, sorted by `later`.
    pub pairs: Vec<HubPair>,
    /// The hubs, by number.
    pub stars: Vec<Star>,
}

/// A chain end, for counting ends at one point.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct End {
    at: Point,
    chain: u32,
    first: bool,
}

/// A chain's edge at a hub.
#[derive(Debug, Clone, Copy)]
pub(super) struct Spoke {
    pub chain: u32,
    /// The edge's direction away from the hub.
    dir: (i64, i64),
    bbox: Bounds,
}

/// A hub and its spokes, in angular order around it.
#[derive(Debug)]
pub(super) struct Star {
    at: Point,
    /// The box of all its spokes.
    bbox: Bounds,
    spokes: Vec<Spoke>,
}

/// The slot of `p` in a table of `2^bits` counters (a multiplicative hash).
#[inline]
fn slot(p: Point, bits: u32) -> usize {
    let h = (p.x as u64)
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .rotate_left(29)
        ^ (p.y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    (h.wrapping_mul(0x1656_67B1_9E37_79F9) >> (64 - bits)) as usize
}

impl Hubs {
    /// Whether no chain ends at a hub.
    pub(super) fn is_empty(&self) -> bool {
        self.edge_of.is_empty()
    }

    /// Chain `c`'s edge at a hub.
    #[inline]
    pub(super) fn edge(&self, c: usize) -> HubEdge {
        self.edge_of.get(c).copied().unwrap_or(HubEdge::NONE)
    }

    /// The hubs of `chains` (sorted by `x0`, over `pts`), and tracking (`track` given,
    /// saying which watched rings the merged segments run along) the pairs that report a
    /// watched ring visiting a hub twice.
    ///
    /// Chain ends are counted in a table of small saturating counters first: only the
    /// ends in slots reaching [`HUB_MIN`] are sorted, so an input without hubs pays one
    /// hash per chain end.
    pub(super) fn find(pts: &[Point], chains: &[Chain], track: Option<&TrackedRings>) -> Hubs {
        if chains.len() < HUB_MIN {
            return Hubs::default();
        }
        let ends = |c: &Chain| {
            [
                (pts[c.start as usize], true),
                (pts[c.end as usize - 1], false),
            ]
        };
        let bits = (4 * chains.len()).next_power_of_two().trailing_zeros();
        let mut counts = vec![0u8; 1 << bits];
        let mut heavy = false;
        for c in chains {
            for (at, _) in ends(c) {
                let n = &mut counts[slot(at, bits)];
                *n = n.saturating_add(1);
                heavy |= *n as usize >= HUB_MIN;
            }
        }
        if !heavy {
            return Hubs::default();
        }
        let mut found: Vec<End> = Vec::new();
        for (i, c) in chains.iter().enumerate() {
            for (at, first) in ends(c) {
                if counts[slot(at, bits)] as usize >= HUB_MIN {
                    found.push(End {
                        at,
                        chain: i as u32,
                        first,
                    });
                }
            }
        }
        drop(counts);
        found.sort_unstable();
        let mut hubs = Hubs {
            edge_of: vec![HubEdge::NONE; chains.len()],
            pairs: Vec::new(),
            stars: Vec::new(),
        };
        let mut hub = 0u32;
        for run in found.chunk_by(|a, b| a.at == b.at) {
            if run.len() < HUB_MIN {
                continue;
            }
            let at = run[0].at;
            let mut spokes: Vec<Spoke> = Vec::with_capacity(run.len());
            // Runs come in sweep order and a chain's first point precedes its last, so a
            // chain with hubs at both ends already has its first.
            for end in run {
                let c = end.chain as usize;
                if hubs.edge_of[c].hub != NO_HUB {
                    continue;
                }
                hubs.edge_of[c] = HubEdge {
                    hub,
                    at_first: end.first,
                };
                let ch = &chains[c];
                let other = if end.first {
                    pts[ch.start as usize + 1]
                } else {
                    pts[ch.end as usize - 2]
                };
                spokes.push(Spoke {
                    chain: end.chain,
                    dir: (other.x - at.x, other.y - at.y),
                    bbox: bbox_of(&[at.min(other), at.max(other)]),
                });
            }
            if spokes.is_empty() {
                // Every chain ending here has its spoke at an earlier hub.
                continue;
            }
            hubs.same_direction_pairs(&mut spokes);
            if let Some(tracked) = track {
                hubs.revisit_pairs(pts, chains, tracked, at, &spokes);
            }
            let bbox = spokes.iter().fold(spokes[0].bbox, |b, s| Bounds {
                x0: b.x0.min(s.bbox.x0),
                y0: b.y0.min(s.bbox.y0),
                x1: b.x1.max(s.bbox.x1),
                y1: b.y1.max(s.bbox.y1),
            });
            hubs.stars.push(Star {
                at,
                bbox,
                spokes: std::mem::take(&mut spokes),
            });
            hub += 1;
        }
        if hub == 0 {
            return Hubs::default();
        }
        hubs.pairs.sort_unstable();
        hubs
    }

    /// Calls `f` with the chain of every spoke of the hubs numbered below `below` whose
    /// box meets `b` and which may pass through `b`: where `b` holds no hub, only the
    /// spokes whose direction lies between the extreme directions of `b`'s corners seen
    /// from the hub (`b` is then within an angle below `π`, and a point of a spoke in
    /// `b` is one in those directions), found by binary search in the angular order.
    ///
    /// `b` is first grown by the grid's gap at its largest magnitude: every vertex is a
    /// hot pixel ([`super::hot_pixels::vertex_snaps`]), and a spoke passing through the
    /// open cell of a vertex in `b` (half a gap around it) must be compared with it too.
    pub(super) fn spokes_meeting(&self, b: Bounds, below: u32, mut f: impl FnMut(u32)) {
        let reach = [b.x0, b.y0, b.x1, b.y1]
            .map(|v| v.abs())
            .into_iter()
            .max()
            .unwrap_or(0);
        let g = gap_above(reach);
        let b = Bounds {
            x0: b.x0 - g,
            y0: b.y0 - g,
            x1: b.x1 + g,
            y1: b.y1 + g,
        };
        for star in self.stars.iter().take(below as usize) {
            if !star.bbox.meets(&b) {
                continue;
            }
            let h = star.at;
            let spokes = &star.spokes;
            let mut test = |range: &[Spoke]| {
                for s in range.iter().filter(|s| s.bbox.meets(&b)) {
                    f(s.chain);
                }
            };
            if b.x0 <= h.x && h.x <= b.x1 && b.y0 <= h.y && h.y <= b.y1 {
                test(spokes);
                continue;
            }
            let corners = [(b.x0, b.y0), (b.x1, b.y0), (b.x0, b.y1), (b.x1, b.y1)]
                .map(|(x, y)| (x - h.x, y - h.y));
            // The most clockwise and most counter-clockwise corners (the angle is below
            // `π`, so the turn between two corners says which is first).
            let turn = |u: (i64, i64), v: (i64, i64)| cross(u.0, u.1, v.0, v.1);
            let (mut lo, mut hi) = (corners[0], corners[0]);
            for &v in &corners[1..] {
                if turn(lo, v) < 0 {
                    lo = v;
                }
                if turn(hi, v) > 0 {
                    hi = v;
                }
            }
            let from = spokes.partition_point(|s| angle_cmp(s.dir, lo) == Ordering::Less);
            let to = spokes.partition_point(|s| angle_cmp(s.dir, hi) != Ordering::Greater);
            if angle_cmp(lo, hi) != Ordering::Greater {
                test(&spokes[from..to]);
            } else {
                // The range wraps past the direction of angle zero.
                test(&spokes[from..]);
                test(&spokes[..to]);
            }
        }
    }

    /// Every pair of spokes leaving their hub in one direction (exact angular order):
    /// they overlap along a line, and the comparison cuts them there.
    fn same_direction_pairs(&mut self, spokes: &mut [Spoke]) {
        spokes.sort_unstable_by(|s, t| angle_cmp(s.dir, t.dir));
        for group in spokes.chunk_by(|s, t| angle_cmp(s.dir, t.dir) == Ordering::Equal) {
            for (k, s) in group.iter().enumerate() {
                for t in &group[k + 1..] {
                    self.pairs.push(HubPair {
                        later: s.chain.max(t.chain),
                        earlier: s.chain.min(t.chain),
                    });
                }
            }
        }
    }

    /// For each watched ring with two chains ending at the hub `at` that are not the
    /// two sides of one turn of the ring ([`TrackedRings::revisit`]), one such pair:
    /// comparing it reports the ring as meeting itself, as comparing any of them would.
    /// A merged segment ends here for every tracked ring it runs along. A chain is a
    /// junction with at most two others, so the search ends within a few pairs.
    fn revisit_pairs(
        &mut self,
        pts: &[Point],
        chains: &[Chain],
        tracked: &TrackedRings,
        at: Point,
        spokes: &[Spoke],
    ) {
        // Each spoke under each watched ring it runs along: (tag, chain).
        let mut visits: Vec<(u32, u32)> = Vec::with_capacity(spokes.len());
        for s in spokes {
            let ch = &chains[s.chain as usize];
            match tracked.owners(s.chain as usize) {
                [] if ch.watch => visits.push((ch.tag, s.chain)),
                owners => visits.extend(owners.iter().map(|o| (o.tag, s.chain))),
            }
        }
        visits.sort_unstable();
        for ring in visits.chunk_by(|s, t| s.0 == t.0) {
            'ring: for (k, &(_, s)) in ring.iter().enumerate() {
                for &(_, t) in &ring[k + 1..] {
                    let (c, d) = (s as usize, t as usize);
                    if tracked.revisit((c, &chains[c]), (d, &chains[d]), at, pts) {
                        self.pairs.push(HubPair {
                            later: s.max(t),
                            earlier: s.min(t),
                        });
                        break 'ring;
                    }
                }
            }
        }
    }
}
