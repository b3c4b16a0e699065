"""The SO3 class: batch semantics, dtypes, indexing, broadcasting, bad input.

Numerical accuracy against mpmath lives in test_accuracy.py; the seed's
equations in test_seed.py; Euler angles in test_euler.py.
"""

import pickle

import numpy as np
import pytest

from liekit import SO3

SHAPES = [(), (1,), (5,), (3, 1, 2)]
DTYPES = [np.float64, np.float32]


def tol(dtype):
    return 16 * np.finfo(dtype).eps


def rodrigues(w):
    """Independent numpy Rodrigues formula for one rotation vector."""
    w = np.asarray(w, dtype=np.float64)
    t = np.linalg.norm(w)
    if t == 0:
        return np.eye(3)
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]) / t
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * k @ k


# ------------------------------------------------------------------ shapes


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("dtype", DTYPES)
def test_shapes_and_dtypes_are_kept(shape, dtype):
    r = SO3.random(shape, rng=1, dtype=dtype)
    assert r.shape == shape and r.dtype == dtype and r.params.shape == shape + (4,)
    assert r.size == int(np.prod(shape)) and r.ndim == len(shape)
    for out, tail in [
        (r.as_quat(), (4,)),
        (r.as_matrix(), (3, 3)),
        (r.log(), (3,)),
        (r.as_rotvec(), (3,)),
        (r.as_euler("ZYX"), (3,)),
        (r.as_axis_angle()[0], (3,)),
    ]:
        assert out.shape == shape + tail and out.dtype == dtype
    assert np.shape(r.magnitude()) == shape and r.magnitude().dtype == dtype
    assert (r @ r).shape == shape and (r @ r).dtype == dtype
    assert r.inverse().shape == shape
    assert r.act(np.ones(3, dtype)).shape == shape + (3,)
    assert SO3.exp(r.log()).dtype == dtype
    assert SO3.from_matrix(r.as_matrix()).dtype == dtype


def test_single_element_results_are_scalars():
    r = SO3.rz(0.3)
    assert r.shape == ()
    assert isinstance(r.magnitude(), np.floating)
    assert isinstance(r.isclose(r), np.bool_)
    assert r.as_matrix().shape == (3, 3)


def test_integer_input_becomes_float64():
    r = SO3.from_quat([0, 0, 0, 2])
    assert r.dtype == np.float64
    assert np.array_equal(r.params, [0, 0, 0, 1])
    assert SO3.rx(1).dtype == np.float64
    assert SO3.identity().act([1, 2, 3]).dtype == np.float64
    assert SO3.from_quat(np.array([0, 0, 0, 1], np.float16)).dtype == np.float32


def test_mixed_dtypes_promote_to_float64():
    a = SO3.random(3, rng=0, dtype=np.float32)
    b = SO3.random(3, rng=1)
    assert (a @ b).dtype == np.float64 and (b @ a).dtype == np.float64
    assert a.act(np.ones(3)).dtype == np.float64
    assert a.act(np.ones(3, np.float32)).dtype == np.float32


def test_non_contiguous_and_foreign_byte_order_input():
    q = SO3.random((6,), rng=2).as_quat()
    qt = np.asfortranarray(np.stack([q, q]))[:, ::2]  # (2, 3, 4), not C-contiguous
    assert not qt.flags.c_contiguous
    r = SO3.from_quat(qt)
    assert r.shape == (2, 3)
    assert np.allclose(r.params, np.stack([q[::2], q[::2]]))
    big = q.astype(">f8")
    assert np.allclose(SO3.from_quat(big).params, q)
    pts = np.arange(18.0).reshape(3, 6)[:, ::2]  # (3, 3) strided
    rr = SO3.random(3, rng=3)
    assert np.allclose(rr.act(pts), rr.act(np.ascontiguousarray(pts)))


@pytest.mark.parametrize("dtype", DTYPES)
def test_empty_batches(dtype):
    r = SO3.from_quat(np.zeros((0, 4), dtype))
    assert r.shape == (0,) and len(r) == 0
    assert r.as_matrix().shape == (0, 3, 3)
    assert (r @ r).shape == (0,)
    assert r.act(np.ones((0, 3), dtype)).shape == (0, 3)
    assert SO3.identity(0).act(np.ones(3)).shape == (0, 3)
    assert r.as_euler("xyz").shape == (0, 3)


