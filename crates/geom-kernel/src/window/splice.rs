//! Splicing the answer inside the window with the large operand outside it.
//!
//! Inside `D` the answer was computed on `D`'s grid from the large operand cut at `∂D`
//! ([`super::cut`]); near `∂D` it is that operand itself, so its rings reach `∂D` only at
//! the cut points (*ports*), where an edge from the inside meets a run along `∂D`.
//! Outside, the answer is the large operand as given: its [`Chain`]s run from port to
//! port. The splice walks each inside run of the answer from the port it leaves `∂D` at
//! to the port it reaches `∂D` at, continues along the chain that starts or ends there
//! (backwards when the answer runs against the input's order), and so on until the ring
//! closes. The runs along `∂D` are dropped (the answer lies on both sides of them), and
//! so are the ports themselves: the vertices on either side of a port are the ends of
//! the input edge it was cut from, so that edge comes back as given.
//!
//! Polygon structure follows from what is glued: an inside polygon and a large-operand
//! polygon that share a spliced ring meet along a piece of `∂D`, so they are one polygon
//! of the answer; an inside polygon whose shell is all of `∂D` joins the large polygon
//! around `D`. Each such component has exactly one counter-clockwise ring, its shell
//! (every ring has the answer on its left, so the exact area sign says which), and the
//! rest are its holes. Anything else — a port the answer does not reach, a chain left
//! over, a component with no shell or two — refuses the splice (`None`), and the caller
//! computes the operation the ordinary way.

use super::cut::{Cut, RingPlace};
use super::exact_sum::{area_sign, inside_ring, to_right_hand};
use crate::focus::Bounds;
use crate::layout::MultiPolygon;
use std::cmp::Ordering;
use std::collections::HashMap;

/// A point's bits (`-0` as `0`), for finding ports.
type Key = (u64, u64);

fn key(p: [f64; 2]) -> Key {
    ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits())
}

/// Whether the edge `a → b` runs along one of `D`'s sides.
fn along_boundary(a: [f64; 2], b: [f64; 2], d: &Bounds) -> bool {
    (a[0] == d.x0 && b[0] == d.x0)
        || (a[0] == d.x1 && b[0] == d.x1)
        || (a[1] == d.y0 && b[1] == d.y0)
        || (a[1] == d.y1 && b[1] == d.y1)
}

/// A run of an inside ring from the port where it leaves `∂D` to the port where it
/// reaches `∂D` again, with the vertices between (none for an edge across a corner).
struct Piece {
    polygon: usize,
    to: Key,
    between: Vec<[f64; 2]>,
}

/// What a ring of the answer is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Shell,
    Hole,
}

/// Union–find over the inside polygons and then the large operand's polygons.
struct Components {
    parent: Vec<usize>,
}

impl Components {
    fn root(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn join(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.root(a), self.root(b));
        self.parent[ra.max(rb)] = ra.min(rb);
    }
}

