//! The operation table: every group operation bound once, for every group.
//!
//! Each binding is `_core.<op>(gid, ...)`: `gid` picks the group (the ids and
//! sizes are [`GROUPS`], read by the Python classes), the dtype of the first
//! array picks the scalar type, and one generic kernel (`*_k` below, written
//! once over [`LieGroup`]) runs the core operation over the batch. Sizes come
//! from the trait's constants; nothing is typed per group.
//!
//! Adding an operation to every group: write it in the core (`LieGroup` or
//! its provided methods), write its generic kernel here (usually one call of
//! [`un`], [`bin`], [`un_multi`] or [`bin_multi`]), add one line to the
//! [`ops!`] table at the bottom, its stub to `python/liekit/_core.pyi`
//! (`tests/test_package.py` checks the stubs against [`OPERATIONS`]), and its
//! Python method with its docstring (or an `Element` method, in
//! `element.rs`, for a one-element fast path). Adding a group: one [`group!`]
//! line and one arm of [`with_group!`]. The full recipe, with the reference
//! and accuracy rows and the finite-difference tests, is `docs/extending.md`.

use crate::{bad, freeze, new_out, out_array, out_slice, run, Float, Input};
use liekit::batch::{self, Multi};
use liekit::lie::Array;
use liekit::{LieGroup, Se2, Se3, So2, So3};
use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A group of the table, over both scalar types.
pub(crate) trait Group: 'static {
    /// The group over the scalar `T`.
    type Of<T: Float>: LieGroup<Scalar = T>;
    /// The Python class name.
    const NAME: &'static str;
    /// What the parameters are called in errors (plural).
    const PNAME: &'static str;
    /// What the tangent vectors are called in errors (plural).
    const TNAME: &'static str;
}

macro_rules! group {
    ($s:ident, $G:ident, $name:literal, $p:literal, $t:literal) => {
        pub(crate) struct $s;
        impl Group for $s {
            type Of<T: Float> = $G<T>;
            const NAME: &'static str = $name;
            const PNAME: &'static str = $p;
            const TNAME: &'static str = $t;
        }
    };
}
group!(So2G, So2, "SO2", "parameters", "tangent vectors");
group!(Se2G, Se2, "SE2", "parameters", "tangent vectors");
group!(So3G, So3, "SO3", "quaternions", "rotation vectors");
group!(Se3G, Se3, "SE3", "parameters", "tangent vectors");

/// Runs `$body` with `$G` the [`Group`] of id `$gid` (the one place the
/// groups are listed: their ids are these indices), `$none` for another id.
macro_rules! with_group {
    ($gid:expr, $G:ident => $body:expr, else $none:expr) => {
        match $gid {
            0 => {
                type $G = $crate::ops::So2G;
                $body
            }
            1 => {
                type $G = $crate::ops::Se2G;
                $body
            }
            2 => {
                type $G = $crate::ops::So3G;
                $body
            }
            3 => {
                type $G = $crate::ops::Se3G;
                $body
            }
            _ => $none,
        }
    };
}
pub(crate) use with_group;

/// The number of groups (ids `0..N_GROUPS`).
pub(crate) const N_GROUPS: u8 = 4;

pub(crate) fn unknown(gid: u8) -> PyErr {
    PyValueError::new_err(format!("unknown group id {gid}"))
}

/// `(name, gid, dof, params, point_dim, matrix_dim)` of every group.
pub(crate) fn groups() -> Vec<(&'static str, u8, usize, usize, usize, usize)> {
    fn row<G: Group>(gid: u8) -> (&'static str, u8, usize, usize, usize, usize) {
        type F<G> = <G as Group>::Of<f64>;
        (
            G::NAME,
            gid,
            F::<G>::DOF,
            F::<G>::PARAMS,
            F::<G>::POINT_DIM,
            F::<G>::MATRIX_DIM,
        )
    }
    (0..N_GROUPS)
        .map(|g| with_group!(g, G => row::<G>(g), else unreachable!()))
        .collect()
}

// ------------------------------------------------------------- kernel shapes

type Out<'py> = PyResult<Bound<'py, PyAny>>;

/// `f` over a batch of `A`s (trailing shape `tail`) to `O`s (trailing shape
/// `out_tail`), into `out` when given; `W`: the AVX2 + FMA loop.
#[allow(clippy::too_many_arguments)]
pub(crate) fn un<'py, T: Float, A: Array<T>, O: Array<T>, const W: bool>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    name: &str,
    tail: &[usize],
    out_tail: &[usize],
    out: Option<&Bound<'py, PyAny>>,
    finite: Option<&str>,
    f: impl Fn(&A) -> O + Sync + Send,
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    // (`f` cannot tell whether its inputs were finite: `false` has them checked)
    un_blocks::<T, W>(py, x, name, tail, out_tail, out, finite, |i, o| {
        for (x, oc) in i.chunks_exact(A::LEN).zip(o.chunks_exact_mut(O::LEN)) {
            f(A::from_slice(x)).write_to(oc);
        }
        false
    })
}

/// [`un`] for a kernel over ranges of elements: `f(inputs, outputs)` on
/// contiguous ranges (`tail`'s and `out_tail`'s sizes per element), e.g. a
/// vectorized [`LieGroup::exp_many`]; `f` returns whether its inputs were
/// all finite, so that the check for `finite` costs no pass of its own.
///
/// With `finite` (the name of the inputs for the error), a non-finite input
/// is an error naming the first one, found after the pass when `f` reports
/// one (before it when writing into the caller's `out`, which then stays
/// untouched).
#[allow(clippy::too_many_arguments)]
fn un_blocks<'py, T: Float, const W: bool>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    name: &str,
    tail: &[usize],
    out_tail: &[usize],
    out: Option<&Bound<'py, PyAny>>,
    finite: Option<&str>,
    f: impl Fn(&[T], &mut [T]) -> bool + Sync + Send,
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    let inp = Input::<T>::new(x, name, tail)?;
    let (la, lo) = (tail.iter().product(), out_tail.iter().product());
    if let (Some(what), Some(_)) = (finite, out) {
        crate::check_finite(what, &inp, la)?;
    }
    let out = out_array::<T>(py, out, inp.batch, out_tail, &[inp.arr.as_any()])?;
    let o = out_slice(&out);
    let data = inp.data();
    let all = std::sync::atomic::AtomicBool::new(true);
    run(py, inp.len(), || {
        batch::map_blocks::<T, W>(data, la, o, lo, |i, oc| {
            if !f(i, oc) {
                all.store(false, std::sync::atomic::Ordering::Relaxed);
            }
        })
    });
    if let (false, Some(what)) = (all.into_inner(), finite) {
        crate::check_finite(what, &inp, la)?;
    }
    Ok(out)
}

