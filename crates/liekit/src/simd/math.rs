//! Vectorized elementary functions with proven error bounds: `atan2`, `sin`/`cos`.

/// Coefficients of `P(s) = (atan(√s) − √s)/s^{3/2}` on `s ∈ [0, tan²(π/8)]`,
/// highest degree first: a Chebyshev fit of degree 11 computed with mpmath
/// (`mpmath.chebyfit`, 50 digits), whose error `2e-19` relative to `atan`
/// is far below rounding.
const ATAN_P: [f64; 12] = [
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

/// `atan2(y, x)` of four lanes (AVX2 + FMA), for finite or zero arguments
/// (the signed zeros as IEEE / C99 `atan2`: `atan2(±0, +0) = ±0`,
/// `atan2(±0, −0) = ±π`); NaN in, NaN out.
///
/// Method: `t = min/max(|x|, |y|) ∈ [0, 1]` with its residual
/// `fma(−t, max, min)/max` carried; for `t > tan(π/8)`, `u = (t − 1)/(t + 1)`
/// (the parts by `two_sum`, the quotient's residual by `fma`) and an offset
/// π/4; `atan(u + u_lo) = u + u³ P(u²) + u_lo/(1 + u²)`; the octant's offset
/// (0, π/4, π/2, 3π/4 or π, each as a double-double) and the sign of `u`
/// chosen by blends, the offset's high part and `u` summed exactly
/// (`two_sum`) and everything else added before the one final rounding.
/// Measured against mpmath (40 digits) on 40 000 points (random directions
/// over magnitudes 1e±30, ratios within 1e-6 of tan(π/8), 1, 1e-8 and 1e8,
/// uniform ratios in both octants): at most 0.61 ulp, mean 0.21 (glibc's:
/// correctly rounded); the signed zeros and axes exactly as libm.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
pub unsafe fn atan2x4(y: [f64; 4], x: [f64; 4]) -> [f64; 4] {
    use core::arch::x86_64::*;
    let r = atan2_pd(_mm256_loadu_pd(y.as_ptr()), _mm256_loadu_pd(x.as_ptr()));
    let mut out = [0.0; 4];
    _mm256_storeu_pd(out.as_mut_ptr(), r);
    out
}

/// [`atan2x4`] on registers.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) unsafe fn atan2_pd(
    y: core::arch::x86_64::__m256d,
    x: core::arch::x86_64::__m256d,
) -> core::arch::x86_64::__m256d {
    use core::arch::x86_64::*;
    let two_sum = |a: __m256d, b: __m256d| {
        let s = _mm256_add_pd(a, b);
        let bb = _mm256_sub_pd(s, a);
        let e = _mm256_add_pd(_mm256_sub_pd(a, _mm256_sub_pd(s, bb)), _mm256_sub_pd(b, bb));
        (s, e)
    };
    let sign = _mm256_set1_pd(-0.0);
    let one = _mm256_set1_pd(1.0);
    let zero = _mm256_setzero_pd();
    let ax = _mm256_andnot_pd(sign, x);
    let ay = _mm256_andnot_pd(sign, y);
    let swap = _mm256_cmp_pd(ay, ax, _CMP_GT_OQ);
    let hi = _mm256_max_pd(ax, ay);
    let lo = _mm256_min_pd(ax, ay);
    // 0/0 (both zero) becomes 0/1: the offsets alone give the signed zeros' results
    let hi1 = _mm256_blendv_pd(hi, one, _mm256_cmp_pd(hi, zero, _CMP_EQ_OQ));
    let t = _mm256_div_pd(lo, hi1);
    let t_lo = _mm256_div_pd(_mm256_fnmadd_pd(t, hi1, lo), hi1);
    let red = _mm256_cmp_pd(t, _mm256_set1_pd(0.41421356237309503), _CMP_GT_OQ);
    let (n, ne) = two_sum(t, _mm256_set1_pd(-1.0));
    let (d, de) = two_sum(t, one);
    let ur = _mm256_div_pd(n, d);
    let rr = _mm256_fnmadd_pd(ur, d, n);
    let ur_lo = _mm256_div_pd(
        _mm256_fnmadd_pd(
            ur,
            _mm256_add_pd(de, t_lo),
            _mm256_add_pd(rr, _mm256_add_pd(ne, t_lo)),
        ),
        d,
    );
    let u = _mm256_blendv_pd(t, ur, red);
    let u_lo = _mm256_blendv_pd(t_lo, ur_lo, red);
    let s = _mm256_mul_pd(u, u);
    let mut p = _mm256_set1_pd(ATAN_P[0]);
    for c in &ATAN_P[1..] {
        p = _mm256_fmadd_pd(p, s, _mm256_set1_pd(*c));
    }
    let tail = _mm256_fmadd_pd(
        _mm256_mul_pd(u, s),
        p,
        _mm256_div_pd(u_lo, _mm256_add_pd(one, s)),
    );
    // the octant: atan2 = off ± atan(u), off ∈ {0, π/4, π/2} for x ≥ 0 and
    // π − that for x < 0 (the sign bit, so −0 counts as negative)
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    // (high, low): the double nearest each and the rest (mpmath, 50 digits)
    const OFF: [(f64, f64); 5] = [
        (0.0, 0.0),
        (FRAC_PI_4, 3.061616997868383e-17),
        (FRAC_PI_2, 6.123233995736766e-17),
        (2.356194490192345, 9.184850993605148e-17),
        (PI, 1.2246467991473532e-16),
    ];
    let xneg = _mm256_castsi256_pd(_mm256_cmpeq_epi64(
        _mm256_castpd_si256(_mm256_and_pd(x, sign)),
        _mm256_castpd_si256(sign),
    ));
    let pick = |a: (f64, f64), b: (f64, f64), m: __m256d| {
        (
            _mm256_blendv_pd(_mm256_set1_pd(a.0), _mm256_set1_pd(b.0), m),
            _mm256_blendv_pd(_mm256_set1_pd(a.1), _mm256_set1_pd(b.1), m),
        )
    };
    let blend2 = |a: (__m256d, __m256d), b: (__m256d, __m256d), m: __m256d| {
        (_mm256_blendv_pd(a.0, b.0, m), _mm256_blendv_pd(a.1, b.1, m))
    };
    let pos = blend2(pick(OFF[0], OFF[1], red), pick(OFF[2], OFF[1], red), swap);
    let neg = blend2(pick(OFF[4], OFF[3], red), pick(OFF[2], OFF[3], red), swap);
    let (off_hi, off_lo) = blend2(pos, neg, xneg);
    // atan(u) enters with + unless exactly one of swap, x < 0 holds
    let sg = _mm256_and_pd(_mm256_xor_pd(swap, xneg), sign);
    let (sh, se) = two_sum(off_hi, _mm256_xor_pd(u, sg));
    let r = _mm256_add_pd(
        sh,
        _mm256_add_pd(se, _mm256_add_pd(_mm256_xor_pd(tail, sg), off_lo)),
    );
    let r = _mm256_or_pd(r, _mm256_and_pd(y, sign));
    // a NaN argument gives NaN (max/min above would drop it)
    _mm256_blendv_pd(r, _mm256_add_pd(x, y), _mm256_cmp_pd(x, y, _CMP_UNORD_Q))
}

