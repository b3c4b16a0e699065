"""The input families of the accuracy rows: every input set is a
deterministic function of (group, dtype, quick), seeded by name (test-only).

``quick=True`` is the thinned set the tests run (the same adversarial classes,
fewer of each); ``quick=False`` the full set of ``docs/accuracy.md``. The
families are described for readers in the report's "The input set" section.
"""

from __future__ import annotations

import functools
import zlib

import numpy as np

from liekit import SE2, SE3, SO2, SO3

from .reference import GROUPS

CLASSES = {"SO2": SO2, "SE2": SE2, "SO3": SO3, "SE3": SE3}
"""The liekit class of each group by name."""

_LOWER = [a + b + c for a in "xyz" for b in "xyz" for c in "xyz" if a != b != c]
EULER_SEQS = _LOWER + [s.upper() for s in _LOWER]
"""All 24 Euler conventions: 12 extrinsic (lower case), 12 intrinsic."""


def _seed(*parts) -> int:
    return zlib.crc32("/".join(map(str, parts)).encode())


# ---------------------------------------------------------------- inputs
#
# Every input set is a deterministic function of (group, dtype, quick).


def angles(dtype, quick: bool) -> np.ndarray:
    """Adversarial rotation angles: 0, 10^-k down to the smallest normal power
    of ten (1e-300 for float64, 1e-37 for float32), π − 10^-k (k = 1..15), π,
    both sides of every series threshold (ε^¼ and 2.5)."""
    f64 = np.dtype(dtype) == np.float64
    if quick:
        ks = [300, 200, 100, 20, 12, 8, 5, 4, 3, 2, 1] if f64 else [37, 30, 20, 8, 5, 3, 2, 1]
        near_pi = [np.pi - 10.0**-k for k in (1, 4, 8, 12, 15)]
        mid = [0.5, 1.0, 2.0]
    else:
        ks = range(300 if f64 else 37, 0, -1)
        near_pi = [np.pi - 10.0**-k for k in range(1, 16)]
        mid = [0.3, 0.5, 1.0, 1.5, 2.0, 2.4, 2.6, 3.0]
    q = 1.220703125e-4 if f64 else 1.8581364e-2  # ε^¼, liekit's short-series threshold
    thresholds = [q * (1 - 1e-6), q * (1 + 1e-6), 2.5 - 1e-9, 2.5 + 1e-9]
    a = [0.0] + [10.0**-k for k in ks] + mid + thresholds + near_pi + [np.pi]
    return np.unique(np.array(a).astype(dtype))


TRANS_SCALES = [10.0**k for k in range(-8, 9)]


def _unit(rng, n, d) -> np.ndarray:
    u = rng.standard_normal((n, d))
    return u / np.linalg.norm(u, axis=1, keepdims=True)


@functools.cache
def tangents(gname: str, dtype, quick: bool) -> np.ndarray:
    """Tangents ``[ρ, φ]``: each adversarial angle on a random axis (SO2/SE2: a
    random sign), ``ρ`` of a scale cycling through 1e-8 … 1e8; then random ones
    (angle uniform in [0, π], ``ρ`` log-uniform in [1e-8, 1e8])."""
    g = GROUPS[gname]
    rng = np.random.default_rng(_seed("tangents", gname, np.dtype(dtype).name, quick))
    a = angles(dtype, quick).astype(np.float64)
    n_rand = 24 if quick else 200
    a = np.concatenate([a, rng.uniform(0, np.pi, n_rand)])
    n = len(a)
    k = g.rot_dof
    phi = a[:, None] * (_unit(rng, n, k) if k == 3 else rng.choice([-1.0, 1.0], (n, 1)))
    if not g.has_t:
        return phi.astype(dtype)
    d = g.point_dim
    scale = np.array([TRANS_SCALES[i % len(TRANS_SCALES)] for i in range(n)])
    scale[-n_rand:] = 10.0 ** rng.uniform(-8, 8, n_rand)
    rho = scale[:, None] * _unit(rng, n, d)
    return np.concatenate([rho, phi], axis=1).astype(dtype)


@functools.cache
def elements(gname: str, dtype, quick: bool) -> np.ndarray:
    """Parameters of elements: ``Exp`` of :func:`tangents` (quaternions with a
    random sign), rotations by exactly π (quaternion ``w = 0``; ``[−1, ±0]``),
    and random elements."""
    cls = CLASSES[gname]
    g = GROUPS[gname]
    rng = np.random.default_rng(_seed("elements", gname, np.dtype(dtype).name, quick))
    p = cls.exp(tangents(gname, dtype, quick)).params.copy()
    extra = []
    if g.rot_dof == 3:
        sign = rng.choice(np.array([-1, 1], dtype=dtype), (len(p), 1))
        p[:, :4] *= sign
        m = 4 if quick else 16
        q = np.concatenate([_unit(rng, m, 3), np.zeros((m, 1))], axis=1)
        extra.append(q)
    else:
        extra.append(np.array([[-1.0, 0.0], [-1.0, -0.0]]))
    if g.has_t:
        e = extra[0]
        t = 10.0 ** rng.uniform(-8, 8, (len(e), 1)) * _unit(rng, len(e), g.point_dim)
        extra[0] = np.concatenate([e, t], axis=1)
    n_rand = 24 if quick else 200
    r = cls.random(n_rand, rng=rng, dtype=np.float64)
    rp = r.params.copy()
    if g.has_t:
        k = g.param_dim - g.point_dim
        rp[:, k:] *= 10.0 ** rng.uniform(-8, 8, (n_rand, 1))
    out = np.concatenate([p, *[e.astype(dtype) for e in extra], rp.astype(dtype)])
    # store the normalized parameters (as liekit holds them)
    return cls.from_params(out.astype(dtype)).params.copy()


