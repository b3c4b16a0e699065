//! Hand-vectorized kernels: AVX2 on x86-64, chosen at run time.
//!
//! - [`mat3_apply`]: one rotation matrix on many points (SO(3)/SE(3) act), with
//!   the bits of the scalar code;
//! - [`atan2x4`]: four `atan2` at once (the Euler angles' three), ≤ 0.61 ulp.
//!
//! `mat3_apply` computes exactly what its scalar form computes, in the
//! same order of operations (IEEE `+` and `×` lane by lane, no fused
//! multiply-add), so the results are bit-identical on every CPU; only the
//! layout work (loading interleaved points into one register per coordinate)
//! is new. Tested against the scalar form bit for bit (`tests` below and
//! `tests/test_act_many.py`).

use crate::real::Real;

pub mod euler;
#[cfg(target_arch = "x86_64")]
mod lanes;
mod math;
pub mod se3;
pub mod so3;

#[cfg(target_arch = "x86_64")]
pub use math::atan2x4;
pub use math::{atan2_each, sincos_each};

/// Runs `block(input, output)` on every full block of `n` elements (`a`
/// input and `b` output values each), then on the rest padded with `pad`
/// (an input every lane takes without falling back). `n · max(a, b) ≤ 64`.
#[inline(always)]
pub(crate) unsafe fn blocks<S: Copy>(
    n: usize,
    inp: &[S],
    a: usize,
    out: &mut [S],
    b: usize,
    pad: S,
    mut block: impl FnMut(*const S, *mut S),
) {
    // the padded block's buffers: 8 lanes of up to 9 values (a 3×3 matrix)
    const CAP: usize = 72;
    assert!(
        n * a.max(b) <= CAP,
        "simd::blocks: {n} lanes of {a} → {b} values exceed {CAP}"
    );
    let count = inp.len() / a;
    assert!(out.len() / b >= count);
    let full = count / n;
    for k in 0..full {
        block(inp.as_ptr().add(k * n * a), out.as_mut_ptr().add(k * n * b));
    }
    let rest = count - full * n;
    if rest > 0 {
        let mut i = [pad; CAP];
        let mut o = [pad; CAP];
        i[..rest * a].copy_from_slice(&inp[full * n * a..count * a]);
        block(i.as_ptr(), o.as_mut_ptr());
        out[full * n * b..count * b].copy_from_slice(&o[..rest * b]);
    }
}

/// The lanes of a block whose mask `good` is false, computed again by the
/// element-wise `f` from the block's input `pi` (`A` values an element)
/// into its output `po` (`B` values).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) unsafe fn redo_lanes<V: lanes::Lanes, const A: usize, const B: usize>(
    good: V,
    pi: *const V::S,
    po: *mut V::S,
    mut f: impl FnMut(&[V::S; A]) -> [V::S; B],
) {
    if good.all() {
        return;
    }
    let bad = !good.bits();
    for l in 0..V::N {
        if bad & (1 << l) != 0 {
            let x: &[V::S; A] = &*(pi.add(A * l) as *const [V::S; A]);
            let y = f(x);
            core::ptr::copy_nonoverlapping(y.as_ptr(), po.add(B * l), B);
        }
    }
}

/// [`redo_lanes`] for a validating kernel: `each(e)` for every lane whose
/// mask `good` is false (`e` = `first` + the lane), stopping at the first
/// error.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn try_redo_lanes<V: lanes::Lanes>(
    good: V,
    first: usize,
    mut each: impl FnMut(usize) -> Result<(), (usize, &'static str)>,
) -> Result<(), (usize, &'static str)> {
    if !good.all() {
        let bad = !good.bits();
        for l in (0..V::N).filter(|l| bad & (1 << l) != 0) {
            each(first + l)?;
        }
    }
    Ok(())
}

