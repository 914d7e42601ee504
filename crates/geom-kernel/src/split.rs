//! Step 2, parametric split: every crossing of two edges is stored on both edges and each
//! edge is split into fragments between consecutive parameters.
//!
//! On the grid a crossing's parameter `alpha = num / den` is exact, but the point it
//! names must be rounded to the grid — to the nearest grid point whose coordinates are
//! `f64`s ([`crate::grid::gap_above`]) — which moves it by up to half a unit (half the
//! gap between neighbouring doubles, beyond `2^53` units). The rounded fragments can
//! then cross other edges, or pass through other vertices, where the exact ones did not;
//! so the split is repeated on the new fragments until the arrangement is *noded*: any
//! two segments meet only at common endpoints or coincide. Those are the consistency
//! conditions of snap rounding (Hobby, "Practical segment intersection with finite
//! precision output", 1999): every segment through a rounded crossing's cell (a hot
//! pixel: the points that round to it) is cut at that point too, no vertex lies inside a
//! segment, and no two segments cross. Hot pixels keep nearly parallel segments from
//! walking: without them a rounded crossing can make a new crossing one unit along, pass
//! after pass. In practice the repetition ends after one extra pass over the few new
//! fragments.
//!
//! Candidate pairs come from a sweep over x; in repeated passes only pairs with a new
//! fragment are tested, since an old pair was found apart before.

use crate::error::{GeomError, Result};
use crate::grid::{gap_above, gap_below, Point};
use crate::overlap::{collinear_cuts, combine_sorted};
use crate::predicates::{crossing_point, dot, orient};
use crate::shape::{Segment, NO_RING};
use std::cmp::Ordering::Equal;

/// How many passes of splitting may pass before the kernel reports a fault.
const MAX_PASSES: usize = 64;

/// A noded arrangement.
pub(crate) struct Noded {
    pub segments: Vec<Segment>,
    /// Input rings found to cross or touch themselves (only when tracked).
    pub nonsimple_rings: Vec<u32>,
}

/// Splits `segments` until no two cross or touch except at common endpoints, merging
/// coincident pieces. With `track_rings`, also reports the rings that meet themselves
/// other than at the common vertex of consecutive edges.
pub(crate) fn node(segments: Vec<Segment>, track_rings: bool) -> Result<Noded> {
    // The first pass runs on the segments as given, unmerged, so that every segment still
    // knows its ring: a ring crossing itself along an edge it shares with another ring
    // is still seen.
    // Kept sorted by (a, b) throughout: by `a.x` for the sweep, and coincident segments
    // side by side for merging.
    let mut segs: Vec<Segment> = segments.into_iter().filter(|s| s.a != s.b).collect();
    segs.sort_by_key(|s| (s.a, s.b));
    let mut dirty = vec![true; segs.len()];
    let mut nonsimple = Vec::new();
    for pass in 0..MAX_PASSES {
        let track = track_rings && pass == 0;
        let cuts = find_cuts(&segs, &dirty, track, &mut nonsimple);
        if cuts.is_empty() {
            nonsimple.sort_unstable();
            nonsimple.dedup();
            let (segments, _) = combine_sorted(segs.into_iter().map(|s| (s, false)).collect());
            return Ok(Noded {
                segments,
                nonsimple_rings: nonsimple,
            });
        }
        let (uncut, mut pieces) = apply_cuts(segs, cuts);
        pieces.sort_unstable_by_key(|(s, _)| (s.a, s.b));
        (segs, dirty) = combine_sorted(merge_sorted(uncut, pieces));
    }
    Err(GeomError::Internal(format!(
        "noding did not settle after {MAX_PASSES} passes"
    )))
}

/// Up to two cut points for each of two segments.
pub(crate) type Cuts = ([Option<Point>; 2], [Option<Point>; 2]);

