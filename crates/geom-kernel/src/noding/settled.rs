//! The hot-pixel test for the pairs of chains the sweep settles without comparing their
//! edges ([`super::pairs::chain_pairs`]): two segments with one common end, and two
//! chains one after the other in sweep order on one vertical line. Such pairs meet at
//! most at one point, an end of both, so they need no cut for a crossing; but an edge of
//! one may still pass through the open cell of a vertex of the other, which every pair
//! the pass compares cuts there ([`super::hot_pixels::vertex_snaps`]). The tests here
//! find exactly (segments) or a superset of (chains) the pairs where that can happen;
//! the sweep hands those to the full comparison instead of settling them.
//!
//! Both tests read only what the sweep has at hand or next to it, and fail on the first
//! comparison in the common case: segments around a rounded crossing or end to end
//! along a cut edge, whose far ends lie outside each other's boxes; squares meeting
//! corner to corner, whose edges at the corner are vertical or horizontal.

use super::hot_pixels::snaps_onto;
use crate::grid::{gap_above, Point};
use crate::predicates::line_cross;
#[cfg(test)]
use std::cell::Cell;

/// Whether one of two segments with one common end (of different rings) passes
/// through the open cell of the other's far end: [`super::hot_pixels::vertex_snaps`]
/// finds a cut. Exact.
///
/// ```text
/// s = (0, 0) .. (10, 1), t = (0, 0) .. (5, 0):   s passes through the cell of (5, 0)
/// shared_end_snaps(s, t) == true
/// ```
#[inline]
pub(super) fn shared_end_snaps(s: (Point, Point), t: (Point, Point)) -> bool {
    if !switched_on() {
        return false;
    }
    // The common end is an end of both, which `snaps_onto` passes over at once.
    [t.0, t.1]
        .into_iter()
        .any(|v| snaps_onto(s, v, || line_cross(s.0, s.1, v)))
        || [s.0, s.1]
            .into_iter()
            .any(|v| snaps_onto(t, v, || line_cross(t.0, t.1, v)))
}

/// Whether an edge of one of two monotone chains one after the other in sweep order,
/// `first`'s last point `p` at or before `second`'s first `q` on one vertical line `x =
/// X`, may pass through the open cell of a vertex of the other. Conservative: `false`
/// proves that no comparison of their edges would cut one at a vertex of the other.
///
/// Every point of `first` is at or before `p` and every point of `second` at or after
/// `q`. A vertex off the line lies a whole gap from it, so its open cell stays on its
/// own side, where the other chain has no point: only the vertices on the line matter
/// (`first`'s last ones, ending at `p`, rising; `second`'s first ones, from `q`,
/// rising), against the only edges of the other that come within half a cell of the
/// line without lying on it: `first`'s last edge when it reaches `p` from the left, and
/// `second`'s first when it leaves `q` to the right. A vertical edge holds in its box
/// only vertices of the other chain beyond its own ends on the line.
///
/// `first`'s last edge `a .. p` holds in its box only vertices of `second` at or below
/// `a.y`, and those other than `p` lie above `p` only when it falls to `p`. Its cross
/// product with a point of the line is zero at `p` and grows with the distance from
/// `p`: the lowest such vertex of `second` fails the one-product filter of
/// [`snaps_onto`] (with the cell of the largest magnitude in the edge's box) whenever a
/// higher one would. `second`'s first edge from `q` is the same turned over: the highest
/// vertex of `first` below `q`.
///
/// ```text
/// first = (-1, 9), (0, 0)   second = (0, 1), (5, 2):   (-1, 9) .. (0, 0) passes through
/// column_may_snap(first, second) == true                the cell of (0, 1)
/// first = (-2, 1), (0, 0)   second = (0, 1), (5, 2):   it passes below it
/// column_may_snap(first, second) == false
/// ```
#[inline]
pub(super) fn column_may_snap(first: &[Point], second: &[Point]) -> bool {
    if !switched_on() {
        return false;
    }
    let n = first.len();
    let (p, q) = (first[n - 1], second[0]);
    let on_line = |v: &Point| v.x == p.x;
    let (a, b) = (first[n - 2], second[1]);
    if a.x < p.x && a.y > p.y {
        let lowest = if q != p {
            Some(q)
        } else {
            second.get(1).copied().filter(on_line)
        };
        if lowest.is_some_and(|v| v.y <= a.y && may_pass((a, p), v, a.y.abs().max(p.y.abs()))) {
            return true;
        }
    }
    if b.x > q.x && b.y < q.y {
        let highest = if p != q {
            Some(p)
        } else {
            Some(a).filter(on_line)
        };
        if highest.is_some_and(|v| v.y >= b.y && may_pass((q, b), v, q.y.abs().max(b.y.abs()))) {
            return true;
        }
    }
    false
}

#[cfg(test)]
thread_local! {
    /// Whether the tests here are switched off on this thread ([`switched_off`]).
    static OFF: Cell<bool> = const { Cell::new(false) };
}

/// Whether the tests here run: always, but under [`switched_off`] in a unit test.
#[inline(always)]
fn switched_on() -> bool {
    #[cfg(test)]
    if OFF.with(Cell::get) {
        return false;
    }
    true
}

/// Runs `f` with the tests here switched off (the sweep settles every such pair, as it
/// did without them), for unit tests to show that their cases need them.
#[cfg(test)]
pub(super) fn switched_off<T>(f: impl FnOnce() -> T) -> T {
    OFF.with(|off| off.set(true));
    let out = f();
    OFF.with(|off| off.set(false));
    out
}