/// `return kernel::<F64x4>(inputs…, out)` (or `F32x8`) when `T` is float64
/// (or float32) and the CPU has AVX2 and FMA; nothing otherwise (the caller
/// goes on to its element-wise loop). Every slice is `&[T]` / `&mut [T]`.
macro_rules! on_lanes {
    ($t:ty, $kernel:ident($($i:expr),*; $o:expr)) => {
        #[cfg(target_arch = "x86_64")]
        {
            if $crate::simd::has_avx2_fma() {
                if let Some((_, o)) = $crate::simd::same_type::<$t, f64>(&[], $o) {
                    let i = ($($crate::simd::same_type::<$t, f64>($i, &mut []).unwrap().0),*);
                    // SAFETY: the CPU has AVX2 and FMA (checked just above).
                    return unsafe { $crate::simd::on_lanes!(@call $kernel, F64x4, i, o, $($i),*) };
                }
                if let Some((_, o)) = $crate::simd::same_type::<$t, f32>(&[], $o) {
                    let i = ($($crate::simd::same_type::<$t, f32>($i, &mut []).unwrap().0),*);
                    // SAFETY: likewise.
                    return unsafe { $crate::simd::on_lanes!(@call $kernel, F32x8, i, o, $($i),*) };
                }
            }
        }
    };
    (@call $kernel:ident, $v:ident, $i:ident, $o:ident, $a:expr) => {
        $kernel::<$crate::simd::lanes::$v>($i, $o)
    };
    (@call $kernel:ident, $v:ident, $i:ident, $o:ident, $a:expr, $b:expr) => {
        $kernel::<$crate::simd::lanes::$v>($i.0, $i.1, $o)
    };
}
pub(crate) use on_lanes;

/// Whether the CPU has AVX2 and FMA (detected once, then cached).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn has_avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// `out[k] = M p_k (+ t)` for points `p` stored interleaved (`[x0, y0, z0, x1,
/// …]`, `p.len() = out.len() = 3n`), each entry the left-to-right sum
/// `(m_r0 x + m_r1 y) + m_r2 z`, then `+ t_r`: the bits of
/// [`crate::quat::mat_vec`] followed by the translation. A point whose
/// product is not finite (an overflow, a NaN or ∞ input) is computed by
/// `slow` instead (the scalar path's rescaled product), as the scalar path
/// does.
///
/// float64 on x86-64 with AVX2, and float32 on x86-64 (SSE): four points a
/// step (three loads, the transposition into `x`, `y`, `z` registers, the
/// products, and back); otherwise, and for the last `n mod 4` points, the
/// scalar loop.
pub fn mat3_apply<T: Real>(
    m: &[[T; 3]; 3],
    t: Option<&[T; 3]>,
    p: &[T],
    out: &mut [T],
    slow: &(dyn Fn(&[T; 3]) -> [T; 3] + Sync),
) {
    assert_eq!(p.len(), out.len());
    assert_eq!(p.len() % 3, 0);
    #[cfg(target_arch = "x86_64")]
    {
        // the kernels' arguments in their own type (exact: T is that type)
        fn re<T: Real, U: Real>(v: T) -> U {
            U::from_f64(v.to_f64())
        }
        fn mm<T: Real, U: Real>(m: &[[T; 3]; 3]) -> [[U; 3]; 3] {
            m.map(|r| r.map(re))
        }
        fn tt<T: Real, U: Real>(t: Option<&[T; 3]>) -> Option<[U; 3]> {
            t.map(|t| t.map(re))
        }
        if let Some((pf, of)) = same_type::<T, f64>(p, out) {
            if std::is_x86_feature_detected!("avx2") {
                let slow_f64 = |q: &[f64; 3]| slow(&q.map(re)).map(re);
                // SAFETY: AVX2 is available (checked above).
                let done = unsafe { mat3_apply_avx2(mm(m), tt(t), pf, of, &slow_f64) };
                return mat3_apply_scalar(m, t, &p[done * 3..], &mut out[done * 3..], slow);
            }
        } else if let Some((pf, of)) = same_type::<T, f32>(p, out) {
            let slow_f32 = |q: &[f32; 3]| slow(&q.map(re)).map(re);
            // SSE is part of x86-64: no run-time check
            let done = mat3_apply_sse_f32(mm(m), tt(t), pf, of, &slow_f32);
            return mat3_apply_scalar(m, t, &p[done * 3..], &mut out[done * 3..], slow);
        }
    }
    mat3_apply_scalar(m, t, p, out, slow)
}

