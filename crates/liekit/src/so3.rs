//! SO(3), the rotations of 3-space, stored as unit quaternions `[x, y, z, w]`.
//!
//! Formulas (seed equation numbers in brackets, corrected as in its errata):
//!
//! * hat `[ω]×` (eq. 6): `[[0, −ω₃, ω₂], [ω₃, 0, −ω₁], [−ω₂, ω₁, 0]]`.
//! * exp (eqs. 8–10, Rodrigues): `Exp(θ u) = I + sin θ [u]× + (1 − cos θ)[u]×²`;
//!   as a quaternion `q = [sin(θ/2) u, cos(θ/2)]`, with the series of
//!   [`crate::series::half_angle_coeffs`] below `EPSILON^(1/4)`.
//! * log (eqs. 12–14, corrected): not by arccos of the trace, which loses
//!   accuracy near 0 and π, but from the quaternion: `θ = 2 atan2(‖v‖, |w|)`,
//!   `ω = sign(w) θ v / ‖v‖`; the principal value, `θ ∈ [0, π]`.

use crate::lie::{check_rotation_block, LieGroup};
use crate::mat::{eye3, flat3, lincomb3, mul3, neg3};
use crate::quat::{self, Mat3, Quat};
use crate::real::{norm, Real};
use crate::series;

/// `Exp(ω)` as a unit quaternion `[x, y, z, w]`.
///
/// `q = [sin(θ/2)/θ · ω, cos(θ/2)]`, `θ = ‖ω‖` (computed without overflow or
/// underflow). Exact at θ = 0 and for subnormal θ by the series.
///
/// ```
/// let q = liekit::so3::exp(&[0.0f64, 0.0, std::f64::consts::PI]);
/// assert!((q[2] - 1.0).abs() < 1e-15 && q[3].abs() < 1e-15);
/// ```
#[inline(always)]
pub fn exp<T: Real>(w: &[T; 3]) -> Quat<T> {
    let theta = norm(w);
    if !theta.is_finite() {
        return exp_huge(w);
    }
    let (c, k) = series::half_angle_coeffs(theta);
    [k * w[0], k * w[1], k * w[2], c]
}

/// `Exp(ω)` for finite components whose norm overflows: `[sin(θ/2) u, cos(θ/2)]`
/// from `ω/2` (finite norm). NaN input stays NaN.
#[cold]
fn exp_huge<T: Real>(w: &[T; 3]) -> Quat<T> {
    let (u, _, h) = series::axis_angle_robust(w);
    let (s, c) = h.sin_cos();
    [s * u[0], s * u[1], s * u[2], c]
}

/// `Log(q)`: the rotation vector `θ u` of a unit quaternion, `θ ∈ [0, π]`.
///
/// `θ = 2 atan2(‖v‖, |w|)` and `ω = sign(w) θ / ‖v‖ · v`, by the series of
/// [`crate::series::atan_ratio`] for small `‖v‖`. At θ = π exactly (w = 0) the
/// sign of the stored quaternion picks one of the two equally valid answers.
///
/// ```
/// let w = liekit::so3::log(&liekit::so3::exp(&[1e-9f64, 2e-9, -3e-9]));
/// assert!((w[2] + 3e-9).abs() < 1e-24);
/// ```
#[inline(always)]
pub fn log<T: Real>(q: &Quat<T>) -> [T; 3] {
    let v = [q[0], q[1], q[2]];
    let n = norm(&v);
    let w = q[3];
    let f = series::atan_ratio(n, w.abs());
    let f = if w < T::ZERO { -f } else { f };
    [f * v[0], f * v[1], f * v[2]]
}

