//! One boolean operation on a ragged batch of pairs drawn from two columns of rows.
//!
//! A [`Column`] is many multi-polygons (its *rows*) in one flat layout, the way a
//! GeoDataFrame's geometry column is held as ragged arrays: row `i` is polygons
//! `part_offsets[i]..part_offsets[i + 1]`. Pair `k` of a [`RaggedBatch`] takes as its
//! subject the rows `subject_rows[k]` of the subject column, as one operand holding all
//! their polygons (under polygon structure, the union of those rows), and as its clip
//! the rows `clip_rows[k]` of the clip column.
//!
//! Each pair's operands are gathered into buffers of their own, rows in the order given
//! (what a caller gathering them itself would send), and computed by
//! [`boolean_pairs`]: every answer is the one [`boolean`](crate::boolean) gives on them,
//! bit for bit. The answers come back as one ragged set ([`RaggedOutput`]), and the
//! errors and dropped rings are located by row: which pair, which operand, which row of
//! its column, and the polygon within that row.

use crate::focus::{select, OwnedRings};
use crate::layout::check_offsets;
use crate::pairs_batch::{boolean_pairs, Pair};
use crate::{BoolOp, ErrorKind, GeomError, Location, MultiPolygon, Operand, Options, Result};
use crate::{Output, RingsView};

/// Pairs gathered and computed at once: bounds the gathered copies' memory, whatever the
/// batch's size.
const CHUNK: usize = 4096;

/// Many multi-polygons in one flat layout: row `i` is polygons
/// `part_offsets[i]..part_offsets[i + 1]` of `rings`.
#[derive(Debug, Clone, Copy)]
pub struct Column<'a> {
    pub rings: RingsView<'a>,
    pub part_offsets: &'a [i64],
}

/// A list of row lists: list `k` is `rows[offsets[k]..offsets[k + 1]]`.
#[derive(Debug, Clone, Copy)]
pub struct RowSets<'a> {
    pub rows: &'a [i64],
    pub offsets: &'a [i64],
}

/// The pairs of one call: pair `k` is (the rows `subject_rows` list `k` of `subjects`,
/// the rows `clip_rows` list `k` of `clips`).
#[derive(Debug, Clone, Copy)]
pub struct RaggedBatch<'a> {
    pub subjects: Column<'a>,
    pub clips: Column<'a>,
    pub subject_rows: RowSets<'a>,
    pub clip_rows: RowSets<'a>,
}

/// Where a ring of a pair's operand comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowRing {
    pub pair: usize,
    /// 0: the subject, 1: the clip.
    pub operand: usize,
    /// The row of that operand's column.
    pub row: usize,
    /// The polygon within the row, and the ring within the polygon.
    pub polygon: usize,
    pub ring: usize,
}

/// The error of one pair. An input error's location has its polygon counted within
/// `row` (the row of the operand's column that polygon comes from, when it names one).
#[derive(Debug, Clone, PartialEq)]
pub struct PairError {
    pub pair: usize,
    pub row: Option<usize>,
    pub error: GeomError,
}

/// The answers of a batch, as one ragged set: pair `k`'s result is polygons
/// `pair_offsets[k]..pair_offsets[k + 1]` of `polygons` (none for a failed pair).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RaggedOutput {
    pub polygons: MultiPolygon,
    pub pair_offsets: Vec<i64>,
    /// The grid spacing of each pair's answer (NaN for a failed pair).
    pub grid_units: Vec<f64>,
    /// The input rings each pair dropped as degenerate, pair by pair.
    pub dropped: Vec<RowRing>,
    /// The pairs that failed, in order; the other pairs are still computed.
    pub errors: Vec<PairError>,
}

