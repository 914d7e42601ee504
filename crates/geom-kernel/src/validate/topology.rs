//! The rules between rings that do not cross: every hole inside its shell, no hole
//! inside another, no shell inside another polygon, and a connected interior.

use super::exact::{in_box, orient, P};
use super::meetings::Touch;
use super::rings::{Read, Ring};
use super::{Problem, ProblemKind};
use std::cmp::Ordering::{Equal, Greater};
use std::collections::{HashMap, HashSet};

/// Where a point lies with respect to one ring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Place {
    Inside,
    Outside,
    Boundary,
}

/// Exact crossing-number point location: a ray towards +x, each edge taken half-open in
/// y so that a vertex on the ray counts once. Only edges whose y range holds `p` can
/// touch the ray or hold `p`, so `edges` may be any superset of them.
fn locate_among(ring: &Ring, edges: impl Iterator<Item = usize>, p: P) -> Place {
    let [x0, y0, x1, y1] = ring.bbox;
    if p[0] < x0 || p[0] > x1 || p[1] < y0 || p[1] > y1 {
        return Place::Outside;
    }
    let mut inside = false;
    for i in edges {
        let (a, b) = (ring.point(i), ring.point(i + 1));
        if in_box(a, b, p) && orient(a, b, p) == Equal {
            return Place::Boundary;
        }
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let (lo, hi) = if a[1] < b[1] { (a, b) } else { (b, a) };
            if orient(lo, hi, p) == Greater {
                inside = !inside;
            }
        }
    }
    if inside {
        Place::Inside
    } else {
        Place::Outside
    }
}

fn locate(ring: &Ring, p: P) -> Place {
    locate_among(ring, 0..ring.len(), p)
}

/// A ring's edges bucketed by y, for many point locations in one ring: a query reads
/// the edges of its point's bucket only. The bucket of a y is a monotone float function
/// of y, so an edge whose y range holds a point's y is always in that point's bucket;
/// the tests on the edges stay exact.
struct Locator<'a> {
    ring: &'a Ring,
    low: f64,
    height: f64,
    /// Bucket `k`'s edges are `edges[starts[k]..starts[k + 1]]`.
    starts: Vec<usize>,
    edges: Vec<u32>,
}

impl<'a> Locator<'a> {
    /// `None` when the buckets would hold more than 16 entries per edge (long edges
    /// spanning many buckets): a plain scan is then as good.
    fn new(ring: &'a Ring) -> Option<Locator<'a>> {
        let n = ring.len();
        let (low, high) = (ring.bbox[1], ring.bbox[3]);
        let height = (high - low) / n as f64;
        if !(height > 0.0 && height.is_finite()) {
            return None;
        }
        let mut locator = Locator {
            ring,
            low,
            height,
            starts: vec![0; n + 1],
            edges: Vec::new(),
        };
        let span = |l: &Locator<'_>, i: usize| {
            let (a, b) = (ring.point(i), ring.point(i + 1));
            l.bucket(a[1].min(b[1]))..=l.bucket(a[1].max(b[1]))
        };
        let mut total = 0;
        for i in 0..n {
            for k in span(&locator, i) {
                locator.starts[k + 1] += 1;
                total += 1;
            }
        }
        if total > 16 * n {
            return None;
        }
        for k in 0..n {
            locator.starts[k + 1] += locator.starts[k];
        }
        let mut fill = locator.starts.clone();
        locator.edges = vec![0; total];
        for i in 0..n {
            for k in span(&locator, i) {
                locator.edges[fill[k]] = i as u32;
                fill[k] += 1;
            }
        }
        Some(locator)
    }

    fn bucket(&self, y: f64) -> usize {
        // `as` saturates: below the box is bucket 0, NaN cannot occur (finite input).
        (((y - self.low) / self.height) as usize).min(self.starts.len() - 2)
    }

    fn locate(&self, p: P) -> Place {
        let k = self.bucket(p[1]);
        let edges = self.edges[self.starts[k]..self.starts[k + 1]].iter();
        locate_among(self.ring, edges.map(|&i| i as usize), p)
    }
}

