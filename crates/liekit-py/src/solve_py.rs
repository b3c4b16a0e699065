//! Binding of the sparse pose-graph solver (`liekit-solve`): `_core.pgo_solve`.
//!
//! Thin: validates shapes and values, converts the NumPy arrays into the
//! solver's [`Problem`], runs [`liekit_solve::solve_with`] with the GIL
//! released and returns the optimized parameters and the per-iteration
//! history. Custom factor sets and the progress callback are Python callables:
//! the solver calls them from its thread, each call taking the GIL back
//! (`Python::attach`); a Python exception raised in one stops the solve and is
//! re-raised as it was.

use liekit::lie::Array;
use liekit::{LieGroup, Se2, Se3, So2, So3};
use std::sync::Mutex;

use liekit_solve::{
    solve_with, CustomFactors, History, Method, Options, Problem, Robust, SolveError, Vectors,
};
use numpy::{
    PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3,
    PyReadonlyArrayDyn,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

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

/// Stores the first Python exception of a callback; the solver gets a
/// placeholder error that stops it.
fn keep(failure: &Mutex<Option<PyErr>>, e: PyErr) -> SolveError {
    let mut f = failure.lock().unwrap();
    if f.is_none() {
        *f = Some(e);
    }
    SolveError("a Python callback raised".into())
}

fn parse_robust(robust: &str, delta: f64, what: &str) -> PyResult<Robust> {
    match robust {
        "none" => Ok(Robust::None),
        "huber" | "cauchy" if !(delta > 0.0 && delta.is_finite()) => Err(err(format!(
            "{what}robust_delta must be positive and finite, got {delta}"
        ))),
        "huber" => Ok(Robust::Huber(delta)),
        "cauchy" => Ok(Robust::Cauchy(delta)),
        other => Err(err(format!(
            "{what}robust must be 'none', 'huber' or 'cauchy', got {other:?}"
        ))),
    }
}

/// One custom factor set as given by Python:
/// `(vars int64 (n, arity), dim, info float64 (n, dim, dim) | None, robust, robust_delta, fn)`,
/// `fn(poses float64 (np, P), vectors float64 (Σ,), jacobians: bool) ->
/// (residuals float64 (n·dim) , jacobians float64 (n·dim·Σdof) | None)`, both
/// C-contiguous (any shape of that size).
struct CustomSpec {
    vars: Vec<usize>,
    arity: usize,
    dim: usize,
    info: Vec<f64>,
    robust: Robust,
    func: Py<PyAny>,
}

impl CustomSpec {
    fn parse(si: usize, t: &Bound<'_, PyAny>) -> PyResult<CustomSpec> {
        let what = format!("custom factor set {si}: ");
        let t = t
            .cast::<PyTuple>()
            .map_err(|_| err(format!("{what}expected a tuple")))?;
        if t.len() != 6 {
            return Err(err(format!("{what}expected 6 fields, got {}", t.len())));
        }
        let vars: PyReadonlyArray2<'_, i64> = t.get_item(0)?.extract()?;
        let va = vars.as_array();
        let (n, arity) = (va.shape()[0], va.shape()[1]);
        let mut vv = Vec::with_capacity(n * arity);
        for &k in va.iter() {
            if k < 0 {
                return Err(err(format!("{what}negative variable index {k}")));
            }
            vv.push(k as usize);
        }
        let dim: usize = t.get_item(1)?.extract()?;
        let info_obj = t.get_item(2)?;
        let info = if info_obj.is_none() {
            Vec::new()
        } else {
            let a: PyReadonlyArray3<'_, f64> = info_obj.extract()?;
            mats3(&a, &format!("{what}info"), n, dim)?
        };
        let robust_s: String = t.get_item(3)?.extract()?;
        let delta: f64 = t.get_item(4)?.extract()?;
        let robust = parse_robust(&robust_s, delta, &what)?;
        let func = t.get_item(5)?.unbind();
        Ok(CustomSpec {
            vars: vv,
            arity,
            dim,
            info,
            robust,
            func,
        })
    }

    /// The solver's set: `evaluate` calls `func` and copies its outputs into
    /// the buffers the solver hands it (sized by the solver, which validates
    /// the set's variables and slot dimensions first: `validate_custom`).
    fn into_set<'a, G: LieGroup<Scalar = f64>>(
        self,
        si: usize,
        failure: &'a Mutex<Option<PyErr>>,
    ) -> CustomFactors<'a, G> {
        let func = self.func;
        let evaluate = move |x: &[G], v: &[f64], res: &mut [f64], jac: Option<&mut [f64]>| {
            Python::attach(|py| {
                let r = (|| -> PyResult<()> {
                    let mut xp = Vec::with_capacity(x.len() * G::PARAMS);
                    for xk in x {
                        xp.extend_from_slice(xk.params().as_ref());
                    }
                    let xa = PyArray1::from_vec(py, xp).reshape([x.len(), G::PARAMS])?;
                    let va = PyArray1::from_slice(py, v);
                    let out = func.call1(py, (xa, va, jac.is_some()))?;
                    let out = out.bind(py);
                    let t = out.cast::<PyTuple>().map_err(|_| {
                        err(format!(
                            "custom factor set {si}: the function must return (residuals, jacobians)"
                        ))
                    })?;
                    let copy = |item: Bound<'_, PyAny>, what: &str, dst: &mut [f64]| {
                        let want = dst.len();
                        let a: PyReadonlyArrayDyn<'_, f64> = item.extract()?;
                        let sl = a.as_slice().map_err(|_| {
                            err(format!(
                                "custom factor set {si}: {what} must be C-contiguous"
                            ))
                        })?;
                        if sl.len() != want {
                            return Err(err(format!(
                                "custom factor set {si}: {what} has {} values, expected {want}",
                                sl.len()
                            )));
                        }
                        dst.copy_from_slice(sl);
                        Ok(())
                    };
                    copy(t.get_item(0)?, "residuals", res)?;
                    if let Some(j) = jac {
                        copy(t.get_item(1)?, "jacobians", j)?;
                    }
                    Ok(())
                })();
                r.map_err(|e| keep(failure, e))
            })
        };
        CustomFactors {
            vars: self.vars,
            arity: self.arity,
            dim: self.dim,
            info: self.info,
            robust: self.robust,
            evaluate: Box::new(evaluate),
        }
    }
}

