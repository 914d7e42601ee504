//! The overlay: two operands on the integer grid in, their boolean operations out.
//!
//! One file a job, in the order an operation runs: [`operand`] converts the `f64` rings
//! to grid operands (and says which coordinate is bad or which ring bounds nothing),
//! [`entangled`] and [`normalize`] replace the parts of polygon structure the summed windings cannot take
//! as given (entangled polygons with holes, rings that cross themselves) by their own
//! region, [`contained`] answers pairs where one operand lies wholly inside or outside
//! the other without noding them (a small simple ring's normal form read off by
//! [`simple_ring`]), [`pipeline`] runs orientation fixing, the noder, classification, selection
//! and assembly, and [`output`] brings the grid polygons back to the flat `f64` layout,
//! valid in `f64`, where [`originals`] gives input vertices the grid rounded back as
//! sent, checked by [`nearby`] (or, where the answer's edges keep clear of each other,
//! by [`clearance`] alone). The grid polygons every step hands on are the kernel's own answer:
//! simple rings in the orientation convention, holes nested in their shells.

mod clearance;
mod contained;
mod entangled;
mod nearby;
mod normalize;
mod operand;
mod originals;
mod output;
mod pipeline;
mod simple_ring;
mod unfold;

pub(crate) use operand::{max_abs, show, to_grid, to_grid_noting, GridOperand};
pub(crate) use originals::{Originals, Rounding};
pub(crate) use pipeline::{overlay_grid_many, union_all_grid};