/// The type of [`bin`]'s absent `one` argument.
type NoPrepared<A, T> = (fn(&A) -> A, fn(&A, &[T], &mut [T]));
/// The type of [`bin`]'s absent `pairs` argument.
type NoPairs<T> = fn(&[T], &[T], &mut [T]);

/// `f` over two broadcast batches (trailing shapes `ta`, `tb`), with two
/// optional faster forms of it. For one `x` against many `y`,
/// `one = (prepare, g)` computes `prepare(x)` once and then
/// `g(&prepared, ys, outs)` over ranges of the `y`s, which must give the bits
/// of `f(x, y)` for each (an element's rotation matrix once, then a
/// vectorized matrix-vector product over the points). Used when `x` holds a
/// single element and the result more than one. `pairs(xs, ys, outs)`, when
/// given, computes `f` of element-wise pairs over ranges (with `f`'s bits):
/// used when the two batches have the same shape.
#[allow(clippy::too_many_arguments)]
fn bin<'py, T: Float, A: Array<T>, B: Array<T>, O: Array<T>, P: Sync, const W: bool>(
    py: Python<'py>,
    (x, xname, ta): (&Bound<'py, PyAny>, &str, &[usize]),
    (y, yname, tb): (&Bound<'py, PyAny>, &str, &[usize]),
    out_tail: &[usize],
    out: Option<&Bound<'py, PyAny>>,
    finite_b: Option<&str>,
    f: impl Fn(&A, &B) -> O + Send + Sync,
    one: Option<(impl Fn(&A) -> P, impl Fn(&P, &[T], &mut [T]) + Sync)>,
    pairs: Option<impl Fn(&[T], &[T], &mut [T]) + Sync + Send>,
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    let x = Input::<T>::new(x, xname, ta)?;
    let y = Input::<T>::new(y, yname, tb)?;
    if let Some(what) = finite_b {
        crate::check_finite(what, &y, B::LEN)?;
    }
    let shape = crate::broadcast(x.batch, y.batch)?;
    let out = out_array::<T>(py, out, &shape, out_tail, &[x.arr.as_any(), y.arr.as_any()])?;
    let o = out_slice(&out);
    let (a, b) = (x.data(), y.data());
    let (sa, sb) = (x.batch, y.batch);
    let n: usize = shape.iter().product();
    if let Some((prepare, g)) = one {
        if x.len() == 1 && n > 1 {
            let pa = prepare(A::from_slice(a));
            run(py, n, || {
                batch::map_blocks::<T, W>(b, B::LEN, o, O::LEN, |i, oc| g(&pa, i, oc))
            });
            return Ok(out);
        }
    }
    if let Some(g) = pairs {
        if sa == sb {
            run(py, n, || {
                batch::zip_blocks::<T, W>((a, A::LEN), (b, B::LEN), o, O::LEN, g)
            });
            return Ok(out);
        }
    }
    run(py, n, || {
        batch::zip_arrays::<T, T, A, B, O, W>(a, sa, b, sb, o, &shape, f)
    });
    Ok(out)
}

/// Fresh outputs of shape `batch + tails[k]` each: C-contiguous views into
/// one allocation, one after the other (with `own_first`, the first output,
/// an element's parameters, in an allocation of its own, so the element owns
/// its memory).
///
/// One allocation rather than one per output: glibc's malloc serves a freed
/// chunk's size from the heap next time, but a set of separate large outputs
/// (a value and two Jacobians) freed together can exceed its trim threshold,
/// so the heap was returned to the system and every call paid fresh page
/// faults: `compose(jacobians=True)` of 4000 SO3 elements took 29 ns per
/// element, 9 ns with one allocation.
fn outs<'py, T: Float>(
    py: Python<'py>,
    batch: &[usize],
    tails: &[&[usize]],
    own_first: bool,
) -> PyResult<Vec<Bound<'py, PyArrayDyn<T>>>> {
    if own_first {
        let mut v = vec![new_out::<T>(py, batch, tails[0])?];
        v.extend(outs::<T>(py, batch, &tails[1..], false)?);
        return Ok(v);
    }
    let n: usize = batch.iter().product();
    let sizes: Vec<usize> = tails
        .iter()
        .map(|t| n * t.iter().product::<usize>())
        .collect();
    let total = sizes.iter().try_fold(0usize, |a, &b| a.checked_add(b));
    let total =
        total.ok_or_else(|| PyValueError::new_err("the result is too large to allocate"))?;
    let base = new_out::<T>(py, &[total], &[])?;
    let mut views = Vec::with_capacity(tails.len());
    let mut offset = 0;
    for (t, &size) in tails.iter().zip(&sizes) {
        let mut shape = batch.to_vec();
        shape.extend_from_slice(t);
        // SAFETY: `offset + size <= total` elements of the fresh base array.
        views.push(unsafe { view_of(py, &base, offset, &shape) });
        offset += size;
    }
    Ok(views)
}

/// A C-contiguous view of `shape` into `base` starting at element `offset`,
/// keeping `base` alive.
///
/// # Safety
/// `offset + prod(shape)` must not exceed `base`'s length.
unsafe fn view_of<'py, T: Float>(
    py: Python<'py>,
    base: &Bound<'py, PyArrayDyn<T>>,
    offset: usize,
    shape: &[usize],
) -> Bound<'py, PyArrayDyn<T>> {
    use numpy::npyffi::{self, PY_ARRAY_API};
    use numpy::{PyArrayDescrMethods, PyArrayMethods};
    let mut dims: Vec<npyffi::npy_intp> = shape.iter().map(|&d| d as npyffi::npy_intp).collect();
    let data = unsafe { base.data().add(offset) };
    let descr = numpy::dtype::<T>(py).into_dtype_ptr();
    let ptr = unsafe {
        PY_ARRAY_API.PyArray_NewFromDescr(
            py,
            npyffi::get_type_object(py, npyffi::NpyTypes::PyArray_Type),
            descr,
            dims.len() as std::os::raw::c_int,
            dims.as_mut_ptr(),
            std::ptr::null_mut(),
            data as *mut std::os::raw::c_void,
            npyffi::NPY_ARRAY_WRITEABLE,
            std::ptr::null_mut(),
        )
    };
    let b = base.clone().into_any().into_ptr();
    // SAFETY: `ptr` is a fresh array; SetBaseObject steals the reference `b`.
    unsafe {
        PY_ARRAY_API.PyArray_SetBaseObject(py, ptr as *mut npyffi::PyArrayObject, b);
        Bound::from_owned_ptr(py, ptr).cast_into_unchecked()
    }
}

