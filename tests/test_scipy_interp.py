"""``liekit.scipy.Slerp`` and ``liekit.scipy.RotationSpline`` against scipy's:
the same calls on both modules (``tests/scipy_compat.same``), over random and
adversarial key rotations and query times, comparing results (quaternion sign
included) and exception types; then where liekit.scipy is stricter on purpose
(``docs/scipy.md``, "Where liekit.scipy differs from scipy")."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from scipy_compat import lks, same, sst

RNG = np.random.default_rng(20261112)


def quats(n: int, rng: np.random.Generator = RNG) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def rz(angles: Any) -> np.ndarray:
    a = np.asarray(angles, dtype=float)
    return np.stack([0 * a, 0 * a, np.sin(a / 2), np.cos(a / 2)], axis=-1)


Q5 = quats(5)
T5 = np.array([0.0, 1.0, 2.5, 3.0, 7.0])
QUERIES = [
    0.0,
    7.0,
    2.5,
    1.0,
    3.3,
    np.float64(0.5),
    [0.0],
    [7.0],
    [],
    list(T5),
    list(np.linspace(0, 7, 29)),
    np.array([3.0, 0.0, 7.0, 1.0]),
]

# adversarial key sets: identities, π rotations between keys (both signs of the
# quaternion), a key equal to its neighbour, -q of the neighbour, tiny angles
ADVERSARIAL = {
    "identity": np.tile([0.0, 0.0, 0.0, 1.0], (3, 1)),
    "pi about x (w = 0)": np.array([[0.0, 0, 0, 1], [1.0, 0, 0, 0], [0.0, 0, 0, 1]]),
    "pi about z (w = 6e-17)": rz([0.0, np.pi, 2 * np.pi]),
    "near pi": rz([0.0, np.pi - 1e-9, 0.0]),
    "q then -q": np.array([[0.0, 0, 0.6, 0.8], [0.0, 0, -0.6, -0.8], [0.0, 0, 0.6, 0.8]]),
    "tiny angles": rz([0.0, 1e-12, 2e-12]),
    "negative w": -quats(3, np.random.default_rng(1)),
}


# ------------------------------------------------------------------ Slerp


@pytest.mark.parametrize("tq", QUERIES, ids=repr)
def test_slerp_random_keys(tq: Any) -> None:
    same(lambda m: m.Slerp(T5, m.Rotation.from_quat(Q5))(tq))


@pytest.mark.parametrize("name", list(ADVERSARIAL))
def test_slerp_adversarial_keys(name: str) -> None:
    q = ADVERSARIAL[name]
    tq = np.linspace(0, 2, 17)
    same(lambda m: m.Slerp([0, 1, 2], m.Rotation.from_quat(q))(tq))


def test_slerp_many_keys_and_queries() -> None:
    q = quats(200)
    t = np.cumsum(RNG.uniform(0.01, 2.0, 200))
    tq = np.concatenate([t, RNG.uniform(t[0], t[-1], 1000)])
    same(lambda m: m.Slerp(t, m.Rotation.from_quat(q))(tq))


def test_slerp_integer_times_and_two_keys() -> None:
    same(lambda m: m.Slerp([0, 10], m.Rotation.from_quat(Q5[:2]))([0, 3, 10]))
    same(lambda m: m.Slerp(np.arange(5), m.Rotation.from_quat(Q5))(2))


def test_slerp_attributes() -> None:
    ref, got = (m.Slerp(T5, m.Rotation.from_quat(Q5)) for m in (sst, lks))
    np.testing.assert_array_equal(got.times, ref.times)
    np.testing.assert_array_equal(got.timedelta, ref.timedelta)
    assert got.times.dtype == got.timedelta.dtype == np.float64
    np.testing.assert_allclose(got.rotvecs, ref.rotvecs, rtol=1e-12, atol=1e-14)
    assert got.rotations.shape == ref.rotations.as_quat().shape[:-1] == (4,)
    np.testing.assert_array_equal(got.rotations.as_quat(), ref.rotations.as_quat())


def test_slerp_first_key_is_exact() -> None:
    s = lks.Slerp(T5, lks.Rotation.from_quat(Q5))
    np.testing.assert_array_equal(s(0.0).as_quat(), Q5[0])
    assert s(0.0).single and not s([0.0]).single


BAD_SLERP = {
    "single rotation": (T5[:1], lambda m: m.Rotation.from_quat(Q5[0])),
    "one rotation": (T5[:1], lambda m: m.Rotation.from_quat(Q5[:1])),
    "empty": ([], lambda m: m.Rotation.from_quat(np.zeros((0, 4)))),
    "2-D rotations": (T5[:2], lambda m: m.Rotation.from_quat(Q5[:4].reshape(2, 2, 4))),
    "2-D times": (T5.reshape(5, 1), lambda m: m.Rotation.from_quat(Q5)),
    "scalar times": (0.0, lambda m: m.Rotation.from_quat(Q5[:2])),
    "fewer times": (T5[:4], lambda m: m.Rotation.from_quat(Q5)),
    "more times": (np.arange(6.0), lambda m: m.Rotation.from_quat(Q5)),
    "decreasing times": (T5[::-1], lambda m: m.Rotation.from_quat(Q5)),
    "repeated time": ([0, 1, 1, 2, 3], lambda m: m.Rotation.from_quat(Q5)),
    "string times": (["a", "b"], lambda m: m.Rotation.from_quat(Q5[:2])),
    "not a rotation": (T5[:2], lambda m: Q5[:2]),
}


@pytest.mark.parametrize("name", list(BAD_SLERP))
def test_slerp_bad_construction(name: str) -> None:
    times, rot = BAD_SLERP[name]
    ref, got = same(lambda m: m.Slerp(times, rot(m)))
    assert isinstance(ref, Exception) and isinstance(got, Exception)


@pytest.mark.parametrize(
    "tq", [-0.1, 7.0001, [0.0, 8.0], [[0.0, 1.0]], np.nan, [1.0, np.nan], np.inf, "x"], ids=repr
)
def test_slerp_bad_queries(tq: Any) -> None:
    ref, got = same(lambda m: m.Slerp(T5, m.Rotation.from_quat(Q5))(tq))
    assert isinstance(ref, Exception) and isinstance(got, Exception)


def test_slerp_out_of_range_message_names_the_query() -> None:
    s = lks.Slerp(T5, lks.Rotation.from_quat(Q5))
    with pytest.raises(ValueError, match=r"\[0.0, 7.0\].*times\[1\] = 8.0"):
        s([1.0, 8.0, 9.0])


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_slerp_stricter_non_finite_key_times(bad: float) -> None:
    t = [0.0, 1.0, bad]
    # scipy accepts the key times and returns NaN rotations later
    sst.Slerp(t, sst.Rotation.from_quat(Q5[:3]))
    with pytest.raises(ValueError, match=r"times\[2\] = .* is not finite"):
        lks.Slerp(t, lks.Rotation.from_quat(Q5[:3]))


def test_slerp_rejects_a_scipy_rotation() -> None:
    with pytest.raises(TypeError, match="liekit.scipy.Rotation"):
        lks.Slerp([0, 1], sst.Rotation.from_quat(Q5[:2]))  # type: ignore[arg-type]


# --------------------------------------------------------- RotationSpline


@pytest.mark.parametrize("order", [0, 1, 2])
@pytest.mark.parametrize("tq", QUERIES + [-1.0, 9.0, [-2.0, 0.5, 8.0]], ids=repr)
def test_spline_random_keys(tq: Any, order: int) -> None:
    same(lambda m: m.RotationSpline(T5, m.Rotation.from_quat(Q5))(tq, order), 1e-11, 1e-11)


# (the π rotation with w = 0 exactly is the one difference: see below)
SPLINE_ADVERSARIAL = [k for k in ADVERSARIAL if k != "pi about x (w = 0)"]


@pytest.mark.parametrize("order", [0, 1, 2])
@pytest.mark.parametrize("name", SPLINE_ADVERSARIAL)
def test_spline_adversarial_keys(name: str, order: int) -> None:
    q = ADVERSARIAL[name]
    tq = np.linspace(-0.5, 2.5, 25)
    same(lambda m: m.RotationSpline([0, 1, 2], m.Rotation.from_quat(q))(tq, order), 1e-9, 1e-9)


@pytest.mark.parametrize("order", [0, 1, 2])
def test_spline_two_keys_and_many_keys(order: int) -> None:
    same(lambda m: m.RotationSpline([0, 2], m.Rotation.from_quat(Q5[:2]))([0, 1, 2], order))
    q = quats(100)
    t = np.cumsum(RNG.uniform(0.1, 1.0, 100))
    tq = np.concatenate([t, RNG.uniform(t[0], t[-1], 300)])
    same(lambda m: m.RotationSpline(t, m.Rotation.from_quat(q))(tq, order), 1e-9, 1e-9)


@pytest.mark.parametrize("order", [1.0, True, np.int64(2), 3, -1, 0.5, "a", None], ids=repr)
def test_spline_order_argument(order: Any) -> None:
    same(lambda m: m.RotationSpline(T5, m.Rotation.from_quat(Q5))([0.5, 2.0], order), 1e-11, 1e-11)


def test_spline_attributes() -> None:
    ref, got = (m.RotationSpline(T5, m.Rotation.from_quat(Q5)) for m in (sst, lks))
    np.testing.assert_array_equal(got.times, ref.times)
    assert got.times.dtype == np.float64
    np.testing.assert_allclose(got.rotations.as_quat(), ref.rotations.as_quat(), atol=1e-15)
    assert got.rotations is got.rotations  # the object passed in, as scipy
    np.testing.assert_allclose(got.interpolator.c, ref.interpolator.c, rtol=1e-12, atol=1e-13)
    np.testing.assert_array_equal(got.interpolator.x, ref.interpolator.x)


BAD_SPLINE = {k: v for k, v in BAD_SLERP.items() if k not in ("not a rotation", "empty")}


@pytest.mark.parametrize("name", list(BAD_SPLINE))
def test_spline_bad_construction(name: str) -> None:
    times, rot = BAD_SPLINE[name]
    ref, got = same(lambda m: m.RotationSpline(times, rot(m)))
    assert isinstance(ref, Exception) and isinstance(got, Exception)


@pytest.mark.parametrize("tq", [[[0.0, 1.0]], np.zeros((2, 2)), "x"], ids=repr)
def test_spline_bad_queries(tq: Any) -> None:
    ref, got = same(lambda m: m.RotationSpline(T5, m.Rotation.from_quat(Q5))(tq))
    assert isinstance(ref, Exception) and isinstance(got, Exception)


def test_spline_not_a_rotation() -> None:
    # scipy raises AttributeError (it reads `rotations.single`); liekit a TypeError
    with pytest.raises(AttributeError):
        sst.RotationSpline(T5[:2], Q5[:2])
    with pytest.raises(TypeError, match="liekit.scipy.Rotation"):
        lks.RotationSpline(T5[:2], Q5[:2])  # type: ignore[arg-type]


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_spline_stricter_non_finite_times(bad: float) -> None:
    # NaN key times: scipy raises ValueError too (deep inside); infinite ones
    # it accepts (NaN results later), liekit raises
    for t in ([0.0, 1.0, bad], [0.0, bad]):
        if np.isnan(bad):
            same(lambda m, t=t: m.RotationSpline(t, m.Rotation.from_quat(Q5[: len(t)])))
        else:
            sst.RotationSpline(t, sst.Rotation.from_quat(Q5[: len(t)]))
        with pytest.raises(ValueError, match="NaN or infinite"):
            lks.RotationSpline(t, lks.Rotation.from_quat(Q5[: len(t)]))
    s_ref = sst.RotationSpline(T5, sst.Rotation.from_quat(Q5))
    assert np.isnan(s_ref([bad], 1)).all()
    s = lks.RotationSpline(T5, lks.Rotation.from_quat(Q5))
    for order in (0, 1, 2):
        with pytest.raises(ValueError):
            s([0.0, bad], order)


def test_spline_keys_are_hit() -> None:
    s = lks.RotationSpline(T5, lks.Rotation.from_quat(Q5))
    got = s(T5).as_quat()
    dots = np.abs(np.sum(got * Q5, axis=-1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-14)


def test_spline_empty_stack_is_a_value_error() -> None:
    # scipy fails with an IndexError deep inside; liekit says what is wrong
    with pytest.raises(IndexError):
        sst.RotationSpline([], sst.Rotation.from_quat(np.zeros((0, 4))))
    with pytest.raises(ValueError, match="at least 2"):
        lks.RotationSpline([], lks.Rotation.from_quat(np.zeros((0, 4))))


def test_spline_exact_pi_segment_is_a_valid_spline() -> None:
    # keys [I, Rx(π) stored with w = 0, I]: the relative rotation of the second
    # segment is exactly π, where +π and −π about x are the same rotation.
    # scipy's as_rotvec makes x positive (+π: the spline keeps turning at a
    # constant rate); liekit's core keeps the stored quaternion's sign (−π:
    # the spline turns back). Both interpolate the keys with continuous rate.
    q = ADVERSARIAL["pi about x (w = 0)"]
    s = lks.RotationSpline([0, 1, 2], lks.Rotation.from_quat(q))
    keys = s([0.0, 1.0, 2.0]).as_quat()
    np.testing.assert_allclose(np.abs(np.sum(keys * q, axis=-1)), 1.0, atol=1e-12)
    ref = sst.RotationSpline([0, 1, 2], sst.Rotation.from_quat(q))
    np.testing.assert_allclose(ref([0.5, 1.5], 1), [[np.pi, 0, 0]] * 2, atol=1e-12)
    np.testing.assert_allclose(s([0.5, 1.5], 1), [[1.25 * np.pi, 0, 0], [-1.25 * np.pi, 0, 0]])
