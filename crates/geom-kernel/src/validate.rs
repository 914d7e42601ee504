//! Validity of a multi-polygon, decided exactly on the grid: the OGC simple-features rules
//! and, on request, RFC 7946 winding.
//!
//! The checks reuse the kernel's own steps: the split step's sweep finds any two edges
//! that cross, touch inside an edge or overlap; on a noded boundary, the classification
//! sweep gives every edge's winding numbers, which must be 0 on one side and 1 on the
//! other (2 means overlapping polygons, -1 a hole outside its shell or two overlapping
//! holes). Not checked: connectivity of a polygon's interior (holes that touch in a chain
//! cutting it in two), which the kernel's own output never violates by construction.

use crate::assemble::contains_doubled;
use crate::chains::{node_rings, RingInput};
use crate::classify::windings_below;
use crate::error::Result;
use crate::grid::{Grid, Point};
use crate::orient::{fix_orientation, Role};
use crate::overlay::show;
use crate::predicates::{doubled_area, orient};
use crate::shape::{Piece, RingsView, Segment};
use crate::split::for_each_meeting;
use ethnum::I256;
use std::cmp::Ordering::Equal;

/// One reason a multi-polygon is not valid, and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    pub polygon: usize,
    pub ring: Option<usize>,
    pub vertex: Option<usize>,
    pub reason: String,
}

/// How many meetings of edges are reported before the check stops looking.
const MAX_REPORTED: usize = 20;

struct Ring {
    pts: Vec<Point>,
    /// Index in the input ring of each point.
    source: Vec<usize>,
    polygon: usize,
    ring: usize,
}

