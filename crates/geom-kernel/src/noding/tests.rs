//! The noder against brute force: pieces meet only at their ends, the sweep reports
//! every pair of chains that meets, and self-contact of watched rings is found.

mod certificate;
mod hubs;
mod settled;
mod shared;

use super::build::{bbox_of, build_chains, is_junction, Chain, DERIVED};
use super::hubs::Hubs;
use super::pairs::chain_pairs;
use super::self_contact::NO_TRACKED_RINGS;
use super::{node_rings, NodedPieces, RingInput};
use crate::arrangement::{Arrangement, Piece, Segment};
use crate::grid::Point;
use crate::predicates::orient;
use std::cmp::Ordering;

fn p(x: i64, y: i64) -> Point {
    Point { x, y }
}

fn ring(v: &[(i64, i64)]) -> Vec<Point> {
    v.iter().map(|&(x, y)| p(x, y)).collect()
}

/// `rings` (each with its operand) as the noder's inputs, ring `t` tagged `t` and
/// watched where `watch(t)`.
fn inputs_of(rings: &[(Vec<Point>, usize)], watch: impl Fn(usize) -> bool) -> Vec<RingInput<'_>> {
    rings
        .iter()
        .enumerate()
        .map(|(t, (pts, op))| RingInput {
            pts,
            operand: *op,
            tag: t as u32,
            watch: watch(t),
        })
        .collect()
}

fn node(rings: &[(Vec<Point>, usize)], track: bool) -> NodedPieces {
    node_rings(&inputs_of(rings, |_| true), track).unwrap()
}

