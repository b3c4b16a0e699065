"""Euler angles: all 24 sequences, both directions, float64 and float32.

The contract is scipy's semantics (``scipy.spatial.transform.Rotation``):
lowercase = extrinsic, ``from_euler("abc", [a, b, c]) = R_c(c) R_b(b) R_a(a)``;
uppercase = intrinsic, ``from_euler("ABC", [a, b, c]) = R_A(a) R_B(b) R_C(c)``.
References used here: scipy itself, products of elemental matrices built by hand,
and rotations built directly from quaternions at and near gimbal lock (so the
lock tests do not rely on ``from_euler`` to land on the lock).

Rebuild errors are rotation angles of ``R_in⁻¹ R_rebuilt`` in units of the
dtype's eps, measured from the exactly computed difference of the quaternions
(see :func:`rot_err`), so the measurement itself adds well under 0.01 eps.
"""

from __future__ import annotations

import functools
import itertools
import warnings

import numpy as np
import pytest
from liekit_ref.inputs import algorithm_axes as _algorithm_axes
from scipy.spatial.transform import Rotation

from liekit import SO3, GimbalLockWarning

_LOWER = ["".join(p) for p in itertools.product("xyz", repeat=3) if p[0] != p[1] != p[2]]
SEQS = _LOWER + [s.upper() for s in _LOWER]
#: The 1- and 2-axis sequences ``from_euler`` takes as scipy does (9 each way).
_SHORT_LOWER = list("xyz") + ["".join(p) for p in itertools.permutations("xyz", 2)]
SHORT_SEQS = _SHORT_LOWER + [s.upper() for s in _SHORT_LOWER]
DTYPES = [np.float64, np.float32]
EPS = {np.float64: float(np.finfo(np.float64).eps), np.float32: float(np.finfo(np.float32).eps)}
#: Documented lock tolerances of ``as_euler`` (distance of the middle angle from lock).
LOCK_TOL = {np.float64: 1e-7, np.float32: 4 * np.sqrt(EPS[np.float32])}
#: Bound on the rebuild error ``from_euler(seq, as_euler(seq))`` vs the input, as a
#: rotation angle in eps (= 2 eps in quaternion distance). The floor is the
#: rounding of three angles of size up to π (1 eps each) plus ``from_euler``'s
#: rounding of the half-angle sines and cosines (~1 eps): ``as_euler`` forms the
#: ``atan2`` arguments in double-word arithmetic and ``from_euler`` sums its
#: triple products without intermediate rounding. Over 7.2e6 random and 1.3e7
#: near-lock float64 samples the worst case measured 3.52 eps (float32, 7e6
#: samples: 2.70); before those two changes it was 4.09 (float32: 3.84).
REBUILD_EPS = 4.0
#: ``k`` of the distances ``10**-k`` from lock that the lock tests sweep.
KS = range(1, 17)


def seed(*parts) -> int:
    """A deterministic seed per test case (``hash`` of a str is salted per run)."""
    return int.from_bytes("/".join(map(str, parts)).encode(), "little") % 2**63


def is_proper(seq: str) -> bool:
    return seq[0].lower() == seq[2].lower()


def lock_values(seq: str) -> tuple[float, float]:
    """Middle angles at lock: (0, π) for proper sequences, (−π/2, π/2) for Tait–Bryan."""
    return (0.0, np.pi) if is_proper(seq) else (-np.pi / 2, np.pi / 2)


def lock_distance(seq: str, angles) -> np.ndarray:
    """Distance of the middle angle from the nearest lock (float64)."""
    mid = np.asarray(angles, np.float64)[..., 1]
    if is_proper(seq):
        return np.minimum(np.abs(mid), np.abs(np.pi - mid))
    return np.pi / 2 - np.abs(mid)


# --------------------------------------------------------------- references


def elemental_matrix(axis: int, t) -> np.ndarray:
    """``R_x``, ``R_y``, ``R_z`` (seed eqs. 1-3), shape ``t.shape + (3, 3)``."""
    t = np.asarray(t, np.float64)
    c, s = np.cos(t), np.sin(t)
    o, z = np.ones_like(t), np.zeros_like(t)
    rows = {
        0: [[o, z, z], [z, c, -s], [z, s, c]],
        1: [[c, z, s], [z, o, z], [-s, z, c]],
        2: [[c, -s, z], [s, c, z], [z, z, o]],
    }[axis]
    return np.moveaxis(np.array(rows), (0, 1), (-2, -1))