/// `(ω, D)`: `ω = Log(q)` and the coefficient `D = (1 − x cot x)/θ²`
/// (`x = θ/2`) of `[ω]×²` in `J_r⁻¹(ω)` and SE(3)'s `V(ω)⁻¹`, taken from the
/// quaternion instead of two sines: `sin x = ‖v‖/‖q‖`, `cos x = |w|/‖q‖`,
/// `sin(x/2) = sin x / √(2(1 + cos x))` (no cancellation), in the
/// cancellation-free form of [`series::inv_left_jacobian_coeff`], whose
/// series serves θ below `EPSILON^(1/4)`.
#[inline(always)]
pub fn log_with_inv_coeff<T: Real>(q: &Quat<T>) -> ([T; 3], T) {
    let w = log(q);
    let theta = norm(&w);
    if theta < T::EPS_POW_QUARTER || theta > series::large_angle() {
        return (w, series::inv_left_jacobian_coeff(theta));
    }
    let r = norm(q);
    let s = norm(&[q[0], q[1], q[2]]) / r;
    let c = q[3].abs() / r;
    let sh = s / (T::TWO * (T::ONE + c)).sqrt();
    let x = theta * T::HALF;
    let num = T::TWO * x * sh * sh - x * x * x * series::x_minus_sin_over_cube(x);
    (w, num / (s * theta * theta))
}

/// Rotation angle `θ = 2 atan2(‖v‖, |w|) ∈ [0, π]` of a unit quaternion.
#[inline(always)]
pub fn magnitude<T: Real>(q: &Quat<T>) -> T {
    T::TWO * norm(&[q[0], q[1], q[2]]).atan2(q[3].abs())
}

/// Unit axis and angle `θ ∈ [0, π]` of a unit quaternion: `u = sign(w) v / ‖v‖`,
/// `θ = 2 atan2(‖v‖, |w|)`. The identity has no axis; `[1, 0, 0]` is returned.
#[inline(always)]
pub fn to_axis_angle<T: Real>(q: &Quat<T>) -> ([T; 3], T) {
    let v = [q[0], q[1], q[2]];
    let n = norm(&v);
    if n == T::ZERO {
        return ([T::ONE, T::ZERO, T::ZERO], T::ZERO);
    }
    let s = if q[3] < T::ZERO { -T::ONE } else { T::ONE };
    let u = if n < T::SQRT_MIN_POSITIVE {
        [s * (v[0] / n), s * (v[1] / n), s * (v[2] / n)]
    } else {
        let k = s / n;
        [k * v[0], k * v[1], k * v[2]]
    };
    (u, T::TWO * n.atan2(q[3].abs()))
}

/// Quaternion of a rotation by `angle` about axis number `axis` (0 = x, 1 = y,
/// 2 = z): the elemental rotations of eqs. 1–3.
#[inline(always)]
pub fn elemental<T: Real>(axis: usize, angle: T) -> Quat<T> {
    let (s, c) = (angle * T::HALF).sin_cos();
    let mut q = [T::ZERO, T::ZERO, T::ZERO, c];
    q[axis] = s;
    q
}

/// Quaternion of a rotation by `angle` about a unit `axis`.
#[inline(always)]
pub fn from_axis_angle<T: Real>(axis: &[T; 3], angle: T) -> Quat<T> {
    let (s, c) = (angle * T::HALF).sin_cos();
    [s * axis[0], s * axis[1], s * axis[2], c]
}

/// The skew-symmetric matrix `[ω]×` (eq. 6), so that `[ω]× p = ω × p`.
#[inline(always)]
pub fn hat<T: Real>(w: &[T; 3]) -> Mat3<T> {
    let z = T::ZERO;
    [[z, -w[2], w[1]], [w[2], z, -w[0]], [-w[1], w[0], z]]
}

/// The coordinates of the skew part of `m`: `½[m₂₁ − m₁₂, m₀₂ − m₂₀, m₁₀ − m₀₁]`
/// (equal to `ω` when `m = [ω]×`; the inverse of [`hat`]).
#[inline(always)]
pub fn vee<T: Real>(m: &Mat3<T>) -> [T; 3] {
    [
        half_diff(m[2][1], m[1][2]),
        half_diff(m[0][2], m[2][0]),
        half_diff(m[1][0], m[0][1]),
    ]
}

