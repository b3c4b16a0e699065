"""Accuracy of SO3 against an independent high-precision reference (mpmath).

The requirement: on random axes with angles 0, 1e-300, 1e-299, …, 1e-1 (every
power of ten), π − 10^-k (k = 1 … 15) and exactly π, exp, log, quaternion ↔
matrix and rotation-vector conversions are within 4 eps in norm-wise relative
error (float64), and within 4 float32-eps on float32 input.

How it is measured (``liekit_ref``: its reference and metrics modules): the
reference takes the exact value of the floating-point input (float32 input:
the exact float32 values) and computes the exact result to 50+ digits; the
error ``‖x − ref‖ / ‖ref‖`` is taken in mpmath against the unrounded
reference, in units of the input type's eps (2^-52 or 2^-23). Quaternions are
compared with the sign of ``±ref`` that is nearer (the same rotation).

float32 angles: 1e-300 … 1e-38 are zero or subnormal in float32, where a
relative error of a few eps cannot exist; float32 uses the powers of ten down
to 1e-37, the smallest in float32's normal range (zero is tested too). The
π − 10^-k angles are rounded to float32, so for k ≥ 8 they become float32(π),
which is *above* π: exp and log then also cross the principal-value boundary.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
from liekit_ref import metrics as M
from liekit_ref import reference as ref
from liekit_ref import wide as W

from liekit import SO3

BOUND = 4.0  # eps; the requirement, never loosened
SEED = 20261213
AXES_PER_ANGLE = 3
DTYPES = [np.float64, np.float32]


def _angles(dtype) -> np.ndarray:
    if dtype == np.float64:
        tiny = [10.0**-k for k in range(300, 0, -1)]
    else:
        tiny = [10.0**-k for k in range(37, 0, -1)]
    near_pi = [np.pi - 10.0**-k for k in range(1, 16)]
    a = np.array([0.0] + tiny + near_pi + [np.pi]).astype(dtype)
    return np.unique(a)


def _unit_axes(rng, n) -> np.ndarray:
    u = rng.standard_normal((n, 3))
    return u / np.linalg.norm(u, axis=1, keepdims=True)


@functools.cache
def _rotvec_data(dtype):
    """Rotation vectors ``θ u`` (rounded to ``dtype``) and their exact Exp."""
    dtype = np.dtype(dtype).type
    rng = np.random.default_rng(SEED)
    angles = np.repeat(_angles(dtype).astype(np.float64), AXES_PER_ANGLE)
    axes = _unit_axes(rng, len(angles))
    w = (angles[:, None] * axes).astype(dtype)
    quats = [ref.exp_quat_mp(x) for x in w]
    mats = [ref.exp_matrix_mp(x) for x in w]
    return w, quats, mats


@functools.cache
def _quat_data(dtype):
    """Unit quaternions (rounded to ``dtype``, random sign) at every test angle,
    plus rotations by exactly π (``w = 0`` exactly)."""
    dtype = np.dtype(dtype).type
    rng = np.random.default_rng(SEED + 1)
    w, quats, _ = _rotvec_data(dtype)
    q = np.array([ref.to_float(x) for x in quats])
    q *= rng.choice([-1.0, 1.0], size=(len(q), 1))
    pi_axes = _unit_axes(rng, 8)
    q_pi = np.concatenate([pi_axes, np.zeros((8, 1))], axis=1)
    q = np.concatenate([q, q_pi]).astype(dtype)
    return q


def _report(errs, what, inputs) -> str:
    i = int(np.argmax(errs))
    return f"{what}: max error {errs[i]:.3g} eps at input {inputs[i]!r}"


def _check(errs, what, inputs):
    errs = np.asarray(errs)
    bad = ~np.isfinite(errs)
    assert not bad.any(), f"{what}: non-finite error at input {inputs[int(np.argmax(bad))]!r}"
    assert errs.max() <= BOUND, _report(errs, what, inputs)


# ------------------------------------------------- the reference itself


def test_reference_is_self_consistent():
    """Guards the yardstick: two independent formulas agree to ~1e-45, log
    inverts exp, and the polar factor of R(I + S) with S symmetric is R."""
    from mpmath import mp, mpf

    rng = np.random.default_rng(SEED + 20)
    tight = mpf(10) ** -40
    for theta in [1e-300, 1e-8, 0.5, 2.0, np.pi - 1e-12]:
        w = theta * _unit_axes(rng, 1)[0]
        q = ref.exp_quat_mp(w)
        a = ref.quat_to_matrix_mp(q)  # homogeneous quaternion formula
        b = ref.exp_matrix_mp(w)  # Rodrigues
        assert max(abs(a[i][j] - b[i][j]) for i in range(3) for j in range(3)) < tight
        back = ref.log_mp(q)
        assert max(abs(back[i] - mpf(float(w[i]))) for i in range(3)) < tight * theta
        # a float matrix of the rotation maps back to the rotation vector (to rounding)
        r = ref.matrix_to_rotvec_mp(ref.to_float(b))
        assert M.rel_err(w, r, M.EPS64) < 2
        # polar factor: R (I + S) -> R
        with mp.workdps(ref.DPS):
            s = [[mpf(1) / (50 + i + j) for j in range(3)] for i in range(3)]
            m = [
                [b[i][j] + sum(b[i][k] * s[k][j] for k in range(3)) for j in range(3)]
                for i in range(3)
            ]
            p = ref.polar_mp(m)
            assert max(abs(p[i][j] - b[i][j]) for i in range(3) for j in range(3)) < tight


# ---------------------------------------------------------------- exp


@pytest.mark.parametrize("dtype", DTYPES)
def test_exp_quaternion(dtype):
    w, quats, _ = _rotvec_data(dtype)
    eps = M.eps_of(dtype)
    q = SO3.exp(w).as_quat()
    assert q.dtype == dtype
    _check(M.rel_err_batch(q, quats, eps, either_sign=True), "exp -> quat", w)


@pytest.mark.parametrize("dtype", DTYPES)
def test_from_rotvec_quaternion(dtype):
    w, quats, _ = _rotvec_data(dtype)
    q = SO3.from_rotvec(w).as_quat()
    assert q.dtype == dtype
    errs = M.rel_err_batch(q, quats, M.eps_of(dtype), either_sign=True)
    _check(errs, "from_rotvec -> quat", w)


@pytest.mark.parametrize("dtype", DTYPES)
def test_exp_matrix(dtype):
    """Rotation vector -> matrix, against Rodrigues' formula in mpmath."""
    w, _, mats = _rotvec_data(dtype)
    m = SO3.exp(w).as_matrix()
    assert m.dtype == dtype and m.shape == (len(w), 3, 3)
    _check(M.rel_err_batch(m, mats, M.eps_of(dtype)), "exp -> matrix", w)


