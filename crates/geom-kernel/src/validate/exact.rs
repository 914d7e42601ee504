//! Exact predicates on the float64 coordinates themselves (no grid): the sign of an
//! orientation determinant, an exact ring area sign, and the angular order of directions
//! around a point.
//!
//! The arithmetic is Shewchuk's ("Adaptive Precision Floating-Point Arithmetic and Fast
//! Robust Geometric Predicates", 1997): a sum or product of two doubles is the double
//! nearest to it plus an exactly representable error (`two_sum`, `two_product` with a
//! fused multiply-add), so a determinant is an exact *expansion* of doubles whose sign is
//! the sign of its largest component. That is exact as long as no product underflows
//! and no sum overflows; [`Scale`] multiplies every coordinate by one power of two
//! (which changes no sign, no equality and no order) so that every nonzero magnitude
//! lies in `[2^-430, 2^500]`, where neither can happen.

use std::cmp::Ordering;

/// A point in scaled coordinates.
pub(crate) type P = [f64; 2];

/// The largest scaled magnitude: products of differences stay below `2^1002`.
const TOP: i32 = 500;
/// The smallest nonzero scaled magnitude: its ulp is `2^-482`, products of such ulps
/// `2^-964`, above the normal range's floor, so every product's error term is exact.
const BOTTOM: i32 = -430;

/// The power of two the validator multiplies every coordinate by.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scale {
    exponent: i32,
}

/// `x * 2^k`, exact while the result is in range (it is, by [`Scale::fit`]).
fn times_power_of_two(mut x: f64, mut k: i32) -> f64 {
    while k > 0 {
        let step = k.min(1000);
        x *= 2f64.powi(step);
        k -= step;
    }
    while k < 0 {
        let step = k.max(-1000);
        x *= 2f64.powi(step);
        k -= step;
    }
    x
}

/// `e` with `2^e <= |x| < 2^(e+1)` for a finite nonzero `x`, subnormals included.
fn exponent(x: f64) -> i32 {
    let bits = x.abs().to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        exponent(x * 2f64.powi(64)) - 64
    } else {
        biased - 1023
    }
}

impl Scale {
    /// The scale for coordinates whose nonzero magnitudes span `[min, max]`, or `None`
    /// when no power of two brings them into `[2^-430, 2^500]` (a span over `2^930`).
    pub(crate) fn fit(min: f64, max: f64) -> Option<Scale> {
        if max == 0.0 {
            return Some(Scale { exponent: 0 });
        }
        let shift = TOP - 1 - exponent(max);
        (exponent(min) + shift >= BOTTOM).then_some(Scale { exponent: shift })
    }

    pub(crate) fn apply(self, [x, y]: [f64; 2]) -> P {
        // `+ 0.0` makes -0 into +0, so that equal points have equal bits.
        [
            times_power_of_two(x, self.exponent) + 0.0,
            times_power_of_two(y, self.exponent) + 0.0,
        ]
    }

    /// The point in the caller's coordinates (approximate only for computed points).
    pub(crate) fn undo(self, [x, y]: P) -> [f64; 2] {
        [
            times_power_of_two(x, -self.exponent),
            times_power_of_two(y, -self.exponent),
        ]
    }
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// An exact sum of doubles, kept nonoverlapping with the largest component last.
#[derive(Default)]
struct Expansion {
    parts: Vec<f64>,
}

impl Expansion {
    /// Adds `x` exactly (Shewchuk's GROW-EXPANSION with zero elimination).
    fn add(&mut self, x: f64) {
        let mut q = x;
        let mut kept = 0;
        for i in 0..self.parts.len() {
            let (s, e) = two_sum(q, self.parts[i]);
            q = s;
            if e != 0.0 {
                self.parts[kept] = e;
                kept += 1;
            }
        }
        self.parts.truncate(kept);
        if q != 0.0 {
            self.parts.push(q);
        }
    }

    /// Adds `sign * a * b` exactly, `a` and `b` each an exact difference `hi + lo`.
    fn add_product(&mut self, a: (f64, f64), b: (f64, f64), negate: bool) {
        for x in [a.0, a.1] {
            for y in [b.0, b.1] {
                let (p, e) = two_product(x, y);
                let (p, e) = if negate { (-p, -e) } else { (p, e) };
                self.add(e);
                self.add(p);
            }
        }
    }

