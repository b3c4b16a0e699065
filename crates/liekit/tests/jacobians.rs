//! Every analytic Jacobian checked against its definition by central finite
//! differences, for every group, at the identity, near it (1e-8), at random
//! points and near π; float32 Jacobians against the float64 ones.

use liekit::lie::Array;
use liekit::{LieGroup, Real, Se2, Se3, So2, So3};
use std::f64::consts::PI;

const H: f64 = 1e-6;

fn fill<T: Real, A: Array<T>>(v: &[f64]) -> A {
    let mut a = A::zeroed();
    for (x, y) in a.as_mut().iter_mut().zip(v) {
        *x = T::from_f64(*y);
    }
    a
}

fn vec_of<T: Real>(a: &[T]) -> Vec<f64> {
    a.iter().map(|x| x.to_f64()).collect()
}

/// Column-by-column central difference of `f: ℝ^n → ℝ^m` at 0 (row-major m×n).
fn fd(n: usize, m: usize, f: impl Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let mut j = vec![0.0; m * n];
    for c in 0..n {
        let mut e = vec![0.0; n];
        e[c] = H;
        let fp = f(&e);
        e[c] = -H;
        let fm = f(&e);
        for r in 0..m {
            j[r * n + c] = (fp[r] - fm[r]) / (2.0 * H);
        }
    }
    j
}

fn assert_close(what: &str, got: &[f64], want: &[f64], at: &[f64]) {
    let scale = 1.0 + want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 2e-6 * scale,
            "{what} at {at:?}: entry {i}: analytic {g} vs finite difference {w}"
        );
    }
}

fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

fn check<G: LieGroup<Scalar = f64>>(tau: &[f64], other: &[f64], p: &[f64]) {
    let d = G::DOF;
    let exp = |t: &[f64]| G::exp(&fill(t));
    let log = |g: G| vec_of(g.log().as_ref());
    let x = exp(tau);
    let y = exp(other);

    // J_r: Log(Exp(τ)⁻¹ Exp(τ + δ)) ≈ J_r δ
    let jr = vec_of(G::right_jacobian(&fill(tau)).as_ref());
    let num = fd(d, d, |e| log(x.inverse().compose(&exp(&add(tau, e)))));
    assert_close("right_jacobian", &jr, &num, tau);
    // J_l: Log(Exp(τ + δ) Exp(τ)⁻¹) ≈ J_l δ
    let jl = vec_of(G::left_jacobian(&fill(tau)).as_ref());
    let num = fd(d, d, |e| log(exp(&add(tau, e)).compose(&x.inverse())));
    assert_close("left_jacobian", &jl, &num, tau);
    // inverses: Log(Exp(τ) Exp(δ)) ≈ τ + J_r⁻¹ δ, Log(Exp(δ) Exp(τ)) ≈ τ + J_l⁻¹ δ
    let jri = vec_of(G::right_jacobian_inv(&fill(tau)).as_ref());
    let num = fd(d, d, |e| log(x.compose(&exp(e))));
    assert_close("right_jacobian_inv", &jri, &num, tau);
    let jli = vec_of(G::left_jacobian_inv(&fill(tau)).as_ref());
    let num = fd(d, d, |e| log(exp(e).compose(&x)));
    assert_close("left_jacobian_inv", &jli, &num, tau);
    // adjoint: X Exp(δ) X⁻¹ = Exp(Ad(X) δ)
    let adj = vec_of(x.adjoint().as_ref());
    let num = fd(d, d, |e| log(x.compose(&exp(e)).compose(&x.inverse())));
    assert_close("adjoint", &adj, &num, tau);
    // small adjoint: d/dt Ad(Exp(t a)) b = ad(a) b, for b = every basis vector
    let ad = vec_of(G::ad(&fill(other)).as_ref());
    let mut num = vec![0.0; d * d];
    for (i, n) in num.iter_mut().enumerate() {
        let plus: Vec<f64> = other.iter().map(|v| v * H).collect();
        let minus: Vec<f64> = other.iter().map(|v| -v * H).collect();
        let ap = vec_of(exp(&plus).adjoint().as_ref());
        let am = vec_of(exp(&minus).adjoint().as_ref());
        *n = (ap[i] - am[i]) / (2.0 * H);
    }
    assert_close("ad", &ad, &num, other);
    // act: right perturbation of the element, and the point
    let (jg, jp) = x.act_jacobians(&fill(p));
    let nd = G::POINT_DIM;
    let num = fd(d, nd, |e| vec_of(x.compose(&exp(e)).act(&fill(p)).as_ref()));
    assert_close("act (element)", &vec_of(jg.as_ref()), &num, tau);
    let num = fd(nd, nd, |e| vec_of(x.act(&fill(&add(p, e))).as_ref()));
    assert_close("act (point)", &vec_of(jp.as_ref()), &num, tau);
    // the adjoint is a homomorphism: Ad(XY) = Ad(X) Ad(Y)
    let axy = vec_of(x.compose(&y).adjoint().as_ref());
    let (ax, ay) = (adj, vec_of(y.adjoint().as_ref()));
    let mut prod = vec![0.0; d * d];
    for i in 0..d {
        for j in 0..d {
            prod[i * d + j] = (0..d).map(|k| ax[i * d + k] * ay[k * d + j]).sum();
        }
    }
    assert_close("Ad(XY)", &axy, &prod, tau);
    check_composites(&x, &y, tau, other, p);
}

