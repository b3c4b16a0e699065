//! SE(n) = SO(n) ⋉ ℝⁿ, written once over its rotation group: [`Se<R>`] is
//! SE(3) for `R = So3` ([`Se3`](crate::Se3)) and SE(2) for `R = So2`
//! ([`Se2`](crate::Se2)).
//!
//! An element is a rotation `R` and a translation `t`, stored as the
//! rotation's parameters followed by `t`; it acts as `p ↦ R p + t`; its matrix
//! is `[[R, t], [0, 1]]`; its tangent is `τ = [ρ, φ]` (translation part first,
//! as Sophus, manif and jaxlie). Everything is derived from the rotation
//! group's own operations plus the blocks it supplies through [`SeRotation`]
//! (Solà et al., "A micro Lie theory", 2018, App. C for SE(2), App. D for SE(3)):
//!
//! | operation | formula |
//! |---|---|
//! | exp | `(Exp(φ), V(φ) ρ)` |
//! | log | `φ = Log(R)`, `ρ = V(φ)⁻¹ t` |
//! | compose | `(R₁R₂, t₁ + R₁t₂)`; inverse `(Rᵀ, −Rᵀt)` |
//! | between | `(R₁ᵀR₂, R₁ᵀ(t₂ − t₁))`: translations subtracted before the one rotation |
//! | adjoint | `[[R, −M(t) Ad_R], [0, Ad_R]]` |
//! | ad | `[[φ^, −M(ρ)], [0, ad(φ)]]` |
//! | right Jacobian | `[[Vᵀ, Q], [0, J_r(φ)]]`, `Q` supplied by the rotation group |
//! | act Jacobians | `[R, ∂(R p)/∂R]`, `R` |
//!
//! where `M(p)` is the rotation group's generator matrix, `φ^ p = M(p) φ`
//! (SO(3): `−[p]×`; SO(2): `[−p₁, p₀]ᵀ`). Adding a rigid-motion group over a
//! new rotation group (or a Sim(3)-like group) means implementing
//! [`SeRotation`] for it: `V ρ`, `V⁻¹ t`, the Jacobian blocks and `M`.

use crate::lie::{check_homogeneous_row, Array, LieGroup};
use crate::real::Real;

/// What a rotation group supplies for its rigid-motion group [`Se<R>`].
///
/// Matrices are flattened row-major: `PointJacobian` is `n × n`,
/// `ActJacobian` is `n × dof` (`n` the point dimension, `dof` the rotation's).
pub trait SeRotation: LieGroup {
    /// `[rotation params…, t…]`.
    type SeParams: Array<Self::Scalar>;
    /// `[ρ…, φ…]`.
    type SeTangent: Array<Self::Scalar>;
    /// `(n + 1) × (n + 1)`.
    type SeMatrix: Array<Self::Scalar>;
    /// `(n + dof) × (n + dof)`.
    type SeJacobian: Array<Self::Scalar>;
    /// `n × (n + dof)`.
    type SeActJacobian: Array<Self::Scalar>;
    /// The error of a zero-norm rotation part, naming the rotation's
    /// parameters: `"has a rotation part (qx, qy, qz, qw) of zero norm"`.
    const ZERO_NORM_ERROR: &'static str;

