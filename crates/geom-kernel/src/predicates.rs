//! Exact geometric predicates on the integer grid.
//!
//! Every decision of the kernel that takes the sign of a determinant goes through this
//! module; nowhere else compares cross products or uses an epsilon. Grid coordinates are
//! bounded by [`crate::grid::MAX_COORD`] = 2^53, so a coordinate difference fits in 54
//! bits, a cross product of two differences in 109 bits, and `i128` evaluates the
//! orientation determinant exactly — the integer counterpart of Shewchuk's adaptive
//! predicates ("Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
//! Predicates", 1997), with no filter needed. Intersection points are exact rationals
//! `p + (num/den)(q - p)` rounded to the nearest grid point in 256-bit arithmetic.

use crate::grid::Point;
use ethnum::I256;
use std::cmp::Ordering;

/// `u × v` for two grid vectors, exact.
#[inline]
pub fn cross(ux: i64, uy: i64, vx: i64, vy: i64) -> i128 {
    ux as i128 * vy as i128 - uy as i128 * vx as i128
}

/// Orientation of `c` relative to the directed line `a → b`:
/// `Greater` = left (counter-clockwise turn), `Less` = right, `Equal` = collinear.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> Ordering {
    cross(b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y).cmp(&0)
}

/// Dot product of `b - a` and `c - a`, exact.
#[inline]
pub fn dot(a: Point, b: Point, c: Point) -> i128 {
    (b.x - a.x) as i128 * (c.x - a.x) as i128 + (b.y - a.y) as i128 * (c.y - a.y) as i128
}

/// Angular order of two non-zero direction vectors, counter-clockwise from the positive
/// x axis, in `[0, 2π)`. Exact.
pub fn angle_cmp(u: (i64, i64), v: (i64, i64)) -> Ordering {
    // Half 0 is the angle range [0, π), half 1 is [π, 2π).
    let half = |(x, y): (i64, i64)| u8::from(y < 0 || (y == 0 && x < 0));
    half(u)
        .cmp(&half(v))
        .then_with(|| 0.cmp(&cross(u.0, u.1, v.0, v.1)))
}

/// Signed doubled area of a ring (counter-clockwise positive), exact in 256 bits; the ring
/// may be open or closed (the closing edge ends at the first vertex and adds nothing).
///
/// Uses the shoelace formula relative to the first vertex, so each term is a cross
/// product of two grid differences (109 bits) and the sum cannot overflow.
pub fn doubled_area(ring: &[Point]) -> I256 {
    let Some(&o) = ring.first() else {
        return I256::ZERO;
    };
    let mut sum = I256::ZERO;
    // Sum terms in i128 in blocks: 2^18 terms of 2^109 cannot overflow 2^127.
    let mut block: i128 = 0;
    let mut count = 0u32;
    for w in ring.windows(2) {
        block += cross(w[0].x - o.x, w[0].y - o.y, w[1].x - o.x, w[1].y - o.y);
        count += 1;
        if count == 1 << 16 {
            sum += I256::from(block);
            block = 0;
            count = 0;
        }
    }
    sum + I256::from(block)
}

/// The crossing point of segments `a b` and `c d`, which must cross properly (each
/// segment's endpoints strictly on both sides of the other), rounded to the nearest
/// grid point.
///
/// `t = ((c - a) × (d - c)) / ((b - a) × (d - c))`, and the point is `a + t (b - a)`;
/// the products `(b - a) · num` need 163 bits, so they are formed in `I256`.
pub fn crossing_point(a: Point, b: Point, c: Point, d: Point) -> Point {
    let num = cross(c.x - a.x, c.y - a.y, d.x - c.x, d.y - c.y);
    let den = cross(b.x - a.x, b.y - a.y, d.x - c.x, d.y - c.y);
    let (num, den) = if den < 0 { (-num, -den) } else { (num, den) };
    let num = I256::from(num);
    let den = I256::from(den);
    let step = |delta: i64| -> i64 {
        let n = I256::from(delta) * num;
        round_div(n, den)
    };
    Point {
        x: a.x + step(b.x - a.x),
        y: a.y + step(b.y - a.y),
    }
}

/// `n / d` rounded to the nearest integer (halves away from zero), `d > 0`.
fn round_div(n: I256, d: I256) -> i64 {
    let q = n.div_euclid(d);
    let r = n.rem_euclid(d);
    // r in [0, d): round up when 2r > d, and on a tie when the quotient is non-negative.
    let twice = r * 2;
    let up = twice > d || (twice == d && q >= 0);
    let q = if up { q + 1 } else { q };
    q.as_i64()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    #[test]
    fn orientation_is_exact_at_the_grid_limit() {
        let m = crate::grid::MAX_COORD;
        // Three points that are collinear only exactly: a float evaluation rounds.
        assert_eq!(orient(p(-m, -m), p(m, m), p(m - 1, m - 1)), Ordering::Equal);
        assert_eq!(orient(p(-m, -m), p(m, m), p(m - 1, m - 2)), Ordering::Less);
        assert_eq!(
            orient(p(-m, -m), p(m, m), p(m - 2, m - 1)),
            Ordering::Greater
        );
    }

    #[test]
    fn crossing_point_rounds_to_nearest() {
        assert_eq!(crossing_point(p(0, 0), p(4, 4), p(0, 4), p(4, 0)), p(2, 2));
        // True crossing at (1/3, 1/3) rounds to the origin; (5/3, 5/3) to (2, 2).
        assert_eq!(crossing_point(p(0, 0), p(1, 1), p(0, 1), p(1, -1)), p(0, 0));
        assert_eq!(crossing_point(p(0, 0), p(5, 5), p(0, 5), p(5, -5)), p(2, 2));
        let m = crate::grid::MAX_COORD;
        assert_eq!(
            crossing_point(p(-m, -m), p(m, m), p(-m, m), p(m, -m)),
            p(0, 0)
        );
    }

    #[test]
    fn area_sign_follows_winding() {
        let ccw = [p(0, 0), p(2, 0), p(2, 2), p(0, 2), p(0, 0)];
        assert_eq!(doubled_area(&ccw), I256::from(8));
        let mut cw = ccw;
        cw.reverse();
        assert_eq!(doubled_area(&cw), I256::from(-8));
    }

    #[test]
    fn angles_order_counter_clockwise() {
        let dirs = [
            (1, 0),
            (1, 1),
            (0, 1),
            (-1, 1),
            (-1, 0),
            (-1, -1),
            (0, -1),
            (1, -1),
        ];
        for w in dirs.windows(2) {
            assert_eq!(angle_cmp(w[0], w[1]), Ordering::Less, "{w:?}");
        }
    }
}
