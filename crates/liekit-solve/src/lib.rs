//! Sparse nonlinear least squares on Lie groups: pose-graph optimization
//! (issue 14).
//!
//! Variables are poses, group elements `X_k` of one [`LieGroup`] (SO2, SE2,
//! SO3, SE3), updated on the group by the right plus `X ⊕ δ = X ∘ Exp(δ)`
//! (Solà et al. 2018, "A micro Lie theory", eq. 25), and plain vectors
//! ([`Vectors`], updated by `x + δ`). Factors (`factor.rs`):
//!
//! - between factors `e = Log(Z⁻¹ ∘ Xi⁻¹ ∘ Xj)` with information `Ω`
//!   (Grisetti et al. 2010, "A tutorial on graph-based SLAM", eq. 30),
//! - priors `e = Log(Z⁻¹ ∘ Xi)`,
//! - custom factor sets ([`CustomFactors`]) over poses and vectors, whose
//!   residuals and Jacobians the caller computes for the whole set at once.
//!
//! Where things are: this file holds the types and the iteration loop of the
//! three methods ([`solve_with`]); `factor.rs` the residuals, Jacobians and
//! their normal-equation blocks; `sparse.rs` the block structure of `H`, the
//! ordering and the Cholesky factorization.
//!
//! The cost is `F = Σ ρ(eᵀΩe)` (`ρ` the identity without a robust kernel; not
//! halved). Each iteration linearizes `e(X ⊕ δ) ≈ e + J δ` with right
//! Jacobians, assembles the normal equations `H δ = −b` (`H = Σ w JᵀΩJ`,
//! `b = Σ w JᵀΩe`, IRLS weights `w = ρ'(eᵀΩe)`) directly as a sparse
//! block matrix (upper triangle, one block per pair of coupled variables, fixed variables removed),
//! and solves them with faer's sparse Cholesky `LLᵀ`: the AMD fill-reducing
//! ordering and the symbolic factorization are computed once per solve, only
//! the numeric factorization runs per iteration. Methods: Gauss–Newton,
//! Levenberg–Marquardt (Marquardt's scaling `H + λ diag(H)`, Nielsen's damping
//! update; Madsen, Nielsen, Tingleff 2004, "Methods for non-linear least
//! squares problems", Sec. 3.2) and Powell's dogleg trust region (ibid.,
//! Sec. 3.3). A factorization that fails (the system is not numerically
//! positive definite: intel's information matrices span 12 orders of
//! magnitude) is retried with more damping, never an abort.
//!
//! Why faer: it is pure Rust (no BLAS/CHOLMOD system dependency, so the
//! wheels stay self-contained), actively maintained, and its sparse module
//! has exactly what a pose-graph solver needs: AMD ordering, a symbolic
//! Cholesky computed once and reused, and simplicial and supernodal numeric
//! `LLᵀ` that reports a non-positive pivot as an error instead of aborting.
//! Only its `std` and `sparse-linalg` features are enabled (no `rayon`,
//! `rand`, `npy`): a clean build of faer takes about a minute on two cores.
//! The ordering is computed on the block graph (one node per free variable)
//! and expanded to the `dof` unknowns of each variable.
//!
//! LM's damping update: Nielsen's `λ ← λ·max(1/3, 1 − (2ρ − 1)³)` for
//! marginal steps (gain ratio `ρ ≤ 1/4`), `λ ← λ/10` for good ones (fewer
//! iterations on parking-garage and sphere2500); a rejected step multiplies
//! λ by `ν` (doubling) and refactors without relinearizing.
//!
//! Dogleg's first trust radius is the norm of the first Gauss–Newton step;
//! then `Δ ← max(Δ, 3‖δ‖)` for a gain ratio above 3/4 and `Δ ← ‖δ‖/4` below 1/4.

mod factor;
mod sparse;

use std::time::Instant;

use liekit::lie::Array;
use liekit::LieGroup;
use rayon::prelude::*;

pub use factor::{between_residual, prior_residual, CustomFactors, Evaluate};
use factor::{linearize_edge, mat_mul_g, mat_t_mul, mat_vec, quad, Linearized};
use sparse::{Factorizer, Structure};

/// The iteration scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Gauss–Newton: `H δ = −b`, every step accepted (a tiny damping is added
    /// only if `H` is not numerically positive definite).
    GaussNewton,
    /// Levenberg–Marquardt: `(H + λ diag(H)) δ = −b`, Nielsen's update of λ.
    LevenbergMarquardt,
    /// Powell's dogleg trust region between the Cauchy point and the
    /// Gauss–Newton step.
    Dogleg,
}

impl Method {
    /// From `"gn"`, `"lm"` or `"dogleg"`.
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "gn" => Some(Method::GaussNewton),
            "lm" => Some(Method::LevenbergMarquardt),
            "dogleg" => Some(Method::Dogleg),
            _ => None,
        }
    }
}

