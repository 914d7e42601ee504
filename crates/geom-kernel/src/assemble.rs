//! Step 5b, ring assembly: the kept directed edges (result on their left) are linked
//! into closed rings, rings are split where they touch themselves, holes are nested in
//! their shells, and redundant vertices are removed.
//!
//! At a vertex with several outgoing edges, an edge arriving from `u` continues with
//! the first outgoing edge clockwise from the direction back to `u`: the edge that
//! bounds the same wedge of the result. Around a vertex of a region's boundary incoming
//! and outgoing edges alternate, so this pairs them one to one and every edge is used
//! once. The traced cycle of a face can still visit a vertex twice (a hole touching the
//! shell); cutting it there gives simple rings, which is the OGC form: rings simple,
//! holes touching their shell or each other only at points. Shells (positive area) are
//! counter-clockwise and holes clockwise, RFC 7946's right-hand rule.

mod shell_index;

use crate::arrangement::Arrangement;
use crate::error::{GeomError, Result};
use crate::grid::Point;
use crate::predicates::{angle_cmp, doubled_area, orient};
use ethnum::I256;
use shell_index::ShellIndex;
use std::cmp::Ordering;
use std::collections::HashMap;

/// A multi-polygon on the grid: polygons of rings (shell first), open rings.
pub(crate) type GridPolygons = Vec<Vec<Vec<Point>>>;

/// A kept piece, directed with the result on its left (`forward`: in its own sweep
/// order), and the sweep's ids of its ends in that direction.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub piece: u32,
    pub forward: bool,
    pub from_id: u32,
    pub to_id: u32,
}

