//! Step 3, collinear overlap: edges lying on one line.
//!
//! Two collinear segments are reduced to 1-D parameter intervals on their common line
//! (the dominant axis coordinate, which grows from `a` to `b` for both, since both are
//! stored in sweep order) and resolved with interval-list booleans: the shared part
//! `S ∩ T` becomes one piece of the arrangement, the remainders `S \ T` and `T \ S` stay
//! ordinary fragments. The pieces are cut at the ends of the shared interval; once both
//! are cut, the shared piece is the same segment twice and the noder
//! ([`crate::noding`]) keeps it once with both operands' windings — *shared, same direction* when the two windings
//! have the same sign, *shared, opposite direction* when they differ.

use crate::arrangement::Segment;
use crate::grid::Point;
use crate::intervals::IntervalList;

/// Where two collinear segments must be cut so that their common part is a whole piece
/// of each: up to two points inside `s`, up to two inside `t`.
pub(crate) fn collinear_cuts(s: &Segment, t: &Segment) -> ([Option<Point>; 2], [Option<Point>; 2]) {
    // Parameter along the common line: x, or y for a vertical line.
    let param = |p: Point| if s.a.x != s.b.x { p.x } else { p.y };
    let shared =
        IntervalList::span_intersection((param(s.a), param(s.b)), (param(t.a), param(t.b)));
    let Some((lo, hi)) = shared else {
        return ([None; 2], [None; 2]);
    };
    let point_at = |v: i64| [s.a, s.b, t.a, t.b].into_iter().find(|&p| param(p) == v);
    let cuts = |seg: &Segment| {
        let inside = |v: i64| v > param(seg.a) && v < param(seg.b);
        [lo, hi].map(|v| if inside(v) { point_at(v) } else { None })
    };
    (cuts(s), cuts(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(ax: i64, ay: i64, bx: i64, by: i64, op: usize) -> Segment {
        Segment::directed(Point { x: ax, y: ay }, Point { x: bx, y: by }, op, 0)
    }

    #[test]
    fn partial_overlap_cuts_both() {
        let s = seg(0, 0, 4, 0, 0);
        let t = seg(6, 0, 2, 0, 1);
        let (cs, ct) = collinear_cuts(&s, &t);
        assert_eq!(cs, [Some(Point { x: 2, y: 0 }), None]);
        assert_eq!(ct, [None, Some(Point { x: 4, y: 0 })]);
    }

    #[test]
    fn containment_cuts_the_outer_twice() {
        let s = seg(0, 0, 0, 9, 0);
        let t = seg(0, 3, 0, 5, 1);
        let (cs, ct) = collinear_cuts(&s, &t);
        assert_eq!(cs, [Some(Point { x: 0, y: 3 }), Some(Point { x: 0, y: 5 })]);
        assert_eq!(ct, [None, None]);
    }

    #[test]
    fn touching_collinear_segments_are_not_cut() {
        let (cs, ct) = collinear_cuts(&seg(0, 0, 2, 2, 0), &seg(2, 2, 5, 5, 1));
        assert_eq!((cs, ct), ([None; 2], [None; 2]));
    }
}
