"""The seed (``3d-rotation-and-lie-group.md``) pinned by tests, as corrected by
its errata (``ERRATA.md``). Each test names the equation it checks.

Expected values are the seed's own formulas, written out here in NumPy (never
outputs copied from liekit). Where the errata correct the seed, the test checks
the corrected form and, where it is cheap, that the printed form is indeed wrong.
"""

from __future__ import annotations

import numpy as np
import pytest

from liekit import SO3
from liekit import _tutorial as tut

EPS = np.finfo(np.float64).eps
TOL = 8 * EPS  # absolute, for matrices with entries in [-1, 1]
SEED = 20261214


def rng(k=0):
    return np.random.default_rng(SEED + k)


# The elemental rotations (eqs. 1-3) and [ω]× (eq. 6) exactly as printed, built
# once for the tour and the tests.
Rx, Ry, Rz, hat_np = tut.rx, tut.ry, tut.rz, tut.hat


ANGLES = [0.0, 1e-9, 0.3, -0.7, 1.0, np.pi / 2, 2.5, np.pi, -3.0, 5.0]


# --------------------------------------------------------------- eqs. 1-3


@pytest.mark.parametrize(
    ("ctor", "written"),
    [(SO3.rx, Rx), (SO3.ry, Ry), (SO3.rz, Rz)],
    ids=["eq1_rx", "eq2_ry", "eq3_rz"],
)
def test_eqs_1_to_3_elemental_rotations(ctor, written):
    """Eqs. 1–3: ``SO3.rx/ry/rz(a).as_matrix()`` equal the printed matrices,
    one by one and as a batch."""
    for a in ANGLES:
        np.testing.assert_allclose(ctor(a).as_matrix(), written(a), rtol=0, atol=TOL)
    batch = ctor(np.array(ANGLES)).as_matrix()
    assert batch.shape == (len(ANGLES), 3, 3)
    np.testing.assert_allclose(batch, np.array([written(a) for a in ANGLES]), rtol=0, atol=TOL)


def test_eqs_1_to_3_are_active_right_handed():
    """Eqs. 1–3 rotate vectors (active): Rz(π/2) takes x to y, Rx(π/2) takes y
    to z, Ry(π/2) takes z to x (right-handed)."""
    e = np.eye(3)
    np.testing.assert_allclose(SO3.rz(np.pi / 2).act(e[0]), e[1], atol=TOL)
    np.testing.assert_allclose(SO3.rx(np.pi / 2).act(e[1]), e[2], atol=TOL)
    np.testing.assert_allclose(SO3.ry(np.pi / 2).act(e[2]), e[0], atol=TOL)


# ------------------------------------------------------------ eqs. 4 and 5


def eq4_expanded(a, b, g):
    """The expanded matrix of eq. 4, R_xyz(α, β, γ), as printed."""
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    return np.array(
        [
            [cg * cb, cg * sb * sa - ca * sg, sg * sa + cg * ca * sb],
            [cb * sg, cg * ca + sg * sb * sa, ca * sg * sb - cg * sa],
            [-sb, cb * sa, cb * ca],
        ]
    )


def eq5_expanded(a, b, g):
    """The expanded matrix of eq. 5, R_zxy(α, β, γ), as printed."""
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    return np.array(
        [
            [cb * cg + sb * sa * sg, cg * sb * sa - cb * sg, ca * sb],
            [ca * sg, ca * cg, -sa],
            [cb * sa * sg - sb * cg, sb * sg + cb * cg * sa, cb * ca],
        ]
    )


def _euler_triples():
    r = rng(1)
    trip = list(r.uniform(-np.pi, np.pi, (8, 3)))
    trip += [np.array([0.1, np.pi / 2, -0.4]), np.array([0.0, 0.0, 0.0]), np.array([np.pi, 1, 2])]
    return trip


@pytest.mark.parametrize("abg", _euler_triples())
def test_eq4_from_euler_xyz(abg):
    """Eq. 4: ``SO3.from_euler("xyz", [α, β, γ])`` is Rz(γ) Ry(β) Rx(α) (extrinsic,
    angles in sequence order) and equals the seed's expanded matrix; the same
    rotation is the intrinsic "ZYX" with [γ, β, α] (errata)."""
    a, b, g = abg
    product = Rz(g) @ Ry(b) @ Rx(a)
    np.testing.assert_allclose(eq4_expanded(a, b, g), product, atol=TOL)  # the seed's algebra
    m = SO3.from_euler("xyz", [a, b, g]).as_matrix()
    np.testing.assert_allclose(m, product, rtol=0, atol=TOL)
    np.testing.assert_allclose(m, eq4_expanded(a, b, g), rtol=0, atol=TOL)
    np.testing.assert_allclose(SO3.from_euler("ZYX", [g, b, a]).as_matrix(), product, atol=TOL)


