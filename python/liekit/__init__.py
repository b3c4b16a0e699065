"""liekit: rotations and rigid motions as Lie groups.

Exact at every singular point, batched, float32 and float64, with a NumPy API
over a Rust core. Conventions (see ``docs/conventions.md``): active rotations,
Hamilton quaternions stored ``[x, y, z, w]`` (``scalar_first=`` everywhere),
scipy's Euler-angle rules, principal-value logarithms.

>>> import liekit
>>> r = liekit.SO3.from_euler("xyz", [10, 20, 30], degrees=True)
>>> r.shape
()
"""

from typing import TYPE_CHECKING, Any

from ._base import LieGroup
from ._bspline import LieBSpline
from ._core import get_num_threads, set_num_threads
from ._interp import Interpolator
from ._mean import MeanInfo
from ._rotation_spline import RotationSpline
from ._se2 import SE2
from ._se3 import SE3
from ._so2 import SO2
from ._so3 import SO3, GimbalLockWarning

__version__ = "0.1.0"

if TYPE_CHECKING:
    from . import trajectory as trajectory
    from .trajectory import Trajectory


def __getattr__(name: str) -> Any:
    """``liekit.trajectory`` and ``liekit.Trajectory`` on first use (PEP 562):
    importing liekit does not load the trajectory package (~10 ms)."""
    if name in ("trajectory", "Trajectory"):
        import importlib

        mod = importlib.import_module(".trajectory", __name__)
        return mod if name == "trajectory" else mod.Trajectory
    raise AttributeError(f"module 'liekit' has no attribute {name!r}")


__all__ = [
    "SO2",
    "SE2",
    "SO3",
    "SE3",
    "LieGroup",
    "Interpolator",
    "MeanInfo",
    "LieBSpline",
    "GimbalLockWarning",
    "RotationSpline",
    "Trajectory",
    "get_num_threads",
    "set_num_threads",
    "__version__",
]
