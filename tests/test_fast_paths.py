"""The compiled one-element fast paths (``_core.Element``) agree bit for bit with
the batch kernels, and every case they do not take falls back to the Python
layer with its rules (coercion, errors, jacobians, out=, float32)."""

import pickle

import numpy as np
import pytest

from liekit import SE2, SE3, SO2, SO3

GROUPS = [SO2, SE2, SO3, SE3]


def _one(cls, seed=0):
    """A single float64 element built by the batch path, and its tangent."""
    rng = np.random.default_rng(seed)
    tau = rng.normal(size=(1, cls.dof)) * 0.7
    return cls.exp(tau)[0], tau[0]


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("cls", GROUPS)
def test_fast_paths_equal_the_batch_kernels(cls, dtype):
    rng = np.random.default_rng(1)
    for _ in range(5):
        tau = rng.normal(size=(2, cls.dof)).astype(dtype)
        pts = rng.normal(size=(cls.point_dim,)).astype(dtype)
        batch = cls.exp(tau)  # batch path
        a, b = cls.exp(tau[0]), cls.exp(tau[1])  # fast path (inline results)
        assert a.dtype == dtype and a.log().dtype == dtype and (a @ b).dtype == dtype
        np.testing.assert_array_equal(a.params, batch.params[0])
        np.testing.assert_array_equal((a @ b).params, (batch[:1] @ batch[1:]).params[0])
        np.testing.assert_array_equal(a.inverse().params, batch.inverse().params[0])
        np.testing.assert_array_equal(a.log(), batch.log()[0])
        np.testing.assert_array_equal(a.as_matrix(), batch.as_matrix()[0])
        # one element on one point: the same bits as the kernel's one-element path
        np.testing.assert_array_equal(a.act(pts), cls.exp(tau[0]).act(pts[None])[0])
        if dtype == np.float64:  # (a list of floats is float64)
            np.testing.assert_array_equal(a.act(pts), a.act(pts.tolist()))
        np.testing.assert_array_equal(a.act(pts), a.act(pts, out=np.empty_like(pts)))
        scaled = cls.from_params(batch.params[1:] * dtype(3.0)).params[0]
        np.testing.assert_array_equal(cls.from_params(b.params * dtype(3.0)).params, scaled)


@pytest.mark.parametrize("cls", GROUPS)
def test_fast_path_results_are_ordinary_elements(cls):
    a, tau = _one(cls)
    x = cls.exp(tau) @ a
    assert type(x) is cls and x.shape == () and x.dtype == np.float64
    assert not x.params.flags.writeable
    assert x.params is x.params  # built once, then cached
    y = pickle.loads(pickle.dumps(x))
    assert type(y) is cls
    np.testing.assert_array_equal(y.params, x.params)
    for out in (x.log(), x.as_matrix(), x.act(np.zeros(cls.point_dim))):
        assert out.flags.writeable and out.flags.c_contiguous and out.dtype == np.float64


@pytest.mark.parametrize("cls", GROUPS)
def test_cases_outside_the_fast_paths_fall_back(cls):
    a, tau = _one(cls)
    # lists and integers are coerced by the Python layer
    np.testing.assert_allclose(cls.exp(list(tau)).params, a.params, rtol=0, atol=1e-15)
    np.testing.assert_allclose(
        a.act([1, 0][: cls.point_dim] + [0] * (cls.point_dim - 2)), a.act(np.eye(cls.point_dim)[0])
    )
    # float32 keeps its dtype
    a32 = cls.exp(tau.astype(np.float32))
    assert a32.dtype == np.float32 and (a32 @ a32).dtype == np.float32
    assert a32.log().dtype == np.float32
    # jacobians and out=
    x, j = cls.exp(tau, jacobians=True)
    assert j.shape == (cls.dof, cls.dof)
    w, j = a.log(jacobians=True)
    assert j.shape == (cls.dof, cls.dof)
    inv, j = a.inverse(jacobians=True)
    np.testing.assert_array_equal(inv.params, a.inverse().params)
    buf = np.empty(cls.dof)
    assert a.log(out=buf) is buf
    np.testing.assert_array_equal(buf, a.log())
    m = np.empty((cls.matrix_dim, cls.matrix_dim))
    assert a.as_matrix(out=m) is m
    # a batch of points broadcasts against the one element
    pts = np.ones((5, cls.point_dim))
    assert a.act(pts).shape == (5, cls.point_dim)
    # mixing float32 and float64 promotes to float64
    assert (a @ a32).dtype == np.float64


@pytest.mark.parametrize("cls", GROUPS)
def test_bad_input_still_raises_clearly(cls):
    a, tau = _one(cls)
    bad = tau.copy()
    bad[0] = np.nan
    with pytest.raises(ValueError, match="NaN or infinite"):
        cls.exp(bad)
    with pytest.raises(ValueError, match="shape"):
        cls.exp(np.zeros(cls.dof + 1))
    with pytest.raises(ValueError):
        cls.from_params(np.zeros(cls.param_dim))
    with pytest.raises(ValueError, match="NaN or infinite"):
        cls.from_params(np.full(cls.param_dim, np.inf))
    other = SO3 if cls is not SO3 else SE3
    b, _ = _one(other)
    with pytest.raises(TypeError):
        a @ b
    with pytest.raises(TypeError):
        a @ np.eye(cls.matrix_dim)


def test_an_element_without_parameters_says_so():
    # every group is built from parameters (a TypeError without them) ...
    for cls in GROUPS:
        with pytest.raises(TypeError):
            cls()
        with pytest.raises(TypeError):
            cls("garbage")
        with pytest.raises(TypeError):
            cls(cls.identity().params, foo=1)
        np.testing.assert_array_equal(cls(cls.identity().params).params, cls.identity().params)
    # ... and an instance made without __init__ says it holds none
    with pytest.raises(AttributeError, match="holds no parameters"):
        _ = SE3.__new__(SE3).params


def test_wrap_refuses_classes_that_are_not_groups():
    from liekit import _core

    with pytest.raises(TypeError, match="not a liekit group class"):
        _core.wrap(dict, np.zeros(4))


def test_results_follow_the_parameter_array():
    # NumPy lets the owner of an array make it writeable again; the compiled
    # paths must read the parameters from it, not from an earlier copy
    x = SO3.identity()
    x.inverse()
    q = x.params
    q.flags.writeable = True
    q[:] = [0.0, 0.0, 1.0, 0.0]
    from liekit import _core

    np.testing.assert_array_equal(x.inverse().params, _core.inverse(x._gid, q))
    np.testing.assert_array_equal(x.log(), _core.log(x._gid, q))


def test_reassigned_class_is_not_computed_as_the_old_group():
    w = SO3.exp(np.array([0.1, 0.2, 0.3]))
    w.__class__ = SE3
    with pytest.raises(ValueError, match="shape"):
        w.inverse()
    with pytest.raises(ValueError, match="shape"):
        w.as_matrix()
