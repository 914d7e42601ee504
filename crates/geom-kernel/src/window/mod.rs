//! The window: union, difference and xor of a small operand with a huge one, computed on
//! a grid fitted to a box around the small one.
//!
//! One grid spans everything it is fitted to (its unit is `2^-60` of the largest
//! coordinate): a unit square inside a triangle reaching `1e300` collapses to a point.
//! But outside the small operand's box the answer of every operation is the large
//! operand or nothing (`op(L, ∅)`), so only a box `D` around the small operand needs
//! computing. The steps:
//!
//! 1. `D` is the square around the small operand's box, [`GROWTH`] times its larger
//!    side (its sides on a coarse power-of-two lattice so that they are points of `D`'s
//!    grid), used only when the grid fitted to everything is coarse for the small
//!    operand ([`pays`]: its unit over `2^-20` of the small operand's larger side), and
//!    no vertex of the large operand lies on `D`'s lines (`D` is grown until none does).
//!    The large operand's rings are given back as they are, so it must be valid polygon
//!    structure (checked exactly; so its own nonzero magnitudes must span at most the
//!    validator's `2^930`); one that is not (or is under a fill rule) is replaced by its
//!    region computed on its own grid (its union with nothing: the kernel's valid
//!    output, and what the grid fitted to everything would make of it too);
//! 2. the large operand is cut at `∂D` ([`cut`]): exact cut points, the parts inside
//!    `D` as an operand, the runs outside as chains;
//! 3. the operation runs on `D`'s grid on the small operand and the inside part;
//! 4. where the operation keeps the large operand outside (union, xor, difference with
//!    the large operand first), the inside answer and the chains are spliced at the cut
//!    points, which are dropped ([`splice`]); otherwise the inside answer is the answer.
//!
//! Any step that cannot go through (and a spliced answer the exact validator refuses)
//! leaves the operation to the ordinary path.
//!
//! # Error
//! Let `m` be the small operand's largest coordinate magnitude. Its box's larger side is
//! at most `2m`, so `D` (the square [`GROWTH`] = 4 times that side around the box's
//! centre) reaches at most `m + 4m = 5m`: `D`'s grid unit is under `2^-59 · 5m`, and
//! an `f64` on `D`'s sides is within half an ulp of `5m`, at most 4 ulps of `m`.
//!
//! - Vertices of the small operand and of the large one inside `D` are input vertices,
//!   given back as sent (the originals); crossings are rounded to `D`'s grid, under a
//!   unit, so within `2^-56 m` — an ulp of the small operand's coordinates.
//! - A large edge reaching into `D` is the input's own in the answer (its cut point is
//!   dropped again), but inside `D` it was computed cut at `∂D`, at a cut point within
//!   an ulp of `D`'s coordinates of the true edge (exact bisection, see [`cut`]): along
//!   the computed edge the deviation from the true one is at most that, 4 ulps of `m`
//!   (less near an end inside `D`: similar triangles), so a crossing the small operand
//!   puts on a large edge is within a few ulps of `m` of the true crossing, and the
//!   classification of the small operand's vertices against it errs only for vertices
//!   that close to it.
//! - Outside `D` the answer is the large operand's vertices bit for bit and its edges as
//!   given: no error at all. The only new vertices are crossings, all inside `D`.
//! - A large operand replaced by its region: read "the region" for "the large operand"
//!   above. The region's own crossings carry its own grid's error, as on the one-grid
//!   path; near the small operand the error is still a few ulps of `m`.
//!
//! So the error near the small operand is a few ulps of its own coordinates whatever the
//! large operand's magnitude, where the grid fitted to everything would have `2^-60` of
//! the largest coordinate (a unit square beside `1e300`: `8.7e281`).

mod cut;
mod detail;
mod exact_sum;
mod splice;
mod union_all;

use crate::error::{Location, Result};
use crate::focus::Bounds;
use crate::grid::Grid;
use crate::layout::{MultiPolygon, RingsView};
use crate::{BoolOp, Operand, Output};
use cut::{Refusal, RingPlace};
pub(crate) use detail::{detail_windowed, lost_vertices};
pub(crate) use union_all::union_all_windowed;

/// How many times `D` may double to keep the large operand's vertices off its lines.
const ATTEMPTS: usize = 4;

/// `D`'s side over the small operand's box's larger side: the small operand stays
/// `1.5` sides away from `∂D`, so near `∂D` the answer is the large operand's alone.
const GROWTH: f64 = 4.0;

