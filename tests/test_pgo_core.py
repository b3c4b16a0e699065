"""Tests of the pose-graph solver binding ``_core.pgo_solve`` (crates/liekit-solve).

References are independent of liekit: SE(2)/SE(3) logarithms written here in
NumPy (SE(3)'s rotation part through scipy's ``Rotation``), optima from
ground truth, closed forms and ``scipy.optimize.least_squares``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from liekit import _core

SE2_GID, SE3_GID = 1, 3

# ---------------------------------------------------------------- references


def se2_mat(p: NDArray[np.float64]) -> NDArray[np.float64]:
    """(n, 4) liekit SE2 params [cos, sin, x, y] -> (n, 3, 3)."""
    m = np.zeros((len(p), 3, 3))
    m[:, 0, 0], m[:, 0, 1], m[:, 1, 0], m[:, 1, 1] = p[:, 0], -p[:, 1], p[:, 1], p[:, 0]
    m[:, :2, 2] = p[:, 2:]
    m[:, 2, 2] = 1
    return m


def se2_params(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """(n, 3) [x, y, θ] -> liekit params."""
    return np.stack([np.cos(x[:, 2]), np.sin(x[:, 2]), x[:, 0], x[:, 1]], axis=1)


def se2_log(m: NDArray[np.float64]) -> NDArray[np.float64]:
    th = np.arctan2(m[:, 1, 0], m[:, 0, 0])
    a = np.where(np.abs(th) < 1e-9, 1 - th**2 / 6, np.sin(th) / np.where(th == 0, 1, th))
    b = np.where(np.abs(th) < 1e-9, th / 2, (1 - np.cos(th)) / np.where(th == 0, 1, th))
    v = np.stack([np.stack([a, -b], -1), np.stack([b, a], -1)], -2)
    rho = np.linalg.solve(v, m[:, :2, 2][..., None])[..., 0]
    return np.concatenate([rho, th[:, None]], axis=1)


def se3_mat(p: NDArray[np.float64]) -> NDArray[np.float64]:
    from scipy.spatial.transform import Rotation

    m = np.zeros((len(p), 4, 4))
    m[:, :3, :3] = Rotation.from_quat(p[:, :4]).as_matrix()
    m[:, :3, 3] = p[:, 4:]
    m[:, 3, 3] = 1
    return m


def se3_log(m: NDArray[np.float64]) -> NDArray[np.float64]:
    from scipy.spatial.transform import Rotation

    phi = Rotation.from_matrix(m[:, :3, :3]).as_rotvec()
    th = np.linalg.norm(phi, axis=1)
    k = np.zeros((len(m), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -phi[:, 2], phi[:, 1], -phi[:, 0]
    k = k - k.transpose(0, 2, 1)
    ths = np.where(th < 1e-8, 1, th)
    b = np.where(th < 1e-8, 0.5, (1 - np.cos(th)) / ths**2)
    c = np.where(th < 1e-8, 1 / 6, (th - np.sin(th)) / ths**3)
    v = np.eye(3) + b[:, None, None] * k + c[:, None, None] * (k @ k)
    rho = np.linalg.solve(v, m[:, :3, 3][..., None])[..., 0]
    return np.concatenate([rho, phi], axis=1)


def residuals(
    gid: int, x: NDArray[np.float64], edges: NDArray[np.int64], z: NDArray[np.float64]
) -> NDArray[np.float64]:
    mat, log = (se2_mat, se2_log) if gid == SE2_GID else (se3_mat, se3_log)
    xm, zm = mat(x), mat(z)
    e = np.linalg.inv(zm) @ np.linalg.inv(xm[edges[:, 0]]) @ xm[edges[:, 1]]
    return log(e)


def ref_cost(gid: int, x: Any, edges: Any, z: Any, info: Any) -> float:
    e = residuals(gid, x, edges, z)
    return float(np.einsum("ni,nij,nj->", e, info, e))


# ---------------------------------------------------------------- graphs


def circle_graph(gid: int, n: int, noise: float, seed: int) -> dict[str, Any]:
    """Truth on a circle, odometry + loop closures; z perturbed by `noise`."""
    rng = np.random.default_rng(seed)
    ang = np.arange(n) * 2 * np.pi / n
    edges = np.array(
        [(k, k + 1) for k in range(n - 1)] + [(k, (k + n // 2) % n) for k in range(0, n, 4)],
        dtype=np.int64,
    )
    if gid == SE2_GID:
        truth = se2_params(np.stack([4 * np.cos(ang), 4 * np.sin(ang), ang + np.pi / 2], 1))
        tm = se2_mat(truth)
        zm = np.linalg.inv(tm[edges[:, 0]]) @ tm[edges[:, 1]]
        dz = rng.normal(scale=noise, size=(len(edges), 3))
        zp = zm[:, :2, :2] @ np.stack([np.cos(dz[:, 2]), np.sin(dz[:, 2])], 1)[..., None]
        z = np.concatenate([zp[..., 0], zm[:, :2, 2] + dz[:, :2]], 1)
        x0 = se2_params(
            np.stack([4 * np.cos(ang), 4 * np.sin(ang), ang + np.pi / 2], 1)
            + rng.normal(scale=0.2, size=(n, 3))
        )
        d = 3
    else:
        from scipy.spatial.transform import Rotation

        rot = Rotation.from_rotvec(np.stack([0.1 * np.sin(ang), 0.0 * ang, ang], 1))
        truth = np.concatenate(
            [rot.as_quat(), np.stack([4 * np.cos(ang), 4 * np.sin(ang), 0.2 * ang], 1)], 1
        )
        tm = se3_mat(truth)
        zm = np.linalg.inv(tm[edges[:, 0]]) @ tm[edges[:, 1]]
        zr = Rotation.from_matrix(zm[:, :3, :3]) * Rotation.from_rotvec(
            rng.normal(scale=noise, size=(len(edges), 3))
        )
        z = np.concatenate(
            [zr.as_quat(), zm[:, :3, 3] + rng.normal(scale=noise, size=(len(edges), 3))], 1
        )
        x0r = rot * Rotation.from_rotvec(rng.normal(scale=0.1, size=(n, 3)))
        x0 = np.concatenate([x0r.as_quat(), truth[:, 4:] + rng.normal(scale=0.2, size=(n, 3))], 1)
        d = 6
    x0[0] = truth[0]
    w = np.linspace(1.0, 50.0, d)
    info = np.broadcast_to(np.diag(w), (len(edges), d, d)).copy()
    fixed = np.zeros(n, bool)
    fixed[0] = True
    return dict(gid=gid, x0=x0, fixed=fixed, edges=edges, z=z, info=info, truth=truth, d=d)


def run(
    g: dict[str, Any], method: str = "lm", robust: str = "none", delta: float = 1.0, **kw: Any
) -> Any:
    d, p = g["d"], g["x0"].shape[1]
    args: dict[str, Any] = dict(
        prior_index=np.zeros(0, np.int64),
        prior_z=np.zeros((0, p)),
        prior_info=np.zeros((0, d, d)),
    )
    args.update(kw)
    return _core.pgo_solve(
        g["gid"], g["x0"], g["fixed"], g["edges"], g["z"], g["info"],
        args["prior_index"], args["prior_z"], args["prior_info"],
        method, 100, 1e-12, 0.0, robust, delta, False,
    )[:2]  # fmt: skip


def same_pose(gid: int, a: Any, b: Any) -> float:
    mat, log = (se2_mat, se2_log) if gid == SE2_GID else (se3_mat, se3_log)
    return float(np.abs(log(np.linalg.inv(mat(a)) @ mat(b))).max())


# ---------------------------------------------------------------- tests

KEYS = ["iteration", "cost", "step_norm", "damping", "time", "linearize_time", "factorize_time"]


@pytest.mark.parametrize("gid", [SE2_GID, SE3_GID])
@pytest.mark.parametrize("method", ["lm", "gn", "dogleg"])
def test_noise_free_graph_reaches_truth(gid: int, method: str) -> None:
    g = circle_graph(gid, 24, 0.0, 1)
    x, h = run(g, method)
    assert sorted(h) == sorted([*KEYS, "converged"])
    assert all(len(h[k]) == len(h["cost"]) for k in KEYS)
    assert h["converged"] is True  # the noise-free optimum, well within max_iterations
    assert h["cost"][0] == pytest.approx(
        ref_cost(gid, g["x0"], g["edges"], g["z"], g["info"]), rel=1e-12
    )
    assert h["cost"][0] > 1.0
    assert h["cost"][-1] < 1e-16
    assert same_pose(gid, x, g["truth"]) < 1e-8
    np.testing.assert_array_equal(x[0], g["x0"][0])  # fixed


@pytest.mark.parametrize("gid", [SE2_GID, SE3_GID])
def test_reported_cost_matches_independent_cost(gid: int) -> None:
    g = circle_graph(gid, 30, 0.05, 2)
    x, h = run(g, "lm")
    assert h["cost"][-1] == pytest.approx(
        ref_cost(gid, x, g["edges"], g["z"], g["info"]), rel=1e-10
    )
    assert h["cost"][-1] < 0.05 * h["cost"][0]


def test_noisy_se2_matches_scipy_least_squares() -> None:
    from scipy.optimize import least_squares

    g = circle_graph(SE2_GID, 16, 0.05, 3)
    chol = np.linalg.cholesky(g["info"])  # Ω = L Lᵀ: ‖Lᵀ e‖² = eᵀΩe
    xyz0 = np.concatenate([g["x0"][:, 2:], np.arctan2(g["x0"][:, 1], g["x0"][:, 0])[:, None]], 1)

    def fun(v: NDArray[np.float64]) -> NDArray[np.float64]:
        xs = np.concatenate([xyz0[:1], v.reshape(-1, 3)])
        e = residuals(SE2_GID, se2_params(xs), g["edges"], g["z"])
        return np.einsum("nji,nj->ni", chol, e).ravel()

    ref = least_squares(fun, xyz0[1:].ravel(), xtol=1e-15, ftol=1e-15, gtol=1e-15)
    xs = se2_params(np.concatenate([xyz0[:1], ref.x.reshape(-1, 3)]))
    for method in ["lm", "gn", "dogleg"]:
        x, h = run(g, method)
        assert h["cost"][-1] == pytest.approx(2 * ref.cost, rel=1e-9)
        assert same_pose(SE2_GID, x, xs) < 1e-6


def test_two_poses_with_prior_closed_form() -> None:
    # X0 free with a prior Z0, one edge Z01: optimum X0 = Z0, X1 = Z0 Z01
    p0 = np.array([[0.1, -0.2, 0.3, 0.9]]) / np.linalg.norm([0.1, -0.2, 0.3, 0.9])
    pz0 = np.concatenate([p0, [[1.0, 2.0, -1.0]]], 1)
    q = np.array([[0.0, 0.6, 0.0, 0.8]])
    pz01 = np.concatenate([q, [[0.5, 0.0, 0.2]]], 1)
    g = dict(
        gid=SE3_GID,
        x0=np.array([[0, 0, 0, 1.0, 0, 0, 0]] * 2),
        fixed=np.zeros(2, bool),
        edges=np.array([[0, 1]]),
        z=pz01,
        info=2 * np.eye(6)[None],
        d=6,
    )
    x, h = run(g, "lm", prior_index=np.array([0]), prior_z=pz0, prior_info=np.eye(6)[None])
    x1 = se3_mat(pz0) @ se3_mat(pz01)
    assert same_pose(SE3_GID, x[:1], pz0) < 1e-10
    assert np.abs(se3_mat(x[1:]) - x1).max() < 1e-10
    assert h["cost"][-1] < 1e-20


@pytest.mark.parametrize("robust", ["huber", "cauchy"])
def test_robust_cost(robust: str) -> None:
    g = circle_graph(SE2_GID, 20, 0.05, 4)
    g["z"][5, 2:] += 3.0  # an outlier
    x, h = run(g, "lm", robust=robust, delta=1.0)
    e = residuals(SE2_GID, g["x0"], g["edges"], g["z"])
    s2 = np.einsum("ni,nij,nj->n", e, g["info"], e)
    s = np.sqrt(s2)
    rho = np.where(s <= 1, s2, 2 * s - 1) if robust == "huber" else np.log1p(s2)
    assert h["cost"][0] == pytest.approx(rho.sum(), rel=1e-12)
    # the robust solution stays closer to the truth than the plain one
    xp, _ = run(g, "lm")
    assert same_pose(SE2_GID, x, g["truth"]) < same_pose(SE2_GID, xp, g["truth"])


def base_args() -> list[Any]:
    g = circle_graph(SE2_GID, 6, 0.0, 5)
    return [
        SE2_GID, g["x0"], g["fixed"], g["edges"], g["z"], g["info"],
        np.zeros(0, np.int64), np.zeros((0, 4)), np.zeros((0, 3, 3)),
        "lm", 10, 1e-10, 0.0, "none", 1.0, False,
    ]  # fmt: skip


@pytest.mark.parametrize(
    ("pos", "value", "match"),
    [
        (3, np.array([[0, 1], [1, 9]]), r"edges\[1\] = \(1, 9\) is out of range for 6 variables"),
        (3, np.array([[0, -1]]), r"edges\[0\] = \(0, -1\) is out of range"),
        (3, np.zeros((2, 3), np.int64), r"edges must have shape \(m, 2\)"),
        (1, np.full((6, 4), np.nan), r"x0 row 0 is not finite"),
        (1, np.zeros((6, 3)), r"x0 must have shape \(n, 4\)"),
        (2, np.zeros(5, bool), r"fixed must have shape \(6,\)"),
        (5, np.zeros((2, 3, 3)), r"info must have shape"),
        (6, np.array([7]), r"prior_index\[0\] = 7 is out of range"),
        (9, "newton", r"method must be 'lm', 'gn' or 'dogleg'"),
        (13, "tukey", r"robust must be 'none', 'huber' or 'cauchy'"),
        (0, 9, r"unknown group id 9"),
    ],
)
def test_errors(pos: int, value: Any, match: str) -> None:
    args = base_args()
    args[pos] = value
    if pos == 6:
        args[7], args[8] = np.zeros((1, 4)) + [1, 0, 0, 0], np.eye(3)[None]
    with pytest.raises(ValueError, match=match):
        _core.pgo_solve(*args)


def test_bad_info_and_delta() -> None:
    args = base_args()
    args[5] = args[5].copy()
    args[5][2, 1, 1] = np.inf
    with pytest.raises(ValueError, match=r"info\[2\] is not finite"):
        _core.pgo_solve(*args)
    args = base_args()
    args[13], args[14] = "huber", -1.0
    with pytest.raises(ValueError, match="robust_delta must be positive"):
        _core.pgo_solve(*args)


@pytest.mark.parametrize("method", ["lm", "gn", "dogleg"])
def test_so3_and_so2_noise_free(method: str) -> None:
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(6)
    n = 12
    truth = Rotation.from_rotvec(rng.normal(scale=1.0, size=(n, 3)))
    edges = np.array([(k, (k + 1) % n) for k in range(n)] + [(0, 6), (3, 9)], dtype=np.int64)
    z = (truth[edges[:, 0]].inv() * truth[edges[:, 1]]).as_quat()
    x0 = (truth * Rotation.from_rotvec(rng.normal(scale=0.2, size=(n, 3)))).as_quat()
    x0[0] = truth[0].as_quat()
    fixed = np.zeros(n, bool)
    fixed[0] = True
    info = np.broadcast_to(np.eye(3), (len(edges), 3, 3)).copy()
    args = (np.zeros(0, np.int64), np.zeros((0, 4)), np.zeros((0, 3, 3)))
    x, h, _ = _core.pgo_solve(
        2, x0, fixed, edges, z, info, *args, method, 50, 1e-12, 0.0, "none", 1.0, False
    )
    err = (Rotation.from_quat(x).inv() * truth).magnitude()
    assert err.max() < 1e-9
    assert h["cost"][-1] < 1e-18
    # SO(2): angles on a cycle
    ang = rng.uniform(-3, 3, n)
    zz = ang[edges[:, 1]] - ang[edges[:, 0]]
    a0 = ang + rng.normal(scale=0.2, size=n)
    a0[0] = ang[0]
    p = lambda a: np.stack([np.cos(a), np.sin(a)], 1)  # noqa: E731
    x, h, _ = _core.pgo_solve(
        0, p(a0), fixed, edges, p(zz), np.ones((len(edges), 1, 1)),
        np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros((0, 1, 1)),
        method, 50, 1e-12, 0.0, "none", 1.0, False,
    )  # fmt: skip
    d = np.angle(np.exp(1j * (np.arctan2(x[:, 1], x[:, 0]) - ang)))
    assert np.abs(d).max() < 1e-9


@pytest.mark.parametrize("method", ["lm", "gn", "dogleg"])
def test_converged_is_false_at_the_iteration_limit(method: str) -> None:
    """One iteration from a noisy start cannot meet a stopping rule at
    rel_tol 1e-12: the history says so (``converged`` False), and the cost
    still decreased."""
    g = circle_graph(SE2_GID, 24, 0.05, 3)
    _, h, _ = _core.pgo_solve(
        g["gid"], g["x0"], g["fixed"], g["edges"], g["z"], g["info"],
        np.zeros(0, np.int64), np.zeros((0, 4)), np.zeros((0, 3, 3)),
        method, 1, 1e-12, 0.0, "none", 1.0, False,
    )  # fmt: skip
    assert h["converged"] is False and len(h["cost"]) == 2
    assert h["cost"][1] < h["cost"][0]
