//! Sorting keys spread over a range: one counting pass into buckets by their leading
//! part, then a small sort inside each bucket.
//!
//! The kernel sorts tens of thousands of keys per call (pieces by first point, chains by
//! `x0`), and points of real inputs are spread over their box. A comparison sort moves
//! every key at each of `log n` levels; bucketing by the leading coordinate moves each
//! twice and leaves buckets of a few keys. Keys that share their leading part land in
//! one bucket, so a distribution piled on a few values (every vertex of a checkerboard
//! on a few hundred columns) only makes the buckets' own sorts larger: never worse than
//! sorting them all at once.

/// `v` as an unsigned integer in the same order: the sign bit flipped, so that two's
/// complement sorts as unsigned (a key's leading coordinate for [`sort_spread`]).
///
/// ```text
/// assert!(biased(-1) < biased(0) && biased(i64::MIN) == 0 && biased(i64::MAX) == u64::MAX);
/// ```
pub(crate) fn biased(v: i64) -> u64 {
    v as u64 ^ (1 << 63)
}

/// Below this many keys a plain sort is as fast.
const MIN_LEN: usize = 512;

/// Sorts `keys` (unstably: keys equal under `Ord` come in any order), given `lead`, a
/// map to `u64` that is monotone in their order (`a <= b` implies `lead(a) <= lead(b)`):
/// the keys' leading coordinate, biased to unsigned.
///
/// For example (crate-private, so run as the unit test below rather than as a doctest):
///
/// ```text
/// let mut v = vec![(5u64, 1u32), (3, 0), (5, 0)];
/// sort_spread(&mut v, |k| k.0);
/// assert_eq!(v, [(3, 0), (5, 0), (5, 1)]);
/// ```
pub(crate) fn sort_spread<T: Copy + Ord>(keys: &mut Vec<T>, lead: impl Fn(&T) -> u64) {
    if keys.len() < MIN_LEN {
        keys.sort_unstable();
        return;
    }
    let (lo, hi) = keys.iter().fold((u64::MAX, 0), |(lo, hi), k| {
        let v = lead(k);
        (lo.min(v), hi.max(v))
    });
    // About two keys a bucket: the bucket of `v` is `(v - lo) >> shift`.
    let buckets = (keys.len() / 2).next_power_of_two() as u64;
    let span = hi - lo;
    let bits = 64 - span.leading_zeros();
    let shift = bits.saturating_sub(buckets.trailing_zeros());
    let count = ((span >> shift) + 1) as usize;
    let bucket = |k: &T| ((lead(k) - lo) >> shift) as usize;
    let mut start = vec![0u32; count + 1];
    for k in keys.iter() {
        start[bucket(k) + 1] += 1;
    }
    for b in 0..count {
        start[b + 1] += start[b];
    }
    let mut next = start.clone();
    let mut out = keys.clone();
    for &k in keys.iter() {
        let at = &mut next[bucket(&k)];
        out[*at as usize] = k;
        *at += 1;
    }
    for b in 0..count {
        let run = &mut out[start[b] as usize..start[b + 1] as usize];
        if run.len() > 1 {
            run.sort_unstable();
        }
    }
    *keys = out;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn biased_keeps_the_order() {
        let v = [i64::MIN, -5, -1, 0, 1, 7, i64::MAX];
        assert!(v.windows(2).all(|w| biased(w[0]) < biased(w[1])));
        assert_eq!((biased(i64::MIN), biased(i64::MAX)), (0, u64::MAX));
    }

    /// Against a plain sort: spread keys, keys piled on a few leading values, keys all
    /// on one, the full range of `u64`.
    #[test]
    fn sorts_as_a_plain_sort_does() {
        let mut next = crate::test_rng::raw(11);
        for case in 0..60u64 {
            let n = [0, 1, 700, 5_000, 20_000][case as usize % 5];
            let keys: Vec<(u64, u32)> = (0..n)
                .map(|i| {
                    let r = next();
                    let lead = match case % 4 {
                        0 => r,
                        1 => r % 300,
                        2 => 42,
                        _ => (r >> 40) << 40,
                    };
                    (lead, i as u32)
                })
                .collect();
            let mut expect = keys.clone();
            expect.sort_unstable();
            let mut got = keys;
            sort_spread(&mut got, |k| k.0);
            assert_eq!(got, expect, "case {case}");
        }
    }
}
