//! Vectorized elementary functions with proven error bounds: `atan2`, `sin`/`cos`.

/// `atan2(y, x)` of four lanes (AVX2 + FMA), for finite or zero arguments
/// (the signed zeros as IEEE / C99 `atan2`: `atan2(±0, +0) = ±0`,
/// `atan2(±0, −0) = ±π`); NaN in, NaN out: [`atan2`] on arrays.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
pub unsafe fn atan2x4(y: [f64; 4], x: [f64; 4]) -> [f64; 4] {
    use super::lanes::{F64x4, Lanes};
    let r = atan2(F64x4::load(y.as_ptr()), F64x4::load(x.as_ptr()));
    let mut out = [0.0; 4];
    r.store(out.as_mut_ptr());
    out
}

/// `atan2(y, x)` of every lane, for finite or zero arguments (the signed
/// zeros as IEEE / C99 `atan2`); NaN in, NaN out.
///
/// Method: `t = min/max(|x|, |y|) ∈ [0, 1]` with its residual
/// `fma(−t, max, min)/max` carried; for `t > tan(π/8)`, `u = (t − 1)/(t + 1)`
/// (the parts by `two_sum`, the quotient's residual by `fma`) and an offset
/// π/4; `atan(u + u_lo) = u + u³ P(u²) + u_lo/(1 + u²)` (`P`:
/// `Lanes::ATAN`); the octant's offset (0, π/4, π/2, 3π/4 or π, each as a
/// sum of two floats, `Lanes::OCTANTS`) and the sign of `u` chosen by
/// blends, the offset's high part and `u` summed exactly (`two_sum`) and
/// everything else added before the one final rounding. Measured against
/// mpmath (40 digits) on 40 000 points (random directions over magnitudes
/// 1e±30, ratios within 1e-6 of tan(π/8), 1, 1e-8 and 1e8, uniform ratios
/// in both octants): float64 at most 0.61 ulp, mean 0.21 (glibc's:
/// correctly rounded); the signed zeros and axes exactly as libm
/// (`tests/test_simd_atan2.py`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn atan2<V: super::lanes::Lanes>(y: V, x: V) -> V {
    let c = |v: f64| V::splat(v);
    let two_sum = |a: V, b: V| {
        let s = a.add(b);
        let bb = s.sub(a);
        let e = a.sub(s.sub(bb)).add(b.sub(bb));
        (s, e)
    };
    let sign = c(-0.0);
    let one = c(1.0);
    let zero = c(0.0);
    let ax = x.abs();
    let ay = y.abs();
    let swap = ax.lt(ay);
    let hi = ax.max(ay);
    let lo = ax.min(ay);
    // 0/0 (both zero) becomes 0/1: the offsets alone give the signed zeros' results
    let hi1 = hi.blend(one, hi.eq(zero));
    let t = lo.div(hi1);
    let t_lo = t.fnma(hi1, lo).div(hi1);
    let red = c(V::TAN_PI_8).lt(t);
    let (n, ne) = two_sum(t, c(-1.0));
    let (d, de) = two_sum(t, one);
    let ur = n.div(d);
    let rr = ur.fnma(d, n);
    let ur_lo = ur.fnma(de.add(t_lo), rr.add(ne.add(t_lo))).div(d);
    let u = t.blend(ur, red);
    let u_lo = t_lo.blend(ur_lo, red);
    let s = u.mul(u);
    let mut p = c(V::ATAN[0]);
    for &a in &V::ATAN[1..] {
        p = p.fma(s, c(a));
    }
    let tail = u.mul(s).fma(p, u_lo.div(one.add(s)));
    // the octant: atan2 = off ± atan(u), off ∈ {0, π/4, π/2} for x ≥ 0 and
    // π − that for x < 0 (the sign bit, so −0 counts as negative: `x` itself
    // is the blend mask)
    let o = V::OCTANTS;
    let pick =
        |a: (f64, f64), b: (f64, f64), m: V| (c(a.0).blend(c(b.0), m), c(a.1).blend(c(b.1), m));
    let blend2 = |a: (V, V), b: (V, V), m: V| (a.0.blend(b.0, m), a.1.blend(b.1, m));
    let pos = blend2(pick(o[0], o[1], red), pick(o[2], o[1], red), swap);
    let neg = blend2(pick(o[4], o[3], red), pick(o[2], o[3], red), swap);
    let (off_hi, off_lo) = blend2(pos, neg, x);
    // atan(u) enters with + unless exactly one of swap, x < 0 holds
    let sg = swap.xor(x).and(sign);
    let (sh, se) = two_sum(off_hi, u.xor(sg));
    let r = sh.add(se.add(tail.xor(sg).add(off_lo)));
    let r = r.or(y.and(sign));
    // a NaN argument gives NaN (max/min above would drop it)
    r.blend(x.add(y), x.unord(y))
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

