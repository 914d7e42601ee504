//! Every vertex is a hot pixel also where the sweep settles a pair of chains without
//! comparing their edges ([`crate::noding::settled`]): after noding, no edge passes
//! through the open cell of another ring's vertex, against brute force on inputs built
//! to meet such pairs.

use super::{assert_noded, has_segment, node, p, ring};
use crate::arrangement::Arrangement;
use crate::grid::Point;
use crate::noding::build::bbox_of;
use crate::noding::hot_pixels::{in_box_off_ends, passes_through_cell};
use crate::noding::pairs::band_box;
use crate::noding::settled;
use crate::predicates::line_cross;

/// The input vertices whose open cell an edge of `arr` passes through, by brute force
/// (for rings with no vertex near their own other edges, every such vertex is another
/// ring's, and the noder must have cut the edge there).
fn unsnapped(arr: &Arrangement, rings: &[(Vec<Point>, usize)]) -> Vec<(Point, Point, Point)> {
    let mut missed = Vec::new();
    for q in &arr.pieces {
        for w in arr.points(q).windows(2) {
            let e = (w[0], w[1]);
            for v in rings.iter().flat_map(|(r, _)| r.iter().copied()) {
                if in_box_off_ends(e, v) && passes_through_cell(e, v) {
                    missed.push((e.0, e.1, v));
                }
            }
        }
    }
    missed
}

/// The noded rings, checked: pieces meet only at their ends and no edge passes through
/// the open cell of an input vertex, where the sweep with the settled pairs' test
/// switched off left one.
fn node_and_check(rings: &[(Vec<Point>, usize)]) -> Arrangement {
    let noded = node(rings, false);
    assert_noded(&noded.arrangement);
    assert_eq!(unsnapped(&noded.arrangement, rings), []);
    let off = settled::switched_off(|| node(rings, false));
    assert_ne!(unsnapped(&off.arrangement, rings), []);
    noded.arrangement
}

/// Two chains one after the other on the line `x = 10`: the first ends at (10, 0), the
/// second leaves (10, 1) steeply down, through the cell of (10, 0) (at x = 10.1 it is
/// at y = 0). Each chain's other edges are far off, so only that pair can cut it.
#[test]
fn an_edge_leaving_a_column_steeply_is_cut_at_the_other_chains_end() {
    let rings = vec![
        // (0, 5) -> (10, 0) falling to the right, then back left along y = -5.
        (ring(&[(0, 5), (10, 0), (0, -5)]), 0),
        // (10, 1) -> (11, -9) and on to the right, back at y = 20.
        (ring(&[(10, 1), (11, -9), (20, -9), (20, 20)]), 1),
    ];
    let arr = &node_and_check(&rings);
    assert!(has_segment(arr, p(10, 1), p(10, 0)) && has_segment(arr, p(10, 0), p(11, -9)));
}

/// The mirror image: the first chain reaches (10, 0) steeply from above-left, through
/// the cell of the second's first point (10, 1), and is cut there.
#[test]
fn an_edge_reaching_a_column_steeply_is_cut_at_the_other_chains_start() {
    let rings = vec![
        (ring(&[(9, 11), (10, 0), (0, -5)]), 0),
        (ring(&[(10, 1), (20, 2), (20, 20)]), 1),
    ];
    let arr = &node_and_check(&rings);
    assert!(has_segment(arr, p(9, 11), p(10, 1)) && has_segment(arr, p(10, 1), p(10, 0)));
}

/// The first chain's last points on the column are a vertical run: the second chain,
/// starting at the run's top, leaves it steeply through the cell of the vertex below.
#[test]
fn an_edge_leaving_a_vertical_run_steeply_is_cut_at_the_run() {
    let rings = vec![
        (ring(&[(0, -20), (10, 0), (10, 1), (0, 20)]), 0),
        (ring(&[(10, 1), (11, -9), (20, -9)]), 1),
    ];
    let arr = &node_and_check(&rings);
    assert!(has_segment(arr, p(10, 0), p(11, -9)));
}

