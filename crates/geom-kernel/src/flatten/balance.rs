//! Area-balanced chords: the vertices of a flattening moved off the curve so that the
//! area each chord cuts off its piece of curve is given back, while the polyline stays
//! within the tolerance of the curve.
//!
//! A chord of a convex piece lies inside it and cuts off a sliver of area about
//! `2/3 · sagitta · length`, always on the same side: over a boundary of length `L`
//! flattened to `tol` the area error is about `2/3 · tol · L`, one-sided. Here each
//! piece's signed sliver `A_i` (the exact area between the piece and its chord: Green's
//! integral of the Bézier piece, or `rx ry (Δ − sin Δ) / 2` for an arc piece of
//! parametric angle `Δ`) is shared between the chord's two ends, and vertex `i` is moved
//! along the normal of `v_{i+1} − v_{i−1}` by the distance `d_i` that adds its share
//! `T_i = (A_{i−1} + A_i) / 2`: moving one vertex by `w` changes a polygon's signed area
//! by exactly `w × (v_{i+1} − v_{i−1}) / 2`, so `d_i = 2 T_i / |v_{i+1} − v_{i−1}|`. The
//! shares sum to the slivers, so the polygon's area matches the curve's up to the
//! products of neighbouring moves (`w_i × w_{i+1} / 2`, of order `d² · turn`, smaller
//! than the slivers by the square of the chords' angle) and up to the moves that had to
//! be capped. A second pass takes the first pass's products off the shares, which leaves
//! only their change between the passes (the fourth power of the angle). On a circle `d ≈ 2/3` of the sagitta: the offset chords cross the arc.
//! The signs take care of inflections (the sliver changes side), cusps and loops (the
//! slivers are signed integrals), and straight pieces (no sliver, no move).
//!
//! **The bound.** The cuts are made to `CUT_SHARE · tol` (three fifths) and every move is
//! capped at the rest, `(1 − CUT_SHARE) · tol`. A moved chord `a' b'` with `|a' − a|,
//! |b' − b| <= d` has each point `(1−u) a' + u b'` within `d` of the chord's point
//! `(1−u) a + u b`, which is within the chord's proven bound `e <= CUT_SHARE · tol` of the
//! piece, and each point of the piece within `e` of a chord point, so within `e + d` of
//! the moved chord: the Hausdorff distance, both ways, is at most `e + d <= tol`. The cap
//! never binds when a chord's sagitta is its bound (`2/3 · 3/5 = 2/5`) and the
//! neighbouring slivers are alike; where it binds (a sharp corner, where
//! `|v_{i+1} − v_{i−1}|` is short) the bound wins and that vertex gives back less.
//!
//! Vertices at the ends of a coarse chord (a piece drawn as one chord because the answer
//! does not depend on it there) stay on the curve, so that chord stays in its piece's box;
//! their slivers go wholly to the other end of a fine chord.

use super::chord::{last_piece, piece, Scratch};
use super::Curve;

/// Where a flattening's vertices go.
///
/// # Examples
/// ```
/// use geom_kernel::flatten::Chords;
/// assert_eq!(Chords::parse("balanced"), Some(Chords::Balanced));
/// assert_eq!(Chords::default().cut_tolerance(1.0), 1.0);
/// assert_eq!(Chords::Balanced.cut_tolerance(1.0), 0.6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Chords {
    /// Every vertex on the curve: each chord lies on one side of its piece (inside a
    /// convex one), and the area error is one-sided, about `2/3 · tol · length`.
    #[default]
    OnCurve,
    /// Vertices moved off the curve so that each piece's area error is given back (see
    /// the module docs); still within the tolerance of the curve, both ways.
    Balanced,
}

/// In balanced mode the cuts are made to this share of the tolerance; the rest is the
/// largest move of a vertex.
pub const CUT_SHARE: f64 = 0.6;

impl Chords {
    /// The mode named `on_curve` or `balanced`.
    pub fn parse(name: &str) -> Option<Chords> {
        match name {
            "on_curve" => Some(Chords::OnCurve),
            "balanced" => Some(Chords::Balanced),
            _ => None,
        }
    }

