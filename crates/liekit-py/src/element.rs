//! `_core.Element`: the compiled base class of the Python group classes.
//!
//! It holds an element's parameters, either as the frozen NumPy array the
//! Python layer reads as `_q`, or, for a single element made by one of the
//! fast paths below, inline (the array is then built on first access of `_q`
//! and cached). The hot one-element operations, `a @ b`, `inverse`, `log`,
//! `as_matrix`, `act`, `exp` and `from_params`, are methods of this class: for
//! one element (float64, or float32 with float32 operands) they run without
//! any Python code or intermediate array, and for everything else (batches,
//! mixed dtypes, `jacobians=True`, `out=`, inputs that need coercion or raise)
//! they call the Python implementations `_*_py` of `liekit/_base.py`, so every
//! rule of the Python layer applies unchanged.
//!
//! The group is read from the class attribute `_gid` (0 SO2, 1 SE2, 2 SO3,
//! 3 SE3) on every call; a class without it always takes the Python path.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyAttributeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyTuple, PyType};

use crate::groups as g;
use liekit::{LieGroup, Real, Se2, Se3, So2, So3};

/// The most parameters of any group (SE3: quaternion + translation).
const MAXP: usize = 7;
/// No group: a class without `_gid` (always the Python path), or no inline
/// parameters.
const NONE: u8 = u8::MAX;

/// Runs `$body` with `$G` the group of `$gid` over the scalar `$T` and
/// `$P, $D, $N, $M` its parameter, tangent, point and matrix dimensions;
/// `$none` for an unknown group.
macro_rules! per_group {
    ($gid:expr, $T:ty, $G:ident, $P:ident, $D:ident, $N:ident, $M:ident => $body:expr, else $none:expr) => {{
        macro_rules! arm {
            ($group:ident, $p:literal, $d:literal, $n:literal, $m:literal) => {{
                #[allow(dead_code)]
                type $G = $group<$T>;
                #[allow(dead_code)]
                const $P: usize = $p;
                #[allow(dead_code)]
                const $D: usize = $d;
                #[allow(dead_code)]
                const $N: usize = $n;
                #[allow(dead_code)]
                const $M: usize = $m;
                $body
            }};
        }
        match $gid {
            0 => arm!(So2, 2, 1, 2, 2),
            1 => arm!(Se2, 4, 3, 2, 3),
            2 => arm!(So3, 4, 3, 3, 3),
            3 => arm!(Se3, 7, 6, 3, 4),
            _ => $none,
        }
    }};
}

/// [`per_group!`] for the scalar type of `$f32` (`true`: float32).
macro_rules! per_group_dt {
    ($f32:expr, $gid:expr, $T:ident, $G:ident, $P:ident, $D:ident, $N:ident, $M:ident => $body:expr, else $none:expr) => {
        if $f32 {
            #[allow(dead_code)]
            type $T = f32;
            per_group!($gid, f32, $G, $P, $D, $N, $M => $body, else $none)
        } else {
            #[allow(dead_code)]
            type $T = f64;
            per_group!($gid, f64, $G, $P, $D, $N, $M => $body, else $none)
        }
    };
}

fn param_count(gid: u8) -> usize {
    per_group!(gid, f64, _G, P, _D, _N, _M => P, else 0)
}

/// The base class of `liekit.SO2`, `SE2`, `SO3` and `SE3` (see the module
/// docs of `liekit/_base.py` for the user-facing API).
#[pyclass(subclass, module = "liekit._core", name = "Element")]
pub(crate) struct Element {
    /// Inline parameters of a single element, of group `inline_gid` (when it
    /// is not [`NONE`]); float32 values are held exactly as float64.
    one: [f64; MAXP],
    /// The dtype of the inline parameters: float32 when `true`.
    f32: bool,
    inline_gid: u8,
    /// The class the group id `gid` was read from (held, so its address cannot
    /// be reused while cached: `__class__` may be reassigned).
    cls: Option<Py<PyType>>,
    gid: u8,
    /// The parameter array. Once it exists it is the only source of the
    /// parameters (read on every call: NumPy lets its owner turn the
    /// `WRITEABLE` flag back on, so a cached copy could go stale).
    arr: Option<Py<PyAny>>,
}

