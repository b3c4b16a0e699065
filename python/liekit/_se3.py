"""SE(3): batches of rigid motions, stored ``[qx, qy, qz, qw, tx, ty, tz]``.

Formulas live in ``crates/liekit/src/se3.rs`` (on ``so3.rs``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ._base import SEBase, _is_scipy, _scipy_transform, wrap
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

    # ------------------------------------------------- scipy conversions
    # (interop: scipy is imported lazily, only by ``to_scipy``)

    @classmethod
    def from_scipy(cls, transform: Any) -> Self:
        """Rigid motions from a ``scipy.spatial.transform.RigidTransform`` (or
        a :class:`liekit.scipy.RigidTransform`), of its batch shape, float64.

        Parameters
        ----------
        transform : scipy.spatial.transform.RigidTransform or liekit.scipy.RigidTransform
            A single transform or a stack of any shape (scipy is not imported).

        Returns
        -------
        SE3
            ``[q, t]`` from the rotation's stored quaternions (renormalized)
            and the translations, float64; a ``liekit.scipy.RigidTransform``
            is converted without a copy.

        Raises
        ------
        TypeError
            ``transform`` is neither.

        Examples
        --------
        >>> from scipy.spatial.transform import RigidTransform
        >>> import liekit
        >>> liekit.SE3.from_scipy(RigidTransform.from_translation([1.0, 2, 3])).translation()
        array([1., 2., 3.])
        """
        from .scipy import RigidTransform as _LkRigidTransform

        if isinstance(transform, _LkRigidTransform):
            out: Self = wrap(cls, transform._g._q)
            return out
        if _is_scipy(transform, "RigidTransform"):
            q = transform.rotation.as_quat()
            t = np.asarray(transform.translation, dtype=np.float64)
            return cls.from_params(np.concatenate([q, t], axis=-1))
        raise TypeError(
            "SE3.from_scipy takes a scipy.spatial.transform.RigidTransform or a "
            "liekit.scipy.RigidTransform, got "
            f"{type(transform).__module__}.{type(transform).__name__}"
        )

    def to_scipy(self) -> Any:
        """The same rigid motions as a ``scipy.spatial.transform.RigidTransform``.

        Returns
        -------
        scipy.spatial.transform.RigidTransform
            Of this batch shape (single for shape ``()``), float64, built from
            the components (``from_components(t, Rotation.from_quat(q))``).
            scipy stores 4×4 matrices, so ``SE3.from_scipy(T.to_scipy())``
            equals ``T`` to rounding (a few eps), its quaternion sign
            possibly flipped (the same rotation).

        Raises
        ------
        ImportError
            scipy is not installed (``pip install liekit[scipy]``).
        """
        sst = _scipy_transform("SE3.to_scipy")
        p = np.array(self._q, dtype=np.float64)  # scipy's own copy
        rot = sst.Rotation.from_quat(p[..., :4])
        return sst.RigidTransform.from_components(p[..., 4:], rot)

    if TYPE_CHECKING:  # SEBase's methods, with the rotation type of SE(3)

        @classmethod
        def from_rotation_translation(cls, rotation: SO3, translation: ArrayLike) -> Self: ...
        def rotation(self) -> SO3: ...
