//! Reach: the answer edges that restored vertices can come to meet, found through a
//! uniform grid of cells laid over the restored edges, so that a crowded answer (long
//! restored spikes among many) is checked as locally as a sparse one.
//!
//! The local check ([`super::nearby`]) reads, for a pair of an edge at a restored vertex
//! and an edge near it, the orientation sign of each end of one against the other, and
//! a changed sign counts only for an end `q` within a unit of the segment's box. Such a
//! sign cannot change when `|u × v| > |u|₁ + |v|₁ + 2` (`u` the segment, `v` from its
//! start to `q`; each point moves by at most half a unit per axis, see
//! [`super::clearance`]). Both conditions together put `q` within 7 units of the
//! segment (Euclidean, so per axis too): the distance to its line is
//! `|u × v| / |u| <= (|u|₁ + |v|₁ + 2) / |u| <= 2√2 + 4 / |u| < 6.9`, as `|v|₁ <=
//! |u|₁ + 2` in the box grown by a unit; and where the foot of `q` lies beyond an end,
//! `q` is behind that end by at most `(|u_x| + |u_y|) / |u| <= √2` along the segment.
//! So only pairs of edges that come within [`REACH`] units of each other, per axis, can
//! hold a changed sign.
//!
//! Those pairs are found with cells: the box around the restored edges is cut into at
//! most [`CELLS`] square cells of a power-of-two side; each restored edge marks the
//! cells that its pieces' boxes (grown by [`REACH`]) cover, a piece being the segment
//! between parameters `k / 2^j` and `(k + 1) / 2^j`, with `2^j` pieces so that none is
//! longer than a cell; and each answer edge looks up the cells its own pieces cover.
//! A point of one edge within [`REACH`] of a point of the other lies in a piece box of
//! the one, and the other's grown piece box covers it: the two share that cell. The
//! boxes of the pieces are integers rounded outwards from the exact points at those
//! parameters, so no rounding loses a cell. A long answer edge far from every restored
//! edge costs its pieces' look-ups; a short one (most) a bit test or two.
//!
//! What [`signs_hold`] says is only ever "every sign holds" or "one may not": the first
//! lets every restored vertex keep its original (the answer meets itself as the grid
//! answer does); the second hands the answer to the full local check, which says which
//! vertices go back.

use super::nearby::{blame, GridBox, Rings};
use crate::grid::Point;
use crate::validate::exact::Scale;

/// How far apart, per axis, two edges can be and still hold a sign that restoring
/// changes (at most 7 units, see the module's text; one to spare).
const REACH: i64 = 8;

/// Cells of the grid over the restored edges, at most (a bit each).
const CELLS: u64 = 1 << 20;

/// Candidate pairs tested per answer edge and restored edge, before the search gives up
/// (the full local check then decides, as without it).
const BUDGET: usize = 16;

/// What the search over the cells found.
#[derive(Debug, PartialEq)]
pub(crate) enum Reach {
    /// No sign of any pair that can change does: every restored vertex may keep its
    /// original.
    Hold,
    /// Some sign changed, or the pairs were too many: the full local check decides.
    Unknown,
}

/// A restored edge: its start (the flat index; the edge runs to the next vertex of its
/// ring) and its box grown by [`REACH`].
#[derive(Debug, Clone, Copy)]
struct RestoredEdge {
    start: usize,
    reach: GridBox,
}

/// A mark: a piece of restored edge `edge` (an index into the restored edges), whose
/// box grown by [`REACH`] starts at `x0`, reaches cell `cell`. Sorted by cell, then by
/// `x0`: an answer edge reads only the marks of its cell whose box can meet its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Mark {
    cell: u32,
    x0: i64,
    edge: u32,
}

/// The square cells over a box of the grid: `side = 2^shift` units, `width` cells a row.
struct Cells {
    origin: Point,
    /// The last grid point inside, per axis.
    last: Point,
    shift: u32,
    width: u64,
    height: u64,
    /// One bit a cell: whether any restored edge marks it.
    marked: Vec<u64>,
    /// One bit a cell of the cells and a ring of cells around them, by [`Cells::of`]'s
    /// column and row: whether a marked cell is within one of it.
    near_marked: Vec<u64>,
}

