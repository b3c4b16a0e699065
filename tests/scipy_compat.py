"""One call on scipy and on ``liekit.scipy``, compared (shared by the
``tests/test_scipy_*.py`` files).

``same(fn)`` runs ``fn(module)`` with ``module`` = ``scipy.spatial.transform``
and then ``liekit.scipy``: if scipy raises, liekit.scipy must raise the same
exception type (or a subclass of it); otherwise both results are converted to
plain values (:func:`plain`) and compared to a tolerance. Rotations compare by
their raw quaternions (``as_quat()``, sign included: a scipy user's printed
numbers must not change), rigid transforms by their matrices, and both by
``single``/``shape``.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

sst = pytest.importorskip("scipy.spatial.transform")
import liekit.scipy as lks  # noqa: E402

MODULES = (sst, lks)


def run(fn: Callable[[Any], Any], module: Any) -> tuple[Any, BaseException | None]:
    """``(result, None)`` or ``(None, exception)`` of ``fn(module)`` (warnings
    are recorded, not raised)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return fn(module), None
        except Exception as e:  # noqa: BLE001 - the type is what is compared
            return None, e


def plain(x: Any) -> Any:
    """A comparable plain value of a result: arrays, floats, bools, tuples."""
    name = type(x).__name__
    if name == "Rotation":
        return ("Rotation", x.single, tuple(np.shape(x.as_quat())[:-1]), np.asarray(x.as_quat()))
    if name == "RigidTransform":
        return ("RigidTransform", x.single, np.asarray(x.as_matrix()))
    if isinstance(x, (tuple, list)):
        return tuple(plain(v) for v in x)
    if isinstance(x, (np.ndarray, np.generic, float, int, bool)):
        return np.asarray(x)
    return x


def assert_close(ref: Any, got: Any, rtol: float, atol: float, where: str = "") -> None:
    if isinstance(ref, tuple):
        assert isinstance(got, tuple) and len(got) == len(ref), f"{where}: {got!r} vs {ref!r}"
        for i, (r, g) in enumerate(zip(ref, got, strict=True)):
            assert_close(r, g, rtol, atol, f"{where}[{i}]")
        return
    if isinstance(ref, np.ndarray):
        got = np.asarray(got)
        assert got.shape == ref.shape, f"{where}: shape {got.shape} vs scipy's {ref.shape}"
        assert got.dtype.kind == ref.dtype.kind, f"{where}: dtype {got.dtype} vs {ref.dtype}"
        if ref.dtype.kind in "biu":
            np.testing.assert_array_equal(got, ref, err_msg=where)
        else:
            np.testing.assert_allclose(got, ref, rtol=rtol, atol=atol, err_msg=where)
        return
    assert got == ref, f"{where}: {got!r} vs scipy's {ref!r}"


def same(fn: Callable[[Any], Any], rtol: float = 1e-12, atol: float = 1e-12) -> tuple[Any, Any]:
    """Run ``fn`` on both modules and compare; returns both raw results."""
    ref, ref_exc = run(fn, sst)
    got, got_exc = run(fn, lks)
    if ref_exc is not None:
        assert got_exc is not None, f"scipy raised {ref_exc!r}, liekit.scipy returned {got!r}"
        assert isinstance(got_exc, type(ref_exc)), (
            f"scipy raised {type(ref_exc).__name__}({ref_exc}), "
            f"liekit.scipy {type(got_exc).__name__}({got_exc})"
        )
        return ref_exc, got_exc
    if got_exc is not None:
        raise AssertionError(
            f"scipy returned {ref!r}, liekit.scipy raised {got_exc!r}"
        ) from got_exc
    assert type(got).__name__ == type(ref).__name__, (
        f"result type {type(got).__name__} vs scipy's {type(ref).__name__}"
    )
    assert_close(plain(ref), plain(got), rtol, atol)
    return ref, got