@pytest.mark.parametrize("abg", _euler_triples())
def test_eq5_from_euler_zxy(abg):
    """Eq. 5: the seed's R_zxy(α, β, γ) = Ry(β) Rx(α) Rz(γ) — each angle named
    after its axis — is ``SO3.from_euler("zxy", [γ, α, β])`` and equals the
    expanded matrix (5)."""
    a, b, g = abg
    product = Ry(b) @ Rx(a) @ Rz(g)
    np.testing.assert_allclose(eq5_expanded(a, b, g), product, atol=TOL)
    m = SO3.from_euler("zxy", [g, a, b]).as_matrix()
    np.testing.assert_allclose(m, product, rtol=0, atol=TOL)
    np.testing.assert_allclose(m, eq5_expanded(a, b, g), rtol=0, atol=TOL)


def test_eqs_4_5_order_matters():
    """Eqs. 4–5: the two orders give different rotations for generic angles."""
    a, b, g = 0.4, -0.8, 1.1
    assert np.abs(eq4_expanded(a, b, g) - eq5_expanded(a, b, g)).max() > 0.1
    x = SO3.from_euler("xyz", [a, b, g])
    z = SO3.from_euler("zxy", [g, a, b])
    assert not x.isclose(z)


def test_eq4_eq5_batched():
    """Eqs. 4–5 on a batch of shape (3, 4) at once."""
    abg = rng(2).uniform(-3, 3, (3, 4, 3))
    a, b, g = abg[..., 0], abg[..., 1], abg[..., 2]
    m4 = SO3.from_euler("xyz", abg).as_matrix()
    m5 = SO3.from_euler("zxy", abg[..., [2, 0, 1]]).as_matrix()
    assert m4.shape == m5.shape == (3, 4, 3, 3)
    for i in range(3):
        for j in range(4):
            np.testing.assert_allclose(m4[i, j], eq4_expanded(a[i, j], b[i, j], g[i, j]), atol=TOL)
            np.testing.assert_allclose(m5[i, j], eq5_expanded(a[i, j], b[i, j], g[i, j]), atol=TOL)


# ------------------------------------------------------------------- eq. 6


def test_eq6_substitution_into_eqs_4_and_5():
    """Eq. 6 (errata: substitute into (4) and (5), not (8) and (9)): with
    cos ≈ 1, sin a ≈ a and products of sines dropped, both (4) and (5) become
    I + [ω]×. Numerically: the first-order part of each at small t·ω is t[ω]×."""
    w = np.array([0.3, -0.5, 0.8])
    t = 1e-7
    for expanded in (eq4_expanded, eq5_expanded):
        first_order = (expanded(*(t * w)) - np.eye(3)) / t
        np.testing.assert_allclose(first_order, hat_np(w), rtol=0, atol=10 * t)
    # and I + [ω]× is what SO3.hat gives
    np.testing.assert_array_equal(SO3.hat(w), hat_np(w))


@pytest.mark.parametrize(
    "exact",
    [
        lambda w: SO3.exp(w).as_matrix(),
        lambda w: SO3.from_euler("xyz", w).as_matrix(),
        lambda w: SO3.from_euler("zxy", w[[2, 0, 1]]).as_matrix(),
    ],
    ids=["exp", "euler_xyz_eq4", "euler_zxy_eq5"],
)
def test_eq6_small_angle_error_is_second_order(exact):
    """Eq. 6: ``I + [ω]×`` approximates the rotation with an error of order θ²:
    halving θ divides the error by about 4."""
    u = np.array([0.48, -0.6, 0.64])  # unit
    errs = []
    thetas = [0.04 / 2**k for k in range(6)]
    for theta in thetas:
        w = theta * u
        errs.append(np.linalg.norm(np.eye(3) + SO3.hat(w) - exact(w)))
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=0.03)
    assert errs[0] > 1e-4  # the approximation is not exact


# ------------------------------------------------------------------- eq. 7


