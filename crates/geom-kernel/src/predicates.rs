//! Exact geometric predicates on the integer grid.
//!
//! Every decision of the kernel that takes the sign of a determinant goes through this
//! module; nowhere else compares cross products or uses an epsilon. Grid coordinates are
//! bounded by [`crate::grid::MAX_COORD`] = 2^60, so a coordinate difference is at most
//! 2^61 in magnitude (an `i64`), a product of two differences at most 2^122 and a cross
//! product or dot product (two such products added) at most 2^123, and `i128` (up to
//! 2^127) evaluates the orientation determinant exactly — the integer counterpart of
//! Shewchuk's adaptive predicates ("Adaptive Precision Floating-Point Arithmetic and Fast
//! Robust Geometric Predicates", 1997), with no filter needed. Callers that double
//! coordinates (hot-pixel corners in `noding::hot_pixels`, point-in-ring probes in
//! `assemble`) pass points up to 2^61 + 1: differences up to 2^62 + 2 (still an
//! `i64`), products up to about 2^124 and cross products up to about 2^125, still exact.
//! Intersection points are exact rationals `p + (num/den)(q - p)` rounded to the nearest
//! grid point whose coordinates are `f64`s: a floating point estimate of the quotient,
//! corrected by its exact remainder.

use crate::grid::Point;
use ethnum::I256;
use std::cmp::Ordering;

// The bounds stated in this module (and the block size of `doubled_area`) assume grid
// coordinates of at most 2^60 in magnitude.
const _: () = assert!(crate::grid::MAX_COORD <= 1 << 60);

/// `u × v` for two grid vectors, exact.
#[inline]
pub fn cross(ux: i64, uy: i64, vx: i64, vy: i64) -> i128 {
    ux as i128 * vy as i128 - uy as i128 * vx as i128
}

/// Orientation of `c` relative to the directed line `a → b`:
/// `Greater` = left (counter-clockwise turn), `Less` = right, `Equal` = collinear.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> Ordering {
    line_cross(a, b, c).cmp(&0)
}

/// `(b - a) × (c - a)`, exact: its sign is [`orient`]'s, its magnitude `|b - a|` times
/// the distance of `c` from the line through `a` and `b`.
#[inline]
pub fn line_cross(a: Point, b: Point, c: Point) -> i128 {
    cross(b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y)
}

