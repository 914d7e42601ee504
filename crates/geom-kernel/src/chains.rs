//! Step 2 on monotone chains: the parametric split of [`crate::split`], with candidate
//! pairs found chain against chain instead of segment against segment, and everything
//! the other boundary never comes near left whole.
//!
//! A ring is cut into *monotone chains*: maximal runs of consecutive edges that all go
//! forward (or all backward) in sweep order `(x, y)`, and all up or all down in y. Two
//! edges of one chain never meet except consecutive ones at their common vertex — their
//! points are separated in sweep order — so only pairs of chains whose boxes meet are
//! compared, and inside such a pair recursive bisection (the box of a run of edges is
//! the box of its ends) narrows down to the edges that may meet: the monotone-chain
//! overlap search of GEOS's `MCIndexNoder` and JTS's `MonotoneChain`. Cut edges become
//! fragments and the passes repeat on them (rounded crossings, hot pixels) exactly as in
//! [`crate::split`]; uncut runs stay chains, stored once, never copied or re-sorted.
//! Where the first pass cuts many edges, the second is a certificate from the pairs of
//! edges the first found near each other (`chains/near.rs`) instead of a sweep.
//!
//! The result is an `Arrangement` of *pieces*: the chains cut at every *node* — a
//! point where another boundary touches (a crossing, a shared vertex, a vertex on an
//! edge) — so that pieces meet only at their ends. A circle crossing another twice is
//! four pieces, however many vertices it has, and the steps after this one (the
//! classification sweep, selection, assembly) work per piece: untouched chains are
//! classified once and linked once.

use crate::bits::Bits;
use crate::bucket::{biased, sort_spread};
use crate::error::{GeomError, Result};
use crate::grid::Point;
use crate::predicates::{dot, line_cross, orient};
use crate::search::gallop;
use crate::shape::{Arrangement, Piece, Segment};
use crate::split::{
    meet_only_at_a_shared_end, pair_cuts_oriented, passes_through_cell, HotColumns,
};
use std::cmp::Ordering;

mod near;
use near::{far_beside, many_cuts, CutEdge, EdgePair, NearPairs};

/// How many passes of splitting may pass before the kernel reports a fault.
const MAX_PASSES: usize = 64;

/// One ring of the input to [`node_rings`]: its points (in the orientation it is to be
/// read in), the operand it belongs to, its tag, and whether to watch it for
/// self-contact.
pub(crate) struct RingInput<'a> {
    pub pts: &'a [Point],
    pub operand: usize,
    pub tag: u32,
    pub watch: bool,
}

/// A noded arrangement of pieces, and the watched rings found to meet themselves.
pub(crate) struct NodedPieces {
    pub arrangement: Arrangement,
    pub nonsimple_rings: Vec<u32>,
}

/// Not a chain of the input (a fragment or what is left of a cut chain).
const DERIVED: u32 = u32::MAX;

#[derive(Debug, Clone, Copy)]
struct Chain {
    /// `pts[start..end]`, increasing in sweep order, at least two points.
    start: u32,
    end: u32,
    wind: [i32; 2],
    tag: u32,
    watch: bool,
    /// Its place among its ring's chains and their number ([`DERIVED`] when cut).
    pos: u32,
    count: u32,
    dirty: bool,
    /// `[x0, y0, x1, y1]`.
    bbox: [i64; 4],
}

/// The box of a run of a chain: monotone in x and y, so the box of its two ends.
fn bbox_of(pts: &[Point]) -> [i64; 4] {
    let (a, b) = (pts[0], pts[pts.len() - 1]);
    [a.x, a.y.min(b.y), b.x, a.y.max(b.y)]
}

