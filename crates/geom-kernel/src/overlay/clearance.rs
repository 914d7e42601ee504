//! Clearance: whether an answer's edges keep clear of each other by more than a rounding,
//! so that restoring input vertices ([`super::originals`]) cannot change how they meet.
//!
//! The local check ([`super::nearby`]) compares, for every pair of an edge at a restored
//! vertex and an edge whose box comes within a unit of it, the orientation signs of each
//! end of one against the other, on the grid and restored. A restored vertex moves by at
//! most half a unit per axis (the fitted grid rounds to the nearest point), so two
//! conditions, read on the grid points alone, say that no such sign can differ:
//!
//! - **No near pair but neighbours.** Two edges of the answer whose boxes come within
//!   [`NEAR`] units of each other (per axis) are consecutive edges of one ring. Then every
//!   pair the check reads shares a vertex, and of its tests only the turn at that vertex
//!   remains (the others read the shared point against its own edge, and are skipped).
//! - **Every turn is clear.** At every vertex `b` between `a` and `c`, with `u = b - a`
//!   and `v = c - a`, `|u × v| > |u|₁ + |v|₁ + 2`. Moving the three points by at most half
//!   a unit per axis changes `u` and `v` by `du`, `dv` of at most one unit per axis, and
//!   `(u + du) × (v + dv) - u × v = u × dv + du × v + du × dv`, whose magnitude is at most
//!   `|u|₁ + |v|₁ + 2`: the sign of the turn cannot change in any state between the two
//!   (nor is it ever zero, so the collinear box test never runs).
//!
//! Orientation signs are the same in grid units as in `f64` (each axis is scaled by a
//! positive unit), so these integer bounds hold for the restored `f64` points.
//!
//! The near pairs are found as the noder finds contacts: the answer's rings are cut into
//! monotone chains (all edges forward or backward in x, and up or down in y), whose run
//! of edges has the box of its two ends. Within a chain, edges two or more apart are
//! separated, along both axes, by the edges between them; so where every edge is at
//! least [`SHORT`] units long along its longer axis, only consecutive edges of a chain
//! are near. Pairs of chains whose boxes are near are bisected down to their edges. Any
//! near pair that is not a pair of neighbours, a turn that is not clear, a short edge, or
//! a search past its budget, and [`clear`] says no: the local check then runs.

use super::nearby::GridBox;
use crate::grid::Point;

/// Boxes whose gap along both axes is at most this many units are near (the local check
/// reads pairs within one unit; two leaves a unit to spare).
const NEAR: i64 = 2;

/// The shortest edge, along its longer axis, that separates its chain's neighbours by
/// more than [`NEAR`].
const SHORT: i64 = 2 * NEAR;

/// Box tests of the chain-pair bisection per answer point, before it gives up.
const BUDGET: usize = 16;

/// One ring of the answer: the flat indices `start..end` of its points.
#[derive(Debug, Clone, Copy)]
struct Ring {
    start: usize,
    end: usize,
}

impl Ring {
    /// Point `k` of the ring, where `end` is the start again (the closing edge's end).
    fn point(&self, points: &[Point], k: usize) -> Point {
        points[if k == self.end { self.start } else { k }]
    }

    /// Whether edges `e` and `f` (by start index) are consecutive in the ring.
    fn neighbours(&self, e: usize, f: usize) -> bool {
        let last = self.end - 1;
        e + 1 == f || f + 1 == e || (e.min(f) == self.start && e.max(f) == last)
    }
}

/// A run of edges `from..to` of a ring (by start index) monotone in x and in y: its
/// points `from..=to` lie in the box of the two ends.
#[derive(Debug, Clone, Copy)]
struct Chain {
    ring: Ring,
    from: usize,
    to: usize,
    bounds: GridBox,
}

impl Chain {
    fn new(ring: Ring, points: &[Point], from: usize, to: usize) -> Chain {
        Chain {
            ring,
            from,
            to,
            bounds: GridBox::of(ring.point(points, from), ring.point(points, to)),
        }
    }
}

/// Whether the gap between the boxes is at most [`NEAR`] along both axes.
fn near(b: &GridBox, o: &GridBox) -> bool {
    b.grown(NEAR).meets(o)
}

/// Whether the turn `a → b → c` keeps its sign however each point moves by at most
/// half a unit per axis (see the module's text).
#[inline]
fn clear_turn(a: Point, b: Point, c: Point) -> bool {
    let (ux, uy) = (i128::from(b.x - a.x), i128::from(b.y - a.y));
    let (vx, vy) = (i128::from(c.x - a.x), i128::from(c.y - a.y));
    let turn = ux * vy - uy * vx;
    turn.abs() > ux.abs() + uy.abs() + vx.abs() + vy.abs() + 2
}

/// The sign of an edge's step along one axis.
#[inline]
fn step(d: i64) -> i8 {
    d.signum() as i8
}

