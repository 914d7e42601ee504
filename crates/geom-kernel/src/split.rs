//! Step 2, parametric split: where two edges must be cut so that they meet only at
//! common endpoints, and snap rounding's hot pixels.
//!
//! Every crossing of two edges is stored on both edges and each edge is split into
//! fragments between consecutive parameters.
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
//! This module decides for one pair (`pair_cuts`) and one cell (`passes_through_cell`);
//! [`crate::chains`] finds the pairs and cells and repeats the passes.

use crate::grid::{gap_above, gap_below, Point};
use crate::overlap::collinear_cuts;
use crate::predicates::{crossing_point, orient};
use crate::shape::Segment;
use std::cmp::Ordering::{self, Equal};

/// Up to two cut points for each of two segments.
pub(crate) type Cuts = ([Option<Point>; 2], [Option<Point>; 2]);

/// Whether two segments share exactly one end and are not collinear: then they meet
/// there and nowhere else, which cuts neither (and makes no node: the point is an end
/// of both).
pub(crate) fn meet_only_at_a_shared_end((a, b): (Point, Point), (c, d): (Point, Point)) -> bool {
    let other = if c == a || c == b {
        d
    } else if d == a || d == b {
        c
    } else {
        return false;
    };
    orient(a, b, other) != Equal
}

/// Where `s` and `t` must be cut so that they meet only at common endpoints; `None` when
/// they already do.
pub(crate) fn pair_cuts(s: &Segment, t: &Segment) -> Option<Cuts> {
    pair_cuts_oriented(s, t, orient(s.a, s.b, t.a), orient(s.a, s.b, t.b))
}

