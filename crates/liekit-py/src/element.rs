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
use pyo3::exceptions::{PyAttributeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};

use liekit::lie::Array;
use liekit::{LieGroup, Real};

/// The most parameters of any group (SE3: quaternion + translation).
const MAXP: usize = 7;
/// No group: a class without `_gid` (always the Python path), or no inline
/// parameters.
const NONE: u8 = u8::MAX;

/// Runs `$body` with `$G` the group of `$gid` over `f32` (when `$f32`) or
/// `f64`; `$none` for an unknown group.
macro_rules! with_one {
    ($f32:expr, $gid:expr, $G:ident => $body:expr, else $none:expr) => {
        crate::ops::with_group!($gid, Gr => {
            if $f32 {
                #[allow(dead_code)]
                type $G = <Gr as crate::ops::Group>::Of<f32>;
                $body
            } else {
                #[allow(dead_code)]
                type $G = <Gr as crate::ops::Group>::Of<f64>;
                $body
            }
        }, else $none)
    };
}

fn param_count(gid: u8) -> usize {
    with_one!(false, gid, G => G::PARAMS, else 0)
}

fn dof(gid: u8) -> usize {
    with_one!(false, gid, G => G::DOF, else 0)
}

fn point_dim(gid: u8) -> usize {
    with_one!(false, gid, G => G::POINT_DIM, else 0)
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
        .filter(|&g| g < crate::ops::N_GROUPS)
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

/// Parameters of type `T` padded with zeros to [`MAXP`] float64 entries.
fn pad<T: Real>(x: &[T], f32: bool) -> One {
    let mut p = [0.0; MAXP];
    for (d, s) in p.iter_mut().zip(x) {
        *d = s.to_f64();
    }
    (p, f32)
}

/// An array `A` of `T` from float64 values (exact: they were `T` values).
fn arr<T: Real, A: Array<T>>(x: &[f64]) -> A {
    let mut a = A::zeroed();
    for (d, s) in a.as_mut().iter_mut().zip(x) {
        *d = T::from_f64(*s);
    }
    a
}

/// The element of `G` with the inline parameters `p`.
fn el<G: LieGroup>(p: &[f64]) -> G {
    G::from_params_unchecked(&arr::<G::Scalar, G::Params>(p))
}

/// The result of a batch kernel, or `None` when it refused its inputs with a
/// `TypeError` (dtype, layout): the caller then coerces and retries.
fn direct<'py>(
    py: Python<'py>,
    r: PyResult<Bound<'py, PyAny>>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    match r {
        Ok(v) => Ok(Some(v)),
        Err(e) if e.is_instance_of::<PyTypeError>(py) => Ok(None),
        Err(e) => Err(e),
    }
}

/// The one generic fallback: `liekit._base._coerced(op, gid, *args, **kw)`
/// converts every array-like argument (integers to float64, promotion of
/// mixed float types, contiguous copies) and calls `_core.<op>` again.
fn coerced<'py>(
    py: Python<'py>,
    op: &str,
    gid: u8,
    args: &[&Bound<'py, PyAny>],
    kw: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let f = py
        .import(pyo3::intern!(py, "liekit._base"))?
        .getattr(pyo3::intern!(py, "_coerced"))?;
    let mut all: Vec<Bound<'py, PyAny>> = vec![
        op.into_pyobject(py)?.into_any(),
        gid.into_pyobject(py)?.into_any(),
    ];
    all.extend(args.iter().map(|a| (*a).clone()));
    f.call(PyTuple::new(py, all)?, kw)
}

/// A kernel called on arrays, falling back to [`coerced`].
fn kernel<'py>(
    py: Python<'py>,
    op: &str,
    gid: u8,
    args: &[&Bound<'py, PyAny>],
    kw: Option<&Bound<'py, PyDict>>,
    k: impl FnOnce() -> PyResult<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    match direct(py, k())? {
        Some(r) => Ok(r),
        None => coerced(py, op, gid, args, kw),
    }
}

/// The parameter array of `obj` (built from inline parameters if needed).
fn array_of<'py>(obj: &Bound<'py, Element>) -> PyResult<Bound<'py, PyAny>> {
    Element::get_q(obj).map(|a| a.into_bound(obj.py()))
}

/// An element of class `t` holding the frozen array `q` (a kernel's output).
fn new_with_array<'py>(
    t: &Bound<'py, PyType>,
    q: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let obj = new_of(t)?;
    obj.borrow_mut().arr = Some(q.unbind());
    Ok(obj.into_any())
}

