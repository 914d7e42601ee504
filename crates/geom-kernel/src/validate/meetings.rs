//! Where edges meet: a sweep over the edges' boxes finds every pair of edges that share
//! a point, and each pair is classified exactly (crossing, touching at a point, or
//! overlapping along a stretch). Touches between rings are then examined at their node:
//! two rings that meet at a point but pass through each other there cross.

use super::exact::{angle_cmp, in_box, orient, P};
use super::hubs::{self, NO_HUB};
use super::rings::{Read, Ring};
use super::{Problem, ProblemKind};
use std::cmp::Ordering::{self, Equal, Less};
use std::collections::HashSet;

/// Two rings that touch at one point without crossing there.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Touch {
    pub point: P,
    /// Indices into [`Read::rings`].
    pub rings: [u32; 2],
}

struct Edge {
    a: P,
    b: P,
    ring: u32,
    index: u32,
    bbox: [f64; 4],
    /// The settled hub ([`super::hubs`]) at `a` and at `b`, or [`NO_HUB`].
    hubs: [u32; 2],
}

/// Whether two edges both end at one settled hub, where [`super::hubs`] has judged
/// their rings already.
fn share_a_hub(s: &Edge, t: &Edge) -> bool {
    s.hubs
        .iter()
        .any(|&h| h != NO_HUB && (h == t.hubs[0] || h == t.hubs[1]))
}

/// How two edges meet.
enum Meeting {
    Apart,
    /// Each crosses the other at a point inside both.
    Cross,
    /// They share exactly one point, an endpoint of at least one of them.
    Touch(P),
    /// Collinear, sharing a stretch of positive length that starts at the point.
    Overlap(P),
}

fn meet(s: &Edge, t: &Edge) -> Meeting {
    let o = [
        orient(s.a, s.b, t.a),
        orient(s.a, s.b, t.b),
        orient(t.a, t.b, s.a),
        orient(t.a, t.b, s.b),
    ];
    if o[0] == Equal && o[1] == Equal {
        // Collinear: compare along the axis the line is not perpendicular to.
        let axis = usize::from(s.a[0] == s.b[0]);
        let lo = |e: &Edge| if e.a[axis] <= e.b[axis] { e.a } else { e.b };
        let hi = |e: &Edge| if e.a[axis] <= e.b[axis] { e.b } else { e.a };
        let start = if lo(s)[axis] >= lo(t)[axis] {
            lo(s)
        } else {
            lo(t)
        };
        let end = if hi(s)[axis] <= hi(t)[axis] {
            hi(s)
        } else {
            hi(t)
        };
        return match start[axis].total_cmp(&end[axis]) {
            Less => Meeting::Overlap(start),
            Equal => Meeting::Touch(start),
            _ => Meeting::Apart,
        };
    }
    let strict = |x: Ordering, y: Ordering| x != Equal && y != Equal && x != y;
    if strict(o[0], o[1]) && strict(o[2], o[3]) {
        return Meeting::Cross;
    }
    let candidates = [
        (o[0], t.a, s),
        (o[1], t.b, s),
        (o[2], s.a, t),
        (o[3], s.b, t),
    ];
    candidates
        .into_iter()
        .find(|&(side, p, e)| side == Equal && in_box(e.a, e.b, p))
        .map_or(Meeting::Apart, |(_, p, _)| Meeting::Touch(p))
}

/// Where the lines of two crossing edges meet, in floats: only to name the place.
fn crossing_point(s: &Edge, t: &Edge) -> P {
    let d = [s.b[0] - s.a[0], s.b[1] - s.a[1]];
    let e = [t.b[0] - t.a[0], t.b[1] - t.a[1]];
    let w = [t.a[0] - s.a[0], t.a[1] - s.a[1]];
    let u = (w[0] * e[1] - w[1] * e[0]) / (d[0] * e[1] - d[1] * e[0]);
    [s.a[0] + u * d[0], s.a[1] + u * d[1]]
}

/// The ring's neighbours of `p` along `e`: the points before and after it on the ring.
fn around(ring: &Ring, e: &Edge, p: P) -> [P; 2] {
    let i = e.index as usize;
    let n = ring.len();
    if p == e.a {
        [ring.point(i + n - 1), e.b]
    } else if p == e.b {
        [e.a, ring.point(i + 2)]
    } else {
        [e.a, e.b]
    }
}

/// Whether the direction to `x` lies strictly inside the counter-clockwise turn from
/// the direction to `from` to the direction to `to`, around `p`.
fn in_sector(p: P, from: P, to: P, x: P) -> bool {
    let after_from = angle_cmp(p, from, x) == Less;
    let before_to = angle_cmp(p, x, to) == Less;
    if angle_cmp(p, from, to) == Less {
        after_from && before_to
    } else {
        after_from || before_to
    }
}