/// Whether [`orient`]`(a, b, c)` is nonzero and stays so, with its sign, wherever each
/// of the three points moves within half a unit per axis of its grid point.
///
/// With `u = b - a`, `v = c - a` and the moves `du`, `dv` of the differences (at most a
/// unit per axis), `(u + du) × (v + dv) - u × v = u × dv + du × v + du × dv`, whose
/// magnitude is at most `|u|₁ + |v|₁ + 2`: a cross product beyond that keeps its sign.
/// Only a sufficient test (a thin wedge may keep its sign and fail it), exact.
///
/// # Examples
/// ```
/// use geom_kernel::grid::Point;
/// use geom_kernel::predicates::orient_kept;
/// let (a, b) = (Point { x: 0, y: 0 }, Point { x: 100, y: 0 });
/// assert!(orient_kept(a, b, Point { x: 50, y: 10 }));
/// // a point a unit above a long line may cross it once the ends move
/// assert!(!orient_kept(a, b, Point { x: 50, y: 1 }));
/// ```
#[inline]
pub fn orient_kept(a: Point, b: Point, c: Point) -> bool {
    let l1 = |p: Point| (p.x - a.x).unsigned_abs() as i128 + (p.y - a.y).unsigned_abs() as i128;
    line_cross(a, b, c).abs() > l1(b) + l1(c) + 2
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
/// product of two grid differences: twice the area of a triangle inside the `2^61`-wide
/// box of the grid, at most `2^122` in magnitude. The partial sums are not bounded by the
/// ring's area (a ring may wind many times, and even a simple spiral's fans overlap), so
/// they are carried in 256 bits.
pub fn doubled_area(ring: &[Point]) -> I256 {
    let Some(&o) = ring.first() else {
        return I256::ZERO;
    };
    let mut sum = I256::ZERO;
    // Sum terms in i128 in blocks: 16 terms of at most 2^122 stay below 2^126.
    let mut block: i128 = 0;
    let mut count = 0u32;
    for w in ring.windows(2) {
        block += cross(w[0].x - o.x, w[0].y - o.y, w[1].x - o.x, w[1].y - o.y);
        count += 1;
        if count == 1 << 4 {
            sum += I256::from(block);
            block = 0;
            count = 0;
        }
    }
    sum + I256::from(block)
}

/// The crossing point of segments `a b` and `c d`, which must cross properly (each
/// segment's endpoints strictly on both sides of the other), rounded to the nearest
/// representable grid point ([`crate::grid::gap_above`]): the nearest grid point where
/// the coordinates are at most 2^53 units, otherwise the nearest point whose
/// coordinates are `f64` integers, so that every grid point converts back to `f64`
/// exactly.
///
/// `t = ((c - a) × (d - c)) / ((b - a) × (d - c)) = num / den`, and the point is
/// `a + t (b - a) = a + (b - a) · num / den`. `num` (twice the area of triangle `a c d`)
/// is at most 2^122 and `den` at most 2^123, both exact in `i128`; `(b - a) · num` needs
/// up to 183 bits, so its quotient by `den` is found from a floating point estimate and
/// an exact remainder (`quotient`). The exact point lies strictly between `a` and `b`,
/// whose coordinates are representable, so the rounded one lies between them too
/// (within the grid's bounds).
pub fn crossing_point(a: Point, b: Point, c: Point, d: Point) -> Point {
    let num = cross(c.x - a.x, c.y - a.y, d.x - c.x, d.y - c.y);
    let den = cross(b.x - a.x, b.y - a.y, d.x - c.x, d.y - c.y);
    let (num, den) = if den < 0 { (-num, -den) } else { (num, den) };
    // The parameter in floating point, for the estimates of `quotient`.
    let t = num as f64 / den as f64;
    let coordinate = |base: i64, delta: i64| -> i64 {
        let Quotient { q, r } = quotient(delta, num, den, t);
        round_to_representable(base + q, r, den)
    };
    Point {
        x: coordinate(a.x, b.x - a.x),
        y: coordinate(a.y, b.y - a.y),
    }
}

/// `delta · num / den` as floor `q` and remainder `r`, `0 <= r < den`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Quotient {
    q: i64,
    r: i128,
}

/// `delta · num / den` (`0 < den <= 2^123`, `|num| <= den`, `|delta| <= 2^62`) as floor
/// and remainder, from `t`, the floating point value of `num / den`: the estimate
/// `delta · t` corrected by the exact remainder, so that the usual case needs no
/// 256-bit division (every crossing is rounded this way, two coordinates each).
///
/// `t` is within a relative `3 · 2^-53` of `num / den` and the product adds two more
/// roundings, so the estimate is within `|delta| 2^-50 + 1` of the floor, and the
/// remainder it leaves within that many `den` of zero. Where that is below `2^126` (all
/// but edges spanning most of the grid) the remainder is computed in `i128`, wrapping:
/// its low 128 bits are exact, and they are the whole of it. Beyond, in `I256`.
fn quotient(delta: i64, num: i128, den: i128, t: f64) -> Quotient {
    let estimate = delta as f64 * t;
    let bound = (1i64 << 62) as f64;
    let mut q = estimate.clamp(-bound, bound).floor() as i64;
    let reach = delta.unsigned_abs() as f64 * (1.0 / (1u64 << 50) as f64) + 4.0;
    if reach * den as f64 > (1u128 << 125) as f64 {
        return quotient_wide(delta, num, den, q);
    }
    let mut r = (delta as i128)
        .wrapping_mul(num)
        .wrapping_sub((q as i128).wrapping_mul(den));
    if r < 0 || r >= den {
        let k = (r as f64 / den as f64).floor() as i64;
        q += k;
        r = r.wrapping_sub((k as i128).wrapping_mul(den));
    }
    while r < 0 {
        q -= 1;
        r += den;
    }
    while r >= den {
        q += 1;
        r -= den;
    }
    Quotient { q, r }
}

