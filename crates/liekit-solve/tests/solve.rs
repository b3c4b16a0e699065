//! Tests of the solver: finite-difference Jacobians, known optima, convergence.

use liekit::lie::Array;
use liekit::{LieGroup, Se2, Se3};
use liekit_solve::{
    between_residual, cost, solve, solve_with, CustomFactors, Method, Options, Problem, Robust,
    Vectors,
};

/// A deterministic pseudo-random number in [-1, 1).
fn rnd(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn rand_tangent<G: LieGroup<Scalar = f64>>(s: &mut u64, scale: f64) -> G::Tangent {
    G::Tangent::from_fn(|_| scale * rnd(s))
}

fn eye<G: LieGroup<Scalar = f64>>(w: f64) -> G::Jacobian {
    G::Jacobian::from_fn(|k| if k / G::DOF == k % G::DOF { w } else { 0.0 })
}

/// Central differences of e(Xi ⊕ δ, Xj) and e(Xi, Xj ⊕ δ) against the analytic Jacobians.
fn check_fd<G: LieGroup<Scalar = f64>>() {
    let mut s = 7u64;
    for _ in 0..20 {
        let xi = G::exp(&rand_tangent::<G>(&mut s, 1.0));
        let xj = G::exp(&rand_tangent::<G>(&mut s, 1.0));
        let z = G::exp(&rand_tangent::<G>(&mut s, 1.0));
        let (e, ji, jj) = between_residual(&xi, &xj, &z);
        let d = G::DOF;
        let h = 1e-6;
        for c in 0..d {
            let dp = G::Tangent::from_fn(|k| if k == c { h } else { 0.0 });
            let dm = G::Tangent::from_fn(|k| if k == c { -h } else { 0.0 });
            let ei_p = between_residual(&xi.plus_right(&dp), &xj, &z).0;
            let ei_m = between_residual(&xi.plus_right(&dm), &xj, &z).0;
            let ej_p = between_residual(&xi, &xj.plus_right(&dp), &z).0;
            let ej_m = between_residual(&xi, &xj.plus_right(&dm), &z).0;
            for r in 0..d {
                let fi = (ei_p.as_ref()[r] - ei_m.as_ref()[r]) / (2.0 * h);
                let fj = (ej_p.as_ref()[r] - ej_m.as_ref()[r]) / (2.0 * h);
                assert!(
                    (fi - ji.as_ref()[r * d + c]).abs() < 1e-7,
                    "J_i[{r},{c}] {fi} vs {}",
                    ji.as_ref()[r * d + c]
                );
                assert!(
                    (fj - jj.as_ref()[r * d + c]).abs() < 1e-7,
                    "J_j[{r},{c}] {fj} vs {}",
                    jj.as_ref()[r * d + c]
                );
            }
        }
        assert!(e.as_ref().iter().all(|v| v.is_finite()));
    }
}

#[test]
fn between_jacobians_fd_se2() {
    check_fd::<Se2<f64>>();
}

#[test]
fn between_jacobians_fd_se3() {
    check_fd::<Se3<f64>>();
}

/// A circle of poses with odometry and loop closures from the ground truth
/// (no noise): the optimum is the truth, cost 0.
fn consistent_graph<G: LieGroup<Scalar = f64>>(
    n: usize,
    noise_x0: f64,
    noise_z: f64,
    seed: u64,
) -> (Problem<G>, Vec<G>) {
    let mut s = seed;
    let truth: Vec<G> = (0..n)
        .map(|k| {
            let ang = k as f64 * 2.0 * std::f64::consts::PI / n as f64;
            // walk around a circle with a growing heading
            let tau = G::Tangent::from_fn(|c| match (G::DOF, c) {
                (3, 0) => 5.0 * ang.cos(),
                (3, 1) => 5.0 * ang.sin(),
                (3, 2) => ang * 0.9,
                (6, 0) => 5.0 * ang.cos(),
                (6, 1) => 5.0 * ang.sin(),
                (6, 2) => 0.3 * ang,
                (6, 5) => ang * 0.9,
                (6, 3) => 0.1 * ang.sin(),
                _ => 0.0,
            });
            G::exp(&tau)
        })
        .collect();
    let mut edges = Vec::new();
    for k in 0..n - 1 {
        edges.push((k, k + 1));
    }
    for k in (0..n).step_by(5) {
        edges.push((k, (k + n / 2) % n));
        edges.push((k, (k + 3) % n));
    }
    let z: Vec<G> = edges
        .iter()
        .map(|&(i, j)| {
            truth[i]
                .between(&truth[j])
                .plus_right(&rand_tangent::<G>(&mut s, noise_z))
        })
        .collect();
    let x0: Vec<G> = truth
        .iter()
        .map(|t| t.plus_right(&rand_tangent::<G>(&mut s, noise_x0)))
        .collect();
    let mut fixed = vec![false; n];
    fixed[0] = true;
    let mut x0 = x0;
    x0[0] = truth[0];
    let info = (0..edges.len())
        .map(|k| eye::<G>(if k % 2 == 0 { 100.0 } else { 1.0 }))
        .collect();
    (
        Problem {
            x0,
            fixed,
            edges,
            z,
            info,
            prior_index: vec![],
            prior_z: vec![],
            prior_info: vec![],
        },
        truth,
    )
}

fn max_dist<G: LieGroup<Scalar = f64>>(a: &[G], b: &[G]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            x.between(y)
                .log()
                .as_ref()
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
        })
        .fold(0.0, f64::max)
}

