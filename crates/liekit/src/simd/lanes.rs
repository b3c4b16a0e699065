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
    /// Coefficients of `(atan(√s) − √s)/s^{3/2}` on `s ∈ [0, tan²(π/8)]`,
    /// highest degree first (see [`super::math::atan2`]).
    const ATAN: &'static [f64];
    /// tan(π/8), where `atan2` switches to `(t − 1)/(t + 1)`.
    const TAN_PI_8: f64;
    /// 0, π/4, π/2, 3π/4 and π, each as the float nearest it and the rest.
    const OCTANTS: [(f64, f64); 5];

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
    /// Lane `l` from `p[l · stride]`.
    ///
    /// # Safety
    /// Those `N` values must be readable.
    unsafe fn load_strided(p: *const Self::S, stride: usize) -> Self;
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
    /// `N` elements of 9 values each (a row-major 3×3 matrix per element,
    /// `v[k]` holding entry `k` of every element) stored interleaved.
    ///
    /// # Safety
    /// `p` must point at `9N` writable values.
    unsafe fn store9(v: [Self; 9], p: *mut Self::S);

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
    /// Lanes of `b` where `m`'s sign bit is set (a true mask, or a negative
    /// number), of `self` elsewhere.
    fn blend(self, b: Self, m: Self) -> Self;
    /// IEEE `maxps`/`maxpd`: `o` unless `self > o`.
    fn max(self, o: Self) -> Self;
    /// IEEE `minps`/`minpd`: `o` unless `self < o`.
    fn min(self, o: Self) -> Self;
    /// Either is NaN.
    fn unord(self, o: Self) -> Self;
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

