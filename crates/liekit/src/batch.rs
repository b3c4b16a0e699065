//! Kernels over flat parameter buffers, with NumPy broadcasting.
//!
//! A batch of `N` elements of width `W` is a slice of `N·W` scalars in C order;
//! its *batch shape* (the array shape without the trailing `W`) drives
//! broadcasting. The kernels make one pass and write every output element once.

use crate::lie::Array;
use crate::real::Real;
use core::fmt;
use core::sync::atomic::{AtomicUsize, Ordering};

/// A bad element in a batch: its flat (C-order) index and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadElement {
    /// Flat index of the first bad element (C order over the batch shape).
    pub index: usize,
    /// What is wrong, e.g. `"has zero norm"`.
    pub reason: &'static str,
}

impl fmt::Display for BadElement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "element {} {}", self.index, self.reason)
    }
}

impl std::error::Error for BadElement {}

/// Shapes that do not broadcast together.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShapeMismatch {
    /// The first shape.
    pub a: Vec<usize>,
    /// The second shape.
    pub b: Vec<usize>,
}

impl fmt::Display for ShapeMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "batch shapes {:?} and {:?} do not broadcast together",
            self.a, self.b
        )
    }
}

impl std::error::Error for ShapeMismatch {}

/// NumPy's broadcasting of two shapes.
///
/// ```
/// use liekit::batch::broadcast_shapes;
/// assert_eq!(broadcast_shapes(&[3, 1], &[4]).unwrap(), vec![3, 4]);
/// assert!(broadcast_shapes(&[3], &[4]).is_err());
/// ```
pub fn broadcast_shapes(a: &[usize], b: &[usize]) -> Result<Vec<usize>, ShapeMismatch> {
    let n = a.len().max(b.len());
    let mut out = vec![0; n];
    for i in 0..n {
        let da = if i < n - a.len() {
            1
        } else {
            a[i - (n - a.len())]
        };
        let db = if i < n - b.len() {
            1
        } else {
            b[i - (n - b.len())]
        };
        out[i] = if da == db || db == 1 {
            da
        } else if da == 1 {
            db
        } else {
            return Err(ShapeMismatch {
                a: a.to_vec(),
                b: b.to_vec(),
            });
        };
    }
    Ok(out)
}

/// Element strides (in elements, not scalars) of `shape` seen through the
/// broadcast shape `out`: zero along broadcast axes.
fn broadcast_strides(shape: &[usize], out: &[usize]) -> Vec<usize> {
    let mut strides = vec![0; out.len()];
    let off = out.len() - shape.len();
    let mut s = 1;
    for i in (0..shape.len()).rev() {
        strides[i + off] = if shape[i] == 1 { 0 } else { s };
        s *= shape[i];
    }
    strides
}

#[inline(always)]
fn chunk<T: Real, A: Array<T>>(s: &[T], i: usize) -> &A {
    A::from_slice(&s[i * A::LEN..(i + 1) * A::LEN])
}

// ------------------------------------------------------------- threading

/// Batches of at least this many elements are split across threads (with the
/// `parallel` feature); smaller ones run on the calling thread, so a batch of a
/// thousand never pays for thread hand-off.
pub const PAR_MIN: usize = 1 << 15;
/// Elements per parallel task.
const TASK: usize = 1 << 13;

/// 0: not yet read from `LIEKIT_NUM_THREADS`; otherwise the thread count.
static THREADS: AtomicUsize = AtomicUsize::new(0);

/// The number of threads large batches use: `LIEKIT_NUM_THREADS` if set (read
/// once), otherwise the machine's parallelism (rayon's default). 1 means every
/// kernel runs on the calling thread.
pub fn num_threads() -> usize {
    match THREADS.load(Ordering::Relaxed) {
        0 => {
            let n = std::env::var("LIEKIT_NUM_THREADS")
                .ok()
                .and_then(|v| v.trim().parse::<usize>().ok())
                .filter(|&n| n > 0)
                .unwrap_or_else(default_threads);
            THREADS.store(n, Ordering::Relaxed);
            n
        }
        n => n,
    }
}

/// Sets the number of threads large batches use (1 = single-threaded). With
/// the `parallel` feature, counts above the size of rayon's global pool are
/// capped by that pool.
pub fn set_num_threads(n: usize) {
    THREADS.store(n.max(1), Ordering::Relaxed);
}

#[cfg(feature = "parallel")]
fn default_threads() -> usize {
    rayon::current_num_threads()
}

#[cfg(not(feature = "parallel"))]
fn default_threads() -> usize {
    1
}

#[inline(always)]
fn use_threads(n: usize) -> bool {
    cfg!(feature = "parallel") && n >= PAR_MIN && num_threads() > 1
}

