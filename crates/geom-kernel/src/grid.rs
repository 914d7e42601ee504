//! The integer grid every decision of the kernel is made on.
//!
//! Coordinates are mapped to integers `round(x / unit)`. By default `unit` is a power of
//! two fitted to the largest absolute coordinate `M` of all operands, the smallest with
//! `M / unit < 2^60` ([`GRID_BITS`]): division by a power of two is exact, and an input
//! coordinate converts exactly whenever its own ulp is at least `unit` — always for a
//! coordinate within a factor `2^-7` of `M` (its ulp is at least `2^-52 · 2^-8 · 2^e`
//! for `M < 2^e`, and the unit is `2^-60 · 2^e`). A coordinate `c` still smaller moves by
//! at most `unit / 2`, about `2^-61 M` (at most `2^-60 M`), far below its own `f64`
//! resolution relative to `M`. The seven bits of headroom over the 53 of an `f64` are
//! what makes that so: with `M / unit < 2^53` every coordinate with a smaller exponent
//! than `M` lost bits (31.7 beside a maximum of 50 moved by half a unit).
//!
//! Beyond `2^53` units not every integer is an `f64`, so the kernel keeps its points on
//! the integers that are ([`gap_above`]): input coordinates are computed in `f64`, and
//! crossings are rounded to the nearest such point — the nearest grid point up to `2^53`
//! units, the nearest `f64` beyond (where that is the finer of the two). Going back, a
//! grid point is then exactly `i · unit` in `f64`, and the answer's validity on the grid
//! is its validity in `f64`. With a caller's `grid_size` the unit is that size and the
//! answer is snapped to it.
//!
//! A *decimal* `grid_size` — the `f64` nearest to `1 / s` for an integer `s` (0.1, 0.05,
//! 0.01, 1e-6) — is not a power of two, so `i · size` in `f64` is not the grid point:
//! `19 * 0.1` is `1.9000000000000001`. On such a grid coordinates snap to
//! `round(x · s)` and go back as the correctly rounded `i / s`, the double a reader
//! gets from the short decimal (`1.9`), as GEOS's fixed precision model writes it.
//! Either way the `f64` image of a grid that is not a power of two is no longer an
//! affine image of the grid, so a touch decided on the integers can become a crossing
//! in `f64`; [`Grid::is_exact`] says when the image is exact after all, and otherwise
//! the kernel re-nodes its `f64` answer (see [`crate::boolean`]).

use crate::error::{ErrorKind, GeomError, Location, Result};

/// One `f64` point snapped to the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Snapped {
    pub point: Point,
    /// Within the grid's capacity (false beyond it, or for a non-finite coordinate).
    pub on_grid: bool,
    /// The bits of both fractions rounded off, or'd: zero when both coordinates were
    /// grid values already (see [`snap_noting`]), a cheap test for a whole pass.
    pub rounded: u64,
}

/// A point on the grid. Ordered lexicographically by `(x, y)`: the sweep order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Point {
    pub x: i64,
    pub y: i64,
}

/// `log2` of [`MAX_COORD`]: a fitted grid has `max|x| / unit < 2^GRID_BITS`.
pub const GRID_BITS: u32 = 60;

/// The bound on grid coordinates: `|x|, |y| <= MAX_COORD = 2^60`. A coordinate difference
/// then fits in 62 bits (`i64`), a cross product of two differences in 124 bits (`i128`),
/// and the doubled coordinates of hot pixels and point-in-ring probes (`2^61`) still
/// leave their cross products inside `i128` (see [`crate::predicates`]).
pub const MAX_COORD: i64 = 1 << GRID_BITS;

/// The gap from grid coordinate `v` to the next larger integer that is an `f64` (every
/// integer up to 2^53 in magnitude; beyond, the multiples of `2^(bits - 53)`).
///
/// Grid coordinates are kept on these *representable* integers: input coordinates are
/// computed in `f64` and so are representable, and crossings are rounded to the nearest
/// representable integer ([`crate::predicates::crossing_point`]). Converting a grid
/// point back to `f64` is then exact for a power-of-two unit, and the answer's validity
/// on the grid is its validity in `f64`. Where `|v| > 2^53` this lattice is coarser than
/// the grid, but no coarser than `f64` itself at that magnitude.
#[inline]
pub fn gap_above(v: i64) -> i64 {
    // Representable integers are symmetric about 0; below 0 the gap above `v` is the
    // spacing of the magnitudes just under `|v|`.
    let magnitude = if v >= 0 {
        v.unsigned_abs()
    } else {
        v.unsigned_abs() - 1
    };
    let bits = 64 - magnitude.leading_zeros();
    1 << bits.saturating_sub(53)
}