    /// `V(φ) ρ`: the translation of `Exp([ρ, φ])`.
    fn v_times(phi: &Self::Tangent, rho: &Self::Point) -> Self::Point;
    /// `V(φ)⁻¹ t`: the `ρ` of `Log`.
    fn v_inv_times(phi: &Self::Tangent, t: &Self::Point) -> Self::Point;
    /// The blocks of the right Jacobian `[[A, B], [0, C]]` of `[ρ, φ]`:
    /// `A = V(φ)ᵀ` (`n × n`), `B` (`n × dof`), `C = J_r(φ)` (`dof × dof`).
    fn jr_blocks(
        rho: &Self::Point,
        phi: &Self::Tangent,
    ) -> (Self::PointJacobian, Self::ActJacobian, Self::Jacobian);
    /// The same blocks of the inverse right Jacobian `[[A⁻¹, −A⁻¹BC⁻¹], [0, C⁻¹]]`.
    fn jr_inv_blocks(
        rho: &Self::Point,
        phi: &Self::Tangent,
    ) -> (Self::PointJacobian, Self::ActJacobian, Self::Jacobian);
    /// `M(p)` (`n × dof`) with `φ^ p = M(p) φ`.
    fn generator(p: &Self::Point) -> Self::ActJacobian;
    /// `(Exp(φ), V(φ) ρ, jr_blocks(ρ, φ))`: the exponential with its right
    /// Jacobian, sharing what they can (the default computes each); with
    /// `left`, the blocks of the left Jacobian `J_l(τ) = J_r(−τ)`.
    #[allow(clippy::type_complexity)]
    #[inline]
    fn exp_jr(
        rho: &Self::Point,
        phi: &Self::Tangent,
        left: bool,
    ) -> (
        Self,
        Self::Point,
        (Self::PointJacobian, Self::ActJacobian, Self::Jacobian),
    ) {
        let blocks = if left {
            Self::jr_blocks(&crate::lie::negated(rho), &crate::lie::negated(phi))
        } else {
            Self::jr_blocks(rho, phi)
        };
        (Self::exp(phi), Self::v_times(phi, rho), blocks)
    }
    /// [`LieGroup::exp_many`] of [`Se<Self>`]: the loop by default; SO(3)
    /// runs a vectorized kernel ([`crate::simd::se3::exp_many`]).
    fn se_exp_many(tau: &[Self::Scalar], out: &mut [Self::Scalar]) -> bool {
        crate::lie::exp_many_each::<Se<Self>>(tau, out)
    }
    /// [`LieGroup::act_many`] of [`Se<Self>`]: the loop by default; SO(3)
    /// runs a vectorized kernel ([`crate::simd::se3::act_many`]).
    fn se_act_many(x: &[Self::Scalar], p: &[Self::Scalar], out: &mut [Self::Scalar]) {
        crate::lie::act_many_each::<Se<Self>>(x, p, out)
    }
    /// [`LieGroup::log_many`] of [`Se<Self>`] likewise
    /// ([`crate::simd::se3::log_many`] for SO(3)).
    fn se_log_many(x: &[Self::Scalar], out: &mut [Self::Scalar]) {
        crate::lie::log_many_each::<Se<Self>>(x, out)
    }
    /// `(Log(R), V(φ)⁻¹ t)`: SE(n)'s `Log`; the default computes `V⁻¹` from `φ`.
    #[inline]
    fn log_v_inv(&self, t: &Self::Point) -> (Self::Tangent, Self::Point) {
        let phi = self.log();
        (phi, Self::v_inv_times(&phi, t))
    }
    /// `(φ, ρ, jr_inv_blocks(ρ, φ))`: SE(n)'s `Log` with its inverse right
    /// Jacobian, sharing what they can (the default computes each).
    #[allow(clippy::type_complexity)]
    #[inline]
    fn log_jr_inv(
        &self,
        t: &Self::Point,
    ) -> (
        Self::Tangent,
        Self::Point,
        (Self::PointJacobian, Self::ActJacobian, Self::Jacobian),
    ) {
        let (phi, rho) = self.log_v_inv(t);
        let blocks = Self::jr_inv_blocks(&rho, &phi);
        (phi, rho, blocks)
    }
    /// The blocks `(R⁻¹, R⁻¹ M(t), Ad_R⁻¹)` of `Ad(X⁻¹)` for `X = (R, t)`
    /// (see `Se::adjoint_inv`); SO(3) forms them from one matrix.
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn adjoint_inv_blocks(
        &self,
        t: &Self::Point,
    ) -> (Self::Matrix, Self::ActJacobian, Self::Jacobian) {
        let ri = self.inverse();
        let rm = ri.to_matrix();
        let m = Self::generator(t);
        (rm, point_mul::<Self>(&rm, &m, |a, b| a * b), ri.adjoint())
    }
    /// The rotation's matrix, its adjoint `Ad_R` and the adjoint's top-right
    /// block `−M(t) Ad_R` of SE(n) at this rotation and the translation `t`
    /// (SO(3) forms `[t]× R` from the one matrix).
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn adjoint_blocks(&self, t: &Self::Point) -> (Self::Matrix, Self::ActJacobian, Self::Jacobian) {
        let ad_r = self.adjoint();
        let m = crate::lie::negated(&Self::generator(t));
        (
            self.to_matrix(),
            rect_mul::<Self>(&m, &ad_r, |a, b| a * b),
            ad_r,
        )
    }
    /// [`jr_inv_blocks`](SeRotation::jr_inv_blocks) at `(ρ, φ)` and at
    /// `(−ρ, −φ)` (the inverse right and left Jacobians), sharing what they
    /// can: the default computes both.
    #[allow(clippy::type_complexity)]
    #[inline]
    fn jr_inv_blocks_pair(
        rho: &Self::Point,
        phi: &Self::Tangent,
    ) -> (
        (Self::PointJacobian, Self::ActJacobian, Self::Jacobian),
        (Self::PointJacobian, Self::ActJacobian, Self::Jacobian),
    ) {
        (
            Self::jr_inv_blocks(rho, phi),
            Self::jr_inv_blocks(&crate::lie::negated(rho), &crate::lie::negated(phi)),
        )
    }
}

