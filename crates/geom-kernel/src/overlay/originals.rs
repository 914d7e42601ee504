//! Input vertices given back as the caller sent them.
//!
//! The fitted grid converts a coordinate exactly when it is a multiple of the axis unit
//! (every coordinate within `2^-7` of its axis maximum is, see [`crate::grid`]); a finer
//! one (0.123456789 beside 180, 0.1 beside 1e6) is rounded to the nearest grid point,
//! and the answer would give it back moved by up to half a unit although no crossing
//! touched it. So, when some input coordinate was rounded, the grid points of the input
//! vertices remember their original `f64` point, and the answer's vertices at those grid
//! points get it back (all of a grid point's occurrences alike, so rings that touch
//! there still touch).
//!
//! The restored answer is a different set of `f64` points than the grid answer, whose
//! validity the kernel guarantees: a restored vertex may land on the other side of an
//! edge it was a fraction of a unit from. Each restored vertex moved by at most half a
//! unit per axis, so only the edges incident to one can change any relation, and only
//! with edges within a unit of them: [`super::nearby`] checks exactly those pairs and
//! sends the vertices of a pair whose relation changed back to their grid values. Where
//! those pairs are too many to find cheaply (long restored edges among many: the spikes
//! of a star) the exact validator judges the whole restored answer instead, and the grid
//! answer comes back if it fails. Where most vertices were restored (smooth inputs,
//! every coordinate off the grid) and the answer's edges keep clear of each other by
//! more than a rounding, [`super::clearance`] shows on the grid alone that no relation
//! can change, and nothing else is checked.
//!
//! Grid conversion notes the rounded vertices as it snaps each coordinate ([`Rounding`]),
//! in input order; an answer's run of untouched input vertices is that order again (or
//! its reverse), so each vertex finds its original beside the last one's, and only the
//! others are looked up (in the rounded vertices sorted by grid point, a stable sort
//! whose natural runs are the rings' monotone stretches). Where every coordinate is
//! exact on the grid (the usual case) nothing is kept and nothing is checked.

use super::clearance::clear;
use super::nearby::{reverted_points, Verdict};
use super::operand::NoteSnaps;
use super::output::to_valid_multipolygon;
use super::unfold::unfold_spikes;
use crate::assemble::GridPolygons;
use crate::error::Result;
use crate::grid::{Grid, Point, Snapped};
use crate::layout::{MultiPolygon, RingsView};
use crate::pool::threads_for;
use crate::validate::exact::Scale;
use crate::validate::{validate_with, ValidateOptions};
use crate::Operand;

/// The exact input vertices near an axis that [`Rounding`] keeps the grid points of;
/// with more, the coordinates are read again where some were rounded too.
const FEW_EXACT: usize = 4096;

/// Grid coordinates of at most this magnitude are *small*: only they can have been
/// rounded. A coordinate of `2^53` units or more has an ulp of at least a unit (the
/// unit is a power of two), so it is a multiple of the unit, a grid value.
const SMALL: u64 = 1 << 53;

/// Whether `p` has a small coordinate (see [`SMALL`]): a rounded vertex has one, and an
/// exact vertex at its grid point shares it.
#[inline]
fn near_an_axis(p: Point) -> bool {
    // `|v| <= SMALL` as one comparison: `v + SMALL` in `0..=2 SMALL`.
    let small = |v: i64| (v.wrapping_add(SMALL as i64) as u64) <= 2 * SMALL;
    small(p.x) | small(p.y)
}

/// A box of grid points, closed.
#[derive(Debug, Clone, Copy)]
struct PointBox {
    min: Point,
    max: Point,
}

impl PointBox {
    fn holds(&self, p: Point) -> bool {
        self.min.x <= p.x && p.x <= self.max.x && self.min.y <= p.y && p.y <= self.max.y
    }

    /// The box of `points`, if any.
    fn around(mut points: impl Iterator<Item = Point>) -> Option<PointBox> {
        let first = points.next()?;
        Some(points.fold(
            PointBox {
                min: first,
                max: first,
            },
            |b, p| PointBox {
                min: Point {
                    x: b.min.x.min(p.x),
                    y: b.min.y.min(p.y),
                },
                max: Point {
                    x: b.max.x.max(p.x),
                    y: b.max.y.max(p.y),
                },
            },
        ))
    }
}

