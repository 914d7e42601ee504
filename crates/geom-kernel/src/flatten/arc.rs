//! Elliptical arcs: equal angle steps from the exact sagitta, points and a tight box.

use super::Region;
use std::f64::consts::PI;

/// An arc of an ellipse in centre form: `E(theta) = c + R(rotation) diag(rx, ry)
/// (cos theta, sin theta)` for `theta` from `start_angle` to `start_angle + sweep`,
/// traced with `t = (theta - start_angle) / sweep` in `[0, 1]`. `start_point` and
/// `end_point` are the exact points at `t = 0` and `t = 1` (SVG gives arcs by their end
/// points), returned there as they are so that chained segments meet exactly.
///
/// # Examples
/// ```
/// use geom_kernel::flatten::EllipseArc;
/// let half = EllipseArc::circle([0.0, 0.0], 1.0, 0.0, std::f64::consts::PI);
/// assert_eq!(half.steps(1e-3), Some(36));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseArc {
    pub center: [f64; 2],
    pub rx: f64,
    pub ry: f64,
    pub rotation: f64,
    pub start_angle: f64,
    pub sweep: f64,
    pub start_point: [f64; 2],
    pub end_point: [f64; 2],
}

impl EllipseArc {
    /// A circular arc of `radius` about `center`, its start point computed.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::flatten::EllipseArc;
    /// let quarter = EllipseArc::circle([1.0, 1.0], 2.0, 0.0, 1.0);
    /// assert_eq!(quarter.start_point, [3.0, 1.0]);
    /// ```
    pub fn circle(center: [f64; 2], radius: f64, start_angle: f64, sweep: f64) -> Self {
        let mut arc = EllipseArc {
            center,
            rx: radius,
            ry: radius,
            rotation: 0.0,
            start_angle,
            sweep,
            start_point: [0.0, 0.0],
            end_point: [0.0, 0.0],
        };
        arc.start_point = arc.formula_point(0.0);
        arc.end_point = arc.formula_point(1.0);
        arc
    }

    /// How many equal angle steps keep every chord within `tolerance` (`None` when the
    /// count is beyond any memory: a tolerance far below `f64` resolution of the arc).
    ///
    /// A chord of a circular arc of angle `d <= pi` is `r (1 - cos(d / 2))` from it (the
    /// sagitta) in Hausdorff distance; an ellipse is a linear image of a circle, so its
    /// largest radius bounds it the same way.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::flatten::EllipseArc;
    /// let full = EllipseArc::circle([0.0, 0.0], 1.0, 0.0, 2.0 * std::f64::consts::PI);
    /// assert_eq!(full.steps(1e-3), Some(71));
    /// ```
    pub fn steps(&self, tolerance: f64) -> Option<usize> {
        let radius = self.rx.max(self.ry);
        let largest = if radius <= tolerance {
            PI
        } else {
            (2.0 * (1.0 - tolerance / radius).acos()).min(PI)
        };
        let steps = (self.sweep.abs() / largest - 1e-12).ceil().max(1.0);
        (steps <= super::MAX_CHORDS as f64).then_some(steps as usize)
    }

    /// `E` at `t` by the formula (no exact end point).
    fn formula_point(&self, t: f64) -> [f64; 2] {
        let theta = self.start_angle + self.sweep * t;
        let (c, s) = (self.rotation.cos(), self.rotation.sin());
        let axes = [[c * self.rx, -s * self.ry], [s * self.rx, c * self.ry]];
        let (cos, sin) = (theta.cos(), theta.sin());
        [
            self.center[0] + (cos * axes[0][0] + sin * axes[0][1]),
            self.center[1] + (cos * axes[1][0] + sin * axes[1][1]),
        ]
    }

    /// `E` at `t`; the exact end points at `t = 0` and `t = 1`.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::flatten::EllipseArc;
    /// let half = EllipseArc::circle([0.0, 0.0], 1.0, 0.0, std::f64::consts::PI);
    /// let top = half.point(0.5);
    /// assert!(top[0].abs() < 1e-15 && top[1] == 1.0);
    /// ```
    pub fn point(&self, t: f64) -> [f64; 2] {
        if t == 0.0 {
            self.start_point
        } else if t == 1.0 {
            self.end_point
        } else {
            self.formula_point(t)
        }
    }

    /// An upper bound on the length: `max(rx, ry) |sweep|` (exact for a circle).
    pub fn length_bound(&self) -> f64 {
        self.rx.max(self.ry) * self.sweep.abs()
    }

    /// The tight box: the end points and the axis extrema (`x(theta) = cx + a cos theta
    /// + b sin theta` is extreme where `tan theta = b / a`, at two angles `pi` apart;
    /// likewise `y`).
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::flatten::{EllipseArc, Region};
    /// let half = EllipseArc::circle([0.0, 0.0], 1.0, 0.0, std::f64::consts::PI);
    /// let Region { xmin, ymin, xmax, ymax } = half.bounds();
    /// assert_eq!((xmin, ymin, xmax), (-1.0, 0.0, 1.0));
    /// assert!((ymax - 1.0).abs() < 1e-15);
    /// ```
    pub fn bounds(&self) -> Region {
        let (c, s) = (self.rotation.cos(), self.rotation.sin());
        let rows = [[c * self.rx, -s * self.ry], [s * self.rx, c * self.ry]];
        let mut points = vec![self.start_point, self.end_point];
        for row in rows {
            let base = row[1].atan2(row[0]);
            for k in -4..=4 {
                let t = if self.sweep != 0.0 {
                    (base + k as f64 * PI - self.start_angle) / self.sweep
                } else {
                    -1.0
                };
                if t > 0.0 && t < 1.0 {
                    points.push(self.formula_point(t));
                }
            }
        }
        Region::of_points(&points)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rotated_ellipse_box_holds_its_points() {
        let arc = EllipseArc {
            rx: 3.0,
            ry: 1.0,
            rotation: 0.7,
            ..EllipseArc::circle([1.0, 2.0], 1.0, -0.4, 4.0)
        };
        let arc = EllipseArc {
            start_point: arc.formula_point(0.0),
            end_point: arc.formula_point(1.0),
            ..arc
        };
        let b = arc.bounds();
        for i in 0..=1000 {
            let [x, y] = arc.formula_point(i as f64 / 1000.0);
            assert!(b.xmin - 1e-12 <= x && x <= b.xmax + 1e-12);
            assert!(b.ymin - 1e-12 <= y && y <= b.ymax + 1e-12);
        }
    }

    #[test]
    fn steps_keep_the_sagitta_within_tolerance() {
        let arc = EllipseArc::circle([0.0, 0.0], 50.0, 0.3, 2.0);
        for tol in [1.0, 1e-3, 1e-7] {
            let n = arc.steps(tol).unwrap() as f64;
            let sagitta = 50.0 * (1.0 - (2.0 / n / 2.0).cos());
            assert!(sagitta <= tol * (1.0 + 1e-9), "{tol}: {sagitta}");
        }
        assert_eq!(arc.steps(1e-300), None);
    }
}
