//! Simple rings: the normal form of an operand that is one small simple ring, without
//! the noder.
//!
//! A layer overlay's contained pairs ([`super::contained`]) answer with one operand's
//! normal form, and most such operands are a parcel: one ring of a few vertices. When
//! the ring is simple with room to spare (no two edges that are not consecutive come
//! within a unit of each other, and no vertex turns straight back), the noder would
//! split nothing: no crossing to round, and no hot pixel of a vertex (its unit cell)
//! reaches an edge other than the vertex's own two. The arrangement is then the ring
//! itself, classification puts its inside on one side, and assembly traces it once: the
//! ring counter-clockwise with its collinear vertices dropped, starting at its smallest
//! vertex ([`drop_collinear`]). That is what this module returns; every other operand is
//! left to the pipeline. The test is quadratic in the vertices, so only rings of at most
//! [`MAX_POINTS`] are tried.

use std::cmp::Ordering;

use super::operand::GridOperand;
use crate::assemble::{drop_collinear, GridPolygons};
use crate::grid::Point;
use crate::predicates::{doubled_area, line_cross, orient};

/// The most vertices a ring may have for the quadratic test.
pub(super) const MAX_POINTS: usize = 32;

/// The normal form of `op` when it is one small ring of polygon structure, simple with
/// room to spare (see the module docs); `None` otherwise.
pub(super) fn simple_normal(op: &GridOperand) -> Option<GridPolygons> {
    let [ring] = op.rings.as_slice() else {
        return None;
    };
    let pts = &ring.pts;
    if op.fill.is_some() || ring.ring != 0 || pts.len() > MAX_POINTS || !roomy(pts) {
        return None;
    }
    let mut out = pts.clone();
    if doubled_area(&out) < 0 {
        out.reverse();
    }
    Some(vec![vec![drop_collinear(out)]])
}

/// Whether the closed ring `pts` (at least three points, no consecutive repeats) is
/// simple with room to spare: no vertex within a unit (in the sense of [`near`]) of an
/// edge it is not an end of, no two edges that are not consecutive meeting, and no
/// vertex where the ring turns straight back.
fn roomy(pts: &[Point]) -> bool {
    let n = pts.len();
    if n < 3 {
        return false;
    }
    let next = |i: usize| if i + 1 == n { 0 } else { i + 1 };
    for i in 0..n {
        let (a, b) = (pts[i], pts[next(i)]);
        // A turn back: the next edge runs back along this one.
        let c = pts[next(next(i))];
        if orient(a, b, c) == Ordering::Equal && dot(a, b, c) < 0 {
            return false;
        }
        for (k, &v) in pts.iter().enumerate() {
            if k != i && k != next(i) && near(a, b, v) {
                return false;
            }
        }
        // Edges that are not consecutive (the edge after `i` shares `b`, and the edge
        // before shares `a`); when every vertex keeps clear of the other edges, two such
        // edges can still cross properly.
        for j in (i + 2)..n {
            if next(j) == i {
                continue;
            }
            if crosses(a, b, pts[j], pts[next(j)]) {
                return false;
            }
        }
    }
    true
}

/// `(b - a) · (c - b)`: negative when `c` heads back the way `a → b` came.
fn dot(a: Point, b: Point, c: Point) -> i128 {
    (b.x - a.x) as i128 * (c.x - b.x) as i128 + (b.y - a.y) as i128 * (c.y - b.y) as i128
}

/// Whether `v` may lie within a unit cell's reach of the segment `a → b`: inside the
/// segment's box grown by one, and at most `(|dx| + |dy|) / |d|` from its line (the
/// reach of a cell of side 1 around `v` is at most half that). Conservative: a pair
/// this admits may be apart, never the other way round.
fn near(a: Point, b: Point, v: Point) -> bool {
    let inside_box = v.x >= a.x.min(b.x) - 1
        && v.x <= a.x.max(b.x) + 1
        && v.y >= a.y.min(b.y) - 1
        && v.y <= a.y.max(b.y) + 1;
    if !inside_box {
        return false;
    }
    let reach = ((b.x - a.x).unsigned_abs() + (b.y - a.y).unsigned_abs()) as u128;
    line_cross(a, b, v).unsigned_abs() <= reach
}