# ------------------------------------------------------------ broadcasting


def test_compose_broadcasts():
    a = SO3.random((3, 1), rng=4)
    b = SO3.random((4,), rng=5)
    c = a @ b
    assert c.shape == (3, 4)
    ma, mb = a.as_matrix(), b.as_matrix()
    assert np.allclose(c.as_matrix(), ma @ mb, atol=1e-14)
    with pytest.raises(ValueError, match=r"\(3,\) and \(4,\)"):
        SO3.random(3, rng=0) @ SO3.random(4, rng=0)


def test_act_broadcasts_one_rotation_many_points_and_back():
    r = SO3.random((), rng=6)
    p = np.random.default_rng(7).normal(size=(10, 3))
    assert np.allclose(r.act(p), p @ r.as_matrix().T, atol=1e-14)
    rs = SO3.random((10,), rng=8)
    assert np.allclose(rs.act(p[0]), np.einsum("nij,j->ni", rs.as_matrix(), p[0]), atol=1e-14)
    assert np.allclose(rs.act(p), np.einsum("nij,nj->ni", rs.as_matrix(), p), atol=1e-14)
    grid = SO3.random((2, 1), rng=9).act(p[:5])
    assert grid.shape == (2, 5, 3)
    with pytest.raises(ValueError, match="points must have shape"):
        r.act(np.ones(4))


def test_composition_acts_in_order():
    a, b = SO3.random(5, rng=10), SO3.random(5, rng=11)
    p = np.random.default_rng(12).normal(size=(5, 3))
    assert np.allclose((a @ b).act(p), a.act(b.act(p)), atol=1e-14)
    assert np.allclose(a.compose(b).params, (a @ b).params)
    assert np.allclose(a.apply(p), a.act(p))


def test_inverse_matches_matrix_inverse():
    r = SO3.random((4, 2), rng=13)
    assert np.allclose(r.inverse().as_matrix(), np.linalg.inv(r.as_matrix()), atol=1e-14)
    assert np.array_equal(r.inv().params, r.inverse().params)


# -------------------------------------------------------- representations


def test_quaternion_orders_and_canonical_sign():
    r = SO3.from_quat([0.1, -0.2, 0.3, -0.9])
    q = r.as_quat()
    assert np.allclose(r.as_quat(scalar_first=True), q[[3, 0, 1, 2]])
    c = r.as_quat(canonical=True)
    assert c[3] > 0 and np.allclose(c, -q)
    assert np.allclose(SO3.from_quat(q[[3, 0, 1, 2]], scalar_first=True).params, q)
    w0 = SO3.from_quat([0.0, -0.6, 0.8, 0.0]).as_quat(canonical=True)
    assert np.array_equal(w0, [0.0, 0.6, -0.8, 0.0])
    # as_quat is a writable copy; params is read-only
    q[0] = 5.0
    assert r.params[0] != 5.0
    with pytest.raises(ValueError):
        r.params[0] = 1.0


def test_rotvec_degrees_and_exp_alias():
    v = np.array([10.0, -20.0, 30.0])
    r = SO3.from_rotvec(v, degrees=True)
    assert np.allclose(r.as_matrix(), rodrigues(np.deg2rad(v)), atol=1e-15)
    assert np.allclose(r.as_rotvec(degrees=True), v)
    assert np.allclose(SO3.exp(np.deg2rad(v)).params, r.params)


def test_axis_angle():
    axis = np.array([[1.0, 2.0, 2.0], [0.0, 0.0, -5.0]])
    angle = np.array([0.5, 3.0])
    r = SO3.from_axis_angle(axis, angle)
    u = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    assert np.allclose(r.as_matrix()[0], rodrigues(u[0] * 0.5), atol=1e-15)
    ax, an = r.as_axis_angle()
    assert np.allclose(ax, u) and np.allclose(an, angle)
    ax, an = SO3.identity().as_axis_angle()
    assert np.array_equal(ax, [1.0, 0.0, 0.0]) and an == 0
    # broadcasting one axis against many angles; degrees
    many = SO3.from_axis_angle([0, 0, 1], [90, 180], degrees=True)
    assert many.shape == (2,) and np.allclose(many.magnitude(), [np.pi / 2, np.pi])
    with pytest.raises(ValueError, match=r"axis at index \(1,\) has zero norm"):
        SO3.from_axis_angle([[1, 0, 0], [0, 0, 0]], 1.0)


