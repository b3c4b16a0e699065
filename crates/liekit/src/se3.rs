//! SE(3), rigid motions of 3-space: [`Se`] over an [`So3`] rotation, stored
//! `[qx, qy, qz, qw, tx, ty, tz]`; tangent `τ = [ρ, φ]` (translation part
//! first, as Sophus, manif and jaxlie). The group operations are written once
//! in [`crate::se`]; this file holds the blocks SO(3) supplies for them:
//!
//! * exp: `R = Exp(φ)`, `t = V(φ) ρ`, where `V` is SO(3)'s left Jacobian
//!   `V = I + B [φ]× + C [φ]×²`, `B = (1 − cos θ)/θ²`, `C = (θ − sin θ)/θ³`
//!   (Solà et al., "A micro Lie theory", App. D). `B = ½ sinc²(θ/2)` has
//!   no cancellation; `C` cancels catastrophically up to θ ≈ 1 in closed form,
//!   so [`series::x_minus_sin_over_cube`] uses a series up to θ = 2.5.
//! * log: `φ = Log(R)`, `ρ = V⁻¹ t` with `V⁻¹ = I − ½[φ]× + D [φ]×²`,
//!   `D = (1 − (θ/2) cot(θ/2))/θ²` ([`series::inv_left_jacobian_coeff`]).
//! * Jacobian blocks: Barfoot's `Q` ([`q_block`]) and the closed form of the
//!   inverse's top-right block ([`inv_q_block`]).

use crate::lie::{negated, LieGroup};
use crate::mat::{cross, flat3, lincomb3, mul3};
use crate::quat;
use crate::real::{norm, Real};
use crate::se::{Se, SeRotation};
use crate::series;
use crate::so3::{self, hat, So3};

/// Largest magnitude of the components of a 3-vector.
#[inline(always)]
fn max_abs3<T: Real>(v: &[T; 3]) -> T {
    v[0].abs().max(v[1].abs()).max(v[2].abs())
}

/// `v / s` and `s`, with `s` a power of two bringing the largest component of a
/// vector beyond `SQRT_MAX` into `[1, 2)` (exact; `s = 1` otherwise), so the
/// products of the `V` formulas cannot overflow before their result does.
#[inline(always)]
fn descale<T: Real>(v: &[T; 3]) -> ([T; 3], T) {
    let m = max_abs3(v);
    if m > T::SQRT_MAX {
        let s = m.pow2_floor();
        ([v[0] / s, v[1] / s, v[2] / s], s)
    } else {
        (*v, T::ONE)
    }
}

/// `V(φ) ρ = ρ + B φ×ρ + C φ×(φ×ρ)`: SE(3)'s translation from a tangent.
///
/// `V` is a contraction (its singular values are 1 and `|sinc(θ/2)|`), so the
/// result is finite for every finite input: a `ρ` beyond `SQRT_MAX` is scaled
/// by a power of two first, and above [`series::large_angle`] the unit axis
/// `u` is used, `V ρ = ρ + ((1 − cos θ)/θ) u×ρ + (1 − sin θ/θ) u×(u×ρ)`.
#[inline(always)]
pub fn v_times<T: Real>(phi: &[T; 3], rho: &[T; 3]) -> [T; 3] {
    let (rho, s) = descale(rho);
    let theta = norm(phi);
    let y = if theta <= series::large_angle() {
        let (b, c) = so3::v_coeffs(theta);
        v_times_with(phi, &rho, b, c)
    } else {
        v_times_large(phi, &rho)
    };
    if s == T::ONE {
        y
    } else {
        [y[0] * s, y[1] * s, y[2] * s]
    }
}

/// `ρ + B φ×ρ + C φ×(φ×ρ)` for the coefficients of [`so3::v_coeffs`].
#[inline(always)]
fn v_times_with<T: Real>(phi: &[T; 3], rho: &[T; 3], b: T, c: T) -> [T; 3] {
    let u = cross(phi, rho);
    let w = cross(phi, &u);
    [
        rho[0] + b * u[0] + c * w[0],
        rho[1] + b * u[1] + c * w[1],
        rho[2] + b * u[2] + c * w[2],
    ]
}

