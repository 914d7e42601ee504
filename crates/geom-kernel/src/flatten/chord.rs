//! The chord check: a proven bound on the Hausdorff distance between a piece of a Bézier
//! and its chord, and the halving that applies it until every chord passes.
//!
//! A piece `[a, b]` of a Bézier has control points `Q_0..Q_n` (its blossom values). The
//! curve minus the chord's linear parametrisation is a Bézier with control points
//! `e_i = Q_i - (Q_0 + i/n (Q_n - Q_0))`, zero at both ends. When the piece's projection
//! onto the chord is monotone (every control polygon step has a non-negative component
//! along it), every point of the curve and of the chord has a partner with the same
//! projection, so the distance is the largest perpendicular offset: for quadratics
//! `|e_1⊥| / 2`, for cubics the exact maximum of `3s(1-s)((1-s) a + s b)`, otherwise the
//! largest `|e_i⊥|`. Without monotonicity the parametric bound `max |e_i|` (convex hull
//! property) is used. The first guess of where to cut may be poor at cusps and loops;
//! this check is what makes the bound hold there.

/// Pieces narrower than `2^-60` in `t` are accepted as they are: their chords are below
/// `f64` resolution of any curve.
pub(crate) const MAX_HALVINGS: u32 = 60;

/// Béziers of fewer than this degree are split on the stack.
const SMALL: usize = 8;

/// Scratch buffers for computing pieces without allocating per piece.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    level: Vec<[f64; 2]>,
    piece: Vec<[f64; 2]>,
}

#[inline]
fn lerp(p: [f64; 2], q: [f64; 2], t: f64) -> [f64; 2] {
    // (1 - t) p + t q, in the order geom's numpy reference evaluates it
    [(1.0 - t) * p[0] + t * q[0], (1.0 - t) * p[1] + t * q[1]]
}

/// The Bézier with control `points` at `t` (de Casteljau).
pub(crate) fn point_at(points: &[[f64; 2]], t: f64, scratch: &mut Vec<[f64; 2]>) -> [f64; 2] {
    scratch.clear();
    scratch.extend_from_slice(points);
    for len in (1..points.len()).rev() {
        for i in 0..len {
            scratch[i] = lerp(scratch[i], scratch[i + 1], t);
        }
    }
    scratch[0]
}

/// Control points of the piece `[a, b]` of a Bézier, written into `out`.
///
/// Control point `i` is the blossom `B(a, ..., a, b, ..., b)` with `n - i` copies of
/// `a`: de Casteljau steps at `a`, then at `b`.
pub(crate) fn piece(points: &[[f64; 2]], a: f64, b: f64, scratch: &mut Scratch) {
    let n = points.len() - 1;
    scratch.piece.clear();
    if n < SMALL {
        // The same lerps in the same order as below (so the same bits), with the levels
        // after the steps at `a` shared between the control points that start with them,
        // on the stack: 16 lerps for a cubic instead of 24.
        let mut level = [[0.0; 2]; SMALL];
        level[..=n].copy_from_slice(points);
        let mut out = [[0.0; 2]; SMALL];
        for s in 0..=n {
            if s > 0 {
                for k in 0..=n - s {
                    level[k] = lerp(level[k], level[k + 1], a);
                }
            }
            let i = n - s;
            let mut tail = level;
            for j in 0..i {
                for k in 0..i - j {
                    tail[k] = lerp(tail[k], tail[k + 1], b);
                }
            }
            out[i] = tail[0];
        }
        scratch.piece.extend_from_slice(&out[..=n]);
        return;
    }
    for i in 0..=n {
        scratch.level.clear();
        scratch.level.extend_from_slice(points);
        for step in 0..n {
            let t = if step < n - i { a } else { b };
            for k in 0..n - step {
                scratch.level[k] = lerp(scratch.level[k], scratch.level[k + 1], t);
            }
        }
        scratch.piece.push(scratch.level[0]);
    }
}

/// The control points [`piece`] last computed.
pub(crate) fn last_piece(scratch: &Scratch) -> &[[f64; 2]] {
    &scratch.piece
}

