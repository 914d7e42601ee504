//! The local check of restored vertices: which of them must keep their grid values.
//!
//! The grid answer is valid, and its `f64` image (an exact affine image of the grid) is
//! too. Restoring input vertices moves some vertices by at most half a unit per axis.
//! Whether the answer stays valid depends on how its edges meet: every relation the
//! validator reads — whether two edges cross or touch, on which side of an edge a vertex
//! lies, which way a ring turns at a vertex — is a function of orientation signs (and,
//! for collinear points, of whether a point lies in a segment's box) of edge endpoints
//! against edges. An edge with no restored endpoint did not move; two edges whose grid
//! boxes are more than a unit apart cannot come to meet, nor can a vertex come to cross
//! the edge of the other, in any state between the two (each moves under half a unit).
//! So the check is: for every pair of an edge incident to a restored vertex and an edge
//! whose box lies within a unit of it, every sign of the grid answer of an end of one
//! against the other (an end within a unit of that segment's box: the closest approach
//! of two segments is at an end of one, and a point beyond a segment's ends may change
//! sides of its line without meeting it) holds for the restored points too. Where one does not, the restored vertices of that test (the
//! point, or the edge's ends) go back to their grid values — all occurrences of their
//! grid point alike — and the pairs are checked again, until every sign holds. When all
//! signs of all near pairs are those of the grid answer, the restored answer meets
//! itself exactly as the grid answer does, so it is valid.
//!
//! The cost is a box query per answer edge against the moved edges (sorted by their
//! box's left side), plus the near pairs, each a handful of exact orientation tests
//! (Shewchuk's, [`crate::validate`]'s exact predicates). A pair whose every grid sign is
//! clear by more than the restoring can move it ([`kept_signs`]) is not kept: boxes
//! meeting is a loose test where many edges end at one point. Nothing of it runs when no
//! vertex was restored. Past [`BUDGET`] box tests per edge the search stops and says so
//! ([`Verdict::Crowded`]).

use std::cmp::Ordering;

use crate::grid::Point;
use crate::predicates;
use crate::validate::exact::{self, Scale, P};

/// Rounds of "send the blamed vertices back" before the whole answer goes back to its
/// grid values (each round sends at least one back; a round fixes a whole spot).
const ROUNDS: usize = 16;

/// The candidate search gives up past this many box tests per answer edge and moved
/// edge (long moved edges among many: the spikes of a star), for the whole check.
const BUDGET: usize = 64;

/// What the local check found.
#[derive(Debug, PartialEq)]
pub(crate) enum Verdict {
    /// These grid points (sorted) go back to their grid values; the rest stay restored.
    Back(Vec<Point>),
    /// Every point goes back: the rounds ran out, or the coordinates span more than the
    /// exact predicates cover.
    AllBack,
    /// The near pairs are too many to find cheaply; the caller checks another way.
    Crowded,
}

/// Moved edges beyond this many are split: the widest go to a short list every answer
/// edge is tested against, so that one long edge does not widen every box query.
const WIDE: usize = 32;

/// An edge's box on the grid.
#[derive(Debug, Clone, Copy)]
pub(super) struct GridBox {
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
}

impl GridBox {
    pub(super) fn of(p: Point, q: Point) -> GridBox {
        GridBox {
            x0: p.x.min(q.x),
            y0: p.y.min(q.y),
            x1: p.x.max(q.x),
            y1: p.y.max(q.y),
        }
    }

    /// Grown by `d` on every side.
    pub(super) fn grown(self, d: i64) -> GridBox {
        GridBox {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }

    pub(super) fn meets(&self, o: &GridBox) -> bool {
        self.x0 <= o.x1 && o.x0 <= self.x1 && self.y0 <= o.y1 && o.y0 <= self.y1
    }
}

/// A moved edge: its start vertex (the flat index; the edge runs to the next vertex of
/// its ring) and its box grown by a unit.
#[derive(Debug, Clone, Copy)]
struct MovedEdge {
    start: usize,
    near: GridBox,
}

/// The rings' edges: the next and previous vertex of each flat vertex index.
struct Rings<'a> {
    ring_offsets: &'a [i64],
}

