"""``liekit.scipy.Slerp``: scipy's ``Slerp`` over :class:`liekit.Interpolator`.

(Skeleton: the owner of this file replaces it.)
"""

from __future__ import annotations


class Slerp:
    """Spherical linear interpolation of rotations, with the API of scipy's ``Slerp``."""
