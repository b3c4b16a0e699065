"""Screening in a wider float type: the reference's formulas vectorized in
NumPy, to *rank* many random inputs by their error cheaply (test-only).

mpmath costs ~0.1 ms per element, too slow to look for the rare worst case
among 10^5 random inputs. The functions below evaluate the same exact formulas
as :mod:`liekit_ref.reference` vectorized in a wider NumPy type (float64 for
float32 input; x87 extended precision, 64-bit significand, for float64 input
where NumPy's ``longdouble`` has it): accurate to ~1/2000 of the input type's
eps, enough to rank inputs by their error. They never decide a bound: the tests
confirm the worst-ranked inputs against the mpmath reference.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "wide_angle",
    "wide_axis",
    "wide_dtype",
    "wide_exp_quat",
    "wide_log",
    "wide_matrix_to_quat",
    "wide_normalize",
    "wide_quat_to_matrix",
    "wide_rel_err",
]


def wide_dtype(dtype):
    """A float type with at least 11 more significand bits than ``dtype``, or
    None (float64 on platforms whose ``longdouble`` is plain double)."""
    if np.dtype(dtype) == np.float32:
        return np.float64
    if np.finfo(np.longdouble).nmant >= 63:
        return np.longdouble
    return None


def _wnorm(v, axis=-1):
    return np.sqrt((v * v).sum(axis))


def wide_exp_quat(w, wd) -> np.ndarray:
    """:func:`exp_quat_mp` in the wide type ``wd``, for ``w`` of shape ``(N, 3)``."""
    w = np.asarray(w).astype(wd)
    t = _wnorm(w)
    safe = np.where(t > 0, t, 1)
    s = np.where(t > 0, np.sin(safe / 2) / safe, 0.5)
    return np.concatenate([s[:, None] * w, np.cos(t / 2)[:, None]], axis=1)


def wide_normalize(q, wd) -> np.ndarray:
    q = np.asarray(q).astype(wd)
    return q / _wnorm(q)[:, None]


def wide_quat_to_matrix(q, wd) -> np.ndarray:
    """:func:`quat_to_matrix_mp` in ``wd``, for ``q`` of shape ``(N, 4)``."""
    x, y, z, w = wide_normalize(q, wd).T
    m = np.empty((len(x), 3, 3), dtype=wd)
    m[:, 0] = np.stack([w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)], 1)
    m[:, 1] = np.stack([2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)], 1)
    m[:, 2] = np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z], 1)
    return m


def wide_log(q, wd) -> np.ndarray:
    """:func:`log_mp` in ``wd``, for ``q`` of shape ``(N, 4)``."""
    q = wide_normalize(q, wd)
    q = q * np.where(q[:, 3:] < 0, -1, 1).astype(wd)
    n = _wnorm(q[:, :3])
    t = 2 * np.arctan2(n, q[:, 3])
    f = np.where(n > 0, t / np.where(n > 0, n, 1), 0)
    return f[:, None] * q[:, :3]


def wide_angle(q, wd) -> np.ndarray:
    q = np.asarray(q).astype(wd)
    return 2 * np.arctan2(_wnorm(q[:, :3]), np.abs(q[:, 3]))


def wide_axis(q, wd) -> np.ndarray:
    """``sign(w) v / ‖v‖`` in ``wd`` (rows with ``v = 0`` give NaN)."""
    q = np.asarray(q).astype(wd)
    v = q[:, :3] * np.where(q[:, 3:] < 0, -1, 1).astype(wd)
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / _wnorm(v)[:, None]


def _wide_inv_t(x) -> np.ndarray:
    """Batched ``X^{-T}`` by cofactors over the determinant."""
    c = np.empty_like(x)
    for i in range(3):
        for j in range(3):
            r = [k for k in range(3) if k != i]
            s = [k for k in range(3) if k != j]
            minor = x[:, r[0], s[0]] * x[:, r[1], s[1]] - x[:, r[0], s[1]] * x[:, r[1], s[0]]
            c[:, i, j] = minor if (i + j) % 2 == 0 else -minor
    det = (x[:, 0, :] * c[:, 0, :]).sum(1)
    return c / det[:, None, None]


def wide_matrix_to_quat(m, wd) -> np.ndarray:
    """:func:`matrix_to_quat_mp` in ``wd`` (Newton polar iteration, then the
    largest pivot), for ``m`` of shape ``(N, 3, 3)``. Its absolute accuracy is
    that of ``wd``: ranks well only where the rotation vector is not tiny."""
    x = np.asarray(m).astype(wd)
    tol = 16 * np.finfo(wd).eps
    for _ in range(60):
        nxt = (x + _wide_inv_t(x)) / 2
        change = np.abs(nxt - x).max()
        x = nxt
        if change <= tol:  # quadratic convergence: this step is already at rounding
            break
    d0, d1, d2 = x[:, 0, 0], x[:, 1, 1], x[:, 2, 2]
    piv = np.stack([1 + d0 - d1 - d2, 1 - d0 + d1 - d2, 1 - d0 - d1 + d2, 1 + d0 + d1 + d2], 1)
    xy, xz, yz = x[:, 0, 1] + x[:, 1, 0], x[:, 0, 2] + x[:, 2, 0], x[:, 1, 2] + x[:, 2, 1]
    xw, yw, zw = x[:, 2, 1] - x[:, 1, 2], x[:, 0, 2] - x[:, 2, 0], x[:, 1, 0] - x[:, 0, 1]
    cols = np.stack(
        [
            np.stack([piv[:, 0], xy, xz, xw], 1),
            np.stack([xy, piv[:, 1], yz, yw], 1),
            np.stack([xz, yz, piv[:, 2], zw], 1),
            np.stack([xw, yw, zw, piv[:, 3]], 1),
        ],
        1,
    )
    q = cols[np.arange(len(x)), piv.argmax(1)]
    q = q / _wnorm(q)[:, None]
    return q * np.where(q[:, 3:] < 0, -1, 1).astype(wd)


def wide_rel_err(x, r, eps: float, either_sign=False) -> np.ndarray:
    """Row-wise ``‖x − r‖ / ‖r‖ / eps`` over all but the first axis (0 where
    both are zero); ``either_sign`` (bool or mask) also tries ``−r``."""
    x = np.asarray(x).astype(r.dtype)
    axes = tuple(range(1, r.ndim))

    def one(rr):
        num = np.sqrt(((x - rr) ** 2).sum(axes))
        den = np.sqrt((rr**2).sum(axes))
        with np.errstate(invalid="ignore", divide="ignore"):
            e = num / den / eps
        return np.where(den > 0, e, np.where(num > 0, np.inf, 0.0))

    e = one(r)
    mask = np.broadcast_to(np.asarray(either_sign, dtype=bool), e.shape)
    if mask.any():
        e = np.where(mask, np.minimum(e, one(-r)), e)
    return e
