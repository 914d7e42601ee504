//! Candidate pairs: chains whose boxes meet, from a banded sweep over x, and inside a
//! pair of chains the edges whose boxes meet, from recursive bisection.

use super::build::{bbox_of, Bounds, Chain};
use super::hubs::{HubEdge, HubPair, Hubs, NO_HUB};
use super::self_contact::{TrackedRings, NO_TRACKED_RINGS};
use super::settled::{column_may_snap, shared_end_snaps};
use crate::grid::{gap_above, Point};
use crate::pair_predicates::meet_only_at_a_shared_end;
use crate::predicates::orient;
use std::cmp::Ordering;

/// Edge `edge` of chain `chain`: the segment `pts[start + edge] .. pts[start + edge + 1]`
/// of the chain's points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(super) struct EdgeRef {
    pub chain: u32,
    pub edge: u32,
}

/// Two edges of different chains that may come near each other (see
/// [`super::near::NearPairs`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct EdgePair {
    pub first: EdgeRef,
    pub second: EdgeRef,
}

impl EdgeRef {
    /// The index in the points of the edge's first point.
    #[inline]
    pub(super) fn start(self, chains: &[Chain]) -> usize {
        (chains[self.chain as usize].start + self.edge) as usize
    }
}

impl EdgePair {
    /// Edge `i` of chain `c` and edge `j` of chain `d`.
    #[inline]
    pub(super) fn new(c: usize, i: usize, d: usize, j: usize) -> EdgePair {
        let edge = |chain: usize, edge: usize| EdgeRef {
            chain: chain as u32,
            edge: edge as u32,
        };
        EdgePair {
            first: edge(c, i),
            second: edge(d, j),
        }
    }
}

/// A chain's entry in one band: the box of its part in that band.
#[derive(Clone, Copy)]
struct Active {
    bbox: Bounds,
    index: u32,
    /// In more than one band (so a pair may come up in several).
    multi: bool,
    /// A segment (two points).
    segment: bool,
}

/// The horizontal bands of [`chain_pairs`]: about `sqrt(n)` of them (between half that
/// and that), of a power-of-two height, so a chain's bands are found by shifts.
struct Bands {
    ylo: i64,
    shift: u32,
    count: usize,
}

impl Bands {
    /// Bands over the y-range of `chains` (not empty).
    fn new(chains: &[Chain]) -> Bands {
        let first = chains[0].bbox;
        let (ylo, yhi) = chains.iter().fold((first.y0, first.y1), |(lo, hi), c| {
            (lo.min(c.bbox.y0), hi.max(c.bbox.y1))
        });
        let per = ((chains.len() as f64).sqrt() as i64).clamp(1, 1024);
        let shift = (((yhi - ylo) / per + 1) as u64)
            .next_power_of_two()
            .trailing_zeros();
        let count = (((yhi - ylo) >> shift) + 1) as usize;
        Bands { ylo, shift, count }
    }

    /// The band holding height `y`.
    #[inline]
    fn of(&self, y: i64) -> usize {
        ((y - self.ylo) >> self.shift) as usize
    }

    /// Band `k`'s lowest row and its height.
    #[inline]
    fn rows(&self, k: usize) -> (i64, i64) {
        let height = 1i64 << self.shift;
        (self.ylo + k as i64 * height, height)
    }
}

/// The part of a chain the sweep enters: its box, and its two points when it is a
/// single edge.
#[derive(Clone, Copy)]
struct Swept {
    bbox: Bounds,
    edge: Option<(Point, Point)>,
}

/// The part of chain `ch` the sweep enters: the whole chain, but for a chain ending at
/// a hub the rest after its edge there (`None` when that edge is all of it).
#[inline]
fn swept_part(ch: &Chain, pts: &[Point], at: HubEdge) -> Option<Swept> {
    let run = &pts[ch.start as usize..ch.end as usize];
    let n = run.len();
    let rest = if at.hub == NO_HUB {
        run
    } else if n == 2 {
        return None;
    } else if at.at_first {
        &run[1..]
    } else {
        &run[..n - 1]
    };
    Some(Swept {
        bbox: if at.hub == NO_HUB {
            ch.bbox
        } else {
            bbox_of(rest)
        },
        edge: (rest.len() == 2).then(|| (rest[0], rest[1])),
    })
}