/// The elements per parallel task for a batch of `n`, or `None` when the batch
/// runs on the calling thread.
#[inline(always)]
fn task_len(n: usize) -> Option<usize> {
    task_len_cost(n, 1)
}

/// [`task_len`] for a kernel whose element costs about `cost` times a cheap
/// kernel's (compose, ~2 ns): the batch splits from `PAR_MIN / cost` elements
/// on, in tasks of `TASK / cost`, so the work before threads pay off (~60 µs)
/// is the same for every kernel. (`as_euler`, ~100 ns per element, splits a
/// batch of a thousand.)
#[inline(always)]
fn task_len_cost(n: usize, cost: usize) -> Option<usize> {
    if !use_threads(n.saturating_mul(cost.max(1))) {
        return None;
    }
    let threads = num_threads();
    #[cfg(feature = "parallel")]
    if threads < rayon::current_num_threads() {
        // fewer threads than the pool has: split into `threads` pieces
        return Some(n.div_ceil(threads));
    }
    let _ = threads;
    Some((TASK / cost.max(1)).max(1))
}

/// Runs `f` compiled for AVX2 and FMA when the CPU has them (detected at run
/// time on x86-64), as is otherwise.
///
/// The kernels' results do not change: Rust never contracts `a * b + c` into
/// a fused multiply-add, explicit `mul_add` is correctly rounded either way,
/// and vectorized IEEE operations round exactly as scalar ones. What changes
/// is the instruction selection (wider registers, fewer moves). It is not a
/// gain everywhere: measured at N = 1e3, compose 5.05 → 3.48 ns, from_matrix
/// 64 → 48, the Jacobians 47.5 → 44, but SE3 exp 59.5 → 72 and from_euler
/// 57.7 → 62.9, so the bindings choose per kernel (the `_wide` functions).
#[inline(always)]
pub fn simd<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU supports both features (checked just above).
            return unsafe { with_avx2_fma(f) };
        }
    }
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn with_avx2_fma<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// Runs `job(start, out_chunk)` over `out` (elements of `width` scalars)
/// split into element ranges: in parallel tasks for large batches (see
/// [`task_len`]), else in one call; with `W`, each range through [`simd`].
#[inline(always)]
fn for_ranges<T: Real, const W: bool>(
    out: &mut [T],
    width: usize,
    job: impl Fn(usize, &mut [T]) + Sync,
) {
    let n = out.len() / width;
    #[cfg(feature = "parallel")]
    if let Some(per) = task_len(n) {
        use rayon::prelude::*;
        out.par_chunks_mut(width * per)
            .enumerate()
            .for_each(|(k, o)| run_range::<T, W>(&job, k * per, o));
        return;
    }
    let _ = task_len;
    run_range::<T, W>(&job, 0, out);
}

/// `job(start, o)`, through [`simd`] with `W`.
#[inline(always)]
fn run_range<T, const W: bool>(job: &impl Fn(usize, &mut [T]), start: usize, o: &mut [T]) {
    if W {
        simd(
            #[inline(always)]
            || job(start, o),
        )
    } else {
        job(start, o)
    }
}

// ------------------------------------------------------------ reductions

/// Whether a reduction over `n` items splits across threads (the `parallel`
/// feature, at least [`PAR_MIN`] items, more than one thread).
#[inline]
pub fn parallel_reduction(n: usize) -> bool {
    cfg!(feature = "parallel") && n >= PAR_MIN && num_threads() > 1
}

/// `leaf(lo..hi)` combined with `add` over a fixed binary tree: ranges of at
/// most `leaf_len` items are leaves, longer ones are split at their middle
/// and the halves added (pairwise summation, Higham, "Accuracy and Stability
/// of Numerical Algorithms", 2nd ed., §4.2: the rounding error grows with
/// `log₂(n / leaf_len)`, not `n`). With `par`, halves of at least
/// [`PAR_MIN`] items run on two threads (`rayon::join`); the tree, hence
/// the result, is the same for every thread count.
pub fn tree_reduce<R: Send>(
    range: core::ops::Range<usize>,
    leaf_len: usize,
    leaf: &(impl Fn(core::ops::Range<usize>) -> R + Sync),
    add: &(impl Fn(R, R) -> R + Sync),
    par: bool,
) -> R {
    let (lo, hi) = (range.start, range.end);
    if hi - lo <= leaf_len.max(1) {
        return leaf(lo..hi);
    }
    let mid = lo + (hi - lo) / 2;
    #[cfg(feature = "parallel")]
    if par && hi - lo >= PAR_MIN {
        let (x, y) = rayon::join(
            || tree_reduce(lo..mid, leaf_len, leaf, add, par),
            || tree_reduce(mid..hi, leaf_len, leaf, add, par),
        );
        return add(x, y);
    }
    let x = tree_reduce(lo..mid, leaf_len, leaf, add, par);
    add(x, tree_reduce(mid..hi, leaf_len, leaf, add, par))
}