#[cold]
fn v_times_large<T: Real>(phi: &[T; 3], rho: &[T; 3]) -> [T; 3] {
    let (e, theta, _) = series::axis_angle_robust(phi);
    let (b, c) = so3::v_coeffs_unit(theta);
    let u = cross(&e, rho);
    let w = cross(&e, &u);
    [
        rho[0] + b * u[0] + c * w[0],
        rho[1] + b * u[1] + c * w[1],
        rho[2] + b * u[2] + c * w[2],
    ]
}

/// `V(φ)⁻¹ t = t − ½ φ×t + D φ×(φ×t)`, for `‖φ‖ < 2π`; a `t` beyond `SQRT_MAX`
/// is scaled by a power of two first, so the result overflows (to ±∞) only
/// where its exact value does.
#[inline(always)]
pub fn v_inv_times<T: Real>(phi: &[T; 3], t: &[T; 3]) -> [T; 3] {
    v_inv_times_with(phi, t, series::inv_left_jacobian_coeff(norm(phi)))
}

/// [`v_inv_times`] for the coefficient `D` of `φ` given (from
/// [`so3::log_with_inv_coeff`] in `Log`).
#[inline(always)]
pub fn v_inv_times_with<T: Real>(phi: &[T; 3], t: &[T; 3], d: T) -> [T; 3] {
    if !max_abs3(t).is_finite() {
        return v_inv_times_infinite(phi, t);
    }
    let (t, s) = descale(t);
    let u = cross(phi, &t);
    let w = cross(phi, &u);
    let y = [
        t[0] - T::HALF * u[0] + d * w[0],
        t[1] - T::HALF * u[1] + d * w[1],
        t[2] - T::HALF * u[2] + d * w[2],
    ];
    if s == T::ONE {
        y
    } else {
        [y[0] * s, y[1] * s, y[2] * s]
    }
}

/// [`v_inv_times`] of a translation with an infinite component (an
/// overflowed one): the same terms with zero factors contributing exactly
/// zero, so the result is `±∞` or finite, never NaN (for a finite `φ`).
#[cold]
fn v_inv_times_infinite<T: Real>(phi: &[T; 3], t: &[T; 3]) -> [T; 3] {
    use crate::real::mul0;
    let theta = norm(phi);
    let d = series::inv_left_jacobian_coeff(theta);
    let cross0 = |a: &[T; 3], b: &[T; 3]| {
        [
            mul0(a[1], b[2]) - mul0(a[2], b[1]),
            mul0(a[2], b[0]) - mul0(a[0], b[2]),
            mul0(a[0], b[1]) - mul0(a[1], b[0]),
        ]
    };
    let u = cross0(phi, t);
    let w = cross0(phi, &u);
    core::array::from_fn(|i| t[i] - mul0(T::HALF, u[i]) + mul0(d, w[i]))
}

/// Barfoot's `Q(ρ, φ)` block of SE(3)'s left Jacobian ("State Estimation for
/// Robotics", 2017; Solà et al., App. D):
/// `Q = ½P + C (KP + PK + KPK) + E (K²P + PK² − 3KPK) + H (KPK² + K²PK)`,
/// `P = [ρ]×`, `K = [φ]×`, `C = (θ − sin θ)/θ³`, `E = (θ²/2 + cos θ − 1)/θ⁴`,
/// `H = (2θ − 3 sin θ + θ cos θ)/(2θ⁵)`, all from series below θ = 2.5.
#[inline(always)]
pub fn q_block<T: Real>(rho: &[T; 3], phi: &[T; 3]) -> quat::Mat3<T> {
    let (q, s) = q_block_scaled(rho, phi);
    if s == T::ONE {
        q
    } else {
        scale3(&q, s)
    }
}

