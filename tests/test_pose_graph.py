"""``PoseGraph``: validation of every input, the cost against an independent
matrix computation (scipy's matrix logarithm), and ``solve``: the arguments it
hands to ``_core.pgo_solve`` (the shared interface) and, where the binding is
built, solved graphs against closed-form optima."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from liekit import SE2, SE3, SO2, SO3, _core
from liekit.solve import PoseGraph, SolveResult

GROUPS = [SO2, SE2, SO3, SE3]
HAS_SOLVER = hasattr(_core, "pgo_solve")


def _vee(G, L: np.ndarray) -> np.ndarray:
    """The tangent ``[ρ, φ]`` of a Lie-algebra matrix ``L`` (matrix logarithm)."""
    if G is SO2:
        return np.array([L[1, 0]])
    if G is SO3:
        return np.array([L[2, 1], L[0, 2], L[1, 0]])
    if G is SE2:
        return np.array([L[0, 2], L[1, 2], L[1, 0]])
    return np.array([L[0, 3], L[1, 3], L[2, 3], L[2, 1], L[0, 2], L[1, 0]])


def reference_cost(G, X, edges, Z, info, prior=None) -> float:
    """Σ eᵀΩe with e = vee(logm(Z⁻¹ Xi⁻¹ Xj)) from the elements' matrices (scipy)."""
    M, Mz = X.as_matrix(), Z.as_matrix()
    total = 0.0
    for k, (i, j) in enumerate(edges):
        E = np.linalg.inv(Mz[k]) @ np.linalg.inv(M[i]) @ M[j]
        e = _vee(G, np.real(scipy.linalg.logm(E)))
        total += e @ info[k] @ e
    if prior is not None:
        pi, pz, pinfo = prior
        Mp = pz.as_matrix()
        for k, i in enumerate(pi):
            e = _vee(G, np.real(scipy.linalg.logm(np.linalg.inv(Mp[k]) @ M[i])))
            total += e @ pinfo[k] @ e
    return float(total)


def random_info(rng, m, D):
    A = rng.normal(size=(m, D, D))
    return A @ np.swapaxes(A, 1, 2) + 0.1 * np.eye(D)


def random_graph(G, n=6, m=10, seed=0):
    rng = np.random.default_rng(seed)
    g = PoseGraph(G)
    X = G.random(n, rng=rng)
    g.add_variables(X)
    i = rng.integers(0, n, size=m)
    j = (i + rng.integers(1, n, size=m)) % n
    Z = G.random(m, rng=rng)
    info = random_info(rng, m, G.dof)
    g.add_between(i, j, Z, info)
    return g, X, np.stack([i, j], 1), Z, info


# ------------------------------------------------------------------------ cost


@pytest.mark.parametrize("G", GROUPS, ids=lambda G: G.__name__)
def test_cost_matches_matrix_logarithms(G):
    g, X, edges, Z, info = random_graph(G)
    rng = np.random.default_rng(5)
    pz = G.random(2, rng=rng)
    pinfo = random_info(rng, 2, G.dof)
    g.add_prior([1, 4], pz, pinfo)
    want = reference_cost(G, X, edges, Z, info, ([1, 4], pz, pinfo))
    assert abs(g.cost() - want) <= 1e-9 * want
    # at other elements
    Y = G.random(6, rng=rng)
    want = reference_cost(G, Y, edges, Z, info, ([1, 4], pz, pinfo))
    assert abs(g.cost(Y) - want) <= 1e-9 * want


@pytest.mark.parametrize("G", GROUPS, ids=lambda G: G.__name__)
def test_residuals_match_matrix_logarithms(G):
    g, X, edges, Z, _ = random_graph(G, seed=2)
    M, Mz = X.as_matrix(), Z.as_matrix()
    want = np.array(
        [
            _vee(G, np.real(scipy.linalg.logm(np.linalg.inv(Mz[k]) @ np.linalg.inv(M[i]) @ M[j])))
            for k, (i, j) in enumerate(edges)
        ]
    )
    np.testing.assert_allclose(g.residuals(), want, rtol=0, atol=1e-10)
    assert g.residuals().shape == (len(edges), G.dof)


def test_consistent_graph_has_zero_cost_and_information_broadcasts():
    X = SE3.random(4, rng=1)
    g = PoseGraph(SE3)
    g.add_variables(X)
    i, j = np.array([0, 1, 2, 0]), np.array([1, 2, 3, 3])
    g.add_between(i, j, X[i].between(X[j]), np.diag([1, 2, 3, 4, 5, 6.0]))
    assert g.cost() <= 1e-25
    assert g.information.shape == (4, 6, 6)


def test_empty_graph_costs_nothing():
    g = PoseGraph(SE2)
    g.add_variables(SE2.identity(3))
    assert g.cost() == 0.0 and g.residuals().shape == (0, 3)


