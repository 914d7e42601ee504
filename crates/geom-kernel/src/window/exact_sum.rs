//! Exact signs of sums of products of doubles, at any magnitudes.
//!
//! The window splices rings whose coordinates span the whole `f64` range (a unit square
//! beside `1e300`), past what the validator's scaled expansions cover (`2^930`). Every
//! finite double is `m · 2^e` with an integer `|m| < 2^53` and `-1074 <= e <= 971`, so
//! a product of two is `(ma · mb) · 2^(ea + eb)`: a 106-bit integer at a bit position in
//! `[-2148, 1942]`. Such products are added exactly into two fixed-point integers (the
//! positive terms and the negative ones) wide enough for every position and `2^60`
//! terms; the sign of the sum is the comparison of the two. Orientation, ring area and
//! point-in-ring tests all reduce to such sums.

use std::cmp::Ordering;

/// The bit position of `2^-2148`, the least significant bit of any product.
const LOWEST: i32 = -2148;
/// 64-bit limbs: `1942 + 106 - (-2148) = 4196` bits, plus 60 of headroom for carries.
const LIMBS: usize = 67;

/// An exact sum of products of doubles (see the module documentation).
pub(crate) struct ProductSum {
    positive: Box<[u64; LIMBS]>,
    negative: Box<[u64; LIMBS]>,
}

/// `x = ±m · 2^e` as (negative, m, e), `None` for zero.
fn decompose(x: f64) -> Option<(bool, u64, i32)> {
    if x == 0.0 {
        return None;
    }
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    Some((bits >> 63 == 1, m, e))
}

impl ProductSum {
    pub fn new() -> Self {
        ProductSum {
            positive: Box::new([0; LIMBS]),
            negative: Box::new([0; LIMBS]),
        }
    }

    /// Adds `a · b` exactly (both finite).
    pub fn add(&mut self, a: f64, b: f64) {
        self.add_signed(a, b, false);
    }

    /// Subtracts `a · b` exactly (both finite).
    pub fn sub(&mut self, a: f64, b: f64) {
        self.add_signed(a, b, true);
    }

    fn add_signed(&mut self, a: f64, b: f64, negate: bool) {
        let (Some((sa, ma, ea)), Some((sb, mb, eb))) = (decompose(a), decompose(b)) else {
            return;
        };
        let value = u128::from(ma) * u128::from(mb);
        let at = (ea + eb - LOWEST) as usize;
        let target = if sa ^ sb ^ negate {
            &mut self.negative
        } else {
            &mut self.positive
        };
        let (limb, shift) = (at / 64, at % 64);
        let (lo, hi) = (value as u64, (value >> 64) as u64);
        let words = if shift == 0 {
            [lo, hi, 0]
        } else {
            [
                lo << shift,
                (lo >> (64 - shift)) | (hi << shift),
                hi >> (64 - shift),
            ]
        };
        let mut carry = false;
        let mut i = limb;
        for w in words {
            let (s1, c1) = target[i].overflowing_add(w);
            let (s2, c2) = s1.overflowing_add(u64::from(carry));
            target[i] = s2;
            carry = c1 || c2;
            i += 1;
        }
        while carry && i < LIMBS {
            let (s, c) = target[i].overflowing_add(1);
            target[i] = s;
            carry = c;
            i += 1;
        }
    }

    /// The sign of the sum.
    pub fn sign(&self) -> Ordering {
        for i in (0..LIMBS).rev() {
            match self.positive[i].cmp(&self.negative[i]) {
                Ordering::Equal => continue,
                other => return other,
            }
        }
        Ordering::Equal
    }
}

/// The exact sign of the doubled signed area of `a, b, c`: `Greater` when `c` is left of
/// the line from `a` to `b`. Written as `a × b + b × c + c × a` (cross products of
/// position vectors), a sum of products of the coordinates themselves.
pub(crate) fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Ordering {
    let mut s = ProductSum::new();
    for (u, v) in [(a, b), (b, c), (c, a)] {
        s.add(u[0], v[1]);
        s.sub(u[1], v[0]);
    }
    s.sign()
}

