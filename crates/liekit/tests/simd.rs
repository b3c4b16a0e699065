//! The `_wide` batch loops run compiled for AVX2 + FMA where the CPU has them
//! (`batch::simd`); that must not change a single bit of any result. Each
//! kernel is run through `batch::map_wide` / `batch::zip_broadcast_wide` and compared
//! with the same function called element by element here, in code compiled
//! for the baseline target, for every group in float64 and float32. (Built
//! with `-C target-cpu=native` both sides use the same features and the test
//! shows nothing.)

use liekit::batch;
use liekit::{LieGroup, Real, Se2, Se3, So2, So3};

/// Deterministic values in [-2, 2), with some tiny and some near-π entries.
fn values(n: usize, seed: u64) -> Vec<f64> {
    let mut x = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|i| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            match i % 17 {
                0 => (u - 0.5) * 1e-9,
                1 => std::f64::consts::PI * (1.0 - 1e-9 * u),
                _ => 4.0 * u - 2.0,
            }
        })
        .collect()
}

fn bits<T: Real>(v: &[T]) -> Vec<u64> {
    v.iter().map(|f| f.to_f64().to_bits()).collect()
}

#[allow(clippy::type_complexity)]
fn check<G, T, const P: usize, const D: usize, const N: usize, const M: usize, const DD: usize>()
where
    T: Real,
    G: LieGroup<
        Scalar = T,
        Params = [T; P],
        Tangent = [T; D],
        Point = [T; N],
        Matrix = [T; M],
        Jacobian = [T; DD],
    >,
{
    let n = 3001;
    let conv = |v: Vec<f64>| v.into_iter().map(T::from_f64).collect::<Vec<T>>();
    let tau = conv(values(n * D, 1));
    let pts = conv(values(n * N, 2));
    let tau2 = conv(values(n * D, 3));
    let shape = [n];

    let mut params = vec![T::ZERO; n * P];
    batch::map_wide::<T, D, P>(&tau, &mut params, |t| G::exp(t).params());
    let mut other = vec![T::ZERO; n * P];
    batch::map_wide::<T, D, P>(&tau2, &mut other, |t| G::exp(t).params());
    let mut log = vec![T::ZERO; n * D];
    batch::map_wide::<T, P, D>(&params, &mut log, |p| G::from_params_unchecked(p).log());
    let mut inv = vec![T::ZERO; n * P];
    batch::map_wide::<T, P, P>(&params, &mut inv, |p| {
        G::from_params_unchecked(p).inverse().params()
    });
    let mut jac = vec![T::ZERO; n * DD];
    batch::map_wide::<T, D, DD>(&tau, &mut jac, |t| G::right_jacobian(t));
    let mut mat = vec![T::ZERO; n * M];
    batch::map_wide::<T, P, M>(&params, &mut mat, |p| {
        G::from_params_unchecked(p).to_matrix()
    });
    let mut back = vec![T::ZERO; n * P];
    batch::try_map_wide::<T, M, P>(&mat, &mut back, |m| G::from_matrix(m).map(|g| g.params()))
        .unwrap();
    let mut comp = vec![T::ZERO; n * P];
    batch::zip_broadcast_wide::<T, T, P, P, P>(
        &params,
        &shape,
        &other,
        &shape,
        &mut comp,
        &shape,
        |a, b| {
            G::from_params_unchecked(a)
                .compose(&G::from_params_unchecked(b))
                .params()
        },
    );
    let mut betw = vec![T::ZERO; n * P];
    batch::zip_broadcast_wide::<T, T, P, P, P>(
        &params,
        &shape,
        &other,
        &shape,
        &mut betw,
        &shape,
        |a, b| {
            G::from_params_unchecked(a)
                .between(&G::from_params_unchecked(b))
                .params()
        },
    );
    let mut minus = vec![T::ZERO; n * D];
    batch::zip_broadcast_wide::<T, T, P, P, D>(
        &params,
        &shape,
        &other,
        &shape,
        &mut minus,
        &shape,
        |a, b| G::from_params_unchecked(a).minus_left(&G::from_params_unchecked(b)),
    );
    let mut act = vec![T::ZERO; n * N];
    batch::zip_broadcast_wide::<T, T, P, N, N>(
        &params,
        &shape,
        &pts,
        &shape,
        &mut act,
        &shape,
        |a, p| G::from_params_unchecked(a).act(p),
    );

    for i in 0..n {
        let t: [T; D] = tau[i * D..][..D].try_into().unwrap();
        let t2: [T; D] = tau2[i * D..][..D].try_into().unwrap();
        let p: [T; N] = pts[i * N..][..N].try_into().unwrap();
        let x = G::exp(&t);
        let y = G::exp(&t2);
        let at = |v: &[T], w: usize| bits(&v[i * w..][..w]);
        assert_eq!(bits(&x.params()), at(&params, P), "exp {i}");
        assert_eq!(bits(&x.log()), at(&log, D), "log {i}");
        assert_eq!(bits(&x.inverse().params()), at(&inv, P), "inverse {i}");
        assert_eq!(bits(&G::right_jacobian(&t)), at(&jac, DD), "jacobian {i}");
        let m = x.to_matrix();
        assert_eq!(bits(&m), at(&mat, M), "matrix {i}");
        assert_eq!(
            bits(&G::from_matrix(&m).unwrap().params()),
            at(&back, P),
            "from_matrix {i}"
        );
        assert_eq!(bits(&x.compose(&y).params()), at(&comp, P), "compose {i}");
        assert_eq!(bits(&x.between(&y).params()), at(&betw, P), "between {i}");
        assert_eq!(bits(&x.minus_left(&y)), at(&minus, D), "minus {i}");
        assert_eq!(bits(&x.act(&p)), at(&act, N), "act {i}");
    }
}

#[test]
fn simd_kernels_give_the_same_bits_as_scalar_code() {
    check::<So2<f64>, f64, 2, 1, 2, 4, 1>();
    check::<Se2<f64>, f64, 4, 3, 2, 9, 9>();
    check::<So3<f64>, f64, 4, 3, 3, 9, 9>();
    check::<Se3<f64>, f64, 7, 6, 3, 16, 36>();
    check::<So2<f32>, f32, 2, 1, 2, 4, 1>();
    check::<Se2<f32>, f32, 4, 3, 2, 9, 9>();
    check::<So3<f32>, f32, 4, 3, 3, 9, 9>();
    check::<Se3<f32>, f32, 7, 6, 3, 16, 36>();
}
