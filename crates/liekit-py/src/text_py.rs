//! Binding of the numeric text-table parser (`liekit::text`), used by the
//! trajectory readers (`liekit.trajectory._io`).

use liekit::text::{self, ErrorKind, Options};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};

/// Parses `data` (the bytes of a text file) into rows of `ncols` numbers:
/// returns `(values (n, ncols) float64, lines (n,) int64, ints (n,) int64 or
/// None)`, `lines` the 1-based line number of each row, `ints` the exact
/// integer first column with `int_first`. A bad line is a `ValueError`
/// `"LINE: what is wrong"` (the first bad line). The GIL is released while
/// parsing.
#[pyfunction]
#[pyo3(signature = (data, ncols, commas, at_least=false, int_first=false))]
fn parse_table<'py>(
    py: Python<'py>,
    data: &[u8],
    ncols: usize,
    commas: bool,
    at_least: bool,
    int_first: bool,
) -> PyResult<Bound<'py, PyTuple>> {
    if ncols == 0 {
        return Err(PyValueError::new_err("ncols must be at least 1"));
    }
    let opt = Options {
        ncols,
        commas,
        at_least,
        int_first,
    };
    let parsed = py.detach(|| text::parse_table(data, &opt));
    let t = parsed.map_err(|e| {
        let what = match e.kind {
            ErrorKind::FieldCount { found } => {
                let need = if at_least { "at least " } else { "" };
                format!("expected {need}{ncols} numbers, got {found}")
            }
            ErrorKind::NotANumber(tok) => format!("could not parse {} as a number", repr(py, &tok)),
            ErrorKind::NotAnInteger(tok) => {
                format!("could not parse {} as an integer", repr(py, &tok))
            }
            ErrorKind::NonFinite => "a number is NaN or infinite".to_string(),
        };
        PyValueError::new_err(format!("{}: {what}", e.line))
    })?;
    let n = t.lines.len();
    let values = PyArray1::from_vec(py, t.values).reshape([n, ncols])?;
    let lines = PyArray1::from_vec(py, t.lines.into_iter().map(|l| l as i64).collect());
    let ints = if int_first {
        PyArray1::from_vec(py, t.ints).into_any()
    } else {
        py.None().into_bound(py)
    };
    PyTuple::new(py, [values.into_any(), lines.into_any(), ints])
}

/// Python's `repr` of a token (as the messages of the slow path printed it;
/// the g2o reader's messages too).
pub(crate) fn repr(py: Python<'_>, s: &str) -> String {
    PyString::new(py, s)
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| format!("{s:?}"))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(parse_table, m)?)?;
    Ok(())
}