/// A robust kernel `ρ(s²)` of the whitened squared residual `s² = eᵀΩe`,
/// applied to the between factors (priors stay quadratic).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Robust {
    /// `ρ(s²) = s²`.
    None,
    /// Huber with threshold `k`: `ρ = s²` for `s ≤ k`, `2k s − k²` beyond;
    /// weight `ρ' = min(1, k/s)`.
    Huber(f64),
    /// Cauchy with scale `k`: `ρ = k² ln(1 + s²/k²)`; weight `1/(1 + s²/k²)`.
    Cauchy(f64),
}

impl Robust {
    /// `(ρ(s²), ρ'(s²))`.
    #[inline]
    pub fn eval(self, s2: f64) -> (f64, f64) {
        match self {
            Robust::None => (s2, 1.0),
            Robust::Huber(k) => {
                let s = s2.sqrt();
                if s <= k {
                    (s2, 1.0)
                } else {
                    (2.0 * k * s - k * k, k / s)
                }
            }
            Robust::Cauchy(k) => {
                let k2 = k * k;
                (k2 * (s2 / k2).ln_1p(), 1.0 / (1.0 + s2 / k2))
            }
        }
    }
}

/// Solver options.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Iteration scheme.
    pub method: Method,
    /// Maximum number of iterations (linearizations).
    pub max_iterations: usize,
    /// Stop when an accepted step decreases the cost by less than
    /// `rel_tol · F`.
    pub rel_tol: f64,
    /// Stop when the cost is below `abs_tol`.
    pub abs_tol: f64,
    /// Stop when the step norm `‖δ‖` is below this.
    pub step_tol: f64,
    /// Robust kernel on the between factors.
    pub robust: Robust,
    /// Print one line per iteration to stderr.
    pub verbose: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Dogleg,
            max_iterations: 100,
            rel_tol: 1e-10,
            abs_tol: 1e-14,
            step_tol: 1e-12,
            robust: Robust::None,
            verbose: false,
        }
    }
}

/// One record per iteration; entry 0 is the initial state.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// Iteration number (0 = initial).
    pub iteration: Vec<f64>,
    /// Cost `Σ ρ(eᵀΩe)` after the iteration.
    pub cost: Vec<f64>,
    /// `‖δ‖` of the accepted step (0 when none was accepted).
    pub step_norm: Vec<f64>,
    /// λ (LM, GN's fallback) or the trust radius Δ (dogleg).
    pub damping: Vec<f64>,
    /// Wall time since the start of the solve, seconds.
    pub time: Vec<f64>,
    /// Time spent linearizing and assembling in this iteration, seconds.
    pub linearize_time: Vec<f64>,
    /// Time spent in numeric factorizations and solves in this iteration, seconds.
    pub factorize_time: Vec<f64>,
}

/// The result of [`solve`].
#[derive(Clone, Debug)]
pub struct Solution<G> {
    /// The optimized poses.
    pub x: Vec<G>,
    /// The optimized vector variables, concatenated (empty without them).
    pub vectors: Vec<f64>,
    /// Per-iteration record.
    pub history: History,
    /// Whether a convergence criterion (not `max_iterations`) stopped it.
    pub converged: bool,
}

/// A pose graph: variables, between factors and priors.
#[derive(Clone, Debug)]
pub struct Problem<G: LieGroup<Scalar = f64>> {
    /// Initial values.
    pub x0: Vec<G>,
    /// `fixed[k]`: variable `k` is held at its initial value (gauge).
    pub fixed: Vec<bool>,
    /// `(i, j)` per between factor.
    pub edges: Vec<(usize, usize)>,
    /// Measurement `Z` per between factor.
    pub z: Vec<G>,
    /// Information `Ω` (row-major `dof × dof`) per between factor.
    pub info: Vec<G::Jacobian>,
    /// Variable index per prior.
    pub prior_index: Vec<usize>,
    /// Measurement per prior.
    pub prior_z: Vec<G>,
    /// Information per prior.
    pub prior_info: Vec<G::Jacobian>,
}

/// Errors of [`solve`] (bad input).
#[derive(Clone, Debug, PartialEq)]
pub struct SolveError(pub String);

impl std::fmt::Display for SolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SolveError {}