/// The operations with their Jacobians (`*_jac`): values equal the plain
/// operations bit for bit, Jacobians equal their definitions by finite
/// differences (right perturbations: `f(X Exp(δ)) ≈ f(X) Exp(J δ)`, and
/// `f(X) ⊕ J δ` for tangent-valued `f`).
fn check_composites<G: LieGroup<Scalar = f64>>(
    x: &G,
    y: &G,
    tau: &[f64],
    other: &[f64],
    p: &[f64],
) {
    let d = G::DOF;
    let exp = |t: &[f64]| G::exp(&fill(t));
    let log = |g: G| vec_of(g.log().as_ref());
    let pr = |g: G| vec_of(g.params().as_ref());
    let v = |a: &[f64]| a.to_vec();
    let sub = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x - y).collect() };
    let right = |x: &G, e: &[f64]| x.compose(&exp(e));
    // an element-valued f: J δ ≈ Log(f(X)⁻¹ f(X Exp(δ)))
    let elem_fd = |z: G, f: &dyn Fn(&[f64]) -> G| fd(d, d, |e| log(z.inverse().compose(&f(e))));

    let (z, ja, jb) = x.compose_jac(y);
    assert_eq!(pr(z), pr(x.compose(y)), "compose_jac value");
    assert_close(
        "compose_jac X",
        &vec_of(ja.as_ref()),
        &elem_fd(z, &|e| right(x, e).compose(y)),
        tau,
    );
    assert_close(
        "compose_jac Y",
        &vec_of(jb.as_ref()),
        &elem_fd(z, &|e| x.compose(&right(y, e))),
        tau,
    );

    let (z, ja, jb) = x.between_jac(y);
    assert_eq!(pr(z), pr(x.between(y)), "between_jac value");
    assert_close(
        "between_jac X",
        &vec_of(ja.as_ref()),
        &elem_fd(z, &|e| right(x, e).between(y)),
        tau,
    );
    assert_close(
        "between_jac Y",
        &vec_of(jb.as_ref()),
        &elem_fd(z, &|e| x.between(&right(y, e))),
        tau,
    );

    let (z, j) = x.inverse_jac();
    assert_eq!(pr(z), pr(x.inverse()), "inverse_jac value");
    assert_close(
        "inverse_jac",
        &vec_of(j.as_ref()),
        &elem_fd(z, &|e| right(x, e).inverse()),
        tau,
    );

    let (z, j) = G::exp_jac(&fill(other));
    assert_eq!(pr(z), pr(exp(other)), "exp_jac value");
    assert_close(
        "exp_jac",
        &vec_of(j.as_ref()),
        &elem_fd(z, &|e| exp(&add(other, e))),
        other,
    );

    let (t, j) = x.log_jac();
    assert_eq!(vec_of(t.as_ref()), log(*x), "log_jac value");
    let num = fd(d, d, |e| sub(&log(right(x, e)), t.as_ref()));
    assert_close("log_jac", &vec_of(j.as_ref()), &num, tau);

    let o: G::Tangent = fill(other);
    let (z, jx, jt) = x.plus_right_jac(&o);
    assert_eq!(pr(z), pr(x.plus_right(&o)), "plus_right_jac value");
    assert_close(
        "plus_right_jac X",
        &vec_of(jx.as_ref()),
        &elem_fd(z, &|e| right(x, e).plus_right(&o)),
        tau,
    );
    assert_close(
        "plus_right_jac τ",
        &vec_of(jt.as_ref()),
        &elem_fd(z, &|e| x.plus_right(&fill(&add(other, e)))),
        tau,
    );

    let (z, jx, jt) = x.plus_left_jac(&o);
    assert_eq!(pr(z), pr(x.plus_left(&o)), "plus_left_jac value");
    assert_close(
        "plus_left_jac X",
        &vec_of(jx.as_ref()),
        &elem_fd(z, &|e| right(x, e).plus_left(&o)),
        tau,
    );
    assert_close(
        "plus_left_jac τ",
        &vec_of(jt.as_ref()),
        &elem_fd(z, &|e| x.plus_left(&fill(&add(other, e)))),
        tau,
    );

    let (t, jx, jy) = x.minus_right_jac(y);
    assert_eq!(
        vec_of(t.as_ref()),
        v(x.minus_right(y).as_ref()),
        "minus_right_jac value"
    );
    let num = fd(d, d, |e| {
        sub(right(x, e).minus_right(y).as_ref(), t.as_ref())
    });
    assert_close("minus_right_jac X", &vec_of(jx.as_ref()), &num, tau);
    let num = fd(d, d, |e| {
        sub(x.minus_right(&right(y, e)).as_ref(), t.as_ref())
    });
    assert_close("minus_right_jac Y", &vec_of(jy.as_ref()), &num, tau);

    let (t, jx, jy) = x.minus_left_jac(y);
    assert_eq!(
        vec_of(t.as_ref()),
        v(x.minus_left(y).as_ref()),
        "minus_left_jac value"
    );
    let num = fd(d, d, |e| {
        sub(right(x, e).minus_left(y).as_ref(), t.as_ref())
    });
    assert_close("minus_left_jac X", &vec_of(jx.as_ref()), &num, tau);
    let num = fd(d, d, |e| {
        sub(x.minus_left(&right(y, e)).as_ref(), t.as_ref())
    });
    assert_close("minus_left_jac Y", &vec_of(jy.as_ref()), &num, tau);

    let pt: G::Point = fill(p);
    let (q, jg, jp) = x.act_jac(&pt);
    assert_eq!(
        vec_of(q.as_ref()),
        vec_of(x.act(&pt).as_ref()),
        "act_jac value"
    );
    let (jg2, jp2) = x.act_jacobians(&pt);
    assert_eq!(vec_of(jg.as_ref()), vec_of(jg2.as_ref()));
    assert_eq!(vec_of(jp.as_ref()), vec_of(jp2.as_ref()));
}

