"""SO(2): batches of planar rotations, stored as ``[cos θ, sin θ]``.

Formulas live in ``crates/liekit/src/so2.rs``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import numpy as np

from . import _core
from ._base import LieGroup, call, wrap
from ._common import as_float_array, check_dtype, make_rng, normalize_shape

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, DTypeLike
    from typing_extensions import Self

    from ._base import _FloatArray, _RngLike, _ShapeLike

__all__ = ["SO2"]


class SO2(LieGroup, group="SO2"):
    """A batch of rotations of the plane, of any batch shape.

    Parameters ``[cos θ, sin θ]`` (shape ``shape + (2,)``); tangent ``[θ]``
    (shape ``(..., 1)``); acts on points ``(..., 2)``. Same batch, dtype and
    broadcasting rules as :class:`liekit.SO3`.

    * ``exp([θ]) = [cos θ, sin θ]``; ``log`` returns ``θ ∈ (−π, π]``.
    * composition is the complex product, renormalized by one Newton step.
    * ``hat([θ]) = [[0, −θ], [θ, 0]]``.
    * ``from_matrix`` projects onto the nearest rotation: angle
      ``atan2(m₁₀ − m₀₁, m₀₀ + m₁₁)``.

    >>> import numpy as np, liekit
    >>> r = liekit.SO2.from_angle(np.pi / 2)
    >>> np.round(r.act([1.0, 0.0]), 12)
    array([0., 1.])
    """

    __slots__ = ()
    _identity_params = (1.0, 0.0)

    @classmethod
    def from_angle(cls, theta: ArrayLike, degrees: bool = False) -> Self:
        """Rotations by ``theta`` (any shape ``(...)``; radians unless ``degrees``)."""
        theta = as_float_array(theta, "angles")
        if degrees:
            theta = np.deg2rad(theta)
        tangent = cast("_FloatArray", theta)[..., None]
        try:
            return wrap(cls, call(lambda v: _core.exp(cls._gid, v), "angles", tangent))
        except ValueError as e:  # the kernel names its input "tangent vector"
            err = ValueError(str(e).replace("tangent vector", "angle", 1))
        # raised outside the handler: not chained to the kernel's error
        raise err

    def as_angle(self, degrees: bool = False) -> np.floating[Any] | _FloatArray:
        """Angles in ``(−π, π]``, shape ``(...)`` (a NumPy scalar for one element)."""
        a = _core.log(self._gid, self._q)[..., 0]
        if degrees:
            a = np.rad2deg(a)
        return a[()] if a.ndim == 0 else a

    @classmethod
    def random(
        cls, shape: _ShapeLike = (), rng: _RngLike = None, dtype: DTypeLike = np.float64
    ) -> Self:
        """Rotations with angles uniform in ``[−π, π)`` (the Haar measure)."""
        shape = normalize_shape(shape)
        dt = check_dtype(dtype)
        theta = make_rng(rng).uniform(-np.pi, np.pi, size=shape + (1,))
        return wrap(cls, _core.exp(cls._gid, np.ascontiguousarray(theta, dtype=dt)))
