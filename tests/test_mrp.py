"""Modified Rodrigues parameters (``SO3.as_mrp`` / ``SO3.from_mrp``, kernels
``quat::to_mrp`` / ``quat::from_mrp``) against a 50-digit mpmath reference of
Shuster's formulas, evaluated at the exact value of each floating-point input:
random rotations, tiny angles, angles at and near π, the shadow set ‖p‖ > 1 and
parameters so large that ‖p‖² overflows."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

from liekit import SO3

mpmath.mp.dps = 50


def _ref_as_mrp(q):
    x, y, z, w = (mpmath.mpf(float(c)) for c in q)
    n = mpmath.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    s = -1 if w < 0 else 1
    return [s * c / (1 + s * w) for c in (x, y, z)]


def _ref_from_mrp(p):
    p = [mpmath.mpf(float(c)) for c in p]
    n2 = sum(c * c for c in p)
    return [2 * c / (1 + n2) for c in p] + [(1 - n2) / (1 + n2)]


def _quats(dt, rng):
    q = rng.normal(size=(300, 4))
    tiny = np.concatenate(
        [rng.normal(size=(50, 3)) * 10.0 ** -rng.uniform(1, 12, (50, 1)), np.ones((50, 1))], axis=1
    )
    near_pi = np.concatenate(
        [
            rng.normal(size=(50, 3)),
            rng.choice([-1, 1], (50, 1)) * 10.0 ** -rng.uniform(1, 15, (50, 1)),
        ],
        axis=1,
    )
    pi = np.concatenate([rng.normal(size=(20, 3)), np.zeros((20, 1))], axis=1)
    return SO3.from_quat(np.concatenate([q, tiny, near_pi, pi]).astype(dt))


@pytest.mark.parametrize("dt", [np.float64, np.float32])
def test_as_mrp_against_mpmath(dt):
    g = _quats(dt, np.random.default_rng(1))
    p = g.as_mrp()
    assert p.dtype == dt and p.shape == g.shape + (3,)
    eps = np.finfo(dt).eps
    worst = 0.0
    for qi, pi in zip(g.params, p, strict=True):
        ref = _ref_as_mrp(qi)
        err = max(abs(mpmath.mpf(float(a)) - b) for a, b in zip(pi, ref, strict=True))
        worst = max(worst, float(err) / eps)  # ‖p‖ ≤ 1: absolute error in eps
    assert worst <= 4.0, worst
    # the principal set: ‖p‖ ≤ 1, exactly 1 (to rounding) at π
    assert np.all(np.linalg.norm(p, axis=-1) <= 1 + 4 * eps)


@pytest.mark.parametrize("dt", [np.float64, np.float32])
def test_from_mrp_against_mpmath(dt):
    rng = np.random.default_rng(2)
    u = rng.normal(size=(400, 3))
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    mags = np.concatenate(
        [
            rng.uniform(0, 1, 100),
            10.0 ** -rng.uniform(1, 12, 60),
            1 + rng.normal(size=60) * 1e-9,
            rng.uniform(1, 50, 100),
            10.0 ** rng.uniform(2, 30 if dt == np.float32 else 300, 80),
        ]
    )
    p = (u * mags[:, None]).astype(dt)
    q = SO3.from_mrp(p).params
    assert q.dtype == dt
    eps = np.finfo(dt).eps
    worst = 0.0
    for pi, qi in zip(p, q, strict=True):
        ref = _ref_from_mrp(pi)
        err = max(abs(mpmath.mpf(float(a)) - b) for a, b in zip(qi, ref, strict=True))
        worst = max(worst, float(err) / eps)  # unit quaternion: absolute error in eps
    assert worst <= 4.0, worst
    # the shadow set keeps the formula's sign: w < 0 beyond ‖p‖ = 1
    big = np.max(np.abs(p), axis=-1) > 1 + 1e-6
    assert np.all(q[big, 3] < 0)


def test_mrp_round_trip_and_errors():
    g = SO3.random(1000, rng=np.random.default_rng(3))
    assert np.all(SO3.from_mrp(g.as_mrp()).isclose(g))
    assert SO3.from_mrp(np.zeros((2, 0, 3))).shape == (2, 0)
    with pytest.raises(ValueError, match=r"MRP vector at index \(1,\) has a NaN"):
        SO3.from_mrp([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]])
    with pytest.raises(ValueError, match="shape"):
        SO3.from_mrp([1.0, 2.0])
