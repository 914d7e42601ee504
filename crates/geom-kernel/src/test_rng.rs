//! A seeded generator for the unit tests: Knuth's MMIX linear congruential step, whose
//! high bits are good enough to scatter test geometry, and one line to seed.

/// `next(m)`: a number in `0..m` from the high 31 bits of the next state.
pub(crate) fn uniform(seed: u64) -> impl FnMut(i64) -> i64 {
    let mut next = raw(seed);
    move |m: i64| ((next() >> 33) as i64).rem_euclid(m)
}

/// The raw next state (for tests that need all 64 bits).
pub(crate) fn raw(seed: u64) -> impl FnMut() -> u64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        state
    }
}
