"""Inferred types of the public API, checked statically by tests/test_typing.py.

Never imported or run (pytest collects only ``test_*.py``): ``mypy --strict``
checks every ``assert_type`` below, and every ``# type: ignore[code]`` marks a
misuse that must stay a type error (``--strict`` includes
``--warn-unused-ignores``, so an ignore that is no longer needed fails).
"""

from typing import Any

import numpy as np
from numpy.typing import NDArray
from typing_extensions import assert_type

from liekit import SE2, SE3, SO2, SO3, LieGroup

F = NDArray[np.floating[Any]]
B = np.bool_ | NDArray[np.bool_]

r = SO3.random(3)
s = SO3.identity()
T = SE3.from_matrix(np.eye(4))
x = SE2.identity()
z = SO2.from_angle(0.3)

# constructors and operators return the calling class
assert_type(SO3.exp([0.1, 0.2, 0.3]), SO3)
assert_type(SO3([0.0, 0.0, 0.0, 1.0]), SO3)
assert_type(SO3.from_matrix(np.eye(3)), SO3)
assert_type(SO3.from_quat([0, 0, 0, 1], scalar_first=True), SO3)
assert_type(SO3.from_euler("xyz", [1, 2, 3]), SO3)
assert_type(SO3.rx(0.1), SO3)
assert_type(SE3.from_matrix(np.eye(4)), SE3)
assert_type(SE3.exp(np.zeros(6)), SE3)
assert_type(SE3.identity((2, 3)), SE3)
assert_type(SE3.random(4, rng=0), SE3)
assert_type(SE3.from_translation([1.0, 2.0, 3.0]), SE3)
assert_type(SE3.from_rotation_translation(r, np.zeros(3)), SE3)
assert_type(SE2.from_rotation_translation(z, [1.0, 0.0]), SE2)
assert_type(SE2.from_xy_theta(1.0, 2.0, 0.5), SE2)
assert_type(r @ s, SO3)
assert_type(T @ T, SE3)
assert_type(r.inverse(), SO3)
assert_type(T.inv(), SE3)
assert_type(x.compose(x), SE2)
assert_type(x.between(x), SE2)
assert_type(z.plus([0.1]), SO2)
assert_type(r[0], SO3)
assert_type(T[1:], SE3)
assert_type(r[[0, 2]], SO3)
assert_type(r[np.array([True, False, True])], SO3)
assert_type(r[..., 0], SO3)
r[0] = s
r[1:] = s
r[0] = T  # type: ignore[assignment]
assert_type(r.reshape(3, 1), SO3)
assert_type(r.astype(np.float32), SO3)
assert_type(SO3.concatenate([r, r]), SO3)
assert_type(list(r), list[SO3])
assert_type(T.rotation(), SO3)
assert_type(x.rotation(), SO2)

# arrays
assert_type(r.log(), F)
assert_type(r.act([1.0, 2.0, 3.0]), F)
assert_type(T.apply(np.zeros((5, 3))), F)
assert_type(r.as_matrix(), F)
assert_type(r.adjoint(), F)
assert_type(r.minus(s), F)
assert_type(r.as_quat(), F)
assert_type(r.as_rotvec(), F)
assert_type(r.as_euler("xyz"), F)
assert_type(r.as_euler("xyz", return_gimbal_lock=True), tuple[F, B])
assert_type(T.translation(), F)
assert_type(T.params, F)
assert_type(SO3.hat([1.0, 2.0, 3.0]), F)
assert_type(SE3.right_jacobian(np.zeros(6)), F)
assert_type(r.isclose(s), B)
assert_type(r.shape, tuple[int, ...])

# jacobians=True: the documented tuples
assert_type(SO3.exp([0.1, 0.2, 0.3], jacobians=True), tuple[SO3, F])
assert_type(r.log(jacobians=True), tuple[F, F])
assert_type(r.inverse(jacobians=True), tuple[SO3, F])
assert_type(T.compose(T, jacobians=True), tuple[SE3, F, F])
assert_type(T.between(T, jacobians=True), tuple[SE3, F, F])
assert_type(r.minus(s, jacobians=True), tuple[F, F, F])
assert_type(r.minus(s, "left", True), tuple[F, F, F])
assert_type(r.plus([0.1, 0.0, 0.0], side="left", jacobians=True), tuple[SO3, F, F])
assert_type(r.act([1.0, 0.0, 0.0], jacobians=True), tuple[F, F, F])
flag: bool = bool(np.random.default_rng().integers(2))
assert_type(r.inverse(jacobians=flag), SO3 | tuple[SO3, F])


# code against the base class keeps the caller's type
def roundtrip(g: LieGroup) -> LieGroup:
    return type(g).exp(g.log()) @ g.inverse()


assert_type(roundtrip(T), LieGroup)

# misuse stays a type error
r @ T  # type: ignore[operator]
r * s  # type: ignore[operator]
np.eye(3) @ r  # type: ignore[operator]
r.compose(T)  # type: ignore[call-overload]
SE3.from_rotation_translation(z, [0.0, 0.0, 0.0])  # type: ignore[arg-type]
r.minus(s, side="up")  # type: ignore[call-overload]
