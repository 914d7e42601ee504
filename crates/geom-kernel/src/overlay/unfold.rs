//! Spikes that grid conversion would fold: a ring's sharp turn `u, v, w` (the edge back
//! from the tip `v` returning beside the edge out to it) narrower than a unit, one of
//! whose vertices the grid rounds.
//!
//! Rounding moves a vertex by up to half a unit per axis, enough to put `w` on the line
//! of `u v` or past it when `w` is less than a unit from that line. The ring on the grid
//! then runs back over its own edge or crosses it: the noder finds it touching itself,
//! normalization replaces it with its own region, and the spike's tip is gone from the
//! grid answer, so restoring the vertices' originals ([`super::originals`]) has nothing
//! to give back, and `union(P, P)` loses the spike of a valid `P`. Vertices whose
//! coordinates convert exactly keep their signs (an affine image of the input).
//!
//! So where the grid's sign of such a turn differs from the input's (exact, on the
//! `f64` points: [`crate::validate::exact`]), a rounded vertex of it takes another of
//! the grid points around its original (the floor or ceiling of each coordinate in
//! units, less than a unit from it) that gives the turn the input's sign without
//! changing the sign of the other turns it belongs to; the nearest such point. A ring
//! folds the same way wherever it comes from (an operand, or an answer that kept the
//! spike, overlaid again), so every copy of it takes the same points.
//!
//! # Validity
//!
//! The grid answer is valid whatever grid points the operands' vertices have: the
//! kernel nodes, classifies and assembles the grid rings as they are. What changes is
//! the bound on restoring: a vertex taken off its nearest grid point comes back from up
//! to a unit away per axis, not half a unit, beyond what the local check of restored
//! vertices ([`super::nearby`]) and the clearance test ([`super::clearance`]) assume.
//! An answer with such a vertex is therefore restored only if the exact validator
//! passes the whole restored answer (in `O(n log n)`), and is the grid answer otherwise
//! ([`super::originals::Originals::restore`]). This runs only where a spike folded,
//! which no input with exact coordinates has.

use crate::grid::{Grid, Point};
use crate::predicates::orient;
use crate::validate::exact::{self, Scale};
use std::cmp::Ordering;

/// A vertex of a ring taken off its nearest grid point: where it is in the ring's
/// coordinates, and the grid point it had.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Unfolded {
    pub vertex: usize,
    pub was: Point,
}

/// The sharp turns of one ring (its `f64` coordinates, closing point or not, and their
/// grid points in the same order) that rounding folded, unfolded in `pts`; the vertices
/// moved, in order. `pts` changes only at the vertices returned (and at a closing point
/// with its first).
///
/// ```text
/// u = (0, -0.3)  v = (100, 30)  w = (30, 9) on a grid of unit 1: u rounds to (0, 0),
/// and w, a fifth of a unit left of the line u v, lies on (0, 0) .. (100, 30); u goes to
/// (0, -1) instead (w is left of (0, -1) .. (100, 30))
/// ```
pub(super) fn unfold_spikes(coords: &[[f64; 2]], pts: &mut [Point], grid: &Grid) -> Vec<Unfolded> {
    let (ux, uy) = grid.units();
    let mut n = coords.len();
    let bits = |p: [f64; 2]| (p[0].to_bits(), p[1].to_bits());
    let closed = n > 1 && bits(coords[0]) == bits(coords[n - 1]);
    if closed {
        n -= 1;
    }
    let mut moved = Vec::new();
    if n < 3 {
        return moved;
    }
    // The originals in units: a power-of-two unit divides exactly.
    let exact = |i: usize| [coords[i][0] / ux, coords[i][1] / uy];
    let rounded = |i: usize, pts: &[Point]| {
        let e = exact(i);
        pts[i].x as f64 != e[0] || pts[i].y as f64 != e[1]
    };
    let input_turn = |[u, v, w]: [usize; 3]| input_turn([exact(u), exact(v), exact(w)]);
    let prev = |i: usize| (i + n - 1) % n;
    let next = |i: usize| (i + 1) % n;
    // Nothing changes before the first vertex with a sharp grid turn: found by a
    // read-only pass over consecutive triples (no index arithmetic or bounds checks a
    // vertex), since this runs on every ring with a rounded vertex and almost none has a
    // sharp turn. The triple at position `v` turns at vertex `v`.
    let ring = &pts[..n];
    let first = [[ring[n - 1], ring[0], ring[1]]];
    let last = [[ring[n - 2], ring[n - 1], ring[0]]];
    let first_sharp = first
        .into_iter()
        .chain(ring.windows(3).map(|t| [t[0], t[1], t[2]]))
        .chain(last)
        .position(|[u, v, w]| is_sharp(u, v, w));
    let Some(first_sharp) = first_sharp else {
        return moved;
    };
    for v in first_sharp..n {
        // Neighbours by comparison, not `%`: a division a vertex would dominate.
        let u = if v == 0 { n - 1 } else { v - 1 };
        let w = if v + 1 == n { 0 } else { v + 1 };
        // Cheap tests first: a turn with a rounded vertex, sharp on the grid.
        if !is_sharp(pts[u], pts[v], pts[w]) || ![u, v, w].iter().any(|&k| rounded(k, pts)) {
            continue;
        }
        let Some(want) = input_turn([u, v, w]) else {
            continue;
        };
        if want == Ordering::Equal || orient(pts[u], pts[v], pts[w]) == want {
            continue;
        }
        // The turns each vertex belongs to, with the input's sign of each.
        let turns = |k: usize| {
            [
                [prev(prev(k)), prev(k), k],
                [prev(k), k, next(k)],
                [k, next(k), next(next(k))],
            ]
        };
        let mut best: Option<(f64, usize, Point)> = None;
        for k in [u, v, w] {
            if !rounded(k, pts) {
                continue;
            }
            let wants = turns(k).map(input_turn);
            for c in around(exact(k)) {
                if c == pts[k] {
                    continue;
                }
                let at = |i: usize| if i == k { c } else { pts[i] };
                let keeps = turns(k).iter().zip(&wants).all(|(t, want)| {
                    let (before, after) = (
                        orient(pts[t[0]], pts[t[1]], pts[t[2]]),
                        orient(at(t[0]), at(t[1]), at(t[2])),
                    );
                    // The folded turn takes the input's sign; the others keep theirs
                    // where they had it.
                    let here = *t == [u, v, w];
                    match want {
                        Some(want) if here => after == *want,
                        Some(want) => before != *want || after == *want,
                        None => !here,
                    }
                });
                let e = exact(k);
                let far = (c.x as f64 - e[0]).abs() + (c.y as f64 - e[1]).abs();
                if keeps && best.is_none_or(|(d, _, _)| far < d) {
                    best = Some((far, k, c));
                }
            }
        }
        if let Some((_, k, c)) = best {
            moved.push(Unfolded {
                vertex: k,
                was: pts[k],
            });
            pts[k] = c;
        }
    }
    if closed {
        pts[n] = pts[0];
    }
    moved.sort_unstable_by_key(|m| m.vertex);
    moved
}