/// `(a − b)/2`, exact for `b = −a` (so `vee(hat(ω)) = ω` bit for bit), also
/// where `a − b` would overflow (then as `a/2 − b/2`).
#[inline(always)]
pub fn half_diff<T: Real>(a: T, b: T) -> T {
    let d = a - b;
    if d.is_finite() {
        d * T::HALF
    } else {
        a * T::HALF - b * T::HALF
    }
}

/// The right Jacobian of SO(3) (Solà et al., eq. 143):
/// `J_r(ω) = I − B [ω]× + C [ω]×²`, `B = (1 − cos θ)/θ²`, `C = (θ − sin θ)/θ³`,
/// both evaluated without cancellation ([`series::one_minus_cos_over_sq`],
/// [`series::x_minus_sin_over_cube`]). `J_l(ω) = J_r(−ω)` is SE(3)'s `V`.
#[inline(always)]
pub fn right_jacobian<T: Real>(w: &[T; 3]) -> Mat3<T> {
    let theta = norm(w);
    if theta > series::large_angle() {
        return right_jacobian_large(w);
    }
    let (b, c) = v_coeffs(theta);
    right_jacobian_with(w, b, c)
}

/// `I − B [ω]× + C [ω]×²` for the coefficients `(B, C)` of [`v_coeffs`]
/// ([`right_jacobian`] below [`series::large_angle`]).
#[inline(always)]
pub fn right_jacobian_with<T: Real>(w: &[T; 3], b: T, c: T) -> Mat3<T> {
    let k = hat(w);
    let k2 = mul3(&k, &k);
    lincomb3(&[(T::ONE, &eye3()), (-b, &k), (c, &k2)])
}

/// The coefficients `(B, C)` of SO(3)'s left Jacobian, which is SE(3)'s `V`:
/// `V(ω) = J_l(ω) = I + B [ω]× + C [ω]×²`, `B = (1 − cos θ)/θ²`,
/// `C = (θ − sin θ)/θ³` (without cancellation; for θ ≤ [`series::large_angle`]).
/// Shared by [`right_jacobian`] (`J_r(ω) = V(−ω)`) and SE(3)'s `V ρ`.
#[inline(always)]
pub fn v_coeffs<T: Real>(theta: T) -> (T, T) {
    (
        series::one_minus_cos_over_sq(theta),
        series::x_minus_sin_over_cube(theta),
    )
}

/// [`v_coeffs`] times `θ` and `θ²`, for the unit axis `u`:
/// `V = I + ((1 − cos θ)/θ) [u]× + (1 − sin θ/θ) [u]×²`, used above
/// [`series::large_angle`] (where `θ²` may overflow); `(0, 1)` for an infinite θ.
#[inline]
pub fn v_coeffs_unit<T: Real>(theta: T) -> (T, T) {
    if theta.is_finite() {
        ((T::ONE - theta.cos()) / theta, T::ONE - theta.sin() / theta)
    } else {
        (T::ZERO, T::ONE)
    }
}

/// The inverse right Jacobian of SO(3) (Solà et al., eq. 144):
/// `J_r⁻¹(ω) = I + ½ [ω]× + D [ω]×²`, `D = (1 − (θ/2)cot(θ/2))/θ²`
/// ([`series::inv_left_jacobian_coeff`]).
///
/// At θ = 2π (and 4π, …) `J_r` is singular and `D` has a pole; for any
/// `θ ≤ π` (every principal log) the result is finite. Beyond 2π the formula
/// is evaluated as written (finite except at the poles, where it is ±inf).
#[inline(always)]
pub fn right_jacobian_inv<T: Real>(w: &[T; 3]) -> Mat3<T> {
    let theta = norm(w);
    if theta > series::large_angle() {
        return right_jacobian_inv_large(w);
    }
    let d = series::inv_left_jacobian_coeff(theta);
    let k = hat(w);
    let k2 = mul3(&k, &k);
    lincomb3(&[(T::ONE, &eye3()), (T::HALF, &k), (d, &k2)])
}