/// A kernel's tuple `(params, J, …)` with the params wrapped as an element.
fn wrap_first<'py>(t: &Bound<'py, PyType>, r: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let items: Vec<Bound<'py, PyAny>> = r.cast_into::<PyTuple>()?.iter().collect();
    let mut out = Vec::with_capacity(items.len());
    for (i, x) in items.into_iter().enumerate() {
        out.push(if i == 0 { new_with_array(t, x)? } else { x });
    }
    Ok(PyTuple::new(t.py(), out)?.into_any())
}

/// `side=` as `left`: `"right"` → false, `"left"` → true.
fn left_side(side: &str) -> PyResult<bool> {
    match side {
        "right" => Ok(false),
        "left" => Ok(true),
        _ => Err(PyValueError::new_err(format!(
            "side must be 'right' or 'left', got '{side}'"
        ))),
    }
}

/// `other` as an element of the same group as `slf` (else a `TypeError`
/// naming both classes).
fn same_group<'py>(
    slf: &Bound<'py, Element>,
    other: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<Bound<'py, Element>> {
    let name = |x: &Bound<'py, PyAny>| {
        x.get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default()
    };
    match other.cast::<Element>() {
        Ok(o) if gid_of(o) == gid_of(slf) && gid_of(slf) != NONE => Ok(o.clone()),
        _ => Err(PyTypeError::new_err(format!(
            "{what} expects a {}, got {}",
            name(slf.as_any()),
            name(other)
        ))),
    }
}

/// The parameters of `a` and `b` when both are single elements of group `g`
/// of one dtype.
fn single_pair(
    a: &Bound<'_, Element>,
    b: &Bound<'_, Element>,
    g: u8,
) -> Option<(One, [f64; MAXP])> {
    let (x, fx) = single(a, g)?;
    let (y, fy) = single(b, g)?;
    (fx == fy).then_some(((x, fx), y))
}

/// `(element, arrays…)` for one element with its Jacobians.
fn tuple_of<'py>(py: Python<'py>, items: Vec<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyTuple::new(py, items)?.into_any())
}

/// A `d × d` (or `r × c`) matrix array of one element's Jacobian.
fn jac_array<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: &[T],
) -> PyResult<Bound<'py, PyAny>> {
    // SAFETY: every element is written just below, before the array is shared.
    let a = unsafe { PyArray2::<T>::new(py, [rows, cols], false) };
    // SAFETY: fresh, contiguous, not shared yet.
    unsafe { a.as_slice_mut().expect("fresh arrays are contiguous") }.copy_from_slice(data);
    Ok(a.into_any())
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
    let r = with_one!(f32, g, G => from_params_of::<G>(&p, f32), else None);
    r.map(|r| new_inline(cls, g, r)).transpose()
}

/// `from_params` of one element, padded; `None` if it is invalid.
fn from_params_of<G: LieGroup>(p: &[f64], f32: bool) -> Option<One> {
    G::from_params(&arr::<G::Scalar, G::Params>(p))
        .ok()
        .map(|e| pad(e.params().as_ref(), f32))
}

/// The shared read-only identity Jacobian of group `gid` (see
/// `ops::identity_jacobian`).
fn eye_of<'py, G: LieGroup>(py: Python<'py>, gid: u8) -> PyResult<Bound<'py, PyAny>>
where
    G::Scalar: crate::Float,
{
    crate::ops::identity_jacobian::<G::Scalar>(py, gid, G::DOF, &[])
}

fn tangent_of<G: LieGroup>(v: &[f64]) -> G::Tangent {
    arr::<G::Scalar, G::Tangent>(v)
}

