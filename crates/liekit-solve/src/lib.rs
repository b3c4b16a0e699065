//! Sparse nonlinear least squares on Lie groups: pose-graph optimization
//! (issue 14).
//!
//! Variables are group elements `X_k` of one [`LieGroup`] (SO2, SE2, SO3, SE3),
//! updated on the group by the right plus `X ⊕ δ = X ∘ Exp(δ)` (Solà et al.
//! 2018, "A micro Lie theory", eq. 25). Factors:
//!
//! - between factors `e = Log(Z⁻¹ ∘ Xi⁻¹ ∘ Xj)` with information `Ω`
//!   (Grisetti et al. 2010, "A tutorial on graph-based SLAM", eq. 30),
//! - priors `e = Log(Z⁻¹ ∘ Xi)`.
//!
//! The cost is `F = Σ ρ(eᵀΩe)` (`ρ` the identity without a robust kernel; not
//! halved). Each iteration linearizes `e(X ⊕ δ) ≈ e + J δ` with right
//! Jacobians, assembles the normal equations `H δ = −b` (`H = Σ w JᵀΩJ`,
//! `b = Σ w JᵀΩe`, IRLS weights `w = ρ'(eᵀΩe)`) directly as a sparse
//! block matrix (upper triangle, `dof × dof` blocks, fixed variables removed),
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
//! Jacobians of the between factor (right perturbations `Xi ⊕ δi`, `Xj ⊕ δj`),
//! with `E = Z⁻¹ Xi⁻¹ Xj`, `e = Log(E)`:
//!
//! - `∂e/∂δj = J_r⁻¹(e)` (`E ∘ Exp(δj)`),
//! - `∂e/∂δi = −J_r⁻¹(e) Ad(Xj⁻¹ Xi)` (`Xi Exp(δi)` moves `E` on the right by
//!   `Exp(−Ad((Xi⁻¹ Xj)⁻¹) δi)`).

use std::time::Instant;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::linalg::{amd, SupernodalThreshold};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use liekit::lie::{negated, Array};
use liekit::LieGroup;
use rayon::prelude::*;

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
    /// The optimized variables.
    pub x: Vec<G>,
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

#[inline]
fn mat_t_mul<G: LieGroup<Scalar = f64>>(a: &G::Jacobian, b: &G::Jacobian) -> G::Jacobian {
    // aᵀ b
    let d = G::DOF;
    let (a, b) = (a.as_ref(), b.as_ref());
    G::Jacobian::from_fn(|k| {
        let (r, c) = (k / d, k % d);
        (0..d).map(|l| a[l * d + r] * b[l * d + c]).sum()
    })
}

