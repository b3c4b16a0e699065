# ruff: noqa: B023  (every lambda is called at once by same(), inside its loop)
"""``liekit.scipy.Rotation`` against scipy 1.17's ``Rotation``: the same calls on
both (``scipy_compat.same``), random and adversarial inputs."""

from __future__ import annotations

import copy
import itertools
import pickle
import warnings

import numpy as np
import pytest
from scipy_compat import lks, same, sst

RNG = np.random.default_rng(12)
Q = RNG.normal(size=(7, 4))
Q1 = Q[0]
RV = RNG.normal(size=(7, 3))
V = RNG.normal(size=(7, 3))
SEQS = ["".join(p) for p in itertools.permutations("xyz")] + [
    a + b + a for a in "xyz" for b in "xyz" if a != b
]
SEQS = SEQS + [s.upper() for s in SEQS]
PI_Q = np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [-1, 0, 0, 0], [0, 0, 0, -1]])


def test_no_scipy_import() -> None:
    import subprocess
    import sys

    code = "import liekit.scipy, sys; assert 'scipy' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize(
    "q", [Q1, Q, Q[:1], Q[:0], Q.reshape(7, 1, 4), PI_Q, np.float32(Q), Q.astype(int) + 1]
)
def test_quat_roundtrip(q: np.ndarray) -> None:
    same(lambda m: m.Rotation.from_quat(q))
    same(lambda m: m.Rotation(q))
    same(lambda m: m.Rotation.from_quat(q, scalar_first=True).as_quat(scalar_first=True))
    same(lambda m: m.Rotation.from_quat(q).as_quat(canonical=True))
    same(lambda m: m.Rotation.from_quat(q).as_matrix())
    same(lambda m: m.Rotation.from_quat(q).as_rotvec())
    same(lambda m: m.Rotation.from_quat(q).as_rotvec(degrees=True))
    same(lambda m: m.Rotation.from_quat(q).as_mrp())
    same(lambda m: m.Rotation.from_quat(q).magnitude())
    same(lambda m: m.Rotation.from_quat(q).inv())
    same(lambda m: m.Rotation.from_quat(q).single)
    same(lambda m: m.Rotation.from_quat(q).shape)


@pytest.mark.parametrize(
    "q", [np.zeros(4), [1, 0, 0], np.zeros((2, 3)), "abcd", [1j, 0, 0, 1], 3.0]
)
def test_quat_bad(q: object) -> None:
    same(lambda m: m.Rotation.from_quat(q))


def test_from_matrix_rotvec_mrp() -> None:
    mats = sst.Rotation.from_quat(Q).as_matrix()
    for m_in in [mats, mats[0], mats[:0], mats.reshape(7, 1, 3, 3)]:
        same(lambda m: m.Rotation.from_matrix(m_in))
        same(lambda m: m.Rotation.from_matrix(m_in, assume_valid=True))
    noisy = mats + 1e-6 * RNG.normal(size=mats.shape)
    same(lambda m: m.Rotation.from_matrix(noisy), atol=1e-10)
    same(lambda m: m.Rotation.from_matrix(np.eye(4)))
    for v in [RV, RV[0], RV[:0], RV.reshape(7, 1, 3), np.zeros(3), 1e-9 * RV]:
        same(lambda m: m.Rotation.from_rotvec(v))
        same(lambda m: m.Rotation.from_rotvec(v, degrees=True))
        same(lambda m: m.Rotation.from_mrp(v))
        same(lambda m: m.Rotation.from_mrp(v).as_mrp())
    same(lambda m: m.Rotation.from_rotvec([1, 2]))
    same(lambda m: m.Rotation.from_mrp([1, 2]))
    # MRP at 180 degrees: norm 1, scipy's set
    same(lambda m: m.Rotation.from_quat(PI_Q).as_mrp())