@pytest.mark.parametrize("degrees", [False, True])
def test_axis_angle_scalar_angle_and_broadcasting(degrees):
    """A scalar angle (0-d after the degree conversion too) gives shape (); one
    angle broadcasts over many axes and one axis over many angles."""
    unit = np.rad2deg(1.0) if degrees else 1.0
    z = [0, 0, 1]
    one = SO3.from_axis_angle(z, 0.5 * unit, degrees=degrees)
    assert one.shape == () and one.dtype == np.float64
    assert np.allclose(one.as_matrix(), rodrigues([0, 0, 0.5]), atol=1e-15)
    for angle in [90, np.float64(90.0), np.array(90.0), np.float32(90.0)]:
        r = SO3.from_axis_angle(z, angle * (1.0 if degrees else np.pi / 180), degrees=degrees)
        assert r.shape == ()
        assert np.allclose(r.as_matrix(), rodrigues([0, 0, np.pi / 2]), atol=1e-6)
    axes = np.array([[1.0, 0, 0], [0, 2.0, 0], [0, 0, 3.0], [1.0, 1, 1]])
    many_axes = SO3.from_axis_angle(axes, 0.7 * unit, degrees=degrees)
    assert many_axes.shape == (4,)
    u = axes / np.linalg.norm(axes, axis=-1, keepdims=True)
    for k in range(4):
        assert np.allclose(many_axes.as_matrix()[k], rodrigues(0.7 * u[k]), atol=1e-15)
    angles = np.array([[0.1, 0.2, 0.3], [-1.0, 2.0, 3.0]])
    many_angles = SO3.from_axis_angle([1, 1, 1], angles * unit, degrees=degrees)
    assert many_angles.shape == (2, 3)
    assert np.allclose(many_angles.magnitude(), np.abs(angles), atol=1e-15)
    grid = SO3.from_axis_angle(axes[:, None, :], angles[1] * unit, degrees=degrees)
    assert grid.shape == (4, 3)
    assert np.allclose(grid.as_matrix()[3, 2], rodrigues(3.0 * u[3]), atol=1e-14)
    with pytest.raises(ValueError):
        SO3.from_axis_angle(axes, np.ones(3), degrees=degrees)


@pytest.mark.parametrize("degrees", [False, True])
@pytest.mark.parametrize(
    ("axis_dtype", "angle_dtype", "expected"),
    [
        (np.float32, np.float32, np.float32),
        (np.float64, np.float64, np.float64),
        (np.float32, np.float64, np.float64),
        (np.float64, np.float32, np.float64),
        (np.int64, np.float32, np.float64),
        (np.float32, np.int64, np.float64),
        (np.int64, np.int64, np.float64),
    ],
)
def test_axis_angle_dtypes(axis_dtype, angle_dtype, expected, degrees):
    """NumPy's promotion of the two dtypes (integers count as float64), for a
    scalar angle and for batches."""
    axis = np.array([0, 0, 2], axis_dtype)
    for angle in [np.array(1, angle_dtype), np.array([1, 2], angle_dtype)]:
        r = SO3.from_axis_angle(axis, angle, degrees=degrees)
        assert r.dtype == expected and r.shape == angle.shape
        ref = np.deg2rad(angle.astype(np.float64)) if degrees else angle.astype(np.float64)
        assert np.allclose(r.magnitude(), ref, atol=8 * np.finfo(expected).eps)


def test_elementals_take_any_shape():
    a = np.linspace(-3, 3, 6).reshape(2, 3)
    for f, k in [(SO3.rx, 0), (SO3.ry, 1), (SO3.rz, 2)]:
        r = f(a)
        assert r.shape == (2, 3)
        ax = np.zeros(3)
        ax[k] = 1
        assert np.allclose(r.as_matrix()[1, 2], rodrigues(ax * a[1, 2]), atol=1e-15)
        assert np.allclose(f(90, degrees=True).magnitude(), np.pi / 2)


def test_hat_vee():
    w = np.random.default_rng(14).normal(size=(4, 3))
    h = SO3.hat(w)
    assert h.shape == (4, 3, 3)
    assert np.allclose(h, -np.swapaxes(h, -1, -2))
    assert np.allclose(np.einsum("nij,nj->ni", h, w[::-1]), np.cross(w, w[::-1]))
    assert np.array_equal(SO3.vee(h), w)
    with pytest.raises(ValueError, match=r"\(\.\.\., 3, 3\)"):
        SO3.vee(np.zeros((3, 4)))


