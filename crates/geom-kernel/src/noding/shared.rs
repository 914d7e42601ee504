//! Identical edges merged before the sweep: an edge that two or more rings run along
//! (a border of neighbouring cells or parcels, in either direction) enters the noder
//! once, as a segment carrying the windings of all its copies.
//!
//! Why the answer cannot change: two copies of one segment are compared in the sweep
//! only to learn that they meet at both ends (which makes both ends nodes, so each copy
//! becomes pieces of its own), and every other edge meets each copy exactly as it meets
//! the others, so every copy is cut at the same points. The copies' pieces coincide and
//! [`crate::arrangement::Arrangement::sweep_order`] adds their windings (dropping them
//! where they cancel): the one merged segment, cut at those points, gives those pieces.
//! The only test that reads which ring an edge comes from is the vertex snap's
//! exemption of a ring's own neighbouring edges ([`super::hot_pixels::vertex_snaps`]):
//! a merged segment has a tag of its own, so it is snapped against every edge with a
//! common end, as at least one of its copies was (the copies' rings are distinct, so
//! any edge is of another ring than one of them). Copies of one ring are left alone.
//!
//! A ring watched for self-contact (input whose rings are not known to be simple) would
//! lose the contacts of its other edges with a merged copy, which the sweep reports
//! under the merged segment's tag. A watched ring proven simple on its own
//! ([`strictly_convex`]: every turn one way and one turn in all, as the cells of a grid
//! or a mesh are) is no longer watched; the others keep their copies' places
//! ([`SharedEdges::tracked_copies`]), and the sweep reports their contacts with the
//! merged segments as the ring's own ([`super::self_contact`]).
//!
//! Finding them: a count of edges per slot of a small table, by a hash of the edge's
//! two ends that ignores direction, decides cheaply whether identical edges are common
//! (many second arrivals in a slot); only then are the edges in slots hit twice sorted
//! by their ends and equal runs merged. Inputs without shared edges pay one hash per
//! vertex and one byte increment per edge, and inputs of a few rings nothing.

use super::RingInput;
use crate::bucket::sort_spread;
use crate::grid::Point;
use crate::predicates::orient;
use std::cmp::Ordering;

/// Inputs of fewer rings are not searched: shared edges are borders between rings, and
/// a few large rings (circles, coastlines) would pay the count for nothing.
const MIN_RINGS: usize = 8;

/// The search goes on to the sort when at least this fraction (as `1 / n`) of the
/// edges landed in an occupied slot: the table has four slots an edge, so distinct
/// edges alone fill about an eighth of the second arrivals, and a layer whose borders
/// are all shared has half its edges arriving second.
const HITS_PER_EDGE: usize = 4;

/// One identical-edge group, merged: its two ends in sweep order and the windings of all
/// its copies summed (`+1` for a copy run from `lo` to `hi`, `-1` the other way).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct MergedEdge {
    pub lo: Point,
    pub hi: Point,
    pub wind: [i32; 2],
}

/// The input's identical edges: which ring edges are copies (left out of their rings'
/// chains) and the merged segments that stand for them.
pub(super) struct SharedEdges {
    /// Per ring, the index of its first edge among all the rings' edges (edge `i` of a
    /// ring runs from its point `i` to the next).
    first_edge: Vec<u32>,
    /// Per edge (by that index), whether it is a copy of a merged edge.
    copy: Vec<bool>,
    /// Per ring, whether it was watched and is proven simple (no longer watched).
    simple: Vec<bool>,
    /// Per ring, whether it is watched, not proven simple, and has copies (tracked).
    tracked_ring: Vec<bool>,
    pub merged: Vec<MergedEdge>,
    /// Merged edge `k`'s copies in rings still watched (tracked):
    /// `tracked[tracked_from[k]..tracked_from[k + 1]]`, by ring. Empty when no merged
    /// edge has a copy in a tracked ring.
    tracked_from: Vec<u32>,
    tracked: Vec<TrackedCopy>,
}

/// A copy of a merged edge in a tracked ring: the ring and the edge's index in it (edge
/// `i` runs from the ring's point `i` to the next).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct TrackedCopy {
    pub ring: u32,
    pub edge: u32,
}