/// The cost `Σ ρ(eᵀΩe)` of `x` (robust kernel on the between factors).
pub fn cost<G: LieGroup<Scalar = f64> + Send + Sync>(p: &Problem<G>, x: &[G], robust: Robust) -> f64
where
    G::Jacobian: Send + Sync,
{
    let eb: f64 = (0..p.edges.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|k| {
            let (i, j) = p.edges[k];
            let e = p.z[k].between(&x[i].between(&x[j])).log();
            robust.eval(quad::<G>(&e, &p.info[k])).0
        })
        .sum();
    let ep: f64 = (0..p.prior_index.len())
        .map(|k| {
            let e = p.prior_z[k].between(&x[p.prior_index[k]]).log();
            quad::<G>(&e, &p.prior_info[k])
        })
        .sum();
    eb + ep
}

/// Plain vector variables `x ∈ ℝᵐ`, updated by `x + δ`, numbered after the
/// poses. Empty by default.
#[derive(Clone, Debug, Default)]
pub struct Vectors {
    /// The dimension of each vector (≥ 1).
    pub dims: Vec<usize>,
    /// Their initial values, concatenated.
    pub x0: Vec<f64>,
    /// `fixed[m]`: vector `m` is held at its initial value.
    pub fixed: Vec<bool>,
}

/// A progress callback: called with the history after every iteration
/// (and once with the initial entry); an error stops the solve and is
/// returned by it.
pub type Progress<'a> = dyn FnMut(&History) -> Result<(), SolveError> + Send + 'a;

/// Solves the pose graph `p` (between factors and priors). Errors name the
/// bad input (index out of range, non-finite values, mismatched lengths).
pub fn solve<G: LieGroup<Scalar = f64> + Send + Sync>(
    p: &Problem<G>,
    opt: &Options,
) -> Result<Solution<G>, SolveError>
where
    G::Jacobian: Send + Sync,
    G::Tangent: Send + Sync,
{
    solve_with(p, &Vectors::default(), &mut [], opt, None)
}

/// The current state: poses and vectors.
struct State<G> {
    x: Vec<G>,
    v: Vec<f64>,
}

