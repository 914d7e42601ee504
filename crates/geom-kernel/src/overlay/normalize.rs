//! Normalization: the parts of polygon structure that summed windings cannot take as
//! given, replaced by their own region before the overlay.
//!
//! Polygon structure means "shell minus holes, parts unioned"; the classification sweep
//! sums windings, which says the same only while every ring is simple and every hole
//! lies inside its shell and outside the other holes. The two steps here restore that
//! where it may fail: a polygon with holes whose box meets another polygon's box, and a
//! ring the noder found crossing or touching itself, are each replaced by the kernel's
//! answer for them alone (an overlay of their own, through [`overlay_grid`]). The rings
//! that replace them are simple and oriented (`oriented: true`) and keep the input's
//! polygon and ring index.

use super::operand::{GridOperand, GridRing};
use super::pipeline::overlay_grid;
use crate::error::Result;
use crate::{BoolOp, FillRule};

/// Replaces the rings of polygon structure that cross or touch themselves with the
/// rings of their own non-zero region (reversed for a hole), which are simple and
/// oriented. `tags` number the rings of both operands in order.
pub(super) fn normalize_rings(ops: &mut [GridOperand; 2], tags: &[u32]) -> Result<()> {
    let first_b = ops[0].rings.len() as u32;
    for (k, op) in ops.iter_mut().enumerate() {
        let base = if k == 0 { 0 } else { first_b };
        let mine: Vec<usize> = tags
            .iter()
            .filter(|&&t| t >= base && (t - base) < op.rings.len() as u32)
            .map(|&t| (t - base) as usize)
            .collect();
        if mine.is_empty() {
            continue;
        }
        let mut replaced = vec![false; op.rings.len()];
        let mut extra = Vec::new();
        for i in mine {
            let ring = &op.rings[i];
            let alone = GridOperand {
                rings: vec![GridRing {
                    oriented: true,
                    ..ring.clone()
                }],
                fill: Some(FillRule::NonZero),
                valid: false,
            };
            let region = overlay_grid(BoolOp::Union, [alone, GridOperand::default()])?;
            let hole = ring.ring != 0;
            for mut pts in region.into_iter().flatten() {
                if hole {
                    pts.reverse();
                }
                extra.push(GridRing {
                    pts,
                    polygon: ring.polygon,
                    ring: ring.ring,
                    oriented: true,
                });
            }
            replaced[i] = true;
        }
        let mut keep = replaced.iter().map(|r| !r);
        op.rings.retain(|_| keep.next().unwrap_or(true));
        op.rings.extend(extra);
    }
    Ok(())
}

/// Replaces each polygon with holes whose box meets another polygon's box by its own
/// region (the kernel's answer for it alone).
///
/// Summed windings are exact for polygon structure only while every hole lies inside its
/// shell and outside the other holes; a stray hole (outside its shell, or inside another
/// hole) would otherwise cancel another polygon's cover. It can only do so where another
/// polygon's box reaches, so a polygon alone in its box is left as it is, and the common
/// case — parts apart — costs one sweep over polygon boxes.
pub(super) fn normalize_entangled_polygons(op: &mut GridOperand) -> Result<()> {
    let mut polygons: Vec<(usize, [i64; 4], bool)> = Vec::new();
    for r in &op.rings {
        let b = r
            .pts
            .iter()
            .fold([i64::MAX, i64::MAX, i64::MIN, i64::MIN], |b, p| {
                [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)]
            });
        match polygons.last_mut() {
            Some(last) if last.0 == r.polygon => {
                let l = &mut last.1;
                *l = [
                    l[0].min(b[0]),
                    l[1].min(b[1]),
                    l[2].max(b[2]),
                    l[3].max(b[3]),
                ];
                last.2 = true;
            }
            _ => polygons.push((r.polygon, b, false)),
        }
    }
    if polygons.len() < 2 || !polygons.iter().any(|p| p.2) {
        return Ok(());
    }
    // Boxes that meet another box: a sweep over x.
    let mut order: Vec<usize> = (0..polygons.len()).collect();
    order.sort_unstable_by_key(|&i| polygons[i].1[0]);
    let mut entangled = vec![false; polygons.len()];
    let mut active: Vec<usize> = Vec::new();
    for &i in &order {
        let b = polygons[i].1;
        active.retain(|&j| polygons[j].1[2] >= b[0]);
        for &j in &active {
            let c = polygons[j].1;
            if c[1] <= b[3] && b[1] <= c[3] {
                entangled[i] = true;
                entangled[j] = true;
            }
        }
        active.push(i);
    }
    let chosen: Vec<usize> = (0..polygons.len())
        .filter(|&i| entangled[i] && polygons[i].2)
        .map(|i| polygons[i].0)
        .collect();
    if chosen.is_empty() {
        return Ok(());
    }
    let mut rest = Vec::with_capacity(op.rings.len());
    let mut replaced = Vec::new();
    let mut current: Option<(usize, Vec<GridRing>)> = None;
    let flush = |current: &mut Option<(usize, Vec<GridRing>)>,
                 replaced: &mut Vec<GridRing>|
     -> Result<()> {
        if let Some((polygon, rings)) = current.take() {
            let alone = GridOperand {
                rings,
                fill: None,
                valid: false,
            };
            let region = overlay_grid(BoolOp::Union, [alone, GridOperand::default()])?;
            for rings in region {
                // The input polygon's index stays, for messages.
                replaced.extend(rings.into_iter().enumerate().map(|(ring, pts)| GridRing {
                    pts,
                    polygon,
                    ring,
                    oriented: true,
                }));
            }
        }
        Ok(())
    };
    for ring in std::mem::take(&mut op.rings) {
        if chosen.binary_search(&ring.polygon).is_ok() {
            match &mut current {
                Some((p, rings)) if *p == ring.polygon => rings.push(ring),
                _ => {
                    flush(&mut current, &mut replaced)?;
                    current = Some((ring.polygon, vec![ring]));
                }
            }
        } else {
            rest.push(ring);
        }
    }
    flush(&mut current, &mut replaced)?;
    rest.extend(replaced);
    op.rings = rest;
    Ok(())
}
