//! Small-angle series and the thresholds that switch to them, per float type.
//!
//! Each function is a coefficient that is finite and smooth at θ = 0 but whose
//! closed form divides 0 by 0 there. Below [`Real::EPS_POW_QUARTER`] the closed
//! form is replaced by its Taylor series truncated so that the first omitted
//! term is below `EPSILON / 100` relative; above it the closed form has no
//! cancellation (each of these is a ratio of accurately computed values).

use crate::real::Real;

/// `sin(θ/2) / θ`, the vector-part scale of the quaternion `Exp(θ u)`.
///
/// Series: `1/2 − θ²/48 + θ⁴/3840 − …`.
#[inline(always)]
pub fn sin_half_over<T: Real>(theta: T) -> T {
    if theta < T::EPS_POW_QUARTER {
        let t2 = theta * theta;
        T::HALF - t2 * T::from_f64(1.0 / 48.0)
    } else {
        (theta * T::HALF).sin() / theta
    }
}

/// `cos(θ/2)` and `sin(θ/2)/θ` together (one `sin_cos` call above the threshold).
#[inline(always)]
pub fn half_angle_coeffs<T: Real>(theta: T) -> (T, T) {
    if theta < T::EPS_POW_QUARTER {
        let t2 = theta * theta;
        (
            T::ONE - t2 * T::from_f64(1.0 / 8.0) + t2 * t2 * T::from_f64(1.0 / 384.0),
            T::HALF - t2 * T::from_f64(1.0 / 48.0),
        )
    } else {
        let (s, c) = (theta * T::HALF).sin_cos();
        (c, s / theta)
    }
}

/// `2·atan2(n, w) / n` for `w ≥ 0`: the factor turning the vector part `v` of a
/// unit quaternion (`n = ‖v‖`) into its rotation vector.
///
/// Series in `x = n / w`: `(2/w)·(1 − x²/3 + …)`, used when `n` is below the
/// threshold (then `w ≈ 1`).
#[inline(always)]
pub fn atan_ratio<T: Real>(n: T, w: T) -> T {
    if n < T::EPS_POW_QUARTER * T::HALF {
        let inv_w = T::ONE / w;
        let x = n * inv_w;
        T::TWO * inv_w * (T::ONE - x * x * T::from_f64(1.0 / 3.0))
    } else {
        T::TWO * n.atan2(w) / n
    }
}

/// `sin(x) / x`. Series `1 − x²/6 + x⁴/120` below `EPSILON^(1/4)`.
#[inline(always)]
pub fn sinc<T: Real>(x: T) -> T {
    if x.abs() < T::EPS_POW_QUARTER {
        let x2 = x * x;
        T::ONE - x2 * T::from_f64(1.0 / 6.0) + x2 * x2 * T::from_f64(1.0 / 120.0)
    } else {
        x.sin() / x
    }
}

/// `(1 − cos θ) / θ²`, evaluated as `½ sinc²(θ/2)` (no cancellation at any θ).
#[inline(always)]
pub fn one_minus_cos_over_sq<T: Real>(theta: T) -> T {
    let s = sinc(theta * T::HALF);
    T::HALF * s * s
}

/// `(1 − cos θ) / θ`, evaluated as `sin(θ/2) sinc(θ/2)` (no cancellation).
#[inline(always)]
pub fn one_minus_cos_over<T: Real>(theta: T) -> T {
    let h = theta * T::HALF;
    h.sin() * sinc(h)
}

/// Above this rotation angle (`EPSILON^(−1/2)`: 2²⁶ ≈ 6.7e7 for `f64`, ≈ 2896
/// for `f32`) the Jacobians and the `V` matrices are evaluated with the unit
/// axis `u = ω/θ` and coefficients multiplied by powers of θ (`(1 − cos θ)/θ`,
/// `1 − sin θ/θ`, …), so that no intermediate `θ² ρ` or `θ³ ρ` overflows (and
/// `0 · ∞` never gives NaN) however large a finite tangent is.
#[inline(always)]
pub fn large_angle<T: Real>() -> T {
    T::ONE / (T::EPS_POW_QUARTER * T::EPS_POW_QUARTER)
}

/// The unit axis `u = ω/θ`, the angle `θ = ‖ω‖` and the half angle `θ/2` of a
/// finite non-zero `ω`, robust to a norm that overflows: then `θ = ∞` and `u`,
/// `θ/2` come from `ω/2` (whose norm is finite).
#[inline]
pub fn axis_angle_robust<T: Real>(w: &[T; 3]) -> ([T; 3], T, T) {
    let theta = crate::real::norm(w);
    if theta.is_finite() {
        return (
            [w[0] / theta, w[1] / theta, w[2] / theta],
            theta,
            theta * T::HALF,
        );
    }
    let h = [w[0] * T::HALF, w[1] * T::HALF, w[2] * T::HALF];
    let half = crate::real::norm(&h);
    ([h[0] / half, h[1] / half, h[2] / half], theta, half)
}

