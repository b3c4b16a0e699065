"""User-defined factors (``PoseGraph.add_factor``) and plain vector variables
(``add_vectors``): Jacobians against finite differences, solved graphs against
independent optima (the built-in factors, a closed form, scipy's
``least_squares``), the progress callback, and every bad-input error."""

from __future__ import annotations

import numpy as np
import pytest

from liekit import SE2, SE3, _core
from liekit.solve import PoseGraph, check_factor

pytestmark = pytest.mark.skipif(
    not hasattr(_core, "pgo_solve"), reason="this build has no pgo_solve (the sparse solver)"
)


def between_factor(Z):
    """e = Log(Z⁻¹ Xi⁻¹ Xj) from liekit's Jacobian kernels (chain rule)."""

    def fn(Xi, Xj):
        rel, j_i, j_j = Xi.between(Xj, jacobians=True)
        e, j_log = Z.inverse().compose(rel).log(jacobians=True)
        return e, [j_log @ j_i, j_log @ j_j]

    return fn


def observe_factor(z):
    """A landmark l seen from pose X at z: e = X⁻¹ · l − z."""

    def fn(X, lm):
        Y, j_inv = X.inverse(jacobians=True)
        p, j_y, j_l = Y.act(lm, jacobians=True)
        return p - z, [j_y @ j_inv, j_l]

    return fn