/// `(Q', s)` with `Q(ρ, φ) = s Q'`: `ρ` beyond `SQRT_MAX` is scaled by a power of
/// two `s` first, and above [`series::large_angle`] the unit axis `u = φ/θ` is
/// used, `K = θ [u]×`, with the coefficients `Cθ = (θ − sin θ)/θ²`,
/// `Cθ² = 1 − sin θ/θ`, `Eθ² = ½ + (cos θ − 1)/θ²`,
/// `Hθ³ = (2θ − 3 sin θ + θ cos θ)/(2θ²)`: no intermediate overflows.
#[inline(always)]
fn q_block_scaled<T: Real>(rho: &[T; 3], phi: &[T; 3]) -> (quat::Mat3<T>, T) {
    let (rho, s) = descale(rho);
    let theta = norm(phi);
    if theta > series::large_angle() {
        return (q_block_large(&rho, phi), s);
    }
    let c = series::x_minus_sin_over_cube(theta);
    let e = series::cos_remainder_over_4(theta);
    let h = series::se3_q_coeff(theta);
    (q_entries(&rho, phi, c, e, h), s)
}

/// The entries of Barfoot's `Q` from its coefficients `C, E, H`, without
/// matrix products. With `K = [φ]×`, `P = [ρ]×`, `s = φ·ρ`, `u = φ × ρ`, the
/// identities `[a]×[b]× = b aᵀ − (a·b) I` and `[a]×[b]×[a]× = −(a·b)[a]×` reduce
/// every product: `KP + PK = ρφᵀ + φρᵀ − 2sI`, `KPK = −sK`,
/// `K²P + PK² = uφᵀ − φuᵀ − 2sK`, `KPK² + K²PK = −2sK²`, so
/// `Q = ½P + C(ρφᵀ + φρᵀ − 2sI) + (E − C)sK + E(uφᵀ − φuᵀ) − 2Hs(φφᵀ − θ²I)`.
/// On the diagonal the identity terms are folded in without cancellation:
/// `2ρᵢφᵢ − 2s = −2(ρⱼφⱼ + ρₖφₖ)`, `φᵢ² − θ² = −(φⱼ² + φₖ²)`. About 80
/// operations instead of the seven 3×3 products (~300).
#[inline(always)]
fn q_entries<T: Real>(rho: &[T; 3], phi: &[T; 3], c: T, e: T, h: T) -> quat::Mat3<T> {
    let s = phi[0] * rho[0] + phi[1] * rho[1] + phi[2] * rho[2];
    let u = cross(phi, rho);
    let p = hat(rho);
    let k = hat(phi);
    let ks = (e - c) * s;
    let h2 = -T::TWO * h * s;
    let mut out = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = if i == j {
                let (a, b) = ((i + 1) % 3, (i + 2) % 3);
                -(T::TWO * c) * (rho[a] * phi[a] + rho[b] * phi[b])
                    - h2 * (phi[a] * phi[a] + phi[b] * phi[b])
            } else {
                T::HALF * p[i][j]
                    + c * (rho[i] * phi[j] + phi[i] * rho[j])
                    + ks * k[i][j]
                    + e * (u[i] * phi[j] - phi[i] * u[j])
                    + h2 * phi[i] * phi[j]
            };
        }
    }
    out
}

#[cold]
fn q_block_large<T: Real>(rho: &[T; 3], phi: &[T; 3]) -> quat::Mat3<T> {
    let (u, theta, _) = series::axis_angle_robust(phi);
    let (c1, c2, e2, h3) = if theta.is_finite() {
        let (sn, cs) = theta.sin_cos();
        (
            (theta - sn) / theta / theta,
            T::ONE - sn / theta,
            T::HALF + (cs - T::ONE) / theta / theta,
            (T::TWO + cs) / (T::TWO * theta) - T::from_f64(1.5) * sn / theta / theta,
        )
    } else {
        (T::ZERO, T::ONE, T::HALF, T::ZERO)
    };
    let p = hat(rho);
    let k = hat(&u);
    let kp = mul3(&k, &p);
    let pk = mul3(&p, &k);
    let kpk = mul3(&kp, &k);
    let k2p = mul3(&k, &kp);
    let pk2 = mul3(&pk, &k);
    let kpk2 = mul3(&kpk, &k);
    let k2pk = mul3(&k, &kpk);
    let three = T::from_f64(3.0);
    lincomb3(&[
        (T::HALF, &p),
        (c1, &kp),
        (c1, &pk),
        (c2 - three * e2, &kpk),
        (e2, &k2p),
        (e2, &pk2),
        (h3, &kpk2),
        (h3, &k2pk),
    ])
}

