//! Thin PyO3 bindings: borrow NumPy arrays, check shapes, release the GIL for
//! large batches, run one core kernel, hand the output buffer to NumPy.
//!
//! Every function takes C-contiguous float32 or float64 arrays (the Python layer
//! guarantees this) and returns an array of the same dtype. Bad elements raise
//! `ValueError` naming the first bad index.

mod element;
mod g2o_py;
mod geometry_py;
mod ops;
mod solve_py;
mod spline_py;
mod text_py;

use liekit::batch::{self, BadElement};
use liekit::euler::EulerSeq;
use liekit::{quat, so3, Real};
use numpy::{Element, PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// Batches at least this large run with the GIL released. Releasing and
/// retaking it costs ≈ 0.1 µs; below this size a kernel holds the GIL for at
/// most ~0.1 ms (the slowest kernels, ≈ 25 ns per element), far below
/// Python's 5 ms thread switch interval.
const DETACH_MIN: usize = 4096;

trait Float: Real + Element {}
impl Float for f32 {}
impl Float for f64 {}

#[derive(Clone, Copy)]
pub(crate) enum Dtype {
    F32,
    F64,
}

pub(crate) fn dtype_of(x: &Bound<'_, PyAny>, name: &str) -> PyResult<Dtype> {
    if x.cast::<PyArrayDyn<f64>>().is_ok() {
        Ok(Dtype::F64)
    } else if x.cast::<PyArrayDyn<f32>>().is_ok() {
        Ok(Dtype::F32)
    } else {
        Err(PyTypeError::new_err(format!(
            "{name} must be a float32 or float64 ndarray"
        )))
    }
}

/// Runs `$body` with `$T` bound to the dtype of `$x` (f32 or f64).
macro_rules! with_float {
    ($x:expr, $name:expr, $T:ident => $body:expr) => {
        match $crate::dtype_of($x, $name)? {
            $crate::Dtype::F64 => {
                type $T = f64;
                $body
            }
            $crate::Dtype::F32 => {
                type $T = f32;
                $body
            }
        }
    };
}
pub(crate) use with_float;

/// A borrowed input: its data and batch shape (shape without the trailing `tail`).
///
/// The data is read without rust-numpy's borrow tracking (which costs more than
/// a whole small kernel). That is sound for the calls made with the GIL held;
/// for large batches the GIL is released and, exactly as with NumPy's own
/// ufuncs, another Python thread writing into an input array at the same time
/// gets unspecified (but memory-safe in practice: plain float loads) results.
/// Outputs are always fresh arrays, never aliasing an input.
struct Input<'a, 'py, T: Float> {
    arr: &'a Bound<'py, PyArrayDyn<T>>,
    batch: &'a [usize],
}

impl<'a, 'py, T: Float> Input<'a, 'py, T> {
    fn new(x: &'a Bound<'py, PyAny>, name: &str, tail: &[usize]) -> PyResult<Self> {
        let arr = x.cast::<PyArrayDyn<T>>().map_err(|_| {
            PyTypeError::new_err(format!(
                "{name} must be a {} ndarray",
                std::any::type_name::<T>()
            ))
        })?;
        let shape = arr.shape();
        let k = tail.len();
        if shape.len() < k || &shape[shape.len() - k..] != tail {
            let want = tail
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ");
            return Err(PyValueError::new_err(format!(
                "{name} must have shape (..., {want}), got {}",
                fmt_shape(shape)
            )));
        }
        if !arr.is_c_contiguous() || !aligned(arr.as_any()) {
            // a TypeError: the Python layer then makes an aligned, contiguous
            // copy and retries
            return Err(PyTypeError::new_err(format!(
                "{name} must be C-contiguous and aligned"
            )));
        }
        let batch = &shape[..shape.len() - k];
        Ok(Input { arr, batch })
    }

    fn data(&self) -> &[T] {
        // SAFETY: contiguity was checked; see the type's doc for aliasing.
        unsafe { self.arr.as_slice().expect("checked contiguous") }
    }

    fn len(&self) -> usize {
        self.batch.iter().product()
    }
}

fn fmt_shape(shape: &[usize]) -> String {
    match shape.len() {
        1 => format!("({},)", shape[0]),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The multi-index of flat index `i` in C order over `shape`, as Python prints it.
fn fmt_index(shape: &[usize], mut i: usize) -> String {
    let mut idx = vec![0; shape.len()];
    for d in (0..shape.len()).rev() {
        if shape[d] > 0 {
            idx[d] = i % shape[d];
            i /= shape[d];
        }
    }
    fmt_shape(&idx)
}

fn bad(what: &str, shape: &[usize], e: BadElement) -> PyErr {
    let at = if shape.is_empty() {
        String::new()
    } else {
        format!(" at index {}", fmt_index(shape, e.index))
    };
    PyValueError::new_err(format!("{what}{at} {}", e.reason))
}

/// The broadcast of two batch shapes (a `ValueError` if they do not).
fn broadcast(a: &[usize], b: &[usize]) -> PyResult<Vec<usize>> {
    if a == b {
        Ok(a.to_vec())
    } else {
        batch::broadcast_shapes(a, b).map_err(shape_err)
    }
}

fn shape_err(e: batch::ShapeMismatch) -> PyErr {
    PyValueError::new_err(format!(
        "batch shapes {} and {} do not broadcast together",
        fmt_shape(&e.a),
        fmt_shape(&e.b)
    ))
}

/// Whether an array's data is aligned for its dtype (NumPy's `ALIGNED` flag).
fn aligned(a: &Bound<'_, PyAny>) -> bool {
    match a.cast::<numpy::PyUntypedArray>() {
        // SAFETY: reading the flags of a live array.
        Ok(u) => unsafe {
            (*u.as_array_ptr()).fields.flags & numpy::npyffi::NPY_ARRAY_ALIGNED != 0
        },
        Err(_) => false,
    }
}

/// Marks an array read-only (the parameter arrays held by group objects).
fn freeze<T: Float>(a: Bound<'_, PyArrayDyn<T>>) -> Bound<'_, PyAny> {
    freeze_any(a.into_any())
}

/// [`freeze`] of an array not typed yet (`a` must be a fresh ndarray).
fn freeze_any(a: Bound<'_, PyAny>) -> Bound<'_, PyAny> {
    let arr = a
        .cast::<numpy::PyUntypedArray>()
        .expect("freeze_any takes an ndarray");
    // SAFETY: clearing a flag bit of an array we own.
    unsafe {
        (*arr.as_array_ptr()).fields.flags &= !numpy::npyffi::NPY_ARRAY_WRITEABLE;
    }
    a
}

/// Outputs of at least this many bytes are allocated through `numpy.empty`,
/// which raises `MemoryError` when the memory cannot be had (rust-numpy's
/// allocation panics instead); smaller ones directly (≈ 0.1 µs cheaper).
const BIG_ALLOC: usize = 1 << 26;

/// A fresh C-contiguous array of shape `batch + tail`: `MemoryError` if it
/// cannot be allocated, `ValueError` if its size overflows.
fn new_out<'py, T: Float>(
    py: Python<'py>,
    batch: &[usize],
    tail: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    let mut shape = batch.to_vec();
    shape.extend_from_slice(tail);
    let bytes = shape
        .iter()
        .try_fold(std::mem::size_of::<T>(), |n, &d| n.checked_mul(d))
        .filter(|&n| n <= isize::MAX as usize)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "the result of shape {} is too large to allocate",
                fmt_shape(&shape)
            ))
        })?;
    if bytes >= BIG_ALLOC {
        let np = py.import(pyo3::intern!(py, "numpy"))?;
        let dt = numpy::dtype::<T>(py);
        let a = np.call_method1(pyo3::intern!(py, "empty"), (shape, dt))?;
        return Ok(a.cast_into::<PyArrayDyn<T>>()?);
    }
    // SAFETY: every element is written by the kernel before the array is returned
    // (kernels that stop early on a bad element make the call raise instead).
    Ok(unsafe { PyArrayDyn::<T>::new(py, shape, false) })
}

