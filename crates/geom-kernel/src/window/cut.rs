//! Cutting the large operand's rings where they cross the window's boundary.
//!
//! Every edge that crosses `∂D` gets its crossing points inserted as vertices, computed
//! exactly: the crossing with a side's line is the `f64` on that side adjacent to the
//! true crossing, found by bisection on the exact orientation of the candidate against
//! the edge ([`super::exact_sum`]). So a cut point is within an ulp of `D`'s own
//! coordinates of the true edge, however far the edge's ends are. Each ring then splits
//! into runs inside `D` (computed on `D`'s grid) and [`Chain`]s outside it, which come
//! back as they are, and the inside run and the chain that meet at a cut point share
//! that point bit for bit: it is how the splice finds where they join.

use super::exact_sum::{area_sign, inside_ring, orient};
use crate::focus::{clip_ring, Bounds, OwnedRings};
use crate::layout::RingsView;
use std::cmp::Ordering;

/// Where a ring of the large operand lies against the window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RingPlace {
    /// Every vertex strictly inside `D`: the ring is wholly in the inside computation.
    Inside,
    /// No vertex inside and no edge crossing `∂D`: it comes back as given.
    Outside,
    /// It crosses `∂D`: inside runs and outside [`Chain`]s.
    Crossing,
}

/// A run of a ring outside `D`: from the cut point `start`, through the original vertices
/// `outside` (as given), to the cut point `end`, in the input ring's order.
#[derive(Debug, Clone)]
pub(crate) struct Chain {
    pub polygon: usize,
    pub start: [f64; 2],
    pub outside: Vec<[f64; 2]>,
    pub end: [f64; 2],
}

/// One ring of the large operand, read against the window.
#[derive(Debug, Clone)]
pub(crate) struct CutRing {
    pub polygon: usize,
    /// The ring's index in its polygon (0: the shell).
    pub ring: usize,
    pub place: RingPlace,
    /// The ring as given, without a closing repeat or consecutive repeats.
    pub points: Vec<[f64; 2]>,
}

/// The large operand cut at `∂D`.
#[derive(Debug, Clone)]
pub(crate) struct Cut {
    /// The operand inside `D`, ring for ring (a ring outside is empty, or `D` itself
    /// when it winds around `D`), for the computation on `D`'s grid.
    pub inner: OwnedRings,
    pub rings: Vec<CutRing>,
    pub chains: Vec<Chain>,
}

/// Why the operand cannot be cut at this `D`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Refusal {
    /// A vertex lies on one of `D`'s four lines: a larger `D` may do.
    OnLine,
    /// An edge passes through a corner of `D`, or the crossings are not as a convex
    /// box has them; the window is not used.
    Degenerate,
}

/// A vertex against the window (no vertex is on `D`'s lines by then).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    In,
    Out,
    Cut,
}

/// One of `D`'s sides: the line `coordinate[axis] = limit`, the side spanning
/// `[lo, hi]` along the other axis; `entering` says which way across it is inward.
#[derive(Debug, Clone, Copy)]
struct Side {
    axis: usize,
    limit: f64,
    lo: f64,
    hi: f64,
    inward_positive: bool,
}

impl Side {
    fn all(d: &Bounds) -> [Side; 4] {
        [
            Side {
                axis: 0,
                limit: d.x0,
                lo: d.y0,
                hi: d.y1,
                inward_positive: true,
            },
            Side {
                axis: 0,
                limit: d.x1,
                lo: d.y0,
                hi: d.y1,
                inward_positive: false,
            },
            Side {
                axis: 1,
                limit: d.y0,
                lo: d.x0,
                hi: d.x1,
                inward_positive: true,
            },
            Side {
                axis: 1,
                limit: d.y1,
                lo: d.x0,
                hi: d.x1,
                inward_positive: false,
            },
        ]
    }

    fn point(&self, along: f64) -> [f64; 2] {
        let mut p = [0.0; 2];
        p[self.axis] = self.limit;
        p[1 - self.axis] = along;
        p
    }

    /// Where the edge `p → q` crosses this side, and whether inward; `Err` when it passes
    /// through an end of the side (a corner of `D`).
    fn crossing(&self, p: [f64; 2], q: [f64; 2]) -> Result<Option<([f64; 2], bool)>, Refusal> {
        let (a, l) = (self.axis, self.limit);
        if !((p[a] < l && q[a] > l) || (p[a] > l && q[a] < l)) {
            return Ok(None);
        }
        let at_lo = orient(p, q, self.point(self.lo));
        let at_hi = orient(p, q, self.point(self.hi));
        if at_lo == Ordering::Equal || at_hi == Ordering::Equal {
            return Err(Refusal::Degenerate);
        }
        if at_lo == at_hi {
            return Ok(None);
        }
        // The orientation of (limit, t) against the edge is monotone in t: bisect on the
        // doubles between lo and hi, in their order.
        let (mut lo, mut hi) = (key(self.lo), key(self.hi));
        // The keys of doubles of both signs are more than `i64::MAX` apart.
        while i128::from(hi) - i128::from(lo) > 1 {
            let mid = ((i128::from(lo) + i128::from(hi)) / 2) as i64;
            match orient(p, q, self.point(unkey(mid))) {
                Ordering::Equal => {
                    lo = mid;
                    break;
                }
                s if s == at_lo => lo = mid,
                _ => hi = mid,
            }
        }
        let inward = (q[a] > p[a]) == self.inward_positive;
        Ok(Some((self.point(unkey(lo)), inward)))
    }
}

