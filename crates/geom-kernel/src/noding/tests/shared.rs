//! Identical edges merged before the sweep ([`crate::noding::shared`]): the merged
//! windings, the convexity proof that lets watched cells merge, and the noder's pieces
//! with merging against the pieces without it, piece for piece.

use crate::arrangement::Arrangement;
use crate::classify::classify;
use crate::grid::Point;
use crate::noding::shared::{strictly_convex, MergedEdge, SharedEdges};
use crate::noding::{node_rings_merging, NodedPieces, RingInput};
use crate::FillRule;

fn p(x: i64, y: i64) -> Point {
    Point { x, y }
}

/// The axis-aligned square `[x, x + s] x [y, y + s]`, counter-clockwise unless `cw`.
fn square(x: i64, y: i64, s: i64, cw: bool) -> Vec<Point> {
    let mut v = vec![p(x, y), p(x + s, y), p(x + s, y + s), p(x, y + s)];
    if cw {
        v.reverse();
    }
    v
}

/// Rings with their operands and watch flags as the noder's inputs, ring `t` tagged `t`.
fn inputs(rings: &[(Vec<Point>, usize, bool)]) -> Vec<RingInput<'_>> {
    rings
        .iter()
        .enumerate()
        .map(|(t, (pts, operand, watch))| RingInput {
            pts,
            operand: *operand,
            tag: t as u32,
            watch: *watch,
        })
        .collect()
}

/// The merged edges of `rings` left of `x = 100` (the padding's are right of it), sorted.
fn merged(rings: &[(Vec<Point>, usize, bool)]) -> Vec<MergedEdge> {
    let mut out = SharedEdges::find(&inputs(rings), true).map_or(Vec::new(), |s| s.merged);
    out.retain(|m| m.lo.x < 100);
    out.sort_by_key(|m| (m.lo, m.hi));
    out
}

fn edge(lo: Point, hi: Point, wind: [i32; 2]) -> MergedEdge {
    MergedEdge { lo, hi, wind }
}

/// Two rows of eight unit squares right of `x = 100`, sharing their sides: enough rings
/// and shared edges for the search to sort.
fn padding() -> Vec<(Vec<Point>, usize, bool)> {
    (0..16)
        .map(|k| (square(100 + k % 8, k / 8, 1, false), 0, false))
        .collect()
}

#[test]
fn an_edge_of_two_neighbours_merges_reversed_across_operands_and_within_one() {
    // Two counter-clockwise squares side by side: the left one runs x = 2 upwards, the
    // right one downwards.
    for (left, right, wind) in [(0, 1, [1, -1]), (0, 0, [0, 0]), (1, 1, [0, 0])] {
        let mut rings = padding();
        rings.push((square(0, 0, 2, false), left, false));
        rings.push((square(2, 0, 2, false), right, false));
        assert_eq!(
            merged(&rings),
            [edge(p(2, 0), p(2, 2), wind)],
            "{left} {right}"
        );
    }
}

#[test]
fn an_edge_of_two_overlapping_rings_merges_in_one_direction() {
    // Under a fill rule rings may overlap: a square, a taller rectangle and a triangle
    // on one base, each running it from left to right (their sides differ).
    let mut rings = padding();
    rings.push((square(0, 0, 2, false), 0, false));
    rings.push((vec![p(0, 0), p(2, 0), p(2, 3), p(0, 3)], 1, false));
    rings.push((vec![p(0, 0), p(2, 0), p(1, 5)], 0, false));
    assert_eq!(merged(&rings), [edge(p(0, 0), p(2, 0), [2, 1])]);
}

#[test]
fn edges_of_three_and_four_rings_add_every_copy() {
    // Four squares around (2, 2), the top right one clockwise (of the other operand),
    // and a third ring on the bottom edge of the bottom left square.
    let mut rings = padding();
    rings.push((square(0, 0, 2, false), 0, false));
    rings.push((square(2, 0, 2, false), 1, false));
    rings.push((square(0, 2, 2, false), 1, false));
    rings.push((square(2, 2, 2, true), 1, false));
    rings.push((vec![p(0, 0), p(1, -3), p(2, 0)], 0, false));
    rings.push((vec![p(2, 0), p(0, 0), p(1, -1)], 1, false));
    assert_eq!(
        merged(&rings),
        [
            // Run right by the square, left by the first triangle and the second.
            edge(p(0, 0), p(2, 0), [0, -1]),
            // Up by the bottom left square, down by the top left one.
            edge(p(0, 2), p(2, 2), [-1, 1]),
            edge(p(2, 0), p(2, 2), [1, -1]),
            // The clockwise square runs its left side up, as does the top left square,
            // and its bottom side left, as does the bottom right square.
            edge(p(2, 2), p(2, 4), [0, 2]),
            edge(p(2, 2), p(4, 2), [0, -2]),
        ]
    );
}