/// Taylor coefficients of `(x − sin x)/x³ = Σ (−1)^k x^{2k} / (2k+3)!`.
pub(crate) const X_MINUS_SIN: [f64; 14] = [
    0.16666666666666666,
    -0.008333333333333333,
    0.0001984126984126984,
    -2.7557319223985893e-06,
    2.505210838544172e-08,
    -1.6059043836821613e-10,
    7.647163731819816e-13,
    -2.8114572543455206e-15,
    8.22063524662433e-18,
    -1.9572941063391263e-20,
    3.868170170630684e-23,
    -6.446950284384474e-26,
    9.183689863795546e-29,
    -1.1309962886447716e-31,
];

/// `(θ − sin θ) / θ³`, the coefficient of `[φ]×²` in SO(3)'s left Jacobian
/// (SE(3)'s `V`).
///
/// The closed form cancels catastrophically for small θ (relative error about
/// `6 EPSILON / θ²`), so the 14-term Taylor series (Horner in θ²) is used for
/// `|θ| < 2.5`, where its truncation error is below `1e-19`; above, the closed
/// form loses at most a factor 1.3.
#[inline(always)]
pub fn x_minus_sin_over_cube<T: Real>(theta: T) -> T {
    if theta.abs() < T::from_f64(SERIES_MAX) {
        horner(&X_MINUS_SIN, theta * theta)
    } else {
        (theta - theta.sin()) / (theta * theta * theta)
    }
}

/// Below this angle the long Taylor series ([`x_minus_sin_over_cube`],
/// [`cos_remainder_over_4`], [`se3_q_coeff`]) replace their closed forms.
pub const SERIES_MAX: f64 = 2.5;

/// `Σ c_k x^k` by Horner's rule.
#[inline(always)]
fn horner<T: Real>(coeffs: &[f64], x: T) -> T {
    let mut acc = T::ZERO;
    for &c in coeffs.iter().rev() {
        acc = acc * x + T::from_f64(c);
    }
    acc
}

/// Taylor coefficients of `(θ²/2 + cos θ − 1)/θ⁴ = Σ (−1)^k θ^{2k}/(2k+4)!`.
const COS_REMAINDER: [f64; 14] = [
    0.041666666666666664,
    -0.001388888888888889,
    2.48015873015873e-05,
    -2.755731922398589e-07,
    2.08767569878681e-09,
    -1.1470745597729725e-11,
    4.779477332387385e-14,
    -1.5619206968586225e-16,
    4.110317623312165e-19,
    -8.896791392450574e-22,
    1.6117375710961184e-24,
    -2.4795962632247976e-27,
    3.279889237069838e-30,
    -3.7699876288159054e-33,
];

/// Taylor coefficients of `(2θ − 3 sin θ + θ cos θ)/(2θ⁵) = Σ (−1)^k (k+1) θ^{2k}/(2k+5)!`.
const SE3_Q: [f64; 14] = [
    0.008333333333333333,
    -0.0003968253968253968,
    8.267195767195768e-06,
    -1.0020843354176688e-07,
    8.029521918410807e-10,
    -4.58829823909189e-12,
    1.9680200780418645e-14,
    -6.576508197299464e-17,
    1.7615646957052136e-19,
    -3.868170170630684e-22,
    7.091645312822921e-25,
    -1.1020427836554655e-27,
    1.4702951752382032e-30,
    -1.7025750581749252e-33,
];

/// `(θ²/2 + cos θ − 1)/θ⁴`, the third coefficient of SE(3)'s `Q` block
/// (Barfoot, "State Estimation for Robotics", 2017). Series for θ < 2.5.
#[inline(always)]
pub fn cos_remainder_over_4<T: Real>(theta: T) -> T {
    if theta.abs() < T::from_f64(SERIES_MAX) {
        horner(&COS_REMAINDER, theta * theta)
    } else {
        let t2 = theta * theta;
        (t2 * T::HALF + theta.cos() - T::ONE) / (t2 * t2)
    }
}

/// `(2θ − 3 sin θ + θ cos θ)/(2θ⁵)`, the fourth coefficient of SE(3)'s `Q`
/// block (Barfoot 2017). Series for θ < 2.5.
#[inline(always)]
pub fn se3_q_coeff<T: Real>(theta: T) -> T {
    if theta.abs() < T::from_f64(SERIES_MAX) {
        horner(&SE3_Q, theta * theta)
    } else {
        let t2 = theta * theta;
        (T::TWO * theta - T::from_f64(3.0) * theta.sin() + theta * theta.cos())
            / (T::TWO * t2 * t2 * theta)
    }
}