/// Four float32 points a step with SSE (4 lanes): the same transposition as
/// [`mat3_apply_avx2`] done with `shufps`; returns how many points it did.
#[cfg(target_arch = "x86_64")]
fn mat3_apply_sse_f32(
    m: [[f32; 3]; 3],
    t: Option<[f32; 3]>,
    p: &[f32],
    out: &mut [f32],
    slow: &dyn Fn(&[f32; 3]) -> [f32; 3],
) -> usize {
    use core::arch::x86_64::*;
    let n4 = p.len() / 12;
    // SAFETY: SSE is always available on x86-64; the loads and stores stay
    // within the first 12·n4 entries of `p` and `out`.
    unsafe {
        let mm: [[__m128; 3]; 3] = m.map(|r| r.map(|v| _mm_set1_ps(v)));
        let tt: Option<[__m128; 3]> = t.map(|t| t.map(|v| _mm_set1_ps(v)));
        let zero = _mm_setzero_ps();
        for k in 0..n4 {
            let [x, y, z] = lanes::load3_ps(p.as_ptr().add(12 * k));
            let row = |r: usize| {
                _mm_add_ps(
                    _mm_add_ps(_mm_mul_ps(mm[r][0], x), _mm_mul_ps(mm[r][1], y)),
                    _mm_mul_ps(mm[r][2], z),
                )
            };
            let (mut ox, mut oy, mut oz) = (row(0), row(1), row(2));
            let fin = |v: __m128| _mm_cmpeq_ps(_mm_sub_ps(v, v), zero);
            let ok = _mm_and_ps(_mm_and_ps(fin(ox), fin(oy)), fin(oz));
            if _mm_movemask_ps(ok) != 0xF {
                let r = 12 * k..12 * k + 12;
                mat3_apply_scalar(&m, t.as_ref(), &p[r.clone()], &mut out[r], slow);
                continue;
            }
            if let Some(tt) = tt {
                ox = _mm_add_ps(ox, tt[0]);
                oy = _mm_add_ps(oy, tt[1]);
                oz = _mm_add_ps(oz, tt[2]);
            }
            lanes::store3_ps([ox, oy, oz], out.as_mut_ptr().add(12 * k));
        }
    }
    4 * n4
}

/// The scalar form of [`mat3_apply`].
#[inline(always)]
fn mat3_apply_scalar<T: Real>(
    m: &[[T; 3]; 3],
    t: Option<&[T; 3]>,
    p: &[T],
    out: &mut [T],
    slow: &dyn Fn(&[T; 3]) -> [T; 3],
) {
    for (x, o) in p.chunks_exact(3).zip(out.chunks_exact_mut(3)) {
        let x: &[T; 3] = x.try_into().unwrap();
        let mut y = crate::quat::mat_vec(m, x);
        if y[0].is_finite() && y[1].is_finite() && y[2].is_finite() {
            if let Some(t) = t {
                y = [y[0] + t[0], y[1] + t[1], y[2] + t[2]];
            }
        } else {
            y = slow(x);
        }
        o.copy_from_slice(&y);
    }
}

/// `p` and `out` as slices of `U` when `T` is `U`.
#[cfg(target_arch = "x86_64")]
fn same_type<'a, T: Real, U: Real>(p: &'a [T], out: &'a mut [T]) -> Option<(&'a [U], &'a mut [U])> {
    if core::any::TypeId::of::<T>() != core::any::TypeId::of::<U>() {
        return None;
    }
    // SAFETY: T is U (same size, alignment and representation).
    unsafe {
        Some((
            core::slice::from_raw_parts(p.as_ptr() as *const U, p.len()),
            core::slice::from_raw_parts_mut(out.as_mut_ptr() as *mut U, out.len()),
        ))
    }
}

