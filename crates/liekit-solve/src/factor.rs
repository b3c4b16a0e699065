//! Factors: residuals, Jacobians and their normal-equation blocks.
//!
//! - Between factor `e = Log(Z⁻¹ ∘ Xi⁻¹ ∘ Xj)` (Grisetti et al. 2010, "A
//!   tutorial on graph-based SLAM", eq. 30), with `E = Z⁻¹ Xi⁻¹ Xj`:
//!   `∂e/∂δj = J_r⁻¹(e)` (`E ∘ Exp(δj)`) and `∂e/∂δi = −J_r⁻¹(e) Ad(Xj⁻¹ Xi)`
//!   (`Xi Exp(δi)` moves `E` on the right by `Exp(−Ad((Xi⁻¹ Xj)⁻¹) δi)`).
//! - Prior `e = Log(Z⁻¹ ∘ Xi)`: `∂e/∂δi = J_r⁻¹(e)`.
//! - Custom factors ([`CustomFactors`]): residuals and Jacobians computed by
//!   the caller (for example a vectorized Python function) for all factors of
//!   one kind at once.
//!
//! A factor with residual `e`, information `Ω` and robust kernel `ρ` adds
//! `ρ(eᵀΩe)` to the cost and, with the IRLS weight `w = ρ'(eᵀΩe)`,
//! `w JᵀΩJ` to `H` and `w JᵀΩe` to `b`.

use liekit::lie::{negated, Array};
use liekit::LieGroup;

use crate::{Robust, SolveError};

#[inline]
pub(crate) fn mat_t_mul<G: LieGroup<Scalar = f64>>(
    a: &G::Jacobian,
    b: &G::Jacobian,
) -> G::Jacobian {
    // aᵀ b
    let d = G::DOF;
    let (a, b) = (a.as_ref(), b.as_ref());
    G::Jacobian::from_fn(|k| {
        let (r, c) = (k / d, k % d);
        (0..d).map(|l| a[l * d + r] * b[l * d + c]).sum()
    })
}

#[inline]
pub(crate) fn mat_vec(a: &[f64], v: &[f64], d: usize, out: &mut [f64]) {
    for r in 0..d {
        out[r] = (0..d).map(|c| a[r * d + c] * v[c]).sum();
    }
}

#[inline]
pub(crate) fn mat_mul_g<G: LieGroup<Scalar = f64>>(
    a: &G::Jacobian,
    b: &G::Jacobian,
) -> G::Jacobian {
    liekit::lie::mat_mul::<f64, G::Jacobian>(a, b, G::DOF)
}

/// The residual of a between factor and its Jacobians w.r.t. `Xi`, `Xj`.
pub fn between_residual<G: LieGroup<Scalar = f64>>(
    xi: &G,
    xj: &G,
    z: &G,
) -> (G::Tangent, G::Jacobian, G::Jacobian) {
    let rel = xi.between(xj);
    let e = z.between(&rel).log();
    let jr_inv = G::right_jacobian_inv(&e);
    // ∂e/∂δi = −J_r⁻¹(e) Ad(rel⁻¹)
    let ji = negated(&G::jac_mul(&jr_inv, &rel.adjoint_inv()));
    (e, ji, jr_inv)
}

/// The residual of a prior `Log(Z⁻¹ Xi)` and its Jacobian `J_r⁻¹(e)`.
pub fn prior_residual<G: LieGroup<Scalar = f64>>(xi: &G, z: &G) -> (G::Tangent, G::Jacobian) {
    let e = z.between(xi).log();
    (e, G::right_jacobian_inv(&e))
}

/// `eᵀΩe` for a residual of `d` entries and a row-major `d × d` `Ω`.
#[inline]
pub(crate) fn quad_dyn(e: &[f64], om: &[f64], d: usize) -> f64 {
    let mut s = 0.0;
    for r in 0..d {
        for c in 0..d {
            s += e[r] * om[r * d + c] * e[c];
        }
    }
    s
}

/// `eᵀΩe`.
#[inline]
pub(crate) fn quad<G: LieGroup<Scalar = f64>>(e: &G::Tangent, om: &G::Jacobian) -> f64 {
    quad_dyn(e.as_ref(), om.as_ref(), G::DOF)
}

/// One between factor's weighted blocks `Hii, Hij, Hjj` and gradients `bi, bj`.
pub(crate) struct Linearized<G: LieGroup<Scalar = f64>> {
    pub hii: G::Jacobian,
    pub hij: G::Jacobian,
    pub hjj: G::Jacobian,
    pub bi: G::Tangent,
    pub bj: G::Tangent,
}