/// Whether no vertex of the answer (rings `ring_offsets` over the grid points `points`)
/// moved by at most half a unit per axis can change a sign the local check reads (see
/// the module's text). `false` says only that this was not shown.
///
/// For example (crate-private, so run as the unit test below rather than as a doctest):
///
/// ```text
/// // a triangle with long edges and wide turns is clear; one with a vertex a unit
/// // from the opposite edge is not
/// assert!(clear(&[0, 3], &[p(0, 0), p(100, 0), p(50, 80)]));
/// assert!(!clear(&[0, 3], &[p(0, 0), p(100, 0), p(50, 1)]));
/// ```
pub(crate) fn clear(ring_offsets: &[i64], points: &[Point]) -> bool {
    let mut chains = Vec::new();
    for w in ring_offsets.windows(2) {
        let ring = Ring {
            start: w[0] as usize,
            end: w[1] as usize,
        };
        if ring.end < ring.start + 3 || ring.end > points.len() {
            return false;
        }
        let pts = &points[ring.start..ring.end];
        let n = pts.len();
        let (mut sx, mut sy) = (0i8, 0i8);
        let mut from = ring.start;
        for j in 0..n {
            let (a, b, c) = (pts[(j + n - 1) % n], pts[j], pts[(j + 1) % n]);
            let (dx, dy) = (c.x - b.x, c.y - b.y);
            if dx.abs().max(dy.abs()) < SHORT || !clear_turn(a, b, c) {
                return false;
            }
            let (ex, ey) = (step(dx), step(dy));
            if (sx != 0 && ex != 0 && ex != sx) || (sy != 0 && ey != 0 && ey != sy) {
                chains.push(Chain::new(ring, points, from, ring.start + j));
                from = ring.start + j;
                (sx, sy) = (ex, ey);
            } else {
                sx = if sx == 0 { ex } else { sx };
                sy = if sy == 0 { ey } else { sy };
            }
        }
        chains.push(Chain::new(ring, points, from, ring.end));
    }
    chains.sort_unstable_by_key(|c| c.bounds.x0);
    let mut budget = BUDGET * points.len() + 64;
    let mut stack = Vec::new();
    for (i, c) in chains.iter().enumerate() {
        for d in chains[i + 1..]
            .iter()
            .take_while(|d| d.bounds.x0 - NEAR <= c.bounds.x1)
        {
            if near(&c.bounds, &d.bounds) {
                stack.push((*c, *d));
                if !apart_but_neighbours(points, &mut stack, &mut budget) {
                    return false;
                }
            }
        }
    }
    true
}

/// Bisects the chain pairs on `stack` down to their edges: whether every pair of edges
/// whose boxes are near is a pair of neighbours, within the `budget` of box tests.
fn apart_but_neighbours(
    points: &[Point],
    stack: &mut Vec<(Chain, Chain)>,
    budget: &mut usize,
) -> bool {
    while let Some((c, d)) = stack.pop() {
        let Some(left) = budget.checked_sub(1) else {
            return false;
        };
        *budget = left;
        if !near(&c.bounds, &d.bounds) {
            continue;
        }
        let (c_edges, d_edges) = (c.to - c.from, d.to - d.from);
        if c_edges == 1 && d_edges == 1 {
            let same_ring = c.ring.start == d.ring.start;
            if same_ring && c.ring.neighbours(c.from, d.from) {
                continue;
            }
            return false;
        }
        let (long, other) = if c_edges >= d_edges { (c, d) } else { (d, c) };
        let mid = long.from + (long.to - long.from) / 2;
        for half in [
            Chain::new(long.ring, points, long.from, mid),
            Chain::new(long.ring, points, mid, long.to),
        ] {
            stack.push((half, other));
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    #[test]
    fn wide_turns_and_far_edges_are_clear() {
        assert!(clear(&[0, 3], &[p(0, 0), p(100, 0), p(50, 80)]));
        // A square with a square hole well inside it, and a second square apart.
        let points = [
            p(0, 0),
            p(100, 0),
            p(100, 100),
            p(0, 100),
            p(10, 10),
            p(10, 90),
            p(90, 90),
            p(90, 10),
            p(200, 0),
            p(300, 0),
            p(300, 100),
        ];
        assert!(clear(&[0, 4, 8, 11], &points));
    }

    #[test]
    fn a_vertex_near_an_edge_or_a_flat_turn_is_not_clear() {
        // The apex a unit above the base: the turn at the base's ends is flat.
        assert!(!clear(&[0, 3], &[p(0, 0), p(100, 0), p(50, 1)]));
        // A hole one unit inside its shell's edge: a near pair of two rings.
        let points = [
            p(0, 0),
            p(100, 0),
            p(100, 100),
            p(0, 100),
            p(10, 1),
            p(10, 90),
            p(90, 90),
            p(90, 1),
        ];
        assert!(!clear(&[0, 4, 8], &points));
        // A short edge.
        assert!(!clear(&[0, 4], &[p(0, 0), p(100, 0), p(101, 1), p(50, 80)]));
    }

    #[test]
    fn a_spike_passing_near_a_far_vertex_of_its_own_ring_is_not_clear() {
        // A comb: the tooth's tip comes within a unit of the ring's own far edge, in a
        // chain of its own; consecutive chains meet only at their junctions.
        let points = [
            p(0, 0),
            p(100, 0),
            p(100, 50),
            p(60, 50),
            p(50, 1),
            p(40, 50),
            p(0, 50),
        ];
        assert!(!clear(&[0, 7], &points));
        let points = [
            p(0, 0),
            p(100, 0),
            p(100, 50),
            p(60, 50),
            p(50, 20),
            p(40, 50),
            p(0, 50),
        ];
        assert!(clear(&[0, 7], &points));
    }
}
