//! Monotone chains: every ring cut into maximal runs of edges that go one way in sweep
//! order and one way in y, stored in order of their first x for the sweeps.

use super::self_contact::{Owner, TrackedRings};
use super::shared::SharedEdges;
use super::RingInput;
use crate::bucket::{biased, sort_spread};
use crate::grid::Point;

/// Not a chain of the input (a fragment or what is left of a cut chain).
pub(super) const DERIVED: u32 = u32::MAX;

/// A closed box `x0 <= x <= x1`, `y0 <= y <= y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Bounds {
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
}

impl Bounds {
    /// Whether the two closed boxes have a point in common.
    #[inline]
    pub(super) fn meets(&self, other: &Bounds) -> bool {
        !(other.x0 > self.x1 || other.y0 > self.y1 || self.y0 > other.y1 || self.x0 > other.x1)
    }
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Chain {
    /// `pts[start..end]`, increasing in sweep order, at least two points.
    pub start: u32,
    pub end: u32,
    pub wind: [i32; 2],
    pub tag: u32,
    pub watch: bool,
    /// Its place among its ring's chains and their number ([`DERIVED`] when cut).
    pub pos: u32,
    pub count: u32,
    pub dirty: bool,
    pub bbox: Bounds,
}

/// The box of a run of a chain: monotone in x and y, so the box of its two ends.
pub(super) fn bbox_of(pts: &[Point]) -> Bounds {
    let (a, b) = (pts[0], pts[pts.len() - 1]);
    Bounds {
        x0: a.x,
        y0: a.y.min(b.y),
        x1: b.x,
        y1: a.y.max(b.y),
    }
}

/// The `ring` of a [`Run`] that is a merged edge (`start` its index among them).
const MERGED: u32 = u32::MAX;

/// A chain found in its ring, before its points are copied: `points` ring points from
/// `start` on (cyclically), read backwards unless `forward`.
#[derive(Clone, Copy)]
struct Run {
    ring: u32,
    start: u32,
    points: u32,
    forward: bool,
}

/// Cuts every ring into monotone chains, sorted by `x0` for the sweeps, appending their
/// points to `pts` in that order: the sweep compares each chain with chains that started
/// just before it, whose points are then near its own in memory (in ring order, a grid's
/// neighbours in x are a row apart). The chains are found first, as runs of their
/// rings, and their points copied once they are sorted.
///
/// With `shared`, the copies of merged identical edges are left out of their rings'
/// runs (a run is cut before and after a copy) and each merged edge is a segment of its
/// own, with its copies' windings and a tag no ring has ([`super::shared`]); the chains
/// of a ring with copies are [`DERIVED`], since its runs no longer meet end to end. The
/// chains of a ring with tracked copies, and the merged segments, get their owners
/// ([`super::self_contact`]): returned, by chain.
#[inline(never)]
pub(super) fn build_chains(
    rings: &[RingInput<'_>],
    shared: Option<&SharedEdges>,
    pts: &mut Vec<Point>,
    chains: &mut Vec<Chain>,
) -> TrackedRings {
    // Room for two chains a ring (a square's count, and the most common one among many
    // small rings) and a few more for long rings.
    let total: usize = rings.iter().map(|r| r.pts.len()).sum();
    let room = 2 * rings.len() + total / 16;
    // The chain's own `start` and `end` are set once its points are copied.
    let mut runs: Vec<Run> = Vec::with_capacity(room);
    let mut found: Vec<Chain> = Vec::with_capacity(room);
    let tracking = shared.filter(|s| s.tracks_copies());
    let mut tracked = TrackedRings::default();
    // With tracked copies: per found chain its owner (if any), per ring where its
    // unmerged chains' ends start and how many, per copy (by edge) its unmerged chain.
    let mut owner_of: Vec<Option<Owner>> = Vec::new();
    let mut ring_chains: Vec<(u32, u32)> = Vec::new();
    let mut copy_pos: Vec<u32> = Vec::new();
    if tracking.is_some() {
        ring_chains = vec![(0, 0); rings.len()];
        copy_pos = vec![u32::MAX; total];
    }
    let mut edge_base = 0usize;
    for (r, ring) in rings.iter().enumerate() {
        let p = ring.pts;
        let n = p.len();
        let base = edge_base;
        edge_base += n;
        if n < 2 {
            continue;
        }
        // The successor's index by a comparison: this runs once per vertex, where a `%`
        // (a division) would dominate.
        let succ = |i: usize| if i + 1 == n { 0 } else { i + 1 };
        let forward = |i: usize| p[i] < p[succ(i)];
        // Start at a change of direction, so no chain wraps around the ring's start.
        let Some(first) =
            (0..n).find(|&i| forward(i) != forward(if i == 0 { n - 1 } else { i - 1 }))
        else {
            continue;
        };
        let first_chain = found.len();
        let is_copy = |i: usize| shared.is_some_and(|s| s.is_copy(r, i));
        let tracks = tracking.is_some_and(|s| s.is_tracked(r));
        let ends_from = tracked.ends.len() as u32;
        let mut has_copies = false;
        let mut i = first;
        let mut done = 0;
        // The unmerged chain being cut at copies, by its number in the ring.
        let mut unmerged = 0u32;
        while done < n {
            let dir = forward(i);
            let mut k = i;
            // Monotone in y too (horizontal edges go with either way), so the box of any
            // run of a chain's edges is the box of the run's two ends.
            let mut rising = 0i64;
            while done < n && forward(k) == dir {
                let next = succ(k);
                debug_assert!(p[next] != p[k], "rings come without repeated points");
                let dy = (p[next].y - p[k].y).signum();
                if rising == 0 {
                    rising = dy;
                } else if dy != 0 && dy != rising {
                    break;
                }
                k = next;
                done += 1;
            }
            if tracks {
                tracked.ends.push([p[i], p[k]]);
            }
            // The unmerged chain `i..k` as runs between its copies.
            let mut a = i;
            while a != k {
                if is_copy(a) {
                    has_copies = true;
                    if tracks {
                        copy_pos[base + a] = unmerged;
                    }
                    a = succ(a);
                    continue;
                }
                let mut b = a;
                let mut edges = 0;
                while b != k && !is_copy(b) {
                    b = succ(b);
                    edges += 1;
                }
                let (lo, hi) = if dir { (p[a], p[b]) } else { (p[b], p[a]) };
                let mut wind = [0; 2];
                wind[ring.operand] = if dir { 1 } else { -1 };
                runs.push(Run {
                    ring: r as u32,
                    start: a as u32,
                    points: edges as u32 + 1,
                    forward: dir,
                });
                found.push(Chain {
                    start: 0,
                    end: 0,
                    wind,
                    tag: ring.tag,
                    watch: ring.watch && !shared.is_some_and(|s| s.is_simple(r)),
                    pos: (found.len() - first_chain) as u32,
                    count: 0,
                    dirty: true,
                    bbox: bbox_of(&[lo, hi]),
                });
                if tracking.is_some() {
                    owner_of.push(tracks.then_some(Owner {
                        tag: ring.tag,
                        first: ends_from,
                        count: 0,
                        pos: unmerged,
                    }));
                }
                a = b;
            }
            unmerged += 1;
            i = k;
        }
        if tracks {
            ring_chains[r] = (ends_from, unmerged);
            for o in owner_of[first_chain..].iter_mut().flatten() {
                o.count = unmerged;
            }
        }
        let count = (found.len() - first_chain) as u32;
        for c in &mut found[first_chain..] {
            c.count = count;
            if has_copies {
                c.pos = DERIVED;
            }
        }
    }
    if let Some(shared) = shared {
        let fresh = rings
            .iter()
            .map(|r| r.tag)
            .max()
            .unwrap_or(0)
            .saturating_add(1);
        for (k, m) in shared.merged.iter().enumerate() {
            runs.push(Run {
                ring: MERGED,
                start: k as u32,
                points: 2,
                forward: true,
            });
            found.push(Chain {
                start: 0,
                end: 0,
                wind: m.wind,
                tag: fresh.saturating_add(k as u32),
                watch: !shared.tracked_copies(k).is_empty(),
                pos: DERIVED,
                count: 0,
                dirty: true,
                bbox: bbox_of(&[m.lo, m.hi]),
            });
        }
    }
    if tracking.is_some() {
        tracked.owner_from.reserve(found.len() + 1);
        tracked.owner_from.push(0);
    }
    // Sized exactly once the chains are known (`pts` with room for the first pass's
    // fragments): grown by doubling they held twice their size at their peak.
    let points: usize = runs.iter().map(|r| r.points as usize).sum();
    pts.reserve_exact(points + total / 4 + 16);
    chains.reserve_exact(found.len());
    for at in x0_order(&found) {
        let run = runs[at as usize];
        let mut ch = found[at as usize];
        if let Some(shared) = tracking {
            if run.ring == MERGED {
                let from = tracked.owners.len();
                let copies = shared.tracked_copies(run.start as usize);
                tracked.owners.extend(copies.iter().map(|c| {
                    let (first, count) = ring_chains[c.ring as usize];
                    Owner {
                        tag: rings[c.ring as usize].tag,
                        first,
                        count,
                        pos: copy_pos[shared.edge_index(c.ring as usize, c.edge as usize)],
                    }
                }));
                tracked.owners[from..].sort_unstable_by_key(|o| o.tag);
            } else {
                tracked.owners.extend(owner_of[at as usize]);
            }
            tracked.owner_from.push(tracked.owners.len() as u32);
        }
        if run.ring == MERGED {
            let m = shared.map(|s| s.merged[run.start as usize]);
            let begin = pts.len();
            pts.extend(m.map(|m| [m.lo, m.hi]).into_iter().flatten());
            (ch.start, ch.end) = (begin as u32, pts.len() as u32);
            chains.push(ch);
            continue;
        }
        let p = rings[run.ring as usize].pts;
        let (i, points) = (run.start as usize, run.points as usize);
        // Ring points i ..= i + edges (cyclically), copied as one or two slices.
        let begin = pts.len();
        if i + points <= p.len() {
            pts.extend_from_slice(&p[i..i + points]);
        } else {
            pts.extend_from_slice(&p[i..]);
            pts.extend_from_slice(&p[..i + points - p.len()]);
        }
        if !run.forward {
            pts[begin..].reverse();
        }
        (ch.start, ch.end) = (begin as u32, pts.len() as u32);
        chains.push(ch);
    }
    tracked
}

/// The order of the chains by `x0` (ties in their order): small keys sorted, not the
/// chains themselves, which a sort would move at every level.
pub(super) fn x0_order(chains: &[Chain]) -> impl Iterator<Item = u32> + '_ {
    let mut keys: Vec<(i64, u32)> = chains
        .iter()
        .enumerate()
        .map(|(i, c)| (c.bbox.x0, i as u32))
        .collect();
    sort_spread(&mut keys, |&(x, _)| biased(x));
    keys.into_iter().map(|(_, i)| i)
}

/// Whether `p` is the common vertex of two consecutive chains of one ring, where the
/// ring turns back in sweep order: there the two meet by construction, not by contact.
pub(super) fn is_junction(c: &Chain, d: &Chain, p: Point, pts: &[Point]) -> bool {
    if c.tag != d.tag || c.pos == DERIVED || d.pos == DERIVED {
        return false;
    }
    let gap = c.pos.abs_diff(d.pos);
    if gap != 1 && gap + 1 != c.count {
        return false;
    }
    let ends = |k: &Chain| [pts[k.start as usize], pts[k.end as usize - 1]];
    ends(c).contains(&p) && ends(d).contains(&p)
}

/// How many of the points the chains reach: one past the last point of any chain.
pub(super) fn points_of(chains: &[Chain]) -> usize {
    chains.iter().map(|c| c.end as usize).max().unwrap_or(0)
}
