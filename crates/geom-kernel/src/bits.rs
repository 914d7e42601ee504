//! A set of indices as bits, for marks on many vertices of which few are set.

/// Indices `0..len` as one bit each, growing with `len`.
#[derive(Default, Clone)]
pub(crate) struct Bits {
    words: Vec<u64>,
}

impl Bits {
    /// Makes room for indices below `len` (new ones unset).
    pub(crate) fn grow(&mut self, len: usize) {
        let words = len.div_ceil(64);
        if words > self.words.len() {
            self.words.resize(words, 0);
        }
    }

    pub(crate) fn set(&mut self, i: usize) {
        self.words[i / 64] |= 1 << (i % 64);
    }

    /// The first set index in `from..to`, a word at a time: a long run of unset ones (a
    /// long arc with a node or two) costs a 64th of its length.
    pub(crate) fn next(&self, from: usize, to: usize) -> Option<usize> {
        if from >= to {
            return None;
        }
        let mut w = from / 64;
        // The first word without the bits below `from`.
        let mut word = self.words[w] & (u64::MAX << (from % 64));
        loop {
            if word != 0 {
                let i = w * 64 + word.trailing_zeros() as usize;
                return (i < to).then_some(i);
            }
            w += 1;
            if w * 64 >= to {
                return None;
            }
            word = self.words[w];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `next` finds what a scan of a plain list of flags finds, across word boundaries.
    #[test]
    fn next_finds_what_a_scan_finds() {
        let mut next_random = crate::test_rng::uniform(7);
        for case in 0..200 {
            let len = 1 + next_random(300) as usize;
            let mut bits = Bits::default();
            bits.grow(len);
            let mut flags = vec![false; len];
            for _ in 0..case % 7 {
                let i = next_random(len as i64) as usize;
                bits.set(i);
                flags[i] = true;
            }
            for _ in 0..50 {
                let from = next_random(len as i64 + 1) as usize;
                let to = from + next_random((len - from) as i64 + 1) as usize;
                let want = (from..to).find(|&i| flags[i]);
                assert_eq!(bits.next(from, to), want, "len {len}, {from}..{to}");
            }
        }
    }
}
