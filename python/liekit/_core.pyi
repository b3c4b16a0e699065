"""Type stubs of the compiled core (crates/liekit-py). Internal: use liekit.SO3 & co.

The operation table (``crates/liekit-py/src/ops.rs``): every ``<op>(gid, ...)``
takes the group id (``GROUPS[name]["gid"]``) and C-contiguous, aligned float32
or float64 arrays of one dtype (a ``TypeError`` for anything else, which the
Python layer answers by converting and retrying) and returns arrays of that
dtype; parameter arrays are returned read-only. ``tests/test_package.py``
checks the table section below against ``OPERATIONS``.
"""

from collections.abc import Callable
from typing import Any, Literal, TypeVar, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray
from typing_extensions import Self, disjoint_base

# Float arrays (float32 or float64) returned by every operation, and what the
# operations accept: anything NumPy reads as an array of real numbers (the
# compiled methods hand such input to ``liekit._base._coerced``).
_F = NDArray[np.floating[Any]]
_Side = Literal["right", "left"]
_E = TypeVar("_E", bound=Element)

__all__ = [
    "so3_magnitude",
    "so3_canonical",
    "so3_as_mrp",
    "so3_from_mrp",
    "so3_as_axis_angle",
    "so3_elemental",
    "so3_from_axis_angle",
    "so3_from_euler",
    "Element",
    "wrap",
    "from_params_one",
    "so3_as_euler",
    "exp",
    "log",
    "inverse",
    "compose",
    "between",
    "minus",
    "plus",
    "act",
    "as_matrix",
    "from_matrix",
    "from_params",
    "hat",
    "vee",
    "adjoint",
    "ad",
    "right_jacobian",
    "right_jacobian_inv",
    "left_jacobian",
    "left_jacobian_inv",
    "exp_jac",
    "log_jac",
    "inverse_jac",
    "compose_jac",
    "between_jac",
    "minus_jac",
    "plus_jac",
    "act_jac",
    # geodesic interpolation
    "interpolate",
    "GROUPS",
    "OPERATIONS",
    "jacobian_coefficients",
    "simd_atan2",
    "simd_sincos",
    "set_num_threads",
    "get_num_threads",
    "PAR_MIN",
    "ORTHO_TOL",
    "DETACH_MIN",
]

ORTHO_TOL: float
DETACH_MIN: int
PAR_MIN: int
GROUPS: dict[str, dict[str, int]]
OPERATIONS: list[tuple[str, str]]

@disjoint_base
class Element:
    """Compiled base of the group classes: holds the parameters (``_q``) and
    runs every operation (one element inline, batches through the kernels).

    Every method returns the caller's class (``Self``): ``SO3.exp(v)`` is an
    ``SO3``, ``a @ b`` of two ``SE3`` an ``SE3``. ``jacobians=True`` returns
    the value followed by its Jacobians (one per input element or vector)."""

    _q: _F
    def __new__(cls, *_args: Any, **_kwargs: Any) -> Self: ...
    @overload
    @classmethod
    def exp(cls, tangent: ArrayLike, jacobians: Literal[False] = False) -> Self: ...
    @overload
    @classmethod
    def exp(cls, tangent: ArrayLike, jacobians: Literal[True]) -> tuple[Self, _F]: ...
    @overload
    @classmethod
    def exp(cls, tangent: ArrayLike, jacobians: bool) -> Self | tuple[Self, _F]: ...
    @overload
    def log(self, jacobians: Literal[False] = False, out: _F | None = None) -> _F: ...
    @overload
    def log(self, jacobians: Literal[True], out: None = None) -> tuple[_F, _F]: ...
    @overload
    def log(self, jacobians: bool, out: None = None) -> _F | tuple[_F, _F]: ...
    def as_matrix(self, out: _F | None = None) -> _F: ...
    def adjoint(self) -> _F: ...
    @overload
    def inverse(self, jacobians: Literal[False] = False) -> Self: ...
    @overload
    def inverse(self, jacobians: Literal[True]) -> tuple[Self, _F]: ...
    @overload
    def inverse(self, jacobians: bool) -> Self | tuple[Self, _F]: ...
    @overload
    def compose(self, other: Self, jacobians: Literal[False] = False) -> Self: ...
    @overload
    def compose(self, other: Self, jacobians: Literal[True]) -> tuple[Self, _F, _F]: ...
    @overload
    def compose(self, other: Self, jacobians: bool) -> Self | tuple[Self, _F, _F]: ...
    @overload
    def between(self, other: Self, jacobians: Literal[False] = False) -> Self: ...
    @overload
    def between(self, other: Self, jacobians: Literal[True]) -> tuple[Self, _F, _F]: ...
    @overload
    def between(self, other: Self, jacobians: bool) -> Self | tuple[Self, _F, _F]: ...
    @overload
    def minus(
        self, other: Self, side: _Side = "right", jacobians: Literal[False] = False
    ) -> _F: ...
    @overload
    def minus(self, other: Self, side: _Side, jacobians: Literal[True]) -> tuple[_F, _F, _F]: ...
    @overload
    def minus(
        self, other: Self, side: _Side = "right", *, jacobians: Literal[True]
    ) -> tuple[_F, _F, _F]: ...
    @overload
    def minus(
        self, other: Self, side: _Side = "right", jacobians: bool = False
    ) -> _F | tuple[_F, _F, _F]: ...
    @overload
    def plus(
        self, tangent: ArrayLike, side: _Side = "right", jacobians: Literal[False] = False
    ) -> Self: ...
    @overload
    def plus(
        self, tangent: ArrayLike, side: _Side, jacobians: Literal[True]
    ) -> tuple[Self, _F, _F]: ...
    @overload
    def plus(
        self, tangent: ArrayLike, side: _Side = "right", *, jacobians: Literal[True]
    ) -> tuple[Self, _F, _F]: ...
    @overload
    def plus(
        self, tangent: ArrayLike, side: _Side = "right", jacobians: bool = False
    ) -> Self | tuple[Self, _F, _F]: ...
    @overload
    def act(
        self, points: ArrayLike, jacobians: Literal[False] = False, out: _F | None = None
    ) -> _F: ...
    @overload
    def act(
        self, points: ArrayLike, jacobians: Literal[True], out: None = None
    ) -> tuple[_F, _F, _F]: ...
    @overload
    def act(
        self, points: ArrayLike, jacobians: bool, out: None = None
    ) -> _F | tuple[_F, _F, _F]: ...
    def __matmul__(self, value: Self, /) -> Self: ...
    def __rmatmul__(self, value: Self, /) -> Self: ...

