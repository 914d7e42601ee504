//! Certifying the first pass's cuts from the pairs of edges it found near each other,
//! instead of a second full pass over every fragment.
//!
//! After the first pass the cut edges are fragments whose ends are the edge's own ends,
//! cut points of crossings rounded to the grid, and hot points the edge passes through
//! the cell of. Each cut point is inside the edge's box and within half a cell of the
//! edge in x and in y (a cell being the gap between neighbouring representable
//! coordinates, at most half of [`margin`] at the scene's largest magnitude), so every
//! fragment lies in its edge's box and within `sqrt(2)/2` of a cell of the edge. Two
//! fragments (or a fragment and an uncut edge) that meet therefore come from two edges
//! whose boxes meet and which come within `sqrt(2)` cells of each other: farther apart
//! than [`margin`], or with disjoint boxes, their fragments cannot meet.
//!
//! So the first pass records every pair of edges whose boxes meet and which it cannot
//! prove farther apart than the margin (`compare` with [`NearPairs`]; pairs the sweep
//! settles without a walk included), and [`settled`] compares again only the fragments
//! of those pairs, and the fragments of each cut edge among themselves. Two edges of
//! one monotone chain need no look: their boxes meet at most at their common vertex (a
//! corner of both), where their fragments can meet only end to end. The same pairs
//! find the first pass's hot pixels ([`snap`]): an edge through the cell of a rounded
//! crossing is near both edges that cross there.
//!
//! Full snap rounding (Hobby) proves more, that no fragment passes through a hot pixel
//! its edge missed, but needs cells of one size; beyond `2^53` grid units these cells
//! grow with the magnitude, and the argument here needs only a bound on the rounding.

use super::{boxes_meet, Chain, Found};
use crate::bits::Bits;
use crate::grid::{gap_above, Point};
use crate::predicates::{dot, line_cross};
use crate::shape::Segment;
use crate::split::{pair_cuts, passes_through_cell};

/// Edge `i` of chain `c` and edge `j` of chain `d` (`[c, i, d, j]`): a pair of edges the
/// first pass found near each other.
pub(super) type EdgePair = [u32; 4];

/// A cut edge and its fragments: `[chain, edge, start, count]`, the fragments being
/// `pts[start + 2k] .. pts[start + 2k + 1]` for `k < count`, in order along the edge.
pub(super) type CutEdge = [u32; 4];

/// What the first pass records: the pairs of edges that may come within `margin` of
/// each other.
pub(super) struct NearPairs {
    pub(super) margin: i64,
    pub(super) pairs: Vec<EdgePair>,
}

/// Whether `cuts` cuts in the sweep's first `chains` chains are many enough that
/// recording the near pairs costs less than the second pass it spares: at least 16, and
/// one for every two chains. Recording costs every pair of edges whose boxes meet two
/// more orientations and the pairs a push; the second pass costs a sweep over every
/// chain, worth sparing where most are cut (spiky stars have 15 cuts a chain, the disc
/// with holes 4, the rotated coastline 1.5) and not where few are (the grid of squares
/// against a square, 0.1).
pub(super) fn many_cuts(cuts: usize, chains: usize) -> bool {
    // Under the fuzzer (whose inputs are a few dozen vertices) any cut will do, so that
    // the certificate, and the debug builds' checks of it against a full pass, run on
    // every input with a cut.
    if cfg!(fuzzing) {
        return cuts > 0;
    }
    cuts >= 16 && 2 * cuts >= chains
}

/// Whether the two points whose cross products with the line `a → b` are `c1` and `c2`
/// ([`line_cross`]) lie strictly on one side of it and farther than `m` from it. Exact
/// and conservative: `|c|` is `|b - a|` times the distance, and `|b - a|` is at most
/// `|dx| + |dy|`.
pub(super) fn far_beside(a: Point, b: Point, c1: i128, c2: i128, m: i64) -> bool {
    let reach = m.unsigned_abs() as u128
        * ((b.x - a.x).unsigned_abs() as u128 + (b.y - a.y).unsigned_abs() as u128);
    c1.signum() == c2.signum() && c1.unsigned_abs() > reach && c2.unsigned_abs() > reach
}

/// The index in `pts` of the first point of edge `i` of chain `c`.
fn edge_start(chains: &[Chain], c: u32, i: u32) -> usize {
    (chains[c as usize].start + i) as usize
}

/// How many of `pts` the chains reach: the range of the edges' first points.
fn points_of(chains: &[Chain]) -> usize {
    chains.iter().map(|c| c.end as usize).max().unwrap_or(0)
}