def hand_matrix(seq: str, angles) -> np.ndarray:
    """Extrinsic ``"abc"``: ``R_c(c) R_b(b) R_a(a)``;
    intrinsic ``"ABC"``: ``R_A(a) R_B(b) R_C(c)``; the same for 1 or 2 axes
    (``angles[..., n]`` turns about ``seq[n]``)."""
    angles = np.asarray(angles, np.float64)
    m = [elemental_matrix("xyz".index(ch), angles[..., n]) for n, ch in enumerate(seq.lower())]
    return functools.reduce(np.matmul, m[::-1] if seq.islower() else m)


def quat_matrix(q) -> np.ndarray:
    """Rotation matrix of a unit quaternion ``[x, y, z, w]`` (float64)."""
    x, y, z, w = np.moveaxis(np.asarray(q, np.float64), -1, 0)
    return np.moveaxis(
        np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        ),
        (0, 1),
        (-2, -1),
    )


def rot_err(q1, q2) -> np.ndarray:
    """Angle (rad) of the rotation between quaternions ``q1`` and ``q2`` (any sign).

    ``s q2 − q1`` (``s`` the sign of ``q1·q2``) is computed exactly (the
    components nearly cancel), and the rotation angle is twice its part
    orthogonal to ``q1``: the radial part only measures a norm defect. So the
    result is accurate to a small fraction of eps, unlike ``2 atan2(‖v‖, |w|)``
    of a float64 product ``q1* ⊗ q2``, which has an absolute error of ~1 eps.
    """
    q1 = np.asarray(q1, np.float64)
    q2 = np.asarray(q2, np.float64)
    s = np.where(np.sum(q1 * q2, axis=-1) < 0, -1.0, 1.0)[..., None]
    diff = s * q2 - q1
    u = q1 / np.linalg.norm(q1, axis=-1, keepdims=True)
    t = diff - np.sum(diff * u, axis=-1, keepdims=True) * u
    return 2 * np.linalg.norm(t, axis=-1) / np.linalg.norm(q2, axis=-1)


def ang_diff(a, b) -> np.ndarray:
    """``|a − b|`` modulo 2π, in [0, π] (float64). For nearby angles the
    difference is taken as is: reducing a tiny negative difference modulo 2π
    first would round it to a multiple of ulp(2π) ≈ 4 eps."""
    r = np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64))
    r = np.where(r > 2 * np.pi, np.remainder(r, 2 * np.pi), r)
    return np.where(r > np.pi, 2 * np.pi - r, r)


def quat_from_halves(seq: str, hab, hcd, tp, tm) -> np.ndarray:
    """The unit quaternion whose permuted components (Bernardes & Viollet, 2022)
    are ``a + ib = hab·e^{i tp}`` and ``c + id = hcd·e^{i tm}``.

    Its middle Euler angle is ``2 atan2(hcd, hab)`` (minus π/2 for Tait–Bryan)
    and ``tp ± tm`` are the outer ones (:func:`euler_of_halves`). ``hcd = 0`` or
    ``hab = 0`` is an exact lock (the lock components are exact zeros or exact
    opposites); ``hcd = sin(δ/2)`` is at distance ``δ`` from lock, with no
    rounding of ``lock ± δ``.
    """
    i, j, k, proper, sign = _algorithm_axes(seq)
    hab, hcd, tp, tm = np.broadcast_arrays(*[np.asarray(v, np.float64) for v in (hab, hcd, tp, tm)])
    a, b = hab * np.cos(tp), hab * np.sin(tp)
    c, d = hcd * np.cos(tm), hcd * np.sin(tm)
    q = np.empty(a.shape + (4,))
    if proper:
        q[..., 3], q[..., i], q[..., j], q[..., k] = a, b, c, sign * d
    else:  # inverse of a = w − q_j, b = q_i + s q_k, c = q_j + w, d = s q_k − q_i
        q[..., 3], q[..., j] = (a + c) / 2, (c - a) / 2
        q[..., i], q[..., k] = (b - d) / 2, sign * (b + d) / 2
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def euler_of_halves(seq: str, beta, tp, tm) -> np.ndarray:
    """Euler angles (sequence order) of :func:`quat_from_halves` with
    ``(hab, hcd) = (cos(β/2), sin(β/2))``."""
    _, _, _, proper, sign = _algorithm_axes(seq)
    t1, t3 = tp - tm, tp + tm
    mid = beta if proper else beta - np.pi / 2
    if not proper:
        t3 = sign * t3
    out = [t1, mid, t3] if seq.islower() else [t3, mid, t1]
    return np.stack(np.broadcast_arrays(*out), axis=-1)


