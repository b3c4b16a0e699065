"""Edge cases of the vectorized kernels (``liekit::simd``) through the Python
API: in-place ``act`` (SO(3) and SE(3)) with points whose products overflow or are not finite
(the element-wise results are computed before the block is stored), and every
batch remainder of the float32 right Jacobian (eight lanes of nine outputs)
against the float64 result."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import liekit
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


def _mp_angle_error_eps(seq, q, angles, dtype):
    """Angle of the rotation between each input quaternion (its float values,
    exactly) and the exact rotation of its returned angles, in eps of
    ``dtype`` (``liekit_ref``'s mpmath reference)."""
    pytest.importorskip("mpmath")
    from liekit_ref import reference as ref

    err = [
        float(ref.rot_angle(qi, ref.euler_quat(seq, ai))) for qi, ai in zip(q, angles, strict=True)
    ]
    return np.array(err) / float(np.finfo(dtype).eps)


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "YXY"])
def test_float32_as_euler_around_the_kernels_lock_cut(seq):
    """float32 ``as_euler``'s vectorized path (the closed forms in float64
    lanes) takes the elements farther than twice the lock tolerance from a
    lock, ``from_quat`` the rest: on both sides of that cut, and far from it,
    the angles rebuild the input rotation to within 3.5 float32 eps (exact
    reference), and a batch agrees with each element alone to 1 ulp."""
    rng = np.random.default_rng([ord(ch) for ch in seq])
    tol = 4 * np.sqrt(np.finfo(np.float32).eps)
    d = np.concatenate([np.geomspace(0.5 * tol, 8 * tol, 300), rng.uniform(0.01, 1.5, 100)])
    proper = seq[0].lower() == seq[2].lower()
    lock = np.where(rng.random(len(d)) < 0.5, 0.0, np.pi) if proper else np.pi / 2
    mid = lock + np.where(lock > 0, -d, d) if proper else rng.choice([-1, 1], len(d)) * (lock - d)
    ang = np.stack([rng.uniform(-3, 3, len(d)), mid, rng.uniform(-3, 3, len(d))], axis=1)
    r = SO3.from_euler(seq, ang.astype(np.float32))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the gimbal-lock warning of the near ones
        got = r.as_euler(seq)
        one = np.stack([r[i].as_euler(seq) for i in range(len(r))])
    q = np.asarray(r.params)
    err = _mp_angle_error_eps(seq, q, got, np.float32)
    print(f"{seq}: max {err.max():.2f} eps, mean {err.mean():.2f}")
    assert err.max() <= 3.5, (err.max(), d[np.argmax(err)])
    ulps = np.abs(one - got) / np.spacing(np.abs(one).astype(np.float32))
    assert ulps.max() <= 1, ulps.max()


@pytest.mark.parametrize("seq", ["xyz", "zyx", "XYZ", "zxz", "YXY"])
def test_float32_euler_kernels_keep_signed_zeros_and_pi(seq):
    """The float32 Euler kernels (closed forms in float64 lanes) give the
    float64 path's zeros with their signs and its ±π on exact 180° turns,
    the negated identity and signed-zero entries, in a batch of 9 (two
    blocks and a padded one): a −0 argument of ``atan2`` would turn +π into
    −π."""
    q = np.array(
        [
            [0.0, 0.0, -1.0, 0.0],
            [0.0, 0.0, 0.0, -1.0],
            [-0.0, 1.0, -0.0, 0.0],
            [1.0, -0.0, 0.0, -0.0],
            [-0.0, -0.0, 0.6, -0.8],
            [0.6, 0.0, -0.0, 0.8],
            [0.0, -1.0, 0.0, 0.0],
            [-0.0, -0.0, -0.0, 1.0],
            [0.0, 0.0, 1.0, 0.0],
        ]
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # several are at gimbal lock
        want = SO3.from_quat(q).as_euler(seq).astype(np.float32)
        got = SO3.from_quat(q.astype(np.float32)).as_euler(seq)
    assert got.dtype == np.float32
    np.testing.assert_array_equal(got, want)
    assert (np.signbit(got) == np.signbit(want)).all(), (got, want)
    ang = np.array([[-0.0, 0.0, -0.0], [0.0, -0.0, 0.0], [-0.0, -0.0, -0.0]] * 3)
    want = SO3.from_euler(seq, ang).params.astype(np.float32)
    got = SO3.from_euler(seq, ang.astype(np.float32)).params
    np.testing.assert_array_equal(got, want)
    assert (np.signbit(got) == np.signbit(want)).all(), (got, want)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_batched_from_quat_and_as_matrix_match_one_by_one(dtype):
    """SO3 ``from_quat`` and ``as_matrix`` of a batch (vectorized kernels)
    give each element's own bits, including quaternions whose norm needs
    rescaling (too large or small to square, subnormal), at every position of
    a block."""
    rng = np.random.default_rng(19)
    q = rng.normal(size=(203, 4))
    big, small, sub = (1e200, 1e-200, 1e-310) if dtype == np.float64 else (1e30, 1e-30, 1e-40)
    for k, f in enumerate([big, small, sub, big, small, sub]):
        q[5 * k + k % 4] *= f
    q = q.astype(dtype)
    r = SO3.from_quat(q)
    one = np.stack([SO3.from_quat(x).params for x in q])
    np.testing.assert_array_equal(r.params, one)
    m = r.as_matrix()
    assert m.dtype == dtype
    np.testing.assert_array_equal(m, np.stack([r[i].as_matrix() for i in range(len(r))]))


def test_batched_from_quat_names_the_first_bad_quaternion_on_two_threads():
    """The first invalid quaternion is reported by its index whichever
    thread's block holds it, and a later one does not mask it."""
    q = np.random.default_rng(23).normal(size=(200_003, 4))
    q[150_001] = 0.0
    q[170_000, 2] = np.nan
    old = liekit.get_num_threads()
    try:
        liekit.set_num_threads(2)
        with pytest.raises(ValueError, match=r"index \(150001,\) has zero norm"):
            SO3.from_quat(q)
        q[150_001] = 1.0
        with pytest.raises(ValueError, match=r"index \(170000,\) has a NaN or infinite"):
            SO3.from_quat(q)
    finally:
        liekit.set_num_threads(old)