/// An upper bound on the Hausdorff distance of a piece (its control points) to its chord.
pub(crate) fn chord_error(piece: &[[f64; 2]]) -> f64 {
    let n = piece.len() - 1;
    let (start, end) = (piece[0], piece[n]);
    let chord = [end[0] - start[0], end[1] - start[1]];
    let length = chord[0].hypot(chord[1]);
    let unit = [chord[0] / length, chord[1] / length];
    let offset = |i: usize| {
        let fraction = i as f64 / n as f64;
        let q = piece[i];
        [
            q[0] - (start[0] + fraction * chord[0]),
            q[1] - (start[1] + fraction * chord[1]),
        ]
    };
    // NaN (a zero chord) is not monotone either
    let monotone = length > 0.0
        && piece
            .windows(2)
            .all(|w| (w[1][0] - w[0][0]) * unit[0] + (w[1][1] - w[0][1]) * unit[1] >= 0.0);
    if !monotone {
        return (0..=n).fold(0.0, |m: f64, i| {
            let e = offset(i);
            m.max(e[0].hypot(e[1]))
        });
    }
    let perpendicular = |i: usize| {
        let e = offset(i);
        e[1] * unit[0] - e[0] * unit[1]
    };
    match n {
        // t(1 - t) 2 e_1: largest at t = 1/2
        2 => perpendicular(1).abs() / 2.0,
        3 => cubic_offset_max(perpendicular(1), perpendicular(2)),
        _ => (0..=n).fold(0.0, |m: f64, i| m.max(perpendicular(i).abs())),
    }
}

/// `max_{s in [0,1]} |f(s)|` for `f = 3s(1-s)^2 a + 3s^2(1-s) b`, from the roots of `f'`.
pub(crate) fn cubic_offset_max(a: f64, b: f64) -> f64 {
    // f = 3(a s + (b - 2a) s^2 + (a - b) s^3); f' / 3 = a + 2(b - 2a) s + 3(a - b) s^2
    let (qa, qb, qc) = (3.0 * (a - b), 2.0 * (b - 2.0 * a), a);
    let disc = qb * qb - 4.0 * qa * qc;
    let root = disc.max(0.0).sqrt();
    let linear = qa.abs() < 1e-300;
    let candidates = if linear {
        [-qc / qb, f64::NAN]
    } else {
        [(-qb + root) / (2.0 * qa), (-qb - root) / (2.0 * qa)]
    };
    let mut best = 0.0f64;
    for s in candidates {
        if s.is_finite() && s > 0.0 && s < 1.0 && disc >= 0.0 {
            best = best.max((3.0 * s * (1.0 - s) * ((1.0 - s) * a + s * b)).abs());
        }
    }
    // s = 1/2 is always a lower bound and guards a root lost to rounding
    best.max((0.375 * (a + b)).abs())
}

/// Control polygon length: an upper bound on the length of the curve it controls (a
/// bound, so `sqrt(dx^2 + dy^2)` rather than the slower, overflow-proof `hypot`).
pub(crate) fn polygon_length(points: &[[f64; 2]]) -> f64 {
    points
        .windows(2)
        .map(|w| {
            let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
            (dx * dx + dy * dy).sqrt()
        })
        .sum()
}

/// What refining a Bézier's cuts found: the cuts' start parameters (`0` first; the end
/// `1` is implied) and an upper bound on the curve's length.
#[derive(Debug, Default)]
pub(crate) struct Cuts {
    pub starts: Vec<f64>,
    pub length_bound: f64,
}

/// The cuts `guess` (any order, any values) refined: clipped to `[0, 1]`, with `0` and
/// `1`, and every piece whose chord bound exceeds `tolerance` halved, repeatedly, to at
/// most [`MAX_HALVINGS`] levels; `None` as soon as there are more than `budget` cuts
/// (a tolerance below `f64` resolution of the curve would otherwise halve every piece
/// `MAX_HALVINGS` times).
pub(crate) fn refine(
    points: &[[f64; 2]],
    guess: &mut Vec<f64>,
    tolerance: f64,
    budget: usize,
    scratch: &mut Scratch,
) -> Option<Cuts> {
    refine_span(points, guess, [0.0, 1.0], tolerance, budget, scratch)
}

