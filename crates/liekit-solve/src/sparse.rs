//! The sparse normal equations: the block structure of `H` (upper triangle,
//! one block row and column per free variable, blocks of each variable's
//! dimension), the fill-reducing ordering, and the sparse Cholesky
//! factorization `LLᵀ` of `H + μ diag(H)` from faer.
//!
//! Storage: `H` is a compressed-sparse-column matrix of its upper triangle.
//! Scalar column `b` of block column `c` holds, in order, the rows of each
//! off-diagonal block `(r, c)` (`r < c`, `r` increasing; all of the block's
//! rows) and then the rows `0..=b` of the diagonal block. Every scalar column
//! of a block column therefore starts with the same layout, so the entry
//! `(a, b)` of block `(r, c)` is at `col_ptr[off[c] + b] + rel(r, c) + a`,
//! with `rel` the block's row offset within the column (the same for every `b`).
//!
//! Ordering: AMD (Amestoy, Davis, Duff 1996) on the block graph, one node per
//! free variable, expanded to the unknowns of each variable: cheaper than AMD on
//! the scalar graph, and every variable's unknowns stay contiguous, so the
//! supernodes of the factor hold whole variables. The symbolic factorization is
//! computed once per solve; only the numeric factorization runs per iteration.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::linalg::{amd, SupernodalThreshold};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use crate::SolveError;

/// The sparsity structure of `H` (upper triangle, free variables only).
pub(crate) struct Structure {
    /// Number of scalar unknowns.
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
    /// Per free variable: its first scalar unknown.
    pub off: Vec<usize>,
    /// Per free variable: its dimension.
    pub dim: Vec<usize>,
    /// Per block column `c`: the off-diagonal block rows `r < c`, increasing,
    /// each with its row offset within the column.
    rows: Vec<Vec<(usize, usize)>>,
    /// Per block column: the row offset of the diagonal block.
    diag_rel: Vec<usize>,
}

impl Structure {
    /// The structure for free variables of dimensions `dims` coupled by the
    /// block pairs `pairs` (`(r, c)` with `r < c`; duplicates allowed).
    pub fn build(dims: &[usize], pairs: &[(usize, usize)]) -> Structure {
        let nb = dims.len();
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); nb];
        for &(r, c) in pairs {
            debug_assert!(r < c);
            cols[c].push(r);
        }
        let mut off = Vec::with_capacity(nb);
        let mut n = 0;
        for &d in dims {
            off.push(n);
            n += d;
        }
        let mut rows = Vec::with_capacity(nb);
        let mut diag_rel = Vec::with_capacity(nb);
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for (c, v) in cols.iter_mut().enumerate() {
            v.sort_unstable();
            v.dedup();
            let mut rel = 0;
            let mut list = Vec::with_capacity(v.len());
            for &r in v.iter() {
                list.push((r, rel));
                rel += dims[r];
            }
            for b in 0..dims[c] {
                for &r in v.iter() {
                    row_idx.extend(off[r]..off[r] + dims[r]);
                }
                row_idx.extend(off[c]..=off[c] + b);
                col_ptr.push(row_idx.len());
            }
            rows.push(list);
            diag_rel.push(rel);
        }
        Structure {
            n,
            col_ptr,
            row_idx,
            off,
            dim: dims.to_vec(),
            rows,
            diag_rel,
        }
    }

    /// The row offset of the off-diagonal block `(r, c)`, `r < c`, within its
    /// block column (the block must be in the structure).
    #[inline]
    pub fn block(&self, r: usize, c: usize) -> usize {
        let list = &self.rows[c];
        let k = list
            .binary_search_by_key(&r, |&(row, _)| row)
            .expect("block in the structure");
        list[k].1
    }

    /// Value index of entry `(a, b)` of the block with row offset `rel` in
    /// block column `c`.
    #[inline]
    pub fn at(&self, c: usize, rel: usize, a: usize, b: usize) -> usize {
        self.col_ptr[self.off[c] + b] + rel + a
    }

    /// Value index of entry `(a, b)`, `a ≤ b`, of the diagonal block `c`.
    #[inline]
    pub fn diag(&self, c: usize, a: usize, b: usize) -> usize {
        self.at(c, self.diag_rel[c], a, b)
    }

    /// Adds the `dim[r] × dim[c]` row-major block `m` to block `(r, c)` of the
    /// symmetric `H` (any `r`, `c`: `r > c` adds `mᵀ` to `(c, r)`; `r = c`
    /// adds the upper triangle of `m`, which must then be symmetric).
    pub fn add(&self, h: &mut [f64], r: usize, c: usize, m: &[f64]) {
        let (dr, dc) = (self.dim[r], self.dim[c]);
        if r == c {
            for a in 0..dr {
                for b in a..dc {
                    h[self.diag(c, a, b)] += m[a * dc + b];
                }
            }
        } else if r < c {
            let rel = self.block(r, c);
            for a in 0..dr {
                for b in 0..dc {
                    h[self.at(c, rel, a, b)] += m[a * dc + b];
                }
            }
        } else {
            let rel = self.block(c, r);
            for a in 0..dr {
                for b in 0..dc {
                    h[self.at(r, rel, b, a)] += m[a * dc + b];
                }
            }
        }
    }

    /// `y = H x` with `H` symmetric stored as its upper triangle.
    pub fn sym_mul(&self, vals: &[f64], x: &[f64], y: &mut [f64]) {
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

    /// Value indices of the scalar diagonal entries.
    pub fn diagonal(&self) -> Vec<usize> {
        (0..self.dim.len())
            .flat_map(|c| (0..self.dim[c]).map(move |a| (c, a)))
            .map(|(c, a)| self.diag(c, a, a))
            .collect()
    }

    /// The block pattern (upper triangle with the diagonal) as CSC.
    fn block_pattern(&self) -> (Vec<usize>, Vec<usize>) {
        let mut col_ptr = vec![0usize];
        let mut row_idx = Vec::new();
        for (c, v) in self.rows.iter().enumerate() {
            row_idx.extend(v.iter().map(|&(r, _)| r));
            row_idx.push(c);
            col_ptr.push(row_idx.len());
        }
        (col_ptr, row_idx)
    }
}

