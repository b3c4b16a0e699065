//! The bindings every group shares, written once as a macro and instantiated per
//! group: `{g}_exp`, `{g}_log`, `{g}_compose`, `{g}_inverse`, `{g}_act`,
//! `{g}_as_matrix`, `{g}_from_matrix`, `{g}_from_params`, `{g}_hat`, `{g}_vee`.
//!
//! Each is one core call of the [`LieGroup`] interface mapped over a batch.

use crate::{
    bad, binary, binary_out, check_finite, freeze, new_out, out_slice, run, unary, unary_out,
    Dtype, Float, Input,
};
use liekit::batch;
use liekit::{LieGroup, Se2, Se3, So2, So3};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

/// Generic kernels over a group `G` with `P` params, `D` tangent coordinates,
/// `N`-dimensional points and an `M`-entry (flattened) matrix.
pub(crate) struct Kernels;

impl Kernels {
    pub(crate) fn exp<'py, G, T: Float, const D: usize, const P: usize>(
        py: Python<'py>,
        v: &Bound<'py, PyAny>,
        name: &str,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        G: LieGroup<Scalar = T, Tangent = [T; D], Params = [T; P]>,
    {
        let inp = Input::<T>::new(v, &format!("{name}s"), &[D])?;
        check_finite(name, &inp, D)?;
        let out = new_out::<T>(py, inp.batch, &[P]);
        let o = out_slice(&out);
        let data = inp.data();
        run(py, inp.len(), || {
            batch::map::<T, D, P>(data, o, |t| G::exp(t).params())
        });
        Ok(freeze(out))
    }

    /// `f(a[i], b[i])` over two broadcast batches of parameters (`P` each),
    /// `O` outputs per element, in the wide loop: compose, between, minus.
    pub(crate) fn pair<'py, T: Float, const P: usize, const O: usize>(
        py: Python<'py>,
        a: &Bound<'py, PyAny>,
        b: &Bound<'py, PyAny>,
        name: &str,
        f: impl Fn(&[T; P], &[T; P]) -> [T; O] + Send + Sync,
    ) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
        let x = Input::<T>::new(a, name, &[P])?;
        let y = Input::<T>::new(b, name, &[P])?;
        binary_out::<T, T, P, P, O, true>(py, &x, &y, &[O], None, f)
    }

    /// `from_params` (normalizing) or `from_matrix` (validating, projecting).
    pub(crate) fn construct<'py, G, T: Float, const A: usize, const P: usize, const W: bool>(
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        name: &str,
        tail: &[usize],
        f: impl Fn(&[T; A]) -> Result<G, &'static str> + Send + Sync,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        G: LieGroup<Scalar = T, Params = [T; P]>,
    {
        let plural = if name == "matrix" {
            "matrices".to_string()
        } else {
            format!("{name}s")
        };
        let inp = Input::<T>::new(x, &plural, tail)?;
        let out = new_out::<T>(py, inp.batch, &[P]);
        let o = out_slice(&out);
        let data = inp.data();
        run(py, inp.len(), || {
            batch::try_map_with::<T, A, P, W>(data, o, |m| f(m).map(|g| g.params()))
        })
        .map_err(|e| bad(name, inp.batch, e))?;
        Ok(freeze(out))
    }
}

/// `y = M[:N, :N] v (+ M[:N, N])` for a flattened `M × M` matrix: the action of
/// a group element through its matrix (rotation, or homogeneous rigid motion),
/// each row a left-to-right dot product.
#[inline(always)]
fn affine<T: liekit::Real, const N: usize, const M: usize>(m: &[T], v: &[T; N]) -> [T; N] {
    let mut y = [T::ZERO; N];
    for (i, yi) in y.iter_mut().enumerate() {
        let row = &m[i * M..i * M + M];
        let mut s = row[0] * v[0];
        for j in 1..N {
            s += row[j] * v[j];
        }
        if M > N {
            s += row[N];
        }
        *yi = s;
    }
    y
}