/// An input vertex the grid rounded: its grid point and its original point (`NaN` in x
/// once the grid point is known to have no single original).
#[derive(Debug, Clone, Copy)]
struct Original {
    point: Point,
    xy: [f64; 2],
}

impl Original {
    fn kept(&self) -> bool {
        !self.xy[0].is_nan()
    }
}

/// What grid conversion notes as it snaps an operand's coordinates: the vertices it
/// rounded, in input order, and the grid points of the exact ones near an axis (only
/// those can share a grid point with a rounded one, see [`near_an_axis`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct Rounding {
    /// How many coordinates the operand has: the room the first rounded one reserves
    /// (where one is, most often are; growing by doubling would copy them again).
    coordinates: usize,
    rounded: Vec<Original>,
    exact: Vec<Point>,
    /// More exact vertices near an axis than [`FEW_EXACT`] were seen.
    many_exact: bool,
    /// A rounded vertex was taken off its nearest grid point to unfold a spike
    /// ([`super::unfold`]): it may come back from up to a unit away.
    unfolded: bool,
}

impl Rounding {
    /// What grid conversion notes about an operand of `coordinates` coordinates.
    pub(crate) fn for_coordinates(coordinates: usize) -> Rounding {
        Rounding {
            coordinates,
            ..Rounding::default()
        }
    }
}

impl NoteSnaps for Rounding {
    /// A coordinate with nothing rounded off (`rounded == 0`, the usual case) is an exact
    /// vertex; the others are rounded unless they come back bit for bit anyway (as
    /// [`Grid::keeps`] says; `-0.0` does not: it comes back as `+0.0`).
    #[inline]
    fn note(&mut self, x: f64, y: f64, snapped: Snapped, grid: &Grid) {
        // One test for the usual vertex, exact and off both axes.
        if snapped.rounded == 0 && !near_an_axis(snapped.point) {
            return;
        }
        if snapped.rounded != 0 {
            if snapped.on_grid && !grid.keeps(snapped.point, x, y) {
                if self.rounded.capacity() == 0 {
                    self.rounded.reserve_exact(self.coordinates);
                }
                self.rounded.push(Original {
                    point: snapped.point,
                    xy: [x, y],
                });
            }
        } else if self.exact.len() < FEW_EXACT {
            self.exact.push(snapped.point);
        } else {
            self.many_exact = true;
        }
    }

    fn noted(&self) -> usize {
        self.rounded.len()
    }

    /// Unfolds the ring's folded spikes when any of its vertices was rounded, and notes
    /// the unfolded vertices at their new grid points (every occurrence of the vertex in
    /// the ring, its closing point too).
    fn ring(&mut self, coords: &[[f64; 2]], pts: &mut [Point], grid: &Grid, from: usize) {
        if self.rounded.len() == from {
            return;
        }
        let bits = |xy: [f64; 2]| (xy[0].to_bits(), xy[1].to_bits());
        for moved in unfold_spikes(coords, pts, grid) {
            let (xy, now) = (coords[moved.vertex], pts[moved.vertex]);
            for o in &mut self.rounded[from..] {
                if o.point == moved.was && bits(o.xy) == bits(xy) {
                    o.point = now;
                }
            }
            self.unfolded = true;
        }
    }
}

/// The original `f64` points of the input vertices the grid rounded.
#[derive(Debug, Default)]
pub(crate) struct Originals {
    /// The rounded input vertices in input order (operand by operand), so that an
    /// answer's run of untouched input vertices finds each next one beside the last.
    in_order: Vec<Original>,
    /// `(point, index in in_order)`, sorted by point: the lookup for the rest.
    by_point: Vec<(Point, u32)>,
    /// The box of the rounded vertices' grid points.
    around: Option<PointBox>,
    /// Some vertex comes back from up to a unit away ([`Rounding::unfolded`]): only the
    /// whole-answer validator can judge the restored answer.
    unfolded: bool,
}

/// Input vertices per chunk of the exact-vertex lookup, the unit of its parallel loop.
const EXACT_CHUNK: usize = 1 << 14;