def lock_ladder(seq: str, n: int, rng):
    """``n`` quaternions with random outer angles for each distance from lock:
    exactly at lock, and ``lock ± 10^-k`` for k in :data:`KS`, at both locks.

    Returns float64 unit quaternions ``(m, 4)``, the distance from lock ``(m,)``
    and an exact-lock flag ``(m,)``.
    """
    qs, dist, exact = [], [], []
    deltas = [0.0] + [10.0**-k for k in KS]
    for delta, near_pi, sgn in itertools.product(deltas, (False, True), (1.0, -1.0)):
        if delta == 0.0 and sgn < 0:
            continue
        small, big = sgn * np.sin(delta / 2), np.cos(delta / 2)
        hab, hcd = (small, big) if near_pi else (big, small)
        tp, tm = rng.uniform(-np.pi, np.pi, (2, n))
        qs.append(quat_from_halves(seq, hab, hcd, tp, tm))
        dist.append(np.full(n, delta))
        exact.append(np.full(n, delta == 0.0))
    return np.concatenate(qs), np.concatenate(dist), np.concatenate(exact)


def principal_angles(seq: str, n: int, rng, margin: float) -> np.ndarray:
    """Angles in the principal ranges with the middle at least ``margin`` from lock."""
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    lo, hi = lock_values(seq)
    a[:, 1] = rng.uniform(lo + margin, hi - margin, n)
    return a


def scipy_as_euler(q, seq: str) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy's global gimbal-lock warning
        return Rotation.from_quat(np.asarray(q, np.float64)).as_euler(seq)


def rebuild_err_eps(r: SO3, seq: str, angles) -> np.ndarray:
    """Rebuild error of ``angles`` for the rotations ``r``, in eps of ``r.dtype``."""
    back = SO3.from_euler(seq, angles)
    assert back.dtype == r.dtype
    return rot_err(r.as_quat(), back.as_quat()) / EPS[r.dtype.type]


# ------------------------------------------------------------ the reference


@pytest.mark.parametrize("seq", SEQS)
def test_lock_construction_matches_hand_built_matrices(seq):
    """The test's quaternion construction is the Euler rotation it claims to be."""
    rng = np.random.default_rng(seed("halves", seq))
    beta = rng.uniform(0, np.pi, 50)
    tp, tm = rng.uniform(-np.pi, np.pi, (2, 50))
    q = quat_from_halves(seq, np.cos(beta / 2), np.sin(beta / 2), tp, tm)
    m = hand_matrix(seq, euler_of_halves(seq, beta, tp, tm))
    np.testing.assert_allclose(quat_matrix(q), m, rtol=0, atol=1e-14)


# --------------------------------------------------------------- from_euler


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_from_euler_matches_scipy_and_hand_built(seq, dtype):
    rng = np.random.default_rng(seed("from", seq, dtype))
    angles = rng.uniform(-2 * np.pi, 2 * np.pi, (300, 3)).astype(dtype)
    r = SO3.from_euler(seq, angles)
    assert r.dtype == dtype and r.shape == (300,)
    a64 = angles.astype(np.float64)
    atol = 4 * EPS[dtype]
    m = r.as_matrix()
    np.testing.assert_allclose(m, hand_matrix(seq, a64), rtol=0, atol=atol)
    np.testing.assert_allclose(m, Rotation.from_euler(seq, a64).as_matrix(), rtol=0, atol=atol)
    # quaternions agree up to sign, as rotations to rounding
    err = rot_err(Rotation.from_euler(seq, a64).as_quat(), r.as_quat()) / EPS[dtype]
    assert err.max() <= 3.0


def test_from_euler_integer_angles_give_float64():
    r = SO3.from_euler("xyz", [1, 2, 3])
    assert r.dtype == np.float64
    np.testing.assert_allclose(r.as_matrix(), hand_matrix("xyz", [1, 2, 3]), atol=1e-15)


