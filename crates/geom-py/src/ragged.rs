//! `boolean_ragged`: one operation on a ragged batch of pairs of rows, as numpy buffers
//! in and out, no Python object per pair (see docs/kernel-ffi.md).

use crate::{buffers, compute, parse, to_py_err, PyOperand};
use geom_kernel::{boolean_ragged as kernel_boolean_ragged, BoolOp, Column, Options};
use geom_kernel::{RaggedBatch, RowSets};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A column as it crosses the boundary: an operand's three buffers, then part_offsets.
type PyColumn<'py> = (PyOperand<'py>, PyReadonlyArray1<'py, i64>);

/// A list of row lists: rows, offsets.
type PyRowSets<'py> = (PyReadonlyArray1<'py, i64>, PyReadonlyArray1<'py, i64>);

fn slice<'a>(array: &'a PyReadonlyArray1<'_, i64>, what: &str) -> PyResult<&'a [i64]> {
    array
        .as_slice()
        .map_err(|_| PyValueError::new_err(format!("{what} must be C-contiguous")))
}

/// `op` of every pair of rows: pair `k` is (rows `subject_rows` list `k` of
/// `subjects`, rows `clip_rows` list `k` of `clips`), over `threads` threads.
///
/// Returns `(coords, ring_offsets, polygon_offsets, pair_offsets, grid_units, dropped,
/// errors)`: the answers as one ragged set (pair `k` is polygons
/// `pair_offsets[k]..pair_offsets[k + 1]`), each pair's grid unit (NaN where it
/// failed), the dropped rings as an `(n, 5)` array of (pair, operand, row, polygon in
/// the row, ring), and the failed pairs as `(pair, row or None, exception)`, the
/// exception the one `boolean` raises, its polygon counted within that row.
#[pyfunction]
#[pyo3(signature = (op, subjects, clips, subject_rows, clip_rows, grid_size=None, threads=1))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn boolean_ragged<'py>(
    py: Python<'py>,
    op: &str,
    subjects: PyColumn<'py>,
    clips: PyColumn<'py>,
    subject_rows: PyRowSets<'py>,
    clip_rows: PyRowSets<'py>,
    grid_size: Option<f64>,
    threads: usize,
) -> PyResult<Bound<'py, PyTuple>> {
    let op: BoolOp = parse(op)?;
    let (subject_rings, clip_rings) = (buffers(&subjects.0, "a")?, buffers(&clips.0, "b")?);
    let batch = RaggedBatch {
        subjects: Column {
            rings: subject_rings.view(),
            part_offsets: slice(&subjects.1, "subjects' part_offsets")?,
        },
        clips: Column {
            rings: clip_rings.view(),
            part_offsets: slice(&clips.1, "clips' part_offsets")?,
        },
        subject_rows: RowSets {
            rows: slice(&subject_rows.0, "subject_rows")?,
            offsets: slice(&subject_rows.1, "subject_offsets")?,
        },
        clip_rows: RowSets {
            rows: slice(&clip_rows.0, "clip_rows")?,
            offsets: slice(&clip_rows.1, "clip_offsets")?,
        },
    };
    let options = Options { grid_size };
    let out = compute(py, || kernel_boolean_ragged(op, &batch, &options, threads))
        .map_err(|e| to_py_err(py, e))?;
    let n = out.polygons.coords.len();
    let coords: Bound<'_, PyArray2<f64>> =
        Array2::from_shape_vec((n, 2), out.polygons.coords.into_flattened())
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .into_pyarray(py);
    let dropped: Vec<i64> = out
        .dropped
        .iter()
        .flat_map(|d| [d.pair, d.operand, d.row, d.polygon, d.ring].map(|v| v as i64))
        .collect();
    let dropped = Array2::from_shape_vec((out.dropped.len(), 5), dropped)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py);
    let errors = out
        .errors
        .into_iter()
        .map(|failed| {
            let error = to_py_err(py, failed.error).into_value(py).into_bound(py);
            PyTuple::new(
                py,
                [
                    failed.pair.into_pyobject(py)?.into_any(),
                    failed.row.into_pyobject(py)?.into_any(),
                    error.into_any(),
                ],
            )
        })
        .collect::<PyResult<Vec<_>>>()?;
    PyTuple::new(
        py,
        [
            coords.into_any(),
            out.polygons.ring_offsets.into_pyarray(py).into_any(),
            out.polygons.polygon_offsets.into_pyarray(py).into_any(),
            out.pair_offsets.into_pyarray(py).into_any(),
            out.grid_units.into_pyarray(py).into_any(),
            dropped.into_any(),
            errors.into_pyobject(py)?.into_any(),
        ],
    )
}
