//! Contained operands: an operand whose box no edge of the other comes near lies wholly
//! inside or wholly outside the other, so several operations have their answer without
//! noding the two together.
//!
//! In a layer overlay most pairs are of this kind: a parcel well inside a district meets
//! none of the district's edges, and its intersection with the district is the parcel
//! itself. Noding the pair would cost the district's every edge for each of its
//! parcels; this test costs one pass over the district's edges with integer comparisons.
//!
//! Why the answer is exact: let `E` be the box of the inner operand `s`, grown by
//! [`MARGIN`] grid units. When no edge of the outer operand `o` meets `E` (an edge's box
//! apart from `E` is enough, and is what is tested), every ring of `o` has one winding
//! number over all of `E` (`E` is connected and no ring crosses it), so every point of
//! `E` is inside `o`, or every one is outside, and `s` lies in `E`. The side is read at
//! one vertex of `s` with exact orientations (Sunday's winding-number test): under a fill
//! rule from the summed windings of `o`'s rings; under polygon structure ("shell minus
//! holes, parts unioned", each ring standing for its own non-zero region, as
//! [`super::normalize`] resolves rings that cross themselves) a point is inside when some
//! polygon's shell winds around it and none of its holes do. Then, with `s` the subject
//! `a` or the clip `b`:
//!
//! | `s` in `o` | intersection | union | `a − b`, `s = a` | `a − b`, `s = b` |
//! |---|---|---|---|---|
//! | inside | `s` | `o` | empty | (noded) |
//! | outside | empty | (noded) | `a` | `a` |
//!
//! where an operand stands for its own normal form (its overlay alone). The margin keeps
//! the hot pixels of `o`'s vertices and of rounded crossings among `o`'s own edges (all
//! outside `E`, at least [`MARGIN`] units from `s`) from reaching `s`'s edges, so the
//! normal form of `s` alone is what noding it with `o` would give for those edges.

use std::cmp::Ordering;

use super::operand::GridOperand;
use crate::grid::Point;
use crate::predicates::orient;
use crate::BoolOp;

/// Grid units `s`'s box is grown by before `o`'s edges are tested against it: more than
/// a hot pixel's half unit plus a rounded crossing's half unit.
const MARGIN: i64 = 2;

/// Where the inner operand lies relative to the outer one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Inside,
    Outside,
}

/// What an operation's answer is when one operand is contained (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Settled {
    /// Nothing.
    Empty,
    /// The normal form of operand 0 (`a`) or 1 (`b`).
    Operand(usize),
}

/// The answer of each operation of `wanted` when one operand of `ops` is contained in
/// the other or apart from it, or `None` when that is not shown or some operation needs
/// the two noded together.
pub(super) fn settled(wanted: &[BoolOp], ops: &[GridOperand; 2]) -> Option<Vec<Settled>> {
    for inner in 0..2 {
        let outer = 1 - inner;
        let Some(side) = side_of(&ops[inner], &ops[outer]) else {
            continue;
        };
        let answers: Option<Vec<Settled>> =
            wanted.iter().map(|&op| answer(op, inner, side)).collect();
        if answers.is_some() {
            return answers;
        }
    }
    None
}

/// The table of the module docs: `op` when operand `inner` lies on `side` of the other.
fn answer(op: BoolOp, inner: usize, side: Side) -> Option<Settled> {
    let outer = 1 - inner;
    match (op, side) {
        (BoolOp::Intersection, Side::Inside) => Some(Settled::Operand(inner)),
        (BoolOp::Intersection, Side::Outside) => Some(Settled::Empty),
        (BoolOp::Union, Side::Inside) => Some(Settled::Operand(outer)),
        (BoolOp::Difference, Side::Inside) if inner == 0 => Some(Settled::Empty),
        (BoolOp::Difference, Side::Outside) => Some(Settled::Operand(0)),
        _ => None,
    }
}

/// The side of `outer` that all of `inner` lies on, when no edge of `outer` comes within
/// [`MARGIN`] of `inner`'s box; `None` otherwise (or when `inner` has no ring).
fn side_of(inner: &GridOperand, outer: &GridOperand) -> Option<Side> {
    let first = inner.rings.first()?.pts.first().copied()?;
    let mut b = [first.x, first.y, first.x, first.y];
    for p in inner.rings.iter().flat_map(|r| r.pts.iter()) {
        b = [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)];
    }
    let grown = [
        b[0].saturating_sub(MARGIN),
        b[1].saturating_sub(MARGIN),
        b[2].saturating_add(MARGIN),
        b[3].saturating_add(MARGIN),
    ];
    let mut sum = 0i64;
    // Under polygon structure: the current polygon, whether its shell winds around
    // `first` and whether a hole of it does. Its rings must come shell first, polygon
    // after polygon (as grid conversion gives them); any other order is not read.
    let mut polygon: Option<(usize, bool, bool)> = None;
    let mut covered = false;
    for ring in &outer.rings {
        let w = winding_apart(&ring.pts, first, &grown)?;
        sum += w;
        if outer.fill.is_some() {
            continue;
        }
        match &mut polygon {
            Some((p, _, holed)) if *p == ring.polygon => *holed |= w != 0,
            Some((p, _, _)) if *p > ring.polygon => return None,
            _ if ring.ring != 0 => return None,
            _ => {
                if let Some((_, shell, holed)) = polygon {
                    covered |= shell && !holed;
                }
                polygon = Some((ring.polygon, w != 0, false));
            }
        }
    }
    let inside = match outer.fill {
        Some(rule) => rule.is_inside(i32::try_from(sum).ok()?),
        None => covered || polygon.is_some_and(|(_, shell, holed)| shell && !holed),
    };
    Some(if inside { Side::Inside } else { Side::Outside })
}