impl<G: LieGroup<Scalar = f64>> Linearized<G> {
    pub fn zeroed() -> Self {
        Linearized {
            hii: G::Jacobian::zeroed(),
            hij: G::Jacobian::zeroed(),
            hjj: G::Jacobian::zeroed(),
            bi: G::Tangent::zeroed(),
            bj: G::Tangent::zeroed(),
        }
    }
}

pub(crate) fn linearize_edge<G: LieGroup<Scalar = f64>>(
    xi: &G,
    xj: &G,
    z: &G,
    om: &G::Jacobian,
    robust: Robust,
) -> Linearized<G> {
    let d = G::DOF;
    let (e, ji, jj) = between_residual(xi, xj, z);
    let (_, w) = robust.eval(quad::<G>(&e, om));
    let omw = G::Jacobian::from_fn(|k| w * om.as_ref()[k]);
    let a_i = mat_t_mul::<G>(&ji, &omw); // Jiᵀ W Ω
    let a_j = mat_t_mul::<G>(&jj, &omw);
    let mut bi = G::Tangent::zeroed();
    let mut bj = G::Tangent::zeroed();
    mat_vec(a_i.as_ref(), e.as_ref(), d, bi.as_mut());
    mat_vec(a_j.as_ref(), e.as_ref(), d, bj.as_mut());
    Linearized {
        hii: mat_mul_g::<G>(&a_i, &ji),
        hij: mat_mul_g::<G>(&a_i, &jj),
        hjj: mat_mul_g::<G>(&a_j, &jj),
        bi,
        bj,
    }
}

/// The evaluation function of a [`CustomFactors`] set:
/// `evaluate(poses, vectors, residuals, jacobians)`.
///
/// - `poses`: every pose variable's current value; `vectors`: every vector
///   variable's current value, concatenated (in [`crate::Vectors`]' order);
/// - `residuals` (`len · dim`, row-major `len × dim`) is to be filled with
///   each factor's residual;
/// - `jacobians` is `None` when only the cost is needed; otherwise
///   (`len · dim · Σ dof`) it is to be filled with each factor's row-major
///   `dim × Σ dof` Jacobian, the columns of its variables side by side in slot
///   order: `∂e/∂δ` with `δ` the right perturbation `X ∘ Exp(δ)` of a pose
///   (tangent `[ρ, φ]`) or the increment `x + δ` of a vector.
///
/// An error aborts the solve and is returned by it. `Send`, so that a caller
/// can run the solve on another thread (the Python binding releases the GIL
/// and takes it back inside the function).
pub type Evaluate<'a, G> =
    dyn FnMut(&[G], &[f64], &mut [f64], Option<&mut [f64]>) -> Result<(), SolveError> + Send + 'a;

/// A set of factors of one kind whose residuals and Jacobians the caller
/// computes, all factors at once (see [`Evaluate`]).
pub struct CustomFactors<'a, G> {
    /// Variables of each factor, `len × arity` row-major, in the solver's
    /// numbering: `k < poses` is pose `k`, `poses + m` is vector `m`.
    pub vars: Vec<usize>,
    /// Variables per factor (≥ 1).
    pub arity: usize,
    /// Residual dimension (≥ 1).
    pub dim: usize,
    /// Information `Ω` per factor (`len × dim × dim`, symmetric), or empty for
    /// the identity.
    pub info: Vec<f64>,
    /// Robust kernel on each factor's `eᵀΩe`.
    pub robust: Robust,
    /// The evaluation function.
    pub evaluate: Box<Evaluate<'a, G>>,
}

impl<G> CustomFactors<'_, G> {
    /// The number of factors.
    pub fn len(&self) -> usize {
        self.vars.len() / self.arity.max(1)
    }

    /// Whether the set has no factor.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `Ω` of factor `f` (row-major `dim × dim`), `None` for the identity.
    pub(crate) fn info_of(&self, f: usize) -> Option<&[f64]> {
        let dd = self.dim * self.dim;
        (!self.info.is_empty()).then(|| &self.info[f * dd..(f + 1) * dd])
    }

    /// `eᵀΩe` of factor `f` with residual `e`.
    pub(crate) fn quad(&self, f: usize, e: &[f64]) -> f64 {
        match self.info_of(f) {
            Some(om) => quad_dyn(e, om, self.dim),
            None => e.iter().map(|v| v * v).sum(),
        }
    }
}
