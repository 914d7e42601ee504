//! Detail windows: small features inside one polygon whose other parts are huge.
//!
//! The pairwise window ([`super`]) and `union_all`'s ([`super::union_all`]) need a whole
//! polygon to be small. A unit notch in the edge of a triangle reaching `1e300`, or a unit
//! hole in a square that large, is one polygon whose box is huge: on the grid fitted to
//! everything (unit `2^-60` of the largest coordinate) the feature collapses. The steps:
//!
//! 1. *Clusters* ([`windows`]): the edges of any operand that the grid fitted to
//!    everything collapses (two different ends on one grid point), which happens only
//!    near an axis where `f64` is finer than that grid (see [`BAND_BITS`]), are split
//!    into groups whose boxes are apart ([`crate::focus::apart`]); each group's box
//!    gets the window `D` the pairwise window would put around it (a square [`GROWTH`]
//!    times its larger side), used only where `D`'s grid is finer than the whole grid by
//!    more than `2^7` ([`crate::focus::pays`]). Windows that meet are merged, and past
//!    [`MOST_WINDOWS`] all clusters share one.
//! 2. The answer `R` is computed on the grid fitted to everything (the ordinary path):
//!    the kernel's valid output, right away from the clusters.
//! 3. For each window `D`, every operand and `R` are cut at `∂D` ([`cut`]: exact cut
//!    points; `D` grows while a vertex lies on its lines); the operation runs on the
//!    operands' parts inside `D` (the rings clipped to `D`, fill rule and polygon
//!    structure as given), on `D`'s grid; that inside answer is spliced with `R`'s runs
//!    outside `D` at the cut points, which are dropped ([`splice`]).
//!
//! Why edges the one grid collapses, and not every edge it leaves a few steps long: an
//! answer `R` of the one grid has short edges wherever rounded crossings fall close, and
//! `union(R, A)` must give `R` back (hot pixels, see `noding`); recomputing such edges on
//! a finer grid would move them. An edge whose ends are one grid point is a feature the
//! one grid loses outright, and no answer of the one grid has one.
//!
//! A polygon given alone to `union_all` (a normalization) that is already valid polygon
//! structure, checked exactly, needs no union: its rings come back as given, shells
//! counter-clockwise and holes clockwise ([`as_given`]).
//!
//! # Why the spliced answer is the answer
//! Preconditions, each checked (any that fails leaves the call to the one grid):
//! (a) no vertex of an operand or of `R` lies on `D`'s lines and no edge passes through a
//! corner of `D` ([`cut`] refuses); (b) every port of the inside answer is a cut point of
//! `R` and every run of `R` outside `D` is used, once ([`splice`] refuses otherwise);
//! (c) every vertex of `R` outside `D` but within one unit of the whole grid of it (per
//! axis) is an input vertex, bit for bit; (d) windows are apart; (e) a ring the one grid
//! drops as degenerate lies wholly inside a window or wholly outside all of them.
//!
//! - Inside `D`: clipping a ring to a box keeps the winding number of every point inside
//!   the box (see [`crate::focus`]), and the kernel's region of an operand is a function
//!   of its rings' winding numbers point by point (orientation fixing and a ring's own
//!   region included, see [`crate::orient`]), so the operation on the clipped operands is
//!   the true answer inside `D`, computed on `D`'s grid, valid.
//! - Outside `D`: `R` is computed from every input vertex; the feature inside `D` moves
//!   on the coarse grid only to the grid points of its own vertices' cells (snap
//!   rounding: every vertex of `R` is a grid point or an input vertex given back), which
//!   lie within a unit of `D`'s inner quarter; by (c) none of them is a vertex of `R`
//!   outside `D`, so outside `D` the answer is `R`.
//! - At `∂D`: by (b) the two answers cross `∂D` at the same exact points (a cut point is
//!   the one double adjacent to the crossing of the edge's line, so the two cuts of one
//!   line agree), and the splice glues them as the pairwise window does: its module
//!   proves the spliced rings valid polygon structure given a valid inside answer and a
//!   valid `R` (there the large operand, here the kernel's own output, as `union_all`'s
//!   window uses `H`). By (d) a later window never cuts what an earlier one spliced.
//!
//! The spliced answer is then checked by the exact validator where it reaches (an answer
//! it refuses leaves the call to the one grid); wider answers (`2^930`) stand on the
//! splice's own checks, as the pairwise window's do.
//!
//! # Error
//! Inside each `D` the error is the pairwise window's: crossings within an ulp of the
//! cluster's own coordinates, input vertices as given. Outside the windows it is the one
//! grid's: `2^-60` of the largest coordinate, far below `f64`'s resolution there. Not
//! covered: two long edges whose crossing (or near pass) lies near an axis far below the
//! largest coordinate, with no short edge nearby: no cluster marks it, and it is
//! computed on the one grid.