/// `I + a [u]× + b [u]×²` for a unit axis `u` (`[u]×² = u uᵀ − I`), entry by
/// entry, a zero entry of `[u]×` or `[u]×²` contributing exactly zero even when
/// `a` or `b` is infinite (so an overflowing coefficient gives ±∞, never NaN).
#[inline]
pub(crate) fn eye_plus_axis_terms<T: Real>(u: &[T; 3], a: T, b: T) -> Mat3<T> {
    let term = |c: T, m: T| if m == T::ZERO { T::ZERO } else { c * m };
    let k = hat(u);
    let mut out = eye3();
    for i in 0..3 {
        for j in 0..3 {
            let k2 = u[i] * u[j] - if i == j { T::ONE } else { T::ZERO };
            out[i][j] += term(a, k[i][j]) + term(b, k2);
        }
    }
    out
}

/// [`right_jacobian`] above [`series::large_angle`] (or for a norm that
/// overflows): `I − ((1 − cos θ)/θ) [u]× + (1 − sin θ/θ) [u]×²` with the unit
/// axis `u`, so `[ω]×²` (of size θ², which may overflow) is never formed.
#[cold]
fn right_jacobian_large<T: Real>(w: &[T; 3]) -> Mat3<T> {
    let (u, theta, _) = series::axis_angle_robust(w);
    let (b, c) = v_coeffs_unit(theta);
    eye_plus_axis_terms(&u, -b, c)
}

/// [`right_jacobian_inv`] above [`series::large_angle`]:
/// `I + (θ/2) [u]× + (1 − (θ/2) cot(θ/2)) [u]×²` with the unit axis `u`.
#[cold]
fn right_jacobian_inv_large<T: Real>(w: &[T; 3]) -> Mat3<T> {
    let (u, _, h) = series::axis_angle_robust(w);
    let (s, c) = h.sin_cos();
    eye_plus_axis_terms(&u, h, T::ONE - h * c / s)
}

/// An element of SO(3): a rotation, held as a unit quaternion `[x, y, z, w]`.
///
/// ```
/// use liekit::{LieGroup, So3};
/// let a = So3::<f64>::exp(&[0.1, 0.2, 0.3]);
/// let b = So3::rz(1.0);
/// let p = a.compose(&b).act(&[1.0, 0.0, 0.0]);
/// let q = a.act(&b.act(&[1.0, 0.0, 0.0]));
/// assert!((p[0] - q[0]).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct So3<T: Real> {
    q: Quat<T>,
}

impl<T: Real> So3<T> {
    /// From a quaternion `[x, y, z, w]` of any non-zero finite norm (normalized).
    pub fn from_quat(q: &[T; 4]) -> Option<Self> {
        quat::normalize(q).map(|q| So3 { q })
    }

    /// From a quaternion already of unit norm (not checked).
    pub fn from_unit_quat_unchecked(q: Quat<T>) -> Self {
        So3 { q }
    }

    /// The stored unit quaternion `[x, y, z, w]`.
    pub fn quat(&self) -> Quat<T> {
        self.q
    }

    /// From a rotation matrix, projected to the nearest rotation if slightly off
    /// (no validation: see [`So3::from_matrix_checked`]).
    pub fn from_matrix_nearest(m: &Mat3<T>) -> Self {
        So3 {
            q: quat::from_matrix_nearest(m),
        }
    }

    /// The 3×3 rotation matrix.
    pub fn matrix(&self) -> Mat3<T> {
        quat::to_matrix(&self.q)
    }

    /// Rotation about x (eq. 1).
    pub fn rx(angle: T) -> Self {
        So3 {
            q: elemental(0, angle),
        }
    }
    /// Rotation about y (eq. 2).
    pub fn ry(angle: T) -> Self {
        So3 {
            q: elemental(1, angle),
        }
    }
    /// Rotation about z (eq. 3).
    pub fn rz(angle: T) -> Self {
        So3 {
            q: elemental(2, angle),
        }
    }

    /// Rotation angle in `[0, π]`.
    pub fn magnitude(&self) -> T {
        magnitude(&self.q)
    }
}

