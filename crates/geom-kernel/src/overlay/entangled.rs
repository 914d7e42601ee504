//! Entangled polygons: a polygon with holes whose box meets another polygon's box is
//! replaced by its own region (the kernel's answer for it alone) before the overlay.
//!
//! Summed windings are exact for polygon structure only while every hole lies inside its
//! shell and outside the other holes; a stray hole (outside its shell, or inside another
//! hole) would otherwise cancel another polygon's cover. It can only do so where another
//! polygon's box reaches, so a polygon alone in its box is left as it is, and the common
//! case — parts apart — costs one sweep over polygon boxes.
//!
//! In a layer (parcels, districts) every polygon's box meets its neighbours', so every
//! polygon with a hole is resolved. Their regions are computed in batches, not one
//! overlay each: the polygons of a batch have boxes whose extents along one axis are
//! apart, so no edge of one comes near another's (the grid's coordinates are integers:
//! apart means at least a unit apart, farther than a hot pixel reaches), the batch's
//! overlay is the regions of its polygons side by side, and each polygon of the answer
//! lies in the box of the one polygon it comes from, found by its first vertex. A
//! batch is a class of the interval partitioning of the extents (sorted by start, each
//! joins a batch whose last extent ended before it starts): as few batches as extents
//! overlap at one place, the axis with fewer taken.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::operand::{GridOperand, GridRing};
use super::pipeline::overlay_grid;
use crate::error::{GeomError, Result};
use crate::BoolOp;

/// One polygon's rings (a run of consecutive rings with one polygon number) and its box.
#[derive(Debug, Clone, Copy)]
struct PolygonBox {
    polygon: usize,
    /// `[x0, y0, x1, y1]`, closed.
    bounds: [i64; 4],
    holed: bool,
}

/// Replaces each polygon with holes whose box meets another polygon's box by its own
/// region (see the module docs).
pub(super) fn normalize_entangled_polygons(op: &mut GridOperand) -> Result<()> {
    let polygons = polygon_boxes(&op.rings);
    if polygons.len() < 2 || !polygons.iter().any(|p| p.holed) {
        return Ok(());
    }
    let entangled = entangled_holed(&polygons);
    let mut chosen: Vec<usize> = entangled.iter().map(|&i| polygons[i].polygon).collect();
    chosen.sort_unstable();
    chosen.dedup();
    if chosen.is_empty() {
        return Ok(());
    }
    // The chosen polygons' runs of rings, in ring order, and the rest.
    let mut rest = Vec::with_capacity(op.rings.len());
    let mut members: Vec<(usize, Vec<GridRing>)> = Vec::new();
    for ring in std::mem::take(&mut op.rings) {
        if chosen.binary_search(&ring.polygon).is_err() {
            rest.push(ring);
            continue;
        }
        match members.last_mut() {
            Some((p, rings)) if *p == ring.polygon => rings.push(ring),
            _ => members.push((ring.polygon, vec![ring])),
        }
    }
    let boxes: Vec<[i64; 4]> = members.iter().map(|(_, rings)| box_of(rings)).collect();
    let (axis, batches) = [0, 1]
        .into_iter()
        .map(|axis| (axis, batches(&boxes, axis)))
        .min_by_key(|(_, b)| b.len())
        .ok_or_else(|| GeomError::Internal("no axis".into()))?;
    let mut regions: Vec<Vec<Vec<Vec<crate::grid::Point>>>> = vec![Vec::new(); members.len()];
    let mut taken: Vec<Option<Vec<GridRing>>> = members.into_iter().map(|(_, r)| Some(r)).collect();
    let polygon_of: Vec<usize> = taken
        .iter()
        .map(|r| r.as_ref().and_then(|r| r.first()).map_or(0, |r| r.polygon))
        .collect();
    for batch in batches {
        let mut rings = Vec::new();
        for &m in &batch {
            rings.extend(taken[m].take().into_iter().flatten());
        }
        let alone = GridOperand {
            rings,
            fill: None,
            valid: false,
        };
        for polygon in overlay_grid(BoolOp::Union, [alone, GridOperand::default()])? {
            let first = polygon
                .first()
                .and_then(|shell| shell.first())
                .ok_or_else(|| GeomError::Internal("an empty polygon in a region".into()))?;
            let at = if axis == 0 { first.x } else { first.y };
            // The batch's extents are apart and sorted: the last one starting at or
            // before `at` is the only one that can hold it.
            let k = batch.partition_point(|&m| boxes[m][axis] <= at);
            let owner = k
                .checked_sub(1)
                .map(|k| batch[k])
                .filter(|&m| at <= boxes[m][axis + 2])
                .ok_or_else(|| GeomError::Internal("a region outside its polygon's box".into()))?;
            regions[owner].push(polygon);
        }
    }
    // Each polygon's region in the order the polygons came; the input polygon's index
    // stays, for messages.
    for (m, region) in regions.into_iter().enumerate() {
        for rings in region {
            rest.extend(rings.into_iter().enumerate().map(|(ring, pts)| GridRing {
                pts,
                polygon: polygon_of[m],
                ring,
                oriented: true,
            }));
        }
    }
    op.rings = rest;
    Ok(())
}

