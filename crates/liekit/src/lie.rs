//! The interface every group implements.
//!
//! A group supplies a small minimum (identity, exp, log, compose, inverse, act,
//! its parameter layout and its matrix representation); everything that can be
//! derived from those is written once here as a provided method, not per group
//! (after manif's `LieGroupBase` and sophus-rs' `IsLieGroupImpl`).
//!
//! Parameters, tangent vectors, points and matrices are plain arrays so batch
//! kernels can run over flat buffers: `Params = [T; PARAMS]`,
//! `Tangent = [T; DOF]`, `Point = [T; POINT_DIM]`, and `Matrix` is the
//! `MATRIX_DIM × MATRIX_DIM` matrix flattened row-major.
//!
//! | group | params | tangent | point | matrix |
//! |---|---|---|---|---|
//! | [`So2`](crate::So2) | `[cos θ, sin θ]` | `[θ]` | 2 | 2×2 |
//! | [`Se2`](crate::Se2) | `[cos θ, sin θ, tx, ty]` | `[ρx, ρy, θ]` | 2 | 3×3 |
//! | [`So3`](crate::So3) | `[qx, qy, qz, qw]` | `[ωx, ωy, ωz]` | 3 | 3×3 |
//! | [`Se3`](crate::Se3) | `[qx, qy, qz, qw, tx, ty, tz]` | `[ρ, φ]` | 3 | 4×4 |
//!
//! SE(n) tangents put the translation part first (Sophus, manif, jaxlie).

use crate::real::Real;

/// A fixed-size array of scalars: what parameters, tangents, points and
/// matrices are (`[T; N]` implements it), so generic code can index them.
pub trait Array<T>:
    Copy + AsRef<[T]> + AsMut<[T]> + PartialEq + core::fmt::Debug + Send + Sync
{
    /// The number of scalars.
    const LEN: usize;
    /// All zeros.
    fn zeroed() -> Self;
    /// The array a slice of exactly [`LEN`](Array::LEN) scalars is (panics
    /// on any other length).
    fn from_slice(s: &[T]) -> &Self;
    /// The array of `f(0), f(1), …` (as `core::array::from_fn`).
    fn from_fn(f: impl FnMut(usize) -> T) -> Self;
    /// Copies the array into `out` (exactly [`LEN`](Array::LEN) scalars):
    /// the batch loops' store, a plain fixed-size copy.
    fn write_to(&self, out: &mut [T]);
    /// A copy of the first [`LEN`](Array::LEN) scalars of `s`.
    #[inline(always)]
    fn copy_from(s: &[T]) -> Self {
        *Self::from_slice(&s[..Self::LEN])
    }
}

impl<T: Real, const N: usize> Array<T> for [T; N] {
    const LEN: usize = N;
    #[inline(always)]
    fn zeroed() -> Self {
        [T::ZERO; N]
    }
    #[inline(always)]
    fn from_slice(s: &[T]) -> &Self {
        s.try_into().expect("slice of the array's length")
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> T) -> Self {
        core::array::from_fn(f)
    }
    #[inline(always)]
    fn write_to(&self, out: &mut [T]) {
        let o: &mut [T; N] = out.try_into().expect("slice of the array's length");
        *o = *self;
    }
}

/// A matrix Lie group.
pub trait LieGroup: Copy + Sized {
    /// The scalar type, `f32` or `f64`.
    type Scalar: Real;
    /// Stored parameters, `[T; PARAMS]`.
    type Params: Array<Self::Scalar>;
    /// Tangent vector (Lie algebra coordinates), `[T; DOF]`.
    type Tangent: Array<Self::Scalar>;
    /// Point the group acts on, `[T; POINT_DIM]`.
    type Point: Array<Self::Scalar>;
    /// The matrix representation flattened row-major, `[T; MATRIX_DIM²]`.
    type Matrix: Array<Self::Scalar>;
    /// A `DOF × DOF` matrix flattened row-major (adjoints, Jacobians).
    type Jacobian: Array<Self::Scalar>;
    /// The `POINT_DIM × DOF` Jacobian of the action with respect to the element.
    type ActJacobian: Array<Self::Scalar>;
    /// A `POINT_DIM × POINT_DIM` matrix flattened row-major (the Jacobian of
    /// the action with respect to the point: the rotation matrix).
    type PointJacobian: Array<Self::Scalar>;
    /// What the action precomputes per element ([`act_prepare`](LieGroup::act_prepare)).
    type ActPrepared: Copy + Send + Sync;

