//! The first guess of where to cut a Bézier, which keeps the chord count small (the
//! chord check in `chord` makes the bound hold whatever the guess).
//!
//! * Quadratics: Levien's closed-form subdivision ("Flattening quadratic Béziers",
//!   2019, as in kurbo): the curve is mapped onto the parabola `y = x^2`, where the
//!   chords a tolerance needs are an integral of `(1 + 4x^2)^(-1/4)`, approximated in
//!   closed form; cutting that integral into equal parts spreads the error evenly.
//! * Cubics: kurbo's scheme: `ceil((sqrt(3)/36 |P3 - 3P2 + 3P1 - P0| / (0.1 tol))^(1/3))`
//!   equal pieces, each approximated by its midpoint quadratic, one Levien count shared
//!   across them for the remaining `0.9 tol`, the cuts read back as cubic parameters.
//!
//! The arithmetic follows geom's numpy reference (`geom/curves/flatten.py`) operation for
//! operation, so both make the same cuts.

use super::chord::{piece, Scratch};

/// Levien's approximation's constant for the integral (his `D`).
const INTEGRAL_D: f64 = 0.67;
/// Levien's approximation's constant for the inverse (his `B`).
const INVERSE_B: f64 = 0.39;
/// A Levien count beyond this is a tolerance below `f64` resolution of the curve: the
/// guess falls back to one cut per quadratic and the chord check does the rest.
const MAX_LEVIEN_COUNT: f64 = 1e7;
/// At most this many midpoint quadratics for one cubic.
const MAX_CUBIC_PIECES: f64 = 100_000.0;

/// Levien's closed-form approximation of `integral (1 + 4x^2)^(-1/4) dx`.
fn parabola_integral(x: f64) -> f64 {
    x / (1.0 - INTEGRAL_D + (INTEGRAL_D.powf(4.0) + 0.25 * x * x).sqrt().sqrt())
}

/// The approximate inverse of [`parabola_integral`].
fn parabola_inverse(x: f64) -> f64 {
    x * (1.0 - INVERSE_B + (INVERSE_B * INVERSE_B + 0.25 * x * x).sqrt())
}

/// `np.sign`: NaN stays NaN (and so equals nothing).
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else if x == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

/// One quadratic mapped onto the parabola: its integral's ends, where the inverse starts
/// and its scale, and its share of the chord count.
#[derive(Debug, Clone, Copy)]
struct ParabolaMap {
    a0: f64,
    a2: f64,
    u0: f64,
    uscale: f64,
    value: f64,
}

fn parabola_map(q: &[[f64; 2]; 3], sqrt_tol: f64) -> ParabolaMap {
    let [p0, p1, p2] = *q;
    let d01 = [p1[0] - p0[0], p1[1] - p0[1]];
    let d12 = [p2[0] - p1[0], p2[1] - p1[1]];
    let dd = [d01[0] - d12[0], d01[1] - d12[1]];
    let across = (p2[0] - p0[0]) * dd[1] - (p2[1] - p0[1]) * dd[0];
    let x0 = (d01[0] * dd[0] + d01[1] * dd[1]) / across;
    let x2 = (d12[0] * dd[0] + d12[1] * dd[1]) / across;
    let scale = (across / (dd[0].hypot(dd[1]) * (x2 - x0))).abs();
    let (a0, a2) = (parabola_integral(x0), parabola_integral(x2));
    let da = (a2 - a0).abs();
    let sqrt_scale = scale.sqrt();
    // a piece holding the parabola's vertex (the curvature peak) is counted from the
    // vertex outwards, where the parabola is within tolerance of flat
    let value = if sign(x0) == sign(x2) {
        da * sqrt_scale
    } else {
        let xmin = sqrt_tol / sqrt_scale;
        sqrt_tol * da / parabola_integral(xmin)
    };
    let value = if scale.is_finite() && value.is_finite() {
        value
    } else {
        0.0
    };
    let (u0, u2) = (parabola_inverse(a0), parabola_inverse(a2));
    ParabolaMap {
        a0,
        a2,
        u0,
        uscale: 1.0 / (u2 - u0),
        value,
    }
}

/// numpy's pairwise summation (`np.add.reduce` on a contiguous float64 array), so the
/// total matches the reference's to the last bit.
fn pairwise_sum(values: &[f64]) -> f64 {
    let n = values.len();
    if n < 8 {
        let mut total = -0.0;
        for &v in values {
            total += v;
        }
        total
    } else if n <= 128 {
        let mut r = [0.0; 8];
        r.copy_from_slice(&values[..8]);
        let mut i = 8;
        while i < n - n % 8 {
            for (j, slot) in r.iter_mut().enumerate() {
                *slot += values[i + j];
            }
            i += 8;
        }
        let mut total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for &v in &values[i..] {
            total += v;
        }
        total
    } else {
        let half = n / 2;
        let half = half - half % 8;
        pairwise_sum(&values[..half]) + pairwise_sum(&values[half..])
    }
}