/// `(θ/2) cot(θ/2)`, the diagonal of SE(2)'s inverse `V`. Series
/// `1 − θ²/12 − θ⁴/720` below `EPSILON^(1/4)`; zero at θ = π.
#[inline(always)]
pub fn half_cot_half<T: Real>(theta: T) -> T {
    if theta.abs() < T::EPS_POW_QUARTER {
        let t2 = theta * theta;
        T::ONE - t2 * T::from_f64(1.0 / 12.0) - t2 * t2 * T::from_f64(1.0 / 720.0)
    } else {
        let h = theta * T::HALF;
        let (s, c) = h.sin_cos();
        h * c / s
    }
}

/// `(1 − (θ/2) cot(θ/2)) / θ²`, the coefficient of `[φ]×²` in the inverse of
/// SO(3)'s left Jacobian (SE(3)'s `V⁻¹`), for `0 ≤ θ < 2π`.
///
/// With `x = θ/2`: `1 − x cot x = (sin x − x cos x)/sin x` and
/// `sin x − x cos x = 2x sin²(x/2) − (x − sin x)`, whose two terms (`x³/2` and
/// `x³/6` for small x) cancel by at most a factor 1.5; `x − sin x` comes from
/// [`x_minus_sin_over_cube`]. Series `1/12 + θ²/720 + θ⁴/30240` below
/// `EPSILON^(1/4)`.
#[inline(always)]
pub fn inv_left_jacobian_coeff<T: Real>(theta: T) -> T {
    if theta.abs() < T::EPS_POW_QUARTER {
        let t2 = theta * theta;
        return T::from_f64(1.0 / 12.0)
            + t2 * T::from_f64(1.0 / 720.0)
            + t2 * t2 * T::from_f64(1.0 / 30240.0);
    }
    let x = theta * T::HALF;
    let sh = (x * T::HALF).sin();
    let num = T::TWO * x * sh * sh - x * x * x * x_minus_sin_over_cube(x);
    num / (x.sin() * theta * theta)
}

/// Taylor coefficients of `γ(θ) = D′(θ)/θ = Σ_k 2(k+1) D_{k+1} θ^{2k}`, where
/// `D = Σ_k D_k θ^{2k}`, `D_k = (−1)^k B_{2k+2}/(2k+2)!` (Bernoulli numbers) is
/// [`inv_left_jacobian_coeff`]: `γ_k = 2(k+1)(−1)^{k+1} B_{2k+4}/(2k+4)!`
/// (computed exactly, then rounded).
const SE3_INV_Q: [f64; 32] = [
    0.002777777777777778,
    0.00013227513227513228,
    4.96031746031746e-06,
    1.670140559029448e-07,
    5.2841901386874934e-09,
    1.6059043836821613e-10,
    4.745552414851616e-12,
    1.3737699290044552e-13,
    3.914763657404511e-15,
    1.1018005656720459e-16,
    3.069982230878755e-18,
    8.483296895110721e-20,
    2.327914531029762e-21,
    6.350266866545513e-23,
    1.7234372006616606e-24,
    4.656551921967568e-26,
    1.2532382798262054e-27,
    3.3612243325542163e-29,
    8.987085179662393e-31,
    2.3962687049928537e-32,
    6.373310514766819e-34,
    1.6912535751998429e-35,
    4.478722413417478e-37,
    1.183798581216327e-38,
    3.1235383709103717e-40,
    8.228495727215355e-42,
    2.1644677904124254e-43,
    5.685722479118952e-45,
    1.4916464117802855e-46,
    3.908673621140289e-48,
    1.0230812142275845e-49,
    2.6750916022652644e-51,
];

/// Below this angle [`se3_inv_q_coeff`] uses its 32-term series (radius of
/// convergence 2π; truncation below 5e-18 relative at 3.2, so it covers every
/// principal angle, also float32's π, which rounds above π).
pub const INV_Q_SERIES_MAX: f64 = 3.2;