#[test]
fn copies_of_one_ring_stay_and_watched_rings_not_proven_simple_are_tracked() {
    // A ring running one edge twice (there and back: a spike) is not merged; a watched
    // L-shaped ring is, and stays watched (tracked), a watched square is no longer
    // watched (it is convex).
    let mut rings = padding();
    rings.push((vec![p(0, 0), p(4, 0), p(4, 4), p(4, 0), p(4, -4)], 0, false));
    let l_shape = vec![p(4, 0), p(8, 0), p(8, 2), p(6, 2), p(6, 4), p(4, 4)];
    rings.push((l_shape, 1, true));
    rings.push((square(8, 0, 2, false), 0, true));
    rings.push((square(10, 0, 2, false), 1, true));
    // The L shares x = 4 with the spike ring (not merged: the spike runs it twice) and
    // x = 8 (y in 0..2) with a square: watched and not convex, it merges and is tracked.
    assert_eq!(
        merged(&rings),
        [
            edge(p(8, 0), p(8, 2), [-1, 1]),
            edge(p(10, 0), p(10, 2), [1, -1])
        ]
    );
    let inputs = inputs(&rings);
    let shared = SharedEdges::find(&inputs, true).expect("merges");
    let tracked: Vec<bool> = (16..20).map(|r| shared.is_tracked(r)).collect();
    assert_eq!(tracked, [false, true, false, false]);
}

#[test]
fn strictly_convex_rings_are_proven_simple() {
    assert!(strictly_convex(&square(0, 0, 1, false)));
    assert!(strictly_convex(&square(0, 0, 1, true)));
    assert!(strictly_convex(&[p(0, 0), p(5, 1), p(2, 7)]));
    // A straight vertex, a bowtie, a pentagram (turns one way, twice around), a dent.
    assert!(!strictly_convex(&[
        p(0, 0),
        p(1, 0),
        p(2, 0),
        p(2, 2),
        p(0, 2)
    ]));
    assert!(!strictly_convex(&[p(0, 0), p(2, 2), p(2, 0), p(0, 2)]));
    let star = [p(0, 10), p(6, -8), p(-10, 3), p(10, 3), p(-6, -8)];
    assert!(!strictly_convex(&star));
    assert!(!strictly_convex(&[
        p(0, 0),
        p(4, 0),
        p(2, 1),
        p(4, 4),
        p(0, 4)
    ]));
}

/// A random scene on a lattice of `m` x `m` cells of side `side`: cells as squares (either
/// orientation, either operand, watched or not), pairs of triangles, L shapes over two
/// cells, holes of the other orientation in some, and random quadrilaterals and
/// triangles (bowties included) crossing them, some watched.
fn scene(seed: u64) -> Vec<(Vec<Point>, usize, bool)> {
    let mut next = crate::test_rng::uniform(seed);
    let m = 3 + next(5);
    let side = 1 + next(3);
    let mut rings = Vec::new();
    for j in 0..m {
        for i in 0..m {
            let (x, y) = (i * side, j * side);
            let (operand, watch, cw) = (next(2) as usize, next(3) != 0, next(5) == 0);
            match next(8) {
                0 => {}
                1 => {
                    let (a, b, c, d) = (
                        p(x, y),
                        p(x + side, y),
                        p(x + side, y + side),
                        p(x, y + side),
                    );
                    rings.push((vec![a, b, c], operand, watch));
                    rings.push((vec![a, c, d], 1 - operand, watch));
                }
                2 if i + 1 < m => {
                    let s = side;
                    let l = vec![
                        p(x, y),
                        p(x + 2 * s, y),
                        p(x + 2 * s, y + s),
                        p(x + s, y + s),
                        p(x + s, y + 2 * s),
                        p(x, y + 2 * s),
                    ];
                    rings.push((l, operand, watch));
                }
                3 if side >= 3 => {
                    rings.push((square(x, y, side, cw), operand, watch));
                    rings.push((square(x + 1, y + 1, side - 2, !cw), operand, watch));
                }
                _ => rings.push((square(x, y, side, cw), operand, watch)),
            }
        }
    }
    let extent = m * side + 1;
    for _ in 0..next(4) {
        let corners = 3 + next(2) as usize;
        let ring: Vec<Point> = (0..corners)
            .map(|_| p(next(extent + 2) - 1, next(extent + 2) - 1))
            .collect();
        let distinct = ring
            .iter()
            .enumerate()
            .all(|(k, &v)| v != ring[(k + 1) % corners]);
        if distinct {
            rings.push((ring, next(2) as usize, next(2) == 0));
        }
    }
    rings
}

