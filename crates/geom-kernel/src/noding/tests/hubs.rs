//! The sweep with hubs against the sweep without: a pass finds the same cuts, hot
//! pixels, interior marks and self-contacts, and no pair twice.

use crate::grid::Point;
use crate::noding::build::{build_chains, Chain};
use crate::noding::contacts::{compare, Found, Marks, NoRecord, Pass};
use crate::noding::hubs::{Hubs, HUB_MIN};
use crate::noding::pairs::chain_pairs;
use crate::noding::self_contact::NO_TRACKED_RINGS;
use crate::noding::spikes::Spikes;
use crate::noding::tests::{as_a_later_pass, assert_noded, node};
use std::collections::HashMap;

fn p(x: i64, y: i64) -> Point {
    Point { x, y }
}

/// A scene around hubs: fans of wedges (alternately of two operands, a few of them in
/// both), some spokes leaving the hub in one direction (collinear, of different
/// lengths), rings that visit a hub several times (petals of one ring), and triangles
/// crossing it all.
fn scene(next: &mut impl FnMut(i64) -> i64, scale: i64) -> Vec<(Vec<Point>, usize)> {
    let mut rings = Vec::new();
    for _ in 0..1 + next(2) {
        let hub = p(next(scale), next(scale));
        let n = HUB_MIN as i64 + next(40);
        let radius = scale / 2 + 8;
        // Rim points in order of angle, some on a spoke's line (half its length).
        let rim: Vec<Point> = (0..n)
            .map(|k| {
                let t = (k as f64 + 0.4 * (next(100) as f64 / 100.0)) / n as f64
                    * std::f64::consts::TAU;
                let r = if next(6) == 0 { radius / 2 } else { radius } as f64;
                p(hub.x + (r * t.cos()) as i64, hub.y + (r * t.sin()) as i64)
            })
            .collect();
        for k in 0..n as usize {
            let (a, b) = (rim[k], rim[(k + 1) % n as usize]);
            if a == b || a == hub || b == hub {
                continue;
            }
            let op = k % 2;
            rings.push((vec![hub, a, b], op));
            if next(8) == 0 {
                rings.push((vec![hub, a, b], 1 - op));
            }
        }
        // Collinear spokes: a thin wedge along the line of an existing rim point.
        for _ in 0..next(3) {
            let a = rim[next(n) as usize];
            let (dx, dy) = (a.x - hub.x, a.y - hub.y);
            let far = p(hub.x + 2 * dx, hub.y + 2 * dy);
            let side = p(far.x - dy.signum(), far.y + dx.signum());
            if side != far {
                rings.push((vec![hub, far, side], next(2) as usize));
            }
        }
        // A flower: one ring visiting the hub three times, turning back in x there each
        // time (its petals all to the right), so that the hub ends its chains.
        if next(2) == 0 {
            let mut flower = Vec::new();
            for k in 0..3 {
                let t = (k as f64 - 1.0) * 0.6;
                let r = radius as f64 * 0.7;
                flower.push(hub);
                flower.push(p(
                    hub.x + (r * t.cos()) as i64,
                    hub.y + (r * t.sin()) as i64,
                ));
                flower.push(p(
                    hub.x + (r * (t + 0.3).cos()) as i64,
                    hub.y + (r * (t + 0.3).sin()) as i64,
                ));
            }
            rings.push((flower, next(2) as usize));
        }
    }
    for _ in 0..next(4) {
        let t: Vec<Point> = (0..3)
            .map(|_| p(next(2 * scale), next(2 * scale)))
            .collect();
        if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
            rings.push((t, next(2) as usize));
        }
    }
    rings
}

/// What a pass finds, normalized: cuts and hot pixels sorted, the marks inside chains,
/// the self-contacts.
type Outcome = (Vec<(u32, u32, Point)>, Vec<Point>, Vec<usize>, Vec<u32>);

