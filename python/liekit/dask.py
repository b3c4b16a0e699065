"""liekit on Dask arrays: batches larger than memory, on one machine or a cluster.

liekit's functions are batch kernels over NumPy arrays whose trailing axes are
the *core* dimensions (4 quaternion entries, a 3 x 3 matrix, 3 tangent
entries) and whose leading axes are the batch. That is exactly a generalized
ufunc, so Dask runs them block by block with :func:`dask.array.apply_gufunc`
(or :func:`dask.array.map_blocks`) once every block holds whole core
dimensions. This module is the glue that makes the common cases one line:

- :func:`gufunc` turns a liekit function of arrays (``lambda q:
  SO3.from_quat(q).as_matrix()``) and a signature (``"(4)->(3,3)"``) into a
  function of Dask or NumPy arrays, with the checks a bare ``apply_gufunc``
  does not make (core sizes, core dimensions split over chunks, the shape and
  dtype each block returns) and liekit's dtype rule (float32 stays float32);
- :func:`as_matrix`, :func:`from_matrix`, :func:`exp`, :func:`log`,
  :func:`inverse`, :func:`compose` and :func:`act` are the ready-made
  operations of any group on parameter / tangent / point arrays
  (``liekit.dask.exp(SO3, v)``), broadcasting their batch axes;
- :func:`limit_threads` sets liekit's own thread pool on every worker of a
  ``dask.distributed`` client (``client.run(liekit.set_num_threads, n)``).

Dask is an optional extra (``pip install 'liekit[dask]'``); ``import liekit``
never imports it, ``import liekit.dask`` does. Nothing here is specific to a
scheduler: the same graphs run on the threaded scheduler (liekit's kernels
release the GIL for batches of 4096 elements and more) and on a
``distributed`` cluster (liekit classes, their bound methods and the
functions of this module pickle by reference; workers import liekit). See
``docs/dask.md``.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

try:
    import dask.array as da
except ImportError as _err:  # pragma: no cover - exercised by monkeypatching
    raise ImportError(
        "liekit.dask needs Dask, an optional extra of liekit: "
        "pip install 'liekit[dask]' (dask[array,distributed])"
    ) from _err

from . import _core
from ._base import LieGroup

_da: Any = da  # dask is untyped: its functions as Any for mypy --strict

__all__ = [
    "gufunc",
    "as_matrix",
    "from_matrix",
    "exp",
    "log",
    "inverse",
    "compose",
    "act",
    "limit_threads",
]

_DIM = r"\s*\w+\s*"
_DIMS = rf"\((?:{_DIM}(?:,{_DIM})*)?\)"
_ARGS = rf"{_DIMS}(?:\s*,\s*{_DIMS})*"
_SIGNATURE = re.compile(rf"^\s*({_ARGS})\s*->\s*({_ARGS})\s*$")
_GROUP = re.compile(_DIMS)


def _parse(signature: str) -> tuple[list[tuple[str, ...]], list[tuple[str, ...]]]:
    """``"(4),(n,3)->(n,3)"`` -> ``([("4",), ("n", "3")], [("n", "3")])``."""
    if not isinstance(signature, str):
        raise TypeError(
            f"signature must be a str such as '(4)->(3,3)', got {type(signature).__name__}"
        )
    m = _SIGNATURE.match(signature)
    if m is None:
        raise ValueError(
            f"invalid gufunc signature {signature!r}: expected comma-separated "
            "parenthesized core dimensions on both sides of '->', each a size or a "
            "name, e.g. '(4)->(3,3)', '(4),(3)->(3)' or '(n,4)->(4)'"
        )

    def groups(side: str) -> list[tuple[str, ...]]:
        return [
            tuple(d.strip() for d in g[1:-1].split(",") if d.strip()) for g in _GROUP.findall(side)
        ]

    return groups(m.group(1)), groups(m.group(2))


def _float_dtype(dtypes: Sequence[np.dtype[Any]]) -> np.dtype[Any]:
    """liekit's dtype rule: float32 stays float32, float64 (or a mix) gives
    float64, integers and booleans give float64, float16 gives float32."""
    dt = np.result_type(*dtypes) if dtypes else np.dtype(np.float64)
    if dt.kind in "biu":
        return np.dtype(np.float64)
    if dt == np.float16:
        return np.dtype(np.float32)
    return np.dtype(dt)


def _as_array(x: Any) -> Any:
    """A liekit element -> its parameter array; anything else unchanged."""
    return x.params if isinstance(x, LieGroup) else x


class _Blockwise:
    """The function run on each block: calls ``fn``, turns liekit elements
    into their parameter arrays, and checks the number, core shapes, batch
    shape and dtype of the outputs (a module-level class, so it pickles by
    reference with ``fn`` inside it)."""

    def __init__(
        self,
        fn: Callable[..., Any],
        name: str,
        ins: list[tuple[str, ...]],
        outs: list[tuple[str, ...]],
        sizes: dict[str, int],
        dtypes: list[np.dtype[Any]] | None,
        kwargs: dict[str, Any],
    ) -> None:
        self.fn = fn
        self.__name__ = name
        self.ins = ins
        self.outs = outs
        self.sizes = sizes
        self.dtypes = dtypes
        self.kwargs = kwargs

    def __call__(self, *blocks: Any) -> Any:
        result = self.fn(*blocks, **self.kwargs)
        many = len(self.outs) > 1
        results = result if many and isinstance(result, tuple) else (result,)
        if len(results) != len(self.outs):
            raise ValueError(
                f"{self.__name__} returned {len(results) if isinstance(result, tuple) else 1} "
                f"output(s); its signature declares {len(self.outs)}"
            )
        sizes = dict(self.sizes)
        loops = []
        for b, core in zip(blocks, self.ins, strict=True):
            shape = np.shape(b)
            n = len(core)
            loops.append(shape[: len(shape) - n])
            for d, s in zip(core, shape[len(shape) - n :], strict=True):
                sizes.setdefault(d, s)
        loop = np.broadcast_shapes(*loops)
        arrays = []
        for i, (r, core) in enumerate(zip(results, self.outs, strict=True)):
            r = _as_array(r)
            if not isinstance(r, np.ndarray):
                raise TypeError(
                    f"{self.__name__} returned {type(r).__name__} for output {i}; "
                    "expected a NumPy array or a liekit element"
                )
            want = loop + tuple(sizes.get(d, -1) for d in core)
            got = r.shape
            if len(got) != len(want) or any(
                w not in (-1, g) for w, g in zip(want, got, strict=True)
            ):
                shown = loop + tuple(sizes.get(d, d) for d in core)
                raise ValueError(
                    f"{self.__name__} returned shape {got} for output {i} on a block of "
                    f"batch shape {loop}; its signature needs {shown}"
                )
            if self.dtypes is not None and r.dtype != self.dtypes[i]:
                raise TypeError(
                    f"{self.__name__} returned dtype {r.dtype} for output {i}; "
                    f"declared {self.dtypes[i]} (pass output_dtypes= to change it)"
                )
            arrays.append(r)
        return tuple(arrays) if many else arrays[0]


def _is_dask(x: Any) -> bool:
    return isinstance(x, da.Array)


def _unify_loop_chunks(arrays: list[Any], ncore: list[int]) -> list[Any]:
    """Rechunk the batch (loop) axes of several Dask arrays to common chunks,
    broadcasting size-1 axes (what ``blockwise`` does; ``apply_gufunc``
    refuses differing chunks)."""
    from dask.array import core

    unify_chunks: Any = core.unify_chunks
    loops = [a.ndim - n for a, n in zip(arrays, ncore, strict=True)]
    nloop = max(loops)
    letters = [chr(0x100 + k) for k in range(nloop + sum(ncore))]
    pairs: list[Any] = []
    extra = nloop
    for a, lo, n in zip(arrays, loops, ncore, strict=True):
        index = "".join(letters[nloop - lo : nloop]) + "".join(letters[extra : extra + n])
        extra += n
        pairs += [a, index]
    return list(unify_chunks(*pairs)[1])


def gufunc(
    fn: Callable[..., Any],
    signature: str,
    *,
    output_dtypes: Any = None,
    output_sizes: dict[str, int] | None = None,
    rechunk: bool = False,
    name: str | None = None,
) -> Callable[..., Any]:
    """Wrap a liekit function of arrays as a generalized ufunc over Dask arrays.

    The returned function ``f(*arrays, **kwargs)`` applies ``fn`` block by
    block with :func:`dask.array.apply_gufunc` when any argument is a Dask
    array, and calls ``fn`` once, in memory, when all are NumPy arrays (the
    same checks apply). Block by block is exact: liekit's kernels work element
    by element, so the chunked result equals the in-memory one bit for bit.

    Parameters
    ----------
    fn : callable
        ``fn(*blocks, **kwargs)``: NumPy arrays in, one NumPy array (or a
        tuple of them, for several outputs) out. A liekit element returned by
        ``fn`` stands for its parameter array (``SO3.exp`` returns an ``SO3``;
        the output is its ``params``, ``(..., 4)``).
    signature : str
        The core dimensions, NumPy's gufunc syntax: ``"(4)->(3,3)"``
        (quaternion to matrix), ``"(4),(3)->(3)"`` (rotate points),
        ``"(n,4)->(4)"`` (a reduction over a named core axis). A number is a
        fixed size, checked on the inputs and the outputs; a name is a size
        read from the inputs (or given by ``output_sizes``). Core dimensions
        are the trailing axes; the leading ones are the batch, broadcast with
        NumPy's rules (chunks of broadcast axes must match or be 1).
    output_dtypes : dtype or list of dtypes, optional
        The dtype of each output. Default: liekit's rule on the inputs'
        dtypes (float32 stays float32; float64, mixed, integer and boolean
        inputs give float64). Each block's result must have it (else
        ``TypeError``).
    output_sizes : dict, optional
        Sizes of named output dimensions that no input has.
    rechunk : bool, default False
        If an input's core dimension is split over several chunks: rechunk it
        to one chunk (``True``) or raise ``ValueError`` saying so (``False``).
    name : str, optional
        Name used in error messages and in the graph's task names (default:
        ``fn``'s name).

    Returns
    -------
    callable
        ``f(*arrays, **kwargs)``: a Dask array (tuple of Dask arrays for
        several outputs) if any argument is a Dask array, else NumPy
        array(s). Keyword arguments are passed to ``fn`` on every block.

    Raises
    ------
    ValueError
        A signature that does not parse; an input with too few axes or a wrong
        fixed core size; a core dimension split over chunks (``rechunk=False``);
        a block result of the wrong shape (when computed).
    TypeError
        A wrong number of arguments; a block result of another dtype than
        declared, or not an array (when computed).

    See Also
    --------
    dask.array.apply_gufunc : what runs underneath; ``xarray.apply_ufunc`` is
        the same idea over labelled axes.

    Examples
    --------
    >>> import dask.array as da, numpy as np
    >>> from liekit import SO3
    >>> import liekit.dask as ld
    >>> to_matrix = ld.gufunc(lambda q: SO3.from_quat(q).as_matrix(), "(4)->(3,3)")
    >>> q = da.random.default_rng(0).normal(size=(1000, 4), chunks=(250, 4))
    >>> m = to_matrix(q)
    >>> m.shape, m.numblocks
    ((1000, 3, 3), (4, 1, 1))
    >>> bool(np.array_equal(m.compute(), SO3.from_quat(q.compute()).as_matrix()))
    True
    """
    if not callable(fn):
        raise TypeError(f"fn must be callable, got {type(fn).__name__}")
    ins, outs = _parse(signature)
    if not outs:
        raise ValueError(f"invalid gufunc signature {signature!r}: it has no output")
    label = name or getattr(fn, "__name__", None) or type(fn).__name__
    if label == "<lambda>":
        label = "lambda"
    # Fixed sizes become unique dimension names (dask would otherwise tie every
    # "3" together and cannot repeat one name in an operand, as in "(3,3)").
    sizes: dict[str, int] = {}
    counter = 0

    def rename(groups: list[tuple[str, ...]]) -> list[tuple[str, ...]]:
        nonlocal counter
        out = []
        for g in groups:
            new = []
            for d in g:
                if d.isdigit():
                    key = f"liekit_fixed{counter}"
                    counter += 1
                    sizes[key] = int(d)
                    new.append(key)
                else:
                    new.append(d)
            out.append(tuple(new))
        return out

    r_ins, r_outs = rename(ins), rename(outs)
    known = {d for g in r_ins for d in g} | set(output_sizes or {})
    for g in r_outs:
        for d in g:
            if d not in known and d not in sizes:
                raise ValueError(
                    f"output dimension {d!r} of {signature!r} is in no input: give its size "
                    f"with output_sizes={{{d!r}: ...}}"
                )
    dask_sig = (
        ",".join(f"({','.join(g)})" for g in r_ins)
        + "->"
        + ",".join(f"({','.join(g)})" for g in r_outs)
    )
    out_fixed = {d: sizes[d] for g in r_outs for d in g if d in sizes}
    if output_dtypes is None:
        declared = None
    elif isinstance(output_dtypes, (list, tuple)):
        declared = [np.dtype(d) for d in output_dtypes]
        if len(declared) != len(outs):
            raise ValueError(
                f"output_dtypes has {len(declared)} entries; {signature!r} has {len(outs)} outputs"
            )
    else:
        declared = [np.dtype(output_dtypes)] * len(outs)

    def apply(*args: Any, **kwargs: Any) -> Any:
        if len(args) != len(ins):
            raise TypeError(
                f"{label} takes {len(ins)} array argument(s) ({signature}), got {len(args)}"
            )
        lazy = any(_is_dask(a) for a in args)
        arrays: list[Any] = [
            a if _is_dask(a) or isinstance(a, np.ndarray) else np.asarray(_as_array(a))
            for a in args
        ]
        arrays = [_da.asarray(a) if lazy and not _is_dask(a) else a for a in arrays]
        for i, (a, core, r_core) in enumerate(zip(arrays, ins, r_ins, strict=True)):
            n = len(core)
            if a.ndim < n:
                raise ValueError(
                    f"argument {i} of {label} has shape {a.shape}; {signature} needs "
                    f"at least {n} core axes ({', '.join(core)})"
                )
            for d, s in zip(r_core, a.shape[a.ndim - n :], strict=True):
                if d in sizes and sizes[d] != s:
                    raise ValueError(
                        f"argument {i} of {label} has shape {a.shape}; {signature} needs "
                        f"(..., {', '.join(core)})"
                    )
            if lazy and n:
                split = [ax for ax in range(a.ndim - n, a.ndim) if len(a.chunks[ax]) > 1]
                if split:
                    if not rechunk:
                        ax = split[0]
                        raise ValueError(
                            f"argument {i} of {label}: core axis {ax - a.ndim} (size "
                            f"{a.shape[ax]}) is split over chunks {a.chunks[ax]}; a block must "
                            "hold whole core dimensions: rechunk it "
                            f"(x.rechunk({{{ax - a.ndim}: -1}})) or pass rechunk=True"
                        )
                    arrays[i] = a.rechunk({ax: -1 for ax in split})
        if lazy and len(arrays) > 1:
            arrays = _unify_loop_chunks(arrays, [len(c) for c in ins])
        dtypes = declared or [_float_dtype([a.dtype for a in arrays])] * len(outs)
        block = _Blockwise(fn, label, r_ins, r_outs, sizes, dtypes, kwargs)
        if not lazy:
            return block(*arrays)
        return _da.apply_gufunc(
            block,
            dask_sig,
            *arrays,
            output_dtypes=dtypes if len(outs) > 1 else dtypes[0],
            output_sizes={**out_fixed, **(output_sizes or {})},
        )

    apply.__name__ = label
    apply.__qualname__ = label
    apply.__doc__ = f"``{label}`` over Dask or NumPy arrays, core signature ``{signature}``."
    return apply


# --- ready-made operations ---------------------------------------------------------------


def _check_group(group: Any) -> type[LieGroup]:
    if not (isinstance(group, type) and issubclass(group, LieGroup) and group is not LieGroup):
        raise TypeError(f"group must be a liekit group class (SO2, SE2, SO3, SE3), got {group!r}")
    return group


def _k_as_matrix(x: Any, *, group: type[LieGroup]) -> Any:
    return group.from_params(x).as_matrix()


def _k_from_matrix(m: Any, *, group: type[LieGroup]) -> Any:
    return group.from_matrix(m).params


def _k_exp(v: Any, *, group: type[LieGroup]) -> Any:
    return group.exp(v).params


def _k_log(x: Any, *, group: type[LieGroup]) -> Any:
    return group.from_params(x).log()


def _k_inverse(x: Any, *, group: type[LieGroup]) -> Any:
    return group.from_params(x).inverse().params


def _k_compose(a: Any, b: Any, *, group: type[LieGroup]) -> Any:
    return (group.from_params(a) @ group.from_params(b)).params


def _k_act(x: Any, p: Any, *, group: type[LieGroup]) -> Any:
    return group.from_params(x).act(p)


@functools.cache
def _op(
    kernel: Callable[..., Any], group: type[LieGroup], signature: str, rechunk: bool
) -> Callable[..., Any]:
    name = f"{group.__name__}.{kernel.__name__[3:]}"
    return gufunc(functools.partial(kernel, group=group), signature, rechunk=rechunk, name=name)


def _sig(group: type[LieGroup], which: str) -> str:
    p, d, n, m = group.param_dim, group.dof, group.point_dim, group.matrix_dim
    return {
        "as_matrix": f"({p})->({m},{m})",
        "from_matrix": f"({m},{m})->({p})",
        "exp": f"({d})->({p})",
        "log": f"({p})->({d})",
        "inverse": f"({p})->({p})",
        "compose": f"({p}),({p})->({p})",
        "act": f"({p}),({n})->({n})",
    }[which]


def _run(kernel: Callable[..., Any], which: str, group: Any, *arrays: Any, rechunk: bool) -> Any:
    g = _check_group(group)
    op: Any = _op
    return op(kernel, g, _sig(g, which), bool(rechunk))(*arrays)


def as_matrix(group: type[LieGroup], params: Any, *, rechunk: bool = False) -> Any:
    """Matrices of elements given by parameters, block by block.

    ``group.from_params(params).as_matrix()``: ``(..., param_dim)`` ->
    ``(..., matrix_dim, matrix_dim)`` (SO3: quaternions ``[x, y, z, w]`` to
    rotation matrices, signature ``"(4)->(3,3)"``; SE3: ``"(7)->(4,4)"``).

    Parameters
    ----------
    group : type
        ``SO2``, ``SE2``, ``SO3`` or ``SE3``.
    params : dask or NumPy array ``(..., param_dim)``
        Parameters (normalized per element, as ``from_params``; NaN/inf or a
        zero-norm rotation raise ``ValueError`` when computed, naming the
        index within its block).
    rechunk : bool, default False
        Rechunk a core axis split over chunks instead of raising.

    Returns
    -------
    dask or NumPy array ``(..., matrix_dim, matrix_dim)``
        The input's float dtype (float32 stays float32; else float64).

    Examples
    --------
    >>> import dask.array as da, numpy as np
    >>> import liekit.dask as ld
    >>> from liekit import SO3
    >>> q = da.from_array(SO3.random(10, rng=0).params, chunks=(5, 4))
    >>> ld.as_matrix(SO3, q).shape
    (10, 3, 3)
    """
    return _run(_k_as_matrix, "as_matrix", group, params, rechunk=rechunk)


def from_matrix(group: type[LieGroup], matrices: Any, *, rechunk: bool = False) -> Any:
    """Parameters of elements given by matrices, block by block.

    ``group.from_matrix(matrices).params``: ``(..., matrix_dim, matrix_dim)``
    -> ``(..., param_dim)`` (SO3: ``"(3,3)->(4)"``, quaternions ``[x, y, z,
    w]``; near-orthogonal matrices projected, reflections rejected, as
    :meth:`liekit.SO3.from_matrix`).

    Parameters
    ----------
    group : type
        ``SO2``, ``SE2``, ``SO3`` or ``SE3``.
    matrices : dask or NumPy array ``(..., matrix_dim, matrix_dim)``
    rechunk : bool, default False
        Rechunk core axes split over chunks instead of raising.

    Returns
    -------
    dask or NumPy array ``(..., param_dim)``
        The input's float dtype.

    Examples
    --------
    >>> import dask.array as da
    >>> import liekit.dask as ld
    >>> from liekit import SO3
    >>> m = da.from_array(SO3.random(10, rng=0).as_matrix(), chunks=(5, 3, 3))
    >>> ld.from_matrix(SO3, m).shape
    (10, 4)
    """
    return _run(_k_from_matrix, "from_matrix", group, matrices, rechunk=rechunk)


def exp(group: type[LieGroup], tangent: Any, *, rechunk: bool = False) -> Any:
    """The exponential map, block by block: ``group.exp(tangent).params``.

    ``(..., dof)`` -> ``(..., param_dim)`` (SO3: rotation vectors to
    quaternions ``[x, y, z, w]``, ``"(3)->(4)"``; SE3 tangents ``[ρ, φ]``,
    ``"(6)->(7)"``). Formulas: :meth:`liekit.SO3.exp` (Solà et al. 2018,
    eq. 101 and 172).

    Parameters
    ----------
    group : type
        ``SO2``, ``SE2``, ``SO3`` or ``SE3``.
    tangent : dask or NumPy array ``(..., dof)``
        NaN/inf raise ``ValueError`` when computed.
    rechunk : bool, default False
        Rechunk a core axis split over chunks instead of raising.

    Returns
    -------
    dask or NumPy array ``(..., param_dim)``
        The input's float dtype.

    Examples
    --------
    >>> import dask.array as da
    >>> import liekit.dask as ld
    >>> from liekit import SO3
    >>> ld.exp(SO3, da.zeros((6, 3), chunks=(2, 3))).compute()[0]
    array([0., 0., 0., 1.])
    """
    return _run(_k_exp, "exp", group, tangent, rechunk=rechunk)


def log(group: type[LieGroup], params: Any, *, rechunk: bool = False) -> Any:
    """The logarithm, block by block: ``group.from_params(params).log()``.

    ``(..., param_dim)`` -> ``(..., dof)``, principal value (rotation angle in
    ``[0, π]``). Formulas: :meth:`liekit.SO3.log` (Solà et al. 2018, eq. 105
    and 173).

    Parameters
    ----------
    group : type
        ``SO2``, ``SE2``, ``SO3`` or ``SE3``.
    params : dask or NumPy array ``(..., param_dim)``
    rechunk : bool, default False
        Rechunk a core axis split over chunks instead of raising.

    Returns
    -------
    dask or NumPy array ``(..., dof)``
        The input's float dtype.

    Examples
    --------
    >>> import dask.array as da
    >>> import liekit.dask as ld
    >>> from liekit import SO3
    >>> q = da.from_array(SO3.exp([[0.1, 0, 0]] * 4).params, chunks=(2, 4))
    >>> ld.log(SO3, q).compute()[:, 0].round(12).tolist()
    [0.1, 0.1, 0.1, 0.1]
    """
    return _run(_k_log, "log", group, params, rechunk=rechunk)


def inverse(group: type[LieGroup], params: Any, *, rechunk: bool = False) -> Any:
    """Inverses, block by block: ``group.from_params(params).inverse().params``.

    ``(..., param_dim)`` -> ``(..., param_dim)`` (SO3: the conjugate
    quaternion; SE3: ``[q⁻¹, −R⁻¹ t]``).

    Parameters
    ----------
    group : type
        ``SO2``, ``SE2``, ``SO3`` or ``SE3``.
    params : dask or NumPy array ``(..., param_dim)``
    rechunk : bool, default False
        Rechunk a core axis split over chunks instead of raising.

    Returns
    -------
    dask or NumPy array ``(..., param_dim)``
        The input's float dtype.

    Examples
    --------
    >>> import dask.array as da
    >>> import liekit.dask as ld
    >>> from liekit import SO3
    >>> q = da.from_array(SO3.rx(0.5).params[None].repeat(4, 0), chunks=(2, 4))
    >>> ld.inverse(SO3, q).compute()[0].round(6).tolist()
    [-0.247404, -0.0, -0.0, 0.968912]
    """
    return _run(_k_inverse, "inverse", group, params, rechunk=rechunk)


def compose(group: type[LieGroup], a: Any, b: Any, *, rechunk: bool = False) -> Any:
    """Products ``a ∘ b`` (``b`` applied first), block by block.

    ``(group.from_params(a) @ group.from_params(b)).params``: two
    ``(..., param_dim)`` arrays whose batch shapes broadcast (NumPy's rules;
    the chunks of a broadcast axis must match, or the axis have size 1) ->
    ``(..., param_dim)``. SO3: the Hamilton product, renormalized.

    Parameters
    ----------
    group : type
        ``SO2``, ``SE2``, ``SO3`` or ``SE3``.
    a, b : dask or NumPy arrays ``(..., param_dim)``
    rechunk : bool, default False
        Rechunk core axes split over chunks instead of raising.

    Returns
    -------
    dask or NumPy array ``(..., param_dim)``
        float32 if both inputs are float32, else float64.

    Examples
    --------
    >>> import dask.array as da
    >>> import liekit.dask as ld
    >>> from liekit import SO3
    >>> a = da.from_array(SO3.random(8, rng=0).params, chunks=(4, 4))
    >>> ld.compose(SO3, a, SO3.rz(0.1).params).shape
    (8, 4)
    """
    return _run(_k_compose, "compose", group, a, b, rechunk=rechunk)


def act(group: type[LieGroup], params: Any, points: Any, *, rechunk: bool = False) -> Any:
    """Elements acting on points, block by block:
    ``group.from_params(params).act(points)``.

    ``(..., param_dim)`` and ``(..., point_dim)``, batch shapes broadcast ->
    ``(..., point_dim)`` (SO3: ``R p``, ``"(4),(3)->(3)"``; SE3: ``R p + t``).

    Parameters
    ----------
    group : type
        ``SO2``, ``SE2``, ``SO3`` or ``SE3``.
    params : dask or NumPy array ``(..., param_dim)``
    points : dask or NumPy array ``(..., point_dim)``
    rechunk : bool, default False
        Rechunk core axes split over chunks instead of raising.

    Returns
    -------
    dask or NumPy array ``(..., point_dim)``
        float32 if both inputs are float32, else float64.

    Examples
    --------
    >>> import dask.array as da, numpy as np
    >>> import liekit.dask as ld
    >>> from liekit import SO3
    >>> p = da.ones((6, 3), chunks=(3, 3))
    >>> ld.act(SO3, SO3.rz(np.pi / 2).params, p).compute()[0].round(12).tolist()
    [-1.0, 1.0, 1.0]
    """
    return _run(_k_act, "act", group, params, points, rechunk=rechunk)


# --- threads ------------------------------------------------------------------------------


def _swap_threads(n: int) -> int:
    old = _core.get_num_threads()
    _core.set_num_threads(n)
    return old


def limit_threads(client: Any, n: int = 1) -> dict[str, int]:
    """Set liekit's thread pool to ``n`` threads on every worker of a client.

    A worker process runs ``threads_per_worker`` Dask tasks at once, and each
    liekit kernel over a large block runs on liekit's own (rayon) pool, by
    default one thread per core: ``workers × threads × liekit threads`` can
    oversubscribe the machine. With Dask supplying the parallelism, one liekit
    thread per task (``n=1``) is the recommended setting (measured in
    ``docs/dask.md``). Equivalent to ``client.run(liekit.set_num_threads, n)``;
    workers started later need it again.

    Parameters
    ----------
    client : distributed.Client
    n : int, default 1
        Threads of liekit's pool on each worker (``liekit.set_num_threads``).

    Returns
    -------
    dict
        Each worker's address -> its previous thread count.

    Examples
    --------
    >>> from distributed import Client, LocalCluster  # doctest: +SKIP
    >>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))  # doctest: +SKIP
    >>> liekit.dask.limit_threads(client, 1)  # doctest: +SKIP
    {'tcp://127.0.0.1:...': 2, 'tcp://127.0.0.1:...': 2}
    """
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ValueError(f"n must be a positive int, got {n!r}")
    result: dict[str, int] = client.run(_swap_threads, n)
    return result