/// The top-right block of SE(3)'s inverse right Jacobian,
/// `−J_r⁻¹(φ) Q(−ρ, −φ) J_r⁻¹(φ) = ½P + D (KP + PK) + γ (φ·ρ) K²`,
/// `P = [ρ]×`, `K = [φ]×`, `D = (1 − (θ/2)cot(θ/2))/θ²`
/// ([`series::inv_left_jacobian_coeff`]), `γ = D′(θ)/θ`
/// ([`series::se3_inv_q_coeff`]).
///
/// Derivation: with `J_r⁻¹(φ) = I + ½K + DK²` and Barfoot's `Q`, expand the
/// product using `K³ = −θ²K` and `KPK = −(φ·ρ)K` (for skew matrices of `φ`, `ρ`);
/// every product `K^a P K^b` reduces to `P, KP, PK, K²P, PK², K, K²`, and the
/// coefficients of `K²P + PK²` and of `K` vanish identically (checked
/// symbolically and against the product at high precision in the tests).
/// Entries, with `s = φ·ρ`, `KP + PK = ρφᵀ + φρᵀ − 2sI`, `K² = φφᵀ − θ²I`:
/// off the diagonal `½P_ij + D(ρ_iφ_j + φ_iρ_j) + γ s φ_iφ_j`; on it
/// `−2D(ρ_jφ_j + ρ_kφ_k) − γ s (φ_j² + φ_k²)` (`{i, j, k}` = `{0, 1, 2}`), with
/// no cancellation of the identity terms. Its error stays at the level of the
/// coefficients (≤ ~2.5 eps) where the product reached ~5 eps. A `ρ` beyond
/// `SQRT_MAX` is scaled by a power of two; above [`series::large_angle`] the
/// unit axis `u = φ/θ` and the coefficients `Dθ`, `γθ³` are used.
#[inline(always)]
pub fn inv_q_block<T: Real>(rho: &[T; 3], phi: &[T; 3]) -> quat::Mat3<T> {
    let (rho, s) = descale(rho);
    let theta = norm(phi);
    let b = if theta <= series::large_angle() {
        let d = series::inv_left_jacobian_coeff(theta);
        let g = series::se3_inv_q_coeff(theta);
        inv_q_entries(&rho, phi, d, g)
    } else {
        inv_q_entries_large(&rho, phi)
    };
    if s == T::ONE {
        b
    } else {
        scale3(&b, s)
    }
}

/// `(inv_q_block(ρ, φ), inv_q_block(−ρ, −φ))` with the coefficients (even
/// in θ) computed once; the same bits as two calls.
#[inline(always)]
pub fn inv_q_block_pair<T: Real>(rho: &[T; 3], phi: &[T; 3]) -> (quat::Mat3<T>, quat::Mat3<T>) {
    let theta = norm(phi);
    if theta > series::large_angle() || !max_abs3(rho).is_finite() {
        let (mr, mp) = (negated(rho), negated(phi));
        return (inv_q_block(rho, phi), inv_q_block(&mr, &mp));
    }
    let (r, s) = descale(rho);
    let d = series::inv_left_jacobian_coeff(theta);
    let g = series::se3_inv_q_coeff(theta);
    let b1 = inv_q_entries(&r, phi, d, g);
    let b2 = inv_q_entries(&negated(&r), &negated(phi), d, g);
    if s == T::ONE {
        (b1, b2)
    } else {
        (scale3(&b1, s), scale3(&b2, s))
    }
}