/// A cell's column and row, counted from 1 so that 0 and one past the last stand for
/// the outside (see [`Cells::of`]).
#[derive(Debug, Clone, Copy)]
struct CellAt {
    x: u64,
    y: u64,
}

/// A closed range of cells, per axis.
#[derive(Debug, Clone, Copy)]
struct CellRange {
    x0: u64,
    x1: u64,
    y0: u64,
    y1: u64,
}

impl Cells {
    /// Cells over `around`, of the finest power-of-two side of at least `finest` units
    /// that needs at most [`CELLS`] cells (the box may be a thin band along an axis,
    /// where rounded vertices are).
    fn over(around: GridBox, finest: u64) -> Cells {
        let (w, h) = (around.x1.abs_diff(around.x0), around.y1.abs_diff(around.y0));
        let count = |shift: u32| ((w >> shift) + 1).saturating_mul((h >> shift) + 1);
        let mut shift = 0;
        while count(shift) > CELLS || finest >> shift > 1 {
            shift += 1;
        }
        let width = (w >> shift) + 1;
        let height = (h >> shift) + 1;
        Cells {
            origin: Point {
                x: around.x0,
                y: around.y0,
            },
            last: Point {
                x: around.x1,
                y: around.y1,
            },
            shift,
            width,
            height,
            marked: vec![0; (width * height).div_ceil(64) as usize],
            near_marked: vec![0; ((width + 2) * (height + 2)).div_ceil(64) as usize],
        }
    }

    /// The cells `b` covers, if it meets the cells' box.
    #[inline]
    fn range(&self, b: &GridBox) -> Option<CellRange> {
        let (o, l) = (self.origin, self.last);
        if b.x1 < o.x || b.y1 < o.y || b.x0 > l.x || b.y0 > l.y {
            return None;
        }
        let cell = |v: i64, from: i64| v.abs_diff(from) >> self.shift;
        Some(CellRange {
            x0: cell(b.x0.max(o.x), o.x),
            x1: cell(b.x1.min(l.x), o.x),
            y0: cell(b.y0.max(o.y), o.y),
            y1: cell(b.y1.min(l.y), o.y),
        })
    }

    /// The column and row of the cell of `p`, counted from 1: 0 before the first, one
    /// past the last after it (`(v - o) >> shift` plus one for `v` inside, as the side
    /// is `2^shift`).
    #[inline]
    fn of(&self, p: Point) -> CellAt {
        let side = 1i64 << self.shift;
        let at = |v: i64, o: i64, l: i64| (v.clamp(o - side, l + side) - (o - side)) as u64 >> self.shift;
        CellAt {
            x: at(p.x, self.origin.x, self.last.x),
            y: at(p.y, self.origin.y, self.last.y),
        }
    }

    /// The cells between those of two points, if any is one of these cells.
    #[inline]
    fn between(&self, a: CellAt, b: CellAt) -> Option<CellRange> {
        let (x0, x1) = (a.x.min(b.x).max(1), a.x.max(b.x).min(self.width));
        let (y0, y1) = (a.y.min(b.y).max(1), a.y.max(b.y).min(self.height));
        (x0 <= x1 && y0 <= y1).then_some(CellRange {
            x0: x0 - 1,
            x1: x1 - 1,
            y0: y0 - 1,
            y1: y1 - 1,
        })
    }