/// The input's sign of a turn (exact, on its original points in units), or `None`
/// where their magnitudes lie beyond the exact predicates' span.
fn input_turn(points: [[f64; 2]; 3]) -> Option<Ordering> {
    let magnitudes = points
        .iter()
        .flatten()
        .map(|c| c.abs())
        .filter(|&c| c != 0.0);
    let (lo, hi) = magnitudes.fold((f64::INFINITY, 0.0f64), |(lo, hi), c| {
        (lo.min(c), hi.max(c))
    });
    let scale = if hi == 0.0 {
        Scale::fit(1.0, 1.0)?
    } else {
        Scale::fit(lo, hi)?
    };
    let [a, b, c] = points.map(|p| scale.apply(p));
    Some(exact::orient(a, b, c))
}

/// Whether the ring turns back at `v`: the edge from `v` to `w` heads back along the
/// edge from `u` to `v` (an acute angle at `v`), where a fold makes the ring run over
/// itself. A fold of a turn near a straight line only changes which way it bends.
fn is_sharp(u: Point, v: Point, w: Point) -> bool {
    let d = |a: Point, b: Point| ((a.x - b.x) as i128, (a.y - b.y) as i128);
    let ((ax, ay), (bx, by)) = (d(u, v), d(w, v));
    ax * bx + ay * by > 0
}

/// The grid points around a point in units: the floor and ceiling of each coordinate
/// (one point where both are integers).
fn around([x, y]: [f64; 2]) -> Vec<Point> {
    let xs = [x.floor() as i64, x.ceil() as i64];
    let ys = [y.floor() as i64, y.ceil() as i64];
    let mut out = Vec::with_capacity(4);
    for px in xs {
        for py in ys {
            let p = Point { x: px, y: py };
            if !out.contains(&p) {
                out.push(p);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    fn on_grid(coords: &[[f64; 2]], grid: &Grid) -> Vec<Point> {
        coords
            .iter()
            .map(|&[x, y]| grid.to_grid(x, y).unwrap())
            .collect()
    }

    /// The function's example: `u` rounds to (0, 0), which folds the spike flat; it goes
    /// to (0, -1), and the turn at the tip has the input's sign again.
    #[test]
    fn a_folded_spike_is_unfolded() {
        let grid = Grid::with_size(1.0).unwrap();
        let coords = [[0.0, -0.3], [100.0, 30.0], [30.0, 9.0], [0.0, 100.0]];
        let mut pts = on_grid(&coords, &grid);
        assert_eq!(pts[0], p(0, 0));
        assert_eq!(orient(pts[0], pts[1], pts[2]), Ordering::Equal);
        let moved = unfold_spikes(&coords, &mut pts, &grid);
        assert_eq!(
            moved,
            [Unfolded {
                vertex: 0,
                was: p(0, 0)
            }]
        );
        assert_eq!(pts[0], p(0, -1));
        assert_eq!(orient(pts[0], pts[1], pts[2]), Ordering::Greater);
        // The closing point makes no difference.
        let closed = [coords[0], coords[1], coords[2], coords[3], coords[0]];
        let mut pts = on_grid(&closed, &grid);
        assert_eq!(unfold_spikes(&closed, &mut pts, &grid).len(), 1);
        assert_eq!((pts[0], pts[4]), (p(0, -1), p(0, -1)));
    }

    /// A turn near a straight line that rounding bends the other way is left: nothing
    /// runs over anything. An exact ring is never touched.
    #[test]
    fn a_flat_turn_and_an_exact_ring_stay() {
        let grid = Grid::with_size(1.0).unwrap();
        let coords = [[0.0, 0.0], [50.0, 0.3], [100.0, 0.0], [50.0, 50.0]];
        let mut pts = on_grid(&coords, &grid);
        assert!(unfold_spikes(&coords, &mut pts, &grid).is_empty());
        let coords = [[0.0, 0.0], [100.0, 30.0], [33.0, 10.0], [0.0, 100.0]];
        let mut pts = on_grid(&coords, &grid);
        assert!(unfold_spikes(&coords, &mut pts, &grid).is_empty());
    }
}