/// `atan2(y, x)` of four float64 lanes to float32 grade: relative error
/// below 3e-13 (about 2.5e-6 of a float32 ulp), for kernels whose results are
/// rounded to float32 (float32 `as_euler`); finite or zero arguments, the
/// signed zeros as IEEE / C99 `atan2`, NaN in, NaN out.
///
/// Method: [`atan2`]'s reduction without its residuals — `t = min/max(|x|,
/// |y|)`, for `t > tan(π/8)` `u = (t − 1)/(t + 1)` and an offset π/4,
/// `atan u = u + u s P(s)` (`s = u²`, `P` a degree-7 Chebyshev fit of
/// `(atan u/u − 1)/u²` on `s ∈ [0, tan²(π/8)]`, mpmath 50 digits: 6.7e-13,
/// i.e. 1.2e-13 of `atan u`), the octant's offset (0, π/4, π/2, 3π/4, π)
/// as one float64 each and the signs by blends. The results with offset 0
/// keep a relative error (the small angles); the others are at least
/// ~0.39 in magnitude, where the offsets' rounding (≤ 1.2e-16) is relative
/// too. Measured against mpmath in `tests/test_simd_atan2.py` (through
/// `_core.simd_atan2(y, x, coarse=True)`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn atan2_coarse(y: super::lanes::F64x4, x: super::lanes::F64x4) -> super::lanes::F64x4 {
    use super::lanes::{F64x4, Lanes};
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    const P: [f64; 8] = [
        -0.33333333333266196,
        0.19999999949854794,
        -0.142857081103604,
        0.11110819716745676,
        -0.09084101895346429,
        0.07604800046078292,
        -0.06027307460946675,
        0.03295679541870136,
    ];
    let c = F64x4::splat;
    let (one, sign) = (c(1.0), c(-0.0));
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ax.lt(ay);
    let (hi, lo) = (ax.max(ay), ax.min(ay));
    let hi1 = hi.blend(one, hi.eq(c(0.0)));
    let t = lo.div(hi1);
    let red = c(F64x4::TAN_PI_8).lt(t);
    let u = t.blend(t.sub(one).div(t.add(one)), red);
    let s = u.mul(u);
    let mut p = c(P[7]);
    for &a in P[..7].iter().rev() {
        p = p.fma(s, c(a));
    }
    let at = u.mul(s).fma(p, u);
    let pos = c(0.0)
        .blend(c(FRAC_PI_4), red)
        .blend(c(FRAC_PI_2).blend(c(FRAC_PI_4), red), swap);
    let neg = c(PI)
        .blend(c(3.0 * FRAC_PI_4), red)
        .blend(c(FRAC_PI_2).blend(c(3.0 * FRAC_PI_4), red), swap);
    let off = pos.blend(neg, x);
    let sg = swap.xor(x).and(sign);
    let r = off.add(at.xor(sg)).or(y.and(sign));
    r.blend(x.add(y), x.unord(y))
}

