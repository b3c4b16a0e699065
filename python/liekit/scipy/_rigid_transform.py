"""``liekit.scipy.RigidTransform``: scipy's ``RigidTransform`` over :class:`liekit.SE3`.

A ``RigidTransform`` holds one float64 :class:`liekit.SE3` of any batch shape
(slot ``_g``); every method is one or two of liekit's batch kernels, with NumPy
vectorized code only where no kernel exists (the dual-quaternion algebra and
the SVD fallback of :meth:`RigidTransform.from_matrix` for matrices far from
orthogonal). scipy's exponential coordinates are ``[ω, v]`` (rotation vector
first); liekit's SE3 tangent is ``[ρ, φ]`` (translation part first), with the
same exponential ``exp([ω, v]^)``, so the two differ only by the order of the
halves.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import Any

import numpy as np

from .._base import wrap
from .._common import freeze
from .._se3 import SE3
from .._so3 import SO3
from ._rotation import Rotation, _first_bad, _orthogonalized

__all__ = ["RigidTransform"]

#: ``[ω, v] ↔ [ρ, φ]``: the permutation is its own inverse.
_SWAP = np.array([3, 4, 5, 0, 1, 2])
_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])
_F64 = np.float64


def _float_array(x: Any, name: str) -> np.ndarray:
    """``x`` as a float64 array (scipy promotes every real input to float64);
    complex input raises ``ValueError`` as scipy's does."""
    if type(x) is np.ndarray and x.dtype == _F64:
        return x
    a = np.asarray(x)
    if a.dtype.kind == "c":
        raise ValueError(f"`{name}` must be real, got an array of dtype {a.dtype}")
    if a.dtype.kind not in "fiub":
        try:
            return np.asarray(a, dtype=_F64)
        except (TypeError, ValueError) as e:
            raise ValueError(f"`{name}` must be an array of real numbers: {e}") from None
    return a.astype(_F64, copy=False)


def _se3_from_matrix(m: np.ndarray) -> SE3:
    """An SE3 from float64 matrices ``(..., 4, 4)`` with scipy's rules: the last
    row must be exactly ``[0, 0, 0, 1]``; the rotation block is projected onto
    the nearest rotation (liekit's kernel; for a block far from orthogonal,
    the SVD polar factor, as scipy); ``det <= 0`` raises ``ValueError``."""
    last = m[..., 3, :]
    if not (last == _LAST_ROW).all():
        idx = _first_bad((last != _LAST_ROW).any(axis=-1))
        raise ValueError(
            f"Expected last row of transformation matrix {idx} to be exactly "
            f"[0, 0, 0, 1], got {m[idx + (3,)]}"
        )
    try:
        return SE3.from_matrix(m)
    except ValueError:
        pass
    # liekit refused: name what is wrong as scipy does, or project far blocks
    r = m[..., :3, :3]
    bad = ~np.isfinite(r).all(axis=(-2, -1))
    if bad.any():
        idx = _first_bad(bad)
        raise np.linalg.LinAlgError(
            f"rotation block of transformation matrix {idx} has a NaN or infinite entry"
        )
    t = m[..., :3, 3]
    if not np.isfinite(t).all():
        idx = _first_bad(~np.isfinite(t).all(axis=-1))
        raise ValueError(
            f"translation of transformation matrix {idx} has a NaN or infinite entry "
            "(liekit.scipy refuses non-finite input)"
        )
    p = m.copy()
    p[..., :3, :3] = _orthogonalized(r)
    return SE3.from_matrix(p)


def _scipy_quat(rot: SO3) -> np.ndarray:
    """The quaternions of ``rot`` with the sign scipy's ``from_matrix`` gives
    (the largest of ``|x|, |y|, |z|, |w|`` positive), as scipy reads its
    stored matrices back: ``SO3.from_matrix`` follows the same branch rule."""
    return SO3.from_matrix(rot.as_matrix(), assume_valid=True).params


_SCALAR_FIRST = np.array([3, 0, 1, 2, 7, 4, 5, 6])


