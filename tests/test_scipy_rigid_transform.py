"""``liekit.scipy.RigidTransform`` against scipy 1.17's ``RigidTransform``: the
same calls on both (``scipy_compat.same``), over random and adversarial inputs
(identity, π rotations, pure translations, tiny rotations, empty, single and
N-D stacks, bad input), plus the documented differences."""

from __future__ import annotations

import copy
import pickle

import mpmath
import numpy as np
import pytest
from scipy_compat import same

import liekit
import liekit.scipy as lks

RNG = np.random.default_rng(12)
E6 = RNG.normal(size=(7, 6))
E6_ND = RNG.normal(size=(2, 3, 6))
P3 = RNG.normal(size=(7, 3))
DQ = RNG.normal(size=(7, 8))

# adversarial exponential coordinates: identity, π and near-π rotations, pure
# translations, tiny rotations (where (θ − sin θ)/θ³ cancels in closed form)
ADV = np.array(
    [
        [0, 0, 0, 0, 0, 0],
        [np.pi, 0, 0, 1, 2, 3],
        [0, np.pi, 0, -1, 0.5, 2],
        [0, 0, np.pi - 1e-9, 1, 1, 1],
        [np.pi / np.sqrt(3)] * 3 + [1, 0, 0],
        [0, 0, 0, 1, -2, 3],
        [1e-9, -2e-9, 3e-9, 1, 2, 3],
        [1e-4, 0, 0, 5, 5, 5],
        [1e-3, 1e-3, 0, 1, 0, 0],
        [0.5, 0.2, -0.1, 0, 0, 0],
    ]
)


def tf(m, e=E6):
    return m.RigidTransform.from_exp_coords(e)


def matrices(m, e=E6):
    return m.RigidTransform.from_exp_coords(e).as_matrix()


# ------------------------------------------------------------------ constructors


@pytest.mark.parametrize("e", [E6, E6[0], E6[:1], E6[:0], E6_ND, ADV], ids=str)
def test_exp_coords_round_trip_and_matrix(e):
    same(lambda m: tf(m, e))
    same(lambda m: tf(m, e).as_exp_coords(), rtol=1e-9, atol=1e-9)
    same(lambda m: tf(m, e).as_matrix())
    same(lambda m: (tf(m, e).single, tf(m, e).shape))


@pytest.mark.parametrize("e", [E6, E6_ND, E6[3]], ids=str)
def test_from_matrix_init_and_normalization(e):
    mats = tf(lks, e).as_matrix()
    same(lambda m: m.RigidTransform.from_matrix(mats))
    same(lambda m: m.RigidTransform(mats))
    same(lambda m: m.RigidTransform(mats, normalize=False, copy=False))
    # a slightly perturbed rotation block is orthonormalized as scipy does
    noisy = mats + 1e-4 * np.eye(4)
    noisy[..., 3, :] = [0, 0, 0, 1]
    same(lambda m: m.RigidTransform.from_matrix(noisy), rtol=1e-10, atol=1e-10)
    # integer and float32 input become float64
    same(lambda m: m.RigidTransform.from_matrix(np.eye(4, dtype=int)).as_matrix())
    same(lambda m: m.RigidTransform.from_matrix(mats.astype(np.float32)), rtol=1e-6, atol=1e-6)


def test_from_matrix_docstring_cases():
    m = np.array([[0, 1, 0, 2], [0, 0, 1, 3], [1, 0, 0, 4], [0, 0, 0, 1]])
    same(lambda mod: mod.RigidTransform.from_matrix(m))
    same(lambda mod: mod.RigidTransform.from_matrix(np.tile(np.eye(4), (2, 5, 1, 1))).shape)
    same(lambda mod: len(mod.RigidTransform.from_matrix(np.tile(np.eye(4), (2, 5, 1, 1)))))
    # far from orthogonal: the SVD polar factor, as scipy
    same(lambda mod: mod.RigidTransform.from_matrix(np.diag([2, 2, 2, 1])))
    far = np.eye(4)
    far[:3, :3] = RNG.normal(size=(3, 3))
    if np.linalg.det(far[:3, :3]) < 0:
        far[:3, 0] *= -1
    same(lambda mod: mod.RigidTransform.from_matrix(far), rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize(
    "bad",
    [
        np.eye(3),
        np.zeros((2, 4, 3)),
        np.diag([2, 2, -2, 1.0]),
        np.diag([0, 0, 0, 1.0]),
        np.diag([1, 1, 1, 2.0]),
        np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [1e-20, 0, 0, 1]]),
        np.stack([np.eye(4), np.diag([1, 1, 1, 2.0])]),
        np.full((4, 4), np.nan),
        "abc",
        np.eye(4) + 1j,
    ],
    ids=lambda x: str(np.shape(x)),
)
def test_from_matrix_bad_input(bad):
    same(lambda m: m.RigidTransform.from_matrix(bad))