    /// Dimension of the tangent space (degrees of freedom).
    const DOF: usize;
    /// Number of stored parameters.
    const PARAMS: usize;
    /// Size `n` of the `n × n` matrix representation.
    const MATRIX_DIM: usize;
    /// Dimension of the points the group acts on.
    const POINT_DIM: usize;

    /// The identity element.
    fn identity() -> Self;
    /// The exponential map `Exp: ℝ^DOF → G`.
    fn exp(tau: &Self::Tangent) -> Self;
    /// The logarithm map `Log: G → ℝ^DOF` (principal value).
    fn log(&self) -> Self::Tangent;
    /// [`exp`](LieGroup::exp) of many tangents stored one after the other
    /// (`tau.len() = DOF · n`) into their parameters (`out.len() = PARAMS ·
    /// n`). SO(3) runs a vectorized kernel ([`crate::simd::so3::exp_many`]),
    /// whose bits can differ from `exp`'s in the last place; the default is
    /// the loop. Returns whether every entry of `tau` was finite.
    fn exp_many(tau: &[Self::Scalar], out: &mut [Self::Scalar]) -> bool {
        exp_many_each::<Self>(tau, out)
    }
    /// [`right_jacobian`](LieGroup::right_jacobian) of many tangents into
    /// row-major matrices; whether every entry was finite. SO(3) runs a
    /// vectorized kernel ([`crate::simd::so3::right_jacobian_many`], bits
    /// that can differ in the last place); the default is the loop.
    fn right_jacobian_many(tau: &[Self::Scalar], out: &mut [Self::Scalar]) -> bool {
        let (d, j) = (Self::DOF, Self::Jacobian::LEN);
        for (t, o) in tau.chunks_exact(d).zip(out.chunks_exact_mut(j)) {
            o.copy_from_slice(Self::right_jacobian(Self::Tangent::from_slice(t)).as_ref());
        }
        crate::batch::first_non_finite(tau, d).is_none()
    }
    /// [`exp`](LieGroup::exp) of one tangent as [`exp_many`](LieGroup::exp_many)
    /// computes it: the bits a batch gives that element.
    fn exp_as_batch(tau: &Self::Tangent) -> Self {
        let mut p = Self::Params::zeroed();
        Self::exp_many(tau.as_ref(), p.as_mut());
        Self::from_params_unchecked(&p)
    }
    /// [`log`](LieGroup::log) as [`log_many`](LieGroup::log_many) computes it.
    fn log_as_batch(&self) -> Self::Tangent {
        let mut t = Self::Tangent::zeroed();
        Self::log_many(self.params().as_ref(), t.as_mut());
        t
    }
    /// [`log`](LieGroup::log) of many elements' parameters likewise
    /// ([`crate::simd::so3::log_many`] for SO(3)).
    fn log_many(x: &[Self::Scalar], out: &mut [Self::Scalar]) {
        log_many_each::<Self>(x, out)
    }
    /// Group product `self ∘ other`.
    fn compose(&self, other: &Self) -> Self;
    /// [`compose`](LieGroup::compose) of element-wise pairs (parameters one
    /// after the other, `a.len() = b.len() = out.len() = PARAMS · n`), with
    /// the bits of `compose`. SO(3) runs a vectorized kernel
    /// ([`crate::simd::so3::compose_many`]); the default is the loop.
    fn compose_many(a: &[Self::Scalar], b: &[Self::Scalar], out: &mut [Self::Scalar]) {
        compose_many_each::<Self>(a, b, out)
    }
    /// Group inverse.
    fn inverse(&self) -> Self;
    /// Group action on a point.
    fn act(&self, p: &Self::Point) -> Self::Point;
    /// What [`act`](LieGroup::act) computes once per element (SO(3): its
    /// rotation matrix), so one element acting on many points forms it once:
    /// `act_prepared(&x.act_prepare(), p)` has the bits of `x.act(p)`.
    fn act_prepare(&self) -> Self::ActPrepared;
    /// The action from [`act_prepare`](LieGroup::act_prepare)'s result.
    fn act_prepared(prep: &Self::ActPrepared, p: &Self::Point) -> Self::Point;
    /// [`act`](LieGroup::act) of many elements (parameters one after the
    /// other) each on its own point (`p.len() = out.len() = POINT_DIM · n`),
    /// with the bits of `act`. SO(3) runs a vectorized kernel
    /// ([`crate::simd::so3::act_many`]); the default is the loop.
    fn act_many(x: &[Self::Scalar], p: &[Self::Scalar], out: &mut [Self::Scalar]) {
        act_many_each::<Self>(x, p, out)
    }
    /// [`act_prepared`](LieGroup::act_prepared) on many points stored one
    /// after the other (`p.len() = out.len() = POINT_DIM · n`), each followed
    /// by `+ shift` when given: the same bits point by point. SO(3) and SE(3)
    /// run a vectorized kernel ([`crate::simd::mat3_apply`]); the default is
    /// the loop.
    fn act_prepared_many(
        prep: &Self::ActPrepared,
        shift: Option<&Self::Point>,
        p: &[Self::Scalar],
        out: &mut [Self::Scalar],
    ) {
        let d = Self::POINT_DIM;
        for (x, o) in p.chunks_exact(d).zip(out.chunks_exact_mut(d)) {
            let mut y = Self::act_prepared(prep, Self::Point::from_slice(x));
            if let Some(s) = shift {
                for (a, b) in y.as_mut().iter_mut().zip(s.as_ref()) {
                    *a += *b;
                }
            }
            o.copy_from_slice(y.as_ref());
        }
    }