impl<T: Real> So3<T> {
    /// From a rotation matrix, validated: finite, `det > 0`, `max |RᵀR − I| ≤ 0.1`,
    /// then projected onto the nearest rotation.
    pub fn from_matrix_checked(m: &Mat3<T>) -> Result<Self, &'static str> {
        let finite = m.iter().flatten().all(|x| x.is_finite());
        let err = quat::orthogonality_error(m);
        check_rotation_block(quat::det3(m), err, finite)?;
        Ok(So3 {
            q: quat::from_matrix_nearest_known(m, err),
        })
    }
}

#[inline(always)]
fn flat<T: Real>(m: &Mat3<T>) -> [T; 9] {
    [
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    ]
}

#[inline(always)]
fn nested<T: Real>(m: &[T; 9]) -> Mat3<T> {
    [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]]
}

impl<T: Real> LieGroup for So3<T> {
    type Scalar = T;
    type Params = [T; 4];
    type Tangent = [T; 3];
    type Point = [T; 3];
    type Matrix = [T; 9];
    type Jacobian = [T; 9];
    type ActJacobian = [T; 9];
    type PointJacobian = [T; 9];
    type ActPrepared = (quat::Quat<T>, [[T; 3]; 3]);
    const DOF: usize = 3;
    const PARAMS: usize = 4;
    const MATRIX_DIM: usize = 3;
    const POINT_DIM: usize = 3;