def test_bad_matrix_messages_name_the_index():
    m = np.stack([np.eye(4), np.eye(4), np.diag([1, 1, -1, 1.0])])
    with pytest.raises(ValueError, match=r"rotation matrix \(2,\)"):
        lks.RigidTransform.from_matrix(m)
    m = np.stack([np.eye(4), np.diag([1, 1, 1, 2.0])])
    with pytest.raises(ValueError, match=r"transformation matrix \(1,\)"):
        lks.RigidTransform.from_matrix(m)


@pytest.mark.parametrize("t", [[1, 2, 3], P3, P3[:0], P3[:1], RNG.normal(size=(2, 3, 3))], ids=str)
def test_from_translation(t):
    same(lambda m: m.RigidTransform.from_translation(t))
    same(lambda m: m.RigidTransform.from_translation(t).translation)
    same(lambda m: m.RigidTransform.from_translation(t).rotation)


def test_from_translation_bad():
    same(lambda m: m.RigidTransform.from_translation(np.zeros(5)))
    same(lambda m: m.RigidTransform.from_translation(np.zeros((2, 4))))


def rot(m, q):
    return m.Rotation.from_quat(q)


Q = RNG.normal(size=(7, 4))


@pytest.mark.parametrize("q", [Q, Q[0], Q[:1], Q[:0], RNG.normal(size=(2, 3, 4))], ids=str)
def test_from_rotation_and_components(q):
    same(lambda m: m.RigidTransform.from_rotation(rot(m, q)))
    same(lambda m: m.RigidTransform.from_rotation(rot(m, q)).rotation)
    t = RNG.normal(size=np.shape(q)[:-1] + (3,))
    same(lambda m: m.RigidTransform.from_components(t, rot(m, q)))
    same(lambda m: m.RigidTransform.from_components(t, rot(m, q)).as_components())
    same(lambda m: m.RigidTransform.from_components([1, 2, 3], rot(m, q)))


def test_from_components_broadcasting_and_bad_input():
    same(lambda m: m.RigidTransform.from_components(P3[:5], rot(m, Q[0])))
    same(lambda m: m.RigidTransform.from_components(P3[0], rot(m, Q)))
    same(lambda m: m.RigidTransform.from_components(P3[:5], rot(m, Q[:4])))
    same(lambda m: m.RigidTransform.from_components(np.zeros(4), rot(m, Q[0])))
    same(lambda m: m.RigidTransform.from_components([1, 2, 3], np.eye(3)))
    same(lambda m: m.RigidTransform.from_rotation(np.eye(3)))
    same(lambda m: m.RigidTransform.from_rotation(Q[0]))


@pytest.mark.parametrize("d", [DQ, DQ[0], DQ[:1], DQ[:0], RNG.normal(size=(2, 3, 8))], ids=str)
@pytest.mark.parametrize("scalar_first", [False, True])
def test_dual_quat(d, scalar_first):
    same(lambda m: m.RigidTransform.from_dual_quat(d, scalar_first=scalar_first))
    same(lambda m: tf(m).as_dual_quat(scalar_first=scalar_first))
    same(
        lambda m: m.RigidTransform.from_dual_quat(d, scalar_first=scalar_first).as_dual_quat(
            scalar_first=scalar_first
        )
    )


