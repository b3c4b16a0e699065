"""How errors are measured: in units of the input dtype's eps, against the
unrounded mpmath reference.

Every measure is a norm-wise relative error ``‖x − ref‖ / ‖ref‖`` (2-norm,
Frobenius for matrices) with ``ref`` at full precision and ``x`` converted
exactly: the difference is taken in mpmath, *not* against the reference
rounded to the dtype, so a correctly rounded result shows its true error of up
to 0.5 eps per component instead of 0, and nothing is hidden by a second
rounding. The variants below only say which parts are measured separately
(rotation and translation, ``ρ`` and ``φ``, matrix blocks) and, where an
output is a sum that can cancel, what its denominator is floored by (the size
of the terms: :func:`tscale`). These definitions are those the bounds of
``docs/accuracy.md`` and of the tests were set with; do not change one without
re-deriving the bounds that depend on it.
"""

from __future__ import annotations

import mpmath
import numpy as np
from mpmath import mp, mpf

from .reference import DPS, norm

EPS64 = float(np.finfo(np.float64).eps)  # 2**-52
EPS32 = float(np.finfo(np.float32).eps)  # 2**-23

ZERO_BLOCK_DIGITS = 28
"""A block of a reference matrix whose norm is below ``10^-ZERO_BLOCK_DIGITS``
times the whole matrix's is taken as zero by :func:`err_blocks` (measured
relative to the whole matrix). The reference's exact zeros are exactly 0; this
only has to separate them from genuinely non-zero blocks, and its value is the
one the report's bounds were set with (``DPS − 4`` of the former 32-digit
reference), kept fixed rather than tied to :data:`DPS`."""

__all__ = [
    "EPS32",
    "EPS64",
    "ZERO_BLOCK_DIGITS",
    "abs_product_block",
    "either_tol",
    "eps_of",
    "err_blocks",
    "err_jac",
    "err_params",
    "err_quat",
    "err_tangent",
    "flat",
    "rel_err",
    "rel_err_batch",
    "tscale",
]


def eps_of(dtype) -> float:
    """Machine epsilon of float64 or float32."""
    return float(np.finfo(dtype).eps)


def flat(ref) -> list:
    """An mp scalar, vector or matrix (nested lists) as a flat list."""
    if isinstance(ref, mpf):
        return [ref]
    if ref and isinstance(ref[0], list):
        return [v for r in ref for v in r]
    return list(ref)


def _exact(x) -> list:
    """The exact ``mpf`` values of a float array (any shape, flattened)."""
    return [mpf(float(v)) for v in np.asarray(x, dtype=np.float64).ravel()]


def rel_err(x, ref, eps: float, floor=None) -> float:
    """``‖x − ref‖ / max(‖ref‖, floor)`` in units of ``eps``.

    ``x``: a float array (any shape; converted exactly); ``ref``: an mp scalar,
    vector or matrix at full precision. ``floor`` (optional): the size of the
    terms a difference was computed from (see :func:`tscale`); without it this
    is the plain norm-wise relative error. A zero denominator gives 0 if ``x``
    is exactly the reference and ``inf`` otherwise.
    """
    with mp.workdps(max(DPS, mp.dps)):
        r = flat(ref)
        xs = _exact(x)
        if len(xs) != len(r):
            raise ValueError(f"size mismatch: {len(xs)} vs {len(r)}")
        num = norm([a - b for a, b in zip(xs, r, strict=True)])
        den = norm(r) if floor is None else max(norm(r), mpf(floor))
        if den == 0:
            return 0.0 if num == 0 else float("inf")
        return float(num / den / mpf(eps))


def err_quat(x, ref, eps: float) -> float:
    """:func:`rel_err` of a quaternion against whichever of ``±ref`` is nearer
    (``q`` and ``−q`` are the same rotation)."""
    with mp.workdps(max(DPS, mp.dps)):
        r = flat(ref)
        return min(rel_err(x, r, eps), rel_err(x, [-v for v in r], eps))


def rel_err_batch(xs, refs, eps: float, either_sign=None) -> np.ndarray:
    """:func:`rel_err` over a batch: ``xs`` of shape ``(N, ...)``, ``refs`` a
    list of N references. ``either_sign`` (a bool mask or ``True``) allows
    ``−ref`` as well for the selected elements (:func:`err_quat`)."""
    xs = np.asarray(xs)
    n = len(refs)
    if either_sign is None or either_sign is False:
        mask = np.zeros(n, dtype=bool)
    elif either_sign is True:
        mask = np.ones(n, dtype=bool)
    else:
        mask = np.asarray(either_sign, dtype=bool)
    out = np.empty(n)
    for i in range(n):
        out[i] = err_quat(xs[i], refs[i], eps) if mask[i] else rel_err(xs[i], refs[i], eps)
    return out