// ---------------------------------------------------------------- kernels

/// `out[i] = f(a[i], b[i])` over the broadcast of the batch shapes `a_shape` and
/// `b_shape`; `out` must hold `prod(broadcast) · O` scalars. One pass; large
/// batches run in parallel.
///
/// Panics if the slice lengths do not match the shapes (callers check shapes with
/// [`broadcast_shapes`] first).
#[allow(clippy::too_many_arguments)]
pub fn zip_broadcast<T, U, const A: usize, const B: usize, const O: usize>(
    a: &[T],
    a_shape: &[usize],
    b: &[U],
    b_shape: &[usize],
    out: &mut [T],
    out_shape: &[usize],
    f: impl Fn(&[T; A], &[U; B]) -> [T; O] + Sync,
) where
    T: Real,
    U: Real,
{
    zip_broadcast_with::<T, U, A, B, O, false>(a, a_shape, b, b_shape, out, out_shape, f)
}

/// [`zip_broadcast`] with the loop compiled through [`simd`]: for the kernels
/// measured to gain from it (`bench/NOTES.md`; others lose a little).
#[allow(clippy::too_many_arguments)]
pub fn zip_broadcast_wide<T, U, const A: usize, const B: usize, const O: usize>(
    a: &[T],
    a_shape: &[usize],
    b: &[U],
    b_shape: &[usize],
    out: &mut [T],
    out_shape: &[usize],
    f: impl Fn(&[T; A], &[U; B]) -> [T; O] + Sync,
) where
    T: Real,
    U: Real,
{
    zip_broadcast_with::<T, U, A, B, O, true>(a, a_shape, b, b_shape, out, out_shape, f)
}

/// [`zip_broadcast`] (`W = false`) or [`zip_broadcast_wide`] (`W = true`),
/// chosen at compile time by the caller.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn zip_broadcast_with<T, U, const A: usize, const B: usize, const O: usize, const W: bool>(
    a: &[T],
    a_shape: &[usize],
    b: &[U],
    b_shape: &[usize],
    out: &mut [T],
    out_shape: &[usize],
    f: impl Fn(&[T; A], &[U; B]) -> [T; O] + Sync,
) where
    T: Real,
    U: Real,
{
    zip_arrays::<T, U, [T; A], [U; B], [T; O], W>(a, a_shape, b, b_shape, out, out_shape, f)
}

/// [`zip_broadcast_with`] over any [`Array`] types (a group's `Params`,
/// `Tangent`, …), so generic code over a [`LieGroup`](crate::LieGroup) can
/// call it.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn zip_arrays<T, U, A, B, O, const W: bool>(
    a: &[T],
    a_shape: &[usize],
    b: &[U],
    b_shape: &[usize],
    out: &mut [T],
    out_shape: &[usize],
    f: impl Fn(&A, &B) -> O + Sync,
) where
    T: Real,
    U: Real,
    A: Array<T>,
    B: Array<U>,
    O: Array<T>,
{
    let (la, lb, lo) = (A::LEN, B::LEN, O::LEN);
    let n: usize = out_shape.iter().product();
    let na = a.len() / la;
    let nb = b.len() / lb;
    assert_eq!(out.len(), n * lo);
    assert_eq!(na, a_shape.iter().product::<usize>());
    assert_eq!(nb, b_shape.iter().product::<usize>());
    if n == 0 {
        return;
    }
    // The fast paths walk the slices with iterators (no index arithmetic or
    // bounds checks in the loop).
    if na == n && nb == n && a_shape == b_shape {
        for_ranges::<T, W>(
            out,
            lo,
            #[inline(always)]
            |start, o| {
                let m = o.len() / lo;
                let ia = a[start * la..(start + m) * la].chunks_exact(la);
                let ib = b[start * lb..(start + m) * lb].chunks_exact(lb);
                for ((oc, x), y) in o.chunks_exact_mut(lo).zip(ia).zip(ib) {
                    f(A::from_slice(x), B::from_slice(y)).write_to(oc);
                }
            },
        );
    } else if na == 1 && nb == n {
        let x: &A = chunk(a, 0);
        for_ranges::<T, W>(
            out,
            lo,
            #[inline(always)]
            |start, o| {
                let m = o.len() / lo;
                let ib = b[start * lb..(start + m) * lb].chunks_exact(lb);
                for (oc, y) in o.chunks_exact_mut(lo).zip(ib) {
                    f(x, B::from_slice(y)).write_to(oc);
                }
            },
        );
    } else if nb == 1 && na == n {
        let y: &B = chunk(b, 0);
        for_ranges::<T, W>(
            out,
            lo,
            #[inline(always)]
            |start, o| {
                let m = o.len() / lo;
                let ia = a[start * la..(start + m) * la].chunks_exact(la);
                for (oc, x) in o.chunks_exact_mut(lo).zip(ia) {
                    f(A::from_slice(x), y).write_to(oc);
                }
            },
        );
    } else {
        let sa = broadcast_strides(a_shape, out_shape);
        let sb = broadcast_strides(b_shape, out_shape);
        for_ranges::<T, W>(
            out,
            lo,
            #[inline(always)]
            |start, o| {
                let mut w = Walker::new(out_shape, &sa, &sb, start);
                for oc in o.chunks_exact_mut(lo) {
                    let (ia, ib) = w.next();
                    f(chunk(a, ia), chunk(b, ib)).write_to(oc);
                }
            },
        );
    }
}

