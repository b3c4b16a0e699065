//! `_core.Element`: the compiled base class of the Python group classes.
//!
//! It holds an element's parameters, either as the frozen NumPy array the
//! Python layer reads as `_q`, or, for a single element made by one of the
//! fast paths below, inline (the array is then built on first access of `_q`
//! and cached).
//!
//! The public operations `a @ b`, `compose`, `between`, `minus`, `plus`,
//! `inverse`, `log`, `exp`, `act`, `as_matrix` and `adjoint` are methods of
//! this class, for every group; their doc comments below are the Python
//! docstrings users see (`help(liekit.SO3.compose)`). Each call takes one of
//! three paths:
//!
//! 1. one element (float64, or float32 with float32 operands): the core
//!    operation (or its `*_jac` method) runs inline, with no Python code and
//!    no intermediate array;
//! 2. anything else: the batch kernel of the operation table
//!    (`crate::ops`, `_core.<op>(gid, ...)`, or `_core.<op>_jac` with
//!    `jacobians=True`), on the stored parameter array;
//! 3. if that kernel refuses its inputs with a `TypeError` (a list, integers,
//!    mixed float32/float64, non-contiguous or unaligned arrays): the one
//!    generic fallback `liekit._base._coerced`, which converts the inputs and
//!    calls the same kernel again.
//!
//! The group is read from the class attribute `_gid` (an index of
//! `_core.GROUPS`: 0 SO2, 1 SE2, 2 SO3, 3 SE3) and cached per class; on a
//! class without it the operations raise.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyAttributeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};

use liekit::lie::Array;
use liekit::{LieGroup, Real};

/// The most parameters of any group (SE3: quaternion + translation).
const MAXP: usize = 7;
/// No group: a class without `_gid` (the operations raise), or no inline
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

/// The base class of `liekit.SO2`, `SE2`, `SO3` and `SE3`: the parameters
/// and the operations every group shares (the Python subclasses, via
/// `liekit._base.LieGroup`, add the constructors and conversions).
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
    if let Some(r) = vector_exact(x, n, finite) {
        return r;
    }
    if let Ok(a) = x.cast::<PyArray1<f64>>() {
        return read(a, n, finite).map(|v| (v, false));
    }
    let a = x.cast::<PyArray1<f32>>().ok()?;
    read(a, n, finite).map(|v| (v, true))
}

/// [`vector`] for an object whose type is exactly `numpy.ndarray` (the
/// parameter arrays liekit makes, and most user arrays), read through the
/// array struct: no subtype walk or dtype object comparison (≈ 250
/// instructions per element operation before). `None` for any other type,
/// which then takes the general path.
#[inline]
fn vector_exact(x: &Bound<'_, PyAny>, n: usize, finite: bool) -> Option<Option<One>> {
    use numpy::npyffi;
    let py = x.py();
    // SAFETY: the type pointer is compared before the object is read as an
    // ndarray; the fields read are those of every NumPy version's array and
    // descriptor structs, with the GIL held.
    unsafe {
        let ptr = x.as_ptr();
        let nd_type = npyffi::get_type_object(py, npyffi::NpyTypes::PyArray_Type);
        if pyo3::ffi::Py_TYPE(ptr) != nd_type {
            return None;
        }
        let a = &(*(ptr as *mut npyffi::PyArrayObject)).fields;
        let want = npyffi::NPY_ARRAY_C_CONTIGUOUS | npyffi::NPY_ARRAY_ALIGNED;
        if n == 0 || a.nd != 1 || *a.dimensions != n as npyffi::npy_intp || a.flags & want != want {
            return Some(None);
        }
        let d = &(*a.descr).fields;
        if d.byteorder == b'>' as std::os::raw::c_char {
            return Some(None);
        }
        let mut v = [0.0; MAXP];
        let f32 = match d.type_num {
            t if t == npyffi::NPY_TYPES::NPY_DOUBLE as std::os::raw::c_int => {
                let s = std::slice::from_raw_parts(a.data as *const f64, n);
                v[..n].copy_from_slice(s);
                false
            }
            t if t == npyffi::NPY_TYPES::NPY_FLOAT as std::os::raw::c_int => {
                let s = std::slice::from_raw_parts(a.data as *const f32, n);
                for (d, &x) in v.iter_mut().zip(s) {
                    *d = x.into();
                }
                true
            }
            _ => return Some(None),
        };
        if finite && !v.iter().all(|x| x.is_finite()) {
            return Some(None);
        }
        Some(Some((v, f32)))
    }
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
    if !t.is_subclass_of::<Element>()? {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{} is not a liekit group class",
            t.name()?
        )));
    }
    new_of_subclass(t)
}

