"""``liekit.scipy.Rotation``: scipy 1.17's ``Rotation`` over :class:`liekit.SO3`.

Every method maps onto one or a few batch kernels of :class:`liekit.SO3`
(``from_quat``, ``exp``/``log``, ``@``, ``act``, ``inverse``, ``as_euler``,
``mean``, ``align_vectors``, ``from_mrp``/``as_mrp``, ...). Davenport angles
have no kernel of their own: they are vectorized NumPy around the Euler
kernel.
Results are float64 always (as scipy's). See ``docs/scipy.md``.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np

from .. import _core
from .._base import wrap
from .._common import freeze
from .._so3 import SO3, GimbalLockWarning

__all__ = ["Rotation"]

_F64 = np.float64
_LOCK_MSG = (
    "Gimbal lock detected. Setting third angle to zero where that is exact; within "
    "1e-7 rad of lock the first and third angles are ill-determined."
)


def _f64(x: Any) -> np.ndarray:
    """``x`` as a float64 array (scipy's promotion: integers, bools and float32
    become float64; complex, strings and objects raise ``ValueError``)."""
    if type(x) is np.ndarray and x.dtype == _F64:
        return x
    a = np.asarray(x)
    if a.dtype.kind not in "fiub":
        raise ValueError(f"expected real numbers, got an array of dtype {a.dtype}")
    return a.astype(_F64)


def _g64(g: SO3) -> SO3:
    return g if g.dtype == _F64 else g.astype(_F64)


def _wrap_params(q: np.ndarray) -> SO3:
    """An SO3 around the fresh, unit float64 quaternions ``q`` (no copy)."""
    return wrap(SO3, freeze(np.ascontiguousarray(q)))


def _euler(seq: str, q: np.ndarray, suppress: bool) -> np.ndarray:
    """liekit's Euler kernel (``liekit.SO3.as_euler``) with scipy's lock
    convention where it is exact.

    Within 1e-7 rad of lock scipy warns and sets the third angle to 0. That
    rebuilds the rotation only where the rotation is at lock to rounding;
    farther in the window it is off by up to the distance from lock (1e-7 rad
    ≈ 4.5e8 eps). So: the same warning (category ``UserWarning``) for the
    whole window; the third angle folded into the first (``a₁ ± a₃``, the
    sign that rebuilds) where the folded angles rebuild the rotation within
    2 eps; elsewhere liekit's exact angles (``tests/test_euler.py``)."""
    angles, mask = _core.so3_as_euler(seq, q, None)
    if not mask.any():
        return angles
    if not suppress:
        warnings.warn(_LOCK_MSG, GimbalLockWarning, stacklevel=3)
    a = angles[mask]
    target = SO3.from_quat(q[mask])
    best, best_err = a, np.full(len(a), np.inf)
    for sgn in (1.0, -1.0):
        cand = a.copy()
        cand[:, 0] = a[:, 0] + sgn * a[:, 2]
        cand[:, 2] = 0.0
        cand[:, 0] = (cand[:, 0] + np.pi) % (2 * np.pi) - np.pi
        err = np.asarray(SO3.from_euler(seq, cand).angle_to(target))
        pick = err < best_err
        best = np.where(pick[:, None], cand, best)
        best_err = np.where(pick, err, best_err)
    fold = best_err <= 2 * np.finfo(np.float64).eps
    angles[mask] = np.where(fold[:, None], best, a)
    return angles


def _rotvec(g: SO3) -> np.ndarray:
    """``g.log()``, with scipy's sign at exact half turns (``w = 0``): the
    canonical quaternion's rotation vector."""
    q = g.params
    if q.ndim == 1:
        if q[3] == 0.0:
            g = _wrap_params(g.as_quat(canonical=True))
    elif 0.0 in q[..., 3]:
        g = _wrap_params(g.as_quat(canonical=True))
    return g.log()


def _order(order: object) -> bool:
    """True for an extrinsic Davenport order, False for intrinsic."""
    if order in ("e", "extrinsic"):
        return True
    if order in ("i", "intrinsic"):
        return False
    raise ValueError(
        "order should be 'e'/'extrinsic' for extrinsic sequences or 'i'/'intrinsic' for "
        f"intrinsic sequences, got {order!r}"
    )