# ------------------------------------------------------------------- validation


def _g(G=SE2, n=3):
    g = PoseGraph(G)
    g.add_variables(G.identity(n))
    return g


def test_group_must_be_a_liekit_group():
    with pytest.raises(TypeError, match="group must be one of SO2, SE2, SO3, SE3, got int"):
        PoseGraph(int)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "exc", "msg"),
    [
        ({"i": [0, 3]}, ValueError, "i[1] = 3 is out of range for 3 variables"),
        ({"j": [-1, 2]}, ValueError, "j[0] = -1 is out of range"),
        ({"i": [0.0, 1.0]}, TypeError, "i must hold integer indices, got dtype float64"),
        ({"i": [True, False]}, TypeError, "i must hold integer indices, got dtype bool"),
        ({"j": [1]}, ValueError, "i and j must have the same length, got 2 and 1"),
        ({"j": [0, 2]}, ValueError, "factor 0 connects variable 0 to itself"),
        ({"z": SE2.identity(3)}, ValueError, "z must hold 2 elements (one per factor), got 3"),
        ({"z": SO2.identity(2)}, TypeError, "z must be SE2 elements, got SO2"),
        ({"z": np.zeros((2, 4))}, TypeError, "use SE2.from_params"),
        ({"info": np.eye(4)}, ValueError, "info must have shape (2, 3, 3) or (3, 3), got (4, 4)"),
        ({"info": np.diag([1.0, -1.0, 1.0])}, ValueError, "info[0] is not positive semi-definite"),
        ({"info": np.array([[1.0, 0.5, 0], [0, 1, 0], [0, 0, 1]])}, ValueError, "not symmetric"),
        ({"info": np.diag([1.0, np.nan, 1.0])}, ValueError, "info[0] is not finite"),
        ({"info": "eye"}, TypeError, "info must be a real array"),
    ],
)
def test_add_between_rejects_bad_input(kwargs, exc, msg):
    args = {"i": [0, 1], "j": [1, 2], "z": SE2.identity(2), "info": np.eye(3)} | kwargs
    g = _g()
    with pytest.raises(exc) as info:
        g.add_between(**args)
    assert msg in str(info.value)
    assert g.num_edges == 0  # nothing half-added


def test_semidefinite_information_is_accepted_and_stored_symmetric():
    g = _g()
    om = np.diag([1.0, 0.0, 1e12])
    om[0, 1] = 1e-14  # within the symmetry tolerance
    g.add_between([0], [1], SE2.identity(), om)
    stored = g.information[0]
    np.testing.assert_array_equal(stored, stored.T)


def test_priors_and_fix_validate_indices():
    g = _g()
    with pytest.raises(ValueError, match="i\\[0\\] = 5 is out of range"):
        g.add_prior([5], SE2.identity(), np.eye(3))
    with pytest.raises(ValueError, match="z must hold 2 elements \\(one per prior\\), got 3"):
        g.add_prior([0, 1], SE2.identity(3), np.eye(3))
    with pytest.raises(ValueError, match="indices\\[0\\] = 3 is out of range"):
        g.fix([3])
    g.fix([2])
    g.fix(0)
    np.testing.assert_array_equal(g.fixed, [True, False, True])


def test_add_variables_returns_indices_and_checks_the_group():
    g = PoseGraph(SO3)
    np.testing.assert_array_equal(g.add_variables(SO3.identity(2)), [0, 1])
    np.testing.assert_array_equal(g.add_variables(SO3.identity()), [2])
    with pytest.raises(TypeError, match="x0 must be SO3 elements, got SE3"):
        g.add_variables(SE3.identity(2))
    with pytest.raises(ValueError, match="x must hold 3 elements"):
        g.cost(SO3.identity(2))


# ------------------------------------------------------------------------ solve


class FakeSolver:
    """Stands in for ``_core.pgo_solve``: records the arguments, returns x0."""

    def __init__(self):
        self.args = None

    def __call__(self, *args, **kwargs):
        self.args = args
        self.kwargs = kwargs
        x0 = args[1]
        n_it = 2
        hist = {
            "iteration": np.arange(n_it + 1),
            "cost": np.array([3.0, 2.0, 1.0]),
            "step_norm": np.array([0.0, 0.5, 0.1]),
            "damping": np.array([1e-4, 1e-5, 1e-6]),
            "time": np.array([0.0, 0.1, 0.2]),
            "linearize_time": np.zeros(3),
            "factorize_time": np.zeros(3),
            "converged": True,
        }
        return x0.copy(), hist, np.zeros(0)