/// How to locate points in one ring: by a scan of its edges, or through a [`Locator`].
enum Container<'a> {
    Scan(&'a Ring),
    Indexed(Locator<'a>),
}

impl<'a> Container<'a> {
    /// An index when the ring is to take `queries` locations and is big enough to gain.
    fn new(ring: &'a Ring, queries: usize) -> Container<'a> {
        if queries > 4 && ring.len() > 32 {
            if let Some(locator) = Locator::new(ring) {
                return Container::Indexed(locator);
            }
        }
        Container::Scan(ring)
    }

    fn locate(&self, p: P) -> Place {
        match self {
            Container::Scan(ring) => locate(ring, p),
            Container::Indexed(locator) => locator.locate(p),
        }
    }
}

/// Where ring `r` lies with respect to ring `s`, which it does not cross: decided at its
/// first vertex off `s`, and with the (float) midpoint of an edge when every vertex of
/// `r` is on `s`. Also returns the vertex index of `r` that decided.
fn probe(r: &Ring, s: &Ring) -> (Place, usize) {
    probe_in(r, &Container::Scan(s))
}

/// [`probe`] with the container ready.
fn probe_in(r: &Ring, s: &Container<'_>) -> (Place, usize) {
    for i in 0..r.len() {
        let place = s.locate(r.pts[i]);
        if place != Place::Boundary {
            return (place, i);
        }
    }
    for i in 0..r.len() {
        let (a, b) = (r.point(i), r.point(i + 1));
        let mid = [a[0] * 0.5 + b[0] * 0.5, a[1] * 0.5 + b[1] * 0.5];
        let place = s.locate(mid);
        if place != Place::Boundary {
            return (place, i);
        }
    }
    (Place::Boundary, 0)
}

fn contains_box(outer: &[f64; 4], inner: &[f64; 4]) -> bool {
    outer[0] <= inner[0] && outer[1] <= inner[1] && inner[2] <= outer[2] && inner[3] <= outer[3]
}

/// Pairs `(outer, inner)` among `ids` whose boxes nest: sorted by least x, each ring's
/// candidates are the ones that start within its x range.
fn box_nestings(read: &Read, ids: &[u32]) -> Vec<(u32, u32)> {
    let boxes = |i: u32| &read.rings[i as usize].bbox;
    let mut sorted = ids.to_vec();
    sorted.sort_unstable_by(|&a, &b| boxes(a)[0].total_cmp(&boxes(b)[0]));
    let mut pairs = Vec::new();
    for &outer in &sorted {
        // Equal least x: the inner ring can sit before the outer one in the order.
        let first = sorted.partition_point(|&i| boxes(i)[0] < boxes(outer)[0]);
        for &inner in sorted[first..]
            .iter()
            .take_while(|&&i| boxes(i)[0] <= boxes(outer)[2])
        {
            if inner != outer && contains_box(boxes(outer), boxes(inner)) {
                pairs.push((outer, inner));
            }
        }
    }
    pairs
}

struct Checker<'a> {
    read: &'a Read,
    problems: &'a mut Vec<Problem>,
}

impl Checker<'_> {
    fn push(&mut self, kind: ProblemKind, ring: u32, vertex: usize, reason: String) {
        let r = &self.read.rings[ring as usize];
        self.problems.push(Problem {
            kind,
            polygon: r.polygon,
            ring: Some(r.ring),
            vertex: Some(r.vertex(vertex)),
            point: Some(self.read.scale.undo(r.point(vertex))),
            reason,
        });
    }
}

/// The rings of one polygon: its shell (when it was readable) and its holes.
#[derive(Default)]
struct Members {
    shell: Option<u32>,
    holes: Vec<u32>,
}