/// Where `s` and `t` must be cut so that they meet only at common endpoints; `None` when
/// they already do.
fn pair_cuts(s: &Segment, t: &Segment) -> Option<Cuts> {
    let o1 = orient(s.a, s.b, t.a);
    let o2 = orient(s.a, s.b, t.b);
    if o1 == Equal && o2 == Equal {
        let cuts = collinear_cuts(s, t);
        return (cuts != ([None; 2], [None; 2])).then_some(cuts);
    }
    if o1 == o2 {
        return None;
    }
    let o3 = orient(t.a, t.b, s.a);
    let o4 = orient(t.a, t.b, s.b);
    if o3 == o4 {
        return None;
    }
    let on = |p: Point, seg: &Segment| (p != seg.a && p != seg.b).then_some(p);
    let cuts = if o1 != Equal && o2 != Equal && o3 != Equal && o4 != Equal {
        // A proper crossing: the rounded crossing point cuts both.
        let x = crossing_point(s.a, s.b, t.a, t.b);
        ([on(x, s), None], [on(x, t), None])
    } else {
        // An endpoint of one lies on the other (the lines meet there, and the other
        // segment reaches it because its ends are not strictly on one side).
        let in_s = [(o1, t.a), (o2, t.b)].map(|(o, p)| if o == Equal { on(p, s) } else { None });
        let in_t = [(o3, s.a), (o4, s.b)].map(|(o, p)| if o == Equal { on(p, t) } else { None });
        (in_s, in_t)
    };
    (cuts != ([None; 2], [None; 2])).then_some(cuts)
}

fn find_cuts(
    segs: &[Segment],
    dirty: &[bool],
    track: bool,
    nonsimple: &mut Vec<u32>,
) -> Vec<(u32, Point)> {
    let mut cuts = Vec::new();
    if !dirty.iter().any(|&d| d) {
        return cuts;
    }
    let mut hot = Vec::new();
    for_each_meeting(segs, Some(dirty), |i, j, (cs, ct)| {
        let (s, t) = (&segs[i as usize], &segs[j as usize]);
        for p in cs.into_iter().chain(ct).flatten() {
            // A point that is no endpoint of the pair is a rounded crossing.
            if ![s.a, s.b, t.a, t.b].contains(&p) {
                hot.push(p);
            }
        }
        cuts.extend(cs.into_iter().flatten().map(|p| (i, p)));
        cuts.extend(ct.into_iter().flatten().map(|p| (j, p)));
        if track && s.ring == t.ring && s.ring != NO_RING {
            nonsimple.push(s.ring);
        }
    });
    snap_to_hot_pixels(segs, hot, &mut cuts);
    cuts
}

/// Snap rounding's hot pixels: every segment that passes through the cell around a
/// rounded crossing point (see `passes_through_cell`) is cut there too, so that segments
/// which the rounding brought together meet at that point instead of crossing again one
/// cell further on. Without this, nearly parallel segments crossing a third one can make
/// every pass produce a new crossing one grid unit along from the last, a walk that
/// never settles.
fn snap_to_hot_pixels(segs: &[Segment], mut hot: Vec<Point>, cuts: &mut Vec<(u32, Point)>) {
    if hot.is_empty() {
        return;
    }
    hot.sort_unstable();
    hot.dedup();
    let columns = HotColumns::new(&hot);
    let mut near = Vec::new();
    for (i, s) in segs.iter().enumerate() {
        near.clear();
        columns.near(s, &mut near);
        for &h in &near {
            // Only cells the segment's box meets, and not its own ends. A segment meets
            // the cell of h only if its box holds h: its ends are representable, and the
            // cell reaches less than a gap towards the next representable coordinate.
            let (y0, y1) = if s.a.y <= s.b.y {
                (s.a.y, s.b.y)
            } else {
                (s.b.y, s.a.y)
            };
            if h.x < s.a.x || h.x > s.b.x || h.y < y0 || h.y > y1 || h == s.a || h == s.b {
                continue;
            }
            if passes_through_cell(s, h) {
                cuts.push((i as u32, h));
            }
        }
    }
}

/// Hot points in vertical columns, each sorted by y, so a segment finds the hot points
/// near it by walking the columns it spans and searching each for the y-range the
/// segment covers there — not by scanning every hot point under its x-range, which for
/// long edges among many crossings (spiky stars) is quadratic.
struct HotColumns {
    x0: i64,
    width: i64,
    /// Per column, the hot points sorted by y.
    columns: Vec<Vec<Point>>,
}

impl HotColumns {
    fn new(hot: &[Point]) -> Self {
        let x0 = hot.iter().map(|p| p.x).min().unwrap_or(0);
        let x1 = hot.iter().map(|p| p.x).max().unwrap_or(0);
        let count = (hot.len() as f64).sqrt().ceil().max(1.0) as i64;
        let width = ((x1 - x0) / count).max(1);
        let n = ((x1 - x0) / width + 1) as usize;
        let mut columns = vec![Vec::new(); n];
        for &p in hot {
            columns[((p.x - x0) / width) as usize].push(p);
        }
        for c in &mut columns {
            c.sort_unstable_by_key(|p| (p.y, p.x));
        }
        HotColumns { x0, width, columns }
    }

