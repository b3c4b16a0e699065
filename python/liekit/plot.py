"""Plots of trajectory evaluations (matplotlib, an optional extra: ``liekit[plot]``).

Shared by every command that draws (``liekit eval ... --plot``). matplotlib is
imported inside the functions, never when liekit is imported; without it they
raise ``ImportError`` naming the extra. :func:`save_evaluation` draws on a
``matplotlib.figure.Figure`` with the Agg canvas, so it neither needs a display
nor changes pyplot's backend.

* :func:`trajectories`: the reference as a gray line, the estimate as a line
  colored by its per-pose error (with a colorbar), projected on a plane;
* :func:`errors_over_time`: the errors against time with their rmse, mean and
  median as horizontal lines;
* :func:`save_evaluation`: both panels for an APE/RPE result, saved to a file.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["trajectories", "errors_over_time", "save_evaluation"]

_MISSING = "liekit.plot needs matplotlib: python3 -m pip install 'liekit[plot]'"
_PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2), "yx": (1, 0), "zx": (2, 0), "zy": (2, 1)}


def _matplotlib() -> Any:
    """The ``matplotlib`` module, or ImportError naming the ``plot`` extra."""
    try:
        import matplotlib
        import matplotlib.collections
        import matplotlib.colors
        import matplotlib.figure
    except ImportError:
        raise ImportError(_MISSING) from None
    return matplotlib


def _plane(plane: str, dim: int) -> tuple[int, int]:
    """Column indices of ``plane`` in ``dim``-D positions."""
    if not isinstance(plane, str):
        raise TypeError(f"plane must be a string, got {type(plane).__name__}")
    axes = _PLANES.get(plane)
    if axes is None or max(axes) >= dim:
        choices = [p for p, a in _PLANES.items() if max(a) < dim]
        raise ValueError(f"unknown plane {plane!r} for {dim}-D positions; choose from {choices}")
    return axes


def _per_pose(est: Any, errors: Any, timestamps: Any) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the estimate's poses the ``errors`` belong to, and the errors.

    ``len(errors) == len(est)`` (APE): every pose. Otherwise (RPE) ``timestamps``
    (the result's) locate the poses in ``est.timestamps``.
    """
    e = np.asarray(errors, dtype=np.float64).reshape(-1)
    if timestamps is None:
        if len(e) != len(est):
            raise ValueError(
                f"got {len(e)} errors for {len(est)} poses; pass the errors' timestamps"
            )
        return np.arange(len(e)), e
    t = np.asarray(timestamps, dtype=np.float64).reshape(-1)
    if len(t) != len(e):
        raise ValueError(f"got {len(t)} timestamps for {len(e)} errors")
    idx = np.searchsorted(est.timestamps, t)
    ok = (idx < len(est)) & (est.timestamps[np.minimum(idx, len(est) - 1)] == t)
    if not ok.all():
        i = int(np.argmin(ok))
        raise ValueError(f"timestamps[{i}] = {float(t[i])!r} is not a timestamp of the estimate")
    return idx, e


def trajectories(
    ax: Any,
    ref: Any,
    est: Any,
    errors: Any = None,
    plane: str = "xy",
    *,
    timestamps: Any = None,
    label: str = "error",
) -> Any:
    """Draws ``ref`` (gray line) and ``est`` on ``ax``, projected on ``plane``.

    With ``errors``, the estimate is a line whose segment from pose i to pose i+1
    has the color of the error of pose i+1 (``viridis``), with a colorbar; for
    errors of only some poses (RPE: ``errors`` (m,) with the result's
    ``timestamps`` (m,)) those poses are colored dots on a thin line.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    ref, est : Trajectory
        Positions ``(n, 3)`` (SE3) or ``(n, 2)`` (SE2; only ``plane="xy"``).
    errors : array_like, shape (n,) or (m,), optional
    plane : {"xy", "xz", "yz", "yx", "zx", "zy"}
        The position coordinates on the horizontal and vertical axes.
    timestamps : array_like, shape (m,), optional
        The timestamps of the poses the errors belong to, if not all of them.
    label : str
        Label of the colorbar.

    Returns
    -------
    The colored artist (LineCollection or PathCollection), or the estimate's
    line without ``errors``.
    """
    mpl = _matplotlib()
    p_ref = np.asarray(ref.positions, dtype=np.float64)
    p_est = np.asarray(est.positions, dtype=np.float64)
    i, j = _plane(plane, p_est.shape[1])
    ax.plot(p_ref[:, i], p_ref[:, j], color="0.55", lw=1.2, label="reference")
    ax.set_xlabel(f"{plane[0]} (m)")
    ax.set_ylabel(f"{plane[1]} (m)")
    ax.set_aspect("equal", adjustable="datalim")
    if errors is None:
        (line,) = ax.plot(p_est[:, i], p_est[:, j], color="C0", lw=1.2, label="estimate")
        ax.legend(loc="best")
        return line
    idx, e = _per_pose(est, errors, timestamps)
    norm = mpl.colors.Normalize(vmin=float(e.min()), vmax=float(e.max()))
    if len(idx) == len(p_est) and len(p_est) > 1:
        xy = p_est[:, [i, j]]
        segments = np.stack([xy[:-1], xy[1:]], axis=1)
        art = mpl.collections.LineCollection(segments, cmap="viridis", norm=norm, lw=2)
        art.set_array(e[1:])
        ax.add_collection(art)
        ax.autoscale_view()
    else:
        ax.plot(p_est[:, i], p_est[:, j], color="0.8", lw=0.8)
        art = ax.scatter(p_est[idx, i], p_est[idx, j], c=e, cmap="viridis", norm=norm, s=8)
    ax.figure.colorbar(art, ax=ax, label=label)
    return art


