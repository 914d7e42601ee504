//! Pair predicates of step 2: where two segments must be cut so that they meet only at
//! common endpoints, and a plain sweep applying that to every pair of a segment list.
//!
//! On the grid a crossing's parameter `alpha = num / den` is exact, but the point it
//! names must be rounded to the grid, to the nearest grid point whose coordinates are
//! `f64`s ([`crate::grid::gap_above`]), which moves it by up to half a unit (half the
//! gap between neighbouring doubles, beyond `2^53` units). The rounded fragments can
//! then cross other edges, or pass through other vertices, where the exact ones did not;
//! so the split is repeated on the new fragments until the arrangement is *noded*: any
//! two segments meet only at common endpoints or coincide. Those are the consistency
//! conditions of snap rounding (Hobby, "Practical segment intersection with finite
//! precision output", 1999): every segment through a rounded crossing's cell (a hot
//! pixel: the points that round to it) is cut at that point too, no vertex lies inside a
//! segment, and no two segments cross.
//!
//! This module decides for one pair ([`pair_cuts`]); [`crate::noding`] finds the pairs
//! and the hot pixels and repeats the passes.

use crate::arrangement::Segment;
use crate::collinear::collinear_cuts;
use crate::grid::Point;
use crate::predicates::{crossing_point, orient};
use std::cmp::Ordering::{self, Equal};

/// Up to two cut points for each of two segments.
pub(crate) type Cuts = ([Option<Point>; 2], [Option<Point>; 2]);

/// Whether two segments share exactly one end and are not collinear: then they meet
/// there and nowhere else, which cuts neither (and makes no node: the point is an end
/// of both).
pub(crate) fn meet_only_at_a_shared_end((a, b): (Point, Point), (c, d): (Point, Point)) -> bool {
    let other = if c == a || c == b {
        d
    } else if d == a || d == b {
        c
    } else {
        return false;
    };
    orient(a, b, other) != Equal
}

/// Where `s` and `t` must be cut so that they meet only at common endpoints; `None` when
/// they already do.
pub(crate) fn pair_cuts(s: &Segment, t: &Segment) -> Option<Cuts> {
    pair_cuts_oriented(s, t, orient(s.a, s.b, t.a), orient(s.a, s.b, t.b))
}

/// [`pair_cuts`] given the orientations of `t`'s ends on `s`'s line (`o1` of `t.a`,
/// `o2` of `t.b`), for a caller that has them.
#[inline]
pub(crate) fn pair_cuts_oriented(
    s: &Segment,
    t: &Segment,
    o1: Ordering,
    o2: Ordering,
) -> Option<Cuts> {
    if (s.a, s.b) == (t.a, t.b) {
        // Coincident: already a whole piece of each (shared edges of neighbours).
        return None;
    }
    // `t` strictly on one side of `s`'s line: they do not meet. Most pairs whose boxes
    // meet (a spike of a star over the edges of holes it passes).
    if o1 == o2 && o1 != Equal {
        return None;
    }
    // One end shared and the other off the line (neighbours in a ring, fragments of one
    // pass meeting at a cut): they meet there only ([`meet_only_at_a_shared_end`], from
    // the orientations at hand).
    if (t.a == s.a || t.a == s.b) && o2 != Equal || (t.b == s.a || t.b == s.b) && o1 != Equal {
        return None;
    }
    if o1 == Equal && o2 == Equal {
        let cuts = collinear_cuts(s, t);
        return (cuts != ([None; 2], [None; 2])).then_some(cuts);
    }
    // From here `t`'s ends are on different sides of `s`'s line, or one on it.
    let o3 = orient(t.a, t.b, s.a);
    let o4 = orient(t.a, t.b, s.b);
    if o3 == o4 {
        return None;
    }
    let on = |p: Point, seg: &Segment| (p != seg.a && p != seg.b).then_some(p);
    let cuts = if o1 != Equal && o2 != Equal && o3 != Equal && o4 != Equal {
        // A proper crossing: the rounded crossing point cuts both.
        let x = crossing_point(s.a, s.b, t.a, t.b);
        ([on(x, s), None], [on(x, t), None])
    } else {
        // An endpoint of one lies on the other (the lines meet there, and the other
        // segment reaches it because its ends are not strictly on one side).
        let in_s = [(o1, t.a), (o2, t.b)].map(|(o, p)| if o == Equal { on(p, s) } else { None });
        let in_t = [(o3, s.a), (o4, s.b)].map(|(o, p)| if o == Equal { on(p, t) } else { None });
        (in_s, in_t)
    };
    (cuts != ([None; 2], [None; 2])).then_some(cuts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(ax: i64, ay: i64, bx: i64, by: i64) -> Segment {
        Segment::directed(Point { x: ax, y: ay }, Point { x: bx, y: by }, 0, 0)
    }

    #[test]
    fn a_proper_crossing_cuts_both_at_the_rounded_point() {
        let (cs, ct) = pair_cuts(&seg(0, 0, 4, 3), &seg(0, 3, 4, 0)).unwrap();
        // The exact crossing is (2, 1.5); halves round away from zero.
        assert_eq!(cs, [Some(Point { x: 2, y: 2 }), None]);
        assert_eq!(ct, cs);
    }

    #[test]
    fn an_endpoint_inside_the_other_cuts_only_the_other() {
        let (cs, ct) = pair_cuts(&seg(0, 0, 4, 0), &seg(2, 0, 2, 5)).unwrap();
        assert_eq!((cs, ct), ([Some(Point { x: 2, y: 0 }), None], [None, None]));
    }

    #[test]
    fn common_endpoints_and_coincident_segments_need_no_cut() {
        assert!(pair_cuts(&seg(0, 0, 4, 0), &seg(4, 0, 6, 5)).is_none());
        assert!(pair_cuts(&seg(0, 0, 4, 0), &seg(4, 0, 0, 0)).is_none());
        assert!(pair_cuts(&seg(0, 0, 1, 1), &seg(3, 3, 5, 5)).is_none());
    }
}