/// `op(subject rows, clip rows)` for every pair of `batch`, on up to `threads` threads.
///
/// # Errors
/// A column whose offsets do not describe rows of its rings, row lists whose offsets
/// are not a list per pair, or a row index out of range: an input error of the whole
/// call (operand 0: the subjects' side, 1: the clips'). A pair that fails on its own
/// is a [`PairError`] of the output.
///
/// # Examples
/// ```
/// use geom_kernel::{boolean_ragged, BoolOp, Column, Options, RaggedBatch, RingsView, RowSets};
/// // two unit squares side by side, then a 2 x 1 box over both
/// let squares = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0],
///                [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]];
/// let wide = [[0.5, 0.0], [2.5, 0.0], [2.5, 1.0], [0.5, 1.0]];
/// let column = |coords: &'static [[f64; 2]], rings: &'static [i64], polygons: &'static [i64],
///               parts: &'static [i64]| Column {
///     rings: RingsView { coords, ring_offsets: rings, polygon_offsets: polygons },
///     part_offsets: parts,
/// };
/// let left = column(squares.to_vec().leak(), &[0, 4, 8], &[0, 1, 2], &[0, 1, 2]);
/// let right = column(wide.to_vec().leak(), &[0, 4], &[0, 1], &[0, 1]);
/// let batch = RaggedBatch {
///     subjects: right,
///     clips: left,
///     // pair 0: the box minus square 0; pair 1: the box minus both squares
///     subject_rows: RowSets { rows: &[0, 0], offsets: &[0, 1, 2] },
///     clip_rows: RowSets { rows: &[0, 0, 1], offsets: &[0, 1, 3] },
/// };
/// let out = boolean_ragged(BoolOp::Difference, &batch, &Options::default(), 2).unwrap();
/// assert_eq!(out.pair_offsets, [0, 1, 2]);
/// assert_eq!(out.polygons.area(), 1.5 + 0.5);
/// assert!(out.errors.is_empty() && out.dropped.is_empty());
/// ```
pub fn boolean_ragged(
    op: BoolOp,
    batch: &RaggedBatch<'_>,
    options: &Options,
    threads: usize,
) -> Result<RaggedOutput> {
    let pairs = checked(batch)?;
    let mut out = RaggedOutput {
        polygons: MultiPolygon {
            coords: Vec::new(),
            ring_offsets: vec![0],
            polygon_offsets: vec![0],
        },
        pair_offsets: vec![0],
        grid_units: Vec::with_capacity(pairs),
        ..RaggedOutput::default()
    };
    for start in (0..pairs).step_by(CHUNK) {
        let stop = (start + CHUNK).min(pairs);
        let gathered: Vec<[Gathered; 2]> = (start..stop)
            .map(|k| {
                [
                    Gathered::of(&batch.subjects, batch.subject_rows.list(k)),
                    Gathered::of(&batch.clips, batch.clip_rows.list(k)),
                ]
            })
            .collect();
        let chunk: Vec<Pair<'_>> = gathered
            .iter()
            .map(|[subject, clip]| Pair {
                subject: Operand::new(subject.view()),
                clip: Operand::new(clip.view()),
            })
            .collect();
        let answers = boolean_pairs(op, &chunk, options, threads);
        for (k, (answer, operands)) in answers.into_iter().zip(&gathered).enumerate() {
            out.push(start + k, answer, operands);
        }
    }
    Ok(out)
}

impl RaggedOutput {
    fn push(&mut self, pair: usize, answer: Result<Output>, operands: &[Gathered; 2]) {
        match answer {
            Ok(answer) => {
                for ring in &answer.degenerate {
                    let side = &operands[ring.operand.min(1)];
                    let (row, polygon) = side.row_of(ring.polygon.unwrap_or(0));
                    self.dropped.push(RowRing {
                        pair,
                        operand: ring.operand,
                        row,
                        polygon,
                        ring: ring.ring.unwrap_or(0),
                    });
                }
                self.grid_units.push(answer.grid_unit);
                self.append(answer.polygons);
            }
            Err(error) => {
                let (row, error) = match error {
                    GeomError::InvalidInput {
                        kind,
                        location,
                        reason,
                    } if kind != ErrorKind::GridSize => {
                        let side = &operands[location.operand.min(1)];
                        let (row, polygon) = match location.polygon {
                            Some(p) => {
                                let (row, polygon) = side.row_of(p);
                                (Some(row), Some(polygon))
                            }
                            // a whole operand: its row when it has only one
                            None => (side.only_row(), None),
                        };
                        let location = Location {
                            polygon,
                            ..location
                        };
                        (row, GeomError::invalid(kind, location, reason))
                    }
                    other => (None, other),
                };
                self.errors.push(PairError { pair, row, error });
                self.grid_units.push(f64::NAN);
            }
        }
        self.pair_offsets
            .push(self.polygons.polygon_offsets.len() as i64 - 1);
    }

    /// Appends one answer's polygons to the set.
    fn append(&mut self, polygons: MultiPolygon) {
        let all = &mut self.polygons;
        let (vertices, rings) = (all.coords.len() as i64, all.ring_offsets.len() as i64 - 1);
        all.coords.extend_from_slice(&polygons.coords);
        all.ring_offsets
            .extend(polygons.ring_offsets[1..].iter().map(|r| r + vertices));
        all.polygon_offsets
            .extend(polygons.polygon_offsets[1..].iter().map(|p| p + rings));
    }
}