/// [`new_of`] for a class known to be `Element` or a subclass of it (the
/// class of an element, or the class a classmethod of `Element` was called
/// on): no subtype check.
fn new_of_subclass<'py>(t: &Bound<'py, PyType>) -> PyResult<Bound<'py, Element>> {
    let py = t.py();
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
    // SAFETY: made by Element's tp_new for a subclass of Element.
    Ok(unsafe { obj.cast_into_unchecked::<Element>() })
}

/// A new element of class `t` and group `gid` holding `p` inline.
fn new_inline<'py>(t: &Bound<'py, PyType>, gid: u8, (p, f32): One) -> PyResult<Bound<'py, PyAny>> {
    let obj = new_of_subclass(t)?;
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
    let obj = new_of_subclass(t)?;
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
    if other.get_type_ptr() == slf.get_type_ptr() {
        // the same class: an Element subclass (the common case, no subtype walk)
        if gid_of(slf) != NONE {
            // SAFETY: `other` has the type of `slf`, a subclass of Element.
            return Ok(unsafe { other.cast_unchecked::<Element>() }.clone());
        }
    }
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

/// A fresh, writeable `rows × cols` matrix holding `data` (row-major): one
/// element's matrix or Jacobian.
fn mat_array<'py, T: numpy::Element + Copy>(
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
    if r.is_some() && !cls.is_subclass_of::<Element>()? {
        // a class with a `_gid` attribute that is not a group class
        return Err(no_group());
    }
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

    /// `self @ other`: the group product `self ∘ other`, as `self.compose(other)`.
    ///
    /// `(a @ b).act(p) == a.act(b.act(p))`: `b` is applied first. Batch shapes
    /// broadcast; the formulas and dtype rules are those of `compose` (this is
    /// `compose` without Jacobians).
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     `other` is an element of another group (`SO3 @ SE3`), or an array or
    ///     list (`X @ points`): '@' composes elements, `X.act(points)` transforms
    ///     points. For other operands Python's `NotImplemented` protocol applies.
    fn __matmul__<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        if other.get_type_ptr() != slf.get_type_ptr() && other.cast::<Element>().is_err() {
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

    /// `array @ element`: a `TypeError` that says what to use (`@` composes
    /// elements; `element.act(points)` transforms points). Defined here, not
    /// in Python, so the subclasses keep the compiled `@` slot.
    fn __rmatmul__<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        if other.cast::<Element>().is_err() {
            let n = slf.get_type().name()?;
            return Err(PyTypeError::new_err(format!(
                "array @ {n}: '@' composes group elements; transform points with element.act(points)"
            )));
        }
        Ok(py.NotImplemented().into_bound(py))
    }

    /// Group product `Z = self ∘ other` (`other` applied first); also `self @ other`.
    ///
    /// `Z.act(p) == self.act(other.act(p))`. Per group: SO3 the Hamilton
    /// quaternion product, SO2 the complex product (each renormalized by one
    /// Newton step, so long chains of products stay on the group); SE3 and SE2
    /// `(R₁, t₁) ∘ (R₂, t₂) = (R₁R₂, t₁ + R₁t₂)`.
    ///
    /// Parameters
    /// ----------
    /// other : element of the same class
    ///     Its batch shape broadcasts with `self.shape` (NumPy's rules).
    /// jacobians : bool, default False
    ///     Also return the Jacobians with respect to `self` and `other`.
    ///
    /// Returns
    /// -------
    /// Z : element of the same class
    ///     Batch shape `np.broadcast_shapes(self.shape, other.shape)`.
    /// J_self : ndarray, shape `Z.shape + (dof, dof)`
    ///     Only with `jacobians=True`: `Ad(other⁻¹) = Ad(other)⁻¹` (eq. 64).
    /// J_other : ndarray, shape `Z.shape + (dof, dof)`
    ///     Only with `jacobians=True`: the identity (eq. 65), as a read-only
    ///     view of one shared identity (zero strides over the batch axes, as
    ///     `np.broadcast_to(np.eye(dof), shape)`); `np.array(J_other)` gives a
    ///     writeable copy.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     `other` is not an element of the same group.
    /// ValueError
    ///     The batch shapes do not broadcast.
    ///
    /// Notes
    /// -----
    /// dtype: float32 operands give float32, float64 operands float64; a float32
    /// element with a float64 one is promoted to float64 first (renormalized in
    /// float64), so the result is float64, at float64 accuracy.
    ///
    /// Jacobians are right Jacobians (Solà, Deray, Atchuthan 2018, "A micro Lie
    /// theory for state estimation in robotics", arXiv:1812.01537, eq. 41): `J`
    /// of `f` at `X` satisfies `f(X ∘ Exp(δ)) ≈ f(X) ∘ Exp(J δ)` (`f(X) + J δ`
    /// for vector-valued `f`). They run in the core's fused kernels, one pass
    /// for the value and its Jacobians.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from liekit import SO3
    /// >>> a, b = SO3.rz(0.5), SO3.rz(0.25)
    /// >>> (a @ b).log()
    /// array([0.  , 0.  , 0.75])
    /// >>> z, j_a, j_b = a.compose(SO3.random(4, rng=0), jacobians=True)
    /// >>> z.shape, j_a.shape, j_b.flags.writeable
    /// ((4,), (4, 3, 3), False)
    #[pyo3(signature = (other, jacobians=false))]
    fn compose<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        Element::pair_op(slf, other, jacobians, "compose")
    }

    /// `Z = self⁻¹ ∘ other`: the motion from `self` to `other` (`self @ Z == other`).
    ///
    /// Per group: SO3, SO2 `R_selfᵀ R_other`; SE3, SE2
    /// `(R₁ᵀR₂, R₁ᵀ(t₂ − t₁))` with `(R₁, t₁) = self`, `(R₂, t₂) = other`: the
    /// translations are subtracted before the one rotation, so nearby poses far
    /// from the origin keep their full relative accuracy (`self.inverse() @
    /// other` rotates both translations and loses it).
    ///
    /// Parameters
    /// ----------
    /// other : element of the same class
    ///     Its batch shape broadcasts with `self.shape`.
    /// jacobians : bool, default False
    ///     Also return the Jacobians with respect to `self` and `other`.
    ///
    /// Returns
    /// -------
    /// Z : element of the same class
    ///     Batch shape `np.broadcast_shapes(self.shape, other.shape)`.
    /// J_self : ndarray, shape `Z.shape + (dof, dof)`
    ///     Only with `jacobians=True`: `−Ad(Z⁻¹)` (eqs. 62, 64, 65 by the chain
    ///     rule).
    /// J_other : ndarray, shape `Z.shape + (dof, dof)`
    ///     Only with `jacobians=True`: the identity, as a read-only view of one
    ///     shared identity (zero strides over the batch axes, as
    ///     `np.broadcast_to(np.eye(dof), shape)`); `np.array(J_other)` gives a
    ///     writeable copy.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     `other` is not an element of the same group.
    /// ValueError
    ///     The batch shapes do not broadcast.
    ///
    /// Notes
    /// -----
    /// dtype: float32 operands give float32, float64 operands float64; a float32
    /// element with a float64 one is promoted to float64 first (renormalized in
    /// float64), so the result is float64, at float64 accuracy.
    ///
    /// Jacobians are right Jacobians (Solà, Deray, Atchuthan 2018, "A micro Lie
    /// theory for state estimation in robotics", arXiv:1812.01537, eq. 41): `J`
    /// of `f` at `X` satisfies `f(X ∘ Exp(δ)) ≈ f(X) ∘ Exp(J δ)` (`f(X) + J δ`
    /// for vector-valued `f`). They run in the core's fused kernels, one pass
    /// for the value and its Jacobians.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from liekit import SE2
    /// >>> a = SE2.from_xy_theta(1.0, 2.0, np.pi / 2)
    /// >>> b = SE2.from_xy_theta(1.0, 3.0, np.pi / 2)
    /// >>> np.round(a.between(b).params, 12)   # one unit ahead, along a's x axis
    /// array([1., 0., 1., 0.])
    #[pyo3(signature = (other, jacobians=false))]
    fn between<'py>(
        slf: &Bound<'py, Self>,
        other: &Bound<'py, PyAny>,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        Element::pair_op(slf, other, jacobians, "between")
    }

    /// `τ = self ⊖ other`: the tangent vector from `other` to `self`.
    ///
    /// `side="right"`: `τ = Log(other⁻¹ ∘ self)` (in `other`'s local frame);
    /// `side="left"`: `τ = Log(self ∘ other⁻¹)` (in the global frame). Either
    /// way `other.plus(self.minus(other, side), side)` equals `self`. The right
    /// minus is `Log` of `other.between(self)`, with its accuracy for SE(n);
    /// `Log` is the principal value (see `log`).
    ///
    /// Parameters
    /// ----------
    /// other : element of the same class
    ///     Its batch shape broadcasts with `self.shape`.
    /// side : {"right", "left"}, default "right"
    ///     Which minus.
    /// jacobians : bool, default False
    ///     Also return the Jacobians with respect to `self` and `other`.
    ///
    /// Returns
    /// -------
    /// tau : ndarray, shape `batch + (dof,)`
    ///     `batch = np.broadcast_shapes(self.shape, other.shape)`; SE(n) tangents
    ///     are `[ρ, φ]`, translation part first.
    /// J_self, J_other : ndarray, shape `batch + (dof, dof)`
    ///     Only with `jacobians=True`. Right minus (eqs. 181–182):
    ///     `J_self = J_r⁻¹(τ)`, `J_other = −J_l⁻¹(τ)`. Left minus:
    ///     `J_self = J_r⁻¹(τ) Ad(other)`, `J_other = −J_self`.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     `other` is not an element of the same group.
    /// ValueError
    ///     `side` is neither "right" nor "left", or the batch shapes do not
    ///     broadcast.
    ///
    /// Notes
    /// -----
    /// dtype: float32 operands give float32, float64 operands float64; a float32
    /// element with a float64 one is promoted to float64 first (renormalized in
    /// float64), so the result is float64, at float64 accuracy.
    ///
    /// Jacobians are right Jacobians (Solà, Deray, Atchuthan 2018, "A micro Lie
    /// theory for state estimation in robotics", arXiv:1812.01537, eq. 41): `J`
    /// of `f` at `X` satisfies `f(X ∘ Exp(δ)) ≈ f(X) ∘ Exp(J δ)` (`f(X) + J δ`
    /// for vector-valued `f`). They run in the core's fused kernels, one pass
    /// for the value and its Jacobians.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from liekit import SO3
    /// >>> a, b = SO3.rz(0.75), SO3.rz(0.25)
    /// >>> a.minus(b)
    /// array([0. , 0. , 0.5])
    /// >>> bool(b.plus(a.minus(b, side="left"), side="left").isclose(a))
    /// True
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
                    tuple_of(py, vec![vec_array(py, t.as_ref()), mat_array(py, d, d, jx.as_ref())?, mat_array(py, d, d, jy.as_ref())?])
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

    /// `Y = self ⊕ τ`: the element reached from `self` along the tangent `τ`.
    ///
    /// `side="right"`: `Y = self ∘ Exp(τ)` (`τ` in `self`'s local frame);
    /// `side="left"`: `Y = Exp(τ) ∘ self` (`τ` in the global frame). The inverse
    /// of `minus` on the same side.
    ///
    /// Parameters
    /// ----------
    /// tangent : array_like, shape `(..., dof)`
    ///     Tangent vectors (SE(n): `[ρ, φ]`, translation part first); their batch
    ///     shape broadcasts with `self.shape`.
    /// side : {"right", "left"}, default "right"
    ///     Which plus.
    /// jacobians : bool, default False
    ///     Also return the Jacobians with respect to `self` and `tangent`.
    ///
    /// Returns
    /// -------
    /// Y : element of the same class
    ///     Batch shape `np.broadcast_shapes(self.shape, tangent.shape[:-1])`.
    /// J_self, J_tangent : ndarray, shape `Y.shape + (dof, dof)`
    ///     Only with `jacobians=True`. Right plus (eqs. 179–180):
    ///     `J_self = Ad(Exp(τ))⁻¹ = Ad(Exp(−τ))`, `J_tangent = J_r(τ)`. Left plus
    ///     (right perturbations of `self` and `Y`): `J_self = I`, as a read-only
    ///     view of one shared identity (zero strides over the batch axes, as
    ///     `np.broadcast_to(np.eye(dof), shape)`; `np.array(J_self)` gives a
    ///     writeable copy), and `J_tangent = Ad(Y⁻¹) J_l(τ)`.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     `side` is neither "right" nor "left"; `tangent` has the wrong trailing
    ///     shape or a NaN or infinite entry (the message names its index); the
    ///     batch shapes do not broadcast.
    ///
    /// Notes
    /// -----
    /// dtype: a float32 element with float32 tangents gives float32, float64 with
    /// float64 gives float64; mixed float32/float64 operands are promoted to
    /// float64 first (a float32 element renormalized in float64), so the result is
    /// float64, at float64 accuracy; lists and integer arrays become float64.
    ///
    /// Jacobians are right Jacobians (Solà, Deray, Atchuthan 2018, "A micro Lie
    /// theory for state estimation in robotics", arXiv:1812.01537, eq. 41): `J`
    /// of `f` at `X` satisfies `f(X ∘ Exp(δ)) ≈ f(X) ∘ Exp(J δ)` (`f(X) + J δ`
    /// for vector-valued `f`). They run in the core's fused kernels, one pass
    /// for the value and its Jacobians.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from liekit import SO3
    /// >>> y = SO3.rz(0.25).plus([0.0, 0.0, 0.5])
    /// >>> y.log()
    /// array([0.  , 0.  , 0.75])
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
                            let jx = if left { eye_of::<G>(py, g)? } else { mat_array(py, d, d, jx.as_ref())? };
                            tuple_of(py, vec![new_inline(&t, g, pad(y.params().as_ref(), f32))?, jx, mat_array(py, d, d, jt.as_ref())?])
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

    /// The group inverse `X⁻¹` (`X @ X.inverse()` is the identity); alias `inv`.
    ///
    /// Per group: SO3 the conjugate quaternion `[−x, −y, −z, w]`; SO2
    /// `[cos θ, −sin θ]`; SE3, SE2 `(R, t)⁻¹ = (Rᵀ, −Rᵀ t)`.
    ///
    /// Parameters
    /// ----------
    /// jacobians : bool, default False
    ///     Also return the Jacobian with respect to `self`.
    ///
    /// Returns
    /// -------
    /// Xinv : element of the same class
    ///     The same batch shape and dtype as `self`.
    /// J : ndarray, shape `self.shape + (dof, dof)`
    ///     Only with `jacobians=True`: `−Ad(X)` (eq. 62).
    ///
    /// Notes
    /// -----
    /// Jacobians are right Jacobians (Solà, Deray, Atchuthan 2018, "A micro Lie
    /// theory for state estimation in robotics", arXiv:1812.01537, eq. 41): `J`
    /// of `f` at `X` satisfies `f(X ∘ Exp(δ)) ≈ f(X) ∘ Exp(J δ)` (`f(X) + J δ`
    /// for vector-valued `f`). They run in the core's fused kernels, one pass
    /// for the value and its Jacobians.
    ///
    /// Examples
    /// --------
    /// >>> from liekit import SO3
    /// >>> x = SO3.rz(0.5)
    /// >>> float(x.inverse().log()[2])
    /// -0.5
    /// >>> bool((x @ x.inverse()).isclose(SO3.identity()))
    /// True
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
                    tuple_of(py, vec![new_inline(&t, g, pad(y.params().as_ref(), f32))?, mat_array(py, d, d, j.as_ref())?])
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

    /// The logarithm map `τ = Log(X)`: tangent vectors, the principal value.
    ///
    /// Per group:
    ///
    /// SO3: the rotation vector `ω = θ u` with `θ = 2 atan2(‖v‖, |w|) ∈ [0, π]`
    /// and `ω = sign(w) θ v / ‖v‖` for the quaternion `[v, w]` (a series for
    /// small `‖v‖`; not the arccos of the trace, which loses accuracy near 0 and
    /// π). At exactly π both `±π u` are correct; the sign of the stored
    /// quaternion picks one.
    /// SO2: `θ = atan2(sin θ, cos θ) ∈ (−π, π]`.
    /// SE3, SE2: `τ = [ρ, φ]` (translation part first) with `φ = Log(R)` and
    /// `ρ = V(φ)⁻¹ t`; SE3 `V⁻¹ = I − ½[φ]× + D[φ]×²`,
    /// `D = (1 − (θ/2) cot(θ/2))/θ²`; SE2 `V⁻¹ = [[α, β], [−β, α]]`,
    /// `α = (θ/2) cot(θ/2)`, `β = θ/2` (Solà et al., App. C, D; the
    /// coefficients are evaluated without cancellation, see docs/groups.md).
    ///
    /// Parameters
    /// ----------
    /// jacobians : bool, default False
    ///     Also return the Jacobian `J_r⁻¹(τ)`.
    /// out : ndarray, optional
    ///     A writeable, C-contiguous, aligned array of shape
    ///     `self.shape + (dof,)` and the element's dtype to write `τ` into (it is
    ///     returned). Not with `jacobians=True`.
    ///
    /// Returns
    /// -------
    /// tau : ndarray, shape `self.shape + (dof,)`
    ///     In the element's dtype.
    /// J : ndarray, shape `self.shape + (dof, dof)`
    ///     Only with `jacobians=True`: `J_r⁻¹(τ)` (eq. 71),
    ///     `Log(X ∘ Exp(δ)) ≈ τ + J_r⁻¹(τ) δ` (SO3: eq. 144,
    ///     `I + ½[ω]× + D[ω]×²`). Finite for every principal value.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     `out` together with `jacobians=True`, or an `out` of the wrong shape,
    ///     dtype or layout.
    ///
    /// Examples
    /// --------
    /// >>> from liekit import SO3
    /// >>> SO3.rx(0.5).log()
    /// array([0.5, 0. , 0. ])
    /// >>> tau, j = SO3.rx(0.5).log(jacobians=True)
    /// >>> j.shape
    /// (3, 3)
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
                        Ok(vec_array(py, x.log_as_batch().as_ref()))
                    } else {
                        let (t, j) = x.log_jac();
                        let d = G::DOF;
                        tuple_of(py, vec![vec_array(py, t.as_ref()), mat_array(py, d, d, j.as_ref())?])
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

    /// The matrix representations, shape `self.shape + (n, n)`, `n = matrix_dim`.
    ///
    /// Per group: SO3 the rotation matrix
    /// `R = ((w² − ‖v‖²) I + 2vvᵀ + 2w[v]×)/‖q‖²` of the quaternion `q = [v, w]`
    /// (3×3); SO2 `[[cos θ, −sin θ], [sin θ, cos θ]]`; SE3, SE2 the homogeneous
    /// matrix `[[R, t], [0, 1]]` (4×4, 3×3). `G.from_matrix` is the inverse.
    ///
    /// Parameters
    /// ----------
    /// out : ndarray, optional
    ///     A writeable, C-contiguous, aligned array of shape
    ///     `self.shape + (n, n)` and the element's dtype to fill (it is returned).
    ///
    /// Returns
    /// -------
    /// ndarray, shape `self.shape + (n, n)`
    ///     In the element's dtype; a fresh array unless `out` is given.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     An `out` of the wrong shape, dtype or layout.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from liekit import SE2
    /// >>> SE2.from_xy_theta(1.0, 2.0, np.pi / 2).as_matrix().round(12)
    /// array([[ 0., -1.,  1.],
    ///        [ 1.,  0.,  2.],
    ///        [ 0.,  0.,  1.]])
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
                    mat_array(py, G::MATRIX_DIM, G::MATRIX_DIM, m.as_ref())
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

    /// The adjoint matrices `Ad(X)`, shape `self.shape + (dof, dof)`.
    ///
    /// `Ad(X)` maps tangents at `X` to tangents at the identity:
    /// `X ∘ Exp(τ) = Exp(Ad(X) τ) ∘ X` (Solà et al. 2018, Sec. III). Per group:
    /// SO3 `R`; SE3 `[[R, [t]×R], [0, R]]`; SO2 `[[1]]`; SE2
    /// `[[R, −[1]× t], [0, 1]]` with `[1]× = [[0, −1], [1, 0]]`.
    ///
    /// Returns
    /// -------
    /// ndarray, shape `self.shape + (dof, dof)`
    ///     In the element's dtype; a fresh, writeable array.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from liekit import SO3
    /// >>> r = SO3.rz(0.5)
    /// >>> bool(np.allclose(r.adjoint(), r.as_matrix()))   # SO3: Ad(R) = R
    /// True
    fn adjoint<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let g = gid_of(slf);
        if let Some((a, f32)) = single(slf, g) {
            return with_one!(f32, g, G => {
                let d = G::DOF;
                mat_array(py, d, d, el::<G>(&a).adjoint().as_ref())
            }, else Err(no_group()));
        }
        let q = array_of(slf)?;
        kernel(py, "adjoint", g, &[&q], None, || {
            crate::ops::adjoint(py, g, &q)
        })
    }

    /// The group action on points: `R p` (SO3, SO2) or `R p + t` (SE3, SE2); alias `apply`.
    ///
    /// `(a @ b).act(p) == a.act(b.act(p))`.
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape `(..., point_dim)`
    ///     Their batch shape broadcasts with `self.shape`.
    /// jacobians : bool, default False
    ///     Also return the Jacobians with respect to `self` and the points.
    /// out : ndarray, optional
    ///     A writeable, C-contiguous, aligned array of the result's shape and
    ///     dtype to write into (it is returned). It may be `points` itself, for
    ///     an in-place update (then no broadcasting of the points); it may not
    ///     otherwise overlap them. Not with `jacobians=True`.
    ///
    /// Returns
    /// -------
    /// moved : ndarray, shape `batch + (point_dim,)`
    ///     `batch = np.broadcast_shapes(self.shape, points.shape[:-1])`.
    /// J_self : ndarray, shape `batch + (point_dim, dof)`
    ///     Only with `jacobians=True`, for a right perturbation of the element:
    ///     SO3 `−R[p]×`; SE3 `[R, −R[p]×]`; SO2 `R[1]× p`; SE2 `[R, R[1]× p]`,
    ///     `[1]× = [[0, −1], [1, 0]]`.
    /// J_points : ndarray, shape `batch + (point_dim, point_dim)`
    ///     Only with `jacobians=True`: `R`.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     The points have the wrong trailing shape; the batch shapes do not
    ///     broadcast; `out` together with `jacobians=True`, or an `out` of the
    ///     wrong shape, dtype or layout, or overlapping the points.
    ///
    /// Notes
    /// -----
    /// dtype: NumPy's promotion of the element's and the points' dtypes (float32
    /// elements with float32 points give float32; integer points become
    /// float64); mixed float32/float64 is computed in float64.
    ///
    /// Jacobians are right Jacobians (Solà, Deray, Atchuthan 2018, "A micro Lie
    /// theory for state estimation in robotics", arXiv:1812.01537, eq. 41): `J`
    /// of `f` at `X` satisfies `f(X ∘ Exp(δ)) ≈ f(X) ∘ Exp(J δ)` (`f(X) + J δ`
    /// for vector-valued `f`). They run in the core's fused kernels, one pass
    /// for the value and its Jacobians.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from liekit import SE2
    /// >>> x = SE2.from_xy_theta(1.0, 2.0, np.pi / 2)
    /// >>> x.act([1.0, 0.0])
    /// array([1., 3.])
    /// >>> p, j_x, j_p = x.act(np.zeros((4, 2)), jacobians=True)
    /// >>> p.shape, j_x.shape, j_p.shape
    /// ((4, 2), (4, 2, 3), (4, 2, 2))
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
                            tuple_of(py, vec![vec_array(py, y.as_ref()), mat_array(py, n, G::DOF, jx.as_ref())?, mat_array(py, n, n, jp.as_ref())?])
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

    /// The exponential map `X = Exp(τ)`: elements from tangent vectors (a classmethod).
    ///
    /// Per group:
    ///
    /// SO3: the rotation vector `ω = θ u` gives the quaternion
    /// `[sin(θ/2) u, cos(θ/2)]` (Rodrigues; as `from_rotvec`), exact at θ = 0.
    /// SO2: `[cos θ, sin θ]`.
    /// SE3, SE2: `τ = [ρ, φ]` (translation part first) gives
    /// `(Exp(φ), V(φ) ρ)`; SE3 `V = I + B[φ]× + C[φ]×²`,
    /// `B = (1 − cos θ)/θ²`, `C = (θ − sin θ)/θ³`; SE2 `V = [[A, −B], [B, A]]`,
    /// `A = sin θ/θ`, `B = (1 − cos θ)/θ` (Solà et al., App. C, D; the
    /// coefficients are evaluated without cancellation, see docs/groups.md).
    ///
    /// Parameters
    /// ----------
    /// tangent : array_like, shape `(..., dof)`
    ///     Tangent vectors.
    /// jacobians : bool, default False
    ///     Also return the Jacobian `J_r(τ)`.
    ///
    /// Returns
    /// -------
    /// X : element of the class
    ///     Batch shape `tangent.shape[:-1]`, the tangent's dtype.
    /// J : ndarray, shape `X.shape + (dof, dof)`
    ///     Only with `jacobians=True`: the right Jacobian `J_r(τ)` (eq. 69),
    ///     `Exp(τ + δ) ≈ Exp(τ) ∘ Exp(J_r(τ) δ)` (SO3: eq. 143,
    ///     `I − B[ω]× + C[ω]×²`).
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     `tangent` has the wrong trailing shape, or a NaN or infinite entry
    ///     (the message names its index).
    ///
    /// Notes
    /// -----
    /// dtype: float32 tangents give float32 elements, float64 float64; integers
    /// become float64.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from liekit import SO3
    /// >>> SO3.exp([0.0, 0.0, np.pi / 2]).as_quat()
    /// array([0.        , 0.        , 0.70710678, 0.70710678])
    /// >>> x, j = SO3.exp(np.zeros((5, 3)), jacobians=True)
    /// >>> x.shape, j.shape
    /// ((5,), (5, 3, 3))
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
                    new_inline(cls, g, pad(G::exp_as_batch(&tau).params().as_ref(), f32))
                } else {
                    let (x, j) = G::exp_jac(&tau);
                    let d = G::DOF;
                    tuple_of(py, vec![new_inline(cls, g, pad(x.params().as_ref(), f32))?, mat_array(py, d, d, j.as_ref())?])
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
                    tuple_of(py, vec![new_inline(&t, g, pad(z.params().as_ref(), f32))?, mat_array(py, d, d, ja.as_ref())?, eye_of::<G>(py, g)?])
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