/// A random layer of parcels on a lattice of `m` x `m` cells of side 8: every border
/// between two cells is a polyline of up to three random points shared vertex for
/// vertex by both (run either way), so the parcels are mostly not convex; their points
/// reach half a cell beyond their borders, so some parcels cross or touch themselves
/// (watched, as input is) and their neighbours. Parcels of either operand and either
/// orientation, some cells left empty, some borders straight.
fn parcel_scene(seed: u64) -> Vec<(Vec<Point>, usize, bool)> {
    let mut next = crate::test_rng::uniform(seed);
    let m = 3 + next(4);
    let side = 8;
    let reach = 1 + next(side / 2 + 1);
    // The border from corner `a` to corner `b` (`a` below or left of `b`): its points
    // between them, spread across the border by up to `reach`.
    let mut border = |a: Point, b: Point| -> Vec<Point> {
        let mut pts = vec![a];
        let along = if a.x == b.x { (0, 1) } else { (1, 0) };
        for _ in 0..next(4) {
            let t = 1 + next(side - 1);
            let off = next(2 * reach + 1) - reach;
            let q = p(
                a.x + along.0 * t + along.1 * off,
                a.y + along.1 * t + along.0 * off,
            );
            if !pts.contains(&q) && q != b {
                pts.push(q);
            }
        }
        pts.push(b);
        pts
    };
    let corner = |i: i64, j: i64| p(i * side, j * side);
    let horizontal: Vec<Vec<Vec<Point>>> = (0..=m)
        .map(|j| {
            (0..m)
                .map(|i| border(corner(i, j), corner(i + 1, j)))
                .collect()
        })
        .collect();
    let vertical: Vec<Vec<Vec<Point>>> = (0..=m)
        .map(|i| {
            (0..m)
                .map(|j| border(corner(i, j), corner(i, j + 1)))
                .collect()
        })
        .collect();
    let mut rings = Vec::new();
    for j in 0..m as usize {
        for i in 0..m as usize {
            let kind = next(10);
            if kind == 0 {
                continue;
            }
            // Bottom left to right, right side up, top right to left, left side down.
            let mut ring: Vec<Point> = Vec::new();
            let mut add = |pts: &[Point], reversed: bool| {
                let mut run: Vec<Point> = pts.to_vec();
                if reversed {
                    run.reverse();
                }
                ring.extend_from_slice(&run[..run.len() - 1]);
            };
            add(&horizontal[j][i], false);
            add(&vertical[i + 1][j], false);
            add(&horizontal[j + 1][i], true);
            add(&vertical[i][j], true);
            if kind == 1 {
                ring.reverse();
            }
            // No point twice in a row (a border point may land on a corner's neighbour).
            ring.dedup();
            while ring.len() > 1 && ring[0] == ring[ring.len() - 1] {
                ring.pop();
            }
            if ring.len() >= 3 {
                rings.push((ring, next(2) as usize, next(6) != 0));
            }
        }
    }
    rings
}

