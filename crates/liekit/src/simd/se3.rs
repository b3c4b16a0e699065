//! SE(3)'s `Exp` and `Log` over many elements, a SIMD block at a time.
//!
//! The formulas of [`crate::se3`] (`Se::<So3>::exp` and `log`): the rotation
//! by [`super::so3`]'s lanes, `V(φ) ρ` and `V(φ)⁻¹ t` with every branch of
//! their coefficients computed and blended per lane, in the element-wise
//! operation order (plain IEEE `+`, `×`, `/`, no fused multiply-add), so the
//! results differ from the element-wise function only through this crate's
//! `sin`/`cos`/`atan2` ([`super::math`]). A lane the common path cannot take
//! exactly (a non-finite input, a norm that needs rescaling, an angle
//! beyond [`series::large_angle`] or the reduction's range, a translation
//! beyond `SQRT_MAX`) is computed by the element-wise function, so every
//! element gets the same bits wherever it sits in a batch.

use crate::lie::LieGroup;
use crate::real::Real;
#[cfg(target_arch = "x86_64")]
use crate::series;

#[cfg(target_arch = "x86_64")]
use super::lanes::Lanes;

/// `Exp` of `n` tangents `[ρ, φ]` (`6n` values) into `n` SE(3) parameters
/// `[q, t]` (`7n`): `Se::<So3>::exp` of each, vectorized where the CPU has
/// AVX2 and FMA (four float64 or eight float32 lanes), else the loop.
/// Returns whether every entry of `tau` was finite.
pub fn exp_many<T: Real>(tau: &[T], out: &mut [T]) -> bool {
    assert_eq!(tau.len() / 6, out.len() / 7);
    super::on_lanes!(T, exp_avx2(tau; out));
    crate::lie::exp_many_each::<crate::se3::Se3<T>>(tau, out)
}

/// `Log` of `n` SE(3) parameters (`7n` values) into `n` tangents `[ρ, φ]`
/// (`6n`): `Se::<So3>::log` of each, vectorized like [`exp_many`].
pub fn log_many<T: Real>(x: &[T], out: &mut [T]) {
    assert_eq!(x.len() / 7, out.len() / 6);
    super::on_lanes!(T, log_avx2(x; out));
    crate::lie::log_many_each::<crate::se3::Se3<T>>(x, out)
}

/// `Se::<So3>::act` of `n` elements (`7n` values) each on its point (`3n`)
/// into `out` (`3n`), with its bits: [`super::so3::act_many`]'s rotation
/// lanes, then `+ t`. A lane whose result is not finite is computed by the
/// element-wise function (its rescaled rotation).
pub fn act_many<T: Real>(x: &[T], p: &[T], out: &mut [T]) {
    assert_eq!(x.len() / 7, p.len() / 3);
    assert_eq!(p.len(), out.len());
    super::on_lanes!(T, act_avx2(x, p; out));
    act_each(x, p, out);
}

/// The element-wise loop (`Se::<So3>::act` of each).
fn act_each<T: Real>(x: &[T], p: &[T], out: &mut [T]) {
    crate::lie::act_many_each::<crate::se3::Se3<T>>(x, p, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn act_avx2<V: Lanes>(x: &[V::S], p: &[V::S], out: &mut [V::S]) {
    super::so3::act_pairs::<V, 7>(x, p, out, act_each);
}

/// The element-wise `Exp` (`Se::<So3>::exp`) of one tangent.
#[cfg(target_arch = "x86_64")]
fn exp_one<T: Real>(tau: &[T; 6]) -> [T; 7] {
    crate::se3::Se3::<T>::exp(tau).params()
}

/// The element-wise `Log` (`Se::<So3>::log`) of one element's parameters.
#[cfg(target_arch = "x86_64")]
fn log_one<T: Real>(x: &[T; 7]) -> [T; 6] {
    crate::se3::Se3::<T>::from_params_unchecked(x).log()
}

/// `K` interleaved values of each of the `N` elements at `p` as `K` lanes.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) unsafe fn load_k<V: Lanes, const K: usize>(p: *const V::S) -> [V; K] {
    let mut v = [V::splat(0.0); K];
    for (k, x) in v.iter_mut().enumerate() {
        *x = V::load_strided(p.add(k), K);
    }
    v
}

/// The inverse of [`load_k`].
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) unsafe fn store_k<V: Lanes, const K: usize>(v: &[V; K], p: *mut V::S) {
    let mut tmp = [[V::S::ZERO; 8]; K];
    for k in 0..K {
        v[k].store(tmp[k].as_mut_ptr());
    }
    for l in 0..V::N {
        for (k, t) in tmp.iter().enumerate() {
            *p.add(K * l + k) = t[l];
        }
    }
}