/// The sparse Cholesky factorization of `H + μ diag(H)`: the ordering and the
/// symbolic factorization, computed once, and the numeric factor's storage.
pub(crate) struct Factorizer<'a> {
    /// `H`'s pattern (checked once, in [`Factorizer::new`]).
    sym: SymbolicSparseColMatRef<'a, usize>,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    mem: MemBuffer,
    hd: Vec<f64>,
    diag_idx: Vec<usize>,
}

impl<'a> Factorizer<'a> {
    /// AMD on the block graph and the symbolic factorization of `st`.
    /// `force_supernodal`: a supernodal factorization whatever faer's flop
    /// heuristic says (6-dof blocks make wide supernodes: measured faster on
    /// parking-garage and sphere2500; smaller blocks use the heuristic).
    pub fn new(st: &'a Structure, force_supernodal: bool) -> Result<Factorizer<'a>, SolveError> {
        let n = st.n;
        let nb = st.dim.len();
        let (bcol_ptr, brow_idx) = st.block_pattern();
        let mut bfwd = vec![0usize; nb];
        let mut binv = vec![0usize; nb];
        {
            let bsym = SymbolicSparseColMatRef::new_checked(nb, nb, &bcol_ptr, None, &brow_idx);
            let mut amd_mem = MemBuffer::new(amd::order_scratch::<usize>(nb, brow_idx.len()));
            amd::order(
                &mut bfwd,
                &mut binv,
                bsym,
                amd::Control::default(),
                MemStack::new(&mut amd_mem),
            )
            .map_err(|e| SolveError(format!("AMD ordering failed: {e:?}")))?;
        }
        // bfwd[new block] = old block; expanded to the scalar unknowns
        let mut fwd = Vec::with_capacity(n);
        for &ob in &bfwd {
            fwd.extend(st.off[ob]..st.off[ob] + st.dim[ob]);
        }
        let mut inv = vec![0usize; n];
        for (new, &old) in fwd.iter().enumerate() {
            inv[old] = new;
        }
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &st.col_ptr, None, &st.row_idx);
        let symbolic = factorize_symbolic_cholesky(
            sym,
            Side::Upper,
            SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n)),
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: if force_supernodal {
                    SupernodalThreshold::FORCE_SUPERNODAL
                } else {
                    SupernodalThreshold::AUTO
                },
                ..Default::default()
            },
        )
        .map_err(|e| SolveError(format!("symbolic factorization failed: {e:?}")))?;
        let l_values = vec![0.0f64; symbolic.len_val()];
        let mem = MemBuffer::new(
            symbolic
                .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
                .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq)),
        );
        Ok(Factorizer {
            sym,
            symbolic,
            l_values,
            mem,
            hd: vec![0.0; st.row_idx.len()],
            diag_idx: st.diagonal(),
        })
    }

    /// Solves `(H + μ diag(H)) out = rhs` (diagonal entries clamped below at
    /// 1e-12 in the damping term); `false` when the matrix is not numerically
    /// positive definite or the solution is not finite.
    pub fn solve(&mut self, h: &[f64], mu: f64, rhs: &[f64], out: &mut [f64]) -> bool {
        let n = self.sym.nrows();
        self.hd.copy_from_slice(h);
        for &k in &self.diag_idx {
            self.hd[k] += mu * h[k].max(1e-12);
        }
        let a = SparseColMatRef::new(self.sym, &self.hd);
        let res = self.symbolic.factorize_numeric_llt::<f64>(
            &mut self.l_values,
            a,
            Side::Upper,
            LltRegularization {
                dynamic_regularization_delta: 0.0,
                dynamic_regularization_epsilon: 0.0,
            },
            Par::Seq,
            MemStack::new(&mut self.mem),
            Default::default(),
        );
        match res {
            Ok(llt) => {
                out.copy_from_slice(rhs);
                let m = MatMut::from_column_major_slice_mut(out, n, 1);
                llt.solve_in_place_with_conj(Conj::No, m, Par::Seq, MemStack::new(&mut self.mem));
                out.iter().all(|v| v.is_finite())
            }
            Err(_) => false,
        }
    }
}