/// The gap from grid coordinate `v` to the next smaller representable integer (see
/// [`gap_above`]).
#[inline]
pub fn gap_below(v: i64) -> i64 {
    gap_above(-v)
}

/// Whether grid coordinate `v` is an integer that is an `f64` (see [`gap_above`]).
#[inline]
pub fn is_representable(v: i64) -> bool {
    v as f64 as i64 == v
}

/// The grid: coordinates are `(unit_x * i, unit_y * j)` for integers `i`, `j`.
///
/// The two axes have their own power-of-two units, each fitted to its own largest
/// coordinate: scaling one axis is an affine map, which keeps every orientation sign,
/// collinearity and crossing parameter, so nothing in the kernel needs a square grid,
/// and latitude-longitude data (|x| up to 180, |y| up to 90) keeps its full `f64`
/// precision on both axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    unit_x: f64,
    unit_y: f64,
    /// `1 / unit` per axis where exact, or the integer scale `s` of a decimal grid
    /// (`unit` the `f64` nearest to `1 / s`), else 0 (see [`snap`]).
    inv_x: f64,
    inv_y: f64,
    /// The integer scale `s` of a decimal grid (points go back as `i / s`), else 0.
    decimal: f64,
}

/// The smallest power of two `u` with `max_abs / u < 2^60` (1 for no coordinates), or the
/// smallest positive `f64` when that is finer than any `f64`.
fn fitted_unit(max_abs: f64) -> f64 {
    if !(max_abs.is_finite() && max_abs > 0.0) {
        return 1.0;
    }
    // max_abs < 2^e with e = (binary exponent of max_abs) + 1.
    let bits = max_abs.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let e = if biased == 0 {
        -1021
    } else {
        biased - 1023 + 1
    };
    let unit_exp = (e - GRID_BITS as i32).max(-1074);
    if unit_exp >= -1022 {
        f64::from_bits(((unit_exp + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (unit_exp + 1074))
    }
}

/// `v / unit` rounded to the nearest integer (halves away from zero), and whether that
/// is on the grid (false beyond it, or for NaN). `inv` is `1 / unit` when that is exact
/// (a power of two with a finite inverse), else 0: multiplying by it gives the same
/// quotient without a division.
///
/// Branch-free, since it runs on every input coordinate: `f64::round` is a libm call on
/// baseline x86-64, while for `|g| < 2^63` the truncation `t` is exact in `f64`, so is
/// `g - t`, and that fraction decides the rounding.
#[inline]
pub(crate) fn snap(v: f64, unit: f64, inv: f64) -> (i64, bool) {
    let (r, ok, _) = snap_noting(v, unit, inv);
    (r, ok)
}

/// [`snap`], and the bits of the fraction rounded off: zero when `v` was a grid value
/// already (for `-0.0` they are the sign bit: it goes back as `+0.0`). Only a nonzero
/// coordinate whose quotient underflows to zero (a span over `2^1075`) also reads zero.
#[inline]
pub(crate) fn snap_noting(v: f64, unit: f64, inv: f64) -> (i64, bool, u64) {
    let g = if inv != 0.0 { v * inv } else { v / unit };
    let t = g as i64;
    let frac = g - t as f64;
    // Wrapping: beyond the grid `t` saturates and the result is refused anyway.
    let r = t
        .wrapping_add(i64::from(frac >= 0.5))
        .wrapping_sub(i64::from(frac <= -0.5));
    (r, g.abs() <= MAX_COORD as f64, frac.to_bits())
}

/// The integer `s >= 2` whose inverse rounds to `size` (`size` = 0.1, 0.05, 1e-6 ...),
/// when `size` is not a power of two; else `None`.
fn decimal_scale(size: f64) -> Option<f64> {
    let s = (1.0 / size).round();
    let power_of_two = size.to_bits() & ((1u64 << 52) - 1) == 0;
    (!power_of_two && (2.0..=2f64.powi(53)).contains(&s) && 1.0 / s == size).then_some(s)
}

/// The odd integer `m` with `unit = m · 2^k`: `i · unit` is exact in `f64` while
/// `|i| · m < 2^53`.
fn odd_mantissa(unit: f64) -> u64 {
    let bits = unit.to_bits();
    let fraction = bits & ((1u64 << 52) - 1);
    let m = if unit.is_normal() {
        fraction | (1u64 << 52)
    } else {
        fraction
    };
    m >> m.trailing_zeros().min(63)
}

/// `1 / unit` when it is exact and finite (powers of two within range), else 0.
fn exact_inverse(unit: f64) -> f64 {
    let inv = 1.0 / unit;
    let power_of_two = unit.to_bits() & ((1u64 << 52) - 1) == 0 && unit.is_normal();
    if power_of_two && inv.is_normal() {
        inv
    } else {
        0.0
    }
}

impl Grid {
    /// The finest power-of-two grid that holds every coordinate with `|x| <= max_x` and
    /// `|y| <= max_y`.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::Grid;
    /// let grid = Grid::fitted(1.0, 100.0);
    /// assert_eq!(grid.units(), (2f64.powi(-59), 2f64.powi(-53)));
    /// // Every coordinate within 2^-7 of the axis maximum converts exactly.
    /// let p = grid.to_grid(0.1, 0.9).unwrap();
    /// assert_eq!(grid.to_xy(p), [0.1, 0.9]);
    /// ```
    pub fn fitted(max_x: f64, max_y: f64) -> Grid {
        let (unit_x, unit_y) = (fitted_unit(max_x), fitted_unit(max_y));
        Grid {
            unit_x,
            unit_y,
            inv_x: exact_inverse(unit_x),
            inv_y: exact_inverse(unit_y),
            decimal: 0.0,
        }
    }

    /// A square grid of the caller's spacing `size` (> 0, finite).
    ///
    /// A decimal size (the `f64` nearest to `1 / s` for an integer `s`) snaps
    /// coordinates to `round(x · s)` and gives points back as the correctly rounded
    /// `i / s`: the short decimals, not `i · size`.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::{Grid, Point};
    /// let grid = Grid::with_size(0.1).unwrap();
    /// assert_eq!(grid.to_grid(1.9, 2.66), Some(Point { x: 19, y: 27 }));
    /// assert_eq!(grid.to_xy(Point { x: 19, y: 27 }), [1.9, 2.7]);
    /// assert_ne!(19.0 * 0.1, 1.9);
    /// ```
    pub fn with_size(size: f64) -> Result<Grid> {
        if size.is_finite() && size > 0.0 {
            let decimal = decimal_scale(size);
            let inv = decimal.unwrap_or_else(|| exact_inverse(size));
            Ok(Grid {
                unit_x: size,
                unit_y: size,
                inv_x: inv,
                inv_y: inv,
                decimal: decimal.unwrap_or(0.0),
            })
        } else {
            Err(GeomError::invalid(
                ErrorKind::GridSize,
                Location::default(),
                format!("grid_size must be a positive finite number, got {size}"),
            ))
        }
    }

    /// The coarser of the two axis spacings: the bound on how far rounding moves a point
    /// along either axis is half of it.
    pub fn unit(&self) -> f64 {
        self.unit_x.max(self.unit_y)
    }

    /// The spacings of the x and y axes.
    pub fn units(&self) -> (f64, f64) {
        (self.unit_x, self.unit_y)
    }

    /// The grid point of `(x, y)`, or `None` when it is beyond the grid's capacity.
    #[inline]
    pub fn to_grid(&self, x: f64, y: f64) -> Option<Point> {
        let ((gx, ok_x), (gy, ok_y)) = self.snap(x, y);
        (ok_x && ok_y).then_some(Point { x: gx, y: gy })
    }

    /// Both coordinates snapped, each with whether it is on the grid (see [`snap`]).
    #[inline]
    pub(crate) fn snap(&self, x: f64, y: f64) -> ((i64, bool), (i64, bool)) {
        (
            snap(x, self.unit_x, self.inv_x),
            snap(y, self.unit_y, self.inv_y),
        )
    }

    /// Both coordinates snapped as one [`Snapped`] record, noting what was rounded off.
    #[inline]
    pub(crate) fn snap_noting(&self, x: f64, y: f64) -> Snapped {
        let (gx, ok_x, fraction_x) = snap_noting(x, self.unit_x, self.inv_x);
        let (gy, ok_y, fraction_y) = snap_noting(y, self.unit_y, self.inv_y);
        Snapped {
            point: Point { x: gx, y: gy },
            on_grid: ok_x & ok_y,
            rounded: fraction_x | fraction_y,
        }
    }

    /// Whether `(x, y)`, snapped to `p`, comes back from the grid bit for bit (with
    /// [`Grid::to_xy`]).
    #[inline]
    pub(crate) fn keeps(&self, p: Point, x: f64, y: f64) -> bool {
        let [gx, gy] = self.to_xy(p);
        gx.to_bits() == x.to_bits() && gy.to_bits() == y.to_bits()
    }

    /// The `f64` coordinates of grid point `p`: the nearest `f64` to `p · unit`, exact for
    /// a power-of-two unit and representable coordinates ([`is_representable`]), which
    /// are all the kernel makes. (Any other integer beyond `2^53` rounds to 53 bits
    /// first.) On a decimal grid of scale `s`, the nearest `f64` to `p / s`.
    #[inline]
    pub fn to_xy(&self, p: Point) -> [f64; 2] {
        if self.decimal != 0.0 {
            // Both operands exact (|p| <= 2^53 or representable, s <= 2^53): one
            // correctly rounded division.
            return [p.x as f64 / self.decimal, p.y as f64 / self.decimal];
        }
        [p.x as f64 * self.unit_x, p.y as f64 * self.unit_y]
    }

    /// Whether [`Grid::to_xy`] is exact — an affine image of the grid, which keeps every
    /// orientation sign — for the representable grid points with `|x|, |y| <= max`:
    /// always on a power-of-two grid; on a grid `m · 2^k` (`m` odd, 3 say) while
    /// `max · m < 2^53`; never on a decimal grid.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::Grid;
    /// assert!(Grid::fitted(1.0, 1.0).is_exact(1 << 60));
    /// assert!(Grid::with_size(3.0).unwrap().is_exact(1 << 50));
    /// assert!(!Grid::with_size(3.0).unwrap().is_exact(1 << 52));
    /// assert!(!Grid::with_size(0.1).unwrap().is_exact(1));
    /// ```
    pub fn is_exact(&self, max: u64) -> bool {
        if self.decimal != 0.0 {
            return false;
        }
        let m = odd_mantissa(self.unit_x).max(odd_mantissa(self.unit_y));
        m == 1 || max.checked_mul(m).is_some_and(|v| v < 1 << 53)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_grid_holds_the_largest_coordinate_exactly() {
        for m in [
            1.0,
            3.5,
            1e7,
            1e15,
            1e-12,
            123456.789,
            f64::MAX / 4.0,
            5e-324,
        ] {
            let grid = Grid::fitted(m, m / 3.0);
            let p = grid.to_grid(m, -m / 3.0).unwrap();
            assert!(p.x.abs() <= MAX_COORD && p.y.abs() <= MAX_COORD, "{m}");
            assert_eq!(grid.to_xy(p), [m, -m / 3.0], "{m} round trip");
        }
    }

    /// The seven bits of headroom: with the largest coordinate 50 (unit `2^-54`), a
    /// coordinate with a smaller exponent such as 31.7 (ulp `2^-48`) or 3.1 (`2^-51`)
    /// is on the grid. With `max / unit < 2^53` (unit `2^-47`) 31.7 and 17.3 moved by
    /// half a unit.
    #[test]
    fn coordinates_below_the_maximum_convert_exactly() {
        let grid = Grid::fitted(50.0, 50.0);
        assert_eq!(grid.units(), (2f64.powi(-54), 2f64.powi(-54)));
        for [x, y] in [[31.7, 17.3], [3.1, -49.9], [-0.4, 0.390625], [50.0, -31.7]] {
            let p = grid.to_grid(x, y).unwrap();
            assert_eq!(grid.to_xy(p), [x, y], "{x}, {y}");
        }
        // Every double in [2^-7, 1] with the maximum 1: the extremes of each binade.
        let grid = Grid::fitted(1.0, 1.0);
        assert_eq!(grid.to_xy(grid.to_grid(1.0, -1.0).unwrap()), [1.0, -1.0]);
        for k in 1..=7 {
            let lo = 2f64.powi(-k);
            for c in [lo, lo * (2.0 - f64::EPSILON), lo * (1.0 + f64::EPSILON)] {
                let p = grid.to_grid(c, -c).unwrap();
                assert_eq!(grid.to_xy(p), [c, -c], "{c}");
            }
        }
    }

    /// Integers beyond `2^53` units are not all doubles (the kernel never makes such a
    /// point, see [`gap_above`]): they convert to the nearest.
    #[test]
    fn far_grid_points_round_to_the_nearest_double() {
        // Unit 2^-59: 2^59 units are 1.0, where the ulp is 2^-52 = 128 units.
        let grid = Grid::fitted(1.0, 1.0);
        let at = |i: i64| grid.to_xy(Point { x: i, y: -i })[0];
        assert_eq!(at((1 << 59) + 1), 1.0);
        assert_eq!(at((1 << 59) + 100), 1.0 + f64::EPSILON);
        assert_eq!(at(MAX_COORD - 1), 2.0);
        assert_eq!(at((1 << 53) - 1), 2f64.powi(-6) - 2f64.powi(-59));
    }

    #[test]
    fn snapping_rounds_halves_away_from_zero_like_round() {
        for unit in [1.0, 0.5, 0.1, 3.0, 2f64.powi(-40)] {
            let inv = exact_inverse(unit);
            for k in -40..=40 {
                for v in [
                    k as f64 * 0.25 * unit,
                    k as f64 * 0.3 * unit,
                    k as f64 * 0.5 * unit,
                ] {
                    let expect = (v / unit).round() as i64;
                    assert_eq!(snap(v, unit, inv), (expect, true), "{v} / {unit}");
                }
            }
        }
        assert_eq!(exact_inverse(0.1), 0.0);
        assert_eq!(exact_inverse(0.25), 4.0);
        assert!(!snap(f64::NAN, 1.0, 1.0).1);
        assert!(!snap(f64::INFINITY, 1.0, 1.0).1);
        assert!(!snap(-(2f64.powi(63)), 1.0, 1.0).1);
    }

    /// A decimal grid gives back the double a reader gets from the short decimal, and
    /// takes it in again to the same integer; a power of two is not a decimal grid.
    #[test]
    fn decimal_grids_round_trip_the_short_decimals() {
        for (size, scale) in [(0.1, 10.0), (0.05, 20.0), (0.01, 100.0), (1e-6, 1e6)] {
            assert_eq!(decimal_scale(size), Some(scale), "{size}");
            let grid = Grid::with_size(size).unwrap();
            for i in (-2000i64..2000).chain([123_456_789_012, -(1 << 52)]) {
                let p = Point { x: i, y: -i };
                let [x, y] = grid.to_xy(p);
                assert_eq!([x, y], [i as f64 / scale, -i as f64 / scale]);
                assert_eq!(grid.to_grid(x, y), Some(p), "{i} / {scale}");
            }
        }
        for size in [0.5, 0.25, 1.0, 3.0, 0.3, 2f64.powi(-40)] {
            assert_eq!(decimal_scale(size), None, "{size}");
        }
        assert_eq!(odd_mantissa(3.0), 3);
        assert_eq!(odd_mantissa(0.75), 3);
        // 2^-1070, a subnormal, from its bits: `powi` underflows to 0 when not folded.
        assert_eq!(odd_mantissa(f64::from_bits(1 << 4)), 1);
        assert!(Grid::with_size(0.5).unwrap().is_exact(1 << 60));
        // 1 · 0.3 is exact; 2 · 0.3 needs 54 bits.
        assert!(Grid::with_size(0.3).unwrap().is_exact(1));
        assert!(!Grid::with_size(0.3).unwrap().is_exact(2));
    }

    #[test]
    fn coordinates_beyond_capacity_are_refused() {
        let grid = Grid::with_size(1e-10).unwrap();
        assert!(grid.to_grid(1e8, -1e8).is_some());
        assert!(grid.to_grid(1e9, 0.0).is_none());
        // The limit itself is on the grid; the next double beyond it is not.
        let grid = Grid::with_size(1.0).unwrap();
        let limit = MAX_COORD as f64;
        assert!(grid.to_grid(-limit, limit).is_some());
        assert!(grid.to_grid(limit.next_up(), 0.0).is_none());
        assert!(grid.to_grid(0.0, f64::NAN).is_none());
        assert!(Grid::with_size(0.0).is_err());
        assert!(Grid::with_size(f64::INFINITY).is_err());
    }
}
