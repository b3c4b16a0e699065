//! Tests of the solver: finite-difference Jacobians, known optima, convergence.

use liekit::lie::Array;
use liekit::{LieGroup, Se2, Se3};
use liekit_solve::{between_residual, cost, solve, Method, Options, Problem, Robust};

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