# ---------------------------------------------------------------- log


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("method", ["log", "as_rotvec"])
def test_log(dtype, method):
    """Quaternion -> rotation vector (principal value); at w = 0 (exactly π)
    either sign is correct."""
    q = _quat_data(dtype)
    refs = [ref.log_mp(x) for x in q]
    out = getattr(SO3.from_quat(q), method)()
    assert out.dtype == dtype
    errs = M.rel_err_batch(out, refs, M.eps_of(dtype), either_sign=q[:, 3] == 0)
    _check(errs, method, q)
    angles = np.linalg.norm(out.astype(np.float64), axis=-1)
    assert np.all(angles <= np.pi * (1 + M.eps_of(dtype)))


@pytest.mark.parametrize("dtype", DTYPES)
def test_log_of_exactly_pi(dtype):
    """``w = 0`` exactly: the angle is π (rounded) and the vector is ±π u."""
    rng = np.random.default_rng(SEED + 2)
    u = _unit_axes(rng, 16)
    q = np.concatenate([u, np.zeros((16, 1))], axis=1).astype(dtype)
    out = SO3.from_quat(q).log()
    refs = [ref.log_mp(x) for x in q]
    _check(M.rel_err_batch(out, refs, M.eps_of(dtype), either_sign=True), "log at pi", q)


# ------------------------------------------------- quaternion <-> matrix


@pytest.mark.parametrize("dtype", DTYPES)
def test_as_matrix(dtype):
    q = _quat_data(dtype)
    refs = [ref.quat_to_matrix_mp(x) for x in q]
    m = SO3.from_quat(q).as_matrix()
    assert m.dtype == dtype
    _check(M.rel_err_batch(m, refs, M.eps_of(dtype)), "quat -> matrix", q)