/// The methods of [`Lanes`] that are one intrinsic each, for the wrapper
/// `$t`: binary operations, comparisons (`cmp` with a predicate), and the
/// fused, square root, rounding and blend intrinsics.
macro_rules! lane_ops {
    ($t:ident; bin $($m:ident $i:ident),*; cmp $cmp:ident $($c:ident $p:ident),*;
     $fma:ident, $fnma:ident, $sqrt:ident, $round:ident, $blend:ident) => {
        $(
            #[inline(always)]
            fn $m(self, o: Self) -> Self {
                $t(unsafe { $i(self.0, o.0) })
            }
        )*
        $(
            #[inline(always)]
            fn $c(self, o: Self) -> Self {
                $t(unsafe { $cmp(self.0, o.0, $p) })
            }
        )*
        #[inline(always)]
        fn fma(self, b: Self, c: Self) -> Self {
            $t(unsafe { $fma(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn fnma(self, b: Self, c: Self) -> Self {
            $t(unsafe { $fnma(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            $t(unsafe { $sqrt(self.0) })
        }
        #[inline(always)]
        fn round(self) -> Self {
            $t(unsafe { $round(self.0, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC) })
        }
        #[inline(always)]
        fn blend(self, b: Self, m: Self) -> Self {
            $t(unsafe { $blend(self.0, b.0, m.0) })
        }
    };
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
    /// A Chebyshev fit of degree 11 computed with mpmath (`mpmath.chebyfit`,
    /// 50 digits), whose error `2e-19` relative to `atan` is far below
    /// rounding.
    const ATAN: &'static [f64] = &[
        0.016285756855221028,
        -0.034570561981427744,
        0.04551593220626549,
        -0.05230454270650244,
        0.05878928997834775,
        -0.06666424885738255,
        0.07692296375032143,
        -0.09090908753500877,
        0.11111111105155447,
        -0.14285714285659828,
        0.19999999999999804,
        -0.3333333333333333,
    ];
    const TAN_PI_8: f64 = 0.41421356237309503;
    /// (mpmath, 50 digits)
    const OCTANTS: [(f64, f64); 5] = [
        (0.0, 0.0),
        (core::f64::consts::FRAC_PI_4, 3.061616997868383e-17),
        (core::f64::consts::FRAC_PI_2, 6.123233995736766e-17),
        (2.356194490192345, 9.184850993605148e-17),
        (core::f64::consts::PI, 1.2246467991473532e-16),
    ];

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
    unsafe fn load_strided(p: *const f64, k: usize) -> Self {
        F64x4(_mm256_set_pd(*p.add(3 * k), *p.add(2 * k), *p.add(k), *p))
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
    unsafe fn store9(v: [Self; 9], p: *mut f64) {
        // entries 0–3 and 4–7 of each element by two transposes, entry 8 alone
        let a = transpose4([v[0].0, v[1].0, v[2].0, v[3].0]);
        let b = transpose4([v[4].0, v[5].0, v[6].0, v[7].0]);
        // (entry 8 from its register halves: a scalar load of a vector just
        // stored would wait on store forwarding)
        let (lo, hi) = (
            _mm256_castpd256_pd128(v[8].0),
            _mm256_extractf128_pd(v[8].0, 1),
        );
        for l in 0..4 {
            _mm256_storeu_pd(p.add(9 * l), a[l]);
            _mm256_storeu_pd(p.add(9 * l + 4), b[l]);
        }
        _mm_storel_pd(p.add(8), lo);
        _mm_storeh_pd(p.add(17), lo);
        _mm_storel_pd(p.add(26), hi);
        _mm_storeh_pd(p.add(35), hi);
    }

    lane_ops!(F64x4;
        bin add _mm256_add_pd, sub _mm256_sub_pd, mul _mm256_mul_pd, div _mm256_div_pd,
            and _mm256_and_pd, or _mm256_or_pd, andnot _mm256_andnot_pd, xor _mm256_xor_pd,
            max _mm256_max_pd, min _mm256_min_pd;
        cmp _mm256_cmp_pd unord _CMP_UNORD_Q, lt _CMP_LT_OQ, le _CMP_LE_OQ, eq _CMP_EQ_OQ;
        _mm256_fmadd_pd, _mm256_fnmadd_pd, _mm256_sqrt_pd, _mm256_round_pd, _mm256_blendv_pd);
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

/// Eight float32 lanes (AVX2).
#[derive(Clone, Copy)]
pub(crate) struct F32x8(pub __m256);

impl Lanes for F32x8 {
    type S = f32;
    const N: usize = 8;
    /// A degree-3 Chebyshev fit (as float64's, coefficients rounded to
    /// float32): relative error 3.1e-8 of a term at most 0.103 of `sin r`.
    const SIN: &'static [f64] = &[
        -0.1666666716337204,
        0.008333331905305386,
        -0.00019840087043121457,
        2.7249925551586784e-06,
    ];
    /// Likewise: relative error 3.0e-8 of a term at most 0.016 of `cos r`.
    const COS: &'static [f64] = &[
        0.0416666679084301,
        -0.00138888880610466,
        2.480059993104078e-05,
        -2.730095900460583e-07,
    ];
    /// 12, 12 and 24 significant bits: `k·C1`, `k·C2` exact for `|k| < 2¹²`,
    /// the three within 3.6e-18 (relative) of π/2.
    const PIO2: [f64; 3] = [
        1.57080078125,
        -4.453584551811218e-06,
        -8.705515752716053e-10,
    ];
    const K_MAX: f64 = 4095.0;
    /// A degree-4 Chebyshev fit (mpmath, coefficients rounded to float32):
    /// relative error 5.8e-8 of a term at most 0.057 of `atan`.
    const ATAN: &'static [f64] = &[
        -0.06451927870512009,
        0.10743731260299683,
        -0.14263956248760223,
        0.19999539852142334,
        -0.3333333134651184,
    ];
    const TAN_PI_8: f64 = 0.4142135679721832;
    /// (mpmath, 50 digits)
    const OCTANTS: [(f64, f64); 5] = [
        (0.0, 0.0),
        (0.7853981852531433, -2.1855694143368964e-08),
        (1.5707963705062866, -4.371138828673793e-08),
        (2.356194496154785, -5.962440319251527e-09),
        (3.1415927410125732, -8.742277657347586e-08),
    ];

    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY: AVX is enabled in every caller (see the module's doc).
        F32x8(unsafe { _mm256_set1_ps(x as f32) })
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self {
        F32x8(_mm256_loadu_ps(p))
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f32) {
        _mm256_storeu_ps(p, self.0)
    }
    #[inline(always)]
    unsafe fn load_strided(p: *const f32, k: usize) -> Self {
        let v = |i: usize| *p.add(i * k);
        F32x8(_mm256_set_ps(
            v(7),
            v(6),
            v(5),
            v(4),
            v(3),
            v(2),
            v(1),
            v(0),
        ))
    }
    #[inline(always)]
    unsafe fn load3(p: *const f32) -> [Self; 3] {
        let a = load3_ps(p);
        let b = load3_ps(p.add(12));
        core::array::from_fn(|i| F32x8(_mm256_set_m128(b[i], a[i])))
    }
    #[inline(always)]
    unsafe fn store3(v: [Self; 3], p: *mut f32) {
        let lo = v.map(|x| _mm256_castps256_ps128(x.0));
        let hi = v.map(|x| _mm256_extractf128_ps(x.0, 1));
        store3_ps(lo, p);
        store3_ps(hi, p.add(12));
    }
    #[inline(always)]
    unsafe fn load4(p: *const f32) -> [Self; 4] {
        let a = transpose4_ps(core::array::from_fn(|i| _mm_loadu_ps(p.add(4 * i))));
        let b = transpose4_ps(core::array::from_fn(|i| _mm_loadu_ps(p.add(16 + 4 * i))));
        core::array::from_fn(|i| F32x8(_mm256_set_m128(b[i], a[i])))
    }
    #[inline(always)]
    unsafe fn store4(v: [Self; 4], p: *mut f32) {
        let a = transpose4_ps(v.map(|x| _mm256_castps256_ps128(x.0)));
        let b = transpose4_ps(v.map(|x| _mm256_extractf128_ps(x.0, 1)));
        for i in 0..4 {
            _mm_storeu_ps(p.add(4 * i), a[i]);
            _mm_storeu_ps(p.add(16 + 4 * i), b[i]);
        }
    }
    #[inline(always)]
    unsafe fn store9(v: [Self; 9], p: *mut f32) {
        // each half (four elements): entries 0–3 and 4–7 by two transposes,
        // entry 8 alone
        let lo = |x: Self| _mm256_castps256_ps128(x.0);
        let hi = |x: Self| _mm256_extractf128_ps(x.0, 1);
        for (h, part) in [lo, hi].iter().enumerate() {
            let a = transpose4_ps([part(v[0]), part(v[1]), part(v[2]), part(v[3])]);
            let b = transpose4_ps([part(v[4]), part(v[5]), part(v[6]), part(v[7])]);
            let q = p.add(36 * h);
            for l in 0..4 {
                _mm_storeu_ps(q.add(9 * l), a[l]);
                _mm_storeu_ps(q.add(9 * l + 4), b[l]);
            }
            // entry 8 lane by lane from the register (no store forwarding)
            let e = part(v[8]);
            _mm_store_ss(q.add(8), e);
            _mm_store_ss(q.add(17), _mm_shuffle_ps(e, e, 1));
            _mm_store_ss(q.add(26), _mm_shuffle_ps(e, e, 2));
            _mm_store_ss(q.add(35), _mm_shuffle_ps(e, e, 3));
        }
    }

    lane_ops!(F32x8;
        bin add _mm256_add_ps, sub _mm256_sub_ps, mul _mm256_mul_ps, div _mm256_div_ps,
            and _mm256_and_ps, or _mm256_or_ps, andnot _mm256_andnot_ps, xor _mm256_xor_ps,
            max _mm256_max_ps, min _mm256_min_ps;
        cmp _mm256_cmp_ps unord _CMP_UNORD_Q, lt _CMP_LT_OQ, le _CMP_LE_OQ, eq _CMP_EQ_OQ;
        _mm256_fmadd_ps, _mm256_fnmadd_ps, _mm256_sqrt_ps, _mm256_round_ps, _mm256_blendv_ps);
    #[inline(always)]
    fn bits(self) -> u32 {
        unsafe { _mm256_movemask_ps(self.0) as u32 }
    }
    #[inline(always)]
    fn quadrant_signs(self) -> (Self, Self, Self) {
        // k + 1.5·2²³ holds k (two's complement) in its low mantissa bits
        unsafe {
            let b = _mm256_castps_si256(_mm256_add_ps(self.0, _mm256_set1_ps(12582912.0)));
            let b1 = _mm256_add_epi32(b, _mm256_set1_epi32(1));
            (
                F32x8(_mm256_castsi256_ps(_mm256_slli_epi32(b, 31))),
                F32x8(_mm256_castsi256_ps(_mm256_slli_epi32(
                    _mm256_srli_epi32(b, 1),
                    31,
                ))),
                F32x8(_mm256_castsi256_ps(_mm256_slli_epi32(
                    _mm256_srli_epi32(b1, 1),
                    31,
                ))),
            )
        }
    }
}

/// `_MM_SHUFFLE(d, c, b, a)`: lanes `[a, b]` of the first operand, `[c, d]`
/// of the second.
const fn sh(a: i32, b: i32, c: i32, d: i32) -> i32 {
    (d << 6) | (c << 4) | (b << 2) | a
}

/// Four float32 elements of 3 interleaved values as `[x, y, z]` (SSE).
///
/// # Safety
/// `p` must point at 12 readable values.
#[inline(always)]
pub(crate) unsafe fn load3_ps(p: *const f32) -> [__m128; 3] {
    // a = [x0 y0 z0 x1], b = [y1 z1 x2 y2], c = [z2 x3 y3 z3]
    let a = _mm_loadu_ps(p);
    let b = _mm_loadu_ps(p.add(4));
    let c = _mm_loadu_ps(p.add(8));
    let x1 = _mm_shuffle_ps::<{ sh(0, 0, 3, 3) }>(a, a); // [x0 · x1 ·]
    let x2 = _mm_shuffle_ps::<{ sh(2, 2, 1, 1) }>(b, c); // [x2 · x3 ·]
    let y1 = _mm_shuffle_ps::<{ sh(1, 1, 0, 0) }>(a, b); // [y0 · y1 ·]
    let y2 = _mm_shuffle_ps::<{ sh(3, 3, 2, 2) }>(b, c); // [y2 · y3 ·]
    let z1 = _mm_shuffle_ps::<{ sh(2, 2, 1, 1) }>(a, b); // [z0 · z1 ·]
    let z2 = _mm_shuffle_ps::<{ sh(0, 0, 3, 3) }>(c, c); // [z2 · z3 ·]
    [
        _mm_shuffle_ps::<{ sh(0, 2, 0, 2) }>(x1, x2),
        _mm_shuffle_ps::<{ sh(0, 2, 0, 2) }>(y1, y2),
        _mm_shuffle_ps::<{ sh(0, 2, 0, 2) }>(z1, z2),
    ]
}

/// The inverse of [`load3_ps`].
///
/// # Safety
/// `p` must point at 12 writable values.
#[inline(always)]
pub(crate) unsafe fn store3_ps([ox, oy, oz]: [__m128; 3], p: *mut f32) {
    let lo = _mm_unpacklo_ps(ox, oy); // [x0 y0 x1 y1]
    let hi = _mm_unpackhi_ps(ox, oy); // [x2 y2 x3 y3]
    let zx = _mm_shuffle_ps::<{ sh(0, 0, 1, 1) }>(oz, ox); // [z0 · x1 ·]
    let a2 = _mm_shuffle_ps::<{ sh(0, 1, 0, 2) }>(lo, zx);
    let yz = _mm_shuffle_ps::<{ sh(1, 1, 1, 1) }>(oy, oz); // [y1 · z1 ·]
    let b2 = _mm_shuffle_ps::<{ sh(0, 2, 0, 1) }>(yz, hi);
    let zx3 = _mm_shuffle_ps::<{ sh(2, 2, 3, 3) }>(oz, ox); // [z2 · x3 ·]
    let yz3 = _mm_shuffle_ps::<{ sh(3, 3, 3, 3) }>(oy, oz); // [y3 · z3 ·]
    let c2 = _mm_shuffle_ps::<{ sh(0, 2, 0, 2) }>(zx3, yz3);
    _mm_storeu_ps(p, a2);
    _mm_storeu_ps(p.add(4), b2);
    _mm_storeu_ps(p.add(8), c2);
}

/// The 4 × 4 transposition of float32 rows `r`.
#[inline(always)]
pub(crate) unsafe fn transpose4_ps(r: [__m128; 4]) -> [__m128; 4] {
    let t0 = _mm_unpacklo_ps(r[0], r[1]); // [a0 b0 a1 b1]
    let t1 = _mm_unpackhi_ps(r[0], r[1]); // [a2 b2 a3 b3]
    let t2 = _mm_unpacklo_ps(r[2], r[3]); // [c0 d0 c1 d1]
    let t3 = _mm_unpackhi_ps(r[2], r[3]); // [c2 d2 c3 d3]
    [
        _mm_movelh_ps(t0, t2),
        _mm_movehl_ps(t2, t0),
        _mm_movelh_ps(t1, t3),
        _mm_movehl_ps(t3, t1),
    ]
}