#[inline]
fn mat_vec(a: &[f64], v: &[f64], d: usize, out: &mut [f64]) {
    for r in 0..d {
        out[r] = (0..d).map(|c| a[r * d + c] * v[c]).sum();
    }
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

/// `eᵀΩe`.
#[inline]
fn quad<G: LieGroup<Scalar = f64>>(e: &G::Tangent, om: &G::Jacobian) -> f64 {
    let d = G::DOF;
    let (e, om) = (e.as_ref(), om.as_ref());
    let mut s = 0.0;
    for r in 0..d {
        for c in 0..d {
            s += e[r] * om[r * d + c] * e[c];
        }
    }
    s
}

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

/// Sparse block structure of `H` (upper triangle, free variables only).
struct Structure {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// per free variable: value index of (row 0, column 0) of its diagonal block
    diag_pos: Vec<usize>,
    /// per edge: value index of (row 0, col 0) of its off-diagonal block
    /// (block row = min, block col = max), or usize::MAX
    edge_pos: Vec<usize>,
    /// per scalar column: value index of its first entry
    d: usize,
}

impl Structure {
    /// Value index of entry (block row `br`, row `a`) in scalar column `col`
    /// given the block's position `p` (index of the block in the block column).
    fn build(nfree: usize, d: usize, pairs: &[(usize, usize)]) -> (Structure, Vec<usize>) {
        // block rows per block column (upper: r < c), plus the diagonal
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); nfree];
        for &(r, c) in pairs {
            if r != usize::MAX {
                cols[c].push(r);
            }
        }
        for (c, v) in cols.iter_mut().enumerate() {
            v.sort_unstable();
            v.dedup();
            v.push(c);
        }
        let n = nfree * d;
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for (c, v) in cols.iter().enumerate() {
            for a in 0..d {
                for &r in &v[..v.len() - 1] {
                    row_idx.extend((0..d).map(|b| r * d + b));
                }
                row_idx.extend((0..=a).map(|b| c * d + b));
                col_ptr.push(row_idx.len());
            }
        }
        let diag_pos = (0..nfree)
            .map(|c| col_ptr[c * d] + (cols[c].len() - 1) * d)
            .collect();
        let pos = pairs
            .iter()
            .map(|&(r, c)| {
                if r == usize::MAX {
                    usize::MAX
                } else {
                    let p = cols[c].binary_search(&r).unwrap();
                    col_ptr[c * d] + p * d
                }
            })
            .collect();
        (
            Structure {
                n,
                col_ptr,
                row_idx,
                diag_pos,
                edge_pos: Vec::new(),
                d,
            },
            pos,
        )
    }

    /// Value index of `(row a of the block, column b of the block)` for an
    /// off-diagonal block at `pos` in block column `c`.
    #[inline]
    fn off(&self, pos: usize, c: usize, a: usize, b: usize) -> usize {
        // column c*d + b starts at col_ptr[c*d+b]; the block's rows start at the
        // same offset within every column of the block column
        self.col_ptr[c * self.d + b] + (pos - self.col_ptr[c * self.d]) + a
    }

    #[inline]
    fn diag(&self, c: usize, a: usize, b: usize) -> usize {
        // a ≤ b
        self.col_ptr[c * self.d + b] + (self.diag_pos[c] - self.col_ptr[c * self.d]) + a
    }

    /// `y = H x` with `H` symmetric stored as its upper triangle.
    fn sym_mul(&self, vals: &[f64], x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..self.n {
            let range = self.col_ptr[j]..self.col_ptr[j + 1];
            for (&i, &v) in self.row_idx[range.clone()].iter().zip(&vals[range]) {
                y[i] += v * x[j];
                if i != j {
                    y[j] += v * x[i];
                }
            }
        }
    }
}

struct Linearized<G: LieGroup<Scalar = f64>> {
    // per edge: weighted blocks Hii, Hij, Hjj and gradients bi, bj
    hii: G::Jacobian,
    hij: G::Jacobian,
    hjj: G::Jacobian,
    bi: G::Tangent,
    bj: G::Tangent,
}