impl Originals {
    /// What the answer of `operands` on `grid` must give back, from what grid conversion
    /// noted about them (`roundings`, one per operand). Call after the operands converted
    /// without error, on a fitted (power-of-two) grid: a caller's `grid_size` snaps the
    /// answer to that grid by request.
    ///
    /// A grid point with no single original keeps its grid value: two different input
    /// points rounded onto it, or one did and an exact input vertex is there.
    pub(crate) fn of(roundings: Vec<Rounding>, operands: &[Operand<'_>], grid: &Grid) -> Originals {
        let many_exact = roundings.iter().any(|r| r.many_exact);
        let unfolded = roundings.iter().any(|r| r.unfolded);
        let mut exact = Vec::new();
        let mut in_order = Vec::new();
        for r in roundings {
            exact.extend(r.exact);
            if in_order.is_empty() {
                in_order = r.rounded;
            } else {
                in_order.extend(r.rounded);
            }
        }
        if in_order.is_empty() {
            return Originals::default();
        }
        let mut by_point: Vec<(Point, u32)> = in_order
            .iter()
            .enumerate()
            .map(|(i, o)| (o.point, i as u32))
            .collect();
        // A stable sort merges natural runs: a ring's vertices come in long runs monotone
        // in the sweep order, so this is a few merges rather than a full sort.
        crate::pool::sort_by_key(&mut by_point, |&(p, _)| p);
        let mut originals = Originals {
            around: PointBox::around(by_point.iter().map(|&(p, _)| p)),
            in_order,
            by_point,
            unfolded,
        };
        let mut from = 0;
        while from < originals.by_point.len() {
            let p = originals.by_point[from].0;
            let to = from + originals.by_point[from..].partition_point(|&(q, _)| q == p);
            let first = originals.in_order[originals.by_point[from].1 as usize].xy;
            let bits = |xy: [f64; 2]| (xy[0].to_bits(), xy[1].to_bits());
            let single = originals.by_point[from..to]
                .iter()
                .all(|&(_, i)| bits(originals.in_order[i as usize].xy) == bits(first));
            if !single {
                originals.drop_point(from, to);
            }
            from = to;
        }
        // An exact input vertex at a rounded one's grid point makes it ambiguous: the
        // grid value is that vertex's own.
        let Some(around) = originals.around else {
            return originals;
        };
        let by_point = &originals.by_point;
        let held = |p: Point| {
            if !around.holds(p) {
                return None;
            }
            let from = by_point.partition_point(|&(q, _)| q < p);
            let to = from + by_point[from..].partition_point(|&(q, _)| q == p);
            (to > from).then_some((from, to))
        };
        let dropped: Vec<(usize, usize)> = if many_exact {
            // The lookups are independent (dropping only marks), so chunks of the input
            // are looked up over the call's threads and their points dropped after.
            let chunks: Vec<&[[f64; 2]]> = operands
                .iter()
                .flat_map(|o| o.rings.coords.chunks(EXACT_CHUNK))
                .collect();
            let vertices = operands.iter().map(|o| o.rings.coords.len()).sum();
            let found = crate::pool::map_indexed(chunks.len(), threads_for(vertices), |c| {
                // A quotient that underflowed to zero reads as exact here: its point then
                // keeps its grid value, as it would without this step.
                let exact_points = chunks[c].iter().map(|&[x, y]| grid.snap_noting(x, y));
                exact_points
                    .filter(|snapped| snapped.rounded == 0)
                    .filter_map(|snapped| held(snapped.point))
                    .collect::<Vec<_>>()
            });
            found.into_iter().flatten().collect()
        } else {
            exact.into_iter().filter_map(held).collect()
        };
        for (from, to) in dropped {
            originals.drop_point(from, to);
        }
        originals
    }

    /// Marks the vertices `by_point[from..to]` as without a single original.
    fn drop_point(&mut self, from: usize, to: usize) {
        for &(_, i) in &self.by_point[from..to] {
            self.in_order[i as usize].xy[0] = f64::NAN;
        }
    }

    /// The index in `in_order` of a rounded vertex at `p`: tried beside `near` first (the
    /// answer's last vertex was there), then looked up.
    #[inline]
    fn find(&self, p: Point, near: usize) -> Option<usize> {
        if !near_an_axis(p) {
            return None;
        }
        let at = |k: usize| self.in_order.get(k).is_some_and(|o| o.point == p);
        // `near` may be usize::MAX (no last vertex yet): the neighbours wrap.
        if at(near.wrapping_add(1)) {
            return Some(near.wrapping_add(1));
        }
        if at(near.wrapping_sub(1)) {
            return Some(near.wrapping_sub(1));
        }
        if at(near) {
            return Some(near);
        }
        if !self.around?.holds(p) {
            return None;
        }
        let k = self.by_point.partition_point(|&(q, _)| q < p);
        let &(q, i) = self.by_point.get(k)?;
        (q == p).then_some(i as usize)
    }

    /// The original point of the input vertex at `p`, if one is kept.
    #[cfg(test)]
    fn get(&self, p: Point) -> Option<[f64; 2]> {
        let o = self.in_order[self.find(p, usize::MAX)?];
        o.kept().then_some(o.xy)
    }

    /// The answer `polys` on `grid` in `f64`, with the input vertices' original points
    /// wherever that keeps every relation of the grid answer (see the module's text).
    pub(crate) fn restore(&self, polys: &GridPolygons, grid: &Grid) -> Result<MultiPolygon> {
        let mut image = to_valid_multipolygon(polys, grid)?;
        // On a grid that is not a power of two the image was re-noded: its points are
        // not the grid answer's, and there is nothing to restore.
        if self.in_order.is_empty() || !grid.is_exact(u64::MAX) {
            return Ok(image);
        }
        // Sized once: a flattened iterator does not know its length, and growing by
        // doubling re-copies every point (a few per cent of a smooth answer's call).
        let mut points: Vec<Point> = Vec::with_capacity(image.coords.len());
        for ring in polys.iter().flatten() {
            points.extend(ring.iter().copied());
        }
        if points.len() != image.coords.len() {
            return Ok(image);
        }
        let mut moved = Vec::new();
        let mut originals = Vec::new();
        // The smallest nonzero magnitude of an original (for the exact predicates' scale).
        let mut smallest = f64::INFINITY;
        let mut near = usize::MAX;
        for (i, &p) in points.iter().enumerate() {
            if let Some(k) = self.find(p, near) {
                near = k;
                let o = &self.in_order[k];
                if o.kept() {
                    moved.push(i);
                    originals.push(o.xy);
                    for v in o.xy.map(f64::abs) {
                        if v != 0.0 {
                            smallest = smallest.min(v);
                        }
                    }
                }
            }
        }
        if moved.is_empty() {
            return Ok(image);
        }
        // A vertex unfolded off its nearest grid point moved farther than the local check
        // and the clearance test assume ([`super::unfold`]).
        if self.unfolded {
            return Ok(restored_if_valid(image, &moved, &originals));
        }
        // Most vertices restored (most coordinates finer than the unit, as lon/lat data
        // beside 180): where the answer's edges keep clear of each other no sign of the
        // local check can change (see `super::clearance`), and with the points the check
        // would scale within the exact predicates' span it would send nothing back.
        let (ux, uy) = grid.units();
        let span = Scale::fit(smallest.min(ux).min(uy), ux.max(uy) * 2f64.powi(61));
        if 4 * moved.len() >= points.len() && span.is_some() && clear(&image.ring_offsets, &points)
        {
            for (&i, &xy) in moved.iter().zip(&originals) {
                image.coords[i] = xy;
            }
            return Ok(image);
        }
        match reverted_points(
            &image.ring_offsets,
            &points,
            &image.coords,
            &moved,
            &originals,
        ) {
            Verdict::Back(back) => {
                for (&i, &xy) in moved.iter().zip(&originals) {
                    if back.binary_search(&points[i]).is_err() {
                        image.coords[i] = xy;
                    }
                }
                Ok(image)
            }
            Verdict::AllBack => Ok(image),
            Verdict::Crowded => Ok(restored_if_valid(image, &moved, &originals)),
        }
    }
}

/// The answer with the vertices `moved` at `originals`, if the exact validator passes it
/// whole (in `O(n log n)`, whatever its edges), else `image`, the grid answer's image.
fn restored_if_valid(image: MultiPolygon, moved: &[usize], originals: &[[f64; 2]]) -> MultiPolygon {
    let mut restored = image.clone();
    for (&i, &xy) in moved.iter().zip(originals) {
        restored.coords[i] = xy;
    }
    let options = ValidateOptions {
        rfc7946: true,
        ..ValidateOptions::default()
    };
    let view = RingsView {
        coords: &restored.coords,
        ring_offsets: &restored.ring_offsets,
        polygon_offsets: &restored.polygon_offsets,
    };
    let valid = validate_with(&view, &options).is_ok_and(|r| r.problems.is_empty());
    if valid {
        restored
    } else {
        image
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{boolean, union_all, validate, BoolOp, Options};

    fn operand<'a>(coords: &'a [[f64; 2]], rings: &'a [i64], polygons: &'a [i64]) -> Operand<'a> {
        Operand::new(RingsView {
            coords,
            ring_offsets: rings,
            polygon_offsets: polygons,
        })
    }