/// Whether the segments `a → b` and `c → d` cross or touch (exact).
fn crosses(a: Point, b: Point, c: Point, d: Point) -> bool {
    if a.x.max(b.x) < c.x.min(d.x)
        || c.x.max(d.x) < a.x.min(b.x)
        || a.y.max(b.y) < c.y.min(d.y)
        || c.y.max(d.y) < a.y.min(b.y)
    {
        return false;
    }
    let side = |p: Point, q: Point, r: Point| orient(p, q, r) as i8;
    side(a, b, c) * side(a, b, d) <= 0 && side(c, d, a) * side(c, d, b) <= 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overlay::operand::GridRing;
    use crate::overlay::pipeline::overlay_grid;
    use crate::BoolOp;

    fn operand(pts: &[(i64, i64)]) -> GridOperand {
        GridOperand {
            rings: vec![GridRing {
                pts: pts.iter().map(|&(x, y)| Point { x, y }).collect(),
                polygon: 0,
                ring: 0,
                oriented: false,
            }],
            fill: None,
            valid: false,
        }
    }

    fn pipeline(op: &GridOperand) -> GridPolygons {
        overlay_grid(BoolOp::Union, [op.clone(), GridOperand::default()]).unwrap()
    }

    #[test]
    fn a_simple_ring_comes_back_as_the_pipeline_gives_it() {
        // clockwise, with a collinear vertex on its lower edge
        let ring = operand(&[(0, 0), (0, 10), (10, 10), (10, 0), (5, 0)]);
        let fast = simple_normal(&ring).expect("simple");
        assert_eq!(fast, pipeline(&ring));
        assert_eq!(
            fast[0][0],
            vec![
                Point { x: 0, y: 0 },
                Point { x: 10, y: 0 },
                Point { x: 10, y: 10 },
                Point { x: 0, y: 10 },
            ]
        );
    }

    #[test]
    fn rings_without_room_are_left_to_the_pipeline() {
        // a bow tie
        assert!(simple_normal(&operand(&[(0, 0), (10, 10), (10, 0), (0, 10)])).is_none());
        // a vertex touching another edge
        assert!(simple_normal(&operand(&[
            (0, 0),
            (10, 0),
            (5, 5),
            (10, 10),
            (0, 10),
            (5, 0)
        ]))
        .is_none());
        // a vertex one unit beside an edge: its cell may reach it
        assert!(simple_normal(&operand(&[(0, 0), (10, 0), (10, 10), (5, 1), (0, 10)])).is_none());
        // a spike turning straight back
        assert!(simple_normal(&operand(&[
            (0, 0),
            (10, 0),
            (10, 10),
            (10, 5),
            (20, 5),
            (10, 5)
        ]))
        .is_none());
        // the same ring two units clear is simple
        assert!(simple_normal(&operand(&[(0, 0), (10, 0), (10, 10), (5, 2), (0, 10)])).is_some());
    }

    #[test]
    fn random_small_rings_agree_with_the_pipeline_whenever_taken() {
        let mut below = crate::test_rng::uniform(17);
        let mut taken = 0;
        for _ in 0..3000 {
            let n = 3 + below(9) as usize;
            let pts: Vec<(i64, i64)> = (0..n).map(|_| (below(40), below(40))).collect();
            let mut dedup = pts.clone();
            dedup.dedup();
            while dedup.len() > 1 && dedup.first() == dedup.last() {
                dedup.pop();
            }
            let ring = operand(&dedup);
            let points = &ring.rings[0].pts;
            if points.len() < 3 || doubled_area(points) == 0 {
                continue;
            }
            if let Some(fast) = simple_normal(&ring) {
                taken += 1;
                assert_eq!(fast, pipeline(&ring), "{dedup:?}");
            }
        }
        assert!(taken > 100, "only {taken} rings were simple");
    }
}