    /// Pushes every hot point whose cell segment `s` may pass through (a superset,
    /// filtered exactly by the caller).
    fn near(&self, s: &Segment, out: &mut Vec<Point>) {
        // How far a cell reaches past its point in x, at most: half a gap (see
        // `passes_through_cell`), which grows with the magnitude, and no hot point the
        // segment can meet is farther from the origin than its farther end.
        let reach = 1 + gap_above(s.a.x.abs().max(s.b.x.abs())) / 2;
        let last = self.columns.len() as i64 - 1;
        let col = |x: i64| ((x - self.x0).div_euclid(self.width)).clamp(0, last.max(0));
        let (c0, c1) = (col(s.a.x - reach), col(s.b.x + reach));
        if s.b.x < self.x0 - reach || s.a.x > self.x0 + (last + 1) * self.width + reach {
            return;
        }
        let (dx, dy) = ((s.b.x - s.a.x) as f64, (s.b.y - s.a.y) as f64);
        for c in c0..=c1 {
            // The segment's y over this column's x-range widened by a cell's reach each
            // side, plus a margin for the float rounding and the cell's height (which is
            // at most 2^-52 of |y| plus one, inside the relative part); the exact test
            // follows.
            let lo_x = (self.x0 + c * self.width - reach).max(s.a.x);
            let hi_x = (self.x0 + (c + 1) * self.width + reach).min(s.b.x);
            // Both in [a.x, b.x]. The offset from a.x is taken in integers before the
            // conversion: beyond 2^53 the column bounds are not all doubles, and
            // converting x and a.x separately could lose the whole of a short dx. So every
            // factor has a relative error of a few 2^-53 and `t` is in [0, 1]; the result
            // is off by less than 1e-15 (|a.y| + |dy|), well inside the margin.
            let y_at = |x: i64| {
                if dx == 0.0 {
                    s.a.y as f64
                } else {
                    s.a.y as f64 + dy * ((x - s.a.x) as f64 / dx)
                }
            };
            let (ya, yb) = if dx == 0.0 {
                (s.a.y as f64, s.b.y as f64)
            } else {
                (y_at(lo_x.min(hi_x)), y_at(hi_x.max(lo_x)))
            };
            let margin = 2.0 + 1e-9 * (ya.abs() + yb.abs() + dy.abs());
            let (ylo, yhi) = (ya.min(yb) - margin, ya.max(yb) + margin);
            let column = &self.columns[c as usize];
            let first = column.partition_point(|p| (p.y as f64) < ylo);
            out.extend(column[first..].iter().take_while(|p| (p.y as f64) <= yhi));
        }
    }
}

/// Whether the segment's line passes through the closed cell of `h` (the boxes are
/// known to overlap): not all four corners strictly on one side. Exact, on doubled
/// coordinates.
///
/// The cell is the set of points that round to `h`: half-way to the neighbouring
/// representable coordinates on each side ([`gap_above`], [`gap_below`]), so the unit
/// cell centred on `h` up to 2^53 units, wider beyond (128 units just below 2^60; the
/// doubled corners stay below 2^62 and their cross products inside `i128`).
fn passes_through_cell(s: &Segment, h: Point) -> bool {
    let double = |p: Point| Point {
        x: 2 * p.x,
        y: 2 * p.y,
    };
    let (a, b) = (double(s.a), double(s.b));
    let (x0, x1) = (2 * h.x - gap_below(h.x), 2 * h.x + gap_above(h.x));
    let (y0, y1) = (2 * h.y - gap_below(h.y), 2 * h.y + gap_above(h.y));
    let mut sides = [false; 2];
    for (x, y) in [(x0, y0), (x1, y0), (x1, y1), (x0, y1)] {
        let corner = Point { x, y };
        match orient(a, b, corner) {
            std::cmp::Ordering::Greater => sides[0] = true,
            std::cmp::Ordering::Less => sides[1] = true,
            Equal => return true,
        }
    }
    sides[0] && sides[1]
}

