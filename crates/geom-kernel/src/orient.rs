//! Step 1, orientation fixing: rings of polygon structure are brought to one convention,
//! shells counter-clockwise and holes clockwise (RFC 7946's right-hand rule).
//!
//! After fixing, a point's winding number is (shells around it) − (holes around it), and
//! "winding > 0" is exactly "inside some polygon's exterior ring and outside that
//! polygon's holes" for simple rings — holes of one polygon that overlap each other, or
//! poke out of their shell, count as exterior, and overlapping parts union. A ring that
//! crosses or touches itself has no orientation; its own non-zero region is computed
//! first (see [`crate::overlay`]) and used in its place. Under an explicit fill rule the
//! rings are taken as given and the rule decides what is inside.

use crate::grid::Point;
use crate::predicates::doubled_area;
use ethnum::I256;
use std::collections::HashSet;
use std::hash::{BuildHasherDefault, Hasher};

/// Whether a ring is its polygon's exterior (the first ring) or a hole.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    Shell,
    Hole,
}

/// Reverses `ring` in place if its orientation disagrees with its role.
pub(crate) fn fix_orientation(ring: &mut [Point], role: Role) {
    let area = doubled_area(ring);
    let wrong = match role {
        Role::Shell => area < I256::ZERO,
        Role::Hole => area > I256::ZERO,
    };
    if wrong {
        ring.reverse();
    }
}

/// Whether a ring visits one vertex twice (its consecutive duplicates removed): such a
/// ring touches itself and has no single orientation. One pass with a hash set: this runs
/// on every input ring, so it must cost far less than a sort.
pub(crate) fn has_repeated_vertex(ring: &[Point]) -> bool {
    let mut seen: HashSet<Point, BuildHasherDefault<PointHasher>> =
        HashSet::with_capacity_and_hasher(ring.len(), BuildHasherDefault::default());
    ring.iter().any(|&p| !seen.insert(p))
}

/// A multiply-rotate hasher for grid points (the FxHash scheme of rustc): fast, and good
/// enough for keys that are not chosen by an adversary to collide.
#[derive(Default)]
pub(crate) struct PointHasher(u64);

impl Hasher for PointHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(i64, i64)]) -> Vec<Point> {
        v.iter().map(|&(x, y)| Point { x, y }).collect()
    }

    #[test]
    fn shells_become_counter_clockwise_and_holes_clockwise() {
        let cw = pts(&[(0, 0), (0, 1), (1, 1), (1, 0)]);
        let mut shell = cw.clone();
        fix_orientation(&mut shell, Role::Shell);
        assert!(doubled_area(&shell) > I256::ZERO);
        let mut hole = cw.clone();
        fix_orientation(&mut hole, Role::Hole);
        assert_eq!(hole, cw);
    }

    #[test]
    fn repeated_vertices_are_found() {
        assert!(has_repeated_vertex(&pts(&[
            (0, 0),
            (2, 2),
            (4, 0),
            (4, 4),
            (2, 2),
            (0, 4)
        ])));
        assert!(!has_repeated_vertex(&pts(&[(0, 0), (4, 0), (4, 4)])));
    }
}
