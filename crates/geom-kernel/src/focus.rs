//! Focus: cut the operands down to the region where the answer can be, before the grid
//! is fitted, so that small features beside huge coordinates keep their precision.
//!
//! One grid spans everything it is fitted to (its unit is `2^-60` of the largest
//! coordinate, see [`crate::grid`]): a unit square beside a vertex at `1e300` collapses
//! to a point. An intersection lies inside `C = box(A) ∩ box(B)`, so only the operands
//! inside a box `D` around `C` matter. Each ring is clipped to `D` (Sutherland–Hodgman,
//! one half-plane at a time), the grid is fitted to what remains, and the answer is
//! computed there.
//!
//! Why the answer inside `C` is the operands' own:
//! - Clipping a closed ring to a half-plane keeps the winding number of every point
//!   inside it (the excursion it replaces, closed by the cut, lies in the other
//!   half-plane, whose complement it cannot wind around), so four half-planes keep it
//!   inside `D`, under any fill rule and for polygon structure alike (a cut ring may
//!   run back along `D`'s edge over itself; the pipeline resolves such rings).
//! - A cut vertex is computed in `f64` from the edge's endpoint inside the half-plane,
//!   so it is off the true edge by about an ulp of `D`'s coordinates. `D` is `C` grown
//!   by `2^7` per axis: inside `C` the edge from that vertex to a vertex in `C` deviates
//!   by that error times `|C| / |D|` (similar triangles), about an ulp of `C`'s own
//!   coordinates. An edge with both ends far beyond `D` is placed as well as its far
//!   ends' own ulps allow, no better (the deviation is then an ulp of those ends).
//! - The answer never reaches `D`'s edges (it lies in `C`), so no cut vertex is output.
//!
//! Every operation (and `union_all`) also splits the operands' polygons into [`groups`]
//! whose boxes are apart: the answer of each group lies in its box, so each is computed
//! on the grid fitted to it and the answers are put together; a polygon whose box meets
//! nothing else passes through on its own grid, or goes, as the operation keeps it.

use crate::grid::Grid;
use crate::layout::RingsView;

/// `log2` of how much larger than `C` the clip box `D` is along each axis.
const GROWTH_BITS: i32 = 7;

/// An axis-aligned box in `f64`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Bounds {
    /// The box of every coordinate of `view`, or `None` when it has none or any is not
    /// finite (the ordinary path then reports it).
    pub fn of(view: &RingsView<'_>) -> Option<Bounds> {
        Bounds::of_points(view.coords)
    }

    /// The box of `points`, or `None` when there are none or any is not finite.
    fn of_points(points: &[[f64; 2]]) -> Option<Bounds> {
        let mut b = Bounds {
            x0: f64::INFINITY,
            y0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y1: f64::NEG_INFINITY,
        };
        // `min`/`max` pass over NaN: finiteness is noted apart, without a branch.
        let mut finite = true;
        for &[x, y] in points {
            finite &= x.is_finite() & y.is_finite();
            b.x0 = b.x0.min(x);
            b.y0 = b.y0.min(y);
            b.x1 = b.x1.max(x);
            b.y1 = b.y1.max(y);
        }
        (finite && b.x0 <= b.x1).then_some(b)
    }

    /// The common part of two boxes, `None` when it has no area.
    pub(crate) fn meet(&self, other: &Bounds) -> Option<Bounds> {
        let b = Bounds {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        };
        (b.x0 < b.x1 && b.y0 < b.y1).then_some(b)
    }

    /// The box with the same centre, each half-side `2^GROWTH_BITS` times as long.
    pub(crate) fn grown(&self) -> Bounds {
        let scale = f64::from(1 << GROWTH_BITS);
        let (cx, cy) = (self.x0 / 2.0 + self.x1 / 2.0, self.y0 / 2.0 + self.y1 / 2.0);
        let (hx, hy) = (
            (self.x1 - self.x0) / 2.0 * scale,
            (self.y1 - self.y0) / 2.0 * scale,
        );
        Bounds {
            x0: cx - hx,
            y0: cy - hy,
            x1: cx + hx,
            y1: cy + hy,
        }
    }

    pub(crate) fn union(&self, other: &Bounds) -> Bounds {
        Bounds {
            x0: self.x0.min(other.x0),
            y0: self.y0.min(other.y0),
            x1: self.x1.max(other.x1),
            y1: self.y1.max(other.y1),
        }
    }

    /// The grid fitted to this box's largest coordinates.
    pub(crate) fn grid(&self) -> Grid {
        Grid::fitted(
            self.x0.abs().max(self.x1.abs()),
            self.y0.abs().max(self.y1.abs()),
        )
    }
}