/// The action of one element `g` (with matrix `m`) on `v`, as every
/// one-element path computes it: [`affine`], falling back to `act` (which
/// rescales) should a huge point overflow.
#[inline(always)]
pub(crate) fn act_one<G, T: liekit::Real, const N: usize, const M: usize>(
    g: &G,
    m: &[T],
    v: &[T; N],
) -> [T; N]
where
    G: LieGroup<Scalar = T, Point = [T; N]>,
{
    let y = affine::<T, N, M>(m, v);
    if y.iter().all(|c| c.is_finite()) {
        y
    } else {
        g.act(v)
    }
}

fn dtype(x: &Bound<'_, PyAny>, name: &str) -> PyResult<Dtype> {
    crate::dtype_of(x, name)
}

/// Calls `go::<f64>` or `go::<f32>` by the dtype of the array `$x`.
macro_rules! by_dtype {
    ($x:expr, $name:expr, $go:ident($($arg:expr),*)) => {
        match dtype($x, $name)? {
            Dtype::F64 => $go::<f64>($($arg),*),
            Dtype::F32 => $go::<f32>($($arg),*),
        }
    };
}

/// A binding mapping tangent vectors `(..., dof)` to `(..., dof, dof)` matrices.
macro_rules! tangent_matrix_fn {
    ($name:ident, $G:ident, $D:literal, $DD:literal, $method:ident, $doc:literal) => {
        #[doc = concat!("The ", $doc, " of tangent vectors `(..., dof)`.")]
        #[pyfunction]
        pub(crate) fn $name<'py>(
            py: Python<'py>,
            v: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                v: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let inp = Input::<T>::new(v, "tangent vectors", &[$D])?;
                check_finite("tangent vector", &inp, $D)?;
                let out = new_out::<T>(py, &inp.batch, &[$D, $D]);
                let o = out_slice(&out);
                let data = inp.data();
                run(py, inp.len(), || {
                    batch::map_wide::<T, $D, $DD>(data, o, |t| $G::<T>::$method(t))
                });
                Ok(out.into_any())
            }
            by_dtype!(v, "tangent vectors", go(py, v))
        }
    };
}

/// A binding `$name(a, b)` returning the parameters of `a.$method(b)` over two
/// broadcast batches of parameters (compose, between).
macro_rules! params_pair_fn {
    ($name:ident, $G:ident, $P:literal, $pname:literal, $method:ident, $doc:literal) => {
        #[doc = $doc]
        #[pyfunction]
        pub(crate) fn $name<'py>(
            py: Python<'py>,
            a: &Bound<'py, PyAny>,
            b: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                a: &Bound<'py, PyAny>,
                b: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                Kernels::pair::<T, $P, $P>(py, a, b, concat!($pname, "s"), |p, q| {
                    $G::<T>::from_params_unchecked(p)
                        .$method(&$G::<T>::from_params_unchecked(q))
                        .params()
                })
                .map(freeze)
            }
            by_dtype!(a, concat!($pname, "s"), go(py, a, b))
        }
    };
}