/// `Σ c_k x^k` by Horner's rule, as `series::horner` (no fused operations).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn horner<V: Lanes>(coeffs: &[f64], x: V) -> V {
    let mut acc = V::splat(0.0);
    for &c in coeffs.iter().rev() {
        acc = acc.mul(x).add(V::splat(c));
    }
    acc
}

/// `a × b`, as [`crate::mat::cross`].
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn cross<V: Lanes>(a: &[V; 3], b: &[V; 3]) -> [V; 3] {
    [
        a[1].mul(b[2]).sub(a[2].mul(b[1])),
        a[2].mul(b[0]).sub(a[0].mul(b[2])),
        a[0].mul(b[1]).sub(a[1].mul(b[0])),
    ]
}

/// `p + b φ×p + c φ×(φ×p)` entry by entry, left to right (`v_times_with`
/// and, with `b = −½`, `v_inv_times_with` in `crate::se3`: `p − ½u` is
/// `p + (−½)u` exactly).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn v_apply<V: Lanes>(phi: &[V; 3], p: &[V; 3], b: V, c: V, minus_half: bool) -> [V; 3] {
    let u = cross(phi, p);
    let w = cross(phi, &u);
    let mut y = [V::splat(0.0); 3];
    for i in 0..3 {
        let bu = if minus_half {
            p[i].sub(V::splat(0.5).mul(u[i]))
        } else {
            p[i].add(b.mul(u[i]))
        };
        y[i] = bu.add(c.mul(w[i]));
    }
    y
}

/// Lanes whose entries are all finite (`v − v = 0`) and at most `SQRT_MAX`
/// in magnitude (no rescaling in `se3::descale`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn finite_unscaled<V: Lanes>(v: &[V], big: bool) -> V {
    let zero = V::splat(0.0);
    let lim = V::splat(V::S::SQRT_MAX.to_f64());
    let mut ok = v[0].sub(v[0]).eq(zero);
    for x in v {
        ok = ok.and(x.sub(*x).eq(zero));
        if big {
            ok = ok.and(x.abs().le(lim));
        }
    }
    ok
}

/// `so3::v_coeffs(θ)` lane by lane, given `sin(θ/2)`: `B =
/// series::one_minus_cos_over_sq(θ) = ½ sinc²(θ/2)` and `C =
/// series::x_minus_sin_over_cube(θ)` (its Taylor series below
/// `SERIES_MAX`, `(θ − sin θ)/θ³` above: a second `sincos`, only for blocks
/// with such a lane), and the lanes they hold exactly (θ ≤ `large_angle`,
/// `sin θ` in range).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn v_coeffs_lanes<V: Lanes>(theta: V, sin_half: V) -> (V, V, V) {
    let c = |v: f64| V::splat(v);
    let eps4 = c(V::S::EPS_POW_QUARTER.to_f64());
    let half = c(0.5);
    let h = theta.mul(half);
    let h2 = h.mul(h);
    let sinc_ser = c(1.0)
        .sub(h2.mul(c(1.0 / 6.0)))
        .add(h2.mul(h2).mul(c(1.0 / 120.0)));
    let sinc = sin_half.div(h).blend(sinc_ser, h.lt(eps4));
    let b = half.mul(sinc).mul(sinc);
    let t2 = theta.mul(theta);
    let short = theta.lt(c(series::SERIES_MAX));
    let mut cc = horner(&series::X_MINUS_SIN, t2);
    let mut good = theta.le(c(series::large_angle::<V::S>().to_f64()));
    if !short.all() {
        let (sn, _, ok) = super::math::sincos(theta);
        let closed = theta.sub(sn).div(t2.mul(theta));
        cc = closed.blend(cc, short);
        good = good.and(ok.or(short));
    }
    (b, cc, good)
}