/// The square around `b`, `growth` times its larger side, its sides on multiples of a
/// power of two `2^-40` of its largest coordinate (exact points of its fitted grid).
fn window_around(b: &Bounds, growth: f64) -> Option<Bounds> {
    let half = (b.x1 - b.x0).max(b.y1 - b.y0) / 2.0 * growth;
    let (cx, cy) = (b.x0 / 2.0 + b.x1 / 2.0, b.y0 / 2.0 + b.y1 / 2.0);
    let raw = Bounds {
        x0: cx - half,
        y0: cy - half,
        x1: cx + half,
        y1: cy + half,
    };
    let largest = raw
        .x0
        .abs()
        .max(raw.x1.abs())
        .max(raw.y0.abs())
        .max(raw.y1.abs());
    if !(half > 0.0 && largest.is_finite()) {
        return None;
    }
    let step = 2f64.powi(largest.log2().floor() as i32 - 40);
    let d = Bounds {
        x0: (raw.x0 / step).floor() * step,
        y0: (raw.y0 / step).floor() * step,
        x1: (raw.x1 / step).ceil() * step,
        y1: (raw.y1 / step).ceil() * step,
    };
    [d.x0, d.y0, d.x1, d.y1]
        .iter()
        .all(|v| v.is_finite())
        .then_some(d)
}

/// `log2` of the least number of grid steps across the small operand that the whole
/// grid may leave it before the window is used.
const STEPS_BITS: i32 = 20;

/// Whether the grid fitted to everything (`whole`) is too coarse for a small operand
/// with box `small`: its unit on either axis is over `2^-20` of the box's larger side,
/// so the small operand keeps fewer than `2^20` grid steps across. Scales closer than
/// that (a unit square beside `1e6`: `2^-40` of it) keep the ordinary path unchanged.
fn pays(small: &Bounds, whole: &Grid) -> bool {
    let side = (small.x1 - small.x0).max(small.y1 - small.y0);
    let (ux, uy) = whole.units();
    ux.max(uy) > side * 2f64.powi(-STEPS_BITS)
}