fn check_consistent<G: LieGroup<Scalar = f64> + Send + Sync>()
where
    G::Jacobian: Send + Sync,
    G::Tangent: Send + Sync,
{
    for method in [
        Method::LevenbergMarquardt,
        Method::GaussNewton,
        Method::Dogleg,
    ] {
        let (p, truth) = consistent_graph::<G>(40, 0.1, 0.0, 3);
        let f0 = cost(&p, &p.x0, Robust::None);
        assert!(f0 > 1.0);
        let sol = solve(
            &p,
            &Options {
                method,
                abs_tol: 0.0,
                ..Default::default()
            },
        )
        .unwrap();
        let f = *sol.history.cost.last().unwrap();
        assert!(f < 1e-18, "{method:?}: final cost {f}");
        assert!(
            max_dist(&sol.x, &truth) < 1e-9,
            "{method:?}: {}",
            max_dist(&sol.x, &truth)
        );
        assert_eq!(sol.history.cost.len(), sol.history.iteration.len());
        assert_eq!(sol.history.cost[0], f0);
    }
}

#[test]
fn consistent_loop_se2_reaches_truth() {
    check_consistent::<Se2<f64>>();
}

#[test]
fn consistent_loop_se3_reaches_truth() {
    check_consistent::<Se3<f64>>();
}