    /// The tolerance the cuts are made to, for a promise of `tolerance`.
    pub fn cut_tolerance(self, tolerance: f64) -> f64 {
        match self {
            Chords::OnCurve => tolerance,
            Chords::Balanced => CUT_SHARE * tolerance,
        }
    }

    /// The largest move of a vertex off the curve, for a promise of `tolerance`.
    pub(crate) fn largest_move(self, tolerance: f64) -> f64 {
        tolerance - self.cut_tolerance(tolerance)
    }
}

fn cross(p: [f64; 2], q: [f64; 2]) -> f64 {
    p[0] * q[1] - p[1] * q[0]
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |b, i| b * (n - i) as f64 / (i + 1) as f64)
}

/// The signed area between a Bézier (control points `q`) and its chord, curve first:
/// `1/2 ∫ (B − q_0) × B' dt`, in the Bernstein basis, where
/// `∫ b_i^n b_j^(n−1) dt = C(n,i) C(n−1,j) / (2n C(2n−1, i+j))` and
/// `B' = n Σ_j (q_{j+1} − q_j) b_j^(n−1)`.
pub(crate) fn bezier_sliver(q: &[[f64; 2]]) -> f64 {
    let n = q.len() - 1;
    let at = |i: usize| [q[i][0] - q[0][0], q[i][1] - q[0][1]];
    match n {
        0 | 1 => return 0.0,
        // the weights below, worked out: `(1/3) q1 × q2`, two thirds of the control
        // triangle
        2 => return cross(at(1), at(2)) / 3.0,
        3 => {
            let (p1, p2, p3) = (at(1), at(2), at(3));
            let d = |a: [f64; 2], b: [f64; 2]| [b[0] - a[0], b[1] - a[1]];
            let (s0, s1, s2) = (p1, d(p1, p2), d(p2, p3));
            let twice = 0.3 * cross(p1, s0)
                + 0.3 * cross(p1, s1)
                + 0.15 * cross(p1, s2)
                + 0.15 * cross(p2, s0)
                + 0.3 * cross(p2, s1)
                + 0.3 * cross(p2, s2)
                + 0.05 * cross(p3, s0)
                + 0.2 * cross(p3, s1)
                + 0.5 * cross(p3, s2);
            return 0.5 * twice;
        }
        _ => {}
    }
    let mut twice = 0.0;
    for i in 1..=n {
        let p = at(i);
        for j in 0..n {
            let (a, b) = (at(j), at(j + 1));
            let step = [b[0] - a[0], b[1] - a[1]];
            twice += cross(p, step) * binomial(n, i) * binomial(n - 1, j)
                / (2.0 * binomial(2 * n - 1, i + j));
        }
    }
    0.5 * twice
}

/// `Δ − sin Δ`, without the cancellation of the difference for small `Δ`.
fn angle_minus_sine(delta: f64) -> f64 {
    if delta.abs() < 0.25 {
        let d2 = delta * delta;
        // Δ³/6 − Δ⁵/120 + Δ⁷/5040 − Δ⁹/362880: the next term is below 1e-17 of the first
        delta * d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0)))
    } else {
        delta - delta.sin()
    }
}

/// The signed area between the part `[t0, t1]` of a curve and its chord, curve first.
///
/// # Examples
/// ```
/// use geom_kernel::flatten::{sliver, Curve, EllipseArc};
/// use std::f64::consts::PI;
/// let half = Curve::Arc(EllipseArc::circle([0.0, 0.0], 1.0, 0.0, PI));
/// assert!((sliver(&half, 0.0, 1.0) - PI / 2.0).abs() < 1e-15);
/// let arch = [[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]];
/// // two thirds of the control triangle, clockwise
/// assert!((sliver(&Curve::Bezier(&arch), 0.0, 1.0) + 4.0 / 3.0).abs() < 1e-15);
/// ```
pub fn sliver(curve: &Curve<'_>, t0: f64, t1: f64) -> f64 {
    sliver_with(curve, t0, t1, &mut Scratch::default())
}