/// The number of pairs, once every offset and row index of `batch` is checked (so that
/// gathering reads no slice out of range).
fn checked(batch: &RaggedBatch<'_>) -> Result<usize> {
    let columns = [&batch.subjects, &batch.clips];
    for (operand, column) in columns.iter().enumerate() {
        let here = Location::operand(operand);
        let rings = column.rings;
        check_offsets(
            rings.ring_offsets,
            rings.coords.len(),
            "ring_offsets",
            "coordinates",
            here,
        )?;
        let ring_count = rings.ring_offsets.len() - 1;
        check_offsets(
            rings.polygon_offsets,
            ring_count,
            "polygon_offsets",
            "rings",
            here,
        )?;
        let polygons = rings.polygon_offsets.len() - 1;
        check_offsets(
            column.part_offsets,
            polygons,
            "part_offsets",
            "polygons",
            here,
        )?;
    }
    let lists = [&batch.subject_rows, &batch.clip_rows];
    let pairs = batch.subject_rows.offsets.len().saturating_sub(1);
    for (operand, (sets, column)) in lists.iter().zip(columns).enumerate() {
        let here = Location::operand(operand);
        let what = ["subject_offsets", "clip_offsets"][operand];
        check_offsets(sets.offsets, sets.rows.len(), what, "rows", here)?;
        if sets.offsets.len() - 1 != pairs {
            return Err(GeomError::invalid(
                ErrorKind::Layout,
                here,
                format!(
                    "{what} lists {} pairs, the subjects' {pairs}",
                    sets.offsets.len() - 1
                ),
            ));
        }
        let rows = column.part_offsets.len() - 1;
        if let Some(&bad) = sets.rows.iter().find(|&&r| r < 0 || r as usize >= rows) {
            return Err(GeomError::invalid(
                ErrorKind::Layout,
                here,
                format!("row {bad} is not a row of a column of {rows}"),
            ));
        }
    }
    Ok(pairs)
}

impl<'a> RowSets<'a> {
    /// List `k` (its offsets checked).
    fn list(&self, k: usize) -> &'a [i64] {
        &self.rows[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }
}

/// One operand of a pair: the polygons of some rows of a column, in their own buffers.
struct Gathered {
    rings: OwnedRings,
    /// The rows, and the operand's polygon each starts at.
    rows: Vec<usize>,
    starts: Vec<usize>,
}

impl Gathered {
    /// The polygons of `rows` of `column` (checked), row after row.
    fn of(column: &Column<'_>, rows: &[i64]) -> Self {
        let mut polygons = Vec::new();
        let mut starts = Vec::with_capacity(rows.len());
        for &row in rows {
            let row = row as usize;
            starts.push(polygons.len());
            polygons
                .extend(column.part_offsets[row] as usize..column.part_offsets[row + 1] as usize);
        }
        Gathered {
            rings: select(&column.rings, &polygons),
            rows: rows.iter().map(|&r| r as usize).collect(),
            starts,
        }
    }