/// The box of some rings.
fn box_of(rings: &[GridRing]) -> [i64; 4] {
    rings
        .iter()
        .flat_map(|r| r.pts.iter())
        .fold([i64::MAX, i64::MAX, i64::MIN, i64::MIN], |b, p| {
            [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)]
        })
}

/// Each run of consecutive rings with one polygon number, its box, and whether it has
/// more than one ring.
fn polygon_boxes(rings: &[GridRing]) -> Vec<PolygonBox> {
    let mut out: Vec<PolygonBox> = Vec::new();
    for r in rings {
        let b = box_of(std::slice::from_ref(r));
        match out.last_mut() {
            Some(last) if last.polygon == r.polygon => {
                let l = &mut last.bounds;
                *l = [
                    l[0].min(b[0]),
                    l[1].min(b[1]),
                    l[2].max(b[2]),
                    l[3].max(b[3]),
                ];
                last.holed = true;
            }
            _ => out.push(PolygonBox {
                polygon: r.polygon,
                bounds: b,
                holed: false,
            }),
        }
    }
    out
}

/// The polygons with holes (indices into `polygons`) whose box meets another's: a sweep
/// over x in which a polygon with holes is compared with every box still open, and any
/// other only with the open boxes of polygons with holes (the only pairs that matter).
/// Closed boxes leave the open lists when a list has doubled since it was last pruned,
/// so pruning costs as much as the pushes did.
fn entangled_holed(polygons: &[PolygonBox]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..polygons.len()).collect();
    order.sort_unstable_by_key(|&i| polygons[i].bounds[0]);
    let mut entangled = vec![false; polygons.len()];
    let mut open_all = OpenBoxes::default();
    let mut open_holed = OpenBoxes::default();
    for &i in &order {
        let b = polygons[i].bounds;
        let meets = |j: usize| {
            let c = polygons[j].bounds;
            c[2] >= b[0] && c[1] <= b[3] && b[1] <= c[3]
        };
        for &j in &open_holed.boxes {
            if meets(j) {
                entangled[j] = true;
                entangled[i] |= polygons[i].holed;
            }
        }
        if polygons[i].holed && !entangled[i] {
            entangled[i] = open_all.boxes.iter().any(|&j| meets(j));
        }
        open_all.push(i, b[0], polygons);
        if polygons[i].holed {
            open_holed.push(i, b[0], polygons);
        }
    }
    (0..polygons.len())
        .filter(|&i| entangled[i] && polygons[i].holed)
        .collect()
}

/// The boxes a sweep over x may still meet (and some it can no longer: see
/// [`entangled_holed`]).
#[derive(Debug, Default)]
struct OpenBoxes {
    boxes: Vec<usize>,
    kept: usize,
}

impl OpenBoxes {
    fn push(&mut self, i: usize, x: i64, polygons: &[PolygonBox]) {
        if self.boxes.len() >= 2 * self.kept + 16 {
            self.boxes.retain(|&j| polygons[j].bounds[2] >= x);
            self.kept = self.boxes.len();
        }
        self.boxes.push(i);
    }
}