/// The exact sign of a closed ring's signed area (`Greater`: counter-clockwise).
pub(crate) fn area_sign(ring: &[[f64; 2]]) -> Ordering {
    let mut s = ProductSum::new();
    for (i, &u) in ring.iter().enumerate() {
        let v = ring[(i + 1) % ring.len()];
        s.add(u[0], v[1]);
        s.sub(u[1], v[0]);
    }
    s.sign()
}

/// `ring` turned to the right-hand rule, counter-clockwise for a shell and clockwise for
/// a hole (exactly); `None` when it encloses no area.
pub(crate) fn to_right_hand(ring: &mut [[f64; 2]], shell: bool) -> Option<()> {
    let want = if shell {
        Ordering::Greater
    } else {
        Ordering::Less
    };
    match area_sign(ring) {
        Ordering::Equal => return None,
        s if s != want => ring.reverse(),
        _ => {}
    }
    Some(())
}

/// Whether `p` is strictly inside the closed ring (crossing number, exact); `None` when
/// `p` is on it.
pub(crate) fn inside_ring(ring: &[[f64; 2]], p: [f64; 2]) -> Option<bool> {
    let mut inside = false;
    for (i, &a) in ring.iter().enumerate() {
        let b = ring[(i + 1) % ring.len()];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            // The edge spans the horizontal through p: p is left of it (the crossing is
            // to p's right) when orient has the sign of the edge's upward direction.
            let side = orient(a, b, p);
            if side == Ordering::Equal {
                return None;
            }
            if (side == Ordering::Greater) == (b[1] > a[1]) {
                inside = !inside;
            }
        } else if a[1] == p[1] && b[1] == p[1] && a[0].min(b[0]) <= p[0] && p[0] <= a[0].max(b[0]) {
            return None;
        }
    }
    Some(inside)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_at_the_ends_of_the_range_cancel_exactly() {
        let mut s = ProductSum::new();
        s.add(1e300, 1e300);
        s.add(f64::MIN_POSITIVE * 2f64.powi(-52), 5e-324);
        s.sub(1e300, 1e300);
        assert_eq!(s.sign(), Ordering::Greater);
        s.sub(5e-324, 5e-324);
        assert_eq!(s.sign(), Ordering::Equal);
        s.add(-f64::MAX, f64::MAX);
        assert_eq!(s.sign(), Ordering::Less);
    }

    #[test]
    fn orientation_beside_huge_points_is_exact() {
        // The unit point is left of the line from (1e300, 0) to (0, 1e300) (the origin's
        // side); in f64 the determinant is all rounding.
        let (a, b) = ([1e300, 0.0], [0.0, 1e300]);
        assert_eq!(orient(a, b, [1.0, 1.0]), Ordering::Greater);
        assert_eq!(orient(b, a, [1.0, 1.0]), Ordering::Less);
        assert_eq!(
            orient([0.0, 0.0], [1e300, 1e300], [1.0, 1.0]),
            Ordering::Equal
        );
        assert_eq!(
            orient([0.0, 0.0], [1e300, 1e300], [1.0, 1.0 + f64::EPSILON]),
            Ordering::Greater
        );
    }

    #[test]
    fn ring_area_sign_and_inside() {
        let ring = [[0.0, 0.0], [1e300, 0.0], [0.0, 1e300]];
        assert_eq!(area_sign(&ring), Ordering::Greater);
        let reversed = [[0.0, 0.0], [0.0, 1e300], [1e300, 0.0]];
        assert_eq!(area_sign(&reversed), Ordering::Less);
        assert_eq!(inside_ring(&ring, [1.0, 1.0]), Some(true));
        assert_eq!(inside_ring(&ring, [-1.0, 1.0]), Some(false));
        assert_eq!(inside_ring(&ring, [0.0, 1.0]), None);
    }
}