    #[inline]
    fn identity() -> Self {
        So3 {
            q: quat::identity(),
        }
    }
    #[inline]
    fn exp(tau: &[T; 3]) -> Self {
        So3 { q: exp(tau) }
    }
    /// `−q` when `z`'s scalar part is negative (then `Exp(Log(z)) = −z`).
    #[inline(always)]
    fn on_log_sheet(&self, z: &Self) -> Self {
        if z.q[3] < T::ZERO {
            So3 {
                q: self.q.map(|x| -x),
            }
        } else {
            *self
        }
    }
    #[inline]
    fn log(&self) -> [T; 3] {
        log(&self.q)
    }
    fn from_matrix_many(m: &[T], out: &mut [T]) -> Result<(), (usize, &'static str)> {
        crate::simd::so3::from_matrix_many(m, out)
    }
    fn from_params_many(p: &[T], out: &mut [T]) -> Result<(), (usize, &'static str)> {
        crate::simd::so3::from_params_many(p, out)
    }
    fn to_matrix_many(x: &[T], out: &mut [T]) {
        crate::simd::so3::to_matrix_many(x, out)
    }
    fn right_jacobian_many(tau: &[T], out: &mut [T]) -> bool {
        crate::simd::so3::right_jacobian_many(tau, out)
    }
    fn act_many(x: &[T], p: &[T], out: &mut [T]) {
        crate::simd::so3::act_many(x, p, out)
    }
    fn compose_many(a: &[T], b: &[T], out: &mut [T]) {
        crate::simd::so3::compose_many(a, b, out)
    }
    fn exp_many(tau: &[T], out: &mut [T]) -> bool {
        crate::simd::so3::exp_many(tau, out)
    }
    fn log_many(x: &[T], out: &mut [T]) {
        crate::simd::so3::log_many(x, out)
    }
    #[inline(always)]
    fn compose(&self, other: &Self) -> Self {
        So3 {
            q: quat::compose(&self.q, &other.q),
        }
    }
    #[inline(always)]
    fn inverse(&self) -> Self {
        So3 {
            q: quat::conj(&self.q),
        }
    }
    #[inline(always)]
    fn act(&self, p: &[T; 3]) -> [T; 3] {
        quat::rotate(&self.q, p)
    }
    /// The quaternion and `quat::rotation_matrix_for_act` of it.
    #[inline(always)]
    fn act_prepare(&self) -> Self::ActPrepared {
        (self.q, quat::rotation_matrix_for_act(&self.q))
    }
    #[inline(always)]
    fn act_prepared((q, m): &Self::ActPrepared, p: &[T; 3]) -> [T; 3] {
        quat::rotate_with(q, m, p)
    }
    /// Four points a step (AVX2, float64): [`crate::simd::mat3_apply`], with
    /// `rotate_with`'s rescaled product where a product is not finite.
    fn act_prepared_many(prep: &Self::ActPrepared, shift: Option<&[T; 3]>, p: &[T], out: &mut [T]) {
        let slow = |x: &[T; 3]| {
            let y = Self::act_prepared(prep, x);
            match shift {
                Some(s) => [y[0] + s[0], y[1] + s[1], y[2] + s[2]],
                None => y,
            }
        };
        crate::simd::mat3_apply(&prep.1, shift, p, out, &slow)
    }
    #[inline(always)]
    fn params(&self) -> [T; 4] {
        self.q
    }
    #[inline(always)]
    fn from_params_unchecked(p: &[T; 4]) -> Self {
        So3 { q: *p }
    }
    #[inline]
    fn from_params(p: &[T; 4]) -> Result<Self, &'static str> {
        if !p.iter().all(|x| x.is_finite()) {
            return Err("has a NaN or infinite entry");
        }
        quat::normalize(p).map(|q| So3 { q }).ok_or("has zero norm")
    }
    #[inline(always)]
    fn to_matrix(&self) -> [T; 9] {
        flat(&quat::to_matrix(&self.q))
    }
    #[inline]
    fn from_matrix(m: &[T; 9]) -> Result<Self, &'static str> {
        Self::from_matrix_checked(&nested(m))
    }
    #[inline]
    fn from_matrix_unchecked(m: &[T; 9]) -> Self {
        So3 {
            q: quat::from_matrix(&nested(m)),
        }
    }
    #[inline]
    fn hat(tau: &[T; 3]) -> [T; 9] {
        flat(&hat(tau))
    }
    #[inline]
    fn vee(m: &[T; 9]) -> [T; 3] {
        vee(&nested(m))
    }
    /// `Ad(R) = R`.
    #[inline(always)]
    fn adjoint(&self) -> [T; 9] {
        self.to_matrix()
    }
    /// `ad(ω) = [ω]×`.
    #[inline]
    fn ad(tau: &[T; 3]) -> [T; 9] {
        flat3(&hat(tau))
    }
    #[inline]
    fn right_jacobian(tau: &[T; 3]) -> [T; 9] {
        flat3(&right_jacobian(tau))
    }
    #[inline]
    fn right_jacobian_inv(tau: &[T; 3]) -> [T; 9] {
        flat3(&right_jacobian_inv(tau))
    }
    /// `(ω, J_r⁻¹(ω))` with `ω = Log(q)`, `J_r⁻¹ = I + ½[ω]× + D[ω]×²`, the
    /// coefficient `D` from the quaternion ([`log_with_inv_coeff`]).
    #[inline]
    fn log_jac(&self) -> ([T; 3], [T; 9]) {
        let (w, d) = log_with_inv_coeff(&self.q);
        if norm(&w) > series::large_angle() {
            return (w, flat3(&right_jacobian_inv(&w)));
        }
        let k = hat(&w);
        let k2 = mul3(&k, &k);
        (
            w,
            flat3(&lincomb3(&[(T::ONE, &eye3()), (T::HALF, &k), (d, &k2)])),
        )
    }
    /// `J_l⁻¹(ω) = J_r⁻¹(−ω) = J_r⁻¹(ω)ᵀ` (`[−ω]× = [ω]×ᵀ`): one matrix, transposed.
    #[inline]
    fn right_left_jacobian_inv(tau: &[T; 3]) -> ([T; 9], [T; 9]) {
        let j = right_jacobian_inv(tau);
        let t = crate::mat::transpose3(&j);
        (flat3(&j), flat3(&t))
    }
    /// `∂(R p)/∂R = −R [p]×` (Solà et al., App. B), `∂(R p)/∂p = R`.
    #[inline]
    fn act_jacobians(&self, p: &[T; 3]) -> ([T; 9], [T; 9]) {
        let r = self.matrix();
        (flat3(&neg3(&mul3(&r, &hat(p)))), flat3(&r))
    }
}