def test_magnitude_and_isclose():
    r = SO3.rx([0.0, 1e-7, 1.0, np.pi])
    assert np.allclose(r.magnitude(), [0, 1e-7, 1, np.pi], rtol=1e-15)
    s = SO3.from_quat(-r.params)  # the same rotations
    assert np.all(r.isclose(s))
    assert not SO3.rx(1e-6).isclose(SO3.identity())
    assert SO3.rx(1e-6).isclose(SO3.identity(), atol=1e-5)
    assert np.array_equal(r.isclose(SO3.identity()), [True, False, False, False])


# --------------------------------------------------- indexing and batching


def test_indexing_slicing_iteration():
    r = SO3.random((4, 3), rng=15)
    assert r[0].shape == (3,) and r[0, 1].shape == ()
    assert r[1:3].shape == (2, 3) and r[..., 0].shape == (4,)
    assert r[:, None].shape == (4, 1, 3)
    assert r[np.array([True, False, True, False])].shape == (2, 3)
    assert np.array_equal(r[2, 1].params, r.params[2, 1])
    assert np.array_equal(r[..., 0].params, r.params[:, 0])
    assert len(r) == 4 and [x.shape for x in r] == [(3,)] * 4
    with pytest.raises(TypeError):
        len(SO3.identity())
    with pytest.raises(TypeError):
        SO3.identity()[0]
    with pytest.raises(IndexError):
        r[7]


def test_setitem_reshape_concatenate():
    r = SO3.identity(5)
    r[2] = SO3.rz(1.0)
    assert np.isclose(r.magnitude()[2], 1.0) and r.magnitude()[0] == 0
    r[:] = SO3.rx(0.5)
    assert np.allclose(r.magnitude(), 0.5)
    b = SO3.random((2, 3), rng=16)
    assert b.reshape(3, 2).shape == (3, 2) and b.reshape((-1,)).shape == (6,)
    assert np.array_equal(b.reshape(6).params, b.params.reshape(6, 4))
    c = SO3.concatenate([b, SO3.random((1, 3), rng=17)])
    assert c.shape == (3, 3)
    assert SO3.concatenate([b, b], axis=-1).shape == (2, 6)
    with pytest.raises(ValueError):
        SO3.concatenate([SO3.identity(), SO3.identity()])
    with pytest.raises(TypeError):
        SO3.concatenate([b, 3])


def test_identity_random_and_seeding():
    e = SO3.identity((2, 3), dtype=np.float32)
    assert e.shape == (2, 3) and e.dtype == np.float32 and np.all(e.magnitude() == 0)
    a, b = SO3.random(100, rng=np.random.default_rng(3)), SO3.random(100, rng=3)
    assert np.array_equal(a.params, b.params)
    assert not np.array_equal(SO3.random(3, rng=1).params, SO3.random(3, rng=2).params)
    # uniform: the mean rotation matrix of a Haar sample is ~0
    big = SO3.random(20000, rng=4)
    assert np.abs(big.as_matrix().mean(axis=0)).max() < 0.03
    with pytest.raises(TypeError):
        SO3.random(dtype=np.int32)
    with pytest.raises(TypeError):
        SO3.random(rng="seed")


def test_repr_pickle_astype():
    r = SO3.rz(0.25)
    assert repr(r).startswith("SO3(quat=[")
    assert "shape=(2,)" in repr(SO3.identity(2))
    assert "float32" in repr(SO3.identity(dtype=np.float32))
    b = SO3.random((2, 2), rng=18)
    c = pickle.loads(pickle.dumps(b))
    assert np.array_equal(c.params, b.params) and not c.params.flags.writeable
    f = b.astype(np.float32)
    assert f.dtype == np.float32 and np.allclose(f.params, b.params, atol=1e-7)
    assert SO3([0, 0, 0, 3.0]).isclose(SO3.identity())