/// The whole cost `Σ ρ(eᵀΩe)`: between factors (`opt.robust`), priors
/// (quadratic) and custom factor sets (their own kernels).
fn total_cost<G: LieGroup<Scalar = f64> + Send + Sync>(
    p: &Problem<G>,
    s: &State<G>,
    custom: &mut [CustomFactors<'_, G>],
    robust: Robust,
    res: &mut Vec<f64>,
) -> Result<f64, SolveError>
where
    G::Jacobian: Send + Sync,
{
    let mut f = cost(p, &s.x, robust);
    for set in custom.iter_mut() {
        let n = set.len();
        res.clear();
        res.resize(n * set.dim, 0.0);
        (set.evaluate)(&s.x, &s.v, res, None)?;
        for k in 0..n {
            let e = &res[k * set.dim..(k + 1) * set.dim];
            f += set.robust.eval(set.quad(k, e)).0;
        }
    }
    Ok(f)
}

/// Solves a problem with pose variables (`p`), plain vector variables
/// (`vectors`) and custom factor sets (`custom`, over both), reporting every
/// iteration to `progress`. The solution's `vectors` holds the optimized
/// vectors, concatenated. Errors name the bad input, or are the error of an
/// evaluation function or of `progress`.
pub fn solve_with<G: LieGroup<Scalar = f64> + Send + Sync>(
    p: &Problem<G>,
    vectors: &Vectors,
    custom: &mut [CustomFactors<'_, G>],
    opt: &Options,
    mut progress: Option<&mut Progress<'_>>,
) -> Result<Solution<G>, SolveError>
where
    G::Jacobian: Send + Sync,
    G::Tangent: Send + Sync,
{
    let t0 = Instant::now();
    let d = G::DOF;
    let np = p.x0.len();
    validate(p)?;
    let voff = validate_vectors(vectors)?;
    let nvar = np + vectors.dims.len();
    let dof_of = |k: usize| if k < np { d } else { vectors.dims[k - np] };
    // the Jacobian column offset of each slot of each custom set
    let slot_cols = validate_custom(custom, nvar, &dof_of)?;
    // free-variable numbering over poses then vectors
    let mut free = vec![usize::MAX; nvar];
    let mut dims = Vec::new();
    for (k, fk) in free.iter_mut().enumerate() {
        let fixed = if k < np {
            p.fixed[k]
        } else {
            vectors.fixed[k - np]
        };
        if !fixed {
            *fk = dims.len();
            dims.push(dof_of(k));
        }
    }
    let nfree = dims.len();
    let mut s = State {
        x: p.x0.clone(),
        v: vectors.x0.clone(),
    };
    let mut res_buf = Vec::new();
    let mut history = History::default();
    let f0 = total_cost(p, &s, custom, opt.robust, &mut res_buf)?;
    let push = |h: &mut History, it: usize, c: f64, sn: f64, dmp: f64, lt: f64, ft: f64| {
        h.iteration.push(it as f64);
        h.cost.push(c);
        h.step_norm.push(sn);
        h.damping.push(dmp);
        h.time.push(t0.elapsed().as_secs_f64());
        h.linearize_time.push(lt);
        h.factorize_time.push(ft);
    };
    let mut damping = match opt.method {
        Method::GaussNewton => 0.0,
        Method::LevenbergMarquardt => 1e-5,
        // dogleg: the first trust radius is the first Gauss–Newton step's
        // norm (set below), so a problem on which Gauss–Newton steps are good
        // takes them from the start instead of growing Δ from a guess
        Method::Dogleg => 0.0,
    };
    push(&mut history, 0, f0, 0.0, damping, 0.0, 0.0);
    if opt.verbose {
        eprintln!(
            "{:>5} {:>22} {:>12} {:>10} {:>9}",
            "iter", "cost", "step", "damping", "time"
        );
        eprintln!(
            "{:>5} {:>22.15e} {:>12} {:>10.2e} {:>9.4}",
            0,
            f0,
            "-",
            damping,
            t0.elapsed().as_secs_f64()
        );
    }
    if let Some(cb) = progress.as_mut() {
        cb(&history)?;
    }
    if nfree == 0 || f0 <= opt.abs_tol || opt.max_iterations == 0 {
        return Ok(Solution {
            x: s.x,
            vectors: s.v,
            history,
            converged: nfree == 0 || f0 <= opt.abs_tol,
        });
    }
    // block pairs (upper: row < col) of every factor coupling two free variables
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    let mut add_pair = |a: usize, b: usize| {
        let (fa, fb) = (free[a], free[b]);
        if fa != usize::MAX && fb != usize::MAX && fa != fb {
            pairs.push((fa.min(fb), fa.max(fb)));
        }
    };
    for &(i, j) in &p.edges {
        add_pair(i, j);
    }
    for set in custom.iter() {
        for f in set.vars.chunks_exact(set.arity) {
            for a in 0..f.len() {
                for b in a + 1..f.len() {
                    add_pair(f[a], f[b]);
                }
            }
        }
    }
    let st = Structure::build(&dims, &pairs);
    drop(pairs);
    let n = st.n;
    let mut fac = Factorizer::new(&st, d >= 6 && np > 0)?;

    let nnz = st.row_idx.len();
    let mut h = vec![0.0f64; nnz];
    let mut b = vec![0.0f64; n];
    let mut delta = vec![0.0f64; n];
    let mut hv = vec![0.0f64; n];
    let mut nu = 2.0f64;
    let mut f = f0;
    let mut converged = false;
    let mut jac_buf = Vec::new();

    // per-edge blocks, allocated once and overwritten every iteration
    let mut lin: Vec<Linearized<G>> = (0..p.edges.len()).map(|_| Linearized::zeroed()).collect();
    for it in 1..=opt.max_iterations {
        // ---- linearize and assemble
        let tl = Instant::now();
        lin.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(k, l)| {
                let (i, j) = p.edges[k];
                *l = linearize_edge(&s.x[i], &s.x[j], &p.z[k], &p.info[k], opt.robust);
            });
        h.iter_mut().for_each(|v| *v = 0.0);
        b.iter_mut().for_each(|v| *v = 0.0);
        let add_b = |b: &mut [f64], fk: usize, g: &[f64]| {
            let o = st.off[fk];
            for (bv, gv) in b[o..o + g.len()].iter_mut().zip(g) {
                *bv += gv;
            }
        };
        for (k, l) in lin.iter().enumerate() {
            let (i, j) = p.edges[k];
            let (fi, fj) = (free[i], free[j]);
            if fi != usize::MAX {
                st.add(&mut h, fi, fi, l.hii.as_ref());
                add_b(&mut b, fi, l.bi.as_ref());
            }
            if fj != usize::MAX {
                st.add(&mut h, fj, fj, l.hjj.as_ref());
                add_b(&mut b, fj, l.bj.as_ref());
            }
            if fi != usize::MAX && fj != usize::MAX {
                if fi == fj {
                    // self-loop: H_ii += Hij + Hijᵀ
                    let m = G::Jacobian::from_fn(|q| {
                        l.hij.as_ref()[q] + l.hij.as_ref()[(q % d) * d + q / d]
                    });
                    st.add(&mut h, fi, fi, m.as_ref());
                } else {
                    st.add(&mut h, fi, fj, l.hij.as_ref());
                }
            }
        }
        for (k, &vi) in p.prior_index.iter().enumerate() {
            let fi = free[vi];
            if fi == usize::MAX {
                continue;
            }
            let (e, j) = prior_residual(&s.x[vi], &p.prior_z[k]);
            let a = mat_t_mul::<G>(&j, &p.prior_info[k]);
            let hm = mat_mul_g::<G>(&a, &j);
            st.add(&mut h, fi, fi, hm.as_ref());
            let mut g = G::Tangent::zeroed();
            mat_vec(a.as_ref(), e.as_ref(), d, g.as_mut());
            add_b(&mut b, fi, g.as_ref());
        }
        for (si, (set, cols)) in custom.iter_mut().zip(&slot_cols).enumerate() {
            linearize_custom(
                set,
                si,
                cols,
                &s,
                &free,
                &st,
                &mut h,
                &mut b,
                &mut res_buf,
                &mut jac_buf,
            )?;
        }
        let lin_time = tl.elapsed().as_secs_f64();
        let mut fac_time = 0.0;

        // ---- solve with (H + μ diag(H)) for the given μ; false when not PD
        let mut factor_solve = |mu: f64, rhs: &[f64], out: &mut [f64]| -> bool {
            let tf = Instant::now();
            let ok = fac.solve(&h, mu, rhs, out);
            fac_time += tf.elapsed().as_secs_f64();
            ok
        };
        let neg_b: Vec<f64> = b.iter().map(|v| -v).collect();
        let bnorm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        if bnorm == 0.0 {
            converged = true;
            push(&mut history, it, f, 0.0, damping, lin_time, fac_time);
            if let Some(cb) = progress.as_mut() {
                cb(&history)?;
            }
            break;
        }

        let mut step_norm = 0.0;
        let mut stop = false;
        // the stopping rule of an accepted step: a relative cost decrease below
        // rel_tol, a cost below abs_tol, or a step below step_tol
        let small_change = |df: f64, fold: f64, f: f64, sn: f64| {
            df < opt.rel_tol * fold || f <= opt.abs_tol || sn < opt.step_tol
        };
        // the state moved by δ, and its cost
        let mut trial =
            |delta: &[f64], res: &mut Vec<f64>| -> Result<(State<G>, f64), SolveError> {
                let xn = retract(&s, delta, &free, &st, np, &voff);
                let fnew = total_cost(p, &xn, custom, opt.robust, res)?;
                Ok((xn, fnew))
            };
        match opt.method {
            Method::GaussNewton => {
                let mu = least_damped(&mut factor_solve, &neg_b, &mut delta);
                stop = mu.is_err();
                damping = mu.unwrap_or_else(|m| m);
                if !stop {
                    let (xn, fnew) = trial(&delta, &mut res_buf)?;
                    step_norm = norm(&delta);
                    let df = f - fnew;
                    s = xn;
                    let fold = f;
                    f = fnew;
                    if small_change(df.abs(), fold, f, step_norm) {
                        converged = true;
                    }
                }
            }
            Method::LevenbergMarquardt => loop {
                if !factor_solve(damping, &neg_b, &mut delta) {
                    damping *= nu;
                    nu *= 2.0;
                    if damping > 1e16 {
                        stop = true;
                        break;
                    }
                    continue;
                }
                let sn = norm(&delta);
                let pred = predicted(&st, &h, &b, &delta, &mut hv);
                let (xn, fnew) = trial(&delta, &mut res_buf)?;
                let rho = (f - fnew) / pred;
                if pred > 0.0 && rho > 0.0 && fnew.is_finite() {
                    let df = f - fnew;
                    let fold = f;
                    s = xn;
                    f = fnew;
                    step_norm = sn;
                    damping *= if rho > 0.25 {
                        0.1
                    } else {
                        (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3))
                    };
                    damping = damping.max(1e-15);
                    nu = 2.0;
                    if small_change(df, fold, f, sn) {
                        converged = true;
                    }
                    break;
                }
                if sn < opt.step_tol || pred <= 1e-15 * f {
                    // no further decrease possible at this precision
                    converged = true;
                    break;
                }
                damping *= nu;
                nu *= 2.0;
                if damping > 1e16 {
                    stop = true;
                    break;
                }
            },
            Method::Dogleg => {
                // Gauss–Newton step (tiny damping if H is not PD)
                let mut gn = vec![0.0; n];
                stop = least_damped(&mut factor_solve, &neg_b, &mut gn).is_err();
                if !stop {
                    // Cauchy point along −b: α = bᵀb / bᵀHb
                    st.sym_mul(&h, &b, &mut hv);
                    let bhb: f64 = b.iter().zip(&hv).map(|(u, v)| u * v).sum();
                    let alpha = bnorm * bnorm / bhb;
                    let sd: Vec<f64> = b.iter().map(|v| -alpha * v).collect();
                    let gn_norm = norm(&gn);
                    let sd_norm = alpha * bnorm;
                    if it == 1 {
                        damping = gn_norm;
                    }
                    loop {
                        let radius = damping;
                        if gn_norm <= radius {
                            delta.copy_from_slice(&gn);
                        } else if sd_norm >= radius {
                            let sc = radius / sd_norm;
                            for (o, v) in delta.iter_mut().zip(&sd) {
                                *o = sc * v;
                            }
                        } else {
                            // sd + β (gn − sd) with ‖·‖ = radius
                            let dvec: Vec<f64> = gn.iter().zip(&sd).map(|(g, q)| g - q).collect();
                            let aa: f64 = dvec.iter().map(|v| v * v).sum();
                            let bb: f64 =
                                2.0 * sd.iter().zip(&dvec).map(|(q, v)| q * v).sum::<f64>();
                            let cc = sd_norm * sd_norm - radius * radius;
                            let beta =
                                (-bb + (bb * bb - 4.0 * aa * cc).max(0.0).sqrt()) / (2.0 * aa);
                            for k in 0..n {
                                delta[k] = sd[k] + beta * dvec[k];
                            }
                        }
                        let sn = norm(&delta);
                        let pred = predicted(&st, &h, &b, &delta, &mut hv);
                        let (xn, fnew) = trial(&delta, &mut res_buf)?;
                        let rho = (f - fnew) / pred;
                        if rho > 0.75 {
                            damping = damping.max(3.0 * sn);
                        } else if rho < 0.25 || !fnew.is_finite() {
                            damping = sn / 4.0;
                        }
                        if pred > 0.0 && rho > 0.0 && fnew.is_finite() {
                            let df = f - fnew;
                            let fold = f;
                            s = xn;
                            f = fnew;
                            step_norm = sn;
                            if small_change(df, fold, f, sn) {
                                converged = true;
                            }
                            break;
                        }
                        if sn < opt.step_tol || pred <= 1e-15 * f || damping < 1e-300 {
                            converged = true;
                            break;
                        }
                    }
                }
            }
        }
        push(&mut history, it, f, step_norm, damping, lin_time, fac_time);
        if opt.verbose {
            eprintln!(
                "{:>5} {:>22.15e} {:>12.4e} {:>10.2e} {:>9.4}",
                it,
                f,
                step_norm,
                damping,
                t0.elapsed().as_secs_f64()
            );
        }
        if let Some(cb) = progress.as_mut() {
            cb(&history)?;
        }
        if converged || stop {
            break;
        }
    }
    Ok(Solution {
        x: s.x,
        vectors: s.v,
        history,
        converged,
    })
}