/// [`quotient`] in `I256` from any first guess `q`: each step divides the remainder left
/// by `den` in floating point, which leaves at most a `2^-50` part of it, and the last few
/// units are stepped.
fn quotient_wide(delta: i64, num: i128, den: i128, mut q: i64) -> Quotient {
    let (num, den) = (I256::from(num), I256::from(den));
    let mut r = I256::from(delta) * num - I256::from(q) * den;
    while r < -den || r >= den * 2 {
        let k = (r.as_f64() / den.as_f64()).floor() as i64;
        q += k;
        r -= I256::from(k) * den;
    }
    while r < I256::ZERO {
        q -= 1;
        r += den;
    }
    while r >= den {
        q += 1;
        r -= den;
    }
    Quotient { q, r: r.as_i128() }
}

/// `q + r / den` (`0 <= r < den`, `|q| <= 2^60`) rounded to the nearest representable
/// integer, halves away from zero: below 2^53 in magnitude the nearest integer, in the
/// binade `[2^k, 2^(k+1))` beyond it (the binade of the magnitude's floor) the nearest
/// multiple of `2^(k - 52)`.
fn round_to_representable(q: i64, r: i128, den: i128) -> i64 {
    // The magnitude `m + s / den`, `0 <= s < den`.
    let negative = q < 0;
    let (m, s) = if !negative {
        (q, r)
    } else if r == 0 {
        (-q, r)
    } else {
        (-q - 1, den - r)
    };
    let bits = 64 - m.leading_zeros();
    let shift = bits.saturating_sub(53);
    let v = if shift == 0 {
        // The nearest integer, a half up (2s < 2^124).
        m + i64::from(2 * s >= den)
    } else {
        // The nearest multiple of an even `unit`: `m = base + low`, and `base + unit / 2`
        // is an integer, so the fraction `s / den < 1` decides nothing — up exactly when
        // `low >= unit / 2` (a tie, `low = unit / 2` and `s = 0`, goes up too).
        let unit = 1i64 << shift;
        let low = m & (unit - 1);
        m - low + if 2 * low >= unit { unit } else { 0 }
    };
    if negative {
        -v
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    /// Every sign `orient_kept` vouches for is the sign of the moved points too: points
    /// scaled by 4 moved by up to 2 (half a unit) on each axis, near and far from
    /// collinear; and it vouches for most clear triples.
    #[test]
    fn a_kept_orientation_survives_every_move_within_half_a_unit() {
        let mut next = crate::test_rng::uniform(17);
        let mut vouched = 0;
        for round in 0..20_000 {
            let span = [8, 64, 1 << 20][round % 3];
            let mut pt = || p(next(2 * span) - span, next(2 * span) - span);
            let (a, b, mut c) = (pt(), pt(), pt());
            if round % 2 == 0 {
                // near the line a → b: a few units off a point of it
                let t = next(17);
                c = p(
                    a.x + (b.x - a.x) * t / 16 + next(7) - 3,
                    a.y + (b.y - a.y) * t / 16 + next(7) - 3,
                );
            }
            if !orient_kept(a, b, c) {
                continue;
            }
            vouched += 1;
            let sign = orient(a, b, c);
            assert_ne!(sign, Ordering::Equal);
            for _ in 0..8 {
                let mut moved = |q: Point| p(4 * q.x + next(5) - 2, 4 * q.y + next(5) - 2);
                let (a4, b4, c4) = (moved(a), moved(b), moved(c));
                assert_eq!(orient(a4, b4, c4), sign, "{a:?} {b:?} {c:?}");
            }
        }
        assert!(vouched > 8_000, "{vouched}");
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

    /// The rounding by 256-bit division, plain and slow: the reference.
    fn by_division(n: I256, d: I256) -> i64 {
        let negative = n < I256::ZERO;
        let m = if negative { -n } else { n };
        let floor = m / d;
        let bits = 256 - floor.leading_zeros();
        let shift = bits.saturating_sub(53);
        let unit = d << shift;
        let q = (m * 2 + unit) / (unit * 2);
        let v = (q << shift).as_i64();
        if negative {
            -v
        } else {
            v
        }
    }

    /// Crossings of random segments (coordinates of every magnitude up to the limit,
    /// nearly parallel ones, ties), the estimate-and-correct rounding against the
    /// division, and against estimates that are far off.
    #[test]
    fn crossing_points_round_as_by_division() {
        let mut next = crate::test_rng::raw(7);
        let m = crate::grid::MAX_COORD;
        let mut checked = 0;
        while checked < 20_000 {
            let scale = 1i64 << (next() % 61);
            let mut pt = || {
                let mut v = || ((next() % (2 * scale as u64 + 1)) as i64 - scale).clamp(-m, m);
                p(v(), v())
            };
            let (a, b, c) = (pt(), pt(), pt());
            // Sometimes nearly parallel to a b, through c.
            let d = if checked % 3 == 0 {
                p(
                    (c.x + (b.x - a.x)).clamp(-m, m),
                    (c.y + (b.y - a.y) + 1).clamp(-m, m),
                )
            } else {
                pt()
            };
            let crosses = orient(a, b, c) != orient(a, b, d)
                && orient(c, d, a) != orient(c, d, b)
                && [
                    orient(a, b, c),
                    orient(a, b, d),
                    orient(c, d, a),
                    orient(c, d, b),
                ]
                .iter()
                .all(|&o| o != Ordering::Equal);
            if !crosses {
                continue;
            }
            checked += 1;
            let num = cross(c.x - a.x, c.y - a.y, d.x - c.x, d.y - c.y);
            let den = cross(b.x - a.x, b.y - a.y, d.x - c.x, d.y - c.y);
            let (num, den) = if den < 0 { (-num, -den) } else { (num, den) };
            let expected = |base: i64, delta: i64| {
                let n = I256::from(base) * I256::from(den) + I256::from(delta) * I256::from(num);
                by_division(n, I256::from(den))
            };
            let x = crossing_point(a, b, c, d);
            assert_eq!(x, p(expected(a.x, b.x - a.x), expected(a.y, b.y - a.y)));
            // The wide path from any first guess, against the narrow one.
            let delta = b.x - a.x;
            let right = quotient(delta, num, den, num as f64 / den as f64);
            for wrong in [0, 1, -1, 1 << 40, -(1 << 61)] {
                assert_eq!(quotient_wide(delta, num, den, wrong), right);
            }
            let Quotient { q, r } = right;
            assert_eq!(
                round_to_representable(a.x + q, r, den),
                expected(a.x, delta)
            );
        }
        // Ties: halves away from zero, below and beyond 2^53.
        let e = 1i64 << 53;
        for q in [
            0,
            1,
            2,
            -1,
            -2,
            -3,
            e - 2,
            e - 1,
            e,
            e + 1,
            e + 2,
            -e - 1,
            -e,
            -e + 1,
        ] {
            for (r, den) in [(0i128, 1i128), (1, 2), (1, 3), (2, 3), (0, 4), (3, 4)] {
                let n = (I256::from(q) * I256::from(den)) + I256::from(r);
                let got = round_to_representable(q, r, den);
                assert_eq!(got, by_division(n, I256::from(den)), "{q} + {r} / {den}");
            }
        }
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
    fn predicates_are_exact_on_doubled_coordinates_at_the_limit() {
        // Hot-pixel corners and ring probes double coordinates: up to 2^61 + 1.
        let m = 2 * crate::grid::MAX_COORD;
        let (a, b) = (p(-m, -m + 2), p(m, m));
        // Differences of 2^62, cross products of about 2^125, decided by a margin of 2.
        assert_eq!(orient(a, b, p(m - 1, m - 1)), Ordering::Less);
        assert_eq!(orient(a, b, p(0, 1)), Ordering::Equal);
        assert_eq!(orient(a, b, p(1 - m, 3 - m)), Ordering::Greater);
        assert_eq!(orient(a, b, p(m + 1, m + 1)), Ordering::Greater);
        assert_eq!(dot(a, b, p(m + 1, -m - 1)), {
            let (ux, uy, vx, vy) = (2 * m as i128, 2 * m as i128 - 2, 2 * m as i128 + 1, -3);
            ux * vx + uy * vy
        });
    }

    #[test]
    fn crossing_points_beyond_2_53_round_to_doubles() {
        use crate::grid::is_representable;
        let m = crate::grid::MAX_COORD;
        // A steep segment from (x0, -2) to (x0 + 1, 2) crosses y = 0 at x0 + 1/2.
        let at = |x0: i64| crossing_point(p(x0, -2), p(x0 + 1, 2), p(-m, 0), p(m, 1)).x;
        let at_y0 = |x0: i64| crossing_point(p(x0, -2), p(x0 + 1, 2), p(-m, 0), p(m, 0));
        // In [2^59, 2^60) the doubles are 128 apart.
        let b = 1 << 59;
        assert_eq!(at_y0(b + 100), p(b + 128, 0));
        assert_eq!(at_y0(b + 63), p(b, 0));
        assert_eq!(at_y0(-b - 101), p(-b - 128, 0));
        // Across the binade boundary at 2^53: 2^53 - 1/2 and 2^53 + 1/2 both round to 2^53.
        let e = 1 << 53;
        assert_eq!(at_y0(e - 1), p(e, 0));
        assert_eq!(at_y0(e), p(e, 0));
        assert_eq!(at_y0(e + 2), p(e + 2, 0));
        // A tie below 2^53 rounds away from zero.
        assert_eq!(at_y0(e - 3), p(e - 2, 0));
        // Every crossing near the limit is a double.
        for k in 0..200 {
            let x = at(m - 1000 - 37 * k);
            assert!(is_representable(x), "{x}");
        }
    }

    #[test]
    fn crossing_point_of_long_segments_at_the_limit() {
        let m = crate::grid::MAX_COORD;
        // A diagonal and a slightly tilted one: t = 1/4 of the first, (-m/2, -m/2).
        let x = crossing_point(p(-m, -m), p(m, m), p(-m, 0), p(0, -m));
        assert_eq!(x, p(-m / 2, -m / 2));
        // num of 122 bits, den of 123 bits; the exact crossing is (2.5, 2 - 8.7e-19)
        // (by rationals), and the tie rounds away from a.
        let x = crossing_point(p(-m, -m), p(m, m - 1), p(5 - m, m), p(m - 3, 7 - m));
        assert_eq!(x, p(3, 2));
    }

    #[test]
    fn area_of_a_ring_winding_many_times_at_the_limit() {
        // 40 turns around the whole grid: partial sums far beyond i128, the total 40 · 2^123.
        let m = crate::grid::MAX_COORD;
        let square = [p(-m, -m), p(m, -m), p(m, m), p(-m, m)];
        let ring: Vec<Point> = square.iter().copied().cycle().take(4 * 40 + 1).collect();
        assert_eq!(doubled_area(&ring), I256::from(40) * (I256::ONE << 123u32));
        let mut cw = ring;
        cw.reverse();
        assert_eq!(doubled_area(&cw), -I256::from(40) * (I256::ONE << 123u32));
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