/// Levien's cuts over a chain of quadratics (the chain's parameter `k / len` is the
/// start of quadratic `k`), appended to `out`; `0` and `1` are left to the caller.
fn levien_chain(quads: &[[[f64; 2]; 3]], tolerance: f64, out: &mut Vec<f64>) {
    let sqrt_tol = tolerance.sqrt();
    let maps: Vec<ParabolaMap> = quads.iter().map(|q| parabola_map(q, sqrt_tol)).collect();
    let values: Vec<f64> = maps.iter().map(|m| m.value).collect();
    let total = pairwise_sum(&values);
    let count = (0.5 * total / sqrt_tol).ceil().max(1.0);
    let pieces = quads.len() as f64;
    if !total.is_finite() || !count.is_finite() || count > MAX_LEVIEN_COUNT {
        out.extend((1..quads.len()).map(|k| k as f64 * (1.0 / pieces)));
        return;
    }
    let count = count as usize;
    let mut cumulative = Vec::with_capacity(values.len() + 1);
    let mut running = 0.0;
    cumulative.push(0.0);
    for (k, &v) in values.iter().enumerate() {
        // np.cumsum starts from the first value itself
        running = if k == 0 { v } else { running + v };
        cumulative.push(running);
    }
    let step = total / count as f64;
    for i in 1..count {
        let target = i as f64 * step;
        // side="right": the first cumulative value above the target, minus one
        let found = cumulative.partition_point(|&c| c <= target);
        let which = found.saturating_sub(1).min(quads.len() - 1);
        let map = maps[which];
        let fraction = if map.value > 0.0 {
            (target - cumulative[which]) / map.value
        } else {
            0.5
        };
        let a = map.a0 + (map.a2 - map.a0) * fraction;
        let local = (parabola_inverse(a) - map.u0) * map.uscale;
        let local = if local.is_finite() { local } else { fraction };
        out.push((which as f64 + local.clamp(0.0, 1.0)) / pieces);
    }
}

/// Levien's guess for a quadratic Bézier, appended to `out`.
pub(crate) fn quadratic(points: &[[f64; 2]], tolerance: f64, out: &mut Vec<f64>) {
    levien_chain(&[[points[0], points[1], points[2]]], tolerance, out);
}

/// kurbo's guess for a cubic Bézier (midpoint quadratics, one Levien count), appended to
/// `out`.
pub(crate) fn cubic(
    points: &[[f64; 2]],
    tolerance: f64,
    out: &mut Vec<f64>,
    scratch: &mut Scratch,
) {
    let [p0, p1, p2, p3] = [points[0], points[1], points[2], points[3]];
    let third = [
        p3[0] - 3.0 * p2[0] + 3.0 * p1[0] - p0[0],
        p3[1] - 3.0 * p2[1] + 3.0 * p1[1] - p0[1],
    ];
    let quad_error = 3f64.sqrt() / 36.0 * third[0].hypot(third[1]);
    let share = 0.1 * tolerance;
    let count = if quad_error > 0.0 {
        (quad_error / share).powf(1.0 / 3.0).ceil().max(1.0)
    } else {
        1.0
    };
    // NaN (an infinite error) falls to the cap too
    let count = if count <= MAX_CUBIC_PIECES {
        count as usize
    } else {
        MAX_CUBIC_PIECES as usize
    };
    let edges: Vec<f64> = (0..=count)
        .map(|i| {
            if i == count {
                1.0
            } else {
                i as f64 * (1.0 / count as f64)
            }
        })
        .collect();
    let quads: Vec<[[f64; 2]; 3]> = edges
        .windows(2)
        .map(|w| {
            piece(points, w[0], w[1], scratch);
            let q = super::chord::last_piece(scratch);
            // the midpoint quadratic of a cubic piece: control (3 (Q1 + Q2) - Q0 - Q3) / 4
            let control = [
                (3.0 * (q[1][0] + q[2][0]) - q[0][0] - q[3][0]) / 4.0,
                (3.0 * (q[1][1] + q[2][1]) - q[0][1] - q[3][1]) / 4.0,
            ];
            [q[0], control, q[3]]
        })
        .collect();
    levien_chain(&quads, tolerance - share, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairwise_sum_adds_every_value() {
        let values: Vec<f64> = (0..300).map(|i| i as f64).collect();
        assert_eq!(pairwise_sum(&values), 299.0 * 300.0 / 2.0);
        assert_eq!(pairwise_sum(&values[..5]), 10.0);
        assert_eq!(pairwise_sum(&values[..20]), 190.0);
    }

    #[test]
    fn a_straight_quadratic_needs_no_cut() {
        let mut out = vec![];
        quadratic(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]], 0.1, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn the_arch_gets_levien_s_count() {
        // the reference's doctest: 9 chords at 0.01
        let mut out = vec![];
        quadratic(&[[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]], 0.01, &mut out);
        assert_eq!(out.len() + 1, 9);
        assert!(out.windows(2).all(|w| w[0] < w[1]));
    }
}