/// An element of SE(n) over the rotation group `R`: a rotation and a
/// translation.
///
/// ```
/// use liekit::{LieGroup, Se3, So3};
/// let x = Se3::from_rotation_translation(So3::rz(std::f64::consts::FRAC_PI_2), [1.0, 0.0, 0.0]);
/// let p = x.act(&[1.0, 0.0, 0.0]);
/// assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 1.0).abs() < 1e-15);
/// let back = Se3::exp(&x.log());
/// assert!((back.translation()[0] - 1.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy)]
pub struct Se<R: SeRotation> {
    r: R,
    t: R::Point,
}

impl<R: SeRotation + core::fmt::Debug> core::fmt::Debug for Se<R> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Se")
            .field("r", &self.r)
            .field("t", &self.t)
            .finish()
    }
}

impl<R: SeRotation + PartialEq> PartialEq for Se<R> {
    fn eq(&self, other: &Self) -> bool {
        self.r == other.r && self.t == other.t
    }
}

impl<R: SeRotation> Se<R> {
    /// From a rotation and a translation.
    pub fn from_rotation_translation(r: R, t: R::Point) -> Self {
        Se { r, t }
    }
    /// The rotation part.
    pub fn rotation(&self) -> R {
        self.r
    }
    /// The translation part.
    pub fn translation(&self) -> R::Point {
        self.t
    }
}

/// `a + b` or `a − b` entry by entry.
#[inline(always)]
fn add<T: Real, A: Array<T>>(a: &A, b: &A, sign: T) -> A {
    let mut c = *a;
    for (x, y) in c.as_mut().iter_mut().zip(b.as_ref()) {
        *x = if sign > T::ZERO { *x + *y } else { *x - *y };
    }
    c
}

/// `dst = src`, element by element (a plain loop the vectorizer sees
/// through, unlike a `memcpy` of a slice).
#[inline(always)]
fn copy<T: Copy>(dst: &mut [T], src: &[T]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = *s;
    }
}

/// Writes the `rows × cols` row-major `block` into the `n`-column row-major
/// `out` at (`r0`, `c0`).
#[inline(always)]
fn put<T: Real>(out: &mut [T], n: usize, r0: usize, c0: usize, block: &[T], cols: usize) {
    let rows = block.len() / cols;
    for i in 0..rows {
        for j in 0..cols {
            out[(r0 + i) * n + c0 + j] = block[i * cols + j];
        }
    }
}