def test_from_matrix_projects_what_scipy_projects() -> None:
    """scipy orthogonalizes any right-handed matrix (its docs): scaled,
    sheared, random ones; so does liekit.scipy, with the same quaternions.
    Reflections and singular matrices raise ValueError in both, and a NaN
    entry numpy's LinAlgError (scipy's SVD fails on it)."""
    rand = RNG.normal(size=(50, 3, 3))
    rand[np.linalg.det(rand) < 0] *= -1
    cases = [
        np.diag([2.0, 3.0, 4.0]),
        [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]],
        rand,
        rand[:1],
        np.concatenate([sst.Rotation.from_quat(Q).as_matrix(), rand[:3]]),
        5.0 * sst.Rotation.from_quat(Q).as_matrix(),
    ]
    for m_in in cases:
        same(lambda m, m_in=m_in: m.Rotation.from_matrix(m_in), atol=1e-12)
    bad = [np.diag([1.0, 1.0, -1.0]), np.ones((3, 3)), np.zeros((2, 3, 3))]
    for m_in in bad:
        same(lambda m, m_in=m_in: m.Rotation.from_matrix(m_in))
    nan = np.eye(3)
    nan[0, 0] = np.nan
    same(lambda m: m.Rotation.from_matrix(nan))
    with pytest.raises(np.linalg.LinAlgError, match=r"\(1,\) has a NaN"):
        lks.Rotation.from_matrix(np.stack([np.eye(3), nan]))


@pytest.mark.parametrize("seq", SEQS)
def test_euler(seq: str) -> None:
    a = RNG.uniform(-3, 3, size=(6, 3))
    a[:, 1] = RNG.uniform(-1.4, 1.4, 6) if seq[0] != seq[2] else RNG.uniform(0.1, 3, 6)
    same(lambda m: m.Rotation.from_euler(seq, a))
    same(lambda m: m.Rotation.from_euler(seq, np.rad2deg(a[0]), degrees=True))
    same(lambda m: m.Rotation.from_quat(Q).as_euler(seq), atol=1e-11)
    same(lambda m: m.Rotation.from_quat(Q1).as_euler(seq, degrees=True), atol=1e-9)