/// `f(indices, out_element)` for every element of a `K`-way broadcast:
/// `indices[k]` is the element index into input `k` of batch shape
/// `shapes[k]` (each broadcasting to `out_shape`), `out_element` the output's
/// `width` scalars. The caller reads its inputs by index (so one index can
/// serve several arrays of one shape). One pass; large batches run in
/// parallel.
pub fn zip_indices<T: Real, const K: usize>(
    shapes: [&[usize]; K],
    out: &mut [T],
    out_shape: &[usize],
    width: usize,
    f: impl Fn([usize; K], &mut [T]) + Sync,
) {
    let n: usize = out_shape.iter().product();
    assert_eq!(out.len(), n * width);
    if n == 0 {
        return;
    }
    if shapes.iter().all(|s| *s == out_shape) {
        for_ranges::<T, false>(out, width, |start, o| {
            for (k, oc) in o.chunks_exact_mut(width).enumerate() {
                f([start + k; K], oc);
            }
        });
        return;
    }
    let strides = shapes.map(|s| broadcast_strides(s, out_shape));
    for_ranges::<T, false>(out, width, |start, o| {
        let nd = out_shape.len();
        let mut idx = vec![0usize; nd];
        let mut rem = start;
        for d in (0..nd).rev() {
            idx[d] = rem % out_shape[d];
            rem /= out_shape[d];
        }
        let mut off: [usize; K] =
            core::array::from_fn(|k| (0..nd).map(|d| idx[d] * strides[k][d]).sum());
        for oc in o.chunks_exact_mut(width) {
            f(off, oc);
            let mut d = nd;
            while d > 0 {
                d -= 1;
                idx[d] += 1;
                for (o, st) in off.iter_mut().zip(&strides) {
                    *o += st[d];
                }
                if idx[d] < out_shape[d] {
                    break;
                }
                for (o, st) in off.iter_mut().zip(&strides) {
                    *o -= st[d] * idx[d];
                }
                idx[d] = 0;
            }
        }
    });
}

/// The input offsets (in elements) of consecutive output elements of a
/// general broadcast, from output element `start` on, in C order.
struct Walker<'s> {
    shape: &'s [usize],
    sa: &'s [usize],
    sb: &'s [usize],
    idx: Vec<usize>,
    ia: usize,
    ib: usize,
}

impl<'s> Walker<'s> {
    fn new(shape: &'s [usize], sa: &'s [usize], sb: &'s [usize], start: usize) -> Self {
        let nd = shape.len();
        let mut idx = vec![0usize; nd];
        let mut rem = start;
        for d in (0..nd).rev() {
            idx[d] = rem % shape[d];
            rem /= shape[d];
        }
        let ia = (0..nd).map(|d| idx[d] * sa[d]).sum();
        let ib = (0..nd).map(|d| idx[d] * sb[d]).sum();
        Walker {
            shape,
            sa,
            sb,
            idx,
            ia,
            ib,
        }
    }
    /// The current offsets, then a step to the next output element.
    #[inline(always)]
    fn next(&mut self) -> (usize, usize) {
        let cur = (self.ia, self.ib);
        let mut d = self.shape.len();
        while d > 0 {
            d -= 1;
            self.idx[d] += 1;
            self.ia += self.sa[d];
            self.ib += self.sb[d];
            if self.idx[d] < self.shape[d] {
                break;
            }
            self.ia -= self.sa[d] * self.idx[d];
            self.ib -= self.sb[d] * self.idx[d];
            self.idx[d] = 0;
        }
        cur
    }
}

/// `out[i] = f(inp[i])` for elements of width `A` mapped to width `O`. One
/// pass; large batches run in parallel.
pub fn map<T: Real, const A: usize, const O: usize>(
    inp: &[T],
    out: &mut [T],
    f: impl Fn(&[T; A]) -> [T; O] + Sync,
) {
    map_with::<T, A, O, false>(inp, out, f)
}