/// The `[[A, B], [0, C]]` Jacobian of the blocks `(A, B, C)`.
#[inline(always)]
fn assemble<R: SeRotation>(
    (a, b, c): (R::PointJacobian, R::ActJacobian, R::Jacobian),
) -> R::SeJacobian {
    let (n, d) = (R::POINT_DIM, R::DOF);
    let mut out = R::SeJacobian::zeroed();
    let o = out.as_mut();
    put(o, n + d, 0, 0, a.as_ref(), n);
    put(o, n + d, 0, n, b.as_ref(), d);
    put(o, n + d, n, n, c.as_ref(), d);
    out
}
impl<R: SeRotation> Se<R> {
    #[inline(always)]
    fn split(tau: &R::SeTangent) -> (R::Point, R::Tangent) {
        let s = tau.as_ref();
        (
            R::Point::copy_from(s),
            R::Tangent::copy_from(&s[R::POINT_DIM..]),
        )
    }
    #[inline(always)]
    fn join(rho: &R::Point, phi: &R::Tangent) -> R::SeTangent {
        let mut tau = R::SeTangent::zeroed();
        let o = tau.as_mut();
        copy(&mut o[..R::POINT_DIM], rho.as_ref());
        copy(&mut o[R::POINT_DIM..], phi.as_ref());
        tau
    }
    /// The rotation block and the translation column of a homogeneous matrix.
    #[inline(always)]
    fn blocks(m: &R::SeMatrix) -> (R::Matrix, R::Point) {
        let n = R::POINT_DIM;
        let m = m.as_ref();
        let mut r = R::Matrix::zeroed();
        let mut t = R::Point::zeroed();
        for i in 0..n {
            copy(
                &mut r.as_mut()[i * n..(i + 1) * n],
                &m[i * (n + 1)..i * (n + 1) + n],
            );
            t.as_mut()[i] = m[i * (n + 1) + n];
        }
        (r, t)
    }
}

impl<R: SeRotation> LieGroup for Se<R> {
    type Scalar = R::Scalar;
    type Params = R::SeParams;
    type Tangent = R::SeTangent;
    type Point = R::Point;
    type Matrix = R::SeMatrix;
    type Jacobian = R::SeJacobian;
    type ActJacobian = R::SeActJacobian;
    type PointJacobian = R::PointJacobian;
    type ActPrepared = (R::ActPrepared, R::Point);
    const DOF: usize = R::POINT_DIM + R::DOF;
    const PARAMS: usize = R::PARAMS + R::POINT_DIM;
    const MATRIX_DIM: usize = R::POINT_DIM + 1;
    const POINT_DIM: usize = R::POINT_DIM;