def _dual_from(q: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Dual quaternions ``[q, ½ (t, 0) ⊗ q]`` ``(..., 8)`` from unit
    quaternions ``q`` ``(..., 4)`` and translations ``t`` ``(..., 3)``
    (componentwise: plain floats for one element, NumPy for batches)."""
    if q.ndim == 1:
        x, y, z, w = q.tolist()
        a, b, c = t.tolist()
    else:
        x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
        a, b, c = t[..., 0], t[..., 1], t[..., 2]
    # ½ (t, 0) ⊗ q: vector ½ (w t + t × q_v), scalar −½ t · q_v
    dual = (
        0.5 * (w * a + b * z - c * y),
        0.5 * (w * b + c * x - a * z),
        0.5 * (w * c + a * y - b * x),
        -0.5 * (a * x + b * y + c * z),
    )
    if q.ndim == 1:
        return np.array([x, y, z, w, *dual])
    out = np.empty(q.shape[:-1] + (8,))
    out[..., :4] = q
    for k in range(4):
        out[..., 4 + k] = dual[k]
    return out


def _params_from_dual(d: np.ndarray) -> np.ndarray:
    """SE3 parameters ``[q, t]`` of dual quaternions ``(..., 8)`` (scalar last),
    normalized as scipy: a zero real part becomes the identity; both parts are
    divided by ``‖q_r‖``; ``q_d ← q_d − (q_r · q_d) q_r``; ``t = 2 vec(q_d ⊗ q_r*)``."""
    n: Any  # a float for one element, an array for batches
    if d.ndim == 1:
        rx, ry, rz, rw, dx, dy, dz, dw = d.tolist()
        n = float(np.sqrt(rx * rx + ry * ry + rz * rz + rw * rw))
        if n == 0.0:
            rx, ry, rz, rw, n = 0.0, 0.0, 0.0, 1.0, 1.0
    else:
        rx, ry, rz, rw = d[..., 0], d[..., 1], d[..., 2], d[..., 3]
        dx, dy, dz, dw = d[..., 4], d[..., 5], d[..., 6], d[..., 7]
        n = np.sqrt(rx * rx + ry * ry + rz * rz + rw * rw)
        zero = n == 0.0
        if zero.any():
            rw = np.where(zero, 1.0, rw)
            n = np.where(zero, 1.0, n)
    rx, ry, rz, rw = rx / n, ry / n, rz / n, rw / n
    dx, dy, dz, dw = dx / n, dy / n, dz / n, dw / n
    k = rx * dx + ry * dy + rz * dz + rw * dw
    dx, dy, dz, dw = dx - k * rx, dy - k * ry, dz - k * rz, dw - k * rw
    # t = 2 (r_w d_v − d_w r_v + r_v × d_v)
    tx = 2.0 * (rw * dx - dw * rx + ry * dz - rz * dy)
    ty = 2.0 * (rw * dy - dw * ry + rz * dx - rx * dz)
    tz = 2.0 * (rw * dz - dw * rz + rx * dy - ry * dx)
    if d.ndim == 1:
        return np.array([rx, ry, rz, rw, tx, ty, tz])
    return np.stack([rx, ry, rz, rw, tx, ty, tz], axis=-1)


def _rebuild(params: np.ndarray) -> RigidTransform:
    """Unpickles a RigidTransform from its SE3 parameters, bit for bit."""
    return RigidTransform._wrap(wrap(SE3, freeze(np.array(params, dtype=_F64, order="C"))))


class RigidTransform:
    """Rigid transforms in 3 dimensions, with the API of scipy's ``RigidTransform``.

    A drop-in for ``scipy.spatial.transform.RigidTransform`` (scipy 1.17): the
    same constructors, methods, properties and operators, single and stacked
    (N-D) transforms, float64 results. A transform maps points ``p ↦ R p + t``;
    ``a * b`` applies ``b`` first. Internally one float64 :class:`liekit.SE3`
    (unit quaternion and translation) of the same batch shape; every operation
    runs on liekit's kernels. Create instances with the ``from_...`` methods.

    References
    ----------
    .. [1] K. M. Lynch and F. C. Park, "Modern Robotics: Mechanics, Planning,
       and Control", §3.3, Cambridge University Press, 2017.
    .. [2] J. Solà, J. Deray, D. Atchuthan, "A micro Lie theory for state
       estimation in robotics", arXiv:1812.01537, 2018 (App. D, SE(3)).

    Examples
    --------
    >>> import numpy as np
    >>> from liekit.scipy import RigidTransform, Rotation
    >>> tf = RigidTransform.from_translation([1.0, 0.0, 0.0])
    >>> tf.apply([0.0, 1.0, 0.0])
    array([1., 1., 0.])
    """

    __slots__ = ("_g",)
    _g: SE3

    def __init__(self, matrix: Any, normalize: bool = True, copy: bool = True) -> None:
        """Transforms from 4×4 homogeneous matrices ``(..., 4, 4)``.

        Parameters
        ----------
        matrix : array_like, shape (..., 4, 4)
            The matrices; the last row must be exactly ``[0, 0, 0, 1]``.
        normalize : bool, optional
            Accepted for scipy's signature. The rotation block is always
            projected onto the nearest rotation (liekit stores unit
            quaternions; see ``docs/scipy.md`` for ``normalize=False``).
        copy : bool, optional
            Accepted for scipy's signature; the input is never referenced.
        """
        m = _float_array(matrix, "matrix")
        if m.shape[-2:] != (4, 4):
            raise ValueError(f"Expected `matrix` to have shape (..., 4, 4), got {m.shape}.")
        self._g = _se3_from_matrix(m)

    @classmethod
    def _wrap(cls, g: SE3) -> RigidTransform:
        """A RigidTransform around the liekit element ``g`` (float64), no copy."""
        t = object.__new__(cls)
        t._g = g
        return t

    def __repr__(self) -> str:
        lines = repr(self.as_matrix()).splitlines()
        lines[1:] = [" " * 27 + ln for ln in lines[1:]]
        return "RigidTransform.from_matrix(" + "\n".join(lines) + ")"

    def __reduce__(self) -> tuple[Callable[..., RigidTransform], tuple[Any, ...]]:
        return (_rebuild, (np.asarray(self._g.params),))

    # ---------------------------------------------------------------- constructors

    @staticmethod
    def from_matrix(matrix: Any) -> RigidTransform:
        """Transforms from 4×4 homogeneous matrices.

        Parameters
        ----------
        matrix : array_like, shape (..., 4, 4)
            ``[[R, t], [0, 0, 0, 1]]``; any real dtype (converted to float64).
            The last row must be exactly ``[0, 0, 0, 1]``; the rotation block
            ``R`` is projected onto the nearest rotation in the Frobenius norm
            (the polar factor ``U Vᵀ`` of its SVD, :meth:`liekit.SE3.from_matrix`),
            so ``2 I`` becomes ``I``; ``det R <= 0`` raises ``ValueError``.

        Returns
        -------
        RigidTransform
            Single for one ``(4, 4)`` matrix, else of shape ``matrix.shape[:-2]``.
        """
        return RigidTransform(matrix)

    @staticmethod
    def from_rotation(rotation: Rotation) -> RigidTransform:
        """Pure rotations ``p ↦ R p`` (zero translation), of ``rotation``'s shape.

        Parameters
        ----------
        rotation : Rotation
            A ``liekit.scipy.Rotation`` (single or a stack of any shape).

        Returns
        -------
        RigidTransform
        """
        if not isinstance(rotation, Rotation):
            raise TypeError(
                f"Expected `rotation` to be a `Rotation` instance, got {type(rotation)}."
            )
        return RigidTransform._wrap(SE3.from_rotation_translation(rotation._g, np.zeros(3)))

    @staticmethod
    def from_translation(translation: Any) -> RigidTransform:
        """Pure translations ``p ↦ p + t``.

        Parameters
        ----------
        translation : array_like, shape (..., 3)
            Finite translations (converted to float64).

        Returns
        -------
        RigidTransform
            Single for one ``(3,)`` translation.
        """
        t = _float_array(translation, "translation")
        if t.ndim == 0 or t.shape[-1] != 3:
            raise ValueError(f"Expected `translation` to have shape (..., 3), got {t.shape}.")
        return RigidTransform._wrap(SE3.from_translation(t))

    @staticmethod
    def from_components(translation: Any, rotation: Rotation) -> RigidTransform:
        """Transforms ``p ↦ R p + t`` from translations and rotations (first
        rotate, then translate), broadcast together.

        Parameters
        ----------
        translation : array_like, shape (..., 3)
            Translations ``t``.
        rotation : Rotation
            Rotations ``R``, a ``liekit.scipy.Rotation``.

        Returns
        -------
        RigidTransform
            :meth:`liekit.SE3.from_rotation_translation`; single when both are.
        """
        if not isinstance(rotation, Rotation):
            raise TypeError(
                f"Expected `rotation` to be a `Rotation` instance, got {type(rotation)}."
            )
        t = _float_array(translation, "translation")
        if t.ndim == 0 or t.shape[-1] != 3:
            raise ValueError(f"Expected `translation` to have shape (..., 3), got {t.shape}.")
        return RigidTransform._wrap(SE3.from_rotation_translation(rotation._g, t))

    @staticmethod
    def from_exp_coords(exp_coords: Any) -> RigidTransform:
        """Transforms from exponential coordinates ``[ω, v]``: ``exp([ω, v]^)``.

        ``R = Exp(ω)`` and ``t = V(ω) v`` with
        ``V = I + (1 − cos θ)/θ² [ω]× + (θ − sin θ)/θ³ [ω]×²``, ``θ = ‖ω‖``
        (Lynch & Park 2017, eq. 3.88; Solà et al. 2018, eq. 172): liekit's
        :meth:`liekit.SE3.exp` of ``[v, ω]`` (liekit puts the translation part
        first), whose ``(θ − sin θ)/θ³`` is a series up to θ = 2.5, exact to
        rounding for small θ.

        Parameters
        ----------
        exp_coords : array_like, shape (..., 6)
            Rotation vector ``ω`` (radians) first, then ``v``; finite.

        Returns
        -------
        RigidTransform
        """
        e = _float_array(exp_coords, "exp_coords")
        if e.ndim == 0 or e.shape[-1] != 6:
            raise ValueError(f"Expected `exp_coords` to have shape (..., 6), got {e.shape}.")
        return RigidTransform._wrap(SE3.exp(e[..., _SWAP]))

    @staticmethod
    def from_dual_quat(dual_quat: Any, *, scalar_first: bool = False) -> RigidTransform:
        """Transforms from unit dual quaternions ``q_r + ε q_d``.

        A non-unit input is normalized as scipy does: a zero real part becomes
        the identity quaternion; ``q_r`` and ``q_d`` are divided by ``‖q_r‖``;
        then ``q_d ← q_d − (q_r · q_d) q_r`` (the dual part made orthogonal to
        the real part). The rotation is ``q_r`` and the translation
        ``t = 2 vec(q_d ⊗ q_r*)`` (Kenwright 2012, "A beginners guide to
        dual-quaternions", §4). NumPy vectorized (no liekit kernel).

        Parameters
        ----------
        dual_quat : array_like, shape (..., 8)
            Real part then dual part, each ``[x, y, z, w]`` (or ``[w, x, y, z]``
            with ``scalar_first=True``).
        scalar_first : bool, optional
            The order of each quaternion's components.

        Returns
        -------
        RigidTransform
        """
        d = _float_array(dual_quat, "dual_quat")
        if d.ndim == 0 or d.shape[-1] != 8:
            raise ValueError(f"Expected `dual_quat` to have shape (..., 8), got {d.shape}.")
        if scalar_first:
            d = d[..., [1, 2, 3, 0, 5, 6, 7, 4]]
        return RigidTransform._wrap(SE3.from_params(_params_from_dual(d)))

    @staticmethod
    def identity(
        num: int | None = None, *, shape: int | tuple[int, ...] | None = None
    ) -> RigidTransform:
        """The identity transform: single, or ``num`` of them, or of ``shape``.

        Parameters
        ----------
        num : int, optional
            A stack of ``num`` identities (shape ``(num,)``).
        shape : int or tuple of int, optional
            The batch shape (keyword only; not together with ``num``).

        Returns
        -------
        RigidTransform
            :meth:`liekit.SE3.identity`.
        """
        if num is not None and shape is not None:
            raise ValueError("Only one of `num` and `shape` can be specified.")
        if num is None and shape is None:
            shape = ()
        elif num is not None:
            shape = (num,)
        elif isinstance(shape, int):
            shape = (shape,)
        elif not isinstance(shape, tuple):
            raise ValueError("`shape` must be an int or a tuple of ints or None.")
        return RigidTransform._wrap(SE3.identity(shape))

    @staticmethod
    def concatenate(transforms: RigidTransform | Iterable[RigidTransform]) -> RigidTransform:
        """One stack of all transforms, along the first axis (a single
        transform counts as a stack of one); a single ``RigidTransform``
        argument is returned as a copy.

        Parameters
        ----------
        transforms : RigidTransform or iterable of RigidTransform

        Returns
        -------
        RigidTransform
        """
        if isinstance(transforms, RigidTransform):
            return RigidTransform._wrap(transforms._g)
        items = list(transforms)
        if not all(isinstance(x, RigidTransform) for x in items):
            raise TypeError("input must contain RigidTransform objects only")
        if not items:
            raise IndexError("concatenate needs at least one RigidTransform")
        params = [np.atleast_2d(x._g.params) for x in items]
        try:
            p = np.concatenate(params, axis=0)
        except ValueError as e:
            raise ValueError(f"cannot concatenate transforms of these shapes: {e}") from None
        return RigidTransform._wrap(wrap(SE3, freeze(p)))

    # ---------------------------------------------------------------- conversions

    def as_matrix(self) -> np.ndarray:
        """The 4×4 homogeneous matrices ``[[R, t], [0, 0, 0, 1]]``, shape
        ``shape + (4, 4)``, float64 (:meth:`liekit.SE3.as_matrix`)."""
        return self._g.as_matrix()

    def as_components(self) -> tuple[np.ndarray, Rotation]:
        """``(translation, rotation)``: the ``t`` ``(..., 3)`` and the ``R`` of
        ``p ↦ R p + t`` (see :attr:`translation` and :attr:`rotation`)."""
        return self.translation, self.rotation

    def as_exp_coords(self) -> np.ndarray:
        """Exponential coordinates ``[ω, v]`` ``(..., 6)``, the inverse of
        :meth:`from_exp_coords`: ``ω = Log(R)`` (angle in ``[0, π]``) and
        ``v = V(ω)⁻¹ t`` with ``V⁻¹ = I − ½[ω]× + (1 − (θ/2)cot(θ/2))/θ² [ω]×²``
        (Solà et al. 2018, eq. 173): :meth:`liekit.SE3.log`, reordered."""
        return self._g.log()[..., _SWAP]

    def as_dual_quat(self, *, scalar_first: bool = False) -> np.ndarray:
        """Unit dual quaternions ``q_r + ε q_d`` ``(..., 8)``: ``q_r`` the
        rotation's quaternion (with scipy's sign, see :attr:`rotation`),
        ``q_d = ½ (t, 0) ⊗ q_r`` (Kenwright 2012, §4).

        Parameters
        ----------
        scalar_first : bool, optional
            ``[w, x, y, z]`` order for each half instead of ``[x, y, z, w]``.
        """
        d = _dual_from(_scipy_quat(self._g.rotation()), self._g.params[..., 4:])
        return d[..., _SCALAR_FIRST] if scalar_first else d

    # ---------------------------------------------------------------- operations

    def mean(
        self, weights: Any = None, axis: None | int | tuple[int, ...] = None
    ) -> RigidTransform:
        """The weighted chordal mean: the chordal L2 mean of the rotations
        (Markley et al. 2007, eq. 13, as scipy's ``Rotation.mean``) and the
        weighted average ``Σ wᵢ tᵢ / Σ wᵢ`` of the translations
        (:meth:`liekit.SE3.mean`, ``method="chordal"``).

        Parameters
        ----------
        weights : array_like, optional
            Non-negative weights of this transform's shape.
        axis : None, int or tuple of int, optional
            The batch axes to average over (default: all).

        Returns
        -------
        RigidTransform
        """
        g = self._g
        if g.shape and g.shape[0] == 0:
            raise ValueError("Mean of an empty transform set is undefined.")
        if weights is not None:
            w = _float_array(weights, "weights")
            if (w < 0).any():
                raise ValueError("`weights` must be non-negative.")
            if g.ndim == 0 and w.ndim != 1:  # scipy: one transform is a stack of one here
                raise ValueError(f"Expected `weights` to be 1 dimensional, got {w.shape}.")
            if w.shape != (g.shape or (1,)):
                raise ValueError(
                    f"Expected `weights` to match transform shape, got shape {w.shape} "
                    f"for {g.shape} transformations."
                )
            if g.ndim <= 1 and not w.sum() > 0:
                raise ZeroDivisionError("Weights sum to zero, the mean is undefined.")
            weights = w
        if axis is not None and not isinstance(axis, (int, tuple)):
            raise ValueError("`axis` must be None, int, or tuple of ints.")
        if g.ndim == 0:  # one transform: its own mean
            g = g.reshape(1)
            weights = None if weights is None else weights.reshape(1)
            axis = None
        return RigidTransform._wrap(SE3.mean(g, weights=weights, axis=axis))

    def __len__(self) -> int:
        if self._g.ndim == 0:
            raise TypeError("Single transform has no len")
        return self._g.shape[0]

    def __getitem__(self, indexer: Any) -> RigidTransform:
        """A sub-stack (or one transform) by NumPy indexing on the first batch
        axes: an int, a slice, ``...``, ``None``, an int array or a mask."""
        if self._g.ndim == 0:
            raise TypeError("Single transform is not subscriptable.")
        return RigidTransform._wrap(self._g[indexer])

    def __setitem__(self, indexer: Any, value: RigidTransform) -> None:
        """Replaces the indexed transforms by ``value`` (broadcast, as NumPy)."""
        if self._g.ndim == 0:
            raise TypeError("Single transform is not subscriptable.")
        if not isinstance(value, RigidTransform):
            raise TypeError("value must be a RigidTransform object")
        g = wrap(SE3, self._g.params)  # a new object: views of the old one keep their values
        g[indexer] = value._g
        self._g = g

    def __iter__(self) -> Iterator[RigidTransform]:
        if self._g.ndim == 0:
            raise TypeError("Single transform is not iterable.")
        for i in range(self._g.shape[0]):
            yield RigidTransform._wrap(self._g[i])

    def __mul__(self, other: RigidTransform) -> RigidTransform:
        """The composition ``self ∘ other`` (``other`` applied first),
        broadcast: ``(a * b).apply(p) == a.apply(b.apply(p))`` (liekit's ``@``:
        ``R = R_a R_b``, ``t = R_a t_b + t_a``)."""
        if not isinstance(other, RigidTransform):
            return NotImplemented
        try:
            return RigidTransform._wrap(self._g @ other._g)
        except ValueError:
            raise ValueError(
                f"Cannot broadcast {self._g.shape} transforms in first to "
                f"{other._g.shape} transforms in second object."
            ) from None

    def __pow__(self, n: float) -> RigidTransform:
        """``n``-fold composition, for real ``n``: ``exp(n · log(self))``
        (:meth:`liekit.SE3.log` and :meth:`liekit.SE3.exp`); ``n = 0`` the
        identity, ``n = −1`` :meth:`inv`, ``n = 1`` the same transforms."""
        if isinstance(n, (str, bytes)) or (isinstance(n, np.ndarray) and n.ndim != 0):
            raise TypeError(f"the exponent must be a real scalar, got {n!r}")
        n = float(n)
        g = self._g
        if n == 0:
            return RigidTransform._wrap(SE3.identity(g.shape))
        if n == -1:
            return RigidTransform._wrap(g.inverse())
        if n == 1:
            return RigidTransform._wrap(g)
        return RigidTransform._wrap(SE3.exp(g.log() * n))

    def inv(self) -> RigidTransform:
        """The inverse transforms ``p ↦ Rᵀ (p − t)`` (:meth:`liekit.SE3.inverse`)."""
        return RigidTransform._wrap(self._g.inverse())

    def apply(self, vector: Any, inverse: bool = False) -> np.ndarray:
        """Transforms points: ``R p + t`` (or ``Rᵀ (p − t)`` with ``inverse``).

        Parameters
        ----------
        vector : array_like, shape (..., 3)
            Points; the batch shapes of transforms and points broadcast.
        inverse : bool, optional
            Apply the inverse transforms.

        Returns
        -------
        ndarray, shape (..., 3), float64
            :meth:`liekit.SE3.act` (of :meth:`liekit.SE3.inverse`).
        """
        v = _float_array(vector, "vector")
        if v.ndim == 0 or v.shape[-1] != 3:
            raise ValueError(f"Expected vector to have shape (..., 3), got {v.shape}.")
        g = self._g.inverse() if inverse else self._g
        try:
            return g.act(v)
        except ValueError:
            raise ValueError(
                f"operands could not be broadcast together: {g.shape} transforms and "
                f"{v.shape[:-1]} vectors"
            ) from None

    # ---------------------------------------------------------------- properties

    @property
    def rotation(self) -> Rotation:
        """The rotation parts, a ``Rotation`` of the same shape, with the
        quaternion sign scipy gives (scipy reads its stored matrices with
        ``Rotation.from_matrix``: the largest component positive)."""
        return Rotation._wrap(wrap(SO3, _scipy_quat(self._g.rotation())))

    @property
    def translation(self) -> np.ndarray:
        """The translation parts ``(..., 3)``, a float64 copy."""
        return self._g.translation()

    @property
    def single(self) -> bool:
        """Whether this is one transform (shape ``()``) rather than a stack."""
        return self._g.ndim == 0

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape (``()`` for a single transform)."""
        return self._g.shape