macro_rules! group_bindings {
    (
        $G:ident, params = $P:literal, dof = $D:literal, point = $N:literal,
        matrix = [$M:literal, $MM:literal], jac = [$DD:literal, $AW:literal],
        pname = $pname:literal, tname = $tname:literal,
        fns = [$exp:ident, $log:ident, $compose:ident, $inverse:ident, $act:ident,
               $as_matrix:ident, $from_matrix:ident, $from_params:ident, $hat:ident, $vee:ident],
        jacs = [$adjoint:ident, $ad:ident, $rjac:ident, $rjac_inv:ident, $ljac:ident,
                $ljac_inv:ident, $act_jac:ident],
        ops = [$between:ident, $minus:ident]
    ) => {
        params_pair_fn!(
            $between,
            $G,
            $P,
            $pname,
            between,
            "`a⁻¹ ∘ b` (the motion from `a` to `b`), broadcast: the group's fused \
             `between` (SE(n): the translations are subtracted before the one rotation)."
        );

        /// `a ⊖ b`, broadcast: `Log(b⁻¹ ∘ a)` (right) or `Log(a ∘ b⁻¹)` (`left`),
        /// the group's fused `minus_right` / `minus_left`.
        #[pyfunction]
        #[pyo3(signature = (a, b, left=false))]
        pub(crate) fn $minus<'py>(
            py: Python<'py>,
            a: &Bound<'py, PyAny>,
            b: &Bound<'py, PyAny>,
            left: bool,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                a: &Bound<'py, PyAny>,
                b: &Bound<'py, PyAny>,
                left: bool,
            ) -> PyResult<Bound<'py, PyAny>> {
                Kernels::pair::<T, $P, $D>(py, a, b, concat!($pname, "s"), |p, q| {
                    let (x, y) = (
                        $G::<T>::from_params_unchecked(p),
                        $G::<T>::from_params_unchecked(q),
                    );
                    if left {
                        x.minus_left(&y)
                    } else {
                        x.minus_right(&y)
                    }
                })
                .map(|a| a.into_any())
            }
            by_dtype!(a, concat!($pname, "s"), go(py, a, b, left))
        }

        /// Adjoint matrices `(..., dof, dof)` of elements.
        #[pyfunction]
        pub(crate) fn $adjoint<'py>(
            py: Python<'py>,
            x: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                unary::<T, $P, $DD>(py, x, concat!($pname, "s"), &[$D, $D], |p| {
                    $G::<T>::from_params_unchecked(p).adjoint()
                })
                .map(|a| a.into_any())
            }
            by_dtype!(x, concat!($pname, "s"), go(py, x))
        }

        tangent_matrix_fn!($ad, $G, $D, $DD, ad, "small adjoints `(..., dof, dof)`");
        tangent_matrix_fn!($rjac, $G, $D, $DD, right_jacobian, "right Jacobians");
        tangent_matrix_fn!(
            $rjac_inv,
            $G,
            $D,
            $DD,
            right_jacobian_inv,
            "inverse right Jacobians"
        );
        tangent_matrix_fn!($ljac, $G, $D, $DD, left_jacobian, "left Jacobians");
        tangent_matrix_fn!(
            $ljac_inv,
            $G,
            $D,
            $DD,
            left_jacobian_inv,
            "inverse left Jacobians"
        );

        /// The action with its Jacobians, packed per element as
        /// `[p' (N), ∂p'/∂X (N×D), ∂p'/∂p (N×N)]`, broadcast.
        #[pyfunction]
        pub(crate) fn $act_jac<'py>(
            py: Python<'py>,
            x: &Bound<'py, PyAny>,
            p: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
                p: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let g = Input::<T>::new(x, concat!($pname, "s"), &[$P])?;
                let pts = Input::<T>::new(p, "points", &[$N])?;
                binary::<T, T, $P, $N, $AW>(py, &g, &pts, &[$AW], |q, v| {
                    let g = $G::<T>::from_params_unchecked(q);
                    let y = g.act(v);
                    let (jg, jp) = g.act_jacobians(v);
                    let mut out = [T::ZERO; $AW];
                    out[..$N].copy_from_slice(&y);
                    out[$N..$N + $N * $D].copy_from_slice(&jg);
                    out[$N + $N * $D..].copy_from_slice(&jp);
                    out
                })
                .map(|a| a.into_any())
            }
            by_dtype!(x, concat!($pname, "s"), go(py, x, p))
        }

        /// Parameters from tangent vectors: the exponential map.
        #[pyfunction]
        pub(crate) fn $exp<'py>(
            py: Python<'py>,
            v: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            match dtype(v, concat!($tname, "s"))? {
                Dtype::F64 => Kernels::exp::<$G<f64>, f64, $D, $P>(py, v, $tname),
                Dtype::F32 => Kernels::exp::<$G<f32>, f32, $D, $P>(py, v, $tname),
            }
        }

        /// Tangent vectors of parameters: the (principal) logarithm map.
        #[pyfunction]
        #[pyo3(signature = (x, out=None))]
        pub(crate) fn $log<'py>(
            py: Python<'py>,
            x: &Bound<'py, PyAny>,
            out: Option<&Bound<'py, PyAny>>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
                out: Option<&Bound<'py, PyAny>>,
            ) -> PyResult<Bound<'py, PyAny>> {
                unary_out::<T, $P, $D, false>(py, x, concat!($pname, "s"), &[$D], out, |p| {
                    $G::<T>::from_params_unchecked(p).log()
                })
                .map(|a| a.into_any())
            }
            by_dtype!(x, concat!($pname, "s"), go(py, x, out))
        }

        params_pair_fn!(
            $compose,
            $G,
            $P,
            $pname,
            compose,
            "Group products, broadcast."
        );

        /// Inverses.
        #[pyfunction]
        pub(crate) fn $inverse<'py>(
            py: Python<'py>,
            x: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                unary_out::<T, $P, $P, true>(py, x, concat!($pname, "s"), &[$P], None, |p| {
                    $G::<T>::from_params_unchecked(p).inverse().params()
                })
                .map(freeze)
            }
            by_dtype!(x, concat!($pname, "s"), go(py, x))
        }

        /// The action on points, broadcast.
        #[pyfunction]
        #[pyo3(signature = (x, p, out=None))]
        pub(crate) fn $act<'py>(
            py: Python<'py>,
            x: &Bound<'py, PyAny>,
            p: &Bound<'py, PyAny>,
            out: Option<&Bound<'py, PyAny>>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
                p: &Bound<'py, PyAny>,
                out: Option<&Bound<'py, PyAny>>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let g = Input::<T>::new(x, concat!($pname, "s"), &[$P])?;
                let pts = Input::<T>::new(p, "points", &[$N])?;
                if g.batch.is_empty() {
                    // One element acting on many points: its matrix is built once
                    // and applied as `M p (+ t)`, the same dot products `act`
                    // evaluates (falling back to `act`, which rescales, should
                    // a huge point overflow).
                    let g0 = $G::<T>::from_params_unchecked(g.data().try_into().unwrap());
                    let m = g0.to_matrix();
                    return binary_out::<T, T, $P, $N, $N, false>(
                        py,
                        &g,
                        &pts,
                        &[$N],
                        out,
                        |_, v| act_one::<_, T, $N, $M>(&g0, m.as_ref(), v),
                    )
                    .map(|a| a.into_any());
                }
                binary_out::<T, T, $P, $N, $N, false>(py, &g, &pts, &[$N], out, |q, v| {
                    $G::<T>::from_params_unchecked(q).act(v)
                })
                .map(|a| a.into_any())
            }
            by_dtype!(x, concat!($pname, "s"), go(py, x, p, out))
        }

        /// Matrix representations.
        #[pyfunction]
        #[pyo3(signature = (x, out=None))]
        pub(crate) fn $as_matrix<'py>(
            py: Python<'py>,
            x: &Bound<'py, PyAny>,
            out: Option<&Bound<'py, PyAny>>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
                out: Option<&Bound<'py, PyAny>>,
            ) -> PyResult<Bound<'py, PyAny>> {
                unary_out::<T, $P, $MM, false>(py, x, concat!($pname, "s"), &[$M, $M], out, |p| {
                    $G::<T>::from_params_unchecked(p).to_matrix()
                })
                .map(|a| a.into_any())
            }
            by_dtype!(x, concat!($pname, "s"), go(py, x, out))
        }

        /// Parameters from matrices: validated and projected, or (with
        /// `assume_valid`) converted without checks.
        #[pyfunction]
        #[pyo3(signature = (m, assume_valid=false))]
        pub(crate) fn $from_matrix<'py>(
            py: Python<'py>,
            m: &Bound<'py, PyAny>,
            assume_valid: bool,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                m: &Bound<'py, PyAny>,
                assume_valid: bool,
            ) -> PyResult<Bound<'py, PyAny>> {
                if assume_valid {
                    Kernels::construct::<$G<T>, T, $MM, $P, true>(py, m, "matrix", &[$M, $M], |m| {
                        Ok($G::<T>::from_matrix_unchecked(m))
                    })
                } else {
                    Kernels::construct::<$G<T>, T, $MM, $P, true>(py, m, "matrix", &[$M, $M], |m| {
                        $G::<T>::from_matrix(m)
                    })
                }
            }
            by_dtype!(m, "matrices", go(py, m, assume_valid))
        }

        /// Parameters of any finite non-degenerate scale, normalized.
        #[pyfunction]
        pub(crate) fn $from_params<'py>(
            py: Python<'py>,
            x: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            match dtype(x, concat!($pname, "s"))? {
                Dtype::F64 => Kernels::construct::<$G<f64>, f64, $P, $P, false>(
                    py,
                    x,
                    $pname,
                    &[$P],
                    $G::<f64>::from_params,
                ),
                Dtype::F32 => Kernels::construct::<$G<f32>, f32, $P, $P, false>(
                    py,
                    x,
                    $pname,
                    &[$P],
                    $G::<f32>::from_params,
                ),
            }
        }

        /// Lie algebra matrices of tangent vectors.
        #[pyfunction]
        pub(crate) fn $hat<'py>(
            py: Python<'py>,
            v: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                v: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                unary::<T, $D, $MM>(py, v, "vectors", &[$M, $M], |t| $G::<T>::hat(t))
                    .map(|a| a.into_any())
            }
            by_dtype!(v, "vectors", go(py, v))
        }

        /// Tangent coordinates of Lie algebra matrices.
        #[pyfunction]
        pub(crate) fn $vee<'py>(
            py: Python<'py>,
            m: &Bound<'py, PyAny>,
        ) -> PyResult<Bound<'py, PyAny>> {
            fn go<'py, T: Float>(
                py: Python<'py>,
                m: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let inp = Input::<T>::new(m, "matrices", &[$M, $M])?;
                let out = new_out::<T>(py, &inp.batch, &[$D]);
                let o = out_slice(&out);
                let data = inp.data();
                run(py, inp.len(), || {
                    batch::map::<T, $MM, $D>(data, o, |w| $G::<T>::vee(w))
                });
                Ok(out.into_any())
            }
            by_dtype!(m, "matrices", go(py, m))
        }
    };
}