    #[inline(always)]
    fn identity() -> Self {
        Se {
            r: R::identity(),
            t: R::Point::zeroed(),
        }
    }
    #[inline]
    fn exp(tau: &R::SeTangent) -> Self {
        let (rho, phi) = Self::split(tau);
        Se {
            r: R::exp(&phi),
            t: R::v_times(&phi, &rho),
        }
    }
    #[inline]
    fn log(&self) -> R::SeTangent {
        let (phi, rho) = self.r.log_v_inv(&self.t);
        Self::join(&rho, &phi)
    }
    /// [`SeRotation::se_exp_many`] (vectorized for SE(3)).
    fn exp_many(tau: &[R::Scalar], out: &mut [R::Scalar]) -> bool {
        R::se_exp_many(tau, out)
    }
    /// [`SeRotation::se_act_many`] (vectorized for SE(3)).
    fn act_many(x: &[R::Scalar], p: &[R::Scalar], out: &mut [R::Scalar]) {
        R::se_act_many(x, p, out)
    }
    /// [`SeRotation::se_log_many`] (vectorized for SE(3)).
    fn log_many(x: &[R::Scalar], out: &mut [R::Scalar]) {
        R::se_log_many(x, out)
    }
    #[inline(always)]
    fn compose(&self, other: &Self) -> Self {
        Se {
            r: self.r.compose(&other.r),
            t: add(&self.t, &self.r.act(&other.t), R::Scalar::ONE),
        }
    }
    #[inline(always)]
    fn inverse(&self) -> Self {
        let ri = self.r.inverse();
        Se {
            r: ri,
            t: crate::lie::negated(&ri.act(&self.t)),
        }
    }
    #[inline(always)]
    fn act(&self, p: &R::Point) -> R::Point {
        add(&self.r.act(p), &self.t, R::Scalar::ONE)
    }
    /// The rotation's prepared action and the translation.
    #[inline(always)]
    fn act_prepare(&self) -> Self::ActPrepared {
        (self.r.act_prepare(), self.t)
    }
    #[inline(always)]
    fn act_prepared((r, t): &Self::ActPrepared, p: &R::Point) -> R::Point {
        add(&R::act_prepared(r, p), t, R::Scalar::ONE)
    }
    /// The rotation's kernel with the translation as its shift (`R p + t`,
    /// the bits of [`act_prepared`](LieGroup::act_prepared)).
    fn act_prepared_many(
        (r, t): &Self::ActPrepared,
        shift: Option<&R::Point>,
        p: &[R::Scalar],
        out: &mut [R::Scalar],
    ) {
        match shift {
            None => R::act_prepared_many(r, Some(t), p, out),
            Some(s) => {
                R::act_prepared_many(r, Some(t), p, out);
                for (o, v) in out
                    .chunks_exact_mut(R::POINT_DIM)
                    .zip(core::iter::repeat(s))
                {
                    for (a, b) in o.iter_mut().zip(v.as_ref()) {
                        *a += *b;
                    }
                }
            }
        }
    }
    /// `X⁻¹ Y = (R_Xᵀ R_Y, R_Xᵀ (t_Y − t_X))`: the translations are subtracted
    /// first (one rounding, relative to the difference) and rotated once,
    /// instead of `inverse` then `compose` (two rotations whose errors, of the
    /// size of `t_X` and `t_Y`, add up where the translations nearly cancel).
    ///
    /// Where `t_Y − t_X` overflows (translations near the float maximum of
    /// opposite signs), the unfused `X⁻¹ ∘ Y`, whose terms stay finite.
    /// The rotation part on `z`'s rotation's sheet ([`LieGroup::on_log_sheet`]).
    #[inline(always)]
    fn on_log_sheet(&self, z: &Self) -> Self {
        Se {
            r: self.r.on_log_sheet(&z.r),
            t: self.t,
        }
    }
    #[inline(always)]
    fn between(&self, other: &Self) -> Self {
        let ri = self.r.inverse();
        let d = add(&other.t, &self.t, -R::Scalar::ONE);
        if !d.as_ref().iter().all(|x| x.is_finite()) {
            return self.inverse().compose(other);
        }
        Se {
            r: ri.compose(&other.r),
            t: ri.act(&d),
        }
    }
    /// `Log(X Y⁻¹)` with `X Y⁻¹ = (R, t_X − R t_Y)`, `R = R_X R_Yᵀ`: one rotation.
    /// Where `t_X − R t_Y` overflows, the same at half the translations
    /// (`Log` is linear in the translation: `ρ = V⁻¹ t`), `ρ` doubled: `±∞`
    /// only where the exact `ρ` overflows.
    #[inline]
    fn minus_left(&self, other: &Self) -> R::SeTangent {
        let r = self.r.compose(&other.r.inverse());
        let rt = r.act(&other.t);
        let t = add(&self.t, &rt, -R::Scalar::ONE);
        if !t.as_ref().iter().all(|x| x.is_finite()) {
            let (x, y) = (self.halved(), other.halved());
            return Self::doubled_rho(x.minus_left(&y));
        }
        Se { r, t }.log()
    }
    /// `Log(Y⁻¹ X)`; where `t_X − t_Y` overflows, the same at half the
    /// translations, `ρ` doubled (as [`minus_left`](LieGroup::minus_left)).
    #[inline]
    fn minus_right(&self, other: &Self) -> R::SeTangent {
        let d = add(&self.t, &other.t, -R::Scalar::ONE);
        if !d.as_ref().iter().all(|x| x.is_finite()) {
            let (x, y) = (self.halved(), other.halved());
            return Self::doubled_rho(x.minus_right(&y));
        }
        other.between(self).log()
    }
    #[inline(always)]
    fn params(&self) -> R::SeParams {
        let (r, t) = (self.r.params(), self.t);
        R::SeParams::from_fn(|i| {
            if i < R::PARAMS {
                r.as_ref()[i]
            } else {
                t.as_ref()[i - R::PARAMS]
            }
        })
    }
    #[inline(always)]
    fn from_params_unchecked(p: &R::SeParams) -> Self {
        let s = p.as_ref();
        Se {
            r: R::from_params_unchecked(&R::Params::from_fn(|i| s[i])),
            t: R::Point::from_fn(|i| s[R::PARAMS + i]),
        }
    }
    #[inline]
    fn from_params(p: &R::SeParams) -> Result<Self, &'static str> {
        let s = p.as_ref();
        if !s.iter().all(|x| x.is_finite()) {
            return Err("has a NaN or infinite entry");
        }
        let r = R::from_params(&R::Params::copy_from(s)).map_err(|_| R::ZERO_NORM_ERROR)?;
        Ok(Se {
            r,
            t: R::Point::copy_from(&s[R::PARAMS..]),
        })
    }
    #[inline(always)]
    fn to_matrix(&self) -> R::SeMatrix {
        Self::homogeneous(&self.r.to_matrix(), &self.t, R::Scalar::ONE)
    }
    #[inline]
    fn from_matrix(m: &R::SeMatrix) -> Result<Self, &'static str> {
        if !m.as_ref().iter().all(|x| x.is_finite()) {
            return Err("has a NaN or infinite entry");
        }
        let (rb, t) = Self::blocks(m);
        let r = R::from_matrix(&rb)?;
        let n = R::POINT_DIM;
        check_homogeneous_row(&m.as_ref()[n * (n + 1)..])?;
        Ok(Se { r, t })
    }
    #[inline]
    fn from_matrix_unchecked(m: &R::SeMatrix) -> Self {
        let (rb, t) = Self::blocks(m);
        Se {
            r: R::from_matrix_unchecked(&rb),
            t,
        }
    }
    /// `[[φ^, ρ], [0, 0]]`.
    #[inline]
    fn hat(tau: &R::SeTangent) -> R::SeMatrix {
        let (rho, phi) = Self::split(tau);
        Self::homogeneous(&R::hat(&phi), &rho, R::Scalar::ZERO)
    }
    #[inline]
    fn vee(m: &R::SeMatrix) -> R::SeTangent {
        let (rb, t) = Self::blocks(m);
        Self::join(&t, &R::vee(&rb))
    }
    /// `Ad = [[R, −M(t) Ad_R], [0, Ad_R]]` (Solà et al., App. C, D: SE(3)
    /// `[[R, [t]× R], [0, R]]`, SE(2) `[[R, −[1]× t], [0, 1]]`).
    #[inline(always)]
    fn adjoint(&self) -> R::SeJacobian {
        if !self.t.as_ref().iter().all(|x| x.is_finite()) {
            return self.adjoint_overflowed();
        }
        let (rm, top, ad_r) = self.r.adjoint_blocks(&self.t);
        assemble::<R>((R::PointJacobian::copy_from(rm.as_ref()), top, ad_r))
    }
    /// `Ad(X⁻¹) = [[R⁻¹, R⁻¹ M(t)], [0, Ad_R⁻¹]]`, from `X` directly (the
    /// top-right block of `Ad` at `(R⁻¹, −R⁻¹t)` is `M(R⁻¹t) Ad_{R⁻¹} = R⁻¹ M(t)`
    /// by the equivariance `M(R p) = R M(p) Ad_R⁻¹`): no rotated translation.
    #[inline(always)]
    fn adjoint_inv(&self) -> R::SeJacobian {
        if !self.t.as_ref().iter().all(|x| x.is_finite()) {
            return self.adjoint_inv_overflowed();
        }
        let (rm, top, ad) = self.r.adjoint_inv_blocks(&self.t);
        assemble::<R>((R::PointJacobian::copy_from(rm.as_ref()), top, ad))
    }
    /// `[[A₁, B₁], [0, C₁]] [[A₂, B₂], [0, C₂]] = [[A₁A₂, A₁B₂ + B₁C₂], [0, C₁C₂]]`:
    /// adjoints and Jacobians of SE(n) are block upper triangular, so the
    /// zero block is not multiplied.
    #[inline]
    fn jac_mul(a: &R::SeJacobian, b: &R::SeJacobian) -> R::SeJacobian {
        let (n, d) = (R::POINT_DIM, R::DOF);
        let w = n + d;
        let (a, b) = (a.as_ref(), b.as_ref());
        let mut c = R::SeJacobian::zeroed();
        for i in 0..w {
            // row i of a is zero in columns < n when i ≥ n
            let k0 = if i < n { 0 } else { n };
            for j in 0..w {
                // column j of b is zero in rows ≥ n when j < n
                let k1 = if j < n { n } else { w };
                if k0 >= k1 {
                    continue;
                }
                let mut s = a[i * w + k0] * b[k0 * w + j];
                for k in k0 + 1..k1 {
                    s += a[i * w + k] * b[k * w + j];
                }
                c.as_mut()[i * w + j] = s;
            }
        }
        c
    }
    /// `ad([ρ, φ]) = [[φ^, −M(ρ)], [0, ad(φ)]]`.
    #[inline]
    fn ad(tau: &R::SeTangent) -> R::SeJacobian {
        let (rho, phi) = Self::split(tau);
        let h = R::hat(&phi);
        assemble::<R>((
            R::PointJacobian::copy_from(h.as_ref()),
            crate::lie::negated(&R::generator(&rho)),
            R::ad(&phi),
        ))
    }
    /// `J_r = [[V(φ)ᵀ, Q], [0, J_r(φ)]]` with the rotation group's blocks
    /// (SE(3): `Q = Q(−ρ, −φ)`, Barfoot's block).
    #[inline]
    fn right_jacobian(tau: &R::SeTangent) -> R::SeJacobian {
        let (rho, phi) = Self::split(tau);
        assemble::<R>(R::jr_blocks(&rho, &phi))
    }
    /// `J_r⁻¹ = [[V(φ)⁻ᵀ, −V⁻ᵀ Q J_r(φ)⁻¹], [0, J_r(φ)⁻¹]]`, the top-right block
    /// in the rotation group's closed form.
    #[inline]
    fn right_jacobian_inv(tau: &R::SeTangent) -> R::SeJacobian {
        let (rho, phi) = Self::split(tau);
        assemble::<R>(R::jr_inv_blocks(&rho, &phi))
    }
    /// `(Log(X), J_r⁻¹)` from [`SeRotation::log_jr_inv`].
    #[inline]
    fn log_jac(&self) -> (R::SeTangent, R::SeJacobian) {
        let (phi, rho, blocks) = self.r.log_jr_inv(&self.t);
        (Self::join(&rho, &phi), assemble::<R>(blocks))
    }
    /// `(Z, −Ad(Z⁻¹), I)` for `Z = X⁻¹ Y`, with `Z⁻¹ = Y⁻¹ X` formed from the
    /// inputs (the fused [`between`](LieGroup::between) again), so the
    /// Jacobian does not wait for `Z`.
    #[inline]
    fn between_jac(&self, other: &Self) -> (Self, R::SeJacobian, R::SeJacobian) {
        let z = self.between(other);
        let zi = other.between(self);
        (
            z,
            crate::lie::negated(&zi.adjoint()),
            crate::lie::identity_jacobian::<Self>(),
        )
    }
    /// `(Exp(τ), J_r(τ))` from [`SeRotation::exp_jr`].
    #[inline]
    fn exp_jac(tau: &R::SeTangent) -> (Self, R::SeJacobian) {
        let (rho, phi) = Self::split(tau);
        let (r, t, blocks) = R::exp_jr(&rho, &phi, false);
        (Se { r, t }, assemble::<R>(blocks))
    }
    /// `(X ∘ Exp(τ), Ad(Exp(τ))⁻¹, J_r(τ))`, the exponential and its
    /// Jacobian from [`SeRotation::exp_jr`].
    #[inline]
    fn plus_right_jac(&self, tau: &R::SeTangent) -> (Self, R::SeJacobian, R::SeJacobian) {
        let (rho, phi) = Self::split(tau);
        let (r, t, blocks) = R::exp_jr(&rho, &phi, false);
        let e = Se { r, t };
        (self.compose(&e), e.adjoint_inv(), assemble::<R>(blocks))
    }
    /// `(Exp(τ) ∘ X, I, Ad(Y⁻¹) J_l(τ))`, the exponential and `J_l` from
    /// [`SeRotation::exp_jr`].
    #[inline]
    fn plus_left_jac(&self, tau: &R::SeTangent) -> (Self, R::SeJacobian, R::SeJacobian) {
        let (rho, phi) = Self::split(tau);
        let (r, t, blocks) = R::exp_jr(&rho, &phi, true);
        let y = Se { r, t }.compose(self);
        let j = Self::jac_mul(&y.adjoint_inv(), &assemble::<R>(blocks));
        (y, crate::lie::identity_jacobian::<Self>(), j)
    }
    /// `(J_r⁻¹(τ), J_l⁻¹(τ) = J_r⁻¹(−τ))` from
    /// [`SeRotation::jr_inv_blocks_pair`].
    #[inline]
    fn right_left_jacobian_inv(tau: &R::SeTangent) -> (R::SeJacobian, R::SeJacobian) {
        let (rho, phi) = Self::split(tau);
        let (r, l) = R::jr_inv_blocks_pair(&rho, &phi);
        (assemble::<R>(r), assemble::<R>(l))
    }
    /// `∂(R p + t)/∂X = [R, ∂(R p)/∂R]`; `∂/∂p = R`.
    #[inline]
    fn act_jacobians(&self, p: &R::Point) -> (R::SeActJacobian, R::PointJacobian) {
        let (jr, rm) = self.r.act_jacobians(p);
        let (n, d) = (R::POINT_DIM, R::DOF);
        let mut j = R::SeActJacobian::zeroed();
        let o = j.as_mut();
        put(o, n + d, 0, 0, rm.as_ref(), n);
        put(o, n + d, 0, n, jr.as_ref(), d);
        (j, rm)
    }
}