# ----------------------------------------------------------------- as_euler


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_round_trip_in_principal_ranges(seq, dtype):
    """as_euler(from_euler(angles)) == angles inside the principal ranges.

    The outer angles are conditioned like 1/sin(distance from lock), so the
    bound is ``C eps π / sin(d)``; with ``d ≥ 0.3`` that is at most ~5 eps π.
    Measured: 0.64 eps π (2 eps) on the middle angle and 0.64 cond eps π on the
    outer ones, for both dtypes.
    """
    rng = np.random.default_rng(seed("round", seq, dtype))
    angles = principal_angles(seq, 2000, rng, margin=0.3).astype(dtype)
    out, mask = SO3.from_euler(seq, angles).as_euler(seq, return_gimbal_lock=True)
    assert out.dtype == dtype and not mask.any()
    err = np.abs(out.astype(np.float64) - angles) / (EPS[dtype] * np.pi)
    cond = 1 / np.sin(lock_distance(seq, angles))
    assert (err[:, 1] <= 1.0).all()
    assert (err[:, [0, 2]] <= 1.5 * cond[:, None]).all()


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_as_euler_matches_scipy_away_from_lock(seq, dtype):
    rng = np.random.default_rng(seed("scipy", seq, dtype))
    r = SO3.random(3000, rng=rng, dtype=dtype)
    out, mask = r.as_euler(seq, return_gimbal_lock=True)
    ref = scipy_as_euler(r.as_quat(), seq)  # float64 of the same quaternions
    d = lock_distance(seq, ref)
    far = d > 1e-3
    assert far.mean() > 0.99
    assert not mask[d > 2 * LOCK_TOL[dtype]].any()
    err = ang_diff(out, ref)[far] / (EPS[dtype] * np.pi)
    cond = 1 / np.sin(d[far])
    assert (err[:, 1] <= 1.0).all()
    assert (err[:, [0, 2]] <= 2.5 * cond[:, None]).all()  # measured 1.6 (float64)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_output_ranges(seq, dtype):
    rng = np.random.default_rng(seed("ranges", seq, dtype))
    q_lock, _, _ = lock_ladder(seq, 20, rng)
    q = np.concatenate([SO3.random(5000, rng=rng).as_quat(), q_lock, -q_lock])
    r = SO3.from_quat(q.astype(dtype))
    out, _ = r.as_euler(seq, return_gimbal_lock=True)
    pi = dtype(np.pi)
    assert out.dtype == dtype
    assert (np.abs(out[:, [0, 2]]) <= pi).all()
    if is_proper(seq):
        assert ((out[:, 1] >= 0) & (out[:, 1] <= pi)).all()
    else:
        assert (np.abs(out[:, 1]) <= dtype(np.pi / 2)).all()
    deg, _ = r.as_euler(seq, degrees=True, return_gimbal_lock=True)
    assert (np.abs(deg) <= 180).all()


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_q_and_minus_q_give_the_same_angles(seq, dtype):
    rng = np.random.default_rng(seed("sign", seq, dtype))
    q_lock, _, _ = lock_ladder(seq, 5, rng)
    q = np.concatenate([SO3.random(500, rng=rng).as_quat(), q_lock]).astype(dtype)
    a, m = SO3.from_quat(q).as_euler(seq, return_gimbal_lock=True)
    b, n = SO3.from_quat(-q).as_euler(seq, return_gimbal_lock=True)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(m, n)


# ------------------------------------------------------------- gimbal lock


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_rebuild_at_and_near_lock(seq, dtype):
    """At lock and within 10^-k of it (k = 1..16, both locks, both sides), and
    for random rotations, the angles rebuild the input to machine precision."""
    rng = np.random.default_rng(seed("rebuild", seq, dtype))
    q_lock, dist, _ = lock_ladder(seq, 60, rng)
    q = np.concatenate([q_lock, SO3.random(2000, rng=rng).as_quat()])
    r = SO3.from_quat(q.astype(dtype))
    angles, mask = r.as_euler(seq, return_gimbal_lock=True)
    err = rebuild_err_eps(r, seq, angles)
    worst = int(np.argmax(err))
    assert err.max() <= REBUILD_EPS, (
        f"{seq} {np.dtype(dtype)}: {err.max():.2f} eps at {angles[worst]}"
        + (f" (distance {dist[worst]:g} from lock)" if worst < len(dist) else "")
    )
    assert mask[: len(dist)][dist <= LOCK_TOL[dtype] / 2].all()


