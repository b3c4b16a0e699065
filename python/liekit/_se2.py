"""SE(2): batches of planar rigid motions, stored ``[cos θ, sin θ, tx, ty]``.

Formulas live in ``crates/liekit/src/se2.rs`` (on ``so2.rs``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import _core
from ._base import SEBase
from ._common import (
    as_float_array,
    check_finite,
    result_dtype,
)
from ._so2 import SO2

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from typing_extensions import Self

    from ._base import _FloatArray

__all__ = ["SE2"]


class SE2(SEBase, group="SE2"):
    """A batch of rigid motions of the plane, of any batch shape.

    Parameters ``[cos θ, sin θ, tx, ty]`` (shape ``shape + (4,)``); tangent
    ``[ρx, ρy, θ]`` (translation part first); acts on points ``(..., 2)`` as
    ``R p + t``; matrices are 3×3 homogeneous. Same batch, dtype and
    broadcasting rules as :class:`liekit.SO3`.

    * ``exp``: ``R = Exp(θ)``, ``t = V ρ``, ``V = [[A, −B], [B, A]]``,
      ``A = sin θ/θ``, ``B = (1 − cos θ)/θ`` (Solà et al. 2018, App. C).
    * ``log``: ``θ = atan2(s, c)``, ``ρ = V⁻¹ t``, ``V⁻¹ = [[α, β], [−β, α]]``,
      ``α = (θ/2) cot(θ/2)``, ``β = θ/2``.

    >>> import numpy as np, liekit
    >>> x = liekit.SE2.from_xy_theta(1.0, 2.0, np.pi / 2)
    >>> np.round(x.act([1.0, 0.0]), 12)
    array([1., 3.])
    """

    __slots__ = ()
    _rotation = SO2
    _identity_params = (1.0, 0.0, 0.0, 0.0)

    if TYPE_CHECKING:  # SEBase's methods, with the rotation type of SE(2)

        @classmethod
        def from_rotation_translation(cls, rotation: SO2, translation: ArrayLike) -> Self: ...
        def rotation(self) -> SO2: ...

    @classmethod
    def from_xy_theta(cls, x: ArrayLike, y: ArrayLike, theta: ArrayLike) -> Self:
        """Motions from ``x``, ``y`` and the angle ``theta`` (radians), broadcast."""
        x, y, theta = (as_float_array(a, n) for a, n in ((x, "x"), (y, "y"), (theta, "theta")))
        dt = result_dtype(x.dtype, y.dtype, theta.dtype)
        try:
            x, y, theta = np.broadcast_arrays(x, y, theta)
        except ValueError:
            raise ValueError(
                f"shapes {x.shape}, {y.shape} and {theta.shape} of x, y and theta "
                "do not broadcast together"
            ) from None
        # name the argument that is not finite (before any kernel raises)
        for a, n in ((x, "x"), (y, "y"), (theta, "theta")):
            check_finite(a, n, 0)
        z = SO2.from_angle(theta.astype(dt)).params
        p = np.concatenate([z, np.stack([x, y], axis=-1).astype(dt)], axis=-1)
        return cls.from_params(p)

    def as_xy_theta(self) -> _FloatArray:
        """``[x, y, θ]`` per element, shape ``(..., 3)``, θ in ``(−π, π]``."""
        out = np.empty(self.shape + (3,), dtype=self.dtype)
        out[..., :2] = self._q[..., 2:]
        out[..., 2] = _core.log(SO2._gid, np.ascontiguousarray(self._q[..., :2]))[..., 0]
        return out
