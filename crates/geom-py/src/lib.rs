//! PyO3 glue for `geom._kernel`: numpy buffers in and out, the GIL released while the
//! kernel computes, kernel errors turned into `geom.errors` exceptions, and panics caught
//! so none crosses the FFI. No geometry is decided here.

mod curves_glue;

use curves_glue::{curve_buffers, flattening_tuple};
use geom_kernel::flatten as curves;
mod ragged;

use geom_kernel::{
    boolean_many as kernel_boolean_many, boolean_pairs as kernel_boolean_pairs, caught,
    union_all as kernel_union_all, validate_with as kernel_validate, with_threads, BoolOp,
    ErrorKind, FillRule, GeomError, IntervalList, Operand, Options, Output, Pair, RingsView,
    ValidateOptions,
};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// An operand as it crosses the boundary: coords (n, 2), ring_offsets, polygon_offsets.
pub(crate) type PyOperand<'py> = (
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray1<'py, i64>,
    PyReadonlyArray1<'py, i64>,
);

/// Borrowed, GIL-free views of one operand's buffers.
pub(crate) struct Buffers<'a> {
    coords: &'a [[f64; 2]],
    ring_offsets: &'a [i64],
    polygon_offsets: &'a [i64],
}

pub(crate) fn buffers<'a>(op: &'a PyOperand<'_>, name: &str) -> PyResult<Buffers<'a>> {
    let (coords, rings, polys) = op;
    let shape = coords.shape();
    if shape[1] != 2 {
        return Err(PyValueError::new_err(format!(
            "operand {name}: coordinates must have shape (n, 2), got {shape:?}"
        )));
    }
    let contiguous =
        |what: &str| PyValueError::new_err(format!("operand {name}: {what} must be C-contiguous"));
    let flat = coords.as_slice().map_err(|_| contiguous("coordinates"))?;
    let (pairs, _) = flat.as_chunks::<2>();
    Ok(Buffers {
        coords: pairs,
        ring_offsets: rings.as_slice().map_err(|_| contiguous("ring_offsets"))?,
        polygon_offsets: polys
            .as_slice()
            .map_err(|_| contiguous("polygon_offsets"))?,
    })
}

impl Buffers<'_> {
    pub(crate) fn view(&self) -> RingsView<'_> {
        RingsView {
            coords: self.coords,
            ring_offsets: self.ring_offsets,
            polygon_offsets: self.polygon_offsets,
        }
    }
}

pub(crate) fn parse<T: std::str::FromStr<Err = String>>(s: &str) -> PyResult<T> {
    s.parse().map_err(PyValueError::new_err)
}

fn fill(rule: Option<&str>) -> PyResult<Option<FillRule>> {
    rule.map(parse).transpose()
}

/// A kernel error as a `geom.errors` exception. Bad input crosses as fields (kind, the
/// operand's position, polygon, ring, vertex) and the bare reason: `geom.errors` names
/// the operand and formats the message, so no text is composed here.
pub(crate) fn to_py_err(py: Python<'_>, err: GeomError) -> PyErr {
    let errors = match py.import("geom.errors") {
        Ok(m) => m,
        Err(e) => return e,
    };
    let build = || -> PyResult<PyErr> {
        match err {
            GeomError::InvalidInput {
                kind,
                location,
                reason,
            } => {
                let kwargs = PyDict::new(py);
                kwargs.set_item("kind", kind.name())?;
                if kind != ErrorKind::GridSize {
                    // a grid_size problem is the call's, not an operand's
                    kwargs.set_item("operand", location.operand)?;
                }
                for (key, value) in location.indices() {
                    kwargs.set_item(key, value)?;
                }
                let cls = errors.getattr("InvalidGeometryError")?;
                Ok(PyErr::from_value(cls.call((reason,), Some(&kwargs))?))
            }
            GeomError::Internal(msg) => {
                let cls = errors.getattr("KernelError")?;
                Ok(PyErr::from_value(
                    cls.call1((format!("internal kernel error: {msg}"),))?,
                ))
            }
        }
    };
    build().unwrap_or_else(|e| e)
}

type PyResultTuple<'py> = Bound<'py, PyTuple>;

