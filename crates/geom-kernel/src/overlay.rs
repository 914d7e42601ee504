//! The pipeline: grid conversion, orientation fixing, split, overlap, classification,
//! selection per operation and ring assembly.

use crate::assemble::{assemble, Edge, GridPolygons};
use crate::classify::{classify, EdgeClass};
use crate::error::{ErrorKind, GeomError, Location, Result};
use crate::grid::{Grid, Point, MAX_COORD};
use crate::noding::{node_rings, RingInput};
use crate::orient::{fix_orientation, Role};
use crate::shape::{MultiPolygon, RingsView};
use crate::{BoolOp, FillRule};

/// One ring on the grid, with where it came from.
#[derive(Debug, Clone)]
pub(crate) struct GridRing {
    pub pts: Vec<Point>,
    pub polygon: usize,
    pub ring: usize,
    /// Already in the orientation convention and simple (from the kernel itself).
    pub oriented: bool,
}

/// An operand on the grid.
#[derive(Debug, Clone, Default)]
pub(crate) struct GridOperand {
    pub rings: Vec<GridRing>,
    pub fill: Option<FillRule>,
    /// Produced by the kernel: simple rings, fixed orientation, polygon structure.
    pub valid: bool,
}

impl GridOperand {
    /// A kernel result as an operand of a further operation.
    pub fn from_polygons(polys: GridPolygons) -> GridOperand {
        let rings = polys
            .into_iter()
            .enumerate()
            .flat_map(|(p, rings)| {
                rings.into_iter().enumerate().map(move |(r, pts)| GridRing {
                    pts,
                    polygon: p,
                    ring: r,
                    oriented: true,
                })
            })
            .collect();
        GridOperand {
            rings,
            fill: None,
            valid: true,
        }
    }
}

/// The largest finite absolute x and y coordinates of an operand (what the grid must hold).
pub(crate) fn max_abs(view: &RingsView<'_>) -> (f64, f64) {
    let big = |m: f64, v: f64| if v.is_finite() { m.max(v.abs()) } else { m };
    // Four independent running maxima: one would make every step wait for the last
    // (this pass reads every coordinate before anything else can start).
    let mut m = [0.0f64; 8];
    let mut quads = view.coords.chunks_exact(4);
    for q in &mut quads {
        for (k, &[x, y]) in q.iter().enumerate() {
            m[2 * k] = big(m[2 * k], x);
            m[2 * k + 1] = big(m[2 * k + 1], y);
        }
    }
    for &[x, y] in quads.remainder() {
        m[0] = big(m[0], x);
        m[1] = big(m[1], y);
    }
    (
        m[0].max(m[2]).max(m[4]).max(m[6]),
        m[1].max(m[3]).max(m[5]).max(m[7]),
    )
}

/// Converts an operand to the grid. Consecutive repeated points (and the closing point)
/// are removed; rings with fewer than three distinct points, or all on one line, bound
/// nothing and are left out, and their locations returned so the caller can say so.
/// Under polygon structure the holes of a polygon whose shell is degenerate go too.
pub(crate) fn to_grid(
    view: &RingsView<'_>,
    operand: usize,
    fill: Option<FillRule>,
    grid: &Grid,
) -> Result<(GridOperand, Vec<Location>)> {
    let mut rings = Vec::new();
    let mut degenerate = Vec::new();
    let mut empty_shell: Option<usize> = None;
    for (polygon, ring, coords) in view.rings(operand)? {
        let here = Location::ring(operand, polygon, ring);
        // One branch-free pass (every coordinate snapped, validity gathered), then the
        // consecutive repeats dropped; only a ring with a bad coordinate is read again,
        // to say which vertex.
        let mut ok = true;
        let mut pts: Vec<Point> = coords
            .iter()
            .map(|&[x, y]| {
                let ((gx, ok_x), (gy, ok_y)) = grid.snap(x, y);
                ok &= ok_x & ok_y;
                Point { x: gx, y: gy }
            })
            .collect();
        if !ok {
            return Err(bad_coordinate(coords, here, grid));
        }
        pts.dedup();
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        if distinct_at_least_three(&pts) {
            // Under polygon structure a polygon whose shell bounds nothing is empty: its
            // holes must not subtract from other polygons.
            if fill.is_none() && ring > 0 && empty_shell == Some(polygon) {
                continue;
            }
            rings.push(GridRing {
                pts,
                polygon,
                ring,
                oriented: false,
            });
        } else {
            if ring == 0 {
                empty_shell = Some(polygon);
            }
            degenerate.push(here);
        }
    }
    Ok((
        GridOperand {
            rings,
            fill,
            valid: false,
        },
        degenerate,
    ))
}