def errors_over_time(
    ax: Any, timestamps: Any, errors: Any, stats: Any = None, label: str = "error"
) -> Any:
    """Draws ``errors`` against ``timestamps - timestamps[0]`` on ``ax``, with the
    ``rmse``, ``mean`` and ``median`` of ``stats`` (a dict) as horizontal lines.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    timestamps, errors : array_like, shape (m,)
    stats : dict, optional
        Keys ``rmse``, ``mean``, ``median`` (those present are drawn).
    label : str
        The y-axis label (e.g. ``"APE (m)"``).

    Returns
    -------
    The error line.
    """
    _matplotlib()
    t = np.asarray(timestamps, dtype=np.float64).reshape(-1)
    e = np.asarray(errors, dtype=np.float64).reshape(-1)
    if len(t) != len(e):
        raise ValueError(f"got {len(t)} timestamps for {len(e)} errors")
    t0 = t[0] if len(t) else 0.0
    (line,) = ax.plot(t - t0, e, color="C0", lw=1, label=label)
    for k, (name, style) in enumerate((("rmse", "-"), ("mean", "--"), ("median", ":"))):
        if stats is not None and name in stats:
            ax.axhline(float(stats[name]), color=f"C{k + 1}", ls=style, lw=1, label=name)
    ax.set_xlabel("t - t0 (s)")
    ax.set_ylabel(label)
    ax.legend(loc="best")
    return line


def save_evaluation(path: Any, ref: Any, est: Any, result: Any, plane: str = "xy") -> None:
    """Saves a two-panel figure of an APE/RPE ``result`` to ``path`` (any format
    matplotlib writes, from the suffix; PNG for ``.png``).

    Left: :func:`trajectories` with the estimate colored by ``result.errors``;
    right: :func:`errors_over_time` with the statistics. ``ref`` and ``est`` are
    the associated (and aligned) trajectories the result was computed on.
    """
    mpl = _matplotlib()
    name = f"{str(getattr(result, 'metric', 'error')).upper()} ({result.relation})"
    fig = mpl.figure.Figure(figsize=(11, 4.8), layout="constrained")
    left, right = fig.subplots(1, 2)
    ts = None if len(result.errors) == len(est) else result.timestamps
    trajectories(left, ref, est, result.errors, plane=plane, timestamps=ts, label=name)
    left.set_title("trajectories")
    errors_over_time(right, result.timestamps, result.errors, result.stats, label=name)
    right.set_title(name)
    fig.savefig(path, dpi=100)


# ---------------------------------------------------------------------------
# Pose graphs (``liekit pgo ... --plot``)

__all__ += ["pose_graph", "save_pose_graph"]


def pose_graph(ax: Any, before: Any, after: Any, plane: str = "xy") -> Any:
    """Draws the positions of a pose graph's vertices before (gray) and after
    (blue) optimization on ``ax``, each as a line through the vertices in index
    order (the odometry chain of the benchmark files), projected on ``plane``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    before, after : SE2 or SE3 batch, shape (n,)
        The elements before and after; positions ``(n, 2)`` or ``(n, 3)``.
    plane : {"xy", "xz", "yz", "yx", "zx", "zy"}

    Returns
    -------
    The line of ``after``.
    """
    _matplotlib()
    p0 = np.asarray(before.translation(), dtype=np.float64).reshape(-1, before.point_dim)
    p1 = np.asarray(after.translation(), dtype=np.float64).reshape(-1, after.point_dim)
    i, j = _plane(plane, p1.shape[1])
    ax.plot(p0[:, i], p0[:, j], color="0.6", lw=0.8, label="initial guess")
    (line,) = ax.plot(p1[:, i], p1[:, j], color="C0", lw=1.0, label="optimized")
    ax.set_xlabel(f"{plane[0]} (m)")
    ax.set_ylabel(f"{plane[1]} (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")
    return line


def save_pose_graph(path: Any, before: Any, after: Any, plane: str = "xy", title: str = "") -> None:
    """Saves :func:`pose_graph` of ``before`` and ``after`` to ``path`` (the
    format from the suffix), drawn with the Agg canvas (no display needed)."""
    mpl = _matplotlib()
    fig = mpl.figure.Figure(figsize=(7, 6), layout="constrained")
    ax = fig.subplots()
    pose_graph(ax, before, after, plane=plane)
    if title:
        ax.set_title(title)
    fig.savefig(path, dpi=100)