/// `(sin x, cos x, ok)` of four float64 lanes to float32 grade: absolute
/// error below 3e-14 (about 2.5e-7 of a float32 ulp of 1), for kernels whose
/// results are rounded to float32 (float32 `from_euler`). `ok` is false
/// where `|x| > 4095.5·π/2` (about 6.4e3, the float32 [`sincos`]'s range) or
/// `x` is not finite; those lanes' values are to be ignored.
///
/// Method: `k = round(x · 2/π)`, `r = x − k·C1 − k·C2` by two fused
/// multiply-adds (`C1 + C2` = π/2 to 1.5e-33; the first is exact, and the
/// reduction's error is below `|k|`·1.5e-33 plus one rounding of `r`); on
/// `|r| ≤ π/4`, `sin r = r + r s P(s)`, `cos r = (1 − s/2) + s² Q(s)`
/// (`s = r²`), with `P`, `Q` degree-4 Chebyshev fits of `(sin r − r)/r³` and
/// `(cos r − 1 + r²/2)/r⁴` on `s ∈ [0, (π/4)²]` (mpmath, 50 digits: fit
/// errors 2.8e-14 and 2.0e-15, at most 1.4e-14 and 8e-16 once multiplied by
/// `r³` and `r⁴`; degree 3 would leave 1.4e-11); the quadrant's swap and
/// signs by blends, as [`sincos`]. Measured against mpmath in
/// `tests/test_simd_math.py` (through `_core.simd_sincos(x, coarse=True)`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn sincos_coarse(
    x: super::lanes::F64x4,
) -> (
    super::lanes::F64x4,
    super::lanes::F64x4,
    super::lanes::F64x4,
) {
    use super::lanes::{F64x4, Lanes};
    const P: [f64; 5] = [
        -0.16666666666663885,
        0.008333333331079223,
        -0.00019841266916985966,
        2.755599092956532e-06,
        -2.4805636241834762e-08,
    ];
    const Q: [f64; 5] = [
        0.04166666666666468,
        -0.0013888888887277342,
        2.4801585210990515e-05,
        -2.7556369695573007e-07,
        2.0700600483433117e-09,
    ];
    let c = F64x4::splat;
    let k = x.mul(c(core::f64::consts::FRAC_2_PI)).round();
    let ok = k.abs().le(c(4095.0));
    let r = k.fnma(c(core::f64::consts::FRAC_PI_2), x);
    let r = k.fnma(c(6.123233995736766e-17), r);
    let s = r.mul(r);
    let p = c(P[4])
        .fma(s, c(P[3]))
        .fma(s, c(P[2]))
        .fma(s, c(P[1]))
        .fma(s, c(P[0]));
    let q = c(Q[4])
        .fma(s, c(Q[3]))
        .fma(s, c(Q[2]))
        .fma(s, c(Q[1]))
        .fma(s, c(Q[0]));
    let sin_r = r.mul(s).fma(p, r);
    let cos_r = s.mul(s).fma(q, s.fnma(c(0.5), c(1.0)));
    let (b0, b1, b1k) = k.quadrant_signs();
    let sn = sin_r.blend(cos_r, b0).xor(b1);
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

/// [`sincos`] (with `coarse`, [`sincos_coarse`]: float64 only) on every
/// entry of `x` (padded to whole blocks), as `(sin, cos, in_range)`; `None`
/// without AVX2 and FMA, or for float32 `coarse`. A test hook: the kernels
/// call `sincos` on registers.
pub fn sincos_each<T: crate::real::Real>(x: &[T], coarse: bool) -> Option<Vec<(T, T, bool)>> {
    #[cfg(target_arch = "x86_64")]
    {
        use super::lanes::{F32x8, F64x4, Lanes};
        use crate::real::Real;
        #[target_feature(enable = "avx2,fma")]
        unsafe fn run<V: Lanes>(x: &[V::S], f: impl Fn(V) -> (V, V, V)) -> Vec<(V::S, V::S, bool)> {
            let mut r = Vec::with_capacity(x.len());
            for ch in x.chunks(V::N) {
                let mut buf = [V::S::ZERO; 8];
                buf[..ch.len()].copy_from_slice(ch);
                let (s, c, ok) = f(V::load(buf.as_ptr()));
                let (mut so, mut co) = ([V::S::ZERO; 8], [V::S::ZERO; 8]);
                s.store(so.as_mut_ptr());
                c.store(co.as_mut_ptr());
                let ok = ok.bits();
                r.extend((0..ch.len()).map(|l| (so[l], co[l], ok & (1 << l) != 0)));
            }
            r
        }
        fn back<T: Real, U: Real>(r: Vec<(U, U, bool)>) -> Vec<(T, T, bool)> {
            let re = |v: U| T::from_f64(v.to_f64());
            r.into_iter().map(|(s, c, o)| (re(s), re(c), o)).collect()
        }
        if super::has_avx2_fma() {
            if let Some((xf, _)) = super::same_type::<T, f64>(x, &mut []) {
                // SAFETY: the CPU has AVX2 and FMA (checked just above).
                return Some(back(unsafe {
                    if coarse {
                        run::<F64x4>(xf, sincos_coarse)
                    } else {
                        run::<F64x4>(xf, sincos)
                    }
                }));
            }
            if let Some((xf, _)) = super::same_type::<T, f32>(x, &mut []) {
                // SAFETY: likewise.
                return (!coarse).then(|| back(unsafe { run::<F32x8>(xf, sincos) }));
            }
        }
    }
    let _ = (x, coarse);
    None
}

/// [`atan2`] (with `coarse`, [`atan2_coarse`]: float64 only) of every pair
/// `(y[i], x[i])` (padded to whole blocks); `None` without AVX2 and FMA, or
/// for float32 `coarse`. A test hook, like [`sincos_each`].
pub fn atan2_each<T: crate::real::Real>(y: &[T], x: &[T], coarse: bool) -> Option<Vec<T>> {
    assert_eq!(y.len(), x.len());
    #[cfg(target_arch = "x86_64")]
    {
        use super::lanes::{F32x8, F64x4, Lanes};
        use crate::real::Real;
        #[target_feature(enable = "avx2,fma")]
        unsafe fn run<V: Lanes>(y: &[V::S], x: &[V::S], f: impl Fn(V, V) -> V) -> Vec<V::S> {
            let mut r = Vec::with_capacity(x.len());
            for (yc, xc) in y.chunks(V::N).zip(x.chunks(V::N)) {
                let (mut yb, mut xb, mut o) = ([V::S::ONE; 8], [V::S::ONE; 8], [V::S::ZERO; 8]);
                yb[..yc.len()].copy_from_slice(yc);
                xb[..xc.len()].copy_from_slice(xc);
                f(V::load(yb.as_ptr()), V::load(xb.as_ptr())).store(o.as_mut_ptr());
                r.extend_from_slice(&o[..yc.len()]);
            }
            r
        }
        let back = |r: Vec<f64>| r.into_iter().map(T::from_f64).collect();
        if super::has_avx2_fma() {
            if let (Some((yf, _)), Some((xf, _))) = (
                super::same_type::<T, f64>(y, &mut []),
                super::same_type::<T, f64>(x, &mut []),
            ) {
                // SAFETY: the CPU has AVX2 and FMA (checked just above).
                return Some(back(unsafe {
                    if coarse {
                        run::<F64x4>(yf, xf, atan2_coarse)
                    } else {
                        run::<F64x4>(yf, xf, atan2)
                    }
                }));
            }
            if let (Some((yf, _)), Some((xf, _))) = (
                super::same_type::<T, f32>(y, &mut []),
                super::same_type::<T, f32>(x, &mut []),
            ) {
                if coarse {
                    return None;
                }
                // SAFETY: likewise.
                let r = unsafe { run::<F32x8>(yf, xf, atan2) };
                return Some(back(r.into_iter().map(f64::from).collect()));
            }
        }
    }
    let _ = (y, x, coarse);
    None
}