@pytest.mark.parametrize("seq", SEQS)
def test_scipy_is_off_in_its_lock_window_liekit_is_not(seq):
    """1e-8 from lock scipy sets the third angle to zero: ~1e7 eps off."""
    rng = np.random.default_rng(seed("window", seq))
    delta = 1e-8
    tp, tm = rng.uniform(-np.pi, np.pi, (2, 200))
    q = np.concatenate(
        [
            quat_from_halves(seq, np.cos(delta / 2), np.sin(delta / 2), tp, tm),
            quat_from_halves(seq, np.sin(delta / 2), np.cos(delta / 2), tp, tm),
        ]
    )
    r = SO3.from_quat(q)
    angles, mask = r.as_euler(seq, return_gimbal_lock=True)
    assert mask.all()
    ours = rebuild_err_eps(r, seq, angles)
    assert ours.max() <= REBUILD_EPS
    theirs = (
        rot_err(q, Rotation.from_euler(seq, scipy_as_euler(q, seq)).as_quat()) / EPS[np.float64]
    )
    if np.median(theirs) <= 1e3:
        pytest.skip(
            f"scipy's as_euler is accurate near lock now (median {np.median(theirs):.3g} eps)"
        )
    assert np.median(theirs) > 1e3 and theirs.max() > 1e6


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_gimbal_lock_mask(seq, dtype):
    """The mask is True exactly within the documented tolerance of lock."""
    tol = LOCK_TOL[dtype]
    rng = np.random.default_rng(seed("mask", seq, dtype))
    deltas = np.array([0.0, tol / 2, 2 * tol, 0.3] + [10.0**-k for k in KS])
    deltas = deltas[(deltas <= tol / 2) | (deltas >= 2 * tol)]  # away from the threshold
    n = 8
    d = np.repeat(deltas, n)
    tp, tm = rng.uniform(-np.pi, np.pi, (2, d.size))
    sgn = rng.choice([-1.0, 1.0], d.size)
    small, big = sgn * np.sin(d / 2), np.cos(d / 2)
    q = np.concatenate(
        [quat_from_halves(seq, big, small, tp, tm), quat_from_halves(seq, small, big, tp, tm)]
    )
    expected = np.concatenate([d, d]) <= tol
    r = SO3.from_quat(q.astype(dtype)).reshape(2, -1)
    angles, mask = r.as_euler(seq, return_gimbal_lock=True)
    assert mask.shape == r.shape == (2, d.size) and mask.dtype == bool
    np.testing.assert_array_equal(mask.ravel(), expected)
    assert rebuild_err_eps(r, seq, angles).max() <= REBUILD_EPS


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_exact_lock(seq, dtype):
    """Exactly at lock: mask True, middle angle exactly at lock, third angle 0
    (scipy's convention), the same angles as scipy, and they rebuild the input."""
    rng = np.random.default_rng(seed("exact", seq, dtype))
    tp, tm = rng.uniform(-np.pi, np.pi, (2, 100))
    lo, hi = lock_values(seq)
    for hab, hcd, lock in [(1.0, 0.0, lo), (0.0, 1.0, hi)]:
        r = SO3.from_quat(quat_from_halves(seq, hab, hcd, tp, tm).astype(dtype))
        angles, mask = r.as_euler(seq, return_gimbal_lock=True)
        assert mask.all()
        assert (angles[:, 2] == 0).all()
        assert (angles[:, 1] == dtype(lock)).all()
        assert rebuild_err_eps(r, seq, angles).max() <= REBUILD_EPS
        ref = scipy_as_euler(r.as_quat(), seq)
        assert (ang_diff(angles, ref) <= 2 * EPS[dtype] * np.pi).all()