/// [`map`] through [`simd`] (see [`zip_broadcast_wide`]).
pub fn map_wide<T: Real, const A: usize, const O: usize>(
    inp: &[T],
    out: &mut [T],
    f: impl Fn(&[T; A]) -> [T; O] + Sync,
) {
    map_with::<T, A, O, true>(inp, out, f)
}

/// [`map`] (`W = false`) or [`map_wide`] (`W = true`).
#[inline(always)]
pub fn map_with<T: Real, const A: usize, const O: usize, const W: bool>(
    inp: &[T],
    out: &mut [T],
    f: impl Fn(&[T; A]) -> [T; O] + Sync,
) {
    map_arrays::<T, [T; A], [T; O], W>(inp, out, f)
}

/// [`map_with`] over any [`Array`] types (see [`zip_arrays`]).
#[inline(always)]
pub fn map_arrays<T: Real, A: Array<T>, O: Array<T>, const W: bool>(
    inp: &[T],
    out: &mut [T],
    f: impl Fn(&A) -> O + Sync,
) {
    let (la, lo) = (A::LEN, O::LEN);
    map_blocks::<T, W>(
        inp,
        la,
        out,
        lo,
        #[inline(always)]
        |i, o| {
            for (x, oc) in i.chunks_exact(la).zip(o.chunks_exact_mut(lo)) {
                f(A::from_slice(x)).write_to(oc);
            }
        },
    );
}

/// `f(inputs, outputs)` over contiguous ranges of elements (`la` input and
/// `lo` output scalars each), in parallel tasks for large batches: for
/// kernels that process a range at once (e.g. [`crate::simd::mat3_apply`]).
#[inline(always)]
pub fn map_blocks<T: Real, const W: bool>(
    inp: &[T],
    la: usize,
    out: &mut [T],
    lo: usize,
    f: impl Fn(&[T], &mut [T]) + Sync,
) {
    assert_eq!(inp.len() / la, out.len() / lo);
    for_ranges::<T, W>(
        out,
        lo,
        #[inline(always)]
        |start, o| f(&inp[start * la..start * la + o.len() / lo * la], o),
    );
}

/// [`map_blocks`] over two batches of the same length: `f(a, b, outputs)`
/// on contiguous ranges of elements (`la`, `lb` input and `lo` output
/// scalars each).
#[inline(always)]
pub fn zip_blocks<T: Real, const W: bool>(
    a: (&[T], usize),
    b: (&[T], usize),
    out: &mut [T],
    lo: usize,
    f: impl Fn(&[T], &[T], &mut [T]) + Sync,
) {
    let ((a, la), (b, lb)) = (a, b);
    assert_eq!(a.len() / la, out.len() / lo);
    assert_eq!(b.len() / lb, out.len() / lo);
    for_ranges::<T, W>(
        out,
        lo,
        #[inline(always)]
        |start, o| {
            let n = o.len() / lo;
            f(
                &a[start * la..(start + n) * la],
                &b[start * lb..(start + n) * lb],
                o,
            )
        },
    );
}

