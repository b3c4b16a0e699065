//! SO(3)'s `Exp` and `Log` over many elements, a SIMD block at a time.
//!
//! The same formulas as [`crate::so3::exp`] and [`crate::so3::log`], with
//! the same branches taken per element by blends, written once over
//! [`Lanes`] and compiled for AVX2 + FMA (four float64 or eight float32
//! lanes). The elementary functions are this crate's ([`super::math`]):
//! `sin`/`cos` within 0.75 ulp, `atan2` within 0.61 ulp, where libm's are
//! correctly rounded or nearly, so **the results can differ from the
//! element-wise functions in the last bits** (both are tested against
//! mpmath). On one machine every element gets the same bits wherever it
//! sits in a batch: lanes are independent, the last partial block is
//! padded, and the elements a block cannot take exactly (non-finite input,
//! a norm that needs rescaling, an angle beyond the reduction's range) are
//! computed by the element-wise function, which depends on the element
//! alone.

use crate::real::Real;

#[cfg(target_arch = "x86_64")]
use super::lanes::{F32x8, F64x4, Lanes};

/// `Exp` of `n` rotation vectors `w` (`3n` values) into `n` quaternions
/// `out` (`4n`): [`crate::so3::exp`] of each, vectorized where the CPU has
/// AVX2 and FMA (four float64 or eight float32 lanes), else that function's
/// loop. Returns whether every entry of `w` was finite.
pub fn exp_many<T: Real>(w: &[T], out: &mut [T]) -> bool {
    assert_eq!(w.len() / 3, out.len() / 4);
    #[cfg(target_arch = "x86_64")]
    {
        if super::has_avx2_fma() {
            if let Some((wf, of)) = super::same_type::<T, f64>(w, out) {
                // SAFETY: the CPU has AVX2 and FMA (checked just above).
                return unsafe { exp_avx2::<F64x4>(wf, of) };
            }
            if let Some((wf, of)) = super::same_type::<T, f32>(w, out) {
                // SAFETY: likewise.
                return unsafe { exp_avx2::<F32x8>(wf, of) };
            }
        }
    }
    for (x, o) in w.chunks_exact(3).zip(out.chunks_exact_mut(4)) {
        o.copy_from_slice(&crate::so3::exp(x.try_into().unwrap()));
    }
    crate::batch::first_non_finite(w, 3).is_none()
}

/// `Log` of `n` unit quaternions `q` (`4n` values) into `n` rotation
/// vectors `out` (`3n`): [`crate::so3::log`] of each, vectorized like
/// [`exp_many`].
pub fn log_many<T: Real>(q: &[T], out: &mut [T]) {
    assert_eq!(q.len() / 4, out.len() / 3);
    #[cfg(target_arch = "x86_64")]
    {
        if super::has_avx2_fma() {
            if let Some((qf, of)) = super::same_type::<T, f64>(q, out) {
                // SAFETY: the CPU has AVX2 and FMA (checked just above).
                return unsafe { log_avx2::<F64x4>(qf, of) };
            }
            if let Some((qf, of)) = super::same_type::<T, f32>(q, out) {
                // SAFETY: likewise.
                return unsafe { log_avx2::<F32x8>(qf, of) };
            }
        }
    }
    for (x, o) in q.chunks_exact(4).zip(out.chunks_exact_mut(3)) {
        o.copy_from_slice(&crate::so3::log(x.try_into().unwrap()));
    }
}

/// `x² + y² + z²` summed left to right, as [`crate::real::norm`] does, and
/// whether `norm` would return its square root as is (the sum neither
/// overflowed nor lost bits to underflow, or is zero).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn sum_sq<V: Lanes>([x, y, z]: [V; 3]) -> (V, V) {
    let s = x.mul(x).add(y.mul(y)).add(z.mul(z));
    let t = |v: V::S| V::splat(v.to_f64());
    let small = V::S::SQRT_MIN_POSITIVE * V::S::SQRT_MIN_POSITIVE * V::S::from_f64(256.0);
    let big = V::S::SQRT_MAX * V::S::SQRT_MAX * V::S::HALF;
    let zero = V::splat(0.0);
    let fast = t(small).lt(s).and(s.lt(t(big))).or(s.eq(zero));
    (s, fast)
}

