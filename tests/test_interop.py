"""Interop of liekit's objects: ``pickle`` (every protocol), ``copy.copy`` and
``copy.deepcopy`` round trips (bits, dtype, shape, class, read-only flag),
``==`` / ``!=`` / hashing of group elements, and the scipy conversions
(``SO3.from_scipy`` / ``to_scipy``, ``SE3.from_scipy`` / ``to_scipy``)."""

from __future__ import annotations

import copy
import pickle
import sys
from typing import Any

import numpy as np
import pytest

import liekit
import liekit.scipy as lks
from liekit import SE2, SE3, SO2, SO3
from liekit._base import wrap

GROUPS = [SO2, SE2, SO3, SE3]
SHAPES = [(), (0,), (3,), (2, 3)]
DTYPES = [np.float64, np.float32]
PROTOCOLS = list(range(pickle.HIGHEST_PROTOCOL + 1))


class MySO3(SO3):
    """A subclass with instance attributes (a ``__dict__``)."""


class SlottedSE3(SE3):
    __slots__ = ()


def _copies(obj: Any) -> list[Any]:
    out = [pickle.loads(pickle.dumps(obj, protocol=p)) for p in PROTOCOLS]
    return out + [copy.copy(obj), copy.deepcopy(obj)]


def _same_element(a: Any, b: Any) -> None:
    assert type(a) is type(b)
    assert a.shape == b.shape and a.dtype == b.dtype
    np.testing.assert_array_equal(a.params, b.params, strict=True)
    assert not b.params.flags.writeable


# ------------------------------------------------------- pickle and copies


@pytest.mark.parametrize("dtype", DTYPES, ids=lambda d: np.dtype(d).name)
@pytest.mark.parametrize("shape", SHAPES, ids=str)
@pytest.mark.parametrize("G", GROUPS + [MySO3, SlottedSE3], ids=lambda g: g.__name__)
def test_groups_round_trip_exactly(G: Any, shape: tuple[int, ...], dtype: Any) -> None:
    g = G.random(shape, rng=3).astype(dtype)
    for c in _copies(g):
        _same_element(g, c)


def test_subclass_instance_attributes_survive() -> None:
    g = MySO3.random(2, rng=0)
    g.label = "imu"  # type: ignore[attr-defined]
    for c in _copies(g):
        assert c.label == "imu"
        _same_element(g, c)


def test_deepcopy_is_independent() -> None:
    g = SO3.random(3, rng=0)
    c = copy.deepcopy(g)
    c[0] = SO3.identity()
    assert not (g.params[0] == c.params[0]).all()


def _keys() -> tuple[np.ndarray, SO3]:
    return np.array([0.0, 1.0, 2.5, 4.0]), SO3.random(4, rng=5)


def _helpers() -> dict[str, Any]:
    t, g = _keys()
    from liekit.trajectory import Trajectory

    return {
        "Interpolator": liekit.Interpolator(t, g),
        "RotationSpline": liekit.RotationSpline(t, g),
        "LieBSpline": liekit.LieBSpline(SE3.random(6, rng=1), 0.5),
        "Trajectory": Trajectory(t, SE3.random(4, rng=2)),
        "scipy.Slerp": lks.Slerp(t, lks.Rotation._wrap(g)),
        "scipy.RotationSpline": lks.RotationSpline(t, lks.Rotation._wrap(g)),
        "scipy.Rotation": lks.Rotation._wrap(g),
        "scipy.RigidTransform": lks.RigidTransform._wrap(SE3.random(4, rng=2)),
    }


def _evaluate(name: str, obj: Any) -> np.ndarray:
    """A number-valued use of each helper object."""
    tq = np.array([0.0, 0.7, 3.9])
    if name in ("Interpolator", "RotationSpline"):
        return obj(tq).params
    if name == "LieBSpline":
        return obj(np.linspace(*obj.valid_time_range, 5)).params
    if name == "Trajectory":
        return np.concatenate([obj.timestamps, obj.poses.params.ravel()])
    if name in ("scipy.Slerp", "scipy.RotationSpline"):
        return obj(tq).as_quat()
    return obj._g.params


# every class pickles at every protocol (slotted classes through
# ``_common.slots_getstate``); none is exempt
_NO_OLD_PROTOCOLS: set[str] = set()