use super::cut::{self, Cut, RingPlace};
use super::exact_sum::to_right_hand;
use super::{splice, valid_or_too_wide, view, window_around, ATTEMPTS, GROWTH};
use crate::focus::{self, apart, box_of, Bounds, Extent, Part};
use crate::grid::Grid;
use crate::layout::{MultiPolygon, RingsView};
use crate::overlay::GridOperand;
use crate::{BoolOp, Location, Operand, Output, Result};
use std::collections::HashSet;

/// A vertex is near an axis when its coordinate on it is under `2^-BAND_BITS` of the
/// largest there: only there is `f64` finer than the whole grid by the `2^7` a window's
/// grid must gain ([`crate::focus::pays`]), with a bit to spare for `D`'s growth.
const BAND_BITS: i32 = 8;

/// The most windows computed one by one; past it, one window around every cluster.
const MOST_WINDOWS: usize = 16;

/// The thresholds the gate reads, from the grid fitted to everything.
struct Scale {
    whole: Grid,
    /// A unit of the whole grid per axis: the ends of a collapsing edge are closer.
    unit: [f64; 2],
    /// The band per axis: coordinates under it are near that axis.
    band: [f64; 2],
}

impl Scale {
    fn of(whole_box: &Bounds) -> Scale {
        let whole = whole_box.grid();
        let (ux, uy) = whole.units();
        let share = 2f64.powi(-BAND_BITS);
        Scale {
            whole,
            unit: [ux, uy],
            band: [
                whole_box.x0.abs().max(whole_box.x1.abs()) * share,
                whole_box.y0.abs().max(whole_box.y1.abs()) * share,
            ],
        }
    }

    /// Whether a box reaches the band on either axis.
    fn box_near_axis(&self, b: &Bounds) -> bool {
        (b.x0 < self.band[0] && b.x1 > -self.band[0])
            || (b.y0 < self.band[1] && b.y1 > -self.band[1])
    }

    /// Whether the edge `a → b` is within a unit on both axes (what a collapsing edge
    /// is; a repeated vertex too), without a branch.
    #[inline(always)]
    fn short(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
        ((b[0] - a[0]).abs() <= self.unit[0]) & ((b[1] - a[1]).abs() <= self.unit[1])
    }

    /// Whether an edge of the closed ring `ring` is [`Scale::short`]: one pass without
    /// branches, the only one over a ring where nothing collapses.
    fn any_short(&self, ring: &[[f64; 2]]) -> bool {
        let along = ring
            .iter()
            .zip(ring.iter().skip(1))
            .fold(false, |any, (a, b)| any | self.short(a, b));
        along | matches!(ring, [first, .., last] if self.short(last, first))
    }

    /// Whether the edge `a → b` is detail: its two different ends are one point of the
    /// whole grid (which only happens near an axis).
    fn is_detail(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        let near = a[0].abs() < self.band[0] || a[1].abs() < self.band[1];
        a != b
            && near
            && self.short(&a, &b)
            && self.whole.to_grid(a[0], a[1]) == self.whole.to_grid(b[0], b[1])
    }
}