impl Rings<'_> {
    fn ring(&self, i: usize) -> (usize, usize) {
        let r = self.ring_offsets.partition_point(|&o| o as usize <= i) - 1;
        (
            self.ring_offsets[r] as usize,
            self.ring_offsets[r + 1] as usize,
        )
    }

    fn next(&self, i: usize) -> usize {
        let (s, e) = self.ring(i);
        if i + 1 < e {
            i + 1
        } else {
            s
        }
    }

    fn prev(&self, i: usize) -> usize {
        let (s, e) = self.ring(i);
        if i > s {
            i - 1
        } else {
            e - 1
        }
    }
}

/// Which restored vertices must go back to their grid values (see [`Verdict`]).
///
/// `points` are the answer's grid points, `image` their `f64` values, and `originals`
/// the restored values of the points at the flat indices `moved` (ascending).
///
/// For example (crate-private, so run as the unit test below rather than as a doctest):
///
/// ```text
/// // a triangle whose third vertex is restored a fraction of a unit: nothing goes back
/// let back = reverted_points(&[0, 3], &points, &image, &[2], &[[4.25, 5.75]]);
/// assert_eq!(back, Verdict::Back(vec![]));
/// ```
pub(crate) fn reverted_points(
    ring_offsets: &[i64],
    points: &[Point],
    image: &[[f64; 2]],
    moved: &[usize],
    originals: &[[f64; 2]],
) -> Verdict {
    let rings = Rings { ring_offsets };
    let Some(pairs) = near_pairs(&rings, points, moved) else {
        return Verdict::Crowded;
    };
    let mut is_moved = vec![false; points.len()];
    for &i in moved {
        is_moved[i] = true;
    }
    let restored = |i: usize| match moved.binary_search(&i) {
        Ok(k) => originals[k],
        Err(_) => image[i],
    };
    // One scale for every point a test reads (the pairs' ends, restored or not).
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for &i in pairs.iter().flatten() {
        for v in restored(i).iter().chain(&image[i]) {
            let a = v.abs();
            if a != 0.0 {
                lo = lo.min(a);
                hi = hi.max(a);
            }
        }
    }
    let Some(scale) = Scale::fit(lo.min(hi), hi) else {
        return Verdict::AllBack;
    };
    let current =
        |i: usize, is_moved: &[bool]| scale.apply(if is_moved[i] { restored(i) } else { image[i] });
    // The moved vertices by grid point: a point goes back at all its occurrences.
    let mut by_point: Vec<(Point, usize)> = moved.iter().map(|&i| (points[i], i)).collect();
    by_point.sort_unstable();
    let mut back: Vec<Point> = Vec::new();
    for _ in 0..ROUNDS {
        let mut blamed = Vec::new();
        for quad in &pairs {
            if quad.iter().any(|&i| is_moved[i]) {
                let at = quad.map(|i| current(i, &is_moved));
                blame(quad, points, &at, &is_moved, &mut blamed);
            }
        }
        if blamed.is_empty() {
            back.sort_unstable();
            return Verdict::Back(back);
        }
        blamed.sort_unstable();
        blamed.dedup();
        for p in blamed {
            let from = by_point.partition_point(|&(q, _)| q < p);
            for &(_, i) in by_point[from..].iter().take_while(|&&(q, _)| q == p) {
                is_moved[i] = false;
            }
            back.push(p);
        }
    }
    Verdict::AllBack
}