def _sign_free(refs_q, eps) -> np.ndarray:
    """Elements whose reference quaternion has ``|w| ≤ 4 eps``.

    A quaternion within the 4-eps bound of such a reference may have either
    sign of ``w``, and the principal logarithm jumps from ``θ u`` to ``−θ u``
    (a rotation ``2(π − θ)`` away, i.e. the same rotation to rounding). For
    those elements the rotation vector of a *matrix* is compared with ``±ref``.
    """
    return np.array([abs(float(r[3])) <= BOUND * eps for r in refs_q])


def _check_from_matrix(m, dtype, what):
    eps = M.eps_of(dtype)
    refs_q = [ref.matrix_to_quat_mp(x) for x in m]
    refs_w = [ref.log_mp(x) for x in refs_q]
    r = SO3.from_matrix(m)
    q = r.as_quat()
    assert q.dtype == dtype
    _check(M.rel_err_batch(q, refs_q, eps, either_sign=True), f"{what} -> quat", m)
    errs = M.rel_err_batch(r.as_rotvec(), refs_w, eps, either_sign=_sign_free(refs_q, eps))
    _check(errs, f"{what} -> rotvec", m)


@pytest.mark.parametrize("dtype", DTYPES)
def test_from_matrix_rounded_rotations(dtype):
    """Matrices of the test rotations rounded to ``dtype``; the reference is
    the exact rotation nearest to the rounded matrix (its polar factor)."""
    w, _, mats = _rotvec_data(dtype)
    m = np.array([ref.to_float(x) for x in mats]).astype(dtype)
    _check_from_matrix(m, dtype, "from_matrix")


@pytest.mark.parametrize("dtype", DTYPES)
def test_from_matrix_non_orthogonal(dtype):
    """``M = R + δ E`` (``E`` random, ‖E‖_F = 1) at δ = 1e-15 … 1e-2 (float32:
    1e-7 … 1e-2); the reference is the polar factor ``M (MᵀM)^(-1/2)``."""
    rng = np.random.default_rng(SEED + 3)
    base_angles = [0.0, 1e-12, 1e-6, 1e-3, 1.0, 2.5, np.pi - 1e-6, np.pi]
    deltas = [10.0**-k for k in range(15 if dtype == np.float64 else 7, 1, -1)]
    ms = []
    for theta in base_angles:
        for d in deltas:
            u = _unit_axes(rng, 1)[0]
            e = rng.standard_normal((3, 3))
            r0 = ref.to_float(ref.exp_matrix_mp(theta * u))
            ms.append(r0 + d * e / np.linalg.norm(e))
    m = np.array(ms).astype(dtype)
    _check_from_matrix(m, dtype, "from_matrix(non-orthogonal)")


def test_from_matrix_near_identity_keeps_skew_part():
    """The pitfall named in the design notes: ``U Vᵀ`` of an SVD loses the
    skew part of a near-identity matrix (about 1e7 eps in the log at θ = 1e-8).
    Here θ = 1e-8, 1e-12 and 1e-100 with a symmetric perturbation of 1e-10 on
    top: the rotation vector must keep its full relative precision."""
    rng = np.random.default_rng(SEED + 4)
    ms = []
    for theta in [1e-8, 1e-12, 1e-100]:
        for _ in range(4):
            u = _unit_axes(rng, 1)[0]
            s = rng.standard_normal((3, 3))
            ms.append(ref.to_float(ref.exp_matrix_mp(theta * u)) + 1e-10 * (s + s.T))
    _check_from_matrix(np.array(ms), np.float64, "from_matrix(near identity)")


# -------------------------------------------------------- normalization


@pytest.mark.parametrize("dtype", DTYPES)
def test_from_quat_normalization(dtype):
    """``from_quat(q) = q / ‖q‖`` with the sign kept, for norms 1, 1e±200 and
    1e±300 (float32: 1e±30 and 1e±36, where squares overflow or underflow)."""
    rng = np.random.default_rng(SEED + 5)
    scales = [1.0, 1e200, 1e-200, 1e300, 1e-300] if dtype == np.float64 else [1.0, 1e30, 1e-30]
    if dtype == np.float32:
        scales += [1e36, 1e-36]
    base = np.concatenate([rng.standard_normal((12, 4)), _quat_data(dtype)[::17]])
    base[:3, 3] = 0.0  # w = 0 exactly
    base[3, :3] = 0.0  # identity direction
    q = np.concatenate([base * s for s in scales]).astype(dtype)
    assert np.all(np.isfinite(q)) and np.all(np.any(q != 0, axis=1))
    refs = [ref.normalize_mp(x) for x in q]
    out = SO3.from_quat(q).as_quat()
    assert out.dtype == dtype
    _check(M.rel_err_batch(out, refs, M.eps_of(dtype)), "from_quat", q)


