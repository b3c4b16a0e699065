//! A few SIMD lanes of one float type behind one interface, so that a kernel
//! is written once for float64 (four AVX2 lanes) and float32 (eight).
//!
//! Every method is `#[inline(always)]` around one or a few intrinsics; they
//! are only called from functions compiled with `#[target_feature(enable =
//! "avx2,fma")]`, into which they inline (then the intrinsics do too). Each
//! operation rounds as its scalar IEEE counterpart, lane by lane: `fma` is
//! the fused multiply-add, `mul_add` in scalar code.

#![cfg(target_arch = "x86_64")]

use core::arch::x86_64::*;

/// `N` lanes of a float type (`S`). Masks are vectors whose lanes are all
/// ones (true) or all zeros (false), as the comparison intrinsics make them.
pub(crate) trait Lanes: Copy {
    /// The scalar type.
    type S: crate::real::Real;
    /// The number of lanes.
    const N: usize;
    /// Coefficients of `(sin r − r)/r³` in `s = r²` on `|r| ≤ π/4`, lowest
    /// degree first (see [`super::math::sincos`]).
    const SIN: &'static [f64];
    /// Coefficients of `(cos r − 1 + r²/2)/r⁴` in `s = r²`, lowest first.
    const COS: &'static [f64];
    /// `π/2 = C1 + C2 + C3`, `C1` and `C2` short enough that `k·C1` and
    /// `k·C2` are exact for `|k| ≤ K_MAX`.
    const PIO2: [f64; 3];
    /// The largest quadrant number the reduction handles exactly.
    const K_MAX: f64;

    /// All lanes `x` (rounded to `S`).
    fn splat(x: f64) -> Self;
    /// `N` values from `p`.
    ///
    /// # Safety
    /// `p` must point at `N` readable values.
    unsafe fn load(p: *const Self::S) -> Self;
    /// # Safety
    /// `p` must point at `N` writable values.
    unsafe fn store(self, p: *mut Self::S);
    /// `N` elements of 3 interleaved values each (`[x0 y0 z0 x1 …]`) as
    /// `[x, y, z]`.
    ///
    /// # Safety
    /// `p` must point at `3N` readable values.
    unsafe fn load3(p: *const Self::S) -> [Self; 3];
    /// The inverse of [`Lanes::load3`].
    ///
    /// # Safety
    /// `p` must point at `3N` writable values.
    unsafe fn store3(v: [Self; 3], p: *mut Self::S);
    /// `N` elements of 4 interleaved values each as `[x, y, z, w]`.
    ///
    /// # Safety
    /// `p` must point at `4N` readable values.
    unsafe fn load4(p: *const Self::S) -> [Self; 4];
    /// The inverse of [`Lanes::load4`].
    ///
    /// # Safety
    /// `p` must point at `4N` writable values.
    unsafe fn store4(v: [Self; 4], p: *mut Self::S);

    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    /// `self · b + c`, one rounding.
    fn fma(self, b: Self, c: Self) -> Self;
    /// `c − self · b`, one rounding.
    fn fnma(self, b: Self, c: Self) -> Self;
    fn sqrt(self) -> Self;
    /// To the nearest integer, ties to even.
    fn round(self) -> Self;
    fn and(self, o: Self) -> Self;
    fn or(self, o: Self) -> Self;
    /// `!self & o`.
    fn andnot(self, o: Self) -> Self;
    fn xor(self, o: Self) -> Self;
    /// Lanes of `b` where `m` is true, of `self` elsewhere.
    fn blend(self, b: Self, m: Self) -> Self;
    /// `self < o` (false for NaN).
    fn lt(self, o: Self) -> Self;
    /// `self ≤ o` (false for NaN).
    fn le(self, o: Self) -> Self;
    /// `self == o` (false for NaN).
    fn eq(self, o: Self) -> Self;
    /// One bit per lane, set where `self`'s sign bit is.
    fn bits(self) -> u32;
    /// For lanes holding integers `k` (`|k| ≤ K_MAX`): bit 0 of `k`, and bit 1
    /// of `k` and of `k + 1`, each moved to the sign bit (the rest zero).
    fn quadrant_signs(self) -> (Self, Self, Self);

    /// `|self|`.
    #[inline(always)]
    fn abs(self) -> Self {
        Self::splat(-0.0).andnot(self)
    }
    /// All lanes true.
    #[inline(always)]
    fn all(self) -> bool {
        self.bits() == (1u32 << Self::N) - 1
    }
}

/// Four float64 lanes (AVX2).
#[derive(Clone, Copy)]
pub(crate) struct F64x4(pub __m256d);