def test_dual_quat_edge_cases():
    same(lambda m: m.RigidTransform.from_dual_quat(np.zeros(8)))
    same(lambda m: m.RigidTransform.from_dual_quat(np.arange(8.0)).as_dual_quat())
    same(lambda m: m.RigidTransform.identity().as_dual_quat())
    same(lambda m: tf(m, ADV).as_dual_quat())
    same(lambda m: m.RigidTransform.from_dual_quat(np.zeros(7)))
    same(lambda m: m.RigidTransform.from_dual_quat(np.zeros((3, 9))))


def test_identity():
    same(lambda m: m.RigidTransform.identity())
    same(lambda m: m.RigidTransform.identity(3))
    same(lambda m: m.RigidTransform.identity(0))
    same(lambda m: m.RigidTransform.identity(shape=(2, 3)))
    same(lambda m: m.RigidTransform.identity(shape=4))
    same(lambda m: m.RigidTransform.identity(shape=()))
    same(lambda m: m.RigidTransform.identity(num=2, shape=3))
    same(lambda m: m.RigidTransform.identity(shape=[2]))


def test_concatenate():
    same(lambda m: m.RigidTransform.concatenate([tf(m), tf(m, E6[0]), tf(m, E6[:0])]))
    same(lambda m: m.RigidTransform.concatenate(tf(m, E6[0])))
    same(lambda m: m.RigidTransform.concatenate(tf(m)))
    same(lambda m: m.RigidTransform.concatenate([tf(m, E6_ND), tf(m, E6_ND[:1])]))
    same(lambda m: m.RigidTransform.concatenate([tf(m), m.Rotation.identity()]))
    same(lambda m: m.RigidTransform.concatenate([]))


# -------------------------------------------------------------------- operations


@pytest.mark.parametrize(
    "ea,eb",
    [
        (E6, E6[::-1]),
        (E6[0], E6[1]),
        (E6, E6[0]),
        (E6[0], E6),
        (E6[:1], E6),
        (E6[:0], E6[0]),
        (E6_ND, E6[:3]),
        (E6_ND[:, :1], E6_ND[0]),
        (ADV, ADV[::-1]),
        (E6, E6[:4]),
    ],
    ids=lambda x: str(np.shape(x)),
)
def test_mul_broadcasting(ea, eb):
    same(lambda m: tf(m, ea) * tf(m, eb))


def test_mul_with_other_types():
    same(lambda m: tf(m) * 3)
    same(lambda m: 3 * tf(m))
    same(lambda m: tf(m, E6[0]) * m.Rotation.identity())
    same(lambda m: m.Rotation.identity() * tf(m, E6[0]))


@pytest.mark.parametrize("e", [E6, E6[0], E6[:0], E6_ND, ADV], ids=str)
def test_inv_and_pow(e):
    same(lambda m: tf(m, e).inv())
    same(lambda m: tf(m, e) * tf(m, e).inv(), atol=1e-12)
    for n in (0, 1, -1, 2, 0.5, -2.5, 3):
        same(lambda m, n=n: tf(m, e) ** n, rtol=1e-10, atol=1e-10)


def test_pow_exponents():
    same(lambda m: tf(m, E6[0]) ** np.array(2.0))
    same(lambda m: tf(m, E6[0]) ** np.array([2.0]))
    same(lambda m: tf(m) ** np.array([2.0, 3.0]))
    same(lambda m: tf(m) ** "a")


@pytest.mark.parametrize(
    "e,p",
    [
        (E6, P3),
        (E6[0], P3[0]),
        (E6[0], P3),
        (E6, P3[0]),
        (E6[0], P3[:1]),
        (E6[:1], P3),
        (E6[:0], P3[0]),
        (E6_ND, P3[:3]),
        (E6[0], RNG.normal(size=(2, 3, 3))),
        (ADV, P3[:1]),
        (E6, [1, 2, 3]),
        (E6, P3[:4]),
        (E6[0], np.zeros(4)),
        (E6, np.zeros((7, 2))),
    ],
    ids=lambda x: str(np.shape(x)),
)
@pytest.mark.parametrize("inverse", [False, True])
def test_apply(e, p, inverse):
    same(lambda m: tf(m, e).apply(p, inverse=inverse), rtol=1e-11, atol=1e-11)
    same(lambda m: tf(m, e).apply(p, inverse), rtol=1e-11, atol=1e-11)


