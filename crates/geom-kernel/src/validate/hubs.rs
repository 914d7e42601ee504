//! Points where many rings meet at a vertex (the apex of a fan of wedges), settled at
//! once instead of edge pair by edge pair.
//!
//! Two edges that both end at a point `p` and leave it in different directions meet
//! only at `p`, so all that the pair test of [`super::meetings`] can find for them is
//! whether their rings pass through each other there. When every ring at `p` visits it
//! once and no two of their edges leave it in one direction, that is a question about
//! the cyclic order of the edges around `p`: ring `r` crosses ring `s` at `p` exactly
//! when one of `s`'s two edges lies strictly inside the turn between `r`'s and the other
//! outside (`cross_at`'s sector test), that is, when their pairs of ends interleave
//! around `p`. No two interleave exactly when the ring labels read around `p` nest like
//! brackets, which one stack decides after one angular sort: `O(k log k)` for `k` rings
//! instead of the `k²` pairs of edges whose boxes all meet at `p`. A point that fails
//! any of these conditions is left to the pair test, which reports what is wrong there
//! exactly as before.
//!
//! The rings that touch at a settled point without crossing are handed to the interior
//! connectivity rule, which links every ring at a point of its polygon to one node for
//! that point: one ring of each polygon paired with each of the polygon's other rings
//! there gives the same links as every pair.

use super::exact::{angle_cmp, P};
use super::meetings::Touch;
use super::rings::Read;
use std::cmp::Ordering;

/// From this many rings at one point, the point is settled here; below, its pairs of
/// edges are few and the pair test is as cheap.
const HUB_RINGS: usize = 8;

/// No settled point at an edge's end.
pub(crate) const NO_HUB: u32 = u32::MAX;

/// The settled points and the touches found there.
#[derive(Debug, Default)]
pub(crate) struct Hubs {
    /// The settled points' bit patterns, sorted: a point's index is its hub number.
    keys: Vec<[u64; 2]>,
    /// Rings of one polygon that touch at a settled point.
    pub touches: Vec<Touch>,
}

/// A point's bit pattern: equal points are equal bits in the validator.
fn key(p: P) -> [u64; 2] {
    [p[0].to_bits(), p[1].to_bits()]
}

impl Hubs {
    /// The hub number of `p`, or [`NO_HUB`] when no settled point is there.
    pub(crate) fn at(&self, p: P) -> u32 {
        if self.keys.is_empty() {
            return NO_HUB;
        }
        self.keys
            .binary_search(&key(p))
            .map_or(NO_HUB, |i| i as u32)
    }
}

/// A ring's visit of a point: the ring (index into [`Read::rings`]) and the vertex.
#[derive(Debug, Clone, Copy)]
struct Visit {
    key: [u64; 2],
    ring: u32,
    vertex: u32,
}

/// The points at least [`HUB_RINGS`] ring vertices share, settled where the conditions
/// of the module's text hold.
pub(crate) fn settle(read: &Read) -> Hubs {
    let mut hubs = Hubs::default();
    #[cfg(test)]
    if tests::OFF.with(std::cell::Cell::get) {
        return hubs;
    }
    for run in crowded_points(read).chunk_by(|a, b| a.key == b.key) {
        if run.len() >= HUB_RINGS && settles(read, run) {
            hubs.keys.push(run[0].key);
            touches_at(read, run, &mut hubs.touches);
        }
    }
    hubs
}