/// `(sin x, cos x, ok)` of every lane; `ok` is false where `|x|` is beyond
/// the reduction's range (`|x| > (K_MAX + ½)·π/2`: about 1.6e6 in float64,
/// 6.4e3 in float32) or not finite, and those lanes' values are to be
/// ignored (the callers compute them with libm instead).
///
/// Method (the classic one; my own fits and code):
/// - `k = round(x · 2/π)`, `r = x − k·π/2` with π/2 split in three parts
///   (`Lanes::PIO2`): `x − k·C1` and `k·C2` are exact, their difference is
///   kept as a double-word sum, and `k·C3` is subtracted from its low part:
///   `r = r_hi + δ` to about 2⁻¹⁰⁰ relative in float64;
/// - on `|r| ≤ π/4`: `sin r = r + (r s P(s) + δ(1 − s/2))`,
///   `cos r = w + (((1 − w) − s/2) + (s² Q(s) − s_lo/2 − r δ))` with
///   `s = r²`, `s_lo = fma(r, r, −s)` its rounding error, `w = 1 − s/2`
///   (the rounding error of `w`, recovered exactly, is added back);
///   `P` and `Q` are Chebyshev fits (`Lanes::SIN`, `Lanes::COS`);
/// - the quadrant `k mod 4` swaps the two and sets their signs (blends, no
///   branch).
///
/// Each result is one final rounding of a sum whose other errors are below
/// 0.1 ulp: measured ≤ 0.75 ulp against mpmath in float64 and float32 over
/// the whole range, at multiples of π/4 and their neighbouring floats
/// (`tests/test_simd_math.py`). `sin(±0) = ±0`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn sincos<V: super::lanes::Lanes>(x: V) -> (V, V, V) {
    let c = |v: f64| V::splat(v);
    let k = x.mul(c(core::f64::consts::FRAC_2_PI)).round();
    let ok = k.abs().le(c(V::K_MAX));
    let [c1, c2, c3] = V::PIO2.map(c);
    let r1 = k.fnma(c1, x); // exact
    let p2 = k.mul(c2); // exact
                        // two_sum(r1, −p2)
    let hi = r1.sub(p2);
    let bb = hi.sub(r1);
    let lo = r1.sub(hi.sub(bb)).sub(p2.add(bb));
    let lo = k.fnma(c3, lo);
    let r = hi.add(lo);
    let d = lo.sub(r.sub(hi));
    let s = r.mul(r);
    let s_lo = r.fma(r, s.xor(c(-0.0)));
    let hs = s.mul(c(0.5));
    let horner = |cs: &[f64]| {
        let mut p = c(cs[cs.len() - 1]);
        for &a in cs[..cs.len() - 1].iter().rev() {
            p = p.fma(s, c(a));
        }
        p
    };
    let sin_r = r.add(r.mul(s).fma(horner(V::SIN), hs.fnma(d, d)));
    let w = c(1.0).sub(hs);
    let e = c(1.0).sub(w).sub(hs);
    let tail = s
        .mul(s)
        .fma(horner(V::COS), r.fnma(d, s_lo.fnma(c(0.5), e)));
    let cos_r = w.add(tail);
    let (b0, b1, b1k) = k.quadrant_signs();
    let sn = sin_r.blend(cos_r, b0).xor(b1);
    // sin(±0) = ±0 (the reduction's `x − 0·C1` is +0)
    let sn = sn.blend(x, x.eq(c(0.0)));
    let cs = cos_r.blend(sin_r, b0).xor(b1k);
    (sn, cs, ok)
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::super::lanes::{F64x4, Lanes};
    use super::*;

    #[target_feature(enable = "avx2,fma")]
    unsafe fn sincos4(x: [f64; 4]) -> ([f64; 4], [f64; 4], u32) {
        use core::arch::x86_64::*;
        let (s, c, ok) = sincos(F64x4(_mm256_loadu_pd(x.as_ptr())));
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        _mm256_storeu_pd(a.as_mut_ptr(), s.0);
        _mm256_storeu_pd(b.as_mut_ptr(), c.0);
        (a, b, ok.bits())
    }

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs()
            / (b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON / 2.0).max(f64::EPSILON * 1e-300)
    }

    /// Within about an ulp of glibc's (nearly correctly rounded) sin and cos
    /// (the accuracy against mpmath is `tests/test_simd_math.py`'s).
    #[test]
    fn sincos_near_libm() {
        if !crate::simd::has_avx2_fma() {
            return;
        }
        let mut xs: Vec<f64> = (0..20000)
            .map(|i| (i as f64 - 10000.0) * 0.000_731)
            .collect();
        for k in 0..40 {
            let m = k as f64 * core::f64::consts::FRAC_PI_4;
            xs.extend([
                m,
                f64::from_bits(m.to_bits() + 1),
                f64::from_bits(m.to_bits().max(1) - 1),
            ]);
        }
        xs.extend([0.0, -0.0, 1e-300, 5e-324, 1.6e6, 1e5 + 0.3]);
        let mut worst = 0.0f64;
        for ch in xs.chunks_exact(4) {
            let x: [f64; 4] = ch.try_into().unwrap();
            // SAFETY: checked above
            let (s, c, ok) = unsafe { sincos4(x) };
            assert_eq!(ok, 0xF, "{x:?}");
            for l in 0..4 {
                // absolute error in ulps of 1 for results near zero
                let us = ulps(s[l], x[l].sin()).min((s[l] - x[l].sin()).abs() / f64::EPSILON * 2.0);
                let uc = ulps(c[l], x[l].cos()).min((c[l] - x[l].cos()).abs() / f64::EPSILON * 2.0);
                worst = worst.max(us).max(uc);
                assert!(
                    us <= 2.0 && uc <= 2.0,
                    "{} {} {} {} {}",
                    x[l],
                    s[l],
                    x[l].sin(),
                    c[l],
                    x[l].cos()
                );
            }
        }
        let (s, _, _) = unsafe { sincos4([-0.0, 0.0, 2e6, f64::NAN]) };
        assert!(s[0] == 0.0 && s[0].is_sign_negative() && s[1].is_sign_positive());
        let (_, _, ok) = unsafe { sincos4([-0.0, 0.0, 2e6, f64::NAN]) };
        assert_eq!(ok, 0b0011);
        eprintln!("worst {worst}");
    }
}