fn points(dof: usize) -> Vec<Vec<f64>> {
    // identity, near identity, random, near π (rotation part last or alone)
    let rot = |a: f64| -> Vec<f64> {
        match dof {
            1 => vec![a],
            3 => vec![0.48 * a, -0.6 * a, 0.64 * a],
            _ => unreachable!(),
        }
    };
    vec![rot(0.0), rot(1e-8), rot(0.7), rot(2.0), rot(PI - 1e-3)]
}

#[test]
fn so2_jacobians() {
    for t in points(1) {
        check::<So2<f64>>(&t, &[0.3], &[1.0, -2.0]);
    }
}

#[test]
fn so3_jacobians() {
    for t in points(3) {
        check::<So3<f64>>(&t, &[0.3, -0.2, 0.9], &[1.0, -2.0, 0.5]);
    }
}

#[test]
fn se2_jacobians() {
    for r in points(1) {
        for s in [0.0, 1.0, 10.0] {
            let t = [0.4 * s, -1.1 * s, r[0]];
            check::<Se2<f64>>(&t, &[0.5, -0.2, 0.7], &[1.0, -2.0]);
        }
    }
}

#[test]
fn se3_jacobians() {
    for r in points(3) {
        for s in [0.0, 1.0, 10.0] {
            let t = [0.4 * s, -1.1 * s, 0.3 * s, r[0], r[1], r[2]];
            check::<Se3<f64>>(&t, &[0.5, -0.2, 0.7, 0.1, 0.4, -0.3], &[1.0, -2.0, 0.5]);
        }
    }
}

#[test]
fn inverse_jacobians_invert_the_jacobians() {
    for r in points(3) {
        let t = [1.0, 2.0, -3.0, r[0], r[1], r[2]];
        let j = Se3::<f64>::right_jacobian(&t);
        let ji = Se3::<f64>::right_jacobian_inv(&t);
        for i in 0..6 {
            for k in 0..6 {
                let s: f64 = (0..6).map(|m| j[i * 6 + m] * ji[m * 6 + k]).sum();
                let want = if i == k { 1.0 } else { 0.0 };
                assert!((s - want).abs() < 1e-12, "{t:?} {i} {k} {s}");
            }
        }
    }
}

#[test]
fn float32_jacobians_match_float64() {
    let t = [0.4f64, -1.1, 0.3, 0.5, -0.6, 0.2];
    let t32: [f32; 6] = fill(&t);
    let a = Se3::<f64>::right_jacobian(&t);
    let b = Se3::<f32>::right_jacobian(&t32);
    let c = Se3::<f32>::right_jacobian_inv(&t32);
    let ci = Se3::<f64>::right_jacobian_inv(&t);
    for i in 0..36 {
        assert!((a[i] - b[i] as f64).abs() < 1e-6, "{i}");
        assert!((ci[i] - c[i] as f64).abs() < 1e-6, "{i}");
    }
}

#[test]
fn inverse_jacobian_near_two_pi_is_clear_not_nan() {
    // θ ≤ π (every principal log): finite. At 2π the Jacobian is singular; the
    // inverse grows without bound as θ → 2π and is ±inf at exactly 2π, never NaN.
    for th in [PI, 1.5 * PI, 2.0 * PI - 1e-6] {
        let j = So3::<f64>::right_jacobian_inv(&[0.0, 0.0, th]);
        assert!(j.iter().all(|x| x.is_finite()), "{th}");
    }
    let j = So3::<f64>::right_jacobian_inv(&[0.0, 0.0, 2.0 * PI]);
    assert!(j.iter().all(|x| !x.is_nan()));
}
