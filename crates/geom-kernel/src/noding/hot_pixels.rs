//! Snap rounding's hot pixels: the cell of a hot point (the points that round to it),
//! whether an edge passes through it, the hot points kept in columns so an edge finds
//! those near it, and the vertices of one edge whose cells another passes through.
//!
//! Every vertex is a hot pixel, as every rounded crossing is (Hobby, "Practical segment
//! intersection with finite precision output", 1999; Hershberger, "Stable snap
//! rounding", 2013; GEOS's `SnapRoundingNoder` adds every vertex to its pixel index): an
//! edge passing through the cell of a vertex it does not end at is cut there. Where a
//! crossing `x` of `e` and `f` was rounded to `x'` and the answer's edges run to `x'`,
//! `e` passes through the cell of `x'`, so overlaying the answer with `e` again cuts `e`
//! at `x'` and its fragments coincide with the answer's edges: `union(A u B, A)` is
//! `A u B`. A vertex of an edge `t` whose cell an edge `s` passes through is in `s`'s box
//! (a cell meets a box with representable corners only if its point is in it) and in
//! `t`'s, so their boxes meet and the pass compares them: the vertices are found from
//! the pairs a pass compares anyway ([`vertex_snaps`]), not from an index of them all.

use super::build::Bounds;
use crate::grid::{gap_above, gap_below, Point};
use crate::pair_predicates::Cuts;
use crate::predicates::{line_cross, orient};
use std::cmp::Ordering::{self, Equal, Greater, Less};

/// Hot points in vertical columns, each sorted by y, so a segment finds the hot points
/// near it by walking the columns it spans and searching each for the y-range the
/// segment covers there, not by scanning every hot point under its x-range: a long edge
/// among many crossings (a spike of a star) then reads only the points near its line,
/// and the work is about the number of points found, not edges times points.
pub(super) struct HotColumns {
    x0: i64,
    width: i64,
    /// Per column, the hot points sorted by y.
    columns: Vec<Vec<Point>>,
}