fn point_of<G: LieGroup>(v: &[f64]) -> G::Point {
    arr::<G::Scalar, G::Point>(v)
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

    /// `self @ other`: the group product (see `compose`). `@` between an
    /// element and an array is a `TypeError` that says to use `act`.
    fn __matmul__<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        if other.cast::<Element>().is_err() {
            let arraylike = other.cast::<numpy::PyUntypedArray>().is_ok()
                || other.cast::<pyo3::types::PyList>().is_ok()
                || other.cast::<PyTuple>().is_ok();
            if arraylike {
                let n = slf.get_type().name()?;
                return Err(PyTypeError::new_err(format!(
                    "{n} @ array: '@' composes group elements; transform points with element.act(points)"
                )));
            }
            return Ok(py.NotImplemented().into_bound(py));
        }
        Element::compose(slf, other, false)
    }

    /// Group product `self ∘ other` (`other` applied first); see the Python
    /// class for the documentation.
    #[pyo3(signature = (other, jacobians=false))]
    fn compose<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        Element::pair_op(slf, other, jacobians, "compose")
    }

    /// `self⁻¹ ∘ other`; see the Python class for the documentation.
    #[pyo3(signature = (other, jacobians=false))]
    fn between<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        Element::pair_op(slf, other, jacobians, "between")
    }

    /// `self ⊖ other`; see the Python class for the documentation.
    #[pyo3(signature = (other, side="right", jacobians=false))]
    fn minus<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
        side: &str,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let left = left_side(side)?;
        let o = same_group(slf, other, "minus")?;
        let g = gid_of(slf);
        if let Some(((a, f32), b)) = single_pair(slf, &o, g) {
            return with_one!(f32, g, G => {
                let (x, y) = (el::<G>(&a), el::<G>(&b));
                if !jacobians {
                    let t = if left { x.minus_left(&y) } else { x.minus_right(&y) };
                    Ok(vec_array(py, t.as_ref()))
                } else {
                    let (t, jx, jy) = if left { x.minus_left_jac(&y) } else { x.minus_right_jac(&y) };
                    let d = G::DOF;
                    tuple_of(py, vec![vec_array(py, t.as_ref()), jac_array(py, d, d, jx.as_ref())?, jac_array(py, d, d, jy.as_ref())?])
                }
            }, else unreachable!());
        }
        let (qa, qb) = (array_of(slf)?, array_of(&o)?);
        let kw = PyDict::new(py);
        kw.set_item("left", left)?;
        if jacobians {
            kernel(py, "minus_jac", g, &[&qa, &qb], Some(&kw), || {
                crate::ops::minus_jac(py, g, &qa, &qb, left)
            })
        } else {
            kernel(py, "minus", g, &[&qa, &qb], Some(&kw), || {
                crate::ops::minus(py, g, &qa, &qb, left)
            })
        }
    }

    /// `self ⊕ tangent`; see the Python class for the documentation.
    #[pyo3(signature = (tangent, side="right", jacobians=false))]
    fn plus<'py>(
        slf: &Bound<'py, Self>,
        tangent: &Bound<'py, PyAny>,
        side: &str,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let left = left_side(side)?;
        let g = gid_of(slf);
        let t = slf.get_type();
        if let Some((a, f32)) = single(slf, g) {
            if let Some((v, vf32)) = vector(tangent, dof(g), true) {
                if vf32 == f32 {
                    return with_one!(f32, g, G => {
                        let x = el::<G>(&a);
                        let tau = tangent_of::<G>(&v);
                        if !jacobians {
                            let y = if left { x.plus_left(&tau) } else { x.plus_right(&tau) };
                            new_inline(&t, g, pad(y.params().as_ref(), f32))
                        } else {
                            let (y, jx, jt) = if left { x.plus_left_jac(&tau) } else { x.plus_right_jac(&tau) };
                            let d = G::DOF;
                            let jx = if left { eye_of::<G>(py, g)? } else { jac_array(py, d, d, jx.as_ref())? };
                            tuple_of(py, vec![new_inline(&t, g, pad(y.params().as_ref(), f32))?, jx, jac_array(py, d, d, jt.as_ref())?])
                        }
                    }, else unreachable!());
                }
            }
        }
        let q = array_of(slf)?;
        let kw = PyDict::new(py);
        kw.set_item("left", left)?;
        if jacobians {
            let r = kernel(py, "plus_jac", g, &[&q, tangent], Some(&kw), || {
                crate::ops::plus_jac(py, g, &q, tangent, left)
            })?;
            wrap_first(&t, r)
        } else {
            let r = kernel(py, "plus", g, &[&q, tangent], Some(&kw), || {
                crate::ops::plus(py, g, &q, tangent, left)
            })?;
            new_with_array(&t, r)
        }
    }

    /// The group inverse (with `jacobians=True`: `(X⁻¹, −Ad(X))`).
    #[pyo3(signature = (jacobians=false))]
    fn inverse<'py>(slf: &Bound<'py, Self>, jacobians: bool) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let g = gid_of(slf);
        let t = slf.get_type();
        if let Some((a, f32)) = single(slf, g) {
            return with_one!(f32, g, G => {
                let x = el::<G>(&a);
                if !jacobians {
                    new_inline(&t, g, pad(x.inverse().params().as_ref(), f32))
                } else {
                    let (y, j) = x.inverse_jac();
                    let d = G::DOF;
                    tuple_of(py, vec![new_inline(&t, g, pad(y.params().as_ref(), f32))?, jac_array(py, d, d, j.as_ref())?])
                }
            }, else Err(no_group()));
        }
        let q = array_of(slf)?;
        if jacobians {
            let r = kernel(py, "inverse_jac", g, &[&q], None, || {
                crate::ops::inverse_jac(py, g, &q)
            })?;
            wrap_first(&t, r)
        } else {
            let r = kernel(py, "inverse", g, &[&q], None, || {
                crate::ops::inverse(py, g, &q)
            })?;
            new_with_array(&t, r)
        }
    }

    /// The logarithm map: tangent vectors `(..., dof)` (principal value);
    /// with `jacobians=True`, `(τ, J_r⁻¹(τ))`; `out`: an array to write into.
    #[pyo3(signature = (jacobians=false, out=None))]
    fn log<'py>(
        slf: &Bound<'py, Self>,
        jacobians: bool,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let g = gid_of(slf);
        if jacobians && out.is_some() {
            return Err(PyValueError::new_err(
                "log: out= is not supported with jacobians=True",
            ));
        }
        if out.is_none() {
            if let Some((a, f32)) = single(slf, g) {
                return with_one!(f32, g, G => {
                    let x = el::<G>(&a);
                    if !jacobians {
                        Ok(vec_array(py, x.log().as_ref()))
                    } else {
                        let (t, j) = x.log_jac();
                        let d = G::DOF;
                        tuple_of(py, vec![vec_array(py, t.as_ref()), jac_array(py, d, d, j.as_ref())?])
                    }
                }, else Err(no_group()));
            }
        }
        let q = array_of(slf)?;
        if jacobians {
            return kernel(py, "log_jac", g, &[&q], None, || {
                crate::ops::log_jac(py, g, &q)
            });
        }
        let kw = PyDict::new(py);
        kw.set_item("out", out.as_ref())?;
        kernel(py, "log", g, &[&q], Some(&kw), || {
            crate::ops::log(py, g, &q, out.as_ref())
        })
    }

    /// Matrix representations `(..., n, n)`; `out`: an array to fill.
    #[pyo3(signature = (out=None))]
    fn as_matrix<'py>(
        slf: &Bound<'py, Self>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let g = gid_of(slf);
        if out.is_none() {
            if let Some((a, f32)) = single(slf, g) {
                return with_one!(f32, g, G => {
                    let m = el::<G>(&a).to_matrix();
                    Ok(mat_array(py, G::MATRIX_DIM, m.as_ref()))
                }, else Err(no_group()));
            }
        }
        let q = array_of(slf)?;
        let kw = PyDict::new(py);
        kw.set_item("out", out.as_ref())?;
        kernel(py, "as_matrix", g, &[&q], Some(&kw), || {
            crate::ops::as_matrix(py, g, &q, out.as_ref())
        })
    }

    /// The adjoint matrices `Ad(X)` `(..., dof, dof)`.
    fn adjoint<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let g = gid_of(slf);
        if let Some((a, f32)) = single(slf, g) {
            return with_one!(f32, g, G => {
                let d = G::DOF;
                jac_array(py, d, d, el::<G>(&a).adjoint().as_ref())
            }, else Err(no_group()));
        }
        let q = array_of(slf)?;
        kernel(py, "adjoint", g, &[&q], None, || {
            crate::ops::adjoint(py, g, &q)
        })
    }

    /// The group action on points `(..., point_dim)`, broadcast; with
    /// `jacobians=True`, `(p', J_self, J_point)`; `out`: an array to write
    /// into (it may be `points` itself).
    #[pyo3(signature = (points, jacobians=false, out=None))]
    fn act<'py>(
        slf: &Bound<'py, Self>,
        points: &Bound<'py, PyAny>,
        jacobians: bool,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let g = gid_of(slf);
        if jacobians && out.is_some() {
            return Err(PyValueError::new_err(
                "act: out= is not supported with jacobians=True",
            ));
        }
        if out.is_none() {
            if let (Some((a, f32)), Some((p, pf32))) =
                (single(slf, g), vector(points, point_dim(g), false))
            {
                if pf32 == f32 {
                    return with_one!(f32, g, G => {
                        let x = el::<G>(&a);
                        let v = point_of::<G>(&p);
                        if !jacobians {
                            Ok(vec_array(py, x.act(&v).as_ref()))
                        } else {
                            let (y, jx, jp) = x.act_jac(&v);
                            let n = G::POINT_DIM;
                            tuple_of(py, vec![vec_array(py, y.as_ref()), jac_array(py, n, G::DOF, jx.as_ref())?, jac_array(py, n, n, jp.as_ref())?])
                        }
                    }, else Err(no_group()));
                }
            }
        }
        let q = array_of(slf)?;
        if jacobians {
            return kernel(py, "act_jac", g, &[&q, points], None, || {
                crate::ops::act_jac(py, g, &q, points)
            });
        }
        let kw = PyDict::new(py);
        kw.set_item("out", out.as_ref())?;
        kernel(py, "act", g, &[&q, points], Some(&kw), || {
            crate::ops::act(py, g, &q, points, out.as_ref())
        })
    }

    /// The exponential map: tangent vectors `(..., dof)` → elements; with
    /// `jacobians=True`, `(X, J_r(τ))`.
    #[classmethod]
    #[pyo3(signature = (tangent, jacobians=false))]
    fn exp<'py>(
        cls: &Bound<'py, PyType>,
        tangent: &Bound<'py, PyAny>,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        let g = class_gid(cls);
        if let Some((v, f32)) = vector(tangent, dof(g), true) {
            return with_one!(f32, g, G => {
                let tau = tangent_of::<G>(&v);
                if !jacobians {
                    new_inline(cls, g, pad(G::exp(&tau).params().as_ref(), f32))
                } else {
                    let (x, j) = G::exp_jac(&tau);
                    let d = G::DOF;
                    tuple_of(py, vec![new_inline(cls, g, pad(x.params().as_ref(), f32))?, jac_array(py, d, d, j.as_ref())?])
                }
            }, else Err(no_group()));
        }
        if g == NONE {
            return Err(no_group());
        }
        if jacobians {
            let r = kernel(py, "exp_jac", g, &[tangent], None, || {
                crate::ops::exp_jac(py, g, tangent)
            })?;
            wrap_first(cls, r)
        } else {
            let r = kernel(py, "exp", g, &[tangent], None, || {
                crate::ops::exp(py, g, tangent)
            })?;
            new_with_array(cls, r)
        }
    }
}