def wrap(cls: type[_E], q: _F) -> _E: ...
def from_params_one(cls: type[_E], x: object) -> _E | None: ...
def set_num_threads(n: int) -> None: ...
def get_num_threads() -> int: ...
def jacobian_coefficients(theta: _F) -> _F: ...
def simd_atan2(
    y: NDArray[np.floating], x: NDArray[np.floating], coarse: bool = False
) -> NDArray[np.floating] | None: ...
def simd_sincos(
    x: NDArray[np.floating], coarse: bool = False
) -> tuple[NDArray[np.floating], NDArray[np.floating], NDArray[np.bool_]] | None: ...

# the operation table (every group)
def exp(gid: int, v: _F) -> _F: ...
def log(gid: int, x: _F, out: _F | None = None) -> _F: ...
def inverse(gid: int, x: _F) -> _F: ...
def compose(gid: int, a: _F, b: _F) -> _F: ...
def between(gid: int, a: _F, b: _F) -> _F: ...
def minus(gid: int, a: _F, b: _F, left: bool = False) -> _F: ...
def plus(gid: int, x: _F, v: _F, left: bool = False) -> _F: ...
def act(gid: int, x: _F, p: _F, out: _F | None = None) -> _F: ...
def as_matrix(gid: int, x: _F, out: _F | None = None) -> _F: ...
def from_matrix(gid: int, m: _F, assume_valid: bool = False) -> _F: ...
def from_params(gid: int, x: _F) -> _F: ...
def hat(gid: int, v: _F) -> _F: ...
def vee(gid: int, m: _F) -> _F: ...
def adjoint(gid: int, x: _F) -> _F: ...
def ad(gid: int, v: _F) -> _F: ...
def right_jacobian(gid: int, v: _F) -> _F: ...
def right_jacobian_inv(gid: int, v: _F) -> _F: ...
def left_jacobian(gid: int, v: _F) -> _F: ...
def left_jacobian_inv(gid: int, v: _F) -> _F: ...
def exp_jac(gid: int, v: _F) -> tuple[_F, _F]: ...
def log_jac(gid: int, x: _F) -> tuple[_F, _F]: ...
def inverse_jac(gid: int, x: _F) -> tuple[_F, _F]: ...
def compose_jac(gid: int, a: _F, b: _F) -> tuple[_F, _F, _F]: ...
def between_jac(gid: int, a: _F, b: _F) -> tuple[_F, _F, _F]: ...
def minus_jac(gid: int, a: _F, b: _F, left: bool = False) -> tuple[_F, _F, _F]: ...
def plus_jac(gid: int, x: _F, v: _F, left: bool = False) -> tuple[_F, _F, _F]: ...
def act_jac(gid: int, x: _F, p: _F) -> tuple[_F, _F, _F]: ...

# geodesic interpolation (table operation; `t` may be any array-like: the
# kernel refuses what is not an ndarray of the elements' dtype with TypeError)
def interpolate(gid: int, a: _F, b: _F, t: object, delta: bool = False) -> _F: ...