/// Where an intersection of `a` and `b` is worth computing on a grid of its own: the box
/// `D` around `box(a) ∩ box(b)`, when the grid fitted to `D` is finer than the one
/// fitted to both operands by more than `2^7` (see [`pays`]; otherwise `None`, and
/// nothing changes). Boxes that do not
/// overlap give `None` too: the ordinary path finds the empty answer and still reports
/// what is wrong with the input.
pub(crate) fn intersection_focus(ba: &Bounds, bb: &Bounds) -> Option<Bounds> {
    let d = ba.meet(bb)?.grown();
    let whole = ba.union(bb).grid();
    pays(&d.grid(), &whole).then_some(d)
}

/// Whether computing on `part` instead of `whole` keeps bits that `whole` loses: the
/// fitted grid converts every coordinate within `2^-7` of its largest exactly (see
/// [`crate::grid`]), so a part's grid must be finer by more than that to matter.
pub(crate) fn pays(part: &Grid, whole: &Grid) -> bool {
    let (p, w) = (part.units(), whole.units());
    let scale = f64::from(1 << GROWTH_BITS);
    p.0 * scale < w.0 || p.1 * scale < w.1
}

/// Rings of the flat layout, owned (see [`RingsView`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct OwnedRings {
    pub coords: Vec<[f64; 2]>,
    pub ring_offsets: Vec<i64>,
    pub polygon_offsets: Vec<i64>,
}

impl OwnedRings {
    pub fn view(&self) -> RingsView<'_> {
        RingsView {
            coords: &self.coords,
            ring_offsets: &self.ring_offsets,
            polygon_offsets: &self.polygon_offsets,
        }
    }
}

/// Every ring of `view` clipped to `d`, in the same polygons and rings (a ring wholly
/// outside comes out empty, so every location still names the input's ring).
pub(crate) fn clip_to(view: &RingsView<'_>, d: &Bounds) -> OwnedRings {
    let mut out = OwnedRings {
        coords: Vec::with_capacity(view.coords.len()),
        ring_offsets: vec![0],
        polygon_offsets: view.polygon_offsets.to_vec(),
    };
    let (mut ring, mut scratch) = (Vec::new(), Vec::new());
    for w in view.ring_offsets.windows(2) {
        clip_ring(
            &view.coords[w[0] as usize..w[1] as usize],
            d,
            &mut ring,
            &mut scratch,
        );
        out.coords.extend_from_slice(&ring);
        out.ring_offsets.push(out.coords.len() as i64);
    }
    out
}

/// One ring clipped to `d` (Sutherland–Hodgman, the four half-planes in turn), into
/// `ring`; `scratch` is working space.
pub(crate) fn clip_ring(
    input: &[[f64; 2]],
    d: &Bounds,
    ring: &mut Vec<[f64; 2]>,
    scratch: &mut Vec<[f64; 2]>,
) {
    ring.clear();
    ring.extend_from_slice(input);
    for side in [Side::Left, Side::Right, Side::Bottom, Side::Top] {
        clip_half_plane(ring, side, d, scratch);
        std::mem::swap(ring, scratch);
    }
}

/// One of the four half-planes whose common part is a box.
#[derive(Debug, Clone, Copy)]
enum Side {
    Left,
    Right,
    Bottom,
    Top,
}

/// Sutherland–Hodgman against one half-plane of `d`: the ring's vertices inside, and
/// where an edge crosses the half-plane's line, the crossing.
fn clip_half_plane(ring: &[[f64; 2]], side: Side, d: &Bounds, out: &mut Vec<[f64; 2]>) {
    out.clear();
    // (coordinate across the line, along it) and the line's position; x for Left/Right.
    let (axis, limit, keep_greater) = match side {
        Side::Left => (0, d.x0, true),
        Side::Right => (0, d.x1, false),
        Side::Bottom => (1, d.y0, true),
        Side::Top => (1, d.y1, false),
    };
    let inside = |p: &[f64; 2]| {
        if keep_greater {
            p[axis] >= limit
        } else {
            p[axis] <= limit
        }
    };
    let Some(&last) = ring.last() else {
        return;
    };
    let mut prev = last;
    for &p in ring {
        match (inside(&prev), inside(&p)) {
            (true, true) => out.push(p),
            (true, false) => out.push(crossing(prev, p, axis, limit)),
            (false, true) => {
                out.push(crossing(p, prev, axis, limit));
                out.push(p);
            }
            (false, false) => {}
        }
        prev = p;
    }
}