impl Lanes for F64x4 {
    type S = f64;
    const N: usize = 4;
    /// A degree-5 Chebyshev fit (mpmath, 50 digits, at 6 Chebyshev nodes in
    /// `s ∈ [0, (π/4)²]`): relative error 2.0e-16 of `(sin r − r)/r³`, whose
    /// term is at most 0.103 of `sin r`.
    const SIN: &'static [f64] = &[
        -0.16666666666666666,
        0.008333333333330948,
        -0.00019841269836758574,
        2.755731610255244e-06,
        -2.5051131845003624e-08,
        1.5918129294866608e-10,
    ];
    /// The same fit of `(cos r − 1 + r²/2)/r⁴`: relative error 5.7e-17,
    /// of a term at most 0.016 of `cos r`.
    const COS: &'static [f64] = &[
        0.041666666666666664,
        -0.0013888888888887398,
        2.480158729876569e-05,
        -2.7557317271729793e-07,
        2.08761462684032e-09,
        -1.1382632425521717e-11,
    ];
    /// 33, 33 and 53 significant bits: `k·C1`, `k·C2` exact for `|k| < 2²⁰`,
    /// the three together within 6.4e-38 (relative) of π/2.
    const PIO2: [f64; 3] = [
        1.5707963267341256,
        6.077100506303966e-11,
        2.0222662487959506e-21,
    ];
    const K_MAX: f64 = 1048575.0;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY: AVX is enabled in every caller (see the module's doc).
        F64x4(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    unsafe fn load(p: *const f64) -> Self {
        F64x4(_mm256_loadu_pd(p))
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        _mm256_storeu_pd(p, self.0)
    }
    #[inline(always)]
    unsafe fn load3(p: *const f64) -> [Self; 3] {
        // a = [x0 y0 z0 x1], b = [y1 z1 x2 y2], c = [z2 x3 y3 z3]
        let a = _mm256_loadu_pd(p);
        let b = _mm256_loadu_pd(p.add(4));
        let c = _mm256_loadu_pd(p.add(8));
        let pp = _mm256_permute2f128_pd(a, b, 0x30); // [x0 y0 | x2 y2]
        let qq = _mm256_permute2f128_pd(a, c, 0x21); // [z0 x1 | z2 x3]
        let rr = _mm256_permute2f128_pd(b, c, 0x30); // [y1 z1 | y3 z3]
        [
            F64x4(_mm256_shuffle_pd(pp, qq, 0b1010)),
            F64x4(_mm256_shuffle_pd(pp, rr, 0b0101)),
            F64x4(_mm256_shuffle_pd(qq, rr, 0b1010)),
        ]
    }
    #[inline(always)]
    unsafe fn store3([x, y, z]: [Self; 3], p: *mut f64) {
        let p2 = _mm256_shuffle_pd(x.0, y.0, 0b0000); // [x0 y0 | x2 y2]
        let q2 = _mm256_shuffle_pd(z.0, x.0, 0b1010); // [z0 x1 | z2 x3]
        let r2 = _mm256_shuffle_pd(y.0, z.0, 0b1111); // [y1 z1 | y3 z3]
        _mm256_storeu_pd(p, _mm256_permute2f128_pd(p2, q2, 0x20));
        _mm256_storeu_pd(p.add(4), _mm256_permute2f128_pd(r2, p2, 0x30));
        _mm256_storeu_pd(p.add(8), _mm256_permute2f128_pd(q2, r2, 0x31));
    }
    #[inline(always)]
    unsafe fn load4(p: *const f64) -> [Self; 4] {
        let r: [__m256d; 4] = core::array::from_fn(|i| _mm256_loadu_pd(p.add(4 * i)));
        transpose4(r).map(F64x4)
    }
    #[inline(always)]
    unsafe fn store4(v: [Self; 4], p: *mut f64) {
        let r = transpose4(v.map(|x| x.0));
        for (i, x) in r.iter().enumerate() {
            _mm256_storeu_pd(p.add(4 * i), *x);
        }
    }

    #[inline(always)]
    fn add(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_add_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_sub_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_mul_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_div_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn fma(self, b: Self, c: Self) -> Self {
        F64x4(unsafe { _mm256_fmadd_pd(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn fnma(self, b: Self, c: Self) -> Self {
        F64x4(unsafe { _mm256_fnmadd_pd(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F64x4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn round(self) -> Self {
        F64x4(unsafe { _mm256_round_pd(self.0, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC) })
    }
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_and_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_or_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn andnot(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_andnot_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn xor(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_xor_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn blend(self, b: Self, m: Self) -> Self {
        F64x4(unsafe { _mm256_blendv_pd(self.0, b.0, m.0) })
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_cmp_pd(self.0, o.0, _CMP_LT_OQ) })
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_cmp_pd(self.0, o.0, _CMP_LE_OQ) })
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self {
        F64x4(unsafe { _mm256_cmp_pd(self.0, o.0, _CMP_EQ_OQ) })
    }
    #[inline(always)]
    fn bits(self) -> u32 {
        unsafe { _mm256_movemask_pd(self.0) as u32 }
    }
    #[inline(always)]
    fn quadrant_signs(self) -> (Self, Self, Self) {
        // k + 1.5·2⁵² holds k (two's complement) in its low mantissa bits
        unsafe {
            let b = _mm256_castpd_si256(_mm256_add_pd(self.0, _mm256_set1_pd(6755399441055744.0)));
            let b1 = _mm256_add_epi64(b, _mm256_set1_epi64x(1));
            (
                F64x4(_mm256_castsi256_pd(_mm256_slli_epi64(b, 63))),
                F64x4(_mm256_castsi256_pd(_mm256_slli_epi64(
                    _mm256_srli_epi64(b, 1),
                    63,
                ))),
                F64x4(_mm256_castsi256_pd(_mm256_slli_epi64(
                    _mm256_srli_epi64(b1, 1),
                    63,
                ))),
            )
        }
    }
}

/// The 4 × 4 transposition of rows `r`.
#[inline(always)]
unsafe fn transpose4(r: [__m256d; 4]) -> [__m256d; 4] {
    let t0 = _mm256_unpacklo_pd(r[0], r[1]); // [a0 b0 | a2 b2]
    let t1 = _mm256_unpackhi_pd(r[0], r[1]); // [a1 b1 | a3 b3]
    let t2 = _mm256_unpacklo_pd(r[2], r[3]); // [c0 d0 | c2 d2]
    let t3 = _mm256_unpackhi_pd(r[2], r[3]); // [c1 d1 | c3 d3]
    [
        _mm256_permute2f128_pd(t0, t2, 0x20),
        _mm256_permute2f128_pd(t1, t3, 0x20),
        _mm256_permute2f128_pd(t0, t2, 0x31),
        _mm256_permute2f128_pd(t1, t3, 0x31),
    ]
}
