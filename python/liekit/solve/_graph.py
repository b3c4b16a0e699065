"""``PoseGraph``: variables that are group elements, between factors, priors.

The cost of a graph at the elements ``X`` is (Grisetti et al. 2010, "A tutorial
on graph-based SLAM", eq. 3; Dellaert & Kaess 2017, "Factor graphs for robot
perception", Sec. 2)::

    F(X) = Σ_k e_kᵀ Ω_k e_k,      e_k = Log(Z_k⁻¹ ∘ X_i⁻¹ ∘ X_j)     (between factors)
                                  e_k = Log(Z_k⁻¹ ∘ X_i)             (priors)

with liekit's logarithm (the full SE(n) log, tangent ``[ρ, φ]``: translation
first; Solà et al. 2018, "A micro Lie theory", eqs. 13, 26) and ``Ω_k`` in the
same ``[ρ, φ]`` order. This is *twice* what GTSAM's ``graph.error(values)``
reports (GTSAM sums ``½ eᵀΩe``). Everything is computed with liekit's batch
kernels (``between``, ``log``) over all factors at once: no Python loop over
factors or variables.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import SE2, SE3, SO2, SO3, _core
from .._base import LieGroup

__all__ = ["PoseGraph", "SolveResult", "check_information"]

_GROUPS: tuple[type[LieGroup], ...] = (SO2, SE2, SO3, SE3)
_METHODS = ("lm", "gn", "dogleg")
_ROBUST = ("none", "huber", "cauchy")
_HISTORY_KEYS = (
    "iteration",
    "cost",
    "step_norm",
    "damping",
    "time",
    "linearize_time",
    "factorize_time",
    "converged",
)
#: relative tolerance of the symmetry and positive semi-definiteness checks of Ω
INFO_RTOL = 1e-9

_F64 = NDArray[np.float64]
_I64 = NDArray[np.int64]


def check_information(info: _F64) -> tuple[int, str] | None:
    """The first information matrix of ``info`` ``(m, D, D)`` that is not finite,
    symmetric and positive semi-definite, as ``(index, reason)``, or None.

    Symmetric: ``|Ω − Ωᵀ| ≤ 1e-9 · max|Ω|`` entrywise. Positive semi-definite:
    the smallest eigenvalue of ``(Ω + Ωᵀ)/2`` is ``≥ −1e-9 · max(|λ|)`` (a
    relative bound, because information matrices of one graph span many orders
    of magnitude: intel's span about 12).
    """
    if info.shape[0] == 0:
        return None
    finite = np.isfinite(info).all(axis=(1, 2))
    if not finite.all():
        return int(np.argmin(finite)), "is not finite"
    scale = np.abs(info).max(axis=(1, 2))
    asym = np.abs(info - np.swapaxes(info, 1, 2)).max(axis=(1, 2))
    bad = asym > INFO_RTOL * scale
    if bad.any():
        return int(np.argmax(bad)), "is not symmetric"
    lam = np.linalg.eigvalsh(0.5 * (info + np.swapaxes(info, 1, 2)))
    bad = lam[:, 0] < -INFO_RTOL * np.abs(lam).max(axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        return k, f"is not positive semi-definite (smallest eigenvalue {lam[k, 0]!r})"
    return None


@dataclass(frozen=True)
class SolveResult:
    """The result of :meth:`PoseGraph.solve`.

    Attributes
    ----------
    x : LieGroup
        The optimized elements, a batch ``(n,)`` of the graph's group.
    history : dict of str to ndarray
        One entry per iteration (iteration 0 = the initial guess): ``iteration``
        (int64), ``cost`` (``Σ eᵀΩe``, robust-weighted with a kernel),
        ``step_norm`` (``‖δ‖`` of the step taken), ``damping`` (LM's λ or the
        dogleg's trust radius; 0 for Gauss–Newton), ``time`` (seconds since the
        start), ``linearize_time`` and ``factorize_time`` (seconds spent in that
        iteration).
    initial_cost, final_cost : float
        ``history["cost"][0]`` and ``history["cost"][-1]``.
    iterations : int
        The number of iterations run (``len(history["cost"]) - 1``).
    converged : bool
        Whether the solver stopped on a tolerance (rather than on
        ``max_iterations``, or on a damping or trust radius beyond its
        bound): the core solver's own verdict.
    method : str
        ``"lm"``, ``"gn"`` or ``"dogleg"``.
    vectors : tuple of ndarray
        The optimized vector variables: one float64 array ``(k, m)`` per
        :meth:`PoseGraph.add_vectors` call, in call order (empty without
        vector variables). :meth:`vector` gives one by its index.
    """

    x: LieGroup
    history: dict[str, NDArray[Any]] = field(repr=False)
    initial_cost: float
    final_cost: float
    iterations: int
    converged: bool
    method: str
    vectors: tuple[NDArray[np.float64], ...] = field(default=(), repr=False)

    def vector(self, index: int) -> NDArray[np.float64]:
        """The optimized value ``(m,)`` of vector variable ``index`` (an index
        returned by :meth:`PoseGraph.add_vectors`)."""
        k = int(index)
        sizes = [len(v) for v in self.vectors]
        total = sum(sizes)
        if not 0 <= k < total:
            raise IndexError(f"vector index {index} is out of range for {total} vectors")
        for v in self.vectors:
            if k < len(v):
                return v[k].copy()
            k -= len(v)
        raise AssertionError("unreachable")  # pragma: no cover


def _group_of(group: Any) -> type[LieGroup]:
    if isinstance(group, type) and group in _GROUPS:
        return group
    name = group.__name__ if isinstance(group, type) else type(group).__name__
    raise TypeError(f"group must be one of SO2, SE2, SO3, SE3, got {name}")


def _indices(name: str, value: ArrayLike, n: int) -> _I64:
    """``value`` as int64 indices ``(m,)`` into ``n`` variables, or an error naming ``name``."""
    a = np.asarray(value)
    if a.dtype == np.bool_ or not (a.dtype.kind in "iu" or (a.size == 0 and a.dtype.kind == "f")):
        raise TypeError(f"{name} must hold integer indices, got dtype {a.dtype}")
    a = np.atleast_1d(a).astype(np.int64)
    if a.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {a.shape}")
    bad = (a < 0) | (a >= n)
    if bad.any():
        k = int(np.argmax(bad))
        raise ValueError(f"{name}[{k}] = {int(a[k])} is out of range for {n} variables")
    return a


def _raw_of(group: type[LieGroup], params: _F64) -> _F64:
    """The g2o numbers of elements: SE2 ``[x, y, θ]``, SE3 ``[x, y, z, qx, qy, qz, qw]``;
    other groups: their parameters."""
    if group is SE2:
        return np.stack(
            [params[:, 2], params[:, 3], np.arctan2(params[:, 1], params[:, 0])], axis=1
        )
    if group is SE3:
        return np.concatenate([params[:, 4:7], params[:, 0:4]], axis=1)
    return params.copy()


def _information(name: str, info: ArrayLike, m: int, D: int) -> _F64:
    """``info`` as ``(m, D, D)`` float64 (``(D, D)`` broadcast), checked by
    :func:`check_information` and symmetrized."""
    a = np.asarray(info)
    if a.dtype.kind not in "fiu" or a.dtype == np.bool_:
        raise TypeError(f"{name} must be a real array, got dtype {a.dtype}")
    a = a.astype(np.float64)
    if a.shape == (D, D):
        a = np.broadcast_to(a, (m, D, D))
    if a.shape != (m, D, D):
        raise ValueError(f"{name} must have shape ({m}, {D}, {D}) or ({D}, {D}), got {a.shape}")
    a = np.ascontiguousarray(a)
    bad = check_information(a)
    if bad is not None:
        raise ValueError(f"{name}[{bad[0]}] {bad[1]}")
    return 0.5 * (a + np.swapaxes(a, 1, 2))


def _check_robust(robust: str | None, robust_delta: float) -> str:
    """The kernel's name for the core (``"none"`` for None), checked."""
    kernel = "none" if robust is None else robust
    if kernel not in _ROBUST:
        raise ValueError(f"unknown robust kernel {robust!r}; choose from [None, 'huber', 'cauchy']")
    if not (math.isfinite(robust_delta) and robust_delta > 0):
        raise ValueError(f"robust_delta must be finite and > 0, got {robust_delta!r}")
    return kernel


def _robust_rho(kernel: str, delta: float, s2: _F64) -> _F64:
    """``ρ(s²)`` of the core's kernels (liekit-solve ``Robust::eval``)."""
    if kernel == "huber":
        s = np.sqrt(s2)
        return np.where(s <= delta, s2, 2.0 * delta * s - delta * delta)
    if kernel == "cauchy":
        return delta * delta * np.log1p(s2 / (delta * delta))
    return s2


class _CustomSet:
    """One :meth:`PoseGraph.add_factor` call: the function, its slots, Ω, kernel."""

    def __init__(
        self,
        fn: Callable[..., Any],
        poses: list[_I64],
        vectors: list[_I64],
        vdims: list[int],
        dim: int,
        info: _F64 | None,
        kernel: str,
        delta: float,
    ) -> None:
        self.fn = fn
        self.poses = poses
        self.vectors = vectors
        self.vdims = vdims
        self.dim = dim
        self.info = info
        self.kernel = kernel
        self.delta = delta
        self.n = len((poses + vectors)[0])

    def call(
        self, group: type[LieGroup], X: _F64, V: _F64, voff: _I64, jacobians: bool
    ) -> tuple[_F64, _F64 | None]:
        """``fn`` on the poses ``X`` ``(n_poses, P)`` and the concatenated vectors
        ``V``: residuals ``(n, dim)`` and, with ``jacobians``, the Jacobians side by
        side ``(n, dim, Σ dof)``; shapes checked."""
        dofs = [int(group.dof)] * len(self.poses) + self.vdims
        if self.n == 0:  # an empty set (nothing observed yet): fn is not called
            return np.zeros((0, self.dim)), (
                np.zeros((0, self.dim, sum(dofs))) if jacobians else None
            )
        args: list[Any] = [group.from_params(X[i]) for i in self.poses]
        for i, m in zip(self.vectors, self.vdims, strict=True):
            args.append(V[voff[i][:, None] + np.arange(m)])
        out = self.fn(*args)
        if not (isinstance(out, tuple) and len(out) == 2):
            raise TypeError(
                "a custom factor function must return (residuals, jacobians), "
                f"got {type(out).__name__}"
            )
        e = np.ascontiguousarray(out[0], dtype=np.float64)
        if e.shape != (self.n, self.dim):
            raise ValueError(
                f"custom factor residuals must have shape ({self.n}, {self.dim}), got {e.shape}"
            )
        if not jacobians:
            return e, None
        if out[1] is None:
            raise TypeError(
                "the solver needs the Jacobians: a custom factor function must return "
                "(residuals, [one Jacobian a slot]), got (residuals, None)"
            )
        js = list(out[1])
        if len(js) != len(dofs):
            raise ValueError(
                f"a custom factor function must return {len(dofs)} Jacobians (one a slot), "
                f"got {len(js)}"
            )
        for s, (j, d) in enumerate(zip(js, dofs, strict=True)):
            if np.shape(j) != (self.n, self.dim, d):
                raise ValueError(
                    f"custom factor Jacobian {s} must have shape ({self.n}, {self.dim}, {d}), "
                    f"got {np.shape(j)}"
                )
        return e, np.ascontiguousarray(np.concatenate(js, axis=2), dtype=np.float64)


class PoseGraph:
    """A pose graph (factor graph) over elements of one group.

    Parameters
    ----------
    group : {SO2, SE2, SO3, SE3}
        The group of every variable.

    Notes
    -----
    Variables are added in batches (:meth:`add_variables`); factors are added in
    batches of arrays (:meth:`add_between`, :meth:`add_prior`); :meth:`fix`
    holds variables at their initial value (the gauge). The cost is
    ``F(X) = Σ eᵀΩe`` over all factors, with ``e = Log(Z⁻¹ ∘ X_i⁻¹ ∘ X_j)`` for
    a between factor and ``e = Log(Z⁻¹ ∘ X_i)`` for a prior (Grisetti et al.
    2010; Dellaert & Kaess 2017). Every information matrix ``Ω`` ``(D, D)``
    (``D = group.dof``, ``[ρ, φ]`` order) must be finite, symmetric and positive
    semi-definite within a relative ``1e-9`` (see :func:`check_information`);
    it is stored symmetrized, ``(Ω + Ωᵀ)/2``.

    Examples
    --------
    >>> import numpy as np
    >>> from liekit import SE2
    >>> from liekit.solve import PoseGraph
    >>> g = PoseGraph(SE2)
    >>> idx = g.add_variables(SE2.from_xy_theta([0, 1], [0, 0], [0, 0]))
    >>> g.add_between([0], [1], SE2.from_xy_theta([1], [0], [0]), np.eye(3))
    >>> float(g.cost())
    0.0
    """

    def __init__(self, group: type[LieGroup]) -> None:
        self._group = _group_of(group)
        g = self._group
        self._P = int(g.param_dim)
        self._D = int(g.dof)
        self._x0 = np.zeros((0, self._P))
        self._ids = np.zeros(0, dtype=np.int64)
        self._raw_x0 = np.zeros((0, self._raw_width()))
        self._fixed = np.zeros(0, dtype=bool)
        self._edges = np.zeros((0, 2), dtype=np.int64)
        self._z = np.zeros((0, self._P))
        self._raw_z = np.zeros((0, self._raw_width()))
        self._info = np.zeros((0, self._D, self._D))
        self._prior_i = np.zeros(0, dtype=np.int64)
        self._prior_z = np.zeros((0, self._P))
        self._prior_info = np.zeros((0, self._D, self._D))
        # vector variables: one (k, m) block per add_vectors call
        self._vec_blocks: list[_F64] = []
        self._vec_dims = np.zeros(0, dtype=np.int64)
        self._vec_fixed = np.zeros(0, dtype=bool)
        self._factors: list[_CustomSet] = []

    def _raw_width(self) -> int:
        return {SE2: 3, SE3: 7}.get(self._group, self._P)

    # ------------------------------------------------------------------ state

    @property
    def group(self) -> type[LieGroup]:
        """The group of the variables (``SO2``, ``SE2``, ``SO3`` or ``SE3``)."""
        return self._group

    @property
    def num_variables(self) -> int:
        """The number of variables ``n``."""
        return len(self._x0)

    @property
    def num_edges(self) -> int:
        """The number of between factors ``m``."""
        return len(self._edges)

    @property
    def num_priors(self) -> int:
        """The number of priors ``k``."""
        return len(self._prior_i)

    @property
    def x0(self) -> LieGroup:
        """The initial values, a batch ``(n,)``."""
        return self._group.from_params(self._x0)

    @property
    def ids(self) -> _I64:
        """The vertex id of each variable ``(n,)`` int64 (the g2o ids; by default the indices)."""
        return self._ids.copy()

    @property
    def edges(self) -> _I64:
        """The variable indices ``(m, 2)`` int64 of the between factors: ``[i, j]`` per row."""
        return self._edges.copy()

    @property
    def measurements(self) -> LieGroup:
        """The measurements ``Z`` of the between factors, a batch ``(m,)``."""
        return self._group.from_params(self._z)

    @property
    def information(self) -> _F64:
        """The information matrices ``(m, D, D)`` of the between factors."""
        return self._info.copy()

    @property
    def priors(self) -> tuple[_I64, LieGroup, _F64]:
        """The priors as ``(indices (k,), Z (k,), Ω (k, D, D))``."""
        return (
            self._prior_i.copy(),
            self._group.from_params(self._prior_z),
            self._prior_info.copy(),
        )

    @property
    def fixed(self) -> NDArray[np.bool_]:
        """Which variables are fixed ``(n,)`` bool."""
        return self._fixed.copy()

    @property
    def num_vectors(self) -> int:
        """The number of vector variables."""
        return len(self._vec_dims)

    @property
    def num_factor_sets(self) -> int:
        """The number of custom factor sets (:meth:`add_factor` calls)."""
        return len(self._factors)

    @property
    def vectors0(self) -> tuple[_F64, ...]:
        """The initial values of the vector variables: one ``(k, m)`` array per
        :meth:`add_vectors` call."""
        return tuple(b.copy() for b in self._vec_blocks)

    def __repr__(self) -> str:
        extra = ""
        if self.num_vectors:
            extra += f", vectors={self.num_vectors}"
        if self._factors:
            extra += f", factor_sets={len(self._factors)}"
        return (
            f"PoseGraph({self._group.__name__}, variables={self.num_variables}, "
            f"edges={self.num_edges}, priors={self.num_priors}, fixed={int(self._fixed.sum())}"
            f"{extra})"
        )

    # ---------------------------------------------------------------- builders

    def _elements(self, name: str, value: Any) -> _F64:
        """The parameters ``(k, P)`` float64 of a batch of elements of the group."""
        g = self._group
        if isinstance(value, LieGroup):
            if not isinstance(value, g):
                raise TypeError(f"{name} must be {g.__name__} elements, got {type(value).__name__}")
            p = np.asarray(value.params, dtype=np.float64)
        else:
            raise TypeError(
                f"{name} must be a batch of {g.__name__} elements, got {type(value).__name__}"
                f" (use {g.__name__}.from_params for parameter arrays)"
            )
        return np.ascontiguousarray(p.reshape(-1, self._P))

    def add_variables(self, x0: LieGroup) -> _I64:
        """Adds variables with initial values ``x0`` (a batch ``(k,)`` or one element).

        Returns
        -------
        ndarray, shape (k,), int64
            The indices of the new variables (``n, n+1, …, n+k−1``).
        """
        p = self._elements("x0", x0)
        return self._add_variables(p, None, None)

    def _add_variables(self, p: _F64, ids: _I64 | None, raw: _F64 | None) -> _I64:
        n, k = self.num_variables, len(p)
        idx = np.arange(n, n + k, dtype=np.int64)
        self._x0 = np.concatenate([self._x0, p])
        self._ids = np.concatenate([self._ids, idx if ids is None else ids])
        self._raw_x0 = np.concatenate(
            [self._raw_x0, _raw_of(self._group, p) if raw is None else raw]
        )
        self._fixed = np.concatenate([self._fixed, np.zeros(k, dtype=bool)])
        return idx

    def add_between(self, i: ArrayLike, j: ArrayLike, z: LieGroup, info: ArrayLike) -> None:
        """Adds between factors ``e = Log(Z⁻¹ ∘ X_i⁻¹ ∘ X_j)``, one per entry.

        Parameters
        ----------
        i, j : array_like of int, shape (m,)
            Indices of the two variables of each factor (distinct, in range).
        z : group batch, shape (m,) (or one element, broadcast)
            The measured relative motions ``Z ≈ X_i⁻¹ ∘ X_j``.
        info : array_like, shape (m, D, D) or (D, D)
            The information matrices ``Ω`` in ``[ρ, φ]`` order.
        """
        self._add_between(i, j, z, info, None)

    def _add_between(
        self, i: ArrayLike, j: ArrayLike, z: LieGroup, info: ArrayLike, raw: _F64 | None
    ) -> None:
        n = self.num_variables
        ii = _indices("i", i, n)
        jj = _indices("j", j, n)
        if len(ii) != len(jj):
            raise ValueError(f"i and j must have the same length, got {len(ii)} and {len(jj)}")
        m = len(ii)
        p = self._elements("z", z)
        if len(p) == 1 and m != 1:
            p = np.repeat(p, m, axis=0)
        if len(p) != m:
            raise ValueError(f"z must hold {m} elements (one per factor), got {len(p)}")
        same = ii == jj
        if same.any():
            k = int(np.argmax(same))
            raise ValueError(f"factor {k} connects variable {int(ii[k])} to itself")
        om = _information("info", info, m, self._D)
        self._edges = np.concatenate([self._edges, np.stack([ii, jj], axis=1)])
        self._z = np.concatenate([self._z, p])
        self._raw_z = np.concatenate([self._raw_z, _raw_of(self._group, p) if raw is None else raw])
        self._info = np.concatenate([self._info, om])

    def add_prior(self, i: ArrayLike, z: LieGroup, info: ArrayLike) -> None:
        """Adds priors ``e = Log(Z⁻¹ ∘ X_i)``: ``i`` ``(k,)``, ``z`` a batch ``(k,)``
        (or one element), ``info`` ``(k, D, D)`` or ``(D, D)``."""
        ii = _indices("i", i, self.num_variables)
        k = len(ii)
        p = self._elements("z", z)
        if len(p) == 1 and k != 1:
            p = np.repeat(p, k, axis=0)
        if len(p) != k:
            raise ValueError(f"z must hold {k} elements (one per prior), got {len(p)}")
        om = _information("info", info, k, self._D)
        self._prior_i = np.concatenate([self._prior_i, ii])
        self._prior_z = np.concatenate([self._prior_z, p])
        self._prior_info = np.concatenate([self._prior_info, om])

    def fix(self, indices: ArrayLike) -> None:
        """Holds the variables ``indices`` (int, ``(k,)``) at their initial values."""
        self._fixed[_indices("indices", indices, self.num_variables)] = True

    def add_vectors(self, values: ArrayLike) -> _I64:
        """Adds plain vector variables ``v ∈ ℝᵐ`` (updated by ``v + δ``), with
        initial values ``values`` ``(k, m)`` (or ``(m,)`` for one).

        Vector variables have their own indices ``0, 1, …`` (separate from the
        poses'); custom factors (:meth:`add_factor`) use them, e.g. landmark
        positions, sensor biases or calibration parameters.

        Returns
        -------
        ndarray, shape (k,), int64
            The indices of the new vectors.
        """
        a = np.asarray(values)
        if a.dtype.kind not in "fiu" or a.dtype == np.bool_:
            raise TypeError(f"values must be a real array, got dtype {a.dtype}")
        a = a.astype(np.float64)
        if a.ndim == 1:
            a = a[None, :]
        if a.ndim != 2 or a.shape[1] == 0:
            raise ValueError(f"values must have shape (k, m) with m >= 1, got {np.shape(values)}")
        finite = np.isfinite(a).all(axis=1)
        if not finite.all():
            raise ValueError(f"values[{int(np.argmin(finite))}] is not finite")
        n, k = self.num_vectors, len(a)
        self._vec_blocks.append(np.ascontiguousarray(a))
        self._vec_dims = np.concatenate([self._vec_dims, np.full(k, a.shape[1], dtype=np.int64)])
        self._vec_fixed = np.concatenate([self._vec_fixed, np.zeros(k, dtype=bool)])
        return np.arange(n, n + k, dtype=np.int64)

    def fix_vectors(self, indices: ArrayLike) -> None:
        """Holds the vector variables ``indices`` at their initial values."""
        self._vec_fixed[_indices("indices", indices, self.num_vectors)] = True

    def add_factor(
        self,
        fn: Callable[..., Any],
        poses: Sequence[ArrayLike] = (),
        vectors: Sequence[ArrayLike] = (),
        *,
        dim: int,
        info: ArrayLike | None = None,
        robust: str | None = None,
        robust_delta: float = 1.0,
    ) -> None:
        """Adds a set of ``n`` user-defined factors of one kind, evaluated all at once.

        Each factor ``k`` has residual ``e_k ∈ ℝ^dim`` over some poses and vector
        variables and adds ``ρ(e_kᵀ Ω_k e_k)`` to the cost. ``fn`` computes
        every factor of the set in one vectorized call::

            e, jacobians = fn(X_1, …, X_a, v_1, …, v_b)

        with ``X_s`` a batch ``(n,)`` of the graph's group (the poses in slot
        ``s``: ``X[poses[s]]``) and ``v_t`` a float64 array ``(n, m_t)`` (the
        vectors in slot ``t``); it returns ``e`` ``(n, dim)`` and one Jacobian a
        slot, in slot order: ``(n, dim, D)`` for a pose, ``∂e/∂δ`` with the right
        perturbation ``X ∘ Exp(δ)`` (tangent ``[ρ, φ]``, the convention of
        liekit's Jacobians, e.g. ``between_jac``, ``act_jac``), and
        ``(n, dim, m_t)`` for a vector, ``∂e/∂v``. The solver calls ``fn`` once
        per linearization and once per cost evaluation (its Jacobians are then
        unused); check them with :func:`check_factor`.

        Parameters
        ----------
        fn : callable
            The vectorized residual-and-Jacobian function.
        poses : sequence of array_like of int, each shape (n,)
            Pose indices, one array per pose slot.
        vectors : sequence of array_like of int, each shape (n,)
            Vector-variable indices, one array per vector slot; every vector of
            a slot must have the same dimension.
        dim : int ≥ 1
            The residual dimension.
        info : array_like, shape (n, dim, dim) or (dim, dim), optional
            Information matrices (finite, symmetric, positive semi-definite);
            default the identity.
        robust : {None, "huber", "cauchy"}
            A robust kernel on each factor's ``eᵀΩe``, threshold ``robust_delta``.

        Examples
        --------
        A 2-D landmark ``l`` seen from pose ``X = (R, t)`` at ``z``:
        ``e = Rᵀ(l − t) − z``, i.e. ``X⁻¹`` acting on ``l``; its Jacobians are
        liekit's ``act_jac`` of the inverse::

            def observe(X, l):
                Xi = X.inverse()
                p, (J_x, J_l) = Xi.act(l), Xi.act_jac(l)   # (see docs/solve.md)
                ...

        docs/solve.md has the complete, tested example.
        """
        if not callable(fn):
            raise TypeError(f"fn must be callable, got {type(fn).__name__}")
        if isinstance(dim, bool) or not isinstance(dim, (int, np.integer)) or dim < 1:
            raise ValueError(f"dim must be an int >= 1, got {dim!r}")
        dim = int(dim)
        if isinstance(poses, (np.ndarray, int)) or isinstance(vectors, (np.ndarray, int)):
            raise TypeError("poses and vectors must be sequences of index arrays (one per slot)")
        slots_p = [_indices(f"poses[{s}]", a, self.num_variables) for s, a in enumerate(poses)]
        slots_v = [_indices(f"vectors[{s}]", a, self.num_vectors) for s, a in enumerate(vectors)]
        slots = slots_p + slots_v
        if not slots:
            raise ValueError("a factor needs at least one variable (poses or vectors)")
        n = len(slots[0])
        for s, a in enumerate(slots):
            if len(a) != n:
                raise ValueError(
                    f"every slot needs one index per factor: slot 0 has {n}, slot {s} has {len(a)}"
                )
        vdims = []
        for s, a in enumerate(slots_v):
            d = self._vec_dims[a]
            if len(d) and (d != d[0]).any():
                k = int(np.argmax(d != d[0]))
                raise ValueError(
                    f"vectors[{s}]: factor {k} has a vector of dimension {int(d[k])}, "
                    f"factor 0 one of {int(d[0])} (one dimension per slot)"
                )
            vdims.append(int(d[0]) if len(d) else 0)
        if info is None:
            om = None
        else:
            om = _information(f"info (dim {dim})", info, n, dim)
        kernel = _check_robust(robust, robust_delta)
        self._factors.append(
            _CustomSet(fn, slots_p, slots_v, vdims, dim, om, kernel, float(robust_delta))
        )

    # ------------------------------------------------------------------- cost

    def _params_of(self, x: LieGroup | None) -> _F64:
        if x is None:
            return self._x0
        p = self._elements("x", x)
        if len(p) != self.num_variables:
            raise ValueError(
                f"x must hold {self.num_variables} elements (one per variable), got {len(p)}"
            )
        return p

    def residuals(self, x: LieGroup | None = None) -> _F64:
        """The residuals ``e_k = Log(Z_k⁻¹ ∘ X_i⁻¹ ∘ X_j)`` ``(m, D)`` of the between
        factors at ``x`` (a batch ``(n,)``; default: the initial values)."""
        g = self._group
        X = g.from_params(self._params_of(x))
        if self.num_edges == 0:
            return np.zeros((0, self._D))
        rel = X[self._edges[:, 0]].between(X[self._edges[:, 1]])
        return np.asarray(g.from_params(self._z).between(rel).log(), dtype=np.float64)

    def prior_residuals(self, x: LieGroup | None = None) -> _F64:
        """The residuals ``e_k = Log(Z_k⁻¹ ∘ X_i)`` ``(k, D)`` of the priors at ``x``."""
        g = self._group
        if self.num_priors == 0:
            return np.zeros((0, self._D))
        X = g.from_params(self._params_of(x))
        return np.asarray(g.from_params(self._prior_z).between(X[self._prior_i]).log())

    def _vec_offsets(self) -> _I64:
        """Offset of each vector variable in the concatenated values."""
        return np.concatenate([[0], np.cumsum(self._vec_dims)[:-1]]).astype(np.int64)

    def _vec_flat(self, vectors: Sequence[ArrayLike] | None) -> _F64:
        """The vector variables concatenated ``(Σ m,)``, from blocks shaped like
        :attr:`vectors0` (default: the initial values)."""
        if vectors is None:
            blocks: Sequence[ArrayLike] = self._vec_blocks
        else:
            blocks = list(vectors)
            if len(blocks) != len(self._vec_blocks) or any(
                np.shape(b) != w.shape for b, w in zip(blocks, self._vec_blocks, strict=False)
            ):
                want = [w.shape for w in self._vec_blocks]
                got = [np.shape(b) for b in blocks]
                raise ValueError(f"vectors must be blocks of shapes {want}, got {got}")
        if not len(blocks):
            return np.zeros(0)
        return np.ascontiguousarray(
            np.concatenate([np.asarray(b, dtype=np.float64).ravel() for b in blocks])
        )

    def factor_residuals(
        self, x: LieGroup | None = None, vectors: Sequence[ArrayLike] | None = None
    ) -> list[_F64]:
        """The residuals ``(n, dim)`` of each custom factor set at ``x`` and
        ``vectors`` (default: the initial values), in :meth:`add_factor` order."""
        X = self._params_of(x)
        V = self._vec_flat(vectors)
        voff = self._vec_offsets()
        return [f.call(self._group, X, V, voff, False)[0] for f in self._factors]

    def cost(self, x: LieGroup | None = None, vectors: Sequence[ArrayLike] | None = None) -> float:
        """The cost ``F(X) = Σ eᵀΩe`` over all factors (between factors, priors,
        and custom factors with their robust kernels ``Σ ρ(eᵀΩe)``) at ``x`` and
        ``vectors`` (default: the initial values); twice GTSAM's ``graph.error``."""
        e = self.residuals(x)
        total = float(np.einsum("mi,mij,mj->", e, self._info, e))
        if self.num_priors:
            ep = self.prior_residuals(x)
            total += float(np.einsum("mi,mij,mj->", ep, self._prior_info, ep))
        for f, r in zip(self._factors, self.factor_residuals(x, vectors), strict=True):
            s2 = (
                np.einsum("mi,mi->m", r, r)
                if f.info is None
                else np.einsum("mi,mij,mj->m", r, f.info, r)
            )
            total += float(_robust_rho(f.kernel, f.delta, s2).sum())
        return total

    # ------------------------------------------------------------------ solve

    def solve(
        self,
        method: str = "dogleg",
        max_iterations: int = 100,
        rel_tol: float = 1e-10,
        abs_tol: float = 1e-12,
        robust: str | None = None,
        robust_delta: float = 1.0,
        verbose: bool = False,
        callback: Callable[[int, float, float, float, float], Any] | None = None,
    ) -> SolveResult:
        """Minimizes the cost from the initial values with the sparse solver of the core.

        Parameters
        ----------
        method : {"lm", "gn", "dogleg"}
            Levenberg–Marquardt, Gauss–Newton or Powell's dogleg (trust region)
            (Madsen, Nielsen, Tingleff 2004, "Methods for non-linear least
            squares problems", Secs. 3.2, 3.3). Every step is taken on the
            group, ``X ← X ⊕ δ = X ∘ Exp(δ)``.
        max_iterations : int ≥ 0
        rel_tol, abs_tol : float ≥ 0
            Stop when the relative decrease of the cost is ≤ ``rel_tol`` or the
            cost is ≤ ``abs_tol``.
        robust : {None, "huber", "cauchy"}
            A robust kernel ρ on each factor's squared Mahalanobis error
            ``s = eᵀΩe``, with threshold ``robust_delta`` (> 0).
            It applies to the between factors (priors stay quadratic; custom
            factors have their own, :meth:`add_factor`).
        verbose : bool
            Print one line per iteration to ``sys.stderr`` as it ends
            (iteration, cost, step norm, damping, time).
        callback : callable, optional
            ``callback(iteration, cost, step_norm, damping, time)``, called as
            each iteration ends (and once for the initial state, iteration 0).
            An exception it raises stops the solve and propagates; so does
            Ctrl-C.

        Returns
        -------
        SolveResult
        """
        if method not in _METHODS:
            raise ValueError(f"unknown method {method!r}; choose from {list(_METHODS)}")
        if isinstance(max_iterations, bool) or not isinstance(max_iterations, (int, np.integer)):
            raise TypeError(f"max_iterations must be an int, got {type(max_iterations).__name__}")
        if max_iterations < 0:
            raise ValueError(f"max_iterations must be >= 0, got {max_iterations}")
        for name, v in (("rel_tol", rel_tol), ("abs_tol", abs_tol)):
            if not isinstance(v, (int, float, np.floating, np.integer)) or isinstance(v, bool):
                raise TypeError(f"{name} must be a real number, got {type(v).__name__}")
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be finite and >= 0, got {v!r}")
        kernel = _check_robust(robust, robust_delta)
        if callback is not None and not callable(callback):
            raise TypeError(f"callback must be callable, got {type(callback).__name__}")
        if self.num_variables == 0 and self.num_vectors == 0:
            raise ValueError("the graph has no variables")
        pgo_solve = getattr(_core, "pgo_solve", None)
        if pgo_solve is None:
            raise RuntimeError("this build of liekit._core has no pgo_solve (the sparse solver)")
        progress = _progress(verbose, callback)
        np_ = self.num_variables
        voff = self._vec_offsets()
        group = self._group
        custom = []
        for f in self._factors:
            cols = f.poses + [np_ + v for v in f.vectors]
            variables = np.ascontiguousarray(np.stack(cols, axis=1), dtype=np.int64)

            def evaluate(X: _F64, V: _F64, jac: bool, f: _CustomSet = f) -> Any:
                return f.call(group, X, V, voff, jac)

            custom.append((variables, f.dim, f.info, f.kernel, f.delta, evaluate))
        x, history, vflat = pgo_solve(
            int(self._group._gid),
            self._x0,
            self._fixed,
            self._edges,
            self._z,
            self._info,
            self._prior_i,
            self._prior_z,
            self._prior_info,
            method,
            int(max_iterations),
            float(rel_tol),
            float(abs_tol),
            kernel,
            float(robust_delta),
            False,
            vector_dims=self._vec_dims,
            vector_x0=self._vec_flat(None),
            vector_fixed=self._vec_fixed,
            custom=custom,
            progress=progress,
        )
        hist = {k: np.asarray(v) for k, v in history.items()}
        missing = [k for k in _HISTORY_KEYS if k not in hist]
        if missing:
            raise RuntimeError(f"pgo_solve returned a history without {missing}")
        converged = bool(hist.pop("converged"))
        costs = hist["cost"]
        iterations = len(costs) - 1
        return SolveResult(
            x=self._group.from_params(np.asarray(x, dtype=np.float64)),
            history=hist,
            initial_cost=float(costs[0]),
            final_cost=float(costs[-1]),
            iterations=iterations,
            converged=converged,
            method=method,
            vectors=self._vec_blocks_of(np.asarray(vflat, dtype=np.float64)),
        )

    def _vec_blocks_of(self, flat: _F64) -> tuple[_F64, ...]:
        """Concatenated vector values split into :attr:`vectors0`'s blocks."""
        out = []
        k = 0
        for b in self._vec_blocks:
            out.append(flat[k : k + b.size].reshape(b.shape).copy())
            k += b.size
        return tuple(out)


def _progress(
    verbose: bool, callback: Callable[..., Any] | None
) -> Callable[[int, float, float, float, float], None] | None:
    """The core's per-iteration callback: prints a line (``verbose``) and calls ``callback``."""
    if not verbose and callback is None:
        return None

    def progress(it: int, cost: float, step: float, damping: float, t: float) -> None:
        if verbose:
            if it == 0:
                print(
                    f"{'iter':>5} {'cost':>22} {'step':>12} {'damping':>10} {'time':>9}",
                    file=sys.stderr,
                )
            step_s = "-" if it == 0 else f"{step:12.4e}"
            print(
                f"{it:>5} {cost:>22.15e} {step_s:>12} {damping:>10.2e} {t:>9.4f}",
                file=sys.stderr,
                flush=True,
            )
        if callback is not None:
            callback(it, cost, step, damping, t)

    return progress