def test_eq7_product_limit():
    """Eq. 7 (errata: the limit n → ∞ of the product, a finite n only
    approximates): ``(I + [ω]×/n)^n → Exp(ω)`` with error falling like 1/n, so
    error·n is roughly constant over n = 10 … 10⁴."""
    w = np.array([0.9, -1.3, 0.5])
    target = SO3.exp(w).as_matrix()
    ns = [10, 100, 1000, 10000]
    errs = np.array(
        [np.linalg.norm(np.linalg.matrix_power(np.eye(3) + SO3.hat(w) / n, n) - target) for n in ns]
    )
    assert np.all(np.diff(errs) < 0)
    scaled = errs * np.array(ns)
    np.testing.assert_allclose(scaled, scaled[-1], rtol=0.15)
    assert errs[-1] > 1e-5  # n = 10⁴ is still only an approximation


# ------------------------------------------------------------------- eq. 9


def test_eq9_exponential_series():
    """Eq. 9 (errata: the exponent is k): Σₖ [ω]×ᵏ / k! converges to Exp(ω);
    the printed form with a fixed exponent n, Σₖ [ω]×ⁿ / k! = e·[ω]×ⁿ, does not."""
    for w in [np.array([0.2, 0.1, -0.3]), np.array([1.5, -2.0, 0.7]), np.array([0.0, 3.0, 0.1])]:
        k_hat = SO3.hat(w)
        term = np.eye(3)
        total = np.eye(3)
        for k in range(1, 60):
            term = term @ k_hat / k
            total = total + term
        np.testing.assert_allclose(total, SO3.exp(w).as_matrix(), rtol=0, atol=64 * EPS)
        for n in (1, 2):
            wrong = np.e * np.linalg.matrix_power(k_hat, n)
            assert np.abs(wrong - SO3.exp(w).as_matrix()).max() > 0.1


# ------------------------------------------------------------------ eq. 10


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def test_eq10_rodrigues():
    """Eq. 10 (Rodrigues): Exp(θ r) = I + sin θ [r]× + (1 − cos θ) [r]×²."""
    r_ = rng(3)
    for _ in range(20):
        r = _unit(r_.standard_normal(3))
        theta = r_.uniform(0, np.pi)
        k = SO3.hat(r)
        rodrigues = np.eye(3) + np.sin(theta) * k + (1 - np.cos(theta)) * (k @ k)
        np.testing.assert_allclose(SO3.exp(theta * r).as_matrix(), rodrigues, rtol=0, atol=TOL)
        np.testing.assert_allclose(
            SO3.from_axis_angle(r, theta).as_matrix(), rodrigues, rtol=0, atol=TOL
        )


def test_eq10_skew_identities():
    """Eq. 10's identities for a unit r, corrected: r rᵀ = [r]×² + I (the outer
    product; rᵀr is the scalar 1) and [r]×³ = −[r]×."""
    r_ = rng(4)
    for _ in range(20):
        r = _unit(r_.standard_normal(3))
        k = SO3.hat(r)
        np.testing.assert_allclose(np.outer(r, r), k @ k + np.eye(3), rtol=0, atol=4 * EPS)
        np.testing.assert_allclose(k @ k @ k, -k, rtol=0, atol=4 * EPS)
        assert r @ r == pytest.approx(1.0, abs=4 * EPS)


def test_eq10_series_split():
    """Eq. 10's series split: the odd terms of Σ (θ[r]×)ᵏ/k! sum to sin θ [r]×
    (θ − θ³/3! + … = sin θ, errata) and the even terms k ≥ 2 to (1 − cos θ)[r]×²."""
    r = _unit([0.3, -0.4, 1.2])
    theta = 2.2
    k = SO3.hat(r)
    odd = np.zeros((3, 3))
    even = np.zeros((3, 3))
    term = np.eye(3)
    for n in range(1, 50):
        term = term @ (theta * k) / n
        if n % 2:
            odd += term
        else:
            even += term
    np.testing.assert_allclose(odd, np.sin(theta) * k, rtol=0, atol=TOL)
    np.testing.assert_allclose(even, (1 - np.cos(theta)) * (k @ k), rtol=0, atol=TOL)


# ------------------------------------------------------------------ eq. 11


def eq11_corrected(r, theta):
    """Eq. 11 with the errata's corrections: [r]×² = r rᵀ − I (diagonal
    r_i² − 1, off-diagonal +r_i r_j), entries (2,3) and (3,1) fixed."""
    r1, r2, r3 = r
    c, s = np.cos(theta), np.sin(theta)
    v = 1 - c
    return np.array(
        [
            [r1 * r1 * v + c, r1 * r2 * v - r3 * s, r1 * r3 * v + r2 * s],
            [r1 * r2 * v + r3 * s, r2 * r2 * v + c, r2 * r3 * v - r1 * s],
            [r1 * r3 * v - r2 * s, r2 * r3 * v + r1 * s, r3 * r3 * v + c],
        ]
    )