# -------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: SO3.from_quat([1, 2, 3]), r"must have shape \(\.\.\., 4\), got \(3,\)"),
        (lambda: SO3.from_quat([[0, 0, 0, 1], [0, 0, 0, 0]]), r"index \(1,\) has zero norm"),
        (
            lambda: SO3.from_quat(np.array([[[0, 0, 0, 1.0]] * 3, [[0, 0, np.nan, 1]] * 3])),
            r"index \(1, 0\) has a NaN",
        ),
        (lambda: SO3.from_quat([0, 0, np.inf, 1]), r"quaternion has a NaN or infinite"),
        (lambda: SO3.from_rotvec([[0, 0, 0], [1, np.nan, 0]]), r"rotation vector at index \(1,\)"),
        (lambda: SO3.exp(np.zeros((2, 2))), r"must have shape \(\.\.\., 3\)"),
        (lambda: SO3.from_matrix(np.diag([1.0, 1.0, -1.0])), r"det <= 0"),
        (lambda: SO3.from_matrix([np.eye(3), -np.eye(3)]), r"matrix at index \(1,\) has det"),
        (lambda: SO3.from_matrix(np.zeros((3, 3))), r"det <= 0"),
        (lambda: SO3.from_matrix(np.diag([2.0, 1.0, 0.5])), r"far from orthogonal"),
        (lambda: SO3.from_matrix(np.full((3, 3), np.nan)), r"NaN or infinite"),
        (lambda: SO3.from_matrix(np.eye(4)), r"\(\.\.\., 3, 3\), got \(4, 4\)"),
        (lambda: SO3.rx([0.0, np.inf]), r"angle at index \(1,\)"),
        (lambda: SO3.from_euler("xyz", [0, np.nan, 0]), r"angles has a NaN"),
        (lambda: SO3.from_euler("xxz", [0, 0, 0]), r"invalid Euler sequence"),
        (lambda: SO3.from_euler("xyz", [0, 0]), r"\(\.\.\., 3\)"),
        (lambda: SO3.identity().as_euler("abc"), r"invalid Euler sequence"),
        (lambda: SO3.from_quat([[1, 0, 0, 0], [0, 1]]), r"cannot be read as an array"),
    ],
)
def test_bad_input_raises_value_error_naming_the_problem(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_bad_types():
    with pytest.raises(TypeError, match="real numbers"):
        SO3.from_quat(np.array([1j, 0, 0, 1]))
    with pytest.raises(TypeError, match="real numbers"):
        SO3.from_quat(["a", "b", "c", "d"])
    with pytest.raises(TypeError):
        SO3.identity() @ np.eye(3)
    with pytest.raises(TypeError):
        SO3.identity().compose(np.eye(3))
    with pytest.raises(TypeError):
        SO3.from_euler(123, [0, 0, 0])


def test_huge_and_tiny_quaternion_norms():
    for s in [1e200, 1e-200, 1e-310]:
        r = SO3.from_quat([s, -s, s, s])
        assert np.allclose(r.params, [0.5, -0.5, 0.5, 0.5], rtol=0, atol=2.3e-16)


def test_from_matrix_projects_slightly_non_orthogonal_input():
    r = SO3.random(50, rng=19)
    m = r.as_matrix() + 1e-6 * np.random.default_rng(20).normal(size=(50, 3, 3))
    p = SO3.from_matrix(m)
    assert np.all(p.isclose(r, atol=1e-5))
    # the nearest rotation Q of M makes Q^T M symmetric (polar decomposition)
    s = np.swapaxes(p.as_matrix(), -1, -2) @ m
    assert np.abs(s - np.swapaxes(s, -1, -2)).max() < 1e-14
    # assume_valid skips checks (and the projection)
    fast = SO3.from_matrix(r.as_matrix(), assume_valid=True)
    assert np.all(fast.isclose(r, atol=1e-14))


def test_small_angle_matrix_keeps_its_skew_part():
    w = np.array([1e-8, -2e-8, 3e-8])
    back = SO3.from_matrix(SO3.exp(w).as_matrix()).log()
    assert np.allclose(back, w, rtol=1e-15, atol=0)


# ------------------------------------------------------------------- out=


def test_out_arrays_are_filled_and_returned():
    r = SO3.random(6, rng=30)
    m = np.empty((6, 3, 3))
    assert r.as_matrix(out=m) is m and np.array_equal(m, r.as_matrix())
    w = np.empty((6, 3))
    assert r.log(out=w) is w and np.array_equal(w, r.log())
    assert r.as_rotvec(out=w) is w
    ang = np.empty(6)
    assert r.magnitude(out=ang) is ang and np.array_equal(ang, r.magnitude())
    p = np.random.default_rng(31).normal(size=(6, 3))
    want = r.act(p)
    out = np.empty_like(p)
    assert r.act(p, out=out) is out and np.array_equal(out, want)
    # in place: out may be the points array itself
    r.act(p, out=p)
    assert np.array_equal(p, want)
    e = np.empty((6, 3))
    assert r.as_euler("ZXZ", out=e) is e and np.array_equal(e, r.as_euler("ZXZ"))
    deg, mask = r.as_euler("xyz", degrees=True, return_gimbal_lock=True, out=e)
    assert deg is e and np.array_equal(e, r.as_euler("xyz", degrees=True)) and mask.shape == (6,)
    q = np.empty((6, 4))
    assert r.as_quat(out=q) is q and np.array_equal(q, r.as_quat())
    assert np.array_equal(
        r.as_quat(canonical=True, scalar_first=True, out=q),
        r.as_quat(canonical=True, scalar_first=True),
    )


def test_bad_out_arrays_raise():
    r = SO3.random(4, rng=32)
    p = np.ones((4, 3))
    for bad in [np.empty((4, 3), np.float32), np.empty((3, 3)), np.empty((4, 3, 2))[..., 0]]:
        with pytest.raises(ValueError, match="out must be a writeable, C-contiguous, aligned f64"):
            r.act(p, out=bad)
    ro = np.empty((4, 3, 3))
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="writeable"):
        r.as_matrix(out=ro)
    with pytest.raises(ValueError, match="out must be a writeable, C-contiguous, aligned f64"):
        r.as_euler("xyz", out=np.empty((4, 4)))
    for bad in [np.empty((4, 3)), np.empty((4, 4), np.float32), ro[..., :4, 0]]:
        with pytest.raises(ValueError, match="out must be a writeable float64 array"):
            r.as_quat(out=bad)
    # overlapping an input without being it: refused
    buf = np.ones(15)
    with pytest.raises(ValueError, match="overlap"):
        r.act(buf[:12].reshape(4, 3), out=buf[3:].reshape(4, 3))
    # broadcasting one point into four rows must not write into the point
    q = np.ones((1, 3))
    with pytest.raises(ValueError):
        r.act(q, out=q)


