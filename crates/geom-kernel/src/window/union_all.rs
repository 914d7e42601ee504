//! `union_all` through the window: small parts inside a huge part's box.
//!
//! `union_all` computes all its operands' polygons in one overlay, on one grid fitted to
//! everything, so a unit square inside a triangle reaching `1e300` collapses (the box-apart
//! groups of [`crate::focus`] do not help: the square's box is inside the triangle's). The
//! steps:
//!
//! 1. The polygons are split by scale: *small* ones, for which the grid fitted to
//!    everything is coarse ([`super::pays`], as for the pairwise window: its unit over
//!    `2^-20` of the polygon's box's larger side), and the *huge* rest. With none of
//!    either, nothing changes. An operand under an explicit fill rule, whose rings are
//!    not independent polygons, is replaced by its region first, computed on its own grid
//!    (as the one grid too computes such an operand on its own before the union).
//! 2. `H`, the union of the huge polygons, and `S`, that of the small ones, are computed
//!    apart, each by `union_all` itself on the polygons it has (so on its own grid, its
//!    own groups and, where `S` mixes scales again, its own windows).
//! 3. `S`'s polygons are split into clusters whose boxes are apart ([`crate::focus::apart`]),
//!    and each is added to the answer, starting from `H`, through the pairwise window
//!    around the cluster, the largest cluster first (past [`MOST_WINDOWS`] clusters, all of
//!    `S` goes in one window).
//!
//! A cluster that the grid of the answer so far and it fits well enough (no window pays)
//! is added by the ordinary union. A window that does not go through (a splice that does
//! not close, an answer the exact validator refuses) or an added ring that bounds nothing
//! on the window's grid leaves the whole `union_all` to the one-grid path.
//!
//! # Why the answer is the union
//! Union is associative and commutative: `∪ all = H ∪ S = (…((H ∪ C_1) ∪ C_2) … ∪ C_k)`
//! for the clusters `C_i`, which partition `S`'s polygons. Each step is the pairwise
//! window's union of a valid answer `R` (the kernel's own output: rings as given by it,
//! shells counter-clockwise, its holes after them) with `C_i`, whose proof is in the
//! parent module: outside the window `D_i` the answer is `R` bit for bit, inside it is
//! computed on `D_i`'s grid.
//!
//! # Error
//! - Outside every `D_i` the answer is `H`: the huge polygons' vertices and edges as
//!   `H`'s own computation gave them (input vertices bit for bit, crossings among huge
//!   polygons rounded on their grid, as the one-grid path would).
//! - `S` is computed on grids fitted to the small polygons (or finer, by its groups), so
//!   its crossings are within an ulp of its own coordinates; its vertices come back as
//!   sent.
//! - Inside `D_i`, the step's error is the pairwise window's: crossings with `R` within a
//!   few ulps of `m_i`, `C_i`'s largest coordinate; `R`'s and `C_i`'s vertices are inputs
//!   of the step, given back as they are. A later step `j` recomputes only inside `D_j`,
//!   around a cluster no larger (the order), so what an earlier step put there lies within
//!   `D_j`'s coordinates and keeps its vertices; the clusters are box-apart parts of one
//!   union, so they never cross one another and no step makes a crossing among them.
//!
//! So near every small part the error is a few ulps of its cluster's coordinates, where
//! the one grid would have `2^-60` of the largest coordinate of all.

use super::{pays, region_of, through, view};
use crate::focus::{apart, box_of, Bounds, Extent, Group, OwnedRings, Part};
use crate::layout::{MultiPolygon, RingsView};
use crate::{BoolOp, Location, Operand, Options, Output, Result};

/// The most clusters added one window each; past it, one window holds all of `S` (each
/// step reads the whole answer so far: cut, splice and exact validation).
const MOST_WINDOWS: usize = 16;

