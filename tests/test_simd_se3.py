"""SE(3)'s ``exp`` and ``log`` of batches (``liekit::simd::se3``, float64 and
float32 lanes) against mpmath (40 digits): random, tiny (the series) and
near-π rotations; the largest error of an element, normwise relative to
``max(1, |reference|)``, within 4 eps of its dtype."""

from __future__ import annotations

import numpy as np
import pytest

import liekit

mp = pytest.importorskip("mpmath")


def _hat(v):
    return mp.matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _v_matrix(phi):
    """``V = I + (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²``."""
    th = mp.sqrt(sum(x * x for x in phi))
    k = _hat(phi)
    if th == 0:
        return mp.eye(3)
    return mp.eye(3) + (1 - mp.cos(th)) / th**2 * k + (th - mp.sin(th)) / th**3 * (k * k)


def _exp_ref(tau):
    rho = [mp.mpf(float(x)) for x in tau[:3]]
    phi = [mp.mpf(float(x)) for x in tau[3:]]
    th = mp.sqrt(sum(x * x for x in phi))
    k = mp.sin(th / 2) / th if th != 0 else mp.mpf(0.5)
    t = _v_matrix(phi) * mp.matrix(rho)
    return [k * phi[0], k * phi[1], k * phi[2], mp.cos(th / 2), t[0], t[1], t[2]]


def _log_ref(x):
    q = [mp.mpf(float(v)) for v in x[:4]]
    t = mp.matrix([mp.mpf(float(v)) for v in x[4:]])
    n = mp.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2)
    f = 2 * mp.atan2(n, abs(q[3])) / n if n != 0 else 2 / abs(q[3])
    if q[3] < 0:
        f = -f
    phi = [f * q[0], f * q[1], f * q[2]]
    rho = mp.lu_solve(_v_matrix(phi), t)
    return [rho[0], rho[1], rho[2], *phi]


def _tangents(rng, n):
    rho = rng.uniform(-2, 2, (n, 3))
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    kind = np.arange(n) % 4
    ang = np.where(
        kind == 0,
        rng.uniform(0, np.pi, n),
        np.where(
            kind == 1,
            10.0 ** rng.uniform(-12, -4, n),
            np.where(kind == 2, np.pi - 10.0 ** rng.uniform(-7, -2, n), rng.uniform(2.4, 3.1, n)),
        ),
    )
    return np.concatenate([rho, axis * ang[:, None]], axis=1)


def _err(got, ref):
    d = mp.sqrt(sum((mp.mpf(float(g)) - r) ** 2 for g, r in zip(got, ref, strict=True)))
    s = mp.sqrt(sum(r * r for r in ref))
    return float(d / max(1, s))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_se3_exp_log_batches_against_mpmath(dtype):
    mp.mp.dps = 40
    rng = np.random.default_rng(7)
    tau = _tangents(rng, 203).astype(dtype)
    eps = float(np.finfo(dtype).eps)
    x = liekit.SE3.exp(tau)
    p = np.asarray(x.params)
    assert p.dtype == dtype
    e_exp = max(_err(p[k], _exp_ref(tau[k])) for k in range(len(tau)))
    assert e_exp <= 4 * eps, e_exp / eps
    lg = np.asarray(x.log())
    assert lg.dtype == dtype
    e_log = max(_err(lg[k], _log_ref(p[k])) for k in range(len(tau)))
    assert e_log <= 4 * eps, e_log / eps
    # one element alone gives the batch's bits
    for k in (0, 1, 2, 3, 101):
        assert np.array_equal(np.asarray(liekit.SE3.exp(tau[k]).params), p[k])
        assert np.array_equal(np.asarray(x[k].log()), lg[k])
