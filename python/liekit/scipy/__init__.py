"""A drop-in for :mod:`scipy.spatial.transform` over liekit's kernels.

Change one import and keep every result::

    # from scipy.spatial.transform import Rotation, RigidTransform, Slerp, RotationSpline
    from liekit.scipy import Rotation, RigidTransform, Slerp, RotationSpline

The classes have the public API and the semantics of scipy 1.17's (names,
arguments, defaults, return shapes and types, exception types); they are thin
wrappers around :class:`liekit.SO3` and :class:`liekit.SE3`. Where liekit is
stricter on purpose (NaN or infinite input, for one) or more exact than scipy,
``docs/scipy.md`` says so in a table. scipy itself is never imported here.
"""

from ._rigid_transform import RigidTransform
from ._rotation import Rotation
from ._rotation_spline import RotationSpline
from ._slerp import Slerp

__all__ = ["Rotation", "RigidTransform", "Slerp", "RotationSpline"]
