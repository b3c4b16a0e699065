//! Binding of the sparse pose-graph solver (`liekit-solve`): `_core.pgo_solve`.
//!
//! Thin: validates shapes and values, converts the NumPy arrays into the
//! solver's [`Problem`], runs [`liekit_solve::solve`] with the GIL released
//! and returns the optimized parameters and the per-iteration history.

use liekit::lie::Array;
use liekit::{LieGroup, Se2, Se3, So2, So3};
use liekit_solve::{solve, Method, Options, Problem, Robust};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

fn err(msg: String) -> PyErr {
    PyValueError::new_err(msg)
}

/// Rows of a `(rows, cols)` array, checked.
fn rows2(
    a: &PyReadonlyArray2<'_, f64>,
    name: &str,
    nrows: Option<usize>,
    cols: usize,
) -> PyResult<Vec<f64>> {
    let v = a.as_array();
    let s = v.shape();
    if s[1] != cols || nrows.is_some_and(|n| n != s[0]) {
        let want = nrows.map_or("n".to_string(), |n| n.to_string());
        return Err(err(format!(
            "{name} must have shape ({want}, {cols}), got ({}, {})",
            s[0], s[1]
        )));
    }
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(err(format!("{name} row {} is not finite", k / cols.max(1))));
    }
    Ok(v.iter().copied().collect())
}

fn mats3(a: &PyReadonlyArray3<'_, f64>, name: &str, n: usize, d: usize) -> PyResult<Vec<f64>> {
    let v = a.as_array();
    let s = v.shape();
    if s != [n, d, d] {
        return Err(err(format!(
            "{name} must have shape ({n}, {d}, {d}), got {s:?}"
        )));
    }
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(err(format!("{name}[{}] is not finite", k / (d * d))));
    }
    // symmetrized: the cost eᵀΩe only sees (Ω + Ωᵀ)/2
    let mut out: Vec<f64> = v.iter().copied().collect();
    for m in out.chunks_exact_mut(d * d) {
        for r in 0..d {
            for c in r + 1..d {
                let x = 0.5 * (m[r * d + c] + m[c * d + r]);
                m[r * d + c] = x;
                m[c * d + r] = x;
            }
        }
    }
    Ok(out)
}

fn elements<G: LieGroup<Scalar = f64>>(p: &[f64], name: &str) -> PyResult<Vec<G>> {
    p.chunks_exact(G::PARAMS)
        .enumerate()
        .map(|(k, row)| {
            G::from_params(G::Params::from_slice(row)).map_err(|e| err(format!("{name}[{k}] {e}")))
        })
        .collect()
}

fn indices(a: &PyReadonlyArray1<'_, i64>, name: &str, n: usize) -> PyResult<Vec<usize>> {
    a.as_array()
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            if i < 0 || i as usize >= n {
                Err(err(format!(
                    "{name}[{k}] = {i} is out of range for {n} variables"
                )))
            } else {
                Ok(i as usize)
            }
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn run<'py, G>(
    py: Python<'py>,
    x0: &PyReadonlyArray2<'py, f64>,
    fixed: &PyReadonlyArray1<'py, bool>,
    edges: &PyReadonlyArray2<'py, i64>,
    z: &PyReadonlyArray2<'py, f64>,
    info: &PyReadonlyArray3<'py, f64>,
    prior_index: &PyReadonlyArray1<'py, i64>,
    prior_z: &PyReadonlyArray2<'py, f64>,
    prior_info: &PyReadonlyArray3<'py, f64>,
    opt: Options,
) -> PyResult<Bound<'py, PyTuple>>
where
    G: LieGroup<Scalar = f64> + Send + Sync,
    G::Jacobian: Send + Sync,
    G::Tangent: Send + Sync,
{
    let (np, d) = (G::PARAMS, G::DOF);
    let xv = rows2(x0, "x0", None, np)?;
    let n = xv.len() / np;
    let fixed_v: Vec<bool> = fixed.as_array().iter().copied().collect();
    if fixed_v.len() != n {
        return Err(err(format!(
            "fixed must have shape ({n},), got ({},)",
            fixed_v.len()
        )));
    }
    let ev = edges.as_array();
    if ev.shape()[1] != 2 {
        return Err(err(format!(
            "edges must have shape (m, 2), got {:?}",
            ev.shape()
        )));
    }
    let m = ev.shape()[0];
    let mut e = Vec::with_capacity(m);
    for k in 0..m {
        let (i, j) = (ev[[k, 0]], ev[[k, 1]]);
        if i < 0 || j < 0 || i as usize >= n || j as usize >= n {
            return Err(err(format!(
                "edges[{k}] = ({i}, {j}) is out of range for {n} variables"
            )));
        }
        e.push((i as usize, j as usize));
    }
    let zv = rows2(z, "z", Some(m), np)?;
    let iv = mats3(info, "info", m, d)?;
    let pi = indices(prior_index, "prior_index", n)?;
    let k = pi.len();
    let pz = rows2(prior_z, "prior_z", Some(k), np)?;
    let piv = mats3(prior_info, "prior_info", k, d)?;
    let p = Problem::<G> {
        x0: elements::<G>(&xv, "x0")?,
        fixed: fixed_v,
        edges: e,
        z: elements::<G>(&zv, "z")?,
        info: iv.chunks_exact(d * d).map(G::Jacobian::copy_from).collect(),
        prior_index: pi,
        prior_z: elements::<G>(&pz, "prior_z")?,
        prior_info: piv
            .chunks_exact(d * d)
            .map(G::Jacobian::copy_from)
            .collect(),
    };
    let sol = py.detach(|| solve(&p, &opt)).map_err(|e| err(e.0))?;
    let mut xo = Vec::with_capacity(n * np);
    for xk in &sol.x {
        xo.extend_from_slice(xk.params().as_ref());
    }
    let x = PyArray1::from_vec(py, xo).reshape([n, np])?;
    let h = sol.history;
    let dict = PyDict::new(py);
    let iters: Vec<i64> = h.iteration.iter().map(|v| *v as i64).collect();
    dict.set_item("iteration", PyArray1::from_vec(py, iters))?;
    dict.set_item("cost", PyArray1::from_vec(py, h.cost))?;
    dict.set_item("step_norm", PyArray1::from_vec(py, h.step_norm))?;
    dict.set_item("damping", PyArray1::from_vec(py, h.damping))?;
    dict.set_item("time", PyArray1::from_vec(py, h.time))?;
    dict.set_item("linearize_time", PyArray1::from_vec(py, h.linearize_time))?;
    dict.set_item("factorize_time", PyArray1::from_vec(py, h.factorize_time))?;
    // whether a stopping rule was met (not the iteration limit, nor a damping
    // or trust radius beyond its bound): the solver's own verdict
    dict.set_item("converged", sol.converged)?;
    PyTuple::new(py, [x.into_any(), dict.into_any()])
}