/// The entries of `½P + d (KP + PK) + g (a·ρ) K²` for `K = [a]×`, `P = [ρ]×`
/// (see [`inv_q_block`]); a zero factor of the `d` or `g` term contributes
/// exactly zero even for an infinite coefficient (far beyond 2π, where
/// `(θ/2) cot(θ/2)` may overflow).
#[inline(always)]
fn inv_q_entries<T: Real>(rho: &[T; 3], a: &[T; 3], d: T, g: T) -> quat::Mat3<T> {
    let term = |c: T, m: T| if m == T::ZERO { T::ZERO } else { c * m };
    let s = a[0] * rho[0] + a[1] * rho[1] + a[2] * rho[2];
    let p = hat(rho);
    let mut out = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = if i == j {
                let (k, l) = ((i + 1) % 3, (i + 2) % 3);
                -term(d, T::TWO * (rho[k] * a[k] + rho[l] * a[l]))
                    - term(g, s * (a[k] * a[k] + a[l] * a[l]))
            } else {
                T::HALF * p[i][j]
                    + term(d, rho[i] * a[j] + a[i] * rho[j])
                    + term(g, s * a[i] * a[j])
            };
        }
    }
    out
}

/// [`inv_q_block`] above [`series::large_angle`], with the unit axis `u` and
/// `h = θ/2`, `s = sin h`, `c = cos h`: the coefficients `Dθ = (s/h − c)/(2s)`
/// and `γθ³ = (h + cs − 2s²/h)/(2s²)` may overflow although the entries they
/// multiply are tiny, so every entry is formed as one bracket over `2s²`,
/// `[(s/h − c) s X + (h + cs − 2s²/h) Y]/(2s²)`: ±∞ only where the exact entry
/// overflows, never NaN.
#[cold]
fn inv_q_entries_large<T: Real>(rho: &[T; 3], phi: &[T; 3]) -> quat::Mat3<T> {
    let (u, _, h) = series::axis_angle_robust(phi);
    let (sn, cs) = h.sin_cos();
    let kd = (sn / h - cs) * sn;
    let kg = h + cs * sn - T::TWO * sn * sn / h;
    let den = T::TWO * sn * sn;
    let s = u[0] * rho[0] + u[1] * rho[1] + u[2] * rho[2];
    let p = hat(rho);
    let mut out = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = if i == j {
                let (k, l) = ((i + 1) % 3, (i + 2) % 3);
                let x = T::TWO * (rho[k] * u[k] + rho[l] * u[l]);
                let y = s * (u[k] * u[k] + u[l] * u[l]);
                -((kd * x + kg * y) / den)
            } else {
                let x = rho[i] * u[j] + u[i] * rho[j];
                let y = s * u[i] * u[j];
                T::HALF * p[i][j] + (kd * x + kg * y) / den
            };
        }
    }
    out
}

#[inline(always)]
fn scale3<T: Real>(m: &quat::Mat3<T>, s: T) -> quat::Mat3<T> {
    let mut c = *m;
    for row in c.iter_mut() {
        for x in row.iter_mut() {
            *x *= s;
        }
    }
    c
}

/// SE(3): [`Se`] over [`So3`] (parameters `[qx, qy, qz, qw, tx, ty, tz]`,
/// tangent `[ρ, φ]`, 4×4 matrices).
pub type Se3<T> = Se<So3<T>>;

/// The blocks SO(3) supplies for SE(3) (Solà et al., App. D; Barfoot 2017).
impl<T: Real> SeRotation for So3<T> {
    type SeParams = [T; 7];
    type SeTangent = [T; 6];
    type SeMatrix = [T; 16];
    type SeJacobian = [T; 36];
    type SeActJacobian = [T; 18];
    const ZERO_NORM_ERROR: &'static str = "has a rotation part (qx, qy, qz, qw) of zero norm";

