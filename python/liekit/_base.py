"""The batch-of-group-elements machinery every group class shares.

A group class (``SO2``, ``SE2``, ``SO3``, ``SE3``) is a thin subclass of
:class:`LieGroup` that names its group in the compiled operation table
(``_core.GROUPS``) and adds its own constructors and conversions; everything
else — batch shape, indexing, broadcasting, dtype rules, ``repr`` — is written
once here, and the operations themselves live in the compiled base class
``_core.Element`` (``crates/liekit-py/src/element.rs``).

Data path of one call: the stored parameter array (always C-contiguous,
float32/float64, read-only) goes straight to a compiled kernel
``_core.<op>(gid, ...)``, which checks shapes, releases the GIL for large
batches, runs one fused loop and returns a fresh array. Only if the kernel
refuses an input (a list, an integer, unaligned or non-contiguous array, mixed
dtypes) is it converted and the call retried.
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any, Literal, SupportsIndex, TypeAlias, TypeVar, cast, overload

import numpy as np

from . import _align, _core, _mean, _random
from ._common import (
    as_float_array,
    check_dtype,
    check_finite,
    freeze,
    index_with_tail,
    make_rng,
    normalize_shape,
    result_dtype,
    scalar_or_array,
)

if TYPE_CHECKING:
    from types import EllipsisType

    from numpy.typing import ArrayLike, DTypeLike, NDArray
    from typing_extensions import Never, Self

    from ._mean import MeanInfo
    from ._so2 import SO2
    from ._so3 import SO3

    #: Float arrays (float32 or float64), what every operation returns.
    _FloatArray: TypeAlias = NDArray[np.floating[Any]]
    #: A batch shape: an int or a sequence of ints.
    _ShapeLike: TypeAlias = SupportsIndex | Sequence[SupportsIndex]
    #: What ``rng=`` accepts (see ``_common.make_rng``).
    _RngLike: TypeAlias = (
        np.random.Generator | int | np.integer[Any] | np.random.SeedSequence | None
    )
    _Key: TypeAlias = (
        SupportsIndex
        | slice
        | EllipsisType
        | None
        | NDArray[np.integer[Any] | np.bool_]
        | Sequence[int]
        | Sequence[bool]
    )
    #: A batch index, as for NumPy arrays (over the batch axes only).
    _IndexLike: TypeAlias = _Key | tuple[_Key, ...]
    _Side: TypeAlias = Literal["right", "left"]

_T = TypeVar("_T")


def call(fn: Callable[..., _T], name: str, *arrays: Any) -> _T:
    """Calls a core kernel, coercing the inputs only if the core refuses them.

    The core raises ``TypeError`` for anything but C-contiguous, aligned
    float32/float64 arrays of one dtype; then the inputs are converted
    (integers to float64, mixed float types promoted as NumPy does) and the
    call is repeated, outside the ``except`` block so an error of the retry is
    not chained to the refusal.
    """
    try:
        return fn(*arrays)
    except TypeError:
        pass
    return fn(*_coerce(name, arrays))


def call_gid(fn: Callable[..., _T], gid: int, name: str, *arrays: Any) -> _T:
    """:func:`call` of a table operation ``fn(gid, *arrays)`` (no wrapper
    function in between: one Python frame less per call)."""
    try:
        return fn(gid, *arrays)
    except TypeError:
        pass
    return fn(gid, *_coerce(name, arrays))


def _coerce(name: str, arrays: Sequence[Any]) -> list[np.ndarray]:
    arrs = [as_float_array(a, name) for a in arrays]
    dt = result_dtype(*[a.dtype for a in arrs])
    return [a.astype(dt, copy=False) for a in arrs]


#: What the second argument of an operation is called in coercion errors.
_ARG_NAMES = {"act": "points", "act_jac": "points", "plus": "tangent vectors"}


def _coerced(op: str, gid: int, *arrays: Any, **kwargs: Any) -> Any:
    """The one generic fallback of the compiled methods of ``_core.Element``:
    ``_core.<op>(gid, *arrays, **kwargs)`` with every array coerced (see
    :func:`call`). Reached only when the kernel refused its inputs."""
    name = _ARG_NAMES.get(op.removesuffix("_jac"), "tangent vectors")
    arrs = _coerce(name, arrays)
    # parameter arrays promoted to another dtype are renormalized (a float32
    # quaternion has norm 1 ± 6e-8, not 1 to float64 rounding)
    for i in _PARAM_ARGS.get(op, ()):
        if arrays[i] is not None and np.asarray(arrays[i]).dtype != arrs[i].dtype:
            arrs[i] = _core.from_params(gid, arrs[i])
    return getattr(_core, op)(gid, *arrs, **kwargs)


#: The positions of the parameter arrays among an operation's arrays, read
#: from the operation table's signatures (`x`, `a`, `b` name parameters).
_PARAM_ARGS = {
    name: tuple(i for i, arg in enumerate(sig.split(", ")[1:]) if arg in ("x", "a", "b"))
    for name, sig in _core.OPERATIONS
}


_G = TypeVar("_G", bound=_core.Element)

#: ``wrap(cls, params)``: a ``cls`` holding the frozen ``params`` (which must
#: satisfy the class invariant).
wrap = _core.wrap


def _rebuild(cls: type[_G], params: ArrayLike) -> _G:
    return wrap(cls, freeze(np.array(params, order="C")))


def _scipy_transform(what: str) -> Any:
    """``scipy.spatial.transform``, imported on first use by the scipy
    conversions (``to_scipy``); scipy is an optional extra of liekit."""
    try:
        sst = importlib.import_module("scipy.spatial.transform")
    except ImportError as e:
        raise ImportError(
            f"{what} needs scipy, an optional dependency of liekit: "
            "pip install liekit[scipy] (or pip install scipy)"
        ) from e
    return sst


def _is_scipy(obj: object, name: str) -> bool:
    """Whether ``obj`` is a ``scipy.spatial.transform.<name>`` (without
    importing scipy: a scipy object exists only if scipy is imported)."""
    t = type(obj)
    return t.__name__ == name and t.__module__.startswith("scipy.spatial.transform")


class LieGroup(_core.Element):
    """Base class of the group classes: a batch of elements of any shape.

    A subclass names its group (``class SO3(LieGroup, group="SO3")``); the
    group id and sizes (``dof``, ``param_dim``, ``point_dim``, ``matrix_dim``)
    are read from the compiled module (``_core.GROUPS``), where the Rust core
    defines them.

    The compiled base ``_core.Element`` holds the parameters (``_q``) and
    implements the operations: ``a @ b``, :meth:`compose`, :meth:`between`,
    :meth:`minus`, :meth:`plus`, :meth:`inverse`, :meth:`log`, :meth:`exp`,
    :meth:`act`, :meth:`as_matrix` and :meth:`adjoint`, for one element
    (float64 or float32) without Python code, for batches through the core's
    batch kernels, with ``jacobians=True`` through the core's fused
    Jacobian kernels (identity Jacobians are one shared read-only view).
    Only input that needs coercion comes back to Python (:func:`_coerced`).
    Their docstrings are the doc comments of
    ``crates/liekit-py/src/element.rs``; ``inv`` and ``apply`` are the same
    methods as ``inverse`` and ``act``.

    Every operation broadcasts batch shapes with NumPy's rules; mixed
    float32/float64 operands are promoted to float64 first.
    """

    __slots__ = ()
    #: Group id the compiled base dispatches on (an index of ``_core.GROUPS``).
    _gid: int
    # NumPy defers binary operators to us (so `ndarray @ G` reaches __rmatmul__).
    __array_ufunc__ = None

    #: Degrees of freedom (tangent dimension).
    dof: int
    #: Size of the matrix representation.
    matrix_dim: int
    #: Dimension of the points the group acts on.
    point_dim: int
    #: Number of stored parameters per element.
    param_dim: int
    _identity_params: tuple[float, ...]
    _param_name = "parameters"
    _tangent_name = "tangent vectors"

    def __init_subclass__(cls, group: str | None = None, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if group is not None:
            info = _core.GROUPS[group]
            cls._gid = info["gid"]
            cls.dof = info["dof"]
            cls.param_dim = info["param_dim"]
            cls.point_dim = info["point_dim"]
            cls.matrix_dim = info["matrix_dim"]

    def __init__(self, params: ArrayLike) -> None:
        self._q = type(self).from_params(params)._q

    def __reduce__(self) -> tuple[Any, ...]:
        # the parameters are rebuilt read-only; a subclass's instance
        # attributes (its ``__dict__``, if it has one) travel as the state
        state = getattr(self, "__dict__", None)
        if state:
            return (_rebuild, (type(self), np.asarray(self._q)), state)
        return (_rebuild, (type(self), np.asarray(self._q)))

    # ------------------------------------------------------------ equality
    # ``==`` is elementwise exact equality of group elements (NumPy-like): a
    # bool array of the broadcast batch shape (``np.bool_`` for one element).
    # For SO3 and SE3, ``q`` and ``−q`` are the same rotation and compare
    # equal. Elements are mutable (``__setitem__``) and ``==`` is elementwise,
    # so they are unhashable, like NumPy arrays. See docs/scipy.md ("Interop").

    __hash__ = None  # type: ignore[assignment]

    def _equal(self, other: object) -> Any:
        if not isinstance(other, LieGroup) or other._gid != self._gid:
            return NotImplemented
        a, b = self._q, other._q
        try:
            np.broadcast_shapes(a.shape[:-1], b.shape[:-1])
        except ValueError:
            raise ValueError(
                f"batch shapes {a.shape[:-1]} and {b.shape[:-1]} do not broadcast together"
            ) from None
        eq = (a == b).all(axis=-1)
        if self.point_dim == 3:  # SO3, SE3: [x, y, z, w, ...]; q ≡ −q
            neg = (a[..., :4] == -b[..., :4]).all(axis=-1)
            if a.shape[-1] > 4:
                neg &= (a[..., 4:] == b[..., 4:]).all(axis=-1)
            eq = eq | neg
        return eq[()] if isinstance(eq, np.ndarray) and eq.ndim == 0 else eq

    def __eq__(self, other: object) -> Any:
        """Elementwise exact equality (``q`` and ``−q`` equal for SO3 and SE3):
        ``np.bool_`` for one element, a bool array for a batch (broadcast);
        ``NotImplemented`` for an element of another group or a non-element."""
        return self._equal(other)

    def __ne__(self, other: object) -> Any:
        """The negation of :meth:`__eq__`, elementwise."""
        eq = self._equal(other)
        return eq if eq is NotImplemented else ~eq

    # ------------------------------------------------------------ constructors

    @classmethod
    def identity(cls, shape: _ShapeLike = (), dtype: DTypeLike = np.float64) -> Self:
        """The identity element, repeated over ``shape`` (int or tuple)."""
        shape = normalize_shape(shape)
        p = np.empty(shape + (cls.param_dim,), dtype=check_dtype(dtype))
        p[...] = cls._identity_params
        return wrap(cls, freeze(p))

    @classmethod
    def from_params(cls, params: ArrayLike) -> Self:
        """Elements from stored parameters ``(..., param_dim)``; the rotation part
        is normalized (any finite non-zero scale, norms beyond the float maximum
        included); NaN/inf or zero-norm raise, naming the first bad index."""
        r = _core.from_params_one(cls, params)
        if r is not None:
            return r
        gid = cls._gid
        return wrap(cls, call_gid(_core.from_params, gid, cls._param_name, params))

    @classmethod
    def from_matrix(cls, matrix: ArrayLike, assume_valid: bool = False) -> Self:
        """Elements from ``(..., n, n)`` matrices, validated and projected.

        The rotation block must be finite, have ``det > 0`` and
        ``max |RᵀR − I| ≤ 0.1``; it is projected onto the nearest rotation
        (Frobenius norm). For homogeneous matrices the last row must be
        ``[0, …, 0, 1]`` (to 16 eps). ``assume_valid=True`` skips the checks.
        Errors name the index of the first bad matrix.
        """
        gid = cls._gid
        return wrap(
            cls, call(lambda m: _core.from_matrix(gid, m, assume_valid), "matrices", matrix)
        )

    @classmethod
    def concatenate(cls, elements: Iterable[Self], axis: int = 0) -> Self:
        """Joins batches along an existing batch axis (as ``np.concatenate``).
        Mixed float32/float64 batches give float64, the float32 elements
        renormalized after the cast."""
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
        p = np.concatenate([r.astype(dt)._q for r in elements], axis=axis % nd)
        return wrap(cls, freeze(p))

    # ------------------------------- means and random elements (_mean, _random)

    @overload
    @classmethod
    def mean(
        cls,
        elements: Self,
        weights: ArrayLike | None = None,
        axis: int | tuple[int, ...] | None = None,
        method: Literal["chordal", "geodesic"] = "chordal",
        *,
        tol: float | None = None,
        max_iterations: int = 100,
        return_info: Literal[False] = False,
    ) -> Self: ...
    @overload
    @classmethod
    def mean(
        cls,
        elements: Self,
        weights: ArrayLike | None = None,
        axis: int | tuple[int, ...] | None = None,
        method: Literal["chordal", "geodesic"] = "chordal",
        *,
        tol: float | None = None,
        max_iterations: int = 100,
        return_info: Literal[True],
    ) -> tuple[Self, MeanInfo]: ...

    @classmethod
    def mean(
        cls,
        elements: Self,
        weights: ArrayLike | None = None,
        axis: int | tuple[int, ...] | None = None,
        method: Literal["chordal", "geodesic"] = "chordal",
        *,
        tol: float | None = None,
        max_iterations: int = 100,
        return_info: bool = False,
    ) -> Self | tuple[Self, MeanInfo]:
        """The weighted mean of a batch of elements, over some or all batch axes.

        ``method="chordal"`` (the default, for every group) is the chordal L2
        mean, the element minimizing ``Σ wᵢ ‖M − Mᵢ‖²_F`` over the group's
        matrices (Hartley et al. 2013, "Rotation averaging", IJCV 103, §5.3):

        * SO3: the unit quaternion of the largest eigenvalue of
          ``K = Σ wᵢ qᵢ qᵢᵀ`` (Markley et al. 2007, "Averaging quaternions",
          J. Guid. Control Dyn. 30(4), eq. 13), scipy's ``Rotation.mean``;
          returned with ``w ≥ 0``. When K's two largest eigenvalues are (nearly)
          equal the mean is not (well) determined.
        * SO2: ``Σ wᵢ [cos θᵢ, sin θᵢ]`` normalized (undefined when it is zero).
        * SE2, SE3: the chordal mean of the rotations and the weighted average
          ``Σ wᵢ tᵢ / Σ wᵢ`` of the translations (the Frobenius distance of
          homogeneous matrices splits into the two); left-invariant.

        ``method="geodesic"`` is the geodesic (Karcher) mean, the fixed point
        of the Gauss–Newton iteration ``X ← X ∘ Exp(δ)``,
        ``δ = Σ wᵢ Log(X⁻¹ ∘ Xᵢ) / Σ wᵢ``, from the chordal mean (Karcher 1977;
        Manton 2004, "A globally convergent numerical algorithm for computing
        the centre of mass on compact Lie groups", Alg. 1; for SE(n) the
        bi-invariant exponential barycentre, Pennec & Arsigny 2013, eq. 5).
        It stops when ``‖δ‖ ≤ tol · (1 + ‖Log X‖ + r)``, ``r`` the RMS of
        ``‖Log(X⁻¹ Xᵢ)‖`` (so the tolerance is relative to the size of the
        translations), or after ``max_iterations`` steps (a ``RuntimeWarning``,
        unless ``return_info``). It is invariant: ``mean(g ∘ Xᵢ) = g ∘ mean(Xᵢ)``
        and ``mean(Xᵢ ∘ g) = mean(Xᵢ) ∘ g``.

        The sums are accumulated in float64 (also for float32 input) by
        pairwise summation, in parallel for large batches (the result does not
        depend on the number of threads); K's eigenvector is found by Jacobi
        rotations, accurate to rounding (``docs/accuracy.md``).

        Parameters
        ----------
        elements : same class as the caller
            The batch to average, any batch shape.
        weights : array_like, optional
            Non-negative weights broadcastable to the batch shape (default:
            equal). Integers are read as float64.
        axis : None, int or tuple of int
            The batch axes to average over (default: all, giving one element);
            the other axes are kept, as NumPy's reductions.
        method : {"chordal", "geodesic"}
        tol : float, optional
            Geodesic only: the relative step tolerance (default 1e-12 for
            float64, 1e-6 for float32).
        max_iterations : int
            Geodesic only: at most this many steps (default 100).
        return_info : bool
            Also return a :class:`liekit.MeanInfo` (``iterations``,
            ``step``: the norm of the last step, ``converged``).

        Returns
        -------
        mean : same class
            Batch shape: the kept axes; dtype: the elements'.
        info : MeanInfo
            Only with ``return_info=True``.

        Raises
        ------
        ValueError
            Empty input, negative or non-finite weights, weights summing to
            zero (naming the index of the mean), weights that do not
            broadcast, an axis out of range, an unknown method, SO(2)/SE(2)
            chordal means that are undefined.
        TypeError
            ``elements`` of another class, an axis that is not an int.

        Examples
        --------
        >>> import numpy as np, liekit
        >>> r = liekit.SO3.rz([0.1, 0.2, 0.3])
        >>> float(np.round(liekit.SO3.mean(r).magnitude(), 12))
        0.2
        >>> m, info = liekit.SO3.mean(r, [1, 1, 2], method="geodesic", return_info=True)
        >>> float(np.round(m.as_rotvec()[2], 12)), bool(info.converged)
        (0.225, True)
        """
        return cast(
            "Self | tuple[Self, MeanInfo]",
            _mean.mean(cls, elements, weights, axis, method, tol, max_iterations, return_info),
        )

    @classmethod
    def random_near(
        cls,
        g: Self,
        sigma: ArrayLike,
        shape: _ShapeLike | None = None,
        rng: _RngLike = None,
    ) -> Self:
        """Random elements ``g ∘ Exp(ε)``, ``ε ~ N(0, Σ)``: a concentrated
        Gaussian in the right tangent space at ``g``.

        ``ε`` is in the group's tangent order (SE3: ``[ρ, φ]``, translation
        first). ``ε = L z`` with ``z ~ N(0, I)`` and ``L Lᵀ = Σ`` (Barfoot &
        Furgale 2014, "Associating uncertainty with three-dimensional poses
        for use in estimation problems", IEEE T-RO 30(3), eq. 17 with the
        perturbation on the right; Solà et al. 2018, "A micro Lie theory",
        §VII). ``Log(g⁻¹ X)`` then has covariance ``Σ`` (exactly while the
        angles of ``ε`` stay below π).

        Parameters
        ----------
        g : same class as the caller
            The centre(s); broadcast against ``shape``.
        sigma : float, array_like (dof,) or (dof, dof)
            A standard deviation (``Σ = σ² I``), one per tangent axis
            (``Σ = diag(σ²)``) or a covariance matrix (symmetric positive
            semi-definite: its Cholesky factor, or for a singular one its
            eigen-decomposition, so the noise stays in its range).
        shape : int or tuple of int, optional
            The batch shape of the result (default ``g.shape``); ``g.shape``
            must broadcast to it.
        rng : numpy.random.Generator, int seed or None

        Returns
        -------
        same class
            Batch shape ``shape``, the dtype of ``g`` (the noise is drawn in
            float64 and rounded).

        Raises
        ------
        ValueError
            sigma of another shape, with NaN/inf or negative entries, a
            covariance that is not symmetric or not positive semi-definite, a
            shape ``g`` does not broadcast to.
        TypeError
            ``g`` of another class, an invalid ``rng`` or ``shape``.

        Examples
        --------
        >>> import numpy as np, liekit
        >>> g = liekit.SE3.from_translation([1.0, 2.0, 3.0])
        >>> x = liekit.SE3.random_near(g, [0.1, 0.1, 0.1, 0.01, 0.01, 0.01], 1000, rng=0)
        >>> np.round(g.between(x).log().std(axis=0), 1)
        array([0.1, 0.1, 0.1, 0. , 0. , 0. ])
        """
        return cast("Self", _random.random_near(cls, g, sigma, shape, rng))

    # ---------------------------------------------------------------- outputs

    @property
    def params(self) -> _FloatArray:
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
    def dtype(self) -> np.dtype[np.floating[Any]]:
        """float64 or float32."""
        return self._q.dtype

    # ------------------------------------------------------------- operations

    if TYPE_CHECKING:
        # the aliases below, spelled out for type checkers (the compiled
        # methods' signatures, with ``Self`` bound to the caller's class)
        @overload
        def inv(self, jacobians: Literal[False] = False) -> Self: ...
        @overload
        def inv(self, jacobians: Literal[True]) -> tuple[Self, _FloatArray]: ...
        @overload
        def inv(self, jacobians: bool) -> Self | tuple[Self, _FloatArray]: ...
        def inv(self, jacobians: bool = False) -> Self | tuple[Self, _FloatArray]:
            """Alias of :meth:`inverse`."""
            return self.inverse(jacobians)

        @overload
        def apply(
            self,
            points: ArrayLike,
            jacobians: Literal[False] = False,
            out: _FloatArray | None = None,
        ) -> _FloatArray: ...
        @overload
        def apply(
            self, points: ArrayLike, jacobians: Literal[True], out: None = None
        ) -> tuple[_FloatArray, _FloatArray, _FloatArray]: ...
        @overload
        def apply(
            self, points: ArrayLike, jacobians: bool, out: None = None
        ) -> _FloatArray | tuple[_FloatArray, _FloatArray, _FloatArray]: ...
        def apply(
            self, points: ArrayLike, jacobians: bool = False, out: _FloatArray | None = None
        ) -> _FloatArray | tuple[_FloatArray, _FloatArray, _FloatArray]:
            """Alias of :meth:`act`."""
            if jacobians:
                return self.act(points, True)
            return self.act(points, False, out)

        # '*' is not an operation of the groups: type checkers report it.
        def __mul__(self, other: Never) -> Never: ...
        def __rmul__(self, other: Never) -> Never: ...
    else:
        #: Alias of :meth:`inverse`.
        inv = _core.Element.inverse
        #: Alias of :meth:`act`.
        apply = _core.Element.act

        def __mul__(self, other):
            raise TypeError(
                f"'*' is not defined for {type(self).__name__}: compose elements with "
                "'a @ b' (or a.compose(b)); transform points with a.act(points)"
            )

        __rmul__ = __mul__

        # ``array @ G`` is answered by the compiled ``__rmatmul__`` (a Python
        # one here would replace the compiled ``@`` slot by a slower generic one)

    @classmethod
    def ad(cls, tangent: ArrayLike) -> _FloatArray:
        """The small adjoint ``ad(τ)`` ``(..., dof, dof)``: ``ad(a) @ b`` is the Lie
        bracket ``[a, b]``. SO3: ``[ω]×``; SE3: ``[[[φ]×, [ρ]×], [0, [φ]×]]``."""
        gid = cls._gid
        return call_gid(_core.ad, gid, "tangent vectors", tangent)

    @classmethod
    def right_jacobian(cls, tangent: ArrayLike) -> _FloatArray:
        """The right Jacobian ``J_r(τ)`` ``(..., dof, dof)``:
        ``Exp(τ + δ) ≈ Exp(τ) ∘ Exp(J_r(τ) δ)``. SO3 (Solà et al. eq. 143):
        ``I − (1 − cos θ)/θ² [τ]× + (θ − sin θ)/θ³ [τ]×²``, coefficients exact to
        rounding at every θ (series where the closed forms cancel)."""
        gid = cls._gid
        return call_gid(_core.right_jacobian, gid, "tangent vectors", tangent)

    @classmethod
    def left_jacobian(cls, tangent: ArrayLike) -> _FloatArray:
        """The left Jacobian ``J_l(τ) = J_r(−τ)``:
        ``Exp(τ + δ) ≈ Exp(J_l(τ) δ) ∘ Exp(τ)`` (SE3's ``V`` for SO3)."""
        gid = cls._gid
        return call_gid(_core.left_jacobian, gid, "tangent vectors", tangent)

    @classmethod
    def right_jacobian_inv(cls, tangent: ArrayLike) -> _FloatArray:
        """The inverse right Jacobian ``J_r⁻¹(τ)``: ``Log(Exp(τ) Exp(δ)) ≈ τ + J_r⁻¹ δ``.
        SO3 (eq. 144): ``I + ½[τ]× + (1 − (θ/2)cot(θ/2))/θ² [τ]×²``. Finite for every
        rotation angle θ < 2π (so for every principal log); at θ = 2π, where
        ``J_r`` is singular, the entries are huge or infinite, never NaN."""
        gid = cls._gid
        return call_gid(_core.right_jacobian_inv, gid, "tangent vectors", tangent)

    @classmethod
    def left_jacobian_inv(cls, tangent: ArrayLike) -> _FloatArray:
        """The inverse left Jacobian ``J_l⁻¹(τ) = J_r⁻¹(−τ)``."""
        gid = cls._gid
        return call_gid(_core.left_jacobian_inv, gid, "tangent vectors", tangent)

    # ------------------------------------------- interpolation and distances

    @classmethod
    def interpolate(cls, a: Self, b: Self, t: ArrayLike) -> Self:
        """Geodesic interpolation ``a ∘ Exp(t · Log(a⁻¹ ∘ b))`` (slerp for SO3).

        The right ``⊕``/``⊖`` form ``a ⊕ t (b ⊖ a)`` of Solà et al., "A micro
        Lie theory for state estimation in robotics" (2018), eqs. 25–26; for
        SO3 Shoemake's ``slerp(q₁, q₂; t) = q₁ (q₁⁻¹ q₂)ᵗ`` ("Animating
        rotation with quaternion curves", SIGGRAPH 1985, Sec. 3). Computed in
        the core (``LieGroup::interpolate``, ``crates/liekit/src/lie.rs``).

        Parameters
        ----------
        a, b : G
            Elements of the same group class, of any batch shapes that
            broadcast together (float32 with float64 gives float64).
        t : array_like, shape (...)
            Interpolation parameters, broadcast against the batch shapes of
            ``a`` and ``b``; converted to the elements' dtype (float32
            elements stay float32). ``t = 0`` gives ``a`` bit for bit,
            ``t = 1`` gives ``b`` bit for bit (possibly as the other
            quaternion sign for SO3 and SE3: the path's parameters are
            continuous in ``t``); ``t ≤ ½`` steps from ``a``, ``t > ½`` from
            ``b`` (``b ∘ Exp((t − 1) δ)``), so both ends are accurate;
            ``t`` outside ``[0, 1]`` extrapolates along the same geodesic
            (``t = 2`` is ``b ∘ (a⁻¹ ∘ b)``).

        Returns
        -------
        G
            Shape ``broadcast(a.shape, b.shape, t.shape)``.

        Raises
        ------
        TypeError
            ``a`` or ``b`` is not an element of this class, or they are of
            different classes; ``t`` is not real numbers.
        ValueError
            NaN or infinite ``t`` (naming the first bad index); batch
            shapes that do not broadcast.

        Notes
        -----
        The path is the shortest geodesic: the principal ``Log`` has its
        rotation angle in ``[0, π]`` (for SO3 the sign of the relative
        quaternion ``a⁻¹ b`` with non-negative scalar part). At an angle of
        exactly π both directions are equally short; the stored sign of
        ``a⁻¹ b`` picks one. For SE(n) the rotation and the translation move
        together along the screw motion of ``Log(a⁻¹ b)``, not separately.

        Examples
        --------
        >>> import numpy as np, liekit
        >>> a, b = liekit.SO3.identity(), liekit.SO3.rz(np.pi / 2)
        >>> m = liekit.SO3.interpolate(a, b, [0.0, 0.5, 1.0])
        >>> np.round(np.degrees(m.magnitude()), 9)
        array([ 0., 45., 90.])
        """
        if not isinstance(a, cls) or type(b) is not type(a):
            raise TypeError(
                f"interpolate: a and b must be elements of one group class ({cls.__name__}), "
                f"got {type(a).__name__} and {type(b).__name__}"
            )
        g = type(a)
        qa, qb = a._q, b._q
        if qa.dtype != qb.dtype:
            dt = result_dtype(qa.dtype, qb.dtype)
            qa, qb = a.astype(dt)._q, b.astype(dt)._q
        if type(t) is float and qa.dtype == np.float64:  # one number, no validation pass
            tt = np.array(t)
        elif isinstance(t, np.ndarray) and t.dtype == qa.dtype:
            tt = t
        else:
            tt = as_float_array(t, "t")
            if tt.dtype != qa.dtype:
                with np.errstate(over="ignore"):
                    tt = tt.astype(qa.dtype)
        try:
            return wrap(g, _core.interpolate(g._gid, qa, qb, tt))
        except TypeError:  # a non-contiguous or unaligned t
            pass
        return wrap(g, _core.interpolate(g._gid, qa, qb, np.ascontiguousarray(tt)))

    def angle_to(self, other: Self) -> np.floating[Any] | _FloatArray:
        """The geodesic angle between the rotation parts, in ``[0, π]``.

        The rotation angle of ``self⁻¹ ∘ other`` (for SE(n) of its rotation
        part ``R_selfᵀ R_other``): SO3 and SE3 ``θ = 2 atan2(‖v‖, |w|)`` of
        the relative quaternion ``[v, w]``, SO2 and SE2 ``|atan2(s, c)|`` of
        the relative ``[c, s]``; both are accurate to rounding at tiny angles
        (no ``arccos`` of a dot product, whose error at angle θ is about
        ``eps/θ``). This is the Riemannian distance of the bi-invariant
        metric on SO(n), the angular distance ``d∠(R, S) = ‖Log(Rᵀ S)‖`` of
        Hartley et al., "Rotation averaging" (IJCV 2013), and for SO3 the
        metric ``Φ₆ = ‖log(R Sᵀ)‖`` of Huynh, "Metrics for 3D rotations"
        (JMIV 2009).

        Parameters
        ----------
        other : G
            Elements of the same class, batch shape broadcastable with
            ``self``'s.

        Returns
        -------
        numpy scalar or ndarray, shape ``broadcast(self.shape, other.shape)``
            A NumPy scalar for one element, else an array; the dtype of
            ``self⁻¹ ∘ other`` (float32 for float32 operands).

        Examples
        --------
        >>> import numpy as np, liekit
        >>> a = liekit.SO3.rx(0.25)
        >>> round(float(a.angle_to(liekit.SO3.rx(1.0))), 12)
        0.75
        """
        q = self.between(other)._q
        if self.point_dim == 2:  # [c, s, ...]: SO2, SE2
            ang = np.abs(np.arctan2(q[..., 1], q[..., 0]))
        else:  # [x, y, z, w, ...]: SO3, SE3
            ang = _core.so3_magnitude(q if q.shape[-1] == 4 else np.ascontiguousarray(q[..., :4]))
        out: np.floating[Any] | _FloatArray = scalar_or_array(ang)
        return out

    def isclose(self, other: Self, atol: float | None = None) -> np.bool_ | NDArray[np.bool_]:
        """Whether ``‖Log(self⁻¹ ∘ other)‖ ≤ atol`` for each element.

        Default ``atol``: 1e-9 for float64, 1e-4 for float32. For SE(n) the
        tangent mixes translation (in the input's units) and rotation (radians).
        Returns a bool array of the broadcast shape (a NumPy bool for one element).
        """
        if atol is None:
            both32 = self.dtype == np.float32 and getattr(other, "dtype", None) == np.float32
            atol = 1e-4 if both32 else 1e-9
        d = np.linalg.norm(self.between(other).log(), axis=-1)
        close: np.bool_ | NDArray[np.bool_] = d <= atol
        return close

    @classmethod
    def hat(cls, tangent: ArrayLike) -> _FloatArray:
        """Lie algebra matrices ``(..., n, n)`` of tangent vectors ``(..., dof)``
        (NaN or infinite entries raise, as for every function of tangents)."""
        gid = cls._gid
        return call_gid(_core.hat, gid, "vectors", tangent)

    @classmethod
    def vee(cls, matrix: ArrayLike) -> _FloatArray:
        """Tangent vectors ``(..., dof)`` of ``(..., n, n)`` Lie algebra matrices,
        the inverse of :meth:`hat` (for non-algebra input, of its algebra part);
        NaN or infinite entries raise."""
        gid = cls._gid
        return call_gid(_core.vee, gid, "matrices", matrix)

    # --------------------------------------------------------- batch handling

    def __len__(self) -> int:
        if self._q.ndim == 1:
            raise TypeError(f"len() of a single {type(self).__name__} (shape ()) is undefined")
        n: int = self._q.shape[0]
        return n

    def __bool__(self) -> bool:
        return True

    def __iter__(self) -> Iterator[Self]:
        if self._q.ndim == 1:
            raise TypeError(f"iteration over a single {type(self).__name__} (shape ())")
        for i in range(self._q.shape[0]):
            yield self[i]

    def __getitem__(self, idx: _IndexLike) -> Self:
        if self._q.ndim == 1:
            raise TypeError(f"a single {type(self).__name__} (shape ()) cannot be indexed")
        p = np.ascontiguousarray(self._q[index_with_tail(idx, 1)])
        if p.flags.writeable:
            freeze(p)
        return wrap(type(self), p)

    def __setitem__(self, idx: _IndexLike, value: Self) -> None:
        if not isinstance(value, type(self)):
            raise TypeError(
                f"can only assign {type(self).__name__} values, got {type(value).__name__}"
            )
        if self._q.ndim == 1:
            raise TypeError(f"a single {type(self).__name__} (shape ()) cannot be indexed")
        p = self._q.copy()
        # a value of the other dtype is converted (renormalized; an overflowing
        # cast raises) before it is stored
        p[index_with_tail(idx, 1)] = value.astype(p.dtype)._q
        self._q = freeze(p)

    def reshape(self, *shape: _ShapeLike) -> Self:
        """The same elements with a new batch shape (``-1`` allowed)."""
        if len(shape) == 1 and not isinstance(shape[0], (int, np.integer)):
            shape = tuple(cast("Sequence[SupportsIndex]", shape[0]))
        dims = cast("tuple[SupportsIndex, ...]", tuple(shape))
        return wrap(type(self), self._q.reshape(dims + (self.param_dim,)))

    def astype(self, dtype: DTypeLike) -> Self:
        """A copy in ``dtype`` (float32 or float64), renormalized after rounding;
        a value that overflows the new dtype raises ``ValueError``."""
        dt = check_dtype(dtype)
        if dt == self._q.dtype:
            return self
        with np.errstate(over="ignore"):
            p = self._q.astype(dt)
        check_finite(p, f"parameter (overflows {dt.name} when cast)", 1)
        return wrap(type(self), _core.from_params(self._gid, p))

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
    _rotation: type[SO2] | type[SO3]

    @classmethod
    def _from_parts(
        cls, rotation: SO2 | SO3, translation: ArrayLike, dtype: DTypeLike | None = None
    ) -> Self:
        """Elements from a rotation batch (of ``cls._rotation``) and translations
        ``(..., n)``, broadcast together, in ``dtype`` (default: NumPy's
        promotion of both). The rotation is converted with :meth:`astype`
        (renormalized); non-finite translations, also after the cast, raise
        naming the index."""
        n = cls.point_dim
        t = as_float_array(translation, "translations")
        if t.ndim == 0 or t.shape[-1] != n:
            raise ValueError(f"translations must have shape (..., {n}), got {t.shape}")
        check_finite(t, "translation", 1)
        dt = result_dtype(rotation.dtype, t.dtype) if dtype is None else check_dtype(dtype)
        rot_params = rotation.astype(dt)._q
        if t.dtype != dt:
            with np.errstate(over="ignore"):
                t = t.astype(dt)
            check_finite(t, f"translation (as {dt})", 1)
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

    # ``rotation: Any`` here; SE2 and SE3 declare their SO(n) class for type checkers
    @classmethod
    def from_rotation_translation(cls, rotation: Any, translation: ArrayLike) -> Self:
        """Motions from a rotation batch (of the matching SO(n) class) and
        translations ``(..., n)``, broadcast together: ``p ↦ R p + t``."""
        if not isinstance(rotation, cls._rotation):
            raise TypeError(
                f"rotation must be an {cls._rotation.__name__}, got {type(rotation).__name__}"
            )
        return cls._from_parts(rotation, translation)

    @classmethod
    def from_translation(cls, translation: ArrayLike) -> Self:
        """Pure translations ``(..., n)``, in the translations' dtype."""
        t = as_float_array(translation, "translations")
        return cls._from_parts(cls._rotation.identity(dtype=t.dtype), t)

    def rotation(self) -> SO2 | SO3:
        """The rotation part, of the matching SO(n) class and the same shape."""
        k = self._rotation.param_dim
        return wrap(self._rotation, freeze(np.ascontiguousarray(self._q[..., :k])))

    def translation(self) -> _FloatArray:
        """The translation part, shape ``(..., n)``."""
        return self._q[..., self._rotation.param_dim :].copy()

    def rotation_distance(self, other: Self) -> np.floating[Any] | _FloatArray:
        """The angle ``∈ [0, π]`` of the relative rotation ``R_selfᵀ R_other``:
        the same as :meth:`angle_to` (see there for the formula and its
        accuracy); the rotation half of a motion's distance, in radians."""
        return self.angle_to(other)

    def translation_distance(self, other: Self) -> np.floating[Any] | _FloatArray:
        """The distance ``‖t_other − t_self‖`` of the positions, broadcast.

        The Euclidean norm of the difference of the translations (computed
        with ``hypot``, so it neither overflows nor underflows before the
        result does), in the translations' units; a NumPy scalar for one
        element, else an array of ``broadcast(self.shape, other.shape)``.

        This is the distance between the two frames' origins, which does not
        depend on the rotations. It is not the translation part ``ρ`` of
        ``Log(self⁻¹ ∘ other)``: that ``ρ = V(φ)⁻¹ R_selfᵀ (t_other − t_self)``
        is the translational velocity of the constant-twist (screw) motion
        from ``self`` to ``other``, measured in ``self``'s frame; its norm
        equals this distance only when the relative rotation is the identity.
        """
        if type(other) is not type(self):
            raise TypeError(
                f"translation_distance expects a {type(self).__name__}, got {type(other).__name__}"
            )
        k = self._rotation.param_dim
        ta, tb = self._q[..., k:], other._q[..., k:]
        try:
            np.broadcast_shapes(ta.shape, tb.shape)
        except ValueError:
            raise ValueError(
                f"batch shapes {self.shape} and {other.shape} do not broadcast together"
            ) from None
        with np.errstate(over="ignore"):
            d = tb - ta
        r = np.hypot(d[..., 0], d[..., 1])
        if d.shape[-1] == 3:
            r = np.hypot(r, d[..., 2])
        out: np.floating[Any] | _FloatArray = scalar_or_array(r)
        return out

    @classmethod
    def random(
        cls,
        shape: _ShapeLike = (),
        rng: _RngLike = None,
        dtype: DTypeLike = np.float64,
        translation_scale: ArrayLike = 1.0,
        scale: float | None = None,
    ) -> Self:
        """Random rigid motions: a Haar-uniform rotation (the rotation
        group's ``random``) and a translation ``t ~ N(0, s²)`` per axis.

        Parameters
        ----------
        shape : int or tuple of int
        rng : numpy.random.Generator, int seed or None
            The rotations are drawn first, then the translations.
        dtype : float64 or float32
        translation_scale : float or array_like (n,)
            The standard deviation ``s`` of the translations, one for all
            axes or one per axis (non-negative, finite).
        scale : float, optional
            Deprecated alias of ``translation_scale``.
        """
        if scale is not None:
            warnings.warn(
                "random(scale=...) is deprecated: use translation_scale=",
                DeprecationWarning,
                stacklevel=2,
            )
            translation_scale = scale
        s = as_float_array(translation_scale, "translation_scale").astype(np.float64)
        if s.shape not in ((), (cls.point_dim,)):
            raise ValueError(
                f"translation_scale must be a number or have shape ({cls.point_dim},), "
                f"got shape {s.shape}"
            )
        if not (np.isfinite(s).all() and (s >= 0).all()):
            raise ValueError(f"translation_scale must be finite and non-negative, got {s}")
        shape = normalize_shape(shape)
        dt = check_dtype(dtype)
        g = make_rng(rng)
        r = cls._rotation.random(shape, rng=g, dtype=dt)
        t = s * g.standard_normal(shape + (cls.point_dim,))
        return cls._from_parts(r, t, dtype=dt)

    # ------------------------------------------------------------- alignment

    @overload
    @classmethod
    def align_points(
        cls,
        src: ArrayLike,
        dst: ArrayLike,
        weights: ArrayLike | None = None,
        with_scale: Literal[False] = False,
    ) -> Self: ...
    @overload
    @classmethod
    def align_points(
        cls, src: ArrayLike, dst: ArrayLike, weights: ArrayLike | None, with_scale: Literal[True]
    ) -> tuple[Self, np.floating[Any]]: ...
    @overload
    @classmethod
    def align_points(
        cls,
        src: ArrayLike,
        dst: ArrayLike,
        weights: ArrayLike | None = None,
        *,
        with_scale: Literal[True],
    ) -> tuple[Self, np.floating[Any]]: ...
    @classmethod
    def align_points(
        cls,
        src: ArrayLike,
        dst: ArrayLike,
        weights: ArrayLike | None = None,
        with_scale: bool = False,
    ) -> Self | tuple[Self, np.floating[Any]]:
        """The rigid motion (or similarity) that best maps the points ``src``
        onto ``dst``, by Umeyama's method.

        Minimizes ``Σᵢ wᵢ ‖dstᵢ − (c R srcᵢ + t)‖²`` over rotations ``R``,
        translations ``t`` and, with ``with_scale=True``, the scale ``c > 0``
        (else ``c = 1``). With the weighted centroids ``μ_s``, ``μ_d``, the
        cross-covariance ``Σ = Σᵢ wᵢ (dᵢ − μ_d)(sᵢ − μ_s)ᵀ / W`` and
        ``σ_s² = Σᵢ wᵢ ‖sᵢ − μ_s‖² / W`` (Umeyama 1991, eqs. 40–42):
        ``R`` maximizes ``tr(Rᵀ Σ)`` (the det-corrected ``U S Vᵀ``, never a
        reflection; in 3-D from Davenport's 4×4 matrix as
        :meth:`SO3.align_vectors`, in 2-D ``θ = atan2(Σ₁₀ − Σ₀₁, Σ₀₀ + Σ₁₁)``),
        ``c = tr(D S)/σ_s²`` (the sum of the det-corrected singular values of
        ``Σ``, over ``σ_s²``) and ``t = μ_d − c R μ_s``.

        Parameters
        ----------
        src, dst : array_like, shape (N, n)
            Corresponding points (``n = 3`` for SE3, 2 for SE2).
        weights : array_like, shape (N,), optional
            Finite non-negative weights (default all 1), read in float64.
        with_scale : bool
            Also estimate the scale ``c``.

        Returns
        -------
        motion : SE3 or SE2
            Of shape ``()``. Without scale ``dst ≈ motion.act(src)``. With
            scale the motion holds ``R`` and ``t`` of the similarity:
            ``dst ≈ c · R src + t = c · motion.rotation().act(src) + t``
            (not ``motion.act(src)``, which omits ``c``).
        scale : numpy scalar
            ``c``, only with ``with_scale=True``.

        Dtypes: float32 points give a float32 motion and scale (sums in
        float64); mixed dtypes or integers give float64.

        Raises
        ------
        ValueError
            Shapes other than ``(N, n)`` or different for ``src`` and
            ``dst``; fewer than ``n`` points with a non-zero weight (3 in
            3-D, 2 in the plane); a NaN or infinite entry (naming the index);
            weights of the wrong shape, NaN, negative or infinite; a best
            rotation that is not unique to rounding: collinear or coincident
            points in 3-D (the cross-covariance's eigengap
            ``(σ₂ + σ₃)/σ₁ ≤ 16 ε``), coincident points in the plane (or a
            set whose mirror image is ``dst``, with ``Σ₀₀ = −Σ₁₁``,
            ``Σ₀₁ = Σ₁₀``).
        TypeError
            Non-numeric input, a non-bool ``with_scale``.

        Reference: S. Umeyama, "Least-squares estimation of transformation
        parameters between two point patterns", IEEE TPAMI 13(4), 376–380
        (1991).

        >>> import numpy as np, liekit
        >>> T = liekit.SE3.exp([0.5, -1.0, 2.0, 0.3, 0.2, -0.1])
        >>> src = np.random.default_rng(0).normal(size=(10, 3))
        >>> est = liekit.SE3.align_points(src, T.act(src))
        >>> bool(est.isclose(T))
        True
        """
        return _align.align_points(cls, src, dst, weights, with_scale)  # type: ignore[no-any-return]