impl SharedEdges {
    /// The identical edges of `rings` worth merging, or `None` when they are too few to
    /// search for (module docs). With `track`, watched rings are watched for
    /// self-contact: the copies in those not proven simple are kept as tracked copies.
    pub(super) fn find(rings: &[RingInput<'_>], track: bool) -> Option<SharedEdges> {
        if rings.len() < MIN_RINGS {
            return None;
        }
        let mut first_edge = Vec::with_capacity(rings.len() + 1);
        let mut edges = 0usize;
        for ring in rings {
            first_edge.push(edges as u32);
            edges += ring.pts.len();
        }
        if edges >= u32::MAX as usize {
            return None;
        }
        let bits = (4 * edges).next_power_of_two().trailing_zeros().max(4);
        let mut slots = vec![0u8; 1 << bits];
        let mut hits = 0usize;
        for_each_edge(rings, bits, |_, _, _, slot| {
            let count = &mut slots[slot];
            hits += usize::from(*count != 0);
            *count = count.saturating_add(1);
        });
        if hits * HITS_PER_EDGE < edges {
            return None;
        }
        let mut candidates: Vec<Candidate> = Vec::with_capacity(2 * hits);
        for_each_edge(rings, bits, |ring, edge, (p, q), slot| {
            if slots[slot] >= 2 {
                candidates.push(Candidate {
                    slot: slot as u32,
                    lo: p.min(q),
                    hi: p.max(q),
                    ring: ring as u32,
                    edge: first_edge[ring] + edge as u32,
                });
            }
        });
        drop(slots);
        // By slot first: a copy's slot is its edge's, and the slots spread the keys
        // evenly where the ends' coordinates pile on a few rows and columns (a grid).
        sort_spread(&mut candidates, |c| u64::from(c.slot));
        let mut copy = vec![false; edges];
        let mut merged = Vec::new();
        let (mut tracked_from, mut tracked) = (vec![0u32], Vec::new());
        // Per ring: not yet looked at, not watched or proven simple, or watched and not
        // proven (tracked).
        let (unknown, proven, watched) = (0u8, 1u8, 2u8);
        let mut state = vec![unknown; rings.len()];
        let mut is_tracked = |r: usize| {
            if state[r] == unknown {
                let ring = &rings[r];
                state[r] = if !(track && ring.watch) || strictly_convex(ring.pts) {
                    proven
                } else {
                    watched
                };
            }
            state[r] == watched
        };
        for group in candidates.chunk_by(|a, b| (a.lo, a.hi) == (b.lo, b.hi)) {
            // Sorted by ring within the group: distinct rings differ from their neighbour.
            if group.len() < 2 || group.windows(2).any(|w| w[0].ring == w[1].ring) {
                continue;
            }
            let mut wind = [0; 2];
            for c in group {
                let r = c.ring as usize;
                let ring = &rings[r];
                let i = c.edge - first_edge[r];
                wind[ring.operand] += if ring.pts[i as usize] == c.lo { 1 } else { -1 };
                copy[c.edge as usize] = true;
                if is_tracked(r) {
                    tracked.push(TrackedCopy {
                        ring: c.ring,
                        edge: i,
                    });
                }
            }
            tracked_from.push(tracked.len() as u32);
            merged.push(MergedEdge {
                lo: group[0].lo,
                hi: group[0].hi,
                wind,
            });
        }
        if tracked.is_empty() {
            tracked_from = Vec::new();
        }
        let simple = rings
            .iter()
            .zip(&state)
            .map(|(ring, &st)| track && ring.watch && st == proven)
            .collect();
        // A ring is looked at only when one of its edges merges.
        let tracked_ring = state.iter().map(|&st| st == watched).collect();
        (!merged.is_empty()).then_some(SharedEdges {
            first_edge,
            copy,
            simple,
            tracked_ring,
            merged,
            tracked_from,
            tracked,
        })
    }

    /// Merged edge `k`'s copies in rings watched for self-contact and not proven simple,
    /// by ring.
    #[inline]
    pub(super) fn tracked_copies(&self, k: usize) -> &[TrackedCopy] {
        match self.tracked_from.get(k..k + 2) {
            Some(&[from, to]) => &self.tracked[from as usize..to as usize],
            _ => &[],
        }
    }

    /// Whether some merged edge has a copy in a tracked ring.
    #[inline]
    pub(super) fn tracks_copies(&self) -> bool {
        !self.tracked.is_empty()
    }

    /// Whether ring `ring`, watched in the input, is proven simple here (and so need not
    /// be watched).
    #[inline]
    pub(super) fn is_simple(&self, ring: usize) -> bool {
        self.simple[ring]
    }

    /// Whether ring `ring` is watched, not proven simple, and has copies: tracked.
    #[inline]
    pub(super) fn is_tracked(&self, ring: usize) -> bool {
        self.tracked_ring[ring]
    }

    /// Edge `i` of ring `ring`'s index among all the rings' edges.
    #[inline]
    pub(super) fn edge_index(&self, ring: usize, i: usize) -> usize {
        self.first_edge[ring] as usize + i
    }

    /// Whether edge `i` of ring `ring` is a copy of a merged edge.
    #[inline]
    pub(super) fn is_copy(&self, ring: usize, i: usize) -> bool {
        self.copy[self.first_edge[ring] as usize + i]
    }
}

/// An edge in a slot hit twice: its slot, its ends in sweep order, its ring and its
/// index among all edges. Ordered by slot and ends first, so a sort puts identical
/// edges together.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Candidate {
    slot: u32,
    lo: Point,
    hi: Point,
    ring: u32,
    edge: u32,
}