/// The error for the first coordinate of a ring that is not finite or not on the grid.
fn bad_coordinate(coords: &[[f64; 2]], here: Location, grid: &Grid) -> GeomError {
    for (v, &[x, y]) in coords.iter().enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            return GeomError::invalid(
                ErrorKind::NonFinite,
                here.with_vertex(v),
                format!("non-finite coordinate ({}, {})", show(x), show(y)),
            );
        }
        if grid.to_grid(x, y).is_none() {
            return GeomError::invalid(
                ErrorKind::TooLarge,
                here.with_vertex(v),
                format!(
                    "coordinate ({}, {}) is too large for the grid: at most {} units of {:e} from the origin",
                    show(x),
                    show(y),
                    MAX_COORD,
                    grid.unit()
                ),
            );
        }
    }
    GeomError::Internal("a coordinate was refused but none is bad".into())
}

/// Whether a ring (consecutive repeats removed) bounds anything: at least three distinct
/// points, not all on one line. A ring that fails bounds no area under any fill rule.
/// A coordinate as people read it: positional in the usual range, exponent notation
/// beyond it (Rust's `{}` would print 1e-300 with 300 zeros), as Python's `repr` does.
pub(crate) fn show(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn distinct_at_least_three(pts: &[Point]) -> bool {
    if pts.len() < 3 {
        return false;
    }
    let p0 = pts[0];
    // Two distinct points only (they may alternate) or all on one line: degenerate.
    let Some(&p1) = pts.iter().find(|&&p| p != p0) else {
        return false;
    };
    pts.iter()
        .any(|&p| crate::predicates::orient(p0, p1, p) != std::cmp::Ordering::Equal)
}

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

/// Replaces the rings of polygon structure that cross or touch themselves with the
/// rings of their own non-zero region (reversed for a hole), which are simple and
/// oriented. `tags` number the rings of both operands in order.
fn normalize_rings(ops: &mut [GridOperand; 2], tags: &[u32]) -> Result<()> {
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
fn normalize_entangled_polygons(op: &mut GridOperand) -> Result<()> {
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

/// Step 5a, selection: whether the result lies on the left (`Some(true)`) or the right
/// (`Some(false)`) of a segment of class `c`, or on neither or both (`None`: not kept).
///
/// This one rule is the selection table of docs/algorithm.md (step 5): for a fragment of A (A's bits differ across
/// it) that B leaves uniform, union keeps it when B is outside, intersection when B is
/// inside, difference when B is outside, xor always — reversed where B is inside, since
/// the result then lies on A's outer side; for a shared fragment the bits of both
/// change and the same rule keeps shared-same for union and intersection and
/// shared-opposite for difference.
pub(crate) fn select(op: BoolOp, c: EdgeClass) -> Option<bool> {
    let (la, lb) = c.left();
    let (ra, rb) = c.right();
    let (left, right) = (op.keeps(la, lb), op.keeps(ra, rb));
    (left != right).then_some(left)
}

/// Converts grid polygons to the flat `f64` layout.
pub(crate) fn to_multipolygon(polys: &GridPolygons, grid: &Grid) -> MultiPolygon {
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
    let max = polys.iter().flatten().flatten().fold(0u64, |m, p| {
        m.max(p.x.unsigned_abs()).max(p.y.unsigned_abs())
    });
    let image = to_multipolygon(polys, grid);
    if grid.is_exact(max) {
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