fn linearize_edge<G: LieGroup<Scalar = f64>>(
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

#[inline]
fn mat_mul_g<G: LieGroup<Scalar = f64>>(a: &G::Jacobian, b: &G::Jacobian) -> G::Jacobian {
    liekit::lie::mat_mul::<f64, G::Jacobian>(a, b, G::DOF)
}

/// Solves the problem. Errors name the bad input (index out of range,
/// non-finite values, mismatched lengths).
pub fn solve<G: LieGroup<Scalar = f64> + Send + Sync>(
    p: &Problem<G>,
    opt: &Options,
) -> Result<Solution<G>, SolveError>
where
    G::Jacobian: Send + Sync,
    G::Tangent: Send + Sync,
{
    let t0 = Instant::now();
    let d = G::DOF;
    let nv = p.x0.len();
    validate(p)?;
    // free-variable numbering
    let mut free = vec![usize::MAX; nv];
    let mut nfree = 0;
    for (fk, &is_fixed) in free.iter_mut().zip(&p.fixed) {
        if !is_fixed {
            *fk = nfree;
            nfree += 1;
        }
    }
    let mut x = p.x0.clone();
    let mut history = History::default();
    let f0 = cost(p, &x, opt.robust);
    let push = |h: &mut History, it: usize, c: f64, s: f64, dmp: f64, lt: f64, ft: f64| {
        h.iteration.push(it as f64);
        h.cost.push(c);
        h.step_norm.push(s);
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
    if nfree == 0 || f0 <= opt.abs_tol || opt.max_iterations == 0 {
        return Ok(Solution {
            x,
            history,
            converged: nfree == 0 || f0 <= opt.abs_tol,
        });
    }
    // block pairs (upper: row < col) per edge
    let pairs: Vec<(usize, usize)> = p
        .edges
        .iter()
        .map(|&(i, j)| {
            let (fi, fj) = (free[i], free[j]);
            if fi == usize::MAX || fj == usize::MAX || fi == fj {
                (usize::MAX, 0)
            } else {
                (fi.min(fj), fi.max(fj))
            }
        })
        .collect();
    let (mut st, pos) = Structure::build(nfree, d, &pairs);
    st.edge_pos = pos;
    let n = st.n;
    let nnz = st.row_idx.len();
    let sym = SymbolicSparseColMatRef::new_checked(n, n, &st.col_ptr, None, &st.row_idx);
    // AMD on the block graph (nfree nodes, not nfree·dof), expanded to the
    // scalar unknowns: cheaper, and every block stays contiguous, so the
    // supernodes of the factor hold whole variables.
    let (bcol_ptr, brow_idx) = block_pattern(nfree, &pairs);
    let mut bfwd = vec![0usize; nfree];
    let mut binv = vec![0usize; nfree];
    {
        let bsym = SymbolicSparseColMatRef::new_checked(nfree, nfree, &bcol_ptr, None, &brow_idx);
        let mut amd_mem = MemBuffer::new(amd::order_scratch::<usize>(nfree, brow_idx.len()));
        amd::order(
            &mut bfwd,
            &mut binv,
            bsym,
            amd::Control::default(),
            MemStack::new(&mut amd_mem),
        )
        .map_err(|e| SolveError(format!("AMD ordering failed: {e:?}")))?;
    }
    let fwd: Vec<usize> = (0..n).map(|k| bfwd[k / d] * d + k % d).collect();
    let inv: Vec<usize> = (0..n).map(|k| binv[k / d] * d + k % d).collect();
    let symbolic: SymbolicCholesky<usize> = factorize_symbolic_cholesky(
        sym,
        Side::Upper,
        SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n)),
        CholeskySymbolicParams {
            // SE(3)/SO(3)-sized blocks: supernodal always (measured faster on
            // parking-garage and sphere2500: 6×6 blocks make wide supernodes);
            // smaller blocks: faer's flop-ratio heuristic (intel: simplicial)
            supernodal_flop_ratio_threshold: if d >= 6 {
                SupernodalThreshold::FORCE_SUPERNODAL
            } else {
                SupernodalThreshold::AUTO
            },
            ..Default::default()
        },
    )
    .map_err(|e| SolveError(format!("symbolic factorization failed: {e:?}")))?;
    let mut l_values = vec![0.0f64; symbolic.len_val()];
    let mut mem = MemBuffer::new(
        symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq)),
    );

    let mut h = vec![0.0f64; nnz];
    let mut b = vec![0.0f64; n];
    let mut hd = vec![0.0f64; nnz];
    let mut delta = vec![0.0f64; n];
    let mut hv = vec![0.0f64; n];
    let mut nu = 2.0f64;
    let mut f = f0;
    let mut converged = false;
    let diag_idx: Vec<usize> = (0..n).map(|c| st.diag(c / d, c % d, c % d)).collect();

    // per-edge blocks, allocated once and overwritten every iteration
    let mut lin: Vec<Linearized<G>> = (0..p.edges.len())
        .map(|_| Linearized {
            hii: G::Jacobian::zeroed(),
            hij: G::Jacobian::zeroed(),
            hjj: G::Jacobian::zeroed(),
            bi: G::Tangent::zeroed(),
            bj: G::Tangent::zeroed(),
        })
        .collect();
    for it in 1..=opt.max_iterations {
        // ---- linearize and assemble
        let tl = Instant::now();
        lin.par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(k, l)| {
                let (i, j) = p.edges[k];
                *l = linearize_edge(&x[i], &x[j], &p.z[k], &p.info[k], opt.robust);
            });
        h.iter_mut().for_each(|v| *v = 0.0);
        b.iter_mut().for_each(|v| *v = 0.0);
        let add_diag = |h: &mut [f64], c: usize, m: &[f64]| {
            for a in 0..d {
                for bb in a..d {
                    h[st.diag(c, a, bb)] += m[a * d + bb];
                }
            }
        };
        for (k, l) in lin.iter().enumerate() {
            let (i, j) = p.edges[k];
            let (fi, fj) = (free[i], free[j]);
            if fi != usize::MAX {
                add_diag(&mut h, fi, l.hii.as_ref());
                for a in 0..d {
                    b[fi * d + a] += l.bi.as_ref()[a];
                }
            }
            if fj != usize::MAX {
                add_diag(&mut h, fj, l.hjj.as_ref());
                for a in 0..d {
                    b[fj * d + a] += l.bj.as_ref()[a];
                }
            }
            if fi != usize::MAX && fj != usize::MAX {
                let hij = l.hij.as_ref();
                if fi == fj {
                    // self-loop: H_ii += Hij + Hijᵀ
                    for a in 0..d {
                        for bb in a..d {
                            h[st.diag(fi, a, bb)] += hij[a * d + bb] + hij[bb * d + a];
                        }
                    }
                } else {
                    let ps = st.edge_pos[k];
                    let (r, c) = (fi.min(fj), fi.max(fj));
                    for a in 0..d {
                        for bb in 0..d {
                            // block (r, c): H_ij if i is the row, else H_ijᵀ
                            let v = if fi == r {
                                hij[a * d + bb]
                            } else {
                                hij[bb * d + a]
                            };
                            h[st.off(ps, c, a, bb)] += v;
                        }
                    }
                }
            }
        }
        for (k, &vi) in p.prior_index.iter().enumerate() {
            let fi = free[vi];
            if fi == usize::MAX {
                continue;
            }
            let (e, j) = prior_residual(&x[vi], &p.prior_z[k]);
            let a = mat_t_mul::<G>(&j, &p.prior_info[k]);
            let hm = mat_mul_g::<G>(&a, &j);
            add_diag(&mut h, fi, hm.as_ref());
            let mut g = G::Tangent::zeroed();
            mat_vec(a.as_ref(), e.as_ref(), d, g.as_mut());
            for r in 0..d {
                b[fi * d + r] += g.as_ref()[r];
            }
        }
        let lin_time = tl.elapsed().as_secs_f64();
        let mut fac_time = 0.0;

        // ---- solve with (H + μ diag(H)) for the given μ; returns false when not PD
        let mut factor_solve = |mu: f64, rhs: &[f64], out: &mut [f64]| -> bool {
            let tf = Instant::now();
            hd.copy_from_slice(&h);
            for &k in &diag_idx {
                let dv = h[k].max(1e-12);
                hd[k] += mu * dv;
            }
            let a = SparseColMatRef::new(sym, &hd);
            let res = symbolic.factorize_numeric_llt::<f64>(
                &mut l_values,
                a,
                Side::Upper,
                LltRegularization {
                    dynamic_regularization_delta: 0.0,
                    dynamic_regularization_epsilon: 0.0,
                },
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            );
            let ok = match res {
                Ok(llt) => {
                    out.copy_from_slice(rhs);
                    let m = MatMut::from_column_major_slice_mut(out, n, 1);
                    llt.solve_in_place_with_conj(Conj::No, m, Par::Seq, MemStack::new(&mut mem));
                    out.iter().all(|v| v.is_finite())
                }
                Err(_) => false,
            };
            fac_time += tf.elapsed().as_secs_f64();
            ok
        };
        let neg_b: Vec<f64> = b.iter().map(|v| -v).collect();
        let bnorm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        if bnorm == 0.0 {
            converged = true;
            push(&mut history, it, f, 0.0, damping, lin_time, fac_time);
            break;
        }

        let mut step_norm = 0.0;
        let mut stop = false;
        // the stopping rule of an accepted step: a relative cost decrease below
        // rel_tol, a cost below abs_tol, or a step below step_tol
        let small_change = |df: f64, fold: f64, f: f64, sn: f64| {
            df < opt.rel_tol * fold || f <= opt.abs_tol || sn < opt.step_tol
        };
        match opt.method {
            Method::GaussNewton => {
                let mu = least_damped(&mut factor_solve, &neg_b, &mut delta);
                stop = mu.is_err();
                damping = mu.unwrap_or_else(|m| m);
                if !stop {
                    let xn = retract(&x, &delta, &free, d);
                    let fnew = cost(p, &xn, opt.robust);
                    step_norm = norm(&delta);
                    let df = f - fnew;
                    x = xn;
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
                let xn = retract(&x, &delta, &free, d);
                let fnew = cost(p, &xn, opt.robust);
                let rho = (f - fnew) / pred;
                if pred > 0.0 && rho > 0.0 && fnew.is_finite() {
                    let df = f - fnew;
                    let fold = f;
                    x = xn;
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
                            let s = radius / sd_norm;
                            for (o, v) in delta.iter_mut().zip(&sd) {
                                *o = s * v;
                            }
                        } else {
                            // sd + β (gn − sd) with ‖·‖ = radius
                            let dvec: Vec<f64> = gn.iter().zip(&sd).map(|(g, s)| g - s).collect();
                            let aa: f64 = dvec.iter().map(|v| v * v).sum();
                            let bb: f64 =
                                2.0 * sd.iter().zip(&dvec).map(|(s, v)| s * v).sum::<f64>();
                            let cc = sd_norm * sd_norm - radius * radius;
                            let beta =
                                (-bb + (bb * bb - 4.0 * aa * cc).max(0.0).sqrt()) / (2.0 * aa);
                            for k in 0..n {
                                delta[k] = sd[k] + beta * dvec[k];
                            }
                        }
                        let sn = norm(&delta);
                        let pred = predicted(&st, &h, &b, &delta, &mut hv);
                        let xn = retract(&x, &delta, &free, d);
                        let fnew = cost(p, &xn, opt.robust);
                        let rho = (f - fnew) / pred;
                        if rho > 0.75 {
                            damping = damping.max(3.0 * sn);
                        } else if rho < 0.25 || !fnew.is_finite() {
                            damping = sn / 4.0;
                        }
                        if pred > 0.0 && rho > 0.0 && fnew.is_finite() {
                            let df = f - fnew;
                            let fold = f;
                            x = xn;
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
        if converged || stop {
            break;
        }
    }
    Ok(Solution {
        x,
        history,
        converged,
    })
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

/// Upper-triangular block pattern (with the diagonal) of `H` as CSC.
fn block_pattern(nfree: usize, pairs: &[(usize, usize)]) -> (Vec<usize>, Vec<usize>) {
    let mut cols: Vec<Vec<usize>> = vec![Vec::new(); nfree];
    for &(r, c) in pairs {
        if r != usize::MAX {
            cols[c].push(r);
        }
    }
    let mut col_ptr = vec![0usize];
    let mut row_idx = Vec::new();
    for (c, v) in cols.iter_mut().enumerate() {
        v.sort_unstable();
        v.dedup();
        row_idx.extend_from_slice(v);
        row_idx.push(c);
        col_ptr.push(row_idx.len());
    }
    (col_ptr, row_idx)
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

fn retract<G: LieGroup<Scalar = f64> + Send + Sync>(
    x: &[G],
    delta: &[f64],
    free: &[usize],
    d: usize,
) -> Vec<G> {
    x.par_iter()
        .with_min_len(512)
        .zip(free.par_iter())
        .map(|(xk, &fk)| {
            if fk == usize::MAX {
                *xk
            } else {
                xk.plus_right(G::Tangent::from_slice(&delta[fk * d..fk * d + d]))
            }
        })
        .collect()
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
