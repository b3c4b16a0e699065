"""Estimate a rotation from noisy vector pairs by Gauss–Newton on SO(3).

Model: b_i = R a_i + noise. Residuals r_i(R) = R a_i − b_i; for a right
perturbation R ⊕ δ = R Exp(δ) their Jacobians are J_i = ∂(R a_i)/∂δ = −R [a_i]×,
which `act(..., jacobians=True)` returns batched. Each step solves the normal
equations (Σ J_iᵀ J_i) δ = −Σ J_iᵀ r_i and updates R ← R ⊕ δ with `plus`.
Only liekit's `plus`, `act` (with Jacobians) and NumPy are used.

Run: python3 docs/examples/gauss_newton_rotation.py
"""

from typing import Any

import numpy as np
from numpy.typing import NDArray

from liekit import SO3

Array = NDArray[np.floating[Any]]


def estimate_rotation(
    a: Array, b: Array, iterations: int = 10, tol: float = 1e-12
) -> tuple[SO3, list[float]]:
    """Gauss–Newton estimate of R with b ≈ R a, starting from the identity.

    a, b: (N, 3) arrays. Returns (R, history of the cost ½ Σ |r_i|²).
    """
    r_est = SO3.identity()
    history: list[float] = []
    for _ in range(iterations):
        pred, j_rot, _ = r_est.act(a, jacobians=True)  # (N, 3), (N, 3, 3), (N, 3, 3)
        res = pred - b
        history.append(0.5 * float(np.sum(res**2)))
        h = np.einsum("nki,nkj->ij", j_rot, j_rot)  # Σ Jᵀ J
        g = np.einsum("nki,nk->i", j_rot, res)  # Σ Jᵀ r
        delta = np.linalg.solve(h, -g)
        r_est = r_est.plus(delta)  # R ⊕ δ = R Exp(δ)
        if np.linalg.norm(delta) < tol:
            break
    return r_est, history


def main(seed: int = 0, n: int = 200, noise: float = 1e-3) -> tuple[SO3, SO3, list[float]]:
    rng = np.random.default_rng(seed)
    r_true = SO3.random(rng=rng)
    a = rng.normal(size=(n, 3))
    b = r_true.act(a) + noise * rng.normal(size=(n, 3))
    r_est, history = estimate_rotation(a, b)
    err = float((r_true.inverse() @ r_est).magnitude())
    for k, c in enumerate(history):
        print(f"iteration {k}: cost {c:.6e}")
    print(f"angle between estimate and truth: {err:.3e} rad (noise {noise:g})")
    return r_true, r_est, history


if __name__ == "__main__":
    main()