/// Links the directed pieces into rings and nests them into polygons. Vertex ids are
/// dense (below `vertices`) and name equal points equally, so edges are grouped by
/// vertex with two counting sorts instead of comparison sorts. Only the ends of pieces
/// are vertices where anything is decided; a ring's other vertices are copied along.
pub(crate) fn assemble(arr: &Arrangement, edges: Vec<Edge>, vertices: u32) -> Result<GridPolygons> {
    let n = edges.len();
    let pts = &arr.pts;
    // An edge's points in its direction: first, second, ..., next to last, last.
    let at = |e: &Edge, k: usize| -> Point {
        let q = &arr.pieces[e.piece as usize];
        if e.forward {
            pts[q.start as usize + k]
        } else {
            pts[q.end as usize - 1 - k]
        }
    };
    let len = |e: &Edge| {
        let q = &arr.pieces[e.piece as usize];
        (q.end - q.start) as usize
    };
    let group = |key: &dyn Fn(&Edge) -> u32| -> (Vec<u32>, Vec<u32>) {
        let mut start = vec![0u32; vertices as usize + 1];
        for e in &edges {
            start[key(e) as usize + 1] += 1;
        }
        for v in 0..vertices as usize {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut order = vec![0u32; n];
        for (i, e) in edges.iter().enumerate() {
            let slot = &mut fill[key(e) as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        (start, order)
    };
    let (out_start, outgoing) = group(&|e| e.from_id);
    let (in_start, incoming) = group(&|e| e.to_id);
    // For each edge, the index of the edge that follows it.
    let mut next = vec![u32::MAX; n];
    let mut pinch: Vec<bool> = vec![false; n];
    let mut fan: Vec<u32> = Vec::new();
    for v in 0..vertices as usize {
        let outs = &outgoing[out_start[v] as usize..out_start[v + 1] as usize];
        let ins = &incoming[in_start[v] as usize..in_start[v + 1] as usize];
        if ins.len() != outs.len() {
            let p = outs
                .first()
                .map(|&e| at(&edges[e as usize], 0))
                .or(ins.first().map(|&e| {
                    let e = &edges[e as usize];
                    at(e, len(e) - 1)
                }))
                .unwrap_or_default();
            return Err(GeomError::Internal(format!(
                "ring assembly: vertex ({}, {}) has {} incoming and {} outgoing edges",
                p.x,
                p.y,
                ins.len(),
                outs.len()
            )));
        }
        match outs.len() {
            0 => {}
            1 => next[ins[0] as usize] = outs[0],
            _ => {
                let dir = |e: u32| {
                    let e = &edges[e as usize];
                    let (a, b) = (at(e, 0), at(e, 1));
                    (b.x - a.x, b.y - a.y)
                };
                fan.clear();
                fan.extend_from_slice(outs);
                fan.sort_unstable_by(|&a, &b| angle_cmp(dir(a), dir(b)));
                for &e in ins {
                    let edge = &edges[e as usize];
                    let m = len(edge);
                    let (u, to) = (at(edge, m - 2), at(edge, m - 1));
                    let back = (u.x - to.x, u.y - to.y);
                    // The first outgoing edge clockwise from `back`: the last one before it
                    // in counter-clockwise order, wrapping around.
                    let pos = fan.partition_point(|&o| angle_cmp(dir(o), back) == Ordering::Less);
                    let chosen = if pos == 0 {
                        fan[fan.len() - 1]
                    } else {
                        fan[pos - 1]
                    };
                    next[e as usize] = chosen;
                }
                for &o in outs {
                    pinch[o as usize] = true;
                }
            }
        }
    }

    let mut used = vec![false; n];
    let mut shells: Vec<Ring> = Vec::new();
    let mut holes: Vec<Ring> = Vec::new();
    // One buffer for tracing every ring, sized for the longest possible; each ring is
    // copied out at its exact size (growing a ring by doubling re-copied it, and fresh
    // blocks of a large answer cost page faults).
    let kept: usize = edges.iter().map(|e| len(e) - 1).sum();
    let mut stack: Vec<Point> = Vec::with_capacity(kept);
    let mut seen: HashMap<Point, usize> = HashMap::new();
    let mut emit = |ring: Vec<Point>| {
        if ring.len() < 3 {
            return;
        }
        // Taken before collinear vertices go: consecutive traced points are the ends of
        // one edge of the noded arrangement, so its midpoint is on no other ring. After
        // `drop_collinear` an edge can span vertices where other rings touch this one.
        let probe = Probe {
            x: ring[0].x + ring[1].x,
            y: ring[0].y + ring[1].y,
        };
        let points = drop_collinear(ring);
        if points.len() < 3 {
            return;
        }
        let area = doubled_area(&points);
        let ring = Ring {
            points,
            area,
            probe,
        };
        match area.cmp(&I256::ZERO) {
            Ordering::Greater => shells.push(ring),
            Ordering::Less => holes.push(ring),
            Ordering::Equal => {}
        }
    };
    for start in 0..n {
        if used[start] {
            continue;
        }
        stack.clear();
        seen.clear();
        let mut e = start;
        loop {
            if used[e] || next[e] == u32::MAX {
                return Err(GeomError::Internal(
                    "ring assembly: broken edge cycle".into(),
                ));
            }
            used[e] = true;
            let edge = &edges[e];
            let v = at(edge, 0);
            if pinch[e] {
                if let Some(&at) = seen.get(&v) {
                    // The cycle came back to v: the loop since then is a ring of its own.
                    let ring: Vec<Point> = stack.drain(at..).collect();
                    for p in &ring {
                        seen.remove(p);
                    }
                    emit(ring);
                }
                seen.insert(v, stack.len());
            }
            // The piece's points but its last, which starts the next piece.
            let q = &arr.pieces[edge.piece as usize];
            let span = &pts[q.start as usize..q.end as usize];
            if edge.forward {
                stack.extend_from_slice(&span[..span.len() - 1]);
            } else {
                stack.extend(span[1..].iter().rev());
            }
            e = next[e] as usize;
            if e == start {
                break;
            }
        }
        emit(stack.as_slice().to_vec());
    }
    nest(shells, holes)
}

/// Removes vertices where the ring goes straight on. Rings from assembly are simple, so
/// a collinear vertex is never a turn back.
pub(crate) fn drop_collinear(mut ring: Vec<Point>) -> Vec<Point> {
    let n = ring.len();
    if n < 3 {
        return ring;
    }
    // In place: `kept` vertices are compacted to the front; each vertex is judged
    // between the last kept one and its successor in the input, which is the same test
    // as between its input neighbours because a dropped vertex lies on the line.
    let first = ring[0];
    let mut kept = 0;
    for i in 0..n {
        let prev = if kept == 0 {
            ring[n - 1]
        } else {
            ring[kept - 1]
        };
        let next = if i + 1 < n { ring[i + 1] } else { first };
        if orient(prev, ring[i], next) != Ordering::Equal {
            ring[kept] = ring[i];
            kept += 1;
        }
    }
    ring.truncate(kept);
    // Start at the smallest vertex, so equal results print equally.
    if let Some(m) = ring
        .iter()
        .enumerate()
        .min_by_key(|&(_, p)| *p)
        .map(|(i, _)| i)
    {
        ring.rotate_left(m);
    }
    ring
}

/// A traced ring after collinear vertices are dropped, with its doubled signed area
/// and a point on it that lies on no other ring.
#[derive(Debug, Clone)]
struct Ring {
    points: Vec<Point>,
    area: I256,
    probe: Probe,
}

/// A point in doubled coordinates, `(x / 2, y / 2)`: the midpoint of an edge of the
/// noded arrangement.
#[derive(Debug, Clone, Copy)]
struct Probe {
    x: i64,
    y: i64,
}

/// Puts each hole in the smallest shell that contains it.
///
/// The probe is the midpoint of an edge of the hole as traced, before collinear
/// vertices are dropped: it is on no shell's boundary, since in a noded arrangement no
/// shell edge shares a segment with a hole edge, crosses it or has a vertex inside it
/// (a hole may touch shells and other holes at vertices, so the midpoint of a merged
/// edge can be such a vertex, where inside and outside are undecided). A hole lies
/// inside or outside each shell as its probe does, and shells that contain a hole are
/// nested, so the smallest is the one it belongs to. Candidates are the shells whose
/// box contains the hole's box, found in a `ShellIndex` of the shell boxes.
fn nest(mut shells: Vec<Ring>, holes: Vec<Ring>) -> Result<GridPolygons> {
    shells.sort_by(|a, b| a.area.cmp(&b.area).then_with(|| a.points.cmp(&b.points)));
    let index = ShellIndex::new(shells.iter().map(|r| bbox(&r.points)).collect());
    let mut polygons: GridPolygons = shells.into_iter().map(|r| vec![r.points]).collect();
    let mut candidates: Vec<usize> = Vec::new();
    for hole in holes {
        candidates.clear();
        index.containing(&bbox(&hole.points), &mut candidates);
        // Smallest shell first (shells are sorted by area).
        candidates.sort_unstable();
        // Every hole lies in some shell (the unbounded face is outside the result), so
        // the largest candidate needs no test: a union with one big shell and thousands
        // of holes does no point-in-ring test at all, where testing each hole against
        // the shell was quadratic.
        let probe = (hole.probe.x, hole.probe.y);
        let owner = match candidates.split_last() {
            Some((&last, rest)) => rest
                .iter()
                .copied()
                .find(|&s| contains_doubled(&polygons[s][0], probe))
                .unwrap_or(last),
            None => {
                let p = hole.points[0];
                return Err(GeomError::Internal(format!(
                    "ring assembly: hole at ({}, {}) lies in no shell",
                    p.x, p.y
                )));
            }
        };
        polygons[owner].push(hole.points);
    }
    polygons.sort_by(|a, b| a[0][0].cmp(&b[0][0]));
    Ok(polygons)
}

fn bbox(ring: &[Point]) -> [i64; 4] {
    ring.iter()
        .fold([i64::MAX, i64::MAX, i64::MIN, i64::MIN], |b, p| {
            [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)]
        })
}

/// Whether the point `(qx / 2, qy / 2)` is inside `ring` (not on it): the winding-number
/// test of Sunday with exact orientations on doubled coordinates.
pub(crate) fn contains_doubled(ring: &[Point], (qx, qy): (i64, i64)) -> bool {
    let q = Point { x: qx, y: qy };
    let mut wn = 0i32;
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i], ring[if i + 1 == n { 0 } else { i + 1 }]);
        let (a, b) = (
            Point {
                x: 2 * a.x,
                y: 2 * a.y,
            },
            Point {
                x: 2 * b.x,
                y: 2 * b.y,
            },
        );
        if a.y <= q.y {
            if b.y > q.y && orient(a, b, q) == Ordering::Greater {
                wn += 1;
            }
        } else if b.y <= q.y && orient(a, b, q) == Ordering::Less {
            wn -= 1;
        }
    }
    wn != 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arrangement::Piece;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    fn cycle(pts: &[(i64, i64)]) -> Vec<(Point, Point)> {
        (0..pts.len())
            .map(|i| {
                let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
                (p(a.0, a.1), p(b.0, b.1))
            })
            .collect()
    }

    /// Assembles edges given as point pairs, numbering their vertices.
    fn assemble_pairs(pairs: Vec<(Point, Point)>) -> Result<GridPolygons> {
        let mut points: Vec<Point> = pairs.iter().flat_map(|&(a, b)| [a, b]).collect();
        points.sort_unstable();
        points.dedup();
        let id = |q: Point| points.binary_search(&q).unwrap() as u32;
        let mut arr = Arrangement::default();
        let mut edges = Vec::new();
        for (k, &(from, to)) in pairs.iter().enumerate() {
            arr.pts.extend([from.min(to), from.max(to)]);
            arr.pieces.push(Piece {
                start: 2 * k as u32,
                end: 2 * k as u32 + 2,
                wind: [1, 0],
            });
            edges.push(Edge {
                piece: k as u32,
                forward: from < to,
                from_id: id(from),
                to_id: id(to),
            });
        }
        assemble(&arr, edges, points.len() as u32)
    }

    #[test]
    fn square_with_hole() {
        let mut edges = cycle(&[(0, 0), (5, 0), (10, 0), (10, 10), (0, 10)]);
        edges.extend(cycle(&[(2, 2), (2, 4), (4, 4), (4, 2)]));
        let polys = assemble_pairs(edges).unwrap();
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0][0], vec![p(0, 0), p(10, 0), p(10, 10), p(0, 10)]);
        assert_eq!(polys[0][1].len(), 4);
    }

    #[test]
    fn touching_squares_split_at_the_pinch() {
        let mut edges = cycle(&[(0, 0), (2, 0), (2, 2), (0, 2)]);
        edges.extend(cycle(&[(2, 2), (4, 2), (4, 4), (2, 4)]));
        let polys = assemble_pairs(edges).unwrap();
        assert_eq!(polys.len(), 2);
        assert!(polys.iter().all(|p| p.len() == 1 && p[0].len() == 4));
    }

    #[test]
    fn hole_touching_shell_becomes_a_separate_ring() {
        // Shell 0..8 square; a triangular hole whose apex touches the bottom edge at (4, 0).
        let mut edges = cycle(&[(0, 0), (4, 0), (8, 0), (8, 8), (0, 8)]);
        edges.extend(cycle(&[(4, 0), (2, 4), (6, 4)]));
        let polys = assemble_pairs(edges).unwrap();
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0].len(), 2, "{polys:?}");
        // The touch point is inside a shell edge: straight on, so no shell vertex.
        assert_eq!(polys[0][0], vec![p(0, 0), p(8, 0), p(8, 8), p(0, 8)]);
    }

    /// Shells counter-clockwise, holes clockwise, each as given.
    fn rings(shells: &[&[(i64, i64)]], holes: &[&[(i64, i64)]]) -> Vec<(Point, Point)> {
        let mut edges = Vec::new();
        for ring in shells {
            edges.extend(cycle(ring));
        }
        for ring in holes {
            let reversed: Vec<(i64, i64)> = ring.iter().rev().copied().collect();
            edges.extend(cycle(&reversed));
        }
        edges
    }

    fn ring(pts: &[(i64, i64)]) -> Vec<Point> {
        pts.iter().map(|&(x, y)| p(x, y)).collect()
    }

    #[test]
    fn hole_around_an_island_goes_to_the_outer_shell() {
        // Issue 15: four triangles touching at the diamond's corners leave a hole, the
        // square (1,1)-(3,3), whose merged first edge has its midpoint at the diamond's
        // vertex (1,2). The diamond is an island of its own.
        let hole = [
            (1, 1),
            (2, 1),
            (3, 1),
            (3, 2),
            (3, 3),
            (2, 3),
            (1, 3),
            (1, 2),
        ];
        let edges = rings(
            &[
                &[(0, 0), (4, 0), (4, 4), (0, 4)],
                &[(2, 1), (3, 2), (2, 3), (1, 2)],
            ],
            &[&hole],
        );
        let polys = assemble_pairs(edges).unwrap();
        assert_eq!(
            polys,
            vec![
                vec![
                    ring(&[(0, 0), (4, 0), (4, 4), (0, 4)]),
                    ring(&[(1, 1), (1, 3), (3, 3), (3, 1)]),
                ],
                vec![ring(&[(1, 2), (2, 1), (3, 2), (2, 3)])],
            ]
        );
    }

    #[test]
    fn hole_in_an_l_box_goes_to_the_shell_around_the_l() {
        // A square with an L-shaped hole holding an L-shaped island (with a hole of its
        // own), and a second hole of the square inside the island's box but outside the
        // island: the island is the smaller candidate for both holes and owns only one.
        let polys = assemble_pairs(rings(
            &[
                &[(0, 0), (24, 0), (24, 24), (0, 24)],
                &[(4, 4), (20, 4), (20, 8), (8, 8), (8, 20), (4, 20)],
            ],
            &[
                &[(2, 2), (22, 2), (22, 10), (10, 10), (10, 22), (2, 22)],
                &[(14, 14), (18, 14), (18, 18), (14, 18)],
                &[(5, 5), (7, 5), (7, 7), (5, 7)],
            ],
        ))
        .unwrap();
        assert_eq!(polys.len(), 2, "{polys:?}");
        assert_eq!(polys[0][0][0], p(0, 0));
        let mut outer_holes: Vec<Point> = polys[0][1..].iter().map(|h| h[0]).collect();
        outer_holes.sort_unstable();
        assert_eq!(outer_holes, vec![p(2, 2), p(14, 14)]);
        assert_eq!(polys[1][0][0], p(4, 4));
        assert_eq!(polys[1][1..], [ring(&[(5, 5), (5, 7), (7, 7), (7, 5)])]);
    }

    #[test]
    fn island_in_the_bay_of_a_c_keeps_its_hole() {
        // A C (its box holds the bay) with a hole in its back, and an island in the bay
        // with a hole: both holes are inside the C's box, one inside the island's too.
        let polys = assemble_pairs(rings(
            &[
                &[
                    (0, 0),
                    (16, 0),
                    (16, 4),
                    (4, 4),
                    (4, 12),
                    (16, 12),
                    (16, 16),
                    (0, 16),
                ],
                &[(6, 6), (11, 6), (11, 10), (6, 10)],
            ],
            &[
                &[(1, 6), (3, 6), (3, 10), (1, 10)],
                &[(7, 7), (9, 7), (9, 9), (7, 9)],
            ],
        ))
        .unwrap();
        assert_eq!(polys.len(), 2, "{polys:?}");
        assert_eq!(polys[0][1..], [ring(&[(1, 6), (1, 10), (3, 10), (3, 6)])]);
        assert_eq!(polys[1][0][0], p(6, 6));
        assert_eq!(polys[1][1..], [ring(&[(7, 7), (7, 9), (9, 9), (9, 7)])]);
    }

    #[test]
    fn nested_islands_take_the_innermost_shell() {
        // Square, hole, island, hole, island, hole: every hole's box is inside every
        // enclosing shell's box, and each belongs to the innermost.
        let square = |a: i64, b: i64| [(a, a), (b, a), (b, b), (a, b)];
        let polys = assemble_pairs(rings(
            &[&square(0, 12), &square(2, 10), &square(4, 8)],
            &[&square(1, 11), &square(3, 9), &square(5, 7)],
        ))
        .unwrap();
        let owners: Vec<(Point, Vec<Point>)> = polys
            .iter()
            .map(|poly| (poly[0][0], poly[1..].iter().map(|h| h[0]).collect()))
            .collect();
        assert_eq!(
            owners,
            vec![
                (p(0, 0), vec![p(1, 1)]),
                (p(2, 2), vec![p(3, 3)]),
                (p(4, 4), vec![p(5, 5)])
            ]
        );
    }

    #[test]
    fn pocket_of_a_self_touching_shell_becomes_a_hole() {
        // One traced boundary that returns to the shell's corner (0, 0) around a pocket:
        // the OGC form is the square with a hole touching it at that corner.
        let edges = cycle(&[(0, 0), (1, 3), (3, 1), (0, 0), (6, 0), (6, 6), (0, 6)]);
        let polys = assemble_pairs(edges).unwrap();
        assert_eq!(
            polys,
            vec![vec![
                ring(&[(0, 0), (6, 0), (6, 6), (0, 6)]),
                ring(&[(0, 0), (1, 3), (3, 1)]),
            ]]
        );
    }

    #[test]
    fn checkerboard_cells_are_separate_polygons_and_holes() {
        // The four cells of a 2 x 2 board meet at (1, 1): two black cells are two
        // polygons; the frame around them with the white cells as holes keeps both holes.
        let cell = |x: i64, y: i64| [(x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1)];
        let polys = assemble_pairs(rings(&[&cell(0, 0), &cell(1, 1)], &[])).unwrap();
        assert_eq!(
            polys,
            vec![vec![ring(&cell(0, 0))], vec![ring(&cell(1, 1))]]
        );
        let frame = [(-1, -1), (3, -1), (3, 3), (-1, 3)];
        let polys = assemble_pairs(rings(&[&frame], &[&cell(0, 0), &cell(1, 1)])).unwrap();
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0].len(), 3, "{polys:?}");
    }
}