#[allow(clippy::mut_from_ref)]
fn out_slice<'a, T: Float>(out: &'a Bound<'_, PyArrayDyn<T>>) -> &'a mut [T] {
    // SAFETY: `out` is freshly allocated, contiguous and not shared yet.
    unsafe { out.as_slice_mut().expect("fresh arrays are contiguous") }
}

/// Runs `f` with the GIL released when the batch is large.
fn run<R: Send>(py: Python<'_>, n: usize, f: impl FnOnce() -> R + Send) -> R {
    if n >= DETACH_MIN {
        py.detach(f)
    } else {
        f()
    }
}

fn check_finite<T: Float>(what: &str, inp: &Input<'_, '_, T>, width: usize) -> PyResult<()> {
    match batch::first_non_finite(inp.data(), width) {
        None => Ok(()),
        Some(i) => Err(bad(
            what,
            inp.batch,
            BadElement {
                index: i,
                reason: "has a NaN or infinite entry",
            },
        )),
    }
}

/// A fresh output array, or the caller's `out=` array after checking it: the
/// exact shape `batch + tail`, the kernel's dtype, C-contiguous, writeable, and
/// not overlapping any input (except being the very same array as an input of
/// the same layout, which element-wise kernels handle: each element is read
/// whole before it is written).
fn out_array<'py, T: Float>(
    py: Python<'py>,
    out: Option<&Bound<'py, PyAny>>,
    batch: &[usize],
    tail: &[usize],
    inputs: &[&Bound<'py, PyAny>],
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    let Some(o) = out else {
        return new_out::<T>(py, batch, tail);
    };
    let mut shape = batch.to_vec();
    shape.extend_from_slice(tail);
    let want = || {
        format!(
            "out must be a writeable, C-contiguous, aligned {} array of shape {}",
            std::any::type_name::<T>(),
            fmt_shape(&shape)
        )
    };
    let arr = o
        .cast::<PyArrayDyn<T>>()
        .map_err(|_| PyValueError::new_err(want()))?;
    // SAFETY: reading the flags of a live array.
    let writeable =
        unsafe { (*arr.as_array_ptr()).fields.flags & numpy::npyffi::NPY_ARRAY_WRITEABLE != 0 };
    if arr.shape() != shape.as_slice()
        || !arr.is_c_contiguous()
        || !writeable
        || !aligned(arr.as_any())
    {
        return Err(PyValueError::new_err(want()));
    }
    let start = arr.data() as usize;
    let end = start + arr.len() * std::mem::size_of::<T>();
    for x in inputs {
        if let Ok(a) = x.cast::<numpy::PyUntypedArray>() {
            // SAFETY: reading the data pointer and size of a live array.
            let s = unsafe { (*a.as_array_ptr()).fields.data as usize };
            let n = a.len() * numpy::PyArrayDescrMethods::itemsize(&a.dtype());
            let same = s == start && n == end - start && a.shape() == arr.shape();
            if s < end && start < s + n && !same {
                return Err(PyValueError::new_err(
                    "out must not overlap an input (other than being that same array)",
                ));
            }
        }
    }
    Ok(arr.clone())
}

