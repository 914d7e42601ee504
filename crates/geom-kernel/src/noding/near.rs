//! The pairs of edges the first pass records as near each other, and the bound that
//! makes them enough to certify its cuts ([`super::certificate`]) and to find its hot
//! pixels ([`super::snap::snap_from_near_pairs`]).
//!
//! After the first pass the cut edges are fragments whose ends are the edge's own ends,
//! cut points of crossings rounded to the grid, and hot points the edge passes through
//! the cell of. Each cut point is inside the edge's box and within half a cell of the
//! edge in x and in y (a cell being the gap between neighbouring representable
//! coordinates, at most half of [`margin`] at the scene's largest magnitude), so every
//! fragment lies in its edge's box and within `sqrt(2)/2` of a cell of the edge. Two
//! fragments (or a fragment and an uncut edge) that meet therefore come from two edges
//! whose boxes meet and which come within `sqrt(2)` cells of each other: farther apart
//! than [`margin`], or with disjoint boxes, their fragments cannot meet.

use super::pairs::EdgePair;
use crate::grid::{gap_above, Point};

/// What the first pass records: the pairs of edges that may come within `margin` of
/// each other.
pub(super) struct NearPairs {
    pub margin: i64,
    pub pairs: Vec<EdgePair>,
}

/// Whether `cuts` cuts in the sweep's first `chains` chains are many enough that
/// recording the near pairs costs less than the second pass it spares: at least 16, and
/// one for every two chains. Recording costs every pair of edges whose boxes meet two
/// more orientations and the pairs a push; the second pass costs a sweep over every
/// chain, worth sparing where most chains are cut (spiky stars, a disc with holes, a
/// rotated coastline) and not where few are (a grid of squares against a square).
pub(super) fn many_cuts(cuts: usize, chains: usize) -> bool {
    // Under the fuzzer (whose inputs are a few dozen vertices) any cut will do, so that
    // the certificate, and the debug builds' checks of it against a full pass, run on
    // every input with a cut.
    if cfg!(fuzzing) {
        return cuts > 0;
    }
    cuts >= 16 && 2 * cuts >= chains
}

/// Whether the two points whose cross products with the line `a → b` are `c1` and `c2`
/// ([`crate::predicates::line_cross`]) lie strictly on one side of it and farther than
/// `m` from it. Exact and conservative: `|c|` is `|b - a|` times the distance, and
/// `|b - a|` is at most `|dx| + |dy|`.
#[inline]
pub(super) fn far_beside(a: Point, b: Point, c1: i128, c2: i128, m: i64) -> bool {
    let reach = m.unsigned_abs() as u128
        * ((b.x - a.x).unsigned_abs() as u128 + (b.y - a.y).unsigned_abs() as u128);
    c1.signum() == c2.signum() && c1.unsigned_abs() > reach && c2.unsigned_abs() > reach
}

/// Two cells at the largest magnitude of `pts`: no cut point is farther than half a cell
/// from its edge in x or y, so fragments of two edges farther apart than this never meet.
///
/// ```text
/// margin(&[Point { x: 3, y: -5 }]) == 2        (cells of one unit below 2^53)
/// margin(&[Point { x: 1 << 60, y: 0 }]) == 512 (2^8 units at 2^60)
/// ```
pub(super) fn margin(pts: &[Point]) -> i64 {
    let largest = pts
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .max()
        .unwrap_or(0);
    2 * gap_above(largest)
}
