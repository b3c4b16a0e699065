"""Key-frame interpolation on every group: :class:`Interpolator`.

scipy's ``Slerp`` generalized to ``SO2``, ``SE2``, ``SO3`` and ``SE3``: the
geodesic of each pair of consecutive key frames, traversed at constant speed
between their times. The key deltas ``δᵢ = Log(Xᵢ⁻¹ Xᵢ₊₁)`` are computed
once; a call is a ``searchsorted``, the fractions, and one compiled kernel
(``_core.interpolate`` with ``delta=True``: ``Xᵢ ∘ Exp(s δᵢ)``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Generic, TypeVar

import numpy as np

from . import _core
from ._base import LieGroup, wrap
from ._common import as_float_array, check_key_times, freeze, slots_getstate, slots_setstate

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = ["Interpolator"]

_G = TypeVar("_G", bound=LieGroup)


class Interpolator(Generic[_G]):
    """Piecewise-geodesic interpolation of key frames ``Xᵢ`` at times ``tᵢ``.

    ``X(t) = Xᵢ ∘ Exp(s · Log(Xᵢ⁻¹ ∘ Xᵢ₊₁))`` with ``s = (t − tᵢ)/(tᵢ₊₁ − tᵢ)``
    for ``tᵢ ≤ t ≤ tᵢ₊₁``: on each interval the geodesic of
    :meth:`LieGroup.interpolate` (for SO3 Shoemake's slerp, "Animating
    rotation with quaternion curves", SIGGRAPH 1985, Sec. 3; in general the
    right ``⊕``/``⊖`` of Solà et al. 2018, eqs. 25–26), at constant speed.
    It is continuous but not smooth at the key frames (for a smooth curve
    see the splines of ``docs/geometry.md``). The semantics are those of
    ``scipy.spatial.transform.Slerp``, for every group.

    Parameters
    ----------
    times : array_like, shape (N,)
        Strictly increasing finite key times, N ≥ 2; kept as float64.
    elements : G
        The key frames, a 1-D batch of one group class of length N; results
        have its dtype.

    Attributes
    ----------
    times : ndarray, shape (N,)
        The key times (float64, read-only).
    elements : G
        The key frames.

    Raises
    ------
    TypeError
        ``elements`` is not a group batch; ``times`` are not real numbers.
    ValueError
        ``times`` not 1-D, of another length than ``elements``, NaN or
        infinite, or not strictly increasing (naming the first offending
        index); ``elements`` not 1-D or fewer than 2 key frames.

    Examples
    --------
    >>> import numpy as np, liekit
    >>> keys = liekit.SO3.rz([0.0, np.pi / 2, np.pi])
    >>> f = liekit.Interpolator([0.0, 1.0, 3.0], keys)
    >>> np.round(np.degrees(f([0.5, 1.0, 2.0]).magnitude()), 9)
    array([ 45.,  90., 135.])
    """

    __slots__ = ("_delta", "_dt", "_elements", "_params", "_times")
    # pickling at every protocol, read-only arrays kept read-only
    __getstate__ = slots_getstate
    __setstate__ = slots_setstate

    def __init__(self, times: ArrayLike, elements: _G) -> None:
        if not isinstance(elements, LieGroup):
            raise TypeError(
                f"elements must be a batch of group elements (SO2, SE2, SO3, SE3), "
                f"got {type(elements).__name__}"
            )
        if elements.ndim != 1:
            raise ValueError(
                f"elements must be a 1-D batch of key frames, got batch shape {elements.shape}"
            )
        n = elements.shape[0]
        if n < 2:
            raise ValueError(f"Interpolator needs at least 2 key frames, got {n}")
        t = as_float_array(times, "times", dtype=None)
        if t.ndim != 1:
            raise ValueError(f"times must be 1-D, got shape {t.shape}")
        if t.shape[0] != n:
            raise ValueError(f"got {t.shape[0]} times for {n} key frames")
        t = np.array(t, dtype=np.float64)  # a private copy
        dt = check_key_times(t)
        gid = type(elements)._gid
        q = elements.params
        # δᵢ = Log(Xᵢ⁻¹ Xᵢ₊₁) = Xᵢ₊₁ ⊖ Xᵢ, with a zero row for the last key
        # frame (reached with s = 0, so it is returned bit for bit)
        delta = np.zeros((n, elements.dof), dtype=q.dtype)
        delta[:-1] = _core.minus(gid, q[1:], q[:-1])
        self._times = freeze(t)
        self._dt = np.append(dt, 1.0)
        self._delta = delta
        self._params = q
        self._elements = elements

    @property
    def times(self) -> NDArray[np.float64]:
        """The key times, shape ``(N,)``, float64, read-only."""
        return self._times

    @property
    def elements(self) -> _G:
        """The key frames, a 1-D batch of length ``N``."""
        return self._elements

    def __call__(self, times: ArrayLike) -> _G:
        """The interpolated elements at ``times``.

        Parameters
        ----------
        times : array_like, any shape
            Query times in ``[times[0], times[-1]]`` (both included). A
            query equal to a key time returns that key frame bit for bit.

        Returns
        -------
        G
            Of batch shape ``np.shape(times)`` and the key frames' dtype.

        Raises
        ------
        ValueError
            A query outside the range, NaN or infinite (naming the first
            offending index and the range).
        TypeError
            ``times`` are not real numbers.
        """
        q = as_float_array(times, "times")
        if q.dtype != np.float64:
            q = q.astype(np.float64)
        t = self._times
        if q.size and not (q.min() >= t[0] and q.max() <= t[-1]):
            bad = ~((q >= t[0]) & (q <= t[-1]))  # NaN counts as outside
            idx = np.unravel_index(int(np.argmax(bad)), q.shape) if q.ndim else ()
            at = f" at index {tuple(int(i) for i in idx)}" if idx else ""
            raise ValueError(
                f"query time{at} ({q[idx]}) is outside the range [{t[0]}, {t[-1]}] "
                "of the key times (both included)"
            )
        i = np.searchsorted(t, q, side="right") - 1
        p = self._params
        s = np.asarray((q - t[i]) / self._dt[i], dtype=p.dtype)
        cls: Any = type(self._elements)
        out: _G = wrap(cls, _core.interpolate(cls._gid, p[i], self._delta[i], s, True))
        return out

    def __repr__(self) -> str:
        g = type(self._elements).__name__
        t = self._times
        return f"Interpolator({g}, {t.shape[0]} key frames, times [{t[0]}, {t[-1]}])"