/// Pieces meet only at their ends: no vertex of one lies on another except at both
/// pieces' ends, and no two edges cross.
fn assert_noded(arr: &Arrangement) {
    let edges: Vec<(usize, Point, Point)> = arr
        .pieces
        .iter()
        .enumerate()
        .flat_map(|(k, q)| {
            let pts = arr.points(q);
            pts.windows(2).map(move |w| (k, w[0], w[1]))
        })
        .collect();
    for (x, &(k, a, b)) in edges.iter().enumerate() {
        for &(l, c, d) in &edges[x + 1..] {
            let s = Segment::directed(a, b, 0, 0);
            let t = Segment::directed(c, d, 0, 1);
            assert!(
                crate::pair_predicates::pair_cuts(&s, &t).is_none(),
                "{a:?}-{b:?} and {c:?}-{d:?} meet"
            );
            if k != l {
                for v in [a, b] {
                    if v == c || v == d {
                        let ends =
                            |q: &Piece| [arr.pts[q.start as usize], arr.pts[q.end as usize - 1]];
                        assert!(
                            ends(&arr.pieces[k]).contains(&v) && ends(&arr.pieces[l]).contains(&v),
                            "{v:?} is inside a piece"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_ring_is_two_monotone_chains_and_one_piece_each() {
    let square = ring(&[(0, 0), (4, 0), (4, 4), (0, 4)]);
    let noded = node(&[(square, 0)], true);
    // Alone, a ring is its two chains, untouched.
    assert_eq!(noded.arrangement.pieces.len(), 2);
    assert!(noded.nonsimple_rings.is_empty());
}

#[test]
fn crossing_squares_are_cut_at_the_crossings_only() {
    let a = ring(&[(0, 0), (10, 0), (10, 1), (10, 2), (10, 10), (0, 10)]);
    let b = ring(&[(5, 5), (15, 5), (15, 15), (5, 15)]);
    let noded = node(&[(a, 0), (b, 1)], true);
    assert_noded(&noded.arrangement);
    // Each square: its two chains, each with one edge cut at a crossing into two
    // fragments — the uncut run before and after stay whole (three vertices of A's
    // first chain in one piece).
    assert_eq!(noded.arrangement.pieces.len(), 12);
    let arr = &noded.arrangement;
    assert!(arr
        .pieces
        .iter()
        .any(|q| arr.points(q) == [p(0, 0), p(10, 0), p(10, 1), p(10, 2)]));
}

#[test]
fn shared_edges_merge_with_both_windings() {
    let a = ring(&[(0, 0), (4, 0), (4, 4), (0, 4)]);
    let b = ring(&[(4, 1), (8, 1), (8, 3), (4, 3)]);
    let noded = node(&[(a, 0), (b, 1)], false);
    let arr = &noded.arrangement;
    assert_noded(arr);
    let shared = arr
        .pieces
        .iter()
        .find(|q| arr.points(q) == [p(4, 1), p(4, 3)])
        .unwrap();
    assert_eq!(shared.wind, [1, -1]);
}

#[test]
fn an_edge_run_once_each_way_cancels() {
    // Two squares of one operand sharing the edge x = 4: it bounds nothing.
    let a = ring(&[(0, 0), (4, 0), (4, 4), (0, 4)]);
    let b = ring(&[(4, 0), (8, 0), (8, 4), (4, 4)]);
    let noded = node(&[(a, 0), (b, 0)], false);
    let arr = &noded.arrangement;
    assert_noded(arr);
    assert!(arr
        .pieces
        .iter()
        .all(|q| arr.points(q) != [p(4, 0), p(4, 4)]));
    assert!(arr.pieces.iter().all(|q| q.wind != [0, 0]));
}

#[test]
fn a_ring_through_one_vertex_twice_is_reported_non_simple() {
    // (2, 2) is visited twice: inside a chain once, where the ring turns the other time.
    let touching = ring(&[(0, 0), (2, 2), (4, 0), (4, 4), (2, 2), (0, 4)]);
    let simple = ring(&[(10, 0), (14, 0), (14, 4)]);
    let noded = node(&[(touching, 0), (simple, 0)], true);
    assert_eq!(noded.nonsimple_rings, vec![0]);
}

/// Visited twice where the ring turns both times, back in x once and forward once:
/// every pair of its chains there is one chain ending where the other starts, the
/// pairs the sweep settles unless it watches the ring.
#[test]
fn a_ring_turning_twice_at_one_vertex_is_reported_non_simple() {
    let touching = ring(&[
        (0, -1),
        (0, 0),
        (2, 1),
        (0, 2),
        (0, 3),
        (6, 3),
        (6, 2),
        (4, 2),
        (2, 1),
        (4, 0),
        (6, 0),
        (6, -1),
    ]);
    let simple = ring(&[(10, 0), (14, 0), (14, 4)]);
    let noded = node(&[(touching, 0), (simple, 0)], true);
    assert_eq!(noded.nonsimple_rings, vec![0]);
}

#[test]
fn bowtie_is_reported_non_simple() {
    let noded = node(&[(ring(&[(0, 0), (4, 4), (4, 0), (0, 4)]), 0)], true);
    assert_eq!(noded.nonsimple_rings, vec![0]);
    assert_noded(&noded.arrangement);
}

#[test]
fn touching_vertices_become_piece_ends() {
    // Two diamonds sharing the vertex (4, 2), which is inside a chain of each.
    let a = ring(&[(0, 2), (2, 0), (4, 2), (2, 4)]);
    let b = ring(&[(4, 2), (6, 0), (8, 2), (6, 4)]);
    let c = ring(&[(3, -3), (5, -3), (5, 7), (3, 7)]);
    let noded = node(&[(a, 0), (b, 1), (c, 1)], false);
    assert_noded(&noded.arrangement);
}

/// A vertex inside a chain at the point a crossing of two other edges rounds to (not
/// on either edge): only the fragments of the pass after meet it, and the chain must
/// still be cut there.
#[test]
fn a_vertex_at_a_rounded_crossing_ends_pieces() {
    // (0, 0)-(4, 3) crosses (0, 3)-(4, 0) at (2, 1.5), which rounds to (2, 2); the
    // third ring rises through (2, 2) on both sides, so it is inside one chain (and
    // passes through the cell of no other vertex).
    let rings = vec![
        (ring(&[(0, 0), (4, 3), (4, -5)]), 0),
        (ring(&[(0, 3), (4, 0), (-3, -4)]), 1),
        (ring(&[(-4, 0), (2, 2), (6, 10), (-10, 12)]), 1),
    ];
    let noded = node(&rings, false);
    let arr = &noded.arrangement;
    assert_noded(arr);
    let ends_at = |v: Point| {
        arr.pieces
            .iter()
            .filter(|q| arr.pts[q.start as usize] == v || arr.pts[q.end as usize - 1] == v)
            .count()
    };
    // Two fragments of each crossing edge and the two sides of the third ring.
    assert_eq!(ends_at(p(2, 2)), 6);
}

/// Snap rounding: an edge through the cell of a rounded crossing is cut at it, though
/// it touches neither crossing edge there.
#[test]
fn an_edge_through_a_hot_cell_is_cut_there() {
    // Two nearly flat edges cross at (0, 0.5), which rounds to (0, 1); the third ring's
    // first edge passes 0.05 below that point and crosses the two only at x = 4.7.
    let rings = vec![
        (ring(&[(-1000, 0), (1000, 1), (0, -3000)]), 0),
        (ring(&[(-1000, 1), (1000, 0), (0, 3000)]), 1),
        (ring(&[(-11, 2), (10, 0), (30, 40)]), 0),
    ];
    let noded = node(&rings, false);
    let arr = &noded.arrangement;
    assert_noded(arr);
    // The edge's part left of the cell runs to the hot point, not past it to (5, 1).
    let edge = [p(-11, 2), p(0, 1)];
    assert!(arr
        .pieces
        .iter()
        .any(|q| arr.points(q).windows(2).any(|w| w == edge)));
}

/// Every vertex is a hot pixel: an edge passing half a unit from another ring's vertex,
/// touching nothing, is cut there, and the pieces of both end at the vertex.
#[test]
fn an_edge_through_a_vertex_cell_is_cut_at_the_vertex() {
    // (0, 0)-(10, 1) passes (5, 0.5), on the cell of (5, 0), whose ring lies below.
    let rings = vec![
        (ring(&[(0, 0), (10, 1), (0, 8)]), 0),
        (ring(&[(5, 0), (4, -9), (6, -9)]), 1),
    ];
    let noded = node(&rings, false);
    let arr = &noded.arrangement;
    assert_noded(arr);
    assert!(has_segment(arr, p(0, 0), p(5, 0)) && has_segment(arr, p(5, 0), p(10, 1)));
}

/// Whether a piece of `arr` has the segment `a`-`b` (either way).
fn has_segment(arr: &Arrangement, a: Point, b: Point) -> bool {
    arr.pieces
        .iter()
        .any(|q| arr.points(q).windows(2).any(|w| w == [a, b] || w == [b, a]))
}

/// An edge crossing another just beside the other's end, in the end's cell, is cut at
/// that end and not at the rounded crossing: the crossing of (0, 0)-(10, 1) with
/// (5, 0)-(6, 9) is near (5.05, 0.505), which would round to (5, 1) and bend both.
#[test]
fn a_crossing_in_the_cell_of_an_end_is_made_at_the_end() {
    let rings = vec![
        (ring(&[(0, 0), (10, 1), (0, 8)]), 0),
        (ring(&[(5, 0), (6, 9), (3, 9)]), 1),
    ];
    let noded = node(&rings, false);
    let arr = &noded.arrangement;
    assert_noded(arr);
    let points: Vec<Point> = arr
        .pieces
        .iter()
        .flat_map(|q| arr.points(q).to_vec())
        .collect();
    assert!(!points.contains(&p(5, 1)), "{points:?}");
    // The cut edge runs through (5, 0); (5, 0)-(6, 9) leaves from there (to where it
    // crosses the ring's far side).
    assert!(has_segment(arr, p(0, 0), p(5, 0)) && has_segment(arr, p(5, 0), p(10, 1)));
    assert!(arr
        .pieces
        .iter()
        .any(|q| arr.points(q)[..2] == [p(5, 0), p(5, 4)]));
}

#[test]
fn rounded_crossings_are_renoded() {
    let mut rings = Vec::new();
    for k in 0..12i64 {
        rings.push((
            ring(&[
                (-1000 + 7 * k, -999 + k * k),
                (1000 - 3 * k, 1001 - 5 * k),
                (1000 - 3 * k, 1002 - 5 * k),
            ]),
            0,
        ));
        rings.push((
            ring(&[
                (-1000 + k, 1000 - 13 * k),
                (1000 + 2 * k, -1000 + k),
                (1000 + 2 * k, -999 + k),
            ]),
            1,
        ));
    }
    let noded = node(&rings, false);
    assert_noded(&noded.arrangement);
}

/// Whether two closed segments have a point in common.
fn segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool {
    let within = |p: Point, q: Point, r: Point| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    // Each line separates the other's ends (a crossing, or an end on the other's
    // interior), or an end lies on the other segment (collinear cases included).
    (o1 == Ordering::Equal && within(a, b, c))
        || (o2 == Ordering::Equal && within(a, b, d))
        || (o3 == Ordering::Equal && within(c, d, a))
        || (o4 == Ordering::Equal && within(c, d, b))
        || (o1 != o2 && o3 != o4)
}

/// Makes the chains a later pass's: one edge in `one_in` cut out as a segment (dirty or
/// not), and some chains dirty.
fn as_a_later_pass(
    pts: &mut Vec<Point>,
    chains: &mut Vec<Chain>,
    one_in: i64,
    next: &mut impl FnMut(i64) -> i64,
) {
    let mut cut = Vec::new();
    for ch in chains.iter() {
        for i in ch.start..ch.end - 1 {
            if next(one_in) == 0 {
                let start = pts.len() as u32;
                let (a, b) = (pts[i as usize], pts[i as usize + 1]);
                pts.extend([a, b]);
                cut.push(Chain {
                    start,
                    end: start + 2,
                    dirty: next(2) == 0,
                    pos: DERIVED,
                    bbox: bbox_of(&[a, b]),
                    ..*ch
                });
            }
        }
    }
    for ch in chains.iter_mut() {
        ch.dirty = next(4) == 0;
    }
    chains.extend(cut);
}

/// The sweep reports every pair of chains with edges that meet (spiky rings whose
/// long edges cross many bands, squares sharing edges and corners), once; in a later
/// pass, pairs with a dirty chain; less segment pairs that meet end to end only (but
/// for pairs of one ring when watching rings for self-contact).
#[test]
fn chain_pairs_finds_every_meeting_pair_once() {
    let mut next = crate::test_rng::uniform(5);
    for case in 0..30 {
        let scale = [8, 1000, 1 << 40][case % 3];
        let mut rings: Vec<Vec<Point>> = Vec::new();
        for _ in 0..6 {
            // A star: long edges in every direction.
            let n = 3 + next(12) as usize;
            let (cx, cy) = (next(scale), next(scale));
            let mut r: Vec<Point> = (0..n)
                .map(|i| {
                    let t = i as f64 / n as f64 * std::f64::consts::TAU;
                    let len = (1 + next(scale)) as f64 * if i % 2 == 0 { 1.0 } else { 0.1 };
                    p(cx + (len * t.cos()) as i64, cy + (len * t.sin()) as i64)
                })
                .collect();
            r.dedup();
            if r.len() >= 3 && r[0] != r[r.len() - 1] {
                rings.push(r);
            }
        }
        for _ in 0..4 {
            let (x, y, w) = (next(4) * scale / 8, next(4) * scale / 8, scale / 8 + 1);
            rings.push(vec![p(x, y), p(x + w, y), p(x + w, y + w), p(x, y + w)]);
        }
        let inputs: Vec<RingInput<'_>> = rings
            .iter()
            .enumerate()
            .map(|(t, r)| RingInput {
                pts: r,
                operand: t % 2,
                tag: t as u32,
                watch: t % 2 == 0,
            })
            .collect();
        let (mut pts, mut chains) = (Vec::new(), Vec::new());
        build_chains(&inputs, None, &mut pts, &mut chains);
        if case % 2 == 1 {
            as_a_later_pass(&mut pts, &mut chains, 3, &mut next);
        }
        chains.sort_by_key(|c| c.bbox.x0);
        let all = case % 2 == 0;
        let track = case % 4 == 0;
        let mut reported = std::collections::HashMap::new();
        let track_with = track.then_some(&NO_TRACKED_RINGS);
        chain_pairs(
            &pts,
            &chains,
            all,
            track_with,
            &Hubs::default(),
            None,
            |c, d| {
                *reported.entry((c.min(d), c.max(d))).or_insert(0) += 1;
                true
            },
        );
        assert!(
            reported.values().all(|&k| k == 1),
            "case {case}: a pair twice"
        );
        for c in 0..chains.len() {
            for d in c + 1..chains.len() {
                let (cc, dc) = (&chains[c], &chains[d]);
                if !all && !cc.dirty && !dc.dirty {
                    continue;
                }
                let (pc, pd) = (
                    &pts[cc.start as usize..cc.end as usize],
                    &pts[dc.start as usize..dc.end as usize],
                );
                let mut meet = false;
                // Settled in the sweep unless watched for self-contact.
                let mut only_shared_end =
                    pc.len() == 2 && pd.len() == 2 && !(track && cc.watch && cc.tag == dc.tag);
                for s in pc.windows(2) {
                    for t in pd.windows(2) {
                        if segments_meet(s[0], s[1], t[0], t[1]) {
                            meet = true;
                        }
                    }
                }
                if only_shared_end {
                    let shared = pc.iter().filter(|v| pd.contains(v)).count();
                    let other = pd.iter().find(|v| !pc.contains(v));
                    only_shared_end = shared == 1
                        && other.is_some_and(|&o| orient(pc[0], pc[1], o) != Ordering::Equal);
                }
                // One after the other in sweep order: they can share only an end of
                // both (settled unless watched and not where a ring turns).
                let (c0, c1, d0, d1) = (pc[0], pc[pc.len() - 1], pd[0], pd[pd.len() - 1]);
                let at = if c1 <= d0 { c1 } else { c0 };
                let ordered = (c1 <= d0 || d1 <= c0)
                    && !(track && cc.watch && cc.tag == dc.tag && !is_junction(cc, dc, at, &pts));
                if meet && !only_shared_end && !ordered {
                    assert!(
                        reported.contains_key(&(c, d)),
                        "case {case}: chains {c} and {d} meet, not reported"
                    );
                }
            }
        }
    }
}

/// Many long thin triangles in a box a few units wide: nearly every crossing rounds,
/// fragments land on one another, end to end and collinear, and the later passes
/// (where segment pairs meeting end to end are settled in the sweep itself) must
/// still leave no contact but shared ends.
#[test]
fn crowded_rounded_crossings_settle() {
    let mut next = crate::test_rng::uniform(11);
    for _case in 0..20 {
        let rings: Vec<(Vec<Point>, usize)> = (0..16)
            .map(|k| {
                let (a, b) = (p(next(3), next(24)), p(21 + next(3), next(24)));
                let c = p(b.x - next(2), b.y + 1);
                (vec![a, b, c], k % 2)
            })
            .collect();
        let noded = node(&rings, false);
        assert_noded(&noded.arrangement);
    }
}

/// Near the grid's limit the crossings round to grid points that are doubles, so the
/// noded arrangement converts to `f64` exactly (with plain rounding to the grid, the
/// conversion moved vertices again, by up to 64 units, and noded answers came out
/// crossing in `f64`).
#[test]
fn crossings_near_the_limit_round_to_doubles() {
    use crate::grid::is_representable;
    let mut raw = crate::test_rng::raw(7);
    let mut next = || {
        // A double in [2^58, 2^60): the coordinates of input vertices there.
        let v = (1i64 << 58) + ((raw() >> 6) as i64).rem_euclid(3 << 58);
        v & !((1 << 7) - 1)
    };
    let rings: Vec<(Vec<Point>, usize)> = (0..14)
        .map(|k| ((0..3).map(|_| p(next(), next())).collect(), k % 2))
        .collect();
    let noded = node(&rings, false);
    let arr = &noded.arrangement;
    assert!(arr.pieces.len() > 100, "{}", arr.pieces.len());
    assert_noded(arr);
    for q in &arr.pieces {
        for v in arr.points(q) {
            assert!(is_representable(v.x) && is_representable(v.y), "{v:?}");
        }
    }
}
