"""Edge cases of the vectorized kernels (``liekit::simd``) through the Python
API: in-place ``act`` (SO(3) and SE(3)) with points whose products overflow or are not finite
(the element-wise results are computed before the block is stored), and every
batch remainder of the float32 right Jacobian (eight lanes of nine outputs)
against the float64 result."""

from __future__ import annotations

import numpy as np
import pytest

from liekit import SE3, SO3


@pytest.mark.parametrize("group", [SO3, SE3])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_act_in_place_with_non_finite_points_equals_act(group, dtype):
    rng = np.random.default_rng(0)
    r = group.exp(rng.normal(size=(11, group.dof)).astype(dtype))
    p = rng.normal(size=(11, 3)).astype(dtype)
    big = np.finfo(dtype).max
    p[0] = [np.inf, 0, 0]
    p[3] = [big, big, -big]
    p[9] = [np.nan, 1, 2]
    want = r.act(p)
    # each element alone (the element-wise function) gives the kernel's bits
    one = np.stack([r[i].act(p[i]) for i in range(11)])
    np.testing.assert_array_equal(one, want)
    got = r.act(p, out=p)
    assert got is p
    np.testing.assert_array_equal(got, want)
    assert want[0, 1] == want[0, 1]  # a zero matrix entry times ∞ is not NaN


@pytest.mark.parametrize("n", [1, 3, 7, 8, 9, 15, 17])
def test_float32_right_jacobian_every_remainder(n):
    rng = np.random.default_rng(n)
    v = rng.normal(size=(n, 3)) * 2
    j32 = SO3.right_jacobian(v.astype(np.float32))
    j64 = SO3.right_jacobian(v.astype(np.float32).astype(np.float64))
    assert j32.shape == (n, 3, 3) and j32.dtype == np.float32
    np.testing.assert_allclose(j32, j64, rtol=0, atol=8 * np.finfo(np.float32).eps)
    one = SO3.right_jacobian(v[0].astype(np.float32))
    np.testing.assert_array_equal(one, j32[0])
