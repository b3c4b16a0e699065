"""``liekit.scipy.RigidTransform``: scipy's ``RigidTransform`` over :class:`liekit.SE3`.

(Skeleton: the owner of this file replaces it; ``_wrap`` and ``_g`` are the
interface the other ``liekit.scipy`` modules use.)
"""

from __future__ import annotations

from .._se3 import SE3


class RigidTransform:
    """Rigid transforms in 3 dimensions, with the API of scipy's ``RigidTransform``."""

    __slots__ = ("_g",)
    _g: SE3

    @classmethod
    def _wrap(cls, g: SE3) -> RigidTransform:
        """A RigidTransform around the liekit element ``g`` (float64), no copy."""
        t = object.__new__(cls)
        t._g = g
        return t