/// Cuts every ring into monotone chains, sorted by `x0` for the sweeps, appending their
/// points to `pts` in that order: the sweep compares each chain with chains that started
/// just before it, whose points are then near its own in memory (in ring order, a grid's
/// neighbours in x are a row apart). The chains are found first, as runs of their
/// rings, and their points copied once they are sorted.
#[inline(never)]
fn build_chains(rings: &[RingInput<'_>], pts: &mut Vec<Point>, chains: &mut Vec<Chain>) {
    // Room for two chains a ring, the most common count, and a few more (growing from
    // empty was a twentieth of a checkerboard: thousands of small rings).
    let total: usize = rings.iter().map(|r| r.pts.len()).sum();
    let room = 2 * rings.len() + total / 16;
    // Per chain: its ring, where the run starts in the ring, its number of points, and
    // whether it goes forward (the chain's own `start` and `end` are set once its points
    // are copied).
    let mut runs: Vec<(u32, u32, u32, bool)> = Vec::with_capacity(room);
    let mut found: Vec<Chain> = Vec::with_capacity(room);
    chains.reserve(room);
    for (r, ring) in rings.iter().enumerate() {
        let p = ring.pts;
        let n = p.len();
        if n < 2 {
            continue;
        }
        // The successor's index without a division (`%` per vertex was a tenth of a
        // large run).
        let succ = |i: usize| if i + 1 == n { 0 } else { i + 1 };
        let forward = |i: usize| p[i] < p[succ(i)];
        // Start at a change of direction, so no chain wraps around the ring's start.
        let Some(first) =
            (0..n).find(|&i| forward(i) != forward(if i == 0 { n - 1 } else { i - 1 }))
        else {
            continue;
        };
        let first_chain = found.len();
        let mut i = first;
        let mut done = 0;
        while done < n {
            let dir = forward(i);
            let mut k = i;
            let mut edges = 0;
            // Monotone in y too (horizontal edges go with either way), so the box of any
            // run of a chain's edges is the box of the run's two ends.
            let mut rising = 0i64;
            while done < n && forward(k) == dir {
                let next = succ(k);
                debug_assert!(p[next] != p[k], "rings come without repeated points");
                let dy = (p[next].y - p[k].y).signum();
                if rising == 0 {
                    rising = dy;
                } else if dy != 0 && dy != rising {
                    break;
                }
                k = next;
                done += 1;
                edges += 1;
            }
            let (lo, hi) = if dir { (p[i], p[k]) } else { (p[k], p[i]) };
            let mut wind = [0; 2];
            wind[ring.operand] = if dir { 1 } else { -1 };
            runs.push((r as u32, i as u32, edges as u32 + 1, dir));
            found.push(Chain {
                start: 0,
                end: 0,
                wind,
                tag: ring.tag,
                watch: ring.watch,
                pos: (found.len() - first_chain) as u32,
                count: 0,
                dirty: true,
                bbox: bbox_of(&[lo, hi]),
            });
            i = k;
        }
        let count = (found.len() - first_chain) as u32;
        for c in &mut found[first_chain..] {
            c.count = count;
        }
    }
    for at in x0_order(&found) {
        let (r, i, points, dir) = runs[at as usize];
        let (p, i, points) = (rings[r as usize].pts, i as usize, points as usize);
        let mut ch = found[at as usize];
        // Ring points i ..= i + edges (cyclically), copied as one or two slices.
        let begin = pts.len();
        if i + points <= p.len() {
            pts.extend_from_slice(&p[i..i + points]);
        } else {
            pts.extend_from_slice(&p[i..]);
            pts.extend_from_slice(&p[..i + points - p.len()]);
        }
        if !dir {
            pts[begin..].reverse();
        }
        (ch.start, ch.end) = (begin as u32, pts.len() as u32);
        chains.push(ch);
    }
}

/// Whether `p` is the common vertex of two consecutive chains of one ring, where the
/// ring turns back in sweep order: there the two meet by construction, not by contact.
fn is_junction(c: &Chain, d: &Chain, p: Point, pts: &[Point]) -> bool {
    if c.tag != d.tag || c.pos == DERIVED || d.pos == DERIVED {
        return false;
    }
    let gap = c.pos.abs_diff(d.pos);
    if gap != 1 && gap + 1 != c.count {
        return false;
    }
    let ends = |k: &Chain| [pts[k.start as usize], pts[k.end as usize - 1]];
    ends(c).contains(&p) && ends(d).contains(&p)
}

/// Calls `f(c, d)` once for every pair of chains whose boxes meet, at least one of them
/// dirty unless `all`, until it returns `false`: a sweep over x (`chains` sorted by `x0`)
/// whose active list is cut into horizontal bands. The pairs settled in the sweep itself
/// (below) are appended to `settled` when given, as the pairs of edges that may come
/// near each other ([`near`]); a pair of chains one after the other whose edges at the
/// common column are not both slanted goes to `f` then.
///
/// A plain active list makes every chain scan all chains alive at its x, however far
/// away in y: thousands of small squares in a grid, or the fragments of a split pass,
/// made that scan the whole cost. With `sqrt(n)` bands a chain is entered in the bands
/// its y-range covers and scans only those; a pair seen in several common bands is
/// reported from the lowest. Active entries carry what the scan reads beside the index,
/// so a scan is linear in memory. In a later pass (few dirty chains) a clean chain scans
/// only the active dirty chains, and only dirty chains scan everything.
///
/// Two *segments* (two-point chains: single edges of the input, the fragments of a pass
/// before) that share one end and are not collinear meet there and nowhere else: no cut,
/// no node (the point is an end of both), and no self-contact unless they are of one
/// ring. Such pairs are most of a later pass (the four fragments around every rounded
/// crossing, end to end along every cut edge) and of a fan of edges through one vertex;
/// they are settled here with one orientation each, without `f`. So are two chains one
/// after the other in sweep order, the last point of one at or before the first of the
/// other (a chain's points lie between its ends in that order): they share at most that
/// point, an end of both. Their boxes then touch only along a vertical line, so the test
/// is rare; such pairs are a third of a fractal coastline's (where a ring turns in y but
/// not in x) and a quarter of a checkerboard's (squares meeting corner to corner). Under
/// `track` (the first pass, watching rings for self-contact) pairs from one watched ring
/// still go to `f`, but for consecutive chains of the ring meeting where it turns.
#[inline(never)]
fn chain_pairs(
    pts: &[Point],
    chains: &[Chain],
    all: bool,
    track: bool,
    mut settled: Option<&mut Vec<EdgePair>>,
    mut f: impl FnMut(usize, usize) -> bool,
) {
    /// A chain's entry in one band: the box of its part in that band.
    #[derive(Clone, Copy)]
    struct Active {
        bbox: [i64; 4],
        index: u32,
        /// In more than one band (so a pair may come up in several).
        multi: bool,
        /// A segment (two points).
        segment: bool,
    }
    let Some(first) = chains.first() else {
        return;
    };
    let (ylo, yhi) = chains
        .iter()
        .fold((first.bbox[1], first.bbox[3]), |(lo, hi), c| {
            (lo.min(c.bbox[1]), hi.max(c.bbox[3]))
        });
    // About `sqrt(n)` bands (between half that and that), of a power-of-two height: a
    // chain's bands are then found by shifts, not two 64-bit divisions per chain.
    let shift = (((yhi - ylo) / ((chains.len() as f64).sqrt() as i64).clamp(1, 1024) + 1) as u64)
        .next_power_of_two()
        .trailing_zeros();
    let height = 1i64 << shift;
    let bands = ((yhi - ylo) >> shift) + 1;
    let band = |y: i64| ((y - ylo) >> shift) as usize;
    // A band holds up to about `sqrt(n)` entries at a time; room for that (capped, so a
    // huge input does not reserve what it never fills) saves most regrowth of every list
    // (a few per cent of a grid of squares).
    let room = (2 * chains.len() / bands as usize).min(64) + 4;
    let mut every: Vec<Vec<Active>> = (0..bands).map(|_| Vec::with_capacity(room)).collect();
    let mut dirty: Vec<Vec<Active>> = vec![Vec::new(); bands as usize];
    // Per chain, the last chain it was reported with (pairs of chains in several bands).
    let mut seen: Vec<u32> = vec![u32::MAX; chains.len()];
    for (c, ch) in chains.iter().enumerate() {
        let b = ch.bbox;
        let (b0, b1) = (band(b[1]), band(b[3]));
        let two = ch.end - ch.start == 2;
        let ends = two.then(|| (pts[ch.start as usize], pts[ch.start as usize + 1]));
        let (first, last) = (pts[ch.start as usize], pts[ch.end as usize - 1]);
        let multi = b0 != b1;
        let scans_every = all || ch.dirty;
        for k in b0..=b1 {
            let own = if multi {
                band_box(ch, pts, ylo + k as i64 * height, height)
            } else {
                b
            };
            let list = if scans_every {
                &mut every[k]
            } else {
                &mut dirty[k]
            };
            let mut i = 0;
            while i < list.len() {
                let e = list[i];
                // No chain to come starts left of this one, nor its part in this band.
                if e.bbox[2] < b[0] {
                    list.swap_remove(i);
                    continue;
                }
                i += 1;
                if e.bbox[0] > own[2]
                    || e.bbox[1] > own[3]
                    || own[1] > e.bbox[3]
                    || own[0] > e.bbox[2]
                {
                    continue;
                }
                let d = e.index as usize;
                if multi && e.multi {
                    // Reported from the first band where the parts meet.
                    if seen[d] == c as u32 {
                        continue;
                    }
                    seen[d] = c as u32;
                }
                if own[2] == e.bbox[0] || e.bbox[2] == own[0] {
                    let dc = &chains[d];
                    let (d0, d1) = (pts[dc.start as usize], pts[dc.end as usize - 1]);
                    let at = if last <= d0 { last } else { first };
                    if (last <= d0 || d1 <= first)
                        && !(track && ch.watch && dc.tag == ch.tag && !is_junction(ch, dc, at, pts))
                    {
                        match settled.as_mut() {
                            None => continue,
                            Some(list) => {
                                // Only the edges at the common column can come near each
                                // other; where one is vertical there may be more, and
                                // the pair is compared in full.
                                let (a, b) = if last <= d0 { (ch, dc) } else { (dc, ch) };
                                let x = pts[a.end as usize - 1].x;
                                if pts[a.end as usize - 2].x < x && pts[b.start as usize + 1].x > x
                                {
                                    let (ca, cb) = if last <= d0 { (c, d) } else { (d, c) };
                                    list.push([ca as u32, a.end - a.start - 2, cb as u32, 0]);
                                    continue;
                                }
                            }
                        }
                    }
                }
                if let (Some(s), true) = (ends, e.segment) {
                    let dc = &chains[d];
                    let t = (pts[dc.start as usize], pts[dc.start as usize + 1]);
                    if !(track && ch.watch && dc.tag == ch.tag) && meet_only_at_a_shared_end(s, t) {
                        if let Some(list) = settled.as_mut() {
                            list.push([c as u32, 0, d as u32, 0]);
                        }
                        continue;
                    }
                }
                if !f(c, d) {
                    return;
                }
            }
            let entry = Active {
                bbox: own,
                index: c as u32,
                multi,
                segment: two,
            };
            every[k].push(entry);
            if !all && ch.dirty {
                dirty[k].push(entry);
            }
        }
    }
}

/// The box of the part of a chain with `lo <= y <= lo + height` (a band of
/// [`chain_pairs`], closed, so the real points between two bands' integer rows are in
/// both): its y-range clipped, and for a single edge its x-range there too, which for a
/// long diagonal edge (a star's spike, the side of a rotated square) is the difference
/// between meeting the boxes of everything under it and of only what is near it.
/// Conservative: the x-range is widened past the float rounding of the interpolation.
fn band_box(ch: &Chain, pts: &[Point], lo: i64, height: i64) -> [i64; 4] {
    let b = ch.bbox;
    let (y0, y1) = (b[1].max(lo), b[3].min(lo + height));
    if ch.end - ch.start != 2 {
        return [b[0], y0, b[2], y1];
    }
    let (a, z) = (pts[ch.start as usize], pts[ch.start as usize + 1]);
    let (dx, dy) = (z.x - a.x, z.y - a.y);
    if dy == 0 || dx == 0 {
        return [b[0], y0, b[2], y1];
    }
    // x at height y on the line, within (|a.x| + |dx|) 2^-50 of the exact value: the
    // differences are exact in i64, and the five conversions and operations after them
    // and the final sum each add a relative 2^-53 (t = (y - a.y) / dy is in [0, 1]).
    let at = |y: i64| a.x as f64 + (y - a.y) as f64 / dy as f64 * dx as f64;
    let margin = (a.x.unsigned_abs() as f64 + dx as f64) * (4.0 * f64::EPSILON) + 2.0;
    let (xa, xb) = (at(y0), at(y1));
    let x0 = ((xa.min(xb) - margin).floor() as i64).clamp(b[0], b[2]);
    let x1 = ((xa.max(xb) + margin).ceil() as i64).clamp(b[0], b[2]);
    [x0, y0, x1, y1]
}

/// Whether the boxes of two segments meet, each given by its ends in sweep order (so x
/// runs forward; y either way): edges and fragments of chains, and the ends of a run of
/// a chain, whose box is theirs (monotone in x and y).
fn boxes_meet((a0, a1): (Point, Point), (b0, b1): (Point, Point)) -> bool {
    a0.x <= b1.x
        && b0.x <= a1.x
        && a0.y.min(a1.y) <= b0.y.max(b1.y)
        && b0.y.min(b1.y) <= a0.y.max(a1.y)
}

/// Calls `f(i, j)` for the edges `p[i]..p[i + 1]` and `q[j]..q[j + 1]` of two
/// monotone chains whose boxes may meet: recursive bisection of the chains' index ranges
/// (the box of a range of a chain monotone in x and y is the box of its two ends), down
/// to a few edges a side, where a merge over x reports the pairs whose x-ranges overlap
/// and `f` tests the edges' boxes.
/// Two chains that only touch at an end cost `O(log n)`, not a walk over their edges.
/// A range beside a single edge's line is passed over only when it is farther than
/// `margin` from it (the first pass reports every pair that close: see [`NearPairs`]).
fn edge_pairs(p: &[Point], q: &[Point], margin: i64, f: &mut impl FnMut(usize, usize)) {
    /// Below this many edges a side, a range is compared by a merge over x.
    const LEAF: usize = 16;
    /// A single edge tests a range for lying beside its line from this many edges on.
    const BESIDE_MIN: usize = 2;
    /// Whether the box of a monotone range from `lo` to `hi`, widened by `m` on every
    /// side, lies strictly on one side of the line through `a` and `b` (exact
    /// orientations of its corners): then every point of the range is farther than `m`
    /// from the line (the foot of a nearer point would be in the widened box).
    fn beside(a: Point, b: Point, lo: Point, hi: Point, m: i64) -> bool {
        let (y0, y1) = (lo.y.min(hi.y) - m, lo.y.max(hi.y) + m);
        let (x0, x1) = (lo.x - m, hi.x + m);
        let corners = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)];
        let side = |(x, y): (i64, i64)| orient(a, b, Point { x, y });
        let first = side(corners[0]);
        first != Ordering::Equal && corners[1..].iter().all(|&c| side(c) == first)
    }
    fn go(
        p: &[Point],
        (i0, i1): (usize, usize),
        q: &[Point],
        (j0, j1): (usize, usize),
        m: i64,
        f: &mut impl FnMut(usize, usize),
    ) {
        if !boxes_meet((p[i0], p[i1]), (q[j0], q[j1])) {
            return;
        }
        let (ni, nj) = (i1 - i0, j1 - j0);
        // A single long edge (a star's spike) has a box that meets many ranges its line
        // passes far from: a range whose box lies on one side of the line is done.
        // Edge against edge (two fragments of a split pass, say), the edge test itself
        // is cheaper than the four orientations.
        if (ni == 1 && nj >= BESIDE_MIN && beside(p[i0], p[i1], q[j0], q[j1], m))
            || (nj == 1 && ni >= BESIDE_MIN && beside(q[j0], q[j1], p[i0], p[i1], m))
        {
            return;
        }
        if ni <= LEAF && nj <= LEAF {
            // A merge over x: only edges whose x-ranges overlap.
            let mut from = j0;
            for i in i0..i1 {
                while from < j1 && q[from + 1].x < p[i].x {
                    from += 1;
                }
                let mut j = from;
                while j < j1 && q[j].x <= p[i + 1].x {
                    f(i, j);
                    j += 1;
                }
            }
        } else if ni >= nj {
            let mid = (i0 + i1) / 2;
            go(p, (i0, mid), q, (j0, j1), m, f);
            go(p, (mid, i1), q, (j0, j1), m, f);
        } else {
            let mid = (j0 + j1) / 2;
            go(p, (i0, i1), q, (j0, mid), m, f);
            go(p, (i0, i1), q, (mid, j1), m, f);
        }
    }
    go(p, (0, p.len() - 1), q, (0, q.len() - 1), margin, f);
}