/// The optional inputs: vector variables, custom factor sets, progress.
struct Extra<'py> {
    vector_dims: Option<PyReadonlyArray1<'py, i64>>,
    vector_x0: Option<PyReadonlyArray1<'py, f64>>,
    vector_fixed: Option<PyReadonlyArray1<'py, bool>>,
    custom: Vec<CustomSpec>,
    progress: Option<Py<PyAny>>,
}

impl Extra<'_> {
    fn vectors(&self) -> PyResult<Vectors> {
        let dims: Vec<usize> = match &self.vector_dims {
            None => Vec::new(),
            Some(a) => a
                .as_array()
                .iter()
                .enumerate()
                .map(|(m, &k)| {
                    if k < 1 {
                        Err(err(format!("vector_dims[{m}] = {k} must be >= 1")))
                    } else {
                        Ok(k as usize)
                    }
                })
                .collect::<PyResult<_>>()?,
        };
        let x0: Vec<f64> = self
            .vector_x0
            .as_ref()
            .map_or_else(Vec::new, |a| a.as_array().iter().copied().collect());
        let fixed: Vec<bool> = self.vector_fixed.as_ref().map_or_else(
            || vec![false; dims.len()],
            |a| a.as_array().iter().copied().collect(),
        );
        Ok(Vectors { dims, x0, fixed })
    }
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
    extra: Extra<'py>,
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
    let vectors = extra.vectors()?;
    // a Python exception raised by a callback, re-raised after the solve
    let failure: Mutex<Option<PyErr>> = Mutex::new(None);
    let mut sets: Vec<CustomFactors<'_, G>> = extra
        .custom
        .into_iter()
        .enumerate()
        .map(|(si, c)| c.into_set(si, &failure))
        .collect();
    let pcb = extra.progress.as_ref().map(|f| f.clone_ref(py));
    let mut progress = |h: &History| -> Result<(), SolveError> {
        let Some(f) = &pcb else { return Ok(()) };
        Python::attach(|py| {
            let last = h.cost.len() - 1;
            let row = (
                h.iteration[last] as i64,
                h.cost[last],
                h.step_norm[last],
                h.damping[last],
                h.time[last],
            );
            // Ctrl-C reaches the solve here too
            let r = py
                .check_signals()
                .and_then(|()| f.call1(py, row).map(|_| ()));
            r.map_err(|e| keep(&failure, e))
        })
    };
    let has_progress = pcb.is_some();
    let res = py.detach(|| {
        solve_with(
            &p,
            &vectors,
            &mut sets,
            &opt,
            if has_progress {
                Some(&mut progress)
            } else {
                None
            },
        )
    });
    drop(sets);
    if let Some(e) = failure.lock().unwrap().take() {
        return Err(e);
    }
    let sol = res.map_err(|e| err(e.0))?;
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
    let v = PyArray1::from_vec(py, sol.vectors);
    PyTuple::new(py, [x.into_any(), dict.into_any(), v.into_any()])
}

/// Optimizes a pose graph: between factors `e = Log(Z⁻¹ Xi⁻¹ Xj)` and
/// priors `e = Log(Z⁻¹ Xi)`, cost `Σ ρ(eᵀΩe)`, on the group `gid`. Returns
/// `(x (n, P) float64, history dict, vectors float64 (Σ,))` (see
/// `liekit-solve`'s docs). Keyword-only: vector variables (`vector_dims`
/// int64 (k,), `vector_x0` float64 (Σ dims,), `vector_fixed` bool (k,)),
/// numbered after the poses; `custom`, a list of custom factor sets (see
/// `CustomSpec`); `progress(iteration, cost, step_norm, damping, time)`, called
/// after every iteration. Bad input is a `ValueError` naming the array and
/// the row; an exception raised by a callback is re-raised. The GIL is
/// released while solving.
#[pyfunction]
#[pyo3(signature = (gid, x0, fixed, edges, z, info, prior_index, prior_z, prior_info, method, max_iterations, rel_tol, abs_tol, robust, robust_delta, verbose, *, vector_dims=None, vector_x0=None, vector_fixed=None, custom=None, progress=None))]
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
    vector_dims: Option<PyReadonlyArray1<'py, i64>>,
    vector_x0: Option<PyReadonlyArray1<'py, f64>>,
    vector_fixed: Option<PyReadonlyArray1<'py, bool>>,
    custom: Option<Bound<'py, PyList>>,
    progress: Option<Bound<'py, PyAny>>,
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
    let robust = parse_robust(robust, robust_delta, "")?;
    let custom = match &custom {
        None => Vec::new(),
        Some(l) => l
            .iter()
            .enumerate()
            .map(|(si, t)| CustomSpec::parse(si, &t))
            .collect::<PyResult<_>>()?,
    };
    let extra = Extra {
        vector_dims,
        vector_x0,
        vector_fixed,
        custom,
        progress: progress.map(|p| p.unbind()),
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
                extra,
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
