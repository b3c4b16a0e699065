"""scipy's cubic rotation spline (``RotationSpline``) on SO(3).

The construction (the angular rates at the keys, the rotation-vector
polynomials) and the evaluation live in the Rust core
(``crates/liekit/src/rotation_spline.rs``); this module validates the input
and wraps the results. See ``docs/geometry.md`` ("Rotation splines").
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Literal, overload

import numpy as np

from . import _core
from ._base import wrap
from ._common import as_float_array, freeze, slots_getstate, slots_setstate
from ._so3 import SO3

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

    from ._base import _FloatArray

__all__ = ["RotationSpline"]


def _order(order: object) -> int:
    """``order`` as 0, 1 or 2 (integral floats accepted, as scipy does)."""
    if isinstance(order, (bool, np.bool_)) or not isinstance(
        order, (int, float, np.integer, np.floating)
    ):
        raise TypeError(f"`order` must be 0, 1 or 2, got {type(order).__name__} {order!r}")
    if order not in (0, 1, 2):
        raise ValueError(f"`order` must be 0, 1 or 2, got {order!r}")
    return int(order)


def _times(times: ArrayLike, dtype: np.dtype[Any]) -> NDArray[Any]:
    """``times`` as a C-contiguous array of ``dtype`` (strings, complex and
    objects raise ``TypeError``; a value that overflows ``dtype`` becomes
    infinite and is reported by the core)."""
    if type(times) is np.ndarray and times.dtype == dtype and times.flags.carray:
        return times  # already what the core takes (C-contiguous, aligned)
    t = as_float_array(times, "times")
    with np.errstate(over="ignore"):
        return np.asarray(t, dtype=dtype, order="C")


class RotationSpline:
    """An interpolating cubic spline of rotations with continuous angular rate
    and acceleration: scipy's ``RotationSpline``, computed by liekit's core.

    Between the key rotations ``R_j`` (at ``t_j``) and ``R_{j+1}`` the spline is
    ``R(t) = R_j Exp(r_j(t − t_j))`` with the cubic rotation vector
    ``r_j(s) = a_j s³ + b_j s² + ω_j s``, ``r_j(Δ_j) = Log(R_j⁻¹ R_{j+1})``. The
    body angular rate is ``ω = J_r(r) ṙ`` (Solà et al. 2018, eq. 143) and the
    angular acceleration ``ω̇ = J_r(r) r̈ + (d/dt J_r(r)) ṙ``; the rates at the
    keys are chosen so that both are continuous (a block-tridiagonal system
    solved by scipy's fixed-point iteration, at most 10 steps, tolerance 1e-9),
    with the end rates ``ω_0 = ρ_0/Δ_0`` and ``ω_{n−1} = ρ_{n−2}/Δ_{n−2}``. Two
    keys give the constant-rate rotation between them. The method is that of
    the note "Smooth Attitude Interpolation" (N. Mayorov, 2019, after
    J. McEnnan's Qspline), the reference of scipy's ``RotationSpline``; the
    equations are written out in ``docs/geometry.md``.

    Parameters
    ----------
    times : array_like, shape (n,)
        Strictly increasing, finite key times, ``n ≥ 2``. Stored (read-only)
        in the dtype of ``rotations``.
    rotations : SO3, shape (n,)
        The key rotations: a 1-D ``SO3`` batch, float64 or float32. The
        spline computes in their dtype and returns results in it.

    Attributes
    ----------
    times : ndarray, shape (n,)
        The key times (read-only).
    rotations : SO3, shape (n,)
        The key rotations.

    Raises
    ------
    TypeError
        ``rotations`` is not an ``SO3`` (e.g. a scipy ``Rotation``: convert it
        with ``SO3.from_quat(r.as_quat())``), or ``times`` are not real numbers.
    ValueError
        ``rotations`` is a single rotation, has more than one batch axis or
        fewer than 2 elements; ``times`` is not 1-D, has another length, a NaN
        or infinite entry, or is not strictly increasing (the first offending
        index is named).

    References
    ----------
    N. Mayorov, "Smooth Attitude Interpolation" (2019),
    https://github.com/scipy/scipy/files/2932755/attitude_interpolation.pdf;
    J. Solà, J. Deray, D. Atchuthan, "A micro Lie theory for state estimation
    in robotics" (2018), eqs. 143–144 (``J_r``, ``J_r⁻¹``).

    Examples
    --------
    >>> import numpy as np
    >>> from liekit import SO3, RotationSpline
    >>> keys = SO3.from_euler("XYZ", [[-10, 20, 30], [0, 15, 40], [-30, 45, 30]], degrees=True)
    >>> spline = RotationSpline([0, 10, 20], keys)
    >>> bool(spline(10.0).isclose(keys[1]))
    True
    >>> spline(np.linspace(0, 20, 5)).shape
    (5,)
    >>> spline([0, 5], 1).shape  # angular rates, rad per unit of time
    (2, 3)
    """

    __slots__ = ("times", "rotations", "_q", "_coeffs")
    # pickling at every protocol, read-only arrays kept read-only
    __getstate__ = slots_getstate
    __setstate__ = slots_setstate

    times: _FloatArray
    rotations: SO3

    def __init__(self, times: ArrayLike, rotations: SO3) -> None:
        if not isinstance(rotations, SO3):
            raise TypeError(
                "rotations must be an SO3 batch, got "
                f"{type(rotations).__module__}.{type(rotations).__name__} "
                "(a scipy Rotation converts with SO3.from_quat(r.as_quat()))"
            )
        if rotations.ndim == 0:
            raise ValueError("`rotations` must be a sequence of rotations, got a single SO3")
        if rotations.ndim > 1:
            raise ValueError(
                "rotations with more than 1 batch axis are not supported, "
                f"got shape {rotations.shape}"
            )
        t = as_float_array(times, "times")
        if t.ndim != 1:
            raise ValueError(f"`times` must be 1-dimensional, got shape {t.shape}")
        with np.errstate(over="ignore"):
            t = np.array(t, dtype=rotations.dtype, order="C")  # a copy, then frozen
        q = rotations.params
        self._coeffs = _core.rotation_spline_build(t, q)
        self._q = q
        self.times = freeze(t)
        # a fresh SO3 over the same read-only parameters: assigning into the
        # caller's batch later does not change the spline
        self.rotations = wrap(SO3, q)

    @overload
    def __call__(self, times: ArrayLike, order: Literal[0] = 0) -> SO3: ...
    @overload
    def __call__(self, times: ArrayLike, order: Literal[1, 2]) -> _FloatArray: ...
    @overload
    def __call__(self, times: ArrayLike, order: int) -> SO3 | _FloatArray: ...
    def __call__(self, times: ArrayLike, order: int = 0) -> SO3 | _FloatArray:
        """The rotations, angular rates or angular accelerations at ``times``.

        With ``j`` the segment of ``t`` (the last key with ``t_j ≤ t``; the
        first or last segment outside ``[t_0, t_{n−1}]``, whose polynomials are
        extended as scipy does) and ``r = r_j(t − t_j)``:

        * ``order=0``: ``R(t) = R_j Exp(r)``;
        * ``order=1``: the body angular rate ``ω = J_r(r) ṙ`` (``Ṙ = R [ω]×``);
        * ``order=2``: the angular acceleration
          ``ω̇ = J_r(r) r̈ + (r·ṙ)(K₁ r×ṙ + K₂ r×(r×ṙ)) + C ṙ×(r×ṙ)``, with
          ``K₁ = (2(1 − cos θ) − θ sin θ)/θ⁴``,
          ``K₂ = (3 sin θ − θ cos θ − 2θ)/θ⁵``, ``C = (θ − sin θ)/θ³``,
          ``θ = ‖r‖`` (the time derivative of Solà et al. 2018, eq. 143).

        Parameters
        ----------
        times : float or array_like, shape () or (m,)
            Query times, finite (NaN or infinite entries raise ``ValueError``
            naming the first); converted to the spline's dtype.
        order : {0, 1, 2}, optional
            What to return (default 0). Integral floats are accepted (as scipy);
            other numbers raise ``ValueError``, non-numbers ``TypeError``.

        Returns
        -------
        SO3 or ndarray
            ``order=0``: an ``SO3`` of shape ``()`` for a scalar time, ``(m,)``
            for an array. ``order=1, 2``: an array ``(3,)`` or ``(m, 3)`` in
            rad per unit of time (squared), in the spline's dtype.

        Examples
        --------
        >>> from liekit import SO3, RotationSpline
        >>> spline = RotationSpline([0.0, 2.0], SO3.from_rotvec([[0, 0, 0], [0, 0, 1]]))
        >>> spline(1.0).as_rotvec()  # half-way, at the constant rate
        array([0. , 0. , 0.5])
        >>> spline(1.0, 1)
        array([0. , 0. , 0.5])
        """
        k = _order(order)
        t = _times(times, self.times.dtype)
        if t.ndim > 1:
            raise ValueError(f"`times` must be at most 1-dimensional, got shape {t.shape}")
        out = _core.rotation_spline_eval(self.times, self._q, self._coeffs, t, k)
        if k == 0:
            return wrap(SO3, out)
        return out

    def __repr__(self) -> str:
        n = len(self.times)
        dt = "" if self.times.dtype == np.float64 else ", dtype=float32"
        return f"RotationSpline({n} keys on [{self.times[0]}, {self.times[-1]}]{dt})"
