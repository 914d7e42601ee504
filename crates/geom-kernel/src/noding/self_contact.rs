//! Self-contact of watched rings whose edges were merged with other rings' copies
//! ([`super::shared`]): which ring edges each chain of the first pass runs along, so a
//! contact of a merged segment with a chain of one of its copies' rings (or of two merged
//! segments with copies in one ring) is reported as that ring meeting itself, exactly
//! where comparing the unmerged copy would have reported it.
//!
//! Without merging, a watched ring's edges meet in the sweep's comparisons as edges of
//! its *unmerged chains* (its maximal monotone runs, [`super::build`]): two edges of one
//! chain are never compared, and two of different chains report the ring when one
//! passes through the open cell of a vertex of the other off their common ends, when
//! they must be cut, or when they have a common vertex that is not the junction of two
//! consecutive chains where the ring turns ([`super::build::is_junction`]). With merging,
//! a tracked ring's chains are cut at its copies, and each chain and each merged segment
//! carries, per tracked ring it runs along, an [`Owner`]: the ring's tag and the number
//! of the unmerged chain its edges lie in. The same three tests on the same pair of
//! ring edges, read through the owners, give the same verdict; every pair of ring edges
//! that reports is still compared (the sweep settles no pair sharing a tracked ring, and
//! the hubs keep a pair of every tracked ring visiting them twice).

use super::build::{is_junction, Chain};
use crate::grid::Point;

/// A chain's place in one tracked ring: the ring's tag and, among the ring's unmerged
/// chains (`count` of them, their ends from `first` on in [`TrackedRings`]), the one
/// holding the chain's edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Owner {
    pub tag: u32,
    pub first: u32,
    pub count: u32,
    pub pos: u32,
}

/// The owners of the first pass's chains, by chain; empty when no tracked ring has a
/// merged copy (then every chain reads its ring from its tag alone).
#[derive(Debug, Default)]
pub(super) struct TrackedRings {
    /// Chain `c`'s owners are `owners[owner_from[c]..owner_from[c + 1]]`: one for a chain
    /// of a tracked ring with copies, one per tracked copy (by tag) for a merged segment.
    pub owner_from: Vec<u32>,
    pub owners: Vec<Owner>,
    /// The two ends of every unmerged chain of the tracked rings with copies.
    pub ends: Vec<[Point; 2]>,
}

/// No tracked ring with merged copies.
pub(super) static NO_TRACKED_RINGS: TrackedRings = TrackedRings {
    owner_from: Vec::new(),
    owners: Vec::new(),
    ends: Vec::new(),
};

impl TrackedRings {
    /// Whether no chain has owners (no tracked ring has merged copies).
    #[inline]
    pub(super) fn is_empty(&self) -> bool {
        self.owner_from.is_empty()
    }

    /// Chain `c`'s owners (none for a chain of a ring without tracked copies).
    #[inline]
    pub(super) fn owners(&self, c: usize) -> &[Owner] {
        match self.owner_from.get(c..c + 2) {
            Some(&[from, to]) => &self.owners[from as usize..to as usize],
            _ => &[],
        }
    }

    /// Whether the edges of `a` and `b` (owners in one ring) meeting at `v` meet there by
    /// construction: edges of one unmerged chain (which meet only as neighbours), or the
    /// junction of two consecutive unmerged chains where the ring turns, as
    /// [`is_junction`] reads it.
    #[inline]
    fn by_construction(&self, a: Owner, b: Owner, v: Point) -> bool {
        if a.pos == b.pos {
            return true;
        }
        let gap = a.pos.abs_diff(b.pos);
        let ends = |o: Owner| self.ends[(o.first + o.pos) as usize];
        (gap == 1 || gap + 1 == a.count) && ends(a).contains(&v) && ends(b).contains(&v)
    }

    /// Whether two chains of one watched ring (`c`, `d`: `cc`, `dc`) meet at their common
    /// vertex `v` by construction: [`is_junction`], read through the owners for a ring
    /// with tracked copies (whose chains are cut at them).
    #[inline]
    pub(super) fn junction(
        &self,
        (c, cc): (usize, &Chain),
        (d, dc): (usize, &Chain),
        v: Point,
        pts: &[Point],
    ) -> bool {
        match (self.owners(c), self.owners(d)) {
            ([a], [b]) => self.by_construction(*a, *b, v),
            _ => is_junction(cc, dc, v, pts),
        }
    }

    /// Calls `f(a, b)` for every tracked ring both chains run along (`a` and `b` their
    /// owners there); chains of one ring are not asked (their tag says it).
    #[inline]
    fn each_shared(&self, c: usize, d: usize, mut f: impl FnMut(Owner, Owner)) {
        let (oc, od) = (self.owners(c), self.owners(d));
        let (mut i, mut j) = (0, 0);
        while i < oc.len() && j < od.len() {
            match oc[i].tag.cmp(&od[j].tag) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => {
                    f(oc[i], od[j]);
                    (i, j) = (i + 1, j + 1);
                }
            }
        }
    }

    /// Whether chains `c` and `d` of different tags run along one tracked ring (one of
    /// them a merged segment).
    #[inline]
    pub(super) fn share_a_ring(&self, c: usize, d: usize) -> bool {
        let mut any = false;
        self.each_shared(c, d, |_, _| any = true);
        any
    }

    /// Reports in `nonsimple` the tracked rings that chains `c` and `d` (of different
    /// tags) both run along and whose edges there meet other than by construction: at
    /// their common vertex `at`, or (`at` `None`) by a cut or a snap off their common
    /// ends.
    #[inline]
    pub(super) fn report(&self, c: usize, d: usize, at: Option<Point>, nonsimple: &mut Vec<u32>) {
        self.each_shared(c, d, |a, b| {
            let met = match at {
                Some(v) => !self.by_construction(a, b, v),
                None => a.pos != b.pos,
            };
            if met {
                nonsimple.push(a.tag);
            }
        });
    }

    /// Whether chains `c` and `d` (`cc` and `dc`), both ending at a hub `at` with their
    /// edges there, are two visits of one watched ring to it: of one tag and not a
    /// junction, or sharing a tracked ring whose edges there are not neighbours by
    /// construction.
    pub(super) fn revisit(
        &self,
        (c, cc): (usize, &Chain),
        (d, dc): (usize, &Chain),
        at: Point,
        pts: &[Point],
    ) -> bool {
        if cc.tag == dc.tag {
            return cc.watch && !self.junction((c, cc), (d, dc), at, pts);
        }
        let mut met = false;
        self.each_shared(c, d, |a, b| met |= !self.by_construction(a, b, at));
        met
    }
}