def test_apply_float32_and_int_points():
    same(lambda m: tf(m).apply(P3.astype(np.float32)))
    same(lambda m: tf(m, E6[0]).apply([1, 2, 3]))


@pytest.mark.parametrize("e", [E6, E6[:1], E6_ND, ADV[:5]], ids=str)
def test_mean(e):
    w = RNG.uniform(size=np.shape(e)[:-1])
    same(lambda m: tf(m, e).mean(), rtol=1e-10, atol=1e-10)
    same(lambda m: tf(m, e).mean(weights=w), rtol=1e-10, atol=1e-10)
    same(lambda m: tf(m, e).mean(weights=list(w.ravel())) if w.ndim == 1 else None)


def test_mean_axes_and_bad_input():
    same(lambda m: tf(m, E6[0]).mean())
    same(lambda m: tf(m, E6_ND).mean(axis=0), rtol=1e-10, atol=1e-10)
    same(lambda m: tf(m, E6_ND).mean(axis=(0, 1)), rtol=1e-10, atol=1e-10)
    same(lambda m: tf(m, E6_ND).mean(axis=-1), rtol=1e-10, atol=1e-10)
    same(lambda m: tf(m, E6[:0]).mean())
    same(lambda m: tf(m).mean(weights=-np.ones(7)))
    same(lambda m: tf(m).mean(weights=np.ones(6)))
    same(lambda m: tf(m, E6_ND).mean(axis=[0]))
    same(lambda m: tf(m, E6_ND).mean(axis=2))
    same(lambda m: tf(m, E6_ND).mean(axis=()))
    same(lambda m: tf(m, E6_ND).mean(weights=np.ones((2, 3)), axis=1), rtol=1e-10, atol=1e-10)
    same(lambda m: tf(m).mean(axis=1))
    same(lambda m: tf(m).mean(weights=np.zeros(7)))
    same(lambda m: tf(m, E6[0]).mean(weights=2.0))
    same(lambda m: tf(m, E6[0]).mean(weights=[2.0]))
    same(lambda m: tf(m, E6[0]).mean(weights=[2.0, 1.0]))
    same(lambda m: tf(m, E6[0]).mean(axis=0))


# ------------------------------------------------------- batches and properties


def test_len_getitem_setitem_iter():
    same(lambda m: len(tf(m)))
    same(lambda m: len(tf(m, E6[0])))
    same(lambda m: len(tf(m, E6[:0])))
    for idx in (0, -1, slice(1, 4), slice(None, None, -2), np.array([0, 2]), [0, 2], None):
        same(lambda m, idx=idx: tf(m)[idx])
    same(lambda m: tf(m)[np.arange(7) % 2 == 0])
    # scipy 1.17 raises IndexError for tf[...] (it indexes matrix[..., ...]);
    # liekit.scipy returns the whole stack, as NumPy does (docs/scipy.md)
    np.testing.assert_array_equal(tf(lks)[...].as_matrix(), tf(lks).as_matrix())
    same(lambda m: tf(m, E6_ND)[1])
    # scipy 1.17 raises IndexError for a tuple index (tf[:, 1]); liekit.scipy
    # indexes the batch axes as NumPy does (docs/scipy.md)
    np.testing.assert_array_equal(
        tf(lks, E6_ND)[:, 1].as_matrix(), tf(lks, E6_ND).as_matrix()[:, 1]
    )
    same(lambda m: tf(m)[9])
    same(lambda m: tf(m, E6[0])[0])
    same(lambda m: tf(m, E6[:0])[np.array([0])])
    same(lambda m: list(tf(m)))
    same(lambda m: list(tf(m, E6[0])))
    same(lambda m: [x for x in tf(m, E6_ND)])

    def setitem(m, idx, value):
        a = tf(m)
        a[idx] = value(m)
        return a

    same(lambda m: setitem(m, 1, lambda m: tf(m, E6[0])))
    same(lambda m: setitem(m, slice(2, 5), lambda m: tf(m, E6[0])))
    same(lambda m: setitem(m, np.array([0, 3]), lambda m: tf(m, E6[:2])))
    same(lambda m: setitem(m, 0, lambda m: m.Rotation.identity()))
    same(lambda m: setitem(m, slice(0, 3), lambda m: tf(m, E6[:2])))

    def set_single(m):
        a = tf(m, E6[0])
        a[0] = tf(m, E6[1])

    same(set_single)