    /// The stored parameters.
    fn params(&self) -> Self::Params;
    /// From parameters already normalized (not checked).
    fn from_params_unchecked(p: &Self::Params) -> Self;
    /// From parameters of any finite, non-degenerate scale (normalizing the
    /// rotation part); the error says what is wrong.
    fn from_params(p: &Self::Params) -> Result<Self, &'static str>;
    /// [`from_params`](LieGroup::from_params) of many parameter sets stored
    /// one after the other into their normalized parameters, stopping at the
    /// first error (its index among them, and why). SO(3) runs a vectorized
    /// kernel ([`crate::simd::so3::from_params_many`], the same bits); the
    /// default is the loop. After an error, `out` from the bad element on is
    /// unspecified (a kernel may have written its block).
    fn from_params_many(
        p: &[Self::Scalar],
        out: &mut [Self::Scalar],
    ) -> Result<(), (usize, &'static str)> {
        try_each::<Self, Self::Params>(p, out, Self::from_params)
    }
    /// The matrix representation.
    fn to_matrix(&self) -> Self::Matrix;
    /// [`to_matrix`](LieGroup::to_matrix) of many elements' parameters into
    /// their matrices, with its bits ([`crate::simd::so3::to_matrix_many`]
    /// for SO(3)); the default is the loop.
    fn to_matrix_many(x: &[Self::Scalar], out: &mut [Self::Scalar]) {
        to_matrix_many_each::<Self>(x, out)
    }
    /// From a matrix: validated (finite, det > 0, near orthogonal rotation block,
    /// exact homogeneous row) and projected onto the group.
    fn from_matrix(m: &Self::Matrix) -> Result<Self, &'static str>;
    /// From a matrix known to be on the group (no checks, no projection).
    fn from_matrix_unchecked(m: &Self::Matrix) -> Self;
    /// [`from_matrix`](LieGroup::from_matrix) of many matrices stored one
    /// after the other into their parameters, stopping at the first error
    /// (its index among them, and why). SO(3) runs a vectorized kernel
    /// ([`crate::simd::so3::from_matrix_many`], the same bits); the default
    /// is the loop. After an error, `out` from the bad element on is
    /// unspecified.
    fn from_matrix_many(
        m: &[Self::Scalar],
        out: &mut [Self::Scalar],
    ) -> Result<(), (usize, &'static str)> {
        try_each::<Self, Self::Matrix>(m, out, Self::from_matrix)
    }
    /// The Lie algebra matrix of a tangent vector (`τ^∧`).
    fn hat(tau: &Self::Tangent) -> Self::Matrix;
    /// The coordinates of a Lie algebra matrix (`W^∨`, the inverse of [`hat`](LieGroup::hat)).
    fn vee(m: &Self::Matrix) -> Self::Tangent;