/// The answer inside `D` and the large operand outside it as one multi-polygon (see the
/// module documentation), or `None` when they do not fit together.
pub(crate) fn splice(inside: &MultiPolygon, cut: &Cut, d: &Bounds) -> Option<MultiPolygon> {
    let mut ports: HashMap<Key, (usize, bool)> = HashMap::new();
    for (c, chain) in cut.chains.iter().enumerate() {
        for (point, is_start) in [(chain.start, true), (chain.end, false)] {
            if ports.insert(key(point), (c, is_start)).is_some() {
                return None;
            }
        }
    }
    let n_inside = inside.len();
    let n_large = cut.rings.iter().map(|r| r.polygon + 1).max().unwrap_or(0);
    let mut parts = Components {
        parent: (0..n_inside + n_large).collect(),
    };
    let mut rings: Vec<(usize, Vec<[f64; 2]>, Option<Role>)> = Vec::new();
    let mut pieces: Vec<Piece> = Vec::new();
    let mut leaving: HashMap<Key, usize> = HashMap::new();
    let mut frames = Vec::new();
    for p in 0..n_inside {
        for (k, ring) in inside.polygon(p).into_iter().enumerate() {
            let n = ring.len();
            let at: Vec<usize> = (0..n)
                .filter(|&j| ports.contains_key(&key(ring[j])))
                .collect();
            if at.is_empty() {
                let on = (0..n)
                    .filter(|&j| along_boundary(ring[j], ring[(j + 1) % n], d))
                    .count();
                match (on, k) {
                    (0, _) => {
                        let role = if k == 0 { Role::Shell } else { Role::Hole };
                        rings.push((p, ring.to_vec(), Some(role)));
                    }
                    // The shell is D's boundary: the large operand covers all of it.
                    (on, 0) if on == n => frames.push(p),
                    _ => return None,
                }
                continue;
            }
            // Each port has one edge along ∂D and one into D; runs alternate.
            let leaves = |j: usize| {
                let before = along_boundary(ring[(j + n - 1) % n], ring[j], d);
                let after = along_boundary(ring[j], ring[(j + 1) % n], d);
                (before != after).then_some(before)
            };
            for (i, &j) in at.iter().enumerate() {
                let t = at[(i + 1) % at.len()];
                let (now, next) = (leaves(j)?, leaves(t)?);
                if now == next || at.len() < 2 {
                    return None;
                }
                let steps = (t + n - j) % n;
                let between: Vec<[f64; 2]> = (1..steps).map(|s| ring[(j + s) % n]).collect();
                if now {
                    if leaving.insert(key(ring[j]), pieces.len()).is_some() {
                        return None;
                    }
                    pieces.push(Piece {
                        polygon: p,
                        to: key(ring[t]),
                        between,
                    });
                } else if !(0..steps)
                    .all(|s| along_boundary(ring[(j + s) % n], ring[(j + s + 1) % n], d))
                {
                    return None;
                }
            }
        }
    }
    // Walk the spliced rings.
    let mut piece_done = vec![false; pieces.len()];
    let mut chain_done = vec![false; cut.chains.len()];
    for first in 0..pieces.len() {
        if piece_done[first] {
            continue;
        }
        let mut ring = Vec::new();
        let mut current = first;
        loop {
            piece_done[current] = true;
            let piece = &pieces[current];
            ring.extend_from_slice(&piece.between);
            let &(c, forward) = ports.get(&piece.to)?;
            if std::mem::replace(&mut chain_done[c], true) {
                return None;
            }
            let chain = &cut.chains[c];
            parts.join(piece.polygon, n_inside + chain.polygon);
            let next = if forward {
                ring.extend_from_slice(&chain.outside);
                chain.end
            } else {
                ring.extend(chain.outside.iter().rev());
                chain.start
            };
            let &following = leaving.get(&key(next))?;
            if following == first {
                break;
            }
            if piece_done[following] {
                return None;
            }
            current = following;
        }
        rings.push((pieces[first].polygon, ring, None));
    }
    if chain_done.iter().any(|done| !done) {
        return None;
    }
    // An inside polygon whose shell is ∂D joins the large polygon around D.
    let corner = [d.x0, d.y0];
    for p in frames {
        let mut around = None;
        for q in 0..n_large {
            let mut inside_q = false;
            for r in cut.rings.iter().filter(|r| r.polygon == q) {
                match inside_ring(&r.points, corner)? {
                    true if r.ring == 0 => inside_q = true,
                    true => inside_q = false,
                    false if r.ring == 0 => break,
                    false => {}
                }
            }
            if inside_q {
                if around.is_some() {
                    return None;
                }
                around = Some(q);
            }
        }
        parts.join(p, n_inside + around?);
    }
    // The large operand's rings that D does not touch, as given (shells counter-clockwise).
    for r in cut.rings.iter().filter(|r| r.place == RingPlace::Outside) {
        let role = if r.ring == 0 { Role::Shell } else { Role::Hole };
        let mut points = r.points.clone();
        to_right_hand(&mut points, role == Role::Shell)?;
        rings.push((n_inside + r.polygon, points, Some(role)));
    }
    // One polygon per component: its one shell, then its holes.
    let mut shells: HashMap<usize, usize> = HashMap::new();
    let mut holes: HashMap<usize, Vec<usize>> = HashMap::new();
    let mut order = Vec::new();
    for (i, (node, points, role)) in rings.iter().enumerate() {
        let role = match role {
            Some(role) => *role,
            None => match area_sign(points) {
                Ordering::Greater => Role::Shell,
                Ordering::Less => Role::Hole,
                Ordering::Equal => return None,
            },
        };
        let root = parts.root(*node);
        match role {
            Role::Shell => {
                if shells.insert(root, i).is_some() {
                    return None;
                }
                order.push(root);
            }
            Role::Hole => holes.entry(root).or_default().push(i),
        }
    }
    if holes.keys().any(|root| !shells.contains_key(root)) {
        return None;
    }
    let mut out = MultiPolygon {
        coords: Vec::new(),
        ring_offsets: vec![0],
        polygon_offsets: vec![0],
    };
    for root in order {
        let members =
            std::iter::once(shells[&root]).chain(holes.get(&root).into_iter().flatten().copied());
        for i in members {
            out.coords.extend_from_slice(&rings[i].1);
            out.ring_offsets.push(out.coords.len() as i64);
        }
        out.polygon_offsets.push(out.ring_offsets.len() as i64 - 1);
    }
    Some(out)
}