    /// The cells of `r`, by number.
    fn each(&self, r: CellRange) -> impl Iterator<Item = u32> + '_ {
        (r.y0..=r.y1).flat_map(move |y| (r.x0..=r.x1).map(move |x| (y * self.width + x) as u32))
    }

    fn mark(&mut self, cell: u32) {
        self.marked[cell as usize / 64] |= 1 << (cell % 64);
        // Cell `(x, y)` is `(x + 1, y + 1)` in `near_marked`'s columns and rows.
        let (x, y) = (u64::from(cell) % self.width, u64::from(cell) / self.width);
        for row in y..y + 3 {
            for column in x..x + 3 {
                let at = row * (self.width + 2) + column;
                self.near_marked[at as usize / 64] |= 1 << (at % 64);
            }
        }
    }

    /// Whether a marked cell is within one cell of `c` (as [`Cells::of`] gives it).
    #[inline]
    fn near_a_mark(&self, c: CellAt) -> bool {
        let at = c.y * (self.width + 2) + c.x;
        self.near_marked[at as usize / 64] & (1 << (at % 64)) != 0
    }

    #[inline]
    fn is_marked(&self, cell: u32) -> bool {
        self.marked[cell as usize / 64] & (1 << (cell % 64)) != 0
    }
}

/// `n / d` rounded down, for `d != 0`.
fn floor_div(n: i128, d: i128) -> i128 {
    if d < 0 {
        (-n).div_euclid(-d)
    } else {
        n.div_euclid(d)
    }
}

/// The boxes of the pieces of the segment `p → q` that can meet `within`, each at most
/// `2^shift` units along either axis: the exact points at parameters `k / 2^j` rounded
/// outwards. Pieces are counted along the longer axis, so at most `2 + span / 2^(shift
/// - 1)` of them lie across `within` whatever the segment's length.
fn pieces(p: Point, q: Point, shift: u32, within: &GridBox) -> impl Iterator<Item = GridBox> {
    let (dx, dy) = (i128::from(q.x - p.x), i128::from(q.y - p.y));
    let long = dx.unsigned_abs().max(dy.unsigned_abs());
    let mut j = 0;
    while long >> j > 1u128 << shift {
        j += 1;
    }
    // The pieces whose stretch of the longer axis can meet `within`'s, one to spare on
    // each side: the parameter of a coordinate `v` is `(v - start) / d`.
    let (start, d, lo, hi) = if dx.unsigned_abs() >= dy.unsigned_abs() {
        (p.x, dx, within.x0, within.x1)
    } else {
        (p.y, dy, within.y0, within.y1)
    };
    let last = (1i128 << j) - 1;
    let (from, to) = if d == 0 {
        (0, 0)
    } else {
        let k = |v: i64| floor_div((i128::from(v) - i128::from(start)) << j, d);
        let (a, b) = (k(lo), k(hi));
        ((a.min(b) - 1).max(0), (a.max(b) + 1).min(last))
    };
    // `v · 2^j` at parameter `k / 2^j`, floored and ceiled back to units.
    let at = move |v: i64, d: i128, k: i128| (i128::from(v) << j) + k * d;
    let floor = move |w: i128| (w >> j) as i64;
    let ceil = move |w: i128| (-((-w) >> j)) as i64;
    (from..=to).map(move |k| {
        let (x0, x1) = (at(p.x, dx, k), at(p.x, dx, k + 1));
        let (y0, y1) = (at(p.y, dy, k), at(p.y, dy, k + 1));
        GridBox {
            x0: floor(x0.min(x1)),
            y0: floor(y0.min(y1)),
            x1: ceil(x0.max(x1)),
            y1: ceil(y0.max(y1)),
        }
    })
}