/// The windows around the operands' detail clusters (step 1), apart from one another;
/// empty when there is none, which the polygons' boxes mostly decide: only the rings of
/// a polygon whose box reaches the band are read, in one pass without branches.
fn windows(operands: &[Operand<'_>], extent: &Extent) -> Vec<Bounds> {
    let Some(whole_box) = extent.whole() else {
        return Vec::new();
    };
    let scale = Scale::of(&whole_box);
    let mut edges = Vec::new();
    for part in extent
        .parts
        .iter()
        .filter(|p| scale.box_near_axis(&p.bounds))
    {
        let Some(rings) = polygon_rings(&operands[part.operand].rings, part.polygon) else {
            continue;
        };
        for ring in rings {
            if !scale.any_short(ring) {
                continue;
            }
            for i in 0..ring.len() {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                if scale.is_detail(a, b) {
                    edges.push(Part {
                        operand: part.operand,
                        polygon: part.polygon,
                        bounds: edge_box(a, b),
                    });
                }
            }
        }
    }
    if edges.is_empty() {
        return Vec::new();
    }
    let mut clusters: Vec<Bounds> = apart(edges).iter().map(|g| box_of(g)).collect();
    if clusters.len() > MOST_WINDOWS {
        clusters = clusters
            .into_iter()
            .reduce(|a, b| a.union(&b))
            .into_iter()
            .collect();
    }
    // Clusters whose windows meet are one cluster, until the windows are apart.
    loop {
        let mut merged = false;
        'pairs: for i in 0..clusters.len() {
            for j in i + 1..clusters.len() {
                let (wi, wj) = (
                    window_around(&clusters[i], GROWTH * 2f64.powi(ATTEMPTS as i32)),
                    window_around(&clusters[j], GROWTH * 2f64.powi(ATTEMPTS as i32)),
                );
                if matches!((wi, wj), (Some(a), Some(b)) if !apart_boxes(&a, &b)) {
                    clusters[i] = clusters[i].union(&clusters[j]);
                    clusters.swap_remove(j);
                    merged = true;
                    break 'pairs;
                }
            }
        }
        if !merged {
            break;
        }
    }
    clusters
        .into_iter()
        .filter(|c| window_around(c, GROWTH).is_some_and(|d| focus::pays(&d.grid(), &scale.whole)))
        .collect()
}

/// Whether two closed boxes have no point in common.
fn apart_boxes(a: &Bounds, b: &Bounds) -> bool {
    a.x1 < b.x0 || b.x1 < a.x0 || a.y1 < b.y0 || b.y1 < a.y0
}

fn edge_box(a: [f64; 2], b: [f64; 2]) -> Bounds {
    Bounds {
        x0: a[0].min(b[0]),
        y0: a[1].min(b[1]),
        x1: a[0].max(b[0]),
        y1: a[1].max(b[1]),
    }
}

/// The rings of polygon `p` of `view` (offsets checked before), without a closing repeat.
fn polygon_rings<'a>(view: &RingsView<'a>, p: usize) -> Option<Vec<&'a [[f64; 2]]>> {
    let (r0, r1) = (
        *view.polygon_offsets.get(p)? as usize,
        *view.polygon_offsets.get(p + 1)? as usize,
    );
    (r0..r1)
        .map(|r| {
            let (s, e) = (
                *view.ring_offsets.get(r)? as usize,
                *view.ring_offsets.get(r + 1)? as usize,
            );
            let ring = view.coords.get(s..e)?;
            Some(match ring {
                [first, .., last] if first == last => &ring[..ring.len() - 1],
                _ => ring,
            })
        })
        .collect()
}

