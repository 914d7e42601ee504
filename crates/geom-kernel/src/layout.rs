//! The flat layout: how polygons cross the boundary into the kernel and back.
//!
//! A multi-polygon is three flat arrays, the layout numpy hands over without a copy per
//! vertex: `coords` (every ring's vertices, ring after ring), `ring_offsets` (ring `r` is
//! `coords[ring_offsets[r]..ring_offsets[r + 1]]`) and `polygon_offsets` (polygon `p` is
//! rings `polygon_offsets[p]..polygon_offsets[p + 1]`, shell first). The invariant: no
//! input ring is read before its operand's offsets are checked ([`RingsView`]'s `rings`:
//! they start at 0, never decrease and end at the length they index), so a bad layout is
//! an input error, never a slice panic; a [`MultiPolygon`] the kernel writes holds it by
//! construction.

use crate::error::{ErrorKind, GeomError, Location, Result};

/// A borrowed multi-polygon in the flat layout; rings may be open or closed.
#[derive(Debug, Clone, Copy)]
pub struct RingsView<'a> {
    pub coords: &'a [[f64; 2]],
    pub ring_offsets: &'a [i64],
    pub polygon_offsets: &'a [i64],
}

impl<'a> RingsView<'a> {
    /// An operand with no polygons.
    pub const EMPTY: RingsView<'static> = RingsView {
        coords: &[],
        ring_offsets: &[0],
        polygon_offsets: &[0],
    };

    /// Checks the offsets and yields `(polygon, ring, vertices)` for every ring.
    pub(crate) fn rings(
        &self,
        operand: usize,
    ) -> Result<impl Iterator<Item = (usize, usize, &'a [[f64; 2]])> + '_> {
        let here = Location::operand(operand);
        check_offsets(
            self.ring_offsets,
            self.coords.len(),
            "ring_offsets",
            "coordinates",
            here,
        )?;
        let rings = self.ring_offsets.len().saturating_sub(1);
        check_offsets(
            self.polygon_offsets,
            rings,
            "polygon_offsets",
            "rings",
            here,
        )?;
        Ok(self
            .polygon_offsets
            .windows(2)
            .enumerate()
            .flat_map(move |(p, w)| {
                (w[0] as usize..w[1] as usize)
                    .enumerate()
                    .map(move |(k, r)| {
                        let (s, e) = (
                            self.ring_offsets[r] as usize,
                            self.ring_offsets[r + 1] as usize,
                        );
                        (p, k, &self.coords[s..e])
                    })
            }))
    }
}

pub(crate) fn check_offsets(
    offsets: &[i64],
    len: usize,
    what: &str,
    of: &str,
    here: Location,
) -> Result<()> {
    let bad = |msg: String| Err(GeomError::invalid(ErrorKind::Layout, here, msg));
    match (offsets.first(), offsets.last()) {
        (Some(0), Some(&last)) if last as usize == len && last >= 0 => {}
        _ => {
            return bad(format!(
                "{what} must start at 0 and end at the number of {of} ({len}), got {offsets:?}"
            ))
        }
    }
    if let Some(i) = offsets.windows(2).position(|w| w[1] < w[0]) {
        return bad(format!("{what} must not decrease (entry {})", i + 1));
    }
    Ok(())
}

/// An owned multi-polygon result in the flat layout: open rings, shells counter-clockwise
/// then their holes clockwise.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MultiPolygon {
    pub coords: Vec<[f64; 2]>,
    pub ring_offsets: Vec<i64>,
    pub polygon_offsets: Vec<i64>,
}

impl MultiPolygon {
    /// Number of polygons.
    pub fn len(&self) -> usize {
        self.polygon_offsets.len().saturating_sub(1)
    }

    /// True when there are no polygons.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Polygon `p` as a list of rings (shell first), each a slice of open-ring vertices.
    pub fn polygon(&self, p: usize) -> Vec<&[[f64; 2]]> {
        let (r0, r1) = (
            self.polygon_offsets[p] as usize,
            self.polygon_offsets[p + 1] as usize,
        );
        (r0..r1)
            .map(|r| {
                let (s, e) = (
                    self.ring_offsets[r] as usize,
                    self.ring_offsets[r + 1] as usize,
                );
                &self.coords[s..e]
            })
            .collect()
    }

    /// The signed area: shells count positive, holes negative.
    pub fn area(&self) -> f64 {
        self.ring_offsets
            .windows(2)
            .map(|w| {
                let ring = &self.coords[w[0] as usize..w[1] as usize];
                let n = ring.len();
                let (ox, oy) = (ring[0][0], ring[0][1]);
                (1..n.saturating_sub(1))
                    .map(|i| {
                        let (a, b) = (ring[i], ring[i + 1]);
                        (a[0] - ox) * (b[1] - oy) - (a[1] - oy) * (b[0] - ox)
                    })
                    .sum::<f64>()
                    / 2.0
            })
            .sum()
    }
}