    /// The adjoint `Ad(X)`: `X ∘ Exp(τ) = Exp(Ad(X) τ) ∘ X` (Solà et al. 2018, Sec. III).
    fn adjoint(&self) -> Self::Jacobian;
    /// The small adjoint `ad(τ)`, so that `ad(a) b` is the Lie bracket `[a, b]`
    /// (`ad(τ) = d/dt Ad(Exp(t τ))` at `t = 0`).
    fn ad(tau: &Self::Tangent) -> Self::Jacobian;
    /// The right Jacobian `J_r(τ)`: `Exp(τ + δ) ≈ Exp(τ) ∘ Exp(J_r(τ) δ)` (Solà et al. 2018, Sec. IV).
    fn right_jacobian(tau: &Self::Tangent) -> Self::Jacobian;
    /// The inverse right Jacobian `J_r⁻¹(τ)`:
    /// `Log(Exp(τ) ∘ Exp(δ)) ≈ τ + J_r⁻¹(τ) δ`. Singular where `J_r` is (rotation
    /// angle 2π, 4π, …).
    fn right_jacobian_inv(tau: &Self::Tangent) -> Self::Jacobian;
    /// Jacobians of `act` at `p`: with respect to the element (right
    /// perturbation, `POINT_DIM × DOF`) and to the point (`POINT_DIM × POINT_DIM`).
    fn act_jacobians(&self, p: &Self::Point) -> (Self::ActJacobian, Self::PointJacobian);

    /// The left Jacobian `J_l(τ) = J_r(−τ)`: `Exp(τ + δ) ≈ Exp(J_l(τ) δ) ∘ Exp(τ)`.
    #[inline]
    fn left_jacobian(tau: &Self::Tangent) -> Self::Jacobian {
        Self::right_jacobian(&negated(tau))
    }
    /// The inverse left Jacobian `J_l⁻¹(τ) = J_r⁻¹(−τ)`.
    #[inline]
    fn left_jacobian_inv(tau: &Self::Tangent) -> Self::Jacobian {
        Self::right_jacobian_inv(&negated(tau))
    }

    /// `self⁻¹ ∘ other`, the motion from `self` to `other`.
    #[inline]
    fn between(&self, other: &Self) -> Self {
        self.inverse().compose(other)
    }

    /// Right plus: `self ∘ Exp(τ)`.
    #[inline]
    fn plus_right(&self, tau: &Self::Tangent) -> Self {
        self.compose(&Self::exp(tau))
    }

    /// Left plus: `Exp(τ) ∘ self`.
    #[inline]
    fn plus_left(&self, tau: &Self::Tangent) -> Self {
        Self::exp(tau).compose(self)
    }

    /// Right minus: `Log(other⁻¹ ∘ self)`, so `other.plus_right(self.minus_right(other)) == self`.
    #[inline]
    fn minus_right(&self, other: &Self) -> Self::Tangent {
        other.between(self).log()
    }

    /// Left minus: `Log(self ∘ other⁻¹)`.
    #[inline]
    fn minus_left(&self, other: &Self) -> Self::Tangent {
        self.compose(&other.inverse()).log()
    }

