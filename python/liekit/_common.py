"""Input coercion and error helpers shared by every group class.

The compiled core accepts only C-contiguous, native-byte-order float32 or float64
arrays, and raises ``TypeError`` for anything else. The group classes call the
core directly (the fast path, no Python-level checks) and fall back to
:func:`as_float_array` only when the core refuses the input: a single element
never pays for coercion it does not need.
"""

from __future__ import annotations

import operator
from typing import Any

import numpy as np

FLOAT_DTYPES = (np.dtype(np.float64), np.dtype(np.float32))


def as_float_array(x, name: str, dtype=None) -> np.ndarray:
    """Returns ``x`` as a C-contiguous float32/float64 ndarray.

    Dtype rules: float64 and float32 are kept; float16 becomes float32; other
    real dtypes (integers, booleans, long double) become float64; with ``dtype``
    given, that dtype is used. The byte order does not count: big-endian
    float32 stays float32 (the result is always in native byte order). The
    result is always aligned: an unaligned array (a packed record field,
    ``np.frombuffer(buf, offset=1)``, an odd ``np.memmap`` offset), which the
    core refuses, is copied like a non-contiguous one. Complex,
    object and string input raise ``TypeError`` naming ``name``.
    """
    try:
        a = np.asarray(x)
    except (ValueError, TypeError) as e:  # ragged nested sequences
        raise ValueError(f"{name}: cannot be read as an array of numbers ({e})") from None
    if dtype is not None:
        dt = np.dtype(dtype)
    else:
        dt = _native(a.dtype)
        if dt in FLOAT_DTYPES:
            pass
        elif dt.kind == "f" and dt.itemsize < 4:
            dt = np.dtype(np.float32)
        elif dt.kind in "biuf":
            dt = np.dtype(np.float64)
        else:
            raise TypeError(f"{name} must be real numbers, got an array of dtype {a.dtype}")
    out = np.asarray(a, dtype=_native(dt), order="C")
    if not out.flags.aligned:  # np.asarray keeps a packed record field or an odd offset
        out = out.copy()
    return out


def _native(dt: np.dtype) -> np.dtype:
    """``dt`` in native byte order (``>f4`` → float32); no-op for native dtypes."""
    return dt if dt.isnative else dt.newbyteorder("=")


def check_dtype(dtype) -> np.dtype:
    """Validates a ``dtype=`` argument: float32 or float64 only, of any byte
    order (``">f4"`` means float32); returns the native-order dtype."""
    dt = _native(np.dtype(dtype))
    if dt not in FLOAT_DTYPES:
        raise TypeError(f"dtype must be float32 or float64, got {np.dtype(dtype)}")
    return dt


def result_dtype(*dtypes) -> np.dtype:
    """NumPy's promotion, restricted to the float types liekit computes in
    (native byte order: ``">f4"`` promotes as float32)."""
    dt = _native(np.result_type(*dtypes))
    if dt in FLOAT_DTYPES:
        return dt
    if dt.kind == "f" and dt.itemsize < 4:
        return np.dtype(np.float32)
    return np.dtype(np.float64)


def freeze(a: np.ndarray) -> np.ndarray:
    """Makes ``a`` read-only (the parameter arrays held by group objects)."""
    a.flags.writeable = False
    return a


def normalize_shape(shape) -> tuple[int, ...]:
    """``3`` → ``(3,)``; a sequence of non-negative ints → a tuple.

    Entries must be integers (``operator.index``): ``2.5``, ``"2"`` or ``True``
    raise ``TypeError`` rather than being truncated or parsed."""
    if isinstance(shape, (str, bytes)):
        raise TypeError(f"shape must be an int or a tuple of ints, got {shape!r}")
    try:
        dims = (shape,) if not hasattr(shape, "__iter__") else tuple(shape)
        if any(isinstance(d, (bool, np.bool_)) for d in dims):
            raise TypeError
        out = tuple(operator.index(d) for d in dims)
    except TypeError:
        raise TypeError(f"shape must be an int or a tuple of ints, got {shape!r}") from None
    if any(d < 0 for d in out):
        raise ValueError(f"shape must not have negative entries, got {out}")
    return out


def scalar_or_array(a: np.ndarray):
    """A 0-d result as a NumPy scalar (as NumPy reductions return), else ``a``."""
    return a[()] if a.ndim == 0 else a


def index_with_tail(idx, n_tail: int):
    """The index ``idx`` over batch axes, extended to keep ``n_tail`` trailing axes."""
    if not isinstance(idx, tuple):
        idx = (idx,)
    return idx + (slice(None),) * n_tail


def make_rng(rng) -> np.random.Generator:
    """``None`` → a fresh Generator; an int or SeedSequence → a seeded one."""
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None or isinstance(rng, (int, np.integer, np.random.SeedSequence)):
        return np.random.default_rng(rng)
    raise TypeError(f"rng must be a numpy.random.Generator, a seed or None, got {type(rng)}")


def check_finite(a: np.ndarray, what: str, tail: int) -> None:
    """Raises ``ValueError`` naming the first element (over all but the last
    ``tail`` axes) of ``a`` with a NaN or infinite entry."""
    bad = ~np.isfinite(a)
    if tail:
        bad = bad.any(axis=tuple(range(-tail, 0)))
    if bad.any():
        idx = np.unravel_index(int(np.argmax(bad)), bad.shape) if bad.ndim else ()
        at = f" at index {tuple(int(i) for i in idx)}" if idx else ""
        raise ValueError(f"{what}{at} has a NaN or infinite entry")


# ---------------------------------------------------------------------------
# Pickling of slotted helper classes (interop): protocols 0 and 1 cannot pickle
# a class with ``__slots__`` unless it defines ``__getstate__``; these two are
# assigned as ``__getstate__``/``__setstate__`` by such classes. The state is
# every slot (and ``__dict__`` entry) that is set; the arrays that were
# read-only are made read-only again (pickle restores arrays writeable).


def slots_getstate(self: Any) -> dict[str, Any]:
    state: dict[str, Any] = dict(getattr(self, "__dict__", {}))
    for klass in type(self).__mro__:
        slots = klass.__dict__.get("__slots__", ())
        for name in (slots,) if isinstance(slots, str) else slots:
            if name not in ("__dict__", "__weakref__") and hasattr(self, name):
                state[name] = getattr(self, name)
    frozen = [k for k, v in state.items() if isinstance(v, np.ndarray) and not v.flags.writeable]
    return {"state": state, "readonly": frozen}


def slots_setstate(self: Any, state: dict[str, Any]) -> None:
    values = state["state"]
    for name in state["readonly"]:
        freeze(values[name])
    for name, value in values.items():
        object.__setattr__(self, name, value)


def check_key_times(t: np.ndarray, order: str = "times must be strictly increasing") -> np.ndarray:
    """The steps ``np.diff(t)`` of key times ``t`` (float64, 1-D) that are
    finite and strictly increasing, else a ``ValueError`` naming the first bad
    index (``order`` opens the message of a time not greater than the one
    before)."""
    bad = ~np.isfinite(t)
    if bad.any():
        i = int(np.argmax(bad))
        raise ValueError(f"times[{i}] = {t[i]} is not finite")
    dt = np.diff(t)
    bad = ~(dt > 0)
    if bad.any():
        i = int(np.argmax(bad)) + 1
        raise ValueError(
            f"{order}: times[{i}] = {t[i]} is not greater than times[{i - 1}] = {t[i - 1]}"
        )
    return dt