/// Checks the location rules for every polygon not in `tainted` (polygons whose rings
/// cross or overlap, where the rules are moot), and the connectivity of each interior.
pub(crate) fn check(
    read: &Read,
    touches: &[Touch],
    tainted: &HashSet<usize>,
    problems: &mut Vec<Problem>,
) {
    let mut checker = Checker { read, problems };
    let mut polygons: HashMap<usize, Members> = HashMap::new();
    for (id, r) in read.rings.iter().enumerate() {
        let m = polygons.entry(r.polygon).or_default();
        if r.ring == 0 {
            m.shell = Some(id as u32);
        } else {
            m.holes.push(id as u32);
        }
    }
    let mut order: Vec<usize> = polygons.keys().copied().collect();
    order.sort_unstable();
    let rings = &read.rings;
    for p in &order {
        let m = &polygons[p];
        let Some(shell) = m.shell.filter(|_| !tainted.contains(p)) else {
            continue;
        };
        let mut inside = Vec::with_capacity(m.holes.len());
        let container = Container::new(&rings[shell as usize], m.holes.len());
        for &h in &m.holes {
            let (place, v) = probe_in(&rings[h as usize], &container);
            if place == Place::Outside {
                let reason = "hole lies outside its polygon's shell".into();
                checker.push(ProblemKind::HoleOutsideShell, h, v, reason);
            } else {
                inside.push(h);
            }
        }
        for (outer, inner) in box_nestings(read, &inside) {
            let (place, v) = probe(&rings[inner as usize], &rings[outer as usize]);
            if place == Place::Inside {
                let reason = format!(
                    "hole lies inside hole {} of its polygon",
                    rings[outer as usize].ring
                );
                checker.push(ProblemKind::NestedHoles, inner, v, reason);
            }
        }
    }
    let shells: Vec<u32> = order
        .iter()
        .filter(|p| !tainted.contains(p))
        .filter_map(|p| polygons[p].shell)
        .collect();
    let mut nested: HashSet<u32> = HashSet::new();
    let pairs = box_nestings(read, &shells);
    // The pairs come grouped by their outer ring: one container per group.
    for group in pairs.chunk_by(|x, y| x.0 == y.0) {
        let o = &rings[group[0].0 as usize];
        let container = Container::new(o, group.len());
        for &(_, inner) in group {
            if nested.contains(&inner) {
                continue;
            }
            let i = &rings[inner as usize];
            let (place, v) = probe_in(i, &container);
            if place != Place::Inside {
                continue;
            }
            let in_a_hole = polygons[&o.polygon].holes.iter().any(|&h| {
                let hole = &rings[h as usize];
                contains_box(&hole.bbox, &i.bbox) && probe(i, hole).0 == Place::Inside
            });
            if !in_a_hole {
                nested.insert(inner);
                let reason = format!("shell lies inside the shell of polygon {}", o.polygon);
                checker.push(ProblemKind::NestedShells, inner, v, reason);
            }
        }
    }
    disconnected(&mut checker, touches);
}

/// GEOS's rule for a connected interior: link each ring to the points where it touches
/// another ring of its polygon; the interior is cut in two exactly when these links
/// close a cycle (two rings touching twice, or a chain of holes from shell to shell).
fn disconnected(checker: &mut Checker<'_>, touches: &[Touch]) {
    let rings = &checker.read.rings;
    let mut parent: Vec<usize> = (0..rings.len()).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    let mut points: HashMap<(usize, [u64; 2]), usize> = HashMap::new();
    let mut links: HashSet<(u32, usize)> = HashSet::new();
    let mut reported: HashSet<usize> = HashSet::new();
    for t in touches {
        let polygon = rings[t.rings[0] as usize].polygon;
        if polygon != rings[t.rings[1] as usize].polygon {
            continue;
        }
        let key = (polygon, [t.point[0].to_bits(), t.point[1].to_bits()]);
        let node = *points.entry(key).or_insert_with(|| {
            parent.push(parent.len());
            parent.len() - 1
        });
        for ring in t.rings {
            if !links.insert((ring, node)) {
                continue;
            }
            let (a, b) = (find(&mut parent, ring as usize), find(&mut parent, node));
            if a != b {
                parent[a] = b;
            } else if reported.insert(polygon) {
                let r = &rings[ring as usize];
                checker.problems.push(Problem {
                    kind: ProblemKind::DisconnectedInterior,
                    polygon,
                    ring: Some(r.ring),
                    vertex: None,
                    point: Some(checker.read.scale.undo(t.point)),
                    reason: format!(
                        "interior is disconnected: its rings touch in a cycle closing at {:?}",
                        checker.read.scale.undo(t.point)
                    ),
                });
            }
        }
    }
}