    /// Geodesic interpolation `self ∘ Exp(t · Log(self⁻¹ ∘ other))`, i.e.
    /// `self ⊕ t (other ⊖ self)` with the right `⊕`/`⊖` of Solà et al. 2018
    /// (eqs. 25–26); for SO(3) Shoemake's slerp `q₁ (q₁⁻¹ q₂)ᵗ` (Shoemake
    /// 1985, "Animating rotation with quaternion curves", Sec. 3).
    ///
    /// `t = 0` is `self` bit for bit, `t = 1` is `other` to rounding; `t`
    /// outside `[0, 1]` extrapolates along the same geodesic. The principal
    /// `Log` (rotation angle in `[0, π]`; SO(3): the sign of `self⁻¹ ∘ other`
    /// with `w ≥ 0`) makes it the shortest path. `self⁻¹ ∘ other` is
    /// [`between`](LieGroup::between), which SE(n) computes with the
    /// translations subtracted first. Computed as
    /// `self ∘ Exp(t δ)` with `δ = Log(self⁻¹ ∘ other)` for `t ≤ ½` and, since
    /// `other = self ∘ Exp(δ)`, as `other ∘ Exp((t − 1) δ)` for `t > ½`
    /// ([`step_from`] and [`geodesic_step`]): each end is reached from the
    /// nearer endpoint, so `t = 1` is `other` itself (for SO(3), possibly
    /// its negated quaternion: see [`LieGroup::on_log_sheet`]) and the error
    /// near either end is that of a short step, not of a `Log`–`Exp` round
    /// trip of the whole geodesic (SE(3) at `t = 1`: 4.2 → ≤ 3 eps).
    ///
    /// ```
    /// use liekit::{LieGroup, So3};
    /// let a = So3::<f64>::exp(&[0.3, -0.2, 0.1]);
    /// let b = So3::<f64>::exp(&[-1.0, 2.0, 0.5]);
    /// assert_eq!(a.interpolate(&b, 0.0).params(), a.params());
    /// let c = a.interpolate(&b, 1.0).params();
    /// assert!(c.iter().zip(b.params()).all(|(x, y)| (x - y).abs() < 1e-15));
    /// // half way: the same angle to both ends
    /// let m = a.interpolate(&b, 0.5);
    /// let (da, db) = (a.between(&m).log(), m.between(&b).log());
    /// assert!(da.iter().zip(db).all(|(x, y)| (x - y).abs() < 1e-15));
    /// ```
    #[inline]
    fn interpolate(&self, other: &Self, t: Self::Scalar) -> Self {
        let z = self.between(other);
        interpolate_from(self, other, &z, &z.log(), t)
    }

    /// `self`, with its parameters on the same sheet as `Exp(Log(z))`'s.
    ///
    /// For groups whose parameters cover the group twice (unit quaternions:
    /// `q` and `−q` are one rotation), `Exp(Log(z))` has `−z`'s parameters
    /// when the principal `Log` picks the other sign (SO(3): `w < 0`). An
    /// element built from `z`'s endpoint is then negated here, so it has the
    /// parameters of the same element built through `Exp(Log(z))` (used by
    /// [`interpolate`](LieGroup::interpolate) for a sign-continuous path).
    /// Default: `*self` (one parameter vector per element).
    #[inline(always)]
    fn on_log_sheet(&self, z: &Self) -> Self {
        let _ = z;
        *self
    }

    // ------------------------------------------------------------------
    // Operations with their Jacobians (manif's optional outputs), all right
    // Jacobians: `J` of `f` at `X` is defined by
    // `f(X ∘ Exp(δ)) ≈ f(X) ∘ Exp(J δ)` (Solà et al. 2018, Sec. III-C, eq. 41),
    // with `⊕`/`⊖` on the tangent side for vector-valued `f`.

    /// `Ad(X⁻¹) = Ad(X)⁻¹`. SE(n) computes it without forming `X⁻¹`
    /// ([`crate::se::Se`]).
    #[inline]
    fn adjoint_inv(&self) -> Self::Jacobian {
        self.inverse().adjoint()
    }

    /// The product `a b` of two of the group's `DOF × DOF` adjoints or
    /// Jacobians (not of arbitrary matrices: SE(n) multiplies only the blocks
    /// that are not zero, as both are block upper triangular there).
    #[inline]
    fn jac_mul(a: &Self::Jacobian, b: &Self::Jacobian) -> Self::Jacobian {
        mat_mul::<Self::Scalar, Self::Jacobian>(a, b, Self::DOF)
    }

    /// `(J_r⁻¹(τ), J_l⁻¹(τ))` together. SO(3): `J_l⁻¹ = (J_r⁻¹)ᵀ`, one matrix.
    #[inline]
    fn right_left_jacobian_inv(tau: &Self::Tangent) -> (Self::Jacobian, Self::Jacobian) {
        (Self::right_jacobian_inv(tau), Self::left_jacobian_inv(tau))
    }

    /// `(X⁻¹, J)` with `J = ∂X⁻¹/∂X = −Ad(X)` (Solà et al., eq. 62).
    #[inline]
    fn inverse_jac(&self) -> (Self, Self::Jacobian) {
        (self.inverse(), negated(&self.adjoint()))
    }

    /// `(Exp(τ), J_r(τ))`: `Exp(τ + δ) ≈ Exp(τ) ∘ Exp(J_r(τ) δ)` (eq. 69).
    #[inline]
    fn exp_jac(tau: &Self::Tangent) -> (Self, Self::Jacobian) {
        (Self::exp(tau), Self::right_jacobian(tau))
    }