/// Two poses, a prior on X0 and one between factor, both with identity
/// information: the optimum satisfies both exactly (X0 = Z0, X1 = Z0 Z01).
#[test]
fn two_pose_prior_closed_form() {
    type G = Se3<f64>;
    let mut s = 11u64;
    let z0 = G::exp(&rand_tangent::<G>(&mut s, 1.0));
    let z01 = G::exp(&rand_tangent::<G>(&mut s, 1.0));
    let p = Problem {
        x0: vec![G::identity(), G::identity()],
        fixed: vec![false, false],
        edges: vec![(0, 1)],
        z: vec![z01],
        info: vec![eye::<G>(2.0)],
        prior_index: vec![0],
        prior_z: vec![z0],
        prior_info: vec![eye::<G>(3.0)],
    };
    let sol = solve(
        &p,
        &Options {
            abs_tol: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    let want = [z0, z0.compose(&z01)];
    assert!(
        max_dist(&sol.x, &want) < 1e-10,
        "{}",
        max_dist(&sol.x, &want)
    );
    assert!(sol.converged);
}

/// Noisy circle: the solution is a stationary point (the gradient of the
/// cost vanishes, checked by finite differences of the cost) and the cost
/// drops far below the initial one.
fn check_noisy<G: LieGroup<Scalar = f64> + Send + Sync>(robust: Robust)
where
    G::Jacobian: Send + Sync,
    G::Tangent: Send + Sync,
{
    for method in [
        Method::LevenbergMarquardt,
        Method::GaussNewton,
        Method::Dogleg,
    ] {
        let (p, _) = consistent_graph::<G>(60, 0.3, 0.02, 5);
        let sol = solve(
            &p,
            &Options {
                method,
                robust,
                ..Default::default()
            },
        )
        .unwrap();
        let f0 = sol.history.cost[0];
        let f = *sol.history.cost.last().unwrap();
        assert!(f < 0.05 * f0, "{method:?}: {f0} -> {f}");
        // finite-difference gradient at the solution
        let h = 1e-6;
        let mut gmax = 0.0f64;
        for k in 1..p.x0.len() {
            for c in 0..G::DOF {
                let mut xp = sol.x.clone();
                let mut xm = sol.x.clone();
                xp[k] = xp[k].plus_right(&G::Tangent::from_fn(|q| if q == c { h } else { 0.0 }));
                xm[k] = xm[k].plus_right(&G::Tangent::from_fn(|q| if q == c { -h } else { 0.0 }));
                let g = (cost(&p, &xp, robust) - cost(&p, &xm, robust)) / (2.0 * h);
                gmax = gmax.max(g.abs());
            }
        }
        assert!(
            gmax < 1e-5 * f.max(1.0),
            "{method:?} {robust:?}: gradient {gmax}, cost {f}"
        );
    }
}

#[test]
fn noisy_circle_se2_converges() {
    check_noisy::<Se2<f64>>(Robust::None);
}

#[test]
fn noisy_circle_se3_converges() {
    check_noisy::<Se3<f64>>(Robust::None);
}

#[test]
fn noisy_circle_robust_kernels() {
    check_noisy::<Se2<f64>>(Robust::Huber(0.5));
    check_noisy::<Se3<f64>>(Robust::Cauchy(0.5));
}

#[test]
fn robust_kernels_values() {
    // Huber: quadratic inside, linear outside, continuous at k
    assert_eq!(Robust::Huber(2.0).eval(1.0), (1.0, 1.0));
    let (r, w) = Robust::Huber(2.0).eval(9.0);
    assert!((r - (2.0 * 2.0 * 3.0 - 4.0)).abs() < 1e-15 && (w - 2.0 / 3.0).abs() < 1e-15);
    let (r, w) = Robust::Cauchy(2.0).eval(4.0);
    assert!((r - 4.0 * 2f64.ln()).abs() < 1e-14 && (w - 0.5).abs() < 1e-15);
}

#[test]
fn bad_indices_are_errors() {
    let (mut p, _) = consistent_graph::<Se2<f64>>(10, 0.1, 0.0, 1);
    p.edges[3] = (2, 99);
    let e = solve(&p, &Options::default()).unwrap_err();
    assert!(
        e.0.contains("edge 3") && e.0.contains("out of range"),
        "{}",
        e.0
    );
}

/// The between factors written as a custom factor set (residuals and
/// Jacobians from `between_residual`, evaluated all at once) give the same
/// optimum as the built-in ones, for every method.
fn check_custom_between<G: LieGroup<Scalar = f64> + Send + Sync>()
where
    G::Jacobian: Send + Sync,
    G::Tangent: Send + Sync,
{
    let (p, _) = consistent_graph::<G>(30, 0.2, 0.02, 9);
    let d = G::DOF;
    for method in [
        Method::LevenbergMarquardt,
        Method::GaussNewton,
        Method::Dogleg,
    ] {
        let opt = Options {
            method,
            ..Default::default()
        };
        let want = solve(&p, &opt).unwrap();
        let q = Problem {
            edges: vec![],
            z: vec![],
            info: vec![],
            ..p.clone()
        };
        let edges = p.edges.clone();
        let zs = p.z.clone();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let set = CustomFactors {
            vars: edges.iter().flat_map(|&(i, j)| [i, j]).collect(),
            arity: 2,
            dim: d,
            info: p.info.iter().flat_map(|m| m.as_ref().to_vec()).collect(),
            robust: Robust::None,
            evaluate: Box::new(
                |x: &[G], v: &[f64], res: &mut [f64], jac: Option<&mut [f64]>| {
                    assert!(v.is_empty());
                    calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let mut jac = jac;
                    for (k, &(i, j)) in edges.iter().enumerate() {
                        let (e, ji, jj) = between_residual(&x[i], &x[j], &zs[k]);
                        res[k * d..(k + 1) * d].copy_from_slice(e.as_ref());
                        if let Some(jm) = jac.as_deref_mut() {
                            for r in 0..d {
                                for c in 0..d {
                                    jm[k * d * 2 * d + r * 2 * d + c] = ji.as_ref()[r * d + c];
                                    jm[k * d * 2 * d + r * 2 * d + d + c] = jj.as_ref()[r * d + c];
                                }
                            }
                        }
                    }
                    Ok(())
                },
            ),
        };
        let mut sets = [set];
        let got = solve_with(&q, &Vectors::default(), &mut sets, &opt, None).unwrap();
        drop(sets);
        assert_eq!(
            got.history.cost.len(),
            want.history.cost.len(),
            "{method:?}"
        );
        for (a, b) in got.history.cost.iter().zip(&want.history.cost) {
            assert!(
                (a - b).abs() <= 1e-9 * b.max(1e-12),
                "{method:?}: {a} vs {b}"
            );
        }
        assert!(max_dist(&got.x, &want.x) < 1e-9);
        assert!(calls.load(std::sync::atomic::Ordering::Relaxed) >= got.history.cost.len());
    }
}

#[test]
fn custom_between_matches_builtin_se2() {
    check_custom_between::<Se2<f64>>();
}

#[test]
fn custom_between_matches_builtin_se3() {
    check_custom_between::<Se3<f64>>();
}

/// Vector variables: 2-D landmarks seen from fixed SE2 poses, `e = R_iᵀ(l − t_i) − z`
/// with information `w I`. The optimum of each landmark is the weighted mean of
/// `t_i + R_i z` over its observations (the residual is a rotation of
/// `l − (t_i + R_i z)`, so its norm does not depend on `R_i`).
#[test]
fn vector_landmarks_weighted_mean() {
    type G = Se2<f64>;
    let mut s = 21u64;
    let poses: Vec<G> = (0..5)
        .map(|_| G::exp(&rand_tangent::<G>(&mut s, 2.0)))
        .collect();
    // (pose, landmark, z, weight)
    let obs: Vec<(usize, usize, [f64; 2], f64)> = (0..12)
        .map(|k| {
            (
                k % 5,
                k % 3,
                [rnd(&mut s) * 3.0, rnd(&mut s) * 3.0],
                1.0 + (k % 4) as f64,
            )
        })
        .collect();
    let p = Problem::<G> {
        x0: poses.clone(),
        fixed: vec![true; 5],
        edges: vec![],
        z: vec![],
        info: vec![],
        prior_index: vec![],
        prior_z: vec![],
        prior_info: vec![],
    };
    let vectors = Vectors {
        dims: vec![2; 3],
        x0: vec![0.0; 6],
        fixed: vec![false; 3],
    };
    let o = obs.clone();
    let set = CustomFactors {
        vars: obs.iter().flat_map(|&(i, l, _, _)| [i, 5 + l]).collect(),
        arity: 2,
        dim: 2,
        info: obs.iter().flat_map(|&(.., w)| [w, 0.0, 0.0, w]).collect(),
        robust: Robust::None,
        evaluate: Box::new(
            move |x: &[G], v: &[f64], res: &mut [f64], jac: Option<&mut [f64]>| {
                let mut jac = jac;
                for (k, &(i, l, z, _)) in o.iter().enumerate() {
                    let pr = x[i].params();
                    let (c, sn, tx, ty) = (
                        pr.as_ref()[0],
                        pr.as_ref()[1],
                        pr.as_ref()[2],
                        pr.as_ref()[3],
                    );
                    let (dx, dy) = (v[2 * l] - tx, v[2 * l + 1] - ty);
                    res[2 * k] = c * dx + sn * dy - z[0];
                    res[2 * k + 1] = -sn * dx + c * dy - z[1];
                    if let Some(j) = jac.as_deref_mut() {
                        // only the landmark's columns matter (the poses are fixed);
                        // the pose's 3 columns are left 0. Row-major 2 × (3 + 2).
                        let row = &mut j[k * 10..k * 10 + 10];
                        row.iter_mut().for_each(|q| *q = 0.0);
                        row[3] = c;
                        row[4] = sn;
                        row[8] = -sn;
                        row[9] = c;
                    }
                }
                Ok(())
            },
        ),
    };
    let sol = solve_with(&p, &vectors, &mut [set], &Options::default(), None).unwrap();
    assert!(sol.converged);
    for l in 0..3 {
        let (mut sw, mut sx, mut sy) = (0.0, 0.0, 0.0);
        for &(i, ll, z, w) in &obs {
            if ll != l {
                continue;
            }
            let pr = poses[i].params();
            let (c, sn, tx, ty) = (
                pr.as_ref()[0],
                pr.as_ref()[1],
                pr.as_ref()[2],
                pr.as_ref()[3],
            );
            sw += w;
            sx += w * (tx + c * z[0] - sn * z[1]);
            sy += w * (ty + sn * z[0] + c * z[1]);
        }
        let (ex, ey) = (sx / sw, sy / sw);
        assert!(
            (sol.vectors[2 * l] - ex).abs() < 1e-12,
            "{} vs {ex}",
            sol.vectors[2 * l]
        );
        assert!((sol.vectors[2 * l + 1] - ey).abs() < 1e-12);
    }
}

/// Bad custom sets and vectors are errors naming what is wrong; an error of
/// the evaluation function or of the progress callback stops the solve and is
/// returned.
#[test]
fn custom_and_vector_errors() {
    type G = Se2<f64>;
    let (p, _) = consistent_graph::<G>(10, 0.1, 0.0, 1);
    let mk = |vars: Vec<usize>, arity: usize| CustomFactors::<G> {
        vars,
        arity,
        dim: 1,
        info: vec![],
        robust: Robust::None,
        evaluate: Box::new(|_, _, _, _| Err(liekit_solve::SolveError("boom".into()))),
    };
    let run = |v: &Vectors, sets: &mut [CustomFactors<'_, G>]| {
        solve_with(&p, v, sets, &Options::default(), None)
            .unwrap_err()
            .0
    };
    let none = Vectors::default();
    assert!(run(&none, &mut [mk(vec![0, 99], 2)]).contains("variable 99 is out of range"));
    assert!(run(&none, &mut [mk(vec![0, 1, 2], 2)]).contains("3 variable indices for arity 2"));
    assert_eq!(run(&none, &mut [mk(vec![0, 1], 2)]), "boom");
    let mut asym = mk(vec![0, 1], 2);
    asym.dim = 2;
    asym.info = vec![1.0, 0.5, 0.0, 1.0];
    assert!(run(&none, &mut [asym]).contains("factor 0: information is not symmetric"));
    let v = Vectors {
        dims: vec![2],
        x0: vec![0.0, f64::NAN],
        fixed: vec![false],
    };
    assert!(run(&v, &mut []).contains("vector 0 is not finite"));
    let v = Vectors {
        dims: vec![2, 3],
        x0: vec![0.0; 5],
        fixed: vec![false, false],
    };
    // slot 1 holds a 2-vector in factor 0 and a 3-vector in factor 1
    assert!(run(&v, &mut [mk(vec![0, 10, 0, 11], 2)])
        .contains("slot 1 holds a variable of dimension 3"));
    let mut seen = 0;
    let mut cb = |h: &liekit_solve::History| {
        seen = h.cost.len();
        if seen == 2 {
            Err(liekit_solve::SolveError("stop".into()))
        } else {
            Ok(())
        }
    };
    let e = solve_with(&p, &none, &mut [], &Options::default(), Some(&mut cb)).unwrap_err();
    assert_eq!(e.0, "stop");
    assert_eq!(seen, 2);
}