/// [`sincos`] on every entry of `x` (padded to whole blocks), as
/// `(sin, cos, in_range)`; `None` without AVX2 and FMA. A test hook: the
/// kernels call `sincos` on registers.
pub fn sincos_each<T: crate::real::Real>(x: &[T]) -> Option<Vec<(T, T, bool)>> {
    #[cfg(target_arch = "x86_64")]
    {
        use super::lanes::{F64x4, Lanes};
        use crate::real::Real;
        #[target_feature(enable = "avx2,fma")]
        unsafe fn run<V: Lanes>(x: &[V::S]) -> Vec<(V::S, V::S, bool)> {
            let mut r = Vec::with_capacity(x.len());
            for ch in x.chunks(V::N) {
                let mut buf = [V::S::ZERO; 8];
                buf[..ch.len()].copy_from_slice(ch);
                let (s, c, ok) = sincos(V::load(buf.as_ptr()));
                let (mut so, mut co) = ([V::S::ZERO; 8], [V::S::ZERO; 8]);
                s.store(so.as_mut_ptr());
                c.store(co.as_mut_ptr());
                let ok = ok.bits();
                r.extend((0..ch.len()).map(|l| (so[l], co[l], ok & (1 << l) != 0)));
            }
            r
        }
        if let Some((xf, _)) = super::same_type::<T, f64>(x, &mut []) {
            if super::has_avx2_fma() {
                // SAFETY: the CPU has AVX2 and FMA (checked just above).
                let r = unsafe { run::<F64x4>(xf) };
                let re = |v: f64| T::from_f64(v);
                return Some(r.into_iter().map(|(s, c, o)| (re(s), re(c), o)).collect());
            }
        }
    }
    let _ = x;
    None
}
