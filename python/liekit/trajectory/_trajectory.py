"""The trajectory type: timestamps and a 1-D batch of poses."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .._common import check_finite, freeze, slots_getstate, slots_setstate
from .._se2 import SE2
from .._se3 import SE3

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

__all__ = ["Trajectory", "check_pair"]


class Trajectory:
    """Timestamped poses: ``timestamps`` ``(n,)`` (seconds, float64) and a
    1-D batch of ``n`` poses, ``SE3`` (3-D) or ``SE2`` (planar).

    Frames: pose ``i`` is ``T_world_body`` at ``timestamps[i]``, so
    ``positions`` (its translations) are the body's positions in the world
    frame, as in evo and the TUM/KITTI/EuRoC formats.

    Timestamps must be finite and non-decreasing (strictly increasing is
    not required: files with repeated stamps exist; association matches each
    estimate to at most one reference pose anyway). A trajectory without
    timestamps (KITTI) uses the pose indices ``0, 1, 2, …``.

    Parameters
    ----------
    timestamps : array_like, shape (n,)
        Seconds; converted to float64.
    poses : SE3 or SE2
        A 1-D batch of ``n`` poses (either dtype; kept as given).

    Raises
    ------
    TypeError
        ``poses`` is not an ``SE3`` or ``SE2``.
    ValueError
        ``poses`` is not 1-D; the lengths differ; a timestamp is NaN,
        infinite, or smaller than the one before it (naming its index).

    Examples
    --------
    >>> import numpy as np, liekit
    >>> traj = liekit.Trajectory(np.arange(3.0), liekit.SE3.identity(3))
    >>> len(traj), traj.positions.shape
    (3, (3, 3))
    """

    __slots__ = ("_t", "_poses")
    # pickling at every protocol, read-only arrays kept read-only
    __getstate__ = slots_getstate
    __setstate__ = slots_setstate

    def __init__(self, timestamps: ArrayLike, poses: SE3 | SE2) -> None:
        if not isinstance(poses, (SE3, SE2)):
            raise TypeError(f"poses must be an SE3 or SE2 batch, got {type(poses).__name__}")
        if poses.ndim != 1:
            raise ValueError(f"poses must be a 1-D batch, got batch shape {poses.shape}")
        try:
            t = np.array(timestamps, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError("timestamps must be real numbers") from None
        if t.ndim != 1:
            raise ValueError(f"timestamps must have shape (n,), got {t.shape}")
        if len(t) != len(poses):
            raise ValueError(f"got {len(t)} timestamps for {len(poses)} poses")
        check_finite(t[:, None], "timestamp", 1)
        if len(t) > 1:
            bad = np.flatnonzero(t[1:] < t[:-1])
            if bad.size:
                i = int(bad[0]) + 1
                raise ValueError(
                    f"timestamps must be non-decreasing: timestamps[{i}] = {float(t[i])!r} is "
                    f"smaller than timestamps[{i - 1}] = {float(t[i - 1])!r}"
                )
        self._t = freeze(t)
        self._poses = poses

    @classmethod
    def from_poses(cls, poses: SE3 | SE2) -> Trajectory:
        """A trajectory without timestamps: the pose indices ``0, 1, …``
        stand in for them (as evo does for KITTI files)."""
        n = len(poses) if isinstance(poses, (SE3, SE2)) and poses.ndim == 1 else 0
        return cls(np.arange(n, dtype=np.float64), poses)

    # ------------------------------------------------------------- contents

    @property
    def timestamps(self) -> NDArray[np.float64]:
        """Seconds, shape ``(n,)``, float64, read-only."""
        return self._t

    @property
    def poses(self) -> SE3 | SE2:
        """The poses ``T_world_body``, a 1-D ``SE3`` or ``SE2`` batch."""
        return self._poses

    @property
    def group(self) -> type[SE3] | type[SE2]:
        """``SE3`` or ``SE2``."""
        return type(self._poses)

    @property
    def positions(self) -> NDArray[np.floating[Any]]:
        """The translations ``(n, 3)`` (or ``(n, 2)``) of the poses."""
        return self._poses.translation()

    @property
    def num_poses(self) -> int:
        """``n``."""
        return len(self._t)

    def __len__(self) -> int:
        return len(self._t)

    def __getitem__(self, idx: Any) -> Trajectory:
        """The poses at ``idx`` (a slice, an index array or a boolean mask),
        as a trajectory; a single integer gives a one-pose trajectory."""
        if isinstance(idx, (int, np.integer)):
            i, n = int(idx), len(self._t)
            if not -n <= i < n:
                raise IndexError(f"index {i} is out of range for a trajectory of {n} poses")
            idx = slice(i % n, i % n + 1)
        t = self._t[idx]
        poses = self._poses[idx]
        out = Trajectory.__new__(Trajectory)
        out._t = freeze(np.ascontiguousarray(t))
        out._poses = poses
        if len(t) > 1 and np.any(t[1:] < t[:-1]):
            raise ValueError("the selected timestamps are not non-decreasing")
        return out

    @property
    def distances(self) -> NDArray[np.float64]:
        """Cumulative path length at each pose, shape ``(n,)`` (0 first):
        the sum of the Euclidean distances between consecutive positions."""
        p = np.asarray(self.positions, dtype=np.float64)
        d = np.zeros(len(p))
        if len(p) > 1:
            np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1), out=d[1:])
        return d

    @property
    def path_length(self) -> float:
        """Total length of the path through the positions."""
        d = self.distances
        return float(d[-1]) if len(d) else 0.0

    def transform(self, T: SE3 | SE2, right: bool = False) -> Trajectory:
        """``T ∘ X_i`` for every pose (``X_i ∘ T`` with ``right``), with the same
        timestamps: a change of world frame (or of body frame)."""
        if type(T) is not self.group:
            raise TypeError(f"T must be an {self.group.__name__}, got {type(T).__name__}")
        poses = self._poses @ T if right else T @ self._poses
        return Trajectory(self._t, poses)

    def __repr__(self) -> str:
        span = f"{self._t[0]:.6f}–{self._t[-1]:.6f} s" if len(self._t) else "empty"
        return (
            f"Trajectory({len(self)} {self.group.__name__} poses, {span}, "
            f"path length {self.path_length:.6g})"
        )


def check_pair(ref: Any, est: Any, associated: bool = True, action: str = "evaluate") -> None:
    """Checks two trajectories for an operation on both: each a
    :class:`Trajectory` (``TypeError``), of one group (``TypeError``) and, with
    ``associated``, of one length and not empty (``ValueError``: associate
    them first)."""
    for x, name in ((ref, "ref"), (est, "est")):
        if not isinstance(x, Trajectory):
            raise TypeError(f"{name} must be a Trajectory, got {type(x).__name__}")
    if ref.group is not est.group:
        raise TypeError(
            f"ref and est must hold the same group, got {ref.group.__name__} "
            f"and {est.group.__name__}"
        )
    if not associated:
        return
    if len(ref) != len(est):
        raise ValueError(
            f"ref and est must be associated (the same length), got {len(ref)} and "
            f"{len(est)} poses; see liekit.trajectory.associate"
        )
    if len(est) == 0:
        raise ValueError(f"cannot {action} empty trajectories")
