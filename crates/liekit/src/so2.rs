//! SO(2), the rotations of the plane, stored as a unit complex number
//! `[cos θ, sin θ]`.
//!
//! * exp: `θ ↦ [cos θ, sin θ]`; log: `atan2(sin, cos) ∈ (−π, π]`.
//! * compose: complex product, then one Newton step to unit modulus.
//! * hat: `θ ↦ [[0, −θ], [θ, 0]]`.
//! * from_matrix: the nearest rotation (Frobenius) of a 2×2 `M` has angle
//!   `atan2(m₁₀ − m₀₁, m₀₀ + m₁₁)`: its parameters are that vector normalized.

use crate::lie::{check_rotation_block, LieGroup};
use crate::real::{norm, Real};

/// `[cos θ, sin θ]`.
#[inline(always)]
pub fn exp<T: Real>(theta: T) -> [T; 2] {
    let (s, c) = theta.sin_cos();
    [c, s]
}

/// `atan2(sin, cos)` in `(−π, π]`.
///
/// A rotation by exactly π (`sin = ±0`, `cos < 0`) is reported as `+π`: `atan2`
/// would give `−π` for `sin = −0`. (The float `−π` returned for a tiny negative
/// `sin` is kept: it stands for an angle above `−π`, as `π` rounds down.)
#[inline(always)]
pub fn log<T: Real>(z: &[T; 2]) -> T {
    if z[1] == T::ZERO && z[0] < T::ZERO {
        return T::PI;
    }
    z[1].atan2(z[0])
}

/// Complex product `a b`, renormalized by `(3 − |ab|²)/2`.
#[inline(always)]
pub fn compose<T: Real>(a: &[T; 2], b: &[T; 2]) -> [T; 2] {
    let c = a[0] * b[0] - a[1] * b[1];
    let s = a[1] * b[0] + a[0] * b[1];
    let f = (T::from_f64(3.0) - (c * c + s * s)) * T::HALF;
    [c * f, s * f]
}

/// Rotates a 2D point.
#[inline(always)]
pub fn rotate<T: Real>(z: &[T; 2], p: &[T; 2]) -> [T; 2] {
    let y = [z[0] * p[0] - z[1] * p[1], z[1] * p[0] + z[0] * p[1]];
    if y[0].is_nan() || y[1].is_nan() {
        return rotate_infinite(z, p);
    }
    y
}

/// [`rotate`] of a point with an infinite component (an overflowed
/// translation): zero factors contribute exactly zero, not `∞ · 0 = NaN`.
#[cold]
fn rotate_infinite<T: Real>(z: &[T; 2], p: &[T; 2]) -> [T; 2] {
    use crate::real::mul0;
    [
        mul0(z[0], p[0]) - mul0(z[1], p[1]),
        mul0(z[1], p[0]) + mul0(z[0], p[1]),
    ]
}

/// `[c, s]` scaled to unit modulus (rescaled norm); `None` if zero or not finite.
#[inline(always)]
pub fn normalize<T: Real>(z: &[T; 2]) -> Option<[T; 2]> {
    if !(z[0].is_finite() && z[1].is_finite()) {
        return None;
    }
    let m = z[0].abs().max(z[1].abs());
    if m == T::ZERO {
        return None;
    }
    let y = [z[0] / m, z[1] / m];
    let n = norm(&y);
    Some([y[0] / n, y[1] / n])
}

/// Rotation block checks shared with SE(2): `det`, `max |RᵀR − I|`.
#[inline(always)]
pub(crate) fn check_block<T: Real>(m: &[T; 4]) -> Result<(), &'static str> {
    let finite = m.iter().all(|x| x.is_finite());
    let det = m[0] * m[3] - m[1] * m[2];
    let e00 = m[0] * m[0] + m[2] * m[2] - T::ONE;
    let e11 = m[1] * m[1] + m[3] * m[3] - T::ONE;
    let e01 = m[0] * m[1] + m[2] * m[3];
    let err = e00.abs().max(e11.abs()).max(e01.abs());
    check_rotation_block(det, err, finite)
}

/// Nearest rotation of a 2×2 block `[m00, m01, m10, m11]`.
#[inline(always)]
pub(crate) fn nearest<T: Real>(m: &[T; 4]) -> [T; 2] {
    normalize(&[m[0] + m[3], m[2] - m[1]]).unwrap_or([T::ONE, T::ZERO])
}

