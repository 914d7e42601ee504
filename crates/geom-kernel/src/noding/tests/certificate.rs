//! The certificate against a full second pass, and the snap from the near pairs
//! against the search over all chains.

use crate::grid::Point;
use crate::noding::build::build_chains;
use crate::noding::certificate::{agrees_with_full_pass, certify_cuts};
use crate::noding::contacts::{compare, Found, Marks, Pass};
use crate::noding::cut::apply_cuts;
use crate::noding::hubs::Hubs;
use crate::noding::near::{margin, NearPairs};
use crate::noding::snap::{snap_from_near_pairs, snap_to_hot_pixels, snaps_as_the_search};
use crate::noding::spikes::Spikes;
use crate::noding::RingInput;

fn p(x: i64, y: i64) -> Point {
    Point { x, y }
}

/// The first pass over `rings` recording its near pairs, its hot pixels found from
/// them ([`snap_from_near_pairs`], checked against the search over all chains), its
/// cuts applied: `None` without cuts, else whether [`certify_cuts`] certified them and
/// whether a full second pass agrees (finds no cut and marks the same vertices).
fn certify(rings: &[Vec<Point>]) -> Option<(bool, bool)> {
    let inputs: Vec<RingInput<'_>> = rings
        .iter()
        .enumerate()
        .map(|(t, pts)| RingInput {
            pts,
            operand: t % 2,
            tag: t as u32,
            watch: false,
        })
        .collect();
    let (mut pts, mut chains) = (Vec::new(), Vec::new());
    build_chains(&inputs, None, &mut pts, &mut chains);
    let mut marks = Marks::default();
    marks.nodes.grow(pts.len());
    let mut found = Found::default();
    let mut near = NearPairs {
        margin: margin(&pts),
        pairs: Vec::new(),
    };
    let pass = Pass {
        pts: &pts,
        chains: &chains,
        all: true,
        track: None,
        stop_before: 0,
        hubs: &Hubs::default(),
        spikes: &Spikes::default(),
    };
    compare(&pass, &mut found, &mut marks, &mut near);
    let before = found.cuts.len();
    if snap_from_near_pairs(&pts, &chains, &near, &mut found) {
        assert!(
            snaps_as_the_search(&pts, &chains, &found, before),
            "snap missed a cut"
        );
    } else {
        snap_to_hot_pixels(&pts, &chains, &mut found);
    }
    if found.cuts.is_empty() {
        return None;
    }
    let mut cut_edges = Vec::new();
    let cut = apply_cuts(&mut pts, &chains, found.cuts, Some(&mut cut_edges)).in_x0_order();
    let mut nodes = marks.nodes;
    nodes.grow(pts.len());
    let before = nodes.clone();
    let certified = certify_cuts(&pts, &chains, &cut_edges, &near, &mut nodes);
    Some((
        certified,
        agrees_with_full_pass(&pts, &cut, &before, &nodes),
    ))
}