@pytest.mark.parametrize("name", list(_helpers()))
def test_helper_objects_round_trip(name: str) -> None:
    obj = _helpers()[name]
    ref = _evaluate(name, obj)
    protocols = [p for p in PROTOCOLS if p >= 2 or name not in _NO_OLD_PROTOCOLS]
    copies = [pickle.loads(pickle.dumps(obj, protocol=p)) for p in protocols]
    for c in copies + [copy.copy(obj), copy.deepcopy(obj)]:
        assert type(c) is type(obj)
        np.testing.assert_array_equal(_evaluate(name, c), ref, strict=True)


def test_slerp_and_spline_keep_read_only_arrays_read_only() -> None:
    t, g = _keys()
    s = lks.RotationSpline(t, lks.Rotation._wrap(g))
    for c in [pickle.loads(pickle.dumps(s, protocol=p)) for p in PROTOCOLS if p >= 2]:
        assert c._coeffs.flags.writeable == s._coeffs.flags.writeable
        assert c._q.flags.writeable == s._q.flags.writeable is False
        assert c.times.flags.writeable  # a plain array, as scipy's


# --------------------------------------------------------------- equality


def _neg(g: Any) -> Any:
    """The same elements with the quaternion negated (SO3, SE3)."""
    p = np.array(g.params)
    p[..., :4] *= -1
    p.flags.writeable = False
    return wrap(type(g), p)


@pytest.mark.parametrize("G", GROUPS, ids=lambda g: g.__name__)
def test_eq_is_elementwise_and_numpy_like(G: Any) -> None:
    a = G.random((2, 3), rng=0)
    b = copy.deepcopy(a)
    b[0, 1] = G.identity()
    eq = a == b
    assert isinstance(eq, np.ndarray) and eq.dtype == bool and eq.shape == (2, 3)
    np.testing.assert_array_equal(eq, [[True, False, True], [True, True, True]])
    np.testing.assert_array_equal(a != b, ~eq)
    with pytest.raises(ValueError, match="ambiguous"):
        if a == b:
            pass
    one = a[1, 2]
    assert isinstance(one == one, np.bool_) and bool(one == one)
    assert isinstance(one != one, np.bool_) and not (one != one)
    assert (one == G.identity()) == bool(np.all(one.params == G.identity().params))
    # broadcasting: one element against a batch
    np.testing.assert_array_equal(a == one, [[False, False, False], [False, False, True]])
    with pytest.raises(ValueError, match=r"batch shapes \(2, 3\) and \(2,\) do not broadcast"):
        _ = a == a[:, 0]
    empty = G.identity((0,))
    assert (empty == empty).shape == (0,)


@pytest.mark.parametrize("G", [SO3, SE3], ids=lambda g: g.__name__)
def test_q_and_minus_q_are_equal(G: Any) -> None:
    a = G.random((4,), rng=1)
    assert (a == _neg(a)).all() and not (a != _neg(a)).any()
    if G is SE3:  # the sign flips the rotation only: a translation differs
        p = np.array(_neg(a).params)
        p[..., 4] += 1.0
        assert not (a == SE3.from_params(p)).any()


def test_dtypes_compare_by_value() -> None:
    a = SO3.random(3, rng=2).astype(np.float32)
    a64 = wrap(SO3, a.params.astype(np.float64))  # the same values in float64
    assert (a == a64).all() and (a64 == a).all()
    assert not (a == a.astype(np.float64)).all()  # astype renormalizes in float64
    assert (SO3.rz(0.1) == SO3.rz(0.1)) and not (SO3.rz(0.1) == SO3.rz(0.1 + 1e-15))


@pytest.mark.parametrize("other", [SO2.identity(), SE3.identity(), 1.0, None, "SO3", np.eye(3)])
def test_eq_with_other_types_is_false(other: Any) -> None:
    g = SO3.identity()
    assert (g == other) is False and (g != other) is True


def test_eq_with_a_subclass_of_the_same_group() -> None:
    g = SO3.random(2, rng=4)
    assert (wrap(MySO3, g.params) == g).all() and (g == wrap(MySO3, g.params)).all()


@pytest.mark.parametrize("G", GROUPS, ids=lambda g: g.__name__)
def test_elements_are_unhashable_and_truthy(G: Any) -> None:
    for g in (G.identity(), G.identity(3)):
        with pytest.raises(TypeError, match="unhashable"):
            hash(g)
        with pytest.raises(TypeError):
            {g}  # noqa: B018
        assert bool(g) is True
    assert bool(G.identity((0,))) is True  # unlike an empty array: always true