def circle(group, n, rng, noise):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    if group is SE2:
        truth = SE2.from_xy_theta(3 * np.cos(t), 3 * np.sin(t), t + np.pi / 2)
    else:
        tau = np.zeros((n, 6))
        tau[:, 0], tau[:, 1], tau[:, 2] = 3 * np.cos(t), 3 * np.sin(t), 0.2 * t
        tau[:, 5] = t
        truth = SE3.exp(tau)
    i = np.concatenate([np.arange(n - 1), np.arange(0, n, 3)])
    j = np.concatenate([np.arange(1, n), (np.arange(0, n, 3) + n // 2) % n])
    z = truth[i].between(truth[j]).plus(noise * rng.standard_normal((len(i), group.dof)))
    x0 = truth.plus(0.1 * rng.standard_normal((n, group.dof)))
    return truth, i, j, z, x0


@pytest.mark.parametrize("group", [SE2, SE3])
def test_between_jacobians_match_finite_differences(group):
    rng = np.random.default_rng(1)
    Xi, Xj, Z = (group.random(50, rng=rng) for _ in range(3))
    errors = check_factor(between_factor(Z), [Xi, Xj])
    assert len(errors) == 2 and max(errors) < 1e-7, errors


@pytest.mark.parametrize("group", [SE2, SE3])
def test_observation_jacobians_match_finite_differences(group):
    rng = np.random.default_rng(2)
    X = group.random(40, rng=rng)
    p = int(group.point_dim)
    lm = 3 * rng.standard_normal((40, p))
    z = rng.standard_normal((40, p))
    errors = check_factor(observe_factor(z), [X], [lm])
    assert len(errors) == 2 and max(errors) < 1e-7, errors


def test_check_factor_sees_a_wrong_jacobian():
    rng = np.random.default_rng(3)
    X = SE2.random(10, rng=rng)
    lm = rng.standard_normal((10, 2))
    good = observe_factor(np.zeros((10, 2)))

    def bad(X, lm):
        e, (jx, jl) = good(X, lm)
        return e, [jx, -jl]  # wrong sign

    assert max(check_factor(good, [X], [lm])) < 1e-7
    assert check_factor(bad, [X], [lm])[1] > 0.5


@pytest.mark.parametrize("method", ["dogleg", "lm", "gn"])
@pytest.mark.parametrize("group", [SE2, SE3])
def test_custom_between_factors_give_the_builtin_optimum(group, method):
    rng = np.random.default_rng(4)
    _, i, j, z, x0 = circle(group, 30, rng, 0.02)
    D = int(group.dof)
    info = np.broadcast_to(np.diag(np.linspace(50.0, 200.0, D)), (len(i), D, D))
    built = PoseGraph(group)
    built.add_variables(x0)
    built.add_between(i, j, z, info)
    built.fix([0])
    custom = PoseGraph(group)
    custom.add_variables(x0)
    custom.add_factor(between_factor(z), [i, j], dim=D, info=info)
    custom.fix([0])
    assert custom.cost() == pytest.approx(built.cost(), rel=1e-12)
    a = built.solve(method=method)
    b = custom.solve(method=method)
    assert b.converged and a.converged
    assert b.initial_cost == pytest.approx(a.initial_cost, rel=1e-12)
    assert b.final_cost == pytest.approx(a.final_cost, rel=1e-9)
    assert np.abs(b.x.minus(a.x)).max() < 1e-7


def landmark_problem(rng, n_poses=8, n_landmarks=6, noise=0.0):
    poses = SE2.from_xy_theta(
        np.linspace(0, 7, n_poses), 0.3 * np.sin(np.arange(n_poses)), 0.2 * np.arange(n_poses)
    )
    marks = rng.uniform(-2, 9, (n_landmarks, 2)) + [0, 3]
    pi = np.repeat(np.arange(n_poses), n_landmarks)
    li = np.tile(np.arange(n_landmarks), n_poses)
    z = poses[pi].inverse().act(marks[li]) + noise * rng.standard_normal((len(pi), 2))
    odo = poses[:-1].between(poses[1:])
    return poses, marks, pi, li, z, odo


def build_landmark_graph(poses, marks, pi, li, z, odo, rng, noise0=0.1):
    g = PoseGraph(SE2)
    g.add_variables(poses.plus(noise0 * rng.standard_normal((len(poses), 3))))
    lm = g.add_vectors(marks + noise0 * rng.standard_normal(marks.shape))
    g.add_between(np.arange(len(poses) - 1), np.arange(1, len(poses)), odo, 100 * np.eye(3))
    g.add_factor(observe_factor(z), [pi], [lm[li]], dim=2, info=25 * np.eye(2))
    g.fix([0])
    return g, lm


@pytest.mark.parametrize("method", ["dogleg", "lm", "gn"])
def test_noise_free_landmark_slam_reaches_the_truth(method):
    rng = np.random.default_rng(5)
    poses, marks, pi, li, z, odo = landmark_problem(rng)
    g, lm = build_landmark_graph(poses, marks, pi, li, z, odo, rng)
    # the gauge: pose 0 is fixed at a perturbed value; put it back at the truth
    g._x0[0] = poses[0].params
    r = g.solve(method=method, abs_tol=0.0)
    assert r.converged and r.final_cost < 1e-20
    assert np.abs(r.x.minus(poses)).max() < 1e-10
    assert np.abs(r.vectors[0] - marks).max() < 1e-10
    assert np.array_equal(r.vector(int(lm[2])), r.vectors[0][2])


def test_noisy_landmark_slam_matches_scipy_least_squares():
    """The same residuals, whitened, minimized by scipy's trust-region
    least squares over (x, y, θ) and landmark coordinates."""
    scipy_opt = pytest.importorskip("scipy.optimize")
    rng = np.random.default_rng(6)
    poses, marks, pi, li, z, odo = landmark_problem(rng, noise=0.05)
    g, _ = build_landmark_graph(poses, marks, pi, li, z, odo, rng)
    r = g.solve()
    n, k = len(poses), len(marks)
    x0 = g.x0
    xyt0 = np.asarray(x0.as_xy_theta())

    def residuals(v):
        xyt = np.concatenate([xyt0[:1], v[: 3 * (n - 1)].reshape(-1, 3)])
        X = SE2.from_xy_theta(xyt[:, 0], xyt[:, 1], xyt[:, 2])
        L = v[3 * (n - 1) :].reshape(k, 2)
        e_odo = odo.inverse().compose(X[:-1].between(X[1:])).log() * 10.0
        e_obs = (X[pi].inverse().act(L[li]) - z) * 5.0
        return np.concatenate([e_odo.ravel(), e_obs.ravel()])

    v0 = np.concatenate([xyt0[1:].ravel(), g.vectors0[0].ravel()])
    ref = scipy_opt.least_squares(residuals, v0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
    ref_cost = float(ref.fun @ ref.fun)
    assert r.final_cost == pytest.approx(ref_cost, rel=1e-8)
    assert r.final_cost <= ref_cost * (1 + 1e-10)
    L = ref.x[3 * (n - 1) :].reshape(k, 2)
    assert np.abs(r.vectors[0] - L).max() < 1e-6


def test_vector_only_linear_least_squares_closed_form():
    """e_k = A_k x − y_k with Ω_k: the optimum solves Σ AᵀΩA x = Σ AᵀΩy."""
    rng = np.random.default_rng(7)
    m = 40
    A = rng.standard_normal((m, 2, 3))
    y = rng.standard_normal((m, 2))
    W = rng.standard_normal((m, 2, 2))
    om = W @ np.swapaxes(W, 1, 2) + 0.1 * np.eye(2)
    g = PoseGraph(SE3)  # no poses at all
    v = g.add_vectors(np.zeros(3))

    def fn(x):
        return np.einsum("kij,kj->ki", A, x) - y, [A]

    g.add_factor(fn, vectors=[np.repeat(v, m)], dim=2, info=om)
    r = g.solve(method="gn")
    H = np.einsum("kji,kjl,klm->im", A, om, A)
    b = np.einsum("kji,kjl,kl->i", A, om, y)
    want = np.linalg.solve(H, b)
    assert np.abs(r.vectors[0][0] - want).max() < 1e-12
    assert r.iterations <= 2 and r.converged


def test_fixed_vectors_stay_and_robust_cost_is_the_graphs():
    rng = np.random.default_rng(8)
    g = PoseGraph(SE2)
    v = g.add_vectors(rng.standard_normal((5, 2)))
    target = rng.standard_normal((5, 2)) * 3

    def fn(x):
        return x - target, [np.broadcast_to(np.eye(2), (5, 2, 2))]

    g.add_factor(fn, vectors=[v], dim=2, robust="huber", robust_delta=0.5)
    g.fix_vectors([1, 3])
    r = g.solve()
    assert r.history["cost"][0] == pytest.approx(g.cost(), rel=1e-14)
    assert r.final_cost == pytest.approx(g.cost(vectors=r.vectors), rel=1e-14)
    got = r.vectors[0]
    assert np.array_equal(got[[1, 3]], g.vectors0[0][[1, 3]])
    assert np.abs(got[[0, 2, 4]] - target[[0, 2, 4]]).max() < 1e-8


def test_callback_sees_every_iteration_and_verbose_prints(capsys):
    rng = np.random.default_rng(9)
    _, i, j, z, x0 = circle(SE2, 20, rng, 0.01)
    g = PoseGraph(SE2)
    g.add_variables(x0)
    g.add_between(i, j, z, np.eye(3) * 100)
    g.fix([0])
    rows = []
    r = g.solve(verbose=True, callback=lambda *row: rows.append(row))
    assert [row[0] for row in rows] == list(r.history["iteration"])
    assert np.array_equal([row[1] for row in rows], r.history["cost"])
    err = capsys.readouterr().err.splitlines()
    assert err[0].split() == ["iter", "cost", "step", "damping", "time"]
    assert len(err) == 1 + len(rows)
    assert float(err[-1].split()[1]) == pytest.approx(r.final_cost, rel=1e-12)


def test_an_exception_in_a_callback_or_factor_propagates():
    rng = np.random.default_rng(10)
    _, i, j, z, x0 = circle(SE2, 12, rng, 0.01)
    g = PoseGraph(SE2)
    g.add_variables(x0)
    g.add_between(i, j, z, np.eye(3))
    g.fix([0])

    class Stop(Exception):
        pass

    def cb(it, *_):
        if it == 2:
            raise Stop("enough")

    with pytest.raises(Stop, match="enough"):
        g.solve(callback=cb)
    calls = []

    def fn(X):
        calls.append(1)
        if len(calls) > 3:
            raise KeyError("from the factor")
        return X.log(), [X.log(jacobians=True)[1]]

    g.add_factor(fn, [np.arange(12)], dim=3)
    with pytest.raises(KeyError, match="from the factor"):
        g.solve()


def test_bad_custom_factors_are_named_errors():
    g = PoseGraph(SE2)
    g.add_variables(SE2.identity(3))
    v2 = g.add_vectors(np.zeros((2, 2)))
    v3 = g.add_vectors(np.zeros((1, 3)))

    def ok(X):
        return np.zeros((len(X.params), 1)), [np.zeros((len(X.params), 1, 3))]

    with pytest.raises(TypeError, match="fn must be callable"):
        g.add_factor(3, [[0]], dim=1)
    with pytest.raises(ValueError, match="dim must be an int >= 1"):
        g.add_factor(ok, [[0]], dim=0)
    with pytest.raises(ValueError, match=r"poses\[0\]\[0\] = 5 is out of range for 3"):
        g.add_factor(ok, [[5]], dim=1)
    with pytest.raises(ValueError, match=r"vectors\[0\]\[1\] = 3 is out of range for 3"):
        g.add_factor(ok, [], [[0, 3]], dim=1)
    with pytest.raises(ValueError, match="slot 0 has 2, slot 1 has 1"):
        g.add_factor(ok, [[0, 1]], [[0]], dim=1)
    with pytest.raises(ValueError, match="factor 1 has a vector of dimension 3, factor 0 one of 2"):
        g.add_factor(ok, [], [[int(v2[0]), int(v3[0])]], dim=1)
    with pytest.raises(ValueError, match="at least one variable"):
        g.add_factor(ok, dim=1)
    with pytest.raises(ValueError, match="is not positive semi-definite"):
        g.add_factor(ok, [[0]], dim=1, info=-np.eye(1))
    with pytest.raises(ValueError, match="unknown robust kernel"):
        g.add_factor(ok, [[0]], dim=1, robust="tukey")
    with pytest.raises(ValueError, match=r"values\[1\] is not finite"):
        g.add_vectors([[0.0, 1.0], [np.nan, 0.0]])

    def wrong_residual(X):
        return np.zeros((len(X.params), 2)), [np.zeros((len(X.params), 1, 3))]

    def wrong_jacobian(X):  # (a nonzero residual: a zero cost returns before linearizing)
        return np.ones((len(X.params), 1)), [np.zeros((len(X.params), 1, 2))]

    def not_a_tuple(X):
        return np.zeros((len(X.params), 1))

    for fn, msg in [
        (wrong_residual, r"residuals must have shape \(3, 1\), got \(3, 2\)"),
        (wrong_jacobian, r"Jacobian 0 must have shape \(3, 1, 3\), got \(3, 1, 2\)"),
        (not_a_tuple, r"must return \(residuals, jacobians\)"),
    ]:
        h = PoseGraph(SE2)
        h.add_variables(SE2.identity(3))
        h.add_factor(fn, [[0, 1, 2]], dim=1)
        with pytest.raises((ValueError, TypeError), match=msg):
            h.solve()

    def nan_jacobian(X):
        return np.ones((len(X.params), 1)), [np.full((len(X.params), 1, 3), np.nan)]

    h = PoseGraph(SE2)
    h.add_variables(SE2.identity(3))
    h.add_factor(nan_jacobian, [[0, 1, 2]], dim=1)
    with pytest.raises(
        ValueError,
        match=r"custom factor set 0, factor 0: its Jacobian entry \(0, 0\) is not finite",
    ):
        h.solve()


def test_an_empty_set_with_a_vector_slot_is_not_called_and_costs_nothing():
    """A set added before anything is observed (n = 0) neither calls its function
    nor changes the cost or the solution (found in review: the function got
    (0, 0) arrays and a normal observation function failed)."""
    rng = np.random.default_rng(13)
    _, i, j, z, x0 = circle(SE2, 10, rng, 0.01)
    g = PoseGraph(SE2)
    g.add_variables(x0)
    g.add_between(i, j, z, np.eye(3))
    g.fix([0])
    g.add_vectors(np.zeros((2, 2)))
    g.fix_vectors([0, 1])
    base = g.solve()
    calls = []

    def observe_none(X, lm):
        calls.append(1)
        return observe_factor(np.zeros((0, 2)))(X, lm)

    g.add_factor(observe_none, [[]], [[]], dim=2)
    assert g.cost() == pytest.approx(PoseGraph.cost(g), rel=0)
    r = g.solve()
    assert calls == []
    assert r.final_cost == pytest.approx(base.final_cost, rel=1e-12)


def test_jacobians_none_in_solve_is_a_clear_error():
    g = PoseGraph(SE2)
    g.add_variables(SE2.identity(2))
    g.add_factor(lambda X: (np.ones((1, 1)), None), [[0]], dim=1)
    assert g.cost() == 1.0  # the cost needs no Jacobians
    with pytest.raises(TypeError, match=r"got \(residuals, None\)"):
        g.solve()