/// What one pass of comparisons finds.
#[derive(Default)]
struct Found {
    /// `(chain, edge within the chain, point)`.
    cuts: Vec<(u32, u32, Point)>,
    /// Rounded crossings (hot pixels).
    hot: Vec<Point>,
    /// When recording near pairs: each rounded crossing on each of its two edges, `(chain,
    /// edge, point)` ([`near::snap`]).
    crossings: Vec<(u32, u32, Point)>,
}

/// Compares the edges of every pair of chains that may meet (all pairs when `all`, else
/// pairs with a dirty chain), recording cuts and hot pixels, and marking in `nodes` (by
/// index into `pts`) the vertices where two chains touch: where pieces must end.
///
/// A contact is marked on the vertices themselves, not recorded as a point: every vertex
/// touched by another boundary is found here as the common vertex of two edges, in the
/// pass that first compares the two, and uncut runs of a chain keep their indices into
/// `pts` in later passes. Points where an edge is cut need no mark: they become fragment
/// ends, and the fragments meet any vertex at such a point in the next pass (where an
/// edge is cut at another's vertex, or a crossing rounds onto a third ring's vertex).
/// Gathered as points, the contacts were sorted and searched for in every chain (a sixth
/// of a checkerboard, where every vertex is touched several times).
///
/// With `near` (the first pass), also records every pair of edges that may come within
/// its margin of each other ([`NearPairs`]), those the sweep settles included. Without
/// it, stops once the cuts found while the sweep is at a chain before `stop_before` are
/// many ([`many_cuts`]), and returns `false` then: the caller runs the pass again
/// recording, at the cost of that prefix.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn compare<const RECORD: bool>(
    pts: &[Point],
    chains: &[Chain],
    all: bool,
    track: bool,
    found: &mut Found,
    nodes: &mut Bits,
    nonsimple: &mut Vec<u32>,
    near: Option<&mut NearPairs>,
    stop_before: usize,
) -> bool {
    let margin = near.as_ref().map_or(0, |n| n.margin);
    // The pairs settled in the sweep in one list, the others in another: one closure
    // borrows each.
    let (mut settled, mut close) = (Vec::new(), Vec::new());
    // A constant, so that the pass that does not record pays nothing for it.
    let recording = RECORD;
    debug_assert_eq!(recording, near.is_some());
    let mut stopped = false;
    let per_pair = |c: usize, d: usize| {
        let (cc, dc) = (&chains[c], &chains[d]);
        let p = &pts[cc.start as usize..cc.end as usize];
        let q = &pts[dc.start as usize..dc.end as usize];
        let (pc, qc) = (cc.start as usize, dc.start as usize);
        // The edges `p[i]..p[i + 1] = sa..sb` and `q[j]..q[j + 1] = ta..tb`, whose boxes
        // meet (the caller has their points at hand).
        let mut edge = |i: usize, j: usize, (sa, sb): (Point, Point), (ta, tb): (Point, Point)| {
            let (x1, x2) = (line_cross(sa, sb, ta), line_cross(sa, sb, tb));
            let (o1, o2) = (x1.cmp(&0), x2.cmp(&0));
            // `t` strictly on one side of `s`'s line (most pairs whose boxes meet): no
            // contact, and no common vertex to mark.
            let one_side = o1 == o2 && o1 != Ordering::Equal;
            // Recorded unless provably farther apart than the margin (by either line), or
            // coincident: those are cut at the same points (by the same pairs), so their
            // fragments coincide.
            if recording
                && !(one_side && far_beside(sa, sb, x1, x2, margin))
                && !far_beside(
                    ta,
                    tb,
                    line_cross(ta, tb, sa),
                    line_cross(ta, tb, sb),
                    margin,
                )
                && (sa, sb) != (ta, tb)
            {
                close.push([c as u32, i as u32, d as u32, j as u32]);
            }
            if one_side {
                return;
            }
            for (k, v) in [(i, sa), (i + 1, sb)] {
                let at = if v == ta { j } else { j + 1 };
                if (v == ta || v == tb) && !is_junction(cc, dc, v, pts) {
                    // Marks on chain ends are harmless: `pieces` reads interior ones.
                    nodes.set(pc + k);
                    nodes.set(qc + at);
                    // Two chains of one ring meeting at a vertex other than where the ring
                    // turns: the ring visits that vertex twice.
                    if track && cc.watch && cc.tag == dc.tag {
                        nonsimple.push(cc.tag);
                    }
                }
            }
            let s = Segment {
                a: sa,
                b: sb,
                wind: cc.wind,
                ring: cc.tag,
            };
            let t = Segment {
                a: ta,
                b: tb,
                wind: dc.wind,
                ring: dc.tag,
            };
            let Some((cs, ct)) = pair_cuts_oriented(&s, &t, o1, o2) else {
                return;
            };
            for v in cs.into_iter().chain(ct).flatten() {
                if ![sa, sb, ta, tb].contains(&v) {
                    found.hot.push(v);
                }
            }
            // A rounded crossing is the first cut of both (the others are ends).
            if let (true, Some(x)) = (recording, cs[0]) {
                if ![sa, sb, ta, tb].contains(&x) {
                    found.crossings.push((c as u32, i as u32, x));
                    found.crossings.push((d as u32, j as u32, x));
                }
            }
            found
                .cuts
                .extend(cs.into_iter().flatten().map(|v| (c as u32, i as u32, v)));
            found
                .cuts
                .extend(ct.into_iter().flatten().map(|v| (d as u32, j as u32, v)));
            if track && cc.watch && cc.tag == dc.tag {
                nonsimple.push(cc.tag);
            }
        };
        // Short chains (most of a rough input's: squares are two chains of two edges)
        // every edge against every edge: the bisection's frames and merge cost more there
        // than the few tests they save. Either way the box test comes before the call:
        // most pairs of edges fail it, and the edge test is out of line (two thirds of its
        // calls had been the box test alone).
        if p.len() <= SHORT && q.len() <= SHORT {
            for (i, s) in p.windows(2).enumerate() {
                for (j, t) in q.windows(2).enumerate() {
                    let (s, t) = ((s[0], s[1]), (t[0], t[1]));
                    if boxes_meet(s, t) {
                        edge(i, j, s, t);
                    }
                }
            }
        } else {
            edge_pairs(p, q, margin, &mut |i, j| {
                let (s, t) = ((p[i], p[i + 1]), (q[j], q[j + 1]));
                if boxes_meet(s, t) {
                    edge(i, j, s, t);
                }
            });
        }
        stopped = c < stop_before && many_cuts(found.cuts.len(), c);
        !stopped
    };
    chain_pairs(
        pts,
        chains,
        all,
        track,
        recording.then_some(&mut settled),
        per_pair,
    );
    if let Some(near) = near {
        near.pairs.append(&mut settled);
        near.pairs.append(&mut close);
    }
    !stopped
}