/// Calls `f(i, j, cuts)` for every pair of segments that meet other than at common
/// endpoints (a crossing, an endpoint inside the other, a partial collinear overlap),
/// found by a sweep over x; `segs` must be sorted by `a.x`. With `dirty`, pairs of two
/// clean segments are skipped.
pub(crate) fn for_each_meeting(
    segs: &[Segment],
    dirty: Option<&[bool]>,
    mut f: impl FnMut(u32, u32, Cuts),
) {
    let y_range = |s: &Segment| {
        if s.a.y <= s.b.y {
            (s.a.y, s.b.y)
        } else {
            (s.b.y, s.a.y)
        }
    };
    if let Some(d) = dirty {
        if few_dirty_meetings(segs, d, &y_range, &mut f) {
            return;
        }
    }
    // Active entries carry what the scan reads (end x, y range, dirty flag) beside the
    // index, so the scan over a long active list is linear in memory, not a chase
    // through the segment array.
    struct Active {
        end_x: i64,
        y0: i64,
        y1: i64,
        index: u32,
        dirty: bool,
    }
    let mut active: Vec<Active> = Vec::new();
    for (i, s) in segs.iter().enumerate() {
        let i = i as u32;
        let (sy0, sy1) = y_range(s);
        let s_dirty = dirty.is_none_or(|d| d[i as usize]);
        let mut k = 0;
        while k < active.len() {
            let t = &active[k];
            if t.end_x < s.a.x {
                active.swap_remove(k);
                continue;
            }
            k += 1;
            if !(s_dirty || t.dirty) || t.y1 < sy0 || sy1 < t.y0 {
                continue;
            }
            if let Some(cuts) = pair_cuts(s, &segs[t.index as usize]) {
                f(i, t.index, cuts);
            }
        }
        active.push(Active {
            end_x: s.b.x,
            y0: sy0,
            y1: sy1,
            index: i,
            dirty: s_dirty,
        });
    }
}

/// The meetings of the few dirty segments of a later pass, without sweeping the rest:
/// a segment that meets dirty segment `d` starts at most the widest segment's x-extent
/// before `d` does, so its candidates are one binary-searched range of the `a.x` order.
/// Returns false, doing nothing, when those ranges would cover more than the whole list
/// (long segments), where the sweep is cheaper.
fn few_dirty_meetings(
    segs: &[Segment],
    dirty: &[bool],
    y_range: &dyn Fn(&Segment) -> (i64, i64),
    f: &mut impl FnMut(u32, u32, Cuts),
) -> bool {
    let wanted: Vec<usize> = (0..segs.len()).filter(|&i| dirty[i]).collect();
    if wanted.len() * 8 > segs.len() {
        return false;
    }
    let widest = segs.iter().map(|s| s.b.x - s.a.x).max().unwrap_or(0);
    let ranges: Vec<(usize, usize)> = wanted
        .iter()
        .map(|&d| {
            let s = &segs[d];
            let lo = segs.partition_point(|t| t.a.x < s.a.x.saturating_sub(widest));
            let hi = segs.partition_point(|t| t.a.x <= s.b.x);
            (lo, hi)
        })
        .collect();
    if ranges.iter().map(|(lo, hi)| hi - lo).sum::<usize>() > segs.len() {
        return false;
    }
    for (&d, &(lo, hi)) in wanted.iter().zip(&ranges) {
        let s = &segs[d];
        let (sy0, sy1) = y_range(s);
        for (j, t) in segs.iter().enumerate().take(hi).skip(lo) {
            // A pair of two dirty segments is met from the smaller index only.
            if j == d || (dirty[j] && j < d) || t.b.x < s.a.x {
                continue;
            }
            let (ty0, ty1) = y_range(t);
            if ty1 < sy0 || sy1 < ty0 {
                continue;
            }
            // Keep the sweep's convention: the first segment is the later-starting one.
            let (i, j) = if j < d { (d, j) } else { (j, d) };
            if let Some(cuts) = pair_cuts(&segs[i], &segs[j]) {
                f(i as u32, j as u32, cuts);
            }
        }
    }
    true
}

/// Two lists sorted by `(a, b)` as one sorted list, in linear time.
fn merge_sorted(a: Vec<(Segment, bool)>, b: Vec<(Segment, bool)>) -> Vec<(Segment, bool)> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let mut b = b.into_iter().peekable();
    for x in a {
        while let Some(y) = b.next_if(|y| (y.0.a, y.0.b) < (x.0.a, x.0.b)) {
            out.push(y);
        }
        out.push(x);
    }
    out.extend(b);
    out
}