@pytest.mark.parametrize("seq", ["zxz", "ZXZ", "xyx", "YXY"])
def test_subnormal_distance_from_lock(seq):
    """A lock component of 5e-324 (the smallest subnormal) still rebuilds."""
    i, j, k, _, _ = _algorithm_axes(seq)
    for lock_axes, others in [((j, k), (3, i)), ((3, i), (j, k))]:
        q = np.zeros(4)
        q[lock_axes[0]] = 5e-324
        q[others[0]], q[others[1]] = 0.6, 0.8
        r = SO3.from_quat(q)
        angles, mask = r.as_euler(seq, return_gimbal_lock=True)
        assert mask
        assert rebuild_err_eps(r, seq, angles) <= REBUILD_EPS


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_gimbal_lock_warning(seq, dtype):
    lo, _ = lock_values(seq)
    free = SO3.from_euler(seq, np.array([[0.1, (lo + 0.7), 0.2]] * 3, dtype))
    locked = SO3.concatenate([free, SO3.from_euler(seq, np.array([[0.3, lo, 0.4]], dtype))])
    with pytest.warns(GimbalLockWarning, match="1 element"):
        out = locked.as_euler(seq)
    assert out.shape == (4, 3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        free.as_euler(seq)
        _, mask = locked.as_euler(seq, return_gimbal_lock=True)
    np.testing.assert_array_equal(mask, [False, False, False, True])


# ------------------------------------------------------- shapes and options


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("shape", [(), (5,), (2, 3), (0,)])
@pytest.mark.parametrize("seq", ["xyz", "ZXZ", "yzy", "XZY"])
def test_batch_shapes(seq, shape, dtype):
    rng = np.random.default_rng(seed("shape", seq, shape, dtype))
    angles = principal_angles(seq, int(np.prod(shape)), rng, 0.3).reshape(shape + (3,))
    angles = angles.astype(dtype)
    r = SO3.from_euler(seq, angles)
    assert r.shape == shape and r.dtype == dtype
    flat = SO3.from_euler(seq, angles.reshape(-1, 3))
    np.testing.assert_array_equal(r.as_quat().reshape(-1, 4), flat.as_quat())
    out, mask = r.as_euler(seq, return_gimbal_lock=True)
    assert out.shape == shape + (3,) and out.dtype == dtype
    assert np.shape(mask) == shape and np.asarray(mask).dtype == bool
    assert not np.any(mask)
    np.testing.assert_allclose(out, angles, rtol=0, atol=40 * EPS[dtype])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_array_equal(r.as_euler(seq), out)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_degrees(seq, dtype):
    rng = np.random.default_rng(seed("deg", seq, dtype))
    angles = principal_angles(seq, 50, rng, 0.3).astype(dtype)
    deg = np.rad2deg(angles)
    r = SO3.from_euler(seq, angles)
    r_deg = SO3.from_euler(seq, deg, degrees=True)
    assert r_deg.dtype == dtype
    ref = Rotation.from_euler(seq, deg.astype(np.float64), degrees=True).as_quat()
    # the degree-to-radian conversion rounds in the dtype, scipy's in float64
    assert (rot_err(ref, r_deg.as_quat()) <= 4 * EPS[dtype]).all()
    out, mask = r.as_euler(seq, return_gimbal_lock=True)
    out_deg, mask_deg = r.as_euler(seq, degrees=True, return_gimbal_lock=True)
    assert out_deg.dtype == dtype
    np.testing.assert_array_equal(out_deg, np.rad2deg(out))
    np.testing.assert_array_equal(mask_deg, mask)
    ref = Rotation.from_quat(r.as_quat().astype(np.float64)).as_euler(seq, degrees=True)
    cond = 1 / np.sin(lock_distance(seq, angles))
    assert (np.abs(out_deg - ref) <= 2.5 * 180 * EPS[dtype] * cond[:, None]).all()


# ---------------------------------------------------------------- errors


@pytest.mark.parametrize("seq", SEQS + ["xyx", "XYX", "zxz"])
def test_valid_sequences(seq):
    r = SO3.from_euler(seq, [0.1, 0.2, 0.3])
    assert r.as_euler(seq).shape == (3,)


@pytest.mark.parametrize(
    ("seq", "why"),
    [
        ("xxy", "two consecutive axes are equal"),
        ("xyy", "two consecutive axes are equal"),
        ("XXY", "two consecutive axes are equal"),
        ("xyzz", "it has 4 characters"),
        ("", "it has 0 characters"),
        ("xYz", "it mixes lowercase and uppercase"),
        ("abc", "it has a letter other than x, y, z"),
        ("xyw", "it has a letter other than x, y, z"),
        ("zz", "two consecutive axes are equal"),
        ("YY", "two consecutive axes are equal"),
        ("Xy", "it mixes lowercase and uppercase"),
        ("xw", "it has a letter other than x, y, z"),
        ("w", "it has a letter other than x, y, z"),
        ("X ", "it has a letter other than x, y, z"),
    ],
)
def test_invalid_sequences(seq, why):
    """Every sequence scipy's ``from_euler`` rejects (ValueError) is rejected,
    naming the reason; ``from_euler`` takes 1 to 3 axes, ``as_euler`` only 3."""
    pattern = f"invalid Euler sequence {seq!r}: {why}".replace("'", '"')
    with pytest.raises(ValueError):
        Rotation.from_euler(seq, np.zeros(max(len(seq), 1)))
    with pytest.raises(ValueError, match=pattern + "; expected 1 to 3 axis letters"):
        SO3.from_euler(seq, np.zeros(max(len(seq), 1)))
    if len(seq) != 3:  # as_euler checks the length first
        pattern = f'invalid Euler sequence "{seq}": it has {len(seq)} characters; expected 3 axis'
    with pytest.raises(ValueError, match=pattern):
        SO3.identity().as_euler(seq)
    with pytest.raises(ValueError, match=pattern):
        SO3.identity().as_euler(seq, return_gimbal_lock=True)


@pytest.mark.parametrize("seq", SHORT_SEQS)
def test_as_euler_takes_three_axes_only(seq):
    """scipy's ``as_euler`` has no 1- or 2-axis form (ValueError); neither has liekit's."""
    with pytest.raises(ValueError, match="Expected 3 axes"):
        Rotation.identity().as_euler(seq)
    pattern = f'invalid Euler sequence "{seq}": it has {len(seq)} characters; expected 3 axis'
    with pytest.raises(ValueError, match=pattern):
        SO3.identity().as_euler(seq)
    with pytest.raises(ValueError, match=pattern):
        SO3.random(4, rng=0).as_euler(seq, return_gimbal_lock=True)


def test_sequence_must_be_a_string():
    with pytest.raises(TypeError, match="seq must be a string"):
        SO3.from_euler(["x", "y", "z"], [0.1, 0.2, 0.3])
    with pytest.raises(TypeError, match="seq must be a string"):
        SO3.identity().as_euler(None)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_angles(bad, dtype):
    a = np.zeros((3, 3), dtype)
    a[1, 2] = bad
    with pytest.raises(ValueError, match=r"angles at index \(1,\) has a NaN or infinite"):
        SO3.from_euler("xyz", a)
    with pytest.raises(ValueError, match=r"angles at index \(1,\) has a NaN or infinite"):
        SO3.from_euler("ZYZ", a, degrees=True)
    b = np.zeros((2, 2, 3), dtype)
    b[1, 0, 0] = bad
    with pytest.raises(ValueError, match=r"angles at index \(1, 0\) has a NaN or infinite"):
        SO3.from_euler("zxz", b)
    with pytest.raises(ValueError, match="angles has a NaN or infinite"):
        SO3.from_euler("xyz", np.array([0.0, bad, 0.0], dtype))


@pytest.mark.parametrize("shape", [(), (2,), (4,), (2, 4), (3, 1)])
def test_wrong_angle_shapes(shape):
    with pytest.raises(ValueError, match=r"angles must have shape \(\.\.\., 3\)"):
        SO3.from_euler("xyz", np.zeros(shape))


# ----------------------------------------------------- 1- and 2-axis sequences


@pytest.mark.parametrize("degrees", [False, True])
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SHORT_SEQS)
def test_short_sequences_match_scipy_and_hand_built(seq, dtype, degrees):
    """``from_euler`` of a 1- or 2-axis sequence, a batch ``(N, len(seq))``,
    against scipy and the product of elemental matrices."""
    rng = np.random.default_rng(seed("short", seq, dtype, degrees))
    rad = rng.uniform(-2 * np.pi, 2 * np.pi, (300, len(seq)))
    angles = (np.rad2deg(rad) if degrees else rad).astype(dtype)
    r = SO3.from_euler(seq, angles, degrees=degrees)
    assert r.dtype == dtype and r.shape == (300,)
    ref = Rotation.from_euler(seq, angles.astype(np.float64), degrees=degrees)
    a64 = angles.astype(np.float64)
    a64 = np.deg2rad(a64) if degrees else a64
    atol = 4 * EPS[dtype]
    m = r.as_matrix()
    np.testing.assert_allclose(m, hand_matrix(seq, a64), rtol=0, atol=atol)
    np.testing.assert_allclose(m, ref.as_matrix(), rtol=0, atol=atol)
    # the degree-to-radian conversion rounds in the dtype, scipy's in float64
    err = rot_err(ref.as_quat(), r.as_quat()) / EPS[dtype]
    assert err.max() <= (4.0 if degrees else 3.0)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SHORT_SEQS)