def test_setitem_leaves_other_objects_alone():
    a = tf(lks)
    b = a**1  # shares the SE3 with a
    a[0] = lks.RigidTransform.identity()
    np.testing.assert_array_equal(a.as_matrix()[0], np.eye(4))
    np.testing.assert_array_equal(b.as_matrix(), tf(lks).as_matrix())


def test_properties():
    for e in (E6, E6[0], E6[:0], E6_ND, ADV):
        same(lambda m, e=e: tf(m, e).rotation)
        same(lambda m, e=e: tf(m, e).translation)
        same(lambda m, e=e: tf(m, e).as_components())
        same(lambda m, e=e: (tf(m, e).single, tf(m, e).shape))
    assert isinstance(tf(lks).rotation, lks.Rotation)
    assert tf(lks).as_matrix().dtype == np.float64


def test_repr():
    for e in (E6[0], E6[:2], E6[:0]):
        same(lambda m, e=e: repr(m.RigidTransform.from_exp_coords(np.round(e, 3))), atol=0)
        a = repr(tf(lks, np.round(e, 3)))
        assert a.startswith("RigidTransform.from_matrix(array(")


@pytest.mark.parametrize("e", [E6, E6[0], E6[:0], E6_ND, ADV], ids=str)
def test_pickle_and_copy_exact(e):
    a = tf(lks, e)
    for b in (pickle.loads(pickle.dumps(a)), copy.copy(a), copy.deepcopy(a)):
        assert isinstance(b, lks.RigidTransform)
        assert b.single == a.single and b.shape == a.shape
        np.testing.assert_array_equal(b._g.params, a._g.params)
        assert b._g.params.dtype == np.float64


def test_wraps_se3_without_copy():
    g = liekit.SE3.exp(E6[..., [3, 4, 5, 0, 1, 2]])
    a = lks.RigidTransform._wrap(g)
    assert a._g is g
    np.testing.assert_allclose(a.as_exp_coords(), E6, rtol=1e-13, atol=1e-13)


def test_empty_stack_results():
    for fn in (
        lambda m: tf(m, E6[:0]).as_exp_coords(),
        lambda m: tf(m, E6[:0]).as_dual_quat(),
        lambda m: tf(m, E6[:0]).inv(),
        lambda m: tf(m, E6[:0]).apply(P3[:0]),
        lambda m: tf(m, E6[:0]).rotation,
        lambda m: tf(m, E6[:0]) ** 2,
    ):
        same(fn)


def test_shape_errors():
    same(lambda m: m.RigidTransform.from_exp_coords(np.zeros(5)))
    same(lambda m: m.RigidTransform.from_exp_coords(np.zeros((2, 7))))
    same(lambda m: m.RigidTransform(np.eye(3)))


# -------------------------------------------------- accuracy and documented differences


def _mp_exp_translation(e):
    """``t = V(ω) v`` at 50 digits (mpmath)."""
    with mpmath.workdps(50):
        w = mpmath.matrix([mpmath.mpf(float(x)) for x in e[:3]])
        v = mpmath.matrix([mpmath.mpf(float(x)) for x in e[3:]])
        th = mpmath.sqrt(sum(x**2 for x in w))
        k = mpmath.matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        b = (1 - mpmath.cos(th)) / th**2
        c = (th - mpmath.sin(th)) / th**3
        V = mpmath.eye(3) + b * k + c * k * k
        return np.array([float(x) for x in V * v])