/// The outputs as a tuple, the first frozen when `freeze_first` (parameters).
fn tuple<'py, T: Float>(
    py: Python<'py>,
    arrs: Vec<Bound<'py, PyArrayDyn<T>>>,
    freeze_first: bool,
) -> Out<'py> {
    let items: Vec<Bound<'py, PyAny>> = arrs
        .into_iter()
        .enumerate()
        .map(|(i, a)| {
            if i == 0 && freeze_first {
                freeze(a)
            } else {
                a.into_any()
            }
        })
        .collect();
    Ok(PyTuple::new(py, items)?.into_any())
}

/// [`un`] for an operation with its Jacobians: the outputs `tails` (the
/// value first) as a tuple.
fn un_multi<'py, T: Float, A: Array<T>, P: Multi<T>>(
    py: Python<'py>,
    (x, name, tail): (&Bound<'py, PyAny>, &str, &[usize]),
    tails: &[&[usize]],
    freeze_first: bool,
    finite: Option<&str>,
    f: impl Fn(&A) -> P + Sync + Send,
) -> Out<'py> {
    let inp = Input::<T>::new(x, name, tail)?;
    if let Some(what) = finite {
        crate::check_finite(what, &inp, A::LEN)?;
    }
    let arrs = outs::<T>(py, inp.batch, tails, freeze_first)?;
    let slices: Vec<&mut [T]> = arrs.iter().map(|a| out_slice(a)).collect();
    let data = inp.data();
    run(py, inp.len(), || {
        batch::map_multi::<T, A, P, true>(data, slices, f)
    });
    tuple(py, arrs, freeze_first)
}

/// [`bin`] for an operation with its Jacobians (see [`un_multi`]).
fn bin_multi<'py, T: Float, A: Array<T>, B: Array<T>, P: Multi<T>>(
    py: Python<'py>,
    (x, xname, ta): (&Bound<'py, PyAny>, &str, &[usize]),
    (y, yname, tb): (&Bound<'py, PyAny>, &str, &[usize]),
    tails: &[&[usize]],
    freeze_first: bool,
    finite_b: Option<&str>,
    f: impl Fn(&A, &B) -> P + Send + Sync,
) -> Out<'py> {
    let x = Input::<T>::new(x, xname, ta)?;
    let y = Input::<T>::new(y, yname, tb)?;
    if let Some(what) = finite_b {
        crate::check_finite(what, &y, B::LEN)?;
    }
    let shape = crate::broadcast(x.batch, y.batch)?;
    let arrs = outs::<T>(py, &shape, tails, freeze_first)?;
    let slices: Vec<&mut [T]> = arrs.iter().map(|a| out_slice(a)).collect();
    let (a, b) = (x.data(), y.data());
    let (sa, sb) = (x.batch, y.batch);
    let n: usize = shape.iter().product();
    run(py, n, || {
        batch::zip_multi::<T, T, A, B, P, true>(a, sa, b, sb, slices, &shape, f)
    });
    tuple(py, arrs, freeze_first)
}

/// The read-only `d × d` identity of each group and dtype, made once
/// (index `2 · gid + (1 for float32)`).
static EYES: [pyo3::sync::PyOnceLock<Py<PyAny>>; 2 * N_GROUPS as usize] =
    [const { pyo3::sync::PyOnceLock::new() }; 2 * N_GROUPS as usize];

/// The identity Jacobian of every element of a batch of shape `batch`: a
/// read-only view with zero strides over the batch axes of one shared `d × d`
/// identity (as `np.broadcast_to(np.eye(d), batch + (d, d))`): it costs no
/// memory and no time per element. `np.array(J)` is a writeable copy.
pub(crate) fn identity_jacobian<'py, T: Float>(
    py: Python<'py>,
    gid: u8,
    d: usize,
    batch: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    use numpy::npyffi::{self, PY_ARRAY_API};
    use numpy::{PyArrayDescrMethods, PyArrayMethods};
    let f32 = std::mem::size_of::<T>() == 4;
    let cell = &EYES[2 * gid as usize + usize::from(f32)];
    let eye = cell.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
        let e = new_out::<T>(py, &[d, d], &[])?;
        let o = out_slice(&e);
        for (i, x) in o.iter_mut().enumerate() {
            *x = if i % (d + 1) == 0 { T::ONE } else { T::ZERO };
        }
        Ok(freeze(e).unbind())
    })?;
    let eye = eye.bind(py);
    if batch.is_empty() {
        return Ok(eye.clone());
    }
    let e = eye.cast::<PyArrayDyn<T>>()?;
    let size = std::mem::size_of::<T>() as npyffi::npy_intp;
    let mut dims: Vec<npyffi::npy_intp> = batch.iter().map(|&n| n as npyffi::npy_intp).collect();
    dims.extend([d as npyffi::npy_intp, d as npyffi::npy_intp]);
    let mut strides = vec![0 as npyffi::npy_intp; batch.len()];
    strides.extend([d as npyffi::npy_intp * size, size]);
    let descr = numpy::dtype::<T>(py).into_dtype_ptr();
    // SAFETY: a read-only view of the live `d × d` identity, which it keeps
    // alive as its base (SetBaseObject steals the new reference).
    unsafe {
        let ptr = PY_ARRAY_API.PyArray_NewFromDescr(
            py,
            npyffi::get_type_object(py, npyffi::NpyTypes::PyArray_Type),
            descr,
            dims.len() as std::os::raw::c_int,
            dims.as_mut_ptr(),
            strides.as_mut_ptr(),
            e.data() as *mut std::os::raw::c_void,
            0,
            std::ptr::null_mut(),
        );
        let ptr = Bound::from_owned_ptr_or_err(py, ptr)?;
        PY_ARRAY_API.PyArray_SetBaseObject(
            py,
            ptr.as_ptr() as *mut npyffi::PyArrayObject,
            eye.clone().into_ptr(),
        );
        Ok(ptr)
    }
}

