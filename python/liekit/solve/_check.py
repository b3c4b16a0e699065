"""``check_factor``: a custom factor's Jacobians against central differences."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._base import LieGroup

__all__ = ["check_factor"]


def check_factor(
    fn: Callable[..., Any],
    poses: Sequence[LieGroup] = (),
    vectors: Sequence[ArrayLike] = (),
    eps: float = 1e-6,
) -> list[float]:
    """The largest error of each slot's Jacobian returned by a custom factor
    function ``fn`` (see :meth:`PoseGraph.add_factor`), against central
    differences.

    For a pose slot the difference is taken along the right perturbation the
    solver uses, ``(e(X ∘ Exp(ε u_c)) − e(X ∘ Exp(−ε u_c))) / 2ε`` for each
    tangent direction ``u_c`` (``[ρ, φ]`` order); for a vector slot along
    ``v ± ε u_c``. The truncation error is ``O(ε²)``, the rounding error
    ``O(eps_machine / ε)``: with ``ε = 1e-6`` a correct Jacobian of a smooth
    residual of unit size shows errors of about ``1e-9``.

    Parameters
    ----------
    fn : callable
        ``fn(X_1, …, X_a, v_1, …, v_b) -> (e (n, dim), [J_1, …, J_{a+b}])``.
    poses : sequence of group batches, each shape (n,)
    vectors : sequence of array_like, each shape (n, m_t)
    eps : float > 0
        The difference step.

    Returns
    -------
    list of float
        One entry a slot (poses first): ``max |J_analytic − J_numeric|`` over
        its factors and entries.
    """
    if not callable(fn):
        raise TypeError(f"fn must be callable, got {type(fn).__name__}")
    if not (np.isfinite(eps) and eps > 0):
        raise ValueError(f"eps must be finite and > 0, got {eps!r}")
    X = list(poses)
    for s, x in enumerate(X):
        if not isinstance(x, LieGroup):
            raise TypeError(f"poses[{s}] must be a batch of group elements, got {type(x).__name__}")
    V = [np.asarray(v, dtype=np.float64) for v in vectors]
    for t, v in enumerate(V):
        if v.ndim != 2:
            raise ValueError(f"vectors[{t}] must have shape (n, m), got {v.shape}")

    def residual(xs: list[LieGroup], vs: list[NDArray[np.float64]]) -> NDArray[np.float64]:
        return np.asarray(fn(*xs, *vs)[0], dtype=np.float64)

    e, jac = fn(*X, *V)
    jac = [np.asarray(j, dtype=np.float64) for j in jac]
    if len(jac) != len(X) + len(V):
        raise ValueError(f"fn returned {len(jac)} Jacobians for {len(X) + len(V)} slots")
    errors = []
    for s, x in enumerate(X):
        d = int(type(x).dof)
        n = len(np.asarray(x.params).reshape(-1, int(type(x).param_dim)))
        num = np.empty((*np.shape(e), d))
        for c in range(d):
            u = np.zeros((n, d))
            u[:, c] = eps
            xp, xm = list(X), list(X)
            xp[s] = x.plus(u)
            xm[s] = x.plus(-u)
            num[..., c] = (residual(xp, V) - residual(xm, V)) / (2 * eps)
        errors.append(float(np.abs(jac[s] - num).max(initial=0.0)))
    for t, v in enumerate(V):
        m = v.shape[1]
        num = np.empty((*np.shape(e), m))
        for c in range(m):
            vp, vm = list(V), list(V)
            vp[t] = v.copy()
            vm[t] = v.copy()
            vp[t][:, c] += eps
            vm[t][:, c] -= eps
            num[..., c] = (residual(X, vp) - residual(X, vm)) / (2 * eps)
        errors.append(float(np.abs(jac[len(X) + t] - num).max(initial=0.0)))
    return errors