impl Element {
    fn empty() -> Self {
        Element {
            one: [0.0; MAXP],
            f32: false,
            inline_gid: NONE,
            cls: None,
            gid: NONE,
            arr: None,
        }
    }
}

/// One element's parameters and whether they are float32.
type One = ([f64; MAXP], bool);

/// The group id of `obj`'s class: cached with the class it was read from,
/// and read again if `obj`'s class is no longer that one.
fn gid_of(obj: &Bound<'_, Element>) -> u8 {
    let t = obj.get_type_ptr();
    {
        let e = obj.borrow();
        if let Some(c) = &e.cls {
            if c.as_ptr().cast() == t {
                return e.gid;
            }
        }
    }
    let cls = obj.get_type();
    let g = class_gid(&cls);
    let mut e = obj.borrow_mut();
    e.cls = Some(cls.unbind());
    e.gid = g;
    g
}

/// The group id of a class (its `_gid`), or [`NONE`].
fn class_gid(cls: &Bound<'_, PyType>) -> u8 {
    cls.getattr(pyo3::intern!(cls.py(), "_gid"))
        .and_then(|v| v.extract::<u8>())
        .ok()
        .filter(|&g| g <= 3)
        .unwrap_or(NONE)
}

/// The values of a 1-D, C-contiguous float64 or float32 array of length `n`
/// (and whether it is float32); `finite`: only if every entry is finite.
fn vector(x: &Bound<'_, PyAny>, n: usize, finite: bool) -> Option<One> {
    fn read<T: numpy::Element + Copy + Into<f64>>(
        a: &Bound<'_, PyArray1<T>>,
        n: usize,
        finite: bool,
    ) -> Option<[f64; MAXP]> {
        if n == 0 || a.len() != n || !a.is_c_contiguous() {
            return None;
        }
        // SAFETY: a contiguous array of `n` elements, read with the GIL held.
        let s = unsafe { a.as_slice().ok()? };
        let mut v = [0.0; MAXP];
        for (d, &x) in v.iter_mut().zip(s) {
            *d = x.into();
        }
        if finite && !v.iter().all(|x| x.is_finite()) {
            return None;
        }
        Some(v)
    }
    if let Ok(a) = x.cast::<PyArray1<f64>>() {
        return read(a, n, finite).map(|v| (v, false));
    }
    let a = x.cast::<PyArray1<f32>>().ok()?;
    read(a, n, finite).map(|v| (v, true))
}

/// The parameters of `obj` if it is a single float64 or float32 element of
/// group `gid`: from its array if it has one, else inline (if they were made
/// for that group).
fn single(obj: &Bound<'_, Element>, gid: u8) -> Option<One> {
    let e = obj.borrow();
    match &e.arr {
        Some(a) => vector(a.bind(obj.py()), param_count(gid), false),
        None if e.inline_gid == gid && gid != NONE => Some((e.one, e.f32)),
        None => None,
    }
}

/// A new, empty instance of the (Python) subclass `t`, made by the base's
/// `tp_new` directly (without `type.__call__` and `__init__`).
fn new_of<'py>(t: &Bound<'py, PyType>) -> PyResult<Bound<'py, Element>> {
    let py = t.py();
    if !t.is_subclass_of::<Element>()? {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{} is not a liekit group class",
            t.name()?
        )));
    }
    // SAFETY: `tp_new` of `Element` (a pyo3 class) accepts any subtype of it
    // (checked above) and the (ignored) empty argument tuple; the result is an
    // owned reference.
    let obj = unsafe {
        let base = <Element as pyo3::PyTypeInfo>::type_object_raw(py);
        let slot = pyo3::ffi::PyType_GetSlot(base, pyo3::ffi::Py_tp_new);
        let new: Option<pyo3::ffi::newfunc> = std::mem::transmute(slot);
        let Some(new) = new else {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "liekit._core.Element has no tp_new slot",
            ));
        };
        let args = PyTuple::empty(py);
        Bound::from_owned_ptr_or_err(
            py,
            new(t.as_ptr().cast(), args.as_ptr(), std::ptr::null_mut()),
        )?
    };
    Ok(obj.cast_into::<Element>()?)
}