fn to_py(py: Python<'_>, out: Output) -> PyResult<PyResultTuple<'_>> {
    let n = out.polygons.coords.len();
    // The same buffer as n x 2 doubles: no copy.
    let flat: Vec<f64> = out.polygons.coords.into_flattened();
    let coords: Bound<'_, PyArray2<f64>> = Array2::from_shape_vec((n, 2), flat)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py);
    let rings: Bound<'_, PyArray1<i64>> = out.polygons.ring_offsets.into_pyarray(py);
    let polys: Bound<'_, PyArray1<i64>> = out.polygons.polygon_offsets.into_pyarray(py);
    let degenerate: Vec<(usize, usize, usize)> = out
        .degenerate
        .iter()
        .map(|l| (l.operand, l.polygon.unwrap_or(0), l.ring.unwrap_or(0)))
        .collect();
    PyTuple::new(
        py,
        [
            coords.into_any(),
            rings.into_any(),
            polys.into_any(),
            out.grid_unit.into_pyobject(py)?.into_any(),
            degenerate.into_pyobject(py)?.into_any(),
        ],
    )
}

/// Runs `f` without the GIL; a panic becomes an internal error instead of unwinding
/// into Python.
pub(crate) fn compute<T, F>(py: Python<'_>, f: F) -> Result<T, GeomError>
where
    T: Send,
    F: FnOnce() -> Result<T, GeomError> + Send,
{
    py.detach(|| caught(f))
}

/// `op(a, b)` on flat numpy buffers; see docs/kernel-ffi.md.
#[pyfunction]
#[pyo3(signature = (op, a, b, fill_a=None, fill_b=None, grid_size=None, threads=1))]
#[allow(clippy::too_many_arguments)]
fn boolean<'py>(
    py: Python<'py>,
    op: &str,
    a: PyOperand<'py>,
    b: PyOperand<'py>,
    fill_a: Option<&str>,
    fill_b: Option<&str>,
    grid_size: Option<f64>,
    threads: usize,
) -> PyResult<PyResultTuple<'py>> {
    // One operation is the many-operation call with a list of one.
    let ops = vec![op.to_string()];
    let mut outs = boolean_many(py, ops, a, b, fill_a, fill_b, grid_size, threads)?;
    outs.pop()
        .ok_or_else(|| PyValueError::new_err("the kernel returned no result"))
}

/// Several operations on one pair of operands, sharing their common work; see
/// docs/kernel-ffi.md.
#[pyfunction]
#[pyo3(signature = (ops, a, b, fill_a=None, fill_b=None, grid_size=None, threads=1))]
#[allow(clippy::too_many_arguments)]
fn boolean_many<'py>(
    py: Python<'py>,
    ops: Vec<String>,
    a: PyOperand<'py>,
    b: PyOperand<'py>,
    fill_a: Option<&str>,
    fill_b: Option<&str>,
    grid_size: Option<f64>,
    threads: usize,
) -> PyResult<Vec<PyResultTuple<'py>>> {
    let ops: Vec<BoolOp> = ops.iter().map(|s| parse(s)).collect::<PyResult<_>>()?;
    let (fa, fb) = (fill(fill_a)?, fill(fill_b)?);
    let (ba, bb) = (buffers(&a, "a")?, buffers(&b, "b")?);
    let options = Options { grid_size };
    let result = compute(py, || {
        let subject = Operand::new(ba.view()).with_fill(fa);
        let clip = Operand::new(bb.view()).with_fill(fb);
        with_threads(threads, || {
            kernel_boolean_many(&ops, &subject, &clip, &options)
        })
    });
    match result {
        Ok(outs) => outs.into_iter().map(|out| to_py(py, out)).collect(),
        Err(e) => Err(to_py_err(py, e)),
    }
}