/// Rotation angles `(...)` in `[0, π]` of unit quaternions `(..., 4)`.
#[pyfunction]
#[pyo3(signature = (q, out=None))]
fn so3_magnitude<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    with_float!(q, "quaternions", T => ops::un::<T, [T; 4], [T; 1], false>(py, q, "quaternions", &[4], &[], out, None, |q| [so3::magnitude(q)]).map(|a| a.into_any()))
}

/// `[axis, angle]` `(..., 4)` of unit quaternions `(..., 4)`, angle in `[0, π]`.
#[pyfunction]
fn so3_as_axis_angle<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    with_float!(q, "quaternions", T => ops::un::<T, [T; 4], [T; 4], false>(py, q, "quaternions", &[4], &[4], None, None, |q| {
        let (u, a) = so3::to_axis_angle(q);
        [u[0], u[1], u[2], a]
    }).map(|a| a.into_any()))
}

/// The canonical sign of unit quaternions `(..., 4)` (`w ≥ 0`).
#[pyfunction]
fn so3_canonical<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    with_float!(q, "quaternions", T => ops::un::<T, [T; 4], [T; 4], false>(py, q, "quaternions", &[4], &[4], None, None, quat::canonical).map(|a| a.into_any()))
}

/// Modified Rodrigues parameters `(..., 3)` of unit quaternions `(..., 4)`
/// (`quat::to_mrp`).
#[pyfunction]
fn so3_as_mrp<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    with_float!(q, "quaternions", T => ops::un::<T, [T; 4], [T; 3], false>(py, q, "quaternions", &[4], &[3], None, None, quat::to_mrp).map(|a| a.into_any()))
}