/// [`map_blocks`] for kernels that can fail: `f` returns the first bad
/// element of its range (its index in the range, and why); the first bad
/// element of the whole batch is returned.
#[inline(always)]
pub fn try_map_blocks<T: Real, const W: bool>(
    inp: &[T],
    la: usize,
    out: &mut [T],
    lo: usize,
    f: impl Fn(&[T], &mut [T]) -> Result<(), (usize, &'static str)> + Sync,
) -> Result<(), BadElement> {
    assert_eq!(inp.len() / la, out.len() / lo);
    let first = std::sync::Mutex::new(None::<BadElement>);
    for_ranges::<T, W>(
        out,
        lo,
        #[inline(always)]
        |start, o| {
            if let Err((k, reason)) = f(&inp[start * la..start * la + o.len() / lo * la], o) {
                let index = start + k;
                let mut g = first.lock().unwrap();
                if g.as_ref().is_none_or(|e| e.index > index) {
                    *g = Some(BadElement { index, reason });
                }
            }
        },
    );
    match first.into_inner().unwrap() {
        None => Ok(()),
        Some(e) => Err(e),
    }
}

/// Like [`map`], with a flag per element: `f` returns the element's output and
/// its flag, written to `flags[i]` (`flags` holds one entry per element).
/// `cost`: the element's cost relative to a cheap kernel's (see [`task_len_cost`]).
pub fn map_flagged<T: Real, const A: usize, const O: usize>(
    inp: &[T],
    out: &mut [T],
    flags: &mut [bool],
    cost: usize,
    f: impl Fn(&[T; A]) -> ([T; O], bool) + Sync,
) {
    map_flagged_blocks(inp, A, out, O, flags, cost, |i, o, fl| {
        for ((x, oc), flag) in i.chunks_exact(A).zip(o.chunks_exact_mut(O)).zip(fl) {
            let (v, b) = f(x.try_into().unwrap());
            oc.copy_from_slice(&v);
            *flag = b;
        }
    })
}

/// [`map_flagged`] for kernels over ranges: `f(inputs, outputs, flags)` on
/// contiguous ranges of elements (`la` input and `lo` output scalars and
/// one flag each).
pub fn map_flagged_blocks<T: Real>(
    inp: &[T],
    la: usize,
    out: &mut [T],
    lo: usize,
    flags: &mut [bool],
    cost: usize,
    f: impl Fn(&[T], &mut [T], &mut [bool]) + Sync,
) {
    let n = inp.len() / la;
    assert_eq!(n, out.len() / lo);
    assert_eq!(n, flags.len());
    let job = |start: usize, o: &mut [T], fl: &mut [bool]| {
        f(&inp[start * la..start * la + fl.len() * la], o, fl)
    };
    #[cfg(feature = "parallel")]
    if let Some(per) = task_len_cost(n, cost) {
        use rayon::prelude::*;
        out.par_chunks_mut(lo * per)
            .zip(flags.par_chunks_mut(per))
            .enumerate()
            .for_each(|(k, (o, fl))| job(k * per, o, fl));
        return;
    }
    let _ = cost;
    job(0, out, flags);
}

/// Like [`map`], but `f` may reject an element; the first rejection (lowest
/// index, also when run in parallel) is returned with its flat index. The
/// output is then partially written.
pub fn try_map<T: Real, const A: usize, const O: usize>(
    inp: &[T],
    out: &mut [T],
    f: impl Fn(&[T; A]) -> Result<[T; O], &'static str> + Sync,
) -> Result<(), BadElement> {
    try_map_with::<T, A, O, false>(inp, out, f)
}

/// [`try_map`] through [`simd`] (see [`zip_broadcast_wide`]).
pub fn try_map_wide<T: Real, const A: usize, const O: usize>(
    inp: &[T],
    out: &mut [T],
    f: impl Fn(&[T; A]) -> Result<[T; O], &'static str> + Sync,
) -> Result<(), BadElement> {
    try_map_with::<T, A, O, true>(inp, out, f)
}

/// [`try_map`] (`W = false`) or [`try_map_wide`] (`W = true`).
#[inline(always)]
pub fn try_map_with<T: Real, const A: usize, const O: usize, const W: bool>(
    inp: &[T],
    out: &mut [T],
    f: impl Fn(&[T; A]) -> Result<[T; O], &'static str> + Sync,
) -> Result<(), BadElement> {
    try_map_arrays::<T, [T; A], [T; O], W>(inp, out, f)
}

/// [`try_map_with`] over any [`Array`] types (see [`zip_arrays`]).
#[inline(always)]
pub fn try_map_arrays<T: Real, A: Array<T>, O: Array<T>, const W: bool>(
    inp: &[T],
    out: &mut [T],
    f: impl Fn(&A) -> Result<O, &'static str> + Sync,
) -> Result<(), BadElement> {
    let (la, lo) = (A::LEN, O::LEN);
    try_map_blocks::<T, W>(
        inp,
        la,
        out,
        lo,
        #[inline(always)]
        |i, o| {
            for (k, (x, oc)) in i.chunks_exact(la).zip(o.chunks_exact_mut(lo)).enumerate() {
                f(A::from_slice(x))
                    .map_err(|reason| (k, reason))?
                    .write_to(oc);
            }
            Ok(())
        },
    )
}

// ------------------------------------------------ several outputs per element

/// A per-element result written to several output buffers, one array each:
/// an operation's value and its Jacobians (`(A, B)` or `(A, B, C)`).
pub trait Multi<T: Real>: Sized {
    /// The widths (scalars per element) of the outputs.
    fn widths() -> Vec<usize>;
    /// Writes this result as element `i` of `outs`.
    fn write(&self, outs: &mut [&mut [T]], i: usize);
}

impl<T: Real, A: Array<T>, B: Array<T>> Multi<T> for (A, B) {
    fn widths() -> Vec<usize> {
        vec![A::LEN, B::LEN]
    }
    #[inline(always)]
    fn write(&self, outs: &mut [&mut [T]], i: usize) {
        self.0.write_to(&mut outs[0][i * A::LEN..(i + 1) * A::LEN]);
        self.1.write_to(&mut outs[1][i * B::LEN..(i + 1) * B::LEN]);
    }
}

impl<T: Real, A: Array<T>, B: Array<T>, C: Array<T>> Multi<T> for (A, B, C) {
    fn widths() -> Vec<usize> {
        vec![A::LEN, B::LEN, C::LEN]
    }
    #[inline(always)]
    fn write(&self, outs: &mut [&mut [T]], i: usize) {
        self.0.write_to(&mut outs[0][i * A::LEN..(i + 1) * A::LEN]);
        self.1.write_to(&mut outs[1][i * B::LEN..(i + 1) * B::LEN]);
        self.2.write_to(&mut outs[2][i * C::LEN..(i + 1) * C::LEN]);
    }
}

/// Runs `job(start, m, outs)` over `n` elements whose outputs are the buffers
/// `outs` (element widths `widths`), split at the same element boundaries
/// into parallel tasks for large batches; with `W` through [`simd`]. Public
/// for kernels whose output widths are known only at run time (the
/// B-splines' `k` Jacobian blocks, [`crate::bspline`]).
pub fn for_ranges_multi<T: Real, const W: bool>(
    mut outs: Vec<&mut [T]>,
    widths: &[usize],
    n: usize,
    job: impl Fn(usize, usize, &mut [&mut [T]]) + Sync,
) {
    let run = |start: usize, m: usize, o: &mut [&mut [T]]| {
        if W {
            simd(
                #[inline(always)]
                || job(start, m, o),
            )
        } else {
            job(start, m, o)
        }
    };
    #[cfg(feature = "parallel")]
    if let Some(per) = task_len(n) {
        use rayon::prelude::*;
        let tasks = n.div_ceil(per);
        let mut split: Vec<Vec<&mut [T]>> = (0..tasks).map(|_| Vec::new()).collect();
        for (buf, &w) in outs.into_iter().zip(widths) {
            for (t, c) in buf.chunks_mut(w * per).enumerate() {
                split[t].push(c);
            }
        }
        split.into_par_iter().enumerate().for_each(|(t, mut o)| {
            let start = t * per;
            run(start, per.min(n - start), &mut o)
        });
        return;
    }
    let _ = widths;
    run(0, n, &mut outs);
}

/// `f(inp[i])` for a kernel with several outputs (see [`Multi`]): `outs[k]`
/// holds `n · widths[k]` scalars. One pass; large batches run in parallel.
pub fn map_multi<T: Real, A: Array<T>, P: Multi<T>, const W: bool>(
    inp: &[T],
    outs: Vec<&mut [T]>,
    f: impl Fn(&A) -> P + Sync,
) {
    let n = inp.len() / A::LEN;
    let widths = P::widths();
    for (o, w) in outs.iter().zip(&widths) {
        assert_eq!(o.len(), n * w);
    }
    for_ranges_multi::<T, W>(outs, &widths, n, |start, m, o| {
        let i = &inp[start * A::LEN..(start + m) * A::LEN];
        for (k, x) in i.chunks_exact(A::LEN).enumerate() {
            f(A::from_slice(x)).write(o, k);
        }
    });
}

/// `f(a[i], b[i])` over the broadcast of two batches, for a kernel with
/// several outputs (see [`Multi`], [`zip_arrays`]).
#[allow(clippy::too_many_arguments)]
pub fn zip_multi<T, U, A, B, P, const W: bool>(
    a: &[T],
    a_shape: &[usize],
    b: &[U],
    b_shape: &[usize],
    outs: Vec<&mut [T]>,
    out_shape: &[usize],
    f: impl Fn(&A, &B) -> P + Sync,
) where
    T: Real,
    U: Real,
    A: Array<T>,
    B: Array<U>,
    P: Multi<T>,
{
    let n: usize = out_shape.iter().product();
    let (na, nb) = (a.len() / A::LEN, b.len() / B::LEN);
    assert_eq!(na, a_shape.iter().product::<usize>());
    assert_eq!(nb, b_shape.iter().product::<usize>());
    let widths = P::widths();
    for (o, w) in outs.iter().zip(&widths) {
        assert_eq!(o.len(), n * w);
    }
    if n == 0 {
        return;
    }
    let same = na == n && nb == n && a_shape == b_shape;
    let sa = broadcast_strides(a_shape, out_shape);
    let sb = broadcast_strides(b_shape, out_shape);
    for_ranges_multi::<T, W>(outs, &widths, n, |start, m, o| {
        if same {
            for k in 0..m {
                f(chunk(a, start + k), chunk(b, start + k)).write(o, k);
            }
        } else {
            let mut w = Walker::new(out_shape, &sa, &sb, start);
            for k in 0..m {
                let (ia, ib) = w.next();
                f(chunk(a, ia), chunk(b, ib)).write(o, k);
            }
        }
    });
}

/// Index of the first element (of width `W`) holding a NaN or infinity.
pub fn first_non_finite<T: Real>(data: &[T], width: usize) -> Option<usize> {
    data.iter().position(|x| !x.is_finite()).map(|p| p / width)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn general_broadcast_matches_loops() {
        // a: (3, 1) elements of width 1, b: (1, 4) -> out (3, 4)
        let a: Vec<f64> = (0..3).map(|i| i as f64).collect();
        let b: Vec<f64> = (0..4).map(|j| 10.0 * j as f64).collect();
        let shape = broadcast_shapes(&[3, 1], &[1, 4]).unwrap();
        let mut out = vec![0.0; 12];
        zip_broadcast::<f64, f64, 1, 1, 1>(&a, &[3, 1], &b, &[1, 4], &mut out, &shape, |x, y| {
            [x[0] + y[0]]
        });
        for i in 0..3 {
            for j in 0..4 {
                assert_eq!(out[i * 4 + j], i as f64 + 10.0 * j as f64);
            }
        }
        // a: (2, 3) with b: (3,)
        let a: Vec<f64> = (0..6).map(|i| i as f64).collect();
        let b = vec![100.0, 200.0, 300.0];
        let mut out = vec![0.0; 6];
        zip_broadcast::<f64, f64, 1, 1, 1>(&a, &[2, 3], &b, &[3], &mut out, &[2, 3], |x, y| {
            [x[0] + y[0]]
        });
        assert_eq!(out, vec![100.0, 201.0, 302.0, 103.0, 204.0, 305.0]);
    }

    #[test]
    fn empty_and_scalar() {
        let mut out: Vec<f64> = vec![];
        zip_broadcast::<f64, f64, 1, 1, 1>(&[], &[0], &[1.0], &[], &mut out, &[0], |x, y| {
            [x[0] + y[0]]
        });
        let mut out = vec![0.0];
        zip_broadcast::<f64, f64, 1, 1, 1>(&[1.0], &[], &[2.0], &[], &mut out, &[], |x, y| {
            [x[0] + y[0]]
        });
        assert_eq!(out, vec![3.0]);
    }

    #[test]
    fn parallel_paths_match_serial() {
        let n = PAR_MIN * 3 + 17;
        let a: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let b: Vec<f64> = (0..n).map(|i| 0.5 * i as f64).collect();
        for threads in [1, 2] {
            set_num_threads(threads);
            let mut out = vec![0.0; n];
            zip_broadcast::<f64, f64, 1, 1, 1>(&a, &[n], &b, &[n], &mut out, &[n], |x, y| {
                [x[0] + y[0]]
            });
            assert!(out.iter().enumerate().all(|(i, v)| *v == 1.5 * i as f64));
            let mut out = vec![0.0; n];
            map::<f64, 1, 1>(&a, &mut out, |x| [2.0 * x[0]]);
            assert!(out.iter().enumerate().all(|(i, v)| *v == 2.0 * i as f64));
            let mut out = vec![0.0; n];
            let mut flags = vec![false; n];
            map_flagged::<f64, 1, 1>(&a, &mut out, &mut flags, 1, |x| {
                ([x[0] + 1.0], x[0] as usize % 3 == 1)
            });
            assert!(out.iter().enumerate().all(|(i, v)| *v == i as f64 + 1.0));
            assert!(flags.iter().enumerate().all(|(i, f)| *f == (i % 3 == 1)));
            // general broadcasting: (n/17 .. ) shapes (3, 1) x (1, m)
            let m = PAR_MIN / 2 + 3;
            let x = [1.0, 2.0, 3.0];
            let y: Vec<f64> = (0..m).map(|j| j as f64).collect();
            let mut out = vec![0.0; 3 * m];
            zip_broadcast::<f64, f64, 1, 1, 1>(
                &x,
                &[3, 1],
                &y,
                &[1, m],
                &mut out,
                &[3, m],
                |p, q| [p[0] * 1e6 + q[0]],
            );
            for i in 0..3 {
                for j in 0..m {
                    assert_eq!(out[i * m + j], x[i] * 1e6 + j as f64);
                }
            }
            // the first bad element is reported, however the work was split
            let mut out = vec![0.0; n];
            let bad = [n - 5, PAR_MIN + 1, 2 * PAR_MIN + 3];
            let e = try_map::<f64, 1, 1>(&a, &mut out, |x| {
                if bad.contains(&(x[0] as usize)) {
                    Err("bad")
                } else {
                    Ok(*x)
                }
            })
            .unwrap_err();
            assert_eq!(e.index, PAR_MIN + 1);
        }
        set_num_threads(num_threads());
    }
}
