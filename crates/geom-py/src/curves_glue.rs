//! The curve buffers' side of the glue: curves in flat numpy buffers read as
//! `flatten::CurveBuffers`, flattenings written back as numpy arrays, and the call that
//! flattens both operands of a boolean together.

use crate::{compute, parse, to_py_err, PyResultTuple};
use geom_kernel::flatten as curves;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Curves as they cross the boundary: kinds, points (k, 2), point_offsets, arcs (j, 7),
/// ring_offsets.
pub(crate) type PyCurves<'py> = (
    PyReadonlyArray1<'py, u8>,
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray1<'py, i64>,
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray1<'py, i64>,
);

/// Borrowed, GIL-free views of curve buffers, and their ring offsets.
pub(crate) fn curve_buffers<'a>(
    buffers: &'a PyCurves<'_>,
) -> PyResult<(curves::CurveBuffers<'a>, &'a [i64])> {
    let (kinds, points, point_offsets, arcs, ring_offsets) = buffers;
    let contiguous = |what: &str| PyValueError::new_err(format!("{what} must be C-contiguous"));
    let width = |shape: &[usize], what: &str, n: usize| {
        if shape[1] == n {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "{what} must have shape (k, {n}), got {shape:?}"
            )))
        }
    };
    width(points.shape(), "points", 2)?;
    width(arcs.shape(), "arcs", 7)?;
    let (points, _) = points
        .as_slice()
        .map_err(|_| contiguous("points"))?
        .as_chunks::<2>();
    let (arcs, _) = arcs
        .as_slice()
        .map_err(|_| contiguous("arcs"))?
        .as_chunks::<7>();
    let buffers = curves::CurveBuffers {
        kinds: kinds.as_slice().map_err(|_| contiguous("kinds"))?,
        points,
        point_offsets: point_offsets
            .as_slice()
            .map_err(|_| contiguous("point_offsets"))?,
        arcs,
    };
    let rings = ring_offsets
        .as_slice()
        .map_err(|_| contiguous("ring_offsets"))?;
    Ok((buffers, rings))
}

/// The chord placement named `on_curve` or `balanced`.
pub(crate) fn parse_chords(name: &str) -> PyResult<curves::Chords> {
    curves::Chords::parse(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "chords must be 'on_curve' or 'balanced', got {name:?}"
        ))
    })
}

/// A flattening as (coords, ring_offsets, curve, parameter, chords, curves, unsplit,
/// length_bound), then `extra` more of its counts (`coarse`).
pub(crate) fn flattening_tuple(
    py: Python<'_>,
    out: curves::Flattening,
    extra: bool,
) -> PyResult<PyResultTuple<'_>> {
    let n = out.coords.len();
    let coords: Bound<'_, PyArray2<f64>> =
        Array2::from_shape_vec((n, 2), out.coords.into_flattened())
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .into_pyarray(py);
    let mut items = vec![
        coords.into_any(),
        out.ring_offsets.into_pyarray(py).into_any(),
        out.curve.into_pyarray(py).into_any(),
        out.parameter.into_pyarray(py).into_any(),
        out.chords.into_pyobject(py)?.into_any(),
        out.curves.into_pyobject(py)?.into_any(),
        out.unsplit.into_pyobject(py)?.into_any(),
        out.length_bound.into_pyobject(py)?.into_any(),
    ];
    if extra {
        items.push(out.coarse.into_pyobject(py)?.into_any());
    }
    PyTuple::new(py, items)
}

/// Both operands of `op` flattened together, each finely only where the answer's
/// boundary can run; see docs/kernel-ffi.md. An operand is its curves, its fill rule and
/// whether its flattening is wanted (a polygon's edges, as lines, are read for the other
/// operand's decisions only). Returns a flattening tuple per operand, each with
/// `coarse` last. `chords` is `"on_curve"` or `"balanced"`.
#[pyfunction]
#[pyo3(signature = (op, a, fill_a, flatten_a, b, fill_b, flatten_b, tolerance, chords="on_curve"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn flatten_pair<'py>(
    py: Python<'py>,
    op: &str,
    a: PyCurves<'py>,
    fill_a: &str,
    flatten_a: bool,
    b: PyCurves<'py>,
    fill_b: &str,
    flatten_b: bool,
    tolerance: f64,
    chords: &str,
) -> PyResult<(PyResultTuple<'py>, PyResultTuple<'py>)> {
    let op = parse(op)?;
    let chords = parse_chords(chords)?;
    let (fill_a, fill_b) = (parse(fill_a)?, parse(fill_b)?);
    let (buffers_a, rings_a) = curve_buffers(&a)?;
    let (buffers_b, rings_b) = curve_buffers(&b)?;
    let result = compute(py, || {
        let (curves_a, curves_b) = (buffers_a.curves()?, buffers_b.curves()?);
        let operand = |curves, ring_offsets, fill, flatten| curves::PairOperand {
            paths: curves::CurvePaths {
                curves,
                ring_offsets,
            },
            fill,
            flatten,
        };
        let pa = operand(&curves_a[..], rings_a, fill_a, flatten_a);
        let pb = operand(&curves_b[..], rings_b, fill_b, flatten_b);
        curves::flatten_pair_with(op, [&pa, &pb], tolerance, chords)
    });
    let [fa, fb] = result.map_err(|e| to_py_err(py, e))?;
    Ok((
        flattening_tuple(py, fa, true)?,
        flattening_tuple(py, fb, true)?,
    ))
}