/// One operation on every pair `(a, b)`, over `threads` threads; see docs/kernel-ffi.md.
/// One entry per pair, in order: the result tuple of `boolean`, or the exception that
/// `boolean` would raise for that pair alone (returned, not raised, so that the caller
/// says which pair it is and the other pairs' answers are kept).
#[pyfunction]
#[pyo3(signature = (op, pairs, fills, grid_size=None, threads=1))]
fn boolean_pairs<'py>(
    py: Python<'py>,
    op: &str,
    pairs: Vec<(PyOperand<'py>, PyOperand<'py>)>,
    fills: Vec<(Option<String>, Option<String>)>,
    grid_size: Option<f64>,
    threads: usize,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    if fills.len() != pairs.len() {
        return Err(PyValueError::new_err(format!(
            "{} pairs but {} fill rule pairs",
            pairs.len(),
            fills.len()
        )));
    }
    let op: BoolOp = parse(op)?;
    let fills = fills
        .iter()
        .map(|(fa, fb)| Ok((fill(fa.as_deref())?, fill(fb.as_deref())?)))
        .collect::<PyResult<Vec<_>>>()?;
    let bufs = pairs
        .iter()
        .map(|(a, b)| Ok((buffers(a, "a")?, buffers(b, "b")?)))
        .collect::<PyResult<Vec<_>>>()?;
    let options = Options { grid_size };
    let results = py.detach(|| {
        let pairs: Vec<Pair<'_>> = bufs
            .iter()
            .zip(&fills)
            .map(|((a, b), &(fa, fb))| Pair {
                subject: Operand::new(a.view()).with_fill(fa),
                clip: Operand::new(b.view()).with_fill(fb),
            })
            .collect();
        kernel_boolean_pairs(op, &pairs, &options, threads)
    });
    results
        .into_iter()
        .map(|result| match result {
            Ok(out) => Ok(to_py(py, out)?.into_any()),
            Err(e) => Ok(to_py_err(py, e).into_value(py).into_bound(py).into_any()),
        })
        .collect()
}

/// The union of all operands on flat numpy buffers; see docs/kernel-ffi.md.
#[pyfunction]
#[pyo3(signature = (operands, fill_rules, grid_size=None, threads=1))]
fn union_all<'py>(
    py: Python<'py>,
    operands: Vec<PyOperand<'py>>,
    fill_rules: Vec<Option<String>>,
    grid_size: Option<f64>,
    threads: usize,
) -> PyResult<PyResultTuple<'py>> {
    if fill_rules.len() != operands.len() {
        return Err(PyValueError::new_err(format!(
            "{} operands but {} fill rules",
            operands.len(),
            fill_rules.len()
        )));
    }
    let fills = fill_rules
        .iter()
        .map(|f| fill(f.as_deref()))
        .collect::<PyResult<Vec<_>>>()?;
    let bufs = operands
        .iter()
        .enumerate()
        .map(|(i, o)| buffers(o, &format!("shapes[{i}]")))
        .collect::<PyResult<Vec<_>>>()?;
    let options = Options { grid_size };
    let result = compute(py, || {
        let ops: Vec<Operand<'_>> = bufs
            .iter()
            .zip(&fills)
            .map(|(b, &f)| Operand::new(b.view()).with_fill(f))
            .collect();
        with_threads(threads, || kernel_union_all(&ops, &options))
    });
    match result {
        Ok(out) => to_py(py, out),
        Err(e) => Err(to_py_err(py, e)),
    }
}

/// Interval-list booleans on half-open `[start, end)` intervals; see docs/kernel-ffi.md.
#[pyfunction]
#[pyo3(signature = (op, a, b=None, bounds=None))]
fn intervals<'py>(
    py: Python<'py>,
    op: &str,
    a: PyReadonlyArray2<'py, f64>,
    b: Option<PyReadonlyArray2<'py, f64>>,
    bounds: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let list = |arr: &PyReadonlyArray2<'py, f64>, name: &str| -> PyResult<IntervalList<f64>> {
        let view = arr.as_array();
        if view.ncols() != 2 {
            return Err(PyValueError::new_err(format!(
                "{name} must have shape (k, 2)"
            )));
        }
        if view.iter().any(|v| v.is_nan()) {
            return Err(PyValueError::new_err(format!("{name} contains NaN")));
        }
        Ok(IntervalList::new(
            view.rows().into_iter().map(|r| (r[0], r[1])),
        ))
    };
    let a = list(&a, "a")?;
    let need_b = || -> PyResult<IntervalList<f64>> {
        match &b {
            Some(b) => list(b, "b"),
            None => Err(PyValueError::new_err(format!(
                "{op} needs a second interval list"
            ))),
        }
    };
    let out = match op {
        "negation" => {
            let (lo, hi) = bounds.ok_or_else(|| PyValueError::new_err("negation needs bounds"))?;
            if lo.is_nan() || hi.is_nan() {
                return Err(PyValueError::new_err("bounds must not be NaN"));
            }
            a.negation((lo, hi))
        }
        "intersection" => a.intersection(&need_b()?),
        "union" => a.union(&need_b()?),
        "difference" => a.difference(&need_b()?),
        _ => {
            return Err(PyValueError::new_err(format!(
                "unknown interval operation {op:?}: expected negation, intersection, union or difference"
            )))
        }
    };
    let spans = out.spans();
    let flat: Vec<f64> = spans.iter().flat_map(|&(s, e)| [s, e]).collect();
    Ok(Array2::from_shape_vec((spans.len(), 2), flat)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py))
}