/// [`pair_cuts`] given the orientations of `t`'s ends on `s`'s line (`o1` of `t.a`,
/// `o2` of `t.b`), for a caller that has them.
#[inline]
pub(crate) fn pair_cuts_oriented(
    s: &Segment,
    t: &Segment,
    o1: Ordering,
    o2: Ordering,
) -> Option<Cuts> {
    if (s.a, s.b) == (t.a, t.b) {
        // Coincident: already a whole piece of each (shared edges of neighbours).
        return None;
    }
    // `t` strictly on one side of `s`'s line: they do not meet. Most pairs whose boxes
    // meet (a spike of a star over the edges of holes it passes).
    if o1 == o2 && o1 != Equal {
        return None;
    }
    // One end shared and the other off the line (neighbours in a ring, fragments of one
    // pass meeting at a cut): they meet there only ([`meet_only_at_a_shared_end`], from
    // the orientations at hand).
    if (t.a == s.a || t.a == s.b) && o2 != Equal || (t.b == s.a || t.b == s.b) && o1 != Equal {
        return None;
    }
    if o1 == Equal && o2 == Equal {
        let cuts = collinear_cuts(s, t);
        return (cuts != ([None; 2], [None; 2])).then_some(cuts);
    }
    // From here `t`'s ends are on different sides of `s`'s line, or one on it.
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

/// Hot points in vertical columns, each sorted by y, so a segment finds the hot points
/// near it by walking the columns it spans and searching each for the y-range the
/// segment covers there — not by scanning every hot point under its x-range, which for
/// long edges among many crossings (spiky stars) is quadratic.
pub(crate) struct HotColumns {
    x0: i64,
    width: i64,
    /// Per column, the hot points sorted by y.
    columns: Vec<Vec<Point>>,
}

impl HotColumns {
    pub(crate) fn new(hot: &[Point]) -> Self {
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
    pub(crate) fn span(&self, x0: i64, x1: i64) -> usize {
        self.column(x1) - self.column(x0) + 1
    }

    /// Pushes every hot point in the closed box `[x0, y0, x1, y1]`: a binary search for
    /// the y-range in each column the box spans.
    pub(crate) fn in_box(&self, [x0, y0, x1, y1]: [i64; 4], out: &mut Vec<Point>) {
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
    pub(crate) fn near(&self, s: &Segment, out: &mut Vec<Point>) {
        // How far a cell reaches past its point in x, at most: half a gap (see
        // `passes_through_cell`), which grows with the magnitude, and no hot point the
        // segment can meet is farther from the origin than its farther end.
        let reach = 1 + gap_above(s.a.x.abs().max(s.b.x.abs())) / 2;
        let (c0, c1) = (self.column(s.a.x - reach), self.column(s.b.x + reach));
        let right = self.x0 + self.columns.len() as i64 * self.width;
        if s.b.x < self.x0 - reach || s.a.x > right + reach {
            return;
        }
        let (dx, dy) = ((s.b.x - s.a.x) as f64, (s.b.y - s.a.y) as f64);
        for c in c0 as i64..=c1 as i64 {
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
pub(crate) fn passes_through_cell(s: &Segment, h: Point) -> bool {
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
/// found by a sweep over x; `segs` must be sorted by `a.x`. The validator's check of
/// every pair; the overlay finds its pairs chain against chain ([`crate::chains`]).
#[allow(dead_code)] // no caller: the validator decides on float64 coordinates (validate/)
pub(crate) fn for_each_meeting(segs: &[Segment], mut f: impl FnMut(u32, u32, Cuts)) {
    // Active entries carry what the scan reads (end x, y range) beside the index, so the
    // scan over a long active list is linear in memory, not a chase through the segment
    // array.
    struct Active {
        end_x: i64,
        y0: i64,
        y1: i64,
        index: u32,
    }
    let mut active: Vec<Active> = Vec::new();
    for (i, s) in segs.iter().enumerate() {
        let i = i as u32;
        let (sy0, sy1) = (s.a.y.min(s.b.y), s.a.y.max(s.b.y));
        let mut k = 0;
        while k < active.len() {
            let t = &active[k];
            if t.end_x < s.a.x {
                active.swap_remove(k);
                continue;
            }
            k += 1;
            if t.y1 < sy0 || sy1 < t.y0 {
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
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(ax: i64, ay: i64, bx: i64, by: i64) -> Segment {
        Segment::directed(Point { x: ax, y: ay }, Point { x: bx, y: by }, 0, 0)
    }

    #[test]
    fn a_proper_crossing_cuts_both_at_the_rounded_point() {
        let (cs, ct) = pair_cuts(&seg(0, 0, 4, 3), &seg(0, 3, 4, 0)).unwrap();
        // The exact crossing is (2, 1.5); halves round away from zero.
        assert_eq!(cs, [Some(Point { x: 2, y: 2 }), None]);
        assert_eq!(ct, cs);
    }

    #[test]
    fn an_endpoint_inside_the_other_cuts_only_the_other() {
        let (cs, ct) = pair_cuts(&seg(0, 0, 4, 0), &seg(2, 0, 2, 5)).unwrap();
        assert_eq!((cs, ct), ([Some(Point { x: 2, y: 0 }), None], [None, None]));
    }

    #[test]
    fn common_endpoints_and_coincident_segments_need_no_cut() {
        assert!(pair_cuts(&seg(0, 0, 4, 0), &seg(4, 0, 6, 5)).is_none());
        assert!(pair_cuts(&seg(0, 0, 4, 0), &seg(4, 0, 0, 0)).is_none());
        assert!(pair_cuts(&seg(0, 0, 1, 1), &seg(3, 3, 5, 5)).is_none());
    }
}

#[cfg(test)]
mod hot_column_tests {
    use super::*;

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
                let bbox = [a.x, a.y, b.x, b.y];
                let mut found = Vec::new();
                columns.in_box(bbox, &mut found);
                found.sort_unstable();
                let want: Vec<Point> = hot
                    .iter()
                    .copied()
                    .filter(|h| {
                        h.x >= bbox[0] && h.x <= bbox[2] && h.y >= bbox[1] && h.y <= bbox[3]
                    })
                    .collect();
                assert_eq!(found, want, "{bbox:?}");
                spans.insert(columns.span(bbox[0], bbox[2]));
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
}
