//! Curves as they cross the boundary: flat buffers (a kind per curve, control points
//! with offsets, a row of numbers per arc), checked before any curve is read.

use super::{Curve, EllipseArc};
use crate::error::{ErrorKind, GeomError, Location, Result};

/// A curve of kind `KIND_BEZIER`: its points are its control points.
pub const KIND_BEZIER: u8 = 0;
/// A curve of kind `KIND_ARC`: its points are its start and end, its row in `arcs` the
/// rest ([`CurveBuffers::arcs`]).
pub const KIND_ARC: u8 = 1;

/// Every curve of some paths in flat buffers: curve `k` is of kind `kinds[k]`, its
/// points `points[point_offsets[k]..point_offsets[k + 1]]`; the `j`-th arc's row of
/// `arcs` is `[cx, cy, rx, ry, rotation, start_angle, sweep]` (see [`EllipseArc`]).
///
/// # Examples
/// ```
/// use geom_kernel::flatten::{Curve, CurveBuffers, KIND_ARC, KIND_BEZIER};
/// let points = [[0.0, 0.0], [2.0, 0.0], [2.0, 0.0], [0.0, 0.0]];
/// let arcs = [[1.0, 0.0, 1.0, 1.0, 0.0, 0.0, std::f64::consts::PI]];
/// let buffers = CurveBuffers {
///     kinds: &[KIND_BEZIER, KIND_ARC],
///     points: &points,
///     point_offsets: &[0, 2, 4],
///     arcs: &arcs,
/// };
/// let curves = buffers.curves().unwrap();
/// assert!(matches!(curves[0], Curve::Bezier(p) if p.len() == 2));
/// assert!(matches!(curves[1], Curve::Arc(a) if a.end_point == [0.0, 0.0]));
/// ```
#[derive(Debug, Clone, Copy)]
pub struct CurveBuffers<'a> {
    pub kinds: &'a [u8],
    pub points: &'a [[f64; 2]],
    pub point_offsets: &'a [i64],
    pub arcs: &'a [[f64; 7]],
}

impl<'a> CurveBuffers<'a> {
    /// The curves, or a layout error saying which offset, kind or arc row is wrong.
    pub fn curves(&self) -> Result<Vec<Curve<'a>>> {
        let here = Location::operand(0);
        let bad = |msg: String| GeomError::invalid(ErrorKind::Layout, here, msg);
        crate::layout::check_offsets(
            self.point_offsets,
            self.points.len(),
            "point_offsets",
            "points",
            here,
        )?;
        if self.point_offsets.len() != self.kinds.len() + 1 {
            return Err(bad(format!(
                "{} curve kinds but {} point offsets (one more than the kinds needed)",
                self.kinds.len(),
                self.point_offsets.len()
            )));
        }
        let mut arcs = self.arcs.iter();
        let mut curves = Vec::with_capacity(self.kinds.len());
        for (k, (&kind, w)) in self
            .kinds
            .iter()
            .zip(self.point_offsets.windows(2))
            .enumerate()
        {
            let points = &self.points[w[0] as usize..w[1] as usize];
            curves.push(match kind {
                KIND_BEZIER => Curve::Bezier(points),
                KIND_ARC => {
                    let [cx, cy, rx, ry, rotation, start_angle, sweep] = *arcs
                        .next()
                        .ok_or_else(|| bad(format!("curve {k} is an arc beyond the arc rows")))?;
                    let &[start_point, end_point] = points else {
                        return Err(bad(format!(
                            "arc {k} has {} points (its start and end needed)",
                            points.len()
                        )));
                    };
                    Curve::Arc(EllipseArc {
                        center: [cx, cy],
                        rx,
                        ry,
                        rotation,
                        start_angle,
                        sweep,
                        start_point,
                        end_point,
                    })
                }
                _ => return Err(bad(format!("curve {k} has unknown kind {kind}"))),
            });
        }
        if arcs.next().is_some() {
            return Err(bad(format!(
                "{} arc rows but fewer arcs among the curves",
                self.arcs.len()
            )));
        }
        Ok(curves)
    }
}