/// The segment from `a` to `b`, for the predicates that read only its ends.
fn bare(a: Point, b: Point) -> Segment {
    Segment {
        a,
        b,
        wind: [0, 0],
        ring: 0,
    }
}

/// Up to this many fragments of a cut edge are all tested against a segment near it;
/// beyond, only those whose projection on the edge overlaps the segment's.
const FEW: u32 = 4;

/// Two cells at the largest magnitude of `pts`: no cut point is farther than half a cell
/// from its edge in x or y, so fragments of two edges farther apart than this never meet.
///
/// ```text
/// margin(&[Point { x: 3, y: -5 }]) == 2        (cells of one unit below 2^53)
/// margin(&[Point { x: 1 << 60, y: 0 }]) == 512 (2^8 units at 2^60)
/// ```
pub(super) fn margin(pts: &[Point]) -> i64 {
    let largest = pts
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .max()
        .unwrap_or(0);
    2 * gap_above(largest)
}

/// Whether the first pass's cuts left the arrangement noded, judged from its near pairs
/// (module docs): every near pair with a cut edge is compared again, fragment against
/// fragment or against the uncut edge, and the fragments of each cut edge among
/// themselves. Marks in `nodes` the vertices of uncut edges that a fragment ends at (a
/// crossing rounded onto a vertex, an edge cut at another's vertex): a second pass would
/// have found them as common vertices. `false` when any two still meet other than at
/// common ends, or when the walks would cost more than a full pass; the caller then runs
/// one.
///
/// `chains` are the first pass's, whose indices the pairs and cut edges use; `pts` holds
/// the fragments after their points.
pub(super) fn settled(
    pts: &[Point],
    chains: &[Chain],
    cut_edges: &[CutEdge],
    near: &NearPairs,
    nodes: &mut Bits,
) -> bool {
    let margin = near.margin;
    // Fragments (stored in sweep order) and edges: their boxes first.
    let meet = |s: (Point, Point), t: (Point, Point)| {
        boxes_meet(s, t) && pair_cuts(&bare(s.0, s.1), &bare(t.0, t.1)).is_some()
    };
    let fragment = |start: u32, k: u32| {
        let at = (start + 2 * k) as usize;
        (pts[at], pts[at + 1])
    };
    let at = |c: u32, i: u32| edge_start(chains, c, i);
    // The cut edge starting at each point of the first pass's chains, if any (a search
    // among a chain's cut edges, twice for every pair, was a tenth of the disc with
    // holes).
    let points = points_of(chains);
    let mut cut_at = vec![u32::MAX; points];
    for (k, e) in cut_edges.iter().enumerate() {
        cut_at[at(e[0], e[1])] = k as u32;
    }
    let find = |c: u32, i: u32| {
        let k = cut_at[at(c, i)];
        (k != u32::MAX).then_some(k as usize)
    };
    // The projections of a cut edge's fragments on it, which come in order: computed
    // once for the edges cut more than a few times, which are searched (loading the
    // fragments' points at every step of every search was a tenth of the disc with
    // holes), from the cut edge's place in `offset` on (only those edges have one).
    let project = |[c, i, start, _]: CutEdge, k: u32| {
        let (a, b) = (pts[at(c, i)], pts[at(c, i) + 1]);
        let (p, q) = fragment(start, k);
        let (u, v) = (dot(a, b, p), dot(a, b, q));
        (u.min(v), u.max(v))
    };
    let long: usize = cut_edges
        .iter()
        .filter(|e| e[3] > FEW)
        .map(|e| e[3] as usize)
        .sum();
    let (mut offset, mut spans) = (vec![0u32; cut_edges.len()], Vec::with_capacity(long));
    for (e, &cut) in cut_edges.iter().enumerate().filter(|(_, e)| e[3] > FEW) {
        offset[e] = spans.len() as u32;
        spans.extend((0..cut[3]).map(|k| project(cut, k)));
    }
    let span = |e: usize, k: u32| {
        let cut = cut_edges[e];
        if cut[3] > FEW {
            spans[(offset[e] + k) as usize]
        } else {
            project(cut, k)
        }
    };
    // Fragments of one edge: consecutive ones share a cut point, and one that starts
    // beyond another's end cannot meet it.
    for (e, &[_, _, start, count]) in cut_edges.iter().enumerate() {
        for k in 0..count {
            let end = span(e, k).1;
            for l in k + 2..count {
                if span(e, l).0 > end {
                    break;
                }
                if meet(fragment(start, k), fragment(start, l)) {
                    return false;
                }
            }
        }
    }
    // Where both edges of many pairs are cut many times (spikes crossing spikes) the
    // walks would outweigh a full pass: then that is run instead.
    let budget = 8 * (near.pairs.len() + cut_edges.len());
    let mut walks = 0usize;
    for &[c, i, d, j] in &near.pairs {
        let count = |cut: Option<usize>| cut.map_or(1, |e| cut_edges[e][3] as usize);
        let (s, t) = (find(c, i), find(d, j));
        if s.is_some() || t.is_some() {
            walks += count(s).min(count(t));
            if walks > budget {
                return false;
            }
        }
    }
    // Whether segment `g` meets a fragment of a cut edge other than at common ends; the
    // fragments that may are a run found by binary search (the spike of a star is cut
    // hundreds of times, and every edge crossing it is a pair), and none can when `g` is
    // farther than the margin from the edge's line. With `mark`, `g` is the uncut edge
    // at `pts[mark]..pts[mark + 1]`, and its ends that are fragment ends are marked.
    let mut meets_fragment = |cut: usize, g: (Point, Point), mark: Option<usize>| {
        let [c, i, start, count] = cut_edges[cut];
        // Fragments `k..end`: all of a few (most cut edges have two or three, and the
        // edge tests reject them by their boxes), else the run found by search.
        let (mut k, mut end) = (0, count);
        if count > FEW {
            let (a, b) = (pts[at(c, i)], pts[at(c, i) + 1]);
            if far_beside(a, b, line_cross(a, b, g.0), line_cross(a, b, g.1), margin) {
                return false;
            }
            let (u, v) = (dot(a, b, g.0), dot(a, b, g.1));
            let (lo, hi) = (u.min(v), u.max(v));
            while k < end {
                let mid = (k + end) / 2;
                if span(cut, mid).1 < lo {
                    k = mid + 1;
                } else {
                    end = mid;
                }
            }
            end = k;
            while end < count && span(cut, end).0 <= hi {
                end += 1;
            }
        }
        for f in (k..end).map(|k| fragment(start, k)) {
            if meet(f, g) {
                return true;
            }
            if let Some(e) = mark {
                for (v, index) in [(g.0, e), (g.1, e + 1)] {
                    if v == f.0 || v == f.1 {
                        nodes.set(index);
                    }
                }
            }
        }
        false
    };
    for &[c, i, d, j] in &near.pairs {
        let edge = |c: u32, i: u32| (pts[at(c, i)], pts[at(c, i) + 1]);
        let met = match (find(c, i), find(d, j)) {
            (None, None) => false,
            (Some(cut), None) => meets_fragment(cut, edge(d, j), Some(at(d, j))),
            (None, Some(cut)) => meets_fragment(cut, edge(c, i), Some(at(c, i))),
            (Some(s), Some(t)) => {
                // The side with fewer fragments walks, the other searches.
                let (walk, search) = if cut_edges[s][3] <= cut_edges[t][3] {
                    (s, t)
                } else {
                    (t, s)
                };
                let [_, _, start, count] = cut_edges[walk];
                (0..count).any(|k| meets_fragment(search, fragment(start, k), None))
            }
        };
        if met {
            return false;
        }
    }
    true
}

