"""``liekit.scipy.RotationSpline``: scipy's ``RotationSpline`` over the
compiled rotation spline of :class:`liekit.RotationSpline`.

The construction (the angular rates at the keys, the cubic rotation-vector
polynomials) is one call of ``_core.rotation_spline_build``, the evaluation one
call of ``_core.rotation_spline_eval``; this module converts the arguments as
scipy does and wraps the results in :class:`liekit.scipy.Rotation`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _core
from .._base import wrap
from .._common import slots_getstate, slots_setstate
from .._so3 import SO3
from ._rotation import Rotation

__all__ = ["RotationSpline"]


class RotationSpline:
    """Interpolate rotations with continuous angular rate and acceleration,
    with the API of scipy's ``RotationSpline``.

    Between the key rotations ``R_j`` (at ``t_j``) and ``R_{j+1}`` the spline
    is ``R(t) = R_j Exp(r_j(t − t_j))`` with the cubic rotation vector
    ``r_j(s) = a_j s³ + b_j s² + ω_j s`` and ``r_j(Δ_j) = Log(R_j⁻¹ R_{j+1})``;
    the key angular rates make the angular rate ``ω = J_r(r) ṙ`` and the
    angular acceleration continuous (N. Mayorov, "Smooth Attitude
    Interpolation", 2019, the method of scipy's class; ``J_r`` is eq. 143 of
    Solà et al. 2018). It maps onto :class:`liekit.RotationSpline` (the same
    compiled construction and evaluation, ``docs/geometry.md``).

    Parameters
    ----------
    times : array_like, shape (N,)
        Strictly increasing, finite key times, converted to float64.
    rotations : Rotation, shape (N,)
        The key rotations, a 1-D stack of at least 2.

    Attributes
    ----------
    times : ndarray, shape (N,)
        The key times (float64).
    rotations : Rotation
        The key rotations (the object passed in, as scipy).
    interpolator : scipy.interpolate.PPoly
        The piecewise cubic of the rotation vectors ``r_j``, built on first
        access (this needs scipy; the spline itself never does).

    Raises
    ------
    TypeError
        ``rotations`` is not a ``liekit.scipy.Rotation`` (scipy raises
        ``AttributeError``).
    ValueError
        A single rotation, fewer than 2 or more than one batch axis; ``times``
        not 1-D, of another length, not strictly increasing, or (stricter than
        scipy) with a NaN or infinite entry.

    Examples
    --------
    >>> import numpy as np
    >>> from liekit.scipy import Rotation, RotationSpline
    >>> keys = Rotation.from_euler("XYZ", [[-10, 20, 30], [0, 15, 40], [-30, 45, 30]], degrees=True)
    >>> spline = RotationSpline([0, 10, 20], keys)
    >>> bool(np.allclose(spline(10.0).as_quat(), keys[1].as_quat()))
    True
    >>> spline(np.linspace(0, 20, 5), 1).shape
    (5, 3)
    """

    __slots__ = ("times", "rotations", "_q", "_coeffs", "_ppoly")

    times: np.ndarray
    rotations: Rotation

    def __init__(self, times: Any, rotations: Rotation) -> None:
        if not isinstance(rotations, Rotation):
            raise TypeError(
                "`rotations` must be a `liekit.scipy.Rotation` instance, got "
                f"{type(rotations).__module__}.{type(rotations).__name__}"
            )
        shape = rotations._g.shape
        if len(shape) == 0:
            raise ValueError("`rotations` must be a sequence of rotations, got a single one.")
        if len(shape) > 1:
            raise ValueError(
                f"Rotations with more than 1 leading dimension are not supported, got shape {shape}"
            )
        if shape[0] == 1:
            raise ValueError("`rotations` must contain at least 2 rotations.")
        t = np.array(times, dtype=np.float64)  # a private copy (scipy's conversion)
        if t.ndim != 1:
            raise ValueError(f"`times` must be 1-dimensional, got {t.ndim} dimensions.")
        if t.shape[0] != shape[0]:
            raise ValueError(
                "Expected number of rotations to be equal to number of timestamps given, "
                f"got {shape[0]} rotations and {t.shape[0]} timestamps."
            )
        q = rotations._g._q
        # the kernel checks finiteness and strict increase, naming the index
        self._coeffs = _core.rotation_spline_build(t, q)
        self._q = q
        self._ppoly: Any = None
        self.times = t
        self.rotations = rotations

    @property
    def interpolator(self) -> Any:
        """scipy's ``PPoly`` of the rotation vectors (imports scipy on first use)."""
        if self._ppoly is None:
            try:
                from scipy.interpolate import PPoly
            except ImportError as e:  # pragma: no cover - scipy is a test extra
                raise ImportError(
                    "RotationSpline.interpolator is a scipy.interpolate.PPoly and needs "
                    "scipy: pip install liekit[scipy]"
                ) from e
            c = self._coeffs
            coeff = np.zeros((4,) + c.shape[:1] + (3,))
            coeff[:3] = np.moveaxis(c, 1, 0)
            self._ppoly = PPoly(coeff, self.times)
        return self._ppoly

    def __call__(self, times: Any, order: int = 0) -> Any:
        """The rotations, angular rates or angular accelerations at ``times``.

        ``order=0``: ``R(t) = R_j Exp(r_j(t − t_j))``; ``order=1``: the angular
        rate ``ω = J_r(r) ṙ`` (rad per unit of time); ``order=2``: the angular
        acceleration ``ω̇ = J_r(r) r̈ + (d/dt J_r(r)) ṙ`` (Solà et al. 2018,
        eq. 143, differentiated; written out in ``docs/geometry.md``). Times
        outside ``[times[0], times[-1]]`` extend the first or last polynomial,
        as scipy does.

        Parameters
        ----------
        times : float or array_like, shape () or (M,)
            Query times, converted to float64 (stricter than scipy: NaN or
            infinite entries raise ``ValueError``).
        order : {0, 1, 2}, optional
            Order of differentiation (default 0).

        Returns
        -------
        Rotation or ndarray
            ``order=0``: a single ``Rotation`` for a scalar time, a stack of
            ``M`` for an array. ``order=1, 2``: float64 ``(3,)`` or ``(M, 3)``.

        Raises
        ------
        ValueError
            ``order`` not 0, 1 or 2; ``times`` with more than one dimension.
        """
        if order not in (0, 1, 2):
            raise ValueError(f"`order` must be 0, 1 or 2, got {order!r}.")
        t = np.asarray(times, dtype=np.float64)
        if t.ndim > 1:
            raise ValueError(f"`times` must be at most 1-dimensional, got {t.ndim} dimensions.")
        if not t.flags.c_contiguous:
            t = np.ascontiguousarray(t)
        out = _core.rotation_spline_eval(self.times, self._q, self._coeffs, t, int(order))
        if order == 0:
            return Rotation._wrap(wrap(SO3, out))
        return out

    # every pickle protocol (0 and 1 need __getstate__ for a slotted class)
    __getstate__ = slots_getstate
    __setstate__ = slots_setstate

    def __repr__(self) -> str:
        t = self.times
        return f"RotationSpline({len(t)} key rotations, times [{t[0]}, {t[-1]}])"
