"""SE(3): batches of rigid motions, stored ``[qx, qy, qz, qw, tx, ty, tz]``.

Formulas live in ``crates/liekit/src/se3.rs`` (on ``so3.rs``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._base import SEBase
from ._so3 import SO3

if TYPE_CHECKING:
    from numpy.typing import ArrayLike
    from typing_extensions import Self

__all__ = ["SE3"]


class SE3(SEBase, group="SE3"):
    """A batch of rigid motions of 3-space, of any batch shape.

    Parameters ``[qx, qy, qz, qw, tx, ty, tz]`` (a unit quaternion, scalar last,
    and a translation; shape ``shape + (7,)``); tangent ``τ = [ρ, φ]``
    (translation part first, as Sophus, manif and jaxlie); acts on points
    ``(..., 3)`` as ``R p + t``; matrices are 4×4 homogeneous. Frames: name a
    transform ``T_world_body``, then ``p_world = T_world_body.act(p_body)``.
    Same batch, dtype and broadcasting rules as :class:`liekit.SO3`.

    * ``exp``: ``R = Exp(φ)``, ``t = V(φ) ρ``, ``V = I + B[φ]× + C[φ]×²`` with
      ``B = (1 − cos θ)/θ²``, ``C = (θ − sin θ)/θ³`` (Solà et al. 2018,
      App. D). ``C`` cancels catastrophically up to θ ≈ 1 in closed form;
      liekit uses a 14-term series up to θ = 2.5, and ``B = ½ sinc²(θ/2)``.
    * ``log``: ``φ = Log(R)``, ``ρ = V⁻¹ t``, ``V⁻¹ = I − ½[φ]× + D[φ]×²``,
      ``D = (1 − (θ/2)cot(θ/2))/θ²``, evaluated without cancellation.

    >>> import numpy as np, liekit
    >>> T = liekit.SE3.from_rotation_translation(liekit.SO3.rz(np.pi / 2), [1.0, 0.0, 0.0])
    >>> np.round(T.act([1.0, 0.0, 0.0]), 12)
    array([1., 1., 0.])
    """

    __slots__ = ()
    _rotation = SO3
    _identity_params = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)

    if TYPE_CHECKING:  # SEBase's methods, with the rotation type of SE(3)

        @classmethod
        def from_rotation_translation(cls, rotation: SO3, translation: ArrayLike) -> Self: ...
        def rotation(self) -> SO3: ...