/// The doubles in order as integers (`-0` and `0` alike).
fn key(v: f64) -> i64 {
    let b = v.to_bits() as i64;
    if b < 0 {
        -(b & i64::MAX)
    } else {
        b
    }
}

fn unkey(k: i64) -> f64 {
    if k < 0 {
        -f64::from_bits(k.unsigned_abs())
    } else {
        f64::from_bits(k as u64)
    }
}

fn kind_of(p: [f64; 2], d: &Bounds) -> Result<Kind, Refusal> {
    let (x, y) = (p[0], p[1]);
    if x == d.x0 || x == d.x1 || y == d.y0 || y == d.y1 {
        return Err(Refusal::OnLine);
    }
    Ok(if d.x0 < x && x < d.x1 && d.y0 < y && y < d.y1 {
        Kind::In
    } else {
        Kind::Out
    })
}

/// The operand's rings cut at `∂D` (see the module documentation).
pub(crate) fn cut(view: &RingsView<'_>, d: &Bounds) -> Result<Cut, Refusal> {
    let mut out = Cut {
        inner: OwnedRings {
            coords: Vec::new(),
            ring_offsets: vec![0],
            polygon_offsets: view.polygon_offsets.to_vec(),
        },
        rings: Vec::new(),
        chains: Vec::new(),
    };
    let sides = Side::all(d);
    let (mut clipped, mut scratch) = (Vec::new(), Vec::new());
    // The offsets were checked before the window is tried.
    let rings = view.rings(0).map_err(|_| Refusal::Degenerate)?;
    for (p, r, coords) in rings {
        let mut points = coords.to_vec();
        points.dedup();
        while points.len() > 1 && points.first() == points.last() {
            points.pop();
        }
        // The ring with its cut points, each vertex's kind beside it.
        let mut cut_ring: Vec<([f64; 2], Kind)> = Vec::with_capacity(points.len());
        for (i, &a) in points.iter().enumerate() {
            let b = points[(i + 1) % points.len()];
            let (ka, kb) = (kind_of(a, d)?, kind_of(b, d)?);
            cut_ring.push((a, ka));
            let mut found = Vec::new();
            for side in &sides {
                if let Some(c) = side.crossing(a, b)? {
                    found.push(c);
                }
            }
            match (ka, kb, found.as_slice()) {
                (Kind::In, Kind::In, []) | (Kind::Out, Kind::Out, []) => {}
                (Kind::In, Kind::Out, [(c, false)]) | (Kind::Out, Kind::In, [(c, true)]) => {
                    cut_ring.push((*c, Kind::Cut));
                }
                (Kind::Out, Kind::Out, [(c0, i0), (c1, i1)]) if i0 != i1 && c0 != c1 => {
                    let (first, second) = if *i0 { (c0, c1) } else { (c1, c0) };
                    cut_ring.push((*first, Kind::Cut));
                    cut_ring.push((*second, Kind::Cut));
                }
                _ => return Err(Refusal::Degenerate),
            }
        }
        let cuts = cut_ring.iter().filter(|c| c.1 == Kind::Cut).count();
        let place = if cuts > 0 {
            RingPlace::Crossing
        } else if cut_ring.iter().all(|c| c.1 == Kind::In) {
            RingPlace::Inside
        } else if cut_ring.iter().all(|c| c.1 == Kind::Out) {
            RingPlace::Outside
        } else {
            return Err(Refusal::Degenerate);
        };
        let inner = &mut out.inner.coords;
        match place {
            RingPlace::Inside => inner.extend_from_slice(&points),
            RingPlace::Outside => {
                // A ring around D winds around all of D, in its own direction.
                if points.len() >= 3 && inside_ring(&points, [d.x0, d.y0]) == Some(true) {
                    let mut frame = vec![[d.x0, d.y0], [d.x1, d.y0], [d.x1, d.y1], [d.x0, d.y1]];
                    if area_sign(&points) == Ordering::Less {
                        frame.reverse();
                    }
                    inner.extend_from_slice(&frame);
                }
            }
            RingPlace::Crossing => {
                let with_cuts: Vec<[f64; 2]> = cut_ring.iter().map(|c| c.0).collect();
                clip_ring(&with_cuts, d, &mut clipped, &mut scratch);
                // The clip repeats a cut point where an outside run began or ended.
                clipped.dedup();
                while clipped.len() > 1 && clipped.first() == clipped.last() {
                    clipped.pop();
                }
                inner.extend_from_slice(&clipped);
                out.chains.extend(chains(&cut_ring, p)?);
            }
        }
        out.inner.ring_offsets.push(inner.len() as i64);
        out.rings.push(CutRing {
            polygon: p,
            ring: r,
            place,
            points,
        });
    }
    Ok(out)
}