    /// `(τ, J_r⁻¹(τ))` with `τ = Log(X)`: `Log(X ∘ Exp(δ)) ≈ τ + J_r⁻¹(τ) δ` (eq. 71).
    #[inline]
    fn log_jac(&self) -> (Self::Tangent, Self::Jacobian) {
        let tau = self.log();
        (tau, Self::right_jacobian_inv(&tau))
    }

    /// `(Z, J_X, J_Y)` for `Z = X ∘ Y`: `J_X = Ad(Y⁻¹)`, `J_Y = I` (eqs. 64–65).
    #[inline]
    fn compose_jac(&self, other: &Self) -> (Self, Self::Jacobian, Self::Jacobian) {
        (
            self.compose(other),
            other.adjoint_inv(),
            identity_jacobian::<Self>(),
        )
    }

    /// `(Z, J_X, J_Y)` for `Z = X⁻¹ ∘ Y`: `J_X = −Ad(Z⁻¹)`, `J_Y = I` (from
    /// eqs. 62, 64, 65 by the chain rule).
    #[inline]
    fn between_jac(&self, other: &Self) -> (Self, Self::Jacobian, Self::Jacobian) {
        let z = self.between(other);
        (z, negated(&z.adjoint_inv()), identity_jacobian::<Self>())
    }

    /// `(Y, J_X, J_τ)` for `Y = X ∘ Exp(τ)`: `J_X = Ad(Exp(τ))⁻¹ = Ad(Exp(−τ))`,
    /// `J_τ = J_r(τ)` (eqs. 179–180).
    #[inline]
    fn plus_right_jac(&self, tau: &Self::Tangent) -> (Self, Self::Jacobian, Self::Jacobian) {
        let e = Self::exp(tau);
        (self.compose(&e), e.adjoint_inv(), Self::right_jacobian(tau))
    }

    /// `(Y, J_X, J_τ)` for `Y = Exp(τ) ∘ X`: `J_X = I`, `J_τ = Ad(Y⁻¹) J_l(τ)`
    /// (right perturbations of `X` and `Y`: `Exp(J_l δ) Y = Y Exp(Ad(Y⁻¹) J_l δ)`).
    #[inline]
    fn plus_left_jac(&self, tau: &Self::Tangent) -> (Self, Self::Jacobian, Self::Jacobian) {
        let y = Self::exp(tau).compose(self);
        let j = Self::jac_mul(&y.adjoint_inv(), &Self::left_jacobian(tau));
        (y, identity_jacobian::<Self>(), j)
    }

    /// `(τ, J_X, J_Y)` for `τ = Log(Y⁻¹ ∘ X)`: `J_X = J_r⁻¹(τ)`, `J_Y = −J_l⁻¹(τ)`
    /// (eqs. 181–182).
    #[inline]
    fn minus_right_jac(&self, other: &Self) -> (Self::Tangent, Self::Jacobian, Self::Jacobian) {
        let tau = self.minus_right(other);
        let (jr, jl) = Self::right_left_jacobian_inv(&tau);
        (tau, jr, negated(&jl))
    }

    /// `(τ, J_X, J_Y)` for `τ = Log(X ∘ Y⁻¹)`: `J_X = J_r⁻¹(τ) Ad(Y)`,
    /// `J_Y = −J_X` (`X Exp(δ) Y⁻¹ = Exp(τ) Exp(Ad(Y) δ)`).
    #[inline]
    fn minus_left_jac(&self, other: &Self) -> (Self::Tangent, Self::Jacobian, Self::Jacobian) {
        let tau = self.minus_left(other);
        let jx = Self::jac_mul(&Self::right_jacobian_inv(&tau), &other.adjoint());
        (tau, jx, negated(&jx))
    }

    /// `(X p, ∂(X p)/∂X, ∂(X p)/∂p)`: the action with [`act_jacobians`](LieGroup::act_jacobians).
    #[inline]
    fn act_jac(&self, p: &Self::Point) -> (Self::Point, Self::ActJacobian, Self::PointJacobian) {
        let (jx, jp) = self.act_jacobians(p);
        (self.act(p), jx, jp)
    }
}