/// Where the edge from `inner` (inside the half-plane) to `outer` meets the line
/// `coordinate[axis] = limit`, computed from `inner` so that the error scales with the
/// distance from it, and kept between the endpoints.
fn crossing(inner: [f64; 2], outer: [f64; 2], axis: usize, limit: f64) -> [f64; 2] {
    let other = 1 - axis;
    let t = (limit - inner[axis]) / (outer[axis] - inner[axis]);
    let v = inner[other] + t * (outer[other] - inner[other]);
    let (lo, hi) = if inner[other] <= outer[other] {
        (inner[other], outer[other])
    } else {
        (outer[other], inner[other])
    };
    let mut p = [0.0; 2];
    p[axis] = limit;
    p[other] = v.clamp(lo, hi);
    p
}

/// What one pass over the operands' coordinates tells: the box of every polygon that has
/// any, and from them each operand's box and the grid fitted to everything (the grid of
/// `grid_for`: the largest magnitudes per axis are those of the boxes' sides).
#[derive(Debug, Clone)]
pub(crate) struct Extent {
    /// Every non-empty polygon of every operand, with its box, in operand order.
    pub parts: Vec<Part>,
    /// Each operand's box (`None`: it has no coordinates).
    pub operands: Vec<Option<Bounds>>,
}

impl Extent {
    /// The boxes of `operands`' polygons, or `None` when a coordinate is not finite or
    /// an offset points outside its buffer (the ordinary path then reports it).
    pub fn of(operands: &[RingsView<'_>]) -> Option<Extent> {
        let mut parts = Vec::new();
        let mut boxes = vec![None; operands.len()];
        for (k, view) in operands.iter().enumerate() {
            for p in 0..view.polygon_offsets.len().saturating_sub(1) {
                let (r0, r1) = (
                    view.polygon_offsets[p] as usize,
                    view.polygon_offsets[p + 1] as usize,
                );
                let (s, e) = (
                    *view.ring_offsets.get(r0)? as usize,
                    *view.ring_offsets.get(r1)? as usize,
                );
                // Empty polygons take no part.
                if s < e {
                    let bounds = Bounds::of_points(view.coords.get(s..e)?)?;
                    boxes[k] = Some(match boxes[k] {
                        Some(b) => bounds.union(&b),
                        None => bounds,
                    });
                    parts.push(Part {
                        operand: k,
                        polygon: p,
                        bounds,
                    });
                }
            }
        }
        Some(Extent {
            parts,
            operands: boxes,
        })
    }

    /// The box of everything, `None` when there is nothing.
    pub fn whole(&self) -> Option<Bounds> {
        self.operands
            .iter()
            .flatten()
            .copied()
            .reduce(|a, b| a.union(&b))
    }

    /// The grid fitted to everything (to `(0, 0)` when there is nothing).
    pub fn grid(&self) -> Grid {
        self.whole()
            .map_or_else(|| Grid::fitted(0.0, 0.0), |b| b.grid())
    }

    /// The polygons split into groups whose boxes are apart: groups are split where the
    /// boxes' projections on an axis leave a gap, recursively on both axes ([`apart`]).
    ///
    /// `None` unless it pays: at least two groups, and one of them on a grid finer than
    /// the grid fitted to everything by more than `2^7` (a small part far from a huge
    /// one; see [`pays`]). Otherwise nothing changes.
    pub fn groups(&self) -> Option<Vec<Group>> {
        let done = apart(self.parts.clone());
        if done.len() < 2 {
            return None;
        }
        let whole = self.grid();
        let finer = done.iter().any(|g| pays(&box_of(g).grid(), &whole));
        finer.then(|| {
            done.into_iter()
                .map(|parts| {
                    let mut g = Group {
                        polygons: vec![Vec::new(); self.operands.len()],
                    };
                    for p in parts {
                        g.polygons[p.operand].push(p.polygon);
                    }
                    g.polygons.iter_mut().for_each(|v| v.sort_unstable());
                    g
                })
                .collect()
        })
    }
}

/// The box of every part in `group` (a zero box when it is empty).
pub(crate) fn box_of(group: &[Part]) -> Bounds {
    group
        .iter()
        .map(|p| p.bounds)
        .reduce(|a, b| a.union(&b))
        .unwrap_or(Bounds {
            x0: 0.0,
            y0: 0.0,
            x1: 0.0,
            y1: 0.0,
        })
}

/// `parts` split where their boxes' projections on x or y leave a gap, recursively on
/// both axes: boxes of two groups never meet (a group may hold boxes that do not meet
/// either: a coarsening of the connected parts is all a split needs).
pub(crate) fn apart(parts: Vec<Part>) -> Vec<Vec<Part>> {
    let mut done = Vec::new();
    let mut todo = vec![(parts, 0usize)];
    while let Some((mut group, axis)) = todo.pop() {
        let lo = |b: &Bounds| if axis == 0 { b.x0 } else { b.y0 };
        let hi = |b: &Bounds| if axis == 0 { b.x1 } else { b.y1 };
        group.sort_unstable_by(|p, q| lo(&p.bounds).total_cmp(&lo(&q.bounds)));
        let mut pieces: Vec<Vec<Part>> = Vec::new();
        let mut reach = f64::NEG_INFINITY;
        for part in group {
            if lo(&part.bounds) > reach || pieces.is_empty() {
                pieces.push(Vec::new());
            }
            reach = reach.max(hi(&part.bounds));
            if let Some(last) = pieces.last_mut() {
                last.push(part);
            }
        }
        let split = pieces.len() > 1;
        for piece in pieces {
            match (split, axis) {
                // Split on this axis: each piece may split again on the other.
                (true, _) => todo.push((piece, 1 - axis)),
                // No gap on x: try y once; no gap on y either (after a split on x, or
                // at the start): the group stays whole.
                (false, 0) => todo.push((piece, 1)),
                (false, _) => done.push(piece),
            }
        }
    }
    done
}

/// One polygon of one operand and its box.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Part {
    pub operand: usize,
    pub polygon: usize,
    pub bounds: Bounds,
}

