//! Snap rounding (Hobby, "Practical segment intersection with finite precision
//! output", 1999): every edge passing through the cell of a rounded crossing (a hot
//! pixel) is cut at that crossing's point too, so nearly parallel edges do not walk, a
//! new crossing one unit further along pass after pass. The edges through each hot
//! pixel are found by a search over all chains, or, after a first pass that recorded
//! them, from the pairs of edges near each other.

use super::build::{points_of, Chain};
use super::contacts::{EdgeCut, Found};
use super::hot_pixels::{in_box_off_ends, passes_through_cell, HotColumns};
use super::near::NearPairs;
use super::pairs::EdgeRef;
use crate::bucket::{biased, sort_spread};
use crate::grid::Point;
use crate::search::gallop;

/// Cuts every edge passing through the cell of a hot point of `found.hot` there, found
/// by a search over all chains.
///
/// The hot points are kept in columns sorted by y ([`HotColumns`]). A chain spanning
/// a column or two looks up the points in its box. A wider one looks up the hot points
/// under its x-range (the points sorted by x, the chains by x0: a forward pointer and a
/// gallop). Few of them, against many edges (a long untouched arc): each point finds its
/// edges by binary search in the chain. Many of them, against few edges (spiky stars
/// have crossings in the hundreds of thousands under long single-edge chains): each edge
/// walks the hot columns it spans.
#[inline(never)]
pub(super) fn snap_to_hot_pixels(pts: &[Point], chains: &[Chain], found: &mut Found) {
    if found.hot.is_empty() {
        return;
    }
    let mut hot = std::mem::take(&mut found.hot);
    sort_spread(&mut hot, |p| biased(p.x));
    hot.dedup();
    let columns = HotColumns::new(&hot);
    let mut near: Vec<Point> = Vec::new();
    // The chains come sorted by x0, so the first hot point under a chain only moves
    // forward, and the end of its run is galloped to from there: no search over all hot
    // points per chain.
    let mut lo = 0usize;
    for (c, ch) in chains.iter().enumerate() {
        while lo < hot.len() && hot[lo].x < ch.bbox.x0 - 1 {
            lo += 1;
        }
        let hi = lo + gallop(&hot[lo..], |h| h.x <= ch.bbox.x1 + 1);
        if lo == hi {
            continue;
        }
        let p = &pts[ch.start as usize..ch.end as usize];
        let mut test = |i: usize, h: Point| {
            let (a, b) = (p[i], p[i + 1]);
            if in_box_off_ends((a, b), h) && passes_through_cell((a, b), h) {
                found.cuts.push(EdgeCut::new(c, i, h));
            }
        };
        // A point against the edges whose x-range holds it, found by search in the chain.
        let mut test_point = |h: Point| {
            let mut i = p[1..].partition_point(|v| v.x < h.x);
            while i + 1 < p.len() && p[i].x <= h.x {
                test(i, h);
                i += 1;
            }
        };
        if columns.span(ch.bbox.x0, ch.bbox.x1) <= 2 {
            // A short chain (most of a rough input's): the hot points in its box, a
            // search or two, not a scan of those under its x-range (a thin slab crossing
            // the ring many times has many there), each found in the chain by search. An
            // edge passes through the cell of a point only if the point is in its box
            // (the box's corners are representable).
            near.clear();
            columns.in_box(ch.bbox, &mut near);
            near.iter().for_each(|&h| test_point(h));
        } else if hi - lo < p.len() {
            for &h in &hot[lo..hi] {
                if h.y >= ch.bbox.y0 - 1 && h.y <= ch.bbox.y1 + 1 {
                    test_point(h);
                }
            }
        } else {
            for i in 0..p.len() - 1 {
                near.clear();
                columns.near((p[i], p[i + 1]), &mut near);
                for &h in &near {
                    test(i, h);
                }
            }
        }
    }
}

/// The hot pixels of a first pass that recorded its near pairs, found from those pairs
/// where that is cheap: `false`, with nothing done, where it is not.
///
/// An edge `u` passing through the cell of a rounded crossing `h` of `s` and `t` has a
/// point within half a cell of `h` in x and y, and so does `s` (the exact crossing rounds
/// to `h`): `u` comes within `sqrt(2)` cells of `s`. Its box holds `h` (a cell meets a box
/// with representable corners only if its point is in the box), and so does `s`'s (a cut
/// point is in its edge's box): their boxes meet. So `(u, s)` is a near pair, and testing
/// each near pair's edges against the other's rounded crossings finds every cut the
/// search over all chains does ([`snap_to_hot_pixels`], two binary searches a chain);
/// this costs a few tests a pair. Where an edge has many crossings (a spike of a star)
/// and many partners, the tests would outnumber the search's.
pub(super) fn snap_from_near_pairs(
    pts: &[Point],
    chains: &[Chain],
    near: &NearPairs,
    found: &mut Found,
) -> bool {
    let at = |e: EdgeRef| e.start(chains);
    // The rounded crossings on each edge, by its first point (a counting pass).
    let points = points_of(chains);
    let mut first = vec![0u32; points + 1];
    for x in &found.crossings {
        first[at(x.edge) + 1] += 1;
    }
    for e in 0..points {
        first[e + 1] += first[e];
    }
    let on = |e: usize| (first[e] as usize, first[e + 1] as usize);
    let budget = 8 * (near.pairs.len() + found.crossings.len());
    let work: usize = near
        .pairs
        .iter()
        .map(|pair| {
            let ((s0, s1), (t0, t1)) = (on(at(pair.first)), on(at(pair.second)));
            s1 - s0 + t1 - t0
        })
        .sum();
    if work > budget {
        return false;
    }
    let mut hot = vec![Point { x: 0, y: 0 }; found.crossings.len()];
    let mut next = first.clone();
    for x in &found.crossings {
        let slot = &mut next[at(x.edge)];
        hot[*slot as usize] = x.at;
        *slot += 1;
    }
    // Cuts `edge` at each crossing of `from` its cell is passed through by (not at its
    // own crossings, which cut it already).
    let mut test = |edge: EdgeRef, from: usize| {
        let e = at(edge);
        let (a, b) = (pts[e], pts[e + 1]);
        let (own0, own1) = on(e);
        let (h0, h1) = on(from);
        for &h in &hot[h0..h1] {
            if in_box_off_ends((a, b), h)
                && !hot[own0..own1].contains(&h)
                && passes_through_cell((a, b), h)
            {
                found.cuts.push(EdgeCut { edge, at: h });
            }
        }
    };
    for pair in &near.pairs {
        test(pair.first, at(pair.second));
        test(pair.second, at(pair.first));
    }
    true
}

/// For a debug build: whether the cuts [`snap_from_near_pairs`] added to `found.cuts`
/// (those from `before` on) are those the search over all chains adds, but for the
/// crossings' own.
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
    snap_to_hot_pixels(pts, chains, &mut search);
    let own: std::collections::HashSet<_> = found.crossings.iter().copied().collect();
    let set = |cuts: &[EdgeCut]| -> std::collections::BTreeSet<EdgeCut> {
        cuts.iter().copied().filter(|k| !own.contains(k)).collect()
    };
    set(&found.cuts[before..]) == set(&search.cuts)
}