/// Cuts every segment at its cut points (sorted by their parameter along it). Returns
/// the uncut segments (clean, in their order) and the new fragments (dirty, unsorted).
type Split = (Vec<(Segment, bool)>, Vec<(Segment, bool)>);

fn apply_cuts(segs: Vec<Segment>, mut cuts: Vec<(u32, Point)>) -> Split {
    cuts.sort_unstable();
    cuts.dedup();
    let mut out = Vec::with_capacity(segs.len());
    let mut pieces = Vec::with_capacity(3 * cuts.len());
    let mut c = 0;
    for (i, s) in segs.into_iter().enumerate() {
        let start = c;
        while c < cuts.len() && cuts[c].0 as usize == i {
            c += 1;
        }
        if start == c {
            out.push((s, false));
            continue;
        }
        let mut points: Vec<Point> = cuts[start..c].iter().map(|&(_, p)| p).collect();
        points.sort_by_key(|&p| dot(s.a, s.b, p));
        let mut prev = s.a;
        for p in points.into_iter().chain(std::iter::once(s.b)) {
            if p == prev {
                continue;
            }
            let piece = if prev < p {
                Segment { a: prev, b: p, ..s }
            } else {
                Segment {
                    a: p,
                    b: prev,
                    wind: [-s.wind[0], -s.wind[1]],
                    ring: s.ring,
                }
            };
            pieces.push((piece, true));
            prev = p;
        }
    }
    (out, pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    fn ring(points: &[(i64, i64)], operand: usize, tag: u32) -> Vec<Segment> {
        let pts: Vec<Point> = points.iter().map(|&(x, y)| p(x, y)).collect();
        (0..pts.len())
            .map(|i| Segment::directed(pts[i], pts[(i + 1) % pts.len()], operand, tag))
            .collect()
    }

    fn assert_noded(segs: &[Segment]) {
        for (i, s) in segs.iter().enumerate() {
            for t in &segs[i + 1..] {
                assert!(pair_cuts(s, t).is_none(), "{s:?} and {t:?} still meet");
                assert!((s.a, s.b) != (t.a, t.b), "duplicate {s:?}");
            }
        }
    }

    #[test]
    fn two_crossing_squares() {
        let mut segs = ring(&[(0, 0), (4, 0), (4, 4), (0, 4)], 0, 0);
        segs.extend(ring(&[(2, 2), (6, 2), (6, 6), (2, 6)], 1, 1));
        let noded = node(segs, true).unwrap();
        assert_eq!(noded.segments.len(), 12);
        assert!(noded.nonsimple_rings.is_empty());
        assert_noded(&noded.segments);
    }

    #[test]
    fn shared_edges_merge_with_both_windings() {
        let mut segs = ring(&[(0, 0), (4, 0), (4, 4), (0, 4)], 0, 0);
        segs.extend(ring(&[(4, 1), (8, 1), (8, 3), (4, 3)], 1, 1));
        let noded = node(segs, false).unwrap();
        assert_noded(&noded.segments);
        let shared = noded
            .segments
            .iter()
            .find(|s| s.a == p(4, 1) && s.b == p(4, 3))
            .unwrap();
        // A runs up the shared piece, B runs down it: shared, opposite direction.
        assert_eq!(shared.wind, [1, -1]);
    }

    #[test]
    fn bowtie_is_reported_non_simple() {
        let segs = ring(&[(0, 0), (4, 4), (4, 0), (0, 4)], 0, 7);
        let noded = node(segs, true).unwrap();
        assert_eq!(noded.nonsimple_rings, vec![7]);
        assert_noded(&noded.segments);
    }

    #[test]
    fn rounded_crossings_are_renoded() {
        // Many nearly parallel segments through one region: crossings round to grid points
        // that may lie off the exact lines; the result must still be noded.
        let mut segs = Vec::new();
        for k in 0..12i64 {
            segs.push(Segment::directed(
                p(-1000 + 7 * k, -999 + k * k),
                p(1000 - 3 * k, 1001 - 5 * k),
                0,
                NO_RING,
            ));
            segs.push(Segment::directed(
                p(-1000 + k, 1000 - 13 * k),
                p(1000 + 2 * k, -1000 + k),
                1,
                NO_RING,
            ));
        }
        let noded = node(segs, false).unwrap();
        assert_noded(&noded.segments);
    }

    /// Near the grid's limit the crossings round to grid points that are doubles, so the
    /// noded arrangement converts to `f64` exactly (with plain rounding to the grid, the
    /// conversion moved vertices again, by up to 64 units, and noded answers came out
    /// crossing in `f64`).
    #[test]
    fn crossings_near_the_limit_round_to_doubles() {
        use crate::grid::is_representable;
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            // A double in [2^58, 2^60): the coordinates of input vertices there.
            let v = (1i64 << 58) + ((state >> 6) as i64).rem_euclid(3 << 58);
            v & !((1 << 7) - 1)
        };
        let mut segs = Vec::new();
        for k in 0..40 {
            let (a, b) = (p(next(), next()), p(next(), next()));
            segs.push(Segment::directed(a, b, k % 2, NO_RING));
        }
        let noded = node(segs, false).unwrap();
        assert!(noded.segments.len() > 200, "{}", noded.segments.len());
        assert_noded(&noded.segments);
        for s in &noded.segments {
            for q in [s.a, s.b] {
                assert!(is_representable(q.x) && is_representable(q.y), "{q:?}");
            }
        }
    }
}