def test_solve_passes_the_shared_interface_arguments(monkeypatch):
    fake = FakeSolver()
    monkeypatch.setattr(_core, "pgo_solve", fake, raising=False)
    g, *_ = random_graph(SE3, n=5, m=7)
    g.add_prior([2], SE3.identity(), np.eye(6))
    g.fix([0])
    r = g.solve(method="dogleg", max_iterations=7, rel_tol=1e-8, abs_tol=1e-9, robust="huber",
                robust_delta=2.5, verbose=True)  # fmt: skip
    gid, x0, fixed, edges, z, info, pi, pz, pinfo, method, it, rt, at, rob, rd, verb = fake.args
    assert gid == SE3._gid and method == "dogleg" and it == 7 and rob == "huber"
    # verbose is printed from Python by the progress callback, not by the core
    assert (rt, at, rd, verb) == (1e-8, 1e-9, 2.5, False)
    assert callable(fake.kwargs["progress"]) and fake.kwargs["custom"] == []
    assert fake.kwargs["vector_dims"].shape == (0,) and fake.kwargs["vector_x0"].shape == (0,)
    for a, dt, shape in [
        (x0, np.float64, (5, 7)),
        (fixed, np.bool_, (5,)),
        (edges, np.int64, (7, 2)),
        (z, np.float64, (7, 7)),
        (info, np.float64, (7, 6, 6)),
        (pi, np.int64, (1,)),
        (pz, np.float64, (1, 7)),
        (pinfo, np.float64, (1, 6, 6)),
    ]:
        assert a.dtype == dt and a.shape == shape and a.flags.c_contiguous
    assert fixed.tolist() == [True, False, False, False, False]
    assert isinstance(r, SolveResult) and r.method == "dogleg"
    assert (r.initial_cost, r.final_cost, r.iterations, r.converged) == (3.0, 1.0, 2, True)
    np.testing.assert_array_equal(r.x.params, g.x0.params)
    with pytest.raises(AttributeError):
        r.final_cost = 0.0  # type: ignore[misc]
    g.solve(robust=None)
    assert fake.args[13] == "none"


@pytest.mark.parametrize(
    ("kwargs", "exc", "msg"),
    [
        ({"method": "newton"}, ValueError, "unknown method 'newton'; choose from"),
        ({"max_iterations": -1}, ValueError, "max_iterations must be >= 0, got -1"),
        ({"max_iterations": 2.0}, TypeError, "max_iterations must be an int, got float"),
        ({"rel_tol": -1.0}, ValueError, "rel_tol must be finite and >= 0"),
        ({"abs_tol": np.nan}, ValueError, "abs_tol must be finite and >= 0"),
        ({"rel_tol": "1e-3"}, TypeError, "rel_tol must be a real number, got str"),
        ({"robust": "tukey"}, ValueError, "unknown robust kernel 'tukey'"),
        ({"robust_delta": 0.0}, ValueError, "robust_delta must be finite and > 0"),
    ],
)
def test_solve_rejects_bad_options(monkeypatch, kwargs, exc, msg):
    monkeypatch.setattr(_core, "pgo_solve", FakeSolver(), raising=False)
    g, *_ = random_graph(SE2)
    with pytest.raises(exc, match=None) as info:
        g.solve(**kwargs)
    assert msg in str(info.value)


# --------------------------------------- the real solver (where it is built)

needs_solver = pytest.mark.skipif(not HAS_SOLVER, reason="_core has no pgo_solve in this build")


@needs_solver
@pytest.mark.parametrize("method", ["lm", "gn", "dogleg"])
def test_so2_graph_with_loops_reaches_the_linear_least_squares_optimum(method):
    """SO(2) is abelian: with angles well inside (−π, π), e = θ_j − θ_i − z, so the
    optimum is the weighted linear least-squares solution, computed by NumPy."""
    rng = np.random.default_rng(7)
    n, m = 8, 20
    i = rng.integers(0, n, size=m)
    j = (i + rng.integers(1, n, size=m)) % n
    theta = rng.uniform(-0.4, 0.4, size=n)
    z = theta[j] - theta[i] + rng.normal(scale=0.05, size=m)
    w = rng.uniform(0.5, 5.0, size=m)
    g = PoseGraph(SO2)
    g.add_variables(SO2.from_angle(theta + rng.normal(scale=0.05, size=n)))
    g.add_between(i, j, SO2.from_angle(z), w[:, None, None])
    g.fix([0])
    r = g.solve(method=method, max_iterations=50)
    t0 = float(g.x0[0].log()[0])
    A = np.zeros((m, n))
    A[np.arange(m), j] += 1
    A[np.arange(m), i] -= 1
    sw = np.sqrt(w)
    sol, *_ = np.linalg.lstsq(sw[:, None] * A[:, 1:], sw * (z - A[:, 0] * t0), rcond=None)
    got = np.asarray(r.x.log()).reshape(n)
    np.testing.assert_allclose(got[1:], sol, atol=1e-9)
    assert abs(got[0] - t0) <= 4e-16  # fixed (one rounding of the renormalization)
    res = A[:, 1:] @ sol + A[:, 0] * t0 - z
    assert abs(r.final_cost - float(np.sum(w * res**2))) <= 1e-9 * r.final_cost