def test_eq11_corrected_entries():
    """Eq. 11 (corrected): the expanded Rodrigues matrix equals SO3.exp; the
    seed's printed (2,3) = −r₂r₃(1−cos θ) − r₁ sin θ and (3,1) = −r₁r₃(1−cos θ) −
    r₂ sin θ are wrong, as is its printed [r]×² (diagonal 1 − r₁²)."""
    r = _unit([0.5, -0.7, 0.4])
    theta = 1.3
    r1, r2, r3 = r
    m = SO3.exp(theta * r).as_matrix()
    np.testing.assert_allclose(m, eq11_corrected(r, theta), rtol=0, atol=TOL)
    # [r]×² = r rᵀ − I
    k = SO3.hat(r)
    np.testing.assert_allclose(k @ k, np.outer(r, r) - np.eye(3), rtol=0, atol=4 * EPS)
    # the seed's printed entries differ from the true matrix
    v, s = 1 - np.cos(theta), np.sin(theta)
    assert abs((-r2 * r3 * v - r1 * s) - m[1, 2]) > 0.1
    assert abs((-r1 * r3 * v - r2 * s) - m[2, 0]) > 0.1
    seed_sq = np.array(
        [
            [1 - r1**2, r1 * r2, r1 * r3],
            [r1 * r2, 1 - r1**2, -r2 * r3],
            [-r1 * r3, r2 * r3, 1 - r1**2],
        ]
    )
    assert np.abs(seed_sq - k @ k).max() > 0.1


# -------------------------------------------------------------- eqs. 12-14


def log_by_trace(m, seed_sign=False):
    """Eqs. 12–14 as corrected (``seed_sign``: the printed third component R₁₂ − R₂₁)."""
    return tut.log(m, printed_sign=seed_sign)


def test_eqs_12_to_14_agree_with_log_at_generic_angles():
    """Eqs. 12–14 (corrected) agree with SO3.log at generic angles; the seed's
    printed third component (R₁₂ − R₂₁) has the wrong sign."""
    r_ = rng(5)
    for _ in range(20):
        w = _unit(r_.standard_normal(3)) * r_.uniform(0.3, 2.8)
        r = SO3.exp(w)
        m = r.as_matrix()
        np.testing.assert_allclose(log_by_trace(m), r.log(), rtol=0, atol=1e-13)
        np.testing.assert_allclose(SO3.from_matrix(m).log(), w, rtol=0, atol=1e-14)
        assert abs(log_by_trace(m, seed_sign=True)[2] - w[2]) > 1e-3 or abs(w[2]) < 1e-3


@pytest.mark.parametrize("theta", [1e-9, 1e-12, np.pi - 1e-9])
def test_eqs_12_to_14_fail_near_0_and_pi(theta):
    """Why liekit does not use eqs. 12–14 (errata): near 0 the arccos of a
    trace rounded to 3 loses everything (θ = 1e-9 comes out 0 and ω = 0/0),
    near π the division by sin θ blows up rounding errors; the quaternion route
    (from_matrix → log) stays accurate to rounding."""
    u = _unit([0.36, -0.48, 0.8])
    w = theta * u
    m = SO3.exp(w).as_matrix()
    by_trace = log_by_trace(m)
    bad = not np.all(np.isfinite(by_trace)) or np.linalg.norm(by_trace - w) > 1e-3 * theta
    assert bad, f"the arccos formula was accurate at θ = {theta}: {by_trace}"
    good = SO3.from_matrix(m).log()
    assert np.linalg.norm(good - w) <= 8 * EPS * theta


def test_eq14_zero_over_zero_at_identity():
    """Eq. 14 divides 0 by 0 at θ = 0 (errata); SO3.log returns the zero vector."""
    with np.errstate(invalid="ignore", divide="ignore"):
        assert not np.all(np.isfinite(log_by_trace(np.eye(3))))
    np.testing.assert_array_equal(SO3.from_matrix(np.eye(3)).log(), np.zeros(3))


def test_log_maps_group_to_algebra():
    """Log-map erratum: log maps SO(3) to so(3) and exp maps back:
    Exp(Log(R)) = R, and Log(Exp(ω)) = ω for ‖ω‖ < π (principal value)."""
    r = SO3.random((50,), rng=rng(6))
    np.testing.assert_allclose(SO3.exp(r.log()).as_matrix(), r.as_matrix(), rtol=0, atol=TOL)
    w = rng(7).standard_normal((50, 3))
    w *= (rng(8).uniform(0, 3.1, 50) / np.linalg.norm(w, axis=1))[:, None]
    np.testing.assert_allclose(SO3.exp(w).log(), w, rtol=0, atol=16 * EPS)
    assert np.all(np.linalg.norm(r.log(), axis=-1) <= np.pi)