impl<R: SeRotation> Se<R> {
    /// [`adjoint_inv`](LieGroup::adjoint_inv) of an element whose
    /// translation overflowed to `±∞`: zero factors contribute exactly zero.
    #[cold]
    fn adjoint_inv_overflowed(&self) -> R::SeJacobian {
        let ri = self.r.inverse();
        let rm = ri.to_matrix();
        let m = R::generator(&self.t);
        let top = point_mul::<R>(&rm, &m, crate::real::mul0);
        assemble::<R>((R::PointJacobian::copy_from(rm.as_ref()), top, ri.adjoint()))
    }
    /// [`adjoint`](LieGroup::adjoint) of an element whose translation
    /// overflowed to `±∞`: zero factors contribute exactly zero (no `∞ · 0`).
    #[cold]
    fn adjoint_overflowed(&self) -> R::SeJacobian {
        let ad_r = self.r.adjoint();
        let m = crate::lie::negated(&R::generator(&self.t));
        let top = rect_mul::<R>(&m, &ad_r, crate::real::mul0);
        let rm = self.r.to_matrix();
        assemble::<R>((R::PointJacobian::copy_from(rm.as_ref()), top, ad_r))
    }
    /// The same rotation with half the translation (exact: a power of two).
    #[inline(always)]
    fn halved(&self) -> Self {
        let mut t = self.t;
        for x in t.as_mut() {
            *x *= R::Scalar::HALF;
        }
        Se { r: self.r, t }
    }
    /// `τ` with its translation part `ρ` doubled.
    #[inline(always)]
    fn doubled_rho(mut tau: R::SeTangent) -> R::SeTangent {
        for x in &mut tau.as_mut()[..R::POINT_DIM] {
            *x *= R::Scalar::TWO;
        }
        tau
    }
    /// `[[a, t], [0, …, corner]]` for an `n × n` block `a`.
    #[inline(always)]
    fn homogeneous(a: &R::Matrix, t: &R::Point, corner: R::Scalar) -> R::SeMatrix {
        let n = R::POINT_DIM;
        let mut m = R::SeMatrix::zeroed();
        let o = m.as_mut();
        for i in 0..n {
            copy(
                &mut o[i * (n + 1)..i * (n + 1) + n],
                &a.as_ref()[i * n..(i + 1) * n],
            );
            o[i * (n + 1) + n] = t.as_ref()[i];
        }
        o[(n + 1) * (n + 1) - 1] = corner;
        m
    }
}

/// `r m` for `r` `n × n` (a rotation matrix) and `m` `n × dof`.
#[inline(always)]
fn point_mul<R: SeRotation>(
    r: &R::Matrix,
    m: &R::ActJacobian,
    mul: impl Fn(R::Scalar, R::Scalar) -> R::Scalar,
) -> R::ActJacobian {
    crate::lie::mat_mul_rect(r.as_ref(), m.as_ref(), R::POINT_DIM, R::POINT_DIM, mul)
}

/// `m a` for `m` `n × dof` and `a` `dof × dof`.
#[inline(always)]
fn rect_mul<R: SeRotation>(
    m: &R::ActJacobian,
    a: &R::Jacobian,
    mul: impl Fn(R::Scalar, R::Scalar) -> R::Scalar,
) -> R::ActJacobian {
    crate::lie::mat_mul_rect(m.as_ref(), a.as_ref(), R::POINT_DIM, R::DOF, mul)
}
