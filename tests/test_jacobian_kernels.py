"""The fused Jacobian kernels of the core (``_core.*_jac``) against the
formulas they implement, assembled here from the primitive kernels (adjoint,
right/left Jacobians and their inverses), for every group, batches and one
element, float64 and float32. Their agreement with the definitions by finite
differences is tested in ``test_jacobians.py`` and ``crates/liekit/tests``."""

import numpy as np
import pytest

from liekit import SE2, SE3, SO2, SO3

GROUPS = [SO2, SE2, SO3, SE3]


def _close(a, b, dt):
    tol = 64 * np.finfo(dt).eps
    scale = 1.0 + np.max(np.abs(b))
    np.testing.assert_allclose(a, b, rtol=0, atol=tol * scale)


@pytest.mark.parametrize("shape", [(), (7,)])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("G", GROUPS)
def test_fused_jacobians_equal_their_formulas(G, dtype, shape):
    rng = np.random.default_rng(5)
    x, y = G.random(shape, rng=rng, dtype=dtype), G.random(shape, rng=rng, dtype=dtype)
    tau = (rng.normal(size=shape + (G.dof,)) * 0.7).astype(dtype)
    eye = np.broadcast_to(np.eye(G.dof, dtype=dtype), shape + (G.dof, G.dof))

    z, ja, jb = x.compose(y, jacobians=True)
    _close(ja, y.inverse().adjoint(), dtype)
    np.testing.assert_array_equal(jb, eye)
    z, ja, jb = x.between(y, jacobians=True)
    _close(ja, -z.inverse().adjoint(), dtype)
    np.testing.assert_array_equal(jb, eye)
    _, j = x.inverse(jacobians=True)
    _close(j, -x.adjoint(), dtype)
    yr, jx, jt = x.plus(tau, jacobians=True)
    _close(jx, G.exp(tau).inverse().adjoint(), dtype)
    _close(jt, G.right_jacobian(tau), dtype)
    yl, jx, jt = x.plus(tau, side="left", jacobians=True)
    np.testing.assert_array_equal(jx, eye)
    _close(jt, yl.inverse().adjoint() @ G.left_jacobian(tau), dtype)
    t, jx, jy = x.minus(y, jacobians=True)
    _close(jx, G.right_jacobian_inv(t), dtype)
    _close(jy, -G.left_jacobian_inv(t), dtype)
    t, jx, jy = x.minus(y, side="left", jacobians=True)
    _close(jx, G.right_jacobian_inv(t) @ y.adjoint(), dtype)
    _close(jy, -jx, dtype)
    t, j = x.log(jacobians=True)
    _close(j, G.right_jacobian_inv(t), dtype)
    e, j = G.exp(tau, jacobians=True)
    _close(j, G.right_jacobian(tau), dtype)
    for J in [ja, jb, jx, jy, jt, j]:
        assert J.dtype == dtype


@pytest.mark.parametrize("shape", [(), (3,), (2, 4)])
@pytest.mark.parametrize("G", GROUPS)
def test_identity_jacobians_are_read_only_views(G, shape):
    """``J_other`` of compose/between and ``J_X`` of the left plus are the
    identity for every element: one shared read-only ``d × d`` identity,
    broadcast with zero strides (no memory per element); writing into it is a
    clear error, ``np.array(J)`` a writeable copy."""
    x, y = G.random(shape, rng=1), G.random(shape, rng=2)
    outs = [
        x.compose(y, jacobians=True)[2],
        x.between(y, jacobians=True)[2],
        x.plus(np.zeros(shape + (G.dof,)), side="left", jacobians=True)[1],
    ]
    for J in outs:
        assert J.shape == shape + (G.dof, G.dof)
        np.testing.assert_array_equal(J, np.broadcast_to(np.eye(G.dof), J.shape))
        assert not J.flags.writeable
        assert all(s == 0 for s in J.strides[: len(shape)])
        with pytest.raises(ValueError, match="read-only"):
            J[...] = 0
        c = np.array(J)
        c *= 2.0
        np.testing.assert_array_equal(c[(0,) * len(shape)], 2 * np.eye(G.dof))