/// Adds one custom factor set's weighted blocks `w JᵀΩJ` and `w JᵀΩe` to `H`
/// and `b`.
#[allow(clippy::too_many_arguments)]
fn linearize_custom<G: LieGroup<Scalar = f64>>(
    set: &mut CustomFactors<'_, G>,
    si: usize,
    cols: &[usize],
    s: &State<G>,
    free: &[usize],
    st: &Structure,
    h: &mut [f64],
    b: &mut [f64],
    res: &mut Vec<f64>,
    jac: &mut Vec<f64>,
) -> Result<(), SolveError> {
    let (n, r, a) = (set.len(), set.dim, set.arity);
    let tot = cols[a];
    res.clear();
    res.resize(n * r, 0.0);
    jac.clear();
    jac.resize(n * r * tot, 0.0);
    (set.evaluate)(&s.x, &s.v, res, Some(jac))?;
    let mut oj = vec![0.0; r * tot]; // Ω J
    let mut blk = Vec::new();
    let mut g = Vec::new();
    for k in 0..n {
        let e = &res[k * r..(k + 1) * r];
        let j = &jac[k * r * tot..(k + 1) * r * tot];
        if let Some(q) = j.iter().position(|v| !v.is_finite()) {
            return Err(SolveError(format!(
                "custom factor set {si}, factor {k}: its Jacobian entry ({}, {}) is not finite",
                q / tot,
                q % tot
            )));
        }
        if !e.iter().all(|v| v.is_finite()) {
            return Err(SolveError(format!(
                "custom factor {k}: its residual is not finite"
            )));
        }
        let w = set.robust.eval(set.quad(k, e)).1;
        match set.info_of(k) {
            Some(om) => {
                for i in 0..r {
                    for c in 0..tot {
                        oj[i * tot + c] =
                            w * (0..r).map(|l| om[i * r + l] * j[l * tot + c]).sum::<f64>();
                    }
                }
            }
            None => {
                for (o, v) in oj.iter_mut().zip(j) {
                    *o = w * v;
                }
            }
        }
        let vars = &set.vars[k * a..(k + 1) * a];
        for sa in 0..a {
            let fa = free[vars[sa]];
            if fa == usize::MAX {
                continue;
            }
            let (ca, da) = (cols[sa], cols[sa + 1] - cols[sa]);
            // b_a += J_aᵀ (w Ω e)
            g.clear();
            g.extend((0..da).map(|c| (0..r).map(|l| oj[l * tot + ca + c] * e[l]).sum::<f64>()));
            let o = st.off[fa];
            for (bv, gv) in b[o..o + da].iter_mut().zip(&g) {
                *bv += gv;
            }
            for sb in sa..a {
                let fb = free[vars[sb]];
                if fb == usize::MAX {
                    continue;
                }
                let (cb, db) = (cols[sb], cols[sb + 1] - cols[sb]);
                // H_ab = J_aᵀ (w Ω J_b)
                blk.clear();
                for p in 0..da {
                    for q in 0..db {
                        blk.push(
                            (0..r)
                                .map(|l| j[l * tot + ca + p] * oj[l * tot + cb + q])
                                .sum::<f64>(),
                        );
                    }
                }
                if sa != sb && fa == fb {
                    // one variable in two slots: the diagonal block gets H_ab + H_abᵀ
                    let sym: Vec<f64> = (0..da * da)
                        .map(|q| blk[q] + blk[(q % da) * da + q / da])
                        .collect();
                    st.add(h, fa, fa, &sym);
                } else {
                    st.add(h, fa, fb, &blk);
                }
            }
        }
    }
    Ok(())
}