@functools.cache
def random_elements(gname: str, dtype, quick: bool, n=None) -> np.ndarray:
    cls = CLASSES[gname]
    g = GROUPS[gname]
    rng = np.random.default_rng(_seed("random", gname, np.dtype(dtype).name, quick))
    n = len(elements(gname, dtype, quick)) if n is None else n
    rp = cls.random(n, rng=rng, dtype=np.float64).params.copy()
    if g.has_t:
        k = g.param_dim - g.point_dim
        rp[:, k:] *= 10.0 ** rng.uniform(-8, 8, (n, 1))
    return cls.from_params(rp.astype(dtype)).params.copy()


@functools.cache
def pairs(gname: str, dtype, quick: bool) -> tuple[np.ndarray, np.ndarray]:
    """Each adversarial element with a random one (alternately first and
    second), and (random, random) pairs."""
    x = elements(gname, dtype, quick)
    y = random_elements(gname, dtype, quick)
    n = len(x)
    z = random_elements(gname, dtype, quick, n=n + 1)[1:]
    first = np.arange(n) % 2 == 0
    a = np.where(first[:, None], x, y)
    b = np.where(first[:, None], y, x)
    m = 24 if quick else 150
    return np.concatenate([a, z[:m]]), np.concatenate([b, y[:m]])


@functools.cache
def points(gname: str, dtype, quick: bool, n: int) -> np.ndarray:
    rng = np.random.default_rng(_seed("points", gname, np.dtype(dtype).name, quick))
    d = GROUPS[gname].point_dim
    return (10.0 ** rng.uniform(-8, 8, (n, 1)) * rng.standard_normal((n, d))).astype(dtype)


@functools.cache
def scaled_params(gname: str, dtype, quick: bool) -> np.ndarray:
    """Unnormalized parameters: the rotation part of :func:`elements` scaled by
    1, 1e±200, 1e±300 (float32: 1, 1e±30, 1e±36), where squares overflow or
    underflow."""
    g = GROUPS[gname]
    p = elements(gname, dtype, quick).astype(np.float64)
    if not quick:
        p = p[::3]
    f64 = np.dtype(dtype) == np.float64
    scales = [1.0, 1e200, 1e-200, 1e300, 1e-300] if f64 else [1.0, 1e30, 1e-30, 1e36, 1e-36]
    k = g.param_dim - (g.point_dim if g.has_t else 0)
    out = []
    for s in scales:
        q = p.copy()
        q[:, :k] *= s
        out.append(q)
    return np.concatenate(out).astype(dtype)


@functools.cache
def matrices(gname: str, dtype, quick: bool) -> np.ndarray:
    """Matrices of the adversarial rotations rounded to ``dtype``, and
    near-orthogonal ones ``R + δE`` (``‖E‖_F = 1``) at δ = 1e-2 … 1e-15
    (float32: … 1e-7); homogeneous ones get a translation column and an exact
    last row."""
    g = GROUPS[gname]
    cls = CLASSES[gname]
    rng = np.random.default_rng(_seed("matrices", gname, np.dtype(dtype).name, quick))
    m = cls.from_params(elements(gname, dtype, quick)).as_matrix().astype(np.float64)
    if quick:
        m = m[::2]
    f64 = np.dtype(dtype) == np.float64
    deltas = [10.0**-k for k in range(2, 16 if f64 else 8)]
    base = [0.0, 1e-12, 1e-6, 1e-3, 1.0, 2.5, np.pi - 1e-6, np.pi]
    d = g.point_dim
    near = []
    for th in base:
        for delta in deltas if not quick else deltas[::3]:
            tau = np.zeros(g.dof)
            tau[g.dof - g.rot_dof :] = th * (
                _unit(rng, 1, 3)[0] if g.rot_dof == 3 else rng.choice([-1.0, 1.0], 1)
            )
            if g.has_t:
                tau[:d] = rng.standard_normal(d)
            mm = cls.exp(tau).as_matrix()
            e = rng.standard_normal((d, d))
            mm[:d, :d] += delta * e / np.linalg.norm(e)
            near.append(mm)
    return np.concatenate([m, np.array(near)]).astype(dtype)