group_bindings!(
    So2,
    params = 2,
    dof = 1,
    point = 2,
    matrix = [2, 4],
    jac = [1, 8],
    pname = "parameter",
    tname = "tangent vector",
    fns = [
        so2_exp,
        so2_log,
        so2_compose,
        so2_inverse,
        so2_act,
        so2_as_matrix,
        so2_from_matrix,
        so2_from_params,
        so2_hat,
        so2_vee
    ],
    jacs = [
        so2_adjoint,
        so2_ad,
        so2_right_jacobian,
        so2_right_jacobian_inv,
        so2_left_jacobian,
        so2_left_jacobian_inv,
        so2_act_jacobians
    ],
    ops = [so2_between, so2_minus]
);
group_bindings!(
    Se2,
    params = 4,
    dof = 3,
    point = 2,
    matrix = [3, 9],
    jac = [9, 12],
    pname = "parameter",
    tname = "tangent vector",
    fns = [
        se2_exp,
        se2_log,
        se2_compose,
        se2_inverse,
        se2_act,
        se2_as_matrix,
        se2_from_matrix,
        se2_from_params,
        se2_hat,
        se2_vee
    ],
    jacs = [
        se2_adjoint,
        se2_ad,
        se2_right_jacobian,
        se2_right_jacobian_inv,
        se2_left_jacobian,
        se2_left_jacobian_inv,
        se2_act_jacobians
    ],
    ops = [se2_between, se2_minus]
);
group_bindings!(
    So3,
    params = 4,
    dof = 3,
    point = 3,
    matrix = [3, 9],
    jac = [9, 21],
    pname = "quaternion",
    tname = "rotation vector",
    fns = [
        so3_exp,
        so3_log,
        so3_compose,
        so3_inverse,
        so3_act,
        so3_as_matrix,
        so3_from_matrix,
        so3_from_quat,
        so3_hat,
        so3_vee
    ],
    jacs = [
        so3_adjoint,
        so3_ad,
        so3_right_jacobian,
        so3_right_jacobian_inv,
        so3_left_jacobian,
        so3_left_jacobian_inv,
        so3_act_jacobians
    ],
    ops = [so3_between, so3_minus]
);
group_bindings!(
    Se3,
    params = 7,
    dof = 6,
    point = 3,
    matrix = [4, 16],
    jac = [36, 30],
    pname = "parameter",
    tname = "tangent vector",
    fns = [
        se3_exp,
        se3_log,
        se3_compose,
        se3_inverse,
        se3_act,
        se3_as_matrix,
        se3_from_matrix,
        se3_from_params,
        se3_hat,
        se3_vee
    ],
    jacs = [
        se3_adjoint,
        se3_ad,
        se3_right_jacobian,
        se3_right_jacobian_inv,
        se3_left_jacobian,
        se3_left_jacobian_inv,
        se3_act_jacobians
    ],
    ops = [se3_between, se3_minus]
);