/// Whether grid conversion lost a vertex: a ring dropped, or one with fewer grid points
/// than it has vertices (a closing repeat aside). Only then can an edge have collapsed
/// (a repeated vertex also counts, and [`windows`] then finds nothing), so the ordinary
/// path pays one comparison per ring.
pub(crate) fn lost_vertices(
    operands: &[Operand<'_>],
    converted: &[GridOperand],
    degenerate: &[Location],
) -> bool {
    if !degenerate.is_empty() {
        return true;
    }
    operands.iter().zip(converted).any(|(o, g)| {
        let rings = &o.rings;
        let given = rings.ring_offsets.len().saturating_sub(1);
        g.rings.len() != given
            || g.rings.iter().any(|r| {
                let at = rings
                    .polygon_offsets
                    .get(r.polygon)
                    .map(|&k| k as usize + r.ring);
                let ring = at.and_then(|k| {
                    let s = *rings.ring_offsets.get(k)? as usize;
                    rings
                        .coords
                        .get(s..*rings.ring_offsets.get(k + 1)? as usize)
                });
                match ring {
                    Some(c @ [first, .., last]) => {
                        r.pts.len() < c.len() - usize::from(first == last)
                    }
                    _ => true,
                }
            })
    })
}

/// The operations on `operands` through detail windows (see the module documentation);
/// the ordinary answer `coarse` when there is no cluster or a window does not go
/// through. `coarse` computes the operations on the grid fitted to everything; `inside`
/// the operations on the operands clipped to a window (any path). `extent` holds the
/// operands' boxes, their offsets checked.
pub(crate) fn detail_windowed(
    ops: &[BoolOp],
    operands: &[Operand<'_>],
    extent: &Extent,
    coarse: impl FnOnce() -> Result<Vec<Output>>,
    inside: impl Fn(&[Operand<'_>]) -> Result<Vec<Output>>,
) -> Result<Vec<Output>> {
    let windows = windows(operands, extent);
    if windows.is_empty() {
        return coarse();
    }
    if let [op] = operands {
        if ops == [BoolOp::Union] {
            if let Some(out) = as_given(op, extent) {
                return Ok(vec![out]);
            }
        }
    }
    let ordinary = coarse()?;
    Ok(through_windows(ops, operands, extent, &windows, &inside, &ordinary)?.unwrap_or(ordinary))
}

/// Step 3 for every window in turn, from the ordinary answers; `None` when a window does
/// not go through.
fn through_windows(
    ops: &[BoolOp],
    operands: &[Operand<'_>],
    extent: &Extent,
    windows: &[Bounds],
    inside: &impl Fn(&[Operand<'_>]) -> Result<Vec<Output>>,
    ordinary: &[Output],
) -> Result<Option<Vec<Output>>> {
    debug_assert_eq!(ops.len(), ordinary.len());
    let whole = extent.grid();
    let mut outs = ordinary.to_vec();
    let mut used: Vec<Bounds> = Vec::new();
    for cluster in windows {
        let Some((d, cuts, answer_cuts)) = cut_all(cluster, operands, &outs) else {
            return Ok(None);
        };
        if used.iter().any(|u| !apart_boxes(u, &d)) {
            return Ok(None);
        }
        let near = near_inputs(operands, &d, &whole);
        let clipped: Vec<Operand<'_>> = operands
            .iter()
            .zip(&cuts)
            .map(|(o, c)| Operand {
                rings: c.inner.view(),
                fill: o.fill,
            })
            .collect();
        let answers = inside(&clipped)?;
        for ((out, inner), r_cut) in outs.iter_mut().zip(answers).zip(&answer_cuts) {
            if !only_inputs_beside(&out.polygons, &d, &whole, &near) {
                return Ok(None);
            }
            let Some(polygons) = splice::splice(&inner.polygons, r_cut, &d) else {
                return Ok(None);
            };
            let Some(degenerate) = degenerate_after(&out.degenerate, &inner.degenerate, &cuts)
            else {
                return Ok(None);
            };
            *out = Output {
                polygons,
                grid_unit: out.grid_unit.max(inner.grid_unit),
                degenerate,
            };
        }
        used.push(d);
    }
    for out in &outs {
        if !valid_or_too_wide(&out.polygons) {
            return Ok(None);
        }
    }
    Ok(Some(outs))
}

/// Every operand and every answer cut at the window around `cluster`, grown while a
/// vertex lies on its lines; `None` when no growth goes through.
fn cut_all(
    cluster: &Bounds,
    operands: &[Operand<'_>],
    outs: &[Output],
) -> Option<(Bounds, Vec<Cut>, Vec<Cut>)> {
    for attempt in 0..ATTEMPTS {
        let d = window_around(cluster, GROWTH * f64::from(1 << attempt))?;
        let views = operands
            .iter()
            .map(|o| o.rings)
            .chain(outs.iter().map(|o| view(&o.polygons)));
        match views.map(|v| cut::cut(&v, &d)).collect::<Vec<_>>() {
            all if all.iter().all(|c| c.is_ok()) => {
                let mut all: Vec<Cut> = all.into_iter().flatten().collect();
                let answers = all.split_off(operands.len());
                return Some((d, all, answers));
            }
            all if all
                .iter()
                .any(|c| matches!(c, Err(cut::Refusal::Degenerate))) =>
            {
                return None
            }
            _ => {}
        }
    }
    None
}

/// The input vertices (bits) within a unit of the whole grid of `d`, per axis.
fn near_inputs(operands: &[Operand<'_>], d: &Bounds, whole: &Grid) -> HashSet<(u64, u64)> {
    let grown = beside(d, whole);
    operands
        .iter()
        .flat_map(|o| o.rings.coords.iter())
        .filter(|p| within(p, &grown))
        .map(|p| ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()))
        .collect()
}

/// `d` grown by a unit of `whole` on each axis.
fn beside(d: &Bounds, whole: &Grid) -> Bounds {
    let (ux, uy) = whole.units();
    Bounds {
        x0: d.x0 - ux,
        y0: d.y0 - uy,
        x1: d.x1 + ux,
        y1: d.y1 + uy,
    }
}

fn within(p: &[f64; 2], b: &Bounds) -> bool {
    b.x0 <= p[0] && p[0] <= b.x1 && b.y0 <= p[1] && p[1] <= b.y1
}

/// Precondition (c): every vertex of `answer` outside `d` but within a unit of the whole
/// grid of it is an input vertex.
fn only_inputs_beside(
    answer: &MultiPolygon,
    d: &Bounds,
    whole: &Grid,
    near: &HashSet<(u64, u64)>,
) -> bool {
    let grown = beside(d, whole);
    let strictly_inside = |p: &[f64; 2]| d.x0 < p[0] && p[0] < d.x1 && d.y0 < p[1] && p[1] < d.y1;
    answer
        .coords
        .iter()
        .filter(|p| within(p, &grown) && !strictly_inside(p))
        .all(|p| near.contains(&((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits())))
}

/// The rings dropped as degenerate after a window: the one grid's outside the window,
/// the window's grid's wholly inside it; `None` when the one grid dropped a ring that
/// crosses the window (precondition (e)).
fn degenerate_after(
    coarse: &[Location],
    window: &[Location],
    cuts: &[Cut],
) -> Option<Vec<Location>> {
    let place = |here: &Location| match (here.polygon, here.ring) {
        (Some(p), Some(r)) => cuts[here.operand]
            .rings
            .iter()
            .find(|c| c.polygon == p && c.ring == r)
            .map(|c| c.place),
        _ => None,
    };
    let mut out = Vec::new();
    for here in coarse {
        match place(here) {
            Some(RingPlace::Crossing) => return None,
            Some(RingPlace::Inside) => {}
            _ => out.push(*here),
        }
    }
    out.extend(
        window
            .iter()
            .filter(|here| place(here) == Some(RingPlace::Inside)),
    );
    out.sort_by_key(|l| (l.operand, l.polygon, l.ring, l.vertex));
    out.dedup();
    Some(out)
}

/// A polygon structure given alone that the exact validator finds valid, as its answer:
/// its rings as given (without repeats), shells counter-clockwise and holes clockwise;
/// `None` when it is not that, or is too wide to judge.
fn as_given(operand: &Operand<'_>, extent: &Extent) -> Option<Output> {
    if operand.fill.is_some() {
        return None;
    }
    match crate::validate(&operand.rings, false) {
        Ok(problems) if problems.is_empty() => {}
        _ => return None,
    }
    let mut out = MultiPolygon {
        coords: Vec::new(),
        ring_offsets: vec![0],
        polygon_offsets: vec![0],
    };
    for p in 0..operand.rings.polygon_offsets.len().saturating_sub(1) {
        let rings = polygon_rings(&operand.rings, p)?;
        if rings.is_empty() {
            continue;
        }
        for (k, ring) in rings.into_iter().enumerate() {
            let mut points = ring.to_vec();
            points.dedup();
            while points.len() > 1 && points.first() == points.last() {
                points.pop();
            }
            to_right_hand(&mut points, k == 0)?;
            out.coords.extend_from_slice(&points);
            out.ring_offsets.push(out.coords.len() as i64);
        }
        out.polygon_offsets.push(out.ring_offsets.len() as i64 - 1);
    }
    Some(Output {
        polygons: out,
        grid_unit: extent.grid().unit(),
        degenerate: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use crate::window::tests::{ring, square};
    use crate::{boolean, union_all, BoolOp, FillRule, MultiPolygon, Options};

    /// The triangle reaching `big` with the unit square `[1, 2] x [0, 1]` notched into
    /// its bottom edge.
    fn notched(big: f64) -> Vec<[f64; 2]> {
        vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [2.0, 1.0],
            [2.0, 0.0],
            [big, 0.0],
            [0.0, big],
        ]
    }

    fn one_ring(m: &MultiPolygon) -> Vec<[f64; 2]> {
        assert_eq!(m.len(), 1);
        let rings = m.polygon(0);
        assert_eq!(rings.len(), 1);
        let r = rings[0];
        let start = r.iter().position(|&p| p == [0.0, 0.0]).unwrap();
        (0..r.len()).map(|k| r[(start + k) % r.len()]).collect()
    }

    #[test]
    fn a_unit_notch_in_a_huge_edge_is_kept_by_union_all_alone() {
        for big in [1e20, 1e300] {
            let p = notched(big);
            let out = union_all(&[ring(&p)], &Options::default()).unwrap();
            assert_eq!(one_ring(&out.polygons), p, "{big}");
            // reversed, under a fill rule: not given back as is, computed in the window
            let mut reversed = p.clone();
            reversed.reverse();
            let filled = ring(&reversed).with_fill(Some(FillRule::NonZero));
            let out = union_all(&[filled], &Options::default()).unwrap();
            assert_eq!(one_ring(&out.polygons), p, "{big}");
        }
    }

    #[test]
    fn a_huge_operand_far_from_the_notch_leaves_it_alone() {
        let big = 1e300;
        let p = notched(big);
        let q = square(big / 2.0, -big / 2.0, 2.0 * big, 2.0 * big);
        let out = boolean(BoolOp::Union, &ring(&p), &ring(&q), &Options::default()).unwrap();
        let got = one_ring(&out.polygons);
        assert_eq!(&got[..5], &p[..5]);
        let out = boolean(
            BoolOp::Difference,
            &ring(&p),
            &ring(&q),
            &Options::default(),
        )
        .unwrap();
        let got = one_ring(&out.polygons);
        assert_eq!(&got[..5], &p[..5]);
    }

    #[test]
    fn no_window_without_detail_or_when_scales_are_alike() {
        use crate::focus::Extent;
        let windows = |coords: &[[f64; 2]]| {
            let operands = [ring(coords)];
            let extent = Extent::of(&[operands[0].rings]).unwrap();
            super::windows(&operands, &extent)
        };
        assert_eq!(windows(&notched(1e300)).len(), 1);
        assert!(windows(&notched(1e3)).is_empty(), "2^50 steps across");
        assert!(windows(&[[0.0, 0.0], [1e300, 0.0], [0.0, 1e300]]).is_empty());
        // short edges far from both axes: f64 is no finer there than the grid
        let far = [
            [1e300, 1e300],
            [1.5e300, 1e300],
            [1.5e300, 1.5e300],
            [1.5e300 - 1e285, 1.5e300],
        ];
        assert!(windows(&far).is_empty());
        // an edge two units of the grid long keeps its ends apart: the one grid answers
        let two_units = [[0.0, 0.0], [1.0, 0.0], [1.0, 2f64.powi(-58)], [0.0, 1.0]];
        assert!(windows(&two_units).is_empty());
    }
}