/// `(value, J)` of a kernel and the identity: `(value, J, I)` or, with
/// `i_first`, `(value, I, J)`.
fn with_identity<'py, T: Float>(
    py: Python<'py>,
    gid: u8,
    d: usize,
    r: Bound<'py, PyAny>,
    i_first: bool,
) -> Out<'py> {
    let t = r.cast_into::<PyTuple>()?;
    let (v, j) = (t.get_item(0)?, t.get_item(1)?);
    let batch: Vec<usize> = {
        let a = j.cast::<numpy::PyUntypedArray>()?;
        let s = numpy::PyUntypedArrayMethods::shape(a);
        s[..s.len() - 2].to_vec()
    };
    let i = identity_jacobian::<T>(py, gid, d, &batch)?;
    let items = if i_first { [v, i, j] } else { [v, j, i] };
    Ok(PyTuple::new(py, items)?.into_any())
}

// -------------------------------------------------- the generic kernels

/// The sizes of `G`, for tails: `[P]`, `[D]`, `[D, D]`, `[M, M]`, `[N]`.
struct Dims {
    p: [usize; 1],
    d: [usize; 1],
    dd: [usize; 2],
    mm: [usize; 2],
    n: [usize; 1],
    nd: [usize; 2],
    nn: [usize; 2],
}

fn dims<G: LieGroup>() -> Dims {
    let (d, m, n) = (G::DOF, G::MATRIX_DIM, G::POINT_DIM);
    Dims {
        p: [G::PARAMS],
        d: [d],
        dd: [d, d],
        mm: [m, m],
        n: [n],
        nd: [n, d],
        nn: [n, n],
    }
}

fn el<G: LieGroup>(p: &G::Params) -> G {
    G::from_params_unchecked(p)
}

/// The plural names of `G`'s parameters and tangents.
pub(crate) fn names(gid: u8) -> (&'static str, &'static str) {
    with_group!(gid, Gr => (Gr::PNAME, Gr::TNAME), else ("parameters", "tangent vectors"))
}

fn exp_k<'py, G: LieGroup>(py: Python<'py>, gid: u8, v: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let (_, tn) = names(gid);
    let z = dims::<G>();
    un_blocks::<G::Scalar, false>(py, v, tn, &z.d, &z.p, None, Some(singular(tn)), G::exp_many)
        .map(freeze)
}

/// "rotation vectors" → "rotation vector" (errors name one element).
fn singular(plural: &str) -> &str {
    match plural {
        "quaternions" => "quaternion",
        "rotation vectors" => "rotation vector",
        "tangent vectors" => "tangent vector",
        "parameters" => "parameter",
        "matrices" => "matrix",
        "points" => "point",
        other => other,
    }
}

fn log_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    x: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un_blocks::<G::Scalar, false>(py, x, names(gid).0, &z.p, &z.d, out, None, |a, o| {
        G::log_many(a, o);
        true
    })
    .map(|a| a.into_any())
}

fn inverse_k<'py, G: LieGroup>(py: Python<'py>, gid: u8, x: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un::<G::Scalar, G::Params, G::Params, true>(
        py,
        x,
        names(gid).0,
        &z.p,
        &z.p,
        None,
        None,
        #[inline(always)]
        |p| el::<G>(p).inverse().params(),
    )
    .map(freeze)
}

fn as_matrix_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    x: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un_blocks::<G::Scalar, false>(py, x, names(gid).0, &z.p, &z.mm, out, None, |a, o| {
        G::to_matrix_many(a, o);
        true
    })
    .map(|a| a.into_any())
}

fn adjoint_k<'py, G: LieGroup>(py: Python<'py>, gid: u8, x: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un::<G::Scalar, G::Params, G::Jacobian, false>(
        py,
        x,
        names(gid).0,
        &z.p,
        &z.dd,
        None,
        None,
        // not forced inline: measured slower (the 36-entry result)
        |p| el::<G>(p).adjoint(),
    )
    .map(|a| a.into_any())
}

/// A map of tangent vectors to `dof × dof` matrices (ad and the Jacobians).
fn tangent_matrix<'py, G: LieGroup>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: impl Fn(&G::Tangent) -> G::Jacobian + Sync + Send,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un::<G::Scalar, G::Tangent, G::Jacobian, true>(
        py,
        v,
        "tangent vectors",
        &z.d,
        &z.dd,
        None,
        Some("tangent vector"),
        f,
    )
    .map(|a| a.into_any())
}

fn ad_k<'py, G: LieGroup>(py: Python<'py>, _gid: u8, v: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    tangent_matrix::<G>(py, v, G::ad)
}
fn right_jacobian_k<'py, G: LieGroup>(py: Python<'py>, _gid: u8, v: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    let tv = Some("tangent vector");
    // (`W`: the element-wise loops of the groups without a kernel stay AVX2-compiled)
    un_blocks::<G::Scalar, true>(
        py,
        v,
        "tangent vectors",
        &z.d,
        &z.dd,
        None,
        tv,
        G::right_jacobian_many,
    )
    .map(|a| a.into_any())
}
fn right_jacobian_inv_k<'py, G: LieGroup>(
    py: Python<'py>,
    _gid: u8,
    v: &Bound<'py, PyAny>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    tangent_matrix::<G>(py, v, G::right_jacobian_inv)
}
fn left_jacobian_k<'py, G: LieGroup>(py: Python<'py>, _gid: u8, v: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    tangent_matrix::<G>(py, v, G::left_jacobian)
}
fn left_jacobian_inv_k<'py, G: LieGroup>(
    py: Python<'py>,
    _gid: u8,
    v: &Bound<'py, PyAny>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    tangent_matrix::<G>(py, v, G::left_jacobian_inv)
}

fn hat_k<'py, G: LieGroup>(py: Python<'py>, _gid: u8, v: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un::<G::Scalar, G::Tangent, G::Matrix, false>(
        py,
        v,
        "vectors",
        &z.d,
        &z.mm,
        None,
        Some("vector"),
        G::hat,
    )
    .map(|a| a.into_any())
}

