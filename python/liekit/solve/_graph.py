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
    """

    x: LieGroup
    history: dict[str, NDArray[Any]] = field(repr=False)
    initial_cost: float
    final_cost: float
    iterations: int
    converged: bool
    method: str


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

    def __repr__(self) -> str:
        return (
            f"PoseGraph({self._group.__name__}, variables={self.num_variables}, "
            f"edges={self.num_edges}, priors={self.num_priors}, fixed={int(self._fixed.sum())})"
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

    def _information(self, name: str, info: ArrayLike, m: int) -> _F64:
        D = self._D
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
        om = self._information("info", info, m)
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
        om = self._information("info", info, k)
        self._prior_i = np.concatenate([self._prior_i, ii])
        self._prior_z = np.concatenate([self._prior_z, p])
        self._prior_info = np.concatenate([self._prior_info, om])

    def fix(self, indices: ArrayLike) -> None:
        """Holds the variables ``indices`` (int, ``(k,)``) at their initial values."""
        self._fixed[_indices("indices", indices, self.num_variables)] = True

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

    def cost(self, x: LieGroup | None = None) -> float:
        """The cost ``F(X) = Σ eᵀΩe`` over all factors (between factors and priors)
        at ``x`` (default: the initial values); twice GTSAM's ``graph.error``."""
        e = self.residuals(x)
        total = float(np.einsum("mi,mij,mj->", e, self._info, e))
        if self.num_priors:
            ep = self.prior_residuals(x)
            total += float(np.einsum("mi,mij,mj->", ep, self._prior_info, ep))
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
        verbose : bool
            Let the solver print one line per iteration.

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
        kernel = "none" if robust is None else robust
        if kernel not in _ROBUST:
            raise ValueError(
                f"unknown robust kernel {robust!r}; choose from [None, 'huber', 'cauchy']"
            )
        if not (math.isfinite(robust_delta) and robust_delta > 0):
            raise ValueError(f"robust_delta must be finite and > 0, got {robust_delta!r}")
        if self.num_variables == 0:
            raise ValueError("the graph has no variables")
        pgo_solve = getattr(_core, "pgo_solve", None)
        if pgo_solve is None:
            raise RuntimeError("this build of liekit._core has no pgo_solve (the sparse solver)")
        x, history = pgo_solve(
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
            bool(verbose),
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
        )
