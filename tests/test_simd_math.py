"""The vectorized ``sin``/``cos`` of SO(3)'s ``exp`` kernel
(``liekit::simd::math::sincos``, ``_core.simd_sincos``) against mpmath (40
digits) over its whole domain: every magnitude from subnormals to the end of
its reduction's range, the multiples of π/4 where the reduction changes
quadrant (and their neighbouring floats, where the reduced argument is
smallest), both signs; the lanes beyond the range are flagged, never
computed wrongly."""

from __future__ import annotations

import numpy as np
import pytest

from liekit import _core

mp = pytest.importorskip("mpmath")

SINCOS = getattr(_core, "simd_sincos", None)
pytestmark = pytest.mark.skipif(SINCOS is None, reason="this build has no simd_sincos")

# the end of the reduction's range: (K_MAX + 1/2) π/2
LIMIT = {np.float64: (2**20 - 0.5) * np.pi / 2, np.float32: (2**12 - 0.5) * np.pi / 2}


def _run(x):
    r = SINCOS(np.ascontiguousarray(x))
    if r is None:
        pytest.skip("this CPU has no AVX2 + FMA: SO(3) exp uses libm's sin and cos")
    return tuple(np.asarray(a) for a in r)


def _ulp_errors(x, got, fn):
    """|got − f(x)| in ulps of the exact value (of the float type of got)."""
    mp.mp.dps = 40
    err = np.empty(len(x))
    for k, (a, g) in enumerate(zip(x.tolist(), got.tolist(), strict=True)):
        e = fn(mp.mpf(a))
        sp = float(np.spacing(got.dtype.type(abs(float(e)))))
        err[k] = float(abs(mp.mpf(g) - e) / sp) if e != 0 else abs(g)
    return err


def _points(rng, dtype, n):
    lim = LIMIT[dtype]
    tiny = np.finfo(dtype).smallest_subnormal
    parts = [
        rng.uniform(-np.pi / 4, np.pi / 4, n),
        rng.uniform(-2 * np.pi, 2 * np.pi, n),
        rng.choice([-1, 1], n) * 10.0 ** rng.uniform(np.log10(float(tiny)), np.log10(lim), n),
        rng.uniform(-lim, lim, n),
    ]
    # multiples of π/4 (quadrant changes at odd ones, sin or cos vanishes
    # at even ones) and the floats next to them
    k = np.concatenate([np.arange(0, 64), rng.integers(0, int(4 * lim / np.pi), n // 4)])
    m = (k * (np.pi / 4)).astype(dtype)
    m = m[np.abs(m) <= lim]
    parts += [m, np.nextafter(m, dtype(np.inf)), np.nextafter(m, dtype(-np.inf)), -m]
    parts.append(np.array([0.0, -0.0, tiny, -tiny, np.finfo(dtype).tiny]))
    return np.concatenate([p.astype(dtype) for p in parts])


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_within_an_ulp_of_mpmath_everywhere(dtype):
    rng = np.random.default_rng(7)
    x = _points(rng, dtype, 1500)
    s, c, ok = _run(x)
    assert ok.all(), x[~ok]
    es = _ulp_errors(x, s, mp.sin)
    ec = _ulp_errors(x, c, mp.cos)
    print(f"sin max {es.max():.3f} ulp, mean {es.mean():.3f}")
    print(f"cos max {ec.max():.3f} ulp, mean {ec.mean():.3f}")
    assert es.max() <= 0.8, (es.max(), x[np.argmax(es)])
    assert ec.max() <= 0.8, (ec.max(), x[np.argmax(ec)])


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_signed_zero_and_out_of_range_lanes(dtype):
    lim = LIMIT[dtype]
    x = np.array(
        [0.0, -0.0, lim * 0.999, lim * 1.01, -lim * 1.01, np.finfo(dtype).max, np.inf, np.nan],
        dtype,
    )
    s, c, ok = _run(x)
    assert np.signbit(s[:2]).tolist() == [False, True] and (s[:2] == 0).all() and (c[:2] == 1).all()
    assert ok.tolist() == [True, True, True, False, False, False, False, False]


def _abs_errors(x, got, fn):
    """|got − f(x)| (absolute: the coarse kernel's results are rounded to
    float32 by its callers, where the quaternion's norm sets the scale)."""
    mp.mp.dps = 40
    pairs = zip(x.tolist(), got.tolist(), strict=True)
    return np.array([float(abs(mp.mpf(g) - fn(mp.mpf(a)))) for a, g in pairs])


def test_coarse_float32_grade_everywhere():
    """``sincos_coarse`` (float64 lanes, float32 grade, float32 ``from_euler``'s
    half angles): absolute error < 3e-14 over its whole range — random, tiny,
    up to the end of its reduction (the float32 kernel's), the multiples of
    π/4 and their neighbours — signed zeros kept, lanes beyond the range
    flagged."""
    rng = np.random.default_rng(11)
    # the float32 kernel's points (its range and its multiples of π/4), in float64
    x = _points(rng, np.float32, 1500).astype(np.float64)
    r = SINCOS(np.ascontiguousarray(x), coarse=True)
    if r is None:
        pytest.skip("this CPU has no AVX2 + FMA")
    s, c, ok = (np.asarray(a) for a in r)
    assert ok.all(), x[~ok]
    es, ec = _abs_errors(x, s, mp.sin), _abs_errors(x, c, mp.cos)
    print(f"coarse: sin max {es.max():.2e}, cos max {ec.max():.2e} (absolute)")
    assert es.max() < 3e-14 and ec.max() < 3e-14, (es.max(), ec.max())
    lim = LIMIT[np.float32]
    z = np.array([0.0, -0.0, lim * 0.999, lim * 1.01, -lim * 1.01, np.inf, np.nan])
    s, c, ok = (np.asarray(a) for a in SINCOS(z, coarse=True))
    assert np.signbit(s[:2]).tolist() == [False, True] and (c[:2] == 1).all()
    assert ok.tolist() == [True, True, True, False, False, False, False]
    assert SINCOS(np.zeros(3, np.float32), coarse=True) is None