fn vee_k<'py, G: LieGroup>(py: Python<'py>, _gid: u8, m: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un::<G::Scalar, G::Matrix, G::Tangent, false>(
        py,
        m,
        "matrices",
        &z.mm,
        &z.d,
        None,
        Some("matrix"),
        G::vee,
    )
    .map(|a| a.into_any())
}

fn from_params_k<'py, G: LieGroup>(py: Python<'py>, gid: u8, x: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let pn = names(gid).0;
    let z = dims::<G>();
    construct_many::<G>(py, x, pn, singular(pn), &z.p, G::from_params_many)
}

fn from_matrix_k<'py, G: LieGroup>(
    py: Python<'py>,
    _gid: u8,
    m: &Bound<'py, PyAny>,
    assume_valid: bool,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    if assume_valid {
        construct::<G, G::Matrix>(
            py,
            m,
            "matrices",
            "matrix",
            &z.mm,
            #[inline(always)]
            |m| Ok(G::from_matrix_unchecked(m)),
        )
    } else {
        construct_many::<G>(py, m, "matrices", "matrix", &z.mm, G::from_matrix_many)
    }
}

/// Validating constructors: the first bad element raises, naming its index.
fn construct<'py, G: LieGroup, A: Array<G::Scalar>>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    plural: &str,
    name: &str,
    tail: &[usize],
    f: impl Fn(&A) -> Result<G, &'static str> + Send + Sync,
) -> Out<'py>
where
    G::Scalar: Float,
{
    construct_many::<G>(py, x, plural, name, tail, |i, o| {
        liekit::lie::try_each::<G, A>(i, o, &f)
    })
}

/// [`construct`] by a constructor of many elements at once (`f(input,
/// params)`, the first bad element's index and why: `from_params_many`,
/// `from_matrix_many`), over the blocks of the batch.
fn construct_many<'py, G: LieGroup>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    plural: &str,
    name: &str,
    tail: &[usize],
    f: impl Fn(&[G::Scalar], &mut [G::Scalar]) -> Result<(), (usize, &'static str)> + Sync,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let inp = Input::<G::Scalar>::new(x, plural, tail)?;
    let out = new_out::<G::Scalar>(py, inp.batch, &[G::PARAMS])?;
    let o = out_slice(&out);
    let data = inp.data();
    let width = tail.iter().product();
    run(py, inp.len(), || {
        batch::try_map_blocks::<G::Scalar, true>(data, width, o, G::PARAMS, &f)
    })
    .map_err(|e| bad(name, inp.batch, e))?;
    Ok(freeze(out))
}

/// Two batches of parameters to `O`s of trailing shape `out_tail`; `pairs`,
/// when given, computes `f` of element-wise pairs over ranges with its bits
/// (see [`bin`]).
fn pair<'py, G: LieGroup, O: Array<G::Scalar>>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    out_tail: &[usize],
    f: impl Fn(&G, &G) -> O + Send + Sync,
    pairs: Option<impl Fn(&[G::Scalar], &[G::Scalar], &mut [G::Scalar]) + Sync + Send>,
) -> PyResult<Bound<'py, PyArrayDyn<G::Scalar>>>
where
    G::Scalar: Float,
{
    let pn = names(gid).0;
    let p = [G::PARAMS];
    bin::<G::Scalar, G::Params, G::Params, O, G::Params, true>(
        py,
        (a, pn, &p),
        (b, pn, &p),
        out_tail,
        None,
        None,
        #[inline(always)]
        |x, y| f(&el::<G>(x), &el::<G>(y)),
        None::<NoPrepared<G::Params, G::Scalar>>,
        pairs,
    )
}

fn compose_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    pair::<G, G::Params>(
        py,
        gid,
        a,
        b,
        &[G::PARAMS],
        #[inline(always)]
        |x, y| x.compose(y).params(),
        // element-wise pairs: the vectorized `compose_many` (the same bits)
        Some(G::compose_many),
    )
    .map(freeze)
}

fn between_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    pair::<G, G::Params>(
        py,
        gid,
        a,
        b,
        &[G::PARAMS],
        #[inline(always)]
        |x, y| x.between(y).params(),
        None::<NoPairs<G::Scalar>>,
    )
    .map(freeze)
}

fn minus_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    left: bool,
) -> Out<'py>
where
    G::Scalar: Float,
{
    pair::<G, G::Tangent>(
        py,
        gid,
        a,
        b,
        &[G::DOF],
        #[inline(always)]
        |x, y| {
            if left {
                x.minus_left(y)
            } else {
                x.minus_right(y)
            }
        },
        None::<NoPairs<G::Scalar>>,
    )
    .map(|a| a.into_any())
}

/// `X ⊕ τ` in two passes: `Exp` of every tangent into a scratch buffer,
/// then the broadcast product (`X ∘ E`, or `E ∘ X` with `left`). The same
/// operations as one fused loop, but each loop stays tight (measured at
/// N = 1e3 for SO3: 17.8 ns per element in two passes, 21 fused).
fn plus_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    x: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    left: bool,
) -> Out<'py>
where
    G::Scalar: Float,
{
    type T<G> = <G as LieGroup>::Scalar;
    let (pn, tn) = names(gid);
    let xi = Input::<T<G>>::new(x, pn, &[G::PARAMS])?;
    let vi = Input::<T<G>>::new(v, tn, &[G::DOF])?;
    crate::check_finite(singular(tn), &vi, G::DOF)?;
    let shape = crate::broadcast(xi.batch, vi.batch)?;
    let mut e = vec![<T<G> as liekit::Real>::ZERO; vi.len() * G::PARAMS];
    let out = new_out::<T<G>>(py, &shape, &[G::PARAMS])?;
    let o = out_slice(&out);
    let (xd, vd) = (xi.data(), vi.data());
    let (sx, sv) = (xi.batch, vi.batch);
    let n: usize = shape.iter().product();
    run(py, n.max(vi.len()), || {
        batch::map_arrays::<T<G>, G::Tangent, G::Params, false>(vd, &mut e, |t| G::exp(t).params());
        if left {
            batch::zip_arrays::<T<G>, T<G>, G::Params, G::Params, G::Params, true>(
                &e,
                sv,
                xd,
                sx,
                o,
                &shape,
                #[inline(always)]
                |q, p| el::<G>(q).compose(&el::<G>(p)).params(),
            )
        } else {
            batch::zip_arrays::<T<G>, T<G>, G::Params, G::Params, G::Params, true>(
                xd,
                sx,
                &e,
                sv,
                o,
                &shape,
                #[inline(always)]
                |p, q| el::<G>(p).compose(&el::<G>(q)).params(),
            )
        }
    });
    Ok(freeze(out))
}