/// Scenes whose rounded crossings crowd (thin triangles a few cells across, at unit
/// cells and at 128-unit cells near the grid's limit), spiky stars over squares (long
/// edges cut many times, vertical and horizontal edges at chain ends), and a ring
/// against itself turned a little: whatever the near pairs certify, a full second
/// pass confirms. Many are certified, and among the crowded scenes some need the
/// second pass (their rounded fragments meet anew), which the check must not have
/// certified.
#[test]
fn near_pairs_certify_only_what_a_full_pass_confirms() {
    let mut next = crate::test_rng::uniform(23);
    let (mut certified, mut needed, mut scenes) = (0, 0, 0);
    for case in 0..360 {
        let rings: Vec<Vec<Point>> = match case % 6 {
            0 | 1 => {
                // Cells of one unit, or of 128 units in [2^59, 2^60).
                let (base, cell) = if case % 6 == 0 {
                    (0, 1)
                } else {
                    (1i64 << 59, 128)
                };
                let at = |x: i64, y: i64| p(base + x * cell, base + y * cell);
                (0..16)
                    .map(|_| {
                        let (a, b) = ((next(3), next(24)), (21 + next(3), next(24)));
                        let c = (b.0 - next(2), b.1 + 1);
                        vec![at(a.0, a.1), at(b.0, b.1), at(c.0, c.1)]
                    })
                    .collect()
            }
            2 => {
                let mut rings: Vec<Vec<Point>> = (0..3)
                    .map(|_| {
                        let n = 5 + 2 * next(8) as usize;
                        let (cx, cy) = (500 + next(200), 500 + next(200));
                        let mut r: Vec<Point> = (0..n)
                            .map(|i| {
                                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                                let len = if i % 2 == 0 {
                                    300.0 + next(200) as f64
                                } else {
                                    20.0
                                };
                                p(cx + (len * t.cos()) as i64, cy + (len * t.sin()) as i64)
                            })
                            .collect();
                        r.dedup();
                        r
                    })
                    .collect();
                for k in 0..12 {
                    let (x, y, w) = (200 + 50 * (k % 4), 200 + 50 * (k / 4), 30 + next(30));
                    rings.push(vec![p(x, y), p(x + w, y), p(x + w, y + w), p(x, y + w)]);
                }
                rings
            }
            4 | 5 => {
                // Rings through one apex, nearly parallel there (a fan of single
                // edges, or peaks of two-edge chains meeting end to start), and short
                // edges crossing them where they are within a cell of each other.
                let mut rings: Vec<Vec<Point>> = (0..6)
                    .map(|_| {
                        let (y0, y1) = (next(41) - 20, next(41) - 20);
                        if case % 6 == 4 {
                            vec![p(0, 0), p(1000, y0), p(999, y0 + 1 + next(3))]
                        } else {
                            let (m0, m1) = (y0 / 2 - next(2), y1 / 2 - next(2));
                            let low = -40 - next(20);
                            vec![
                                p(-1000, y0 - 30),
                                p(-500, m0 - 15),
                                p(0, 0),
                                p(500, m1 - 15),
                                p(1000, y1 - 30),
                                p(0, low - 1000),
                            ]
                        }
                    })
                    .collect();
                for _ in 0..6 {
                    let (x, y) = (next(25) - 12, next(9) - 4);
                    rings.push(vec![
                        p(x, y),
                        p(x + 1 + next(3), y + next(7) - 3),
                        p(x + next(3) - 1, y + 4 + next(4)),
                    ]);
                }
                rings
            }
            _ => {
                let n = 40 + next(40) as usize;
                let ring: Vec<(f64, f64)> = (0..n)
                    .map(|i| {
                        let t = i as f64 / n as f64 * std::f64::consts::TAU;
                        let r = 1e6 * (1.0 + 0.3 * ((5 * i) as f64).sin());
                        (r * t.cos(), r * t.sin())
                    })
                    .collect();
                let turn = 1e-6 * (1 + next(50)) as f64;
                let (c, s) = (turn.cos(), turn.sin());
                let a: Vec<Point> = ring.iter().map(|&(x, y)| p(x as i64, y as i64)).collect();
                let b = ring
                    .iter()
                    .map(|&(x, y)| p((x * c - y * s) as i64, (x * s + y * c) as i64))
                    .collect();
                vec![a, b]
            }
        };
        let rings: Vec<Vec<Point>> = rings.into_iter().filter(|r| r.len() >= 3).collect();
        let Some((ok, agrees)) = certify(&rings) else {
            continue;
        };
        scenes += 1;
        assert!(
            !ok || agrees,
            "case {case}: certified, but a full pass finds more"
        );
        certified += usize::from(ok);
        needed += usize::from(!agrees);
    }
    assert!(scenes >= 200, "{scenes} scenes with cuts");
    assert!(certified * 3 >= scenes, "{certified} of {scenes} certified");
    assert!(needed > 0, "no scene needed a second pass");
}