/// Every reason `rings` is not a valid multi-polygon (empty when it is valid). With
/// `rfc7946`, shells must also be counter-clockwise and holes clockwise.
///
/// # Examples
/// ```
/// use geom_kernel::{validate, RingsView};
/// let bowtie = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
/// let view = RingsView { coords: &bowtie, ring_offsets: &[0, 4], polygon_offsets: &[0, 1] };
/// let problems = validate(&view, false).unwrap();
/// assert!(problems.iter().any(|p| p.reason.contains("crosses itself")), "{problems:?}");
/// ```
pub fn validate(view: &RingsView<'_>, rfc7946: bool) -> Result<Vec<Problem>> {
    let mut problems = Vec::new();
    let (mx, my) = crate::overlay::max_abs(view);
    let grid = Grid::fitted(mx, my);
    let mut rings: Vec<Ring> = Vec::new();
    for (polygon, ring, coords) in view.rings(0)? {
        let mut problem = |vertex: Option<usize>, reason: String| {
            problems.push(Problem {
                polygon,
                ring: Some(ring),
                vertex,
                reason,
            })
        };
        let mut pts: Vec<Point> = Vec::with_capacity(coords.len());
        let mut source = Vec::with_capacity(coords.len());
        let mut finite = true;
        for (v, &[x, y]) in coords.iter().enumerate() {
            match grid.to_grid(x, y) {
                Some(p) if x.is_finite() && y.is_finite() => {
                    if pts.last() != Some(&p) {
                        pts.push(p);
                        source.push(v);
                    }
                }
                _ => {
                    problem(
                        Some(v),
                        format!("non-finite coordinate ({}, {})", show(x), show(y)),
                    );
                    finite = false;
                }
            }
        }
        if !finite {
            continue;
        }
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
            source.pop();
        }
        if pts.len() < 3 {
            problem(
                None,
                format!(
                    "ring has {} distinct points, at least 3 are needed",
                    pts.len()
                ),
            );
            continue;
        }
        let mut order: Vec<usize> = (0..pts.len()).collect();
        order.sort_unstable_by_key(|&i| pts[i]);
        if let Some(w) = order.windows(2).find(|w| pts[w[0]] == pts[w[1]]) {
            let v = source[w[0].max(w[1])];
            problem(
                Some(v),
                format!("ring touches itself at vertex {v} {:?}", coords[v]),
            );
        }
        let area = doubled_area(&pts);
        if area == I256::ZERO {
            problem(None, "ring encloses no area".into());
        } else if rfc7946 {
            if ring == 0 && area < I256::ZERO {
                problem(
                    None,
                    "shell is clockwise; RFC 7946 wants counter-clockwise shells".into(),
                );
            } else if ring > 0 && area > I256::ZERO {
                problem(
                    None,
                    "hole is counter-clockwise; RFC 7946 wants clockwise holes".into(),
                );
            }
        }
        rings.push(Ring {
            pts,
            source,
            polygon,
            ring,
        });
    }

    // Segments of orientation-fixed rings, tagged with their ring.
    let mut segs: Vec<Segment> = Vec::new();
    let mut fixed: Vec<Vec<Point>> = Vec::with_capacity(rings.len());
    for (tag, r) in rings.iter().enumerate() {
        let mut pts = r.pts.clone();
        fix_orientation(&mut pts, if r.ring == 0 { Role::Shell } else { Role::Hole });
        let n = pts.len();
        segs.extend((0..n).map(|i| Segment::directed(pts[i], pts[(i + 1) % n], 0, tag as u32)));
        fixed.push(pts);
    }
    segs.sort_unstable_by_key(|s| (s.a, s.b));
    let name = |tag: u32| {
        let r = &rings[tag as usize];
        (r.polygon, r.ring)
    };
    let before = problems.len();
    for w in segs.windows(2) {
        if (w[0].a, w[0].b) == (w[1].a, w[1].b) && problems.len() - before < MAX_REPORTED {
            let ((p0, r0), (p1, r1)) = (name(w[0].ring), name(w[1].ring));
            let at = grid.to_xy(w[0].a);
            problems.push(Problem {
                polygon: p0,
                ring: Some(r0),
                vertex: None,
                reason: format!("an edge from {at:?} is shared with polygon {p1}, ring {r1}"),
            });
        }
    }
    for_each_meeting(&segs, |i, j, (cs, ct)| {
        if problems.len() - before >= MAX_REPORTED {
            return;
        }
        let (s, t) = (&segs[i as usize], &segs[j as usize]);
        let point = cs.into_iter().chain(ct).flatten().next().unwrap_or(s.a);
        let at = grid.to_xy(point);
        let ((p0, r0), (p1, r1)) = (name(s.ring), name(t.ring));
        let o = [
            orient(s.a, s.b, t.a),
            orient(s.a, s.b, t.b),
            orient(t.a, t.b, s.a),
            orient(t.a, t.b, s.b),
        ];
        let collinear = o[0] == Equal && o[1] == Equal;
        // Decided by the exact orientations, not by where a rounded crossing lands: an
        // endpoint on the other segment is a touch, four strict sides a crossing.
        let touch = !collinear && o.contains(&Equal);
        let reason = match (s.ring == t.ring, collinear, touch) {
            (true, _, true) => format!("ring touches itself inside an edge at {at:?}"),
            (true, _, false) => format!("ring crosses itself near {at:?}"),
            // Rings of a polygon, or polygons, may touch at points (OGC).
            (false, false, true) => return,
            (false, true, _) => {
                format!("an edge overlaps an edge of polygon {p1}, ring {r1} near {at:?}")
            }
            (false, false, false) => format!("ring crosses polygon {p1}, ring {r1} near {at:?}"),
        };
        problems.push(Problem {
            polygon: p0,
            ring: Some(r0),
            vertex: None,
            reason,
        });
    });
    if problems.len() > before {
        return Ok(problems);
    }

    // The boundary, cut where rings touch, is noded: every edge must have winding 0 on one
    // side and 1 on the other.
    let inputs: Vec<RingInput<'_>> = fixed
        .iter()
        .enumerate()
        .map(|(tag, pts)| RingInput {
            pts,
            operand: 0,
            tag: tag as u32,
            watch: false,
        })
        .collect();
    let arr = node_rings(&inputs, false)?.arrangement;
    let below = windings_below(&arr)?.below;
    // A ring to name for a piece: the one its first edge came from.
    let owner = |q: &Piece| {
        let (a, b) = (arr.first(q), arr.pts[q.start as usize + 1]);
        let at = segs.partition_point(|t| (t.a, t.b) < (a, b));
        match segs.get(at) {
            Some(t) if (t.a, t.b) == (a, b) => t.ring,
            _ => segs
                .iter()
                .find(|t| t.a == a || t.b == b)
                .map_or(0, |t| t.ring),
        }
    };
    // One report per ring and kind: an overlap runs along many edges.
    let mut reported: Vec<(usize, usize, bool)> = Vec::new();
    for (q, w) in arr.pieces.iter().zip(&below) {
        let (lo, hi) = (w[0], w[0] + q.wind[0]);
        if (lo, hi) == (0, 1) || (lo, hi) == (1, 0) {
            continue;
        }
        let (p, r) = name(owner(q));
        let overlap = lo.max(hi) > 1;
        if reported.contains(&(p, r, overlap)) {
            continue;
        }
        reported.push((p, r, overlap));
        let at = grid.to_xy(arr.first(q));
        let reason = if overlap {
            format!("polygons overlap along the edge from {at:?}")
        } else {
            format!("the edge from {at:?} has exterior on both sides: a hole outside its shell or overlapping holes")
        };
        problems.push(Problem {
            polygon: p,
            ring: Some(r),
            vertex: None,
            reason,
        });
        if problems.len() - before >= MAX_REPORTED {
            return Ok(problems);
        }
    }
    // Each hole inside its own polygon's shell.
    for r in rings.iter().filter(|r| r.ring > 0) {
        let shell = rings.iter().find(|s| s.polygon == r.polygon && s.ring == 0);
        let probe = (r.pts[0].x + r.pts[1].x, r.pts[0].y + r.pts[1].y);
        if !shell.is_some_and(|s| contains_doubled(&s.pts, probe)) {
            problems.push(Problem {
                polygon: r.polygon,
                ring: Some(r.ring),
                vertex: Some(r.source[0]),
                reason: "hole lies outside its polygon's shell".into(),
            });
        }
    }
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(rings: &[&[[f64; 2]]], polygon_offsets: &[i64]) -> Vec<Problem> {
        let coords: Vec<[f64; 2]> = rings.iter().flat_map(|r| r.iter().copied()).collect();
        let mut offsets = vec![0i64];
        for r in rings {
            offsets.push(offsets.last().unwrap() + r.len() as i64);
        }
        let view = RingsView {
            coords: &coords,
            ring_offsets: &offsets,
            polygon_offsets,
        };
        validate(&view, true).unwrap()
    }

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
    const HOLE: [[f64; 2]; 4] = [[1.0, 1.0], [1.0, 2.0], [2.0, 2.0], [2.0, 1.0]];

    #[test]
    fn valid_polygon_with_hole() {
        assert_eq!(check(&[&SQUARE, &HOLE], &[0, 2]), vec![]);
    }

    #[test]
    fn rings_may_touch_at_a_point_inside_an_edge() {
        let hole = [[2.0, 0.0], [1.0, 1.0], [3.0, 1.0]];
        assert_eq!(check(&[&SQUARE, &hole], &[0, 2]), vec![]);
        let neighbour = [[4.0, 2.0], [6.0, 1.0], [6.0, 3.0]];
        assert_eq!(check(&[&SQUARE, &neighbour], &[0, 1, 2]), vec![]);
    }

    #[test]
    fn overlapping_polygons() {
        let shifted = SQUARE.map(|[x, y]| [x + 2.0, y]);
        let problems = check(&[&SQUARE, &shifted], &[0, 1, 2]);
        assert!(
            problems
                .iter()
                .any(|p| p.reason.contains("overlaps an edge")),
            "{problems:?}"
        );
        let inner = SQUARE.map(|[x, y]| [x / 4.0 + 1.0, y / 4.0 + 1.0]);
        let problems = check(&[&SQUARE, &inner], &[0, 1, 2]);
        assert!(
            problems.iter().any(|p| p.reason.contains("overlap")),
            "{problems:?}"
        );
    }

    #[test]
    fn hole_outside_and_wrong_winding() {
        let outside = HOLE.map(|[x, y]| [x + 10.0, y]);
        let problems = check(&[&SQUARE, &outside], &[0, 2]);
        assert!(
            problems
                .iter()
                .any(|p| p.reason.contains("exterior on both sides")),
            "{problems:?}"
        );
        let mut cw = SQUARE;
        cw.reverse();
        let problems = check(&[&cw], &[0, 1]);
        assert_eq!(problems.len(), 1);
        assert!(problems[0].reason.contains("clockwise"));
    }

    #[test]
    fn degenerate_and_self_touching_rings() {
        let problems = check(&[&[[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]]], &[0, 1]);
        assert!(problems[0].reason.contains("2 distinct points"));
        let touching = [
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 1.0],
            [2.0, 2.0],
            [0.0, 2.0],
            [1.0, 1.0],
        ];
        let problems = check(&[&touching], &[0, 1]);
        assert!(
            problems[0].reason.contains("touches itself at vertex 5"),
            "{problems:?}"
        );
    }
}
