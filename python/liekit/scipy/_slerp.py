"""``liekit.scipy.Slerp``: scipy's ``Slerp`` over liekit's interpolation kernel.

The key deltas ``δᵢ = Log(Rᵢ⁻¹ Rᵢ₊₁)`` are computed once (``_core.minus``, one
batch kernel); a call is a ``searchsorted``, the fractions and one compiled
kernel (``_core.interpolate`` with ``delta=True``: ``Rᵢ ∘ Exp(s δᵢ)``), the
same kernel as :class:`liekit.Interpolator`. The segment of a query is chosen
as scipy chooses it (a query equal to an inner key time ``tᵢ`` is the end of
segment ``i − 1``), so results match scipy's to rounding, quaternion sign
included.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _core
from .._base import wrap
from .._common import check_key_times, slots_getstate, slots_setstate
from .._so3 import SO3
from ._rotation import Rotation

__all__ = ["Slerp"]

_GID = SO3._gid


class Slerp:
    """Spherical linear interpolation of rotations, with the API of scipy's ``Slerp``.

    Between the key rotations ``R_i`` (at ``t_i``) and ``R_{i+1}`` the
    interpolant is the geodesic traversed at constant angular rate,
    ``R(t) = R_i Exp(s · Log(R_i⁻¹ R_{i+1}))`` with
    ``s = (t − t_i)/(t_{i+1} − t_i)`` (Shoemake, "Animating rotation with
    quaternion curves", SIGGRAPH 1985, Sec. 3; Solà et al. 2018, eqs. 25–26).
    It maps onto :class:`liekit.Interpolator` (the same precomputed deltas and
    the same compiled kernel ``_core.interpolate``).

    Parameters
    ----------
    times : array_like, shape (N,)
        Strictly increasing, finite key times (converted to float64).
    rotations : Rotation, shape (N,)
        The key rotations: a 1-D stack of at least 2 rotations.

    Attributes
    ----------
    times : ndarray, shape (N,)
        The key times, float64.
    timedelta : ndarray, shape (N - 1,)
        ``np.diff(times)``.
    rotations : Rotation, shape (N - 1,)
        The key rotations that start a segment (all but the last, as scipy).
    rotvecs : ndarray, shape (N - 1, 3)
        The rotation vectors ``Log(R_i⁻¹ R_{i+1})`` of the segments, float64.

    Raises
    ------
    TypeError
        ``rotations`` is not a ``liekit.scipy.Rotation``.
    ValueError
        A single rotation, fewer than 2 rotations or more than one batch axis;
        ``times`` not 1-D, of another length, not strictly increasing, or
        (stricter than scipy) with a NaN or infinite entry.

    Examples
    --------
    >>> import numpy as np
    >>> from liekit.scipy import Rotation, Slerp
    >>> keys = Rotation.from_quat([[0, 0, 0, 1], [0, 0, np.sin(np.pi / 4), np.cos(np.pi / 4)]])
    >>> s = Slerp([0, 1], keys)
    >>> np.round(s(0.5).as_quat(), 6)
    array([0.      , 0.      , 0.382683, 0.92388 ])
    """

    __slots__ = ("times", "timedelta", "rotations", "rotvecs", "_p")

    times: np.ndarray
    timedelta: np.ndarray
    rotations: Rotation
    rotvecs: np.ndarray

    def __init__(self, times: Any, rotations: Rotation) -> None:
        if not isinstance(rotations, Rotation):
            raise TypeError(
                "`rotations` must be a `liekit.scipy.Rotation` instance, got "
                f"{type(rotations).__module__}.{type(rotations).__name__}"
            )
        g = rotations._g
        shape = g.shape
        if len(shape) == 0 or shape[0] <= 1:
            what = "a single rotation" if len(shape) == 0 else f"{shape[0]} rotation(s)"
            raise ValueError(f"`rotations` must be a sequence of at least 2 rotations, got {what}")
        if len(shape) > 1:
            raise ValueError(
                f"Rotations with more than 1 leading dimension are not supported, got shape {shape}"
            )
        t = np.array(times, dtype=np.float64)  # a private copy (scipy's conversion)
        if t.ndim != 1:
            raise ValueError(
                f"Expected times to be specified in a 1 dimensional array, got {t.ndim} dimensions."
            )
        n = shape[0]
        if t.shape[0] != n:
            raise ValueError(
                "Expected number of rotations to be equal to number of timestamps given, "
                f"got {n} rotations and {t.shape[0]} timestamps."
            )
        dt = check_key_times(t, "Times must be in strictly increasing order")
        q = g._q
        p = q[:-1]
        self._p = p
        self.times = t
        self.timedelta = dt
        self.rotations = Rotation._wrap(wrap(SO3, p))
        # Log(R_i⁻¹ R_{i+1}) of the canonical quaternion, as scipy's as_rotvec:
        # at exactly π (w = 0) the first non-zero of x, y, z is made positive
        b = _core.between(_GID, p, q[1:])
        w0 = b[:, 3] == 0
        if w0.any():
            b = b.copy()
            b[w0] = SO3.from_quat(b[w0]).as_quat(canonical=True)
        self.rotvecs = _core.log(_GID, b)

    def __call__(self, times: Any) -> Rotation:
        """Interpolate the rotations at ``times``.

        Parameters
        ----------
        times : float or array_like, shape () or (M,)
            Query times in ``[times[0], times[-1]]`` (both included), converted
            to float64.

        Returns
        -------
        Rotation
            A single rotation for a scalar time, a stack of ``M`` for an array.
            At ``times[0]`` the first key rotation bit for bit; at any other key
            time ``t_i`` the end of segment ``i − 1`` (equal to ``R_i`` to
            rounding, as scipy).

        Raises
        ------
        ValueError
            ``times`` has more than one dimension, or a query outside the range
            (NaN included).
        """
        c = np.asarray(times, dtype=np.float64)
        if c.ndim > 1:
            raise ValueError(f"`times` must be at most 1-dimensional, got {c.ndim} dimensions.")
        single = c.ndim == 0
        t = self.times
        if single:
            c = c.reshape(1)
        # side="left" as scipy: an inner key time ends the previous segment
        i = np.searchsorted(t, c) - 1
        i[c == t[0]] = 0
        m = len(t) - 2
        if i.size and not (i.min() >= 0 and i.max() <= m):
            bad = (i < 0) | (i > m)
            k = int(np.argmax(bad))
            got = f"got {c[0]}" if single else f"times[{k}] = {c[k]} is not"
            raise ValueError(
                f"Interpolation times must be within the range [{t[0]}, {t[-1]}], "
                f"both inclusive: {got}"
            )
        s = (c - t[i]) / self.timedelta[i]
        out = _core.interpolate(_GID, self._p[i], self.rotvecs[i], s, True)
        if single:
            out = out[0]
        return Rotation._wrap(wrap(SO3, out))

    # every pickle protocol (0 and 1 need __getstate__ for a slotted class)
    __getstate__ = slots_getstate
    __setstate__ = slots_setstate

    def __repr__(self) -> str:
        t = self.times
        return f"Slerp({len(t)} key rotations, times [{t[0]}, {t[-1]}])"