@pytest.mark.parametrize("theta", [1e-6, 1e-4, 9.99e-4, 1.001e-3, 2e-3, 1e-2, 0.3, 1.0])
def test_tiny_rotation_exp_accuracy_vs_mpmath(theta):
    """liekit's ``V(ω) v`` is within a few eps of the 50-digit value at every
    angle; scipy switches from a 3-term series to the closed form at
    θ = 1e-3, where ``(θ − sin θ)/θ³`` loses digits (93 eps at θ = 1.001e-3;
    only bounded here)."""
    u = np.array([0.48, -0.6, 0.64])
    e = np.concatenate([theta * u / np.linalg.norm(u), [3.0, -1.0, 2.0]])
    ref = _mp_exp_translation(e)
    got = lks.RigidTransform.from_exp_coords(e).translation
    assert np.max(np.abs(got - ref)) <= 2 * np.finfo(float).eps * np.max(np.abs(ref))
    sci = pytest.importorskip("scipy.spatial.transform").RigidTransform
    assert np.max(np.abs(sci.from_exp_coords(e).translation - ref)) < 1e-9


def test_nan_and_inf_raise_where_scipy_returns_nan():
    bad = E6.copy()
    bad[3, 4] = np.nan
    with pytest.raises(ValueError, match="index"):
        lks.RigidTransform.from_exp_coords(bad)
    with pytest.raises(ValueError):
        lks.RigidTransform.from_translation([0, np.inf, 0])
    m = np.eye(4)
    m[0, 3] = np.nan
    with pytest.raises(ValueError):
        lks.RigidTransform.from_matrix(m)
    with pytest.raises(ValueError):
        lks.RigidTransform.from_dual_quat([0, 0, 0, 1, np.nan, 0, 0, 0])
    # scipy accepts these (NaN in its result)
    sci = pytest.importorskip("scipy.spatial.transform").RigidTransform
    assert np.isnan(sci.from_exp_coords(bad).as_matrix()).any()


def test_normalize_false_still_gives_rigid_motions():
    m = np.diag([2.0, 2.0, 2.0, 1.0])
    np.testing.assert_array_equal(lks.RigidTransform(m, normalize=False).as_matrix(), np.eye(4))
    with pytest.raises(ValueError):
        lks.RigidTransform(np.diag([1.0, 1.0, -1.0, 1.0]), normalize=False)


def test_exact_half_turns_match_scipy():
    """At exactly θ = π both ±π u are correct; liekit.scipy picks scipy's, for
    exp coords and for matrices, on random axes."""
    u = RNG.normal(size=(500, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    e = np.concatenate([np.pi * u, RNG.normal(size=(500, 3))], axis=1)
    same(lambda m: tf(m, e).as_exp_coords(), rtol=1e-12, atol=1e-12)
    mats = tf(lks, e).as_matrix()
    same(lambda m: m.RigidTransform.from_matrix(mats).as_exp_coords(), rtol=1e-12, atol=1e-12)
    same(lambda m: m.RigidTransform.from_matrix(mats).rotation)
    for x in ADV[1:5]:
        a = lks.RigidTransform.from_exp_coords(x)
        b = lks.RigidTransform.from_exp_coords(a.as_exp_coords())
        np.testing.assert_allclose(b.as_matrix(), a.as_matrix(), atol=1e-14)


def test_documented_differences_of_bad_shapes_and_iterables():
    with pytest.raises(ValueError, match="shape"):
        lks.RigidTransform.from_exp_coords(3.0)
    gen = (x for x in [lks.RigidTransform.identity(2), lks.RigidTransform.identity()])
    assert lks.RigidTransform.concatenate(gen).shape == (3,)
    with pytest.raises(ValueError, match="empty"):
        lks.RigidTransform.from_exp_coords(np.zeros((3, 0, 6))).mean(axis=1)
    with pytest.raises(IndexError, match="at least one"):
        lks.RigidTransform.concatenate([])


def test_docs_section_example_runs():
    """The ``## RigidTransform`` section of ``docs/scipy.md`` has a runnable
    example, and it runs (its ``assert`` lines hold)."""
    import pathlib
    import re

    text = (pathlib.Path(__file__).resolve().parents[1] / "docs" / "scipy.md").read_text("utf-8")
    section = text.split("\n## RigidTransform\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"^```python\n(.*?)^```", section, re.S | re.M)
    assert blocks
    ns: dict[str, object] = {}
    for code in blocks:
        exec(code, ns)  # noqa: S102 - the docs' own example