/// An element of SO(2).
///
/// ```
/// use liekit::{LieGroup, So2};
/// let r = So2::<f64>::exp(&[std::f64::consts::FRAC_PI_2]);
/// let p = r.act(&[1.0, 0.0]);
/// assert!(p[0].abs() < 1e-15 && (p[1] - 1.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct So2<T: Real> {
    z: [T; 2],
}

impl<T: Real> So2<T> {
    /// The rotation by `theta` radians.
    pub fn from_angle(theta: T) -> Self {
        So2 { z: exp(theta) }
    }
    /// The angle in `(−π, π]`.
    pub fn angle(&self) -> T {
        log(&self.z)
    }
}

impl<T: Real> LieGroup for So2<T> {
    type Scalar = T;
    type Params = [T; 2];
    type Tangent = [T; 1];
    type Point = [T; 2];
    type Matrix = [T; 4];
    type Jacobian = [T; 1];
    type ActJacobian = [T; 2];
    type PointJacobian = [T; 4];
    type ActPrepared = [T; 2];
    const DOF: usize = 1;
    const PARAMS: usize = 2;
    const MATRIX_DIM: usize = 2;
    const POINT_DIM: usize = 2;

    #[inline]
    fn identity() -> Self {
        So2 {
            z: [T::ONE, T::ZERO],
        }
    }
    #[inline]
    fn exp(tau: &[T; 1]) -> Self {
        So2 { z: exp(tau[0]) }
    }
    #[inline]
    fn log(&self) -> [T; 1] {
        [log(&self.z)]
    }
    #[inline]
    fn compose(&self, other: &Self) -> Self {
        So2 {
            z: compose(&self.z, &other.z),
        }
    }
    #[inline]
    fn inverse(&self) -> Self {
        So2 {
            z: [self.z[0], -self.z[1]],
        }
    }
    #[inline]
    fn act(&self, p: &[T; 2]) -> [T; 2] {
        rotate(&self.z, p)
    }
    /// `[cos θ, sin θ]` itself (the rotation is that cheap).
    #[inline(always)]
    fn act_prepare(&self) -> [T; 2] {
        self.z
    }
    #[inline(always)]
    fn act_prepared(z: &[T; 2], p: &[T; 2]) -> [T; 2] {
        rotate(z, p)
    }
    #[inline]
    fn params(&self) -> [T; 2] {
        self.z
    }
    #[inline]
    fn from_params_unchecked(p: &[T; 2]) -> Self {
        So2 { z: *p }
    }
    #[inline]
    fn from_params(p: &[T; 2]) -> Result<Self, &'static str> {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err("has a NaN or infinite entry");
        }
        normalize(p).map(|z| So2 { z }).ok_or("has zero norm")
    }
    #[inline]
    fn to_matrix(&self) -> [T; 4] {
        let [c, s] = self.z;
        [c, -s, s, c]
    }
    #[inline]
    fn from_matrix(m: &[T; 4]) -> Result<Self, &'static str> {
        check_block(m)?;
        Ok(So2 { z: nearest(m) })
    }
    #[inline]
    fn from_matrix_unchecked(m: &[T; 4]) -> Self {
        So2 { z: nearest(m) }
    }
    #[inline]
    fn hat(tau: &[T; 1]) -> [T; 4] {
        [T::ZERO, -tau[0], tau[0], T::ZERO]
    }
    #[inline]
    fn vee(m: &[T; 4]) -> [T; 1] {
        [crate::so3::half_diff(m[2], m[1])]
    }
    /// SO(2) is commutative: `Ad = 1`.
    #[inline]
    fn adjoint(&self) -> [T; 1] {
        [T::ONE]
    }
    /// `ad = 0`.
    #[inline]
    fn ad(_tau: &[T; 1]) -> [T; 1] {
        [T::ZERO]
    }
    /// `J_r = 1` (Solà et al., App. A).
    #[inline]
    fn right_jacobian(_tau: &[T; 1]) -> [T; 1] {
        [T::ONE]
    }
    #[inline]
    fn right_jacobian_inv(_tau: &[T; 1]) -> [T; 1] {
        [T::ONE]
    }
    /// `∂(R p)/∂θ = R [1]× p` with `[1]× = [[0, −1], [1, 0]]` (Solà et al., App. A); `∂/∂p = R`.
    #[inline]
    fn act_jacobians(&self, p: &[T; 2]) -> ([T; 2], [T; 4]) {
        (rotate(&self.z, &[-p[1], p[0]]), self.to_matrix())
    }
}