# --------------------------------------------------- magnitude, axis-angle


@pytest.mark.parametrize("dtype", DTYPES)
def test_magnitude(dtype):
    q = _quat_data(dtype)
    refs = [ref.angle_mp(x) for x in q]
    out = np.asarray(SO3.from_quat(q).magnitude())
    assert out.dtype == dtype and out.shape == (len(q),)
    _check(M.rel_err_batch(out, refs, M.eps_of(dtype)), "magnitude", q)


@pytest.mark.parametrize("dtype", DTYPES)
def test_as_axis_angle(dtype):
    """Unit axis ``sign(w) v/‖v‖`` (either sign at w = 0) and angle in [0, π];
    the identity returns the axis ``[1, 0, 0]`` and angle 0."""
    q = _quat_data(dtype)
    axis, angle = SO3.from_quat(q).as_axis_angle()
    assert axis.dtype == dtype and np.asarray(angle).dtype == dtype
    eps = M.eps_of(dtype)
    ident = np.all(q[:, :3] == 0, axis=1)
    assert ident.any()
    np.testing.assert_array_equal(axis[ident], np.tile([1.0, 0.0, 0.0], (ident.sum(), 1)))
    np.testing.assert_array_equal(angle[ident], 0.0)
    rest = ~ident
    refs = [ref.axis_angle_mp(x) for x in q[rest]]
    errs_axis = M.rel_err_batch(axis[rest], [r[0] for r in refs], eps, q[rest, 3] == 0)
    _check(errs_axis, "axis", q[rest])
    errs_angle = M.rel_err_batch(angle[rest], [r[1] for r in refs], eps)
    _check(errs_angle, "angle", q[rest])


# ------------------------------------------- the worst of many random inputs
#
# The fixed angle list above has ~1000 elements per dtype, too few to meet the
# rare worst case of an operation (the old ``1 − 2(y² + z²)`` matrix formula
# reached 5 eps about once in 10^5 random quaternions and never in the list).
# Here 2·10^5 random inputs per dtype are ranked by their error against the same
# exact formulas evaluated in a wider float type (``liekit_ref.wide``), and the
# worst-ranked ones are measured against mpmath.

SCREEN_N = 200_000
SCREEN_TOP = 8


def _screen_angles(rng, n, dtype) -> np.ndarray:
    """A mixture: log-uniform tiny, uniform on [0, π], π − 10^-U(1, 16), π."""
    lo = -300 if dtype == np.float64 else -37
    kind = rng.integers(0, 4, n)
    return np.select(
        [kind == 0, kind == 1, kind == 2],
        [
            10.0 ** rng.uniform(lo, 0, n),
            rng.uniform(0, np.pi, n),
            np.pi - 10.0 ** rng.uniform(-16, -1, n),
        ],
        np.pi,
    )


@functools.cache
def _screen_data(dtype):
    dtype = np.dtype(dtype).type
    rng = np.random.default_rng(SEED + 10)
    n = SCREEN_N
    w = (_screen_angles(rng, n, dtype)[:, None] * _unit_axes(rng, n)).astype(dtype)
    q = W.wide_exp_quat(w, np.float64).astype(dtype)
    q *= rng.choice(np.array([-1, 1], dtype=dtype), size=(n, 1))
    k = n // 50  # rotations by exactly π: w = 0 exactly
    q[:k] = np.concatenate([_unit_axes(rng, k), np.zeros((k, 1))], axis=1).astype(dtype)
    scale = (
        10.0 ** rng.uniform(-200, 200, n)
        if dtype == np.float64
        else 10.0 ** rng.uniform(-30, 30, n)
    )
    qs = (q * scale[:, None].astype(dtype)).astype(dtype)
    min_angle = 1e-2 if dtype == np.float64 else 1e-4  # where the wide polar ranks well
    keep = np.linalg.norm(w.astype(np.float64), axis=1) > min_angle
    wd = W.wide_dtype(dtype) or np.float64
    m = W.wide_quat_to_matrix(W.wide_exp_quat(w[keep], wd), wd)
    # a quarter of them non-orthogonal: M = R + δ E, δ = 10^U(-15, -2), ‖E‖_F = 1
    k = len(m) // 4
    e = rng.standard_normal((k, 3, 3))
    e /= np.linalg.norm(e, axis=(1, 2), keepdims=True)
    m[:k] += (10.0 ** rng.uniform(-15, -2, k))[:, None, None] * e
    m = m.astype(dtype)
    return {"w": w, "q": q, "qs": qs, "m": m}


