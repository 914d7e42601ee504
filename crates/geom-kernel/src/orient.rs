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
use crate::predicates::{doubled_area, orient};
use ethnum::I256;
use std::cmp::Ordering;

/// The orientation of a ring (`None`: zero area). For a simple ring it is the turn at
/// the ring's smallest vertex in sweep order, which is convex: one comparison pass and
/// one orientation test instead of the exact area's multiplications. Where that turn is
/// straight (a spike or collinear neighbours there) the exact signed area decides; a
/// ring that is not simple is replaced by its own region before it matters.
fn is_counter_clockwise(ring: &[Point]) -> Option<bool> {
    let n = ring.len();
    let m = (0..n).min_by_key(|&i| ring[i])?;
    let (prev, next) = (ring[(m + n - 1) % n], ring[(m + 1) % n]);
    match orient(prev, ring[m], next) {
        Ordering::Greater => Some(true),
        Ordering::Less => Some(false),
        Ordering::Equal => match doubled_area(ring).cmp(&I256::ZERO) {
            Ordering::Greater => Some(true),
            Ordering::Less => Some(false),
            Ordering::Equal => None,
        },
    }
}

/// Whether a ring is its polygon's exterior (the first ring) or a hole.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    Shell,
    Hole,
}

/// Reverses `ring` in place if its orientation disagrees with its role.
pub(crate) fn fix_orientation(ring: &mut [Point], role: Role) {
    let counter_clockwise = is_counter_clockwise(ring);
    let wrong = match role {
        Role::Shell => counter_clockwise == Some(false),
        Role::Hole => counter_clockwise == Some(true),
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