/// The runs of a cut ring outside `D`, from a cut point through outside vertices to the
/// next cut point.
fn chains(ring: &[([f64; 2], Kind)], polygon: usize) -> Result<Vec<Chain>, Refusal> {
    let n = ring.len();
    let mut out = Vec::new();
    for i in 0..n {
        if ring[i].1 != Kind::Cut || ring[(i + 1) % n].1 != Kind::Out {
            continue;
        }
        let mut outside = Vec::new();
        let mut j = (i + 1) % n;
        while ring[j].1 == Kind::Out {
            outside.push(ring[j].0);
            j = (j + 1) % n;
        }
        if ring[j].1 != Kind::Cut {
            return Err(Refusal::Degenerate);
        }
        out.push(Chain {
            polygon,
            start: ring[i].0,
            outside,
            end: ring[j].0,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::focus::tests::view;

    const D: Bounds = Bounds {
        x0: -1.0,
        y0: -1.0,
        x1: 3.0,
        y1: 3.0,
    };

    #[test]
    fn a_huge_triangle_is_cut_where_its_edges_leave_the_window() {
        let triangle = [[0.0, 0.0], [1e300, 0.0], [0.0, 1e300]];
        let cut = cut(&view(&triangle, &[0, 3]), &D).unwrap();
        assert_eq!(cut.rings[0].place, RingPlace::Crossing);
        assert_eq!(
            cut.inner.coords,
            vec![[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]]
        );
        assert_eq!(cut.chains.len(), 1);
        let chain = &cut.chains[0];
        assert_eq!((chain.start, chain.end), ([3.0, 0.0], [0.0, 3.0]));
        assert_eq!(chain.outside, vec![[1e300, 0.0], [0.0, 1e300]]);
    }

    #[test]
    fn an_edge_through_the_window_gets_both_cut_points_within_an_ulp() {
        // Both ends far away, the line y = 0.3 x through the window: in f64 from either
        // end the crossings would be off by ulps of 1e300.
        let p = [-1e300, -3e299];
        let q = [1e300, 3e299];
        let triangle = [p, q, [-1e300, 1e300]];
        let cut = cut(&view(&triangle, &[0, 3]), &D).unwrap();
        let c = &cut.chains;
        assert_eq!(c.len(), 1);
        assert_eq!((c[0].start[0], c[0].end[0]), (D.x1, D.x0));
        for point in [c[0].start, c[0].end] {
            // on the line of the edge within an ulp: the neighbours across it flip sides
            let side = if point[0] == D.x0 || point[0] == D.x1 {
                1
            } else {
                0
            };
            let mut up = point;
            up[side] = point[side] + point[side].abs().max(1.0) * f64::EPSILON * 2.0;
            let mut down = point;
            down[side] = point[side] - point[side].abs().max(1.0) * f64::EPSILON * 2.0;
            assert_ne!(orient(p, q, up), orient(p, q, down), "{point:?}");
        }
    }

    #[test]
    fn a_ring_around_the_window_clips_to_the_window_itself() {
        let square = [
            [-1e300, -1e300],
            [-1e300, 1e300],
            [1e300, 1e300],
            [1e300, -1e300],
        ];
        let cut = cut(&view(&square, &[0, 4]), &D).unwrap();
        assert_eq!(cut.rings[0].place, RingPlace::Outside);
        // clockwise as given
        assert_eq!(
            cut.inner.coords,
            vec![[-1.0, 3.0], [3.0, 3.0], [3.0, -1.0], [-1.0, -1.0]]
        );
        assert!(cut.chains.is_empty());
    }

    #[test]
    fn a_vertex_on_a_line_of_the_window_is_refused() {
        let on = [[-1.0, 10.0], [20.0, 10.0], [20.0, 20.0]];
        assert_eq!(cut(&view(&on, &[0, 3]), &D).unwrap_err(), Refusal::OnLine);
        let corner = [[-2.0, -2.0], [0.0, 0.0], [-2.0, 0.0]];
        assert_eq!(
            cut(&view(&corner, &[0, 3]), &D).unwrap_err(),
            Refusal::Degenerate
        );
    }
}
