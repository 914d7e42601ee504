//! Normalization: the parts of polygon structure that summed windings cannot take as
//! given, replaced by their own region before the overlay.
//!
//! Polygon structure means "shell minus holes, parts unioned"; the classification sweep
//! sums windings, which says the same only while every ring is simple and every hole
//! lies inside its shell and outside the other holes. Two steps restore that where it
//! may fail: a polygon with holes whose box meets another polygon's box
//! ([`super::entangled`]), and a ring the noder found crossing or touching itself (here),
//! are replaced by the kernel's answer for them alone (an overlay of their own, through
//! [`overlay_grid`]). The rings that replace them are simple and oriented
//! (`oriented: true`) and keep the input's polygon and ring index.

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