/// Snap rounding's hot pixels ([`super::snap_to_hot_pixels`]) from the near pairs, where
/// that is cheap: `false`, with nothing done, where it is not.
///
/// An edge `u` passing through the cell of a rounded crossing `h` of `s` and `t` has a
/// point within half a cell of `h` in x and y, and so does `s` (the exact crossing rounds
/// to `h`): `u` comes within `sqrt(2)` cells of `s`. Its box holds `h` (a cell meets a box
/// with representable corners only if its point is in the box), and so does `s`'s (a cut
/// point is in its edge's box): their boxes meet. So `(u, s)` is a near pair, and testing
/// each near pair's edges against the other's rounded crossings finds every cut the
/// search over all chains does. The search costs two binary searches a chain (a tenth of
/// the rotated coastline); this, a few tests a pair. Where an edge has many crossings
/// (a spike of a star) and many partners, the tests would outnumber the search's.
pub(super) fn snap(pts: &[Point], chains: &[Chain], near: &NearPairs, found: &mut Found) -> bool {
    let at = |c: u32, i: u32| edge_start(chains, c, i);
    // The rounded crossings on each edge, by its first point (a counting pass).
    let points = points_of(chains);
    let mut first = vec![0u32; points + 1];
    for &(c, i, _) in &found.crossings {
        first[at(c, i) + 1] += 1;
    }
    for e in 0..points {
        first[e + 1] += first[e];
    }
    let on = |e: usize| (first[e] as usize, first[e + 1] as usize);
    let budget = 8 * (near.pairs.len() + found.crossings.len());
    let work: usize = near
        .pairs
        .iter()
        .map(|&[c, i, d, j]| {
            let ((s0, s1), (t0, t1)) = (on(at(c, i)), on(at(d, j)));
            s1 - s0 + t1 - t0
        })
        .sum();
    if work > budget {
        return false;
    }
    let mut hot = vec![Point { x: 0, y: 0 }; found.crossings.len()];
    let mut next = first.clone();
    for &(c, i, h) in &found.crossings {
        let slot = &mut next[at(c, i)];
        hot[*slot as usize] = h;
        *slot += 1;
    }
    // Cuts edge `i` of chain `c` at each crossing of `from` its cell is passed through by
    // (not at its own crossings, which cut it already).
    let mut test = |c: u32, i: u32, from: usize| {
        let e = at(c, i);
        let (a, b) = (pts[e], pts[e + 1]);
        let (y0, y1) = (a.y.min(b.y), a.y.max(b.y));
        let (own0, own1) = on(e);
        let (h0, h1) = on(from);
        for &h in &hot[h0..h1] {
            if h.x >= a.x
                && h.x <= b.x
                && h.y >= y0
                && h.y <= y1
                && h != a
                && h != b
                && !hot[own0..own1].contains(&h)
                && passes_through_cell(&bare(a, b), h)
            {
                found.cuts.push((c, i, h));
            }
        }
    };
    for &[c, i, d, j] in &near.pairs {
        test(c, i, at(d, j));
        test(d, j, at(c, i));
    }
    true
}