/// Calls `f(ring, i, (p, q), slot)` for edge `i` (from `p` to `q`) of every ring, `slot` its place in a table of `2^bits` by a hash of its
/// ends that does not depend on the direction.
#[inline]
fn for_each_edge(
    rings: &[RingInput<'_>],
    bits: u32,
    mut f: impl FnMut(usize, usize, (Point, Point), usize),
) {
    // Each end mixed alone and the two added, so both directions of an edge land in one
    // slot; the sum through SplitMix64's finalizer (Steele, Lea and Flood, OOPSLA 2014).
    // A multiplication alone carries bits only upwards, and grid coordinates often end
    // in dozens of zero bits (integers on a power-of-two scale): without the shifts down
    // a grid's edges fill a few hundred slots.
    let mix = |p: Point| {
        (p.x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (p.y as u64)
                .wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
                .rotate_left(32)
    };
    let slot_of = |sum: u64| {
        let z = (sum ^ (sum >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        let z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> (64 - bits)) as usize
    };
    for (r, ring) in rings.iter().enumerate() {
        let pts = ring.pts;
        if pts.len() < 2 {
            continue;
        }
        let mut prev = (pts[pts.len() - 1], mix(pts[pts.len() - 1]));
        let last = pts.len() - 1;
        for (i, &p) in pts.iter().enumerate() {
            let h = mix(p);
            // Edge `i - 1` ends at `p`; the ring's last edge (from the last point back to
            // the first) comes first, as edge `last`.
            let edge = if i == 0 { last } else { i - 1 };
            f(r, edge, (prev.0, p), slot_of(prev.1.wrapping_add(h)));
            prev = (p, h);
        }
    }
}

/// Whether the ring is a strictly convex polygon, hence simple: every three consecutive
/// vertices turn the same way (never straight on), and the ring changes direction in
/// sweep order exactly twice. The direction then turns monotonically, and passes the
/// two vertical directions (between forward and backward in `(x, y)` order) once each:
/// it turns once in all, and a closed curve turning one way once in all is convex and
/// simple (its turning number is one).
pub(super) fn strictly_convex(pts: &[Point]) -> bool {
    let n = pts.len();
    if n < 3 {
        return false;
    }
    let turn = orient(pts[n - 1], pts[0], pts[1]);
    if turn == Ordering::Equal {
        return false;
    }
    let mut changes = 0;
    let mut was_forward = pts[n - 1] < pts[0];
    for i in 0..n {
        let (p, q) = (pts[i], pts[if i + 1 == n { 0 } else { i + 1 }]);
        let forward = p < q;
        changes += usize::from(forward != was_forward);
        was_forward = forward;
        if i > 0 && orient(pts[i - 1], p, q) != turn {
            return false;
        }
    }
    changes == 2
}