/// Whether every orientation sign that restoring the vertices at the flat indices
/// `moved` (ascending) to `originals` could change holds (see the module's text);
/// `points` are the answer's grid points, `image` their `f64` values, `scale` one that
/// fits every coordinate of both.
///
/// For example (crate-private, so run as the unit test below rather than as a doctest):
///
/// ```text
/// // a triangle whose third vertex is restored a fraction of a unit: every sign holds
/// let reach = signs_hold(&[0, 3], &points, &image, &[2], &[[4.25, 5.75]], scale);
/// assert_eq!(reach, Reach::Hold);
/// ```
pub(crate) fn signs_hold(
    ring_offsets: &[i64],
    points: &[Point],
    image: &[[f64; 2]],
    moved: &[usize],
    originals: &[[f64; 2]],
    scale: Scale,
) -> Reach {
    let rings = Rings { ring_offsets };
    let mut starts: Vec<usize> = moved.iter().flat_map(|&i| [rings.prev(i), i]).collect();
    starts.sort_unstable();
    starts.dedup();
    let edges: Vec<RestoredEdge> = starts
        .iter()
        .map(|&s| RestoredEdge {
            start: s,
            reach: GridBox::of(points[s], points[rings.next(s)]).grown(REACH),
        })
        .collect();
    let Some(around) = edges.iter().map(|e| e.reach).reduce(GridBox::union) else {
        return Reach::Hold;
    };
    // Cells about as long as the restored edges: each marks a few, and an answer edge
    // beside one shares its cell with few others.
    let mut extents: Vec<u64> = starts
        .iter()
        .map(|&s| {
            let (p, q) = (points[s], points[rings.next(s)]);
            p.x.abs_diff(q.x).max(p.y.abs_diff(q.y))
        })
        .collect();
    let half = extents.len() / 2;
    let (_, &mut median, _) = extents.select_nth_unstable(half);
    let mut cells = Cells::over(around, median);
    let mut marks = Vec::with_capacity(2 * edges.len());
    // The widest grown piece: a mark of a cell reaches an answer edge's box only from
    // at most this far left of it.
    let mut widest = 0;
    for (k, e) in edges.iter().enumerate() {
        let (p, q) = (points[e.start], points[rings.next(e.start)]);
        for piece in pieces(p, q, cells.shift, &around) {
            let grown = piece.grown(REACH);
            let Some(range) = cells.range(&grown) else {
                continue;
            };
            widest = widest.max(grown.x1 - grown.x0);
            for cell in cells.each(range) {
                marks.push(Mark {
                    cell,
                    x0: grown.x0,
                    edge: k as u32,
                });
            }
        }
    }
    for m in &marks {
        cells.mark(m.cell);
    }
    marks.sort_unstable();
    marks.dedup();
    let mut is_moved = vec![false; points.len()];
    for &i in moved {
        is_moved[i] = true;
    }
    let current = |i: usize| {
        scale.apply(match moved.binary_search(&i) {
            Ok(k) => originals[k],
            Err(_) => image[i],
        })
    };
    let mut budget = BUDGET * (points.len() + edges.len());
    let mut blamed = Vec::new();
    // The pair of restored edge `e` and answer edge `f → g`, tested once a cell.
    let mut holds = |e: &RestoredEdge, f: usize, g: usize, fb: &GridBox| {
        if e.start == f || !e.reach.meets(fb) {
            return true;
        }
        let quad = [e.start, rings.next(e.start), f, g];
        blame(&quad, points, &quad.map(current), &is_moved, &mut blamed);
        blamed.is_empty()
    };
    // The restored edges marking `cell`, each tested against the answer edge `f → g`.
    let mut near_in = |cell: u32, f: usize, g: usize, fb: &GridBox| {
        let from = marks.partition_point(|m| (m.cell, m.x0) < (cell, fb.x0 - widest));
        for m in marks[from..]
            .iter()
            .take_while(|m| m.cell == cell && m.x0 <= fb.x1)
        {
            let Some(left) = budget.checked_sub(1) else {
                return false;
            };
            budget = left;
            if !holds(&edges[m.edge as usize], f, g, fb) {
                return false;
            }
        }
        true
    };
    for r in ring_offsets.windows(2) {
        let (s, end) = (r[0] as usize, r[1] as usize);
        let mut from_cell = cells.of(points[s]);
        for f in s..end {
            let g = if f + 1 < end { f + 1 } else { s };
            let (a, b) = (from_cell, cells.of(points[g]));
            from_cell = b;
            // An edge between neighbouring cells (most: cells are as long as the restored
            // edges) covers only cells within one of its start's; its ends' cells are
            // clamped to the ring around the cells, which keeps that true.
            if a.x.abs_diff(b.x) <= 1 && a.y.abs_diff(b.y) <= 1 && !cells.near_a_mark(a) {
                continue;
            }
            // The cells of the edge's box are those between its ends' cells.
            let Some(range) = cells.between(a, b) else {
                continue;
            };
            let fb = GridBox::of(points[f], points[g]);
            let few = (range.x1 - range.x0 + 1) * (range.y1 - range.y0 + 1) <= 4;
            if few {
                for cell in cells.each(range) {
                    if cells.is_marked(cell) && !near_in(cell, f, g, &fb) {
                        return Reach::Unknown;
                    }
                }
                continue;
            }
            for piece in pieces(points[f], points[g], cells.shift, &around) {
                let Some(range) = cells.range(&piece) else {
                    continue;
                };
                for cell in cells.each(range) {
                    if cells.is_marked(cell) && !near_in(cell, f, g, &fb) {
                        return Reach::Unknown;
                    }
                }
            }
        }
    }
    Reach::Hold
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    fn image_of(points: &[Point]) -> Vec<[f64; 2]> {
        points.iter().map(|p| [p.x as f64, p.y as f64]).collect()
    }

    fn unit_scale() -> Scale {
        Scale::fit(0.25, 1e6).unwrap()
    }

    #[test]
    fn pieces_cover_the_segment_and_are_at_most_a_cell_long() {
        for (a, b) in [
            (p(0, 0), p(1000, 3)),
            (p(-7, 5), p(13, -900)),
            (p(3, 3), p(4, 4)),
            (p(-(1 << 60), 1 << 60), p(1 << 60, -(1 << 60))),
        ] {
            // Shifts that cut each segment into at most a few thousand pieces.
            let big = a.x.abs() >= 1 << 20;
            for shift in [0, 3, 8, 61].map(|s| if big { s + 50 } else { s }) {
                let everywhere = GridBox::of(p(-(1 << 61), -(1 << 61)), p(1 << 61, 1 << 61));
                let boxes: Vec<GridBox> = pieces(a, b, shift, &everywhere).collect();
                let side = 1i128 << shift;
                for piece in &boxes {
                    // Rounded outwards, a piece spans at most a cell and two units.
                    assert!(i128::from(piece.x1) - i128::from(piece.x0) <= side + 2);
                    assert!(i128::from(piece.y1) - i128::from(piece.y0) <= side + 2);
                }
                // Consecutive pieces meet, and the ends are in the first and last.
                assert!(boxes.windows(2).all(|w| w[0].meets(&w[1])));
                let at = |b: &GridBox, q: Point| b.meets(&GridBox::of(q, q));
                assert!(at(&boxes[0], a) && at(&boxes[boxes.len() - 1], b));
            }
        }
    }

    #[test]
    fn a_vertex_restored_within_its_cell_holds() {
        let points = [p(0, 0), p(8, 0), p(4, 6)];
        let reach = signs_hold(
            &[0, 3],
            &points,
            &image_of(&points),
            &[2],
            &[[4.25, 5.75]],
            unit_scale(),
        );
        assert_eq!(reach, Reach::Hold);
    }

    #[test]
    fn a_vertex_restored_across_a_far_long_edge_is_found() {
        // A long thin shell whose far vertex (500, 1) comes back below the bottom edge
        // from (0, 0) to (1000, 0): the edges' boxes meet only far from both ends of
        // the restored edges' neighbours, through the cells along the bottom edge.
        let points = [p(0, 0), p(1000, 0), p(1000, 40), p(500, 1), p(0, 40)];
        let originals = [[500.0, -0.25]];
        let reach = signs_hold(
            &[0, 5],
            &points,
            &image_of(&points),
            &[3],
            &originals,
            unit_scale(),
        );
        assert_eq!(reach, Reach::Unknown);
        let originals = [[500.25, 1.25]];
        let reach = signs_hold(
            &[0, 5],
            &points,
            &image_of(&points),
            &[3],
            &originals,
            unit_scale(),
        );
        assert_eq!(reach, Reach::Hold);
    }
}