/// A new element of class `t` and group `gid` holding `p` inline.
fn new_inline<'py>(t: &Bound<'py, PyType>, gid: u8, (p, f32): One) -> PyResult<Bound<'py, PyAny>> {
    let obj = new_of(t)?;
    {
        let mut e = obj.borrow_mut();
        e.inline_gid = gid;
        e.one = p;
        e.f32 = f32;
        e.cls = Some(t.clone().unbind());
        e.gid = gid;
    }
    Ok(obj.into_any())
}

/// A fresh, writeable vector holding `data`.
fn vec_array<'py, T: numpy::Element + Copy>(py: Python<'py>, data: &[T]) -> Bound<'py, PyAny> {
    // SAFETY: every element is written just below, before the array is shared.
    let a = unsafe { PyArray1::<T>::new(py, [data.len()], false) };
    // SAFETY: fresh, contiguous, not shared yet.
    unsafe { a.as_slice_mut().expect("fresh arrays are contiguous") }.copy_from_slice(data);
    a.into_any()
}

/// A fresh, writeable `m × m` matrix holding `data` (row-major).
fn mat_array<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    m: usize,
    data: &[T],
) -> Bound<'py, PyAny> {
    // SAFETY: every element is written just below, before the array is shared.
    let a = unsafe { PyArray2::<T>::new(py, [m, m], false) };
    // SAFETY: fresh, contiguous, not shared yet.
    unsafe { a.as_slice_mut().expect("fresh arrays are contiguous") }.copy_from_slice(data);
    a.into_any()
}

/// `true` when a `jacobians=` argument asks for the plain result.
fn plain(j: &Option<Bound<'_, PyAny>>) -> bool {
    match j {
        None => true,
        Some(v) => v.is(PyBool::new(v.py(), false).as_any()),
    }
}

/// The `jacobians=` value to pass on to the Python path.
fn jac_arg<'py>(py: Python<'py>, j: Option<Bound<'py, PyAny>>) -> Bound<'py, PyAny> {
    j.unwrap_or_else(|| PyBool::new(py, false).to_owned().into_any())
}

/// Parameters of type `T` padded with zeros to [`MAXP`] float64 entries.
fn pad<T: Real>(x: &[T], f32: bool) -> One {
    let mut p = [0.0; MAXP];
    for (d, s) in p.iter_mut().zip(x) {
        *d = s.to_f64();
    }
    (p, f32)
}

/// The first `K` entries of `x` as `T` (exact: they were `T` values).
fn arr<T: Real, const K: usize>(x: &[f64]) -> [T; K] {
    core::array::from_fn(|i| T::from_f64(x[i]))
}

// The batch kernels of each group (index = group id), called directly for the
// cases the one-element paths do not take, so a batch pays no Python frame.
type K1 = for<'py> fn(Python<'py>, &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>>;
type K2 =
    for<'py> fn(Python<'py>, &Bound<'py, PyAny>, &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>>;
type K1o = for<'py> fn(
    Python<'py>,
    &Bound<'py, PyAny>,
    Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>>;
type K2o = for<'py> fn(
    Python<'py>,
    &Bound<'py, PyAny>,
    &Bound<'py, PyAny>,
    Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>>;
const EXP: [K1; 4] = [g::so2_exp, g::se2_exp, g::so3_exp, g::se3_exp];
const INVERSE: [K1; 4] = [
    g::so2_inverse,
    g::se2_inverse,
    g::so3_inverse,
    g::se3_inverse,
];
const COMPOSE: [K2; 4] = [
    g::so2_compose,
    g::se2_compose,
    g::so3_compose,
    g::se3_compose,
];
const LOG: [K1o; 4] = [g::so2_log, g::se2_log, g::so3_log, g::se3_log];
const AS_MATRIX: [K1o; 4] = [
    g::so2_as_matrix,
    g::se2_as_matrix,
    g::so3_as_matrix,
    g::se3_as_matrix,
];
const ACT: [K2o; 4] = [g::so2_act, g::se2_act, g::so3_act, g::se3_act];

