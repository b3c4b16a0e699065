//! Binding of the g2o scanner (`liekit::g2o`), used by `liekit.solve.read_g2o`.

use liekit::g2o::{self, FieldError, LineError, TAGS};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyString, PyTuple};

use crate::text_py::repr;

/// Scans the bytes of a g2o file: returns a dict with, for each fixed-width
/// tag present, `tag -> (lines (k,) int64, ids (k, a) int64, values (k, w)
/// float64, count_error, id_error, value_error)`; for `FIX` lines, `"FIX" ->
/// (lines (k,) int64, ids (n,) int64 flat, counts (k,) int64, empty_error,
/// id_error)`; and `"unknown" -> [(tag, count, first_line), …]` in order of
/// first appearance. Each `*_error` is None or `(line, message)`, the
/// message as `read_g2o` reports it (the first bad line of its kind).
/// Raises `UnicodeDecodeError` (as `bytes.decode("utf-8")`) if the data is
/// not UTF-8. The GIL is released while scanning.
#[pyfunction]
fn g2o_scan<'py>(py: Python<'py>, data: &Bound<'py, PyBytes>) -> PyResult<Bound<'py, PyDict>> {
    let bytes = data.as_bytes();
    let scanned = py.detach(|| g2o::scan(bytes));
    let Ok(s) = scanned else {
        // Python's own decoder raises the error `open(..., encoding="utf-8")` would
        data.call_method1("decode", ("utf-8",))?;
        unreachable!("bytes.decode accepted what from_utf8 refused");
    };
    let out = PyDict::new(py);
    let lines = |l: Vec<u64>| PyArray1::from_vec(py, l.into_iter().map(|x| x as i64).collect());
    for (block, (tag, nids, nvals)) in s.blocks.into_iter().zip(TAGS) {
        let k = block.lines.len();
        if k == 0 {
            continue;
        }
        let count = block.field_count.map(|(line, n)| {
            let want = nids + nvals;
            (
                line,
                format!("{tag} needs {want} fields after the tag, got {n}"),
            )
        });
        let item = (
            lines(block.lines),
            PyArray1::from_vec(py, block.ids).reshape([k, nids])?,
            PyArray1::from_vec(py, block.values).reshape([k, nvals])?,
            count,
            message(py, tag, block.id_error),
            message(py, tag, block.value_error),
        );
        out.set_item(tag, item)?;
    }
    let fix = s.fix;
    if !fix.lines.is_empty() {
        let empty = fix
            .empty
            .map(|line| (line, "FIX needs at least one vertex id".to_string()));
        let counts = PyArray1::from_vec(py, fix.counts.iter().map(|&c| c as i64).collect());
        let item = (
            lines(fix.lines),
            PyArray1::from_vec(py, fix.ids),
            counts,
            empty,
            message(py, "FIX", fix.id_error),
        );
        out.set_item("FIX", item)?;
    }
    let unknown = PyList::empty(py);
    for u in s.unknown {
        unknown.append(PyTuple::new(
            py,
            [
                PyString::new(py, &u.tag).into_any(),
                u.count.into_pyobject(py)?.into_any(),
                u.first_line.into_pyobject(py)?.into_any(),
            ],
        )?)?;
    }
    out.set_item("unknown", unknown)?;
    Ok(out)
}

/// `(line, message)` of a field's problem, worded as `read_g2o` reports it.
fn message(py: Python<'_>, tag: &str, e: Option<LineError>) -> Option<(u64, String)> {
    let e = e?;
    let what = match e.kind {
        FieldError::NotAnInteger(tok) => {
            format!("{tag}: vertex id {} is not an integer", repr(py, &tok))
        }
        FieldError::OutOfRange => format!("{tag}: a vertex id is out of range"),
        FieldError::NotANumber(tok) => format!("{tag}: {} is not a number", repr(py, &tok)),
        FieldError::NonFinite => format!("{tag}: non-finite number"),
    };
    Some((e.line, what))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(g2o_scan, m)?)?;
    Ok(())
}