/// `factor_solve(μ, rhs, out)` with the least damping μ ∈ {0, 1e-9, 1e-8, …,
/// 1e10} for which it succeeds (`H + μ diag(H)` positive definite): `Ok(μ)`,
/// or `Err(μ)` with the first μ beyond 1e10 when none does (Gauss–Newton's
/// step and dogleg's Gauss–Newton point).
fn least_damped(
    factor_solve: &mut impl FnMut(f64, &[f64], &mut [f64]) -> bool,
    rhs: &[f64],
    out: &mut [f64],
) -> Result<f64, f64> {
    let mut mu = 0.0;
    while !factor_solve(mu, rhs, out) {
        mu = if mu == 0.0 { 1e-9 } else { mu * 10.0 };
        if mu > 1e10 {
            return Err(mu);
        }
    }
    Ok(mu)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Predicted decrease of the quadratic model `F(δ) ≈ F + 2bᵀδ + δᵀHδ`.
fn predicted(st: &Structure, h: &[f64], b: &[f64], delta: &[f64], hv: &mut [f64]) -> f64 {
    st.sym_mul(h, delta, hv);
    let bd: f64 = b.iter().zip(delta).map(|(u, v)| u * v).sum();
    let dhd: f64 = delta.iter().zip(hv.iter()).map(|(u, v)| u * v).sum();
    -(2.0 * bd + dhd)
}

/// `X ⊕ δ` for the free poses, `x + δ` for the free vectors.
fn retract<G: LieGroup<Scalar = f64> + Send + Sync>(
    s: &State<G>,
    delta: &[f64],
    free: &[usize],
    st: &Structure,
    np: usize,
    voff: &[usize],
) -> State<G> {
    let d = G::DOF;
    let x =
        s.x.par_iter()
            .with_min_len(512)
            .zip(free[..np].par_iter())
            .map(|(xk, &fk)| {
                if fk == usize::MAX {
                    *xk
                } else {
                    let o = st.off[fk];
                    xk.plus_right(G::Tangent::from_slice(&delta[o..o + d]))
                }
            })
            .collect();
    let mut v = s.v.clone();
    for (m, &fk) in free[np..].iter().enumerate() {
        if fk != usize::MAX {
            let o = st.off[fk];
            let len = voff[m + 1] - voff[m];
            for (x, dv) in v[voff[m]..voff[m + 1]].iter_mut().zip(&delta[o..o + len]) {
                *x += dv;
            }
        }
    }
    State { x, v }
}

/// Checks the vector variables; returns each vector's offset in the
/// concatenated values (and the total at the end).
fn validate_vectors(v: &Vectors) -> Result<Vec<usize>, SolveError> {
    if v.fixed.len() != v.dims.len() {
        return Err(SolveError(format!(
            "vectors: fixed has {} entries for {} vectors",
            v.fixed.len(),
            v.dims.len()
        )));
    }
    let mut off = vec![0usize];
    for (m, &dm) in v.dims.iter().enumerate() {
        if dm == 0 {
            return Err(SolveError(format!("vector {m} has dimension 0")));
        }
        off.push(off[m] + dm);
    }
    if off[v.dims.len()] != v.x0.len() {
        return Err(SolveError(format!(
            "vectors: {} values for dimensions summing to {}",
            v.x0.len(),
            off[v.dims.len()]
        )));
    }
    if let Some(k) = v.x0.iter().position(|x| !x.is_finite()) {
        let m = off.partition_point(|&o| o <= k) - 1;
        return Err(SolveError(format!("vector {m} is not finite")));
    }
    Ok(off)
}

/// Checks the custom factor sets; returns, per set, the Jacobian column
/// offset of each slot (and the total width at the end). Every factor of a
/// set must have variables of the same dimension in the same slot.
fn validate_custom<G>(
    custom: &[CustomFactors<'_, G>],
    nvar: usize,
    dof_of: &dyn Fn(usize) -> usize,
) -> Result<Vec<Vec<usize>>, SolveError> {
    let mut out = Vec::with_capacity(custom.len());
    for (si, set) in custom.iter().enumerate() {
        if set.arity == 0 || set.dim == 0 {
            return Err(SolveError(format!(
                "custom factor set {si}: arity and residual dimension must be >= 1"
            )));
        }
        if set.vars.len() % set.arity != 0 {
            return Err(SolveError(format!(
                "custom factor set {si}: {} variable indices for arity {}",
                set.vars.len(),
                set.arity
            )));
        }
        let n = set.len();
        if let Some(q) = set.vars.iter().position(|&k| k >= nvar) {
            return Err(SolveError(format!(
                "custom factor set {si}, factor {}: variable {} is out of range for {nvar} variables",
                q / set.arity,
                set.vars[q]
            )));
        }
        if !set.info.is_empty() && set.info.len() != n * set.dim * set.dim {
            return Err(SolveError(format!(
                "custom factor set {si}: information has {} entries for {n} factors of dimension {}",
                set.info.len(),
                set.dim
            )));
        }
        if let Some(q) = set.info.iter().position(|v| !v.is_finite()) {
            return Err(SolveError(format!(
                "custom factor set {si}, factor {}: information is not finite",
                q / (set.dim * set.dim)
            )));
        }
        // H takes Ω's upper triangle and the cost all of it: Ω must be symmetric
        let r = set.dim;
        for (f, om) in set.info.chunks_exact(r * r).enumerate() {
            let scale = om.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let asym = (0..r * r).any(|q| (om[q] - om[(q % r) * r + q / r]).abs() > 1e-9 * scale);
            if asym {
                return Err(SolveError(format!(
                    "custom factor set {si}, factor {f}: information is not symmetric"
                )));
            }
        }
        let mut cols = vec![0usize];
        for sl in 0..set.arity {
            let dm = if n > 0 { dof_of(set.vars[sl]) } else { 0 };
            for f in 1..n {
                if dof_of(set.vars[f * set.arity + sl]) != dm {
                    return Err(SolveError(format!(
                        "custom factor set {si}, factor {f}: slot {sl} holds a variable of dimension {} where factor 0 has {dm}",
                        dof_of(set.vars[f * set.arity + sl])
                    )));
                }
            }
            cols.push(cols[sl] + dm);
        }
        out.push(cols);
    }
    Ok(out)
}

fn validate<G: LieGroup<Scalar = f64>>(p: &Problem<G>) -> Result<(), SolveError> {
    let nv = p.x0.len();
    if p.fixed.len() != nv {
        return Err(SolveError(format!(
            "fixed has {} entries for {} variables",
            p.fixed.len(),
            nv
        )));
    }
    if p.z.len() != p.edges.len() || p.info.len() != p.edges.len() {
        return Err(SolveError(
            "edges, z and info must have the same length".into(),
        ));
    }
    if p.prior_z.len() != p.prior_index.len() || p.prior_info.len() != p.prior_index.len() {
        return Err(SolveError(
            "prior_index, prior_z and prior_info must have the same length".into(),
        ));
    }
    for (k, &(i, j)) in p.edges.iter().enumerate() {
        if i >= nv || j >= nv {
            return Err(SolveError(format!(
                "edge {k}: variable index ({i}, {j}) out of range for {nv} variables"
            )));
        }
    }
    for (k, &i) in p.prior_index.iter().enumerate() {
        if i >= nv {
            return Err(SolveError(format!(
                "prior {k}: variable index {i} out of range for {nv} variables"
            )));
        }
    }
    let fin = |s: &[f64]| s.iter().all(|v| v.is_finite());
    for (k, xk) in p.x0.iter().enumerate() {
        if !fin(xk.params().as_ref()) {
            return Err(SolveError(format!("x0[{k}] is not finite")));
        }
    }
    for k in 0..p.edges.len() {
        if !fin(p.z[k].params().as_ref()) {
            return Err(SolveError(format!("z[{k}] is not finite")));
        }
        if !fin(p.info[k].as_ref()) {
            return Err(SolveError(format!("info[{k}] is not finite")));
        }
    }
    for k in 0..p.prior_index.len() {
        if !fin(p.prior_z[k].params().as_ref()) || !fin(p.prior_info[k].as_ref()) {
            return Err(SolveError(format!("prior {k}: z or info is not finite")));
        }
    }
    Ok(())
}