/// Polygons of each operand (indices, increasing) whose boxes meet no other group's.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Group {
    /// `polygons[k]`: the polygons of operand `k` in this group.
    pub polygons: Vec<Vec<usize>>,
}

impl Group {
    /// Each operand's polygons of this group, as rings of their own.
    pub fn select(&self, operands: &[crate::Operand<'_>]) -> Vec<OwnedRings> {
        operands
            .iter()
            .zip(&self.polygons)
            .map(|(o, polygons)| select(&o.rings, polygons))
            .collect()
    }

    /// Where `here`, a location in the rings [`Group::select`] gives, is in the operands.
    pub fn locate(&self, here: crate::Location) -> crate::Location {
        crate::Location {
            polygon: here.polygon.map(|p| self.polygons[here.operand][p]),
            ..here
        }
    }
}

/// The polygons `polygons` of `view` (in that order) as rings of their own.
pub(crate) fn select(view: &RingsView<'_>, polygons: &[usize]) -> OwnedRings {
    let mut out = OwnedRings {
        coords: Vec::new(),
        ring_offsets: vec![0],
        polygon_offsets: vec![0],
    };
    for &p in polygons {
        let (r0, r1) = (
            view.polygon_offsets[p] as usize,
            view.polygon_offsets[p + 1] as usize,
        );
        for r in r0..r1 {
            let (s, e) = (
                view.ring_offsets[r] as usize,
                view.ring_offsets[r + 1] as usize,
            );
            out.coords.extend_from_slice(&view.coords[s..e]);
            out.ring_offsets.push(out.coords.len() as i64);
        }
        out.polygon_offsets.push(out.ring_offsets.len() as i64 - 1);
    }
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// One polygon of the rings `rings` index into `coords`.
    pub(crate) fn view<'a>(coords: &'a [[f64; 2]], rings: &'a [i64]) -> RingsView<'a> {
        RingsView {
            coords,
            ring_offsets: rings,
            polygon_offsets: &[0, 1],
        }
    }

    fn focus_of(a: &RingsView<'_>, b: &RingsView<'_>) -> Option<Bounds> {
        intersection_focus(&Bounds::of(a)?, &Bounds::of(b)?)
    }

    fn groups(operands: &[RingsView<'_>]) -> Option<Vec<Group>> {
        Extent::of(operands)?.groups()
    }

    #[test]
    fn a_huge_triangle_is_cut_to_the_box_around_a_unit_square() {
        let triangle = [[0.0, 0.0], [1e300, 0.0], [0.0, 1e300]];
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let (a, b) = (view(&triangle, &[0, 3]), view(&square, &[0, 4]));
        let d = focus_of(&a, &b).unwrap();
        assert_eq!(
            d,
            Bounds {
                x0: -63.5,
                y0: -63.5,
                x1: 64.5,
                y1: 64.5
            }
        );
        let cut = clip_to(&a, &d);
        // The hypotenuse is far beyond D: the cut triangle is D's first quadrant.
        assert_eq!(
            cut.coords,
            vec![[0.0, 64.5], [0.0, 0.0], [64.5, 0.0], [64.5, 64.5]]
        );
    }

    #[test]
    fn the_extent_fits_the_grid_everything_is_converted_on() {
        let coords = squares(1e300);
        let a = two_squares(&coords);
        let b = [[-3.0, 0.5], [-1e10, -7.0], [2.0, 1e12]];
        let views = [a, view(&b, &[0, 3])];
        let extent = Extent::of(&views).unwrap();
        let operands = views.map(crate::Operand::new);
        let grid = crate::grid_for(&operands, &crate::Options::default()).unwrap();
        assert_eq!(extent.grid().units(), grid.units());
        assert_eq!(extent.parts.len(), 3);
        assert_eq!(
            extent.operands[1],
            Some(Bounds {
                x0: -1e10,
                y0: -7.0,
                x1: 2.0,
                y1: 1e12
            })
        );
    }

    #[test]
    fn no_focus_when_it_would_not_change_the_grid() {
        let big = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
        let small = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]];
        let (a, b) = (view(&big, &[0, 4]), view(&small, &[0, 3]));
        assert_eq!(focus_of(&a, &b), None);
        let apart = [[10.0, 10.0], [11.0, 10.0], [11.0, 11.0]];
        assert_eq!(focus_of(&a, &view(&apart, &[0, 3])), None);
    }