/// The `DOF × DOF` identity.
#[inline(always)]
pub fn identity_jacobian<G: LieGroup>() -> G::Jacobian {
    let mut j = G::Jacobian::zeroed();
    for i in 0..G::DOF {
        j.as_mut()[i * G::DOF + i] = G::Scalar::ONE;
    }
    j
}

/// `a b` of two `n × n` matrices flattened row-major (each entry a
/// left-to-right sum).
#[inline(always)]
pub fn mat_mul<T: Real, J: Array<T>>(a: &J, b: &J, n: usize) -> J {
    mat_mul_rect(a.as_ref(), b.as_ref(), n, n, |x, y| x * y)
}

/// `a b` of a `rows × inner` and an `inner × (C::LEN / rows)` matrix,
/// flattened row-major, each entry the left-to-right sum of `mul(a_ik, b_kj)`
/// (`mul` is a plain product, or [`crate::real::mul0`] where a factor may be
/// infinite).
#[inline(always)]
pub fn mat_mul_rect<T: Real, C: Array<T>>(
    a: &[T],
    b: &[T],
    rows: usize,
    inner: usize,
    mul: impl Fn(T, T) -> T,
) -> C {
    let cols = C::LEN / rows;
    let mut c = C::zeroed();
    for i in 0..rows {
        for j in 0..cols {
            let mut s = mul(a[i * inner], b[j]);
            for k in 1..inner {
                s += mul(a[i * inner + k], b[k * cols + j]);
            }
            c.as_mut()[i * cols + j] = s;
        }
    }
    c
}

/// `−a` for any array.
#[inline(always)]
pub fn negated<T: Real, A: Array<T>>(a: &A) -> A {
    let mut b = *a;
    for x in b.as_mut() {
        *x = -*x;
    }
    b
}

/// `Exp(t δ)`, the step of [`LieGroup::interpolate`] along the tangent `δ`:
/// exactly the identity for `t = 0` (whatever `δ`, also an overflowed one).
#[inline(always)]
pub fn geodesic_step<G: LieGroup>(delta: &G::Tangent, t: G::Scalar) -> G {
    if t == G::Scalar::ZERO {
        return G::identity();
    }
    let mut v = *delta;
    for x in v.as_mut() {
        *x *= t;
    }
    G::exp(&v)
}

/// [`LieGroup::interpolate`] from its parts: `a ∘ Exp(t δ)` for `t ≤ ½`, else
/// `b ∘ Exp((t − 1) δ)` on the sheet of `Exp(δ)` (`z = a⁻¹ ∘ b`, `δ = Log z`).
/// `t − 1` is exact for `t ∈ [½, 2]` (Sterbenz).
#[inline(always)]
pub fn interpolate_from<G: LieGroup>(a: &G, b: &G, z: &G, delta: &G::Tangent, t: G::Scalar) -> G {
    if t <= G::Scalar::HALF {
        step_from(a, &geodesic_step::<G>(delta, t))
    } else {
        step_from(b, &geodesic_step::<G>(delta, t - G::Scalar::ONE)).on_log_sheet(z)
    }
}

/// `x ∘ e`, or `x` itself (its bits) when `e`'s parameters are exactly the
/// identity's: the second half of [`LieGroup::interpolate`].
#[inline(always)]
pub fn step_from<G: LieGroup>(x: &G, e: &G) -> G {
    if e.params() == G::identity().params() {
        *x
    } else {
        x.compose(e)
    }
}

/// Checks the rotation block of a matrix: finite, `det > 0`, and
/// `max |RᵀR − I| ≤ ORTHO_TOL`. Shared by every group's `from_matrix`.
pub(crate) fn check_rotation_block<T: Real>(
    det: T,
    ortho_err: T,
    finite: bool,
) -> Result<(), &'static str> {
    if !finite {
        return Err("has a NaN or infinite entry");
    }
    if det.is_nan() || det <= T::ZERO {
        return Err("has det <= 0 (a reflection or singular matrix is not a rotation)");
    }
    if ortho_err > T::from_f64(ORTHO_TOL) {
        return Err("is far from orthogonal (max |R^T R - I| > 0.1)");
    }
    Ok(())
}

/// Largest `|RᵀR − I|` entry of a rotation block that `from_matrix` accepts (and
/// projects onto the nearest rotation); beyond it, an error.
pub const ORTHO_TOL: f64 = 0.1;

