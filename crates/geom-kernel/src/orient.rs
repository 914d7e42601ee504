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
}