/// Whether two rings that meet at `p` (with neighbours `a` and `b` there) cross: one
/// ring's neighbours lie on both sides of the other's two edges. A shared direction is
/// an overlap, which the edge pairs report.
fn cross_at(p: P, a: [P; 2], b: [P; 2]) -> bool {
    let same = |u: P, v: P| orient(p, u, v) == Equal && (in_box(p, u, v) || in_box(p, v, u));
    if a.iter().any(|&u| b.iter().any(|&v| same(u, v))) {
        return false;
    }
    in_sector(p, a[0], a[1], b[0]) != in_sector(p, a[0], a[1], b[1])
}

struct Finder<'a> {
    read: &'a Read,
    edges: Vec<Edge>,
    problems: &'a mut Vec<Problem>,
    self_touches: HashSet<(u32, [u64; 2])>,
    nodes: HashSet<(u32, u32, [u64; 2])>,
    touches: Vec<Touch>,
    tainted: HashSet<usize>,
    /// Pairs of edges examined (a structural count for the tests).
    #[cfg(test)]
    examined: usize,
}

/// What the sweep leaves for the topology checks.
pub(crate) struct Found {
    /// Touches between rings at points, where they do not cross.
    pub touches: Vec<Touch>,
    /// Polygons with a ring that crosses, overlaps or touches where it may not.
    pub tainted: HashSet<usize>,
    /// Pairs of edges the sweep examined.
    #[cfg(test)]
    pub examined: usize,
}

fn key(p: P) -> [u64; 2] {
    [p[0].to_bits(), p[1].to_bits()]
}

impl Finder<'_> {
    fn push(&mut self, kind: ProblemKind, ring: u32, vertex: Option<usize>, at: P, reason: String) {
        let r = &self.read.rings[ring as usize];
        self.tainted.insert(r.polygon);
        self.problems.push(Problem {
            kind,
            polygon: r.polygon,
            ring: Some(r.ring),
            vertex,
            point: Some(self.read.scale.undo(at)),
            reason,
        });
    }

    fn show(&self, p: P) -> String {
        format!("{:?}", self.read.scale.undo(p))
    }

    /// The pair `(i, j)` of edges whose boxes meet.
    fn examine(&mut self, i: usize, j: usize) {
        #[cfg(test)]
        {
            self.examined += 1;
        }
        // Name problems on the first ring in input order, the other as the partner.
        let (i, j) = if (self.edges[i].ring, self.edges[i].index)
            <= (self.edges[j].ring, self.edges[j].index)
        {
            (i, j)
        } else {
            (j, i)
        };
        let (s, t) = (&self.edges[i], &self.edges[j]);
        let rings = &self.read.rings;
        let ring = &rings[s.ring as usize];
        if s.ring == t.ring {
            let n = ring.len() as u32;
            let (first, second) = if (s.index + 1) % n == t.index {
                (s, t)
            } else if (t.index + 1) % n == s.index {
                (t, s)
            } else {
                return self.examine_apart(i, j);
            };
            // Consecutive edges share their middle vertex; they must not fold back.
            if orient(first.a, first.b, second.b) == Equal
                && (in_box(first.a, first.b, second.b) || in_box(second.a, second.b, first.a))
            {
                let v = ring.vertex(second.index as usize);
                let at = first.b;
                let reason = format!("ring turns back on itself at vertex {v} {}", self.show(at));
                self.push(
                    ProblemKind::SelfIntersection,
                    first.ring,
                    Some(v),
                    at,
                    reason,
                );
            }
            return;
        }
        self.examine_apart(i, j)
    }

    /// Two edges that are not consecutive on one ring.
    fn examine_apart(&mut self, i: usize, j: usize) {
        let (s, t) = (&self.edges[i], &self.edges[j]);
        let rings = &self.read.rings;
        let (ring, other) = (&rings[s.ring as usize], &rings[t.ring as usize]);
        let (sr, tr) = (s.ring, t.ring);
        let partner = format!("polygon {}, ring {}", other.polygon, other.ring);
        let same_polygon = ring.polygon == other.polygon;
        match meet(s, t) {
            Meeting::Apart => {}
            Meeting::Cross => {
                self.tainted.insert(other.polygon);
                let at = crossing_point(s, t);
                let (kind, reason) = if sr == tr {
                    (
                        ProblemKind::SelfIntersection,
                        format!("ring crosses itself near {}", self.show(at)),
                    )
                } else {
                    let kind = if same_polygon {
                        ProblemKind::RingsIntersect
                    } else {
                        ProblemKind::Overlap
                    };
                    (
                        kind,
                        format!("ring crosses {partner} near {}", self.show(at)),
                    )
                };
                self.push(kind, sr, None, at, reason);
            }
            Meeting::Overlap(at) => {
                self.tainted.insert(other.polygon);
                let (kind, reason) = if sr == tr {
                    (
                        ProblemKind::SelfIntersection,
                        format!("ring overlaps itself along an edge from {}", self.show(at)),
                    )
                } else if same_polygon {
                    (
                        ProblemKind::RingsIntersect,
                        format!(
                            "an edge overlaps an edge of {partner} near {}",
                            self.show(at)
                        ),
                    )
                } else {
                    (
                        ProblemKind::SharedEdge,
                        format!("an edge from {} is shared with {partner}", self.show(at)),
                    )
                };
                self.push(kind, sr, None, at, reason);
            }
            Meeting::Touch(p) if sr == tr => {
                if self.self_touches.insert((sr, key(p))) {
                    let at_vertex = (p == s.a || p == s.b) && (p == t.a || p == t.b);
                    let (v, reason) = if at_vertex {
                        let v = ring.vertex(t.index as usize + usize::from(p == t.b));
                        (
                            Some(v),
                            format!("ring touches itself at vertex {v} {}", self.show(p)),
                        )
                    } else {
                        (
                            None,
                            format!("ring touches itself inside an edge at {}", self.show(p)),
                        )
                    };
                    self.push(ProblemKind::SelfTouch, sr, v, p, reason);
                }
            }
            Meeting::Touch(p) => {
                if !self.nodes.insert((sr, tr, key(p))) {
                    return;
                }
                if cross_at(p, around(ring, s, p), around(other, t, p)) {
                    self.tainted.insert(other.polygon);
                    let kind = if same_polygon {
                        ProblemKind::RingsIntersect
                    } else {
                        ProblemKind::Overlap
                    };
                    let reason = format!("ring crosses {partner} at {}", self.show(p));
                    self.push(kind, sr, None, p, reason);
                } else {
                    self.touches.push(Touch {
                        point: p,
                        rings: [sr, tr],
                    });
                }
            }
        }
    }
}

