//! Interval-list booleans on a line: the 1-D algebra of the collinear-overlap step.
//!
//! An [`IntervalList`] is a sorted list of disjoint, non-touching, non-empty half-open
//! intervals `[start, end)`. Negation is taken within bounds, intersection is a merge of
//! two sorted lists, and the other operations follow from them:
//! `A \ B = A ∩ ¬B` and `A ∪ B = ¬(¬A ∩ ¬B)` (negations within the joint bounds).

/// Sorted, disjoint, non-touching half-open intervals over an ordered type.
///
/// # Examples
/// ```
/// use geom_kernel::IntervalList;
/// let a = IntervalList::new([(0, 4), (6, 9)]);
/// let b = IntervalList::new([(3, 7)]);
/// assert_eq!(a.intersection(&b).spans(), &[(3, 4), (6, 7)]);
/// assert_eq!(a.union(&b).spans(), &[(0, 9)]);
/// assert_eq!(a.difference(&b).spans(), &[(0, 3), (7, 9)]);
/// assert_eq!(a.negation((-1, 10)).spans(), &[(-1, 0), (4, 6), (9, 10)]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct IntervalList<T> {
    spans: Vec<(T, T)>,
}

impl<T: Copy + PartialOrd> IntervalList<T> {
    /// The list covering the union of `spans` (any order, may overlap; empty ones ignored).
    pub fn new(spans: impl IntoIterator<Item = (T, T)>) -> Self {
        let mut v: Vec<(T, T)> = spans.into_iter().filter(|(s, e)| s < e).collect();
        v.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
        let mut out: Vec<(T, T)> = Vec::with_capacity(v.len());
        for (s, e) in v {
            match out.last_mut() {
                // Overlapping or touching: [s0, e0) and [s, e) with s <= e0 join.
                Some(last) if s <= last.1 => {
                    if e > last.1 {
                        last.1 = e;
                    }
                }
                _ => out.push((s, e)),
            }
        }
        IntervalList { spans: out }
    }

    /// The intersection of two single spans, without building lists: what
    /// [`IntervalList::intersection`] gives for `new([a])` and `new([b])`, as the one span
    /// it can hold. The collinear-overlap step calls this for every pair of collinear
    /// edges, so it must not allocate.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::IntervalList;
    /// assert_eq!(IntervalList::span_intersection((0, 4), (2, 9)), Some((2, 4)));
    /// assert_eq!(IntervalList::span_intersection((0, 2), (2, 9)), None);
    /// ```
    pub fn span_intersection(a: (T, T), b: (T, T)) -> Option<(T, T)> {
        let lo = if a.0 < b.0 { b.0 } else { a.0 };
        let hi = if a.1 < b.1 { a.1 } else { b.1 };
        (lo < hi).then_some((lo, hi))
    }

    /// The intervals, sorted and disjoint.
    pub fn spans(&self) -> &[(T, T)] {
        &self.spans
    }

    /// True when the list covers nothing.
    pub fn is_empty(&self) -> bool {
        self.spans.is_empty()
    }

    /// The complement of the list within `bounds = (lo, hi)`.
    pub fn negation(&self, bounds: (T, T)) -> Self {
        let (lo, hi) = bounds;
        let mut out = Vec::with_capacity(self.spans.len() + 1);
        let mut cursor = lo;
        for &(s, e) in &self.spans {
            if e <= cursor {
                continue;
            }
            if s >= hi {
                break;
            }
            if s > cursor {
                out.push((cursor, s));
            }
            cursor = e;
        }
        if cursor < hi {
            out.push((cursor, hi));
        }
        IntervalList { spans: out }
    }

    /// The part covered by both lists: a linear merge of the two sorted lists.
    pub fn intersection(&self, other: &Self) -> Self {
        let (a, b) = (&self.spans, &other.spans);
        let (mut i, mut j) = (0, 0);
        let mut out = Vec::new();
        while i < a.len() && j < b.len() {
            let s = if a[i].0 > b[j].0 { a[i].0 } else { b[j].0 };
            let e = if a[i].1 < b[j].1 { a[i].1 } else { b[j].1 };
            if s < e {
                out.push((s, e));
            }
            if a[i].1 < b[j].1 {
                i += 1;
            } else {
                j += 1;
            }
        }
        IntervalList { spans: out }
    }