fn sliver_with(curve: &Curve<'_>, t0: f64, t1: f64, scratch: &mut Scratch) -> f64 {
    match curve {
        Curve::Bezier(points) if points.len() <= 2 => 0.0,
        Curve::Bezier(points) => {
            piece(points, t0, t1, scratch);
            bezier_sliver(last_piece(scratch))
        }
        Curve::Arc(arc) => 0.5 * arc.rx * arc.ry * angle_minus_sine(arc.sweep * (t1 - t0)),
    }
}

/// One ring of a flattening to balance: per vertex its point, the curve and parameter
/// its chord starts at, and whether that chord is coarse.
pub(crate) struct RingVertices<'r> {
    pub coords: &'r mut [[f64; 2]],
    pub curve: &'r [i64],
    pub parameter: &'r [f64],
    pub coarse: &'r [bool],
}

/// Moves the ring's vertices so that its chords give back their slivers (see the module
/// docs), each by at most `largest_move`.
pub(crate) fn balance_ring(
    curves: &[Curve<'_>],
    ring: RingVertices<'_>,
    largest_move: f64,
    scratch: &mut Scratch,
) {
    let n = ring.coords.len();
    if n < 3 {
        return;
    }
    let next = |i: usize| (i + 1) % n;
    let prev = |i: usize| (i + n - 1) % n;
    let fixed = |i: usize| ring.coarse[i] || ring.coarse[prev(i)];
    let mut share = vec![0.0; n];
    for i in 0..n {
        let (a, b) = (fixed(i), fixed(next(i)));
        if ring.coarse[i] || (a && b) {
            continue;
        }
        let c = ring.curve[i];
        let t0 = ring.parameter[i];
        let j = next(i);
        let t1 = if ring.curve[j] == c && ring.parameter[j] > t0 {
            ring.parameter[j]
        } else {
            1.0
        };
        let area = sliver_with(&curves[c as usize], t0, t1, scratch);
        match (a, b) {
            (false, false) => {
                share[i] += 0.5 * area;
                share[j] += 0.5 * area;
            }
            (true, _) => share[j] += area,
            (_, true) => share[i] += area,
        }
    }
    let mut moves = moves_for(ring.coords, &share, largest_move);
    // the moves' products with their neighbours' (`w_i × w_{i+1} / 2`, one per chord)
    // change the area too: taken off the shares once, they are left only as they change
    // between the two passes, two orders of the chord's angle further down
    let products: Vec<f64> = (0..n)
        .map(|i| 0.5 * cross(moves[i], moves[next(i)]))
        .collect();
    for i in 0..n {
        if share[i] != 0.0 {
            share[i] -= 0.5 * (products[prev(i)] + products[i]);
        }
    }
    moves = moves_for(ring.coords, &share, largest_move);
    for (v, w) in ring.coords.iter_mut().zip(&moves) {
        v[0] += w[0];
        v[1] += w[1];
    }
}

/// Each vertex's move along the normal of its neighbours' chord `c = v_{i+1} − v_{i−1}`
/// that adds `share[i]` of area (`w = k (c_y, −c_x)` adds `w × c / 2 = k |c|² / 2`),
/// shortened to `largest_move`.
fn moves_for(coords: &[[f64; 2]], share: &[f64], largest_move: f64) -> Vec<[f64; 2]> {
    let n = coords.len();
    (0..n)
        .map(|i| {
            let (p, q) = (coords[(i + n - 1) % n], coords[(i + 1) % n]);
            let c = [q[0] - p[0], q[1] - p[1]];
            let span = c[0] * c[0] + c[1] * c[1];
            if share[i] == 0.0 || span == 0.0 {
                return [0.0, 0.0];
            }
            let mut k = 2.0 * share[i] / span;
            let distance = k.abs() * span.sqrt();
            if distance > largest_move {
                k *= largest_move / distance;
            }
            [k * c[1], -k * c[0]]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flatten::EllipseArc;
    use std::f64::consts::PI;

    fn shoelace(points: &[[f64; 2]]) -> f64 {
        let n = points.len();
        0.5 * (0..n)
            .map(|i| cross(points[i], points[(i + 1) % n]))
            .sum::<f64>()
    }

    /// The Bernstein-basis sum for any degree, as `bezier_sliver` makes it for degree 4
    /// and up (degree-raising a curve keeps it, so this checks the closed forms).
    fn raised(q: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let n = q.len();
        (0..=n)
            .map(|i| {
                let u = i as f64 / n as f64;
                let lo = if i > 0 { q[i - 1] } else { q[0] };
                let hi = if i < n { q[i] } else { q[n - 1] };
                [u * lo[0] + (1.0 - u) * hi[0], u * lo[1] + (1.0 - u) * hi[1]]
            })
            .collect()
    }

    #[test]
    fn the_closed_forms_agree_with_the_general_sum() {
        let quadratic = [[0.0, 0.0], [1.0, 2.0], [2.0, 0.5]];
        let cubic = [[0.5, 0.0], [0.0, 1.0], [1.5, 1.2], [1.0, -0.3]];
        for q in [&quadratic[..], &cubic[..]] {
            let twice_raised = raised(&raised(q));
            assert!((bezier_sliver(q) - bezier_sliver(&twice_raised)).abs() < 1e-14);
        }
    }

    #[test]
    fn a_cubic_sliver_is_its_green_area() {
        // the cubic (0,0) (0,1) (1,1) (1,0) closed by its chord: 3/5 of the unit square,
        // clockwise
        let q = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
        assert!((bezier_sliver(&q) + 0.6).abs() < 1e-15);
        // an s-curve's two lobes cancel
        let s = [[0.0, 0.0], [1.0, 1.0], [2.0, -1.0], [3.0, 0.0]];
        assert!(bezier_sliver(&s).abs() < 1e-15);
    }

    #[test]
    fn a_balanced_regular_polygon_has_the_discs_area() {
        let arc = EllipseArc::circle([0.0, 0.0], 1.0, 0.0, 2.0 * PI);
        let curves = [Curve::Arc(arc)];
        let n = 64;
        let parameter: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
        let mut coords: Vec<[f64; 2]> = parameter.iter().map(|&t| arc.point(t)).collect();
        let inscribed = shoelace(&coords);
        let ring = RingVertices {
            coords: &mut coords,
            curve: &vec![0; n],
            parameter: &parameter,
            coarse: &vec![false; n],
        };
        balance_ring(&curves, ring, 1.0, &mut Scratch::default());
        let balanced = shoelace(&coords);
        // what is left is the change in the products of neighbouring moves between the
        // two passes, far below (angle²/24) of the inscribed polygon's error
        let angle = 2.0 * PI / n as f64;
        assert!((PI - inscribed) > 1e-3);
        let left = (PI - balanced).abs() / (PI - inscribed);
        assert!(left < angle.powi(4) / 24.0, "{left}");
        // the vertices sit outside by about 2/3 of the sagitta
        let sagitta = 1.0 - (PI / n as f64).cos();
        let out = (coords[5][0].hypot(coords[5][1]) - 1.0) / sagitta;
        assert!((out - 2.0 / 3.0).abs() < 1e-3, "{out}");
    }

    #[test]
    fn moves_are_capped_and_coarse_ends_stay() {
        let arc = EllipseArc::circle([0.0, 0.0], 1.0, 0.0, 2.0 * PI);
        let curves = [Curve::Arc(arc)];
        let parameter = [0.0, 0.25, 0.5, 0.75];
        let mut coords: Vec<[f64; 2]> = parameter.iter().map(|&t| arc.point(t)).collect();
        let before = coords.clone();
        let coarse = [false, false, true, false];
        let ring = RingVertices {
            coords: &mut coords,
            curve: &[0; 4],
            parameter: &parameter,
            coarse: &coarse,
        };
        balance_ring(&curves, ring, 0.01, &mut Scratch::default());
        for (v, w) in coords.iter().zip(&before) {
            assert!((v[0] - w[0]).hypot(v[1] - w[1]) <= 0.01 * (1.0 + 1e-12));
        }
        assert_eq!(coords[2], before[2]);
        assert_eq!(coords[3], before[3]);
        assert_ne!(coords[1], before[1]);
    }
}