// ------------------------------------------------------ validating constructors

/// Unit quaternions `(..., 4)` of modified Rodrigues parameters `(..., 3)`
/// (`quat::from_mrp`); NaN or infinite parameters raise, naming the first bad
/// index.
#[pyfunction]
fn so3_from_mrp<'py>(py: Python<'py>, p: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    with_float!(p, "MRPs", T => {
        let inp = Input::<T>::new(p, "MRPs", &[3])?;
        let out = new_out::<T>(py, inp.batch, &[4])?;
        let o = out_slice(&out);
        let data = inp.data();
        run(py, inp.len(), || {
            batch::try_map::<T, 3, 4>(data, o, |v| {
                if !v.iter().all(|x| x.is_finite()) {
                    return Err("has a NaN or infinite entry");
                }
                Ok(quat::from_mrp(v))
            })
        })
        .map_err(|e| bad("MRP vector", inp.batch, e))?;
        Ok(freeze(out))
    })
}

/// Unit quaternions of rotations by `angle (...)` about axis number `axis`.
#[pyfunction]
fn so3_elemental<'py>(
    py: Python<'py>,
    axis: usize,
    angle: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    if axis > 2 {
        return Err(PyValueError::new_err("axis must be 0, 1 or 2"));
    }
    with_float!(angle, "angles", T => {
        let inp = Input::<T>::new(angle, "angles", &[])?;
        check_finite("angle", &inp, 1)?;
        let out = new_out::<T>(py, inp.batch, &[4])?;
        let o = out_slice(&out);
        let data = inp.data();
        run(py, inp.len(), || batch::map::<T, 1, 4>(data, o, |a| so3::elemental(axis, a[0])));
        Ok(freeze(out))
    })
}

/// Unit quaternions from axes `(..., 3)` (any non-zero norm) and angles `(...)`,
/// broadcast together.
#[pyfunction]
fn so3_from_axis_angle<'py>(
    py: Python<'py>,
    axis: &Bound<'py, PyAny>,
    angle: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    with_float!(axis, "axes", T => {
        let ax = Input::<T>::new(axis, "axes", &[3])?;
        let an = Input::<T>::new(angle, "angles", &[])?;
        check_finite("axis", &ax, 3)?;
        check_finite("angle", &an, 1)?;
        // normalize the axes first (reports the first zero axis by its index)
        let mut unit = vec![T::ZERO; ax.data().len()];
        batch::try_map::<T, 3, 3>(ax.data(), &mut unit, |a| {
            let n = liekit::real::norm(a);
            if n > T::ZERO { Ok([a[0] / n, a[1] / n, a[2] / n]) } else { Err("has zero norm") }
        })
        .map_err(|e| bad("axis", ax.batch, e))?;
        let shape = batch::broadcast_shapes(ax.batch, an.batch).map_err(shape_err)?;
        let out = new_out::<T>(py, &shape, &[4])?;
        let o = out_slice(&out);
        let adata = an.data();
        let n: usize = shape.iter().product();
        run(py, n, || batch::zip_broadcast::<T, T, 3, 1, 4>(&unit, ax.batch, adata, an.batch, o, &shape, |u, a| so3::from_axis_angle(u, a[0])));
        Ok(freeze(out))
    })
}

// ------------------------------------------------------------ binary kernels

// ----------------------------------------------------------------- Euler

fn parse_seq(seq: &str) -> PyResult<EulerSeq> {
    EulerSeq::parse(seq).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Unit quaternions `(..., 4)` from Euler angles `(..., 3)` in radians.
#[pyfunction]
fn so3_from_euler<'py>(
    py: Python<'py>,
    seq: &str,
    angles: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let s = parse_seq(seq)?;
    with_float!(angles, "angles", T => {
        let inp = Input::<T>::new(angles, "angles", &[3])?;
        let out = new_out::<T>(py, inp.batch, &[4])?;
        let o = out_slice(&out);
        let data = inp.data();
        // the finiteness check runs inside the (parallel) pass, not before
        // it; the first bad element is looked for only when there is one
        let finite = std::sync::atomic::AtomicBool::new(true);
        run(py, inp.len(), || {
            batch::map_blocks::<T, false>(data, 3, o, 4, |a, q| {
                if !liekit::simd::euler::to_quat_many(&s, a, q) {
                    finite.store(false, std::sync::atomic::Ordering::Relaxed);
                }
            })
        });
        if !finite.into_inner() {
            check_finite("angles", &inp, 3)?;
        }
        Ok(freeze(out))
    })
}