/// Four points a step; returns how many points it did (a multiple of 4).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn mat3_apply_avx2(
    m: [[f64; 3]; 3],
    t: Option<[f64; 3]>,
    p: &[f64],
    out: &mut [f64],
    slow: &dyn Fn(&[f64; 3]) -> [f64; 3],
) -> usize {
    use core::arch::x86_64::*;
    use lanes::{F64x4, Lanes};
    let n4 = p.len() / 12;
    let mm: [[__m256d; 3]; 3] = m.map(|r| r.map(|v| _mm256_set1_pd(v)));
    let tt: Option<[__m256d; 3]> = t.map(|t| t.map(|v| _mm256_set1_pd(v)));
    let zero = _mm256_setzero_pd();
    for k in 0..n4 {
        let [x, y, z] = F64x4::load3(p.as_ptr().add(12 * k)).map(|v| v.0);
        let row = |r: usize| {
            _mm256_add_pd(
                _mm256_add_pd(_mm256_mul_pd(mm[r][0], x), _mm256_mul_pd(mm[r][1], y)),
                _mm256_mul_pd(mm[r][2], z),
            )
        };
        let (mut ox, mut oy, mut oz) = (row(0), row(1), row(2));
        // finite ⇔ v − v = 0 (NaN for ±∞ and NaN)
        let fin = |v: __m256d| _mm256_cmp_pd(_mm256_sub_pd(v, v), zero, _CMP_EQ_OQ);
        let ok = _mm256_and_pd(_mm256_and_pd(fin(ox), fin(oy)), fin(oz));
        if _mm256_movemask_pd(ok) != 0xF {
            let r = 12 * k..12 * k + 12;
            mat3_apply_scalar(&m, t.as_ref(), &p[r.clone()], &mut out[r], slow);
            continue;
        }
        let dst = out.as_mut_ptr().add(12 * k);
        if let Some(tt) = tt {
            ox = _mm256_add_pd(ox, tt[0]);
            oy = _mm256_add_pd(oy, tt[1]);
            oz = _mm256_add_pd(oz, tt[2]);
        }
        F64x4::store3([ox, oy, oz].map(F64x4), dst);
    }
    4 * n4
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A reproducible uniform sample in [−1, 1) (the SIMD tests' inputs).
    pub(crate) fn lcg(s: &mut u64) -> f64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// float32 likewise.
    #[test]
    fn mat3_apply_f32_matches_scalar_bits() {
        let mut s = 9u64;
        let m: [[f32; 3]; 3] =
            core::array::from_fn(|_| core::array::from_fn(|_| lcg(&mut s) as f32));
        let t = [lcg(&mut s) as f32, 1e3, -0.5];
        let slow = |q: &[f32; 3]| [q[0] * 0.5, f32::NAN, q[2]];
        for n in [0usize, 1, 3, 4, 5, 8, 13, 64, 1001] {
            let mut p: Vec<f32> = (0..3 * n).map(|_| 1e2 * lcg(&mut s) as f32).collect();
            if n > 6 {
                p[7] = 3e38;
                p[11] = f32::INFINITY;
            }
            for tr in [None, Some(&t)] {
                let mut fast = vec![0.0f32; 3 * n];
                let mut want = vec![0.0f32; 3 * n];
                mat3_apply(&m, tr, &p, &mut fast, &slow);
                mat3_apply_scalar(&m, tr, &p, &mut want, &slow);
                for (a, b) in fast.iter().zip(&want) {
                    assert!(
                        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                        "{n}"
                    );
                }
            }
        }
    }

    /// The vectorized path gives the scalar path's bits, for every remainder,
    /// with and without a translation, and with non-finite products in a block.
    #[test]
    fn mat3_apply_matches_scalar_bits() {
        let mut s = 3u64;
        let m: [[f64; 3]; 3] = core::array::from_fn(|_| core::array::from_fn(|_| lcg(&mut s)));
        let t = [lcg(&mut s), 1e3 * lcg(&mut s), -0.5];
        let slow = |q: &[f64; 3]| [q[0] * 0.5, f64::NAN, q[2]];
        for n in [0usize, 1, 3, 4, 5, 8, 13, 64, 1001] {
            let mut p: Vec<f64> = (0..3 * n).map(|_| 1e2 * lcg(&mut s)).collect();
            if n > 6 {
                p[7] = 1e308; // an overflowing product in the second block
                p[11] = f64::INFINITY;
            }
            for tr in [None, Some(&t)] {
                let mut fast = vec![0.0; 3 * n];
                let mut want = vec![0.0; 3 * n];
                mat3_apply(&m, tr, &p, &mut fast, &slow);
                mat3_apply_scalar(&m, tr, &p, &mut want, &slow);
                for (a, b) in fast.iter().zip(&want) {
                    assert!(
                        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                        "{n}: {a} {b}"
                    );
                }
            }
        }
    }
}