def test_no_python_copies_of_the_compiled_operations():
    """The operations live once, in the compiled base ``_core.Element``: no
    group class (nor the Python base) carries a ``_*_py`` copy of them, and
    ``_so3`` keeps no unused kernel aliases."""
    import liekit._so3 as mod
    from liekit import SE2, SE3, SO2, _core

    for cls in (SO2, SE2, SO3, SE3):
        for klass in cls.__mro__:
            assert not [k for k in vars(klass) if k.endswith("_py")], klass
        for op in ("compose", "between", "minus", "plus", "inverse", "log", "act", "exp"):
            assert getattr(cls, op) is getattr(_core.Element, op) or op == "exp"
    assert not hasattr(mod, "_exp")


def test_docs_name_the_tutorial_not_the_seed():
    """Users do not have "the seed": equation references name the tutorial
    (``seed`` stays only where it means an RNG seed or a file name)."""
    import pathlib
    import re

    import liekit._so3 as mod

    tutorial = "the tutorial '3D rotation and Lie group' (MathematicalRobotics), eq"
    docs = [mod.__doc__ or ""] + [getattr(SO3, k).__doc__ or "" for k in SO3.__dict__]
    so3_md = pathlib.Path(__file__).parent.parent / "docs" / "so3.md"
    docs.append(so3_md.read_text(encoding="utf-8"))
    for text in docs:
        for line in text.splitlines():
            rest = re.sub(r"int seed|test_seed\.py", "", line)
            assert not re.search(r"\bseed\b", rest, re.IGNORECASE), line
    flat = [" ".join(d.split()) for d in docs]
    for name, eq in [("rx", 1), ("ry", 2), ("rz", 3), ("from_rotvec", 10), ("from_euler", 4)]:
        assert f"{tutorial}. {eq}" in " ".join(getattr(SO3, name).__doc__.split()), name
    assert '"3D rotation and Lie group" (MathematicalRobotics)' in flat[-1]


def test_docstring_examples_run():
    """The ``Examples`` sections of liekit._so3 (the class, from_euler's short
    sequences) are doctests and pass."""
    import doctest

    import liekit._so3 as mod

    result = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 10 and result.failed == 0