/// Euler angles `(..., 3)` and a gimbal-lock mask `(...)` of unit quaternions;
/// the angles written into `out` when given (see [`out_array`]).
#[pyfunction]
#[pyo3(signature = (seq, q, out=None))]
fn so3_as_euler<'py>(
    py: Python<'py>,
    seq: &str,
    q: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let s = parse_seq(seq)?;
    with_float!(q, "quaternions", T => {
        let inp = Input::<T>::new(q, "quaternions", &[4])?;
        let n = inp.len();
        let out = out_array::<T>(py, out, inp.batch, &[3], &[inp.arr.as_any()])?;
        let o = out_slice(&out);
        let mut mask = vec![false; n];
        let data = inp.data();
        let m = &mut mask;
        // ~100 ns per element: threads from ~700 elements on (`task_len_cost`)
        run(py, n, || {
            batch::map_flagged_blocks(data, 4, o, 3, m, 48, |q, a, f| {
                liekit::simd::euler::from_quat_many(&s, q, a, f)
            })
        });
        let mask = PyArray1::from_vec(py, mask).reshape(inp.batch.to_vec())?;
        Ok((out.into_any(), mask.into_any()))
    })
}

/// The Jacobian coefficients `[(1 − cos θ)/θ², (θ − sin θ)/θ³,
/// (1 − (θ/2)cot(θ/2))/θ², (θ²/2 + cos θ − 1)/θ⁴, (2θ − 3 sin θ + θ cos θ)/(2θ⁵)]`
/// `(..., 5)` of angles `(..., 1)`, as the core evaluates them (exposed so the test
/// suite can check them against a high-precision reference).
#[pyfunction]
fn jacobian_coefficients<'py>(
    py: Python<'py>,
    theta: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    use liekit::series as s;
    with_float!(theta, "angles", T => ops::un::<T, [T; 1], [T; 5], false>(py, theta, "angles", &[1], &[5], None, None, |t| {
        let t = t[0];
        [
            s::one_minus_cos_over_sq(t),
            s::x_minus_sin_over_cube(t),
            s::inv_left_jacobian_coeff(t),
            s::cos_remainder_over_4(t),
            s::se3_q_coeff(t),
        ]
    }).map(|a| a.into_any()))
}

/// `atan2(y, x)` by the vectorized kernel the Euler angles and SO(3)'s `log`
/// use (`liekit::simd::atan2_each`), for `y`, `x` float64 or float32 `(n,)`
/// of one dtype; with `coarse`, the float32-grade float64 kernel float32
/// `as_euler` uses (float64 only). `None` where the CPU lacks AVX2 and FMA
/// (or for float32 `coarse`) (exposed so the
/// test suite can check it against a high-precision reference).
#[pyfunction]
#[pyo3(signature = (y, x, coarse = false))]
fn simd_atan2<'py>(
    py: Python<'py>,
    y: &Bound<'py, PyAny>,
    x: &Bound<'py, PyAny>,
    coarse: bool,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    fn go<'py, T: Float>(
        py: Python<'py>,
        y: &[T],
        x: &[T],
        coarse: bool,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        if y.len() != x.len() {
            return Err(PyValueError::new_err("y and x must have the same length"));
        }
        Ok(liekit::simd::atan2_each(y, x, coarse)
            .map(|r| numpy::PyArray1::from_vec(py, r).into_any()))
    }
    if let (Ok(a), Ok(b)) = (
        y.extract::<numpy::PyReadonlyArray1<'py, f64>>(),
        x.extract::<numpy::PyReadonlyArray1<'py, f64>>(),
    ) {
        return go(py, a.as_slice()?, b.as_slice()?, coarse);
    }
    let a = y.extract::<numpy::PyReadonlyArray1<'py, f32>>()?;
    let b = x.extract::<numpy::PyReadonlyArray1<'py, f32>>()?;
    go(py, a.as_slice()?, b.as_slice()?, coarse)
}