/// [`exp_many`] in blocks; lanes outside the block's range by [`crate::so3::exp`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn exp_avx2<V: Lanes>(w: &[V::S], out: &mut [V::S]) -> bool {
    let c = |v: V::S| V::splat(v.to_f64());
    let eps4 = V::S::EPS_POW_QUARTER;
    let mut finite = true;
    super::blocks(V::N, w, 3, out, 4, V::S::ZERO, |pi, po| {
        let v = V::load3(pi);
        let (s, fast) = sum_sq(v);
        let theta = s.sqrt();
        let (sn, cs, ok) = super::math::sincos(theta.mul(c(V::S::HALF)));
        // the series below EPSILON^(1/4), as `series::half_angle_coeffs`
        let ser = theta.lt(c(eps4));
        let t2 = theta.mul(theta);
        let c_ser = c(V::S::ONE)
            .sub(t2.mul(c(V::S::from_f64(1.0 / 8.0))))
            .add(t2.mul(t2).mul(c(V::S::from_f64(1.0 / 384.0))));
        let k_ser = c(V::S::HALF).sub(t2.mul(c(V::S::from_f64(1.0 / 48.0))));
        let k = sn.div(theta).blend(k_ser, ser);
        let cw = cs.blend(c_ser, ser);
        V::store4([k.mul(v[0]), k.mul(v[1]), k.mul(v[2]), cw], po);
        let good = fast.and(ok.or(ser));
        if !good.all() {
            let bad = !good.bits();
            for l in 0..V::N {
                if bad & (1 << l) != 0 {
                    let x: &[V::S; 3] = core::slice::from_raw_parts(pi.add(3 * l), 3)
                        .try_into()
                        .unwrap();
                    finite &= x.iter().all(|v| v.is_finite());
                    let q = crate::so3::exp(x);
                    core::ptr::copy_nonoverlapping(q.as_ptr(), po.add(4 * l), 4);
                }
            }
        }
    });
    finite
}

/// [`log_many`] in blocks; lanes outside the block's range by [`crate::so3::log`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn log_avx2<V: Lanes>(q: &[V::S], out: &mut [V::S]) {
    let c = |v: V::S| V::splat(v.to_f64());
    let one = V::S::ONE;
    super::blocks(V::N, q, 4, out, 3, V::S::ZERO, |pi, po| {
        let [x, y, z, w] = V::load4(pi);
        let (s, fast) = sum_sq([x, y, z]);
        let n = s.sqrt();
        let aw = w.abs();
        // `series::atan_ratio(n, |w|)`, both branches
        let ser = n.lt(c(V::S::EPS_POW_QUARTER * V::S::HALF));
        let inv_w = c(one).div(aw);
        let xx = n.mul(inv_w);
        let third = c(V::S::from_f64(1.0 / 3.0));
        let f_ser = c(V::S::TWO)
            .mul(inv_w)
            .mul(c(one).sub(xx.mul(xx).mul(third)));
        let at = super::math::atan2(n, aw);
        let f = c(V::S::TWO).mul(at).div(n).blend(f_ser, ser);
        let f = f.blend(f.xor(V::splat(-0.0)), w.lt(c(V::S::ZERO)));
        V::store3([f.mul(x), f.mul(y), f.mul(z)], po);
        if !fast.all() {
            let bad = !fast.bits();
            for l in 0..V::N {
                if bad & (1 << l) != 0 {
                    let e = core::slice::from_raw_parts(pi.add(4 * l), 4);
                    let r = crate::so3::log(e.try_into().unwrap());
                    core::ptr::copy_nonoverlapping(r.as_ptr(), po.add(3 * l), 3);
                }
            }
        }
    });
}