/// Registers every group's shared bindings.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    macro_rules! add {
        ($($f:ident),*) => { $( m.add_function(wrap_pyfunction!($f, m)?)?; )* };
    }
    add!(
        so2_exp,
        so2_log,
        so2_compose,
        so2_inverse,
        so2_act,
        so2_as_matrix,
        so2_from_matrix,
        so2_from_params,
        so2_hat,
        so2_vee,
        so2_adjoint,
        so2_ad,
        so2_right_jacobian,
        so2_right_jacobian_inv,
        so2_left_jacobian,
        so2_left_jacobian_inv,
        so2_act_jacobians,
        so2_between,
        so2_minus
    );
    add!(
        se2_exp,
        se2_log,
        se2_compose,
        se2_inverse,
        se2_act,
        se2_as_matrix,
        se2_from_matrix,
        se2_from_params,
        se2_hat,
        se2_vee,
        se2_adjoint,
        se2_ad,
        se2_right_jacobian,
        se2_right_jacobian_inv,
        se2_left_jacobian,
        se2_left_jacobian_inv,
        se2_act_jacobians,
        se2_between,
        se2_minus
    );
    add!(
        so3_exp,
        so3_log,
        so3_compose,
        so3_inverse,
        so3_act,
        so3_as_matrix,
        so3_from_matrix,
        so3_from_quat,
        so3_hat,
        so3_vee,
        so3_adjoint,
        so3_ad,
        so3_right_jacobian,
        so3_right_jacobian_inv,
        so3_left_jacobian,
        so3_left_jacobian_inv,
        so3_act_jacobians,
        so3_between,
        so3_minus
    );
    add!(
        se3_exp,
        se3_log,
        se3_compose,
        se3_inverse,
        se3_act,
        se3_as_matrix,
        se3_from_matrix,
        se3_from_params,
        se3_hat,
        se3_vee,
        se3_adjoint,
        se3_ad,
        se3_right_jacobian,
        se3_right_jacobian_inv,
        se3_left_jacobian,
        se3_left_jacobian_inv,
        se3_act_jacobians,
        se3_between,
        se3_minus
    );
    Ok(())
}