/// [`exp_many`] in blocks; lanes outside the block's range element-wise.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn exp_avx2<V: Lanes>(tau: &[V::S], out: &mut [V::S]) -> bool {
    let mut finite = true;
    super::blocks(V::N, tau, 6, out, 7, V::S::ZERO, |pi, po| {
        let x: [V; 6] = load_k(pi);
        let rho = [x[0], x[1], x[2]];
        let phi = [x[3], x[4], x[5]];
        let e = super::so3::exp_lanes(phi);
        let (b, cc, ok) = v_coeffs_lanes(e.theta, e.sin_half);
        let good = e.good.and(ok).and(finite_unscaled(&rho, true));
        let t = v_apply(&phi, &rho, b, cc, false);
        let q = e.q;
        store_k(&[q[0], q[1], q[2], q[3], t[0], t[1], t[2]], po);
        super::redo_lanes(good, pi, po, |x: &[V::S; 6]| {
            finite &= x.iter().all(|v| v.is_finite());
            exp_one(x)
        });
    });
    finite
}

/// [`log_many`] in blocks; lanes outside the block's range element-wise.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn log_avx2<V: Lanes>(x: &[V::S], out: &mut [V::S]) {
    let c = |v: f64| V::splat(v);
    let eps4 = c(V::S::EPS_POW_QUARTER.to_f64());
    let half = c(0.5);
    super::blocks(V::N, x, 7, out, 6, V::S::ONE, |pi, po| {
        let v: [V; 7] = load_k(pi);
        let q = [v[0], v[1], v[2], v[3]];
        let t = [v[4], v[5], v[6]];
        let (phi, fast_v, n) = super::so3::log_lanes(q);
        // `so3::log_with_inv_coeff`: θ = ‖φ‖ and D
        let (s2, fast_phi) = super::so3::sum_sq(phi);
        let theta = s2.sqrt();
        let t2 = theta.mul(theta);
        let d_ser = c(1.0 / 12.0)
            .add(t2.mul(c(1.0 / 720.0)))
            .add(t2.mul(t2).mul(c(1.0 / 30240.0)));
        let (r2, fast_q) = super::so3::sum_sq(q);
        let r = r2.sqrt();
        let s = n.div(r);
        let cq = q[3].abs().div(r);
        let sh = s.div(c(2.0).mul(c(1.0).add(cq)).sqrt());
        let hx = theta.mul(half);
        let num = c(2.0).mul(hx).mul(sh).mul(sh).sub(
            hx.mul(hx)
                .mul(hx)
                .mul(horner(&series::X_MINUS_SIN, hx.mul(hx))),
        );
        let d = num
            .div(s.mul(theta).mul(theta))
            .blend(d_ser, theta.lt(eps4));
        let rho = v_apply(&phi, &t, d, d, true);
        let mut good = fast_v.and(fast_phi).and(fast_q);
        good = good.and(finite_unscaled(&v, false));
        good = good.and(finite_unscaled(&t, true));
        good = good.and(hx.lt(c(series::SERIES_MAX)));
        store_k(&[rho[0], rho[1], rho[2], phi[0], phi[1], phi[2]], po);
        super::redo_lanes(good, pi, po, log_one);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(s: &mut u64) -> f64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// Tangents of every kind: random, tiny angles (the series), near π,
    /// beyond 2.5 (C's closed form), large (the fallback), NaN, huge ρ.
    fn tangents(n: usize, s: &mut u64) -> Vec<f64> {
        let mut v = Vec::with_capacity(6 * n);
        for k in 0..n {
            let rho = [3.0 * lcg(s), 3.0 * lcg(s), 3.0 * lcg(s)];
            let mut phi = [lcg(s), lcg(s), lcg(s)];
            let nrm = (phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]).sqrt();
            let scale = match k % 7 {
                0 => 1e-5 * (lcg(s) + 1.5),
                1 => (core::f64::consts::PI - 1e-7 * (lcg(s) + 1.0)) / nrm,
                2 => 2.6 / nrm,
                3 if k % 3 == 0 => 1e8,
                _ => 2.0,
            };
            for x in phi.iter_mut() {
                *x *= scale;
            }
            v.extend_from_slice(&rho);
            v.extend_from_slice(&phi);
        }
        if n > 9 {
            v[6 * 5 + 2] = f64::NAN;
            v[6 * 8 + 4] = f64::INFINITY;
            v[6 * 9] = 1e300;
        }
        v
    }

    fn close<T: Real>(a: T, b: T, what: &str) {
        let (a, b) = (a.to_f64(), b.to_f64());
        if a.is_nan() || b.is_nan() {
            assert!(a.is_nan() && b.is_nan(), "{what}: {a} {b}");
            return;
        }
        let tol = 4.0 * T::EPSILON.to_f64() * b.abs().max(1.0);
        assert!((a - b).abs() <= tol, "{what}: {a} {b}");
    }

    fn check<T: Real>() {
        let mut s = 5u64;
        for n in [0usize, 1, 3, 4, 5, 8, 9, 17, 203] {
            let tau: Vec<T> = tangents(n, &mut s)
                .iter()
                .map(|&x| T::from_f64(x))
                .collect();
            let mut fast = vec![T::ZERO; 7 * n];
            let mut want = vec![T::ZERO; 7 * n];
            let ok = exp_many(&tau, &mut fast);
            let ok_want = crate::lie::exp_many_each::<crate::se3::Se3<T>>(&tau, &mut want);
            assert_eq!(ok, ok_want, "{n}");
            assert_eq!(ok, n <= 9, "{n}");
            for (k, (a, b)) in fast.iter().zip(&want).enumerate() {
                close(*a, *b, &format!("exp {n} {k}"));
            }
            // log of the elements (valid ones) and of perturbed parameters
            let mut x = want.clone();
            if n > 9 {
                x[7 * 3 + 5] = T::from_f64(1e30);
            }
            let mut lf = vec![T::ZERO; 6 * n];
            let mut lw = vec![T::ZERO; 6 * n];
            log_many(&x, &mut lf);
            crate::lie::log_many_each::<crate::se3::Se3<T>>(&x, &mut lw);
            for (k, (a, b)) in lf.iter().zip(&lw).enumerate() {
                close(*a, *b, &format!("log {n} {k}"));
            }
            // the same element gives the same bits at every position
            for e in 0..n.min(9) {
                for pos in 0..n {
                    let mut t2 = tau.clone();
                    t2[6 * pos..6 * pos + 6].copy_from_slice(&tau[6 * e..6 * e + 6]);
                    let mut o = vec![T::ZERO; 7 * n];
                    exp_many(&t2, &mut o);
                    let mut x2 = x.clone();
                    x2[7 * pos..7 * pos + 7].copy_from_slice(&x[7 * e..7 * e + 7]);
                    let mut l2 = vec![T::ZERO; 6 * n];
                    log_many(&x2, &mut l2);
                    for i in 0..7 {
                        let (a, b) = (o[7 * pos + i].to_f64(), fast[7 * e + i].to_f64());
                        assert!(a.to_bits() == b.to_bits() || a.is_nan() && b.is_nan());
                    }
                    for i in 0..6 {
                        let (a, b) = (l2[6 * pos + i].to_f64(), lf[6 * e + i].to_f64());
                        assert!(a.to_bits() == b.to_bits() || a.is_nan() && b.is_nan());
                    }
                }
            }
        }
    }

    #[test]
    fn se3_exp_log_many_match_elementwise_f64() {
        check::<f64>();
    }

    #[test]
    fn se3_exp_log_many_match_elementwise_f32() {
        check::<f32>();
    }
}