/// The visits of the points that [`HUB_RINGS`] or more vertices might share, sorted by
/// point then ring: a count per hash bucket first, so that the usual input (no point
/// shared that often) is two passes over its vertices and no sort.
fn crowded_points(read: &Read) -> Vec<Visit> {
    let total: usize = read.rings.iter().map(|r| r.len()).sum();
    if total < HUB_RINGS {
        return Vec::new();
    }
    let bits = usize::BITS - (2 * total).leading_zeros();
    let bucket = |k: [u64; 2]| {
        let h = (k[0] ^ k[1].rotate_left(29)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        (h >> (64 - bits)) as usize
    };
    let mut counts = vec![0u8; 1 << bits];
    for ring in &read.rings {
        for &p in &ring.pts {
            let c = &mut counts[bucket(key(p))];
            *c = c.saturating_add(1);
        }
    }
    let mut visits = Vec::new();
    for (r, ring) in read.rings.iter().enumerate() {
        for (i, &p) in ring.pts.iter().enumerate() {
            let k = key(p);
            if usize::from(counts[bucket(k)]) >= HUB_RINGS {
                visits.push(Visit {
                    key: k,
                    ring: r as u32,
                    vertex: i as u32,
                });
            }
        }
    }
    visits.sort_unstable_by_key(|v| (v.key, v.ring, v.vertex));
    visits
}

/// One end of an edge at a hub: where the edge goes and whose ring it is.
#[derive(Debug, Clone, Copy)]
struct End {
    to: P,
    ring: u32,
}

/// Whether the point of `run` (its visits, sorted by ring) is settled: each ring there
/// once, no two edges leaving in one direction, and no two rings crossing.
fn settles(read: &Read, run: &[Visit]) -> bool {
    if run.windows(2).any(|w| w[0].ring == w[1].ring) {
        return false;
    }
    let center = read.rings[run[0].ring as usize].point(run[0].vertex as usize);
    let mut ends = Vec::with_capacity(2 * run.len());
    for v in run {
        let ring = &read.rings[v.ring as usize];
        let i = v.vertex as usize;
        for to in [ring.point(i + ring.len() - 1), ring.point(i + 1)] {
            ends.push(End { to, ring: v.ring });
        }
    }
    ends.sort_unstable_by(|a, b| angle_cmp(center, a.to, b.to));
    if ends
        .windows(2)
        .any(|w| angle_cmp(center, w[0].to, w[1].to) == Ordering::Equal)
    {
        return false;
    }
    // Read around the point, a ring's second end must close the innermost open ring:
    // otherwise two rings' ends interleave, and those rings cross here.
    let mut open: Vec<u32> = Vec::with_capacity(run.len());
    for end in &ends {
        if open.last() == Some(&end.ring) {
            open.pop();
        } else {
            open.push(end.ring);
        }
    }
    open.is_empty()
}

/// The touches at a settled point between rings of one polygon: the polygon's first
/// ring there with each other one.
fn touches_at(read: &Read, run: &[Visit], touches: &mut Vec<Touch>) {
    let point = read.rings[run[0].ring as usize].point(run[0].vertex as usize);
    let mut rings: Vec<(usize, u32)> = run
        .iter()
        .map(|v| (read.rings[v.ring as usize].polygon, v.ring))
        .collect();
    rings.sort_unstable();
    for group in rings.chunk_by(|a, b| a.0 == b.0) {
        for &(_, other) in &group[1..] {
            touches.push(Touch {
                point,
                rings: [group[0].1, other],
            });
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::{meetings, rings, validate_with, ProblemKind, ValidateOptions};
    use crate::layout::RingsView;
    use std::cell::Cell;
    use std::f64::consts::TAU;

    thread_local! {
        /// Set: no point is settled, every pair goes to the pair test (the reference).
        pub(in super::super) static OFF: Cell<bool> = const { Cell::new(false) };
    }

    /// Flat rings: coordinates, ring offsets, polygon offsets.
    #[derive(Default)]
    struct Flat {
        coords: Vec<[f64; 2]>,
        rings: Vec<i64>,
        polygons: Vec<i64>,
    }

    impl Flat {
        fn new() -> Flat {
            Flat {
                rings: vec![0],
                polygons: vec![0],
                ..Flat::default()
            }
        }

        /// A polygon of `rings` (shell first).
        fn polygon(&mut self, rings: &[Vec<[f64; 2]>]) {
            for ring in rings {
                self.coords.extend_from_slice(ring);
                self.rings.push(self.coords.len() as i64);
            }
            self.polygons.push(self.rings.len() as i64 - 1);
        }

        fn view(&self) -> RingsView<'_> {
            RingsView {
                coords: &self.coords,
                ring_offsets: &self.rings,
                polygon_offsets: &self.polygons,
            }
        }
    }

    /// The wedge from the origin between the directions `from` and `to` (radians,
    /// counter-clockwise), of radius `r`.
    fn wedge(from: f64, to: f64, r: f64) -> Vec<[f64; 2]> {
        vec![
            [0.0, 0.0],
            [r * from.cos(), r * from.sin()],
            [r * to.cos(), r * to.sin()],
        ]
    }

    /// (pairs examined, problems) of `flat`, with or without settling.
    fn run(flat: &Flat, settle: bool) -> (usize, Vec<(ProblemKind, usize, Option<usize>)>) {
        OFF.with(|o| o.set(!settle));
        let mut problems = Vec::new();
        let read = rings::read(&flat.view(), false, false, &mut problems).unwrap();
        let examined = meetings::find(&read, &mut problems).examined;
        let report = validate_with(&flat.view(), &ValidateOptions::default()).unwrap();
        OFF.with(|o| o.set(false));
        let mut found: Vec<_> = report
            .problems
            .iter()
            .map(|p| {
                // Which ring closes a cycle depends on the order touches come in.
                let ring = (p.kind != ProblemKind::DisconnectedInterior).then_some(p.ring);
                (p.kind, p.polygon, ring.flatten())
            })
            .collect();
        found.sort_by_key(|&(k, p, r)| (p, r, k as u8));
        (examined, found)
    }

    /// The answer of a fan's difference: every other wedge of `n`, one polygon each,
    /// all touching at the apex. Valid; its spokes' boxes all meet at the apex, so the
    /// pair test sees about `n² / 8` pairs, settling about three per wedge.
    #[test]
    fn a_fan_of_wedges_is_settled_at_its_apex_in_few_pairs() {
        let n = 600;
        let mut flat = Flat::new();
        let mut next = crate::test_rng::uniform(3);
        let angle = |k: usize, j: i64| (k as f64 + (j - 50) as f64 / 200.0) * TAU / n as f64;
        let jitter: Vec<i64> = (0..n).map(|_| next(101)).collect();
        for k in (0..n).step_by(2) {
            let (from, to) = (angle(k, jitter[k]), angle(k + 1, jitter[k + 1]));
            flat.polygon(&[wedge(from, to, 1.0)]);
        }
        let (settled, found) = run(&flat, true);
        let (pairwise, reference) = run(&flat, false);
        assert_eq!(found, vec![]);
        assert_eq!(reference, vec![]);
        let edges = 3 * n / 2;
        assert!(settled <= 3 * edges, "{settled} pairs for {edges} edges");
        assert!(pairwise > 20 * edges, "{pairwise} pairs for {edges} edges");
    }

    /// Random fans around one apex: wedges between a few shared directions (so edges
    /// leave the apex together), overlapping or not, one polygon each or shells with
    /// wedge holes, some rings visiting the apex twice: the problems found are those of
    /// the pair test, point for point.
    #[test]
    fn settled_hubs_find_what_the_pair_test_finds() {
        let mut next = crate::test_rng::uniform(11);
        let mut settled_some = 0;
        for case in 0..300 {
            let directions = [64, 97, 200][case % 3];
            let dir = |d: i64| d as f64 * TAU / directions as f64;
            let mut flat = Flat::new();
            let wedges = 8 + next(24) as usize;
            let mut at = next(directions);
            for _ in 0..wedges {
                // mostly disjoint wedges in turn, sometimes a step back (an overlap)
                let back = if next(40) == 0 { 1 + next(2) } else { 0 };
                let from = at - back;
                let to = from + 1 + next(2);
                // now and then the next wedge leaves along this one's last edge
                at = to + i64::from(next(30) != 0);
                let r = 1.0 + next(3) as f64;
                match next(40) {
                    0..=2 => {
                        // a shell with a wedge hole touching it at the apex
                        let shell = wedge(dir(from), dir(to + 2), 8.0);
                        let mut hole = wedge(dir(from + 1), dir(to + 1), 2.0);
                        hole.reverse();
                        flat.polygon(&[shell, hole]);
                        at += 2;
                    }
                    3 => {
                        // a bow tie through the apex: one ring visiting it twice
                        let mut ring = wedge(dir(from), dir(to), r);
                        ring.extend(wedge(
                            dir(from + directions / 2),
                            dir(to + directions / 2),
                            r,
                        ));
                        flat.polygon(&[ring]);
                    }
                    _ => flat.polygon(&[wedge(dir(from), dir(to), r)]),
                }
            }
            let (_, found) = run(&flat, true);
            let (_, reference) = run(&flat, false);
            assert_eq!(found, reference, "case {case}");
            let mut problems = Vec::new();
            let read = rings::read(&flat.view(), false, false, &mut problems).unwrap();
            settled_some += usize::from(!super::settle(&read).keys.is_empty());
        }
        assert!(settled_some > 30, "{settled_some} of 300 settled");
    }
}