def algebra_matrices(gname: str, dtype, quick: bool) -> np.ndarray:
    """General (not skew) matrices, for ``vee`` (which reads their algebra part)."""
    g = GROUPS[gname]
    rng = np.random.default_rng(_seed("vee", gname, np.dtype(dtype).name, quick))
    n = 32 if quick else 300
    m = rng.standard_normal((n, g.n, g.n)) * 10.0 ** rng.uniform(-8, 8, (n, 1, 1))
    return m.astype(dtype)


@functools.cache
def axis_angle_inputs(dtype, quick: bool):
    """Axes of random norm (1e-3 … 1e3) and the adversarial angles."""
    rng = np.random.default_rng(_seed("axis-angle", np.dtype(dtype).name, quick))
    a = np.concatenate([angles(dtype, quick), rng.uniform(0, np.pi, 24 if quick else 300)])
    ax = _unit(rng, len(a), 3) * 10.0 ** rng.uniform(-3, 3, (len(a), 1))
    return ax.astype(dtype), a.astype(dtype)


# ------------------------------------------------------------ Euler inputs


def algorithm_axes(seq: str):
    """Bernardes & Viollet's axes ``(i, j, k)`` (of the extrinsic reading), the
    proper flag and the parity sign, as in scipy's ``as_euler``."""
    axes = ["xyz".index(ch) for ch in seq.lower()]
    i, j, k = axes if seq.islower() else axes[::-1]
    proper = i == k
    if proper:
        k = 3 - i - j
    sign = 1.0 if (j - i) % 3 == 1 else -1.0
    return i, j, k, proper, sign


def _quat_from_halves(seq, hab, hcd, tp, tm) -> np.ndarray:
    """The unit quaternion whose permuted components (Bernardes & Viollet 2022)
    are ``a + ib = hab e^{i tp}``, ``c + id = hcd e^{i tm}``: its middle Euler
    angle is ``2 atan2(hcd, hab)`` (minus π/2 for Tait–Bryan); ``hcd = 0`` or
    ``hab = 0`` is an exact lock (exact zeros, or exact opposites)."""
    i, j, k, proper, sign = algorithm_axes(seq)
    a, b = hab * np.cos(tp), hab * np.sin(tp)
    c, d = hcd * np.cos(tm), hcd * np.sin(tm)
    q = np.empty(np.shape(a) + (4,))
    if proper:
        q[..., 3], q[..., i], q[..., j], q[..., k] = a, b, c, sign * d
    else:
        q[..., 3], q[..., j] = (a + c) / 2, (c - a) / 2
        q[..., i], q[..., k] = (b - d) / 2, sign * (b + d) / 2
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


@functools.cache
def euler_quats(seq: str, dtype, quick: bool) -> np.ndarray:
    """Rotations exactly at gimbal lock and at 10^-k (k = 1 … 16) from it, at
    both locks, on both sides, with random outer angles; then random ones."""
    rng = np.random.default_rng(_seed("euler-q", seq, np.dtype(dtype).name, quick))
    per = 1 if quick else 3
    ks = [1, 4, 8, 12, 16] if quick else range(1, 17)
    qs = []
    for delta in [0.0] + [10.0**-k for k in ks]:
        for near_pi in (False, True):
            for sgn in (1.0, -1.0) if delta else (1.0,):
                small, big = sgn * np.sin(delta / 2), np.cos(delta / 2)
                hab, hcd = (small, big) if near_pi else (big, small)
                tp, tm = rng.uniform(-np.pi, np.pi, (2, per))
                qs.append(_quat_from_halves(seq, hab, hcd, tp, tm))
    qs.append(SO3.random(8 if quick else 100, rng=rng).as_quat())
    q = np.concatenate(qs).astype(dtype)
    return SO3.from_quat(q).as_quat()


@functools.cache
def euler_angles(seq: str, dtype, quick: bool) -> np.ndarray:
    """Angles with the middle one at lock and 10^-k from it, random outer ones;
    random angles in the principal ranges and in [−2π, 2π]."""
    rng = np.random.default_rng(_seed("euler-a", seq, np.dtype(dtype).name, quick))
    proper = seq[0].lower() == seq[2].lower()
    locks = (0.0, np.pi) if proper else (-np.pi / 2, np.pi / 2)
    ks = [1, 4, 8, 12, 16] if quick else range(1, 17)
    rows = []
    for lock in locks:
        for delta in [0.0] + [10.0**-k for k in ks]:
            for sgn in (1.0, -1.0):
                a = rng.uniform(-np.pi, np.pi, 3)
                a[1] = lock + sgn * delta
                rows.append(a)
    n = 8 if quick else 100
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    a[:, 1] = rng.uniform(0, np.pi, n) if proper else rng.uniform(-np.pi / 2, np.pi / 2, n)
    b = rng.uniform(-2 * np.pi, 2 * np.pi, (n // 2, 3))
    return np.concatenate([np.array(rows), a, b]).astype(dtype)