@pytest.mark.parametrize("seq", SEQS)
@pytest.mark.parametrize("degrees", [False, True])
def test_euler_gimbal_lock(seq: str, degrees: bool) -> None:
    """Exact lock: scipy's convention (third angle 0) and its warning category."""
    proper = seq[0].lower() == seq[2].lower()
    mids = [0.0, np.pi] if proper else [np.pi / 2, -np.pi / 2]
    a = np.array([[0.3, b, 0.0] for b in mids])
    if degrees:
        a = np.rad2deg(a)
    rot = lks.Rotation.from_euler(seq, a, degrees=degrees)
    ref = sst.Rotation.from_quat(rot.as_quat())
    with pytest.warns(UserWarning, match="Gimbal lock"):
        got = rot.as_euler(seq, degrees=degrees)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        want = ref.as_euler(seq, degrees=degrees)
    np.testing.assert_allclose(got[:, 2], 0.0, atol=0)
    assert lks.Rotation.from_euler(seq, got, degrees=degrees).approx_equal(rot).all()
    np.testing.assert_allclose(
        np.cos(np.deg2rad(got) if degrees else got),
        np.cos(np.deg2rad(want) if degrees else want),
        atol=1e-9,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rot.as_euler(seq, suppress_warnings=True)


def test_euler_shapes_and_bad() -> None:
    for seq, a in [
        ("x", 0.5),
        ("x", [0.5]),
        ("x", [0.1, 0.2]),
        ("x", [[0.1], [0.2]]),
        ("xy", [0.1, 0.2]),
        ("xy", [[0.1, 0.2]]),
        ("xyz", np.zeros((2, 3, 3))),
        ("xyz", np.zeros((0, 3))),
        ("xyz", [1, 2]),
        ("xxz", [1, 2, 3]),
        ("xYz", [1, 2, 3]),
        ("abc", [1, 2, 3]),
        ("xyzx", [1, 2, 3, 4]),
    ]:
        same(lambda m: m.Rotation.from_euler(seq, a))
    for seq in ["xy", "xxz", "abc", "xYz"]:
        same(lambda m: m.Rotation.from_quat(Q).as_euler(seq))


def test_davenport() -> None:
    ax_sets = [
        np.eye(3),
        np.eye(3)[[0, 1, 0]],
        np.eye(3)[[2, 0, 2]],
        np.array([[1.0, 0, 0], [0, 1, 0], [1, 0, 1]]),
        np.array([[1.0, 0, 0], [0, 1, 0], [1, 0, -1]]),
        np.array([[1.0, 0, 0], [0, 1, 0], [-1, 0, 0.3]]),
    ]
    for ax, order in itertools.product(ax_sets, ["e", "i", "extrinsic", "intrinsic"]):
        a = RNG.uniform(-1, 1, size=(5, 3))
        same(lambda m: m.Rotation.from_davenport(ax, order, a))
        same(lambda m: m.Rotation.from_davenport(ax, order, a[0]))
        same(lambda m: m.Rotation.from_quat(Q).as_davenport(ax, order), atol=1e-10)
        same(lambda m: m.Rotation.from_quat(Q1).as_davenport(ax, order, degrees=True), atol=1e-8)
    same(lambda m: m.Rotation.from_davenport([1, 0, 0], "e", 0.3))
    same(lambda m: m.Rotation.from_davenport(np.eye(3)[:2], "e", [0.3, 0.2]))
    same(lambda m: m.Rotation.from_davenport(np.eye(3), "x", [0.3, 0.2, 0.1]))
    same(lambda m: m.Rotation.from_davenport([[1, 0, 0], [1, 1, 0]], "e", [0.3, 0.2]))
    same(lambda m: m.Rotation.from_quat(Q).as_davenport([[1, 0, 0], [1, 1, 0], [0, 0, 1]], "e"))
    same(lambda m: m.Rotation.from_quat(Q).as_davenport(np.eye(3), "q"))


def test_davenport_lock_accuracy() -> None:
    """At lock the third angle is 0 and the angles rebuild the rotation."""
    ax = np.array([[1.0, 0, 0], [0, 1, 0], [1, 0, 1]]) / np.array([[1], [1], [np.sqrt(2)]])
    lam = np.pi / 4
    r = lks.Rotation.from_davenport(ax, "e", [[0.4, -lam, 0.0]])
    with pytest.warns(UserWarning, match="Gimbal lock"):
        ang = r.as_davenport(ax, "e")
    assert ang[0, 2] == 0.0
    back = lks.Rotation.from_davenport(ax, "e", ang)
    assert (back.inv() * r).magnitude()[0] < 1e-15


def test_compose_apply_broadcast() -> None:
    for qa, qb in [
        (Q1, Q1),
        (Q1, Q),
        (Q, Q1),
        (Q, Q),
        (Q[:1], Q),
        (Q.reshape(7, 1, 4), Q),
        (Q[:0], Q1),
        (Q[:3], Q),
    ]:
        same(lambda m: m.Rotation.from_quat(qa) * m.Rotation.from_quat(qb))
    for q, v in [
        (Q1, V[0]),
        (Q1, V),
        (Q, V[0]),
        (Q, V),
        (Q[:1], V),
        (Q, V[:1]),
        (Q.reshape(7, 1, 4), V),
        (Q, V[:3]),
        (Q1, [1, 2]),
        (Q[:0], V[0]),
    ]:
        same(lambda m: m.Rotation.from_quat(q).apply(v))
        same(lambda m: m.Rotation.from_quat(q).apply(v, inverse=True))
    same(lambda m: m.Rotation.from_quat(Q1).__mul__(3.0))


@pytest.mark.parametrize("n", [0, 1, -1, 2, -2, 0.5, -0.3, 3.7, np.array(2.0), np.array([2.0])])
def test_pow(n: object) -> None:
    for q in [Q, Q1, Q[:0], PI_Q]:
        same(lambda m: m.Rotation.from_quat(q) ** n, atol=1e-11)
    same(lambda m: m.Rotation.from_quat(Q) ** np.array([1.0, 2.0]))
    same(lambda m: pow(m.Rotation.from_quat(Q), 2, 3))


def test_identity_random_concat() -> None:
    same(lambda m: m.Rotation.identity())
    same(lambda m: m.Rotation.identity(3))
    same(lambda m: m.Rotation.identity(0))
    same(lambda m: m.Rotation.identity(shape=(2, 3)))
    same(lambda m: m.Rotation.identity(2, shape=3))
    same(lambda m: m.Rotation.random(rng=1))
    same(lambda m: m.Rotation.random(5, rng=np.random.default_rng(3)))
    same(lambda m: m.Rotation.random(shape=(2, 2), rng=4))
    same(lambda m: m.Rotation.random(2, shape=(2,)))
    same(lambda m: m.Rotation.concatenate([m.Rotation.from_quat(Q1), m.Rotation.from_quat(Q)]))
    same(lambda m: m.Rotation.concatenate(m.Rotation.from_quat(Q)))
    same(lambda m: m.Rotation.concatenate([m.Rotation.from_quat(Q), 1]))
    for grp in ["I", "O", "T", "D3", "C4", "Q"]:
        same(lambda m: m.Rotation.create_group(grp))
    same(lambda m: m.Rotation.create_group("D5", axis="X"))
    same(lambda m: m.Rotation.create_group("D5", axis="W"))


def test_indexing() -> None:
    same(lambda m: m.Rotation.from_quat(Q)[2])
    same(lambda m: m.Rotation.from_quat(Q)[1:4])
    same(lambda m: m.Rotation.from_quat(Q)[np.array([0, 3])])
    same(lambda m: m.Rotation.from_quat(Q)[Q[:, 0] > 0])
    same(lambda m: m.Rotation.from_quat(Q1)[0])
    same(lambda m: len(m.Rotation.from_quat(Q)))
    same(lambda m: len(m.Rotation.from_quat(Q1)))
    same(lambda m: len(m.Rotation.from_quat(Q[:1])))
    same(lambda m: list(m.Rotation.from_quat(Q1)))
    same(lambda m: [r.as_quat() for r in m.Rotation.from_quat(Q)])
    same(lambda m: bool(m.Rotation.from_quat(Q[:0])))

    def setitem(m: object) -> object:
        r = m.Rotation.from_quat(Q)  # type: ignore[attr-defined]
        r[1:3] = m.Rotation.from_quat(Q1)  # type: ignore[attr-defined]
        return r

    same(setitem)

    def setitem_bad(m: object) -> object:
        r = m.Rotation.from_quat(Q1)  # type: ignore[attr-defined]
        r[0] = r
        return r

    same(setitem_bad)


def test_mean_reduce_approx() -> None:
    def canon(r: object) -> np.ndarray:
        return r.as_quat(canonical=True)  # type: ignore[attr-defined]

    same(lambda m: canon(m.Rotation.from_quat(Q).mean()))
    same(lambda m: canon(m.Rotation.from_quat(Q1).mean()))
    same(lambda m: canon(m.Rotation.from_quat(Q).mean(weights=np.arange(7.0))))
    q3 = RNG.normal(size=(3, 5, 4))
    for axis in [None, 0, 1, -1, (0, 1), (0,)]:
        same(lambda m: canon(m.Rotation.from_quat(q3).mean(axis=axis)), atol=1e-10)
    same(lambda m: m.Rotation.from_quat(Q[:0]).mean())
    same(lambda m: m.Rotation.from_quat(Q).mean(weights=-np.ones(7)))
    same(lambda m: m.Rotation.from_quat(Q).mean(weights=np.ones(3)))
    same(lambda m: m.Rotation.from_quat(q3).mean(axis=2))
    same(lambda m: m.Rotation.from_quat(q3).mean(axis=[0]))
    for left, right in [("O", None), (None, "T"), ("D3", "C2")]:
        for ri in [False, True]:
            same(
                lambda m: m.Rotation.from_quat(Q).reduce(
                    None if left is None else m.Rotation.create_group(left),
                    None if right is None else m.Rotation.create_group(right),
                    return_indices=ri,
                )
            )
            same(
                lambda m: m.Rotation.from_quat(Q1).reduce(
                    None if left is None else m.Rotation.create_group(left),
                    None if right is None else m.Rotation.create_group(right),
                    return_indices=ri,
                )
            )
    same(lambda m: m.Rotation.from_quat(Q).reduce())
    r2 = sst.Rotation.from_quat(Q).as_quat() + 1e-10
    same(lambda m: m.Rotation.from_quat(Q).approx_equal(m.Rotation.from_quat(r2)))
    same(lambda m: m.Rotation.from_quat(Q1).approx_equal(m.Rotation.from_quat(Q1)))
    same(lambda m: m.Rotation.from_quat(Q).approx_equal(m.Rotation.from_quat(Q1), atol=1.0))
    same(lambda m: m.Rotation.from_quat(Q).approx_equal(m.Rotation.from_quat(Q), 1, True))
    same(lambda m: m.Rotation.from_quat(Q).approx_equal(m.Rotation.from_quat(Q[:3])))


def test_align_vectors() -> None:
    b = RNG.normal(size=(6, 3))
    a = sst.Rotation.from_quat(Q1).apply(b) + 1e-3 * RNG.normal(size=(6, 3))
    same(lambda m: m.Rotation.align_vectors(a, b)[0].as_matrix(), atol=1e-10)
    same(lambda m: m.Rotation.align_vectors(a, b)[1], atol=1e-10)
    same(lambda m: m.Rotation.align_vectors(a, b, np.arange(1.0, 7.0))[1], atol=1e-10)
    same(lambda m: m.Rotation.align_vectors(a, b, return_sensitivity=True)[2], atol=1e-8)
    same(lambda m: m.Rotation.align_vectors(a[0], b[0])[0].as_matrix())
    same(lambda m: type(m.Rotation.align_vectors(a, b)[1]).__name__)
    same(lambda m: m.Rotation.align_vectors(a, b[:3]))


def test_pickle_copy_repr() -> None:
    for q in [Q1, Q, Q[:0], Q.reshape(7, 1, 4)]:
        r = lks.Rotation.from_quat(q)
        for r2 in [pickle.loads(pickle.dumps(r)), copy.copy(r), copy.deepcopy(r)]:
            assert r2.single == r.single and r2.shape == r.shape
            np.testing.assert_array_equal(r2.as_quat(), r.as_quat())
        assert repr(r) == repr(sst.Rotation.from_quat(q))
    r = lks.Rotation.from_quat(Q)
    assert r != copy.copy(r) and hash(r) == hash(r)  # object identity, as scipy


def test_float64_results() -> None:
    r = lks.Rotation.from_quat(np.float32(Q))
    for out in [
        r.as_quat(),
        r.as_matrix(),
        r.as_rotvec(),
        r.as_euler("xyz"),
        r.as_mrp(),
        r.magnitude(),
        r.apply(np.float32(V)),
    ]:
        assert out.dtype == np.float64
    assert type(lks.Rotation.from_quat(Q1).magnitude()) is np.float64


def test_nan_refused() -> None:
    """liekit is stricter: NaN/inf input raises ValueError."""
    with pytest.raises(ValueError):
        lks.Rotation.from_rotvec([np.nan, 0, 0])
    with pytest.raises(ValueError):
        lks.Rotation.from_euler("xyz", [np.inf, 0, 0])
