"""``liekit.scipy.Rotation``: scipy's ``Rotation`` over :class:`liekit.SO3`.

(Skeleton: the owner of this file replaces it; ``_wrap`` and ``_g`` are the
interface the other ``liekit.scipy`` modules use.)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._so3 import SO3


class Rotation:
    """Rotations in 3 dimensions, with the API of ``scipy.spatial.transform.Rotation``."""

    __slots__ = ("_g",)
    _g: SO3

    def __init__(
        self, quat: Any, normalize: bool = True, copy: bool = True, scalar_first: bool = False
    ) -> None:
        self._g = SO3.from_quat(np.asarray(quat, dtype=np.float64), scalar_first=scalar_first)

    @classmethod
    def _wrap(cls, g: SO3) -> Rotation:
        """A Rotation around the liekit element ``g`` (float64, any batch shape), no copy."""
        r = object.__new__(cls)
        r._g = g
        return r

    @classmethod
    def from_quat(cls, quat: Any, *, scalar_first: bool = False) -> Rotation:
        return cls(quat, scalar_first=scalar_first)

    def as_quat(self, canonical: bool = False, *, scalar_first: bool = False) -> np.ndarray:
        return self._g.as_quat(canonical=canonical, scalar_first=scalar_first)

    @property
    def single(self) -> bool:
        return self._g.shape == ()

    @property
    def shape(self) -> tuple[int, ...]:
        return self._g.shape