    fn sign(&self) -> Ordering {
        self.parts.last().map_or(Ordering::Equal, |x| {
            x.partial_cmp(&0.0).unwrap_or(Ordering::Equal)
        })
    }
}

fn two_diff(a: f64, b: f64) -> (f64, f64) {
    two_sum(a, -b)
}

/// Shewchuk's error bound for the floating-point orientation: `(3 + 16 eps) eps`.
const ORIENT_BOUND: f64 = 3.330_669_073_875_472e-16;

/// The exact sign of the doubled signed area of `a, b, c`: `Greater` when `c` is left
/// of the line from `a` to `b` (counter-clockwise), `Equal` when the three are collinear.
pub(crate) fn orient(a: P, b: P, c: P) -> Ordering {
    let left = (a[0] - c[0]) * (b[1] - c[1]);
    let right = (a[1] - c[1]) * (b[0] - c[0]);
    let det = left - right;
    let bound = ORIENT_BOUND * (left.abs() + right.abs());
    if det > bound {
        return Ordering::Greater;
    }
    if -det > bound {
        return Ordering::Less;
    }
    let mut sum = Expansion::default();
    let (acx, acy) = (two_diff(a[0], c[0]), two_diff(a[1], c[1]));
    let (bcx, bcy) = (two_diff(b[0], c[0]), two_diff(b[1], c[1]));
    sum.add_product(acx, bcy, false);
    sum.add_product(acy, bcx, true);
    sum.sign()
}

/// The exact sign of a ring's signed area (`Greater`: counter-clockwise): the sum of
/// the orientations of the fan from its first vertex, accumulated in one expansion.
pub(crate) fn area_sign(pts: &[P]) -> Ordering {
    let mut sum = Expansion::default();
    let o = pts[0];
    for w in pts[1..].windows(2) {
        let (ax, ay) = (two_diff(w[0][0], o[0]), two_diff(w[0][1], o[1]));
        let (bx, by) = (two_diff(w[1][0], o[0]), two_diff(w[1][1], o[1]));
        sum.add_product(ax, by, false);
        sum.add_product(ay, bx, true);
    }
    sum.sign()
}

/// Whether `p` lies on the closed box of `a, b` (with collinearity, on the segment).
pub(crate) fn in_box(a: P, b: P, p: P) -> bool {
    a[0].min(b[0]) <= p[0]
        && p[0] <= a[0].max(b[0])
        && a[1].min(b[1]) <= p[1]
        && p[1] <= a[1].max(b[1])
}

/// Angular order of the directions from `center` to `u` and to `v`, counter-clockwise
/// from the positive x axis; exact (a half-plane test, then one orientation).
pub(crate) fn angle_cmp(center: P, u: P, v: P) -> Ordering {
    let half = |q: P| q[1] < center[1] || (q[1] == center[1] && q[0] < center[0]);
    match (half(u), half(v)) {
        (false, true) => Ordering::Less,
        (true, false) => Ordering::Greater,
        _ => orient(center, v, u),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_is_exact_where_floats_round() {
        // c is 2^-60-ish off the line through a and b: the float determinant is 0.
        let (a, b) = ([0.1, 0.1], [1e6, 1e6]);
        assert_eq!(orient(a, b, [0.5, 0.5]), Ordering::Equal);
        let off = [0.5, f64::from_bits(0.5f64.to_bits() + 1)];
        assert_eq!(orient(a, b, off), Ordering::Greater);
        assert_eq!(orient(b, a, off), Ordering::Less);
        // Shewchuk's classic near-collinear triple: only the exact sum gets it right.
        let p = [0.5 + 2f64.powi(-52), 0.5];
        assert_eq!(orient([12.0, 12.0], [24.0, 24.0], p), Ordering::Less);
    }

    #[test]
    fn scale_keeps_wide_ranges_exact() {
        let s = Scale::fit(1e-300, 1e-280).unwrap();
        let p = s.apply([1e-300, 3e-290]);
        assert_eq!(s.undo(p), [1e-300, 3e-290]);
        assert!(Scale::fit(1e-300, 1e300).is_none());
    }

    #[test]
    fn area_sign_of_a_square() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(area_sign(&sq), Ordering::Greater);
        let line = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]];
        assert_eq!(area_sign(&line), Ordering::Equal);
    }
}