/// The winding number of the closed ring `pts` around `q` (Sunday's test, exact), or
/// `None` when an edge's box meets `apart` (the closed box `[x0, y0, x1, y1]`, which
/// holds `q`).
fn winding_apart(pts: &[Point], q: Point, apart: &[i64; 4]) -> Option<i64> {
    let [x0, y0, x1, y1] = *apart;
    let mut w = 0i64;
    let n = pts.len();
    for (i, &a) in pts.iter().enumerate() {
        let b = pts[if i + 1 == n { 0 } else { i + 1 }];
        let (lo_x, hi_x) = if a.x <= b.x { (a.x, b.x) } else { (b.x, a.x) };
        let (lo_y, hi_y) = if a.y <= b.y { (a.y, b.y) } else { (b.y, a.y) };
        if lo_x <= x1 && hi_x >= x0 && lo_y <= y1 && hi_y >= y0 {
            return None;
        }
        // `q` is strictly off every edge (its box is apart from `apart`, which holds q).
        if a.y <= q.y {
            if b.y > q.y && orient(a, b, q) == Ordering::Greater {
                w += 1;
            }
        } else if b.y <= q.y && orient(a, b, q) == Ordering::Less {
            w -= 1;
        }
    }
    Some(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overlay::operand::GridRing;
    use crate::FillRule;

    fn ring(polygon: usize, ring: usize, pts: &[(i64, i64)]) -> GridRing {
        GridRing {
            pts: pts.iter().map(|&(x, y)| Point { x, y }).collect(),
            polygon,
            ring,
            oriented: false,
        }
    }

    fn square(x: i64, y: i64, side: i64) -> Vec<(i64, i64)> {
        vec![(x, y), (x + side, y), (x + side, y + side), (x, y + side)]
    }

    fn operand(rings: Vec<GridRing>, fill: Option<FillRule>) -> GridOperand {
        GridOperand {
            rings,
            fill,
            valid: false,
        }
    }

    #[test]
    fn a_square_deep_inside_is_inside_and_near_the_edge_is_not_shown() {
        let big = operand(vec![ring(0, 0, &square(0, 0, 100))], None);
        let deep = operand(vec![ring(0, 0, &square(10, 10, 5))], None);
        assert_eq!(side_of(&deep, &big), Some(Side::Inside));
        // two units from the big square's edge: the margin refuses it
        let near = operand(vec![ring(0, 0, &square(93, 10, 5))], None);
        assert_eq!(side_of(&near, &big), None);
        let beside = operand(vec![ring(0, 0, &square(103, 10, 5))], None);
        assert_eq!(side_of(&beside, &big), Some(Side::Outside));
    }

    #[test]
    fn holes_and_islands_decide_under_polygon_structure() {
        // polygon 0: a square with a hole; polygon 1: an island in the hole
        let mut hole = square(20, 20, 60);
        hole.reverse();
        let layered = operand(
            vec![
                ring(0, 0, &square(0, 0, 100)),
                ring(0, 1, &hole),
                ring(1, 0, &square(40, 40, 20)),
            ],
            None,
        );
        let in_hole = operand(vec![ring(0, 0, &square(25, 25, 5))], None);
        let on_island = operand(vec![ring(0, 0, &square(45, 45, 5))], None);
        let in_shell = operand(vec![ring(0, 0, &square(5, 5, 5))], None);
        assert_eq!(side_of(&in_hole, &layered), Some(Side::Outside));
        assert_eq!(side_of(&on_island, &layered), Some(Side::Inside));
        assert_eq!(side_of(&in_shell, &layered), Some(Side::Inside));
        // a hole given counter-clockwise still takes its own region away
        let mut wrong_way = layered.clone();
        wrong_way.rings[1] = ring(0, 1, &square(20, 20, 60));
        assert_eq!(side_of(&in_hole, &wrong_way), Some(Side::Outside));
    }

    #[test]
    fn fill_rules_read_the_summed_windings() {
        let twice = operand(
            vec![
                ring(0, 0, &square(0, 0, 100)),
                ring(1, 0, &square(0, 0, 100)),
            ],
            Some(FillRule::EvenOdd),
        );
        let probe = operand(vec![ring(0, 0, &square(10, 10, 5))], None);
        assert_eq!(side_of(&probe, &twice), Some(Side::Outside));
        let nonzero = GridOperand {
            fill: Some(FillRule::NonZero),
            ..twice
        };
        assert_eq!(side_of(&probe, &nonzero), Some(Side::Inside));
    }

    #[test]
    fn the_table_leaves_the_noded_cases_to_the_overlay() {
        let big = operand(vec![ring(0, 0, &square(0, 0, 100))], None);
        let small = operand(vec![ring(0, 0, &square(10, 10, 5))], None);
        let inside_b = [small.clone(), big.clone()];
        use BoolOp::*;
        assert_eq!(
            settled(&[Intersection, Union, Difference], &inside_b),
            Some(vec![
                Settled::Operand(0),
                Settled::Operand(1),
                Settled::Empty
            ])
        );
        // b inside a: a - b has a hole, noded
        assert_eq!(settled(&[Difference], &[big.clone(), small.clone()]), None);
        assert_eq!(settled(&[Xor], &inside_b), None);
        let far = operand(vec![ring(0, 0, &square(500, 500, 5))], None);
        assert_eq!(
            settled(&[Difference], &[big.clone(), far.clone()]),
            Some(vec![Settled::Operand(0)])
        );
        assert_eq!(settled(&[Union], &[big, far]), None);
    }
}