def test_short_sequences_are_products_of_elementals(seq, dtype):
    """1 axis: the elemental rotation (``rx``, ``ry``, ``rz``); 2 axes
    ``"ab"``: ``R_b(β) ∘ R_a(α)`` (extrinsic), ``"AB"``: ``R_A(α) ∘ R_B(β)``
    (intrinsic), for a batch and for one rotation."""
    elem = {"x": SO3.rx, "y": SO3.ry, "z": SO3.rz}
    rng = np.random.default_rng(seed("elem", seq, dtype))
    angles = rng.uniform(-2 * np.pi, 2 * np.pi, (200, len(seq))).astype(dtype)
    rs = [elem[ch](angles[:, n]) for n, ch in enumerate(seq.lower())]
    ref = rs[0] if len(seq) == 1 else (rs[1] @ rs[0] if seq.islower() else rs[0] @ rs[1])
    r = SO3.from_euler(seq, angles)
    assert r.dtype == ref.dtype == dtype
    assert (rot_err(ref.as_quat(), r.as_quat()) <= 2 * EPS[dtype]).all()
    one = SO3.from_euler(seq, angles[7])
    assert one.shape == () and one.dtype == dtype
    assert rot_err(ref[7].as_quat(), one.as_quat()) <= 2 * EPS[dtype]


#: Angle shapes tried with every sequence length; scipy decides which are valid.
ANGLE_SHAPES = [(), (1,), (2,), (3,), (1, 1), (4, 1), (1, 2), (4, 2), (4, 3), (2, 3, 1)]
ANGLE_SHAPES += [(2, 3, 2), (2, 3, 3), (0,), (0, 1), (0, 2), (0, 3), (2, 0), (2, 4)]


@pytest.mark.parametrize("degrees", [False, True])
@pytest.mark.parametrize("shape", ANGLE_SHAPES)
@pytest.mark.parametrize("seq", ["z", "X", "zy", "XY", "xyz", "ZXZ"])
def test_angle_shapes_as_scipy(seq, shape, degrees):
    """The result shape is scipy's (``atleast_1d(angles).shape[:-1]``, the last
    axis of length ``len(seq)``): a scalar only for one axis, ``(1,)`` one
    rotation, ``(N, 1)`` N rotations; whatever scipy rejects raises ValueError."""
    rng = np.random.default_rng(seed("shapes", seq, shape))
    angles = rng.uniform(-3, 3, shape)
    try:
        ref = Rotation.from_euler(seq, angles, degrees=degrees)
    except ValueError:
        n = len(seq)
        with pytest.raises(ValueError, match=rf"angles must have shape \(\.\.\., {n}\)"):
            SO3.from_euler(seq, angles, degrees=degrees)
        return
    r = SO3.from_euler(seq, angles, degrees=degrees)
    assert r.shape == ref.as_quat().shape[:-1]
    assert (rot_err(ref.as_quat(), r.as_quat()) <= 4 * EPS[np.float64]).all()