fn pass_outcome(pts: &[Point], chains: &[Chain], all: bool, track: bool, hubs: &Hubs) -> Outcome {
    let mut found = Found::default();
    let mut marks = Marks::default();
    marks.nodes.grow(pts.len());
    let pass = Pass {
        pts,
        chains,
        all,
        track: track.then_some(&NO_TRACKED_RINGS),
        stop_before: 0,
        hubs,
        spikes: &Spikes::default(),
    };
    compare(&pass, &mut found, &mut marks, NoRecord);
    let mut cuts: Vec<_> = found
        .cuts
        .iter()
        .map(|c| (c.edge.chain, c.edge.edge, c.at))
        .collect();
    cuts.sort_unstable();
    cuts.dedup();
    found.hot.sort_unstable();
    found.hot.dedup();
    let mut inside = Vec::new();
    for ch in chains {
        let mut from = ch.start as usize + 1;
        while let Some(at) = marks.nodes.next(from, ch.end as usize - 1) {
            inside.push(at);
            from = at + 1;
        }
    }
    marks.nonsimple.sort_unstable();
    marks.nonsimple.dedup();
    (cuts, found.hot, inside, marks.nonsimple)
}

/// The chains of `rings`, and for odd cases a later pass's: some edges cut out as dirty
/// segments, some chains dirty.
fn chains_of(
    rings: &[(Vec<Point>, usize)],
    later: bool,
    next: &mut impl FnMut(i64) -> i64,
) -> (Vec<Point>, Vec<Chain>) {
    let inputs = super::inputs_of(rings, |t| t % 3 != 1);
    let (mut pts, mut chains) = (Vec::new(), Vec::new());
    build_chains(&inputs, None, &mut pts, &mut chains);
    if later {
        as_a_later_pass(&mut pts, &mut chains, 4, next);
        chains.sort_by_key(|c| c.bbox.x0);
    }
    (pts, chains)
}

#[test]
fn a_pass_with_hubs_finds_what_a_pass_without_finds() {
    let mut next = crate::test_rng::uniform(17);
    let mut with_hubs = 0;
    let mut with_pairs = 0;
    for case in 0..120 {
        let scale = [64, 10_000, 1 << 40][case % 3];
        let rings = scene(&mut next, scale);
        let later = case % 2 == 1;
        let (pts, chains) = chains_of(&rings, later, &mut next);
        let track = !later && case % 4 == 0;
        let hubs = Hubs::find(&pts, &chains, track.then_some(&NO_TRACKED_RINGS));
        with_hubs += usize::from(!hubs.is_empty());
        with_pairs += usize::from(!hubs.pairs.is_empty());
        let plain = pass_outcome(&pts, &chains, !later, track, &Hubs::default());
        let hubbed = pass_outcome(&pts, &chains, !later, track, &hubs);
        assert_eq!(plain, hubbed, "case {case}");
        let mut reported = HashMap::new();
        chain_pairs(
            &pts,
            &chains,
            !later,
            track.then_some(&NO_TRACKED_RINGS),
            &hubs,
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
    }
    // The scenes exercise what they are for.
    assert!(
        with_hubs > 100 && with_pairs > 50,
        "{with_hubs} {with_pairs}"
    );
}

#[test]
fn fans_node_through_their_hubs() {
    let mut next = crate::test_rng::uniform(23);
    for case in 0..12 {
        let rings = scene(&mut next, [64, 10_000, 1 << 40][case % 3]);
        let noded = node(&rings, case % 2 == 0);
        assert_noded(&noded.arrangement);
    }
}

#[test]
fn a_ring_through_a_hub_twice_is_reported_non_simple() {
    // Sixteen wedges around the origin, and a ring of two petals meeting there, where it
    // turns back in x both times (no chain passes through).
    let hub = p(0, 0);
    let mut rings: Vec<(Vec<Point>, usize)> = (0..16)
        .map(|k| {
            let a = p(100 * (k as i64 - 8), 200);
            let b = p(100 * (k as i64 - 7), 200);
            (vec![hub, b, a], k % 2)
        })
        .collect();
    rings.push((
        vec![hub, p(300, -40), p(300, -10), hub, p(300, 10), p(300, 40)],
        0,
    ));
    let noded = node(&rings, true);
    assert_eq!(noded.nonsimple_rings, vec![16]);
}
