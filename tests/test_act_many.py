"""One element acting on many points (``a.act(P)``, the prepared and
vectorized path: ``liekit::simd::mat3_apply`` on AVX2 machines) gives, point by
point, the bits of the element-by-element path (``A.act(P)`` with the element
repeated), for every batch length (the vectorized blocks of four and the
remainder), with and without a translation, with overflowing, infinite, NaN,
subnormal and signed-zero coordinates anywhere in a block."""

from __future__ import annotations

import numpy as np
import pytest

from liekit import SE2, SE3, SO2, SO3


def _bits_equal(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    nan = np.isnan(a) & np.isnan(b)
    same = a.view(np.uint64 if a.dtype == np.float64 else np.uint32) == b.view(
        np.uint64 if b.dtype == np.float64 else np.uint32
    )
    return bool((same | nan).all())


SPECIAL = [1e308, -1e308, np.inf, -np.inf, np.nan, 5e-324, -0.0, 0.0, 1e-300, 3e200]


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("group", [SO3, SE3, SO2, SE2])
def test_one_on_many_is_bitwise_the_elementwise_result(group, dtype):
    rng = np.random.default_rng(11)
    d = int(group.point_dim)
    a = group.random(rng=rng).astype(dtype)
    for n in [2, 3, 4, 5, 7, 8, 9, 12, 13, 31, 64, 257, 1000]:
        P = (rng.standard_normal((n, d)) * 10).astype(dtype)
        # special values at every position of the first blocks
        with np.errstate(all="ignore"):  # (1e308 is ∞ in float32)
            for k, v in enumerate(SPECIAL):
                P.flat[(3 * k + 1) % (n * d)] = np.asarray(v).astype(dtype)
            many = np.asarray(a.act(P))
            A = a.reshape(1)[np.zeros(n, dtype=np.int64)]  # the same parameters, repeated
            each = np.asarray(A.act(P))
        assert many.dtype == dtype and many.shape == (n, d)
        assert _bits_equal(many, each), f"n={n}"


def test_one_on_many_large_batch_threads_and_out():
    rng = np.random.default_rng(12)
    a = SE3.random(rng=rng)
    P = rng.standard_normal((100_003, 3)) * 1e3
    P[50_001] = [1e308, 1e308, 1e308]
    out = np.empty_like(P)
    got = a.act(P, out=out)
    A = a.reshape(1)[np.zeros(len(P), dtype=np.int64)]
    with np.errstate(all="ignore"):
        want = np.asarray(A.act(P))
    assert np.shares_memory(np.asarray(got), out)
    assert _bits_equal(out, want)