/// The result of a batch kernel, or `None` when it refused its inputs with a
/// `TypeError` (dtype, layout): the Python path then coerces and retries.
fn direct<'py>(
    py: Python<'py>,
    r: PyResult<Bound<'py, PyAny>>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    match r {
        Ok(v) => Ok(Some(v)),
        Err(e) if e.is_instance_of::<pyo3::exceptions::PyTypeError>(py) => Ok(None),
        Err(e) => Err(e),
    }
}

/// The parameter array of `obj` (built from inline parameters if needed;
/// `None` if it holds none).
fn array_of<'py>(obj: &Bound<'py, Element>) -> Option<Bound<'py, PyAny>> {
    Element::get_q(obj).ok().map(|a| a.into_bound(obj.py()))
}

/// An element of class `t` holding the frozen array `q` (a kernel's output).
fn new_with_array<'py>(
    t: &Bound<'py, PyType>,
    q: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let obj = new_of(t)?;
    {
        obj.borrow_mut().arr = Some(q.unbind());
    }
    Ok(obj.into_any())
}

/// An element of class `cls` (a subclass of `Element`) holding the frozen
/// parameter array `q`, which must satisfy the group's invariant (internal;
/// a plain function, which is cheaper to call than a classmethod of the
/// Python subclass).
#[pyfunction]
pub(crate) fn wrap<'py>(cls: &Bound<'py, PyType>, q: Py<PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let obj = new_of(cls)?;
    obj.borrow_mut().arr = Some(q);
    Ok(obj.into_any())
}

/// `from_params` of class `cls` for one element given as a 1-D float64 or
/// float32 array of the parameter count with finite entries and a rotation
/// part of non-zero norm; `None` for anything else (the caller then takes the
/// general path, which also raises the errors). A plain function, like
/// [`wrap`].
#[pyfunction]
pub(crate) fn from_params_one<'py>(
    cls: &Bound<'py, PyType>,
    x: &Bound<'py, PyAny>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    let g = class_gid(cls);
    let Some((p, f32)) = vector(x, param_count(g), true) else {
        return Ok(None);
    };
    let r = per_group_dt!(f32, g, T, G, P, _D, _N, _M => {
        G::from_params(&arr::<T, P>(&p)).ok().map(|e| pad(&e.params(), f32))
    }, else None);
    r.map(|r| new_inline(cls, g, r)).transpose()
}

#[pymethods]
impl Element {
    #[new]
    #[pyo3(signature = (*_args, **_kwargs))]
    fn new(_args: &Bound<'_, PyTuple>, _kwargs: Option<&Bound<'_, PyAny>>) -> Self {
        Element::empty()
    }

