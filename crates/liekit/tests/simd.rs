//! The `_wide` batch loops run compiled for AVX2 + FMA where the CPU has them
//! (`batch::simd`); that must not change a single bit of any result. Each
//! kernel is run through `batch::map_wide` / `batch::zip_broadcast_wide` and compared
//! with the same function called element by element here, in code compiled
//! for the baseline target.

use liekit::batch;
use liekit::{LieGroup, Se2, Se3, So2, So3};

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

fn check<G, const P: usize, const D: usize, const N: usize, const M: usize>()
where
    G: LieGroup<
        Scalar = f64,
        Params = [f64; P],
        Tangent = [f64; D],
        Point = [f64; N],
        Matrix = [f64; M],
    >,
{
    let n = 3001;
    let tau = values(n * D, 1);
    let pts = values(n * N, 2);
    let tau2 = values(n * D, 3);

    let mut params = vec![0.0; n * P];
    batch::map_wide::<f64, D, P>(&tau, &mut params, |t| G::exp(t).params());
    let mut other = vec![0.0; n * P];
    batch::map_wide::<f64, D, P>(&tau2, &mut other, |t| G::exp(t).params());
    let mut log = vec![0.0; n * D];
    batch::map_wide::<f64, P, D>(&params, &mut log, |p| G::from_params_unchecked(p).log());
    let mut mat = vec![0.0; n * M];
    batch::map_wide::<f64, P, M>(&params, &mut mat, |p| {
        G::from_params_unchecked(p).to_matrix()
    });
    let mut comp = vec![0.0; n * P];
    let shape = [n];
    batch::zip_broadcast_wide::<f64, f64, P, P, P>(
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
    let mut act = vec![0.0; n * N];
    batch::zip_broadcast_wide::<f64, f64, P, N, N>(
        &params,
        &shape,
        &pts,
        &shape,
        &mut act,
        &shape,
        |a, p| G::from_params_unchecked(a).act(p),
    );

    for i in 0..n {
        let t: [f64; D] = tau[i * D..][..D].try_into().unwrap();
        let t2: [f64; D] = tau2[i * D..][..D].try_into().unwrap();
        let p: [f64; N] = pts[i * N..][..N].try_into().unwrap();
        let x = G::exp(&t);
        let y = G::exp(&t2);
        let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&x.params()), bits(&params[i * P..][..P]), "exp {i}");
        assert_eq!(bits(&x.log()), bits(&log[i * D..][..D]), "log {i}");
        assert_eq!(bits(&x.to_matrix()), bits(&mat[i * M..][..M]), "matrix {i}");
        assert_eq!(
            bits(&x.compose(&y).params()),
            bits(&comp[i * P..][..P]),
            "compose {i}"
        );
        assert_eq!(bits(&x.act(&p)), bits(&act[i * N..][..N]), "act {i}");
    }
}

#[test]
fn simd_kernels_give_the_same_bits_as_scalar_code() {
    check::<So2<f64>, 2, 1, 2, 4>();
    check::<Se2<f64>, 4, 3, 2, 9>();
    check::<So3<f64>, 4, 3, 3, 9>();
    check::<Se3<f64>, 7, 6, 3, 16>();
}