def test_isclose_is_the_tolerant_comparison() -> None:
    a = SO3.rz(0.3)
    b = SO3.rz(0.3 + 1e-12)
    assert not (a == b) and a.isclose(b)


# -------------------------------------------------------- scipy conversions

sst = pytest.importorskip("scipy.spatial.transform")


@pytest.mark.parametrize("shape", SHAPES, ids=str)
def test_so3_to_scipy_and_back_is_exact(shape: tuple[int, ...]) -> None:
    g = SO3.random(shape, rng=7)
    r = g.to_scipy()
    assert isinstance(r, sst.Rotation)
    assert r.single == (shape == ()) and np.shape(r.as_quat()) == shape + (4,)
    np.testing.assert_array_equal(r.as_quat(), g.params, strict=True)
    back = SO3.from_scipy(r)
    _same_element(g, back)


@pytest.mark.parametrize("shape", SHAPES, ids=str)
def test_so3_from_scipy_matches_scipy(shape: tuple[int, ...]) -> None:
    r = sst.Rotation.from_quat(np.random.default_rng(0).normal(size=shape + (4,)))
    g = SO3.from_scipy(r)
    assert g.shape == shape and g.dtype == np.float64
    np.testing.assert_array_equal(g.params, r.as_quat())
    v = np.array([0.3, -1.0, 2.0])
    np.testing.assert_allclose(g.act(v), r.apply(v) if shape else r.apply(v), atol=1e-14)


def test_so3_float32_goes_to_scipy_as_float64() -> None:
    g = SO3.random(3, rng=1).astype(np.float32)
    r = g.to_scipy()
    assert r.as_quat().dtype == np.float64
    back = SO3.from_scipy(r)
    assert back.dtype == np.float64 and back.astype(np.float32).isclose(g).all()


def test_so3_from_scipy_normalizes_a_non_unit_rotation() -> None:
    r = sst.Rotation([0.0, 0.0, 0.0, 2.0], normalize=False)
    np.testing.assert_array_equal(SO3.from_scipy(r).params, [0.0, 0.0, 0.0, 1.0])


@pytest.mark.parametrize("shape", SHAPES, ids=str)
def test_se3_to_scipy_and_back(shape: tuple[int, ...]) -> None:
    T = SE3.random(shape, rng=8)
    s = T.to_scipy()
    assert isinstance(s, sst.RigidTransform) and s.single == (shape == ())
    np.testing.assert_allclose(s.as_matrix(), T.as_matrix(), atol=1e-15)
    back = SE3.from_scipy(s)
    assert back.shape == shape and back.dtype == np.float64
    assert np.all(back.isclose(T, atol=1e-14))
    np.testing.assert_array_equal(back.params[..., 4:], T.params[..., 4:])


def test_liekit_scipy_objects_convert_without_copy() -> None:
    g = SO3.random(3, rng=9)
    r = lks.Rotation._wrap(g)
    assert SO3.from_scipy(r).params is g.params
    T = SE3.random(2, rng=9)
    assert SE3.from_scipy(lks.RigidTransform._wrap(T)).params is T.params
    assert type(MySO3.from_scipy(r)) is MySO3


@pytest.mark.parametrize(
    "call",
    [
        lambda: SO3.from_scipy(np.array([0.0, 0, 0, 1])),
        lambda: SO3.from_scipy(sst.RigidTransform.identity()),
        lambda: SE3.from_scipy(sst.Rotation.identity()),
        lambda: SE3.from_scipy(SE3.identity()),
    ],
)
def test_from_scipy_of_a_wrong_type_is_a_type_error(call: Any) -> None:
    with pytest.raises(TypeError, match="from_scipy takes"):
        call()


@pytest.mark.parametrize("G", [SO3, SE3], ids=lambda g: g.__name__)
def test_to_scipy_without_scipy_names_the_extra(G: Any, monkeypatch: Any) -> None:
    # a None entry in sys.modules makes the import raise ImportError, as when
    # scipy is not installed (scipy may be imported already by other tests)
    for name in ("scipy", "scipy.spatial", "scipy.spatial.transform"):
        monkeypatch.setitem(sys.modules, name, None)
    with pytest.raises(ImportError, match=r"pip install liekit\[scipy\]"):
        G.identity().to_scipy()