/// Every meeting of edges that breaks a rule becomes a problem; the touches between
/// rings that are allowed where they are (points, no crossing) are returned.
///
/// The sweep visits edges by their least x and keeps those whose box still reaches the
/// sweep; a pair is examined when the boxes meet in y too. That is `O(n log n + m)` for
/// `m` pairs of edges with meeting boxes: consecutive edges, and pairs that come close.
/// Pairs of edges that both end at a point settled by [`super::hubs`] (many rings meeting
/// at a vertex, all of whose boxes meet there) are passed over without a test.
pub(crate) fn find(read: &Read, problems: &mut Vec<Problem>) -> Found {
    let hubs = hubs::settle(read);
    let mut edges = Vec::new();
    for (tag, ring) in read.rings.iter().enumerate() {
        for i in 0..ring.len() {
            let (a, b) = (ring.point(i), ring.point(i + 1));
            edges.push(Edge {
                a,
                b,
                ring: tag as u32,
                index: i as u32,
                bbox: [
                    a[0].min(b[0]),
                    a[1].min(b[1]),
                    a[0].max(b[0]),
                    a[1].max(b[1]),
                ],
                hubs: [hubs.at(a), hubs.at(b)],
            });
        }
    }
    edges.sort_unstable_by(|s, t| s.bbox[0].total_cmp(&t.bbox[0]));
    let mut finder = Finder {
        read,
        edges,
        problems,
        self_touches: HashSet::new(),
        nodes: HashSet::new(),
        touches: hubs.touches,
        tainted: HashSet::new(),
        #[cfg(test)]
        examined: 0,
    };
    let mut active: Vec<usize> = Vec::new();
    for i in 0..finder.edges.len() {
        let [x0, y0, _, y1] = finder.edges[i].bbox;
        let edges = &finder.edges;
        active.retain(|&j| edges[j].bbox[2] >= x0);
        let pairs: Vec<usize> = active
            .iter()
            .copied()
            .filter(|&j| edges[j].bbox[1] <= y1 && y0 <= edges[j].bbox[3])
            .filter(|&j| !share_a_hub(&edges[j], &edges[i]))
            .collect();
        for j in pairs {
            finder.examine(j, i);
        }
        active.push(i);
    }
    Found {
        touches: finder.touches,
        tainted: finder.tainted,
        #[cfg(test)]
        examined: finder.examined,
    }
}