/// The operations on `operands` through the window (see the module documentation), or
/// `None` when it does not pay or does not go through (the ordinary path then runs).
/// `bounds` are the operands' boxes; their offsets must have been checked.
pub(crate) fn windowed(
    ops: &[BoolOp],
    operands: &[Operand<'_>; 2],
    bounds: [Bounds; 2],
) -> Result<Option<Vec<Output>>> {
    let whole = bounds[0].union(&bounds[1]).grid();
    let Some(small) = [1, 0]
        .into_iter()
        .find(|&k| pays(&bounds[k], &whole) && window_around(&bounds[k], GROWTH).is_some())
    else {
        return Ok(None);
    };
    let large = 1 - small;
    let big = &operands[large];
    if big.fill.is_none() && matches!(crate::validate(&big.rings, false), Ok(p) if p.is_empty()) {
        return through(ops, operands, small, &bounds[small]);
    }
    // Not valid polygon structure (or under a fill rule, or wider than the validator
    // reaches): its region, the kernel's valid output, is taken as given instead.
    let region = region_of(big)?;
    let mut normal = *operands;
    normal[large] = Operand::new(view(&region.polygons));
    let Some(mut outs) = through(ops, &normal, small, &bounds[small])? else {
        return Ok(None);
    };
    for out in &mut outs {
        // A ring of the region is no input ring: one dropped on the window's grid has
        // no location to report, so the ordinary path answers.
        if out.degenerate.iter().any(|here| here.operand == large) {
            return Ok(None);
        }
        out.degenerate
            .extend(region.degenerate.iter().map(|&here| Location {
                operand: large,
                ..here
            }));
        out.degenerate
            .sort_by_key(|l| (l.operand, l.polygon, l.ring, l.vertex));
    }
    Ok(Some(outs))
}

/// The region of `operand` computed on its own grid (its union with nothing), as the
/// grid fitted to everything would compute it too: valid polygon structure.
fn region_of(operand: &Operand<'_>) -> Result<Output> {
    let nothing = RingsView {
        coords: &[],
        ring_offsets: &[0],
        polygon_offsets: &[0],
    };
    crate::boolean(
        BoolOp::Union,
        operand,
        &Operand::new(nothing),
        &crate::Options::default(),
    )
}

/// The operations through the window around `small_box`, the box of `operands[small]`,
/// the other operand being valid polygon structure (steps 2 to 4 of the module
/// documentation); `None` when a step does not go through.
fn through(
    ops: &[BoolOp],
    operands: &[Operand<'_>; 2],
    small: usize,
    small_box: &Bounds,
) -> Result<Option<Vec<Output>>> {
    let large = 1 - small;
    let big = &operands[large];
    let Some(mut d) = window_around(small_box, GROWTH) else {
        return Ok(None);
    };
    let mut attempt = 0;
    let cut = loop {
        match cut::cut(&big.rings, &d) {
            Ok(cut) => break cut,
            Err(Refusal::OnLine) if attempt + 1 < ATTEMPTS => {
                attempt += 1;
                match window_around(small_box, GROWTH * f64::from(1 << attempt)) {
                    Some(grown) => d = grown,
                    None => return Ok(None),
                }
            }
            Err(_) => return Ok(None),
        }
    };
    let mut focused = *operands;
    focused[large] = Operand {
        rings: cut.inner.view(),
        fill: None,
    };
    let options = crate::Options::default();
    let grid = crate::grid_for(&focused, &options)?;
    let (grid_ops, degenerate, originals) = crate::on_grid(&focused, &grid, &options)?;
    // Degenerate rings: the small operand's, and the large one's wholly inside D (a ring
    // the cut leaves without area is not dropped: its outside part comes back).
    let wholly_inside = |polygon: usize, ring: usize| {
        cut.rings
            .iter()
            .any(|r| r.polygon == polygon && r.ring == ring && r.place == RingPlace::Inside)
    };
    let degenerate: Vec<_> = degenerate
        .into_iter()
        .filter(|here| {
            here.operand == small
                || matches!((here.polygon, here.ring), (Some(p), Some(r)) if wholly_inside(p, r))
        })
        .collect();
    let inside = crate::overlay_outputs(ops, grid_ops, &grid, &degenerate, &originals)?;
    let mut outs = Vec::with_capacity(ops.len());
    for (&op, out) in ops.iter().zip(inside) {
        let keeps_outside = if large == 0 {
            op.keeps(true, false)
        } else {
            op.keeps(false, true)
        };
        if !keeps_outside {
            outs.push(out);
            continue;
        }
        let Some(polygons) = splice::splice(&out.polygons, &cut, &d) else {
            return Ok(None);
        };
        if !valid_or_too_wide(&polygons) {
            return Ok(None);
        }
        outs.push(Output { polygons, ..out });
    }
    Ok(Some(outs))
}

/// Whether the exact validator finds nothing wrong, or cannot judge (magnitudes spanning
/// more than `2^930`, where the splice's own checks stand alone).
fn valid_or_too_wide(polygons: &MultiPolygon) -> bool {
    crate::validate(&view(polygons), true).map_or(true, |problems| problems.is_empty())
}

/// The rings of `m`, to read as an operand.
fn view(m: &MultiPolygon) -> RingsView<'_> {
    RingsView {
        coords: &m.coords,
        ring_offsets: &m.ring_offsets,
        polygon_offsets: &m.polygon_offsets,
    }
}

#[cfg(test)]
pub(super) mod tests {
    use crate::focus::Bounds;
    use crate::{boolean, BoolOp, MultiPolygon, Operand, Options, RingsView};

    const TRIANGLE: [[f64; 2]; 3] = [[0.0, 0.0], [1e300, 0.0], [0.0, 1e300]];

    /// One polygon of one ring.
    pub(in crate::window) fn ring(coords: &[[f64; 2]]) -> Operand<'_> {
        Operand::new(RingsView {
            coords,
            ring_offsets: Box::leak(vec![0, coords.len() as i64].into_boxed_slice()),
            polygon_offsets: &[0, 1],
        })
    }

    /// The counter-clockwise ring of a box.
    pub(in crate::window) fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }

    fn run(op: BoolOp, a: &[[f64; 2]], b: &[[f64; 2]]) -> MultiPolygon {
        boolean(op, &ring(a), &ring(b), &Options::default())
            .unwrap()
            .polygons
    }

    /// The rings of polygon `p`, each rotated to start at its least vertex.
    fn rings_of(m: &MultiPolygon, p: usize) -> Vec<Vec<[f64; 2]>> {
        m.polygon(p)
            .into_iter()
            .map(|r| {
                let start = (0..r.len())
                    .min_by(|&i, &j| r[i].partial_cmp(&r[j]).unwrap())
                    .unwrap();
                (0..r.len()).map(|k| r[(start + k) % r.len()]).collect()
            })
            .collect()
    }

    #[test]
    fn a_unit_square_inside_a_huge_triangle_leaves_the_union_as_the_triangle() {
        let out = run(BoolOp::Union, &TRIANGLE, &square(1.0, 1.0, 2.0, 2.0));
        assert_eq!(out.len(), 1);
        assert_eq!(rings_of(&out, 0), vec![TRIANGLE.to_vec()]);
    }

    #[test]
    fn a_unit_square_makes_a_hole_in_a_huge_triangle() {
        let b = square(1.0, 1.0, 2.0, 2.0);
        for op in [BoolOp::Difference, BoolOp::Xor] {
            let out = run(op, &TRIANGLE, &b);
            assert_eq!(out.len(), 1, "{op:?}");
            let hole = vec![[1.0, 1.0], [1.0, 2.0], [2.0, 2.0], [2.0, 1.0]];
            assert_eq!(rings_of(&out, 0), vec![TRIANGLE.to_vec(), hole], "{op:?}");
        }
        // the square first: nothing of it is outside the triangle
        assert!(run(BoolOp::Difference, &b, &TRIANGLE).is_empty());
    }

    #[test]
    fn a_square_across_the_huge_edge_is_spliced_into_it() {
        let b = square(1.0, -1.0, 2.0, 1.0);
        let out = run(BoolOp::Union, &TRIANGLE, &b);
        let want = vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, -1.0],
            [2.0, -1.0],
            [2.0, 0.0],
            [1e300, 0.0],
            [0.0, 1e300],
        ];
        assert_eq!(rings_of(&out, 0), vec![want]);
        let out = run(BoolOp::Difference, &TRIANGLE, &b);
        let want = vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [2.0, 1.0],
            [2.0, 0.0],
            [1e300, 0.0],
            [0.0, 1e300],
        ];
        assert_eq!(rings_of(&out, 0), vec![want]);
        // xor: the triangle with the notch, and the square's part below the edge
        let out = run(BoolOp::Xor, &TRIANGLE, &b);
        assert_eq!(out.len(), 2);
        let below = run(BoolOp::Difference, &b, &TRIANGLE);
        assert_eq!(rings_of(&below, 0), vec![square(1.0, -1.0, 2.0, 0.0)]);
    }

    #[test]
    fn a_huge_square_around_the_window_comes_back_as_given() {
        // the square's boundary never meets the window: the inside answer's shell is
        // the window's boundary, which the splice drops
        let big = square(-1e300, -1e300, 1e300, 1e300);
        let small = square(0.5, 0.25, 0.5 + 2f64.powi(-40), 0.25 + 2f64.powi(-40));
        let out = run(BoolOp::Union, &big, &small);
        assert_eq!(rings_of(&out, 0), vec![big.clone()]);
        let out = run(BoolOp::Difference, &big, &small);
        let mut hole = small.clone();
        hole.reverse();
        let hole = rings_of(
            &MultiPolygon {
                coords: hole,
                ring_offsets: vec![0, 4],
                polygon_offsets: vec![0, 1],
            },
            0,
        );
        assert_eq!(rings_of(&out, 0), vec![big, hole[0].clone()]);
    }

    #[test]
    fn closing_a_huge_channel_makes_a_hole_of_its_end() {
        // a square with a channel x in [1, 2] from y = 0 up to its top edge; the small
        // square across the channel closes it, and the channel's end becomes a hole (at
        // 1e100: the exact validator, which must pass the huge operand, reaches 2^930)
        let l = 1e100;
        let channel = [
            [-l, -l],
            [l, -l],
            [l, l],
            [2.0, l],
            [2.0, 0.0],
            [1.0, 0.0],
            [1.0, l],
            [-l, l],
        ];
        let bar = square(0.5, 3.0, 2.5, 4.0);
        let out = run(BoolOp::Union, &channel, &bar);
        assert_eq!(out.len(), 1);
        let shell = vec![
            [-l, -l],
            [l, -l],
            [l, l],
            [2.0, l],
            [2.0, 4.0],
            [1.0, 4.0],
            [1.0, l],
            [-l, l],
        ];
        let hole = vec![[1.0, 0.0], [1.0, 3.0], [2.0, 3.0], [2.0, 0.0]];
        assert_eq!(rings_of(&out, 0), vec![shell, hole]);
    }

    #[test]
    fn no_window_when_the_scales_are_alike() {
        // a unit square in a square of side 1e6: 2^-40 of the small side is the whole
        // grid's unit, finer than 2^-20 of it, so nothing changes
        let a = square(0.0, 0.0, 1e6, 1e6);
        let b = square(1.0, 1.0, 2.0, 2.0);
        let windowed = |a: &[[f64; 2]], b: &[[f64; 2]]| {
            let operands = [ring(a), ring(b)];
            let bounds = operands.map(|o| Bounds::of(&o.rings).unwrap());
            super::windowed(&[BoolOp::Union], &operands, bounds).unwrap()
        };
        assert!(windowed(&a, &b).is_none());
        let a = square(0.0, 0.0, 1e13, 1e13);
        assert!(windowed(&a, &b).is_some());
    }
}