    /// The bounds of both lists together, or `None` when both are empty.
    fn joint_bounds(&self, other: &Self) -> Option<(T, T)> {
        let firsts = self.spans.first().into_iter().chain(other.spans.first());
        let lasts = self.spans.last().into_iter().chain(other.spans.last());
        let lo = firsts
            .map(|s| s.0)
            .reduce(|x, y| if y < x { y } else { x })?;
        let hi = lasts
            .map(|s| s.1)
            .reduce(|x, y| if y > x { y } else { x })?;
        Some((lo, hi))
    }

    /// The part covered by either list: `¬(¬A ∩ ¬B)` within the joint bounds.
    pub fn union(&self, other: &Self) -> Self {
        match self.joint_bounds(other) {
            None => IntervalList { spans: Vec::new() },
            Some(bounds) => self
                .negation(bounds)
                .intersection(&other.negation(bounds))
                .negation(bounds),
        }
    }

    /// The part covered by `self` and not by `other`: `A ∩ ¬B`.
    pub fn difference(&self, other: &Self) -> Self {
        match self.joint_bounds(other) {
            None => IntervalList { spans: Vec::new() },
            Some(bounds) => self.intersection(&other.negation(bounds)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn list(spans: &[(i64, i64)]) -> IntervalList<i64> {
        IntervalList::new(spans.iter().copied())
    }

    #[test]
    fn construction_merges_overlapping_and_touching() {
        assert_eq!(
            list(&[(5, 7), (0, 2), (2, 3), (1, 2), (4, 4)]).spans(),
            &[(0, 3), (5, 7)]
        );
        assert!(list(&[(3, 3), (4, 1)]).is_empty());
    }

    #[test]
    fn negation_within_bounds() {
        let a = list(&[(0, 2), (4, 6)]);
        assert_eq!(a.negation((0, 6)).spans(), &[(2, 4)]);
        assert_eq!(a.negation((1, 5)).spans(), &[(2, 4)]);
        assert_eq!(a.negation((-3, 9)).spans(), &[(-3, 0), (2, 4), (6, 9)]);
        assert_eq!(list(&[]).negation((1, 2)).spans(), &[(1, 2)]);
        assert!(list(&[(0, 10)]).negation((2, 3)).is_empty());
    }

    #[test]
    fn intersection_of_touching_is_empty() {
        assert!(list(&[(0, 2)]).intersection(&list(&[(2, 4)])).is_empty());
        assert_eq!(
            list(&[(0, 10)])
                .intersection(&list(&[(2, 3), (5, 6)]))
                .spans(),
            &[(2, 3), (5, 6)]
        );
    }

    #[test]
    fn union_and_difference() {
        let a = list(&[(0, 2), (8, 9)]);
        let b = list(&[(2, 4), (5, 6)]);
        assert_eq!(a.union(&b).spans(), &[(0, 4), (5, 6), (8, 9)]);
        assert_eq!(a.difference(&b).spans(), a.spans());
        assert_eq!(
            list(&[(0, 10)]).difference(&list(&[(2, 3)])).spans(),
            &[(0, 2), (3, 10)]
        );
        assert!(list(&[(2, 3)]).difference(&list(&[(0, 10)])).is_empty());
        assert!(list(&[]).union(&list(&[])).is_empty());
        assert_eq!(list(&[]).union(&b).spans(), b.spans());
    }

    #[test]
    fn span_intersection_agrees_with_the_list_intersection() {
        for a0 in -3..4 {
            for a1 in -3..4 {
                for b0 in -3..4 {
                    for b1 in -3..4 {
                        let lists = IntervalList::new([(a0, a1)])
                            .intersection(&IntervalList::new([(b0, b1)]));
                        let direct = IntervalList::span_intersection((a0, a1), (b0, b1));
                        assert_eq!(
                            lists.spans().first().copied(),
                            direct,
                            "{a0} {a1} {b0} {b1}"
                        );
                    }
                }
            }
        }
    }
}