/// [`refine`] on the part `span = [lo, hi]` of the curve: the guess clipped to the span,
/// its ends added, the cuts' starts from `lo` (`hi` implied).
pub(crate) fn refine_span(
    points: &[[f64; 2]],
    guess: &mut Vec<f64>,
    span: [f64; 2],
    tolerance: f64,
    budget: usize,
    scratch: &mut Scratch,
) -> Option<Cuts> {
    let [lo, hi] = span;
    guess.retain(|t| t.is_finite());
    for t in guess.iter_mut() {
        *t = t.clamp(lo, hi);
    }
    guess.push(lo);
    guess.push(hi);
    guess.sort_by(f64::total_cmp);
    guess.dedup();
    let mut cuts = Cuts {
        starts: Vec::with_capacity(guess.len()),
        length_bound: 0.0,
    };
    let mut stack: Vec<(f64, f64, u32)> = Vec::new();
    for w in guess.windows(2) {
        stack.push((w[0], w[1], 0));
        while let Some((a, b, depth)) = stack.pop() {
            piece(points, a, b, scratch);
            let mid = (a + b) / 2.0;
            let fails = depth < MAX_HALVINGS && chord_error(&scratch.piece) > tolerance;
            if fails && a < mid && mid < b {
                // the right half waits below the left, so pieces come out in order
                stack.push((mid, b, depth + 1));
                stack.push((a, mid, depth + 1));
            } else {
                cuts.starts.push(a);
                cuts.length_bound += polygon_length(&scratch.piece);
                if cuts.starts.len() > budget {
                    return None;
                }
            }
        }
    }
    Some(cuts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stack_split_is_the_blossom_bit_for_bit() {
        // the shared-level split against the blossom, one de Casteljau run per point
        let cubic = [[0.1, 0.3], [7.0, -2.3], [-1.7, 4.4], [3.3, 0.9]];
        let mut scratch = Scratch::default();
        for (a, b) in [(0.0, 1.0), (0.1, 0.7), (0.33, 0.333_333_3), (0.9, 1.0)] {
            piece(&cubic, a, b, &mut scratch);
            for (i, q) in last_piece(&scratch).iter().enumerate() {
                let mut level = cubic.to_vec();
                for step in 0..3 {
                    let t = if step < 3 - i { a } else { b };
                    for k in 0..3 - step {
                        level[k] = lerp(level[k], level[k + 1], t);
                    }
                }
                assert_eq!(*q, level[0]);
            }
        }
    }

    #[test]
    fn a_straight_piece_has_no_error() {
        assert_eq!(chord_error(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]), 0.0);
    }

    #[test]
    fn a_quadratic_arch_is_half_its_control_offset() {
        // e_1 = (1, 2) - (1, 0): perpendicular 2, the curve's peak is 1 above the chord
        assert_eq!(chord_error(&[[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]]), 1.0);
    }

    #[test]
    fn the_cubic_maximum_is_found_at_its_root() {
        // symmetric arch: the peak at s = 1/2 is 3/4 of the handle height
        let arch = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
        assert!((chord_error(&arch) - 0.75).abs() < 1e-15);
        // one-sided: f = 3 s (1 - s)^2, largest at s = 1/3, 4/9
        assert!((cubic_offset_max(1.0, 0.0) - 4.0 / 9.0).abs() < 1e-15);
    }

    #[test]
    fn a_backtracking_piece_takes_the_parametric_bound() {
        // the control polygon goes back along the chord: not monotone, so the largest
        // control offset from the chord's parametrisation, |Q1 - 1/3 c| = 3 - 1/3
        let hook = [[0.0, 0.0], [3.0, 0.0], [-1.0, 0.0], [1.0, 0.0]];
        assert!((chord_error(&hook) - 8.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn refined_chords_pass_the_check_and_come_in_order() {
        let loop_ = [[0.0, 0.0], [100.0, 100.0], [-50.0, 100.0], [50.0, 0.0]];
        let mut scratch = Scratch::default();
        let cuts = refine(&loop_, &mut vec![], 0.01, 1000, &mut scratch).unwrap();
        assert!(cuts.starts.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(cuts.starts[0], 0.0);
        let mut ends = cuts.starts.clone();
        ends.push(1.0);
        for w in ends.windows(2) {
            piece(&loop_, w[0], w[1], &mut scratch);
            assert!(chord_error(last_piece(&scratch)) <= 0.01);
        }
        assert!(cuts.length_bound >= polygon_length(&[[0.0, 0.0], [50.0, 0.0]]));
        assert!(refine(&loop_, &mut vec![], 1e-300, 1000, &mut scratch).is_none());
    }
}