/// The pairs of chains with a spoke at a hub ([`super::hubs`]) that meet other than
/// spoke against spoke of one hub, each once, as `(later, earlier)` in sweep order, with
/// the pairs of [`Hubs::pairs`]; sorted by the later chain. Each chain's swept part
/// ([`swept_part`]) looks for the spokes in its box at every hub, and each spoke for
/// the spokes of hubs numbered below its own, and for the spokes of its own hub that
/// may pass through the open cell of its far end ([`super::settled`]).
fn hub_pairs(pts: &[Point], chains: &[Chain], hubs: &Hubs) -> Vec<HubPair> {
    let mut pairs = hubs.pairs.clone();
    let mut last = vec![u32::MAX; chains.len()];
    for (c, ch) in chains.iter().enumerate() {
        let at = hubs.edge(c);
        let mut found = |d: u32| {
            if d as usize != c && last[d as usize] != c as u32 {
                last[d as usize] = c as u32;
                pairs.push(HubPair {
                    later: d.max(c as u32),
                    earlier: d.min(c as u32),
                });
            }
        };
        if let Some(part) = swept_part(ch, pts, at) {
            hubs.spokes_meeting(part.bbox, u32::MAX, &mut found);
        }
        if at.hub != NO_HUB {
            let run = &pts[ch.start as usize..ch.end as usize];
            let n = run.len();
            let spoke = if at.at_first {
                [run[0], run[1]]
            } else {
                [run[n - 2], run[n - 1]]
            };
            hubs.spokes_meeting(bbox_of(&spoke), at.hub, &mut found);
            // The spokes of its own hub passing through the open cell of its far end
            // (they share the hub, so they are compared only if they leave it in one
            // direction): those in the directions of that cell.
            let far = if at.at_first { spoke[1] } else { spoke[0] };
            let cell = Bounds {
                x0: far.x,
                y0: far.y,
                x1: far.x,
                y1: far.y,
            };
            hubs.spokes_meeting(cell, at.hub + 1, &mut found);
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

/// The chain being entered in the sweep, as its scans of the active lists read it.
struct Entering {
    index: usize,
    /// The box of its part in the band being scanned.
    own: Bounds,
    multi: bool,
    /// Every chain it is reported with is noted in `seen` (it has pairs at a hub to
    /// report after its scans, [`super::hubs::Hubs::pairs`]).
    noted: bool,
    first: Point,
    last: Point,
    /// Its two points, when it is a segment.
    ends: Option<(Point, Point)>,
}

/// The sweep's state besides its active lists.
struct Sweep<'a, 's, F> {
    pts: &'a [Point],
    chains: &'a [Chain],
    track: bool,
    tracked: &'a TrackedRings,
    /// Per chain, the last chain it was reported with (pairs of chains in several bands).
    seen: Vec<u32>,
    settled: Option<&'s mut Vec<EdgePair>>,
    f: F,
}

impl<F: FnMut(usize, usize) -> bool> Sweep<'_, '_, F> {
    /// Whether a watched ring's pair of chains (`c` and `d`) must be compared though
    /// the sweep could settle it: two chains of one ring, under tracking, but for
    /// consecutive chains at the vertex where the ring turns; or two chains running
    /// along one tracked ring (a merged segment and a chain of one of its copies' rings,
    /// or two merged segments).
    #[inline]
    fn watched(
        &self,
        (c, ch): (usize, &Chain),
        (d, dc): (usize, &Chain),
        at: Option<Point>,
    ) -> bool {
        if !(self.track && (ch.watch || dc.watch)) {
            return false;
        }
        if dc.tag == ch.tag {
            ch.watch && at.is_none_or(|p| !self.tracked.junction((c, ch), (d, dc), p, self.pts))
        } else {
            self.tracked.share_a_ring(c, d)
        }
    }

    /// For two chains one after the other in sweep order (the last point of one at or
    /// before the first of the other), whose edges at the common column are both slanted:
    /// that pair of edges, the only ones that can come near each other. `None` when one
    /// of them is vertical (there may be more, and the chains are compared in full).
    #[inline]
    fn column_pair(&self, c: usize, d: usize, c_first: bool) -> Option<EdgePair> {
        let (ca, cb) = if c_first { (c, d) } else { (d, c) };
        let (a, b) = (&self.chains[ca], &self.chains[cb]);
        let pts = self.pts;
        let x = pts[a.end as usize - 1].x;
        (pts[a.end as usize - 2].x < x && pts[b.start as usize + 1].x > x)
            .then(|| EdgePair::new(ca, (a.end - a.start - 2) as usize, cb, 0))
    }

    /// Whether chains `c` and `d`, one after the other in sweep order (`c` first when
    /// `c_first`) on one vertical line, may have an edge passing through the open cell
    /// of a vertex of the other ([`column_may_snap`]): then they are compared.
    #[inline]
    fn column_snaps(&self, c: usize, d: usize, c_first: bool) -> bool {
        let (ca, cb) = if c_first { (c, d) } else { (d, c) };
        let run = |k: usize| {
            let ch = &self.chains[k];
            &self.pts[ch.start as usize..ch.end as usize]
        };
        column_may_snap(run(ca), run(cb))
    }

    /// Scans one active `list` for the chains that pair with `e`, dropping the entries
    /// the sweep has passed. `false` once `f` asks to stop.
    #[inline]
    fn scan(&mut self, list: &mut Vec<Active>, e: &Entering, x0: i64) -> bool {
        let c = e.index;
        let ch = &self.chains[c];
        let own = e.own;
        let mut i = 0;
        while i < list.len() {
            let entry = list[i];
            // No chain to come starts left of this one, nor its part in this band.
            if entry.bbox.x1 < x0 {
                list.swap_remove(i);
                continue;
            }
            i += 1;
            if !own.meets(&entry.bbox) {
                continue;
            }
            let d = entry.index as usize;
            if (e.multi && entry.multi) || e.noted {
                // Reported from the first band where the parts meet.
                if self.seen[d] == c as u32 {
                    continue;
                }
                self.seen[d] = c as u32;
            }
            let dc = &self.chains[d];
            if own.x1 == entry.bbox.x0 || entry.bbox.x1 == own.x0 {
                let (d0, d1) = (self.pts[dc.start as usize], self.pts[dc.end as usize - 1]);
                let c_first = e.last <= d0;
                let at = if c_first { e.last } else { e.first };
                if (c_first || d1 <= e.first)
                    && !self.watched((c, ch), (d, dc), Some(at))
                    && !self.column_snaps(c, d, c_first)
                {
                    if self.settled.is_none() {
                        continue;
                    }
                    let pair = self.column_pair(c, d, c_first);
                    if let (Some(pair), Some(list)) = (pair, self.settled.as_mut()) {
                        list.push(pair);
                        continue;
                    }
                }
            }
            if let (Some(s), true) = (e.ends, entry.segment) {
                let t = (self.pts[dc.start as usize], self.pts[dc.start as usize + 1]);
                if !self.watched((c, ch), (d, dc), None)
                    && meet_only_at_a_shared_end(s, t)
                    && (dc.tag == ch.tag || !shared_end_snaps(s, t))
                {
                    if let Some(list) = self.settled.as_mut() {
                        list.push(EdgePair::new(c, 0, d, 0));
                    }
                    continue;
                }
            }
            if !(self.f)(c, d) {
                return false;
            }
        }
        true
    }
}

/// Calls `f(c, d)` once for every pair of chains whose boxes meet, at least one of them
/// dirty unless `all`, until it returns `false`: a sweep over x (`chains` sorted by `x0`)
/// whose active list is cut into horizontal bands. The pairs settled in the sweep itself
/// (below) are appended to `settled` when given, as the pairs of edges that may come
/// near each other ([`super::near`]); a pair of chains one after the other whose edges
/// at the common column are not both slanted goes to `f` then.
///
/// A plain active list makes every chain scan all chains alive at its x, however far
/// away in y (thousands of small squares in a grid, the fragments of a split pass). With
/// `sqrt(n)` bands a chain is entered in the bands its y-range covers and scans only
/// those; a pair seen in several common bands is reported from the lowest. Active
/// entries carry what the scan reads beside the index, so a scan is linear in memory.
/// In a later pass (few dirty chains) a clean chain scans only the active dirty chains,
/// and only dirty chains scan everything.
///
/// Two *segments* (two-point chains: single edges of the input, the fragments of a pass
/// before) that share one end and are not collinear meet there and nowhere else: no cut,
/// no node (the point is an end of both), and no self-contact unless they are of one
/// ring. Such pairs are most of a later pass (the four fragments around every rounded
/// crossing, end to end along every cut edge); they are settled here with one
/// orientation each, without `f`. So are two chains one after the other in sweep order,
/// the last point of one at or before the first of the other (a chain's points lie
/// between its ends in that order): they share at most that point, an end of both.
/// Their boxes then touch only along a vertical line, so the test is rare; such pairs
/// are common where a ring turns in y but not in x (a fractal coastline) and where
/// squares meet corner to corner (a checkerboard). Under `track` (the first pass,
/// watching rings for self-contact) pairs from one watched ring still go to `f`, but
/// for consecutive chains of the ring meeting where it turns. Settled pairs still need
/// the hot-pixel test (an edge of one through the open cell of a vertex of the other):
/// a pair of different rings' segments where it finds a cut, and a pair of chains where
/// it may ([`super::settled`]), goes to `f`.
///
/// A chain ending at one of `hubs` (many chains ending at one vertex: a fan) has its
/// edge there, a *spoke*, left out of the sweep: pairs of spokes of one hub meet only at
/// the hub unless they leave it in one direction, and every spoke's box holds the hub,
/// so in the sweep each would meet all the others, in every band the fan covers. The
/// sweep enters the rest of the chain (if any), and the pairs with a spoke come from the
/// hubs' angular order instead ([`hub_pairs`]), with those of [`Hubs::pairs`], after the
/// later chain's scans. `hubs` must be empty when `settled` is given: the pairs of
/// spokes sharing their hub are not recorded. Tracking (`track` given) watches rings
/// for self-contact, `track` saying which watched rings the merged segments run along
/// ([`super::self_contact`]).
#[inline(never)]
pub(super) fn chain_pairs(
    pts: &[Point],
    chains: &[Chain],
    all: bool,
    track: Option<&TrackedRings>,
    hubs: &Hubs,
    settled: Option<&mut Vec<EdgePair>>,
    f: impl FnMut(usize, usize) -> bool,
) {
    if chains.is_empty() {
        return;
    }
    debug_assert!(
        settled.is_none() || hubs.is_empty(),
        "hub pairs go unrecorded"
    );
    let bands = Bands::new(chains);
    // A band holds up to about `sqrt(n)` entries at a time: room for that, capped so a
    // huge input does not reserve what it never fills, spares most regrowth of the lists.
    let room = (2 * chains.len() / bands.count).min(64) + 4;
    let mut every: Vec<Vec<Active>> = (0..bands.count).map(|_| Vec::with_capacity(room)).collect();
    let mut dirty: Vec<Vec<Active>> = vec![Vec::new(); bands.count];
    let mut sweep = Sweep {
        pts,
        chains,
        track: track.is_some(),
        tracked: track.unwrap_or(&NO_TRACKED_RINGS),
        seen: vec![u32::MAX; chains.len()],
        settled,
        f,
    };
    let pairs = if hubs.is_empty() {
        Vec::new()
    } else {
        hub_pairs(pts, chains, hubs)
    };
    let mut next_pair = 0;
    for (c, ch) in chains.iter().enumerate() {
        let pairs_from = next_pair;
        while next_pair < pairs.len() && pairs[next_pair].later as usize == c {
            next_pair += 1;
        }
        // A spoke alone is not swept: its pairs are all among the hub's.
        if let Some(Swept { bbox: b, edge }) = swept_part(ch, pts, hubs.edge(c)) {
            let (b0, b1) = (bands.of(b.y0), bands.of(b.y1));
            let mut entering = Entering {
                index: c,
                own: b,
                multi: b0 != b1,
                noted: next_pair > pairs_from,
                first: pts[ch.start as usize],
                last: pts[ch.end as usize - 1],
                ends: (ch.end - ch.start == 2)
                    .then(|| (pts[ch.start as usize], pts[ch.start as usize + 1])),
            };
            let scans_every = all || ch.dirty;
            for k in b0..=b1 {
                if entering.multi {
                    let (lo, height) = bands.rows(k);
                    entering.own = band_box(b, edge, lo, height);
                }
                let list = if scans_every {
                    &mut every[k]
                } else {
                    &mut dirty[k]
                };
                // No chain to come starts left of this one.
                if !sweep.scan(list, &entering, ch.bbox.x0) {
                    return;
                }
                let entry = Active {
                    bbox: entering.own,
                    index: c as u32,
                    multi: entering.multi,
                    segment: ch.end - ch.start == 2,
                };
                every[k].push(entry);
                if !all && ch.dirty {
                    dirty[k].push(entry);
                }
            }
        }
        for pair in &pairs[pairs_from..next_pair] {
            let d = pair.earlier as usize;
            if !(all || ch.dirty || chains[d].dirty) || sweep.seen[d] == c as u32 {
                continue;
            }
            sweep.seen[d] = c as u32;
            if !(sweep.f)(c, d) {
                return;
            }
        }
    }
}

/// The box of the part of a chain (or of a part of one, [`Part`]) with `lo <= y <= lo +
/// height` (a band of [`chain_pairs`], closed, so the real points between two bands'
/// integer rows are in both): its box `b` clipped in y, and for a single `edge` its
/// x-range there too, which for a long diagonal edge (a star's spike, the side of a
/// rotated square) is the difference between meeting the boxes of everything under it
/// and of only what is near it. Conservative: the x-range is widened past the float
/// rounding of the interpolation, and reaches a cell beyond the band in x and y, so the
/// part holds every vertex in the band whose open cell the edge passes through
/// ([`super::hot_pixels`]): a shallow edge may pass through the cell of a vertex on a
/// band's lowest row just below that row, far in x from where it enters the band.
pub(super) fn band_box(b: Bounds, edge: Option<(Point, Point)>, lo: i64, height: i64) -> Bounds {
    let (y0, y1) = (b.y0.max(lo), b.y1.min(lo + height));
    let whole = Bounds { y0, y1, ..b };
    let Some((a, z)) = edge else {
        return whole;
    };
    let (dx, dy) = (z.x - a.x, z.y - a.y);
    if dy == 0 || dx == 0 {
        return whole;
    }
    // A cell's width at the largest magnitude in the edge's box, at least.
    let cell = gap_above(a.x.abs().max(a.y.abs()).max(z.x.abs()).max(z.y.abs()));
    // x at height y on the line, within (|a.x| + |dx|) 2^-50 of the exact value: the
    // differences are exact in i64, and the five conversions and operations after them
    // and the final sum each add a relative 2^-53 (t = (y - a.y) / dy is in [0, 1]).
    let at = |y: i64| a.x as f64 + (y - a.y) as f64 / dy as f64 * dx as f64;
    let margin = (a.x.unsigned_abs() as f64 + dx as f64) * (4.0 * f64::EPSILON) + 2.0 + cell as f64;
    let (xa, xb) = (at((y0 - cell).max(b.y0)), at((y1 + cell).min(b.y1)));
    let x0 = ((xa.min(xb) - margin).floor() as i64).clamp(b.x0, b.x1);
    let x1 = ((xa.max(xb) + margin).ceil() as i64).clamp(b.x0, b.x1);
    Bounds { x0, y0, x1, y1 }
}

/// Whether the boxes of two segments meet, each given by its ends in sweep order (so x
/// runs forward; y either way): edges and fragments of chains, and the ends of a run of
/// a chain, whose box is theirs (monotone in x and y).
#[inline]
pub(super) fn boxes_meet((a0, a1): (Point, Point), (b0, b1): (Point, Point)) -> bool {
    a0.x <= b1.x
        && b0.x <= a1.x
        && a0.y.min(a1.y) <= b0.y.max(b1.y)
        && b0.y.min(b1.y) <= a0.y.max(a1.y)
}

/// Calls `f(i, j)` for the edges `p[i]..p[i + 1]` and `q[j]..q[j + 1]` of two
/// monotone chains whose boxes may meet: recursive bisection of the chains' index ranges
/// (the box of a range of a chain monotone in x and y is the box of its two ends), down
/// to a few edges a side, where a merge over x reports the pairs whose x-ranges overlap
/// and `f` tests the edges' boxes: the monotone-chain overlap search of GEOS's
/// `MCIndexNoder` and JTS's `MonotoneChain`.
/// Two chains that only touch at an end cost `O(log n)`, not a walk over their edges.
/// A range beside a single edge's line is passed over only when it is farther than
/// `margin` from it (the first pass reports every pair that close: see
/// [`super::near::NearPairs`]).
pub(super) fn edge_pairs(p: &[Point], q: &[Point], margin: i64, f: &mut impl FnMut(usize, usize)) {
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