    fn view(m: &MultiPolygon) -> RingsView<'_> {
        RingsView {
            coords: &m.coords,
            ring_offsets: &m.ring_offsets,
            polygon_offsets: &m.polygon_offsets,
        }
    }

    /// The originals kept for `ops` on `grid`, noted as grid conversion does.
    fn originals_of(ops: &[Operand<'_>], grid: &Grid) -> Originals {
        let roundings = ops
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let mut rounding = Rounding::for_coordinates(o.rings.coords.len());
                super::super::to_grid_noting(&o.rings, k, o.fill, grid, &mut rounding).unwrap();
                rounding
            })
            .collect();
        Originals::of(roundings, ops, grid)
    }

    /// How many grid points have an original kept.
    fn kept_points(originals: &Originals) -> usize {
        let mut points: Vec<Point> = originals
            .in_order
            .iter()
            .filter(|o| o.kept())
            .map(|o| o.point)
            .collect();
        points.sort_unstable();
        points.dedup();
        points.len()
    }

    const EMPTY: Operand<'static> = Operand {
        rings: RingsView {
            coords: &[],
            ring_offsets: &[0],
            polygon_offsets: &[0],
        },
        fill: None,
    };

    #[test]
    fn fine_coordinates_beside_large_ones_come_back_bit_for_bit() {
        // 0.123456789 and 0.3 are finer than the unit fitted to 180 (2^-52).
        let a = [[0.123456789, 0.3], [180.0, 0.1], [0.7, 89.9]];
        let b = [[-10.0, 0.0], [-5.0, 0.0], [-7.0, 0.987654321]];
        let out = boolean(
            BoolOp::Union,
            &operand(&a, &[0, 3], &[0, 1]),
            &operand(&b, &[0, 3], &[0, 1]),
            &Options::default(),
        )
        .unwrap();
        let mut got = out.polygons.coords.clone();
        let mut want = [a, b].concat();
        got.sort_by(|p, q| p.partial_cmp(q).unwrap());
        want.sort_by(|p, q| p.partial_cmp(q).unwrap());
        assert_eq!(got, want);
        let again = union_all(&[operand(&a, &[0, 3], &[0, 1])], &Options::default()).unwrap();
        assert_eq!(again.polygons.coords.len(), 3);
        assert!(again.polygons.coords.iter().all(|p| a.contains(p)));
    }

    #[test]
    fn a_caller_grid_snaps_and_an_exact_input_keeps_no_map() {
        let a = [[0.123456789, 0.3], [180.0, 0.1], [0.7, 89.9]];
        let snapped = Options {
            grid_size: Some(2f64.powi(-10)),
        };
        let out = boolean(
            BoolOp::Union,
            &operand(&a, &[0, 3], &[0, 1]),
            &EMPTY,
            &snapped,
        );
        assert!(!out.unwrap().polygons.coords.contains(&a[0]));
        let grid = Grid::fitted(180.0, 89.9);
        let ops = [operand(&a, &[0, 3], &[0, 1])];
        // 0.7 is a multiple of the x unit 2^-52; the other two points are not.
        assert_eq!(kept_points(&originals_of(&ops, &grid)), 2);
        let exact = [[0.5, 0.25], [180.0, 0.0], [1.0, 89.0]];
        let ops = [operand(&exact, &[0, 3], &[0, 1])];
        assert!(originals_of(&ops, &grid).in_order.is_empty());
    }

    /// A corner `p` near `(0.1, 0.05)` and a point `c` a few units from it, just left of
    /// the line from `p` to `(179, 89)` in `f64`, whose grid point on the grid fitted to
    /// 180 is right of the line between the grid points and clear of it by more than a
    /// cell (so the line is not cut at `c`: vertices are hot pixels): `p` and `c` each
    /// round by nearly half a unit on both axes, the line up and `c` down.
    pub(crate) fn across_the_line(grid: &Grid) -> ([f64; 2], [f64; 2]) {
        let scaled = |v: f64| (v * 2f64.powi(70)) as i128;
        let b = [179.0, 89.0];
        let gb = grid.to_grid(b[0], b[1]).unwrap();
        let step = |v: f64, k: i64| f64::from_bits((v.to_bits() as i64 + k) as u64);
        let cross = |o: [i128; 2], p: [i128; 2], q: [i128; 2]| {
            (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
        };
        for i in 0..16 {
            for j in 0..16 {
                let p = [step(0.1, i), step(0.05, j)];
                let gp = grid.to_grid(p[0], p[1]).unwrap();
                let at = |v: Point| [2 * i128::from(v.x), 2 * i128::from(v.y)];
                let (from, to) = (at(gp), at(gb));
                // c beyond p along the line, a few units on, by ulps: where the fractions
                // of c and p in units differ so that they round apart.
                let from_x = p[0] + 2.0 * 2f64.powi(-52);
                let slope = (b[1] - p[1]) / (b[0] - p[0]);
                for (k, l) in (0..640).flat_map(|k| (-3..=3).map(move |l| (k, l))) {
                    let x = step(from_x, k);
                    let y = step(p[1] + (x - p[0]) * slope, l);
                    let c = [x, y];
                    let left = cross(
                        [scaled(p[0]), scaled(p[1])],
                        [scaled(b[0]), scaled(b[1])],
                        [scaled(x), scaled(y)],
                    ) > 0;
                    let gc = at(grid.to_grid(x, y).unwrap());
                    let clear = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
                        .iter()
                        .all(|&(dx, dy)| cross(from, to, [gc[0] + dx, gc[1] + dy]) < 0);
                    if left && clear {
                        return (p, c);
                    }
                }
            }
        }
        panic!("no point rounds across the line");
    }

    #[test]
    fn originals_that_would_be_invalid_fall_back_to_the_grid_where_they_break() {
        let grid = Grid::fitted(180.0, 89.0);
        let (p, c) = across_the_line(&grid);
        // A hole whose vertex c pokes out of the shell by less than a unit in f64 and
        // lies inside it on the grid; a second polygon with fine coordinates beside.
        let coords = [
            p,
            [180.0, 0.0],
            [179.0, 89.0],
            c,
            [1.0, 0.4],
            [1.0, 0.1],
            [-10.1, 0.123456789],
            [-5.3, 0.2],
            [-7.7, 1.1],
        ];
        let a = operand(&coords, &[0, 3, 6, 9], &[0, 2, 3]);
        let out = boolean(BoolOp::Union, &a, &EMPTY, &Options::default()).unwrap();
        assert_eq!(validate(&view(&out.polygons), true).unwrap(), vec![]);
        let vertices = &out.polygons.coords;
        assert!(!vertices.contains(&c), "c keeps its grid value");
        assert!(vertices.contains(&grid.to_xy(grid.to_grid(c[0], c[1]).unwrap())));
        for p in &coords[4..] {
            assert!(
                vertices.contains(p),
                "{p:?}: the other vertices keep their originals"
            );
        }
        // The originals themselves are not a valid answer.
        let hole_out = RingsView {
            coords: &coords[..6],
            ring_offsets: &[0, 3, 6],
            polygon_offsets: &[0, 2],
        };
        assert!(!validate(&hole_out, false).unwrap().is_empty());
    }

    #[test]
    fn two_originals_on_one_grid_point_keep_the_grid_value() {
        let grid = Grid::fitted(180.0, 90.0);
        let p = [0.1, 0.3];
        let q = [f64::from_bits(0.1f64.to_bits() + 1), 0.3];
        assert_eq!(grid.to_grid(p[0], p[1]), grid.to_grid(q[0], q[1]));
        let coords = [
            p,
            [180.0, 0.0],
            [0.5, 90.0],
            q,
            [-180.0, 0.0],
            [-0.5, -90.0],
            [0.2, -0.0],
            [-170.0, 0.0],
            [-171.0, -1.0],
        ];
        let ops = [operand(&coords, &[0, 3, 6, 9], &[0, 1, 2, 3])];
        let originals = originals_of(&ops, &grid);
        assert_eq!(originals.get(grid.to_grid(p[0], p[1]).unwrap()), None);
        // -0.0 goes back as +0.0 from the grid: it is kept, unless an exact vertex is
        // at its grid point ((-170, 0) is not; (0.2, -0.0) is its own).
        assert_eq!(
            originals.get(grid.to_grid(0.2, 0.0).unwrap()),
            Some([0.2, -0.0])
        );
        assert_eq!(
            kept_points(&originals),
            1,
            "only the rounded points are kept"
        );
    }
}
