"""``liekit.scipy.RotationSpline``: scipy's ``RotationSpline`` over
:class:`liekit.RotationSpline`.

(Skeleton: the owner of this file replaces it.)
"""

from __future__ import annotations


class RotationSpline:
    """A cubic rotation spline, with the API of scipy's ``RotationSpline``."""
