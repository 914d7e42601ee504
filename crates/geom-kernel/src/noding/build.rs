//! Monotone chains: every ring cut into maximal runs of edges that go one way in sweep
//! order and one way in y, stored in order of their first x for the sweeps.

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

/// What the chains of one ring share: the index of its first run and how many it has,
/// and whether copies of merged edges were left out of it (its chains then [`DERIVED`]).
#[derive(Clone, Copy)]
struct RingRuns {
    first: u32,
    count: u32,
    has_copies: bool,
}

/// Cuts every ring into monotone chains, sorted by `x0` for the sweeps, appending their
/// points to `pts` in that order: the sweep compares each chain with chains that started
/// just before it, whose points are then near its own in memory (in ring order, a grid's
/// neighbours in x are a row apart). The chains are found first, as runs of their
/// rings, and their points copied once they are sorted.
///
/// Only the runs (16 bytes) are kept while the rings are read; a chain record (64) is
/// made from its run once, in sorted order, into `chains` and `pts` sized exactly then
/// (`pts` with room for the first pass's fragments): grown by doubling they held twice
/// their size at their peak, and the peak of a call on many short chains (a coastline)
/// is here and in the first cuts.
///
/// With `shared`, the copies of merged identical edges are left out of their rings'
/// runs (a run ends before a copy) and each merged edge is a segment of its own, with
/// its copies' windings and a tag no ring has ([`super::shared`]); the chains of a
/// ring with copies are [`DERIVED`], since its runs no longer meet end to end.
#[inline(never)]
pub(super) fn build_chains(
    rings: &[RingInput<'_>],
    shared: Option<&SharedEdges>,
    pts: &mut Vec<Point>,
    chains: &mut Vec<Chain>,
) {
    // Room for two chains a ring (a square's count, and the most common one among many
    // small rings) and a few more for long rings.
    let total: usize = rings.iter().map(|r| r.pts.len()).sum();
    let mut runs: Vec<Run> = Vec::with_capacity(2 * rings.len() + total / 16);
    let mut of_ring: Vec<RingRuns> = Vec::with_capacity(rings.len());
    for (r, ring) in rings.iter().enumerate() {
        let p = ring.pts;
        let n = p.len();
        let first_chain = runs.len() as u32;
        let mut has_copies = false;
        if n >= 2 {
            has_copies = ring_runs(r, p, shared, &mut runs);
        }
        of_ring.push(RingRuns {
            first: first_chain,
            count: runs.len() as u32 - first_chain,
            has_copies,
        });
    }
    let merged = shared.map_or(&[][..], |s| &s.merged[..]);
    for k in 0..merged.len() {
        runs.push(Run {
            ring: MERGED,
            start: k as u32,
            points: 2,
            forward: true,
        });
    }
    let fresh = rings
        .iter()
        .map(|r| r.tag)
        .max()
        .unwrap_or(0)
        .saturating_add(1);
    // The chain of run `at`, its points not placed yet.
    let chain_of = |at: usize| -> Chain {
        let run = runs[at];
        if run.ring == MERGED {
            let m = merged[run.start as usize];
            return Chain {
                start: 0,
                end: 0,
                wind: m.wind,
                tag: fresh.saturating_add(run.start),
                watch: false,
                pos: DERIVED,
                count: 0,
                dirty: true,
                bbox: bbox_of(&[m.lo, m.hi]),
            };
        }
        let r = run.ring as usize;
        let (ring, p) = (&rings[r], rings[r].pts);
        let i = run.start as usize;
        let k = (i + run.points as usize - 1) % p.len();
        let (lo, hi) = if run.forward {
            (p[i], p[k])
        } else {
            (p[k], p[i])
        };
        let mut wind = [0; 2];
        wind[ring.operand] = if run.forward { 1 } else { -1 };
        let RingRuns {
            first,
            count,
            has_copies,
        } = of_ring[r];
        Chain {
            start: 0,
            end: 0,
            wind,
            tag: ring.tag,
            watch: ring.watch && !shared.is_some_and(|s| s.is_simple(r)),
            pos: if has_copies {
                DERIVED
            } else {
                at as u32 - first
            },
            count,
            dirty: true,
            bbox: bbox_of(&[lo, hi]),
        }
    };
    let keys: Vec<(i64, u32)> = (0..runs.len())
        .map(|at| (chain_of(at).bbox.x0, at as u32))
        .collect();
    let points: usize = runs.iter().map(|r| r.points as usize).sum();
    pts.reserve_exact(points + total / 4 + 16);
    chains.reserve_exact(runs.len());
    for at in sorted_by_x0(keys) {
        let at = at as usize;
        let run = runs[at];
        let mut ch = chain_of(at);
        let begin = pts.len();
        if run.ring == MERGED {
            let m = merged[run.start as usize];
            pts.extend([m.lo, m.hi]);
        } else {
            let p = rings[run.ring as usize].pts;
            let (i, points) = (run.start as usize, run.points as usize);
            // Ring points i ..= i + edges (cyclically), copied as one or two slices.
            if i + points <= p.len() {
                pts.extend_from_slice(&p[i..i + points]);
            } else {
                pts.extend_from_slice(&p[i..]);
                pts.extend_from_slice(&p[..i + points - p.len()]);
            }
            if !run.forward {
                pts[begin..].reverse();
            }
        }
        (ch.start, ch.end) = (begin as u32, pts.len() as u32);
        chains.push(ch);
    }
}

/// The runs of ring `r` (points `p`, at least two) pushed onto `runs`, starting at a
/// change of direction; whether copies of merged edges were left out of them.
fn ring_runs(r: usize, p: &[Point], shared: Option<&SharedEdges>, runs: &mut Vec<Run>) -> bool {
    let n = p.len();
    // The successor's index by a comparison: this runs once per vertex, where a `%`
    // (a division) would dominate.
    let succ = |i: usize| if i + 1 == n { 0 } else { i + 1 };
    let forward = |i: usize| p[i] < p[succ(i)];
    // Start at a change of direction, so no chain wraps around the ring's start.
    let Some(first) = (0..n).find(|&i| forward(i) != forward(if i == 0 { n - 1 } else { i - 1 }))
    else {
        return false;
    };
    let is_copy = |i: usize| shared.is_some_and(|s| s.is_copy(r, i));
    let mut has_copies = false;
    let mut i = first;
    let mut done = 0;
    while done < n {
        if is_copy(i) {
            has_copies = true;
            (i, done) = (succ(i), done + 1);
            continue;
        }
        let dir = forward(i);
        let mut k = i;
        let mut edges = 0;
        // Monotone in y too (horizontal edges go with either way), so the box of any
        // run of a chain's edges is the box of the run's two ends.
        let mut rising = 0i64;
        while done < n && forward(k) == dir && !is_copy(k) {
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
            edges += 1;
        }
        runs.push(Run {
            ring: r as u32,
            start: i as u32,
            points: edges as u32 + 1,
            forward: dir,
        });
        i = k;
    }
    has_copies
}

/// The order of the chains by `x0` (ties in their order): small keys sorted, not the
/// chains themselves, which a sort would move at every level.
pub(super) fn x0_order(chains: &[Chain]) -> impl Iterator<Item = u32> + '_ {
    sorted_by_x0(
        chains
            .iter()
            .enumerate()
            .map(|(i, c)| (c.bbox.x0, i as u32))
            .collect(),
    )
}

/// The indices of `(x0, index)` keys in order of `x0`, ties in index order.
fn sorted_by_x0(mut keys: Vec<(i64, u32)>) -> impl Iterator<Item = u32> {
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