    #[test]
    fn a_ring_outside_the_box_comes_out_empty() {
        let ring = [[100.0, 0.0], [101.0, 0.0], [101.0, 1.0]];
        let d = Bounds {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        };
        let cut = clip_to(&view(&ring, &[0, 3]), &d);
        assert_eq!(cut.ring_offsets, vec![0, 0]);
    }

    /// Two polygons in one operand: a unit square at the origin and a square at `far`
    /// (the coordinates of [`squares`]).
    fn two_squares(coords: &[[f64; 2]; 8]) -> RingsView<'_> {
        RingsView {
            coords,
            ring_offsets: &[0, 4, 8],
            polygon_offsets: &[0, 1, 2],
        }
    }

    fn squares(far: f64) -> [[f64; 2]; 8] {
        [
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [far, far],
            [2.0 * far, far],
            [2.0 * far, 2.0 * far],
            [far, 2.0 * far],
        ]
    }

    #[test]
    fn a_square_far_from_a_small_one_is_a_group_of_its_own() {
        let coords = squares(1e300);
        let a = two_squares(&coords);
        let triangle = [[0.5, 0.5], [3.0, 0.5], [0.5, 3.0]];
        let b = view(&triangle, &[0, 3]);
        let mut found = groups(&[a, b]).unwrap();
        found.sort_by_key(|g| g.polygons[0].clone());
        let want = [vec![vec![0], vec![0]], vec![vec![1], vec![]]];
        assert_eq!(
            found.iter().map(|g| &g.polygons).collect::<Vec<_>>(),
            want.iter().collect::<Vec<_>>()
        );
        let picked = select(&a, &found[1].polygons[0]);
        assert_eq!(picked.coords, coords[4..].to_vec());
        assert_eq!(
            (picked.ring_offsets, picked.polygon_offsets),
            (vec![0, 4], vec![0, 1])
        );
    }

    #[test]
    fn no_groups_when_the_grid_would_not_change_or_nothing_is_apart() {
        // Apart, but the far square at 100 leaves the unit square's grid within 2^7.
        let near = squares(100.0);
        let a = two_squares(&near);
        assert_eq!(groups(&[a]), None);
        // Far, but a huge triangle's box holds both squares: one group.
        let far = squares(1e300);
        let a = two_squares(&far);
        let huge = [[-1.0, -1.0], [1e301, -1.0], [-1.0, 1e301]];
        assert_eq!(groups(&[a, view(&huge, &[0, 3])]), None);
        // A non-finite coordinate is left to the ordinary path, which reports it.
        let nan = [[f64::NAN, 0.0], [1.0, 0.0], [1.0, 1.0]];
        assert_eq!(groups(&[a, view(&nan, &[0, 3])]), None);
    }
}
