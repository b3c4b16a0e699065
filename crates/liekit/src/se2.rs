//! SE(2), rigid motions of the plane: [`Se`] over an [`So2`] rotation, stored
//! `[cos θ, sin θ, tx, ty]`; tangent `[ρx, ρy, θ]` (translation first). The
//! group operations are written once in [`crate::se`]; this file holds the
//! blocks SO(2) supplies for them:
//!
//! * exp: `R = Exp(θ)`, `t = V(θ) ρ` with
//!   `V = [[A, −B], [B, A]]`, `A = sin θ/θ`, `B = (1 − cos θ)/θ`
//!   (Solà et al., "A micro Lie theory", App. C). `B` is evaluated as
//!   `sin(θ/2) sinc(θ/2)`, without cancellation.
//! * log: `θ = atan2(s, c)`, `ρ = V⁻¹ t` with
//!   `V⁻¹ = [[α, β], [−β, α]]`, `α = (θ/2) cot(θ/2)`, `β = θ/2`.

use crate::real::Real;
use crate::se::{Se, SeRotation};
use crate::series;
use crate::so2::So2;

/// SE(2): [`Se`] over [`So2`] (parameters `[cos θ, sin θ, tx, ty]`, tangent
/// `[ρx, ρy, θ]`, 3×3 matrices).
///
/// ```
/// use liekit::{LieGroup, Se2};
/// let x = Se2::<f64>::from_xy_theta(1.0, 2.0, std::f64::consts::FRAC_PI_2);
/// let p = x.act(&[1.0, 0.0]);
/// assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 3.0).abs() < 1e-15);
/// ```
pub type Se2<T> = Se<So2<T>>;

impl<T: Real> Se<So2<T>> {
    /// From `x, y, θ`.
    pub fn from_xy_theta(x: T, y: T, theta: T) -> Self {
        Se::from_rotation_translation(So2::from_angle(theta), [x, y])
    }
}

/// The blocks SO(2) supplies for SE(2) (Solà et al., App. C).
impl<T: Real> SeRotation for So2<T> {
    type SeParams = [T; 4];
    type SeTangent = [T; 3];
    type SeMatrix = [T; 9];
    type SeJacobian = [T; 9];
    type SeActJacobian = [T; 6];
    const ZERO_NORM_ERROR: &'static str = "has a rotation part (cos, sin) of zero norm";

    /// `V ρ = [A ρ₁ − B ρ₂, B ρ₁ + A ρ₂]`, `A = sin θ/θ`, `B = (1 − cos θ)/θ`.
    #[inline(always)]
    fn v_times(phi: &[T; 1], rho: &[T; 2]) -> [T; 2] {
        let (a, b) = v_coeffs(phi[0]);
        [a * rho[0] - b * rho[1], b * rho[0] + a * rho[1]]
    }
    /// `V⁻¹ t = [α x + β y, −β x + α y]`, `α = (θ/2) cot(θ/2)`, `β = θ/2`.
    #[inline(always)]
    fn v_inv_times(phi: &[T; 1], t: &[T; 2]) -> [T; 2] {
        let th = phi[0];
        let alpha = series::half_cot_half(th);
        let beta = th * T::HALF;
        let [x, y] = *t;
        if !(x.is_finite() && y.is_finite()) {
            // an overflowed translation: zero coefficients contribute zero
            use crate::real::mul0;
            return [
                mul0(alpha, x) + mul0(beta, y),
                mul0(-beta, x) + mul0(alpha, y),
            ];
        }
        [alpha * x + beta * y, -beta * x + alpha * y]
    }
    /// `([[A, B], [−B, A]], b, 1)` with `V = [[A, −B], [B, A]]` and
    /// `b = [ρ₁(θ − sin θ) − ρ₂(1 − cos θ), ρ₁(1 − cos θ) + ρ₂(θ − sin θ)]/θ²`.
    #[inline(always)]
    fn jr_blocks(rho: &[T; 2], phi: &[T; 1]) -> ([T; 4], [T; 2], [T; 1]) {
        let (a, c, b) = se2_jr_parts(rho, phi[0]);
        ([a, c, -c, a], b, [T::ONE])
    }
    /// `([[α, −θ/2], [θ/2, α]], −A⁻¹ b, 1)`, `α = (θ/2) cot(θ/2)`; finite for |θ| < 2π.
    #[inline(always)]
    fn jr_inv_blocks(rho: &[T; 2], phi: &[T; 1]) -> ([T; 4], [T; 2], [T; 1]) {
        let (_, _, b) = se2_jr_parts(rho, phi[0]);
        let th = phi[0];
        let al = series::half_cot_half(th);
        let be = th * T::HALF;
        // a zero entry of b contributes exactly zero, also where α overflows
        // (θ near the float maximum): no ∞ · 0 = NaN
        let m = |c: T, v: T| if v == T::ZERO { T::ZERO } else { c * v };
        let x = -(m(al, b[0]) - m(be, b[1]));
        let y = -(m(be, b[0]) + m(al, b[1]));
        ([al, -be, be, al], [x, y], [T::ONE])
    }
    /// `M(p) = [1]× p = [−p₁, p₀]ᵀ`.
    #[inline(always)]
    fn generator(p: &[T; 2]) -> [T; 2] {
        [-p[1], p[0]]
    }
}

/// The coefficients `(A, B) = (sin θ/θ, (1 − cos θ)/θ)` of SE(2)'s `V`,
/// without cancellation (`B = sin(θ/2) sinc(θ/2)`); shared by `V ρ` and the
/// right Jacobian (whose top-left block is `Vᵀ`).
#[inline(always)]
pub fn v_coeffs<T: Real>(theta: T) -> (T, T) {
    (series::sinc(theta), series::one_minus_cos_over(theta))
}

/// The pieces of SE(2)'s right Jacobian: `sin θ/θ`, `(1 − cos θ)/θ` and the
/// last column `b`.
#[inline(always)]
fn se2_jr_parts<T: Real>(rho: &[T; 2], th: T) -> (T, T, [T; 2]) {
    let (a, c) = v_coeffs(th);
    // (θ − sin θ)/θ² (divided twice above the series range: θ² may overflow)
    let s2 = if th.abs() < T::from_f64(series::SERIES_MAX) {
        th * series::x_minus_sin_over_cube(th)
    } else {
        (th - th.sin()) / th / th
    };
    let c2 = series::one_minus_cos_over_sq(th); // (1 − cos θ)/θ²
    let (r1, r2) = (rho[0], rho[1]);
    (a, c, [r1 * s2 - r2 * c2, r1 * c2 + r2 * s2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lie::LieGroup;

    #[test]
    fn fused_between_and_left_minus_match_their_definitions() {
        let x = Se2::<f64>::exp(&[1.0, -2.0, 2.5]);
        let y = Se2::<f64>::exp(&[-3.0, 0.2, -1.4]);
        let a = x.between(&y).params();
        let b = x.inverse().compose(&y).params();
        let c = x.minus_left(&y);
        let d = x.compose(&y.inverse()).log();
        for i in 0..4 {
            assert!((a[i] - b[i]).abs() < 1e-14, "between {a:?} {b:?}");
        }
        for i in 0..3 {
            assert!((c[i] - d[i]).abs() < 1e-13, "minus_left {c:?} {d:?}");
        }
    }
}