/// The pairs of an edge with a moved endpoint and an edge whose box is within a unit of
/// it, as the flat indices `[a, b, c, d]` of the edges `a → b` and `c → d`, each pair
/// once; `None` past the [`BUDGET`].
fn near_pairs(rings: &Rings<'_>, points: &[Point], moved: &[usize]) -> Option<Vec<[usize; 4]>> {
    let mut starts: Vec<usize> = moved.iter().flat_map(|&i| [rings.prev(i), i]).collect();
    starts.sort_unstable();
    starts.dedup();
    let mut edges: Vec<MovedEdge> = starts
        .iter()
        .map(|&s| MovedEdge {
            start: s,
            near: GridBox::of(points[s], points[rings.next(s)]).grown(1),
        })
        .collect();
    let width = |e: &MovedEdge| e.near.x1 - e.near.x0;
    let mut wide = Vec::new();
    if edges.len() > 2 * WIDE {
        let k = edges.len() - WIDE;
        edges.select_nth_unstable_by_key(k, width);
        wide = edges.split_off(k);
    }
    edges.sort_unstable_by_key(|e| e.near.x0);
    wide.sort_unstable_by_key(|e| e.near.x0);
    let widest = edges.iter().map(width).max().unwrap_or(0);
    let widest_wide = wide.iter().map(width).max().unwrap_or(0);
    let (by_left, wide_by_left) = (ByLeft::new(&edges), ByLeft::new(&wide));
    // Most answer edges are far from every moved one: one box test each sends them on.
    let around = |list: &[MovedEdge]| {
        list.iter().map(|e| e.near).reduce(|a, b| GridBox {
            x0: a.x0.min(b.x0),
            y0: a.y0.min(b.y0),
            x1: a.x1.max(b.x1),
            y1: a.y1.max(b.y1),
        })
    };
    let (all_narrow, all_wide) = (around(&edges), around(&wide));
    let mut budget = BUDGET * (points.len() + moved.len());
    let mut pairs = Vec::new();
    let mut note = |e: &MovedEdge, f: usize, fb: &GridBox| {
        if e.start != f && e.near.meets(fb) {
            let (s, t) = (e.start.min(f), e.start.max(f));
            let quad = [s, rings.next(s), t, rings.next(t)];
            if !kept_signs(&quad, points) {
                pairs.push(quad);
            }
        }
    };
    for r in rings.ring_offsets.windows(2) {
        let (s, e) = (r[0] as usize, r[1] as usize);
        for f in s..e {
            let g = if f + 1 < e { f + 1 } else { s };
            let fb = GridBox::of(points[f], points[g]);
            if all_narrow.is_some_and(|b| b.meets(&fb)) {
                let (from, to) = (by_left.before(fb.x0 - widest), by_left.before(fb.x1 + 1));
                let near = edges.get(from..to).unwrap_or(&[]);
                budget = budget.checked_sub(near.len())?;
                for m in near {
                    note(m, f, &fb);
                }
            }
            if all_wide.is_some_and(|b| b.meets(&fb)) {
                // Every wide edge counts against the budget; only those whose left side
                // is within reach can meet the edge.
                budget = budget.checked_sub(wide.len())?;
                let (from, to) = (
                    wide_by_left.before(fb.x0 - widest_wide),
                    wide_by_left.before(fb.x1 + 1),
                );
                for m in wide.get(from..to).unwrap_or(&[]) {
                    note(m, f, &fb);
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    Some(pairs)
}

/// The left sides of moved edges' boxes, sorted, with where each of a few equal buckets
/// of them starts: a window query of the search is a table look-up and a step or two,
/// where a binary search would take a dozen for every answer edge.
struct ByLeft {
    lefts: Vec<i64>,
    /// The first left side, where bucket 0 starts.
    origin: i64,
    /// Buckets are `2^shift` units wide.
    shift: u32,
    /// How many left sides lie in the buckets before each bucket.
    first: Vec<u32>,
}

impl ByLeft {
    /// The index of `edges`, which are sorted by their box's left side.
    fn new(edges: &[MovedEdge]) -> ByLeft {
        let lefts: Vec<i64> = edges.iter().map(|e| e.near.x0).collect();
        let (Some(&origin), Some(&last)) = (lefts.first(), lefts.last()) else {
            return ByLeft {
                lefts,
                origin: 0,
                shift: 0,
                first: vec![0],
            };
        };
        let span = last.abs_diff(origin);
        let buckets = 2 * lefts.len().next_power_of_two() as u64;
        let mut shift = 0;
        while span >> shift >= buckets {
            shift += 1;
        }
        let mut first = vec![0u32; (span >> shift) as usize + 2];
        for &x in &lefts {
            first[(x.abs_diff(origin) >> shift) as usize + 1] += 1;
        }
        for b in 1..first.len() {
            first[b] += first[b - 1];
        }
        ByLeft {
            lefts,
            origin,
            shift,
            first,
        }
    }

    /// How many left sides are below `q`: `partition_point(|x| x < q)`.
    #[inline]
    fn before(&self, q: i64) -> usize {
        let n = self.lefts.len();
        if n == 0 || q <= self.origin {
            return 0;
        }
        if q > self.lefts[n - 1] {
            return n;
        }
        // Every left side of the buckets before `q`'s is below it; within its bucket
        // the scan stops at the first that is not, at the latest at the last one.
        let mut i = self.first[(q.abs_diff(self.origin) >> self.shift) as usize] as usize;
        while self.lefts[i] < q {
            i += 1;
        }
        i
    }
}

/// The tests of [`blame`], in the quad's order: each end of either edge against the
/// line of the other.
const TESTS: [[usize; 3]; 4] = [[0, 1, 2], [0, 1, 3], [2, 3, 0], [2, 3, 1]];

/// Whether no test of the pair `quad` can change sign however its vertices are restored
/// (each within half a unit per axis of its grid point, [`predicates::orient_kept`]), so
/// that [`blame`] would never blame it and the pair need not be kept. Edges through one
/// point (a fan's spokes) have boxes that all meet there, but only the nearly collinear
/// ones can change their order around it: the others are dropped here, so the pairs kept
/// grow with the answer's edges rather than with moved edges times edges at the point.
fn kept_signs(quad: &[usize; 4], points: &[Point]) -> bool {
    TESTS.iter().all(|&[l0, l1, q]| {
        let (g0, g1, gq) = (points[quad[l0]], points[quad[l1]], points[quad[q]]);
        gq == g0 || gq == g1 || predicates::orient_kept(g0, g1, gq)
    })
}

/// Whether `p` lies in the closed box of `a` and `b`, on the grid.
fn in_grid_box(a: Point, b: Point, p: Point) -> bool {
    a.x.min(b.x) <= p.x && p.x <= a.x.max(b.x) && a.y.min(b.y) <= p.y && p.y <= a.y.max(b.y)
}

/// Pushes onto `blamed` the grid points of the moved vertices of every test of the pair
/// `quad` whose sign differs between the grid answer and the current points `at` (scaled,
/// in the quad's order), for a point within a unit of the segment's box: each end of
/// either edge against the line of the other (an end shared by grid point is the same
/// point in both, and its tests are read through the other end), with the box test for
/// collinear ones.
fn blame(
    quad: &[usize; 4],
    points: &[Point],
    at: &[P; 4],
    is_moved: &[bool],
    blamed: &mut Vec<Point>,
) {
    for [l0, l1, q] in TESTS {
        let [i0, i1, iq] = [quad[l0], quad[l1], quad[q]];
        let (g0, g1, gq) = (points[i0], points[i1], points[iq]);
        if gq == g0 || gq == g1 {
            continue;
        }
        let on_grid = predicates::orient(g0, g1, gq);
        let (c0, c1, cq) = (at[l0], at[l1], at[q]);
        let same = exact::orient(c0, c1, cq) == on_grid
            && (on_grid != Ordering::Equal || in_grid_box(g0, g1, gq) == exact::in_box(c0, c1, cq));
        // A side changed far beyond the segment's ends changes no contact: two segments
        // come to meet only through an end within a unit of the other segment.
        if !same && GridBox::of(g0, g1).grown(1).meets(&GridBox::of(gq, gq)) {
            blamed.extend(
                [i0, i1, iq]
                    .iter()
                    .filter(|&&i| is_moved[i])
                    .map(|&i| points[i]),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_queries_agree_with_a_binary_search() {
        let mut state = 7u64;
        for len in [0usize, 1, 2, 5, 33, 200] {
            let mut edges: Vec<MovedEdge> = (0..len)
                .map(|k| {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    let x =
                        (state >> 20) as i64 % 1000 - 500 + if k % 7 == 0 { 1 << 50 } else { 0 };
                    MovedEdge {
                        start: k,
                        near: GridBox::of(Point { x, y: 0 }, Point { x: x + 3, y: 1 }),
                    }
                })
                .collect();
            edges.sort_unstable_by_key(|e| e.near.x0);
            let index = ByLeft::new(&edges);
            for q in (-600..600).chain([1 << 50, (1 << 50) + 1, i64::MIN / 4, i64::MAX / 4]) {
                let want = edges.partition_point(|e| e.near.x0 < q);
                assert_eq!(index.before(q), want, "{len} edges, {q}");
            }
        }
    }

    /// The grid answer of a fan's difference (every other wedge of `n` around the origin,
    /// a triangle each, rim at radius 2^30 units) with the rim vertices of the eight
    /// wedges beside the x axis restored (where the grid rounds, coordinates near zero):
    /// every moved spoke's box meets about half the spokes' boxes at the
    /// apex, but no pair of them is near enough to collinear to change its order there,
    /// so the pairs kept are a few per moved edge, not a share of all edges.
    #[test]
    fn spokes_through_one_point_keep_only_their_nearly_collinear_pairs() {
        let n = 2000;
        let mut next = crate::test_rng::uniform(5);
        let rim: Vec<Point> = (0..n)
            .map(|k| {
                let t =
                    (k as f64 + (next(61) - 30) as f64 / 100.0) * std::f64::consts::TAU / n as f64;
                let r = f64::from(1u32 << 30);
                Point {
                    x: (r * t.cos()).round() as i64,
                    y: (r * t.sin()).round() as i64,
                }
            })
            .collect();
        let (mut points, mut ring_offsets, mut moved) = (Vec::new(), vec![0i64], Vec::new());
        for k in (0..n).step_by(2) {
            let first = points.len();
            points.extend([Point { x: 0, y: 0 }, rim[k], rim[(k + 1) % n]]);
            ring_offsets.push(points.len() as i64);
            if k < 16 {
                moved.extend([first + 1, first + 2]);
            }
        }
        let rings = Rings {
            ring_offsets: &ring_offsets,
        };
        let kept = near_pairs(&rings, &points, &moved).expect("within the budget");
        // Every pair of an edge at a moved vertex and an edge whose box meets its box
        // grown by a unit: what the box test alone would keep.
        let edges = |i: usize| [rings.prev(i), i];
        let mut starts: Vec<usize> = moved.iter().flat_map(|&i| edges(i)).collect();
        starts.sort_unstable();
        starts.dedup();
        let grid_box = |s: usize| GridBox::of(points[s], points[rings.next(s)]);
        let boxes_meeting = starts
            .iter()
            .map(|&s| {
                let near = grid_box(s).grown(1);
                (0..points.len())
                    .filter(|&f| f != s && near.meets(&grid_box(f)))
                    .count()
            })
            .sum::<usize>();
        assert!(kept.len() <= starts.len(), "{} pairs kept", kept.len());
        assert!(
            boxes_meeting > 100 * starts.len(),
            "{boxes_meeting} box pairs for {} moved edges",
            starts.len()
        );
    }

    #[test]
    fn a_vertex_restored_within_its_cell_changes_nothing() {
        // A triangle on a grid of unit 1 whose third vertex comes back a quarter unit off.
        let points = [
            Point { x: 0, y: 0 },
            Point { x: 8, y: 0 },
            Point { x: 4, y: 6 },
        ];
        let image = [[0.0, 0.0], [8.0, 0.0], [4.0, 6.0]];
        let back = reverted_points(&[0, 3], &points, &image, &[2], &[[4.25, 5.75]]);
        assert_eq!(back, Verdict::Back(vec![]));
    }

    #[test]
    fn a_vertex_restored_across_an_edge_goes_back_alone() {
        // A square with a triangular hole whose vertex (2, 0) touches the shell's
        // bottom edge on the grid and comes back a quarter unit below it; the hole's
        // other restored vertex stays restored.
        let points = [
            Point { x: 0, y: 0 },
            Point { x: 8, y: 0 },
            Point { x: 8, y: 8 },
            Point { x: 0, y: 8 },
            Point { x: 2, y: 0 },
            Point { x: 3, y: 4 },
            Point { x: 5, y: 3 },
        ];
        let image: Vec<[f64; 2]> = points.iter().map(|p| [p.x as f64, p.y as f64]).collect();
        let originals = [[2.0, -0.25], [3.25, 4.0]];
        let back = reverted_points(&[0, 4, 7], &points, &image, &[4, 5], &originals);
        assert_eq!(back, Verdict::Back(vec![Point { x: 2, y: 0 }]));
    }
}
