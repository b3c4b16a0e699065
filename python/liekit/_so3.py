"""SO(3): batches of 3D rotations, stored as unit quaternions ``[x, y, z, w]``.

Every formula lives in the Rust core (``crates/liekit/src/so3.rs``, ``quat.rs``,
``euler.rs``); this module validates, converts and wraps. See ``docs/so3.md``
for the conventions and derivations.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any, Literal, overload

import numpy as np

from . import _align, _core
from ._base import LieGroup, _is_scipy, _scipy_transform, call, wrap
from ._common import (
    as_float_array,
    check_dtype,
    freeze,
    make_rng,
    normalize_shape,
    result_dtype,
    scalar_or_array,
)

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, DTypeLike, NDArray
    from typing_extensions import Self

    from ._base import _FloatArray, _RngLike, _ShapeLike

__all__ = ["SO3", "GimbalLockWarning"]


def _from_quat(q: Any) -> _FloatArray:
    return _core.from_params(SO3._gid, q)


_SCALAR_FIRST = [3, 0, 1, 2]  # [x, y, z, w] -> [w, x, y, z]
_SCALAR_LAST = [1, 2, 3, 0]  # [w, x, y, z] -> [x, y, z, w]


class GimbalLockWarning(UserWarning):
    """Warned by :meth:`SO3.as_euler` when an element is at or near gimbal lock
    and ``return_gimbal_lock`` was not requested."""


def _check_seq(seq: object) -> None:
    if not isinstance(seq, str):
        raise TypeError(f"seq must be a string such as 'xyz' or 'ZYX', got {type(seq).__name__}")


def _euler_seq_problem(seq: str) -> str | None:
    """Why ``seq`` is not a ``from_euler`` sequence (1 to 3 axis letters), or
    ``None``. The reasons and their order are the core's (``EulerSeq::parse``),
    which checks the 3-axis sequences of both directions."""
    if not 1 <= len(seq) <= 3:
        why = f"it has {len(seq)} characters"
    elif not (set(seq) <= set("xyz") or set(seq) <= set("XYZ")):
        mixed = set(seq) <= set("xyzXYZ")
        why = "it mixes lowercase and uppercase" if mixed else "it has a letter other than x, y, z"
    elif any(seq[i] == seq[i + 1] for i in range(len(seq) - 1)):
        why = "two consecutive axes are equal"
    else:
        return None
    quoted = '"' + seq.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return (
        f"invalid Euler sequence {quoted}: {why}; expected 1 to 3 axis letters, all "
        'lowercase (extrinsic, e.g. "xyz") or all uppercase (intrinsic, e.g. "ZYX"), '
        "with no two consecutive axes equal"
    )


class SO3(LieGroup, group="SO3"):
    """A batch of rotations of 3-space, of any batch shape.

    An ``SO3`` of shape ``()`` is one rotation; of shape ``(N,)``, ``(N, M)``, …
    a batch. It holds unit quaternions ``[x, y, z, w]`` (Hamilton, scalar last)
    of shape ``shape + (4,)``, float64 or float32 (native byte order); results
    keep that dtype, and an operation with a second array or batch returns
    NumPy's promotion of both (float32 with float64 or integers gives float64).
    Rotations are active: ``R.act(v)`` rotates the vector ``v``, and
    ``(a @ b).act(v) == a.act(b.act(v))``. Binary operations broadcast the batch
    shapes with NumPy's rules.

    ``@``, ``compose``, ``between``, ``minus``, ``plus``, ``inverse``,
    ``log``, ``exp``, ``act``, ``as_matrix``, ``adjoint`` (with or without
    ``jacobians=True``) and ``from_quat`` run in compiled code without a
    Python frame for one element and for batches, float64 and float32 alike;
    Python code runs only to coerce other input, for options such as
    ``scalar_first``, and to report errors.

    Build one with a constructor (:meth:`from_quat`, :meth:`from_matrix`,
    :meth:`exp`, :meth:`from_euler`, :meth:`rx`, :meth:`random`, …);
    ``SO3(q)`` is :meth:`from_quat`.

    ``log`` and ``as_matrix`` come from the shared base; for SO3 they are
    :meth:`as_rotvec` (principal rotation vectors, through the quaternion) and
    ``R = ((w² − ‖v‖²) I + 2vvᵀ + 2w[v]×)/‖q‖²``, which equals
    ``I + 2w[v]× + 2[v]×²`` for a unit ``q`` but is blind to the rounding of
    the stored norm.

    Examples
    --------
    >>> import numpy as np, liekit
    >>> r = liekit.SO3.rz(np.pi / 2)
    >>> np.round(r.act([1.0, 0.0, 0.0]), 12)
    array([0., 1., 0.])
    >>> batch = liekit.SO3.exp(np.zeros((5, 3)))
    >>> batch.shape
    (5,)
    """

    __slots__ = ()

    _identity_params = (0.0, 0.0, 0.0, 1.0)
    _param_name = "quaternions"
    _tangent_name = "rotation vectors"
    _repr_field = "quat"

    def __init__(self, quat: ArrayLike, scalar_first: bool = False) -> None:
        self._q = type(self).from_quat(quat, scalar_first=scalar_first)._q

    # ------------------------------------------------------------ constructors

    @classmethod
    def from_quat(cls, quat: ArrayLike, scalar_first: bool = False) -> Self:
        """Rotations from quaternions of any non-zero finite norm.

        ``q / ‖q‖`` (Hamilton convention); the norm is computed with rescaling,
        so quaternions of norm 1e200 or 1e-200 normalize to full precision.

        Parameters
        ----------
        quat : array_like, shape (..., 4)
            ``[x, y, z, w]``, or ``[w, x, y, z]`` with ``scalar_first=True``.
            float32 stays float32 (of either byte order); float16 becomes
            float32, integers float64.

        Raises
        ------
        ValueError
            Wrong shape; a NaN or infinite entry; zero norm. The message names
            the index of the first bad quaternion.
        """
        if not scalar_first:
            r = _core.from_params_one(cls, quat)
            if r is not None:
                return r
        else:
            quat = as_float_array(quat, "quaternions")
            if quat.ndim == 0 or quat.shape[-1] != 4:
                raise ValueError(f"quaternions must have shape (..., 4), got {quat.shape}")
            quat = quat[..., _SCALAR_LAST]
        return wrap(cls, call(_from_quat, "quaternions", quat))

    @classmethod
    def from_matrix(cls, matrix: ArrayLike, assume_valid: bool = False) -> Self:
        """Rotations from 3×3 rotation matrices.

        The quaternion is the dominant eigenvector of Bar-Itzhack's symmetric
        4×4 matrix of ``M``, found from the largest-pivot (Shepperd) column by
        power iteration. It is the rotation nearest to ``M`` in the Frobenius
        norm, so slightly non-orthogonal input is projected, and every step
        works on sums of entries of ``M``: the small skew part of a
        near-identity matrix keeps its full relative precision (a ``U Vᵀ``
        from an SVD would lose it). Bar-Itzhack, J. Guidance 23(6), 2000.

        Parameters
        ----------
        matrix : array_like, shape (..., 3, 3)
        assume_valid : bool, default False
            Skip the checks and the projection: use when ``matrix`` is known to
            be a rotation to rounding (faster).

        Raises
        ------
        ValueError
            Wrong shape, NaN/inf entries, ``det(M) ≤ 0`` (a reflection is never
            turned into a rotation), or ``max |MᵀM − I| > 0.1``; the message names
            the index of the first bad matrix.
        """
        gid = cls._gid
        return wrap(
            cls, call(lambda m: _core.from_matrix(gid, m, assume_valid), "matrices", matrix)
        )

    @classmethod
    def from_rotvec(cls, rotvec: ArrayLike, degrees: bool = False) -> Self:
        """Rotations from rotation vectors ``ω = θ u`` (the exponential map).

        ``Exp(ω) = I + sin θ [u]× + (1 − cos θ) [u]×²`` (Rodrigues; the tutorial
        '3D rotation and Lie group' (MathematicalRobotics), eq. 10), computed as
        the quaternion ``[sin(θ/2) u, cos(θ/2)]`` with a series for
        ``θ < ε^¼``. Exact at θ = 0 and for tiny θ.

        Parameters
        ----------
        rotvec : array_like, shape (..., 3)
            Radians, or degrees with ``degrees=True``.

        Raises
        ------
        ValueError
            Wrong shape or a non-finite entry (index of the first bad vector).
        """
        if degrees:
            rotvec = np.deg2rad(as_float_array(rotvec, "rotation vectors"))
        return cls.exp(rotvec)

    @classmethod
    def from_mrp(cls, mrp: ArrayLike) -> Self:
        """Rotations from modified Rodrigues parameters ``p = u tan(θ/4)``.

        ``q = [2p, 1 − ‖p‖²] / (1 + ‖p‖²)``, normalized (Shuster, "A survey of
        attitude representations", J. Astronaut. Sci. 41(4), 1993, eq. 253;
        kernel ``quat::from_mrp``). ``‖p‖ > 1`` (the shadow set, angles beyond
        π) is the same rotation with ``w < 0`` (evaluated through the shadow
        ``−p/‖p‖²``, so no square overflows). float32 stays float32.

        Parameters
        ----------
        mrp : array_like, shape (..., 3)

        Raises
        ------
        ValueError
            Wrong shape or a NaN or infinite entry (index of the first bad
            vector).
        """
        return wrap(cls, call(_core.so3_from_mrp, "MRPs", mrp))

    @classmethod
    def from_axis_angle(cls, axis: ArrayLike, angle: ArrayLike, degrees: bool = False) -> Self:
        """Rotations by ``angle`` about ``axis``.

        Parameters
        ----------
        axis : array_like, shape (..., 3)
            Any non-zero norm (normalized here).
        angle : float or array_like, shape (...)
            Radians, or degrees with ``degrees=True``. Broadcast against the
            batch shape of ``axis`` (one axis and many angles, many axes and one
            angle, or any NumPy-broadcastable pair); the result has the
            broadcast shape (``()`` for one axis and a scalar angle).

        The dtype is NumPy's promotion of the two inputs' dtypes, integers
        counting as float64: float32 with float32 stays float32.

        Raises
        ------
        ValueError
            Zero-norm axis, non-finite entries, shapes that do not broadcast.
        """
        axis = as_float_array(axis, "axes")
        angle = as_float_array(angle, "angles")
        if degrees:
            # np.deg2rad of a 0-d array is a NumPy scalar, which the core refuses
            angle = np.asarray(np.deg2rad(angle))
        dt = result_dtype(axis.dtype, angle.dtype)
        q = _core.so3_from_axis_angle(axis.astype(dt, copy=False), angle.astype(dt, copy=False))
        return wrap(cls, q)

    @classmethod
    def from_euler(cls, seq: str, angles: ArrayLike, degrees: bool = False) -> Self:
        """Rotations from Euler angles, scipy's conventions.

        ``seq`` is one to three axis letters: lowercase = extrinsic (fixed
        axes), uppercase = intrinsic (moving axes), never mixed; consecutive
        axes differ (so ``"xyx"`` is allowed, ``"xxy"`` and ``"zz"`` are not).
        Angles are in sequence order, ``angles[..., n]`` turning about
        ``seq[n]``: ``from_euler("xyz", [a, b, g]) = Rz(g) Ry(b) Rx(a)`` (the
        tutorial '3D rotation and Lie group' (MathematicalRobotics), eq. 4) and
        ``from_euler("XYZ", [a, b, g]) = Rx(a) Ry(b) Rz(g)``; for two axes
        ``from_euler("xy", [a, b]) = Ry(b) Rx(a)`` and
        ``from_euler("XY", [a, b]) = Rx(a) Ry(b)``; one axis is the elemental
        rotation (:meth:`rx`, :meth:`ry`, :meth:`rz`). A 1- or 2-axis sequence
        is the 3-axis one completed with zero angles (exactly the identity).

        Parameters
        ----------
        seq : str
        angles : float or array_like, shape (..., len(seq))
            Radians, or degrees with ``degrees=True``. The last axis holds one
            angle per letter of ``seq``; the batch shape is
            ``np.atleast_1d(angles).shape[:-1]``, as in scipy ≥ 1.17:

            - 3 axes: ``(3,)`` one rotation, ``(N, 3)`` N rotations, ``(..., 3)``;
            - 2 axes: ``(2,)`` one rotation, ``(N, 2)`` N rotations, ``(..., 2)``;
            - 1 axis: a scalar or ``(1,)`` one rotation, ``(N, 1)`` N rotations,
              ``(..., 1)``. A flat ``(N,)`` with N > 1 raises; use
              ``angles[:, None]`` or :meth:`rx`/:meth:`ry`/:meth:`rz`, which
              take angles of any shape.

            float32 stays float32; integers become float64.

        Raises
        ------
        ValueError
            Unknown sequence, wrong shape, non-finite angles (naming the index
            of the first bad element).
        TypeError
            ``seq`` not a string; complex or non-numeric angles.

        Examples
        --------
        >>> import numpy as np, liekit
        >>> liekit.SO3.from_euler("z", 90, degrees=True).shape
        ()
        >>> liekit.SO3.from_euler("z", [[10], [20], [30]], degrees=True).shape
        (3,)
        >>> liekit.SO3.from_euler("ZY", np.zeros((2, 5, 2))).shape
        (2, 5)
        >>> r = liekit.SO3.from_euler("xy", [0.3, 0.4])  # Ry(0.4) Rx(0.3)
        >>> bool(r.isclose(liekit.SO3.ry(0.4) @ liekit.SO3.rx(0.3)))
        True
        """
        _check_seq(seq)
        if len(seq) != 3:
            return cls._from_short_euler(seq, angles, degrees)
        if degrees:
            angles = np.deg2rad(as_float_array(angles, "angles"))
        try:
            q = call(lambda a: _core.so3_from_euler(seq, a), "angles", angles)
        except ValueError:
            problem = _euler_seq_problem(seq)  # the core's message says "3 axis letters"
            if problem is not None:
                raise ValueError(problem) from None
            raise
        return wrap(cls, q)

    @classmethod
    def _from_short_euler(cls, seq: str, angles: ArrayLike, degrees: bool) -> Self:
        """:meth:`from_euler` for 1 or 2 axes (other lengths raise): the
        sequence is completed with the remaining axes and zero angles, which
        the 3-axis kernel turns into exact identity factors (cos 0 = 1,
        sin 0 = 0), so the result is the 1- or 2-axis product."""
        problem = _euler_seq_problem(seq)
        if problem is not None:
            raise ValueError(problem)
        n = len(seq)
        a = as_float_array(angles, "angles")
        if a.ndim == 0 and n == 1:
            a = a.reshape(1)
        if a.ndim == 0 or a.shape[-1] != n:
            hint = " (or be a scalar; N rotations: shape (N, 1))" if n == 1 else ""
            raise ValueError(
                f"angles must have shape (..., {n}){hint} for the {n}-axis sequence "
                f"{seq!r}, got {a.shape}"
            )
        if degrees:
            a = np.deg2rad(a)
        rest = "".join(ch for ch in "xyz" if ch not in seq.lower())
        full = seq + (rest if seq.islower() else rest.upper())
        padded = np.zeros(a.shape[:-1] + (3,), a.dtype)
        padded[..., :n] = a
        return wrap(cls, _core.so3_from_euler(full, padded))

    @classmethod
    def _elemental(cls, axis: int, angle: ArrayLike, degrees: bool) -> Self:
        if degrees:
            angle = np.deg2rad(as_float_array(angle, "angles"))
        return wrap(cls, call(lambda a: _core.so3_elemental(axis, a), "angles", angle))

    @classmethod
    def rx(cls, angle: ArrayLike, degrees: bool = False) -> Self:
        """Rotations about x (the tutorial '3D rotation and Lie group' (MathematicalRobotics),
        eq. 1): ``[[1, 0, 0], [0, c, −s], [0, s, c]]``. ``angle`` of any shape gives
        a batch of that shape."""
        return cls._elemental(0, angle, degrees)

    @classmethod
    def ry(cls, angle: ArrayLike, degrees: bool = False) -> Self:
        """Rotations about y (the tutorial '3D rotation and Lie group' (MathematicalRobotics),
        eq. 2): ``[[c, 0, s], [0, 1, 0], [−s, 0, c]]``."""
        return cls._elemental(1, angle, degrees)

    @classmethod
    def rz(cls, angle: ArrayLike, degrees: bool = False) -> Self:
        """Rotations about z (the tutorial '3D rotation and Lie group' (MathematicalRobotics),
        eq. 3): ``[[c, −s, 0], [s, c, 0], [0, 0, 1]]``."""
        return cls._elemental(2, angle, degrees)

    @classmethod
    def random(
        cls, shape: _ShapeLike = (), rng: _RngLike = None, dtype: DTypeLike = np.float64
    ) -> Self:
        """Rotations drawn uniformly (Haar measure) on SO(3).

        A quaternion of four independent standard normals, normalized, is
        uniform on the 3-sphere, hence its rotation uniform on SO(3) (Shoemake,
        Graphics Gems III, 1992).

        Parameters
        ----------
        shape : int or tuple of int
        rng : numpy.random.Generator, int seed or None
        dtype : float64 or float32
            Either byte order (``">f4"`` is float32); the result is native.
        """
        shape = normalize_shape(shape)
        dt = check_dtype(dtype)
        q = make_rng(rng).standard_normal(shape + (4,))
        return wrap(cls, _from_quat(np.ascontiguousarray(q, dtype=dt)))

    @classmethod
    def create_group(cls, group: str, axis: str = "Z") -> Self:
        """A finite rotation group, as a 1-D batch of its elements (float64).

        scipy's ``Rotation.create_group``: the same names, the same elements
        in the same order. Every finite subgroup of SO(3) is conjugate to
        one of these (Klein's classification; Conway & Smith, "On
        Quaternions and Octonions", 2003, Sec. 3.5); the quaternions are
        written in closed form in ``liekit/_finite.py``.

        Parameters
        ----------
        group : str
            ``"C<n>"``: the cyclic group of order n (rotations by ``2πk/n``
            about ``axis``); ``"D<n>"``: the dihedral group of order 2n
            (``Cₙ`` and n half turns about axes orthogonal to ``axis``);
            ``"T"``: the 12 rotations of a tetrahedron; ``"O"``: the 24 of a
            cube or octahedron (the moves of a Rubik's cube as a whole, see
            the tutorial '3D rotation and Lie group' (MathematicalRobotics));
            ``"I"``: the 60 of an icosahedron or dodecahedron. n ≥ 1.
        axis : {"X", "Y", "Z"} (or lowercase)
            The main axis of ``C<n>`` and ``D<n>`` (ignored by T, O, I).

        Returns
        -------
        SO3
            Shape ``(order,)``; the first element is the identity for C, D
            (and the fourth for T, O, I, as scipy).

        Raises
        ------
        ValueError
            An unknown name, n < 1, or an axis other than x, y, z (scipy
            raises ``ValueError`` too, also for a non-string name).

        Examples
        --------
        >>> import liekit
        >>> cube = liekit.SO3.create_group("O")
        >>> cube.shape
        (24,)
        """
        from ._finite import group_quaternions

        return wrap(cls, _from_quat(group_quaternions(group, axis)))

    # ------------------------------------------------------------- alignment

    @overload
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None = None,
        return_sensitivity: Literal[False] = False,
    ) -> tuple[Self, np.floating[Any]]: ...
    @overload
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None,
        return_sensitivity: Literal[True],
    ) -> tuple[Self, np.floating[Any], _FloatArray]: ...
    @overload
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None = None,
        *,
        return_sensitivity: Literal[True],
    ) -> tuple[Self, np.floating[Any], _FloatArray]: ...
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None = None,
        return_sensitivity: bool = False,
    ) -> tuple[Self, np.floating[Any]] | tuple[Self, np.floating[Any], _FloatArray]:
        """The rotation that best aligns the vectors ``b`` onto ``a`` (Wahba's
        problem), with the semantics of scipy's ``Rotation.align_vectors``.

        Finds the rotation ``C`` minimizing
        ``L(C) = ½ Σᵢ wᵢ ‖aᵢ − C bᵢ‖²`` (so ``a ≈ C.act(b)``). With
        ``B = Σᵢ wᵢ aᵢ bᵢᵀ``, ``C`` maximizes ``tr(Cᵀ B)``: liekit takes the
        eigenvector of the largest eigenvalue of Davenport's symmetric 4×4
        matrix ``K(B)`` (Horn 1987, §4), which is the Kabsch solution
        ``U diag(1, 1, sign det(U Vᵀ)) Vᵀ`` of the SVD ``B = U S Vᵀ``
        (Kabsch 1976): always a proper rotation, never a reflection.

        Special cases, as scipy: **one vector pair** gives the smallest
        rotation taking the direction of ``b`` onto that of ``a``
        (angle ``atan2(‖b̂ × â‖, b̂ · â)`` about ``b̂ × â``; for opposite
        vectors a half turn); **one infinite weight** makes that pair the
        primary one: it is aligned exactly first, then the rotation about it
        that best aligns the other pairs is added (the "align-constrain"
        solution, Magner 2018), and the primary pair counts 0 in ``rssd``.

        Parameters
        ----------
        a, b : array_like, shape (3,) or (N, 3)
            The vectors in the two frames (one row each), of the same shape.
        weights : array_like, shape (N,), optional
            Non-negative weights (default all 1), read in float64; at most one
            may be ``inf``. A vector's length weighs it too.
        return_sensitivity : bool
            Also return the sensitivity matrix
            ``mean(w) (κ I + B Bᵀ)/ζ``, ``κ = σ₁σ₂ + σ₂σ₃ + σ₃σ₁``,
            ``ζ = (σ₁ + σ₂)(σ₂ + σ₃)(σ₃ + σ₁)`` with ``σ`` the det-corrected
            singular values of ``B`` (Markley 1993, the covariance of the
            estimate up to the measurement variance); not defined for one
            pair or an infinite weight (``ValueError``).

        Returns
        -------
        rotation : SO3
            Of shape ``()``: ``a ≈ rotation.act(b)``.
        rssd : numpy scalar
            ``sqrt(Σᵢ wᵢ ‖aᵢ − C bᵢ‖²)`` of the returned rotation, summed
            directly from the residuals (scipy evaluates
            ``Σ wᵢ(‖aᵢ‖² + ‖bᵢ‖²) − 2 Σ σ``, which loses the digits of a close
            fit: for exactly consistent data liekit's is ~1e-16, scipy's up
            to ~1e-8).
        sensitivity : ndarray, shape (3, 3)
            Only with ``return_sensitivity=True``.

        Dtypes: float32 ``a`` and ``b`` give a float32 rotation, ``rssd`` and
        sensitivity (the sums are accumulated in float64 either way); mixed
        float32/float64 or integers give float64. (scipy returns float64.)

        Warns
        -----
        UserWarning
            scipy's "Optimal rotation is not uniquely or poorly defined ..."
            when the optimum is not unique to rounding,
            ``σ₂ + σ₃ ≤ 16 ε σ₁`` (collinear vectors, a set and its mirror
            image with ``σ₃ = −σ₂``, all-zero vectors or weights). liekit
            then returns the optimal rotation nearest the identity (for
            collinear vectors: the smallest rotation between their
            directions; for zero input: the identity).

        Raises
        ------
        ValueError
            Shapes other than ``(3,)`` / ``(N, 3)`` or different for ``a``
            and ``b``; no vectors (``N = 0``; scipy returns the identity);
            a NaN or infinite vector entry; weights of the wrong shape, NaN
            or negative; two infinite weights; ``return_sensitivity`` with
            one pair or an infinite weight; a zero-length primary vector.
            Each names the index of the first bad item.
        TypeError
            Non-numeric input, a non-bool ``return_sensitivity``.

        References: W. Kabsch, Acta Cryst. A32, 922–923 (1976); G. Wahba,
        SIAM Review 7(3), 409 (1965); B. K. P. Horn, J. Opt. Soc. Am. A 4(4),
        629–642 (1987); F. L. Markley, J. Astronaut. Sci. 41(2), 261–280
        (1993); R. Magner, Small Satellite Conference (2018).

        >>> import numpy as np, liekit
        >>> R = liekit.SO3.from_rotvec([0.1, -0.4, 0.3])
        >>> b = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.5], [0.3, 0.0, 1.0]])
        >>> est, rssd = liekit.SO3.align_vectors(R.act(b), b)
        >>> bool(est.isclose(R)), bool(rssd < 1e-14)
        (True, True)
        """
        return _align.align_vectors(cls, a, b, weights, return_sensitivity)

    # ---------------------------------------------------------------- outputs

    # ------------------------------------------------- scipy conversions
    # (interop: scipy is imported lazily, only by ``to_scipy``)

    @classmethod
    def from_scipy(cls, rotation: Any) -> Self:
        """Rotations from a ``scipy.spatial.transform.Rotation`` (or a
        :class:`liekit.scipy.Rotation`), of its batch shape, float64.

        Parameters
        ----------
        rotation : scipy.spatial.transform.Rotation or liekit.scipy.Rotation
            A single rotation or a stack of any shape. scipy itself is not
            imported here (a scipy ``Rotation`` exists only if it is).

        Returns
        -------
        SO3
            Shape ``rotation``'s shape (``()`` for a single rotation), float64
            (scipy's dtype); the quaternions are taken as stored (sign kept,
            bit for bit when they are unit to rounding, else normalized as by
            :meth:`from_quat`). A ``liekit.scipy.Rotation`` is converted
            without a copy.

        Raises
        ------
        TypeError
            ``rotation`` is neither.

        Examples
        --------
        >>> from scipy.spatial.transform import Rotation
        >>> import liekit
        >>> liekit.SO3.from_scipy(Rotation.from_rotvec([[0, 0, 1.0]] * 2)).shape
        (2,)
        """
        from .scipy import Rotation as _LkRotation

        if isinstance(rotation, _LkRotation):
            out: Self = wrap(cls, rotation._g._q)
            return out
        if _is_scipy(rotation, "Rotation"):
            q = np.array(rotation.as_quat(), dtype=np.float64)
            # scipy's quaternions are unit to rounding: kept bit for bit (a
            # ``Rotation(q, normalize=False)`` of another norm is normalized)
            if q.size and np.max(np.abs(np.einsum("...i,...i", q, q) - 1.0)) > 8e-16:
                return cls.from_quat(q)
            out = wrap(cls, freeze(q))
            return out
        raise TypeError(
            "SO3.from_scipy takes a scipy.spatial.transform.Rotation or a "
            f"liekit.scipy.Rotation, got {type(rotation).__module__}.{type(rotation).__name__}"
        )

    def to_scipy(self) -> Any:
        """The same rotations as a ``scipy.spatial.transform.Rotation``.

        Returns
        -------
        scipy.spatial.transform.Rotation
            Of this batch shape (single for shape ``()``), float64 (a float32
            element is cast, scipy renormalizes); the stored quaternions
            (``x, y, z, w``, sign kept, bit for bit for float64), so
            ``SO3.from_scipy(g.to_scipy())`` has exactly ``g``'s parameters
            (float64; a float32 element comes back as float64).

        Raises
        ------
        ImportError
            scipy is not installed (``pip install liekit[scipy]``).
        """
        sst = _scipy_transform("SO3.to_scipy")
        if self._q.dtype == np.float64:  # unit to rounding: taken bit for bit
            return sst.Rotation(np.array(self._q), normalize=False, copy=False)
        return sst.Rotation.from_quat(self._q.astype(np.float64))

    def as_quat(
        self, canonical: bool = False, scalar_first: bool = False, out: _FloatArray | None = None
    ) -> _FloatArray:
        """Unit quaternions, shape ``(..., 4)``.

        Parameters
        ----------
        canonical : bool
            Pick the sign of ``±q`` with ``w > 0`` (for ``w = 0``, the first
            non-zero of ``x, y, z`` positive), as scipy does.
        scalar_first : bool
            Return ``[w, x, y, z]`` instead of ``[x, y, z, w]``.
        out : ndarray, optional
            A writeable array of shape ``(..., 4)`` and the element's dtype to
            fill (plain copy, canonical sign or reordering written straight
            into it); it is returned.
        """
        if out is not None:
            if (
                not isinstance(out, np.ndarray)
                or out.shape != self._q.shape
                or out.dtype != self._q.dtype
                or not out.flags.writeable
            ):
                raise ValueError(
                    f"out must be a writeable {self._q.dtype} array of shape {self._q.shape}"
                )
            q = _core.so3_canonical(self._q) if canonical else self._q
            np.copyto(out, q[..., _SCALAR_FIRST] if scalar_first else q)
            return out
        q = _core.so3_canonical(self._q) if canonical else self._q.copy()
        return q[..., _SCALAR_FIRST] if scalar_first else q

    def as_rotvec(self, degrees: bool = False, out: _FloatArray | None = None) -> _FloatArray:
        """Rotation vectors ``(..., 3)``; the same as :meth:`log` (radians), or
        degrees with ``degrees=True``; ``out`` as in :meth:`log`.

        Principal value (angle in ``[0, π]``), computed from the quaternion:
        ``θ = 2 atan2(‖v‖, |w|)``, ``ω = sign(w) θ v/‖v‖`` with a series for
        small ``‖v‖``. (The arccos of the trace of the tutorial '3D rotation and
        Lie group' (MathematicalRobotics), eqs. 12–14, loses accuracy near 0 and
        π and divides 0 by 0 at both ends.) At θ = π exactly either sign is
        correct; the stored quaternion's sign picks one.
        """
        v = _core.log(self._gid, self._q, out)
        return np.rad2deg(v, out=v) if degrees else v

    def as_mrp(self) -> _FloatArray:
        """Modified Rodrigues parameters ``(..., 3)``: ``p = s v / (1 + s w)``,
        ``s = sign(w)`` (``+1`` at ``w = 0``), so ``‖p‖ ≤ 1`` (angle in
        ``[0, π]``; ``‖p‖ = 1`` exactly at π). Shuster 1993, eqs. 250–251;
        kernel ``quat::to_mrp`` (the denominator is in ``[1, 2]``: no
        cancellation)."""
        return _core.so3_as_mrp(self._q)

    def as_axis_angle(
        self, degrees: bool = False
    ) -> tuple[_FloatArray, np.floating[Any] | _FloatArray]:
        """Unit axes ``(..., 3)`` and angles ``(...)`` in ``[0, π]``.

        ``u = sign(w) v/‖v‖``, ``θ = 2 atan2(‖v‖, |w|)``. The identity has no
        axis: ``[1, 0, 0]`` is returned with angle 0.
        """
        out = _core.so3_as_axis_angle(self._q)
        angle = out[..., 3]
        if degrees:
            angle = np.rad2deg(angle)
        return out[..., :3], scalar_or_array(angle)

    @overload
    def as_euler(
        self,
        seq: str,
        degrees: bool = False,
        return_gimbal_lock: Literal[False] = False,
        out: _FloatArray | None = None,
    ) -> _FloatArray: ...
    @overload
    def as_euler(
        self,
        seq: str,
        degrees: bool,
        return_gimbal_lock: Literal[True],
        out: _FloatArray | None = None,
    ) -> tuple[_FloatArray, np.bool_ | NDArray[np.bool_]]: ...
    @overload
    def as_euler(
        self,
        seq: str,
        degrees: bool = False,
        *,
        return_gimbal_lock: Literal[True],
        out: _FloatArray | None = None,
    ) -> tuple[_FloatArray, np.bool_ | NDArray[np.bool_]]: ...
    @overload
    def as_euler(
        self,
        seq: str,
        degrees: bool = False,
        return_gimbal_lock: bool = False,
        out: _FloatArray | None = None,
    ) -> _FloatArray | tuple[_FloatArray, np.bool_ | NDArray[np.bool_]]: ...
    def as_euler(
        self,
        seq: str,
        degrees: bool = False,
        return_gimbal_lock: bool = False,
        out: _FloatArray | None = None,
    ) -> _FloatArray | tuple[_FloatArray, np.bool_ | NDArray[np.bool_]]:
        """Euler angles ``(..., 3)`` in sequence order (scipy's conventions).

        Ranges: first and third angle in ``[−π, π]``; the middle one in
        ``[0, π]`` (proper sequences such as ``"zxz"``) or ``[−π/2, π/2]``
        (Tait–Bryan such as ``"xyz"``). Method: Bernardes & Viollet, PLoS ONE
        17(11), 2022, without scipy's "third angle = 0" window around gimbal
        lock: near lock the returned angles still rebuild the rotation to
        machine precision. At exact lock (only the sum or difference of the
        outer angles is defined) the third angle is 0.

        Parameters
        ----------
        seq : str
            Three axis letters, as in :meth:`from_euler` (``as_euler`` has no
            1- or 2-axis form, as scipy's: ``ValueError``).
        degrees : bool
        return_gimbal_lock : bool
            Also return a boolean mask ``(...)``: elements whose middle angle is
            within 1e-7 (float64; 1.4e-3 for float32) of lock, where the split
            between the first and third angle is ill-conditioned. Without it a
            :class:`GimbalLockWarning` is issued if any element is locked.
        out : ndarray, optional
            A C-contiguous, writeable ``(..., 3)`` array of the element's dtype
            to write the angles into (it is returned).
        """
        _check_seq(seq)
        angles, mask = _core.so3_as_euler(seq, self._q, out)
        if degrees:
            np.rad2deg(angles, out=angles)
        if return_gimbal_lock:
            return angles, scalar_or_array(mask)
        if mask.any():
            n = int(mask.sum())
            warnings.warn(
                f"as_euler({seq!r}): {n} element(s) at or near gimbal lock; the split between "
                "the first and third angle is not unique there (the angles still rebuild the "
                "rotation). Pass return_gimbal_lock=True to get the mask.",
                GimbalLockWarning,
                stacklevel=2,
            )
        return angles

    def magnitude(self, out: _FloatArray | None = None) -> np.floating[Any] | _FloatArray:
        """Rotation angles in ``[0, π]``, shape ``(...)`` (a NumPy scalar for one
        rotation): ``θ = 2 atan2(‖v‖, |w|)``; ``out``: an optional array to fill."""
        if out is not None:
            return _core.so3_magnitude(self._q, out)
        angles: np.floating[Any] | _FloatArray = scalar_or_array(_core.so3_magnitude(self._q))
        return angles