/// For a debug build: whether the cuts [`snap`] added to `found.cuts` (those from
/// `before` on) are those the search over all chains adds, but for the crossings' own.
pub(super) fn snaps_as_the_search(
    pts: &[Point],
    chains: &[Chain],
    found: &Found,
    before: usize,
) -> bool {
    let mut search = Found {
        hot: found.hot.clone(),
        ..Found::default()
    };
    super::snap_to_hot_pixels(pts, chains, &mut search);
    let own: std::collections::HashSet<_> = found.crossings.iter().copied().collect();
    let set = |cuts: &[(u32, u32, Point)]| -> std::collections::BTreeSet<(u32, u32, Point)> {
        cuts.iter().copied().filter(|k| !own.contains(k)).collect()
    };
    set(&found.cuts[before..]) == set(&search.cuts)
}

/// For a debug build: whether a full pass over `chains` (after the cuts), from the marks
/// `before` [`settled`], finds what it found: no cut, and the same vertices to mark
/// inside a chain as `after`.
pub(super) fn agrees_with_full_pass(
    pts: &[Point],
    chains: &[Chain],
    before: &Bits,
    after: &Bits,
) -> bool {
    let mut check = Found::default();
    let mut full = before.clone();
    super::compare::<false>(
        pts,
        chains,
        false,
        false,
        &mut check,
        &mut full,
        &mut Vec::new(),
        None,
        0,
    );
    let inside = |bits: &Bits| -> Vec<usize> {
        let mut marks = Vec::new();
        for ch in chains {
            let mut from = ch.start as usize + 1;
            while let Some(at) = bits.next(from, ch.end as usize - 1) {
                marks.push(at);
                from = at + 1;
            }
        }
        marks
    };
    check.cuts.is_empty() && inside(&full) == inside(after)
}

#[cfg(test)]
mod tests {
    use super::super::{apply_cuts, build_chains, compare, snap_to_hot_pixels, RingInput};
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    /// The first pass over `rings` recording its near pairs, its hot pixels found from
    /// them ([`snap`], checked against the search over all chains), its cuts applied:
    /// `None` without cuts, else whether [`settled`] certified them and whether a full
    /// second pass agrees (finds no cut and marks the same vertices).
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
        build_chains(&inputs, &mut pts, &mut chains);
        let mut nodes = Bits::default();
        nodes.grow(pts.len());
        let mut found = Found::default();
        let mut near = NearPairs {
            margin: margin(&pts),
            pairs: Vec::new(),
        };
        let (record, mut rings_met) = (Some(&mut near), Vec::new());
        compare::<true>(
            &pts,
            &chains,
            true,
            false,
            &mut found,
            &mut nodes,
            &mut rings_met,
            record,
            0,
        );
        let before = found.cuts.len();
        if snap(&pts, &chains, &near, &mut found) {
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
        nodes.grow(pts.len());
        let before = nodes.clone();
        let certified = settled(&pts, &chains, &cut_edges, &near, &mut nodes);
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
}
