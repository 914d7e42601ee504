//! The pipeline on the grid: orientation fixing, noding, classification, selection per
//! operation and ring assembly, for two operands or for the union of many.
//!
//! The invariant: every operand reaching the noder has only rings the summed windings
//! can take as given (see [`super::normalize`]), so the classes the sweep computes are
//! the operands' true insides, and the one selection rule ([`select`]) decides every
//! operation. Whatever is computed once per pair of operands (split, overlap,
//! classification) is shared by every operation asked for.

use super::contained::{settled, Settled};
use super::entangled::normalize_entangled_polygons;
use super::normalize::normalize_rings;
use super::operand::GridOperand;
use super::simple_ring::simple_normal;
use crate::assemble::{assemble, Edge, GridPolygons};
use crate::classify::{classify, EdgeClass};
use crate::error::{GeomError, Result};
use crate::noding::{node_rings, RingInput};
use crate::orient::{fix_orientation, Role};
use crate::BoolOp;

/// Orientation fixing (step 1) in place: shells counter-clockwise, holes clockwise,
/// for the rings of polygon structure not already in the convention.
fn orient_rings(ops: &mut [GridOperand; 2]) {
    for op in ops.iter_mut().filter(|o| o.fill.is_none()) {
        for ring in op.rings.iter_mut().filter(|r| !r.oriented) {
            let role = if ring.ring == 0 {
                Role::Shell
            } else {
                Role::Hole
            };
            fix_orientation(&mut ring.pts, role);
        }
    }
}

/// The rings of both operands as the noder reads them, tagged in order; only rings of
/// polygon structure that may meet themselves are watched.
fn ring_inputs(ops: &[GridOperand; 2]) -> Vec<RingInput<'_>> {
    let mut tag = 0u32;
    let mut out = Vec::with_capacity(ops[0].rings.len() + ops[1].rings.len());
    for (k, op) in ops.iter().enumerate() {
        for ring in &op.rings {
            out.push(RingInput {
                pts: &ring.pts,
                operand: k,
                tag,
                watch: needs_tracking(op) && !ring.oriented,
            });
            tag += 1;
        }
    }
    out
}

/// Whether a ring of polygon structure needs its own non-zero region before the overlay.
fn needs_tracking(op: &GridOperand) -> bool {
    op.fill.is_none() && !op.valid
}

/// The overlay of two operands on the grid: the polygons of `op(a, b)`.
pub(crate) fn overlay_grid(op: BoolOp, ops: [GridOperand; 2]) -> Result<GridPolygons> {
    let mut out = overlay_grid_many(&[op], ops)?;
    out.pop()
        .ok_or_else(|| GeomError::Internal("one result expected".into()))
}

/// Several operations on one pair of operands: orientation, split, overlap and
/// classification are done once, selection and assembly once per operation.
pub(crate) fn overlay_grid_many(
    wanted: &[BoolOp],
    mut ops: [GridOperand; 2],
) -> Result<Vec<GridPolygons>> {
    if let Some(answers) = settled(wanted, &ops) {
        return settled_answers(&answers, ops);
    }
    for o in ops.iter_mut().filter(|o| needs_tracking(o)) {
        normalize_entangled_polygons(o)?;
    }
    // Rings that cross or touch themselves (a vertex visited twice) are found by the
    // noder, which sees every pair of edges that meet.
    orient_rings(&mut ops);
    let track = ops.iter().any(needs_tracking);
    let mut noded = node_rings(&ring_inputs(&ops), track)?;
    if !noded.nonsimple_rings.is_empty() {
        normalize_rings(&mut ops, &noded.nonsimple_rings)?;
        noded = node_rings(&ring_inputs(&ops), false)?;
    }
    let fills = [ops[0].fill, ops[1].fill];
    // The rings live on in the arrangement's chains: free them before assembly.
    drop(ops);
    let arr = &noded.arrangement;
    let (classes, sweep) = classify(arr, fills)?;
    wanted
        .iter()
        .map(|&op| {
            let edges = classes
                .iter()
                .zip(&sweep.ends)
                .enumerate()
                .filter_map(|(i, (&c, &[ia, ib]))| {
                    select(op, c).map(|forward| {
                        let (from_id, to_id) = if forward { (ia, ib) } else { (ib, ia) };
                        Edge {
                            piece: i as u32,
                            forward,
                            from_id,
                            to_id,
                        }
                    })
                })
                .collect();
            assemble(arr, edges, sweep.vertices)
        })
        .collect()
}

/// The answers [`settled`] found without noding: nothing, or an operand's normal form
/// (its overlay alone), each operand's computed at most once.
fn settled_answers(answers: &[Settled], ops: [GridOperand; 2]) -> Result<Vec<GridPolygons>> {
    let mut normal: [Option<GridPolygons>; 2] = [None, None];
    for (k, op) in ops.into_iter().enumerate() {
        if answers.contains(&Settled::Operand(k)) {
            normal[k] = match simple_normal(&op) {
                Some(ring) => Some(ring),
                None => Some(overlay_grid(BoolOp::Union, [op, GridOperand::default()])?),
            };
        }
    }
    Ok(answers
        .iter()
        .map(|answer| match answer {
            Settled::Empty => GridPolygons::default(),
            Settled::Operand(k) => normal[*k].clone().unwrap_or_default(),
        })
        .collect())
}

/// Step 5a, selection: whether the result lies on the left (`Some(true)`) or the right
/// (`Some(false)`) of a segment of class `c`, or on neither or both (`None`: not kept).
///
/// This one rule is the selection table of docs/algorithm.md (step 5): for a fragment of A (A's bits differ across
/// it) that B leaves uniform, union keeps it when B is outside, intersection when B is
/// inside, difference when B is outside, xor always — reversed where B is inside, since
/// the result then lies on A's outer side; for a shared fragment the bits of both
/// change and the same rule keeps shared-same for union and intersection and
/// shared-opposite for difference.
fn select(op: BoolOp, c: EdgeClass) -> Option<bool> {
    let (la, lb) = c.left();
    let (ra, rb) = c.right();
    let (left, right) = (op.keeps(la, lb), op.keeps(ra, rb));
    (left != right).then_some(left)
}

/// Unions operands on the grid in one overlay: every operand's polygons become parts of
/// one operand of polygon structure, which is resolved alone (overlapping parts union;
/// stray holes and self-crossing rings are resolved by the pipeline's own steps).
///
/// One pass computes every crossing once, from the input edges: a pairwise reduction
/// rounds the crossings of one level and re-nodes the rounded edges at the next, so
/// repeated operands came back with extra vertices a rounding apart (a drift that one
/// pass cannot have), and the arrangement is swept once instead of `log k` times.
/// An operand under an explicit fill rule is first resolved alone (its rings mean
/// something only under its own rule); its region then joins as oriented parts.
pub(crate) fn union_all_grid(operands: Vec<GridOperand>) -> Result<GridPolygons> {
    let mut merged = GridOperand::default();
    let mut next_polygon = 0;
    for operand in operands {
        let parts = if operand.fill.is_some() {
            GridOperand::from_polygons(overlay_grid(
                BoolOp::Union,
                [operand, GridOperand::default()],
            )?)
        } else {
            operand
        };
        // Polygon numbers stay increasing and distinct across operands: the entangled
        // test groups rings by them.
        let base = next_polygon;
        for mut ring in parts.rings {
            ring.polygon += base;
            next_polygon = next_polygon.max(ring.polygon + 1);
            merged.rings.push(ring);
        }
    }
    overlay_grid(BoolOp::Union, [merged, GridOperand::default()])
}
