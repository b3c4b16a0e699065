"""Uniform cumulative B-splines on the groups: :class:`LieBSpline`.

The math (basis, evaluation, derivative recursions, Jacobians) is the Rust
core's ``crates/liekit/src/bspline.rs``; this class validates its arguments,
computes the control points' tangents once and calls the batch kernel
``_core.bspline_evaluate``.
"""

from __future__ import annotations

import math
import numbers
import operator
from typing import TYPE_CHECKING, Any, Generic, TypeVar

import numpy as np

from . import _core
from ._base import LieGroup, wrap
from ._common import as_float_array, slots_getstate, slots_setstate

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["LieBSpline"]

_G = TypeVar("_G", bound=LieGroup)


def _real(x: object, name: str) -> float:
    """``x`` as a finite float: ``TypeError`` unless a real number (not a bool)."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(x).__name__}")
    v = float(x)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def _int(x: object, name: str) -> int:
    """``x`` as an int: ``TypeError`` unless an integer (not a bool)."""
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{name} must be an int, got bool")
    try:
        return operator.index(x)  # type: ignore[arg-type]
    except TypeError:
        raise TypeError(f"{name} must be an int, got {type(x).__name__}") from None


def _times(t: ArrayLike) -> np.ndarray:
    """Times as a C-contiguous float64 array (any real dtype; exact for float32)."""
    if type(t) is float:  # one Python float: the common single query, fast
        return np.array(t)
    if isinstance(t, np.ndarray) and t.dtype == np.float64 and t.flags.c_contiguous:
        return t
    if isinstance(t, (str, bytes)):
        raise TypeError(f"times must be real numbers, got {type(t).__name__}")
    return as_float_array(t, "times").astype(np.float64, copy=False)


class LieBSpline(Generic[_G]):
    """A uniform cumulative B-spline of order ``k`` on a Lie group.

    For control points ``C_0 … C_{M−1}`` (a 1-D batch of ``SO2``, ``SE2``,
    ``SO3`` or ``SE3``), knot spacing ``Δt`` and start time ``t₀``, segment
    ``i = 0 … M−k`` covers ``[t₀ + iΔt, t₀ + (i+1)Δt]`` and, with
    ``u = (t − t₀)/Δt − i``,

    ``X(t) = C_i ∏_{j=1}^{k−1} Exp(λ_j(u) d_j)``,
    ``d_j = Log(C_{i+j−1}⁻¹ C_{i+j})``, ``λ(u) = M̃ [1, u, …, u^{k−1}]ᵀ``

    (Sommer et al., "Efficient Derivative Computation for Cumulative
    B-Splines on Lie Groups", CVPR 2020, Sec. 3–4; ``M̃`` is the cumulative
    blending matrix of the uniform B-spline of order ``k``, exact for every
    ``k``: Qin 2000 / Sommer Sec. 3). The spline is ``C^(k−2)``; ``k = 4``
    is cubic, ``k = 2`` piecewise geodesic interpolation between consecutive
    control points. It is defined on ``valid_time_range`` =
    ``[t₀, t₀ + (M − k + 1)Δt]`` (both ends included). Control point ``i``
    sits at time ``t₀ + (i − (k − 2)/2)Δt``: control points
    ``C_i = X₀ Exp(iΔt ξ)`` of a constant body velocity ``ξ`` give exactly
    ``X(t) = X₀ Exp((t − t₀ + (k − 2)Δt/2) ξ)``. Consecutive control points
    must be closer than a half turn (``Log`` is the principal value).

    Parameters
    ----------
    control_points : SO2, SE2, SO3 or SE3
        A 1-D batch of ``M ≥ order`` elements; its dtype (float32 or
        float64) is the dtype of every result.
    knot_spacing : float
        ``Δt > 0``, finite.
    start_time : float, optional
        ``t₀``, finite (default 0).
    order : int, optional
        ``k``, from 2 to ``16`` (default 4, cubic).

    Attributes
    ----------
    control_points, knot_spacing, start_time, order, group, valid_time_range

    Raises
    ------
    TypeError
        ``control_points`` not a liekit group batch, a non-number
        ``knot_spacing`` or ``start_time``, a non-integer ``order``.
    ValueError
        Control points not a 1-D batch or fewer than ``order``; a
        non-finite or non-positive ``knot_spacing``; a non-finite
        ``start_time``; ``order`` outside 2…16.

    Examples
    --------
    >>> import numpy as np, liekit
    >>> C = liekit.SO3.from_rotvec(np.outer(np.arange(6), [0.0, 0.0, 0.1]))
    >>> spline = liekit.LieBSpline(C, knot_spacing=0.5)
    >>> spline.valid_time_range
    (0.0, 1.5)
    >>> X, w, dw = spline.evaluate([0.0, 0.75])
    >>> np.round(w, 12)  # constant rotation rate: 0.1 rad per 0.5 s
    array([[0. , 0. , 0.2],
           [0. , 0. , 0.2]])
    """

    __slots__ = ("_points", "_deltas", "_knot_spacing", "_start_time", "_order", "_range")
    # pickling at every protocol, read-only arrays kept read-only
    __getstate__ = slots_getstate
    __setstate__ = slots_setstate

    def __init__(
        self,
        control_points: _G,
        knot_spacing: float,
        start_time: float = 0.0,
        order: int = 4,
    ) -> None:
        if not isinstance(control_points, LieGroup):
            raise TypeError(
                "control_points must be a batch of a liekit group (SO2, SE2, SO3, SE3), "
                f"got {type(control_points).__name__}"
            )
        self._order = _int(order, "order")
        top = _core.BSPLINE_MAX_ORDER
        if not 2 <= self._order <= top:
            raise ValueError(f"order must be between 2 and {top}, got {self._order}")
        if control_points.ndim != 1:
            raise ValueError(
                f"control_points must be a 1-D batch, got shape {control_points.shape}"
            )
        m = control_points.shape[0]
        if m < self._order:
            raise ValueError(
                f"a spline of order {self._order} needs at least {self._order} "
                f"control points, got {m}"
            )
        self._knot_spacing = _real(knot_spacing, "knot_spacing")
        if self._knot_spacing <= 0:
            raise ValueError(f"knot_spacing must be positive, got {self._knot_spacing}")
        self._start_time = _real(start_time, "start_time")
        self._points = control_points
        self._deltas = _core.bspline_deltas(control_points._gid, control_points._q)
        segments = m - self._order + 1
        self._range = (self._start_time, self._start_time + segments * self._knot_spacing)

    # -------------------------------------------------------------- attributes

    @property
    def control_points(self) -> _G:
        """The control points ``C_0 … C_{M−1}`` (a 1-D batch)."""
        return self._points

    @property
    def knot_spacing(self) -> float:
        """``Δt``, the time between knots."""
        return self._knot_spacing

    @property
    def start_time(self) -> float:
        """``t₀``, the start of the first segment."""
        return self._start_time

    @property
    def order(self) -> int:
        """``k`` (degree ``k − 1``; 4 is cubic)."""
        return self._order

    @property
    def group(self) -> type[_G]:
        """The class of the control points (``SO2``, ``SE2``, ``SO3`` or ``SE3``)."""
        return type(self._points)

    @property
    def valid_time_range(self) -> tuple[float, float]:
        """``(t₀, t₀ + (M − k + 1)Δt)``: the closed interval where the spline is
        defined (times outside raise ``ValueError``)."""
        return self._range

    def __repr__(self) -> str:
        return (
            f"LieBSpline({self.group.__name__}, {self._points.shape[0]} control points, "
            f"order={self._order}, knot_spacing={self._knot_spacing!r}, "
            f"start_time={self._start_time!r})"
        )

    # -------------------------------------------------------------- evaluation

    def _run(self, t: ArrayLike, derivatives: int, jacobians: bool) -> tuple[Any, ...]:
        times = _times(t)
        p = self._points
        out: tuple[Any, ...] = _core.bspline_evaluate(
            p._gid,
            p._q,
            self._deltas,
            times,
            self._order,
            self._start_time,
            self._knot_spacing,
            derivatives,
            jacobians,
        )
        return out

    def __call__(self, t: ArrayLike) -> _G:
        """The spline's elements at times ``t``.

        Parameters
        ----------
        t : array_like
            Times of any shape ``S`` (any real dtype: located in float64),
            each finite and inside :attr:`valid_time_range`.

        Returns
        -------
        SO2, SE2, SO3 or SE3
            ``X(t)``, of the control points' class and dtype, shape ``S``.

        Raises
        ------
        ValueError
            A NaN, infinite or out-of-range time (naming its index).
        TypeError
            Non-numeric times.

        Examples
        --------
        >>> import numpy as np, liekit
        >>> C = liekit.SE2.exp(np.outer(np.arange(4), [1.0, 0.0, 0.0]))
        >>> liekit.LieBSpline(C, 1.0, order=2)([0.5, 1.25]).translation()
        array([[0.5 , 0.  ],
               [1.25, 0.  ]])
        """
        p = self._points
        return wrap(type(p), self._run(t, 0, False)[0])

    def evaluate(
        self, t: ArrayLike, derivatives: int = 2, jacobians: bool = False
    ) -> tuple[Any, ...]:
        """The elements at times ``t``, their time derivatives and (optionally)
        their Jacobians with respect to the control points.

        With ``A_j = Exp(λ_j d_j)``, ``ω⁽⁰⁾ = ω̇⁽⁰⁾ = 0`` and for ``j = 1 … k−1``
        (Sommer et al. 2020, Sec. 4.1)

        ``ω⁽ʲ⁾ = Ad(A_j⁻¹) ω⁽ʲ⁻¹⁾ + λ̇_j d_j``,
        ``ω̇⁽ʲ⁾ = Ad(A_j⁻¹) ω̇⁽ʲ⁻¹⁾ + λ̈_j d_j + λ̇_j [ω⁽ʲ⁾, d_j]``,

        the body velocity is ``ω = ω⁽ᵏ⁻¹⁾`` (``Ẋ = X ω^∧``, right-trivialized,
        in the group's tangent order: SE(n) ``[ρ, φ]``) and the body
        acceleration ``ω̇ = ω̇⁽ᵏ⁻¹⁾`` (``λ̇ = λ'(u)/Δt``, ``λ̈ = λ''(u)/Δt²``).
        For a constant body velocity ``ξ``, ``ω = ξ`` and ``ω̇ = 0``.

        The Jacobians (Sommer et al. 2020, Sec. 4.2, O(k)): block ``m`` is the
        right Jacobian of ``X(t)`` with respect to ``C_{i+m}``, column ``c``
        being ``∂ Log(X(t)⁻¹ X(t; C_{i+m} ⊕ ε e_c)) / ∂ε``. With
        ``R_j = A_{j+1} ⋯ A_{k−1}`` and ``B_j = λ_j Ad(R_j⁻¹) J_r(λ_j d_j)``:
        ``J_0 = Ad(R_0⁻¹) − B_1 J_l⁻¹(d_1)``,
        ``J_m = B_m J_r⁻¹(d_m) − B_{m+1} J_l⁻¹(d_{m+1})``,
        ``J_{k−1} = B_{k−1} J_r⁻¹(d_{k−1})``.

        Parameters
        ----------
        t : array_like
            Times of any shape ``S``, finite, inside :attr:`valid_time_range`.
        derivatives : int, optional
            How many time derivatives: 0, 1 (velocity) or 2 (velocity and
            acceleration, the default).
        jacobians : bool, optional
            Also return the Jacobians and the control points' indices.

        Returns
        -------
        tuple
            ``(X, [ω], [ω̇], [J, idx])``: the elements (the control points'
            class, shape ``S``); ``derivatives`` arrays ``S + (dof,)``; with
            ``jacobians``, ``J`` ``S + (k, dof, dof)`` and ``idx`` ``S + (k,)``
            (int64, the indices ``i … i+k−1`` of the control points of each
            time). Float results have the control points' dtype.

        Raises
        ------
        ValueError
            ``derivatives`` not 0, 1 or 2; a NaN, infinite or out-of-range
            time (naming its index).
        TypeError
            A non-integer ``derivatives``, non-numeric times.

        Examples
        --------
        >>> import numpy as np, liekit
        >>> C = liekit.SE3.random(8, rng=0)
        >>> spline = liekit.LieBSpline(C, knot_spacing=0.1, start_time=1.0)
        >>> X, w, dw, J, idx = spline.evaluate([1.0, 1.25], jacobians=True)
        >>> X.shape, w.shape, J.shape, idx.tolist()
        ((2,), (2, 6), (2, 4, 6, 6), [[0, 1, 2, 3], [2, 3, 4, 5]])
        """
        n = _int(derivatives, "derivatives")
        if not 0 <= n <= 2:
            raise ValueError(f"derivatives must be 0, 1 or 2, got {n}")
        out = self._run(t, n, bool(jacobians))
        p = self._points
        return (wrap(type(p), out[0]), *out[1:])