/// `γ = D′(θ)/θ = (x cot x + x²/sin² x − 2)/θ⁴` with `x = θ/2` and
/// `D = (1 − x cot x)/θ²`: the coefficient of `(φ·ρ)[φ]×²` in the top-right
/// block of SE(3)'s inverse Jacobians (see `se3::inv_q_block`).
///
/// The closed form cancels for every principal angle (its numerator is
/// `θ⁴ γ ≈ θ⁴/360` against terms of size 2; the cancellation factor is still
/// ~4 at π), so the series in θ² is used below [`INV_Q_SERIES_MAX`]; above it
/// the closed form, whose cancellation keeps falling towards the pole at 2π.
#[inline(always)]
pub fn se3_inv_q_coeff<T: Real>(theta: T) -> T {
    if theta.abs() < T::from_f64(INV_Q_SERIES_MAX) {
        horner(&SE3_INV_Q, theta * theta)
    } else {
        let x = theta * T::HALF;
        let (s, c) = x.sin_cos();
        let r = x / s;
        (x * c / s + r * r - T::TWO) / theta / theta / theta / theta
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_sides_of_threshold_agree() {
        for &t in &[0.0f64, 1e-300, 1e-8, 1.2e-4, 1.3e-4, 0.5, 3.0] {
            let direct = if t == 0.0 { 0.5 } else { (t / 2.0).sin() / t };
            let s = sin_half_over(t);
            assert!((s - direct).abs() <= 2.0 * f64::EPSILON * direct, "{t}");
            let (c, s2) = half_angle_coeffs(t);
            assert!((c - (t / 2.0).cos()).abs() <= 2.0 * f64::EPSILON);
            assert!((s2 - direct).abs() <= 2.0 * f64::EPSILON * direct);
        }
        for &n in &[1e-300f64, 1e-8, 6.0e-5, 6.2e-5, 0.1] {
            let w = (1.0 - n * n).sqrt();
            let direct = 2.0 * n.atan2(w) / n;
            let r = atan_ratio(n, w);
            assert!((r - direct).abs() <= 2.0 * f64::EPSILON * direct, "{n}");
        }
    }

    #[test]
    fn se3_inverse_block_coefficient_against_mpmath() {
        // γ = (x cot x + x²/sin² x − 2)/θ⁴, x = θ/2, at 50 digits (mpmath), on
        // both sides of the series threshold 3.2, at π and towards the pole 2π
        for (t, want) in [
            (1e-3f64, 0.002_777_777_910_052_915),
            (1.0, 0.002_915_185_691_236_665),
            (3.199_999_999_9, 0.004_915_670_246_262_866),
            (3.200_000_000_1, 0.004_915_670_246_676_029),
            (core::f64::consts::PI, 0.004_798_331_401_215_772),
            (4.0, 0.007_509_713_435_670_235),
            (6.0, 0.330_924_504_312_789_34),
        ] {
            let g = se3_inv_q_coeff(t);
            assert!(
                (g - want).abs() <= 4.0 * f64::EPSILON * want,
                "{t}: {g} vs {want}"
            );
        }
        assert_eq!(se3_inv_q_coeff(0.0f64), 1.0 / 360.0);
        assert!((se3_inv_q_coeff(1.0f32) - 0.002_915_185_7).abs() <= 4.0 * f32::EPSILON * 0.003);
    }

    #[test]
    fn float32_thresholds() {
        for &t in &[0.0f32, 1e-30, 1e-3, 0.0185, 0.0187, 1.0] {
            let direct = if t == 0.0 {
                0.5
            } else {
                ((t as f64 / 2.0).sin() / t as f64) as f32
            };
            let s = sin_half_over(t);
            assert!((s - direct).abs() <= 2.0 * f32::EPSILON * direct, "{t}");
        }
    }

    #[test]
    fn jacobian_coefficients_against_f64_closed_forms_where_they_are_exact() {
        // compare with the closed forms evaluated where they do not cancel, and
        // with the series at small θ (high-precision checks live in pytest)
        for &t in &[2.6f64, 3.0, 3.1] {
            let c = (t - t.sin()) / (t * t * t);
            assert!((x_minus_sin_over_cube(t) - c).abs() <= 4.0 * f64::EPSILON * c);
        }
        for &t in &[1e-300f64, 1e-9, 1e-5] {
            let c = 1.0 / 6.0 - t * t / 120.0;
            assert!((x_minus_sin_over_cube(t) - c).abs() <= f64::EPSILON * c);
            let d = 1.0 / 12.0 + t * t / 720.0;
            assert!((inv_left_jacobian_coeff(t) - d).abs() <= 2.0 * f64::EPSILON * d);
        }
        // both sides of the series threshold of x − sin x, against mpmath values
        for (t, want) in [
            (2.5 - 1e-12f64, 0.121_697_782_777_377_55),
            (2.5 + 1e-12f64, 0.121_697_782_777_316_02),
        ] {
            assert!((x_minus_sin_over_cube(t) - want).abs() <= 4.0 * f64::EPSILON * want);
        }
        let d = inv_left_jacobian_coeff(core::f64::consts::PI);
        let want = 1.0 / (core::f64::consts::PI * core::f64::consts::PI);
        assert!((d - want).abs() <= 4.0 * f64::EPSILON * want);
        assert!(half_cot_half(core::f64::consts::PI).abs() < 1e-16);
        assert!((one_minus_cos_over_sq(1e-200f64) - 0.5).abs() == 0.0);
    }
}