/// Geodesic interpolation `A ∘ Exp(t · Log(A⁻¹ B))` ([`LieGroup::interpolate`])
/// over the three-way broadcast of the batch shapes of `a`, `b` and `t`
/// (`t` has no trailing axis); with `delta`, `b` holds the tangents
/// `δ = Log(A⁻¹ B)` instead (the key deltas of `liekit.Interpolator`).
///
/// Three passes of the broadcasting loops of `batch.rs`, each over two
/// inputs (as [`plus_k`], whose two tight passes measured faster than one
/// fused loop): `δ = Log(A⁻¹ B)` over the broadcast of `a` and `b` (one per
/// pair, not per `t`), then `E = Exp(t δ)` ([`geodesic_step`]) and
/// `A ∘ E` ([`step_from`]) over the whole output: the same operations in the
/// same order as the core method, so the same bits. NaN or infinite `t`
/// raises, naming the index.
fn interpolate_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    delta: bool,
) -> Out<'py>
where
    G::Scalar: Float,
{
    use liekit::lie::{geodesic_step, interpolate_from, step_from};
    type T<G> = <G as LieGroup>::Scalar;
    let (pn, tn) = names(gid);
    let ai = Input::<T<G>>::new(a, pn, &[G::PARAMS])?;
    let bi = if delta {
        let bi = Input::<T<G>>::new(b, tn, &[G::DOF])?;
        crate::check_finite(singular(tn), &bi, G::DOF)?;
        bi
    } else {
        Input::<T<G>>::new(b, pn, &[G::PARAMS])?
    };
    let ti = Input::<T<G>>::new(t, "t", &[])?;
    crate::check_finite("t", &ti, 1)?;
    let pairs = crate::broadcast(ai.batch, bi.batch)?;
    let shape = crate::broadcast(&pairs, ti.batch)?;
    let n: usize = shape.iter().product();
    let np: usize = pairs.iter().product();
    let out = new_out::<T<G>>(py, &shape, &[G::PARAMS])?;
    let o = out_slice(&out);
    let (ad, bd, td) = (ai.data(), bi.data(), ti.data());
    let (sa, sb, st) = (ai.batch, bi.batch, ti.batch);
    let (p, d) = (G::PARAMS, G::DOF);
    let x = |s: &[T<G>], i: usize| el::<G>(G::Params::from_slice(&s[i * p..(i + 1) * p]));
    run(py, n.max(np), || {
        if delta {
            // `a ∘ Exp(t δ)` with the tangents `δ` given (key-frame deltas)
            batch::zip_indices([sa, sb, st], o, &shape, p, |[ia, ib, it], oc| {
                let v = G::Tangent::from_slice(&bd[ib * d..(ib + 1) * d]);
                step_from(&x(ad, ia), &geodesic_step::<G>(v, td[it]))
                    .params()
                    .write_to(oc);
            });
        } else if n == np {
            // one `t` per pair: one fused pass
            batch::zip_indices([sa, sb, st], o, &shape, p, |[ia, ib, it], oc| {
                x(ad, ia)
                    .interpolate(&x(bd, ib), td[it])
                    .params()
                    .write_to(oc);
            });
        } else {
            // several `t` per pair: `z = a⁻¹ b` and `Log z` once per pair
            let mut zs = vec![<T<G> as liekit::Real>::ZERO; np * p];
            let mut logs = vec![<T<G> as liekit::Real>::ZERO; np * d];
            batch::zip_arrays::<T<G>, T<G>, G::Params, G::Params, G::Params, false>(
                ad,
                sa,
                bd,
                sb,
                &mut zs,
                &pairs,
                |u, v| el::<G>(u).between(&el::<G>(v)).params(),
            );
            batch::map_arrays::<T<G>, G::Params, G::Tangent, false>(&zs, &mut logs, |z| {
                el::<G>(z).log()
            });
            let (zs, logs) = (&zs, &logs);
            batch::zip_indices(
                [sa, sb, &pairs[..], st],
                o,
                &shape,
                p,
                |[ia, ib, iz, it], oc| {
                    let v = G::Tangent::from_slice(&logs[iz * d..(iz + 1) * d]);
                    interpolate_from(&x(ad, ia), &x(bd, ib), &x(zs, iz), v, td[it])
                        .params()
                        .write_to(oc);
                },
            );
        }
    });
    Ok(freeze(out))
}

fn act_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    x: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    bin::<G::Scalar, G::Params, G::Point, G::Point, G::ActPrepared, false>(
        py,
        (x, names(gid).0, &z.p),
        (p, "points", &z.n),
        &z.n,
        out,
        None,
        // (inlining left to the compiler: forcing it measured no faster)
        |q, v| el::<G>(q).act(v),
        // one element on many points: its rotation matrix once, then the
        // vectorized product over the points (the same bits)
        Some((
            |q: &G::Params| el::<G>(q).act_prepare(),
            |pr: &G::ActPrepared, i: &[G::Scalar], o: &mut [G::Scalar]| {
                G::act_prepared_many(pr, None, i, o)
            },
        )),
        // element-wise pairs: the vectorized `act_many` (the same bits)
        Some(G::act_many),
    )
    .map(|a| a.into_any())
}

// ------------------------------------------- with Jacobians (core `*_jac`)

fn exp_jac_k<'py, G: LieGroup>(py: Python<'py>, gid: u8, v: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let tn = names(gid).1;
    let z = dims::<G>();
    un_multi::<G::Scalar, G::Tangent, (G::Params, G::Jacobian)>(
        py,
        (v, tn, &z.d),
        &[&z.p, &z.dd],
        true,
        Some(singular(tn)),
        #[inline(always)]
        |t| {
            let (x, j) = G::exp_jac(t);
            (x.params(), j)
        },
    )
}