    /// The frozen parameter array (internal; the public view is `params`).
    #[getter(_q)]
    fn get_q(slf: &Bound<'_, Self>) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        let (one, f32, gid) = {
            let e = slf.borrow();
            if let Some(a) = &e.arr {
                return Ok(a.clone_ref(py));
            }
            (e.one, e.f32, e.inline_gid)
        };
        if gid == NONE {
            return Err(PyAttributeError::new_err(
                "this element holds no parameters (build it with a constructor such as from_params)",
            ));
        }
        // built once (with no borrow held), then the only source of the parameters
        let p = param_count(gid);
        let a = if f32 {
            let v: Vec<f32> = one[..p].iter().map(|&x| x as f32).collect();
            vec_array(py, &v)
        } else {
            vec_array(py, &one[..p])
        };
        let a = crate::freeze_any(a).unbind();
        let mut e = slf.borrow_mut();
        e.arr = Some(a.clone_ref(py));
        e.inline_gid = NONE;
        Ok(a)
    }

    #[setter(_q)]
    fn set_q(&mut self, v: Py<PyAny>) {
        self.arr = Some(v);
        self.inline_gid = NONE;
    }

    /// Group product `self ∘ other` (`other` applied first), broadcast over
    /// batch shapes; see `compose`.
    fn __matmul__<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(o) = other.cast::<Element>() {
            let g = gid_of(slf);
            if g == gid_of(o) {
                if let (Some((a, fa)), Some((b, fb))) = (single(slf, g), single(o, g)) {
                    if fa == fb {
                        let r = per_group_dt!(fa, g, T, G, P, _D, _N, _M => {
                            let x = G::from_params_unchecked(&arr::<T, P>(&a));
                            let y = G::from_params_unchecked(&arr::<T, P>(&b));
                            Some(pad(&x.compose(&y).params(), fa))
                        }, else None);
                        if let Some(r) = r {
                            return new_inline(&slf.get_type(), g, r);
                        }
                    }
                }
                if let (Some(k), Some(qa), Some(qb)) =
                    (COMPOSE.get(g as usize), array_of(slf), array_of(o))
                {
                    if let Some(q) = direct(slf.py(), k(slf.py(), &qa, &qb))? {
                        return new_with_array(&slf.get_type(), q);
                    }
                }
            }
        }
        slf.call_method1(pyo3::intern!(slf.py(), "_matmul_py"), (other,))
    }

    /// The group inverse. With `jacobians=True` returns `(X⁻¹, −Ad(X))`.
    #[pyo3(signature = (jacobians=None))]
    fn inverse<'py>(
        slf: &Bound<'py, Self>,
        jacobians: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if plain(&jacobians) {
            let g = gid_of(slf);
            if let Some((a, f32)) = single(slf, g) {
                let r = per_group_dt!(f32, g, T, G, P, _D, _N, _M => {
                    Some(pad(&G::from_params_unchecked(&arr::<T, P>(&a)).inverse().params(), f32))
                }, else None);
                if let Some(r) = r {
                    return new_inline(&slf.get_type(), g, r);
                }
            }
            if let (Some(k), Some(q)) = (INVERSE.get(g as usize), array_of(slf)) {
                if let Some(r) = direct(slf.py(), k(slf.py(), &q))? {
                    return new_with_array(&slf.get_type(), r);
                }
            }
        }
        let py = slf.py();
        slf.call_method1(pyo3::intern!(py, "_inverse_py"), (jac_arg(py, jacobians),))
    }

    /// The logarithm map: tangent vectors `(..., dof)` (principal value).
    ///
    /// With `jacobians=True` returns `(τ, J)` with `J = J_r⁻¹(τ)`:
    /// `Log(X Exp(δ)) ≈ τ + J δ`. `out`: an optional C-contiguous array of the
    /// result's shape and dtype to write into (it is returned). The formulas
    /// per group are in docs/groups.md (SO3: `θ = 2 atan2(‖v‖, |w|)`,
    /// `ω = sign(w) θ v/‖v‖`, a series for small `‖v‖`).
    #[pyo3(signature = (jacobians=None, out=None))]
    fn log<'py>(
        slf: &Bound<'py, Self>,
        jacobians: Option<Bound<'py, PyAny>>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        if plain(&jacobians) {
            let g = gid_of(slf);
            if out.is_none() {
                if let Some((a, f32)) = single(slf, g) {
                    let r = per_group_dt!(f32, g, T, G, P, _D, _N, _M => {
                        Some(vec_array(py, &G::from_params_unchecked(&arr::<T, P>(&a)).log()))
                    }, else None);
                    if let Some(r) = r {
                        return Ok(r);
                    }
                }
            }
            if let (Some(k), Some(q)) = (LOG.get(g as usize), array_of(slf)) {
                if let Some(r) = direct(py, k(py, &q, out.as_ref()))? {
                    return Ok(r);
                }
            }
        }
        let out = out.unwrap_or_else(|| py.None().into_bound(py));
        slf.call_method1(pyo3::intern!(py, "_log_py"), (jac_arg(py, jacobians), out))
    }

    /// Matrix representations, shape `(..., matrix_dim, matrix_dim)`; `out`: an
    /// optional C-contiguous array of that shape and dtype to fill. SO3:
    /// `R = ((w² − ‖v‖²) I + 2vvᵀ + 2w[v]×)/‖q‖²`.
    #[pyo3(signature = (out=None))]
    fn as_matrix<'py>(
        slf: &Bound<'py, Self>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let g = gid_of(slf);
        if out.is_none() {
            if let Some((a, f32)) = single(slf, g) {
                let r = per_group_dt!(f32, g, T, G, P, _D, _N, M => {
                    let m = G::from_params_unchecked(&arr::<T, P>(&a)).to_matrix();
                    Some(mat_array(py, M, m.as_ref()))
                }, else None);
                if let Some(r) = r {
                    return Ok(r);
                }
            }
        }
        if let (Some(k), Some(q)) = (AS_MATRIX.get(g as usize), array_of(slf)) {
            if let Some(r) = direct(py, k(py, &q, out.as_ref()))? {
                return Ok(r);
            }
        }
        let out = out.unwrap_or_else(|| py.None().into_bound(py));
        slf.call_method1(pyo3::intern!(py, "_as_matrix_py"), (out,))
    }

    /// The group action on points `(..., point_dim)`; batch shapes broadcast;
    /// the result dtype is NumPy's promotion of both (integers become float64).
    ///
    /// With `jacobians=True` returns `(p', J_self, J_point)`: `J_self`
    /// `(..., point_dim, dof)` for a right perturbation of the element (SO3:
    /// `−R[p]×`; SE3: `[R, −R[p]×]`; SO2: `R[1]×p`; SE2: `[R, R[1]×p]`) and
    /// `J_point = R` `(..., point_dim, point_dim)`. `out`: an optional
    /// C-contiguous array of the result's shape and dtype to write into (it
    /// may be `points` itself, for an in-place update).
    #[pyo3(signature = (points, jacobians=None, out=None))]
    fn act<'py>(
        slf: &Bound<'py, Self>,
        points: &Bound<'py, PyAny>,
        jacobians: Option<Bound<'py, PyAny>>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        if plain(&jacobians) {
            let g = gid_of(slf);
            let one = if out.is_none() { single(slf, g) } else { None };
            if let Some((a, f32)) = one {
                let r = per_group_dt!(f32, g, T, G, P, _D, N, M => {
                    match vector(points, N, false) {
                        // same dtype only: mixed dtypes promote (Python path)
                        Some((p, pf32)) if pf32 == f32 => {
                            // as the kernel's one-element path: through the matrix
                            let x = G::from_params_unchecked(&arr::<T, P>(&a));
                            let m = x.to_matrix();
                            Some(vec_array(py, &g::act_one::<_, T, N, M>(&x, m.as_ref(), &arr::<T, N>(&p))))
                        }
                        _ => None,
                    }
                }, else None);
                if let Some(r) = r {
                    return Ok(r);
                }
            }
            if let (Some(k), Some(q)) = (ACT.get(g as usize), array_of(slf)) {
                if let Some(r) = direct(py, k(py, &q, points, out.as_ref()))? {
                    return Ok(r);
                }
            }
        }
        let out = out.unwrap_or_else(|| py.None().into_bound(py));
        slf.call_method1(
            pyo3::intern!(py, "_act_py"),
            (points, jac_arg(py, jacobians), out),
        )
    }

    /// The exponential map: tangent vectors `(..., dof)` → elements (for SO3
    /// the rotation vectors of seed eqs. 8–10, as `from_rotvec`).
    ///
    /// With `jacobians=True` returns `(X, J)` with `J = J_r(τ)`
    /// `(..., dof, dof)`, the right Jacobian: `Exp(τ + δ) ≈ Exp(τ) Exp(J δ)`.
    #[classmethod]
    #[pyo3(signature = (tangent, jacobians=None))]
    fn exp<'py>(
        cls: &Bound<'py, PyType>,
        tangent: &Bound<'py, PyAny>,
        jacobians: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        if plain(&jacobians) {
            let g = class_gid(cls);
            let dof = per_group!(g, f64, _G, _P, D, _N, _M => D, else 0);
            if let Some((t, f32)) = vector(tangent, dof, true) {
                let r = per_group_dt!(f32, g, T, G, _P, D, _N, _M => {
                    Some(pad(&G::exp(&arr::<T, D>(&t)).params(), f32))
                }, else None);
                if let Some(r) = r {
                    return new_inline(cls, g, r);
                }
            }
            if let Some(k) = EXP.get(g as usize) {
                if let Some(q) = direct(py, k(py, tangent))? {
                    return new_with_array(cls, q);
                }
            }
        }
        cls.call_method1(
            pyo3::intern!(py, "_exp_py"),
            (tangent, jac_arg(py, jacobians)),
        )
    }
}