# ------------------------------------------------------------ group axioms

SHAPES = [(5,), (3, 4)]


def _is_rotation(m, tol=TOL):
    eye = np.broadcast_to(np.eye(3), m.shape)
    ortho = np.abs(np.swapaxes(m, -1, -2) @ m - eye).max() <= tol
    det = np.abs(np.linalg.det(m) - 1).max() <= tol
    return ortho and det


@pytest.mark.parametrize("shape", SHAPES)
def test_group_closure(shape):
    """Closure: the product of two rotations is a rotation (orthogonal, det 1),
    and its matrix is the product of the matrices."""
    a = SO3.random(shape, rng=rng(10))
    b = SO3.random(shape, rng=rng(11))
    ab = a @ b
    assert isinstance(ab, SO3) and ab.shape == shape
    m = ab.as_matrix()
    assert _is_rotation(m)
    np.testing.assert_allclose(m, a.as_matrix() @ b.as_matrix(), rtol=0, atol=TOL)
    # long chains stay on the group
    c = SO3.identity(shape)
    for _ in range(1000):
        c = c @ a
    assert _is_rotation(c.as_matrix(), tol=64 * EPS)


@pytest.mark.parametrize("shape", SHAPES)
def test_group_associativity(shape):
    """Associativity: (a·b)·c = a·(b·c)."""
    a, b, c = (SO3.random(shape, rng=rng(k)) for k in (12, 13, 14))
    left = ((a @ b) @ c).as_matrix()
    right = (a @ (b @ c)).as_matrix()
    np.testing.assert_allclose(left, right, rtol=0, atol=TOL)
    assert np.all(((a @ b) @ c).isclose(a @ (b @ c), atol=1e-14))


@pytest.mark.parametrize("shape", SHAPES)
def test_group_identity(shape):
    """Identity (errata: one a₀ for every a): the single SO3.identity() is a
    two-sided identity for a whole batch."""
    a = SO3.random(shape, rng=rng(15))
    e = SO3.identity()
    assert e.shape == ()
    np.testing.assert_array_equal(e.as_matrix(), np.eye(3))
    for prod in (e @ a, a @ e):
        assert prod.shape == shape
        np.testing.assert_allclose(prod.as_matrix(), a.as_matrix(), rtol=0, atol=2 * EPS)


@pytest.mark.parametrize("shape", SHAPES)
def test_group_inverse(shape):
    """Invertibility: a·a⁻¹ = a⁻¹·a = a₀, and a⁻¹ is the transposed matrix."""
    a = SO3.random(shape, rng=rng(16))
    inv = a.inverse()
    eye = np.broadcast_to(np.eye(3), shape + (3, 3))
    np.testing.assert_allclose((a @ inv).as_matrix(), eye, rtol=0, atol=TOL)
    np.testing.assert_allclose((inv @ a).as_matrix(), eye, rtol=0, atol=TOL)
    np.testing.assert_allclose(
        inv.as_matrix(), np.swapaxes(a.as_matrix(), -1, -2), rtol=0, atol=2 * EPS
    )


# ------------------------------------------------------------- hat and vee


@pytest.mark.parametrize("shape", [(), (7,), (3, 4)])
def test_eq6_hat_vee(shape):
    """Eq. 6's skew matrix: SO3.hat is the printed [ω]×, skew-symmetric with
    zero trace (an element of so(3), whose coordinates are ω); vee inverts it
    exactly; hat(ω) @ p == ω × p."""
    r = rng(17)
    w = r.standard_normal(shape + (3,))
    p = r.standard_normal(shape + (3,))
    k = SO3.hat(w)
    assert k.shape == shape + (3, 3)
    np.testing.assert_array_equal(k, -np.swapaxes(k, -1, -2))
    flat_w = w.reshape(-1, 3)
    for i, wi in enumerate(flat_w):
        np.testing.assert_array_equal(k.reshape(-1, 3, 3)[i], hat_np(wi))
    np.testing.assert_array_equal(SO3.vee(k), w)
    np.testing.assert_array_equal(SO3.hat(SO3.vee(k)), k)
    np.testing.assert_allclose(
        (k @ p[..., None])[..., 0], np.cross(w, p), rtol=0, atol=4 * EPS * np.abs(w).max() * 4
    )