impl Element {
    /// compose and between: one element inline, else the batch kernel, else
    /// the coerced kernel.
    fn pair_op<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
        jacobians: bool,
        op: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let o = same_group(slf, other, op)?;
        let g = gid_of(slf);
        let t = slf.get_type();
        let between = op == "between";
        if let Some(((a, f32), b)) = single_pair(slf, &o, g) {
            return with_one!(f32, g, G => {
                let (x, y) = (el::<G>(&a), el::<G>(&b));
                if !jacobians {
                    let z = if between { x.between(&y) } else { x.compose(&y) };
                    new_inline(&t, g, pad(z.params().as_ref(), f32))
                } else {
                    let (z, ja, _) = if between { x.between_jac(&y) } else { x.compose_jac(&y) };
                    let d = G::DOF;
                    tuple_of(py, vec![new_inline(&t, g, pad(z.params().as_ref(), f32))?, jac_array(py, d, d, ja.as_ref())?, eye_of::<G>(py, g)?])
                }
            }, else unreachable!());
        }
        let (qa, qb) = (array_of(slf)?, array_of(&o)?);
        let r = match (between, jacobians) {
            (false, false) => kernel(py, "compose", g, &[&qa, &qb], None, || {
                crate::ops::compose(py, g, &qa, &qb)
            }),
            (true, false) => kernel(py, "between", g, &[&qa, &qb], None, || {
                crate::ops::between(py, g, &qa, &qb)
            }),
            (false, true) => kernel(py, "compose_jac", g, &[&qa, &qb], None, || {
                crate::ops::compose_jac(py, g, &qa, &qb)
            }),
            (true, true) => kernel(py, "between_jac", g, &[&qa, &qb], None, || {
                crate::ops::between_jac(py, g, &qa, &qb)
            }),
        }?;
        if jacobians {
            wrap_first(&t, r)
        } else {
            new_with_array(&t, r)
        }
    }
}

fn no_group() -> PyErr {
    PyTypeError::new_err("this class is not a liekit group class")
}