/// Chains of up to this many points are compared edge against edge in [`compare`].
const SHORT: usize = 4;

/// Snap rounding's hot pixels (see [`crate::split`]): every edge passing through the
/// unit cell around a rounded crossing is cut there.
///
/// The hot points are kept in columns sorted by y ([`HotColumns`]). A chain spanning
/// a column or two looks up the points in its box. A wider one looks up the hot points
/// under its x-range (the points sorted by x, the chains by x0: a forward pointer and a
/// gallop). Few of them, against many edges (a long untouched arc): each point finds its
/// edges by binary search in the chain. Many of them, against few edges (spiky stars
/// have crossings in the hundreds of thousands under long single-edge chains): each edge
/// walks the hot columns it spans, as [`crate::split`] does for every segment.
#[inline(never)]
fn snap_to_hot_pixels(pts: &[Point], chains: &[Chain], found: &mut Found) {
    if found.hot.is_empty() {
        return;
    }
    let mut hot = std::mem::take(&mut found.hot);
    sort_spread(&mut hot, |p| biased(p.x));
    hot.dedup();
    let columns = HotColumns::new(&hot);
    let mut near: Vec<Point> = Vec::new();
    // The chains come sorted by x0, so the first hot point under a chain only moves
    // forward; the end of its run is galloped to from there (two binary searches over all
    // hot points per chain were a tenth of a grid of squares against a rotated square).
    let mut lo = 0usize;
    for (c, ch) in chains.iter().enumerate() {
        while lo < hot.len() && hot[lo].x < ch.bbox[0] - 1 {
            lo += 1;
        }
        let hi = lo + gallop(&hot[lo..], |h| h.x <= ch.bbox[2] + 1);
        if lo == hi {
            continue;
        }
        let p = &pts[ch.start as usize..ch.end as usize];
        let mut test = |i: usize, h: Point| {
            let (a, b) = (p[i], p[i + 1]);
            let (y0, y1) = (a.y.min(b.y), a.y.max(b.y));
            // Only cells the edge's box meets, and not at its own ends.
            if h.x >= a.x && h.x <= b.x && h.y >= y0 && h.y <= y1 && h != a && h != b {
                let s = Segment {
                    a,
                    b,
                    wind: ch.wind,
                    ring: ch.tag,
                };
                if passes_through_cell(&s, h) {
                    found.cuts.push((c as u32, i as u32, h));
                }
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
        if columns.span(ch.bbox[0], ch.bbox[2]) <= 2 {
            // A short chain (most of a rough input's): the hot points in its box, a
            // search or two (scanning those under its x-range was most of the time on a
            // rotated coastline, where a thin slab crosses the ring many times), each
            // found in the chain by search. An edge passes through the cell of a point
            // only if the point is in its box (the box's corners are representable).
            near.clear();
            columns.in_box(ch.bbox, &mut near);
            near.iter().for_each(|&h| test_point(h));
        } else if hi - lo < p.len() {
            for &h in &hot[lo..hi] {
                if h.y >= ch.bbox[1] - 1 && h.y <= ch.bbox[3] + 1 {
                    test_point(h);
                }
            }
        } else {
            for i in 0..p.len() - 1 {
                near.clear();
                let s = Segment {
                    a: p[i],
                    b: p[i + 1],
                    wind: ch.wind,
                    ring: ch.tag,
                };
                columns.near(&s, &mut near);
                for &h in &near {
                    test(i, h);
                }
            }
        }
    }
}

/// Cuts the chains (sorted by `x0`) at the found points: each cut edge becomes dirty
/// fragments (new two-point chains), the uncut runs between them stay clean chains over
/// the same points. With `cut_edges`, also lists every cut edge and its fragments, by
/// chain and edge.
#[inline(never)]
fn apply_cuts(
    pts: &mut Vec<Point>,
    chains: &[Chain],
    cuts: Vec<(u32, u32, Point)>,
    mut cut_edges: Option<&mut Vec<CutEdge>>,
) -> CutChains {
    // By chain, edge and point: bucketed by chain (the cuts of a pass are many), then
    // each chain's few cuts sorted.
    let mut cuts = cuts;
    sort_spread(&mut cuts, |&(c, _, _)| u64::from(c));
    cuts.dedup();
    let mut firsts = Vec::with_capacity(chains.len());
    let mut rest = Vec::with_capacity(2 * cuts.len());
    let mut k = 0;
    let mut along: Vec<Point> = Vec::new();
    for (c, &chain) in chains.iter().enumerate() {
        if k >= cuts.len() || cuts[k].0 as usize != c {
            firsts.push(Chain {
                dirty: false,
                ..chain
            });
            continue;
        }
        let base = chain.start as usize;
        let edges = (chain.end - chain.start) as usize - 1;
        let mut clean_from = 0usize;
        let derived = |start: usize, end: usize, pts: &[Point], dirty: bool| Chain {
            start: start as u32,
            end: end as u32,
            pos: DERIVED,
            dirty,
            bbox: bbox_of(&pts[start..end]),
            ..chain
        };
        let mut first = true;
        let mut push = |part: Chain| {
            if std::mem::take(&mut first) {
                firsts.push(part);
            } else {
                rest.push(part);
            }
        };
        while k < cuts.len() && cuts[k].0 as usize == c {
            let i = cuts[k].1 as usize;
            along.clear();
            while k < cuts.len() && cuts[k].0 as usize == c && cuts[k].1 as usize == i {
                along.push(cuts[k].2);
                k += 1;
            }
            if i > clean_from {
                push(derived(base + clean_from, base + i + 1, pts, false));
            }
            let (a, b) = (pts[base + i], pts[base + i + 1]);
            along.sort_by_key(|&v| dot(a, b, v));
            let from = pts.len();
            let mut prev = a;
            for v in along.iter().copied().chain(std::iter::once(b)) {
                if v == prev {
                    continue;
                }
                let start = pts.len();
                let (lo, hi, sign) = if prev < v {
                    (prev, v, 1)
                } else {
                    (v, prev, -1)
                };
                pts.extend([lo, hi]);
                push(Chain {
                    wind: [sign * chain.wind[0], sign * chain.wind[1]],
                    ..derived(start, start + 2, pts, true)
                });
                prev = v;
            }
            if let Some(list) = cut_edges.as_mut() {
                let count = (pts.len() - from) / 2;
                list.push([c as u32, i as u32, from as u32, count as u32]);
            }
            clean_from = i + 1;
        }
        if clean_from < edges {
            push(derived(base + clean_from, base + edges + 1, pts, false));
        }
    }
    debug_assert!(firsts.windows(2).all(|w| w[0].bbox[0] <= w[1].bbox[0]));
    CutChains { firsts, rest }
}

/// The chains after a pass's cuts: the uncut chains and the first part of every cut
/// one, still sorted by `x0` (a first part starts at its chain's first point), and the
/// other parts.
#[derive(Clone)]
struct CutChains {
    firsts: Vec<Chain>,
    rest: Vec<Chain>,
}

impl CutChains {
    /// All of them sorted by `x0`, for another pass: only the other parts are sorted (by
    /// small keys, [`x0_order`]) and merged in (sorting all of them was a twentieth of a
    /// rotated coastline).
    fn in_x0_order(self) -> Vec<Chain> {
        let CutChains { firsts, rest } = self;
        let mut out = Vec::with_capacity(firsts.len() + rest.len());
        let mut later = x0_order(&rest).map(|i| rest[i as usize]).peekable();
        for ch in firsts {
            while let Some(r) = later.next_if(|r| r.bbox[0] < ch.bbox[0]) {
                out.push(r);
            }
            out.push(ch);
        }
        out.extend(later);
        out
    }

    /// All of them in no particular order, where no pass follows (the pieces are
    /// sorted on their own).
    fn unordered(self) -> Vec<Chain> {
        let CutChains {
            mut firsts,
            mut rest,
        } = self;
        firsts.append(&mut rest);
        firsts
    }
}

/// The order of the chains by `x0` (ties in their order): small keys sorted. Sorting the
/// chains themselves moved every one (64 bytes) at every level of the sort, a twentieth
/// of a rotated coastline.
fn x0_order(chains: &[Chain]) -> impl Iterator<Item = u32> + '_ {
    let mut keys: Vec<(i64, u32)> = chains
        .iter()
        .enumerate()
        .map(|(i, c)| (c.bbox[0], i as u32))
        .collect();
    sort_spread(&mut keys, |&(x, _)| biased(x));
    keys.into_iter().map(|(_, i)| i)
}

/// Nodes the rings: splits until no two edges cross or touch except at common
/// endpoints, then cuts the chains at every contact into pieces, merging coincident
/// pieces. With `track`, also reports the watched rings that meet themselves other than
/// at the common vertex of consecutive edges.
pub(crate) fn node_rings(rings: &[RingInput<'_>], track: bool) -> Result<NodedPieces> {
    let total: usize = rings.iter().map(|r| r.pts.len()).sum();
    let mut pts: Vec<Point> = Vec::with_capacity(total + total / 4 + 16);
    let mut chains: Vec<Chain> = Vec::new();
    build_chains(rings, &mut pts, &mut chains);
    let mut nonsimple = Vec::new();
    let mut nodes = Bits::default();
    let mut near = NearPairs {
        margin: 0,
        pairs: Vec::new(),
    };
    for pass in 0..MAX_PASSES {
        let mut found = Found::default();
        nodes.grow(pts.len());
        let (all, watch) = (pass == 0, track && pass == 0);
        // The first pass records its near pairs (for certifying its cuts without a second
        // pass, [`near`]) only when its first eighth (or first 64 chains) shows many cuts:
        // it is run again recording, at the cost of that prefix. A scene without cuts
        // (the checkerboard: 60,000 pairs, all sharing corners or edges) or with few
        // (two circles, a grid of squares against a square: a second pass over a few
        // dirty fragments costs less than recording) runs the second pass in full.
        let stop_before = if pass == 0 {
            (chains.len() / 8).max(chains.len().min(64))
        } else {
            0
        };
        let recorded = !compare::<false>(
            &pts,
            &chains,
            all,
            watch,
            &mut found,
            &mut nodes,
            &mut nonsimple,
            None,
            stop_before,
        );
        if recorded {
            found = Found::default();
            near.margin = near::margin(&pts);
            let near = Some(&mut near);
            compare::<true>(
                &pts,
                &chains,
                all,
                watch,
                &mut found,
                &mut nodes,
                &mut nonsimple,
                near,
                0,
            );
        }
        // With the near pairs, the hot pixels are found from them (where that is cheap).
        let before = cfg!(debug_assertions).then(|| found.cuts.len());
        if recorded && near::snap(&pts, &chains, &near, &mut found) {
            if let Some(before) = before {
                debug_assert!(
                    near::snaps_as_the_search(&pts, &chains, &found, before),
                    "the near pairs missed a hot pixel"
                );
            }
        } else {
            snap_to_hot_pixels(&pts, &chains, &mut found);
        }
        // The crossings have cut their edges and found their hot pixels: freed before the
        // fragments are made.
        (found.hot, found.crossings) = (Vec::new(), Vec::new());
        if found.cuts.is_empty() {
            return Ok(noded(pts, &chains, &nodes, nonsimple));
        }
        let mut cut_edges = Vec::new();
        let cut = apply_cuts(
            &mut pts,
            &chains,
            found.cuts,
            recorded.then_some(&mut cut_edges),
        );
        nodes.grow(pts.len());
        if recorded {
            let before = cfg!(debug_assertions).then(|| nodes.clone());
            if near::settled(&pts, &chains, &cut_edges, &near, &mut nodes) {
                if let Some(before) = before {
                    let sorted = cut.clone().in_x0_order();
                    debug_assert!(
                        near::agrees_with_full_pass(&pts, &sorted, &before, &nodes),
                        "the near pairs missed a contact"
                    );
                }
                // Only the pieces are left to make: the first pass's chains and records
                // go first (they were a quarter of the rotated coastline's peak).
                drop((cut_edges, chains, near));
                return Ok(noded(pts, &cut.unordered(), &nodes, nonsimple));
            }
        }
        chains = cut.in_x0_order();
    }
    Err(GeomError::Internal(format!(
        "noding did not settle after {MAX_PASSES} passes"
    )))
}

/// The noded chains as pieces, and the watched rings that met themselves (each once).
fn noded(pts: Vec<Point>, chains: &[Chain], nodes: &Bits, mut nonsimple: Vec<u32>) -> NodedPieces {
    nonsimple.sort_unstable();
    nonsimple.dedup();
    NodedPieces {
        arrangement: pieces(pts, chains, nodes),
        nonsimple_rings: nonsimple,
    }
}

/// Cuts the noded chains into pieces at the vertices marked in `nodes` (see
/// [`compare`]), in sweep order, coincident pieces merged (windings added, cancelled ones
/// dropped).
#[inline(never)]
fn pieces(pts: Vec<Point>, chains: &[Chain], nodes: &Bits) -> Arrangement {
    let mut pieces: Vec<Piece> = Vec::with_capacity(chains.len() + chains.len() / 2);
    for ch in chains {
        let (start, end) = (ch.start as usize, ch.end as usize);
        let mut from = start;
        while let Some(at) = nodes.next(from + 1, end - 1) {
            pieces.push(Piece {
                start: from as u32,
                end: at as u32 + 1,
                wind: ch.wind,
            });
            from = at;
        }
        pieces.push(Piece {
            start: from as u32,
            end: ch.end,
            wind: ch.wind,
        });
    }
    Arrangement::sweep_order(pts, pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i64, y: i64) -> Point {
        Point { x, y }
    }

    fn ring(v: &[(i64, i64)]) -> Vec<Point> {
        v.iter().map(|&(x, y)| p(x, y)).collect()
    }

    fn node(rings: &[(Vec<Point>, usize)], track: bool) -> NodedPieces {
        let inputs: Vec<RingInput<'_>> = rings
            .iter()
            .enumerate()
            .map(|(t, (pts, op))| RingInput {
                pts,
                operand: *op,
                tag: t as u32,
                watch: true,
            })
            .collect();
        node_rings(&inputs, track).unwrap()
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
                    crate::split::pair_cuts(&s, &t).is_none(),
                    "{a:?}-{b:?} and {c:?}-{d:?} meet"
                );
                if k != l {
                    for v in [a, b] {
                        if v == c || v == d {
                            let ends = |q: &Piece| {
                                [arr.pts[q.start as usize], arr.pts[q.end as usize - 1]]
                            };
                            assert!(
                                ends(&arr.pieces[k]).contains(&v)
                                    && ends(&arr.pieces[l]).contains(&v),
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
        // third ring rises through (2, 2) on both sides, so it is inside one chain.
        let rings = vec![
            (ring(&[(0, 0), (4, 3), (4, -5)]), 0),
            (ring(&[(0, 3), (4, 0), (-3, -4)]), 1),
            (ring(&[(-4, -1), (2, 2), (6, 10), (-10, 10)]), 1),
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
            build_chains(&inputs, &mut pts, &mut chains);
            if case % 2 == 1 {
                // A later pass: some chains cut into segments, some of them dirty.
                let mut cut = Vec::new();
                for ch in &chains {
                    for i in ch.start..ch.end - 1 {
                        if next(3) == 0 {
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
                for ch in &mut chains {
                    ch.dirty = next(4) == 0;
                }
                chains.extend(cut);
            }
            chains.sort_by_key(|c| c.bbox[0]);
            let all = case % 2 == 0;
            let track = case % 4 == 0;
            let mut reported = std::collections::HashMap::new();
            chain_pairs(&pts, &chains, all, track, None, |c, d| {
                *reported.entry((c.min(d), c.max(d))).or_insert(0) += 1;
                true
            });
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
                        && !(track
                            && cc.watch
                            && cc.tag == dc.tag
                            && !is_junction(cc, dc, at, &pts));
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
}