/// The union of `operands` through windows around its small polygons (see the module
/// documentation), or `None` when it does not apply or does not go through. `extent`
/// holds the operands' polygon boxes (their offsets checked).
pub(crate) fn union_all_windowed(
    operands: &[Operand<'_>],
    extent: &Extent,
) -> Result<Option<Output>> {
    let Some((huge, small)) = by_scale(operands, extent) else {
        return Ok(None);
    };
    if operands.iter().all(|o| o.fill.is_none()) {
        return scales_apart(operands, &huge, &small);
    }
    // Operands under a fill rule: each one's region first (on its own grid, as the one
    // grid takes such an operand on its own too), then polygon structure.
    let regions = operands
        .iter()
        .map(|o| o.fill.map(|_| region_of(o)).transpose())
        .collect::<Result<Vec<Option<Output>>>>()?;
    let normal: Vec<Operand<'_>> = operands
        .iter()
        .zip(&regions)
        .map(|(o, region)| {
            region
                .as_ref()
                .map_or(*o, |r| Operand::new(view(&r.polygons)))
        })
        .collect();
    let views: Vec<RingsView<'_>> = normal.iter().map(|o| o.rings).collect();
    let Some((huge, small)) = Extent::of(&views).and_then(|e| by_scale(&normal, &e)) else {
        return Ok(None);
    };
    let Some(mut out) = scales_apart(&normal, &huge, &small)? else {
        return Ok(None);
    };
    // A ring of a region is no input ring: one dropped later has no location to report.
    if out
        .degenerate
        .iter()
        .any(|here| regions[here.operand].is_some())
    {
        return Ok(None);
    }
    for (k, region) in regions.iter().enumerate() {
        let dropped = region.iter().flat_map(|r| &r.degenerate);
        out.degenerate
            .extend(dropped.map(|&here| Location { operand: k, ..here }));
    }
    out.degenerate
        .sort_by_key(|l| (l.operand, l.polygon, l.ring, l.vertex));
    Ok(Some(out))
}

/// The operands' huge and small polygons (step 1), `None` unless there are both.
fn by_scale(operands: &[Operand<'_>], extent: &Extent) -> Option<(Group, Group)> {
    let whole = extent.grid();
    let none = Group {
        polygons: vec![Vec::new(); operands.len()],
    };
    let (mut huge, mut small) = (none.clone(), none);
    for part in &extent.parts {
        let side = if pays(&part.bounds, &whole) {
            &mut small
        } else {
            &mut huge
        };
        side.polygons[part.operand].push(part.polygon);
    }
    let has = |g: &Group| g.polygons.iter().any(|p| !p.is_empty());
    (has(&small) && has(&huge)).then_some((huge, small))
}

/// Steps 2 and 3 on operands of polygon structure.
fn scales_apart(operands: &[Operand<'_>], huge: &Group, small: &Group) -> Result<Option<Output>> {
    let (huge, small) = (union_of(operands, huge)?, union_of(operands, small)?);
    let mut degenerate = huge.degenerate;
    degenerate.extend(small.degenerate);
    degenerate.sort_by_key(|l| (l.operand, l.polygon, l.ring, l.vertex));
    let mut grid_unit = huge.grid_unit.max(small.grid_unit);
    let mut answer = huge.polygons;
    for cluster in clusters(&small.polygons) {
        let Some(out) = joined(&answer, &cluster)? else {
            return Ok(None);
        };
        grid_unit = grid_unit.max(out.grid_unit);
        answer = out.polygons;
    }
    Ok(Some(Output {
        polygons: answer,
        grid_unit,
        degenerate,
    }))
}

/// The union of the polygons of `group`, its dropped rings located in `operands`.
fn union_of(operands: &[Operand<'_>], group: &Group) -> Result<Output> {
    let rings = group.select(operands);
    let parts: Vec<Operand<'_>> = rings.iter().map(|r| Operand::new(r.view())).collect();
    let mut out = crate::union_all(&parts, &Options::default())?;
    for here in &mut out.degenerate {
        *here = group.locate(*here);
    }
    Ok(out)
}

/// A cluster of `S`: some of its polygons, and their box.
struct Cluster {
    rings: OwnedRings,
    bounds: Bounds,
}

/// `small`'s polygons in clusters whose boxes are apart, the largest first; all in one
/// when there are more than [`MOST_WINDOWS`].
fn clusters(small: &MultiPolygon) -> Vec<Cluster> {
    let rings = view(small);
    let parts: Vec<Part> = (0..small.len())
        .filter_map(|p| {
            let shell = small.polygon(p).into_iter().next()?;
            Some(Part {
                operand: 0,
                polygon: p,
                bounds: Bounds::of(&RingsView {
                    coords: shell,
                    ring_offsets: &[],
                    polygon_offsets: &[],
                })?,
            })
        })
        .collect();
    let mut groups = apart(parts);
    if groups.len() > MOST_WINDOWS {
        groups = vec![groups.concat()];
    }
    let side = |b: &Bounds| (b.x1 - b.x0).max(b.y1 - b.y0);
    let mut out: Vec<Cluster> = groups
        .into_iter()
        .filter(|g| !g.is_empty())
        .map(|g| {
            let mut polygons: Vec<usize> = g.iter().map(|p| p.polygon).collect();
            polygons.sort_unstable();
            Cluster {
                rings: crate::focus::select(&rings, &polygons),
                bounds: box_of(&g),
            }
        })
        .collect();
    out.sort_by(|a, b| side(&b.bounds).total_cmp(&side(&a.bounds)));
    out
}

/// `answer ∪ cluster`, through the window around the cluster where it pays, or `None`
/// when the window does not go through or a ring of the cluster bounds nothing.
fn joined(answer: &MultiPolygon, cluster: &Cluster) -> Result<Option<Output>> {
    let operands = [
        Operand::new(view(answer)),
        Operand::new(cluster.rings.view()),
    ];
    let whole = match Bounds::of(&operands[0].rings) {
        Some(b) => b.union(&cluster.bounds).grid(),
        None => cluster.bounds.grid(),
    };
    let outs = if !answer.is_empty() && pays(&cluster.bounds, &whole) {
        match through(&[BoolOp::Union], &operands, 1, &cluster.bounds)? {
            Some(outs) => outs,
            None => return Ok(None),
        }
    } else {
        crate::boolean_many(
            &[BoolOp::Union],
            &operands[0],
            &operands[1],
            &Options::default(),
        )?
    };
    Ok(outs.into_iter().next().filter(|o| o.degenerate.is_empty()))
}

#[cfg(test)]
mod tests {
    use crate::focus::Extent;
    use crate::window::tests::{ring, square};
    use crate::{union_all, FillRule, MultiPolygon, Operand, Options, RingsView};

    const BIG: f64 = 1e300;

    fn triangle() -> Vec<[f64; 2]> {
        vec![[0.0, 0.0], [BIG, 0.0], [0.0, BIG]]
    }

    fn windowed(operands: &[Operand<'_>]) -> Option<MultiPolygon> {
        let views: Vec<RingsView<'_>> = operands.iter().map(|o| o.rings).collect();
        let extent = Extent::of(&views).unwrap();
        super::union_all_windowed(operands, &extent)
            .unwrap()
            .map(|out| out.polygons)
    }

    #[test]
    fn squares_across_the_huge_edge_are_spliced_into_it_one_window_each() {
        let (t, a, b) = (
            triangle(),
            square(1.0, -1.0, 2.0, 1.0),
            square(5.0, -1.0, 6.0, 1.0),
        );
        let inside = square(2.0, 2.0, 3.0, 3.0);
        let operands = [ring(&a), ring(&t), ring(&inside), ring(&b)];
        let out = union_all(&operands, &Options::default()).unwrap();
        assert_eq!(out.polygons.len(), 1);
        let want = [
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, -1.0],
            [2.0, -1.0],
            [2.0, 0.0],
            [5.0, 0.0],
            [5.0, -1.0],
            [6.0, -1.0],
            [6.0, 0.0],
            [BIG, 0.0],
            [0.0, BIG],
        ];
        let got = out.polygons.polygon(0)[0].to_vec();
        let start = got.iter().position(|&p| p == [0.0, 0.0]).unwrap();
        let rotated: Vec<[f64; 2]> = (0..got.len())
            .map(|k| got[(start + k) % got.len()])
            .collect();
        assert_eq!(rotated, want);
        assert!(out.degenerate.is_empty());
    }

    #[test]
    fn fill_rules_and_scales_alike() {
        let (t, a) = (triangle(), square(1.0, -1.0, 2.0, 1.0));
        assert!(windowed(&[ring(&t), ring(&a)]).is_some());
        // under a fill rule: the square's region first, then the same answer
        let filled = ring(&a).with_fill(Some(FillRule::NonZero));
        assert_eq!(
            windowed(&[ring(&t), filled]),
            windowed(&[ring(&t), ring(&a)])
        );
        let negative = ring(&a).with_fill(Some(FillRule::Negative));
        assert!(windowed(&[ring(&t), negative]).is_none(), "nothing small");
        // alike scales: the one grid leaves the unit square 2^50 steps
        let near = square(0.0, 0.0, 1e3, 1e3);
        assert!(windowed(&[ring(&near), ring(&a)]).is_none());
        // only small parts: nothing huge to add them to
        assert!(windowed(&[ring(&a)]).is_none());
    }
}