    #[inline(always)]
    fn v_times(phi: &[T; 3], rho: &[T; 3]) -> [T; 3] {
        v_times(phi, rho)
    }
    fn se_exp_many(tau: &[T], out: &mut [T]) -> bool {
        crate::simd::se3::exp_many(tau, out)
    }
    fn se_log_many(x: &[T], out: &mut [T]) {
        crate::simd::se3::log_many(x, out)
    }
    fn se_act_many(x: &[T], p: &[T], out: &mut [T]) {
        crate::simd::se3::act_many(x, p, out)
    }
    #[inline(always)]
    fn v_inv_times(phi: &[T; 3], t: &[T; 3]) -> [T; 3] {
        v_inv_times(phi, t)
    }
    /// `(J_r(φ), Q(−ρ, −φ), J_r(φ))`: `V(φ)ᵀ = V(−φ) = J_r(φ)`.
    #[inline(always)]
    fn jr_blocks(rho: &[T; 3], phi: &[T; 3]) -> ([T; 9], [T; 9], [T; 9]) {
        let jr = flat3(&so3::right_jacobian(phi));
        let q = q_block(&[-rho[0], -rho[1], -rho[2]], &[-phi[0], -phi[1], -phi[2]]);
        (jr, flat3(&q), jr)
    }
    /// `(J_r⁻¹(φ), −J_r⁻¹ Q J_r⁻¹, J_r⁻¹(φ))`, the middle block in the closed
    /// form of [`inv_q_block`] (not as the product, whose factors' rounding
    /// errors it amplifies up to ~5 eps).
    #[inline(always)]
    fn jr_inv_blocks(rho: &[T; 3], phi: &[T; 3]) -> ([T; 9], [T; 9], [T; 9]) {
        let ji = flat3(&so3::right_jacobian_inv(phi));
        (ji, flat3(&inv_q_block(rho, phi)), ji)
    }
    /// `Exp(φ)`, `V(φ) ρ` and the right (or left) Jacobian's blocks with `θ`
    /// and the coefficients `B, C` computed once (the same bits as separate
    /// calls; the left Jacobian's `J_r(−φ) = J_r(φ)ᵀ` and `Q(ρ, φ)`).
    #[inline(always)]
    fn exp_jr(rho: &[T; 3], phi: &[T; 3], left: bool) -> (Self, [T; 3], ([T; 9], [T; 9], [T; 9])) {
        let theta = norm(phi);
        let m = max_abs3(rho);
        let exp = <So3<T> as LieGroup>::exp(phi);
        if theta > series::large_angle() || m.is_nan() || m > T::SQRT_MAX {
            let blocks = if left {
                Self::jr_blocks(&negated(rho), &negated(phi))
            } else {
                Self::jr_blocks(rho, phi)
            };
            return (exp, v_times(phi, rho), blocks);
        }
        let (b, c) = so3::v_coeffs(theta);
        let t = v_times_with(phi, rho, b, c);
        let jr = so3::right_jacobian_with(phi, b, c);
        let e = series::cos_remainder_over_4(theta);
        let h = series::se3_q_coeff(theta);
        if left {
            let jl = crate::mat::transpose3(&jr);
            let q = q_entries(rho, phi, c, e, h);
            let jl = flat3(&jl);
            return (exp, t, (jl, flat3(&q), jl));
        }
        let q = q_entries(&negated(rho), &negated(phi), c, e, h);
        let jr = flat3(&jr);
        (exp, t, (jr, flat3(&q), jr))
    }
    /// `(Log(R), V(φ)⁻¹ t)` with `V⁻¹`'s coefficient from the quaternion
    /// ([`so3::log_with_inv_coeff`]): no sine calls.
    #[inline(always)]
    fn log_v_inv(&self, t: &[T; 3]) -> ([T; 3], [T; 3]) {
        let (phi, d) = so3::log_with_inv_coeff(&self.quat());
        if norm(&phi) > series::large_angle() {
            return (phi, v_inv_times(&phi, t));
        }
        (phi, v_inv_times_with(&phi, t, d))
    }
    /// `Log` with its inverse right Jacobian, the coefficient `D` from the
    /// quaternion once ([`so3::log_with_inv_coeff`]) for `V⁻¹`, `J_r⁻¹(φ)`
    /// and the top-right block.
    #[inline(always)]
    fn log_jr_inv(&self, t: &[T; 3]) -> ([T; 3], [T; 3], ([T; 9], [T; 9], [T; 9])) {
        let (phi, d) = so3::log_with_inv_coeff(&self.quat());
        let theta = norm(&phi);
        let rho = v_inv_times_with(&phi, t, d);
        let m = max_abs3(&rho);
        if theta > series::large_angle() || !m.is_finite() {
            let rho = v_inv_times(&phi, t);
            return (phi, rho, Self::jr_inv_blocks(&rho, &phi));
        }
        let k = hat(&phi);
        let k2 = mul3(&k, &k);
        let ji = flat3(&crate::mat::lincomb3(&[
            (T::ONE, &crate::mat::eye3()),
            (T::HALF, &k),
            (d, &k2),
        ]));
        let (r, s) = descale(&rho);
        let g = series::se3_inv_q_coeff(theta);
        let b = inv_q_entries(&r, &phi, d, g);
        let b = if s == T::ONE { b } else { scale3(&b, s) };
        (phi, rho, (ji, flat3(&b), ji))
    }
    /// Both inverse Jacobians' blocks with the coefficients `D`, `γ` (even in
    /// θ) computed once: `J_r⁻¹(−φ) = J_r⁻¹(φ)ᵀ` and the top-right blocks at
    /// `(±ρ, ±φ)` (the same bits as two separate calls).
    #[inline(always)]
    fn jr_inv_blocks_pair(
        rho: &[T; 3],
        phi: &[T; 3],
    ) -> (([T; 9], [T; 9], [T; 9]), ([T; 9], [T; 9], [T; 9])) {
        let ji = so3::right_jacobian_inv(phi);
        let jt = crate::mat::transpose3(&ji);
        let (b1, b2) = inv_q_block_pair(rho, phi);
        let (ji, jt) = (flat3(&ji), flat3(&jt));
        ((ji, flat3(&b1), ji), (jt, flat3(&b2), jt))
    }
    /// `(Rᵀ, −Rᵀ[t]×, Rᵀ)` from one matrix (`R⁻¹ M(t) = −Rᵀ [t]×`).
    #[inline(always)]
    fn adjoint_inv_blocks(&self, t: &[T; 3]) -> ([T; 9], [T; 9], [T; 9]) {
        let r = self.matrix();
        let rt = crate::mat::transpose3(&r);
        let m = flat3(&rt);
        (m, flat3(&crate::mat::neg3(&mul3(&rt, &hat(t)))), m)
    }
    /// `(R, [t]× R, R)`: `Ad(R) = R` and `−M(t) = [t]×`, from one matrix.
    #[inline(always)]
    fn adjoint_blocks(&self, t: &[T; 3]) -> ([T; 9], [T; 9], [T; 9]) {
        let r = self.matrix();
        let m = flat3(&r);
        (m, flat3(&mul3(&hat(t), &r)), m)
    }
    /// `M(p) = −[p]×` (`φ × p = −[p]× φ`).
    #[inline(always)]
    fn generator(p: &[T; 3]) -> [T; 9] {
        negated(&flat3(&hat(p)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lie::LieGroup;
    use crate::mat::neg3;

    fn split(tau: &[f64; 6]) -> ([f64; 3], [f64; 3]) {
        ([tau[0], tau[1], tau[2]], [tau[3], tau[4], tau[5]])
    }

    fn block_by_product(tau: &[f64; 6]) -> quat::Mat3<f64> {
        let (rho, phi) = split(tau);
        let ji = so3::right_jacobian_inv(&phi);
        let q = q_block(&[-rho[0], -rho[1], -rho[2]], &[-phi[0], -phi[1], -phi[2]]);
        neg3(&mul3(&mul3(&ji, &q), &ji))
    }

    /// Barfoot's `Q` as the matrix products of its definition.
    fn q_by_products(rho: &[f64; 3], phi: &[f64; 3]) -> quat::Mat3<f64> {
        use crate::mat::lincomb3;
        let theta = norm(phi);
        let c = series::x_minus_sin_over_cube(theta);
        let e = series::cos_remainder_over_4(theta);
        let h = series::se3_q_coeff(theta);
        let (p, k) = (hat(rho), hat(phi));
        let (kp, pk) = (mul3(&k, &p), mul3(&p, &k));
        let kpk = mul3(&kp, &k);
        let (k2p, pk2) = (mul3(&k, &kp), mul3(&pk, &k));
        let (kpk2, k2pk) = (mul3(&kpk, &k), mul3(&k, &kpk));
        lincomb3(&[
            (0.5, &p),
            (c, &kp),
            (c, &pk),
            (c, &kpk),
            (e, &k2p),
            (e, &pk2),
            (-3.0 * e, &kpk),
            (h, &kpk2),
            (h, &k2pk),
        ])
    }

    /// `a(ρ, φ)` agrees with `b(τ)` to rounding (64 eps of the largest
    /// entry) at a fixed set of tangents; the high-precision checks are the
    /// accuracy report's.
    fn agree_to_rounding(
        what: &str,
        a: impl Fn(&[f64; 3], &[f64; 3]) -> quat::Mat3<f64>,
        b: impl Fn(&[f64; 6]) -> quat::Mat3<f64>,
    ) {
        for tau in [
            [0.3, -1.2, 2.0, 0.5, -0.7, 1.1],
            [1.0, 2.0, 3.0, 1e-9, 0.0, 0.0],
            [-4.0, 0.5, 1.0, 2.0, 2.0, -0.9],
            [1e-3, 1e3, -2.0, 3.1, 0.0, 0.03],
            [0.2, 0.1, -0.3, 0.0, 0.0, 0.0],
            [1.0, -1.0, 0.5, 2.5, 3.0, -1.0],
        ] {
            let (rho, phi) = split(&tau);
            let (a, b) = (a(&rho, &phi), b(&tau));
            let scale = b.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (a[i][j] - b[i][j]).abs() <= 64.0 * f64::EPSILON * scale,
                        "{what} {tau:?} [{i}][{j}]: {} vs {}",
                        a[i][j],
                        b[i][j]
                    );
                }
            }
        }
    }

