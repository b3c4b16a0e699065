"""The vectorized ``atan2`` of the Euler angles (``liekit::simd::atan2x4``,
``_core.simd_atan2``) against mpmath (40 digits) over its whole domain: random
directions over magnitudes 1e±300, ratios at and around the points where its
reduction changes (tan(π/8), 1) and near the axes, both octants, all four
quadrants; the signed zeros and the axes bit for bit as C99 ``atan2``
(NumPy's ``arctan2``)."""

from __future__ import annotations

import numpy as np
import pytest

from liekit import _core

mp = pytest.importorskip("mpmath")

ATAN2 = getattr(_core, "simd_atan2", None)


def _run(y, x):
    pad = (-len(y)) % 4
    y = np.concatenate([y, np.ones(pad)])
    x = np.concatenate([x, np.ones(pad)])
    r = ATAN2(np.ascontiguousarray(y), np.ascontiguousarray(x))
    if r is None:
        pytest.skip("this CPU has no AVX2 + FMA: the Euler angles use libm's atan2")
    return np.asarray(r)[: len(y) - pad]


def _ulp_errors(y, x, got):
    mp.mp.dps = 40
    err = np.empty(len(y))
    for k, (a, b, g) in enumerate(zip(y.tolist(), x.tolist(), got.tolist(), strict=True)):
        e = mp.atan2(mp.mpf(a), mp.mpf(b))
        err[k] = float(abs(mp.mpf(g) - e) / np.spacing(abs(float(e)))) if e != 0 else abs(g)
    return err


def _points(rng, n):
    ys, xs = [], []
    ang = rng.uniform(-np.pi, np.pi, n)
    r = 10.0 ** rng.uniform(-300, 300, n)
    ys.append(r * np.sin(ang))
    xs.append(r * np.cos(ang))
    for c in [np.tan(np.pi / 8), 1.0, 1e-8, 1e8, 1e-200]:
        t = c * (1 + rng.uniform(-1e-6, 1e-6, n // 4))
        t[:8] = c * (1 + np.arange(-4, 4) * 2.0**-52)  # the neighbours of the breakpoint
        x = rng.uniform(0.1, 10, len(t)) * rng.choice([-1, 1], len(t))
        ys.append(t * np.abs(x) * rng.choice([-1, 1], len(t)))
        xs.append(x)
    t = rng.uniform(0, 1, n)
    x = rng.choice([-1, 1], n) * rng.uniform(0.5, 2, n)
    y = t * np.abs(x) * rng.choice([-1, 1], n)
    ys += [y, x]
    xs += [x, y]
    return np.concatenate(ys), np.concatenate(xs)


@pytest.mark.skipif(ATAN2 is None, reason="this build has no simd_atan2")
def test_within_0_65_ulp_of_mpmath_everywhere():
    rng = np.random.default_rng(3)
    y, x = _points(rng, 2000)
    got = _run(y, x)
    err = _ulp_errors(y, x, got)
    assert err.max() <= 0.65, (err.max(), y[np.argmax(err)], x[np.argmax(err)])


@pytest.mark.skipif(ATAN2 is None, reason="this build has no simd_atan2")
def test_signed_zeros_axes_and_nan_as_c99():
    vals = [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1e308, -1e308, 2.5]
    y, x = (a.ravel() for a in np.meshgrid(vals, vals))
    got = _run(y, x)
    want = np.arctan2(y, x)
    assert np.array_equal(got.view(np.uint64), want.view(np.uint64)) or np.allclose(
        got, want, rtol=2**-52, atol=0
    )
    zero = (y == 0) | (x == 0)
    assert np.array_equal(got[zero].view(np.uint64), want[zero].view(np.uint64))
    assert np.isnan(_run(np.array([np.nan, 1.0]), np.array([1.0, np.nan]))).all()