/// The one-product filter of [`snaps_onto`] for `v` (in the box of edge `e`), with the
/// cell of magnitude `reach` (at least every coordinate in the box): a line passing
/// through a box of half-widths at most half that gap around `v` has `|cross| <= gap / 2
/// (|dx| + |dy|)`.
#[inline]
fn may_pass(e: (Point, Point), v: Point, reach: i64) -> bool {
    let gap = gap_above(reach.max(v.x.abs())) as u128;
    let spread = (e.1.x - e.0.x).unsigned_abs() as u128 + (e.1.y - e.0.y).unsigned_abs() as u128;
    2 * line_cross(e.0, e.1, v).unsigned_abs() <= gap * spread
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noding::hot_pixels::vertex_snaps;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    /// Whether any edge of `first` passes through the open cell of a vertex of `second`
    /// or the other way round, by [`vertex_snaps`] on every pair of edges.
    fn any_snap(first: &[Point], second: &[Point]) -> bool {
        first.windows(2).any(|s| {
            second.windows(2).any(|t| {
                let (s, t) = ((s[0], s[1]), (t[0], t[1]));
                let cross = (line_cross(s.0, s.1, t.0), line_cross(s.0, s.1, t.1));
                vertex_snaps(s, t, cross, false).is_some()
            })
        })
    }

    /// The module's examples, and their near misses.
    #[test]
    fn the_examples() {
        assert!(shared_end_snaps((p(0, 0), p(10, 1)), (p(0, 0), p(5, 0))));
        assert!(shared_end_snaps((p(0, 0), p(5, 0)), (p(0, 0), p(10, 1))));
        assert!(!shared_end_snaps((p(0, 0), p(10, 1)), (p(0, 0), p(5, -1))));
        assert!(!shared_end_snaps((p(0, 0), p(10, 1)), (p(10, 1), p(20, 1))));
        assert!(column_may_snap(&[p(-1, 9), p(0, 0)], &[p(0, 1), p(5, 2)]));
        assert!(!column_may_snap(&[p(-2, 1), p(0, 0)], &[p(0, 1), p(5, 2)]));
        // Corner to corner along axis-parallel edges: nothing to test.
        assert!(!column_may_snap(
            &[p(-1, 0), p(0, 0), p(0, 1)],
            &[p(0, 1), p(0, 2), p(1, 2)]
        ));
    }

    /// On every pair of short chains one after the other on the line `x = 0` (points of
    /// a small lattice, rising or falling, the first chain's last point at or below the
    /// second's first), the column test says yes wherever a comparison of their edges
    /// would cut one at a vertex of the other; and it says yes seldom otherwise.
    #[test]
    fn column_test_holds_every_snap() {
        let mut next = crate::test_rng::uniform(7);
        let (mut snaps, mut spared, mut extra) = (0, 0, 0);
        for _ in 0..40_000 {
            // A chain from (0, 0) to the right, up or down, staying on the line x = 0
            // for a step or two now and then.
            let chain = |next: &mut dyn FnMut(i64) -> i64, up: bool, len: usize| {
                let mut pts = vec![p(0, 0)];
                for _ in 1..len {
                    let last = *pts.last().unwrap();
                    let dx = if last.x == 0 && next(3) == 0 {
                        0
                    } else {
                        1 + next(3)
                    };
                    let dy = next(12) * if up { 1 } else { -1 };
                    pts.push(p(last.x + dx, last.y + dy));
                }
                pts
            };
            let (up_f, up_s) = (next(2) == 0, next(2) == 0);
            let (lf, ls) = (2 + next(3) as usize, 2 + next(3) as usize);
            // `first` is such a chain turned over in x (its last point (0, 0)).
            let first: Vec<Point> = chain(&mut next, !up_f, lf)
                .iter()
                .rev()
                .map(|v| p(-v.x, v.y))
                .collect();
            let lift = next(4);
            let second: Vec<Point> = chain(&mut next, up_s, ls)
                .into_iter()
                .map(|v| p(v.x, v.y + lift))
                .collect();
            // Sorted in sweep order and monotone in y, as chains are.
            let monotone = |c: &[Point]| {
                c.windows(2).all(|w| w[0] < w[1])
                    && (c.windows(2).all(|w| w[0].y <= w[1].y)
                        || c.windows(2).all(|w| w[0].y >= w[1].y))
            };
            if !monotone(&first) || !monotone(&second) {
                continue;
            }
            let said = column_may_snap(&first, &second);
            if any_snap(&first, &second) {
                snaps += 1;
                assert!(said, "{first:?} {second:?}");
            } else if said {
                extra += 1;
            } else {
                spared += 1;
            }
        }
        assert!(snaps > 1000 && spared > 10_000, "{snaps} {spared} {extra}");
        assert!(extra < snaps, "{snaps} {spared} {extra}");
    }

    /// The segment test is [`vertex_snaps`] itself, for segments with one common end.
    #[test]
    fn segment_test_is_the_vertex_test() {
        let mut next = crate::test_rng::uniform(11);
        let mut snaps = 0;
        for _ in 0..20_000 {
            let o = p(next(9), next(9));
            let (u, w) = (
                p(next(30) - 10, next(30) - 10),
                p(next(30) - 10, next(30) - 10),
            );
            if u == o || w == o || u == w {
                continue;
            }
            let seg = |a: Point, b: Point| if a < b { (a, b) } else { (b, a) };
            let (s, t) = (seg(o, u), seg(o, w));
            if line_cross(s.0, s.1, w) == 0 {
                continue;
            }
            let cross = (line_cross(s.0, s.1, t.0), line_cross(s.0, s.1, t.1));
            let want = vertex_snaps(s, t, cross, false).is_some();
            assert_eq!(shared_end_snaps(s, t), want, "{s:?} {t:?}");
            snaps += usize::from(want);
        }
        assert!(snaps > 200, "{snaps}");
    }
}
