//! Searching sorted runs from a known place.

/// The length of the prefix of `v` whose elements satisfy `pred` (which must hold on a
/// prefix), by exponential then binary search: `O(log k)` for a prefix of `k`.
pub(crate) fn gallop<T>(v: &[T], pred: impl Fn(&T) -> bool) -> usize {
    let mut step = 1;
    let mut end = 0;
    while end < v.len() && pred(&v[end]) {
        end = (end + step).min(v.len());
        step *= 2;
    }
    // The last index found to satisfy `pred` is `end - step / 2` (or none): the boundary
    // is in the last stride.
    let from = end.saturating_sub(step / 2);
    from + v[from..end].partition_point(&pred)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gallop_finds_the_end_of_a_prefix() {
        for n in 0..40usize {
            let v: Vec<usize> = (0..n).collect();
            for k in 0..=n {
                assert_eq!(gallop(&v, |&x| x < k), k, "n {n}, k {k}");
            }
        }
    }
}