/// `(sin x, cos x, in_range)` by the vectorized kernel SO(3)'s `exp` uses
/// (`liekit::simd::sincos_each`), for `x` float64 or float32 `(n,)`; with
/// `coarse`, the float32-grade float64 kernel float32 `from_euler` uses
/// (float64 `x` only). `None` where the CPU lacks AVX2 and FMA (or for
/// float32 `coarse`) (exposed so the test suite can check it
/// against a high-precision reference).
#[pyfunction]
#[pyo3(signature = (x, coarse = false))]
fn simd_sincos<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    coarse: bool,
) -> PyResult<Option<Bound<'py, pyo3::types::PyTuple>>> {
    fn go<'py, T: Float>(
        py: Python<'py>,
        x: &[T],
        coarse: bool,
    ) -> PyResult<Option<Bound<'py, pyo3::types::PyTuple>>> {
        let Some(r) = liekit::simd::sincos_each(x, coarse) else {
            return Ok(None);
        };
        let s = numpy::PyArray1::from_iter(py, r.iter().map(|v| v.0));
        let c = numpy::PyArray1::from_iter(py, r.iter().map(|v| v.1));
        let ok = numpy::PyArray1::from_iter(py, r.iter().map(|v| v.2));
        Ok(Some(pyo3::types::PyTuple::new(
            py,
            [s.into_any(), c.into_any(), ok.into_any()],
        )?))
    }
    if let Ok(a) = x.extract::<numpy::PyReadonlyArray1<'py, f64>>() {
        return go(py, a.as_slice()?, coarse);
    }
    let a = x.extract::<numpy::PyReadonlyArray1<'py, f32>>()?;
    go(py, a.as_slice()?, coarse)
}

/// Sets the number of threads large batches use (1 = single-threaded).
#[pyfunction]
fn set_num_threads(n: usize) {
    batch::set_num_threads(n);
}

/// The number of threads large batches use (`LIEKIT_NUM_THREADS`, or the
/// number of cores).
#[pyfunction]
fn get_num_threads() -> usize {
    batch::num_threads()
}

/// The compiled core of liekit (see the `liekit` package for the documented API).
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(so3_magnitude, m)?)?;
    m.add_function(wrap_pyfunction!(so3_canonical, m)?)?;
    m.add_function(wrap_pyfunction!(so3_as_mrp, m)?)?;
    m.add_function(wrap_pyfunction!(so3_from_mrp, m)?)?;
    m.add_function(wrap_pyfunction!(so3_as_axis_angle, m)?)?;
    m.add_function(wrap_pyfunction!(so3_elemental, m)?)?;
    m.add_function(wrap_pyfunction!(so3_from_axis_angle, m)?)?;
    m.add_function(wrap_pyfunction!(so3_from_euler, m)?)?;
    m.add_class::<element::Element>()?;
    m.add_function(wrap_pyfunction!(element::wrap, m)?)?;
    m.add_function(wrap_pyfunction!(element::from_params_one, m)?)?;
    m.add_function(wrap_pyfunction!(so3_as_euler, m)?)?;
    ops::register(m)?;
    spline_py::register(m)?;
    geometry_py::register(m)?;
    text_py::register(m)?;
    g2o_py::register(m)?;
    solve_py::register(m)?;
    let groups = pyo3::types::PyDict::new(m.py());
    for (name, gid, dof, params, point, matrix) in ops::groups() {
        let d = pyo3::types::PyDict::new(m.py());
        d.set_item("gid", gid)?;
        d.set_item("dof", dof)?;
        d.set_item("param_dim", params)?;
        d.set_item("point_dim", point)?;
        d.set_item("matrix_dim", matrix)?;
        groups.set_item(name, d)?;
    }
    m.add("GROUPS", groups)?;
    m.add("OPERATIONS", ops::OPERATIONS.to_vec())?;
    m.add_function(wrap_pyfunction!(jacobian_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(simd_atan2, m)?)?;
    m.add_function(wrap_pyfunction!(simd_sincos, m)?)?;
    m.add_function(wrap_pyfunction!(set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(get_num_threads, m)?)?;
    m.add("PAR_MIN", batch::PAR_MIN)?;
    m.add("ORTHO_TOL", liekit::lie::ORTHO_TOL)?;
    m.add("DETACH_MIN", DETACH_MIN)?;
    Ok(())
}