    #[test]
    fn q_entries_equal_the_products() {
        agree_to_rounding("Q", q_block, |tau| {
            let (rho, phi) = split(tau);
            q_by_products(&rho, &phi)
        });
    }

    #[test]
    fn inverse_block_closed_form_equals_the_product() {
        agree_to_rounding("inverse block", inv_q_block, block_by_product);
    }

    #[test]
    fn fused_between_and_left_minus_match_their_definitions() {
        let x = Se3::<f64>::exp(&[1.0, -2.0, 0.5, 0.3, -1.2, 2.0]);
        let y = Se3::<f64>::exp(&[-3.0, 0.2, 4.0, 2.9, 0.1, -0.4]);
        let a = x.between(&y).params();
        let b = x.inverse().compose(&y).params();
        let c = x.minus_left(&y);
        let d = x.compose(&y.inverse()).log();
        for i in 0..7 {
            assert!((a[i] - b[i]).abs() < 1e-14, "between {a:?} {b:?}");
        }
        for i in 0..6 {
            assert!((c[i] - d[i]).abs() < 1e-13, "minus_left {c:?} {d:?}");
        }
    }

    #[test]
    fn inverse_jacobian_inverts_the_jacobian() {
        for tau in [
            [0.3, -1.2, 2.0, 0.5, -0.7, 1.1],
            [5.0, 1.0, -3.0, -2.9, 0.4, 0.1],
        ] {
            let j = Se3::<f64>::right_jacobian(&tau);
            let ji = Se3::<f64>::right_jacobian_inv(&tau);
            for i in 0..6 {
                for k in 0..6 {
                    let s: f64 = (0..6).map(|m| j[i * 6 + m] * ji[m * 6 + k]).sum();
                    let want = if i == k { 1.0 } else { 0.0 };
                    assert!((s - want).abs() < 1e-13, "{tau:?} [{i}][{k}] {s}");
                }
            }
        }
    }
}