@needs_solver
@pytest.mark.parametrize("G", [SE2, SE3], ids=lambda G: G.__name__)
def test_tree_graph_is_solved_by_composing_the_measurements(G):
    """A tree with a prior on its root has a zero-cost optimum X_j = X_i ∘ Z."""
    rng = np.random.default_rng(3)
    parent = np.array([0, 0, 1, 1, 2, 4, 5])
    child = np.arange(1, 8)
    Z = G.exp(rng.normal(size=(7, G.dof)) * 0.5)
    root = G.random(rng=rng)
    want = [root]
    for k in range(7):  # the reference: sequential composition (8 poses)
        want.append(want[parent[k]] @ Z[k])
    g = PoseGraph(G)
    g.add_variables(G.exp(rng.normal(size=(8, G.dof)) * 0.3))
    g.add_between(parent, child, Z, random_info(rng, 7, G.dof))
    g.add_prior([0], root, np.eye(G.dof))
    r = g.solve(max_iterations=100)
    for k in range(8):
        np.testing.assert_allclose(r.x[k].as_matrix(), want[k].as_matrix(), atol=1e-8)
    assert r.final_cost <= 1e-14


@needs_solver
def test_two_equal_rotation_measurements_meet_at_the_geodesic_midpoint():
    """SO(3), isotropic equal weights: argmin ‖Log(Z1⁻¹X)‖² + ‖Log(Z2⁻¹X)‖² is the
    midpoint Z1 Exp(½ Log(Z1⁻¹ Z2)) (scipy's Slerp at ½ as the reference)."""
    from scipy.spatial.transform import Rotation, Slerp

    z1 = SO3.random(rng=4)
    Z = SO3.concatenate([z1.reshape(1), z1.plus([0.6, -0.5, 0.4]).reshape(1)])
    g = PoseGraph(SO3)
    g.add_variables(SO3.identity(1))
    g.add_prior([0, 0], Z, np.eye(3))
    r = g.solve(max_iterations=100, rel_tol=1e-15)
    mid = Slerp([0, 1], Rotation.from_quat(Z.as_quat()))(0.5)
    np.testing.assert_allclose(r.x[0].as_matrix(), mid.as_matrix(), atol=1e-8)


@needs_solver
def test_two_conflicting_rotation_measurements_average_by_weight():
    """SO2: X0 fixed at 0, two measurements θ1, θ2 of X1 with weights w1, w2: the
    optimum is (w1 θ1 + w2 θ2)/(w1 + w2)."""
    g = PoseGraph(SO2)
    g.add_variables(SO2.from_angle([0.0, 0.3]))
    g.add_between([0, 0], [1, 1], SO2.from_angle([0.2, 0.5]), np.array([[[1.0]], [[3.0]]]))
    g.fix([0])
    r = g.solve(max_iterations=30)
    want = (0.2 + 3 * 0.5) / 4
    assert abs(float(r.x[1].log()[0]) - want) <= 1e-10


@needs_solver
def test_consistent_loop_is_solved_to_zero_cost():
    X = SE2.random(5, rng=11)
    i, j = np.array([0, 1, 2, 3, 4]), np.array([1, 2, 3, 4, 0])
    g = PoseGraph(SE2)
    g.add_variables(X.plus(np.random.default_rng(1).normal(size=(5, 3)) * 0.1))
    g.add_between(i, j, X[i].between(X[j]), np.eye(3))
    g.add_prior([0], X[0], np.eye(3) * 100)
    r = g.solve(abs_tol=0.0)  # the default stops at a cost of 1e-12
    assert r.final_cost <= 1e-16 and r.converged
    np.testing.assert_allclose(r.x.params, X.params, atol=1e-8)


# ------------------------------------------------------------ docs/solve.md


def test_docs_solve_examples_run():
    """Every ```python block of docs/solve.md runs, in page order, in one
    namespace (the solving block asserts only where the binding is built)."""
    import pathlib
    import re

    text = (pathlib.Path(__file__).resolve().parents[1] / "docs" / "solve.md").read_text()
    blocks = re.findall(r"^```python\n(.*?)^```", text, re.S | re.M)
    assert len(blocks) >= 3
    ns: dict = {"__name__": "docs_example"}
    for k, code in enumerate(blocks):
        exec(compile(code, f"docs/solve.md block {k}", "exec"), ns)  # noqa: S102