/// One validity problem as it crosses back: (kind, polygon, ring, vertex, point, reason),
/// the kind by its snake-case name (`ProblemKind::name`).
type PyProblem = (
    &'static str,
    usize,
    Option<usize>,
    Option<usize>,
    Option<(f64, f64)>,
    String,
);

/// Every reason an operand is not a valid multi-polygon, at most `max_problems` of them,
/// and how many more there were.
#[pyfunction]
#[pyo3(signature = (a, rfc7946=false, closed=false, max_problems=None))]
fn validate<'py>(
    py: Python<'py>,
    a: PyOperand<'py>,
    rfc7946: bool,
    closed: bool,
    max_problems: Option<usize>,
) -> PyResult<(Vec<PyProblem>, usize)> {
    let buffers = buffers(&a, "a")?;
    let options = ValidateOptions {
        rfc7946,
        closed,
        max_problems,
    };
    let result = compute(py, || kernel_validate(&buffers.view(), &options));
    match result {
        Ok(report) => Ok((
            report
                .problems
                .into_iter()
                .map(|p| {
                    let point = p.point.map(|[x, y]| (x, y));
                    (p.kind.name(), p.polygon, p.ring, p.vertex, point, p.reason)
                })
                .collect(),
            report.more,
        )),
        Err(e) => Err(to_py_err(py, e)),
    }
}

/// Every curve of some closed paths flattened in one call; see docs/kernel-ffi.md.
/// Returns (coords, ring_offsets, curve, parameter, chords, curves, unsplit,
/// length_bound). `chords` is `"on_curve"` or `"balanced"`.
#[pyfunction]
#[pyo3(signature = (kinds, points, point_offsets, arcs, ring_offsets, tolerance, region=None, chords="on_curve"))]
#[allow(clippy::too_many_arguments)]
fn flatten<'py>(
    py: Python<'py>,
    kinds: PyReadonlyArray1<'py, u8>,
    points: PyReadonlyArray2<'py, f64>,
    point_offsets: PyReadonlyArray1<'py, i64>,
    arcs: PyReadonlyArray2<'py, f64>,
    ring_offsets: PyReadonlyArray1<'py, i64>,
    tolerance: f64,
    region: Option<(f64, f64, f64, f64)>,
    chords: &str,
) -> PyResult<PyResultTuple<'py>> {
    let chords = curves_glue::parse_chords(chords)?;
    let buffers = (kinds, points, point_offsets, arcs, ring_offsets);
    let (buffers, rings) = curve_buffers(&buffers)?;
    let region = region.map(|(xmin, ymin, xmax, ymax)| curves::Region {
        xmin,
        ymin,
        xmax,
        ymax,
    });
    let result = compute(py, || {
        let curves = buffers.curves()?;
        let paths = curves::CurvePaths {
            curves: &curves,
            ring_offsets: rings,
        };
        curves::flatten_with(&paths, tolerance, region, chords)
    });
    flattening_tuple(py, result.map_err(|e| to_py_err(py, e))?, false)
}

#[pymodule]
fn _kernel(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(boolean, m)?)?;
    m.add_function(wrap_pyfunction!(boolean_many, m)?)?;
    m.add_function(wrap_pyfunction!(boolean_pairs, m)?)?;
    m.add_function(wrap_pyfunction!(ragged::boolean_ragged, m)?)?;
    m.add_function(wrap_pyfunction!(union_all, m)?)?;
    m.add_function(wrap_pyfunction!(intervals, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(flatten, m)?)?;
    m.add_function(wrap_pyfunction!(curves_glue::flatten_pair, m)?)?;
    m.add("GRID_BITS", geom_kernel::grid::GRID_BITS)?;
    Ok(())
}

/// The kernel allocates and frees large flat buffers in every call; glibc's allocator
/// hands big blocks back to the OS and takes the page faults again on the next call.
/// mimalloc keeps them, which on large inputs saves a sizeable share of the run time.
/// Built with `no_thp`: with transparent huge pages every fresh 2 MiB region is zeroed
/// whole on first touch — `perf` showed `clear_page_erms` at 35–40% of a union of two
/// 10^6-vertex circles (108 ms without, 292 ms with), and the peak memory of a
/// 10^4-vertex case went from 8 to 19 MiB (`python -m benchmarks.measure geom
/// coastlines 10000 union`).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;