/// A fan of wedges around a hub (more chain ends there than [`super::super::hubs`]
/// leaves to the sweep), each spoke shared by two neighbouring wedges, some bent (a
/// point on the spoke off its line), and rings that visit the hub twice (two wedges as
/// one ring), watched or not.
fn fan_scene(seed: u64) -> Vec<(Vec<Point>, usize, bool)> {
    let mut next = crate::test_rng::uniform(seed);
    let hub = p(0, 0);
    let wedges = 20 + next(12) as usize;
    // Spoke ends on a square of half-side 40 around the hub, counter-clockwise.
    let rim: Vec<Point> = (0..wedges)
        .map(|k| {
            let t = (k as i64 * 320) / wedges as i64;
            match t / 80 {
                0 => p(40, -40 + t),
                1 => p(40 - (t - 80), 40),
                2 => p(-40, 40 - (t - 160)),
                _ => p(-40 + (t - 240), -40),
            }
        })
        .collect();
    let spokes: Vec<Vec<Point>> = rim
        .iter()
        .map(|&r| {
            let mut s = vec![hub];
            if next(3) == 0 {
                let (mx, my) = (r.x / 2, r.y / 2);
                let bend = p(mx + next(5) - 2, my + next(5) - 2);
                if bend != hub && bend != r {
                    s.push(bend);
                }
            }
            s.push(r);
            s
        })
        .collect();
    let mut rings = Vec::new();
    let mut k = 0;
    while k < wedges {
        // Wedge k: out along spoke k, across the rim, back along spoke k + 1.
        let wedge = |k: usize| -> Vec<Point> {
            let mut w = spokes[k].clone();
            let back = &spokes[(k + 1) % wedges];
            w.extend(back.iter().rev().take(back.len() - 1));
            w
        };
        let mut ring = wedge(k);
        let mut step = 1;
        if next(4) == 0 && k + 2 < wedges {
            // Wedges k and k + 2 as one ring: it visits the hub twice.
            ring.extend(wedge(k + 2));
            step = 3;
        }
        if next(3) != 0 {
            rings.push((ring, next(2) as usize, next(5) != 0));
        }
        k += step;
    }
    rings
}

/// The pieces as their points and windings, in order.
fn pieces(arr: &Arrangement) -> Vec<(Vec<Point>, [i32; 2])> {
    arr.pieces
        .iter()
        .map(|q| (arr.pts[q.start as usize..q.end as usize].to_vec(), q.wind))
        .collect()
}

fn noded(rings: &[RingInput<'_>], track: bool, merge: bool) -> NodedPieces {
    node_rings_merging(rings, track, merge).expect("the scenes node")
}

/// Merging changes nothing the steps after the noder read, for the scenes of `make`:
/// the same pieces in the same order with the same windings, the same rings found
/// meeting themselves, and the same classes under every fill rule. Returns how many
/// scenes had tracked copies and how many watched rings were found meeting themselves
/// in those.
fn node_alike(make: impl Fn(u64) -> Vec<(Vec<Point>, usize, bool)>, seeds: u64) -> (usize, usize) {
    let (mut scenes_tracked, mut nonsimple) = (0, 0);
    for seed in 0..seeds {
        let rings = make(seed);
        let inputs = inputs(&rings);
        let tracked = SharedEdges::find(&inputs, true).is_some_and(|s| s.tracks_copies());
        scenes_tracked += usize::from(tracked);
        for track in [false, true] {
            let (with, without) = (noded(&inputs, track, true), noded(&inputs, track, false));
            let (a, b) = (&with.arrangement, &without.arrangement);
            assert_eq!(pieces(a), pieces(b), "seed {seed}, track {track}");
            assert_eq!(with.nonsimple_rings, without.nonsimple_rings, "seed {seed}");
            if track && tracked {
                nonsimple += with.nonsimple_rings.len();
            }
            for fill in [
                None,
                Some(FillRule::EvenOdd),
                Some(FillRule::NonZero),
                Some(FillRule::Positive),
                Some(FillRule::Negative),
            ] {
                let classes = |arr| classify(arr, [fill, fill]).map(|(c, _)| c).ok();
                assert_eq!(classes(a), classes(b), "seed {seed}, {fill:?}");
            }
        }
    }
    (scenes_tracked, nonsimple)
}

#[test]
fn merged_and_unmerged_scenes_node_alike() {
    let (tracked, _) = node_alike(scene, 300);
    // The L shapes are watched and not convex: most scenes track copies.
    assert!(tracked > 150, "{tracked} of 300");
}

#[test]
fn merged_and_unmerged_parcel_layers_node_alike() {
    // Parcels whose borders are shared polylines: rings that cross and touch themselves
    // and their neighbours, watched; the self-contacts found are the same either way.
    let (tracked, nonsimple) = node_alike(parcel_scene, 400);
    assert!(tracked > 350, "{tracked} of 400");
    assert!(nonsimple > 200, "{nonsimple} self-contacts");
}

#[test]
fn merged_and_unmerged_fans_node_alike() {
    // Wedges sharing their spokes at a hub, some rings visiting it twice.
    let (tracked, nonsimple) = node_alike(fan_scene, 150);
    assert!(tracked > 60, "{tracked} of 150");
    assert!(nonsimple > 20, "{nonsimple} self-contacts");
}
