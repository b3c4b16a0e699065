//! Euler angles to quaternions over many elements, four float64 lanes at a
//! time (AVX2 + FMA): [`crate::euler::to_quat`]'s double-word sums of two
//! triple products per component, with this crate's `sin`/`cos`
//! ([`super::math::sincos`], ≤ 0.73 ulp; libm's are nearly correctly
//! rounded), so the bits can differ from `to_quat`'s in the last place
//! (both are tested against mpmath). float32 angles are computed in float64
//! lanes and rounded once, as `to_quat` does. Lanes are independent and the
//! last block is padded, so every element gets the same bits wherever it
//! sits in a batch; an element whose half angles are beyond the reduction's
//! range (or not finite) is computed by `to_quat`.

use crate::euler::EulerSeq;
use crate::real::Real;

#[cfg(target_arch = "x86_64")]
use super::lanes::{F64x4, Lanes};

/// [`crate::euler::to_quat`] of `n` angle triples (`3n` values, in sequence
/// order) into `n` quaternions (`4n`). Returns whether every angle was
/// finite (the non-finite ones give NaN quaternions).
pub fn to_quat_many<T: Real>(seq: &EulerSeq, angles: &[T], out: &mut [T]) -> bool {
    assert_eq!(angles.len() / 3, out.len() / 4);
    #[cfg(target_arch = "x86_64")]
    {
        if super::has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            return unsafe { to_quat_avx2(seq, angles, out) };
        }
    }
    let mut finite = true;
    for (a, o) in angles.chunks_exact(3).zip(out.chunks_exact_mut(4)) {
        let a: &[T; 3] = a.try_into().unwrap();
        finite &= a.iter().all(|x| x.is_finite());
        o.copy_from_slice(&crate::euler::to_quat(seq, a));
    }
    finite
}

/// Blocks of four elements ([`quats`]); float32 converted to float64 lanes
/// and back.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn to_quat_avx2<T: Real>(seq: &EulerSeq, angles: &[T], out: &mut [T]) -> bool {
    use core::arch::x86_64::*;
    let mut finite = true;
    // the elements a lane cannot take, by `to_quat`
    let mut fix = |ok: F64x4, p: *const T, o: *mut T| {
        let bad = !ok.bits() & 0xF;
        for l in (0..4).filter(|l| bad & (1 << l) != 0) {
            let e: &[T; 3] = core::slice::from_raw_parts(p.add(3 * l), 3)
                .try_into()
                .unwrap();
            finite &= e.iter().all(|x| x.is_finite());
            let r = crate::euler::to_quat(seq, e);
            core::ptr::copy_nonoverlapping(r.as_ptr(), o.add(4 * l), 4);
        }
    };
    if let Some((a, q)) = super::same_type::<T, f64>(angles, out) {
        super::blocks(4, a, 3, q, 4, 0.0, |p, o| {
            let (r, ok) = quats(seq, F64x4::load3(p));
            F64x4::store4(r, o);
            fix(ok, p as *const T, o as *mut T);
        });
    } else if let Some((a, q)) = super::same_type::<T, f32>(angles, out) {
        super::blocks(4, a, 3, q, 4, 0.0, |p, o| {
            let v = super::lanes::load3_ps(p);
            let wide = |x: __m128| F64x4(_mm256_cvtps_pd(x));
            let (r, ok) = quats(seq, [wide(v[0]), wide(v[1]), wide(v[2])]);
            let narrow = |x: F64x4| _mm256_cvtpd_ps(x.0);
            let r = [narrow(r[0]), narrow(r[1]), narrow(r[2]), narrow(r[3])];
            let r = super::lanes::transpose4_ps(r);
            for (i, row) in r.iter().enumerate() {
                _mm_storeu_ps(o.add(4 * i), *row);
            }
            fix(ok, p as *const T, o as *mut T);
        });
    } else {
        unreachable!("liekit's float types are f32 and f64");
    }
    finite
}

/// `x y z = p + lo` exactly (to the last bit of the low part) for the
/// factors `choice` picks (bit `f`: factor `f`'s sine), negated when
/// `negative`: `to_quat`'s triple product.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn triple(part: &[[F64x4; 2]; 3], choice: u8, negative: bool) -> (F64x4, F64x4) {
    let neg = |v: F64x4| v.xor(F64x4::splat(-0.0));
    let x = part[0][(choice & 1) as usize];
    let y = part[1][((choice >> 1) & 1) as usize];
    let z = part[2][((choice >> 2) & 1) as usize];
    let p1 = x.mul(y);
    let e1 = x.fma(y, neg(p1));
    let p2 = p1.mul(z);
    let e2 = p1.fma(z, neg(p2));
    let lo = e2.add(e1.mul(z));
    if negative {
        (neg(p2), neg(lo))
    } else {
        (p2, lo)
    }
}

/// Four elements' quaternions (`x, y, z, w` lanes) from their angles, and
/// which lanes are exact (`sincos` in range).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn quats(seq: &EulerSeq, a: [F64x4; 3]) -> ([F64x4; 4], F64x4) {
    let order = if seq.extrinsic { [2, 1, 0] } else { [0, 1, 2] };
    let half = F64x4::splat(0.5);
    let mut ok = F64x4::splat(f64::from_bits(u64::MAX));
    // [cos, sin] of each factor's half angle, in product order (no
    // `array::map` here or below: its closures would be compiled without
    // AVX2, and the intrinsics in them not inlined)
    let mut factor = |k: usize| {
        let (s, c, good) = super::math::sincos(a[k].mul(half));
        ok = ok.and(good);
        [c, s]
    };
    let part = [factor(order[0]), factor(order[1]), factor(order[2])];
    let component = |k: usize| {
        let [(c1, n1), (c2, n2)] = seq.terms[k];
        let (x, lx) = triple(&part, c1, n1);
        let (y, ly) = triple(&part, c2, n2);
        // two_sum(x, y), then the low parts
        let s = x.add(y);
        let bb = s.sub(x);
        let e = x.sub(s.sub(bb)).add(y.sub(bb));
        s.add(e.add(lx.add(ly)))
    };
    let q = [component(0), component(1), component(2), component(3)];
    (q, ok)
}