/// Optimizes a pose graph: between factors `e = Log(Z⁻¹ Xi⁻¹ Xj)` and
/// priors `e = Log(Z⁻¹ Xi)`, cost `Σ ρ(eᵀΩe)`, on the group `gid`. Returns
/// `(x (n, P) float64, history dict)` (see `liekit-solve`'s docs). Bad input
/// is a `ValueError` naming the array and the row. The GIL is released
/// while solving.
#[pyfunction]
#[pyo3(signature = (gid, x0, fixed, edges, z, info, prior_index, prior_z, prior_info, method, max_iterations, rel_tol, abs_tol, robust, robust_delta, verbose))]
#[allow(clippy::too_many_arguments)]
fn pgo_solve<'py>(
    py: Python<'py>,
    gid: u8,
    x0: PyReadonlyArray2<'py, f64>,
    fixed: PyReadonlyArray1<'py, bool>,
    edges: PyReadonlyArray2<'py, i64>,
    z: PyReadonlyArray2<'py, f64>,
    info: PyReadonlyArray3<'py, f64>,
    prior_index: PyReadonlyArray1<'py, i64>,
    prior_z: PyReadonlyArray2<'py, f64>,
    prior_info: PyReadonlyArray3<'py, f64>,
    method: &str,
    max_iterations: usize,
    rel_tol: f64,
    abs_tol: f64,
    robust: &str,
    robust_delta: f64,
    verbose: bool,
) -> PyResult<Bound<'py, PyTuple>> {
    let method = Method::parse(method).ok_or_else(|| {
        err(format!(
            "method must be 'lm', 'gn' or 'dogleg', got {method:?}"
        ))
    })?;
    if !(rel_tol >= 0.0 && abs_tol >= 0.0) {
        return Err(err(format!(
            "rel_tol and abs_tol must be >= 0, got {rel_tol} and {abs_tol}"
        )));
    }
    let robust = match robust {
        "none" => Robust::None,
        "huber" | "cauchy" if !(robust_delta > 0.0 && robust_delta.is_finite()) => {
            return Err(err(format!(
                "robust_delta must be positive and finite, got {robust_delta}"
            )))
        }
        "huber" => Robust::Huber(robust_delta),
        "cauchy" => Robust::Cauchy(robust_delta),
        other => {
            return Err(err(format!(
                "robust must be 'none', 'huber' or 'cauchy', got {other:?}"
            )))
        }
    };
    let opt = Options {
        method,
        max_iterations,
        rel_tol,
        abs_tol,
        robust,
        verbose,
        ..Default::default()
    };
    macro_rules! go {
        ($G:ty) => {
            run::<$G>(
                py,
                &x0,
                &fixed,
                &edges,
                &z,
                &info,
                &prior_index,
                &prior_z,
                &prior_info,
                opt,
            )
        };
    }
    match gid {
        0 => go!(So2<f64>),
        1 => go!(Se2<f64>),
        2 => go!(So3<f64>),
        3 => go!(Se3<f64>),
        _ => Err(err(format!("unknown group id {gid}"))),
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(pgo_solve, m)?)?;
    Ok(())
}