@functools.cache
def _wide_polar_quat(dtype):
    """``wide_matrix_to_quat`` of the screening matrices (computed once)."""
    return W.wide_matrix_to_quat(_screen_data(dtype)["m"], W.wide_dtype(dtype))


def _pi_mask(q):
    return q[:, 3] == 0


def _near_pi_mask_from_matrix(refq, eps):
    return np.abs(refq[:, 3].astype(np.float64)) <= BOUND * eps


# name: (input key, liekit, wide reference, mpmath reference, either-sign rule)
_SCREEN_OPS = {
    "exp -> quat": ("w", lambda x: SO3.exp(x).as_quat(), W.wide_exp_quat, ref.exp_quat_mp, True),
    "exp -> matrix": (
        "w",
        lambda x: SO3.exp(x).as_matrix(),
        lambda x, wd: W.wide_quat_to_matrix(W.wide_exp_quat(x, wd), wd),
        ref.exp_matrix_mp,
        False,
    ),
    "log": ("q", lambda x: SO3.from_quat(x).log(), W.wide_log, ref.log_mp, "pi"),
    "as_matrix": (
        "q",
        lambda x: SO3.from_quat(x).as_matrix(),
        W.wide_quat_to_matrix,
        ref.quat_to_matrix_mp,
        False,
    ),
    "from_quat": (
        "qs",
        lambda x: SO3.from_quat(x).as_quat(),
        W.wide_normalize,
        ref.normalize_mp,
        False,
    ),
    "magnitude": (
        "q",
        lambda x: np.asarray(SO3.from_quat(x).magnitude()),
        W.wide_angle,
        ref.angle_mp,
        False,
    ),
    "as_axis_angle (axis)": (
        "q",
        lambda x: SO3.from_quat(x).as_axis_angle()[0],
        W.wide_axis,
        lambda x: ref.axis_angle_mp(x)[0],
        "pi",
    ),
    "from_matrix -> quat": (
        "m",
        lambda x: SO3.from_matrix(x).as_quat(),
        lambda x, wd: _wide_polar_quat(x.dtype.type),
        ref.matrix_to_quat_mp,
        True,
    ),
    "from_matrix -> rotvec": (
        "m",
        lambda x: SO3.from_matrix(x).as_rotvec(),
        lambda x, wd: W.wide_log(_wide_polar_quat(x.dtype.type), wd),
        ref.matrix_to_rotvec_mp,
        "matrix",
    ),
}


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("op", list(_SCREEN_OPS))
def test_worst_of_many_random(op, dtype):
    wd = W.wide_dtype(dtype)
    if wd is None:
        pytest.skip("numpy.longdouble is plain double here: no wide type to rank float64 errors")
    key, fn, wide, exact, sign = _SCREEN_OPS[op]
    x = _screen_data(dtype)[key]
    eps = M.eps_of(dtype)
    out = fn(x)
    assert out.dtype == dtype
    r = wide(x, wd)
    if sign == "pi":
        either = _pi_mask(x)
    elif sign == "matrix":
        either = _near_pi_mask_from_matrix(_wide_polar_quat(dtype), eps)
    else:
        either = sign
    screened = W.wide_rel_err(out, r, eps, either)
    assert np.all(np.isfinite(screened)), op
    worst = np.argsort(screened)[-SCREEN_TOP:]
    refs = [exact(x[i]) for i in worst]
    mask = either[worst] if isinstance(either, np.ndarray) else either
    errs = M.rel_err_batch(out[worst], refs, eps, either_sign=mask)
    _check(errs, f"{op} (worst of {len(x)} random)", x[worst])