impl HotColumns {
    pub(super) fn new(hot: &[Point]) -> Self {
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

    /// The column holding x (clamped to the columns there are).
    fn column(&self, x: i64) -> usize {
        let last = self.columns.len() as i64 - 1;
        ((x - self.x0).div_euclid(self.width)).clamp(0, last.max(0)) as usize
    }

    /// How many columns the x-range `x0..=x1` spans.
    pub(super) fn span(&self, x0: i64, x1: i64) -> usize {
        self.column(x1) - self.column(x0) + 1
    }

    /// Pushes every hot point in the closed box `[x0, y0, x1, y1]`: a binary search for
    /// the y-range in each column the box spans.
    pub(super) fn in_box(&self, Bounds { x0, y0, x1, y1 }: Bounds, out: &mut Vec<Point>) {
        for column in &self.columns[self.column(x0)..=self.column(x1)] {
            let first = column.partition_point(|p| p.y < y0);
            out.extend(
                column[first..]
                    .iter()
                    .take_while(|p| p.y <= y1)
                    .filter(|p| p.x >= x0 && p.x <= x1),
            );
        }
    }

    /// Pushes every hot point whose cell segment `s` may pass through (a superset,
    /// filtered exactly by the caller).
    pub(super) fn near(&self, (a, b): (Point, Point), out: &mut Vec<Point>) {
        // How far a cell reaches past its point in x, at most: half a gap (see
        // `passes_through_cell`), which grows with the magnitude, and no hot point the
        // segment can meet is farther from the origin than its farther end.
        let reach = 1 + gap_above(a.x.abs().max(b.x.abs())) / 2;
        let (c0, c1) = (self.column(a.x - reach), self.column(b.x + reach));
        let right = self.x0 + self.columns.len() as i64 * self.width;
        if b.x < self.x0 - reach || a.x > right + reach {
            return;
        }
        let (dx, dy) = ((b.x - a.x) as f64, (b.y - a.y) as f64);
        for c in c0 as i64..=c1 as i64 {
            // The segment's y over this column's x-range widened by a cell's reach each
            // side, plus a margin for the float rounding and the cell's height (which is
            // at most 2^-52 of |y| plus one, inside the relative part); the exact test
            // follows.
            let lo_x = (self.x0 + c * self.width - reach).max(a.x);
            let hi_x = (self.x0 + (c + 1) * self.width + reach).min(b.x);
            // Both in [a.x, b.x]. The offset from a.x is taken in integers before the
            // conversion: beyond 2^53 the column bounds are not all doubles, and
            // converting x and a.x separately could lose the whole of a short dx. So every
            // factor has a relative error of a few 2^-53 and `t` is in [0, 1]; the result
            // is off by less than 1e-15 (|a.y| + |dy|), well inside the margin.
            let y_at = |x: i64| {
                if dx == 0.0 {
                    a.y as f64
                } else {
                    a.y as f64 + dy * ((x - a.x) as f64 / dx)
                }
            };
            let (ya, yb) = if dx == 0.0 {
                (a.y as f64, b.y as f64)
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

/// Whether the segment's line passes through the cell of `h` (the boxes are known to
/// overlap): the points that round to `h`. Exact, on doubled coordinates.
///
/// Rounding (the grid conversion's and the crossings', [`crate::predicates::crossing_point`])
/// goes to the nearest representable coordinate, halves away from zero, so on each axis
/// the cell reaches half-way to the neighbouring representable coordinates
/// ([`gap_above`], [`gap_below`]) and holds the side that rounds to `h`: the lower side
/// for `h > 0`, the upper for `h < 0`, neither for `h = 0` (the unit cell around `h` up
/// to 2^53 units, wider beyond: 128 units just below 2^60; the doubled corners stay below
/// 2^62 and their cross products inside `i128`). The cells partition the plane, so no
/// point of a segment is in two cells, and both rounded crossings and vertices are hot
/// pixels by this one cell (Hobby's and Guibas and Marimont's half-open pixels):
///
/// - A crossing `x` of `e` and `f` that lies on a cell's side or corner rounds to the
///   point `x'` whose cell holds it, so `e` and `f` pass through the cell of `x'` and are
///   cut there; overlaying the answer, whose vertex `x'` is, with `e` or `f` again cuts
///   them at `x'` once more, and their fragments are the answer's edges. (Were a
///   crossing's cell closed and a vertex's open, `f` through a corner of the cell of `x'`
///   would be cut at `x'` the first time and not the second, and would cross the
///   answer's edges one step on.)
/// - Two diagonals through the common corner of four cells pass through the cell of one
///   of them only (closed cells would cut each diagonal at the two vertices beside it,
///   at one distance along it, and its middle fragment, the other diagonal, at two more,
///   without end). Two cells a segment meets at one distance along it would both hold
///   points of the segment at that distance: a side or corner they share, which only one
///   of them holds.
///
/// A line meeting the closed cell but not its inside touches it at a corner or runs along
/// a side; a side is never on the line of a segment between grid points (it lies half a
/// gap off the representable coordinates, and a slanted line holds no side), so a corner
/// decides, held when both its coordinates round to `h`.
pub(super) fn passes_through_cell(s: (Point, Point), h: Point) -> bool {
    let sides = corner_sides(s, h);
    if sides.contains(&Greater) && sides.contains(&Less) {
        return true;
    }
    // Corners in the order of `corner_sides`: (low x, low y), (high x, low y),
    // (high x, high y), (low x, high y).
    let low_held = |v: i64| v > 0;
    let high_held = |v: i64| v < 0;
    let held = [
        low_held(h.x) && low_held(h.y),
        high_held(h.x) && low_held(h.y),
        high_held(h.x) && high_held(h.y),
        low_held(h.x) && high_held(h.y),
    ];
    sides
        .iter()
        .zip(held)
        .any(|(&side, held)| side == Equal && held)
}

/// The orientation of each corner of the closed cell of `h` (half-way to the
/// neighbouring representable coordinates) against the segment's line: (low x, low y),
/// (high x, low y), (high x, high y), (low x, high y).
fn corner_sides((a, b): (Point, Point), h: Point) -> [Ordering; 4] {
    let double = |p: Point| Point {
        x: 2 * p.x,
        y: 2 * p.y,
    };
    let (a, b) = (double(a), double(b));
    let (x0, x1) = (2 * h.x - gap_below(h.x), 2 * h.x + gap_above(h.x));
    let (y0, y1) = (2 * h.y - gap_below(h.y), 2 * h.y + gap_above(h.y));
    [(x0, y0), (x1, y0), (x1, y1), (x0, y1)].map(|(x, y)| orient(a, b, Point { x, y }))
}

/// Whether hot point `h` is in the box of the edge `a..b` (in sweep order) and not one
/// of its ends: an edge passes through a cell only if its box holds the cell's point
/// (the box's corners are representable), and an edge is not cut at its own ends.
#[inline]
pub(super) fn in_box_off_ends((a, b): (Point, Point), h: Point) -> bool {
    let (y0, y1) = (a.y.min(b.y), a.y.max(b.y));
    h.x >= a.x && h.x <= b.x && h.y >= y0 && h.y <= y1 && h != a && h != b
}

/// Whether edge `s` (in sweep order) passes through the cell of vertex `v`
/// ([`passes_through_cell`]), not one of
/// its ends, given `cross = line_cross(s.0, s.1, v)` (or a closure computing it, called
/// only once `v` is in `s`'s box).
///
/// A line through a box of half-widths at most `G / 2` around `v` (every cell's, for
/// `G` the gap at `v`'s larger magnitude) has `|cross| <= G / 2 (|dx| + |dy|)`, exact in
/// integers: the filter most vertices near an edge fail before the exact corner test.
#[inline]
pub(super) fn snaps_onto(s: (Point, Point), v: Point, cross: impl FnOnce() -> i128) -> bool {
    if !in_box_off_ends(s, v) {
        return false;
    }
    let gap = gap_above(v.x.abs().max(v.y.abs())) as u128;
    let spread = (s.1.x - s.0.x).unsigned_abs() as u128 + (s.1.y - s.0.y).unsigned_abs() as u128;
    2 * cross().unsigned_abs() <= gap * spread && passes_through_cell(s, v)
}

/// Where two edges of different chains (in sweep order) are cut because one passes
/// through the cell of an end of the other (module docs): the ends of `t` cutting `s`,
/// and the ends of `s` cutting `t`; `None` when neither does. `x1` and `x2` are
/// `line_cross(s.0, s.1, t.0)` and `line_cross(s.0, s.1, t.1)`, which the caller has.
/// Never between collinear edges (their overlap cuts each at the other's ends), nor
/// between edges of one ring (`same_ring`) with a common end: a spike narrower than a
/// cell stays a spike.
///
/// Once `s` is cut at an end `v` of `t`, its fragments meet `t` at `v` and nowhere else
/// (segments with one common end that are not collinear), so the crossing of `s` and `t`,
/// if any, is not made: it would round to a point beside `v` and bend both.
///
/// ```text
/// s = (0, 0) .. (10, 1), t = (5, 0) .. (6, 9):   s passes through the cell of (5, 0)
/// vertex_snaps(s, t, ..) == Some(([Some((5, 0)), None], [None, None]))
/// ```
#[inline]
pub(super) fn vertex_snaps(
    s: (Point, Point),
    t: (Point, Point),
    (x1, x2): (i128, i128),
    same_ring: bool,
) -> Option<Cuts> {
    let common_end = s.0 == t.0 || s.0 == t.1 || s.1 == t.0 || s.1 == t.1;
    if (same_ring && common_end) || (x1 == 0 && x2 == 0) {
        return None;
    }
    let on_s = [(t.0, x1), (t.1, x2)].map(|(v, cross)| snaps_onto(s, v, || cross).then_some(v));
    let on_t = [s.0, s.1].map(|v| snaps_onto(t, v, || line_cross(t.0, t.1, v)).then_some(v));
    (on_s != [None; 2] || on_t != [None; 2]).then_some((on_s, on_t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arrangement::Segment;

    /// Checks that the column search finds every hot point a brute-force scan finds, on
    /// random points of a 200 x 200 lattice (segments reach 10 beyond it) mapped by `map`.
    fn check_columns_against_a_scan(map: impl Fn(i64, i64) -> Point) -> usize {
        let mut next = crate::test_rng::uniform(12345);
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
            let s = Segment::directed(p, q, 0, 0);
            let (y0, y1) = (s.a.y.min(s.b.y), s.a.y.max(s.b.y));
            let brute: Vec<Point> = sorted
                .iter()
                .copied()
                .filter(|&h| {
                    h.x >= s.a.x
                        && h.x <= s.b.x
                        && h.y >= y0
                        && h.y <= y1
                        && passes_through_cell((s.a, s.b), h)
                })
                .collect();
            let mut near = Vec::new();
            columns.near((s.a, s.b), &mut near);
            for h in brute {
                assert!(near.contains(&h), "{s:?} misses {h:?}");
                found += 1;
            }
        }
        found
    }

    /// `in_box` finds exactly the hot points in a box, boxes within one column and
    /// across several, on the lattice and near the grid's limit; `span` counts the
    /// columns it reads.
    #[test]
    fn in_box_finds_the_points_in_the_box() {
        let m = crate::grid::MAX_COORD;
        let maps: [&dyn Fn(i64, i64) -> Point; 2] = [&|x, y| Point { x, y }, &|x, y| Point {
            x: m - 128 * (300 - x),
            y: 128 * y,
        }];
        for map in maps {
            let mut next = crate::test_rng::uniform(99);
            let mut hot: Vec<Point> = (0..400).map(|_| map(next(200), next(200))).collect();
            hot.sort_unstable();
            hot.dedup();
            let columns = HotColumns::new(&hot);
            let mut spans = std::collections::BTreeSet::new();
            for _ in 0..500 {
                // Boxes from a point to a few columns wide (a column is about 10 wide).
                let (x, y) = (next(220) - 10, next(220) - 10);
                let (a, b) = (map(x, y), map(x + next(60), y + next(60)));
                let bbox = Bounds {
                    x0: a.x,
                    y0: a.y,
                    x1: b.x,
                    y1: b.y,
                };
                let mut found = Vec::new();
                columns.in_box(bbox, &mut found);
                found.sort_unstable();
                let want: Vec<Point> = hot
                    .iter()
                    .copied()
                    .filter(|h| {
                        h.x >= bbox.x0 && h.x <= bbox.x1 && h.y >= bbox.y0 && h.y <= bbox.y1
                    })
                    .collect();
                assert_eq!(found, want, "{bbox:?}");
                spans.insert(columns.span(bbox.x0, bbox.x1));
            }
            assert!(
                spans.contains(&1) && spans.iter().any(|&k| k > 2),
                "{spans:?}"
            );
        }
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

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    /// The module's example: `s` passes through the cell of `t`'s lower end and is cut
    /// there (and only there: `t` passes through no cell of `s`'s ends).
    #[test]
    fn an_edge_through_the_cell_of_an_end_is_cut_there() {
        let (s, t) = ((p(0, 0), p(10, 1)), (p(5, 0), p(6, 9)));
        let cross = (line_cross(s.0, s.1, t.0), line_cross(s.0, s.1, t.1));
        assert_eq!(
            vertex_snaps(s, t, cross, false),
            Some(([Some(p(5, 0)), None], [None, None]))
        );
        // Its mirror image cuts `t` instead, the roles swapped.
        let swapped = (line_cross(t.0, t.1, s.0), line_cross(t.0, t.1, s.1));
        assert_eq!(
            vertex_snaps(t, s, swapped, false),
            Some(([None, None], [Some(p(5, 0)), None]))
        );
        // A unit further down the vertex's cell is missed.
        let t = (p(5, -1), p(6, 9));
        let cross = (line_cross(s.0, s.1, t.0), line_cross(s.0, s.1, t.1));
        assert_eq!(vertex_snaps(s, t, cross, false), None);
    }

    /// A cell holds the corner that rounds to it (here, at positive coordinates, its
    /// lower left one): of two diagonals through the common corner of four cells, the one
    /// that passes by the corner's own point is cut there, and the other, ending at it,
    /// is not (with closed cells each would be cut at both ends of the other, without
    /// end).
    #[test]
    fn a_cell_corner_belongs_to_the_cell_it_rounds_to() {
        let (s, t) = ((p(5, 19), p(6, 20)), (p(5, 20), p(6, 19)));
        // The corner (5.5, 19.5) rounds to (6, 20).
        assert!(!passes_through_cell(s, t.0) && !passes_through_cell(s, t.1));
        assert!(passes_through_cell(t, s.1) && !passes_through_cell(t, s.0));
        let cross = (line_cross(s.0, s.1, t.0), line_cross(s.0, s.1, t.1));
        assert_eq!(
            vertex_snaps(s, t, cross, false),
            Some(([None, None], [None, Some(s.1)]))
        );
        // Its fragments end at the corner's point or run along the cells' lines: no
        // further cut.
        for f in [(t.0, s.1), (s.1, t.1)] {
            let f = if f.0 < f.1 { f } else { (f.1, f.0) };
            let cross = (line_cross(s.0, s.1, f.0), line_cross(s.0, s.1, f.1));
            assert_eq!(vertex_snaps(s, f, cross, false), None, "{f:?}");
        }
        // Below zero halves round down, and the cell holds its upper right corner. Beside
        // zero the corner goes to the point away from it: the cell of zero holds no side.
        let m = |q: Point| p(-q.x, -q.y);
        let (s, t) = ((m(s.1), m(s.0)), (m(t.1), m(t.0)));
        assert!(passes_through_cell(t, s.0) && !passes_through_cell(t, s.1));
        for (s, t) in [
            ((p(0, 0), p(1, 1)), (p(0, 1), p(1, 0))),
            ((p(-1, -1), p(0, 0)), (p(-1, 0), p(0, -1))),
        ] {
            let away = if s.0 == p(0, 0) { s.1 } else { s.0 };
            assert!(passes_through_cell(t, away) && !passes_through_cell(t, p(0, 0)));
            assert!(!passes_through_cell(s, t.0) && !passes_through_cell(s, t.1));
        }
    }

    /// Not between a ring's own neighbours (a spike narrower than a cell stays), nor
    /// between collinear edges (their overlap cuts them).
    #[test]
    fn neighbours_of_one_ring_and_collinear_edges_do_not_snap() {
        let (s, t) = ((p(0, 0), p(10, 1)), (p(0, 0), p(5, 0)));
        let cross = (line_cross(s.0, s.1, t.0), line_cross(s.0, s.1, t.1));
        assert_eq!(vertex_snaps(s, t, cross, true), None);
        assert_eq!(
            vertex_snaps(s, t, cross, false),
            Some(([None, Some(p(5, 0))], [None, None]))
        );
        let (s, t) = ((p(0, 0), p(10, 0)), (p(5, 0), p(20, 0)));
        assert_eq!(vertex_snaps(s, t, (0, 0), false), None);
    }

    /// Beyond 2^53 the cell of `v` is the points that round to it: half the gap below
    /// (32 units just above 2^59) and half the gap above (64 units) on each axis; a
    /// diagonal `y - x = d` from `v` meets its cell for `|d| < 96` (at `|d| = 96` only
    /// corners the cell does not hold: the upper ones in x or y).
    #[test]
    fn wide_cells_reach_half_a_gap_each_way() {
        let v = p(1 << 59, 1 << 59);
        let t = (v, p(v.x + 4096, v.y - 8192));
        for (d, snaps) in [
            (64, true),
            (-64, true),
            (96, false),
            (-96, false),
            (128, false),
        ] {
            let s = (p(v.x - 1024, v.y - 1024 + d), p(v.x + 1024, v.y + 1024 + d));
            let cross = (line_cross(s.0, s.1, t.0), line_cross(s.0, s.1, t.1));
            let found = vertex_snaps(s, t, cross, false).map(|(on_s, _)| on_s[0]);
            assert_eq!(found, snaps.then_some(Some(v)), "{d}");
        }
    }
}