def tscale(*parts) -> mpf:
    """The 2-norm of the stacked vectors ``parts`` (e.g. the translations
    ``t₁``, ``t₂`` of ``t₁ + R t₂``): the size of the terms of a sum. An error
    relative to ``max(‖result‖, tscale)`` is the norm-wise relative error
    unless the terms cancel (the angle between them above 90°)."""
    with mp.workdps(max(DPS, mp.dps)):
        return norm([v for p in parts if p is not None for v in p])


def err_params(g, x, e, eps, tfloor=None) -> float:
    """An element's parameters: the rotation part (quaternion: either sign)
    and the translation (relative to ``max(‖t‖, tfloor)``); the larger."""
    k = g.param_dim - (g.point_dim if g.has_t else 0)
    x = np.asarray(x)
    er = err_quat(x[:k], e.rot, eps) if k == 4 else rel_err(x[:k], e.rot, eps)
    if not g.has_t:
        return er
    return max(er, rel_err(x[k:], e.t, eps, tfloor))


def err_tangent(g, x, ref, eps, phi_floor=None, rho_floor=None) -> float:
    """A tangent ``[ρ, φ]``: ``ρ`` and ``φ`` each norm-wise relative (to
    ``max(size, floor)`` when a floor is given); the larger."""
    x = np.asarray(x)
    k = g.dof - g.rot_dof
    ephi = rel_err(x[k:], ref[k:], eps, phi_floor)
    return max(ephi, rel_err(x[:k], ref[:k], eps, rho_floor)) if k else ephi


def _splits(g, what: str):
    """Row and column block boundaries of a matrix output."""
    n, d = g.dof, g.point_dim
    tdof = [0, n - g.rot_dof, n] if g.has_t else [0, n]
    mat = [0, d, d + 1] if g.has_t else [0, d]
    return {
        "jac": (tdof, tdof),
        "mat": (mat, mat),
        "actx": ([0, d], tdof),
        "actp": ([0, d], [0, d]),
    }[what]


def err_blocks(x, ref, eps, rows, cols, floors=None) -> float:
    """Per-block norm-wise relative error of a matrix (blocks split at
    ``rows`` × ``cols``), the largest over the blocks. A block that is zero in
    the reference (:data:`ZERO_BLOCK_DIGITS`) is measured relative to the whole
    matrix; ``floors`` maps a block ``(i, j)`` to a floor of its denominator
    (see :func:`tscale`)."""
    x = np.asarray(x, dtype=np.float64)
    floors = floors or {}
    with mp.workdps(max(DPS, mp.dps)):
        whole = norm(flat(ref))
        worst = mpf(0)
        for bi, (r0, r1) in enumerate(zip(rows[:-1], rows[1:], strict=True)):
            for bj, (c0, c1) in enumerate(zip(cols[:-1], cols[1:], strict=True)):
                rb = [ref[i][c0:c1] for i in range(r0, r1)]
                xb = x[r0:r1, c0:c1]
                nb = norm(flat(rb))
                d = norm([a - b for a, b in zip(_exact(xb), flat(rb), strict=True)])
                if (bi, bj) in floors:
                    den = max(nb, mpf(floors[(bi, bj)]))
                elif nb > whole * mpf(10) ** -ZERO_BLOCK_DIGITS:
                    den = nb
                else:
                    den = whole
                e = d / den if den else (mpf(0) if d == 0 else mpf("inf"))
                worst = max(worst, e)
        return float(worst / mpf(eps))


def err_jac(g, x, ref, eps, what="jac", tfloor=None) -> float:
    """Per-block error of a Jacobian, adjoint or matrix; ``tfloor`` floors the
    denominator of SE(n)'s translation-coupled block (top right of a
    Jacobian), for Jacobians of differences of elements."""
    rows, cols = _splits(g, what)
    floors = {(0, 1): tfloor} if (tfloor is not None and g.has_t) else None
    return err_blocks(x, ref, eps, rows, cols, floors)


def abs_product_block(g, a, b) -> mpf:
    """The norm of the translation-coupled (top-right) block of ``|A| |B|``
    (entrywise absolute values): the size of the terms that block of the
    product ``A B`` is summed from, and the scale of the classical error bound
    ``|fl(AB) − AB| ≤ γₙ |A| |B|``. For SO(n) (one block) 0."""
    if not g.has_t:
        return mpf(0)
    with mp.workdps(max(DPS, mp.dps)):
        k = g.dof - g.rot_dof
        n = g.dof
        blk = [
            mpmath.fsum(abs(a[i][m]) * abs(b[m][j]) for m in range(n))
            for i in range(k)
            for j in range(k, n)
        ]
        return norm(blk)


def either_tol(eps) -> float:
    """Quaternion ``|w|`` below which a rotation is within rounding of π: both
    signs of its logarithm are then correct answers for a float result."""
    return 4 * eps
