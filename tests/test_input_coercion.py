"""Input coercion (``liekit._common``): byte order and dtype decisions.

A non-native byte order is a storage detail, not a precision: big-endian
float32 input must give float32 results, big-endian float64 float64, and a
``dtype=">f4"`` argument means float32.
"""

import numpy as np
import pytest

from liekit import SE3, SO2, SO3
from liekit._common import as_float_array, check_dtype, result_dtype

NATIVE = {4: np.dtype(np.float32), 8: np.dtype(np.float64)}
FOREIGN = [">f4", ">f8", "<f4", "<f8"]  # one of each pair is non-native on any machine


def foreign(a, code: str) -> np.ndarray:
    out = np.asarray(a).astype(code)
    assert out.dtype == np.dtype(code)
    return out


@pytest.mark.parametrize("code", FOREIGN)
def test_as_float_array_keeps_the_precision_of_any_byte_order(code):
    a = as_float_array(foreign([1.5, 2.5], code), "x")
    expected = NATIVE[np.dtype(code).itemsize]
    assert a.dtype == expected and a.dtype.isnative
    assert a.flags.c_contiguous
    np.testing.assert_array_equal(a, [1.5, 2.5])


@pytest.mark.parametrize("code", FOREIGN)
def test_dtype_arguments_of_any_byte_order(code):
    expected = NATIVE[np.dtype(code).itemsize]
    for dt in [check_dtype(code), result_dtype(np.dtype(code)), result_dtype(code, code)]:
        assert dt == expected and dt.isnative
    assert as_float_array([1, 2], "x", dtype=code).dtype == expected
    for bad in [">i4", ">c8", "<i8"]:
        with pytest.raises(TypeError, match="dtype must be float32 or float64"):
            check_dtype(bad)


@pytest.mark.parametrize("code", FOREIGN)
def test_public_api_keeps_the_precision_of_foreign_byte_order_input(code):
    expected = NATIVE[np.dtype(code).itemsize]
    rng = np.random.default_rng(3)
    q = SO3.random((), rng=rng).as_quat()
    qs = SO3.random((4,), rng=rng).as_quat()
    for quat in [q, qs]:  # one element (the compiled fast path first) and a batch
        r = SO3.from_quat(foreign(quat, code))
        assert r.dtype == expected
        np.testing.assert_allclose(r.as_quat(), quat, atol=4 * np.finfo(expected).eps)
    v = foreign([0.1, -0.2, 0.3], code)
    assert SO3.exp(v).dtype == expected
    assert SO3.exp(foreign(np.ones((2, 3)), code)).dtype == expected
    assert SO3.from_rotvec(v, degrees=True).dtype == expected
    assert SO3.from_matrix(foreign(np.eye(3), code)).dtype == expected
    assert SO3.from_euler("xyz", v).dtype == expected
    assert SO3.from_euler("ZYX", v, degrees=True).dtype == expected
    assert SO3.from_axis_angle(v, foreign(0.5, code)).dtype == expected
    assert SO3.rx(foreign([0.1, 0.2], code)).dtype == expected
    single = SO3.identity(dtype=expected)
    assert single.act(v).dtype == expected
    assert SO3.identity(3, dtype=expected).act(foreign(np.ones((3, 3)), code)).dtype == expected
    assert SO2.exp(foreign([0.3], code)).dtype == expected
    assert SO2.from_params(foreign([0.6, 0.8], code)).dtype == expected


@pytest.mark.parametrize("code", FOREIGN)
def test_dtype_arguments_accept_any_byte_order(code):
    expected = NATIVE[np.dtype(code).itemsize]
    for r in [
        SO3.random(3, rng=0, dtype=code),
        SO3.identity(2, dtype=code),
        SO3.random(3, rng=0).astype(code),
        SE3.identity(2, dtype=code),
    ]:
        assert r.dtype == expected and r.params.dtype.isnative