def _first_bad(mask: np.ndarray) -> tuple[int, ...]:
    """The index of the first true entry of ``mask`` (``()`` for a 0-d mask)."""
    if mask.ndim == 0:
        return ()
    return tuple(int(i) for i in np.argwhere(mask)[0])


def _orthogonalized(r: np.ndarray) -> np.ndarray:
    """scipy's ``from_matrix`` rules for finite 3×3 blocks ``(..., 3, 3)`` that
    liekit's projection refused (far from orthogonal, or ``det ≤ 0``): a
    ``det ≤ 0`` block raises ``ValueError`` with scipy's message; the others
    become their polar factor ``U Vᵀ`` (SVD ``r = U Σ Vᵀ``), the rotation
    nearest in the Frobenius norm: the orthogonal Procrustes solution scipy's
    docs cite (Schönemann, Psychometrika 31(1), 1966)."""
    det = np.linalg.det(r)
    if (det <= 0).any():
        idx = _first_bad(det <= 0)
        raise ValueError(
            f"Non-positive determinant (left-handed or null coordinate frame) in "
            f"rotation matrix {idx}: {r[idx]}."
        )
    u, _, vt = np.linalg.svd(r)
    return u @ vt


class Rotation:
    """Rotations in 3 dimensions, with the API of ``scipy.spatial.transform.Rotation``.

    A ``Rotation`` wraps a float64 :class:`liekit.SO3` of any batch shape
    (``_g``). A *single* rotation has shape ``()``; a stack has shape
    ``(N,)``, ``(N, M)``, .... Quaternions are ``[x, y, z, w]`` (scalar last)
    unless ``scalar_first=True``; rotations are active (``apply`` rotates
    vectors), and ``(p * q).apply(v) == p.apply(q.apply(v))``.

    Parameters
    ----------
    quat : array_like, shape (..., 4)
        Quaternions of any non-zero finite norm (normalized here, as scipy's
        ``normalize=True``). Shape ``(4,)`` is a single rotation.
    normalize, copy : bool
        Accepted for scipy's signature; quaternions are always normalized
        (a unit quaternion changes by at most one rounding) and always copied.
    scalar_first : bool
        ``quat`` is ``[w, x, y, z]``.

    Raises
    ------
    ValueError
        Wrong shape, a zero-norm, NaN or infinite quaternion (naming the
        index of the first bad one), non-numeric input.
    """

    __slots__ = ("_g",)
    _g: SO3

    def __init__(
        self, quat: Any, normalize: bool = True, copy: bool = True, scalar_first: bool = False
    ) -> None:
        self._g = _from_quat(quat, scalar_first)

    @classmethod
    def _wrap(cls, g: SO3) -> Rotation:
        """A Rotation around the liekit element ``g`` (float64, any batch shape), no copy."""
        r = object.__new__(cls)
        r._g = g
        return r

    # ------------------------------------------------------------ constructors

    @classmethod
    def from_quat(cls, quat: Any, *, scalar_first: bool = False) -> Rotation:
        """Rotations from quaternions (``liekit.SO3.from_quat``).

        Parameters
        ----------
        quat : array_like, shape (..., 4)
            ``[x, y, z, w]`` (or ``[w, x, y, z]`` with ``scalar_first``), any
            non-zero finite norm; ``q / ‖q‖`` is stored. ``(4,)`` is single.
        scalar_first : bool, default False

        Returns
        -------
        Rotation
        """
        r = object.__new__(cls)
        r._g = _from_quat(quat, scalar_first)
        return r

    @classmethod
    def from_matrix(cls, matrix: Any, *, assume_valid: bool = False) -> Rotation:
        """Rotations from 3×3 matrices (``liekit.SO3.from_matrix``).

        The quaternion nearest to ``M`` in the Frobenius norm (Bar-Itzhack,
        J. Guidance 23(6), 2000), so non-orthogonal input is projected, as by
        scipy: near-orthogonal matrices by liekit's kernel, others (scaled
        or sheared ones, ``max |MᵀM − I| > 0.1``) through the polar factor of
        their SVD. ``det ≤ 0`` raises ``ValueError`` (as scipy); a NaN or
        infinite entry raises ``numpy.linalg.LinAlgError`` (a ``ValueError``;
        scipy's SVD raises it for NaN).

        Parameters
        ----------
        matrix : array_like, shape (..., 3, 3)
            ``(3, 3)`` is single.
        assume_valid : bool, default False
            Skip the checks and the projection.
        """
        m = _f64(matrix)
        if m.ndim < 2 or m.shape[-2:] != (3, 3):
            raise ValueError(f"Expected `matrix` to have shape (..., 3, 3), got {m.shape}")
        try:
            return cls._wrap(SO3.from_matrix(m, assume_valid=assume_valid))
        except ValueError:
            if assume_valid:
                raise
        # liekit refused: a non-finite matrix, or one scipy still projects
        bad = ~np.isfinite(m).all(axis=(-2, -1))
        if bad.any():
            idx = _first_bad(bad)
            raise np.linalg.LinAlgError(
                f"rotation matrix{f' {idx}' if idx else ''} has a NaN or infinite entry "
                "(liekit.scipy refuses non-finite input)"
            )
        return cls._wrap(SO3.from_matrix(_orthogonalized(m)))

    @classmethod
    def from_rotvec(cls, rotvec: Any, degrees: bool = False) -> Rotation:
        """Rotations from rotation vectors ``θ u`` (``liekit.SO3.exp``).

        ``q = [sin(θ/2) u, cos(θ/2)]`` (Rodrigues), exact for tiny ``θ``.

        Parameters
        ----------
        rotvec : array_like, shape (..., 3)
            Radians, or degrees with ``degrees=True``. ``(3,)`` is single.
        degrees : bool, default False
        """
        v = _f64(rotvec)
        if v.ndim == 0 or v.shape[-1] != 3:
            raise ValueError(f"Expected `rot_vec` to have shape (..., 3), got {v.shape}")
        if degrees:
            v = np.deg2rad(v)
        return cls._wrap(SO3.exp(v))

    @classmethod
    def from_mrp(cls, mrp: Any) -> Rotation:
        """Rotations from modified Rodrigues parameters ``p = u tan(θ/4)``.

        ``q = [2p, 1 − ‖p‖²] / (1 + ‖p‖²)`` (Shuster, J. Astronaut. Sci. 41(4),
        1993, eq. 253; ``liekit.SO3.from_mrp``); ``‖p‖ > 1`` (angles beyond π) give
        ``w < 0``, kept as scipy keeps it.

        Parameters
        ----------
        mrp : array_like, shape (..., 3)
            ``(3,)`` is single.
        """
        p = _f64(mrp)
        if p.ndim == 0 or p.shape[-1] != 3:
            raise ValueError(f"Expected `mrp` to have shape (..., 3), got {p.shape}")
        return cls._wrap(SO3.from_mrp(p))

    @classmethod
    def from_euler(cls, seq: str, angles: Any, degrees: bool = False) -> Rotation:
        """Rotations from Euler angles (``liekit.SO3.from_euler``).

        Parameters
        ----------
        seq : str
            One to three axis letters, lowercase extrinsic, uppercase
            intrinsic (never mixed), no two consecutive axes equal.
        angles : float or array_like, shape (..., len(seq))
            In sequence order; a scalar or ``(1,)`` for one axis is single,
            as is ``(len(seq),)``.
        degrees : bool, default False
        """
        if not isinstance(seq, str):
            raise ValueError(f"Expected `seq` to be a string, got {type(seq).__name__}")
        a = _f64(angles)
        n = len(seq)
        if n == 3:
            if a.ndim == 0 or a.shape[-1] != 3:
                raise ValueError(
                    f"Expected `angles` to have shape (..., 3) for sequence {seq!r}, got {a.shape}"
                )
        elif n in (1, 2) and a.ndim == 0:
            if n == 2:
                raise ValueError(f"Expected `angles` of shape (..., 2) for {seq!r}, got ()")
            a = a.reshape(1)
        try:
            g = SO3.from_euler(seq, a, degrees=degrees)
        except TypeError as e:
            raise ValueError(str(e)) from None
        return cls._wrap(g)

    @classmethod
    def from_davenport(cls, axes: Any, order: str, angles: Any, degrees: bool = False) -> Rotation:
        """Rotations from Davenport angles about arbitrary axes.

        ``R = R₃(γ) R₂(β) R₁(α)`` about the fixed ``axes`` (extrinsic) or
        ``R₁(α) R₂(β) R₃(γ)`` about the moving ones (intrinsic), each factor
        ``SO3.from_axis_angle`` and composed with ``@`` (Davenport, 1973;
        Bernardes & Viollet, PLoS ONE 17(11), 2022).

        Parameters
        ----------
        axes : array_like, shape (3,), (n, 3) or (..., n, 3), n ≤ 3
            Normalized here; consecutive axes must be orthogonal (to 1e-7).
        order : {"e", "extrinsic", "i", "intrinsic"}
        angles : float or array_like, shape (..., n)
        degrees : bool, default False
        """
        extrinsic = _order(order)
        ax = _f64(axes)
        ang = _f64(angles)
        if ax.ndim == 0 or ax.shape[-1] != 3:
            raise ValueError("Axes must be vectors of length 3.")
        if ax.ndim == 1:
            ax = ax[None]
        single = ang.ndim <= 1 and ax.ndim == 2
        ang = np.atleast_1d(ang)
        num = ax.shape[-2]
        if not 1 <= num <= 3:
            raise ValueError(f"Expected up to 3 axes, got {num}")
        norms = np.linalg.norm(ax, axis=-1, keepdims=True)
        if np.any(norms == 0) or not np.all(np.isfinite(ax)):
            raise ValueError("Axes must be finite non-zero vectors.")
        ax = ax / norms
        for i in range(num - 1):
            if np.any(np.abs(np.einsum("...i,...i->...", ax[..., i, :], ax[..., i + 1, :])) > 1e-7):
                raise ValueError("Consecutive axes must be orthogonal.")
        if ang.shape[-1] != num:
            raise ValueError(
                f"Expected `angles` to match number of axes, got {ang.shape} angles and "
                f"{ax.shape} axes."
            )
        if degrees:
            ang = np.deg2rad(ang)
        g = SO3.from_axis_angle(ax[..., 0, :], ang[..., 0])
        for i in range(1, num):
            gi = SO3.from_axis_angle(ax[..., i, :], ang[..., i])
            g = gi @ g if extrinsic else g @ gi
        if single and g.shape == (1,):
            g = g[0]
        return cls._wrap(g)

    @classmethod
    def identity(cls, num: int | None = None, *, shape: Any = None) -> Rotation:
        """The identity: single (``num=None``), ``num`` of them, or ``shape``."""
        if num is not None and shape is not None:
            raise ValueError("Only one of `num` or `shape` can be specified.")
        s: Any = () if num is None and shape is None else (num if shape is None else shape)
        return cls._wrap(SO3.identity(s))

    @classmethod
    def random(
        cls,
        num: int | None = None,
        rng: Any = None,
        *,
        shape: Any = None,
        random_state: Any = None,
    ) -> Rotation:
        """Rotations uniform on SO(3) (``liekit.SO3.random``: normalized
        Gaussian quaternions, Shoemake 1992); the same numbers as scipy for
        the same ``rng``.

        Parameters
        ----------
        num : int, optional
            ``None``: a single rotation.
        rng : numpy.random.Generator or int seed, optional
        shape : int or tuple, optional (keyword only)
        random_state : deprecated alias of ``rng`` (as scipy's)
        """
        if num is not None and shape is not None:
            raise ValueError("Only one of `num` or `shape` can be specified.")
        if random_state is not None:
            if rng is not None:
                raise TypeError("random_state and rng cannot both be given")
            # scipy's legacy keyword: an int seeds numpy's RandomState (as
            # scipy's check_random_state), not a Generator
            rng = (
                np.random.RandomState(random_state)
                if isinstance(random_state, (int, np.integer))
                else random_state
            )
        if rng is None or isinstance(rng, (int, np.integer, np.random.SeedSequence)):
            gen = np.random.default_rng(rng)
        elif isinstance(rng, np.random.Generator):
            gen = rng
        elif isinstance(rng, np.random.RandomState):
            q = rng.standard_normal(
                ((1,) if num is None and shape is None else _shape(num, shape)) + (4,)
            )
            r = cls.from_quat(q)
            return r[0] if num is None and shape is None else r
        else:
            raise ValueError(f"{rng!r} cannot be used to seed a numpy.random.Generator")
        s = () if num is None and shape is None else _shape(num, shape)
        return cls._wrap(SO3.random(s, rng=gen))

    @classmethod
    def concatenate(cls, rotations: Rotation | Iterable[Rotation]) -> Rotation:
        """One stack of the rotations (singles count as one each), along axis 0."""
        if isinstance(rotations, Rotation):
            return cls._wrap(rotations._g)
        rots = list(rotations)
        if not all(isinstance(x, Rotation) for x in rots):
            raise TypeError("input must contain Rotation objects only")
        qs = [x._g.params[None] if x._g.shape == () else x._g.params for x in rots]
        return cls._wrap(_wrap_params(np.concatenate(qs)))

    @classmethod
    def create_group(cls, group: str, axis: str = "Z") -> Rotation:
        """A finite rotation group (``liekit.SO3.create_group``; scipy's
        elements in scipy's order): ``"I"``, ``"O"``, ``"T"``, ``"Dn"``, ``"Cn"``."""
        return cls._wrap(SO3.create_group(group, axis))

    @classmethod
    def align_vectors(
        cls,
        a: Any,
        b: Any,
        weights: Any = None,
        return_sensitivity: bool = False,
    ) -> Any:
        """The rotation ``C`` minimizing ``½ Σ wᵢ ‖aᵢ − C bᵢ‖²`` (Wahba's problem;
        ``liekit.SO3.align_vectors``: Davenport's q-method, Kabsch 1976).

        Returns ``(rotation, rssd)`` or ``(rotation, rssd, sensitivity)``;
        ``rssd`` is a NumPy float64 as scipy's.
        """
        out = SO3.align_vectors(
            _f64(a), _f64(b), None if weights is None else _f64(weights), return_sensitivity
        )
        rot = cls._wrap(_g64(out[0]))
        if return_sensitivity:
            return rot, _F64(out[1]), np.asarray(out[2], dtype=_F64)
        return rot, _F64(out[1])

    # ---------------------------------------------------------------- outputs

    def as_quat(self, canonical: bool = False, *, scalar_first: bool = False) -> np.ndarray:
        """Unit quaternions ``(..., 4)``, ``[x, y, z, w]`` (or scalar first);
        ``canonical=True`` picks ``w > 0`` (for ``w = 0`` the first non-zero
        of ``x, y, z`` positive)."""
        return self._g.as_quat(canonical, scalar_first)

    def as_matrix(self) -> np.ndarray:
        """Rotation matrices ``(..., 3, 3)`` (``liekit.SO3.as_matrix``)."""
        return self._g.as_matrix()

    def as_rotvec(self, degrees: bool = False) -> np.ndarray:
        """Principal rotation vectors ``(..., 3)``, angle in ``[0, π]``
        (``liekit.SO3.log``)."""
        v = _rotvec(self._g)
        return np.rad2deg(v) if degrees else v

    def as_mrp(self) -> np.ndarray:
        """Modified Rodrigues parameters ``(..., 3)``: ``p = ±v / (1 ± w)`` with
        the sign that gives ``‖p‖ ≤ 1`` (angle ≤ π); exact at 180° (``w = 0``,
        ``‖p‖ = 1``). Shuster 1993, eq. 250; ``liekit.SO3.as_mrp``."""
        return self._g.as_mrp()

    def as_euler(
        self, seq: str, degrees: bool = False, *, suppress_warnings: bool = False
    ) -> np.ndarray:
        """Euler angles ``(..., 3)`` in sequence order (``liekit.SO3.as_euler``,
        Bernardes & Viollet 2022). Where the rotation is at gimbal lock to
        rounding the third angle is 0 (scipy's convention) and scipy's
        ``UserWarning`` ("Gimbal lock detected...") is warned for any element
        within 1e-7 rad of lock; everywhere the angles rebuild the rotation to
        machine precision (scipy zeroes the third angle in the whole 1e-7
        window, which is off by up to 1e-7 rad there)."""
        if not isinstance(seq, str) or len(seq) != 3:
            raise ValueError(f"Expected 3 axes, got {seq!r}.")
        try:
            angles = _euler(seq, self._g.params, suppress_warnings)
        except (ValueError, TypeError):
            raise ValueError(
                f"Expected axes from `seq` to be from ['x', 'y', 'z'] or "
                f"['X', 'Y', 'Z'], all of one case, no two consecutive equal; "
                f"got {seq!r}"
            ) from None
        if degrees:
            np.rad2deg(angles, out=angles)
        return angles

    def as_davenport(
        self, axes: Any, order: str, degrees: bool = False, *, suppress_warnings: bool = False
    ) -> np.ndarray:
        """Davenport angles ``(..., 3)`` about three axes ``n₁ ⊥ n₂ ⊥ n₃``.

        With ``C = [n₁, n₂, n₁ × n₂]`` and ``λ`` the angle of ``n₃`` from ``n₁``
        about ``n₂``, ``Ry(λ) Cᵀ R C`` is an ``"xyx"`` Euler rotation whose
        middle angle is ``β + λ`` (Bernardes & Viollet, PLoS ONE 17(11),
        2022, §2), so the angles come from liekit's exact ``as_euler``
        kernel; scipy's conventions: ``n₂`` is flipped when ``λ < 0``, every
        angle wrapped to ``[−π, π)``, at lock the third angle 0.
        """
        extrinsic = _order(order)
        ax = _f64(axes)
        if ax.ndim < 2 or ax.shape[-2] != 3:
            raise ValueError(f"Expected 3 axes, got {ax.shape}.")
        if ax.shape[-1] != 3:
            raise ValueError("Axes must be vectors of length 3.")
        if ax.ndim != 2:
            raise ValueError(f"Expected `axes` of shape (3, 3), got {ax.shape}.")
        ax = ax / np.linalg.norm(ax, axis=-1, keepdims=True)
        if abs(ax[0] @ ax[1]) > 1e-7 or abs(ax[1] @ ax[2]) > 1e-7:
            raise ValueError("Consecutive axes must be orthogonal.")
        n1, n2, n3 = (ax[0], ax[1], ax[2]) if extrinsic else (ax[2], ax[1], ax[0])
        n2 = n2 - (n2 @ n1) * n1
        n2 = n2 / np.linalg.norm(n2)
        nc = np.cross(n1, n2)
        lam = float(np.arctan2(n3 @ nc, n3 @ n1))
        flip = lam < 0
        if flip:
            n2, nc, lam = -n2, -nc, -lam
        c = SO3.from_matrix(np.stack([n1, n2, nc], axis=1))
        t = SO3.from_axis_angle(np.array([0.0, 1.0, 0.0]), np.array(lam)) @ c.inverse()
        g2 = t @ self._g @ c
        angles = _euler("xyx" if extrinsic else "XYX", g2.params, suppress_warnings)
        angles[..., 1] -= lam
        if flip:
            angles[..., 1] *= -1.0
        angles = (angles + np.pi) % (2 * np.pi) - np.pi
        if degrees:
            np.rad2deg(angles, out=angles)
        return angles

    # ------------------------------------------------------------- operations

    def apply(self, vectors: Any, inverse: bool = False) -> np.ndarray:
        """Rotate ``vectors`` (``liekit.SO3.act``; ``inverse``: by the inverse).

        Shapes broadcast over the batch: one rotation and ``(3,)`` give
        ``(3,)``; otherwise ``broadcast(shape, vectors.shape[:-1]) + (3,)``.
        """
        v = _f64(vectors)
        if v.ndim == 0 or v.shape[-1] != 3:
            raise ValueError(f"Expected input of shape (..., 3), got {v.shape}.")
        g = self._g
        if inverse:
            g = g.inverse()
        if v.ndim == 1 and g.shape != ():
            v = v[None]
        try:
            return g.act(v)
        except ValueError:
            raise ValueError(
                f"Expected equal numbers of rotations and vectors, or a single rotation, or "
                f"a single vector, got {g.shape} rotations and {v.shape[:-1]} vectors."
            ) from None

    def __mul__(self, other: Any) -> Any:
        """Composition ``self ∘ other`` (``liekit.SO3.__matmul__``): ``other``
        is applied first; batch shapes broadcast."""
        if not isinstance(other, Rotation):
            return NotImplemented
        try:
            return Rotation._wrap(self._g @ other._g)
        except ValueError:
            raise ValueError(
                f"Cannot broadcast {self._g.shape} rotations in first to "
                f"{other._g.shape} rotations in second object."
            ) from None

    def __pow__(self, n: Any, modulus: None = None) -> Rotation:
        """``n``-fold composition: ``Exp(n Log R)`` (0: identity, ±1 exact)."""
        if modulus is not None:
            raise NotImplementedError("modulus not supported")
        if isinstance(n, np.ndarray):
            if n.shape == (1,):
                n = n[0]
            elif n.ndim != 0:
                raise ValueError("Array exponent must be a scalar")
        n = float(n)
        if n == 0:
            return Rotation._wrap(SO3.identity(self._g.shape))
        if n == 1:
            return Rotation._wrap(self._g)
        if n == -1:
            return Rotation._wrap(self._g.inverse())
        return Rotation._wrap(SO3.exp(n * _rotvec(self._g)))

    def inv(self) -> Rotation:
        """The inverse rotations (``liekit.SO3.inverse``: conjugate quaternions)."""
        return Rotation._wrap(self._g.inverse())

    def magnitude(self) -> Any:
        """Rotation angles in ``[0, π]``: ``2 atan2(‖v‖, |w|)``; a NumPy float
        for a single rotation."""
        return self._g.magnitude()

    def approx_equal(
        self, other: Rotation, atol: float | None = None, degrees: bool = False
    ) -> Any:
        """Whether ``‖Log(other ∘ self⁻¹)‖ < atol`` (default 1e-8 rad), per
        broadcast element (scipy returns shape ``(1,)`` for two singles)."""
        if atol is None:
            if degrees:
                warnings.warn(
                    "atol must be set to use the degrees flag, defaulting to 1e-8 radians.",
                    UserWarning,
                    stacklevel=2,
                )
            atol = 1e-8
        elif degrees:
            atol = np.deg2rad(atol)
        try:
            d = (other._g @ self._g.inverse()).magnitude()
        except ValueError:
            raise ValueError(
                f"Expected broadcastable shapes in both rotations, got {self._g.shape} "
                f"rotations in first and {other._g.shape} rotations in second object."
            ) from None
        return np.atleast_1d(d < atol)

    def mean(self, weights: Any = None, axis: Any = None) -> Rotation:
        """The chordal L2 mean (``liekit.SO3.mean``: the dominant eigenvector of
        ``Σ wᵢ qᵢ qᵢᵀ``, Markley et al. 2007), over ``axis`` (default all)."""
        g = self._g
        if g.shape == ():
            g = g.reshape(1)
        if g.shape[0] == 0:
            raise ValueError("Mean of an empty rotation set is undefined.")
        if axis is not None and not isinstance(axis, (int, tuple)):
            raise ValueError("`axis` must be None, int, or tuple of ints.")
        if weights is not None:
            w = _f64(weights)
            if np.any(w < 0):
                raise ValueError("`weights` must be non-negative.")
            try:
                w = np.broadcast_to(w, g.shape)
            except ValueError:
                raise ValueError(
                    f"Expected `weights` to be broadcastable to rotation shape, got shape "
                    f"{w.shape} for {g.shape} rotations."
                ) from None
            weights = np.ascontiguousarray(w)
        try:
            m = SO3.mean(g, weights, axis)
        except np.exceptions.AxisError as e:
            raise ValueError(str(e)) from None
        return Rotation._wrap(m)

    def reduce(
        self,
        left: Rotation | None = None,
        right: Rotation | None = None,
        return_indices: bool = False,
    ) -> Any:
        """The element ``l p r`` of least angle over ``l`` in ``left`` and ``r``
        in ``right`` for each ``p`` (one batched composition, ``|w|`` maximized)."""
        if left is None and right is None:
            return (self, None, None) if return_indices else self
        p = self._g
        single = p.shape == ()
        if single:
            p = p.reshape(1)
        lg = SO3.identity((1,)) if left is None else left._g.reshape(-1)
        rg = SO3.identity((1,)) if right is None else right._g.reshape(-1)
        prod = lg.reshape(-1, 1, 1) @ p.reshape(1, -1, 1) @ rg.reshape(1, 1, -1)
        w = np.abs(prod.params[..., 3])  # (L, N, R)
        best = np.argmax(np.moveaxis(w, 1, 0).reshape(w.shape[1], -1), axis=1)
        li, ri = best // w.shape[2], best % w.shape[2]
        reduced = lg[li] @ (p @ rg[ri])
        if single:
            reduced = reduced[0]
        rot = Rotation._wrap(reduced)
        if return_indices:
            return rot, (li if left is not None else None), (ri if right is not None else None)
        return rot

    # -------------------------------------------------------- batch handling

    @property
    def single(self) -> bool:
        """Whether this is one rotation (shape ``()``), not a stack."""
        return self._g.shape == ()

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape: ``()`` single, ``(N,)``, ``(N, M)``, ..."""
        return self._g.shape

    def __len__(self) -> int:
        if self._g.shape == ():
            raise TypeError("Single rotation has no len().")
        return self._g.shape[0]

    def __bool__(self) -> bool:
        return True

    def __iter__(self) -> Iterator[Rotation]:
        if self._g.shape == ():
            raise TypeError("Single rotation is not iterable.")
        for i in range(self._g.shape[0]):
            yield Rotation._wrap(self._g[i])

    def __getitem__(self, indexer: Any) -> Rotation:
        if self._g.shape == ():
            raise TypeError("Single rotation is not subscriptable.")
        return Rotation._wrap(self._g[indexer])

    def __setitem__(self, indexer: Any, value: Rotation) -> None:
        if self._g.shape == ():
            raise TypeError("Single rotation is not subscriptable.")
        if not isinstance(value, Rotation):
            raise TypeError("value must be a Rotation object")
        # a new element (it may share its parameters: item assignment copies
        # them before writing), so an SO3 shared with others is never changed
        g = wrap(SO3, self._g.params)
        g[indexer] = value._g
        self._g = g

    def __repr__(self) -> str:
        m = f"{self.as_matrix()!r}".splitlines()
        m[1:] = [" " * 21 + line for line in m[1:]]
        return "Rotation.from_matrix(" + "\n".join(m) + ")"

    def __getstate__(self) -> tuple[np.ndarray, bool]:
        return (np.array(self._g.params), self._g.shape == ())

    def __setstate__(self, state: tuple[np.ndarray, bool]) -> None:
        quat, _single = state
        self._g = _wrap_params(np.array(quat, dtype=_F64))

    def __copy__(self) -> Rotation:
        return Rotation._wrap(self._g)

    def __deepcopy__(self, memo: Any) -> Rotation:
        return Rotation._wrap(self._g)


def _shape(num: Any, shape: Any) -> tuple[int, ...]:
    if shape is None:
        return (int(num),)
    return (int(shape),) if isinstance(shape, (int, np.integer)) else tuple(int(s) for s in shape)


def _from_quat(quat: Any, scalar_first: bool) -> SO3:
    q = _f64(quat)
    if q.ndim == 0:
        raise IndexError("Expected `quat` to have shape (..., 4), got a scalar.")
    if q.shape[-1] != 4:
        raise ValueError(f"Expected `quat` to have shape (..., 4), got {q.shape}.")
    return SO3.from_quat(q, scalar_first=scalar_first)