/// The members (indices into `boxes`) in batches whose extents along `axis` are apart,
/// each batch sorted by the extents' start: the interval partitioning of the extents.
fn batches(boxes: &[[i64; 4]], axis: usize) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_unstable_by_key(|&i| boxes[i][axis]);
    let mut ends: BinaryHeap<Reverse<(i64, usize)>> = BinaryHeap::new();
    let mut out: Vec<Vec<usize>> = Vec::new();
    for i in order {
        let batch = match ends.peek() {
            Some(&Reverse((end, b))) if end < boxes[i][axis] => {
                ends.pop();
                b
            }
            _ => {
                out.push(Vec::new());
                out.len() - 1
            }
        };
        out[batch].push(i);
        ends.push(Reverse((boxes[i][axis + 2], batch)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Point;

    fn square(x: i64, y: i64, side: i64, clockwise: bool) -> Vec<Point> {
        let mut pts = vec![
            Point { x, y },
            Point { x: x + side, y },
            Point {
                x: x + side,
                y: y + side,
            },
            Point { x, y: y + side },
        ];
        if clockwise {
            pts.reverse();
        }
        pts
    }

    fn ring(pts: Vec<Point>, polygon: usize, ring: usize) -> GridRing {
        GridRing {
            pts,
            polygon,
            ring,
            oriented: false,
        }
    }

    /// A row of `n` unit cells of side 10 sharing edges, every `holed`-th with a hole.
    fn row(n: usize, holed: usize) -> GridOperand {
        let mut rings = Vec::new();
        for k in 0..n {
            let x = 10 * k as i64;
            rings.push(ring(square(x, 0, 10, false), k, 0));
            if k % holed == 0 {
                rings.push(ring(square(x + 3, 3, 4, true), k, 1));
            }
        }
        GridOperand {
            rings,
            fill: None,
            valid: false,
        }
    }

    #[test]
    fn batches_hold_extents_apart_and_are_as_few_as_the_deepest_overlap() {
        let boxes = [[0, 0, 10, 1], [5, 0, 15, 1], [11, 0, 20, 1], [16, 0, 30, 1]];
        let found = batches(&boxes, 0);
        assert_eq!(found, vec![vec![0, 2], vec![1, 3]]);
        // touching extents are not apart
        let touching = [[0, 0, 10, 1], [10, 0, 20, 1]];
        assert_eq!(batches(&touching, 0).len(), 2);
    }

    #[test]
    fn only_holed_polygons_whose_box_meets_another_are_chosen() {
        let mut op = row(6, 2); // holes in cells 0, 2, 4; all cells touch a neighbour
        op.rings.push(ring(square(1000, 1000, 10, false), 6, 0));
        op.rings.push(ring(square(1003, 1003, 4, true), 6, 1)); // alone in its box
        let polygons = polygon_boxes(&op.rings);
        let chosen: Vec<usize> = entangled_holed(&polygons)
            .into_iter()
            .map(|i| polygons[i].polygon)
            .collect();
        assert_eq!(chosen, vec![0, 2, 4]);
    }

    #[test]
    fn replaced_polygons_keep_their_numbers_and_their_region() {
        let mut op = row(9, 2);
        normalize_entangled_polygons(&mut op).unwrap();
        // the plain cells as they were, then each holed cell's region: a shell and its
        // hole, oriented, with the cell's polygon number
        let replaced: Vec<(usize, usize, bool)> = op
            .rings
            .iter()
            .map(|r| (r.polygon, r.ring, r.oriented))
            .collect();
        let mut expected: Vec<(usize, usize, bool)> =
            [1, 3, 5, 7].iter().map(|&p| (p, 0, false)).collect();
        for p in [0, 2, 4, 6, 8] {
            expected.extend([(p, 0, true), (p, 1, true)]);
        }
        assert_eq!(replaced, expected);
        for r in op.rings.iter().filter(|r| r.oriented) {
            let b = box_of(std::slice::from_ref(r));
            let x = 10 * r.polygon as i64;
            assert!(
                b[0] >= x && b[2] <= x + 10,
                "ring of {} at {b:?}",
                r.polygon
            );
        }
    }

    #[test]
    fn a_stray_hole_is_resolved_in_its_batch() {
        // cell 0's second hole lies outside its shell, over cell 1: alone, polygon 0's
        // region is its shell minus its first hole, so the stray one must not come back
        let mut op = row(2, 5);
        op.rings.insert(1, ring(square(13, 3, 4, true), 0, 1));
        normalize_entangled_polygons(&mut op).unwrap();
        let of_0: Vec<&GridRing> = op.rings.iter().filter(|r| r.polygon == 0).collect();
        assert_eq!(of_0.len(), 2, "the shell and the hole inside it");
        assert!(of_0
            .iter()
            .all(|r| r.oriented && box_of(std::slice::from_ref(*r))[2] <= 10));
        assert_eq!(box_of(&op.rings[..1]), [10, 0, 20, 10]);
    }
}