def test_short_sequence_inputs():
    """Python scalars and lists, integers (float64), float32 (kept), degrees."""
    r = SO3.from_euler("z", 90, degrees=True)
    assert r.shape == () and r.dtype == np.float64
    np.testing.assert_allclose(r.as_matrix(), [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)
    assert SO3.from_euler("Y", [1]).shape == ()
    assert SO3.from_euler("x", [[1], [2], [3]]).shape == (3,)
    assert SO3.from_euler("zy", [1, 2]).dtype == np.float64
    for deg in [False, True]:
        assert SO3.from_euler("x", np.float32(0.5), degrees=deg).dtype == np.float32
        assert SO3.from_euler("xz", np.ones((2, 2), np.float32), degrees=deg).dtype == np.float32
        assert SO3.from_euler("XZ", np.ones((2, 2), ">f4"), degrees=deg).dtype == np.float32
    strided = np.arange(12.0).reshape(3, 4)[:, ::2]  # (3, 2), not C-contiguous
    np.testing.assert_array_equal(
        SO3.from_euler("ZX", strided).as_quat(),
        SO3.from_euler("ZX", np.ascontiguousarray(strided)).as_quat(),
    )
    with pytest.raises(ValueError, match=r"angles must have shape \(\.\.\., 1\)"):
        SO3.from_euler("z", [0.1, 0.2])  # scipy >= 1.17: (N, 1) for N rotations
    with pytest.raises(ValueError, match=r"angles must have shape \(\.\.\., 2\)"):
        SO3.from_euler("zy", 0.1)
    with pytest.raises(TypeError, match="real numbers"):
        SO3.from_euler("zy", [1j, 0])


@pytest.mark.parametrize("bad", [np.nan, np.inf])
@pytest.mark.parametrize("seq", ["x", "ZY"])
def test_short_sequence_non_finite_angles(seq, bad):
    a = np.zeros((3, len(seq)))
    a[1, -1] = bad
    with pytest.raises(ValueError, match=r"angles at index \(1,\) has a NaN or infinite"):
        SO3.from_euler(seq, a)
    with pytest.raises(ValueError, match="angles has a NaN or infinite"):
        SO3.from_euler(seq, a[1], degrees=True)


@pytest.mark.parametrize("seq", SEQS)
def test_liekit_scipy_lock_window_keeps_liekit_accuracy(seq):
    """``liekit.scipy.Rotation.as_euler`` warns in scipy's lock window (the
    same category) and returns liekit's exact angles: they rebuild the
    rotation to machine precision at lock and 1e-9 … 5e-8 from it, where
    scipy's (third angle zeroed in the whole window) are up to ~1e8 eps off.
    Exactly at lock both set the third angle to zero."""
    import liekit.scipy as lks

    rng = np.random.default_rng(seed("lks-window", seq))
    qs = []
    for delta in (0.0, 1e-9, 1e-8, 5e-8):
        tp, tm = rng.uniform(-np.pi, np.pi, (2, 100))
        qs.append(quat_from_halves(seq, np.cos(delta / 2), np.sin(delta / 2), tp, tm))
        qs.append(quat_from_halves(seq, np.sin(delta / 2), np.cos(delta / 2), tp, tm))
    q = np.concatenate(qs)
    with pytest.warns(UserWarning, match="Gimbal lock detected"):
        angles = lks.Rotation.from_quat(q).as_euler(seq)
    third = 2  # the last in sequence order, extrinsic or intrinsic (scipy's)
    at_lock = np.zeros(len(q), bool)
    at_lock[:200] = True  # the first two blocks: distance 0
    assert np.all(angles[at_lock, third] == 0.0)  # scipy's convention at lock
    ours = rebuild_err_eps(SO3.from_quat(q), seq, angles)
    assert ours.max() <= REBUILD_EPS, ours.max()
    s = scipy_as_euler(q, seq)
    theirs = rot_err(q, SO3.from_euler(seq, s).as_quat()) / EPS[np.float64]
    assert np.all(s[:, third] == 0.0)
    # scipy off by about the distance from lock (1e-8 rad: ~4.5e7 eps)
    assert theirs[~at_lock].max() > 1e6