fn log_jac_k<'py, G: LieGroup>(py: Python<'py>, gid: u8, x: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un_multi::<G::Scalar, G::Params, (G::Tangent, G::Jacobian)>(
        py,
        (x, names(gid).0, &z.p),
        &[&z.d, &z.dd],
        false,
        None,
        // (inlining left to the compiler: forcing it measured no faster)
        |p| el::<G>(p).log_jac(),
    )
}

fn inverse_jac_k<'py, G: LieGroup>(py: Python<'py>, gid: u8, x: &Bound<'py, PyAny>) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    un_multi::<G::Scalar, G::Params, (G::Params, G::Jacobian)>(
        py,
        (x, names(gid).0, &z.p),
        &[&z.p, &z.dd],
        true,
        None,
        #[inline(always)]
        |p| {
            let (y, j) = el::<G>(p).inverse_jac();
            (y.params(), j)
        },
    )
}

fn pair_jac<'py, G: LieGroup, O: Array<G::Scalar>>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    value_tail: &[usize],
    freeze_first: bool,
    f: impl Fn(&G, &G) -> (O, G::Jacobian, G::Jacobian) + Send + Sync,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let pn = names(gid).0;
    let z = dims::<G>();
    bin_multi::<G::Scalar, G::Params, G::Params, (O, G::Jacobian, G::Jacobian)>(
        py,
        (a, pn, &z.p),
        (b, pn, &z.p),
        &[value_tail, &z.dd, &z.dd],
        freeze_first,
        None,
        #[inline(always)]
        |x, y| f(&el::<G>(x), &el::<G>(y)),
    )
}

/// A pair operation whose second Jacobian is the identity: the kernel
/// writes the value and the first Jacobian, the identity is
/// [`identity_jacobian`].
fn pair_jac_eye<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    f: impl Fn(&G, &G) -> (G, G::Jacobian) + Send + Sync,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let pn = names(gid).0;
    let z = dims::<G>();
    let r = bin_multi::<G::Scalar, G::Params, G::Params, (G::Params, G::Jacobian)>(
        py,
        (a, pn, &z.p),
        (b, pn, &z.p),
        &[&z.p, &z.dd],
        true,
        None,
        #[inline(always)]
        |x, y| {
            let (v, j) = f(&el::<G>(x), &el::<G>(y));
            (v.params(), j)
        },
    )?;
    with_identity::<G::Scalar>(py, gid, G::DOF, r, false)
}

fn compose_jac_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    pair_jac_eye::<G>(
        py,
        gid,
        a,
        b,
        #[inline(always)]
        |x, y| {
            let (z, ja, _) = x.compose_jac(y);
            (z, ja)
        },
    )
}

fn between_jac_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    pair_jac_eye::<G>(
        py,
        gid,
        a,
        b,
        #[inline(always)]
        |x, y| {
            let (z, ja, _) = x.between_jac(y);
            (z, ja)
        },
    )
}

fn minus_jac_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    left: bool,
) -> Out<'py>
where
    G::Scalar: Float,
{
    pair_jac::<G, G::Tangent>(
        py,
        gid,
        a,
        b,
        &[G::DOF],
        false,
        #[inline(always)]
        |x, y| {
            if left {
                x.minus_left_jac(y)
            } else {
                x.minus_right_jac(y)
            }
        },
    )
}

fn plus_jac_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    x: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    left: bool,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let (pn, tn) = names(gid);
    let z = dims::<G>();
    if left {
        // J_X = I: the kernel writes Y and J_τ
        let r = bin_multi::<G::Scalar, G::Params, G::Tangent, (G::Params, G::Jacobian)>(
            py,
            (x, pn, &z.p),
            (v, tn, &z.d),
            &[&z.p, &z.dd],
            true,
            Some(singular(tn)),
            #[inline(always)]
            |p, t| {
                let (y, _, jt) = el::<G>(p).plus_left_jac(t);
                (y.params(), jt)
            },
        )?;
        return with_identity::<G::Scalar>(py, gid, G::DOF, r, true);
    }
    bin_multi::<G::Scalar, G::Params, G::Tangent, (G::Params, G::Jacobian, G::Jacobian)>(
        py,
        (x, pn, &z.p),
        (v, tn, &z.d),
        &[&z.p, &z.dd, &z.dd],
        true,
        Some(singular(tn)),
        #[inline(always)]
        |p, t| {
            let (y, jx, jt) = el::<G>(p).plus_right_jac(t);
            (y.params(), jx, jt)
        },
    )
}

fn act_jac_k<'py, G: LieGroup>(
    py: Python<'py>,
    gid: u8,
    x: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> Out<'py>
where
    G::Scalar: Float,
{
    let z = dims::<G>();
    bin_multi::<G::Scalar, G::Params, G::Point, (G::Point, G::ActJacobian, G::PointJacobian)>(
        py,
        (x, names(gid).0, &z.p),
        (p, "points", &z.n),
        &[&z.n, &z.nd, &z.nn],
        false,
        None,
        // (inlining left to the compiler: forcing it measured no faster)
        |q, v| el::<G>(q).act_jac(v),
    )
}

// ------------------------------------------------------------- the table

/// Calls `$k::<G>` for the group `gid` over the dtype of the array `$x`:
/// `call_k!(py, gid, x, k(args…))` calls `k::<G>(py, gid, args…)` (a dtype
/// error names the group's parameters); `call_k!(gid, x => "name",
/// path::k(args…))` calls `path::k::<G>(args…)` (a dtype error names `x` so).
/// The one group-and-dtype dispatch of the bindings.
macro_rules! call_k {
    ($py:expr, $gid:expr, $x:expr, $k:ident($($arg:expr),*)) => {
        $crate::ops::with_group!($gid, Gr => match $crate::dtype_of($x, <Gr as $crate::ops::Group>::PNAME)? {
            $crate::Dtype::F64 => $k::<<Gr as $crate::ops::Group>::Of<f64>>($py, $gid, $($arg),*),
            $crate::Dtype::F32 => $k::<<Gr as $crate::ops::Group>::Of<f32>>($py, $gid, $($arg),*),
        }, else Err($crate::ops::unknown($gid)))
    };
    ($gid:expr, $x:expr => $name:expr, $($k:ident)::+ ($($arg:expr),*)) => {
        $crate::ops::with_group!($gid, Gr => match $crate::dtype_of($x, $name)? {
            $crate::Dtype::F64 => $($k)::+::<<Gr as $crate::ops::Group>::Of<f64>>($($arg),*),
            $crate::Dtype::F32 => $($k)::+::<<Gr as $crate::ops::Group>::Of<f32>>($($arg),*),
        }, else Err($crate::ops::unknown($gid)))
    };
}
pub(crate) use call_k;

