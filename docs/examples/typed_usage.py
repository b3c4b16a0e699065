"""Typical, correct liekit code with type annotations: a check of the typed surface.

tests/test_typing.py type-checks this file with ``mypy --strict`` (zero errors
expected) and tests/test_examples.py runs it. Every annotation below is what
the operation returns: ``SE3.from_matrix(M)`` is an ``SE3``, ``a @ b`` of two
``SO3`` is an ``SO3``, ``x.inverse()`` has ``x``'s class, arrays are float
arrays, and ``jacobians=True`` gives the documented tuples.

Run: python3 docs/examples/typed_usage.py
"""

from typing import Any

import numpy as np
from numpy.typing import NDArray

from liekit import SE2, SE3, SO2, SO3, LieGroup

Array = NDArray[np.floating[Any]]


def rotations() -> SO3:
    """Constructors, composition, exp/log, inverse, act, conversions."""
    a: SO3 = SO3.from_euler("xyz", [10.0, 20.0, 30.0], degrees=True)
    b: SO3 = SO3.exp(np.array([0.1, -0.2, 0.3]))
    c: SO3 = a @ b
    d: SO3 = SO3.from_matrix(c.as_matrix())
    e: SO3 = SO3.from_quat([0.0, 0.0, 0.0, 1.0]) @ SO3.rz(0.5) @ SO3(d.as_quat())
    f: SO3 = SO3.from_rotvec([0.0, 0.0, 90.0], degrees=True).compose(e.inverse())
    g: SO3 = SO3.from_axis_angle([0.0, 0.0, 1.0], 0.25).inv()
    v: Array = c.log()
    p: Array = (f @ g).act([1.0, 2.0, 3.0])
    q: Array = d.as_quat(canonical=True, scalar_first=True)
    angles: Array = c.as_euler("ZYX")
    axes, angle = c.as_axis_angle()
    m: Array = c.as_matrix()
    ad: Array = c.adjoint()
    print("rotation vector", v, "point", p, "quat", q, "euler", angles, axes, angle)
    assert bool(d.isclose(c)) and m.shape == (3, 3) and ad.shape == (3, 3)
    assert float(SO3.identity().magnitude()) == 0.0
    return c


def jacobians(x: SO3, y: SO3) -> Array:
    """Every operation with ``jacobians=True`` returns the value and its Jacobians."""
    z, j_x, j_y = x.compose(y, jacobians=True)
    w, k_x, k_y = x.between(y, jacobians=True)
    t, m_x, m_y = x.minus(y, jacobians=True)
    s, n_x, n_v = x.plus(t, side="left", jacobians=True)
    i, j_inv = x.inverse(jacobians=True)
    v, j_log = z.log(jacobians=True)
    e, j_exp = SO3.exp(v, jacobians=True)
    p, a_x, a_p = e.act(np.ones((5, 3)), jacobians=True)
    both: list[SO3] = [z, w, s, i, e]
    mats: list[Array] = [j_x, j_y, k_x, k_y, m_x, m_y, n_x, n_v, j_inv, j_log, j_exp, a_x, a_p]
    assert all(isinstance(r, SO3) for r in both) and p.shape == (5, 3)
    assert all(j.shape[-2:] in ((3, 3),) for j in mats)
    return t


def motions() -> SE3:
    """SE3 from parts and matrices, batches, indexing, the SE(2)/SO(2) groups."""
    rot: SO3 = SO3.random(4, rng=0)
    x: SE3 = SE3.from_rotation_translation(rot, np.zeros((4, 3)))
    y: SE3 = SE3.from_matrix(np.eye(4))
    z: SE3 = x @ y
    first: SE3 = z[0]
    tail: SE3 = z[1:]
    picked: SE3 = z[[0, 2]]
    masked: SE3 = z[np.array([True, False, True, True])]
    assert picked.shape == (2,) and masked.shape == (3,)
    flat: SE3 = z.reshape(2, 2).reshape(-1)
    joined: SE3 = SE3.concatenate([first.reshape(1), tail, flat])
    r: SO3 = z.rotation()
    t: Array = z.translation()
    tau: Array = x.minus(y)
    moved: SE3 = y.plus(tau)
    back: SE3 = SE3.exp(np.zeros(6)).between(moved)
    pts: Array = joined.act(np.zeros((8, 3)))
    m: Array = z.as_matrix()
    shape: tuple[int, ...] = joined.shape
    assert shape == (8,) and len(joined) == 8 and r.shape == (4,) and t.shape == (4, 3)
    assert pts.shape == (8, 3) and m.shape == (4, 4, 4) and back.shape == (4,)
    for element in tail:
        one: SE3 = element
        assert one.shape == ()
    planar: SE2 = SE2.from_xy_theta(1.0, 2.0, 0.5) @ SE2.from_translation([1.0, 0.0])
    turn: SO2 = SO2.from_angle(0.5).inverse()
    xyt: Array = planar.as_xy_theta()
    print("planar", xyt, "angle", turn.as_angle(), "SE2 rotation", planar.rotation())
    return first


def generic(x: LieGroup) -> Array:
    """Code written against the base class works for every group."""
    return x.compose(x.inverse()).log()


def batched() -> None:
    """Batches of any shape, float32 kept, broadcasting."""
    r: SO3 = SO3.random((10, 3), rng=np.random.default_rng(1), dtype=np.float32)
    v: Array = r.log()
    back: SO3 = SO3.exp(v)
    diff: Array = back.minus(r)
    one: SO3 = SO3.rx(np.linspace(0.0, 1.0, 3))
    broadcast: SO3 = r @ one
    assert r.dtype == np.float32 and diff.shape == (10, 3, 3) and broadcast.shape == (10, 3)
    assert bool(np.all(back.isclose(r)))


def main() -> None:
    c = rotations()
    jacobians(c, SO3.ry(0.1))
    motions()
    print(generic(SE2.identity()), generic(c))
    batched()


if __name__ == "__main__":
    main()