#[cfg(test)]
mod hot_column_tests {
    use super::*;

    /// Checks that the column search finds every hot point a brute-force scan finds, on
    /// random points of a 200 x 200 lattice (segments reach 10 beyond it) mapped by `map`.
    fn check_columns_against_a_scan(map: impl Fn(i64, i64) -> Point) -> usize {
        let mut state = 12345u64;
        let mut next = |m: i64| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) as i64).rem_euclid(m)
        };
        let hot: Vec<Point> = (0..400).map(|_| map(next(200), next(200))).collect();
        let mut sorted = hot.clone();
        sorted.sort_unstable();
        sorted.dedup();
        let columns = HotColumns::new(&sorted);
        let mut found = 0;
        for _ in 0..2000 {
            let (p, q) = (
                map(next(220) - 10, next(220) - 10),
                map(next(220) - 10, next(220) - 10),
            );
            if p == q {
                continue;
            }
            let s = Segment::directed(p, q, 0, NO_RING);
            let (y0, y1) = (s.a.y.min(s.b.y), s.a.y.max(s.b.y));
            let brute: Vec<Point> = sorted
                .iter()
                .copied()
                .filter(|&h| {
                    h.x >= s.a.x
                        && h.x <= s.b.x
                        && h.y >= y0
                        && h.y <= y1
                        && passes_through_cell(&s, h)
                })
                .collect();
            let mut near = Vec::new();
            columns.near(&s, &mut near);
            for h in brute {
                assert!(near.contains(&h), "{s:?} misses {h:?}");
                found += 1;
            }
        }
        found
    }

    /// The column search finds every hot point a brute-force scan finds, steep and
    /// shallow segments alike, near column boundaries included.
    #[test]
    fn columns_find_what_a_scan_finds() {
        assert!(check_columns_against_a_scan(|x, y| Point { x, y }) > 100);
    }

    /// The same near the grid's limit: x within a few hundred units below 2^60, y spread
    /// over the whole range, so segments are steep and short in x. Converting x and a.x
    /// to floats separately (not all integers there are doubles) lost the short dx, and
    /// the search missed hot points.
    #[test]
    fn columns_find_what_a_scan_finds_at_the_grid_limit() {
        let m = crate::grid::MAX_COORD;
        let found = check_columns_against_a_scan(|x, y| Point {
            x: m - 300 + x,
            y: (y - 105) * (1 << 52) + 3 * x,
        });
        assert!(found > 100, "{found}");
    }

    /// Near the limit on the representable coordinates the kernel uses there: doubles 128
    /// apart, cells 128 units wide.
    #[test]
    fn columns_find_what_a_scan_finds_among_wide_cells() {
        let m = crate::grid::MAX_COORD;
        let found = check_columns_against_a_scan(|x, y| {
            let p = Point {
                x: m - 128 * (300 - x),
                y: (y - 105) * (1 << 52) + 128 * x,
            };
            assert!(crate::grid::is_representable(p.x) && crate::grid::is_representable(p.y));
            p
        });
        assert!(found > 100, "{found}");
    }
}
