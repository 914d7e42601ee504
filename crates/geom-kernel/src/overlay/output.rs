//! Output: grid polygons back to the flat `f64` layout.
//!
//! The invariant: the `f64` answer is valid in `f64`, not only on the grid. Where the
//! grid's points are doubles the conversion is exact and an affine image keeps validity;
//! on a grid whose points are not (a decimal `grid_size`) the image is re-noded once on
//! a fitted power-of-two grid (see [`to_valid_multipolygon`]).

use super::operand::{max_abs, to_grid};
use super::pipeline::union_all_grid;
use crate::assemble::GridPolygons;
use crate::error::Result;
use crate::grid::Grid;
use crate::layout::{MultiPolygon, RingsView};

/// Converts grid polygons to the flat `f64` layout.
fn to_multipolygon(polys: &GridPolygons, grid: &Grid) -> MultiPolygon {
    // Sized once: growing by doubling re-copies, and for large answers each fresh block
    // is a round of page faults.
    let rings: usize = polys.iter().map(Vec::len).sum();
    let points: usize = polys.iter().flatten().map(Vec::len).sum();
    let mut out = MultiPolygon {
        coords: Vec::with_capacity(points),
        ring_offsets: Vec::with_capacity(rings + 1),
        polygon_offsets: Vec::with_capacity(polys.len() + 1),
    };
    out.ring_offsets.push(0);
    out.polygon_offsets.push(0);
    for poly in polys {
        for ring in poly {
            out.coords.extend(ring.iter().map(|&p| grid.to_xy(p)));
            out.ring_offsets.push(out.coords.len() as i64);
        }
        out.polygon_offsets.push(out.ring_offsets.len() as i64 - 1);
    }
    out
}

/// Converts grid polygons to `f64`, valid in `f64`.
///
/// Where [`Grid::to_xy`] is exact (a power-of-two grid, or `m · 2^k` with small
/// coordinates) the `f64` answer is an affine image of the grid answer and keeps its
/// validity. Elsewhere (a decimal grid: points go back as the correctly rounded `i / s`)
/// each point moves by up to half an ulp on its own, and in near-degenerate spots — a
/// vertex touching an edge inside, a vertex a fraction of a unit from a long edge — the
/// `f64` image can cross where the integers touched. So the `f64` answer is re-noded
/// once more: the union of itself on its fitted power-of-two grid, on which the
/// rounding is exact again. Where the image kept every sign that pass changes nothing
/// but the coordinates under `2^-7` of the axis maximum, which move by at most half a
/// fitted unit (`2^-61` of the maximum, see [`crate::grid`]); where a sign changed it
/// nodes the spot, with new vertices within an ulp of the old.
pub(crate) fn to_valid_multipolygon(polys: &GridPolygons, grid: &Grid) -> Result<MultiPolygon> {
    let image = to_multipolygon(polys, grid);
    // A power-of-two grid is exact at any size, so only other grids read the answer's
    // largest coordinate (a pass over every point the default grid need not make).
    let largest = || {
        polys.iter().flatten().flatten().fold(0u64, |m, p| {
            m.max(p.x.unsigned_abs()).max(p.y.unsigned_abs())
        })
    };
    if grid.is_exact(u64::MAX) || grid.is_exact(largest()) {
        return Ok(image);
    }
    let view = RingsView {
        coords: &image.coords,
        ring_offsets: &image.ring_offsets,
        polygon_offsets: &image.polygon_offsets,
    };
    let (mx, my) = max_abs(&view);
    let fitted = Grid::fitted(mx, my);
    // A ring of the answer has at least three distinct grid points off one line, and its
    // image keeps them distinct and, but for a few ulps, off one line: a ring dropped
    // here would bound no area in `f64`.
    let (operand, _) = to_grid(&view, 0, None, &fitted)?;
    let renoded = union_all_grid(vec![operand])?;
    Ok(to_multipolygon(&renoded, &fitted))
}