/// The table: one line per operation, `name(first array, other arguments:
/// kind) [its Python signature] => generic kernel`. It defines the
/// `_core.<name>` binding, registers it, and lists it in [`OPERATIONS`]
/// (checked against `_core.pyi` by the tests).
macro_rules! ops {
    ($( $(#[$doc:meta])* $name:ident ( $x:ident $(, $arg:ident : $kind:ident)* ) [$($sig:tt)*] => $k:ident; )*) => {
        $(
            $(#[$doc])*
            #[pyfunction]
            #[pyo3(signature = ($($sig)*))]
            pub(crate) fn $name<'py>(
                py: Python<'py>,
                gid: u8,
                $x: &Bound<'py, PyAny>,
                $($arg: ops!(@ty $kind)),*
            ) -> PyResult<Bound<'py, PyAny>> {
                call_k!(py, gid, $x, $k($x $(, ops!(@pass $kind $arg))*))
            }
        )*
        /// Registers every operation of the table.
        pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
            $( m.add_function(wrap_pyfunction!($name, m)?)?; )*
            Ok(())
        }
        /// `(name, Python signature)` of every operation of the table.
        pub(crate) const OPERATIONS: &[(&str, &str)] = &[$( (stringify!($name), stringify!($($sig)*)) ),*];
    };
    (@ty arr) => { &Bound<'py, PyAny> };
    (@ty out) => { Option<&Bound<'py, PyAny>> };
    (@ty flag) => { bool };
    (@pass arr $a:ident) => { $a };
    (@pass out $a:ident) => { $a };
    (@pass flag $a:ident) => { $a };
}

ops! {
    /// Parameters `(..., P)` of `Exp(τ)` for tangent vectors `(..., D)`.
    exp(v) [gid, v] => exp_k;
    /// Tangent vectors `(..., D)` of the principal `Log(X)`.
    log(x, out: out) [gid, x, out=None] => log_k;
    /// Parameters of `X⁻¹`.
    inverse(x) [gid, x] => inverse_k;
    /// Parameters of `A ∘ B`, broadcast.
    compose(a, b: arr) [gid, a, b] => compose_k;
    /// Parameters of `A⁻¹ ∘ B` (SE(n): the translations subtracted first), broadcast.
    between(a, b: arr) [gid, a, b] => between_k;
    /// `A ⊖ B`: `Log(B⁻¹ A)`, or `Log(A B⁻¹)` with `left`, broadcast.
    minus(a, b: arr, left: flag) [gid, a, b, left=false] => minus_k;
    /// Parameters of `X ⊕ τ`: `X Exp(τ)`, or `Exp(τ) X` with `left`, broadcast.
    plus(x, v: arr, left: flag) [gid, x, v, left=false] => plus_k;
    /// Parameters of `A ∘ Exp(t · Log(A⁻¹ B))` (with `delta`, `b` holds the
    /// tangents `Log(A⁻¹ B)`), `a`, `b` and `t` (no trailing axis) broadcast.
    interpolate(a, b: arr, t: arr, delta: flag) [gid, a, b, t, delta=false] => interpolate_k;
    /// `X p` for points `(..., N)`, broadcast.
    act(x, p: arr, out: out) [gid, x, p, out=None] => act_k;
    /// Matrices `(..., M, M)`.
    as_matrix(x, out: out) [gid, x, out=None] => as_matrix_k;
    /// Parameters from `(..., M, M)` matrices: validated and projected, or
    /// (with `assume_valid`) converted without checks.
    from_matrix(m, assume_valid: flag) [gid, m, assume_valid=false] => from_matrix_k;
    /// Parameters of any finite non-degenerate scale, normalized.
    from_params(x) [gid, x] => from_params_k;
    /// Lie algebra matrices `(..., M, M)` of tangent vectors.
    hat(v) [gid, v] => hat_k;
    /// Tangent vectors of Lie algebra matrices.
    vee(m) [gid, m] => vee_k;
    /// `Ad(X)` `(..., D, D)`.
    adjoint(x) [gid, x] => adjoint_k;
    /// `ad(τ)` `(..., D, D)`.
    ad(v) [gid, v] => ad_k;
    /// `J_r(τ)`.
    right_jacobian(v) [gid, v] => right_jacobian_k;
    /// `J_r⁻¹(τ)`.
    right_jacobian_inv(v) [gid, v] => right_jacobian_inv_k;
    /// `J_l(τ)`.
    left_jacobian(v) [gid, v] => left_jacobian_k;
    /// `J_l⁻¹(τ)`.
    left_jacobian_inv(v) [gid, v] => left_jacobian_inv_k;
    /// `(params of Exp(τ), J_r(τ))`.
    exp_jac(v) [gid, v] => exp_jac_k;
    /// `(Log(X), J_r⁻¹)`.
    log_jac(x) [gid, x] => log_jac_k;
    /// `(params of X⁻¹, −Ad(X))`.
    inverse_jac(x) [gid, x] => inverse_jac_k;
    /// `(params of A ∘ B, Ad(B⁻¹), I)`, `I` a read-only broadcast view.
    compose_jac(a, b: arr) [gid, a, b] => compose_jac_k;
    /// `(params of A⁻¹ ∘ B, −Ad(Z⁻¹), I)`, `I` a read-only broadcast view.
    between_jac(a, b: arr) [gid, a, b] => between_jac_k;
    /// `(A ⊖ B, J_A, J_B)`.
    minus_jac(a, b: arr, left: flag) [gid, a, b, left=false] => minus_jac_k;
    /// `(params of X ⊕ τ, J_X, J_τ)` (left: `J_X = I`, a read-only broadcast view).
    plus_jac(x, v: arr, left: flag) [gid, x, v, left=false] => plus_jac_k;
    /// `(X p, ∂/∂X (..., N, D), ∂/∂p (..., N, N))`.
    act_jac(x, p: arr) [gid, x, p] => act_jac_k;
}