# SO(3) only
def so3_magnitude(q: _F, out: _F | None = None) -> _F: ...
def so3_canonical(q: _F) -> _F: ...
def so3_as_mrp(q: _F) -> _F: ...
def so3_from_mrp(p: ArrayLike) -> _F: ...
def so3_as_axis_angle(q: _F) -> _F: ...
def so3_elemental(axis: int, angle: _F) -> _F: ...
def so3_from_axis_angle(axis: _F, angle: _F) -> _F: ...
def so3_from_euler(seq: str, angles: _F) -> _F: ...
def so3_as_euler(seq: str, q: _F, out: _F | None = None) -> tuple[_F, NDArray[np.bool_]]: ...

# rotation spline (liekit.RotationSpline, crates/liekit-py/src/spline_py.rs)
__all__ += ["rotation_spline_build", "rotation_spline_eval"]

def rotation_spline_build(times: _F, quats: _F) -> _F: ...
def rotation_spline_eval(times: _F, quats: _F, coeffs: _F, t: _F, order: int) -> _F: ...

# B-splines (crates/liekit-py/src/spline_py.rs, liekit::bspline)
__all__ += ["bspline_deltas", "bspline_evaluate", "BSPLINE_MAX_ORDER"]
BSPLINE_MAX_ORDER: int

def bspline_deltas(gid: int, points: _F) -> _F: ...
def bspline_evaluate(
    gid: int,
    points: _F,
    deltas: _F,
    t: _F,
    order: int,
    start_time: float,
    knot_spacing: float,
    derivatives: int = 0,
    jacobians: bool = False,
) -> tuple[Any, ...]: ...

# ---- alignment (crates/liekit-py/src/geometry_py.rs; liekit._align calls them)
__all__ += ["align_vectors", "align_points"]

def align_vectors(
    a: _F, b: _F, weights: _F | None = None, return_sensitivity: bool = False
) -> tuple[_F, float, _F | None, bool]: ...
def align_points(
    gid: int, src: _F, dst: _F, weights: _F | None = None, with_scale: bool = False
) -> tuple[_F, float]: ...

# ---- means (crates/liekit-py/src/geometry_py.rs): M sets of K elements
# (M, K, P), float64 weights (M, K) or None
__all__ += ["mean_chordal", "mean_geodesic"]

def mean_chordal(gid: int, x: _F, w: NDArray[np.float64] | None = None) -> _F: ...
def mean_geodesic(
    gid: int, x: _F, w: NDArray[np.float64] | None, tol: float, max_iterations: int
) -> tuple[_F, NDArray[np.int64], NDArray[np.float64], NDArray[np.bool_]]: ...

# ---- numeric text tables (crates/liekit-py/src/text_py.rs; the trajectory
# readers call it): (values (n, ncols) float64, lines (n,) int64, ints (n,)
# int64 or None); a bad line is ValueError("LINE: what is wrong")
__all__ += ["parse_table"]

def parse_table(
    data: bytes, ncols: int, commas: bool, at_least: bool = False, int_first: bool = False
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64] | None]: ...

# ---- g2o pose-graph files (crates/liekit/src/g2o.rs, bound in g2o_py.rs): one
# pass over the bytes, lines grouped by tag; per known tag (lines, ids, values,
# count_error, id_error, value_error), "FIX" -> (lines, ids, counts,
# empty_error, id_error), "unknown" -> [(tag, count, first_line)]; each error
# None or (line, message). liekit.solve.read_g2o builds the graph from it.
__all__ += ["g2o_scan"]

def g2o_scan(data: bytes) -> dict[str, Any]: ...

# ---- pose-graph optimization (crates/liekit-py/src/solve_py.rs, solver in
# crates/liekit-solve): between factors e = Log(Z⁻¹ Xi⁻¹ Xj), priors
# e = Log(Z⁻¹ Xi), custom factor sets and vector variables (keywords), cost
# Σ ρ(eᵀΩe); returns (x (n, P) float64, history, vectors (Σ,) float64) with
# history keys iteration (int64), cost, step_norm, damping, time,
# linearize_time, factorize_time (float64), one entry per iteration, and
# converged (bool: a stopping rule was met)
__all__ += ["pgo_solve"]

def pgo_solve(
    gid: int,
    x0: NDArray[np.float64],
    fixed: NDArray[np.bool_],
    edges: NDArray[np.int64],
    z: NDArray[np.float64],
    info: NDArray[np.float64],
    prior_index: NDArray[np.int64],
    prior_z: NDArray[np.float64],
    prior_info: NDArray[np.float64],
    method: str,
    max_iterations: int,
    rel_tol: float,
    abs_tol: float,
    robust: str,
    robust_delta: float,
    verbose: bool,
    *,
    vector_dims: NDArray[np.int64] | None = None,
    vector_x0: NDArray[np.float64] | None = None,
    vector_fixed: NDArray[np.bool_] | None = None,
    custom: list[tuple[Any, ...]] | None = None,
    progress: Callable[[int, float, float, float, float], Any] | None = None,
) -> tuple[NDArray[np.float64], dict[str, NDArray[Any]], NDArray[np.float64]]: ...
