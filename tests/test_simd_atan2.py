"""The vectorized ``atan2`` of the Euler angles and SO(3)'s ``log``
(``liekit::simd::math::atan2``, ``_core.simd_atan2``), float64 and float32,
against mpmath (40 digits) over its whole domain: random directions over
magnitudes 1e±300 (1e±30 in float32), ratios at and around the points where its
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
    r = ATAN2(np.ascontiguousarray(y), np.ascontiguousarray(x))
    if r is None:
        pytest.skip("this CPU has no AVX2 + FMA: the Euler angles use libm's atan2")
    return np.asarray(r)


def _ulp_errors(y, x, got):
    mp.mp.dps = 40
    err = np.empty(len(y))
    for k, (a, b, g) in enumerate(zip(y.tolist(), x.tolist(), got.tolist(), strict=True)):
        e = mp.atan2(mp.mpf(a), mp.mpf(b))
        sp = float(np.spacing(got.dtype.type(abs(float(e)))))
        err[k] = float(abs(mp.mpf(g) - e) / sp) if e != 0 else abs(g)
    return err


def _points(rng, n, dtype=np.float64):
    ys, xs = [], []
    ang = rng.uniform(-np.pi, np.pi, n)
    big = 300 if dtype == np.float64 else 30
    r = 10.0 ** rng.uniform(-big, big, n)
    ys.append(r * np.sin(ang))
    xs.append(r * np.cos(ang))
    ulp = np.finfo(dtype).eps
    for c in [np.tan(np.pi / 8), 1.0, 1e-8, 1e8, 1e-200 if dtype == np.float64 else 1e-20]:
        t = c * (1 + rng.uniform(-1e-6, 1e-6, n // 4))
        t[:8] = c * (1 + np.arange(-4, 4) * ulp)  # the neighbours of the breakpoint
        x = rng.uniform(0.1, 10, len(t)) * rng.choice([-1, 1], len(t))
        ys.append(t * np.abs(x) * rng.choice([-1, 1], len(t)))
        xs.append(x)
    t = rng.uniform(0, 1, n)
    x = rng.choice([-1, 1], n) * rng.uniform(0.5, 2, n)
    y = t * np.abs(x) * rng.choice([-1, 1], n)
    ys += [y, x]
    xs += [x, y]
    return np.concatenate(ys).astype(dtype), np.concatenate(xs).astype(dtype)


@pytest.mark.skipif(ATAN2 is None, reason="this build has no simd_atan2")
@pytest.mark.parametrize("dtype, bound", [(np.float64, 0.65), (np.float32, 0.65)])
def test_within_0_65_ulp_of_mpmath_everywhere(dtype, bound):
    rng = np.random.default_rng(3)
    y, x = _points(rng, 2000, dtype)
    got = _run(y, x)
    assert got.dtype == dtype
    err = _ulp_errors(y, x, got)
    print(f"{np.dtype(dtype).name}: max {err.max():.3f} ulp, mean {err.mean():.3f}")
    assert err.max() <= bound, (err.max(), y[np.argmax(err)], x[np.argmax(err)])


@pytest.mark.skipif(ATAN2 is None, reason="this build has no simd_atan2")
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_signed_zeros_axes_and_nan_as_c99(dtype):
    f = np.finfo(dtype)
    tiny, big = float(f.smallest_subnormal), float(f.max) / 2
    vals = [0.0, -0.0, 1.0, -1.0, tiny, -tiny, big, -big, 2.5]
    y, x = (a.ravel().astype(dtype) for a in np.meshgrid(vals, vals))
    got = _run(y, x)
    want = np.arctan2(y, x)
    assert got.dtype == want.dtype == dtype
    assert np.array_equal(got, want) or np.allclose(got, want, rtol=float(f.eps), atol=0)
    zero = (y == 0) | (x == 0)
    assert (
        np.array_equal(got[zero], want[zero])
        and (np.signbit(got[zero]) == np.signbit(want[zero])).all()
    )
    nan = np.array([np.nan, 1.0], dtype)
    assert np.isnan(_run(nan, nan[::-1].copy())).all()


@pytest.mark.skipif(ATAN2 is None, reason="this build has no simd_atan2")
def test_coarse_float32_grade_everywhere():
    """``atan2_coarse`` (float64 lanes, float32 grade, float32 ``as_euler``'s
    three angles): relative error < 3e-13 over the same points (magnitudes
    1e±300, the breakpoints tan(π/8) and 1 and their neighbours, near the
    axes, every quadrant); the signed zeros, axes and NaN as C99."""
    rng = np.random.default_rng(5)
    y, x = _points(rng, 2000)
    r = ATAN2(y, x, coarse=True)
    if r is None:
        pytest.skip("this CPU has no AVX2 + FMA")
    got = np.asarray(r)
    mp.mp.dps = 40
    rel = np.array(
        [
            float(abs(mp.mpf(g) - e) / abs(e)) if e != 0 else abs(g)
            for a, b, g in zip(y.tolist(), x.tolist(), got.tolist(), strict=True)
            for e in [mp.atan2(mp.mpf(a), mp.mpf(b))]
        ]
    )
    print(f"coarse: max relative error {rel.max():.2e}")
    assert rel.max() < 3e-13, (rel.max(), y[np.argmax(rel)], x[np.argmax(rel)])
    vals = [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1e300, -1e300, 2.5]
    yy, xx = (a.ravel() for a in np.meshgrid(vals, vals))
    got, want = np.asarray(ATAN2(yy, xx, coarse=True)), np.arctan2(yy, xx)
    np.testing.assert_allclose(got, want, rtol=3e-13, atol=0)
    zero = (yy == 0) | (xx == 0)
    assert np.array_equal(got[zero], want[zero])
    assert (np.signbit(got[zero]) == np.signbit(want[zero])).all()
    nan = np.asarray(ATAN2(np.array([np.nan, 1.0]), np.array([1.0, np.nan]), coarse=True))
    assert np.isnan(nan).all()
    assert ATAN2(np.ones(2, np.float32), np.ones(2, np.float32), coarse=True) is None
