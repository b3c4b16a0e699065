"""The batch-of-group-elements machinery every group class shares.

A group class (``SO2``, ``SE2``, ``SO3``, ``SE3``) is a thin subclass of
:class:`LieGroup` that names its compiled kernels and its parameter layout;
everything else — batch shape, indexing, broadcasting, dtype rules, exp/log,
composition, action, matrices, hat/vee, ``repr`` — is written once here.

Data path of one call: the class passes its stored parameter array (always
C-contiguous, float32/float64, read-only) straight to a compiled kernel, which
checks shapes, releases the GIL for large batches, runs one fused loop and
returns a fresh array. Only if the kernel refuses an input (a list, an integer
or non-contiguous array, mixed dtypes) is it converted and the call retried.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._common import (
    as_float_array,
    check_dtype,
    check_finite,
    freeze,
    index_with_tail,
    make_rng,
    normalize_shape,
    result_dtype,
)


def call(fn, name: str, *arrays):
    """Calls a core kernel, coercing the inputs only if the core refuses them.

    The core raises ``TypeError`` for anything but C-contiguous float32/float64
    arrays of one dtype; then the inputs are converted (integers to float64,
    mixed float types promoted as NumPy does) and the call is repeated.
    """
    try:
        return fn(*arrays)
    except TypeError:
        arrs = [as_float_array(a, name) for a in arrays]
        dt = result_dtype(*[a.dtype for a in arrs])
        return fn(*[a.astype(dt, copy=False) for a in arrs])


#: ``wrap(cls, params)``: a ``cls`` holding the frozen ``params`` (which must
#: satisfy the class invariant).
wrap = _core.wrap


def _check_side(side: str) -> str:
    if side not in ("right", "left"):
        raise ValueError(f"side must be 'right' or 'left', got {side!r}")
    return side


def _rebuild(cls, params):
    return wrap(cls, freeze(np.array(params, order="C")))


class LieGroup(_core.Element):
    """Base class of the group classes: a batch of elements of any shape.

    Subclasses set the class attributes below; see :class:`liekit.SO3` for the
    user-facing documentation of each method.

    The compiled base ``_core.Element`` holds the parameters (``_q``) and runs
    ``a @ b``, ``inverse``, ``log``, ``as_matrix``, ``act`` and ``exp`` itself
    for one float64 element; every other case comes back to the ``_*_py``
    methods below.
    """

    __slots__ = ()
    #: Group id the compiled base dispatches on (0 SO2, 1 SE2, 2 SO3, 3 SE3).
    _gid: int
    # NumPy defers binary operators to us (so `G @ ndarray` is a TypeError).
    __array_ufunc__ = None

    #: Degrees of freedom (tangent dimension).
    dof: int
    #: Size of the matrix representation.
    matrix_dim: int
    #: Dimension of the points the group acts on.
    point_dim: int
    #: Number of stored parameters per element.
    param_dim: int
    _identity_params: tuple
    _param_name = "parameters"
    _tangent_name = "tangent vectors"
    # compiled kernels (builtins do not bind, so class attributes work as is)
    _k_exp = _k_log = _k_compose = _k_inverse = _k_act = None
    _k_as_matrix = _k_from_matrix = _k_from_params = _k_hat = _k_vee = None
    _k_adjoint = _k_ad = _k_rjac = _k_rjac_inv = _k_ljac = _k_ljac_inv = _k_act_jac = None
    _k_between = _k_minus = None

    @classmethod
    def _bind(cls, prefix: str, from_params: str = "from_params") -> None:
        """Sets the compiled kernels ``_core.{prefix}_*`` on the class."""
        k = {
            "_k_exp": "exp",
            "_k_log": "log",
            "_k_compose": "compose",
            "_k_inverse": "inverse",
            "_k_act": "act",
            "_k_as_matrix": "as_matrix",
            "_k_from_matrix": "from_matrix",
            "_k_from_params": from_params,
            "_k_hat": "hat",
            "_k_vee": "vee",
            "_k_adjoint": "adjoint",
            "_k_ad": "ad",
            "_k_rjac": "right_jacobian",
            "_k_rjac_inv": "right_jacobian_inv",
            "_k_ljac": "left_jacobian",
            "_k_ljac_inv": "left_jacobian_inv",
            "_k_act_jac": "act_jacobians",
            "_k_between": "between",
            "_k_minus": "minus",
        }
        for attr, name in k.items():
            setattr(cls, attr, getattr(_core, f"{prefix}_{name}"))

    def __reduce__(self):
        return (_rebuild, (type(self), np.asarray(self._q)))

    # ------------------------------------------------------------ constructors

    @classmethod
    def identity(cls, shape=(), dtype=np.float64):
        """The identity element, repeated over ``shape`` (int or tuple)."""
        shape = normalize_shape(shape)
        p = np.empty(shape + (cls.param_dim,), dtype=check_dtype(dtype))
        p[...] = cls._identity_params
        return wrap(cls, freeze(p))

    @classmethod
    def from_params(cls, params):
        """Elements from stored parameters ``(..., param_dim)``; the rotation part
        is normalized (any finite non-zero scale); NaN/inf or zero-norm raise."""
        r = _core.from_params_one(cls, params)
        if r is not None:
            return r
        return wrap(cls, call(cls._k_from_params, cls._param_name, params))

    @classmethod
    def _exp_py(cls, tangent, jacobians: bool = False):
        """:meth:`exp` (the compiled base's) for all but one float64 element."""
        try:
            p = cls._k_exp(tangent)
        except TypeError:
            p = call(cls._k_exp, cls._tangent_name, tangent)
        x = wrap(cls, p)
        if not jacobians:
            return x
        return x, cls.right_jacobian(tangent)

    @classmethod
    def from_matrix(cls, matrix, assume_valid: bool = False):
        """Elements from ``(..., n, n)`` matrices, validated and projected.

        The rotation block must be finite, have ``det > 0`` and
        ``max |RᵀR − I| ≤ 0.1``; it is projected onto the nearest rotation
        (Frobenius norm). For homogeneous matrices the last row must be
        ``[0, …, 0, 1]`` (to 16 eps). ``assume_valid=True`` skips the checks.
        Errors name the index of the first bad matrix.
        """
        kernel = cls._k_from_matrix
        return wrap(cls, call(lambda m: kernel(m, assume_valid), "matrices", matrix))

    @classmethod
    def concatenate(cls, elements, axis: int = 0):
        """Joins batches along an existing batch axis (as ``np.concatenate``)."""
        elements = list(elements)
        if not elements:
            raise ValueError("concatenate needs at least one batch")
        for i, r in enumerate(elements):
            if not isinstance(r, cls):
                raise TypeError(f"concatenate: item {i} is {type(r).__name__}, not {cls.__name__}")
        nd = elements[0]._q.ndim - 1
        if nd == 0 or any(r._q.ndim - 1 != nd for r in elements):
            raise ValueError("concatenate: all batches need the same number (≥ 1) of batch axes")
        if not -nd <= axis < nd:
            raise ValueError(f"concatenate: axis {axis} is out of range for {nd} batch axes")
        dt = result_dtype(*[r._q.dtype for r in elements])
        p = np.concatenate([r._q.astype(dt, copy=False) for r in elements], axis=axis % nd)
        return wrap(cls, freeze(p))

    # ---------------------------------------------------------------- outputs

    @property
    def params(self) -> np.ndarray:
        """The stored parameters, shape ``shape + (param_dim,)``, read-only."""
        return self._q

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape (``()`` for a single element)."""
        return self._q.shape[:-1]

    @property
    def ndim(self) -> int:
        """Number of batch axes."""
        return self._q.ndim - 1

    @property
    def size(self) -> int:
        """Number of elements in the batch."""
        return self._q.size // self.param_dim

    @property
    def dtype(self) -> np.dtype:
        """float64 or float32."""
        return self._q.dtype

    def _log_py(self, jacobians: bool = False, out=None):
        """:meth:`log` (the compiled base's) for all but one float64 element."""
        tau = self._k_log(self._q) if out is None else self._k_log(self._q, out)
        if not jacobians:
            return tau
        return tau, self._k_rjac_inv(tau)

    def _as_matrix_py(self, out=None) -> np.ndarray:
        """:meth:`as_matrix` (the compiled base's) for all but one float64 element."""
        return self._k_as_matrix(self._q) if out is None else self._k_as_matrix(self._q, out)

    # ------------------------------------------------------------- operations

    def _check_same_group(self, other, what: str):
        if not isinstance(other, LieGroup) or other._k_compose is not self._k_compose:
            raise TypeError(f"{what} expects a {type(self).__name__}, got {type(other).__name__}")

    def compose(self, other, jacobians: bool = False):
        """Group product ``self ∘ other`` (``other`` applied first); ``self @ other``.
        Batch shapes broadcast; mixed float32/float64 gives float64.

        With ``jacobians=True`` returns ``(Z, J_self, J_other)``:
        ``J_self = Ad(other⁻¹)``, ``J_other = I`` (right perturbations; Solà et
        al. 2018, Sec. IV-B), each ``(..., dof, dof)`` of the broadcast shape.
        """
        self._check_same_group(other, "compose")
        z = wrap(type(self), call(self._k_compose, self._param_name, self._q, other._q))
        if not jacobians:
            return z
        return z, self._bcast(other.inverse().adjoint(), z.shape), self._eye(z)

    def _matmul_py(self, other):
        """``self @ other`` (the compiled base's) for all but one float64 element."""
        if not isinstance(other, LieGroup) or other._k_compose is not self._k_compose:
            return NotImplemented
        try:
            p = self._k_compose(self._q, other._q)
        except TypeError:
            p = call(self._k_compose, self._param_name, self._q, other._q)
        return wrap(type(self), p)

    def _inverse_py(self, jacobians: bool = False):
        """:meth:`inverse` (the compiled base's) for all but one float64 element."""
        r = wrap(type(self), self._k_inverse(self._q))
        if not jacobians:
            return r
        return r, -self.adjoint()

    def inv(self, jacobians: bool = False):
        """Alias of :meth:`inverse`."""
        return self.inverse(jacobians=jacobians)

    def _act_py(self, points, jacobians: bool = False, out=None):
        """:meth:`act` (the compiled base's) for all but one float64 element."""
        if jacobians:
            return self._act_jacobians(points)
        if out is not None:
            k = self._k_act
            return call(lambda q, p: k(q, p, out), "points", self._q, points)
        try:
            return self._k_act(self._q, points)
        except TypeError:
            return call(self._k_act, "points", self._q, points)

    def apply(self, points, jacobians: bool = False, out=None):
        """Alias of :meth:`act`."""
        return self.act(points, jacobians=jacobians, out=out)

    def _act_jacobians(self, points):
        out = call(self._k_act_jac, "points", self._q, points)
        n, d = self.point_dim, self.dof
        shape = out.shape[:-1]
        y = out[..., :n]
        jg = out[..., n : n + n * d].reshape(shape + (n, d))
        jp = out[..., n + n * d :].reshape(shape + (n, n))
        return y, jg, jp

    def between(self, other, jacobians: bool = False):
        """``self⁻¹ ∘ other``: the motion from ``self`` to ``other``.

        With ``jacobians=True`` returns ``(Z, J_self, J_other)`` with
        ``J_self = −Ad(Z⁻¹)`` and ``J_other = I``.
        """
        self._check_same_group(other, "between")
        z = wrap(type(self), call(self._k_between, self._param_name, self._q, other._q))
        if not jacobians:
            return z
        return z, -z.inverse().adjoint(), self._eye(z)

    def plus(self, tangent, side: str = "right", jacobians: bool = False):
        """``X ⊕ τ``: ``X ∘ Exp(τ)`` (``side="right"``) or ``Exp(τ) ∘ X`` (``"left"``).

        With ``jacobians=True`` returns ``(Y, J_X, J_τ)``: right plus
        ``J_X = Ad(Exp(τ))⁻¹``, ``J_τ = J_r(τ)``; left plus ``J_X = I``,
        ``J_τ = Ad(Y⁻¹) J_l(τ)`` (right perturbations of ``X`` and ``Y``).
        """
        side = _check_side(side)
        e = type(self).exp(tangent)
        y = self @ e if side == "right" else e @ self
        if not jacobians:
            return y
        if side == "right":
            jx = self._bcast(e.inverse().adjoint(), y.shape)
            jt = self._bcast(type(self).right_jacobian(tangent), y.shape)
        else:
            jx = self._eye(y)
            jt = np.matmul(y.inverse().adjoint(), type(self).left_jacobian(tangent))
        return y, jx, jt

    def minus(self, other, side: str = "right", jacobians: bool = False):
        """``X ⊖ Y``: ``Log(Y⁻¹ ∘ X)`` (``side="right"``) or ``Log(X ∘ Y⁻¹)``
        (``"left"``), so that ``other.plus(self.minus(other, side), side)``
        equals ``self``.

        With ``jacobians=True`` returns ``(τ, J_X, J_Y)``: right minus
        ``J_X = J_r⁻¹(τ)``, ``J_Y = −J_l⁻¹(τ)``; left minus
        ``J_X = J_r⁻¹(τ) Ad(Y)``, ``J_Y = −J_r⁻¹(τ) Ad(Y)``.
        """
        side = _check_side(side)
        self._check_same_group(other, "minus")
        k, left = self._k_minus, side == "left"
        tau = call(lambda a, b: k(a, b, left), self._param_name, self._q, other._q)
        if not jacobians:
            return tau
        if side == "right":
            jx = self._k_rjac_inv(tau)
            jy = -self._k_ljac_inv(tau)
        else:
            jx = np.matmul(self._k_rjac_inv(tau), other.adjoint())
            jy = -jx
        return tau, jx, jy

    def adjoint(self) -> np.ndarray:
        """The adjoint matrices ``Ad(X)`` ``(..., dof, dof)``:
        ``X ∘ Exp(τ) = Exp(Ad(X) τ) ∘ X``. SO3: ``R``; SE3: ``[[R, [t]×R], [0, R]]``;
        SO2: ``1``; SE2: ``[[R, −[1]×t], [0, 1]]``."""
        return self._k_adjoint(self._q)

    @classmethod
    def ad(cls, tangent) -> np.ndarray:
        """The small adjoint ``ad(τ)`` ``(..., dof, dof)``: ``ad(a) @ b`` is the Lie
        bracket ``[a, b]``. SO3: ``[ω]×``; SE3: ``[[[φ]×, [ρ]×], [0, [φ]×]]``."""
        return call(cls._k_ad, "tangent vectors", tangent)

    @classmethod
    def right_jacobian(cls, tangent) -> np.ndarray:
        """The right Jacobian ``J_r(τ)`` ``(..., dof, dof)``:
        ``Exp(τ + δ) ≈ Exp(τ) ∘ Exp(J_r(τ) δ)``. SO3 (Solà et al. eq. 143):
        ``I − (1 − cos θ)/θ² [τ]× + (θ − sin θ)/θ³ [τ]×²``, coefficients exact to
        rounding at every θ (series where the closed forms cancel)."""
        return call(cls._k_rjac, "tangent vectors", tangent)

    @classmethod
    def left_jacobian(cls, tangent) -> np.ndarray:
        """The left Jacobian ``J_l(τ) = J_r(−τ)``:
        ``Exp(τ + δ) ≈ Exp(J_l(τ) δ) ∘ Exp(τ)`` (SE3's ``V`` for SO3)."""
        return call(cls._k_ljac, "tangent vectors", tangent)

    @classmethod
    def right_jacobian_inv(cls, tangent) -> np.ndarray:
        """The inverse right Jacobian ``J_r⁻¹(τ)``: ``Log(Exp(τ) Exp(δ)) ≈ τ + J_r⁻¹ δ``.
        SO3 (eq. 144): ``I + ½[τ]× + (1 − (θ/2)cot(θ/2))/θ² [τ]×²``. Finite for every
        rotation angle θ < 2π (so for every principal log); at θ = 2π, where
        ``J_r`` is singular, the entries are huge or infinite, never NaN."""
        return call(cls._k_rjac_inv, "tangent vectors", tangent)

    @classmethod
    def left_jacobian_inv(cls, tangent) -> np.ndarray:
        """The inverse left Jacobian ``J_l⁻¹(τ) = J_r⁻¹(−τ)``."""
        return call(cls._k_ljac_inv, "tangent vectors", tangent)

    def _eye(self, z) -> np.ndarray:
        e = np.zeros(z.shape + (self.dof, self.dof), dtype=z.dtype)
        e[..., np.arange(self.dof), np.arange(self.dof)] = 1
        return e

    @staticmethod
    def _bcast(j: np.ndarray, shape) -> np.ndarray:
        return np.array(np.broadcast_to(j, tuple(shape) + j.shape[-2:]))

    def isclose(self, other, atol: float | None = None):
        """Whether ``‖Log(self⁻¹ ∘ other)‖ ≤ atol`` for each element.

        Default ``atol``: 1e-9 for float64, 1e-4 for float32. For SE(n) the
        tangent mixes translation (in the input's units) and rotation (radians).
        Returns a bool array of the broadcast shape (a NumPy bool for one element).
        """
        self._check_same_group(other, "isclose")
        if atol is None:
            both32 = self.dtype == np.float32 and other.dtype == np.float32
            atol = 1e-4 if both32 else 1e-9
        d = np.linalg.norm(self.between(other).log(), axis=-1)
        return d <= atol

    @classmethod
    def hat(cls, tangent) -> np.ndarray:
        """Lie algebra matrices ``(..., n, n)`` of tangent vectors ``(..., dof)``."""
        return call(cls._k_hat, "vectors", tangent)

    @classmethod
    def vee(cls, matrix) -> np.ndarray:
        """Tangent vectors ``(..., dof)`` of ``(..., n, n)`` Lie algebra matrices,
        the inverse of :meth:`hat` (for non-algebra input, of its algebra part)."""
        return call(cls._k_vee, "matrices", matrix)

    # --------------------------------------------------------- batch handling

    def __len__(self) -> int:
        if self._q.ndim == 1:
            raise TypeError(f"len() of a single {type(self).__name__} (shape ()) is undefined")
        return self._q.shape[0]

    def __bool__(self) -> bool:
        return True

    def __iter__(self):
        if self._q.ndim == 1:
            raise TypeError(f"iteration over a single {type(self).__name__} (shape ())")
        for i in range(self._q.shape[0]):
            yield self[i]

    def __getitem__(self, idx):
        if self._q.ndim == 1:
            raise TypeError(f"a single {type(self).__name__} (shape ()) cannot be indexed")
        p = np.ascontiguousarray(self._q[index_with_tail(idx, 1)])
        if p.flags.writeable:
            freeze(p)
        return wrap(type(self), p)

    def __setitem__(self, idx, value) -> None:
        if not isinstance(value, type(self)):
            raise TypeError(
                f"can only assign {type(self).__name__} values, got {type(value).__name__}"
            )
        if self._q.ndim == 1:
            raise TypeError(f"a single {type(self).__name__} (shape ()) cannot be indexed")
        p = self._q.copy()
        p[index_with_tail(idx, 1)] = value._q
        self._q = freeze(p)

    def reshape(self, *shape):
        """The same elements with a new batch shape (``-1`` allowed)."""
        if len(shape) == 1 and not isinstance(shape[0], (int, np.integer)):
            shape = tuple(shape[0])
        return wrap(type(self), self._q.reshape(tuple(shape) + (self.param_dim,)))

    def astype(self, dtype):
        """A copy in ``dtype`` (float32 or float64), renormalized after rounding."""
        dt = check_dtype(dtype)
        if dt == self._q.dtype:
            return self
        return wrap(type(self), self._k_from_params(self._q.astype(dt)))

    _repr_field = "params"

    def __repr__(self) -> str:
        field = self._repr_field
        p = np.array2string(self._q, separator=", ", precision=8, prefix=f"    {field}=")
        name = type(self).__name__
        dt = "" if self._q.dtype == np.float64 else ", dtype=float32"
        if self._q.ndim == 1:
            return f"{name}({field}={p}{dt})"
        return f"{name}(shape={self.shape}{dt},\n    {field}={p})"


class SEBase(LieGroup):
    """Base of the rigid-motion groups SE(n): a rotation of ``_rotation``'s
    group followed by a translation in ℝⁿ. The parameters are the rotation's
    parameters, then the translation; everything about the rotation part is
    delegated to the SO(n) class (SE built on SO)."""

    __slots__ = ()
    #: The rotation group (SO2 or SO3), set by the subclass.
    _rotation: type

    @classmethod
    def _from_parts(cls, rot_params: np.ndarray, translation):
        """Elements from unit rotation parameters and translations ``(..., n)``,
        broadcast together; non-finite translations raise (naming the index)."""
        n = cls.point_dim
        t = as_float_array(translation, "translations")
        if t.ndim == 0 or t.shape[-1] != n:
            raise ValueError(f"translations must have shape (..., {n}), got {t.shape}")
        check_finite(t, "translation", 1)
        dt = result_dtype(rot_params.dtype, t.dtype)
        try:
            shape = np.broadcast_shapes(rot_params.shape[:-1], t.shape[:-1])
        except ValueError:
            raise ValueError(
                f"batch shapes {rot_params.shape[:-1]} and {t.shape[:-1]} do not broadcast together"
            ) from None
        k = rot_params.shape[-1]
        p = np.empty(shape + (k + n,), dtype=dt)
        p[..., :k] = rot_params
        p[..., k:] = t
        return wrap(cls, freeze(p))

    @classmethod
    def from_rotation_translation(cls, rotation, translation):
        """Motions from a rotation batch (of the matching SO(n) class) and
        translations ``(..., n)``, broadcast together: ``p ↦ R p + t``."""
        if not isinstance(rotation, cls._rotation):
            raise TypeError(
                f"rotation must be an {cls._rotation.__name__}, got {type(rotation).__name__}"
            )
        return cls._from_parts(rotation.params, translation)

    @classmethod
    def from_translation(cls, translation):
        """Pure translations ``(..., n)``."""
        return cls._from_parts(np.asarray(cls._rotation._identity_params), translation)

    def rotation(self):
        """The rotation part, of the matching SO(n) class and the same shape."""
        k = self._rotation.param_dim
        return wrap(self._rotation, freeze(np.ascontiguousarray(self._q[..., :k])))

    def translation(self) -> np.ndarray:
        """The translation part, shape ``(..., n)``."""
        return self._q[..., self._rotation.param_dim :].copy()

    @classmethod
    def random(cls, shape=(), rng=None, dtype=np.float64, scale: float = 1.0):
        """Uniform (Haar) rotations with translations drawn ``N(0, scale²)`` per axis."""
        shape = normalize_shape(shape)
        dt = check_dtype(dtype)
        g = make_rng(rng)
        r = cls._rotation.random(shape, rng=g, dtype=dt)
        return cls._from_parts(r.params, scale * g.standard_normal(shape + (cls.point_dim,)))