/// Checks the last row of a homogeneous `n × n` matrix is `[0, …, 0, 1]`, to
/// within `16 EPSILON` per entry.
pub(crate) fn check_homogeneous_row<T: Real>(row: &[T]) -> Result<(), &'static str> {
    let tol = T::from_f64(16.0) * T::EPSILON;
    let n = row.len();
    for (i, &x) in row.iter().enumerate() {
        let want = if i + 1 == n { T::ONE } else { T::ZERO };
        if x.is_nan() || (x - want).abs() > tol {
            return Err("has a last row other than [0, ..., 0, 1]");
        }
    }
    Ok(())
}

/// A validating constructor `f` of each `A` stored one after the other in
/// `inp`, its parameters into `out`, stopping at the first error (its index,
/// and why): the default of the `from_*_many` methods.
pub fn try_each<G: LieGroup, A: Array<G::Scalar>>(
    inp: &[G::Scalar],
    out: &mut [G::Scalar],
    f: impl Fn(&A) -> Result<G, &'static str>,
) -> Result<(), (usize, &'static str)> {
    for (k, (x, o)) in inp
        .chunks_exact(A::LEN)
        .zip(out.chunks_exact_mut(G::PARAMS))
        .enumerate()
    {
        let g = f(A::from_slice(x)).map_err(|e| (k, e))?;
        o.copy_from_slice(g.params().as_ref());
    }
    Ok(())
}

/// The loop of [`LieGroup::exp_many`]: [`LieGroup::exp`] of each tangent;
/// whether every entry of `tau` was finite.
pub fn exp_many_each<G: LieGroup>(tau: &[G::Scalar], out: &mut [G::Scalar]) -> bool {
    let (d, p) = (G::DOF, G::PARAMS);
    for (t, o) in tau.chunks_exact(d).zip(out.chunks_exact_mut(p)) {
        o.copy_from_slice(G::exp(G::Tangent::from_slice(t)).params().as_ref());
    }
    crate::batch::first_non_finite(tau, d).is_none()
}

/// The loop of [`LieGroup::act_many`]: [`LieGroup::act`] of each element on
/// its point.
pub fn act_many_each<G: LieGroup>(x: &[G::Scalar], p: &[G::Scalar], out: &mut [G::Scalar]) {
    let (d, k) = (G::POINT_DIM, G::PARAMS);
    for ((e, v), o) in x
        .chunks_exact(k)
        .zip(p.chunks_exact(d))
        .zip(out.chunks_exact_mut(d))
    {
        let g = G::from_params_unchecked(G::Params::from_slice(e));
        o.copy_from_slice(g.act(G::Point::from_slice(v)).as_ref());
    }
}

/// The loop of [`LieGroup::compose_many`]: [`LieGroup::compose`] of each pair.
pub fn compose_many_each<G: LieGroup>(a: &[G::Scalar], b: &[G::Scalar], out: &mut [G::Scalar]) {
    let k = G::PARAMS;
    for ((x, y), o) in a
        .chunks_exact(k)
        .zip(b.chunks_exact(k))
        .zip(out.chunks_exact_mut(k))
    {
        let x = G::from_params_unchecked(G::Params::from_slice(x));
        let y = G::from_params_unchecked(G::Params::from_slice(y));
        o.copy_from_slice(x.compose(&y).params().as_ref());
    }
}

/// The loop of [`LieGroup::to_matrix_many`]: [`LieGroup::to_matrix`] of each element.
pub fn to_matrix_many_each<G: LieGroup>(x: &[G::Scalar], out: &mut [G::Scalar]) {
    let m = G::Matrix::LEN;
    for (e, o) in x.chunks_exact(G::PARAMS).zip(out.chunks_exact_mut(m)) {
        let g = G::from_params_unchecked(G::Params::from_slice(e));
        o.copy_from_slice(g.to_matrix().as_ref());
    }
}

/// The loop of [`LieGroup::log_many`]: [`LieGroup::log`] of each element.
pub fn log_many_each<G: LieGroup>(x: &[G::Scalar], out: &mut [G::Scalar]) {
    let (d, p) = (G::DOF, G::PARAMS);
    for (e, o) in x.chunks_exact(p).zip(out.chunks_exact_mut(d)) {
        let t = G::from_params_unchecked(G::Params::from_slice(e)).log();
        o.copy_from_slice(t.as_ref());
    }
}
