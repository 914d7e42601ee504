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
//! answer comes back if it fails.
//!
//! Where every coordinate is exact on the grid (the usual case) nothing is kept and
//! nothing is checked: grid conversion notes the rounding as it snaps
//! ([`super::GridOperand::rounded`]), and nothing else runs.

use super::nearby::{reverted_points, Verdict};
use super::output::to_valid_multipolygon;
use crate::assemble::GridPolygons;
use crate::error::Result;
use crate::grid::{Grid, Point};
use crate::layout::{MultiPolygon, RingsView};
use crate::validate::{validate_with, ValidateOptions};
use crate::Operand;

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
}

/// The original point of the input vertices at one grid point.
#[derive(Debug, Clone, Copy)]
struct Original {
    point: Point,
    xy: [f64; 2],
}

/// The original `f64` points of the input vertices the grid rounded, by grid point.
#[derive(Debug, Default)]
pub(crate) struct Originals {
    /// Sorted by point, one entry a point. A grid point with no single original is left
    /// out (its grid value stays): two different input points rounded onto it, or one
    /// did and another input vertex is exactly there.
    by_point: Vec<Original>,
}

impl Originals {
    /// What the answer of `operands` on `grid` must give back; empty unless `rounded`
    /// (some coordinate was not a grid value: [`super::GridOperand::rounded`]). Call
    /// after the operands converted without error, on a fitted (power-of-two) grid: a
    /// caller's `grid_size` snaps the answer to that grid by request.
    pub(crate) fn of(operands: &[Operand<'_>], grid: &Grid, rounded: bool) -> Originals {
        if !rounded {
            return Originals::default();
        }
        let mut rounded_points = Vec::new();
        // Most coordinates had nothing rounded off (`rounded == 0`): only the others are
        // read again, exactly.
        for &[x, y] in operands.iter().flat_map(|o| o.rings.coords) {
            let snapped = grid.snap_noting(x, y);
            if snapped.rounded != 0 && snapped.on_grid && !grid.keeps(x, y) {
                rounded_points.push(Original {
                    point: snapped.point,
                    xy: [x, y],
                });
            }
        }
        let bits = |o: &Original| (o.point, o.xy[0].to_bits(), o.xy[1].to_bits());
        rounded_points.sort_unstable_by_key(bits);
        rounded_points.dedup_by_key(|o| bits(o));
        let mut by_point = Vec::with_capacity(rounded_points.len());
        for run in rounded_points.chunk_by(|p, q| p.point == q.point) {
            if run.len() == 1 {
                by_point.push(run[0]);
            }
        }
        // An exact input vertex at a kept point makes it ambiguous: the grid value is that
        // vertex's own. Few points are kept, and most vertices are outside their box.
        let mut originals = Originals { by_point };
        let Some(around) = originals.around() else {
            return originals;
        };
        let mut kept = vec![true; originals.by_point.len()];
        for &[x, y] in operands.iter().flat_map(|o| o.rings.coords) {
            // A quotient that underflowed to zero reads as exact here: its point then
            // keeps its grid value, as it would without this step.
            let snapped = grid.snap_noting(x, y);
            if snapped.rounded == 0 && around.holds(snapped.point) {
                if let Ok(k) = originals.find(snapped.point) {
                    kept[k] = false;
                }
            }
        }
        let mut k = 0;
        originals.by_point.retain(|_| {
            k += 1;
            kept[k - 1]
        });
        originals
    }

    /// The box of the kept points, if any.
    fn around(&self) -> Option<PointBox> {
        let first = self.by_point.first()?.point;
        Some(self.by_point.iter().fold(
            PointBox {
                min: first,
                max: first,
            },
            |b, o| PointBox {
                min: Point {
                    x: b.min.x.min(o.point.x),
                    y: b.min.y.min(o.point.y),
                },
                max: Point {
                    x: b.max.x.max(o.point.x),
                    y: b.max.y.max(o.point.y),
                },
            },
        ))
    }

    /// Where the entry for `p` is (or would be).
    fn find(&self, p: Point) -> std::result::Result<usize, usize> {
        self.by_point.binary_search_by(|o| o.point.cmp(&p))
    }

    /// The original point of the input vertex at `p`, if one is kept.
    fn get(&self, p: Point) -> Option<[f64; 2]> {
        Some(self.by_point[self.find(p).ok()?].xy)
    }

    /// The answer `polys` on `grid` in `f64`, with the input vertices' original points
    /// wherever that keeps every relation of the grid answer (see the module's text).
    pub(crate) fn restore(&self, polys: &GridPolygons, grid: &Grid) -> Result<MultiPolygon> {
        let image = to_valid_multipolygon(polys, grid)?;
        // On a grid that is not a power of two the image was re-noded: its points are
        // not the grid answer's, and there is nothing to restore.
        if self.by_point.is_empty() || !grid.is_exact(u64::MAX) {
            return Ok(image);
        }
        let Some(around) = self.around() else {
            return Ok(image);
        };
        let points: Vec<Point> = polys.iter().flatten().flatten().copied().collect();
        if points.len() != image.coords.len() {
            return Ok(image);
        }
        let mut moved = Vec::new();
        let mut originals = Vec::new();
        for (i, &p) in points.iter().enumerate() {
            if around.holds(p) {
                if let Some(xy) = self.get(p) {
                    moved.push(i);
                    originals.push(xy);
                }
            }
        }
        if moved.is_empty() {
            return Ok(image);
        }
        let mut restored = image.coords.clone();
        for (&i, &xy) in moved.iter().zip(&originals) {
            restored[i] = xy;
        }
        match reverted_points(
            &image.ring_offsets,
            &points,
            &image.coords,
            &restored,
            &moved,
        ) {
            Verdict::Back(back) => {
                for i in moved {
                    if back.binary_search(&points[i]).is_ok() {
                        restored[i] = image.coords[i];
                    }
                }
            }
            Verdict::AllBack => return Ok(image),
            Verdict::Crowded => {
                // The exact validator on the whole answer, in `O(n log n)` whatever its
                // edges: the restored answer if it passes, else the grid answer.
                let restored = MultiPolygon {
                    coords: restored,
                    ..image.clone()
                };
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
                return Ok(if valid { restored } else { image });
            }
        }
        Ok(MultiPolygon {
            coords: restored,
            ..image
        })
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
        assert_eq!(Originals::of(&ops, &grid, true).by_point.len(), 2);
        assert!(Originals::of(&ops, &grid, false).by_point.is_empty());
        let exact = [[0.5, 0.25], [180.0, 0.0], [1.0, 89.0]];
        let ops = [operand(&exact, &[0, 3], &[0, 1])];
        assert!(Originals::of(&ops, &grid, true).by_point.is_empty());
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
        let originals = Originals::of(&ops, &grid, true);
        assert_eq!(originals.get(grid.to_grid(p[0], p[1]).unwrap()), None);
        // -0.0 goes back as +0.0 from the grid: it is kept, unless an exact vertex is
        // at its grid point ((-170, 0) is not; (0.2, -0.0) is its own).
        assert_eq!(
            originals.get(grid.to_grid(0.2, 0.0).unwrap()),
            Some([0.2, -0.0])
        );
        assert_eq!(
            originals.by_point.len(),
            1,
            "only the rounded points are kept"
        );
    }
}