    fn view(&self) -> RingsView<'_> {
        self.rings.view()
    }

    /// The row the operand's polygon `p` comes from, and its index within that row.
    fn row_of(&self, p: usize) -> (usize, usize) {
        // the last row starting at or before p that has polygons (rows with none start
        // where the next one does)
        let k = self.starts.partition_point(|&s| s <= p).saturating_sub(1);
        match (self.rows.get(k), self.starts.get(k)) {
            (Some(&row), Some(&start)) => (row, p - start),
            _ => (0, p),
        }
    }

    fn only_row(&self) -> Option<usize> {
        match self.rows.as_slice() {
            [row] => Some(*row),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boolean;

    fn square(x: f64, y: f64, side: f64) -> [[f64; 2]; 4] {
        [[x, y], [x + side, y], [x + side, y + side], [x, y + side]]
    }

    /// Rows of one square each, some rows empty, some of two squares.
    struct Owned {
        coords: Vec<[f64; 2]>,
        rings: Vec<i64>,
        polygons: Vec<i64>,
        parts: Vec<i64>,
    }

    impl Owned {
        fn new(rows: &[Vec<[[f64; 2]; 4]>]) -> Self {
            let mut out = Owned {
                coords: vec![],
                rings: vec![0],
                polygons: vec![0],
                parts: vec![0],
            };
            for row in rows {
                for ring in row {
                    out.coords.extend_from_slice(ring);
                    out.rings.push(out.coords.len() as i64);
                    out.polygons.push(out.rings.len() as i64 - 1);
                }
                out.parts.push(out.polygons.len() as i64 - 1);
            }
            out
        }

        fn column(&self) -> Column<'_> {
            Column {
                rings: RingsView {
                    coords: &self.coords,
                    ring_offsets: &self.rings,
                    polygon_offsets: &self.polygons,
                },
                part_offsets: &self.parts,
            }
        }
    }

    #[test]
    fn answers_are_the_gathered_pairs_own_bit_for_bit() {
        let left = Owned::new(
            &(0..30)
                .map(|i| match i % 5 {
                    0 => vec![],
                    1 => vec![square(i as f64 * 0.3, 0.0, 1.0), square(i as f64, 3.0, 0.5)],
                    _ => vec![square(i as f64 * 0.3, (i % 3) as f64 * 0.2, 1.3)],
                })
                .collect::<Vec<_>>(),
        );
        let right = Owned::new(
            &(0..12)
                .map(|i| vec![square(i as f64 * 0.7, 0.4, 2.0)])
                .collect::<Vec<_>>(),
        );
        let subject_rows: Vec<i64> = (0..30).collect();
        let subject_offsets: Vec<i64> = (0..=30).collect();
        let mut clip_rows = vec![];
        let mut clip_offsets = vec![0];
        for i in 0..30i64 {
            clip_rows.extend((0..(i % 4)).map(|k| (i + 3 * k) % 12));
            clip_offsets.push(clip_rows.len() as i64);
        }
        let batch = RaggedBatch {
            subjects: left.column(),
            clips: right.column(),
            subject_rows: RowSets {
                rows: &subject_rows,
                offsets: &subject_offsets,
            },
            clip_rows: RowSets {
                rows: &clip_rows,
                offsets: &clip_offsets,
            },
        };
        for op in [BoolOp::Difference, BoolOp::Intersection] {
            let out = boolean_ragged(op, &batch, &Options::default(), 3).unwrap();
            assert!(out.errors.is_empty());
            for k in 0..30 {
                let subject = Gathered::of(&batch.subjects, batch.subject_rows.list(k));
                let clip = Gathered::of(&batch.clips, batch.clip_rows.list(k));
                let alone = boolean(
                    op,
                    &Operand::new(subject.view()),
                    &Operand::new(clip.view()),
                    &Options::default(),
                )
                .unwrap();
                let (p0, p1) = (
                    out.pair_offsets[k] as usize,
                    out.pair_offsets[k + 1] as usize,
                );
                let mine: Vec<_> = (p0..p1).map(|p| out.polygons.polygon(p)).collect();
                let theirs: Vec<_> = (0..alone.polygons.len())
                    .map(|p| alone.polygons.polygon(p))
                    .collect();
                assert_eq!(mine, theirs, "{op:?}, pair {k}");
                assert_eq!(out.grid_units[k], alone.grid_unit);
            }
        }
    }

    #[test]
    fn errors_and_dropped_rings_are_located_by_row() {
        let mut bad = square(0.0, 0.0, 1.0);
        bad[2][0] = f64::NAN;
        let needle = [[5.0, 5.0], [6.0, 6.0], [7.0, 7.0], [5.0, 5.0]];
        let left = Owned::new(&[
            vec![square(0.0, 0.0, 1.0)],
            vec![],
            vec![square(4.0, 4.0, 1.0), needle],
            vec![bad],
        ]);
        let rows: Vec<i64> = vec![0, 1, 2, 3, 0, 2];
        let offsets: Vec<i64> = vec![0, 1, 4, 6];
        let batch = RaggedBatch {
            subjects: left.column(),
            clips: left.column(),
            subject_rows: RowSets {
                rows: &rows[..3],
                offsets: &[0, 1, 2, 3],
            },
            clip_rows: RowSets {
                rows: &rows,
                offsets: &offsets,
            },
        };
        let out = boolean_ragged(BoolOp::Union, &batch, &Options::default(), 1).unwrap();
        // pair 1: rows 1, 2, 3 as the clip: row 3's polygon 0 has the NaN
        assert_eq!(out.errors.len(), 1);
        let error = &out.errors[0];
        assert_eq!((error.pair, error.row), (1, Some(3)));
        assert!(matches!(
            error.error,
            GeomError::InvalidInput { kind: ErrorKind::NonFinite, location, .. }
                if location == Location::ring(1, 0, 0).with_vertex(2)
        ));
        // pair 2: row 2 against rows 0 and 2, row 2's polygon 1 a needle (the clip's
        // polygon 2)
        let dropped: Vec<_> = out
            .dropped
            .iter()
            .map(|d| (d.pair, d.operand, d.row, d.polygon))
            .collect();
        assert_eq!(dropped, [(2, 0, 2, 1), (2, 1, 2, 1)]);
        assert_eq!(out.pair_offsets, [0, 1, 1, 3]);
        assert!(out.grid_units[1].is_nan());
    }

    #[test]
    fn a_row_out_of_range_is_an_input_error() {
        let left = Owned::new(&[vec![square(0.0, 0.0, 1.0)]]);
        let batch = RaggedBatch {
            subjects: left.column(),
            clips: left.column(),
            subject_rows: RowSets {
                rows: &[0],
                offsets: &[0, 1],
            },
            clip_rows: RowSets {
                rows: &[1],
                offsets: &[0, 1],
            },
        };
        let out = boolean_ragged(BoolOp::Union, &batch, &Options::default(), 1);
        assert!(matches!(
            out,
            Err(GeomError::InvalidInput { kind: ErrorKind::Layout, location, reason })
                if location.operand == 1 && reason.contains("row 1")
        ));
    }
}