/// A seeded family: small triangles of two operands on a coarse lattice (so chains
/// often end on one vertical line) with steep and shallow edges, each triangle's
/// vertices far from its own opposite edge. After noding no edge passes through the
/// open cell of an input vertex, and pieces meet only at their ends. The family meets
/// the settled pairs: with the sweep's test switched off, some cases leave a vertex
/// unsnapped (counted).
#[test]
fn no_edge_passes_through_a_vertex_cell_on_a_lattice() {
    let mut next = crate::test_rng::uniform(2026);
    let mut settled_snaps = 0;
    for case in 0..1500 {
        let mut rings = Vec::new();
        while rings.len() < 6 {
            // x on a lattice of step 6, y anywhere: vertical lines shared by many chains.
            let v = [(); 3].map(|_| p(6 * next(5), next(40) - 20));
            let area = line_cross(v[0], v[1], v[2]);
            // Clearance: every vertex at least 2 from its opposite edge's line.
            let far = (0..3).all(|k| {
                let (a, b, c) = (v[k], v[(k + 1) % 3], v[(k + 2) % 3]);
                let len = ((b.x - a.x) as f64).hypot((b.y - a.y) as f64);
                (line_cross(a, b, c).abs() as f64) > 2.0 * len
            });
            if area == 0 || !far {
                continue;
            }
            let r = if area > 0 {
                v.to_vec()
            } else {
                v.iter().rev().copied().collect()
            };
            // Move one vertex a unit along y now and then: ends just beside a column
            // chain's end.
            let mut r = r;
            if next(2) == 0 {
                r[0].y += 1;
            }
            if line_cross(r[0], r[1], r[2]) <= 0 {
                continue;
            }
            rings.push((r, rings.len() % 2));
        }
        let noded = node(&rings, false);
        let arr = &noded.arrangement;
        assert_noded(arr);
        let missed = unsnapped(arr, &rings);
        assert!(missed.is_empty(), "case {case}: {rings:?} {missed:?}");
        let off = settled::switched_off(|| node(&rings, false));
        settled_snaps += usize::from(!unsnapped(&off.arrangement, &rings).is_empty());
    }
    assert!(settled_snaps > 20, "{settled_snaps}");
}

/// A band's part of a single edge ([`band_box`]) holds every vertex of the band whose
/// open cell the edge passes through, also just below the band's lowest row: a shallow
/// edge (36, -76)-(48, -77) passes through the cell of (42, -76) at y = -76.46, and its
/// part in the band from row -76 up starts at x = 36 (the sweep missed that pair among
/// forty triangles). Random edges, vertices and bands, on the unit lattice and among
/// the wide cells near 2^60.
#[test]
fn a_band_part_holds_the_vertices_whose_cells_its_edge_passes() {
    let mut next = crate::test_rng::uniform(5);
    let mut found = 0;
    for wide in [false, true] {
        let map = |x: i64, y: i64| {
            if wide {
                p(crate::grid::MAX_COORD - 128 * (400 - x), 128 * y)
            } else {
                p(x, y)
            }
        };
        for k in 0..40_000 {
            // Half of them shallow: a unit down over up to 400 across, from near v.
            let (a, z) = if k % 2 == 0 {
                (map(next(200), next(200)), map(next(200), next(200)))
            } else {
                let (x, y) = (next(200), next(200));
                (map(x, y), map(x + 3 + next(400), y - 1))
            };
            let (a, z) = if a < z { (a, z) } else { (z, a) };
            let e = (a, z);
            let v = if k % 2 == 0 {
                map(next(200), next(200))
            } else {
                p(a.x + (z.x - a.x) * next(100) / 100, a.y)
            };
            if !(in_box_off_ends(e, v) && passes_through_cell(e, v)) {
                continue;
            }
            let b = bbox_of(&[a, z]);
            for height in [1, 2, 8, 64] {
                let height = if wide { 128 * height } else { height };
                for lo in [v.y - height, v.y - height / 2, v.y] {
                    let part = band_box(b, Some(e), lo, height);
                    let holds =
                        part.x0 <= v.x && v.x <= part.x1 && part.y0 <= v.y && v.y <= part.y1;
                    assert!(holds, "{e:?} {v:?} {lo} {height} {part:?}");
                    found += 1;
                }
            }
        }
    }
    assert!(found > 1000, "{found}");
}
